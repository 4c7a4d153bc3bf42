//! `stokes ricci`: discrete Ricci flow to prescribed cone curvature and the flat layout.

use clap::{Args, ValueEnum};
use serde_json::json;
use std::f64::consts::PI;
use std::path::PathBuf;
use std::time::Instant;
use stokes_complex::{CellComplex, EdgeLengths, Embedded, SurfaceMesh};
use stokes_fields::FieldsError;
use stokes_fields::ricci::{
    BoundaryCondition, Cone, RicciOptions, Scheme, ricci_flow, target_curvature,
};

/// The conformal scheme.
#[derive(Clone, Copy, Debug, ValueEnum, PartialEq, Eq)]
pub enum SchemeArg {
    /// Vertex scaling (discrete Yamabe) with Ptolemy flips: robust, the default.
    Yamabe,
    /// Tangential circle packing (no flips).
    Tangential,
    /// Inversive-distance circle packing (no flips).
    Inversive,
}

/// What happens on the boundary.
#[derive(Clone, Copy, Debug, ValueEnum, PartialEq, Eq)]
pub enum BoundaryArg {
    /// Boundary lengths fixed (u = 0 on the boundary); cones only inside.
    Fixed,
    /// Boundary vertices free; cones on the boundary are geodesic curvatures π − angle, and
    /// the targets must satisfy Gauss–Bonnet.
    Geodesic,
}

/// Arguments of `stokes ricci`.
#[derive(Args, Debug)]
pub struct RicciArgs {
    /// A triangle mesh (.obj, .ply, .off, .mesh). Without it: a built-in cube projected to
    /// the sphere (12 × 12 squares per side) with cones of one quarter turn at its 8 corners.
    /// `-` reads standard input.
    #[arg(long, value_name = "FILE")]
    mesh: Option<PathBuf>,
    /// The format of --mesh; without it, the extension, or for `-` the content.
    #[arg(long, value_enum, value_name = "FORMAT", requires = "mesh")]
    format: Option<crate::stdio::MeshFormatArg>,
    /// Cones as VERTEX:λ pairs, λ in quarter turns (target curvature K̄ = λπ/2, λ ≤ 3),
    /// vertex ids 0-based in file order, e.g. "0:1,17:-1".
    #[arg(long, alias = "singularities", value_name = "VERTEX:λ,...")]
    cones: Option<String>,
    /// Cones as VERTEX:radians pairs: target angle defects K̄ in radians.
    #[arg(long, value_name = "VERTEX:RADIANS,...")]
    angles: Option<String>,
    /// The conformal scheme.
    #[arg(long, value_enum, default_value = "yamabe")]
    scheme: SchemeArg,
    /// The boundary condition (surfaces with boundary).
    #[arg(long, value_enum, default_value = "fixed")]
    boundary: BoundaryArg,
    /// Stop when max |K − K̄| is below this (radians).
    #[arg(long, default_value_t = 1e-10)]
    tolerance: f64,
    /// At most this many Newton steps.
    #[arg(long, default_value_t = 50)]
    max_iterations: usize,
    /// Do not flip edges (plain vertex scaling on the input triangulation).
    #[arg(long)]
    no_flips: bool,
    /// The flat layout: OBJ with the input positions as `v`, the layout of the surface cut
    /// open as `vt`, faces `f v/vt` of the (possibly flipped) intrinsic triangulation. `-`
    /// writes it to standard output.
    #[arg(long, value_name = "FILE.obj")]
    out: PathBuf,
    /// Draw the layout (faces coloured by the conformal factor) to this PNG.
    #[arg(long, value_name = "FILE.png")]
    png: Option<PathBuf>,
    /// Print one JSON object on stdout instead of text.
    #[arg(long)]
    json: bool,
}

/// Parses "V:x,V:x" with `scale` applied to x
/// ([`stokes_complex::io::numbers::vertex_reals`]).
fn parse_cones(s: &str, scale: f64, what: &'static str) -> crate::CliResult<Vec<Cone>> {
    Ok(stokes_complex::io::numbers::vertex_reals(s, what, scale)?
        .into_iter()
        .map(|(vertex, value)| Cone::radians(vertex, value))
        .collect())
}

