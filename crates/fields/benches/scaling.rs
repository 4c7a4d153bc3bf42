//! Scaling of the field kernels (issue #10) on the cube sphere (`generators::cube_sphere`:
//! a cube with m × m squares per side projected to the unit sphere, 12m² triangles), at three
//! sizes four times apart: Ricci flow (Yamabe, Newton + Ptolemy flips, default options, to
//! max |K − K̄| < 1e-10) with the 8 cube corners as cones of a quarter turn, for m = 24, 48,
//! 96 (6,912, 27,648 and 110,592 triangles); and the smoothest 4-direction field (default
//! options), for m = 16, 32, 64 (3,072, 12,288 and 49,152 triangles: it costs about three
//! times the flow). The benchmark id's value is the number of triangles;
//! `scripts/bench-scaling.sh` fits the exponent p of t ≈ c·nᵖ across the three sizes.

use criterion::{BenchmarkId, Criterion, SamplingMode, criterion_group, criterion_main};
use std::hint::black_box;
use std::time::Duration;
use stokes_complex::{EdgeLengths, generators};
use stokes_fields::connection::Connection;
use stokes_fields::direction::{SmoothestOptions, smoothest_field};
use stokes_fields::ricci::{Cone, RicciOptions, ricci_flow};

fn scaling(c: &mut Criterion) {
    let mut g = c.benchmark_group("scaling");
    g.sample_size(10);
    g.sampling_mode(SamplingMode::Flat);
    g.warm_up_time(Duration::from_millis(500));
    g.measurement_time(Duration::from_secs(2));
    let options = RicciOptions::default();
    for m in [24, 48, 96] {
        let (s, corners) = generators::cube_sphere(m).expect("cube sphere");
        let size = s.num_faces();
        let lengths = EdgeLengths::from_embedding(&s).expect("lengths");
        let cones: Vec<Cone> = corners.iter().map(|&v| Cone::quarter_turns(v, 1)).collect();
        g.bench_function(
            BenchmarkId::new("fields: ricci_flow, cube sphere, 8 cones", size),
            |b| {
                b.iter(|| {
                    black_box(
                        ricci_flow(s.complex(), &lengths, &cones, &options, |_| {}).expect("flow"),
                    )
                })
            },
        );
    }
    for m in [16, 32, 64] {
        let (s, _) = generators::cube_sphere(m).expect("cube sphere");
        let size = s.num_faces();
        let conn = Connection::from_embedding(&s).expect("connection");
        g.bench_function(
            BenchmarkId::new("fields: smoothest 4-field, cube sphere", size),
            |b| {
                b.iter(|| {
                    black_box(smoothest_field(&conn, &SmoothestOptions::default()).expect("field"))
                })
            },
        );
    }
    g.finish();
}

criterion_group!(benches, scaling);
criterion_main!(benches);
