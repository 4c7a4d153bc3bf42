//! Direction and cross fields: signed indices (radial, vortex and saddle fields on a flat
//! disk; Poincaré–Hopf on sphere, torus and genus 2), the smoothest field, and trivial
//! connections with prescribed singularities whose recomputed indices equal the prescribed ones.

use stokes_complex::{CellComplex, Embedded, SurfaceMesh, generators};
use stokes_fields::FieldsError;
use stokes_fields::connection::{Connection, wrap_angle};
use stokes_fields::direction::{
    DirectionField, EigenSolver, SmoothestOptions, field_energy, smoothest_field,
};
use stokes_fields::index::{self, Singularity};
use stokes_fields::trivial;

/// The angle in the frame of face f of the plane direction `phi` (faces of a mesh in z = 0,
/// oriented counter-clockwise seen from +z).
fn plane_angle(m: &Embedded<SurfaceMesh>, f: usize, phi: f64) -> f64 {
    let h0 = m.face_halfedges(f).start;
    let p = m.positions();
    let a = p[m.origin(h0) as usize];
    let b = p[m.origin(m.next(h0)) as usize];
    phi - (b[1] - a[1]).atan2(b[0] - a[0])
}

fn barycentre(m: &Embedded<SurfaceMesh>, f: usize) -> [f64; 3] {
    let p = m.positions();
    let vs = m.face_vertices(f);
    let mut c = [0.0; 3];
    for &v in vs {
        for k in 0..3 {
            c[k] += p[v as usize][k] / 3.0;
        }
    }
    c
}

#[test]
fn indices_of_radial_vortex_and_saddle_fields_are_signed() {
    let d = generators::disk(4, 12).unwrap();
    let conn = Connection::from_embedding(&d).unwrap();
    for n in [1u32, 2, 4] {
        for (name, map, expect) in [
            ("radial", 1.0f64, 1i32),
            ("vortex", 1.0, 1),
            ("saddle", -1.0, -1),
        ] {
            let angles: Vec<f64> = (0..d.num_faces())
                .map(|f| {
                    let c = barycentre(&d, f);
                    let phi = map * c[1].atan2(c[0]);
                    let phi = if name == "vortex" {
                        phi + std::f64::consts::FRAC_PI_2
                    } else {
                        phi
                    };
                    plane_angle(&d, f, phi)
                })
                .collect();
            let k = index::vertex_indices(&conn, &angles, n).unwrap();
            // one full turn (n units of 1/n turns), signed
            assert_eq!(k[0], expect * n as i32, "{name} field, n = {n}");
            assert!(k[1..].iter().all(|&x| x == 0), "{name}, n = {n}: {k:?}");
        }
        // a half-turn line field (n = 2): the directions φ/2 around the centre
        if n == 2 {
            let angles: Vec<f64> = (0..d.num_faces())
                .map(|f| {
                    let c = barycentre(&d, f);
                    plane_angle(&d, f, 0.5 * c[1].atan2(c[0]))
                })
                .collect();
            assert_eq!(index::vertex_indices(&conn, &angles, 2).unwrap()[0], 1);
        }
    }
}

