//! Steady-state harmonic responses: forced, base-excited, rotating imbalance.
//!
//! ```text
//! r = Ω/ωn,   D(r) = (1 − r²)² + (2ζr)²,   H(r) = 1/√D              (amplification)
//!
//! force  F0·cos Ωt:   x = (F0/k)·H·cos(Ωt − ψ),  ψ = atan2(2ζr, 1 − r²)       ∈ [0, π]
//!                      transmitted force F_T = F0·H·√(1 + (2ζr)²)
//! base   Y·cos Ωt:     X/Y = T = H·√(1 + (2ζr)²),  lag ψ_b = atan2(2ζr³, 1 − r² + (2ζr)²)
//!                      relative Z/Y = r²·H,  force on the mass m·Ω²·X
//! imbalance U = m_e·e: X = (U/M)·r²·H,  lag ψ,  F_T = U·Ω²·H·√(1 + (2ζr)²)
//!
//! peaks:  H  at r = √(1 − 2ζ²),          H_max = 1/(2ζ√(1 − ζ²))   (ζ < 1/√2)
//!         r²H at r = 1/√(1 − 2ζ²),        same maximum             (ζ < 1/√2)
//!         T  at r² = 2/(1 + √(1 + 8ζ²)),  every ζ; T(√2) = 1 for every ζ
//! ```
//!
//! (1 − r²) is evaluated as (1 − r)(1 + r), exact near resonance. Sources: Childs, lectures 11
//! and 12 (eqs. 3.36–3.49, Table 3.2); Rao, *Mechanical Vibrations*, §3.4–3.7.

use super::{Param, SolverError};
use std::f64::consts::FRAC_1_SQRT_2;

/// 1 − r², without cancellation near r = 1.
fn one_minus_r2(r: f64) -> f64 {
    (1.0 - r) * (1.0 + r)
}

/// √D(r) = √((1 − r²)² + (2ζr)²), by `hypot`: no overflow of the squares for large r.
fn root_denominator(r: f64, zeta: f64) -> f64 {
    one_minus_r2(r).hypot(2.0 * zeta * r)
}

/// H(r) = 1/√((1 − r²)² + (2ζr)²); `None` where it is unbounded (ζ = 0, r = 1).
///
/// ```
/// use vibration_solver::harmonic::amplification;
/// assert_eq!(amplification(1.0, 0.1), Some(5.0)); // H(1) = 1/(2ζ)
/// assert_eq!(amplification(1.0, 0.0), None);
/// ```
pub fn amplification(r: f64, zeta: f64) -> Option<f64> {
    let d = root_denominator(r, zeta);
    (d > 0.0).then(|| 1.0 / d)
}

/// Phase lag ψ = atan2(2ζr, 1 − r²) of x behind a force (or imbalance), rad, in [0, π].
pub fn phase_lag(r: f64, zeta: f64) -> f64 {
    (2.0 * zeta * r).atan2(one_minus_r2(r))
}

/// Transmissibility T = √((1 + (2ζr)²)/D(r)) of base motion to absolute motion, also F_T/F0;
/// `None` where unbounded.
pub fn transmissibility(r: f64, zeta: f64) -> Option<f64> {
    let d = root_denominator(r, zeta);
    (d > 0.0).then(|| 1f64.hypot(2.0 * zeta * r) / d)
}

/// Phase lag of the absolute motion behind the base motion, atan2(2ζr³, 1 − r² + (2ζr)²), rad.
pub fn base_phase_lag(r: f64, zeta: f64) -> f64 {
    // ((2ζr)·r)·r rather than 2ζ·r³: no 0·∞ when ζ = 0 and r³ overflows.
    let two_zeta_r = 2.0 * zeta * r;
    (two_zeta_r * r * r).atan2(one_minus_r2(r) + two_zeta_r * two_zeta_r)
}

/// The peak of H: (r, H_max) = (√(1 − 2ζ²), 1/(2ζ√(1 − ζ²))) for ζ < 1/√2; H_max is `None`
/// (unbounded) for ζ = 0. `None` for ζ ≥ 1/√2, where H falls from 1 at r = 0.
pub fn force_resonance(zeta: f64) -> Option<(f64, Option<f64>)> {
    (zeta < FRAC_1_SQRT_2).then(|| {
        let r = (1.0 - 2.0 * zeta * zeta).sqrt();
        let h = (zeta > 0.0).then(|| 1.0 / (2.0 * zeta * ((1.0 - zeta) * (1.0 + zeta)).sqrt()));
        (r, h)
    })
}

