//! Ambrosio–Tortorelli on the faces of any 2-complex: the common step of feature delineation
//! on digital surfaces ([`crate::digital`]) and of mesh denoising, segmentation and inpainting
//! ([`crate::mesh`]) — Coeurjolly, Foare, Gueth, Lachaud 2016 (digital surfaces) and
//! Bonneel, Coeurjolly, Gueth, Lachaud 2018 (meshes).
//!
//! The data is a field given as a *density* per 2-cell (a value per face such as a normal
//! vector, one channel per component). AT^{2,0} wants primal 2-forms, whose value on a face is
//! an integral, so the density fᵢ of face i becomes the 2-form gᵢ = fᵢ·|σᵢ| (|σᵢ| the face
//! area from the calculus' [`Volumes`](stokes_dec::Volumes)), and the result is read back as
//! uᵢ/|σᵢ| = ⋆₂u. With ⋆₂ = 1/|σ| the model's terms are then the usual ones:
//!
//! ```text
//! fidelity  Σᵢ α |σᵢ| |ūᵢ − fᵢ|²                     (ū = ⋆₂u, the density)
//! cross     Σₑ (M01 v)ₑ² |ū_left − ū_right|² / ⋆₁(e)   (interior edges)
//! ```
//!
//! so 1/⋆₁(e) = |e|/|⋆e| is the coupling of the two faces across e: it must be positive
//! (see [`crate::mesh::MeshDual`]). On a unit pixel grid or a unit digital surface |σ| = 1 and
//! the density is the 2-form itself, as in [`crate::images`].

use crate::model::{Alpha, AtModel, Event, Report, Schedule, Variant};
use crate::{PhaseFieldError, SolverStrategy};
use stokes_dec::{Calculus, Dim2, Geometry};

/// The result of [`regularize_face_field`].
#[derive(Clone, Debug, PartialEq)]
pub struct FaceField {
    /// The regularised density per channel and face, ū = ⋆₂u (not renormalised).
    pub u: Vec<Vec<f64>>,
    /// v per vertex (primal 0-form): about 1 where the field is smooth, low on its
    /// discontinuities.
    pub v: Vec<f64>,
    /// The model's report (energies, stages, solver counters).
    pub report: Report,
}

/// Where the alternation starts: a previous density ū per channel and face and v per
/// vertex (a warm start when the complex is the same but its metric changed).
#[derive(Clone, Copy, Debug)]
pub struct WarmStart<'a> {
    /// ū per channel and face.
    pub u: &'a [Vec<f64>],
    /// v per vertex.
    pub v: &'a [f64],
}

/// Runs AT^{2,0} ([`Variant::U2V0`]) on a field given as densities per 2-cell, on any
/// 2-complex: a pixel grid, a digital surface or a triangle mesh (see the module
/// documentation for the scaling fᵢ·|σᵢ|). `known[i] = false` sets α = 0 on face i
/// (inpainting: the data there is ignored, u is filled in by the cross term). Without a warm
/// start u starts at the data and v at 1.
///
/// ```
/// use stokes_complex::CubicalComplex;
/// use stokes_dec::{Calculus, Dim2};
/// use stokes_phasefield::{Schedule, SolverStrategy, surfaces::regularize_face_field};
/// // a 16×8 image, left half 0, right half 1: v drops along the jump
/// let grid = CubicalComplex::grid(&[16, 8], 1.0).unwrap();
/// let calc = Calculus::<_, Dim2>::new(&grid).unwrap();
/// let f: Vec<f64> = (0..128).map(|p| if p % 16 < 8 { 0.0 } else { 1.0 }).collect();
/// let r = regularize_face_field(&calc, &[f], None, 0.1, &Schedule { lambdas: vec![0.01], ..Schedule::default() },
///     SolverStrategy::default(), None, |_| {}).unwrap();
/// let mid = 8 + 17 * 4; // vertex (8, 4), on the jump
/// assert!(r.v[mid] < 0.5 && r.v[17 * 4 + 1] > 0.9);
/// ```
///
/// # Errors
/// [`PhaseFieldError::LengthMismatch`] for a channel, mask or warm start of the wrong
/// length; [`PhaseFieldError::NonPositive`] for α; [`PhaseFieldError::InvalidParameter`]
/// when no face is known; the model's and the calculus' errors.
#[allow(clippy::too_many_arguments)]
pub fn regularize_face_field<G: Geometry>(
    calc: &Calculus<G, Dim2>,
    densities: &[Vec<f64>],
    known: Option<&[bool]>,
    alpha: f64,
    schedule: &Schedule,
    solver: SolverStrategy,
    start: Option<WarmStart<'_>>,
    observer: impl FnMut(Event<'_>),
) -> Result<FaceField, PhaseFieldError> {
    crate::error::positive("alpha", alpha)?;
    let nf = calc.num_cells(2);
    let area = calc.volumes()?.primal[2].clone();
    let alpha_cells = match known {
        None => vec![alpha; nf],
        Some(k) => {
            if k.len() != nf {
                return Err(PhaseFieldError::LengthMismatch {
                    what: "known-face flags (one per face)",
                    expected: nf,
                    got: k.len(),
                });
            }
            k.iter().map(|&k| if k { alpha } else { 0.0 }).collect()
        }
    };
    let to_form = |d: &[Vec<f64>], what: &'static str| -> Result<Vec<Vec<f64>>, PhaseFieldError> {
        d.iter()
            .map(|ch| {
                if ch.len() != nf {
                    return Err(PhaseFieldError::LengthMismatch {
                        what,
                        expected: nf,
                        got: ch.len(),
                    });
                }
                Ok(ch.iter().zip(&area).map(|(x, a)| x * a).collect())
            })
            .collect()
    };
    let g = to_form(densities, "field values (one per face)")?;
    let mut model =
        AtModel::with_solver(calc, Variant::U2V0, &g, Alpha::PerCell(alpha_cells), solver)?;
    if let Some(s) = start {
        if s.u.len() != densities.len() {
            return Err(PhaseFieldError::LengthMismatch {
                what: "warm-start channels",
                expected: densities.len(),
                got: s.u.len(),
            });
        }
        model.set_u(to_form(s.u, "warm-start values (one per face)")?)?;
        model.set_v(s.v.to_vec())?;
    }
    let report = model.solve(schedule, observer)?;
    let u = model
        .u()
        .iter()
        .map(|ch| ch.iter().zip(&area).map(|(x, a)| x / a).collect())
        .collect();
    Ok(FaceField {
        u,
        v: model.v().to_vec(),
        report,
    })
}

