//! Dual structures: where the dual cells are, and so every Hodge star. A plugin point: the
//! built-in duals implement [`DualStructure`], and so can a user's own.

use crate::DecError;
use crate::geometry::{Geometry, local_simplex};
use crate::weighted::weighted_circumcenter;
use stokes_complex::CellShape;

/// Primal volumes |σ| and dual volumes |⋆σ| of every cell, by degree.
///
/// The diagonal Hodge star on primal k-forms is ⋆ₖ = diag(|⋆σ| / |σ|). `dual[k]` is `None`
/// where the structure does not define dual volumes in degree k (the mixed Voronoi dual
/// defines only vertex areas).
#[derive(Clone, Debug, PartialEq)]
pub struct Volumes {
    /// `primal[k][i]`: the k-volume of k-cell i (1 for vertices).
    pub primal: Vec<Vec<f64>>,
    /// `dual[k][i]`: the (n−k)-volume of the dual cell of k-cell i (1 for top cells).
    pub dual: Vec<Option<Vec<f64>>>,
}

/// A choice of dual cells. Every Hodge star, codifferential and Laplacian of a
/// [`Calculus`](crate::Calculus) is computed from the [`Volumes`] its dual structure
/// returns, so implementing this trait is all it takes to add a discretisation.
///
/// ```
/// use stokes_dec::{DualStructure, Geometry, Volumes, DecError, Circumcentric, Calculus, Dim2, D0};
/// /// The circumcentric dual with every dual volume doubled.
/// struct Doubled;
/// impl DualStructure for Doubled {
///     fn name(&self) -> &str { "doubled" }
///     fn volumes(&self, g: &dyn Geometry) -> Result<Volumes, DecError> {
///         let mut v = Circumcentric.volumes(g)?;
///         for d in v.dual.iter_mut().flatten() { d.iter_mut().for_each(|x| *x *= 2.0); }
///         Ok(v)
///     }
/// }
/// let sphere = stokes_complex::generators::icosphere(1).unwrap();
/// let a = Calculus::<_, Dim2>::new(&sphere).unwrap();
/// let b = Calculus::<_, Dim2>::with_dual(&sphere, Doubled).unwrap();
/// let (sa, sb) = (a.star::<D0>().unwrap(), b.star::<D0>().unwrap());
/// assert!((sb.matrix().diagonal().unwrap()[0] - 2.0 * sa.matrix().diagonal().unwrap()[0]).abs() < 1e-12);
/// ```
pub trait DualStructure: Send + Sync {
    /// A short name for messages ("circumcentric").
    fn name(&self) -> &str;
    /// The primal and dual volumes of every cell of `g`.
    ///
    /// # Errors
    /// Whatever prevents computing them: an invalid metric, an unsupported cell shape.
    fn volumes(&self, g: &dyn Geometry) -> Result<Volumes, DecError>;
}

/// A shared dual structure is one (so a `Arc<dyn DualStructure>` chosen at run time can be
/// handed to [`Calculus::with_dual`](crate::Calculus::with_dual)).
impl<T: DualStructure + ?Sized> DualStructure for std::sync::Arc<T> {
    fn name(&self) -> &str {
        (**self).name()
    }
    fn volumes(&self, g: &dyn Geometry) -> Result<Volumes, DecError> {
        (**self).volumes(g)
    }
}

/// The circumcentric (Voronoi) dual: dual vertices at circumcentres, dual cells of boundary
/// cells clipped to the complex, **signed** volumes (a circumcentre outside its simplex
/// contributes negatively, as in PyDEC). On triangle meshes ⋆₁ is the cotangent formula
/// ½(cot α + cot β) and ⋆₀ the signed Voronoi area; on pixel and voxel grids it is the
/// dual grid (|⋆σ| = (number of top cells containing σ)·(h/2)ⁿ⁻ᵏ).
///
/// Computed per top simplex from edge lengths alone: the dual volume of a k-simplex σ is the
/// sum over flags σ = σₖ ⊂ σₖ₊₁ ⊂ … ⊂ σₙ of Πⱼ hⱼ / (n−k)!, hⱼ the signed distance from the
/// circumcentre of σⱼ to that of σⱼ₊₁ (positive towards the vertex of σⱼ₊₁ not in σⱼ).
#[derive(Clone, Copy, Debug, Default)]
pub struct Circumcentric;

