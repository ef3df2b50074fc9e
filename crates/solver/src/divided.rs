//! Divided differences of t ↦ e^{z·t}, accurate however close the nodes are.
//!
//! The response of m·ẍ + c·ẋ + k·x = e^{iΩt} from rest is, by partial fractions of
//! 1/(m·(s − s₁)(s − s₂)(s − iΩ)),
//!
//! ```text
//! x(t) = E[s₁, s₂, iΩ](t) / m,      ẋ(t) = (s₁·E[s₁, s₂, iΩ](t) + E[s₂, iΩ](t)) / m
//! ```
//!
//! where E\[a, b\](t) = (e^{bt} − e^{at})/(b − a) and E[a, b, c] = (E[a, b] − E[b, c])/(a − c) are
//! the divided differences of the exponential over the roots s₁, s₂ and the forcing iΩ (the
//! velocity by the Leibniz rule for the divided differences of s·e^{st}). Written out, these are
//! the textbook particular-plus-homogeneous solution; evaluated as they stand they cancel
//! catastrophically as Ω → ωn (undamped or lightly damped resonance) or as ζ → 1, where nodes
//! meet. Here:
//!
//! - E[a, b] = t·e^{at}·φ₁((b − a)·t) with φ₁(z) = (e^z − 1)/z by its series near 0, the node
//!   of larger real part taken as a so that nothing overflows;
//! - E[a, b, c] divides by the difference of the two nodes farthest apart, which is no smaller
//!   than a third of the spread, so that two close nodes cost no digits; when all three lie
//!   within 1/t of each other, the series E[a, b, c] = e^{at}·t²·Σₖ tᵏ·hₖ(b − a, c − a)/(k + 2)!
//!   (hₖ the complete homogeneous symmetric polynomial) is used instead.
//!
//! Source: A. McCurdy, K. C. Ng, B. N. Parlett, "Accurate computation of divided differences of
//! the exponential function", Math. Comp. 43 (1984) 501–528; the Leibniz rule for divided
//! differences (de Boor, *A Practical Guide to Splines*, ch. I).

use std::ops::{Add, Div, Mul, Neg, Sub};

/// A complex number with the arithmetic the divided differences need.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct C {
    /// Real part.
    pub re: f64,
    /// Imaginary part.
    pub im: f64,
}

impl C {
    /// re + i·im.
    pub const fn new(re: f64, im: f64) -> C {
        C { re, im }
    }

    /// |z|.
    pub fn abs(self) -> f64 {
        self.re.hypot(self.im)
    }

    /// e^z.
    pub fn exp(self) -> C {
        let m = self.re.exp();
        let (s, c) = self.im.sin_cos();
        // An imaginary part of exactly 0 keeps e^x real (no 0·∞ when m overflows).
        if self.im == 0.0 {
            return C::new(m, 0.0);
        }
        C::new(m * c, m * s)
    }

    /// x·z for a real x.
    pub fn scale(self, x: f64) -> C {
        C::new(self.re * x, self.im * x)
    }
}

impl Add for C {
    type Output = C;
    fn add(self, o: C) -> C {
        C::new(self.re + o.re, self.im + o.im)
    }
}

impl Sub for C {
    type Output = C;
    fn sub(self, o: C) -> C {
        C::new(self.re - o.re, self.im - o.im)
    }
}

impl Neg for C {
    type Output = C;
    fn neg(self) -> C {
        C::new(-self.re, -self.im)
    }
}

impl Mul for C {
    type Output = C;
    fn mul(self, o: C) -> C {
        C::new(
            self.re * o.re - self.im * o.im,
            self.re * o.im + self.im * o.re,
        )
    }
}

impl Div for C {
    type Output = C;
    /// Smith's algorithm: no overflow in forming |o|².
    fn div(self, o: C) -> C {
        if o.re.abs() >= o.im.abs() {
            let r = o.im / o.re;
            let d = o.re + o.im * r;
            C::new((self.re + self.im * r) / d, (self.im - self.re * r) / d)
        } else {
            let r = o.re / o.im;
            let d = o.re * r + o.im;
            C::new((self.re * r + self.im) / d, (self.im * r - self.re) / d)
        }
    }
}

/// φ₁(z) = (e^z − 1)/z, 1 at z = 0: its Taylor series Σ zᵏ/(k + 1)! for |z| < 1/2, where the
/// subtraction would cancel.
pub fn phi1(z: C) -> C {
    if z.abs() >= 0.5 {
        return (z.exp() - C::new(1.0, 0.0)) / z;
    }
    let mut term = C::new(1.0, 0.0);
    let mut sum = term;
    for k in 1..30 {
        term = (term * z).scale(1.0 / (k as f64 + 1.0));
        sum = sum + term;
        if term.abs() <= f64::EPSILON * 1e-3 * sum.abs() {
            break;
        }
    }
    sum
}

/// E\[a, b\](t) = (e^{bt} − e^{at})/(b − a); t·e^{at} when a = b.
pub fn first(a: C, b: C, t: f64) -> C {
    // The node of larger real part as the base: φ₁ of an argument with Re ≤ 0 is bounded.
    let (a, b) = if a.re >= b.re { (a, b) } else { (b, a) };
    (a.scale(t)).exp() * phi1((b - a).scale(t)).scale(t)
}

