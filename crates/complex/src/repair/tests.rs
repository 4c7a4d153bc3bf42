use super::*;
use crate::io::Attribute;
use crate::{CellComplex, SurfaceMesh, generators};
use proptest::prelude::*;

fn tris(positions: Vec<[f64; 3]>, t: &[[u32; 3]]) -> MeshData {
    MeshData::new(positions, FaceList::from_triangles(t))
}

fn fix(m: &MeshData) -> Repaired {
    repair(m, &RepairOptions::default()).unwrap()
}

/// The surface of the output (which must exist when there are faces).
fn surface(r: &Repaired) -> SurfaceMesh {
    SurfaceMesh::new(r.mesh.positions.len(), &r.mesh.faces)
        .unwrap_or_else(|e| panic!("repaired mesh refused: {e}"))
}

/// Everything the documentation promises about the correspondence with the input.
fn check_maps(input: &MeshData, r: &Repaired) {
    let out = &r.mesh;
    out.validate().ok(); // may be empty
    assert_eq!(r.vertex_source.len(), out.positions.len());
    assert_eq!(r.face_map.len(), out.faces.len());
    assert_eq!(r.vertex_map.len(), input.positions.len());
    // positions never move
    for (n, &s) in r.vertex_source.iter().enumerate() {
        assert_eq!(
            out.positions[n].map(f64::to_bits),
            input.positions[s as usize].map(f64::to_bits),
            "vertex {n}"
        );
    }
    // the representative of every input vertex, read off its copies
    let mut rep = vec![u32::MAX; input.positions.len()];
    let mut listed = vec![false; out.positions.len()];
    for (v, copies) in r.vertex_map.iter().enumerate() {
        assert!(copies.windows(2).all(|w| w[0] < w[1]), "sorted, distinct");
        for &n in copies {
            listed[n as usize] = true;
            let s = r.vertex_source[n as usize];
            assert!(
                rep[v] == u32::MAX || rep[v] == s,
                "copies of {v} share a source"
            );
            rep[v] = s;
        }
    }
    assert!(
        listed.iter().all(|&l| l),
        "every output vertex stands for an input vertex"
    );
    // every output vertex is used
    let mut used = vec![false; out.positions.len()];
    out.faces
        .indices()
        .iter()
        .for_each(|&v| used[v as usize] = true);
    assert!(used.iter().all(|&u| u), "no unreferenced output vertex");
    // faces: those of the input through the weld, possibly reversed, each used once
    let mut seen = vec![false; input.faces.len()];
    for (f, m) in r.face_map.iter().enumerate() {
        let face = out.faces.face(f);
        let Some(g) = *m else {
            assert_eq!(face.len(), 3, "filled faces are triangles");
            continue;
        };
        assert!(
            !std::mem::replace(&mut seen[g as usize], true),
            "face {g} used twice"
        );
        let old = input.faces.face(g as usize);
        let n = old.len();
        assert_eq!(face.len(), n);
        let same = (0..n).all(|j| copy_of(r, face[j], old[j]));
        let flipped = (0..n).all(|j| copy_of(r, face[j], old[(n - j) % n]));
        assert!(
            same || flipped,
            "face {f} {face:?} is not input face {g} {old:?}"
        );
        for &v in old {
            assert_ne!(rep[v as usize], u32::MAX, "a vertex of a kept face is kept");
        }
    }
}

/// Output vertex `n` is listed as a copy of input vertex `v`.
fn copy_of(r: &Repaired, n: u32, v: u32) -> bool {
    r.vertex_map[v as usize].binary_search(&n).is_ok()
}

fn counts(r: &Repaired) -> [usize; 3] {
    [
        r.mesh.positions.len(),
        r.mesh.faces.len(),
        r.report.components,
    ]
}

