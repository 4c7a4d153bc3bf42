//! Bases of the harmonic 1-forms (d₁h = 0, d₀ᵀ⋆₁h = 0) of a torus and a genus-2 surface,
//! built two ways (Gu 2024, "Algorithm for H¹(M, R)" and "Algorithm for Random Harmonic
//! One-form"):
//!
//! 1. from cohomology: the slicing forms ωⱼ of the tree-cotree homology generators γᵢ and
//!    their harmonic representatives hⱼ = ωⱼ − dηⱼ (d₀ᵀ⋆₁d₀ ηⱼ = d₀ᵀ⋆₁ωⱼ), whose periods
//!    Pᵢⱼ = ∫_{γᵢ} hⱼ are the intersection numbers γᵢ·γⱼ — integers;
//! 2. at random: harmonic parts of random 1-forms (full Hodge decomposition), ⋆₁-orthonormalised.
//!
//! Prints for each: the number of forms (2g), the closed and coclosed residuals, the period
//! matrix against the generators, and for the random basis its Gram matrix (≈ I) and how far
//! each random form is from the span of the cohomology basis (the two spaces must agree).
//!
//! Run: `cargo run --release --example harmonic_forms`

use stokes::complex::{CellComplex, Embedded, SurfaceMesh, generators};
use stokes::dec::{Barycentric, Calculus, D1, Dim2, Form, Primal};
use stokes::topology::cohomology::period_matrix;
use stokes::topology::harmonic::{
    gram_matrix, harmonic_basis_from_cohomology, random_harmonic_basis,
};

fn print_matrix(title: &str, m: &[Vec<f64>]) {
    println!("  {title}:");
    for row in m {
        let cells: Vec<String> = row
            .iter()
            .map(|&x| format!("{:>9.5}", if x.abs() < 5e-6 { 0.0 } else { x }))
            .collect();
        println!("    [{}]", cells.join(" "));
    }
}

/// The ⋆₁-distance of `w` from span{`basis`}, relative to ‖w‖ (Gram–Schmidt on a copy).
fn distance_from_span(
    calc: &Calculus<&Embedded<SurfaceMesh>, Dim2>,
    basis: &[Form<D1, Primal>],
    w: &Form<D1, Primal>,
) -> Result<f64, Box<dyn std::error::Error>> {
    let mut ortho: Vec<Form<D1, Primal>> = Vec::new();
    for b in basis {
        let mut v = b.clone();
        for _ in 0..2 {
            for o in &ortho {
                v = v.add_scaled(-calc.inner(&v, o)?, o)?;
            }
        }
        let n = calc.inner(&v, &v)?.sqrt();
        ortho.push(v.scaled(1.0 / n));
    }
    let mut r = w.clone();
    for _ in 0..2 {
        for o in &ortho {
            r = r.add_scaled(-calc.inner(&r, o)?, o)?;
        }
    }
    Ok((calc.inner(&r, &r)? / calc.inner(w, w)?).sqrt())
}

fn run(name: &str, mesh: &Embedded<SurfaceMesh>) -> Result<(), Box<dyn std::error::Error>> {
    // the circumcentric ⋆₁ of these meshes vanishes on some edges (cyclic quads cut by a
    // diagonal), and the random construction needs ⋆₁⁻¹: the barycentric dual is positive
    let calc = Calculus::<_, Dim2>::with_dual(mesh, Barycentric)?;
    let genus = (2 - mesh.euler_characteristic()) / 2;
    println!(
        "{name}: {} vertices, {} edges, {} faces, genus {genus}",
        mesh.num_cells(0),
        mesh.num_cells(1),
        mesh.num_cells(2)
    );
    let (cohomology, from_cohomology) = harmonic_basis_from_cohomology(&calc, mesh.complex())?;
    println!(
        "  from cohomology: {} forms, closed residual {:.2e}, coclosed residual {:.2e}",
        from_cohomology.forms.len(),
        from_cohomology.closed_residual,
        from_cohomology.coclosed_residual
    );
    let p = period_matrix(&cohomology.loops, &from_cohomology.forms)?;
    print_matrix("periods ∫_{γᵢ} hⱼ (the intersection matrix γᵢ·γⱼ)", &p);
    let worst = p
        .iter()
        .flatten()
        .zip(cohomology.periods.iter().flatten())
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max);
    let off_integer = p
        .iter()
        .flatten()
        .map(|x| (x - x.round()).abs())
        .fold(0.0, f64::max);
    println!(
        "  max |∫ hⱼ − ∫ ωⱼ| over the generators = {worst:.2e}, max distance to an integer = {off_integer:.2e}"
    );

    let random = random_harmonic_basis(&calc, (2 * genus) as usize, 7)?;
    println!(
        "  random: {} forms from {} draws, closed residual {:.2e}, coclosed residual {:.2e}",
        random.forms.len(),
        random.draws,
        random.closed_residual,
        random.coclosed_residual
    );
    let g = gram_matrix(&calc, &random.forms)?;
    let gram_err = g
        .iter()
        .enumerate()
        .flat_map(|(i, r)| r.iter().enumerate().map(move |(j, x)| (i, j, *x)))
        .map(|(i, j, x)| (x - if i == j { 1.0 } else { 0.0 }).abs())
        .fold(0.0, f64::max);
    println!("  random: max |Gram − I| = {gram_err:.2e}");
    print_matrix(
        "periods ∫_{γᵢ} hⱼ of the random basis",
        &period_matrix(&cohomology.loops, &random.forms)?,
    );
    let mut span = 0.0f64;
    for w in &random.forms {
        span = span.max(distance_from_span(&calc, &from_cohomology.forms, w)?);
    }
    println!("  random forms vs span of the cohomology basis: max relative distance {span:.2e}");
    Ok(())
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    run("torus", &generators::torus(2.0, 0.7, 48, 24)?)?;
    run("genus-2 surface", &generators::genus_surface(2, 4)?)?;
    Ok(())
}
