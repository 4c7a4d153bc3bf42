//! Cohomology by slicing (Gu 2024, "Algorithm for H¹(M, R)"), periods of 1-forms along
//! edge loops, the period matrix and the dual cohomology basis.
//!
//! # The slicing form of a loop
//!
//! Cut the oriented surface M along a simple edge loop γ = (v₀, v₁, …, vₘ = v₀). Every loop
//! vertex vᵢ splits into two copies: the one on the **left** of γ (the faces met turning
//! counter-clockwise — with respect to the surface orientation — from the outgoing loop edge
//! vᵢ → vᵢ₊₁ to the incoming one vᵢ → vᵢ₋₁) and the one on the right. Let τ = 1 on the left
//! copies and 0 on every other vertex (the right copies and all vertices off γ), and
//! ω = dτ on the cut surface. Back on M this reads, for an edge e = [a, b] (a < b, oriented
//! a → b as every stokes edge):
//!
//! ω(e) = λ(b, e) − λ(a, e), λ(v, e) = 1 if v is on γ and e leaves v into its left
//! sector (strictly between the outgoing and the incoming loop edge, counter-clockwise),
//! else 0.
//!
//! So ω is ±1 on the edges leaving γ to its left and 0 elsewhere (0 on γ itself). It is
//! closed (it is dτ face by face: every face lies on one side of γ at each of its loop
//! corners). Crossing γ from right to left along a path adds +1 to the integral, so
//! ∫_δ ω equals the algebraic intersection number of δ with γ, counted +1 where δ crosses
//! from the right of γ to its left: ∫_γ ω = 0, and for a loop δ meeting γ once
//! transversally, ±1.
//!
//! # Periods
//!
//! An edge path is a list of (edge, sign) steps, sign +1 where the step runs along the
//! edge's orientation (low → high vertex). Its integral is exact: ∫_δ ω = Σ sign · ω(e).

use crate::EdgePath;
use crate::TopologyError;
use stokes_complex::SurfaceMesh;
use stokes_dec::{D1, Form, Primal};

/// The integral Σₖ signₖ · ω(eₖ) of a 1-form (one value per edge) along a path of signed
/// edges (sign +1 along the edge orientation low → high, −1 against it).
///
/// # Errors
/// [`TopologyError::BadPath`] for an edge id out of range or a sign other than ±1.
pub fn integrate_edges(edges: &[(usize, i8)], form: &[f64]) -> Result<f64, TopologyError> {
    let mut s = 0.0;
    for (step, &(e, sg)) in edges.iter().enumerate() {
        let v = form.get(e).ok_or_else(|| TopologyError::BadPath {
            step,
            reason: format!("edge {e} out of range ({} edges)", form.len()),
        })?;
        match sg {
            1 => s += v,
            -1 => s -= v,
            _ => {
                return Err(TopologyError::BadPath {
                    step,
                    reason: format!("sign {sg} is not ±1"),
                });
            }
        }
    }
    Ok(s)
}

/// The period matrix Pᵢⱼ = ∫_{γᵢ} ωⱼ of 1-forms ωⱼ on edge loops γᵢ (each a list of signed
/// edges, as [`integrate_edges`]).
///
/// # Errors
/// As [`integrate_edges`].
pub fn period_matrix_edges(
    loops: &[&[(usize, i8)]],
    forms: &[&[f64]],
) -> Result<Vec<Vec<f64>>, TopologyError> {
    loops
        .iter()
        .map(|l| forms.iter().map(|w| integrate_edges(l, w)).collect())
        .collect()
}

