//! Weighted (power) duals: the orthogonal dual of a weighted triangulation (de Goes, Memari,
//! Mullen, Desbrun, "Weighted triangulations for geometry processing", ACM TOG 33(3), 2014;
//! Glickenstein, "Geometric triangulations and discrete Laplacians on manifolds", 2005).
//!
//! Every vertex `i` carries a weight `wᵢ`, and the **power distance** of a point `x` to it is
//! `π_i(x) = |x − pᵢ|² − wᵢ` (the power-diagram convention: a larger weight makes the vertex's
//! dual cell larger; `wᵢ = rᵢ²` for a circle of radius `rᵢ`). The dual vertex of a simplex σ
//! is its **weighted circumcentre** `c_σ`: the point of the affine hull of σ with equal power
//! distance to all vertices of σ. Adding one constant to every weight changes no centre, and
//! zero weights give the circumcentres, so [`Weighted`] with zero weights is
//! [`Circumcentric`](crate::Circumcentric).

use crate::DecError;
use crate::dual::{
    Center, DualStructure, V, Volumes, det, dot, simplicial_volumes, sub, triangle_edges,
};
use crate::geometry::Geometry;
use stokes_complex::{CellComplex, CellShape, Embedding};

/// The weighted-circumcentric (power, orthogonal) dual of a simplicial complex whose vertex
/// `i` has weight `wᵢ`: the power distance of a point `x` to vertex `i` is
/// `|x − pᵢ|² − wᵢ` (the power-diagram convention, `wᵢ = rᵢ²` for a circle of radius `rᵢ`: a
/// larger weight enlarges the vertex's dual cell). The dual vertex of a simplex is its
/// weighted circumcentre, the point of its affine hull with equal power distance to all its
/// vertices ([`weighted_circumcenter`]); adding one constant to every weight changes nothing,
/// and zero weights give the [`Circumcentric`](crate::Circumcentric) dual exactly. References:
/// de Goes, Memari, Mullen, Desbrun, "Weighted triangulations for geometry processing", ACM
/// TOG 33(3), 2014; Glickenstein, "Geometric triangulations and discrete Laplacians on
/// manifolds", 2005.
///
/// Dual volumes are built exactly like the circumcentric ones, with the weighted circumcentres
/// in place of the circumcentres: the dual volume of a k-simplex σ is the sum over the flags
/// σ = σₖ ⊂ σₖ₊₁ ⊂ … ⊂ σₙ of Πⱼ hⱼ / (n−k)!, where hⱼ is the **signed** distance from the
/// weighted circumcentre of σⱼ to that of σⱼ₊₁ (positive towards the vertex of σⱼ₊₁ not in
/// σⱼ; the segment is orthogonal to σⱼ because both centres have equal power to the vertices
/// of σⱼ). The centre of a vertex is the vertex itself. The diagonal Hodge stars are then
/// ⋆ₖ = diag(|⋆σ| / |σ|) in every degree; dual cells of boundary simplices are clipped to the
/// complex, as for the circumcentric dual.
///
/// On a triangle `t = (i, j, k)` (de Goes et al. 2014), the weighted centre of edge ij
/// lies at the signed distance `d_ij = (|e_ij|² + wᵢ − wⱼ) / (2|e_ij|)` from `i` along the
/// edge, and the weighted circumcentre of `t` at the signed distance
///
/// `h_ij = |e_ij| cot θ_k / 2 + (cot θ_j (wᵢ − w_k) + cot θ_i (wⱼ − w_k)) / (2|e_ij|)`
///
/// from the line of `e_ij` (positive on the side of `k`; θ the interior angles). Hence, on a
/// triangle mesh, `⋆₁[e] = Σₜ h_e(t) / |e|` (at zero weights the cotangent weight
/// ½(cot α + cot β)) and `⋆₀[i] = Σₜ Σ_{edges ij of t} d_ij h_ij / 2`, the signed area of the
/// power cell of `i` (`Σᵢ ⋆₀[i]` is the total area for every choice of weights). These are
/// computed in one pass from the edge lengths; [`weighted_reference`] is the flag sum on any
/// simplicial complex (used for tetrahedral meshes, and as the oracle of the triangle path).
///
/// Dual volumes may be negative (a weighted circumcentre outside its simplex), exactly as in
/// the circumcentric case; nothing is clamped.
///
/// ```
/// use stokes_complex::generators;
/// use stokes_dec::{Calculus, Circumcentric, DualStructure, Dim2, Weighted};
/// let sphere = generators::icosphere(2).unwrap();
/// let w = Weighted::new(vec![0.0; 162]).unwrap();
/// let (a, b) = (w.volumes(&sphere).unwrap(), Circumcentric.volumes(&sphere).unwrap());
/// let (sa, sb) = (a.dual[1].as_ref().unwrap(), b.dual[1].as_ref().unwrap());
/// assert!(sa.iter().zip(sb).all(|(x, y)| (x - y).abs() < 1e-14));
/// // weights enlarge power cells: vertex 0's dual area grows with its weight
/// let mut weights = vec![0.0; 162];
/// weights[0] = 0.01;
/// let c = Weighted::new(weights).unwrap().volumes(&sphere).unwrap();
/// assert!(c.dual[0].as_ref().unwrap()[0] > b.dual[0].as_ref().unwrap()[0]);
/// let calc = Calculus::<_, Dim2>::with_dual(&sphere, w).unwrap();
/// assert_eq!(calc.dual_name(), "weighted");
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct Weighted {
    weights: Vec<f64>,
}

