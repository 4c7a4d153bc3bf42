//! `stokes mesh-denoise`: Ambrosio–Tortorelli denoising of a triangle mesh (Bonneel, Coeurjolly,
//! Gueth, Lachaud 2018's loop: normals → AT → positions), and the mesh helpers shared with
//! `mesh-inpaint` and `segment --mesh`.

use crate::stdio::{MeshFormatArg, MeshOut};
use clap::{Args, ValueEnum};
use indicatif::ProgressBar;
use serde_json::{Value, json};
use std::path::{Path, PathBuf};
use stokes_complex::io::{self, Attribute, MeshData};
use stokes_complex::{Embedded, SurfaceMesh};
use stokes_phasefield::Event;
use stokes_phasefield::mesh::{self, MeshDual, MeshEvent, MeshOptions, MeshRestoration};

/// The dual structure of the AT steps.
#[derive(Clone, Copy, Debug, ValueEnum, PartialEq, Eq)]
pub enum DualArg {
    /// Barycentric dual: positive Hodge stars on every mesh (the default).
    Barycentric,
    /// Circumcentric dual (Bonneel, Coeurjolly, Gueth, Lachaud 2018): refused on meshes with a
    /// non-positive ⋆₁.
    Circumcentric,
    /// Intrinsic Delaunay dual: the intrinsic Delaunay ⋆₀ and its positive ⋆₁ rule on the
    /// input's edges (positive on every mesh; see stokes-dec's `intrinsic_dual`).
    IntrinsicDelaunay,
}

impl DualArg {
    /// The library's dual.
    pub fn mesh_dual(self) -> MeshDual {
        match self {
            DualArg::Barycentric => MeshDual::Barycentric,
            DualArg::Circumcentric => MeshDual::Circumcentric,
            DualArg::IntrinsicDelaunay => MeshDual::IntrinsicDelaunay,
        }
    }
}

/// The AT options on meshes, lengths in units of the mean edge length.
#[derive(Args, Debug, Clone)]
pub struct MeshAtArgs {
    /// Fidelity weight α of the normals.
    #[arg(
        long,
        default_value_t = 0.02,
        value_name = "A",
        allow_negative_numbers = true
    )]
    pub alpha: f64,
    /// Discontinuity cost λ (larger: fewer sharp edges).
    #[arg(
        long,
        default_value_t = 0.05,
        value_name = "L",
        allow_negative_numbers = true
    )]
    pub lambda: f64,
    /// The ε schedule of the first round, in mean edge lengths.
    #[arg(long, value_delimiter = ',', value_parser = crate::denoise::number, default_values_t = [2.0, 1.0, 0.5, 0.25], value_name = "E,E,...", allow_negative_numbers = true)]
    pub eps: Vec<f64>,
    /// At most this many rounds (normals → AT → positions).
    #[arg(long, default_value_t = 8, value_name = "N")]
    pub iterations: usize,
    /// Vertex-update steps per round.
    #[arg(long, default_value_t = 20, value_name = "N")]
    pub vertex_iterations: usize,
    /// Stop when no vertex moved more than this (mean edge lengths) in a round.
    #[arg(
        long,
        default_value_t = 0.01,
        value_name = "T",
        allow_negative_numbers = true
    )]
    pub tol: f64,
    /// The dual structure (Hodge stars).
    #[arg(long, value_enum, default_value_t = DualArg::Barycentric)]
    pub dual: DualArg,
}

impl MeshAtArgs {
    /// The library options.
    pub fn options(&self) -> MeshOptions {
        MeshOptions {
            alpha: self.alpha,
            lambda: self.lambda,
            epsilons: self.eps.clone(),
            outer_iterations: self.iterations,
            vertex_iterations: self.vertex_iterations,
            tol: self.tol,
            dual: self.dual.mesh_dual(),
            ..MeshOptions::default()
        }
    }

    /// The options as JSON fields.
    pub fn json(&self) -> Value {
        json!({
            "alpha": self.alpha,
            "lambda": self.lambda,
            "eps": self.eps,
            "max_rounds": self.iterations,
            "vertex_iterations": self.vertex_iterations,
            "tol": self.tol,
            "dual": self.dual.mesh_dual().name(),
        })
    }
}

