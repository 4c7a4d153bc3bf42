//! Gallery item: the Helmholtz–Hodge decomposition of a tangent field on a torus and the
//! edit that prescribes its harmonic part — the field and the edit of
//! examples/helmholtz_hodge_editing.rs (docs/helmholtz-hodge.md), on a coarser torus so that
//! one arrow per face stays legible.

use super::{Gallery, arrow_marks, crop, hstack, norm, vstack};
use std::f64::consts::TAU;
use stokes_complex::io::MeshData;
use stokes_complex::{Embedded, SurfaceMesh};
use stokes_dec::{Calculus, D1, Dim2, Form, Primal};
use stokes_topology::EdgePath;
use stokes_topology::cohomology::period;
use stokes_topology::harmonic::harmonic_basis_from_cohomology;
use stokes_topology::hodge::HodgeSolver;
use stokes_viz::render_marked;
use stokes_viz::viridis;

/// The radii R > r of the torus of revolution.
const R: f64 = 2.0;
const RT: f64 = 0.7;
/// The harmonic coefficients (a, b) of the field, and (a′, b′) of the edit.
const AB: [f64; 2] = [0.8, 0.5];
const EDITED: [f64; 2] = [-0.8, 1.0];

type V3 = [f64; 3];

fn tangential(x: V3, n: V3) -> V3 {
    let c = (x[0] * n[0] + x[1] * n[1] + x[2] * n[2]) / (n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
    [x[0] - c * n[0], x[1] - c * n[1], x[2] - c * n[2]]
}

fn cross(a: V3, b: V3) -> V3 {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

/// The torus with every other ring shifted by half a step (all triangles acute: ⋆₁ > 0).
fn staggered_torus(nu: usize, nv: usize) -> crate::CliResult<Embedded<SurfaceMesh>> {
    Ok(stokes_complex::generators::staggered_torus(R, RT, nu, nv)?)
}

/// X = ∇f + n × ∇g + a∇φ + b n × ∇φ at a vertex of the torus (f = z + 0.3xy,
/// g = 0.5x − 0.2yz, φ the angle about the z axis, n the outward normal).
fn field(p: V3, ab: [f64; 2]) -> V3 {
    let rho = (p[0] * p[0] + p[1] * p[1]).sqrt();
    let (cu, su) = (p[0] / rho, p[1] / rho);
    let (dr, dz) = (rho - R, p[2]);
    let d = (dr * dr + dz * dz).sqrt();
    let n = [dr / d * cu, dr / d * su, dz / d];
    let grad_f = tangential([0.3 * p[1], 0.3 * p[0], 1.0], n);
    let grad_g = tangential([0.5, -0.2 * p[2], -0.2 * p[1]], n);
    let grad_phi = [-p[1] / (rho * rho), p[0] / (rho * rho), 0.0];
    let curl = cross(n, grad_g);
    let rot = cross(n, grad_phi);
    std::array::from_fn(|k| grad_f[k] + curl[k] + ab[0] * grad_phi[k] + ab[1] * rot[k])
}

/// The windings (around the z axis, around the tube) of a closed vertex loop.
fn windings(pos: &[V3], cycle: &EdgePath) -> [f64; 2] {
    let angles = |p: V3| {
        let rho = (p[0] * p[0] + p[1] * p[1]).sqrt();
        [p[1].atan2(p[0]), p[2].atan2(rho - R)]
    };
    let mut turn = [0.0f64; 2];
    for w in cycle.vertices.windows(2) {
        let (a, b) = (angles(pos[w[0]]), angles(pos[w[1]]));
        for k in 0..2 {
            let d = b[k] - a[k];
            turn[k] += d - TAU * (d / TAU).round();
        }
    }
    turn.map(|t| (t / TAU).round())
}

/// 2π(a m_u + b m_v r/√(R² − r²)): the exact period of a∇φ + b n × ∇φ.
fn exact_period(ab: [f64; 2], m: [f64; 2]) -> f64 {
    TAU * (ab[0] * m[0] + ab[1] * m[1] * RT / (R * R - RT * RT).sqrt())
}

/// helmholtz-hodge.png (X, ♯dη, ♯δΩ, ♯h in a 2 × 2 grid, |·| as colour on one scale) and
/// helmholtz-hodge-editing.png (X and the edited X′ side by side).
pub(super) fn pictures(g: &mut Gallery) -> crate::CliResult<()> {
    g.progress("Helmholtz–Hodge decomposition of a vector field on the torus, and its edit");
    let (nu, nv) = if g.small { (20, 8) } else { (36, 14) };
    let s = staggered_torus(nu, nv)?;
    let calc = Calculus::<_, Dim2>::new(&s)?;
    let pos = s.positions().to_vec();
    let x: Vec<V3> = pos.iter().map(|&p| field(p, AB)).collect();
    let omega = calc.flat_vertices(&x)?;
    let h = HodgeSolver::new(&calc)?.decompose(&omega)?;
    let nw2 = calc.inner(&omega, &omega)?;
    let ortho = [
        calc.inner(&h.exact, &h.coexact)?,
        calc.inner(&h.exact, &h.harmonic)?,
        calc.inner(&h.coexact, &h.harmonic)?,
    ]
    .iter()
    .fold(0.0f64, |m, v| m.max(v.abs() / nw2));
    let rebuilt = h
        .exact
        .add_scaled(1.0, &h.coexact)?
        .add_scaled(1.0, &h.harmonic)?;
    let reconstruction = rebuilt.add_scaled(-1.0, &omega)?.max_abs() / omega.max_abs();

    // the edit: h′ with the periods of (a′, b′) on the generator loops
    let (cohomology, basis) = harmonic_basis_from_cohomology(&calc, s.complex())?;
    let loops = &cohomology.loops;
    if loops.len() != 2 || basis.forms.len() != 2 {
        return Err("the torus should have b₁ = 2 generator loops".into());
    }
    let m = [windings(&pos, &loops[0]), windings(&pos, &loops[1])];
    let p: Vec<Vec<f64>> = (0..2)
        .map(|i| (0..2).map(|j| period(&basis.forms[j], &loops[i])).collect())
        .collect::<Result<_, _>>()?;
    let target = [exact_period(EDITED, m[0]), exact_period(EDITED, m[1])];
    let det = p[0][0] * p[1][1] - p[0][1] * p[1][0];
    if !(det.abs() > 1e-9) {
        return Err("the period matrix of the harmonic basis is singular".into());
    }
    let c = [
        (target[0] * p[1][1] - p[0][1] * target[1]) / det,
        (p[0][0] * target[1] - p[1][0] * target[0]) / det,
    ];
    let h_new = basis.forms[0]
        .scaled(c[0])
        .add_scaled(c[1], &basis.forms[1])?;
    let edited = h
        .exact
        .add_scaled(1.0, &h.coexact)?
        .add_scaled(1.0, &h_new)?;
    let periods = |w: &Form<D1, Primal>| -> crate::CliResult<[f64; 2]> {
        Ok([period(w, &loops[0])?, period(w, &loops[1])?])
    };
    let (before, after) = (periods(&h.harmonic)?, periods(&h_new)?);
    crate::note!(
        "  ⋆₁-orthogonality {ortho:.0e}, reconstruction {reconstruction:.0e}; ∮h = ({:.3}, {:.3}) → ∮h′ = ({:.3}, {:.3})",
        before[0],
        before[1],
        after[0],
        after[1]
    );

    let sharp = [
        calc.whitney_sharp(&omega)?,
        calc.whitney_sharp(&h.exact)?,
        calc.whitney_sharp(&h.coexact)?,
        calc.whitney_sharp(&h.harmonic)?,
        calc.whitney_sharp(&edited)?,
    ];
    let hi = sharp
        .iter()
        .flatten()
        .map(|&v| norm(v))
        .fold(0.0f64, f64::max);
    let mesh = MeshData::from_surface(&s);
    let mut style = g.large_style();
    style.edges = false;
    let panel = |field: &[V3]| -> crate::CliResult<stokes_complex::Image> {
        let colors: Vec<[f64; 3]> = field
            .iter()
            .map(|&v| viridis(if hi > 0.0 { norm(v) / hi } else { 0.0 }))
            .collect();
        let marks = arrow_marks(&s, field, hi, g.small);
        crop(&render_marked(&mesh, Some(&colors), &style, &marks)?, 12)
    };
    let panels: Vec<stokes_complex::Image> =
        sharp.iter().map(|f| panel(f)).collect::<Result<_, _>>()?;
    let grid = vstack(&[
        hstack(&[panels[0].clone(), panels[1].clone()])?,
        hstack(&[panels[2].clone(), panels[3].clone()])?,
    ])?;
    g.png("helmholtz-hodge.png", &grid)?;
    g.png(
        "helmholtz-hodge-editing.png",
        &hstack(&[panels[0].clone(), panels[4].clone()])?,
    )
}
