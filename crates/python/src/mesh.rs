//! Meshes: read from a file or made of numpy arrays, in file order.

use crate::arrays::{flatten3, matrix, vector, vertex_index};
use crate::error::{Res, detached, stokes_error};
use numpy::{PyArray1, PyArray2, PyReadonlyArray2};
use pyo3::prelude::*;
use std::path::PathBuf;
use std::sync::Arc;
use stokes_complex::FaceList;
use stokes_complex::io::MeshData;

/// A surface (triangles or polygons) or tetrahedral mesh, exactly as read (vertices and
/// cells in file order; nothing merged, dropped or reoriented).
#[pyclass(frozen, module = "stokes._stokes")]
pub struct MeshHandle {
    /// The mesh.
    pub data: Arc<MeshData>,
}

impl MeshHandle {
    /// Wraps a mesh.
    pub fn new(data: MeshData) -> Self {
        MeshHandle {
            data: Arc::new(data),
        }
    }

    /// Whether the cells are tetrahedra.
    pub fn is_tetrahedral(&self) -> bool {
        !self.data.tets.is_empty()
    }
}

/// The cells of a `(m, k)` index array, checked to be vertex indices.
fn cells(f: &PyReadonlyArray2<'_, i64>, what: &str) -> Res<Vec<Vec<u32>>> {
    let a = f.as_array();
    a.outer_iter()
        .enumerate()
        .map(|(c, row)| {
            row.iter()
                .enumerate()
                .map(|(k, &v)| vertex_index(what, c, k, v))
                .collect()
        })
        .collect()
}

#[pymethods]
impl MeshHandle {
    /// Reads a mesh file (OBJ, PLY, OFF, MEDIT .mesh; the format from the extension).
    #[staticmethod]
    fn read(py: Python<'_>, path: PathBuf) -> PyResult<Self> {
        detached(py, move || Ok(stokes_complex::io::read_mesh(&path)?)).map(MeshHandle::new)
    }

    /// A mesh of `(n, 3)` float64 vertices and `(m, k)` int64 cells; `kind` is
    /// "triangles", "polygons" or "tetrahedra".
    #[staticmethod]
    fn from_arrays(
        vertices: PyReadonlyArray2<'_, f64>,
        cells_: PyReadonlyArray2<'_, i64>,
        kind: &str,
    ) -> PyResult<Self> {
        let v = vertices.as_array();
        if v.ncols() != 3 {
            return Err(stokes_error(format!(
                "vertices must have shape (n, 3), got (n, {})",
                v.ncols()
            )));
        }
        let positions: Vec<[f64; 3]> = v.outer_iter().map(|r| [r[0], r[1], r[2]]).collect();
        let width = cells_.as_array().ncols();
        let data = match kind {
            "tetrahedra" => {
                if width != 4 {
                    return Err(stokes_error(format!(
                        "tetrahedra must have shape (m, 4), got (m, {width})"
                    )));
                }
                let tets = cells(&cells_, "tetrahedron").map_err(stokes_error)?;
                let mut m = MeshData::new(positions, FaceList::new());
                m.tets = tets.iter().map(|t| [t[0], t[1], t[2], t[3]]).collect();
                m
            }
            "triangles" | "polygons" => {
                if kind == "triangles" && width != 3 {
                    return Err(stokes_error(format!(
                        "triangles must have shape (m, 3), got (m, {width})"
                    )));
                }
                let faces = cells(&cells_, "face").map_err(stokes_error)?;
                MeshData::new(positions, FaceList::from_polygons(&faces))
            }
            other => {
                return Err(stokes_error(format!(
                    "unknown mesh kind {other:?}: triangles, polygons or tetrahedra"
                )));
            }
        };
        data.validate().map_err(stokes_error)?;
        Ok(MeshHandle::new(data))
    }

    /// The `(n, 3)` float64 vertex positions.
    fn vertices<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let p = &self.data.positions;
        matrix(py, flatten3(p), p.len(), 3)
    }

    /// The `(m, k)` int64 cells: tetrahedra if there are any, else the faces (all of one size).
    fn cells<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<i64>>> {
        if self.is_tetrahedral() {
            let t = &self.data.tets;
            let flat = t.iter().flatten().map(|&v| v as i64).collect();
            return matrix(py, flat, t.len(), 4);
        }
        let f = &self.data.faces;
        let k = f.iter().next().map_or(3, <[u32]>::len);
        if let Some(bad) = f.iter().position(|face| face.len() != k) {
            return Err(stokes_error(format!(
                "the faces have different sizes (face 0 has {k} vertices, face {bad} has {}): \
                 use mesh.polygons",
                f.face(bad).len()
            )));
        }
        let flat = f.indices().iter().map(|&v| v as i64).collect();
        matrix(py, flat, f.len(), k)
    }

    /// The faces as a list of int64 arrays (any sizes).
    fn polygons<'py>(&self, py: Python<'py>) -> Vec<Bound<'py, PyArray1<i64>>> {
        self.data
            .faces
            .iter()
            .map(|f| vector(py, f.iter().map(|&v| v as i64).collect()))
            .collect()
    }

    /// Whether the cells are tetrahedra.
    #[getter]
    fn tetrahedral(&self) -> bool {
        self.is_tetrahedral()
    }

    /// The number of vertices.
    #[getter]
    fn num_vertices(&self) -> usize {
        self.data.positions.len()
    }

    /// The number of faces, or of tetrahedra in a tetrahedral mesh.
    #[getter]
    fn num_cells(&self) -> usize {
        if self.is_tetrahedral() {
            self.data.tets.len()
        } else {
            self.data.faces.len()
        }
    }

    /// Writes the mesh (the format from the extension), atomically.
    fn write(&self, py: Python<'_>, path: PathBuf) -> PyResult<()> {
        let data = Arc::clone(&self.data);
        detached(py, move || {
            data.validate()?;
            Ok(stokes_complex::io::write_mesh(&path, &data)?)
        })
    }

    /// The same faces with new `(n, 3)` positions.
    fn with_vertices(&self, vertices: PyReadonlyArray2<'_, f64>) -> PyResult<Self> {
        let v = vertices.as_array();
        if v.ncols() != 3 || v.nrows() != self.data.positions.len() {
            return Err(stokes_error(format!(
                "vertices must have shape ({}, 3), got ({}, {})",
                self.data.positions.len(),
                v.nrows(),
                v.ncols()
            )));
        }
        let mut data = (*self.data).clone();
        data.positions = v.outer_iter().map(|r| [r[0], r[1], r[2]]).collect();
        data.validate().map_err(stokes_error)?;
        Ok(MeshHandle::new(data))
    }
}
