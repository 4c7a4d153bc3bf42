//! Homology generators, π₁ loops, shortest bases, intersection numbers, cut graphs and cut
//! meshes on the standard surfaces, checked against independent computations.

use std::collections::{BinaryHeap, HashMap, VecDeque};
use stokes_complex::{CellComplex, EdgeLengths, SurfaceMesh, generators};
use stokes_topology::{
    EdgePath, TopologyError, cut_graph, cut_graph_through, cut_mesh, cycle_coordinates,
    fundamental_group_generators, homologous, homology_generators, intersection_matrix,
    optimal_homology_basis, shortest_homology_basis, shortest_loops_at, tree_cotree,
};

/// ∂₁ c from the incidence matrix.
fn boundary_of(m: &SurfaceMesh, c: &[i64]) -> Vec<i64> {
    let d1 = m.boundary(1).unwrap();
    let mut d = vec![0i64; m.num_cells(0)];
    for (e, &x) in c.iter().enumerate() {
        for (v, s) in d1.column(e) {
            d[v] += x * s as i64;
        }
    }
    d
}

/// Rank over Z/2 of a set of bit vectors (Gaussian elimination).
fn rank_mod2(rows: Vec<Vec<u64>>) -> usize {
    let mut pivots: Vec<Vec<u64>> = Vec::new();
    let lead = |r: &[u64]| -> Option<usize> {
        r.iter()
            .enumerate()
            .find(|(_, w)| **w != 0)
            .map(|(i, w)| 64 * i + w.trailing_zeros() as usize)
    };
    let mut basis: HashMap<usize, usize> = HashMap::new();
    for mut r in rows {
        while let Some(l) = lead(&r) {
            match basis.get(&l) {
                Some(&p) => {
                    for (a, b) in r.iter_mut().zip(&pivots[p]) {
                        *a ^= b;
                    }
                }
                None => {
                    basis.insert(l, pivots.len());
                    pivots.push(r);
                    break;
                }
            }
        }
    }
    pivots.len()
}

fn bits(c: &[i64]) -> Vec<u64> {
    let mut b = vec![0u64; c.len().div_ceil(64)];
    for (i, &x) in c.iter().enumerate() {
        if x.rem_euclid(2) == 1 {
            b[i / 64] |= 1 << (i % 64);
        }
    }
    b
}

/// The rank of the loops in H₁(M; Z/2): rank(∂₂ ∪ loops) − rank(∂₂).
fn rank_in_h1_mod2(m: &SurfaceMesh, loops: &[EdgePath]) -> usize {
    let d2 = m.boundary(2).unwrap();
    let ne = m.num_cells(1);
    let faces: Vec<Vec<u64>> = (0..m.num_cells(2))
        .map(|f| {
            let mut c = vec![0i64; ne];
            for (e, s) in d2.column(f) {
                c[e] += s as i64;
            }
            bits(&c)
        })
        .collect();
    let rb = rank_mod2(faces.clone());
    let mut all = faces;
    all.extend(loops.iter().map(|l| bits(&l.to_chain(ne))));
    rank_mod2(all) - rb
}

/// Exact determinant by cofactor expansion (small matrices).
fn det(m: &[Vec<i64>]) -> i64 {
    let n = m.len();
    if n == 0 {
        return 1;
    }
    (0..n)
        .map(|j| {
            let minor: Vec<Vec<i64>> = m[1..]
                .iter()
                .map(|r| (0..n).filter(|&k| k != j).map(|k| r[k]).collect())
                .collect();
            let s = if j % 2 == 0 { 1 } else { -1 };
            s * m[0][j] * det(&minor)
        })
        .sum()
}

fn edge_map(m: &SurfaceMesh) -> HashMap<(usize, usize), usize> {
    (0..m.num_edges())
        .map(|e| {
            let [a, b] = m.edge_vertices(e);
            ((a as usize, b as usize), e)
        })
        .collect()
}

/// The edge path through the given vertices (consecutive ones adjacent).
fn path_through(m: &SurfaceMesh, vs: &[usize]) -> EdgePath {
    let map = edge_map(m);
    let edges = vs
        .windows(2)
        .map(|w| {
            let (a, b) = (w[0], w[1]);
            if let Some(&e) = map.get(&(a, b)) {
                (e, 1)
            } else {
                (map[&(b, a)], -1)
            }
        })
        .collect();
    EdgePath {
        vertices: vs.to_vec(),
        edges,
    }
}

/// Every loop is a closed walk whose chain is a cycle.
fn check_cycles(m: &SurfaceMesh, loops: &[EdgePath]) {
    for (i, l) in loops.iter().enumerate() {
        assert!(l.is_closed(), "loop {i} not closed");
        assert!(!l.is_empty());
        l.validate(m).unwrap();
        let c = l.to_chain(m.num_cells(1));
        assert!(boundary_of(m, &c).iter().all(|&x| x == 0), "loop {i}");
    }
}

/// A loop is simple: no vertex repeated except the closing one.
fn is_simple(l: &EdgePath) -> bool {
    let mut seen = std::collections::HashSet::new();
    l.vertices[..l.vertices.len() - 1]
        .iter()
        .all(|v| seen.insert(*v))
}