/// Checks that `vertices` (v₀, …, vₘ = v₀) and `edges` describe a simple closed edge loop
/// of `mesh`: consecutive vertices joined by the given edge with the given sign, no vertex
/// repeated. Returns the loop's distinct vertices.
fn check_loop(
    mesh: &SurfaceMesh,
    vertices: &[usize],
    edges: &[(usize, i8)],
) -> Result<Vec<usize>, TopologyError> {
    let bad = |step: usize, reason: String| TopologyError::BadPath { step, reason };
    let m = edges.len();
    if m < 2 || vertices.len() != m + 1 {
        return Err(bad(
            0,
            format!(
                "a loop of {m} edges needs {} vertices (first = last), got {}",
                m + 1,
                vertices.len()
            ),
        ));
    }
    if vertices[0] != vertices[m] {
        return Err(bad(
            m,
            "the path is not closed (first vertex ≠ last)".into(),
        ));
    }
    let ne = mesh.num_edges();
    let mut seen = vec![false; mesh.num_vertices()];
    for (i, &(e, s)) in edges.iter().enumerate() {
        if e >= ne {
            return Err(bad(i, format!("edge {e} out of range ({ne} edges)")));
        }
        let [lo, hi] = mesh.edge_vertices(e);
        let (a, b) = match s {
            1 => (lo as usize, hi as usize),
            -1 => (hi as usize, lo as usize),
            _ => return Err(bad(i, format!("sign {s} is not ±1"))),
        };
        if (a, b) != (vertices[i], vertices[i + 1]) {
            return Err(bad(
                i,
                format!(
                    "edge {e} with sign {s} runs {a} → {b}, not {} → {}",
                    vertices[i],
                    vertices[i + 1]
                ),
            ));
        }
        if seen[a] {
            return Err(bad(
                i,
                format!("vertex {a} is visited twice: the loop is not simple"),
            ));
        }
        seen[a] = true;
    }
    Ok(vertices[..m].to_vec())
}

/// The edges of the left sector at loop vertex `v`: those met turning counter-clockwise
/// (the order of [`SurfaceMesh::one_ring`]) from the outgoing loop edge `e_out` to the
/// incoming one `e_in`, both excluded. Where that turn crosses the boundary (a boundary
/// vertex whose left side is the outside), the left sector is everything at v except the
/// right sector (counter-clockwise from e_in to e_out) and the two loop edges.
fn left_sector(
    mesh: &SurfaceMesh,
    v: usize,
    e_out: usize,
    e_in: usize,
    step: usize,
) -> Result<Vec<usize>, TopologyError> {
    let bad = |reason: String| TopologyError::BadPath { step, reason };
    let ring = mesh.one_ring(v);
    // the edge to each neighbour, from the half-edges of the faces at v
    let mut nb_edge: Vec<(u32, usize)> = Vec::with_capacity(ring.len() + 1);
    for f in mesh.vertex_faces(v) {
        for h in mesh.face_halfedges(f) {
            let (a, b) = (mesh.origin(h), mesh.origin(mesh.next(h)));
            if a as usize == v {
                nb_edge.push((b, mesh.edge(h)));
            } else if b as usize == v {
                nb_edge.push((a, mesh.edge(h)));
            }
        }
    }
    nb_edge.sort_unstable();
    nb_edge.dedup();
    let mut edges = Vec::with_capacity(ring.len());
    for &u in &ring {
        let lo = nb_edge.partition_point(|x| x.0 < u);
        let hi = nb_edge.partition_point(|x| x.0 <= u);
        if hi != lo + 1 {
            return Err(bad(format!(
                "vertex {v}: {} edges join it to vertex {u} (multi-edges are not supported)",
                hi - lo
            )));
        }
        edges.push(nb_edge[lo].1);
    }
    let pos = |e: usize| edges.iter().position(|&x| x == e);
    let (Some(p_out), Some(p_in)) = (pos(e_out), pos(e_in)) else {
        return Err(bad(format!(
            "vertex {v}: the loop edges {e_out}, {e_in} are not in its one-ring"
        )));
    };
    let k = edges.len();
    let closed = !mesh.is_boundary_vertex(v);
    if closed {
        // cyclic: strictly between p_out and p_in going forward
        let mut out = Vec::new();
        let mut p = (p_out + 1) % k;
        while p != p_in {
            out.push(edges[p]);
            p = (p + 1) % k;
        }
        return Ok(out);
    }
    if p_out < p_in {
        return Ok(edges[p_out + 1..p_in].to_vec());
    }
    // the counter-clockwise turn from e_out crosses the boundary gap: left = the rest
    Ok(edges
        .iter()
        .enumerate()
        .filter(|&(p, _)| p != p_in && p != p_out && !(p_in < p && p < p_out))
        .map(|(_, &e)| e)
        .collect())
}

