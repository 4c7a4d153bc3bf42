//! `stokes.denoise` and `stokes.mesh_denoise`: Ambrosio–Tortorelli restoration, as `stokes
//! denoise` and `stokes mesh-denoise`.

use crate::arrays::{flatten3, matrix, vector};
use crate::error::{Res, detached, stokes_error};
use crate::mesh::MeshHandle;
use numpy::{PyReadonlyArray2, PyReadonlyArray3};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use stokes_complex::Image;
use stokes_complex::io::numbers::check_positive;
use stokes_phasefield::images::{self, RestoreOptions};
use stokes_phasefield::mesh::{MeshDual, MeshOptions, denoise_mesh};
use stokes_phasefield::{Schedule, Variant};

/// The restored image (h·w·c, row-major) and v per pixel (h·w).
fn restore(
    size: (usize, usize, usize),
    pixels: Vec<f64>,
    mask: Option<Vec<f64>>,
    options: &RestoreOptions,
) -> Res<(Vec<f64>, Vec<f64>)> {
    let (h, w, c) = size;
    let image = Image::new(w, h, c, pixels)?;
    let mask = match mask {
        Some(m) => Some(Image::new(w, h, 1, m)?),
        None => None,
    };
    let r = images::restore(&image, mask.as_ref(), options, |_| {})?;
    Ok((r.u.data().to_vec(), r.pixel_v))
}

/// Ambrosio–Tortorelli restoration of an `(h, w, c)` image (c = 1 or 3); returns (u, v).
#[pyfunction]
#[pyo3(signature = (image, alpha, lambdas, eps, mask, variant, max_iter, tol))]
#[allow(clippy::too_many_arguments)]
pub fn denoise<'py>(
    py: Python<'py>,
    image: PyReadonlyArray3<'py, f64>,
    alpha: f64,
    lambdas: Vec<f64>,
    eps: Vec<f64>,
    mask: Option<PyReadonlyArray2<'py, f64>>,
    variant: &str,
    max_iter: usize,
    tol: f64,
) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyAny>)> {
    // as `stokes denoise`: λ a strictly decreasing list (a scale space), every ε positive
    check_positive("lam", &lambdas, true).map_err(stokes_error)?;
    check_positive("eps", &eps, false).map_err(stokes_error)?;
    let a = image.as_array();
    let (h, w, c) = a.dim();
    let pixels: Vec<f64> = a.iter().copied().collect();
    let mask = match &mask {
        Some(m) => {
            let m = m.as_array();
            if m.dim() != (h, w) {
                return Err(stokes_error(format!(
                    "the mask is {}×{} but the image is {h}×{w} (height × width)",
                    m.nrows(),
                    m.ncols()
                )));
            }
            Some(m.iter().copied().collect())
        }
        None => None,
    };
    let options = RestoreOptions {
        variant: match variant {
            "u2v0" => Variant::U2V0,
            "u0v1" => Variant::U0V1,
            other => {
                return Err(stokes_error(format!(
                    "unknown variant {other:?}: u2v0 or u0v1"
                )));
            }
        },
        alpha,
        schedule: Schedule {
            epsilons: eps,
            lambdas,
            tol,
            max_iter,
        },
        ..RestoreOptions::default()
    };
    let (u, v) = detached(py, || restore((h, w, c), pixels, mask, &options))?;
    let u = numpy::ndarray::Array3::from_shape_vec((h, w, c), u).map_err(stokes_error)?;
    let v = matrix(py, v, h, w)?;
    Ok((
        numpy::IntoPyArray::into_pyarray(u, py).into_any(),
        v.into_any(),
    ))
}

/// Ambrosio–Tortorelli denoising of a triangle mesh (normals → AT → positions).
#[pyfunction]
#[pyo3(signature = (mesh, alpha, lam, eps, iterations, vertex_iterations, tol, dual))]
#[allow(clippy::too_many_arguments)]
pub fn mesh_denoise<'py>(
    py: Python<'py>,
    mesh: PyRef<'py, MeshHandle>,
    alpha: f64,
    lam: f64,
    eps: Vec<f64>,
    iterations: usize,
    vertex_iterations: usize,
    tol: f64,
    dual: &str,
) -> PyResult<Bound<'py, PyDict>> {
    let options = MeshOptions {
        alpha,
        lambda: lam,
        epsilons: eps,
        outer_iterations: iterations,
        vertex_iterations,
        tol,
        dual: match dual {
            "barycentric" => MeshDual::Barycentric,
            "circumcentric" => MeshDual::Circumcentric,
            other => {
                return Err(stokes_error(format!(
                    "unknown dual {other:?}: barycentric or circumcentric"
                )));
            }
        },
        ..MeshOptions::default()
    };
    let data = std::sync::Arc::clone(&mesh.data);
    let r = detached(py, move || {
        if !data.tets.is_empty() {
            return Err("mesh_denoise needs a triangle surface mesh, not a tetrahedral one".into());
        }
        let surface = data.to_surface()?;
        let r = denoise_mesh(&surface, &options, |_| {})?;
        let mut out = (*data).clone();
        out.positions = r.positions.clone();
        Ok((out, r))
    })?;
    let (out, r) = r;
    let d = PyDict::new(py);
    d.set_item("mesh", MeshHandle::new(out))?;
    d.set_item("v", vector(py, r.v))?;
    d.set_item("face_v", vector(py, r.face_v))?;
    let nf = r.normals.len();
    d.set_item("normals", matrix(py, flatten3(&r.normals), nf, 3)?)?;
    d.set_item("iterations", r.iterations)?;
    d.set_item("converged", r.converged)?;
    Ok(d)
}
