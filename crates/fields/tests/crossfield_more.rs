//! More on cross fields: the flat-metric and trivial-connection methods compared on the cube
//! sphere under refinement.

use stokes_complex::generators;
use stokes_fields::connection::Connection;
use stokes_fields::crossfield::{self, wrap_quarter};
use stokes_fields::index::Singularity;
use stokes_fields::trivial;

/// Area-weighted circular mean rotation (mod π/2) of the per-face angle differences and the
/// root-mean-square spread about it: `r = arg(Σ_f A_f e^{4i d_f}) / 4`,
/// `σ = (Σ_f A_f wrap_quarter(d_f − r)² / Σ_f A_f)^{1/2}`.
fn rotation_and_spread(areas: &[f64], d: &[f64]) -> (f64, f64) {
    let (mut re, mut im) = (0.0, 0.0);
    for (a, x) in areas.iter().zip(d) {
        re += a * (4.0 * x).cos();
        im += a * (4.0 * x).sin();
    }
    let r = im.atan2(re) / 4.0;
    let total: f64 = areas.iter().sum();
    let s = areas
        .iter()
        .zip(d)
        .map(|(a, x)| a * wrap_quarter(x - r).powi(2))
        .sum::<f64>()
        / total;
    (r, s.sqrt())
}

/// Least-squares slope of `y` against `x`.
fn slope(x: &[f64], y: &[f64]) -> f64 {
    let n = x.len() as f64;
    let mx = x.iter().sum::<f64>() / n;
    let my = y.iter().sum::<f64>() / n;
    let sxy: f64 = x.iter().zip(y).map(|(a, b)| (a - mx) * (b - my)).sum();
    let sxx: f64 = x.iter().map(|a| (a - mx).powi(2)).sum();
    sxy / sxx
}

/// The flat-metric and trivial-connection methods agree on the singularity set, and on a
/// genus-0 mesh their fields differ by a global rotation up to a discretisation error that
/// shrinks under refinement.
///
/// The cube sphere ([`generators::cube_sphere`], n = 4, 8, 16 squares per cube edge; 192 to
/// 3072 faces) with the 8 cube corners as cones of index +1: both methods give exactly these
/// singularities. The per-face difference `d_f = θ_flat − θ_trivial` (mod π/2) has the
/// area-weighted circular mean `r = arg(Σ A_f e^{4i d_f})/4` (≈ 0.17, 0.15, 0.14 rad: both
/// fields are fixed only up to a rotation) and the rms spread about it
/// `σ = (Σ A_f wrap(d_f − r)²/Σ A_f)^{1/2}` = 1.69·10⁻², 9.89·10⁻³, 6.93·10⁻³ rad; fitted
/// against the mesh size h = 1/n, **σ ∝ h^p with p ≈ 0.64** (the cones' logarithmic conformal
/// factor slows it below first order). The comparison needs the trivial connection with the
/// Hodge-star (cotangent) weighted norm
/// ([`trivial::trivial_connection_cotan_with_loops`]), whose continuum limit is the conformal
/// flat metric's connection; the Euclidean least-norm one ([`trivial::trivial_connection`])
/// has the same singularities but its spread about the best rotation stays at 0.059, 0.065,
/// 0.067 rad: its vertex system is the uniform graph Laplacian, which is not consistent.
#[test]
fn flat_metric_and_trivial_connection_agree_up_to_a_rotation() {
    let mut hs = Vec::new();
    let mut spreads = Vec::new();
    for n in [4usize, 8, 16] {
        let (m, corners) = generators::cube_sphere(n).unwrap();
        let conn = Connection::from_embedding(&m).unwrap();
        let cones: Vec<Singularity> = corners
            .iter()
            .map(|&vertex| Singularity { vertex, index: 1 })
            .collect();
        let mut want = cones.clone();
        want.sort_by_key(|s| s.vertex);
        let flat = crossfield::flat_metric_cross_field(&conn, &cones, &Default::default()).unwrap();
        let tc = trivial::trivial_connection_cotan_with_loops(&conn, &cones, 4, &[]).unwrap();
        let tu = trivial::trivial_connection(&conn, &cones, 4).unwrap();
        assert_eq!(flat.field.singularities(&conn).unwrap(), want);
        assert_eq!(tc.field.singularities(&conn).unwrap(), want);
        assert_eq!(tu.field.singularities(&conn).unwrap(), want);
        let diff =
            |a: &[f64], b: &[f64]| -> Vec<f64> { a.iter().zip(b).map(|(x, y)| x - y).collect() };
        let (_, s) = rotation_and_spread(
            conn.face_areas(),
            &diff(&flat.field.angles, &tc.field.angles),
        );
        let (_, su) = rotation_and_spread(
            conn.face_areas(),
            &diff(&flat.field.angles, &tu.field.angles),
        );
        // the weighted norm is the consistent one: a small spread, below the uniform one's
        assert!(
            s < 0.02 && s < 0.5 * su,
            "n = {n}: spread {s} (uniform {su})"
        );
        if let Some(&last) = spreads.last() {
            assert!(s.ln() < last, "n = {n}: the spread {s} did not shrink");
        }
        hs.push((1.0 / n as f64).ln());
        spreads.push(s.ln());
    }
    let p = slope(&hs, &spreads);
    assert!(p > 0.5, "fitted rate {p}");
}

