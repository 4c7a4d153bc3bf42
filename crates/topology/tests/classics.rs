//! Integral homology of the classical spaces, every Betti number and torsion coefficient.

use proptest::prelude::*;
use std::collections::BTreeSet;
use stokes_complex::{
    Adjacency, CellComplex, CubicalComplex, DigitalSurface, SimplicialComplex, generators,
};
use stokes_topology::{Homology, homology};

/// Checks the homology of `c` and that χ from the Betti numbers matches the cell counts.
fn check<C: CellComplex + ?Sized>(c: &C, betti: &[usize], torsion: &[&[u64]]) -> Homology {
    let h = homology(c).unwrap();
    assert_eq!(h.betti, betti, "Betti numbers");
    let t: Vec<Vec<u64>> = torsion.iter().map(|t| t.to_vec()).collect();
    assert_eq!(h.torsion, t, "torsion");
    assert_eq!(h.euler_characteristic(), c.euler_characteristic());
    assert_eq!(h.betti[0], c.connected_components().count);
    h
}

#[test]
fn sphere() {
    check(
        &generators::icosphere(2).unwrap(),
        &[1, 0, 1],
        &[&[], &[], &[]],
    );
    check(
        &generators::sphere_tetrahedron(),
        &[1, 0, 1],
        &[&[], &[], &[]],
    );
}

#[test]
fn torus() {
    let t = generators::torus(1.0, 0.4, 16, 8).unwrap();
    check(&t, &[1, 2, 1], &[&[], &[], &[]]);
}

#[test]
fn genus_two_and_three() {
    let s = generators::genus_surface(2, 2).unwrap();
    check(&s, &[1, 4, 1], &[&[], &[], &[]]);
    let s = generators::genus_surface(3, 2).unwrap();
    check(&s, &[1, 6, 1], &[&[], &[], &[]]);
}

#[test]
fn klein_bottle() {
    let k = generators::klein_bottle(12, 8).unwrap();
    check(&k, &[1, 1, 0], &[&[], &[2], &[]]);
}

#[test]
fn projective_plane() {
    for sub in 0..3 {
        let p = generators::projective_plane(sub).unwrap();
        check(&p, &[1, 0, 0], &[&[], &[2], &[]]);
    }
}

#[test]
fn mobius_annulus_disk_grid() {
    check(
        &generators::mobius_strip(16, 3).unwrap(),
        &[1, 1, 0],
        &[&[], &[], &[]],
    );
    check(
        &generators::annulus(0.5, 1.0, 3, 16).unwrap(),
        &[1, 1, 0],
        &[&[], &[], &[]],
    );
    check(
        &generators::disk(4, 12).unwrap(),
        &[1, 0, 0],
        &[&[], &[], &[]],
    );
    check(
        &generators::grid(5, 4, 1.0, 1.0).unwrap(),
        &[1, 0, 0],
        &[&[], &[], &[]],
    );
    // a pixel grid as a cubical complex
    check(
        &CubicalComplex::grid(&[7, 5], 1.0).unwrap(),
        &[1, 0, 0],
        &[&[], &[], &[]],
    );
}

#[test]
fn solid_cube_of_tetrahedra() {
    let c = generators::cube_tetrahedra(3, 1.0).unwrap();
    check(&c, &[1, 0, 0, 0], &[&[], &[], &[], &[]]);
}

#[test]
fn voxel_torus_and_its_digital_surface() {
    let v = generators::voxel_torus(16, 0.6, 0.3).unwrap();
    let solid = v.to_cubical(1.0).unwrap();
    check(&solid, &[1, 1, 0, 0], &[&[], &[], &[], &[]]);
    let s = DigitalSurface::new(&v, 1.0, Adjacency::Object6).unwrap();
    check(&s, &[1, 2, 1], &[&[], &[], &[]]);
}

#[test]
fn voxel_ball_surface_is_a_sphere() {
    let v = generators::voxel_ball(10, 0.8).unwrap();
    check(
        &v.to_cubical(1.0).unwrap(),
        &[1, 0, 0, 0],
        &[&[], &[], &[], &[]],
    );
    let s = DigitalSurface::new(&v, 1.0, Adjacency::Object6).unwrap();
    check(&s, &[1, 0, 1], &[&[], &[], &[]]);
}

#[test]
fn several_components() {
    // two separate triangles
    let c = SimplicialComplex::new(6, [[0u32, 1, 2], [3, 4, 5]]).unwrap();
    check(&c, &[2, 0, 0], &[&[], &[], &[]]);
    // a hollow triangle, a filled one and an isolated vertex
    let c =
        SimplicialComplex::new(7, [vec![0u32, 1], vec![1, 2], vec![2, 0], vec![3, 4, 5]]).unwrap();
    check(&c, &[3, 1, 0], &[&[], &[], &[]]);
}

/// A random simplicial complex of dimension ≤ 2 on `n` vertices: its maximal simplices.
fn random_complex() -> impl Strategy<Value = (usize, Vec<Vec<u32>>)> {
    (3usize..9)
        .prop_flat_map(|n| {
            let simplex = proptest::collection::btree_set(0..n as u32, 1..=3);
            (Just(n), proptest::collection::vec(simplex, 1..14))
        })
        .prop_map(|(n, sets)| {
            let uniq: BTreeSet<Vec<u32>> =
                sets.into_iter().map(|s| s.into_iter().collect()).collect();
            (n, uniq.into_iter().collect())
        })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(96))]

    /// χ from the Betti numbers equals χ from the cell counts, b₀ counts components, and the
    /// cone over the complex is acyclic (b = [1, 0, …], no torsion).
    #[test]
    fn euler_characteristic_and_cones((n, simplices) in random_complex()) {
        let c = SimplicialComplex::new(n, &simplices).unwrap();
        let h = homology(&c).unwrap();
        prop_assert_eq!(h.betti.len(), c.dim() + 1);
        prop_assert_eq!(h.euler_characteristic(), c.euler_characteristic());
        prop_assert_eq!(h.betti[0], c.connected_components().count);
        let apex = n as u32;
        let cone: Vec<Vec<u32>> = simplices
            .iter()
            .map(|s| s.iter().copied().chain([apex]).collect())
            .collect();
        let k = SimplicialComplex::new(n + 1, &cone).unwrap();
        let hk = homology(&k).unwrap();
        prop_assert_eq!(hk.betti[0], 1 + (0..n).filter(|&v| !simplices.iter().any(|s| s.contains(&(v as u32)))).count());
        prop_assert!(hk.betti[1..].iter().all(|&b| b == 0), "{:?}", hk);
        prop_assert!(hk.torsion.iter().all(Vec::is_empty), "{:?}", hk);
    }
}
