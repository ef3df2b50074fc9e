//! Balance quality: ISO 21940-11 grades and the API 610/617 residual-unbalance tolerance.
//!
//! ```text
//! balance quality   G = e·Ω                      (mm/s; e = U/m_r the mass eccentricity)
//! ISO permissible   U_per = G·m_r/Ω              (1000·G·m/Ω g·mm with G in mm/s, m in kg, Ω in rad/s)
//! API 610/617       U = 6350·W/N                 (g·mm; W the rotor mass in kg, N the speed in rpm)
//! ```
//! Sources: ISO 21940-11:2016 (grades G0.4 … G4000, each 2.5 times the last); API 610 and
//! API 617 (the 4W/N oz·in tolerance, 6350·W/N in SI).

/// The ISO 21940-11 balance grades, mm/s.
pub const ISO_GRADES: [f64; 11] = [
    0.4, 1.0, 2.5, 6.3, 16.0, 40.0, 100.0, 250.0, 630.0, 1600.0, 4000.0,
];

/// The coarsest grade G with G ≤ `quality_mm_s` (e·Ω allowed); `None` below G0.4.
///
/// ```
/// use vibration_api::solver::balancing::required_grade;
/// assert_eq!(required_grade(20.0), Some(16.0));
/// assert_eq!(required_grade(6.3), Some(6.3));
/// assert_eq!(required_grade(0.3), None);
/// ```
pub fn required_grade(quality_mm_s: f64) -> Option<f64> {
    ISO_GRADES
        .iter()
        .rev()
        .copied()
        .find(|g| *g <= quality_mm_s)
}

/// U_per = G·m_r/Ω, kg·m, for a grade G (mm/s), rotor mass m_r (kg) and speed Ω (rad/s).
pub fn iso_permissible_unbalance(grade_mm_s: f64, rotor_mass: f64, omega: f64) -> f64 {
    grade_mm_s * 1e-3 * rotor_mass / omega
}

/// The API 610/617 tolerance U = 6350·W/N g·mm, returned in kg·m, for W in kg and N in rpm.
pub fn api_tolerance(rotor_mass: f64, rpm: f64) -> f64 {
    6350.0 * rotor_mass / rpm * 1e-6
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn iso_formula_is_1000_g_m_over_omega_in_g_mm() {
        // G6.3, 100 kg at 3000 rpm: 1000·6.3·100/314.159 = 2005.3 g·mm.
        let omega = 3000.0 / 60.0 * std::f64::consts::TAU;
        let u = iso_permissible_unbalance(6.3, 100.0, omega) * 1e6;
        assert!((u - 1000.0 * 6.3 * 100.0 / omega).abs() < 1e-9, "{u}");
        assert!((u - 2005.35).abs() < 0.01);
    }

    #[test]
    fn api_tolerance_is_6350_w_over_n() {
        assert!((api_tolerance(100.0, 3000.0) * 1e6 - 211.666_666_666_666_7).abs() < 1e-9);
    }

    #[test]
    fn grades_rise_by_2_5() {
        for w in ISO_GRADES.windows(2) {
            let ratio = w[1] / w[0];
            assert!((ratio - 2.5).abs() < 0.06, "{w:?}");
        }
    }
}