impl Weighted {
    /// The weighted dual with weight `weights[i]` at vertex `i` (power distance
    /// `|x − pᵢ|² − wᵢ`, in squared length units). The count is checked against the complex
    /// when the volumes are computed.
    ///
    /// # Errors
    /// [`DecError::NonFinite`] (`what: "vertex weights"`, the vertex) for a NaN or infinite
    /// weight.
    pub fn new(weights: Vec<f64>) -> Result<Self, DecError> {
        if let Some(i) = weights.iter().position(|w| !w.is_finite()) {
            return Err(DecError::NonFinite {
                what: "vertex weights",
                index: i,
            });
        }
        Ok(Weighted { weights })
    }

    /// The weights, by vertex.
    pub fn weights(&self) -> &[f64] {
        &self.weights
    }

    fn check_count(&self, g: &dyn Geometry) -> Result<(), DecError> {
        if self.weights.len() != g.num_cells(0) {
            return Err(DecError::LengthMismatch {
                what: "vertex weights",
                expected: g.num_cells(0),
                got: self.weights.len(),
            });
        }
        Ok(())
    }

    /// The weighted circumcentre of every top simplex of an embedded simplicial complex, in
    /// the embedding's coordinates: the dual vertices of this dual structure (see
    /// [`weighted_circumcenter`]).
    ///
    /// # Errors
    /// [`DecError::LengthMismatch`] if the weights are not one per vertex;
    /// [`DecError::DegenerateCell`] for a top simplex whose vertices are affinely dependent
    /// (naming it, with volume 0).
    pub fn dual_vertices<C: CellComplex + Embedding + ?Sized>(
        &self,
        mesh: &C,
    ) -> Result<Vec<[f64; 3]>, DecError> {
        if self.weights.len() != mesh.num_cells(0) {
            return Err(DecError::LengthMismatch {
                what: "vertex weights",
                expected: mesh.num_cells(0),
                got: self.weights.len(),
            });
        }
        let n = mesh.dim();
        (0..mesh.num_cells(n))
            .map(|t| {
                let vs = mesh.cell_vertices(n, t);
                let pts: Vec<V> = vs
                    .iter()
                    .map(|&v| mesh.vertex_position(v as usize))
                    .collect();
                let w: Vec<f64> = vs.iter().map(|&v| self.weights[v as usize]).collect();
                weighted_circumcenter(&pts, &w).ok_or(DecError::DegenerateCell {
                    k: n,
                    cell: t,
                    volume: 0.0,
                })
            })
            .collect()
    }
}