/// The peak of r²·H (rotating imbalance): r = 1/√(1 − 2ζ²), same maximum as H.
pub fn imbalance_resonance(zeta: f64) -> Option<(f64, Option<f64>)> {
    force_resonance(zeta).map(|(r, h)| (1.0 / r, h))
}

/// The peak of T: r = √(2/(1 + √(1 + 8ζ²))) (= √(√(1+8ζ²) − 1)/(2ζ), written without
/// cancellation), T there; T is `None` for ζ = 0.
pub fn base_resonance(zeta: f64) -> (f64, Option<f64>) {
    let r = (2.0 / (1.0 + (1.0 + 8.0 * zeta * zeta).sqrt())).sqrt();
    (r, (zeta > 0.0).then(|| transmissibility(r, zeta)).flatten())
}

/// The band of frequency ratios where H(r) exceeds `h_limit`, from the quadratic in u = r²:
///
/// ```text
/// H(r) > h  ⇔  u² − 2(1 − 2ζ²)·u + 1 − 1/h² < 0
/// u₁,₂ = (1 − 2ζ²) ∓ √((1 − 2ζ²)² − 1 + 1/h²)        (u₁ from u₁·u₂ = 1 − 1/h²)
/// ```
/// `None` when H never exceeds it; a band starting at 0 when h < 1 (the static deflection
/// already exceeds the limit).
pub fn band_over(zeta: f64, h_limit: f64) -> Option<(f64, f64)> {
    let b = 1.0 - 2.0 * zeta * zeta;
    let c = 1.0 - 1.0 / (h_limit * h_limit);
    let disc = b * b - c;
    if disc <= 0.0 {
        return None;
    }
    let u2 = b + disc.sqrt();
    if u2 <= 0.0 {
        return None;
    }
    let u1 = (c / u2).max(0.0);
    Some((u1.sqrt(), u2.sqrt()))
}

/// The least ζ for which H(r) ≤ `h_limit` at every r: ζ² = (1 − √(1 − 1/h²))/2 for h > 1
/// (from H_max = h), written as (1/h²)/(2(1 + √(1 − 1/h²))); 1/√2 for h = 1; `None` below 1
/// (H(0) = 1 whatever the damping).
pub fn least_damping_for_peak(h_limit: f64) -> Option<f64> {
    if h_limit < 1.0 {
        return None;
    }
    let x = 1.0 / (h_limit * h_limit);
    Some((x / (2.0 * (1.0 + (1.0 - x).sqrt()))).sqrt())
}

/// The range of ζ that keeps T(r) ≤ `t_limit` at one frequency ratio r > 0, as
/// `(ζ_min, ζ_max)` with `ζ_max = None` for unbounded; `None` when no damping does.
///
/// ```text
/// T² ≤ L  ⇔  s·(1 − L) ≤ L·(1 − r²)² − 1,   s = (2ζr)² ≥ 0
/// ```
/// Below r = √2 damping helps (a least ζ), above it damping hurts (a greatest ζ).
pub fn damping_range_for_transmissibility(r: f64, t_limit: f64) -> Option<(f64, Option<f64>)> {
    let l = t_limit * t_limit;
    let rhs = l * one_minus_r2(r).powi(2) - 1.0;
    let zeta_of = |s: f64| s.max(0.0).sqrt() / (2.0 * r);
    if l < 1.0 {
        (rhs >= 0.0).then(|| (0.0, Some(zeta_of(rhs / (1.0 - l)))))
    } else if l > 1.0 {
        Some((zeta_of(-rhs / (l - 1.0)), None))
    } else {
        (rhs >= 0.0).then_some((0.0, None))
    }
}

/// The least ζ that keeps r²·H(r) ≤ `ratio_limit` (relative deflection over base amplitude) at
/// one r > 0: (2ζr)² ≥ r⁴/R² − (1 − r²)²; `None` never (large damping always suffices).
pub fn least_damping_for_relative(r: f64, ratio_limit: f64) -> f64 {
    let s = r.powi(4) / (ratio_limit * ratio_limit) - one_minus_r2(r).powi(2);
    s.max(0.0).sqrt() / (2.0 * r)
}

/// Refuses an undamped system driven exactly at its natural frequency (no steady state: the
/// amplitude grows as t·F0/(2mωn)).
pub fn require_steady_state(r: f64, zeta: f64, param: Param) -> Result<(), SolverError> {
    if root_denominator(r, zeta) > 0.0 {
        Ok(())
    } else {
        Err(SolverError::NoSteadyState { param })
    }
}

