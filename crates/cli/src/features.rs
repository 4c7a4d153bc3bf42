//! `stokes features`: sharp features of a digital surface (the boundary of a voxel set) by
//! Ambrosio–Tortorelli on its integral-invariant normals.

use crate::mesh_denoise::{bytes, check_ext};
use clap::{Args, ValueEnum};
use serde_json::json;
use std::path::PathBuf;
use stokes_complex::BinaryVolume;
use stokes_complex::io::{self, Attribute, MeshData};
use stokes_phasefield::Event;
use stokes_phasefield::digital::{self, FeatureOptions};

/// The built-in voxel shapes.
#[derive(Clone, Copy, Debug, ValueEnum, PartialEq, Eq)]
pub enum ImplicitArg {
    /// An axis-aligned cube (12 sharp edges).
    Cube,
    /// A cylinder (two sharp circular rims, a smooth side).
    Cylinder,
    /// A ball (no sharp feature).
    Ball,
}

/// Arguments of `stokes features`.
#[derive(Args, Debug)]
pub struct FeaturesArgs {
    /// A voxel volume: a DGtal .vol file or a directory of PNG/PGM slices.
    #[arg(long, value_name = "FILE|DIR", conflicts_with = "implicit")]
    pub volume: Option<PathBuf>,
    /// For --volume: voxels with a value above this (0–255) are set.
    #[arg(long, default_value_t = 0)]
    pub threshold: u8,
    /// A built-in shape voxelised in a --size³ volume (default: the cube).
    #[arg(long, value_enum, value_name = "NAME")]
    pub implicit: Option<ImplicitArg>,
    /// The side of the built-in volume, in voxels (16 to 512).
    #[arg(long, default_value_t = 32, value_name = "N")]
    pub size: usize,
    /// The ball radius of the integral-invariant normal estimator, in voxels.
    #[arg(
        long,
        default_value_t = 3.0,
        value_name = "R",
        allow_negative_numbers = true
    )]
    pub radius: f64,
    /// Fidelity weight α.
    #[arg(
        long,
        default_value_t = 0.05,
        value_name = "A",
        allow_negative_numbers = true
    )]
    pub alpha: f64,
    /// Discontinuity cost λ.
    #[arg(
        long,
        default_value_t = 0.08,
        value_name = "L",
        allow_negative_numbers = true
    )]
    pub lambda: f64,
    /// The ε schedule, in voxels.
    #[arg(long, value_delimiter = ',', value_parser = crate::denoise::number, default_values_t = [4.0, 2.0, 1.0], value_name = "E,E,...", allow_negative_numbers = true)]
    pub eps: Vec<f64>,
    /// Where to write the surface as PLY: faces (surfels) coloured by v (viridis, dark on
    /// features), face properties nx, ny, nz (regularised normal) and v, vertex property v.
    /// `-` writes it to standard output.
    #[arg(long, value_name = "FILE", default_value = "features.ply")]
    pub out: PathBuf,
    /// Also write the surface coloured by the regularised normals ((n + 1)/2 as RGB).
    #[arg(long, value_name = "FILE")]
    pub normals: Option<PathBuf>,
    /// Also draw the surface coloured by v as a PNG.
    #[arg(long, value_name = "FILE")]
    pub png: Option<PathBuf>,
    /// Print one JSON object on stdout (no progress bar).
    #[arg(long)]
    pub json: bool,
}

