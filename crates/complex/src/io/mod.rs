//! Readers and writers for meshes (OBJ, PLY, OFF, MEDIT `.mesh`), sparse matrices (Matrix
//! Market, PETSc binary), gray-level volumes (DGtal `.vol`) and plain-text number lists.
//!
//! **Conventions shared by every mesh format.**
//!
//! - A reader returns a [`MeshData`]: vertices in file order (never reordered, unreferenced
//!   vertices kept), polygons with 0-based vertex indices in file order, and whatever colours
//!   and named scalars the format carries. Coordinates are `f64`, parsed exactly
//!   (`str::parse::<f64>` for text, bit-exact conversion for binary).
//! - Every reader checks the whole input and returns an [`IoError`]; none panics, none loops on
//!   a declared count without consuming input, none reserves memory from a declared count
//!   before checking it against the bytes that remain. Every reader ends with
//!   [`MeshData::validate`], so vertex indices are in range and coordinates are finite.
//! - Text writers print `f64` with Rust's shortest round-trip formatting (`{:?}`), so reading
//!   a written file gives back the same bits. Binary PLY stores `f64` as is.
//! - Writers call [`MeshData::validate`] first and refuse a mesh that fails it.
//! - Errors of a writer given a bare [`Write`] carry an empty path; [`write_mesh`] and the
//!   other path-based functions fill in the path.
//!
//! | module | format | reads | writes |
//! |---|---|---|---|
//! | [`obj`] | Wavefront OBJ | `v` (with optional colours), `f` | positions, faces, vertex colours |
//! | [`ply`] | PLY ascii, binary little- and big-endian | vertex, face, any properties | ascii and binary little-endian, colours, attributes |
//! | [`off`] | OFF, COFF, NOFF, … | vertices, faces, colours | positions, faces, colours |
//! | [`medit`] | MEDIT `.mesh` ascii | vertices, triangles, quads, tetrahedra, refs | the same |
//! | [`edge_list`] | graph edge lists | `i j [length]` per line | — |
//! | [`mtx`] | Matrix Market coordinate | real, integer, pattern; general, symmetric, skew | real and integer |
//! | [`petsc`] | PETSc binary (`MatView`/`MatLoad`) | real AIJ, 32-bit indices | the same |
//! | [`vol`] | DGtal `.vol` | 8-bit volumes | 8-bit volumes |
//! | [`numbers`] | plain-text numbers | per-cell values, face masks, `VERTEX:VALUE` and number lists | — |
//!
//! ```
//! use stokes_complex::io::{self, MeshData, PlyFormat};
//! use stokes_complex::FaceList;
//!
//! let tri = MeshData::new(
//!     vec![[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.1, 0.0]],
//!     FaceList::from_triangles(&[[0, 1, 2]]),
//! );
//! let mut bytes = Vec::new();
//! io::ply::write(&mut bytes, &tri, PlyFormat::Ascii).unwrap();
//! assert_eq!(io::ply::read(&bytes).unwrap(), tri); // bit-exact
//! assert!(io::obj::read(b"v 0 0 0\nv 1 0 0\nf 1 2 3\n").is_err()); // index out of range
//! ```

use crate::{
    ComplexError, Embedded, Embedding, FaceList, SimplicialComplex, SurfaceMesh, check_finite,
};
use std::io::Write;
use std::path::{Path, PathBuf};

pub mod edge_list;
pub mod medit;
pub mod mtx;
pub mod numbers;
pub mod obj;
pub mod off;
pub mod petsc;
pub mod ply;
mod text;
pub mod vol;

pub use mtx::Symmetry;
pub use ply::PlyFormat;
pub use vol::GrayVolume;

