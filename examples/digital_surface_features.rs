//! Sharp features of voxel shapes (Coeurjolly, Foare, Gueth, Lachaud 2016): the
//! digital surface (the boundary surfels of the voxel set), its normals estimated by integral
//! invariants (the eigenvector of the smallest eigenvalue of the covariance of the voxels in
//! a ball of radius r = 3 voxels about each surfel), and AT^{2,0} on them as 3-channel data,
//!
//!   AT(u, v) = α|u − g|² + |(M01 v) δ₂u|² + λε|d₀v|² + λ/(4ε)|1 − v|²,
//!
//! whose v (per pointel; per surfel the mean of its four) is low on the sharp edges and u is
//! a piecewise smooth normal field. On a cube (side 20 voxels) and a cylinder (radius 10,
//! height 20), both with exact normals and edges known: prints the surfel counts, the mean
//! normal error of the estimate and of u away from the edges and next to them, and how v
//! separates the surfels at the edges (distance ≤ 1 voxel) from those away from them
//! (distance ≥ 4): mean v and the fraction with v < ½ in each. Writes
//! `features_cube.ply` and `features_cylinder.ply` (surfels coloured by v, red on the
//! features) into the directory given as the first argument (default: the temporary
//! directory).
//!
//! Run: `cargo run --release --example digital_surface_features [OUT_DIR]`

use std::path::Path;
use stokes::complex::io::{MeshData, write_mesh};
use stokes::complex::{BinaryVolume, Surfel};
use stokes::phasefield::digital::{
    FeatureOptions, features, surfel_centre, voxel_cube, voxel_cylinder,
};
use stokes::phasefield::surfaces::angle_deg;

/// Exact normal and distance to the nearest sharp edge of a surfel.
type Truth = dyn Fn(&Surfel, [f64; 3]) -> ([f64; 3], f64);

fn run(
    name: &str,
    volume: &BinaryVolume,
    truth: &Truth,
    out: &Path,
) -> Result<(), Box<dyn std::error::Error>> {
    let t = std::time::Instant::now();
    let f = features(volume, &FeatureOptions::default(), |_| {})?;
    let surfels = f.surface.surfels();
    println!(
        "{name}: {} voxels, {} surfels; {} AT alternations, {:.2} s",
        volume.count(),
        surfels.len(),
        f.iterations,
        t.elapsed().as_secs_f64()
    );
    #[derive(Default)]
    struct Acc {
        n: usize,
        est: f64,
        reg: f64,
        v: f64,
        low: usize,
    }
    let (mut near, mut far) = (Acc::default(), Acc::default());
    for (i, s) in surfels.iter().enumerate() {
        let (n, d) = truth(s, surfel_centre(s));
        let acc = if d <= 1.0 {
            &mut near
        } else if d >= 4.0 {
            &mut far
        } else {
            continue;
        };
        acc.n += 1;
        acc.est += angle_deg(f.estimated[i], n);
        acc.reg += angle_deg(f.normals[i], n);
        acc.v += f.surfel_v[i];
        acc.low += usize::from(f.surfel_v[i] < 0.5);
    }
    for (label, a) in [("at the edges (d ≤ 1)", &near), ("away (d ≥ 4)", &far)] {
        let n = a.n.max(1) as f64;
        println!(
            "  {label:<21} {:>5} surfels: normal error estimate {:>6.2}°, AT u {:>6.2}°; mean v {:.3}, v < ½ on {:>5.1}%",
            a.n,
            a.est / n,
            a.reg / n,
            a.v / n,
            100.0 * a.low as f64 / n
        );
    }
    let mut mesh = MeshData::from_surface(&f.surface);
    mesh.face_colors = Some(
        f.surfel_v
            .iter()
            .map(|&v| {
                let g = (255.0 * v.clamp(0.0, 1.0)) as u8;
                [255, g, g]
            })
            .collect(),
    );
    write_mesh(out, &mesh)?;
    println!("  wrote {}", out.display());
    Ok(())
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let dir = std::env::args()
        .nth(1)
        .map(std::path::PathBuf::from)
        .unwrap_or_else(std::env::temp_dir);
    let (n, margin) = (32usize, 6usize);
    let (lo, hi) = (margin as f64, (n - margin) as f64);

    // the cube [lo, hi]³: normals axis-aligned, edges where two in-face coordinates end
    let cube_truth = move |s: &Surfel, c: [f64; 3]| {
        let a = s.axis as usize;
        let d = (0..3)
            .filter(|&b| b != a)
            .map(|b| (c[b] - lo).min(hi - c[b]))
            .fold(f64::INFINITY, f64::min);
        (s.normal(), d)
    };
    run(
        "cube",
        &voxel_cube(n, margin)?,
        &cube_truth,
        &dir.join("features_cube.ply"),
    )?;

    // the cylinder of radius 10 about (n/2, n/2), z in [lo, hi]: the rims are the features
    let (radius, mid) = (10.0, n as f64 / 2.0);
    let cylinder_truth = move |s: &Surfel, c: [f64; 3]| {
        let (dx, dy) = (c[0] - mid, c[1] - mid);
        let rho = (dx * dx + dy * dy).sqrt();
        if s.axis == 2 {
            ([0.0, 0.0, f64::from(s.direction)], radius - rho)
        } else {
            ([dx / rho, dy / rho, 0.0], (c[2] - lo).min(hi - c[2]))
        }
    };
    run(
        "cylinder",
        &voxel_cylinder(n, radius, margin)?,
        &cylinder_truth,
        &dir.join("features_cylinder.ply"),
    )?;
    Ok(())
}
