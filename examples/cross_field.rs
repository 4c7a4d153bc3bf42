//! Cross fields (4-direction fields on faces) and their singularities, with the index theorem
//! Σᵥ kᵥ = 4χ (kᵥ in quarter turns; Gu 2024, (14)).
//!
//! 1. The smoothest cross field (Knöppel, Crane, Pinkall, Schröder 2013): the eigenvector of
//!    the smallest eigenvalue of the connection Laplacian of u_f = e^{4iθ_f},
//!    E(u) = Σₑ wₑ |u_g − e^{4iρₑ} u_f|², A u = λ M u — on a torus, a genus-2 surface and the
//!    icosphere; the singularities sit wherever the field needs them. (The genus-2 surface is
//!    the boundary of a box with two square holes: flat except at its 24 corners, whose
//!    curvatures ±π/2 are whole quarter turns, so a parallel cross field exists — λ = 0 — with
//!    its singularities exactly at the corners, +1 at the 8 convex ones and −1 at the 16 of the
//!    holes.)
//! 2. The flat-metric cross field on the sphere: Ricci flow to eight cones of index 1 at the
//!    vertices nearest to the cube corners, the holonomy of the flat metric corrected on the
//!    generators (none on a sphere), the parallel cross transported and mapped back to the
//!    input faces; its singularities recomputed with the input metric's connection must be
//!    exactly the eight prescribed cones.
//!
//! Prints the singularities found (vertex, index, position) and Σ k against 4χ.
//!
//! Run: `cargo run --release --example cross_field`

use stokes::complex::{CellComplex, Embedded, SurfaceMesh, generators};
use stokes::fields::connection::Connection;
use stokes::fields::crossfield::flat_metric_cross_field;
use stokes::fields::direction::{SmoothestOptions, field_energy, smoothest_field};
use stokes::fields::index::Singularity;
use stokes::fields::ricci::RicciOptions;

fn show(
    mesh: &Embedded<SurfaceMesh>,
    sing: &[Singularity],
) -> Result<i32, Box<dyn std::error::Error>> {
    let by_index = |k: i32| sing.iter().filter(|s| s.index == k).count();
    let mut kinds: Vec<i32> = sing.iter().map(|s| s.index).collect();
    kinds.sort_unstable();
    kinds.dedup();
    let summary: Vec<String> = kinds
        .iter()
        .map(|&k| format!("{} of index {k:+}", by_index(k)))
        .collect();
    println!("  {} singularities: {}", sing.len(), summary.join(", "));
    for s in sing.iter().take(12) {
        let p = mesh.positions()[s.vertex];
        println!(
            "    vertex {:>5}  index {:+}  at ({:+.3}, {:+.3}, {:+.3})",
            s.vertex, s.index, p[0], p[1], p[2]
        );
    }
    if sing.len() > 12 {
        println!("    … {} more", sing.len() - 12);
    }
    let total: i32 = sing.iter().map(|s| s.index).sum();
    let chi = mesh.euler_characteristic() as i32;
    println!(
        "  Σ k = {total} quarter turns, 4χ = {} → {}",
        4 * chi,
        if total == 4 * chi { "ok" } else { "MISMATCH" }
    );
    if total != 4 * chi {
        return Err("the index theorem fails".into());
    }
    Ok(total)
}

fn smoothest(name: &str, mesh: &Embedded<SurfaceMesh>) -> Result<(), Box<dyn std::error::Error>> {
    let conn = Connection::from_embedding(mesh)?;
    let t = std::time::Instant::now();
    let s = smoothest_field(&conn, &SmoothestOptions::default())?;
    println!(
        "{name} ({} faces, χ = {}): smoothest cross field λ = {:.6}, E = {:.6}, residual {:.1e}, {} solves, {:.0} ms",
        mesh.num_cells(2),
        mesh.euler_characteristic(),
        s.eigenvalue,
        field_energy(&conn, &s.field)?,
        s.residual,
        s.iterations,
        t.elapsed().as_secs_f64() * 1e3
    );
    show(mesh, &s.field.singularities(&conn)?)?;
    Ok(())
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    smoothest("torus", &generators::torus(2.0, 0.7, 48, 24)?)?;
    smoothest("genus-2 surface", &generators::genus_surface(2, 3)?)?;
    let sphere = generators::icosphere(3)?;
    smoothest("icosphere", &sphere)?;

    // prescribed: index 1 at the 8 vertices nearest to the cube corners
    let pos = sphere.positions();
    let s = 1.0 / 3f64.sqrt();
    let mut cones: Vec<Singularity> = (0..8)
        .map(|corner| {
            let c = [0, 1, 2].map(|a| if corner >> a & 1 == 1 { -s } else { s });
            let d2 = |p: &[f64; 3]| (0..3).map(|a| (p[a] - c[a]).powi(2)).sum::<f64>();
            let vertex = (0..pos.len())
                .min_by(|&a, &b| d2(&pos[a]).total_cmp(&d2(&pos[b])))
                .unwrap_or(0);
            Singularity { vertex, index: 1 }
        })
        .collect();
    cones.sort_by_key(|c| c.vertex);
    let conn = Connection::from_embedding(&sphere)?;
    let t = std::time::Instant::now();
    let cf = flat_metric_cross_field(&conn, &cones, &RicciOptions::default())?;
    println!(
        "icosphere, flat-metric cross field with 8 cones of index 1: Ricci flow {} steps, max |K − K̄| = {:.1e}, max misfit {:.4} rad (< π/4 = {:.4}), {:.0} ms",
        cf.ricci_iterations,
        cf.curvature_error,
        cf.max_misfit,
        std::f64::consts::FRAC_PI_4,
        t.elapsed().as_secs_f64() * 1e3
    );
    let found = cf.field.singularities(&conn)?;
    show(&sphere, &found)?;
    println!(
        "  singularities = prescribed cones: {}",
        if found == cones { "yes" } else { "NO" }
    );
    if found != cones {
        return Err("the flat-metric cross field has other singularities than prescribed".into());
    }
    Ok(())
}
