//! The Hodge decomposition of primal 1-forms, ω = dη + δΩ + h (Gu 2024, "Hodge
//! Decomposition", equations (6)–(9); MIT DEC lecture 2019, "Helmholtz–Hodge decomposition").
//!
//! Everything is written against a [`Calculus`] of any dimension n ≥ 2 (triangle and polygon
//! surfaces, pixel grids, tetrahedral meshes), with the inner product ⟨α, β⟩ = αᵀ⋆₁β of the
//! calculus's dual structure.
//!
//! # The two solves
//!
//! * **Exact part.** dη is the ⋆₁-orthogonal projection of ω onto im d₀:
//!   `d₀ᵀ ⋆₁ d₀ η = d₀ᵀ ⋆₁ ω` (seed equation (8), the cotangent Laplacian on the left). The
//!   matrix is the bare Laplacian of the calculus, with no boundary term: at a boundary vertex
//!   the equation is Gu's (2024) equation (9), the natural (Neumann) condition
//!   ∂η/∂n = ω(n). Its kernel is the constants on each connected component; one vertex per
//!   component is pinned (η = 0 there, [`DirichletSystem`]), which solves the singular system
//!   exactly because every component's equations sum to zero (1ᵀd₀ᵀ = (d₀1)ᵀ = 0), and η is
//!   then shifted to ⋆₀-weighted mean zero on each component.
//! * **Coexact part.** δΩ = ⋆₁⁻¹ d₁ᵀ ⋆₂ Ω (the codifferential δ₂ of the calculus) must carry
//!   all of dω: d₁ δ₂ Ω = d₁ ω. Multiplying by ⋆₂ gives the symmetric system
//!   `(⋆₂ d₁ ⋆₁⁻¹ d₁ᵀ ⋆₂) Ω = ⋆₂ d₁ ω` — seed equation (6) with F = −⋆₂Ω and the cotangent
//!   weights inverted; in the dual variable β = ⋆₂Ω it is (d₁ ⋆₁⁻¹ d₁ᵀ) β = d₁ω. A boundary
//!   edge has no face on its far side: the bare matrix treats that missing face as Ω = 0
//!   (seed equation (7)), i.e. **Dirichlet** Ω = 0 outside the surface. On a closed
//!   orientable component the kernel is Ω ∝ ⋆₂⁻¹s (s = ±1 the coherent orientation): one face
//!   is pinned and Ω is made ⋆₂-orthogonal to that kernel afterwards. On a 3-complex the full
//!   Hodge Laplacian on 2-forms is used, `⋆₂Δ₂ = ⋆₂ d₁ ⋆₁⁻¹ d₁ᵀ ⋆₂ + d₂ᵀ ⋆₃ d₂`, whose kernel
//!   is the harmonic 2-forms (none on a solid ball; a complex with cavities is refused), and
//!   since Δ₂ maps im d₁ to itself the solution lies in im d₁, so d₁δ₂Ω = d₁ω again.
//!
//! [`HodgeSolver::decompose`] takes one step of iterative refinement (the remainder's own
//! exact and coexact parts, at rounding level, are solved for and moved over), so that h is
//! closed and coclosed to rounding relative to h itself, not only relative to ω.
//!
//! h = ω − dη − δΩ is the remainder: closed (d₁h = 0) and coclosed (d₀ᵀ⋆₁h = 0 at every
//! vertex, boundary ones included). With boundary this is the harmonic space with vanishing
//! normal component, h·n = 0, of dimension b₁ (it represents absolute cohomology H¹(M)).
//! The three parts are mutually ⋆₁-orthogonal: ⟨d₀a, ⋆₁⁻¹d₁ᵀb⟩ = aᵀ d₀ᵀ d₁ᵀ b = 0 exactly,
//! and h is orthogonal to both by the two normal equations.
//!
//! Tested on triangle surfaces (closed, with boundary, non-orientable), triangulated and
//! pixel grids ([`CubicalComplex`](stokes_complex::CubicalComplex)), tetrahedral meshes and
//! voxel sets.
//!
//! Requirements: the exact solve needs d₀ᵀ⋆₁d₀ positive definite once pinned (true when ⋆₁
//! ≥ 0 and often with a few negative circumcentric weights); the coexact solve also needs
//! ⋆₁⁻¹, so a zero dual edge (two right angles opposite an edge, as in a triangulated square
//! grid with the circumcentric dual) is reported — use the barycentric dual there.

