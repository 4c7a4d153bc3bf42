//! The discrete Ambrosio–Tortorelli model on any complex of the calculus, in dimension 1, 2
//! or 3.

use crate::PhaseFieldError;
use crate::error::positive;
use crate::gram::GramSystem;
use crate::linear::{LinearSolver, SolverStrategy, SystemStats};
use crate::operators::AtDimension;
use crate::star_variance::StarVariance;
use std::time::Instant;
use stokes_dec::{Calculus, Dim2, Geometry, Matrix};

/// Where the unknowns live.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum Variant {
    /// AT^{n,0} on an n-complex (named for n = 2): u (and the data g) a primal n-form per
    /// channel, v a primal 0-form; the cross term uses δₙu on the (n−1)-cells and M₀,ₙ₋₁ v,
    /// the mean of v over their vertices (M01 when n = 2). Foare, Lachaud and Talbot's main
    /// formulation; on an image the pixels are the 2-cells, on a volume the voxels the 3-cells.
    #[default]
    U2V0,
    /// AT^{0,1}: u a primal 0-form per channel, v a primal 1-form; the cross term uses d₀u
    /// and v on the same edges. On an image the pixels are the vertices of a
    /// (w−1)×(h−1) grid.
    U0V1,
}

impl Variant {
    /// The degree of the cells u lives on in 2-D (2 or 0); see
    /// [`u_degree_in`](Self::u_degree_in) for other dimensions.
    pub fn u_degree(self) -> usize {
        self.u_degree_in(2)
    }

    /// The degree of the cells u lives on in an n-complex (n or 0).
    pub fn u_degree_in(self, n: usize) -> usize {
        match self {
            Variant::U2V0 => n,
            Variant::U0V1 => 0,
        }
    }

    /// The degree of the cells v lives on (0 or 1).
    pub fn v_degree(self) -> usize {
        match self {
            Variant::U2V0 => 0,
            Variant::U0V1 => 1,
        }
    }

    /// "u2v0" or "u0v1".
    pub fn name(self) -> &'static str {
        match self {
            Variant::U2V0 => "u2v0",
            Variant::U0V1 => "u0v1",
        }
    }
}

impl std::fmt::Display for Variant {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

impl std::str::FromStr for Variant {
    type Err = PhaseFieldError;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s.to_ascii_lowercase().as_str() {
            "u2v0" | "u2-v0" | "at20" => Ok(Variant::U2V0),
            "u0v1" | "u0-v1" | "at01" => Ok(Variant::U0V1),
            _ => Err(PhaseFieldError::InvalidParameter {
                name: "variant",
                value: s.to_string(),
                reason: "expected u2v0 or u0v1",
            }),
        }
    }
}

/// The fidelity weight α: one value, or one per u-cell (0 where the data is unknown, as
/// inside an inpainting mask).
#[derive(Clone, Debug, PartialEq)]
pub enum Alpha {
    /// The same α > 0 everywhere.
    Uniform(f64),
    /// α per u-cell, each ≥ 0 and finite, at least one > 0.
    PerCell(Vec<f64>),
}

/// The ε and λ schedule and the stopping rule of the alternation.
#[derive(Clone, Debug, PartialEq)]
pub struct Schedule {
    /// The decreasing ε sequence, in the length unit of the complex (cell units on a unit
    /// grid). Default `[2, 1, 0.5, 0.25]`.
    pub epsilons: Vec<f64>,
    /// One λ, or a decreasing sequence: the whole ε schedule is run for each λ in turn, each
    /// starting from the previous result (a scale space). Default `[DEFAULT_LAMBDA]`.
    pub lambdas: Vec<f64>,
    /// Per ε, stop when the largest change of v in one alternation is below this.
    /// Default 1e-4.
    pub tol: f64,
    /// Per ε, at most this many alternations. Default 10.
    pub max_iter: usize,
}

/// The default λ of the image commands (tuned on the built-in image, see the crate
/// documentation).
pub const DEFAULT_LAMBDA: f64 = 0.01;
/// The default α of the image commands.
pub const DEFAULT_ALPHA: f64 = 0.1;
/// The default ε schedule.
pub const DEFAULT_EPSILONS: [f64; 4] = [2.0, 1.0, 0.5, 0.25];

impl Default for Schedule {
    fn default() -> Self {
        Schedule {
            epsilons: DEFAULT_EPSILONS.to_vec(),
            lambdas: vec![DEFAULT_LAMBDA],
            tol: 1e-4,
            max_iter: 10,
        }
    }
}

