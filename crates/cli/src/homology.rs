//! `stokes homology`: Betti numbers and torsion over the integers, in every degree; with
//! flags, integer cohomology, cohomology over Z/p, the cup form and a presentation of π₁.

use crate::input::{Input, InputArgs};
use clap::Args;
use serde_json::{Value, json};
use std::io::Write;
use std::path::PathBuf;
use stokes_complex::io::IoError;
use stokes_complex::{CellComplex, NONE, PolygonComplex, SurfaceMesh};
use stokes_topology::{EdgePath, FundamentalGroup};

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
    /// Also report the integral cohomology Hᵏ(C; Z) (any complex): Betti numbers and
    /// torsion, from the Smith normal form of the coboundaries (the torsion of Hᵏ is that of
    /// Hₖ₋₁).
    #[arg(long)]
    cohomology: bool,
    /// Also report the Betti numbers of cohomology over Z/P for the prime P (any complex),
    /// as persistence libraries compute them.
    #[arg(long, value_name = "P")]
    prime: Option<u64>,
    /// Also report the cup form H¹ × H¹ → H² ≅ Z of a closed orientable triangulated surface:
    /// the integer matrix ⟨αᵢ ⌣ αⱼ, [M]⟩ in the basis αᵢ dual to the printed generator loops
    /// (those --generators writes); antisymmetric, determinant 1, minus the inverse of the
    /// loops' intersection matrix.
    #[arg(long)]
    cup: bool,
    /// Also report a presentation of the fundamental group π₁ of a surface mesh, based at
    /// its lowest vertex (of that vertex's component): the generator count and the
    /// relations as lists of [generator, ±1] letters (one relation on a closed surface, none
    /// with boundary). With --generators and --png the loops are then the π₁ generators,
    /// based at that vertex.
    #[arg(long = "fundamental-group")]
    fundamental_group: bool,
}

/// The flags that need a surface mesh, for error messages.
const SURFACE_FLAGS: &str = "--generators, --png, --cup and --fundamental-group";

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

