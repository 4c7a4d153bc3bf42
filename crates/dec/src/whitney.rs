//! Whitney forms on triangle meshes: the basis functions, Whitney interpolation (sharp ♯),
//! the de Rham map of vector fields (flat ♭) and the Galerkin mass matrices (MIT DEC lecture 2019,
//! "Whitney forms"; Bossavit, "Whitney forms: a class of finite elements for
//! three-dimensional computations in electromagnetism", 1988).
//!
//! On a triangle with corners v₀, v₁, v₂ and barycentric coordinates λᵢ:
//! - the Whitney 0-forms are the λᵢ (the P1 hat functions);
//! - the Whitney 1-form of the oriented edge [vᵢ, vⱼ] is W_{ij} = λᵢ ∇λⱼ − λⱼ ∇λᵢ, whose line
//!   integral is 1 along [vᵢ, vⱼ] and 0 along the other two edges;
//! - the Whitney 2-form is W = 2(λ₀ dλ₁∧dλ₂ + λ₁ dλ₂∧dλ₀ + λ₂ dλ₀∧dλ₁) = dA / A, the
//!   constant density 1/A in the triangle's orientation.
//!
//! [`WhitneyTet`] evaluates the Whitney 0-, 1-, 2- and 3-forms of a single tetrahedron.
//!
//! The **Whitney interpolant** (sharp) of a primal 1-form ω is ω♯(x) = Σₑ ω(e) Wₑ(x), a
//! piecewise linear vector field whose tangential component is continuous across edges; the
//! de Rham map of it (edge integrals) gives ω back exactly, and the interpolant of d f is
//! the gradient of the P1 interpolant of f. The **mass matrices** Mₖ = (∫ Wₐ · W_b) are the
//! Galerkin (consistent, non-diagonal) Hodge stars: M0 is the P1 mass matrix, M1 satisfies
//! d₀ᵀ M1 d₀ = the cotangent Laplacian d₀ᵀ ⋆₁ d₀ exactly, M2 = diag(1/A).
//!
//! Everything metric is computed from edge lengths (the Gram matrix of each triangle), so an
//! [`Intrinsic`] geometry works as well as an embedded one; vectors (♯ and
//! ♭) are expressed in the coordinates of a [`TangentFrame`]: R³ for an embedded complex, a
//! per-triangle local frame for an intrinsic one.
//!
//! ```
//! use stokes_complex::generators;
//! use stokes_dec::{Calculus, Dim2, D0, Primal};
//! let grid = generators::grid(4, 4, 1.0, 1.0).unwrap();
//! let calc = Calculus::<_, Dim2>::new(&grid).unwrap();
//! // f = 2x − y: the Whitney sharp of d f is ∇f = (2, −1, 0) on every triangle
//! let f: Vec<f64> = grid.positions().iter().map(|p| 2.0 * p[0] - p[1]).collect();
//! let df = &calc.d::<D0>().unwrap() * &calc.form::<D0, Primal>(f).unwrap();
//! for v in calc.whitney_sharp(&df).unwrap() {
//!     assert!((v[0] - 2.0).abs() < 1e-12 && (v[1] + 1.0).abs() < 1e-12 && v[2].abs() < 1e-12);
//! }
//! ```

use crate::DecError;
use crate::calculus::Calculus;
use crate::degree::{D0, D1, D2, Dim2, Dimension, Dual, InDim, Primal};
use crate::form::Form;
use crate::geometry::{Geometry, Intrinsic};
use crate::matrix::Matrix;
use crate::operator::Operator;
use stokes_complex::{CellComplex, Embedded, Embedding, Incidence};

/// The oriented triangles of a complex, read from its signed incidence alone: for each
/// 2-cell f its corners (v₀, v₁, v₂) in the cyclic order of its orientation (∂f runs
/// v₀ → v₁ → v₂ → v₀), its edges eᵢ = the edge joining vᵢ and vᵢ₊₁ (indices mod 3), and the
/// signs sᵢ = +1 where eᵢ is stored oriented vᵢ → vᵢ₊₁ (−1 otherwise), so that
/// ∂f = Σᵢ sᵢ eᵢ.
///
/// Built in O(n) from ∂₂ and ∂₁ (no vertex lists, no hashing): this is the table the fast
/// wedge and every Whitney computation use.
#[derive(Clone, Debug)]
pub struct Triangles {
    n_edges: usize,
    corners: Vec<[u32; 3]>,
    edges: Vec<[u32; 3]>,
    signs: Vec<[f64; 3]>,
}

