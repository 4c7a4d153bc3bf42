//! Homology, homology generators, harmonic bases and the Hodge decomposition.

use crate::arrays::{matrix, vector};
use crate::error::{Res, detached, stokes_error};
use crate::mesh::MeshHandle;
use crate::volume::VolumeHandle;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use stokes_complex::io::MeshData;
use stokes_complex::{CellComplex, Embedded, PolygonComplex};
use stokes_dec::{
    Barycentric, Calculus, D0, D1, D2, Dim2, Dim3, Dimension, Geometry, InDim, Primal,
};
use stokes_topology::harmonic::{harmonic_basis_from_cohomology, random_harmonic_basis};
use stokes_topology::hodge::HodgeSolver;

/// A complex of the bindings, for the algorithms that take any complex.
pub enum Complex {
    /// A surface mesh as a polygon complex (manifold or not).
    Surface(Embedded<PolygonComplex>),
    /// A tetrahedral mesh.
    Tetrahedral(Embedded<stokes_complex::SimplicialComplex>),
    /// A pixel set.
    Pixels(stokes_complex::CubicalComplex),
    /// A voxel set.
    Voxels(stokes_complex::CubicalComplex),
}

/// The complex of a surface or tetrahedral mesh.
pub fn mesh_complex(data: &MeshData) -> Res<Complex> {
    if !data.tets.is_empty() {
        return Ok(Complex::Tetrahedral(data.to_simplicial()?));
    }
    let c = PolygonComplex::new(data.positions.len(), &data.faces)?;
    Ok(Complex::Surface(Embedded::new(c, data.positions.clone())?))
}

/// What a Python argument names: a mesh or a volume, as a complex (built without the GIL).
pub fn complex_of(py: Python<'_>, obj: &Bound<'_, PyAny>) -> PyResult<Complex> {
    if let Ok(mesh) = obj.cast::<MeshHandle>() {
        let data = std::sync::Arc::clone(&mesh.get().data);
        return detached(py, move || mesh_complex(&data));
    }
    if let Ok(vol) = obj.cast::<VolumeHandle>() {
        let v = vol.get();
        return detached(py, || {
            let c = v.complex()?;
            Ok(if v.shape.len() == 2 {
                Complex::Pixels(c)
            } else {
                Complex::Voxels(c)
            })
        });
    }
    Err(stokes_error(
        "expected a stokes.Mesh or a stokes.volume(...)",
    ))
}

/// Runs `$body` with `$g` bound to the geometry and `$n` to its dimension type.
macro_rules! each_complex {
    ($c:expr, $g:ident, $n:ident => $body:expr) => {
        match $c {
            Complex::Surface($g) => {
                type $n = Dim2;
                $body
            }
            Complex::Tetrahedral($g) => {
                type $n = Dim3;
                $body
            }
            Complex::Pixels($g) => {
                type $n = Dim2;
                $body
            }
            Complex::Voxels($g) => {
                type $n = Dim3;
                $body
            }
        }
    };
}

/// Integer homology: Betti numbers and torsion per degree, χ.
#[pyfunction]
pub fn homology<'py>(py: Python<'py>, complex: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyDict>> {
    let c = complex_of(py, complex)?;
    let (h, chi) = detached(py, || {
        each_complex!(&c, g, _N => {
            Ok((stokes_topology::homology(g)?, g.euler_characteristic()))
        })
    })?;
    let d = PyDict::new(py);
    d.set_item("betti", h.betti)?;
    d.set_item("torsion", h.torsion)?;
    d.set_item("euler_characteristic", chi)?;
    Ok(d)
}

