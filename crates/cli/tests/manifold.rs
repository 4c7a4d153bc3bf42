//! `stokes info`'s `manifold`, computed from the links of vertices and edges: voxel sets as the
//! union of their closed voxels, tetrahedral meshes, and surfaces whatever their orientation.

use serde_json::Value;
use std::path::PathBuf;
use std::process::Command;

fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("stokes-manifold-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d.join(name)
}

fn info(args: &[&str]) -> Value {
    let out = Command::new(env!("CARGO_BIN_EXE_stokes"))
        .arg("info")
        .args(args)
        .arg("--json")
        .output()
        .expect("run stokes");
    assert!(
        out.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).expect("stdout is exactly one JSON object")
}

fn info_file(name: &str, flag: &str, bytes: &[u8]) -> Value {
    let p = tmp(name);
    std::fs::write(&p, bytes).unwrap();
    info(&[flag, p.to_str().unwrap()])
}

/// A DGtal .vol file of `size` voxels, those at the listed (x, y, z) set to 255.
fn vol(size: [usize; 3], set: &[[usize; 3]]) -> Vec<u8> {
    let mut f = format!(
        "X: {}\nY: {}\nZ: {}\nVersion: 2\n.\n",
        size[0], size[1], size[2]
    )
    .into_bytes();
    let mut data = vec![0u8; size.iter().product()];
    for p in set {
        data[p[0] + size[0] * (p[1] + size[1] * p[2])] = 255;
    }
    f.extend(data);
    f
}

/// A MEDIT .mesh file of tetrahedra (0-based here, 1-based in the file) on `n` vertices.
fn medit(n: usize, tets: &[[usize; 4]]) -> Vec<u8> {
    let mut f = format!("MeshVersionFormatted 2\nDimension 3\nVertices\n{n}\n");
    for i in 0..n {
        // distinct points; the topology does not depend on them
        f += &format!("{} {} {} 0\n", i % 3, (i / 3) % 3, i * i);
    }
    f += &format!("Tetrahedra\n{}\n", tets.len());
    for t in tets {
        f += &format!("{} {} {} {} 0\n", t[0] + 1, t[1] + 1, t[2] + 1, t[3] + 1);
    }
    f += "End\n";
    f.into_bytes()
}

fn problems(v: &Value) -> Vec<String> {
    v["problems"]
        .as_array()
        .expect("problems is a list")
        .iter()
        .map(|p| p.as_str().unwrap().to_string())
        .collect()
}

#[test]
fn voxels_touching_along_an_edge_or_at_a_corner_are_not_a_manifold() {
    let v = info_file(
        "edge.vol",
        "--volume",
        &vol([2, 2, 1], &[[0, 0, 0], [1, 1, 0]]),
    );
    assert_eq!(v["manifold"], false);
    assert_eq!(
        v["surface"]["manifold"], true,
        "the (6,18) surface stays a manifold"
    );
    assert_eq!(
        problems(&v),
        vec![
            "non-manifold edge (1, 1, 0)–(1, 1, 1) of the voxel lattice: two voxels touch only \
              along it (the other two around it are empty)"
        ]
    );
    let v = info_file(
        "corner.vol",
        "--volume",
        &vol([2, 2, 2], &[[0, 0, 0], [1, 1, 1]]),
    );
    assert_eq!(v["manifold"], false);
    assert_eq!(v["surface"]["manifold"], true);
    let p = problems(&v);
    assert_eq!(p.len(), 1, "{p:?}");
    assert!(p[0].contains("non-manifold vertex (1, 1, 1)"), "{p:?}");
}

#[test]
fn solid_voxel_sets_are_manifolds() {
    let v = info_file(
        "block.vol",
        "--volume",
        &vol([2, 1, 1], &[[0, 0, 0], [1, 0, 0]]),
    );
    assert_eq!(v["manifold"], true);
    assert_eq!(problems(&v), Vec::<String>::new());
    for name in ["voxel-ball", "voxel-cube"] {
        let v = info(&["--builtin", name]);
        assert_eq!(v["manifold"], true, "{name}: {:?}", problems(&v));
        assert_eq!(v["surface"]["manifold"], true, "{name}");
    }
}

#[test]
fn tetrahedra_touching_at_a_vertex_or_along_an_edge_are_not_a_manifold() {
    let v = info_file(
        "vertex.mesh",
        "--mesh",
        &medit(7, &[[0, 1, 2, 3], [0, 4, 5, 6]]),
    );
    assert_eq!(v["manifold"], false);
    assert!(
        problems(&v)
            .iter()
            .any(|p| p.contains("link of vertex 0 has 2 components")),
        "{:?}",
        problems(&v)
    );
    let v = info_file(
        "edge.mesh",
        "--mesh",
        &medit(6, &[[0, 1, 2, 3], [0, 1, 4, 5]]),
    );
    assert_eq!(v["manifold"], false);
    assert!(
        problems(&v)
            .iter()
            .any(|p| p.contains("non-manifold edge (0, 1)") && p.contains("2 components")),
        "{:?}",
        problems(&v)
    );
}

#[test]
fn solid_tetrahedral_meshes_are_manifolds() {
    let v = info_file("tet.mesh", "--mesh", &medit(4, &[[0, 1, 2, 3]]));
    assert_eq!(v["manifold"], true);
    assert_eq!(v["kind"], "tetrahedral");
    let v = info(&["--builtin", "cube-tets"]);
    assert_eq!(v["manifold"], true, "{:?}", problems(&v));
}

#[test]
fn an_inconsistently_oriented_surface_is_still_a_manifold() {
    // a tetrahedron's boundary with its last face (2 3 4 outward) traversed backwards
    let v = info_file(
        "flipped.obj",
        "--mesh",
        b"v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 4 3\n",
    );
    assert_eq!(v["manifold"], true, "{:?}", problems(&v));
    assert_eq!(v["consistently_oriented"], false);
    assert_eq!(v["orientable"], true);
    assert_eq!(v["euler_characteristic"], 2);
}

#[test]
fn a_bow_tie_is_not_a_manifold() {
    let v = info_file(
        "bowtie.obj",
        "--mesh",
        b"v 0 0 0\nv 1 0 0\nv 1 1 0\nv -1 0 0\nv -1 -1 0\nf 1 2 3\nf 1 4 5\n",
    );
    assert_eq!(v["manifold"], false);
    assert_eq!(v["consistently_oriented"], true);
    assert_eq!(
        problems(&v),
        vec!["non-manifold vertex 0: its faces form 2 fans that meet only there"]
    );
}

#[test]
fn repeated_and_degenerate_faces_are_described_not_refused() {
    // a tetrahedron's surface with face 1 repeated (as face 4) and a face listing vertex 3
    // twice: info reports the closed sphere of the four distinct faces and names what it set
    // aside
    let obj = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\n\
               f 1 3 2\nf 1 2 4\nf 2 3 4\nf 1 4 3\nf 1 2 4\nf 1 4 4\n";
    let v = info_file("repeated.obj", "--mesh", obj.as_bytes());
    assert_eq!(v["faces_set_aside"], 2, "{v}");
    assert_eq!(v["euler_characteristic"], 2, "{v}");
    assert_eq!(v["boundary_loops"], 0, "{v}");
    assert_eq!(v["manifold"], false, "{v}");
    let problems = v["problems"].to_string();
    assert!(problems.contains("face 4 repeats face 1"), "{problems}");
    assert!(problems.contains("face 5"), "{problems}");
}
