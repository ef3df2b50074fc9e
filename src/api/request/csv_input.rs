//! CSV request bodies (`Content-Type: text/csv`): a table as a data logger exports it, turned
//! into the JSON request the analysis reads.
//!
//! An analysis that takes a table says how its columns map to its fields
//! ([`crate::api::analysis::Analysis::FROM_CSV`]); everything else is done here, once: the header
//! row (names with an optional unit, `time [ms]`, `velocity (mm/s)`), comma-separated cells,
//! `#` comment lines, a UTF-8 BOM, CRLF; every malformed cell is a 422 that names its line and
//! column, and the JSON field it would have filled. The other fields of the request come from
//! the query string (`POST /v1/identify?mass=2%20kg`), read as a GET's are.
//!
//! Hand-written rather than the `csv` crate: the rules are few (no quoting of delimiters is
//! needed for numeric tables), and each error must say where it is in the analysis's terms.

use crate::api::response::error::{ApiError, FieldError};
use crate::units::{Dimension, Quantity, num};
use serde_json::{Map, Value};

/// The most columns a CSV body may have (no analysis takes more than a few).
pub const MAX_COLUMNS: usize = 16;

/// The media type of CSV request bodies.
pub const TEXT_CSV: &str = "text/csv";

/// A parsed CSV body: its column names (and units) and its numbers, column by column.
#[derive(Debug, Clone, PartialEq)]
pub struct CsvTable {
    /// The columns: (name as written, lowercase, without the unit; its unit, if given).
    pub header: Vec<(String, Option<String>)>,
    /// The columns' values.
    pub columns: Vec<Vec<f64>>,
    /// The line of each row in the body (1 is the header), for errors after parsing.
    pub lines: Vec<usize>,
}

/// How an analysis turns a CSV body (at most `max_rows` rows) into its JSON request, the
/// query's fields beside it: it calls [`parse`] with the fields its columns fill.
pub type FromCsv = fn(&[u8], usize, Map<String, Value>) -> Result<Value, ApiError>;

/// The route's [`FromCsv`], as a request extension.
#[derive(Debug, Clone, Copy)]
pub struct CsvRoute(pub FromCsv, pub fn(&crate::api::config::Limits) -> usize);

/// The name of a CSV body's first column (lowercase, without its unit), read from its header
/// row before the body is parsed: for a route whose columns depend on it.
pub fn first_column(bytes: &[u8]) -> Option<String> {
    let line = std::str::from_utf8(bytes)
        .ok()?
        .trim_start_matches('\u{feff}')
        .lines()
        .find(|l| !l.trim().is_empty() && !l.trim_start().starts_with('#'))?;
    Some(column_name(line.split(',').next()?).0)
}

/// `name [unit]`, `name (unit)` or `name`: the name (lowercase, trimmed) and the unit.
fn column_name(cell: &str) -> (String, Option<String>) {
    let cell = cell.trim().trim_matches('"').trim();
    for (open, close) in [('[', ']'), ('(', ')')] {
        if let Some(start) = cell.find(open)
            && let Some(end) = cell.rfind(close)
            && end > start
        {
            let unit = cell[start + 1..end].trim();
            return (
                cell[..start].trim().to_lowercase(),
                (!unit.is_empty()).then(|| unit.to_string()),
            );
        }
    }
    (cell.to_lowercase(), None)
}