impl Schedule {
    /// Checks the schedule: non-empty sequences of positive values, a positive tolerance and
    /// at least one iteration.
    ///
    /// # Errors
    /// [`PhaseFieldError::NonPositive`], [`PhaseFieldError::InvalidParameter`].
    pub fn validate(&self) -> Result<(), PhaseFieldError> {
        if self.epsilons.is_empty() {
            return Err(PhaseFieldError::InvalidParameter {
                name: "epsilon schedule",
                value: "[]".into(),
                reason: "needs at least one value",
            });
        }
        if self.lambdas.is_empty() {
            return Err(PhaseFieldError::InvalidParameter {
                name: "lambda",
                value: "[]".into(),
                reason: "needs at least one value",
            });
        }
        for &e in &self.epsilons {
            positive("epsilon", e)?;
        }
        for &l in &self.lambdas {
            positive("lambda", l)?;
        }
        positive("tolerance", self.tol)?;
        if self.max_iter == 0 {
            return Err(PhaseFieldError::InvalidParameter {
                name: "max-iter",
                value: "0".into(),
                reason: "at least one alternation per epsilon is needed",
            });
        }
        Ok(())
    }
}

/// The four terms of the energy, and their sum ([`total`](Self::total)).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Energy {
    /// α⟨u − g, u − g⟩ summed over channels.
    pub fidelity: f64,
    /// The cross term ⟨v·∇u, v·∇u⟩₁ summed over channels.
    pub smoothness: f64,
    /// λε |∇v|².
    pub v_gradient: f64,
    /// λ/(4ε) ⟨1 − v, 1 − v⟩.
    pub v_potential: f64,
}

impl Energy {
    /// The whole functional.
    pub fn total(&self) -> f64 {
        self.fidelity + self.smoothness + self.v_gradient + self.v_potential
    }
}

/// Which half of an alternation a record follows.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Step {
    /// The state at the start of an ε stage, measured with the stage's ε and λ.
    Start,
    /// After solving for u (all channels).
    U,
    /// After solving for v.
    V,
}

/// The energy after one step of the alternation.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EnergyRecord {
    /// Index of λ in the schedule.
    pub lambda_index: usize,
    /// Index of ε in the schedule.
    pub epsilon_index: usize,
    /// λ.
    pub lambda: f64,
    /// ε.
    pub epsilon: f64,
    /// The alternation within the stage, from 1 (0 for [`Step::Start`]).
    pub iteration: usize,
    /// Which step.
    pub step: Step,
    /// The energy terms.
    pub energy: Energy,
    /// After a v step, the largest change of v in this alternation.
    pub max_dv: Option<f64>,
}

/// The summary of one ε stage.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StageRecord {
    /// λ.
    pub lambda: f64,
    /// ε.
    pub epsilon: f64,
    /// Alternations done.
    pub iterations: usize,
    /// Whether the change of v fell below the tolerance (else the iteration cap stopped it).
    pub converged: bool,
    /// The last change of v.
    pub max_dv: f64,
}

/// What [`AtModel::solve`] reports to its observer while it runs.
#[derive(Debug)]
pub enum Event<'a> {
    /// An alternation (u then v) finished.
    Alternation {
        /// Its record (the v step).
        record: &'a EnergyRecord,
        /// Alternations per ε at most (the schedule's cap).
        max_iter: usize,
        /// Number of ε values.
        n_epsilons: usize,
        /// Number of λ values.
        n_lambdas: usize,
    },
    /// An ε stage finished.
    Stage(&'a StageRecord),
    /// The whole ε schedule finished for one λ: the state is that λ's result.
    LambdaDone {
        /// Index of λ.
        index: usize,
        /// λ.
        lambda: f64,
        /// u per channel.
        u: &'a [Vec<f64>],
        /// v.
        v: &'a [f64],
    },
}

/// What a run did: every energy record, the stages, the solver counters.
#[derive(Clone, Debug, PartialEq)]
pub struct Report {
    /// The energy after every step, in order.
    pub records: Vec<EnergyRecord>,
    /// One per (λ, ε) stage.
    pub stages: Vec<StageRecord>,
    /// Alternations in all.
    pub iterations: usize,
    /// The u-system's solves.
    pub u_stats: SystemStats,
    /// The v-system's solves.
    pub v_stats: SystemStats,
    /// Wall-clock seconds of the run.
    pub seconds: f64,
}

