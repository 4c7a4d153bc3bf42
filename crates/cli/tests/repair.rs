//! `stokes repair` as a user runs it: a dirty mesh that the surface commands refuse becomes
//! one they all take.

use serde_json::Value;
use std::path::PathBuf;
use std::process::{Command, Output};
use stokes_complex::io::{self, MeshData};
use stokes_complex::{FaceList, generators};

fn stokes(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_stokes"))
        .args(args)
        .output()
        .expect("run stokes")
}

fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("stokes-cli-repair-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d.join(name)
}

fn ok(args: &[&str]) -> Output {
    let out = stokes(args);
    assert!(
        out.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    out
}

fn json(args: &[&str]) -> Value {
    serde_json::from_slice(&ok(args).stdout).expect("stdout is exactly one JSON object")
}

/// Fails with exit status 1 and exactly one line on stderr.
fn fails(args: &[&str]) -> String {
    let out = stokes(args);
    assert_eq!(out.status.code(), Some(1), "{args:?} should fail");
    let err = String::from_utf8_lossy(&out.stderr).to_string();
    assert_eq!(err.trim_end().lines().count(), 1, "one line: {err}");
    err
}

/// `b`'s vertices and faces appended to `a`'s, its positions shifted by `offset`.
fn append(a: &mut MeshData, b: &MeshData, offset: [f64; 3]) {
    let n = a.positions.len() as u32;
    a.positions.extend(
        b.positions
            .iter()
            .map(|p| std::array::from_fn(|k| p[k] + offset[k])),
    );
    for f in b.faces.iter() {
        let g: Vec<u32> = f.iter().map(|&v| v + n).collect();
        a.faces.push(&g);
    }
}

/// A sphere with a fin glued on one edge (one non-manifold edge: the fin becomes a single
/// triangle component once split), next to a torus and a disk: four components after repair.
fn dirty_mesh() -> MeshData {
    let mut m = MeshData::from_surface(&generators::icosphere(2).unwrap());
    append(
        &mut m,
        &MeshData::from_surface(&generators::torus(2.0, 0.6, 24, 12).unwrap()),
        [5.0, 0.0, 0.0],
    );
    append(
        &mut m,
        &MeshData::from_surface(&generators::disk(4, 12).unwrap()),
        [0.0, 5.0, 0.0],
    );
    let [a, b] = [m.faces.face(0)[0], m.faces.face(0)[1]];
    let tip: [f64; 3] = std::array::from_fn(|k| {
        0.5 * (m.positions[a as usize][k] + m.positions[b as usize][k]) * 1.5
    });
    m.positions.push(tip);
    let t = m.positions.len() as u32 - 1;
    m.faces.push(&[a, b, t]);
    m
}

#[test]
fn a_mesh_with_a_non_manifold_edge_works_everywhere_after_repair() {
    let dirty = tmp("dirty.obj");
    let m = dirty_mesh();
    io::write_mesh(&dirty, &m).unwrap();
    let d = dirty.to_str().unwrap();
    let err = fails(&["harmonic", "--mesh", d]);
    assert!(err.contains("non-manifold edge"), "{err}");

    let fixed = tmp("fixed.obj");
    let maps = tmp("maps.json");
    let (f, mp) = (fixed.to_str().unwrap(), maps.to_str().unwrap());
    let v = json(&["repair", "--mesh", d, "--out", f, "--maps", mp, "--json"]);
    let actions = &v["actions"];
    assert_eq!(actions["non_manifold_edges"], 1, "{v}");
    assert_eq!(actions["vertices_duplicated"], 2);
    assert_eq!(actions["non_manifold_vertices"], 0);
    assert_eq!(actions["faces_flipped"], 0);
    assert_eq!(actions["duplicate_faces"], 0);
    assert_eq!(v["components"], 4);
    assert_eq!(v["before"]["manifold"], false);
    assert_eq!(v["after"]["manifold"], true);
    assert_eq!(v["before"]["faces"], m.faces.len());
    assert_eq!(v["after"]["faces"], m.faces.len());
    assert_eq!(v["after"]["vertices"], m.positions.len() + 2);

    // the maps: every input vertex to its copies, every output face to its input face
    let maps: Value = serde_json::from_slice(&std::fs::read(&maps).unwrap()).unwrap();
    let out = io::read_mesh(&fixed).unwrap();
    let vm = maps["vertex_map"].as_array().unwrap();
    assert_eq!(vm.len(), m.positions.len());
    let copies: usize = vm.iter().map(|c| c.as_array().unwrap().len()).sum();
    assert_eq!(copies, out.positions.len());
    let src = maps["vertex_source"].as_array().unwrap();
    for (n, s) in src.iter().enumerate() {
        assert_eq!(out.positions[n], m.positions[s.as_u64().unwrap() as usize]);
    }
    let fm = maps["face_map"].as_array().unwrap();
    assert_eq!(fm.len(), out.faces.len());
    assert!(
        fm.iter()
            .enumerate()
            .all(|(f, g)| g.as_u64() == Some(f as u64))
    );

    for args in [
        vec!["harmonic", "--mesh", f],
        vec![
            "mesh-denoise",
            "--mesh",
            f,
            "--out",
            tmp("denoised.obj").to_str().unwrap(),
        ],
        vec![
            "segment",
            "--mesh",
            f,
            "--out",
            tmp("labels.ply").to_str().unwrap(),
        ],
    ] {
        ok(&args);
    }
    let spectrum = json(&["spectrum", "--mesh", f, "--k", "6", "--json"]);
    assert_eq!(
        spectrum["kernel_dimension"], 4,
        "one zero per component: {spectrum}"
    );
    let info = json(&["info", "--mesh", f, "--json"]);
    assert_eq!(info["manifold"], true, "{info}");
    assert_eq!(info["components"], 4);
}

#[test]
fn text_output_has_one_line_per_action() {
    let dirty = tmp("text-dirty.off");
    io::write_mesh(&dirty, &dirty_mesh()).unwrap();
    let fixed = tmp("text-fixed.ply");
    let out = ok(&[
        "repair",
        "--mesh",
        dirty.to_str().unwrap(),
        "--out",
        fixed.to_str().unwrap(),
        "--min-component",
        "2",
    ]);
    let text = String::from_utf8_lossy(&out.stdout);
    for line in [
        "non-manifold edges split: 1",
        "small components removed: 1",
        "faces of removed components: 1",
        "faces flipped: 0",
        "holes filled: 0",
    ] {
        assert!(text.lines().any(|l| l == line), "{line:?} in\n{text}");
    }
    assert!(
        text.contains("after:") && text.contains("manifold (3 components)"),
        "{text}"
    );
    assert_eq!(text.lines().count(), 15 + 2);
}

/// A deterministic generator (64-bit LCG, Knuth's MMIX constants).
struct Lcg(u64);
impl Lcg {
    fn below(&mut self, n: usize) -> usize {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        ((self.0 >> 33) as usize) % n
    }
}

/// A torus scan of 2·120·96 triangles made dirty: faces flipped, fins on edges, single faces
/// punched out, faces repeated reversed, each in its own band of rows.
fn dirty_scan() -> (MeshData, usize, usize) {
    let (nu, nv) = (120, 96);
    let clean = MeshData::from_surface(&generators::torus(3.0, 1.0, nu, nv).unwrap());
    let mut faces: Vec<Vec<u32>> = clean.faces.iter().map(<[u32]>::to_vec).collect();
    let mut positions = clean.positions.clone();
    let mut drop = vec![false; faces.len()];
    let mut extra = Vec::new();
    let (mut fins, mut holes) = (0, 0);
    let sq = |i: usize, j: usize| 2 * (j + nv * i);
    let mut rng = Lcg(20);
    for i in (0..nu - 6).step_by(8) {
        for j in (0..nv - 2).step_by(4) {
            match rng.below(4) {
                0 => faces[sq(i, j)].reverse(),
                1 => {
                    let (a, b) = (faces[sq(i + 2, j)][0], faces[sq(i + 2, j)][1]);
                    positions.push(std::array::from_fn(|k| {
                        0.5 * (positions[a as usize][k] + positions[b as usize][k]) + 0.2
                    }));
                    extra.push(vec![a, b, positions.len() as u32 - 1]);
                    fins += 1;
                }
                2 => {
                    drop[sq(i + 4, j)] = true;
                    holes += 1;
                }
                _ => {
                    let mut f = faces[sq(i + 6, j)].clone();
                    f.reverse();
                    extra.push(f);
                }
            }
        }
    }
    let mut out = FaceList::new();
    for (f, face) in faces.iter().enumerate() {
        if !drop[f] {
            out.push(face);
        }
    }
    for f in &extra {
        out.push(f);
    }
    (MeshData::new(positions, out), fins, holes)
}

#[test]
fn a_large_dirty_scan_becomes_a_manifold() {
    let (m, fins, holes) = dirty_scan();
    assert!(m.faces.len() >= 20_000);
    let dirty = tmp("scan.ply");
    io::write_mesh(&dirty, &m).unwrap();
    let fixed = tmp("scan-fixed.ply");
    let (d, f) = (dirty.to_str().unwrap(), fixed.to_str().unwrap());
    let v = json(&[
        "repair",
        "--mesh",
        d,
        "--out",
        f,
        "--fill-holes",
        "3",
        "--json",
    ]);
    assert_eq!(v["actions"]["non_manifold_edges"], fins, "{v}");
    assert_eq!(v["actions"]["holes_filled"], holes);
    assert_eq!(v["before"]["manifold"], false);
    assert_eq!(v["after"]["manifold"], true);
    let info = json(&["info", "--mesh", f, "--json"]);
    assert_eq!(info["manifold"], true, "{info}");
    assert_eq!(info["consistently_oriented"], true);
    assert_eq!(info["components"], 1 + fins);
    assert_eq!(
        info["boundary_loops"], fins,
        "only the fins have a boundary"
    );
}

#[test]
fn bad_input_fails_with_one_line_and_writes_nothing() {
    let out = tmp("never.obj");
    let o = out.to_str().unwrap();
    let err = fails(&[
        "repair",
        "--mesh",
        tmp("missing.obj").to_str().unwrap(),
        "--out",
        o,
    ]);
    assert!(err.contains("missing.obj"), "{err}");
    let tri = tmp("tri.obj");
    std::fs::write(&tri, "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n").unwrap();
    let t = tri.to_str().unwrap();
    let err = fails(&["repair", "--mesh", t, "--out", o, "--weld", "-1"]);
    assert!(err.contains("weld"), "{err}");
    let err = fails(&["repair", "--mesh", t, "--out", o, "--min-component", "2"]);
    assert!(err.contains("no face"), "{err}");
    let degenerate = tmp("degenerate.obj");
    std::fs::write(&degenerate, "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 2\n").unwrap();
    let err = fails(&["repair", "--mesh", degenerate.to_str().unwrap(), "--out", o]);
    assert!(err.contains("1 degenerate"), "{err}");
    let err = fails(&[
        "repair",
        "--mesh",
        t,
        "--out",
        tmp("x.stl").to_str().unwrap(),
    ]);
    assert!(err.contains("stl"), "{err}");
    assert!(!out.exists());
    // usage errors are clap's (status 2)
    assert_eq!(stokes(&["repair", "--mesh", t]).status.code(), Some(2));
}

#[test]
fn repair_reads_and_writes_standard_streams() {
    use std::io::Write;
    // a book of three triangles on edge (1, 2), through a pipe in both directions
    let obj = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nv 0 0 1\nf 1 2 3\nf 2 4 3\nf 2 3 5\n";
    let mut child = std::process::Command::new(env!("CARGO_BIN_EXE_stokes"))
        .args(["repair", "--mesh", "-", "--out", "-", "--out-format", "obj"])
        .stdin(std::process::Stdio::piped())
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .expect("run stokes");
    child
        .stdin
        .take()
        .expect("stdin")
        .write_all(obj.as_bytes())
        .expect("write");
    let out = child.wait_with_output().expect("wait");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let mesh = stokes_complex::io::MeshFormat::Obj
        .read(&out.stdout)
        .expect("stdout is an OBJ");
    assert_eq!(mesh.faces.len(), 3);
    // the branching edge is cut: each of the three faces gets its own copy of both of its
    // endpoints (two copies more of vertex 1 and of vertex 2)
    assert_eq!(mesh.positions.len(), 9);
    stokes_complex::SurfaceMesh::new(mesh.positions.len(), &mesh.faces).expect("a manifold");
}
