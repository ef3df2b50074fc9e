//! `POST /v1/damage-spectrum`: the fatigue damage spectrum and the extreme response spectrum
//! of an environment, and the test PSD as severe in a given time.

use crate::api::analysis::{self, Analysis};
use crate::api::ctx::Ctx;
use crate::api::inputs::frequencies::{Frequencies, SpectrumFrequencies};
use crate::api::inputs::psd::PsdInput;
use crate::api::request::body::JsonBody;
use crate::api::request::declare::{Column, check_pairs, path, request};
use crate::api::request::input::Reader;
use crate::api::request::pointer::pointer;
use crate::api::response::answer;
use crate::api::response::body::json_response_sized;
use crate::api::response::csv::{Cells, Table};
use crate::api::response::error::{ApiError, ErrorResponses};
use crate::api::response::numbers::short;
use crate::api::response::plot::{Figure, Line, Panel, Values};
use crate::solver::fatigue;
use crate::solver::random::{self, Psd};
use crate::solver::shock::{Record, TableError};
use crate::solver::sine;
use crate::units::{STANDARD_GRAVITY, num};
use axum::response::Response;
use serde::Serialize;
use std::f64::consts::TAU;
use utoipa::ToSchema;

/// The Q of the oscillators when neither `damping_ratio` nor `q_factor` is given.
pub const DEFAULT_Q: f64 = 10.0;

/// Evaluations one request may take (about 5 s of one core), as the shock spectrum's and
/// random vibration's.
pub const MAX_EVALUATIONS: f64 = 1e8;

/// The lowest natural frequency of a record's spectrum, as a fraction of 1/T (below it the
/// exact solution loses digits; the shock spectrum's limit).
pub const LOWEST_FN_TIMES_DURATION: f64 = 1e-3;

/// A measured base acceleration, as a table: linear between its points, zero outside.
#[request(into = BaseRecord)]
#[derive(ToSchema)]
pub struct BaseRecordInput {
    /// Times, s (numbers, or strings with a unit): not decreasing (a repeated time is a jump),
    /// the last after the first; up to 100,000.
    #[field(quantity = TIME, limit = max_table_pairs)]
    #[schema(example = json!([0, 0.001, 0.002]), value_type = Vec<Qty>)]
    pub times: Column,
    /// Base accelerations at those times, m/s² (numbers, or strings such as "3 g").
    #[field(quantity = ACCELERATION, limit = max_table_pairs, record)]
    #[schema(example = json!([0, "3 g", "-2 g"]), value_type = Vec<Qty>)]
    pub accelerations: Column,
}

/// A measured base acceleration as the count takes it: a record, its pieces lines.
pub struct BaseRecord(Record);

impl BaseRecordInput {
    /// As many of each, times not decreasing, a record that lasts.
    fn validate(self, r: &mut Reader, at: &str, _: &Ctx) -> Option<BaseRecord> {
        let (k, t, a) = (Self::KEYS, &self.times.0, &self.accelerations.0);
        if !check_pairs(r, at, (k.times, t), (k.accelerations, a)) {
            return None;
        }
        match Record::new(t, a) {
            Ok(record) => Some(BaseRecord(record)),
            Err(TableError::NoDuration | TableError::TooShort) => {
                let (first, last) = (t.first().copied(), t.last().copied());
                r.error(
                    pointer(at, k.times),
                    format!(
                        "needs at least two times, the last after the first (a record lasts), \
                         got {} from {} to {} s",
                        t.len(),
                        num(first.unwrap_or(f64::NAN)),
                        num(last.unwrap_or(f64::NAN))
                    ),
                );
                None
            }
            Err(e) => {
                r.error(pointer(at, k.times), e.to_string());
                None
            }
        }
    }
}

