//! Ricci flow to prescribed cone curvature: convergence, invariants of the flat metric and of
//! its layout, and the typed errors.

use std::f64::consts::PI;
use stokes_complex::{CellComplex, EdgeLengths, Embedded, SurfaceMesh, generators};
use stokes_fields::FieldsError;
use stokes_fields::ricci::{
    BoundaryCondition, Cone, FlatMetric, RicciEvent, RicciOptions, Scheme, ricci_flow,
};

/// The angle opposite `a` by the law of cosines (the slow, independent reference).
fn acos_angle(a: f64, b: f64, c: f64) -> f64 {
    ((b * b + c * c - a * a) / (2.0 * b * c)).acos()
}

/// Checks a converged metric: triangle inequalities, curvature equal to the target by an
/// independent computation, the layout's edge lengths and angle sums.
fn check_metric(flat: &FlatMetric, mesh: &SurfaceMesh, target: &[f64], tol: f64) {
    let l = flat.edge_lengths();
    let he = flat.halfedge_edges();
    let mut theta = vec![0.0; mesh.num_vertices()];
    for (f, face) in flat.faces().iter().enumerate() {
        let fl = [0, 1, 2].map(|c| l[he[3 * f + c] as usize]);
        for c in 0..3 {
            let (a, b, d) = (fl[c], fl[(c + 1) % 3], fl[(c + 2) % 3]);
            assert!(
                a < b + d,
                "face {f} violates the triangle inequality: {fl:?}"
            );
        }
        for c in 0..3 {
            // corner c is opposite half-edge c + 1
            theta[face[c] as usize] += acos_angle(fl[(c + 1) % 3], fl[(c + 2) % 3], fl[c]);
        }
    }
    for v in 0..mesh.num_vertices() {
        let k = if mesh.is_boundary_vertex(v) {
            PI - theta[v]
        } else {
            2.0 * PI - theta[v]
        };
        if !mesh.is_boundary_vertex(v) {
            assert!(
                (k - target[v]).abs() < tol,
                "vertex {v}: K = {k}, K̄ = {}",
                target[v]
            );
        }
    }
    // the layout: every face congruent to the metric's, angle sums at the vertices
    let layout = flat.layout().unwrap();
    let uv = layout.uv();
    let mut lsum = vec![0.0; mesh.num_vertices()];
    for (f, face) in layout.faces().iter().enumerate() {
        for c in 0..3 {
            let (p, q) = (uv[3 * f + c], uv[3 * f + (c + 1) % 3]);
            let d = ((p[0] - q[0]).powi(2) + (p[1] - q[1]).powi(2)).sqrt();
            let m = l[he[3 * f + c] as usize];
            assert!(
                (d - m).abs() < 1e-9 * m.max(1.0),
                "face {f} edge {c}: {d} vs {m}"
            );
            lsum[face[c] as usize] += layout.corner_angle(f, c);
        }
        // counter-clockwise
        let [a, b, c] = [0, 1, 2].map(|c| uv[3 * f + c]);
        assert!((b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]) > 0.0);
    }
    for v in 0..mesh.num_vertices() {
        if !mesh.is_boundary_vertex(v) {
            let want = 2.0 * PI - target[v];
            assert!(
                (lsum[v] - want).abs() < 1e-8,
                "layout angle sum at {v}: {} vs {want}",
                lsum[v]
            );
        }
    }
}

/// Runs the flow and returns the metric and the events.
fn run(
    mesh: &SurfaceMesh,
    lengths: &EdgeLengths,
    cones: &[Cone],
    options: &RicciOptions,
) -> Result<(FlatMetric, Vec<RicciEvent>), FieldsError> {
    let mut events = Vec::new();
    let flat = ricci_flow(mesh, lengths, cones, options, |e| events.push(*e))?;
    Ok((flat, events))
}

