//! The correspondence of the intrinsic Delaunay triangulation with its input (signposts,
//! traced edges, the common subdivision and the transfers through it), checked against
//! quantities computed independently from the input's positions: areas of input faces,
//! Euclidean lengths of the traced polylines, and — on planar meshes, where an intrinsic
//! triangle is the plane triangle of its vertices — positions.

use stokes_complex::{Embedded, SurfaceMesh, generators};
use stokes_dec::intrinsic::{CommonSubdivision, IntrinsicTriangulation, SurfacePoint};

mod common;
use common::{bumpy_sphere, jitter, needle_fans, rand_vec, sheared_grid};

fn dist(p: [f64; 3], q: [f64; 3]) -> f64 {
    ((p[0] - q[0]).powi(2) + (p[1] - q[1]).powi(2) + (p[2] - q[2]).powi(2)).sqrt()
}

fn lerp(p: [f64; 3], q: [f64; 3], t: f64) -> [f64; 3] {
    std::array::from_fn(|i| (1.0 - t) * p[i] + t * q[i])
}

fn at(pos: &[[f64; 3]], corners: [u32; 3], b: [f64; 3]) -> [f64; 3] {
    std::array::from_fn(|i| (0..3).map(|c| b[c] * pos[corners[c] as usize][i]).sum())
}

/// The area of a triangle of R³ from its vertices (half the cross product).
fn area3(a: [f64; 3], b: [f64; 3], c: [f64; 3]) -> f64 {
    let (u, v) = (
        [b[0] - a[0], b[1] - a[1], b[2] - a[2]],
        [c[0] - a[0], c[1] - a[1], c[2] - a[2]],
    );
    let n = [
        u[1] * v[2] - u[2] * v[1],
        u[2] * v[0] - u[0] * v[2],
        u[0] * v[1] - u[1] * v[0],
    ];
    0.5 * (n[0] * n[0] + n[1] * n[1] + n[2] * n[2]).sqrt()
}

/// The test meshes, each with whether it is planar: sheared grids (every diagonal the long
/// one), a jittered torus and a bumpy sphere (curved, closed).
fn meshes() -> Vec<(&'static str, Embedded<SurfaceMesh>, bool)> {
    vec![
        ("sheared grid", sheared_grid(10, 0.8, 0.0, 1), true),
        (
            "jittered sheared grid",
            sheared_grid(14, 0.6, 0.35, 3),
            true,
        ),
        ("bumpy sphere", bumpy_sphere(), false),
        (
            "jittered torus",
            jitter(generators::torus(1.0, 0.3, 24, 10).unwrap(), 0.03, 5),
            false,
        ),
    ]
}

fn delaunay(m: &Embedded<SurfaceMesh>) -> (IntrinsicTriangulation, CommonSubdivision) {
    let mut t = IntrinsicTriangulation::from_embedded(m).unwrap();
    assert!(t.flip_to_delaunay().unwrap() > 0);
    let sub = t.common_subdivision().unwrap();
    (t, sub)
}