/// Corners, edges and signs of the 2-cell `f` from ∂₂ and ∂₁ (see [`Triangles`]).
#[inline]
fn oriented_triangle(
    d2: &Incidence,
    d1: &Incidence,
    f: usize,
) -> Result<([u32; 3], [u32; 3], [f64; 3]), DecError> {
    let (cp2, ri2, sg2) = (d2.col_ptr(), d2.row_indices(), d2.signs());
    let (cp1, ri1, sg1) = (d1.col_ptr(), d1.row_indices(), d1.signs());
    let (lo, hi) = (cp2[f], cp2[f + 1]);
    let bad = || DecError::NotATriangle {
        face: f,
        edges: hi - lo,
        operator: "a triangle table",
    };
    if hi - lo != 3 {
        return Err(bad());
    }
    // oriented (tail, head) of each boundary edge as it runs along ∂f
    let mut oe = [(0u32, 0u32, 0u32, 0.0f64); 3];
    for (i, p) in (lo..hi).enumerate() {
        let e = ri2[p] as usize;
        if cp1[e + 1] - cp1[e] != 2 {
            return Err(bad());
        }
        let q = cp1[e];
        let (a, sa, b) = (ri1[q], sg1[q], ri1[q + 1]);
        // the stored edge goes from its −1 end to its +1 end
        let (t, h) = if sa < 0 { (a, b) } else { (b, a) };
        let s = f64::from(sg2[p]);
        oe[i] = if s > 0.0 {
            (t, h, e as u32, s)
        } else {
            (h, t, e as u32, s)
        };
    }
    if oe[1].0 != oe[0].1 {
        oe.swap(1, 2);
    }
    if oe[1].0 != oe[0].1 || oe[2].0 != oe[1].1 || oe[0].0 != oe[2].1 {
        return Err(bad());
    }
    Ok((
        [oe[0].0, oe[1].0, oe[2].0],
        [oe[0].2, oe[1].2, oe[2].2],
        [oe[0].3, oe[1].3, oe[2].3],
    ))
}

/// The 1 ∧ 1 wedge straight from ∂₂ and ∂₁, without building a [`Triangles`] table (one
/// pass, no allocation): the kernel of [`Calculus::wedge11`].
pub(crate) fn wedge11_from_incidence(
    d2: &Incidence,
    d1: &Incidence,
    a: &[f64],
    b: &[f64],
    out: &mut [f64],
) -> Result<(), DecError> {
    for (f, o) in out.iter_mut().enumerate() {
        let (_, e, s) = oriented_triangle(d2, d1, f)?;
        let (e0, e1, e2) = (e[0] as usize, e[1] as usize, e[2] as usize);
        let (a0, a1, a2) = (s[0] * a[e0], s[1] * a[e1], s[2] * a[e2]);
        let (b0, b1, b2) = (s[0] * b[e0], s[1] * b[e1], s[2] * b[e2]);
        *o = (a0 * b1 - a1 * b0 + a1 * b2 - a2 * b1 + a2 * b0 - a0 * b2) / 6.0;
    }
    Ok(())
}

impl Triangles {
    /// The table of a complex of dimension ≥ 2 whose 2-cells are all triangles.
    ///
    /// # Errors
    /// [`DecError::NotATriangle`] naming the first 2-cell with other than 3 edges or whose
    /// edges do not form an oriented loop; [`DecError::Complex`] if ∂₁ or ∂₂ is unavailable.
    pub fn new<C: CellComplex + ?Sized>(c: &C) -> Result<Self, DecError> {
        let (d2, d1) = (c.boundary(2)?, c.boundary(1)?);
        let nf = d2.ncols();
        let mut corners = Vec::with_capacity(nf);
        let mut edges = Vec::with_capacity(nf);
        let mut signs = Vec::with_capacity(nf);
        for f in 0..nf {
            let (c, e, s) = oriented_triangle(d2, d1, f)?;
            corners.push(c);
            edges.push(e);
            signs.push(s);
        }
        Ok(Triangles {
            n_edges: d1.ncols(),
            corners,
            edges,
            signs,
        })
    }

    /// The number of triangles.
    pub fn len(&self) -> usize {
        self.corners.len()
    }

    /// True for a complex without 2-cells.
    pub fn is_empty(&self) -> bool {
        self.corners.is_empty()
    }

    /// The corners (v₀, v₁, v₂) of triangle `f` in its orientation's cyclic order.
    ///
    /// # Panics
    /// If `f` is out of range.
    pub fn corners(&self, f: usize) -> [u32; 3] {
        self.corners[f]
    }

    /// The edges (e₀, e₁, e₂) of triangle `f`, eᵢ joining vᵢ and vᵢ₊₁.
    ///
    /// # Panics
    /// If `f` is out of range.
    pub fn edges(&self, f: usize) -> [u32; 3] {
        self.edges[f]
    }

    /// The signs sᵢ = ±1 of the edges relative to the loop v₀ → v₁ → v₂ (∂f = Σ sᵢ eᵢ).
    ///
    /// # Panics
    /// If `f` is out of range.
    pub fn signs(&self, f: usize) -> [f64; 3] {
        self.signs[f]
    }

