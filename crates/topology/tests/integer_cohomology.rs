//! Integer cohomology (`cohomology`, `cohomology_generators`) and cohomology over Z/p
//! (`cohomology_mod_p`), checked against independent computations in this file: δz = 0 and
//! δσ = t·z from the incidence, the universal coefficient theorem against `homology`,
//! independence modulo coboundaries by exact elimination modulo primes, and the pairing with
//! the homology generators (unimodular on the free parts, zero on the torsion).

use proptest::prelude::*;
use std::collections::BTreeSet;
use stokes_complex::{
    Adjacency, CellComplex, CubicalComplex, DigitalSurface, SimplicialComplex, generators,
};
use stokes_topology::{
    CohomologyBasis, cohomology, cohomology_generators, cohomology_mod_p, homology,
    homology_generators_all,
};

/// δₖ of a sparse k-cochain, densely (one value per (k+1)-cell): (δz)(τ) = Σ [τ:σ]·z(σ).
fn coboundary_of<C: CellComplex + ?Sized>(c: &C, k: usize, z: &[(usize, i64)]) -> Vec<i128> {
    if k >= c.dim() {
        return Vec::new();
    }
    let dense = dense(c.num_cells(k), z, 1);
    let b = c.boundary(k + 1).unwrap();
    (0..b.ncols())
        .map(|t| b.column(t).map(|(s, sg)| dense[s] * sg as i128).sum())
        .collect()
}

/// The columns of δₖ₋₁ (the coboundaries of the unit (k−1)-cochains) as dense k-cochains.
fn coboundary_columns<C: CellComplex + ?Sized>(c: &C, k: usize) -> Vec<Vec<i128>> {
    if k == 0 {
        return Vec::new();
    }
    (0..c.num_cells(k - 1))
        .map(|r| coboundary_of(c, k - 1, &[(r, 1)]))
        .collect()
}

/// A sparse vector as a dense one of length n, scaled.
fn dense(n: usize, v: &[(usize, i64)], scale: i64) -> Vec<i128> {
    let mut out = vec![0i128; n];
    for &(i, x) in v {
        out[i] += x as i128 * scale as i128;
    }
    out
}

/// The rank modulo the prime p of the matrix with the given dense columns.
fn rank_mod(p: u64, cols: &[Vec<i128>]) -> usize {
    let pm = p as u128;
    let inv = |a: u128| {
        let (mut r, mut b, mut e) = (1u128, a, pm - 2);
        while e > 0 {
            if e & 1 == 1 {
                r = r * b % pm;
            }
            b = b * b % pm;
            e >>= 1;
        }
        r
    };
    let mut basis: Vec<(usize, Vec<u128>)> = Vec::new();
    for c in cols {
        let mut v: Vec<u128> = c.iter().map(|&x| x.rem_euclid(p as i128) as u128).collect();
        for (piv, b) in &basis {
            let f = v[*piv];
            if f != 0 {
                for (x, y) in v.iter_mut().zip(b) {
                    *x = (*x + (pm - f) * y % pm) % pm;
                }
            }
        }
        if let Some(piv) = v.iter().position(|&x| x != 0) {
            let s = inv(v[piv]);
            v.iter_mut().for_each(|x| *x = *x * s % pm);
            basis.push((piv, v));
        }
    }
    basis.len()
}

/// The determinant of a small integer matrix (Bareiss, exact in i128).
fn det(mut a: Vec<Vec<i128>>) -> i128 {
    let n = a.len();
    let (mut sign, mut prev) = (1i128, 1i128);
    for k in 0..n {
        let Some(p) = (k..n).find(|&i| a[i][k] != 0) else {
            return 0;
        };
        if p != k {
            a.swap(p, k);
            sign = -sign;
        }
        for i in k + 1..n {
            for j in k + 1..n {
                a[i][j] = (a[i][j] * a[k][k] - a[i][k] * a[k][j]) / prev;
            }
        }
        prev = a[k][k];
    }
    if n == 0 { 1 } else { sign * a[n - 1][n - 1] }
}