use crate::TopologyError;
use faer::sparse::SparseColMat;
use stokes_complex::CellComplex;
use stokes_dec::solve::{DirichletSystem, Ordering};
use stokes_dec::{
    Calculus, D0, D1, D2, DecError, Dimension, Form, Geometry, InDim, Matrix, Operator, Primal,
    Space,
};

/// `y = Aᵀ x` for a stored matrix (no transposed copy).
pub(crate) fn apply_transpose(a: &Matrix, x: &[f64]) -> Vec<f64> {
    match a {
        Matrix::Diagonal(d) => d.iter().zip(x).map(|(a, b)| a * b).collect(),
        Matrix::Sparse(s) => {
            let (cp, ri, v) = (s.symbolic().col_ptr(), s.symbolic().row_idx(), s.val());
            (0..s.ncols())
                .map(|j| (cp[j]..cp[j + 1]).map(|p| v[p] * x[ri[p]]).sum())
                .collect()
        }
    }
}

/// The diagonal of a diagonal operator (a Hodge star) called `name` in messages.
fn diagonal_of<A: Space, B: Space>(
    op: &Operator<A, B>,
    name: &str,
) -> Result<Vec<f64>, TopologyError> {
    op.matrix()
        .diagonal()
        .map(<[f64]>::to_vec)
        .ok_or_else(|| TopologyError::Hodge {
            what: "Hodge decomposition",
            reason: format!("{name} is not diagonal"),
        })
}

fn dot_weighted(a: &[f64], w: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(w).zip(b).map(|((x, w), y)| x * w * y).sum()
}

/// Above this many vertices the exact part's Laplacian is ordered by nested dissection
/// instead of AMD.
const ND_THRESHOLD: usize = 50_000;

/// Solves `d₀ᵀ⋆₁d₀ η = d₀ᵀ⋆₁ω` for the exact part of 1-forms (see the [module
/// documentation](self)): one factorisation, reused for every form.
///
/// Cost: building L = d₀ᵀ⋆₁d₀ and one sparse Cholesky factorisation of the pinned system;
/// then `O(nnz(L_factor))` per form.
pub struct ExactSolver<'c, G: Geometry, N: Dimension> {
    calc: &'c Calculus<G, N>,
    d0: Operator<Form<D0, Primal>, Form<D1, Primal>>,
    star1: Vec<f64>,
    system: DirichletSystem,
    pins: Vec<usize>,
    component: Vec<u32>,
    mean_weights: Vec<f64>,
    plain_mean_components: Vec<usize>,
    n_components: usize,
}

