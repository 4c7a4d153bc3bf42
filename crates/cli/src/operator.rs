//! `stokes operator`: any named DEC operator as a Matrix Market or PETSc binary file.

use crate::input::{Input, InputArgs};
use clap::{Args, ValueEnum};
use serde_json::json;
use std::io::Write;
use std::path::PathBuf;
use stokes_complex::{CellComplex, Embedded, PolygonComplex, SurfaceMesh};
use stokes_dec::{
    Barycentric, Calculus, CellIndex, Circumcentric, Dim2, Dim3, Dimension, FORM_OPERATOR_NAMES,
    Geometry, IntrinsicTriangulation, MixedVoronoi, OPERATOR_NAMES, Weighted,
    hot::{HotOptions, optimise_weights},
};

/// The dual structure to build stars from.
#[derive(Clone, Copy, Debug, ValueEnum, PartialEq, Eq)]
pub enum DualChoice {
    /// Circumcentric (Voronoi) dual, signed volumes, cotangent weights.
    Circumcentric,
    /// Barycentric dual (lumped mass).
    Barycentric,
    /// Mixed Voronoi vertex areas (Meyer et al. 2003); only for star0 and mass.
    Mixed,
    /// Weighted (power) dual of the vertex weights in --weights (de Goes et al. 2014).
    Weighted,
    /// Circumcentric dual of the intrinsic Delaunay triangulation of the surface (edge flips,
    /// lengths only); only the vertex-indexed operators: laplacian, mass, star0, star0-inv,
    /// hodge-laplacian0.
    IntrinsicDelaunay,
    /// Hodge-optimised power dual (Mullen et al. 2011): vertex weights optimised from the
    /// mesh for HOT's ⋆₂ energy plus an exact penalty on ⋆₁ below 0.01, the Laplacian kept
    /// semidefinite; triangle surfaces.
    Hot,
}

/// The operators `--dual intrinsic-delaunay` provides: those indexed by vertices only.
const VERTEX_OPERATORS: &[&str] = stokes_dec::VERTEX_OPERATOR_NAMES;

/// The file format of the matrix written.
#[derive(Clone, Copy, Debug, ValueEnum, PartialEq, Eq)]
pub enum MatrixFormat {
    /// Matrix Market coordinate, real general, 1-based (text; entries as stored).
    Mtx,
    /// PETSc binary (MatView/MatLoad: big-endian int32 header, row lengths, column indices,
    /// float64 values; repeated entries summed).
    Petsc,
}

/// Arguments of `stokes operator`.
#[derive(Args, Debug)]
// the input's --format is --mesh-format here: --format names the matrix written
#[command(mut_arg("mesh_format", |a| a.long("mesh-format")))]
pub struct OperatorArgs {
    #[command(flatten)]
    input: InputArgs,
    /// The operator (see --list).
    #[arg(long, value_name = "NAME", required_unless_present = "list")]
    op: Option<String>,
    /// The dual structure.
    #[arg(long, value_enum, default_value_t = DualChoice::Circumcentric)]
    dual: DualChoice,
    /// For --dual weighted: a text file of one weight per vertex (power distance
    /// |x − p_i|² − w_i), separated by spaces or newlines, in vertex order.
    #[arg(long, value_name = "FILE")]
    weights: Option<PathBuf>,
    /// For --dual intrinsic-delaunay: add the smallest constant to every edge length so that
    /// each triangle inequality holds with margin EPS × (mean edge length) (intrinsic
    /// mollification, Sharp & Crane 2020; changes the metric).
    #[arg(long, value_name = "EPS")]
    mollify: Option<f64>,
    /// For the operators that depend on a form β (wedge01, wedge11: α ↦ α ∧ β): a text file
    /// of β's values, one per edge in edge order, separated by spaces or newlines.
    #[arg(long, value_name = "FILE")]
    form: Option<PathBuf>,
    /// The matrix file to write (in --format); `-` writes standard output.
    #[arg(long, value_name = "FILE.mtx", required_unless_present = "list")]
    out: Option<PathBuf>,
    /// The format of the matrix written: mtx (Matrix Market) or petsc (PETSc binary);
    /// by default petsc for an --out ending in .petsc, mtx otherwise.
    #[arg(long = "format", value_enum, value_name = "FORMAT")]
    matrix_format: Option<MatrixFormat>,
    /// Also write the cells indexing rows and columns (each as its vertex indices, in its
    /// orientation), one per line; `-` writes standard output.
    #[arg(long, value_name = "FILE")]
    cells: Option<PathBuf>,
    /// List the operator names and exit.
    #[arg(long)]
    list: bool,
    /// Print a JSON summary on stdout.
    #[arg(long)]
    json: bool,
}