/// The weighted circumcentre of `points` (1 to 4 points in R³) with weights `weights`: the
/// point `c = p₀ + Σᵢ aᵢ (pᵢ − p₀)` of their affine hull with equal power distance
/// `|c − pᵢ|² − wᵢ` to all of them, i.e. the solution of the Gram system
/// `Σⱼ (eᵢ·eⱼ) aⱼ = (|eᵢ|² + w₀ − wᵢ)/2`, `eᵢ = pᵢ − p₀`.
///
/// Returns `None` for affinely dependent points (a singular Gram matrix), for more than four
/// points, or if the lengths of the two slices differ.
///
/// ```
/// use stokes_dec::weighted_circumcenter;
/// // equal weights: the circumcentre; a heavier vertex pushes the centre away from itself
/// let c = weighted_circumcenter(&[[0.0, 0.0, 0.0], [2.0, 0.0, 0.0]], &[0.0, 0.0]).unwrap();
/// assert_eq!(c, [1.0, 0.0, 0.0]);
/// let c = weighted_circumcenter(&[[0.0, 0.0, 0.0], [2.0, 0.0, 0.0]], &[1.0, 0.0]).unwrap();
/// assert_eq!(c, [1.25, 0.0, 0.0]); // (|e|² + w₀ − w₁)/(2|e|) = 5/4
/// ```
pub fn weighted_circumcenter(points: &[[f64; 3]], weights: &[f64]) -> Option<[f64; 3]> {
    if points.is_empty() || points.len() > 4 || points.len() != weights.len() {
        return None;
    }
    let m = points.len() - 1;
    let e: Vec<V> = points[1..].iter().map(|&p| sub(p, points[0])).collect();
    let mut g = [[0.0; 3]; 3];
    let mut r = [0.0; 3];
    for i in 0..m {
        for j in 0..m {
            g[i][j] = dot(e[i], e[j]);
        }
        r[i] = 0.5 * (g[i][i] + weights[0] - weights[i + 1]);
    }
    let d = det(&g, m);
    if !(d.abs() > 0.0) || !d.is_finite() {
        return None;
    }
    let mut c = points[0];
    for col in 0..m {
        let mut gc = g;
        for row in 0..m {
            gc[row][col] = r[row];
        }
        let a = det(&gc, m) / d;
        for x in 0..3 {
            c[x] += a * e[col][x];
        }
    }
    Some(c)
}

/// The weighted-circumcentric volumes of any simplicial complex (dimension ≤ 3) by the flag
/// sum of [`Weighted`]'s definition, each top simplex placed from its edge lengths: the slow,
/// obviously correct oracle for the triangle fast path, and the path used in dimensions 1
/// and 3.
///
/// # Errors
/// [`DecError::LengthMismatch`] if `weights` is not one per vertex; [`DecError::NonFinite`]
/// for a non-finite weight; [`DecError::InvalidMetric`] for a simplex its lengths cannot
/// realise; [`DecError::Unsupported`] for a complex whose cells are not simplices.
pub fn weighted_reference(g: &dyn Geometry, weights: &[f64]) -> Result<Volumes, DecError> {
    let w = Weighted::new(weights.to_vec())?;
    w.check_count(g)?;
    if g.cell_shape() != CellShape::Simplex {
        return Err(unsupported(g));
    }
    simplicial_volumes(g, Center::Weighted(weights))
}

fn unsupported(g: &dyn Geometry) -> DecError {
    DecError::Unsupported {
        operator: "Hodge star".into(),
        dual: "weighted".into(),
        reason: format!(
            "weighted duals are defined on simplicial complexes; this one has {:?} cells",
            g.cell_shape()
        ),
    }
}

/// One triangle of a triangle mesh as the weighted-dual formulas see it: its corners, the
/// edge opposite each corner, the lengths of those edges, its area and the cotangents of its
/// interior angles (corner `c` has angle θ_c, opposite edge `opp[c]` of length `l[c]`).
#[derive(Clone, Copy, Debug)]
pub(crate) struct Corners {
    pub(crate) vtx: [usize; 3],
    pub(crate) opp: [usize; 3],
    pub(crate) l: [f64; 3],
    pub(crate) area: f64,
    pub(crate) cot: [f64; 3],
}

