//! `stokes info`: what a complex is, topologically.

use crate::input::{Input, InputArgs};
use clap::Args;
use serde_json::{Value, json};
use stokes_complex::io::MeshData;
use stokes_complex::report::{Summary, list, summarize};
use stokes_complex::{Adjacency, CellComplex, DigitalSurface};

/// Arguments of `stokes info`.
#[derive(Args, Debug)]
pub struct InfoArgs {
    #[command(flatten)]
    input: InputArgs,
    /// Print one JSON object on stdout instead of text.
    #[arg(long)]
    json: bool,
    /// Also write a picture of the complex (a shaded view; images as their pixel grid,
    /// volumes as their digital surface, tetrahedral meshes as their boundary).
    #[arg(long, value_name = "FILE.png")]
    png: Option<std::path::PathBuf>,
}

/// The JSON object of a summary.
fn summary_json(s: &Summary) -> serde_json::Map<String, Value> {
    let mut m = serde_json::Map::new();
    m.insert("dimension".into(), json!(s.dimension));
    m.insert("cells".into(), json!(s.cells));
    m.insert("euler_characteristic".into(), json!(s.euler_characteristic));
    m.insert("orientable".into(), json!(s.orientable));
    m.insert(
        "consistently_oriented".into(),
        json!(s.consistently_oriented),
    );
    m.insert("components".into(), json!(s.components));
    match &s.boundary_loop_lengths {
        Some(lengths) => {
            m.insert("boundary_loops".into(), json!(lengths.len()));
            m.insert("boundary_loop_lengths".into(), json!(lengths));
        }
        None => {
            m.insert("boundary_loops".into(), Value::Null);
        }
    }
    m.insert("boundary_facets".into(), json!(s.boundary_facets));
    m
}

/// The summary every complex gets from the trait alone.
fn summary<C: CellComplex>(c: &C) -> serde_json::Map<String, Value> {
    summary_json(&summarize(c))
}

fn mesh_report(mesh: &MeshData) -> crate::CliResult<serde_json::Map<String, Value>> {
    let r = stokes_complex::report::mesh_report(mesh)?;
    let mut m = summary_json(&r.summary);
    m.insert("kind".into(), json!(r.kind));
    if let Some(n) = r.faces_set_aside {
        m.insert("faces_set_aside".into(), json!(n));
    }
    m.insert("manifold".into(), json!(r.manifold));
    m.insert(
        "unreferenced_vertices".into(),
        json!(r.unreferenced_vertices),
    );
    m.insert("problems".into(), json!(r.problems));
    Ok(m)
}

/// Runs the command.
pub fn run(a: &InfoArgs) -> crate::CliResult<()> {
    let input = a.input.load()?;
    let (name, mut report) = match &input {
        Input::Mesh(mesh, name) => (name.clone(), mesh_report(mesh)?),
        Input::Image(img, name) => {
            let g = img.grid(1.0)?;
            let mut m = summary(&g);
            m.insert("kind".into(), json!("pixel grid"));
            m.insert("manifold".into(), json!(true));
            m.insert("size".into(), json!([img.width(), img.height()]));
            m.insert("channels".into(), json!(img.channels()));
            (name.clone(), m)
        }
        Input::Volume(vol, name) => {
            let bin = vol.threshold(a.input.threshold);
            let solid = bin.to_cubical(vol.spacing)?;
            let mut m = summary(&solid);
            m.insert("kind".into(), json!("voxel set"));
            m.insert("size".into(), json!(vol.size));
            m.insert("voxels".into(), json!(bin.count()));
            // its boundary surface is always made a manifold by the (6,18) convention
            let surf = DigitalSurface::new(&bin, vol.spacing, Adjacency::Object6)?;
            let mut s = summary(&surf);
            s.insert("kind".into(), json!("digital surface (6,18)"));
            s.insert("manifold".into(), json!(true));
            m.insert("surface".into(), Value::Object(s));
            // the union of the closed voxels, whose edge and corner contacts the surface's
            // convention hides
            let defects = bin.manifold_defects();
            let mut problems = Vec::new();
            list(
                &mut problems,
                &defects,
                "non-manifold lattice edges and vertices",
            );
            m.insert("manifold".into(), json!(defects.is_empty()));
            m.insert("problems".into(), json!(problems));
            (name.clone(), m)
        }
    };
    report.insert("input".into(), json!(name));
    if let Some(path) = &a.png {
        let (mesh, colors) = picture_mesh(&input, a.input.threshold)?;
        let img = stokes_viz::render(&mesh, colors.as_deref(), &stokes_viz::Style::default())?;
        stokes_complex::raster::write_image(path, &img, 8)?;
        crate::note!("wrote {}", path.display());
    }
    if a.json {
        println!("{}", Value::Object(report));
    } else {
        print_text(&report, "");
    }
    Ok(())
}

/// The surface to draw for an input, with optional face colours.
type Picture = (MeshData, Option<Vec<[f64; 3]>>);

fn picture_mesh(input: &Input, threshold: u8) -> crate::CliResult<Picture> {
    Ok(match input {
        Input::Mesh(mesh, _) if mesh.tets.is_empty() => (mesh.clone(), None),
        Input::Mesh(mesh, _) => {
            let c = mesh.to_simplicial()?;
            let mut faces = stokes_complex::FaceList::new();
            let d3 = c.boundary(3)?;
            let cob = d3.transpose();
            for f in c.boundary_facets() {
                let mut vs = c.cell_vertices(2, f);
                // orient outward: the boundary facet's sign in its tetrahedron
                if cob.column(f).next().is_some_and(|(_, s)| s < 0) {
                    vs.swap(0, 1);
                }
                faces.push(&vs);
            }
            (MeshData::new(mesh.positions.clone(), faces), None)
        }
        Input::Image(img, _) => {
            let g = img.grid(1.0)?;
            let colors = (0..img.width() * img.height())
                .map(|p| {
                    let c = img.channels();
                    std::array::from_fn(|k| img.data()[p * c + k.min(c - 1)])
                })
                .collect();
            (MeshData::from_surface(&g), Some(colors))
        }
        Input::Volume(vol, _) => {
            let bin = vol.threshold(threshold);
            let s = DigitalSurface::new(&bin, vol.spacing, Adjacency::Object6)?;
            (MeshData::from_surface(&s), None)
        }
    })
}

fn print_text(m: &serde_json::Map<String, Value>, indent: &str) {
    let order = [
        "input",
        "kind",
        "size",
        "channels",
        "voxels",
        "dimension",
        "cells",
        "euler_characteristic",
        "orientable",
        "consistently_oriented",
        "manifold",
        "components",
        "boundary_loops",
        "boundary_loop_lengths",
        "boundary_facets",
        "unreferenced_vertices",
        "faces_set_aside",
    ];
    for k in order {
        if let Some(v) = m.get(k) {
            let text = match v {
                Value::Bool(true) => "yes".to_string(),
                Value::Bool(false) => "no".to_string(),
                Value::Null => "n/a".to_string(),
                Value::String(s) => s.clone(),
                other => other.to_string(),
            };
            println!("{indent}{}: {text}", k.replace('_', " "));
        }
    }
    if let Some(Value::Array(p)) = m.get("problems") {
        for item in p {
            if let Value::String(s) = item {
                println!("{indent}problem: {s}");
            }
        }
    }
    if let Some(Value::Object(s)) = m.get("surface") {
        println!("{indent}boundary surface:");
        print_text(s, &format!("{indent}  "));
    }
}