/// Parses a CSV body: a header row, then rows of numbers; at most `max_rows`. `field_of`
/// names the JSON field a column fills, for the errors' pointers (`/record/times`).
pub fn parse(
    bytes: &[u8],
    max_rows: usize,
    field_of: impl Fn(usize) -> String,
) -> Result<CsvTable, ApiError> {
    let text = std::str::from_utf8(bytes).map_err(|e| {
        ApiError::malformed_csv(format!(
            "the CSV body is not UTF-8: {e}; send it as UTF-8 (Content-Type: text/csv, \
                 with no charset parameter or charset=utf-8)"
        ))
    })?;
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    let mut lines = text
        .lines()
        .enumerate()
        .map(|(i, l)| (i + 1, l.trim_end_matches('\r')))
        .filter(|(_, l)| !l.trim().is_empty() && !l.trim_start().starts_with('#'));
    let Some((header_line, header)) = lines.next() else {
        return Err(ApiError::field(
            "",
            "the CSV body is empty: expected a header row, then rows of numbers",
        ));
    };
    // A header without a comma is a table of one column (a record's values alone), unless
    // it is separated by something else.
    if !header.contains(',')
        && let Some((_, name)) = [(';', "semicolons"), ('\t', "tabs")]
            .into_iter()
            .find(|(c, _)| header.contains(*c))
    {
        return Err(ApiError::field(
            "",
            format!(
                "line {header_line}: the columns are separated by {name}; send comma-separated \
                 values (with a decimal point)"
            ),
        ));
    }
    // Counted before anything is kept for them: a header of a million commas is no table.
    let count = header.split(',').count();
    if count > MAX_COLUMNS {
        return Err(ApiError::field(
            "",
            format!("line {header_line}: {count} columns; a table here has at most {MAX_COLUMNS}"),
        ));
    }
    for (j, cell) in header.split(',').enumerate() {
        let cell = cell.trim();
        let quotes = cell.matches('"').count();
        let wrapped =
            quotes == 2 && cell.len() >= 2 && cell.starts_with('"') && cell.ends_with('"');
        if quotes != 0 && !wrapped {
            return Err(ApiError::malformed_csv(format!(
                "line {header_line}, column {}: a column name with an unbalanced or inner quote \
                 ({cell:?}); write it bare or wholly in double quotes, with no comma inside",
                j + 1
            )));
        }
    }
    let names: Vec<(String, Option<String>)> = header.split(',').map(column_name).collect();
    if names.iter().any(|(n, _)| n.parse::<f64>().is_ok()) {
        return Err(ApiError::field(
            "",
            format!(
                "line {header_line}: the first row holds numbers; it must be the header, the \
                 columns' names (such as time,displacement)"
            ),
        ));
    }
    let mut columns = vec![Vec::new(); names.len()];
    let mut rows = Vec::new();
    let mut errors = Vec::new();
    for (line, row) in lines {
        if rows.len() == max_rows {
            return Err(ApiError::field(
                "",
                format!("line {line}: more than {max_rows} rows, the most one request may take"),
            ));
        }
        let cells: Vec<&str> = row.split(',').collect();
        if cells.len() != names.len() {
            errors.push(FieldError {
                pointer: String::new(),
                detail: format!(
                    "line {line}: {} cells, but the header has {} columns",
                    cells.len(),
                    names.len()
                ),
                parameter: None,
            });
        } else {
            for (j, cell) in cells.iter().enumerate() {
                match cell.trim().trim_matches('"').parse::<f64>() {
                    Ok(v) if v.is_finite() => columns[j].push(v),
                    _ => errors.push(FieldError {
                        pointer: format!("{}/{}", field_of(j), rows.len()),
                        detail: format!(
                            "line {line}, column {} ({}): expected a finite number, got {:?}",
                            j + 1,
                            names[j].0,
                            cell.trim()
                        ),
                        parameter: None,
                    }),
                }
            }
        }
        rows.push(line);
        if errors.len() >= 20 {
            break;
        }
    }
    if !errors.is_empty() {
        return Err(ApiError::validation(errors));
    }
    Ok(CsvTable {
        header: names,
        columns,
        lines: rows,
    })
}

/// The longest unit a column's header may give, bytes (`m/s^2`, `(m/s^2)^2/Hz`, `lbf*s/in`).
pub const MAX_UNIT_BYTES: usize = 32;

