//! What the calculus needs from a complex: its cells and a metric (edge lengths).

use crate::DecError;
use stokes_complex::{
    CellComplex, CellShape, ComplexError, CubicalComplex, DigitalSurface, EdgeLengths, Embedded,
    Embedding, Graph, Incidence,
};

/// A complex with a metric: every edge has a length. Hodge stars and every metric operator
/// are computed from these lengths alone (intrinsically), so an embedding and an abstract
/// metric (from Ricci flow, say) are treated alike.
///
/// Implemented for [`Embedded`] complexes (lengths from positions), [`CubicalComplex`] and
/// [`DigitalSurface`] (uniform spacing), [`Graph`] (unit lengths), and [`Intrinsic`] (given
/// lengths).
pub trait Geometry: CellComplex {
    /// The length of edge `e`.
    fn edge_length(&self, e: usize) -> f64;
}

impl<C: CellComplex> Geometry for Embedded<C> {
    fn edge_length(&self, e: usize) -> f64 {
        // endpoints from ∂₁ (no allocation)
        match self.boundary(1) {
            Ok(b) => {
                let mut it = b.column(e);
                match (it.next(), it.next()) {
                    (Some((a, _)), Some((c, _))) => {
                        let (p, q) = (self.vertex_position(a), self.vertex_position(c));
                        ((p[0] - q[0]).powi(2) + (p[1] - q[1]).powi(2) + (p[2] - q[2]).powi(2))
                            .sqrt()
                    }
                    _ => f64::NAN,
                }
            }
            Err(_) => f64::NAN,
        }
    }
}

impl Geometry for CubicalComplex {
    fn edge_length(&self, _e: usize) -> f64 {
        self.spacing()
    }
}

impl Geometry for DigitalSurface {
    fn edge_length(&self, _e: usize) -> f64 {
        self.spacing()
    }
}

/// The unit metric of a graph: every edge has length 1 (use [`Intrinsic`] for given
/// lengths). With it ⋆₀(v) = deg(v)/2 and ⋆₁ = 1.
impl Geometry for Graph {
    fn edge_length(&self, _e: usize) -> f64 {
        1.0
    }
}

impl<G: Geometry + ?Sized> Geometry for &G {
    fn edge_length(&self, e: usize) -> f64 {
        (**self).edge_length(e)
    }
}

/// A complex with an intrinsic metric: edge lengths and no positions.
///
/// ```
/// use stokes_complex::{generators, EdgeLengths, Embedding, CellComplex};
/// use stokes_dec::{Intrinsic, Calculus, Dim2};
/// let sphere = generators::icosphere(1).unwrap();
/// let lengths = EdgeLengths::from_embedding(&sphere).unwrap();
/// let (mesh, _) = sphere.into_parts();
/// let calc = Calculus::<_, Dim2>::new(Intrinsic::new(mesh, lengths).unwrap()).unwrap();
/// assert_eq!(calc.num_cells(0), 42);
/// ```
#[derive(Clone, Debug)]
pub struct Intrinsic<C> {
    complex: C,
    lengths: EdgeLengths,
}

impl<C: CellComplex> Intrinsic<C> {
    /// Pairs a complex with edge lengths.
    ///
    /// # Errors
    /// [`ComplexError::LengthMismatch`] if the lengths are not one per edge.
    pub fn new(complex: C, lengths: EdgeLengths) -> Result<Self, DecError> {
        if lengths.as_slice().len() != complex.num_cells(1) {
            return Err(ComplexError::LengthMismatch {
                what: "edge lengths",
                expected: complex.num_cells(1),
                got: lengths.as_slice().len(),
            }
            .into());
        }
        Ok(Intrinsic { complex, lengths })
    }

    /// The complex.
    pub fn complex(&self) -> &C {
        &self.complex
    }

    /// The lengths.
    pub fn lengths(&self) -> &EdgeLengths {
        &self.lengths
    }
}

impl<C: CellComplex> CellComplex for Intrinsic<C> {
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
    fn cell_shape(&self) -> CellShape {
        self.complex.cell_shape()
    }
}

