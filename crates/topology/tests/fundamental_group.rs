//! Presentations of π₁ (`fundamental_group`): generator and relation counts and lengths on
//! every surface type, the abelianisation against H₁ from `homology` (torsion included), and
//! the relation against the word read independently along the boundary of the cut-open disk
//! of `cut_graph` / `cut_mesh`.

use stokes_complex::{CellComplex, SurfaceMesh, generators};
use stokes_topology::fundamental_group::reduce;
use stokes_topology::{
    FundamentalGroup, TopologyError, Word, cut_graph, cut_mesh, fundamental_group, homology,
    tree_cotree,
};

/// The checks every presentation passes; returns it.
fn check(mesh: &SurfaceMesh, base: usize) -> FundamentalGroup {
    let pi = fundamental_group(mesh, base).unwrap();
    let m = pi.num_generators();
    assert_eq!(pi.loops.len(), m);
    for (l, &e) in pi.loops.iter().zip(&pi.generator_edges) {
        l.validate(mesh).unwrap();
        assert_eq!((l.vertices[0], *l.vertices.last().unwrap()), (base, base));
        assert!(
            l.edges.contains(&(e, 1)),
            "loop does not cross its edge forward"
        );
    }
    for r in &pi.relations {
        assert!(!r.is_empty());
        assert_eq!(&reduce(r), r, "relation not freely and cyclically reduced");
        assert!(r.iter().all(|&(g, e)| g < m && e.abs() == 1));
    }
    // the abelianisation is H₁ (connected surfaces here)
    let h = homology(mesh).unwrap();
    assert_eq!(h.betti[0], 1, "the test surfaces are connected");
    let ab = pi.abelianisation().unwrap();
    assert_eq!(
        (ab.rank, ab.torsion.clone()),
        (h.betti[1], h.torsion[1].clone())
    );
    let chi = mesh.euler_characteristic();
    if mesh.boundary_loops().is_empty() {
        // a closed surface: 2 − χ generators, one relation using each twice (none on S²)
        assert_eq!(m as i64, 2 - chi);
        if m > 0 {
            assert_eq!(pi.relations.len(), 1);
            let r = &pi.relations[0];
            assert_eq!(r.len(), 2 * m);
            for g in 0..m {
                assert_eq!(r.iter().filter(|l| l.0 == g).count(), 2, "generator {g}");
            }
        } else {
            assert!(pi.relations.is_empty());
        }
        if base == 0 {
            assert_eq!(pi.relations, cut_disk_relations(mesh, &pi));
        }
    } else {
        // with boundary: free of rank 1 − χ
        assert_eq!(m as i64, 1 - chi);
        assert!(pi.relations.is_empty());
    }
    pi
}

/// The relation read along the boundary of the cut-open disk of `cut_graph` (built from the
/// same breadth-first tree-cotree when the base is vertex 0): every cut-mesh boundary edge
/// mapped back to its original edge, leftover edges as generators, tree edges dropped; then
/// reduced and written in the normal form (least rotation of the word or its inverse).
fn cut_disk_relations(mesh: &SurfaceMesh, pi: &FundamentalGroup) -> Vec<Word> {
    let tc = tree_cotree(mesh).unwrap();
    assert_eq!(tc.leftover_edges(), pi.generator_edges.as_slice());
    let cut = cut_mesh(mesh, &cut_graph(mesh).unwrap()).unwrap();
    let loops = cut.mesh.boundary_loops();
    assert_eq!(loops.len(), 1, "the cut mesh is a disk");
    let mut word = Vec::new();
    for (&v, &e) in loops[0].vertices.iter().zip(&loops[0].edges) {
        let orig = cut.edge_origin[e];
        if let Some(g) = pi.generator_edges.iter().position(|&x| x == orig) {
            let tail = cut.vertex_origin[v as usize] as u32;
            word.push((
                g,
                if tail == mesh.edge_vertices(orig)[0] {
                    1
                } else {
                    -1
                },
            ));
        }
    }
    let r = reduce(&word);
    if r.is_empty() {
        return Vec::new();
    }
    let inv: Word = r.iter().rev().map(|&(g, e)| (g, -e)).collect();
    let key = |w: &Word| w.iter().map(|l| (l.0, -l.1)).collect::<Vec<_>>();
    let best = [r.clone(), inv]
        .into_iter()
        .flat_map(|w| {
            (0..w.len())
                .map(|s| w[s..].iter().chain(&w[..s]).copied().collect::<Word>())
                .collect::<Vec<_>>()
        })
        .min_by_key(key)
        .unwrap();
    vec![best]
}

#[test]
fn torus_is_a_commutator() {
    let t = generators::torus(2.0, 0.6, 12, 6).unwrap();
    for base in [0, 5, 40] {
        let pi = check(&t, base);
        assert_eq!(pi.num_generators(), 2);
        assert_eq!(pi.relations, vec![vec![(0, 1), (1, 1), (0, -1), (1, -1)]]);
    }
}

