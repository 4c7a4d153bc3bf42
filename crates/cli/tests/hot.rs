//! `--dual hot`: the Hodge-optimised power dual from the command line.

use serde_json::Value;
use std::f64::consts::TAU;
use std::path::PathBuf;
use std::process::{Command, Output};
use stokes_complex::{Embedded, generators, io};

fn stokes(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_stokes"))
        .args(args)
        .output()
        .expect("run stokes")
}

fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("stokes-cli-hot-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d.join(name)
}

/// The torus(1, 0.4) with 100 × 50 samples whose (u, v) are moved by up to 30 % of the spacing
/// (a 64-bit LCG, seed 7): 10,000 triangles on the smooth torus, about a sixth of the
/// cotangent weights negative.
fn irregular_torus() -> Embedded<stokes_complex::SurfaceMesh> {
    let (m, n, jitter) = (100, 50, 0.3);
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

/// The diagonal of a Matrix Market file written by `stokes operator` (coordinate, 1-based).
fn read_diagonal(path: &PathBuf) -> Vec<f64> {
    let text = std::fs::read_to_string(path).unwrap();
    let mut lines = text.lines().filter(|l| !l.starts_with('%'));
    let size: Vec<usize> = lines
        .next()
        .unwrap()
        .split_whitespace()
        .map(|x| x.parse().unwrap())
        .collect();
    assert_eq!(size[0], size[1], "square");
    let mut diag = vec![0.0; size[0]];
    let mut entries = 0;
    for l in lines {
        let t: Vec<&str> = l.split_whitespace().collect();
        let (i, j): (usize, usize) = (t[0].parse().unwrap(), t[1].parse().unwrap());
        assert_eq!(i, j, "a Hodge star is diagonal");
        diag[i - 1] += t[2].parse::<f64>().unwrap();
        entries += 1;
    }
    assert_eq!(entries, size[2]);
    diag
}

fn star1(mesh: &str, dual: &str) -> (Vec<f64>, Value) {
    let out = tmp(&format!("star1-{dual}.mtx"));
    let o = stokes(&[
        "operator",
        "--mesh",
        mesh,
        "--op",
        "star1",
        "--dual",
        dual,
        "--out",
        out.to_str().unwrap(),
        "--json",
    ]);
    assert!(
        o.status.success(),
        "{dual}: {}",
        String::from_utf8_lossy(&o.stderr)
    );
    let v: Value = serde_json::from_slice(&o.stdout).expect("one JSON object");
    (read_diagonal(&out), v)
}

#[test]
fn operator_star1_dual_hot_has_far_fewer_negative_entries() {
    let path = tmp("irregular-torus.obj");
    io::write_mesh(&path, &io::MeshData::from_surface(&irregular_torus())).unwrap();
    let mesh = path.to_str().unwrap();
    let (circ, _) = star1(mesh, "circumcentric");
    let (hot, v) = star1(mesh, "hot");
    assert_eq!(circ.len(), 15_000);
    assert_eq!(hot.len(), 15_000);
    let negatives = |s: &[f64]| s.iter().filter(|&&x| x < 0.0).count();
    let (before, after) = (negatives(&circ), negatives(&hot));
    println!("--dual circumcentric: {before} negative ⋆₁ entries, --dual hot: {after}; {v}");
    // measured 2532 → 859 (the library test's figures)
    assert!((2400..2700).contains(&before), "{before}");
    assert!(2 * after < before, "{before} → {after}");
    assert_eq!(v["dual"], "hot");
    let h = &v["hot"];
    assert_eq!(h["negative_star1_before"], before);
    assert_eq!(h["negative_star1_after"], after);
    assert_eq!(h["converged"], true);
    assert_eq!(h["circumcircle_bound"], true);
    // and the matrix really is a different star (not the circumcentric one relabelled)
    assert!(
        hot.iter()
            .zip(&circ)
            .filter(|(a, b)| (*a - *b).abs() > 1e-6)
            .count()
            > 1000
    );
}

#[test]
fn dual_hot_removes_every_negative_entry_where_it_can_and_refuses_what_it_cannot_do() {
    // a jittered planar grid: positivity is feasible, nothing is left negative
    let (mesh, pos) = generators::grid(20, 20, 1.0, 1.0).unwrap().into_parts();
    let mut state: u64 = 3;
    let pos: Vec<[f64; 3]> = pos
        .iter()
        .map(|p| {
            let interior = p[0] > 0.0 && p[0] < 1.0 && p[1] > 0.0 && p[1] < 1.0;
            let mut r = || {
                state = state.wrapping_mul(6364136223846793005).wrapping_add(1);
                ((state >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0
            };
            let (dx, dy) = (r(), r());
            if interior {
                [p[0] + 0.015 * dx, p[1] + 0.015 * dy, 0.0]
            } else {
                *p
            }
        })
        .collect();
    let grid = tmp("jittered-grid.obj");
    let surface = Embedded::new(mesh, pos).unwrap();
    io::write_mesh(&grid, &io::MeshData::from_surface(&surface)).unwrap();
    let (circ, _) = star1(grid.to_str().unwrap(), "circumcentric");
    let (hot, v) = star1(grid.to_str().unwrap(), "hot");
    assert!(circ.iter().filter(|&&x| x < -1e-9).count() > 50);
    assert_eq!(v["hot"]["negative_star1_after"], 0, "{v}");
    assert_eq!(v["hot"]["circumcircle_bound"], false);
    assert!(hot.iter().all(|&x| x > 0.0));
    // the note on stderr without --json
    let out = tmp("S-hot.mtx");
    let o = stokes(&[
        "operator",
        "--builtin",
        "sphere",
        "--op",
        "star1",
        "--dual",
        "hot",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success());
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert!(
        stderr.contains("Hodge-optimised weights: negative ⋆₁ entries 0 → 0"),
        "{stderr}"
    );
    // tetrahedra and voxels: one line, exit 1, nothing written
    for builtin in ["cube-tets", "voxel-ball"] {
        let out = tmp(&format!("refused-{builtin}.mtx"));
        let o = stokes(&[
            "operator",
            "--builtin",
            builtin,
            "--op",
            "star1",
            "--dual",
            "hot",
            "--out",
            out.to_str().unwrap(),
        ]);
        assert_eq!(o.status.code(), Some(1), "{builtin}");
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(err.trim_end().lines().count(), 1, "{err}");
        assert!(
            err.contains("--dual hot needs a triangle surface mesh"),
            "{err}"
        );
        assert!(!out.exists());
    }
}

#[test]
fn the_gallery_draws_the_helmholtz_hodge_parts_and_the_edit() {
    let dir = tmp("gallery");
    let out = stokes(&["gallery", "--small", "--out", dir.to_str().unwrap()]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{err}");
    let stdout = String::from_utf8_lossy(&out.stdout);
    for name in ["helmholtz-hodge.png", "helmholtz-hodge-editing.png"] {
        let p = dir.join(name);
        assert!(
            stdout.contains(&p.display().to_string()),
            "{name} not printed"
        );
        let img = stokes_complex::raster::read_image(&p).unwrap();
        assert!(img.width() >= 48 && img.height() >= 48, "{name}");
    }
    // the note: orthogonality and reconstruction to rounding, and the edited periods
    let line = err
        .lines()
        .find(|l| l.contains("⋆₁-orthogonality"))
        .unwrap_or_else(|| panic!("no Helmholtz–Hodge line in {err}"));
    let number = |after: &str| -> f64 {
        line.split(after)
            .nth(1)
            .and_then(|t| t.split([',', ';', ' ']).find(|x| !x.is_empty()))
            .and_then(|t| t.parse().ok())
            .unwrap_or_else(|| panic!("no number after {after:?} in {line}"))
    };
    assert!(number("⋆₁-orthogonality ") < 1e-13, "{line}");
    assert!(number("reconstruction ") < 1e-13, "{line}");
    // (a′, b′) = (−0.8, 1): ∮h′ = 2π(−0.8) and 2π·0.7/√(4 − 0.49) on the two loops, in
    // some order and orientation
    let primed = line.split("∮h′ = (").nth(1).unwrap();
    let mut p: Vec<f64> = primed
        .trim_end_matches(')')
        .split(", ")
        .map(|x| x.parse::<f64>().unwrap().abs())
        .collect();
    p.sort_by(f64::total_cmp);
    let tube = std::f64::consts::TAU * 0.7 / (4.0f64 - 0.49).sqrt();
    assert!(
        (p[0] - tube).abs() < 2e-3 && (p[1] - 0.8 * std::f64::consts::TAU).abs() < 2e-3,
        "{line}"
    );
}
