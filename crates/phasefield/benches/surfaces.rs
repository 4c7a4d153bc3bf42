//! AT on surfaces: mesh denoising of a ~100k-triangle mesh (a cube with 91 squares per side
//! edge, 99 372 triangles, Gaussian vertex noise of 0.3% of its side — about a quarter of
//! the mean edge length, as the 2% noise of the 12-per-side test cube — default
//! [`MeshOptions`]), and feature delineation on a 128³ voxel cube (side 96, default
//! [`FeatureOptions`]: integral-invariant normals with r = 3 and AT). Issue 9's targets are
//! under 10 s each on one core.
//!
//! `cargo bench -p stokes-phasefield --bench surfaces`

use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;
use std::time::{Duration, Instant};
use stokes_phasefield::digital::{self, FeatureOptions};
use stokes_phasefield::mesh::{self, MeshOptions};

fn denoise(c: &mut Criterion) {
    let clean = mesh::cube_mesh(91).unwrap();
    let noisy = mesh::add_vertex_noise(&clean, 0.003, 7).unwrap();
    let options = MeshOptions::default();
    let t = Instant::now();
    let r = mesh::denoise_mesh(&noisy, &options, |_| {}).unwrap();
    let secs = t.elapsed().as_secs_f64();
    let tris = mesh::triangles(noisy.complex()).unwrap();
    let (truth, _) = mesh::face_normals(&tris, clean.positions()).unwrap();
    let (before, _) = mesh::face_normals(&tris, noisy.positions()).unwrap();
    let (after, _) = mesh::face_normals(&tris, &r.positions).unwrap();
    eprintln!(
        "mesh denoising: {} triangles, {} rounds, {secs:.2} s (untimed run); mean normal error {:.2}° → {:.2}°",
        noisy.complex().num_faces(),
        r.iterations,
        mesh::mean_angle_deg(&before, &truth),
        mesh::mean_angle_deg(&after, &truth)
    );
    let mut g = c.benchmark_group("surfaces");
    g.sample_size(10);
    g.measurement_time(Duration::from_secs(60));
    g.bench_function("mesh_denoise_100k", |b| {
        b.iter(|| mesh::denoise_mesh(black_box(&noisy), &options, |_| {}).unwrap())
    });
    let vol = digital::voxel_cube(128, 16).unwrap();
    let fo = FeatureOptions::default();
    let t = Instant::now();
    let f = digital::features(&vol, &fo, |_| {}).unwrap();
    eprintln!(
        "features: {} surfels, {} alternations, {:.2} s (untimed run)",
        f.surfel_v.len(),
        f.iterations,
        t.elapsed().as_secs_f64()
    );
    g.bench_function("features_128", |b| {
        b.iter(|| digital::features(black_box(&vol), &fo, |_| {}).unwrap())
    });
    g.finish();
}

criterion_group!(benches, denoise);
criterion_main!(benches);