use stokes_complex::{Embedded, SurfaceMesh};
use stokes_fields::direction::{
    AlignedOptions, SmoothestOptions, curvature_aligned_field, curvature_guidance, smoothest_field,
};

/// The angle in the frame of face `f` of the exact principal direction along the parallels
/// (∂p/∂u = (−sin u, cos u, 0) at the face's barycentre) of a torus of revolution about z.
fn parallel_direction(m: &Embedded<SurfaceMesh>, conn: &Connection<'_>, f: usize) -> f64 {
    let p = m.positions();
    let vs = m.face_vertices(f);
    let c = vs.iter().fold([0.0; 3], |acc, &v| {
        let q = p[v as usize];
        [
            acc[0] + q[0] / 3.0,
            acc[1] + q[1] / 3.0,
            acc[2] + q[2] / 3.0,
        ]
    });
    let u = c[1].atan2(c[0]);
    let t = [-u.sin(), u.cos(), 0.0];
    let e0 = conn.face_vector(p, f, 0.0).unwrap();
    let e1 = conn.face_vector(p, f, std::f64::consts::FRAC_PI_2).unwrap();
    let dot = |a: [f64; 3], b: [f64; 3]| a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
    dot(t, e1).atan2(dot(t, e0))
}

/// Area-weighted mean of `|wrap_quarter(θ_f − principal_f)|` over the faces not touching a
/// singular vertex, in degrees.
fn misalignment(m: &Embedded<SurfaceMesh>, conn: &Connection<'_>, angles: &[f64]) -> f64 {
    let k = stokes_fields::index::vertex_indices(conn, angles, 4).unwrap();
    let (mut sum, mut area) = (0.0, 0.0);
    for f in 0..m.num_faces() {
        if m.face_vertices(f).iter().any(|&v| k[v as usize] != 0) {
            continue;
        }
        let a = conn.face_area(f);
        sum += a * wrap_quarter(angles[f] - parallel_direction(m, conn, f)).abs();
        area += a;
    }
    (sum / area).to_degrees()
}