/// The steady state at a frequency ratio r, where it exists (bounded).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SteadyState {
    /// H(r) = 1/D(r): the amplitude over the static deflection F0/k.
    pub amplification: f64,
    /// T(r) = √(1 + (2ζr)²)/D(r): the force through spring and damper over F0, and the
    /// absolute motion over a base's motion.
    pub transmissibility: f64,
    /// ψ, rad, in [0, π]: the lag of x behind the force.
    pub phase_lag: f64,
}

/// The steady state at r, or [`SolverError::NoSteadyState`] (about `param`) for an undamped
/// system driven exactly at resonance.
pub fn steady_state(r: f64, zeta: f64, param: Param) -> Result<SteadyState, SolverError> {
    let d = root_denominator(r, zeta);
    if d > 0.0 {
        Ok(SteadyState {
            amplification: 1.0 / d,
            transmissibility: 1f64.hypot(2.0 * zeta * r) / d,
            phase_lag: phase_lag(r, zeta),
        })
    } else {
        Err(SolverError::NoSteadyState { param })
    }
}

/// The frequency response of a swept harmonic excitation: at each driving frequency (Hz)
/// the ratio r = Ω/ωn, a magnitude, and a phase lag in degrees.
#[derive(Debug, Clone, PartialEq)]
pub struct Curves {
    /// r = 2π·f/ωn at each frequency.
    pub ratio: Vec<f64>,
    /// The magnitude (see the function that made the curves); `None` where unbounded
    /// (undamped, exactly at r = 1).
    pub magnitude: Vec<Option<f64>>,
    /// The phase lag, degrees.
    pub phase_lag_deg: Vec<f64>,
}

fn curves(
    hz: &[f64],
    wn: f64,
    magnitude: impl Fn(f64) -> Option<f64>,
    phase: impl Fn(f64) -> f64,
) -> Curves {
    let ratio: Vec<f64> = hz.iter().map(|f| std::f64::consts::TAU * f / wn).collect();
    Curves {
        magnitude: ratio.iter().map(|&r| magnitude(r)).collect(),
        phase_lag_deg: ratio.iter().map(|&r| phase(r).to_degrees()).collect(),
        ratio,
    }
}

/// Under a force F0·cos(Ωt): the amplification H(r) and the lag of x behind the force.
pub fn force_curves(hz: &[f64], wn: f64, zeta: f64) -> Curves {
    curves(hz, wn, |r| amplification(r, zeta), |r| phase_lag(r, zeta))
}

/// Under a rotating imbalance U·Ω²·cos(Ωt): the amplification r²·H(r) of U/M, and the lag.
pub fn imbalance_curves(hz: &[f64], wn: f64, zeta: f64) -> Curves {
    curves(
        hz,
        wn,
        |r| amplification(r, zeta).map(|h| r * r * h),
        |r| phase_lag(r, zeta),
    )
}

/// Under base motion Y·cos(Ωt): the transmissibility T(r) = X/Y and the lag of the absolute
/// motion behind the base's; the relative motion over Y is r²·H(r) ([`relative_ratios`]).
pub fn base_curves(hz: &[f64], wn: f64, zeta: f64) -> Curves {
    curves(
        hz,
        wn,
        |r| transmissibility(r, zeta),
        |r| base_phase_lag(r, zeta),
    )
}

/// r²·H(r) at each ratio: the relative motion |x − y| over the base's amplitude Y.
pub fn relative_ratios(ratios: &[f64], zeta: f64) -> Vec<Option<f64>> {
    ratios
        .iter()
        .map(|&r| amplification(r, zeta).map(|h| r * r * h))
        .collect()
}

/// A harmonic force F0·cos(Ωt) on a system of natural frequency ωn > 0, answered whole: the
/// steady state at a frequency, the peak, a sweep and an amplitude limit (Rao §3.4; Childs,
/// lecture 11). With the stiffness k the amplitudes are X = (F0/k)·H(r); in the modal form
/// (no k) only the amplifications are known.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HarmonicForce {
    /// F0, N (a torque, N·m, for a torsional system).
    pub f0: f64,
    /// ωn, rad/s, > 0.
    pub wn: f64,
    /// ζ, ≥ 0.
    pub zeta: f64,
    /// k, N/m (or N·m/rad); `None` in the modal form.
    pub stiffness: Option<f64>,
    /// c_c = 2√(km), N·s/m; `None` without the mass.
    pub critical_damping: Option<f64>,
}

