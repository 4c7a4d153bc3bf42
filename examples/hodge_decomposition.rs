//! The Hodge decomposition of a random 1-form, ω = dη + δΩ + h (Gu 2024, "Hodge
//! Decomposition"): dη the ⋆₁-projection onto the exact forms (d₀ᵀ⋆₁d₀ η = d₀ᵀ⋆₁ω), δΩ =
//! ⋆₁⁻¹d₁ᵀ⋆₂Ω onto the coexact forms (⋆₂d₁⋆₁⁻¹d₁ᵀ⋆₂ Ω = ⋆₂d₁ω) and the harmonic remainder h
//! with d₁h = 0 and d₀ᵀ⋆₁h = 0.
//!
//! On a genus-2 surface (b₁ = 4; built from squares cut into right triangles, whose
//! circumcentric ⋆₁ vanishes on the diagonals, so the barycentric dual is used) and on the
//! icosphere (b₁ = 0, circumcentric dual: h must vanish). Prints the ⋆₁-norms of the three
//! parts, the mutual inner products ⟨a, b⟩ / ‖ω‖², the reconstruction error
//! ‖ω − dη − δΩ − h‖∞, Pythagoras ‖ω‖² = ‖dη‖² + ‖δΩ‖² + ‖h‖², the closed and coclosed
//! residuals of h, and — independently — h against the ⋆₁-projection of ω onto the span of
//! the harmonic basis built from the cohomology generators.
//!
//! Run: `cargo run --release --example hodge_decomposition`

use stokes::complex::{CellComplex, Embedded, SurfaceMesh, generators};
use stokes::dec::{Barycentric, Calculus, D1, Dim2, DualStructure, Form, Primal};
use stokes::topology::harmonic::{SplitMix64, gram_matrix, harmonic_basis_from_cohomology};
use stokes::topology::hodge::{HodgeSolver, closed_residual};

/// Solves the small dense system `a x = b` by Gaussian elimination with partial pivoting.
fn dense_solve(mut a: Vec<Vec<f64>>, mut b: Vec<f64>) -> Option<Vec<f64>> {
    let n = b.len();
    for k in 0..n {
        let p = (k..n).max_by(|&i, &j| a[i][k].abs().total_cmp(&a[j][k].abs()))?;
        if a[p][k].abs() < 1e-300 {
            return None;
        }
        a.swap(k, p);
        b.swap(k, p);
        for i in k + 1..n {
            let f = a[i][k] / a[k][k];
            for j in k..n {
                a[i][j] -= f * a[k][j];
            }
            b[i] -= f * b[k];
        }
    }
    let mut x = vec![0.0; n];
    for k in (0..n).rev() {
        let s: f64 = (k + 1..n).map(|j| a[k][j] * x[j]).sum();
        x[k] = (b[k] - s) / a[k][k];
    }
    Some(x)
}

fn run(
    name: &str,
    mesh: &Embedded<SurfaceMesh>,
    dual: impl DualStructure + 'static,
) -> Result<(), Box<dyn std::error::Error>> {
    let calc = Calculus::<_, Dim2>::with_dual(mesh, dual)?;
    let counts = mesh.cell_counts();
    println!(
        "{name}: {} vertices, {} edges, {} faces, χ = {}, {} dual",
        counts[0],
        counts[1],
        counts[2],
        mesh.euler_characteristic(),
        calc.dual_name()
    );
    let t = std::time::Instant::now();
    let hodge = HodgeSolver::new(&calc)?;
    let mut rng = SplitMix64::new(2024);
    let omega: Form<D1, Primal> =
        calc.form((0..calc.num_cells(1)).map(|_| rng.next_f64()).collect())?;
    let h = hodge.decompose(&omega)?;
    let elapsed = t.elapsed();
    let norm = |a: &Form<D1, Primal>| calc.inner(a, a).map(f64::sqrt);
    let (nw, ne, nc, nh) = (
        norm(&omega)?,
        norm(&h.exact)?,
        norm(&h.coexact)?,
        norm(&h.harmonic)?,
    );
    println!("  ‖ω‖ = {nw:.6}   ‖dη‖ = {ne:.6}   ‖δΩ‖ = {nc:.6}   ‖h‖ = {nh:.6}");
    let rel = |a: &Form<D1, Primal>, b: &Form<D1, Primal>| calc.inner(a, b).map(|x| x / (nw * nw));
    println!(
        "  orthogonality ⟨dη,δΩ⟩ = {:.2e}   ⟨dη,h⟩ = {:.2e}   ⟨δΩ,h⟩ = {:.2e}  (relative to ‖ω‖²)",
        rel(&h.exact, &h.coexact)?,
        rel(&h.exact, &h.harmonic)?,
        rel(&h.coexact, &h.harmonic)?
    );
    let sum = h
        .exact
        .add_scaled(1.0, &h.coexact)?
        .add_scaled(1.0, &h.harmonic)?;
    println!(
        "  reconstruction ‖ω − dη − δΩ − h‖∞ = {:.2e}   Pythagoras |‖ω‖² − Σ‖·‖²| / ‖ω‖² = {:.2e}",
        sum.add_scaled(-1.0, &omega)?.max_abs(),
        (nw * nw - ne * ne - nc * nc - nh * nh).abs() / (nw * nw)
    );
    // residuals relative to ω's scale (h may be zero)
    let curl_h = closed_residual(&calc, h.harmonic.values())? * h.harmonic.max_abs();
    let cocl_h = hodge
        .exact_solver()
        .coclosed_residual(h.harmonic.values())?
        * h.harmonic.max_abs();
    println!(
        "  h: ‖d₁h‖∞ / ‖ω‖∞ = {:.2e}   ‖d₀ᵀ⋆₁h‖∞ / (‖⋆₁‖∞‖ω‖∞) = {:.2e}   (solve: {:.0} ms)",
        curl_h / omega.max_abs(),
        cocl_h / omega.max_abs(),
        elapsed.as_secs_f64() * 1e3
    );
    if mesh.euler_characteristic() != 2 {
        // independent check: h = the ⋆₁-projection of ω onto span{hᵢ}, hᵢ the harmonic
        // representatives of the slicing forms of the homology generators
        let (_, basis) = harmonic_basis_from_cohomology(&calc, mesh.complex())?;
        let g = gram_matrix(&calc, &basis.forms)?;
        let rhs = basis
            .forms
            .iter()
            .map(|b| calc.inner(b, &omega))
            .collect::<Result<Vec<_>, _>>()?;
        let c = dense_solve(g, rhs).ok_or("singular Gram matrix of the harmonic basis")?;
        let mut proj = calc.zero_form::<D1, Primal>();
        for (ci, b) in c.iter().zip(&basis.forms) {
            proj = proj.add_scaled(*ci, b)?;
        }
        let diff = proj.add_scaled(-1.0, &h.harmonic)?;
        println!(
            "  dim harmonic = {} (b₁ = 2g = {})   ‖h − projection onto harmonic basis‖ / ‖h‖ = {:.2e}",
            basis.forms.len(),
            2 - mesh.euler_characteristic(),
            norm(&diff)? / nh
        );
    } else {
        println!("  b₁ = 0: ‖h‖ / ‖ω‖ = {:.2e}", nh / nw);
    }
    Ok(())
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    run(
        "genus-2 surface",
        &generators::genus_surface(2, 4)?,
        Barycentric,
    )?;
    run(
        "icosphere",
        &generators::icosphere(4)?,
        stokes::dec::Circumcentric,
    )?;
    Ok(())
}
