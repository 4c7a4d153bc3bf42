//! A conformal parameterisation of a torus of revolution by a holomorphic 1-form (Gu 2024,
//! "Holomorphic 1-form Basis"): the harmonic basis hₖ from cohomology, the conjugates
//! ⋆hₖ = Σⱼ Λₖⱼ hⱼ (Λᵀ = W⁻¹S from the wedge and wedge-star matrices), the holomorphic form
//! ζ = ω + i⋆ω normalised on the a-cycle (∫_a ζ = 1), and the map
//!
//!   z(v) = ∫_{v₀}^{v} ζ
//!
//! integrated along a spanning tree of the torus cut open into a disk (a closed form on a disk
//! is exact, so the tree does not matter; the residual on the non-tree edges shows it).
//!
//! The b-period τ = ∫_b ζ is the conformal modulus. For the torus with radii R > r,
//! ds² = (R + r cos v)²(du² + dw²) with dw = r dv / (R + r cos v), so the flat torus is the
//! rectangle 2π × 2πr/√(R² − r²): |τ| = r/√(R² − r²) (the a-cycle around the z axis) or its
//! inverse, and Re τ ≡ 0 modulo 1 (τ is defined up to τ ↦ τ + 1, the b-cycle up to adding
//! the a-cycle). Prints, on three refinements: τ against the exact modulus, the double-conjugation
//! error max|Λ² + I|, the exactness residual, and the conformality of the map — per face the
//! ratio σ₁/σ₂ ≥ 1 of the singular values of its Jacobian (1 for a conformal map), mean and
//! max, and the number of faces whose orientation flips. Writes the finest map as
//! `holomorphic_torus.obj` (positions `v`, the map as texture coordinates `vt`, one per vertex
//! of the cut mesh) into the directory given as the first argument (default: the temporary
//! directory).
//!
//! Run: `cargo run --release --example holomorphic_parameterisation [OUT_DIR]`

use std::collections::VecDeque;
use std::io::Write;
use stokes::complex::{Embedded, SurfaceMesh, generators};
use stokes::dec::{Calculus, Dim2};
use stokes::topology::cohomology::period_matrix;
use stokes::topology::harmonic::harmonic_basis_from_cohomology;
use stokes::topology::holomorphic::{holomorphic_basis, riemann_period_matrix};
use stokes::topology::{EdgePath, cut_graph, cut_mesh};

/// The winding number of a closed vertex loop around the z axis.
fn winding_about_z(positions: &[[f64; 3]], path: &EdgePath) -> i64 {
    let mut total = 0.0;
    for w in path.vertices.windows(2) {
        let (p, q) = (positions[w[0]], positions[w[1]]);
        let mut d = q[1].atan2(q[0]) - p[1].atan2(p[0]);
        d -= std::f64::consts::TAU * (d / std::f64::consts::TAU).round();
        total += d;
    }
    (total / std::f64::consts::TAU).round() as i64
}

/// The singular values σ₁ ≥ σ₂ of a 2×2 matrix and its determinant.
fn singular_values(m: [[f64; 2]; 2]) -> (f64, f64, f64) {
    let [[a, b], [c, d]] = m;
    let s = a * a + b * b + c * c + d * d;
    let det = a * d - b * c;
    let disc = (s * s - 4.0 * det * det).max(0.0).sqrt();
    (
        ((s + disc) / 2.0).sqrt(),
        ((s - disc) / 2.0).max(0.0).sqrt(),
        det,
    )
}

struct Parameterisation {
    cut_positions: Vec<[f64; 3]>,
    faces: Vec<Vec<usize>>,
    z: Vec<[f64; 2]>,
}