/// A column as the JSON numbers its field reads (SI; Hz for a frequency, per Hz for a
/// spectral density), its header's unit read once against the field's dimension `dim` (any
/// unit when `DIMENSIONLESS`: a record of any quantity) and applied to every cell, exactly as
/// `"<cell> <unit>"` would read. A unit that is too long or not of `dim` is refused before
/// any cell is converted, at the column's field `field` (a JSON pointer).
pub fn column_json(
    values: &[f64],
    unit: Option<&str>,
    dim: Dimension,
    column: usize,
    field: &str,
) -> Result<Value, ApiError> {
    let Some(unit) = unit else {
        return Ok(Value::Array(
            values.iter().map(|v| Value::from(*v)).collect(),
        ));
    };
    let refuse = |why: String| {
        ApiError::field(
            field,
            format!(
                "line 1, column {}: the unit [{}] {why}",
                column + 1,
                shown(unit)
            ),
        )
    };
    if unit.len() > MAX_UNIT_BYTES {
        return Err(refuse(format!(
            "is {} bytes long; a unit has at most {MAX_UNIT_BYTES}",
            unit.len()
        )));
    }
    let one = format!("1 {unit}");
    let q = if dim == Dimension::DIMENSIONLESS {
        Quantity::parse_any(&one)
    } else {
        Quantity::parse(&one, dim)
    }
    .map_err(|e| refuse(format!("cannot be read: {e}")))?;
    let mut out = Vec::with_capacity(values.len());
    for (i, v) in values.iter().enumerate() {
        let cell = q.times(*v).map_err(|e| {
            ApiError::field(format!("{field}/{i}"), format!("{} {unit}: {e}", num(*v)))
        })?;
        out.push(Value::from(if dim == Dimension::FREQUENCY {
            cell.hz()
        } else if dim.is_density() {
            cell.per_hz()
        } else {
            cell.si()
        }));
    }
    Ok(Value::Array(out))
}

/// A unit in a message: at most its first 40 characters.
fn shown(unit: &str) -> String {
    match unit.char_indices().nth(40) {
        Some((i, _)) => format!("{}…", &unit[..i]),
        None => unit.to_string(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_logger_export_is_read_with_its_units() {
        let body = "\u{feff}# logger 42\r\ntime [ms],Velocity (mm/s)\r\n0,1.5\r\n1,-2\r\n\r\n";
        let t = parse(body.as_bytes(), 10, |j| format!("/c{j}")).unwrap();
        assert_eq!(t.header[0], ("time".into(), Some("ms".into())));
        assert_eq!(t.header[1], ("velocity".into(), Some("mm/s".into())));
        assert_eq!(t.columns, vec![vec![0.0, 1.0], vec![1.5, -2.0]]);
        assert_eq!(t.lines, vec![3, 4]);
        let v = column_json(&[1.5], Some("mm/s"), Dimension::DIMENSIONLESS, 1, "/c1").unwrap();
        assert_eq!(
            v,
            serde_json::json!([Quantity::parse("1.5 mm/s", Dimension::VELOCITY)
                .unwrap()
                .si()])
        );
        let f = column_json(&[3600.0], Some("rpm"), Dimension::FREQUENCY, 0, "/c0").unwrap();
        assert_eq!(f, serde_json::json!([60.0]));
    }

    #[test]
    fn bad_tables_say_where() {
        let e = |body: &str| -> Vec<FieldError> {
            let refusal = parse(body.as_bytes(), 3, |j| format!("/c{j}")).unwrap_err();
            refusal.problem().errors.clone().unwrap_or_default()
        };
        assert!(e("time;value\n0;1\n")[0].detail.contains("semicolons"));
        assert!(e("0,1\n1,2\n")[0].detail.contains("header"));
        let errors = e("t,x\n0,1\n1,NaN\n2\n");
        assert_eq!(errors[0].pointer, "/c1/1");
        assert!(
            errors[0].detail.contains("line 3, column 2"),
            "{}",
            errors[0].detail
        );
        assert!(errors[1].detail.contains("line 4: 1 cells"));
        assert!(
            e("t,x\n0,1\n1,1\n2,2\n3,3\n")[0]
                .detail
                .contains("more than 3 rows")
        );
    }
}