struct Case {
    name: &'static str,
    mesh: SurfaceMesh,
    expected: usize,
    closed_orientable: bool,
}

fn cases() -> Vec<Case> {
    let c = |name, mesh: SurfaceMesh, expected, closed_orientable| Case {
        name,
        mesh,
        expected,
        closed_orientable,
    };
    vec![
        c(
            "torus",
            generators::torus(2.0, 0.5, 12, 6)
                .unwrap()
                .complex()
                .clone(),
            2,
            true,
        ),
        c(
            "genus 2",
            generators::genus_surface(2, 1).unwrap().complex().clone(),
            4,
            true,
        ),
        c(
            "genus 3",
            generators::genus_surface(3, 1).unwrap().complex().clone(),
            6,
            true,
        ),
        c(
            "icosphere",
            generators::icosphere(1).unwrap().complex().clone(),
            0,
            true,
        ),
        c(
            "annulus",
            generators::annulus(1.0, 2.0, 3, 12)
                .unwrap()
                .complex()
                .clone(),
            1,
            false,
        ),
        c(
            "disk",
            generators::disk(3, 8).unwrap().complex().clone(),
            0,
            false,
        ),
        c(
            "mobius",
            generators::mobius_strip(12, 3).unwrap().complex().clone(),
            1,
            false,
        ),
        c(
            "klein",
            generators::klein_bottle(8, 6).unwrap().complex().clone(),
            2,
            false,
        ),
        c(
            "rp2",
            generators::projective_plane(1).unwrap().complex().clone(),
            1,
            false,
        ),
    ]
}

#[test]
fn generator_counts_cycles_and_independence() {
    for case in cases() {
        let m = &case.mesh;
        let loops = homology_generators(m).unwrap();
        assert_eq!(loops.len(), case.expected, "{}", case.name);
        check_cycles(m, &loops);
        assert!(loops.iter().all(is_simple), "{}: simple loops", case.name);
        // the loops are independent in H₁(M; Z/2), hence not boundaries
        assert_eq!(rank_in_h1_mod2(m, &loops), case.expected, "{}", case.name);
        // and their number is b₁ over Z/2 = 2 − χ (closed) or 1 − χ (with boundary)
        let closed = m.boundary_loops().is_empty();
        let chi = m.euler_characteristic();
        assert_eq!(
            case.expected as i64,
            if closed { 2 - chi } else { 1 - chi },
            "{}",
            case.name
        );
        let tc = tree_cotree(m).unwrap();
        // T spans V − 1 edges, C spans F − 1 (closed) or F (boundary node) edges
        let nt = (0..m.num_edges()).filter(|&e| tc.in_tree(e)).count();
        let nc = (0..m.num_edges()).filter(|&e| tc.in_cotree(e)).count();
        assert_eq!(nt, m.num_vertices() - 1, "{}", case.name);
        assert_eq!(nc, m.num_faces() - usize::from(closed), "{}", case.name);
        assert!((0..m.num_edges()).all(|e| !(tc.in_tree(e) && tc.in_cotree(e))));
        if case.closed_orientable {
            let i = intersection_matrix(m, &loops).unwrap();
            for a in 0..i.len() {
                for b in 0..i.len() {
                    assert_eq!(i[a][b], -i[b][a], "{}: antisymmetric", case.name);
                }
            }
            assert_eq!(det(&i).abs(), 1, "{}: unimodular {i:?}", case.name);
        }
    }
}

#[test]
fn intersection_sign_on_the_torus() {
    let (m, n) = (10, 6);
    let t = generators::torus(2.0, 0.5, m, n).unwrap();
    let mesh = t.complex();
    // vertex (i, j) = j + n·i; a loop along u (around the z axis) and one along v (the tube)
    let u: Vec<usize> = (0..=m).map(|i| n * (i % m)).collect();
    let v: Vec<usize> = (0..=n).map(|j| j % n).collect();
    let lu = path_through(mesh, &u);
    let lv = path_through(mesh, &v);
    let i = intersection_matrix(mesh, &[lu.clone(), lv.clone()]).unwrap();
    assert_eq!(i, vec![vec![0, 1], vec![-1, 0]]);
    // pushed to another row: the same numbers (homology invariance)
    let u3: Vec<usize> = (0..=m).map(|i| 3 + n * (i % m)).collect();
    let lu3 = path_through(mesh, &u3);
    let i = intersection_matrix(mesh, &[lu3, lv.clone(), lu.clone()]).unwrap();
    assert_eq!(i, vec![vec![0, 1, 0], vec![-1, 0, -1], vec![0, 1, 0]]);
    // reversing a loop flips the sign
    let i = intersection_matrix(mesh, &[lu.reversed(), lv]).unwrap();
    assert_eq!(i[0][1], -1);
}