/// The steady state under a [`HarmonicForce`] at one driving frequency.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ForcedPoint {
    /// Ω, rad/s.
    pub omega: f64,
    /// r = Ω/ωn.
    pub ratio: f64,
    /// H, T and ψ at r.
    pub state: SteadyState,
    /// X = (F0/k)·H, m; `None` without k.
    pub amplitude: Option<f64>,
    /// F_T = F0·T(r), N: the force through spring and damper (T's form, which does not
    /// overflow where (2ζr)² would).
    pub transmitted_force: f64,
}

/// The peak of the amplitude curve ([`force_resonance`]) under a [`HarmonicForce`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ForcedPeak {
    /// r = √(1 − 2ζ²).
    pub ratio: f64,
    /// Ω = r·ωn, rad/s.
    pub omega: f64,
    /// H_max = 1/(2ζ√(1 − ζ²)); `None` (unbounded) for ζ = 0.
    pub amplification: Option<f64>,
    /// (F0/k)·H_max, m; `None` without k or for ζ = 0.
    pub amplitude: Option<f64>,
}

/// An amplitude limit X_lim against a [`HarmonicForce`] with its stiffness: h = X_lim/(F0/k).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LimitCheck {
    /// Whether the amplitude at the given point exceeds X_lim (`None` without a point).
    pub exceeded: Option<bool>,
    /// The band of Ω, rad/s, where X > X_lim ([`band_over`] of h, times ωn); `None` if never.
    pub band: Option<(f64, f64)>,
    /// The least ζ that keeps the peak at or under X_lim ([`least_damping_for_peak`] of h);
    /// `None` when X_lim is below F0/k (reached at Ω → 0 whatever ζ).
    pub min_damping_ratio: Option<f64>,
    /// c = ζ_min·c_c, N·s/m; `None` without ζ_min or the mass.
    pub min_damping: Option<f64>,
}

impl HarmonicForce {
    /// F0/k, m; `None` without k.
    pub fn static_deflection(&self) -> Option<f64> {
        self.stiffness.map(|k| self.f0 / k)
    }

    /// The steady state at Ω (rad/s), or [`SolverError::NoSteadyState`] about `param` for an
    /// undamped system driven exactly at resonance.
    pub fn at(&self, omega: f64, param: Param) -> Result<ForcedPoint, SolverError> {
        let ratio = omega / self.wn;
        let state = steady_state(ratio, self.zeta, param)?;
        Ok(ForcedPoint {
            omega,
            ratio,
            state,
            amplitude: self.static_deflection().map(|x| x * state.amplification),
            transmitted_force: self.f0 * state.transmissibility,
        })
    }

    /// The peak of X(Ω); `None` for ζ ≥ 1/√2 (X falls from F0/k).
    pub fn peak(&self) -> Option<ForcedPeak> {
        force_resonance(self.zeta).map(|(ratio, h)| ForcedPeak {
            ratio,
            omega: ratio * self.wn,
            amplification: h,
            amplitude: h.zip(self.static_deflection()).map(|(h, x)| h * x),
        })
    }

    /// The sweep at frequencies `hz` (Hz): H and ψ ([`force_curves`]), and X = (F0/k)·H at
    /// each (`None` where H is unbounded or without k).
    pub fn sweep(&self, hz: &[f64]) -> (Curves, Vec<Option<f64>>) {
        let curves = force_curves(hz, self.wn, self.zeta);
        let x = self.static_deflection();
        let amplitude = curves
            .magnitude
            .iter()
            .map(|h| h.zip(x).map(|(h, x)| h * x))
            .collect();
        (curves, amplitude)
    }

    /// X_lim (m) checked: at `point` if given, the band over it, the least damping that keeps
    /// the peak under it. `None` without k (no amplitude to compare).
    pub fn limit(&self, x_limit: f64, point: Option<&ForcedPoint>) -> Option<LimitCheck> {
        let h_limit = x_limit / self.static_deflection()?;
        let min_damping_ratio = least_damping_for_peak(h_limit);
        Some(LimitCheck {
            exceeded: point.and_then(|p| p.amplitude).map(|x| x > x_limit),
            band: band_over(self.zeta, h_limit).map(|(r1, r2)| (r1 * self.wn, r2 * self.wn)),
            min_damping_ratio,
            min_damping: min_damping_ratio
                .zip(self.critical_damping)
                .map(|(z, cc)| z * cc),
        })
    }
}

