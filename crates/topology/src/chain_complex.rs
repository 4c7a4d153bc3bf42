//! The two chain complexes of free Z-modules a cell complex C gives, seen through one
//! interface, so that homology and cohomology share every line of the Smith normal form code.
//!
//! - [`Chains`]: the cellular chain complex, degree k the k-cells, differential ∂ₖ.
//! - [`Cochains`]: the cochain complex regraded downwards. With n = dim C, degree j holds the
//!   (n − j)-cochains and the differential of degree j is the coboundary
//!   δₙ₋ⱼ = ∂ₙ₋ⱼ₊₁ᵀ : Cⁿ⁻ʲ → Cⁿ⁻ʲ⁺¹. Its homology in degree j is Hⁿ⁻ʲ(C; Z), so running the
//!   homology code on it computes cohomology from the Smith normal form of δ itself.

use crate::TopologyError;
use crate::snf::{Column, normalise};
use stokes_complex::{CellComplex, Incidence};

/// A finite chain complex of free Z-modules F₀ ← F₁ ← … ← F_top with sparse integer
/// differentials.
pub(crate) trait ChainComplex {
    /// The top degree.
    fn top(&self) -> usize;
    /// The rank of Fₖ (0 beyond the top).
    fn rank(&self, k: usize) -> usize;
    /// The differential dₖ : Fₖ → Fₖ₋₁ (1 ≤ k ≤ top) as `rank(k)` sparse columns with rows
    /// `< rank(k − 1)`.
    fn differential(&self, k: usize) -> Result<Vec<Column>, TopologyError>;
    /// The overflow error for the reduction of dₖ, naming the complex's own operator.
    fn overflow(&self, k: usize) -> TopologyError;
}

/// The shape (rows expected, what a row is, columns expected, what a column is) checked.
type Shape = (usize, &'static str, usize, &'static str);

/// `b` after checking its shape.
fn check_shape(b: &Incidence, shape: Shape) -> Result<&Incidence, TopologyError> {
    let (rows, what_rows, cols, what_cols) = shape;
    for (expected, got, what) in [(rows, b.nrows(), what_rows), (cols, b.ncols(), what_cols)] {
        if expected != got {
            return Err(TopologyError::LengthMismatch {
                what,
                expected,
                got,
            });
        }
    }
    Ok(b)
}

/// The shape of ∂ₖ: one row per (k−1)-cell, one column per k-cell.
fn boundary_shape<C: CellComplex + ?Sized>(c: &C, k: usize) -> Shape {
    (
        c.num_cells(k - 1),
        "rows of the boundary operator ∂ₖ (one per (k−1)-cell)",
        c.num_cells(k),
        "columns of the boundary operator ∂ₖ (one per k-cell)",
    )
}

/// ∂ₖ of `c` (1 ≤ k ≤ dim) after checking its shape against the cell counts.
pub(crate) fn checked_boundary<C: CellComplex + ?Sized>(
    c: &C,
    k: usize,
) -> Result<&Incidence, TopologyError> {
    check_shape(c.boundary(k)?, boundary_shape(c, k))
}

/// The columns of an incidence matrix as sparse integer columns, after checking its shape.
fn columns(b: &Incidence, shape: Shape) -> Result<Vec<Column>, TopologyError> {
    let b = check_shape(b, shape)?;
    // entries are ±1 and rows do not repeat within a column: normalising cannot overflow
    Ok((0..b.ncols())
        .map(|j| {
            normalise(b.column(j).map(|(r, s)| (r as u32, s as i64)).collect()).unwrap_or_default()
        })
        .collect())
}

/// The cellular chain complex of a cell complex.
pub(crate) struct Chains<'a, C: ?Sized>(pub &'a C);

impl<C: CellComplex + ?Sized> ChainComplex for Chains<'_, C> {
    fn top(&self) -> usize {
        self.0.dim()
    }
    fn rank(&self, k: usize) -> usize {
        self.0.num_cells(k)
    }
    fn differential(&self, k: usize) -> Result<Vec<Column>, TopologyError> {
        columns(self.0.boundary(k)?, boundary_shape(self.0, k))
    }
    fn overflow(&self, k: usize) -> TopologyError {
        TopologyError::Overflow { degree: k }
    }
}

/// The cochain complex of a cell complex, regraded: degree j is Cⁿ⁻ʲ.
pub(crate) struct Cochains<'a, C: ?Sized>(pub &'a C);

impl<C: CellComplex + ?Sized> ChainComplex for Cochains<'_, C> {
    fn top(&self) -> usize {
        self.0.dim()
    }
    fn rank(&self, j: usize) -> usize {
        match self.0.dim().checked_sub(j) {
            Some(k) => self.0.num_cells(k),
            None => 0,
        }
    }
    fn differential(&self, j: usize) -> Result<Vec<Column>, TopologyError> {
        // δₖ = ∂ₖ₊₁ᵀ with k = n − j: columns per k-cell, rows per (k+1)-cell
        let c = self.0;
        let k = c.dim() - j;
        let shape = (
            c.num_cells(k + 1),
            "columns of the boundary operator ∂ₖ₊₁ (one per (k+1)-cell)",
            c.num_cells(k),
            "rows of the boundary operator ∂ₖ₊₁ (one per k-cell)",
        );
        columns(&c.boundary(k + 1)?.transpose(), shape)
    }
    fn overflow(&self, j: usize) -> TopologyError {
        TopologyError::CoboundaryOverflow {
            degree: self.0.dim() - j,
        }
    }
}