impl<C: CellComplex> Geometry for Intrinsic<C> {
    fn edge_length(&self, e: usize) -> f64 {
        self.lengths.as_slice()[e]
    }
}

/// A simplex of a complex placed in Rᵏ from its edge lengths, with its faces: the raw
/// material of every simplicial dual structure.
#[derive(Clone, Debug)]
pub struct LocalSimplex {
    /// The degree k.
    pub k: usize,
    /// Vertex coordinates in Rᵏ (the first at the origin, the second on the first axis, …);
    /// only the first k components are used.
    pub coords: Vec<[f64; 3]>,
    /// For every subset of the vertices (a bit mask over the k+1 local vertices), the
    /// global index of that face in its degree (`usize::MAX` for the empty set).
    pub face_index: Vec<usize>,
}

/// Places simplex `(k, idx)` of `g` from its edge lengths.
///
/// # Errors
/// [`DecError::InvalidMetric`] when the lengths violate the triangle inequality (or the
/// tetrahedral analogue) or are not finite.
pub fn local_simplex<G: Geometry + ?Sized>(
    g: &G,
    k: usize,
    idx: usize,
) -> Result<LocalSimplex, DecError> {
    let verts = g.cell_vertices(k, idx);
    let nv = k + 1;
    let mut face_index = vec![usize::MAX; 1 << nv];
    let mask_of = |vs: &[u32]| -> u32 {
        vs.iter()
            .map(|v| verts.iter().position(|w| w == v).map_or(0, |p| 1u32 << p))
            .fold(0, |a, b| a | b)
    };
    for (i, _) in verts.iter().enumerate() {
        face_index[1 << i] = verts[i] as usize;
    }
    face_index[(1 << nv) - 1] = idx;
    // walk down through the boundary operators
    let mut current: Vec<usize> = vec![idx];
    for d in (2..=k).rev() {
        let b = g.boundary(d)?;
        let mut next = Vec::new();
        for &c in &current {
            for (f, _) in b.column(c) {
                let m = mask_of(&g.cell_vertices(d - 1, f)) as usize;
                if face_index[m] == usize::MAX {
                    face_index[m] = f;
                    next.push(f);
                }
            }
        }
        current = next;
    }
    let len = |a: usize, b: usize| -> f64 {
        let e = face_index[(1 << a) | (1 << b)];
        if e == usize::MAX {
            f64::NAN
        } else {
            g.edge_length(e)
        }
    };
    let bad = || DecError::InvalidMetric {
        simplex: idx,
        dim: k,
    };
    let mut coords = vec![[0.0; 3]; nv];
    if k >= 1 {
        let l01 = len(0, 1);
        if !(l01.is_finite() && l01 > 0.0) {
            return Err(bad());
        }
        coords[1] = [l01, 0.0, 0.0];
    }
    if k >= 2 {
        let (l02, l12) = (len(0, 2), len(1, 2));
        let x = (l02 * l02 + coords[1][0] * coords[1][0] - l12 * l12) / (2.0 * coords[1][0]);
        let y2 = l02 * l02 - x * x;
        if !(y2.is_finite() && y2 > 0.0) {
            return Err(bad());
        }
        coords[2] = [x, y2.sqrt(), 0.0];
    }
    if k >= 3 {
        let (l03, l13, l23) = (len(0, 3), len(1, 3), len(2, 3));
        let (p1, p2) = (coords[1], coords[2]);
        let x = (l03 * l03 + p1[0] * p1[0] - l13 * l13) / (2.0 * p1[0]);
        // |p − p2|² = l23²  ⇒  y from the linear equation in the plane z = 0
        let y = (l03 * l03 - l23 * l23 + p2[0] * p2[0] + p2[1] * p2[1] - 2.0 * x * p2[0])
            / (2.0 * p2[1]);
        let z2 = l03 * l03 - x * x - y * y;
        if !(z2.is_finite() && z2 > 0.0) {
            return Err(bad());
        }
        coords[3] = [x, y, z2.sqrt()];
    }
    Ok(LocalSimplex {
        k,
        coords,
        face_index,
    })
}