/// Frequencies of a sweep: `points` values from `from` to `to`, linear or logarithmic.
pub fn sweep_points(from: f64, to: f64, points: usize, log: bool) -> Vec<f64> {
    let spacing = if log {
        super::grid::Spacing::Log
    } else {
        super::grid::Spacing::Linear
    };
    super::grid::Sweep::new(from, to, points, spacing).values
}

/// Which amplitude of a sinusoidal motion x = X·sin(Ωt) is meant.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Kinematic {
    /// Displacement X, m.
    Displacement,
    /// Velocity V = Ω·X, m/s.
    Velocity,
    /// Acceleration A = Ω²·X, m/s².
    Acceleration,
}

/// How a sinusoid's amplitude is stated.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Measure {
    /// The peak (the amplitude itself).
    Peak,
    /// Peak to peak: twice the peak.
    PeakToPeak,
    /// Root mean square: the peak over √2.
    Rms,
}

impl Measure {
    /// Every measure.
    pub const ALL: [Measure; 3] = [Measure::Peak, Measure::PeakToPeak, Measure::Rms];

    /// The API's name.
    pub fn as_str(self) -> &'static str {
        match self {
            Measure::Peak => "peak",
            Measure::PeakToPeak => "peak_to_peak",
            Measure::Rms => "rms",
        }
    }

    /// The value of this measure of a sinusoid of peak `peak`.
    pub fn of_peak(self, peak: f64) -> f64 {
        match self {
            Measure::Peak => peak,
            Measure::PeakToPeak => 2.0 * peak,
            Measure::Rms => peak * std::f64::consts::FRAC_1_SQRT_2,
        }
    }

    /// The peak of a sinusoid whose value in this measure is `value`.
    pub fn peak_of(self, value: f64) -> f64 {
        match self {
            Measure::Peak => value,
            Measure::PeakToPeak => 0.5 * value,
            Measure::Rms => value * std::f64::consts::SQRT_2,
        }
    }
}

/// The peak displacement, velocity and acceleration of the sinusoid x = X·sin(Ωt) at Ω rad/s
/// whose `which` amplitude has the peak `peak`:
///
/// ```text
/// V = Ω·X        A = Ω·V = Ω²·X
/// ```
///
/// (each derivative of a sinusoid multiplies its amplitude by Ω and advances its phase by 90°).
///
/// ```
/// use vibration_solver::harmonic::{Kinematic, sinusoid_peaks};
/// let [x, v, a] = sinusoid_peaks(10.0, Kinematic::Velocity, 0.5);
/// assert_eq!((x, v, a), (0.05, 0.5, 5.0));
/// ```
pub fn sinusoid_peaks(omega: f64, which: Kinematic, peak: f64) -> [f64; 3] {
    // From the given one, each other by the fewest multiplications or divisions by Ω (no Ω²
    // formed, so that neither overflows before the amplitude does).
    match which {
        Kinematic::Displacement => [peak, omega * peak, omega * (omega * peak)],
        Kinematic::Velocity => [peak / omega, peak, omega * peak],
        Kinematic::Acceleration => [peak / omega / omega, peak / omega, peak],
    }
}

/// A level in decibels of a root-mean-square value against a reference, 20·log₁₀(rms/ref)
/// (ISO 1683: velocity re 1e-9 m/s, acceleration re 1e-6 m/s²); `None` for a zero value.
pub fn level_db(rms: f64, reference: f64) -> Option<f64> {
    (rms > 0.0).then(|| 20.0 * (rms / reference).log10())
}

/// ISO 1683 reference velocity, m/s.
pub const VELOCITY_REFERENCE: f64 = 1e-9;

/// ISO 1683 reference acceleration, m/s².
pub const ACCELERATION_REFERENCE: f64 = 1e-6;

#[cfg(test)]
mod tests {
    use super::super::reference::close;
    use super::*;

    fn force(zeta: f64) -> HarmonicForce {
        // m = 2 kg, k = 800 N/m: ωn = 20 rad/s, c_c = 80 N·s/m; F0 = 10 N, F0/k = 12.5 mm.
        HarmonicForce {
            f0: 10.0,
            wn: 20.0,
            zeta,
            stiffness: Some(800.0),
            critical_damping: Some(80.0),
        }
    }

    /// X by the equation of motion itself: |F0/(k − mΩ² + icΩ)|.
    fn direct_amplitude(f: &HarmonicForce, omega: f64) -> f64 {
        let (k, m) = (800.0, 2.0);
        let c = f.zeta * 80.0;
        f.f0 / (k - m * omega * omega).hypot(c * omega)
    }