/// The barycentric dual: dual vertices at barycentres. Its dual volumes are unsigned (always
/// positive): the dual cell of σ is measured projected onto the orthogonal complement of σ
/// (so that ⋆ measures flux through σ). ⋆₀ is the lumped mass Σ|t|/(n+1); on triangles
/// ⋆₁ = Σₜ 2|t| / (3|e|²).
#[derive(Clone, Copy, Debug, Default)]
pub struct Barycentric;

/// The mixed Voronoi vertex areas of Meyer, Desbrun, Schröder and Barr (2003) — libigl's
/// `MASSMATRIX_TYPE_VORONOI`: per triangle, the Voronoi areas if it is not obtuse, otherwise
/// |t|/2 at the obtuse corner and |t|/4 at the others. Defines ⋆₀ (the mass matrix) only,
/// on triangle surfaces and cubical complexes.
#[derive(Clone, Copy, Debug, Default)]
pub struct MixedVoronoi;

pub(crate) type V = [f64; 3];
pub(crate) fn sub(a: V, b: V) -> V {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}
pub(crate) fn dot(a: V, b: V) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

/// det of a small symmetric Gram matrix (size ≤ 3).
pub(crate) fn det(g: &[[f64; 3]; 3], m: usize) -> f64 {
    match m {
        0 => 1.0,
        1 => g[0][0],
        2 => g[0][0] * g[1][1] - g[0][1] * g[1][0],
        _ => {
            g[0][0] * (g[1][1] * g[2][2] - g[1][2] * g[2][1])
                - g[0][1] * (g[1][0] * g[2][2] - g[1][2] * g[2][0])
                + g[0][2] * (g[1][0] * g[2][1] - g[1][1] * g[2][0])
        }
    }
}

pub(crate) fn factorial(m: usize) -> f64 {
    (1..=m).map(|i| i as f64).product()
}

/// The points of a face (mask) of a local simplex.
fn face_points(coords: &[V], mask: usize) -> Vec<V> {
    (0..coords.len())
        .filter(|i| mask >> i & 1 == 1)
        .map(|i| coords[i])
        .collect()
}

/// The m-volume of the simplex spanned by `pts` (m + 1 points).
fn simplex_volume(pts: &[V]) -> f64 {
    let m = pts.len() - 1;
    let e: Vec<V> = pts[1..].iter().map(|&p| sub(p, pts[0])).collect();
    let mut g = [[0.0; 3]; 3];
    for i in 0..m {
        for j in 0..m {
            g[i][j] = dot(e[i], e[j]);
        }
    }
    det(&g, m).max(0.0).sqrt() / factorial(m)
}

/// Solves the small system g·a = r (size m ≤ 3) by Cramer's rule.
fn solve_small(g: &[[f64; 3]; 3], r: &[f64; 3], m: usize) -> [f64; 3] {
    let d = det(g, m);
    let mut a = [0.0; 3];
    for c in 0..m {
        let mut gc = *g;
        for row in 0..m {
            gc[row][c] = r[row];
        }
        a[c] = det(&gc, m) / d;
    }
    a
}

/// The circumcentre of the points (within their affine hull).
fn circumcenter(pts: &[V]) -> V {
    let m = pts.len() - 1;
    if m == 0 {
        return pts[0];
    }
    let e: Vec<V> = pts[1..].iter().map(|&p| sub(p, pts[0])).collect();
    let mut g = [[0.0; 3]; 3];
    let mut r = [0.0; 3];
    for i in 0..m {
        for j in 0..m {
            g[i][j] = dot(e[i], e[j]);
        }
        r[i] = 0.5 * g[i][i];
    }
    let a = solve_small(&g, &r, m);
    let mut c = pts[0];
    for i in 0..m {
        for x in 0..3 {
            c[x] += a[i] * e[i][x];
        }
    }
    c
}

