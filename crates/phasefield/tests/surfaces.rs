//! Ambrosio–Tortorelli on digital surfaces and triangle meshes: feature delineation, mesh
//! denoising, segmentation, inpainting, and one solver on three kinds of complex.

use stokes_complex::{
    CellComplex, CubicalComplex, DigitalSurface, Embedded, SurfaceMesh, generators,
};
use stokes_dec::{Calculus, Dim2};
use stokes_phasefield::digital::{
    self, FeatureOptions, integral_invariant_normals, smallest_eigenvector, surfel_centre,
    voxel_cube, voxel_cylinder,
};
use stokes_phasefield::mesh::{
    self, MeshDual, MeshOptions, MeshSegmentOptions, add_vertex_noise, cube_mesh, face_normals,
    triangles,
};
use stokes_phasefield::surfaces::{angle_deg, face_mean, regularize_face_field};
use stokes_phasefield::synthetic::Rng;
use stokes_phasefield::{PhaseFieldError, Schedule, SolverStrategy};

/// The fraction of `xs` for which `p` holds.
fn fraction<T>(xs: &[T], p: impl Fn(&T) -> bool) -> f64 {
    xs.iter().filter(|x| p(x)).count() as f64 / xs.len().max(1) as f64
}

/// Checks the feature criteria of docs/phasefield.md: every surfel within 2 of an edge has
/// v < ½, every surfel farther than 3 has v ≥ ½.
fn check_features(
    f: &digital::Features,
    dist: impl Fn(&stokes_complex::Surfel) -> f64,
    what: &str,
) {
    let near: Vec<f64> = f
        .surface
        .surfels()
        .iter()
        .zip(&f.surfel_v)
        .filter(|(s, _)| dist(s) <= 2.0)
        .map(|(_, v)| *v)
        .collect();
    let far: Vec<f64> = f
        .surface
        .surfels()
        .iter()
        .zip(&f.surfel_v)
        .filter(|(s, _)| dist(s) > 3.0)
        .map(|(_, v)| *v)
        .collect();
    assert!(!near.is_empty() && !far.is_empty());
    let low = fraction(&near, |&v| v < 0.5);
    let high = fraction(&far, |&v| v >= 0.5);
    eprintln!(
        "{what}: near {} low {low:.3}, far {} high {high:.3}",
        near.len(),
        far.len()
    );
    assert!(
        low == 1.0,
        "{what}: only {low} of the surfels near an edge have low v"
    );
    assert!(
        high == 1.0,
        "{what}: only {high} of the surfels far from edges have high v"
    );
}

#[test]
fn features_on_a_voxel_cube() {
    // the cube [2, 18]³ in a 20³ volume
    let vol = voxel_cube(20, 2).unwrap();
    let f = digital::features(&vol, &FeatureOptions::default(), |_| {}).unwrap();
    let (lo, hi) = (2.0, 18.0);
    let dist = |s: &stokes_complex::Surfel| {
        let c = surfel_centre(s);
        (0..3)
            .filter(|&a| a != s.axis as usize)
            .map(|a| (c[a] - lo).abs().min((c[a] - hi).abs()))
            .fold(f64::INFINITY, f64::min)
    };
    check_features(&f, dist, "cube");
    // away from the edges the regularised normals stay within 5° of the side normals, 3° on
    // average (measured 4.71° and 2.62°; the estimated ones are exact there: the ball does
    // not reach the edge; u bleeds a little across the band of low v)
    let far: Vec<(f64, f64)> = f
        .surface
        .surfels()
        .iter()
        .zip(f.normals.iter().zip(&f.estimated))
        .filter(|(s, _)| dist(s) > 3.0)
        .map(|(s, (n, e))| (angle_deg(*n, s.normal()), angle_deg(*e, s.normal())))
        .collect();
    let k = far.len() as f64;
    let mean_u = far.iter().map(|x| x.0).sum::<f64>() / k;
    let mean_g = far.iter().map(|x| x.1).sum::<f64>() / k;
    let max_u = far.iter().map(|x| x.0).fold(0.0, f64::max);
    eprintln!(
        "cube normals far from edges: estimated {mean_g:.2}°, regularised {mean_u:.2}° (max {max_u:.2}°)"
    );
    assert!(mean_g < 1e-9 && mean_u < 3.0 && max_u < 5.0);
}