/// ⟨z, γ⟩ = Σ z(σ)·γ(σ) of sparse vectors.
fn pair(z: &[(usize, i64)], g: &[(usize, i64)]) -> i128 {
    let mut s = 0i128;
    let (mut a, mut b) = (0, 0);
    while a < z.len() && b < g.len() {
        match z[a].0.cmp(&g[b].0) {
            std::cmp::Ordering::Less => a += 1,
            std::cmp::Ordering::Greater => b += 1,
            std::cmp::Ordering::Equal => {
                s += z[a].1 as i128 * g[b].1 as i128;
                a += 1;
                b += 1;
            }
        }
    }
    s
}

const BIG_PRIME: u64 = 2_305_843_009_213_693_951; // 2⁶¹ − 1

/// Every check of the cohomology of `c`; returns the generators.
fn check<C: CellComplex + ?Sized>(c: &C) -> CohomologyBasis {
    let basis = cohomology_generators(c).unwrap();
    let groups = cohomology(c).unwrap();
    let h = homology(c).unwrap();
    let n = c.dim();
    assert_eq!(basis.generators.len(), n + 1);
    assert_eq!(
        basis.cohomology(),
        groups,
        "generators disagree with cohomology()"
    );
    // the universal coefficient theorem against the homology computed from ∂
    assert_eq!(groups.betti, h.betti, "bᵏ ≠ bₖ");
    assert!(groups.torsion[0].is_empty());
    for k in 1..=n {
        assert_eq!(
            groups.torsion[k],
            h.torsion[k - 1],
            "torsion of H^{k} ≠ of H_{}",
            k - 1
        );
    }
    let hb = homology_generators_all(c).unwrap();
    for k in 0..=n {
        let nk = c.num_cells(k);
        let gens = &basis.generators[k];
        for (i, g) in gens.iter().enumerate() {
            assert!(
                coboundary_of(c, k, &g.cocycle).iter().all(|&x| x == 0),
                "generator {i} of degree {k} is not a cocycle"
            );
            assert!(g.cocycle.windows(2).all(|w| w[0].0 < w[1].0));
            assert!(g.cocycle.iter().all(|e| e.1 != 0 && e.0 < nk));
            if g.order > 0 {
                let ds = coboundary_of(c, k - 1, &g.primitive);
                assert_eq!(
                    ds,
                    dense(nk, &g.cocycle, g.order as i64),
                    "t·z ≠ δσ in degree {k}"
                );
            } else {
                assert!(g.primitive.is_empty());
            }
        }
        // independent modulo coboundaries over Q and over Z/p (with the torsion of order p)
        let bcols = coboundary_columns(c, k);
        for p in [BIG_PRIME, 2, 3] {
            let rb = rank_mod(p, &bcols);
            let mut all = bcols.clone();
            let mut expected = 0;
            for g in gens.iter().filter(|g| g.order == 0 || g.order % p == 0) {
                all.push(dense(nk, &g.cocycle, 1));
                expected += 1;
            }
            assert_eq!(rank_mod(p, &all), rb + expected, "degree {k}, mod {p}");
        }
        // a torsion cocycle of order t is not a coboundary, not even mod a prime q | t (else
        // z = δa + q·b, b a cocycle and [z] = q·[b], impossible for a summand's generator)
        for g in basis.torsion(k) {
            let q = (2..=g.order).find(|d| g.order % d == 0).unwrap();
            let mut all = bcols.clone();
            all.push(dense(nk, &g.cocycle, 1));
            assert_eq!(rank_mod(q, &all), rank_mod(q, &bcols) + 1, "a coboundary");
        }
        // the pairing with the homology generators: unimodular on the free parts (a basis of
        // Hom(Hₖ, Z)), zero wherever a torsion class is involved
        let free_z: Vec<_> = basis.free(k).collect();
        let free_g: Vec<_> = hb.free(k).collect();
        assert_eq!(free_z.len(), free_g.len());
        let m: Vec<Vec<i128>> = free_z
            .iter()
            .map(|z| free_g.iter().map(|g| pair(&z.cocycle, &g.chain)).collect())
            .collect();
        assert_eq!(
            det(m).abs(),
            1,
            "the pairing in degree {k} is not unimodular"
        );
        for z in &basis.generators[k] {
            for g in &hb.generators[k] {
                if z.order > 0 || g.order > 0 {
                    assert_eq!(pair(&z.cocycle, &g.chain), 0, "torsion pairs non-trivially");
                }
            }
        }
    }
    // over Z/p: against dense ranks mod p and against the universal coefficient theorem
    for p in [2u64, 3, 5] {
        let mp = cohomology_mod_p(c, p).unwrap();
        let rank_p = |k: usize| {
            if k == 0 || k > n {
                0
            } else {
                rank_mod(p, &coboundary_columns(c, k))
            }
        };
        let count = |k: usize| h.torsion[k].iter().filter(|&&t| t % p == 0).count();
        for k in 0..=n {
            assert_eq!(
                mp[k],
                c.num_cells(k) - rank_p(k) - rank_p(k + 1),
                "mod {p}, degree {k}"
            );
            let uct = h.betti[k] + count(k) + if k > 0 { count(k - 1) } else { 0 };
            assert_eq!(mp[k], uct, "mod {p}, degree {k}: universal coefficients");
        }
    }
    basis
}