/// The tree–cotree loops of a surface mesh (a basis of H₁), each as its vertices.
#[pyfunction]
pub fn homology_generators<'py>(
    py: Python<'py>,
    mesh: PyRef<'py, MeshHandle>,
) -> PyResult<Vec<Bound<'py, numpy::PyArray1<i64>>>> {
    let data = std::sync::Arc::clone(&mesh.data);
    let loops = detached(py, move || {
        if !data.tets.is_empty() {
            return Err("homology_generators needs a surface mesh, not a tetrahedral one".into());
        }
        let s = stokes_complex::SurfaceMesh::new(data.positions.len(), &data.faces)?;
        Ok(stokes_topology::homology_generators(&s)?)
    })?;
    Ok(loops
        .into_iter()
        .map(|l| vector(py, l.vertices.into_iter().map(|v| v as i64).collect()))
        .collect())
}

/// Whether every entry of the circumcentric ⋆₁ is positive (an inner product on 1-forms).
fn star1_positive<G: Geometry, N: Dimension>(calc: &Calculus<&G, N>) -> Res<bool> {
    let star1 = calc.operator_by_name("star1")?;
    Ok(star1
        .matrix
        .diagonal()
        .is_some_and(|d| d.iter().all(|&x| x > 0.0)))
}

/// The dual a harmonic computation uses: the one asked for, or (`auto`) circumcentric where
/// its ⋆₁ is positive and barycentric (always positive) otherwise.
fn calculus<'g, G: Geometry, N: Dimension>(
    g: &'g G,
    dual: &str,
) -> Res<(Calculus<&'g G, N>, &'static str)> {
    let circ = Calculus::<&G, N>::new(g)?;
    match dual {
        "circumcentric" => Ok((circ, "circumcentric")),
        "barycentric" => Ok((Calculus::with_dual(g, Barycentric)?, "barycentric")),
        "auto" if star1_positive(&circ)? => Ok((circ, "circumcentric")),
        "auto" => Ok((Calculus::with_dual(g, Barycentric)?, "barycentric")),
        other => Err(format!(
            "unknown dual {other:?} for harmonic forms: auto, circumcentric or barycentric"
        )
        .into()),
    }
}

/// A harmonic basis and how it was found.
struct Harmonic {
    forms: Vec<Vec<f64>>,
    edges: usize,
    dual: &'static str,
    method: &'static str,
    closed_residual: f64,
    coclosed_residual: f64,
}

fn random_basis<G: Geometry, N: Dimension>(g: &G, dual: &str, seed: u64) -> Res<Harmonic>
where
    D0: InDim<N>,
    D1: InDim<N>,
    D2: InDim<N>,
{
    let b1 = stokes_topology::homology(g)?.betti[1];
    let (calc, name) = calculus::<G, N>(g, dual)?;
    let b = random_harmonic_basis(&calc, b1, seed)?;
    Ok(Harmonic {
        forms: b.forms.into_iter().map(|f| f.into_values()).collect(),
        edges: g.num_cells(1),
        dual: name,
        method: "random",
        closed_residual: b.closed_residual,
        coclosed_residual: b.coclosed_residual,
    })
}

/// On a closed orientable surface, the basis dual to the tree–cotree loops (as `stokes
/// harmonic`); otherwise ⋆₁-orthonormalised harmonic parts of random forms.
fn surface_basis(data: &MeshData, dual: &str, seed: u64, random: bool) -> Res<Harmonic> {
    let surface = data.to_surface()?;
    let closed = surface.boundary_facets().is_empty() && surface.complex().is_orientable();
    if !closed || random {
        return random_basis::<_, Dim2>(&surface, dual, seed);
    }
    let (calc, name) = calculus::<_, Dim2>(&surface, dual)?;
    let (_, b) = harmonic_basis_from_cohomology(&calc, surface.complex())?;
    Ok(Harmonic {
        forms: b.forms.into_iter().map(|f| f.into_values()).collect(),
        edges: surface.num_cells(1),
        dual: name,
        method: "cohomology",
        closed_residual: b.closed_residual,
        coclosed_residual: b.coclosed_residual,
    })
}