fn check_smoothest(m: &Embedded<SurfaceMesh>, chi: i32) {
    let conn = Connection::from_embedding(m).unwrap();
    let mut lambdas = Vec::new();
    for (n, solver) in [
        (1u32, EigenSolver::Krylov),
        (2, EigenSolver::InversePower),
        (4, EigenSolver::Krylov),
        (4, EigenSolver::InversePower),
    ] {
        // inverse iteration converges slowly where the smallest eigenvalues cluster (the
        // icosahedral symmetry of the sphere): its criterion, the relative change of the
        // Rayleigh quotient, is met at 10⁻⁶ within the cap, not at the default 10⁻¹⁰ (which
        // is reported as a non-convergence, see the direction module's tests)
        let tolerance = match solver {
            EigenSolver::Krylov => SmoothestOptions::default().tolerance,
            EigenSolver::InversePower => 1e-6,
        };
        let s = smoothest_field(
            &conn,
            &SmoothestOptions {
                n,
                solver,
                max_iterations: 200,
                tolerance,
            },
        )
        .unwrap();
        let k = s.field.indices(&conn).unwrap();
        assert_eq!(k.iter().sum::<i32>(), n as i32 * chi, "n = {n}");
        // signed: on a sphere the positive ones must outweigh; on genus 2 the negative ones
        if chi > 0 {
            assert!(k.iter().any(|&x| x > 0));
        }
        if chi < 0 {
            assert!(k.iter().any(|&x| x < 0));
        }
        assert!(s.residual < 1e-5, "residual {}", s.residual);
        assert!(s.eigenvalue.is_finite() && s.eigenvalue >= -1e-12);
        // λ is the minimum of the Rayleigh quotient: below the energy of the unit field
        // (the normalised eigenvector) and far below that of random fields
        let e = field_energy(&conn, &s.field).unwrap();
        assert!(
            s.eigenvalue <= e * (1.0 + 1e-9) + 1e-12,
            "{} > {e}",
            s.eigenvalue
        );
        let mut state = 12345u64;
        for _ in 0..3 {
            let angles = (0..m.num_faces())
                .map(|_| {
                    state = state.wrapping_mul(6364136223846793005).wrapping_add(1);
                    (state >> 11) as f64 / (1u64 << 53) as f64 * 6.3
                })
                .collect();
            let r = field_energy(&conn, &DirectionField { n, angles }).unwrap();
            assert!(r > 5.0 * e, "random {r} vs smoothest {e}");
        }
        lambdas.push((n, s.eigenvalue));
    }
    // the two eigensolvers agree on the cross field's eigenvalue: Krylov–Schur finds the
    // minimum; inverse iteration, slow where the smallest eigenvalues cluster (the
    // icosahedral symmetry of the sphere), stops within 10⁻³ above it
    let l4: Vec<f64> = lambdas.iter().filter(|p| p.0 == 4).map(|p| p.1).collect();
    let scale = l4[0].abs().max(1e-9);
    assert!(l4[0] <= l4[1] + 1e-9 * scale, "{l4:?}");
    assert!(l4[1] - l4[0] <= 1e-3 * scale, "{l4:?}");
}

#[test]
fn smoothest_fields_satisfy_poincare_hopf() {
    check_smoothest(&generators::icosphere(2).unwrap(), 2);
    check_smoothest(&generators::torus(2.0, 0.7, 18, 10).unwrap(), 0);
    check_smoothest(&generators::genus_surface(2, 2).unwrap(), -2);
}

#[test]
fn smoothest_cross_field_on_a_flat_torus_is_parallel() {
    // a cross field on a flat torus needs no singularity; the smoothest one is constant
    let t = generators::torus(2.0, 0.5, 12, 8).unwrap();
    let (mesh, _) = t.into_parts();
    let (m, n, a, b) = (12usize, 8usize, 0.3f64, 0.2f64);
    let l: Vec<f64> = (0..mesh.num_edges())
        .map(|e| {
            let [p, q] = mesh.edge_vertices(e);
            let di = ((q as usize / n) + m - (p as usize / n)) % m;
            let dj = ((q as usize % n) + n - (p as usize % n)) % n;
            let (di, dj) = (di.min(m - di), dj.min(n - dj));
            ((di as f64 * a).powi(2) + (dj as f64 * b).powi(2)).sqrt()
        })
        .collect();
    let conn = Connection::from_lengths(&mesh, &l).unwrap();
    let s = smoothest_field(&conn, &SmoothestOptions::default()).unwrap();
    assert!(s.eigenvalue.abs() < 1e-8, "λ = {}", s.eigenvalue);
    assert!(s.field.singularities(&conn).unwrap().is_empty());
    let mis = index::edge_misfit(&conn, &s.field.angles, &conn.dual_transport(), 4).unwrap();
    assert!(mis.iter().all(|x| x.abs() < 1e-6));
}

