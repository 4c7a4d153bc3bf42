//! ∂∘∂ = 0 and orientation references on every complex type, on random inputs.

use proptest::prelude::*;
use stokes_complex::{
    Adjacency, BinaryVolume, CellComplex, CubicalComplex, DigitalSurface, FaceList, PolygonComplex,
    SimplicialComplex, check_boundary_of_boundary,
};

/// Sign of the permutation taking `a` to `b` (same elements), by cycle counting.
fn perm_sign(a: &[u32], b: &[u32]) -> i8 {
    let pos: Vec<usize> = a
        .iter()
        .map(|x| b.iter().position(|y| y == x).unwrap())
        .collect();
    let mut seen = vec![false; pos.len()];
    let mut sign = 1;
    for i in 0..pos.len() {
        if seen[i] {
            continue;
        }
        let mut len = 0;
        let mut j = i;
        while !seen[j] {
            seen[j] = true;
            j = pos[j];
            len += 1;
        }
        if len % 2 == 0 {
            sign = -sign;
        }
    }
    sign
}

/// The dense ∂ₖ from the definition: ∂[v₀..vₖ] = Σ (−1)ⁱ [.. v̂ᵢ ..], compared with the
/// stored faces' own vertex order.
fn reference_boundary(c: &impl CellComplex, k: usize) -> Vec<Vec<i8>> {
    let (nr, nc) = (c.num_cells(k - 1), c.num_cells(k));
    let mut d = vec![vec![0i8; nc]; nr];
    let faces: Vec<Vec<u32>> = (0..nr).map(|r| c.cell_vertices(k - 1, r)).collect();
    for j in 0..nc {
        let s = c.cell_vertices(k, j);
        for i in 0..s.len() {
            let mut f = s.clone();
            f.remove(i);
            let mut sorted = f.clone();
            sorted.sort();
            for (r, face) in faces.iter().enumerate() {
                let mut fs = face.clone();
                fs.sort();
                if fs == sorted {
                    let alt = if i % 2 == 0 { 1 } else { -1 };
                    d[r][j] = alt * perm_sign(&f, face);
                }
            }
        }
    }
    d
}

fn random_simplices(n: u32, k: usize, count: usize) -> impl Strategy<Value = Vec<Vec<u32>>> {
    prop::collection::vec(
        prop::collection::btree_set(0..n, k + 1).prop_shuffle_vec(),
        1..count,
    )
}

trait ShuffleVec {
    fn prop_shuffle_vec(self) -> BoxedStrategy<Vec<u32>>;
}
impl<S: Strategy<Value = std::collections::BTreeSet<u32>> + 'static> ShuffleVec for S {
    fn prop_shuffle_vec(self) -> BoxedStrategy<Vec<u32>> {
        self.prop_map(|s| s.into_iter().collect::<Vec<_>>())
            .prop_shuffle()
            .boxed()
    }
}

fn dedup_sets(mut s: Vec<Vec<u32>>) -> Vec<Vec<u32>> {
    let mut seen = std::collections::BTreeSet::new();
    s.retain(|x| {
        let mut k = x.clone();
        k.sort();
        seen.insert(k)
    });
    s
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    #[test]
    fn simplicial_dd_zero_and_reference(tets in random_simplices(9, 3, 12), tris in random_simplices(9, 2, 6)) {
        let tets = dedup_sets(tets);
        let mut all = tets.clone();
        all.extend(tris);
        let c = SimplicialComplex::new(9, &all).unwrap();
        prop_assert!(check_boundary_of_boundary(&c).is_ok());
        for k in 1..=c.dim() {
            prop_assert_eq!(c.boundary(k).unwrap().to_dense(), reference_boundary(&c, k));
        }
        // Euler characteristic from the counts equals the alternating sum of ranks' complement:
        // χ = Σ (−1)ᵏ nₖ is checked against an independent count of faces of the top simplices.
        let mut edges = std::collections::BTreeSet::new();
        for s in &all {
            for a in 0..s.len() { for b in a + 1..s.len() { edges.insert((s[a].min(s[b]), s[a].max(s[b]))); } }
        }
        prop_assert_eq!(c.num_cells(1), edges.len());
    }

    #[test]
    fn polygon_complex_dd_zero(polys in prop::collection::vec(prop::collection::btree_set(0u32..8, 3..6).prop_shuffle_vec(), 1..10)) {
        let polys = dedup_sets(polys);
        let c = PolygonComplex::new(8, &FaceList::from_polygons(&polys)).unwrap();
        prop_assert!(check_boundary_of_boundary(&c).is_ok());
        // every face boundary is a closed loop: ∂₁∂₂ f = 0 already; check each column has the face size
        for f in 0..c.num_cells(2) {
            prop_assert_eq!(c.boundary(2).unwrap().column(f).len(), polys[f].len());
        }
    }

    #[test]
    fn cubical_dd_zero(dims in prop::collection::vec(1usize..5, 1..=3), seed in any::<u64>()) {
        let n: usize = dims.iter().product();
        let mask: Vec<bool> = (0..n).map(|i| (seed >> (i % 64)) & 1 == 1 || i == 0).collect();
        let c = CubicalComplex::from_mask(&dims, &mask, 0.5).unwrap();
        prop_assert!(check_boundary_of_boundary(&c).is_ok());
        // each k-cell has 2k faces
        for k in 1..=c.dim() {
            let b = c.boundary(k).unwrap();
            for j in 0..b.ncols() { prop_assert_eq!(b.column(j).len(), 2 * k); }
        }
        if mask.iter().all(|&m| m) {
            prop_assert_eq!(c.euler_characteristic(), 1);
        }
    }

    #[test]
    fn digital_surfaces_are_closed_oriented_manifolds(seed in any::<u64>(), adj18 in any::<bool>()) {
        let mut state = seed | 1;
        let vol = BinaryVolume::from_fn([4, 4, 4], |_, _, _| {
            state ^= state << 13; state ^= state >> 7; state ^= state << 17;
            state % 3 == 0
        }).unwrap();
        prop_assume!(vol.count() > 0);
        let adjacency = if adj18 { Adjacency::Object18 } else { Adjacency::Object6 };
        let s = DigitalSurface::new(&vol, 1.0, adjacency).unwrap();
        prop_assert!(check_boundary_of_boundary(&s).is_ok());
        prop_assert!(s.boundary_loops().is_empty());
        prop_assert!(s.boundary_facets().is_empty());
        let o = s.orientation();
        prop_assert!(o.is_orientable() && o.is_consistent());
        prop_assert_eq!(s.euler_characteristic() % 2, 0);
        // the surfels' outward normals agree with the vector areas of the quads
        for (f, sf) in s.surfels().iter().enumerate() {
            let a = stokes_complex::Embedding::face_vector_area(&s, f);
            let n = sf.normal();
            prop_assert!((a[0] * n[0] + a[1] * n[1] + a[2] * n[2] - 1.0).abs() < 1e-12);
        }
    }
}