fn parameterise(
    torus: &Embedded<SurfaceMesh>,
    major: f64,
    minor: f64,
) -> Result<Parameterisation, Box<dyn std::error::Error>> {
    let mesh = torus.complex();
    let calc = Calculus::<_, Dim2>::new(torus)?;
    let (cohomology, harmonic) = harmonic_basis_from_cohomology(&calc, mesh)?;
    let holo = holomorphic_basis(&calc, &harmonic.forms)?;
    let tau = riemann_period_matrix(
        &cohomology.loops,
        &cohomology.periods,
        &harmonic.forms,
        &holo,
    )?;
    // ζ = Σ xₖ (hₖ + i ⋆hₖ) with ∫_a Re ζ = 1 and ∫_a Im ζ = 0
    let p = period_matrix(&cohomology.loops, &harmonic.forms)?;
    let q = period_matrix(&cohomology.loops, &holo.conjugates)?;
    let a = &tau.a_cycles[0];
    let along =
        |m: &[Vec<f64>], c: &[f64], k: usize| -> f64 { (0..c.len()).map(|l| c[l] * m[l][k]).sum() };
    let (m00, m01) = (along(&p, a, 0), along(&p, a, 1));
    let (m10, m11) = (along(&q, a, 0), along(&q, a, 1));
    let det = m00 * m11 - m01 * m10;
    let x = [m11 / det, -m10 / det]; // solves [[m00, m01], [m10, m11]] x = (1, 0)
    let re: Vec<f64> = (0..mesh.num_edges())
        .map(|e| x[0] * harmonic.forms[0].values()[e] + x[1] * harmonic.forms[1].values()[e])
        .collect();
    let im: Vec<f64> = (0..mesh.num_edges())
        .map(|e| x[0] * holo.conjugates[0].values()[e] + x[1] * holo.conjugates[1].values()[e])
        .collect();
    let b = &tau.b_cycles[0];
    let tau_b = [
        (0..2).map(|k| x[k] * along(&p, b, k)).sum::<f64>(),
        (0..2).map(|k| x[k] * along(&q, b, k)).sum::<f64>(),
    ];
    // the a-cycle as a combination of the loops: find the loop it is, to know its winding
    let a_loop = (0..a.len())
        .find(|&l| a[l].abs() > 0.5)
        .ok_or("empty a-cycle")?;
    let ratio = minor / (major * major - minor * minor).sqrt();
    let exact = if winding_about_z(torus.positions(), &cohomology.loops[a_loop]) != 0 {
        ratio
    } else {
        1.0 / ratio
    };
    println!(
        "{:>6} {:>10.6} {:>10.6} {:>10.2e} {:>10.2e} {:>9.2e}",
        mesh.num_faces(),
        tau.im[0][0],
        exact,
        (tau.im[0][0].abs() - exact).abs() / exact,
        (tau.re[0][0] - tau.re[0][0].round()).abs(),
        holo.double_conjugation_error(),
    );
    let cross = (tau_b[0] - tau.re[0][0]).abs() + (tau_b[1] - tau.im[0][0]).abs();
    if cross > 1e-8 {
        return Err(format!("the b-period of ζ ({tau_b:?}) disagrees with τ by {cross:e}").into());
    }

    // the torus cut open into a disk; ζ pulled back edge by edge
    let cut = cut_graph(mesh)?;
    let disk = cut_mesh(mesh, &cut)?;
    let dm = &disk.mesh;
    let n = dm.num_vertices();
    let mut adj: Vec<Vec<(usize, usize, f64)>> = vec![Vec::new(); n];
    for e in 0..dm.num_edges() {
        let [u, v] = dm.edge_vertices(e).map(|x| x as usize);
        let orig = disk.edge_origin[e];
        let sign = if disk.vertex_origin[u] == mesh.edge_vertices(orig)[0] as usize {
            1.0
        } else {
            -1.0
        };
        adj[u].push((v, orig, sign));
        adj[v].push((u, orig, -sign));
    }
    let mut z = vec![[f64::NAN; 2]; n];
    let mut queue = VecDeque::from([0usize]);
    z[0] = [0.0, 0.0];
    while let Some(u) = queue.pop_front() {
        for &(v, e, s) in &adj[u] {
            if z[v][0].is_nan() {
                z[v] = [z[u][0] + s * re[e], z[u][1] + s * im[e]];
                queue.push_back(v);
            }
        }
    }
    if z.iter().any(|p| p[0].is_nan()) {
        return Err("the cut mesh is not connected".into());
    }
    let mut exactness = 0.0f64;
    for u in 0..n {
        for &(v, e, s) in &adj[u] {
            exactness = exactness
                .max((z[v][0] - z[u][0] - s * re[e]).abs())
                .max((z[v][1] - z[u][1] - s * im[e]).abs());
        }
    }
    // conformality: per face, the Jacobian of the map from the face (in its own plane) to C
    let cut_positions = disk.positions(torus.positions())?;
    let (mut sum, mut worst, mut flipped, mut area) = (0.0, 1.0f64, 0usize, 0.0);
    let faces: Vec<Vec<usize>> = (0..dm.num_faces())
        .map(|f| dm.face_vertices(f).iter().map(|&v| v as usize).collect())
        .collect();
    for f in &faces {
        let (p0, p1, p2) = (
            cut_positions[f[0]],
            cut_positions[f[1]],
            cut_positions[f[2]],
        );
        let e1 = [p1[0] - p0[0], p1[1] - p0[1], p1[2] - p0[2]];
        let e2 = [p2[0] - p0[0], p2[1] - p0[1], p2[2] - p0[2]];
        let l1 = (e1[0] * e1[0] + e1[1] * e1[1] + e1[2] * e1[2]).sqrt();
        let dot = (e1[0] * e2[0] + e1[1] * e2[1] + e1[2] * e2[2]) / l1;
        let c = [
            e1[1] * e2[2] - e1[2] * e2[1],
            e1[2] * e2[0] - e1[0] * e2[2],
            e1[0] * e2[1] - e1[1] * e2[0],
        ];
        let h = (c[0] * c[0] + c[1] * c[1] + c[2] * c[2]).sqrt() / l1;
        // local coordinates x₁ = (l1, 0), x₂ = (dot, h); J [x₁ x₂] = [z₁ − z₀, z₂ − z₀]
        let dz1 = [z[f[1]][0] - z[f[0]][0], z[f[1]][1] - z[f[0]][1]];
        let dz2 = [z[f[2]][0] - z[f[0]][0], z[f[2]][1] - z[f[0]][1]];
        let j = [
            [dz1[0] / l1, (dz2[0] - dz1[0] * dot / l1) / h],
            [dz1[1] / l1, (dz2[1] - dz1[1] * dot / l1) / h],
        ];
        let (s1, s2, det) = singular_values(j);
        if det <= 0.0 {
            flipped += 1;
        }
        let r = s1 / s2;
        let w = 0.5 * l1 * h;
        sum += w * r;
        area += w;
        worst = worst.max(r);
    }
    println!(
        "{:>6} exactness residual {:.1e}; σ₁/σ₂: area-mean {:.5}, max {:.4}; flipped faces {}",
        "",
        exactness,
        sum / area,
        worst,
        flipped
    );
    Ok(Parameterisation {
        cut_positions,
        faces,
        z,
    })
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let dir = std::env::args()
        .nth(1)
        .map(std::path::PathBuf::from)
        .unwrap_or_else(std::env::temp_dir);
    let (major, minor) = (2.0f64, 0.7f64);
    println!(
        "torus R = {major}, r = {minor}: conformal modulus r/√(R² − r²) = {:.6}",
        minor / (major * major - minor * minor).sqrt()
    );
    println!(
        "{:>6} {:>10} {:>10} {:>10} {:>10} {:>9}",
        "faces", "Im τ", "exact", "rel. err", "Re τ mod 1", "|Λ²+I|"
    );
    let mut last = None;
    for (nu, nv) in [(24, 12), (48, 24), (96, 48)] {
        let torus = generators::torus(major, minor, nu, nv)?;
        last = Some(parameterise(&torus, major, minor)?);
    }
    let par = last.ok_or("no mesh")?;
    let path = dir.join("holomorphic_torus.obj");
    let mut out = std::io::BufWriter::new(std::fs::File::create(&path)?);
    writeln!(
        out,
        "# torus, conformal parameterisation by a holomorphic 1-form"
    )?;
    for p in &par.cut_positions {
        writeln!(out, "v {} {} {}", p[0], p[1], p[2])?;
    }
    for z in &par.z {
        writeln!(out, "vt {} {}", z[0], z[1])?;
    }
    for f in &par.faces {
        let items: Vec<String> = f.iter().map(|v| format!("{0}/{0}", v + 1)).collect();
        writeln!(out, "f {}", items.join(" "))?;
    }
    out.flush()?;
    println!("wrote {}", path.display());
    Ok(())
}