#[test]
fn intersections_on_a_surface_with_boundary() {
    // annulus: the generator meets itself 0 times; a radial path is not closed
    let a = generators::annulus(1.0, 2.0, 3, 12).unwrap();
    let loops = homology_generators(&a).unwrap();
    assert_eq!(intersection_matrix(&a, &loops).unwrap(), vec![vec![0]]);
    // the boundary loops themselves are homologous to ± the generator
    let ne = a.num_edges();
    let g = loops[0].to_chain(ne);
    for bl in a.boundary_loops() {
        let mut c = vec![0i64; ne];
        let vs = &bl.vertices;
        let mut vs: Vec<usize> = vs.iter().map(|&v| v as usize).collect();
        vs.push(vs[0]);
        let p = path_through(&a, &vs);
        for (e, s) in &p.edges {
            c[*e] += *s as i64;
        }
        let neg: Vec<i64> = g.iter().map(|x| -x).collect();
        assert!(
            homologous(&a, &c, &g).unwrap().is_some()
                || homologous(&a, &c, &neg).unwrap().is_some()
        );
    }
    // a zigzag across a one-ring annulus touches the inner boundary on one side and the
    // outer on the other: no push-off into the interior exists
    let n = 8;
    let strip = generators::annulus(1.0, 2.0, 1, n).unwrap();
    let mut zig = vec![n];
    for k in 0..n {
        zig.push(k);
        zig.push(n + (k + 1) % n);
    }
    let zig = path_through(&strip, &zig);
    assert!(zig.is_closed());
    assert!(matches!(
        intersection_matrix(&strip, &[zig]),
        Err(TopologyError::LoopOnBoundary { path: 0 })
    ));
    let k = generators::klein_bottle(6, 6).unwrap();
    let kl = homology_generators(&k).unwrap();
    assert!(matches!(
        intersection_matrix(&k, &kl),
        Err(TopologyError::NonOrientable)
    ));
}

#[test]
fn fundamental_group_loops_start_at_the_base() {
    for case in cases() {
        let m = &case.mesh;
        for base in [0, m.num_vertices() / 2, m.num_vertices() - 1] {
            let pi1 = fundamental_group_generators(m, base).unwrap();
            assert_eq!(pi1.len(), case.expected, "{}", case.name);
            check_cycles(m, &pi1);
            for l in &pi1 {
                assert_eq!(l.vertices[0], base);
                assert_eq!(*l.vertices.last().unwrap(), base);
            }
            assert_eq!(rank_in_h1_mod2(m, &pi1), case.expected, "{}", case.name);
        }
        let n = m.num_vertices();
        assert!(matches!(
            fundamental_group_generators(m, n),
            Err(TopologyError::VertexOutOfRange { vertex, .. }) if vertex == n
        ));
    }
}

#[test]
fn bad_input_is_refused_with_the_element() {
    let t = generators::torus(2.0, 0.5, 8, 5).unwrap();
    let ne = t.num_edges();
    assert!(matches!(
        shortest_homology_basis(&t, &vec![1.0; ne - 1]),
        Err(TopologyError::LengthMismatch { .. })
    ));
    let mut l = vec![1.0; ne];
    l[7] = f64::NAN;
    assert!(matches!(
        shortest_homology_basis(&t, &l),
        Err(TopologyError::InvalidLength { edge: 7, .. })
    ));
    l[7] = -1.0;
    assert!(matches!(
        shortest_homology_basis(&t, &l),
        Err(TopologyError::InvalidLength { edge: 7, .. })
    ));
    // an open path and a path with a wrong edge
    let open = path_through(&t, &[0, 1, 2]);
    assert!(matches!(
        intersection_matrix(&t, &[open]),
        Err(TopologyError::InvalidPath { path: 0, .. })
    ));
    let mut bad = homology_generators(&t).unwrap();
    bad[1].edges[2].0 = ne + 5;
    assert!(matches!(
        intersection_matrix(&t, &bad),
        Err(TopologyError::InvalidPath {
            path: 1,
            step: 2,
            ..
        })
    ));
    // an unreferenced vertex as a base
    let m = SurfaceMesh::from_triangles(5, &[[0, 1, 2], [0, 2, 3]]).unwrap();
    assert!(matches!(
        fundamental_group_generators(&m, 4),
        Err(TopologyError::UnreferencedVertex { vertex: 4 })
    ));
    assert!(homology_generators(&m).unwrap().is_empty());
}

/// Dijkstra, independently of the library.
fn dijkstra(m: &SurfaceMesh, len: &[f64], src: usize) -> (Vec<f64>, Vec<Option<usize>>) {
    let mut adj = vec![Vec::new(); m.num_vertices()];
    for e in 0..m.num_edges() {
        let [a, b] = m.edge_vertices(e);
        adj[a as usize].push((b as usize, e));
        adj[b as usize].push((a as usize, e));
    }
    let mut d = vec![f64::INFINITY; m.num_vertices()];
    let mut pe = vec![None; m.num_vertices()];
    d[src] = 0.0;
    let mut heap = BinaryHeap::new();
    heap.push((std::cmp::Reverse(0u64), src));
    while let Some((std::cmp::Reverse(dk), v)) = heap.pop() {
        if f64::from_bits(dk) > d[v] {
            continue;
        }
        for &(w, e) in &adj[v] {
            let nd = d[v] + len[e];
            if nd < d[w] {
                d[w] = nd;
                pe[w] = Some(e);
                heap.push((std::cmp::Reverse(nd.to_bits()), w));
            }
        }
    }
    (d, pe)
}