#[test]
fn subdivision_areas_sum_to_every_input_and_intrinsic_face() {
    for (name, m, _) in meshes() {
        let (t, sub) = delaunay(&m);
        let input = IntrinsicTriangulation::from_embedded(&m).unwrap();
        let pos = m.positions();
        let tris = m.complex().triangles().unwrap();
        assert!(sub.num_faces() > tris.len(), "{name}: flips cut faces");
        for (f, tri) in tris.iter().enumerate() {
            let [a, b, c] = tri.map(|v| pos[v as usize]);
            let want = area3(a, b, c);
            let got: f64 = sub.faces_in_input_face(f).map(|i| sub.area(i)).sum();
            assert!(
                (got - want).abs() <= 1e-12 * want,
                "{name}: input face {f}: {got} vs {want}"
            );
            // and, to rounding, the area from the input's lengths (the cross product above
            // agrees up to the conditioning of slivers)
            let exact = input.area(f).unwrap();
            assert!(
                (got - exact).abs() <= 1e-14 * exact,
                "{name}: input face {f}"
            );
        }
        for tf in 0..t.triangles().len() {
            let want = t.area(tf).unwrap();
            let polys = sub.faces_in_intrinsic_face(tf);
            let got: f64 = polys.iter().map(|&i| sub.area(i as usize)).sum();
            assert!(
                (got - want).abs() <= 1e-12 * want,
                "{name}: intrinsic face {tf}: {got} vs {want}"
            );
            for &i in polys {
                // the polygon's area measured in its intrinsic face agrees
                let b = sub.intrinsic_barycentric(i as usize);
                let twice: f64 = (0..b.len())
                    .map(|k| {
                        let (p, q) = (b[k], b[(k + 1) % b.len()]);
                        p[1] * q[2] - q[1] * p[2]
                    })
                    .sum();
                let there = twice * want;
                assert!(
                    (there - sub.area(i as usize)).abs() <= 1e-10 * want,
                    "{name}: polygon {i}: {there} vs {}",
                    sub.area(i as usize)
                );
            }
        }
    }
}

#[test]
fn every_traced_edge_has_its_intrinsic_length() {
    for (name, m, planar) in meshes() {
        let (t, _) = delaunay(&m);
        let pos = m.positions();
        let mesh = m.complex();
        let mut flipped = 0;
        for e in 0..t.lengths().len() {
            let tr = t.trace_edge(e).unwrap();
            let h = tr.halfedge as usize;
            let tri = t.triangles()[h / 3];
            let (v, w) = (tri[h % 3] as usize, tri[(h % 3 + 1) % 3] as usize);
            let mut pts = vec![pos[v]];
            for c in &tr.crossings {
                let x = c.input_halfedge as usize;
                let (a, b) = (mesh.origin(x) as usize, mesh.origin(mesh.next(x)) as usize);
                pts.push(lerp(pos[a], pos[b], c.t));
                // the distance along the trace is the distance along the polyline so far
                let so_far: f64 = pts.windows(2).map(|p| dist(p[0], p[1])).sum();
                assert!(
                    (so_far - c.s).abs() <= 1e-10 * t.lengths()[e],
                    "{name}: edge {e}"
                );
            }
            pts.push(pos[w]);
            let length: f64 = pts.windows(2).map(|p| dist(p[0], p[1])).sum();
            let want = t.lengths()[e];
            assert!(
                (length - want).abs() <= 1e-10 * want,
                "{name}: edge {e}: {length} vs {want}"
            );
            // consecutive faces of the trace share the crossed edge
            assert_eq!(tr.faces.len(), tr.crossings.len() + 1);
            for (j, c) in tr.crossings.iter().enumerate() {
                let x = c.input_halfedge as usize;
                assert_eq!(mesh.face(x), tr.faces[j] as usize);
                assert_eq!(mesh.face(mesh.twin(x) as usize), tr.faces[j + 1] as usize);
            }
            if tr.shared {
                assert!(t.is_original(e));
            } else {
                flipped += 1;
                assert!(
                    !tr.crossings.is_empty(),
                    "{name}: a flipped edge crosses the input"
                );
                if planar {
                    // a straight segment in the plane: every point on the chord v–w
                    for p in &pts {
                        let d = dist(*p, pos[v]) + dist(*p, pos[w]) - want;
                        assert!(d.abs() <= 1e-10 * want, "{name}: edge {e} off its chord");
                    }
                }
            }
        }
        assert_eq!(
            flipped,
            (0..t.lengths().len())
                .filter(|&e| !t.is_original(e))
                .count()
        );
        assert!(flipped > 0);
    }
}

