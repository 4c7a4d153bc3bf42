//! `stokes --threads N`: the global thread count, before the subcommand.

use serde_json::Value;
use std::path::PathBuf;
use std::process::{Command, Output};

fn stokes(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_stokes"))
        .args(args)
        .output()
        .expect("run stokes")
}

fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("stokes-threads-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d.join(name)
}

/// `stokes --threads N denoise --json --out FILE` on the built-in image: the JSON and the
/// bytes of the written image.
fn denoise(threads: &str, tag: &str) -> (Value, Vec<u8>) {
    let out = tmp(&format!("{tag}.png"));
    let o = stokes(&[
        "--threads",
        threads,
        "denoise",
        "--json",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: Value = serde_json::from_slice(&o.stdout).expect("one JSON object");
    (v, std::fs::read(&out).unwrap())
}

#[test]
fn denoise_agrees_across_thread_counts_and_is_reproducible() {
    let (v1, _) = denoise("1", "one");
    let (v2, img2) = denoise("2", "two");
    let (_, img2b) = denoise("2", "two-again");
    // a fixed thread count reproduces the result bit for bit
    assert_eq!(img2, img2b);
    // 1 and 2 threads agree to the solver tolerance (the block-Jacobi IC(0) of 2 threads
    // takes other iterates)
    let p = |v: &Value| v["psnr_output"].as_f64().unwrap();
    assert!((p(&v1) - p(&v2)).abs() < 0.05, "{} vs {}", p(&v1), p(&v2));
    assert_eq!(v1["iterations"], v2["iterations"]);
    for v in [&v1, &v2] {
        let s = &v["solver"];
        assert_eq!(s["u_ic0_fallbacks"], 0, "{s}");
        assert_eq!(s["v_ic0_fallbacks"], 0, "{s}");
        assert!(s["u_max_relative_residual"].as_f64().unwrap() < 1e-3, "{s}");
    }
}

#[test]
fn threads_is_a_global_option_and_checked() {
    // zero threads, a non-number, and the option after the subcommand are usage errors
    for args in [
        &["--threads", "0", "info"][..],
        &["--threads", "two", "info"][..],
        &["info", "--threads", "2"][..],
    ] {
        let o = stokes(args);
        assert_eq!(o.status.code(), Some(2), "{args:?}");
    }
    let o = stokes(&["--threads", "2", "info", "--help"]);
    assert!(o.status.success());
}