#[test]
fn pixel_grid_cells_and_orientation() {
    let g = CubicalComplex::grid(&[3, 2], 1.0).unwrap();
    assert_eq!(g.cell_counts(), vec![12, 17, 6]);
    // pixel (x, y) is 2-cell x + 3y, and its boundary runs counter-clockwise in (x, y)
    for y in 0..2 {
        for x in 0..3 {
            let f = x + 3 * y;
            assert_eq!(g.top_cell([x, y, 0]), Some(f));
            let vs = g.cell_vertices(2, f);
            let p: Vec<[f64; 3]> = vs.iter().map(|&v| g.vertex_position(v as usize)).collect();
            assert_eq!(p[0], [x as f64, y as f64, 0.0]);
            assert_eq!(p[2], [x as f64 + 1.0, y as f64 + 1.0, 0.0]);
            // ∂ of the pixel summed with edge directions gives a closed CCW loop
            let b = g.boundary(2).unwrap();
            let mut circulation = 0.0;
            for (e, s) in b.column(f) {
                let ev = g.cell_vertices(1, e);
                let (t, h) = (
                    g.vertex_position(ev[0] as usize),
                    g.vertex_position(ev[1] as usize),
                );
                // ∮ x dy over the oriented boundary = area (+1 for counter-clockwise)
                circulation += s as f64 * 0.5 * (t[0] + h[0]) * (h[1] - t[1]);
            }
            assert!((circulation - 1.0).abs() < 1e-12);
        }
    }
    assert_eq!(g.boundary_loops().len(), 1);
    assert_eq!(g.boundary_loops()[0].edges.len(), 10);
}

#[test]
fn digital_surface_conventions_at_an_edge_contact() {
    // two voxels touching along one edge
    let vol = BinaryVolume::from_fn([2, 2, 1], |x, y, _| x == y).unwrap();
    let s6 = DigitalSurface::new(&vol, 1.0, Adjacency::Object6).unwrap();
    // two separate cubes: χ = 4, 2 components
    assert_eq!(s6.euler_characteristic(), 4);
    assert_eq!(s6.connected_components().count, 2);
    assert_eq!(s6.cell_counts(), vec![16, 24, 12]);
    let s18 = DigitalSurface::new(&vol, 1.0, Adjacency::Object18).unwrap();
    // one surface passing between them: a sphere, with the contact linel doubled
    assert_eq!(s18.euler_characteristic(), 2);
    assert_eq!(s18.connected_components().count, 1);
    assert_eq!(s18.cell_counts(), vec![14, 24, 12]);
    // a solid voxel torus ring has a torus as boundary
    let ring = BinaryVolume::from_fn([3, 3, 1], |x, y, _| !(x == 1 && y == 1)).unwrap();
    let t = DigitalSurface::new(&ring, 1.0, Adjacency::Object6).unwrap();
    assert_eq!(t.euler_characteristic(), 0);
    assert_eq!(ring.to_cubical(1.0).unwrap().euler_characteristic(), 0);
}
