//! Bases of harmonic 1-forms: d₁h = 0 and δh = 0 (d₀ᵀ⋆₁h = 0 at every vertex).
//!
//! Two constructions (Gu 2024, "Hodge Decomposition" and "Algorithm for Random Harmonic
//! One-form"):
//!
//! * [`harmonic_representatives`]: each cohomology class \[ω\] of a *closed* 1-form has exactly
//!   one harmonic representative h = ω − dη, where d₀ᵀ⋆₁(ω − dη) = 0 (one Poisson solve per
//!   form, one factorisation for all; [`ExactSolver`]). h has the same periods as ω (dη
//!   integrates to zero on every cycle). With boundary the Neumann solve gives the harmonic
//!   field with vanishing normal component (h·n = 0), the representative of absolute
//!   cohomology H¹(M).
//! * [`random_harmonic_basis`]: random 1-forms, their harmonic parts from the full Hodge
//!   decomposition ([`HodgeSolver`]), Gram–Schmidt in the ⋆₁ inner product until b₁ of them
//!   are independent (b₁ = 2g on a closed orientable surface of genus g).
//!
//! Random numbers come from [`SplitMix64`], seeded by the caller: results are reproducible.

use crate::TopologyError;
use crate::cohomology::{CohomologyBasis, cohomology_basis};
use crate::hodge::{ExactSolver, HodgeSolver, closed_residual, inner_w};
use stokes_complex::{CellComplex, SurfaceMesh};
use stokes_dec::{Calculus, D0, D1, D2, Dim2, Dimension, Form, Geometry, InDim, Primal};

/// The workspace's SplitMix64 generator (re-exported from `stokes_complex::random`).
pub use stokes_complex::random::SplitMix64;

/// The relative threshold of [`harmonic_representatives`]' closedness check: a form with
/// ‖d₁ω‖∞ > 10⁻⁹ ‖ω‖∞ is not treated as closed.
pub const CLOSED_TOLERANCE: f64 = 1e-9;

/// The harmonic representatives hᵢ = ωᵢ − dηᵢ of closed 1-forms ωᵢ, with
/// d₀ᵀ⋆₁ d₀ ηᵢ = d₀ᵀ⋆₁ ωᵢ (natural boundary condition; see the [module documentation](self)).
///
/// # Errors
/// [`TopologyError::Hodge`] naming the first form and face where ‖d₁ω‖∞ > 10⁻⁹ ‖ω‖∞ (not
/// closed, so there is no cohomology class); the errors of [`ExactSolver::potential`].
pub fn harmonic_representatives<G: Geometry, N: Dimension>(
    solver: &ExactSolver<'_, G, N>,
    forms: &[Form<D1, Primal>],
) -> Result<Vec<Form<D1, Primal>>, TopologyError>
where
    D0: InDim<N>,
    D1: InDim<N>,
{
    let calc = solver.calculus();
    let mut out = Vec::with_capacity(forms.len());
    for (i, w) in forms.iter().enumerate() {
        let dw = crate::hodge::curl(calc.geometry(), w.values())?;
        let scale = crate::hodge::max_abs(w.values());
        if let Some((f, v)) = dw
            .iter()
            .enumerate()
            .find(|(_, v)| v.abs() > CLOSED_TOLERANCE * scale)
        {
            return Err(TopologyError::Hodge {
                what: "harmonic representative",
                reason: format!("form {i} is not closed: d₁ω = {v:e} on 2-cell {f}"),
            });
        }
        out.push(solver.remove_exact(w)?);
    }
    Ok(out)
}

/// A basis of harmonic 1-forms with the numbers that certify it.
#[derive(Clone, Debug)]
pub struct HarmonicBasis {
    /// The forms (⋆₁-orthonormal for [`random_harmonic_basis`]).
    pub forms: Vec<Form<D1, Primal>>,
    /// max over the basis of ‖d₁h‖∞ / ‖h‖∞.
    pub closed_residual: f64,
    /// max over the basis of ‖d₀ᵀ⋆₁h‖∞ / (‖⋆₁‖∞ ‖h‖∞).
    pub coclosed_residual: f64,
    /// How many random forms were drawn (0 for a basis built from closed forms).
    pub draws: usize,
}

