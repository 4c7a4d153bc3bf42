//! `stokes convert`: mesh format conversion.

use crate::stdio::{MeshFormatArg, MeshOut};
use clap::Args;
use std::path::PathBuf;
use stokes_complex::io::MeshFormat;

/// Arguments of `stokes convert`.
#[derive(Args, Debug)]
pub struct ConvertArgs {
    /// The input mesh (.obj, .ply, .off, .mesh); `-` reads standard input.
    #[arg(long, value_name = "FILE")]
    mesh: PathBuf,
    /// The format of --mesh; without it, the extension, or for `-` the content.
    #[arg(long, value_enum, value_name = "FORMAT")]
    format: Option<MeshFormatArg>,
    /// The output mesh; the format follows the extension (.ply is written binary); `-`
    /// writes standard output, in --out-format.
    #[arg(long, value_name = "FILE")]
    out: PathBuf,
    /// The format of --out, whatever its name (needed with `--out -`).
    #[arg(long, value_enum, value_name = "FORMAT")]
    out_format: Option<MeshFormatArg>,
    /// Write PLY as ASCII instead of binary little-endian.
    #[arg(long)]
    ascii: bool,
    /// Remove vertices that no face or tetrahedron uses (renumbering the rest in order).
    #[arg(long)]
    drop_unreferenced: bool,
}

/// Runs the command.
pub fn run(a: &ConvertArgs) -> crate::CliResult<()> {
    let out = MeshOut::new("--out", &a.out, a.out_format, false)?;
    let (mut m, name) = crate::stdio::read_mesh(&a.mesh, a.format)?;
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
    if !m.tets.is_empty() && out.format() != MeshFormat::Medit {
        return Err(format!(
            "{name} has {} tetrahedra; only MEDIT .mesh can hold them",
            m.tets.len()
        )
        .into());
    }
    if a.ascii {
        out.write_ascii(&m)?;
    } else {
        out.write(&m)?;
    }
    crate::note!(
        "wrote {} ({} vertices, {} faces, {} tetrahedra)",
        out.name(),
        m.positions.len(),
        m.faces.len(),
        m.tets.len()
    );
    Ok(())
}
