//! Chains of the reduced S-complex mapped back to chains of the complex.
//!
//! Collapses and critical vertices need nothing (their chain maps are inclusions on the
//! degrees that carry generators, see [`collapse`](super::collapse) and
//! [`coreduction`](super::coreduction)). A coreduction (a, b) of S_{t−1} into
//! S_t = S_{t−1} ∖ {a, b}, with ε = ⟨∂a, b⟩, has the chain map gₜ(x) = x − ε⟨∂x, b⟩·a on
//! chains of the degree of a: gₜ is a chain homotopy equivalence, and ∂gₜ(x) has no b term.
//! The composite g₁ ∘ … ∘ g_T is applied by running through the coreductions of that degree
//! backwards while keeping y = ∂x up to date in the complex's own boundary (the coefficient
//! ⟨∂x, b⟩ is the same in S_{t−1} and in the complex, since x and b lie in S_{t−1}). So a
//! cycle, or a chain σ with ∂σ = t·γ, of the reduced complex becomes one of the complex:
//! chain maps commute with ∂ and carry homology isomorphically.

use super::coreduction::Coreduction;
use crate::chains::SparseChain;
use crate::snf::normalise;
use stokes_complex::Incidence;

/// g₁ ∘ … ∘ g_T applied to a chain of degree d, with `boundary` = ∂_d of the complex and
/// `log` the coreductions whose cell a has degree d, in the order performed. `y` is a
/// scratch vector of zeros, one per (d−1)-cell, left zero. `None` on `i64` overflow.
pub(super) fn lift(
    boundary: &Incidence,
    log: &[Coreduction],
    chain: SparseChain,
    y: &mut [i64],
) -> Option<SparseChain> {
    if log.is_empty() {
        return Some(chain);
    }
    let mut touched: Vec<usize> = Vec::new();
    let mut add = |y: &mut [i64], cell: usize, x: i64| -> Option<()> {
        for (r, s) in boundary.column(cell) {
            y[r] = y[r].checked_add(x.checked_mul(s as i64)?)?;
            touched.push(r);
        }
        Some(())
    };
    let mut x = chain;
    let mut ok = x.iter().try_for_each(|&(cell, v)| add(y, cell, v));
    if ok.is_some() {
        let mut added = Vec::new();
        for p in log.iter().rev() {
            let alpha = y[p.b as usize];
            if alpha == 0 {
                continue;
            }
            // x −= ε·α·a, so the b coefficient of ∂x becomes α − ε²α = 0
            let Some(beta) = alpha.checked_mul(-(p.sign as i64)) else {
                ok = None;
                break;
            };
            added.push((p.a as usize, beta));
            if add(y, p.a as usize, beta).is_none() {
                ok = None;
                break;
            }
        }
        x.extend(added);
    }
    for r in touched {
        y[r] = 0;
    }
    ok?;
    normalise(x)
}