#[test]
fn a_book_of_three_pages_comes_apart() {
    let book = tris(
        vec![
            [0.0, 0.0, 0.0],
            [1.0, 0.0, 0.0],
            [0.5, 1.0, 0.0],
            [0.5, -1.0, 0.0],
            [0.5, 0.0, 1.0],
        ],
        &[[0, 1, 2], [1, 0, 3], [0, 1, 4]],
    );
    assert!(matches!(
        SurfaceMesh::new(5, &book.faces),
        Err(ComplexError::NonManifoldEdge { count: 3, .. })
    ));
    let r = fix(&book);
    check_maps(&book, &r);
    let rep = &r.report;
    assert_eq!(
        (
            rep.non_manifold_edges,
            rep.non_manifold_vertices,
            rep.vertices_duplicated
        ),
        (1, 0, 4)
    );
    assert_eq!(counts(&r), [9, 3, 3]);
    assert_eq!(rep.faces_flipped, 0);
    assert_eq!(r.vertex_map[0].len(), 3);
    assert_eq!(r.vertex_map[2].len(), 1);
    assert_eq!(surface(&r).boundary_loops().len(), 3);
    // removing components of fewer than 2 faces leaves nothing
    let o = RepairOptions {
        min_component_faces: 2,
        ..RepairOptions::default()
    };
    let r = repair(&book, &o).unwrap();
    assert_eq!(
        (r.report.components_removed, r.report.faces_removed),
        (3, 3)
    );
    assert_eq!(counts(&r), [0, 0, 0]);
    assert_eq!(r.report.vertices_dropped, 5);
}

#[test]
fn a_fin_on_a_closed_surface_comes_off_and_the_surface_stays_closed() {
    let mut m = MeshData::from_surface(&generators::octahedron());
    let nv = m.positions.len() as u32;
    let [a, b] = [m.faces.face(0)[0], m.faces.face(0)[1]];
    m.positions.push([3.0, 3.0, 3.0]);
    m.faces.push(&[a, b, nv]);
    let r = fix(&m);
    check_maps(&m, &r);
    assert_eq!(
        (r.report.non_manifold_edges, r.report.vertices_duplicated),
        (1, 2)
    );
    assert_eq!(counts(&r), [6 + 3, 9, 2]);
    let s = surface(&r);
    assert_eq!(s.boundary_loops().len(), 1, "only the fin has a boundary");
    assert_eq!(s.euler_characteristic(), 2 + 1);
    let o = RepairOptions {
        min_component_faces: 2,
        ..RepairOptions::default()
    };
    let r = repair(&m, &o).unwrap();
    check_maps(&m, &r);
    assert_eq!(r.report.components_removed, 1);
    assert_eq!(counts(&r), [6, 8, 1]);
    assert_eq!(surface(&r).boundary_loops().len(), 0);
    assert_eq!(r.report.vertices_dropped, 1);
}

#[test]
fn two_cones_on_one_apex_are_split_at_the_apex() {
    // apex 0; cone A over ring 1..=4 above, cone B over ring 5..=8 below
    let mut p = vec![[0.0, 0.0, 0.0]];
    for z in [1.0, -1.0] {
        for k in 0..4 {
            let t = std::f64::consts::FRAC_PI_2 * k as f64;
            p.push([t.cos(), t.sin(), z]);
        }
    }
    let mut t = Vec::new();
    for base in [1u32, 5] {
        for k in 0..4 {
            t.push([0, base + k, base + (k + 1) % 4]);
        }
    }
    let bowtie = tris(p, &t);
    assert!(matches!(
        SurfaceMesh::new(9, &bowtie.faces),
        Err(ComplexError::NonManifoldVertex { vertex: 0, fans: 2 })
    ));
    let r = fix(&bowtie);
    check_maps(&bowtie, &r);
    let rep = &r.report;
    assert_eq!(
        (
            rep.non_manifold_edges,
            rep.non_manifold_vertices,
            rep.vertices_duplicated
        ),
        (0, 1, 1)
    );
    assert_eq!(counts(&r), [10, 8, 2]);
    assert_eq!(r.vertex_map[0], vec![0, 1]);
    assert_eq!(r.vertex_source[..3], [0, 0, 1]);
    assert_eq!(surface(&r).boundary_loops().len(), 2);
}

