//! Measures stopping rules for the alternation of each ε stage (docs/phasefield.md,
//! "Stopping rules"): the cap on alternations per stage (today 10) and two rules that look at
//! the energy or at u instead of v — stop when one alternation lowers AT_ε by less than a
//! fraction of it, or when max|Δu| falls below a tolerance — each with the v rule
//! (max|Δv| < 1e-4) kept and a cap of 100. The alternation is driven here through
//! `AtModel::solve_u` / `solve_v` (the same steps as `AtModel::solve`).
//!
//! Run: `cargo run --release -p stokes-phasefield --example at_stopping -- [CLEAN NOISY
//! ALPHA LAMBDA]...` (PNG or PGM files); without arguments the built-in 192² colour image at
//! the defaults. Prints, per rule, the PSNR of the 8-bit output and the alternations used.

use stokes_complex::Image;
use stokes_complex::raster::read_image;
use stokes_dec::{Calculus, Dim2};
use stokes_phasefield::images::{image_complex, psnr, quantize};
use stokes_phasefield::{Alpha, AtModel, DEFAULT_EPSILONS, PhaseFieldError, Variant, synthetic};

/// When a stage stops.
#[derive(Clone, Copy, Debug)]
enum Rule {
    /// max|Δv| < 1e-4 or this many alternations.
    Cap(usize),
    /// one alternation lowers the energy by less than this fraction of it (cap 100).
    Energy(f64),
    /// max|Δu| below this (cap 100).
    U(f64),
}

fn run(
    noisy: &Image,
    clean: &Image,
    alpha: f64,
    lambda: f64,
    rule: Rule,
) -> Result<(f64, usize), PhaseFieldError> {
    let (w, h) = (noisy.width(), noisy.height());
    let complex = image_complex(w, h, Variant::U2V0)?;
    let calc = Calculus::<_, Dim2>::new(&complex)?;
    let g: Vec<Vec<f64>> = (0..noisy.channels()).map(|c| noisy.channel(c)).collect();
    let mut at = AtModel::new(&calc, Variant::U2V0, &g, Alpha::Uniform(alpha))?;
    let mut total = 0;
    for &eps in &DEFAULT_EPSILONS {
        let cap = match rule {
            Rule::Cap(n) => n,
            _ => 100,
        };
        for _ in 0..cap {
            let (v0, u0, e0) = (
                at.v().to_vec(),
                at.u().to_vec(),
                at.energy(eps, lambda).total(),
            );
            at.solve_u()?;
            at.solve_v(eps, lambda)?;
            total += 1;
            let dv = at
                .v()
                .iter()
                .zip(&v0)
                .fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
            let du = at
                .u()
                .iter()
                .zip(&u0)
                .flat_map(|(a, b)| a.iter().zip(b))
                .fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
            let e1 = at.energy(eps, lambda).total();
            let stop = dv < 1e-4
                || match rule {
                    Rule::Cap(_) => false,
                    Rule::Energy(f) => (e0 - e1) < f * e1,
                    Rule::U(t) => du < t,
                };
            if stop {
                break;
            }
        }
    }
    let u = Image::from_channels(w, h, at.u())?;
    Ok((psnr(&quantize(&u, 8)?, clean)?, total))
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let mut cases: Vec<(String, Image, Image, f64, f64)> = Vec::new();
    if args.is_empty() {
        let (clean, noisy) = synthetic::builtin();
        cases.push(("built-in".into(), clean, noisy, 0.1, 0.01));
    }
    for c in args.chunks(4) {
        let [clean, noisy, a, l] = c else {
            return Err("arguments come in fours: CLEAN NOISY ALPHA LAMBDA".into());
        };
        cases.push((
            noisy.clone(),
            read_image(clean.as_ref())?,
            read_image(noisy.as_ref())?,
            a.parse()?,
            l.parse()?,
        ));
    }
    let rules = [
        Rule::Cap(5),
        Rule::Cap(10),
        Rule::Cap(20),
        Rule::Cap(50),
        Rule::Energy(1e-3),
        Rule::Energy(1e-4),
        Rule::U(1e-3),
    ];
    for (name, clean, noisy, a, l) in &cases {
        println!("{name} (α {a}, λ {l}): input {:.2} dB", psnr(noisy, clean)?);
        for r in rules {
            let (p, n) = run(noisy, clean, *a, *l, r)?;
            println!("  {r:?}: {p:.2} dB, {n} alternations");
        }
    }
    Ok(())
}
