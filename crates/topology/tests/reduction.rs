//! The reduction before the Smith normal form (coreductions and collapses) against the
//! unreduced computation: the same Betti numbers and torsion on the classical spaces and on
//! random simplicial and cubical complexes, and generators that are genuine cycles of the
//! complex spanning the same classes as the unreduced ones (checked by exact ranks modulo
//! primes, computed in this file from the incidence alone).

mod common;

use common::{BIG_PRIME, boundary_columns, boundary_of, dense, moore_space, rank_mod};
use proptest::prelude::*;
use std::collections::BTreeSet;
use stokes_complex::{
    Adjacency, BinaryVolume, CellComplex, ComplexError, CubicalComplex, DigitalSurface, Incidence,
    SimplicialComplex, generators,
};
use stokes_topology::{
    HomologyBasis, homology, homology_generators_all, homology_generators_all_unreduced,
    homology_unreduced, reduction_summary,
};

/// The rank modulo p of the boundaries of (k+1)-cells together with the given k-chains.
fn rank_with(p: u64, bcols: &[Vec<i128>], nk: usize, chains: &[&[(usize, i64)]]) -> usize {
    let mut all = bcols.to_vec();
    all.extend(chains.iter().map(|c| dense(nk, c, 1)));
    rank_mod(p, &all)
}

/// The generators of degree k whose classes survive modulo p (free ones, and torsion of
/// order divisible by p), as chains.
fn surviving(b: &HomologyBasis, k: usize, p: u64) -> Vec<&[(usize, i64)]> {
    b.generators[k]
        .iter()
        .filter(|g| g.order == 0 || g.order % p == 0)
        .map(|g| g.chain.as_slice())
        .collect()
}

/// Reduced and unreduced homology agree; the reduced generators are cycles of `c` with
/// exact torsion witnesses, as many as the groups need, and span the same classes modulo
/// boundaries as the unreduced generators over Q and Z/2, Z/3, Z/5.
fn check<C: CellComplex + ?Sized>(c: &C) {
    let h = homology(c).unwrap();
    assert_eq!(h, homology_unreduced(c).unwrap(), "reduced ≠ unreduced");
    let red = homology_generators_all(c).unwrap();
    let unred = homology_generators_all_unreduced(c).unwrap();
    assert_eq!(
        red.homology(),
        h,
        "reduced generators disagree with homology()"
    );
    assert_eq!(unred.homology(), h);
    for k in 0..=c.dim() {
        let nk = c.num_cells(k);
        for g in &red.generators[k] {
            assert!(g.chain.windows(2).all(|w| w[0].0 < w[1].0));
            assert!(g.chain.iter().all(|e| e.1 != 0 && e.0 < nk));
            assert!(
                boundary_of(c, k, &g.chain).iter().all(|&x| x == 0),
                "a reduced generator of degree {k} is not a cycle of the complex"
            );
            if g.order > 0 {
                let ds = boundary_of(c, k + 1, &g.bounding);
                assert_eq!(ds, dense(nk, &g.chain, g.order as i64), "t·γ ≠ ∂σ");
            }
        }
        let bcols = boundary_columns(c, k);
        for p in [BIG_PRIME, 2, 3, 5] {
            let rb = rank_mod(p, &bcols);
            let r = surviving(&red, k, p);
            let u = surviving(&unred, k, p);
            assert_eq!(r.len(), u.len());
            // independent modulo boundaries, and the same span as the unreduced generators
            assert_eq!(
                rank_with(p, &bcols, nk, &r),
                rb + r.len(),
                "dependent mod {p}"
            );
            let both: Vec<&[(usize, i64)]> = r.iter().chain(&u).copied().collect();
            assert_eq!(
                rank_with(p, &bcols, nk, &both),
                rb + r.len(),
                "degree {k}: reduced and unreduced generators span different classes mod {p}"
            );
        }
    }
}

#[test]
fn classical_surfaces() {
    check(&generators::icosphere(1).unwrap());
    check(&generators::torus(1.0, 0.4, 16, 8).unwrap());
    check(&generators::genus_surface(2, 1).unwrap());
    check(&generators::mobius_strip(12, 2).unwrap());
    check(&generators::annulus(0.5, 1.0, 2, 12).unwrap());
}

