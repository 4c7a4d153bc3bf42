//! Trivial connections (Crane, Desbrun, Schröder 2010, "Trivial connections on discrete
//! surfaces"): n-direction fields on faces with prescribed singularities.
//!
//! # Method
//!
//! The Levi-Civita transport `ρ_e` across every dual edge ([`Connection::dual_transport`],
//! from `face(edge_halfedge(e))` into the other face) is changed by an adjustment `x_e` so that
//! the new connection `ρ_e + x_e` has holonomy `≡ 0 (mod 2π/n)` around every dual cycle, and
//! exactly `2π kᵥ / n` around the counter-clockwise loop of faces of each vertex `v` (`kᵥ` the
//! prescribed index in `1/n` turns, 0 away from the singularities):
//!
//! ```text
//! Σ_{e ∈ loop(v)} ±x_e = 2π kᵥ / n − Kᵥ            (every vertex)
//! Σ_{e ∈ γ}       ±x_e = 2π m_γ / n − hol(γ)        (each of 2g generator loops γ)
//! ```
//!
//! (`±`: + where the loop crosses `e` from `face(edge_halfedge(e))`; `Kᵥ` the angle defect;
//! `m_γ` the nearest integer to `n hol(γ) / 2π`, the smallest change). The vertex equations
//! are solvable iff `Σ kᵥ = n χ` (Gauss–Bonnet), checked with a typed error. Among all
//! solutions the one of least Euclidean norm `x = Cᵀ z`, `C Cᵀ z = b` is taken; `A Aᵀ` of the
//! vertex rows is the uniform graph Laplacian of the mesh, solved with
//! [`PoissonSolver`]; the generator rows enter through a `2g × 2g` Schur complement. The field
//! is then the parallel one for the new connection, transported along a breadth-first spanning
//! tree of the dual graph from face 0 (angle 0). Its indices, recomputed with the Levi-Civita
//! connection ([`crate::index`]), are the prescribed ones as long as every `|n x_e| < π`;
//! this is verified, and a coarse mesh where it fails gives a typed error instead of a field
//! with other singularities.

use crate::FieldsError;
use crate::connection::{Connection, wrap_angle};
use crate::direction::DirectionField;
use crate::index::Singularity;
use faer::sparse::{SparseColMat, Triplet};
use std::collections::VecDeque;
use std::f64::consts::TAU;
use stokes_complex::{CellComplex, NONE};
use stokes_dec::solve::PoissonSolver;

/// A connection with trivial holonomy (mod 2π/n) and the parallel field it carries.
#[derive(Clone, Debug)]
pub struct TrivialConnection {
    /// The symmetry order n.
    pub n: u32,
    /// The adjustment `x_e` per edge (least-norm; same orientation as
    /// [`Connection::dual_transport`]).
    pub adjustment: Vec<f64>,
    /// The new transport `ρ_e + x_e` per edge.
    pub transport: Vec<f64>,
    /// The parallel field of the new connection.
    pub field: DirectionField,
}

/// The prescribed indices as one integer per vertex, after checking that every vertex exists,
/// is interior and appears once, and that `Σ k = n χ`.
///
/// # Errors
/// [`FieldsError::BadSingularity`] naming a vertex out of range, on the boundary, unused by
/// any face, or repeated; [`FieldsError::IndexSumMismatch`] with the sum otherwise wrong;
/// [`FieldsError::FieldInvalidParameter`] for `n = 0`.
pub fn prescribed_indices(
    conn: &Connection<'_>,
    singularities: &[Singularity],
    n: u32,
) -> Result<Vec<i32>, FieldsError> {
    if n == 0 {
        return Err(FieldsError::FieldInvalidParameter {
            name: "n",
            value: "0".into(),
            reason: "the symmetry order of a direction field is at least 1",
        });
    }
    let mesh = conn.mesh();
    let nv = mesh.num_vertices();
    let mut k = vec![0i32; nv];
    let mut seen = vec![false; nv];
    for s in singularities {
        let v = s.vertex;
        let bad = |reason: &str| FieldsError::BadSingularity {
            vertex: v,
            reason: reason.to_string(),
        };
        if v >= nv {
            return Err(bad(&format!("the mesh has {nv} vertices")));
        }
        if mesh.vertex_halfedge(v) == NONE {
            return Err(bad("no face uses this vertex"));
        }
        if mesh.is_boundary_vertex(v) {
            return Err(bad("the vertex lies on the boundary"));
        }
        if seen[v] {
            return Err(bad("the vertex is given more than once"));
        }
        seen[v] = true;
        k[v] = s.index;
    }
    let sum: i64 = k.iter().map(|&x| x as i64).sum();
    let expected = n as i64 * mesh.euler_characteristic();
    if sum != expected {
        return Err(FieldsError::IndexSumMismatch { sum, expected, n });
    }
    Ok(k)
}