#[test]
fn shortest_loops_against_brute_force() {
    let t = generators::torus(2.0, 0.7, 9, 5).unwrap();
    let len = EdgeLengths::from_embedding(&t).unwrap();
    brute_force_check(t.complex(), len.as_slice(), 2);
    // genus 2 with pseudo-random lengths in [0.5, 1.5): separating loops exist there, and
    // the first greedy loop must be the shortest non-separating one
    let g2 = generators::genus_surface(2, 1).unwrap();
    let mut state = 0x9e37_79b9_7f4a_7c15u64;
    let len: Vec<f64> = (0..g2.num_edges())
        .map(|_| {
            state = state
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            0.5 + (state >> 11) as f64 / (1u64 << 53) as f64
        })
        .collect();
    brute_force_check(g2.complex(), &len, 4);
}

fn brute_force_check(m: &SurfaceMesh, len: &[f64], count: usize) {
    let ne = m.num_edges();
    for x in 0..m.num_vertices() {
        // brute force: the shortest non-separating loop σ(x, e) through x
        let (d, pe) = dijkstra(m, len, x);
        let path_to = |mut v: usize| {
            let mut c = vec![0i64; ne];
            while let Some(e) = pe[v] {
                let [a, b] = m.edge_vertices(e);
                let w = if a as usize == v {
                    b as usize
                } else {
                    a as usize
                };
                // edge from w to v (towards v from the root)
                c[e] += if a as usize == w { 1 } else { -1 };
                v = w;
            }
            c
        };
        let mut best = f64::INFINITY;
        for e in 0..ne {
            if pe.contains(&Some(e)) {
                continue;
            }
            let [a, b] = m.edge_vertices(e);
            let (a, b) = (a as usize, b as usize);
            let l = d[a] + len[e] + d[b];
            if l >= best {
                continue;
            }
            let (pa, pb) = (path_to(a), path_to(b));
            let c: Vec<i64> = (0..ne).map(|k| pa[k] - pb[k] + i64::from(k == e)).collect();
            assert!(boundary_of(m, &c).iter().all(|&z| z == 0));
            // the cycle σ(x, e) with the common part cancelled is simple: test separation
            if !non_separating_simple(m, &c) {
                continue;
            }
            best = l;
        }
        let loops = shortest_loops_at(m, len, x).unwrap();
        assert_eq!(loops.len(), count);
        check_cycles(m, &loops);
        assert!(loops.iter().all(|l| l.vertices[0] == x));
        let ours = loops[0].length(len);
        assert!(
            (ours - best).abs() < 1e-9,
            "at {x}: {ours} vs brute force {best}"
        );
        assert!(
            loops
                .windows(2)
                .all(|w| w[0].length(len) <= w[1].length(len))
        );
        assert_eq!(rank_in_h1_mod2(m, &loops), count);
    }
}

/// Separation test for a cycle with entries in {−1, 0, 1} supported on a simple cycle.
fn non_separating_simple(m: &SurfaceMesh, c: &[i64]) -> bool {
    let nf = m.num_faces();
    let mut seen = vec![false; nf];
    let mut q = VecDeque::from([0usize]);
    seen[0] = true;
    let mut count = 1;
    while let Some(f) = q.pop_front() {
        for h in m.face_halfedges(f) {
            if c[m.edge(h)] != 0 {
                continue;
            }
            let t = m.twin(h);
            if t == stokes_complex::NONE {
                continue;
            }
            let g = m.face(t as usize);
            if !seen[g] {
                seen[g] = true;
                count += 1;
                q.push_back(g);
            }
        }
    }
    count == nf
}

#[test]
fn shortest_basis_is_short_and_finds_the_tube() {
    // unequal radii: the shortest basis is no longer than the breadth-first one
    let t = generators::torus(3.0, 1.0, 30, 12).unwrap();
    let len = EdgeLengths::from_embedding(&t).unwrap();
    let len = len.as_slice();
    let short = shortest_homology_basis(&t, len).unwrap();
    let bfs = homology_generators(&t).unwrap();
    check_cycles(&t, &short);
    assert_eq!(short.len(), 2);
    assert_eq!(rank_in_h1_mod2(&t, &short), 2);
    let total = |ls: &[EdgePath]| ls.iter().map(|l| l.length(len)).sum::<f64>();
    assert!(
        total(&short) <= total(&bfs) + 1e-12,
        "{} > {}",
        total(&short),
        total(&bfs)
    );
    let i = intersection_matrix(&t, &short).unwrap();
    assert_eq!(det(&i).abs(), 1);
    // a thin torus: the shortest loop goes once around the tube, length ≈ 2πr
    let (r, n) = (0.2, 16);
    let thin = generators::torus(2.0, r, 64, n).unwrap();
    let len = EdgeLengths::from_embedding(&thin).unwrap();
    let short = shortest_homology_basis(&thin, len.as_slice()).unwrap();
    let l0 = short[0].length(len.as_slice());
    // the inscribed regular n-gon
    let polygon = 2.0 * n as f64 * r * (std::f64::consts::PI / n as f64).sin();
    assert!((l0 - polygon).abs() < 1e-9, "{l0} vs {polygon}");
    assert!((l0 - std::f64::consts::TAU * r).abs() < 0.01 * std::f64::consts::TAU * r);
    // the other loop goes around the z axis: at least the inner circumference polygon
    let l1 = short[1].length(len.as_slice());
    assert!(l1 >= 2.0 * 64.0 * (2.0 - r) * (std::f64::consts::PI / 64.0).sin() - 1e-9);
}