#[test]
fn flipped_faces_of_a_sphere_are_turned_back() {
    let sphere = generators::icosphere(1).unwrap();
    let clean = MeshData::from_surface(&sphere);
    let flips = [0usize, 30, 31, 62]; // face 0, where the search starts, among them
    let mut m = clean.clone();
    let mut faces = FaceList::new();
    for (f, face) in clean.faces.iter().enumerate() {
        let mut v = face.to_vec();
        if flips.contains(&f) {
            v.reverse();
        }
        faces.push(&v);
    }
    m.faces = faces;
    assert!(matches!(
        SurfaceMesh::new(m.positions.len(), &m.faces),
        Err(ComplexError::InconsistentOrientation { .. })
    ));
    let r = fix(&m);
    check_maps(&m, &r);
    assert_eq!(r.report.faces_flipped, flips.len());
    assert_eq!(r.mesh.positions, clean.positions);
    assert_eq!(
        r.vertex_source,
        (0..clean.positions.len() as u32).collect::<Vec<_>>()
    );
    // the orientation of the clean sphere, cycle for cycle
    for (f, face) in r.mesh.faces.iter().enumerate() {
        let c = clean.faces.face(f);
        assert!(
            (0..3).any(|k| (0..3).all(|j| face[j] == c[(j + k) % 3])),
            "face {f}"
        );
    }
    // flipping the majority: the minority, here the input's, is reversed
    let all_but: Vec<[u32; 3]> = clean
        .faces
        .iter()
        .enumerate()
        .map(|(f, v)| {
            if flips.contains(&f) {
                [v[0], v[1], v[2]]
            } else {
                [v[0], v[2], v[1]]
            }
        })
        .collect();
    let m = tris(clean.positions.clone(), &all_but);
    let r = fix(&m);
    check_maps(&m, &r);
    assert_eq!(r.report.faces_flipped, flips.len());
}

#[test]
fn a_moebius_band_is_reported_not_oriented() {
    let m = MeshData::from_surface(&generators::mobius_strip(12, 3).unwrap());
    let r = fix(&m);
    check_maps(&m, &r);
    assert_eq!(r.report.non_orientable_components, 1);
    assert_eq!(r.report.faces_flipped, 0);
    assert_eq!(r.mesh.faces, m.faces);
    assert!(!surface(&r).is_orientable());
}

#[test]
fn degenerate_and_duplicate_faces_are_dropped() {
    let p = vec![
        [0.0, 0.0, 0.0],
        [1.0, 0.0, 0.0],
        [1.0, 1.0, 0.0],
        [0.0, 1.0, 0.0],
    ];
    let m = tris(
        p,
        &[
            [0, 1, 2],
            [2, 1, 0],
            [0, 0, 3],
            [0, 2, 3],
            [1, 2, 1],
            [1, 2, 0],
            [3, 0, 2],
        ],
    );
    let r = fix(&m);
    check_maps(&m, &r);
    assert_eq!(
        (r.report.degenerate_faces, r.report.duplicate_faces),
        (2, 3)
    );
    assert_eq!(r.face_map, vec![Some(0), Some(3)]);
    assert_eq!(counts(&r), [4, 2, 1]);
    surface(&r);
    // a polygon repeating a vertex, and a quad repeating a quad rotated
    let mut q = MeshData::new(
        vec![
            [0.0; 3],
            [1.0, 0.0, 0.0],
            [1.0, 1.0, 0.0],
            [0.0, 1.0, 0.0],
            [2.0, 0.5, 0.0],
        ],
        FaceList::from_polygons(&[vec![0, 1, 2, 3], vec![2, 3, 0, 1], vec![1, 4, 2, 4, 3]]),
    );
    q.face_colors = Some(vec![[1, 0, 0], [0, 1, 0], [0, 0, 1]]);
    let r = fix(&q);
    check_maps(&q, &r);
    assert_eq!(
        (r.report.degenerate_faces, r.report.duplicate_faces),
        (1, 1)
    );
    assert_eq!(r.mesh.face_colors, Some(vec![[1, 0, 0]]));
    assert_eq!(r.report.vertices_dropped, 1);
}

