//! `stokes` in pipes: `-` for standard input and output, and failures as one JSON object
//! with `--json`.

use serde_json::Value;
use std::collections::BTreeMap;
use std::io::Write;
use std::path::PathBuf;
use std::process::{Command, Output, Stdio};
use stokes_complex::io::{self, MeshData};

const BIN: &str = env!("CARGO_BIN_EXE_stokes");

fn stokes(args: &[&str]) -> Output {
    stokes_with_input(args, &[])
}

/// Runs stokes with `input` on standard input.
fn stokes_with_input(args: &[&str], input: &[u8]) -> Output {
    let mut child = Command::new(BIN)
        .args(args)
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("run stokes");
    let mut stdin = child.stdin.take().expect("a pipe");
    let input = input.to_vec();
    // written from another thread, so that a large output cannot block the child
    let writer = std::thread::spawn(move || {
        let _ = stdin.write_all(&input);
    });
    let out = child.wait_with_output().expect("wait for stokes");
    writer.join().expect("the writer");
    out
}

fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("stokes-pipes-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d.join(name)
}

fn text(b: &[u8]) -> String {
    String::from_utf8_lossy(b).to_string()
}

fn ok(out: &Output) {
    assert!(out.status.success(), "{}", text(&out.stderr));
}

/// A failure with `--json`: the status, one line on stderr, and on stdout exactly one JSON
/// object whose `error.message` is that line; returns the object.
fn json_failure(out: &Output, status: i32) -> Value {
    assert_eq!(out.status.code(), Some(status), "{}", text(&out.stderr));
    let v: Value = serde_json::from_slice(&out.stdout)
        .unwrap_or_else(|e| panic!("stdout is not one JSON object ({e}): {}", text(&out.stdout)));
    let kind = v["error"]["kind"].as_str().expect("error.kind");
    assert!(
        !kind.is_empty() && kind.chars().all(|c| c.is_ascii_lowercase() || c == '_'),
        "snake_case kind: {kind}"
    );
    let message = v["error"]["message"].as_str().expect("error.message");
    let err = text(&out.stderr);
    assert!(err.contains(message), "stderr {err:?} holds {message:?}");
    v
}

/// The tetrahedron's boundary, consistently oriented.
const TETRAHEDRON: &str =
    "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 2 3 4\nf 3 1 4\n";

/// A torus as an OBJ file, written by the library.
fn torus_obj() -> (PathBuf, MeshData) {
    let t = stokes_complex::generators::torus(1.0, 0.4, 12, 8).unwrap();
    let m = MeshData::from_surface(&t);
    let p = tmp("torus.obj");
    io::write_mesh(&p, &m).unwrap();
    (p, m)
}

/// The report of `info --json` without its `input` field.
fn info_fields(v: &Value) -> BTreeMap<String, Value> {
    v.as_object()
        .expect("an object")
        .iter()
        .filter(|(k, _)| k.as_str() != "input")
        .map(|(k, v)| (k.clone(), v.clone()))
        .collect()
}

#[test]
fn convert_to_stdout_then_info_from_stdin() {
    let (path, mesh) = torus_obj();
    let obj = std::fs::read(&path).unwrap();
    // the two steps, through pipes held by this test
    let ply = stokes_with_input(
        &[
            "convert",
            "--mesh",
            "-",
            "--out",
            "-",
            "--out-format",
            "ply",
        ],
        &obj,
    );
    ok(&ply);
    assert!(ply.stdout.starts_with(b"ply\nformat binary_little_endian"));
    let back = io::ply::read(&ply.stdout).expect("stdout is exactly the PLY");
    assert_eq!(back, mesh, "the mesh went through bit for bit");
    let info = stokes_with_input(&["info", "--mesh", "-", "--json"], &ply.stdout);
    ok(&info);
    let piped: Value = serde_json::from_slice(&info.stdout).expect("one JSON object");
    assert_eq!(piped["input"], "standard input");
    assert_eq!(piped["euler_characteristic"], 0);
    let direct: Value = serde_json::from_slice(
        &stokes(&["info", "--mesh", path.to_str().unwrap(), "--json"]).stdout,
    )
    .unwrap();
    assert_eq!(info_fields(&piped), info_fields(&direct));

    // the pipeline as a shell runs it
    let line = format!(
        "cat '{}' | '{BIN}' convert --mesh - --out - --out-format ply | '{BIN}' info --mesh - --json",
        path.display()
    );
    let sh = Command::new("sh")
        .arg("-c")
        .arg(&line)
        .output()
        .expect("sh");
    ok(&sh);
    let v: Value = serde_json::from_slice(&sh.stdout).expect("one JSON object");
    assert_eq!(info_fields(&v), info_fields(&direct));
}