#[test]
fn face_data_transfer_is_exact_on_constants_and_conserves_integrals() {
    for (name, m, _) in meshes() {
        let (t, sub) = delaunay(&m);
        let nf = m.complex().num_faces();
        let ones = sub.input_face_data_to_intrinsic(&vec![1.0; nf]).unwrap();
        assert!(ones.iter().all(|x| (x - 1.0).abs() <= 1e-12), "{name}");
        let back = sub
            .intrinsic_face_data_to_input(&vec![1.0; ones.len()])
            .unwrap();
        assert!(back.iter().all(|x| (x - 1.0).abs() <= 1e-12), "{name}");
        let g = rand_vec(nf, 9);
        let gt = sub.input_face_data_to_intrinsic(&g).unwrap();
        let pos = m.positions();
        let tris = m.complex().triangles().unwrap();
        let input: f64 = tris
            .iter()
            .zip(&g)
            .map(|(tri, x)| {
                let [a, b, c] = tri.map(|v| pos[v as usize]);
                x * area3(a, b, c)
            })
            .sum();
        let intrinsic: f64 = gt
            .iter()
            .enumerate()
            .map(|(tf, x)| x * t.area(tf).unwrap())
            .sum();
        let scale: f64 = (0..nf).map(|tf| t.area(tf).unwrap()).sum();
        assert!(
            (input - intrinsic).abs() <= 1e-12 * scale,
            "{name}: {input} vs {intrinsic}"
        );
        assert!(sub.input_face_data_to_intrinsic(&[1.0]).is_err());
    }
}

#[test]
fn zero_forms_round_trip_and_agree_with_linear_functions_on_planar_meshes() {
    for (name, m, planar) in meshes() {
        let (_, sub) = delaunay(&m);
        let n = m.complex().num_vertices();
        let u = rand_vec(n, 4);
        let there = sub.transfer_vertex_values(&u).unwrap();
        let back = sub.transfer_vertex_values(&there).unwrap();
        assert_eq!(back, u, "{name}: bit for bit on the shared vertices");
        let on_input = sub.interpolate_vertex_values(&u, false).unwrap();
        let on_intrinsic = sub.interpolate_vertex_values(&u, true).unwrap();
        assert_eq!(on_input.len(), sub.num_vertices());
        assert_eq!(on_input[..n], on_intrinsic[..n]);
        if planar {
            // a linear function is P1 on both triangulations
            let lin: Vec<f64> = m
                .positions()
                .iter()
                .map(|p| 2.0 * p[0] - 3.0 * p[1] + 1.0)
                .collect();
            let a = sub.interpolate_vertex_values(&lin, false).unwrap();
            let b = sub.interpolate_vertex_values(&lin, true).unwrap();
            for (x, y) in a.iter().zip(&b) {
                assert!((x - y).abs() <= 1e-12, "{name}: {x} vs {y}");
            }
        }
    }
}

#[test]
fn points_are_located_both_ways() {
    for (name, m, planar) in meshes() {
        let (t, sub) = delaunay(&m);
        let pos = m.positions();
        let tris = m.complex().triangles().unwrap();
        let r = rand_vec(2 * tris.len(), 21);
        for (f, tri) in tris.iter().enumerate() {
            let (x, y) = (0.5 * (r[2 * f] + 1.0), 0.5 * (r[2 * f + 1] + 1.0));
            let (x, y) = if x + y > 1.0 {
                (1.0 - x, 1.0 - y)
            } else {
                (x, y)
            };
            let p = SurfacePoint {
                face: f,
                bary: [1.0 - x - y, x, y],
            };
            let q = sub.locate_on_intrinsic(p).unwrap();
            assert!(q.bary.iter().all(|&b| b >= -1e-12), "{name}: {q:?}");
            let back = sub.locate_on_input(q).unwrap();
            assert_eq!(back.face, f, "{name}");
            for c in 0..3 {
                assert!(
                    (back.bary[c] - p.bary[c]).abs() <= 1e-10,
                    "{name}: {back:?} vs {p:?}"
                );
            }
            if planar {
                let here = at(pos, *tri, p.bary);
                let there = at(pos, t.triangles()[q.face], q.bary);
                assert!(dist(here, there) <= 1e-10, "{name}: face {f}");
            }
        }
        let bad = SurfacePoint {
            face: tris.len(),
            bary: [1.0, 0.0, 0.0],
        };
        assert!(sub.locate_on_intrinsic(bad).is_err());
    }
}