#[test]
fn zero_area_faces_are_counted_and_kept() {
    // a sliver with three collinear corners next to a proper triangle
    let m = tris(
        vec![[0.0; 3], [1.0, 0.0, 0.0], [2.0, 0.0, 0.0], [1.0, 1.0, 0.0]],
        &[[0, 1, 2], [0, 2, 3]],
    );
    let r = fix(&m);
    assert_eq!(r.report.zero_area_faces, 1);
    assert_eq!(r.mesh.faces.len(), 2);
}

/// The octahedron without its two faces on the edge (+z, +y): a hole of 4 edges.
fn octahedron_with_a_square_hole() -> (MeshData, usize) {
    let oct = MeshData::from_surface(&generators::octahedron());
    let p = &oct.positions;
    let find = |q: [f64; 3]| p.iter().position(|x| *x == q).unwrap() as u32;
    let (z, y) = (find([0.0, 0.0, 1.0]), find([0.0, 1.0, 0.0]));
    let mut faces = FaceList::new();
    let mut removed = 0;
    for f in oct.faces.iter() {
        if f.contains(&z) && f.contains(&y) {
            removed += 1;
        } else {
            faces.push(f);
        }
    }
    assert_eq!(removed, 2);
    (MeshData::new(oct.positions.clone(), faces), 6)
}

#[test]
fn a_hole_of_four_edges_is_filled_with_four_and_not_with_three() {
    let (m, n_faces) = octahedron_with_a_square_hole();
    let mut o = RepairOptions {
        fill_holes: 3,
        ..RepairOptions::default()
    };
    let r = repair(&m, &o).unwrap();
    check_maps(&m, &r);
    assert_eq!((r.report.holes_filled, r.report.holes_not_filled), (0, 0));
    assert_eq!(surface(&r).boundary_loops().len(), 1);
    o.fill_holes = 4;
    let r = repair(&m, &o).unwrap();
    check_maps(&m, &r);
    assert_eq!((r.report.holes_filled, r.report.faces_added), (1, 2));
    assert_eq!(r.mesh.faces.len(), n_faces + 2);
    assert_eq!(&r.face_map[n_faces..], &[None, None]);
    let s = surface(&r);
    assert_eq!(s.boundary_loops().len(), 0);
    assert_eq!(s.euler_characteristic(), 2);
    assert!(s.is_orientable());
    assert_eq!(
        r.report.faces_flipped, 0,
        "the filled faces follow the hole's orientation"
    );
    assert_eq!(r.mesh.positions, m.positions, "no vertex added");
}

#[test]
fn a_fill_never_repeats_an_edge() {
    // the square [0, 1, 2, 3] made of two triangles: its boundary loop has the diagonal
    // (0, 2) inside, so the fan must come from 1 or 3
    let m = tris(
        vec![[0.0; 3], [1.0, 0.0, 0.0], [1.0, 1.0, 0.0], [0.0, 1.0, 0.0]],
        &[[0, 1, 2], [0, 2, 3]],
    );
    let mut o = RepairOptions {
        fill_holes: 4,
        ..RepairOptions::default()
    };
    let r = repair(&m, &o).unwrap();
    check_maps(&m, &r);
    assert_eq!(r.report.holes_filled, 1);
    let mut added: Vec<Vec<u32>> = r
        .mesh
        .faces
        .iter()
        .skip(2)
        .map(|f| {
            let mut f = f.to_vec();
            f.sort_unstable();
            f
        })
        .collect();
    added.sort();
    assert_eq!(added, vec![vec![0, 1, 3], vec![1, 2, 3]]);
    assert_eq!(surface(&r).euler_characteristic(), 2);
    // a lone triangle's boundary is not filled (that would repeat the triangle)
    let t = tris(
        vec![[0.0; 3], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]],
        &[[0, 1, 2]],
    );
    o.fill_holes = 3;
    let r = repair(&t, &o).unwrap();
    assert_eq!((r.report.holes_filled, r.report.holes_not_filled), (0, 1));
    assert_eq!(r.mesh.faces.len(), 1);
}

