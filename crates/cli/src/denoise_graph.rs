//! `stokes denoise --graph edges.txt --signal f.txt --out u.txt [--edges v.txt] [--json]`:
//! AT^{0,1} on a graph, u per vertex, v per edge.

use crate::at_complexes::{
    check_lines, given, print_stages, read_signal, require_out, round4, stages_json, write_values,
};
use serde_json::json;
use std::path::Path;
use stokes_complex::Graph;
use stokes_complex::io::edge_list;
use stokes_phasefield::graph::{self, GRAPH_ALPHA, GRAPH_LAMBDA, GraphOptions};

/// Runs the command.
pub(crate) fn run(
    a: &crate::denoise::DenoiseArgs,
    edges_path: &Path,
    signal_path: &Path,
) -> crate::CliResult<()> {
    require_out()?;
    let mut options = a.at.options()?;
    if !given("alpha") {
        options.alpha = GRAPH_ALPHA;
    }
    if !given("lambda") {
        options.schedule.lambdas = vec![GRAPH_LAMBDA];
    }
    let signal = read_signal(signal_path)?;
    let n = signal[0].len();
    let bytes = std::fs::read(edges_path).map_err(|source| stokes_complex::io::IoError::Io {
        path: edges_path.to_path_buf(),
        source,
    })?;
    let list =
        edge_list::read(&bytes, Some(n)).map_err(|e| format!("{}: {e}", edges_path.display()))?;
    check_lines(signal_path, &signal, n, "vertices")?;
    let g = Graph::new(n, list.edges)?;
    let go = GraphOptions {
        alpha: options.alpha,
        schedule: options.schedule.clone(),
        solver: options.solver,
    };
    let r = graph::restore_graph(&g, list.lengths.as_deref(), &signal, &go, |_| {})?;
    let u: Vec<&[f64]> = r.u.iter().map(Vec::as_slice).collect();
    write_values(&a.out, &u)?;
    if let Some(p) = &a.edges {
        write_values(p, &[&r.v])?;
    }
    let rep = &r.report;
    if a.json {
        println!(
            "{}",
            json!({
                "input": edges_path.display().to_string(),
                "vertices": n,
                "edges": g.edges().len(),
                "channels": signal.len(),
                "variant": "u0v1",
                "alpha": go.alpha,
                "lambda": go.schedule.lambdas,
                "eps": go.schedule.epsilons,
                "max_iter": go.schedule.max_iter,
                "tol": go.schedule.tol,
                "mean_edge_length": r.mean_edge_length,
                "iterations": rep.iterations,
                "stages": stages_json(&rep.stages),
                "energy": rep.final_energy().map(|e| e.total()),
                "cut_edges": r.v.iter().filter(|&&v| v < 0.5).count(),
                "v_min": round4(r.v.iter().copied().fold(f64::INFINITY, f64::min)),
                "seconds": (rep.seconds * 1e3).round() / 1e3,
                "out": a.out.display().to_string(),
                "edges_out": a.edges.as_ref().map(|p| p.display().to_string()),
            })
        );
        return Ok(());
    }
    println!(
        "input: {} ({} vertices, {} edges, {} channel{})",
        edges_path.display(),
        n,
        g.edges().len(),
        signal.len(),
        if signal.len() == 1 { "" } else { "s" }
    );
    println!(
        "AT u0v1 on the graph: alpha {}, lambda {:?}, eps {:?} (mean edge length {})",
        go.alpha, go.schedule.lambdas, go.schedule.epsilons, r.mean_edge_length
    );
    println!("alternations: {} in {:.2} s", rep.iterations, rep.seconds);
    print_stages(&rep.stages, go.schedule.tol);
    println!(
        "edges with v < 0.5: {}",
        r.v.iter().filter(|&&v| v < 0.5).count()
    );
    crate::note!("wrote {}", a.out.display());
    if let Some(p) = &a.edges {
        crate::note!("wrote {}", p.display());
    }
    Ok(())
}