/// The signed crossings of the closed dual loop `faces[0] → … → faces[k−1] → faces[0]`:
/// `(edge, ±1)`, + where the loop crosses from `face(edge_halfedge(e))`.
///
/// # Errors
/// [`FieldsError::BrokenPath`] for consecutive faces that share no edge.
pub fn loop_crossings(
    conn: &Connection<'_>,
    faces: &[usize],
) -> Result<Vec<(usize, f64)>, FieldsError> {
    let mesh = conn.mesh();
    let mut out = Vec::with_capacity(faces.len());
    for i in 0..faces.len() {
        let (f, g) = (faces[i], faces[(i + 1) % faces.len()]);
        let broken = FieldsError::BrokenPath {
            what: "dual loop of faces",
            step: i,
            from: f,
            to: g,
        };
        if f >= mesh.num_faces() {
            return Err(broken);
        }
        let h = mesh
            .face_halfedges(f)
            .find(|&h| {
                let t = mesh.twin(h);
                t != NONE && mesh.face(t as usize) == g
            })
            .ok_or(broken)?;
        let e = mesh.edge(h);
        out.push((
            e,
            if mesh.edge_halfedge(e) == h {
                1.0
            } else {
                -1.0
            },
        ));
    }
    Ok(out)
}

fn check_closed_connected(conn: &Connection<'_>) -> Result<(), FieldsError> {
    let mesh = conn.mesh();
    if let Some(e) = (0..mesh.num_edges()).find(|&e| mesh.is_boundary_edge(e)) {
        return Err(FieldsError::FieldNotClosed { edge: e });
    }
    if let Some(&v) = mesh.unreferenced_vertices().first() {
        return Err(FieldsError::FieldUnsupported {
            what: "a field with prescribed singularities",
            reason: format!("vertex {v} is used by no face"),
        });
    }
    let seen = bfs_order(conn);
    if seen.len() != mesh.num_faces() {
        return Err(FieldsError::FieldUnsupported {
            what: "a field with prescribed singularities",
            reason: "the surface has more than one connected component".into(),
        });
    }
    Ok(())
}

/// Faces in breadth-first order from face 0, each with the half-edge of its parent through
/// which it was reached (`NONE` for the root).
fn bfs_order(conn: &Connection<'_>) -> Vec<(usize, usize)> {
    let mesh = conn.mesh();
    let nf = mesh.num_faces();
    let mut order = Vec::with_capacity(nf);
    if nf == 0 {
        return order;
    }
    let mut seen = vec![false; nf];
    let mut queue = VecDeque::new();
    seen[0] = true;
    queue.push_back((0usize, NONE as usize));
    while let Some((f, via)) = queue.pop_front() {
        order.push((f, via));
        for h in mesh.face_halfedges(f) {
            let t = mesh.twin(h);
            if t == NONE {
                continue;
            }
            let g = mesh.face(t as usize);
            if !seen[g] {
                seen[g] = true;
                queue.push_back((g, h));
            }
        }
    }
    order
}

