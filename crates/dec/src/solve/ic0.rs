//! The incomplete Cholesky factorisation IC(0) of a [`GramSystem`], with the substitutions
//! of the preconditioned conjugate gradients and of Eisenstat's trick.
//!
//! References: J. A. Meijerink, H. A. van der Vorst, "An iterative solution method for linear
//! systems of which the coefficient matrix is a symmetric M-matrix" (1977), for IC(0);
//! S. C. Eisenstat, "Efficient implementation of a class of preconditioned conjugate gradient
//! methods" (1981), for the trick.

use super::gram::GramSystem;
use crate::par;
use std::ops::Range;

/// IC(0) in LDLᵀ form: `A ≈ L D Lᵀ` with `L` unit lower triangular in the lower pattern of
/// `A`, in a fixed-width layout — block-Jacobi when the rows are cut into several blocks (one
/// per thread): the entries coupling two blocks are left out of the factor (and kept apart,
/// for Eisenstat's trick), so that every substitution runs on the blocks in parallel. One
/// block is the plain IC(0).
///
/// The symbolic part (the lower pattern, and for each lower entry `(i, k)` the pairs of
/// entries `(i, m)`, `(k, m)` whose product updates it) is computed once; a numeric
/// factorisation is then one pass over these lists. In the substitutions the entry
/// `(i, i − 1)`, when present, is carried in registers instead of memory: on grids it is the
/// dependency between consecutive rows, and a round trip through memory would double its
/// latency.
pub(super) struct Ic0 {
    /// The row blocks (contiguous, in order).
    blocks: Vec<Range<usize>>,
    /// Strictly lower entries per row (padded).
    width: usize,
    /// How many of each row's entries are real.
    count: Vec<u32>,
    /// Columns (ascending) of each row's strictly lower entries (padding: 0).
    col: Vec<u32>,
    /// The position of each lower entry in the system's value array.
    slot: Vec<u32>,
    /// For each lower entry, `pairs[pair_ptr[e]..pair_ptr[e + 1]]` lists the entries
    /// `(e_im, e_km)` with `m < k` common to rows i and k.
    pair_ptr: Vec<u32>,
    pairs: Vec<(u32, u32)>,
    /// The factor's strictly lower values (padding: 0).
    l: Vec<f64>,
    /// The pivots D and their inverses.
    pub(super) d: Vec<f64>,
    pub(super) inv_d: Vec<f64>,
    /// The entries other than `(i, i − 1)`: `far_width` per row (padded with zeros), their
    /// columns, their positions in `l` (`u32::MAX`: padding) and values.
    far_width: usize,
    far_col: Vec<u32>,
    far_pos: Vec<u32>,
    far_l: Vec<f64>,
    /// The position in `l` of each row's `(i, i − 1)` entry (`u32::MAX`: none), and its value.
    near_pos: Vec<u32>,
    near_l: Vec<f64>,
    /// The entries of `A` between blocks (both triangles), `cross_width` per row: columns,
    /// positions in the system's values (`u32::MAX`: padding) and values.
    cross_width: usize,
    cross_col: Vec<u32>,
    cross_slot: Vec<u32>,
    cross_val: Vec<f64>,
}

