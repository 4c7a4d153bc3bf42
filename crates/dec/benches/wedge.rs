//! Benchmark of the wedge of two primal 1-forms on a 1M-triangle torus (target: under 50 ms
//! on one core): the typed `Calculus::wedge11` (which reads the oriented triangle table from
//! ∂₂ and ∂₁ on every call), the kernel alone on a prebuilt `Triangles` table, the table
//! build alone, and the sparse operator α ↦ α ∧ β applied to α.

use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;
use stokes_complex::generators;
use stokes_dec::{Calculus, D1, Dim2, Primal, Triangles};

fn bench(c: &mut Criterion) {
    // 500 × 1000 vertices, 1 000 000 triangles
    let torus = generators::torus(1.0, 0.3, 1000, 500).expect("torus");
    let calc = Calculus::<_, Dim2>::new(&torus).expect("calculus");
    let ne = calc.num_cells(1);
    let a: Vec<f64> = (0..ne)
        .map(|i| ((i * 7919) % 1000) as f64 / 500.0 - 1.0)
        .collect();
    let b: Vec<f64> = (0..ne)
        .map(|i| ((i * 104_729) % 997) as f64 / 498.5 - 1.0)
        .collect();
    let fa = calc.form::<D1, Primal>(a.clone()).expect("form");
    let fb = calc.form::<D1, Primal>(b.clone()).expect("form");
    let mut g = c.benchmark_group("wedge11 (1M triangles)");
    g.sample_size(10);
    g.bench_function("Calculus::wedge11", |bch| {
        bch.iter(|| black_box(calc.wedge11(&fa, &fb).expect("wedge")))
    });
    let table = Triangles::new(&torus).expect("table");
    let mut out = vec![0.0; table.len()];
    g.bench_function("kernel on a prebuilt table", |bch| {
        bch.iter(|| {
            table.wedge11_values(&a, &b, &mut out).expect("lengths");
            black_box(out[0])
        })
    });
    g.bench_function("triangle table build", |bch| {
        bch.iter(|| black_box(Triangles::new(&torus).expect("table").len()))
    });
    let op = calc.wedge_operator11(&fb).expect("operator");
    g.bench_function("operator build", |bch| {
        bch.iter(|| black_box(calc.wedge_operator11(&fb).expect("operator")))
    });
    g.bench_function("operator apply", |bch| {
        bch.iter(|| black_box(op.apply(&fa).expect("apply")))
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
