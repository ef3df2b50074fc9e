//! Hot paths of the solver and of answering: `cargo bench --bench solver`.
//!
//! - a free-response state (the per-sample cost of a series),
//! - a 1,000-point amplification sweep,
//! - sampling and serializing a 100,000-point free response (what a large answer costs),
//! - the exact transient of a half-sine pulse at 10,000 samples,
//! - SVG plots: a 1,000-point sweep (amplitude and phase) and a 100,000-point time history
//!   (reduced to bucket extremes before drawing).
//!
//! Results go in BENCHMARKS.md as ratios to a baseline measured in the same run (serializing
//! the same number of floats with serde_json), since this machine is shared and noisy.

// A benchmark stops at a broken setup rather than measuring it.
#![allow(clippy::expect_used, clippy::unwrap_used, clippy::panic)]

use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;
use vibration_api::api::response::plot::{Curves, Values, render, time_history};
use vibration_api::solver::harmonic::{amplification, phase_lag};
use vibration_api::solver::transient::{Forcing, Segment, Transient};
use vibration_api::solver::{Damper, Sdof, Spring};

fn benches(c: &mut Criterion) {
    let sys =
        Sdof::new(Some(10.0), Spring::Stiffness(1000.0), Damper::Ratio(0.05)).expect("system");
    let motion = sys.free_motion(0.005, 0.1).expect("motion");

    c.bench_function("free_response_state_per_point", |b| {
        let mut t = 0.0;
        b.iter(|| {
            t += 1e-3;
            black_box(motion.state(black_box(t)))
        })
    });

    c.bench_function("forced_sweep_1000_points", |b| {
        b.iter(|| {
            let mut acc = 0.0;
            for i in 0..1000 {
                let r = 0.01 * i as f64;
                acc += amplification(r, 0.05).unwrap_or(0.0) + phase_lag(r, 0.05);
            }
            black_box(acc)
        })
    });

    let series = motion.sample(2.0, 100_000).expect("series");
    c.bench_function("baseline_serialize_400000_floats", |b| {
        let flat: Vec<f64> = series
            .time
            .iter()
            .chain(&series.displacement)
            .chain(&series.velocity)
            .chain(&series.acceleration)
            .copied()
            .collect();
        b.iter(|| black_box(serde_json::to_vec(&flat).map(|v| v.len())))
    });

    c.bench_function("free_response_sample_100000_points", |b| {
        b.iter(|| black_box(motion.sample(2.0, 100_000).map(|s| s.time.len())))
    });

    c.bench_function("serialize_series_100000_points", |b| {
        b.iter(|| {
            black_box(
                serde_json::to_vec(&(
                    &series.time,
                    &series.displacement,
                    &series.velocity,
                    &series.acceleration,
                ))
                .map(|v| v.len()),
            )
        })
    });

    let pulse = [
        Segment {
            start: 0.0,
            forcing: Forcing::Sine {
                amplitude: 1000.0,
                omega: std::f64::consts::PI / 0.02,
            },
        },
        Segment {
            start: 0.02,
            forcing: Forcing::Linear {
                f0: 0.0,
                slope: 0.0,
            },
        },
    ];
    c.bench_function("transient_half_sine_10000_samples", |b| {
        b.iter(|| {
            let tr = Transient::new(&sys, 0.0, 0.0, &pulse).expect("transient");
            black_box(tr.sample(1.0, 10_000).len())
        })
    });
}

fn plots(c: &mut Criterion) {
    let sys =
        Sdof::new(Some(10.0), Spring::Stiffness(1000.0), Damper::Ratio(0.05)).expect("system");
    let motion = sys.free_motion(0.005, 0.1).expect("motion");
    let series = motion.sample(2.0, 100_000).expect("series");
    let hz: Vec<f64> = (0..1000)
        .map(|i| 0.1 * 100f64.powf(i as f64 / 999.0))
        .collect();
    let wn = 10.0;
    let amp: Vec<Option<f64>> = hz
        .iter()
        .map(|f| amplification(std::f64::consts::TAU * f / wn, 0.05).map(|h| 0.01 * h))
        .collect();
    let phase: Vec<f64> = hz
        .iter()
        .map(|f| phase_lag(std::f64::consts::TAU * f / wn, 0.05).to_degrees())
        .collect();
    c.bench_function("svg_sweep_1000_points", |b| {
        b.iter(|| {
            let figure = Curves {
                title: "Forced response".into(),
                frequency_hz: &hz,
                x_log: true,
                magnitude: ("amplitude [m]", "amplitude", Values::Optional(&amp)),
                phase_deg: &phase,
                resonance_hz: Some(1.588),
                limit: Some((0.05, "limit 0.05 m".into())),
            }
            .figure();
            black_box(render(&figure).map(|s| s.len()))
        })
    });
    c.bench_function("svg_time_history_100000_points", |b| {
        b.iter(|| {
            let figure = time_history(
                "Free response".into(),
                &series.time,
                vec![
                    ("displacement [m]", "displacement", &series.displacement),
                    ("velocity [m/s]", "velocity", &series.velocity),
                ],
            );
            black_box(render(&figure).map(|s| s.len()))
        })
    });
}

