//! `POST /v1/random-synthesis`: a shaker's drive, a time history whose PSD is a given one.

use crate::api::analysis::{self, Analysis, Scales};
use crate::api::ctx::{Ctx, Slot};
use crate::api::inputs::psd::PsdInput;
use crate::api::request::body::JsonBody;
use crate::api::request::declare::{path, request};
use crate::api::request::input::Reader;
use crate::api::response::answer;
use crate::api::response::body::json_response_sized;
use crate::api::response::csv::Table;
use crate::api::response::error::{ApiError, ErrorResponses};
use crate::api::response::numbers::short;
use crate::api::response::plot::{Figure, Line, Panel, Values};
use crate::solver::random::Psd;
use crate::solver::synthesis::{self, DriveError, DriveSpec, Tone};
use crate::units::num;
use axum::response::Response;
use serde::Serialize;
use utoipa::ToSchema;

// `kurtosis`'s declared bound is the solver's.
const _: () = assert!(synthesis::MAX_KURTOSIS == 20.0);

/// The band the figure draws about the target's third-octave levels, dB: the usual tolerance
/// of a random test's PSD (IEC 60068-2-64's ±3 dB).
pub const TOLERANCE_DB: f64 = 3.0;

/// The default sample rate over the PSD's highest frequency: an analyser's 2.56.
pub const DEFAULT_RATE_FACTOR: f64 = 2.56;

/// Request of `POST /v1/random-synthesis`.
#[request(into = RandomSynthesisInput)]
#[derive(ToSchema)]
#[schema(example = json!({
    "psd": {"frequencies": [20, 80, 350, 2000],
            "values": ["0.01 g^2/Hz", "0.04 g^2/Hz", "0.04 g^2/Hz", "0.007 g^2/Hz"]},
    "duration": "0.5 s",
    "seed": 1
}))]
pub struct RandomSynthesisRequest {
    /// The target base-acceleration PSD (one-sided), by breakpoints, log-log between them.
    #[field(required = "{\"frequencies\": [...], \"values\": [...]}, the PSD's breakpoints")]
    pub psd: PsdInput,
    /// How long the drive lasts, s (or "20 s", "1 min"): the record's lines are k/duration.
    /// Must be > 0.
    /// Example: `"20 s"`.
    #[field(quantity = TIME, above = 0, required = "how long the drive lasts, e.g. \"20 s\"")]
    pub duration: f64,
    /// Samples per second, Hz; above twice the PSD's highest frequency. Default: 2.56 times
    /// it (an analyser's convention; 6 times keeps a non-Gaussian drive's cubic term from
    /// folding back into the band).
    /// Example: `5120`.
    #[field(quantity = FREQUENCY, above = 0)]
    pub sample_rate: Option<f64>,
    /// The seed of the phases' stream (ChaCha20): the same request gives the same series, bit
    /// for bit, on every machine.
    #[field(default = 0)]
    #[schema(example = 1, value_type = Option<u64>)]
    pub seed: u64,
    /// The kurtosis of the drive: 3 for a Gaussian one; above 3 by Winterstein's Hermite
    /// transform with the line amplitudes put back to the target's (the PSD kept), up to 20.
    #[field(min = 3, max = 20, default = 3)]
    #[schema(example = 3.0, value_type = Option<f64>)]
    pub kurtosis: f64,
    /// Sines on the random drive (sine-on-random), each on the record's line nearest its
    /// frequency; up to 32.
    #[field(max_items = 32)]
    #[schema(example = json!([{"frequency": 120, "amplitude": "2 g"}]))]
    pub sines: Option<Vec<SineInput>>,
}

/// A sine on the random drive.
#[request]
#[derive(ToSchema)]
pub struct SineInput {
    /// Its frequency: a number is in Hz (or "120 Hz"); below the Nyquist frequency.
    /// Example: `120`.
    #[field(quantity = FREQUENCY, above = 0, required = "the sine's frequency")]
    pub frequency: f64,
    /// Its peak acceleration, m/s² (or "2 g"). Must be ≥ 0.
    /// Example: `"2 g"`.
    #[field(quantity = ACCELERATION, min = 0, required = "the sine's peak acceleration")]
    pub amplitude: f64,
}

