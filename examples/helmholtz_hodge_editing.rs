//! Helmholtz–Hodge decomposition of a tangent vector field on a torus, and vector-field
//! editing by prescribing its harmonic part (see docs/helmholtz-hodge.md).
//!
//! The field is X = ∇f + n × ∇g + a ∇φ + b n × ∇φ on the torus of revolution (radii R > r),
//! f = z + 0.3xy, g = 0.5x − 0.2yz, φ the angle about the z axis, ∇ the surface gradient and
//! n the outward normal. ∇f is curl-free, n × ∇g divergence-free, and ∇φ = ê_u/ρ and
//! n × ∇φ = ê_v/ρ (ρ the distance to the z axis) are the two harmonic fields: the line
//! integral of the harmonic part along a loop winding m_u times around the z axis and m_v
//! times around the tube is 2π(a m_u + b m_v r/√(R² − r²)).
//!
//! Through 1-forms: ω = ♭X (edge line integrals), ω = dη + δΩ + h by
//! `stokes_topology::hodge::HodgeSolver` (⋆₁-orthogonal), the vector fields ♯dη, ♯δΩ, ♯h by
//! Whitney interpolation. Prints the parts' norms, their orthogonality in the ⋆₁ inner
//! product (exact to rounding) and in the L² product of the Whitney fields (a discretisation
//! error), the reconstruction ω = dη + δΩ + h, the errors against the exact parts, and the
//! periods of h on the two generator loops against the formula above. Then it edits the
//! field: h is replaced by the harmonic form with the periods of (a′, b′) = (−a, 2b), the
//! field rebuilt as ω′ = dη + δΩ + h′, its periods printed before and after, and ω′
//! decomposed again (the same dη and δΩ come back, and h′).
//!
//! Run: `cargo run --release --example helmholtz_hodge_editing`

use stokes::complex::{Embedded, SurfaceMesh};
use stokes::dec::{Calculus, D1, D2, Dim2, Form, Primal};
use stokes::topology::EdgePath;
use stokes::topology::cohomology::period;
use stokes::topology::harmonic::harmonic_basis_from_cohomology;
use stokes::topology::hodge::HodgeSolver;

/// The major radius R.
pub const R: f64 = 2.0;
/// The tube radius r.
pub const RT: f64 = 0.7;
/// The harmonic coefficients (a, b) of the input field.
pub const AB: [f64; 2] = [0.8, 0.5];
/// The harmonic coefficients (a′, b′) prescribed by the edit.
pub const EDITED: [f64; 2] = [-0.8, 1.0];

type V3 = [f64; 3];
type Error = Box<dyn std::error::Error>;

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
fn add(a: V3, b: V3) -> V3 {
    [a[0] + b[0], a[1] + b[1], a[2] + b[2]]
}
fn tangential(x: V3, n: V3) -> V3 {
    sub(x, scale(dot(x, n) / dot(n, n), n))
}

