//! CSV answers for the analyses that return a series or a sweep (`Accept: text/csv`).
//!
//! One header row whose names carry their units (`time_s,displacement_m,...`), then one row
//! per sample; numbers in the same shortest round-trip form as the JSON answers, an empty cell
//! where the JSON has `null`.

use crate::api::response::body::{Slot, stream_body};
use crate::api::response::error::ApiError;
use axum::http::{HeaderValue, header};
use axum::response::{IntoResponse, Response};
use std::io::Write;

/// The media type of CSV answers.
pub const TEXT_CSV: &str = "text/csv; charset=utf-8";

/// A column of a CSV answer.
pub enum Column<'a> {
    /// Numbers.
    Numbers(&'a [f64]),
    /// Numbers that may be missing (empty cells).
    Optional(&'a [Option<f64>]),
    /// Words.
    Words(&'a [&'static str]),
}

impl Column<'_> {
    fn len(&self) -> usize {
        match self {
            Column::Numbers(v) => v.len(),
            Column::Optional(v) => v.len(),
            Column::Words(v) => v.len(),
        }
    }

    fn write(&self, out: &mut impl Write, i: usize) -> std::io::Result<()> {
        let number = |out: &mut dyn Write, x: f64| {
            serde_json::to_writer(&mut *out, &x).map_err(std::io::Error::other)
        };
        match self {
            Column::Numbers(v) => number(out, v[i]),
            Column::Optional(v) => v[i].map_or(Ok(()), |x| number(out, x)),
            Column::Words(v) => out.write_all(v[i].as_bytes()),
        }
    }
}

/// Writes the header and the rows.
pub fn write_csv(out: &mut impl Write, header: &[&str], columns: &[Column]) -> std::io::Result<()> {
    out.write_all(header.join(",").as_bytes())?;
    out.write_all(b"\n")?;
    let rows = columns.iter().map(Column::len).min().unwrap_or(0);
    for i in 0..rows {
        for (j, c) in columns.iter().enumerate() {
            if j > 0 {
                out.write_all(b",")?;
            }
            c.write(out, i)?;
        }
        out.write_all(b"\n")?;
    }
    Ok(())
}

/// A column of an answer's table, owned (so that a large table can be streamed).
pub enum Cells {
    /// Numbers.
    Numbers(Vec<f64>),
    /// Numbers that may be missing (empty cells).
    Optional(Vec<Option<f64>>),
    /// Words.
    Words(Vec<&'static str>),
}

impl Cells {
    fn column(&self) -> Column<'_> {
        match self {
            Cells::Numbers(v) => Column::Numbers(v),
            Cells::Optional(v) => Column::Optional(v),
            Cells::Words(v) => Column::Words(v),
        }
    }
}

/// An answer as a table: one header row whose names carry their units, then its columns.
pub struct Table {
    /// The column names, with units (`time_s`, `displacement_m`).
    pub header: Vec<&'static str>,
    /// The columns, of one length.
    pub columns: Vec<Cells>,
}

impl Table {
    /// A base motion against time, as a shaker controller imports it: `time_s`,
    /// `acceleration_m_s2`, `velocity_m_s`, `displacement_m`.
    pub fn motion(
        time_s: Vec<f64>,
        acceleration: Vec<f64>,
        velocity: Vec<f64>,
        displacement: Vec<f64>,
    ) -> Table {
        Table {
            header: vec![
                "time_s",
                "acceleration_m_s2",
                "velocity_m_s",
                "displacement_m",
            ],
            columns: vec![
                Cells::Numbers(time_s),
                Cells::Numbers(acceleration),
                Cells::Numbers(velocity),
                Cells::Numbers(displacement),
            ],
        }
    }

    /// The CSV answer: built in memory when small, streamed from `stream_from` rows on.
    pub fn response(self, slot: Slot, stream_from: usize) -> Result<Response, ApiError> {
        let rows = self
            .columns
            .iter()
            .map(|c| c.column().len())
            .min()
            .unwrap_or(0);
        if rows < stream_from {
            let columns: Vec<Column> = self.columns.iter().map(Cells::column).collect();
            return csv_response(&self.header, &columns);
        }
        Ok(stream_body(slot, TEXT_CSV, move |out| {
            let columns: Vec<Column> = self.columns.iter().map(Cells::column).collect();
            write_csv(out, &self.header, &columns)
        }))
    }
}

/// A CSV answer, built in memory (small tables).
pub fn csv_response(header: &[&str], columns: &[Column]) -> Result<Response, ApiError> {
    let mut body = Vec::with_capacity(4096);
    write_csv(&mut body, header, columns).map_err(|_| ApiError::internal())?;
    Ok((
        [(header::CONTENT_TYPE, HeaderValue::from_static(TEXT_CSV))],
        body,
    )
        .into_response())
}

/// 406: CSV or SVG was asked for, but this answer has no series or sweep.
pub fn nothing_to_show(format: crate::api::response::format::Format, what: &str) -> ApiError {
    ApiError::not_acceptable(format!(
        "{} was asked for, but {what}; ask for application/json",
        format.media_type()
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn missing_values_are_empty_cells() {
        let mut out = Vec::new();
        write_csv(
            &mut out,
            &["f_hz", "h"],
            &[
                Column::Numbers(&[1.0, 2.0]),
                Column::Optional(&[Some(0.5), None]),
            ],
        )
        .unwrap();
        assert_eq!(String::from_utf8(out).unwrap(), "f_hz,h\n1.0,0.5\n2.0,\n");
    }
}