impl Ic0 {
    /// The symbolic analysis for `parts` row blocks.
    pub(super) fn new(sys: &GramSystem, parts: usize) -> Self {
        let n = sys.n();
        let w = sys.width();
        let (idx, _) = sys.ell();
        let blocks = par::chunks(n, parts);
        let mut block_of = vec![0usize; n];
        for r in &blocks {
            block_of[r.clone()].fill(r.start);
        }
        let start = |i: usize| block_of[i];
        // A is symmetric, so row i of the layout holds row i: its entries with column < i are
        // the strictly lower part (the padding sits on the diagonal and is skipped); those
        // before the row's block start couple two blocks.
        let mut count = Vec::with_capacity(n);
        let mut cross: Vec<Vec<(u32, u32)>> = vec![Vec::new(); n];
        for i in 0..n {
            let end = blocks.iter().find(|r| r.contains(&i)).map_or(n, |r| r.end);
            let mut c = 0;
            for p in 0..w {
                let k = idx[i * w + p] as usize;
                if k == i {
                    continue;
                }
                if k < start(i) || k >= end {
                    cross[i].push((k as u32, (i * w + p) as u32));
                } else if k < i {
                    c += 1;
                }
            }
            count.push(c as u32);
        }
        let width = count.iter().copied().max().unwrap_or(0) as usize;
        let mut col = vec![0u32; n * width];
        let mut slot = vec![0u32; n * width];
        for i in 0..n {
            let mut s = 0;
            for p in 0..w {
                let k = idx[i * w + p];
                if (k as usize) < i && (k as usize) >= start(i) {
                    col[i * width + s] = k;
                    slot[i * width + s] = (i * w + p) as u32;
                    s += 1;
                }
            }
        }
        let cross_width = cross.iter().map(Vec::len).max().unwrap_or(0);
        let mut cross_col = vec![0u32; n * cross_width];
        let mut cross_slot = vec![u32::MAX; n * cross_width];
        for (i, c) in cross.iter().enumerate() {
            for (q, &(k, e)) in c.iter().enumerate() {
                cross_col[i * cross_width + q] = k;
                cross_slot[i * cross_width + q] = e;
            }
        }
        // the update pairs, by a marker over row i's columns
        let mut mark = vec![u32::MAX; n];
        let mut pair_ptr = Vec::with_capacity(n * width + 1);
        let mut pairs = Vec::new();
        pair_ptr.push(0);
        for i in 0..n {
            let row = i * width;
            let cnt = count[i] as usize;
            for p in 0..cnt {
                mark[col[row + p] as usize] = (row + p) as u32;
            }
            for p in 0..width {
                if p < cnt {
                    let k = col[row + p] as usize;
                    for q in 0..count[k] as usize {
                        let m = col[k * width + q] as usize;
                        let e_im = mark[m];
                        if e_im != u32::MAX && (e_im as usize) < row + p {
                            pairs.push((e_im, (k * width + q) as u32));
                        }
                    }
                }
                pair_ptr.push(pairs.len() as u32);
            }
            for p in 0..cnt {
                mark[col[row + p] as usize] = u32::MAX;
            }
        }
        // split off the (i, i − 1) entries
        let mut near_pos = vec![u32::MAX; n];
        let mut far: Vec<Vec<(u32, u32)>> = vec![Vec::new(); n];
        for i in 0..n {
            for p in 0..count[i] as usize {
                let e = i * width + p;
                if i > 0 && col[e] as usize == i - 1 {
                    near_pos[i] = e as u32;
                } else {
                    far[i].push((col[e], e as u32));
                }
            }
        }
        let far_width = far.iter().map(Vec::len).max().unwrap_or(0);
        // padding points at the row's block start (a valid index in the block's slice)
        let mut far_col: Vec<u32> = (0..n * far_width)
            .map(|e| start(e / far_width.max(1)) as u32)
            .collect();
        let mut far_pos = vec![u32::MAX; n * far_width];
        for (i, f) in far.iter().enumerate() {
            for (q, &(c, e)) in f.iter().enumerate() {
                far_col[i * far_width + q] = c;
                far_pos[i * far_width + q] = e;
            }
        }
        Ic0 {
            blocks,
            width,
            count,
            col,
            slot,
            pair_ptr,
            pairs,
            l: vec![0.0; n * width],
            d: vec![0.0; n],
            inv_d: vec![0.0; n],
            far_width,
            far_col,
            far_pos,
            far_l: vec![0.0; n * far_width],
            near_pos,
            near_l: vec![0.0; n],
            cross_width,
            cross_col,
            cross_slot,
            cross_val: vec![0.0; n * cross_width],
        }
    }