/// A drive as the solver takes it.
pub struct RandomSynthesisInput {
    psd: Psd,
    points: usize,
    sample_rate: f64,
    seed: u64,
    kurtosis: f64,
    tones: Vec<Tone>,
    /// One of the unit the PSD was given in, and its name, for the figure.
    shown_in: (f64, Option<String>),
}

impl RandomSynthesisRequest {
    /// The sample rate above twice the band, the points within the service's series limit,
    /// the sines below the Nyquist frequency and on a line of the record.
    fn validate(self, r: &mut Reader, _: &str, ctx: &Ctx) -> Option<RandomSynthesisInput> {
        let k = Self::KEYS;
        let psd = self.psd.psd();
        let f_max = psd.band().1;
        let fs = self.sample_rate.unwrap_or(DEFAULT_RATE_FACTOR * f_max);
        if fs <= 2.0 * f_max {
            return r.refused(
                path(&[k.sample_rate]),
                format!(
                    "must be above twice the PSD's highest frequency ({} Hz), got {} Hz",
                    num(2.0 * f_max),
                    num(fs)
                ),
            );
        }
        let most = ctx.limits.max_series_points;
        let points = (self.duration * fs).round();
        if points > most as f64 {
            return r.refused(
                path(&[k.duration]),
                format!(
                    "{} s at {} Hz is {} points, more than the {most} a series may have: a \
                     shorter drive or a lower sample rate",
                    num(self.duration),
                    num(fs),
                    num(points)
                ),
            );
        }
        if points < 16.0 {
            return r.refused(
                path(&[k.duration]),
                format!(
                    "{} s at {} Hz is {} points: a drive needs at least 16",
                    num(self.duration),
                    num(fs),
                    num(points)
                ),
            );
        }
        let points = points as usize;
        let df = fs / points as f64;
        let mut tones = Vec::new();
        for (i, s) in self.sines.iter().flatten().enumerate() {
            if !(s.frequency < fs / 2.0 && s.frequency >= df) {
                r.error(
                    path(&[k.sines, &i.to_string(), SineInput::KEYS.frequency]),
                    format!(
                        "must lie from 1/duration ({} Hz) to below half the sample rate ({} \
                         Hz), got {} Hz",
                        short(df),
                        num(fs / 2.0),
                        num(s.frequency)
                    ),
                );
            }
            tones.push(Tone {
                frequency: s.frequency,
                amplitude: s.amplitude,
            });
        }
        Some(RandomSynthesisInput {
            psd,
            points,
            sample_rate: fs,
            seed: self.seed,
            kurtosis: self.kurtosis,
            tones,
            shown_in: self.psd.values.as_given(),
        })
    }
}

/// The drive, sampled at t_n = n/fs.
#[answer]
#[derive(Debug, Serialize, ToSchema)]
pub struct DriveSeries {
    /// Time, s.
    #[schema(example = json!([0.0, 0.000195, 0.00039]))]
    #[unit("s")]
    pub time_s: Vec<f64>,
    /// Base acceleration, m/s².
    #[schema(example = json!([12.1, -40.3, 7.7]))]
    #[unit("m/s^2")]
    pub acceleration: Vec<f64>,
    /// Velocity, m/s: the acceleration's integral in the frequency domain, with no mean (no
    /// drift: periodic in the record).
    #[schema(example = json!([0.011, 0.009, 0.004]))]
    #[unit("m/s")]
    pub velocity: Vec<f64>,
    /// Displacement, m, likewise.
    #[schema(example = json!([1.2e-5, 1.4e-5, 1.5e-5]))]
    #[unit("m")]
    pub displacement: Vec<f64>,
}

