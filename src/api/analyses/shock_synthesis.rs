//! `POST /v1/shock-synthesis`: a shock pulse whose SRS meets a specification, for a shaker.

use crate::api::analysis::{self, Analysis, Scales};
use crate::api::ctx::{Ctx, Slot};
use crate::api::inputs::psd::breakpoints;
use crate::api::request::body::JsonBody;
use crate::api::request::declare::{Column, path, request, solver_names};
use crate::api::request::input::Reader;
use crate::api::request::pointer::pointer;
use crate::api::response::answer;
use crate::api::response::body::json_response_sized;
use crate::api::response::csv::Table;
use crate::api::response::error::{ApiError, ErrorResponses};
use crate::api::response::numbers::short;
use crate::api::response::plot::{Figure, Line, Panel, Values};
use crate::solver::wavelets::{self, Component, Method, Pulse, PulseError, PulseSpec};
use crate::units::num;
use axum::response::Response;
use serde::Serialize;
use utoipa::ToSchema;

/// The Q of the oscillators when neither `damping_ratio` nor `q_factor` is given.
pub const DEFAULT_Q: f64 = 10.0;

/// The default sample rate over the specification's highest frequency.
pub const DEFAULT_RATE_FACTOR: f64 = 10.0;

/// The default duration times the specification's lowest frequency: two periods, room for
/// the lowest wavelet's three half-sines (1.5/f).
pub const DEFAULT_DURATION_PERIODS: f64 = 2.0;

/// Evaluations one request may take (some 5 s of one core), as the shock spectrum's.
pub const MAX_EVALUATIONS: f64 = 1e8;

/// The lowest frequency of the specification times the duration (below it an oscillator sees
/// the pulse as one impulse, and its exact response loses digits: the shock spectrum's limit).
pub const LOWEST_FN_TIMES_DURATION: f64 = 1e-3;

solver_names!(
    /// The methods.
    MethodName for Method,
    "`wavelets` (default: odd half-sine-modulated sines, each at rest at both ends) or `damped_sines` (decaying sines with two compensating sines over the pulse)."
);

/// The target maximax absolute-acceleration SRS by breakpoints.
#[request(validate)]
#[derive(ToSchema)]
pub struct SrsSpecInput {
    /// Breakpoint frequencies, Hz (numbers, or strings with a unit): at least two, > 0,
    /// increasing, within ten decades; up to 10,000.
    #[field(quantity = FREQUENCY, max_items = 10_000)]
    #[schema(example = json!([10, 2000, 10000]), value_type = Vec<Qty>)]
    pub frequencies: Column,
    /// The SRS at each, m/s² (or strings such as "1000 g"), > 0: log-log between them.
    #[field(quantity = ACCELERATION, max_items = 10_000)]
    #[schema(example = json!(["10 g", "1000 g", "1000 g"]), value_type = Vec<Qty>)]
    pub values: Column,
}

impl SrsSpecInput {
    /// Increasing frequencies above 0, values above 0, a band of at most ten decades.
    fn validate(&mut self, r: &mut Reader, at: &str, _: &Ctx) {
        let (k, f, g) = (Self::KEYS, &self.frequencies.0, &self.values.0);
        if !breakpoints(r, at, (k.frequencies, f), (k.values, g)) {
            return;
        }
        let item = |key: &str, i: usize| pointer(&pointer(at, key), &i.to_string());
        if f[0] <= 0.0 {
            r.error(
                item(k.frequencies, 0),
                format!(
                    "must be greater than 0 (log-log interpolation), got {}",
                    num(f[0])
                ),
            );
        } else if wavelets::check_frequencies(f[0], f[f.len() - 1]).is_none() {
            r.error(
                pointer(at, k.frequencies),
                format!(
                    "spans {} to {} Hz, more than ten decades ({} third octaves): split the \
                     specification",
                    num(f[0]),
                    num(f[f.len() - 1]),
                    wavelets::MAX_CHECKS
                ),
            );
        }
        if let Some(i) = g.iter().position(|v| *v <= 0.0) {
            r.error(
                item(k.values, i),
                format!(
                    "must be greater than 0 (log-log interpolation), got {}",
                    num(g[i])
                ),
            );
        }
    }
}

