//! `stokes homology`: Betti numbers and torsion over the integers, in every degree.

use crate::input::{Input, InputArgs};
use clap::Args;
use serde_json::{Value, json};
use std::io::Write;
use std::path::PathBuf;
use stokes_complex::io::IoError;
use stokes_complex::{CellComplex, PolygonComplex, SurfaceMesh};
use stokes_topology::EdgePath;

/// Arguments of `stokes homology`.
#[derive(Args, Debug)]
pub struct HomologyArgs {
    #[command(flatten)]
    input: InputArgs,
    /// Print one JSON object on stdout instead of text.
    #[arg(long)]
    json: bool,
    /// Write the homology generators of a surface mesh (tree-cotree loops, a basis of H₁) to
    /// this OBJ file: the mesh vertices as `v` lines and one closed polyline `l` per loop.
    #[arg(long, value_name = "FILE.obj")]
    generators: Option<PathBuf>,
    /// Write integer chains generating Hₖ(C; Z) in every degree to this JSON file (any
    /// complex): per degree, one cycle per free summand (order 0) and one per torsion summand
    /// (its order t and a (k+1)-chain σ with ∂σ = t·γ), each as [cell, coefficient] pairs.
    #[arg(long, value_name = "FILE.json")]
    chains: Option<PathBuf>,
    /// Draw the surface with its homology generators (tree-cotree loops) as coloured curves
    /// to this PNG (surface meshes).
    #[arg(long, value_name = "FILE.png")]
    png: Option<PathBuf>,
}

/// Writes the generators of every degree as JSON (`stokes homology --chains`).
fn write_chains<C: CellComplex>(c: &C, path: &std::path::Path) -> crate::CliResult<()> {
    let basis = stokes_topology::homology_generators_all(c)?;
    let pairs = |ch: &[(usize, i64)]| ch.iter().map(|&(i, x)| json!([i, x])).collect::<Vec<_>>();
    let degrees: Vec<Value> = basis
        .generators
        .iter()
        .enumerate()
        .map(|(k, gens)| {
            let g: Vec<Value> = gens
                .iter()
                .map(|g| json!({"order": g.order, "chain": pairs(&g.chain), "bounding": pairs(&g.bounding)}))
                .collect();
            json!({"degree": k, "generators": g})
        })
        .collect();
    let doc = json!({"cells": c.cell_counts(), "degrees": degrees});
    let err = |source| IoError::Io {
        path: path.to_path_buf(),
        source,
    };
    stokes_complex::io::write_atomic(path, |w| writeln!(w, "{doc}").map_err(err))?;
    Ok(())
}

/// Writes the vertices and one closed `l` polyline per loop (1-based OBJ indices).
fn write_generators(
    w: &mut dyn Write,
    positions: &[[f64; 3]],
    loops: &[EdgePath],
) -> Result<(), IoError> {
    let err = |source| IoError::Io {
        path: PathBuf::new(),
        source,
    };
    writeln!(
        w,
        "# stokes homology generators: {} loops (tree-cotree basis of H1)",
        loops.len()
    )
    .map_err(err)?;
    for p in positions {
        writeln!(w, "v {:?} {:?} {:?}", p[0], p[1], p[2]).map_err(err)?;
    }
    for l in loops {
        let mut line = String::from("l");
        for v in &l.vertices {
            line.push_str(&format!(" {}", v + 1));
        }
        writeln!(w, "{line}").map_err(err)?;
    }
    Ok(())
}

/// Draws the mesh, pale, with the loops as coloured curves.
fn draw_generators(
    mesh: &stokes_complex::io::MeshData,
    loops: &[EdgePath],
    path: &std::path::Path,
) -> crate::CliResult<()> {
    use crate::render::{PALE, Style, loop_marks, render_marked};
    let style = Style::default();
    let width = 2.5 * style.width as f64 / 800.0;
    let vertex_loops: Vec<&[usize]> = loops.iter().map(|l| l.vertices.as_slice()).collect();
    let marks = loop_marks(&mesh.positions, &vertex_loops, width.max(1.5));
    let colors = vec![PALE; mesh.faces.len()];
    let img = render_marked(mesh, Some(&colors), &style, &marks);
    stokes_complex::raster::write_image(path, &img, 8)?;
    crate::note!("wrote {} ({} loops drawn)", path.display(), loops.len());
    Ok(())
}

/// The report for one complex.
fn report<C: CellComplex>(
    c: &C,
    chains: Option<&PathBuf>,
) -> crate::CliResult<serde_json::Map<String, Value>> {
    let h = stokes_topology::homology(c)?;
    if let Some(path) = chains {
        write_chains(c, path)?;
    }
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
    let mut generators = None;
    let (name, mut m) = match args.load()? {
        Input::Mesh(mesh, name) if !mesh.tets.is_empty() => {
            if a.generators.is_some() || a.png.is_some() {
                return Err(
                    "--generators and --png need a surface mesh, not a tetrahedral one".into(),
                );
            }
            (name, report(&mesh.to_simplicial()?, a.chains.as_ref())?)
        }
        Input::Mesh(mesh, name) => {
            if a.generators.is_some() || a.png.is_some() {
                let surface = SurfaceMesh::new(mesh.positions.len(), &mesh.faces)
                    .map_err(|e| format!("--generators and --png need a manifold surface: {e}"))?;
                let loops = stokes_topology::homology_generators(&surface)?;
                if let Some(path) = &a.generators {
                    stokes_complex::io::write_atomic(path, |w| {
                        write_generators(w, &mesh.positions, &loops)
                    })?;
                    generators = Some((loops.len(), path.display().to_string()));
                }
                if let Some(path) = &a.png {
                    draw_generators(&mesh, &loops, path)?;
                }
            }
            (
                name,
                report(
                    &PolygonComplex::new(mesh.positions.len(), &mesh.faces)?,
                    a.chains.as_ref(),
                )?,
            )
        }
        _ if a.generators.is_some() || a.png.is_some() => {
            return Err(
                "--generators and --png need a surface mesh (--mesh or a built-in surface)".into(),
            );
        }
        Input::Image(img, name) => (name, report(&img.grid(1.0)?, a.chains.as_ref())?),
        Input::Volume(vol, name) => {
            let solid = vol.threshold(args.threshold).to_cubical(vol.spacing)?;
            (name, report(&solid, a.chains.as_ref())?)
        }
    };
    m.insert("input".into(), json!(name));
    if let Some((count, _)) = &generators {
        m.insert("generators".into(), json!(count));
    }
    if let Some(path) = &a.chains {
        m.insert("chains".into(), json!(path.display().to_string()));
    }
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
    if let Some((count, path)) = generators {
        println!("generators: {count} loops, wrote {path}");
    }
    if let Some(path) = &a.chains {
        println!("chains: wrote {}", path.display());
    }
    Ok(())
}
