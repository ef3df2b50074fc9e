//! Arrow IPC stream answers (`Accept: application/vnd.apache.arrow.stream`, `format=arrow`):
//! the series or sweep of an analysis as one record batch, what pandas, polars, DuckDB and Spark
//! read without parsing text.
//!
//! The columns are the CSV answer's ([`super::csv::Table`]), by the same names; each field
//! carries its unit in its metadata (`unit`: `m/s²`, from the name's suffix), and the schema's
//! metadata carries the answer's scalars (every number, string or boolean of the JSON answer
//! outside its arrays, by dotted path, as JSON text: `properties.natural_frequency_hz` → `1.59`).

use super::csv::{Cells, Table};
use super::error::ApiError;
use super::format::ARROW_STREAM;
use arrow_array::{ArrayRef, Float64Array, RecordBatch, StringArray};
use arrow_schema::{DataType, Field, Schema};
use axum::http::{HeaderValue, header};
use axum::response::{IntoResponse, Response};
use serde_json::Value;
use std::collections::HashMap;
use std::sync::Arc;

/// The unit of a column, from its name's suffix (`velocity_m_s` → `m/s`); `None` for a pure
/// number or a word.
pub fn unit_of(column: &str) -> Option<&'static str> {
    // Longest suffixes first: `_m_s2` before `_s2`, `_m_s` before `_s`.
    const UNITS: [(&str, &str); 14] = [
        ("_m2_s4_hz", "(m/s²)²/Hz"),
        ("_m_s2", "m/s²"),
        ("_rad_s2", "rad/s²"),
        ("_rad_s", "rad/s"),
        ("_m_s", "m/s"),
        ("_n_m", "N·m"),
        ("_deg", "deg"),
        ("_rad", "rad"),
        ("_hz", "Hz"),
        ("_rpm", "rpm"),
        ("_kg", "kg"),
        ("_n", "N"),
        ("_m", "m"),
        ("_s", "s"),
    ];
    UNITS
        .iter()
        .find(|(suffix, _)| column.ends_with(suffix))
        .map(|(_, unit)| *unit)
}

/// The answer's scalars outside its arrays, by dotted path, as JSON text.
pub fn scalars(answer: &impl serde::Serialize) -> HashMap<String, String> {
    fn walk(value: &Value, path: &str, out: &mut HashMap<String, String>) {
        match value {
            Value::Object(map) => {
                for (k, v) in map {
                    let p = if path.is_empty() {
                        k.clone()
                    } else {
                        format!("{path}.{k}")
                    };
                    walk(v, &p, out);
                }
            }
            Value::Array(_) => {}
            other => {
                out.insert(path.to_string(), other.to_string());
            }
        }
    }
    let mut out = HashMap::new();
    if let Ok(value) = serde_json::to_value(answer) {
        walk(&value, "", &mut out);
    }
    out
}

/// The table as an Arrow IPC stream answer.
pub fn response(table: Table, metadata: HashMap<String, String>) -> Result<Response, ApiError> {
    let mut fields = Vec::with_capacity(table.columns.len());
    let mut arrays: Vec<ArrayRef> = Vec::with_capacity(table.columns.len());
    for (name, cells) in table.header.iter().zip(table.columns) {
        let (data_type, array): (DataType, ArrayRef) = match cells {
            Cells::Numbers(v) => (DataType::Float64, Arc::new(Float64Array::from(v))),
            Cells::Optional(v) => (DataType::Float64, Arc::new(Float64Array::from(v))),
            Cells::Words(v) => (DataType::Utf8, Arc::new(StringArray::from(v))),
        };
        let nullable = array.null_count() > 0;
        let mut field = Field::new(*name, data_type, nullable);
        if let Some(unit) = unit_of(name) {
            field = field.with_metadata(HashMap::from([("unit".to_string(), unit.to_string())]));
        }
        fields.push(field);
        arrays.push(array);
    }
    let schema = Arc::new(Schema::new_with_metadata(fields, metadata));
    let batch = RecordBatch::try_new(schema.clone(), arrays).map_err(|e| {
        tracing::error!(error = %e, "an Arrow batch could not be built");
        ApiError::internal()
    })?;
    let mut bytes = Vec::new();
    let written = (|| {
        let mut writer = arrow_ipc::writer::StreamWriter::try_new(&mut bytes, &schema)?;
        writer.write(&batch)?;
        writer.finish()
    })();
    written.map_err(|e| {
        tracing::error!(error = %e, "an Arrow stream could not be written");
        ApiError::internal()
    })?;
    Ok((
        [(header::CONTENT_TYPE, HeaderValue::from_static(ARROW_STREAM))],
        bytes,
    )
        .into_response())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn units_come_from_the_suffixes() {
        assert_eq!(unit_of("acceleration_m_s2"), Some("m/s²"));
        assert_eq!(unit_of("velocity_m_s"), Some("m/s"));
        assert_eq!(unit_of("time_s"), Some("s"));
        assert_eq!(unit_of("frequency_hz"), Some("Hz"));
        assert_eq!(unit_of("torque_n_m"), Some("N·m"));
        assert_eq!(unit_of("response_psd_m2_s4_hz"), Some("(m/s²)²/Hz"));
        assert_eq!(unit_of("amplification"), None);
    }
}
