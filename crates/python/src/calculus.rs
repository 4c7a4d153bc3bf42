//! `stokes.Calculus`: the named operators of `stokes operator` as sparse triplets.

use crate::arrays::{matrix, vector};
use crate::error::{Res, detached, stokes_error};
use crate::mesh::MeshHandle;
use crate::topology::{Complex, complex_of};
use numpy::PyArray1;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use stokes_complex::{CellComplex, CubicalComplex, Embedded, PolygonComplex, SimplicialComplex};
use stokes_dec::hot::{HotOptions, optimise_weights};
use stokes_dec::{
    Barycentric, Calculus, CellIndex, Circumcentric, Dim2, Dim3, Dimension, FORM_OPERATOR_NAMES,
    Geometry, IntrinsicTriangulation, MixedVoronoi, NamedOperator, OPERATOR_NAMES, Weighted,
};

/// The operators the intrinsic Delaunay dual provides, as in `stokes operator`.
const VERTEX_OPERATORS: &[&str] = stokes_dec::VERTEX_OPERATOR_NAMES;

/// The operators a mixed Voronoi dual changes (it defines vertex areas only).
const MIXED_OPERATORS: &[&str] = &["mass", "star0", "star0-inv"];

/// The dual structures, by the names of `stokes operator --dual`.
pub enum DualChoice {
    /// Circumcentric (Voronoi) dual.
    Circumcentric,
    /// Barycentric dual.
    Barycentric,
    /// Mixed Voronoi vertex areas (for star0, star0-inv and mass; circumcentric otherwise).
    Mixed,
    /// The power dual of vertex weights.
    Weighted(Vec<f64>),
    /// The intrinsic Delaunay triangulation, mollified by ε if given.
    IntrinsicDelaunay(Option<f64>),
    /// Hodge-optimised weights.
    Hot,
}

impl DualChoice {
    /// The choice called `name`.
    pub fn parse(name: &str, weights: Option<Vec<f64>>, mollify: Option<f64>) -> Res<Self> {
        if weights.is_some() != (name == "weighted") {
            return Err("dual=\"weighted\" and weights=... go together".into());
        }
        if mollify.is_some() && name != "intrinsic-delaunay" {
            return Err("mollify applies to dual=\"intrinsic-delaunay\" only".into());
        }
        Ok(match name {
            "circumcentric" => DualChoice::Circumcentric,
            "barycentric" => DualChoice::Barycentric,
            "mixed" => DualChoice::Mixed,
            "weighted" => DualChoice::Weighted(weights.unwrap_or_default()),
            "intrinsic-delaunay" => DualChoice::IntrinsicDelaunay(mollify),
            "hot" => DualChoice::Hot,
            other => {
                return Err(format!(
                    "unknown dual {other:?}: circumcentric, barycentric, mixed, weighted, \
                     intrinsic-delaunay or hot"
                )
                .into());
            }
        })
    }
}

/// A calculus on any of the complexes the bindings make.
pub enum AnyCalculus {
    /// A surface mesh (polygons, manifold or not).
    Surface(Calculus<Embedded<PolygonComplex>, Dim2>),
    /// A tetrahedral mesh.
    Tetrahedral(Calculus<Embedded<SimplicialComplex>, Dim3>),
    /// The intrinsic Delaunay triangulation of a surface.
    Intrinsic(Calculus<IntrinsicTriangulation, Dim2>),
    /// A pixel set.
    Pixels(Calculus<CubicalComplex, Dim2>),
    /// A voxel set.
    Voxels(Calculus<CubicalComplex, Dim3>),
}

/// Runs `$body` with `$c` bound to the calculus inside an [`AnyCalculus`].
macro_rules! each {
    ($any:expr, $c:ident => $body:expr) => {
        match $any {
            AnyCalculus::Surface($c) => $body,
            AnyCalculus::Tetrahedral($c) => $body,
            AnyCalculus::Intrinsic($c) => $body,
            AnyCalculus::Pixels($c) => $body,
            AnyCalculus::Voxels($c) => $body,
        }
    };
}

