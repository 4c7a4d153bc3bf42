//! Prints the quality tables of docs/phasefield.md (none of them is a timing; the timings are
//! in the `at` bench):
//!
//! 1. the choice of the default parameters: for each (α, λ), on the grey 96² scene
//!    (σ = 0.1, seed 11) and on the built-in colour 192² image, the PSNR gain, the fraction
//!    of true-edge pixels with v < 0.5, the fraction of pixels two or more from an edge with
//!    v > 0.5, and the number of regions found (of 5);
//! 2. the CG tolerance: the final state of the default solver against exact (`Direct`)
//!    alternations on the grey 128² scene (seed 2024), for rtol from 1e-9 to 1e-3;
//! 3. the crack tip (`stokes denoise --builtin crack-tip` with ε = 4 … 0.25 and
//!    λ = 0.02, 0.01, 0.005): the PSNR against g with the hole black, and after.
//!
//! Run: `cargo run --release -p stokes-phasefield --example at_tables` (a few seconds; the
//! figures do not depend on the machine).

use stokes_complex::Image;
use stokes_phasefield::images::{self, RestoreOptions};
use stokes_phasefield::segment::{self, SegmentOptions};
use stokes_phasefield::{PhaseFieldError, Preconditioner, Schedule, SolverStrategy, synthetic};

/// Gain in dB, edge fraction, flat fraction, regions.
fn quality(
    clean: &Image,
    noisy: &Image,
    alpha: f64,
    lambda: f64,
) -> Result<(f64, f64, f64, usize), PhaseFieldError> {
    let (w, h) = (clean.width(), clean.height());
    let options = RestoreOptions {
        alpha,
        schedule: Schedule {
            lambdas: vec![lambda],
            ..Schedule::default()
        },
        ..RestoreOptions::default()
    };
    let r = images::restore(noisy, None, &options, |_| {})?;
    let gain = images::psnr(&images::quantize(&r.u, 8)?, clean)? - images::psnr(noisy, clean)?;
    let edges = synthetic::edge_pixels(&synthetic::scene_labels(w, h), w, h);
    let dist = synthetic::distance_to(&edges, w, h);
    let (mut low, mut n_edge, mut high, mut n_flat) = (0usize, 0usize, 0usize, 0usize);
    for p in 0..w * h {
        if edges[p] {
            n_edge += 1;
            low += usize::from(r.pixel_v[p] < 0.5);
        }
        if dist[p] >= 2 {
            n_flat += 1;
            high += usize::from(r.pixel_v[p] > 0.5);
        }
    }
    let seg = segment::segment_image(w, h, options.variant, &r.v, &SegmentOptions::default())?;
    Ok((
        gain,
        low as f64 / n_edge as f64,
        high as f64 / n_flat as f64,
        seg.regions,
    ))
}

fn max_diff(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max)
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    // 1. default parameters
    let grey_clean = synthetic::shapes(96, 96, 1);
    let grey = images::quantize(&synthetic::gaussian_noise(&grey_clean, 0.1, 11), 8)?;
    let (colour_clean, colour) = synthetic::builtin();
    println!("| α | λ | grey gain / edge / flat / regions | colour gain / edge / flat / regions |");
    println!("|---|---|---|---|");
    let show =
        |q: (f64, f64, f64, usize)| format!("{:+.1} / {:.2} / {:.2} / {}", q.0, q.1, q.2, q.3);
    for (alpha, lambda, with_colour) in [
        (0.05, 0.01, false),
        (0.1, 0.01, true),
        (0.1, 0.005, true),
        (0.1, 0.02, true),
        (0.2, 0.01, true),
        (0.5, 0.02, false),
    ] {
        let g = show(quality(&grey_clean, &grey, alpha, lambda)?);
        let c = if with_colour {
            show(quality(&colour_clean, &colour, alpha, lambda)?)
        } else {
            "—".to_string()
        };
        println!("| {alpha} | {lambda} | {g} | {c} |");
    }

    // 2. CG tolerance against exact alternations
    let clean = synthetic::shapes(128, 128, 1);
    let noisy = images::quantize(&synthetic::gaussian_noise(&clean, 0.1, 2024), 8)?;
    let direct = RestoreOptions {
        solver: SolverStrategy::Direct,
        ..RestoreOptions::default()
    };
    let exact = images::restore(&noisy, None, &direct, |_| {})?;
    println!();
    println!(
        "Direct: PSNR {:.3} dB",
        images::psnr(&images::quantize(&exact.u, 8)?, &clean)?
    );
    println!("| rtol | max |Δv| | max |Δu| | PSNR (dB) |");
    println!("|---|---|---|---|");
    for rtol in [1e-9, 1e-7, 1e-6, 1e-5, 1e-4, 1e-3] {
        let cg = RestoreOptions {
            solver: SolverStrategy::Cg {
                rtol,
                max_iterations: 2000,
                preconditioner: Preconditioner::IncompleteCholesky,
            },
            ..RestoreOptions::default()
        };
        let r = images::restore(&noisy, None, &cg, |_| {})?;
        println!(
            "| {rtol:e} | {:.1e} | {:.1e} | {:.3} |",
            max_diff(&r.v, &exact.v),
            max_diff(r.u.data(), exact.u.data()),
            images::psnr(&images::quantize(&r.u, 8)?, &clean)?
        );
    }

    // 3. the crack tip, as `stokes denoise --builtin crack-tip` runs it
    let (g, mask) = synthetic::crack_tip(110);
    let shown: Vec<f64> = g
        .data()
        .iter()
        .zip(mask.data())
        .map(|(&v, &m)| if m > 0.0 { v } else { 0.0 })
        .collect();
    let input = Image::new(g.width(), g.height(), 1, shown)?;
    let options = RestoreOptions {
        schedule: Schedule {
            epsilons: vec![4.0, 2.0, 1.0, 0.5, 0.25],
            lambdas: vec![0.02, 0.01, 0.005],
            ..Schedule::default()
        },
        ..RestoreOptions::default()
    };
    let r = images::restore(&input, Some(&mask), &options, |_| {})?;
    println!();
    println!(
        "crack tip: PSNR against g {:.2} dB (hole black) → {:.2} dB",
        images::psnr(&input, &g)?,
        images::psnr(&images::quantize(&r.u, 8)?, &g)?
    );
    Ok(())
}