/// The random part's spectrum against the target's, per third octave (IEC 61260-1's base-10
/// bands) wholly inside the PSD's band.
#[answer]
#[derive(Debug, Serialize, ToSchema)]
pub struct BandCheck {
    /// The bands' centres, Hz.
    #[schema(example = json!([25.1, 31.6, 39.8]))]
    #[unit("Hz")]
    pub center_hz: Vec<f64>,
    /// √∫G df over each band, the target's (exactly, each segment a power law), m/s².
    #[schema(example = json!([2.9, 3.7, 4.6]))]
    #[unit("m/s^2")]
    pub target_rms: Vec<f64>,
    /// The same from the drive's own spectrum (its lines in the band, the sines left out),
    /// m/s².
    #[schema(example = json!([2.9, 3.7, 4.6]))]
    #[unit("m/s^2")]
    pub achieved_rms: Vec<f64>,
    /// 20·log₁₀(achieved/target), dB.
    #[schema(example = json!([0.0, 0.01, -0.01]))]
    #[unit("1")]
    pub error_db: Vec<f64>,
}

/// What the drive is, from the series it returns.
#[answer]
#[derive(Debug, Serialize, ToSchema)]
pub struct DriveCheck {
    /// The series' rms acceleration (sines included), m/s².
    #[schema(example = 59.4)]
    #[unit("m/s^2")]
    pub rms: f64,
    /// √(∫G df + Σ a²/2): the PSD's and the sines' together, m/s².
    #[schema(example = 59.4)]
    #[unit("m/s^2")]
    pub rms_target: f64,
    /// The series' kurtosis E[(x − μ)⁴]/σ⁴ (3 for a Gaussian).
    #[schema(example = 3.0)]
    #[unit("1")]
    pub kurtosis: f64,
    /// Its largest |x| over its rms.
    #[schema(example = 4.4)]
    #[unit("1")]
    pub crest_factor: f64,
    /// Per third octave.
    pub bands: BandCheck,
}

/// Response of `POST /v1/random-synthesis`.
#[answer]
#[derive(Debug, Serialize, ToSchema)]
pub struct RandomSynthesisResponse {
    /// Samples per second, Hz.
    #[schema(example = 5120.0)]
    #[unit("Hz")]
    pub sample_rate_hz: f64,
    /// Samples N: round(duration × sample rate).
    #[schema(example = 10240)]
    #[unit("1")]
    pub points: u64,
    /// The record's line spacing 1/(N/fs), Hz: the lowest frequency it carries.
    #[schema(example = 0.5)]
    #[unit("Hz")]
    pub resolution_hz: f64,
    /// The frequency each sine was put at (the record's line nearest the one asked), Hz.
    #[schema(example = json!([120.0]))]
    #[unit("Hz")]
    pub sine_frequencies_hz: Vec<f64>,
    /// The series.
    pub series: DriveSeries,
    /// What the series is.
    pub check: DriveCheck,
    /// What the drive cannot do as asked, in words (empty when nothing).
    #[schema(example = json!([]))]
    pub warnings: Vec<String>,
    /// For the figure: the target's breakpoints and the unit it was given in.
    #[serde(skip)]
    #[schema(ignore)]
    pub target: (Vec<f64>, Vec<f64>, (f64, Option<String>)),
    /// For the figure: each band's level as the PSD it averages (rms²/width), the target's
    /// and the drive's, and the target's ∓3 dB, (m/s²)²/Hz.
    #[serde(skip)]
    #[schema(ignore)]
    pub band_density: (Vec<f64>, Vec<f64>, [Vec<f64>; 2]),
}

/// A shaker drive from a PSD.
///
/// A stationary random base acceleration whose spectrum is the target PSD: random phases on
/// the exact line amplitudes √(2·G(f_k)·Δf) (so each line of the record carries the target's
/// power), from ChaCha20 seeded by `seed`, the same bits on every machine; Gaussian, or of a
/// given kurtosis by Winterstein's Hermite transform with the amplitudes put back to the
/// target's; sines on it; velocity and displacement as drift-free integrals. `check` is
/// computed from the series returned: rms, kurtosis, crest factor and, per third octave, the
/// achieved level against the target.
#[utoipa::path(
    post,
    path = "/v1/random-synthesis",
    tag = "analyses",
    request_body(content = RandomSynthesisRequest, content_type = "application/json"),
    responses(
        (status = 200, description = "The drive and its check. With `Accept: text/csv` (or `format=csv`): the series (time, acceleration, velocity, displacement) as CSV, one header row with units; with `Accept: image/svg+xml` (or `format=svg`): the drive's third-octave levels over the target PSD and its ±3 dB band on log-log axes.",
         content((RandomSynthesisResponse = "application/json"), (String = "text/csv"), (String = "image/svg+xml"))),
        ErrorResponses
    )
)]
pub async fn random_synthesis(body: JsonBody) -> Result<Response, ApiError> {
    analysis::post::<RandomSynthesis>(body).await
}

