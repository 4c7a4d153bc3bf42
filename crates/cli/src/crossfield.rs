//! `stokes crossfield`: n-direction and cross fields on triangle meshes — the smoothest field
//! (singularities placed automatically) or prescribed singularities by the flat-metric method
//! (Gu 2024) or a trivial connection — with PLY, OBJ-line and PNG output.

use crate::stdio::{MeshFormatArg, MeshOut};
use clap::{Args, ValueEnum};
use serde_json::json;
use std::path::{Path, PathBuf};
use std::time::Instant;
use stokes_complex::io::{Attribute, IoError, MeshData};
use stokes_complex::{CellComplex, Embedded, FaceList, SurfaceMesh};
use stokes_fields::connection::Connection;
use stokes_fields::crossfield::{flat_metric_cross_field, trivial_connection_any_genus};
use stokes_fields::direction::{
    AlignedOptions, DirectionField, SmoothestOptions, curvature_aligned_field, smoothest_field,
    smoothest_vertex_field,
};
use stokes_fields::index::Singularity;

/// How prescribed singularities are realised.
#[derive(Clone, Copy, Debug, ValueEnum, PartialEq, Eq)]
pub enum MethodArg {
    /// Ricci flow to cones λπ/2, transport in the flat metric, harmonic correction of the
    /// generator holonomy (Gu 2024; cross fields, n = 4, λ ≤ 3).
    FlatMetric,
    /// The least-norm trivial connection (Crane, Desbrun, Schröder 2010; any n).
    TrivialConnection,
}

/// Where the smoothest field lives.
#[derive(Clone, Copy, Debug, ValueEnum, PartialEq, Eq)]
pub enum OnArg {
    /// One direction set per face (face frames; singularities at vertices).
    Faces,
    /// One direction set per vertex (vertex frames, cotangent weights; singularities in
    /// faces).
    Vertices,
}

/// Arguments of `stokes crossfield`.
#[derive(Args, Debug)]
pub struct CrossfieldArgs {
    /// A closed orientable triangle mesh (.obj, .ply, .off, .mesh). Without it: the built-in
    /// cube sphere of `stokes ricci` (a cube with 12 × 12 squares per side projected to the
    /// unit sphere). `-` reads standard input.
    #[arg(long, value_name = "FILE")]
    mesh: Option<PathBuf>,
    /// The format of --mesh; without it, the extension, or for `-` the content.
    #[arg(long, value_enum, value_name = "FORMAT", requires = "mesh")]
    format: Option<MeshFormatArg>,
    /// Prescribed singularities as VERTEX:k pairs, k the index in 1/n turns (quarter turns
    /// for a cross field), summing to n·χ, e.g. "0:1,17:-1".
    #[arg(long, alias = "cones", value_name = "VERTEX:k,...")]
    singularities: Option<String>,
    /// The smoothest field (Knöppel et al. 2013), singularities placed automatically (the
    /// default without --singularities).
    #[arg(long)]
    smoothest: bool,
    /// The smoothest field aligned with the principal curvature directions (Knöppel et al.
    /// 2013, §6: one linear solve (A − 0·M) u = M q, q from the dihedral angles; even n).
    #[arg(long)]
    aligned: bool,
    /// Where the smoothest field lives: faces (default) or vertices. Vertex fields write a
    /// PLY with the per-vertex `field_angle` (in the vertex frames) and the per-face
    /// `singularity_index`; --lines and --png need faces.
    #[arg(long, value_enum, default_value = "faces")]
    on: OnArg,
    /// The symmetry order n (1 vectors, 2 lines, 4 crosses).
    #[arg(long, default_value_t = 4)]
    n: u32,
    /// How prescribed singularities are realised (default flat-metric).
    #[arg(long, value_enum, default_value = "flat-metric")]
    method: MethodArg,
    /// The field as a PLY (binary) with per-face properties `field_x`, `field_y`, `field_z`
    /// (the unit vector of the first of the n directions, in the face's plane) and
    /// `field_angle` (its angle in radians from the face's first edge, counter-clockwise about
    /// the face normal), and the per-vertex property `singularity_index` (in 1/n turns).
    /// Without --out and --png: crossfield.ply. `-` writes standard output, in --out-format
    /// (ply keeps the properties).
    #[arg(long, value_name = "FILE.ply")]
    out: Option<PathBuf>,
    /// The format of --out, whatever its name (needed with `--out -`).
    #[arg(long, value_enum, value_name = "FORMAT")]
    out_format: Option<MeshFormatArg>,
    /// Short line segments, one OBJ `l` per direction arm from each face's centroid; `-`
    /// writes them to standard output.
    #[arg(long, value_name = "FILE.obj")]
    lines: Option<PathBuf>,
    /// A picture: the arms of the field as dark strokes, the faces around each singular
    /// vertex coloured by its index (red positive, blue negative, darker for larger |k|).
    #[arg(long, value_name = "FILE.png")]
    png: Option<PathBuf>,
    /// Print one JSON object on stdout instead of text.
    #[arg(long)]
    json: bool,
}

