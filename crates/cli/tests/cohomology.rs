//! `stokes homology --cohomology / --prime / --cup / --fundamental-group`: integer and
//! mod-p cohomology of every input type, the cup form of closed orientable surfaces and the
//! presentation of π₁, in JSON and text, and the refusals.

use serde_json::{Value, json};
use std::path::PathBuf;
use std::process::{Command, Output};

fn stokes(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_stokes"))
        .args(args)
        .output()
        .expect("run stokes")
}

fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("stokes-cohomology-{}", std::process::id()));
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

fn homology(builtin: &str, flags: &[&str]) -> Value {
    let mut args = vec!["homology", "--builtin", builtin, "--json"];
    args.extend_from_slice(flags);
    json(&args)
}

/// The matrix as integers.
fn matrix(v: &Value) -> Vec<Vec<i64>> {
    v.as_array()
        .unwrap()
        .iter()
        .map(|r| {
            r.as_array()
                .unwrap()
                .iter()
                .map(|x| x.as_i64().unwrap())
                .collect()
        })
        .collect()
}

/// The determinant (Bareiss, exact).
fn det(x: &[Vec<i64>]) -> i128 {
    let n = x.len();
    let mut a: Vec<Vec<i128>> = x
        .iter()
        .map(|r| r.iter().map(|&v| v as i128).collect())
        .collect();
    let (mut sign, mut prev) = (1i128, 1i128);
    for k in 0..n {
        let Some(p) = (k..n).find(|&i| a[i][k] != 0) else {
            return 0;
        };
        if p != k {
            a.swap(p, k);
            sign = -sign;
        }
        for i in k + 1..n {
            for j in k + 1..n {
                a[i][j] = (a[i][j] * a[k][k] - a[i][k] * a[k][j]) / prev;
            }
        }
        prev = a[k][k];
    }
    if n == 0 { 1 } else { sign * a[n - 1][n - 1] }
}

#[test]
fn integer_cohomology_of_every_input_type() {
    for (name, betti, torsion) in [
        ("torus", json!([1, 2, 1]), json!([[], [], []])),
        ("projective-plane", json!([1, 0, 0]), json!([[], [], [2]])),
        ("klein-bottle", json!([1, 1, 0]), json!([[], [], [2]])),
        ("cube-tets", json!([1, 0, 0, 0]), json!([[], [], [], []])),
        ("voxel-torus", json!([1, 1, 0, 0]), json!([[], [], [], []])),
    ] {
        let v = homology(name, &["--cohomology"]);
        assert_eq!(v["cohomology"]["betti"], betti, "{name}: {v}");
        assert_eq!(v["cohomology"]["torsion"], torsion, "{name}: {v}");
        // the same Betti numbers as homology; the torsion one degree up
        assert_eq!(v["betti"], betti);
    }
    // without the flag there is no such key
    assert!(homology("torus", &[]).get("cohomology").is_none());
}

#[test]
fn cohomology_mod_p_follows_universal_coefficients() {
    let v = homology("projective-plane", &["--prime", "2"]);
    assert_eq!(v["cohomology_mod_p"], json!({"p": 2, "betti": [1, 1, 1]}));
    let v = homology("projective-plane", &["--prime", "3", "--cohomology"]);
    assert_eq!(v["cohomology_mod_p"], json!({"p": 3, "betti": [1, 0, 0]}));
    let v = homology("klein-bottle", &["--prime", "2"]);
    assert_eq!(v["cohomology_mod_p"]["betti"], json!([1, 2, 1]));
    let v = homology("voxel-torus", &["--prime", "5"]);
    assert_eq!(v["cohomology_mod_p"]["betti"], json!([1, 1, 0, 0]));
    for p in ["4", "1", "0"] {
        let err = fails(&["homology", "--builtin", "torus", "--prime", p]);
        assert!(err.contains(&format!("{p} is not a prime")), "{err}");
    }
}

#[test]
fn cup_form_of_closed_orientable_surfaces() {
    for (name, n) in [("torus", 2), ("genus2", 4)] {
        let v = homology(name, &["--cup"]);
        let c = matrix(&v["cup_product"]);
        assert_eq!(c.len(), n, "{name}: {v}");
        for i in 0..n {
            for j in 0..n {
                assert_eq!(c[i][j], -c[j][i], "{name}: antisymmetric");
            }
        }
        assert_eq!(det(&c), 1, "{name}: unimodular");
    }
    // the sphere: H¹ = 0, an empty matrix
    assert_eq!(homology("sphere", &["--cup"])["cup_product"], json!([]));
    // with --fundamental-group the basis is the π₁ loops: the same homology classes here
    let a = homology("genus2", &["--cup"]);
    let b = homology("genus2", &["--cup", "--fundamental-group"]);
    assert_eq!(a["cup_product"], b["cup_product"]);
}

