//! Delaunay flips of the intrinsic triangulation, with the signpost update that keeps the
//! correspondence, and intrinsic mollification.

use super::{IntrinsicTriangulation, next, prev, signpost};
use crate::DecError;
use crate::triangle;
use stokes_complex::NONE;

/// The relative tolerance of the Delaunay predicate: an edge is flipped only when
/// `cot α + cot β < −TOL·(1 + |cot α| + |cot β|)`, so that rounding on (nearly) cocircular quads
/// cannot make two flips undo each other forever.
pub const DELAUNAY_TOLERANCE: f64 = 1e-12;

/// The default cap on the number of flips, per edge: [`IntrinsicTriangulation::flip_to_delaunay`]
/// stops with [`DecError::FlipLimit`] after `FLIPS_PER_EDGE · #edges + 1000` flips. (Real
/// meshes need far fewer: typically a fraction of an edge count.)
pub const FLIPS_PER_EDGE: usize = 100;

/// The Delaunay predicate on the two cotangents opposite an edge (finite numbers).
fn locally_delaunay(a: f64, b: f64) -> bool {
    a + b >= -DELAUNAY_TOLERANCE * (1.0 + a.abs() + b.abs())
}

impl IntrinsicTriangulation {
    /// Intrinsic mollification (Sharp & Crane 2020): adds the smallest constant
    /// `δ = max(0, max over the corners of (ε − (ℓ_ij + ℓ_jk − ℓ_ki)))` to **every** edge
    /// length, with `ε = eps · (mean edge length)`, so that afterwards every triangle
    /// inequality holds with margin ε: `ℓ_ij + ℓ_jk − ℓ_ki ≥ ε` at every corner. This changes
    /// the metric (each length by δ; nothing when the margin already holds). Returns δ (also
    /// kept, see [`mollify_delta`](Self::mollify_delta)). Typical `eps`: `1e-6`…`1e-4`.
    ///
    /// The correspondence ([`trace_edge`](Self::trace_edge),
    /// [`common_subdivision`](Self::common_subdivision)) is with the *mollified* input surface:
    /// the input's triangles with the mollified lengths.
    ///
    /// # Errors
    /// [`DecError::InvalidParameter`] for an `eps` that is negative or not finite;
    /// [`DecError::Unsupported`] if it would change lengths after flips were done (mollify
    /// first).
    pub fn mollify(&mut self, eps: f64) -> Result<f64, DecError> {
        if !(eps.is_finite() && eps >= 0.0) {
            return Err(DecError::InvalidParameter {
                name: "mollification eps",
                value: eps,
                reason: "it must be finite and ≥ 0 (in units of the mean edge length)",
            });
        }
        if self.lengths.is_empty() {
            return Ok(0.0);
        }
        let mean = self.lengths.iter().sum::<f64>() / self.lengths.len() as f64;
        let margin = eps * mean;
        let mut delta = 0.0f64;
        for f in 0..self.faces.len() {
            let l = self.face_lengths(f);
            for c in 0..3 {
                // corner c: the two edges at it minus the opposite one
                let slack = l[(c + 1) % 3] + l[(c + 2) % 3] - l[c];
                delta = delta.max(margin - slack);
            }
        }
        if delta > 0.0 {
            if self.flips > 0 {
                return Err(DecError::Unsupported {
                    operator: "intrinsic mollification".into(),
                    dual: "intrinsic-delaunay".into(),
                    reason: format!(
                        "it must come before the flips ({} done): the correspondence with the \
                         input is defined for the mollified input metric",
                        self.flips
                    ),
                });
            }
            // the reference surface is the mollified input: built again on the next flip
            self.correspondence = signpost::Correspondence::NotBuilt;
            self.signpost.clear();
            for l in &mut self.lengths {
                *l += delta;
            }
            self.delta += delta;
        }
        Ok(delta.max(0.0))
    }

    /// `cot α + cot β` for an interior edge (α, β the angles opposite it), `None` on the
    /// boundary. The error names a triangle that cannot be realised.
    fn cot_sum(&self, e: usize) -> Result<Option<(f64, f64)>, DecError> {
        let h = self.edge_he[e] as usize;
        let t = self.twin[h];
        if t == NONE {
            return Ok(None);
        }
        let t = t as usize;
        let cot = |h: usize| -> Result<f64, DecError> {
            // the angle opposite half-edge h, in its triangle
            let f = h / 3;
            let a = self.lengths[self.he_edge[h] as usize];
            let b = self.lengths[self.he_edge[next(h)] as usize];
            let c = self.lengths[self.he_edge[prev(h)] as usize];
            let area =
                triangle::area([a, b, c]).ok_or(DecError::InvalidMetric { simplex: f, dim: 2 })?;
            let x = (b * b + c * c - a * a) / (4.0 * area);
            if x.is_finite() {
                Ok(x)
            } else {
                Err(DecError::InvalidMetric { simplex: f, dim: 2 })
            }
        };
        Ok(Some((cot(h)?, cot(t)?)))
    }

