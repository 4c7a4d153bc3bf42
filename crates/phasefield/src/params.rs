//! Parameter-free restoration: α and λ chosen from the image.
//!
//! 1. **Noise level.** σ̂ from the finest Haar diagonal coefficients ([`crate::noise`]).
//! 2. **λ from σ̂.** The v-system makes v drop where the squared jump of u across an edge
//!    exceeds about λ/(4ε); noise leaves jumps of order σ in u, so the λ that ignores noise
//!    and keeps edges scales as σ²: λ = [`LAMBDA_AT_SIGMA_0_1`] · (σ̂ / 0.1)² (the constant
//!    measured on photographs at σ = 0.1, docs/phasefield.md "Photographs"), per channel
//!    count as the default λ is (several channels sum their squared jumps: λ × n).
//! 3. **α by the discrepancy principle** (Morozov 1966): the restoration should differ from
//!    the data by about the noise, so α is the root of
//!    r(α) = (1/|K|) Σ_{known pixels, channels} (u_α − g)² = τ σ̂²,
//!    with τ = [`DISCREPANCY_TAU`] (< 1: an image with texture keeps some of what the
//!    noise-level residual would remove; measured). r decreases with α (larger α: closer to
//!    the data); the root is found by the secant method on (log α, log r) through the last
//!    two runs (steps of at most ×8, kept inside the bracket once there is one), from
//!    α₀ = 0.1 · (0.1/σ̂), in at most [`MAX_EVALUATIONS`] full restorations, to
//!    a relative residual error of [`DISCREPANCY_RTOL`]; the run closest to the target is the
//!    result. A run that ends at the cap says so ([`AutoParams::converged`] false).
//!
//! An image whose σ̂ is below [`MIN_SIGMA`] (already clean, or synthetic) is restored once
//! with the classic defaults (α = 0.1, λ = 0.01) and says so ([`AutoParams::rule`]).

use crate::PhaseFieldError;
use crate::images::{Restoration, RestoreOptions, known_pixels, restore};
use crate::model::{DEFAULT_ALPHA, DEFAULT_LAMBDA, Event};
use stokes_complex::Image;

/// λ per channel at σ̂ = 0.1 (λ scales as σ̂²).
pub const LAMBDA_AT_SIGMA_0_1: f64 = 0.01;
/// The discrepancy target as a fraction of σ̂²: r(α) = τ σ̂².
pub const DISCREPANCY_TAU: f64 = 0.9;
/// The relative tolerance on r(α) / (τ σ̂²) − 1.
pub const DISCREPANCY_RTOL: f64 = 0.03;
/// The most restorations the α search runs.
pub const MAX_EVALUATIONS: usize = 6;
/// Below this σ̂ the image is taken as clean: the classic defaults are used.
pub const MIN_SIGMA: f64 = 0.005;
/// The α search stays inside [ALPHA_MIN, ALPHA_MAX].
pub const ALPHA_MIN: f64 = 1e-3;
/// See [`ALPHA_MIN`].
pub const ALPHA_MAX: f64 = 50.0;

/// How the parameters were chosen.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[non_exhaustive]
pub enum Rule {
    /// σ̂, λ(σ̂) and the discrepancy principle on α.
    Discrepancy,
    /// σ̂ below [`MIN_SIGMA`]: the classic defaults.
    CleanImage,
}

impl Rule {
    /// The name written in reports ("discrepancy", "clean-image").
    pub fn name(self) -> &'static str {
        match self {
            Rule::Discrepancy => "discrepancy",
            Rule::CleanImage => "clean-image",
        }
    }
}

/// What the parameter choice found.
#[derive(Clone, Debug, PartialEq)]
pub struct AutoParams {
    /// The rule used.
    pub rule: Rule,
    /// The estimated noise level σ̂ (grey levels in [0, 1]).
    pub sigma: f64,
    /// The chosen α.
    pub alpha: f64,
    /// The chosen λ.
    pub lambda: f64,
    /// The target residual τ σ̂² (mean squared, per known pixel and channel).
    pub target: f64,
    /// The residual r(α) of the result.
    pub residual: f64,
    /// Every (α, r(α)) tried, in order.
    pub tried: Vec<(f64, f64)>,
    /// Whether |r/target − 1| ≤ [`DISCREPANCY_RTOL`] was reached (true for
    /// [`Rule::CleanImage`]).
    pub converged: bool,
}