fn barycenter(pts: &[V]) -> V {
    let n = pts.len() as f64;
    let mut c = [0.0; 3];
    for p in pts {
        for x in 0..3 {
            c[x] += p[x] / n;
        }
    }
    c
}

/// Projects `v` onto the orthogonal complement of the span of `basis` (Gram–Schmidt).
fn project_out(v: V, ortho: &[V]) -> V {
    let mut w = v;
    for u in ortho {
        let c = dot(w, *u);
        for x in 0..3 {
            w[x] -= c * u[x];
        }
    }
    w
}

fn orthonormal(vs: &[V]) -> Vec<V> {
    let mut out: Vec<V> = Vec::new();
    for &v in vs {
        let w = project_out(v, &out);
        let n = dot(w, w).sqrt();
        if n > 0.0 {
            out.push([w[0] / n, w[1] / n, w[2] / n]);
        }
    }
    out
}

/// The centre placed in every face of a top simplex by [`simplicial_volumes`].
#[derive(Clone, Copy, PartialEq)]
pub(crate) enum Center<'a> {
    Circum,
    Bary,
    /// The weighted circumcentre ([`weighted_circumcenter`]) of the vertex weights, one per
    /// vertex; a face without one is [`DecError::InvalidMetric`] for its top simplex.
    Weighted(&'a [f64]),
}

/// Primal and dual volumes of a simplicial complex with circumcentric, barycentric or
/// weighted-circumcentric duals, by the flag sum: the circumcentric kinds (plain and
/// weighted) sum signed products of centre-to-centre heights along the flags, the
/// barycentric kind the volumes of the flag simplices.
pub(crate) fn simplicial_volumes(g: &dyn Geometry, center: Center) -> Result<Volumes, DecError> {
    let n = g.dim();
    let mut primal: Vec<Vec<f64>> = (0..=n).map(|k| vec![f64::NAN; g.num_cells(k)]).collect();
    let mut dual: Vec<Vec<f64>> = (0..=n).map(|k| vec![0.0; g.num_cells(k)]).collect();
    primal[0].fill(1.0);
    let full = (1usize << (n + 1)) - 1;
    for t in 0..g.num_cells(n) {
        let ls = local_simplex(g, n, t)?;
        let mut centers: Vec<V> = vec![[0.0; 3]; full + 1];
        for (m, c) in centers.iter_mut().enumerate().skip(1) {
            let p = face_points(&ls.coords, m);
            *c = match center {
                Center::Circum => circumcenter(&p),
                Center::Bary => barycenter(&p),
                Center::Weighted(w) => {
                    let ws: Vec<f64> = (0..=n)
                        .filter(|i| m >> i & 1 == 1)
                        .map(|i| w[ls.face_index[1 << i]])
                        .collect();
                    weighted_circumcenter(&p, &ws)
                        .ok_or(DecError::InvalidMetric { simplex: t, dim: n })?
                }
            };
        }
        for m in 1..=full {
            let k = (m as u32).count_ones() as usize - 1;
            if k > 0 {
                let idx = ls.face_index[m];
                if primal[k][idx].is_nan() {
                    primal[k][idx] = simplex_volume(&face_points(&ls.coords, m));
                }
            }
        }
        // flags from the top down: remove one vertex at a time
        let mut stack: Vec<Vec<usize>> = vec![vec![full]];
        while let Some(chain) = stack.pop() {
            let last = *chain.last().expect("non-empty chain");
            let k = (last as u32).count_ones() as usize - 1;
            let contribution = match center {
                Center::Circum | Center::Weighted(_) => {
                    let mut prod = 1.0;
                    // chain[0] = top ⊃ chain[1] ⊃ … ⊃ last
                    for w in chain.windows(2) {
                        let (big, small) = (w[0], w[1]);
                        let opp = (big & !small).trailing_zeros() as usize;
                        let v = sub(centers[big], centers[small]);
                        let h = dot(v, v).sqrt();
                        let s = dot(v, sub(ls.coords[opp], centers[small]));
                        prod *= if s < 0.0 { -h } else { h };
                    }
                    prod / factorial(n - k)
                }
                Center::Bary => {
                    let pts = face_points(&ls.coords, last);
                    let span: Vec<V> = pts[1..].iter().map(|&p| sub(p, pts[0])).collect();
                    let ortho = orthonormal(&span);
                    let vs: Vec<V> = chain[..chain.len() - 1]
                        .iter()
                        .map(|&m| project_out(sub(centers[m], centers[last]), &ortho))
                        .collect();
                    let mut gm = [[0.0; 3]; 3];
                    for i in 0..vs.len() {
                        for j in 0..vs.len() {
                            gm[i][j] = dot(vs[i], vs[j]);
                        }
                    }
                    det(&gm, vs.len()).max(0.0).sqrt() / factorial(n - k)
                }
            };
            dual[k][ls.face_index[last]] += contribution;
            if k > 0 {
                for i in 0..=n {
                    if last >> i & 1 == 1 {
                        let mut c = chain.clone();
                        c.push(last & !(1 << i));
                        stack.push(c);
                    }
                }
            }
        }
    }
    // cells in no top simplex: their own volume, no dual
    for k in 1..n {
        for i in 0..g.num_cells(k) {
            if primal[k][i].is_nan() {
                let ls = local_simplex(g, k, i)?;
                primal[k][i] = simplex_volume(&ls.coords);
            }
        }
    }
    Ok(Volumes {
        primal,
        dual: dual.into_iter().map(Some).collect(),
    })
}

