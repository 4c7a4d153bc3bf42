//! Generators of the integral homology Hₖ(C; Z) in every degree, as integer chains, from the
//! Smith normal form of the boundary operators with its transformations.
//!
//! **Method.** For each degree k, with B = ∂ₖ₊₁ (nₖ × nₖ₊₁) and A = ∂ₖ (nₖ₋₁ × nₖ):
//!
//! 1. *The cokernel Q = Cₖ / im B.* Sparse elimination of B on ±1 pivots by column operations
//!    (as in [`homology`](crate::homology)) pairs each pivot column with a pivot row r. Every
//!    other column of B·V is then zero in row r, so row operations clearing the pivot columns
//!    change nothing else, and Q ≅ Z^R / M with R the non-pivot rows (k-cells) and M the
//!    block of B·V left without unit pivots, embedded as chains by inclusion: a k-chain on
//!    non-pivot cells represents its own class. The small dense block M is brought to Smith
//!    form P·M·W = D with P⁻¹ tracked, so Q is the direct sum of Z·e_r (non-pivot cells no
//!    column of M meets), Z/dᵢ·(P⁻¹eᵢ) for the invariant factors dᵢ > 1, and Z·(P⁻¹eᵢ) for
//!    the rows of M beyond its rank. A torsion generator γ = P⁻¹eᵢ comes with a witness
//!    σ = ±V·W·eᵢ, ∂σ = dᵢ·γ, and is a cycle (Cₖ₋₁ is free, so dᵢ·∂γ = ∂∂σ = 0 forces ∂γ = 0).
//! 2. *The kernel of ∂ on the free part.* Hₖ = ker(∂ₖ: Q → Cₖ₋₁) is the torsion of Q plus the
//!    kernel of the integer matrix N whose columns are ∂ₖ of the free generators g₁, …, g_f of
//!    Q. N is eliminated the same way (column operations recorded as a list, N·V' = [unit
//!    pivots | block without unit pivots | 0]); a ℤ-basis of ker N is V' applied to the zero
//!    columns and to the kernel of the dense block (its Smith form with W' tracked). V' is
//!    never stored: V'·w is the product of the recorded elementary operations applied to w in
//!    reverse order, for all kernel vectors at once with sparse rows. The free generator of
//!    Hₖ is Σⱼ (V'w)ⱼ·gⱼ.
//!
//! The generators of degree k are the bₖ free ones (one per Z summand) followed by one per
//! torsion coefficient, in divisibility order, each with its order; together they map onto
//! Hₖ(C; Z) ≅ Z^{bₖ} ⊕ Z/t₁ ⊕ … ⊕ Z/tₘ as a direct sum decomposition (the classes are a
//! basis in the sense of that decomposition).
//!
//! **Cost.** Per degree: the two sparse eliminations, as in [`homology`](crate::homology)
//! (near-linear on manifold meshes), plus one pass over the recorded operations for the
//! kernel vectors, O(#operations + Σ support of the intermediate vectors); the dense stages
//! are O(m·n·min(m, n)) on the blocks without unit pivots (empty or tiny on meshes). The
//! dense stages run in checked `i64` and fall back to big integers on overflow; the sparse
//! stages and the output chains are `i64`, [`TopologyError::Overflow`] if they overflow.
//!
//! References: X. Gu, "Differential Geometry for Mesh Generation II: Cross Field Construction"
//! (lecture notes, 2024; "Simplicial Homology and Cohomology Group"), and the
//! classical Smith normal form computation of homology with transformation matrices
//! (Munkres, *Elements of Algebraic Topology*, §11).

use crate::chain_complex::{ChainComplex, Chains};
use crate::snf::{ColOp, Column, Elimination, dense_snf_tracked, eliminate, normalise, sub_scaled};
use crate::{Homology, TopologyError};
use stokes_complex::CellComplex;

/// A sparse integer chain: (cell, coefficient) pairs, increasing cell index, no zero
/// coefficient. Cells are numbered as the complex numbers them (`CellComplex::boundary`).
pub type SparseChain = Vec<(usize, i64)>;

