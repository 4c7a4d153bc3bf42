//! `stokes denoise --volume | --mesh | --graph` and `stokes segment --volume`: the
//! Ambrosio–Tortorelli model on voxel volumes, tetrahedral meshes and graphs (the options,
//! the dispatch and what the three share: signal files, value files, the stage report).

use clap::Args;
use serde_json::{Value, json};
use std::path::{Path, PathBuf};
use stokes_complex::io::write_atomic;
use stokes_phasefield::StageRecord;

/// The inputs of `stokes denoise` other than images.
#[derive(Args, Debug, Clone)]
pub struct EveryComplexArgs {
    /// A grey voxel volume to restore (AT^{3,0}: u per voxel, v per voxel corner): a DGtal
    /// .vol file (8-bit) or a directory of PNG/PGM slices (lexicographic file-name order).
    /// Volume default: --lambda 0.005. --out, --reference and --mask are then volumes too: an --out that does not end in
    /// .vol is a directory of 8-bit grey slices slice_000.png, slice_001.png, …; --edges
    /// receives v per voxel (the mean over its corners).
    #[arg(long, value_name = "IN", conflicts_with_all = ["image", "builtin", "tet_mesh", "graph"])]
    pub volume: Option<PathBuf>,
    /// A tetrahedral MEDIT mesh (.mesh) whose field per tetrahedron (--signal) is restored
    /// by AT^{3,0}; --out receives u (one line per tetrahedron), --edges v per vertex.
    #[arg(long = "mesh", value_name = "FILE", requires = "signal", conflicts_with_all = ["image", "builtin", "graph"])]
    pub tet_mesh: Option<PathBuf>,
    /// A graph as an edge list (`i j` per line, 0-based; optional third column a positive
    /// length) whose signal per vertex (--signal) is restored by AT^{0,1}; --out receives u
    /// (one line per vertex), --edges v per edge in input order. Graph defaults: --alpha
    /// 0.02, --lambda 0.1 (used when those options are not given).
    #[arg(long, value_name = "FILE", requires = "signal", conflicts_with_all = ["image", "builtin"])]
    pub graph: Option<PathBuf>,
    /// With --mesh or --graph: the values, one line per tetrahedron or vertex (several
    /// whitespace-separated values per line for several channels).
    #[arg(long, value_name = "FILE")]
    pub signal: Option<PathBuf>,
}

/// Runs `stokes denoise` on a volume, a tetrahedral mesh or a graph if one was given.
pub(crate) fn dispatch(a: &crate::denoise::DenoiseArgs) -> Option<crate::CliResult<()>> {
    let c = &a.complexes;
    if let Some(p) = &c.volume {
        return Some(crate::denoise_volume::run(a, p));
    }
    if let (Some(m), Some(s)) = (&c.tet_mesh, &c.signal) {
        return Some(crate::denoise_tets::run(a, m, s));
    }
    if let (Some(g), Some(s)) = (&c.graph, &c.signal) {
        return Some(crate::denoise_graph::run(a, g, s));
    }
    if c.signal.is_some() {
        return Some(Err(crate::exit::Usage(
            "--signal needs --mesh or --graph".into(),
        )
        .into()));
    }
    None
}

/// Whether the option `--name` was given on the command line (clap's derive gives a
/// default either way; the graph defaults apply only where the user gave no value).
pub(crate) fn given(name: &str) -> bool {
    let flag = format!("--{name}");
    let with_value = format!("--{name}=");
    std::env::args().any(|a| a == flag || a.starts_with(&with_value))
}

/// `--out` is required for these inputs (its image default names no volume or text file).
pub(crate) fn require_out() -> crate::CliResult<()> {
    if given("out") {
        Ok(())
    } else {
        Err(crate::exit::Usage("--out is required with --volume, --mesh and --graph".into()).into())
    }
}