#[test]
fn features_on_a_voxel_cylinder() {
    // radius 8 around the axis (12, 12), z in [3, 21)
    let vol = voxel_cylinder(24, 8.0, 3).unwrap();
    let f = digital::features(&vol, &FeatureOptions::default(), |_| {}).unwrap();
    let dist = |s: &stokes_complex::Surfel| {
        let c = surfel_centre(s);
        let rho = ((c[0] - 12.0).powi(2) + (c[1] - 12.0).powi(2)).sqrt();
        let to_rim_z = (c[2] - 3.0).abs().min((c[2] - 21.0).abs());
        if s.axis == 2 {
            (8.0 - rho).abs()
        } else {
            to_rim_z
        }
    };
    check_features(&f, dist, "cylinder");
}

#[test]
fn integral_invariant_normals_of_a_ball() {
    let vol = generators::voxel_ball(24, 10.0 / 12.0).unwrap();
    let s = DigitalSurface::new(&vol, 1.0, Default::default()).unwrap();
    let n = integral_invariant_normals(&vol, &s, 3.0).unwrap();
    let mut err = 0.0;
    let mut trivial = 0.0;
    for (sf, n) in s.surfels().iter().zip(&n) {
        let c = surfel_centre(sf);
        let r = [c[0] - 12.0, c[1] - 12.0, c[2] - 12.0];
        err += angle_deg(*n, r);
        trivial += angle_deg(sf.normal(), r);
    }
    let k = n.len() as f64;
    eprintln!(
        "ball normals: mean error {:.2}°, trivial {:.2}°",
        err / k,
        trivial / k
    );
    // docs/phasefield.md: mean error 3.4° against 45° for the raw surfel normals (measured
    // 3.43° and 45.04°)
    assert!(err / k < 3.6, "mean error {}°", err / k);
    assert!(trivial / k > 44.0, "raw surfel normals {}°", trivial / k);
    assert!(matches!(
        integral_invariant_normals(&vol, &s, 0.5),
        Err(PhaseFieldError::InvalidParameter { name: "radius", .. })
    ));
}

#[test]
fn jacobi_eigenvector() {
    // eigenvalues 1, 2, 5 in a rotated frame
    let q = [
        [2.0f64 / 3.0, -2.0 / 3.0, 1.0 / 3.0],
        [2.0 / 3.0, 1.0 / 3.0, -2.0 / 3.0],
        [1.0 / 3.0, 2.0 / 3.0, 2.0 / 3.0],
    ];
    let l = [5.0, 1.0, 2.0];
    let mut m = [[0.0; 3]; 3];
    for i in 0..3 {
        for j in 0..3 {
            m[i][j] = (0..3).map(|k| q[i][k] * l[k] * q[j][k]).sum();
        }
    }
    let e = smallest_eigenvector(m);
    let want = [q[0][1], q[1][1], q[2][1]];
    let d: f64 = (0..3).map(|i| e[i] * want[i]).sum();
    assert!((d.abs() - 1.0).abs() < 1e-12, "{e:?} vs {want:?}");
}

/// The true (clean) face normals and the edges between faces of different sides.
fn cube_truth(n: usize) -> (Embedded<SurfaceMesh>, Vec<[f64; 3]>, Vec<usize>) {
    let clean = cube_mesh(n).unwrap();
    let tris = triangles(clean.complex()).unwrap();
    let (normals, _) = face_normals(&tris, clean.positions()).unwrap();
    let sm = clean.complex();
    let sharp = (0..sm.num_edges())
        .filter(|&e| {
            let h = sm.edge_halfedge(e);
            let (f, g) = (sm.face(h), sm.face(sm.twin(h) as usize));
            angle_deg(normals[f], normals[g]) > 45.0
        })
        .collect();
    (clean, normals, sharp)
}

fn edge_faces(sm: &SurfaceMesh, e: usize) -> (usize, usize) {
    let h = sm.edge_halfedge(e);
    (sm.face(h), sm.face(sm.twin(h) as usize))
}

#[test]
fn cube_mesh_is_a_closed_sphere() {
    let c = cube_mesh(4).unwrap();
    assert_eq!(c.complex().num_faces(), 12 * 16);
    assert_eq!(c.complex().num_vertices(), 6 * 16 + 2);
    assert_eq!(c.euler_characteristic(), 2);
    assert!(c.complex().boundary_facets().is_empty());
    let tris = triangles(c.complex()).unwrap();
    let (n, a) = face_normals(&tris, c.positions()).unwrap();
    // outward: the normal points away from the centre
    for (t, n) in tris.iter().zip(&n) {
        let p = c.positions()[t[0]];
        let r = [p[0] - 0.5, p[1] - 0.5, p[2] - 0.5];
        assert!(r[0] * n[0] + r[1] * n[1] + r[2] * n[2] > 0.0);
    }
    assert!((a.iter().sum::<f64>() - 6.0).abs() < 1e-12);
}