#[test]
fn welding_joins_within_the_tolerance_and_not_beyond() {
    // two triangles meant to share the edge (1, 2); the second has its own copies 3, 4 of
    // those vertices, off by 1e-6 of the diagonal
    let d = 1e-6 * 2f64.sqrt();
    let m = tris(
        vec![
            [0.0, 0.0, 0.0],
            [1.0, 0.0, 0.0],
            [0.0, 1.0, 0.0],
            [1.0 + d, 0.0, 0.0],
            [0.0, 1.0 - d, 0.0],
            [1.0, 1.0, 0.0],
        ],
        &[[0, 1, 2], [4, 3, 5]],
    );
    let mut o = RepairOptions {
        weld: Some(2e-6),
        ..RepairOptions::default()
    };
    let r = repair(&m, &o).unwrap();
    check_maps(&m, &r);
    assert_eq!(r.report.vertices_welded, 2);
    assert_eq!(counts(&r), [4, 2, 1]);
    assert_eq!(r.vertex_map[3], r.vertex_map[1]);
    assert_eq!(
        r.mesh.positions[r.vertex_map[3][0] as usize],
        [1.0, 0.0, 0.0]
    );
    assert_eq!(surface(&r).boundary_loops()[0].edges.len(), 4);
    for w in [None, Some(0.0), Some(0.5e-6)] {
        o.weld = w;
        let r = repair(&m, &o).unwrap();
        assert_eq!(r.report.vertices_welded, 0, "{w:?}");
        assert_eq!(counts(&r), [6, 2, 2]);
    }
    // exact duplicates only with 0, and -0 equals 0
    let e = tris(
        vec![[0.0; 3], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [-0.0, 0.0, 0.0]],
        &[[0, 1, 2], [3, 2, 1]],
    );
    o.weld = Some(0.0);
    let r = repair(&e, &o).unwrap();
    assert_eq!(r.report.vertices_welded, 1);
    assert_eq!(r.report.duplicate_faces, 1);
}

#[test]
fn welding_does_not_chain() {
    // points 0.6 apart with a tolerance of 1: 0 takes 0.6, 1.2 starts its own cluster
    let p: Vec<[f64; 3]> = (0..4).map(|i| [0.6 * i as f64, 0.0, 0.0]).collect();
    assert_eq!(weld::weld(&p, 1.0), vec![0, 0, 2, 2]);
    assert_eq!(weld::weld(&p, 0.5), vec![0, 1, 2, 3]);
    assert_eq!(weld::weld(&p, 2.0), vec![0, 0, 0, 0]);
    // the diagonal of huge coordinates does not overflow
    let big = [[1e200, 0.0, 0.0], [-1e200, 0.0, 0.0], [-1e200, 1e184, 0.0]];
    let (_, diag) = weld::bounds(&big);
    assert!((diag / 2e200 - 1.0).abs() < 1e-12, "{diag}");
    assert_eq!(weld::weld(&big, 1e-12 * diag), vec![0, 1, 1]);
}

