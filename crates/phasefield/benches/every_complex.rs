//! Ambrosio–Tortorelli on every complex (issue 17): a grey voxel volume with the full
//! default schedule (AT^{3,0}, ε = 2, 1, 0.5, 0.25, at most 10 alternations each, CG with
//! IC(0)) at 32³, 64³ and 128³ voxels (two boxes of intensities 0.4 and 0.8 on 0.1, σ = 0.1),
//! and AT^{0,1} with the graph defaults on a random graph of 1M vertices and 5M edges
//! (two communities, signal 0 / 1, σ = 0.15). Each run prints its alternations, so the time
//! per alternation is the measured time divided by them.

use criterion::{BenchmarkId, Criterion, SamplingMode, criterion_group, criterion_main};
use std::hint::black_box;
use std::time::Duration;
use stokes_phasefield::graph::{self, GraphOptions};
use stokes_phasefield::images::RestoreOptions;
use stokes_phasefield::synthetic::Rng;
use stokes_phasefield::volumes;

fn two_boxes(n: usize) -> Vec<f64> {
    let (a0, a1, b0, b1, lo, hi) = (
        n / 8,
        n / 2 - n / 16,
        n / 2 + n / 16,
        n - n / 8,
        n / 8,
        n - n / 8,
    );
    let mut rng = Rng::new(n as u64);
    let mut out = Vec::with_capacity(n * n * n);
    for z in 0..n {
        for y in 0..n {
            for x in 0..n {
                let inside = (lo..hi).contains(&y) && (lo..hi).contains(&z);
                let c = if inside && (a0..a1).contains(&x) {
                    0.4
                } else if inside && (b0..b1).contains(&x) {
                    0.8
                } else {
                    0.1
                };
                out.push(((c + 0.1 * rng.normal()).clamp(0.0, 1.0) * 255.0).round() / 255.0);
            }
        }
    }
    out
}

fn volume(c: &mut Criterion) {
    let mut g = c.benchmark_group("every_complex");
    g.sample_size(10);
    g.sampling_mode(SamplingMode::Flat);
    g.warm_up_time(Duration::from_millis(100));
    g.measurement_time(Duration::from_secs(1));
    let options = RestoreOptions::default();
    for n in [32, 64, 128] {
        let data = two_boxes(n);
        let r = volumes::restore_volume([n, n, n], &data, None, &options, |_| {}).expect("AT");
        eprintln!(
            "volume {n}³: {} alternations, {:.3} s in the first run",
            r.report.iterations, r.report.seconds
        );
        g.bench_with_input(
            BenchmarkId::new("phasefield: AT u3v0 volume n³, full schedule", n * n * n),
            &data,
            |b, data| {
                b.iter(|| {
                    volumes::restore_volume([n, n, n], black_box(data), None, &options, |_| {})
                        .expect("AT")
                })
            },
        );
    }
    g.finish();
}

fn big_graph(c: &mut Criterion) {
    let mut g = c.benchmark_group("every_complex");
    g.sample_size(10);
    g.sampling_mode(SamplingMode::Flat);
    g.warm_up_time(Duration::from_millis(100));
    g.measurement_time(Duration::from_secs(1));
    // two communities of 500,000 vertices, 10 edges per vertex on average: 5M edges
    let p = graph::two_communities(500_000, 10, 1000, 0.15, 7).expect("graph");
    let options = GraphOptions::default();
    let signal = vec![p.noisy.clone()];
    let r = graph::restore_graph(&p.graph, None, &signal, &options, |_| {}).expect("AT");
    eprintln!(
        "graph {} vertices, {} edges: {} alternations, {:.3} s, RMS {:.4} → {:.4}",
        p.graph.degrees().len(),
        p.graph.edges().len(),
        r.report.iterations,
        r.report.seconds,
        graph::rms(&p.noisy, &p.clean),
        graph::rms(&r.u[0], &p.clean)
    );
    g.bench_function("phasefield: AT u0v1 graph 1M vertices 5M edges", |b| {
        b.iter(|| {
            graph::restore_graph(&p.graph, None, black_box(&signal), &options, |_| {}).expect("AT")
        })
    });
    g.finish();
}

criterion_group!(benches, volume, big_graph);
criterion_main!(benches);