#[test]
fn projective_plane_torsion_moves_up() {
    for sub in 0..2 {
        let p = generators::projective_plane(sub).unwrap();
        let b = check(&p);
        let h = b.cohomology();
        assert_eq!(h.betti, vec![1, 0, 0]);
        assert_eq!(h.torsion, vec![vec![], vec![], vec![2]]);
        assert_eq!(cohomology_mod_p(&p, 2).unwrap(), vec![1, 1, 1]);
        assert_eq!(cohomology_mod_p(&p, 3).unwrap(), vec![1, 0, 0]);
        // the generator of H² = Z/2: its sum over the faces is odd (it is 1 on the one face
        // of a cellular RP², the fundamental class mod 2 pairs with it)
        let z = &b.generators[2][0].cocycle;
        assert_eq!(z.iter().map(|e| e.1).sum::<i64>().rem_euclid(2), 1);
    }
}

#[test]
fn klein_bottle() {
    let k = generators::klein_bottle(8, 6).unwrap();
    let b = check(&k);
    let h = b.cohomology();
    assert_eq!(h.betti, vec![1, 1, 0]);
    assert_eq!(h.torsion, vec![vec![], vec![], vec![2]]);
    assert_eq!(cohomology_mod_p(&k, 2).unwrap(), vec![1, 2, 1]);
    assert_eq!(cohomology_mod_p(&k, 7).unwrap(), vec![1, 1, 0]);
}

#[test]
fn torus_genus_two_and_sphere() {
    let t = check(&generators::torus(1.0, 0.4, 12, 8).unwrap());
    assert_eq!(t.cohomology().betti, vec![1, 2, 1]);
    let g = check(&generators::genus_surface(2, 1).unwrap());
    assert_eq!(g.cohomology().betti, vec![1, 4, 1]);
    let s = generators::icosphere(1).unwrap();
    let b = check(&s);
    assert_eq!(b.cohomology().betti, vec![1, 0, 1]);
    // H⁰ = Z: the constant cochain 1 (up to sign) on every vertex
    let z0 = &b.generators[0][0].cocycle;
    assert_eq!(z0.len(), s.num_cells(0));
    assert!(z0.iter().all(|e| e.1 == z0[0].1 && e.1.abs() == 1));
}

#[test]
fn surfaces_with_boundary_and_a_cubical_grid() {
    let m = check(&generators::mobius_strip(12, 2).unwrap());
    assert_eq!(m.cohomology().betti, vec![1, 1, 0]);
    let a = check(&generators::annulus(0.5, 1.0, 2, 12).unwrap());
    assert_eq!(a.cohomology().betti, vec![1, 1, 0]);
    let g = check(&CubicalComplex::grid(&[4, 3], 1.0).unwrap());
    assert_eq!(g.cohomology().betti, vec![1, 0, 0]);
}

#[test]
fn tetrahedral_ball() {
    let c = generators::cube_tetrahedra(2, 1.0).unwrap();
    let b = check(&c);
    assert_eq!(b.cohomology().betti, vec![1, 0, 0, 0]);
    assert_eq!(b.cohomology().torsion, vec![Vec::<u64>::new(); 4]);
}