#[test]
fn stdin_formats_are_named_or_sniffed() {
    let (path, mesh) = torus_obj();
    let direct = info_fields(
        &serde_json::from_slice(
            &stokes(&["info", "--mesh", path.to_str().unwrap(), "--json"]).stdout,
        )
        .unwrap(),
    );
    for (format, ext) in [
        ("obj", "obj"),
        ("ply", "ply"),
        ("off", "off"),
        ("mesh", "mesh"),
    ] {
        let file = tmp(&format!("torus-sniff.{ext}"));
        io::write_mesh(&file, &mesh).unwrap();
        let bytes = std::fs::read(&file).unwrap();
        for args in [
            vec!["info", "--mesh", "-", "--json"],
            vec!["info", "--mesh", "-", "--format", format, "--json"],
        ] {
            let out = stokes_with_input(&args, &bytes);
            ok(&out);
            let v: Value = serde_json::from_slice(&out.stdout).unwrap();
            assert_eq!(info_fields(&v), direct, "{args:?}");
        }
        // --format overrides a name without a mesh extension
        let odd = tmp(&format!("torus-{ext}.txt"));
        std::fs::write(&odd, &bytes).unwrap();
        ok(&stokes(&[
            "info",
            "--mesh",
            odd.to_str().unwrap(),
            "--format",
            format,
        ]));
    }
    // a wrong --format is the reader's error, not a guess
    let off = tmp("torus-sniff.off");
    let bytes = std::fs::read(&off).unwrap();
    let out = stokes_with_input(
        &["info", "--mesh", "-", "--format", "ply", "--json"],
        &bytes,
    );
    assert_eq!(json_failure(&out, 1)["error"]["kind"], "parse");
    // every --mesh takes -, and every mesh output -: stdout is then exactly the mesh
    let tet = TETRAHEDRON.as_bytes();
    let tet_mesh = io::obj::read(tet).unwrap();
    for args in [
        vec!["homology", "--mesh", "-", "--json"],
        vec!["spectrum", "--mesh", "-", "--k", "3", "--json"],
        vec!["harmonic", "--mesh", "-", "--json"],
        vec!["operator", "--mesh", "-", "--op", "star1", "--out", "-"],
    ] {
        ok(&stokes_with_input(&args, tet));
    }
    let mask = tmp("one-face.txt");
    std::fs::write(&mask, "0\n").unwrap();
    let mask = mask.to_str().unwrap();
    for (args, read) in [
        (
            vec![
                "harmonic",
                "--mesh",
                "-",
                "--out",
                "-",
                "--out-format",
                "ply",
            ],
            io::ply::read as fn(&[u8]) -> Result<MeshData, io::IoError>,
        ),
        (
            vec![
                "crossfield",
                "--mesh",
                "-",
                "--out",
                "-",
                "--out-format",
                "ply",
            ],
            io::ply::read,
        ),
        (
            vec![
                "mesh-denoise",
                "--mesh",
                "-",
                "--iterations",
                "1",
                "--out",
                "-",
                "--out-format",
                "off",
            ],
            io::off::read,
        ),
        (
            vec![
                "mesh-inpaint",
                "--mesh",
                "-",
                "--mask",
                mask,
                "--out",
                "-",
                "--out-format",
                "mesh",
            ],
            io::medit::read,
        ),
        (vec!["segment", "--mesh", "-", "--out", "-"], io::ply::read),
        (
            vec![
                "ricci",
                "--mesh",
                "-",
                "--cones",
                "0:2,1:2,2:2,3:2",
                "--out",
                "-",
            ],
            io::obj::read,
        ),
    ] {
        let out = stokes_with_input(&args, tet);
        ok(&out);
        let m =
            read(&out.stdout).unwrap_or_else(|e| panic!("{args:?}: stdout is not the mesh: {e}"));
        assert_eq!(m.positions.len(), 4, "{args:?}");
        assert_eq!(m.faces.len(), 4, "{args:?}");
        if args[0] != "ricci" {
            assert_eq!(m.faces, tet_mesh.faces, "{args:?}");
        }
    }
}

