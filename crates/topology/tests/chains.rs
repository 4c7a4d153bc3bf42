//! Homology generators in every degree (`homology_generators_all`) on the classical spaces,
//! checked against independent computations in this file: ∂γ = 0 from the incidence, the
//! counts against `homology`, independence modulo boundaries by exact elimination modulo
//! primes, torsion orders t·γ = ∂σ and γ not a boundary; and the big-integer fallback of the
//! dense Smith normal form against determinantal divisors.

use num_bigint::BigUint;
use proptest::prelude::*;
use std::collections::BTreeSet;
use stokes_complex::{
    Adjacency, CellComplex, CubicalComplex, DigitalSurface, SimplicialComplex, generators,
};
use stokes_topology::{
    HomologyBasis, dense_invariant_factors_bigint, dense_invariant_factors_i64, homology,
    homology_generators_all, smith_form,
};

/// ∂ₖ of a sparse k-chain, densely, from the complex's incidence (i128: no overflow here).
fn boundary_of<C: CellComplex + ?Sized>(c: &C, k: usize, chain: &[(usize, i64)]) -> Vec<i128> {
    if k == 0 {
        return Vec::new();
    }
    let b = c.boundary(k).unwrap();
    let mut out = vec![0i128; b.nrows()];
    for &(cell, x) in chain {
        assert!(cell < b.ncols(), "cell {cell} out of range");
        for (r, s) in b.column(cell) {
            out[r] += x as i128 * s as i128;
        }
    }
    out
}

/// The rank modulo the prime `p` of the matrix with the given dense columns (entries i128),
/// by Gaussian elimination.
fn rank_mod(p: u64, cols: &[Vec<i128>]) -> usize {
    let pm = p as i128;
    let mut basis: Vec<(usize, Vec<u64>)> = Vec::new(); // (pivot index, normalised column)
    let inv = |a: u64| -> u64 {
        // a^(p−2) mod p
        let (mut r, mut b, mut e) = (1u128, a as u128, p - 2);
        while e > 0 {
            if e & 1 == 1 {
                r = r * b % p as u128;
            }
            b = b * b % p as u128;
            e >>= 1;
        }
        r as u64
    };
    for c in cols {
        let mut v: Vec<u64> = c.iter().map(|&x| x.rem_euclid(pm) as u64).collect();
        for (piv, b) in &basis {
            let f = v[*piv];
            if f != 0 {
                for (x, y) in v.iter_mut().zip(b) {
                    *x = ((*x as u128 + (p as u128 - f as u128) * *y as u128) % p as u128) as u64;
                }
            }
        }
        if let Some(piv) = v.iter().position(|&x| x != 0) {
            let s = inv(v[piv]);
            for x in v.iter_mut() {
                *x = (*x as u128 * s as u128 % p as u128) as u64;
            }
            basis.push((piv, v));
        }
    }
    basis.len()
}

/// A sparse chain as a dense column of length n.
fn dense(n: usize, chain: &[(usize, i64)], scale: i64) -> Vec<i128> {
    let mut v = vec![0i128; n];
    for &(i, x) in chain {
        v[i] += x as i128 * scale as i128;
    }
    v
}

/// The columns of ∂ₖ₊₁ as dense vectors (none beyond the dimension).
fn boundary_columns<C: CellComplex + ?Sized>(c: &C, k: usize) -> Vec<Vec<i128>> {
    if k >= c.dim() {
        return Vec::new();
    }
    (0..c.num_cells(k + 1))
        .map(|j| boundary_of(c, k + 1, &[(j, 1)]))
        .collect()
}

const BIG_PRIME: u64 = 2_305_843_009_213_693_951; // 2⁶¹ − 1