#[test]
fn higher_genus_relation_length() {
    for g in 2..=4 {
        let s = generators::genus_surface(g, 1).unwrap();
        let pi = check(&s, 0);
        assert_eq!(pi.num_generators(), 2 * g);
        assert_eq!(pi.relations[0].len(), 4 * g);
        // orientable: each generator appears once with each exponent
        for i in 0..2 * g {
            let sum: i32 = pi.relations[0]
                .iter()
                .filter(|l| l.0 == i)
                .map(|l| l.1 as i32)
                .sum();
            assert_eq!(sum, 0);
        }
        check(&s, s.num_vertices() / 2);
    }
}

#[test]
fn klein_bottle_and_projective_plane() {
    let k = generators::klein_bottle(8, 6).unwrap();
    let pi = check(&k, 0);
    assert_eq!((pi.num_generators(), pi.relations[0].len()), (2, 4));
    // one generator with exponent sum ±2, the other 0: a b a b⁻¹ up to naming
    let mut sums: Vec<i32> = (0..2)
        .map(|g| {
            pi.relations[0]
                .iter()
                .filter(|l| l.0 == g)
                .map(|l| l.1 as i32)
                .sum::<i32>()
                .abs()
        })
        .collect();
    sums.sort_unstable();
    assert_eq!(sums, vec![0, 2]);
    assert_eq!(pi.abelianisation().unwrap().torsion, vec![2]);
    check(&k, 17);
    for sub in 0..3 {
        let p = generators::projective_plane(sub).unwrap();
        let pi = check(&p, 0);
        assert_eq!(pi.relations, vec![vec![(0, 1), (0, 1)]]);
        let ab = pi.abelianisation().unwrap();
        assert_eq!((ab.rank, ab.torsion), (0, vec![2]));
    }
}

#[test]
fn sphere_is_simply_connected() {
    for s in [generators::icosphere(2).unwrap(), generators::octahedron()] {
        let pi = check(&s, 0);
        assert_eq!(pi.num_generators(), 0);
        assert!(pi.relations.is_empty());
    }
}

/// A 7 × 3 grid of squares (two triangles each) without the squares (2, 1) and (4, 1): a
/// disk with two holes.
fn disk_with_two_holes() -> SurfaceMesh {
    let (nx, ny) = (7u32, 3u32);
    let id = |i: u32, j: u32| i + (nx + 1) * j;
    let mut tris = Vec::new();
    for j in 0..ny {
        for i in 0..nx {
            if j == 1 && (i == 2 || i == 4) {
                continue;
            }
            let (a, b, c, d) = (id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1));
            tris.push([a, b, c]);
            tris.push([a, c, d]);
        }
    }
    SurfaceMesh::from_triangles(((nx + 1) * (ny + 1)) as usize, &tris).unwrap()
}

#[test]
fn bounded_surfaces_are_free() {
    let d = disk_with_two_holes();
    assert_eq!(d.boundary_loops().len(), 3);
    assert_eq!(check(&d, 0).num_generators(), 2);
    assert_eq!(
        check(&generators::disk(3, 8).unwrap(), 0).num_generators(),
        0
    );
    assert_eq!(
        check(&generators::annulus(0.5, 1.0, 2, 12).unwrap(), 3).num_generators(),
        1
    );
    // the Möbius strip: free on one generator (its core), H₁ = Z
    assert_eq!(
        check(&generators::mobius_strip(12, 2).unwrap(), 0).num_generators(),
        1
    );
}

#[test]
fn the_base_component_only() {
    // a torus and a projective plane side by side: π₁ of the component of the base
    let t = generators::torus(2.0, 0.6, 8, 6).unwrap();
    let p = generators::projective_plane(1).unwrap();
    let nt = t.num_vertices() as u32;
    let mut tris: Vec<[u32; 3]> = t.triangles().unwrap();
    tris.extend(p.triangles().unwrap().iter().map(|f| f.map(|v| v + nt)));
    let both = SurfaceMesh::from_triangles(t.num_vertices() + p.num_vertices(), &tris).unwrap();
    let a = fundamental_group(&both, 0).unwrap();
    assert_eq!(a.relations, vec![vec![(0, 1), (1, 1), (0, -1), (1, -1)]]);
    let b = fundamental_group(&both, nt as usize + 1).unwrap();
    assert_eq!(b.relations, vec![vec![(0, 1), (0, 1)]]);
    assert!(b.loops.iter().all(|l| l.vertices[0] == nt as usize + 1));
}

#[test]
fn bad_base_points() {
    let t = generators::torus(2.0, 0.6, 8, 6).unwrap();
    let e = fundamental_group(&t, 1000).unwrap_err();
    assert!(
        matches!(e, TopologyError::VertexOutOfRange { vertex: 1000, .. }),
        "{e}"
    );
    let lonely = SurfaceMesh::from_triangles(4, &[[0, 1, 2]]).unwrap();
    let e = fundamental_group(&lonely, 3).unwrap_err();
    assert!(
        matches!(e, TopologyError::UnreferencedVertex { vertex: 3 }),
        "{e}"
    );
}
