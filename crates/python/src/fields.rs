//! `stokes.ricci_flow` and `stokes.cross_field`, as `stokes ricci` and `stokes crossfield`.

use crate::arrays::{cube, flatten3, matrix, vector};
use crate::error::{Res, detached, stokes_error};
use crate::mesh::MeshHandle;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};
use std::f64::consts::FRAC_PI_2;
use stokes_complex::{CellComplex, EdgeLengths, Embedded, SurfaceMesh};
use stokes_fields::FieldsError;
use stokes_fields::connection::Connection;
use stokes_fields::crossfield::{flat_metric_cross_field, trivial_connection_any_genus};
use stokes_fields::direction::{DirectionField, SmoothestOptions, smoothest_field};
use stokes_fields::index::Singularity;
use stokes_fields::ricci::{
    BoundaryCondition, Cone, RicciOptions, Scheme, ricci_flow as flow, target_curvature,
};

/// The triangle surface of a mesh.
fn surface(mesh: &MeshHandle, what: &str) -> Res<Embedded<SurfaceMesh>> {
    if mesh.is_tetrahedral() {
        return Err(format!("{what} needs a triangle surface mesh, not a tetrahedral one").into());
    }
    Ok(mesh.data.to_surface()?)
}

/// The outcome of a flow: the flat metric, or where it stopped.
enum Flow {
    Converged {
        u: Vec<f64>,
        iterations: usize,
        max_curvature_error: f64,
        energy: f64,
        flips: usize,
        faces: Vec<[u32; 3]>,
        uv: Vec<[f64; 2]>,
    },
    Stopped {
        iterations: usize,
        max_curvature_error: f64,
        tolerance: f64,
        limiting_face: Option<usize>,
    },
}

fn options(
    scheme: &str,
    boundary: &str,
    tolerance: f64,
    max_iterations: usize,
    flips: bool,
) -> Res<RicciOptions> {
    Ok(RicciOptions {
        scheme: match scheme {
            "yamabe" => Scheme::Yamabe,
            "tangential" => Scheme::Tangential,
            "inversive" => Scheme::Inversive,
            other => {
                return Err(
                    format!("unknown scheme {other:?}: yamabe, tangential or inversive").into(),
                );
            }
        },
        boundary: match boundary {
            "fixed" => BoundaryCondition::FixedLengths,
            "geodesic" => BoundaryCondition::GeodesicCurvature,
            other => return Err(format!("unknown boundary {other:?}: fixed or geodesic").into()),
        },
        tolerance,
        max_iterations,
        flips,
        ..Default::default()
    })
}

fn run_flow(mesh: &MeshHandle, cones: &[Cone], options: &RicciOptions) -> Res<Flow> {
    let surface = surface(mesh, "ricci_flow")?;
    let m = surface.complex();
    let closed = (0..m.num_edges()).all(|e| !m.is_boundary_edge(e));
    let geodesic = options.boundary == BoundaryCondition::GeodesicCurvature;
    if cones.is_empty() && (closed || geodesic) {
        let chi = m.euler_characteristic() - m.unreferenced_vertices().len() as i64;
        if chi != 0 {
            return Err(format!(
                "without cones the target is zero curvature, which only a surface with χ = 0 \
                 admits; this one has χ = {chi}: give cones (quarter turns summing to 4χ = {})",
                4 * chi
            )
            .into());
        }
    }
    target_curvature(m, cones, options.boundary)?;
    let lengths = EdgeLengths::from_embedding(&surface)?;
    match flow(m, &lengths, cones, options, |_| {}) {
        Ok(flat) => {
            let layout = flat.layout()?;
            Ok(Flow::Converged {
                u: flat.conformal_factors().to_vec(),
                iterations: flat.iterations(),
                max_curvature_error: flat.max_curvature_error(),
                energy: flat.energy(),
                flips: flat.flips().len(),
                faces: layout.faces().to_vec(),
                uv: layout.uv().to_vec(),
            })
        }
        Err(FieldsError::RicciNoConvergence {
            iterations,
            max_error,
            tolerance,
            limiting_face,
        }) => Ok(Flow::Stopped {
            iterations,
            max_curvature_error: max_error,
            tolerance,
            limiting_face,
        }),
        Err(e) => Err(e.into()),
    }
}

/// Discrete Ricci flow (Newton on the convex conformal energy) to the target curvatures.
#[pyfunction]
#[pyo3(signature = (mesh, cones, angles, scheme, boundary, tolerance, max_iterations, flips))]
#[allow(clippy::too_many_arguments)]
pub fn ricci_flow<'py>(
    py: Python<'py>,
    mesh: PyRef<'py, MeshHandle>,
    cones: Vec<(i64, f64)>,
    angles: Vec<(i64, f64)>,
    scheme: &str,
    boundary: &str,
    tolerance: f64,
    max_iterations: usize,
    flips: bool,
) -> PyResult<Bound<'py, PyDict>> {
    let opts = options(scheme, boundary, tolerance, max_iterations, flips).map_err(stokes_error)?;
    let mut targets = Vec::new();
    for (list, scale) in [(&cones, FRAC_PI_2), (&angles, 1.0)] {
        for &(v, x) in list {
            let v = usize::try_from(v)
                .map_err(|_| stokes_error(format!("cone at vertex {v}: not a vertex index")))?;
            if !x.is_finite() {
                return Err(stokes_error(format!(
                    "cone at vertex {v}: {x} is not finite"
                )));
            }
            targets.push(Cone::radians(v, x * scale));
        }
    }
    let m: &MeshHandle = &mesh;
    let r = detached(py, || run_flow(m, &targets, &opts))?;
    let d = PyDict::new(py);
    match r {
        Flow::Converged {
            u,
            iterations,
            max_curvature_error,
            energy,
            flips,
            faces,
            uv,
        } => {
            d.set_item("converged", true)?;
            d.set_item("u", vector(py, u))?;
            d.set_item("iterations", iterations)?;
            d.set_item("max_curvature_error", max_curvature_error)?;
            d.set_item("energy", energy)?;
            d.set_item("flips", flips)?;
            let nf = faces.len();
            let f = faces.iter().flatten().map(|&v| v as i64).collect();
            d.set_item("layout_faces", matrix(py, f, nf, 3)?)?;
            let uv = uv.iter().flatten().copied().collect();
            d.set_item("uv", cube(py, uv, [nf, 3, 2])?)?;
        }
        Flow::Stopped {
            iterations,
            max_curvature_error,
            tolerance,
            limiting_face,
        } => {
            d.set_item("converged", false)?;
            d.set_item("u", py.None())?;
            d.set_item("iterations", iterations)?;
            d.set_item("max_curvature_error", max_curvature_error)?;
            d.set_item("tolerance", tolerance)?;
            d.set_item("limiting_face", limiting_face)?;
            d.set_item("uv", py.None())?;
        }
    }
    Ok(d)
}