    #[test]
    fn a_harmonic_force_answers_as_its_equation_of_motion_does() {
        let f = force(0.05);
        for omega in [0.1, 10.0, 19.9, 20.0, 20.0 * (1.0 + 1e-9), 35.0, 1e4] {
            let p = f.at(omega, Param::DrivingFrequency).unwrap();
            let want = direct_amplitude(&f, omega);
            assert!(
                (p.amplitude.unwrap() - want).abs() <= 1e-12 * want,
                "{omega}"
            );
            // F_T = |k + icΩ|·X.
            let ft = 800f64.hypot(f.zeta * 80.0 * omega) * want;
            assert!((p.transmitted_force - ft).abs() <= 1e-12 * ft, "{omega}");
        }
        let undamped = force(0.0);
        assert!(undamped.at(20.0, Param::DrivingFrequency).is_err());
        let modal = HarmonicForce {
            stiffness: None,
            critical_damping: None,
            ..f
        };
        assert_eq!(
            modal.at(10.0, Param::DrivingFrequency).unwrap().amplitude,
            None
        );
        assert_eq!(modal.limit(0.05, None), None);
    }

    #[test]
    fn the_peak_and_the_limit_are_where_the_amplitude_says() {
        let f = force(0.05);
        let peak = f.peak().unwrap();
        // The peak is the curve's maximum: its neighbours at ±1e-4 are lower.
        let x = |w: f64| direct_amplitude(&f, w);
        assert!(x(peak.omega) > x(peak.omega * (1.0 + 1e-4)));
        assert!(x(peak.omega) > x(peak.omega * (1.0 - 1e-4)));
        let top = peak.amplitude.unwrap();
        assert!((top - x(peak.omega)).abs() <= 1e-12 * top);
        // A limit of 0.05 m: the band's edges are where X = X_lim, and ζ_min brings the
        // peak to X_lim exactly.
        let point = f.at(20.0, Param::DrivingFrequency).unwrap();
        let check = f.limit(0.05, Some(&point)).unwrap();
        assert_eq!(check.exceeded, Some(true));
        let (lo, hi) = check.band.unwrap();
        for edge in [lo, hi] {
            assert!((x(edge) - 0.05).abs() <= 1e-9 * 0.05, "{edge}");
        }
        let z = check.min_damping_ratio.unwrap();
        let damped_peak = force(z).peak().unwrap().amplitude.unwrap();
        assert!((damped_peak - 0.05).abs() <= 1e-12 * 0.05);
        assert_eq!(check.min_damping, Some(z * 80.0));
        // Under the static deflection no damping will do, and the band starts at 0.
        let low = f.limit(0.01, None).unwrap();
        assert_eq!((low.min_damping_ratio, low.exceeded), (None, None));
        assert_eq!(low.band.unwrap().0, 0.0);
        let (curves, amplitude) = f.sweep(&[1.0, 3.0]);
        assert_eq!(curves.ratio.len(), 2);
        let want = x(std::f64::consts::TAU * 3.0);
        assert!((amplitude[1].unwrap() - want).abs() <= 1e-12 * want);
    }

    #[test]
    fn swept_curves_are_the_point_functions() {
        let (wn, zeta) = (10.0, 0.05);
        let hz = [0.1, 1.0, 1.5915494309189535, 3.0];
        let (f, b, m) = (
            force_curves(&hz, wn, zeta),
            base_curves(&hz, wn, zeta),
            imbalance_curves(&hz, wn, zeta),
        );
        for (i, &r) in f.ratio.iter().enumerate() {
            close(r, std::f64::consts::TAU * hz[i] / wn, 1e-15, "r");
            let h = amplification(r, zeta).unwrap_or(f64::NAN);
            close(f.magnitude[i].unwrap_or(f64::NAN), h, 0.0, "H");
            close(m.magnitude[i].unwrap_or(f64::NAN), r * r * h, 1e-15, "r²H");
            // T² = H²·(1 + (2ζr)²), an identity the transmissibility's form does not use.
            let t = b.magnitude[i].unwrap_or(f64::NAN);
            close(t * t, h * h * (1.0 + (2.0 * zeta * r).powi(2)), 1e-14, "T");
            close(
                f.phase_lag_deg[i],
                phase_lag(r, zeta).to_degrees(),
                0.0,
                "ψ",
            );
            close(
                b.phase_lag_deg[i],
                base_phase_lag(r, zeta).to_degrees(),
                0.0,
                "ψ base",
            );
        }
        // Undamped at resonance: unbounded, so null.
        assert_eq!(
            force_curves(&[wn / std::f64::consts::TAU], wn, 0.0).magnitude,
            [None]
        );
        assert_eq!(relative_ratios(&[1.0], 0.0), [None]);
    }

