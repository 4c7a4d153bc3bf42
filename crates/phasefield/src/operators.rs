//! The operators the Ambrosio–Tortorelli model reads from a calculus, in every dimension.
//!
//! [`AtModel`](crate::AtModel) is written once for an n-complex; what differs between
//! n = 1 (graphs), 2 (images, surfaces) and 3 (volumes, tetrahedral meshes) is only which
//! typed operators exist. [`AtDimension`] fetches them from a [`Calculus<G, N>`] for
//! [`Dim1`], [`Dim2`] and [`Dim3`] as plain matrices:
//!
//! - the diagonal Hodge stars ⋆₀ … ⋆ₙ;
//! - d₀, and d₁ where n ≥ 2;
//! - δ₁ = ⋆₀⁻¹ d₀ᵀ ⋆₁ and the top codifferential δₙ = ⋆ₙ₋₁⁻¹ dₙ₋₁ᵀ ⋆ₙ (δ₁ twice when n = 1);
//! - M₀,ₙ₋₁, the mean of a vertex field over the vertices of each (n−1)-cell: the identity
//!   when n = 1, Foare, Lachaud and Talbot's M01 = ½|d₀| when n = 2
//!   ([`Calculus::m01`]), and for n = 3 the mean over the 3 (triangle) or 4 (square)
//!   corners of each 2-cell.

use crate::PhaseFieldError;
use stokes_complex::CellComplex;
use stokes_dec::{Calculus, D0, D1, D2, D3, Dim1, Dim2, Dim3, Dimension, Geometry, Matrix};

/// The operators of the AT model on one calculus (see the module documentation). Built by
/// [`AtDimension::operators`]; opaque outside the crate.
#[derive(Clone, Debug)]
pub struct AtOperators {
    /// ⋆ₖ for k = 0 ..= n (diagonals).
    pub(crate) stars: Vec<Vec<f64>>,
    pub(crate) d0: Matrix,
    /// d₁ (n ≥ 2).
    pub(crate) d1: Option<Matrix>,
    pub(crate) delta1: Matrix,
    /// δₙ.
    pub(crate) delta_top: Matrix,
    /// M₀,ₙ₋₁ ((n−1)-cells × vertices).
    pub(crate) mean_facet: Matrix,
}

/// The dimensions the AT model runs in: [`Dim1`], [`Dim2`], [`Dim3`].
pub trait AtDimension: Dimension {
    /// The operators of the model on `calc` (module documentation).
    ///
    /// # Errors
    /// Whatever the calculus reports building them ([`PhaseFieldError::Dec`]: a degenerate
    /// cell or dual cell), [`PhaseFieldError::Unsupported`] for a non-diagonal star.
    fn operators<G: Geometry>(calc: &Calculus<G, Self>) -> Result<AtOperators, PhaseFieldError>;
}

pub(crate) fn diag_of(m: &Matrix, what: &'static str) -> Result<Vec<f64>, PhaseFieldError> {
    m.diagonal()
        .map(<[f64]>::to_vec)
        .ok_or_else(|| PhaseFieldError::Unsupported {
            variant: "any",
            reason: format!("the Hodge star {what} is not diagonal"),
        })
}

impl AtDimension for Dim1 {
    fn operators<G: Geometry>(calc: &Calculus<G, Self>) -> Result<AtOperators, PhaseFieldError> {
        let delta1 = calc.codifferential::<D1>()?.matrix().clone();
        let n0 = calc.num_cells(0);
        Ok(AtOperators {
            stars: vec![
                diag_of(calc.star::<D0>()?.matrix(), "⋆0")?,
                diag_of(calc.star::<D1>()?.matrix(), "⋆1")?,
            ],
            d0: calc.d::<D0>()?.matrix().clone(),
            d1: None,
            delta_top: delta1.clone(),
            delta1,
            mean_facet: Matrix::Diagonal(vec![1.0; n0]),
        })
    }
}

impl AtDimension for Dim2 {
    fn operators<G: Geometry>(calc: &Calculus<G, Self>) -> Result<AtOperators, PhaseFieldError> {
        Ok(AtOperators {
            stars: vec![
                diag_of(calc.star::<D0>()?.matrix(), "⋆0")?,
                diag_of(calc.star::<D1>()?.matrix(), "⋆1")?,
                diag_of(calc.star::<D2>()?.matrix(), "⋆2")?,
            ],
            d0: calc.d::<D0>()?.matrix().clone(),
            d1: Some(calc.d::<D1>()?.matrix().clone()),
            delta1: calc.codifferential::<D1>()?.matrix().clone(),
            delta_top: calc.codifferential::<D2>()?.matrix().clone(),
            mean_facet: calc.m01()?.matrix().clone(),
        })
    }
}

impl AtDimension for Dim3 {
    fn operators<G: Geometry>(calc: &Calculus<G, Self>) -> Result<AtOperators, PhaseFieldError> {
        Ok(AtOperators {
            stars: vec![
                diag_of(calc.star::<D0>()?.matrix(), "⋆0")?,
                diag_of(calc.star::<D1>()?.matrix(), "⋆1")?,
                diag_of(calc.star::<D2>()?.matrix(), "⋆2")?,
                diag_of(calc.star::<D3>()?.matrix(), "⋆3")?,
            ],
            d0: calc.d::<D0>()?.matrix().clone(),
            d1: Some(calc.d::<D1>()?.matrix().clone()),
            delta1: calc.codifferential::<D1>()?.matrix().clone(),
            delta_top: calc.codifferential::<D3>()?.matrix().clone(),
            mean_facet: vertex_mean(calc.geometry(), 2)?,
        })
    }
}

/// M₀,ₖ: row i is 1/m on each of the m vertices of k-cell i (the mean of a vertex field
/// over the cell's vertices).
///
/// # Errors
/// [`PhaseFieldError::Dec`] if the matrix cannot be built.
pub fn vertex_mean<C: CellComplex + ?Sized>(
    complex: &C,
    k: usize,
) -> Result<Matrix, PhaseFieldError> {
    let n = complex.num_cells(k);
    let mut t = Vec::new();
    for i in 0..n {
        let vs = complex.cell_vertices(k, i);
        let w = 1.0 / vs.len() as f64;
        t.extend(vs.into_iter().map(|v| (i, v as usize, w)));
    }
    Ok(Matrix::from_triplets(n, complex.num_cells(0), &t)?)
}
