//! The error of this crate.

/// Why a picture or a plot cannot be made; names the offending element.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum VizError {
    /// A wrong length, a non-finite value or an index out of range.
    #[error(transparent)]
    Input(#[from] stokes_complex::InputError),
    /// A picture of zero width or height, or of more than [`MAX_PIXELS`](crate::MAX_PIXELS)
    /// pixels.
    #[error("a picture of {width} × {height} pixels (each side must be at least 1, the whole at most {max} pixels)", max = crate::MAX_PIXELS)]
    PictureSize {
        /// The width asked for.
        width: usize,
        /// The height asked for.
        height: usize,
    },
    /// A plot's data is unusable.
    #[error(transparent)]
    Plot(#[from] crate::plot::PlotError),
    /// Writing a file failed (the error names the path).
    #[error(transparent)]
    Io(#[from] stokes_complex::io::IoError),
}