fn check_energy_decreases(events: &[RicciEvent]) {
    for w in events.windows(2) {
        let slack = 1e-12 * w[0].energy.abs().max(1.0);
        assert!(
            w[1].energy <= w[0].energy + slack,
            "energy rose at iteration {}: {} → {}",
            w[1].iteration,
            w[0].energy,
            w[1].energy
        );
    }
}

fn converged(mesh: &SurfaceMesh, lengths: &EdgeLengths, cones: &[Cone], name: &str) -> FlatMetric {
    let (flat, events) = run(mesh, lengths, cones, &RicciOptions::default()).unwrap();
    eprintln!(
        "{name}: {} Newton steps, {} flips, error {:e}",
        flat.iterations(),
        flat.flips().len(),
        flat.max_curvature_error()
    );
    assert!(flat.max_curvature_error() <= 1e-10);
    assert!(
        flat.iterations() <= 15,
        "{name}: {} steps",
        flat.iterations()
    );
    assert_eq!(events.len(), flat.iterations() + 1);
    check_energy_decreases(&events);
    let mut target = vec![0.0; mesh.num_vertices()];
    for c in cones {
        target[c.vertex] = c.curvature;
    }
    check_metric(&flat, mesh, &target, 1e-9);
    flat
}

#[test]
fn torus_without_cones_becomes_flat() {
    let t = generators::torus(2.0, 0.6, 30, 12).unwrap();
    let l = EdgeLengths::from_embedding(&t).unwrap();
    let flat = converged(t.complex(), &l, &[], "torus");
    // the metric restricted to one face is the input's up to the conformal scaling
    let u = flat.conformal_factors();
    if flat.is_input_triangulation() {
        for e in 0..t.num_cells(1) {
            let [a, b] = t.complex().edge_vertices(e);
            let want = ((u[a as usize] + u[b as usize]) / 2.0).exp() * l.as_slice()[e];
            assert!((flat.edge_lengths()[e] - want).abs() < 1e-12 * want);
        }
    }
    let k = flat.curvature();
    assert!(k.iter().all(|k| k.abs() < 1e-10));
}

#[test]
fn cube_sphere_with_eight_quarter_turn_cones() {
    let (s, corners) = generators::cube_sphere(12).unwrap();
    let l = EdgeLengths::from_embedding(&s).unwrap();
    let cones: Vec<Cone> = corners.iter().map(|&v| Cone::quarter_turns(v, 1)).collect();
    let flat = converged(s.complex(), &l, &cones, "cube sphere, 8 cones");
    // corner angles for the cross-field code: per corner of the input faces when no flips
    let ang = flat.corner_angles();
    assert_eq!(ang.len(), 3 * s.num_cells(2));
    let at_corner: f64 = (0..ang.len())
        .filter(|&h| flat.faces()[h / 3][h % 3] as usize == corners[3])
        .map(|h| ang[h])
        .sum();
    assert!((at_corner - 1.5 * PI).abs() < 1e-9);
    // the metric runs through stokes-dec
    let intrinsic = flat.to_intrinsic().unwrap();
    assert_eq!(intrinsic.num_cells(2), s.num_cells(2));
    // without flips the metric lives on the input faces: corner 3f + c of input face f
    let no_flips = RicciOptions {
        flips: false,
        ..Default::default()
    };
    let (plain_flat, _) = run(s.complex(), &l, &cones, &no_flips).unwrap();
    assert!(plain_flat.is_input_triangulation());
    assert!(plain_flat.max_curvature_error() < 1e-10);
    let input = s.complex().triangles().unwrap();
    assert_eq!(plain_flat.faces(), &input[..]);
    let u = plain_flat.conformal_factors();
    for e in 0..s.num_cells(1) {
        let [a, b] = s.complex().edge_vertices(e);
        let want = ((u[a as usize] + u[b as usize]) / 2.0).exp() * l.as_slice()[e];
        assert!((plain_flat.edge_lengths()[e] - want).abs() < 1e-12 * want);
    }
    let ang = plain_flat.corner_angles();
    let sum: f64 = (0..ang.len())
        .filter(|&h| input[h / 3][h % 3] as usize == corners[5])
        .map(|h| ang[h])
        .sum();
    assert!((sum - 1.5 * PI).abs() < 1e-9);
    let dec = plain_flat.to_intrinsic().unwrap();
    assert_eq!(dec.lengths().as_slice(), plain_flat.edge_lengths());
}