    /// The primal wedge of two 1-forms on every triangle, Hirani's formula in its triangle
    /// form (see [`Calculus::wedge11`]):
    /// (α∧β)(f) = ⅙ Σᵢ (αᵢ βᵢ₊₁ − αᵢ₊₁ βᵢ), αᵢ = sᵢ α(eᵢ), βᵢ = sᵢ β(eᵢ).
    ///
    /// `a` and `b` hold one value per edge of the complex the table was built from, `out`
    /// one per triangle (the kernel of the benchmark; [`Calculus::wedge11`] is the typed
    /// entry point).
    ///
    /// # Errors
    /// [`DecError::LengthMismatch`] for slices of other lengths.
    pub fn wedge11_values(&self, a: &[f64], b: &[f64], out: &mut [f64]) -> Result<(), DecError> {
        for (what, n, expected) in [
            ("the 1-form α", a.len(), self.n_edges),
            ("the 1-form β", b.len(), self.n_edges),
            ("the output 2-form", out.len(), self.len()),
        ] {
            if n != expected {
                return Err(DecError::LengthMismatch {
                    what,
                    expected,
                    got: n,
                });
            }
        }
        for ((o, e), s) in out.iter_mut().zip(&self.edges).zip(&self.signs) {
            let (e0, e1, e2) = (e[0] as usize, e[1] as usize, e[2] as usize);
            let (a0, a1, a2) = (s[0] * a[e0], s[1] * a[e1], s[2] * a[e2]);
            let (b0, b1, b2) = (s[0] * b[e0], s[1] * b[e1], s[2] * b[e2]);
            *o = (a0 * b1 - a1 * b0 + a1 * b2 - a2 * b1 + a2 * b0 - a0 * b2) / 6.0;
        }
        Ok(())
    }
}

/// Where vectors of a complex live: the coordinates in which [`Calculus::whitney_sharp`]
/// returns vectors and [`Calculus::flat_faces`] reads them.
///
/// The default places each triangle in its own local frame from its edge lengths (v₀ at the
/// origin, v₁ on the first axis, v₂ in the upper half plane of z = 0): right for an
/// intrinsic metric, where there is no common frame. An embedded complex overrides it with
/// the vertex positions, so that vectors are in R³.
pub trait TangentFrame: Geometry {
    /// The coordinates of the corners of a triangle given its corners and its edges (edge i
    /// joins corners i and i+1).
    fn triangle_coordinates(&self, corners: [u32; 3], edges: [u32; 3]) -> [[f64; 3]; 3] {
        let l0 = self.edge_length(edges[0] as usize);
        let l1 = self.edge_length(edges[1] as usize);
        let l2 = self.edge_length(edges[2] as usize);
        let _ = corners;
        let x = (l0 * l0 + l2 * l2 - l1 * l1) / (2.0 * l0);
        let y = (l2 * l2 - x * x).max(0.0).sqrt();
        [[0.0; 3], [l0, 0.0, 0.0], [x, y, 0.0]]
    }
}

impl<C: CellComplex> TangentFrame for Embedded<C> {
    fn triangle_coordinates(&self, corners: [u32; 3], _edges: [u32; 3]) -> [[f64; 3]; 3] {
        corners.map(|v| self.vertex_position(v as usize))
    }
}

impl<C: CellComplex> TangentFrame for Intrinsic<C> {}

impl<G: TangentFrame + ?Sized> TangentFrame for &G {
    fn triangle_coordinates(&self, corners: [u32; 3], edges: [u32; 3]) -> [[f64; 3]; 3] {
        (**self).triangle_coordinates(corners, edges)
    }
}