/// The vertices of an icosphere nearest to the given directions.
fn nearest(m: &Embedded<SurfaceMesh>, dirs: &[[f64; 3]]) -> Vec<usize> {
    dirs.iter()
        .map(|d| {
            let n = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt();
            (0..m.num_vertices())
                .max_by(|&a, &b| {
                    let p = m.positions();
                    let da = p[a][0] * d[0] + p[a][1] * d[1] + p[a][2] * d[2];
                    let db = p[b][0] * d[0] + p[b][1] * d[1] + p[b][2] * d[2];
                    (da / n).total_cmp(&(db / n))
                })
                .unwrap()
        })
        .collect()
}

fn cube_corners() -> Vec<[f64; 3]> {
    let mut v = Vec::new();
    for x in [-1.0, 1.0] {
        for y in [-1.0, 1.0] {
            for z in [-1.0, 1.0] {
                v.push([x, y, z]);
            }
        }
    }
    v
}

fn cube_face_centres() -> Vec<[f64; 3]> {
    vec![
        [1.0, 0.0, 0.0],
        [-1.0, 0.0, 0.0],
        [0.0, 1.0, 0.0],
        [0.0, -1.0, 0.0],
        [0.0, 0.0, 1.0],
        [0.0, 0.0, -1.0],
    ]
}

fn tetra_corners() -> Vec<[f64; 3]> {
    vec![
        [1.0, 1.0, 1.0],
        [1.0, -1.0, -1.0],
        [-1.0, 1.0, -1.0],
        [-1.0, -1.0, 1.0],
    ]
}

/// The prescribed configurations on a sphere (quarter turns; each sums to 4χ = 8).
fn sphere_configurations(m: &Embedded<SurfaceMesh>) -> Vec<Vec<Singularity>> {
    let s = |vs: Vec<usize>, k: i32| {
        vs.into_iter()
            .map(|vertex| Singularity { vertex, index: k })
            .collect::<Vec<_>>()
    };
    let cube = s(nearest(m, &cube_corners()), 1);
    let four = s(nearest(m, &tetra_corners()), 2);
    let mut six_four = s(nearest(m, &cube_face_centres()), 2);
    six_four.extend(s(nearest(m, &tetra_corners()), -1));
    vec![cube, four, six_four]
}

fn sorted(mut v: Vec<Singularity>) -> Vec<Singularity> {
    v.sort_by_key(|s| s.vertex);
    v
}

#[test]
fn trivial_connections_on_a_sphere_have_the_prescribed_indices() {
    let m = generators::icosphere(3).unwrap();
    let conn = Connection::from_embedding(&m).unwrap();
    for config in sphere_configurations(&m) {
        let tc = trivial::trivial_connection(&conn, &config, 4).unwrap();
        let got = tc.field.singularities(&conn).unwrap();
        assert_eq!(got, sorted(config.clone()));
        // the field is parallel for the new connection across every edge
        let mis = index::edge_misfit(&conn, &tc.field.angles, &tc.transport, 4).unwrap();
        assert!(mis.iter().all(|x| x.abs() < 1e-9));
        // and away from the singularities it matches the Levi-Civita transport closely:
        // up to a quarter turn it is the transported cross, with a small rotation
        let mis_lc =
            index::edge_misfit(&conn, &tc.field.angles, &conn.dual_transport(), 4).unwrap();
        assert!(mis_lc.iter().all(|x| x.abs() < std::f64::consts::FRAC_PI_4));
        // holonomy of the new connection around each vertex = 2π k / n exactly
        let k = index::vertex_indices(&conn, &tc.field.angles, 4).unwrap();
        for v in 0..m.num_vertices() {
            let lp = conn.vertex_loop(v).unwrap();
            let faces: Vec<usize> = lp.iter().map(|&(f, _)| f).collect();
            let c = trivial::loop_crossings(&conn, &faces).unwrap();
            let hol: f64 = c.iter().map(|&(e, s)| s * tc.transport[e]).sum();
            let want = std::f64::consts::TAU * k[v] as f64 / 4.0;
            // (the per-edge transport angles are wrapped, so equal mod 2π)
            assert!(
                wrap_angle(hol - want).abs() < 1e-9,
                "vertex {v}: {hol} vs {want}"
            );
        }
    }
}

