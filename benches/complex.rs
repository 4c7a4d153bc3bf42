//! Benchmarks of the foundation: building a triangle surface with full connectivity from an
//! index list, and reading binary PLY. Targets (issue "Workspace, generic cell complexes"):
//! 1M triangles in under 0.5 s on one core with under 150 bytes per triangle; a 1M-triangle
//! binary PLY read in under 0.5 s. `repair_1m`: [`stokes_complex::repair`] on the same torus
//! made dirty (every 7th face reversed, every 50th face repeated, and on an edge of every
//! 1000th face a fin triangle, so that three faces share that edge).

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

/// The 1M-triangle torus with reversed faces, repeated faces and fins (non-manifold edges).
fn dirty_torus_1m() -> MeshData {
    let m = torus_1m();
    let tris: Vec<[u32; 3]> = (0..m.faces.len())
        .map(|f| {
            let v = m.faces.face(f);
            [v[0], v[1], v[2]]
        })
        .collect();
    let mut positions = m.positions.clone();
    let mut faces = FaceList::new();
    for (f, t) in tris.iter().enumerate() {
        if f % 7 == 0 {
            faces.push(&[t[0], t[2], t[1]]);
        } else {
            faces.push(t);
        }
        if f % 50 == 0 {
            faces.push(t);
        }
        if f % 1000 == 0 {
            // a fin: a new vertex above edge (t0, t1), making that edge non-manifold
            let (a, b) = (positions[t[0] as usize], positions[t[1] as usize]);
            positions.push([
                0.5 * (a[0] + b[0]),
                0.5 * (a[1] + b[1]),
                0.5 * (a[2] + b[2]) + 0.01,
            ]);
            faces.push(&[t[0], t[1], (positions.len() - 1) as u32]);
        }
    }
    MeshData::new(positions, faces)
}

fn repair_dirty(c: &mut Criterion) {
    let dirty = dirty_torus_1m();
    let opts = stokes_complex::RepairOptions::default();
    let r = stokes_complex::repair(&dirty, &opts).expect("repair");
    eprintln!("repair of {} faces: {:?}", dirty.faces.len(), r.report);
    let mut g = c.benchmark_group("repair_1m");
    g.sample_size(10);
    g.bench_function("repair (defaults)", |b| {
        b.iter(|| stokes_complex::repair(black_box(&dirty), &opts).expect("repair"))
    });
    g.finish();
}

criterion_group!(benches, build_surface, read_ply, repair_dirty);
criterion_main!(benches);