/// The three edges of 2-cell `t` in the order of its boundary column, or
/// [`DecError::Unsupported`] (for the Hodge star of the dual named `dual`) if it is not a
/// triangle.
pub(crate) fn triangle_edges(
    d2: &stokes_complex::Incidence,
    t: usize,
    dual: &str,
) -> Result<[usize; 3], DecError> {
    let col = d2.column(t);
    if col.len() != 3 {
        return Err(DecError::Unsupported {
            operator: "Hodge star".into(),
            dual: dual.into(),
            reason: format!("2-cell {t} is not a triangle"),
        });
    }
    let mut es = [0usize; 3];
    for (i, (e, _)) in col.enumerate() {
        es[i] = e;
    }
    Ok(es)
}

/// For every cell, the number of top cells whose closure contains it.
pub(crate) fn top_cell_counts(g: &dyn Geometry) -> Result<Vec<Vec<u32>>, DecError> {
    let n = g.dim();
    let mut counts: Vec<Vec<u32>> = (0..=n).map(|k| vec![0; g.num_cells(k)]).collect();
    let mut seen: Vec<Vec<u32>> = (0..=n).map(|k| vec![u32::MAX; g.num_cells(k)]).collect();
    for t in 0..g.num_cells(n) {
        counts[n][t] += 1;
        let mut current = vec![t];
        for d in (1..=n).rev() {
            let b = g.boundary(d)?;
            let mut next = Vec::new();
            for &c in &current {
                for (f, _) in b.column(c) {
                    if seen[d - 1][f] != t as u32 {
                        seen[d - 1][f] = t as u32;
                        counts[d - 1][f] += 1;
                        next.push(f);
                    }
                }
            }
            current = next;
        }
    }
    Ok(counts)
}

/// Cubical complexes (and digital surfaces): |σₖ| = hᵏ, |⋆σₖ| = #(top cells ∋ σ)·(h/2)ⁿ⁻ᵏ.
fn cubical_volumes(g: &dyn Geometry) -> Result<Volumes, DecError> {
    let n = g.dim();
    let h = if g.num_cells(1) > 0 {
        g.edge_length(0)
    } else {
        1.0
    };
    let counts = top_cell_counts(g)?;
    let primal = (0..=n)
        .map(|k| vec![h.powi(k as i32); g.num_cells(k)])
        .collect();
    let dual = (0..=n)
        .map(|k| {
            let s = (h / 2.0).powi((n - k) as i32);
            Some(counts[k].iter().map(|&c| c as f64 * s).collect())
        })
        .collect();
    Ok(Volumes { primal, dual })
}

