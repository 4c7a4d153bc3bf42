//! Geometry on top of topology: embeddings (vertex positions) and intrinsic metrics (edge
//! lengths). Nothing topological needs either.

use crate::{CellComplex, ComplexError, CubicalComplex, Incidence};

/// A complex whose vertices have positions in R³ (planar inputs use z = 0).
pub trait Embedding: CellComplex {
    /// The position of vertex `v`.
    fn vertex_position(&self, v: usize) -> [f64; 3];

    /// The Euclidean length of edge `e` (the distance between the endpoints of ∂₁e).
    fn edge_length(&self, e: usize) -> f64 {
        let vs = self.cell_vertices(1, e);
        dist(
            self.vertex_position(vs[0] as usize),
            self.vertex_position(vs[1] as usize),
        )
    }

    /// The vector area ½ Σᵢ pᵢ × pᵢ₊₁ of the 2-cell `f` (its vertex loop), whose norm is the
    /// area of a planar polygon and whose direction is the normal given by the orientation.
    fn face_vector_area(&self, f: usize) -> [f64; 3] {
        let vs = self.cell_vertices(2, f);
        let p: Vec<[f64; 3]> = vs
            .iter()
            .map(|&v| self.vertex_position(v as usize))
            .collect();
        let mut a = [0.0; 3];
        // relative to the first corner, for accuracy far from the origin
        for i in 1..p.len().saturating_sub(1) {
            let c = cross(sub(p[i], p[0]), sub(p[i + 1], p[0]));
            for j in 0..3 {
                a[j] += 0.5 * c[j];
            }
        }
        a
    }

    /// The area of the 2-cell `f`.
    fn face_area(&self, f: usize) -> f64 {
        norm(self.face_vector_area(f))
    }

    /// Checks that every 2-cell has an area above `tol` times the squared mean edge length.
    ///
    /// # Errors
    /// [`ComplexError::DegenerateFace`] naming the first face that does not.
    fn check_face_areas(&self, tol: f64) -> Result<(), ComplexError> {
        if self.dim() < 2 {
            return Ok(());
        }
        let ne = self.num_cells(1);
        let mean = (0..ne).map(|e| self.edge_length(e)).sum::<f64>() / ne.max(1) as f64;
        for f in 0..self.num_cells(2) {
            let a = self.face_area(f);
            if a.is_nan() || a <= tol * mean * mean {
                return Err(ComplexError::DegenerateFace { face: f, area: a });
            }
        }
        Ok(())
    }
}

pub(crate) fn sub(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}
pub(crate) fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}
pub(crate) fn norm(a: [f64; 3]) -> f64 {
    (a[0] * a[0] + a[1] * a[1] + a[2] * a[2]).sqrt()
}
pub(crate) fn dist(a: [f64; 3], b: [f64; 3]) -> f64 {
    norm(sub(a, b))
}

/// A complex together with vertex positions.
///
/// It is itself a [`CellComplex`] (delegating to the inner complex) and an [`Embedding`];
/// `Deref` gives the inner complex's own methods.
///
/// ```
/// use stokes_complex::{generators, CellComplex, Embedding};
/// let sphere = generators::icosphere(3).unwrap();
/// let area: f64 = (0..sphere.num_cells(2)).map(|f| sphere.face_area(f)).sum();
/// assert!((area - 4.0 * std::f64::consts::PI).abs() < 0.1);
/// ```
#[derive(Clone, Debug)]
pub struct Embedded<C> {
    complex: C,
    positions: Vec<[f64; 3]>,
}

impl<C: CellComplex> Embedded<C> {
    /// Attaches positions, one per vertex.
    ///
    /// # Errors
    /// [`ComplexError::LengthMismatch`] if the count differs from the vertex count,
    /// [`ComplexError::NonFiniteCoordinate`] naming the first vertex with a NaN or infinite
    /// coordinate.
    pub fn new(complex: C, positions: Vec<[f64; 3]>) -> Result<Self, ComplexError> {
        if positions.len() != complex.num_cells(0) {
            return Err(ComplexError::LengthMismatch {
                what: "vertex positions",
                expected: complex.num_cells(0),
                got: positions.len(),
            });
        }
        check_finite(&positions)?;
        Ok(Embedded { complex, positions })
    }