/// Every check of the generators of `c`; returns them.
fn check<C: CellComplex + ?Sized>(c: &C) -> HomologyBasis {
    let basis = homology_generators_all(c).unwrap();
    let h = homology(c).unwrap();
    assert_eq!(basis.generators.len(), c.dim() + 1);
    assert_eq!(basis.homology(), h, "generators disagree with homology()");
    for k in 0..=c.dim() {
        let gens = &basis.generators[k];
        assert_eq!(
            gens.len(),
            h.betti[k] + h.torsion[k].len(),
            "count in degree {k}"
        );
        let nk = c.num_cells(k);
        for (i, g) in gens.iter().enumerate() {
            // a cycle, exactly
            assert!(
                boundary_of(c, k, &g.chain).iter().all(|&x| x == 0),
                "generator {i} of degree {k} is not a cycle"
            );
            assert!(g.chain.windows(2).all(|w| w[0].0 < w[1].0));
            assert!(g.chain.iter().all(|e| e.1 != 0 && e.0 < nk));
            if g.order > 0 {
                // t·γ = ∂σ for the integral σ returned
                let t = g.order as i64;
                let ds = boundary_of(c, k + 1, &g.bounding);
                assert_eq!(ds, dense(nk, &g.chain, t), "t·γ ≠ ∂σ in degree {k}");
            } else {
                assert!(g.bounding.is_empty());
            }
        }
        // free generators are independent modulo boundaries over Q (mod a large prime), and
        // over Z/p together with the torsion generators of order divisible by p
        let bcols = boundary_columns(c, k);
        for p in [BIG_PRIME, 2, 3] {
            let rb = rank_mod(p, &bcols);
            let mut all = bcols.clone();
            let mut expected = 0;
            for g in gens {
                if g.order == 0 || g.order % p == 0 {
                    all.push(dense(nk, &g.chain, 1));
                    expected += 1;
                }
            }
            assert_eq!(
                rank_mod(p, &all),
                rb + expected,
                "generators of degree {k} dependent modulo boundaries mod {p}"
            );
        }
        // a torsion generator of prime order t is not a boundary: not even mod t
        for g in gens.iter().filter(|g| g.order > 0) {
            let t = g.order;
            assert!((2..t).all(|d| t % d != 0), "test assumes prime orders");
            let rb = rank_mod(t, &bcols);
            let mut all = bcols.clone();
            all.push(dense(nk, &g.chain, 1));
            assert_eq!(rank_mod(t, &all), rb + 1, "torsion generator is a boundary");
        }
    }
    basis
}

#[test]
fn sphere_and_the_fundamental_class() {
    let s = generators::icosphere(1).unwrap();
    let b = check(&s);
    assert_eq!(b.homology().betti, vec![1, 0, 1]);
    // H₂ is generated by the fundamental class: every face with coefficient ±1
    let g = &b.generators[2][0].chain;
    assert_eq!(g.len(), s.num_cells(2));
    assert!(g.iter().all(|e| e.1.abs() == 1));
    check(&generators::sphere_tetrahedron());
}

#[test]
fn torus_and_genus_two() {
    let t = generators::torus(1.0, 0.4, 16, 8).unwrap();
    let b = check(&t);
    assert_eq!(b.homology().betti, vec![1, 2, 1]);
    let g = generators::genus_surface(2, 1).unwrap();
    let b = check(&g);
    assert_eq!(b.homology().betti, vec![1, 4, 1]);
}

#[test]
fn klein_bottle_torsion() {
    let k = generators::klein_bottle(8, 6).unwrap();
    let b = check(&k);
    let h1 = &b.generators[1];
    assert_eq!(h1.iter().map(|g| g.order).collect::<Vec<_>>(), vec![0, 2]);
    assert!(b.generators[2].is_empty());
}

#[test]
fn projective_plane_torsion() {
    for sub in 0..2 {
        let p = generators::projective_plane(sub).unwrap();
        let b = check(&p);
        let h1 = &b.generators[1];
        assert_eq!(h1.len(), 1);
        assert_eq!(h1[0].order, 2);
    }
}

#[test]
fn mobius_annulus_and_cubical_grid() {
    check(&generators::mobius_strip(12, 2).unwrap());
    let a = check(&generators::annulus(0.5, 1.0, 2, 12).unwrap());
    assert_eq!(a.homology().betti, vec![1, 1, 0]);
    check(&CubicalComplex::grid(&[4, 3], 1.0).unwrap());
}

#[test]
fn solid_cube_of_tetrahedra() {
    let c = generators::cube_tetrahedra(2, 1.0).unwrap();
    let b = check(&c);
    assert_eq!(b.homology().betti, vec![1, 0, 0, 0]);
}