#[test]
fn attributes_follow_their_vertices_and_faces() {
    let (mut m, _) = octahedron_with_a_square_hole();
    let nv = m.positions.len();
    m.vertex_colors = Some((0..nv).map(|v| [v as u8, 0, 0]).collect());
    m.vertex_attributes = vec![Attribute::new("q", (0..nv).map(|v| v as f64).collect())];
    let nf = m.faces.len();
    m.face_attributes = vec![Attribute::new("id", (0..nf).map(|f| f as f64).collect())];
    m.positions.push([9.0; 3]); // unreferenced
    m.vertex_colors.as_mut().unwrap().push([99, 0, 0]);
    m.vertex_attributes[0].values.push(99.0);
    let o = RepairOptions {
        fill_holes: 4,
        ..RepairOptions::default()
    };
    let r = repair(&m, &o).unwrap();
    check_maps(&m, &r);
    r.mesh.validate().unwrap();
    for (n, &s) in r.vertex_source.iter().enumerate() {
        assert_eq!(r.mesh.vertex_colors.as_ref().unwrap()[n], [s as u8, 0, 0]);
        assert_eq!(r.mesh.vertex_attributes[0].values[n], s as f64);
    }
    let ids = &r.mesh.face_attributes[0].values;
    for (f, m) in r.face_map.iter().enumerate() {
        if let Some(g) = m {
            assert_eq!(ids[f], *g as f64);
        }
    }
    assert_eq!(r.report.vertices_dropped, 1);
}

#[test]
fn bad_input_is_refused() {
    let m = tris(
        vec![[0.0; 3], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]],
        &[[0, 1, 2]],
    );
    for w in [-1e-3, f64::NAN, f64::INFINITY] {
        let o = RepairOptions {
            weld: Some(w),
            ..RepairOptions::default()
        };
        assert!(matches!(
            repair(&m, &o),
            Err(IoError::Complex(ComplexError::InvalidParameter {
                name: "weld",
                ..
            }))
        ));
    }
    let mut t = m.clone();
    t.tets.push([0, 1, 2, 0]);
    assert!(matches!(
        repair(&t, &RepairOptions::default()),
        Err(IoError::Unsupported { .. })
    ));
    let mut bad = m.clone();
    bad.faces.push(&[0, 1, 5]);
    assert!(matches!(
        repair(&bad, &RepairOptions::default()),
        Err(IoError::Complex(ComplexError::IndexOutOfRange {
            cell: 1,
            vertex: 5,
            ..
        }))
    ));
}

/// The workspace's 64-bit LCG (Knuth's MMIX constants), its top 31 bits modulo `n`.
struct Lcg(crate::random::Lcg64);
impl Lcg {
    fn below(&mut self, n: usize) -> usize {
        ((self.0.next_u64() >> 33) as usize) % n
    }
}

/// What [`dirty_scan`] broke, to compare with the report.
#[derive(Debug, Default)]
struct Damage {
    flipped: usize,
    fins: usize,
    cones: usize,
    holes: usize,
    duplicates: usize,
    degenerate: usize,
    faces_added_by_filling: usize,
}

