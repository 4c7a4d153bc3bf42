//! Integral homology of the classical spaces by exact Smith normal form: Betti numbers and
//! torsion coefficients in every degree (the Klein bottle's H₁ = Z ⊕ Z/2, the projective
//! plane's H₁ = Z/2 and H₂ = 0).
//!
//! Run: `cargo run --release --example homology`

use stokes::complex::{CellComplex, generators};
use stokes::topology::homology;

fn show(name: &str, c: &dyn CellComplex) -> Result<(), Box<dyn std::error::Error>> {
    let h = homology(c)?;
    let groups: Vec<String> = (0..h.betti.len())
        .map(|k| {
            let mut parts = Vec::new();
            match h.betti[k] {
                0 => {}
                1 => parts.push("Z".to_string()),
                b => parts.push(format!("Z^{b}")),
            }
            parts.extend(h.torsion[k].iter().map(|t| format!("Z/{t}")));
            if parts.is_empty() {
                "0".into()
            } else {
                parts.join(" ⊕ ")
            }
        })
        .collect();
    println!(
        "{name:<18} χ = {:>3}   H = [{}]",
        c.euler_characteristic(),
        groups.join(", ")
    );
    Ok(())
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    show("sphere", &generators::icosphere(2)?)?;
    show("torus", &generators::torus(1.0, 0.4, 24, 12)?)?;
    show("genus-2 surface", &generators::genus_surface(2, 8)?)?;
    show("Klein bottle", &generators::klein_bottle(24, 12)?)?;
    show("projective plane", &generators::projective_plane(3)?)?;
    show("Möbius strip", &generators::mobius_strip(24, 4)?)?;
    show("solid cube (tets)", &generators::cube_tetrahedra(4, 1.0)?)?;
    Ok(())
}