impl<'c, G: Geometry, N: Dimension> ExactSolver<'c, G, N>
where
    D0: InDim<N>,
    D1: InDim<N>,
{
    /// Assembles and factorises the pinned Laplacian.
    ///
    /// # Errors
    /// [`TopologyError::Dec`] for a degenerate ⋆₁ ([`DecError::DegenerateCell`]), a
    /// Laplacian that is not positive definite once pinned ([`DecError::NotPositiveDefinite`]:
    /// too many negative circumcentric weights — use another dual), a dual structure without
    /// ⋆₀ ([`DecError::Unsupported`]) or a ⋆₀ that is not finite ([`DecError::NonFinite`]
    /// naming the vertex).
    pub fn new(calc: &'c Calculus<G, N>) -> Result<Self, TopologyError> {
        let Ok(d0) = calc.d::<D0>();
        let star1 = diagonal_of(&calc.star::<D1>()?, "star1")?;
        let Matrix::Sparse(l) = calc.laplacian()?.matrix().clone() else {
            return Err(TopologyError::Hodge {
                what: "Laplacian",
                reason: "d₀ᵀ⋆₁d₀ is not stored as a sparse matrix".into(),
            });
        };
        let comps = calc.geometry().connected_components();
        let mut pins = vec![usize::MAX; comps.count];
        for (v, &c) in comps.vertex_component.iter().enumerate() {
            if pins[c as usize] == usize::MAX {
                pins[c as usize] = v;
            }
        }
        // nested dissection beats AMD end to end on large meshes (1M-triangle torus: less
        // fill, a faster factorisation, see stokes-dec's solve bench)
        let ordering = if l.nrows() > ND_THRESHOLD {
            Ordering::NestedDissection
        } else {
            Ordering::Amd
        };
        let system = DirichletSystem::with_ordering(&l, &pins, ordering)
            .map_err(|e| explain(e, &star1, "exact part (d₀ᵀ⋆₁d₀ η = d₀ᵀ⋆₁ω)"))?;
        // ⋆₀-weighted means where the component's ⋆₀ has a positive sum, plain means otherwise
        // (a component without area, such as a lone edge, or one whose signed circumcentric
        // ⋆₀ sums to ≤ 0); those components are reported, and a ⋆₀ that is missing or not
        // finite is an error rather than replaced
        let star0 = diagonal_of(&calc.star::<D0>()?, "star0")?;
        if let Some(v) = star0.iter().position(|x| !x.is_finite()) {
            return Err(DecError::NonFinite {
                what: "⋆₀ (the weights of the potential's mean)",
                index: v,
            }
            .into());
        }
        let mut sums = vec![0.0; comps.count];
        for (v, &c) in comps.vertex_component.iter().enumerate() {
            sums[c as usize] += star0[v];
        }
        let plain_mean_components: Vec<usize> =
            (0..comps.count).filter(|&c| !(sums[c] > 0.0)).collect();
        let mean_weights = comps
            .vertex_component
            .iter()
            .enumerate()
            .map(|(v, &c)| {
                if sums[c as usize] > 0.0 {
                    star0[v]
                } else {
                    1.0
                }
            })
            .collect();
        Ok(ExactSolver {
            calc,
            d0,
            star1,
            system,
            pins,
            component: comps.vertex_component,
            mean_weights,
            plain_mean_components,
            n_components: comps.count,
        })
    }

    /// The connected components (by index of [`CellComplex::connected_components`], in
    /// increasing order) on which [`potential`](Self::potential) is shifted to plain mean
    /// zero instead of ⋆₀-weighted mean zero, because the component's ⋆₀ sums to ≤ 0 (no
    /// area, or negative signed circumcentric areas). Empty in the usual case.
    pub fn plain_mean_components(&self) -> &[usize] {
        &self.plain_mean_components
    }

    /// The calculus.
    pub fn calculus(&self) -> &'c Calculus<G, N> {
        self.calc
    }

    /// The vertex pinned in each connected component (its lowest-numbered vertex).
    pub fn pinned_vertices(&self) -> &[usize] {
        &self.pins
    }

    /// The potential η of the exact part of ω: the solution of d₀ᵀ⋆₁d₀ η = d₀ᵀ⋆₁ω with
    /// ⋆₀-weighted mean zero on each connected component (plain mean zero on those of
    /// [`plain_mean_components`](Self::plain_mean_components)).
    ///
    /// # Errors
    /// [`DecError::WrongComplex`] for a form of another calculus; a non-finite solution.
    pub fn potential(&self, omega: &Form<D1, Primal>) -> Result<Form<D0, Primal>, TopologyError> {
        // ⋆₁ω through the typed operator: this checks that ω belongs to the calculus
        let s1 = self.calc.star::<D1>()?.apply(omega)?;
        let rhs = apply_transpose(self.d0.matrix(), s1.values());
        let zeros = vec![0.0; self.pins.len()];
        let mut eta = self.system.solve(&rhs, &zeros)?;
        let mut num = vec![0.0; self.n_components];
        let mut den = vec![0.0; self.n_components];
        for (v, &c) in self.component.iter().enumerate() {
            num[c as usize] += self.mean_weights[v] * eta[v];
            den[c as usize] += self.mean_weights[v];
        }
        for (v, &c) in self.component.iter().enumerate() {
            let c = c as usize;
            if den[c] != 0.0 {
                eta[v] -= num[c] / den[c];
            }
        }
        Ok(self.calc.form(eta)?)
    }

    /// dη for a 0-form η.
    ///
    /// # Errors
    /// [`DecError::WrongComplex`] for a form of another calculus.
    pub fn gradient(&self, eta: &Form<D0, Primal>) -> Result<Form<D1, Primal>, TopologyError> {
        Ok(self.d0.apply(eta)?)
    }

    /// ω − dη: the ⋆₁-orthogonal projection of ω onto the coclosed forms
    /// (d₀ᵀ⋆₁(ω − dη) = 0 at every vertex). For a closed ω this is the harmonic
    /// representative of its cohomology class.
    ///
    /// # Errors
    /// As [`potential`](Self::potential).
    pub fn remove_exact(
        &self,
        omega: &Form<D1, Primal>,
    ) -> Result<Form<D1, Primal>, TopologyError> {
        let eta = self.potential(omega)?;
        let de = self.gradient(&eta)?;
        Ok(omega.add_scaled(-1.0, &de)?)
    }

    /// The coclosed residual ‖d₀ᵀ⋆₁ω‖∞ / (‖⋆₁‖∞ ‖ω‖∞) of a 1-form (0 for ω = 0): how far
    /// ω is from δω = 0, relative to its scale.
    ///
    /// # Errors
    /// [`DecError::LengthMismatch`] for a form of the wrong length.
    pub fn coclosed_residual(&self, omega: &[f64]) -> Result<f64, TopologyError> {
        check_len("1-form", self.star1.len(), omega.len())?;
        let s: Vec<f64> = omega.iter().zip(&self.star1).map(|(a, b)| a * b).collect();
        let r = max_abs(&apply_transpose(self.d0.matrix(), &s));
        let scale = max_abs(&self.star1) * max_abs(omega);
        Ok(if scale > 0.0 { r / scale } else { 0.0 })
    }

    /// The ⋆₁ weights of the inner product.
    pub fn star1(&self) -> &[f64] {
        &self.star1
    }
}

