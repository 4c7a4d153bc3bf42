//! `stokes denoise --volume | --mesh | --graph` and `stokes segment --volume` (issue 17):
//! runs on small inputs, the output conventions, and the bad inputs (exit status 1, one
//! line on stderr, no output file).

use serde_json::Value;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use stokes_complex::io::vol::{GrayVolume, write_volume};
use stokes_complex::io::{MeshData, medit};
use stokes_complex::{CellComplex, Embedding, FaceList, generators};

fn stokes(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_stokes"))
        .args(args)
        .output()
        .expect("run stokes")
}

fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("stokes-at-every-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d.join(name)
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

fn json(args: &[&str]) -> Value {
    let out = stokes(args);
    assert!(
        out.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).expect("one JSON object")
}

/// Exit status 1, one line on stderr (naming `needle`), and `out` not created.
fn refused(args: &[&str], out: &Path, needle: &str) {
    let o = stokes(args);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(1), "{args:?}: {err}");
    assert_eq!(err.trim_end().lines().count(), 1, "one line: {err}");
    assert!(err.contains(needle), "{err} should name {needle}");
    assert!(!out.exists(), "{} must not be written", out.display());
}

/// A tiny Gaussian-ish noise without dependencies (a fixed LCG and Box–Muller).
fn noise(n: usize, sigma: f64, seed: u64) -> Vec<f64> {
    let mut st = seed;
    let mut u = || {
        st = st
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        ((st >> 11) as f64 + 0.5) / (1u64 << 53) as f64
    };
    (0..n)
        .map(|_| sigma * (-2.0 * u().ln()).sqrt() * (std::f64::consts::TAU * u()).cos())
        .collect()
}

fn lines(p: &Path) -> Vec<Vec<f64>> {
    std::fs::read_to_string(p)
        .unwrap()
        .lines()
        .map(|l| l.split_whitespace().map(|t| t.parse().unwrap()).collect())
        .collect()
}

#[test]
fn graph_path_with_defaults() {
    // a 400-vertex path, 0 then 0.5 (jump at edge 199), σ = 0.1
    let n = 400;
    let edges = tmp("path.txt");
    let signal = tmp("path-signal.txt");
    let (out, v) = (tmp("path-u.txt"), tmp("path-v.txt"));
    std::fs::write(
        &edges,
        (0..n - 1)
            .map(|i| format!("{i} {}\n", i + 1))
            .collect::<String>(),
    )
    .unwrap();
    let clean: Vec<f64> = (0..n).map(|i| if i < 200 { 0.0 } else { 0.5 }).collect();
    let noisy: Vec<f64> = clean
        .iter()
        .zip(noise(n, 0.1, 3))
        .map(|(c, e)| c + e)
        .collect();
    std::fs::write(
        &signal,
        noisy.iter().map(|x| format!("{x}\n")).collect::<String>(),
    )
    .unwrap();
    let j = json(&[
        "denoise",
        "--graph",
        s(&edges),
        "--signal",
        s(&signal),
        "--out",
        s(&out),
        "--edges",
        s(&v),
        "--json",
    ]);
    assert_eq!(j["vertices"], 400);
    assert_eq!(j["alpha"], 0.0075, "the graph default α");
    assert!(j["stages"].as_array().unwrap().len() == 4);
    let u = lines(&out);
    let vv = lines(&v);
    assert_eq!((u.len(), vv.len()), (400, 399));
    let rms = |a: &[f64]| {
        (a.iter()
            .zip(&clean)
            .map(|(x, y)| (x - y) * (x - y))
            .sum::<f64>()
            / n as f64)
            .sqrt()
    };
    let u: Vec<f64> = u.iter().map(|l| l[0]).collect();
    assert!(rms(&noisy) >= 4.0 * rms(&u), "{} {}", rms(&noisy), rms(&u));
    assert!(vv[199][0] < 0.5, "v on the jump edge: {}", vv[199][0]);
    assert!(
        vv.iter()
            .enumerate()
            .filter(|(e, _)| *e != 199)
            .all(|(_, x)| x[0] > 0.5)
    );
    // the text output says per stage whether it converged or stopped at the cap
    let o = stokes(&[
        "denoise",
        "--graph",
        s(&edges),
        "--signal",
        s(&signal),
        "--out",
        s(&out),
    ]);
    let text = String::from_utf8_lossy(&o.stdout);
    assert_eq!(text.matches("stage λ=").count(), 4, "{text}");
    assert!(text.contains("converged after") || text.contains("stopped at the cap"));
}

#[test]
fn graph_bad_inputs() {
    let signal = tmp("bad-signal.txt");
    std::fs::write(&signal, "0\n1\n0.5\n").unwrap();
    let out = tmp("bad-u.txt");
    let edges = tmp("bad-range.txt");
    std::fs::write(&edges, "0 1\n1 3\n").unwrap();
    refused(
        &[
            "denoise",
            "--graph",
            s(&edges),
            "--signal",
            s(&signal),
            "--out",
            s(&out),
        ],
        &out,
        "line 2: vertex 3 is out of range",
    );
    std::fs::write(&edges, "0 1 1\n1 2 0\n").unwrap();
    refused(
        &[
            "denoise",
            "--graph",
            s(&edges),
            "--signal",
            s(&signal),
            "--out",
            s(&out),
        ],
        &out,
        "line 2: edge (1, 2) has length 0",
    );
}