/// The field parallel for the per-edge transport angles `transport` (orientation as
/// [`Connection::dual_transport`]), propagated along a breadth-first spanning tree of the
/// dual graph from face 0 at angle 0 (angles wrapped into (−π, π]). It is consistent across
/// the remaining edges exactly when `transport` has holonomy `≡ 0 (mod 2π/n)` around every
/// dual cycle; faces of other components than face 0's are left at 0.
///
/// # Errors
/// [`FieldsError::FieldLengthMismatch`] unless there is one angle per edge;
/// [`FieldsError::FieldInvalidParameter`] for `n = 0`.
pub fn parallel_field(
    conn: &Connection<'_>,
    transport: &[f64],
    n: u32,
) -> Result<DirectionField, FieldsError> {
    let mesh = conn.mesh();
    if transport.len() != mesh.num_edges() {
        return Err(FieldsError::FieldLengthMismatch {
            what: "transport angles",
            expected: mesh.num_edges(),
            got: transport.len(),
        });
    }
    if n == 0 {
        return Err(FieldsError::FieldInvalidParameter {
            name: "n",
            value: "0".into(),
            reason: "the symmetry order of a direction field is at least 1",
        });
    }
    let mut angles = vec![0.0; mesh.num_faces()];
    for (g, via) in bfs_order(conn) {
        if via == NONE as usize {
            continue;
        }
        let f = mesh.face(via);
        let e = mesh.edge(via);
        let r = if mesh.edge_halfedge(e) == via {
            transport[e]
        } else {
            -transport[e]
        };
        angles[g] = wrap_angle(angles[f] + r);
    }
    Ok(DirectionField { n, angles })
}

/// The trivial connection with the prescribed singularities on a closed, connected surface of
/// genus 0 (see the [module documentation](self)).
///
/// # Errors
/// As [`trivial_connection_with_loops`]; [`FieldsError::FieldUnsupported`] for genus > 0
/// (pass generator loops to [`trivial_connection_with_loops`]).
///
/// ```
/// use stokes_complex::generators;
/// use stokes_fields::{connection::Connection, index::Singularity, trivial};
/// let sphere = generators::icosphere(2).unwrap();
/// let conn = Connection::from_embedding(&sphere).unwrap();
/// // a vector field (n = 1) with two sources of index +1 at antipodal vertices: Σ = χ = 2
/// let s = [Singularity { vertex: 0, index: 1 }, Singularity { vertex: 3, index: 1 }];
/// let tc = trivial::trivial_connection(&conn, &s, 1).unwrap();
/// assert_eq!(tc.field.singularities(&conn).unwrap(), s.to_vec());
/// ```
pub fn trivial_connection(
    conn: &Connection<'_>,
    singularities: &[Singularity],
    n: u32,
) -> Result<TrivialConnection, FieldsError> {
    trivial_connection_with_loops(conn, singularities, n, &[])
}

/// The trivial connection with the prescribed singularities on a closed, connected surface of
/// any genus `g`, given `2g` closed dual loops of faces (`loops[i][0] → loops[i][1] → … →
/// loops[i][0]`) whose classes form a basis of the first homology (generators); for genus 0
/// pass none. See the [module documentation](self).
///
/// # Errors
/// [`FieldsError::FieldNotClosed`], [`FieldsError::FieldUnsupported`] (several components,
/// an unreferenced vertex, a number of loops other than 2g, or loops that are not
/// independent of the vertex loops), [`FieldsError::BadSingularity`],
/// [`FieldsError::IndexSumMismatch`], [`FieldsError::BrokenPath`] for a loop whose
/// consecutive faces share no edge, [`FieldsError::Dec`] if the solve fails.
pub fn trivial_connection_with_loops(
    conn: &Connection<'_>,
    singularities: &[Singularity],
    n: u32,
    loops: &[Vec<usize>],
) -> Result<TrivialConnection, FieldsError> {
    trivial_with_weights(conn, singularities, n, loops, None)
}