/// A failed factorisation explained: a matrix that is not positive definite is blamed on the
/// negative entries of ⋆₁ (naming the first), anything else passed through.
fn explain(e: DecError, star1: &[f64], what: &'static str) -> TopologyError {
    match e {
        DecError::NotPositiveDefinite { pivot, n } => {
            let mut neg = star1.iter().enumerate().filter(|(_, x)| **x < 0.0);
            let first = neg.next().map(|(i, x)| (i, *x));
            let count = first.map_or(0, |_| 1 + neg.count());
            TopologyError::Hodge {
                what,
                reason: match first {
                    Some((edge, x)) => format!(
                        "the system is not positive definite (pivot {pivot} of {n}): ⋆₁ has \
                         {count} negative entries, the first on edge {edge} ({x:e}); use a dual \
                         with positive ⋆₁ (barycentric)"
                    ),
                    None => format!(
                        "the system is not positive definite (pivot {pivot} of {n}) although ⋆₁ \
                         ≥ 0: the complex is not coherently oriented or the metric is degenerate"
                    ),
                },
            }
        }
        other => other.into(),
    }
}

fn check_len(what: &'static str, expected: usize, got: usize) -> Result<(), TopologyError> {
    if expected != got {
        return Err(DecError::LengthMismatch {
            what,
            expected,
            got,
        }
        .into());
    }
    Ok(())
}

pub(crate) fn max_abs(x: &[f64]) -> f64 {
    x.iter().fold(0.0f64, |m, v| m.max(v.abs()))
}

/// The closed residual ‖d₁ω‖∞ / ‖ω‖∞ of a 1-form (0 for ω = 0), exact integer d₁.
///
/// # Errors
/// [`TopologyError::Dec`] if d₁ is unavailable or the length is wrong.
pub fn closed_residual<G: Geometry, N: Dimension>(
    calc: &Calculus<G, N>,
    omega: &[f64],
) -> Result<f64, TopologyError> {
    let m = max_abs(omega);
    let c = curl(calc.geometry(), omega)?;
    Ok(if m > 0.0 { max_abs(&c) / m } else { 0.0 })
}

/// d₁ω = ∂₂ᵀω on every 2-cell, read straight from the signed incidence (no matrix is built):
/// (d₁ω)(f) = Σ_{e ∈ ∂f} ±ω(e).
///
/// # Errors
/// [`DecError::LengthMismatch`] for a form of the wrong length; the complex's incidence
/// errors.
pub fn curl<C: CellComplex + ?Sized>(c: &C, omega: &[f64]) -> Result<Vec<f64>, TopologyError> {
    let b2 = c.boundary(2)?;
    check_len("1-form", b2.nrows(), omega.len())?;
    Ok((0..b2.ncols())
        .map(|f| b2.column(f).map(|(e, s)| s as f64 * omega[e]).sum())
        .collect())
}

