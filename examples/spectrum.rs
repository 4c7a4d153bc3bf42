//! The smallest eigenvalues of the Laplace–Beltrami operator on the unit sphere,
//! L φ = λ ⋆₀ φ, against the smooth spectrum l(l + 1) with multiplicity 2l + 1.
//!
//! Run: `cargo run --release --example spectrum`

use stokes::complex::generators;
use stokes::dec::{Calculus, Dim2, spectrum::EigenOptions};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let sphere = generators::icosphere(4)?;
    let calc = Calculus::<_, Dim2>::new(&sphere)?;
    let pairs = calc.laplace_spectrum(16, &EigenOptions::default())?;
    println!(
        "{:>3} {:>12} {:>8} {:>10}",
        "i", "λ (discrete)", "l(l+1)", "rel. err"
    );
    let mut i = 0;
    for l in 0..4usize {
        let exact = (l * (l + 1)) as f64;
        for _ in 0..(2 * l + 1) {
            let lambda = pairs.values[i];
            let rel = if exact > 0.0 {
                (lambda - exact).abs() / exact
            } else {
                lambda.abs()
            };
            println!("{i:>3} {lambda:>12.6} {exact:>8} {rel:>10.2e}");
            i += 1;
        }
    }
    Ok(())
}
