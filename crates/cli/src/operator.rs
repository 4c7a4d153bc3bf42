//! `stokes operator`: any named DEC operator as a Matrix Market file.

use crate::input::{Input, InputArgs};
use clap::{Args, ValueEnum};
use serde_json::json;
use std::io::Write;
use std::path::PathBuf;
use stokes_complex::{CellComplex, Embedded, PolygonComplex};
use stokes_dec::{
    Barycentric, Calculus, CellIndex, Circumcentric, Dim2, Dim3, Dimension, Geometry, MixedVoronoi,
    OPERATOR_NAMES,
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
}

/// Arguments of `stokes operator`.
#[derive(Args, Debug)]
pub struct OperatorArgs {
    #[command(flatten)]
    input: InputArgs,
    /// The operator (see --list).
    #[arg(long, value_name = "NAME", required_unless_present = "list")]
    op: Option<String>,
    /// The dual structure.
    #[arg(long, value_enum, default_value_t = DualChoice::Circumcentric)]
    dual: DualChoice,
    /// The Matrix Market file to write.
    #[arg(long, value_name = "FILE.mtx", required_unless_present = "list")]
    out: Option<PathBuf>,
    /// Also write the cells indexing rows and columns (each as its vertex indices, in its
    /// orientation), one per line.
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
        println!(
            "(k is a degree digit: d0, star1, star1-inv, codiff2, hodge-laplacian1, dual-d0, ...)"
        );
        return Ok(());
    }
    let op = a.op.as_deref().ok_or("--op is required")?;
    if a.dual == DualChoice::Mixed && !matches!(op, "mass" | "star0" | "star0-inv") {
        return Err(format!(
            "--dual mixed defines only vertex areas: it exists for star0, star0-inv and mass, not {op}"
        )
        .into());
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
    };
    let named = calc.operator_by_name(op)?;
    let out = a.out.as_ref().ok_or("--out is required")?;
    stokes_complex::io::write_atomic(out, |w| named.matrix.write_matrix_market(w))?;
    if let Some(path) = &a.cells {
        stokes_complex::io::write_atomic(path, |w| {
            write_cells(w, calc.geometry(), "rows", named.rows)?;
            write_cells(w, calc.geometry(), "columns", named.cols)
        })?;
    }
    let summary = json!({
        "operator": op,
        "dual": calc.dual_name(),
        "rows": named.matrix.nrows(),
        "columns": named.matrix.ncols(),
        "nonzeros": named.matrix.triplets().len(),
        "diagonal": named.matrix.diagonal().is_some(),
        "row_cells": describe(named.rows),
        "column_cells": describe(named.cols),
        "out": out.display().to_string(),
    });
    if a.json {
        println!("{summary}");
    } else {
        eprintln!(
            "wrote {} ({} × {}, {} entries; rows: {}, columns: {})",
            out.display(),
            named.matrix.nrows(),
            named.matrix.ncols(),
            named.matrix.triplets().len(),
            describe(named.rows),
            describe(named.cols)
        );
    }
    Ok(())
}

fn describe(c: CellIndex) -> String {
    if c.dual {
        format!("dual cells of the primal {}-cells", c.degree)
    } else {
        format!("primal {}-cells", c.degree)
    }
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