fn write_tets(path: &Path, n: usize) -> (usize, Vec<f64>) {
    let cube = generators::cube_tetrahedra(n, 1.0).unwrap();
    let tets: Vec<[u32; 4]> = (0..cube.num_cells(3))
        .map(|t| {
            let v = cube.cell_vertices(3, t);
            [v[0], v[1], v[2], v[3]]
        })
        .collect();
    let x: Vec<f64> = tets
        .iter()
        .map(|t| {
            t.iter()
                .map(|&v| cube.vertex_position(v as usize)[0])
                .sum::<f64>()
                / 4.0
        })
        .collect();
    let mut m = MeshData::new(cube.positions().to_vec(), FaceList::new());
    m.tets = tets;
    let mut bytes = Vec::new();
    medit::write(&mut bytes, &m).unwrap();
    std::fs::write(path, bytes).unwrap();
    (x.len(), x)
}

#[test]
fn tetrahedra_two_channels_and_a_wrong_signal() {
    let mesh = tmp("cube.mesh");
    let (nt, x) = write_tets(&mesh, 4);
    let e = noise(2 * nt, 0.1, 5);
    let signal = tmp("tets.txt");
    std::fs::write(
        &signal,
        (0..nt)
            .map(|t| {
                let c = if x[t] < 0.5 { 0.2 } else { 0.7 };
                format!("{} {}\n", c + e[t], 1.0 - c + e[nt + t])
            })
            .collect::<String>(),
    )
    .unwrap();
    let (out, v) = (tmp("tets-u.txt"), tmp("tets-v.txt"));
    let j = json(&[
        "denoise",
        "--mesh",
        s(&mesh),
        "--signal",
        s(&signal),
        "--out",
        s(&out),
        "--edges",
        s(&v),
        "--json",
    ]);
    assert_eq!(j["tetrahedra"], nt);
    assert_eq!(j["channels"], 2);
    let u = lines(&out);
    assert_eq!(u.len(), nt);
    assert!(u.iter().all(|l| l.len() == 2));
    assert_eq!(lines(&v).len(), 125);
    // a signal with one line too few
    let short = tmp("tets-short.txt");
    std::fs::write(&short, "0.5\n".repeat(nt - 1)).unwrap();
    let out2 = tmp("tets-u2.txt");
    refused(
        &[
            "denoise",
            "--mesh",
            s(&mesh),
            "--signal",
            s(&short),
            "--out",
            s(&out2),
        ],
        &out2,
        "tetrahedra",
    );
}

fn two_boxes(n: usize, sigma: f64) -> (GrayVolume, GrayVolume) {
    let mut clean = Vec::new();
    for z in 0..n {
        for y in 0..n {
            for x in 0..n {
                let inside = (2..n - 2).contains(&y) && (2..n - 2).contains(&z);
                clean.push(if inside && (2..n / 2 - 1).contains(&x) {
                    0.4
                } else if inside && (n / 2 + 1..n - 2).contains(&x) {
                    0.8
                } else {
                    0.1
                });
            }
        }
    }
    let q = |x: f64| (x.clamp(0.0, 1.0) * 255.0).round() as u8;
    let e = noise(clean.len(), sigma, 9);
    let noisy = clean.iter().zip(&e).map(|(c, e)| q(c + e)).collect();
    (
        GrayVolume::new([n, n, n], clean.iter().map(|&c| q(c)).collect(), 1.0).unwrap(),
        GrayVolume::new([n, n, n], noisy, 1.0).unwrap(),
    )
}

#[test]
fn volume_to_slices_with_reference_and_edges() {
    let (clean, noisy) = two_boxes(14, 0.1);
    let (input, reference) = (tmp("boxes.vol"), tmp("boxes-clean.vol"));
    write_volume(&input, &noisy).unwrap();
    write_volume(&reference, &clean).unwrap();
    let dir = tmp("boxes-out");
    let edges = tmp("boxes-edges.vol");
    let j = json(&[
        "denoise",
        "--volume",
        s(&input),
        "--out",
        s(&dir),
        "--reference",
        s(&reference),
        "--edges",
        s(&edges),
        "--json",
    ]);
    for k in ["psnr_input", "psnr_output", "iterations", "seconds"] {
        assert!(j[k].is_number(), "{k}: {j}");
    }
    assert!(
        j["psnr_output"].as_f64().unwrap() > j["psnr_input"].as_f64().unwrap() + 5.0,
        "{j}"
    );
    let mut names: Vec<String> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().into_string().unwrap())
        .collect();
    names.sort();
    let expected: Vec<String> = (0..14).map(|z| format!("slice_{z:03}.png")).collect();
    assert_eq!(names, expected);
    let slice = stokes_complex::raster::read_image(&dir.join("slice_007.png")).unwrap();
    assert_eq!(
        (slice.width(), slice.height(), slice.channels()),
        (14, 14, 1)
    );
    assert!(edges.exists());
    // the slice directory reads back as a volume: denoise it again into a .vol
    let again = tmp("boxes-again.vol");
    json(&["denoise", "--volume", s(&dir), "--out", s(&again), "--json"]);
    assert!(again.exists());
    // segmentation: background and the two boxes
    let labels = tmp("labels.vol");
    let j = json(&[
        "segment",
        "--volume",
        s(&input),
        "--out",
        s(&labels),
        "--json",
    ]);
    assert!(j["regions"].as_u64().unwrap() >= 3, "{j}");
    assert!(labels.exists());
}

#[test]
fn volume_and_mask_of_different_sizes() {
    let (_, noisy) = two_boxes(8, 0.1);
    let (_, small) = two_boxes(6, 0.1);
    let (input, mask) = (tmp("m-in.vol"), tmp("m-mask.vol"));
    write_volume(&input, &noisy).unwrap();
    write_volume(&mask, &small).unwrap();
    let out = tmp("m-out.vol");
    refused(
        &[
            "denoise",
            "--volume",
            s(&input),
            "--mask",
            s(&mask),
            "--out",
            s(&out),
        ],
        &out,
        "mask",
    );
}