/// The cotangent weight `c_e = ½ (cot α_e + cot β_e)` of every edge (`α_e`, `β_e` the corner
/// angles opposite `e` in its faces; one term on a boundary edge): the ratio `|⋆e| / |e|` of
/// the circumcentric dual edge to the primal one (MIT DEC lecture 2019). It may be zero or
/// negative where opposite angles sum to π or more.
pub fn cotan_edge_weights(conn: &Connection<'_>) -> Vec<f64> {
    let mesh = conn.mesh();
    let mut c = vec![0.0; mesh.num_edges()];
    for h in 0..mesh.num_halfedges() {
        // the corner at the origin of prev(h) is the one opposite h
        c[mesh.edge(h)] += 0.5 * conn.corner_cotangent(mesh.prev(h));
    }
    c
}

/// The trivial connection of [`trivial_connection_with_loops`] with the adjustment measured in
/// the discrete `L²` norm of dual 1-forms, `Σ_e x_e² / c_e` with the cotangent weights `c_e`
/// of [`cotan_edge_weights`], instead of the Euclidean norm: `x = diag(c) (A_vᵀ z_v + Rᵀ z_g)`
/// with the vertex system `A_v diag(c) A_vᵀ = L_cot`, the cotangent Laplacian. On a sphere
/// `x = ⋆dz` with `L_cot z = b_v`: the rotation form of the conformal change of metric
/// `e^{2z}` to first order (Crane, Desbrun, Schröder 2010, §5, the Hodge-star weighted
/// variant), so that under refinement the field approaches the one of the flat-metric method
/// ([`crate::crossfield::flat_metric_cross_field`]). Where some `c_e ≤ 0` (obtuse pairs) it
/// is still the unique solution of that form, no longer a minimiser.
///
/// # Errors
/// As [`trivial_connection_with_loops`].
pub fn trivial_connection_cotan_with_loops(
    conn: &Connection<'_>,
    singularities: &[Singularity],
    n: u32,
    loops: &[Vec<usize>],
) -> Result<TrivialConnection, FieldsError> {
    let c = cotan_edge_weights(conn);
    trivial_with_weights(conn, singularities, n, loops, Some(&c))
}

fn trivial_with_weights(
    conn: &Connection<'_>,
    singularities: &[Singularity],
    n: u32,
    loops: &[Vec<usize>],
    weights: Option<&[f64]>,
) -> Result<TrivialConnection, FieldsError> {
    let k = prescribed_indices(conn, singularities, n)?;
    check_closed_connected(conn)?;
    let mesh = conn.mesh();
    let genus = (2 - mesh.euler_characteristic()) / 2;
    if loops.len() as i64 != 2 * genus {
        return Err(FieldsError::FieldUnsupported {
            what: "a trivial connection",
            reason: format!(
                "a surface of genus {genus} needs {} generator loops, {} were given",
                2 * genus,
                loops.len()
            ),
        });
    }
    let rho = conn.dual_transport();
    let b_v: Vec<f64> = (0..mesh.num_vertices())
        .map(|v| TAU * k[v] as f64 / n as f64 - conn.angle_defect(v))
        .collect();
    let mut rows = Vec::with_capacity(loops.len());
    let mut b_g = Vec::with_capacity(loops.len());
    for lp in loops {
        let c = loop_crossings(conn, lp)?;
        let hol: f64 = c.iter().map(|&(e, s)| s * rho[e]).sum();
        let m = (n as f64 * hol / TAU).round();
        b_g.push(TAU * m / n as f64 - hol);
        rows.push(c);
    }
    let x = least_norm(conn, &b_v, &rows, &b_g, weights)?;
    let transport: Vec<f64> = rho.iter().zip(&x).map(|(r, x)| r + x).collect();
    let field = parallel_field(conn, &transport, n)?;
    verify_indices(conn, &field, &k, "the trivial connection")?;
    Ok(TrivialConnection {
        n,
        adjustment: x,
        transport,
        field,
    })
}

