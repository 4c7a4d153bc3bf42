//! Non-orientable surfaces: the Möbius strip, the Klein bottle, the real projective plane.

use super::closed::{MAX_SUBDIVISIONS, icosphere_parts};
use super::{at_least, fits, invalid, larger, product, triangle_mesh};
use crate::{ComplexError, Embedded, SurfaceMesh};
use std::collections::HashSet;
use std::f64::consts::TAU;

/// The Klein bottle: the square [0, 1]² with its sides identified by (u, 0) ~ (u, 1) and
/// (0, v) ~ (1, 1 − v), triangulated on an n_u × n_v grid, drawn by the figure-8 immersion.
///
/// **Construction.** Vertex (i, j), 0 ≤ i < n_u, 0 ≤ j < n_v, is the point
/// (u, v) = (i/n_u, (j + ½)/n_v) of the square (the half-step offset makes the twisted
/// identification map grid points to grid points: (1, v_j) ~ (0, v_{n_v−1−j})). The grid
/// square (i, j) has corners a = (i, j), b = (i+1, j), c = (i+1, j+1), d = (i, j+1), where
/// j + 1 is taken mod n_v and, on the seam i + 1 = n_u, the point (n_u, j) means
/// (0, n_v − 1 − j); it is cut along its diagonal a–c. For n_u, n_v ≥ 3 this is a simplicial
/// surface (no two edges or faces with the same vertices, every vertex link a hexagon).
///
/// **Numbering.** Vertex (i, j) is `j + n_v·i`; the square (i, j) gives faces
/// `2(j + n_v·i)` = [a, b, c] and `2(j + n_v·i) + 1` = [a, c, d].
///
/// **Orientation.** Faces are oriented by the (u, v) frame of the square: coherent except
/// across the seam u = 0 ~ 1, where no coherent orientation exists.
///
/// **Positions.** The figure-8 immersion with θ = 2πu, φ = 2πv:
/// ρ = 3 + cos(θ/2) sin φ − sin(θ/2) sin 2φ, p = (ρ cos θ, ρ sin θ,
/// sin(θ/2) sin φ + cos(θ/2) sin 2φ), which satisfies p(1, v) = p(0, 1 − v). It intersects
/// itself along a circle, but no two vertices coincide and no face is degenerate.
///
/// **Counts.** n₀ = n_u·n_v, n₁ = 3·n_u·n_v, n₂ = 2·n_u·n_v; χ = 0, not orientable, no
/// boundary.
///
/// # Errors
/// [`ComplexError::InvalidParameter`] for n_u < 3 or n_v < 3 (which would repeat edges) or a
/// surface too large for 32-bit indices.
///
/// ```
/// use stokes_complex::{generators, CellComplex};
/// let k = generators::klein_bottle(8, 6).unwrap();
/// assert_eq!(k.cell_counts(), vec![48, 144, 96]);
/// assert!(!k.orientation().is_orientable());
/// assert!(k.boundary_loops().is_empty());
/// ```
pub fn klein_bottle(n_u: usize, n_v: usize) -> Result<Embedded<SurfaceMesh>, ComplexError> {
    let few = "at least 3 subdivisions are needed (fewer would repeat edges)";
    at_least("n_u", n_u, 3, few)?;
    at_least("n_v", n_v, 3, few)?;
    let (name, value) = larger(("n_u", n_u), ("n_v", n_v));
    fits(name, value, product(n_u, n_v, 6))?;
    let v = |i: usize, j: usize| -> u32 {
        let j = j % n_v;
        if i == n_u {
            (n_v - 1 - j) as u32
        } else {
            (j + n_v * i) as u32
        }
    };
    let mut positions = Vec::with_capacity(n_u * n_v);
    for i in 0..n_u {
        let theta = TAU * i as f64 / n_u as f64;
        let (sh, ch) = (theta / 2.0).sin_cos();
        for j in 0..n_v {
            let phi = TAU * (j as f64 + 0.5) / n_v as f64;
            let (s1, s2) = (phi.sin(), (2.0 * phi).sin());
            let rho = 3.0 + ch * s1 - sh * s2;
            positions.push([rho * theta.cos(), rho * theta.sin(), sh * s1 + ch * s2]);
        }
    }
    let mut tris = Vec::with_capacity(2 * n_u * n_v);
    for i in 0..n_u {
        for j in 0..n_v {
            let (a, b, c, d) = (v(i, j), v(i + 1, j), v(i + 1, j + 1), v(i, j + 1));
            tris.push([a, b, c]);
            tris.push([a, c, d]);
        }
    }
    triangle_mesh(&tris, positions)
}