/// What went wrong reading or writing a file.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum IoError {
    /// The operating system refused to read or write a file. `path` is empty when the error
    /// came from a writer given a bare [`Write`] rather than a path.
    #[error("cannot read/write {}: {source}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// The underlying error.
        source: std::io::Error,
    },
    /// The content does not follow the format.
    #[error("{format}: {}{message}", line_prefix(*line))]
    Parse {
        /// The format being read (`"OBJ"`, `"PLY"`, …).
        format: &'static str,
        /// The 1-based line of the offending token; 0 inside a binary section, where the
        /// message gives the byte offset instead.
        line: usize,
        /// What is wrong.
        message: String,
    },
    /// The file ends before the content its header or counts declare.
    #[error("{format}: truncated file: {message}")]
    Truncated {
        /// The format being read.
        format: &'static str,
        /// What was missing.
        message: String,
    },
    /// The file name's extension names no supported format.
    #[error("unsupported format: {0}")]
    UnsupportedFormat(String),
    /// A valid file, or a value to write, that uses something this implementation does not
    /// handle (a PLY property type it does not know, a compressed volume, a pentagon for
    /// MEDIT, …).
    #[error("{format}: unsupported: {message}")]
    Unsupported {
        /// The format.
        format: &'static str,
        /// What is not supported.
        message: String,
    },
    /// The content is well-formed but does not describe a valid mesh (an index out of range,
    /// a non-finite coordinate, …), or it does not make the complex asked for.
    #[error(transparent)]
    Complex(#[from] ComplexError),
}

fn line_prefix(line: usize) -> String {
    if line == 0 {
        String::new()
    } else {
        format!("line {line}: ")
    }
}

/// Wraps an error of a bare writer (no path known).
pub(crate) fn write_err(source: std::io::Error) -> IoError {
    IoError::Io {
        path: PathBuf::new(),
        source,
    }
}

/// A named scalar per vertex (or per face, per tetrahedron), such as a PLY property
/// `quality` or the MEDIT reference numbers `ref`.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Attribute {
    /// The name (a PLY property name; `"ref"` for MEDIT references).
    pub name: String,
    /// One value per element, in element order.
    pub values: Vec<f64>,
}

impl Attribute {
    /// An attribute with the given name and values.
    pub fn new(name: impl Into<String>, values: Vec<f64>) -> Self {
        Attribute {
            name: name.into(),
            values,
        }
    }
}

/// A mesh as stored in a file: what the readers return and the writers take.
///
/// Vertices and faces are in file order, always: a reader never reorders them and never drops
/// an unreferenced vertex (use [`drop_unreferenced_vertices`](Self::drop_unreferenced_vertices)
/// for that). Indices are 0-based. A format that cannot hold some field ignores it when
/// writing (documented per format).
///
/// Build one with [`MeshData::new`] or from a complex with [`MeshData::from_surface`]; note
/// that `MeshData::default()` holds `FaceList::default()`, which compares unequal to
/// `FaceList::new()` although both are empty.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct MeshData {
    /// Vertex positions, in file order.
    pub positions: Vec<[f64; 3]>,
    /// Polygons (vertex loops, 0-based), in file order.
    pub faces: FaceList,
    /// Tetrahedra (MEDIT `Tetrahedra`, 0-based); empty for the surface formats.
    pub tets: Vec<[u32; 4]>,
    /// One RGB colour per vertex, when the file has them for every vertex.
    pub vertex_colors: Option<Vec<[u8; 3]>>,
    /// One RGB colour per face, when the file has them for every face.
    pub face_colors: Option<Vec<[u8; 3]>>,
    /// Named scalars per vertex (PLY properties other than x, y, z and the colours; MEDIT
    /// `ref`).
    pub vertex_attributes: Vec<Attribute>,
    /// Named scalars per face (PLY face properties other than the indices and colours;
    /// MEDIT `ref`).
    pub face_attributes: Vec<Attribute>,
    /// Named scalars per tetrahedron (MEDIT `ref`).
    pub tet_attributes: Vec<Attribute>,
}

impl MeshData {
    /// A mesh with the given positions and faces and nothing else.
    pub fn new(positions: Vec<[f64; 3]>, faces: FaceList) -> Self {
        MeshData {
            positions,
            faces,
            ..MeshData::empty()
        }
    }

