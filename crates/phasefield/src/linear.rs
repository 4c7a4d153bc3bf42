//! The linear solves of the alternation: direct refactorisation, or conjugate gradients
//! warm-started from the previous solution with a choice of preconditioners.
//!
//! Every conjugate-gradient variant starts from the current state, so each of its iterates
//! lowers the quadratic it minimises: a stopped CG step never raises the AT energy.

use crate::PhaseFieldError;
use crate::gram::GramSystem;
use faer::MatMut;
use std::time::Instant;
use stokes_dec::solve::SpdSolver;

/// The preconditioner of [`SolverStrategy::Cg`].
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum Preconditioner {
    /// The inverse diagonal.
    Jacobi,
    /// The incomplete Cholesky factorisation IC(0) in the pattern of the matrix, refactored
    /// at every solve (`O(nnz)`); Jacobi for a solve whose IC(0) breaks down (a pivot ≤ 0).
    #[default]
    IncompleteCholesky,
}

/// How the two linear systems of each alternation are solved.
///
/// Both systems keep their sparsity pattern for the whole run: the pattern, its slot map and
/// (for the factorisations) the symbolic analysis are computed once.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum SolverStrategy {
    /// A numeric sparse Cholesky refactorisation of the new matrix at every solve (faer's,
    /// symbolic analysis once), then one forward/backward substitution for all channels at
    /// once: exact minimisation at each step, as in the reference implementation (which also
    /// redoes the symbolic analysis).
    Direct,
    /// Conjugate gradients warm-started from the previous solution and preconditioned by the
    /// most recent Cholesky factor (of an earlier matrix of the same system); the system is
    /// refactorised and solved directly at its first solve, after a change of ε or λ (which
    /// rescales whole terms of the v-system), when the previous solve needed more than
    /// `refactor_after` iterations, or when `max_iterations` are not enough.
    Pcg {
        /// Stop when `‖b − A x‖₂ ≤ rtol · ‖b‖₂` for every channel.
        rtol: f64,
        /// Refactorise before the next solve once a solve needed more iterations than this.
        refactor_after: usize,
        /// Give up on the stale factor after this many iterations: refactorise, solve
        /// directly.
        max_iterations: usize,
    },
    /// Conjugate gradients warm-started from the previous solution with a cheap
    /// preconditioner and no factorisation: all channels iterate together, so each matrix
    /// product reads the matrix once for all of them. The default (`rtol` 1e-6,
    /// incomplete Cholesky): the fastest measured on images (docs/phasefield.md).
    Cg {
        /// Stop when `‖b − A x‖₂ ≤ rtol · ‖b‖₂` for every channel.
        rtol: f64,
        /// At most this many iterations per solve; then [`PhaseFieldError::NotConverged`].
        max_iterations: usize,
        /// Which preconditioner.
        preconditioner: Preconditioner,
    },
}

impl Default for SolverStrategy {
    /// `Cg { rtol: 1e-6, max_iterations: 2000, preconditioner: IncompleteCholesky }`.
    fn default() -> Self {
        SolverStrategy::Cg {
            rtol: 1e-6,
            max_iterations: 2000,
            preconditioner: Preconditioner::IncompleteCholesky,
        }
    }
}

impl SolverStrategy {
    /// The relative residual tolerance (0 for [`Direct`](Self::Direct)).
    pub fn rtol(&self) -> f64 {
        match *self {
            SolverStrategy::Direct => 0.0,
            SolverStrategy::Pcg { rtol, .. } | SolverStrategy::Cg { rtol, .. } => rtol,
        }
    }
}

/// Counters of one system's solves.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct SystemStats {
    /// Linear solves (one per alternation; all channels together count once).
    pub solves: usize,
    /// Numeric Cholesky factorisations (the first includes the symbolic analysis).
    pub factorizations: usize,
    /// Conjugate-gradient iterations, summed over the solves.
    pub cg_iterations: usize,
    /// Seconds spent factorising (complete or incomplete; symbolic analysis included).
    pub factor_seconds: f64,
    /// Seconds spent in substitutions and conjugate gradients.
    pub solve_seconds: f64,
}

/// IC(0) in LDLᵀ form: `A ≈ L D Lᵀ` with `L` unit lower triangular in the lower pattern of
/// `A`, in a fixed-width layout.
///
/// The symbolic part (the lower pattern, and for each lower entry `(i, k)` the pairs of
/// entries `(i, m)`, `(k, m)` whose product updates it) is computed once; a numeric
/// factorisation is then one pass over these lists. In the substitutions the entry
/// `(i, i − 1)`, when present, is carried in registers instead of memory: on grids it is the
/// dependency between consecutive rows, and a round trip through memory would double its
/// latency.
struct Ic0 {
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
    d: Vec<f64>,
    inv_d: Vec<f64>,
    /// The entries other than `(i, i − 1)`: `far_width` per row (padded with zeros), their
    /// columns, their positions in `l` (`u32::MAX`: padding) and values.
    far_width: usize,
    far_col: Vec<u32>,
    far_pos: Vec<u32>,
    far_l: Vec<f64>,
    /// The position in `l` of each row's `(i, i − 1)` entry (`u32::MAX`: none), and its value.
    near_pos: Vec<u32>,
    near_l: Vec<f64>,
}