/// The slicing 1-form of a simple edge loop on an oriented surface (see the [module
/// documentation](self)): ω(e) = λ(b, e) − λ(a, e), ±1 on the edges leaving the loop to its
/// left, 0 elsewhere; closed, with ∫_δ ω the intersection number of δ with the loop.
///
/// `vertices` = (v₀, …, vₘ = v₀) and `edges` = the m signed edges vᵢ → vᵢ₊₁.
///
/// # Errors
/// [`TopologyError::Hodge`] for a non-orientable surface; [`TopologyError::BadPath`] for a
/// path that is not a simple closed loop of the mesh, or one that runs along the boundary.
pub fn slicing_form_edges(
    mesh: &SurfaceMesh,
    vertices: &[usize],
    edges: &[(usize, i8)],
) -> Result<Vec<f64>, TopologyError> {
    if !mesh.is_orientable() {
        return Err(TopologyError::Hodge {
            what: "slicing form",
            reason: "the surface is not orientable: a loop has no left side".into(),
        });
    }
    let verts = check_loop(mesh, vertices, edges)?;
    let m = verts.len();
    let mut w = vec![0.0; mesh.num_edges()];
    for i in 0..m {
        let v = verts[i];
        let e_out = edges[i].0;
        let e_in = edges[(i + m - 1) % m].0;
        for e in left_sector(mesh, v, e_out, e_in, i)? {
            let [lo, _] = mesh.edge_vertices(e);
            // λ(v, e) = 1 enters ω(e) with + at the head, − at the tail
            if lo as usize == v {
                w[e] -= 1.0;
            } else {
                w[e] += 1.0;
            }
        }
    }
    Ok(w)
}

/// Solves the dense system `A X = B` (A n×n, B n×k) by faer's LU with partial pivoting.
///
/// # Errors
/// [`TopologyError::SingularMatrix`] when a pivot is below 10⁻¹² of the largest entry of A.
pub(crate) fn dense_solve(
    what: &'static str,
    a: &[Vec<f64>],
    b: &[Vec<f64>],
) -> Result<Vec<Vec<f64>>, TopologyError> {
    let scale = a.iter().flatten().fold(0.0f64, |m, x| m.max(x.abs()));
    crate::dense::lu_solve(what, a, b, 1e-12 * scale)
}

/// The inverse of a small dense matrix, as [`dense_solve`] with the identity.
///
/// # Errors
/// As [`dense_solve`].
pub(crate) fn dense_inverse(
    what: &'static str,
    a: &[Vec<f64>],
) -> Result<Vec<Vec<f64>>, TopologyError> {
    let scale = a.iter().flatten().fold(0.0f64, |m, x| m.max(x.abs()));
    crate::dense::lu_inverse(what, a, 1e-12 * scale)
}