/// A base sine, the oscillators in steady state.
#[request]
#[derive(ToSchema)]
pub struct SineEnvironment {
    /// Its frequency; a number is in Hz.
    /// Example: `80`.
    #[field(quantity = FREQUENCY, above = 0, required = "the sine's frequency")]
    pub frequency: f64,
    /// Its peak base acceleration, m/s² (or "2 g").
    /// Example: `"2 g"`.
    #[field(quantity = ACCELERATION, above = 0, required = "the sine's peak acceleration")]
    pub amplitude: f64,
    /// How long it lasts, s (or "30 min"): the exposure.
    /// Example: `"30 min"`.
    #[field(quantity = TIME, above = 0, required = "how long the sine lasts")]
    pub duration: f64,
}

/// A logarithmic sine sweep of constant peak acceleration, the oscillators in steady state.
#[request(validate)]
#[derive(ToSchema)]
pub struct SweepEnvironment {
    /// Where it starts; a number is in Hz.
    /// Example: `5`.
    #[field(quantity = FREQUENCY, above = 0, required = "the sweep's first frequency")]
    pub from: f64,
    /// Where it ends (above `from`); a number is in Hz.
    /// Example: `2000`.
    #[field(quantity = FREQUENCY, above = 0, required = "the sweep's last frequency")]
    pub to: f64,
    /// R, octaves a minute (1 to 4 in most specifications).
    /// Example: `1`.
    #[field(above = 0, max = 1e100, dimension = json!({"T": -1}), required = "the sweep rate, octaves a minute")]
    pub rate_octaves_per_min: f64,
    /// Its peak base acceleration, m/s² (or "1 g").
    /// Example: `"1 g"`.
    #[field(quantity = ACCELERATION, above = 0, required = "the sweep's peak acceleration")]
    pub amplitude: f64,
    /// Passes from `from` to `to` (or back): the exposure is sweeps·60·log₂(to/from)/R s.
    #[field(above = 0, max = 1e6, default = 1)]
    #[schema(example = 2, value_type = Option<f64>)]
    pub sweeps: f64,
}

impl SweepEnvironment {
    /// `to` above `from`.
    fn validate(&mut self, r: &mut Reader, at: &str, _: &Ctx) {
        if self.to <= self.from {
            r.error(
                pointer(at, Self::KEYS.to),
                format!(
                    "must be above from ({} Hz), got {} Hz",
                    num(self.from),
                    num(self.to)
                ),
            );
        }
    }

    /// The sweep as the solver takes it.
    fn sweep(&self) -> sine::Sweep {
        sine::Sweep {
            from: self.from,
            to: self.to,
            rate: self.rate_octaves_per_min,
            amplitude: self.amplitude,
            sweeps: self.sweeps,
        }
    }
}