#[test]
fn cube_sphere_with_four_half_turn_cones() {
    let n = 10;
    let (s, corners) = generators::cube_sphere(n).unwrap();
    let l = EdgeLengths::from_embedding(&s).unwrap();
    // a regular tetrahedron's vertices among the corners: (0,0,0), (1,1,0), (1,0,1), (0,1,1)
    let cones: Vec<Cone> = [0, 3, 5, 6]
        .iter()
        .map(|&k| Cone::quarter_turns(corners[k], 2))
        .collect();
    converged(s.complex(), &l, &cones, "cube sphere, 4 cones");
}

#[test]
fn genus_two_with_eight_negative_cones() {
    let g = generators::genus_surface(2, 2).unwrap();
    let l = EdgeLengths::from_embedding(&g).unwrap();
    let n = g.num_cells(0);
    let cones: Vec<Cone> = (0..8)
        .map(|k| Cone::quarter_turns(k * n / 8 + 3, -1))
        .collect();
    converged(g.complex(), &l, &cones, "genus 2, 8 cones");
}

#[test]
fn disk_with_fixed_boundary_lengths() {
    let d = generators::disk(10, 24).unwrap();
    // lift the disk onto a paraboloid so that it has curvature to remove
    let pos: Vec<[f64; 3]> = d
        .positions()
        .iter()
        .map(|p| [p[0], p[1], 0.6 * (p[0] * p[0] + p[1] * p[1])])
        .collect();
    let (mesh, _) = d.into_parts();
    let e = Embedded::new(mesh, pos).unwrap();
    let mesh = e.complex();
    let l = EdgeLengths::from_embedding(&e).unwrap();
    let centre = (0..mesh.num_vertices())
        .find(|&v| !mesh.is_boundary_vertex(v))
        .unwrap();
    let cones = [Cone::quarter_turns(centre, 1)];
    let flat = converged(mesh, &l, &cones, "disk");
    for v in 0..mesh.num_vertices() {
        if mesh.is_boundary_vertex(v) {
            assert_eq!(flat.conformal_factors()[v], 0.0);
        }
    }
    for e in 0..mesh.num_edges() {
        if mesh.is_boundary_edge(e) {
            assert!((flat.edge_lengths()[e] - l.as_slice()[e]).abs() < 1e-14);
        }
    }
    // a cone on the fixed boundary is refused
    let b = (0..mesh.num_vertices())
        .find(|&v| mesh.is_boundary_vertex(v))
        .unwrap();
    assert!(matches!(
        run(mesh, &l, &[Cone::quarter_turns(b, 1)], &RicciOptions::default()),
        Err(FieldsError::RicciBadCone { vertex, .. }) if vertex == b
    ));
}

#[test]
fn disk_with_geodesic_curvature_boundary_needs_gauss_bonnet() {
    let d = generators::disk(6, 16).unwrap();
    let mesh = d.complex();
    let l = EdgeLengths::from_embedding(&d).unwrap();
    let boundary: Vec<usize> = (0..mesh.num_vertices())
        .filter(|&v| mesh.is_boundary_vertex(v))
        .collect();
    let options = RicciOptions {
        boundary: BoundaryCondition::GeodesicCurvature,
        ..Default::default()
    };
    // a round disk: geodesic curvature 2π/n at each of the n boundary vertices
    let nb = boundary.len() as f64;
    let cones: Vec<Cone> = boundary
        .iter()
        .map(|&v| Cone::radians(v, 2.0 * PI / nb))
        .collect();
    let (flat, events) = run(mesh, &l, &cones, &options).unwrap();
    assert!(flat.max_curvature_error() < 1e-10);
    check_energy_decreases(&events);
    let k = flat.curvature();
    for &v in &boundary {
        assert!((k[v] - 2.0 * PI / nb).abs() < 1e-9);
    }
    // a square: 4 corners of a quarter turn
    let square: Vec<Cone> = (0..4)
        .map(|i| Cone::quarter_turns(boundary[i * boundary.len() / 4], 1))
        .collect();
    let (flat, _) = run(mesh, &l, &square, &options).unwrap();
    assert!(flat.max_curvature_error() < 1e-10);
    // half of it violates Gauss–Bonnet
    assert!(matches!(
        run(mesh, &l, &square[..2], &options),
        Err(FieldsError::RicciGaussBonnet {
            euler_characteristic: 1,
            ..
        })
    ));
}