/// Arguments of `stokes mesh-denoise`.
#[derive(Args, Debug)]
pub struct MeshDenoiseArgs {
    /// The noisy triangle mesh (.obj, .ply, .off, .mesh; `-` reads standard input). Without
    /// it, the built-in `noisy-cube`.
    #[arg(long, value_name = "FILE")]
    pub mesh: Option<PathBuf>,
    /// The format of --mesh; without it, the extension, or for `-` the content.
    #[arg(long, value_enum, value_name = "FORMAT", requires = "mesh")]
    pub format: Option<MeshFormatArg>,
    #[command(flatten)]
    pub at: MeshAtArgs,
    /// Where to write the denoised mesh (same vertices in the same order, same faces); `-`
    /// writes standard output, in --out-format.
    #[arg(long, value_name = "FILE", default_value = "denoised.obj")]
    pub out: PathBuf,
    /// The format of --out, whatever its name (needed with `--out -`).
    #[arg(long, value_enum, value_name = "FORMAT")]
    pub out_format: Option<MeshFormatArg>,
    /// Also write a PLY with v per vertex and per face (colours: viridis, dark on sharp
    /// edges; properties `v`).
    #[arg(long, value_name = "FILE")]
    pub edges: Option<PathBuf>,
    /// Also draw the result (faces coloured by v) as a PNG.
    #[arg(long, value_name = "FILE")]
    pub png: Option<PathBuf>,
    /// Print one JSON object on stdout (no progress bar).
    #[arg(long)]
    pub json: bool,
}

/// A loaded triangle mesh.
pub(crate) struct LoadedMesh {
    pub data: MeshData,
    pub surface: Embedded<SurfaceMesh>,
    pub name: String,
}

/// Reads `path` (`-`: standard input) in `format` or builds the built-in `builtin`.
pub(crate) fn load_mesh(
    path: Option<&Path>,
    format: Option<MeshFormatArg>,
    builtin: &str,
) -> crate::CliResult<LoadedMesh> {
    let (data, name) = match path {
        Some(p) => crate::stdio::read_mesh(p, format)?,
        None => (
            crate::builtin::mesh(builtin)?,
            format!("built-in {builtin}"),
        ),
    };
    if !data.tets.is_empty() && data.faces.is_empty() {
        return Err(format!("{name}: a tetrahedral mesh; a triangle surface is needed").into());
    }
    let surface = data.to_surface()?;
    Ok(LoadedMesh {
        data,
        surface,
        name,
    })
}

/// Checks that an output path has a mesh extension and an existing directory.
pub(crate) fn check_mesh_output(path: &Path) -> crate::CliResult<()> {
    io::MeshFormat::from_path(path)?;
    check_dir(path)
}

/// Checks that the directory of `path` exists.
pub(crate) fn check_dir(path: &Path) -> crate::CliResult<()> {
    match path.parent().filter(|d| !d.as_os_str().is_empty()) {
        Some(dir) if !dir.is_dir() => {
            Err(format!("{}: no directory {}", path.display(), dir.display()).into())
        }
        _ => Ok(()),
    }
}

/// Checks that `path` ends in `.ext`.
pub(crate) fn check_ext(path: &Path, ext: &str) -> crate::CliResult<()> {
    let e = path
        .extension()
        .and_then(|e| e.to_str())
        .unwrap_or_default()
        .to_ascii_lowercase();
    if e != ext {
        return Err(format!("{}: expected a .{ext} file", path.display()).into());
    }
    check_dir(path)
}

/// A colour in [0, 1]³ as bytes.
pub(crate) use stokes_viz::to_bytes as bytes;

/// The progress bar over rounds, on stderr; hidden with `--json` or off a terminal.
pub(crate) fn progress(rounds: usize, hidden: bool) -> ProgressBar {
    crate::progress::bar(rounds as u64, hidden)
}