/// The two residuals of a list of forms (see [`HarmonicBasis`]).
///
/// # Errors
/// Length mismatches.
pub fn residuals<G: Geometry, N: Dimension>(
    solver: &ExactSolver<'_, G, N>,
    forms: &[Form<D1, Primal>],
) -> Result<(f64, f64), TopologyError>
where
    D0: InDim<N>,
    D1: InDim<N>,
{
    let (mut c, mut cc) = (0.0f64, 0.0f64);
    for h in forms {
        c = c.max(closed_residual(solver.calculus(), h.values())?);
        cc = cc.max(solver.coclosed_residual(h.values())?);
    }
    Ok((c, cc))
}

/// The harmonic basis of the classes of closed forms: [`harmonic_representatives`] with
/// the residuals.
///
/// # Errors
/// As [`harmonic_representatives`].
pub fn harmonic_basis_from_closed<G: Geometry, N: Dimension>(
    solver: &ExactSolver<'_, G, N>,
    forms: &[Form<D1, Primal>],
) -> Result<HarmonicBasis, TopologyError>
where
    D0: InDim<N>,
    D1: InDim<N>,
{
    let forms = harmonic_representatives(solver, forms)?;
    let (closed_residual, coclosed_residual) = residuals(solver, &forms)?;
    Ok(HarmonicBasis {
        forms,
        closed_residual,
        coclosed_residual,
        draws: 0,
    })
}

/// The relative size below which a Gram–Schmidt remainder counts as dependent.
const INDEPENDENCE_TOLERANCE: f64 = 1e-6;

/// A ⋆₁-orthonormal basis of the `dimension` harmonic 1-forms, by Gu's (2024) random
/// algorithm: ω with independent uniform values in [−1, 1) on the edges ([`SplitMix64`]
/// seeded with `seed`), h = ω − dη − δΩ ([`HodgeSolver`]), Gram–Schmidt (twice, for
/// stability) against the forms found so far, kept when the remainder's ⋆₁-norm exceeds
/// 10⁻⁶ of h's. `dimension` is b₁ (e.g. from [`homology`](crate::homology)): 2g on a closed
/// orientable genus-g surface, the number of holes on a planar domain.
///
/// # Errors
/// [`TopologyError::Hodge`] if ⋆₁ is not a positive inner product on a harmonic part, or
/// when `dimension + 8` draws do not give `dimension` independent forms (the harmonic space
/// is smaller than claimed); the errors of [`HodgeSolver::new`] and
/// [`HodgeSolver::decompose`].
pub fn random_harmonic_basis<G: Geometry, N: Dimension>(
    calc: &Calculus<G, N>,
    dimension: usize,
    seed: u64,
) -> Result<HarmonicBasis, TopologyError>
where
    D0: InDim<N>,
    D1: InDim<N>,
    D2: InDim<N>,
{
    let solver = HodgeSolver::new(calc)?;
    let star1 = solver.exact_solver().star1().to_vec();
    let mut rng = SplitMix64::new(seed);
    let mut basis: Vec<Vec<f64>> = Vec::with_capacity(dimension);
    let mut draws = 0;
    let n1 = calc.num_cells(1);
    while basis.len() < dimension {
        if draws >= dimension + 8 {
            return Err(TopologyError::Hodge {
                what: "random harmonic basis",
                reason: format!(
                    "{draws} random forms gave only {} independent harmonic parts of the {dimension} asked for",
                    basis.len()
                ),
            });
        }
        draws += 1;
        let w = calc.form::<D1, Primal>((0..n1).map(|_| rng.next_f64()).collect())?;
        let mut h = solver.harmonic_part(&w)?.into_values();
        let n0 = inner_w(&h, &star1, &h);
        if !(n0 > 0.0) {
            if n0 < 0.0 {
                return Err(TopologyError::Hodge {
                    what: "random harmonic basis",
                    reason: format!(
                        "⋆₁ is not positive on a harmonic form (⟨h, h⟩ = {n0:e}): use a dual with positive ⋆₁"
                    ),
                });
            }
            continue;
        }
        for _ in 0..2 {
            for b in &basis {
                let c = inner_w(&h, &star1, b);
                for (x, y) in h.iter_mut().zip(b) {
                    *x -= c * y;
                }
            }
        }
        let n = inner_w(&h, &star1, &h);
        if n > (INDEPENDENCE_TOLERANCE * INDEPENDENCE_TOLERANCE) * n0 {
            let s = 1.0 / n.sqrt();
            h.iter_mut().for_each(|x| *x *= s);
            basis.push(h);
        }
    }
    let forms = basis
        .into_iter()
        .map(|v| calc.form::<D1, Primal>(v))
        .collect::<Result<Vec<_>, _>>()?;
    let (closed_residual, coclosed_residual) = residuals(solver.exact_solver(), &forms)?;
    Ok(HarmonicBasis {
        forms,
        closed_residual,
        coclosed_residual,
        draws,
    })
}