/// The tolerance about the target, dB.
#[request]
#[derive(ToSchema)]
pub struct ToleranceInput {
    /// How far below the target the achieved SRS may be, dB.
    #[field(min = -40, below = 0, default = -1.5)]
    #[schema(example = -1.5, value_type = Option<f64>)]
    pub lower: f64,
    /// How far above it, dB.
    #[field(above = 0, max = 40, default = 3.0)]
    #[schema(example = 3.0, value_type = Option<f64>)]
    pub upper: f64,
}

/// Request of `POST /v1/shock-synthesis`.
#[request(into = ShockSynthesisInput)]
#[derive(ToSchema)]
#[schema(example = json!({
    "srs": {"frequencies": [500, 2000], "values": ["50 g", "200 g"]},
    "duration": "10 ms"
}))]
pub struct ShockSynthesisRequest {
    /// The specification: a maximax absolute-acceleration SRS by breakpoints, log-log between
    /// them; the pulse is checked at every base-10 third-octave centre of its band.
    #[field(required = "{\"frequencies\": [...], \"values\": [...]}, the SRS's breakpoints")]
    pub srs: SrsSpecInput,
    /// Damping ratio ζ of the SRS's oscillators; give this or `q_factor`.
    /// Example: `0.05`.
    #[field(quantity = DIMENSIONLESS, above = 0, below = 1, at_most_one = "damping")]
    pub damping_ratio: Option<f64>,
    /// Q = 1/(2ζ) of the SRS's oscillators (10 when neither is given).
    /// Example: `10`.
    #[field(quantity = DIMENSIONLESS, above = 0.5, max = 10_000, at_most_one = "damping")]
    pub q_factor: Option<f64>,
    /// Samples per second, Hz; above twice the specification's highest frequency. Default:
    /// 10 times it.
    /// Example: `50000`.
    #[field(quantity = FREQUENCY, above = 0)]
    pub sample_rate: Option<f64>,
    /// The longest the pulse may last, s (or "50 ms"). Default: 2/f at the specification's
    /// lowest frequency (room for its wavelet's three half-sines, 1.5/f).
    /// Example: `"50 ms"`.
    #[field(quantity = TIME, above = 0)]
    pub duration: Option<f64>,
    /// `wavelets` (default) or `damped_sines`.
    #[field(default = "wavelets")]
    #[schema(example = "wavelets", value_type = Option<MethodName>)]
    pub method: Method,
    /// The tolerance about the target (default −1.5/+3 dB, as MIL-STD-810H Method 516 states).
    #[field(default = json!({"lower": -1.5, "upper": 3}))]
    #[schema(value_type = Option<ToleranceInput>)]
    pub tolerance_db: ToleranceInput,
    /// With a seed, the components start at random instants (ChaCha20 from it: the same
    /// pulse on every machine) that keep them in the duration, which lowers the peaks; without
    /// one, wavelets are centred in the duration and damped sines start at 0.
    #[schema(example = 1, value_type = Option<u64>)]
    pub seed: Option<u64>,
    /// The most iterations on the amplitudes.
    #[field(min = 0, max = 200, default = 20)]
    #[schema(example = 20, value_type = Option<u64>)]
    pub max_iterations: u64,
}

/// A pulse request as the solver takes it.
pub struct ShockSynthesisInput {
    frequencies: Vec<f64>,
    values: Vec<f64>,
    zeta: f64,
    sample_rate: f64,
    duration: f64,
    method: Method,
    tolerance_db: (f64, f64),
    seed: Option<u64>,
    max_iterations: u32,
    cost: f64,
    /// One of the unit the SRS was given in, and its name, for the figure.
    shown_in: (f64, Option<String>),
}