/// The observer that drives the progress bar.
pub(crate) fn observer(pb: &ProgressBar) -> impl FnMut(MeshEvent<'_>) + '_ {
    move |e| match e {
        MeshEvent::At {
            event: Event::Alternation { record, .. },
            ..
        } => pb.set_message(format!(
            "AT ε={} Δv={:.1e}",
            record.epsilon,
            record.max_dv.unwrap_or(0.0)
        )),
        MeshEvent::Round(r) => {
            pb.set_position(r.round as u64);
            pb.set_message(format!("moved {:.3} h", r.max_move));
        }
        _ => {}
    }
}

/// The input mesh with new positions (everything else kept).
pub(crate) fn with_positions(data: &MeshData, positions: &[[f64; 3]]) -> MeshData {
    let mut out = data.clone();
    out.positions = positions.to_vec();
    out
}

/// The mesh with v as colours and `v` properties, per vertex and per face.
pub(crate) fn v_mesh(data: &MeshData, r: &MeshRestoration) -> MeshData {
    let mut m = MeshData::new(r.positions.clone(), data.faces.clone());
    m.vertex_colors = Some(r.v.iter().map(|&v| bytes(stokes_viz::viridis(v))).collect());
    m.face_colors = Some(
        r.face_v
            .iter()
            .map(|&v| bytes(stokes_viz::viridis(v)))
            .collect(),
    );
    m.vertex_attributes = vec![Attribute::new("v", r.v.clone())];
    m.face_attributes = vec![Attribute::new("v", r.face_v.clone())];
    m
}

/// Draws `mesh` with the faces coloured by `face_v` (viridis) into `path`.
pub(crate) fn draw(path: &Path, mesh: &MeshData, face_v: &[f64]) -> crate::CliResult<()> {
    let colours: Vec<[f64; 3]> = face_v.iter().map(|&v| stokes_viz::viridis(v)).collect();
    let img = stokes_viz::render(mesh, Some(&colours), &stokes_viz::Style::default())?;
    stokes_complex::raster::write_image(path, &img, 8)?;
    Ok(())
}

/// The mean angle (degrees) between the face normals of two position sets.
pub(crate) fn normal_change(
    surface: &Embedded<SurfaceMesh>,
    a: &[[f64; 3]],
    b: &[[f64; 3]],
) -> crate::CliResult<f64> {
    let tris = mesh::triangles(surface.complex())?;
    let (na, _) = mesh::face_normals(&tris, a)?;
    let (nb, _) = mesh::face_normals(&tris, b)?;
    Ok(mesh::mean_angle_deg(&na, &nb))
}

/// The rounds as JSON.
pub(crate) fn rounds_json(r: &MeshRestoration) -> Value {
    json!(
        r.rounds
            .iter()
            .map(|x| json!({
                "round": x.round,
                "alternations": x.alternations,
                "at_converged": x.at_converged,
                "zero_normals": x.zero_normals,
                "max_move": (x.max_move * 1e6).round() / 1e6,
            }))
            .collect::<Vec<_>>()
    )
}

/// Adds to the JSON object `o` whether the restoration's loops converged — `converged`
/// (the rounds stopped because no vertex moved more than the tolerance) and `at_converged`
/// (every AT stage of every round met its tolerance) — and `zero_normals`, the number of
/// faces whose regularised normal was zero in the last round.
pub(crate) fn add_convergence(o: &mut Value, r: &MeshRestoration) {
    if let Some(m) = o.as_object_mut() {
        m.insert("converged".into(), json!(r.converged));
        m.insert(
            "at_converged".into(),
            json!(r.rounds.iter().all(|x| x.at_converged)),
        );
        m.insert("zero_normals".into(), json!(r.zero_normals.len()));
    }
}

/// The lines a mesh command prints about a loop that stopped at its cap or faces without
/// a regularised normal (none when everything converged).
pub(crate) fn print_convergence(r: &MeshRestoration, max_rounds: usize) {
    if !r.converged {
        crate::say!(
            "not converged: stopped at the cap of {max_rounds} rounds (last vertex move {:.2e} mean edge lengths)",
            r.rounds.last().map_or(f64::NAN, |x| x.max_move)
        );
    }
    let capped: Vec<String> = r
        .rounds
        .iter()
        .filter(|x| !x.at_converged)
        .map(|x| x.round.to_string())
        .collect();
    if !capped.is_empty() {
        crate::say!(
            "AT alternation stopped at its cap in rounds {}",
            capped.join(", ")
        );
    }
    if !r.zero_normals.is_empty() {
        crate::say!(
            "{} faces with a zero regularised normal kept their face normal (first: {})",
            r.zero_normals.len(),
            r.zero_normals[0]
        );
    }
}

/// Checks the optional `--edges` (PLY) and `--png` outputs of the mesh commands before any
/// work is done.
pub(crate) fn check_v_outputs(edges: Option<&Path>, png: Option<&Path>) -> crate::CliResult<()> {
    if let Some(p) = edges {
        check_ext(p, "ply")?;
    }
    if let Some(p) = png {
        check_ext(p, "png")?;
    }
    Ok(())
}

/// Writes the optional `--edges` PLY (v per vertex and per face, [`v_mesh`]) and `--png`
/// drawing ([`draw`] of `out`, the restored mesh) of restoration `r` of `data`, in that
/// order, appending each path written to `written`.
pub(crate) fn write_v_outputs(
    edges: Option<&Path>,
    png: Option<&Path>,
    data: &MeshData,
    out: &MeshData,
    r: &MeshRestoration,
    written: &mut Vec<String>,
) -> crate::CliResult<()> {
    if let Some(p) = edges {
        io::write_mesh(p, &v_mesh(data, r))?;
        written.push(p.display().to_string());
    }
    if let Some(p) = png {
        draw(p, out, &r.face_v)?;
        written.push(p.display().to_string());
    }
    Ok(())
}

/// Prints the JSON object `o` with the AT parameters of `at` merged in, on one line.
pub(crate) fn print_with_at(mut o: Value, at: &MeshAtArgs) {
    if let (Some(o), Value::Object(p)) = (o.as_object_mut(), at.json()) {
        o.extend(p);
    }
    println!("{o}");
}

/// Runs the command.
pub fn run(a: &MeshDenoiseArgs) -> crate::CliResult<()> {
    let mesh_out = MeshOut::new("--out", &a.out, a.out_format, a.json)?;
    check_v_outputs(a.edges.as_deref(), a.png.as_deref())?;
    let input = load_mesh(a.mesh.as_deref(), a.format, "noisy-cube")?;
    let options = a.at.options();
    let pb = progress(options.outer_iterations, a.json);
    let t = std::time::Instant::now();
    let r = mesh::denoise_mesh(&input.surface, &options, observer(&pb));
    pb.finish_and_clear();
    let r = r?;
    let seconds = t.elapsed().as_secs_f64();
    let out = with_positions(&input.data, &r.positions);
    let mut written = Vec::new();
    mesh_out.write(&out)?;
    written.push(mesh_out.name());
    write_v_outputs(
        a.edges.as_deref(),
        a.png.as_deref(),
        &input.data,
        &out,
        &r,
        &mut written,
    )?;
    let change = normal_change(&input.surface, input.surface.positions(), &r.positions)?;
    let sharp = r.face_v.iter().filter(|&&v| v < 0.5).count();
    if a.json {
        let mut o = json!({
            "input": input.name,
            "vertices": input.data.positions.len(),
            "faces": input.data.faces.len(),
            "mean_edge_length": r.mean_edge_length,
            "iterations": r.iterations,
            "rounds": rounds_json(&r),
            "mean_normal_change_deg": (change * 1e4).round() / 1e4,
            "faces_on_sharp_edges": sharp,
            "seconds": seconds,
            "out": mesh_out.name(),
            "written": written,
        });
        add_convergence(&mut o, &r);
        print_with_at(o, &a.at);
        return Ok(());
    }
    crate::say!(
        "input: {} ({} vertices, {} faces, mean edge length {:.4})",
        input.name,
        input.data.positions.len(),
        input.data.faces.len(),
        r.mean_edge_length
    );
    crate::say!(
        "AT u2v0 on normals: alpha {}, lambda {}, eps {:?} (mean edge lengths)",
        a.at.alpha,
        a.at.lambda,
        a.at.eps
    );
    crate::say!(
        "rounds: {} in {seconds:.2} s; mean face-normal change {change:.2}°; {sharp} faces on sharp edges (v < 0.5)",
        r.iterations
    );
    print_convergence(&r, options.outer_iterations);
    for p in &written {
        crate::note!("wrote {p}");
    }
    Ok(())
}
