//! `stokes mesh-inpaint`: normals and positions restored over a face mask with the
//! Ambrosio–Tortorelli model (α = 0 on the masked faces), against plain hole filling.

use crate::mesh_denoise::{
    MeshAtArgs, add_convergence, check_mesh_output, check_v_outputs, load_mesh, observer,
    print_convergence, print_with_at, progress, rounds_json, with_positions, write_v_outputs,
};
use crate::stdio::{MeshFormatArg, MeshOut};
use clap::Args;
use serde_json::json;
use std::path::{Path, PathBuf};
use stokes_complex::io;
use stokes_complex::io::numbers::ListError;
use stokes_phasefield::mesh;
use stokes_phasefield::surfaces::angle_deg;

/// Arguments of `stokes mesh-inpaint`.
#[derive(Args, Debug)]
pub struct MeshInpaintArgs {
    /// The triangle mesh (.obj, .ply, .off, .mesh; `-` reads standard input). Without it
    /// (and without --mask), the built-in cube with a patch across one of its edges unknown
    /// and scrambled.
    #[arg(long, value_name = "FILE")]
    pub mesh: Option<PathBuf>,
    /// The format of --mesh; without it, the extension, or for `-` the content.
    #[arg(long, value_enum, value_name = "FORMAT", requires = "mesh")]
    pub format: Option<MeshFormatArg>,
    /// The unknown faces: a text file with one 0-based face id per line (blank lines and
    /// lines starting with # are skipped).
    #[arg(long, value_name = "FILE")]
    pub mask: Option<PathBuf>,
    #[command(flatten)]
    pub at: MeshAtArgs,
    /// Where to write the inpainted mesh (same vertices in the same order, same faces); `-`
    /// writes standard output, in --out-format.
    #[arg(long, value_name = "FILE", default_value = "inpainted.obj")]
    pub out: PathBuf,
    /// The format of --out, whatever its name (needed with `--out -`).
    #[arg(long, value_enum, value_name = "FORMAT")]
    pub out_format: Option<MeshFormatArg>,
    /// Also write the plain hole filling (the membrane) for comparison.
    #[arg(long, value_name = "FILE")]
    pub plain: Option<PathBuf>,
    /// Also write a PLY with v per vertex and per face.
    #[arg(long, value_name = "FILE")]
    pub edges: Option<PathBuf>,
    /// Also draw the result (faces coloured by v) as a PNG.
    #[arg(long, value_name = "FILE")]
    pub png: Option<PathBuf>,
    /// Print one JSON object on stdout (no progress bar).
    #[arg(long)]
    pub json: bool,
}

/// Reads a face mask: one 0-based face id per line; errors name the line and the id
/// ([`stokes_complex::io::numbers::read_face_ids`]).
pub(crate) fn read_mask(path: &Path, faces: usize) -> crate::CliResult<Vec<usize>> {
    let bytes = crate::stdio::read_text(path)?.into_bytes();
    stokes_complex::io::numbers::read_face_ids(&bytes, faces).map_err(|e| match e {
        // "PATH line N: ..." for the errors of a line
        e @ (ListError::NotAFaceId { .. } | ListError::FaceOutOfRange { .. }) => {
            format!("{} {e}", path.display()).into()
        }
        e => format!("{}: {e}", path.display()).into(),
    })
}

/// The built-in problem: the 12-per-side cube, the faces within 0.22 of the midpoint of its
/// edge x = z = 1 unknown, their inner vertices scrambled; with the true normals.
fn builtin_problem()
-> crate::CliResult<(crate::mesh_denoise::LoadedMesh, Vec<usize>, Vec<[f64; 3]>)> {
    let clean = mesh::cube_mesh(12)?;
    let tris = mesh::triangles(clean.complex())?;
    let (truth, _) = mesh::face_normals(&tris, clean.positions())?;
    let p = clean.positions();
    let mask: Vec<usize> = (0..tris.len())
        .filter(|&f| {
            let c: [f64; 3] =
                std::array::from_fn(|k| tris[f].iter().map(|&i| p[i][k]).sum::<f64>() / 3.0);
            ((c[0] - 1.0).powi(2) + (c[1] - 0.5).powi(2) + (c[2] - 1.0).powi(2)).sqrt() < 0.22
        })
        .collect();
    let known = mesh::known_faces(tris.len(), &mask)?;
    let mut on_known = vec![false; p.len()];
    for (t, &k) in tris.iter().zip(&known) {
        if k {
            t.iter().for_each(|&i| on_known[i] = true);
        }
    }
    let mut rng = stokes_phasefield::synthetic::Rng::new(9);
    let mut q = p.to_vec();
    for (x, &k) in q.iter_mut().zip(&on_known) {
        if !k {
            x.iter_mut().for_each(|c| *c += 0.3 * (rng.uniform() - 0.5));
        }
    }
    let surface = stokes_complex::Embedded::new(clean.complex().clone(), q)?;
    let data = io::MeshData::from_surface(&surface);
    Ok((
        crate::mesh_denoise::LoadedMesh {
            data,
            surface,
            name: "built-in cube with a hole across an edge".into(),
        },
        mask,
        truth,
    ))
}