/// A cube sphere whose cube-surface points are pushed towards a neighbour so that it has
/// sliver triangles (angles under 1°).
fn sliver_sphere() -> (Embedded<SurfaceMesh>, [usize; 8]) {
    let n = 9;
    generators::cube_sphere_with(n, move |p| {
        let mut q = p.map(|x| x as f64 / n as f64);
        // interior grid points with (i + j + k) % 3 == 0 move 99.5 % of the way to the next one
        let interior: Vec<usize> = (0..3).filter(|&a| p[a] != 0 && p[a] != n).collect();
        if interior.len() == 2 && (p[0] + 2 * p[1] + 3 * p[2]) % 3 == 0 {
            let a = interior[0];
            if p[a] + 1 < n {
                q[a] += 0.995 / n as f64;
            }
        }
        q
    })
    .unwrap()
}

fn min_angle(e: &Embedded<SurfaceMesh>) -> f64 {
    let l = EdgeLengths::from_embedding(e).unwrap();
    let m = e.complex();
    let mut min = PI;
    for f in 0..m.num_faces() {
        let fl = [0, 1, 2].map(|c| l.as_slice()[m.edge(3 * f + c)]);
        for c in 0..3 {
            min = min.min(acos_angle(fl[c], fl[(c + 1) % 3], fl[(c + 2) % 3]));
        }
    }
    min
}

#[test]
fn slivers_converge_with_flips_and_fail_typed_without() {
    let (s, corners) = sliver_sphere();
    assert!(
        min_angle(&s) < PI / 180.0,
        "min angle {}°",
        min_angle(&s).to_degrees()
    );
    let l = EdgeLengths::from_embedding(&s).unwrap();
    // a strong target: all the curvature of the sphere in one small patch, two cones of 3
    // quarter turns and two of 1 at a corner and its neighbours
    let ring = s.complex().one_ring(corners[0]);
    let cones = [
        Cone::quarter_turns(corners[0], 3),
        Cone::quarter_turns(ring[0] as usize, 3),
        Cone::quarter_turns(ring[1] as usize, 1),
        Cone::quarter_turns(ring[2] as usize, 1),
    ];
    let flat = converged(s.complex(), &l, &cones, "slivers");
    assert!(!flat.flips().is_empty());
    let no_flips = RicciOptions {
        flips: false,
        ..Default::default()
    };
    match run(s.complex(), &l, &cones, &no_flips) {
        Err(FieldsError::RicciTriangleInequality { face, lengths, .. }) => {
            eprintln!("without flips: face {face} degenerates, lengths {lengths:?}");
            assert!(face < s.num_cells(2));
        }
        Err(FieldsError::RicciNoConvergence { max_error, .. }) => {
            eprintln!("without flips: no convergence, error {max_error:e}");
        }
        Err(FieldsError::RicciLineSearch { max_error, .. }) => {
            eprintln!("without flips: line search failed, error {max_error:e}");
        }
        Err(e) => panic!("unexpected error {e}"),
        Ok(f) => panic!(
            "expected a failure without flips, converged in {} steps",
            f.0.iterations()
        ),
    } // the circle packings do not flip; their metrics (radii from the mesh) still carry this
    // target here
    let mut target = vec![0.0; s.num_cells(0)];
    for c in &cones {
        target[c.vertex] = c.curvature;
    }
    for scheme in [Scheme::Tangential, Scheme::Inversive] {
        let options = RicciOptions {
            scheme,
            ..Default::default()
        };
        let (f, events) = run(s.complex(), &l, &cones, &options).unwrap();
        assert!(f.flips().is_empty());
        check_energy_decreases(&events);
        check_metric(&f, s.complex(), &target, 1e-9);
    }
}