#[test]
fn without_flips_the_subdivision_is_the_input() {
    let s = generators::icosphere(2).unwrap();
    let mut t = IntrinsicTriangulation::from_embedded(&s).unwrap();
    assert_eq!(t.flip_to_delaunay().unwrap(), 0);
    let sub = t.common_subdivision().unwrap();
    assert_eq!(sub.num_faces(), s.complex().num_faces());
    assert_eq!(sub.num_vertices(), s.complex().num_vertices());
    for i in 0..sub.num_faces() {
        assert_eq!(sub.input_face(i), i);
        assert_eq!(sub.intrinsic_face(i), i);
    }
    let cones = t.cone_angles().unwrap();
    // Gauss–Bonnet: Σ (2π − Θᵥ) = 2πχ = 4π on a sphere
    let defect: f64 = cones.iter().map(|c| 2.0 * std::f64::consts::PI - c).sum();
    assert!((defect - 4.0 * std::f64::consts::PI).abs() < 1e-10);
}

#[test]
fn needles_are_traced_across_many_input_edges() {
    let m = needle_fans(60, 0.01);
    let (t, sub) = delaunay(&m);
    let pos = m.positions();
    let longest = (0..t.lengths().len())
        .map(|e| t.trace_edge(e).unwrap().crossings.len())
        .max()
        .unwrap();
    assert!(longest > 20, "longest trace crosses {longest} edges");
    // needles are ill-conditioned: a crossing's position along a needle moves by
    // ~ ulp·ℓ²/area ≈ 1e-9 of its length, and a polygon's area by ~10 times that
    for tf in 0..t.triangles().len() {
        let want = t.area(tf).unwrap();
        let got: f64 = sub
            .faces_in_intrinsic_face(tf)
            .iter()
            .map(|&i| sub.area(i as usize))
            .sum();
        assert!(
            (got - want).abs() <= 1e-7 * want,
            "intrinsic face {tf}: {got} vs {want}"
        );
    }
    // planar: located points keep their positions
    for f in 0..m.complex().num_faces() {
        let p = SurfacePoint {
            face: f,
            bary: [0.2, 0.3, 0.5],
        };
        let q = sub.locate_on_intrinsic(p).unwrap();
        let tri = m.complex().triangles().unwrap()[f];
        let d = dist(at(pos, tri, p.bary), at(pos, t.triangles()[q.face], q.bary));
        assert!(d <= 1e-9, "face {f}: {d}");
    }
}