impl Report {
    /// The last energy.
    pub fn final_energy(&self) -> Option<Energy> {
        self.records.last().map(|r| r.energy)
    }
}

/// A sparse matrix as rows, for fast repeated products.
#[derive(Clone, Debug)]
struct Rows {
    ncols: usize,
    ptr: Vec<usize>,
    col: Vec<u32>,
    val: Vec<f64>,
}

impl Rows {
    fn new(m: &Matrix) -> Self {
        let t = m.triplets();
        let nr = m.nrows();
        let mut ptr = vec![0usize; nr + 1];
        for &(r, _, v) in &t {
            if v != 0.0 {
                ptr[r + 1] += 1;
            }
        }
        for r in 0..nr {
            ptr[r + 1] += ptr[r];
        }
        let mut fill = ptr.clone();
        let mut col = vec![0u32; ptr[nr]];
        let mut val = vec![0.0; ptr[nr]];
        for &(r, c, v) in &t {
            if v != 0.0 {
                col[fill[r]] = c as u32;
                val[fill[r]] = v;
                fill[r] += 1;
            }
        }
        Rows {
            ncols: m.ncols(),
            ptr,
            col,
            val,
        }
    }

    fn nrows(&self) -> usize {
        self.ptr.len() - 1
    }

    fn apply(&self, x: &[f64], y: &mut [f64]) {
        debug_assert_eq!(x.len(), self.ncols);
        for (r, yr) in y.iter_mut().enumerate() {
            let mut acc = 0.0;
            for p in self.ptr[r]..self.ptr[r + 1] {
                acc += self.val[p] * x[self.col[p] as usize];
            }
            *yr = acc;
        }
    }

    /// Σᵣ w[r] (B x)[r]².
    fn weighted_square(&self, x: &[f64], w: &[f64]) -> f64 {
        let mut s = 0.0;
        for r in 0..self.nrows() {
            let mut acc = 0.0;
            for p in self.ptr[r]..self.ptr[r + 1] {
                acc += self.val[p] * x[self.col[p] as usize];
            }
            s += w[r] * acc * acc;
        }
        s
    }
}

/// The Ambrosio–Tortorelli functional AT_ε on an n-complex (n = 1, 2, 3: the dimension `N`,
/// 2 by default), and its minimisation by alternating linear solves (see the crate
/// documentation for the exact equations).
///
/// The model is written against [`Calculus`] only — its Hodge stars, d₀, d₁, δ₁, δₙ and
/// M₀,ₙ₋₁ ([`AtDimension`]) — so the same code runs on a pixel grid, a digital surface, a
/// triangle mesh, a graph, a voxel grid or a tetrahedral mesh. Data
/// come as one vector per channel on the u-cells ([`Variant::u_degree`]); the state (u, v)
/// starts at (g, 1) and is kept between calls, so stages and λ values chain.
///
/// ```
/// use stokes_complex::CubicalComplex;
/// use stokes_dec::{Calculus, Dim2};
/// use stokes_phasefield::{Alpha, AtModel, Schedule, Variant};
///
/// // a 16×16 two-level image with a vertical edge
/// let grid = CubicalComplex::grid(&[16, 16], 1.0).unwrap();
/// let calc = Calculus::<_, Dim2>::new(&grid).unwrap();
/// let g: Vec<f64> = (0..256).map(|p| if p % 16 < 8 { 0.2 } else { 0.8 }).collect();
/// let mut at = AtModel::new(&calc, Variant::U2V0, &[g], Alpha::Uniform(0.5)).unwrap();
/// let report = at.solve(&Schedule::default(), |_| {}).unwrap();
/// assert!(report.iterations >= 4);
/// // v is low on the vertices of the edge column x = 8, high far from it
/// assert!(at.v()[8 + 17 * 8] < 0.2 && at.v()[2 + 17 * 8] > 0.8);
/// ```
pub struct AtModel<'c, G: Geometry, N: AtDimension = Dim2> {
    calc: &'c Calculus<G, N>,
    variant: Variant,
    g: Vec<Vec<f64>>,
    u: Vec<Vec<f64>>,
    v: Vec<f64>,
    /// α·⋆ on the u-cells (the diagonal of the fidelity term).
    alpha_star: Vec<f64>,
    /// The gradient of u on edges: δ₂ (u2v0) or d₀ (u0v1).
    grad_u: Rows,
    /// The edge weights of the cross term: ⋆₁ on interior edges (u2v0: 0 on boundary
    /// edges), ⋆₁ (u0v1).
    cross_w: Vec<f64>,
    /// u2v0: M01 (edges × vertices), for m = M01 v.
    m01: Option<Rows>,
    /// The v-gradient operators and their fixed weights (multiplied by λε).
    v_grad: Vec<(Rows, Vec<f64>)>,
    /// ⋆ on the v-cells (⋆₀ or ⋆₁).
    star_v: Vec<f64>,
    sys_u: GramSystem,
    sys_v: GramSystem,
    solver_u: LinearSolver,
    solver_v: LinearSolver,
    /// AT^{0,1} off cubical grids: the star-variance regularity of v, solved matrix-free
    /// (then `sys_v` and `v_grad` are unused).
    star_variance: Option<StarVariance>,
    /// (ε, λ) of the last v-system assembly.
    last_params: Option<(f64, f64)>,
    /// M01 v (u2v0) or v (u0v1) on edges, kept in step with v.
    m_edge: Vec<f64>,
    /// Σᵢ (∇uᵢ)² on edges, kept in step with u.
    w_edge: Vec<f64>,
    /// The right-hand sides of the u-system, diag(α⋆) gᵢ.
    rhs_u: Vec<Vec<f64>>,
}