/// One generator of Hₖ(C; Z): a k-cycle and the order of its class.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct HomologyGenerator {
    /// The order of the class: 0 for a free generator (a Z summand, infinite order), t > 1
    /// for a torsion generator (a Z/t summand).
    pub order: u64,
    /// The k-cycle γ (∂ₖγ = 0), as (k-cell, coefficient) pairs.
    pub chain: SparseChain,
    /// For a torsion generator, a (k+1)-chain σ with ∂ₖ₊₁σ = order·γ (empty for a free one).
    pub bounding: SparseChain,
}

/// Generators of Hₖ(C; Z) for k = 0..=dim, from [`homology_generators_all`].
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct HomologyBasis {
    /// `generators[k]`: the bₖ free generators of Hₖ, then the torsion generators in
    /// divisibility (increasing) order of their orders.
    pub generators: Vec<Vec<HomologyGenerator>>,
}

impl HomologyBasis {
    /// The homology groups these generators span: bₖ = the number of free generators of
    /// degree k, and the orders of the torsion ones (equal to [`homology`](crate::homology)).
    pub fn homology(&self) -> Homology {
        let (betti, torsion) = graded_orders(&self.generators, |g| g.order);
        Homology { betti, torsion }
    }

    /// The free generators of degree k (an empty iterator beyond the dimension).
    pub fn free(&self, k: usize) -> impl Iterator<Item = &HomologyGenerator> {
        of_degree(&self.generators, k).filter(|g| g.order == 0)
    }

    /// The torsion generators of degree k (an empty iterator beyond the dimension).
    pub fn torsion(&self, k: usize) -> impl Iterator<Item = &HomologyGenerator> {
        of_degree(&self.generators, k).filter(|g| g.order > 0)
    }
}

/// The generators of degree k of a graded list (none beyond its length).
pub(crate) fn of_degree<G>(generators: &[Vec<G>], k: usize) -> impl Iterator<Item = &G> {
    generators.get(k).into_iter().flatten()
}

/// The group a graded list of generators spans, degree by degree: the number of free ones
/// (order 0) and the orders of the torsion ones, in list order. Shared by homology and
/// cohomology bases.
pub(crate) fn graded_orders<G>(
    generators: &[Vec<G>],
    order: impl Fn(&G) -> u64,
) -> (Vec<usize>, Vec<Vec<u64>>) {
    let betti = generators
        .iter()
        .map(|g| g.iter().filter(|x| order(x) == 0).count())
        .collect();
    let torsion = generators
        .iter()
        .map(|g| g.iter().map(&order).filter(|&o| o > 0).collect())
        .collect();
    (betti, torsion)
}

/// Integer cycles generating Hₖ(C; Z) in every degree k = 0..=dim: one per free summand
/// (order 0) and one per torsion summand Z/t (order t, with a (k+1)-chain σ, ∂σ = t·γ), by
/// sparse unit-pivot elimination and Smith normal forms with transformations (method and
/// cost in the [module documentation](self)). Orientation and numbering of the cells are
/// the complex's own (docs/conventions.md); the generators are exact, no floating point.
///
/// # Errors
/// [`TopologyError::Overflow`] if a sparse elimination or an output coefficient leaves the
/// 64-bit range (the dense Smith forms fall back to big integers instead), and
/// [`TopologyError::Complex`] if the complex fails to give a boundary operator, and
/// [`TopologyError::LengthMismatch`] if a boundary operator's size disagrees with the cell
/// counts.
///
/// ```
/// use stokes_complex::generators;
/// let klein = generators::klein_bottle(8, 6).unwrap();
/// let b = stokes_topology::homology_generators_all(&klein).unwrap();
/// assert_eq!(b.homology(), stokes_topology::homology(&klein).unwrap());
/// let g = &b.generators[1];
/// assert_eq!((g.len(), g[0].order, g[1].order), (2, 0, 2)); // H₁ = Z ⊕ Z/2
/// assert!(!g[1].bounding.is_empty()); // 2γ = ∂σ
/// ```
pub fn homology_generators_all<C: CellComplex + ?Sized>(
    c: &C,
) -> Result<HomologyBasis, TopologyError> {
    Ok(HomologyBasis {
        generators: crate::reduction::generators(c)?,
    })
}

