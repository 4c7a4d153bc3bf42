//! Every iterative method says whether it converged: a cap is exit status 3 with the residual
//! in `--json`, or an `Ok` result whose `--json` says `converged: false`; nothing is claimed
//! that does not hold (Poincaré–Hopf on a surface with boundary).

use serde_json::Value;
use std::path::PathBuf;
use std::process::{Command, Output};
use stokes_complex::io;

fn stokes(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_stokes"))
        .args(args)
        .output()
        .expect("run stokes")
}

fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("stokes-honest-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d.join(name)
}

/// Runs a command that must succeed and print one JSON object.
fn json(args: &[&str]) -> Value {
    let out = stokes(args);
    assert!(
        out.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).expect("stdout is exactly one JSON object")
}

/// Runs a command that must fail with exit status 3 (a numerical failure) with one line on
/// stderr; returns stdout and that line.
fn numerical_failure(args: &[&str]) -> (String, String) {
    let out = stokes(args);
    let err = String::from_utf8_lossy(&out.stderr).to_string();
    assert_eq!(out.status.code(), Some(3), "{args:?}: {err}");
    let line = err.trim_end().lines().last().unwrap_or("").to_string();
    (String::from_utf8_lossy(&out.stdout).to_string(), line)
}

#[test]
fn ricci_at_its_cap_exits_3_with_the_residual_in_json() {
    let out = tmp("capped.obj");
    let o = out.to_str().unwrap();
    // the built-in cube sphere, one Newton step
    let (stdout, err) =
        numerical_failure(&["ricci", "--max-iterations", "1", "--json", "--out", o]);
    let v: Value = serde_json::from_str(&stdout).expect("one JSON object on stdout");
    assert_eq!(v["converged"], false);
    assert_eq!(v["iterations"], 1);
    let residual = v["max_curvature_error"].as_f64().unwrap();
    assert!(residual > v["tolerance"].as_f64().unwrap() && residual < 1.0);
    assert!(err.contains("did not converge"), "{err}");
    assert!(
        !out.exists(),
        "no layout is written for a metric that did not converge"
    );
    // a thin torus with cones of ±3 quarter turns: the inversive packing and vertex scaling
    // without flips take steps cut short by a degenerating face; at the cap they used to
    // report that face's triangle inequality (exit 1) about a step never taken
    let mesh = tmp("thin-torus.obj");
    let torus = stokes_complex::generators::torus(2.0, 0.3, 40, 8).unwrap();
    io::write_mesh(&mesh, &io::MeshData::from_surface(&torus)).unwrap();
    let m = mesh.to_str().unwrap();
    for flags in [["--scheme", "inversive"], ["--no-flips", "--quiet"]] {
        let mut args = vec!["ricci", "--mesh", m, "--cones", "0:3,1:-3"];
        args.extend(flags);
        args.extend(["--max-iterations", "2", "--json", "--out", o]);
        let (stdout, err) = numerical_failure(&args);
        let v: Value = serde_json::from_str(&stdout).expect("one JSON object on stdout");
        assert_eq!(v["converged"], false, "{flags:?}");
        assert_eq!(v["iterations"], 2, "{flags:?}");
        assert!(
            v["max_curvature_error"].as_f64().unwrap() > 1e-3,
            "{flags:?}"
        );
        let face = v["limiting_face"]
            .as_u64()
            .expect("the face that cut the step short");
        assert!(face < torus.num_faces() as u64);
        assert!(err.contains("did not converge"), "{flags:?}: {err}");
        assert!(err.contains(&format!("face {face}")), "{err}");
        assert!(!out.exists());
    }
}

