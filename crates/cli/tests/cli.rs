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

/// Fails with exit status 1 and exactly one line on stderr, nothing on stdout (with
/// `--json`, the one JSON error object).
fn fails(args: &[&str]) -> String {
    let out = stokes(args);
    assert_eq!(out.status.code(), Some(1), "{args:?} should fail");
    if args.contains(&"--json") {
        let v: Value = serde_json::from_slice(&out.stdout).expect("one JSON error object");
        assert!(v["error"]["kind"].is_string(), "{v}");
    } else {
        assert!(out.stdout.is_empty());
    }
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
    // inconsistently oriented faces: a surface nonetheless (a command that needs an oriented
    // surface would refuse it; info exits 0)
    let p2 = tmp("flipped.obj");
    std::fs::write(
        &p2,
        "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3\nf 1 4 3\n",
    )
    .unwrap();
    let v = json(&["info", "--mesh", p2.to_str().unwrap(), "--json"]);
    assert_eq!(v["manifold"], true);
    assert_eq!(v["consistently_oriented"], false);
}

#[test]
fn bad_files_fail_with_one_line() {
    let cases: [(&str, &[u8]); 5] = [
        ("trunc.ply", b"ply\nformat binary_little_endian 1.0\nelement vertex 1000000000\nproperty float x\nproperty float y\nproperty float z\nend_header\n\x00\x00"),
        ("garbage.obj", b"v 0 0 zero\n"),
        ("range.obj", b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4\n"),
        ("nan.off", b"OFF\n3 1 0\n0 0 0\n1 0 nan\n0 1 0\n3 0 1 2\n"),
        ("empty.obj", b""),
    ];
    for (name, bytes) in cases {
        let p = tmp(name);
        std::fs::write(&p, bytes).unwrap();
        let err = fails(&["info", "--mesh", p.to_str().unwrap()]);
        assert!(err.starts_with("stokes: error:"), "{name}: {err}");
    }
    fails(&["info", "--mesh", "/nonexistent/file.obj"]);
    fails(&["info", "--mesh", "model.xyz"]);
    // a repeated face: `info` describes the file (and names the repetition), a method that
    // needs a surface refuses it in one line
    let p = tmp("repeat.obj");
    std::fs::write(&p, b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nf 2 3 1\n").unwrap();
    let err = fails(&["harmonic", "--mesh", p.to_str().unwrap()]);
    assert!(err.contains("repeats"), "{err}");
}

#[test]
fn convert_round_trips_and_never_leaves_half_files() {
    // a folder of its own: the other tests of this file write into tmp() concurrently, and
    // their files in flight would count as leftovers here
    let own = tmp("convert");
    std::fs::create_dir_all(&own).unwrap();
    let tmp = |name: &str| own.join(name);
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
    for sub in [
        "info",
        "convert",
        "operator",
        "spectrum",
        "denoise",
        "segment",
        "homology",
        "harmonic",
        "ricci",
        "crossfield",
        "features",
        "mesh-denoise",
        "mesh-inpaint",
        "gallery",
    ] {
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
    // --json: one object, PSNR measured against the built-in clean image; the README and
    // docs/phasefield.md print PSNR 20.13 → 37.91 dB and SNR 12.57 → 30.35 dB
    let v = json(&[
        "denoise",
        "--json",
        "--out",
        dir.join("j.png").to_str().unwrap(),
    ]);
    let db = |k: &str| v[k].as_f64().unwrap();
    let (pin, pout) = (db("psnr_input"), db("psnr_output"));
    assert!((pin - 20.13).abs() < 0.01, "input PSNR {pin}");
    assert!(pout >= 37.5, "{pin} → {pout}");
    let (sin, sout) = (db("snr_input"), db("snr_output"));
    assert!((sin - 12.57).abs() < 0.01, "input SNR {sin}");
    assert!(sout >= 29.9, "SNR {sin} → {sout}");
    assert_eq!(v["iterations"], 40);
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
    assert!(v["seconds"].is_f64(), "seconds is a number: {v}");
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

fn read_dense(path: &Path) -> Vec<Vec<f64>> {
    let (nr, nc, entries) = io::mtx::read_coordinate(&std::fs::read(path).unwrap()).unwrap();
    let mut d = vec![vec![0.0; nc]; nr];
    for (i, j, x) in entries {
        d[i][j] += x;
    }
    d
}

#[test]
fn operators_on_the_intrinsic_delaunay_triangulation() {
    // a rhombus cut along its long diagonal (two 120° angles opposite it): one flip makes two
    // equilateral triangles of side 2
    let s = 3f64.sqrt();
    let obj = tmp("rhombus.obj");
    std::fs::write(
        &obj,
        format!(
            "v {} 0 0\nv {s} 0 0\nv 0 1 0\nv 0 -1 0\nf 1 2 3\nf 2 1 4\n",
            -s
        ),
    )
    .unwrap();
    let l_path = tmp("idt-L.mtx");
    let v = json(&[
        "operator",
        "--mesh",
        obj.to_str().unwrap(),
        "--op",
        "laplacian",
        "--dual",
        "intrinsic-delaunay",
        "--out",
        l_path.to_str().unwrap(),
        "--json",
    ]);
    assert_eq!(v["flips"], 1, "{v}");
    assert_eq!(v["dual"], "intrinsic-delaunay");
    assert_eq!(v["rows"], 4);
    let l = read_dense(&l_path);
    let c = 1.0 / s; // cot 60°
    let want = [
        [c, 0.0, -c / 2.0, -c / 2.0],
        [0.0, c, -c / 2.0, -c / 2.0],
        [-c / 2.0, -c / 2.0, 2.0 * c, -c],
        [-c / 2.0, -c / 2.0, -c, 2.0 * c],
    ];
    for i in 0..4 {
        for j in 0..4 {
            assert!(
                (l[i][j] - want[i][j]).abs() < 1e-12,
                "L[{i}][{j}] = {}",
                l[i][j]
            );
        }
    }
    // the plain cotangent Laplacian of the same mesh has a positive entry L[0][1] = 1/√3
    let plain = tmp("plain-L.mtx");
    json(&[
        "operator",
        "--mesh",
        obj.to_str().unwrap(),
        "--op",
        "laplacian",
        "--out",
        plain.to_str().unwrap(),
        "--json",
    ]);
    assert!((read_dense(&plain)[0][1] - c).abs() < 1e-12);
    // mass: a third of each equilateral triangle (area √3) per corner
    let m_path = tmp("idt-M.mtx");
    json(&[
        "operator",
        "--mesh",
        obj.to_str().unwrap(),
        "--op",
        "mass",
        "--dual",
        "intrinsic-delaunay",
        "--out",
        m_path.to_str().unwrap(),
        "--json",
    ]);
    let m = read_dense(&m_path);
    for (i, want) in [s / 3.0, s / 3.0, 2.0 * s / 3.0, 2.0 * s / 3.0]
        .iter()
        .enumerate()
    {
        assert!((m[i][i] - want).abs() < 1e-12, "M[{i}] = {}", m[i][i]);
    }
    // edge-indexed operators are refused, naming the ones available
    let err = fails(&[
        "operator",
        "--mesh",
        obj.to_str().unwrap(),
        "--op",
        "d0",
        "--dual",
        "intrinsic-delaunay",
        "--out",
        m_path.to_str().unwrap(),
    ]);
    assert!(err.contains("vertex-indexed"), "{err}");
    // a degenerate (flat) triangle: an error without mollification, fine with it
    let flat = tmp("flat.obj");
    std::fs::write(
        &flat,
        "v 0 0 0\nv 1 0 0\nv 2 0 0\nv 1 1 0\nf 1 2 4\nf 2 3 4\nf 1 3 2\n",
    )
    .unwrap();
    let err = fails(&[
        "operator",
        "--mesh",
        flat.to_str().unwrap(),
        "--op",
        "laplacian",
        "--dual",
        "intrinsic-delaunay",
        "--out",
        l_path.to_str().unwrap(),
    ]);
    assert!(err.contains("simplex 2"), "{err}");
    let v = json(&[
        "operator",
        "--mesh",
        flat.to_str().unwrap(),
        "--op",
        "laplacian",
        "--dual",
        "intrinsic-delaunay",
        "--mollify",
        "1e-3",
        "--out",
        l_path.to_str().unwrap(),
        "--json",
    ]);
    assert!(v["mollify_delta"].as_f64().unwrap() > 0.0, "{v}");
    for row in read_dense(&l_path) {
        assert!(row.iter().sum::<f64>().abs() < 1e-12);
    }
    fails(&[
        "operator",
        "--builtin",
        "sphere",
        "--op",
        "laplacian",
        "--mollify",
        "1e-3",
        "--out",
        l_path.to_str().unwrap(),
    ]);
}

#[test]
fn operators_with_weighted_duals() {
    let zeros = tmp("zeros.txt");
    std::fs::write(&zeros, "0\n".repeat(642)).unwrap();
    let (a, b) = (tmp("w-star1.mtx"), tmp("c-star1.mtx"));
    let v = json(&[
        "operator",
        "--builtin",
        "sphere",
        "--op",
        "star1",
        "--dual",
        "weighted",
        "--weights",
        zeros.to_str().unwrap(),
        "--out",
        a.to_str().unwrap(),
        "--json",
    ]);
    assert_eq!(v["dual"], "weighted");
    json(&[
        "operator",
        "--builtin",
        "sphere",
        "--op",
        "star1",
        "--out",
        b.to_str().unwrap(),
        "--json",
    ]);
    let (da, db) = (read_dense(&a), read_dense(&b));
    for i in 0..da.len() {
        assert!((da[i][i] - db[i][i]).abs() < 1e-14);
    }
    // a heavier vertex 0 (several numbers per line are fine) enlarges its dual cell
    let heavy = tmp("heavy.txt");
    std::fs::write(&heavy, format!("0.001 0\n{}", "0\n".repeat(640))).unwrap();
    json(&[
        "operator",
        "--builtin",
        "sphere",
        "--op",
        "mass",
        "--dual",
        "weighted",
        "--weights",
        heavy.to_str().unwrap(),
        "--out",
        a.to_str().unwrap(),
        "--json",
    ]);
    json(&[
        "operator",
        "--builtin",
        "sphere",
        "--op",
        "mass",
        "--out",
        b.to_str().unwrap(),
        "--json",
    ]);
    assert!(read_dense(&a)[0][0] > read_dense(&b)[0][0]);
    // bad weight files: the line is named; counts are checked
    let bad = tmp("bad.txt");
    std::fs::write(&bad, "0\n0\nzero\n").unwrap();
    let args = |w: &Path| {
        vec![
            "operator".to_string(),
            "--builtin".into(),
            "sphere".into(),
            "--op".into(),
            "star1".into(),
            "--dual".into(),
            "weighted".into(),
            "--weights".into(),
            w.to_str().unwrap().into(),
            "--out".into(),
            a.to_str().unwrap().into(),
        ]
    };
    let run = |w: &Path| {
        let v = args(w);
        fails(&v.iter().map(|s| s.as_str()).collect::<Vec<_>>())
    };
    assert!(run(&bad).contains("line 3"));
    std::fs::write(&bad, "0\nnan\n").unwrap();
    assert!(run(&bad).contains("line 2"));
    std::fs::write(&bad, "0 0 0\n").unwrap();
    assert!(run(&bad).contains("3 weights for 642 vertices"));
    // --weights belongs to --dual weighted
    fails(&[
        "operator",
        "--builtin",
        "sphere",
        "--op",
        "star1",
        "--dual",
        "weighted",
        "--out",
        a.to_str().unwrap(),
    ]);
    fails(&[
        "operator",
        "--builtin",
        "sphere",
        "--op",
        "star1",
        "--weights",
        zeros.to_str().unwrap(),
        "--out",
        a.to_str().unwrap(),
    ]);
}

/// The `l` polylines of an OBJ file, 0-based, and its vertex count.
fn obj_polylines(path: &Path) -> (usize, Vec<Vec<usize>>) {
    let text = std::fs::read_to_string(path).unwrap();
    let nv = text.lines().filter(|l| l.starts_with("v ")).count();
    let lines = text
        .lines()
        .filter(|l| l.starts_with("l "))
        .map(|l| {
            l.split_whitespace()
                .skip(1)
                .map(|t| t.parse::<usize>().unwrap() - 1)
                .collect()
        })
        .collect();
    (nv, lines)
}

#[test]
fn homology_generators_as_obj_polylines() {
    // the default genus-2 surface: 4 closed loops over the mesh vertices
    let out = tmp("genus2-loops.obj");
    let v = json(&["homology", "--json", "--generators", out.to_str().unwrap()]);
    assert_eq!(v["generators"], 4, "{v}");
    assert_eq!(v["genus"], 2);
    let (nv, loops) = obj_polylines(&out);
    assert_eq!(nv, v["cells"][0].as_u64().unwrap() as usize);
    assert_eq!(loops.len(), 4);
    for l in &loops {
        assert!(l.len() >= 4, "a loop of at least 3 edges");
        assert_eq!(l.first(), l.last(), "closed polyline");
        assert!(l.iter().all(|&i| i < nv));
    }
    // a written mesh file read back: the torus, Möbius strip and the annulus
    for (name, count) in [("torus", 2), ("mobius", 1), ("annulus", 1), ("sphere", 0)] {
        let out = tmp(&format!("{name}-loops.obj"));
        let v = json(&[
            "homology",
            "--builtin",
            name,
            "--json",
            "--generators",
            out.to_str().unwrap(),
        ]);
        assert_eq!(v["generators"], count, "{name}: {v}");
        assert_eq!(obj_polylines(&out).1.len(), count);
        let mesh = io::read_mesh(&out).unwrap();
        assert_eq!(
            mesh.positions.len(),
            v["cells"][0].as_u64().unwrap() as usize
        );
    }
    // text mode names the file
    let out = tmp("torus-text.obj");
    let o = stokes(&[
        "homology",
        "--builtin",
        "torus",
        "--generators",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success());
    assert!(String::from_utf8_lossy(&o.stdout).contains("generators: 2 loops"));
    // without --generators there is no such key
    let v = json(&["homology", "--builtin", "torus", "--json"]);
    assert!(v.get("generators").is_none());
}

#[test]
fn homology_generators_refuse_non_surfaces_without_writing() {
    let out = tmp("never-written.obj");
    let _ = std::fs::remove_file(&out);
    let err = fails(&[
        "homology",
        "--builtin",
        "cube-tets",
        "--generators",
        out.to_str().unwrap(),
    ]);
    assert!(err.contains("surface"), "{err}");
    let err = fails(&[
        "homology",
        "--builtin",
        "voxel-ball",
        "--generators",
        out.to_str().unwrap(),
    ]);
    assert!(err.contains("surface"), "{err}");
    assert!(!out.exists());
    // a non-manifold mesh: two triangles sharing an edge with a third
    let bad = tmp("fin.obj");
    std::fs::write(
        &bad,
        "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 -1 0\nv 0 0 1\nf 1 2 3\nf 1 2 4\nf 1 2 5\n",
    )
    .unwrap();
    let err = fails(&[
        "homology",
        "--mesh",
        bad.to_str().unwrap(),
        "--generators",
        out.to_str().unwrap(),
    ]);
    assert!(err.contains("manifold"), "{err}");
    assert!(!out.exists());
}

/// Writes a generated surface as OBJ for the `ricci` tests.
fn ricci_mesh(name: &str, s: &stokes_complex::Embedded<stokes_complex::SurfaceMesh>) -> PathBuf {
    let p = tmp(name);
    io::write_mesh(&p, &io::MeshData::from_surface(s)).unwrap();
    p
}

#[test]
fn ricci_flattens_the_builtin_cube_sphere() {
    let out = tmp("ricci-flat.obj");
    let png = tmp("ricci-flat.png");
    let v = json(&[
        "ricci",
        "--out",
        out.to_str().unwrap(),
        "--png",
        png.to_str().unwrap(),
        "--json",
    ]);
    assert_eq!(v["converged"], true);
    assert!(v["iterations"].as_u64().unwrap() <= 15);
    assert!(v["max_curvature_error"].as_f64().unwrap() < 1e-10);
    assert!(v["flips"].as_u64().is_some());
    assert!(v["seconds"].is_f64(), "seconds is a number: {v}");
    assert_eq!(v["cones"], 8);
    let text = std::fs::read_to_string(&out).unwrap();
    let faces = v["faces"].as_u64().unwrap() as usize;
    // the surface cut open along a spanning tree of faces is a disk: F + 2 texture vertices
    assert_eq!(
        text.lines().filter(|l| l.starts_with("vt ")).count(),
        faces + 2
    );
    assert_eq!(text.lines().filter(|l| l.starts_with("f ")).count(), faces);
    assert!(png.exists());
    // one progress line per Newton iteration on stderr
    let o = stokes(&["ricci", "--out", out.to_str().unwrap()]);
    assert!(o.status.success());
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.lines().filter(|l| l.starts_with("iteration")).count() >= 2,
        "{err}"
    );
    let help = stokes(&["ricci", "--help"]);
    assert!(String::from_utf8_lossy(&help.stdout).contains("Example:"));
}

#[test]
fn ricci_on_files_and_its_errors() {
    let torus = ricci_mesh(
        "ricci-torus.obj",
        &stokes_complex::generators::torus(2.0, 0.7, 20, 10).unwrap(),
    );
    let sphere = ricci_mesh(
        "ricci-sphere.obj",
        &stokes_complex::generators::icosphere(2).unwrap(),
    );
    let out = tmp("ricci-out.obj");
    let o = out.to_str().unwrap();
    // a torus needs no cones; a pair of opposite cones by the --singularities alias
    let v = json(&[
        "ricci",
        "--mesh",
        torus.to_str().unwrap(),
        "--out",
        o,
        "--json",
    ]);
    assert_eq!(v["converged"], true);
    let v = json(&[
        "ricci",
        "--mesh",
        torus.to_str().unwrap(),
        "--singularities",
        "0:1,105:-1",
        "--out",
        o,
        "--json",
    ]);
    assert!(v["max_curvature_error"].as_f64().unwrap() < 1e-10);
    // radians, and the inversive circle packing
    let v = json(&[
        "ricci",
        "--mesh",
        sphere.to_str().unwrap(),
        "--angles",
        "0:3.141592653589793,1:3.141592653589793,2:3.141592653589793,3:3.141592653589793",
        "--scheme",
        "inversive",
        "--out",
        o,
        "--json",
    ]);
    assert_eq!(v["converged"], true);
    // errors: one line each, with the numbers
    let e = fails(&["ricci", "--mesh", sphere.to_str().unwrap(), "--out", o]);
    assert!(e.contains("χ = 2"), "{e}");
    for (cones, expected) in [
        ("0:1", "Gauss–Bonnet"),
        ("99999:1,0:-1", "99999"),
        ("0;1", "VERTEX:VALUE"),
        ("0:4,1:-4", "cone angle"),
    ] {
        let e = fails(&[
            "ricci",
            "--mesh",
            torus.to_str().unwrap(),
            "--cones",
            cones,
            "--out",
            o,
        ]);
        assert!(e.contains(expected), "{cones}: {e}");
    }
}

fn write_surface(name: &str, s: &stokes_complex::Embedded<stokes_complex::SurfaceMesh>) -> PathBuf {
    let p = tmp(name);
    io::write_mesh(&p, &io::MeshData::from_surface(s)).unwrap();
    p
}

#[test]
fn crossfield_smoothest_on_the_builtin_sphere_writes_ply_lines_and_png() {
    let ply = tmp("cf-smooth.ply");
    let obj = tmp("cf-arms.obj");
    let png = tmp("cf.png");
    let v = json(&[
        "crossfield",
        "--out",
        ply.to_str().unwrap(),
        "--lines",
        obj.to_str().unwrap(),
        "--png",
        png.to_str().unwrap(),
        "--json",
    ]);
    assert_eq!(v["euler_characteristic"], 2);
    assert_eq!(v["method"], "smoothest");
    let sing = v["singularities"].as_array().unwrap();
    let sum: i64 = sing.iter().map(|s| s["index"].as_i64().unwrap()).sum();
    assert_eq!(sum, 8, "Poincaré–Hopf: Σ k = 4χ");
    // the PLY carries a unit tangent vector per face and the indices per vertex
    let m = io::read_mesh(&ply).unwrap();
    let fx = m.face_attribute("field_x").unwrap();
    let fy = m.face_attribute("field_y").unwrap();
    let fz = m.face_attribute("field_z").unwrap();
    assert_eq!(fx.len(), m.faces.len());
    for f in 0..m.faces.len() {
        let vs = m.faces.face(f);
        let p = |i: usize| m.positions[vs[i] as usize];
        let (a, b, c) = (p(0), p(1), p(2));
        let u = [b[0] - a[0], b[1] - a[1], b[2] - a[2]];
        let w = [c[0] - a[0], c[1] - a[1], c[2] - a[2]];
        let n = [
            u[1] * w[2] - u[2] * w[1],
            u[2] * w[0] - u[0] * w[2],
            u[0] * w[1] - u[1] * w[0],
        ];
        let d = [fx[f], fy[f], fz[f]];
        let len = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt();
        assert!((len - 1.0).abs() < 1e-9);
        let nn = (n[0] * n[0] + n[1] * n[1] + n[2] * n[2]).sqrt();
        assert!(((d[0] * n[0] + d[1] * n[1] + d[2] * n[2]) / nn).abs() < 1e-9);
    }
    let k = m.vertex_attribute("singularity_index").unwrap();
    assert_eq!(k.iter().sum::<f64>(), 8.0);
    assert_eq!(k.iter().filter(|&&x| x != 0.0).count(), sing.len());
    // one segment per arm
    let text = std::fs::read_to_string(&obj).unwrap();
    assert_eq!(
        text.lines().filter(|l| l.starts_with("l ")).count(),
        4 * m.faces.len()
    );
    assert!(std::fs::metadata(&png).unwrap().len() > 1000);
}

#[test]
fn crossfield_with_prescribed_singularities() {
    let sphere = stokes_complex::generators::icosphere(3).unwrap();
    let sp = write_surface("cf-sphere.obj", &sphere);
    // the vertices nearest to the corners of a regular tetrahedron, index 2 (half turns)
    let mut cones = Vec::new();
    for d in [
        [1.0, 1.0, 1.0],
        [1.0, -1.0, -1.0],
        [-1.0, 1.0, -1.0],
        [-1.0, -1.0, 1.0],
    ] {
        let p = sphere.positions();
        let v = (0..p.len())
            .max_by(|&a, &b| {
                let da: f64 = (0..3).map(|k| p[a][k] * d[k]).sum();
                let db: f64 = (0..3).map(|k| p[b][k] * d[k]).sum();
                da.total_cmp(&db)
            })
            .unwrap();
        cones.push(v);
    }
    cones.sort();
    let spec: Vec<String> = cones.iter().map(|v| format!("{v}:2")).collect();
    let spec = spec.join(",");
    for method in ["flat-metric", "trivial-connection"] {
        let v = json(&[
            "crossfield",
            "--mesh",
            sp.to_str().unwrap(),
            "--singularities",
            &spec,
            "--method",
            method,
            "--out",
            tmp("cf-pres.ply").to_str().unwrap(),
            "--json",
        ]);
        let got: Vec<(u64, i64)> = v["singularities"]
            .as_array()
            .unwrap()
            .iter()
            .map(|s| (s["vertex"].as_u64().unwrap(), s["index"].as_i64().unwrap()))
            .collect();
        let want: Vec<(u64, i64)> = cones.iter().map(|&v| (v as u64, 2)).collect();
        assert_eq!(got, want, "{method}");
    }
    // a torus with two singularities of opposite index (--cones is an alias)
    let torus = stokes_complex::generators::torus(2.0, 0.7, 24, 12).unwrap();
    let tp = write_surface("cf-torus.obj", &torus);
    let v = json(&[
        "crossfield",
        "--mesh",
        tp.to_str().unwrap(),
        "--cones",
        "41:1,182:-1",
        "--method",
        "trivial-connection",
        "--png",
        tmp("cf-torus.png").to_str().unwrap(),
        "--json",
    ]);
    assert_eq!(v["euler_characteristic"], 0);
    assert_eq!(v["singularities"][0]["vertex"], 41);
    assert_eq!(v["singularities"][0]["index"], 1);
    assert_eq!(v["singularities"][1]["vertex"], 182);
    assert_eq!(v["singularities"][1]["index"], -1);
    // errors: one line, with the numbers
    let e = fails(&[
        "crossfield",
        "--mesh",
        sp.to_str().unwrap(),
        "--singularities",
        "0:3",
        "--json",
    ]);
    assert!(e.contains("sum to 3") && e.contains("= 8"), "{e}");
    let e = fails(&["crossfield", "--singularities", "0;1"]);
    assert!(e.contains("VERTEX:INDEX"), "{e}");
    let e = fails(&["crossfield", "--singularities", "0:1", "--smoothest"]);
    assert!(e.contains("exclude"), "{e}");
    let e = fails(&["crossfield", "--singularities", "0:8", "--n", "2"]);
    assert!(e.contains("trivial-connection"), "{e}");
    let help = stokes(&["crossfield", "--help"]);
    assert!(String::from_utf8_lossy(&help.stdout).contains("Example:"));
}

#[test]
fn harmonic_bases_decompositions_and_periods() {
    // the default: the built-in genus-2 surface, by cohomology, circumcentric
    let v = json(&["harmonic", "--json"]);
    assert_eq!(v["count"], 4);
    assert_eq!(v["betti1"], 4);
    assert_eq!(v["method"], "cohomology");
    assert_eq!(v["star"], "circumcentric");
    assert!(v["closed_residual"].as_f64().unwrap() < 1e-12);
    assert!(v["coclosed_residual"].as_f64().unwrap() < 1e-9);
    assert!(v["seconds"].as_f64().is_some());
    // with boundary: the annulus has one, found from random forms (barycentric fallback)
    let v = json(&["harmonic", "--builtin", "annulus", "--json"]);
    assert_eq!(v["count"], 1);
    assert_eq!(v["method"], "random");
    assert_eq!(v["star"], "barycentric");
    // the torus: period matrix with Im τ > 0, the basis written as PLY + edge values
    let out = tmp("harmonic-torus.ply");
    let png = tmp("harmonic-torus.png");
    let v = json(&[
        "harmonic",
        "--builtin",
        "torus",
        "--holomorphic",
        "--out",
        out.to_str().unwrap(),
        "--png",
        png.to_str().unwrap(),
        "--json",
    ]);
    assert_eq!(v["count"], 2);
    // τ of the torus of revolution R = 1, r = 0.4 is i·√(R² − r²)/r = 2.2913i up to a
    // modular change of basis; its mirror symmetry makes Re τ an integer (measured
    // −1 + 2.316i on 32 × 16 quads). A 1 × 1 τ is symmetric whatever the code does.
    let tau = &v["period_matrix"];
    let (re, im) = (
        tau["re"][0][0].as_f64().unwrap(),
        tau["im"][0][0].as_f64().unwrap(),
    );
    assert!((re - re.round()).abs() < 1e-9, "Re τ = {re}");
    let modulus = (1.0f64 - 0.16).sqrt() / 0.4;
    assert!(
        (im / modulus - 1.0).abs() < 0.02,
        "Im τ = {im}, smooth {modulus}"
    );
    let m = io::read_mesh(&out).unwrap();
    assert_eq!(m.faces.len(), 1024);
    for name in ["h0_x", "h0_y", "h0_z", "h1_x", "h1_y", "h1_z"] {
        assert_eq!(
            m.face_attribute(name).map(<[f64]>::len),
            Some(1024),
            "{name}"
        );
    }
    let mut edges_file = out.as_os_str().to_os_string();
    edges_file.push(".edges.txt");
    let text = std::fs::read_to_string(PathBuf::from(edges_file)).unwrap();
    let rows: Vec<&str> = text.lines().filter(|l| !l.starts_with('#')).collect();
    assert_eq!(rows.len(), 1536);
    assert_eq!(rows[0].split_whitespace().count(), 3 + 2);
    assert!(png.exists());
    // the Hodge decomposition of a given form: the parts' norms add up in squares
    let form = tmp("harmonic-form.txt");
    let values: Vec<String> = (0..1536)
        .map(|e| format!("{}", ((e * 37) % 11) as f64 - 5.0))
        .collect();
    std::fs::write(&form, values.join("\n")).unwrap();
    let v = json(&[
        "harmonic",
        "--builtin",
        "torus",
        "--hodge",
        form.to_str().unwrap(),
        "--json",
    ]);
    let h = &v["hodge"];
    let n = |k: &str| h[k].as_f64().unwrap();
    let sum = n("exact_norm").powi(2) + n("coexact_norm").powi(2) + n("harmonic_norm").powi(2);
    assert!((sum - n("norm").powi(2)).abs() < 1e-9 * n("norm").powi(2));
    assert!(n("orthogonality") < 1e-10);
    // errors: a form of the wrong length, a non-number, --holomorphic with boundary, tets
    std::fs::write(&form, "1 2 3").unwrap();
    let e = fails(&[
        "harmonic",
        "--builtin",
        "torus",
        "--hodge",
        form.to_str().unwrap(),
    ]);
    assert!(e.contains("1536 edges") && e.contains("3 values"), "{e}");
    std::fs::write(&form, "1 2\nx").unwrap();
    let e = fails(&[
        "harmonic",
        "--builtin",
        "torus",
        "--hodge",
        form.to_str().unwrap(),
    ]);
    assert!(e.contains(":2:") && e.contains("'x'"), "{e}");
    let e = fails(&["harmonic", "--builtin", "annulus", "--holomorphic"]);
    assert!(e.contains("closed orientable"), "{e}");
    // a solid cube has no harmonic 1-forms; surface-only flags are refused on it
    let s = json(&["harmonic", "--builtin", "cube-tets", "--json", "--quiet"]);
    assert_eq!(s["count"].as_u64(), Some(0));
    fails(&["harmonic", "--builtin", "cube-tets", "--holomorphic"]);
    let help = stokes(&["harmonic", "--help"]);
    assert!(String::from_utf8_lossy(&help.stdout).contains("Example:"));
}

#[test]
fn mesh_denoise_and_segment_on_the_noisy_cube() {
    let (out1, out2, edges, labels) = (
        tmp("md1.obj"),
        tmp("md2.obj"),
        tmp("md-v.ply"),
        tmp("md-labels.ply"),
    );
    let v = json(&[
        "mesh-denoise",
        "--out",
        out1.to_str().unwrap(),
        "--edges",
        edges.to_str().unwrap(),
        "--json",
    ]);
    assert!(v["iterations"].as_u64().unwrap() >= 1, "{v}");
    assert_eq!(v["faces"], 3072);
    let a = io::read_mesh(&out1).unwrap();
    assert_eq!(a.positions.len(), 1538);
    let e = io::read_mesh(&edges).unwrap();
    assert!(e.vertex_attribute("v").is_some() && e.face_colors.is_some());
    // a second pass keeps the vertex count, the order and the faces; only positions move
    let v2 = json(&[
        "mesh-denoise",
        "--mesh",
        out1.to_str().unwrap(),
        "--out",
        out2.to_str().unwrap(),
        "--json",
    ]);
    assert!(v2["iterations"].as_u64().unwrap() >= 1);
    let b = io::read_mesh(&out2).unwrap();
    assert_eq!(a.faces, b.faces);
    assert_eq!(a.positions.len(), b.positions.len());
    let h = v2["mean_edge_length"].as_f64().unwrap();
    for (p, q) in a.positions.iter().zip(&b.positions) {
        let d = ((p[0] - q[0]).powi(2) + (p[1] - q[1]).powi(2) + (p[2] - q[2]).powi(2)).sqrt();
        assert!(d < 0.5 * h, "a vertex moved {d} on an already smooth mesh");
    }
    // segmentation of the denoised cube: its six sides
    let picture = tmp("segments-mesh.png");
    let s = json(&[
        "segment",
        "--mesh",
        out1.to_str().unwrap(),
        "--out",
        labels.to_str().unwrap(),
        "--png",
        picture.to_str().unwrap(),
        "--json",
    ]);
    assert_eq!(s["regions"], 6, "{s}");
    assert!(std::fs::read(&picture).unwrap().starts_with(b"\x89PNG"));
    let l = io::read_mesh(&labels).unwrap();
    let lab = l.face_attribute("label").unwrap();
    assert_eq!(lab.len(), 3072);
    assert_eq!(lab.iter().fold(0.0f64, |m, &x| m.max(x)), 5.0);
    let e = fails(&[
        "segment",
        "--mesh",
        out1.to_str().unwrap(),
        "--out",
        "x.png",
    ]);
    assert!(e.contains(".ply"), "{e}");
    for cmd in ["mesh-denoise", "mesh-inpaint", "features", "segment"] {
        let help = stokes(&[cmd, "--help"]);
        assert!(
            String::from_utf8_lossy(&help.stdout).contains("Example:"),
            "{cmd}"
        );
    }
}

#[test]
fn mesh_inpaint_restores_the_builtin_edge_and_checks_masks() {
    let out = tmp("mi.obj");
    let v = json(&["mesh-inpaint", "--out", out.to_str().unwrap(), "--json"]);
    let w = &v["worst_normal_error_deg"];
    assert!(w["at"].as_f64().unwrap() < 3.0, "{v}");
    assert!(w["plain"].as_f64().unwrap() > 10.0, "{v}");
    assert!(v["unknown_faces"].as_u64().unwrap() > 0);
    // a user mask: errors name the line and the id
    let mesh = tmp("mi-in.obj");
    json(&[
        "mesh-denoise",
        "--out",
        mesh.to_str().unwrap(),
        "--iterations",
        "1",
        "--json",
    ]);
    let mask = tmp("mi-mask.txt");
    std::fs::write(&mask, "# unknown faces\n3\n\n99999\n").unwrap();
    let m = mesh.to_str().unwrap();
    let e = fails(&[
        "mesh-inpaint",
        "--mesh",
        m,
        "--mask",
        mask.to_str().unwrap(),
    ]);
    assert!(e.contains("line 4") && e.contains("99999"), "{e}");
    std::fs::write(&mask, "3\nseven\n").unwrap();
    let e = fails(&[
        "mesh-inpaint",
        "--mesh",
        m,
        "--mask",
        mask.to_str().unwrap(),
    ]);
    assert!(e.contains("line 2") && e.contains("seven"), "{e}");
    fails(&["mesh-inpaint", "--mesh", m]);
    std::fs::write(&mask, "3\n4\n5\n").unwrap();
    let v = json(&[
        "mesh-inpaint",
        "--mesh",
        m,
        "--mask",
        mask.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--json",
    ]);
    assert_eq!(v["unknown_faces"], 3);
    assert_eq!(io::read_mesh(&out).unwrap().positions.len(), 1538);
}

#[test]
fn features_on_builtin_voxel_shapes() {
    let (out, normals) = (tmp("features.ply"), tmp("features-n.ply"));
    let v = json(&[
        "features",
        "--out",
        out.to_str().unwrap(),
        "--normals",
        normals.to_str().unwrap(),
        "--json",
    ]);
    let surfels = v["surfels"].as_u64().unwrap() as usize;
    let feature = v["feature_surfels"].as_u64().unwrap() as usize;
    assert!(feature > 0 && feature < surfels / 2, "{v}");
    let m = io::read_mesh(&out).unwrap();
    assert_eq!(m.faces.len(), surfels);
    assert!(m.face_colors.is_some());
    for k in ["nx", "ny", "nz", "v"] {
        assert_eq!(m.face_attribute(k).unwrap().len(), surfels, "{k}");
    }
    assert!(io::read_mesh(&normals).unwrap().face_colors.is_some());
    // a ball has no sharp feature
    let b = json(&[
        "features",
        "--implicit",
        "ball",
        "--out",
        out.to_str().unwrap(),
        "--json",
    ]);
    assert_eq!(b["feature_surfels"], 0, "{b}");
    let c = json(&[
        "features",
        "--implicit",
        "cylinder",
        "--out",
        out.to_str().unwrap(),
        "--json",
    ]);
    assert!(c["feature_surfels"].as_u64().unwrap() > 0);
    fails(&["features", "--out", "x.obj"]);
    fails(&[
        "features",
        "--radius",
        "0.2",
        "--out",
        out.to_str().unwrap(),
    ]);
}

#[test]
fn gallery_writes_every_picture_and_plot() {
    let dir = tmp("gallery");
    let out = stokes(&["gallery", "--small", "--out", dir.to_str().unwrap()]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{err}");
    let printed: Vec<String> = String::from_utf8_lossy(&out.stdout)
        .lines()
        .map(String::from)
        .collect();
    let pngs = [
        "denoise-input.png",
        "denoise-output.png",
        "denoise-edges.png",
        "segments.png",
        "torus.png",
        "klein-bottle.png",
        "genus2.png",
        "voxel-torus.png",
        "torus-eigenfunctions.png",
        "genus2-generators.png",
        "harmonic-torus.png",
        "helmholtz-hodge.png",
        "helmholtz-hodge-editing.png",
        "crossfield-cube.png",
        "crossfield-smoothest.png",
        "ricci-layout.png",
        "ricci-u.png",
    ];
    let svgs = [
        "at-energy.svg",
        "ricci-convergence.svg",
        "poisson-convergence.svg",
    ];
    assert_eq!(printed.len(), pngs.len() + svgs.len(), "{printed:?}");
    for name in pngs {
        let p = dir.join(name);
        assert!(
            printed.contains(&p.display().to_string()),
            "{name} not printed"
        );
        let bytes = std::fs::read(&p).unwrap();
        assert!(bytes.starts_with(b"\x89PNG\r\n\x1a\n"), "{name}");
        let img = stokes_complex::raster::read_image(&p).unwrap();
        assert!(img.width() >= 48 && img.height() >= 48, "{name}");
        // not a blank picture
        let d = img.data();
        let (lo, hi) = d
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| {
                (a.min(v), b.max(v))
            });
        assert!(hi - lo > 0.2, "{name} is blank");
    }
    for name in svgs {
        let p = dir.join(name);
        assert!(
            printed.contains(&p.display().to_string()),
            "{name} not printed"
        );
        let text = std::fs::read_to_string(&p).unwrap();
        assert!(
            text.starts_with("<svg xmlns=\"http://www.w3.org/2000/svg\""),
            "{name}"
        );
        assert!(text.trim_end().ends_with("</svg>"), "{name}");
        assert_eq!(text.matches("<svg").count(), 1, "{name}");
        assert!(text.contains("<polyline"), "{name}");
    }
    // the invariants the pictures show: the 8 cube-corner cones of index 1, the smoothest
    // field's indices summing to 4χ = −8 on genus 2, b₁ = 2 harmonic forms on the torus and
    // 2g = 4 generator loops on genus 2
    assert!(
        err.contains("cube sphere: 8 singularities (indices [1, 1, 1, 1, 1, 1, 1, 1])"),
        "{err}"
    );
    assert!(err.contains("index sum -8 (4χ = -8)"), "{err}");
    assert!(err.contains("2 forms"), "{err}");
    assert!(err.contains("4 loops"), "{err}");
    // the fitted Poisson rate is second order
    let poisson = std::fs::read_to_string(dir.join("poisson-convergence.svg")).unwrap();
    let rate: f64 = poisson
        .split("max |u − z|, rate ")
        .nth(1)
        .and_then(|t| t.split('<').next())
        .and_then(|t| t.parse().ok())
        .expect("a rate in the legend");
    assert!((1.5..2.6).contains(&rate), "rate {rate}");
    let help = stokes(&["gallery", "--help"]);
    assert!(String::from_utf8_lossy(&help.stdout).contains("Example:"));
    // an output directory that is a file: one line naming it, nothing written
    let file = tmp("gallery-not-a-dir");
    std::fs::write(&file, b"x").unwrap();
    let err = fails(&["gallery", "--small", "--out", file.to_str().unwrap()]);
    assert!(err.contains("gallery-not-a-dir"), "{err}");
}

#[test]
fn wedge_and_whitney_operators() {
    let beta = tmp("beta.txt");
    // the built-in sphere has 1920 edges
    let values: Vec<String> = (0..1920)
        .map(|i| format!("{}", (i % 5) as f64 - 2.0))
        .collect();
    std::fs::write(&beta, values.join("\n")).unwrap();
    let out = tmp("wedge11.mtx");
    let s = json(&[
        "operator",
        "--builtin",
        "sphere",
        "--op",
        "wedge11",
        "--form",
        beta.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--json",
    ]);
    assert_eq!(
        (s["rows"].as_u64(), s["columns"].as_u64()),
        (Some(1280), Some(1920))
    );
    assert_eq!(s["row_cells"], "primal 2-cells");
    let m = std::fs::read_to_string(&out).unwrap();
    assert!(m.starts_with("%%MatrixMarket matrix coordinate real general"));
    let out1 = tmp("whitney1.mtx");
    let s = json(&[
        "operator",
        "--builtin",
        "sphere",
        "--op",
        "whitney-mass1",
        "--out",
        out1.to_str().unwrap(),
        "--json",
    ]);
    assert_eq!(s["diagonal"], false);
    // a wedge without its β, β of the wrong length, --form on an operator that takes none
    assert!(
        fails(&[
            "operator",
            "--builtin",
            "sphere",
            "--op",
            "wedge11",
            "--out",
            out.to_str().unwrap()
        ])
        .contains("--form")
    );
    let short = tmp("short.txt");
    std::fs::write(&short, "1 2 3").unwrap();
    assert!(
        fails(&[
            "operator",
            "--builtin",
            "sphere",
            "--op",
            "wedge01",
            "--form",
            short.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
        ])
        .contains("3 form values for 1920 edges")
    );
    assert!(
        fails(&[
            "operator",
            "--builtin",
            "sphere",
            "--op",
            "d0",
            "--form",
            beta.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
        ])
        .contains("--form applies to")
    );
}

#[test]
fn exit_statuses_and_quiet() {
    let out = tmp("flat-capped.obj");
    // a numerical failure (the iteration cap) exits with 3, one line, no file left behind
    let r = stokes(&[
        "ricci",
        "--out",
        out.to_str().unwrap(),
        "--max-iterations",
        "1",
        "--quiet",
    ]);
    assert_eq!(r.status.code(), Some(3));
    let err = String::from_utf8_lossy(&r.stderr).to_string();
    assert_eq!(err.trim_end().lines().count(), 1, "{err}");
    assert!(err.contains("did not converge"), "{err}");
    assert!(!out.exists());
    // usage errors are clap's status 2
    assert_eq!(stokes(&["ricci", "--no-such-flag"]).status.code(), Some(2));
    assert_eq!(stokes(&["no-such-command"]).status.code(), Some(2));
    // bad input is 1
    fails(&["info", "--mesh", "/no/such/file.obj"]);
    // --quiet leaves stderr empty on success
    let r = stokes(&["ricci", "--out", out.to_str().unwrap(), "--quiet"]);
    assert!(r.status.success());
    assert!(
        r.stderr.is_empty(),
        "{}",
        String::from_utf8_lossy(&r.stderr)
    );
    assert!(out.exists());
}

#[test]
fn homology_chains_of_the_klein_bottle() {
    let out = tmp("klein-chains.json");
    let s = json(&[
        "homology",
        "--builtin",
        "klein-bottle",
        "--chains",
        out.to_str().unwrap(),
        "--json",
    ]);
    assert_eq!(s["torsion"], serde_json::json!([[], [2], []]));
    let chains: Value = serde_json::from_str(&std::fs::read_to_string(&out).unwrap()).unwrap();
    let orders: Vec<u64> = chains["degrees"][1]["generators"]
        .as_array()
        .unwrap()
        .iter()
        .map(|g| g["order"].as_u64().unwrap())
        .collect();
    assert_eq!(orders, vec![0, 2]); // one free class, one of order 2
    // the order-2 class comes with σ, ∂σ = 2γ: a non-empty 2-chain
    assert!(
        !chains["degrees"][1]["generators"][1]["bounding"]
            .as_array()
            .unwrap()
            .is_empty()
    );
    assert!(
        chains["degrees"][2]["generators"]
            .as_array()
            .unwrap()
            .is_empty()
    );
}

#[test]
fn homology_draws_its_generators() {
    let png = tmp("generators.png");
    let out = stokes(&["homology", "--png", png.to_str().unwrap(), "--quiet"]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let bytes = std::fs::read(&png).unwrap();
    assert!(bytes.starts_with(b"\x89PNG\r\n\x1a\n"));
    let bad = tmp("tets.png");
    assert!(
        fails(&[
            "homology",
            "--builtin",
            "cube-tets",
            "--png",
            bad.to_str().unwrap()
        ])
        .contains("surface")
    );
    assert!(!bad.exists());
}

#[test]
fn harmonic_forms_of_voxel_and_pixel_sets() {
    let s = json(&["harmonic", "--builtin", "voxel-torus", "--json", "--quiet"]);
    assert_eq!(
        (s["count"].as_u64(), s["betti1"].as_u64()),
        (Some(1), Some(1))
    );
    assert!(s["closed_residual"].as_f64().unwrap() < 1e-10);
    assert!(s["coclosed_residual"].as_f64().unwrap() < 1e-9);
    // a white ring on black: the pixels above the threshold form an annulus, b₁ = 1
    let n = 24;
    let data: Vec<f64> = (0..n * n)
        .map(|i| {
            let (x, y) = ((i % n) as f64 - 11.5, (i / n) as f64 - 11.5);
            let r = (x * x + y * y).sqrt();
            if (4.0..10.0).contains(&r) { 1.0 } else { 0.0 }
        })
        .collect();
    let png = tmp("ring.png");
    stokes_complex::raster::write_image(
        &png,
        &stokes_complex::Image::new(n, n, 1, data).unwrap(),
        8,
    )
    .unwrap();
    let s = json(&[
        "harmonic",
        "--image",
        png.to_str().unwrap(),
        "--threshold",
        "128",
        "--json",
    ]);
    assert_eq!(s["count"].as_u64(), Some(1));
    assert_eq!(s["kind"], "pixel set");
    let out = tmp("no.ply");
    assert!(
        fails(&[
            "harmonic",
            "--builtin",
            "voxel-torus",
            "--out",
            out.to_str().unwrap()
        ])
        .contains("surface mesh")
    );
}

#[test]
fn crossfield_aligned_and_on_vertices() {
    // the curvature-aligned cross field on a torus: Σ k = 4χ = 0
    let torus = stokes_complex::generators::torus(4.0, 1.0, 48, 12).unwrap();
    let tp = write_surface("cf-aligned-torus.obj", &torus);
    let v = json(&[
        "crossfield",
        "--mesh",
        tp.to_str().unwrap(),
        "--smoothest",
        "--aligned",
        "--out",
        tmp("cf-aligned.ply").to_str().unwrap(),
        "--json",
    ]);
    assert_eq!(v["method"], "aligned");
    assert_eq!(v["index_sum"], 0);
    // the smoothest vertex field on the built-in cube sphere: singular faces, Σ k = 4χ = 8
    let ply = tmp("cf-vertices.ply");
    let v = json(&[
        "crossfield",
        "--on",
        "vertices",
        "--out",
        ply.to_str().unwrap(),
        "--json",
    ]);
    assert_eq!(v["on"], "vertices");
    assert_eq!(v["index_sum"], 8);
    let sing = v["singularities"].as_array().unwrap();
    assert!(sing.iter().all(|s| s["face"].as_u64().is_some()));
    let m = io::read_mesh(&ply).unwrap();
    let k = m.face_attribute("singularity_index").unwrap();
    assert_eq!(k.iter().sum::<f64>(), 8.0);
    assert_eq!(
        m.vertex_attribute("field_angle").unwrap().len(),
        m.positions.len()
    );
    // refused combinations: one line each
    let e = fails(&["crossfield", "--on", "vertices", "--aligned"]);
    assert!(e.contains("vertices"), "{e}");
    let e = fails(&["crossfield", "--aligned", "--n", "3"]);
    assert!(e.contains("even"), "{e}");
    let e = fails(&["crossfield", "--aligned", "--singularities", "0:8"]);
    assert!(e.contains("exclude"), "{e}");
}
