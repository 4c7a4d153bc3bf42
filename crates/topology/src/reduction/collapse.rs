//! Elementary collapses (the free-face reductions of Whitehead's simple homotopy theory, and
//! of the acyclic-subspace reduction of CHomP and CAPD::RedHom): a cell b with a single
//! coface a in S is removed together with a. The restricted boundary of S ∖ {a, b} is a
//! chain complex with the same integral homology: no other cell of the degree of a meets b,
//! so the reduction formula ∂'x = ∂x − ⟨∂x, b⟩⟨∂a, b⟩·∂a changes nothing, and a has no
//! coface left (the b-coefficient of ∂∂y = ⟨∂y, a⟩⟨∂a, b⟩ must vanish). The chain map back
//! is the inclusion: a cycle of the reduced S-complex is a cycle of S as it stands.

use super::scomplex::SComplex;

/// Runs every collapse the queue offers (and those they make possible). Returns the number
/// of pairs removed.
pub(super) fn collapse(s: &mut SComplex<'_>) -> usize {
    let mut pairs = 0;
    while let Some(b) = s.collapsible.pop() {
        if !s.is_present(b) || s.num_cofaces(b) != 1 {
            continue;
        }
        let Some(a) = s.only_coface(b) else {
            continue;
        };
        s.remove(&[b, (b.0 + 1, a)]);
        pairs += 1;
    }
    pairs
}