#[test]
fn voxel_torus_and_its_digital_surface() {
    let v = generators::voxel_torus(10, 0.6, 0.3).unwrap();
    let b = check(&v.to_cubical(1.0).unwrap());
    assert_eq!(b.cohomology().betti, vec![1, 1, 0, 0]);
    let s = DigitalSurface::new(&v, 1.0, Adjacency::Object6).unwrap();
    assert_eq!(check(&s).cohomology().betti, vec![1, 2, 1]);
}

/// A Moore space M(Z/t, 1): a triangulated disk whose boundary circle of 3t edges is wound
/// t times around a triangle (outer vertex i ↦ i mod 3); H₁ = Z/t, so H² = Z/t.
fn moore_space(t: u32) -> SimplicialComplex {
    let n = 3 * t;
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
fn moore_spaces() {
    for t in [3u32, 5] {
        let m = moore_space(t);
        let h = check(&m).cohomology();
        assert_eq!(h.betti, vec![1, 0, 0]);
        assert_eq!(h.torsion, vec![vec![], vec![], vec![t as u64]]);
        assert_eq!(cohomology_mod_p(&m, t as u64).unwrap(), vec![1, 1, 1]);
        assert_eq!(cohomology_mod_p(&m, 2).unwrap(), vec![1, 0, 0]);
    }
}

#[test]
fn several_components() {
    let c =
        SimplicialComplex::new(7, [vec![0u32, 1], vec![1, 2], vec![2, 0], vec![3, 4, 5]]).unwrap();
    let b = check(&c);
    assert_eq!(b.cohomology().betti, vec![3, 1, 0]);
}

#[test]
fn a_composite_is_not_a_prime() {
    let t = generators::torus(1.0, 0.4, 8, 6).unwrap();
    for p in [0u64, 1, 4, 91] {
        let e = cohomology_mod_p(&t, p).unwrap_err();
        assert!(
            e.to_string().contains(&format!("{p} is not a prime")),
            "{e}"
        );
    }
}

/// A random simplicial complex of dimension ≤ 3 on `n` vertices: its maximal simplices.
fn random_complex() -> impl Strategy<Value = (usize, Vec<Vec<u32>>)> {
    (3usize..8)
        .prop_flat_map(|n| {
            let simplex = proptest::collection::btree_set(0..n as u32, 1..=4);
            (Just(n), proptest::collection::vec(simplex, 1..12))
        })
        .prop_map(|(n, sets)| {
            let uniq: BTreeSet<Vec<u32>> =
                sets.into_iter().map(|s| s.into_iter().collect()).collect();
            (n, uniq.into_iter().collect())
        })
}

/// A Moore space M(Z/t, 1), t = 2..=4, with random extra simplices of dimension ≤ 2 on its
/// vertices (which may kill the torsion, or add some).
fn random_torsion() -> impl Strategy<Value = (usize, Vec<Vec<u32>>)> {
    (2u32..5).prop_flat_map(|t| {
        let n = 4 + 3 * t;
        let simplex = proptest::collection::btree_set(0..n, 1..=3);
        (Just(t), proptest::collection::vec(simplex, 0..5)).prop_map(move |(t, extra)| {
            let m = moore_space(t);
            let sorted = |mut v: Vec<u32>| {
                v.sort_unstable();
                v
            };
            let mut s: BTreeSet<Vec<u32>> = (0..m.num_cells(2))
                .map(|f| sorted(m.cell_vertices(2, f)))
                .collect();
            s.extend(extra.into_iter().map(|x| x.into_iter().collect::<Vec<_>>()));
            (n as usize, s.into_iter().collect())
        })
    })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]

    /// Moore spaces with random simplices added: the torsion moves up one degree.
    #[test]
    fn random_complexes_with_torsion((n, simplices) in random_torsion()) {
        let c = SimplicialComplex::new(n, &simplices).unwrap();
        check(&c);
    }

    /// Random complexes: every check above holds (the universal coefficient theorem, cocycles
    /// that are cocycles and not coboundaries, the pairings, Z/p against dense ranks).
    #[test]
    fn random_complexes((n, simplices) in random_complex()) {
        let c = SimplicialComplex::new(n, &simplices).unwrap();
        check(&c);
    }
}