    /// No vertices, no faces (with `FaceList::new()`, as the readers produce).
    fn empty() -> Self {
        MeshData {
            faces: FaceList::new(),
            ..MeshData::default()
        }
    }

    /// The values of the vertex attribute called `name`.
    pub fn vertex_attribute(&self, name: &str) -> Option<&[f64]> {
        find_attribute(&self.vertex_attributes, name)
    }

    /// The values of the face attribute called `name`.
    pub fn face_attribute(&self, name: &str) -> Option<&[f64]> {
        find_attribute(&self.face_attributes, name)
    }

    /// The values of the tetrahedron attribute called `name`.
    pub fn tet_attribute(&self, name: &str) -> Option<&[f64]> {
        find_attribute(&self.tet_attributes, name)
    }

    /// Checks that the mesh is consistent.
    ///
    /// In this order: at least one vertex; colour and attribute arrays of the right lengths;
    /// finite coordinates; faces of at least 3 vertices; face and tetrahedron indices in range.
    ///
    /// # Errors
    /// [`ComplexError::Empty`] without vertices; [`ComplexError::LengthMismatch`] for a
    /// colour or attribute array of the wrong length; [`ComplexError::NonFiniteCoordinate`]
    /// naming the first vertex with a NaN or infinite coordinate;
    /// [`ComplexError::BadCellSize`] for a face of fewer than 3 vertices;
    /// [`ComplexError::IndexOutOfRange`] naming the face (or, for a tetrahedron, the
    /// tetrahedron) and the index; all wrapped in [`IoError::Complex`].
    pub fn validate(&self) -> Result<(), IoError> {
        let nv = self.positions.len();
        if nv == 0 {
            return Err(ComplexError::Empty.into());
        }
        let nf = self.faces.len();
        let nt = self.tets.len();
        let check = |what: &'static str, expected: usize, got: usize| {
            if expected == got {
                Ok(())
            } else {
                Err(ComplexError::LengthMismatch {
                    what,
                    expected,
                    got,
                })
            }
        };
        if let Some(c) = &self.vertex_colors {
            check("vertex colours", nv, c.len())?;
        }
        if let Some(c) = &self.face_colors {
            check("face colours", nf, c.len())?;
        }
        for a in &self.vertex_attributes {
            check("vertex attribute values", nv, a.values.len())?;
        }
        for a in &self.face_attributes {
            check("face attribute values", nf, a.values.len())?;
        }
        for a in &self.tet_attributes {
            check("tetrahedron attribute values", nt, a.values.len())?;
        }
        check_finite(&self.positions)?;
        for (f, face) in self.faces.iter().enumerate() {
            if face.len() < 3 {
                return Err(ComplexError::BadCellSize {
                    cell: f,
                    len: face.len(),
                    expected: "a face needs at least 3 vertices",
                }
                .into());
            }
            check_indices(f, face, nv)?;
        }
        for (t, tet) in self.tets.iter().enumerate() {
            check_indices(t, tet, nv)?;
        }
        Ok(())
    }

    /// The vertices that no face and no tetrahedron uses, in increasing order.
    pub fn unreferenced_vertices(&self) -> Vec<u32> {
        let used = self.used();
        (0..self.positions.len() as u32)
            .filter(|&v| !used[v as usize])
            .collect()
    }

    fn used(&self) -> Vec<bool> {
        let nv = self.positions.len();
        let mut used = vec![false; nv];
        for &v in self
            .faces
            .indices()
            .iter()
            .chain(self.tets.iter().flatten())
        {
            if let Some(u) = used.get_mut(v as usize) {
                *u = true;
            }
        }
        used
    }

    /// Removes the vertices that no face and no tetrahedron uses, renumbering the others in
    /// their order, and returns the old index of every kept vertex (so `result[new] = old`).
    ///
    /// Faces, tetrahedra, vertex colours and vertex attributes follow. An index that is out of
    /// range stays out of range (shifted down by the number of removed vertices).
    pub fn drop_unreferenced_vertices(&mut self) -> Vec<u32> {
        let nv = self.positions.len();
        let used = self.used();
        let kept: Vec<u32> = (0..nv as u32).filter(|&v| used[v as usize]).collect();
        if kept.len() == nv {
            return kept;
        }
        let mut new_index = vec![u32::MAX; nv];
        for (new, &old) in kept.iter().enumerate() {
            new_index[old as usize] = new as u32;
        }
        let removed = (nv - kept.len()) as u32;
        let map = |v: u32| match new_index.get(v as usize) {
            Some(&n) => n,
            None => v - removed,
        };
        let mut faces = FaceList::with_capacity(self.faces.len(), self.faces.indices().len());
        let mut buf = Vec::new();
        for face in self.faces.iter() {
            buf.clear();
            buf.extend(face.iter().map(|&v| map(v)));
            faces.push(&buf);
        }
        self.faces = faces;
        for t in &mut self.tets {
            *t = t.map(map);
        }
        self.positions = kept.iter().map(|&o| self.positions[o as usize]).collect();
        if let Some(c) = &mut self.vertex_colors {
            if c.len() == nv {
                *c = kept.iter().map(|&o| c[o as usize]).collect();
            }
        }
        for a in &mut self.vertex_attributes {
            if a.values.len() == nv {
                a.values = kept.iter().map(|&o| a.values[o as usize]).collect();
            }
        }
        kept
    }

    /// The polygon surface: [`SurfaceMesh::new`] on all vertices (unreferenced ones included)
    /// and the faces, with the positions attached.
    ///
    /// # Errors
    /// Whatever [`SurfaceMesh::new`] and [`Embedded::new`] refuse (no faces, a non-manifold
    /// edge, inconsistent orientation, a non-finite coordinate, …).
    pub fn to_surface(&self) -> Result<Embedded<SurfaceMesh>, IoError> {
        let s = SurfaceMesh::new(self.positions.len(), &self.faces)?;
        Ok(Embedded::new(s, self.positions.clone())?)
    }

    /// The simplicial complex: from the tetrahedra when there are any (the faces are then
    /// ignored: in a MEDIT file they are boundary triangles, derived again from the
    /// tetrahedra), otherwise from the faces, which must be triangles. All vertices are kept.
    ///
    /// # Errors
    /// [`ComplexError::BadCellSize`] naming the first face that is not a triangle; whatever
    /// [`SimplicialComplex::new`] and [`Embedded::new`] refuse.
    pub fn to_simplicial(&self) -> Result<Embedded<SimplicialComplex>, IoError> {
        let nv = self.positions.len();
        let s = if !self.tets.is_empty() {
            SimplicialComplex::new(nv, self.tets.iter())?
        } else {
            if let Some((f, face)) = self.faces.iter().enumerate().find(|(_, f)| f.len() != 3) {
                return Err(ComplexError::BadCellSize {
                    cell: f,
                    len: face.len(),
                    expected: "a simplicial complex needs triangles (3 vertices)",
                }
                .into());
            }
            SimplicialComplex::new(nv, self.faces.iter())?
        };
        Ok(Embedded::new(s, self.positions.clone())?)
    }

    /// The positions and the 2-cells (as [`cell_vertices`](crate::CellComplex::cell_vertices)`(2, f)`, in cell order)
    /// of any embedded complex: a [`SurfaceMesh`], a `CubicalComplex`, a `DigitalSurface`, …
    /// A complex of dimension below 2 gives vertices only.
    pub fn from_surface<C: Embedding>(c: &C) -> MeshData {
        let positions = (0..c.num_cells(0)).map(|v| c.vertex_position(v)).collect();
        let mut faces = FaceList::new();
        if c.dim() >= 2 {
            for f in 0..c.num_cells(2) {
                faces.push(&c.cell_vertices(2, f));
            }
        }
        MeshData::new(positions, faces)
    }
}