/// The Möbius strip: the strip [0, 1] × [−½, ½] with (0, w) ~ (1, −w), triangulated on an
/// n_long × n_wide grid.
///
/// **Construction.** Vertex (i, k), 0 ≤ i < n_long, 0 ≤ k ≤ n_wide, is the point
/// (u, w) = (i/n_long, k/n_wide − ½). The grid square (i, k) has corners a = (i, k),
/// b = (i+1, k), c = (i+1, k+1), d = (i, k+1), where on the seam i + 1 = n_long the point
/// (n_long, k) means (0, n_wide − k); it is cut along its diagonal a–c.
///
/// **Numbering.** Vertex (i, k) is `k + (n_wide+1)·i`; the square (i, k) gives faces
/// `2(k + n_wide·i)` = [a, b, c] and `2(k + n_wide·i) + 1` = [a, c, d].
///
/// **Orientation.** By the (u, w) frame: coherent except across the seam.
///
/// **Positions.** With θ = 2πu: ((1 + w cos(θ/2)) cos θ, (1 + w cos(θ/2)) sin θ,
/// w sin(θ/2)), an embedding (centre circle of radius 1, width 1).
///
/// **Counts.** n₀ = n_long·(n_wide + 1), n₁ = n_long·(3·n_wide + 1), n₂ = 2·n_long·n_wide;
/// χ = 0, not orientable, one boundary loop of 2·n_long edges (the two sides k = 0 and
/// k = n_wide joined through the seam).
///
/// # Errors
/// [`ComplexError::InvalidParameter`] for n_long < 3, n_wide = 0, or a strip too large for
/// 32-bit indices.
pub fn mobius_strip(n_long: usize, n_wide: usize) -> Result<Embedded<SurfaceMesh>, ComplexError> {
    at_least(
        "n_long",
        n_long,
        3,
        "at least 3 subdivisions are needed (fewer would repeat edges)",
    )?;
    at_least("n_wide", n_wide, 1, "at least one row of squares is needed")?;
    let (name, value) = larger(("n_long", n_long), ("n_wide", n_wide));
    fits(name, value, product(n_long, n_wide, 6))?;
    let row = n_wide + 1;
    let v = |i: usize, k: usize| -> u32 {
        if i == n_long {
            (n_wide - k) as u32
        } else {
            (k + row * i) as u32
        }
    };
    let mut positions = Vec::with_capacity(n_long * row);
    for i in 0..n_long {
        let theta = TAU * i as f64 / n_long as f64;
        let (sh, ch) = (theta / 2.0).sin_cos();
        for k in 0..row {
            let w = k as f64 / n_wide as f64 - 0.5;
            let rho = 1.0 + w * ch;
            positions.push([rho * theta.cos(), rho * theta.sin(), w * sh]);
        }
    }
    let mut tris = Vec::with_capacity(2 * n_long * n_wide);
    for i in 0..n_long {
        for k in 0..n_wide {
            let (a, b, c, d) = (v(i, k), v(i + 1, k), v(i + 1, k + 1), v(i, k + 1));
            tris.push([a, b, c]);
            tris.push([a, c, d]);
        }
    }
    triangle_mesh(&tris, positions)
}

/// A complex number, for the Boy surface map.
#[derive(Clone, Copy)]
struct Cx(f64, f64);

impl Cx {
    fn add(self, o: Cx) -> Cx {
        Cx(self.0 + o.0, self.1 + o.1)
    }
    fn mul(self, o: Cx) -> Cx {
        Cx(self.0 * o.0 - self.1 * o.1, self.0 * o.1 + self.1 * o.0)
    }
    fn scale(self, s: f64) -> Cx {
        Cx(self.0 * s, self.1 * s)
    }
    fn conj(self) -> Cx {
        Cx(self.0, -self.1)
    }
    fn norm2(self) -> f64 {
        self.0 * self.0 + self.1 * self.1
    }
}

