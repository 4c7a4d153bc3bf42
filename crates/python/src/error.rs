//! `stokes.StokesError`, and running library work with the GIL released and panics caught.

use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use std::panic::{AssertUnwindSafe, catch_unwind};

pyo3::create_exception!(
    _stokes,
    StokesError,
    PyValueError,
    "Every bad input and every failure of stokes: the library's message, naming the offending \
     element (a vertex, an edge (a, b), a face, a line). A subclass of ValueError."
);

/// An error of the library or of the bindings, as its message.
pub type BoxError = Box<dyn std::error::Error + Send + Sync>;

/// A result whose error becomes a `StokesError`.
pub type Res<T> = Result<T, BoxError>;

/// The `StokesError` of a message.
pub fn stokes_error(message: impl std::fmt::Display) -> PyErr {
    StokesError::new_err(message.to_string())
}

/// Runs `work` with the GIL released (other Python threads run meanwhile); its error, or a
/// panic (a bug: no input should cause one), becomes a `StokesError`.
pub fn detached<T: Send>(py: Python<'_>, work: impl FnOnce() -> Res<T> + Send) -> PyResult<T> {
    match py.detach(|| catch_unwind(AssertUnwindSafe(work))) {
        Ok(Ok(v)) => Ok(v),
        Ok(Err(e)) => Err(stokes_error(e)),
        Err(panic) => {
            let what = panic
                .downcast_ref::<&str>()
                .map(|s| s.to_string())
                .or_else(|| panic.downcast_ref::<String>().cloned())
                .unwrap_or_else(|| "a panic without a message".to_string());
            Err(stokes_error(format!(
                "internal error in stokes (please report it): {what}"
            )))
        }
    }
}