/// Request of `POST /v1/damage-spectrum`.
#[request(into = DamageSpectrumInput, one_of(environment = Environment))]
#[derive(ToSchema)]
#[schema(example = json!({
    "psd": {"frequencies": [20, 80, 350, 2000],
            "values": ["0.01 g^2/Hz", "0.04 g^2/Hz", "0.04 g^2/Hz", "0.007 g^2/Hz"]},
    "duration": "1000 h",
    "natural_frequencies": {"from": 20, "to": 2000, "points_per_octave": 3},
    "fatigue_exponent": 8,
    "test_duration": "1 h"
}))]
pub struct DamageSpectrumRequest {
    /// The environment as a base-acceleration PSD (breakpoints, log-log between them); give
    /// one of `psd`, `record`, `sine`, `sine_sweep`.
    #[field(one_of = "environment")]
    pub psd: Option<PsdInput>,
    /// The environment as a measured base acceleration (a table, linear between its points);
    /// give one of `psd`, `record`, `sine`, `sine_sweep`.
    #[field(one_of = "environment")]
    pub record: Option<BaseRecord>,
    /// The environment as a base sine (its own duration is the exposure).
    #[field(one_of = "environment")]
    pub sine: Option<SineEnvironment>,
    /// The environment as a logarithmic sine sweep (its sweeps make the exposure).
    #[field(one_of = "environment")]
    pub sine_sweep: Option<SweepEnvironment>,
    /// The exposure, s (or "10 h", "3 min"): required with a PSD; a record's own length
    /// (last time − first) unless given, the damage scaled to it; left out with a sine (its
    /// own `duration`) or a sweep (its sweeps).
    /// Example: `"1000 h"`.
    #[field(quantity = TIME, above = 0)]
    pub duration: Option<f64>,
    /// The oscillators' natural frequencies (default 10 Hz to 2 kHz, 12 to the octave).
    #[field(default = json!({"from": 10, "to": 2000}))]
    #[schema(value_type = Option<SpectrumFrequencies>)]
    pub natural_frequencies: Frequencies,
    /// Damping ratio ζ of every oscillator; give this or `q_factor`.
    /// Example: `0.05`.
    #[field(quantity = DIMENSIONLESS, above = 0, below = 1, at_most_one = "damping")]
    pub damping_ratio: Option<f64>,
    /// Q = 1/(2ζ) of every oscillator; default 10.
    /// Example: `10`.
    #[field(quantity = DIMENSIONLESS, above = 0.5, max = 10_000, at_most_one = "damping")]
    pub q_factor: Option<f64>,
    /// b, the fatigue exponent of the damage z^b per cycle (the S–N curve's k when stress
    /// is proportional to z; 3–12 for metals).
    /// Example: `8`.
    #[field(quantity = DIMENSIONLESS, above = 0, max = 50, required = "the fatigue exponent b")]
    pub fatigue_exponent: f64,
    /// With it, the PSD that does the same damage in this time: the test as severe as the
    /// environment, s (or "1 h").
    /// Example: `"1 h"`.
    #[field(quantity = TIME, above = 0)]
    pub test_duration: Option<f64>,
}

/// A damage-spectrum request as its answer takes it.
pub struct DamageSpectrumInput {
    environment: Environment,
    /// The exposure, s.
    exposure: f64,
    /// The oscillators' natural frequencies, Hz.
    frequencies: Vec<f64>,
    /// Their damping ratio.
    zeta: f64,
    /// b.
    fatigue_exponent: f64,
    /// The test's duration, s, when given.
    test_duration: Option<f64>,
    /// The evaluations it takes.
    cost: u64,
}