/// Writes the vertices and one closed `l` polyline per loop (1-based OBJ indices), after a
/// comment line saying what the loops are.
fn write_generators(
    w: &mut dyn Write,
    positions: &[[f64; 3]],
    loops: &[EdgePath],
    what: &str,
) -> Result<(), IoError> {
    let err = |source| IoError::Io {
        path: PathBuf::new(),
        source,
    };
    writeln!(
        w,
        "# stokes homology generators: {} loops ({what})",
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
    use stokes_viz::{PALE, Style, loop_marks, render_marked};
    let style = Style::default();
    let width = 2.5 * style.width as f64 / 800.0;
    let vertex_loops: Vec<&[usize]> = loops.iter().map(|l| l.vertices.as_slice()).collect();
    let marks = loop_marks(&mesh.positions, &vertex_loops, width.max(1.5));
    let colors = vec![PALE; mesh.faces.len()];
    let img = render_marked(mesh, Some(&colors), &style, &marks)?;
    stokes_complex::raster::write_image(path, &img, 8)?;
    crate::note!("wrote {} ({} loops drawn)", path.display(), loops.len());
    Ok(())
}

/// The report for one complex (homology, and cohomology over Z and Z/p when asked for).
fn report<C: CellComplex>(
    c: &C,
    a: &HomologyArgs,
) -> crate::CliResult<serde_json::Map<String, Value>> {
    let chains = a.chains.as_ref();
    let h = stokes_topology::homology(c)?;
    let cohomology = if a.cohomology {
        let h = stokes_topology::cohomology(c)?;
        Some(json!({"betti": h.betti, "torsion": h.torsion}))
    } else {
        None
    };
    let mod_p = match a.prime {
        Some(p) => Some(json!({"p": p, "betti": stokes_topology::cohomology_mod_p(c, p)?})),
        None => None,
    };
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
    if let Some(v) = cohomology {
        m.insert("cohomology".into(), v);
    }
    if let Some(v) = mod_p {
        m.insert("cohomology_mod_p".into(), v);
    }
    Ok(m)
}

/// The surface-only results: the loops to write or draw, the cup form and π₁ (each only
/// when asked for), all computed before anything is written.
struct SurfaceResults {
    loops: Vec<EdgePath>,
    what: String,
    cup: Option<Vec<Vec<i64>>>,
    pi1: Option<FundamentalGroup>,
}

fn surface_results(a: &HomologyArgs, surface: &SurfaceMesh) -> crate::CliResult<SurfaceResults> {
    let pi1 = if a.fundamental_group {
        let base = (0..surface.num_vertices())
            .find(|&v| surface.vertex_halfedge(v) != NONE)
            .ok_or("--fundamental-group needs a surface with at least one face")?;
        Some(stokes_topology::fundamental_group(surface, base)?)
    } else {
        None
    };
    let (loops, what) = match &pi1 {
        Some(p) => (
            p.loops.clone(),
            format!("pi1 generators based at vertex {} (0-based)", p.base),
        ),
        None => (
            stokes_topology::homology_generators(surface)?,
            "tree-cotree basis of H1".to_string(),
        ),
    };
    let cup = if a.cup {
        Some(stokes_topology::cup_form(surface, &loops)?.matrix)
    } else {
        None
    };
    Ok(SurfaceResults {
        loops,
        what,
        cup,
        pi1,
    })
}

/// A presentation as text: <g0, g1 | g0 g1 g0^-1 g1^-1>.
fn presentation_text(p: &FundamentalGroup) -> String {
    let gens: Vec<String> = (0..p.num_generators()).map(|i| format!("g{i}")).collect();
    let rels: Vec<String> = p
        .relations
        .iter()
        .map(|r| {
            r.iter()
                .map(|&(g, e)| {
                    if e > 0 {
                        format!("g{g}")
                    } else {
                        format!("g{g}^-1")
                    }
                })
                .collect::<Vec<_>>()
                .join(" ")
        })
        .collect();
    format!("<{} | {}>", gens.join(", "), rels.join(", "))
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
    let mut surface_out = None;
    let needs_surface = a.generators.is_some() || a.png.is_some() || a.cup || a.fundamental_group;
    let (name, mut m) = match args.load()? {
        Input::Mesh(mesh, name) if !mesh.tets.is_empty() => {
            if needs_surface {
                return Err(
                    format!("{SURFACE_FLAGS} need a surface mesh, not a tetrahedral one").into(),
                );
            }
            (name, report(&mesh.to_simplicial()?, a)?)
        }
        Input::Mesh(mesh, name) => {
            // everything that can fail is computed before any file is written
            let surface = if needs_surface {
                Some(
                    SurfaceMesh::new(mesh.positions.len(), &mesh.faces)
                        .map_err(|e| format!("{SURFACE_FLAGS} need a manifold surface: {e}"))?,
                )
            } else {
                None
            };
            let complex = PolygonComplex::new(mesh.positions.len(), &mesh.faces)?;
            let r = surface
                .as_ref()
                .map(|s| surface_results(a, s))
                .transpose()?;
            let m = report(&complex, a)?;
            if let Some(r) = &r {
                if let Some(path) = &a.generators {
                    stokes_complex::io::write_atomic(path, |w| {
                        write_generators(w, &mesh.positions, &r.loops, &r.what)
                    })?;
                    generators = Some((r.loops.len(), path.display().to_string()));
                }
                if let Some(path) = &a.png {
                    draw_generators(&mesh, &r.loops, path)?;
                }
            }
            surface_out = r;
            (name, m)
        }
        _ if needs_surface => {
            return Err(format!(
                "{SURFACE_FLAGS} need a surface mesh (--mesh or a built-in surface)"
            )
            .into());
        }
        Input::Image(img, name) => (name, report(&img.grid(1.0)?, a)?),
        Input::Volume(vol, name) => {
            let solid = vol.threshold(args.threshold).to_cubical(vol.spacing)?;
            (name, report(&solid, a)?)
        }
    };
    if let Some(r) = &surface_out {
        if let Some(c) = &r.cup {
            m.insert("cup_product".into(), json!(c));
        }
        if let Some(p) = &r.pi1 {
            let relations: Vec<Vec<[i64; 2]>> = p
                .relations
                .iter()
                .map(|w| w.iter().map(|&(g, e)| [g as i64, e as i64]).collect())
                .collect();
            m.insert(
                "fundamental_group".into(),
                json!({"base": p.base, "generators": p.num_generators(), "relations": relations}),
            );
        }
    }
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
    if let Some(c) = m.get("cohomology") {
        println!("cohomology betti: {}", c["betti"]);
        println!("cohomology torsion: {}", c["torsion"]);
    }
    if let Some(c) = m.get("cohomology_mod_p") {
        println!("cohomology mod {}: {}", c["p"], c["betti"]);
    }
    if let Some(r) = &surface_out {
        if let Some(c) = m.get("cup_product") {
            println!("cup product: {c}");
        }
        if let Some(p) = &r.pi1 {
            println!(
                "fundamental group: {} (base vertex {})",
                presentation_text(p),
                p.base
            );
        }
    }
    if let Some((count, path)) = generators {
        println!("generators: {count} loops, wrote {path}");
    }
    if let Some(path) = &a.chains {
        println!("chains: wrote {}", path.display());
    }
    Ok(())
}
