//! Harmonic 1-form bases (issue 5 target: the harmonic basis of a 1M-triangle torus with
//! tree-cotree generators in under 2 s in total, one core).
//!
//! Measured: the whole pipeline — calculus, tree-cotree generators, slicing forms, one
//! factorisation of the pinned cotangent Laplacian, 2g solves — and, on a smaller torus, the
//! full Hodge decomposition of one random 1-form (two factorisations, eight solves with the
//! refinement step). `ExactSolver` orders the pinned Laplacian by nested dissection above
//! 50k vertices, so the total cannot be timed with AMD; the group `harmonic_pinned_factor`
//! times the factorisation that dominates it with either ordering
//! (`cargo bench -p stokes-topology --bench harmonic -- harmonic_pinned_factor`).
//!
//! A one-off stage breakdown is printed to stderr before the measurements, the pinned
//! factorisation with both orderings included (set `STOKES_BENCH_BREAKDOWN_ONLY=1` to print
//! only that).

use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;
use std::time::Instant;
use stokes_complex::generators;
use stokes_dec::solve::{DirichletSystem, Ordering};
use stokes_dec::{Calculus, D1, Dim2, Primal};
use stokes_topology::cohomology::cohomology_basis;
use stokes_topology::harmonic::{
    SplitMix64, harmonic_basis_from_closed, harmonic_basis_from_cohomology,
};
use stokes_topology::hodge::{ExactSolver, HodgeSolver};

fn bench(c: &mut Criterion) {
    let torus = generators::torus(1.0, 0.3, 1000, 500).expect("torus"); // 1,000,000 triangles
    // the stages once
    let t = Instant::now();
    let calc = Calculus::<_, Dim2>::new(&torus).expect("calculus");
    let basis = cohomology_basis(torus.complex()).expect("cohomology");
    let t_slice = t.elapsed().as_secs_f64();
    let t = Instant::now();
    calc.volumes().expect("volumes");
    let t_vol = t.elapsed().as_secs_f64();
    let t = Instant::now();
    let l = calc
        .laplacian()
        .expect("laplacian")
        .to_faer()
        .expect("faer");
    let t_lap = t.elapsed().as_secs_f64();
    let mut t_fac = [0.0; 2];
    for (k, ordering) in [Ordering::Amd, Ordering::NestedDissection]
        .into_iter()
        .enumerate()
    {
        let t = Instant::now();
        let sys = DirichletSystem::with_ordering(&l, &[0], ordering).expect("factor");
        t_fac[k] = t.elapsed().as_secs_f64();
        drop(sys);
    }
    let sys = DirichletSystem::new(&l, &[0]).expect("factor");
    let rhs: Vec<f64> = (0..l.nrows())
        .map(|i| ((i * 7) % 13) as f64 - 6.0)
        .collect();
    let t = Instant::now();
    sys.solve(&rhs, &[0.0]).expect("solve");
    eprintln!("one bare solve {:.3} s", t.elapsed().as_secs_f64());
    drop(sys);
    let t = Instant::now();
    let _ = stokes_complex::CellComplex::connected_components(&torus);
    eprintln!(
        "volumes {t_vol:.3} s, Calculus::laplacian (sparse product) {t_lap:.3} s, pinned factorisation \
         (ordering, symbolic, numeric) AMD {:.3} s / nested dissection {:.3} s, components {:.3} s",
        t_fac[0],
        t_fac[1],
        t.elapsed().as_secs_f64()
    );
    let t = Instant::now();
    let solver = ExactSolver::new(&calc).expect("solver");
    let t_factor = t.elapsed().as_secs_f64();
    let forms: Vec<_> = basis
        .forms
        .iter()
        .map(|w| calc.form::<D1, Primal>(w.clone()).expect("form"))
        .collect();
    let t = Instant::now();
    let _ = solver.potential(&forms[0]).expect("potential");
    eprintln!(
        "one potential (solve + d₀ᵀ⋆₁ω + mean) {:.3} s",
        t.elapsed().as_secs_f64()
    );
    let t = Instant::now();
    let h = harmonic_basis_from_closed(&solver, &forms).expect("harmonic");
    let t_solve = t.elapsed().as_secs_f64();
    eprintln!(
        "1M-triangle torus: generators + slicing {t_slice:.3} s, ExactSolver::new (edge-wise Laplacian + factorisation) \
         {t_factor:.3} s, {} harmonic representatives with residuals {t_solve:.3} s; closed {:.1e}, coclosed {:.1e}",
        h.forms.len(),
        h.closed_residual,
        h.coclosed_residual
    );
    drop(solver);
    drop(calc);
    if std::env::var_os("STOKES_BENCH_BREAKDOWN_ONLY").is_some() {
        return;
    }

    let mut g = c.benchmark_group("harmonic_pinned_factor");
    g.sample_size(10);
    for (label, ordering) in [("amd", Ordering::Amd), ("nd", Ordering::NestedDissection)] {
        g.bench_function(format!("torus 1M triangles: {label}"), |b| {
            b.iter(|| {
                DirichletSystem::with_ordering(black_box(&l), &[0], ordering).expect("factor")
            })
        });
    }
    g.finish();
    drop(l);

    let mut g = c.benchmark_group("harmonic");
    g.sample_size(10);
    g.bench_function("torus 1M triangles: basis from cohomology (total)", |b| {
        b.iter(|| {
            let calc = Calculus::<_, Dim2>::new(black_box(&torus)).expect("calculus");
            harmonic_basis_from_cohomology(&calc, torus.complex()).expect("basis")
        })
    });
    let small = generators::torus(1.0, 0.3, 320, 160).expect("torus"); // 102,400 triangles
    let calc = Calculus::<_, Dim2>::with_dual(&small, stokes_dec::Barycentric).expect("calculus");
    let mut rng = SplitMix64::new(1);
    let w = calc
        .form::<D1, Primal>((0..calc.num_cells(1)).map(|_| rng.next_f64()).collect())
        .expect("form");
    g.bench_function(
        "torus 100k triangles: Hodge decomposition (setup + 1 form)",
        |b| {
            b.iter(|| {
                let s = HodgeSolver::new(&calc).expect("solver");
                s.decompose(black_box(&w)).expect("decompose")
            })
        },
    );
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