impl ShockSynthesisRequest {
    /// ζ, the sample rate above twice the band, a duration that holds a component and fits
    /// the series limit, the cost within the limit.
    fn validate(self, r: &mut Reader, _: &str, ctx: &Ctx) -> Option<ShockSynthesisInput> {
        let k = Self::KEYS;
        let zeta = match (self.damping_ratio, self.q_factor) {
            (Some(z), _) => z,
            (None, Some(q)) => 1.0 / (2.0 * q),
            (None, None) => 1.0 / (2.0 * DEFAULT_Q),
        };
        let shown_in = self.srs.values.as_given();
        let (f, g) = (self.srs.frequencies.0, self.srs.values.0);
        let (lo, hi) = (f[0], f[f.len() - 1]);
        let checks = wavelets::check_frequencies(lo, hi)?;
        let fs = self.sample_rate.unwrap_or(DEFAULT_RATE_FACTOR * hi);
        if fs <= 2.0 * hi {
            return r.refused(
                path(&[k.sample_rate]),
                format!(
                    "must be above twice the specification's highest frequency ({} Hz), got {} Hz",
                    num(2.0 * hi),
                    num(fs)
                ),
            );
        }
        let given = self.duration.is_some();
        let duration = self.duration.unwrap_or(DEFAULT_DURATION_PERIODS / lo);
        let said = if given {
            format!("{} s", num(duration))
        } else {
            format!(
                "the default duration, 2/f at {} Hz, {} s,",
                num(lo),
                num(duration)
            )
        };
        let most = ctx.limits.max_series_points;
        let points = wavelets::points(duration, fs);
        if points as f64 > most as f64 {
            return r.refused(
                path(&[k.duration]),
                format!(
                    "{said} at {} Hz is {points} samples, more than the {most} a series may \
                     have: a shorter pulse or a lower sample rate",
                    num(fs)
                ),
            );
        }
        if duration * lo < LOWEST_FN_TIMES_DURATION {
            return r.refused(
                path(&[k.duration]),
                format!(
                    "{said} is at least 0.001/f at the lowest frequency ({} Hz) for the \
                     SRS's exact solution; got {}",
                    num(LOWEST_FN_TIMES_DURATION / lo),
                    num(duration)
                ),
            );
        }
        let top = checks[checks.len() - 1];
        if self.method == Method::Wavelets && 2.0 * top * duration < 3.0 {
            return r.refused(
                path(&[k.duration]),
                format!(
                    "{said} holds no wavelet: three half-sines at the highest frequency checked \
                     ({} Hz) last {} s",
                    short(top),
                    short(1.5 / top)
                ),
            );
        }
        let iterations = self.max_iterations as u32;
        let cost = wavelets::pulse_cost(&checks, fs, duration, iterations);
        if cost > MAX_EVALUATIONS {
            return r.refused(
                path(&[k.max_iterations]),
                format!(
                    "{} iterations of {points} samples checked at {} frequencies are about {} \
                     evaluations, more than the {} one request may take: fewer iterations, a \
                     shorter pulse or a lower sample rate",
                    iterations,
                    checks.len(),
                    short(cost),
                    short(MAX_EVALUATIONS)
                ),
            );
        }
        Some(ShockSynthesisInput {
            frequencies: f,
            values: g,
            zeta,
            sample_rate: fs,
            duration,
            method: self.method,
            tolerance_db: (self.tolerance_db.lower, self.tolerance_db.upper),
            seed: self.seed,
            max_iterations: iterations,
            cost,
            shown_in,
        })
    }
}

/// The pulse, sampled at t_n = n/fs from rest.
#[answer]
#[derive(Debug, Serialize, ToSchema)]
pub struct PulseSeries {
    /// Time, s.
    #[schema(example = json!([0.0, 0.00002, 0.00004]))]
    #[unit("s")]
    pub time_s: Vec<f64>,
    /// Base acceleration, m/s².
    #[schema(example = json!([0.0, 12.1, -40.3]))]
    #[unit("m/s^2")]
    pub acceleration: Vec<f64>,
    /// Velocity, m/s: the acceleration's exact integral from rest (each component's in
    /// closed form).
    #[schema(example = json!([0.0, 0.0001, 0.0003]))]
    #[unit("m/s")]
    pub velocity: Vec<f64>,
    /// Displacement, m, likewise.
    #[schema(example = json!([0.0, 1e-9, 5e-9]))]
    #[unit("m")]
    pub displacement: Vec<f64>,
}