/// The Gram matrix Gᵢⱼ = ⟨ωᵢ, ωⱼ⟩ = Σₑ ωᵢ(e) ⋆₁(e) ωⱼ(e) of a list of 1-forms (its
/// determinant is nonzero iff they are independent).
///
/// # Errors
/// [`stokes_dec::DecError::WrongComplex`] for forms of another calculus.
pub fn gram_matrix<G: Geometry, N: Dimension>(
    calc: &Calculus<G, N>,
    forms: &[Form<D1, Primal>],
) -> Result<Vec<Vec<f64>>, TopologyError>
where
    D1: InDim<N>,
{
    let mut g = vec![vec![0.0; forms.len()]; forms.len()];
    for i in 0..forms.len() {
        for j in 0..=i {
            let v = calc.inner(&forms[i], &forms[j])?;
            g[i][j] = v;
            g[j][i] = v;
        }
    }
    Ok(g)
}

/// The harmonic basis of a closed orientable surface from its cohomology basis: the slicing
/// forms of the tree-cotree generators ([`cohomology_basis`]) and their harmonic
/// representatives hᵢ = ωᵢ − dηᵢ ([`harmonic_representatives`]), with the same periods
/// ∫_{γⱼ} hᵢ = ∫_{γⱼ} ωᵢ. Costs one factorisation of the Laplacian and 2g solves.
///
/// `mesh` is the surface the calculus is built on (its edge numbering is checked against the
/// calculus's).
///
/// ```
/// use stokes_complex::generators;
/// use stokes_dec::{Calculus, Dim2};
/// use stokes_topology::harmonic::harmonic_basis_from_cohomology;
/// let torus = generators::torus(2.0, 0.7, 16, 10).unwrap();
/// let calc = Calculus::<_, Dim2>::new(&torus).unwrap();
/// let (cohomology, harmonic) = harmonic_basis_from_cohomology(&calc, torus.complex()).unwrap();
/// assert_eq!(harmonic.forms.len(), 2);
/// assert!(harmonic.coclosed_residual < 1e-9);
/// assert_eq!(cohomology.periods[0][1].abs(), 1.0);
/// ```
///
/// # Errors
/// [`TopologyError::Hodge`] if the mesh does not match the calculus or is not orientable;
/// as [`cohomology_basis`], [`ExactSolver::new`] and [`harmonic_representatives`].
pub fn harmonic_basis_from_cohomology<G: Geometry>(
    calc: &Calculus<G, Dim2>,
    mesh: &SurfaceMesh,
) -> Result<(CohomologyBasis, HarmonicBasis), TopologyError> {
    if mesh.cell_counts() != calc.geometry().cell_counts() {
        return Err(TopologyError::Hodge {
            what: "harmonic basis from cohomology",
            reason: format!(
                "the mesh has cell counts {:?}, the calculus {:?}",
                mesh.cell_counts(),
                calc.geometry().cell_counts()
            ),
        });
    }
    let cohomology = cohomology_basis(mesh)?;
    let solver = ExactSolver::new(calc)?;
    let forms = cohomology
        .forms
        .iter()
        .map(|w| calc.form::<D1, Primal>(w.clone()))
        .collect::<Result<Vec<_>, _>>()?;
    let basis = harmonic_basis_from_closed(&solver, &forms)?;
    Ok((cohomology, basis))
}