    /// True when edge `e` is locally Delaunay: a boundary edge, or an interior one with
    /// `cot α + cot β ≥ −TOL·(1 + |cot α| + |cot β|)` ([`DELAUNAY_TOLERANCE`]), i.e. α + β ≤ π up
    /// to rounding.
    ///
    /// # Errors
    /// [`DecError::InvalidMetric`] naming a triangle at `e` that its lengths cannot realise.
    pub fn is_delaunay_edge(&self, e: usize) -> Result<bool, DecError> {
        Ok(match self.cot_sum(e)? {
            None => true,
            Some((a, b)) => locally_delaunay(a, b),
        })
    }

    /// The edges that are not locally Delaunay (empty after
    /// [`flip_to_delaunay`](Self::flip_to_delaunay) succeeded, except for the unflippable ones
    /// it reports).
    ///
    /// # Errors
    /// As [`is_delaunay_edge`](Self::is_delaunay_edge).
    pub fn non_delaunay_edges(&self) -> Result<Vec<usize>, DecError> {
        let mut out = Vec::new();
        for e in 0..self.lengths.len() {
            if !self.is_delaunay_edge(e)? {
                out.push(e);
            }
        }
        Ok(out)
    }

    /// Flips edges until every edge is locally Delaunay, with the default cap of
    /// `FLIPS_PER_EDGE · #edges + 1000` flips ([`FLIPS_PER_EDGE`]). Returns the number of flips
    /// done by this call.
    ///
    /// # Errors
    /// See [`flip_to_delaunay_with_limit`](Self::flip_to_delaunay_with_limit).
    pub fn flip_to_delaunay(&mut self) -> Result<usize, DecError> {
        let limit = FLIPS_PER_EDGE
            .saturating_mul(self.lengths.len())
            .saturating_add(1000);
        self.flip_to_delaunay_with_limit(limit)
    }

    /// Flips edges until every edge is locally Delaunay, at most `max_flips` times.
    ///
    /// All triangles are checked first. Then a stack of edges to check (initially every
    /// interior edge) is worked through: an edge with `cot α + cot β < −TOL·(1 + |cot α| + |cot β|)`
    /// is flipped (`TOL` = [`DELAUNAY_TOLERANCE`], so exactly cocircular quads, such as the
    /// squares of a regular grid, are left alone) — the quad `i, l, j, k` around `e = ij` is laid out in the plane from its
    /// five lengths (i at the origin, j on the x axis, k above and l below it) and the new
    /// length is `|p_k − p_l| = √((x_k − x_l)² + (y_k − y_l)²)`, a sum of squares — and the
    /// four outer edges of the quad are pushed again. Every predicate is evaluated on finite
    /// numbers (a non-finite cotangent is an error, never a silent stop or continue). Edges
    /// whose quad has the same vertex on both sides (`k = l`, a vertex of degree 2) cannot be
    /// flipped without creating a loop; they are left as they are and show up in
    /// [`non_delaunay_edges`](Self::non_delaunay_edges).
    ///
    /// Runs in O(#edges + #flips). Returns the flips done.
    ///
    /// # Errors
    /// * [`DecError::InvalidMetric`] naming the first triangle whose lengths violate a triangle
    ///   inequality (or meet it with equality); [`mollify`](Self::mollify) first repairs that.
    /// * [`DecError::FlipFailed`] naming the edge if a flip produced a non-finite length or a
    ///   degenerate triangle.
    /// * [`DecError::FlipLimit`] with the count if `max_flips` flips were not enough.
    pub fn flip_to_delaunay_with_limit(&mut self, max_flips: usize) -> Result<usize, DecError> {
        for f in 0..self.faces.len() {
            self.area(f)?;
        }
        let ne = self.lengths.len();
        let mut stack: Vec<u32> = (0..ne as u32)
            .rev()
            .filter(|&e| self.twin[self.edge_he[e as usize] as usize] != NONE)
            .collect();
        let mut queued = vec![false; ne];
        for &e in &stack {
            queued[e as usize] = true;
        }
        let mut done = 0usize;
        let result = loop {
            let Some(e) = stack.pop() else {
                break Ok(done);
            };
            let e = e as usize;
            queued[e] = false;
            let Some((a, b)) = self.cot_sum(e)? else {
                continue;
            };
            if locally_delaunay(a, b) {
                continue;
            }
            if done >= max_flips {
                break Err(DecError::FlipLimit {
                    flips: done,
                    limit: max_flips,
                });
            }
            // the input's signposts are taken before the first flip (nothing to pay when the
            // input is Delaunay already)
            self.track_correspondence();
            match self.flip(e) {
                Ok(Some(outer)) => {
                    done += 1;
                    for o in outer {
                        let o = o as usize;
                        if !queued[o] && self.twin[self.edge_he[o] as usize] != NONE {
                            queued[o] = true;
                            stack.push(o as u32);
                        }
                    }
                }
                Ok(None) => {}
                Err(err) => break Err(err),
            }
        };
        self.flips += done;
        if done > 0 {
            self.boundary = std::sync::OnceLock::new();
        }
        result
    }

