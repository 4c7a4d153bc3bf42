//! Estimating the level of additive Gaussian noise from the image alone.
//!
//! Donoho and Johnstone's robust estimator (Donoho, Johnstone, "Ideal spatial adaptation by
//! wavelet shrinkage", Biometrika 1994): the finest diagonal coefficients of the orthonormal
//! Haar transform,
//!
//! ```text
//! d(x, y) = ½ (g(2x, 2y) − g(2x+1, 2y) − g(2x, 2y+1) + g(2x+1, 2y+1)),
//! ```
//!
//! one per disjoint 2×2 block, are N(0, σ²) for i.i.d. noise N(0, σ²) on a locally linear
//! image (the diagonal difference annihilates constants and both ramps, and the ½ keeps the
//! unit norm), so σ̂ = median |d| / Φ⁻¹(¾) with Φ⁻¹(¾) = 0.6745: the median ignores the
//! minority of blocks that straddle an edge or texture. With several channels the median runs
//! over the coefficients of all channels together (one σ for the image: the noise of a
//! colour camera is, to first order, the same in each channel).
//!
//! Biases to know: on strongly textured photographs the estimate is a little high (texture
//! leaks into d), and where values were clipped to [0, 1] the noise is smaller than σ, so a
//! mostly saturated image is under-estimated. Measured in docs/phasefield.md ("Photographs").

use crate::PhaseFieldError;
use stokes_complex::Image;

/// Φ⁻¹(¾): the median of |N(0, 1)|.
pub const MAD_TO_SIGMA: f64 = 0.674_489_750_196_081_7;

/// The finest Haar diagonal coefficients of one channel (row-major values of a
/// `width × height` image), one per disjoint 2×2 block; an odd last row or column is left
/// out.
pub fn haar_diagonal(values: &[f64], width: usize, height: usize) -> Vec<f64> {
    let mut out = Vec::with_capacity((width / 2) * (height / 2));
    for y in (0..height / 2 * 2).step_by(2) {
        for x in (0..width / 2 * 2).step_by(2) {
            let a = values[x + width * y];
            let b = values[x + 1 + width * y];
            let c = values[x + width * (y + 1)];
            let d = values[x + 1 + width * (y + 1)];
            out.push(0.5 * (a - b - c + d));
        }
    }
    out
}

/// The median of the absolute values (of a non-empty slice; NaN-free input).
fn median_abs(values: &mut [f64]) -> f64 {
    for x in values.iter_mut() {
        *x = x.abs();
    }
    let n = values.len();
    let mid = n / 2;
    let (_, m, _) = values.select_nth_unstable_by(mid, f64::total_cmp);
    let hi = *m;
    if n % 2 == 1 {
        hi
    } else {
        // the lower middle is the largest of the lower half
        let lo = values[..mid]
            .iter()
            .copied()
            .fold(f64::NEG_INFINITY, f64::max);
        0.5 * (lo + hi)
    }
}

/// σ̂ = median |d| / 0.6745 over the finest Haar diagonal coefficients of every channel
/// (see the module documentation), in the image's value unit ([0, 1] grey levels).
///
/// # Errors
/// [`PhaseFieldError::InvalidParameter`] for an image narrower or lower than 2 pixels (no
/// 2×2 block).
pub fn estimate_sigma(image: &Image) -> Result<f64, PhaseFieldError> {
    let (w, h) = (image.width(), image.height());
    if w < 2 || h < 2 {
        return Err(PhaseFieldError::InvalidParameter {
            name: "image",
            value: format!("{w}×{h}"),
            reason: "the noise estimate needs at least one 2×2 block of pixels",
        });
    }
    let mut d: Vec<f64> = (0..image.channels())
        .flat_map(|c| haar_diagonal(&image.channel(c), w, h))
        .collect();
    Ok(median_abs(&mut d) / MAD_TO_SIGMA)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::synthetic;

    #[test]
    fn the_diagonal_coefficient_kills_constants_and_ramps_and_keeps_unit_norm() {
        // 4×2 image: a + 0.3x − 0.2y plus a checkerboard of amplitude 1 on the second block
        let w = 4;
        let mut vals: Vec<f64> = (0..8)
            .map(|p| 0.5 + 0.3 * (p % w) as f64 - 0.2 * (p / w) as f64)
            .collect();
        for (p, v) in vals.iter_mut().enumerate() {
            let (x, y) = (p % w, p / w);
            if x >= 2 {
                *v += if (x + y) % 2 == 0 { 1.0 } else { -1.0 };
            }
        }
        let d = haar_diagonal(&vals, w, 2);
        assert_eq!(d.len(), 2);
        assert!(d[0].abs() < 1e-12, "ramp block gives {}", d[0]);
        // checkerboard: ½(1 + 1 + 1 + 1) = 2 = its ℓ² norm
        assert!((d[1] - 2.0).abs() < 1e-12, "checkerboard gives {}", d[1]);
    }

    #[test]
    fn median_of_absolute_values() {
        assert_eq!(median_abs(&mut [3.0, -1.0, 2.0]), 2.0);
        assert_eq!(median_abs(&mut [-4.0, 1.0, 2.0, -3.0]), 2.5);
    }

    #[test]
    fn sigma_of_pure_noise_and_of_a_noisy_scene() {
        for &sigma in &[0.02, 0.05, 0.1, 0.2] {
            let flat = Image::new(128, 128, 1, vec![0.5; 128 * 128]).unwrap();
            let noisy = synthetic::gaussian_noise(&flat, sigma, 3);
            let s = estimate_sigma(&noisy).unwrap();
            assert!((s / sigma - 1.0).abs() < 0.05, "flat: σ {sigma} → {s}");
            // edges of the scene touch a minority of blocks: within 10 %
            let scene = synthetic::gaussian_noise(&synthetic::shapes(128, 128, 3), sigma, 5);
            let s = estimate_sigma(&scene).unwrap();
            assert!((s / sigma - 1.0).abs() < 0.1, "scene: σ {sigma} → {s}");
        }
        // a clean piecewise-constant image has (almost) no noise
        let s = estimate_sigma(&synthetic::shapes(128, 128, 1)).unwrap();
        assert!(s < 1e-3, "clean scene → {s}");
    }

    #[test]
    fn too_small_an_image_is_an_error() {
        let one = Image::new(1, 5, 1, vec![0.0; 5]).unwrap();
        assert!(matches!(
            estimate_sigma(&one),
            Err(PhaseFieldError::InvalidParameter { name: "image", .. })
        ));
    }
}