/// The closed orientable 2-dimensional components of a 2-complex: for each, one face and the
/// coherent signs s (s ∈ {±1} on its faces, 0 elsewhere) with ∂₂ s = 0.
fn closed_orientable_components<C: CellComplex + ?Sized>(
    c: &C,
) -> Result<Vec<(usize, Vec<(usize, f64)>)>, TopologyError> {
    let b2 = c.boundary(2)?;
    let (ne, nf) = (b2.nrows(), b2.ncols());
    // edge → (face, sign) lists
    let mut count = vec![0usize; ne + 1];
    for f in 0..nf {
        for (e, _) in b2.column(f) {
            count[e + 1] += 1;
        }
    }
    for e in 0..ne {
        count[e + 1] += count[e];
    }
    let mut fill = count.clone();
    let mut ef = vec![(0usize, 0i8); count[ne]];
    for f in 0..nf {
        for (e, s) in b2.column(f) {
            ef[fill[e]] = (f, s);
            fill[e] += 1;
        }
    }
    let mut sign = vec![0i8; nf];
    let mut out = Vec::new();
    let mut stack = Vec::new();
    for f0 in 0..nf {
        if sign[f0] != 0 {
            continue;
        }
        sign[f0] = 1;
        stack.push(f0);
        let mut members = vec![f0];
        let mut closed = true;
        while let Some(f) = stack.pop() {
            for (e, s) in b2.column(f) {
                let nb = &ef[count[e]..count[e + 1]];
                if nb.len() != 2 {
                    closed = false; // a boundary (or branching) edge
                }
                for &(g, t) in nb {
                    if g == f {
                        continue;
                    }
                    // the edge cancels when sign[f]·s + sign[g]·t = 0
                    let want = -sign[f] * s * t;
                    if sign[g] == 0 {
                        sign[g] = want;
                        members.push(g);
                        stack.push(g);
                    } else if sign[g] != want {
                        closed = false; // non-orientable
                    }
                }
            }
        }
        if closed {
            let s = members.iter().map(|&f| (f, sign[f] as f64)).collect();
            out.push((f0, s));
        }
    }
    Ok(out)
}

/// Solves for the coexact part δΩ of 1-forms (see the [module documentation](self)): one
/// factorisation of ⋆₂d₁⋆₁⁻¹d₁ᵀ⋆₂ (plus d₂ᵀ⋆₃d₂ on 3-complexes), reused for every form.
pub struct CoexactSolver<'c, G: Geometry, N: Dimension> {
    calc: &'c Calculus<G, N>,
    d1: Operator<Form<D1, Primal>, Form<D2, Primal>>,
    star1_inv: Vec<f64>,
    star2: Vec<f64>,
    system: DirichletSystem,
    kernels: Vec<Vec<(usize, f64)>>,
    pins: Vec<usize>,
}

