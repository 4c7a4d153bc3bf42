//! The typed errors of the fields crate.

use stokes_complex::ComplexError;
use stokes_dec::DecError;
use stokes_topology::TopologyError;

/// Errors of Ricci flow, transport, holonomy and direction-field computations. Each variant
/// names the offending element (vertex, edge, face) and the numbers involved.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum FieldsError {
    /// A wrong length, a non-finite value or an index out of range.
    #[error(transparent)]
    Input(#[from] stokes_complex::InputError),
    /// The input complex is malformed or unsuitable.
    #[error(transparent)]
    Complex(#[from] ComplexError),
    /// An operator or a solve of the dec crate failed.
    #[error(transparent)]
    Dec(#[from] DecError),
    /// A topological computation (generators, cut graph, cohomology) failed.
    #[error(transparent)]
    Topology(#[from] TopologyError),
    /// Connections and direction fields need triangles; this face has another size.
    #[error("face {face} has {len} corners; connections and direction fields need triangles")]
    FieldNotTriangle {
        /// The face.
        face: usize,
        /// Its number of corners.
        len: usize,
    },
    /// The surface is not orientable; tangent frames need a coherent orientation.
    #[error("the surface is not orientable; tangent directions need a coherent orientation")]
    FieldNotOrientable,
    /// The edge lengths of a face violate the (strict) triangle inequality.
    #[error("face {face} has edge lengths {lengths:?}, which violate the triangle inequality")]
    FieldDegenerateFace {
        /// The face.
        face: usize,
        /// Its three edge lengths, in half-edge order.
        lengths: [f64; 3],
    },
    /// The method needs a closed surface; this edge lies on the boundary.
    #[error("edge {edge} lies on the boundary; this method needs a closed surface")]
    FieldNotClosed {
        /// A boundary edge.
        edge: usize,
    },
    /// Prescribed singularity indices violate Poincaré–Hopf (Σ k = n χ in 1/n turns).
    #[error(
        "the singularity indices sum to {sum} (in 1/{n} turns) but must sum to n·χ = {expected}"
    )]
    IndexSumMismatch {
        /// The sum of the prescribed indices.
        sum: i64,
        /// n · χ.
        expected: i64,
        /// The symmetry order n of the field.
        n: u32,
    },
    /// A prescribed singularity names a vertex that does not exist or is given twice.
    #[error("singularity at vertex {vertex}: {reason}")]
    BadSingularity {
        /// The vertex.
        vertex: usize,
        /// What is wrong.
        reason: String,
    },
    /// A path of cells is not connected (consecutive cells are not adjacent).
    #[error("{what}: step {step} from {from} to {to} is not a step to an adjacent cell")]
    BrokenPath {
        /// Which kind of path.
        what: &'static str,
        /// The step.
        step: usize,
        /// The cell the step starts at.
        from: usize,
        /// The cell it should end at.
        to: usize,
    },
    /// A parameter is out of range.
    #[error("invalid {name} = {value}: {reason}")]
    FieldInvalidParameter {
        /// The parameter.
        name: &'static str,
        /// Its value.
        value: String,
        /// Why it is invalid.
        reason: &'static str,
    },
    /// A vector has the wrong length.
    #[error("{what}: expected {expected} values, got {got}")]
    FieldLengthMismatch {
        /// What the vector is.
        what: &'static str,
        /// The expected length.
        expected: usize,
        /// The given length.
        got: usize,
    },
    /// The computation needs topology (cycle generators) that is not available for this
    /// surface.
    #[error("{what} is not supported on this surface: {reason}")]
    FieldUnsupported {
        /// What was asked for.
        what: &'static str,
        /// Why not.
        reason: String,
    },
    /// Ricci flow: the target curvatures violate Gauss–Bonnet (Σ K̄ = 2πχ on a closed surface
    /// or with prescribed geodesic curvature on the boundary).
    #[error(
        "the target curvatures sum to {sum} but Gauss–Bonnet needs 2πχ = {expected} (χ = {euler_characteristic})"
    )]
    RicciGaussBonnet {
        /// Σ K̄ over all vertices.
        sum: f64,
        /// 2πχ.
        expected: f64,
        /// The Euler characteristic χ.
        euler_characteristic: i64,
    },
    /// Ricci flow: a prescribed cone is not admissible (a vertex that does not exist or is
    /// unreferenced, given twice, on a fixed boundary, a cone angle 2π − K̄ ≤ 0, a non-finite
    /// value).
    #[error("cone at vertex {vertex} (target curvature {curvature}): {reason}")]
    RicciBadCone {
        /// The vertex id (0-based, file order).
        vertex: usize,
        /// The requested target curvature K̄ (radians).
        curvature: f64,
        /// What is wrong.
        reason: String,
    },
    /// Ricci flow: the iteration cap was reached before max |K − K̄| fell below the tolerance
    /// (the metric reached is valid — every face a Euclidean triangle — but not flat enough).
    #[error(
        "Ricci flow did not converge in {iterations} iterations: max |K − K̄| = {max_error:e} (tolerance {tolerance:e}){}",
        limiting_face_note(*.limiting_face)
    )]
    RicciNoConvergence {
        /// Newton iterations done.
        iterations: usize,
        /// The final max |K − K̄|.
        max_error: f64,
        /// The requested tolerance.
        tolerance: f64,
        /// The face whose triangle inequality cut the last line search short (a longer
        /// trial step would have degenerated it), if one did: a flow that stalls against a
        /// degenerating triangle (circle packings, vertex scaling without flips) names it.
        limiting_face: Option<usize>,
    },
    /// Ricci flow: the metric of a face violates the triangle inequality and no step could
    /// be taken that keeps every face a Euclidean triangle (without flips, or with a circle
    /// packing scheme).
    #[error(
        "Ricci flow, iteration {iteration}: face {face} has lengths {lengths:?}, which violate the triangle inequality"
    )]
    RicciTriangleInequality {
        /// The iteration.
        iteration: usize,
        /// The face (of the current intrinsic triangulation).
        face: usize,
        /// Its three edge lengths, in half-edge order.
        lengths: [f64; 3],
    },
    /// Ricci flow: the backtracking line search found no step decreasing the energy.
    #[error(
        "Ricci flow, iteration {iteration}: the line search failed (step {step:e}, max |K − K̄| = {max_error:e})"
    )]
    RicciLineSearch {
        /// The iteration.
        iteration: usize,
        /// The last step length tried.
        step: f64,
        /// The current max |K − K̄|.
        max_error: f64,
    },
    /// Ricci flow: the intrinsic Delaunay flips did not terminate within the cap.
    #[error("Ricci flow: more than {limit} edge flips in one Delaunay pass")]
    RicciFlipLimit {
        /// The cap.
        limit: usize,
    },
    /// Ricci flow: writing the layout failed.
    #[error(transparent)]
    RicciIo(#[from] stokes_complex::io::IoError),
}

/// The suffix of [`FieldsError::RicciNoConvergence`]'s message naming the limiting face.
fn limiting_face_note(face: Option<usize>) -> String {
    match face {
        Some(f) => format!(
            "; the last step was cut short because a longer one breaks the triangle inequality of face {f}"
        ),
        None => String::new(),
    }
}
