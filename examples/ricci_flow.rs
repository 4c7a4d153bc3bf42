//! Discrete Ricci flow of the unit sphere to the metric of a cube (Gu 2024, "Cross Field
//! Construction Algorithm", steps 1–2): eight cones of one quarter turn each, K̄ = π/2, at the
//! vertices nearest to the cube corners (±1, ±1, ±1)/√3, zero curvature elsewhere; Gauss–Bonnet
//! Σ K̄ = 8 · π/2 = 4π = 2πχ.
//!
//! Newton's method on the convex discrete Yamabe energy, ∂E/∂uᵢ = Kᵢ − K̄ᵢ with the cotangent
//! Laplacian as Hessian, ℓ̃ᵢⱼ = e^{(uᵢ+uⱼ)/2} ℓᵢⱼ, Ptolemy flips keeping the triangulation
//! intrinsically Delaunay. Prints every Newton iteration (curvature error max|K − K̄|, energy,
//! step, flips), the curvature at the cones, the spread of the conformal factor over the eight
//! (symmetric) cones, and checks the planar layout: every face congruent to its face of the
//! flat metric and counter-clockwise. Writes `ricci_cube_layout.obj` (the sphere with the
//! layout as texture coordinates, one `vt` per vertex of the cut-open surface) into the
//! directory given as the first argument (default: the temporary directory).
//!
//! Run: `cargo run --release --example ricci_flow [OUT_DIR]`

use std::f64::consts::FRAC_PI_2;
use stokes::complex::{CellComplex, EdgeLengths, generators};
use stokes::fields::ricci::{Cone, RicciOptions, ricci_flow};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let dir = std::env::args()
        .nth(1)
        .map(std::path::PathBuf::from)
        .unwrap_or_else(std::env::temp_dir);
    let sphere = generators::icosphere(4)?;
    let pos = sphere.positions();
    println!(
        "icosphere: {} vertices, {} faces",
        sphere.num_cells(0),
        sphere.num_cells(2)
    );
    let s = 1.0 / 3f64.sqrt();
    let mut cones = Vec::new();
    for corner in 0..8 {
        let c = [0, 1, 2].map(|a| if corner >> a & 1 == 1 { -s } else { s });
        let d2 = |p: &[f64; 3]| (0..3).map(|a| (p[a] - c[a]).powi(2)).sum::<f64>();
        let v = (0..pos.len())
            .min_by(|&a, &b| d2(&pos[a]).total_cmp(&d2(&pos[b])))
            .ok_or("empty mesh")?;
        println!(
            "  cone {corner}: corner ({:+.3}, {:+.3}, {:+.3}) → vertex {v:>4} at distance {:.4}",
            c[0],
            c[1],
            c[2],
            d2(&pos[v]).sqrt()
        );
        cones.push(Cone::quarter_turns(v, 1));
    }
    let lengths = EdgeLengths::from_embedding(&sphere)?;
    println!(
        "{:>5} {:>14} {:>16} {:>8} {:>6}",
        "iter", "max |K − K̄|", "energy", "step", "flips"
    );
    let t = std::time::Instant::now();
    let flat = ricci_flow(
        sphere.complex(),
        &lengths,
        &cones,
        &RicciOptions::default(),
        |e| {
            println!(
                "{:>5} {:>14.3e} {:>16.10} {:>8.4} {:>6}",
                e.iteration, e.max_curvature_error, e.energy, e.step, e.flips
            )
        },
    )?;
    println!(
        "converged in {} Newton steps ({:.0} ms): max |K − K̄| = {:.2e}, {} Ptolemy flips",
        flat.iterations(),
        t.elapsed().as_secs_f64() * 1e3,
        flat.max_curvature_error(),
        flat.flips().len()
    );
    let k = flat.curvature();
    let u = flat.conformal_factors();
    let cone_err = cones
        .iter()
        .map(|c| (k[c.vertex] - FRAC_PI_2).abs())
        .fold(0.0, f64::max);
    let total: f64 = k.iter().sum();
    let (umin, umax) = cones
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |m, c| {
            (m.0.min(u[c.vertex]), m.1.max(u[c.vertex]))
        });
    println!(
        "cones: max |K − π/2| = {cone_err:.2e}; Σ K = {total:.12} (4π = {:.12}); conformal factor at the cones in [{umin:.6}, {umax:.6}]",
        4.0 * std::f64::consts::PI
    );

    let layout = flat.layout()?;
    let (uv, he) = (layout.uv(), flat.halfedge_edges());
    let ell = flat.edge_lengths();
    let (mut len_err, mut clockwise) = (0.0f64, 0usize);
    for f in 0..layout.faces().len() {
        for c in 0..3 {
            let (p, q) = (uv[3 * f + c], uv[3 * f + (c + 1) % 3]);
            let d = ((q[0] - p[0]).powi(2) + (q[1] - p[1]).powi(2)).sqrt();
            let l = ell[he[3 * f + c] as usize];
            len_err = len_err.max((d - l).abs() / l);
        }
        let [a, b, c] = [uv[3 * f], uv[3 * f + 1], uv[3 * f + 2]];
        if (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]) <= 0.0 {
            clockwise += 1;
        }
    }
    println!(
        "layout: {} faces, {} cut-open vertices; max relative edge-length error {len_err:.2e}; {clockwise} faces not counter-clockwise",
        layout.faces().len(),
        layout.uv_vertices().len()
    );
    let path = dir.join("ricci_cube_layout.obj");
    layout.write_obj(&path, Some(pos))?;
    println!("wrote {}", path.display());
    Ok(())
}