impl DamageSpectrumRequest {
    /// The exposure, ζ, the frequencies within the environment, the cost within the limit.
    fn validate(self, r: &mut Reader, _: &str, _: &Ctx) -> Option<DamageSpectrumInput> {
        let k = Self::KEYS;
        let zeta = match (self.damping_ratio, self.q_factor) {
            (Some(z), _) => z,
            (None, Some(q)) => 1.0 / (2.0 * q),
            (None, None) => 1.0 / (2.0 * DEFAULT_Q),
        };
        let f = &self.natural_frequencies.values;
        let (exposure, evaluations) = match &self.environment {
            Environment::Psd(p) => {
                let Some(t) = self.duration else {
                    r.error(
                        path(&[k.duration]),
                        "required with a psd: the exposure, s (or \"1000 h\")",
                    );
                    return None;
                };
                let psd = p.psd();
                let per_system = 21.0 * 40.0 * (psd.segments() as f64 + 12.0);
                (t, per_system * f.len() as f64)
            }
            Environment::Record(BaseRecord(record)) => {
                let shock = record.shock();
                let own = shock.duration();
                let lowest = LOWEST_FN_TIMES_DURATION / own;
                if self.natural_frequencies.from < lowest * (1.0 - 1e-12) {
                    r.error(
                        path(&[k.natural_frequencies, SpectrumFrequencies::KEYS.from]),
                        format!(
                            "must be at least 0.001/T = {} Hz for this {} s record: far below \
                             1/T an oscillator sees the record as one impulse, and its exact \
                             response loses digits",
                            short(lowest),
                            short(own)
                        ),
                    );
                    return None;
                }
                // The exact response of each (as the shock spectrum's), and its count.
                let work: f64 = f
                    .iter()
                    .map(|hz| shock.cost_at(TAU * hz) + 2.0 * shock.pieces() as f64)
                    .sum();
                (self.duration.unwrap_or(own), work)
            }
            Environment::Sine(_) | Environment::SineSweep(_) if self.duration.is_some() => {
                let own = if matches!(self.environment, Environment::Sine(_)) {
                    format!("{}.{}", k.sine, SineEnvironment::KEYS.duration)
                } else {
                    let sk = SweepEnvironment::KEYS;
                    format!(
                        "{}'s {} and {}",
                        k.sine_sweep, sk.sweeps, sk.rate_octaves_per_min
                    )
                };
                r.error(
                    path(&[k.duration]),
                    format!("the exposure of a sine environment is {own}: leave duration out"),
                );
                return None;
            }
            Environment::Sine(s) => (s.duration, 4.0 * f.len() as f64),
            Environment::SineSweep(s) => {
                let t = s.sweep().duration();
                if !(t.is_finite() && t > 0.0) {
                    r.error(
                        path(&[k.sine_sweep, SweepEnvironment::KEYS.sweeps]),
                        format!("the sweep lasts {} s: no double", num(t)),
                    );
                    return None;
                }
                // The adaptive quadrature of each: some 16 pieces of 21 points at first.
                (t, 21.0 * 40.0 * 16.0 * f.len() as f64)
            }
        };
        if evaluations > MAX_EVALUATIONS {
            r.error(
                path(&[k.natural_frequencies]),
                format!(
                    "{} oscillators would take about {evaluations:.3e} evaluations, more than \
                     the {MAX_EVALUATIONS:.0e} one request may take: fewer natural frequencies, \
                     or a shorter record",
                    f.len()
                ),
            );
            return None;
        }
        Some(DamageSpectrumInput {
            environment: self.environment,
            exposure,
            frequencies: self.natural_frequencies.values,
            zeta,
            fatigue_exponent: self.fatigue_exponent,
            test_duration: self.test_duration,
            cost: evaluations as u64,
        })
    }
}

/// The fatigue damage spectrum.
#[answer]
#[derive(Debug, Serialize, ToSchema)]
pub struct Fds {
    /// Natural frequencies, Hz.
    #[schema(example = json!([20.0, 25.2, 31.7]))]
    #[unit("Hz")]
    pub frequency_hz: Vec<f64>,
    /// The damage over the exposure, unit-free (K = 1, C = 1: a cycle of amplitude z, m, does
    /// z^b); `null` where it is beyond the doubles (z^50 of a micrometre is 1e-300: a damage
    /// of 1e-400 is none): `log10_damage` has it always.
    #[schema(example = json!([1.2e-20, 3.4e-20, 8.0e-20]))]
    #[unit("m^{/fatigue_exponent}")]
    pub damage: Vec<Option<f64>>,
    /// log₁₀ of the damage, computed in logarithms: the damage of every oscillator, however
    /// far from the doubles (`null` where there is no damage: a record that leaves the
    /// oscillator at rest).
    #[schema(example = json!([-19.92, -19.47, -19.1]))]
    #[unit("log10(m^{/fatigue_exponent})")]
    pub log10_damage: Vec<Option<f64>>,
}

/// The extreme response spectrum.
#[answer]
#[derive(Debug, Serialize, ToSchema)]
pub struct Ers {
    /// Natural frequencies, Hz.
    #[schema(example = json!([20.0, 25.2, 31.7]))]
    #[unit("Hz")]
    pub frequency_hz: Vec<f64>,
    /// The largest relative displacement, m: σ_z·√(2·ln(ν₀⁺T)) for a PSD (`null` where
    /// ν₀⁺T ≤ 1), max|z| for a record, the steady-state amplitude (a/ωn²)·H(f/fn) for a sine,
    /// its largest over a sweep.
    #[schema(example = json!([0.0012, 0.0009, 0.0007]))]
    #[unit("m")]
    pub relative_displacement: Vec<Option<f64>>,
    /// ωn²·that, m/s².
    #[schema(example = json!([19.0, 22.5, 27.8]))]
    #[unit("m/s^2")]
    pub pseudo_acceleration: Vec<Option<f64>>,
}