/// Checks that the indices of `field` recomputed with the Levi-Civita connection of `conn`
/// are `k` (one per vertex), so that no result with other singularities than the prescribed
/// ones is returned.
///
/// # Errors
/// [`FieldsError::FieldUnsupported`] naming the first vertex whose index differs (the
/// metric changes too much across some edge near it for this mesh resolution).
pub fn verify_indices(
    conn: &Connection<'_>,
    field: &DirectionField,
    k: &[i32],
    what: &'static str,
) -> Result<(), FieldsError> {
    let got = field.indices(conn)?;
    if let Some(v) = (0..k.len().min(got.len())).find(|&v| got[v] != k[v]) {
        return Err(FieldsError::FieldUnsupported {
            what,
            reason: format!(
                "the field found has index {} at vertex {v} where {} was prescribed: the mesh is too coarse there (an adjustment across an edge exceeds π/n); refine it or move the singularity",
                got[v], k[v]
            ),
        });
    }
    Ok(())
}

/// `A_vᵀ y` for a vertex vector `y`: `x_e = Σ_v A_{v e} y_v`.
fn vertex_rows_t(conn: &Connection<'_>, y: &[f64], x: &mut [f64]) {
    let mesh = conn.mesh();
    for (v, &yv) in y.iter().enumerate() {
        if let Some(lp) = conn.vertex_loop(v) {
            for (_, h) in lp {
                let e = mesh.edge(h);
                let s = if mesh.edge_halfedge(e) == h {
                    1.0
                } else {
                    -1.0
                };
                x[e] += s * yv;
            }
        }
    }
}

/// `A_v x`: the loop sums of `x` around every vertex.
fn vertex_rows(conn: &Connection<'_>, x: &[f64]) -> Vec<f64> {
    let mesh = conn.mesh();
    (0..mesh.num_vertices())
        .map(|v| {
            conn.vertex_loop(v).map_or(0.0, |lp| {
                lp.iter()
                    .map(|&(_, h)| {
                        let e = mesh.edge(h);
                        let s = if mesh.edge_halfedge(e) == h {
                            1.0
                        } else {
                            -1.0
                        };
                        s * x[e]
                    })
                    .sum()
            })
        })
        .collect()
}