/// The dual loops around the minor and the major circle of the UV torus (see the connection
/// tests): a homology basis.
fn torus_loops(m: usize, n: usize) -> Vec<Vec<usize>> {
    let minor = (0..n).flat_map(|j| [2 * j, 2 * j + 1]).collect();
    let major = (0..m)
        .flat_map(|i| [2 * (n * i) + 1, 2 * (n * i)])
        .collect();
    vec![minor, major]
}

#[test]
fn trivial_connections_on_a_torus() {
    let (m, n) = (24, 12);
    let t = generators::torus(2.0, 0.7, m, n).unwrap();
    let conn = Connection::from_embedding(&t).unwrap();
    let loops = torus_loops(m, n);
    // none, and two of opposite index
    let a = 5 + n * 3;
    let b = 2 + n * 15;
    for config in [
        vec![],
        vec![
            Singularity {
                vertex: a,
                index: 1,
            },
            Singularity {
                vertex: b,
                index: -1,
            },
        ],
    ] {
        let tc = trivial::trivial_connection_with_loops(&conn, &config, 4, &loops).unwrap();
        assert_eq!(
            tc.field.singularities(&conn).unwrap(),
            sorted(config.clone())
        );
        let mis = index::edge_misfit(&conn, &tc.field.angles, &tc.transport, 4).unwrap();
        assert!(
            mis.iter().all(|x| x.abs() < 1e-9),
            "{:?}",
            mis.iter().fold(0.0f64, |a, b| a.max(b.abs()))
        );
    }
    // genus 1 without loops: a typed error, not a wrong field
    assert!(matches!(
        trivial::trivial_connection(&conn, &[], 4).unwrap_err(),
        FieldsError::FieldUnsupported { .. }
    ));
}

#[test]
fn prescribed_indices_are_checked() {
    let m = generators::icosphere(1).unwrap();
    let conn = Connection::from_embedding(&m).unwrap();
    let err = trivial::trivial_connection(
        &conn,
        &[Singularity {
            vertex: 0,
            index: 4,
        }],
        4,
    )
    .unwrap_err();
    assert!(matches!(
        err,
        FieldsError::IndexSumMismatch {
            sum: 4,
            expected: 8,
            n: 4
        }
    ));
    let err = trivial::trivial_connection(
        &conn,
        &[
            Singularity {
                vertex: 0,
                index: 4,
            },
            Singularity {
                vertex: 0,
                index: 4,
            },
        ],
        4,
    )
    .unwrap_err();
    assert!(matches!(err, FieldsError::BadSingularity { vertex: 0, .. }));
    let err = trivial::trivial_connection(
        &conn,
        &[Singularity {
            vertex: 999,
            index: 8,
        }],
        4,
    )
    .unwrap_err();
    assert!(matches!(
        err,
        FieldsError::BadSingularity { vertex: 999, .. }
    ));
    // a disk has a boundary
    let d = generators::disk(3, 8).unwrap();
    let cd = Connection::from_embedding(&d).unwrap();
    let err = trivial::trivial_connection(
        &cd,
        &[Singularity {
            vertex: 0,
            index: 4,
        }],
        4,
    )
    .unwrap_err();
    assert!(matches!(err, FieldsError::FieldNotClosed { .. }));
    // index input checks
    assert!(index::vertex_indices(&conn, &[0.0; 3], 4).is_err());
    assert!(index::vertex_indices(&conn, &vec![f64::NAN; m.num_faces()], 4).is_err());
    assert!(index::vertex_indices(&conn, &vec![0.0; m.num_faces()], 0).is_err());
}