/// The dual basis ω̃ⱼ = Σₖ ωₖ (P⁻¹)ₖⱼ of 1-forms ωₖ (per-edge values) with period matrix
/// Pᵢₖ = ∫_{γᵢ} ωₖ, so that ∫_{γᵢ} ω̃ⱼ = δᵢⱼ.
///
/// # Errors
/// [`TopologyError::SingularMatrix`] if P is singular (the loops or the forms are
/// dependent), [`TopologyError::Hodge`] if P is not square or a form has the wrong length.
pub fn dual_basis_values(
    period: &[Vec<f64>],
    forms: &[&[f64]],
) -> Result<Vec<Vec<f64>>, TopologyError> {
    let n = forms.len();
    if period.len() != n || period.iter().any(|r| r.len() != n) {
        return Err(TopologyError::Hodge {
            what: "dual basis",
            reason: format!(
                "the period matrix must be {n}×{n} for {n} forms, got {} rows",
                period.len()
            ),
        });
    }
    let len = forms.first().map_or(0, |f| f.len());
    if let Some(i) = forms.iter().position(|f| f.len() != len) {
        return Err(TopologyError::Hodge {
            what: "dual basis",
            reason: format!("form {i} has {} values, form 0 has {len}", forms[i].len()),
        });
    }
    let inv = dense_inverse("period", period)?;
    Ok((0..n)
        .map(|j| {
            let mut w = vec![0.0; len];
            for (k, f) in forms.iter().enumerate() {
                let c = inv[k][j];
                for (x, y) in w.iter_mut().zip(f.iter()) {
                    *x += c * y;
                }
            }
            w
        })
        .collect())
}

/// Anything holding one value per edge: a 1-form's values.
pub trait EdgeValues {
    /// The values, indexed by edge.
    fn edge_values(&self) -> &[f64];
}

impl EdgeValues for [f64] {
    fn edge_values(&self) -> &[f64] {
        self
    }
}

impl EdgeValues for Vec<f64> {
    fn edge_values(&self) -> &[f64] {
        self
    }
}

impl EdgeValues for Form<D1, Primal> {
    fn edge_values(&self) -> &[f64] {
        self.values()
    }
}

impl<T: EdgeValues + ?Sized> EdgeValues for &T {
    fn edge_values(&self) -> &[f64] {
        (**self).edge_values()
    }
}

/// The exact integral ∫_path ω = Σₖ sₖ ω(eₖ) of a 1-form along an edge path (sₖ = ±1 the
/// direction of step k against the edge orientation low → high).
///
/// ```
/// use stokes_complex::generators;
/// use stokes_topology::{cohomology::integrate, homology_generators};
/// let torus = generators::torus(2.0, 0.5, 12, 6).unwrap();
/// let loops = homology_generators(&torus).unwrap();
/// let one = vec![1.0; 3 * 72];
/// let n: i64 = loops[0].edges.iter().map(|&(_, s)| s as i64).sum();
/// assert_eq!(integrate(&loops[0], &one).unwrap(), n as f64);
/// ```
///
/// # Errors
/// [`TopologyError::BadPath`] for an edge out of range or a sign other than ±1.
pub fn integrate<F: EdgeValues + ?Sized>(path: &EdgePath, form: &F) -> Result<f64, TopologyError> {
    integrate_edges(&path.edges, form.edge_values())
}

/// The period ∫_γ ω of a 1-form on a closed edge path γ (equal for cohomologous forms on
/// homologous cycles when ω is closed).
///
/// # Errors
/// [`TopologyError::BadPath`] for a path that is not closed, or as [`integrate`].
pub fn period<F: EdgeValues + ?Sized>(form: &F, cycle: &EdgePath) -> Result<f64, TopologyError> {
    if !cycle.is_closed() {
        return Err(TopologyError::BadPath {
            step: cycle.edges.len(),
            reason: "a period needs a closed path".into(),
        });
    }
    integrate(cycle, form)
}

/// The period matrix Pᵢⱼ = ∫_{γᵢ} ωⱼ (rows: loops, columns: forms).
///
/// # Errors
/// As [`period`].
pub fn period_matrix<F: EdgeValues>(
    loops: &[EdgePath],
    forms: &[F],
) -> Result<Vec<Vec<f64>>, TopologyError> {
    loops
        .iter()
        .map(|l| forms.iter().map(|w| period(w, l)).collect())
        .collect()
}