    /// Factorises the current values; `false` on a breakdown (a pivot ≤ 0).
    pub(super) fn factor(&mut self, sys: &GramSystem) -> bool {
        let n = self.d.len();
        let w = self.width;
        let (_, a) = sys.ell();
        let dpos = sys.diag_positions();
        for i in 0..n {
            let row = i * w;
            let mut d = a[dpos[i] as usize];
            for e in row..row + self.count[i] as usize {
                let k = self.col[e] as usize;
                // t = a_ik − Σ_{m < k} L_im D_m L_km over the common columns m
                let mut t = a[self.slot[e] as usize];
                for &(e_im, e_km) in
                    &self.pairs[self.pair_ptr[e] as usize..self.pair_ptr[e + 1] as usize]
                {
                    let m = self.col[e_km as usize] as usize;
                    t -= self.l[e_im as usize] * self.d[m] * self.l[e_km as usize];
                }
                let lik = t * self.inv_d[k];
                self.l[e] = lik;
                d -= lik * t;
            }
            if !(d > 0.0 && d.is_finite()) {
                return false;
            }
            self.d[i] = d;
            self.inv_d[i] = 1.0 / d;
        }
        for i in 0..n {
            let np = self.near_pos[i];
            self.near_l[i] = if np == u32::MAX {
                0.0
            } else {
                self.l[np as usize]
            };
        }
        for (cv, &e) in self.cross_val.iter_mut().zip(&self.cross_slot) {
            *cv = if e == u32::MAX { 0.0 } else { a[e as usize] };
        }
        for (fl, &e) in self.far_l.iter_mut().zip(&self.far_pos) {
            *fl = if e == u32::MAX {
                0.0
            } else {
                self.l[e as usize]
            };
        }
        true
    }

    /// Whether the factorisation has no fill interactions (every update list is empty):
    /// then `L D = D + tril(A)` within the blocks and Eisenstat's trick applies.
    pub(super) fn no_fill(&self) -> bool {
        self.pairs.is_empty()
    }

    /// The row blocks.
    pub(super) fn blocks(&self) -> &[Range<usize>] {
        &self.blocks
    }

    /// The far entries of row `i`: (columns, values).
    #[inline(always)]
    fn far(&self, i: usize) -> (&[u32], &[f64]) {
        let w = self.far_width;
        (
            &self.far_col[i * w..(i + 1) * w],
            &self.far_l[i * w..(i + 1) * w],
        )
    }

    /// `z = (L D Lᵀ)⁻¹ r` for `K` interleaved vectors (`y` is scratch); returns `rᵀz` per
    /// channel.
    pub(super) fn apply<const K: usize>(
        &self,
        r: &[f64],
        z: &mut [f64],
        y: &mut Vec<f64>,
    ) -> [f64; K] {
        y.resize(self.d.len() * K, 0.0);
        let parts = par::for_blocks(&self.blocks, K, [z, y], |_, rows, [z, y]| {
            self.apply_block::<K>(rows, r, z, y)
        });
        sum(&parts)
    }

    /// [`apply`](Self::apply) on the rows `rows` (`z`, `y`: their part).
    fn apply_block<const K: usize>(
        &self,
        rows: Range<usize>,
        r: &[f64],
        z: &mut [f64],
        y: &mut [f64],
    ) -> [f64; K] {
        let s = rows.start;
        // forward: L y = r; z receives D⁻¹ y
        let mut prev = [0.0; K];
        for i in rows.clone() {
            let li = i - s;
            let mut acc = [0.0; K];
            acc.copy_from_slice(&r[i * K..(i + 1) * K]);
            let (cols, ls) = self.far(i);
            for (&k, &l) in cols.iter().zip(ls) {
                let k = k as usize - s;
                let yk = &y[K * k..K * k + K];
                for c in 0..K {
                    acc[c] -= l * yk[c];
                }
            }
            let nl = self.near_l[i];
            for c in 0..K {
                acc[c] -= nl * prev[c];
            }
            y[li * K..(li + 1) * K].copy_from_slice(&acc);
            let di = self.inv_d[i];
            let zi = &mut z[li * K..(li + 1) * K];
            for c in 0..K {
                zi[c] = acc[c] * di;
            }
            prev = acc;
        }
        // backward: Lᵀ z = D⁻¹ y, as a scatter from each finished zᵢ (the update of zᵢ₋₁
        // carried in `carry`)
        let mut rz = [0.0; K];
        let mut carry = [0.0; K];
        for i in rows.rev() {
            let li = i - s;
            let mut zi = [0.0; K];
            let zs = &mut z[li * K..(li + 1) * K];
            for c in 0..K {
                zi[c] = zs[c] - carry[c];
                zs[c] = zi[c];
            }
            let ri = &r[i * K..(i + 1) * K];
            for c in 0..K {
                rz[c] += ri[c] * zi[c];
            }
            let (cols, ls) = self.far(i);
            for (&k, &l) in cols.iter().zip(ls) {
                let k = k as usize - s;
                let zk = &mut z[K * k..K * k + K];
                for c in 0..K {
                    zk[c] -= l * zi[c];
                }
            }
            let nl = self.near_l[i];
            for c in 0..K {
                carry[c] = nl * zi[c];
            }
        }
        rz
    }

