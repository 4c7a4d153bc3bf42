//! The `stokes` binary as a user runs it.

use serde_json::Value;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use stokes_complex::io;

fn stokes(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_stokes"))
        .args(args)
        .output()
        .expect("run stokes")
}

fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("stokes-cli-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d.join(name)
}

fn json(args: &[&str]) -> Value {
    let out = stokes(args);
    assert!(
        out.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).expect("stdout is exactly one JSON object")
}

/// Fails with exit status 1 and exactly one line on stderr, nothing on stdout.
fn fails(args: &[&str]) -> String {
    let out = stokes(args);
    assert_eq!(out.status.code(), Some(1), "{args:?} should fail");
    assert!(out.stdout.is_empty());
    let err = String::from_utf8_lossy(&out.stderr).to_string();
    assert_eq!(err.trim_end().lines().count(), 1, "one line: {err}");
    err
}

#[test]
fn info_on_the_builtin_torus() {
    let out = stokes(&["info"]);
    assert!(out.status.success());
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(text.contains("euler characteristic: 0"), "{text}");
    assert!(text.contains("orientable: yes"));
    let v = json(&["info", "--json"]);
    for key in [
        "cells",
        "euler_characteristic",
        "orientable",
        "manifold",
        "components",
        "boundary_loops",
    ] {
        assert!(v.get(key).is_some(), "missing {key}");
    }
    assert_eq!(v["cells"], serde_json::json!([512, 1536, 1024]));
}

#[test]
fn builtins_have_their_invariants() {
    // (name, χ, orientable, boundary loops)
    let cases = [
        ("sphere", 2, true, 0),
        ("klein-bottle", 0, false, 0),
        ("projective-plane", 1, false, 0),
        ("mobius", 0, false, 1),
        ("disk", 1, true, 1),
        ("annulus", 0, true, 2),
        ("genus2", -2, true, 0),
    ];
    for (name, chi, orientable, loops) in cases {
        let v = json(&["info", "--builtin", name, "--json"]);
        assert_eq!(v["euler_characteristic"], chi, "{name}");
        assert_eq!(v["orientable"], orientable, "{name}");
        assert_eq!(v["boundary_loops"], loops, "{name}");
        assert_eq!(v["manifold"], true, "{name}");
    }
    let v = json(&["info", "--builtin", "cube-tets", "--json"]);
    assert_eq!(v["euler_characteristic"], 1);
    assert_eq!(v["dimension"], 3);
    fails(&["info", "--builtin", "teapot"]);
}

#[test]
fn dirty_meshes_are_reported_not_fatal() {
    let p = tmp("dirty.obj");
    // three faces on edge (1,2), and an unreferenced vertex 6
    std::fs::write(
        &p,
        "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nv 1 1 1\nv 2 2 2\nv 9 9 9\nf 1 2 3\nf 2 3 4\nf 3 2 5\nf 1 4 6\n",
    )
    .unwrap();
    let v = json(&["info", "--mesh", p.to_str().unwrap(), "--json"]);
    assert_eq!(v["manifold"], false);
    assert_eq!(v["unreferenced_vertices"], 1);
    let problems = v["problems"].as_array().unwrap();
    assert!(
        problems
            .iter()
            .any(|p| p.as_str().unwrap().contains("non-manifold edge (1, 2)"))
    );
    // a command that needs a surface would refuse it; info exits 0
    let p2 = tmp("flipped.obj");
    std::fs::write(
        &p2,
        "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3\nf 1 4 3\n",
    )
    .unwrap();
    let v = json(&["info", "--mesh", p2.to_str().unwrap(), "--json"]);
    assert_eq!(v["manifold"], false);
    assert_eq!(v["consistently_oriented"], false);
}