/// Parses "V:k,V:k" ([`stokes_complex::io::numbers::vertex_integers`]); at least one pair.
fn parse_singularities(s: &str) -> crate::CliResult<Vec<Singularity>> {
    use stokes_complex::io::numbers::{ListError, vertex_integers};
    let pairs = vertex_integers(s, "singularities").map_err(|e| match e {
        ListError::BadValue {
            item, text, value, ..
        } => format!(
            "--singularities: item {item} '{text}': the index '{value}' is not an integer (1/n turns)"
        ),
        e => e.to_string(),
    })?;
    let out: Vec<Singularity> = pairs
        .into_iter()
        .map(|(vertex, index)| Singularity { vertex, index })
        .collect();
    if out.is_empty() {
        return Err("--singularities: no VERTEX:INDEX pair given".into());
    }
    Ok(out)
}

fn io_err(source: std::io::Error) -> IoError {
    IoError::Io {
        path: PathBuf::new(),
        source,
    }
}

fn centroid(m: &Embedded<SurfaceMesh>, f: usize) -> [f64; 3] {
    let p = m.positions();
    let mut c = [0.0; 3];
    let vs = m.face_vertices(f);
    for &v in vs {
        for k in 0..3 {
            c[k] += p[v as usize][k] / vs.len() as f64;
        }
    }
    c
}

/// The arm length drawn: a third of the square root of the face area.
fn arm_length(conn: &Connection<'_>, f: usize) -> f64 {
    conn.face_area(f).sqrt() / 3.0
}

fn write_lines(
    path: &Path,
    m: &Embedded<SurfaceMesh>,
    conn: &Connection<'_>,
    field: &DirectionField,
) -> crate::CliResult<()> {
    let arms: Vec<Vec<[f64; 3]>> = (0..field.n)
        .map(|j| field.vectors(conn, m.positions(), j))
        .collect::<Result<_, _>>()?;
    crate::stdio::write_to(path, |w| {
        writeln!(
            w,
            "# stokes crossfield: {}-direction field, one segment per arm from each face centroid",
            field.n
        )
        .map_err(io_err)?;
        let mut k = 1usize;
        for f in 0..m.num_faces() {
            let c = centroid(m, f);
            let l = arm_length(conn, f);
            for arm in &arms {
                let d = arm[f];
                writeln!(w, "v {} {} {}", c[0], c[1], c[2]).map_err(io_err)?;
                writeln!(
                    w,
                    "v {} {} {}",
                    c[0] + l * d[0],
                    c[1] + l * d[1],
                    c[2] + l * d[2]
                )
                .map_err(io_err)?;
                writeln!(w, "l {} {}", k, k + 1).map_err(io_err)?;
                k += 2;
            }
        }
        Ok(())
    })?;
    Ok(())
}

