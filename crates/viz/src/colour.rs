//! Colour maps: scalars to RGB in [0, 1]³, palettes for curves, and RGB to bytes.

use crate::VizError;
use stokes_complex::input::check_len;
use stokes_complex::io::MeshData;

/// A perceptually ordered colour map for scalar fields, close to matplotlib's viridis: dark
/// blue (0) through teal and green to yellow (1); values outside [0, 1] are clamped and NaN
/// is drawn grey. Piecewise linear between eight anchor colours.
pub fn viridis(t: f64) -> [f64; 3] {
    const ANCHORS: [[f64; 3]; 8] = [
        [0.267, 0.005, 0.329],
        [0.275, 0.194, 0.497],
        [0.213, 0.359, 0.552],
        [0.153, 0.498, 0.558],
        [0.122, 0.633, 0.530],
        [0.288, 0.758, 0.428],
        [0.626, 0.854, 0.223],
        [0.993, 0.906, 0.144],
    ];
    if t.is_nan() {
        return [0.5, 0.5, 0.5];
    }
    let s = t.clamp(0.0, 1.0) * (ANCHORS.len() - 1) as f64;
    let i = (s.floor() as usize).min(ANCHORS.len() - 2);
    let f = s - i as f64;
    let (a, b) = (ANCHORS[i], ANCHORS[i + 1]);
    [
        a[0] + f * (b[0] - a[0]),
        a[1] + f * (b[1] - a[1]),
        a[2] + f * (b[2] - a[2]),
    ]
}

/// One colour per face for the vertex function `phi` (one value per vertex of `mesh`): the
/// [`viridis`] colour of the face's vertex mean, the range [min φ, max φ] of the finite values
/// mapped to [0, 1] (a constant φ maps to 0). A face with a NaN value or a vertex index out
/// of range is grey.
///
/// # Errors
/// [`VizError::Input`] (a length mismatch) unless `phi` has one value per vertex.
pub fn vertex_function_colors(mesh: &MeshData, phi: &[f64]) -> Result<Vec<[f64; 3]>, VizError> {
    check_len("vertex values", mesh.positions.len(), phi.len())?;
    let (lo, span) = finite_range(phi);
    Ok(mesh
        .faces
        .iter()
        .map(|f| {
            let sum: f64 = f
                .iter()
                .map(|&v| phi.get(v as usize).copied().unwrap_or(f64::NAN))
                .sum();
            viridis((sum / f.len() as f64 - lo) / span)
        })
        .collect())
}

/// Distinct colours for curves drawn on a surface (loops, generators), cycled.
pub const LOOP_COLORS: [[f64; 3]; 6] = [
    [0.84, 0.15, 0.16],
    [0.17, 0.63, 0.17],
    [0.12, 0.47, 0.71],
    [1.0, 0.5, 0.05],
    [0.58, 0.40, 0.74],
    [0.09, 0.75, 0.81],
];

/// The pale face colour under drawn curves.
pub const PALE: [f64; 3] = [0.86, 0.86, 0.84];

/// A colour in [0, 1]³ as bytes: each channel clamped to [0, 1], times 255, rounded.
pub fn to_bytes(c: [f64; 3]) -> [u8; 3] {
    c.map(|x| (x.clamp(0.0, 1.0) * 255.0).round() as u8)
}

/// The least finite value and the span (max − min, or 1 when that is not positive) of
/// `values`: `(v − lo) / span` maps them to [0, 1].
pub(crate) fn finite_range(values: &[f64]) -> (f64, f64) {
    let (lo, hi) = values
        .iter()
        .filter(|v| v.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| {
            (a.min(v), b.max(v))
        });
    match (lo.is_finite(), hi > lo) {
        (true, true) => (lo, hi - lo),
        (true, false) => (lo, 1.0),
        (false, _) => (0.0, 1.0),
    }
}
