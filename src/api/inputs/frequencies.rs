//! The natural frequencies of a spectrum (`frequencies`: per octave, or by count): read by
//! the shock response spectrum and by random vibration's response spectrum.

use crate::api::ctx::Ctx;
use crate::api::inputs::sweep::Spacing;
use crate::api::request::declare::request;
use crate::api::request::input::Reader;
use crate::api::request::pointer::pointer;
use crate::solver::grid;
use crate::units::num;
use utoipa::ToSchema;

/// The default frequencies: 10 Hz to 10 kHz at 12 to the octave (the spectra's default
/// `frequencies`, `{"from": 10, "to": 10000}`, takes the 12 as its own default).
pub const DEFAULT_FREQUENCIES: (f64, f64, u32) = (10.0, 10_000.0, 12);

/// The natural frequencies of the spectrum: `from`, `to` and either `points_per_octave`
/// (f_k = from·2^(k/n), k = 0, 1, … up to the largest f_k not above `to`) or `points` (both
/// ends included) and `spacing`. Default: 10 Hz to 10 kHz, 12 to the octave.
#[request(into = Frequencies)]
#[derive(ToSchema)]
pub struct SpectrumFrequencies {
    /// The lowest natural frequency; a number is in Hz. In a shock response spectrum, below
    /// 0.001/T for a shock of duration T the shock is an impulse to the oscillator (maximax →
    /// ωn·|Δv|), answered by its expansion (for ζ ≤ 1; at least 0.001/T for ζ > 1); in a damage
    /// spectrum of a record of length T, at least 0.001/T (its rainflow count follows the
    /// exact response, which loses digits far below 1/T).
    /// Example: `10`.
    #[field(quantity = FREQUENCY, above = 0)]
    pub from: f64,
    /// The highest, ≥ from; a number is in Hz.
    /// Example: `"10 kHz"`.
    #[field(quantity = FREQUENCY, above = 0)]
    pub to: f64,
    /// Frequencies per octave (3 is 1/3 octave, 12 is 1/12 octave, 24 is 1/24); 12 when
    /// neither this nor `points` is given.
    #[field(min = 1, max = 96, at_most_one = "count")]
    #[schema(example = 12, value_type = Option<u64>)]
    pub points_per_octave: Option<u64>,
    /// Or the number of frequencies, both ends included, from 2 to the service's
    /// `MAX_SWEEP_POINTS` (100,000 unless configured).
    #[field(min = 2, limit = max_sweep_points, at_most_one = "count")]
    #[schema(example = json!(null), value_type = Option<u64>)]
    pub points: Option<u64>,
    /// With `points`: `log` (the default here: evenly spaced logarithms) or `linear`.
    #[schema(example = "log", value_type = Option<crate::api::inputs::sweep::spec_names::Spacing>)]
    pub spacing: Option<Spacing>,
}

/// A spectrum's natural frequencies, as its analysis takes them.
#[derive(Debug, Clone)]
pub struct Frequencies {
    /// The lowest given, Hz.
    pub from: f64,
    /// The highest given, Hz.
    pub to: f64,
    /// The frequencies, Hz.
    pub values: Vec<f64>,
}

impl SpectrumFrequencies {
    /// `to` not below `from` (above it for a count); a spacing only with a count; the
    /// frequencies, within the service's limit.
    fn validate(self, r: &mut Reader, at: &str, ctx: &Ctx) -> Option<Frequencies> {
        let (from, to, k) = (self.from, self.to, Self::KEYS);
        if self.points.is_none() && self.spacing.is_some() {
            r.error(
                pointer(at, k.spacing),
                "applies with points (per octave, frequencies are log-spaced)",
            );
        }
        if to < from {
            return r.refused(
                pointer(at, k.to),
                format!(
                    "must not be below from ({} Hz), got {} Hz",
                    num(from),
                    num(to)
                ),
            );
        }
        let values = match self.points {
            Some(n) if to == from => {
                return r.refused(
                    pointer(at, k.to),
                    format!("must be above from ({} Hz) for {n} points", num(from)),
                );
            }
            Some(n) => {
                let spacing = self.spacing.unwrap_or(Spacing::Log);
                grid::Sweep::new(from, to, n as usize, spacing).values
            }
            None => {
                let n = self
                    .points_per_octave
                    .unwrap_or(u64::from(DEFAULT_FREQUENCIES.2));
                let (count, most) = (
                    grid::octave_count(from, to, n as u32),
                    ctx.limits.max_sweep_points,
                );
                if count > most {
                    return r.refused(
                        pointer(at, k.points_per_octave),
                        format!(
                            "gives {count} frequencies from {from} to {to} Hz, more than the \
                             {most} one request may take"
                        ),
                    );
                }
                grid::octaves(from, to, n as u32)
            }
        };
        Some(Frequencies { from, to, values })
    }
}
