//! Lobachevsky's function (the triangle geometry itself is [`stokes_dec::triangle`]).

use std::f64::consts::PI;
use std::sync::OnceLock;

/// The number of terms of the Clausen series: on |θ| ≤ π the n-th term is below
/// `q^n / (2n²)` with `q = (θ/2π)² ≤ 1/4`, under 1e-17 for n = 24.
const CLAUSEN_TERMS: usize = 24;

/// The coefficients `cₙ = ζ(2n) / (n(2n+1))`, n = 1..=CLAUSEN_TERMS.
fn clausen_coefficients() -> &'static [f64; CLAUSEN_TERMS] {
    static C: OnceLock<[f64; CLAUSEN_TERMS]> = OnceLock::new();
    C.get_or_init(|| {
        let mut c = [0.0; CLAUSEN_TERMS];
        for (i, ci) in c.iter_mut().enumerate() {
            let n = i + 1;
            let zeta = match n {
                1 => PI * PI / 6.0,
                2 => PI.powi(4) / 90.0,
                _ => {
                    // Σ_{k ≤ 64} k^{−2n} plus the tail ∫_{64.5}^∞ x^{−2n} dx
                    let p = 2 * n as i32;
                    let mut s = 64.5f64.powi(1 - p) / (p - 1) as f64;
                    for k in (1..=64).rev() {
                        s += (k as f64).powi(-p);
                    }
                    s
                }
            };
            *ci = zeta / (n as f64 * (2.0 * n as f64 + 1.0));
        }
        c
    })
}

/// Clausen's function `Cl₂(θ) = −∫₀^θ ln|2 sin(t/2)| dt`, by the series
/// `Cl₂(θ) = θ − θ ln|θ| + θ Σₙ ζ(2n)/(n(2n+1)) · (θ/2π)^{2n}` on `[−π, π]` (θ reduced
/// mod 2π; Cl₂ is odd and 2π-periodic), summed by Horner's rule. Absolute error ~1e-16.
pub(crate) fn clausen2(theta: f64) -> f64 {
    let two_pi = 2.0 * PI;
    let mut x = theta.rem_euclid(two_pi);
    if x > PI {
        x -= two_pi;
    }
    if x == 0.0 {
        return 0.0;
    }
    let c = clausen_coefficients();
    let q = (x / two_pi) * (x / two_pi);
    let mut s = 0.0;
    for &ci in c.iter().rev() {
        s = (s + ci) * q;
    }
    x - x * x.abs().ln() + x * s
}

/// Lobachevsky's function `Л(x) = −∫₀ˣ ln|2 sin t| dt = Cl₂(2x)/2`.
pub(crate) fn lobachevsky(x: f64) -> f64 {
    0.5 * clausen2(2.0 * x)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lobachevsky_known_values_and_derivative() {
        // Cl₂(π/2) = Catalan's constant, Cl₂(π/3) = 1.0149416064096536…
        assert!((clausen2(PI / 2.0) - 0.915_965_594_177_219).abs() < 1e-15);
        assert!((clausen2(PI / 3.0) - 1.014_941_606_409_653_6).abs() < 1e-15);
        assert!(lobachevsky(PI / 2.0).abs() < 1e-15);
        assert!(lobachevsky(PI).abs() < 1e-15);
        // Л'(x) = −ln|2 sin x|, by central differences at several points
        for &x in &[0.05, 0.3, 1.0, 1.5, 2.0, 2.9] {
            let h = 1e-5;
            let d = (lobachevsky(x + h) - lobachevsky(x - h)) / (2.0 * h);
            assert!((d + (2.0 * f64::sin(x)).ln()).abs() < 1e-7, "x = {x}");
        }
    }
}
