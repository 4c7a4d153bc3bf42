//! `stokes harmonic`: a basis of harmonic 1-forms of a surface, the Hodge decomposition of a
//! given 1-form, and the period matrix.

use crate::input::{Input, InputArgs};
use clap::Args;
use serde_json::{Value, json};
use std::io::Write;
use std::path::{Path, PathBuf};
use std::time::Instant;
use stokes_complex::io::numbers::ListError;
use stokes_complex::io::{Attribute, IoError, MeshData};
use stokes_complex::{CellComplex, Embedded, SurfaceMesh};
use stokes_dec::{Barycentric, Calculus, D1, Dim2, Dim3, Form, Primal};
use stokes_topology::cohomology::CohomologyBasis;
use stokes_topology::harmonic::{
    HarmonicBasis, harmonic_basis_from_cohomology, random_harmonic_basis,
};
use stokes_topology::hodge::HodgeSolver;
use stokes_topology::holomorphic::{holomorphic_basis, riemann_period_matrix};

/// Arguments of `stokes harmonic`.
#[derive(Args, Debug)]
pub struct HarmonicArgs {
    #[command(flatten)]
    input: InputArgs,
    /// Write the basis as a PLY mesh with per-face vectors h0_x h0_y h0_z h1_x … (the Whitney
    /// sharp of each form at the face barycentre), and the per-edge values in FILE.edges.txt
    /// (one line per edge: edge id, its two vertex ids, the value of every form). `-` writes
    /// the mesh to standard output, in --out-format (ply keeps the vectors), without the
    /// per-edge file.
    #[arg(long, value_name = "FILE.ply")]
    out: Option<PathBuf>,
    /// The format of --out, whatever its name (needed with `--out -`).
    #[arg(long, value_enum, value_name = "FORMAT")]
    out_format: Option<crate::stdio::MeshFormatArg>,
    /// Hodge-decompose this 1-form (a text file with one value per edge, in edge order,
    /// separated by white space; `#` starts a comment) and report the norms of its parts.
    #[arg(long, value_name = "FORM_FILE")]
    hodge: Option<PathBuf>,
    /// Compute the conjugate forms and the period matrix τ = A⁻¹B (closed orientable
    /// surfaces).
    #[arg(long)]
    holomorphic: bool,
    /// Use the random-form algorithm (harmonic parts of random 1-forms, Gram–Schmidt) even
    /// on a closed orientable surface, where the default is the cohomology by slicing.
    #[arg(long)]
    random: bool,
    /// Seed of the random forms.
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// The dual structure (Hodge stars). Without it: circumcentric, falling back to
    /// barycentric (positive stars) where the circumcentric systems cannot be solved (the
    /// JSON's `dual` names the one used). `intrinsic-delaunay`: the intrinsic Delaunay ⋆₀ and
    /// its positive ⋆₁ rule on the input's edges (surface meshes).
    #[arg(long, value_enum)]
    dual: Option<HarmonicDual>,
    /// Print one JSON object on stdout.
    #[arg(long)]
    json: bool,
    /// Draw the surface coloured by |h₀| (the length of the sharp of the first form per face).
    #[arg(long, value_name = "FILE.png")]
    png: Option<PathBuf>,
}

type Calc<'a> = Calculus<&'a Embedded<SurfaceMesh>, Dim2>;

/// The duals `harmonic --dual` offers.
#[derive(Clone, Copy, Debug, clap::ValueEnum, PartialEq, Eq)]
pub enum HarmonicDual {
    /// Circumcentric dual (signed cotangent stars).
    Circumcentric,
    /// Barycentric dual (positive stars).
    Barycentric,
    /// Intrinsic Delaunay dual (positive ⋆₁ on the input's edges; triangle surfaces).
    IntrinsicDelaunay,
}

impl HarmonicDual {
    /// The duals to try in order: the one asked for alone, else circumcentric then
    /// barycentric.
    fn candidates(choice: Option<HarmonicDual>) -> Vec<HarmonicDual> {
        match choice {
            Some(d) => vec![d],
            None => vec![HarmonicDual::Circumcentric, HarmonicDual::Barycentric],
        }
    }

