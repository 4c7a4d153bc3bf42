//! `--dual intrinsic-delaunay` from the command line, on a mesh whose circumcentric ⋆₁ has
//! thousands of negative entries: harmonic forms, spectra, mesh AT and segmentation, each
//! naming the dual it used in a top-level `dual` key of its JSON.

use serde_json::Value;
use std::f64::consts::TAU;
use std::path::PathBuf;
use std::process::{Command, Output};
use stokes_complex::{Embedded, SurfaceMesh, generators, io};

fn stokes(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_stokes"))
        .args(args)
        .output()
        .expect("run stokes")
}

fn json(args: &[&str]) -> Value {
    let out = stokes(args);
    assert!(
        out.status.success(),
        "stokes {args:?} failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).expect("one JSON object")
}

fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("stokes-cli-idt-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d.join(name)
}

/// The torus(1, 0.4) with `m × n` samples whose (u, v) are moved by up to 30 % of the spacing
/// (a 64-bit LCG, seed 7): about a sixth of the circumcentric ⋆₁ entries negative.
fn irregular_torus(m: usize, n: usize) -> Embedded<SurfaceMesh> {
    let jitter = 0.3;
    let mut state: u64 = 7;
    let mut next = || {
        state = state
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        ((state >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0
    };
    let mut pos = Vec::with_capacity(m * n);
    for i in 0..m {
        for j in 0..n {
            let u = TAU * (i as f64 + jitter * next()) / m as f64;
            let v = TAU * (j as f64 + jitter * next()) / n as f64;
            let rho = 1.0 + 0.4 * v.cos();
            pos.push([rho * u.cos(), rho * u.sin(), 0.4 * v.sin()]);
        }
    }
    let (mesh, _) = generators::torus(1.0, 0.4, m, n).unwrap().into_parts();
    Embedded::new(mesh, pos).unwrap()
}

/// The irregular torus written as OBJ, with its number of negative circumcentric weights.
fn torus_file(name: &str, m: usize, n: usize) -> (PathBuf, usize) {
    let t = irregular_torus(m, n);
    let calc = stokes_dec::Calculus::<_, stokes_dec::Dim2>::new(&t).unwrap();
    let star = calc.star::<stokes_dec::D1>().unwrap();
    let negatives = star
        .matrix()
        .diagonal()
        .unwrap()
        .iter()
        .filter(|&&w| w < 0.0)
        .count();
    let path = tmp(name);
    io::write_mesh(&path, &io::MeshData::from_surface(&t)).unwrap();
    (path, negatives)
}

#[test]
fn harmonic_forms_are_closed_and_coclosed() {
    let (path, negatives) = torus_file("harmonic.obj", 60, 30);
    assert!(negatives >= 300, "{negatives} negative weights");
    let p = path.to_str().unwrap();
    let v = json(&[
        "harmonic",
        "--mesh",
        p,
        "--dual",
        "intrinsic-delaunay",
        "--json",
    ]);
    assert_eq!(v["dual"], "intrinsic-delaunay", "{v}");
    assert_eq!(v["count"], 2, "{v}");
    assert!(v["closed_residual"].as_f64().unwrap() < 1e-8, "{v}");
    assert!(v["coclosed_residual"].as_f64().unwrap() < 1e-8, "{v}");
    // without --dual the key names the dual that worked
    let d = json(&["harmonic", "--mesh", p, "--json"]);
    assert!(
        d["dual"] == "circumcentric" || d["dual"] == "barycentric",
        "{d}"
    );
}

#[test]
fn spectra_match_the_smooth_torus_and_name_their_dual() {
    let (path, _) = torus_file("spectrum.obj", 60, 30);
    let p = path.to_str().unwrap();
    let v = json(&[
        "spectrum",
        "--mesh",
        p,
        "--dual",
        "intrinsic-delaunay",
        "--k",
        "6",
        "--json",
    ]);
    assert_eq!(v["dual"], "intrinsic-delaunay", "{v}");
    assert!(v["max_residual"].as_f64().unwrap() < 1e-6, "{v}");
    assert_eq!(v["kernel_dimension"], 1, "{v}");
    // the reference: a regular torus of the same surface, well shaped, circumcentric
    let regular = tmp("regular.obj");
    let t = generators::torus(1.0, 0.4, 60, 30).unwrap();
    io::write_mesh(&regular, &io::MeshData::from_surface(&t)).unwrap();
    let r = json(&[
        "spectrum",
        "--mesh",
        regular.to_str().unwrap(),
        "--dual",
        "circumcentric",
        "--k",
        "6",
        "--json",
    ]);
    let (a, b) = (
        v["eigenvalues"].as_array().unwrap(),
        r["eigenvalues"].as_array().unwrap(),
    );
    for j in 1..6 {
        let (x, y) = (a[j].as_f64().unwrap(), b[j].as_f64().unwrap());
        assert!((x - y).abs() < 0.05 * y, "λ{j}: {x} vs {y}");
    }
    // 1-forms: the stars on the input's edges are positive, the kernel is H¹ (b₁ = 2)
    let w = json(&[
        "spectrum",
        "--mesh",
        p,
        "--dual",
        "intrinsic-delaunay",
        "--degree",
        "1",
        "--k",
        "4",
        "--json",
    ]);
    assert_eq!(w["dual"], "intrinsic-delaunay", "{w}");
    assert_eq!(w["kernel_dimension"], 2, "{w}");
    assert!(w["max_residual"].as_f64().unwrap() < 1e-6, "{w}");
    // no vertex weights: the weighted dual is refused, not replaced
    let out = stokes(&["spectrum", "--mesh", p, "--dual", "weighted"]);
    assert!(!out.status.success());
}

/// The mean angle (degrees) between each face normal of `mesh` and the nearest axis.
fn mean_cube_normal_error(mesh: &io::MeshData) -> f64 {
    let mut total = 0.0;
    for f in mesh.faces.iter() {
        let p = [0, 1, 2].map(|i| mesh.positions[f[i] as usize]);
        let u = [p[1][0] - p[0][0], p[1][1] - p[0][1], p[1][2] - p[0][2]];
        let w = [p[2][0] - p[0][0], p[2][1] - p[0][1], p[2][2] - p[0][2]];
        let n = [
            u[1] * w[2] - u[2] * w[1],
            u[2] * w[0] - u[0] * w[2],
            u[0] * w[1] - u[1] * w[0],
        ];
        let len = (n[0] * n[0] + n[1] * n[1] + n[2] * n[2]).sqrt();
        let c = n.iter().fold(0.0f64, |m, x| m.max(x.abs())) / len;
        total += c.min(1.0).acos().to_degrees();
    }
    total / mesh.faces.len() as f64
}

#[test]
fn mesh_denoise_and_segment_with_the_intrinsic_delaunay_dual() {
    let mut errors = Vec::new();
    for dual in ["barycentric", "intrinsic-delaunay"] {
        let out = tmp(&format!("cube-{dual}.obj"));
        let v = json(&[
            "mesh-denoise",
            "--dual",
            dual,
            "--out",
            out.to_str().unwrap(),
            "--json",
        ]);
        assert_eq!(v["dual"], dual, "{v}");
        let m = io::read_mesh(&out).unwrap();
        assert_eq!(m.faces.len(), 3072);
        errors.push(mean_cube_normal_error(&m));
    }
    println!(
        "mean normal error: barycentric {:.3}°, intrinsic Delaunay {:.3}°",
        errors[0], errors[1]
    );
    assert!(errors[1] < 0.3 && errors[0] < 0.3, "{errors:?}");
    let denoised = tmp("cube-intrinsic-delaunay.obj");
    let s = json(&[
        "segment",
        "--mesh",
        denoised.to_str().unwrap(),
        "--dual",
        "intrinsic-delaunay",
        "--out",
        tmp("labels.ply").to_str().unwrap(),
        "--json",
    ]);
    assert_eq!(s["dual"], "intrinsic-delaunay", "{s}");
    assert_eq!(s["regions"], 6, "{s}");
    // the irregular torus: circumcentric refused (negative ⋆₁), intrinsic Delaunay runs
    let (torus, _) = torus_file("denoise-torus.obj", 40, 20);
    let t = torus.to_str().unwrap();
    let bad = stokes(&[
        "mesh-denoise",
        "--mesh",
        t,
        "--dual",
        "circumcentric",
        "--out",
        tmp("x.obj").to_str().unwrap(),
    ]);
    assert!(!bad.status.success());
    let v = json(&[
        "mesh-denoise",
        "--mesh",
        t,
        "--dual",
        "intrinsic-delaunay",
        "--out",
        tmp("torus-out.obj").to_str().unwrap(),
        "--json",
    ]);
    assert_eq!(v["dual"], "intrinsic-delaunay", "{v}");
    let inpaint = json(&[
        "mesh-inpaint",
        "--dual",
        "intrinsic-delaunay",
        "--out",
        tmp("inpaint.obj").to_str().unwrap(),
        "--json",
    ]);
    assert_eq!(inpaint["dual"], "intrinsic-delaunay", "{inpaint}");
}
