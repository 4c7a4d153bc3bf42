//! `stokes.info`: the keys of `stokes info --json`, from [`stokes_complex::report`].

use crate::error::{Res, detached, stokes_error};
use crate::mesh::MeshHandle;
use crate::volume::VolumeHandle;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use stokes_complex::report::{Summary, summarize};
use stokes_complex::{Adjacency, DigitalSurface};

fn summary_dict<'py>(py: Python<'py>, s: &Summary) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("dimension", s.dimension)?;
    d.set_item("cells", s.cells.clone())?;
    d.set_item("euler_characteristic", s.euler_characteristic)?;
    d.set_item("orientable", s.orientable)?;
    d.set_item("consistently_oriented", s.consistently_oriented)?;
    d.set_item("components", s.components)?;
    match &s.boundary_loop_lengths {
        Some(l) => {
            d.set_item("boundary_loops", l.len())?;
            d.set_item("boundary_loop_lengths", l.clone())?;
        }
        None => d.set_item("boundary_loops", py.None())?,
    }
    d.set_item("boundary_facets", s.boundary_facets)?;
    Ok(d)
}

/// What a volume is: its summary, its (6,18) digital surface, its lattice defects.
struct VolumeFacts {
    solid: Summary,
    surface: Option<Summary>,
    problems: Vec<String>,
    manifold: bool,
}

fn volume_facts(v: &VolumeHandle) -> Res<VolumeFacts> {
    let solid = summarize(&v.complex()?);
    if v.shape.len() == 2 {
        return Ok(VolumeFacts {
            solid,
            surface: None,
            problems: vec![],
            manifold: true,
        });
    }
    let bin = v.binary()?;
    let surf = DigitalSurface::new(&bin, 1.0, Adjacency::Object6)?;
    let defects = bin.manifold_defects();
    let mut problems = Vec::new();
    stokes_complex::report::list(
        &mut problems,
        &defects,
        "non-manifold lattice edges and vertices",
    );
    Ok(VolumeFacts {
        solid,
        surface: Some(summarize(&surf)),
        manifold: defects.is_empty(),
        problems,
    })
}

/// The report of `stokes info --json` for a mesh or a volume.
#[pyfunction]
pub fn info<'py>(py: Python<'py>, complex: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyDict>> {
    if let Ok(mesh) = complex.cast::<MeshHandle>() {
        let data = std::sync::Arc::clone(&mesh.get().data);
        let r = detached(py, move || Ok(stokes_complex::report::mesh_report(&data)?))?;
        let d = summary_dict(py, &r.summary)?;
        d.set_item("kind", r.kind)?;
        if let Some(n) = r.faces_set_aside {
            d.set_item("faces_set_aside", n)?;
        }
        d.set_item("manifold", r.manifold)?;
        d.set_item("unreferenced_vertices", r.unreferenced_vertices)?;
        d.set_item("problems", r.problems)?;
        return Ok(d);
    }
    if let Ok(vol) = complex.cast::<VolumeHandle>() {
        let v = vol.get();
        let f = detached(py, || volume_facts(v))?;
        let d = summary_dict(py, &f.solid)?;
        d.set_item(
            "kind",
            if v.shape.len() == 2 {
                "pixel set"
            } else {
                "voxel set"
            },
        )?;
        d.set_item("size", v.size())?;
        d.set_item("voxels", v.mask.iter().filter(|&&b| b).count())?;
        if let Some(s) = &f.surface {
            let sd = summary_dict(py, s)?;
            sd.set_item("kind", "digital surface (6,18)")?;
            sd.set_item("manifold", true)?;
            d.set_item("surface", sd)?;
        }
        d.set_item("manifold", f.manifold)?;
        d.set_item("problems", f.problems)?;
        return Ok(d);
    }
    Err(stokes_error(
        "info takes a stokes.Mesh or a stokes.volume(...)",
    ))
}