#[test]
fn failures_are_one_json_object() {
    // a missing file: kind io, status 1
    let out = stokes(&["info", "--mesh", "/no/such/dir/m.obj", "--json"]);
    let v = json_failure(&out, 1);
    assert_eq!(v["error"]["kind"], "io");
    assert!(
        v["error"]["message"]
            .as_str()
            .unwrap()
            .contains("/no/such/dir/m.obj")
    );
    // without --json, stdout stays empty
    let out = stokes(&["info", "--mesh", "/no/such/dir/m.obj"]);
    assert_eq!(out.status.code(), Some(1));
    assert!(out.stdout.is_empty());

    // a mask file that is not there: io too, named
    let tet = tmp("tet.obj");
    std::fs::write(&tet, TETRAHEDRON).unwrap();
    let out = stokes(&[
        "mesh-inpaint",
        "--mesh",
        tet.to_str().unwrap(),
        "--mask",
        "/no/such/mask.txt",
        "--json",
    ]);
    let v = json_failure(&out, 1);
    assert_eq!(v["error"]["kind"], "io");
    assert!(
        v["error"]["message"]
            .as_str()
            .unwrap()
            .contains("/no/such/mask.txt")
    );
    // a value the command refuses itself
    let v = json_failure(&stokes(&["crossfield", "--n", "0", "--json"]), 1);
    assert_eq!(v["error"]["kind"], "invalid_input");

    // a non-manifold mesh: three triangles on the edge (0, 1)
    let nm = tmp("fin.obj");
    std::fs::write(
        &nm,
        "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 -1 0\nv 0 0 1\nf 1 2 3\nf 2 1 4\nf 1 2 5\n",
    )
    .unwrap();
    let out = stokes(&["harmonic", "--mesh", nm.to_str().unwrap(), "--json"]);
    let v = json_failure(&out, 1);
    assert_eq!(v["error"]["kind"], "non_manifold_edge");
    assert!(
        v["error"]["message"].as_str().unwrap().contains("(0, 1)"),
        "{v}"
    );

    // a numerical failure: Ricci flow stopped at one Newton step; its partial report is in
    // the same object
    let flat = tmp("capped.obj");
    let out = stokes(&[
        "ricci",
        "--max-iterations",
        "1",
        "--out",
        flat.to_str().unwrap(),
        "--json",
    ]);
    let v = json_failure(&out, 3);
    assert_eq!(v["error"]["kind"], "no_convergence");
    assert_eq!(v["converged"], false);
    assert_eq!(v["iterations"], 1);
    assert!(v["max_curvature_error"].as_f64().unwrap() > 1e-10);
    assert!(!flat.exists(), "no file left behind");

    // clap's usage errors, with --json anywhere before them
    for args in [
        vec!["info", "--json", "--no-such-flag"],
        vec!["harmonic", "--no-such-flag", "--json"],
        vec!["spectrum", "--k", "many", "--json"],
    ] {
        let out = stokes(&args);
        let v = json_failure(&out, 2);
        assert_eq!(v["error"]["kind"], "usage", "{args:?}");
    }
    let v = json_failure(&stokes(&["info", "--no-such-flag", "--json"]), 2);
    assert!(
        v["error"]["message"]
            .as_str()
            .unwrap()
            .contains("--no-such-flag")
    );
    // without --json, clap's own report only
    let out = stokes(&["info", "--no-such-flag"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(out.stdout.is_empty());
    // help is not an error
    let out = stokes(&["info", "--help", "--json"]);
    assert!(out.status.success());
    assert!(serde_json::from_slice::<Value>(&out.stdout).is_err());
}

#[test]
fn stdout_carries_one_thing() {
    let tet = TETRAHEDRON.as_bytes();
    // --out - with --json is a usage error, reported as such
    for args in [
        vec![
            "mesh-denoise",
            "--out",
            "-",
            "--out-format",
            "obj",
            "--json",
        ],
        vec![
            "operator",
            "--builtin",
            "sphere",
            "--op",
            "d0",
            "--out",
            "-",
            "--json",
        ],
        vec!["ricci", "--out", "-", "--json"],
        vec!["crossfield", "--lines", "-", "--json"],
    ] {
        let out = stokes(&args);
        let v = json_failure(&out, 2);
        assert_eq!(v["error"]["kind"], "usage", "{args:?}");
        assert!(v["error"]["message"].as_str().unwrap().contains("--json"));
    }
    // - needs a format where several are possible
    let out = stokes_with_input(&["convert", "--mesh", "-", "--out", "-"], tet);
    assert_eq!(out.status.code(), Some(2));
    assert!(text(&out.stderr).contains("--out-format"));
    // two outputs cannot both be -
    let out = stokes(&[
        "crossfield",
        "--out",
        "-",
        "--out-format",
        "ply",
        "--lines",
        "-",
    ]);
    assert_eq!(out.status.code(), Some(2));
    assert!(out.stdout.is_empty());
    // a command that fails writes nothing on stdout
    let nm = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 -1 0\nv 0 0 1\nf 1 2 3\nf 2 1 4\nf 1 2 5\n";
    let out = stokes_with_input(
        &[
            "harmonic",
            "--mesh",
            "-",
            "--out",
            "-",
            "--out-format",
            "ply",
        ],
        nm.as_bytes(),
    );
    assert_eq!(out.status.code(), Some(1));
    assert!(out.stdout.is_empty());

    // the text report moves to stderr: stdout is exactly the mesh
    let out = stokes(&["ricci", "--out", "-"]);
    ok(&out);
    let layout = io::obj::read(&out.stdout).expect("stdout is exactly the OBJ layout");
    assert_eq!(layout.faces.len(), 1728);
    assert!(text(&out.stderr).contains("converged in"));
    let out = stokes_with_input(
        &[
            "crossfield",
            "--mesh",
            "-",
            "--out",
            "-",
            "--out-format",
            "ply",
        ],
        tet,
    );
    ok(&out);
    let field = io::ply::read(&out.stdout).expect("stdout is exactly the PLY");
    assert!(field.face_attribute("field_angle").is_some());
    assert!(text(&out.stderr).contains("singularities"));
    let out = stokes_with_input(&["crossfield", "--mesh", "-", "--lines", "-"], tet);
    ok(&out);
    let lines = text(&out.stdout);
    // one segment per arm of each face: 4 faces × 4 arms
    assert_eq!(lines.lines().filter(|l| l.starts_with("l ")).count(), 16);
    assert!(lines.lines().all(|l| l.starts_with(['#', 'v', 'l'])));
    // and --quiet leaves stderr empty too
    let out = stokes(&["ricci", "--out", "-", "--quiet"]);
    ok(&out);
    assert!(out.stderr.is_empty(), "{}", text(&out.stderr));
}

/// Dense (row, col) → value of a coordinate list, summed in the order given.
fn summed(entries: &[(usize, usize, f64)]) -> BTreeMap<(usize, usize), f64> {
    let mut m = BTreeMap::new();
    for &(i, j, v) in entries {
        *m.entry((i, j)).or_insert(0.0) += v;
    }
    m
}

#[test]
fn operator_writes_petsc_binary() {
    for op in ["laplacian", "d1", "star1"] {
        let mtx = tmp(&format!("{op}.mtx"));
        let petsc = tmp(&format!("{op}.petsc"));
        let base = ["operator", "--builtin", "sphere", "--op", op, "--out"];
        let run = |out: &str, extra: &[&str]| {
            let mut args: Vec<&str> = base.to_vec();
            args.push(out);
            args.extend_from_slice(extra);
            let o = stokes(&args);
            ok(&o);
            o
        };
        run(mtx.to_str().unwrap(), &[]);
        let summary = run(petsc.to_str().unwrap(), &["--format", "petsc", "--json"]);
        let summary: Value = serde_json::from_slice(&summary.stdout).unwrap();
        assert_eq!(summary["format"], "petsc");
        let (r1, c1, e1) = io::mtx::read_coordinate(&std::fs::read(&mtx).unwrap()).unwrap();
        let bytes = std::fs::read(&petsc).unwrap();
        assert_eq!(&bytes[..4], &1_211_216i32.to_be_bytes(), "MAT_FILE_CLASSID");
        let (r2, c2, e2) = io::petsc::read(&bytes).unwrap();
        assert_eq!((r1, c1), (r2, c2), "{op}");
        assert_eq!(summed(&e1), summed(&e2), "{op}: the same matrix");
        // entries row by row, columns increasing, each once
        assert!(e2.windows(2).all(|w| (w[0].0, w[0].1) < (w[1].0, w[1].1)));
        // the .petsc extension chooses the format; - writes the same bytes
        let by_name = tmp(&format!("{op}-by-name.petsc"));
        run(by_name.to_str().unwrap(), &[]);
        assert_eq!(std::fs::read(&by_name).unwrap(), bytes);
        let piped = run("-", &["--format", "petsc"]);
        assert_eq!(piped.stdout, bytes);
        let piped = run("-", &[]);
        assert_eq!(piped.stdout, std::fs::read(&mtx).unwrap());
    }
    // operator's --format is the matrix's: the mesh's is --mesh-format (or sniffed)
    let out = stokes_with_input(
        &[
            "operator",
            "--mesh",
            "-",
            "--mesh-format",
            "obj",
            "--op",
            "d0",
            "--out",
            "-",
        ],
        TETRAHEDRON.as_bytes(),
    );
    ok(&out);
    let (r, c, e) = io::mtx::read_coordinate(&out.stdout).unwrap();
    assert_eq!((r, c, e.len()), (6, 4, 12));
    let out = stokes_with_input(
        &[
            "operator", "--mesh", "-", "--op", "d0", "--out", "-", "--format", "petsc",
        ],
        TETRAHEDRON.as_bytes(),
    );
    ok(&out);
    assert_eq!(io::petsc::read(&out.stdout).unwrap().2.len(), 12);
}