fn find_attribute<'a>(attrs: &'a [Attribute], name: &str) -> Option<&'a [f64]> {
    attrs
        .iter()
        .find(|a| a.name == name)
        .map(|a| a.values.as_slice())
}

fn check_indices(cell: usize, vs: &[u32], n_vertices: usize) -> Result<(), ComplexError> {
    match vs.iter().find(|&&v| v as usize >= n_vertices) {
        Some(&v) => Err(ComplexError::IndexOutOfRange {
            cell,
            vertex: v as u64,
            n_vertices,
        }),
        None => Ok(()),
    }
}

/// Converts a vertex index read from a file (already 0-based) to `u32`, or reports it as out
/// of range for face `cell` (an index that does not fit in 32 bits cannot be valid).
pub(crate) fn index_u32(cell: usize, v: u64, n_vertices: usize) -> Result<u32, IoError> {
    u32::try_from(v).map_err(|_| {
        ComplexError::IndexOutOfRange {
            cell,
            vertex: v,
            n_vertices,
        }
        .into()
    })
}

/// The mesh formats known by extension.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum MeshFormat {
    /// Wavefront `.obj`.
    Obj,
    /// Stanford `.ply`.
    Ply,
    /// Geomview `.off`.
    Off,
    /// MEDIT / INRIA `.mesh` (ascii).
    Medit,
}