impl<'c, G: Geometry, N: Dimension> CoexactSolver<'c, G, N>
where
    D1: InDim<N>,
    D2: InDim<N>,
{
    /// Assembles and factorises the system for Ω.
    ///
    /// # Errors
    /// [`DecError::DegenerateDualCell`] (inside [`TopologyError::Dec`]) where ⋆₁ has a zero
    /// entry; [`DecError::NotPositiveDefinite`] for a system that is not positive definite
    /// (negative ⋆₁ entries); [`TopologyError::Hodge`] for a 3-complex with harmonic 2-forms
    /// (cavities).
    pub fn new(calc: &'c Calculus<G, N>) -> Result<Self, TopologyError> {
        let n = N::N;
        let Ok(d1) = calc.d::<D1>();
        let star1_inv = diagonal_of(&calc.star_inv::<D1>()?, "star1-inv")?;
        let star2 = diagonal_of(&calc.star::<D2>()?, "star2")?;
        // B = ⋆₁^{-1/2}-free form: K = (d₁ᵀ⋆₂)ᵀ ⋆₁⁻¹ (d₁ᵀ⋆₂)
        let d1t_s2 = d1
            .matrix()
            .transpose()?
            .compose(&Matrix::Diagonal(star2.clone()))?;
        let mut k = d1t_s2
            .transpose()?
            .compose(&Matrix::Diagonal(star1_inv.clone()))?
            .compose(&d1t_s2)?;
        let (kernels, pins) = if n == 2 {
            let comps = closed_orientable_components(calc.geometry())?;
            let pins = comps.iter().map(|c| c.0).collect();
            let kernels = comps
                .into_iter()
                .map(|(_, s)| {
                    s.into_iter()
                        .map(|(f, sg)| (f, sg / star2[f]))
                        .collect::<Vec<_>>()
                })
                .collect();
            (kernels, pins)
        } else {
            // the dimension is a run-time branch here, and the typed d₂ and ⋆₃ need D3 ∈ N
            // at compile time: the same matrices by degree number
            let d2 = calc.operator_by_name("d2")?.matrix;
            let star3 = calc.operator_by_name("star3")?.matrix;
            let star3 =
                star3
                    .diagonal()
                    .map(<[f64]>::to_vec)
                    .ok_or_else(|| TopologyError::Hodge {
                        what: "Hodge decomposition",
                        reason: "star3 is not diagonal".into(),
                    })?;
            let t = d2
                .transpose()?
                .compose(&Matrix::Diagonal(star3))?
                .compose(&d2)?;
            k = k.add(&t)?;
            (Vec::new(), Vec::new())
        };
        let k: SparseColMat<usize, f64> = k.to_sparse()?;
        let system = match DirichletSystem::new(&k, &pins) {
            Ok(s) => s,
            Err(DecError::NotPositiveDefinite { pivot, n: size }) if n >= 3 => {
                return Err(TopologyError::Hodge {
                    what: "coexact part",
                    reason: format!(
                        "the Hodge Laplacian on 2-forms is singular or indefinite (pivot {pivot} of \
                         {size}): the complex has cavities (harmonic 2-forms) or negative stars"
                    ),
                });
            }
            Err(e) => {
                let star1: Vec<f64> = star1_inv.iter().map(|x| 1.0 / x).collect();
                return Err(explain(e, &star1, "coexact part (⋆₂d₁⋆₁⁻¹d₁ᵀ⋆₂ Ω = ⋆₂d₁ω)"));
            }
        };
        Ok(CoexactSolver {
            calc,
            d1,
            star1_inv,
            star2,
            system,
            kernels,
            pins,
        })
    }

    /// The copotential Ω of the coexact part of ω: the solution of the system above,
    /// ⋆₂-orthogonal to the kernel (the harmonic 2-forms of closed orientable components).
    ///
    /// # Errors
    /// [`DecError::WrongComplex`] for a form of another calculus; a non-finite solution.
    pub fn copotential(&self, omega: &Form<D1, Primal>) -> Result<Form<D2, Primal>, TopologyError> {
        let dw = self.d1.apply(omega)?;
        let rhs: Vec<f64> = dw
            .values()
            .iter()
            .zip(&self.star2)
            .map(|(a, b)| a * b)
            .collect();
        let zeros = vec![0.0; self.pins.len()];
        let mut big = self.system.solve(&rhs, &zeros)?;
        for kern in &self.kernels {
            // project out k in the ⋆₂ inner product: c = ⟨Ω, k⟩ / ⟨k, k⟩
            let (mut num, mut den) = (0.0, 0.0);
            for &(f, kv) in kern {
                num += big[f] * self.star2[f] * kv;
                den += kv * self.star2[f] * kv;
            }
            if den > 0.0 {
                let c = num / den;
                for &(f, kv) in kern {
                    big[f] -= c * kv;
                }
            }
        }
        Ok(self.calc.form(big)?)
    }

    /// δΩ = ⋆₁⁻¹ d₁ᵀ ⋆₂ Ω for a primal 2-form Ω (the codifferential δ₂ of the calculus).
    ///
    /// # Errors
    /// [`DecError::WrongComplex`] for a form of another calculus.
    pub fn codifferential(
        &self,
        big: &Form<D2, Primal>,
    ) -> Result<Form<D1, Primal>, TopologyError> {
        // the typed star checks ownership
        let s2 = self.calc.star::<D2>()?.apply(big)?;
        let t = apply_transpose(self.d1.matrix(), s2.values());
        let v = t.iter().zip(&self.star1_inv).map(|(a, b)| a * b).collect();
        Ok(self.calc.form(v)?)
    }
}

