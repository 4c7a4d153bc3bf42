//! Integer cohomology Hᵏ(C; Z) of any cell complex, with integer cocycle generators, and
//! the Betti numbers of cohomology over Z/p.
//!
//! **Conventions.** A k-cochain is an integer function on the k-cells, stored as one value
//! per cell in the complex's own numbering and orientation (`CellComplex::boundary`); the
//! pairing with a k-chain c = Σ cᵢσᵢ is ⟨z, c⟩ = Σ z(σᵢ)·cᵢ. The coboundary is the
//! transpose of the boundary, δₖ = ∂ₖ₊₁ᵀ : Cᵏ → Cᵏ⁺¹, so ⟨δz, c⟩ = ⟨z, ∂c⟩ (no sign), and
//! Hᵏ(C; Z) = ker δₖ / im δₖ₋₁ (Hatcher, *Algebraic Topology*, 2002, §3.1).
//!
//! **Method.** The cochain complex is a chain complex of free Z-modules in its own right
//! (degree j = the (n − j)-cochains, differential δₙ₋ⱼ), and its homology is computed by the
//! same code as [`homology`](crate::homology) and
//! [`homology_generators_all`](crate::homology_generators_all): sparse unit-pivot elimination
//! and Smith normal forms with transformations, here of the coboundary matrices δₖ. So
//! Hᵏ ≅ Z^{bᵏ} ⊕ Z/t₁ ⊕ … with bᵏ = nₖ − rank δₖ − rank δₖ₋₁ and tᵢ the invariant factors
//! of δₖ₋₁ greater than 1. As the universal coefficient theorem says
//! (Hᵏ ≅ Hom(Hₖ, Z) ⊕ Ext(Hₖ₋₁, Z), Hatcher Theorem 3.2), bᵏ = bₖ and the torsion of Hᵏ is
//! that of Hₖ₋₁ — it moves up one degree: RP² has H⁰ = Z, H¹ = 0, H² = Z/2; the Klein
//! bottle H⁰ = Z, H¹ = Z, H² = Z/2. Over a field F_p, dim Hᵏ(C; F_p) = nₖ − rank_p δₖ −
//! rank_p δₖ₋₁ with rank_p of an integer matrix = its rank minus the number of its invariant
//! factors divisible by p (reduce the Smith form mod p: the unimodular transformations stay
//! invertible).
//!
//! X. Gu's lecture notes *Differential Geometry for Mesh Generation II: Cross Field
//! Construction* (2024) use these simplicial cohomology groups on meshes.

use crate::chain_complex::{ChainComplex, Cochains};
use crate::chains::{SparseChain, generators_of, graded_orders, of_degree};
use crate::{TopologyError, differential_forms, homology_of};
use stokes_complex::CellComplex;

/// The integral cohomology groups Hᵏ(C; Z) ≅ Z^{bᵏ} ⊕ Z/t₁ ⊕ … ⊕ Z/tₘ, k = 0..=dim.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Cohomology {
    /// bᵏ = nₖ − rank δₖ − rank δₖ₋₁, indexed by degree (equal to the homology Betti numbers).
    pub betti: Vec<usize>,
    /// The torsion coefficients of Hᵏ: the invariant factors > 1 of δₖ₋₁ over Z, in
    /// increasing (divisibility) order (those of Hₖ₋₁; empty in degree 0).
    pub torsion: Vec<Vec<u64>>,
}

/// One generator of Hᵏ(C; Z): a k-cocycle and the order of its class.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct CohomologyGenerator {
    /// 0 for a free generator (a Z summand), t > 1 for a torsion generator (a Z/t summand).
    pub order: u64,
    /// The k-cocycle z (δₖz = 0): its non-zero values as (k-cell, value) pairs, increasing
    /// cell.
    pub cocycle: SparseChain,
    /// For a torsion generator, a (k−1)-cochain σ with δₖ₋₁σ = order·z (empty for a free one).
    pub primitive: SparseChain,
}