/// E\[a, b, c\](t), symmetric in the nodes.
pub fn second(a: C, b: C, c: C, t: f64) -> C {
    let gaps = [(b - c).abs(), (a - c).abs(), (a - b).abs()];
    let spread = gaps.iter().copied().fold(0.0, f64::max);
    if spread * t < 1.0 {
        return second_series(a, b, c, t);
    }
    // The pair farthest apart at the ends, the third node in the middle.
    let (x, y, z) = if gaps[1] >= gaps[0] && gaps[1] >= gaps[2] {
        (a, b, c)
    } else if gaps[0] >= gaps[2] {
        (b, a, c)
    } else {
        (a, c, b)
    };
    (first(x, y, t) - first(y, z, t)) / (x - z)
}

/// E\[a, b, c\](t) = e^{at}·t²·Σₖ tᵏ·hₖ(b − a, c − a)/(k + 2)!, for nodes within 1/t of each
/// other (each term is then at most (k + 1)/(k + 2)!).
fn second_series(a: C, b: C, c: C, t: f64) -> C {
    let (d1, d2) = ((b - a).scale(t), (c - a).scale(t));
    // p_k = Σ_{i+j=k} d1^i·d2^j = d1^k + d2·p_{k−1}, with the powers of t folded in.
    let mut d1k = C::new(1.0, 0.0);
    let mut p = C::new(1.0, 0.0);
    let mut factorial = 2.0;
    let mut sum = p.scale(1.0 / factorial);
    for k in 1..40 {
        d1k = d1k * d1;
        p = d1k + d2 * p;
        factorial *= k as f64 + 2.0;
        let term = p.scale(1.0 / factorial);
        sum = sum + term;
        if term.abs() <= f64::EPSILON * 1e-3 * sum.abs() {
            break;
        }
    }
    a.scale(t).exp() * sum.scale(t * t)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn close(got: C, want: C, tol: f64, what: &str) {
        let err = (got - want).abs();
        let scale = want.abs().max(1e-300);
        assert!(
            err <= tol * scale,
            "{what}: got {got:?}, want {want:?}, relative error {:e}",
            err / scale
        );
    }

    #[test]
    fn separated_nodes_agree_with_the_textbook_formula() {
        let (a, b, c) = (C::new(-0.3, 2.0), C::new(-0.3, -2.0), C::new(0.0, 5.0));
        let t = 1.7;
        let e = |z: C| z.scale(t).exp();
        let want = ((e(a) - e(b)) / (a - b) - (e(b) - e(c)) / (b - c)) / (a - c);
        close(second(a, b, c, t), want, 1e-14, "E[a,b,c]");
        close(first(a, c, t), (e(c) - e(a)) / (c - a), 1e-15, "E[a,c]");
    }

    #[test]
    fn coincident_nodes_are_the_derivatives() {
        // E[a, a](t) = t·e^{at}; E[a, a, a](t) = t²·e^{at}/2.
        let a = C::new(-0.5, 3.0);
        let t = 2.5;
        close(first(a, a, t), a.scale(t).exp().scale(t), 1e-15, "E[a,a]");
        close(
            second(a, a, a, t),
            a.scale(t).exp().scale(t * t / 2.0),
            1e-15,
            "E[a,a,a]",
        );
        // E[a, a, c] = (t·e^{at} − E[a, c])/(a − c).
        let c = C::new(0.0, -3.0);
        let want = (first(a, a, t) - first(a, c, t)) / (a - c);
        close(second(a, a, c, t), want, 1e-14, "E[a,a,c]");
    }

    #[test]
    fn nodes_a_hair_apart_lose_no_digits() {
        // E[a, a+δ] = t·e^{at}·(1 + z/2 + z²/6 + z³/24 + …), z = δt ≤ 3e−4: four terms are
        // exact to the last bit.
        let a = C::new(0.0, 10.0);
        let t = 3.0;
        for k in 4..=16 {
            let d = C::new(0.0, 10f64.powi(-k));
            let z = d.scale(t);
            let series = C::new(1.0, 0.0)
                + z.scale(0.5)
                + (z * z).scale(1.0 / 6.0)
                + (z * z * z).scale(1.0 / 24.0);
            let want = a.scale(t).exp().scale(t) * series;
            close(first(a, a + d, t), want, 1e-14, "E[a,a+δ]");
        }
    }

    #[test]
    fn the_series_and_the_division_meet_continuously() {
        // Either side of the switch at spread·t = 1, the two evaluations agree.
        let a = C::new(-0.2, 1.0);
        for spread in [0.999_999, 1.000_001] {
            let b = a + C::new(0.0, spread);
            let c = a + C::new(0.0, spread / 3.0);
            let t = 1.0;
            let series = second_series(a, b, c, t);
            let divided = (first(a, c, t) - first(c, b, t)) / (a - b);
            close(series, divided, 1e-14, "series vs division");
        }
    }
}