impl<G: Geometry, N: AtDimension> std::fmt::Debug for AtModel<'_, G, N> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("AtModel")
            .field("variant", &self.variant)
            .field("channels", &self.g.len())
            .field("u_cells", &self.alpha_star.len())
            .field("v_cells", &self.v.len())
            .field("u_nnz", &self.sys_u.nnz())
            .field("v_nnz", &self.sys_v.nnz())
            .finish()
    }
}

impl<'c, G: Geometry, N: AtDimension> AtModel<'c, G, N> {
    /// Sets up the model: builds the operators, analyses the two sparsity patterns, and
    /// starts from u = g, v = 1. `data` holds one vector per channel (1 for grey, 3 for RGB,
    /// any number for vector-valued data such as normals) on the u-cells.
    ///
    /// # Errors
    /// [`PhaseFieldError::LengthMismatch`] for data or α of the wrong length,
    /// [`PhaseFieldError::InvalidParameter`] for no channel, a non-finite datum, a negative or
    /// non-finite α, α zero everywhere; [`PhaseFieldError::NonPositive`] for a uniform α ≤ 0;
    /// whatever the calculus reports building its operators
    /// ([`PhaseFieldError::Dec`]: a degenerate cell or dual cell, say).
    pub fn new(
        calc: &'c Calculus<G, N>,
        variant: Variant,
        data: &[Vec<f64>],
        alpha: Alpha,
    ) -> Result<Self, PhaseFieldError> {
        Self::with_solver(calc, variant, data, alpha, SolverStrategy::default())
    }

