//! Feature-preserving denoising of a triangle mesh by Ambrosio–Tortorelli on its face
//! normals (Bonneel, Coeurjolly, Gueth, Lachaud 2018): a unit cube meshed with 12 × 12 squares per
//! side, Gaussian vertex noise of σ = 1% of the side; then rounds of
//!
//!   AT^{2,0} on g = the face normals (u a piecewise smooth normal field, v low on the
//!   creases), vertices moved to fit the planes of n = u/|u| (Sun et al. 2007),
//!
//! until the vertices stop moving. Prints every round, and against the clean cube: the mean
//! face-normal error, the worst deviation of the dihedral angles at the cube's 12 edges from
//! 90°, the RMS distance of the vertices to the cube's surface, and how well v marks the
//! creases (the fraction of crease edges with v < ½, and of the edges with no endpoint on a
//! crease).
//! Writes `mesh_denoise_noisy.obj` and `mesh_denoise_out.ply` (v as vertex colour, red on the
//! creases) into the directory given as the first argument (default: the temporary
//! directory).
//!
//! Run: `cargo run --release --example mesh_denoise [OUT_DIR]`

use stokes::complex::io::{MeshData, write_mesh};
use stokes::complex::{FaceList, NONE, SurfaceMesh};
use stokes::phasefield::mesh::{
    MeshEvent, MeshOptions, add_vertex_noise, cube_mesh, denoise_mesh, face_normals,
    mean_angle_deg, triangles,
};

fn angle_deg(a: [f64; 3], b: [f64; 3]) -> f64 {
    let d = (a[0] * b[0] + a[1] * b[1] + a[2] * b[2]).clamp(-1.0, 1.0);
    d.acos().to_degrees()
}

/// The distance of p to the surface of the unit cube [0, 1]³.
fn distance_to_cube(p: [f64; 3]) -> f64 {
    let inside = p.iter().all(|&x| (0.0..=1.0).contains(&x));
    if inside {
        p.iter()
            .map(|&x| x.min(1.0 - x))
            .fold(f64::INFINITY, f64::min)
    } else {
        p.iter()
            .map(|&x| (x - x.clamp(0.0, 1.0)).powi(2))
            .sum::<f64>()
            .sqrt()
    }
}

/// The two faces of every interior edge.
fn edge_faces(mesh: &SurfaceMesh) -> Vec<Option<(usize, usize)>> {
    (0..mesh.num_edges())
        .map(|e| {
            let h = mesh.edge_halfedge(e);
            let t = mesh.twin(h);
            (t != NONE).then(|| (mesh.face(h), mesh.face(t as usize)))
        })
        .collect()
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let dir = std::env::args()
        .nth(1)
        .map(std::path::PathBuf::from)
        .unwrap_or_else(std::env::temp_dir);
    let clean = cube_mesh(12)?;
    let sigma = 0.01;
    let noisy = add_vertex_noise(&clean, sigma, 1)?;
    let sm = clean.complex();
    let tris = triangles(sm)?;
    let (n_clean, _) = face_normals(&tris, clean.positions())?;
    let (n_noisy, _) = face_normals(&tris, noisy.positions())?;
    println!(
        "cube, 12 squares per side: {} vertices, {} faces; vertex noise σ = {sigma} (side 1)",
        sm.num_vertices(),
        tris.len()
    );
    let t = std::time::Instant::now();
    let r = denoise_mesh(&noisy, &MeshOptions::default(), |e| {
        if let MeshEvent::Round(rec) = e {
            println!(
                "  round {}: {} AT alternations, largest vertex move {:.4} mean edge lengths",
                rec.round, rec.alternations, rec.max_move
            );
        }
    })?;
    println!(
        "{} rounds in {:.2} s",
        r.iterations,
        t.elapsed().as_secs_f64()
    );
    let (n_out, _) = face_normals(&tris, &r.positions)?;

    let ef = edge_faces(sm);
    let crease: Vec<bool> = ef
        .iter()
        .map(|p| p.is_some_and(|(f, g)| angle_deg(n_clean[f], n_clean[g]) > 45.0))
        .collect();
    let dihedral = |n: &[[f64; 3]]| -> f64 {
        ef.iter()
            .zip(&crease)
            .filter(|(_, c)| **c)
            .filter_map(|(p, _)| *p)
            .map(|(f, g)| (angle_deg(n[f], n[g]) - 90.0).abs())
            .fold(0.0, f64::max)
    };
    let rms = |x: &[[f64; 3]]| -> f64 {
        (x.iter().map(|&p| distance_to_cube(p).powi(2)).sum::<f64>() / x.len() as f64).sqrt()
    };
    println!("{:>28} {:>10} {:>10}", "", "noisy", "denoised");
    println!(
        "{:>28} {:>9.3}° {:>9.3}°",
        "mean face-normal error",
        mean_angle_deg(&n_noisy, &n_clean),
        mean_angle_deg(&n_out, &n_clean)
    );
    println!(
        "{:>28} {:>9.3}° {:>9.3}°",
        "max |dihedral − 90°| (edges)",
        dihedral(&n_noisy),
        dihedral(&n_out)
    );
    println!(
        "{:>28} {:>10.5} {:>10.5}",
        "RMS distance to the cube",
        rms(noisy.positions()),
        rms(&r.positions)
    );
    // crease vertices, and the edges with no endpoint on a crease (the flat interior)
    let mut on_crease = vec![false; sm.num_vertices()];
    for e in (0..sm.num_edges()).filter(|&e| crease[e]) {
        for v in sm.edge_vertices(e) {
            on_crease[v as usize] = true;
        }
    }
    let (mut on, mut n_on, mut off, mut n_off) = (0usize, 0usize, 0usize, 0usize);
    for e in 0..sm.num_edges() {
        let [a, b] = sm.edge_vertices(e).map(|v| v as usize);
        let low = 0.5 * (r.v[a] + r.v[b]) < 0.5;
        if crease[e] {
            n_on += 1;
            on += usize::from(low);
        } else if !on_crease[a] && !on_crease[b] {
            n_off += 1;
            off += usize::from(low);
        }
    }
    println!(
        "v < ½ on {on} of {n_on} crease edges ({:.1}%), on {off} of {n_off} edges off the creases ({:.1}%)",
        100.0 * on as f64 / n_on as f64,
        100.0 * off as f64 / n_off as f64
    );

    let faces =
        FaceList::from_triangles(&tris.iter().map(|t| t.map(|v| v as u32)).collect::<Vec<_>>());
    let p_noisy = dir.join("mesh_denoise_noisy.obj");
    write_mesh(
        &p_noisy,
        &MeshData::new(noisy.positions().to_vec(), faces.clone()),
    )?;
    let mut out = MeshData::new(r.positions.clone(), faces);
    out.vertex_colors = Some(
        r.v.iter()
            .map(|&v| {
                let v = v.clamp(0.0, 1.0);
                [255, (255.0 * v) as u8, (255.0 * v) as u8]
            })
            .collect(),
    );
    let p_out = dir.join("mesh_denoise_out.ply");
    write_mesh(&p_out, &out)?;
    println!("wrote {} and {}", p_noisy.display(), p_out.display());
    Ok(())
}
