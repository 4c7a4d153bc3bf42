//! # stokes-topology
//!
//! Exact integer homology of any [`CellComplex`]: Betti numbers and torsion coefficients in
//! every degree, from the Smith normal form of the boundary operators, with no floating
//! point anywhere.
//!
//! The Smith normal form is computed by sparse elimination: ±1 pivots are taken first (the
//! sparsest column, then the sparsest row, to limit fill), each eliminated with integer
//! column operations; only the small block left when no unit pivot remains goes through a
//! dense Smith normal form. All arithmetic is checked: the dense stage falls back to big
//! integers (`num-bigint`) where `i64` overflows; an overflow in the sparse stage is reported
//! as [`TopologyError::Overflow`], never wrapped. Integer chains generating Hₖ in every
//! degree (free and torsion) come from [`homology_generators_all`] ([`chains`]).
//!
//! ```
//! use stokes_complex::generators;
//! let klein = generators::klein_bottle(8, 6).unwrap();
//! let h = stokes_topology::homology(&klein).unwrap();
//! assert_eq!(h.betti, vec![1, 1, 0]);
//! assert_eq!(h.torsion, vec![vec![], vec![2], vec![]]); // H₁ = Z ⊕ Z/2
//! ```
//!
//! Integer cohomology Hᵏ(C; Z) with cocycle generators and the Betti numbers over Z/p, from
//! the Smith normal form of the coboundaries by the same code ([`integer_cohomology`]).
//!
//! On surfaces: tree-cotree and shortest homology generators and π₁ loops ([`cycles`]), the
//! cut graph and cut mesh ([`cut`]), the cup product and cup form ([`cup`]), a presentation
//! of π₁ by generators and relations ([`fundamental_group`](mod@fundamental_group)),
//! cohomology by slicing with the period matrix and the dual basis
//! ([`cohomology`](mod@cohomology)); on any calculus: the Hodge decomposition
//! ω = dη + δΩ + h ([`hodge`]), harmonic bases ([`harmonic`]) and holomorphic forms with the
//! Riemann period matrix ([`holomorphic`]) — Gu 2024 and the Helmholtz–Hodge part of the
//! MIT DEC lecture 2019.
//!
//! ```
//! use stokes_complex::generators;
//! use stokes_dec::{Calculus, Dim2};
//! use stokes_topology::cohomology::{dual_basis, period_matrix};
//! use stokes_topology::harmonic::harmonic_basis_from_cohomology;
//! let torus = generators::torus(2.0, 0.7, 24, 12).unwrap();
//! let calc = Calculus::<_, Dim2>::new(&torus).unwrap();
//! let (slicing, harmonic) = harmonic_basis_from_cohomology(&calc, torus.complex()).unwrap();
//! assert_eq!(harmonic.forms.len(), 2);           // 2g harmonic forms, dh = 0 and δh = 0
//! // the basis dual to the generators: ∫_{γᵢ} ω̃ⱼ = δᵢⱼ
//! let dual = dual_basis(&slicing.loops, &harmonic.forms).unwrap();
//! let p = period_matrix(&slicing.loops, &dual).unwrap();
//! assert!((p[0][0] - 1.0).abs() < 1e-12 && p[0][1].abs() < 1e-12);
//! ```

#![warn(missing_docs)]

mod chain_complex;
pub mod chains;
pub mod cohomology;
pub mod cup;
pub mod cut;
pub mod cycles;
mod dense;
pub mod fundamental_group;
pub mod harmonic;
pub mod hodge;
pub mod holomorphic;
pub mod integer_cohomology;
pub mod real;
pub mod reduction;
mod snf;

use chain_complex::{ChainComplex, Chains};
pub use chains::{
    HomologyBasis, HomologyGenerator, SparseChain, homology_generators_all,
    homology_generators_all_unreduced,
};
pub use cup::{CupForm, cup_form, cup_product};
pub use cut::{CutGraph, CutMesh, cut_graph, cut_graph_through, cut_mesh};
pub use cycles::{
    EdgePath, TreeCotree, cycle_coordinates, dual_cocycle, fundamental_group_generators,
    homologous, homology_generators, intersection_matrix, optimal_homology_basis,
    shortest_homology_basis, shortest_loops_at, shortest_tree_cotree, tree_cotree, tree_cotree_at,
};
pub use fundamental_group::{AbelianGroup, FundamentalGroup, Word, fundamental_group};
pub use integer_cohomology::{
    Cohomology, CohomologyBasis, CohomologyGenerator, cohomology, cohomology_generators,
    cohomology_mod_p,
};
pub use real::{
    RealChain, RealCohomology, combinatorial_laplacian, dual_cocycles, real_cohomology,
};
pub use reduction::{ReductionSummary, reduction_summary};
pub use snf::{SmithForm, smith_form};
#[doc(hidden)]
pub use snf::{dense_invariant_factors_bigint, dense_invariant_factors_i64};
use stokes_complex::{CellComplex, ComplexError};