/// What building a calculus reports beyond the calculus (the HOT optimisation, the flips).
type Extra = Vec<(&'static str, f64)>;

/// The calculus of `g` with the dual `choice`; for the mixed dual also the mixed-Voronoi
/// calculus that provides star0, star0-inv and mass.
fn build<G: Geometry + Clone, N: Dimension>(
    g: G,
    choice: &DualChoice,
) -> Res<(Calculus<G, N>, Option<Calculus<G, N>>, Extra)> {
    Ok(match choice {
        DualChoice::Circumcentric => (Calculus::with_dual(g, Circumcentric)?, None, vec![]),
        DualChoice::Barycentric => (Calculus::with_dual(g, Barycentric)?, None, vec![]),
        DualChoice::Mixed => {
            let mixed = Calculus::with_dual(g.clone(), MixedVoronoi)?;
            (Calculus::with_dual(g, Circumcentric)?, Some(mixed), vec![])
        }
        DualChoice::Weighted(w) => {
            if w.len() != g.num_cells(0) {
                return Err(format!("{} weights for {} vertices", w.len(), g.num_cells(0)).into());
            }
            (
                Calculus::with_dual(g, Weighted::new(w.clone())?)?,
                None,
                vec![],
            )
        }
        DualChoice::IntrinsicDelaunay(_) => {
            return Err("dual=\"intrinsic-delaunay\" needs a triangle surface mesh".into());
        }
        DualChoice::Hot => {
            if g.dim() != 2 || g.cell_shape() != stokes_complex::CellShape::Simplex {
                return Err("dual=\"hot\" needs a triangle surface mesh".into());
            }
            let r = optimise_weights(&g, &HotOptions::default())?;
            let extra = vec![
                ("negative_star1_before", r.negative_before as f64),
                ("negative_star1_after", r.negative_after as f64),
                ("min_star1_before", r.min_star1[0]),
                ("min_star1_after", r.min_star1[1]),
                ("iterations", r.iterations as f64),
                ("converged", f64::from(u8::from(r.converged))),
                (
                    "circumcircle_bound",
                    f64::from(u8::from(r.circumcircle_bound)),
                ),
            ];
            (Calculus::with_dual(g, r.dual())?, None, extra)
        }
    })
}

/// A calculus on a mesh or a volume, with the dual structure chosen by name.
#[pyclass(frozen, module = "stokes._stokes")]
pub struct CalculusHandle {
    main: AnyCalculus,
    /// For the mixed dual: the calculus providing star0, star0-inv and mass.
    mixed: Option<AnyCalculus>,
    dual: String,
    extra: Extra,
}

fn wrap<G: Geometry + Clone, N: Dimension>(
    g: G,
    choice: &DualChoice,
    make: fn(Calculus<G, N>) -> AnyCalculus,
) -> Res<(AnyCalculus, Option<AnyCalculus>, Extra)> {
    let (c, m, e) = build::<G, N>(g, choice)?;
    Ok((make(c), m.map(make), e))
}

fn intrinsic(mesh: &MeshHandle, mollify: Option<f64>) -> Res<(AnyCalculus, Extra)> {
    if mesh.is_tetrahedral() {
        return Err("dual=\"intrinsic-delaunay\" needs a triangle surface mesh".into());
    }
    let embedded = mesh.data.to_surface()?;
    let mut idt = IntrinsicTriangulation::from_embedded(&embedded)?;
    let delta = match mollify {
        Some(eps) => idt.mollify(eps)?,
        None => 0.0,
    };
    let flips = idt.flip_to_delaunay()?;
    let calc = Calculus::<_, Dim2>::new(idt)?;
    Ok((
        AnyCalculus::Intrinsic(calc),
        vec![("flips", flips as f64), ("mollify_delta", delta)],
    ))
}

/// A named operator as (shape, rows, cols, values, row cells, column cells).
type Triplets = (
    (usize, usize),
    Vec<i64>,
    Vec<i64>,
    Vec<f64>,
    CellIndex,
    CellIndex,
);

fn triplets(op: NamedOperator) -> Triplets {
    let t = op.matrix.triplets();
    let rows = t.iter().map(|x| x.0 as i64).collect();
    let cols = t.iter().map(|x| x.1 as i64).collect();
    let vals = t.iter().map(|x| x.2).collect();
    (
        (op.matrix.nrows(), op.matrix.ncols()),
        rows,
        cols,
        vals,
        op.rows,
        op.cols,
    )
}

impl CalculusHandle {
    fn named(&self, name: &str, form: Option<&[f64]>) -> Res<NamedOperator> {
        let is_form_op = FORM_OPERATOR_NAMES.iter().any(|(n, _)| *n == name);
        if matches!(self.main, AnyCalculus::Intrinsic(_)) && !VERTEX_OPERATORS.contains(&name) {
            return Err(format!(
                "dual=\"intrinsic-delaunay\" provides only the vertex-indexed operators ({}), \
                 not {name}: the intrinsic edges and triangles are not the input's",
                VERTEX_OPERATORS.join(", ")
            )
            .into());
        }
        let calc = match &self.mixed {
            Some(m) if MIXED_OPERATORS.contains(&name) => m,
            _ => &self.main,
        };
        let edges = self.num_cells_of(1);
        Ok(match (form, is_form_op) {
            (Some(beta), true) => {
                if beta.len() != edges {
                    return Err(
                        format!("{name}: {} form values for {edges} edges", beta.len()).into(),
                    );
                }
                each!(calc, c => c.operator_by_name_with_form(name, beta)?)
            }
            (None, true) => {
                return Err(format!("{name} is α ↦ α ∧ β: give β with form=...").into());
            }
            (Some(_), false) => {
                return Err(format!("form=... applies to wedge01 and wedge11, not {name}").into());
            }
            (None, false) => each!(calc, c => c.operator_by_name(name)?),
        })
    }

    fn cells_dim(&self) -> usize {
        each!(&self.main, c => c.geometry().dim())
    }

    fn num_cells_of(&self, k: usize) -> usize {
        each!(&self.main, c => c.num_cells(k))
    }

    fn complex(&self) -> &dyn CellComplex {
        each!(&self.main, c => c.geometry() as &dyn CellComplex)
    }
}

fn cell_index<'py>(py: Python<'py>, c: CellIndex) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("degree", c.degree)?;
    d.set_item("dual", c.dual)?;
    Ok(d)
}