    /// The calculus of `g` with this dual.
    fn calculus<G: stokes_dec::Geometry, N: stokes_dec::Dimension>(
        self,
        g: G,
    ) -> Result<Calculus<G, N>, stokes_dec::DecError> {
        match self {
            HarmonicDual::Circumcentric => Calculus::new(g),
            HarmonicDual::Barycentric => Calculus::with_dual(g, Barycentric),
            HarmonicDual::IntrinsicDelaunay => {
                Calculus::with_dual(g, stokes_dec::IntrinsicDelaunay::default())
            }
        }
    }
}

/// What was computed, with the dual that worked.
struct Basis<'a> {
    calc: Calc<'a>,
    star: String,
    method: &'static str,
    basis: HarmonicBasis,
    cohomology: Option<CohomologyBasis>,
}

/// The basis with the circumcentric dual, or with the barycentric one (positive ⋆₁) when the
/// circumcentric systems cannot be solved.
fn compute<'a>(
    surface: &'a Embedded<SurfaceMesh>,
    b1: usize,
    a: &HarmonicArgs,
) -> crate::CliResult<Basis<'a>> {
    let (random, seed) = (a.random, a.seed);
    let closed = surface.boundary_facets().is_empty() && surface.complex().is_orientable();
    let mut first_err = None;
    for dual in HarmonicDual::candidates(a.dual) {
        let calc: Calc = dual.calculus(surface)?;
        let star = calc.dual_name().to_string();
        let r = if closed && !random {
            harmonic_basis_from_cohomology(&calc, surface.complex())
                .map(|(c, b)| (b, Some(c), "cohomology"))
        } else {
            random_harmonic_basis(&calc, b1, seed).map(|b| (b, None, "random"))
        };
        match r {
            Ok((basis, cohomology, method)) => {
                if let Some(e) = &first_err {
                    crate::note!("circumcentric dual failed ({e}); used the barycentric dual");
                }
                return Ok(Basis {
                    calc,
                    star,
                    method,
                    basis,
                    cohomology,
                });
            }
            Err(e) if first_err.is_none() => first_err = Some(e.to_string()),
            Err(e) => return Err(e.into()),
        }
    }
    Err("no dual structure worked".into())
}

/// Reads a 1-form: `n` numbers separated by white space, `#` comments
/// ([`stokes_complex::io::numbers::read_values`]).
fn read_form(path: &Path, n: usize) -> crate::CliResult<Vec<f64>> {
    let bytes = crate::stdio::read_text(path)?.into_bytes();
    let v = stokes_complex::io::numbers::read_values(&bytes).map_err(|e| match e {
        ListError::NotANumber { line, token } => {
            format!("{}:{line}: '{token}' is not a number", path.display())
        }
        ListError::NotFinite { line, token } => {
            format!("{}:{line}: '{token}' is not finite", path.display())
        }
        e => format!("{}: {e}", path.display()),
    })?;
    if v.len() != n {
        return Err(format!(
            "{}: the mesh has {n} edges, the file holds {} values",
            path.display(),
            v.len()
        )
        .into());
    }
    Ok(v)
}

