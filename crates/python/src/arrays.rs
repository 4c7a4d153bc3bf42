//! numpy arrays out of Rust vectors.

use crate::error::{Res, stokes_error};
use numpy::ndarray::{Array1, Array2, Array3};
use numpy::{IntoPyArray, PyArray1, PyArray2, PyArray3};
use pyo3::prelude::*;

/// A `(rows, cols)` float64 array of row-major `data`.
pub fn matrix<'py, T: numpy::Element>(
    py: Python<'py>,
    data: Vec<T>,
    rows: usize,
    cols: usize,
) -> PyResult<Bound<'py, PyArray2<T>>> {
    Array2::from_shape_vec((rows, cols), data)
        .map(|a| a.into_pyarray(py))
        .map_err(stokes_error)
}

/// A `(a, b, c)` array of row-major `data`.
pub fn cube<'py, T: numpy::Element>(
    py: Python<'py>,
    data: Vec<T>,
    shape: [usize; 3],
) -> PyResult<Bound<'py, PyArray3<T>>> {
    Array3::from_shape_vec((shape[0], shape[1], shape[2]), data)
        .map(|a| a.into_pyarray(py))
        .map_err(stokes_error)
}

/// A 1-D array.
pub fn vector<'py, T: numpy::Element>(py: Python<'py>, data: Vec<T>) -> Bound<'py, PyArray1<T>> {
    Array1::from_vec(data).into_pyarray(py)
}

/// Rows of 3 as a flat vector.
pub fn flatten3(rows: &[[f64; 3]]) -> Vec<f64> {
    rows.iter().flatten().copied().collect()
}

/// A vertex index of a face array: in `0..=u32::MAX`, or an error naming the face.
pub fn vertex_index(what: &str, cell: usize, corner: usize, v: i64) -> Res<u32> {
    u32::try_from(v).map_err(|_| {
        format!("{what} {cell}: vertex index {v} (corner {corner}) is out of range").into()
    })
}