#[test]
fn crossfield_reports_the_index_sum_and_n_chi_and_whether_they_agree() {
    // a flat square (χ = 1, with boundary): its smoothest cross field is parallel, no
    // singularity, so Σ index = 0 ≠ 4χ = 4
    let n = 6;
    let mut text = String::new();
    for j in 0..=n {
        for i in 0..=n {
            text += &format!("v {} {} 0\n", i as f64 / n as f64, j as f64 / n as f64);
        }
    }
    let v = |i: usize, j: usize| j * (n + 1) + i + 1;
    for j in 0..n {
        for i in 0..n {
            text += &format!("f {} {} {}\n", v(i, j), v(i + 1, j), v(i + 1, j + 1));
            text += &format!("f {} {} {}\n", v(i, j), v(i + 1, j + 1), v(i, j + 1));
        }
    }
    let square = tmp("square.obj");
    std::fs::write(&square, text).unwrap();
    let ply = tmp("square-field.ply");
    let (s, p) = (square.to_str().unwrap(), ply.to_str().unwrap());
    for on in ["faces", "vertices"] {
        let j = json(&["crossfield", "--mesh", s, "--on", on, "--out", p, "--json"]);
        assert_eq!(j["euler_characteristic"], 1, "{on}");
        assert_eq!(j["index_sum"], 0, "{on}");
        assert_eq!(j["n_chi"], 4, "{on}");
        assert_eq!(j["index_sum_is_n_chi"], false, "{on}");
        assert_eq!(j["boundary"], true, "{on}");
        let out = stokes(&["crossfield", "--mesh", s, "--on", on, "--out", p]);
        let text = String::from_utf8_lossy(&out.stdout);
        assert!(text.contains("sum 0 ≠ nχ = 4"), "{on}: {text}");
        assert!(!text.contains("= nχ)"), "{on}: {text}");
    }
    // on the closed built-in sphere Poincaré–Hopf holds and is said to
    let j = json(&["crossfield", "--out", p, "--json"]);
    assert_eq!(j["index_sum"], 8);
    assert_eq!(j["n_chi"], 8);
    assert_eq!(j["index_sum_is_n_chi"], true);
    assert_eq!(j["boundary"], false);
    let text = String::from_utf8_lossy(&stokes(&["crossfield", "--out", p]).stdout).to_string();
    assert!(text.contains("sum 8 = nχ"), "{text}");
}

#[test]
fn features_report_which_alternations_stopped_at_their_cap() {
    let out = tmp("features.ply");
    let j = json(&["features", "--out", out.to_str().unwrap(), "--json"]);
    let stages = j["stages"].as_array().unwrap();
    assert_eq!(stages.len(), j["eps"].as_array().unwrap().len());
    let mut all = true;
    for s in stages {
        // converged ⇔ the last change of v is below the tolerance (10⁻³); else the cap (10)
        let dv = s["max_dv"].as_f64().unwrap();
        let converged = s["converged"].as_bool().unwrap();
        assert_eq!(converged, dv < 1e-3, "{s}");
        if !converged {
            assert_eq!(s["iterations"], 10, "{s}");
        }
        all &= converged;
    }
    assert_eq!(j["converged"], all);
    assert_eq!(j["zero_normals"], 0);
}

#[test]
fn mesh_denoise_says_when_its_rounds_stop_at_the_cap() {
    let out = tmp("denoised.obj");
    let o = out.to_str().unwrap();
    // one round cannot bring the vertex moves below the tolerance
    let j = json(&["mesh-denoise", "--iterations", "1", "--out", o, "--json"]);
    assert_eq!(j["converged"], false);
    let rounds = j["rounds"].as_array().unwrap();
    assert_eq!(rounds.len(), 1);
    assert!(rounds[0]["max_move"].as_f64().unwrap() >= j["tol"].as_f64().unwrap());
    assert_eq!(j["zero_normals"], 0);
    let text =
        String::from_utf8_lossy(&stokes(&["mesh-denoise", "--iterations", "1", "--out", o]).stdout)
            .to_string();
    assert!(text.contains("not converged"), "{text}");
    // the default cap suffices: the last round moved less than the tolerance
    let j = json(&["mesh-denoise", "--out", o, "--json"]);
    assert_eq!(j["converged"], true);
    let rounds = j["rounds"].as_array().unwrap();
    let last = rounds.last().unwrap()["max_move"].as_f64().unwrap();
    assert!(last < j["tol"].as_f64().unwrap());
    let at_all = rounds.iter().all(|r| r["at_converged"] == true);
    assert_eq!(j["at_converged"], at_all);
}
