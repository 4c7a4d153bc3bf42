//! Mesh AT with the barycentric (default) and the intrinsic Delaunay dual on noisy cubes:
//! the figures of docs/phasefield.md ("Which dual for mesh AT").

use stokes_phasefield::mesh::{
    self, MeshDual, MeshOptions, add_vertex_noise, cube_mesh, face_normals, triangles,
};
use stokes_phasefield::surfaces::angle_deg;

/// Mean and worst face-normal error (degrees) after denoising the `n`-per-side split-square
/// cube with Gaussian vertex noise σ (a fraction of the side), seed `seed`, with `dual`.
fn denoise(n: usize, sigma: f64, seed: u64, dual: MeshDual) -> (f64, f64) {
    let clean = cube_mesh(n).unwrap();
    let tris = triangles(clean.complex()).unwrap();
    let (truth, _) = face_normals(&tris, clean.positions()).unwrap();
    let noisy = add_vertex_noise(&clean, sigma, seed).unwrap();
    let o = MeshOptions {
        dual,
        ..MeshOptions::default()
    };
    let r = mesh::denoise_mesh(&noisy, &o, |_| {}).unwrap();
    let (after, _) = face_normals(&tris, &r.positions).unwrap();
    let errors: Vec<f64> = after
        .iter()
        .zip(&truth)
        .map(|(a, t)| angle_deg(*a, *t))
        .collect();
    let mean = errors.iter().sum::<f64>() / errors.len() as f64;
    (mean, errors.iter().copied().fold(0.0, f64::max))
}

/// The Gaussian vertex noise of the 24 × 24 cube, 0.75 % of the side (18 % of its edge).
const SIGMA24: f64 = 0.0075;

#[test]
fn the_24_cube_default_and_intrinsic_delaunay_accuracy() {
    let (bm, bw) = denoise(24, SIGMA24, 1, MeshDual::Barycentric);
    let (im, iw) = denoise(24, SIGMA24, 1, MeshDual::IntrinsicDelaunay);
    eprintln!(
        "24 × 24 cube, σ = 0.75%: barycentric mean {bm:.3}° worst {bw:.2}°, intrinsic Delaunay \
         mean {im:.3}° worst {iw:.2}°"
    );
    assert!(bm <= 0.65, "default {bm}°");
    assert!(im <= 0.8, "intrinsic Delaunay {im}°");
}

#[test]
fn the_noisy_12_cube_with_both_duals() {
    for seed in 1..=3 {
        let (bm, bw) = denoise(12, 0.02, seed, MeshDual::Barycentric);
        let (im, iw) = denoise(12, 0.02, seed, MeshDual::IntrinsicDelaunay);
        eprintln!(
            "12 cube σ = 2%, seed {seed}: barycentric mean {bm:.3}° worst {bw:.2}°, intrinsic \
             Delaunay mean {im:.3}° worst {iw:.2}°"
        );
        assert!(bm <= 1.8 && im <= 2.5, "seed {seed}: {bm}°, {im}°");
    }
}