/// The [`Corners`] of every triangle of `g` from its edge lengths (area and cotangents by
/// [`crate::triangle`]). Errors name the triangle: not a triangle
/// ([`DecError::Unsupported`] for the dual called `dual`), or lengths that violate the triangle
/// inequality ([`DecError::InvalidMetric`]).
pub(crate) fn triangle_corners(g: &dyn Geometry, dual: &str) -> Result<Vec<Corners>, DecError> {
    let (ne, nf) = (g.num_cells(1), g.num_cells(2));
    let d1 = g.boundary(1)?;
    let d2 = g.boundary(2)?;
    let len: Vec<f64> = (0..ne).map(|e| g.edge_length(e)).collect();
    let ends = |e: usize| {
        let mut it = d1.column(e);
        let a = it.next().map_or(usize::MAX, |x| x.0);
        let b = it.next().map_or(usize::MAX, |x| x.0);
        [a, b]
    };
    let mut out = Vec::with_capacity(nf);
    for t in 0..nf {
        let es = triangle_edges(d2, t, dual)?;
        // vertices vtx[c] and the edge opp[c] opposite each
        let [a, b] = ends(es[0]);
        let [p, q] = ends(es[1]);
        let c = if p == a || p == b { q } else { p };
        let vtx = [a, b, c];
        let mut opp = [usize::MAX; 3];
        for &e in &es {
            let [x, y] = ends(e);
            if let Some(corner) = (0..3).find(|&i| vtx[i] != x && vtx[i] != y) {
                opp[corner] = e;
            }
        }
        if opp.contains(&usize::MAX) || vtx.contains(&usize::MAX) {
            return Err(DecError::InvalidMetric { simplex: t, dim: 2 });
        }
        let l = [len[opp[0]], len[opp[1]], len[opp[2]]];
        let area =
            crate::triangle::area(l).ok_or(DecError::InvalidMetric { simplex: t, dim: 2 })?;
        let cot = crate::triangle::cotangents_with_area(l, area);
        out.push(Corners {
            vtx,
            opp,
            l,
            area,
            cot,
        });
    }
    Ok(out)
}

/// The triangle-mesh fast path: de Goes et al.'s closed forms for `h_ij` and `d_ij`.
fn triangle_weighted(g: &dyn Geometry, w: &[f64]) -> Result<Volumes, DecError> {
    let (nv, ne, nf) = (g.num_cells(0), g.num_cells(1), g.num_cells(2));
    let len: Vec<f64> = (0..ne).map(|e| g.edge_length(e)).collect();
    let mut area = vec![0.0; nf];
    let mut dual0 = vec![0.0; nv];
    let mut dual1 = vec![0.0; ne];
    for (t, tri) in triangle_corners(g, "weighted")?.into_iter().enumerate() {
        let Corners {
            vtx,
            opp,
            l,
            area: at,
            cot,
        } = tri;
        area[t] = at;
        let l2 = [l[0] * l[0], l[1] * l[1], l[2] * l[2]];
        let wt = [w[vtx[0]], w[vtx[1]], w[vtx[2]]];
        // h[k]: signed distance from the weighted circumcentre to the edge opposite corner k
        let mut h = [0.0; 3];
        for k in 0..3 {
            let (i, j) = ((k + 1) % 3, (k + 2) % 3);
            h[k] = 0.5 * l[k] * cot[k]
                + (cot[j] * (wt[i] - wt[k]) + cot[i] * (wt[j] - wt[k])) / (2.0 * l[k]);
            dual1[opp[k]] += h[k];
        }
        // vertex i: the two triangles (i, centre of edge ij, c) and (i, centre of ik, c)
        for i in 0..3 {
            let (j, k) = ((i + 1) % 3, (i + 2) % 3);
            let d_ij = (l2[k] + wt[i] - wt[j]) / (2.0 * l[k]); // edge ij is opposite k
            let d_ik = (l2[j] + wt[i] - wt[k]) / (2.0 * l[j]);
            dual0[vtx[i]] += 0.5 * (d_ij * h[k] + d_ik * h[j]);
        }
    }
    Ok(Volumes {
        primal: vec![vec![1.0; nv], len, area],
        dual: vec![Some(dual0), Some(dual1), Some(vec![1.0; nf])],
    })
}

impl DualStructure for Weighted {
    fn name(&self) -> &str {
        "weighted"
    }
    fn volumes(&self, g: &dyn Geometry) -> Result<Volumes, DecError> {
        self.check_count(g)?;
        match g.cell_shape() {
            CellShape::Simplex if g.dim() == 2 => triangle_weighted(g, &self.weights),
            CellShape::Simplex => simplicial_volumes(g, Center::Weighted(&self.weights)),
            _ => Err(unsupported(g)),
        }
    }
}