/// One component of the pulse.
#[answer]
#[derive(Debug, Serialize, ToSchema)]
pub struct PulseComponent {
    /// Its frequency (a target frequency), Hz.
    #[schema(example = 100.0)]
    #[unit("Hz")]
    pub frequency_hz: f64,
    /// Its peak amplitude A, m/s².
    #[schema(example = 57.3)]
    #[unit("m/s^2")]
    pub amplitude: f64,
    /// When it starts, s.
    #[schema(example = 0.0175)]
    #[unit("s")]
    pub delay_s: f64,
    /// A wavelet's half-sines N (odd, ≥ 3): A·sin(2πfτ/N)·sin(2πfτ) for N/(2f) s; null for a
    /// damped sine.
    #[schema(example = 3)]
    #[unit("1")]
    pub half_sines: Option<u64>,
    /// A damped sine's decay ζ: A·e^(−ζ·2πfτ)·sin(2πfτ) to the pulse's end; null for a
    /// wavelet.
    #[schema(example = json!(null))]
    #[unit("1")]
    pub damping_ratio: Option<f64>,
}

/// The two sines that bring a pulse of damped sines to rest at its end T: c₁·sin(πt/T) +
/// c₂·sin(2πt/T).
#[answer]
#[derive(Debug, Serialize, ToSchema)]
pub struct PulseCompensation {
    /// c₁, m/s².
    #[schema(example = -1.2)]
    #[unit("m/s^2")]
    pub half_sine: f64,
    /// c₂, m/s².
    #[schema(example = 0.4)]
    #[unit("m/s^2")]
    pub full_sine: f64,
    /// T, s.
    #[schema(example = 0.05)]
    #[unit("s")]
    pub length_s: f64,
}

/// The pulse's SRS against the specification at each frequency checked.
#[answer]
#[derive(Debug, Serialize, ToSchema)]
pub struct SrsCheck {
    /// The frequencies checked: the base-10 third-octave centres of the band, Hz.
    #[schema(example = json!([100.0, 125.9, 158.5]))]
    #[unit("Hz")]
    pub frequency_hz: Vec<f64>,
    /// The specification there, m/s².
    #[schema(example = json!([196.1, 246.9, 310.9]))]
    #[unit("m/s^2")]
    pub target: Vec<f64>,
    /// The service's exact maximax SRS of the series returned (linear between its samples),
    /// m/s².
    #[schema(example = json!([199.0, 251.0, 305.0]))]
    #[unit("m/s^2")]
    pub achieved: Vec<f64>,
    /// 20·log₁₀(achieved/target), dB.
    #[schema(example = json!([0.13, 0.14, -0.17]))]
    #[unit("1")]
    pub error_db: Vec<f64>,
}