fn polygon_error(name: &str) -> DecError {
    DecError::Unsupported {
        operator: "Hodge star".into(),
        dual: name.into(),
        reason: "the faces are general polygons; triangulate them (or use a digital surface)"
            .into(),
    }
}

/// The circumcentric volumes of a triangle surface by the cotangent formulas, in one pass
/// without allocation per triangle: |⋆e| = Σₜ (|e|/2) cot θₜ(e), |⋆v| = Σₜ (|e_vj|² cot θ_k +
/// |e_vk|² cot θ_j)/8, with the area and cot θᵢ of [`crate::triangle`]. The fast kernel behind [`Circumcentric`] on triangle meshes; the flag sum
/// ([`circumcentric_reference`]) is its oracle.
fn triangle_circumcentric(g: &dyn Geometry) -> Result<Volumes, DecError> {
    let (nv, ne, nf) = (g.num_cells(0), g.num_cells(1), g.num_cells(2));
    let d1 = g.boundary(1)?;
    let d2 = g.boundary(2)?;
    let len: Vec<f64> = (0..ne).map(|e| g.edge_length(e)).collect();
    let mut area = vec![0.0; nf];
    let mut dual0 = vec![0.0; nv];
    let mut dual1 = vec![0.0; ne];
    let ends = |e: usize| {
        let mut it = d1.column(e);
        let a = it.next().map_or(usize::MAX, |x| x.0);
        let b = it.next().map_or(usize::MAX, |x| x.0);
        (a, b)
    };
    for t in 0..nf {
        let es = triangle_edges(d2, t, "circumcentric")?;
        let l = [len[es[0]], len[es[1]], len[es[2]]];
        let at = crate::triangle::area(l).ok_or(DecError::InvalidMetric { simplex: t, dim: 2 })?;
        area[t] = at;
        let l2 = [l[0] * l[0], l[1] * l[1], l[2] * l[2]];
        let cots = crate::triangle::cotangents_with_area(l, at);
        for (i, &cot) in cots.iter().enumerate() {
            dual1[es[i]] += 0.5 * l[i] * cot;
            // edge i's endpoints each get |e_i|² cot θᵢ / 8
            let (p, r) = ends(es[i]);
            dual0[p] += l2[i] * cot / 8.0;
            dual0[r] += l2[i] * cot / 8.0;
        }
    }
    Ok(Volumes {
        primal: vec![vec![1.0; nv], len, area],
        dual: vec![Some(dual0), Some(dual1), Some(vec![1.0; nf])],
    })
}

/// The circumcentric volumes by the flag sum of [`Circumcentric`]'s definition, on any
/// simplicial complex: the slow, obviously correct oracle for the triangle fast path.
///
/// # Errors
/// As [`DualStructure::volumes`].
pub fn circumcentric_reference(g: &dyn Geometry) -> Result<Volumes, DecError> {
    simplicial_volumes(g, Center::Circum)
}

/// The volumes of a 1-complex (a graph), where the circumcentre and the barycentre of an
/// edge are both its midpoint: |e| = ℓₑ, the dual of a vertex is half of every incident
/// edge (|⋆v| = ½ Σ_{e∋v} ℓₑ, 0 for an isolated vertex), the dual of an edge a point
/// (|⋆e| = 1); so ⋆₀(v) = ½ Σ ℓₑ and ⋆₁(e) = 1/ℓₑ. One pass over ∂₁: the fast path of
/// [`simplicial_volumes`] for n = 1 (tested against it).
fn segment_volumes(g: &dyn Geometry) -> Result<Volumes, DecError> {
    let (nv, ne) = (g.num_cells(0), g.num_cells(1));
    let b = g.boundary(1)?;
    let mut primal = vec![vec![1.0; nv], vec![0.0; ne]];
    let mut dual0 = vec![0.0; nv];
    for e in 0..ne {
        let l = g.edge_length(e);
        if !(l.is_finite() && l > 0.0) {
            return Err(DecError::InvalidMetric { simplex: e, dim: 1 });
        }
        primal[1][e] = l;
        for (v, _) in b.column(e) {
            dual0[v] += 0.5 * l;
        }
    }
    Ok(Volumes {
        primal,
        dual: vec![Some(dual0), Some(vec![1.0; ne])],
    })
}