/// `wrap_angle` maps onto the principal interval (−π, π], both ends included as documented
/// (−π ↦ π), and shifts by whole turns only.
#[test]
fn wrap_angle_is_the_principal_value() {
    use std::f64::consts::PI;
    assert_eq!(wrap_angle(0.0), 0.0);
    assert_eq!(wrap_angle(PI), PI);
    assert_eq!(wrap_angle(-PI), PI);
    for x in [-7.0, -3.5, -1.0, 0.5, 2.0, 3.3, 4.0, 10.0, 100.0] {
        let y = wrap_angle(x);
        assert!(y > -PI && y <= PI, "{x} ↦ {y}");
        let turns = (x - y) / (2.0 * PI);
        assert!((turns - turns.round()).abs() < 1e-12, "{x} ↦ {y}");
    }
    assert!((wrap_angle(1.5 * PI) + 0.5 * PI).abs() < 1e-15);
}

use stokes_fields::crossfield;

/// Every check of a cross field with prescribed cones: recomputed indices, parallel for the
/// method's transport, and close to the Levi-Civita transport (up to a quarter turn).
fn check_cross(conn: &Connection<'_>, angles: &[f64], transport: &[f64], cones: &[Singularity]) {
    let got = index::singularities(conn, angles, 4).unwrap();
    assert_eq!(got, sorted(cones.to_vec()));
    let mis = index::edge_misfit(conn, angles, transport, 4).unwrap();
    let worst = mis.iter().fold(0.0f64, |a, b| a.max(b.abs()));
    assert!(worst < 1e-8, "misfit {worst}");
    let lc = index::edge_misfit(conn, angles, &conn.dual_transport(), 4).unwrap();
    assert!(lc.iter().all(|x| x.abs() < std::f64::consts::FRAC_PI_4));
}

fn spread(m: &Embedded<SurfaceMesh>, k: usize, index: i32) -> Vec<Singularity> {
    let nv = m.num_vertices();
    (0..k)
        .map(|i| Singularity {
            vertex: (i * nv) / k + nv / (2 * k),
            index,
        })
        .collect()
}

#[test]
fn flat_metric_cross_fields_on_a_sphere() {
    let m = generators::icosphere(3).unwrap();
    let conn = Connection::from_embedding(&m).unwrap();
    for config in sphere_configurations(&m) {
        let cf = crossfield::flat_metric_cross_field(&conn, &config, &Default::default()).unwrap();
        assert!(cf.curvature_error < 1e-9);
        assert!(cf.generator_holonomy.is_empty());
        check_cross(&conn, &cf.field.angles, &cf.transport, &config);
        // the flat metric really is flat away from the cones, with quarter-turn cones
        let flat = Connection::from_lengths(&m, &cf.flat_lengths).unwrap();
        for v in 0..m.num_vertices() {
            let want = config
                .iter()
                .find(|s| s.vertex == v)
                .map_or(0.0, |s| s.index as f64 * std::f64::consts::FRAC_PI_2);
            assert!((flat.angle_defect(v) - want).abs() < 1e-8);
        }
    }
}

#[test]
fn flat_metric_cross_fields_of_positive_genus() {
    let t = generators::torus(2.0, 0.7, 24, 12).unwrap();
    let ct = Connection::from_embedding(&t).unwrap();
    let g2 = generators::genus_surface(2, 4).unwrap();
    let cg = Connection::from_embedding(&g2).unwrap();
    let cases: Vec<(&Connection<'_>, Vec<Singularity>)> = vec![
        (&ct, vec![]),
        (
            &ct,
            vec![
                Singularity {
                    vertex: 5 + 12 * 3,
                    index: 1,
                },
                Singularity {
                    vertex: 2 + 12 * 15,
                    index: -1,
                },
            ],
        ),
        (&cg, spread(&g2, 8, -1)),
    ];
    for (conn, cones) in cases {
        let cf = crossfield::flat_metric_cross_field(conn, &cones, &Default::default()).unwrap();
        let g = (2 - conn.mesh().euler_characteristic()) / 2;
        assert_eq!(cf.generator_loops.len() as i64, 2 * g);
        assert!(
            cf.generator_holonomy
                .iter()
                .all(|b| b.abs() <= std::f64::consts::FRAC_PI_4)
        );
        check_cross(conn, &cf.field.angles, &cf.transport, &cones);
        // the corrected flat connection has holonomy ≡ 0 (mod π/2) around every generator
        for lp in &cf.generator_loops {
            let h = crossfield::loop_holonomy_of(conn, &cf.transport, lp).unwrap();
            assert!(crossfield::wrap_quarter(h).abs() < 1e-8, "{h}");
        }
        // and so does the trivial connection with the same singularities
        let tc = crossfield::trivial_connection_any_genus(conn, &cones, 4).unwrap();
        check_cross(conn, &tc.field.angles, &tc.transport, &cones);
    }
}