/// Response of `POST /v1/shock-synthesis`.
#[answer]
#[derive(Debug, Serialize, ToSchema)]
pub struct ShockSynthesisResponse {
    /// How the pulse was built: `wavelets` or `damped_sines`.
    #[schema(example = "wavelets")]
    pub method: &'static str,
    /// ζ of the SRS's oscillators.
    #[schema(example = 0.05)]
    #[unit("1")]
    pub damping_ratio: f64,
    /// Samples per second, Hz.
    #[schema(example = 50000.0)]
    #[unit("Hz")]
    pub sample_rate_hz: f64,
    /// Samples in the series.
    #[schema(example = 2501)]
    #[unit("1")]
    pub points: u64,
    /// The series.
    pub series: PulseSeries,
    /// The components, one per frequency checked that the duration holds.
    pub components: Vec<PulseComponent>,
    /// The compensating sines of `damped_sines` (null for wavelets, each at rest on its own).
    pub compensation: Option<PulseCompensation>,
    /// The check.
    pub srs_check: SrsCheck,
    /// Whether every frequency checked is within the tolerance.
    #[schema(example = true)]
    pub within_tolerance: bool,
    /// Iterations on the amplitudes taken.
    #[schema(example = 6)]
    #[unit("1")]
    pub iterations: u64,
    /// Largest |acceleration|, m/s².
    #[schema(example = 1520.0)]
    #[unit("m/s^2")]
    pub peak_acceleration: f64,
    /// Largest |velocity|, m/s.
    #[schema(example = 0.6)]
    #[unit("m/s")]
    pub peak_velocity: f64,
    /// Largest |displacement|, m.
    #[schema(example = 0.002)]
    #[unit("m")]
    pub peak_displacement: f64,
    /// Velocity at the last sample, m/s (0: the pulse ends at rest).
    #[schema(example = 0.0)]
    #[unit("m/s")]
    pub final_velocity: f64,
    /// Displacement at the last sample, m (likewise).
    #[schema(example = 0.0)]
    #[unit("m")]
    pub final_displacement: f64,
    /// Why the specification is not met, or what to watch, in words (empty when nothing).
    #[schema(example = json!([]))]
    pub warnings: Vec<String>,
    /// For the figure.
    #[serde(skip)]
    #[schema(ignore)]
    pub drawn: Drawn,
}

/// What the figure draws besides the answer's numbers.
#[derive(Debug)]
pub struct Drawn {
    /// The specification's breakpoints, Hz and m/s².
    breakpoints: (Vec<f64>, Vec<f64>),
    /// One of the unit the SRS was given in, and its name.
    shown_in: (f64, Option<String>),
    /// The target at the frequencies checked at the tolerance's lower and upper edges, m/s².
    band: [Vec<f64>; 2],
}

/// A shock pulse from an SRS specification.
///
/// A sum of wavelets (Irvine; Smallwood), each A·sin(2πfτ/N)·sin(2πfτ) over N odd half-sines,
/// at rest at both ends, or of damped sines with two compensating sines (Smallwood and Nord),
/// one per base-10 third-octave centre of the specification's band, the amplitudes iterated
/// by (target/achieved)^0.8 until the service's exact maximax SRS of the sampled series is
/// within the tolerance at every frequency, or the iterations run out. A specification the
/// pulse cannot meet (a duration too short for its lowest frequencies, a sample rate too low
/// for its highest) is answered `within_tolerance: false`, with the reason in `warnings`.
#[utoipa::path(
    post,
    path = "/v1/shock-synthesis",
    tag = "analyses",
    request_body(content = ShockSynthesisRequest, content_type = "application/json"),
    responses(
        (status = 200, description = "The pulse and its check. With `Accept: text/csv` (or `format=csv`): the series (time, acceleration, velocity, displacement) as CSV, one header row with units; with `Accept: image/svg+xml` (or `format=svg`): the pulse's SRS over the specification and its tolerance band on log-log axes.",
         content((ShockSynthesisResponse = "application/json"), (String = "text/csv"), (String = "image/svg+xml"))),
        ErrorResponses
    )
)]
pub async fn shock_synthesis(body: JsonBody) -> Result<Response, ApiError> {
    analysis::post::<ShockSynthesis>(body).await
}