    /// [`new`](Self::new) with a chosen linear-solver strategy.
    ///
    /// # Errors
    /// As [`new`](Self::new), plus [`PhaseFieldError::NonPositive`] for a non-positive solver
    /// tolerance.
    pub fn with_solver(
        calc: &'c Calculus<G, N>,
        variant: Variant,
        data: &[Vec<f64>],
        alpha: Alpha,
        solver: SolverStrategy,
    ) -> Result<Self, PhaseFieldError> {
        if solver != SolverStrategy::Direct {
            positive("solver tolerance", solver.rtol())?;
        }
        let geo = calc.geometry();
        let n = N::N;
        let (n0, n1, ntop) = (geo.num_cells(0), geo.num_cells(1), geo.num_cells(n));
        let nu = if variant == Variant::U2V0 { ntop } else { n0 };
        if data.is_empty() {
            return Err(PhaseFieldError::InvalidParameter {
                name: "data",
                value: "0 channels".into(),
                reason: "at least one channel is needed",
            });
        }
        for ch in data {
            if ch.len() != nu {
                return Err(PhaseFieldError::LengthMismatch {
                    what: "data values (one per u-cell)",
                    expected: nu,
                    got: ch.len(),
                });
            }
            if let Some(i) = ch.iter().position(|x| !x.is_finite()) {
                return Err(PhaseFieldError::InvalidParameter {
                    name: "data",
                    value: format!("{} at cell {i}", ch[i]),
                    reason: "must be finite",
                });
            }
        }
        let alpha_cells = match alpha {
            Alpha::Uniform(a) => {
                positive("alpha", a)?;
                vec![a; nu]
            }
            Alpha::PerCell(a) => {
                if a.len() != nu {
                    return Err(PhaseFieldError::LengthMismatch {
                        what: "alpha values (one per u-cell)",
                        expected: nu,
                        got: a.len(),
                    });
                }
                if let Some(i) = a.iter().position(|x| !(x.is_finite() && *x >= 0.0)) {
                    return Err(PhaseFieldError::InvalidParameter {
                        name: "alpha",
                        value: format!("{} at cell {i}", a[i]),
                        reason: "must be finite and >= 0",
                    });
                }
                if !a.iter().any(|&x| x > 0.0) {
                    return Err(PhaseFieldError::InvalidParameter {
                        name: "alpha",
                        value: "0 everywhere".into(),
                        reason: "some data must be known (alpha > 0 somewhere)",
                    });
                }
                a
            }
        };
        let ops = N::operators(calc)?;
        let star0 = &ops.stars[0];
        let star1 = &ops.stars[1];
        let (alpha_star, grad_u, cross_w, m01, v_grad, star_v, sys_u, sys_v);
        let mut star_variance = None;
        match variant {
            Variant::U2V0 => {
                // AT^{n,0}: u on n-cells, its gradient δₙu on (n−1)-cells, where v enters
                // through the mean M₀,ₙ₋₁ v. Natural (Neumann) boundary: δₙu on a boundary
                // (n−1)-cell is not a difference of two cells, so it carries no cross term.
                let mut w = ops.stars[n - 1].clone();
                for e in geo.boundary_facets() {
                    w[e] = 0.0;
                }
                alpha_star = alpha_cells
                    .iter()
                    .zip(&ops.stars[n])
                    .map(|(a, s)| a * s)
                    .collect();
                sys_u = GramSystem::new(ntop, &[&ops.delta_top])?;
                sys_v = GramSystem::new(n0, &[&ops.mean_facet, &ops.d0])?;
                grad_u = Rows::new(&ops.delta_top);
                cross_w = w;
                m01 = Some(Rows::new(&ops.mean_facet));
                v_grad = vec![(Rows::new(&ops.d0), star1.clone())];
                star_v = star0.clone();
            }
            Variant::U0V1 => {
                alpha_star = alpha_cells.iter().zip(star0).map(|(a, s)| a * s).collect();
                sys_u = GramSystem::new(n0, &[&ops.d0])?;
                grad_u = Rows::new(&ops.d0);
                cross_w = star1.clone();
                m01 = None;
                star_v = star1.clone();
                match hodge_regularity(calc, &ops)? {
                    Some(terms) => {
                        let mats: Vec<&Matrix> = terms.iter().map(|(m, _)| m).collect();
                        sys_v = GramSystem::new(n1, &mats)?;
                        v_grad = terms
                            .iter()
                            .map(|(m, w)| (Rows::new(m), w.clone()))
                            .collect();
                    }
                    None => {
                        let rtol = if solver == SolverStrategy::Direct {
                            1e-10
                        } else {
                            solver.rtol()
                        };
                        star_variance =
                            Some(StarVariance::new(&ops.d0, star0, star1, rtol, 20_000));
                        sys_v = GramSystem::new(n1, &[])?;
                        v_grad = Vec::new();
                    }
                }
            }
        }
        let nv = star_v.len();
        let ne = grad_u.nrows();
        let mut model = AtModel {
            calc,
            variant,
            g: data.to_vec(),
            u: data.to_vec(),
            v: vec![1.0; nv],
            alpha_star,
            grad_u,
            cross_w,
            m01,
            v_grad,
            star_v,
            sys_u,
            sys_v,
            star_variance,
            solver_u: LinearSolver::new("u", solver),
            solver_v: LinearSolver::new("v", solver),
            last_params: None,
            m_edge: vec![0.0; ne],
            w_edge: vec![0.0; ne],
            rhs_u: Vec::new(),
        };
        model.rhs_u = model
            .g
            .iter()
            .map(|gi| {
                gi.iter()
                    .zip(&model.alpha_star)
                    .map(|(g, a)| a * g)
                    .collect()
            })
            .collect();
        model.update_m();
        model.update_w();
        Ok(model)
    }