/// [`homology_generators_all`] without the reduction: the method of the
/// [module documentation](self) on the whole boundary operators. Generators of the same
/// groups (not the same chains); the reference of the tests.
///
/// # Errors
/// As [`homology_generators_all`].
pub fn homology_generators_all_unreduced<C: CellComplex + ?Sized>(
    c: &C,
) -> Result<HomologyBasis, TopologyError> {
    Ok(HomologyBasis {
        generators: generators_of(&Chains(c))?,
    })
}

/// The generators of every degree 0..=top of a chain complex of free Z-modules (the
/// homology and the cohomology of a cell complex alike).
pub(crate) fn generators_of<X: ChainComplex>(
    x: &X,
) -> Result<Vec<Vec<HomologyGenerator>>, TopologyError> {
    (0..=x.top()).map(|k| degree_generators(x, k)).collect()
}

/// The generators of degree k.
fn degree_generators<X: ChainComplex>(
    x: &X,
    k: usize,
) -> Result<Vec<HomologyGenerator>, TopologyError> {
    let nk = x.rank(k);
    if nk == 0 {
        return Ok(Vec::new());
    }
    let over_b = || x.overflow(k + 1);
    // 1. the cokernel of ∂ₖ₊₁: free generators of Q, and the torsion generators
    let mut free_q: Vec<SparseChain> = Vec::new();
    let mut torsion: Vec<HomologyGenerator> = Vec::new();
    if k < x.top() && x.rank(k + 1) > 0 {
        let cols = x.differential(k + 1)?;
        let e = eliminate::<true>(nk, cols).ok_or_else(over_b)?;
        let (row_ids, dense) = e.dense_block();
        let mut in_block = vec![false; nk];
        for &r in &row_ids {
            in_block[r as usize] = true;
        }
        free_q.extend(
            (0..nk)
                .filter(|&r| !e.pivot_row[r] && !in_block[r])
                .map(|r| vec![(r, 1)]),
        );
        if !row_ids.is_empty() {
            let s = dense_snf_tracked(&dense).ok_or_else(over_b)?;
            // row ids increase, so the chain stays sorted by cell
            let on_rows = |col: &[(u32, i64)]| -> SparseChain {
                col.iter()
                    .map(|&(i, v)| (row_ids[i as usize] as usize, v))
                    .collect()
            };
            let mut witnesses = Vec::new();
            for (i, d) in s.diag.iter().enumerate() {
                if d.unsigned_abs() > 1 {
                    // σ = sign(dᵢ)·V·(W eᵢ on the block columns): ∂σ = |dᵢ|·γ
                    let w: SparseChain = s.q[i]
                        .iter()
                        .map(|&(jj, v)| Some((e.rest[jj as usize], v.checked_mul(d.signum())?)))
                        .collect::<Option<_>>()
                        .ok_or_else(over_b)?;
                    witnesses.push(w);
                    torsion.push(HomologyGenerator {
                        order: d.unsigned_abs(),
                        chain: on_rows(&s.pinv[i]),
                        bounding: Vec::new(),
                    });
                }
            }
            let sigma = apply_ops(e.cols.len(), &e.ops, witnesses).ok_or_else(over_b)?;
            for (g, s) in torsion.iter_mut().zip(sigma) {
                g.bounding = s;
            }
            free_q.extend((s.diag.len()..row_ids.len()).map(|i| on_rows(&s.pinv[i])));
        }
    } else {
        free_q.extend((0..nk).map(|r| vec![(r, 1)]));
    }
    // 2. the kernel of ∂ₖ on the free part of Q
    let free = if k == 0 || x.rank(k - 1) == 0 {
        free_q
    } else {
        let a = x.differential(k)?;
        free_cycles(&a, x.rank(k - 1), &free_q).ok_or_else(|| x.overflow(k))?
    };
    let mut out: Vec<HomologyGenerator> = free
        .into_iter()
        .map(|chain| HomologyGenerator {
            order: 0,
            chain,
            bounding: Vec::new(),
        })
        .collect();
    out.extend(torsion);
    Ok(out)
}