/// Denoises the 12-per-side cube with noise σ (a fraction of its side); returns the mean
/// normal error before and after, the worst dihedral error at the true edges, and whether v
/// is low on them.
fn denoise_cube(sigma: f64, seed: u64) -> (f64, f64, f64, f64) {
    let n = 12; // 1728 triangles, mean edge length ≈ 0.09
    let (clean, truth, sharp) = cube_truth(n);
    assert_eq!(sharp.len(), 12 * n);
    let noisy = add_vertex_noise(&clean, sigma, seed).unwrap();
    let tris = triangles(noisy.complex()).unwrap();
    let (g, _) = face_normals(&tris, noisy.positions()).unwrap();
    let before = mesh::mean_angle_deg(&g, &truth);
    let r = mesh::denoise_mesh(&noisy, &MeshOptions::default(), |_| {}).unwrap();
    // only positions moved
    assert_eq!(r.positions.len(), noisy.positions().len());
    let (after_n, _) = face_normals(&tris, &r.positions).unwrap();
    let after = mesh::mean_angle_deg(&after_n, &truth);
    let sm = noisy.complex();
    let worst = sharp
        .iter()
        .map(|&e| {
            let (f, g) = edge_faces(sm, e);
            (angle_deg(after_n[f], after_n[g]) - 90.0).abs()
        })
        .fold(0.0, f64::max);
    let ev = |e: usize| {
        let [a, b] = sm.edge_vertices(e);
        (r.v[a as usize] + r.v[b as usize]) / 2.0
    };
    let low = fraction(&sharp, |&e| ev(e) < 0.5);
    eprintln!(
        "denoise σ = {sigma}: mean normal error {before:.2}° → {after:.2}°, worst dihedral error \
         {worst:.2}°, v low on {low:.3} of the true edges, {} rounds",
        r.iterations
    );
    (before, after, worst, low)
}

#[test]
fn mesh_denoising_of_a_noisy_cube() {
    // σ = 2% of the side (about a quarter of the mean edge length), docs/phasefield.md: the
    // mean normal error drops from 25–27.4° to 0.95–1.73° (measured, seeds 1 to 5: 26.59 →
    // 1.32, 25.21 → 0.95, 25.98 → 1.47, 27.40 → 1.73, 25.68 → 1.69), and every dihedral
    // angle at the true edges is within 2° of 90° for 4 seeds of 5 (worst 0.90°, 1.04°,
    // 0.80°, —, 1.81°; with seed 4 the crease near one corner runs along the next row of
    // mesh edges, 88.6° off)
    let mut good = 0;
    for seed in 1..=5 {
        let (before, after, worst, low) = denoise_cube(0.02, seed);
        assert!(before > 25.0, "seed {seed}: the noise gives {before}°");
        assert!(after <= 1.8, "seed {seed}: {before} → {after}");
        assert!(low >= 0.99, "seed {seed}: v low on {low} of the true edges");
        if worst <= 2.0 {
            good += 1;
        }
    }
    assert!(
        good >= 4,
        "only {good} of 5 runs keep every true edge at 90° ± 2°"
    );
    // σ = 0.5% and 1% (measured: 6.16° → 0.15°, worst dihedral 0.52°; 12.03° → 0.24°, 0.74°)
    for (sigma, seed) in [(0.005, 1), (0.01, 2)] {
        let (before, after, worst, low) = denoise_cube(sigma, seed);
        assert!(after <= 0.3, "σ = {sigma}: {before} → {after}");
        assert!(
            worst <= 1.0,
            "σ = {sigma}: a dihedral angle at a true edge is {worst}° off 90°"
        );
        assert!(low >= 0.99, "σ = {sigma}: v low on {low} of the true edges");
    }
}

#[test]
fn mesh_segmentation_of_a_noisy_cube() {
    for sigma in [0.005, 0.01, 0.02] {
        let (clean, truth, _) = cube_truth(12);
        let noisy = add_vertex_noise(&clean, sigma, 5).unwrap();
        let (_, s) = mesh::segment_mesh(
            &noisy,
            &MeshOptions::default(),
            &MeshSegmentOptions::default(),
            |_| {},
        )
        .unwrap();
        assert_eq!(s.regions, 6, "σ = {sigma}: {:?}", s.sizes);
        // each region is one side: all its faces share the true normal
        for l in 0..6 {
            let faces: Vec<usize> = (0..truth.len()).filter(|&f| s.labels[f] == l).collect();
            let n0 = truth[faces[0]];
            let agree = fraction(&faces, |&f| angle_deg(truth[f], n0) < 1.0);
            assert!(
                agree > 0.95,
                "σ = {sigma}: region {l} mixes sides ({agree})"
            );
        }
    }
}

