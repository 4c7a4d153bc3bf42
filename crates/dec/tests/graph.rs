//! The calculus on a graph (issue 17): the segment dual's stars against the flag-sum oracle
//! and the definitions, and the operators that follow from them.

use stokes_complex::{CellComplex, EdgeLengths, Graph};
use stokes_dec::{
    Barycentric, Calculus, D0, D1, Dim1, DualStructure, Intrinsic, circumcentric_reference,
};

/// A pseudo-random graph: a path through all vertices plus random chords (some parallel).
fn random_graph(n: usize, chords: usize, seed: u64) -> (Graph, Vec<f64>) {
    let mut s = seed;
    let mut next = || {
        s = s
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (s >> 33) as usize
    };
    let mut edges: Vec<[u32; 2]> = (0..n - 1).map(|i| [i as u32, i as u32 + 1]).collect();
    while edges.len() < n - 1 + chords {
        let (a, b) = (next() % n, next() % n);
        if a != b {
            edges.push([a as u32, b as u32]);
        }
    }
    let lengths = (0..edges.len())
        .map(|_| 0.1 + (next() % 1000) as f64 / 250.0)
        .collect();
    (Graph::new(n, edges).unwrap(), lengths)
}

#[test]
fn graph_stars_are_half_incident_lengths_and_inverse_lengths() {
    let (g, l) = random_graph(40, 70, 9);
    let lengths = EdgeLengths::new(&g, l.clone()).unwrap();
    let geo = Intrinsic::new(g.clone(), lengths).unwrap();
    let calc = Calculus::<_, Dim1>::new(&geo).unwrap();
    let s0 = calc
        .star::<D0>()
        .unwrap()
        .matrix()
        .diagonal()
        .unwrap()
        .to_vec();
    let s1 = calc
        .star::<D1>()
        .unwrap()
        .matrix()
        .diagonal()
        .unwrap()
        .to_vec();
    let mut expect0 = vec![0.0; 40];
    for (e, &[a, b]) in g.edges().iter().enumerate() {
        expect0[a as usize] += l[e] / 2.0;
        expect0[b as usize] += l[e] / 2.0;
        assert!((s1[e] - 1.0 / l[e]).abs() < 1e-14);
    }
    for v in 0..40 {
        assert!((s0[v] - expect0[v]).abs() < 1e-12, "vertex {v}");
    }
    // the fast path against the flag sum, for both duals
    let oracle = circumcentric_reference(&geo).unwrap();
    for fast in [
        stokes_dec::Circumcentric.volumes(&geo).unwrap(),
        Barycentric.volumes(&geo).unwrap(),
    ] {
        for k in 0..2 {
            let (a, b) = (
                fast.dual[k].as_ref().unwrap(),
                oracle.dual[k].as_ref().unwrap(),
            );
            assert!(
                a.iter().zip(b).all(|(x, y)| (x - y).abs() < 1e-12),
                "dual {k}"
            );
            let (a, b) = (&fast.primal[k], &oracle.primal[k]);
            assert!(
                a.iter().zip(b).all(|(x, y)| (x - y).abs() < 1e-12),
                "primal {k}"
            );
        }
    }
    // δ₁ is the adjoint of d₀ and d₀ᵀ⋆₁d₀ the weighted graph Laplacian (weights 1/ℓ)
    let lap = calc.laplacian().unwrap().matrix().to_dense();
    for &[a, b] in g.edges() {
        assert!(lap[a as usize][b as usize] < 0.0);
    }
    for v in 0..40 {
        let row: f64 = lap[v].iter().sum();
        assert!(row.abs() < 1e-12, "the constants are harmonic");
    }
    let x: Vec<f64> = (0..40).map(|i| (i as f64 * 0.37).sin()).collect();
    let y: Vec<f64> = (0..g.num_cells(1))
        .map(|i| (i as f64 * 0.11).cos())
        .collect();
    let d0x = calc.d::<D0>().unwrap().matrix().apply(&x);
    let dy = calc.codifferential::<D1>().unwrap().matrix().apply(&y);
    let lhs: f64 = d0x
        .iter()
        .zip(&y)
        .zip(&s1)
        .map(|((a, b), w)| a * b * w)
        .sum();
    let rhs: f64 = x
        .iter()
        .zip(&dy)
        .zip(&s0)
        .map(|((a, b), w)| a * b * w)
        .sum();
    assert!(
        (lhs - rhs).abs() < 1e-10 * lhs.abs().max(1.0),
        "{lhs} {rhs}"
    );
}

#[test]
fn unit_graph_and_bad_lengths() {
    let g = Graph::new(3, vec![[0, 1], [1, 2]]).unwrap();
    let calc = Calculus::<_, Dim1>::new(&g).unwrap();
    let s0 = calc
        .star::<D0>()
        .unwrap()
        .matrix()
        .diagonal()
        .unwrap()
        .to_vec();
    assert_eq!(s0, vec![0.5, 1.0, 0.5]);
    assert!(EdgeLengths::new(&g, vec![1.0, 0.0]).is_err());
}
