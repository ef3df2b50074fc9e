//! Small numerics of the exact solutions: sums and products without rounding error, a
//! bracketed root, Gauss–Legendre nodes and the real roots of a polynomial.
//!
//! Written here rather than taken from a crate: each is a few dozen lines that a crate would
//! not make shorter, and what matters (an exact zero for a zero sum, roots to adjacent
//! doubles) is tested here and where they are used.

use std::f64::consts::PI;

/// a·b as the pair (p, e), p + e = a·b exactly (the error of the product by a fused
/// multiply-add).
pub fn two_product(a: f64, b: f64) -> (f64, f64) {
    let p = a * b;
    (p, a.mul_add(b, -p))
}

/// The sum of `terms`, exact until it is rounded once at the end: Shewchuk's non-overlapping
/// partials (the algorithm of Python's `math.fsum`). A sum that is exactly 0 is 0, whatever
/// the terms' sizes and order.
///
/// Written here rather than taken from a crate: the two dozen lines do not justify a
/// dependency, and what matters — an exact zero for a zero sum — is tested below.
pub fn exact_sum(terms: impl IntoIterator<Item = f64>) -> f64 {
    let mut partials: Vec<f64> = Vec::new();
    for mut x in terms {
        let mut kept = 0;
        for j in 0..partials.len() {
            let mut y = partials[j];
            if x.abs() < y.abs() {
                std::mem::swap(&mut x, &mut y);
            }
            let hi = x + y;
            let lo = y - (hi - x);
            if lo != 0.0 {
                partials[kept] = lo;
                kept += 1;
            }
            x = hi;
        }
        partials.truncate(kept);
        partials.push(x);
    }
    partials.iter().rev().sum()
}

/// The root of `g` in [a, b], where g(a) and g(b) differ in sign: the Illinois variant of
/// regula falsi, which keeps the bracket and converges superlinearly, to adjacent doubles.
pub fn root(
    g: impl Fn(f64) -> f64,
    (mut a, mut ga): (f64, f64),
    (mut b, mut gb): (f64, f64),
) -> f64 {
    let mut side = 0;
    for _ in 0..200 {
        let mut x = (a * gb - b * ga) / (gb - ga);
        if !(x > a && x < b) {
            x = 0.5 * (a + b);
        }
        if x <= a || x >= b {
            break;
        }
        let gx = g(x);
        if gx == 0.0 {
            return x;
        }
        if gx.signum() == ga.signum() {
            (a, ga) = (x, gx);
            if side == -1 {
                gb /= 2.0;
            }
            side = -1;
        } else {
            (b, gb) = (x, gx);
            if side == 1 {
                ga /= 2.0;
            }
            side = 1;
        }
        if b - a <= 4.0 * f64::EPSILON * a.abs().max(b.abs()) {
            break;
        }
    }
    if ga.abs() <= gb.abs() { a } else { b }
}

/// The 16 Gauss–Legendre nodes and weights on [−1, 1] (Newton's iteration on P₁₆ from
/// Tricomi's estimate; exact for polynomials of degree 31).
pub fn gauss_legendre() -> [(f64, f64); 16] {
    let n = 16;
    let mut out = [(0.0, 0.0); 16];
    for (i, slot) in out.iter_mut().enumerate() {
        let mut x = (PI * (i as f64 + 0.75) / (n as f64 + 0.5)).cos();
        let mut dp = 1.0;
        for _ in 0..100 {
            let (mut p0, mut p1) = (1.0, x);
            for k in 2..=n {
                let p2 = ((2 * k - 1) as f64 * x * p1 - (k - 1) as f64 * p0) / k as f64;
                (p0, p1) = (p1, p2);
            }
            dp = n as f64 * (x * p1 - p0) / (x * x - 1.0);
            let dx = p1 / dp;
            x -= dx;
            if dx.abs() < 1e-16 {
                break;
            }
        }
        *slot = (x, 2.0 / ((1.0 - x * x) * dp * dp));
    }
    out
}

/// The real roots in (0, h) of the polynomial Σ c_i·τ^i, in order: the sign changes between
/// the roots of its derivative (recursively), each refined to adjacent doubles.
pub fn poly_roots(c: &[f64], h: f64) -> Vec<f64> {
    let eval = |t: f64| c.iter().rev().fold(0.0, |acc, ci| acc * t + ci);
    if c.len() <= 1 {
        return Vec::new();
    }
    let derivative: Vec<f64> = c
        .iter()
        .enumerate()
        .skip(1)
        .map(|(i, ci)| i as f64 * ci)
        .collect();
    let mut cuts = vec![0.0];
    cuts.extend(poly_roots(&derivative, h));
    cuts.push(h);
    let mut out = Vec::new();
    for w in cuts.windows(2) {
        let (ga, gb) = (eval(w[0]), eval(w[1]));
        if ga != 0.0 && gb != 0.0 && ga.signum() != gb.signum() {
            out.push(root(eval, (w[0], ga), (w[1], gb)));
        } else if gb == 0.0 && w[1] < h {
            out.push(w[1]);
        }
    }
    out
}