/// The curvature-aligned cross field (Knöppel et al. 2013, §6; `(A − tλ₁M)u = Mq` with the
/// dihedral-angle shape-operator guidance `q`) on a cylinder-like torus of revolution
/// (R = 6, r = 1, 72 × 12 squares) follows the exact principal directions (parallels and
/// meridians): area-weighted mean misalignment (mod π/2, faces away from singularities)
/// 1.51° at t = 0 and 0.56° at t = −10, where the guidance itself is off by 0.55° (its
/// discretisation error at 12 segments around the tube); the plain smoothest field, which
/// depends on the metric only, is off by 2.60°. No singularities, indices summing to 4χ = 0;
/// on a sphere and a genus-2 surface the sums are 4χ = 8 and −8.
#[test]
fn curvature_aligned_cross_field_follows_the_principal_directions() {
    let t = generators::torus(6.0, 1.0, 72, 12).unwrap();
    let conn = Connection::from_embedding(&t).unwrap();
    let q = curvature_guidance(&conn, t.positions(), 4).unwrap();
    let guide: Vec<f64> = (0..t.num_faces())
        .map(|f| q[2 * f + 1].atan2(q[2 * f]) / 4.0)
        .collect();
    let g = misalignment(&t, &conn, &guide);
    assert!(g < 1.0, "guidance misalignment {g}°");
    let plain = smoothest_field(&conn, &SmoothestOptions::default()).unwrap();
    let p = misalignment(&t, &conn, &plain.field.angles);
    for (tt, bound) in [(0.0, 2.0), (-10.0, 1.0), (0.5, 2.5)] {
        let a =
            curvature_aligned_field(&conn, t.positions(), &AlignedOptions { n: 4, t: tt }).unwrap();
        assert_eq!(a.smallest_eigenvalue.is_some(), tt != 0.0);
        let k = a.field.indices(&conn).unwrap();
        assert!(k.iter().all(|&x| x == 0), "t = {tt}: singular");
        let m = misalignment(&t, &conn, &a.field.angles);
        assert!(m < bound && m < p, "t = {tt}: {m}° (plain {p}°)");
    }
    for (m, chi) in [
        (generators::icosphere(2).unwrap(), 2),
        (generators::genus_surface(2, 2).unwrap(), -2),
    ] {
        let c = Connection::from_embedding(&m).unwrap();
        let a = curvature_aligned_field(&c, m.positions(), &AlignedOptions::default()).unwrap();
        assert_eq!(a.field.indices(&c).unwrap().iter().sum::<i32>(), 4 * chi);
    }
    // odd n (principal directions are lines), t ≥ 1 and bad guidance are typed errors
    assert!(curvature_guidance(&conn, t.positions(), 3).is_err());
    assert!(curvature_guidance(&conn, &t.positions()[1..], 4).is_err());
    let o = AlignedOptions { n: 4, t: 1.0 };
    assert!(stokes_fields::direction::aligned_field(&conn, &q, &o).is_err());
    let d = AlignedOptions::default();
    assert!(stokes_fields::direction::aligned_field(&conn, &q[1..], &d).is_err());
    let mut bad = q.clone();
    bad[7] = f64::NAN;
    assert!(stokes_fields::direction::aligned_field(&conn, &bad, &d).is_err());
}

use stokes_fields::direction::{VertexDirectionField, smoothest_vertex_field, vertex_field_energy};

/// The vertex-frame angle at every vertex of a flat mesh in z = 0 of the plane direction
/// `dir(p_v)`: the plane angle minus that of the vertex's reference half-edge (flat interior
/// vertices have Θ = 2π, so the frames are not rescaled; boundary ones never are).
fn plane_vertex_field(m: &Embedded<SurfaceMesh>, dir: impl Fn([f64; 3]) -> f64) -> Vec<f64> {
    let p = m.positions();
    (0..m.num_vertices())
        .map(|v| {
            let h = m.vertex_halfedge(v) as usize;
            let a = p[v];
            let b = p[m.origin(m.next(h)) as usize];
            dir(a) - (b[1] - a[1]).atan2(b[0] - a[0])
        })
        .collect()
}

#[test]
fn vertex_field_indices_of_sources_and_saddles_are_signed() {
    let d = generators::disk(4, 12).unwrap();
    let conn = Connection::from_embedding(&d).unwrap();
    // centre the field inside face 5
    let c = d.face_vertices(5).iter().fold([0.0; 3], |acc, &v| {
        let q = d.positions()[v as usize];
        [acc[0] + q[0] / 3.0, acc[1] + q[1] / 3.0, 0.0]
    });
    for n in [1u32, 2, 4] {
        for (sign, expect) in [(1.0, 1i32), (-1.0, -1)] {
            // a turn of 1/n: ψ = ±arg(p − c)/n (a whole turn of an n-field in one face would
            // need a jump beyond π/n across an edge)
            let angles =
                plane_vertex_field(&d, |p| sign * (p[1] - c[1]).atan2(p[0] - c[0]) / n as f64);
            let sing = stokes_fields::index::face_singularities(&conn, &angles, n).unwrap();
            assert_eq!(
                sing,
                vec![stokes_fields::index::FaceSingularity {
                    face: 5,
                    index: expect
                }],
                "n = {n}, sign {sign}"
            );
        }
        // a constant plane field has no singularity
        let angles = plane_vertex_field(&d, |_| 0.3);
        assert!(
            stokes_fields::index::face_singularities(&conn, &angles, n)
                .unwrap()
                .is_empty()
        );
    }
    // a whole-turn vortex of a vector field (n = 1) about the same point: index +1
    let angles = plane_vertex_field(&d, |p| (p[1] - c[1]).atan2(p[0] - c[0]) + 1.5);
    let k = stokes_fields::index::face_indices(&conn, &angles, 1).unwrap();
    assert_eq!(k[5], 1);
    assert_eq!(k.iter().filter(|&&x| x != 0).count(), 1);
    // input checks
    assert!(stokes_fields::index::face_indices(&conn, &angles[1..], 2).is_err());
    assert!(stokes_fields::index::face_indices(&conn, &angles, 0).is_err());
    let mut bad = angles.clone();
    bad[3] = f64::INFINITY;
    assert!(stokes_fields::index::face_indices(&conn, &bad, 2).is_err());
}

