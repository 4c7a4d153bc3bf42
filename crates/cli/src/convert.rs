//! `stokes convert`: mesh format conversion.

use clap::Args;
use std::path::PathBuf;
use stokes_complex::io;

/// Arguments of `stokes convert`.
#[derive(Args, Debug)]
pub struct ConvertArgs {
    /// The input mesh (.obj, .ply, .off, .mesh).
    #[arg(long, value_name = "FILE")]
    mesh: PathBuf,
    /// The output mesh; the format follows the extension (.ply is written binary).
    #[arg(long, value_name = "FILE")]
    out: PathBuf,
    /// Write PLY as ASCII instead of binary little-endian.
    #[arg(long)]
    ascii: bool,
    /// Remove vertices that no face or tetrahedron uses (renumbering the rest in order).
    #[arg(long)]
    drop_unreferenced: bool,
}

/// Runs the command.
pub fn run(a: &ConvertArgs) -> crate::CliResult<()> {
    let mut m = io::read_mesh(&a.mesh)?;
    let unref = m.unreferenced_vertices();
    if a.drop_unreferenced && !unref.is_empty() {
        m.drop_unreferenced_vertices();
        crate::note!("dropped {} unreferenced vertices", unref.len());
    } else if !unref.is_empty() {
        crate::note!(
            "note: {} unreferenced vertices kept (first: {}); --drop-unreferenced removes them",
            unref.len(),
            unref[0]
        );
    }
    let ext = a
        .out
        .extension()
        .and_then(|e| e.to_str())
        .unwrap_or_default()
        .to_ascii_lowercase();
    if !m.tets.is_empty() && ext != "mesh" {
        return Err(format!(
            "{} has {} tetrahedra; only MEDIT .mesh can hold them",
            a.mesh.display(),
            m.tets.len()
        )
        .into());
    }
    if ext == "ply" && a.ascii {
        io::write_atomic(&a.out, |w| io::ply::write(w, &m, io::ply::PlyFormat::Ascii))?;
    } else {
        io::write_mesh(&a.out, &m)?;
    }
    crate::note!(
        "wrote {} ({} vertices, {} faces, {} tetrahedra)",
        a.out.display(),
        m.positions.len(),
        m.faces.len(),
        m.tets.len()
    );
    Ok(())
}
