//! The intrinsic triangulation of the conformal flow and its Ptolemy flips.
//!
//! A triangulation is stored as half-edges `h = 3f + c` (corner `c` of face `f`, running from
//! vertex `vert[h]` to `vert[next(h)]`), their twins and edges. The metric is stored in
//! *Penner coordinates*: one base log length `Λₑ = 2 ln ℓₑ` per edge at `u = 0`; the length at
//! conformal factors `u` is `ℓₑ(u) = exp((Λₑ + uᵢ + uⱼ)/2)` (vertex scaling). Flipping edge
//! `ij` of the quadrilateral `i, l, j, k` to `kl` sets `ℓ_kl = (ℓ_ik ℓ_jl + ℓ_il ℓ_jk)/ℓ_ij`
//! (Ptolemy's relation), in log form
//! `Λ_kl = 2 ln(e^{(Λ_ik+Λ_jl)/2} + e^{(Λ_il+Λ_jk)/2}) − Λ_ij`. The relation is invariant under
//! vertex scaling (both sides scale by `e^{(uᵢ+uⱼ+u_k+u_l)/2}`), so flips in the base
//! coordinates and at any `u` agree: the triangulation changes, the discrete conformal class
//! does not (Penner; Gillespie, Springborn, Crane 2021).

use stokes_complex::{NONE, SurfaceMesh};

/// One edge flip of the conformal flow: the edge keeps its id and changes its endpoints.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Flip {
    /// The edge id (the ids of the input mesh; flips never create or delete edges).
    pub edge: usize,
    /// Its endpoints before the flip.
    pub before: [u32; 2],
    /// Its endpoints after the flip (the two vertices opposite it before).
    pub after: [u32; 2],
}

/// A triangulation with Penner coordinates (see the module documentation).
#[derive(Clone, Debug)]
pub(crate) struct Triangulation {
    pub(crate) n_vertices: usize,
    pub(crate) vert: Vec<u32>,
    pub(crate) twin: Vec<u32>,
    pub(crate) edge: Vec<u32>,
    pub(crate) edge_he: Vec<u32>,
    /// Λₑ = 2 ln ℓₑ at u = 0.
    pub(crate) log_len: Vec<f64>,
}

/// The next half-edge around the same face.
#[inline]
pub(crate) fn next(h: usize) -> usize {
    if h % 3 == 2 { h - 2 } else { h + 1 }
}

/// The previous half-edge around the same face.
#[inline]
pub(crate) fn prev(h: usize) -> usize {
    if h % 3 == 0 { h + 2 } else { h - 1 }
}

/// `ln(eᵃ + eᵇ)` without overflow.
fn log_add_exp(a: f64, b: f64) -> f64 {
    let m = a.max(b);
    m + ((a - m).exp() + (b - m).exp()).ln()
}

impl Triangulation {
    /// From a triangle mesh whose half-edges are numbered `3f + c` (as [`SurfaceMesh`] numbers
    /// the half-edges of a triangle mesh) and lengths by edge (positive, checked by the caller).
    pub(crate) fn new(mesh: &SurfaceMesh, lengths: &[f64]) -> Self {
        let nh = mesh.num_halfedges();
        let vert = (0..nh).map(|h| mesh.origin(h)).collect();
        let twin = (0..nh).map(|h| mesh.twin(h)).collect();
        let edge = (0..nh).map(|h| mesh.edge(h) as u32).collect();
        let edge_he = (0..mesh.num_edges())
            .map(|e| mesh.edge_halfedge(e) as u32)
            .collect();
        let log_len = lengths.iter().map(|l| 2.0 * l.ln()).collect();
        Triangulation {
            n_vertices: mesh.num_vertices(),
            vert,
            twin,
            edge,
            edge_he,
            log_len,
        }
    }

    pub(crate) fn num_faces(&self) -> usize {
        self.vert.len() / 3
    }

    pub(crate) fn num_edges(&self) -> usize {
        self.edge_he.len()
    }

    /// The vertex half-edge `h` ends at.
    #[inline]
    pub(crate) fn head(&self, h: usize) -> u32 {
        self.vert[next(h)]
    }

    /// The endpoints of edge `e`, in the direction of its stored half-edge.
    #[cfg(test)]
    pub(crate) fn edge_endpoints(&self, e: usize) -> [u32; 2] {
        let h = self.edge_he[e] as usize;
        [self.vert[h], self.head(h)]
    }