/// The mean of a vertex field over the vertices of each 2-cell (v per face, as for
/// pixels in [`crate::images::pixel_v`]).
///
/// # Errors
/// [`PhaseFieldError::LengthMismatch`] if `v` does not have one value per vertex.
pub fn face_mean<C: stokes_complex::CellComplex + ?Sized>(
    complex: &C,
    v: &[f64],
) -> Result<Vec<f64>, PhaseFieldError> {
    if v.len() != complex.num_cells(0) {
        return Err(PhaseFieldError::LengthMismatch {
            what: "v values (one per vertex)",
            expected: complex.num_cells(0),
            got: v.len(),
        });
    }
    Ok((0..complex.num_cells(2))
        .map(|f| {
            let vs = complex.cell_vertices(2, f);
            vs.iter().map(|&q| v[q as usize]).sum::<f64>() / vs.len().max(1) as f64
        })
        .collect())
}

/// Three channels (x, y, z components) from a list of vectors.
pub fn to_channels(n: &[[f64; 3]]) -> Vec<Vec<f64>> {
    (0..3).map(|c| n.iter().map(|x| x[c]).collect()).collect()
}

/// Unit vectors from three channels, with the cells where the vector had no direction.
#[derive(Clone, Debug, PartialEq)]
pub struct UnitVectors {
    /// `x/|x|` per cell, or the fallback vector where `x` is (numerically) zero.
    pub vectors: Vec<[f64; 3]>,
    /// The cells (in increasing order) whose vector was (numerically) zero,
    /// `|x| ≤ 10⁻⁸ maxⱼ |xⱼ|`, and got the fallback instead.
    pub zero: Vec<usize>,
}