proptest::proptest! {
    #![proptest_config(proptest::prelude::ProptestConfig::with_cases(32))]
    /// Random planar meshes (sheared, jittered grids): the subdivision tiles both
    /// triangulations and located points keep their positions.
    #[test]
    fn random_planar_meshes_tile_and_locate(
        seed in 0u64..1000,
        shear in 0.3f64..1.2,
        amount in 0.0f64..0.45,
    ) {
        let m = sheared_grid(8, shear, amount, seed);
        // an embedding of the plane: no folded triangle (else positions are no oracle)
        let folded = m.complex().triangles().unwrap().iter().any(|t| {
            let [a, b, c] = t.map(|v| m.positions()[v as usize]);
            (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]) <= 0.0
        });
        proptest::prop_assume!(!folded);
        let input = IntrinsicTriangulation::from_embedded(&m).unwrap();
        let mut t = input.clone();
        t.flip_to_delaunay().unwrap();
        let sub = t.common_subdivision().unwrap();
        let pos = m.positions();
        let tris = m.complex().triangles().unwrap();
        for (f, tri) in tris.iter().enumerate() {
            let [a, b, c] = tri.map(|v| pos[v as usize]);
            let want = area3(a, b, c);
            let got: f64 = sub.faces_in_input_face(f).map(|i| sub.area(i)).sum();
            // the area from the input's lengths (to rounding); the cross product of the
            // positions agrees up to the conditioning of slivers
            let exact = input.area(f).unwrap();
            proptest::prop_assert!((got - exact).abs() <= 1e-12 * exact, "face {}: {} vs {}", f, got, exact);
            proptest::prop_assert!((got - want).abs() <= 1e-9 * want, "face {}: {} vs {}", f, got, want);
            let p = SurfacePoint { face: f, bary: [0.6, 0.25, 0.15] };
            let q = sub.locate_on_intrinsic(p).unwrap();
            let d = dist(at(pos, *tri, p.bary), at(pos, t.triangles()[q.face], q.bary));
            proptest::prop_assert!(d <= 1e-10, "face {}: {}", f, d);
        }
        for tf in 0..t.triangles().len() {
            let want = t.area(tf).unwrap();
            let got: f64 = sub.faces_in_intrinsic_face(tf).iter().map(|&i| sub.area(i as usize)).sum();
            proptest::prop_assert!((got - want).abs() <= 1e-12 * want);
        }
    }
}

/// A vector given in the frame of the triangle `corners` (origin at corner 0, x along corner
/// 0 → 1, y towards corner 2) of a planar mesh, in world coordinates.
fn world(pos: &[[f64; 3]], corners: [u32; 3], v: [f64; 2]) -> [f64; 2] {
    let [a, b, c] = corners.map(|u| pos[u as usize]);
    let x = [b[0] - a[0], b[1] - a[1]];
    let n = (x[0] * x[0] + x[1] * x[1]).sqrt();
    let x = [x[0] / n, x[1] / n];
    // y is x turned +90°, on the side of corner 2 (the faces are counter-clockwise)
    let mut y = [-x[1], x[0]];
    if (c[0] - a[0]) * y[0] + (c[1] - a[1]) * y[1] < 0.0 {
        y = [-y[0], -y[1]];
    }
    [v[0] * x[0] + v[1] * y[0], v[0] * x[1] + v[1] * y[1]]
}

#[test]
fn tangent_vectors_move_rigidly_both_ways() {
    for (name, m, planar) in meshes() {
        let (t, sub) = delaunay(&m);
        let pos = m.positions();
        let tris = m.complex().triangles().unwrap();
        let r = rand_vec(2 * tris.len(), 8);
        for (f, tri) in tris.iter().enumerate() {
            let p = SurfacePoint {
                face: f,
                bary: [0.3, 0.45, 0.25],
            };
            let v = [r[2 * f], r[2 * f + 1]];
            let (q, w) = t.tangent_to_intrinsic(&sub, p, v).unwrap();
            let norm = |a: [f64; 2]| (a[0] * a[0] + a[1] * a[1]).sqrt();
            assert!(
                (norm(v) - norm(w)).abs() <= 1e-12,
                "{name}: lengths are kept"
            );
            let (back, v2) = t.tangent_to_input(&sub, q, w).unwrap();
            assert_eq!(back.face, f);
            assert!(
                (v2[0] - v[0]).abs() <= 1e-10 && (v2[1] - v[1]).abs() <= 1e-10,
                "{name}"
            );
            if planar {
                // the same vector of the plane, whichever face's frame it is written in
                let a = world(pos, *tri, v);
                let b = world(pos, t.triangles()[q.face], w);
                assert!(
                    (a[0] - b[0]).abs() <= 1e-10 && (a[1] - b[1]).abs() <= 1e-10,
                    "{name}: face {f}: {a:?} vs {b:?}"
                );
            }
        }
    }
}