/// A torus of 2·n_major·n_minor triangles made dirty as a scan is: faces flipped, fins glued
/// on edges (non-manifold edges), little tetrahedra touching it at one vertex (non-manifold
/// vertices), single faces and pairs of faces punched out (holes of 3 and 4 edges), faces
/// repeated (some reversed), degenerate faces and unreferenced vertices. Every defect sits in
/// its own band of rows, spaced out, so that the damage can be counted.
fn dirty_scan(n_major: usize, n_minor: usize, seed: u64) -> (MeshData, Damage) {
    let torus = generators::torus(3.0, 1.0, n_major, n_minor).unwrap();
    let clean = MeshData::from_surface(&torus);
    let n = n_minor;
    let mut rng = Lcg(crate::random::Lcg64::new(seed));
    let mut positions = clean.positions.clone();
    let mut faces: Vec<Vec<u32>> = clean.faces.iter().map(<[u32]>::to_vec).collect();
    let mut remove = vec![false; faces.len()];
    let mut extra: Vec<Vec<u32>> = Vec::new();
    let mut d = Damage::default();
    // faces 2(j + n i) and 2(j + n i) + 1 lie in row i of squares
    let sq = |i: usize, j: usize| 2 * (j + n * i);
    for i in (0..n_major.saturating_sub(8)).step_by(10) {
        for j in (0..n.saturating_sub(4)).step_by(5) {
            let jj = j + rng.below(2);
            match rng.below(6) {
                0 => {
                    faces[sq(i, jj)].reverse();
                    d.flipped += 1;
                }
                1 => {
                    let f = &faces[sq(i + 2, jj)];
                    let (a, b) = (f[0], f[1]);
                    let mid: [f64; 3] = std::array::from_fn(|k| {
                        0.5 * (positions[a as usize][k] + positions[b as usize][k]) + 0.3
                    });
                    positions.push(mid);
                    extra.push(vec![a, b, positions.len() as u32 - 1]);
                    d.fins += 1;
                }
                2 => {
                    let v = faces[sq(i + 4, jj)][0];
                    let p = positions[v as usize];
                    let k = positions.len() as u32;
                    for off in [[0.2, 0.0, 0.0], [0.0, 0.2, 0.0], [0.0, 0.0, 0.2]] {
                        positions.push(std::array::from_fn(|c| p[c] + 0.1 + off[c]));
                    }
                    for t in [
                        [v, k, k + 1],
                        [v, k + 1, k + 2],
                        [v, k + 2, k],
                        [k, k + 2, k + 1],
                    ] {
                        extra.push(t.to_vec());
                    }
                    d.cones += 1;
                }
                3 => {
                    remove[sq(i + 6, jj)] = true;
                    if rng.below(2) == 0 {
                        remove[sq(i + 6, jj) + 1] = true;
                        d.faces_added_by_filling += 2;
                    } else {
                        d.faces_added_by_filling += 1;
                    }
                    d.holes += 1;
                }
                4 => {
                    let mut f = faces[sq(i + 8, jj)].clone();
                    if rng.below(2) == 0 {
                        f.reverse();
                    }
                    extra.push(f);
                    d.duplicates += 1;
                }
                _ => {
                    let f = &faces[sq(i + 8, jj) + 1];
                    extra.push(vec![f[0], f[1], f[0]]);
                    d.degenerate += 1;
                }
            }
        }
    }
    positions.push([50.0, 50.0, 50.0]); // unreferenced
    let mut out = FaceList::new();
    for (f, face) in faces.iter().enumerate() {
        if !remove[f] {
            out.push(face);
        }
    }
    // the extra faces interleaved at random places would change nothing: append them
    for f in &extra {
        out.push(f);
    }
    (MeshData::new(positions, out), d)
}

#[test]
fn a_dirty_scan_is_repaired_and_every_defect_counted() {
    for seed in 1..4 {
        let (m, d) = dirty_scan(60, 30, seed);
        assert!(SurfaceMesh::new(m.positions.len(), &m.faces).is_err());
        let o = RepairOptions {
            fill_holes: 4,
            ..RepairOptions::default()
        };
        let r = repair(&m, &o).unwrap();
        check_maps(&m, &r);
        let rep = &r.report;
        assert_eq!(rep.faces_flipped, d.flipped, "{d:?}");
        assert_eq!(rep.non_manifold_edges, d.fins);
        assert_eq!(rep.non_manifold_vertices, d.cones);
        assert_eq!(rep.vertices_duplicated, 2 * d.fins + d.cones);
        assert_eq!(rep.duplicate_faces, d.duplicates);
        assert_eq!(rep.degenerate_faces, d.degenerate);
        assert_eq!(rep.holes_filled, d.holes);
        // the fins' boundaries are 3-loops of lone triangles: left open
        assert_eq!(rep.holes_not_filled, d.fins);
        assert_eq!(rep.faces_added, d.faces_added_by_filling);
        assert_eq!(rep.components, 1 + d.fins + d.cones);
        assert_eq!(rep.vertices_dropped, 1);
        let s = surface(&r);
        assert!(s.is_orientable());
        assert_eq!(s.boundary_loops().len(), d.fins);
        // the torus component is closed again: χ = 0 + 1 per fin + 2 per tetrahedron
        assert_eq!(s.euler_characteristic(), (d.fins + 2 * d.cones) as i64);
        // a second repair has nothing left to do
        let again = repair(&r.mesh, &o).unwrap();
        assert_eq!(again.mesh, r.mesh);
        let mut clean = RepairReport {
            components: rep.components,
            holes_not_filled: rep.holes_not_filled,
            ..RepairReport::default()
        };
        clean.zero_area_faces = rep.zero_area_faces;
        assert_eq!(again.report, clean);
    }
}