    /// λ = 2 ln ℓ of the edge of half-edge `h` at conformal factors `u`.
    #[inline]
    pub(crate) fn lambda(&self, h: usize, u: &[f64]) -> f64 {
        self.log_len[self.edge[h] as usize]
            + u[self.vert[h] as usize]
            + u[self.vert[next(h)] as usize]
    }

    /// The Delaunay value of the edge of half-edge `h` at `u`:
    /// `(a² + b² − c²)/(ab) + (d² + e² − c²)/(de)`, `c` the edge, `a, b` and `d, e` the other
    /// sides of its two triangles; `2(cos α + cos β)` for the opposite angles α, β when the
    /// triangle inequalities hold, so `≥ 0` exactly when `α + β ≤ π` (the Delaunay condition),
    /// and defined without them (the ideal hyperbolic Delaunay condition). `+∞` on the
    /// boundary. (The reference form from λ; the flip loop uses
    /// [`delaunay_value_from_lengths`](Self::delaunay_value_from_lengths).)
    #[cfg(test)]
    pub(crate) fn delaunay_value(&self, h: usize, u: &[f64]) -> f64 {
        let t = self.twin[h];
        if t == NONE {
            return f64::INFINITY;
        }
        let side = |h: usize| -> f64 {
            let lc = self.lambda(h, u);
            let la = self.lambda(next(h), u);
            let lb = self.lambda(prev(h), u);
            let d = 0.5 * (la - lb);
            d.exp() + (-d).exp() - (lc - 0.5 * (la + lb)).exp()
        };
        side(h) + side(t as usize)
    }

    /// [`delaunay_value`](Self::delaunay_value) from the current lengths by edge.
    fn delaunay_value_from_lengths(&self, h: usize, len: &[f64]) -> f64 {
        let t = self.twin[h];
        if t == NONE {
            return f64::INFINITY;
        }
        let side = |h: usize| -> f64 {
            let c = len[self.edge[h] as usize];
            let a = len[self.edge[next(h)] as usize];
            let b = len[self.edge[prev(h)] as usize];
            (a * a + b * b - c * c) / (a * b)
        };
        side(h) + side(t as usize)
    }

    /// Flips the edge of half-edge `h` (interior, its two faces distinct). Returns the flip.
    pub(crate) fn flip(&mut self, h: usize) -> Flip {
        let t = self.twin[h] as usize;
        let e = self.edge[h] as usize;
        let (h1, h2) = (next(h), prev(h));
        let (t1, t2) = (next(t), prev(t));
        let (i, j) = (self.vert[h], self.vert[t]);
        let k = self.vert[h2];
        let l = self.vert[t2];
        // Ptolemy in base coordinates: ℓ_kl = (ℓ_ik ℓ_jl + ℓ_il ℓ_jk) / ℓ_ij
        let ll = |x: usize| self.log_len[self.edge[x] as usize];
        let (l_jk, l_ki, l_il, l_lj) = (ll(h1), ll(h2), ll(t1), ll(t2));
        let new_log = 2.0 * log_add_exp(0.5 * (l_ki + l_lj), 0.5 * (l_il + l_jk)) - self.log_len[e];
        // outer half-edges A = j→k (h1), B = k→i (h2), C = i→l (t1), D = l→j (t2)
        let data = |x: usize| (self.vert[x], self.twin[x], self.edge[x]);
        let (a, b, c, d) = (data(h1), data(h2), data(t1), data(t2));
        // new faces: (l→k, k→i, i→l) at h, h1, h2 and (k→l, l→j, j→k) at t, t1, t2
        self.vert[h] = l;
        self.vert[t] = k;
        for (slot, (v, tw, ed)) in [(h1, b), (h2, c), (t1, d), (t2, a)] {
            self.vert[slot] = v;
            self.twin[slot] = tw;
            self.edge[slot] = ed;
            if tw != NONE {
                self.twin[tw as usize] = slot as u32;
            }
            self.edge_he[ed as usize] = slot as u32;
        }
        self.edge_he[e] = h as u32;
        self.log_len[e] = new_log;
        Flip {
            edge: e,
            before: [i, j],
            after: [l, k],
        }
    }