/// The test PSD as severe as the environment over `test_duration`.
#[answer]
#[derive(Debug, Serialize, ToSchema)]
pub struct EquivalentPsd {
    /// Natural frequencies, Hz.
    #[schema(example = json!([20.0, 25.2, 31.7]))]
    #[unit("Hz")]
    pub frequency_hz: Vec<f64>,
    /// G(fn) = (32π³fn³/Q)·[D(fn)/(fn·T_test·2^(b/2)·Γ(1 + b/2))]^(2/b), (m/s²)²/Hz.
    #[schema(example = json!([4.1, 5.3, 6.0]))]
    #[unit("m^2/s^4/Hz")]
    pub acceleration: Vec<f64>,
    /// The same in g²/Hz.
    #[schema(example = json!([0.043, 0.055, 0.062]))]
    #[unit("gn^2/Hz")]
    pub acceleration_g2_hz: Vec<f64>,
}

/// Response of `POST /v1/damage-spectrum`.
#[answer]
#[derive(Debug, Serialize, ToSchema)]
pub struct DamageSpectrumResponse {
    /// ζ of every oscillator.
    #[schema(example = 0.05)]
    #[unit("1")]
    pub damping_ratio: f64,
    /// Q = 1/(2ζ).
    #[schema(example = 10.0)]
    #[unit("1")]
    pub q_factor: f64,
    /// b.
    #[schema(example = 8.0)]
    #[unit("1")]
    pub fatigue_exponent: f64,
    /// The exposure the damage is over, s.
    #[schema(example = 3.6e6)]
    #[unit("s")]
    pub duration_s: f64,
    /// The test's duration, s; `null` without one.
    #[schema(example = 3600.0)]
    #[unit("s")]
    pub test_duration_s: Option<f64>,
    /// The fatigue damage spectrum.
    pub fds: Fds,
    /// The extreme response spectrum.
    pub ers: Ers,
    /// With `test_duration`: the equivalent test PSD; else `null`.
    pub equivalent_psd: Option<EquivalentPsd>,
    /// What the spectra cannot say (a sweep too fast for an oscillator to follow); empty when
    /// nothing.
    #[schema(example = json!([]))]
    pub warnings: Vec<String>,
    /// For the figure: the environment's PSD breakpoints, if it is one.
    #[serde(skip)]
    #[schema(ignore)]
    pub environment: Option<(Vec<f64>, Vec<f64>)>,
    /// For the figure: one of the unit the environment's PSD was given in ((m/s²)²/Hz), and
    /// its name, when every breakpoint named the same one (`"0.04 g^2/Hz"`).
    #[serde(skip)]
    #[schema(ignore)]
    pub shown_in: (f64, Option<String>),
}

/// Fatigue damage spectrum, extreme response spectrum and the equivalent test PSD.
///
/// The damage an environment does to a family of oscillators (one per natural frequency, all
/// with the same Q), unit-free on their relative displacement, and their largest response:
/// from a base-acceleration PSD over an exposure (σ_z by exact integration, Rayleigh
/// amplitudes), or from a measured record (the exact response of each oscillator,
/// rainflow-counted). With a test duration, the PSD that does the same damage to each
/// oscillator in that time: how a field environment of years becomes a test of hours
/// (Lalanne, *Mechanical Vibration and Shock Analysis* vol. 5; Henderson & Piersol 1995).
#[utoipa::path(
    post,
    path = "/v1/damage-spectrum",
    tag = "analyses",
    request_body(content = DamageSpectrumRequest, content_type = "application/json"),
    responses(
        (status = 200, description = "The FDS, the ERS and with a test duration the equivalent PSD. With `Accept: text/csv` (or `format=csv`): the three as columns; with `Accept: image/svg+xml` (or `format=svg`): the FDS, and the equivalent PSD over the environment's, on log-log axes.",
         content((DamageSpectrumResponse = "application/json"), (String = "text/csv"), (String = "image/svg+xml"))),
        ErrorResponses
    )
)]
pub async fn damage_spectrum(body: JsonBody) -> Result<Response, ApiError> {
    analysis::post::<DamageSpectrum>(body).await
}

