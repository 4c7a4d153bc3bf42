//! Benchmarks of the foundation: building a triangle surface with full connectivity from an
//! index list, and reading binary PLY. Targets (issue "Workspace, generic cell complexes"):
//! 1M triangles in under 0.5 s on one core with under 150 bytes per triangle; a 1M-triangle
//! binary PLY read in under 0.5 s.

use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;
use stokes_complex::io::{self, MeshData};
use stokes_complex::{CellComplex, FaceList, SurfaceMesh, generators};

fn torus_1m() -> MeshData {
    // 1000 × 500 × 2 = 1,000,000 triangles
    MeshData::from_surface(&generators::torus(1.0, 0.3, 1000, 500).expect("torus"))
}

fn build_surface(c: &mut Criterion) {
    let m = torus_1m();
    let nv = m.positions.len();
    let faces: FaceList = m.faces.clone();
    let mesh = SurfaceMesh::new(nv, &faces).expect("surface");
    eprintln!(
        "SurfaceMesh, {} triangles: {:.1} bytes of connectivity per triangle",
        mesh.num_faces(),
        mesh.heap_size_bytes() as f64 / mesh.num_faces() as f64
    );
    let mut g = c.benchmark_group("surface_1m");
    g.sample_size(10);
    g.bench_function("SurfaceMesh::new", |b| {
        b.iter(|| SurfaceMesh::new(nv, black_box(&faces)).expect("surface"))
    });
    g.bench_function("SurfaceMesh::new + boundary matrices", |b| {
        b.iter(|| {
            let s = SurfaceMesh::new(nv, black_box(&faces)).expect("surface");
            black_box(s.boundary(2).expect("d2").nnz());
            s
        })
    });
    g.finish();
}

fn read_ply(c: &mut Criterion) {
    let m = torus_1m();
    let mut bytes = Vec::new();
    io::ply::write(&mut bytes, &m, io::ply::PlyFormat::BinaryLittleEndian).expect("write");
    let dir = std::env::temp_dir().join(format!("stokes-bench-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("tmp dir");
    let path = dir.join("torus1m.ply");
    std::fs::write(&path, &bytes).expect("write file");
    let mut g = c.benchmark_group("ply_1m");
    g.sample_size(10);
    g.bench_function("ply::read (bytes in memory)", |b| {
        b.iter(|| io::ply::read(black_box(&bytes)).expect("read"))
    });
    g.bench_function("read_mesh (file)", |b| {
        b.iter(|| io::read_mesh(black_box(&path)).expect("read"))
    });
    g.finish();
    let _ = std::fs::remove_dir_all(&dir);
}

criterion_group!(benches, build_surface, read_ply);
criterion_main!(benches);