#[test]
fn mesh_inpainting_restores_a_sharp_edge() {
    let (clean, truth, _) = cube_truth(12);
    let tris = triangles(clean.complex()).unwrap();
    // the faces with a centroid within 0.22 of the midpoint of the edge x = z = 1
    let mid = [1.0, 0.5, 1.0];
    let mask: Vec<usize> = (0..tris.len())
        .filter(|&f| {
            let c: [f64; 3] = std::array::from_fn(|k| {
                tris[f]
                    .iter()
                    .map(|&i| clean.positions()[i][k])
                    .sum::<f64>()
                    / 3.0
            });
            ((c[0] - mid[0]).powi(2) + (c[1] - mid[1]).powi(2) + (c[2] - mid[2]).powi(2)).sqrt()
                < 0.22
        })
        .collect();
    // both sides of the edge are in the mask
    assert!(mask.iter().any(|&f| truth[f][0] > 0.9) && mask.iter().any(|&f| truth[f][2] > 0.9));
    // scramble the hole: its inner vertices are unknown too
    let mut rng = Rng::new(9);
    let mut p = clean.positions().to_vec();
    let known = mesh::known_faces(tris.len(), &mask).unwrap();
    let mut on_known = vec![false; p.len()];
    for (t, &k) in tris.iter().zip(&known) {
        if k {
            t.iter().for_each(|&i| on_known[i] = true);
        }
    }
    let inner = on_known.iter().filter(|&&k| !k).count();
    assert!(inner >= 5);
    for (x, &k) in p.iter_mut().zip(&on_known) {
        if !k {
            x.iter_mut().for_each(|c| *c += 0.3 * (rng.uniform() - 0.5));
        }
    }
    let holed = Embedded::new(clean.complex().clone(), p).unwrap();
    let worst = |pos: &[[f64; 3]]| {
        let (n, _) = face_normals(&tris, pos).unwrap();
        mask.iter()
            .map(|&f| angle_deg(n[f], truth[f]))
            .fold(0.0, f64::max)
    };
    let plain = mesh::fill_hole(&holed, &mask).unwrap();
    let r = mesh::inpaint_mesh(&holed, &mask, &MeshOptions::default(), |_| {}).unwrap();
    let (wp, wa) = (worst(&plain), worst(&r.positions));
    eprintln!(
        "inpainting: worst normal error plain {wp:.2}°, AT {wa:.2}° ({} rounds)",
        r.iterations
    );
    // docs/phasefield.md: 0.52° against 50.9° for plain hole filling
    assert!(wa < 0.6, "AT inpainting leaves a normal {wa}° off");
    assert!(wp > 50.0, "plain filling should round the edge off ({wp}°)");
    // the known vertices did not move
    for (i, k) in on_known.iter().enumerate() {
        if *k {
            assert_eq!(r.positions[i], holed.positions()[i]);
        }
    }
}

#[test]
fn mesh_errors_are_typed() {
    let c = cube_mesh(3).unwrap();
    let o = MeshOptions::default();
    assert!(matches!(
        mesh::inpaint_mesh(&c, &[0, 500], &o, |_| {}),
        Err(PhaseFieldError::FaceOutOfRange {
            face: 500,
            faces: 108
        })
    ));
    let all: Vec<usize> = (0..108).collect();
    assert!(matches!(
        mesh::inpaint_mesh(&c, &all, &o, |_| {}),
        Err(PhaseFieldError::InvalidParameter { name: "mask", .. })
    ));
    // the split squares have zero circumcentric ⋆₁ on their diagonals
    let circ = MeshOptions {
        dual: MeshDual::Circumcentric,
        ..MeshOptions::default()
    };
    assert!(matches!(
        mesh::denoise_mesh(&c, &circ, |_| {}),
        Err(PhaseFieldError::NonPositiveStar { .. })
    ));
    // a collapsed face is named
    let mut p = c.positions().to_vec();
    let t = triangles(c.complex()).unwrap()[7];
    p[t[1]] = p[t[0]];
    let bad = Embedded::new(c.complex().clone(), p).unwrap();
    assert!(matches!(
        mesh::denoise_mesh(&bad, &o, |_| {}),
        Err(PhaseFieldError::DegenerateFace { face: 7, .. })
    ));
    // quads are refused
    let quads = DigitalSurface::new(&voxel_cube(4, 1).unwrap(), 1.0, Default::default()).unwrap();
    assert!(matches!(
        mesh::denoise_mesh(quads.mesh(), &o, |_| {}),
        Err(PhaseFieldError::NotTriangle {
            face: 0,
            vertices: 4
        })
    ));
    assert!(matches!(
        mesh::denoise_mesh(
            &c,
            &MeshOptions {
                alpha: -1.0,
                ..o.clone()
            },
            |_| {}
        ),
        Err(PhaseFieldError::NonPositive { name: "alpha", .. })
    ));
}