impl MeshFormat {
    /// The format named by the extension of `path`: `.obj`, `.ply`, `.off`, `.mesh`, in any
    /// case.
    ///
    /// # Errors
    /// [`IoError::UnsupportedFormat`] naming the extension and listing the supported ones.
    pub fn from_path(path: &Path) -> Result<Self, IoError> {
        let ext = path
            .extension()
            .map(|e| e.to_string_lossy().to_ascii_lowercase());
        match ext.as_deref() {
            Some("obj") => Ok(MeshFormat::Obj),
            Some("ply") => Ok(MeshFormat::Ply),
            Some("off") => Ok(MeshFormat::Off),
            Some("mesh") => Ok(MeshFormat::Medit),
            other => Err(IoError::UnsupportedFormat(format!(
                "{}: {}; supported mesh formats are .obj, .ply, .off and .mesh",
                path.display(),
                match other {
                    Some(e) => format!("unknown extension `.{e}`"),
                    None => "no extension".to_string(),
                }
            ))),
        }
    }

    /// The format a mesh file's content announces, for input without a file name (a pipe):
    /// after leading white space and `#` comment lines, a first word `ply` is PLY; one made of
    /// the OFF header prefixes and `OFF` (`OFF`, `COFF`, `NOFF`, `CNOFF`, `STOFF`, `4OFF`,
    /// `nOFF`, …, possibly with the counts glued on) is OFF; `MeshVersionFormatted` or
    /// `Dimension` (in any case) is MEDIT; anything else is OBJ, the one format without a
    /// header. The reader of the format chosen then checks the whole input (the PLY magic,
    /// for one, must open the file).
    pub fn sniff(bytes: &[u8]) -> Self {
        let mut rest = bytes;
        loop {
            let start = rest
                .iter()
                .position(|b| !b.is_ascii_whitespace())
                .unwrap_or(rest.len());
            rest = &rest[start..];
            if rest.first() == Some(&b'#') {
                let end = rest
                    .iter()
                    .position(|&b| b == b'\n')
                    .map_or(rest.len(), |i| i + 1);
                rest = &rest[end..];
            } else {
                break;
            }
        }
        let end = rest
            .iter()
            .position(|b| b.is_ascii_whitespace())
            .unwrap_or(rest.len());
        let word = &rest[..end];
        let off = word
            .windows(3)
            .position(|w| w == b"OFF")
            .is_some_and(|at| word[..at].iter().all(|b| b"STCN4n".contains(b)));
        if word == b"ply" {
            MeshFormat::Ply
        } else if off {
            MeshFormat::Off
        } else if word.eq_ignore_ascii_case(b"MeshVersionFormatted")
            || word.eq_ignore_ascii_case(b"Dimension")
        {
            MeshFormat::Medit
        } else {
            MeshFormat::Obj
        }
    }