fn write_png(
    path: &Path,
    m: &Embedded<SurfaceMesh>,
    conn: &Connection<'_>,
    field: &DirectionField,
    indices: &[i32],
) -> crate::CliResult<()> {
    let mut positions = m.positions().to_vec();
    let mut faces = FaceList::new();
    let mut colors = Vec::new();
    let kmax = indices
        .iter()
        .map(|k| k.unsigned_abs())
        .max()
        .unwrap_or(1)
        .max(1) as f64;
    for f in 0..m.num_faces() {
        faces.push(m.face_vertices(f));
        let mut c = [0.85, 0.85, 0.82];
        for &v in m.face_vertices(f) {
            let k = indices[v as usize];
            if k != 0 {
                let t = 0.4 + 0.6 * (k.unsigned_abs() as f64 / kmax);
                c = if k > 0 {
                    [1.0, 1.0 - 0.8 * t, 1.0 - 0.8 * t]
                } else {
                    [1.0 - 0.8 * t, 1.0 - 0.8 * t, 1.0]
                };
            }
        }
        colors.push(c);
    }
    // each arm as a thin triangle lifted slightly off the face
    for j in 0..field.n {
        let arm = field.vectors(conn, m.positions(), j)?;
        for f in 0..m.num_faces() {
            let c = centroid(m, f);
            let l = arm_length(conn, f) * 1.4;
            let d = arm[f];
            // the in-plane perpendicular of the arm: the direction a quarter turn further
            let q = conn.face_vector(
                m.positions(),
                f,
                field.angles[f]
                    + std::f64::consts::TAU * j as f64 / field.n as f64
                    + std::f64::consts::FRAC_PI_2,
            )?;
            let lift = {
                let vs = m.face_vertices(f);
                let p = m.positions();
                let a = p[vs[0] as usize];
                let b = p[vs[1] as usize];
                let cc = p[vs[2] as usize];
                let u = [b[0] - a[0], b[1] - a[1], b[2] - a[2]];
                let v = [cc[0] - a[0], cc[1] - a[1], cc[2] - a[2]];
                let n = [
                    u[1] * v[2] - u[2] * v[1],
                    u[2] * v[0] - u[0] * v[2],
                    u[0] * v[1] - u[1] * v[0],
                ];
                let nn = (n[0] * n[0] + n[1] * n[1] + n[2] * n[2]).sqrt().max(1e-300);
                let s = 0.05 * l / nn;
                [n[0] * s, n[1] * s, n[2] * s]
            };
            let w = 0.12 * l;
            let base = positions.len() as u32;
            positions.push([
                c[0] + lift[0] - w * q[0],
                c[1] + lift[1] - w * q[1],
                c[2] + lift[2] - w * q[2],
            ]);
            positions.push([
                c[0] + lift[0] + w * q[0],
                c[1] + lift[1] + w * q[1],
                c[2] + lift[2] + w * q[2],
            ]);
            positions.push([
                c[0] + lift[0] + l * d[0],
                c[1] + lift[1] + l * d[1],
                c[2] + lift[2] + l * d[2],
            ]);
            faces.push(&[base, base + 1, base + 2]);
            colors.push([0.1, 0.1, 0.1]);
        }
    }
    let data = MeshData::new(positions, faces);
    let style = stokes_viz::Style {
        edges: false,
        ..Default::default()
    };
    let img = stokes_viz::render(&data, Some(&colors), &style)?;
    stokes_complex::raster::write_image(path, &img, 8)?;
    Ok(())
}

