//! `stokes denoise` without parameters (σ̂, λ ∝ σ̂², α by the discrepancy principle),
//! `--params classic`, `segment --merge` and `denoise --coarse-to-fine` on small synthetic
//! images written by the tests.

use serde_json::Value;
use std::path::PathBuf;
use std::process::{Command, Output};
use stokes_complex::Image;
use stokes_complex::raster::write_image;
use stokes_phasefield::synthetic;

fn stokes(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_stokes"))
        .args(args)
        .output()
        .expect("run stokes")
}

fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("stokes-at-photo-{}", std::process::id()));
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

/// A noisy 48² grey scene and its clean version, written as PNG files.
fn scene(sigma: f64, tag: &str) -> (String, String) {
    let clean = synthetic::shapes(48, 48, 1);
    let noisy = synthetic::gaussian_noise(&clean, sigma, 21);
    let (c, n) = (
        tmp(&format!("{tag}-clean.png")),
        tmp(&format!("{tag}-noisy.png")),
    );
    write_image(&c, &clean, 8).unwrap();
    write_image(&n, &noisy, 8).unwrap();
    (c.display().to_string(), n.display().to_string())
}

#[test]
fn denoise_without_parameters_estimates_sigma_and_chooses_alpha_and_lambda() {
    let (clean, noisy) = scene(0.2, "auto");
    let out = tmp("auto-u.png");
    let out = out.to_str().unwrap();
    let auto = json(&[
        "denoise",
        "--image",
        &noisy,
        "--reference",
        &clean,
        "--out",
        out,
        "--json",
    ]);
    let p = &auto["params"];
    assert_eq!(p["rule"], "discrepancy", "{p}");
    let sigma = p["sigma"].as_f64().unwrap();
    assert!((sigma / 0.2 - 1.0).abs() < 0.15, "σ̂ {sigma}");
    // the run reports the parameters it used, and they are the chosen ones
    assert_eq!(auto["alpha"], p["alpha"]);
    assert_eq!(auto["lambda"][0], p["lambda"]);
    let lambda = p["lambda"].as_f64().unwrap();
    assert!(
        (lambda - 0.01 * (sigma / 0.1).powi(2)).abs() < 1e-12,
        "λ {lambda}"
    );
    let n = p["evaluations"].as_u64().unwrap();
    assert!((1..=6).contains(&n), "{n} evaluations");
    assert_eq!(p["tried"].as_array().unwrap().len() as u64, n);
    // the residual it claims is within tolerance of the target when it says converged
    if p["converged"].as_bool().unwrap() {
        let (r, t) = (
            p["residual"].as_f64().unwrap(),
            p["target_residual"].as_f64().unwrap(),
        );
        assert!((r / t - 1.0).abs() <= 0.03 + 1e-12, "{r} vs {t}");
    }
    let classic = json(&[
        "denoise",
        "--image",
        &noisy,
        "--reference",
        &clean,
        "--out",
        out,
        "--json",
        "--params",
        "classic",
    ]);
    assert_eq!(classic["params"]["rule"], "classic");
    assert_eq!(classic["alpha"], 0.1);
    let (pa, pc, pin) = (
        auto["psnr_output"].as_f64().unwrap(),
        classic["psnr_output"].as_f64().unwrap(),
        auto["psnr_input"].as_f64().unwrap(),
    );
    println!("σ = 0.2: input {pin:.2} dB, classic {pc:.2} dB, auto {pa:.2} dB ({p})");
    assert!(pa > pin + 6.0, "auto {pa} vs input {pin}");
    assert!(pa > pc, "auto {pa} vs classic {pc}");
    // explicit parameters keep their meaning
    let explicit = json(&[
        "denoise", "--image", &noisy, "--out", out, "--json", "--alpha", "0.2",
    ]);
    assert_eq!(explicit["params"]["rule"], "explicit");
    assert_eq!(explicit["alpha"], 0.2);
    assert_eq!(explicit["lambda"][0], 0.01);
}

#[test]
fn params_auto_with_an_explicit_alpha_is_a_usage_error() {
    let (_, noisy) = scene(0.1, "usage");
    let out = tmp("usage-u.png");
    let o = stokes(&[
        "denoise",
        "--image",
        &noisy,
        "--out",
        out.to_str().unwrap(),
        "--params",
        "auto",
        "--alpha",
        "0.3",
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(!out.exists());
}

#[test]
fn coarse_to_fine_needs_a_mask_and_fills_a_large_hole() {
    let n = 64;
    let clean = Image::new(
        n,
        n,
        1,
        (0..n * n)
            .map(|p| if p % n < n / 2 { 0.2 } else { 0.8 })
            .collect(),
    )
    .unwrap();
    let hole = |p: usize| {
        let (x, y) = ((p % n) as f64 + 0.5 - 32.0, (p / n) as f64 + 0.5 - 32.0);
        x * x + y * y < 18.0 * 18.0
    };
    let mask = Image::new(
        n,
        n,
        1,
        (0..n * n)
            .map(|p| if hole(p) { 0.0 } else { 1.0 })
            .collect(),
    )
    .unwrap();
    let (ci, mi) = (tmp("c2f-clean.png"), tmp("c2f-mask.png"));
    write_image(&ci, &clean, 8).unwrap();
    write_image(&mi, &mask, 8).unwrap();
    let out = tmp("c2f-u.png");
    let (ci, mi, o) = (
        ci.to_str().unwrap(),
        mi.to_str().unwrap(),
        out.to_str().unwrap(),
    );
    // without a mask: one line, exit 1, nothing written
    let bad = stokes(&["denoise", "--image", ci, "--out", o, "--coarse-to-fine"]);
    assert_eq!(bad.status.code(), Some(1));
    assert_eq!(
        String::from_utf8_lossy(&bad.stderr)
            .trim_end()
            .lines()
            .count(),
        1
    );
    assert!(!out.exists());
    let fine = json(&[
        "denoise",
        "--image",
        ci,
        "--mask",
        mi,
        "--reference",
        ci,
        "--out",
        o,
        "--json",
    ]);
    let c2f = json(&[
        "denoise",
        "--image",
        ci,
        "--mask",
        mi,
        "--reference",
        ci,
        "--out",
        o,
        "--json",
        "--coarse-to-fine",
    ]);
    assert_eq!(c2f["coarse_to_fine_levels"], 2);
    let (pf, pc) = (
        fine["psnr_output"].as_f64().unwrap(),
        c2f["psnr_output"].as_f64().unwrap(),
    );
    println!("hole of radius 18: fine {pf:.2} dB, coarse-to-fine {pc:.2} dB");
    assert!(pc > pf + 3.0, "coarse-to-fine {pc} vs fine {pf}");
    assert!(pc > 30.0, "{pc}");
}

#[test]
fn segment_with_merge_probabilities_reports_its_rule() {
    let (_, noisy) = scene(0.1, "merge");
    let out = tmp("merge-labels.png");
    let o = out.to_str().unwrap();
    let m = json(&[
        "segment", "--image", &noisy, "--out", o, "--json", "--merge", "16",
    ]);
    assert_eq!(m["rule"], "merge");
    assert_eq!(m["merge_samples"], 16);
    assert_eq!(m["regions"], 5, "{}", m["sizes"]);
    let t = json(&["segment", "--image", &noisy, "--out", o, "--json"]);
    assert_eq!(t["rule"], "threshold");
    let bad = stokes(&["segment", "--image", &noisy, "--out", o, "--merge", "0"]);
    assert_eq!(bad.status.code(), Some(1));
}