/// Reads a signal file: one line per cell, each with the same number (≥ 1) of
/// whitespace-separated finite values (the channels); blank lines and `#` lines skipped.
/// Returns the values per channel.
///
/// # Errors
/// A one-line message naming the file and the line.
pub(crate) fn read_signal(path: &Path) -> crate::CliResult<Vec<Vec<f64>>> {
    let text = crate::stdio::read_text(path)?;
    let mut channels: Vec<Vec<f64>> = Vec::new();
    for (i, line) in text.lines().enumerate() {
        let t = line.trim();
        if t.is_empty() || t.starts_with('#') {
            continue;
        }
        let mut row = Vec::new();
        for tok in t.split_whitespace() {
            match tok.parse::<f64>() {
                Ok(x) if x.is_finite() => row.push(x),
                _ => {
                    return Err(format!(
                        "{}: line {}: `{tok}` is not a finite number",
                        path.display(),
                        i + 1
                    )
                    .into());
                }
            }
        }
        if channels.is_empty() {
            channels = vec![Vec::new(); row.len()];
        } else if row.len() != channels.len() {
            return Err(format!(
                "{}: line {}: {} values, but the first line has {}",
                path.display(),
                i + 1,
                row.len(),
                channels.len()
            )
            .into());
        }
        for (c, x) in channels.iter_mut().zip(row) {
            c.push(x);
        }
    }
    if channels.is_empty() {
        return Err(format!("{}: no values", path.display()).into());
    }
    Ok(channels)
}

/// Checks that a signal has one line per cell.
pub(crate) fn check_lines(
    path: &Path,
    signal: &[Vec<f64>],
    expected: usize,
    cells: &str,
) -> crate::CliResult<()> {
    let got = signal.first().map_or(0, Vec::len);
    if got != expected {
        return Err(format!(
            "{}: {got} lines, but the input has {expected} {cells} (one line per {})",
            path.display(),
            cells.trim_end_matches('s')
        )
        .into());
    }
    Ok(())
}

/// Writes one line per cell (the channels separated by spaces), atomically.
pub(crate) fn write_values(path: &Path, channels: &[&[f64]]) -> crate::CliResult<()> {
    let n = channels.first().map_or(0, |c| c.len());
    let mut text = String::new();
    for i in 0..n {
        let line: Vec<String> = channels.iter().map(|c| format!("{:?}", c[i])).collect();
        text.push_str(&line.join(" "));
        text.push('\n');
    }
    write_atomic(path, |w| {
        w.write_all(text.as_bytes())
            .map_err(|source| stokes_complex::io::IoError::Io {
                path: path.to_path_buf(),
                source,
            })
    })?;
    Ok(())
}

/// One line per ε stage: converged (max|Δv| below the tolerance) or stopped at the cap.
pub(crate) fn stage_lines(stages: &[StageRecord], tol: f64) -> Vec<String> {
    stages
        .iter()
        .map(|s| {
            if s.converged {
                format!(
                    "stage λ={} ε={}: converged after {} alternations (max|Δv| {:.2e} < {tol:e})",
                    s.lambda, s.epsilon, s.iterations, s.max_dv
                )
            } else {
                format!(
                    "stage λ={} ε={}: stopped at the cap of {} alternations, not converged (max|Δv| {:.3})",
                    s.lambda, s.epsilon, s.iterations, s.max_dv
                )
            }
        })
        .collect()
}

/// Prints [`stage_lines`].
pub(crate) fn print_stages(stages: &[StageRecord], tol: f64) {
    for l in stage_lines(stages, tol) {
        println!("{l}");
    }
}

/// The stages as JSON (the image command's keys).
pub(crate) fn stages_json(stages: &[StageRecord]) -> Value {
    json!(
        stages
            .iter()
            .map(|s| json!({
                "lambda": s.lambda,
                "epsilon": s.epsilon,
                "iterations": s.iterations,
                "converged": s.converged,
                "max_dv": s.max_dv,
            }))
            .collect::<Vec<_>>()
    )
}

/// Rounds to 4 decimals for JSON (null when not finite).
pub(crate) fn round4(x: f64) -> Value {
    if x.is_finite() {
        json!((x * 1e4).round() / 1e4)
    } else {
        Value::Null
    }
}
