//! Coreductions (Mrozek & Batko, "Coreduction homology algorithm", Discrete Comput. Geom.
//! 41, 2009): a cell a whose boundary in S is a single face b, ∂_S a = ε·b with ε = ±1, is
//! removed together with b. The restricted boundary of S ∖ {a, b} is again a chain complex
//! with the same integral homology; the chain map back, S ∖ {a, b} → S, is
//! x ↦ x − ε⟨∂x, b⟩·a on chains of the degree of a and the identity elsewhere
//! ([`lift`](super::lift) applies it).
//!
//! A coreduction needs a start: when no cell has a single face left, one present vertex v
//! is removed as a critical cell (a Z summand of H₀). With the augmentation ε(Σ xᵥ v) = Σ xᵥ
//! vanishing on the boundary of every edge, [v] has infinite order in H₀(S) and splits off
//! (Hatcher, *Algebraic Topology*, 2002, §2.1, the exact sequence of the pair): H₀(S) =
//! Z·[v] ⊕ H₀(S/v) and Hₖ(S/v) = Hₖ(S) for k ≥ 1, where S/v is S ∖ {v} with the restricted
//! boundary.

use super::scomplex::{Cell, SComplex};

/// One coreduction (a, b): the cell a of degree `degree`, its only face b in S, and the sign
/// ε = ⟨∂a, b⟩.
#[derive(Clone, Copy, Debug)]
pub(super) struct Coreduction {
    /// The cell a.
    pub a: u32,
    /// Its face b.
    pub b: u32,
    /// ⟨∂a, b⟩ = ±1.
    pub sign: i8,
}

/// Runs every coreduction the queue offers (and those they make possible), appending them to
/// `log[degree of a]` when `RECORD`. Returns the number of pairs removed.
pub(super) fn coreduce<const RECORD: bool>(
    s: &mut SComplex<'_>,
    log: &mut [Vec<Coreduction>],
) -> usize {
    let mut pairs = 0;
    while let Some(a) = s.coreducible.pop_front() {
        if !s.is_present(a) || s.num_faces(a) != 1 {
            continue;
        }
        let Some((b, sign)) = s.only_face(a) else {
            continue;
        };
        let (k, ai) = a;
        s.remove(&[a, (k - 1, b)]);
        if RECORD {
            log[k].push(Coreduction { a: ai, b, sign });
        }
        pairs += 1;
    }
    pairs
}

/// Removes the first present vertex at or after `*next` as a critical cell and returns it
/// (advancing `*next`); `None` when no vertex is left.
pub(super) fn remove_critical_vertex(s: &mut SComplex<'_>, next: &mut u32) -> Option<u32> {
    let n = s.num_cells(0) as u32;
    while *next < n {
        let v: Cell = (0, *next);
        *next += 1;
        if s.is_present(v) {
            s.remove(&[v]);
            return Some(v.1);
        }
    }
    None
}