/// A field and what it reports.
struct Field {
    field: DirectionField,
    method: &'static str,
    details: Vec<(&'static str, f64)>,
    vectors: Vec<[f64; 3]>,
    indices: Vec<i32>,
    singular: Vec<Singularity>,
    chi: i64,
}

fn make_field(
    mesh: &MeshHandle,
    singularities: Option<&[Singularity]>,
    method: &str,
    n: u32,
) -> Res<Field> {
    if n == 0 {
        return Err("n must be at least 1".into());
    }
    let surface = surface(mesh, "cross_field")?;
    let conn = Connection::from_embedding(&surface)?;
    let (field, method, details) = match (singularities, method) {
        (None, _) => {
            let s = smoothest_field(
                &conn,
                &SmoothestOptions {
                    n,
                    ..Default::default()
                },
            )?;
            let d = vec![
                ("eigenvalue", s.eigenvalue),
                ("iterations", s.iterations as f64),
                ("residual", s.residual),
            ];
            (s.field, "smoothest", d)
        }
        (Some(sing), "flat-metric") => {
            if n != 4 {
                return Err(format!(
                    "method=\"flat-metric\" builds cross fields (n = 4); use \
                     method=\"trivial-connection\" for n = {n}"
                )
                .into());
            }
            let cf = flat_metric_cross_field(&conn, sing, &Default::default())?;
            let d = vec![
                ("ricci_iterations", cf.ricci_iterations as f64),
                ("curvature_error", cf.curvature_error),
                ("max_misfit", cf.max_misfit),
            ];
            (cf.field, "flat-metric", d)
        }
        (Some(sing), "trivial-connection") => {
            let tc = trivial_connection_any_genus(&conn, sing, n)?;
            let max_adj = tc.adjustment.iter().fold(0.0f64, |m, x| m.max(x.abs()));
            (
                tc.field,
                "trivial-connection",
                vec![("max_adjustment", max_adj)],
            )
        }
        (Some(_), other) => {
            return Err(
                format!("unknown method {other:?}: flat-metric or trivial-connection").into(),
            );
        }
    };
    Ok(Field {
        vectors: field.vectors(&conn, surface.positions(), 0)?,
        indices: field.indices(&conn)?,
        singular: field.singularities(&conn)?,
        chi: surface.complex().euler_characteristic(),
        field,
        method,
        details,
    })
}

/// A cross field (n-direction field) on the faces of a triangle mesh.
#[pyfunction]
#[pyo3(signature = (mesh, singularities, method, n))]
pub fn cross_field<'py>(
    py: Python<'py>,
    mesh: PyRef<'py, MeshHandle>,
    singularities: Option<Vec<(i64, i64)>>,
    method: &str,
    n: u32,
) -> PyResult<Bound<'py, PyDict>> {
    let prescribed = match singularities {
        None => None,
        Some(list) => {
            let mut out = Vec::with_capacity(list.len());
            for (v, k) in list {
                let vertex = usize::try_from(v).map_err(|_| {
                    stokes_error(format!("singularity at vertex {v}: not a vertex index"))
                })?;
                let index = i32::try_from(k).map_err(|_| {
                    stokes_error(format!("singularity at vertex {v}: index {k} out of range"))
                })?;
                out.push(Singularity { vertex, index });
            }
            Some(out)
        }
    };
    let m: &MeshHandle = &mesh;
    let f = detached(py, || make_field(m, prescribed.as_deref(), method, n))?;
    let d = PyDict::new(py);
    let nf = f.vectors.len();
    d.set_item("vectors", matrix(py, flatten3(&f.vectors), nf, 3)?)?;
    d.set_item("angles", vector(py, f.field.angles.clone()))?;
    d.set_item(
        "indices",
        vector(py, f.indices.iter().map(|&k| k as i64).collect()),
    )?;
    let list = PyList::empty(py);
    for s in &f.singular {
        let item = PyDict::new(py);
        item.set_item("vertex", s.vertex)?;
        item.set_item("index", s.index)?;
        list.append(item)?;
    }
    d.set_item("singularities", list)?;
    let sum: i64 = f.singular.iter().map(|s| s.index as i64).sum();
    d.set_item("index_sum", sum)?;
    d.set_item("n_chi", n as i64 * f.chi)?;
    d.set_item("n", n)?;
    d.set_item("method", f.method)?;
    let details = PyDict::new(py);
    for (k, v) in f.details {
        details.set_item(k, v)?;
    }
    d.set_item("details", details)?;
    Ok(d)
}
