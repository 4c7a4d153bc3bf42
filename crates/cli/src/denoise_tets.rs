//! `stokes denoise --mesh in.mesh --signal values.txt --out u.txt [--edges v.txt]`: AT^{3,0}
//! on a tetrahedral MEDIT mesh, u per tetrahedron (one or several channels), v per vertex.

use crate::at_complexes::{
    check_lines, print_stages, read_signal, require_out, stages_json, write_values,
};
use serde_json::json;
use std::path::Path;
use stokes_complex::CellComplex;
use stokes_phasefield::tets::{self, TetOptions};

/// Runs the command.
pub(crate) fn run(
    a: &crate::denoise::DenoiseArgs,
    mesh_path: &Path,
    signal_path: &Path,
) -> crate::CliResult<()> {
    require_out()?;
    let options = a.at.options()?;
    let data = stokes_complex::io::read_mesh(mesh_path)?;
    if data.tets.is_empty() {
        return Err(format!(
            "{}: no tetrahedra (a MEDIT mesh with a Tetrahedra section is needed)",
            mesh_path.display()
        )
        .into());
    }
    let mesh = data.to_simplicial()?;
    let signal = read_signal(signal_path)?;
    check_lines(signal_path, &signal, mesh.num_cells(3), "tetrahedra")?;
    let to = TetOptions {
        alpha: options.alpha,
        schedule: options.schedule.clone(),
        solver: options.solver,
    };
    let r = tets::restore_tets(&mesh, &signal, &to, |_| {})?;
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
                "input": mesh_path.display().to_string(),
                "vertices": mesh.num_cells(0),
                "tetrahedra": mesh.num_cells(3),
                "channels": signal.len(),
                "variant": "u3v0",
                "alpha": to.alpha,
                "lambda": to.schedule.lambdas,
                "eps": to.schedule.epsilons,
                "max_iter": to.schedule.max_iter,
                "tol": to.schedule.tol,
                "mean_edge_length": r.mean_edge_length,
                "iterations": rep.iterations,
                "stages": stages_json(&rep.stages),
                "energy": rep.final_energy().map(|e| e.total()),
                "seconds": (rep.seconds * 1e3).round() / 1e3,
                "out": a.out.display().to_string(),
                "edges": a.edges.as_ref().map(|p| p.display().to_string()),
            })
        );
        return Ok(());
    }
    println!(
        "input: {} ({} tetrahedra, {} channel{})",
        mesh_path.display(),
        mesh.num_cells(3),
        signal.len(),
        if signal.len() == 1 { "" } else { "s" }
    );
    println!(
        "AT u3v0 on the tetrahedra: alpha {}, lambda {:?}, eps {:?} (mean edge length {})",
        to.alpha, to.schedule.lambdas, to.schedule.epsilons, r.mean_edge_length
    );
    println!("alternations: {} in {:.2} s", rep.iterations, rep.seconds);
    print_stages(&rep.stages, to.schedule.tol);
    crate::note!("wrote {}", a.out.display());
    if let Some(p) = &a.edges {
        crate::note!("wrote {}", p.display());
    }
    Ok(())
}
