//! The backtracking line search of the flow: halve the Newton step until the energy decreases
//! by Armijo's rule and every face stays Euclidean (flipping to Delaunay at each trial point
//! where the scheme flips).

use super::Scheme;
use super::flow::{Eval, FLIP_TOL, Flow};
use super::ptolemy::Flip;
use crate::FieldsError;

/// 8-point Gauss–Legendre nodes and weights on [0, 1].
pub(super) const GAUSS8: [(f64, f64); 8] = [
    (0.019855071751231856, 0.05061426814518813),
    (0.10166676129318664, 0.11119051722668724),
    (0.2372337950418355, 0.15685332293894363),
    (0.4082826787521751, 0.181341891689181),
    (0.591717321247825, 0.181341891689181),
    (0.7627662049581645, 0.15685332293894363),
    (0.8983332387068134, 0.11119051722668724),
    (0.9801449282487682, 0.05061426814518813),
];

/// The current point of the flow.
pub(super) struct Point<'a> {
    pub(super) u: &'a [f64],
    pub(super) eval: &'a Eval,
    /// The energy at `u` (circle packings: relative to the start).
    pub(super) energy: f64,
}

/// What the line search settles on.
pub(super) struct Accepted {
    pub(super) eval: Eval,
    pub(super) energy: f64,
    pub(super) u: Vec<f64>,
    pub(super) step: f64,
    /// The last trial that broke a triangle inequality: the face and its lengths.
    pub(super) blocked: Option<(usize, [f64; 3])>,
}

/// The search's parameters.
pub(super) struct Rule {
    pub(super) armijo: f64,
    /// Flip to Delaunay at each trial point (Yamabe with flips).
    pub(super) flips: bool,
    pub(super) flip_limit: usize,
}

/// Backtracking from t = 1 along `delta` (`gd` = ∇E·δ < 0): the first t = 2⁻ᵏ ≥ 1e-12 whose
/// point keeps every face Euclidean and satisfies `E(u + tδ) ≤ E(u) + armijo·t·gd` (up to a
/// rounding slack of 1e-13 of the energies). The energy is closed-form for Yamabe and, for
/// circle packings, `E(u) + ∫₀ᵗ ∇E(u + sδ)·δ ds` by 8-point Gauss–Legendre.
///
/// `Ok(Err(blocked))` when no step is accepted (the last face that broke, if any).
///
/// # Errors
/// [`FieldsError::RicciFlipLimit`] if a Delaunay pass does not terminate.
#[allow(clippy::type_complexity)]
pub(super) fn line_search(
    flow: &mut Flow,
    at: &Point<'_>,
    delta: &[f64],
    gd: f64,
    rule: &Rule,
    flip_log: &mut Vec<Flip>,
) -> Result<Result<Accepted, (f64, Option<(usize, [f64; 3])>)>, FieldsError> {
    let mut t = 1.0;
    let mut last_bad: Option<(usize, [f64; 3])> = None;
    loop {
        if t < 1e-12 {
            return Ok(Err((t, last_bad)));
        }
        let ut: Vec<f64> = at.u.iter().zip(delta).map(|(a, d)| a + t * d).collect();
        if rule.flips {
            flow.tri
                .make_delaunay(&ut, FLIP_TOL, rule.flip_limit, flip_log)
                .map_err(|limit| FieldsError::RicciFlipLimit { limit })?;
        }
        match trial_energy(flow, at, delta, t, &ut) {
            Err(b) => last_bad = Some(b),
            Ok((e, en, slack)) => {
                if en <= at.energy + rule.armijo * t * gd + slack {
                    return Ok(Ok(Accepted {
                        eval: e,
                        energy: en,
                        u: ut,
                        step: t,
                        blocked: last_bad,
                    }));
                }
            }
        }
        t *= 0.5;
    }
}

/// The evaluation, energy and rounding slack at the trial point `ut = u + tδ`, or the first
/// face that breaks a triangle inequality on the way.
fn trial_energy(
    flow: &Flow,
    at: &Point<'_>,
    delta: &[f64],
    t: f64,
    ut: &[f64],
) -> Result<(Eval, f64, f64), (usize, [f64; 3])> {
    if flow.scheme == Scheme::Yamabe {
        let e = flow.eval(ut)?;
        let slack = 1e-13 * (e.energy_scale + at.eval.energy_scale);
        let en = e.energy;
        return Ok((e, en, slack));
    }
    // ∫₀ᵗ ∇E(u + sδ)·δ ds by Gauss–Legendre
    let mut integral = 0.0;
    for &(s, w) in &GAUSS8 {
        let us: Vec<f64> = at.u.iter().zip(delta).map(|(a, d)| a + s * t * d).collect();
        let es = flow.eval(&us)?;
        let gs = flow.gradient(&es);
        integral += w * t * gs.iter().zip(delta).map(|(a, b)| a * b).sum::<f64>();
    }
    let e = flow.eval(ut)?;
    let slack = 1e-13 * (at.energy.abs() + integral.abs());
    Ok((e, at.energy + integral, slack))
}