    /// `z = L⁻¹ r` (unit lower); returns `zᵀ D⁻¹ z` per channel.
    pub(super) fn forward_unit<const K: usize>(&self, r: &[f64], z: &mut [f64]) -> [f64; K] {
        let parts = par::for_blocks(&self.blocks, K, [z], |_, rows, [z]| {
            let s = rows.start;
            let mut prev = [0.0; K];
            let mut dot = [0.0; K];
            for i in rows {
                let li = i - s;
                let mut acc = [0.0; K];
                acc.copy_from_slice(&r[i * K..(i + 1) * K]);
                let (cols, ls) = self.far(i);
                for (&k, &l) in cols.iter().zip(ls) {
                    let k = k as usize - s;
                    let zk = &z[K * k..K * k + K];
                    for c in 0..K {
                        acc[c] -= l * zk[c];
                    }
                }
                let nl = self.near_l[i];
                let di = self.inv_d[i];
                for c in 0..K {
                    acc[c] -= nl * prev[c];
                    dot[c] += acc[c] * acc[c] * di;
                }
                z[li * K..(li + 1) * K].copy_from_slice(&acc);
                prev = acc;
            }
            dot
        });
        sum(&parts)
    }

    /// `t = L⁻ᵀ (D⁻¹ v)` (unit upper), as a scatter from each finished tᵢ.
    pub(super) fn backward_scaled<const K: usize>(&self, v: &[f64], t: &mut [f64]) {
        let mut v = v.to_vec();
        self.backward_update::<K, false>(&mut v, &[], [0.0; K], [0.0; K], t);
    }

    /// [`backward_scaled`](Self::backward_scaled) of `v`, where with `UPDATE` each `vᵢ` is
    /// first replaced by `on·Dᵢ rᵢ + β vᵢ` (the search-direction update of conjugate
    /// gradients, fused into the sweep).
    pub(super) fn backward_update<const K: usize, const UPDATE: bool>(
        &self,
        v: &mut [f64],
        r: &[f64],
        on: [f64; K],
        beta: [f64; K],
        t: &mut [f64],
    ) {
        par::for_blocks(&self.blocks, K, [v, t], |_, rows, [v, t]| {
            let s = rows.start;
            t.fill(0.0);
            let mut carry = [0.0; K];
            for i in rows.rev() {
                let li = i - s;
                let di = self.inv_d[i];
                let vi = &mut v[li * K..(li + 1) * K];
                if UPDATE {
                    let ri = &r[i * K..(i + 1) * K];
                    let dd = self.d[i];
                    for c in 0..K {
                        vi[c] = on[c] * dd * ri[c] + beta[c] * vi[c];
                    }
                }
                let mut ti = [0.0; K];
                let ts = &mut t[li * K..(li + 1) * K];
                for c in 0..K {
                    ti[c] = vi[c] * di + ts[c] - carry[c];
                    ts[c] = ti[c];
                }
                let (cols, ls) = self.far(i);
                for (&k, &l) in cols.iter().zip(ls) {
                    let k = k as usize - s;
                    let tk = &mut t[K * k..K * k + K];
                    for c in 0..K {
                        tk[c] -= l * ti[c];
                    }
                }
                let nl = self.near_l[i];
                for c in 0..K {
                    carry[c] = nl * ti[c];
                }
            }
        });
    }

