//! The typed error of every constructor in this crate.

use thiserror::Error;

/// What can be wrong with the input of a complex constructor.
///
/// Every variant names the offending element (0-based, in input order) so that a user can
/// find it in their file.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum ComplexError {
    /// A wrong length, a non-finite value or an index out of range.
    #[error(transparent)]
    Input(#[from] crate::InputError),
    /// The input has no cells at all.
    #[error("empty complex: no cells")]
    Empty,
    /// A cell refers to a vertex that does not exist.
    #[error("cell {cell} refers to vertex {vertex}, but there are only {n_vertices} vertices")]
    IndexOutOfRange {
        /// The offending cell (face, simplex, edge) in input order.
        cell: usize,
        /// The vertex index it refers to.
        vertex: u64,
        /// The number of vertices.
        n_vertices: usize,
    },
    /// A cell lists the same vertex twice.
    #[error("cell {cell} lists vertex {vertex} twice")]
    RepeatedVertex {
        /// The offending cell.
        cell: usize,
        /// The repeated vertex.
        vertex: u32,
    },
    /// Two cells have the same vertex set.
    #[error("cell {second} repeats cell {first} (same vertices)")]
    RepeatedCell {
        /// The first occurrence.
        first: usize,
        /// The repetition.
        second: usize,
    },
    /// A cell has too few or too many vertices for its kind.
    #[error("cell {cell} has {len} vertices; {expected}")]
    BadCellSize {
        /// The offending cell.
        cell: usize,
        /// Its number of vertices.
        len: usize,
        /// What was expected, in words.
        expected: &'static str,
    },
    /// Simplicial complexes here have dimension at most 3.
    #[error("simplex {cell} has dimension {dim}; at most 3 is supported")]
    DimensionTooLarge {
        /// The offending simplex.
        cell: usize,
        /// Its dimension.
        dim: usize,
    },
    /// An edge is shared by more than two faces.
    #[error(
        "non-manifold edge ({a}, {b}): it is shared by {count} faces (faces {f0}, {f1}, {f2}, ...)"
    )]
    NonManifoldEdge {
        /// First endpoint.
        a: u32,
        /// Second endpoint.
        b: u32,
        /// Number of faces containing the edge.
        count: usize,
        /// Three of those faces.
        f0: usize,
        /// Three of those faces.
        f1: usize,
        /// Three of those faces.
        f2: usize,
    },
    /// The faces around a vertex do not form a single fan (disk or half-disk).
    #[error("non-manifold vertex {vertex}: its faces form {fans} separate fans")]
    NonManifoldVertex {
        /// The offending vertex.
        vertex: u32,
        /// The number of separate fans of faces around it.
        fans: usize,
    },
    /// Two faces of an orientable component traverse their common edge in the same direction.
    #[error(
        "inconsistent orientation: faces {f0} and {f1} both traverse edge ({a}, {b}) in the same direction, on an orientable component"
    )]
    InconsistentOrientation {
        /// First endpoint of the edge.
        a: u32,
        /// Second endpoint of the edge.
        b: u32,
        /// One face.
        f0: usize,
        /// The other face.
        f1: usize,
    },
    /// A coordinate is NaN or infinite.
    #[error("vertex {vertex} has a non-finite coordinate")]
    NonFiniteCoordinate {
        /// The offending vertex.
        vertex: usize,
    },
    /// A per-cell array has the wrong length.
    #[error("{what}: expected {expected} values, got {got}")]
    LengthMismatch {
        /// What the array is.
        what: &'static str,
        /// The expected length (the number of cells).
        expected: usize,
        /// The given length.
        got: usize,
    },
    /// A face has zero (or numerically zero) area where the geometry needs positive area.
    #[error("face {face} is degenerate (area {area:e})")]
    DegenerateFace {
        /// The offending face.
        face: usize,
        /// Its area.
        area: f64,
    },
    /// An edge length is not a positive finite number.
    #[error("edge {edge} has invalid length {length}")]
    InvalidLength {
        /// The offending edge.
        edge: usize,
        /// Its length.
        length: f64,
    },
    /// A degree outside 0..=dim was asked for.
    #[error("degree {k} is out of range for a complex of dimension {dim}")]
    DegreeOutOfRange {
        /// The asked degree.
        k: usize,
        /// The dimension of the complex.
        dim: usize,
    },
    /// A grid or volume description is invalid (zero size, too large, mask of the wrong size).
    #[error("invalid grid: {0}")]
    InvalidGrid(String),
    /// A generator parameter is out of its range.
    #[error("invalid parameter {name} = {value}: {reason}")]
    InvalidParameter {
        /// The parameter.
        name: &'static str,
        /// Its value, printed.
        value: String,
        /// Why it is invalid.
        reason: &'static str,
    },
    /// The complex is too large for 32-bit cell indices.
    #[error("too many cells: {0} exceeds the 32-bit index range")]
    TooLarge(usize),
}