/// Runs the command.
pub fn run(a: &FeaturesArgs) -> crate::CliResult<()> {
    let mesh_out = crate::stdio::MeshOut::ply("--out", &a.out, a.json)?;
    if let Some(p) = &a.normals {
        check_ext(p, "ply")?;
    }
    if let Some(p) = &a.png {
        check_ext(p, "png")?;
    }
    let (vol, name): (BinaryVolume, String) = match &a.volume {
        Some(p) => {
            let g = if p.is_dir() {
                stokes_complex::raster::read_png_slices(p)?
            } else {
                io::vol::read_volume(p)?
            };
            (g.threshold(a.threshold), p.display().to_string())
        }
        None => {
            let n = a.size;
            if !(16..=512).contains(&n) {
                return Err(format!("--size must be 16 to 512, got {n}").into());
            }
            let shape = a.implicit.unwrap_or(ImplicitArg::Cube);
            let m = n / 8;
            let v = match shape {
                ImplicitArg::Cube => digital::voxel_cube(n, m)?,
                ImplicitArg::Cylinder => digital::voxel_cylinder(n, n as f64 / 2.0 - m as f64, m)?,
                ImplicitArg::Ball => stokes_complex::generators::voxel_ball(n, 0.75)?,
            };
            (v, format!("built-in {shape:?} ({n}³)").to_lowercase())
        }
    };
    let options = FeatureOptions {
        radius: a.radius,
        alpha: a.alpha,
        lambda: a.lambda,
        epsilons: a.eps.clone(),
        ..FeatureOptions::default()
    };
    let pb = crate::progress::bar((options.epsilons.len() * options.max_iter) as u64, a.json);
    let max_iter = options.max_iter as u64;
    let t = std::time::Instant::now();
    let f = digital::features(&vol, &options, |e| match e {
        Event::Alternation { record, .. } => {
            pb.set_position(record.epsilon_index as u64 * max_iter + record.iteration as u64);
            pb.set_message(format!(
                "ε={} Δv={:.1e}",
                record.epsilon,
                record.max_dv.unwrap_or(0.0)
            ));
        }
        Event::Stage(_) => {
            let p = pb.position();
            pb.set_position(p.div_ceil(max_iter) * max_iter);
        }
        Event::LambdaDone { .. } => {}
    });
    pb.finish_and_clear();
    let f = f?;
    let seconds = t.elapsed().as_secs_f64();

    let base = MeshData::from_surface(f.surface.mesh());
    let mut m = base.clone();
    m.face_colors = Some(
        f.surfel_v
            .iter()
            .map(|&v| bytes(stokes_viz::viridis(v)))
            .collect(),
    );
    m.face_attributes = vec![
        Attribute::new("nx", f.normals.iter().map(|n| n[0]).collect()),
        Attribute::new("ny", f.normals.iter().map(|n| n[1]).collect()),
        Attribute::new("nz", f.normals.iter().map(|n| n[2]).collect()),
        Attribute::new("v", f.surfel_v.clone()),
    ];
    m.vertex_attributes = vec![Attribute::new("v", f.v.clone())];
    let mut written = Vec::new();
    mesh_out.write(&m)?;
    written.push(mesh_out.name());
    if let Some(p) = &a.normals {
        let mut n = base.clone();
        n.face_colors = Some(
            f.normals
                .iter()
                .map(|n| bytes([(n[0] + 1.0) / 2.0, (n[1] + 1.0) / 2.0, (n[2] + 1.0) / 2.0]))
                .collect(),
        );
        io::write_mesh(p, &n)?;
        written.push(p.display().to_string());
    }
    if let Some(p) = &a.png {
        crate::mesh_denoise::draw(p, &base, &f.surfel_v)?;
        written.push(p.display().to_string());
    }
    let low = f.surfel_v.iter().filter(|&&v| v < 0.5).count();
    if a.json {
        println!(
            "{}",
            json!({
                "input": name,
                "voxels": vol.count(),
                "surfels": f.surfel_v.len(),
                "pointels": f.v.len(),
                "radius": a.radius,
                "alpha": a.alpha,
                "lambda": a.lambda,
                "eps": a.eps,
                "iterations": f.iterations,
                "converged": f.stages.iter().all(|s| s.converged),
                "stages": f.stages.iter().map(|s| json!({
                    "epsilon": s.epsilon,
                    "iterations": s.iterations,
                    "converged": s.converged,
                    "max_dv": s.max_dv,
                })).collect::<Vec<_>>(),
                "zero_normals": f.zero_normals.len(),
                "feature_surfels": low,
                "seconds": seconds,
                "out": mesh_out.name(),
                "written": written,
            })
        );
        return Ok(());
    }
    crate::say!(
        "input: {name} ({} voxels, {} surfels)",
        vol.count(),
        f.surfel_v.len()
    );
    crate::say!(
        "normals: integral invariants, r = {} voxels; AT u2v0: alpha {}, lambda {}, eps {:?}",
        a.radius,
        a.alpha,
        a.lambda,
        a.eps
    );
    crate::say!(
        "alternations: {} in {seconds:.2} s; {low} surfels on features (v < 0.5)",
        f.iterations
    );
    let capped: Vec<String> = f
        .stages
        .iter()
        .filter(|s| !s.converged)
        .map(|s| format!("ε = {} (Δv = {:.1e})", s.epsilon, s.max_dv))
        .collect();
    if !capped.is_empty() {
        crate::say!(
            "not converged: the alternation stopped at its cap of {} at {}",
            options.max_iter,
            capped.join(", ")
        );
    }
    if !f.zero_normals.is_empty() {
        crate::say!(
            "{} surfels with a zero regularised normal kept their estimated normal (first: {})",
            f.zero_normals.len(),
            f.zero_normals[0]
        );
    }
    for p in &written {
        crate::note!("wrote {p}");
    }
    Ok(())
}