#[test]
fn a_100k_triangle_scan_is_repaired() {
    let (m, d) = dirty_scan(250, 200, 7);
    assert!(m.faces.len() >= 100_000);
    let t = std::time::Instant::now();
    let r = repair(&m, &RepairOptions::default()).unwrap();
    let secs = t.elapsed().as_secs_f64();
    eprintln!("repair of {} faces: {secs:.3} s", m.faces.len());
    assert_eq!(r.report.non_manifold_edges, d.fins);
    surface(&r);
}

/// Random dirty meshes: triangles (and a few quads) over a small pool of vertices, some
/// positions repeated (for welding), faces in random orientation.
fn soup() -> impl Strategy<Value = (MeshData, RepairOptions)> {
    (
        3usize..12,
        proptest::collection::vec((0u32..12, 0u32..12, 0u32..12, 0u32..16), 1..40),
    )
        .prop_flat_map(|(nv, faces)| {
            let pos = proptest::collection::vec((0u8..3, 0u8..3, 0u8..3), nv);
            let opts = (0u8..3, 0usize..4, 0usize..7);
            (Just((nv, faces)), pos, opts)
        })
        .prop_map(|((nv, raw), pos, (weld, min, fill))| {
            let positions = pos
                .iter()
                .map(|&(x, y, z)| [x as f64, y as f64, z as f64])
                .collect();
            let nv = nv as u32;
            let mut faces = FaceList::new();
            for (a, b, c, d) in raw {
                if d < 3 {
                    faces.push(&[a % nv, b % nv, c % nv, (a + b + d) % nv]);
                } else {
                    faces.push(&[a % nv, b % nv, c % nv]);
                }
            }
            let o = RepairOptions {
                weld: [None, Some(0.0), Some(0.3)][weld as usize],
                min_component_faces: min,
                fill_holes: fill,
            };
            (MeshData::new(positions, faces), o)
        })
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 600, failure_persistence: None, ..ProptestConfig::default() })]

    #[test]
    fn any_soup_becomes_a_surface((m, o) in soup()) {
        let r = repair(&m, &o).unwrap();
        check_maps(&m, &r);
        if !r.mesh.faces.is_empty() {
            let s = surface(&r);
            prop_assert_eq!(s.connected_components().count, r.report.components);
        }
        // the face count adds up
        let rep = &r.report;
        prop_assert_eq!(
            r.mesh.faces.len() + rep.degenerate_faces + rep.duplicate_faces + rep.faces_removed,
            m.faces.len() + rep.faces_added
        );
        // nothing left to do the second time (without welding: a weld tolerance is relative
        // to a bounding box that may have shrunk)
        if !r.mesh.faces.is_empty() {
            let mut o2 = o.clone();
            o2.weld = None;
            let again = repair(&r.mesh, &o2).unwrap();
            prop_assert_eq!(again.report.degenerate_faces + again.report.duplicate_faces, 0);
            prop_assert_eq!(again.report.non_manifold_edges + again.report.vertices_duplicated, 0);
            prop_assert_eq!(again.report.faces_flipped + again.report.components_removed, 0);
        }
    }
}