    /// `out = D Lᵀ x`.
    pub(super) fn dlt_mul<const K: usize>(&self, x: &[f64], out: &mut [f64]) {
        par::for_blocks(&self.blocks, K, [out], |_, rows, [out]| {
            let s = rows.start;
            out.copy_from_slice(&x[s * K..rows.end * K]);
            for i in rows.clone() {
                let mut xi = [0.0; K];
                xi.copy_from_slice(&x[i * K..(i + 1) * K]);
                let (cols, ls) = self.far(i);
                for (&k, &l) in cols.iter().zip(ls) {
                    let k = k as usize - s;
                    let ok = &mut out[K * k..K * k + K];
                    for c in 0..K {
                        ok[c] += l * xi[c];
                    }
                }
                if i > s {
                    let nl = self.near_l[i];
                    let ok = &mut out[K * (i - 1 - s)..K * (i - s)];
                    for c in 0..K {
                        ok[c] += nl * xi[c];
                    }
                }
            }
            for (oc, &d) in out.chunks_exact_mut(K).zip(&self.d[rows]) {
                for o in oc {
                    *o *= d;
                }
            }
        });
    }

    /// First `p ← on·D r + β p`, then `q = t + D⁻¹ L⁻¹ (p − K t + C t)` with
    /// `t = L⁻ᵀ D⁻¹ p` (left in `t`; `C` the entries between blocks): the Eisenstat form of
    /// `P⁻¹ A P⁻ᵀ p`. Returns `pᵀq` per channel.
    #[allow(clippy::too_many_arguments)]
    pub(super) fn eisenstat_apply<const K: usize>(
        &self,
        p: &mut [f64],
        r: &[f64],
        on: [f64; K],
        beta: [f64; K],
        kdiag: &[f64],
        t: &mut [f64],
        u: &mut [f64],
        q: &mut [f64],
    ) -> [f64; K] {
        self.backward_update::<K, true>(p, r, on, beta, t);
        let (p, t) = (&*p, &*t);
        let cw = self.cross_width;
        // forward: u = L⁻¹ (p − K t + C t); q = t + D⁻¹ u
        let parts = par::for_blocks(&self.blocks, K, [u, q], |_, rows, [u, q]| {
            let s = rows.start;
            let mut prev = [0.0; K];
            let mut dot = [0.0; K];
            for i in rows {
                let li = i - s;
                let ki = kdiag[i];
                let mut acc = [0.0; K];
                let (pi, ti) = (&p[i * K..(i + 1) * K], &t[i * K..(i + 1) * K]);
                for c in 0..K {
                    acc[c] = pi[c] - ki * ti[c];
                }
                for (&k, &a) in self.cross_col[i * cw..(i + 1) * cw]
                    .iter()
                    .zip(&self.cross_val[i * cw..(i + 1) * cw])
                {
                    let tk = &t[K * k as usize..K * k as usize + K];
                    for c in 0..K {
                        acc[c] += a * tk[c];
                    }
                }
                let (cols, ls) = self.far(i);
                for (&k, &l) in cols.iter().zip(ls) {
                    let k = k as usize - s;
                    let uk = &u[K * k..K * k + K];
                    for c in 0..K {
                        acc[c] -= l * uk[c];
                    }
                }
                let nl = self.near_l[i];
                for c in 0..K {
                    acc[c] -= nl * prev[c];
                }
                prev = acc;
                u[li * K..(li + 1) * K].copy_from_slice(&acc);
                let di = self.inv_d[i];
                let qi = &mut q[li * K..(li + 1) * K];
                for c in 0..K {
                    qi[c] = ti[c] + di * acc[c];
                    dot[c] += pi[c] * qi[c];
                }
            }
            dot
        });
        sum(&parts)
    }
}

/// The per-channel sums of the blocks' partial sums, in block order.
pub(super) fn sum<const K: usize>(parts: &[[f64; K]]) -> [f64; K] {
    let mut s = [0.0; K];
    for p in parts {
        for c in 0..K {
            s[c] += p[c];
        }
    }
    s
}
