//! The typed error of the phase-field crate.

use stokes_complex::ComplexError;
use stokes_dec::DecError;
use thiserror::Error;

/// What can go wrong setting up or running an Ambrosio–Tortorelli problem.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum PhaseFieldError {
    /// A wrong length, a non-finite value or an index out of range.
    #[error(transparent)]
    Input(#[from] stokes_complex::InputError),
    /// An operator of the calculus could not be built, or a factorisation failed.
    #[error(transparent)]
    Dec(#[from] DecError),
    /// The complex (or an image's grid) is invalid.
    #[error(transparent)]
    Complex(#[from] ComplexError),
    /// A parameter that must be positive and finite is not.
    #[error("{name} must be positive and finite, got {value}")]
    NonPositive {
        /// The parameter.
        name: &'static str,
        /// Its value.
        value: f64,
    },
    /// A parameter has a value outside its domain for another reason.
    #[error("{name} = {value}: {reason}")]
    InvalidParameter {
        /// The parameter.
        name: &'static str,
        /// Its value, as written.
        value: String,
        /// What is wrong with it.
        reason: &'static str,
    },
    /// A vector has the wrong length for the cells it lives on.
    #[error("{what}: expected {expected} values, got {got}")]
    LengthMismatch {
        /// What the vector is.
        what: &'static str,
        /// The expected length.
        expected: usize,
        /// The given length.
        got: usize,
    },
    /// An inpainting mask (or a reference image) does not have the size of the image.
    #[error("the {what} is {got_width}×{got_height} pixels but the image is {width}×{height}")]
    SizeMismatch {
        /// Which image: "mask", "reference".
        what: &'static str,
        /// The image's width.
        width: usize,
        /// The image's height.
        height: usize,
        /// The other image's width.
        got_width: usize,
        /// The other image's height.
        got_height: usize,
    },
    /// Two images with different channel counts are compared.
    #[error("the {what} has {got} channels but the image has {expected}")]
    ChannelMismatch {
        /// Which image.
        what: &'static str,
        /// The image's channel count.
        expected: usize,
        /// The other image's channel count.
        got: usize,
    },
    /// The layout cannot be used on this complex or image.
    #[error("the {variant} layout cannot be used here: {reason}")]
    Unsupported {
        /// The layout ("u2v0", "u0v1").
        variant: &'static str,
        /// Why not.
        reason: String,
    },
    /// Preconditioned conjugate gradients did not reach the tolerance, even after a fresh
    /// factorisation (a numerically singular or indefinite system).
    #[error(
        "the {system} system did not converge: relative residual {residual:e} after {iterations} iterations"
    )]
    NotConverged {
        /// "u" or "v".
        system: &'static str,
        /// Iterations done.
        iterations: usize,
        /// The relative residual reached.
        residual: f64,
    },
    /// A computed value that must be finite is not (a numerical failure upstream, e.g. a
    /// singular system whose solve returned NaN).
    #[error("the {what} of cell {cell} is not finite")]
    NonFiniteResult {
        /// What the value is.
        what: &'static str,
        /// The cell (face or surfel id, 0-based).
        cell: usize,
    },
    /// A face of a mesh is not a triangle (the mesh methods need triangles).
    #[error("face {face} has {vertices} vertices; the mesh methods need triangles")]
    NotTriangle {
        /// The face id (0-based).
        face: usize,
        /// Its vertex count.
        vertices: usize,
    },
    /// A face of a mesh has (numerically) zero area, so it has no normal.
    #[error("face {face} is degenerate (area {area:e}): it has no normal")]
    DegenerateFace {
        /// The face id (0-based).
        face: usize,
        /// Its area.
        area: f64,
    },
    /// A face id (of an inpainting mask, say) is not a face of the mesh.
    #[error("face id {face} is out of range: the mesh has {faces} faces")]
    FaceOutOfRange {
        /// The offending id.
        face: usize,
        /// The number of faces.
        faces: usize,
    },
    /// A Hodge star ⋆₁ that must be positive is not (a circumcentric dual on a mesh with
    /// obtuse or right angle pairs opposite an edge).
    #[error(
        "the {dual} Hodge star on edge {edge} is {value:e}, not positive: the AT cross term \
         would not be convex (use the barycentric dual for such meshes)"
    )]
    NonPositiveStar {
        /// The dual structure's name.
        dual: String,
        /// The edge id.
        edge: usize,
        /// ⋆₁ on it.
        value: f64,
    },
}

/// `Ok(())` if `value` is positive and finite.
pub(crate) fn positive(name: &'static str, value: f64) -> Result<(), PhaseFieldError> {
    if value.is_finite() && value > 0.0 {
        Ok(())
    } else {
        Err(PhaseFieldError::NonPositive { name, value })
    }
}

impl From<std::convert::Infallible> for PhaseFieldError {
    fn from(never: std::convert::Infallible) -> Self {
        match never {}
    }
}