    /// Parses `bytes` in this format.
    ///
    /// # Errors
    /// As the format's `read`.
    pub fn read(self, bytes: &[u8]) -> Result<MeshData, IoError> {
        match self {
            MeshFormat::Obj => obj::read(bytes),
            MeshFormat::Ply => ply::read(bytes),
            MeshFormat::Off => off::read(bytes),
            MeshFormat::Medit => medit::read(bytes),
        }
    }

    /// Writes `mesh` in this format (binary little-endian for PLY).
    ///
    /// # Errors
    /// As the format's `write`.
    pub fn write(self, w: &mut dyn Write, mesh: &MeshData) -> Result<(), IoError> {
        match self {
            MeshFormat::Obj => obj::write(w, mesh),
            MeshFormat::Ply => ply::write(w, mesh, PlyFormat::BinaryLittleEndian),
            MeshFormat::Off => off::write(w, mesh),
            MeshFormat::Medit => medit::write(w, mesh),
        }
    }
}

/// Reads a whole file into memory.
///
/// # Errors
/// [`IoError::Io`] with the path.
pub(crate) fn read_file(path: &Path) -> Result<Vec<u8>, IoError> {
    std::fs::read(path).map_err(|source| IoError::Io {
        path: path.to_path_buf(),
        source,
    })
}

/// Reads a mesh, choosing the format by the extension (`.obj`, `.ply`, `.off`, `.mesh`, in
/// any case). The whole file is read into memory, then parsed.
///
/// # Errors
/// [`IoError::UnsupportedFormat`] for another extension (checked before the file is opened),
/// [`IoError::Io`] naming the path, and the errors of the format's reader.
pub fn read_mesh(path: &Path) -> Result<MeshData, IoError> {
    let format = MeshFormat::from_path(path)?;
    format.read(&read_file(path)?)
}

/// Writes a mesh, choosing the format by the extension as [`read_mesh`] (PLY as binary
/// little-endian), through [`write_atomic`]: the file is replaced whole or left untouched.
///
/// # Errors
/// [`IoError::UnsupportedFormat`], the refusals of the format's writer (checked before any
/// file is created), and [`IoError::Io`] naming the path.
pub fn write_mesh(path: &Path, mesh: &MeshData) -> Result<(), IoError> {
    let format = MeshFormat::from_path(path)?;
    mesh.validate()?;
    write_atomic(path, |w| format.write(w, mesh))
}

static TEMP_COUNTER: std::sync::atomic::AtomicU64 = std::sync::atomic::AtomicU64::new(0);

/// Writes a file atomically: `f` writes into a temporary file in the same directory (named
/// `.{file name}.tmp-{process id}-{counter}`), which is then flushed, synced to disk and
/// renamed over `path`. On any error, `f`'s own included, the temporary file is removed and
/// `path` is left as it was: a file is written whole or not at all.
///
/// The writer given to `f` is buffered.
///
/// # Errors
/// `f`'s error, or [`IoError::Io`] naming `path` (an [`IoError::Io`] of `f` with an empty path
/// gets `path` filled in).
pub fn write_atomic(
    path: &Path,
    f: impl FnOnce(&mut dyn Write) -> Result<(), IoError>,
) -> Result<(), IoError> {
    let io_err = |source| IoError::Io {
        path: path.to_path_buf(),
        source,
    };
    let name = path.file_name().ok_or_else(|| {
        io_err(std::io::Error::new(
            std::io::ErrorKind::InvalidInput,
            "the path names no file",
        ))
    })?;
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d,
        _ => Path::new("."),
    };
    let n = TEMP_COUNTER.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
    let tmp = dir.join(format!(
        ".{}.tmp-{}-{n}",
        name.to_string_lossy(),
        std::process::id()
    ));
    let file = std::fs::OpenOptions::new()
        .write(true)
        .create_new(true)
        .open(&tmp)
        .map_err(io_err)?;
    let result = (|| {
        let mut w = std::io::BufWriter::new(file);
        f(&mut w)?;
        let file = w.into_inner().map_err(|e| io_err(e.into_error()))?;
        file.sync_all().map_err(io_err)?;
        drop(file);
        std::fs::rename(&tmp, path).map_err(io_err)
    })();
    match result {
        Ok(()) => Ok(()),
        Err(e) => {
            let _ = std::fs::remove_file(&tmp);
            Err(match e {
                IoError::Io { path: p, source } if p.as_os_str().is_empty() => io_err(source),
                e => e,
            })
        }
    }
}