/// Runs the command.
pub fn run(a: &OperatorArgs) -> crate::CliResult<()> {
    if a.list {
        for (name, what) in OPERATOR_NAMES {
            println!("{name:<18} {what}");
        }
        for (name, what) in FORM_OPERATOR_NAMES {
            println!("{name:<18} {what} (needs --form FILE)");
        }
        println!(
            "(k is a degree digit: d0, star1, star1-inv, codiff2, hodge-laplacian1, dual-d0, ...)"
        );
        return Ok(());
    }
    let op = a.op.as_deref().ok_or("--op is required")?;
    for (option, path) in [("--out", &a.out), ("--cells", &a.cells)] {
        match path {
            Some(p) if crate::stdio::is_dash(p) => crate::stdio::claim(option, a.json)?,
            Some(p) => crate::mesh_denoise::check_dir(p)?,
            None => {}
        }
    }
    if a.dual == DualChoice::Mixed && !matches!(op, "mass" | "star0" | "star0-inv") {
        return Err(format!(
            "--dual mixed defines only vertex areas: it exists for star0, star0-inv and mass, not {op}"
        )
        .into());
    }
    if a.weights.is_some() != (a.dual == DualChoice::Weighted) {
        return Err("--dual weighted and --weights FILE go together".into());
    }
    if a.mollify.is_some() && a.dual != DualChoice::IntrinsicDelaunay {
        return Err("--mollify applies to --dual intrinsic-delaunay only".into());
    }
    if a.dual == DualChoice::IntrinsicDelaunay {
        if !VERTEX_OPERATORS.contains(&op) {
            return Err(format!(
                "--dual intrinsic-delaunay provides only the vertex-indexed operators ({}), not {op}: \
                 the intrinsic edges and triangles are not the input's",
                VERTEX_OPERATORS.join(", ")
            )
            .into());
        }
        return match a.input.load()? {
            Input::Mesh(mesh, _) if mesh.tets.is_empty() => {
                let surface = SurfaceMesh::new(mesh.positions.len(), &mesh.faces)?;
                let embedded = Embedded::new(surface, mesh.positions.clone())?;
                let mut idt = IntrinsicTriangulation::from_embedded(&embedded)?;
                let delta = match a.mollify {
                    Some(eps) => idt.mollify(eps)?,
                    None => 0.0,
                };
                let flips = idt.flip_to_delaunay()?;
                let extra =
                    json!({ "dual": "intrinsic-delaunay", "flips": flips, "mollify_delta": delta });
                if !a.json {
                    crate::note!(
                        "intrinsic Delaunay triangulation: {flips} flips, lengths mollified by {delta:e}"
                    );
                }
                let calc = Calculus::<_, Dim2>::new(idt)?;
                write_operator(&calc, a, op, extra)
            }
            _ => Err("--dual intrinsic-delaunay needs a triangle surface mesh".into()),
        };
    }
    match a.input.load()? {
        Input::Mesh(mesh, _) if !mesh.tets.is_empty() => {
            let c = mesh.to_simplicial()?;
            dispatch::<_, Dim3>(c, a, op)
        }
        Input::Mesh(mesh, _) => {
            let c = PolygonComplex::new(mesh.positions.len(), &mesh.faces)?;
            dispatch::<_, Dim2>(Embedded::new(c, mesh.positions.clone())?, a, op)
        }
        Input::Image(img, _) => dispatch::<_, Dim2>(img.grid(1.0)?, a, op),
        Input::Volume(vol, _) => {
            let c = vol.threshold(a.input.threshold).to_cubical(vol.spacing)?;
            dispatch::<_, Dim3>(c, a, op)
        }
    }
}