/// The slicing form of a simple closed edge loop on an oriented surface (see the [module
/// documentation](self)): ±1 on the edges leaving the loop to its left (−1 where the edge
/// points away from the loop), 0 elsewhere. Closed; ∫_δ ω = δ · γ, the algebraic
/// intersection number in the convention of
/// [`intersection_matrix`](crate::intersection_matrix) (crossings of δ from the right of γ
/// to its left count +1), so `period_matrix(loops, slicing forms)` equals
/// `intersection_matrix(mesh, loops)`.
///
/// # Errors
/// As [`slicing_form_edges`].
pub fn slicing_form(mesh: &SurfaceMesh, cycle: &EdgePath) -> Result<Vec<f64>, TopologyError> {
    slicing_form_edges(mesh, &cycle.vertices, &cycle.edges)
}

/// A basis of H¹(M; R) by slicing along a basis of H₁ (Gu 2024, "Algorithm for
/// H¹(M, R)"), with its period matrix.
#[derive(Clone, Debug)]
pub struct CohomologyBasis {
    /// The generator loops γᵢ ([`homology_generators`](crate::homology_generators)).
    pub loops: Vec<EdgePath>,
    /// The slicing forms ωⱼ (per-edge values), one per loop.
    pub forms: Vec<Vec<f64>>,
    /// Pᵢⱼ = ∫_{γᵢ} ωⱼ: the intersection numbers γᵢ · γⱼ.
    pub periods: Vec<Vec<f64>>,
}

/// The slicing forms of the tree-cotree homology generators of an orientable surface and
/// their period matrix. On a closed orientable surface of genus g: 2g closed forms whose
/// period matrix is the (unimodular) intersection matrix, so they are a basis of H¹(M; R).
///
/// ```
/// use stokes_complex::generators;
/// use stokes_topology::cohomology::{cohomology_basis, dual_basis, period_matrix};
/// let torus = generators::torus(2.0, 0.5, 12, 6).unwrap();
/// let b = cohomology_basis(&torus).unwrap();
/// assert_eq!(b.forms.len(), 2);
/// assert_eq!(b.periods[0][0], 0.0);
/// assert_eq!(b.periods[0][1].abs(), 1.0);
/// let dual = dual_basis(&b.loops, &b.forms).unwrap();
/// let p = period_matrix(&b.loops, &dual).unwrap();
/// assert!((p[0][0] - 1.0).abs() < 1e-12 && p[0][1].abs() < 1e-12);
/// ```
///
/// # Errors
/// [`TopologyError::Hodge`] on a non-orientable surface; as
/// [`homology_generators`](crate::homology_generators) and [`slicing_form`].
pub fn cohomology_basis(mesh: &SurfaceMesh) -> Result<CohomologyBasis, TopologyError> {
    if !mesh.is_orientable() {
        return Err(TopologyError::Hodge {
            what: "cohomology by slicing",
            reason: "the surface is not orientable".into(),
        });
    }
    let loops = crate::homology_generators(mesh)?;
    let forms = loops
        .iter()
        .map(|l| slicing_form(mesh, l))
        .collect::<Result<Vec<_>, _>>()?;
    let periods = period_matrix(&loops, &forms)?;
    Ok(CohomologyBasis {
        loops,
        forms,
        periods,
    })
}

/// The dual basis ω̃ⱼ = Σₖ ωₖ (P⁻¹)ₖⱼ of closed forms ωₖ on loops γᵢ, Pᵢₖ = ∫_{γᵢ} ωₖ: then
/// ∫_{γᵢ} ω̃ⱼ = δᵢⱼ (the dual cohomology basis of Gu 2024).
///
/// # Errors
/// [`TopologyError::SingularMatrix`] if P is singular; as [`period_matrix`] and
/// [`dual_basis_values`].
pub fn dual_basis<F: EdgeValues>(
    loops: &[EdgePath],
    forms: &[F],
) -> Result<Vec<Vec<f64>>, TopologyError> {
    let p = period_matrix(loops, forms)?;
    let f: Vec<&[f64]> = forms.iter().map(|w| w.edge_values()).collect();
    dual_basis_values(&p, &f)
}