/// The torus with every other ring of vertices shifted by half a step in the long direction:
/// all triangles acute, so the circumcentric ⋆₁ is positive (the plain grid torus has ⋆₁ = 0
/// on its diagonals, and the coexact solve needs ⋆₁⁻¹).
pub fn staggered_torus(nu: usize, nv: usize) -> Result<Embedded<SurfaceMesh>, Error> {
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

/// g = 0.5x − 0.2yz, the stream function of the divergence-free part.
pub fn g(p: V3) -> f64 {
    0.5 * p[0] - 0.2 * p[1] * p[2]
}

/// The exact parts at the torus point nearest to p: ∇f, n × ∇g, ∇φ, n × ∇φ.
pub fn parts(p: V3) -> [V3; 4] {
    let (q, n) = project(p);
    let grad_f = tangential([0.3 * q[1], 0.3 * q[0], 1.0], n);
    let grad_g = tangential([0.5, -0.2 * q[2], -0.2 * q[1]], n);
    let rho2 = q[0] * q[0] + q[1] * q[1];
    let grad_phi = [-q[1] / rho2, q[0] / rho2, 0.0];
    [grad_f, cross(n, grad_g), grad_phi, cross(n, grad_phi)]
}

/// The harmonic part a ∇φ + b n × ∇φ.
pub fn harmonic_field(p: V3, ab: [f64; 2]) -> V3 {
    let x = parts(p);
    add(scale(ab[0], x[2]), scale(ab[1], x[3]))
}

/// How often a closed vertex loop winds around the z axis (m_u) and around the tube (m_v).
pub fn windings(pos: &[V3], cycle: &EdgePath) -> [i64; 2] {
    let angles = |p: V3| {
        let rho = (p[0] * p[0] + p[1] * p[1]).sqrt();
        [p[1].atan2(p[0]), p[2].atan2(rho - R)]
    };
    let mut turn = [0.0f64; 2];
    for w in cycle.vertices.windows(2) {
        let (a, b) = (angles(pos[w[0]]), angles(pos[w[1]]));
        for k in 0..2 {
            let mut d = b[k] - a[k];
            d -= std::f64::consts::TAU * (d / std::f64::consts::TAU).round();
            turn[k] += d;
        }
    }
    turn.map(|t| (t / std::f64::consts::TAU).round() as i64)
}

/// The exact period of the harmonic field with coefficients `ab` on a loop of windings `m`:
/// 2π(a m_u + b m_v r/√(R² − r²)).
pub fn exact_period(ab: [f64; 2], m: [i64; 2]) -> f64 {
    std::f64::consts::TAU
        * (ab[0] * m[0] as f64 + ab[1] * m[1] as f64 * RT / (R * R - RT * RT).sqrt())
}

/// Everything the example prints.
#[derive(Debug, Clone)]
pub struct Figures {
    /// Vertices, edges, faces.
    pub counts: [usize; 3],
    /// ⋆₁-norms of ω, dη, δΩ, h.
    pub norms: [f64; 4],
    /// ⟨dη, δΩ⟩, ⟨dη, h⟩, ⟨δΩ, h⟩ in the ⋆₁ product, divided by ‖ω‖².
    pub star_inner: [f64; 3],
    /// |‖ω‖² − ‖dη‖² − ‖δΩ‖² − ‖h‖²| / ‖ω‖².
    pub pythagoras: f64,
    /// ‖ω − dη − δΩ − h‖∞ / ‖ω‖∞.
    pub reconstruction: f64,
    /// The cosines of the angles between the Whitney fields ♯dη, ♯δΩ, ♯h in L²
    /// (αᵀM₁β / (‖α‖ ‖β‖), M₁ the Whitney mass matrix): (dη, δΩ), (dη, h), (δΩ, h).
    pub whitney_cosines: [f64; 3],
    /// Relative ⋆₁-errors of dη, δΩ, h against ♭ of ∇f, n × ∇g, a∇φ + b n×∇φ.
    pub part_errors: [f64; 3],
    /// max |⋆₂Ω + (g − ḡ)| / max |g − ḡ| (the copotential against the stream function).
    pub copotential_error: f64,
    /// The windings (m_u, m_v) of the two generator loops.
    pub windings: [[i64; 2]; 2],
    /// The periods of h on the loops, and the exact ones.
    pub periods_h: [[f64; 2]; 2],
    /// The periods of ω on the loops before and after the edit.
    pub periods_omega: [[f64; 2]; 2],
    /// The periods of the new harmonic part h′ on the loops, and the prescribed ones.
    pub periods_edited: [[f64; 2]; 2],
    /// After decomposing ω′ again: ‖dη″ − dη‖/‖dη‖, ‖δΩ″ − δΩ‖/‖δΩ‖, ‖h″ − h′‖/‖h′‖.
    pub redecomposition: [f64; 3],
    /// The relative L² error of ♯ω′ against ∇f + n × ∇g + a′∇φ + b′ n × ∇φ (at the face
    /// barycentres), and of ♯ω against X.
    pub field_errors: [f64; 2],
}

/// The decomposition and its edit: the mesh, the four fields ♯ω, ♯dη, ♯δΩ, ♯h and the edited
/// ♯ω′ (one vector per face), and the figures.
pub struct Run {
    /// The torus.
    pub mesh: Embedded<SurfaceMesh>,
    /// ♯ω, ♯dη, ♯δΩ, ♯h, ♯ω′ at the face barycentres.
    pub fields: [Vec<V3>; 5],
    /// The figures.
    pub figures: Figures,
}

/// Decomposes and edits the field on the staggered torus with nu × nv vertices.
pub fn compute(nu: usize, nv: usize) -> Result<Run, Error> {
    let torus = staggered_torus(nu, nv)?;
    let calc = Calculus::<_, Dim2>::new(&torus)?;
    let pos = torus.positions().to_vec();
    let at_vertices: Vec<[V3; 4]> = pos.iter().map(|&p| parts(p)).collect();
    let field = |ab: [f64; 2], x: &[V3; 4]| {
        add(add(x[0], x[1]), add(scale(ab[0], x[2]), scale(ab[1], x[3])))
    };
    let total: Vec<V3> = at_vertices.iter().map(|x| field(AB, x)).collect();
    let omega = calc.flat_vertices(&total)?;
    let exact_parts: Vec<Form<D1, Primal>> = [
        at_vertices.iter().map(|x| x[0]).collect::<Vec<_>>(),
        at_vertices.iter().map(|x| x[1]).collect(),
        pos.iter().map(|&p| harmonic_field(p, AB)).collect(),
    ]
    .iter()
    .map(|v| calc.flat_vertices(v))
    .collect::<Result<_, _>>()?;

    let hodge = HodgeSolver::new(&calc)?;
    let h = hodge.decompose(&omega)?;
    let norm = |a: &Form<D1, Primal>| calc.inner(a, a).map(f64::sqrt);
    let nw = norm(&omega)?;
    let norms = [nw, norm(&h.exact)?, norm(&h.coexact)?, norm(&h.harmonic)?];
    let rel = |a: &Form<D1, Primal>, b: &Form<D1, Primal>| calc.inner(a, b).map(|x| x / (nw * nw));
    let star_inner = [
        rel(&h.exact, &h.coexact)?,
        rel(&h.exact, &h.harmonic)?,
        rel(&h.coexact, &h.harmonic)?,
    ];
    let pythagoras =
        (nw * nw - norms[1].powi(2) - norms[2].powi(2) - norms[3].powi(2)).abs() / (nw * nw);
    let sum = h
        .exact
        .add_scaled(1.0, &h.coexact)?
        .add_scaled(1.0, &h.harmonic)?;
    let reconstruction = sum.add_scaled(-1.0, &omega)?.max_abs() / omega.max_abs();

    // L² of the Whitney fields
    let m1 = calc.whitney_mass1()?;
    let w = |a: &Form<D1, Primal>, b: &Form<D1, Primal>| -> Result<f64, Error> {
        let ma = m1.matrix().apply(a.values());
        Ok(ma.iter().zip(b.values()).map(|(x, y)| x * y).sum())
    };
    let cos = |a: &Form<D1, Primal>, b: &Form<D1, Primal>| -> Result<f64, Error> {
        Ok(w(a, b)? / (w(a, a)? * w(b, b)?).sqrt())
    };
    let whitney_cosines = [
        cos(&h.exact, &h.coexact)?,
        cos(&h.exact, &h.harmonic)?,
        cos(&h.coexact, &h.harmonic)?,
    ];
    let form_err = |a: &Form<D1, Primal>, b: &Form<D1, Primal>| -> Result<f64, Error> {
        Ok(norm(&a.add_scaled(-1.0, b)?)? / norm(b)?)
    };
    let part_errors = [
        form_err(&h.exact, &exact_parts[0])?,
        form_err(&h.coexact, &exact_parts[1])?,
        form_err(&h.harmonic, &exact_parts[2])?,
    ];

    // the copotential: ⋆₂Ω against −(g − ḡ) at the barycentres (area-weighted mean)
    let tris = calc.triangles()?;
    let star2 = calc.star::<D2>()?;
    let s2 = star2.matrix().diagonal().ok_or("⋆₂ is not diagonal")?;
    let bary = |f: usize| {
        let c = tris.corners(f).map(|v| pos[v as usize]);
        scale(1.0 / 3.0, add(add(c[0], c[1]), c[2]))
    };
    let areas: Vec<f64> = s2.iter().map(|x| 1.0 / x).collect();
    let gv: Vec<f64> = (0..tris.len()).map(|f| g(project(bary(f)).0)).collect();
    let gbar = gv.iter().zip(&areas).map(|(a, b)| a * b).sum::<f64>() / areas.iter().sum::<f64>();
    let psi: Vec<f64> = h
        .copotential
        .values()
        .iter()
        .zip(s2)
        .map(|(o, s)| o * s)
        .collect();
    let (mut num, mut den) = (0.0f64, 0.0f64);
    for f in 0..tris.len() {
        num = num.max((psi[f] + (gv[f] - gbar)).abs());
        den = den.max((gv[f] - gbar).abs());
    }
    let copotential_error = num / den;

    // periods on the generator loops
    let (cohomology, basis) = harmonic_basis_from_cohomology(&calc, torus.complex())?;
    let loops = &cohomology.loops;
    if loops.len() != 2 || basis.forms.len() != 2 {
        return Err(format!("expected b₁ = 2 on the torus, got {} loops", loops.len()).into());
    }
    let m = [windings(&pos, &loops[0]), windings(&pos, &loops[1])];
    let periods_h = [0, 1].map(|i| {
        [
            period(&h.harmonic, &loops[i]).unwrap_or(f64::NAN),
            exact_period(AB, m[i]),
        ]
    });

    // the edit: h′ = Σ cⱼ hⱼ with ∮_γᵢ h′ = the periods of (a′, b′)
    let p: Vec<Vec<f64>> = (0..2)
        .map(|i| (0..2).map(|j| period(&basis.forms[j], &loops[i])).collect())
        .collect::<Result<_, _>>()?;
    let target = [exact_period(EDITED, m[0]), exact_period(EDITED, m[1])];
    let det = p[0][0] * p[1][1] - p[0][1] * p[1][0];
    if det.abs() < 1e-9 {
        return Err("the period matrix of the harmonic basis is singular".into());
    }
    let c = [
        (target[0] * p[1][1] - p[0][1] * target[1]) / det,
        (p[0][0] * target[1] - p[1][0] * target[0]) / det,
    ];
    let h_new = basis.forms[0]
        .scaled(c[0])
        .add_scaled(c[1], &basis.forms[1])?;
    let omega_new = h
        .exact
        .add_scaled(1.0, &h.coexact)?
        .add_scaled(1.0, &h_new)?;
    let periods_edited = [0, 1].map(|i| [period(&h_new, &loops[i]).unwrap_or(f64::NAN), target[i]]);
    let periods_omega = [0, 1].map(|i| {
        [
            period(&omega, &loops[i]).unwrap_or(f64::NAN),
            period(&omega_new, &loops[i]).unwrap_or(f64::NAN),
        ]
    });
    let again = hodge.decompose(&omega_new)?;
    let redecomposition = [
        form_err(&again.exact, &h.exact)?,
        form_err(&again.coexact, &h.coexact)?,
        form_err(&again.harmonic, &h_new)?,
    ];

    // the vector fields at the barycentres
    let fields = [
        calc.whitney_sharp(&omega)?,
        calc.whitney_sharp(&h.exact)?,
        calc.whitney_sharp(&h.coexact)?,
        calc.whitney_sharp(&h.harmonic)?,
        calc.whitney_sharp(&omega_new)?,
    ];
    let field_error = |sharp: &[V3], ab: [f64; 2]| {
        let (mut e, mut s) = (0.0, 0.0);
        for f in 0..tris.len() {
            let c = tris.corners(f).map(|v| pos[v as usize]);
            let nrm = cross(sub(c[1], c[0]), sub(c[2], c[0]));
            let area = 0.5 * dot(nrm, nrm).sqrt();
            let x = tangential(field(ab, &parts(bary(f))), nrm);
            let d = sub(sharp[f], x);
            e += area * dot(d, d);
            s += area * dot(x, x);
        }
        (e / s).sqrt()
    };
    let field_errors = [field_error(&fields[4], EDITED), field_error(&fields[0], AB)];
    let counts = [pos.len(), calc.num_cells(1), calc.num_cells(2)];
    Ok(Run {
        mesh: torus,
        fields,
        figures: Figures {
            counts,
            norms,
            star_inner,
            pythagoras,
            reconstruction,
            whitney_cosines,
            part_errors,
            copotential_error,
            windings: m,
            periods_h,
            periods_omega,
            periods_edited,
            redecomposition,
            field_errors,
        },
    })
}

/// Prints the figures of one run.
pub fn print(f: &Figures) {
    println!(
        "torus R = {R}, r = {RT}: {} vertices, {} edges, {} faces; X = ∇f + n×∇g + {}∇φ + {} n×∇φ",
        f.counts[0], f.counts[1], f.counts[2], AB[0], AB[1]
    );
    println!(
        "  ⋆₁-norms: ‖ω‖ = {:.5}, ‖dη‖ = {:.5}, ‖δΩ‖ = {:.5}, ‖h‖ = {:.5}",
        f.norms[0], f.norms[1], f.norms[2], f.norms[3]
    );
    println!(
        "  ⋆₁-orthogonality / ‖ω‖²: ⟨dη,δΩ⟩ = {:.1e}, ⟨dη,h⟩ = {:.1e}, ⟨δΩ,h⟩ = {:.1e}; Pythagoras defect {:.1e}",
        f.star_inner[0], f.star_inner[1], f.star_inner[2], f.pythagoras
    );
    println!(
        "  reconstruction ‖ω − dη − δΩ − h‖∞ / ‖ω‖∞ = {:.1e}",
        f.reconstruction
    );
    println!(
        "  L² cosines of the Whitney fields: (♯dη, ♯δΩ) {:.1e}, (♯dη, ♯h) {:.1e}, (♯δΩ, ♯h) {:.1e}",
        f.whitney_cosines[0], f.whitney_cosines[1], f.whitney_cosines[2]
    );
    println!(
        "  errors against the exact parts (⋆₁, relative): dη {:.2e}, δΩ {:.2e}, h {:.2e}; ⋆₂Ω vs −(g − ḡ) {:.2e}",
        f.part_errors[0], f.part_errors[1], f.part_errors[2], f.copotential_error
    );
    for i in 0..2 {
        println!(
            "  loop {i} (winds {} × around z, {} × around the tube): ∮h = {:+.5} (exact {:+.5})",
            f.windings[i][0], f.windings[i][1], f.periods_h[i][0], f.periods_h[i][1]
        );
    }
    println!(
        "  edit: h′ with (a′, b′) = ({}, {}); ∮h′ = {:+.5}, {:+.5} (prescribed {:+.5}, {:+.5})",
        EDITED[0],
        EDITED[1],
        f.periods_edited[0][0],
        f.periods_edited[1][0],
        f.periods_edited[0][1],
        f.periods_edited[1][1]
    );
    println!(
        "  periods of ω before → after: loop 0 {:+.5} → {:+.5}, loop 1 {:+.5} → {:+.5}",
        f.periods_omega[0][0], f.periods_omega[0][1], f.periods_omega[1][0], f.periods_omega[1][1]
    );
    println!(
        "  ω′ decomposed again: dη {:.1e}, δΩ {:.1e}, h′ {:.1e} (relative changes)",
        f.redecomposition[0], f.redecomposition[1], f.redecomposition[2]
    );
    println!(
        "  vector fields (L², relative): ♯ω vs X {:.2e}, ♯ω′ vs X′ = ∇f + n×∇g + a′∇φ + b′n×∇φ {:.2e}",
        f.field_errors[1], f.field_errors[0]
    );
}

#[allow(dead_code)]
fn main() -> Result<(), Error> {
    for (nu, nv) in [(60, 24), (120, 48)] {
        print(&compute(nu, nv)?.figures);
    }
    Ok(())
}