    #[test]
    fn sinusoid_amplitudes_agree_with_a_sampled_sinusoid() {
        // Independent: sample x = X·sin(Ωt) and its derivatives over a period and read the
        // peaks and rms off the samples (Ω = 2π·7 Hz, X = 3 mm).
        let (omega, x) = (std::f64::consts::TAU * 7.0, 0.003);
        let n = 20_000;
        let (mut peak_v, mut sum_a2) = (0.0f64, 0.0);
        for i in 0..n {
            let t = i as f64 / n as f64 / 7.0;
            let v = omega * x * (omega * t).cos();
            let a = -omega * omega * x * (omega * t).sin();
            peak_v = peak_v.max(v.abs());
            sum_a2 += a * a;
        }
        let rms_a = (sum_a2 / n as f64).sqrt();
        for which in [
            Kinematic::Displacement,
            Kinematic::Velocity,
            Kinematic::Acceleration,
        ] {
            let given = sinusoid_peaks(omega, Kinematic::Displacement, x)[which as usize];
            let [xd, v, a] = sinusoid_peaks(omega, which, given);
            close(xd, x, 1e-15, "X back");
            close(v, peak_v, 1e-12, "peak velocity");
            close(Measure::Rms.of_peak(a), rms_a, 1e-12, "rms acceleration");
        }
        for m in Measure::ALL {
            close(m.peak_of(m.of_peak(0.7)), 0.7, 1e-15, m.as_str());
        }
        // 1 mm/s rms is 120 dB re 1 nm/s; 1 g rms is 139.83 dB re 1 µm/s².
        close(
            level_db(1e-3, VELOCITY_REFERENCE).unwrap_or(0.0),
            120.0,
            1e-15,
            "dB",
        );
        close(
            level_db(9.80665, ACCELERATION_REFERENCE).unwrap_or(0.0),
            20.0 * 9.80665e6f64.log10(),
            1e-15,
            "dB re 1 µm/s²",
        );
        assert_eq!(level_db(0.0, VELOCITY_REFERENCE), None);
        // No Ω² formed: a large Ω and a small acceleration still give the displacement.
        let [xd, _, _] = sinusoid_peaks(1e200, Kinematic::Acceleration, 1e100);
        close(xd, 1e-300, 1e-15, "A/Ω²");
    }

    #[test]
    fn identities_of_the_amplification_and_transmissibility() {
        for &z in &[0.01, 0.1, 0.3, 0.7, 1.5] {
            close(
                amplification(1.0, z).unwrap(),
                1.0 / (2.0 * z),
                1e-15,
                "H(1) = 1/(2ζ)",
            );
            close(
                transmissibility(2f64.sqrt(), z).unwrap(),
                1.0,
                1e-14,
                "T(√2) = 1",
            );
            close(
                phase_lag(1.0, z),
                std::f64::consts::FRAC_PI_2,
                1e-15,
                "ψ(1) = 90°",
            );
        }
    }

    #[test]
    fn resonance_peaks_are_maxima_of_the_curves() {
        for &z in &[0.02, 0.1, 0.3, 0.6] {
            let (r, h) = force_resonance(z).unwrap();
            let h = h.unwrap();
            close(amplification(r, z).unwrap(), h, 1e-14, "H at the peak");
            for dr in [-1e-3, 1e-3] {
                assert!(amplification(r + dr, z).unwrap() < h);
            }
            let (ri, hi) = imbalance_resonance(z).unwrap();
            close(
                ri * ri * amplification(ri, z).unwrap(),
                hi.unwrap(),
                1e-14,
                "r²H at its peak",
            );
            let (rb, tb) = base_resonance(z);
            let tb = tb.unwrap();
            let want = ((1.0 + 8.0 * z * z).sqrt() - 1.0).sqrt() / (2.0 * z);
            close(rb, want, 1e-12, "base peak ratio");
            for dr in [-1e-3, 1e-3] {
                assert!(transmissibility(rb + dr, z).unwrap() < tb);
            }
        }
        assert!(force_resonance(0.75).is_none());
    }