#[test]
fn circle_packing_schemes() {
    let (s, corners) = generators::cube_sphere(6).unwrap();
    let l = EdgeLengths::from_embedding(&s).unwrap();
    let cones: Vec<Cone> = corners.iter().map(|&v| Cone::quarter_turns(v, 1)).collect();
    for scheme in [Scheme::Inversive, Scheme::Tangential] {
        let options = RicciOptions {
            scheme,
            ..Default::default()
        };
        match run(s.complex(), &l, &cones, &options) {
            Ok((flat, events)) => {
                eprintln!("{scheme:?}: {} steps", flat.iterations());
                assert!(flat.max_curvature_error() < 1e-10);
                check_energy_decreases(&events);
                let mut target = vec![0.0; s.num_cells(0)];
                for c in &cones {
                    target[c.vertex] = c.curvature;
                }
                check_metric(&flat, s.complex(), &target, 1e-9);
            }
            Err(e) => panic!("{scheme:?}: {e}"),
        }
    }
}

#[test]
fn validation_errors_carry_the_numbers() {
    let (s, corners) = generators::cube_sphere(4).unwrap();
    let mesh = s.complex();
    let l = EdgeLengths::from_embedding(&s).unwrap();
    let o = RicciOptions::default();
    // Gauss–Bonnet: 7 quarter turns on a sphere
    let seven: Vec<Cone> = corners[..7]
        .iter()
        .map(|&v| Cone::quarter_turns(v, 1))
        .collect();
    match run(mesh, &l, &seven, &o) {
        Err(FieldsError::RicciGaussBonnet {
            sum,
            expected,
            euler_characteristic,
        }) => {
            assert!((sum - 3.5 * PI).abs() < 1e-12);
            assert!((expected - 4.0 * PI).abs() < 1e-12);
            assert_eq!(euler_characteristic, 2);
        }
        other => panic!("{other:?}"),
    }
    // no target on a sphere
    assert!(matches!(
        run(mesh, &l, &[], &o),
        Err(FieldsError::RicciGaussBonnet { .. })
    ));
    // a cone on a missing vertex
    let n = mesh.num_vertices();
    let mut bad: Vec<Cone> = corners.iter().map(|&v| Cone::quarter_turns(v, 1)).collect();
    bad[2].vertex = n + 5;
    match run(mesh, &l, &bad, &o) {
        Err(FieldsError::RicciBadCone { vertex, reason, .. }) => {
            assert_eq!(vertex, n + 5);
            assert!(reason.contains(&n.to_string()), "{reason}");
        }
        other => panic!("{other:?}"),
    }
    // a cone angle ≤ 0 (4 quarter turns) and a repeated vertex
    let mut big: Vec<Cone> = corners[..4]
        .iter()
        .map(|&v| Cone::quarter_turns(v, 2))
        .collect();
    big[0] = Cone::quarter_turns(corners[0], 4);
    big[1] = Cone::quarter_turns(corners[1], 0);
    assert!(matches!(
        run(mesh, &l, &big, &o),
        Err(FieldsError::RicciBadCone { vertex, .. }) if vertex == corners[0]
    ));
    let twice = [
        Cone::quarter_turns(corners[0], 4),
        Cone::quarter_turns(corners[0], 4),
    ];
    assert!(matches!(
        run(mesh, &l, &twice, &o),
        Err(FieldsError::RicciBadCone { .. })
    ));
    // the iteration cap
    let cones: Vec<Cone> = corners.iter().map(|&v| Cone::quarter_turns(v, 1)).collect();
    let capped = RicciOptions {
        max_iterations: 1,
        ..Default::default()
    };
    match run(mesh, &l, &cones, &capped) {
        Err(FieldsError::RicciNoConvergence {
            iterations,
            max_error,
            tolerance,
            ..
        }) => {
            assert_eq!(iterations, 1);
            assert!(max_error > 1e-10 && max_error.is_finite());
            assert_eq!(tolerance, 1e-10);
        }
        other => panic!("{other:?}"),
    }
    // bad options and a non-triangle mesh
    let neg = RicciOptions {
        tolerance: -1.0,
        ..Default::default()
    };
    assert!(matches!(
        run(mesh, &l, &cones, &neg),
        Err(FieldsError::FieldInvalidParameter {
            name: "tolerance",
            ..
        })
    ));
    let quad = SurfaceMesh::new(
        4,
        &stokes_complex::FaceList::from_polygons(&[vec![0u32, 1, 2, 3]]),
    );
    if let Ok(q) = quad {
        let ql = EdgeLengths::new(&q, vec![1.0; q.num_edges()]).unwrap();
        assert!(matches!(
            run(&q, &ql, &[], &o),
            Err(FieldsError::FieldNotTriangle { face: 0, len: 4 })
        ));
    }
}