#[test]
fn homologous_cycles_and_coordinates() {
    let g2 = generators::genus_surface(2, 1).unwrap();
    let m = g2.complex();
    let ne = m.num_edges();
    let basis = homology_generators(m).unwrap();
    let chains: Vec<Vec<i64>> = basis.iter().map(|l| l.to_chain(ne)).collect();
    let coeffs = [3i64, -1, 0, 2];
    let mut c = vec![0i64; ne];
    for (k, ch) in chains.iter().enumerate() {
        for e in 0..ne {
            c[e] += coeffs[k] * ch[e];
        }
    }
    // add boundaries of some faces: same class
    let d2 = m.boundary(2).unwrap();
    let mut c2 = c.clone();
    for f in [0usize, 5, 17] {
        for (e, s) in d2.column(f) {
            c2[e] += 2 * s as i64;
        }
    }
    assert_eq!(cycle_coordinates(m, &c, &basis).unwrap(), coeffs.to_vec());
    assert_eq!(cycle_coordinates(m, &c2, &basis).unwrap(), coeffs.to_vec());
    let sigma = homologous(m, &c2, &c).unwrap().expect("homologous");
    // ∂σ = c2 − c, checked from the incidence
    let mut d = vec![0i64; ne];
    for (f, &s) in sigma.iter().enumerate() {
        for (e, x) in d2.column(f) {
            d[e] += s * x as i64;
        }
    }
    assert!((0..ne).all(|e| d[e] == c2[e] - c[e]));
    // a generator against its double: not homologous
    let twice: Vec<i64> = chains[0].iter().map(|x| 2 * x).collect();
    assert!(homologous(m, &chains[0], &twice).unwrap().is_none());
    // the other basis (shortest) in coordinates of the first: an integral unimodular change
    let len = EdgeLengths::from_embedding(&g2).unwrap();
    let other = shortest_homology_basis(m, len.as_slice()).unwrap();
    let p: Vec<Vec<i64>> = other
        .iter()
        .map(|l| cycle_coordinates(m, &l.to_chain(ne), &basis).unwrap())
        .collect();
    assert_eq!(det(&p).abs(), 1);
    // not a cycle
    let mut open = vec![0i64; ne];
    open[0] = 1;
    assert!(matches!(
        homologous(m, &open, &c),
        Err(TopologyError::NotACycle { .. })
    ));
    // with boundary and non-orientable: the Möbius core twice is the boundary loop
    let mo = generators::mobius_strip(12, 3).unwrap();
    let core = homology_generators(&mo).unwrap();
    let ne = mo.num_edges();
    let g = core[0].to_chain(ne);
    let zero = vec![0i64; ne];
    assert!(homologous(&mo, &g, &zero).unwrap().is_none());
    let bl = &mo.boundary_loops()[0];
    let mut vs: Vec<usize> = bl.vertices.iter().map(|&v| v as usize).collect();
    vs.push(vs[0]);
    let b = path_through(&mo, &vs).to_chain(ne);
    let g2x: Vec<i64> = g.iter().map(|x| 2 * x).collect();
    let neg: Vec<i64> = g2x.iter().map(|x| -x).collect();
    assert!(
        homologous(&mo, &b, &g2x).unwrap().is_some()
            || homologous(&mo, &b, &neg).unwrap().is_some()
    );
    // Klein bottle: H₁ = Z ⊕ Z/2, so some generator is 2-torsion: twice it bounds
    let k = generators::klein_bottle(8, 6).unwrap();
    let ne = k.num_edges();
    let zero = vec![0i64; ne];
    let kl = homology_generators(&k).unwrap();
    let mut torsion = 0;
    for l in &kl {
        let c = l.to_chain(ne);
        assert!(homologous(&k, &c, &zero).unwrap().is_none());
        let c2: Vec<i64> = c.iter().map(|x| 2 * x).collect();
        if homologous(&k, &c2, &zero).unwrap().is_some() {
            torsion += 1;
        }
    }
    let sum: Vec<i64> = (0..ne)
        .map(|e| kl[0].to_chain(ne)[e] + kl[1].to_chain(ne)[e])
        .collect();
    let sum2: Vec<i64> = sum.iter().map(|x| 2 * x).collect();
    if homologous(&k, &sum2, &zero).unwrap().is_some() {
        torsion += 1;
    }
    assert_eq!(
        torsion, 1,
        "exactly one of a, b, a + b is the torsion class"
    );
}

