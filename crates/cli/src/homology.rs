//! `stokes homology`: Betti numbers and torsion over the integers, in every degree.

use crate::input::{Input, InputArgs};
use clap::Args;
use serde_json::{Value, json};
use stokes_complex::{CellComplex, PolygonComplex};

/// Arguments of `stokes homology`.
#[derive(Args, Debug)]
pub struct HomologyArgs {
    #[command(flatten)]
    input: InputArgs,
    /// Print one JSON object on stdout instead of text.
    #[arg(long)]
    json: bool,
}

/// The report for one complex.
fn report<C: CellComplex>(c: &C) -> crate::CliResult<serde_json::Map<String, Value>> {
    let h = stokes_topology::homology(c)?;
    let o = c.orientation();
    let components = c.connected_components().count;
    let mut m = serde_json::Map::new();
    m.insert("dimension".into(), json!(c.dim()));
    m.insert("cells".into(), json!(c.cell_counts()));
    m.insert(
        "euler_characteristic".into(),
        json!(c.euler_characteristic()),
    );
    let orientable = if o.branching_facet.is_some() {
        None
    } else {
        Some(o.is_orientable())
    };
    m.insert("orientable".into(), json!(orientable));
    m.insert("components".into(), json!(components));
    let loops = (c.dim() == 2).then(|| c.boundary_loops().len());
    m.insert("boundary_loops".into(), json!(loops));
    m.insert("betti".into(), json!(h.betti));
    m.insert("torsion".into(), json!(h.torsion));
    // the genus of a connected closed orientable surface: b₁ = 2g
    let genus = (c.dim() == 2 && components == 1 && loops == Some(0) && orientable == Some(true))
        .then(|| h.betti[1] / 2);
    m.insert("genus".into(), json!(genus));
    Ok(m)
}

/// Runs the command.
pub fn run(a: &HomologyArgs) -> crate::CliResult<()> {
    let mut args = a.input.clone();
    if args.mesh.is_none()
        && args.image.is_none()
        && args.volume.is_none()
        && args.builtin.is_none()
    {
        args.builtin = Some("genus2".into());
    }
    let (name, mut m) = match args.load()? {
        Input::Mesh(mesh, name) if !mesh.tets.is_empty() => (name, report(&mesh.to_simplicial()?)?),
        Input::Mesh(mesh, name) => (
            name,
            report(&PolygonComplex::new(mesh.positions.len(), &mesh.faces)?)?,
        ),
        Input::Image(img, name) => (name, report(&img.grid(1.0)?)?),
        Input::Volume(vol, name) => {
            let solid = vol.threshold(args.threshold).to_cubical(vol.spacing)?;
            (name, report(&solid)?)
        }
    };
    m.insert("input".into(), json!(name));
    if a.json {
        println!("{}", Value::Object(m));
        return Ok(());
    }
    for k in [
        "input",
        "dimension",
        "cells",
        "euler_characteristic",
        "orientable",
        "components",
        "boundary_loops",
        "betti",
        "torsion",
        "genus",
    ] {
        let text = match &m[k] {
            Value::Bool(true) => "yes".to_string(),
            Value::Bool(false) => "no".to_string(),
            Value::Null => "n/a".to_string(),
            Value::String(s) => s.clone(),
            other => other.to_string(),
        };
        println!("{}: {text}", k.replace('_', " "));
    }
    Ok(())
}