fn dispatch<G: Geometry, N: Dimension>(g: G, a: &OperatorArgs, op: &str) -> crate::CliResult<()> {
    let calc: Calculus<G, N> = match a.dual {
        DualChoice::Circumcentric => Calculus::with_dual(g, Circumcentric)?,
        DualChoice::Barycentric => Calculus::with_dual(g, Barycentric)?,
        DualChoice::Mixed => Calculus::with_dual(g, MixedVoronoi)?,
        DualChoice::Weighted => {
            let path = a
                .weights
                .as_ref()
                .ok_or("--dual weighted needs --weights FILE")?;
            let w = read_numbers(path, "weight")?;
            if w.len() != g.num_cells(0) {
                return Err(format!(
                    "{}: {} weights for {} vertices",
                    path.display(),
                    w.len(),
                    g.num_cells(0)
                )
                .into());
            }
            Calculus::with_dual(g, Weighted::new(w)?)?
        }
        DualChoice::IntrinsicDelaunay => {
            return Err("--dual intrinsic-delaunay needs a triangle surface mesh".into());
        }
        DualChoice::Hot => {
            if g.dim() != 2 || g.cell_shape() != stokes_complex::CellShape::Simplex {
                return Err("--dual hot needs a triangle surface mesh".into());
            }
            let start = std::time::Instant::now();
            let r = optimise_weights(&g, &HotOptions::default())?;
            let seconds = start.elapsed().as_secs_f64();
            if !a.json {
                crate::note!(
                    "Hodge-optimised weights: negative ⋆₁ entries {} → {}, {} Newton steps{}{}, {seconds:.2} s",
                    r.negative_before,
                    r.negative_after,
                    r.iterations,
                    if r.converged { "" } else { " (not converged)" },
                    if r.circumcircle_bound {
                        ", circumcircle bound"
                    } else {
                        ""
                    }
                );
            }
            let extra = json!({ "hot": {
                "negative_star1_before": r.negative_before,
                "negative_star1_after": r.negative_after,
                "min_star1": r.min_star1,
                "iterations": r.iterations,
                "converged": r.converged,
                "circumcircle_bound": r.circumcircle_bound,
                "seconds": seconds,
            }});
            let calc: Calculus<G, N> = Calculus::with_dual(g, r.dual())?;
            return write_operator(&calc, a, op, extra);
        }
    };
    write_operator(&calc, a, op, json!({}))
}

/// Reads numbers separated by whitespace, any number per line, `#` comments (one weight per
/// vertex, one form value per cell; [`stokes_complex::io::numbers::read_values`]); errors
/// name the file, the line and the token.
fn read_numbers(path: &std::path::Path, what: &str) -> crate::CliResult<Vec<f64>> {
    let bytes = crate::stdio::read_text(path)?.into_bytes();
    stokes_complex::io::numbers::read_values(&bytes).map_err(|e| {
        use stokes_complex::io::numbers::ListError;
        let p = path.display();
        match e {
            ListError::NotANumber { line, token } => {
                format!("{p} line {line}: {token:?} is not a number").into()
            }
            ListError::NotFinite { line, token } => {
                format!("{p} line {line}: {what} {token} is not finite").into()
            }
            e => format!("{p}: {e}").into(),
        }
    })
}