/// The Hodge decomposition report of the form in `path`.
fn hodge_report(
    surface: &Embedded<SurfaceMesh>,
    path: &Path,
    choice: Option<HarmonicDual>,
) -> crate::CliResult<Value> {
    let values = read_form(path, surface.num_cells(1))?;
    let mut first_err = None;
    for dual in HarmonicDual::candidates(choice) {
        let calc: Calc = dual.calculus(surface)?;
        let star = calc.dual_name().to_string();
        let solver = match HodgeSolver::new(&calc) {
            Ok(s) => s,
            Err(e) => {
                first_err.get_or_insert(e.to_string());
                continue;
            }
        };
        let w = calc.form::<D1, Primal>(values)?;
        let h = solver.decompose(&w)?;
        let norm = |f: &Form<D1, Primal>| -> crate::CliResult<f64> {
            Ok(calc.inner(f, f)?.max(0.0).sqrt())
        };
        let (nw, ne, nc, nh) = (
            norm(&w)?,
            norm(&h.exact)?,
            norm(&h.coexact)?,
            norm(&h.harmonic)?,
        );
        let ortho = [
            calc.inner(&h.exact, &h.coexact)?,
            calc.inner(&h.exact, &h.harmonic)?,
            calc.inner(&h.coexact, &h.harmonic)?,
        ]
        .iter()
        .fold(0.0f64, |m, x| m.max(x.abs()))
            / (nw * nw).max(f64::MIN_POSITIVE);
        if let Some(e) = first_err {
            crate::note!("circumcentric dual failed ({e}); used the barycentric dual");
        }
        return Ok(json!({
            "file": path.display().to_string(),
            "star": star,
            "dual": star,
            "norm": nw,
            "exact_norm": ne,
            "coexact_norm": nc,
            "harmonic_norm": nh,
            "orthogonality": ortho,
        }));
    }
    Err(format!(
        "the Hodge decomposition failed with both duals: {}",
        first_err.unwrap_or_default()
    )
    .into())
}

/// Writes the per-edge values: `edge a b value…` per line.
fn write_edges(
    w: &mut dyn Write,
    mesh: &SurfaceMesh,
    forms: &[Form<D1, Primal>],
) -> Result<(), IoError> {
    let err = |source| IoError::Io {
        path: PathBuf::new(),
        source,
    };
    writeln!(
        w,
        "# stokes harmonic: edge id, vertex ids (oriented low -> high), then the value of each of the {} forms",
        forms.len()
    )
    .map_err(err)?;
    for e in 0..mesh.num_edges() {
        let [a, b] = mesh.edge_vertices(e);
        let mut line = format!("{e} {a} {b}");
        for f in forms {
            line.push_str(&format!(" {:?}", f.values()[e]));
        }
        writeln!(w, "{line}").map_err(err)?;
    }
    Ok(())
}

/// The sidecar path FILE.edges.txt of FILE.ply.
fn edges_path(out: &Path) -> PathBuf {
    let mut s = out.as_os_str().to_os_string();
    s.push(".edges.txt");
    PathBuf::from(s)
}

/// The harmonic basis of a pixel set, a voxel set or a tetrahedral mesh (random-form
/// algorithm: harmonic parts of random 1-forms, with the calculus's circumcentric or cubical
/// stars): the report only — `--out`, `--png`, `--holomorphic` and `--hodge` are for surface
/// meshes.
fn grid_report<G: stokes_dec::Geometry, N: stokes_dec::Dimension>(
    c: G,
    name: String,
    kind: &str,
    a: &HarmonicArgs,
) -> crate::CliResult<()>
where
    stokes_dec::D0: stokes_dec::InDim<N>,
    D1: stokes_dec::InDim<N>,
    stokes_dec::D2: stokes_dec::InDim<N>,
{
    if a.out.is_some() || a.png.is_some() || a.holomorphic || a.hodge.is_some() {
        return Err(format!(
            "--out, --png, --holomorphic and --hodge need a surface mesh, not a {kind}"
        )
        .into());
    }
    let start = Instant::now();
    let b1 = stokes_topology::homology(&c)?.betti[1];
    // circumcentric first; where its stars degenerate (right angles: Kuhn tetrahedra), the
    // barycentric dual, whose stars are positive
    if let Some(d) = a.dual {
        if d == HarmonicDual::IntrinsicDelaunay {
            return Err(format!(
                "--dual intrinsic-delaunay needs a triangle surface mesh, not a {kind}"
            )
            .into());
        }
    }
    let first = a.dual.unwrap_or(HarmonicDual::Circumcentric);
    let circumcentric = first.calculus::<&G, N>(&c)?;
    let (basis, star) = match random_harmonic_basis(&circumcentric, b1, a.seed) {
        Ok(b) => (b, circumcentric.dual_name().to_string()),
        Err(e) if a.dual.is_some() => return Err(e.into()),
        Err(e) => {
            let barycentric = Calculus::<&G, N>::with_dual(&c, Barycentric)?;
            let b = random_harmonic_basis(&barycentric, b1, a.seed)?;
            crate::note!("circumcentric dual failed ({e}); used the barycentric dual");
            (b, barycentric.dual_name().to_string())
        }
    };
    let report = json!({
        "input": name,
        "kind": kind,
        "count": basis.forms.len(),
        "betti1": b1,
        "method": "random",
        "star": star,
        "dual": star,
        "closed_residual": basis.closed_residual,
        "coclosed_residual": basis.coclosed_residual,
        "seconds": start.elapsed().as_secs_f64(),
    });
    if a.json {
        println!("{report}");
    } else {
        crate::say!(
            "{name} ({kind}): {} harmonic 1-forms (b₁ = {b1}), closed residual {:.1e}, co-closed residual {:.1e}",
            basis.forms.len(),
            basis.closed_residual,
            basis.coclosed_residual
        );
    }
    Ok(())
}