/// Runs the command.
pub fn run(a: &RicciArgs) -> crate::CliResult<()> {
    let to_stdout = crate::stdio::is_dash(&a.out);
    if to_stdout {
        crate::stdio::claim("--out", a.json)?;
    }
    let (surface, name, default_cones): (Embedded<SurfaceMesh>, String, Vec<Cone>) = match &a.mesh {
        Some(p) => {
            let (m, name) = crate::stdio::read_mesh(p, a.format)?;
            (m.to_surface()?, name, Vec::new())
        }
        None => {
            let (s, corners) = stokes_complex::generators::cube_sphere(12)?;
            let cones = corners.iter().map(|&v| Cone::quarter_turns(v, 1)).collect();
            (s, "built-in cube sphere".to_string(), cones)
        }
    };
    let mut cones = Vec::new();
    if let Some(c) = &a.cones {
        cones.extend(parse_cones(c, PI / 2.0, "cones")?);
    }
    if let Some(c) = &a.angles {
        cones.extend(parse_cones(c, 1.0, "angles")?);
    }
    if a.cones.is_none() && a.angles.is_none() {
        cones = default_cones;
    }
    let mesh = surface.complex();
    let closed = (0..mesh.num_edges()).all(|e| !mesh.is_boundary_edge(e));
    if cones.is_empty() && (closed || a.boundary == BoundaryArg::Geodesic) {
        let chi = mesh.euler_characteristic() - mesh.unreferenced_vertices().len() as i64;
        if chi != 0 {
            return Err(format!(
                "without --cones the target is zero curvature, which only a surface with χ = 0 admits; {name} has χ = {chi}: give --cones (quarter turns summing to 4χ = {})",
                4 * chi
            )
            .into());
        }
    }
    let lengths = EdgeLengths::from_embedding(&surface)?;
    let options = RicciOptions {
        scheme: match a.scheme {
            SchemeArg::Yamabe => Scheme::Yamabe,
            SchemeArg::Tangential => Scheme::Tangential,
            SchemeArg::Inversive => Scheme::Inversive,
        },
        boundary: match a.boundary {
            BoundaryArg::Fixed => BoundaryCondition::FixedLengths,
            BoundaryArg::Geodesic => BoundaryCondition::GeodesicCurvature,
        },
        tolerance: a.tolerance,
        max_iterations: a.max_iterations,
        flips: !a.no_flips,
        ..Default::default()
    };
    // validate first, so that a bad target is one line on stderr
    target_curvature(mesh, &cones, options.boundary)?;
    crate::note!(
        "input: {name} ({} vertices, {} faces), {} cones, scheme {:?}",
        mesh.num_vertices(),
        mesh.num_faces(),
        cones.len(),
        options.scheme
    );
    let start = Instant::now();
    let result = ricci_flow(mesh, &lengths, &cones, &options, |e| {
        crate::note!(
            "iteration {:>2}: max |K − K̄| = {:.3e}, energy {:.12e}, step {}, flips {}",
            e.iteration,
            e.max_curvature_error,
            e.energy,
            e.step,
            e.flips
        );
    });
    let seconds = start.elapsed().as_secs_f64();
    let flat = match result {
        Ok(f) => f,
        Err(FieldsError::RicciNoConvergence {
            iterations,
            max_error,
            tolerance,
            limiting_face,
        }) => {
            // with --json, these fields join the error object: one object on stdout
            let report = json!({
                "input": name,
                "converged": false,
                "iterations": iterations,
                "max_curvature_error": max_error,
                "tolerance": tolerance,
                "limiting_face": limiting_face,
                "flips": null,
                "seconds": seconds,
            });
            return Err(crate::exit::Reported {
                report: report.as_object().cloned().unwrap_or_default(),
                error: Box::new(FieldsError::RicciNoConvergence {
                    iterations,
                    max_error,
                    tolerance,
                    limiting_face,
                }),
            }
            .into());
        }
        Err(e) => return Err(e.into()),
    };
    let layout = flat.layout()?;
    if to_stdout {
        let mut bytes = Vec::new();
        layout.write_obj_to(&mut bytes, Some(surface.positions()))?;
        crate::stdio::write_to(&a.out, |w| {
            w.write_all(&bytes)
                .map_err(|source| stokes_complex::io::IoError::Io {
                    path: PathBuf::new(),
                    source,
                })
        })?;
    } else {
        layout.write_obj(&a.out, Some(surface.positions()))?;
        crate::note!("wrote {}", a.out.display());
    }
    let out_name = if to_stdout {
        crate::stdio::STDOUT_NAME.to_string()
    } else {
        a.out.display().to_string()
    };
    if let Some(png) = &a.png {
        // the layout as a flat mesh, one vertex per corner, faces coloured by mean u
        let positions: Vec<[f64; 3]> = layout.uv().iter().map(|q| [q[0], q[1], 0.0]).collect();
        let faces: Vec<[u32; 3]> = (0..layout.faces().len() as u32)
            .map(|f| [3 * f, 3 * f + 1, 3 * f + 2])
            .collect();
        let data = stokes_complex::io::MeshData::new(
            positions,
            stokes_complex::FaceList::from_triangles(&faces),
        );
        let u = flat.conformal_factors();
        let fu: Vec<f64> = layout
            .faces()
            .iter()
            .map(|f| f.iter().map(|&v| u[v as usize]).sum::<f64>() / 3.0)
            .collect();
        let (lo, hi) = fu
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), &x| {
                (l.min(x), h.max(x))
            });
        let span = (hi - lo).max(1e-12);
        let colors: Vec<[f64; 3]> = fu
            .iter()
            .map(|&x| stokes_viz::viridis((x - lo) / span))
            .collect();
        let img = stokes_viz::render(&data, Some(&colors), &stokes_viz::Style::default())?;
        stokes_complex::raster::write_image(png, &img, 8)?;
        crate::note!("wrote {}", png.display());
    }
    if a.json {
        println!(
            "{}",
            json!({
                "input": name,
                "converged": true,
                "iterations": flat.iterations(),
                "max_curvature_error": flat.max_curvature_error(),
                "energy": flat.energy(),
                "flips": flat.flips().len(),
                "cones": cones.len(),
                "vertices": mesh.num_vertices(),
                "faces": mesh.num_faces(),
                "seconds": seconds,
                "out": out_name,
            })
        );
    } else {
        crate::say!(
            "converged in {} Newton steps ({:.3} s): max |K − K̄| = {:.3e}, {} flips",
            flat.iterations(),
            seconds,
            flat.max_curvature_error(),
            flat.flips().len()
        );
    }
    Ok(())
}