/// A ℤ-basis of {Σ wⱼ gⱼ : ∂(Σ wⱼ gⱼ) = 0} as chains, for the chains `g` and the
/// differential `a` (sparse columns, `nrows` rows). `None` on `i64` overflow.
fn free_cycles(a: &[Column], nrows: usize, g: &[SparseChain]) -> Option<Vec<SparseChain>> {
    // N: column j = ∂ gⱼ
    let ncols: Vec<Column> = g
        .iter()
        .map(|chain| {
            let mut col: Column = Vec::new();
            for &(cell, x) in chain {
                for &(r, s) in &a[cell] {
                    col.push((r, x.checked_mul(s)?));
                }
            }
            normalise(col)
        })
        .collect::<Option<_>>()?;
    let e: Elimination = eliminate::<true>(nrows, ncols)?;
    // the kernel of N·V': the columns that ended empty, and the kernel of the dense block
    let mut kernel: Vec<SparseChain> = (0..e.cols.len())
        .filter(|&j| !e.pivot_col[j] && e.cols[j].is_empty())
        .map(|j| vec![(j, 1)])
        .collect();
    if !e.rest.is_empty() {
        let (_, dense) = e.dense_block();
        let s = dense_snf_tracked(&dense)?;
        for i in s.diag.len()..e.rest.len() {
            kernel.push(
                s.q[i]
                    .iter()
                    .map(|&(jj, v)| (e.rest[jj as usize], v))
                    .collect(),
            );
        }
    }
    let coeffs = apply_ops(e.cols.len(), &e.ops, kernel)?;
    coeffs
        .into_iter()
        .map(|w| {
            let mut chain: Vec<(usize, i64)> = Vec::new();
            for (j, x) in w {
                for &(cell, y) in &g[j] {
                    chain.push((cell, x.checked_mul(y)?));
                }
            }
            normalise(chain)
        })
        .collect::<Option<_>>()
}

/// V·w for each w in `ws`, with V = E₁·E₂·…·E_T the product of the recorded column
/// operations Eₜ = I − f·e_c·e_jᵀ: the operations are applied to the vectors in reverse
/// order, y_c −= f·y_j. All vectors at once, each index holding a sparse row (vector id,
/// value), so the cost is O(T + the supports met). `None` on `i64` overflow.
fn apply_ops(n: usize, ops: &[ColOp], ws: Vec<SparseChain>) -> Option<Vec<SparseChain>> {
    let nv = ws.len();
    if nv == 0 {
        return Some(Vec::new());
    }
    let mut y: Vec<Vec<(u32, i64)>> = vec![Vec::new(); n];
    for (id, w) in ws.iter().enumerate() {
        for &(j, x) in w {
            y[j].push((id as u32, x));
        }
    }
    for op in ops.iter().rev() {
        let (j, c) = (op.j as usize, op.c as usize);
        if y[j].is_empty() {
            continue;
        }
        let yj = std::mem::take(&mut y[j]);
        let merged = sub_scaled(&y[c], &yj, op.f, |_| {})?;
        y[c] = merged;
        y[j] = yj;
    }
    let mut out: Vec<SparseChain> = vec![Vec::new(); nv];
    for (j, row) in y.iter().enumerate() {
        for &(id, x) in row {
            out[id as usize].push((j, x));
        }
    }
    Some(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reverse_application_matches_the_product() {
        // V = E₁E₂ with E₁: col 1 −= 2·col 0, E₂: col 2 −= 3·col 1
        let ops = [ColOp { j: 1, c: 0, f: 2 }, ColOp { j: 2, c: 1, f: 3 }];
        // V·e₂ = E₁(e₂ − 3e₁) = e₂ − 3(e₁ − 2e₀) = 6e₀ − 3e₁ + e₂
        let v = apply_ops(3, &ops, vec![vec![(2, 1)]]).unwrap();
        assert_eq!(v, vec![vec![(0, 6), (1, -3), (2, 1)]]);
    }
}