#[test]
fn torsion_on_the_klein_bottle_rp2_and_moore_spaces() {
    let k = generators::klein_bottle(8, 6).unwrap();
    check(&k);
    assert_eq!(homology(&k).unwrap().torsion, vec![vec![], vec![2], vec![]]);
    for sub in 0..2 {
        let p = generators::projective_plane(sub).unwrap();
        check(&p);
        assert_eq!(homology(&p).unwrap().torsion, vec![vec![], vec![2], vec![]]);
    }
    for t in [2u32, 3, 5] {
        let m = moore_space(t);
        check(&m);
        let h = homology(&m).unwrap();
        assert_eq!(
            (h.betti, h.torsion),
            (vec![1, 0, 0], vec![vec![], vec![t as u64], vec![]])
        );
    }
}

#[test]
fn solids_and_voxels() {
    check(&generators::cube_tetrahedra(3, 1.0).unwrap());
    let v = generators::voxel_torus(10, 0.6, 0.3).unwrap();
    check(&v.to_cubical(1.0).unwrap());
    check(&DigitalSurface::new(&v, 1.0, Adjacency::Object6).unwrap());
    check(&tunnelled_block(6, 1).to_cubical(1.0).unwrap());
    // larger: the groups only, and the generators are cycles (the rank checks are cubic)
    let solid = tunnelled_block(16, 3).to_cubical(1.0).unwrap();
    let h = homology(&solid).unwrap();
    assert_eq!(h, homology_unreduced(&solid).unwrap());
    assert_eq!(h.betti, vec![1, 3, 0, 0]);
    let b = homology_generators_all(&solid).unwrap();
    assert_eq!(b.homology(), h);
    for g in &b.generators[1] {
        assert!(boundary_of(&solid, 1, &g.chain).iter().all(|&x| x == 0));
    }
}

/// An n³ block of voxels drilled through along z by `tunnels` square tunnels of side 2.
fn tunnelled_block(n: usize, tunnels: usize) -> BinaryVolume {
    BinaryVolume::from_fn([n; 3], |x, y, _| {
        !(0..tunnels).any(|t| {
            let cx = 2 + 3 * t;
            (cx..cx + 2).contains(&x) && (n / 2 - 1..n / 2 + 1).contains(&y)
        })
    })
    .unwrap()
}

#[test]
fn meshes_reduce_to_a_handful_of_cells() {
    // the figures quoted in the reduction's documentation: a closed surface keeps O(√n)
    // cells for the Smith normal form, a solid with tunnels a few per tunnel
    let t = generators::torus(1.0, 0.3, 200, 100).unwrap();
    let s = reduction_summary(&t).unwrap();
    assert!(s.reduced);
    assert_eq!(s.critical_vertices, 1);
    assert_eq!(s.remaining[0], 0);
    let cells: usize = s.cells.iter().sum();
    let left: usize = s.remaining.iter().sum();
    assert!(left * 50 < cells, "{s:?}");
    assert_eq!(
        2 * (s.coreductions + s.collapses) + s.critical_vertices + left,
        cells,
        "every cell is paired, critical or left"
    );
    let solid = tunnelled_block(16, 2).to_cubical(1.0).unwrap();
    let s = reduction_summary(&solid).unwrap();
    assert!(s.remaining.iter().sum::<usize>() < 100, "{s:?}");
}

#[test]
fn several_components_keep_one_vertex_each() {
    let c =
        SimplicialComplex::new(7, [vec![0u32, 1], vec![1, 2], vec![2, 0], vec![3, 4, 5]]).unwrap();
    check(&c);
    let b = homology_generators_all(&c).unwrap();
    assert_eq!(b.generators[0].len(), 3);
    let s = reduction_summary(&c).unwrap();
    assert_eq!(s.critical_vertices, 3);
}

/// A one-vertex, one-edge "complex" whose edge has boundary +v (augmentation 1): outside the
/// reduction's preconditions, so homology runs unreduced (H₀ = 0, H₁ = 0).
struct OddEdge(Incidence);