#[test]
fn layout_writes_an_obj_with_texture_coordinates() {
    let t = generators::torus(2.0, 0.7, 16, 8).unwrap();
    let l = EdgeLengths::from_embedding(&t).unwrap();
    let flat = ricci_flow(t.complex(), &l, &[], &RicciOptions::default(), |_| {}).unwrap();
    let layout = flat.layout().unwrap();
    let dir = std::env::temp_dir().join(format!("stokes-ricci-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("flat.obj");
    layout.write_obj(&path, Some(t.positions())).unwrap();
    let text = std::fs::read_to_string(&path).unwrap();
    let nv = text.lines().filter(|l| l.starts_with("v ")).count();
    let nvt = text.lines().filter(|l| l.starts_with("vt ")).count();
    let nf = text.lines().filter(|l| l.starts_with("f ")).count();
    assert_eq!(nv, t.num_cells(0));
    // the faces unfolded along a spanning tree form a disk: F + 2 texture vertices
    assert_eq!(nvt, t.num_cells(2) + 2);
    assert_eq!(layout.uv_vertices().len(), t.num_cells(2) + 2);
    for (k, &i) in layout.uv_index().iter().enumerate() {
        assert_eq!(layout.uv()[k], layout.uv_vertices()[i as usize]);
    }
    assert_eq!(nf, t.num_cells(2));
    assert!(text.lines().any(|l| l.starts_with("f ") && l.contains('/')));
    // the same bytes through a bare writer; a wrong position count is refused before writing
    let mut bytes = Vec::new();
    layout
        .write_obj_to(&mut bytes, Some(t.positions()))
        .unwrap();
    assert_eq!(bytes, text.as_bytes());
    let mut none = Vec::new();
    assert!(
        layout
            .write_obj_to(&mut none, Some(&t.positions()[1..]))
            .is_err()
    );
    assert!(none.is_empty());
    // the mesh reads back with the same faces
    let back = stokes_complex::io::read_mesh(&path).unwrap();
    assert_eq!(back.faces.len(), t.num_cells(2));
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn inversive_packing_stalls_at_its_cap_where_yamabe_converges() {
    // a thin torus with a 3-quarter-turn cone next to a −3 one
    let t = generators::torus(2.0, 0.3, 40, 8).unwrap();
    let l = EdgeLengths::from_embedding(&t).unwrap();
    let cones = [Cone::quarter_turns(0, 3), Cone::quarter_turns(1, -3)];
    converged(t.complex(), &l, &cones, "torus, cones 3 and −3");
    // the inversive packing and vertex scaling without flips stall against a degenerating
    // face: every step is cut short by its triangle inequality. At the cap that is a
    // non-convergence with the residual reached (the accepted metric is valid), naming the
    // face — not a triangle-inequality error about a trial step that was never taken
    for (what, options) in [
        (
            "inversive",
            RicciOptions {
                scheme: Scheme::Inversive,
                ..Default::default()
            },
        ),
        (
            "no flips, capped at 1",
            RicciOptions {
                flips: false,
                max_iterations: 1,
                ..Default::default()
            },
        ),
        (
            "inversive, capped at 2",
            RicciOptions {
                scheme: Scheme::Inversive,
                max_iterations: 2,
                ..Default::default()
            },
        ),
    ] {
        let mut events = Vec::new();
        match ricci_flow(t.complex(), &l, &cones, &options, |e| events.push(*e)) {
            Err(FieldsError::RicciNoConvergence {
                iterations,
                max_error,
                tolerance,
                limiting_face,
            }) => {
                assert_eq!(iterations, options.max_iterations, "{what}");
                assert_eq!(tolerance, options.tolerance, "{what}");
                assert!(max_error > tolerance && max_error.is_finite(), "{what}");
                // the residual is that of the last accepted metric, as the observer saw it
                let last = events.last().unwrap();
                assert_eq!(last.iteration, iterations, "{what}");
                assert_eq!(last.max_curvature_error, max_error, "{what}");
                let face = limiting_face.unwrap_or_else(|| panic!("{what}: no limiting face"));
                assert!(face < t.num_cells(2), "{what}");
            }
            other => panic!("{what}: expected a non-convergence, got {other:?}"),
        }
    }
}

#[test]
fn unsuitable_meshes_and_metrics_are_typed_errors() {
    let o = RicciOptions::default();
    // non-orientable
    let k = generators::klein_bottle(8, 6).unwrap();
    let kl = EdgeLengths::from_embedding(&k).unwrap();
    assert!(matches!(
        run(k.complex(), &kl, &[], &o),
        Err(FieldsError::FieldNotOrientable)
    ));
    // two components
    let two = SurfaceMesh::from_triangles(
        8,
        &[
            [0, 1, 2],
            [0, 2, 3],
            [0, 3, 1],
            [1, 3, 2],
            [4, 5, 6],
            [4, 6, 7],
            [4, 7, 5],
            [5, 7, 6],
        ],
    )
    .unwrap();
    let tl = EdgeLengths::new(&two, vec![1.0; two.num_edges()]).unwrap();
    assert!(matches!(
        run(&two, &tl, &[], &o),
        Err(FieldsError::FieldUnsupported { .. })
    ));
    // an input metric that is not Euclidean on some face
    let (s, corners) = generators::cube_sphere(3).unwrap();
    let mut bad = EdgeLengths::from_embedding(&s).unwrap().as_slice().to_vec();
    let e = s.complex().edge(3 * 5);
    bad[e] = 10.0;
    let bad = EdgeLengths::new(s.complex(), bad).unwrap();
    let cones: Vec<Cone> = corners.iter().map(|&v| Cone::quarter_turns(v, 1)).collect();
    match run(s.complex(), &bad, &cones, &o) {
        Err(FieldsError::RicciTriangleInequality {
            iteration: 0,
            lengths,
            ..
        }) => assert!(lengths.contains(&10.0)),
        other => panic!("{other:?}"),
    }
    // an unreferenced vertex is kept out of the flow; a cone there is refused
    let t = generators::torus(2.0, 0.7, 12, 6).unwrap();
    let n = t.num_cells(0);
    let tris = t.complex().triangles().unwrap();
    let m = SurfaceMesh::from_triangles(n + 1, &tris).unwrap();
    let ml = EdgeLengths::new(
        &m,
        EdgeLengths::from_embedding(&t).unwrap().as_slice().to_vec(),
    )
    .unwrap();
    let (flat, _) = run(&m, &ml, &[], &o).unwrap();
    assert_eq!(flat.conformal_factors()[n], 0.0);
    assert!(matches!(
        run(&m, &ml, &[Cone::quarter_turns(n, 1), Cone::quarter_turns(0, -1)], &o),
        Err(FieldsError::RicciBadCone { vertex, .. }) if vertex == n
    ));
}