#[test]
fn bad_files_fail_with_one_line() {
    let cases: [(&str, &[u8]); 6] = [
        ("trunc.ply", b"ply\nformat binary_little_endian 1.0\nelement vertex 1000000000\nproperty float x\nproperty float y\nproperty float z\nend_header\n\x00\x00"),
        ("garbage.obj", b"v 0 0 zero\n"),
        ("range.obj", b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4\n"),
        ("nan.off", b"OFF\n3 1 0\n0 0 0\n1 0 nan\n0 1 0\n3 0 1 2\n"),
        ("empty.obj", b""),
        ("repeat.obj", b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nf 2 3 1\n"),
    ];
    for (name, bytes) in cases {
        let p = tmp(name);
        std::fs::write(&p, bytes).unwrap();
        let err = fails(&["info", "--mesh", p.to_str().unwrap()]);
        assert!(err.starts_with("stokes: error:"), "{name}: {err}");
    }
    fails(&["info", "--mesh", "/nonexistent/file.obj"]);
    fails(&["info", "--mesh", "model.xyz"]);
}

#[test]
fn convert_round_trips_and_never_leaves_half_files() {
    let src = tmp("torus.obj");
    let m = io::MeshData::from_surface(&stokes_complex::generators::torus(1.0, 0.3, 7, 5).unwrap());
    io::write_mesh(&src, &m).unwrap();
    let mut prev = src.clone();
    for ext in ["ply", "off", "mesh", "obj"] {
        let next = tmp(&format!("torus-conv.{ext}"));
        let out = stokes(&[
            "convert",
            "--mesh",
            prev.to_str().unwrap(),
            "--out",
            next.to_str().unwrap(),
        ]);
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        let back = io::read_mesh(&next).unwrap();
        assert_eq!(back.faces, m.faces, "{ext}");
        for (a, b) in back.positions.iter().zip(&m.positions) {
            for i in 0..3 {
                assert_eq!(a[i].to_bits(), b[i].to_bits(), "{ext}");
            }
        }
        prev = next;
    }
    let ascii = tmp("torus-ascii.ply");
    let out = stokes(&[
        "convert",
        "--mesh",
        src.to_str().unwrap(),
        "--out",
        ascii.to_str().unwrap(),
        "--ascii",
    ]);
    assert!(out.status.success());
    assert!(
        std::fs::read(&ascii)
            .unwrap()
            .starts_with(b"ply\nformat ascii 1.0")
    );
    // an unknown output format fails and writes nothing
    let bad = tmp("torus.xyz");
    fails(&[
        "convert",
        "--mesh",
        src.to_str().unwrap(),
        "--out",
        bad.to_str().unwrap(),
    ]);
    assert!(!bad.exists());
    // a directory that does not exist
    fails(&[
        "convert",
        "--mesh",
        src.to_str().unwrap(),
        "--out",
        "/nonexistent/dir/x.obj",
    ]);
    let dir = src.parent().unwrap();
    let leftovers: Vec<_> = std::fs::read_dir(dir)
        .unwrap()
        .filter_map(|e| e.ok())
        .filter(|e| e.file_name().to_string_lossy().contains(".tmp"))
        .collect();
    assert!(leftovers.is_empty(), "temporary files left: {leftovers:?}");
}

#[test]
fn images_and_volumes() {
    let p = tmp("img.png");
    let img =
        stokes_complex::Image::new(5, 3, 1, (0..15).map(|i| i as f64 / 15.0).collect()).unwrap();
    stokes_complex::raster::write_image(&p, &img, 8).unwrap();
    let v = json(&["info", "--image", p.to_str().unwrap(), "--json"]);
    assert_eq!(v["cells"], serde_json::json!([24, 38, 15]));
    assert_eq!(v["euler_characteristic"], 1);
    assert_eq!(v["boundary_loops"], 1);

    let vol = io::vol::GrayVolume::from_binary(
        &stokes_complex::generators::voxel_torus(16, 0.6, 0.25).unwrap(),
    );
    let vp = tmp("torus.vol");
    io::vol::write_volume(&vp, &vol).unwrap();
    let v = json(&["info", "--volume", vp.to_str().unwrap(), "--json"]);
    assert_eq!(v["euler_characteristic"], 0);
    assert_eq!(v["surface"]["euler_characteristic"], 0);
    assert_eq!(v["surface"]["boundary_loops"], 0);

    // a directory of PNG slices: a 4×4×3 block
    let dir = tmp("slices");
    std::fs::create_dir_all(&dir).unwrap();
    for z in 0..3 {
        let s = stokes_complex::Image::new(4, 4, 1, vec![1.0; 16]).unwrap();
        stokes_complex::raster::write_image(&dir.join(format!("s{z}.png")), &s, 8).unwrap();
    }
    let v = json(&["info", "--volume", dir.to_str().unwrap(), "--json"]);
    assert_eq!(v["voxels"], 48);
    assert_eq!(v["surface"]["euler_characteristic"], 2);
    fails(&[
        "info",
        "--image",
        Path::new("/nonexistent.png").to_str().unwrap(),
    ]);
}

#[test]
fn every_subcommand_help_has_an_example() {
    for sub in ["info", "convert", "operator"] {
        let out = stokes(&[sub, "--help"]);
        assert!(out.status.success());
        assert!(
            String::from_utf8_lossy(&out.stdout).contains("Example:"),
            "{sub}"
        );
    }
}

#[test]
fn operators_as_matrix_market() {
    let out = tmp("L.mtx");
    let cells = tmp("L.cells");
    let v = json(&[
        "operator",
        "--builtin",
        "sphere",
        "--op",
        "laplacian",
        "--out",
        out.to_str().unwrap(),
        "--cells",
        cells.to_str().unwrap(),
        "--json",
    ]);
    assert_eq!(v["rows"], 642);
    assert_eq!(v["diagonal"], false);
    let (nr, nc, entries) = io::mtx::read_coordinate(&std::fs::read(&out).unwrap()).unwrap();
    assert_eq!((nr, nc), (642, 642));
    // rows of the bare Laplacian sum to zero
    let mut sums = vec![0.0; nr];
    for (i, _, x) in entries {
        sums[i] += x;
    }
    assert!(sums.iter().all(|s| s.abs() < 1e-12));
    let text = std::fs::read_to_string(&cells).unwrap();
    assert_eq!(
        text.lines().filter(|l| !l.starts_with('#')).count(),
        2 * 642
    );
    // d0 rows are edges "a b" with a < b, entries −1 at a and +1 at b
    let d0 = tmp("d0.mtx");
    let dc = tmp("d0.cells");
    json(&[
        "operator",
        "--builtin",
        "disk",
        "--op",
        "d0",
        "--out",
        d0.to_str().unwrap(),
        "--cells",
        dc.to_str().unwrap(),
        "--json",
    ]);
    let (_, _, e) = io::mtx::read_coordinate(&std::fs::read(&d0).unwrap()).unwrap();
    let text = std::fs::read_to_string(&dc).unwrap();
    let edges: Vec<Vec<usize>> = text
        .lines()
        .skip(1)
        .take_while(|l| !l.starts_with('#'))
        .map(|l| l.split(' ').map(|t| t.parse().unwrap()).collect())
        .collect();
    for (r, c, x) in e {
        let want = if c == edges[r][0] { -1.0 } else { 1.0 };
        assert_eq!(x, want);
    }
    // mixed exists for the mass only; degrees out of range are errors
    let m = tmp("M.mtx");
    json(&[
        "operator",
        "--builtin",
        "sphere",
        "--op",
        "mass",
        "--dual",
        "mixed",
        "--out",
        m.to_str().unwrap(),
        "--json",
    ]);
    fails(&[
        "operator",
        "--builtin",
        "sphere",
        "--op",
        "star1",
        "--dual",
        "mixed",
        "--out",
        m.to_str().unwrap(),
    ]);
    fails(&[
        "operator",
        "--builtin",
        "sphere",
        "--op",
        "star3",
        "--out",
        m.to_str().unwrap(),
    ]);
    fails(&[
        "operator",
        "--builtin",
        "sphere",
        "--op",
        "frobnicate",
        "--out",
        m.to_str().unwrap(),
    ]);
    // tetrahedral meshes and images work too
    json(&[
        "operator",
        "--builtin",
        "cube-tets",
        "--op",
        "star3",
        "--out",
        m.to_str().unwrap(),
        "--json",
    ]);
    let out = stokes(&["operator", "--list"]);
    assert!(String::from_utf8_lossy(&out.stdout).contains("hodge-laplacian"));
}

#[test]
fn spectrum_of_the_sphere_as_json() {
    let v = json(&["spectrum", "--builtin", "sphere", "--k", "9", "--json"]);
    assert_eq!(v["dual"], "mixed");
    assert_eq!(v["degree"], 0);
    assert_eq!(v["unknowns"], 642);
    assert_eq!(v["kernel_dimension"], 1);
    let ev: Vec<f64> = v["eigenvalues"]
        .as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect();
    assert_eq!(ev.len(), 9);
    assert!(ev.windows(2).all(|w| w[0] <= w[1]), "ascending: {ev:?}");
    // 0, then l(l + 1) = 2 three times and 6 five times
    assert!(ev[0].abs() < 1e-9);
    assert!(ev[1..4].iter().all(|l| (l - 2.0).abs() < 1e-2), "{ev:?}");
    assert!(ev[4..9].iter().all(|l| (l - 6.0).abs() < 5e-2), "{ev:?}");
    assert!(v["max_residual"].as_f64().unwrap() <= 1e-8);
    // the text report lists the same values
    let out = stokes(&["spectrum", "--builtin", "sphere", "--k", "3"]);
    assert!(out.status.success());
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(
        text.contains("kernel dimension: 1") && text.contains("λ2"),
        "{text}"
    );
}

#[test]
fn spectrum_of_a_pixel_grid_has_the_closed_form() {
    // a 12 × 8 image: the Neumann 5-point Laplacian with the clipped dual areas,
    // λ = (2 − 2cos(πp/12)) + (2 − 2cos(πq/8))
    let path = tmp("grid.png");
    let img = stokes_complex::Image::new(12, 8, 1, vec![0.5; 96]).unwrap();
    stokes_complex::raster::write_image(&path, &img, 8).unwrap();
    let v = json(&[
        "spectrum",
        "--image",
        path.to_str().unwrap(),
        "--k",
        "12",
        "--json",
    ]);
    let ev: Vec<f64> = v["eigenvalues"]
        .as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect();
    let mut exact = Vec::new();
    for p in 0..=12 {
        for q in 0..=8 {
            let c =
                |t: usize, n: usize| 2.0 - 2.0 * (std::f64::consts::PI * t as f64 / n as f64).cos();
            exact.push(c(p, 12) + c(q, 8));
        }
    }
    exact.sort_by(f64::total_cmp);
    for (a, b) in ev.iter().zip(&exact) {
        assert!((a - b).abs() < 1e-9, "{ev:?}\n{exact:?}");
    }
    assert_eq!(v["unknowns"], 13 * 9);
}

#[test]
fn spectrum_of_one_forms_and_pictures() {
    // Δ₁ on the sphere: no harmonic forms, the exact copies of l(l + 1) = 2 and the
    // coexact ones (from Δ₂) slightly above
    let v = json(&[
        "spectrum",
        "--builtin",
        "sphere",
        "--degree",
        "1",
        "--k",
        "6",
        "--json",
    ]);
    assert_eq!(v["kernel_dimension"], 0);
    assert_eq!(v["dual"], "circumcentric");
    let kinds: Vec<&str> = v["kinds"]
        .as_array()
        .unwrap()
        .iter()
        .map(|k| k.as_str().unwrap())
        .collect();
    assert_eq!(
        kinds,
        ["exact", "exact", "exact", "coexact", "coexact", "coexact"]
    );
    // the torus (barycentric stars: the UV torus is not well centred) has two harmonic forms
    let v = json(&[
        "spectrum",
        "--builtin",
        "torus",
        "--degree",
        "1",
        "--dual",
        "barycentric",
        "--k",
        "4",
        "--json",
    ]);
    assert_eq!(v["kernel_dimension"], 2);
    assert_eq!(v["kinds"][0], "harmonic");
    assert_eq!(v["kinds"][1], "harmonic");
    let err = fails(&[
        "spectrum",
        "--builtin",
        "torus",
        "--degree",
        "1",
        "--k",
        "4",
    ]);
    assert!(err.contains("positive"), "{err}");
    // eight eigenfunctions drawn in a 4 × 2 grid of 400 × 300 tiles
    let png = tmp("modes.png");
    let v = json(&[
        "spectrum",
        "--builtin",
        "sphere",
        "--k",
        "9",
        "--png",
        png.to_str().unwrap(),
        "--json",
    ]);
    assert_eq!(v["png"], png.to_str().unwrap());
    let img = stokes_complex::raster::read_image(&png).unwrap();
    assert_eq!((img.width(), img.height()), (1600, 600));
    // errors: one line, status 1
    fails(&["spectrum", "--builtin", "sphere", "--k", "0"]);
    fails(&["spectrum", "--builtin", "sphere", "--k", "100000"]);
    fails(&[
        "spectrum",
        "--builtin",
        "sphere",
        "--degree",
        "1",
        "--dual",
        "mixed",
    ]);
    fails(&[
        "spectrum",
        "--builtin",
        "sphere",
        "--degree",
        "1",
        "--png",
        png.to_str().unwrap(),
    ]);
    fails(&[
        "spectrum",
        "--builtin",
        "voxel-ball",
        "--png",
        png.to_str().unwrap(),
    ]);
    let out = stokes(&["spectrum", "--help"]);
    assert!(out.status.success());
    assert!(String::from_utf8_lossy(&out.stdout).contains("Example:"));
}

/// A noisy 64 × 64 copy of the phase-field test scene (five flat regions), and its clean
/// version, written as 8-bit PNGs.
fn noisy_scene_files(tag: &str) -> (PathBuf, PathBuf) {
    let n = 64;
    let label = |x: usize, y: usize| {
        let (fx, fy) = ((x as f64 + 0.5) / n as f64, (y as f64 + 0.5) / n as f64);
        let (dx, dy) = (fx - 0.7, fy - 0.35);
        if (0.08..0.45).contains(&fx) && (0.1..0.4).contains(&fy) {
            1
        } else if dx * dx + dy * dy < 0.04 {
            2
        } else if (0.1..0.45).contains(&fx) && (0.55..0.9).contains(&fy) {
            3
        } else if (0.62..0.85).contains(&fx) && (0.66..0.89).contains(&fy) {
            4
        } else {
            0
        }
    };
    let levels = [0.2, 0.8, 0.6, 0.9, 0.65];
    let clean: Vec<f64> = (0..n * n).map(|p| levels[label(p % n, p / n)]).collect();
    // a fixed pseudo-random Gaussian noise (SplitMix64 + Box–Muller), σ = 0.1
    let mut s: u64 = 77;
    let mut uniform = || {
        s = s.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = s;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
    };
    let noisy: Vec<f64> = clean
        .iter()
        .map(|&c| {
            let (u1, u2) = (1.0 - uniform(), uniform());
            let g = (-2.0 * u1.ln()).sqrt() * (2.0 * std::f64::consts::PI * u2).cos();
            (c + 0.1 * g).clamp(0.0, 1.0)
        })
        .collect();
    let (pc, pn) = (
        tmp(&format!("{tag}-clean.png")),
        tmp(&format!("{tag}-noisy.png")),
    );
    let img = |v: Vec<f64>| stokes_complex::Image::new(n, n, 1, v).unwrap();
    stokes_complex::raster::write_image(&pc, &img(clean), 8).unwrap();
    stokes_complex::raster::write_image(&pn, &img(noisy), 8).unwrap();
    (pc, pn)
}

#[test]
fn denoise_runs_on_its_builtin_image_by_default() {
    let dir = tmp("denoise-default");
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let out = Command::new(env!("CARGO_BIN_EXE_stokes"))
        .arg("denoise")
        .current_dir(&dir)
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{err}");
    assert!(err.contains("built-in"), "{err}");
    assert!(err.contains("wrote denoised.png"), "{err}");
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(text.contains("PSNR"), "{text}");
    for f in ["denoised.png", "denoised-input.png", "denoised-edges.png"] {
        assert!(dir.join(f).is_file(), "{f}");
    }
    let u = stokes_complex::raster::read_image(&dir.join("denoised.png")).unwrap();
    assert_eq!((u.width(), u.height(), u.channels()), (192, 192, 3));
    // --json: one object, PSNR measured against the built-in clean image
    let v = json(&[
        "denoise",
        "--json",
        "--out",
        dir.join("j.png").to_str().unwrap(),
    ]);
    let (pin, pout) = (
        v["psnr_input"].as_f64().unwrap(),
        v["psnr_output"].as_f64().unwrap(),
    );
    assert!(pout > pin + 8.0, "{pin} → {pout}");
    assert_eq!(v["builtin"], true);
}

#[test]
fn denoise_json_reports_psnr_iterations_and_seconds() {
    let (clean, noisy) = noisy_scene_files("dj");
    let out = tmp("dj-u.png");
    let edges = tmp("dj-v.png");
    let segs = tmp("dj-labels.png");
    let v = json(&[
        "denoise",
        "--image",
        noisy.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--edges",
        edges.to_str().unwrap(),
        "--segments",
        segs.to_str().unwrap(),
        "--reference",
        clean.to_str().unwrap(),
        "--json",
    ]);
    for key in [
        "psnr_input",
        "psnr_output",
        "snr_input",
        "snr_output",
        "iterations",
        "seconds",
        "stages",
        "energy",
    ] {
        assert!(v.get(key).is_some(), "missing {key}: {v}");
    }
    let (pin, pout) = (
        v["psnr_input"].as_f64().unwrap(),
        v["psnr_output"].as_f64().unwrap(),
    );
    assert!(pout > pin + 8.0, "{pin} → {pout}");
    assert_eq!(
        v["iterations"].as_u64().unwrap(),
        v["stages"]
            .as_array()
            .unwrap()
            .iter()
            .map(|s| s["iterations"].as_u64().unwrap())
            .sum::<u64>()
    );
    assert!(v["seconds"].as_f64().unwrap() >= 0.0);
    assert_eq!(v["regions"], 5);
    for p in [&out, &edges, &segs] {
        assert!(p.is_file(), "{}", p.display());
    }
    let labels = stokes_complex::raster::read_image(&segs).unwrap();
    assert_eq!(labels.channels(), 3);
    // without a reference the PSNRs are null; the other layout works too
    let v = json(&[
        "denoise",
        "--image",
        noisy.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--variant",
        "u0v1",
        "--max-iter",
        "3",
        "--json",
    ]);
    assert!(v["psnr_input"].is_null() && v["psnr_output"].is_null());
    assert_eq!(v["variant"], "u0v1");
    assert!(v["iterations"].as_u64().unwrap() <= 12);
}

#[test]
fn denoise_refuses_bad_input_without_writing() {
    let (_, noisy) = noisy_scene_files("bad");
    let small = tmp("bad-mask.png");
    stokes_complex::raster::write_image(
        &small,
        &stokes_complex::Image::new(10, 64, 1, vec![1.0; 640]).unwrap(),
        8,
    )
    .unwrap();
    let out = tmp("bad-out.png");
    let _ = std::fs::remove_file(&out);
    let n = noisy.to_str().unwrap();
    let o = out.to_str().unwrap();
    let err = fails(&[
        "denoise",
        "--image",
        n,
        "--mask",
        small.to_str().unwrap(),
        "--out",
        o,
    ]);
    assert!(err.contains("mask") && err.contains("10×64"), "{err}");
    for bad in [
        ["--alpha", "0"],
        ["--lambda", "-0.1"],
        ["--eps", "2,0"],
        ["--max-iter", "0"],
        ["--lambda", "0.01,0.02"],
    ] {
        let err = fails(&["denoise", "--image", n, "--out", o, bad[0], bad[1]]);
        assert!(err.contains(bad[0].trim_start_matches("--")), "{err}");
    }
    fails(&[
        "denoise",
        "--image",
        tmp("no-such.png").to_str().unwrap(),
        "--out",
        o,
    ]);
    fails(&[
        "denoise",
        "--image",
        n,
        "--out",
        tmp("u.xyz").to_str().unwrap(),
    ]);
    fails(&[
        "denoise",
        "--image",
        n,
        "--out",
        o,
        "--reference",
        small.to_str().unwrap(),
    ]);
    assert!(!out.exists(), "no partial output");
    // inpainting with a mask of the right size works
    let mask = tmp("good-mask.png");
    let m: Vec<f64> = (0..64 * 64)
        .map(|p| {
            if (30..34).contains(&(p / 64)) {
                0.0
            } else {
                1.0
            }
        })
        .collect();
    stokes_complex::raster::write_image(
        &mask,
        &stokes_complex::Image::new(64, 64, 1, m).unwrap(),
        8,
    )
    .unwrap();
    let v = json(&[
        "denoise",
        "--image",
        n,
        "--mask",
        mask.to_str().unwrap(),
        "--out",
        o,
        "--json",
    ]);
    assert_eq!(v["unknown_pixels"], 4 * 64);
    assert!(out.is_file());
}

#[test]
fn segment_reports_the_regions_and_a_scale_space() {
    let (_, noisy) = noisy_scene_files("seg");
    let out = tmp("seg-labels.png");
    let prefix = tmp("seg-scale");
    let v = json(&[
        "segment",
        "--image",
        noisy.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--lambda",
        "0.04,0.01",
        "--scale-space",
        prefix.to_str().unwrap(),
        "--json",
    ]);
    assert_eq!(v["regions"], 5, "{v}");
    assert_eq!(
        v["sizes"]
            .as_array()
            .unwrap()
            .iter()
            .map(|s| s.as_u64().unwrap())
            .sum::<u64>(),
        64 * 64
    );
    let series = v["scale_space"].as_array().unwrap();
    assert_eq!(series.len(), 2);
    assert_eq!(series[1]["regions"], 5);
    assert!(out.is_file());
    for k in ["00", "01"] {
        for tag in ["u", "labels"] {
            let p = tmp(&format!("seg-scale-{k}-{tag}.png"));
            assert!(p.is_file(), "{}", p.display());
        }
    }
    let err = fails(&[
        "segment",
        "--image",
        noisy.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--alpha",
        "-1",
    ]);
    assert!(err.contains("alpha"), "{err}");
}

#[test]
fn denoise_and_segment_help_have_examples() {
    for cmd in ["denoise", "segment"] {
        let out = stokes(&[cmd, "--help"]);
        assert!(out.status.success());
        assert!(
            String::from_utf8_lossy(&out.stdout).contains("Example: stokes"),
            "{cmd}"
        );
    }
}

#[test]
fn homology_of_the_klein_bottle_and_the_default_genus_two() {
    let v = json(&["homology", "--builtin", "klein-bottle", "--json"]);
    assert_eq!(v["betti"], serde_json::json!([1, 1, 0]), "{v}");
    assert_eq!(v["torsion"], serde_json::json!([[], [2], []]), "{v}");
    assert_eq!(v["orientable"], false);
    assert_eq!(v["euler_characteristic"], 0);
    assert!(v["genus"].is_null());
    let v = json(&["homology", "--json"]);
    for key in [
        "euler_characteristic",
        "orientable",
        "components",
        "boundary_loops",
        "betti",
        "torsion",
        "genus",
    ] {
        assert!(v.get(key).is_some(), "missing {key}");
    }
    assert_eq!(v["betti"], serde_json::json!([1, 4, 1]), "{v}");
    assert_eq!(v["genus"], 2);
    assert_eq!(v["euler_characteristic"], -2);
    assert_eq!(v["boundary_loops"], 0);
    let help = stokes(&["homology", "--help"]);
    assert!(String::from_utf8_lossy(&help.stdout).contains("Example: stokes homology"));
}