#[test]
fn cup_form_refusals() {
    let out = tmp("never.obj");
    let _ = std::fs::remove_file(&out);
    for (name, want) in [
        ("klein-bottle", "not orientable"),
        ("disk", "lies in 1 faces"),
        ("mobius", "lies in 1 faces"),
    ] {
        let err = fails(&[
            "homology",
            "--builtin",
            name,
            "--cup",
            "--generators",
            out.to_str().unwrap(),
        ]);
        assert!(
            err.contains("closed, connected, orientable") && err.contains(want),
            "{err}"
        );
        assert!(!out.exists(), "nothing written on failure");
    }
    for name in ["cube-tets", "voxel-torus"] {
        let err = fails(&["homology", "--builtin", name, "--cup"]);
        assert!(err.contains("surface mesh"), "{err}");
    }
    // a cube of six quads: not simplices
    let quads = tmp("quad-cube.obj");
    let mut obj = String::new();
    for z in [0, 1] {
        for (x, y) in [(0, 0), (1, 0), (1, 1), (0, 1)] {
            obj += &format!("v {x} {y} {z}\n");
        }
    }
    obj += "f 1 4 3 2\nf 5 6 7 8\nf 1 2 6 5\nf 2 3 7 6\nf 3 4 8 7\nf 4 1 5 8\n";
    std::fs::write(&quads, obj).unwrap();
    let err = fails(&["homology", "--mesh", quads.to_str().unwrap(), "--cup"]);
    assert!(err.contains("not a triangle"), "{err}");
}

#[test]
fn fundamental_group_presentations() {
    let v = homology("torus", &["--fundamental-group"]);
    let pi = &v["fundamental_group"];
    assert_eq!(pi["generators"], 2, "{v}");
    assert_eq!(pi["relations"], json!([[[0, 1], [1, 1], [0, -1], [1, -1]]]));
    assert_eq!(pi["base"], 0);
    for (name, gens, lengths) in [
        ("genus2", 4, vec![8]),
        ("klein-bottle", 2, vec![4]),
        ("projective-plane", 1, vec![2]),
        ("sphere", 0, vec![]),
        ("annulus", 1, vec![]),
        ("disk", 0, vec![]),
        ("mobius", 1, vec![]),
    ] {
        let v = homology(name, &["--fundamental-group"]);
        let pi = &v["fundamental_group"];
        assert_eq!(pi["generators"], gens, "{name}: {v}");
        let rel = pi["relations"].as_array().unwrap();
        let got: Vec<usize> = rel.iter().map(|r| r.as_array().unwrap().len()).collect();
        assert_eq!(got, lengths, "{name}: {v}");
        // closed surfaces: 2 − χ generators
        if v["boundary_loops"] == 0 {
            assert_eq!(
                pi["generators"].as_i64().unwrap(),
                2 - v["euler_characteristic"].as_i64().unwrap()
            );
        }
    }
    let v = homology("projective-plane", &["--fundamental-group"]);
    assert_eq!(
        v["fundamental_group"]["relations"],
        json!([[[0, 1], [0, 1]]])
    );
    for name in ["cube-tets", "voxel-ball"] {
        let err = fails(&["homology", "--builtin", name, "--fundamental-group"]);
        assert!(err.contains("surface mesh"), "{err}");
    }
}

#[test]
fn fundamental_group_loops_as_obj() {
    let out = tmp("pi1.obj");
    let v = homology(
        "genus2",
        &["--fundamental-group", "--generators", out.to_str().unwrap()],
    );
    assert_eq!(v["generators"], 4);
    let text = std::fs::read_to_string(&out).unwrap();
    assert!(
        text.starts_with("# stokes homology generators: 4 loops (pi1 generators based at vertex 0")
    );
    let base = v["fundamental_group"]["base"].as_u64().unwrap() + 1; // OBJ is 1-based
    let lines: Vec<Vec<u64>> = text
        .lines()
        .filter(|l| l.starts_with("l "))
        .map(|l| l[2..].split(' ').map(|x| x.parse().unwrap()).collect())
        .collect();
    assert_eq!(lines.len(), 4);
    for l in &lines {
        assert_eq!(
            (l[0], *l.last().unwrap()),
            (base, base),
            "based at the base vertex"
        );
    }
}

#[test]
fn text_output_lines() {
    let o = stokes(&[
        "homology",
        "--builtin",
        "torus",
        "--cohomology",
        "--prime",
        "3",
        "--cup",
        "--fundamental-group",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let text = String::from_utf8_lossy(&o.stdout);
    for want in [
        "cohomology betti: [1,2,1]",
        "cohomology torsion: [[],[],[]]",
        "cohomology mod 3: [1,2,1]",
        "cup product: [[0,",
        "fundamental group: <g0, g1 | g0 g1 g0^-1 g1^-1> (base vertex 0)",
    ] {
        assert!(text.contains(want), "missing {want:?} in\n{text}");
    }
    let o = stokes(&["homology", "--builtin", "disk", "--fundamental-group"]);
    assert!(String::from_utf8_lossy(&o.stdout).contains("fundamental group: < | >"));
}