    /// The calculus.
    pub fn calculus(&self) -> &'c Calculus<G, N> {
        self.calc
    }

    /// The layout.
    pub fn variant(&self) -> Variant {
        self.variant
    }

    /// The data g, per channel.
    pub fn data(&self) -> &[Vec<f64>] {
        &self.g
    }

    /// The current u, per channel (on the u-cells).
    pub fn u(&self) -> &[Vec<f64>] {
        &self.u
    }

    /// The current v (on the v-cells).
    pub fn v(&self) -> &[f64] {
        &self.v
    }

    /// Replaces u (for instance the random start inside an inpainting mask).
    ///
    /// # Errors
    /// [`PhaseFieldError::LengthMismatch`] for the wrong number of channels or values,
    /// [`PhaseFieldError::InvalidParameter`] for a non-finite value.
    pub fn set_u(&mut self, u: Vec<Vec<f64>>) -> Result<(), PhaseFieldError> {
        check_state("u", &u, self.g.len(), self.alpha_star.len())?;
        self.u = u;
        self.update_w();
        Ok(())
    }

    /// Replaces v.
    ///
    /// # Errors
    /// As [`set_u`](Self::set_u).
    pub fn set_v(&mut self, v: Vec<f64>) -> Result<(), PhaseFieldError> {
        let n = self.v.len();
        let mut one = vec![v];
        check_state("v", &one, 1, n)?;
        self.v = one.pop().unwrap_or_default();
        self.update_m();
        Ok(())
    }

    /// The counters of the u- and v-system solves so far.
    pub fn stats(&self) -> (SystemStats, SystemStats) {
        match &self.star_variance {
            Some(sv) => (self.solver_u.stats, sv.stats),
            None => (self.solver_u.stats, self.solver_v.stats),
        }
    }

    /// Recomputes the v-values on the edges that weight the cross term: M01 v (u2v0) or
    /// v (u0v1).
    fn update_m(&mut self) {
        match &self.m01 {
            Some(m) => m.apply(&self.v, &mut self.m_edge),
            None => self.m_edge.copy_from_slice(&self.v),
        }
    }

    /// Recomputes W = Σᵢ (∇uᵢ)² on edges (∇ = δ₂ or d₀).
    fn update_w(&mut self) {
        let g = &self.grad_u;
        for (r, w) in self.w_edge.iter_mut().enumerate() {
            let (a, b) = (g.ptr[r], g.ptr[r + 1]);
            let mut sum = 0.0;
            for ui in &self.u {
                let mut acc = 0.0;
                for (&c, &v) in g.col[a..b].iter().zip(&g.val[a..b]) {
                    acc += v * ui[c as usize];
                }
                sum += acc * acc;
            }
            *w = sum;
        }
    }

    /// The energy of the current state for ε and λ.
    pub fn energy(&self, epsilon: f64, lambda: f64) -> Energy {
        let (v_gradient, v_potential) = self.v_terms(epsilon, lambda);
        Energy {
            fidelity: self.fidelity(),
            smoothness: self.smoothness(),
            v_gradient,
            v_potential,
        }
    }

    /// Σᵢ ⟨uᵢ − gᵢ, diag(α)(uᵢ − gᵢ)⟩.
    fn fidelity(&self) -> f64 {
        let mut fidelity = 0.0;
        for (ui, gi) in self.u.iter().zip(&self.g) {
            for ((a, x), y) in self.alpha_star.iter().zip(ui).zip(gi) {
                fidelity += a * (x - y) * (x - y);
            }
        }
        fidelity
    }

    /// The cross term, from the cached M01 v and W.
    fn smoothness(&self) -> f64 {
        self.cross_w
            .iter()
            .zip(&self.m_edge)
            .zip(&self.w_edge)
            .map(|((c, m), w)| c * m * m * w)
            .sum()
    }

    /// λε |∇v|² and λ/(4ε) ⟨1 − v, 1 − v⟩.
    fn v_terms(&self, epsilon: f64, lambda: f64) -> (f64, f64) {
        let g: f64 = self
            .v_grad
            .iter()
            .map(|(b, wt)| b.weighted_square(&self.v, wt))
            .sum::<f64>()
            + self
                .star_variance
                .as_ref()
                .map_or(0.0, |sv| sv.energy(&self.v));
        let p: f64 = self
            .star_v
            .iter()
            .zip(&self.v)
            .map(|(s, v)| s * (1.0 - v) * (1.0 - v))
            .sum();
        (lambda * epsilon * g, lambda / (4.0 * epsilon) * p)
    }

    /// Minimises in u for the current v: every channel solves
    /// `(diag(α⋆) + ∇ᵀ diag(⋆₁ m²) ∇) uᵢ = diag(α⋆) gᵢ` with the same matrix.
    ///
    /// # Errors
    /// [`PhaseFieldError::Dec`] if the factorisation fails (the matrix is not positive
    /// definite), [`PhaseFieldError::NotConverged`].
    pub fn solve_u(&mut self) -> Result<(), PhaseFieldError> {
        for ((w, m), c) in self
            .sys_u
            .weights_mut(0)
            .iter_mut()
            .zip(&self.m_edge)
            .zip(&self.cross_w)
        {
            *w = c * m * m;
        }
        self.sys_u.assemble(&self.alpha_star);
        let r = self.solver_u.solve(&self.sys_u, &self.rhs_u, &mut self.u);
        self.update_w();
        r
    }

    /// Minimises in v for the current u, with ε and λ.
    ///
    /// # Errors
    /// As [`solve_u`](Self::solve_u), and [`PhaseFieldError::NonPositive`] for ε or λ.
    pub fn solve_v(&mut self, epsilon: f64, lambda: f64) -> Result<(), PhaseFieldError> {
        positive("epsilon", epsilon)?;
        positive("lambda", lambda)?;
        if self.last_params != Some((epsilon, lambda)) {
            self.solver_v.invalidate();
            self.last_params = Some((epsilon, lambda));
        }
        let le = lambda * epsilon;
        let l4e = lambda / (4.0 * epsilon);
        let mut diag: Vec<f64> = self.star_v.iter().map(|s| l4e * s).collect();
        let rhs = vec![diag.clone()];
        // u2v0: Mᵀ diag(⋆₁ W) M + λε d₀ᵀ ⋆₁ d₀ + λ/(4ε) ⋆₀
        // u0v1: diag(⋆₁ W) + λε (d₁ᵀ ⋆₂ d₁ + δ₁ᵀ ⋆₀ δ₁) + λ/(4ε) ⋆₁
        let mut term = 0;
        match self.variant {
            Variant::U2V0 => {
                for ((w, x), c) in self
                    .sys_v
                    .weights_mut(0)
                    .iter_mut()
                    .zip(&self.w_edge)
                    .zip(&self.cross_w)
                {
                    *w = c * x;
                }
                term = 1;
            }
            Variant::U0V1 => {
                for ((d, x), c) in diag.iter_mut().zip(&self.w_edge).zip(&self.cross_w) {
                    *d += c * x;
                }
                if let Some(sv) = &mut self.star_variance {
                    let r = sv.solve(&diag, &rhs[0], le, &mut self.v);
                    self.update_m();
                    return r;
                }
            }
        }
        for (k, (_, wt)) in self.v_grad.iter().enumerate() {
            for (w, x) in self.sys_v.weights_mut(term + k).iter_mut().zip(wt) {
                *w = le * x;
            }
        }
        self.sys_v.assemble(&diag);
        let mut v = vec![std::mem::take(&mut self.v)];
        let r = self.solver_v.solve(&self.sys_v, &rhs, &mut v);
        self.v = v.pop().unwrap_or_default();
        self.update_m();
        r
    }

    /// Runs the schedule from the current state: for each λ, for each ε, alternate u and v
    /// solves until the largest change of v is below `schedule.tol` or `schedule.max_iter`
    /// alternations are done. `observer` sees every alternation, stage and λ result.
    ///
    /// # Errors
    /// The schedule's ([`Schedule::validate`]) and the solves' errors.
    pub fn solve(
        &mut self,
        schedule: &Schedule,
        mut observer: impl FnMut(Event<'_>),
    ) -> Result<Report, PhaseFieldError> {
        schedule.validate()?;
        let t = Instant::now();
        let (u0, v0) = self.stats();
        let mut records = Vec::new();
        let mut stages = Vec::new();
        let mut iterations = 0;
        for (li, &lambda) in schedule.lambdas.iter().enumerate() {
            for (ei, &epsilon) in schedule.epsilons.iter().enumerate() {
                let rec = |step, iteration, energy, max_dv| EnergyRecord {
                    lambda_index: li,
                    epsilon_index: ei,
                    lambda,
                    epsilon,
                    iteration,
                    step,
                    energy,
                    max_dv,
                };
                records.push(rec(Step::Start, 0, self.energy(epsilon, lambda), None));
                let mut stage = StageRecord {
                    lambda,
                    epsilon,
                    iterations: 0,
                    converged: false,
                    max_dv: f64::INFINITY,
                };
                let mut energy = records.last().expect("just pushed").energy;
                for it in 1..=schedule.max_iter {
                    let v_old = self.v.clone();
                    // each step changes only the terms of its unknown
                    self.solve_u()?;
                    energy.fidelity = self.fidelity();
                    energy.smoothness = self.smoothness();
                    records.push(rec(Step::U, it, energy, None));
                    self.solve_v(epsilon, lambda)?;
                    energy.smoothness = self.smoothness();
                    (energy.v_gradient, energy.v_potential) = self.v_terms(epsilon, lambda);
                    let dv = self
                        .v
                        .iter()
                        .zip(&v_old)
                        .fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
                    records.push(rec(Step::V, it, energy, Some(dv)));
                    iterations += 1;
                    stage.iterations = it;
                    stage.max_dv = dv;
                    observer(Event::Alternation {
                        record: records.last().expect("just pushed"),
                        max_iter: schedule.max_iter,
                        n_epsilons: schedule.epsilons.len(),
                        n_lambdas: schedule.lambdas.len(),
                    });
                    if dv < schedule.tol {
                        stage.converged = true;
                        break;
                    }
                }
                observer(Event::Stage(&stage));
                stages.push(stage);
            }
            observer(Event::LambdaDone {
                index: li,
                lambda,
                u: &self.u,
                v: &self.v,
            });
        }
        let (u1, v1) = self.stats();
        Ok(Report {
            records,
            stages,
            iterations,
            u_stats: diff(u1, u0),
            v_stats: diff(v1, v0),
            seconds: t.elapsed().as_secs_f64(),
        })
    }
}

