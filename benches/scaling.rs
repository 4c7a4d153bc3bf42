//! Scaling of the foundation (issue #10): `SurfaceMesh::new` (half-edges, twins, edge
//! numbering, manifold and orientation checks) on UV tori of 64k, 256k and 1M triangles, four
//! times larger each. The benchmark id's value is the number of triangles;
//! `scripts/bench-scaling.sh` fits the exponent p of t ≈ c·nᵖ across the three sizes.

use criterion::{BenchmarkId, Criterion, SamplingMode, criterion_group, criterion_main};
use std::hint::black_box;
use std::time::Duration;
use stokes_complex::io::MeshData;
use stokes_complex::{FaceList, SurfaceMesh, generators};

fn scaling(c: &mut Criterion) {
    let mut g = c.benchmark_group("scaling");
    g.sample_size(10);
    g.sampling_mode(SamplingMode::Flat);
    g.warm_up_time(Duration::from_millis(500));
    g.measurement_time(Duration::from_secs(2));
    // 2·nu·nv triangles: 65,536, 262,144, 1,048,576
    for (nu, nv) in [(256, 128), (512, 256), (1024, 512)] {
        let m = MeshData::from_surface(&generators::torus(1.0, 0.3, nu, nv).expect("torus"));
        let n_vertices = m.positions.len();
        let faces: FaceList = m.faces.clone();
        g.bench_with_input(
            BenchmarkId::new("complex: SurfaceMesh::new", 2 * nu * nv),
            &faces,
            |b, faces| b.iter(|| SurfaceMesh::new(n_vertices, black_box(faces)).expect("surface")),
        );
    }
    g.finish();
}

criterion_group!(benches, scaling);
criterion_main!(benches);