/// The shock response spectrum of a 10,000-point table at 1/12 octave over 10 Hz–10 kHz (120
/// oscillators), exact, against its baseline in the same run: Smallwood's ramp-invariant
/// recursion over the same samples (one second-order filter step per sample and oscillator,
/// the peaks read off the samples: what Vibrationdata and most lab scripts do, and the
/// cheapest way to look at every sample once). And the random-vibration integrals of one
/// system and of a 1,000-point VRS on a NAVMAT profile.
fn spectra(c: &mut Criterion) {
    use vibration_api::solver::grid::octaves;
    use vibration_api::solver::random::{Psd, response};
    use vibration_api::solver::shock::{Shock, peaks, spectrum};
    let n = 10_000;
    let dt = 1e-5;
    let times: Vec<f64> = (0..n).map(|i| i as f64 * dt).collect();
    // A decaying, chirped oscillation: a pyroshock-like record.
    let acc: Vec<f64> = times
        .iter()
        .map(|t| 1000.0 * (-t / 0.02).exp() * (std::f64::consts::TAU * (200.0 + 4e4 * t) * t).sin())
        .collect();
    let shock = Shock::table(&times, &acc).expect("a table");
    let frequencies = octaves(10.0, 10_000.0, 12);
    let zeta: f64 = 0.05;
    c.bench_function(
        "baseline_smallwood_recursion_10000_samples_120_frequencies",
        |b| {
            b.iter(|| {
                let mut total = 0.0;
                for &f in &frequencies {
                    let w = std::f64::consts::TAU * f;
                    let wd = w * (1.0 - zeta * zeta).sqrt();
                    let e = (-zeta * w * dt).exp();
                    let k = wd * dt;
                    let (cs, sn) = (e * k.cos(), e * k.sin());
                    let sp = sn / k;
                    let (b0, b1, b2) = (1.0 - sp, 2.0 * (sp - cs), e * e - sp);
                    let (a1, a2) = (2.0 * cs, -e * e);
                    let (mut x1, mut x2, mut y1, mut y2) = (0.0, 0.0, 0.0, 0.0);
                    let (mut hi, mut lo) = (0.0f64, 0.0f64);
                    for &y in &acc {
                        let x = a1 * x1 + a2 * x2 + b0 * y + b1 * y1 + b2 * y2;
                        hi = hi.max(x);
                        lo = lo.min(x);
                        (x2, x1, y2, y1) = (x1, x, y1, y);
                    }
                    total += hi - lo;
                }
                black_box(total)
            })
        },
    );
    c.bench_function("srs_exact_10000_point_table_120_frequencies", |b| {
        b.iter(|| {
            let mut total = 0.0;
            for &f in &frequencies {
                total += peaks(&shock, std::f64::consts::TAU * f, zeta).maximax();
            }
            black_box(total)
        })
    });
    let omegas: Vec<f64> = frequencies
        .iter()
        .map(|f| std::f64::consts::TAU * f)
        .collect();
    c.bench_function(
        "srs_exact_10000_point_table_120_frequencies_two_threads",
        |b| {
            b.iter(|| {
                black_box(
                    spectrum(&shock, &omegas, zeta)
                        .iter()
                        .map(|p| p.maximax())
                        .sum::<f64>(),
                )
            })
        },
    );
    let g2 = 9.806_65f64.powi(2);
    let psd = Psd::new(
        &[20.0, 80.0, 350.0, 2000.0],
        &[0.01 * g2, 0.04 * g2, 0.04 * g2, 0.007 * g2],
    );
    c.bench_function("random_vibration_one_system", |b| {
        b.iter(|| black_box(response(&psd, black_box(200.0), 0.05)))
    });
    // A shaker drive: 60 s at 10 kHz (600,000 points), Gaussian and of kurtosis 6.
    for (name, kurtosis) in [
        ("random_synthesis_60_s_10_khz_gaussian", 3.0),
        ("random_synthesis_60_s_10_khz_kurtosis_6", 6.0),
    ] {
        let spec = vibration_api::solver::synthesis::DriveSpec {
            psd: &psd,
            points: 600_000,
            sample_rate: 10_000.0,
            seed: 1,
            kurtosis,
            tones: &[],
        };
        c.bench_function(name, |b| {
            b.iter(|| black_box(vibration_api::solver::synthesis::drive(black_box(&spec))))
        });
    }
    // Shock pulses: a 20-frequency one (100 Hz to 8 kHz, 40 ms at 80 kHz) and the
    // ramp-plateau (31 frequencies, 0.2 s at 100 kHz), each iterated until within −1.5/+3 dB.
    {
        use vibration_api::solver::wavelets::{Method, PulseSpec, pulse};
        let g = 9.80665;
        let twenty = PulseSpec {
            frequencies: &[100.0, 1000.0, 8000.0],
            values: &[50.0 * g, 500.0 * g, 500.0 * g],
            zeta: 0.05,
            sample_rate: 80_000.0,
            duration: 0.04,
            tolerance_db: (-1.5, 3.0),
            max_iterations: 20,
            method: Method::Wavelets,
            seed: None,
        };
        let ramp = PulseSpec {
            frequencies: &[10.0, 2000.0, 10_000.0],
            values: &[10.0 * g, 1000.0 * g, 1000.0 * g],
            sample_rate: 100_000.0,
            duration: 0.2,
            ..twenty.clone()
        };
        for (name, spec) in [
            ("shock_synthesis_20_frequencies_wavelets", &twenty),
            (
                "shock_synthesis_ramp_plateau_31_frequencies_wavelets",
                &ramp,
            ),
        ] {
            c.bench_function(name, |b| b.iter(|| black_box(pulse(black_box(spec)))));
        }
    }
    let vrs = octaves(20.0, 2000.0, 150);
    c.bench_function("random_vibration_vrs_1000_frequencies", |b| {
        b.iter(|| {
            black_box(
                vrs.iter()
                    .map(|f| response(&psd, *f, 0.05).acceleration_ms)
                    .sum::<f64>(),
            )
        })
    });
}

