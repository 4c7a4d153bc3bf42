//! # stokes-topology
//!
//! Exact integer homology of any [`CellComplex`]: Betti numbers and torsion coefficients in
//! every degree, from the Smith normal form of the boundary operators, with no floating
//! point anywhere.
//!
//! The Smith normal form is computed by sparse elimination: ±1 pivots are taken first (the
//! sparsest column, then the sparsest row, to limit fill), each eliminated with integer
//! column operations; only the small block left when no unit pivot remains goes through a
//! dense Smith normal form. All arithmetic is checked: an overflow is reported as
//! [`TopologyError::Overflow`], never wrapped.
//!
//! ```
//! use stokes_complex::generators;
//! let klein = generators::klein_bottle(8, 6).unwrap();
//! let h = stokes_topology::homology(&klein).unwrap();
//! assert_eq!(h.betti, vec![1, 1, 0]);
//! assert_eq!(h.torsion, vec![vec![], vec![2], vec![]]); // H₁ = Z ⊕ Z/2
//! ```

#![warn(missing_docs)]

mod snf;

pub use snf::{SmithForm, smith_form};
use stokes_complex::{CellComplex, ComplexError, Incidence};

/// Errors of the homology computations.
#[derive(Debug, thiserror::Error)]
pub enum TopologyError {
    /// An entry of the reduced boundary matrix left the 64-bit range during elimination.
    #[error("integer overflow in the Smith normal form of the boundary operator ∂{degree}")]
    Overflow {
        /// The degree k of the boundary operator ∂ₖ being reduced.
        degree: usize,
    },
    /// The complex did not provide a boundary operator it claims to have.
    #[error(transparent)]
    Complex(#[from] ComplexError),
}

/// The integral homology groups Hₖ(C; Z) ≅ Z^{bₖ} ⊕ Z/t₁ ⊕ … ⊕ Z/tₘ of a complex, for
/// k = 0..=dim.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Homology {
    /// The Betti numbers bₖ = nₖ − rank ∂ₖ − rank ∂ₖ₊₁, indexed by degree (length dim + 1).
    pub betti: Vec<usize>,
    /// The torsion coefficients of Hₖ, indexed by degree: the invariant factors > 1 of ∂ₖ₊₁
    /// over Z, in increasing (divisibility) order; empty where Hₖ is torsion-free.
    pub torsion: Vec<Vec<u64>>,
}

impl Homology {
    /// The Euler characteristic from the Betti numbers, Σₖ (−1)ᵏ bₖ (equal to the one from
    /// the cell counts).
    pub fn euler_characteristic(&self) -> i64 {
        self.betti
            .iter()
            .enumerate()
            .map(|(k, &b)| if k % 2 == 0 { b as i64 } else { -(b as i64) })
            .sum()
    }
}

/// The rank and invariant factors of one boundary operator.
fn reduce(b: &Incidence, degree: usize) -> Result<SmithForm, TopologyError> {
    let cols = (0..b.ncols())
        .map(|j| {
            let mut v: Vec<(u32, i64)> = b.column(j).map(|(r, s)| (r as u32, s as i64)).collect();
            v.sort_unstable_by_key(|e| e.0);
            v
        })
        .collect();
    smith_form(b.nrows(), cols).ok_or(TopologyError::Overflow { degree })
}

/// The integral homology of `c` in every degree 0..=dim: Betti numbers and torsion.
///
/// # Errors
/// [`TopologyError::Overflow`] if an intermediate entry leaves the 64-bit range (never met on
/// boundary matrices of manifolds in practice; reported rather than wrapped), and
/// [`TopologyError::Complex`] if the complex fails to give one of its boundary operators.
pub fn homology<C: CellComplex + ?Sized>(c: &C) -> Result<Homology, TopologyError> {
    let n = c.dim();
    // rank[k] = rank ∂ₖ for k = 1..=n; rank ∂₀ = rank ∂ₙ₊₁ = 0
    let mut rank = vec![0usize; n + 2];
    let mut factors: Vec<Vec<u64>> = vec![Vec::new(); n + 2];
    for k in 1..=n {
        if c.num_cells(k) == 0 || c.num_cells(k - 1) == 0 {
            continue;
        }
        let s = reduce(c.boundary(k)?, k)?;
        rank[k] = s.rank;
        factors[k] = s.torsion;
    }
    let betti = (0..=n)
        .map(|k| c.num_cells(k) - rank[k] - rank[k + 1])
        .collect();
    let torsion = (0..=n).map(|k| factors[k + 1].clone()).collect();
    Ok(Homology { betti, torsion })
}
