//! The typed error of the calculus.

use stokes_complex::ComplexError;
use thiserror::Error;

/// What can go wrong building or applying DEC operators and solving with them.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum DecError {
    /// A wrong length, a non-finite value or an index out of range.
    #[error(transparent)]
    Input(#[from] stokes_complex::InputError),
    /// The complex itself is invalid.
    #[error(transparent)]
    Complex(#[from] ComplexError),
    /// The calculus was declared for one dimension and the complex has another.
    #[error(
        "the calculus is for {expected}-dimensional complexes; this complex has dimension {got}"
    )]
    DimensionMismatch {
        /// The dimension of the calculus type.
        expected: usize,
        /// The dimension of the complex.
        got: usize,
    },
    /// A form or operator belongs to another calculus (another complex).
    #[error("{what} belongs to another complex than this calculus")]
    WrongComplex {
        /// What was mixed up.
        what: &'static str,
    },
    /// A vector has the wrong length.
    #[error("{what}: expected {expected} values, got {got}")]
    LengthMismatch {
        /// What the vector is.
        what: &'static str,
        /// The expected length.
        expected: usize,
        /// The given length.
        got: usize,
    },
    /// An operator is not defined for this dual structure or complex.
    #[error("{operator} is not available with the {dual} dual: {reason}")]
    Unsupported {
        /// The operator asked for.
        operator: String,
        /// The dual structure.
        dual: String,
        /// Why not.
        reason: String,
    },
    /// A cell has zero (or negative, or non-finite) primal volume where the operator divides
    /// by it.
    #[error("{k}-cell {cell} has primal volume {volume:e}; the Hodge star divides by it")]
    DegenerateCell {
        /// The degree.
        k: usize,
        /// The cell.
        cell: usize,
        /// Its volume.
        volume: f64,
    },
    /// A dual cell has zero volume where an inverse Hodge star divides by it.
    #[error(
        "the dual of {k}-cell {cell} has volume {volume:e}; the inverse Hodge star divides by it"
    )]
    DegenerateDualCell {
        /// The primal degree.
        k: usize,
        /// The primal cell.
        cell: usize,
        /// The dual volume.
        volume: f64,
    },
    /// Edge lengths that violate the triangle inequality on a simplex.
    #[error("simplex {simplex} (dimension {dim}) cannot be realised with its edge lengths")]
    InvalidMetric {
        /// The top simplex.
        simplex: usize,
        /// Its dimension.
        dim: usize,
    },
    /// A matrix that should be symmetric positive definite is not (numerically).
    #[error("the matrix is not positive definite (pivot {pivot} of {n} failed)")]
    NotPositiveDefinite {
        /// The failed pivot (in the factorisation's order).
        pivot: usize,
        /// The matrix size.
        n: usize,
    },
    /// A zero pivot in an LDLᵀ factorisation (the matrix is singular).
    #[error("the matrix is singular (zero pivot {pivot} of {n})")]
    Singular {
        /// The failed pivot.
        pivot: usize,
        /// The matrix size.
        n: usize,
    },
    /// New values do not fit the sparsity pattern a factorisation was analysed for.
    #[error("the matrix does not have the sparsity pattern the solver was built for")]
    PatternMismatch,
    /// A matrix operation failed inside the linear algebra library.
    #[error("linear algebra failure: {0}")]
    LinearAlgebra(String),
    /// A name that cannot be given to a registered operator.
    #[error("cannot register an operator named {name:?}: {reason}")]
    OperatorName {
        /// The name.
        name: String,
        /// Why not.
        reason: &'static str,
    },
    /// A value that must be finite is not.
    #[error("{what} is not finite at index {index}")]
    NonFinite {
        /// What the vector is.
        what: &'static str,
        /// The first bad index.
        index: usize,
    },
    /// An iterative method stopped before reaching its tolerance (an eigensolver's restart
    /// limit, or a returned eigenpair whose residual check failed).
    #[error("{what} did not converge: relative residual {residual:e} > tolerance {tolerance:e}")]
    NoConvergence {
        /// What did not converge.
        what: String,
        /// The worst relative residual reached.
        residual: f64,
        /// The tolerance asked for.
        tolerance: f64,
    },
    /// The intrinsic Delaunay flip loop reached its cap without reaching a Delaunay
    /// triangulation (a guard against endless flipping on degenerate input).
    #[error(
        "intrinsic Delaunay flipping stopped after {flips} flips (the limit) with edges still to check"
    )]
    FlipLimit {
        /// The flips done.
        flips: usize,
        /// The cap.
        limit: usize,
    },
    /// An edge flip produced an unusable length or a degenerate triangle.
    #[error(
        "flipping edge {edge} gives length {length:e} and a triangle of area {area:e}; the quad is degenerate"
    )]
    FlipFailed {
        /// The edge being flipped.
        edge: usize,
        /// The new length computed for it.
        length: f64,
        /// The smaller area of the two new triangles.
        area: f64,
    },
    /// A 2-cell that is not a triangle (or whose three edges do not close into a loop)
    /// where an operator needs triangles (the simplicial wedge, Whitney forms).
    #[error(
        "2-cell {face} has {edges} edges forming no oriented triangle; {operator} needs triangles"
    )]
    NotATriangle {
        /// The offending 2-cell.
        face: usize,
        /// Its number of edges.
        edges: usize,
        /// The operator asked for.
        operator: &'static str,
    },
    /// The correspondence of an intrinsic triangulation with its input failed at an edge
    /// (a trace that leaves the surface or misses its end vertex, or a common-subdivision
    /// polygon that does not close): a floating-point limit on nearly degenerate input.
    #[error("the correspondence fails at intrinsic edge {edge} {vertices:?}: {reason}")]
    Correspondence {
        /// The intrinsic edge.
        edge: usize,
        /// Its endpoints.
        vertices: [u32; 2],
        /// What went wrong.
        reason: &'static str,
    },
    /// A numeric parameter is out of its range.
    #[error("{name} = {value} is invalid: {reason}")]
    InvalidParameter {
        /// The parameter.
        name: &'static str,
        /// Its value.
        value: f64,
        /// What it must be.
        reason: &'static str,
    },
}

impl From<std::convert::Infallible> for DecError {
    fn from(never: std::convert::Infallible) -> Self {
        match never {}
    }
}