#[test]
fn voxel_torus_and_its_digital_surface() {
    let v = generators::voxel_torus(10, 0.6, 0.3).unwrap();
    let solid = v.to_cubical(1.0).unwrap();
    let b = check(&solid);
    assert_eq!(b.homology().betti, vec![1, 1, 0, 0]);
    let s = DigitalSurface::new(&v, 1.0, Adjacency::Object6).unwrap();
    let b = check(&s);
    assert_eq!(b.homology().betti, vec![1, 2, 1]);
}

#[test]
fn several_components() {
    let c =
        SimplicialComplex::new(7, [vec![0u32, 1], vec![1, 2], vec![2, 0], vec![3, 4, 5]]).unwrap();
    let b = check(&c);
    assert_eq!(b.homology().betti, vec![3, 1, 0]);
    // one vertex per component in degree 0
    let h0: Vec<&Vec<(usize, i64)>> = b.generators[0].iter().map(|g| &g.chain).collect();
    assert!(h0.iter().all(|g| g.len() == 1));
    // a torus and a Klein bottle side by side: H₁ = Z³ ⊕ Z/2
    let t = generators::torus(1.0, 0.4, 8, 6).unwrap();
    let k = generators::klein_bottle(8, 6).unwrap();
    let nt = t.num_cells(0) as u32;
    let faces: Vec<Vec<u32>> = (0..t.num_cells(2))
        .map(|f| t.cell_vertices(2, f))
        .chain((0..k.num_cells(2)).map(|f| k.cell_vertices(2, f).iter().map(|v| v + nt).collect()))
        .collect();
    let both = SimplicialComplex::new(t.num_cells(0) + k.num_cells(0), &faces).unwrap();
    let b = check(&both);
    let h = b.homology();
    assert_eq!(h.betti, vec![2, 3, 1]);
    assert_eq!(h.torsion[1], vec![2]);
}

/// A Moore space M(Z/t, 1): a triangulated disk whose boundary circle of 3t edges is wound
/// t times around a triangle (outer vertex i ↦ i mod 3); H₁ = Z/t, H₂ = 0.
fn moore_space(t: u32) -> SimplicialComplex {
    let n = 3 * t; // ring length
    let centre = 3;
    let r = |i: u32| 4 + i % n;
    let b = |i: u32| i % 3;
    let mut faces = Vec::new();
    for i in 0..n {
        faces.push([centre, r(i), r(i + 1)]);
        faces.push([r(i), r(i + 1), b(i)]);
        faces.push([r(i + 1), b(i), b(i + 1)]);
    }
    SimplicialComplex::new(4 + n as usize, &faces).unwrap()
}

#[test]
fn moore_spaces_of_odd_torsion() {
    for t in [3u32, 5] {
        let b = check(&moore_space(t));
        let h = b.homology();
        assert_eq!(h.betti, vec![1, 0, 0]);
        assert_eq!(h.torsion, vec![vec![], vec![t as u64], vec![]]);
    }
}

/// A random simplicial complex of dimension ≤ 2 on `n` vertices: its maximal simplices.
fn random_complex() -> impl Strategy<Value = (usize, Vec<Vec<u32>>)> {
    (3usize..8)
        .prop_flat_map(|n| {
            let simplex = proptest::collection::btree_set(0..n as u32, 1..=3);
            (Just(n), proptest::collection::vec(simplex, 1..12))
        })
        .prop_map(|(n, sets)| {
            let uniq: BTreeSet<Vec<u32>> =
                sets.into_iter().map(|s| s.into_iter().collect()).collect();
            (n, uniq.into_iter().collect())
        })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]

    /// Random complexes: every check above holds.
    #[test]
    fn random_complexes((n, simplices) in random_complex()) {
        let c = SimplicialComplex::new(n, &simplices).unwrap();
        check(&c);
    }
}

// ---------------------------------------------------------------------------------------
// The big-integer fallback of the dense Smith normal form