/// Why the pulse misses, for `warnings`.
fn misses(input: &ShockSynthesisInput, p: &Pulse) -> Vec<String> {
    let mut out = Vec::new();
    let (lower, upper) = input.tolerance_db;
    let (lo, hi) = (
        input.frequencies[0],
        input.frequencies[input.frequencies.len() - 1],
    );
    if let (Some(first), Some(last)) = (p.unheld_hz.first(), p.unheld_hz.last()) {
        out.push(format!(
            "{} s holds no wavelet from {} to {} Hz (three half-sines last 1.5/f): the SRS \
             there rests on the others; {} s would hold one at {} Hz",
            num(input.duration),
            short(*first),
            short(*last),
            short(1.5 / first),
            short(*first)
        ));
    }
    let per_cycle = input.sample_rate / hi;
    if per_cycle < DEFAULT_RATE_FACTOR {
        out.push(format!(
            "{} samples a cycle at {} Hz: the sampled pulse's SRS there is the table's, linear \
             between samples (10 or more a cycle keep it close to the components')",
            short(per_cycle),
            num(hi)
        ));
    }
    if p.within_tolerance {
        return out;
    }
    let errors: Vec<(f64, f64)> = p
        .check_hz
        .iter()
        .zip(p.achieved.iter().zip(&p.target))
        .map(|(f, (a, t))| (*f, 20.0 * (a / t).log10()))
        .filter(|(_, e)| !(*e >= lower && *e <= upper))
        .collect();
    let shown: Vec<String> = errors
        .iter()
        .take(6)
        .map(|(f, e)| format!("{} Hz ({:+.2} dB)", short(*f), e))
        .collect();
    let more = if errors.len() > shown.len() {
        format!(" and {} more", errors.len() - shown.len())
    } else {
        String::new()
    };
    let short_of = DEFAULT_DURATION_PERIODS / input.duration;
    let why = if errors.iter().all(|(f, _)| *f < short_of) {
        format!(
            "below {} Hz (2/duration) a pulse of {} s that ends at rest cannot give the SRS asked: \
             a longer duration ({} s holds two periods at {} Hz)",
            short(short_of),
            num(input.duration),
            short(2.0 / lo),
            num(lo)
        )
    } else if p.iterations >= input.max_iterations {
        format!(
            "the {} iterations ran out (max_iterations); more, a longer duration, a seed (other \
             delays) or the other method may meet it",
            p.iterations
        )
    } else {
        "the amplitudes stopped improving".to_string()
    };
    out.push(format!(
        "not within {:+}/{:+} dB at {} of {} frequencies: {}{more}; {why}",
        lower,
        upper,
        errors.len(),
        p.check_hz.len(),
        shown.join(", ")
    ));
    out
}

/// `/v1/shock-synthesis`.
pub struct ShockSynthesis;