#[pymethods]
impl CalculusHandle {
    /// The calculus on a mesh (`MeshHandle`) or a volume (`VolumeHandle`).
    #[new]
    #[pyo3(signature = (complex, dual, weights=None, mollify=None))]
    fn new(
        py: Python<'_>,
        complex: &Bound<'_, PyAny>,
        dual: String,
        weights: Option<Vec<f64>>,
        mollify: Option<f64>,
    ) -> PyResult<Self> {
        let choice = DualChoice::parse(&dual, weights, mollify).map_err(stokes_error)?;
        let (main, mixed, extra) = if let DualChoice::IntrinsicDelaunay(eps) = choice {
            let mesh = complex.cast::<MeshHandle>().map_err(|_| {
                stokes_error("dual=\"intrinsic-delaunay\" needs a triangle surface mesh")
            })?;
            let data = std::sync::Arc::clone(&mesh.get().data);
            detached(py, move || {
                let (c, e) = intrinsic(&MeshHandle { data }, eps)?;
                Ok((c, None, e))
            })?
        } else {
            let c = complex_of(py, complex)?;
            detached(py, || match c {
                Complex::Surface(g) => wrap::<_, Dim2>(g, &choice, AnyCalculus::Surface),
                Complex::Tetrahedral(g) => wrap::<_, Dim3>(g, &choice, AnyCalculus::Tetrahedral),
                Complex::Pixels(g) => wrap::<_, Dim2>(g, &choice, AnyCalculus::Pixels),
                Complex::Voxels(g) => wrap::<_, Dim3>(g, &choice, AnyCalculus::Voxels),
            })?
        };
        Ok(CalculusHandle {
            main,
            mixed,
            dual,
            extra,
        })
    }