#[test]
fn generator_dual_loops_follow_the_generators() {
    // on a flat torus the generators' dual loops have trivial holonomy; on the curved torus
    // they close up (BrokenPath would be an error) and are independent (the solve succeeds)
    let t = generators::torus(2.0, 0.6, 10, 8).unwrap();
    let loops = crossfield::generator_dual_loops(&t, 0).unwrap();
    assert_eq!(loops.len(), 2);
    let conn = Connection::from_embedding(&t).unwrap();
    for lp in &loops {
        assert!(conn.loop_holonomy(lp).is_ok());
        // consecutive faces are distinct and adjacent
        assert!(lp.windows(2).all(|w| w[0] != w[1]));
    }
    // a loop around one vertex (its one-ring as an edge path) gives the vertex's face loop
    let s = generators::icosphere(1).unwrap();
    let ring = s.one_ring(0);
    let mut vertices: Vec<usize> = ring.iter().map(|&v| v as usize).collect();
    vertices.push(vertices[0]);
    let edges = vertices
        .windows(2)
        .map(|w| {
            let e = (0..s.num_edges())
                .find(|&e| {
                    let [a, b] = s.edge_vertices(e);
                    (a as usize, b as usize) == (w[0].min(w[1]), w[0].max(w[1]))
                })
                .unwrap();
            (e, if w[0] < w[1] { 1i8 } else { -1 })
        })
        .collect();
    let path = stokes_topology::EdgePath { vertices, edges };
    let lp = crossfield::dual_loop(&s, &path).unwrap();
    let cs = Connection::from_embedding(&s).unwrap();
    // the ring runs counter-clockwise around vertex 0, its left side is the inside: the faces
    // of vertex 0 and the holonomy is the angle defect
    assert!(wrap_angle(cs.loop_holonomy(&lp).unwrap() - cs.angle_defect(0)).abs() < 1e-12);
}

#[test]
fn flat_metric_cones_are_checked() {
    let m = generators::icosphere(1).unwrap();
    let conn = Connection::from_embedding(&m).unwrap();
    let err = crossfield::flat_metric_cross_field(
        &conn,
        &[
            Singularity {
                vertex: 0,
                index: 4,
            },
            Singularity {
                vertex: 5,
                index: 4,
            },
        ],
        &Default::default(),
    )
    .unwrap_err();
    assert!(matches!(err, FieldsError::BadSingularity { vertex: 0, .. }));
    let err = crossfield::flat_metric_cross_field(
        &conn,
        &[Singularity {
            vertex: 0,
            index: 3,
        }],
        &Default::default(),
    )
    .unwrap_err();
    assert!(matches!(
        err,
        FieldsError::IndexSumMismatch {
            sum: 3,
            expected: 8,
            ..
        }
    ));
}

#[test]
fn a_mesh_too_coarse_for_the_flat_metric_gives_a_typed_error() {
    // genus 2 at resolution 3: the conformal distortion next to cone 196 exceeds an eighth of
    // a turn across an edge; the method refuses instead of moving the singularity
    let g2 = generators::genus_surface(2, 3).unwrap();
    let cg = Connection::from_embedding(&g2).unwrap();
    let cones = spread(&g2, 8, -1);
    let err = crossfield::flat_metric_cross_field(&cg, &cones, &Default::default()).unwrap_err();
    assert!(matches!(err, FieldsError::FieldUnsupported { .. }), "{err}");
    // the trivial connection copes on the same mesh
    let tc = crossfield::trivial_connection_any_genus(&cg, &cones, 4).unwrap();
    assert_eq!(tc.field.singularities(&cg).unwrap(), cones);
}