    /// The inner complex.
    pub fn complex(&self) -> &C {
        &self.complex
    }

    /// The positions, by vertex.
    pub fn positions(&self) -> &[[f64; 3]] {
        &self.positions
    }

    /// Replaces the positions (same count, finite).
    ///
    /// # Errors
    /// As [`new`](Self::new).
    pub fn set_positions(&mut self, positions: Vec<[f64; 3]>) -> Result<(), ComplexError> {
        if positions.len() != self.positions.len() {
            return Err(ComplexError::LengthMismatch {
                what: "vertex positions",
                expected: self.positions.len(),
                got: positions.len(),
            });
        }
        check_finite(&positions)?;
        self.positions = positions;
        Ok(())
    }

    /// The complex and the positions.
    pub fn into_parts(self) -> (C, Vec<[f64; 3]>) {
        (self.complex, self.positions)
    }
}

/// Checks that every coordinate is finite.
///
/// # Errors
/// [`ComplexError::NonFiniteCoordinate`] naming the first offending vertex.
pub fn check_finite(positions: &[[f64; 3]]) -> Result<(), ComplexError> {
    match positions
        .iter()
        .position(|p| !p.iter().all(|x| x.is_finite()))
    {
        Some(v) => Err(ComplexError::NonFiniteCoordinate { vertex: v }),
        None => Ok(()),
    }
}

impl<C> std::ops::Deref for Embedded<C> {
    type Target = C;
    fn deref(&self) -> &C {
        &self.complex
    }
}

impl<C: CellComplex> CellComplex for Embedded<C> {
    fn cell_shape(&self) -> crate::CellShape {
        self.complex.cell_shape()
    }
    fn dim(&self) -> usize {
        self.complex.dim()
    }
    fn num_cells(&self, k: usize) -> usize {
        self.complex.num_cells(k)
    }
    fn boundary(&self, k: usize) -> Result<&Incidence, ComplexError> {
        self.complex.boundary(k)
    }
    fn cell_vertices(&self, k: usize, i: usize) -> Vec<u32> {
        self.complex.cell_vertices(k, i)
    }
}

impl<C: CellComplex> Embedding for Embedded<C> {
    fn vertex_position(&self, v: usize) -> [f64; 3] {
        self.positions[v]
    }
}

impl Embedding for CubicalComplex {
    fn vertex_position(&self, v: usize) -> [f64; 3] {
        CubicalComplex::vertex_position(self, v)
    }
}

/// An intrinsic metric: one positive length per edge. Ricci flow and intrinsic Delaunay
/// change these, not positions.
#[derive(Clone, Debug, PartialEq)]
pub struct EdgeLengths {
    lengths: Vec<f64>,
}

impl EdgeLengths {
    /// Lengths for the edges of `complex`, in edge order.
    ///
    /// # Errors
    /// [`ComplexError::LengthMismatch`] if the count differs from the edge count,
    /// [`ComplexError::InvalidLength`] naming the first length that is not positive and finite.
    pub fn new<C: CellComplex + ?Sized>(
        complex: &C,
        lengths: Vec<f64>,
    ) -> Result<Self, ComplexError> {
        if lengths.len() != complex.num_cells(1) {
            return Err(ComplexError::LengthMismatch {
                what: "edge lengths",
                expected: complex.num_cells(1),
                got: lengths.len(),
            });
        }
        if let Some(e) = lengths.iter().position(|l| !(l.is_finite() && *l > 0.0)) {
            return Err(ComplexError::InvalidLength {
                edge: e,
                length: lengths[e],
            });
        }
        Ok(EdgeLengths { lengths })
    }

    /// The lengths induced by an embedding.
    ///
    /// # Errors
    /// [`ComplexError::InvalidLength`] for an edge of zero length (coincident endpoints).
    pub fn from_embedding<C: Embedding + ?Sized>(complex: &C) -> Result<Self, ComplexError> {
        let l = (0..complex.num_cells(1))
            .map(|e| complex.edge_length(e))
            .collect();
        Self::new(complex, l)
    }

    /// The lengths, by edge.
    pub fn as_slice(&self) -> &[f64] {
        &self.lengths
    }
}

impl<T: Embedding + ?Sized> Embedding for &T {
    fn vertex_position(&self, v: usize) -> [f64; 3] {
        (**self).vertex_position(v)
    }
}