/// Writes the named operator of `calc` (and its cells), prints the summary; `extra` holds
/// fields added to the JSON summary.
fn write_operator<G: Geometry, N: Dimension>(
    calc: &Calculus<G, N>,
    a: &OperatorArgs,
    op: &str,
    extra: serde_json::Value,
) -> crate::CliResult<()> {
    let is_form_op = FORM_OPERATOR_NAMES.iter().any(|(n, _)| *n == op);
    let named = match (&a.form, is_form_op) {
        (Some(path), true) => {
            let beta = read_numbers(path, "form value")?;
            let edges = calc.num_cells(1);
            if beta.len() != edges {
                return Err(format!(
                    "{}: {} form values for {edges} edges",
                    path.display(),
                    beta.len()
                )
                .into());
            }
            calc.operator_by_name_with_form(op, &beta)?
        }
        (None, true) => return Err(format!("{op} is α ↦ α ∧ β: give β with --form FILE").into()),
        (Some(_), false) => {
            return Err(format!("--form applies to {}, not {op}", form_names()).into());
        }
        (None, false) => calc.operator_by_name(op)?,
    };
    let out = a.out.as_ref().ok_or("--out is required")?;
    let format = matrix_format(a.matrix_format, out);
    crate::stdio::write_to(out, |w| match format {
        MatrixFormat::Mtx => named.matrix.write_matrix_market(w),
        MatrixFormat::Petsc => stokes_complex::io::petsc::write(
            w,
            named.matrix.nrows(),
            named.matrix.ncols(),
            named.matrix.triplets(),
        ),
    })?;
    let out_name = if crate::stdio::is_dash(out) {
        crate::stdio::STDOUT_NAME.to_string()
    } else {
        out.display().to_string()
    };
    if let Some(path) = &a.cells {
        crate::stdio::write_to(path, |w| {
            write_cells(w, calc.geometry(), "rows", named.rows)?;
            write_cells(w, calc.geometry(), "columns", named.cols)
        })?;
    }
    let mut summary = json!({
        "operator": op,
        "dual": calc.dual_name(),
        "rows": named.matrix.nrows(),
        "columns": named.matrix.ncols(),
        "nonzeros": named.matrix.triplets().len(),
        "diagonal": named.matrix.diagonal().is_some(),
        "row_cells": describe(named.rows),
        "column_cells": describe(named.cols),
        "out": out_name,
        "format": format!("{format:?}").to_lowercase(),
    });
    if let (Some(s), Some(e)) = (summary.as_object_mut(), extra.as_object()) {
        for (k, v) in e {
            s.insert(k.clone(), v.clone());
        }
    }
    if a.json {
        println!("{summary}");
    } else {
        crate::note!(
            "wrote {out_name} ({} × {}, {} entries; rows: {}, columns: {})",
            named.matrix.nrows(),
            named.matrix.ncols(),
            named.matrix.triplets().len(),
            describe(named.rows),
            describe(named.cols)
        );
    }
    Ok(())
}

/// The matrix format asked for, or by default from the extension of `out`.
fn matrix_format(asked: Option<MatrixFormat>, out: &std::path::Path) -> MatrixFormat {
    asked.unwrap_or_else(|| {
        let petsc = out
            .extension()
            .is_some_and(|e| e.eq_ignore_ascii_case("petsc"));
        if petsc {
            MatrixFormat::Petsc
        } else {
            MatrixFormat::Mtx
        }
    })
}

fn form_names() -> String {
    FORM_OPERATOR_NAMES
        .iter()
        .map(|(n, _)| *n)
        .collect::<Vec<_>>()
        .join(", ")
}

fn describe(c: CellIndex) -> String {
    c.to_string()
}

fn write_cells(
    w: &mut dyn Write,
    g: &dyn CellComplex,
    which: &str,
    c: CellIndex,
) -> Result<(), stokes_complex::io::IoError> {
    let io = |source| stokes_complex::io::IoError::Io {
        path: PathBuf::new(),
        source,
    };
    writeln!(
        w,
        "# {which}: {} ({} cells)",
        describe(c),
        g.num_cells(c.degree)
    )
    .map_err(io)?;
    for i in 0..g.num_cells(c.degree) {
        let vs: Vec<String> = g
            .cell_vertices(c.degree, i)
            .iter()
            .map(|v| v.to_string())
            .collect();
        writeln!(w, "{}", vs.join(" ")).map_err(io)?;
    }
    Ok(())
}