/// Boy's surface (the Bryant–Kusner parametrisation), an immersion of RP² in R³, evaluated
/// at the class of the unit vector `p` (p and −p give the same point).
///
/// With w in the closed unit disk, D = w⁶ + √5 w³ − 1:
/// g₁ = −3/2 Im(w(1 − w⁴)/D), g₂ = −3/2 Re(w(1 + w⁴)/D), g₃ = Im((1 + w⁶)/D) − 1/2 and the
/// point is g/|g|². Written as |D|² h/|h|² with h = |D|² g (polynomial in w), which stays
/// finite where D = 0. The hemisphere z ≥ 0 is mapped to the disk by stereographic
/// projection from the south pole, w = (x + iy)/(1 + z).
pub(super) fn boy(p: [f64; 3]) -> [f64; 3] {
    let p = if p[2] < 0.0 { p.map(|x| -x) } else { p };
    let w = Cx(p[0] / (1.0 + p[2]), p[1] / (1.0 + p[2]));
    let w3 = w.mul(w).mul(w);
    let w4 = w3.mul(w);
    let w6 = w3.mul(w3);
    let one = Cx(1.0, 0.0);
    let d = w6.add(w3.scale(5f64.sqrt())).add(Cx(-1.0, 0.0));
    let dd = d.norm2();
    let dc = d.conj();
    let h1 = -1.5 * w.mul(one.add(w4.scale(-1.0))).mul(dc).1;
    let h2 = -1.5 * w.mul(one.add(w4)).mul(dc).0;
    let h3 = one.add(w6).mul(dc).1 - 0.5 * dd;
    let hh = h1 * h1 + h2 * h2 + h3 * h3;
    [h1 * dd / hh, h2 * dd / hh, h3 * dd / hh]
}

/// The real projective plane: the minimal 6-vertex, 10-triangle triangulation (the
/// hemi-icosahedron) and its 1→4 subdivisions, drawn on Boy's surface.
///
/// **Construction.** The quotient of [`icosphere`](super::icosphere)`(subdivisions)` by the
/// antipodal map x ↦ −x (which maps its vertices, edges and faces to vertices, edges and
/// faces): each pair of antipodal vertices becomes one vertex, each pair of antipodal faces one
/// face. For subdivisions = 0 this is the hemi-icosahedron, the unique 6-vertex
/// triangulation of RP²; for s > 0 it is the s-fold 1→4 subdivision of it.
///
/// **Numbering.** Vertices in order of the lower-numbered icosphere vertex of each antipodal
/// pair; faces in the order of the first icosphere face of each antipodal pair, with that
/// face's vertex order.
///
/// **Positions.** The Bryant–Kusner parametrisation of Boy's surface, an immersion of RP² in R³
/// (it intersects itself, but no face is degenerate), evaluated at the point of each pair on
/// the upper hemisphere.
///
/// **Counts.** With s = subdivisions: n₀ = 5·4ˢ + 1, n₁ = 15·4ˢ, n₂ = 10·4ˢ; χ = 1, not
/// orientable, no boundary.
///
/// # Errors
/// [`ComplexError::InvalidParameter`] for more than 9 subdivisions.
///
/// ```
/// use stokes_complex::{generators, CellComplex};
/// let p = generators::projective_plane(2).unwrap();
/// assert_eq!(p.cell_counts(), vec![81, 240, 160]);
/// assert_eq!(p.euler_characteristic(), 1);
/// assert!(!p.orientation().is_orientable());
/// ```
pub fn projective_plane(subdivisions: u32) -> Result<Embedded<SurfaceMesh>, ComplexError> {
    if subdivisions > MAX_SUBDIVISIONS {
        return Err(invalid(
            "subdivisions",
            subdivisions,
            "at most 9 subdivisions are supported (10·4⁹ faces)",
        ));
    }
    let (sphere, tris, antipode) = icosphere_parts(subdivisions);
    let mut class = vec![u32::MAX; sphere.len()];
    let mut positions = Vec::with_capacity(sphere.len() / 2);
    for v in 0..sphere.len() {
        if class[v] != u32::MAX {
            continue;
        }
        let a = antipode[v] as usize;
        let id = positions.len() as u32;
        class[v] = id;
        class[a] = id;
        positions.push(boy(sphere[v]));
    }
    let mut seen = HashSet::with_capacity(tris.len() / 2);
    let mut faces = Vec::with_capacity(tris.len() / 2);
    for t in &tris {
        let f = t.map(|v| class[v as usize]);
        let mut key = f;
        key.sort_unstable();
        if seen.insert(key) {
            faces.push(f);
        }
    }
    triangle_mesh(&faces, positions)
}