/// Generators of Hᵏ(C; Z) for k = 0..=dim, from [`cohomology_generators`].
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct CohomologyBasis {
    /// `generators[k]`: the bᵏ free generators, then the torsion ones in divisibility order.
    pub generators: Vec<Vec<CohomologyGenerator>>,
}

impl CohomologyBasis {
    /// The groups these generators span (equal to [`cohomology`]).
    pub fn cohomology(&self) -> Cohomology {
        let (betti, torsion) = graded_orders(&self.generators, |g| g.order);
        Cohomology { betti, torsion }
    }

    /// The free generators of degree k (none beyond the dimension).
    pub fn free(&self, k: usize) -> impl Iterator<Item = &CohomologyGenerator> {
        of_degree(&self.generators, k).filter(|g| g.order == 0)
    }

    /// The torsion generators of degree k (none beyond the dimension).
    pub fn torsion(&self, k: usize) -> impl Iterator<Item = &CohomologyGenerator> {
        of_degree(&self.generators, k).filter(|g| g.order > 0)
    }
}

/// The integral cohomology Hᵏ(C; Z) of `c` in every degree 0..=dim, from the Smith normal
/// forms of the coboundaries δₖ = ∂ₖ₊₁ᵀ (method in the [module documentation](self)).
///
/// # Errors
/// [`TopologyError::CoboundaryOverflow`] if the sparse elimination of a δₖ overflows `i64`
/// (the dense stage falls back to big integers), [`TopologyError::Complex`] if the complex
/// fails to give a boundary operator, [`TopologyError::LengthMismatch`] if one disagrees
/// with the cell counts.
///
/// ```
/// use stokes_complex::generators;
/// let rp2 = generators::projective_plane(1).unwrap();
/// let h = stokes_topology::cohomology(&rp2).unwrap();
/// assert_eq!(h.betti, vec![1, 0, 0]);
/// assert_eq!(h.torsion, vec![vec![], vec![], vec![2]]); // H² = Z/2, H₁ = Z/2
/// ```
pub fn cohomology<C: CellComplex + ?Sized>(c: &C) -> Result<Cohomology, TopologyError> {
    let h = homology_of(&Cochains(c))?;
    Ok(Cohomology {
        betti: h.betti.into_iter().rev().collect(),
        torsion: h.torsion.into_iter().rev().collect(),
    })
}

/// Integer cocycles generating Hᵏ(C; Z) in every degree: one per free summand (order 0)
/// and one per torsion summand Z/t (order t, with a (k−1)-cochain σ, δσ = t·z). The free
/// cocycles pair with the free homology generators of
/// [`homology_generators_all`](crate::homology_generators_all) by a unimodular matrix (they
/// are a basis of Hom(Hₖ, Z)); the torsion cocycles pair to zero with every cycle.
///
/// # Errors
/// As [`cohomology`]; also [`TopologyError::CoboundaryOverflow`] if an output value leaves
/// `i64`.
///
/// ```
/// use stokes_complex::generators;
/// let klein = generators::klein_bottle(8, 6).unwrap();
/// let b = stokes_topology::cohomology_generators(&klein).unwrap();
/// assert_eq!(b.cohomology(), stokes_topology::cohomology(&klein).unwrap());
/// let h2 = &b.generators[2];
/// assert_eq!((h2.len(), h2[0].order), (1, 2)); // H² = Z/2
/// assert!(!h2[0].primitive.is_empty());        // 2z = δσ
/// ```
pub fn cohomology_generators<C: CellComplex + ?Sized>(
    c: &C,
) -> Result<CohomologyBasis, TopologyError> {
    let generators = generators_of(&Cochains(c))?
        .into_iter()
        .rev()
        .map(|gens| {
            gens.into_iter()
                .map(|g| CohomologyGenerator {
                    order: g.order,
                    cocycle: g.chain,
                    primitive: g.bounding,
                })
                .collect()
        })
        .collect();
    Ok(CohomologyBasis { generators })
}