impl CellComplex for OddEdge {
    fn dim(&self) -> usize {
        1
    }
    fn num_cells(&self, k: usize) -> usize {
        usize::from(k <= 1)
    }
    fn boundary(&self, k: usize) -> Result<&Incidence, ComplexError> {
        match k {
            1 => Ok(&self.0),
            _ => Err(ComplexError::DegreeOutOfRange { k, dim: 1 }),
        }
    }
    fn cell_vertices(&self, _k: usize, _i: usize) -> Vec<u32> {
        vec![0]
    }
}

#[test]
fn outside_the_preconditions_homology_runs_unreduced() {
    let c = OddEdge(Incidence::from_columns(1, vec![0, 1], vec![0], vec![1]).unwrap());
    assert!(!reduction_summary(&c).unwrap().reduced);
    let h = homology(&c).unwrap();
    assert_eq!(h, homology_unreduced(&c).unwrap());
    assert_eq!(h.betti, vec![0, 0]);
}

/// A random simplicial complex of dimension ≤ 3 on `n` vertices: its maximal simplices.
fn random_simplicial() -> impl Strategy<Value = (usize, Vec<Vec<u32>>)> {
    (3usize..8)
        .prop_flat_map(|n| {
            let simplex = proptest::collection::btree_set(0..n as u32, 1..=4);
            (Just(n), proptest::collection::vec(simplex, 1..16))
        })
        .prop_map(|(n, sets)| {
            let uniq: BTreeSet<Vec<u32>> =
                sets.into_iter().map(|s| s.into_iter().collect()).collect();
            (n, uniq.into_iter().collect())
        })
}

/// The triangles of a space with torsion (a Moore space M(Z/t, 1), t = 2..5, or RP²) with
/// random triangles and edges among its vertices added, which may kill or keep the torsion.
fn random_torsion() -> impl Strategy<Value = (usize, Vec<Vec<u32>>)> {
    (0u32..5).prop_flat_map(|which| {
        fn triangles<C: CellComplex>(c: &C) -> (usize, Vec<Vec<u32>>) {
            (
                c.num_cells(0),
                (0..c.num_cells(2)).map(|f| c.cell_vertices(2, f)).collect(),
            )
        }
        let (n, faces) = if which == 0 {
            triangles(&generators::projective_plane(0).unwrap())
        } else {
            triangles(&moore_space(which + 1))
        };
        let extra =
            proptest::collection::vec(proptest::collection::btree_set(0..n as u32, 2..=3), 0..4);
        (Just(n), Just(faces), extra).prop_map(|(n, mut faces, extra)| {
            let known: BTreeSet<Vec<u32>> = faces
                .iter()
                .map(|f| {
                    let mut s = f.clone();
                    s.sort_unstable();
                    s
                })
                .collect();
            faces.extend(
                extra
                    .into_iter()
                    .map(|s| s.into_iter().collect::<Vec<u32>>())
                    .filter(|s| !known.contains(s)),
            );
            (n, faces)
        })
    })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    /// Random simplicial complexes up to dimension 3: reduced = unreduced, generators checked.
    #[test]
    fn random_simplicial_complexes((n, simplices) in random_simplicial()) {
        check(&SimplicialComplex::new(n, &simplices).unwrap());
    }

    /// Spaces with torsion and random cells added: the same torsion reduced and unreduced.
    #[test]
    fn random_complexes_with_torsion((n, faces) in random_torsion()) {
        check(&SimplicialComplex::new(n, &faces).unwrap());
    }

    /// Random cubical complexes (closures of random pixel and voxel sets).
    #[test]
    fn random_cubical_complexes(
        size in prop_oneof![
            (2usize..7, 2usize..7).prop_map(|(a, b)| vec![a, b]),
            (2usize..5, 2usize..5, 2usize..4).prop_map(|(a, b, c)| vec![a, b, c]),
        ],
        seed in proptest::collection::vec(any::<bool>(), 96),
    ) {
        let n: usize = size.iter().product();
        let mut mask: Vec<bool> = seed[..n].to_vec();
        mask[0] = true;
        check(&CubicalComplex::from_mask(&size, &mask, 1.0).unwrap());
    }
}
