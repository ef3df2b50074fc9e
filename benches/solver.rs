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
use vibration_api::api::plot::{Curves, Values, render, time_history};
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

criterion_group!(solver, benches, plots);
criterion_main!(solver);
