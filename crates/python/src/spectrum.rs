//! `stokes.eigenpairs`: the smallest eigenpairs of Δ₀ or Δ₁, as `stokes spectrum` computes
//! them.

use crate::arrays::{matrix, vector};
use crate::error::{Res, detached};
use crate::topology::{Complex, complex_of};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use stokes_dec::spectrum::{EigenOptions, EigenPairs, MassMatrix, smallest_eigenpairs};
use stokes_dec::{
    Barycentric, Calculus, Circumcentric, D0, D1, DecError, Dim2, Dim3, Dimension, Geometry, Hot,
    InDim, MixedVoronoi,
};

/// The eigenpairs and the dual they were computed with.
struct Spectrum {
    pairs: EigenPairs,
    dual: &'static str,
}

/// L φ = λ M φ with L = d₀ᵀ⋆₁d₀ and M the mixed-Voronoi areas by default (circumcentric
/// where the mixed dual does not apply), or the pencil of the dual asked for.
fn functions<G: Geometry, N: Dimension>(g: &G, k: usize, dual: Option<&str>) -> Res<Spectrum>
where
    D0: InDim<N>,
{
    let n = g.num_cells(0);
    if k > n {
        return Err(format!("k = {k} is more than the {n} vertices").into());
    }
    let opts = EigenOptions::default().deflating_components(g, k);
    let (l, m, name) = match dual {
        Some("circumcentric") => {
            let (l, m) = Calculus::<_, N>::with_dual(g, Circumcentric)?.hodge_pencil::<D0>()?;
            (l, m, "circumcentric")
        }
        Some("barycentric") => {
            let (l, m) = Calculus::<_, N>::with_dual(g, Barycentric)?.hodge_pencil::<D0>()?;
            (l, m, "barycentric")
        }
        Some("hot") => {
            let (l, m) = Calculus::<_, N>::with_dual(g, Hot::default())?.hodge_pencil::<D0>()?;
            (l, m, "hot")
        }
        None | Some("mixed") => {
            let circ = Calculus::<_, N>::with_dual(g, Circumcentric)?;
            let mixed = Calculus::<_, N>::with_dual(g, MixedVoronoi)?;
            match mixed.star::<D0>() {
                Ok(s) => (
                    circ.hodge_pencil::<D0>()?.0,
                    MassMatrix::from(s.matrix()),
                    "mixed",
                ),
                Err(DecError::Unsupported { .. }) if dual.is_none() => {
                    let (l, m) = circ.hodge_pencil::<D0>()?;
                    (l, m, "circumcentric")
                }
                Err(e) => return Err(e.into()),
            }
        }
        Some(other) => return Err(unknown_dual(other)),
    };
    Ok(Spectrum {
        pairs: smallest_eigenpairs(&l, &m, k, &opts)?,
        dual: name,
    })
}

fn unknown_dual(name: &str) -> crate::error::BoxError {
    format!("unknown dual {name:?} for eigenpairs: mixed, circumcentric, barycentric or hot").into()
}

/// (⋆₁Δ₁) x = λ ⋆₁ x on 1-forms.
fn one_forms<G: Geometry, N: Dimension>(g: &G, k: usize, dual: Option<&str>) -> Res<Spectrum>
where
    D1: InDim<N>,
{
    let n = g.num_cells(1);
    if k > n {
        return Err(format!("k = {k} is more than the {n} edges").into());
    }
    let opts = EigenOptions::default();
    let (pairs, name) = match dual {
        Some("barycentric") => (
            Calculus::<_, N>::with_dual(g, Barycentric)?.hodge_spectrum::<D1>(k, &opts)?,
            "barycentric",
        ),
        Some("hot") => (
            Calculus::<_, N>::with_dual(g, Hot::default())?.hodge_spectrum::<D1>(k, &opts)?,
            "hot",
        ),
        None | Some("circumcentric") => (
            Calculus::<_, N>::with_dual(g, Circumcentric)?.hodge_spectrum::<D1>(k, &opts)?,
            "circumcentric",
        ),
        Some("mixed") => {
            return Err(
                "dual=\"mixed\" defines only vertex areas (⋆₀); degree=1 needs ⋆₁ and \
                        ⋆₂: use circumcentric or barycentric"
                    .into(),
            );
        }
        Some(other) => return Err(unknown_dual(other)),
    };
    Ok(Spectrum { pairs, dual: name })
}

fn spectrum<G: Geometry, N: Dimension>(
    g: &G,
    k: usize,
    degree: u8,
    dual: Option<&str>,
) -> Res<Spectrum>
where
    D0: InDim<N>,
    D1: InDim<N>,
{
    if k == 0 {
        return Err("k must be at least 1".into());
    }
    match degree {
        0 => functions::<G, N>(g, k, dual),
        1 => one_forms::<G, N>(g, k, dual),
        d => Err(format!("degree must be 0 (functions) or 1 (1-forms), got {d}").into()),
    }
}

/// The k smallest eigenpairs as a dict: values (k,), vectors (n, k), dual, residuals, ….
#[pyfunction]
#[pyo3(signature = (complex, k=20, degree=0, dual=None))]
pub fn eigenpairs<'py>(
    py: Python<'py>,
    complex: &Bound<'py, PyAny>,
    k: usize,
    degree: u8,
    dual: Option<String>,
) -> PyResult<Bound<'py, PyDict>> {
    let c = complex_of(py, complex)?;
    let dual = dual.as_deref();
    let s = detached(py, || match &c {
        Complex::Surface(g) => spectrum::<_, Dim2>(g, k, degree, dual),
        Complex::Tetrahedral(g) => spectrum::<_, Dim3>(g, k, degree, dual),
        Complex::Pixels(g) => spectrum::<_, Dim2>(g, k, degree, dual),
        Complex::Voxels(g) => spectrum::<_, Dim3>(g, k, degree, dual),
    })?;
    let p = &s.pairs;
    let (rows, cols) = (p.vectors.nrows(), p.vectors.ncols());
    let mut flat = Vec::with_capacity(rows * cols);
    for i in 0..rows {
        for j in 0..cols {
            flat.push(p.vectors[(i, j)]);
        }
    }
    let d = PyDict::new(py);
    d.set_item("values", vector(py, p.values.clone()))?;
    d.set_item("vectors", matrix(py, flat, rows, cols)?)?;
    d.set_item("dual", s.dual)?;
    d.set_item("residuals", vector(py, p.residuals.clone()))?;
    d.set_item("shift", p.shift)?;
    d.set_item("solves", p.solves)?;
    d.set_item("restarts", p.restarts)?;
    Ok(d)
}