#[test]
fn cut_meshes_are_disks() {
    for case in cases() {
        let m = &case.mesh;
        let comps = m.connected_components().count;
        assert_eq!(comps, 1);
        let cut = cut_graph(m).unwrap();
        let cm = cut_mesh(m, &cut).unwrap();
        let d = &cm.mesh;
        assert_eq!(d.num_faces(), m.num_faces(), "{}", case.name);
        assert_eq!(d.euler_characteristic(), 1, "{}", case.name);
        assert_eq!(d.boundary_loops().len(), 1, "{}", case.name);
        assert_eq!(d.connected_components().count, 1, "{}", case.name);
        assert!(d.is_orientable(), "{}", case.name);
        // the faces keep their corners' original vertices
        for f in 0..m.num_faces() {
            let orig: Vec<usize> = d
                .face_vertices(f)
                .iter()
                .map(|&v| cm.vertex_origin[v as usize])
                .collect();
            let mut want: Vec<usize> = m.face_vertices(f).iter().map(|&v| v as usize).collect();
            if cm.flipped[f] {
                want[1..].reverse();
            }
            assert_eq!(orig, want);
            for h in m.face_halfedges(f) {
                assert_eq!(cm.vertex_origin[cm.corner_vertex[h]], m.origin(h) as usize);
            }
        }
        for e in 0..d.num_edges() {
            let [a, b] = d.edge_vertices(e);
            let o = cm.edge_origin[e];
            let [oa, ob] = m.edge_vertices(o);
            let mut p = [cm.vertex_origin[a as usize], cm.vertex_origin[b as usize]];
            p.sort_unstable();
            assert_eq!(p, [oa as usize, ob as usize]);
        }
        // no dangling cut vertex: every vertex of the pruned cut has cut degree ≥ 2
        let mut deg = vec![0usize; m.num_vertices()];
        for &e in &cut.edges {
            for v in m.edge_vertices(e) {
                deg[v as usize] += 1;
            }
        }
        assert_eq!(
            cm.flipped.iter().any(|&x| x),
            !m.is_orientable(),
            "{}",
            case.name
        );
        for &e in cut.edges.iter().filter(|_| cut.edges.len() > 1) {
            for v in m.edge_vertices(e) {
                assert!(
                    deg[v as usize] >= 2 || m.is_boundary_vertex(v as usize),
                    "{}",
                    case.name
                );
            }
        }
        // closed genus g: the cut is a graph with E − V = 2g − 1
        if case.closed_orientable && case.expected > 0 {
            let nv = deg.iter().filter(|&&x| x > 0).count() as i64;
            assert_eq!(cut.edges.len() as i64 - nv, case.expected as i64 - 1);
        }
    }
}

#[test]
fn cut_through_required_vertices() {
    let t = generators::torus(2.0, 0.5, 12, 6).unwrap();
    let cones = [3usize, 40, 41, 70];
    let cut = cut_graph_through(&t, &cones).unwrap();
    for &c in &cones {
        assert!(
            cut.edges
                .iter()
                .any(|&e| t.edge_vertices(e).contains(&(c as u32))),
            "cone {c} on the cut"
        );
    }
    let cm = cut_mesh(&t, &cut).unwrap();
    assert_eq!(cm.mesh.euler_characteristic(), 1);
    assert_eq!(cm.mesh.boundary_loops().len(), 1);
    let bl = &cm.mesh.boundary_loops()[0];
    for &c in &cones {
        assert!(
            bl.vertices
                .iter()
                .any(|&v| cm.vertex_origin[v as usize] == c)
        );
    }
    // a sphere with cones: the cut is a tree through them
    let s = generators::icosphere(2).unwrap();
    let cut = cut_graph_through(&s, &[0, 5, 100]).unwrap();
    let cm = cut_mesh(&s, &cut).unwrap();
    assert_eq!(cm.mesh.euler_characteristic(), 1);
    assert_eq!(cm.mesh.boundary_loops().len(), 1);
    let bl = &cm.mesh.boundary_loops()[0];
    for c in [0usize, 5, 100] {
        assert!(
            bl.vertices
                .iter()
                .any(|&v| cm.vertex_origin[v as usize] == c)
        );
    }
    // one cone on a sphere: a single edge at the cone
    let cut = cut_graph_through(&s, &[42]).unwrap();
    assert_eq!(cut.edges.len(), 1);
    assert!(s.edge_vertices(cut.edges[0]).contains(&42));
    let cm = cut_mesh(&s, &cut).unwrap();
    assert_eq!(cm.mesh.euler_characteristic(), 1);
    assert_eq!(cm.mesh.boundary_loops()[0].edges.len(), 2);
    assert!(matches!(
        cut_graph_through(&s, &[100_000]),
        Err(TopologyError::VertexOutOfRange {
            vertex: 100_000,
            ..
        })
    ));
}

/// The disjoint union of surfaces (vertices and faces renumbered in order), with `extra`
/// unreferenced vertices at the end.
fn disjoint_union(parts: &[&SurfaceMesh], extra: usize) -> SurfaceMesh {
    let mut faces = stokes_complex::FaceList::new();
    let mut off = 0u32;
    for p in parts {
        for f in 0..p.num_faces() {
            let vs: Vec<u32> = p.face_vertices(f).iter().map(|v| v + off).collect();
            faces.push(&vs);
        }
        off += p.num_vertices() as u32;
    }
    SurfaceMesh::new(off as usize + extra, &faces).unwrap()
}

