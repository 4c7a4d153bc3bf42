use super::closed::icosphere_parts;
use super::nonorientable::boy;
use super::*;
use crate::{
    Adjacency, BinaryVolume, CellComplex, DigitalSurface, Embedding, check_boundary_of_boundary,
};
use std::f64::consts::{PI, TAU};

fn dot(a: [f64; 3], b: [f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

fn centroid<E: Embedding>(m: &E, f: usize) -> [f64; 3] {
    let vs = m.cell_vertices(2, f);
    let mut c = [0.0; 3];
    for &v in &vs {
        let p = m.vertex_position(v as usize);
        for k in 0..3 {
            c[k] += p[k] / vs.len() as f64;
        }
    }
    c
}

/// The volume enclosed by a closed triangle surface (divergence theorem): positive when the
/// normals point outward.
fn enclosed_volume<E: Embedding>(m: &E) -> f64 {
    (0..m.num_cells(2))
        .map(|f| dot(centroid(m, f), m.face_vector_area(f)))
        .sum::<f64>()
        / 3.0
}

fn total_vector_area<E: Embedding>(m: &E) -> [f64; 3] {
    let mut a = [0.0; 3];
    for f in 0..m.num_cells(2) {
        let v = m.face_vector_area(f);
        for k in 0..3 {
            a[k] += v[k];
        }
    }
    a
}

/// The signed area of a loop of vertices in the (x, y) plane (shoelace formula).
fn signed_area<E: Embedding>(m: &E, vs: &[u32]) -> f64 {
    let mut a = 0.0;
    for i in 0..vs.len() {
        let p = m.vertex_position(vs[i] as usize);
        let q = m.vertex_position(vs[(i + 1) % vs.len()] as usize);
        a += 0.5 * (p[0] * q[1] - p[1] * q[0]);
    }
    a
}

fn max_edge_length<E: Embedding>(m: &E) -> f64 {
    (0..m.num_cells(1))
        .map(|e| m.edge_length(e))
        .fold(0.0, f64::max)
}

/// The topological invariants every generated surface must have.
fn check_surface(
    m: &Embedded<SurfaceMesh>,
    counts: &[usize],
    chi: i64,
    loops: usize,
    orientable: bool,
) {
    assert_eq!(m.cell_counts(), counts, "cell counts");
    assert_eq!(m.euler_characteristic(), chi, "Euler characteristic");
    assert_eq!(m.boundary_loops().len(), loops, "boundary loops");
    let o = m.orientation();
    assert_eq!(o.is_orientable(), orientable, "orientability (incidence)");
    assert_eq!(m.is_orientable(), orientable, "orientability (half-edges)");
    if orientable {
        assert!(o.is_consistent(), "stored orientation is coherent");
    }
    assert_eq!(m.connected_components().count, 1, "components");
    assert_eq!(o.num_components, 1, "face components");
    assert!(o.branching_facet.is_none());
    check_boundary_of_boundary(m).unwrap();
    m.check_face_areas(1e-12).unwrap();
    assert!(m.is_triangle_mesh());
    assert!(m.unreferenced_vertices().is_empty());
    // every edge in one or two faces, boundary edges exactly those in the loops
    let cof = m.coface_counts(1);
    assert!(cof.iter().all(|&c| c == 1 || c == 2));
    let in_loops: usize = m.boundary_loops().iter().map(|l| l.edges.len()).sum();
    assert_eq!(in_loops, cof.iter().filter(|&&c| c == 1).count());
}

/// The parameter an error blames.
fn blamed<T: std::fmt::Debug>(r: Result<T, ComplexError>) -> &'static str {
    match r {
        Err(ComplexError::InvalidParameter { name, .. }) => name,
        other => panic!("expected InvalidParameter, got {other:?}"),
    }
}

// ---------------------------------------------------------------- planar

#[test]
fn grid_counts_and_topology() {
    for (nx, ny) in [(1, 1), (4, 3), (7, 2), (10, 10), (1, 6)] {
        let g = grid(nx, ny, 2.0, 3.0).unwrap();
        let counts = [(nx + 1) * (ny + 1), 3 * nx * ny + nx + ny, 2 * nx * ny];
        check_surface(&g, &counts, 1, 1, true);
        let lp = &g.boundary_loops()[0];
        assert_eq!(lp.edges.len(), 2 * (nx + ny));
        // counter-clockwise, enclosing the rectangle
        assert!((signed_area(&g, &lp.vertices) - 6.0).abs() < 1e-12);
        // every normal +z, total area w·h
        for f in 0..g.num_faces() {
            let a = g.face_vector_area(f);
            assert!(a[2] > 0.0 && a[0] == 0.0 && a[1] == 0.0);
        }
        assert!((total_vector_area(&g)[2] - 6.0).abs() < 1e-12);
        // numbering
        assert_eq!(
            g.vertex_position(nx + (nx + 1) * ny),
            [2.0, 3.0, 0.0],
            "vertex (nx, ny)"
        );
        assert_eq!(g.vertex_position(1)[1], 0.0);
        assert_eq!(g.face_vertices(0), &[0, 1, nx as u32 + 2]);
        assert_eq!(g.face_vertices(1), &[0, nx as u32 + 2, nx as u32 + 1]);
    }
}

#[test]
fn grid_one_ring_is_counter_clockwise() {
    let (nx, ny) = (5, 4);
    let g = grid(nx, ny, 5.0, 4.0).unwrap();
    let v = |i: usize, j: usize| (i + (nx + 1) * j) as u32;
    for (i, j) in [(1, 1), (2, 2), (4, 3)] {
        let c = v(i, j) as usize;
        let ring = g.one_ring(c);
        assert_eq!(ring.len(), 6, "interior vertex ({i}, {j})");
        let want = [
            v(i + 1, j),
            v(i + 1, j + 1),
            v(i, j + 1),
            v(i - 1, j),
            v(i - 1, j - 1),
            v(i, j - 1),
        ];
        let k = ring.iter().position(|&x| x == want[0]).unwrap();
        let rotated: Vec<u32> = (0..6).map(|t| ring[(k + t) % 6]).collect();
        assert_eq!(rotated, want);
        // angles increase counter-clockwise, once around
        let p = g.vertex_position(c);
        let ang: Vec<f64> = ring
            .iter()
            .map(|&n| {
                let q = g.vertex_position(n as usize);
                (q[1] - p[1]).atan2(q[0] - p[0])
            })
            .collect();
        let mut total = 0.0;
        for t in 0..6 {
            let d = (ang[(t + 1) % 6] - ang[t]).rem_euclid(TAU);
            assert!(d > 0.0 && d < PI, "step {t} of the ring turns by {d}");
            total += d;
        }
        assert!((total - TAU).abs() < 1e-9);
    }
}

#[test]
fn disk_counts_and_orientation() {
    for (r, s) in [(1, 3), (1, 8), (3, 6), (5, 16), (2, 3)] {
        let d = disk(r, s).unwrap();
        check_surface(
            &d,
            &[1 + r * s, (3 * r - 1) * s, (2 * r - 1) * s],
            1,
            1,
            true,
        );
        let lp = &d.boundary_loops()[0];
        assert_eq!(lp.edges.len(), s);
        // the outer ring, counter-clockwise
        let polygon = 0.5 * s as f64 * (TAU / s as f64).sin();
        let a = signed_area(&d, &lp.vertices);
        assert!(a > 0.0, "boundary loop runs counter-clockwise");
        assert!((a - polygon).abs() < 1e-12);
        for &v in &lp.vertices {
            let p = d.vertex_position(v as usize);
            assert!((p[0].hypot(p[1]) - 1.0).abs() < 1e-12);
        }
        for f in 0..d.num_faces() {
            assert!(d.face_vector_area(f)[2] > 0.0);
        }
        assert!((total_vector_area(&d)[2] - polygon).abs() < 1e-12);
        // the centre's one-ring is the first ring, counter-clockwise
        let ring0: Vec<u32> = (1..=s as u32).collect();
        let ring = d.one_ring(0);
        let k = ring.iter().position(|&x| x == 1).unwrap();
        let rotated: Vec<u32> = (0..s).map(|t| ring[(k + t) % s]).collect();
        assert_eq!(rotated, ring0);
    }
}

#[test]
fn annulus_counts_and_loops() {
    for (nr, na) in [(1, 3), (1, 10), (3, 8), (4, 17)] {
        let a = annulus(0.5, 2.0, nr, na).unwrap();
        check_surface(
            &a,
            &[(nr + 1) * na, (3 * nr + 1) * na, 2 * nr * na],
            0,
            2,
            true,
        );
        let loops = a.boundary_loops();
        assert!(loops.iter().all(|l| l.edges.len() == na));
        let poly = |r: f64| 0.5 * na as f64 * r * r * (TAU / na as f64).sin();
        let mut areas: Vec<f64> = loops.iter().map(|l| signed_area(&a, &l.vertices)).collect();
        areas.sort_by(f64::total_cmp);
        // the inner loop clockwise, the outer counter-clockwise (surface on the left)
        assert!((areas[0] + poly(0.5)).abs() < 1e-12);
        assert!((areas[1] - poly(2.0)).abs() < 1e-12);
        assert!((total_vector_area(&a)[2] - (poly(2.0) - poly(0.5))).abs() < 1e-12);
        for f in 0..a.num_faces() {
            assert!(a.face_vector_area(f)[2] > 0.0);
        }
    }
}

#[test]
fn planar_parameters_are_validated() {
    assert_eq!(blamed(grid(0, 3, 1.0, 1.0)), "nx");
    assert_eq!(blamed(grid(3, 0, 1.0, 1.0)), "ny");
    assert_eq!(blamed(grid(3, 3, 0.0, 1.0)), "width");
    assert_eq!(blamed(grid(3, 3, 1.0, f64::NAN)), "height");
    assert_eq!(blamed(grid(3, 3, -1.0, 1.0)), "width");
    assert_eq!(blamed(grid(3, 3, 1.0, f64::INFINITY)), "height");
    assert_eq!(blamed(grid(usize::MAX, 3, 1.0, 1.0)), "nx");
    assert_eq!(blamed(grid(2, 1 << 31, 1.0, 1.0)), "ny");
    assert_eq!(blamed(disk(0, 8)), "n_rings");
    assert_eq!(blamed(disk(2, 2)), "n_sectors");
    assert_eq!(blamed(disk(1 << 40, 8)), "n_rings");
    assert_eq!(blamed(disk(usize::MAX, 8)), "n_rings");
    assert_eq!(blamed(annulus(0.5, 1.0, 3, usize::MAX)), "n_angular");
    assert_eq!(blamed(torus(1.0, 0.5, usize::MAX, usize::MAX)), "n_major");
    assert_eq!(blamed(annulus(1.0, 1.0, 2, 8)), "outer");
    assert_eq!(blamed(annulus(2.0, 1.0, 2, 8)), "outer");
    assert_eq!(blamed(annulus(0.0, 1.0, 2, 8)), "inner");
    assert_eq!(blamed(annulus(0.5, f64::NAN, 2, 8)), "outer");
    assert_eq!(blamed(annulus(0.5, 1.0, 0, 8)), "n_radial");
    assert_eq!(blamed(annulus(0.5, 1.0, 2, 2)), "n_angular");
}

// ---------------------------------------------------------------- closed orientable

#[test]
fn torus_counts_and_outward_normals() {
    for (m, n) in [(3, 3), (3, 5), (12, 8), (24, 12), (7, 4), (9, 16)] {
        let (big, small) = (2.0, 0.5);
        let t = torus(big, small, m, n).unwrap();
        check_surface(&t, &[m * n, 3 * m * n, 2 * m * n], 0, 0, true);
        // every face normal points outward: along the surface normal
        // (cos v cos u, cos v sin u, sin v) at the face's parameter centroid
        for f in 0..t.num_faces() {
            let (sq, half) = (f / 2, f % 2);
            let (i, j) = (sq / n, sq % n);
            let (di, dj) = if half == 0 { (2.0, 1.0) } else { (1.0, 2.0) };
            let u = TAU * (i as f64 + di / 3.0) / m as f64;
            let v = TAU * (j as f64 + dj / 3.0) / n as f64;
            let normal = [v.cos() * u.cos(), v.cos() * u.sin(), v.sin()];
            assert!(
                dot(normal, t.face_vector_area(f)) > 0.0,
                "face {f} of torus({m}, {n})"
            );
            if m >= 8 && n >= 8 {
                // and away from the core circle
                let c = centroid(&t, f);
                let rho = c[0].hypot(c[1]);
                let out = [c[0] - big * c[0] / rho, c[1] - big * c[1] / rho, c[2]];
                assert!(
                    dot(out, t.face_vector_area(f)) > 0.0,
                    "face {f} of torus({m}, {n})"
                );
            }
        }
        assert!(enclosed_volume(&t) > 0.0);
    }
    assert_eq!(
        torus(2.0, 0.5, 24, 12).unwrap().cell_counts(),
        vec![288, 864, 576]
    );
    // numbering: vertex (i, j) = j + n_minor·i
    let t = torus(2.0, 0.5, 8, 4).unwrap();
    let p = t.vertex_position(1 + 4 * 2); // u = π/2, v = π/2
    assert!((p[0]).abs() < 1e-12 && (p[1] - 2.0).abs() < 1e-12 && (p[2] - 0.5).abs() < 1e-12);
}

#[test]
fn torus_volume_and_area_converge() {
    let (big, small) = (2.0, 0.5);
    let t = torus(big, small, 96, 48).unwrap();
    let vol = enclosed_volume(&t);
    let exact = 2.0 * PI * PI * big * small * small;
    assert!(
        (vol - exact).abs() < 0.01 * exact,
        "volume {vol} vs {exact}"
    );
    let area: f64 = (0..t.num_faces()).map(|f| t.face_area(f)).sum();
    let exact_area = 4.0 * PI * PI * big * small;
    assert!((area - exact_area).abs() < 0.01 * exact_area);
    // coarser: within a few percent
    let t = torus(big, small, 32, 16).unwrap();
    assert!((enclosed_volume(&t) - exact).abs() < 0.05 * exact);
}

#[test]
fn icosahedron_is_regular() {
    let ico = icosphere(0).unwrap();
    check_surface(&ico, &[12, 30, 20], 2, 0, true);
    let l0 = ico.edge_length(0);
    assert!((0..30).all(|e| (ico.edge_length(e) - l0).abs() < 1e-12));
    assert!((0..12).all(|v| ico.one_ring(v).len() == 5));
    // numbering: vertex 4c + 2s₁ + s₂
    let phi = (1.0 + 5f64.sqrt()) / 2.0;
    let s = (1.0 + phi * phi).sqrt();
    let p = ico.vertex_position(4 + 2); // c = 1: (±φ, 0, ±1), s₁ = 1: −1
    assert!((p[0] - phi / s).abs() < 1e-12 && p[1] == 0.0 && (p[2] + 1.0 / s).abs() < 1e-12);
}

#[test]
fn icosphere_counts_and_outward_normals() {
    for s in 0..=4u32 {
        let m = icosphere(s).unwrap();
        let p = 4usize.pow(s);
        check_surface(&m, &[10 * p + 2, 30 * p, 20 * p], 2, 0, true);
        for v in 0..m.num_vertices() {
            let q = m.vertex_position(v);
            assert!((dot(q, q) - 1.0).abs() < 1e-12);
        }
        for f in 0..m.num_faces() {
            assert!(dot(centroid(&m, f), m.face_vector_area(f)) > 0.0);
        }
        // a subdivided face keeps its corners: faces 4f..4f+4 tile face f of the level below
        if s > 0 {
            let coarse = icosphere(s - 1).unwrap();
            for f in 0..coarse.num_faces() {
                let [a, b, c] = [0, 1, 2].map(|k| coarse.face_vertices(f)[k]);
                assert_eq!(m.face_vertices(4 * f)[0], a);
                assert_eq!(m.face_vertices(4 * f + 1)[1], b);
                assert_eq!(m.face_vertices(4 * f + 2)[2], c);
            }
        }
    }
    let vol = enclosed_volume(&icosphere(4).unwrap());
    let exact = 4.0 * PI / 3.0;
    assert!(
        vol < exact && (vol - exact).abs() < 0.01 * exact,
        "volume {vol}"
    );
    let vol = enclosed_volume(&icosphere(2).unwrap());
    assert!((vol - exact).abs() < 0.05 * exact, "volume {vol}");
    assert_eq!(blamed(icosphere(10)), "subdivisions");
}

#[test]
fn icosphere_antipodes() {
    for s in 0..=3 {
        let (p, _, anti) = icosphere_parts(s);
        for v in 0..p.len() {
            let a = anti[v] as usize;
            assert_ne!(a, v);
            assert_eq!(anti[a] as usize, v);
            assert!((0..3).all(|k| (p[a][k] + p[v][k]).abs() < 1e-15));
        }
    }
}

#[test]
fn small_spheres() {
    for (m, counts) in [
        (sphere_tetrahedron(), [4, 6, 4]),
        (octahedron(), [6, 12, 8]),
    ] {
        check_surface(&m, &counts, 2, 0, true);
        for f in 0..m.num_faces() {
            assert!(dot(centroid(&m, f), m.face_vector_area(f)) > 0.0);
        }
        for v in 0..m.num_vertices() {
            let q = m.vertex_position(v);
            assert!((dot(q, q) - 1.0).abs() < 1e-12);
        }
    }
    let t = sphere_tetrahedron();
    let vol = enclosed_volume(&t);
    // regular tetrahedron inscribed in the unit sphere: edge √(8/3), volume 8/(9√3)
    assert!((vol - 8.0 / (9.0 * 3f64.sqrt())).abs() < 1e-12);
    assert!((enclosed_volume(&octahedron()) - 4.0 / 3.0).abs() < 1e-12);
    for f in 0..4 {
        assert!(!t.face_vertices(f).contains(&(3 - f as u32)));
    }
    let o = octahedron();
    assert_eq!(o.vertex_position(3), [0.0, -1.0, 0.0]);
    let mut f5 = o.face_vertices(5).to_vec(); // s_z = 1, s_y = 0, s_x = 1
    f5.sort();
    assert_eq!(f5, vec![1, 2, 5]);
}

#[test]
fn cube_spheres() {
    for n in 1..=5usize {
        let (s, corners) = cube_sphere(n).unwrap();
        check_surface(&s, &[6 * n * n + 2, 18 * n * n, 12 * n * n], 2, 0, true);
        assert!(enclosed_volume(&s) > 0.0, "outward normals");
        for f in 0..s.num_faces() {
            assert!(dot(centroid(&s, f), s.face_vector_area(f)) > 0.0);
        }
        for v in 0..s.num_vertices() {
            let q = s.vertex_position(v);
            assert!((dot(q, q) - 1.0).abs() < 1e-12);
        }
        // corner x + 2y + 4z sits at (2x − 1, 2y − 1, 2z − 1)/√3 and has valence 3 (n = 1)
        // or 6 (three squares, each split once or twice at the corner: 3..6 faces)
        let mut sorted = corners.to_vec();
        sorted.sort();
        sorted.dedup();
        assert_eq!(sorted.len(), 8);
        for (k, &c) in corners.iter().enumerate() {
            let want =
                [k & 1, (k >> 1) & 1, (k >> 2) & 1].map(|b| (2.0 * b as f64 - 1.0) / 3f64.sqrt());
            let got = s.vertex_position(c);
            for a in 0..3 {
                assert!((got[a] - want[a]).abs() < 1e-12, "corner {k}: {got:?}");
            }
            // three cube squares meet at a corner
            let faces = s.vertex_faces(c).len();
            assert!((3..=6).contains(&faces), "corner {k}: {faces} faces");
        }
        // every other vertex is a lattice point on the cube's surface: 4 squares meet there
        for v in 0..s.num_vertices() {
            if !corners.contains(&v) {
                let faces = s.vertex_faces(v).len();
                assert!((4..=8).contains(&faces), "vertex {v}: {faces} faces");
            }
        }
    }
    // the placement variant: identity placement is the plain one; a centre point is an error
    let n = 3;
    let (a, ca) = cube_sphere(n).unwrap();
    let (b, cb) = cube_sphere_with(n, |p| p.map(|t| t as f64 / n as f64)).unwrap();
    assert_eq!(ca, cb);
    assert_eq!(a.positions(), b.positions());
    assert!(matches!(
        cube_sphere_with(n, |_| [0.5; 3]),
        Err(ComplexError::NonFiniteCoordinate { .. })
    ));
    assert_eq!(blamed(cube_sphere(0)), "n");
    assert_eq!(blamed(cube_sphere(1 << 20)), "n");
}

#[test]
fn genus_surfaces() {
    for g in 0..=4usize {
        for r in 1..=3usize {
            let s = genus_surface(g, r).unwrap();
            let k = (9 * g + 7) * r * r;
            let counts = [2 * k + 2 - 2 * g, 6 * k, 4 * k];
            check_surface(&s, &counts, 2 - 2 * g as i64, 0, true);
            let vol = enclosed_volume(&s);
            assert!(
                (vol - (5 * g + 3) as f64).abs() < 1e-9,
                "genus {g}, resolution {r}: volume {vol}"
            );
            // all faces are right isosceles triangles with legs 1/r
            let leg = 1.0 / r as f64;
            for f in 0..s.num_faces() {
                assert!((s.face_area(f) - 0.5 * leg * leg).abs() < 1e-12);
            }
            // every vertex is interior: its one-ring closes up into a cycle
            for v in 0..s.num_vertices() {
                let ring = s.one_ring(v);
                assert_eq!(ring.len(), s.vertex_faces(v).len());
            }
        }
    }
    assert_eq!(blamed(genus_surface(2, 0)), "resolution");
    assert_eq!(blamed(genus_surface(usize::MAX / 2, 1)), "genus");
    assert_eq!(blamed(genus_surface(1, 1 << 20)), "resolution");
}

#[test]
fn closed_parameters_are_validated() {
    assert_eq!(blamed(torus(1.0, 1.0, 8, 8)), "minor");
    assert_eq!(blamed(torus(1.0, 2.0, 8, 8)), "minor");
    assert_eq!(blamed(torus(0.0, 0.5, 8, 8)), "major");
    assert_eq!(blamed(torus(1.0, -0.5, 8, 8)), "minor");
    assert_eq!(blamed(torus(f64::INFINITY, 0.5, 8, 8)), "major");
    assert_eq!(blamed(torus(1.0, 0.5, 2, 8)), "n_major");
    assert_eq!(blamed(torus(1.0, 0.5, 8, 2)), "n_minor");
    assert_eq!(blamed(torus(1.0, 0.5, 8, 1 << 40)), "n_minor");
}

// ---------------------------------------------------------------- non-orientable

#[test]
fn klein_bottles() {
    for (nu, nv) in [(3, 3), (3, 4), (4, 3), (8, 6), (10, 7), (5, 12)] {
        let k = klein_bottle(nu, nv).unwrap();
        check_surface(&k, &[nu * nv, 3 * nu * nv, 2 * nu * nv], 0, 0, false);
        // every vertex link is a hexagon of distinct vertices
        for v in 0..k.num_vertices() {
            let mut ring = k.one_ring(v);
            assert_eq!(ring.len(), 6);
            ring.sort();
            ring.dedup();
            assert_eq!(ring.len(), 6);
        }
        // no two vertices at the same place
        let p = k.positions();
        for a in 0..p.len() {
            for b in a + 1..p.len() {
                let d: f64 = (0..3).map(|c| (p[a][c] - p[b][c]).powi(2)).sum();
                assert!(d > 1e-12, "vertices {a} and {b} coincide");
            }
        }
    }
}

/// The documented figure-8 immersion at (u, v) ∈ [0, 1]².
fn figure8(u: f64, v: f64) -> [f64; 3] {
    let (t, p) = (TAU * u, TAU * v);
    let rho = 3.0 + (t / 2.0).cos() * p.sin() - (t / 2.0).sin() * (2.0 * p).sin();
    [
        rho * t.cos(),
        rho * t.sin(),
        (t / 2.0).sin() * p.sin() + (t / 2.0).cos() * (2.0 * p).sin(),
    ]
}

#[test]
fn klein_bottle_gluing_matches_the_positions() {
    for (nu, nv) in [(3, 3), (8, 6), (5, 12)] {
        let k = klein_bottle(nu, nv).unwrap();
        for i in 0..nu {
            for j in 0..nv {
                let p = figure8(i as f64 / nu as f64, (j as f64 + 0.5) / nv as f64);
                let q = k.vertex_position(j + nv * i);
                assert!((0..3).all(|c| (p[c] - q[c]).abs() < 1e-12));
            }
        }
        for j in 0..nv {
            // (1, v_j) is glued to (0, v_{n_v−1−j}), at the same place
            let p = figure8(1.0, (j as f64 + 0.5) / nv as f64);
            let q = k.vertex_position(nv - 1 - j);
            assert!((0..3).all(|c| (p[c] - q[c]).abs() < 1e-12));
            // the seam square (n_u − 1, j): faces [a, b, c], [a, c, d]
            let f = 2 * (j + nv * (nu - 1));
            let a = (j + nv * (nu - 1)) as u32;
            let b = (nv - 1 - j) as u32;
            let c = ((2 * nv - 2 - j) % nv) as u32;
            let d = ((j + 1) % nv + nv * (nu - 1)) as u32;
            assert_eq!(k.face_vertices(f), &[a, b, c]);
            assert_eq!(k.face_vertices(f + 1), &[a, c, d]);
        }
    }
}

#[test]
fn klein_bottle_immersion_is_continuous_across_the_seams() {
    // a wrong identification would join points ~2 apart
    let k = klein_bottle(64, 64).unwrap();
    let l = max_edge_length(&k);
    assert!(l < 0.8, "longest edge {l}");
}

#[test]
fn mobius_strips() {
    for (nl, nw) in [(3, 1), (3, 2), (4, 1), (5, 3), (12, 4)] {
        let m = mobius_strip(nl, nw).unwrap();
        check_surface(
            &m,
            &[nl * (nw + 1), nl * (3 * nw + 1), 2 * nl * nw],
            0,
            1,
            false,
        );
        let loops = m.boundary_loops();
        assert_eq!(loops[0].edges.len(), 2 * nl);
        // the loop is a simple cycle through all boundary vertices (k = 0 and k = n_wide)
        let mut vs = loops[0].vertices.clone();
        vs.sort();
        vs.dedup();
        assert_eq!(vs.len(), 2 * nl);
        for &v in &vs {
            let k = v as usize % (nw + 1);
            assert!(k == 0 || k == nw);
        }
        for (e, w) in loops[0].edges.iter().zip(0..) {
            let [a, b] = m.edge_vertices(*e);
            let (t, h) = (loops[0].vertices[w], loops[0].vertices[(w + 1) % (2 * nl)]);
            assert!((a, b) == (t.min(h), t.max(h)));
        }
    }
    let m = mobius_strip(80, 8).unwrap();
    assert!(max_edge_length(&m) < 0.2);
    // the documented embedding, and the gluing (1, w) ~ (0, −w) at the same place
    let (nl, nw) = (7, 3);
    let m = mobius_strip(nl, nw).unwrap();
    let emb = |u: f64, w: f64| {
        let t = TAU * u;
        let rho = 1.0 + w * (t / 2.0).cos();
        [rho * t.cos(), rho * t.sin(), w * (t / 2.0).sin()]
    };
    for i in 0..=nl {
        for k in 0..=nw {
            let p = emb(i as f64 / nl as f64, k as f64 / nw as f64 - 0.5);
            let v = if i == nl { nw - k } else { k + (nw + 1) * i };
            let q = m.vertex_position(v);
            assert!((0..3).all(|c| (p[c] - q[c]).abs() < 1e-12), "({i}, {k})");
        }
    }
    for k in 0..nw {
        let f = 2 * (k + nw * (nl - 1));
        let a = (k + (nw + 1) * (nl - 1)) as u32;
        assert_eq!(
            m.face_vertices(f),
            &[a, (nw - k) as u32, (nw - k - 1) as u32]
        );
    }
    assert_eq!(blamed(mobius_strip(2, 2)), "n_long");
    assert_eq!(blamed(mobius_strip(8, 0)), "n_wide");
    assert_eq!(blamed(klein_bottle(2, 8)), "n_u");
    assert_eq!(blamed(klein_bottle(8, 2)), "n_v");
    assert_eq!(blamed(klein_bottle(1 << 40, 8)), "n_u");
}

#[test]
fn projective_planes() {
    for s in 0..=4u32 {
        let p = projective_plane(s).unwrap();
        let f = 4usize.pow(s);
        check_surface(&p, &[5 * f + 1, 15 * f, 10 * f], 1, 0, false);
    }
    // the minimal triangulation: the 1-skeleton is the complete graph K₆, every vertex has
    // degree 5
    let p = projective_plane(0).unwrap();
    for v in 0..6 {
        let mut ring = p.one_ring(v);
        ring.sort();
        let want: Vec<u32> = (0..6).filter(|&w| w != v as u32).collect();
        assert_eq!(ring, want);
    }
    // fine enough for the immersion to be locally injective: short edges everywhere
    let p = projective_plane(5).unwrap();
    let l = max_edge_length(&p);
    assert!(l < 0.25, "longest edge {l}");
    assert_eq!(blamed(projective_plane(10)), "subdivisions");
}

#[test]
fn boy_map_is_well_defined_on_rp2() {
    for k in 0..360 {
        let t = TAU * k as f64 / 360.0;
        // antipodal points of the equator go to the same point
        let a = boy([t.cos(), t.sin(), 0.0]);
        let b = boy([-t.cos(), -t.sin(), 0.0]);
        assert!((0..3).all(|c| (a[c] - b[c]).abs() < 1e-9), "{a:?} vs {b:?}");
        assert!(a.iter().all(|x| x.is_finite() && x.abs() < 10.0));
        // finite on the whole sphere
        for j in 0..=90 {
            let z = (PI / 2.0 * j as f64 / 90.0).sin();
            let r = (1.0 - z * z).sqrt();
            let q = boy([r * t.cos(), r * t.sin(), z]);
            assert!(q.iter().all(|x| x.is_finite() && x.abs() < 10.0));
        }
    }
}

// ---------------------------------------------------------------- solids

fn tet_volume(p: [[f64; 3]; 4]) -> f64 {
    let a = crate::geometry::sub(p[1], p[0]);
    let b = crate::geometry::sub(p[2], p[0]);
    let c = crate::geometry::sub(p[3], p[0]);
    dot(a, crate::geometry::cross(b, c)) / 6.0
}

#[test]
fn cube_tetrahedra_counts_and_volumes() {
    for n in 1..=4usize {
        let size = 1.5;
        let c = cube_tetrahedra(n, size).unwrap();
        let counts = vec![
            (n + 1).pow(3),
            7 * n.pow(3) + 9 * n * n + 3 * n,
            12 * n.pow(3) + 6 * n * n,
            6 * n.pow(3),
        ];
        assert_eq!(c.cell_counts(), counts);
        assert_eq!(c.euler_characteristic(), 1);
        assert_eq!(c.connected_components().count, 1);
        check_boundary_of_boundary(&c).unwrap();
        let o = c.orientation();
        assert!(o.is_orientable() && o.is_consistent() && o.branching_facet.is_none());
        assert_eq!(c.boundary_facets().len(), 12 * n * n);
        let each = size.powi(3) / (6 * n.pow(3)) as f64;
        let mut total = 0.0;
        for t in 0..c.num_cells(3) {
            let vs = c.cell_vertices(3, t);
            let v = tet_volume([0, 1, 2, 3].map(|k| c.vertex_position(vs[k] as usize)));
            assert!(v > 0.0, "tetrahedron {t} has volume {v}");
            assert!((v - each).abs() < 1e-12);
            total += v;
        }
        assert!((total - size.powi(3)).abs() < 1e-12);
        // numbering
        let m = n + 1;
        assert_eq!(
            c.vertex_position(1 + m * (2.min(n) + m * n)),
            [size / n as f64, size * 2.min(n) as f64 / n as f64, size]
        );
        let first = c.cell_vertices(3, 0);
        assert_eq!(first, vec![0, 1, 1 + m as u32, (1 + m + m * m) as u32]);
    }
    assert_eq!(blamed(cube_tetrahedra(0, 1.0)), "n");
    assert_eq!(blamed(cube_tetrahedra(2, 0.0)), "size");
    assert_eq!(blamed(cube_tetrahedra(2, f64::NAN)), "size");
    assert_eq!(blamed(cube_tetrahedra(1 << 20, 1.0)), "n");
}

/// χ of the digital surface under both adjacencies (one component each), and of the solid.
fn digital_topology(v: &BinaryVolume) -> (i64, i64, i64) {
    let mut chis = Vec::new();
    for adj in [Adjacency::Object6, Adjacency::Object18] {
        let s = DigitalSurface::new(v, 1.0, adj).unwrap();
        assert_eq!(s.connected_components().count, 1);
        assert!(s.orientation().is_orientable());
        assert!(s.boundary_loops().is_empty());
        check_boundary_of_boundary(&s).unwrap();
        chis.push(s.euler_characteristic());
    }
    let solid = v.to_cubical(1.0).unwrap();
    assert_eq!(solid.connected_components().count, 1);
    (chis[0], chis[1], solid.euler_characteristic())
}

#[test]
fn voxel_balls_are_balls() {
    for n in 1..=24usize {
        for k in 1..=10 {
            let radius = k as f64 / 10.0;
            match voxel_ball(n, radius) {
                Ok(b) => {
                    assert_eq!(b.size(), [n; 3]);
                    assert_eq!(digital_topology(&b), (2, 2, 1), "voxel_ball({n}, {radius})");
                }
                Err(e) => {
                    // only when no voxel centre is within the radius
                    assert!(
                        n % 2 == 0 && radius * n as f64 / 2.0 < 0.75f64.sqrt(),
                        "{e}"
                    );
                }
            }
        }
    }
    // the digitisation: centre voxel in, corner voxels out
    let b = voxel_ball(9, 1.0).unwrap();
    assert!(b.get(4, 4, 4) && b.get(0, 4, 4) && !b.get(0, 0, 0) && !b.get(1, 1, 0));
    let v = b.count() as f64;
    let exact = 4.0 / 3.0 * PI * 4.5f64.powi(3);
    assert!((v - exact).abs() < 0.1 * exact);
    assert_eq!(blamed(voxel_ball(0, 0.5)), "n");
    assert_eq!(blamed(voxel_ball(2000, 0.5)), "n");
    assert_eq!(blamed(voxel_ball(8, 0.0)), "radius");
    assert_eq!(blamed(voxel_ball(8, 1.5)), "radius");
    assert_eq!(blamed(voxel_ball(8, f64::NAN)), "radius");
    assert_eq!(blamed(voxel_ball(2, 0.5)), "radius");
}

#[test]
fn voxel_tori_are_tori() {
    let mut checked = 0;
    for n in (4..=40usize).step_by(2).chain([5, 7, 9, 13, 25, 31]) {
        for maj in 2..=9 {
            for min in 1..maj {
                let (major, minor) = (maj as f64 / 10.0, min as f64 / 10.0);
                let Ok(t) = voxel_torus(n, major, minor) else {
                    continue;
                };
                assert_eq!(
                    digital_topology(&t),
                    (0, 0, 0),
                    "voxel_torus({n}, {major}, {minor})"
                );
                checked += 1;
            }
        }
    }
    assert!(checked > 100, "only {checked} tori checked");
    let t = voxel_torus(32, 0.6, 0.3).unwrap();
    assert!(t.get(16 + 9, 16, 16) && !t.get(16, 16, 16) && !t.get(16 + 9, 16, 16 + 6));
    let v = t.count() as f64;
    let exact = 2.0 * PI * PI * 9.6 * 4.8 * 4.8;
    assert!((v - exact).abs() < 0.1 * exact);
    assert_eq!(blamed(voxel_torus(0, 0.6, 0.3)), "n");
    assert_eq!(blamed(voxel_torus(32, 0.3, 0.3)), "minor");
    assert_eq!(blamed(voxel_torus(32, 0.8, 0.3)), "major");
    assert_eq!(blamed(voxel_torus(32, 0.6, 0.0)), "minor");
    assert_eq!(blamed(voxel_torus(32, f64::NAN, 0.3)), "major");
    assert_eq!(blamed(voxel_torus(6, 0.6, 0.3)), "minor"); // tube of 0.9 voxels
    assert_eq!(blamed(voxel_torus(16, 0.5, 0.4)), "major"); // hole of 0.8 voxels
    assert!(voxel_torus(8, 0.6, 0.25).is_ok()); // tube of 1 voxel, hole of 1.4
}

#[test]
fn staggered_torus_counts_acute_triangles_and_outward_normals() {
    let (major, minor) = (2.0, 0.7);
    let t = staggered_torus(major, minor, 36, 14).unwrap();
    assert_eq!(t.cell_counts(), vec![36 * 14, 3 * 36 * 14, 2 * 36 * 14]);
    assert_eq!(t.euler_characteristic(), 0);
    let p = t.positions();
    for f in 0..t.num_cells(2) {
        let v = t.cell_vertices(2, f);
        let [a, b, c] = [p[v[0] as usize], p[v[1] as usize], p[v[2] as usize]];
        let sub = |x: [f64; 3], y: [f64; 3]| [x[0] - y[0], x[1] - y[1], x[2] - y[2]];
        let dot = |x: [f64; 3], y: [f64; 3]| x[0] * y[0] + x[1] * y[1] + x[2] * y[2];
        // every corner angle below 90°: the circumcentric ⋆₁ is positive
        for (o, x, y) in [(a, b, c), (b, c, a), (c, a, b)] {
            assert!(
                dot(sub(x, o), sub(y, o)) > 0.0,
                "face {f} has a right or obtuse angle"
            );
        }
        // the normal points away from the core circle
        let (e1, e2) = (sub(b, a), sub(c, a));
        let n = [
            e1[1] * e2[2] - e1[2] * e2[1],
            e1[2] * e2[0] - e1[0] * e2[2],
            e1[0] * e2[1] - e1[1] * e2[0],
        ];
        let m = [
            (a[0] + b[0] + c[0]) / 3.0,
            (a[1] + b[1] + c[1]) / 3.0,
            (a[2] + b[2] + c[2]) / 3.0,
        ];
        let rho = (m[0] * m[0] + m[1] * m[1]).sqrt();
        let core = [major * m[0] / rho, major * m[1] / rho, 0.0];
        assert!(dot(n, sub(m, core)) > 0.0, "face {f} points inward");
    }
    assert!(staggered_torus(2.0, 0.7, 36, 13).is_err());
    assert!(staggered_torus(0.5, 0.7, 36, 14).is_err());
}