    /// Flips interior edge `e`; returns the four outer edges of its quad, or `None` when it
    /// cannot be flipped (`k = l`).
    fn flip(&mut self, e: usize) -> Result<Option<[u32; 4]>, DecError> {
        let h = self.edge_he[e] as usize;
        let t = self.twin[h] as usize;
        let (f, g) = (h / 3, t / 3);
        let (hn, hp, tn, tp) = (next(h), prev(h), next(t), prev(t));
        let k = self.faces[f][hp % 3];
        let l = self.faces[g][tp % 3];
        if k == l {
            return Ok(None);
        }
        let len = |x: usize| self.lengths[self.he_edge[x] as usize];
        let (lij, ljk, lki, lil, llj) = (self.lengths[e], len(hn), len(hp), len(tn), len(tp));
        let fail = |length: f64, area: f64| DecError::FlipFailed {
            edge: e,
            length,
            area,
        };
        let af = triangle::area([lij, ljk, lki]).ok_or(fail(f64::NAN, 0.0))?;
        let ag = triangle::area([lij, lil, llj]).ok_or(fail(f64::NAN, 0.0))?;
        let xk = (lij * lij + lki * lki - ljk * ljk) / (2.0 * lij);
        let yk = 2.0 * af / lij;
        let xl = (lij * lij + lil * lil - llj * llj) / (2.0 * lij);
        let yl = -2.0 * ag / lij;
        let lkl = ((xk - xl) * (xk - xl) + (yk - yl) * (yk - yl)).sqrt();
        // the new triangles (k, i, l) and (l, j, k)
        let a1 = triangle::area([lki, lil, lkl]);
        let a2 = triangle::area([llj, ljk, lkl]);
        let (Some(_), Some(_)) = (a1, a2) else {
            return Err(fail(lkl, a1.unwrap_or(0.0).min(a2.unwrap_or(0.0))));
        };
        if !(lkl.is_finite() && lkl > 0.0) {
            return Err(fail(lkl, 0.0));
        }
        // signposts of the new diagonal: k→l turns counter-clockwise from k→i by the angle at
        // k of (k, i, l); l→k turns from l→j by the angle at l of (l, j, k)
        let new_signposts = if self.signpost.is_empty() {
            None
        } else {
            let at_k = triangle::angles([lil, lkl, lki]).ok_or(fail(lkl, 0.0))?[0];
            let at_l = triangle::angles([ljk, lkl, llj]).ok_or(fail(lkl, 0.0))?[0];
            Some((
                self.signpost[hp] + at_k,
                self.signpost[tp] + at_l,
                self.signpost[hp],
                self.signpost[tn],
                self.signpost[tp],
                self.signpost[hn],
            ))
        };
        Ok(Some(self.rewire(e, lkl, new_signposts)))
    }