    /// Flips edges until every interior edge satisfies the Delaunay condition at `u`
    /// ([`delaunay_value`](Self::delaunay_value) ≥ −`tol`), recording the flips. Returns the
    /// number of flips, or `Err(limit)` if more than `limit` flips were needed.
    pub(crate) fn make_delaunay(
        &mut self,
        u: &[f64],
        tol: f64,
        limit: usize,
        log: &mut Vec<Flip>,
    ) -> Result<usize, usize> {
        let ne = self.num_edges();
        let len_of = |t: &Self, e: usize| (0.5 * t.lambda(t.edge_he[e] as usize, u)).exp();
        let mut len: Vec<f64> = (0..ne).map(|e| len_of(self, e)).collect();
        let mut stack: Vec<u32> = (0..ne as u32).collect();
        let mut queued = vec![true; ne];
        let mut count = 0usize;
        while let Some(e) = stack.pop() {
            let e = e as usize;
            queued[e] = false;
            let h = self.edge_he[e] as usize;
            let t = self.twin[h];
            if t == NONE || (t as usize) / 3 == h / 3 {
                continue;
            }
            let v = self.delaunay_value_from_lengths(h, &len);
            if v.is_nan() || v >= -tol {
                continue;
            }
            if count >= limit {
                return Err(limit);
            }
            let t = t as usize;
            let outer = [next(h), prev(h), next(t), prev(t)];
            log.push(self.flip(h));
            len[e] = len_of(self, e);
            count += 1;
            for x in outer {
                let oe = self.edge[x] as usize;
                if !queued[oe] {
                    queued[oe] = true;
                    stack.push(oe as u32);
                }
            }
        }
        Ok(count)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn square() -> (SurfaceMesh, Vec<f64>) {
        // the unit square split along 0–2, as two triangles; edges (0,1),(0,2),(0,3),(1,2),(2,3)
        let m = SurfaceMesh::from_triangles(4, &[[0, 1, 2], [0, 2, 3]]).unwrap();
        let l: Vec<f64> = (0..m.num_edges())
            .map(|e| {
                let [a, b] = m.edge_vertices(e);
                if (a, b) == (0, 2) || (a, b) == (1, 3) {
                    2f64.sqrt()
                } else {
                    1.0
                }
            })
            .collect();
        (m, l)
    }

    #[test]
    fn ptolemy_flip_of_a_square_gives_the_other_diagonal() {
        let (m, l) = square();
        let mut t = Triangulation::new(&m, &l);
        let e = (0..m.num_edges())
            .find(|&e| m.edge_vertices(e) == [0, 2])
            .unwrap();
        let f = t.flip(t.edge_he[e] as usize);
        assert_eq!(f.edge, e);
        let mut after = f.after;
        after.sort();
        assert_eq!(after, [1, 3]);
        assert!((t.log_len[e] - 2.0 * 2f64.sqrt().ln()).abs() < 1e-14);
        // every half-edge's twin runs the other way, and face loops are consistent
        for h in 0..t.vert.len() {
            let tw = t.twin[h];
            if tw != NONE {
                let tw = tw as usize;
                assert_eq!(t.twin[tw] as usize, h);
                assert_eq!(t.vert[tw], t.head(h));
                assert_eq!(t.edge[tw], t.edge[h]);
            }
        }
        // the edge's stored half-edge lies on it
        for e in 0..t.num_edges() {
            assert_eq!(t.edge[t.edge_he[e] as usize] as usize, e);
        }
        // a non-Delaunay diagonal is flipped, a cocircular one is not
        let mut log = Vec::new();
        let mut t2 = Triangulation::new(&m, &l);
        assert_eq!(t2.make_delaunay(&[0.0; 4], 1e-12, 10, &mut log), Ok(0));
        let u = [0.0, 0.5, 0.0, 0.5]; // stretch: 1 and 3 scaled up, 0–2 edge now too long? no: 1–3 longer
        let before = t2.delaunay_value(t2.edge_he[e] as usize, &u);
        assert!(before > 0.0);
        let u = [0.5, 0.0, 0.5, 0.0];
        let h = t2.edge_he[e] as usize;
        assert!(t2.delaunay_value(h, &u) < 0.0);
        let len: Vec<f64> = (0..t2.num_edges())
            .map(|e| (0.5 * t2.lambda(t2.edge_he[e] as usize, &u)).exp())
            .collect();
        let fast = t2.delaunay_value_from_lengths(h, &len);
        assert!((fast - t2.delaunay_value(h, &u)).abs() < 1e-14);
        assert_eq!(t2.make_delaunay(&u, 1e-12, 10, &mut log), Ok(1));
    }
}