#[test]
fn several_components_add_up() {
    let t = generators::torus(2.0, 0.5, 8, 5).unwrap();
    let a = generators::annulus(1.0, 2.0, 2, 10).unwrap();
    let k = generators::klein_bottle(6, 6).unwrap();
    let g2 = generators::genus_surface(2, 1).unwrap();
    let u = disjoint_union(&[t.complex(), a.complex(), k.complex(), g2.complex()], 2);
    let loops = homology_generators(&u).unwrap();
    assert_eq!(loops.len(), 2 + 1 + 2 + 4);
    check_cycles(&u, &loops);
    assert_eq!(rank_in_h1_mod2(&u, &loops), 9);
    let len = vec![1.0; u.num_edges()];
    let short = shortest_homology_basis(&u, &len).unwrap();
    assert_eq!(short.len(), 9);
    check_cycles(&u, &short);
    assert_eq!(rank_in_h1_mod2(&u, &short), 9);
    // π₁ of the annulus component only
    let base = t.num_vertices() + 3;
    let pi1 = fundamental_group_generators(&u, base).unwrap();
    assert_eq!(pi1.len(), 1);
    assert!(pi1.iter().all(|l| l.vertices[0] == base));
    // every component is cut into a disk: χ = 4, four boundary loops, four components
    let cut = cut_graph(&u).unwrap();
    let cm = cut_mesh(&u, &cut).unwrap();
    assert_eq!(cm.mesh.num_faces(), u.num_faces());
    assert_eq!(
        cm.mesh.euler_characteristic(),
        4 + 2,
        "4 disks and 2 isolated vertices"
    );
    assert_eq!(cm.mesh.boundary_loops().len(), 4);
    assert_eq!(cm.vertex_origin.len(), cm.mesh.num_vertices());
    // the generators of the orientable components: the torus block is unimodular
    let tl: Vec<EdgePath> = loops
        .iter()
        .filter(|l| l.vertices[0] < t.num_vertices())
        .cloned()
        .collect();
    assert_eq!(tl.len(), 2);
    let i = intersection_matrix(t.complex(), &tl).unwrap();
    assert_eq!(det(&i).abs(), 1);
}

#[test]
fn tree_cotree_structure() {
    let g2 = generators::genus_surface(2, 1).unwrap();
    let m = g2.complex();
    let tc = stokes_topology::tree_cotree_at(m, 17).unwrap();
    assert_eq!(tc.root_of(0), 17);
    assert_eq!(tc.vertex_parent_edge(17), None);
    assert_eq!(tc.depth(17), 0);
    // every parent edge joins the vertex to a vertex one level up
    for v in 0..m.num_vertices() {
        if let Some(e) = tc.vertex_parent_edge(v) {
            assert!(tc.in_tree(e));
            let [a, b] = m.edge_vertices(e);
            let w = if a as usize == v { b } else { a } as usize;
            assert_eq!(tc.depth(w) + 1, tc.depth(v));
        }
    }
    // exactly one dual root on a closed surface; each face parent edge is a face edge
    let roots = (0..m.num_faces())
        .filter(|&f| tc.face_parent_edge(f).is_none())
        .count();
    assert_eq!(roots, 1);
    for f in 0..m.num_faces() {
        if let Some(e) = tc.face_parent_edge(f) {
            assert!(tc.in_cotree(e) && !tc.in_tree(e));
            assert!(m.face_halfedges(f).any(|h| m.edge(h) == e));
        }
    }
    // loops of leftover edges only
    let e = tc.leftover_edges()[0];
    let l = tc.loop_of(m, e).unwrap();
    assert!(l.edges.contains(&(e, 1)));
    assert!(is_simple(&l));
    let b = tc.based_loop_of(m, e).unwrap();
    assert_eq!(b.vertices[0], 17);
    let t = tc.vertex_parent_edge(0).unwrap();
    assert!(matches!(
        tc.loop_of(m, t),
        Err(TopologyError::TreeEdge { edge }) if edge == t
    ));
    assert!(matches!(
        tc.loop_of(m, m.num_edges()),
        Err(TopologyError::EdgeOutOfRange { .. })
    ));
    // the based loop reduces to a conjugate of the simple loop: same homology class
    let ne = m.num_edges();
    assert!(
        homologous(m, &l.to_chain(ne), &b.to_chain(ne))
            .unwrap()
            .is_some()
    );
    assert!(b.cyclically_reduced().len() <= b.len());
}