/// `/v1/damage-spectrum`.
pub struct DamageSpectrum;

impl Analysis for DamageSpectrum {
    const NAME: &'static str = "damage-spectrum";
    const SUMMARY: &'static [(&'static str, &'static str)] = &[
        ("/duration_s", "exposure [s]"),
        ("/test_duration_s", "test [s]"),
        ("/q_factor", "Q"),
        ("/fatigue_exponent", "b"),
    ];
    const TABLES: bool = true;
    const MIN_BODY_BYTES: usize = crate::api::config::TABLE_MAX_BODY_BYTES;
    type Request = DamageSpectrumRequest;

    fn cost(request: &DamageSpectrumInput) -> u64 {
        request.cost
    }

    type Answer = DamageSpectrumResponse;

    fn solve(request: DamageSpectrumInput) -> Result<DamageSpectrumResponse, ApiError> {
        let (zeta, exposure) = (request.zeta, request.exposure);
        let mut warnings = Vec::new();
        let (q, b) = (1.0 / (2.0 * zeta), request.fatigue_exponent);
        let keys = DamageSpectrumRequest::KEYS;
        let f = request.frequencies;
        // Each oscillator's damage by its logarithm (z^b leaves the doubles where the
        // response does not), and its largest response.
        let (ln_damage, extreme, environment, shown_in) = match &request.environment {
            Environment::Psd(p) => {
                let psd: Psd = p.psd();
                let mut ln_damage = Vec::with_capacity(f.len());
                let mut extreme = Vec::with_capacity(f.len());
                for (i, &hz) in f.iter().enumerate() {
                    crate::solver::cancel::check(i)?;
                    let r = random::response(&psd, hz, zeta);
                    // ν₀⁺ of z: √(∫(2πf)²|H_z|²G df / ∫|H_z|²G df)/(2π).
                    let nu = r.displacement_zero_crossing_rate();
                    let (ln_sigma, sigma) = (r.ln_displacement_rms(), r.displacement_rms());
                    if !(ln_sigma.is_finite() && nu.is_finite() && nu > 0.0 && sigma > 0.0) {
                        return Err(ApiError::field(
                            path(&[keys.natural_frequencies]),
                            format!(
                                "the oscillator at {} Hz, {} from this environment's band ({} to \
                                 {} Hz), has a response beyond the doubles: natural frequencies \
                                 nearer the band",
                                short(hz),
                                if hz > psd.band().1 {
                                    "far above"
                                } else {
                                    "far below"
                                },
                                short(psd.band().0),
                                short(psd.band().1)
                            ),
                        ));
                    }
                    ln_damage.push(fatigue::ln_narrowband_damage(ln_sigma, nu, exposure, b));
                    extreme.push(fatigue::extreme_response(sigma, nu, exposure));
                }
                (
                    ln_damage,
                    extreme,
                    Some((p.frequencies.0.clone(), p.values.0.clone())),
                    p.values.as_given(),
                )
            }
            Environment::Record(BaseRecord(record)) => {
                let omegas: Vec<f64> = f.iter().map(|hz| TAU * hz).collect();
                let spectrum = fatigue::record_spectrum(record, &omegas, zeta, b)?;
                let ln_scale = (exposure / record.shock().duration()).ln();
                (
                    spectrum.iter().map(|(d, _)| d + ln_scale).collect(),
                    spectrum.iter().map(|(_, z)| Some(*z)).collect(),
                    None,
                    (1.0, None),
                )
            }
            Environment::Sine(s) => {
                let (d, z): (Vec<f64>, Vec<Option<f64>>) = f
                    .iter()
                    .map(|&hz| {
                        let (d, z) = sine::sine(hz, zeta, b, s.frequency, s.amplitude, s.duration);
                        (d, Some(z))
                    })
                    .unzip();
                (d, z, None, (1.0, None))
            }
            Environment::SineSweep(s) => {
                let sweep = s.sweep();
                let mut d = Vec::with_capacity(f.len());
                let mut z = Vec::with_capacity(f.len());
                let mut fast = Vec::new();
                for (i, &hz) in f.iter().enumerate() {
                    crate::solver::cancel::check(i)?;
                    let (ln_d, peak) = sine::sweep(hz, zeta, b, &sweep);
                    d.push(ln_d);
                    z.push(Some(peak));
                    if let Some(n) = sine::sweep_cycles_in_band(hz, zeta, &sweep)
                        && n < q
                    {
                        fast.push((hz, n));
                    }
                }
                if let (Some(first), Some(last)) = (fast.first(), fast.last()) {
                    warnings.push(format!(
                        "the sweep crosses the half-power band of the oscillators from {} to {} \
                         Hz in {} to {} cycles, fewer than Q = {} it takes to respond: their \
                         damage and extreme response are steady state's, more than the sweep \
                         gives them (a slower sweep)",
                        short(first.0),
                        short(last.0),
                        short(first.1),
                        short(last.1),
                        short(q)
                    ));
                }
                (d, z, None, (1.0, None))
            }
        };
        let ln_max = f64::MAX.ln();
        let damage: Vec<Option<f64>> = ln_damage
            .iter()
            .map(|&l| {
                if l == f64::NEG_INFINITY {
                    Some(0.0)
                } else {
                    // A double only in the normal range (a subnormal has lost its digits).
                    (l.abs() < ln_max - 1.0).then(|| l.exp())
                }
            })
            .collect();
        let log10_damage = ln_damage
            .iter()
            .map(|&l| l.is_finite().then(|| l / std::f64::consts::LN_10))
            .collect();
        let equivalent_psd = match request.test_duration {
            Some(t) => {
                let mut g = Vec::with_capacity(f.len());
                for (&hz, &d) in f.iter().zip(&ln_damage) {
                    let ln_g = fatigue::ln_equivalent_psd(hz, q, b, d, t);
                    if d == f64::NEG_INFINITY {
                        g.push(0.0);
                    } else if ln_g.abs() < ln_max - 1.0 {
                        g.push(ln_g.exp());
                    } else {
                        return Err(ApiError::field(
                            path(&[keys.test_duration]),
                            format!(
                                "the test PSD as severe in {} s is e^{} (m/s²)²/Hz at {} Hz, \
                                 beyond the doubles: with the exponent b = {} the damage ratio of \
                                 the exposure to the test is raised to 2/b = {}; a test nearer the \
                                 exposure's length, or a larger exponent",
                                short(t),
                                short(ln_g),
                                short(hz),
                                short(b),
                                short(2.0 / b)
                            ),
                        ));
                    }
                }
                Some(EquivalentPsd {
                    frequency_hz: f.clone(),
                    acceleration_g2_hz: g
                        .iter()
                        .map(|v| v / (STANDARD_GRAVITY * STANDARD_GRAVITY))
                        .collect(),
                    acceleration: g,
                })
            }
            None => None,
        };
        let pseudo: Vec<Option<f64>> = f
            .iter()
            .zip(&extreme)
            .map(|(hz, z)| z.map(|z| (TAU * hz).powi(2) * z))
            .collect();
        if let Some(i) = pseudo
            .iter()
            .position(|p| p.is_some_and(|p| !p.is_finite()))
        {
            return Err(ApiError::field(
                path(&[keys.natural_frequencies]),
                format!(
                    "the pseudo acceleration ωn²·z at {} Hz is beyond the doubles: lower natural \
                     frequencies",
                    short(f[i])
                ),
            ));
        }
        Ok(DamageSpectrumResponse {
            damping_ratio: zeta,
            q_factor: q,
            fatigue_exponent: b,
            duration_s: exposure,
            test_duration_s: request.test_duration,
            fds: Fds {
                frequency_hz: f.clone(),
                damage,
                log10_damage,
            },
            ers: Ers {
                frequency_hz: f,
                relative_displacement: extreme,
                pseudo_acceleration: pseudo,
            },
            equivalent_psd,
            warnings,
            environment,
            shown_in,
        })
    }

    fn json(
        answer: DamageSpectrumResponse,
        _: crate::api::ctx::Slot,
    ) -> Result<Response, ApiError> {
        let floats = 8 * answer.fds.frequency_hz.len();
        json_response_sized(&answer, floats)
    }

    fn figure(answer: &DamageSpectrumResponse) -> Option<Figure<'_>> {
        let f = &answer.fds.frequency_hz;
        // The damage on log axes where every value is a double; else its log₁₀ (a damage of
        // 1e-400 has no point on a log axis of doubles).
        let whole = answer.fds.damage.iter().all(Option::is_some);
        let mut panels = vec![if whole {
            Panel::single(
                "damage (unit-free)",
                true,
                Line {
                    name: "fatigue damage spectrum",
                    x: f,
                    y: Values::Optional(&answer.fds.damage),
                },
            )
        } else {
            Panel::single(
                "log₁₀ damage (unit-free)",
                false,
                Line {
                    name: "fatigue damage spectrum",
                    x: f,
                    y: Values::Optional(&answer.fds.log10_damage),
                },
            )
        }];
        if let Some(e) = &answer.equivalent_psd {
            // In the environment's unit, where it gave one (g²/Hz).
            let (by, unit) = &answer.shown_in;
            let shown = |values| Values::Divided {
                values,
                by: *by,
                points: false,
            };
            let mut lines = vec![Line {
                name: "equivalent test PSD",
                x: &e.frequency_hz,
                y: shown(&e.acceleration),
            }];
            if let Some((ef, eg)) = &answer.environment {
                lines.push(Line {
                    name: "environment PSD",
                    x: ef,
                    y: shown(eg),
                });
            }
            panels.push(Panel {
                y_label: format!(
                    "acceleration PSD [{}]",
                    unit.as_deref().unwrap_or("(m/s²)²/Hz")
                )
                .into(),
                y_log: true,
                lines,
                verticals: Vec::new(),
                horizontals: Vec::new(),
            });
        }
        Some(Figure {
            title: format!(
                "Fatigue damage spectrum (Q = {}, b = {}, {} s{})",
                short(answer.q_factor),
                short(answer.fatigue_exponent),
                short(answer.duration_s),
                answer
                    .test_duration_s
                    .map_or(String::new(), |t| format!("; test of {} s", short(t)))
            ),
            x_label: "natural frequency [Hz]",
            x_log: true,
            panels,
        })
    }

    fn table(answer: DamageSpectrumResponse) -> Option<Table> {
        let mut header = vec![
            "frequency_hz",
            "damage",
            "ers_relative_displacement_m",
            "ers_pseudo_acceleration_m_s2",
        ];
        let mut columns = vec![
            Cells::Numbers(answer.fds.frequency_hz),
            Cells::Optional(answer.fds.damage),
            Cells::Optional(answer.ers.relative_displacement),
            Cells::Optional(answer.ers.pseudo_acceleration),
        ];
        if let Some(e) = answer.equivalent_psd {
            header.extend(["equivalent_psd_m2_s4_hz", "equivalent_psd_g2_hz"]);
            columns.extend([
                Cells::Numbers(e.acceleration),
                Cells::Numbers(e.acceleration_g2_hz),
            ]);
        }
        // Last, so that the columns before it keep their places.
        header.push("log10_damage");
        columns.push(Cells::Optional(answer.fds.log10_damage));
        Some(Table { header, columns })
    }
}
