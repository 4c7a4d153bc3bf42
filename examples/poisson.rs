//! Poisson's equation on the unit sphere, −Δu = f with u = z and f = 2z (Δ_S z = −2z), on
//! successive refinements of the icosphere: the discrete solution u = L⁺ ⋆₀ f (L = d₀ᵀ⋆₁d₀, the
//! cotangent Laplacian; ⋆₀ the circumcentric dual areas) converges at second order.
//!
//! Run: `cargo run --release --example poisson`

use stokes::complex::generators;
use stokes::dec::{Calculus, D0, Dim2, Primal, solve::PoissonSolver};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    println!(
        "{:>6} {:>9} {:>12} {:>6}",
        "level", "vertices", "max error", "rate"
    );
    let mut last: Option<(f64, f64)> = None;
    for level in 2..=5 {
        let sphere = generators::icosphere(level)?;
        let calc = Calculus::<_, Dim2>::new(&sphere)?;
        let z: Vec<f64> = sphere.positions().iter().map(|p| p[2]).collect();
        let f = calc.form::<D0, Primal>(z.iter().map(|z| 2.0 * z).collect())?;
        let mass = calc.mass()?;
        let b = &mass * &f;
        let weights = mass
            .matrix()
            .diagonal()
            .map(|d| d.to_vec())
            .unwrap_or_default();
        let poisson = PoissonSolver::new(&calc.laplacian()?.to_faer()?, &weights)?;
        let u = poisson.solve(b.values())?;
        let err = u
            .iter()
            .zip(&z)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max);
        // mesh size h ~ 2^-level
        let h = 0.5f64.powi(level as i32);
        let rate = last.map(|(h0, e0)| (e0 / err).ln() / (h0 / h).ln());
        match rate {
            Some(r) => println!("{level:>6} {:>9} {err:>12.3e} {r:>6.2}", z.len()),
            None => println!("{level:>6} {:>9} {err:>12.3e} {:>6}", z.len(), "—"),
        }
        last = Some((h, err));
    }
    Ok(())
}
