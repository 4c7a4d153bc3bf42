//! `stokes._stokes`: the compiled half of the Python package `stokes`.
//!
//! The Python half (`python/stokes/__init__.py`) checks and converts the arguments (dtypes,
//! shapes, names) and documents the API; this half does the work, with the GIL released,
//! calling the same library functions as the `stokes` command line. Every error, and a panic
//! as the last resort, becomes `stokes.StokesError` (a `ValueError`) carrying the library's
//! message.

mod arrays;
mod calculus;
mod error;
mod fields;
mod info;
mod mesh;
mod phasefield;
mod spectrum;
mod topology;
mod volume;

use pyo3::prelude::*;

/// The module `stokes._stokes`.
#[pymodule]
fn _stokes(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("StokesError", m.py().get_type::<error::StokesError>())?;
    m.add_class::<mesh::MeshHandle>()?;
    m.add_class::<calculus::CalculusHandle>()?;
    m.add_class::<volume::VolumeHandle>()?;
    m.add_function(wrap_pyfunction!(info::info, m)?)?;
    m.add_function(wrap_pyfunction!(topology::homology, m)?)?;
    m.add_function(wrap_pyfunction!(topology::homology_generators, m)?)?;
    m.add_function(wrap_pyfunction!(topology::harmonic_basis, m)?)?;
    m.add_function(wrap_pyfunction!(topology::hodge_decomposition, m)?)?;
    m.add_function(wrap_pyfunction!(spectrum::eigenpairs, m)?)?;
    m.add_function(wrap_pyfunction!(fields::ricci_flow, m)?)?;
    m.add_function(wrap_pyfunction!(fields::cross_field, m)?)?;
    m.add_function(wrap_pyfunction!(phasefield::denoise, m)?)?;
    m.add_function(wrap_pyfunction!(phasefield::mesh_denoise, m)?)?;
    m.add("OPERATOR_NAMES", calculus::operator_names())?;
    Ok(())
}