/// Runs the command.
pub fn run(a: &MeshInpaintArgs) -> crate::CliResult<()> {
    let mesh_out = MeshOut::new("--out", &a.out, a.out_format, a.json)?;
    if let Some(p) = &a.plain {
        check_mesh_output(p)?;
    }
    check_v_outputs(a.edges.as_deref(), a.png.as_deref())?;
    let (input, mask, truth) = match (&a.mesh, &a.mask) {
        (None, None) => {
            let (i, m, t) = builtin_problem()?;
            (i, m, Some(t))
        }
        (None, Some(_)) => return Err("--mask needs --mesh".into()),
        (Some(p), Some(m)) => {
            let i = load_mesh(Some(p), a.format, "")?;
            let mask = read_mask(m, i.data.faces.len())?;
            (i, mask, None)
        }
        (Some(_), None) => return Err("--mesh needs --mask".into()),
    };
    let options = a.at.options();
    let plain = mesh::fill_hole(&input.surface, &mask)?;
    let pb = progress(options.outer_iterations, a.json);
    let t = std::time::Instant::now();
    let r = mesh::inpaint_mesh(&input.surface, &mask, &options, observer(&pb));
    pb.finish_and_clear();
    let r = r?;
    let seconds = t.elapsed().as_secs_f64();
    let out = with_positions(&input.data, &r.positions);
    let mut written = Vec::new();
    mesh_out.write(&out)?;
    written.push(mesh_out.name());
    if let Some(p) = &a.plain {
        io::write_mesh(p, &with_positions(&input.data, &plain))?;
        written.push(p.display().to_string());
    }
    write_v_outputs(
        a.edges.as_deref(),
        a.png.as_deref(),
        &input.data,
        &out,
        &r,
        &mut written,
    )?;
    // against the truth (built-in only): the worst normal error over the hole
    let errors = match &truth {
        Some(truth) => {
            let tris = mesh::triangles(input.surface.complex())?;
            let worst = |pos: &[[f64; 3]]| -> crate::CliResult<f64> {
                let (n, _) = mesh::face_normals(&tris, pos)?;
                Ok(mask
                    .iter()
                    .map(|&f| angle_deg(n[f], truth[f]))
                    .fold(0.0, f64::max))
            };
            Some((worst(&plain)?, worst(&r.positions)?))
        }
        None => None,
    };
    if a.json {
        let mut o = json!({
            "input": input.name,
            "vertices": input.data.positions.len(),
            "faces": input.data.faces.len(),
            "unknown_faces": mask.len(),
            "mean_edge_length": r.mean_edge_length,
            "iterations": r.iterations,
            "rounds": rounds_json(&r),
            "worst_normal_error_deg": errors.map(|(p, q)| json!({"plain": p, "at": q})),
            "seconds": seconds,
            "out": mesh_out.name(),
            "written": written,
        });
        add_convergence(&mut o, &r);
        print_with_at(o, &a.at);
        return Ok(());
    }
    crate::say!(
        "input: {} ({} vertices, {} faces, {} unknown)",
        input.name,
        input.data.positions.len(),
        input.data.faces.len(),
        mask.len()
    );
    crate::say!("rounds: {} in {seconds:.2} s", r.iterations);
    print_convergence(&r, options.outer_iterations);
    if let Some((p, q)) = errors {
        crate::say!("worst normal error over the hole: plain filling {p:.2}°, AT {q:.2}°");
    }
    for p in &written {
        crate::note!("wrote {p}");
    }
    Ok(())
}