/// The least-norm `x` with `A_v x = b_v` and `rows · x = b_g` (see the module docs); with
/// per-edge weights `c` the solution `x = diag(c) (A_vᵀ z_v + rowsᵀ z_g)` of the constraints
/// (the minimiser of `Σ x_e² / c_e` when every `c_e > 0`), without them `c = 1`.
fn least_norm(
    conn: &Connection<'_>,
    b_v: &[f64],
    rows: &[Vec<(usize, f64)>],
    b_g: &[f64],
    c: Option<&[f64]>,
) -> Result<Vec<f64>, FieldsError> {
    let weight = |e: usize| c.map_or(1.0, |c| c[e]);
    let mesh = conn.mesh();
    let nv = mesh.num_vertices();
    let ne = mesh.num_edges();
    // L = A_v A_vᵀ: each interior edge e = (a, b) with signs s_a, s_b in the loops of a, b
    let mut sign = vec![[0.0f64; 2]; ne];
    for v in 0..nv {
        if let Some(lp) = conn.vertex_loop(v) {
            for (_, h) in lp {
                let e = mesh.edge(h);
                let s = if mesh.edge_halfedge(e) == h {
                    1.0
                } else {
                    -1.0
                };
                let [a, _] = mesh.edge_vertices(e);
                let slot = if a as usize == v { 0 } else { 1 };
                sign[e][slot] = s;
            }
        }
    }
    let mut t = Vec::with_capacity(4 * ne);
    for e in 0..ne {
        let [a, b] = mesh.edge_vertices(e);
        let (a, b) = (a as usize, b as usize);
        let [sa, sb] = sign[e];
        let w = weight(e);
        t.push(Triplet::new(a, a, w * sa * sa));
        t.push(Triplet::new(b, b, w * sb * sb));
        t.push(Triplet::new(a, b, w * sa * sb));
        t.push(Triplet::new(b, a, w * sa * sb));
    }
    let l = SparseColMat::try_new_from_triplets(nv, nv, &t)
        .map_err(|e| FieldsError::Dec(stokes_dec::DecError::LinearAlgebra(format!("{e:?}"))))?;
    let poisson = PoissonSolver::new(&l, &vec![1.0; nv])?;
    let ng = rows.len();
    // z_v0 = L⁺ b_v; Y_j = L⁺ (A_v r_jᵀ)
    let zv0 = poisson.solve(b_v)?;
    let mut x = vec![0.0; ne];
    if ng == 0 {
        vertex_rows_t(conn, &zv0, &mut x);
        if c.is_some() {
            x.iter_mut().enumerate().for_each(|(e, v)| *v *= weight(e));
        }
        return Ok(x);
    }
    let dense_row = |r: &[(usize, f64)]| {
        let mut d = vec![0.0; ne];
        for &(e, s) in r {
            d[e] += s;
        }
        d
    };
    let row_dense: Vec<Vec<f64>> = rows.iter().map(|r| dense_row(r)).collect();
    // diag(c) rowsᵀ, column by column
    let row_weighted: Vec<Vec<f64>> = row_dense
        .iter()
        .map(|d| d.iter().enumerate().map(|(e, v)| weight(e) * v).collect())
        .collect();
    let bcols: Vec<Vec<f64>> = row_weighted.iter().map(|d| vertex_rows(conn, d)).collect();
    let ys: Vec<Vec<f64>> = bcols
        .iter()
        .map(|c| poisson.solve(c))
        .collect::<Result<_, _>>()?;
    let dot = |a: &[f64], b: &[f64]| a.iter().zip(b).map(|(x, y)| x * y).sum::<f64>();
    // S = G − Bᵀ L⁺ B,  rhs = b_g − Bᵀ L⁺ b_v
    let mut s = vec![vec![0.0; ng]; ng];
    let mut rhs = vec![0.0; ng];
    for i in 0..ng {
        for j in 0..ng {
            s[i][j] = dot(&row_dense[i], &row_weighted[j]) - dot(&bcols[i], &ys[j]);
        }
        rhs[i] = b_g[i] - dot(&bcols[i], &zv0);
    }
    let zg = solve_dense(s, rhs).ok_or_else(|| FieldsError::FieldUnsupported {
        what: "a trivial connection",
        reason:
            "the generator loops are not independent of the vertex loops (not a homology basis)"
                .into(),
    })?;
    // z_v = L⁺(b_v − B z_g)
    let mut zv = zv0;
    for (j, y) in ys.iter().enumerate() {
        for (a, b) in zv.iter_mut().zip(y) {
            *a -= zg[j] * b;
        }
    }
    vertex_rows_t(conn, &zv, &mut x);
    if c.is_some() {
        x.iter_mut().enumerate().for_each(|(e, v)| *v *= weight(e));
    }
    for (j, d) in row_weighted.iter().enumerate() {
        for (a, b) in x.iter_mut().zip(d) {
            *a += zg[j] * b;
        }
    }
    Ok(x)
}

/// Solves `a x = b` by faer's LU with partial pivoting; `None` for a (numerically) singular
/// matrix (a pivot at most 10⁻¹⁰ of the largest entry).
fn solve_dense(a: Vec<Vec<f64>>, b: Vec<f64>) -> Option<Vec<f64>> {
    use faer::linalg::solvers::Solve;
    let n = b.len();
    let scale = a
        .iter()
        .flat_map(|r| r.iter())
        .fold(0.0f64, |m, x| m.max(x.abs()));
    let lu = faer::Mat::from_fn(n, n, |i, j| a[i][j]).partial_piv_lu();
    let u = lu.U();
    if (0..n).any(|c| !(u[(c, c)].abs() > 1e-10 * scale)) {
        return None;
    }
    let x = lu.solve(faer::Mat::from_fn(n, 1, |i, _| b[i]));
    Some((0..n).map(|i| x[(i, 0)]).collect())
}