    /// The combinatorial part of a flip of interior edge `e` (quad `i, l, j, k`, `k ≠ l`):
    /// the triangles become `(k, i, l)` and `(l, j, k)`, edge `e` joins k and l with length
    /// `lkl`; the signposts (`k→l`, `l→k`, then the four outer ones) when tracked. Returns the
    /// four outer edges.
    fn rewire(
        &mut self,
        e: usize,
        lkl: f64,
        new_signposts: Option<(f64, f64, f64, f64, f64, f64)>,
    ) -> [u32; 4] {
        let h = self.edge_he[e] as usize;
        let t = self.twin[h] as usize;
        let (f, g) = (h / 3, t / 3);
        let (hn, hp, tn, tp) = (next(h), prev(h), next(t), prev(t));
        let i = self.faces[f][h % 3];
        let j = self.faces[f][hn % 3];
        let k = self.faces[f][hp % 3];
        let l = self.faces[g][tp % 3];
        let outer = [hp, tn, tp, hn]; // k→i, i→l, l→j, j→k
        let saved: Vec<(u32, u32)> = outer
            .iter()
            .map(|&x| (self.he_edge[x], self.twin[x]))
            .collect();
        self.faces[f] = [k, i, l];
        self.faces[g] = [l, j, k];
        let slots = [3 * f, 3 * f + 1, 3 * g, 3 * g + 1];
        for (&slot, &(edge, tw)) in slots.iter().zip(&saved) {
            self.he_edge[slot] = edge;
            self.twin[slot] = tw;
            if tw != NONE {
                self.twin[tw as usize] = slot as u32;
            }
            self.edge_he[edge as usize] = slot as u32;
        }
        let (d1, d2) = (3 * f + 2, 3 * g + 2);
        self.he_edge[d1] = e as u32;
        self.he_edge[d2] = e as u32;
        self.twin[d1] = d2 as u32;
        self.twin[d2] = d1 as u32;
        self.edge_he[e] = d1 as u32;
        if let Some((kl, lk, ki, il, lj, jk)) = new_signposts {
            let (k, l) = (k as usize, l as usize);
            let sp = &mut self.signpost;
            // slots: f = (k→i, i→l, l→k), g = (l→j, j→k, k→l)
            sp[3 * f] = ki;
            sp[3 * f + 1] = il;
            sp[3 * g] = lj;
            sp[3 * g + 1] = jk;
            let reference = self.correspondence.reference();
            sp[3 * g + 2] = reference.map_or(kl, |r| r.wrap(k, kl));
            sp[3 * f + 2] = reference.map_or(lk, |r| r.wrap(l, lk));
        }
        self.edge_vertices[e] = [k.min(l), k.max(l)];
        self.lengths[e] = lkl;
        self.original[e] = false;
        [saved[0].0, saved[1].0, saved[2].0, saved[3].0]
    }

    /// Flips interior edge `e` and gives it the new length `length`, with no geometric check:
    /// the primitive of flows that change the metric and choose the new length themselves
    /// (the Ptolemy flips of a discrete conformal flow: `ℓ_kl = (ℓ_ik ℓ_jl + ℓ_il ℓ_jk)/ℓ_ij`,
    /// Penner coordinates, whose lengths need not satisfy the triangle inequalities at the
    /// base metric). The triangles of the quad `i, l, j, k` around `e = ij` become `(k, i, l)`
    /// and `(l, j, k)`, keeping their ids, exactly as in
    /// [`flip_to_delaunay`](Self::flip_to_delaunay). Such a flip ends the metric-preserving
    /// correspondence (signposts): afterwards [`trace_edge`](Self::trace_edge) and
    /// [`common_subdivision`](Self::common_subdivision) answer
    /// [`DecError::Unsupported`]. Returns the four outer edges of the quad (`k→i`, `i→l`,
    /// `l→j`, `j→k`), or `None`, changing nothing, for a boundary edge, an edge whose two
    /// triangles are one, or a quad with `k = l`.
    pub fn flip_with_length(&mut self, e: usize, length: f64) -> Option<[u32; 4]> {
        let h = self.edge_he[e] as usize;
        let t = self.twin[h];
        if t == NONE || t as usize / 3 == h / 3 {
            return None;
        }
        let t = t as usize;
        if self.faces[h / 3][prev(h) % 3] == self.faces[t / 3][prev(t) % 3] {
            return None;
        }
        if !matches!(
            self.correspondence,
            signpost::Correspondence::Unavailable(_)
        ) {
            self.signpost.clear();
            self.correspondence = signpost::Correspondence::Unavailable(DecError::Unsupported {
                operator: "intrinsic correspondence".into(),
                dual: "intrinsic-delaunay".into(),
                reason: "flips with a given length changed the metric; the signpost \
                         correspondence holds for metric-preserving flips only"
                    .into(),
            });
        }
        let outer = self.rewire(e, length, None);
        self.flips += 1;
        self.boundary = std::sync::OnceLock::new();
        Some(outer)
    }

    /// The tail vertex of half-edge `h` (`triangles()[h / 3][h % 3]`).
    #[inline]
    pub fn halfedge_tail(&self, h: usize) -> u32 {
        self.faces[h / 3][h % 3]
    }

    /// The head vertex of half-edge `h`.
    #[inline]
    pub fn halfedge_head(&self, h: usize) -> u32 {
        self.faces[h / 3][next(h) % 3]
    }

    /// The edge of every half-edge `3f + c`.
    pub fn halfedge_edges(&self) -> &[u32] {
        &self.he_edge
    }

    /// The twin of every half-edge (`NONE` on the boundary).
    pub fn twins(&self) -> &[u32] {
        &self.twin
    }

    /// One half-edge of every edge.
    pub fn edge_halfedges(&self) -> &[u32] {
        &self.edge_he
    }
}
