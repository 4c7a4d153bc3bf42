//! The Helmholtz–Hodge decomposition of a tangent vector field on a torus, through 1-forms:
//! X ↦ ω = ♭X (edge line integrals, trapezoid rule) ↦ ω = dη + δΩ + h (stokes-topology's
//! Hodge solver, ⋆₁-orthogonal) ↦ the vector fields ♯dη, ♯δΩ, ♯h (Whitney interpolation at
//! the face barycentres; MIT DEC lecture 2019, "Whitney forms" and "Helmholtz–Hodge
//! decomposition").
//!
//! The field is built from its exact parts on the torus of revolution (radii R > r):
//!
//!   X = ∇f + n × ∇g + c ∇φ,  f = z + 0.3xy, g = 0.5x − 0.2yz, φ the angle about the z axis,
//!
//! ∇ the surface gradient and n the outward normal. ∇f is exact, n × ∇g coexact
//! (divergence-free, orthogonal to the harmonic fields) and ∇φ = (−y, x, 0)/(x² + y²) harmonic
//! (dφ is closed and Δφ = 0), so the discrete parts must converge to them. The torus is
//! triangulated with every other ring shifted by half a step, so that all triangles are
//! acute and the circumcentric ⋆₁ is positive (the plain grid torus has ⋆₁ = 0 on its
//! diagonals). Prints, on two refinements: the ⋆₁-norms of the three parts; the relative
//! errors of the potential η against f − f̄ and of each 1-form part against ♭ of its exact
//! vector field; the relative L² errors of the ♯ vector fields against the exact parts; and
//! ♭♯ = id on the closed parts (to rounding). Halving the mesh size divides the 1-form errors
//! by about 4 and the ♯ errors (pointwise Whitney interpolation) by about 2.
//!
//! Run: `cargo run --release --example vector_field_hodge`

use stokes::complex::{Embedded, SurfaceMesh};
use stokes::dec::{Calculus, D0, D1, Dim2, Form, Primal};
use stokes::topology::hodge::HodgeSolver;

const R: f64 = 2.0;
const RT: f64 = 0.7;
const C: f64 = 0.8;

type V3 = [f64; 3];

fn sub(a: V3, b: V3) -> V3 {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}
fn dot(a: V3, b: V3) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}
fn cross(a: V3, b: V3) -> V3 {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}
fn scale(c: f64, a: V3) -> V3 {
    [c * a[0], c * a[1], c * a[2]]
}
fn tangential(x: V3, n: V3) -> V3 {
    sub(x, scale(dot(x, n) / dot(n, n), n))
}

/// The torus with every other ring of vertices shifted by half a step in the long direction.
fn staggered_torus(
    nu: usize,
    nv: usize,
) -> Result<Embedded<SurfaceMesh>, Box<dyn std::error::Error>> {
    Ok(stokes::complex::generators::staggered_torus(R, RT, nu, nv)?)
}

/// The nearest point of the torus and the outward normal there.
fn project(p: V3) -> (V3, V3) {
    let rho = (p[0] * p[0] + p[1] * p[1]).sqrt();
    let (cu, su) = (p[0] / rho, p[1] / rho);
    let (dr, dz) = (rho - R, p[2]);
    let d = (dr * dr + dz * dz).sqrt();
    let n = [dr / d * cu, dr / d * su, dz / d];
    let q = [(R + RT * dr / d) * cu, (R + RT * dr / d) * su, RT * dz / d];
    (q, n)
}

fn f(p: V3) -> f64 {
    p[2] + 0.3 * p[0] * p[1]
}

/// The three exact parts (∇f, n × ∇g, c∇φ) at the torus point nearest to p.
fn parts(p: V3) -> [V3; 3] {
    let (q, n) = project(p);
    let grad_f = tangential([0.3 * q[1], 0.3 * q[0], 1.0], n);
    let grad_g = tangential([0.5, -0.2 * q[2], -0.2 * q[1]], n);
    let rho2 = q[0] * q[0] + q[1] * q[1];
    [
        grad_f,
        cross(n, grad_g),
        [-C * q[1] / rho2, C * q[0] / rho2, 0.0],
    ]
}