/// Poincaré–Hopf for the smoothest vertex field (Knöppel et al.'s cotangent vertex connection
/// Laplacian with the ⋆₀ mass) on a sphere, a torus and a genus-2 surface: the face indices
/// (with the face holonomy term Ω_f) sum to nχ, the same sum as the face-based smoothest
/// field on the same mesh; the vertex-frame transport around each face is Ω_f (mod 2π) and
/// Σ Ω_f = 2πχ; the eigenvalue is the minimum of the Rayleigh quotient, far below random
/// fields, and on the unit sphere it is close to the continuum value n.
#[test]
fn smoothest_vertex_fields_satisfy_poincare_hopf() {
    use std::f64::consts::TAU;
    for (m, chi) in [
        (generators::icosphere(2).unwrap(), 2i32),
        (generators::torus(2.0, 0.7, 24, 12).unwrap(), 0),
        (generators::genus_surface(2, 2).unwrap(), -2),
    ] {
        let conn = Connection::from_embedding(&m).unwrap();
        let mut total = 0.0;
        for f in 0..m.num_faces() {
            let om = stokes_fields::index::face_curvature(&conn, f);
            let hol: f64 = m.face_halfedges(f).map(|h| conn.transport_along(h)).sum();
            assert!(stokes_fields::connection::wrap_angle(hol - om).abs() < 1e-9);
            total += om;
        }
        assert!((total - TAU * chi as f64).abs() < 1e-8, "Σ Ω = {total}");
        for n in [1u32, 2, 4] {
            let o = SmoothestOptions {
                n,
                ..Default::default()
            };
            let sv = smoothest_vertex_field(&conn, &o).unwrap();
            let kv = sv.field.indices(&conn).unwrap();
            assert_eq!(
                kv.iter().sum::<i32>(),
                n as i32 * chi,
                "vertex field, n = {n}"
            );
            if chi > 0 {
                assert!(kv.iter().any(|&x| x > 0));
            }
            if chi < 0 {
                assert!(kv.iter().any(|&x| x < 0));
            }
            let sf = smoothest_field(&conn, &o).unwrap();
            let kf = sf.field.indices(&conn).unwrap();
            assert_eq!(kv.iter().sum::<i32>(), kf.iter().sum::<i32>(), "n = {n}");
            let e = vertex_field_energy(&conn, &sv.field).unwrap();
            assert!(
                sv.eigenvalue <= e * (1.0 + 1e-9) + 1e-12,
                "{} > {e}",
                sv.eigenvalue
            );
            let mut state = 99u64;
            let angles = (0..m.num_vertices())
                .map(|_| {
                    state = state.wrapping_mul(6364136223846793005).wrapping_add(1);
                    (state >> 11) as f64 / (1u64 << 53) as f64 * 6.3
                })
                .collect();
            let r = vertex_field_energy(&conn, &VertexDirectionField { n, angles }).unwrap();
            assert!(r > 3.0 * e, "random {r} vs smoothest {e}");
            if chi == 2 {
                // the unit sphere: the smallest eigenvalue of the connection Laplacian on
                // n-direction fields is l(l+1) − n² at l = n, i.e. n (1.000, 1.978, 3.856
                // here at 642 vertices)
                let rel = (sv.eigenvalue - n as f64).abs() / n as f64;
                assert!(rel < 0.05, "n = {n}: λ = {}", sv.eigenvalue);
            }
        }
    }
    // the inverse power solver is not offered for vertex fields: a typed error
    let s = generators::icosphere(1).unwrap();
    let conn = Connection::from_embedding(&s).unwrap();
    let o = SmoothestOptions {
        solver: stokes_fields::direction::EigenSolver::InversePower,
        ..Default::default()
    };
    assert!(smoothest_vertex_field(&conn, &o).is_err());
}