/// Welch's PSD of a 1,000,000-sample record with the defaults (Hann, 131,072-point segments,
/// half overlap: 14 FFTs), beside the baseline of one pass over the record (its rms): the
/// FFTs' cost as a multiple of touching each sample once.
fn spectral_density(c: &mut Criterion) {
    use vibration_api::solver::spectral::{self, Detrend, Options, Window};
    let n = 1_000_000;
    let x: Vec<f64> = (0..n)
        .map(|j| (j as f64 * 0.0123).sin() + 0.3 * (j as f64 * 0.377).cos())
        .collect();
    let segment = spectral::default_segment(n);
    let options = Options {
        segment,
        overlap: segment / 2,
        window: Window::Hann,
        detrend: Detrend::Constant,
    };
    c.bench_function("welch_1000000_samples_default_options", |b| {
        b.iter(|| black_box(spectral::welch(black_box(&x), 20_000.0, &options)))
    });
    c.bench_function("baseline_rms_1000000_samples", |b| {
        b.iter(|| black_box(spectral::detrended_rms(black_box(&x), Detrend::Constant)))
    });
}

/// The five spectral methods of fatigue damage on a 10,000-point stress PSD (its moments
/// integrated exactly, then each method), and rainflow counting of a 100,000-sample record.
fn fatigue(c: &mut Criterion) {
    use vibration_api::solver::fatigue::{self, SnCurve, Spectral};
    let f: Vec<f64> = (0..10_000).map(|i| i as f64 * 0.2).collect();
    let g: Vec<f64> = f
        .iter()
        .map(|x| {
            1e12 * ((-((x - 50.0) / 5.0).powi(2)).exp()
                + 0.2 * (-((x - 600.0) / 40.0).powi(2)).exp())
        })
        .collect();
    let sn = SnCurve::new(5.0, 2e8, 1e6).expect("a curve");
    c.bench_function("fatigue_five_methods_10000_point_psd", |b| {
        b.iter(|| {
            let s = Spectral::new(fatigue::Moments::linear(black_box(&f), black_box(&g)))
                .expect("a PSD with power");
            black_box([
                Some(s.narrowband(&sn)),
                s.wirsching_light(&sn),
                s.tovo_benasciutti(&sn),
                s.dirlik(&sn),
                s.zhao_baker(&sn),
            ])
        })
    });
    let mut state = 1u64;
    let x: Vec<f64> = (0..100_000)
        .map(|_| {
            state = state
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (state >> 11) as f64 / (1u64 << 53) as f64 - 0.5
        })
        .collect();
    c.bench_function("rainflow_100000_samples", |b| {
        b.iter(|| black_box(fatigue::rainflow(black_box(&x))))
    });
    // The FDS of a 100,000-sample record (10 kHz) over 1/12 octave from 10 Hz to 2 kHz: 92
    // oscillators, each solved exactly and rainflow-counted, on two threads.
    let times: Vec<f64> = (0..100_000).map(|i| i as f64 * 1e-4).collect();
    let shock = vibration_api::solver::shock::Record::new(&times, &x).expect("a record");
    let omegas: Vec<f64> = vibration_api::solver::grid::octaves(10.0, 2000.0, 12)
        .iter()
        .map(|f| std::f64::consts::TAU * f)
        .collect();
    let mut group = c.benchmark_group("fds");
    group.sample_size(10);
    group.bench_function("fds_100000_sample_record_92_oscillators_two_threads", |b| {
        b.iter(|| black_box(fatigue::record_spectrum(&shock, &omegas, 0.05, 5.0)))
    });
    group.finish();
}

criterion_group!(solver, benches, plots, spectra, spectral_density, fatigue);
criterion_main!(solver);