impl DualStructure for Circumcentric {
    fn name(&self) -> &str {
        "circumcentric"
    }
    fn volumes(&self, g: &dyn Geometry) -> Result<Volumes, DecError> {
        match g.cell_shape() {
            CellShape::Simplex if g.dim() == 2 => triangle_circumcentric(g),
            CellShape::Simplex if g.dim() == 1 => segment_volumes(g),
            CellShape::Simplex => simplicial_volumes(g, Center::Circum),
            CellShape::Cube => cubical_volumes(g),
            CellShape::Polygon => Err(polygon_error(self.name())),
        }
    }
}

impl DualStructure for Barycentric {
    fn name(&self) -> &str {
        "barycentric"
    }
    fn volumes(&self, g: &dyn Geometry) -> Result<Volumes, DecError> {
        match g.cell_shape() {
            CellShape::Simplex if g.dim() == 1 => segment_volumes(g),
            CellShape::Simplex => simplicial_volumes(g, Center::Bary),
            CellShape::Cube => cubical_volumes(g),
            CellShape::Polygon => Err(polygon_error(self.name())),
        }
    }
}

impl DualStructure for MixedVoronoi {
    fn name(&self) -> &str {
        "mixed"
    }
    fn volumes(&self, g: &dyn Geometry) -> Result<Volumes, DecError> {
        let n = g.dim();
        let mut v = match g.cell_shape() {
            CellShape::Cube => cubical_volumes(g)?,
            CellShape::Simplex if n == 2 => {
                let mut v = simplicial_volumes(g, Center::Circum)?;
                let mut area = vec![0.0; g.num_cells(0)];
                for t in 0..g.num_cells(2) {
                    let ls = local_simplex(g, 2, t)?;
                    let p = &ls.coords;
                    let a = simplex_volume(p);
                    let corner = |i: usize| {
                        let (u, w) = (sub(p[(i + 1) % 3], p[i]), sub(p[(i + 2) % 3], p[i]));
                        dot(u, w)
                    };
                    let obtuse = (0..3).find(|&i| corner(i) < 0.0);
                    for i in 0..3 {
                        let vi = ls.face_index[1 << i];
                        area[vi] += match obtuse {
                            Some(o) if o == i => a / 2.0,
                            Some(_) => a / 4.0,
                            None => {
                                // Voronoi area: (|e_ij|² cot θ_k + |e_ik|² cot θ_j) / 8
                                let (j, k) = ((i + 1) % 3, (i + 2) % 3);
                                let cot = |c: usize| {
                                    let (u, w) =
                                        (sub(p[(c + 1) % 3], p[c]), sub(p[(c + 2) % 3], p[c]));
                                    dot(u, w) / (2.0 * a)
                                };
                                let l2 = |x: usize, y: usize| {
                                    let d = sub(p[x], p[y]);
                                    dot(d, d)
                                };
                                (l2(i, j) * cot(k) + l2(i, k) * cot(j)) / 8.0
                            }
                        };
                    }
                }
                v.dual[0] = Some(area);
                v
            }
            CellShape::Simplex if n == 1 => simplicial_volumes(g, Center::Circum)?,
            _ => {
                return Err(DecError::Unsupported {
                    operator: "mass matrix".into(),
                    dual: self.name().into(),
                    reason: "mixed Voronoi areas are defined on triangle surfaces and grids".into(),
                });
            }
        };
        for k in 1..v.dual.len() {
            v.dual[k] = None;
        }
        Ok(v)
    }
}