/// The Hodge regularity of v in AT^{0,1}, |d₁v|²⋆₂ + |δ₁v|²⋆₀ (δ₁ only at interior
/// vertices; no d₁ on a graph), as (operator, weights) terms, where it applies: where the
/// constant 1-form is closed and co-closed inside, as on the coherently oriented edges of a
/// cubical grid (or a path oriented along itself with unit lengths). `None` elsewhere: the
/// model then uses the orientation-free star variance ([`crate::star_variance`]).
fn hodge_regularity<G: Geometry, N: AtDimension>(
    calc: &Calculus<G, N>,
    ops: &crate::operators::AtOperators,
) -> Result<Option<Vec<(Matrix, Vec<f64>)>>, PhaseFieldError> {
    let n0 = calc.num_cells(0);
    let ones = vec![1.0; calc.num_cells(1)];
    let mut terms = Vec::new();
    if let Some(d1) = &ops.d1 {
        if d1.apply(&ones).iter().any(|x| x.abs() > 1e-9) {
            return Ok(None);
        }
        terms.push((d1.clone(), ops.stars[2].clone()));
    }
    let mut interior = vec![1.0; n0];
    for p in calc.boundary_vertices() {
        interior[p] = 0.0;
    }
    let div = ops.delta1.apply(&ones);
    if (0..n0).any(|p| interior[p] > 0.0 && div[p].abs() > 1e-9) {
        return Ok(None);
    }
    // δ₁ at a boundary vertex misses the edges outside: those vertices carry no δ₁ term
    // (natural boundary), as boundary facets carry no cross term in AT^{n,0}.
    let w_div: Vec<f64> = ops.stars[0]
        .iter()
        .zip(&interior)
        .map(|(s, c)| s * c)
        .collect();
    terms.push((ops.delta1.clone(), w_div));
    Ok(Some(terms))
}

fn diff(a: SystemStats, b: SystemStats) -> SystemStats {
    a.since(&b)
}

fn check_state(
    what: &'static str,
    x: &[Vec<f64>],
    channels: usize,
    n: usize,
) -> Result<(), PhaseFieldError> {
    if x.len() != channels {
        return Err(PhaseFieldError::LengthMismatch {
            what: if what == "u" {
                "u channels"
            } else {
                "v fields"
            },
            expected: channels,
            got: x.len(),
        });
    }
    for c in x {
        if c.len() != n {
            return Err(PhaseFieldError::LengthMismatch {
                what: if what == "u" {
                    "u values (one per u-cell)"
                } else {
                    "v values (one per v-cell)"
                },
                expected: n,
                got: c.len(),
            });
        }
        if let Some(i) = c.iter().position(|x| !x.is_finite()) {
            return Err(PhaseFieldError::InvalidParameter {
                name: if what == "u" { "u" } else { "v" },
                value: format!("{} at cell {i}", c[i]),
                reason: "must be finite",
            });
        }
    }
    Ok(())
}