/// The mean squared difference (u − g)² over the known pixels and all channels.
fn residual(u: &Image, g: &Image, known: Option<&[bool]>) -> f64 {
    let c = g.channels();
    let (mut s, mut n) = (0.0, 0usize);
    for (p, (a, b)) in u.data().chunks(c).zip(g.data().chunks(c)).enumerate() {
        if known.is_none_or(|k| k[p]) {
            s += a.iter().zip(b).map(|(x, y)| (x - y) * (x - y)).sum::<f64>();
            n += c;
        }
    }
    s / n.max(1) as f64
}

/// λ for the noise level σ̂ and `channels` channels (see the module documentation).
pub fn lambda_for_sigma(sigma: f64, channels: usize) -> f64 {
    LAMBDA_AT_SIGMA_0_1 * (sigma / 0.1).powi(2) * channels as f64
}

/// Restores `image` (with an optional inpainting mask) with α and λ chosen from the image
/// (see the module documentation); the other fields of `base` (layout, ε schedule, stopping
/// rule, solver, seed) are used as given, its α and λ are ignored.
///
/// # Errors
/// As [`restore`], and [`crate::noise::estimate_sigma`]'s.
pub fn restore_auto(
    image: &Image,
    mask: Option<&Image>,
    base: &RestoreOptions,
    mut observer: impl FnMut(Event<'_>),
) -> Result<(Restoration, AutoParams), PhaseFieldError> {
    let sigma = crate::noise::estimate_sigma(image)?;
    let known = match mask {
        Some(m) => Some(known_pixels(image, m)?),
        None => None,
    };
    let run = |alpha: f64, lambda: f64, obs: &mut dyn FnMut(Event<'_>)| {
        let mut o = base.clone();
        o.alpha = alpha;
        o.schedule.lambdas = vec![lambda];
        restore(image, mask, &o, obs)
    };
    if sigma < MIN_SIGMA {
        let lambda = DEFAULT_LAMBDA;
        let r = run(DEFAULT_ALPHA, lambda, &mut observer)?;
        let res = residual(&r.u, image, known.as_deref());
        return Ok((
            r,
            AutoParams {
                rule: Rule::CleanImage,
                sigma,
                alpha: DEFAULT_ALPHA,
                lambda,
                target: res,
                residual: res,
                tried: vec![(DEFAULT_ALPHA, res)],
                converged: true,
            },
        ));
    }
    let lambda = lambda_for_sigma(sigma, image.channels());
    let target = DISCREPANCY_TAU * sigma * sigma;
    let mut tried: Vec<(f64, f64)> = Vec::new();
    let mut best: Option<(f64, Restoration, f64)> = None; // (|log r/t|, result, α)
    // bracket in log α: lo has r > target (too smooth), hi has r < target
    let (mut lo, mut hi): (Option<(f64, f64)>, Option<(f64, f64)>) = (None, None);
    let mut alpha = (0.1 * (0.1 / sigma)).clamp(ALPHA_MIN, ALPHA_MAX);
    let mut converged = false;
    for _ in 0..MAX_EVALUATIONS {
        let r = run(alpha, lambda, &mut observer)?;
        let res = residual(&r.u, image, known.as_deref());
        tried.push((alpha, res));
        let miss = (res / target).ln().abs();
        if best.as_ref().is_none_or(|(m, _, _)| miss < *m) {
            best = Some((miss, r, alpha));
        }
        if (res / target - 1.0).abs() <= DISCREPANCY_RTOL {
            converged = true;
            break;
        }
        let point = (alpha.ln(), res.ln());
        if res > target {
            lo = Some(point);
        } else {
            hi = Some(point);
        }
        let t = target.ln();
        // the secant through the last two runs (r is a power of α to first order; measured
        // exponents −0.1 to −1), else r ∝ 1/α; at most ×8 per step, inside the bracket
        let slope = match tried.as_slice() {
            [.., (a0, r0), (a1, r1)] if (a1 / a0).ln().abs() > 1e-12 => {
                ((r1 / r0).ln() / (a1 / a0).ln()).min(-0.05)
            }
            _ => -1.0,
        };
        let step = ((t - point.1) / slope).clamp(-(8f64.ln()), 8f64.ln());
        let mut x = point.0 + step;
        if let (Some(a), Some(b)) = (lo, hi) {
            let (x0, x1) = (a.0.min(b.0), a.0.max(b.0));
            let margin = 0.1 * (x1 - x0);
            x = x.clamp(x0 + margin, x1 - margin);
        }
        alpha = x.exp().clamp(ALPHA_MIN, ALPHA_MAX);
        if tried.iter().any(|&(a, _)| (a / alpha - 1.0).abs() < 1e-9) {
            break; // pinned at a bound of the α range
        }
    }
    let (_, r, alpha) = best.expect("at least one evaluation");
    let res = tried
        .iter()
        .find(|&&(a, _)| a == alpha)
        .map(|&(_, x)| x)
        .unwrap_or(f64::NAN);
    Ok((
        r,
        AutoParams {
            rule: Rule::Discrepancy,
            sigma,
            alpha,
            lambda,
            target,
            residual: res,
            tried,
            converged,
        },
    ))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::images::{psnr, quantize};
    use crate::synthetic;

    #[test]
    fn lambda_scales_with_sigma_squared_and_channels() {
        assert!((lambda_for_sigma(0.1, 1) - LAMBDA_AT_SIGMA_0_1).abs() < 1e-15);
        assert!((lambda_for_sigma(0.2, 1) / lambda_for_sigma(0.1, 1) - 4.0).abs() < 1e-12);
        assert!((lambda_for_sigma(0.1, 3) / lambda_for_sigma(0.1, 1) - 3.0).abs() < 1e-12);
    }

    #[test]
    fn the_residual_counts_known_pixels_only() {
        let g = Image::new(2, 1, 1, vec![0.0, 0.0]).unwrap();
        let u = Image::new(2, 1, 1, vec![0.5, 2.0]).unwrap();
        assert!((residual(&u, &g, None) - (0.25 + 4.0) / 2.0).abs() < 1e-15);
        assert!((residual(&u, &g, Some(&[true, false])) - 0.25).abs() < 1e-15);
    }

    #[test]
    fn the_discrepancy_principle_keeps_its_closest_run_and_denoises() {
        let clean = synthetic::shapes(48, 48, 1);
        for (sigma, seed, min_gain) in [(0.1, 3, 8.0), (0.2, 4, 5.5)] {
            let noisy = synthetic::gaussian_noise(&clean, sigma, seed);
            let (r, p) = restore_auto(&noisy, None, &RestoreOptions::default(), |_| {}).unwrap();
            println!("σ {sigma}: {p:?}");
            assert_eq!(p.rule, Rule::Discrepancy);
            assert!(
                (p.sigma / sigma - 1.0).abs() < 0.15,
                "σ̂ {} for {sigma}",
                p.sigma
            );
            // the result is the run recorded for the chosen α, the closest to the target
            assert!((residual(&r.u, &noisy, None) - p.residual).abs() < 1e-12);
            assert!(p.tried.contains(&(p.alpha, p.residual)));
            let miss = |x: f64| (x / p.target).ln().abs();
            assert!(p.tried.iter().all(|&(_, x)| miss(p.residual) <= miss(x)));
            assert_eq!(
                p.converged,
                (p.residual / p.target - 1.0).abs() <= DISCREPANCY_RTOL,
                "{p:?}"
            );
            assert!(p.tried.len() <= MAX_EVALUATIONS);
            let gain =
                psnr(&quantize(&r.u, 8).unwrap(), &clean).unwrap() - psnr(&noisy, &clean).unwrap();
            assert!(gain > min_gain, "σ {sigma}: gain {gain} dB");
        }
    }

    #[test]
    fn a_clean_image_keeps_the_classic_defaults() {
        let clean = synthetic::shapes(24, 24, 1);
        let (_, p) = restore_auto(&clean, None, &RestoreOptions::default(), |_| {}).unwrap();
        assert_eq!(p.rule, Rule::CleanImage);
        assert_eq!((p.alpha, p.lambda), (DEFAULT_ALPHA, DEFAULT_LAMBDA));
        assert_eq!(p.tried.len(), 1);
    }
}