impl Ic0 {
    fn new(sys: &GramSystem) -> Self {
        let n = sys.n();
        let w = sys.width();
        let (idx, _) = sys.ell();
        // A is symmetric, so row i of the layout holds row i: its entries with column < i are
        // the strictly lower part (the padding sits on the diagonal and is skipped).
        let mut count = Vec::with_capacity(n);
        for i in 0..n {
            let c = idx[i * w..(i + 1) * w]
                .iter()
                .filter(|&&k| (k as usize) < i)
                .count();
            count.push(c as u32);
        }
        let width = count.iter().copied().max().unwrap_or(0) as usize;
        let mut col = vec![0u32; n * width];
        let mut slot = vec![0u32; n * width];
        for i in 0..n {
            let mut s = 0;
            for p in 0..w {
                let k = idx[i * w + p];
                if (k as usize) < i {
                    col[i * width + s] = k;
                    slot[i * width + s] = (i * w + p) as u32;
                    s += 1;
                }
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
        let mut far_col = vec![0u32; n * far_width];
        let mut far_pos = vec![u32::MAX; n * far_width];
        for (i, f) in far.iter().enumerate() {
            for (q, &(c, e)) in f.iter().enumerate() {
                far_col[i * far_width + q] = c;
                far_pos[i * far_width + q] = e;
            }
        }
        Ic0 {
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
        }
    }

    /// Factorises the current values; `false` on a breakdown (a pivot ≤ 0).
    fn factor(&mut self, sys: &GramSystem) -> bool {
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
        for (fl, &e) in self.far_l.iter_mut().zip(&self.far_pos) {
            *fl = if e == u32::MAX {
                0.0
            } else {
                self.l[e as usize]
            };
        }
        true
    }

    /// `z = (L D Lᵀ)⁻¹ r` for `K` interleaved vectors (`y` is scratch); returns `rᵀz` per
    /// channel.
    fn apply<const K: usize>(&self, r: &[f64], z: &mut [f64], y: &mut Vec<f64>) -> [f64; K] {
        let n = self.d.len();
        let w = self.far_width;
        y.resize(n * K, 0.0);
        // forward: L y = r; z receives D⁻¹ y
        let mut prev = [0.0; K];
        for i in 0..n {
            let mut acc = [0.0; K];
            acc.copy_from_slice(&r[i * K..(i + 1) * K]);
            let (cols, ls) = (
                &self.far_col[i * w..(i + 1) * w],
                &self.far_l[i * w..(i + 1) * w],
            );
            for (&k, &l) in cols.iter().zip(ls) {
                let yk = &y[K * k as usize..K * k as usize + K];
                for c in 0..K {
                    acc[c] -= l * yk[c];
                }
            }
            let nl = self.near_l[i];
            for c in 0..K {
                acc[c] -= nl * prev[c];
            }
            y[i * K..(i + 1) * K].copy_from_slice(&acc);
            let di = self.inv_d[i];
            let zi = &mut z[i * K..(i + 1) * K];
            for c in 0..K {
                zi[c] = acc[c] * di;
            }
            prev = acc;
        }
        // backward: Lᵀ z = D⁻¹ y, as a scatter from each finished zᵢ (the update of zᵢ₋₁
        // carried in `carry`)
        let mut rz = [0.0; K];
        let mut carry = [0.0; K];
        for i in (0..n).rev() {
            let mut zi = [0.0; K];
            let zs = &mut z[i * K..(i + 1) * K];
            for c in 0..K {
                zi[c] = zs[c] - carry[c];
                zs[c] = zi[c];
            }
            let ri = &r[i * K..(i + 1) * K];
            for c in 0..K {
                rz[c] += ri[c] * zi[c];
            }
            let (cols, ls) = (
                &self.far_col[i * w..(i + 1) * w],
                &self.far_l[i * w..(i + 1) * w],
            );
            for (&k, &l) in cols.iter().zip(ls) {
                let zk = &mut z[K * k as usize..K * k as usize + K];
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

    /// Whether the factorisation has no fill interactions (every update list is empty):
    /// then `L D = D + tril(A)` and Eisenstat's trick applies.
    fn no_fill(&self) -> bool {
        self.pairs.is_empty()
    }

    /// `z = L⁻¹ r` (unit lower); returns `zᵀ D⁻¹ z` per channel.
    fn forward_unit<const K: usize>(&self, r: &[f64], z: &mut [f64]) -> [f64; K] {
        let n = self.d.len();
        let w = self.far_width;
        let mut prev = [0.0; K];
        let mut dot = [0.0; K];
        for i in 0..n {
            let mut acc = [0.0; K];
            acc.copy_from_slice(&r[i * K..(i + 1) * K]);
            for (&k, &l) in self.far_col[i * w..(i + 1) * w]
                .iter()
                .zip(&self.far_l[i * w..(i + 1) * w])
            {
                let zk = &z[K * k as usize..K * k as usize + K];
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
            z[i * K..(i + 1) * K].copy_from_slice(&acc);
            prev = acc;
        }
        dot
    }

    /// `t = L⁻ᵀ (D⁻¹ v)` (unit upper), as a scatter from each finished tᵢ.
    fn backward_scaled<const K: usize>(&self, v: &[f64], t: &mut [f64]) {
        let mut v = v.to_vec();
        self.backward_update::<K, false>(&mut v, &[], [0.0; K], [0.0; K], t);
    }

    /// [`backward_scaled`](Self::backward_scaled) of `v`, where with `UPDATE` each `vᵢ` is
    /// first replaced by `on·Dᵢ rᵢ + β vᵢ` (the search-direction update of conjugate
    /// gradients, fused into the sweep).
    fn backward_update<const K: usize, const UPDATE: bool>(
        &self,
        v: &mut [f64],
        r: &[f64],
        on: [f64; K],
        beta: [f64; K],
        t: &mut [f64],
    ) {
        let n = self.d.len();
        let w = self.far_width;
        t.fill(0.0);
        let mut carry = [0.0; K];
        for i in (0..n).rev() {
            let di = self.inv_d[i];
            let vi = &mut v[i * K..(i + 1) * K];
            if UPDATE {
                let ri = &r[i * K..(i + 1) * K];
                let dd = self.d[i];
                for c in 0..K {
                    vi[c] = on[c] * dd * ri[c] + beta[c] * vi[c];
                }
            }
            let mut ti = [0.0; K];
            let ts = &mut t[i * K..(i + 1) * K];
            for c in 0..K {
                ti[c] = vi[c] * di + ts[c] - carry[c];
                ts[c] = ti[c];
            }
            for (&k, &l) in self.far_col[i * w..(i + 1) * w]
                .iter()
                .zip(&self.far_l[i * w..(i + 1) * w])
            {
                let tk = &mut t[K * k as usize..K * k as usize + K];
                for c in 0..K {
                    tk[c] -= l * ti[c];
                }
            }
            let nl = self.near_l[i];
            for c in 0..K {
                carry[c] = nl * ti[c];
            }
        }
    }

    /// `out = D Lᵀ x`.
    fn dlt_mul<const K: usize>(&self, x: &[f64], out: &mut [f64]) {
        let n = self.d.len();
        let w = self.far_width;
        out.copy_from_slice(x);
        for i in 0..n {
            let mut xi = [0.0; K];
            xi.copy_from_slice(&x[i * K..(i + 1) * K]);
            for (&k, &l) in self.far_col[i * w..(i + 1) * w]
                .iter()
                .zip(&self.far_l[i * w..(i + 1) * w])
            {
                let ok = &mut out[K * k as usize..K * k as usize + K];
                for c in 0..K {
                    ok[c] += l * xi[c];
                }
            }
            if i > 0 {
                let nl = self.near_l[i];
                let ok = &mut out[K * (i - 1)..K * i];
                for c in 0..K {
                    ok[c] += nl * xi[c];
                }
            }
        }
        for (oc, &d) in out.chunks_exact_mut(K).zip(&self.d) {
            for o in oc {
                *o *= d;
            }
        }
    }

    /// First `p ← on·D r + β p`, then `q = t + D⁻¹ L⁻¹ (p − K t)` with `t = L⁻ᵀ D⁻¹ p` (left
    /// in `t`): the Eisenstat form of `P⁻¹ A P⁻ᵀ p`. Returns `pᵀq` per channel.
    #[allow(clippy::too_many_arguments)]
    fn eisenstat_apply<const K: usize>(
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
        let n = self.d.len();
        let w = self.far_width;
        // forward: u = L⁻¹ (p − K t); q = t + D⁻¹ u
        let mut prev = [0.0; K];
        let mut dot = [0.0; K];
        for i in 0..n {
            let ki = kdiag[i];
            let mut acc = [0.0; K];
            let (pi, ti) = (&p[i * K..(i + 1) * K], &t[i * K..(i + 1) * K]);
            for c in 0..K {
                acc[c] = pi[c] - ki * ti[c];
            }
            for (&k, &l) in self.far_col[i * w..(i + 1) * w]
                .iter()
                .zip(&self.far_l[i * w..(i + 1) * w])
            {
                let uk = &u[K * k as usize..K * k as usize + K];
                for c in 0..K {
                    acc[c] -= l * uk[c];
                }
            }
            let nl = self.near_l[i];
            for c in 0..K {
                acc[c] -= nl * prev[c];
            }
            prev = acc;
            u[i * K..(i + 1) * K].copy_from_slice(&acc);
            let di = self.inv_d[i];
            let qi = &mut q[i * K..(i + 1) * K];
            for c in 0..K {
                qi[c] = ti[c] + di * acc[c];
                dot[c] += pi[c] * qi[c];
            }
        }
        dot
    }
}

/// The preconditioner of one CG solve.
enum Precond<'a> {
    Jacobi(&'a [f64]),
    Ic0(&'a Ic0, &'a mut Vec<f64>),
    Cholesky(&'a mut SpdSolver, &'a mut Vec<f64>),
}

impl Precond<'_> {
    /// `z = M⁻¹ r`; returns `rᵀz` per channel.
    fn apply<const K: usize>(
        &mut self,
        r: &[f64],
        z: &mut [f64],
        n: usize,
    ) -> Result<[f64; K], DecErr> {
        let mut rz = [0.0; K];
        match self {
            Precond::Jacobi(d) => {
                for ((zc, rc), &di) in z.chunks_exact_mut(K).zip(r.chunks_exact(K)).zip(d.iter()) {
                    for c in 0..K {
                        zc[c] = rc[c] * di;
                        rz[c] += rc[c] * zc[c];
                    }
                }
            }
            Precond::Ic0(f, y) => {
                rz = f.apply::<K>(r, z, y);
            }
            Precond::Cholesky(s, buf) => {
                buf.resize(n * K, 0.0);
                for i in 0..n {
                    for c in 0..K {
                        buf[c * n + i] = r[i * K + c];
                    }
                }
                s.solve_many(MatMut::from_column_major_slice_mut(buf, n, K))?;
                for i in 0..n {
                    for c in 0..K {
                        z[i * K + c] = buf[c * n + i];
                        rz[c] += r[i * K + c] * z[i * K + c];
                    }
                }
            }
        }
        Ok(rz)
    }
}

type DecErr = stokes_dec::DecError;

/// The solver of one system: its factor (if any), its policy and its counters.
pub(crate) struct LinearSolver {
    name: &'static str,
    strategy: SolverStrategy,
    chol: Option<SpdSolver>,
    ic0: Option<Ic0>,
    refactor_pending: bool,
    pub(crate) stats: SystemStats,
    /// Scratch: interleaved n × k blocks.
    x: Vec<f64>,
    b: Vec<f64>,
    r: Vec<f64>,
    z: Vec<f64>,
    p: Vec<f64>,
    q: Vec<f64>,
    col: Vec<f64>,
    csc: Vec<f64>,
}

impl LinearSolver {
    pub(crate) fn new(name: &'static str, strategy: SolverStrategy) -> Self {
        LinearSolver {
            name,
            strategy,
            chol: None,
            ic0: None,
            refactor_pending: true,
            stats: SystemStats::default(),
            x: Vec::new(),
            b: Vec::new(),
            r: Vec::new(),
            z: Vec::new(),
            p: Vec::new(),
            q: Vec::new(),
            col: Vec::new(),
            csc: Vec::new(),
        }
    }

    /// The matrix changed in a way the old factor does not follow (ε or λ changed).
    pub(crate) fn invalidate(&mut self) {
        self.refactor_pending = true;
    }

    fn factorize(&mut self, sys: &GramSystem) -> Result<(), PhaseFieldError> {
        let t = Instant::now();
        match &mut self.chol {
            Some(c) => {
                sys.csc_values(&mut self.csc);
                c.refactor_values(&self.csc)?
            }
            None => self.chol = Some(SpdSolver::new(&sys.to_sparse())?),
        }
        self.stats.factorizations += 1;
        self.stats.factor_seconds += t.elapsed().as_secs_f64();
        self.refactor_pending = false;
        Ok(())
    }

    /// Solves `A xᵢ = bᵢ` for every channel `i`, `x` holding the warm start on entry.
    pub(crate) fn solve(
        &mut self,
        sys: &GramSystem,
        b: &[Vec<f64>],
        x: &mut [Vec<f64>],
    ) -> Result<(), PhaseFieldError> {
        self.stats.solves += 1;
        match self.strategy {
            SolverStrategy::Direct => {
                self.factorize(sys)?;
                self.direct(sys, b, x)
            }
            SolverStrategy::Pcg {
                rtol,
                refactor_after,
                max_iterations,
            } => {
                if self.refactor_pending || self.chol.is_none() {
                    self.factorize(sys)?;
                    return self.direct(sys, b, x);
                }
                let (it, res) = self.run_cg(sys, b, x, rtol, max_iterations, Kind::Cholesky)?;
                if res > rtol {
                    self.factorize(sys)?;
                    return self.direct(sys, b, x);
                }
                if it > refactor_after {
                    self.refactor_pending = true;
                }
                Ok(())
            }
            SolverStrategy::Cg {
                rtol,
                max_iterations,
                preconditioner,
            } => {
                let kind = match preconditioner {
                    Preconditioner::Jacobi => Kind::Jacobi,
                    Preconditioner::IncompleteCholesky => {
                        let t = Instant::now();
                        let f = self.ic0.get_or_insert_with(|| Ic0::new(sys));
                        let ok = f.factor(sys);
                        self.stats.factor_seconds += t.elapsed().as_secs_f64();
                        if ok { Kind::Ic0 } else { Kind::Jacobi }
                    }
                };
                let (it, res) = self.run_cg(sys, b, x, rtol, max_iterations, kind)?;
                if res > rtol {
                    return Err(PhaseFieldError::NotConverged {
                        system: self.name,
                        iterations: it,
                        residual: res,
                    });
                }
                Ok(())
            }
        }
    }

    /// One substitution with the current (exact) factor, all channels at once.
    fn direct(
        &mut self,
        sys: &GramSystem,
        b: &[Vec<f64>],
        x: &mut [Vec<f64>],
    ) -> Result<(), PhaseFieldError> {
        let t = Instant::now();
        let n = sys.n();
        let k = b.len();
        let mut buf = std::mem::take(&mut self.col);
        buf.clear();
        for bi in b {
            buf.extend_from_slice(bi);
        }
        let chol = self.chol.as_mut().expect("factorised");
        let r = chol.solve_many(MatMut::from_column_major_slice_mut(&mut buf, n, k));
        if r.is_ok() {
            for (i, xi) in x.iter_mut().enumerate() {
                xi.copy_from_slice(&buf[i * n..(i + 1) * n]);
            }
        }
        self.col = buf;
        self.stats.solve_seconds += t.elapsed().as_secs_f64();
        Ok(r?)
    }

    /// Interleaves, runs CG, de-interleaves, by groups of at most 3 channels; returns the
    /// iterations (of the slowest group) and the largest final relative residual (of the
    /// recurrence).
    fn run_cg(
        &mut self,
        sys: &GramSystem,
        b: &[Vec<f64>],
        x: &mut [Vec<f64>],
        rtol: f64,
        max_iterations: usize,
        kind: Kind,
    ) -> Result<(usize, f64), PhaseFieldError> {
        let t = Instant::now();
        let inv_diag: Vec<f64> = match kind {
            Kind::Jacobi => sys
                .diagonal()
                .iter()
                .map(|&d| if d > 0.0 { 1.0 / d } else { 1.0 })
                .collect(),
            _ => Vec::new(),
        };
        let mut col = std::mem::take(&mut self.col);
        let mut chol = self.chol.take();
        let mut work = Work {
            x: std::mem::take(&mut self.x),
            b: std::mem::take(&mut self.b),
            r: std::mem::take(&mut self.r),
            z: std::mem::take(&mut self.z),
            p: std::mem::take(&mut self.p),
            q: std::mem::take(&mut self.q),
        };
        let mut out = Ok((0, 0.0f64));
        let mut start = 0;
        while start < b.len() {
            let k = (b.len() - start).min(3);
            let pre = match kind {
                Kind::Jacobi => Precond::Jacobi(&inv_diag),
                Kind::Ic0 => Precond::Ic0(self.ic0.as_ref().expect("factorised"), &mut col),
                Kind::Cholesky => Precond::Cholesky(chol.as_mut().expect("factorised"), &mut col),
            };
            let (bg, xg) = (&b[start..start + k], &mut x[start..start + k]);
            let eisenstat =
                matches!(kind, Kind::Ic0) && self.ic0.as_ref().is_some_and(Ic0::no_fill);
            let r = if eisenstat {
                let f = self.ic0.as_ref().expect("factorised");
                Ok(match k {
                    1 => cg_eisenstat::<1>(sys, f, bg, xg, rtol, max_iterations, &mut work),
                    2 => cg_eisenstat::<2>(sys, f, bg, xg, rtol, max_iterations, &mut work),
                    _ => cg_eisenstat::<3>(sys, f, bg, xg, rtol, max_iterations, &mut work),
                })
            } else {
                match k {
                    1 => cg::<1>(sys, bg, xg, rtol, max_iterations, pre, &mut work),
                    2 => cg::<2>(sys, bg, xg, rtol, max_iterations, pre, &mut work),
                    _ => cg::<3>(sys, bg, xg, rtol, max_iterations, pre, &mut work),
                }
            };
            match (r, &mut out) {
                (Ok((it, res)), Ok((i0, r0))) => {
                    self.stats.cg_iterations += it;
                    *i0 = (*i0).max(it);
                    *r0 = r0.max(res);
                }
                (Err(e), _) => {
                    out = Err(e);
                    break;
                }
                _ => {}
            }
            start += k;
        }
        self.x = work.x;
        self.b = work.b;
        self.r = work.r;
        self.z = work.z;
        self.p = work.p;
        self.q = work.q;
        self.chol = chol;
        self.col = col;
        self.stats.solve_seconds += t.elapsed().as_secs_f64();
        out
    }
}

#[derive(Clone, Copy)]
enum Kind {
    Jacobi,
    Ic0,
    Cholesky,
}

struct Work {
    x: Vec<f64>,
    b: Vec<f64>,
    r: Vec<f64>,
    z: Vec<f64>,
    p: Vec<f64>,
    q: Vec<f64>,
}

/// Preconditioned conjugate gradients on `K` systems with one matrix, interleaved and in
/// lockstep (a channel that has converged stops moving); `x` holds the warm start and
/// receives the result. Converged when `rᵀM⁻¹r ≤ rtol² bᵀM⁻¹b` (the preconditioned residual
/// norm, the one conjugate gradients compute anyway). Returns the iterations and the largest
/// final relative residual in that norm.
fn cg<const K: usize>(
    sys: &GramSystem,
    b: &[Vec<f64>],
    x: &mut [Vec<f64>],
    rtol: f64,
    max_iterations: usize,
    mut pre: Precond<'_>,
    w: &mut Work,
) -> Result<(usize, f64), PhaseFieldError> {
    let n = sys.n();
    for v in [&mut w.x, &mut w.b, &mut w.r, &mut w.z, &mut w.p, &mut w.q] {
        // every entry is written before it is read
        v.resize(n * K, 0.0);
    }
    interleave::<K>(x, &mut w.x);
    interleave::<K>(b, &mut w.b);
    let bmb = pre.apply::<K>(&w.b, &mut w.z, n)?;
    let mut scratch = [0.0; K];
    sys.matvec_dot::<K>(&w.x, &mut w.r, &mut scratch);
    for (rc, bc) in w.r.chunks_exact_mut(K).zip(w.b.chunks_exact(K)) {
        for c in 0..K {
            rc[c] = bc[c] - rc[c];
        }
    }
    let target: [f64; K] = std::array::from_fn(|c| rtol * rtol * bmb[c]);
    let mut rz = pre.apply::<K>(&w.r, &mut w.z, n)?;
    let mut active: [bool; K] = std::array::from_fn(|c| rz[c] > target[c]);
    let mut iterations = 0;
    if active.iter().any(|&a| a) {
        w.p.copy_from_slice(&w.z);
        let mut pq = [0.0; K];
        while iterations < max_iterations {
            iterations += 1;
            sys.matvec_dot::<K>(&w.p, &mut w.q, &mut pq);
            let step: [f64; K] = std::array::from_fn(|c| {
                if active[c] && pq[c] > 0.0 {
                    rz[c] / pq[c]
                } else {
                    0.0
                }
            });
            for (((xc, pc), rc), qc) in
                w.x.chunks_exact_mut(K)
                    .zip(w.p.chunks_exact(K))
                    .zip(w.r.chunks_exact_mut(K))
                    .zip(w.q.chunks_exact(K))
            {
                for c in 0..K {
                    xc[c] += step[c] * pc[c];
                    rc[c] -= step[c] * qc[c];
                }
            }
            let rz_new = pre.apply::<K>(&w.r, &mut w.z, n)?;
            for c in 0..K {
                if !(pq[c] > 0.0) || rz_new[c] <= target[c] {
                    active[c] = false;
                }
            }
            let beta: [f64; K] = std::array::from_fn(|c| {
                if active[c] && rz[c] > 0.0 {
                    rz_new[c] / rz[c]
                } else {
                    0.0
                }
            });
            for c in 0..K {
                if step[c] != 0.0 {
                    rz[c] = rz_new[c];
                }
            }
            if !active.iter().any(|&a| a) {
                break;
            }
            let on: [f64; K] = std::array::from_fn(|c| if active[c] { 1.0 } else { 0.0 });
            for (pc, zc) in w.p.chunks_exact_mut(K).zip(w.z.chunks_exact(K)) {
                for c in 0..K {
                    pc[c] = on[c] * zc[c] + beta[c] * pc[c];
                }
            }
        }
    }
    deinterleave::<K>(&w.x, x);
    Ok((iterations, relative(&rz, &bmb)))
}

/// The largest `√(ρ / ρ_b)` over the channels (`√ρ` where `ρ_b = 0`).
fn relative<const K: usize>(rho: &[f64; K], rho_b: &[f64; K]) -> f64 {
    (0..K)
        .map(|c| {
            if rho_b[c] > 0.0 {
                (rho[c].max(0.0) / rho_b[c]).sqrt()
            } else {
                rho[c].max(0.0).sqrt()
            }
        })
        .fold(0.0, f64::max)
}

fn interleave<const K: usize>(cols: &[Vec<f64>], out: &mut [f64]) {
    for (c, col) in cols.iter().enumerate() {
        for (o, &v) in out.chunks_exact_mut(K).zip(col) {
            o[c] = v;
        }
    }
}

fn deinterleave<const K: usize>(v: &[f64], cols: &mut [Vec<f64>]) {
    for (c, col) in cols.iter_mut().enumerate() {
        for (o, vc) in col.iter_mut().zip(v.chunks_exact(K)) {
            *o = vc[c];
        }
    }
}

/// Conjugate gradients preconditioned by IC(0) without fill (`M = P D⁻¹ Pᵀ`, P = D + the
/// strict lower triangle of A) with Eisenstat's trick: since `A = P + Pᵀ − (2D − diag A)`,
/// the preconditioned operator `P⁻¹ A P⁻ᵀ` applies with one backward and one forward
/// substitution and no product with A. Iterates on `ŷ = Pᵀ x`; the same iterates and
/// stopping rule as [`cg`] with IC(0), in exact arithmetic.
fn cg_eisenstat<const K: usize>(
    sys: &GramSystem,
    f: &Ic0,
    b: &[Vec<f64>],
    x: &mut [Vec<f64>],
    rtol: f64,
    max_iterations: usize,
    w: &mut Work,
) -> (usize, f64) {
    let n = sys.n();
    for v in [&mut w.x, &mut w.b, &mut w.r, &mut w.z, &mut w.p, &mut w.q] {
        v.resize(n * K, 0.0);
    }
    let (_, a) = sys.ell();
    let kdiag: Vec<f64> = sys
        .diag_positions()
        .iter()
        .zip(&f.d)
        .map(|(&p, &d)| 2.0 * d - a[p as usize])
        .collect();
    interleave::<K>(x, &mut w.x);
    interleave::<K>(b, &mut w.b);
    // ρ_b = bᵀM⁻¹b = (L⁻¹b)ᵀ D⁻¹ (L⁻¹b)
    let rho_b = f.forward_unit::<K>(&w.b, &mut w.z);
    // r₀ = b − A x₀; z̃ = L⁻¹ r₀, r̃ = D⁻¹ z̃, ρ = r̃ᵀ z̃
    let mut scratch = [0.0; K];
    sys.matvec_dot::<K>(&w.x, &mut w.r, &mut scratch);
    for (rc, bc) in w.r.chunks_exact_mut(K).zip(w.b.chunks_exact(K)) {
        for c in 0..K {
            rc[c] = bc[c] - rc[c];
        }
    }
    let mut rho = f.forward_unit::<K>(&w.r, &mut w.q); // z̃ = L⁻¹ r₀
    for ((rc, zc), &di) in
        w.r.chunks_exact_mut(K)
            .zip(w.q.chunks_exact(K))
            .zip(&f.inv_d)
    {
        for c in 0..K {
            rc[c] = zc[c] * di; // r̃ = D⁻¹ z̃
        }
    }
    // ŷ₀ = Pᵀ x₀ = D Lᵀ x₀, in w.b (b is no longer needed)
    f.dlt_mul::<K>(&w.x, &mut w.b);
    let target: [f64; K] = std::array::from_fn(|c| rtol * rtol * rho_b[c]);
    let mut active: [bool; K] = std::array::from_fn(|c| rho[c] > target[c]);
    let mut iterations = 0;
    let moved = active.iter().any(|&a| a);
    // the first direction is p̃ = D r̃ (= z̃): β = 0
    let mut on = [1.0; K];
    let mut beta = [0.0; K];
    while active.iter().any(|&a| a) && iterations < max_iterations {
        iterations += 1;
        // p̃ ← on·D r̃ + β p̃, then q̃ = P⁻¹ A P⁻ᵀ p̃ (z holds the backward substitution; x
        // is free until the end and holds the forward one)
        let pq = f.eisenstat_apply::<K>(
            &mut w.p, &w.r, on, beta, &kdiag, &mut w.z, &mut w.x, &mut w.q,
        );
        let step: [f64; K] = std::array::from_fn(|c| {
            if active[c] && pq[c] > 0.0 {
                rho[c] / pq[c]
            } else {
                0.0
            }
        });
        let mut rho_new = [0.0; K];
        for ((((yc, pc), rc), qc), &dk) in
            w.b.chunks_exact_mut(K)
                .zip(w.p.chunks_exact(K))
                .zip(w.r.chunks_exact_mut(K))
                .zip(w.q.chunks_exact(K))
                .zip(&f.d)
        {
            for c in 0..K {
                yc[c] += step[c] * pc[c];
                let r = rc[c] - step[c] * qc[c];
                rc[c] = r;
                rho_new[c] += r * r * dk;
            }
        }
        for c in 0..K {
            if !(pq[c] > 0.0) || rho_new[c] <= target[c] {
                active[c] = false;
            }
        }
        beta = std::array::from_fn(|c| {
            if active[c] && rho[c] > 0.0 {
                rho_new[c] / rho[c]
            } else {
                0.0
            }
        });
        on = std::array::from_fn(|c| if active[c] { 1.0 } else { 0.0 });
        for c in 0..K {
            if step[c] != 0.0 {
                rho[c] = rho_new[c];
            }
        }
    }
    if moved {
        // x = P⁻ᵀ ŷ = L⁻ᵀ D⁻¹ ŷ
        f.backward_scaled::<K>(&w.b, &mut w.x);
        deinterleave::<K>(&w.x, x);
    }
    (iterations, relative(&rho, &rho_b))
}

#[cfg(test)]
mod tests {
    use super::*;
    use stokes_dec::Matrix;

    /// A weighted grid Laplacian plus a diagonal, as a Gram system.
    fn system(m: usize) -> GramSystem {
        let n = m * m;
        let mut t = Vec::new();
        let mut r = 0;
        for j in 0..m {
            for i in 0..m {
                if i + 1 < m {
                    t.push((r, i + m * j, -1.0));
                    t.push((r, i + 1 + m * j, 1.0));
                    r += 1;
                }
                if j + 1 < m {
                    t.push((r, i + m * j, -1.0));
                    t.push((r, i + m * (j + 1), 1.0));
                    r += 1;
                }
            }
        }
        let d = Matrix::from_triplets(r, n, &t).unwrap();
        let mut s = GramSystem::new(n, &[&d]).unwrap();
        let w: Vec<f64> = (0..r).map(|e| 0.1 + (e % 7) as f64 * 0.3).collect();
        let diag: Vec<f64> = (0..n).map(|i| 0.05 + (i % 3) as f64 * 0.1).collect();
        s.weights_mut(0).copy_from_slice(&w);
        s.assemble(&diag);
        s
    }

    #[test]
    fn every_strategy_solves() {
        let sys = system(20);
        let n = sys.n();
        let b: Vec<Vec<f64>> = (0..3)
            .map(|c| (0..n).map(|i| ((i * (c + 3)) % 11) as f64 - 5.0).collect())
            .collect();
        let mut exact = vec![vec![0.0; n]; 3];
        let mut direct = LinearSolver::new("u", SolverStrategy::Direct);
        direct.solve(&sys, &b, &mut exact).unwrap();
        for c in 0..3 {
            let mut y = vec![0.0; n];
            sys.matvec(&exact[c], &mut y);
            let err = y
                .iter()
                .zip(&b[c])
                .map(|(a, b)| (a - b).abs())
                .fold(0.0, f64::max);
            assert!(err < 1e-10);
        }
        for strategy in [
            SolverStrategy::Pcg {
                rtol: 1e-10,
                refactor_after: 5,
                max_iterations: 50,
            },
            SolverStrategy::Cg {
                rtol: 1e-10,
                max_iterations: 500,
                preconditioner: Preconditioner::Jacobi,
            },
            SolverStrategy::Cg {
                rtol: 1e-10,
                max_iterations: 500,
                preconditioner: Preconditioner::IncompleteCholesky,
            },
        ] {
            let mut s = LinearSolver::new("u", strategy);
            // twice: the second solve of Pcg uses the stale factor, starting from zero
            for _ in 0..2 {
                let mut x = vec![vec![0.0; n]; 3];
                s.solve(&sys, &b, &mut x).unwrap();
                for c in 0..3 {
                    let err = x[c]
                        .iter()
                        .zip(&exact[c])
                        .map(|(a, b)| (a - b).abs())
                        .fold(0.0, f64::max);
                    assert!(err < 1e-7, "{strategy:?}: {err:e}");
                }
            }
        }
        // IC(0) takes fewer iterations than Jacobi
        let count = |p| {
            let mut s = LinearSolver::new(
                "u",
                SolverStrategy::Cg {
                    rtol: 1e-10,
                    max_iterations: 500,
                    preconditioner: p,
                },
            );
            let mut x = vec![vec![0.0; n]];
            s.solve(&sys, &b[..1], &mut x).unwrap();
            s.stats.cg_iterations
        };
        assert!(count(Preconditioner::IncompleteCholesky) < count(Preconditioner::Jacobi));
        // too few iterations is an error
        let mut s = LinearSolver::new(
            "v",
            SolverStrategy::Cg {
                rtol: 1e-12,
                max_iterations: 2,
                preconditioner: Preconditioner::Jacobi,
            },
        );
        let mut x = vec![vec![0.0; n]];
        assert!(matches!(
            s.solve(&sys, &b[..1], &mut x),
            Err(PhaseFieldError::NotConverged { system: "v", .. })
        ));
    }
}
