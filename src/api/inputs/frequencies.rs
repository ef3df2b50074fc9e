//! The natural frequencies of a spectrum (`frequencies`: per octave, or by count): read by
//! the shock response spectrum and by random vibration's response spectrum.

use crate::api::inputs::sweep::{Spacing, required_frequency};
use crate::api::request::input::{Qty, Reader, pointer, present, schema_fields, show};
use crate::solver::grid;
use crate::units::num;
use serde_json::{Map, Value};
use std::sync::LazyLock;
use utoipa::ToSchema;

/// The default frequencies: 10 Hz to 10 kHz at 12 to the octave.
pub const DEFAULT_FREQUENCIES: (f64, f64, u32) = (10.0, 10_000.0, 12);

/// The natural frequencies of the spectrum: `from`, `to` and either `points_per_octave`
/// (f_k = from·2^(k/n), k = 0, 1, … up to the largest f_k not above `to`) or `points` (both
/// ends included) and `spacing`. Default: 10 Hz to 10 kHz, 12 to the octave.
#[derive(ToSchema)]
pub struct SpectrumFrequencies {
    /// The lowest natural frequency; a number is in Hz. > 0, and at least 0.001/T for a
    /// shock of duration T (below, the shock is an impulse: the spectrum is ωn·|Δv|).
    /// Example: `10`.
    #[schema(value_type = Qty, inline)]
    pub from: f64,
    /// The highest, ≥ from; a number is in Hz.
    /// Example: `"10 kHz"`.
    #[schema(value_type = Qty, inline)]
    pub to: f64,
    /// Frequencies per octave, 1 to 96 (3 is 1/3 octave, 12 is 1/12 octave, 24 is 1/24).
    #[schema(example = 12, minimum = 1, maximum = 96, value_type = Option<u64>)]
    pub points_per_octave: Option<u64>,
    /// Or the number of frequencies, 2 to 100,000, both ends included.
    #[schema(example = json!(null), minimum = 2, maximum = 100_000, value_type = Option<u64>)]
    pub points: Option<u64>,
    /// With `points`: `log` (the default here: evenly spaced logarithms) or `linear`.
    #[schema(example = "log", value_type = Option<crate::api::inputs::sweep::spec_names::Spacing>)]
    pub spacing: Option<Spacing>,
    /// The frequencies, Hz.
    #[schema(ignore)]
    pub values: Vec<f64>,
}

static FREQUENCY_FIELDS: LazyLock<Vec<&'static str>> =
    LazyLock::new(schema_fields::<SpectrumFrequencies>);

/// `frequencies` (optional): per octave or by count.
pub fn read_frequencies(
    r: &mut Reader,
    map: &Map<String, Value>,
    max_points: u64,
) -> Option<SpectrumFrequencies> {
    let at = "/frequencies";
    let Some(f) = r.child(map, "", "frequencies", &FREQUENCY_FIELDS) else {
        if present(map, "frequencies") {
            return None;
        }
        let (from, to, n) = DEFAULT_FREQUENCIES;
        return Some(SpectrumFrequencies {
            from,
            to,
            points_per_octave: Some(u64::from(n)),
            points: None,
            spacing: None,
            values: grid::octaves(from, to, n),
        });
    };
    let from = required_frequency(r, f, at, "from", false);
    let to = required_frequency(r, f, at, "to", false);
    let by_octave = r
        .at_most_one(f, at, &["points_per_octave", "points"])
        .ok()?;
    let per_octave = r.count(f, at, "points_per_octave", 1, 96);
    let points = r.count(f, at, "points", 2, max_points);
    let spacing = match f.get("spacing") {
        None | Some(Value::Null) => Some(Spacing::Log),
        Some(Value::String(s)) if s == "log" => Some(Spacing::Log),
        Some(Value::String(s)) if s == "linear" => Some(Spacing::Linear),
        Some(other) => {
            r.error(
                pointer(at, "spacing"),
                format!("expected \"log\" or \"linear\", got {}", show(other)),
            );
            None
        }
    };
    if by_octave != Some("points") && present(f, "spacing") {
        r.error(
            pointer(at, "spacing"),
            "applies with points (per octave, frequencies are log-spaced)",
        );
    }
    let (from, to, spacing) = (from?, to?, spacing?);
    if to < from {
        r.error(
            "/frequencies/to",
            format!(
                "must not be below from ({} Hz), got {} Hz",
                num(from),
                num(to)
            ),
        );
        return None;
    }
    let (values, per_octave, points) = match by_octave {
        Some("points") => {
            let n = points?;
            if to == from {
                r.error(
                    "/frequencies/to",
                    format!("must be above from ({} Hz) for {n} points", num(from)),
                );
                return None;
            }
            (
                grid::Sweep::new(from, to, n as usize, spacing).values,
                None,
                Some(n),
            )
        }
        _ => {
            let n = per_octave.unwrap_or(u64::from(DEFAULT_FREQUENCIES.2));
            let count = grid::octave_count(from, to, n as u32);
            if count > max_points {
                r.error(
                    "/frequencies/points_per_octave",
                    format!(
                        "gives {count} frequencies from {from} to {to} Hz, more than the \
                         {max_points} one request may take"
                    ),
                );
                return None;
            }
            (grid::octaves(from, to, n as u32), Some(n), None)
        }
    };
    Some(SpectrumFrequencies {
        from,
        to,
        points_per_octave: per_octave,
        points,
        spacing: points.map(|_| spacing),
        values,
    })
}
