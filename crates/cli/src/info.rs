//! `stokes info`: what a complex is, topologically.

use crate::input::{Input, InputArgs};
use clap::Args;
use serde_json::{Value, json};
use std::collections::HashMap;
use stokes_complex::io::MeshData;
use stokes_complex::{Adjacency, CellComplex, DigitalSurface, FaceList, PolygonComplex};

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

/// At most this many offending elements are listed per kind of problem.
const LIST: usize = 10;

/// Appends the first [`LIST`] defects, one line each, and a count of the rest.
fn list<D: std::fmt::Display>(problems: &mut Vec<String>, defects: &[D], what: &str) {
    problems.extend(defects.iter().take(LIST).map(|d| d.to_string()));
    if defects.len() > LIST {
        problems.push(format!(
            "{} {what} in all; the first {LIST} are listed",
            defects.len()
        ));
    }
}

/// The faces a polygon complex can be built from: those that list no vertex twice and do
/// not repeat the vertex set of an earlier face. Each kind set aside gets one problem line
/// naming its first instance; returns the faces kept and how many were set aside.
fn usable_faces(faces: &FaceList, problems: &mut Vec<String>) -> (FaceList, usize) {
    let mut kept = FaceList::new();
    let mut seen: HashMap<Vec<u32>, usize> = HashMap::new();
    let (mut repeated_vertex, mut repeated_face) = (Vec::new(), Vec::new());
    for (f, face) in faces.iter().enumerate() {
        let mut key = face.to_vec();
        key.sort_unstable();
        if key.windows(2).any(|w| w[0] == w[1]) {
            repeated_vertex.push(f);
        } else if let Some(&first) = seen.get(&key) {
            repeated_face.push((f, first));
        } else {
            seen.insert(key, f);
            kept.push(face);
        }
    }
    if let Some(&f) = repeated_vertex.first() {
        problems.push(format!(
            "{} faces list a vertex twice (first: face {f} {:?}); they are left out of this \
             report; `stokes repair` drops them",
            repeated_vertex.len(),
            faces.face(f)
        ));
    }
    if let Some(&(f, first)) = repeated_face.first() {
        problems.push(format!(
            "{} faces repeat an earlier face (first: face {f} repeats face {first}); they are \
             left out of this report; `stokes repair` drops them",
            repeated_face.len()
        ));
    }
    (kept, repeated_vertex.len() + repeated_face.len())
}

/// The summary every complex gets from the trait alone.
fn summary<C: CellComplex>(c: &C) -> serde_json::Map<String, Value> {
    let o = c.orientation();
    let loops = c.boundary_loops();
    let mut m = serde_json::Map::new();
    m.insert("dimension".into(), json!(c.dim()));
    m.insert("cells".into(), json!(c.cell_counts()));
    m.insert(
        "euler_characteristic".into(),
        json!(c.euler_characteristic()),
    );
    let orientable = if o.branching_facet.is_some() {
        Value::Null
    } else {
        json!(o.is_orientable())
    };
    m.insert("orientable".into(), orientable);
    m.insert(
        "consistently_oriented".into(),
        json!(o.is_consistent() && o.branching_facet.is_none()),
    );
    m.insert("components".into(), json!(c.connected_components().count));
    if c.dim() == 2 {
        m.insert("boundary_loops".into(), json!(loops.len()));
        m.insert(
            "boundary_loop_lengths".into(),
            json!(loops.iter().map(|l| l.edges.len()).collect::<Vec<_>>()),
        );
    } else {
        m.insert("boundary_loops".into(), Value::Null);
    }
    m.insert("boundary_facets".into(), json!(c.boundary_facets().len()));
    m
}

fn mesh_report(mesh: &MeshData) -> crate::CliResult<serde_json::Map<String, Value>> {
    let mut problems: Vec<String> = Vec::new();
    let unref = mesh.unreferenced_vertices();
    let (mut m, manifold) = if !mesh.tets.is_empty() {
        let c = mesh.to_simplicial()?;
        let mut m = summary(&c);
        let o = c.orientation();
        let defects = c.link_defects()?;
        list(
            &mut problems,
            &defects,
            "simplices whose links are not spheres, disks, circles or arcs",
        );
        if let Some(f) = o.inconsistent_facet {
            problems.push(format!(
                "inconsistent orientation at triangle {:?}",
                c.cell_vertices(2, f)
            ));
        }
        m.insert("kind".into(), json!("tetrahedral"));
        (m, defects.is_empty())
    } else {
        // a raw scan may repeat faces or list a vertex twice in one: describe the rest and
        // say what was set aside, instead of refusing the file
        let (faces, set_aside) = usable_faces(&mesh.faces, &mut problems);
        let c = PolygonComplex::new(mesh.positions.len(), &faces)?;
        let mut m = summary(&c);
        let kind = if mesh.faces.all_triangles() {
            "triangle surface"
        } else {
            "polygon surface"
        };
        m.insert("kind".into(), json!(kind));
        // a surface whatever the orientation of its faces: that is `consistently_oriented`
        let defects = c.manifold_defects();
        list(&mut problems, &defects, "non-manifold edges and vertices");
        let o = c.orientation();
        if let (Some(e), None) = (o.inconsistent_facet, o.branching_facet) {
            let [a, b] = c.edges()[e];
            problems.push(format!(
                "inconsistent orientation: the two faces at edge ({a}, {b}) traverse it in the \
                 same direction"
            ));
        }
        m.insert("faces_set_aside".into(), json!(set_aside));
        let manifold = defects.is_empty() && set_aside == 0;
        (m, manifold)
    };
    if !unref.is_empty() {
        problems.push(format!(
            "{} unreferenced vertices (first: {:?}); they count as components and in χ; \
             `stokes convert --drop-unreferenced` removes them",
            unref.len(),
            &unref[..unref.len().min(LIST)]
        ));
    }
    m.insert("manifold".into(), json!(manifold));
    m.insert("unreferenced_vertices".into(), json!(unref.len()));
    m.insert("problems".into(), json!(problems));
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