impl Analysis for ShockSynthesis {
    const NAME: &'static str = "shock-synthesis";
    const TABLES: bool = true;
    const SCALES: Option<Scales> = Some(Scales {
        axes: &["M", "L"],
        fields: &[],
        why: "the pulse is checked at IEC 61260's third-octave centres at base-10 frequencies \
              in Hz (1000·10^(k/10)): which frequencies there are, and so the components, \
              follow the mass and the length, not the time",
    });
    const SUMMARY: &'static [(&'static str, &'static str)] = &[
        ("/within_tolerance", "within tolerance"),
        ("/iterations", "iterations"),
        ("/peak_acceleration", "peak acceleration [m/s²]"),
        ("/peak_velocity", "peak velocity [m/s]"),
        ("/peak_displacement", "peak displacement [m]"),
    ];
    type Request = ShockSynthesisRequest;

    fn cost(input: &ShockSynthesisInput) -> u64 {
        input.cost as u64
    }

    type Answer = ShockSynthesisResponse;

    fn solve(input: ShockSynthesisInput) -> Result<ShockSynthesisResponse, ApiError> {
        let spec = PulseSpec {
            frequencies: &input.frequencies,
            values: &input.values,
            zeta: input.zeta,
            sample_rate: input.sample_rate,
            duration: input.duration,
            tolerance_db: input.tolerance_db,
            max_iterations: input.max_iterations,
            method: input.method,
            seed: input.seed,
        };
        let p = wavelets::pulse(&spec).map_err(|e| match e {
            PulseError::TooShort => ApiError::field(
                path(&[ShockSynthesisRequest::KEYS.duration]),
                format!("{} s holds no wavelet", num(input.duration)),
            ),
            PulseError::Stopped => ApiError::cancelled(),
        })?;
        let warnings = misses(&input, &p);
        let fs = input.sample_rate;
        let n = p.acceleration.len();
        let peak = |x: &[f64]| x.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        let (lower, upper) = input.tolerance_db;
        let band =
            |db: f64| -> Vec<f64> { p.target.iter().map(|t| t * 10f64.powf(db / 20.0)).collect() };
        let tolerance = [band(lower), band(upper)];
        Ok(ShockSynthesisResponse {
            method: input.method.as_str(),
            damping_ratio: input.zeta,
            sample_rate_hz: fs,
            points: n as u64,
            components: p
                .components
                .iter()
                .map(|c| PulseComponent {
                    frequency_hz: c.frequency(),
                    amplitude: c.amplitude(),
                    delay_s: c.delay(),
                    half_sines: match c {
                        Component::Wavelet(w) => Some(u64::from(w.half_sines)),
                        Component::DampedSine(_) => None,
                    },
                    damping_ratio: match c {
                        Component::Wavelet(_) => None,
                        Component::DampedSine(s) => Some(s.zeta),
                    },
                })
                .collect(),
            compensation: p.compensation.map(|k| PulseCompensation {
                half_sine: k.half,
                full_sine: k.full,
                length_s: k.length,
            }),
            srs_check: SrsCheck {
                error_db: p
                    .achieved
                    .iter()
                    .zip(&p.target)
                    .map(|(a, t)| 20.0 * (a / t).log10())
                    .collect(),
                frequency_hz: p.check_hz,
                target: p.target,
                achieved: p.achieved,
            },
            within_tolerance: p.within_tolerance,
            iterations: u64::from(p.iterations),
            peak_acceleration: peak(&p.acceleration),
            peak_velocity: peak(&p.velocity),
            peak_displacement: peak(&p.displacement),
            final_velocity: p.velocity[n - 1],
            final_displacement: p.displacement[n - 1],
            series: PulseSeries {
                time_s: (0..n).map(|i| i as f64 / fs).collect(),
                acceleration: p.acceleration,
                velocity: p.velocity,
                displacement: p.displacement,
            },
            warnings,
            drawn: Drawn {
                breakpoints: (input.frequencies, input.values),
                shown_in: input.shown_in,
                band: tolerance,
            },
        })
    }

    fn json(answer: ShockSynthesisResponse, _: Slot) -> Result<Response, ApiError> {
        let floats = 4 * answer.series.time_s.len()
            + 4 * answer.srs_check.frequency_hz.len()
            + 5 * answer.components.len();
        json_response_sized(&answer, floats)
    }

    fn table(answer: ShockSynthesisResponse) -> Option<Table> {
        let s = answer.series;
        Some(Table::motion(
            s.time_s,
            s.acceleration,
            s.velocity,
            s.displacement,
        ))
    }

    fn figure(answer: &ShockSynthesisResponse) -> Option<Figure<'_>> {
        let Drawn {
            breakpoints: (f, g),
            shown_in: (by, unit),
            band: [lower, upper],
        } = &answer.drawn;
        let c = &answer.srs_check;
        let divided = |values, points| Values::Divided {
            values,
            by: *by,
            points,
        };
        Some(Figure {
            title: format!(
                "Shock pulse by {}: {} within tolerance, peak {} m/s²",
                answer.method.replace('_', " "),
                if answer.within_tolerance {
                    "SRS"
                } else {
                    "SRS not"
                },
                short(answer.peak_acceleration)
            ),
            x_label: "natural frequency [Hz]",
            x_log: true,
            panels: vec![Panel {
                y_label: format!(
                    "maximax acceleration [{}]",
                    unit.as_deref().unwrap_or("m/s²")
                )
                .into(),
                y_log: true,
                lines: vec![
                    Line {
                        name: "specification",
                        x: f,
                        y: divided(g, false),
                    },
                    Line {
                        name: "lower tolerance",
                        x: &c.frequency_hz,
                        y: divided(lower, false),
                    },
                    Line {
                        name: "upper tolerance",
                        x: &c.frequency_hz,
                        y: divided(upper, false),
                    },
                    Line {
                        name: "pulse's SRS",
                        x: &c.frequency_hz,
                        y: divided(&c.achieved, true),
                    },
                ],
                verticals: Vec::new(),
                horizontals: Vec::new(),
            }],
        })
    }
}