/// The Betti numbers of cohomology over the field Z/p, dim Hᵏ(C; Z/p) for k = 0..=dim, for
/// a prime p: nₖ − rank_p δₖ − rank_p δₖ₋₁, the ranks mod p read off the integer Smith forms
/// of the coboundaries. By the universal coefficient theorem this is bᵏ + (the number of
/// torsion coefficients of Hᵏ divisible by p) + (those of Hᵏ⁺¹): RP² gives 1, 1, 1 for
/// p = 2 and 1, 0, 0 for odd p. These are the numbers persistence libraries report over Z/p
/// (homology and cohomology over a field have equal dimensions).
///
/// # Errors
/// [`TopologyError::NotPrime`] unless p is prime; otherwise as [`cohomology`].
///
/// ```
/// use stokes_complex::generators;
/// let rp2 = generators::projective_plane(1).unwrap();
/// assert_eq!(stokes_topology::cohomology_mod_p(&rp2, 2).unwrap(), vec![1, 1, 1]);
/// assert_eq!(stokes_topology::cohomology_mod_p(&rp2, 3).unwrap(), vec![1, 0, 0]);
/// ```
pub fn cohomology_mod_p<C: CellComplex + ?Sized>(
    c: &C,
    p: u64,
) -> Result<Vec<usize>, TopologyError> {
    if !is_prime(p) {
        return Err(TopologyError::NotPrime { p });
    }
    let x = Cochains(c);
    let forms = differential_forms(&x)?;
    let rank_p: Vec<usize> = forms
        .iter()
        .map(|f| f.rank - f.torsion.iter().filter(|&&t| t % p == 0).count())
        .collect();
    let n = c.dim();
    // degree j of the regraded complex is Hⁿ⁻ʲ
    Ok((0..=n)
        .rev()
        .map(|j| x.rank(j) - rank_p[j] - rank_p[j + 1])
        .collect())
}

/// a·b mod m without overflow.
fn mul_mod(a: u64, b: u64, m: u64) -> u64 {
    (a as u128 * b as u128 % m as u128) as u64
}

/// Deterministic Miller–Rabin for 64-bit integers (the first twelve primes as bases suffice
/// below 3.3·10²⁴).
pub(crate) fn is_prime(n: u64) -> bool {
    const BASES: [u64; 12] = [2, 3, 5, 7, 11, 13, 17, 19, 23, 29, 31, 37];
    if n < 2 {
        return false;
    }
    for &b in &BASES {
        if n % b == 0 {
            return n == b;
        }
    }
    let (mut d, mut s) = (n - 1, 0);
    while d % 2 == 0 {
        d /= 2;
        s += 1;
    }
    'bases: for &a in &BASES {
        let mut x = 1u64;
        let (mut base, mut e) = (a % n, d);
        while e > 0 {
            if e & 1 == 1 {
                x = mul_mod(x, base, n);
            }
            base = mul_mod(base, base, n);
            e >>= 1;
        }
        if x == 1 || x == n - 1 {
            continue;
        }
        for _ in 1..s {
            x = mul_mod(x, x, n);
            if x == n - 1 {
                continue 'bases;
            }
        }
        return false;
    }
    true
}

#[cfg(test)]
mod tests {
    use super::is_prime;

    #[test]
    fn primes_by_trial_division() {
        let trial = |n: u64| n >= 2 && (2..).take_while(|d| d * d <= n).all(|d| n % d != 0);
        for n in 0..5000 {
            assert_eq!(is_prime(n), trial(n), "{n}");
        }
        // a Carmichael number, a strong pseudoprime to base 2, and 2⁶¹ − 1
        assert!(!is_prime(561) && !is_prime(2047));
        assert!(is_prime(2_305_843_009_213_693_951));
        assert!(!is_prime(2_305_843_009_213_693_951 * 3));
        assert!(is_prime(u64::MAX - 58)); // the largest 64-bit prime
    }
}