/// One step function with noise, three complexes, the same solver: the jump is found.
#[test]
fn one_solver_on_pixels_digital_surface_and_mesh() {
    fn run<G: stokes_dec::Geometry>(
        calc: &Calculus<G, Dim2>,
        centres: &[[f64; 3]],
        scale: f64,
        what: &str,
    ) {
        let clean: Vec<f64> = centres
            .iter()
            .map(|c| if c[0] < 0.0 { 0.0 } else { 1.0 })
            .collect();
        let mut rng = Rng::new(4);
        let g: Vec<f64> = clean.iter().map(|x| x + 0.1 * rng.normal()).collect();
        let schedule = Schedule {
            epsilons: vec![2.0 * scale, scale, 0.5 * scale],
            lambdas: vec![0.01 / scale],
            ..Schedule::default()
        };
        let r = regularize_face_field(
            calc,
            std::slice::from_ref(&g),
            None,
            0.1 / (scale * scale),
            &schedule,
            SolverStrategy::default(),
            None,
            |_| {},
        )
        .unwrap();
        let err = |x: &[f64]| {
            x.iter()
                .zip(&clean)
                .map(|(a, b)| (a - b).abs())
                .sum::<f64>()
                / x.len() as f64
        };
        let fv = face_mean(calc.geometry(), &r.v).unwrap();
        let near: Vec<f64> = centres
            .iter()
            .zip(&fv)
            .filter(|(c, _)| c[0].abs() < 0.6 * scale)
            .map(|(_, v)| *v)
            .collect();
        let far: Vec<f64> = centres
            .iter()
            .zip(&fv)
            .filter(|(c, _)| c[0].abs() > 3.0 * scale)
            .map(|(_, v)| *v)
            .collect();
        eprintln!(
            "{what}: error {:.4} → {:.4}, near-jump v mean {:.3}, far v ≥ 0.8: {:.3}",
            err(&g),
            err(&r.u[0]),
            near.iter().sum::<f64>() / near.len() as f64,
            fraction(&far, |&v| v >= 0.8)
        );
        assert!(err(&r.u[0]) < 0.5 * err(&g), "{what}");
        assert!(
            near.iter().sum::<f64>() / (near.len() as f64) < 0.5,
            "{what}"
        );
        assert!(fraction(&far, |&v| v >= 0.8) > 0.95, "{what}");
    }
    fn centres<C: CellComplex>(
        c: &C,
        pos: impl Fn(usize) -> [f64; 3],
        shift: [f64; 3],
    ) -> Vec<[f64; 3]> {
        (0..c.num_cells(2))
            .map(|f| {
                let vs = c.cell_vertices(2, f);
                std::array::from_fn(|k| {
                    vs.iter().map(|&v| pos(v as usize)[k]).sum::<f64>() / vs.len() as f64 - shift[k]
                })
            })
            .collect()
    }
    // pixels
    let grid = CubicalComplex::grid(&[24, 24], 1.0).unwrap();
    let cg = centres(&grid, |v| grid.vertex_position(v), [12.0, 12.0, 0.0]);
    run(
        &Calculus::<_, Dim2>::new(&grid).unwrap(),
        &cg,
        1.0,
        "pixel grid",
    );
    // digital surface of a ball
    let vol = generators::voxel_ball(20, 0.8).unwrap();
    let ds = DigitalSurface::new(&vol, 1.0, Default::default()).unwrap();
    let p = ds.mesh().positions().to_vec();
    let cd = centres(&ds, |v| p[v], [10.0, 10.0, 10.0]);
    run(
        &Calculus::<_, Dim2>::new(&ds).unwrap(),
        &cd,
        1.0,
        "digital surface",
    );
    // triangle mesh with circumcentric stars (an icosphere is acute)
    let sphere = generators::icosphere(3).unwrap();
    let h = mesh::mean_edge_length(sphere.complex(), sphere.positions());
    let cs = centres(&sphere, |v| sphere.positions()[v], [0.0; 3]);
    run(
        &Calculus::<_, Dim2>::new(&sphere).unwrap(),
        &cs,
        h,
        "icosphere",
    );
}