pub(crate) fn sub(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}
pub(crate) fn dot(a: [f64; 3], b: [f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}
pub(crate) fn axpy(y: &mut [f64; 3], c: f64, x: [f64; 3]) {
    for i in 0..3 {
        y[i] += c * x[i];
    }
}

/// The Gram matrix data of a triangle from its edge lengths l₀ = |v₀v₁|, l₁ = |v₁v₂|,
/// l₂ = |v₂v₀|: returns (area, g) with g[i][j] = ∇λᵢ · ∇λⱼ.
fn gradient_gram(f: usize, l: [f64; 3]) -> Result<(f64, [[f64; 3]; 3]), DecError> {
    // E1 = v1 − v0, E2 = v2 − v0
    let g11 = l[0] * l[0];
    let g22 = l[2] * l[2];
    let g12 = 0.5 * (g11 + g22 - l[1] * l[1]);
    let det = g11 * g22 - g12 * g12; // = 4A²
    let area = 0.5 * det.max(0.0).sqrt();
    if !(det.is_finite() && det > 0.0 && area > 0.0) {
        return Err(DecError::DegenerateCell {
            k: 2,
            cell: f,
            volume: if det.is_finite() { area } else { f64::NAN },
        });
    }
    // G⁻¹
    let (i11, i12, i22) = (g22 / det, -g12 / det, g11 / det);
    // Dλ in the (s, t) coordinates: λ0 = 1 − s − t, λ1 = s, λ2 = t
    let dl = [[-1.0, -1.0], [1.0, 0.0], [0.0, 1.0]];
    let mut g = [[0.0; 3]; 3];
    for i in 0..3 {
        for j in 0..3 {
            let (a, b) = (dl[i], dl[j]);
            g[i][j] = a[0] * (i11 * b[0] + i12 * b[1]) + a[1] * (i12 * b[0] + i22 * b[1]);
        }
    }
    Ok((area, g))
}

/// One triangle with its Whitney basis: corners, edges and signs as in [`Triangles`], the
/// corner coordinates in its [`TangentFrame`], the area and the gradients ∇λᵢ of the
/// barycentric coordinates.
#[derive(Clone, Debug)]
pub struct WhitneyFace {
    /// The face index.
    pub face: usize,
    /// The corners in orientation order.
    pub corners: [u32; 3],
    /// The edges, eᵢ joining corners i and i+1.
    pub edges: [u32; 3],
    /// sᵢ = +1 where eᵢ is stored oriented vᵢ → vᵢ₊₁.
    pub signs: [f64; 3],
    /// The corner coordinates (in the tangent frame).
    pub coords: [[f64; 3]; 3],
    /// The area A (from the edge lengths).
    pub area: f64,
    /// ∇λᵢ, in the tangent frame.
    pub grads: [[f64; 3]; 3],
}

impl WhitneyFace {
    /// The Whitney 0-forms (the P1 hat functions λᵢ of the corners) at the point with
    /// barycentric coordinates `bary`: they are the barycentric coordinates themselves, and
    /// Σᵢ λᵢ = 1.
    pub fn basis0(&self, bary: [f64; 3]) -> [f64; 3] {
        bary
    }

    /// The Whitney 1-forms of the triangle's three edges, as vectors, at the point with
    /// barycentric coordinates `bary`: entry i is sᵢ (λᵢ ∇λᵢ₊₁ − λᵢ₊₁ ∇λᵢ), the basis form of
    /// edge eᵢ in its **stored** orientation (line integral +1 along the stored edge, 0 along
    /// the other two).
    pub fn basis1(&self, bary: [f64; 3]) -> [[f64; 3]; 3] {
        let mut out = [[0.0; 3]; 3];
        for (i, o) in out.iter_mut().enumerate() {
            let j = (i + 1) % 3;
            axpy(o, self.signs[i] * bary[i], self.grads[j]);
            axpy(o, -self.signs[i] * bary[j], self.grads[i]);
        }
        out
    }

    /// The Whitney 2-form of the triangle as a density with respect to the area element of
    /// its orientation: the constant 1/A (its integral over the triangle is 1).
    pub fn basis2(&self) -> f64 {
        1.0 / self.area
    }

    /// The Whitney interpolant ω♯ = Σᵢ ω(eᵢ) Wᵢ of a 1-form (one value per edge of the
    /// complex) at the point with barycentric coordinates `bary`.
    ///
    /// # Errors
    /// [`DecError::LengthMismatch`] if an edge of the triangle is out of range of `omega`.
    pub fn sharp_at(&self, omega: &[f64], bary: [f64; 3]) -> Result<[f64; 3], DecError> {
        let w = self.basis1(bary);
        let mut v = [0.0; 3];
        for (i, wi) in w.iter().enumerate() {
            axpy(
                &mut v,
                value_at(omega, self.edges[i], "1-form values")?,
                *wi,
            );
        }
        Ok(v)
    }

    /// The gradient Σᵢ f(vᵢ) ∇λᵢ of the P1 interpolant of a 0-form (one value per vertex).
    ///
    /// # Errors
    /// [`DecError::LengthMismatch`] if a corner of the triangle is out of range of `f`.
    pub fn p1_gradient(&self, f: &[f64]) -> Result<[f64; 3], DecError> {
        let mut v = [0.0; 3];
        for i in 0..3 {
            axpy(
                &mut v,
                value_at(f, self.corners[i], "0-form values")?,
                self.grads[i],
            );
        }
        Ok(v)
    }
}

fn value_at(x: &[f64], i: u32, what: &'static str) -> Result<f64, DecError> {
    x.get(i as usize).copied().ok_or(DecError::LengthMismatch {
        what,
        expected: i as usize + 1,
        got: x.len(),
    })
}

/// ∫_T λᵢ λⱼ = A (1 + δᵢⱼ) / 12.
fn p1_mass(area: f64, i: usize, j: usize) -> f64 {
    area * if i == j { 2.0 } else { 1.0 } / 12.0
}

pub(crate) fn check_vector_field(
    what: &'static str,
    x: &[[f64; 3]],
    n: usize,
) -> Result<(), DecError> {
    if x.len() != n {
        return Err(DecError::LengthMismatch {
            what,
            expected: n,
            got: x.len(),
        });
    }
    if let Some(i) = x.iter().position(|v| !v.iter().all(|c| c.is_finite())) {
        return Err(DecError::NonFinite { what, index: i });
    }
    Ok(())
}

impl<G: Geometry, N: Dimension> Calculus<G, N> {
    /// The oriented triangle table of the complex (see [`Triangles`]).
    ///
    /// # Errors
    /// As [`Triangles::new`].
    pub fn triangles(&self) -> Result<Triangles, DecError> {
        Triangles::new(self.geometry())
    }

    /// Area and gradient Gram matrix of triangle `f` of a table, from edge lengths.
    pub(crate) fn triangle_gram(
        &self,
        t: &Triangles,
        f: usize,
    ) -> Result<(f64, [[f64; 3]; 3]), DecError> {
        let e = t.edges(f);
        let l = e.map(|e| self.geometry().edge_length(e as usize));
        gradient_gram(f, l)
    }

    /// The untyped Whitney 1-form mass matrix (used by name and by the typed API).
    pub(crate) fn whitney_mass1_matrix(&self) -> Result<Matrix, DecError> {
        if N::N != 2 {
            return Err(DecError::Unsupported {
                operator: "whitney-mass1".into(),
                dual: self.dual_name().into(),
                reason: "Whitney mass matrices are implemented on triangle surfaces (n = 2)".into(),
            });
        }
        let t = self.triangles()?;
        let mut trip = Vec::with_capacity(9 * t.len());
        for f in 0..t.len() {
            let (area, g) = self.triangle_gram(&t, f)?;
            let (e, s) = (t.edges(f), t.signs(f));
            for a in 0..3 {
                let (i, j) = (a, (a + 1) % 3);
                for b in 0..3 {
                    let (k, l) = (b, (b + 1) % 3);
                    // ∫ (λi∇λj − λj∇λi)·(λk∇λl − λl∇λk)
                    let v = g[j][l] * p1_mass(area, i, k)
                        - g[j][k] * p1_mass(area, i, l)
                        - g[i][l] * p1_mass(area, j, k)
                        + g[i][k] * p1_mass(area, j, l);
                    trip.push((e[a] as usize, e[b] as usize, s[a] * s[b] * v));
                }
            }
        }
        let ne = self.num_cells(1);
        Matrix::from_triplets(ne, ne, &trip)
    }

    /// The per-vertex line integrals of a per-vertex vector field along every edge:
    /// ♭X(e) = ½ (X(t) + X(h)) · (p(h) − p(t)) for the stored edge t → h, the exact integral
    /// of the linear interpolant of X along the straight edge (the trapezoid rule, exact for
    /// linear fields). Works in every dimension.
    ///
    /// # Errors
    /// [`DecError::LengthMismatch`] unless there is one vector per vertex,
    /// [`DecError::NonFinite`] naming the first non-finite vector.
    pub fn flat_vertices(&self, field: &[[f64; 3]]) -> Result<Form<D1, Primal>, DecError>
    where
        G: Embedding,
        D1: InDim<N>,
    {
        check_vector_field("vector field (one per vertex)", field, self.num_cells(0))?;
        let d1 = self.geometry().boundary(1)?;
        let mut out = self.zero_form::<D1, Primal>();
        let (cp, ri, sg) = (d1.col_ptr(), d1.row_indices(), d1.signs());
        for (e, o) in out.values_mut().iter_mut().enumerate() {
            if cp[e + 1] - cp[e] != 2 {
                continue;
            }
            let (a, sa, b) = (ri[cp[e]] as usize, sg[cp[e]], ri[cp[e] + 1] as usize);
            let (t, h) = if sa < 0 { (a, b) } else { (b, a) };
            let (pt, ph) = (
                self.geometry().vertex_position(t),
                self.geometry().vertex_position(h),
            );
            let mut m = field[t];
            axpy(&mut m, 1.0, field[h]);
            *o = 0.5 * dot(m, sub(ph, pt));
        }
        Ok(out)
    }
}

impl<G: Geometry> Calculus<G, Dim2> {
    /// Triangle `f` with its Whitney basis (coordinates in the [`TangentFrame`]).
    ///
    /// # Errors
    /// [`DecError::NotATriangle`], [`DecError::DegenerateCell`] for a triangle of zero area;
    /// [`DecError::LengthMismatch`] for `f` out of range.
    pub fn whitney_face(&self, f: usize) -> Result<WhitneyFace, DecError>
    where
        G: TangentFrame,
    {
        let g = self.geometry();
        let (d2, d1) = (g.boundary(2)?, g.boundary(1)?);
        if f >= d2.ncols() {
            return Err(DecError::LengthMismatch {
                what: "face index (number of faces)",
                expected: d2.ncols(),
                got: f,
            });
        }
        let (corners, edges, signs) = oriented_triangle(d2, d1, f)?;
        self.face_from_parts(f, corners, edges, signs)
    }

    pub(crate) fn whitney_face_of(&self, t: &Triangles, f: usize) -> Result<WhitneyFace, DecError>
    where
        G: TangentFrame,
    {
        self.face_from_parts(f, t.corners(f), t.edges(f), t.signs(f))
    }

    fn face_from_parts(
        &self,
        f: usize,
        corners: [u32; 3],
        edges: [u32; 3],
        signs: [f64; 3],
    ) -> Result<WhitneyFace, DecError>
    where
        G: TangentFrame,
    {
        let l = edges.map(|e| self.geometry().edge_length(e as usize));
        let (area, _) = gradient_gram(f, l)?;
        let coords = self.geometry().triangle_coordinates(corners, edges);
        // gradients in the frame: ∇λ = [E1 E2] G⁻¹ Dλ with the frame's own Gram matrix
        let (e1, e2) = (sub(coords[1], coords[0]), sub(coords[2], coords[0]));
        let (g11, g12, g22) = (dot(e1, e1), dot(e1, e2), dot(e2, e2));
        let det = g11 * g22 - g12 * g12;
        if !(det.is_finite() && det > 0.0) {
            return Err(DecError::DegenerateCell {
                k: 2,
                cell: f,
                volume: area,
            });
        }
        let (i11, i12, i22) = (g22 / det, -g12 / det, g11 / det);
        let dl = [[-1.0, -1.0], [1.0, 0.0], [0.0, 1.0]];
        let mut grads = [[0.0; 3]; 3];
        for (gr, d) in grads.iter_mut().zip(dl) {
            let (c1, c2) = (i11 * d[0] + i12 * d[1], i12 * d[0] + i22 * d[1]);
            axpy(gr, c1, e1);
            axpy(gr, c2, e2);
        }
        Ok(WhitneyFace {
            face: f,
            corners,
            edges,
            signs,
            coords,
            area,
            grads,
        })
    }

    fn check_owner<D: crate::Degree>(
        &self,
        what: &'static str,
        a: &Form<D, Primal>,
        like: u64,
    ) -> Result<(), DecError> {
        let _ = what;
        if a.owner() != like {
            return Err(DecError::WrongComplex { what: "a form" });
        }
        Ok(())
    }

    /// The Whitney sharp of a primal 1-form at the barycentre of every triangle:
    /// ω♯(c_f) = Σᵢ ω(eᵢ) Wᵢ(c_f) = ⅓ Σᵢ sᵢ ω(eᵢ) (∇λᵢ₊₁ − ∇λᵢ), one vector per face in the
    /// [`TangentFrame`] (R³ for an embedded surface). For ω = d f it is the gradient of the
    /// P1 interpolant of f, exactly.
    ///
    /// # Errors
    /// [`DecError::WrongComplex`], [`DecError::NotATriangle`], [`DecError::DegenerateCell`].
    pub fn whitney_sharp(&self, omega: &Form<D1, Primal>) -> Result<Vec<[f64; 3]>, DecError>
    where
        G: TangentFrame,
    {
        let t = self.triangles()?;
        self.check_owner("1-form", omega, self.zero_form::<D0, Primal>().owner())?;
        let c = [1.0 / 3.0; 3];
        (0..t.len())
            .map(|f| self.whitney_face_of(&t, f)?.sharp_at(omega.values(), c))
            .collect()
    }

    /// The Whitney sharp of a primal 1-form in triangle `face` at the point with barycentric
    /// coordinates `bary` (relative to the corners of [`Triangles::corners`]):
    /// ω♯(x) = Σᵢ sᵢ ω(eᵢ) (λᵢ ∇λᵢ₊₁ − λᵢ₊₁ ∇λᵢ).
    ///
    /// # Errors
    /// As [`whitney_sharp`](Self::whitney_sharp); [`DecError::NonFinite`] for non-finite
    /// barycentric coordinates; [`DecError::LengthMismatch`] for a face out of range.
    pub fn whitney_sharp_at(
        &self,
        omega: &Form<D1, Primal>,
        face: usize,
        bary: [f64; 3],
    ) -> Result<[f64; 3], DecError>
    where
        G: TangentFrame,
    {
        self.check_owner("1-form", omega, self.zero_form::<D0, Primal>().owner())?;
        if let Some(i) = bary.iter().position(|x| !x.is_finite()) {
            return Err(DecError::NonFinite {
                what: "barycentric coordinates",
                index: i,
            });
        }
        self.whitney_face(face)?.sharp_at(omega.values(), bary)
    }

    /// The flat of a per-face constant vector field: the 1-form of its line integrals,
    /// ♭X(e) = mean over the faces f ∋ e of X_f · (p_h − p_t) (the stored edge t → h, the
    /// coordinates of f's [`TangentFrame`]); edges without faces get 0. With the
    /// barycentre sharp, ♭♯ω(e) = ω(e) − mean_f sᵢ dω(f)/3: the identity on closed forms.
    ///
    /// # Errors
    /// [`DecError::LengthMismatch`] unless there is one vector per face;
    /// [`DecError::NonFinite`]; [`DecError::NotATriangle`].
    pub fn flat_faces(&self, field: &[[f64; 3]]) -> Result<Form<D1, Primal>, DecError>
    where
        G: TangentFrame,
    {
        let t = self.triangles()?;
        check_vector_field("vector field (one per face)", field, t.len())?;
        let mut out = self.zero_form::<D1, Primal>();
        let mut count = vec![0u32; out.len()];
        let vals = out.values_mut();
        for (f, x) in field.iter().enumerate() {
            let p = self
                .geometry()
                .triangle_coordinates(t.corners(f), t.edges(f));
            let (e, s) = (t.edges(f), t.signs(f));
            for i in 0..3 {
                let d = sub(p[(i + 1) % 3], p[i]);
                vals[e[i] as usize] += s[i] * dot(*x, d);
                count[e[i] as usize] += 1;
            }
        }
        for (v, c) in vals.iter_mut().zip(&count) {
            if *c > 1 {
                *v /= f64::from(*c);
            }
        }
        Ok(out)
    }

    /// The Whitney (Galerkin) mass matrix of 1-forms, M1_{ab} = ∫ W_a · W_b, assembled per
    /// triangle in closed form:
    /// ∫_T W_{ij}·W_{kl} = g_{jl} m_{ik} − g_{jk} m_{il} − g_{il} m_{jk} + g_{ik} m_{jl} with g_{ij} = ∇λᵢ·∇λⱼ (from the edge lengths) and m_{ij} = ∫λᵢλⱼ =
    /// A(1 + δᵢⱼ)/12, signs from the stored edge orientations. Symmetric positive definite on a
    /// mesh without degenerate triangles; a non-diagonal Hodge star on 1-forms, with
    /// d₀ᵀ M1 d₀ = d₀ᵀ ⋆₁ d₀ (the cotangent Laplacian) exactly, and with the inner product
    /// αᵀ M1 β = ∫ α♯ · β♯.
    ///
    /// # Errors
    /// [`DecError::NotATriangle`], [`DecError::DegenerateCell`].
    pub fn whitney_mass1(&self) -> Result<Operator<Form<D1, Primal>, Form<D1, Dual>>, DecError> {
        let m = self.whitney_mass1_matrix()?;
        self.operator(m)
    }

    /// The P1 (Whitney 0-form) mass matrix M0_{ij} = ∫ λᵢ λⱼ: per triangle A/6 on the
    /// diagonal and A/12 off it. Its row sums are the barycentric dual areas Σ_{f∋v} A_f/3.
    ///
    /// # Errors
    /// [`DecError::NotATriangle`], [`DecError::DegenerateCell`].
    pub fn whitney_mass0(&self) -> Result<Operator<Form<D0, Primal>, Form<D2, Dual>>, DecError> {
        let t = self.triangles()?;
        let mut trip = Vec::with_capacity(9 * t.len());
        for f in 0..t.len() {
            let (area, _) = self.triangle_gram(&t, f)?;
            let c = t.corners(f);
            for i in 0..3 {
                for j in 0..3 {
                    trip.push((c[i] as usize, c[j] as usize, p1_mass(area, i, j)));
                }
            }
        }
        let n = self.num_cells(0);
        self.operator(Matrix::from_triplets(n, n, &trip)?)
    }

    /// The Whitney 2-form mass matrix M2 = diag(∫ W_f²) = diag(1/A_f) (the Whitney 2-form of
    /// a face is the density 1/A_f), which is the circumcentric ⋆₂.
    ///
    /// # Errors
    /// [`DecError::NotATriangle`], [`DecError::DegenerateCell`].
    pub fn whitney_mass2(&self) -> Result<Operator<Form<D2, Primal>, Form<D0, Dual>>, DecError> {
        let t = self.triangles()?;
        let mut d = Vec::with_capacity(t.len());
        for f in 0..t.len() {
            d.push(1.0 / self.triangle_gram(&t, f)?.0);
        }
        self.operator(Matrix::Diagonal(d))
    }
}

/// The Whitney forms of one tetrahedron with corners p₀ … p₃ (Bossavit 1988): λᵢ the
/// barycentric coordinates, W_{ij} = λᵢ∇λⱼ − λⱼ∇λᵢ on the edges, the face forms
/// W_{ijk} = 2(λᵢ ∇λⱼ×∇λₖ + λⱼ ∇λₖ×∇λᵢ + λₖ ∇λᵢ×∇λⱼ) as flux-density vectors, and the
/// volume form 1/V (V the signed volume ⅙ det[p₁−p₀, p₂−p₀, p₃−p₀]).
///
/// Local numbering: edges (0,1), (0,2), (0,3), (1,2), (1,3), (2,3), each oriented from the
/// lower to the higher local corner; faces (1,2,3), (0,2,3), (0,1,3), (0,1,2) (the face
/// opposite corner 0, 1, 2, 3), each oriented by its corner order, with area vector
/// ½ (p_j − p_i) × (p_k − p_i). The line integral of W_{ij} along [pᵢ, pⱼ] is 1 and 0 along
/// the other edges; the flux of W_{ijk} through [pᵢ, pⱼ, pₖ] is 1 and 0 through the others.
#[derive(Clone, Debug)]
pub struct WhitneyTet {
    /// The corners.
    pub coords: [[f64; 3]; 4],
    /// The signed volume.
    pub volume: f64,
    /// ∇λᵢ.
    pub grads: [[f64; 3]; 4],
}

/// The local edges of a tetrahedron in [`WhitneyTet`]'s order.
pub const TET_EDGES: [[usize; 2]; 6] = [[0, 1], [0, 2], [0, 3], [1, 2], [1, 3], [2, 3]];
/// The local faces of a tetrahedron in [`WhitneyTet`]'s order (face l is opposite corner l).
pub const TET_FACES: [[usize; 3]; 4] = [[1, 2, 3], [0, 2, 3], [0, 1, 3], [0, 1, 2]];

fn cross3(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

impl WhitneyTet {
    /// The tetrahedron with corners `coords`; `cell` names it in the error.
    ///
    /// # Errors
    /// [`DecError::DegenerateCell`] (k = 3) for a flat (or non-finite) tetrahedron.
    pub fn new(coords: [[f64; 3]; 4], cell: usize) -> Result<Self, DecError> {
        let e = [1, 2, 3].map(|i| sub(coords[i], coords[0]));
        // rows of E⁻¹ (E with columns eᵢ): (e₂×e₃, e₃×e₁, e₁×e₂) / det
        let c = [cross3(e[1], e[2]), cross3(e[2], e[0]), cross3(e[0], e[1])];
        let det = dot(e[0], c[0]);
        let scale = e.iter().map(|v| dot(*v, *v)).fold(0.0, f64::max).powf(1.5);
        if !(det.is_finite() && det.abs() > 1e-14 * scale) {
            return Err(DecError::DegenerateCell {
                k: 3,
                cell,
                volume: det / 6.0,
            });
        }
        let g1 = c[0].map(|x| x / det);
        let g2 = c[1].map(|x| x / det);
        let g3 = c[2].map(|x| x / det);
        let g0: [f64; 3] = std::array::from_fn(|k| -(g1[k] + g2[k] + g3[k]));
        Ok(WhitneyTet {
            coords,
            volume: det / 6.0,
            grads: [g0, g1, g2, g3],
        })
    }

    /// The Whitney 0-forms λᵢ at the point with barycentric coordinates `bary`.
    pub fn basis0(&self, bary: [f64; 4]) -> [f64; 4] {
        bary
    }

    /// The six edge forms W_{ij} = λᵢ∇λⱼ − λⱼ∇λᵢ at `bary`, in [`TET_EDGES`] order.
    pub fn basis1(&self, bary: [f64; 4]) -> [[f64; 3]; 6] {
        TET_EDGES.map(|[i, j]| {
            let mut w = [0.0; 3];
            axpy(&mut w, bary[i], self.grads[j]);
            axpy(&mut w, -bary[j], self.grads[i]);
            w
        })
    }

    /// The four face forms W_{ijk} (flux densities) at `bary`, in [`TET_FACES`] order.
    pub fn basis2(&self, bary: [f64; 4]) -> [[f64; 3]; 4] {
        let g = &self.grads;
        TET_FACES.map(|[i, j, k]| {
            let mut w = [0.0; 3];
            axpy(&mut w, 2.0 * bary[i], cross3(g[j], g[k]));
            axpy(&mut w, 2.0 * bary[j], cross3(g[k], g[i]));
            axpy(&mut w, 2.0 * bary[k], cross3(g[i], g[j]));
            w
        })
    }

    /// The volume form: the density 1/V (V signed, so the integral over the tetrahedron in
    /// its corner orientation is 1).
    pub fn basis3(&self) -> f64 {
        1.0 / self.volume
    }
}