#[cfg(test)]
pub(crate) mod testutil {
    //! Shared fixtures and checks for the format tests.

    use super::*;

    /// Awkward coordinates: exact round trips must survive all of them.
    pub(crate) const AWKWARD: [f64; 12] = [
        0.1,
        -0.0,
        1e-300,
        5e-324,
        1e300,
        std::f64::consts::PI,
        1.0 / 3.0,
        -123456789.12345679,
        2.2250738585072014e-308,
        f64::MAX,
        f64::MIN_POSITIVE,
        0.30000000000000004,
    ];

    /// A mesh with triangles and a quad, one unreferenced vertex (index 4), awkward
    /// coordinates.
    pub(crate) fn sample() -> MeshData {
        let mut positions = vec![
            [0.0, 0.0, 0.0],
            [1.0, 0.0, 0.0],
            [1.0, 1.0, 0.0],
            [0.0, 1.0, 0.0],
            [9.0, 9.0, 9.0], // unreferenced
            [0.5, 0.5, 1.0],
        ];
        for (i, p) in positions.iter_mut().enumerate() {
            p[2] += AWKWARD[i];
            p[0] -= AWKWARD[(i + 5) % AWKWARD.len()] * 1e-3;
        }
        positions.push([AWKWARD[9], AWKWARD[10], AWKWARD[11]]);
        let faces = FaceList::from_polygons(&[
            vec![0u32, 1, 5],
            vec![1, 2, 5],
            vec![1, 0, 3, 2],
            vec![6, 2, 3],
        ]);
        MeshData::new(positions, faces)
    }

    /// [`sample`] with colours and attributes.
    pub(crate) fn sample_decorated() -> MeshData {
        let mut m = sample();
        let nv = m.positions.len();
        let nf = m.faces.len();
        m.vertex_colors = Some((0..nv).map(|i| [i as u8 * 40, 255 - i as u8, 7]).collect());
        m.face_colors = Some((0..nf).map(|i| [255, i as u8, 128]).collect());
        m.vertex_attributes = vec![
            Attribute::new("quality", (0..nv).map(|i| AWKWARD[i] * 3.0).collect()),
            Attribute::new("nx", (0..nv).map(|i| -(i as f64) / 7.0).collect()),
        ];
        m.face_attributes = vec![Attribute::new(
            "area",
            (0..nf).map(|i| 0.1 * i as f64).collect(),
        )];
        m
    }

    /// Asserts the positions are the same bits.
    pub(crate) fn assert_positions(a: &MeshData, b: &MeshData) {
        assert_eq!(a.positions.len(), b.positions.len(), "vertex count");
        for (i, (p, q)) in a.positions.iter().zip(&b.positions).enumerate() {
            for k in 0..3 {
                assert_eq!(
                    p[k].to_bits(),
                    q[k].to_bits(),
                    "vertex {i} coordinate {k}: {} vs {}",
                    p[k],
                    q[k]
                );
            }
        }
    }

    /// Asserts the faces are the same polygons in the same order.
    pub(crate) fn assert_faces(a: &MeshData, b: &MeshData) {
        let fa: Vec<&[u32]> = a.faces.iter().collect();
        let fb: Vec<&[u32]> = b.faces.iter().collect();
        assert_eq!(fa, fb, "faces");
    }

    /// Asserts attribute lists are equal bit for bit.
    pub(crate) fn assert_attributes(a: &[Attribute], b: &[Attribute]) {
        assert_eq!(a.len(), b.len(), "attribute count");
        for (x, y) in a.iter().zip(b) {
            assert_eq!(x.name, y.name);
            let bx: Vec<u64> = x.values.iter().map(|v| v.to_bits()).collect();
            let by: Vec<u64> = y.values.iter().map(|v| v.to_bits()).collect();
            assert_eq!(bx, by, "attribute {}", x.name);
        }
    }