    #[test]
    fn band_edges_give_exactly_the_limit() {
        for &(z, h) in &[(0.05, 3.0), (0.1, 1.2), (0.0, 10.0), (0.2, 0.8)] {
            let (r1, r2) = band_over(z, h).unwrap();
            if r1 > 0.0 {
                close(amplification(r1, z).unwrap(), h, 1e-12, "lower edge");
            }
            close(amplification(r2, z).unwrap(), h, 1e-12, "upper edge");
            assert!(amplification(0.5 * (r1 + r2), z).unwrap() > h);
        }
        assert_eq!(band_over(0.3, 5.0), None);
    }

    #[test]
    fn least_damping_gives_exactly_the_limit_at_the_peak() {
        for &h in &[1.0001, 1.5, 5.0, 1e4] {
            let z = least_damping_for_peak(h).unwrap();
            let (_, peak) = force_resonance(z).unwrap();
            close(peak.unwrap(), h, 1e-10, "peak = limit");
        }
        assert_eq!(least_damping_for_peak(0.9), None);
    }

    #[test]
    fn childs_example_3_10_instrument_package_needs_zeta_0_279() {
        // 3600 rpm, housing 0.25 g, package 0.5 g, m = 0.5 kg, k = 1e5 N/m → T ≤ 2 at r = 0.843.
        let omega = 3600.0 / 60.0 * std::f64::consts::TAU;
        let r = omega / (1e5f64 / 0.5).sqrt();
        let (z_min, z_max) = damping_range_for_transmissibility(r, 2.0).unwrap();
        assert_eq!(z_max, None);
        close(
            transmissibility(r, z_min).unwrap(),
            2.0,
            1e-12,
            "T at ζ_min",
        );
        close(z_min, 0.279_26, 1e-4, "ζ_min");
        close(2.0 * z_min * (1e5f64 * 0.5).sqrt(), 124.9, 1e-3, "c_min");
    }

    #[test]
    fn above_root_two_damping_hurts() {
        let (z_min, z_max) = damping_range_for_transmissibility(3.0, 0.2).unwrap();
        assert_eq!(z_min, 0.0);
        let z_max = z_max.unwrap();
        close(
            transmissibility(3.0, z_max).unwrap(),
            0.2,
            1e-12,
            "T at ζ_max",
        );
        assert_eq!(damping_range_for_transmissibility(1.2, 0.5), None);
    }

    #[test]
    fn least_damping_for_relative_deflection_meets_it() {
        let r = 0.9;
        let z = least_damping_for_relative(r, 2.0);
        close(
            r * r * amplification(r, z).unwrap(),
            2.0,
            1e-12,
            "Z/Y at ζ_min",
        );
    }

    #[test]
    fn closed_forms_match_the_steady_state_of_time_stepping() {
        use super::super::reference::rk4_steady_state;
        let (wn, zeta): (f64, f64) = (10.0, 0.1);
        let a = zeta * wn;
        for &r in &[0.3, 0.95, 1.0, 1.7, 4.0] {
            let w = r * wn;
            let settle = 40.0 / a; // e^(−40): the transient is far below the tolerance
            // Force F0/m = 1: x = H/ωn²·cos(Ωt − ψ).
            let (x, lag) = rk4_steady_state(
                |t, x, v| (w * t).cos() - 2.0 * a * v - wn * wn * x,
                w,
                settle,
                2000,
            );
            close(
                x,
                amplification(r, zeta).unwrap() / (wn * wn),
                1e-8,
                &format!("forced X at r={r}"),
            );
            close(lag, phase_lag(r, zeta), 1e-8, &format!("forced ψ at r={r}"));
            // Base y = cos Ωt: ẍ = −2a(ẋ − ẏ) − ωn²(x − y).
            let (x, lag) = rk4_steady_state(
                |t, x, v| {
                    let (y, yd) = ((w * t).cos(), -w * (w * t).sin());
                    -2.0 * a * (v - yd) - wn * wn * (x - y)
                },
                w,
                settle,
                2000,
            );
            close(
                x,
                transmissibility(r, zeta).unwrap(),
                1e-8,
                &format!("T at r={r}"),
            );
            close(
                lag,
                base_phase_lag(r, zeta),
                1e-8,
                &format!("base ψ at r={r}"),
            );
        }
    }

    #[test]
    fn sweeps_hit_both_ends_exactly() {
        let lin = sweep_points(1.0, 3.0, 5, false);
        assert_eq!(lin, vec![1.0, 1.5, 2.0, 2.5, 3.0]);
        let log = sweep_points(0.1, 1000.0, 5, true);
        assert_eq!((log[0], log[4]), (0.1, 1000.0));
        close(log[2], 10.0, 1e-14, "log midpoint");
    }
}