/// The Hodge decomposition ω = dη + δΩ + h of a primal 1-form (see the [module
/// documentation](self) for the equations and boundary conditions).
#[derive(Clone, Debug)]
pub struct HodgeDecomposition {
    /// The exact part dη (⋆₁-projection of ω onto im d₀).
    pub exact: Form<D1, Primal>,
    /// The coexact part δΩ = ⋆₁⁻¹ d₁ᵀ ⋆₂ Ω (⋆₁-projection onto im δ₂).
    pub coexact: Form<D1, Primal>,
    /// The harmonic part h = ω − dη − δΩ: d₁h = 0 and d₀ᵀ⋆₁h = 0.
    pub harmonic: Form<D1, Primal>,
    /// The potential η (a primal 0-form, ⋆₀-weighted mean zero per component, see
    /// [`ExactSolver::plain_mean_components`] for the exceptions).
    pub potential: Form<D0, Primal>,
    /// The copotential Ω (a primal 2-form, Dirichlet Ω = 0 beyond the boundary).
    pub copotential: Form<D2, Primal>,
}

/// Both solvers of the Hodge decomposition, factorised once and reused for any number of
/// 1-forms.
///
/// ```
/// use stokes_complex::generators;
/// use stokes_dec::{Barycentric, Calculus, Dim2};
/// use stokes_topology::hodge::HodgeSolver;
/// let torus = generators::torus(2.0, 0.7, 16, 10).unwrap();
/// // (the circumcentric ⋆₁ of this torus vanishes on the diagonals, so ⋆₁⁻¹ does not exist)
/// let calc = Calculus::<_, Dim2>::with_dual(&torus, Barycentric).unwrap();
/// let hodge = HodgeSolver::new(&calc).unwrap();
/// let w = calc.form((0..calc.num_cells(1)).map(|e| ((e * 37 % 11) as f64) - 5.0).collect()).unwrap();
/// let h = hodge.decompose(&w).unwrap();
/// let sum = h.exact.add_scaled(1.0, &h.coexact).unwrap().add_scaled(1.0, &h.harmonic).unwrap();
/// assert!(sum.add_scaled(-1.0, &w).unwrap().max_abs() < 1e-12);
/// assert!(calc.inner(&h.exact, &h.coexact).unwrap().abs() < 1e-9);
/// ```
pub struct HodgeSolver<'c, G: Geometry, N: Dimension> {
    exact: ExactSolver<'c, G, N>,
    coexact: CoexactSolver<'c, G, N>,
}

impl<'c, G: Geometry, N: Dimension> HodgeSolver<'c, G, N>
where
    D0: InDim<N>,
    D1: InDim<N>,
    D2: InDim<N>,
{
    /// Builds and factorises both systems.
    ///
    /// # Errors
    /// As [`ExactSolver::new`] and [`CoexactSolver::new`].
    pub fn new(calc: &'c Calculus<G, N>) -> Result<Self, TopologyError> {
        Ok(HodgeSolver {
            exact: ExactSolver::new(calc)?,
            coexact: CoexactSolver::new(calc)?,
        })
    }

    /// The exact-part solver.
    pub fn exact_solver(&self) -> &ExactSolver<'c, G, N> {
        &self.exact
    }

    /// The coexact-part solver.
    pub fn coexact_solver(&self) -> &CoexactSolver<'c, G, N> {
        &self.coexact
    }

    /// The decomposition of ω.
    ///
    /// # Errors
    /// [`DecError::WrongComplex`] for a form of another calculus; a non-finite solution.
    pub fn decompose(&self, omega: &Form<D1, Primal>) -> Result<HodgeDecomposition, TopologyError> {
        let mut potential = self.exact.potential(omega)?;
        let mut copotential = self.coexact.copotential(omega)?;
        // one step of iterative refinement: the remainder's own exact and coexact parts
        // (rounding-level) are moved over, so that h is closed and coclosed to rounding
        // relative to h rather than to ω
        let first = omega
            .add_scaled(-1.0, &self.exact.gradient(&potential)?)?
            .add_scaled(-1.0, &self.coexact.codifferential(&copotential)?)?;
        potential = potential.add_scaled(1.0, &self.exact.potential(&first)?)?;
        copotential = copotential.add_scaled(1.0, &self.coexact.copotential(&first)?)?;
        let exact = self.exact.gradient(&potential)?;
        let coexact = self.coexact.codifferential(&copotential)?;
        let harmonic = omega.add_scaled(-1.0, &exact)?.add_scaled(-1.0, &coexact)?;
        Ok(HodgeDecomposition {
            exact,
            coexact,
            harmonic,
            potential,
            copotential,
        })
    }

    /// The harmonic part ω − dη − δΩ alone.
    ///
    /// # Errors
    /// As [`decompose`](Self::decompose).
    pub fn harmonic_part(
        &self,
        omega: &Form<D1, Primal>,
    ) -> Result<Form<D1, Primal>, TopologyError> {
        Ok(self.decompose(omega)?.harmonic)
    }
}