/// Unit vectors `x/|x|` from three channels (`x = (u[0][i], u[1][i], u[2][i])`); a
/// (numerically) zero vector, `|x| ≤ 10⁻⁸ maxⱼ |xⱼ|` (rounding level of the solve that
/// produced it, relative to the field's scale), has no direction and is replaced by the one
/// of `fallback` at the same index — the cell is listed in [`UnitVectors::zero`], so a caller
/// reports how many.
///
/// # Errors
/// [`PhaseFieldError::LengthMismatch`] unless there are three channels of one value per
/// fallback vector; [`PhaseFieldError::NonFiniteResult`] naming the first cell whose vector
/// is not finite (a failed solve upstream: nothing is silently replaced).
pub fn from_channels_unit(
    u: &[Vec<f64>],
    fallback: &[[f64; 3]],
) -> Result<UnitVectors, PhaseFieldError> {
    let n = fallback.len();
    if u.len() != 3 {
        return Err(PhaseFieldError::LengthMismatch {
            what: "vector channels (x, y, z)",
            expected: 3,
            got: u.len(),
        });
    }
    if let Some(ch) = u.iter().find(|ch| ch.len() != n) {
        return Err(PhaseFieldError::LengthMismatch {
            what: "vector channel values (one per cell)",
            expected: n,
            got: ch.len(),
        });
    }
    let x = |i: usize| [u[0][i], u[1][i], u[2][i]];
    if let Some(i) = (0..n).find(|&i| !x(i).iter().all(|c| c.is_finite())) {
        return Err(PhaseFieldError::NonFiniteResult {
            what: "regularised vector",
            cell: i,
        });
    }
    let tiny = 1e-8 * (0..n).map(|i| norm(x(i))).fold(0.0f64, f64::max);
    let mut zero = Vec::new();
    let mut vectors = Vec::with_capacity(n);
    for (i, &f) in fallback.iter().enumerate() {
        let x = x(i);
        let l = norm(x);
        if l > tiny && l > 0.0 {
            vectors.push([x[0] / l, x[1] / l, x[2] / l]);
        } else {
            zero.push(i);
            vectors.push(f);
        }
    }
    Ok(UnitVectors { vectors, zero })
}

/// The Euclidean norm.
pub(crate) fn norm(a: [f64; 3]) -> f64 {
    (a[0] * a[0] + a[1] * a[1] + a[2] * a[2]).sqrt()
}

/// The angle between two vectors, in degrees (0 for a zero vector).
pub fn angle_deg(a: [f64; 3], b: [f64; 3]) -> f64 {
    let (na, nb) = (norm(a), norm(b));
    if na == 0.0 || nb == 0.0 {
        return 0.0;
    }
    let cross = [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ];
    let dot = a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
    // atan2 is accurate at every angle (acos is not near 0 and 180°)
    norm(cross).atan2(dot).to_degrees()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn zero_vectors_are_reported_and_non_finite_ones_are_errors() {
        let fallback = [[0.0, 0.0, 1.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]];
        // cell 1 has no direction (|x| = 5·10⁻⁹ ≤ 10⁻⁸ · 5): it keeps its fallback and is
        // listed
        let u = vec![
            vec![3.0, 5e-9, 0.0],
            vec![4.0, 0.0, -2.0],
            vec![0.0, 0.0, 0.0],
        ];
        let r = from_channels_unit(&u, &fallback).unwrap();
        assert_eq!(r.zero, vec![1]);
        assert_eq!(r.vectors[0], [0.6, 0.8, 0.0]);
        assert_eq!(r.vectors[1], fallback[1]);
        assert_eq!(r.vectors[2], [0.0, -1.0, 0.0]);
        // a NaN (or infinite) vector is an error naming its cell, never replaced
        for bad in [f64::NAN, f64::INFINITY] {
            let mut u = u.clone();
            u[2][2] = bad;
            assert_eq!(
                from_channels_unit(&u, &fallback),
                Err(PhaseFieldError::NonFiniteResult {
                    what: "regularised vector",
                    cell: 2
                })
            );
        }
        // wrong shapes are typed errors, not panics
        assert!(matches!(
            from_channels_unit(&u[..2], &fallback),
            Err(PhaseFieldError::LengthMismatch { .. })
        ));
        assert!(matches!(
            from_channels_unit(&u, &fallback[..2]),
            Err(PhaseFieldError::LengthMismatch { .. })
        ));
    }

    #[test]
    fn an_unknown_face_between_opposite_normals_is_reported_without_a_direction() {
        use stokes_complex::CubicalComplex;
        // three pixels in a row: +z, unknown, −z. By symmetry AT fills the middle one with
        // u = 0 (the mean of its neighbours), which has no direction
        let grid = CubicalComplex::grid(&[3, 1], 1.0).unwrap();
        let calc = Calculus::<_, Dim2>::new(&grid).unwrap();
        let data = [[0.0, 0.0, 1.0], [0.0, 0.0, 1.0], [0.0, 0.0, -1.0]];
        let r = regularize_face_field(
            &calc,
            &to_channels(&data),
            Some(&[true, false, true]),
            1.0,
            &Schedule {
                lambdas: vec![0.01],
                ..Schedule::default()
            },
            SolverStrategy::Direct,
            None,
            |_| {},
        )
        .unwrap();
        assert!(r.u.iter().all(|ch| ch[1].abs() <= 1e-10), "{:?}", r.u);
        let unit = from_channels_unit(&r.u, &data).unwrap();
        assert_eq!(unit.zero, vec![1]);
        assert_eq!(unit.vectors[1], data[1]);
        assert!(unit.vectors[0][2] > 0.99 && unit.vectors[2][2] < -0.99);
    }
}