/// Runs the command.
pub fn run(a: &HarmonicArgs) -> crate::CliResult<()> {
    let mesh_out = a
        .out
        .as_ref()
        .map(|o| crate::stdio::MeshOut::new("--out", o, a.out_format, a.json))
        .transpose()?;
    let mut input = a.input.clone();
    if input.mesh.is_none()
        && input.image.is_none()
        && input.volume.is_none()
        && input.builtin.is_none()
    {
        input.builtin = Some("genus2".into());
    }
    let (mesh, name) = match input.load()? {
        Input::Mesh(m, name) if m.tets.is_empty() => (m, name),
        Input::Image(img, name) => {
            // the pixels brighter than the threshold, as a planar cubical complex
            let mask: Vec<bool> = (0..img.width() * img.height())
                .map(|i| {
                    img.get(i % img.width(), i / img.width(), 0) * 255.0 > input.threshold as f64
                })
                .collect();
            let c = stokes_complex::CubicalComplex::from_mask(
                &[img.width(), img.height()],
                &mask,
                1.0,
            )?;
            return grid_report::<_, Dim2>(c, name, "pixel set", a);
        }
        Input::Volume(vol, name) => {
            let c = vol.threshold(input.threshold).to_cubical(vol.spacing)?;
            return grid_report::<_, Dim3>(c, name, "voxel set", a);
        }
        Input::Mesh(m, name) => {
            return grid_report::<_, Dim3>(m.to_simplicial()?, name, "tetrahedral mesh", a);
        }
    };
    let surface = mesh.to_surface()?;
    let closed = surface.boundary_facets().is_empty() && surface.complex().is_orientable();
    if a.holomorphic && (!closed || a.random) {
        return Err("--holomorphic needs a closed orientable surface (and no --random)".into());
    }
    let start = Instant::now();
    let b1 = stokes_topology::homology(&surface)?.betti[1];
    let computed = compute(&surface, b1, a)?;
    let forms = &computed.basis.forms;
    let mut report = serde_json::Map::new();
    report.insert("input".into(), json!(name));
    report.insert("count".into(), json!(forms.len()));
    report.insert("betti1".into(), json!(b1));
    report.insert("method".into(), json!(computed.method));
    report.insert("star".into(), json!(computed.star));
    report.insert("dual".into(), json!(computed.star));
    report.insert(
        "closed_residual".into(),
        json!(computed.basis.closed_residual),
    );
    report.insert(
        "coclosed_residual".into(),
        json!(computed.basis.coclosed_residual),
    );
    if a.holomorphic {
        let Some(coh) = &computed.cohomology else {
            return Err("--holomorphic needs a closed orientable surface (and no --random)".into());
        };
        if forms.is_empty() {
            return Err("--holomorphic: the surface has genus 0, there is no period matrix".into());
        }
        let holo = holomorphic_basis(&computed.calc, forms)?;
        let tau = riemann_period_matrix(&coh.loops, &coh.periods, forms, &holo)?;
        report.insert(
            "period_matrix".into(),
            json!({"re": tau.re, "im": tau.im,
                   "symmetry_error": tau.symmetry_error(),
                   "imaginary_eigenvalues": tau.imaginary_eigenvalues(),
                   "double_conjugation_error": holo.double_conjugation_error()}),
        );
    }
    if let Some(p) = &a.hodge {
        report.insert("hodge".into(), hodge_report(&surface, p, a.dual)?);
    }
    let need_sharp = a.out.is_some() || a.png.is_some();
    let sharps: Vec<Vec<[f64; 3]>> = if need_sharp {
        forms
            .iter()
            .map(|f| computed.calc.whitney_sharp(f))
            .collect::<Result<_, _>>()?
    } else {
        Vec::new()
    };
    if let Some(out) = &mesh_out {
        let mut m = MeshData::new(mesh.positions.clone(), mesh.faces.clone());
        for (i, s) in sharps.iter().enumerate() {
            for (k, axis) in ["x", "y", "z"].iter().enumerate() {
                m.face_attributes.push(Attribute::new(
                    format!("h{i}_{axis}"),
                    s.iter().map(|v| v[k]).collect(),
                ));
            }
        }
        out.write(&m)?;
        match &a.out {
            Some(path) if !out.is_stdout() => {
                let ep = edges_path(path);
                stokes_complex::io::write_atomic(&ep, |w| {
                    write_edges(w, surface.complex(), forms)
                })?;
                crate::note!("wrote {} and {}", out.name(), ep.display());
            }
            _ => crate::note!("wrote the mesh to {} (no per-edge file)", out.name()),
        }
    }
    if let Some(png) = &a.png {
        let mags: Vec<f64> = match sharps.first() {
            Some(s) => s
                .iter()
                .map(|v| (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt())
                .collect(),
            None => vec![0.0; surface.num_cells(2)],
        };
        let hi = mags.iter().copied().fold(0.0f64, f64::max);
        let colors: Vec<[f64; 3]> = mags
            .iter()
            .map(|&m| stokes_viz::viridis(if hi > 0.0 { m / hi } else { 0.0 }))
            .collect();
        let style = stokes_viz::Style {
            edges: mesh.faces.len() <= 5000,
            ..Default::default()
        };
        let img = stokes_viz::render(&mesh, Some(&colors), &style)?;
        stokes_complex::raster::write_image(png, &img, 8)?;
        crate::note!("wrote {}", png.display());
    }
    let seconds = start.elapsed().as_secs_f64();
    report.insert("seconds".into(), json!(seconds));
    if a.json {
        println!("{}", Value::Object(report));
        return Ok(());
    }
    crate::say!("input: {name}");
    crate::say!(
        "harmonic 1-forms: {} (b1 = {b1}), by {}, {} dual",
        forms.len(),
        computed.method,
        computed.star
    );
    crate::say!(
        "residuals: closed {:.2e}, coclosed {:.2e}",
        computed.basis.closed_residual,
        computed.basis.coclosed_residual
    );
    if let Some(Value::Object(t)) = report.get("period_matrix") {
        crate::say!("period matrix tau = A^-1 B:");
        if let (Some(Value::Array(re)), Some(Value::Array(im))) = (t.get("re"), t.get("im")) {
            for (r, i) in re.iter().zip(im) {
                let (Value::Array(r), Value::Array(i)) = (r, i) else {
                    continue;
                };
                let row: Vec<String> = r
                    .iter()
                    .zip(i)
                    .map(|(x, y)| {
                        format!(
                            "{:+.5} {:+.5}i",
                            x.as_f64().unwrap_or(f64::NAN),
                            y.as_f64().unwrap_or(f64::NAN)
                        )
                    })
                    .collect();
                crate::say!("  {}", row.join("   "));
            }
        }
    }
    if let Some(h) = report.get("hodge") {
        crate::say!(
            "hodge: |w| {:.6e}; parts |exact| {:.6e}, |coexact| {:.6e}, |harmonic| {:.6e} ({} dual)",
            h["norm"].as_f64().unwrap_or(f64::NAN),
            h["exact_norm"].as_f64().unwrap_or(f64::NAN),
            h["coexact_norm"].as_f64().unwrap_or(f64::NAN),
            h["harmonic_norm"].as_f64().unwrap_or(f64::NAN),
            h["star"].as_str().unwrap_or("?")
        );
    }
    crate::say!("seconds: {seconds:.3}");
    Ok(())
}
