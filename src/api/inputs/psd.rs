//! A base-acceleration PSD by breakpoints (random vibration, the damage spectrum of an
//! environment).

use crate::api::ctx::Ctx;
use crate::api::request::declare::{Column, check_pairs, request};
use crate::api::request::input::Reader;
use crate::api::request::pointer::pointer;
use crate::solver::random::Psd;
use crate::units::num;
use utoipa::ToSchema;

/// A PSD's breakpoints at `at`: as many values as frequencies, at least two, the frequencies
/// increasing. Whether they are (each refusal recorded).
pub fn breakpoints(
    r: &mut Reader,
    at: &str,
    (fk, f): (&str, &[f64]),
    (gk, g): (&str, &[f64]),
) -> bool {
    if !check_pairs(r, at, (fk, f), (gk, g)) {
        return false;
    }
    if f.len() < 2 {
        r.error(
            pointer(at, fk),
            format!(
                "needs at least two breakpoints (a PSD is a band), got {}",
                f.len()
            ),
        );
        return false;
    }
    if let Some(i) = f.windows(2).position(|w| w[1] <= w[0]) {
        r.error(
            pointer(&pointer(at, fk), &(i + 1).to_string()),
            format!(
                "frequencies must increase: {} Hz after {} Hz",
                num(f[i + 1]),
                num(f[i])
            ),
        );
        return false;
    }
    true
}

/// The base-acceleration PSD, one-sided, by breakpoints: a power law (a straight line on
/// log-log axes) between two, zero outside the first and the last.
#[request(validate)]
#[derive(ToSchema)]
pub struct PsdInput {
    /// Breakpoint frequencies, Hz (numbers, or strings with a unit): at least two, > 0,
    /// increasing; up to 10,000.
    #[field(quantity = FREQUENCY, max_items = 10_000)]
    #[schema(example = json!([20, 80, 350, 2000]), value_type = Vec<Qty>)]
    pub frequencies: Column,
    /// The PSD at each, > 0: (m/s²)²/Hz as numbers, or strings such as "0.04 g^2/Hz" (g is
    /// standard gravity here).
    #[field(quantity = ACCELERATION_PSD, max_items = 10_000)]
    #[schema(example = json!(["0.01 g^2/Hz", "0.04 g^2/Hz", "0.04 g^2/Hz", "0.007 g^2/Hz"]), value_type = Vec<Qty>)]
    pub values: Column,
}

impl PsdInput {
    /// A band of increasing frequencies above 0, and values above 0 (log-log interpolation).
    fn validate(&mut self, r: &mut Reader, at: &str, _: &Ctx) {
        let (k, f, g) = (Self::KEYS, &self.frequencies.0, &self.values.0);
        let item = |key: &str, i: usize| pointer(&pointer(at, key), &i.to_string());
        // Its other refusals are recorded too when only the order is wrong.
        if !breakpoints(r, at, (k.frequencies, f), (k.values, g))
            && (f.len() < 2 || f.len() != g.len())
        {
            return;
        }
        if f[0] <= 0.0 {
            r.error(
                item(k.frequencies, 0),
                format!(
                    "must be greater than 0 (log-log interpolation), got {}",
                    num(f[0])
                ),
            );
        }
        if let Some(i) = g.iter().position(|v| *v <= 0.0) {
            r.error(
                item(k.values, i),
                format!(
                    "must be greater than 0 (log-log interpolation; leave a band out instead of \
                     giving it 0), got {}",
                    num(g[i])
                ),
            );
        }
    }

    /// The PSD as the solver takes it.
    pub fn psd(&self) -> Psd {
        Psd::new(&self.frequencies.0, &self.values.0)
    }
}
