//! `stokes repair`: make a dirty mesh (a raw scan) a manifold that every surface command
//! takes — weld, drop degenerate and duplicate faces, split non-manifold edges and vertices,
//! remove small components, fill small holes, orient (see `stokes_complex::repair`).

use crate::stdio::{MeshFormatArg, MeshOut};
use clap::Args;
use serde_json::{Value, json};
use std::path::{Path, PathBuf};
use stokes_complex::io::{self, IoError, MeshData};
use stokes_complex::repair::{RepairOptions, RepairReport, Repaired, repair};
use stokes_complex::{ComplexError, SurfaceMesh};

/// Arguments of `stokes repair`.
#[derive(Args, Debug)]
pub struct RepairArgs {
    /// The mesh to repair (.obj, .ply, .off, .mesh); `-` reads standard input.
    #[arg(long, value_name = "FILE")]
    mesh: PathBuf,
    /// The format of --mesh; without it, the extension, or for `-` the content.
    #[arg(long, value_enum, value_name = "FORMAT")]
    format: Option<MeshFormatArg>,
    /// Where to write the repaired mesh (format by extension; .ply is written binary); `-`
    /// writes standard output, in --out-format.
    #[arg(long, value_name = "FILE")]
    out: PathBuf,
    /// The format of --out, whatever its name (needed with `--out -`).
    #[arg(long, value_enum, value_name = "FORMAT")]
    out_format: Option<MeshFormatArg>,
    /// Weld vertices closer than TOL times the bounding-box diagonal (0: exact duplicates
    /// only). Off by default.
    #[arg(long, value_name = "TOL", allow_negative_numbers = true)]
    weld: Option<f64>,
    /// Remove components (after splitting) with fewer than N faces. Off by default.
    #[arg(long, value_name = "N", default_value_t = 0)]
    min_component: usize,
    /// Fill boundary loops of at most N edges with triangles on their own vertices. Off by
    /// default.
    #[arg(long, value_name = "N", default_value_t = 0)]
    fill_holes: usize,
    /// Also write the correspondence as JSON: `vertex_map` (for every input vertex, its
    /// output vertices), `vertex_source` (for every output vertex, its input vertex) and
    /// `face_map` (for every output face, its input face, or null for a filled triangle).
    #[arg(long, value_name = "FILE")]
    maps: Option<PathBuf>,
    /// Print one JSON object on stdout instead of text.
    #[arg(long)]
    json: bool,
}

/// The actions in the order they run, with the report's count of each: (JSON key, text).
fn actions(r: &RepairReport) -> [(&'static str, &'static str, usize); 15] {
    [
        ("vertices_welded", "vertices welded", r.vertices_welded),
        (
            "degenerate_faces",
            "degenerate faces dropped",
            r.degenerate_faces,
        ),
        (
            "duplicate_faces",
            "duplicate faces dropped",
            r.duplicate_faces,
        ),
        (
            "non_manifold_edges",
            "non-manifold edges split",
            r.non_manifold_edges,
        ),
        (
            "non_manifold_vertices",
            "non-manifold vertices split",
            r.non_manifold_vertices,
        ),
        (
            "vertices_duplicated",
            "vertex copies made by splitting",
            r.vertices_duplicated,
        ),
        (
            "components_removed",
            "small components removed",
            r.components_removed,
        ),
        (
            "faces_removed",
            "faces of removed components",
            r.faces_removed,
        ),
        ("holes_filled", "holes filled", r.holes_filled),
        ("faces_added", "faces added to fill holes", r.faces_added),
        (
            "holes_not_filled",
            "small holes left open",
            r.holes_not_filled,
        ),
        ("faces_flipped", "faces flipped", r.faces_flipped),
        (
            "non_orientable_components",
            "non-orientable components (left as they are)",
            r.non_orientable_components,
        ),
        (
            "vertices_dropped",
            "input vertices dropped (unused)",
            r.vertices_dropped,
        ),
        (
            "zero_area_faces",
            "zero-area faces (kept)",
            r.zero_area_faces,
        ),
    ]
}

/// Vertices, faces, and whether the mesh is a manifold (every edge in at most two faces,
/// one fan of faces per vertex, no repeated vertex or face; the orientation may be
/// inconsistent).
fn summary(m: &MeshData) -> Value {
    let manifold = !m.faces.is_empty()
        && match SurfaceMesh::new(m.positions.len(), &m.faces) {
            Ok(_) | Err(ComplexError::InconsistentOrientation { .. }) => true,
            Err(_) => false,
        };
    json!({"vertices": m.positions.len(), "faces": m.faces.len(), "manifold": manifold})
}

/// Writes the maps file.
fn write_maps(path: &Path, r: &Repaired) -> Result<(), IoError> {
    let doc = json!({
        "vertex_map": r.vertex_map,
        "vertex_source": r.vertex_source,
        "face_map": r.face_map,
    });
    let err = |source| IoError::Io {
        path: path.to_path_buf(),
        source,
    };
    io::write_atomic(path, |w| writeln!(w, "{doc}").map_err(err))
}

/// Runs the command.
pub fn run(a: &RepairArgs) -> crate::CliResult<()> {
    let out = MeshOut::new("--out", &a.out, a.out_format, a.json)?; // before the work
    let (input, name) = crate::stdio::read_mesh(&a.mesh, a.format)?;
    let mut opts = RepairOptions::default();
    opts.weld = a.weld;
    opts.min_component_faces = a.min_component;
    opts.fill_holes = a.fill_holes;
    let r = repair(&input, &opts)?;
    if r.mesh.faces.is_empty() {
        return Err(format!(
            "repair left no face of the {} in {}: {} degenerate, {} duplicate, {} in components of fewer than {} faces",
            input.faces.len(),
            name,
            r.report.degenerate_faces,
            r.report.duplicate_faces,
            r.report.faces_removed,
            a.min_component
        )
        .into());
    }
    out.write(&r.mesh)?;
    if let Some(p) = &a.maps {
        write_maps(p, &r)?;
    }
    let (before, after) = (summary(&input), summary(&r.mesh));
    let rows = actions(&r.report);
    if a.json {
        let counts: serde_json::Map<String, Value> = rows
            .iter()
            .map(|&(k, _, n)| (k.to_string(), json!(n)))
            .collect();
        let doc = json!({
            "input": name,
            "output": out.name(),
            "maps": a.maps.as_ref().map(|p| p.display().to_string()),
            "options": {
                "weld": a.weld,
                "min_component": a.min_component,
                "fill_holes": a.fill_holes,
            },
            "actions": counts,
            "components": r.report.components,
            "before": before,
            "after": after,
        });
        println!("{doc}");
    } else {
        for (_, text, n) in rows {
            crate::say!("{text}: {n}");
        }
        let line = |s: &Value| {
            format!(
                "{} vertices, {} faces, {}",
                s["vertices"],
                s["faces"],
                if s["manifold"] == true {
                    "manifold"
                } else {
                    "not a manifold"
                }
            )
        };
        crate::say!("before: {}", line(&before));
        crate::say!(
            "after: {} ({} components)",
            line(&after),
            r.report.components
        );
        crate::note!("wrote {}", out.name());
    }
    Ok(())
}