    /// The named operator as `(shape, rows, cols, values, row_cells, col_cells)`.
    #[pyo3(signature = (name, form=None))]
    fn operator<'py>(
        &self,
        py: Python<'py>,
        name: &str,
        form: Option<Vec<f64>>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let ((m, n), r, c, v, rc, cc) =
            detached(py, || Ok(triplets(self.named(name, form.as_deref())?)))?;
        let out = (
            (m, n),
            vector(py, r),
            vector(py, c),
            vector(py, v),
            cell_index(py, rc)?,
            cell_index(py, cc)?,
        );
        out.into_pyobject(py).map(|t| t.into_any())
    }

    /// The k-cells as their vertex indices, in their orientation: `(num_cells, size)` if all
    /// have one size, else a list of arrays.
    fn cells<'py>(&self, py: Python<'py>, k: i64) -> PyResult<Bound<'py, PyAny>> {
        let dim = self.cells_dim();
        let k = usize::try_from(k)
            .ok()
            .filter(|&k| k <= dim)
            .ok_or_else(|| stokes_error(format!("cells({k}): the degree must be in 0..={dim}")))?;
        if k > 0 && matches!(self.main, AnyCalculus::Intrinsic(_)) {
            return Err(stokes_error(
                "dual=\"intrinsic-delaunay\": only the vertices are the input's (cells(0))",
            ));
        }
        let c = self.complex();
        let all: Vec<Vec<u32>> = (0..c.num_cells(k)).map(|i| c.cell_vertices(k, i)).collect();
        let width = all.first().map_or(k + 1, Vec::len);
        if all.iter().all(|v| v.len() == width) {
            let flat = all.iter().flatten().map(|&v| v as i64).collect();
            return Ok(matrix(py, flat, all.len(), width)?.into_any());
        }
        let list: Vec<Bound<'py, PyArray1<i64>>> = all
            .iter()
            .map(|v| vector(py, v.iter().map(|&x| x as i64).collect()))
            .collect();
        list.into_pyobject(py).map(|l| l.into_any())
    }

    /// The number of k-cells.
    fn num_cells(&self, k: usize) -> usize {
        if k > self.cells_dim() {
            0
        } else {
            self.num_cells_of(k)
        }
    }

    /// The dimension n of the complex.
    #[getter]
    fn dim(&self) -> usize {
        self.cells_dim()
    }

    /// The dual's name, as given.
    #[getter]
    fn dual(&self) -> &str {
        &self.dual
    }

    /// What building the dual reported (HOT: negative ⋆₁ counts, iterations, …;
    /// intrinsic Delaunay: flips, mollification).
    fn report<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        for (k, v) in &self.extra {
            let flag = matches!(*k, "converged" | "circumcircle_bound");
            let count = matches!(
                *k,
                "negative_star1_before" | "negative_star1_after" | "iterations" | "flips"
            );
            if flag {
                d.set_item(k, *v != 0.0)?;
            } else if count {
                d.set_item(k, *v as u64)?;
            } else {
                d.set_item(k, *v)?;
            }
        }
        Ok(d)
    }
}

/// The operator names and descriptions of `stokes operator --list`.
pub fn operator_names() -> Vec<(&'static str, &'static str)> {
    OPERATOR_NAMES
        .iter()
        .chain(FORM_OPERATOR_NAMES)
        .copied()
        .collect()
}