    /// Everything bit-exact.
    pub(crate) fn assert_same(a: &MeshData, b: &MeshData) {
        assert_positions(a, b);
        assert_faces(a, b);
        assert_eq!(a.tets, b.tets, "tets");
        assert_eq!(a.vertex_colors, b.vertex_colors, "vertex colours");
        assert_eq!(a.face_colors, b.face_colors, "face colours");
        assert_attributes(&a.vertex_attributes, &b.vertex_attributes);
        assert_attributes(&a.face_attributes, &b.face_attributes);
        assert_attributes(&a.tet_attributes, &b.tet_attributes);
    }

    /// Cuts `bytes` at every position: the reader must never panic, and it must fail unless
    /// only whitespace was cut off (then it must give the same result as the whole file).
    /// With `strict = false` (formats without counts) a cut may also succeed elsewhere.
    pub(crate) fn check_cuts(
        read: fn(&[u8]) -> Result<MeshData, IoError>,
        bytes: &[u8],
        strict: bool,
    ) {
        let full = read(bytes).expect("the uncut file must read");
        for k in 0..bytes.len() {
            let r = read(&bytes[..k]);
            if super::text::all_space(&bytes[k..]) {
                let m = r.unwrap_or_else(|e| panic!("cut at {k} in trailing whitespace: {e}"));
                assert_same(&m, &full);
            } else if strict {
                assert!(
                    r.is_err(),
                    "cut at byte {k} of {} was accepted",
                    bytes.len()
                );
            }
        }
    }

    /// Proptest settings for the fuzz tests: no regression files, a modest number of cases.
    pub(crate) fn fuzz_config(cases: u32) -> proptest::test_runner::Config {
        proptest::test_runner::Config {
            cases,
            failure_persistence: None,
            ..proptest::test_runner::Config::default()
        }
    }

    /// A strategy of byte strings made of tokens from `vocab` joined by random separators:
    /// reaches deeper into a parser than uniformly random bytes.
    pub(crate) fn token_soup(
        vocab: &'static [&'static str],
        max_tokens: usize,
    ) -> impl proptest::strategy::Strategy<Value = Vec<u8>> {
        use proptest::prelude::*;
        proptest::collection::vec((0..vocab.len(), 0..4usize), 0..max_tokens).prop_map(move |v| {
            let mut out = Vec::new();
            for (t, sep) in v {
                out.extend_from_slice(vocab[t].as_bytes());
                out.extend_from_slice([" ", "\n", "\t", "\r\n"][sep].as_bytes());
            }
            out
        })
    }

    /// A strategy of random edits (overwrite, insert, delete) of `base`.
    pub(crate) fn mutations(
        base: Vec<u8>,
        max_edits: usize,
    ) -> impl proptest::strategy::Strategy<Value = Vec<u8>> {
        use proptest::prelude::*;
        proptest::collection::vec((any::<usize>(), any::<u8>(), 0..3u8), 1..max_edits).prop_map(
            move |edits| {
                let mut b = base.clone();
                for (at, byte, op) in edits {
                    let i = if b.is_empty() { 0 } else { at % b.len() };
                    match op {
                        0 if !b.is_empty() => b[i] = byte,
                        1 => b.insert(i, byte),
                        _ if !b.is_empty() => {
                            b.remove(i);
                        }
                        _ => b.push(byte),
                    }
                }
                b
            },
        )
    }

    /// A fresh, empty directory under the system temporary directory.
    pub(crate) fn temp_dir(name: &str) -> PathBuf {
        let d = std::env::temp_dir().join(format!("stokes-io-{}-{name}", std::process::id()));
        let _ = std::fs::remove_dir_all(&d);
        std::fs::create_dir_all(&d).unwrap();
        d
    }
}

#[cfg(test)]
mod tests;
