//! Cross-field benchmarks on meshes of about 100k triangles: the flat-metric cross field from
//! a converged Ricci-flow metric (target < 1 s), the trivial connection, and the smoothest
//! 4-direction field (target < 2 s). The Ricci flow itself is done once, outside the timing.

use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;
use std::time::Duration;
use stokes_complex::{EdgeLengths, Embedded, SurfaceMesh, generators};
use stokes_fields::connection::Connection;
use stokes_fields::crossfield::{cross_field_from_flat_metric, trivial_connection_any_genus};
use stokes_fields::direction::{SmoothestOptions, smoothest_field};
use stokes_fields::index::Singularity;
use stokes_fields::ricci::{Cone, RicciOptions, ricci_flow};

/// The vertices nearest to the 8 corners of the cube, index +1 each.
fn cube_cones(m: &Embedded<SurfaceMesh>) -> Vec<Singularity> {
    let p = m.positions();
    let mut out = Vec::new();
    for k in 0..8 {
        let d = [
            if k & 1 == 0 { -1.0 } else { 1.0 },
            if k & 2 == 0 { -1.0 } else { 1.0 },
            if k & 4 == 0 { -1.0 } else { 1.0 },
        ];
        let v = (0..p.len())
            .max_by(|&a, &b| {
                let da: f64 = (0..3).map(|i| p[a][i] * d[i]).sum();
                let db: f64 = (0..3).map(|i| p[b][i] * d[i]).sum();
                da.total_cmp(&db)
            })
            .expect("vertices");
        out.push(Singularity {
            vertex: v,
            index: 1,
        });
    }
    out
}

fn flat_lengths(m: &Embedded<SurfaceMesh>, cones: &[Singularity]) -> Vec<f64> {
    let l = EdgeLengths::from_embedding(m).expect("lengths");
    let targets: Vec<Cone> = cones
        .iter()
        .map(|s| Cone::quarter_turns(s.vertex, s.index))
        .collect();
    let opts = RicciOptions {
        flips: false,
        ..Default::default()
    };
    let flat = ricci_flow(m.complex(), &l, &targets, &opts, |_| {}).expect("ricci flow");
    flat.edge_lengths().to_vec()
}

fn bench(c: &mut Criterion) {
    let mut g = c.benchmark_group("crossfield");
    g.sample_size(10);
    g.measurement_time(Duration::from_secs(8));
    // icosphere(6): 81 920 triangles; the torus: 230 × 220 × 2 = 101 200 triangles
    let sphere = generators::icosphere(6).expect("sphere");
    let torus = generators::torus(2.0, 0.7, 230, 220).expect("torus");
    let cs = Connection::from_embedding(&sphere).expect("connection");
    let ct = Connection::from_embedding(&torus).expect("connection");
    let sphere_cones = cube_cones(&sphere);
    let torus_cones = vec![
        Singularity {
            vertex: 60 * 220 + 10,
            index: 1,
        },
        Singularity {
            vertex: 170 * 220 + 120,
            index: -1,
        },
    ];
    let sphere_flat = flat_lengths(&sphere, &sphere_cones);
    let torus_flat = flat_lengths(&torus, &torus_cones);
    g.bench_function("flat_metric_sphere_82k_from_converged_metric", |b| {
        b.iter(|| {
            black_box(
                cross_field_from_flat_metric(&cs, &sphere_flat, &sphere_cones).expect("field"),
            )
        })
    });
    g.bench_function("flat_metric_torus_101k_from_converged_metric", |b| {
        b.iter(|| {
            black_box(cross_field_from_flat_metric(&ct, &torus_flat, &torus_cones).expect("field"))
        })
    });
    g.bench_function("trivial_connection_sphere_82k", |b| {
        b.iter(|| black_box(trivial_connection_any_genus(&cs, &sphere_cones, 4).expect("field")))
    });
    g.bench_function("trivial_connection_torus_101k", |b| {
        b.iter(|| black_box(trivial_connection_any_genus(&ct, &torus_cones, 4).expect("field")))
    });
    g.bench_function("smoothest_4field_sphere_82k", |b| {
        b.iter(|| black_box(smoothest_field(&cs, &SmoothestOptions::default()).expect("field")))
    });
    g.bench_function("smoothest_4field_torus_101k", |b| {
        b.iter(|| black_box(smoothest_field(&ct, &SmoothestOptions::default()).expect("field")))
    });
    g.bench_function("connection_torus_101k", |b| {
        b.iter(|| black_box(Connection::from_embedding(&torus).expect("connection")))
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