/// Errors of the homology computations.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum TopologyError {
    /// A wrong length, a non-finite value or an index out of range.
    #[error(transparent)]
    Input(#[from] stokes_complex::InputError),
    /// An entry of the reduced boundary matrix left the 64-bit range during elimination.
    #[error("integer overflow in the Smith normal form of the boundary operator ∂{degree}")]
    Overflow {
        /// The degree k of the boundary operator ∂ₖ being reduced.
        degree: usize,
    },
    /// An entry of the reduced coboundary matrix δ{degree} = ∂{degree+1}ᵀ left the 64-bit range
    /// during elimination (integer cohomology).
    #[error("integer overflow in the Smith normal form of the coboundary operator δ{degree}")]
    CoboundaryOverflow {
        /// The degree k of the coboundary operator δₖ : Cᵏ → Cᵏ⁺¹ being reduced.
        degree: usize,
    },
    /// The complex did not provide a boundary operator it claims to have.
    #[error(transparent)]
    Complex(#[from] ComplexError),
    /// A DEC operator or solve failed (a degenerate Hodge star, a matrix that is not positive
    /// definite, a form of the wrong length).
    #[error(transparent)]
    Dec(#[from] stokes_dec::DecError),
    /// A Hodge-theoretic computation cannot be done on this input; the message names the
    /// offending element or property.
    #[error("{what}: {reason}")]
    Hodge {
        /// The computation asked for.
        what: &'static str,
        /// Why it cannot be done.
        reason: String,
    },
    /// A small dense matrix (a period or wedge matrix) is singular.
    #[error("the {what} matrix ({n}×{n}) is singular (pivot {pivot} is {value:e})")]
    SingularMatrix {
        /// Which matrix.
        what: &'static str,
        /// Its size.
        n: usize,
        /// The column where elimination found no usable pivot.
        pivot: usize,
        /// The largest candidate pivot there.
        value: f64,
    },
    /// An edge path names an edge that does not exist or does not join its vertices.
    #[error("edge path step {step}: {reason}")]
    BadPath {
        /// The position in the path.
        step: usize,
        /// What is wrong.
        reason: String,
    },
    /// An edge path (loop `path` of a list) is not a walk on the mesh, or not closed where a
    /// loop is needed.
    #[error("edge path {path}, step {step}: {reason}")]
    InvalidPath {
        /// The index of the path in the list given (0 for a single path).
        path: usize,
        /// The position of the offending step in the path.
        step: usize,
        /// What is wrong.
        reason: &'static str,
    },
    /// A vertex index beyond the vertex count.
    #[error("vertex {vertex} does not exist (the mesh has {num_vertices} vertices)")]
    VertexOutOfRange {
        /// The vertex asked for.
        vertex: usize,
        /// The number of vertices.
        num_vertices: usize,
    },
    /// A vertex that no face uses, where a vertex of the surface is needed.
    #[error("vertex {vertex} is used by no face")]
    UnreferencedVertex {
        /// The vertex.
        vertex: usize,
    },
    /// An edge index beyond the edge count.
    #[error("edge {edge} does not exist (the mesh has {num_edges} edges)")]
    EdgeOutOfRange {
        /// The edge asked for.
        edge: usize,
        /// The number of edges.
        num_edges: usize,
    },
    /// A primal tree edge was given where a non-tree edge (closing a loop) is needed.
    #[error("edge {edge} is in the spanning tree and closes no loop")]
    TreeEdge {
        /// The edge.
        edge: usize,
    },
    /// A per-cell array of the wrong length.
    #[error("{what}: expected {expected} entries, got {got}")]
    LengthMismatch {
        /// What the array holds.
        what: &'static str,
        /// The expected length.
        expected: usize,
        /// The length given.
        got: usize,
    },
    /// An edge length that is negative, NaN or infinite.
    #[error("edge {edge} has an invalid length {length} (lengths must be finite and ≥ 0)")]
    InvalidLength {
        /// The edge.
        edge: usize,
        /// Its length.
        length: f64,
    },
    /// Intersection numbers need an oriented surface.
    #[error("the surface is not orientable: intersection numbers need an orientation")]
    NonOrientable,
    /// A loop runs along the boundary with the boundary on both of its sides, so it cannot
    /// be pushed off into the interior.
    #[error("loop {path} touches the boundary on both sides and cannot be pushed off itself")]
    LoopOnBoundary {
        /// The index of the loop.
        path: usize,
    },
    /// A 1-chain that should be a cycle has a non-zero boundary.
    #[error("the {what} is not a cycle: its boundary is non-zero at vertex {vertex}")]
    NotACycle {
        /// Which chain.
        what: &'static str,
        /// A vertex where ∂₁ of the chain does not vanish.
        vertex: usize,
    },
    /// A coefficient field Z/p was asked for with p not a prime.
    #[error("{p} is not a prime: cohomology over Z/p needs a prime p")]
    NotPrime {
        /// The number given.
        p: u64,
    },
    /// A 2-cell that is not a triangle where simplices are needed (the cup product).
    #[error("face {face} is not a triangle ({reason}): the cup product needs simplices")]
    NotATriangle {
        /// The 2-cell.
        face: usize,
        /// What is wrong with it.
        reason: String,
    },
    /// The cup form needs a closed, connected, orientable surface.
    #[error("the cup form needs a closed, connected, orientable surface: {reason}")]
    NotClosedOrientable {
        /// Why the complex is not one (naming the edge, the component count, …).
        reason: String,
    },
    /// An integer result left the 64-bit range.
    #[error("integer overflow in {what}")]
    ArithmeticOverflow {
        /// The computation.
        what: &'static str,
    },
    /// The loops given as a basis of H₁ do not have a unimodular intersection matrix.
    #[error("the loops are not a basis of H₁: their intersection matrix is not unimodular")]
    NotABasis,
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

/// The Smith forms of the differentials d₀, …, d_top+1 of a chain complex (d₀ and d_top+1
/// are zero maps: rank 0, no torsion).
pub(crate) fn differential_forms<X: ChainComplex>(x: &X) -> Result<Vec<SmithForm>, TopologyError> {
    let n = x.top();
    let zero = SmithForm {
        rank: 0,
        torsion: Vec::new(),
    };
    let mut forms = vec![zero; n + 2];
    for (k, form) in forms.iter_mut().enumerate().take(n + 1).skip(1) {
        if x.rank(k) == 0 || x.rank(k - 1) == 0 {
            continue;
        }
        *form = smith_form(x.rank(k - 1), x.differential(k)?).ok_or_else(|| x.overflow(k))?;
    }
    Ok(forms)
}

/// The homology groups of a chain complex from the Smith forms of its differentials:
/// bₖ = rank Fₖ − rank dₖ − rank dₖ₊₁, torsion of Hₖ = the invariant factors > 1 of dₖ₊₁.
pub(crate) fn homology_of<X: ChainComplex>(x: &X) -> Result<Homology, TopologyError> {
    let forms = differential_forms(x)?;
    let n = x.top();
    let betti = (0..=n)
        .map(|k| x.rank(k) - forms[k].rank - forms[k + 1].rank)
        .collect();
    let torsion = (0..=n).map(|k| forms[k + 1].torsion.clone()).collect();
    Ok(Homology { betti, torsion })
}

/// The integral homology of `c` in every degree 0..=dim: Betti numbers and torsion.
///
/// The complex is first reduced by coreductions and elementary collapses, which preserve
/// integral homology (Mrozek & Batko 2009; method in [`reduction`]); the Smith normal form
/// runs on the few cells left. [`homology_unreduced`] computes the same groups from the
/// Smith normal forms of the whole boundary operators (the oracle of the tests).
///
/// # Errors
/// [`TopologyError::Overflow`] if an entry leaves the 64-bit range in the sparse elimination
/// or a torsion coefficient exceeds `u64` (the dense Smith normal form redoes an `i64`
/// overflow over big integers; never met on boundary matrices of manifolds in practice), and
/// [`TopologyError::Complex`] if the complex fails to give one of its boundary operators.
pub fn homology<C: CellComplex + ?Sized>(c: &C) -> Result<Homology, TopologyError> {
    reduction::homology(c)
}

/// The integral homology of `c` from the Smith normal forms of its whole boundary operators,
/// without the reduction of [`homology`] (sparse unit-pivot elimination, then the dense Smith
/// normal form of the block left): the same result, the slow obvious path kept as the
/// reference.
///
/// # Errors
/// As [`homology`].
pub fn homology_unreduced<C: CellComplex + ?Sized>(c: &C) -> Result<Homology, TopologyError> {
    homology_of(&Chains(c))
}