/// Runs the command.
pub fn run(a: &CrossfieldArgs) -> crate::CliResult<()> {
    if a.n == 0 {
        return Err("--n must be at least 1".into());
    }
    if a.smoothest && a.singularities.is_some() {
        return Err("--smoothest and --singularities exclude each other".into());
    }
    if prescribed_or_aligned_on_vertices(a) {
        return Err(
            "--on vertices supports the plain smoothest field only (no --singularities, --aligned, --lines or --png)"
                .into(),
        );
    }
    if a.aligned && a.singularities.is_some() {
        return Err("--aligned and --singularities exclude each other".into());
    }
    if a.aligned && a.n % 2 != 0 {
        return Err(format!(
            "--aligned needs an even --n (principal directions are lines), got {}",
            a.n
        )
        .into());
    }
    let prescribed = a
        .singularities
        .as_deref()
        .map(parse_singularities)
        .transpose()?;
    if prescribed.is_some() && a.method == MethodArg::FlatMetric && a.n != 4 {
        return Err(format!(
            "--method flat-metric builds cross fields (n = 4); use --method trivial-connection for n = {}",
            a.n
        )
        .into());
    }
    let out = match (&a.out, &a.png) {
        (Some(o), _) => Some(o.clone()),
        (None, Some(_)) => None,
        (None, None) => Some(PathBuf::from("crossfield.ply")),
    };
    let out = out
        .map(|o| MeshOut::new("--out", &o, a.out_format, a.json))
        .transpose()?;
    if let Some(l) = &a.lines {
        if crate::stdio::is_dash(l) {
            crate::stdio::claim("--lines", a.json)?;
        }
    }
    let (surface, name) = match &a.mesh {
        Some(p) => {
            let (m, name) = crate::stdio::read_mesh(p, a.format)?;
            (m.to_surface()?, name)
        }
        None => (
            stokes_complex::generators::cube_sphere(12)?.0,
            "built-in cube sphere".to_string(),
        ),
    };
    let conn = Connection::from_embedding(&surface)?;
    let mesh = surface.complex();
    let chi = mesh.euler_characteristic();
    let start = Instant::now();
    if a.on == OnArg::Vertices {
        return run_vertices(a, out.as_ref(), &surface, &conn, &name, start);
    }
    let (field, method, extra) = match &prescribed {
        None if a.aligned => {
            let s = curvature_aligned_field(
                &conn,
                surface.positions(),
                &AlignedOptions {
                    n: a.n,
                    ..Default::default()
                },
            )?;
            (s.field, "aligned", json!({"lambda": s.lambda}))
        }
        None => {
            let s = smoothest_field(
                &conn,
                &SmoothestOptions {
                    n: a.n,
                    ..Default::default()
                },
            )?;
            (
                s.field,
                "smoothest",
                json!({"eigenvalue": s.eigenvalue, "iterations": s.iterations, "residual": s.residual}),
            )
        }
        Some(sing) => match a.method {
            MethodArg::FlatMetric => {
                let cf = flat_metric_cross_field(&conn, sing, &Default::default())?;
                (
                    cf.field,
                    "flat-metric",
                    json!({
                        "ricci_iterations": cf.ricci_iterations,
                        "curvature_error": cf.curvature_error,
                        "generator_holonomy": cf.generator_holonomy,
                        "max_misfit": cf.max_misfit,
                    }),
                )
            }
            MethodArg::TrivialConnection => {
                let tc = trivial_connection_any_genus(&conn, sing, a.n)?;
                let max_adj = tc.adjustment.iter().fold(0.0f64, |m, x| m.max(x.abs()));
                (
                    tc.field,
                    "trivial-connection",
                    json!({"max_adjustment": max_adj}),
                )
            }
        },
    };
    let seconds = start.elapsed().as_secs_f64();
    let indices = field.indices(&conn)?;
    let singular: Vec<Singularity> = field.singularities(&conn)?;
    let mut wrote = Vec::new();
    if let Some(o) = &out {
        let mut data = MeshData::from_surface(&surface);
        let v = field.vectors(&conn, surface.positions(), 0)?;
        data.face_attributes = vec![
            Attribute::new("field_x", v.iter().map(|x| x[0]).collect()),
            Attribute::new("field_y", v.iter().map(|x| x[1]).collect()),
            Attribute::new("field_z", v.iter().map(|x| x[2]).collect()),
            Attribute::new("field_angle", field.angles.clone()),
        ];
        data.vertex_attributes = vec![Attribute::new(
            "singularity_index",
            indices.iter().map(|&k| k as f64).collect(),
        )];
        o.write(&data)?;
        wrote.push(o.name());
    }
    if let Some(l) = &a.lines {
        write_lines(l, &surface, &conn, &field)?;
        wrote.push(if crate::stdio::is_dash(l) {
            crate::stdio::STDOUT_NAME.to_string()
        } else {
            l.display().to_string()
        });
    }
    if let Some(p) = &a.png {
        write_png(p, &surface, &conn, &field, &indices)?;
        wrote.push(p.display().to_string());
    }
    let list: Vec<_> = singular
        .iter()
        .map(|s| json!({"vertex": s.vertex, "index": s.index}))
        .collect();
    let sum: i64 = singular.iter().map(|s| s.index as i64).sum();
    let n_chi = a.n as i64 * chi;
    if a.json {
        println!(
            "{}",
            json!({
                "input": name,
                "method": method,
                "n": a.n,
                "vertices": mesh.num_vertices(),
                "faces": mesh.num_faces(),
                "euler_characteristic": chi,
                "singularities": list,
                "index_sum": sum,
                "n_chi": n_chi,
                "index_sum_is_n_chi": sum == n_chi,
                "boundary": has_boundary(mesh),
                "details": extra,
                "seconds": seconds,
                "wrote": wrote,
            })
        );
    } else {
        crate::say!(
            "{name}: {} vertices, {} faces, χ = {chi}; {method} {}-direction field in {:.3} s",
            mesh.num_vertices(),
            mesh.num_faces(),
            a.n,
            seconds
        );
        let shown: Vec<String> = singular
            .iter()
            .map(|s| format!("{}:{}", s.vertex, s.index))
            .collect();
        crate::say!(
            "singularities (vertex:index in 1/{} turns, {}): {}",
            a.n,
            index_sum_text(sum, n_chi, has_boundary(mesh)),
            shown.join(",")
        );
        for w in &wrote {
            crate::note!("wrote {w}");
        }
    }
    Ok(())
}