/// The invariant factors from the determinantal divisors dₖ = gcd of the k × k minors
/// (sₖ = dₖ / dₖ₋₁), for a 3 × 3 matrix, in i128.
fn invariant_factors_3x3(a: &[Vec<i64>]) -> Vec<u128> {
    fn gcd(a: u128, b: u128) -> u128 {
        if b == 0 { a } else { gcd(b, a % b) }
    }
    let m = |i: usize, j: usize| a[i][j] as i128;
    let mut d1 = 0u128;
    let mut d2 = 0u128;
    for i in 0..3 {
        for j in 0..3 {
            d1 = gcd(d1, m(i, j).unsigned_abs());
        }
    }
    for (i0, i1) in [(0, 1), (0, 2), (1, 2)] {
        for (j0, j1) in [(0, 1), (0, 2), (1, 2)] {
            let minor = m(i0, j0) * m(i1, j1) - m(i0, j1) * m(i1, j0);
            d2 = gcd(d2, minor.unsigned_abs());
        }
    }
    let det = m(0, 0) * (m(1, 1) * m(2, 2) - m(1, 2) * m(2, 1))
        - m(0, 1) * (m(1, 0) * m(2, 2) - m(1, 2) * m(2, 0))
        + m(0, 2) * (m(1, 0) * m(2, 1) - m(1, 1) * m(2, 0));
    let d3 = det.unsigned_abs();
    let mut out = Vec::new();
    let mut prev = 1u128;
    for d in [d1, d2, d3] {
        if d == 0 {
            break;
        }
        out.push(d / prev);
        prev = d;
    }
    out
}

/// 3 × 3 matrices (entries ~2²², no unit entry) on which the Euclid steps of the i64 Smith
/// form overflow, though every invariant factor fits.
fn blow_up_matrices() -> Vec<Vec<Vec<i64>>> {
    vec![
        vec![
            vec![-271_872, -1_975_092, 1_073_480],
            vec![1_219_671, -371_098, -1_406_304],
            vec![-3_663_540, 1_159_452, -5_858_604],
        ],
        vec![
            vec![1_909_752, 151_530, -1_466_918],
            vec![-2_013_964, 1_831_924, 5_507_142],
            vec![-1_875_681, -2_900_664, -886_260],
        ],
        vec![
            vec![1_099_780, 2_708_456, 1_453_560],
            vec![1_306_362, 2_443_389, -1_095_078],
            vec![-4_033_148, -5_379_204, 2_866_688],
        ],
    ]
}

#[test]
fn bigint_fallback_where_i64_overflows() {
    for a in blow_up_matrices() {
        assert!(
            dense_invariant_factors_i64(&a).is_none(),
            "i64 should overflow"
        );
        let big = dense_invariant_factors_bigint(&a);
        let want: Vec<BigUint> = invariant_factors_3x3(&a)
            .into_iter()
            .map(BigUint::from)
            .collect();
        assert_eq!(big, want);
        // the public sparse entry point falls back and returns the same invariants
        let cols = (0..3)
            .map(|j| (0..3).map(|i| (i as u32, a[i][j])).collect())
            .collect();
        let s = smith_form(3, cols).expect("fallback");
        let t: Vec<u64> = want
            .iter()
            .filter(|d| **d > BigUint::from(1u32))
            .map(|d| u64::try_from(d).unwrap())
            .collect();
        assert_eq!((s.rank, s.torsion), (3, t));
    }
    // an invariant factor beyond u64: the big-integer answer, and None from smith_form
    let h = 1i64 << 40;
    let a = vec![vec![2, h], vec![h, 0]];
    assert!(dense_invariant_factors_i64(&a).is_none());
    let two = BigUint::from(2u32);
    let big = dense_invariant_factors_bigint(&a);
    assert_eq!(big, vec![two.clone(), two.pow(79)]);
    assert!(smith_form(2, vec![vec![(0, 2), (1, h)], vec![(0, h)]]).is_none());
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    /// Where i64 succeeds, the big-integer Smith form agrees with it and with the
    /// determinantal divisors.
    #[test]
    fn bigint_agrees_with_i64(entries in proptest::collection::vec(-40i64..40, 9)) {
        let a: Vec<Vec<i64>> = entries.chunks(3).map(<[i64]>::to_vec).collect();
        let small = dense_invariant_factors_i64(&a).unwrap();
        let big = dense_invariant_factors_bigint(&a);
        let small_big: Vec<BigUint> = small.iter().map(|&d| BigUint::from(d)).collect();
        prop_assert_eq!(&big, &small_big);
        let want: Vec<u64> = invariant_factors_3x3(&a).into_iter().map(|d| d as u64).collect();
        prop_assert_eq!(small, want);
    }
}