/// The Hodge decomposition of one 1-form (builds a [`HodgeSolver`]; keep the solver to
/// decompose several forms).
///
/// # Errors
/// As [`HodgeSolver::new`] and [`HodgeSolver::decompose`].
pub fn hodge_decomposition<G: Geometry, N: Dimension>(
    calc: &Calculus<G, N>,
    omega: &Form<D1, Primal>,
) -> Result<HodgeDecomposition, TopologyError>
where
    D0: InDim<N>,
    D1: InDim<N>,
    D2: InDim<N>,
{
    HodgeSolver::new(calc)?.decompose(omega)
}

/// Weighted inner product helper shared by the other modules: Σ aᵢ wᵢ bᵢ.
pub(crate) fn inner_w(a: &[f64], w: &[f64], b: &[f64]) -> f64 {
    dot_weighted(a, w, b)
}

#[cfg(test)]
mod tests {
    use super::*;
    use stokes_complex::generators;
    use stokes_dec::Dim2;

    /// The barycentric dual with its ⋆₀ (the dual volumes of vertices) changed by `edit`.
    struct EditedStar0(fn(&mut Option<Vec<f64>>));

    impl stokes_dec::DualStructure for EditedStar0 {
        fn name(&self) -> &str {
            "edited barycentric"
        }
        fn volumes(&self, g: &dyn Geometry) -> Result<stokes_dec::Volumes, DecError> {
            let mut v = stokes_dec::Barycentric.volumes(g)?;
            (self.0)(&mut v.dual[0]);
            Ok(v)
        }
    }

    #[test]
    fn the_potential_falls_back_to_plain_means_only_where_star0_sums_to_zero() {
        let torus = generators::torus(2.0, 0.7, 8, 6).unwrap();
        let omega: Vec<f64> = (0..torus.num_cells(1))
            .map(|e| ((e * 7 % 5) as f64) - 2.0)
            .collect();
        // the usual case: ⋆₀-weighted mean zero, no fallback
        let calc = Calculus::<_, Dim2>::with_dual(&torus, stokes_dec::Barycentric).unwrap();
        let exact = ExactSolver::new(&calc).unwrap();
        assert!(exact.plain_mean_components().is_empty());
        let star0 = diagonal_of(&calc.star::<D0>().unwrap(), "star0").unwrap();
        let eta = exact.potential(&calc.form(omega.clone()).unwrap()).unwrap();
        let weighted: f64 = eta.values().iter().zip(&star0).map(|(a, b)| a * b).sum();
        let plain: f64 = eta.values().iter().sum();
        assert!(weighted.abs() < 1e-12, "{weighted}");
        assert!(plain.abs() > 1e-6, "the test needs the two means to differ");
        // ⋆₀ = 0 everywhere (a component without area): the named case, plain means, reported
        let calc = Calculus::<_, Dim2>::with_dual(
            &torus,
            EditedStar0(|d| d.iter_mut().flatten().for_each(|x| *x = 0.0)),
        )
        .unwrap();
        let exact = ExactSolver::new(&calc).unwrap();
        assert_eq!(exact.plain_mean_components(), &[0]);
        let eta = exact.potential(&calc.form(omega).unwrap()).unwrap();
        assert!(eta.values().iter().sum::<f64>().abs() < 1e-12);
        // a non-finite ⋆₀ at one vertex is an error naming it (it used to get weight 1)
        let calc = Calculus::<_, Dim2>::with_dual(
            &torus,
            EditedStar0(|d| {
                if let Some(d) = d {
                    d[5] = f64::NAN;
                }
            }),
        )
        .unwrap();
        assert!(matches!(
            ExactSolver::new(&calc),
            Err(TopologyError::Dec(DecError::NonFinite { index: 5, .. }))
        ));
        // a dual without ⋆₀ is an error (it used to give unit weights silently)
        let calc = Calculus::<_, Dim2>::with_dual(&torus, EditedStar0(|d| *d = None)).unwrap();
        assert!(matches!(
            ExactSolver::new(&calc),
            Err(TopologyError::Dec(DecError::Unsupported { .. }))
        ));
    }
}