fn run(nu: usize, nv: usize) -> Result<(), Box<dyn std::error::Error>> {
    let torus = staggered_torus(nu, nv)?;
    let calc = Calculus::<_, Dim2>::new(&torus)?;
    let pos = torus.positions();
    println!(
        "torus {nu}×{nv}: {} vertices, {} faces",
        pos.len(),
        2 * nu * nv
    );
    // per-vertex field and its exact parts
    let at_vertices: Vec<[V3; 3]> = pos.iter().map(|&p| parts(p)).collect();
    let total: Vec<V3> = at_vertices
        .iter()
        .map(|[a, b, c]| [a[0] + b[0] + c[0], a[1] + b[1] + c[1], a[2] + b[2] + c[2]])
        .collect();
    let omega = calc.flat_vertices(&total)?;
    let flats = (0..3)
        .map(|k| calc.flat_vertices(&at_vertices.iter().map(|x| x[k]).collect::<Vec<_>>()))
        .collect::<Result<Vec<_>, _>>()?;

    let hodge = HodgeSolver::new(&calc)?;
    let h = hodge.decompose(&omega)?;
    let norm = |a: &Form<D1, Primal>| calc.inner(a, a).map(f64::sqrt);
    println!(
        "  ‖♭X‖ = {:.5}: ‖dη‖ = {:.5}, ‖δΩ‖ = {:.5}, ‖h‖ = {:.5}",
        norm(&omega)?,
        norm(&h.exact)?,
        norm(&h.coexact)?,
        norm(&h.harmonic)?
    );

    // η against f − f̄ (⋆₀-weighted means)
    let star0 = calc.star::<D0>()?;
    let w = star0.matrix().diagonal().ok_or("⋆₀ is not diagonal")?;
    let fv: Vec<f64> = pos.iter().map(|&p| f(p)).collect();
    let fbar = fv.iter().zip(w).map(|(a, b)| a * b).sum::<f64>() / w.iter().sum::<f64>();
    let eta = h.potential.values();
    let (mut num, mut den) = (0.0f64, 0.0f64);
    for v in 0..fv.len() {
        num = num.max((eta[v] - (fv[v] - fbar)).abs());
        den = den.max((fv[v] - fbar).abs());
    }
    let form_err =
        |a: &Form<D1, Primal>, b: &Form<D1, Primal>| -> Result<f64, Box<dyn std::error::Error>> {
            Ok(norm(&a.add_scaled(-1.0, b)?)? / norm(b)?)
        };
    println!(
        "  1-forms: max|η − (f − f̄)| / max|f − f̄| = {:.2e}; ‖dη − ♭∇f‖ = {:.2e}, ‖δΩ − ♭(n×∇g)‖ = {:.2e}, ‖h − ♭(c∇φ)‖ = {:.2e} (relative)",
        num / den,
        form_err(&h.exact, &flats[0])?,
        form_err(&h.coexact, &flats[1])?,
        form_err(&h.harmonic, &flats[2])?
    );

    // ♯ of the parts at the barycentres against the exact parts there (projected to the face)
    let tris = calc.triangles()?;
    let sharp = [
        calc.whitney_sharp(&h.exact)?,
        calc.whitney_sharp(&h.coexact)?,
        calc.whitney_sharp(&h.harmonic)?,
    ];
    let mut err = [0.0f64; 3];
    let mut size = [0.0f64; 3];
    for fc in 0..tris.len() {
        let c = tris.corners(fc).map(|v| pos[v as usize]);
        let nrm = cross(sub(c[1], c[0]), sub(c[2], c[0]));
        let area = 0.5 * dot(nrm, nrm).sqrt();
        let bary = scale(
            1.0 / 3.0,
            [
                c[0][0] + c[1][0] + c[2][0],
                c[0][1] + c[1][1] + c[2][1],
                c[0][2] + c[1][2] + c[2][2],
            ],
        );
        let exact = parts(bary);
        for k in 0..3 {
            let e = tangential(exact[k], nrm);
            let d = sub(sharp[k][fc], e);
            err[k] += area * dot(d, d);
            size[k] += area * dot(e, e);
        }
    }
    println!(
        "  vector fields (L², relative): ♯dη vs ∇f {:.2e}, ♯δΩ vs n×∇g {:.2e}, ♯h vs c∇φ {:.2e}",
        (err[0] / size[0]).sqrt(),
        (err[1] / size[1]).sqrt(),
        (err[2] / size[2]).sqrt()
    );
    // ♭♯ is the identity on closed forms
    let roundtrip = |a: &Form<D1, Primal>| -> Result<f64, Box<dyn std::error::Error>> {
        let back = calc.flat_faces(&calc.whitney_sharp(a)?)?;
        Ok(back.add_scaled(-1.0, a)?.max_abs() / a.max_abs())
    };
    println!(
        "  ♭♯ on the closed parts: ‖♭♯dη − dη‖∞ = {:.1e}, ‖♭♯h − h‖∞ = {:.1e} (relative)",
        roundtrip(&h.exact)?,
        roundtrip(&h.harmonic)?
    );
    Ok(())
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    run(60, 24)?;
    run(120, 48)?;
    Ok(())
}