#[test]
fn dual_cocycles_are_closed_and_pair_to_intersections() {
    for m in [
        generators::genus_surface(3, 1).unwrap().complex().clone(),
        generators::annulus(1.0, 2.0, 3, 12)
            .unwrap()
            .complex()
            .clone(),
    ] {
        let loops = homology_generators(&m).unwrap();
        let i = intersection_matrix(&m, &loops).unwrap();
        let d2 = m.boundary(2).unwrap();
        let ne = m.num_edges();
        for (j, l) in loops.iter().enumerate() {
            let w = stokes_topology::dual_cocycle(&m, l).unwrap();
            // closed: vanishes on the boundary of every face
            for f in 0..m.num_faces() {
                let s: i64 = d2.column(f).map(|(e, x)| x as i64 * w[e]).sum();
                assert_eq!(s, 0, "face {f}");
            }
            for (k, lk) in loops.iter().enumerate() {
                let p: i64 = lk.to_chain(ne).iter().zip(&w).map(|(a, b)| a * b).sum();
                assert_eq!(p, i[k][j]);
            }
        }
    }
}

#[test]
fn optimal_basis_is_globally_shortest() {
    // genus 2 with pseudo-random lengths and a torus: against every base point's greedy
    let g2 = generators::genus_surface(2, 1).unwrap();
    let mut state = 0x2545_f491_4f6c_dd1du64;
    let rand_len: Vec<f64> = (0..g2.num_edges())
        .map(|_| {
            state = state
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            0.5 + (state >> 11) as f64 / (1u64 << 53) as f64
        })
        .collect();
    let t = generators::torus(2.0, 0.6, 10, 6).unwrap();
    let tl = EdgeLengths::from_embedding(&t).unwrap();
    for (m, len, count) in [
        (g2.complex(), rand_len.as_slice(), 4usize),
        (t.complex(), tl.as_slice(), 2),
    ] {
        let best = optimal_homology_basis(m, len).unwrap();
        assert_eq!(best.len(), count);
        check_cycles(m, &best);
        assert!(best.iter().all(is_simple));
        assert_eq!(rank_in_h1_mod2(m, &best), count);
        assert!(
            best.windows(2)
                .all(|w| w[0].length(len) <= w[1].length(len))
        );
        let total = |b: &[EdgePath]| b.iter().map(|l| l.length(len)).sum::<f64>();
        // no base point's greedy system is shorter, and the first loop is the shortest
        // non-separating loop through any vertex
        let mut first = f64::INFINITY;
        for x in 0..m.num_vertices() {
            let at_x = shortest_loops_at(m, len, x).unwrap();
            assert!(total(&best) <= total(&at_x) + 1e-9);
            first = first.min(at_x[0].length(len));
        }
        assert!((best[0].length(len) - first).abs() < 1e-9);
        assert!(total(&best) <= total(&shortest_homology_basis(m, len).unwrap()) + 1e-9);
    }
    // a thin torus: the tube polygon and the inner equator polygon
    let (big, r, nu, nv) = (2.0, 0.3, 24usize, 8usize);
    let thin = generators::torus(big, r, nu, nv).unwrap();
    let len = EdgeLengths::from_embedding(&thin).unwrap();
    let best = optimal_homology_basis(&thin, len.as_slice()).unwrap();
    let tube = 2.0 * nv as f64 * r * (std::f64::consts::PI / nv as f64).sin();
    let inner = 2.0 * nu as f64 * (big - r) * (std::f64::consts::PI / nu as f64).sin();
    assert!((best[0].length(len.as_slice()) - tube).abs() < 1e-9);
    assert!((best[1].length(len.as_slice()) - inner).abs() < 1e-9);
    let i = intersection_matrix(&thin, &best).unwrap();
    assert_eq!(det(&i).abs(), 1);
}

#[test]
fn quad_surfaces_of_voxel_sets() {
    // the digital surface of a voxel torus: quads, genus 1
    let vol = generators::voxel_torus(16, 0.6, 0.3).unwrap();
    let ds =
        stokes_complex::DigitalSurface::new(&vol, 1.0, stokes_complex::Adjacency::Object6).unwrap();
    let m = ds.mesh().complex();
    assert_eq!(m.euler_characteristic(), 0);
    let loops = homology_generators(m).unwrap();
    assert_eq!(loops.len(), 2);
    check_cycles(m, &loops);
    assert_eq!(rank_in_h1_mod2(m, &loops), 2);
    let i = intersection_matrix(m, &loops).unwrap();
    assert_eq!(det(&i).abs(), 1);
    let cm = cut_mesh(m, &cut_graph(m).unwrap()).unwrap();
    assert_eq!(cm.mesh.euler_characteristic(), 1);
    assert_eq!(cm.mesh.boundary_loops().len(), 1);
    let len = vec![1.0; m.num_edges()];
    let short = shortest_homology_basis(m, &len).unwrap();
    assert_eq!(det(&intersection_matrix(m, &short).unwrap()).abs(), 1);
    // a voxel ball: a sphere, no loops, cut open along one edge
    let ball = generators::voxel_ball(8, 0.9).unwrap();
    let ds = stokes_complex::DigitalSurface::new(&ball, 1.0, stokes_complex::Adjacency::Object6)
        .unwrap();
    let m = ds.mesh().complex();
    assert!(homology_generators(m).unwrap().is_empty());
    let cm = cut_mesh(m, &cut_graph(m).unwrap()).unwrap();
    assert_eq!(cm.mesh.euler_characteristic(), 1);
}