/// A basis of harmonic 1-forms as a dict: basis (k, edges), dual, method, residuals.
#[pyfunction]
#[pyo3(signature = (complex, dual="auto", seed=1, random=false))]
pub fn harmonic_basis<'py>(
    py: Python<'py>,
    complex: &Bound<'py, PyAny>,
    dual: &str,
    seed: u64,
    random: bool,
) -> PyResult<Bound<'py, PyDict>> {
    let h = if let Ok(mesh) = complex.cast::<MeshHandle>() {
        let data = std::sync::Arc::clone(&mesh.get().data);
        if data.tets.is_empty() {
            detached(py, move || surface_basis(&data, dual, seed, random))?
        } else {
            detached(py, move || {
                random_basis::<_, Dim3>(&data.to_simplicial()?, dual, seed)
            })?
        }
    } else {
        let c = complex_of(py, complex)?;
        detached(py, || match &c {
            Complex::Pixels(g) => random_basis::<_, Dim2>(g, dual, seed),
            Complex::Voxels(g) => random_basis::<_, Dim3>(g, dual, seed),
            _ => Err("harmonic_basis takes a stokes.Mesh or a stokes.volume(...)".into()),
        })?
    };
    let k = h.forms.len();
    let flat: Vec<f64> = h.forms.into_iter().flatten().collect();
    let d = PyDict::new(py);
    d.set_item("basis", matrix(py, flat, k, h.edges)?)?;
    d.set_item("dual", h.dual)?;
    d.set_item("method", h.method)?;
    d.set_item("closed_residual", h.closed_residual)?;
    d.set_item("coclosed_residual", h.coclosed_residual)?;
    Ok(d)
}

/// The parts of a Hodge decomposition, as plain values.
struct Parts {
    exact: Vec<f64>,
    coexact: Vec<f64>,
    harmonic: Vec<f64>,
    potential: Vec<f64>,
    copotential: Vec<f64>,
    dual: &'static str,
}

fn decompose<G: Geometry, N: Dimension>(g: &G, omega: Vec<f64>, dual: &str) -> Res<Parts>
where
    D0: InDim<N>,
    D1: InDim<N>,
    D2: InDim<N>,
{
    let edges = g.num_cells(1);
    if omega.len() != edges {
        return Err(format!(
            "omega has {} values but the complex has {edges} edges",
            omega.len()
        )
        .into());
    }
    if let Some(e) = omega.iter().position(|x| !x.is_finite()) {
        return Err(format!("omega[{e}] = {} is not finite", omega[e]).into());
    }
    let (calc, name) = calculus::<G, N>(g, dual)?;
    let solver = HodgeSolver::new(&calc)?;
    let w = calc.form::<D1, Primal>(omega)?;
    let h = solver.decompose(&w)?;
    Ok(Parts {
        exact: h.exact.into_values(),
        coexact: h.coexact.into_values(),
        harmonic: h.harmonic.into_values(),
        potential: h.potential.into_values(),
        copotential: h.copotential.into_values(),
        dual: name,
    })
}

/// ω = dη + δΩ + h, ⋆₁-orthogonal.
#[pyfunction]
#[pyo3(signature = (complex, omega, dual="auto"))]
pub fn hodge_decomposition<'py>(
    py: Python<'py>,
    complex: &Bound<'py, PyAny>,
    omega: numpy::PyReadonlyArray1<'py, f64>,
    dual: &str,
) -> PyResult<Bound<'py, PyDict>> {
    let omega = omega.as_array().to_vec();
    let c = complex_of(py, complex)?;
    let p = detached(
        py,
        move || each_complex!(&c, g, N => decompose::<_, N>(g, omega, dual)),
    )?;
    let d = PyDict::new(py);
    d.set_item("exact", vector(py, p.exact))?;
    d.set_item("coexact", vector(py, p.coexact))?;
    d.set_item("harmonic", vector(py, p.harmonic))?;
    d.set_item("potential", vector(py, p.potential))?;
    d.set_item("copotential", vector(py, p.copotential))?;
    d.set_item("dual", p.dual)?;
    Ok(d)
}