/// Whether the mesh has a boundary edge.
fn has_boundary(mesh: &SurfaceMesh) -> bool {
    (0..mesh.num_edges()).any(|e| mesh.is_boundary_edge(e))
}

/// "sum S = nχ" when Poincaré–Hopf holds for the indices found, else the two numbers and
/// why they may differ (on a surface with boundary the interior indices need not sum to nχ).
fn index_sum_text(sum: i64, n_chi: i64, boundary: bool) -> String {
    if sum == n_chi {
        format!("sum {sum} = nχ")
    } else if boundary {
        format!("sum {sum} ≠ nχ = {n_chi}: the surface has a boundary")
    } else {
        format!("sum {sum} ≠ nχ = {n_chi}")
    }
}

fn prescribed_or_aligned_on_vertices(a: &CrossfieldArgs) -> bool {
    a.on == OnArg::Vertices
        && (a.singularities.is_some() || a.aligned || a.lines.is_some() || a.png.is_some())
}

/// `--on vertices`: the smoothest vertex field, its face singularities, and a PLY.
fn run_vertices(
    a: &CrossfieldArgs,
    out: Option<&MeshOut>,
    surface: &Embedded<SurfaceMesh>,
    conn: &Connection<'_>,
    name: &str,
    start: Instant,
) -> crate::CliResult<()> {
    let mesh = surface.complex();
    let chi = mesh.euler_characteristic();
    let s = smoothest_vertex_field(
        conn,
        &SmoothestOptions {
            n: a.n,
            ..Default::default()
        },
    )?;
    let seconds = start.elapsed().as_secs_f64();
    let indices = s.field.indices(conn)?;
    let singular = s.field.singularities(conn)?;
    // --on vertices refuses --png, so out is always given (or crossfield.ply)
    let out = out.ok_or("--on vertices writes a PLY: give --out")?;
    let mut data = MeshData::from_surface(surface);
    data.vertex_attributes = vec![Attribute::new("field_angle", s.field.angles.clone())];
    data.face_attributes = vec![Attribute::new(
        "singularity_index",
        indices.iter().map(|&k| k as f64).collect(),
    )];
    out.write(&data)?;
    let sum: i64 = singular.iter().map(|s| s.index as i64).sum();
    let n_chi = a.n as i64 * chi;
    if a.json {
        let list: Vec<_> = singular
            .iter()
            .map(|s| json!({"face": s.face, "index": s.index}))
            .collect();
        println!(
            "{}",
            json!({
                "input": name,
                "method": "smoothest",
                "on": "vertices",
                "n": a.n,
                "vertices": mesh.num_vertices(),
                "faces": mesh.num_faces(),
                "euler_characteristic": chi,
                "singularities": list,
                "index_sum": sum,
                "n_chi": n_chi,
                "index_sum_is_n_chi": sum == n_chi,
                "boundary": has_boundary(mesh),
                "details": {"eigenvalue": s.eigenvalue, "iterations": s.iterations},
                "seconds": seconds,
                "wrote": [out.name()],
            })
        );
    } else {
        crate::say!(
            "{name}: {} vertices, {} faces, χ = {chi}; smoothest {}-direction vertex field in {:.3} s",
            mesh.num_vertices(),
            mesh.num_faces(),
            a.n,
            seconds
        );
        let shown: Vec<String> = singular
            .iter()
            .map(|s| format!("{}:{}", s.face, s.index))
            .collect();
        crate::say!(
            "singular faces (face:index in 1/{} turns, {}): {}",
            a.n,
            index_sum_text(sum, n_chi, has_boundary(mesh)),
            shown.join(",")
        );
        crate::note!("wrote {}", out.name());
    }
    Ok(())
}