/// `/v1/random-synthesis`.
pub struct RandomSynthesis;

impl Analysis for RandomSynthesis {
    const NAME: &'static str = "random-synthesis";
    const TABLES: bool = true;
    const SCALES: Option<Scales> = Some(Scales {
        axes: &["M", "L"],
        fields: &[],
        why: "the check's bands are IEC 61260's third octaves at base-10 frequencies in Hz \
              (1000·10^(k/10)): which bands there are and their levels follow the mass and \
              the length, not the time",
    });
    const SUMMARY: &'static [(&'static str, &'static str)] = &[
        ("/points", "points"),
        ("/check/rms", "rms [m/s²]"),
        ("/check/rms_target", "target rms [m/s²]"),
        ("/check/kurtosis", "kurtosis"),
        ("/check/crest_factor", "crest factor"),
    ];
    type Request = RandomSynthesisRequest;

    fn cost(input: &RandomSynthesisInput) -> u64 {
        synthesis::drive_cost(input.points, input.kurtosis)
            + (input.tones.len() * input.points) as u64
    }

    type Answer = RandomSynthesisResponse;

    fn solve(input: RandomSynthesisInput) -> Result<RandomSynthesisResponse, ApiError> {
        let spec = DriveSpec {
            psd: &input.psd,
            points: input.points,
            sample_rate: input.sample_rate,
            seed: input.seed,
            kurtosis: input.kurtosis,
            tones: &input.tones,
        };
        let k = RandomSynthesisRequest::KEYS;
        let drive = synthesis::drive(&spec).map_err(|e| match e {
            DriveError::NoLines => ApiError::field(
                path(&[k.psd]),
                "no line of the record (k/duration, up to half the sample rate) lies in the \
                 PSD's band: a longer drive or a higher sample rate"
                    .to_string(),
            ),
            DriveError::Kurtosis => ApiError::field(
                path(&[k.kurtosis]),
                format!(
                    "{} cannot be reached by the Hermite transform of this record",
                    num(input.kurtosis)
                ),
            ),
            DriveError::Stopped => ApiError::cancelled(),
        })?;
        let check = synthesis::check(&spec, &drive);
        let fs = input.sample_rate;
        let f_max = input.psd.band().1;
        let mut warnings = Vec::new();
        if input.psd.band().0 < drive.resolution_hz {
            warnings.push(format!(
                "the PSD below {} Hz (1/duration) is not in the drive: the record has no line \
                 there",
                short(drive.resolution_hz)
            ));
        }
        if input.kurtosis > 3.0 && fs < 6.0 * f_max {
            warnings.push(format!(
                "a non-Gaussian drive's cubic term spreads power up to three times the band's \
                 top ({} Hz); at {} Hz part of it folds back into the band (6 × the top \
                 avoids it)",
                num(3.0 * f_max),
                num(fs)
            ));
        }
        for (tone, used) in input.tones.iter().zip(&drive.tone_frequencies) {
            if (used - tone.frequency).abs() > 0.005 * tone.frequency {
                warnings.push(format!(
                    "the sine at {} Hz is at {} Hz, the record's nearest line (1/duration \
                     apart)",
                    num(tone.frequency),
                    num(*used)
                ));
            }
        }
        let n = drive.acceleration.len();
        let (breakpoints, values) = input.psd.breakpoints();
        Ok(RandomSynthesisResponse {
            sample_rate_hz: fs,
            points: n as u64,
            resolution_hz: drive.resolution_hz,
            sine_frequencies_hz: drive.tone_frequencies.clone(),
            series: DriveSeries {
                time_s: (0..n).map(|i| i as f64 / fs).collect(),
                acceleration: drive.acceleration,
                velocity: drive.velocity,
                displacement: drive.displacement,
            },
            band_density: {
                let level =
                    |rms: f64, b: &synthesis::BandCheck| rms.powi(2) / (b.upper_hz - b.lower_hz);
                let target: Vec<f64> = check.bands.iter().map(|b| level(b.target_rms, b)).collect();
                let by = |db: f64| target.iter().map(|g| g * 10f64.powf(db / 10.0)).collect();
                let band = [by(-TOLERANCE_DB), by(TOLERANCE_DB)];
                let achieved = check
                    .bands
                    .iter()
                    .map(|b| level(b.achieved_rms, b))
                    .collect();
                (target, achieved, band)
            },
            check: DriveCheck {
                rms: check.rms,
                rms_target: check.rms_target,
                kurtosis: check.kurtosis,
                crest_factor: check.crest_factor,
                bands: BandCheck {
                    center_hz: check.bands.iter().map(|b| b.center_hz).collect(),
                    target_rms: check.bands.iter().map(|b| b.target_rms).collect(),
                    achieved_rms: check.bands.iter().map(|b| b.achieved_rms).collect(),
                    error_db: check
                        .bands
                        .iter()
                        .map(|b| 20.0 * (b.achieved_rms / b.target_rms).log10())
                        .collect(),
                },
            },
            warnings,
            target: (breakpoints.to_vec(), values.to_vec(), input.shown_in),
        })
    }

    fn json(answer: RandomSynthesisResponse, _: Slot) -> Result<Response, ApiError> {
        let floats = 4 * answer.series.time_s.len() + 4 * answer.check.bands.center_hz.len();
        json_response_sized(&answer, floats)
    }

    fn table(answer: RandomSynthesisResponse) -> Option<Table> {
        let s = answer.series;
        Some(Table::motion(
            s.time_s,
            s.acceleration,
            s.velocity,
            s.displacement,
        ))
    }

    fn figure(answer: &RandomSynthesisResponse) -> Option<Figure<'_>> {
        let (f, g, (by, unit)) = &answer.target;
        let b = &answer.check.bands;
        if b.center_hz.is_empty() {
            return None;
        }
        let (target, achieved, [lower, upper]) = &answer.band_density;
        Some(Figure {
            title: format!(
                "Random drive: {} m/s² rms ({} target), kurtosis {}",
                short(answer.check.rms),
                short(answer.check.rms_target),
                short(answer.check.kurtosis)
            ),
            x_label: "frequency [Hz]",
            x_log: true,
            panels: vec![Panel {
                y_label: format!(
                    "acceleration PSD [{}]",
                    unit.as_deref().unwrap_or("(m/s²)²/Hz")
                )
                .into(),
                y_log: true,
                lines: vec![
                    Line {
                        name: "target",
                        x: f,
                        y: Values::Divided {
                            values: g,
                            by: *by,
                            points: false,
                        },
                    },
                    Line {
                        name: "target, third octaves",
                        x: &b.center_hz,
                        y: Values::Divided {
                            values: target,
                            by: *by,
                            points: true,
                        },
                    },
                    Line {
                        name: "target −3 dB",
                        x: &b.center_hz,
                        y: Values::Divided {
                            values: lower,
                            by: *by,
                            points: false,
                        },
                    },
                    Line {
                        name: "target +3 dB",
                        x: &b.center_hz,
                        y: Values::Divided {
                            values: upper,
                            by: *by,
                            points: false,
                        },
                    },
                    Line {
                        name: "drive, third octaves",
                        x: &b.center_hz,
                        y: Values::Divided {
                            values: achieved,
                            by: *by,
                            points: true,
                        },
                    },
                ],
                verticals: Vec::new(),
                horizontals: Vec::new(),
            }],
        })
    }
}
