//! Real cohomology from the kernel of the combinatorial Laplacian, and dual cocycles.

use faer::{Mat, Side};
use stokes_complex::{
    Adjacency, CellComplex, ComplexError, DigitalSurface, SimplicialComplex, generators,
};
use stokes_topology::real::{RealCohomology, combinatorial_laplacian, real_cohomology};
use stokes_topology::{TopologyError, dual_cocycles, homology_generators_all};

fn dot(x: &[f64], y: &[f64]) -> f64 {
    x.iter().zip(y).map(|(a, b)| a * b).sum()
}

fn norm(x: &[f64]) -> f64 {
    dot(x, x).sqrt()
}

/// ∂ₖx (zero for k = 0).
fn down<C: CellComplex + ?Sized>(c: &C, k: usize, x: &[f64]) -> Vec<f64> {
    if k == 0 || c.num_cells(k - 1) == 0 {
        return Vec::new();
    }
    c.boundary(k).unwrap().apply_f64(x)
}

/// ∂ₖ₊₁ᵀx, the coboundary (zero for k = dim).
fn up<C: CellComplex + ?Sized>(c: &C, k: usize, x: &[f64]) -> Vec<f64> {
    if k >= c.dim() || c.num_cells(k + 1) == 0 {
        return Vec::new();
    }
    c.boundary(k + 1).unwrap().transpose().apply_f64(x)
}

/// Deterministic pseudo-random values in [−1, 1).
fn noise(n: usize, seed: u64) -> Vec<f64> {
    let mut s = seed;
    (0..n)
        .map(|_| {
            s = s
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            ((s >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0
        })
        .collect()
}

/// The whole spectrum of Lₖ by a dense eigendecomposition (the independent reference).
fn dense_spectrum<C: CellComplex + ?Sized>(c: &C, k: usize) -> Vec<f64> {
    let l = combinatorial_laplacian(c, k).unwrap();
    let n = l.nrows();
    let mut d = Mat::<f64>::zeros(n, n);
    for t in l.triplet_iter() {
        d[(t.row, t.col)] = *t.val;
    }
    let mut ev = d.self_adjoint_eigenvalues(Side::Lower).unwrap();
    ev.sort_by(f64::total_cmp);
    ev
}

/// Checks the real cohomology of `c` in every degree against the known Betti numbers over R:
/// the basis size, closed and co-closed to 1e-10, orthonormal; the kernel dimension and the
/// gap against a dense eigendecomposition (when nₖ ≤ `dense_max`); and the dual cocycles of
/// the free homology generators pair to the identity.
fn check<C: CellComplex + ?Sized>(c: &C, betti: &[usize], dense_max: usize) {
    assert_eq!(c.dim() + 1, betti.len(), "dimension");
    let gens = homology_generators_all(c).unwrap();
    for (k, &bk) in betti.iter().enumerate() {
        let r = real_cohomology(c, k).unwrap();
        let n = c.num_cells(k);
        assert_eq!(r.degree, k);
        assert_eq!(r.betti(), bk, "b{k} over R");
        for h in &r.basis {
            assert_eq!(h.len(), n);
            let dh = up(c, k, h);
            let bh = down(c, k, h);
            assert!(norm(&dh) < 1e-10, "b{k}: not closed: {:e}", norm(&dh));
            assert!(norm(&bh) < 1e-10, "b{k}: not co-closed: {:e}", norm(&bh));
        }
        assert!(r.closed_residual < 1e-10 && r.coclosed_residual < 1e-10);
        for (i, hi) in r.basis.iter().enumerate() {
            for (j, hj) in r.basis.iter().enumerate() {
                let g = dot(hi, hj);
                let want = if i == j { 1.0 } else { 0.0 };
                assert!((g - want).abs() < 1e-10, "Gram[{i}][{j}] = {g}");
            }
        }
        assert!(r.kernel_eigenvalues.iter().all(|l| l.abs() < 1e-10));
        if n > bk {
            let gap = r.gap.expect("a gap");
            assert!(gap > 1e-6, "gap {gap}");
            if n <= dense_max {
                let ev = dense_spectrum(c, k);
                let zeros = ev.iter().filter(|&&l| l.abs() < 1e-9).count();
                assert_eq!(zeros, bk, "dim ker L{k} (dense)");
                assert!(
                    (ev[bk] - gap).abs() < 1e-8 * ev[bk].max(1.0),
                    "gap {gap} vs {}",
                    ev[bk]
                );
            }
        }
        // dual cocycles of the free generators: ⟨ωⱼ, γᵢ⟩ = δᵢⱼ, closed and co-closed
        let cycles: Vec<_> = gens.free(k).map(|g| g.chain.clone()).collect();
        assert_eq!(cycles.len(), bk);
        let omega = r.dual_cocycles(c, &cycles).unwrap();
        assert_eq!(omega.len(), bk);
        for (j, w) in omega.iter().enumerate() {
            let scale = norm(w).max(1.0);
            assert!(norm(&up(c, k, w)) < 1e-10 * scale);
            assert!(norm(&down(c, k, w)) < 1e-10 * scale);
            for (i, g) in cycles.iter().enumerate() {
                let p: f64 = g.iter().map(|&(cell, v)| w[cell] * v as f64).sum();
                let want = if i == j { 1.0 } else { 0.0 };
                assert!((p - want).abs() < 1e-10, "b{k}: ⟨ω{j}, γ{i}⟩ = {p}");
            }
        }
    }
}

#[test]
fn sphere() {
    check(&generators::icosphere(2).unwrap(), &[1, 0, 1], 600);
    check(&generators::sphere_tetrahedron(), &[1, 0, 1], 600);
}

#[test]
fn torus() {
    check(
        &generators::torus(1.0, 0.4, 12, 8).unwrap(),
        &[1, 2, 1],
        600,
    );
}

#[test]
fn genus_two() {
    check(&generators::genus_surface(2, 1).unwrap(), &[1, 4, 1], 800);
}

#[test]
fn klein_bottle_has_b1_one_over_r() {
    check(&generators::klein_bottle(8, 6).unwrap(), &[1, 1, 0], 600);
}

#[test]
fn projective_plane_is_acyclic_over_r() {
    check(&generators::projective_plane(1).unwrap(), &[1, 0, 0], 600);
}

#[test]
fn mobius_strip() {
    check(&generators::mobius_strip(12, 3).unwrap(), &[1, 1, 0], 600);
}

#[test]
fn voxel_torus_cubical_and_digital_surface() {
    let v = generators::voxel_torus(12, 0.6, 0.3).unwrap();
    let solid = v.to_cubical(1.0).unwrap();
    check(&solid, &[1, 1, 0, 0], 0);
    let s = DigitalSurface::new(&v, 1.0, Adjacency::Object6).unwrap();
    check(&s, &[1, 2, 1], 0);
}

#[test]
fn tetrahedralised_cube() {
    check(
        &generators::cube_tetrahedra(2, 1.0).unwrap(),
        &[1, 0, 0, 0],
        600,
    );
}

/// Two disjoint tetrahedron boundaries: b₀ = 2, b₂ = 2.
fn two_spheres() -> SimplicialComplex {
    let tet = [[0u32, 1, 2], [0, 1, 3], [0, 2, 3], [1, 2, 3]];
    let faces: Vec<[u32; 3]> = tet
        .iter()
        .copied()
        .chain(tet.iter().map(|f| f.map(|v| v + 4)))
        .collect();
    SimplicialComplex::new(8, &faces).unwrap()
}

#[test]
fn two_components() {
    let c = two_spheres();
    check(&c, &[2, 0, 2], 600);
    // the kernel of L₀ is the locally constant functions
    let r = real_cohomology(&c, 0).unwrap();
    for h in &r.basis {
        assert!((h[0] - h[3]).abs() < 1e-12 && (h[4] - h[7]).abs() < 1e-12);
    }
}

#[test]
fn laplacian_matches_its_definition() {
    let cases: Vec<Box<dyn CellComplex>> = vec![
        Box::new(generators::klein_bottle(6, 5).unwrap()),
        Box::new(generators::cube_tetrahedra(2, 1.0).unwrap()),
        Box::new(
            generators::voxel_torus(10, 0.6, 0.3)
                .unwrap()
                .to_cubical(1.0)
                .unwrap(),
        ),
        Box::new(generators::mobius_strip(8, 2).unwrap()),
    ];
    for c in &cases {
        let c = c.as_ref();
        for k in 0..=c.dim() {
            let l = combinatorial_laplacian(c, k).unwrap();
            let n = c.num_cells(k);
            assert_eq!((l.nrows(), l.ncols()), (n, n));
            let mut dense = vec![vec![0.0; n]; n];
            for t in l.triplet_iter() {
                assert_eq!(*t.val, t.val.round(), "integer entries");
                assert!(*t.val != 0.0, "no stored zeros");
                dense[t.row][t.col] += *t.val;
            }
            // symmetric, diagonal = faces + cofaces
            let faces = |i: usize| {
                if k == 0 {
                    0
                } else {
                    c.boundary(k).unwrap().column(i).count()
                }
            };
            let cofaces = c.coface_counts(k);
            for i in 0..n {
                assert_eq!(dense[i][i], (faces(i) + cofaces[i] as usize) as f64);
                for j in 0..i {
                    assert_eq!(dense[i][j], dense[j][i]);
                }
            }
            // L x = ∂ᵀ∂x + ∂'∂'ᵀx for a random x
            let x = noise(n, 7 + k as u64);
            let mut want = vec![0.0; n];
            if k >= 1 {
                let bx = down(c, k, &x);
                let t = c.boundary(k).unwrap().transpose().apply_f64(&bx);
                want.iter_mut().zip(&t).for_each(|(w, v)| *w += v);
            }
            if k < c.dim() {
                let ux = up(c, k, &x);
                let t = c.boundary(k + 1).unwrap().apply_f64(&ux);
                want.iter_mut().zip(&t).for_each(|(w, v)| *w += v);
            }
            for i in 0..n {
                let got: f64 = (0..n).map(|j| dense[i][j] * x[j]).sum();
                assert!((got - want[i]).abs() < 1e-12, "k = {k}, row {i}");
            }
        }
    }
    // L₀ of a path 0 – 1 – 2 is the graph Laplacian
    let p = SimplicialComplex::new(3, [[0u32, 1], [1, 2]]).unwrap();
    let l = combinatorial_laplacian(&p, 0).unwrap();
    let want = [[1.0, -1.0, 0.0], [-1.0, 2.0, -1.0], [0.0, -1.0, 1.0]];
    for (i, row) in want.iter().enumerate() {
        for (j, &v) in row.iter().enumerate() {
            let got = l.get(i, j).copied().unwrap_or(0.0);
            assert_eq!(got, v);
        }
    }
}

#[test]
fn dual_cocycles_depend_on_classes_only() {
    let t = generators::torus(1.0, 0.4, 10, 6).unwrap();
    let gens = homology_generators_all(&t).unwrap();
    let cycles: Vec<Vec<f64>> = gens
        .free(1)
        .map(|g| {
            let mut x = vec![0.0; t.num_cells(1)];
            for &(e, v) in &g.chain {
                x[e] += v as f64;
            }
            x
        })
        .collect();
    let omega = dual_cocycles(&t, 1, &cycles).unwrap();
    // γ₀ + ∂(a few triangles) is homologous to γ₀: the same dual cocycles
    let mut sigma = vec![0.0; t.num_cells(2)];
    sigma[0] = 1.0;
    sigma[5] = -2.0;
    sigma[17] = 3.0;
    let bd = t.boundary(2).unwrap().apply_f64(&sigma);
    let mut moved = cycles.clone();
    moved[0].iter_mut().zip(&bd).for_each(|(a, b)| *a += b);
    let omega2 = dual_cocycles(&t, 1, &moved).unwrap();
    for (a, b) in omega.iter().zip(&omega2) {
        let d: Vec<f64> = a.iter().zip(b).map(|(x, y)| x - y).collect();
        assert!(norm(&d) < 1e-10);
    }
    // γ₀ + γ₁ and γ₁: the dual basis changes as the inverse transpose
    let sum: Vec<f64> = cycles[0]
        .iter()
        .zip(&cycles[1])
        .map(|(a, b)| a + b)
        .collect();
    let omega3 = dual_cocycles(&t, 1, &[sum, cycles[1].clone()]).unwrap();
    // ω'₀ = ω₀, ω'₁ = ω₁ − ω₀
    for i in 0..omega[0].len() {
        assert!((omega3[0][i] - omega[0][i]).abs() < 1e-10);
        assert!((omega3[1][i] - (omega[1][i] - omega[0][i])).abs() < 1e-10);
    }
}

#[test]
fn harmonic_part_of_a_cocycle() {
    let t = generators::torus(1.0, 0.4, 10, 6).unwrap();
    let r: RealCohomology = real_cohomology(&t, 1).unwrap();
    // x = 2h₀ − h₁ + dα: its harmonic part is 2h₀ − h₁
    let alpha = noise(t.num_cells(0), 3);
    let da = up(&t, 0, &alpha);
    let x: Vec<f64> = (0..t.num_cells(1))
        .map(|i| 2.0 * r.basis[0][i] - r.basis[1][i] + da[i])
        .collect();
    let h = r.harmonic_part(&x).unwrap();
    for i in 0..x.len() {
        assert!((h[i] - (2.0 * r.basis[0][i] - r.basis[1][i])).abs() < 1e-10);
    }
    assert!(matches!(
        r.harmonic_part(&x[1..]),
        Err(TopologyError::LengthMismatch { .. })
    ));
}

#[test]
fn errors_are_typed() {
    let t = generators::torus(1.0, 0.4, 10, 6).unwrap();
    assert!(matches!(
        real_cohomology(&t, 3),
        Err(TopologyError::Complex(ComplexError::DegreeOutOfRange {
            k: 3,
            dim: 2
        }))
    ));
    assert!(matches!(
        combinatorial_laplacian(&t, 5),
        Err(TopologyError::Complex(
            ComplexError::DegreeOutOfRange { .. }
        ))
    ));
    let gens = homology_generators_all(&t).unwrap();
    let g: Vec<_> = gens.free(1).map(|g| g.chain.clone()).collect();
    // wrong count
    assert!(matches!(
        dual_cocycles(&t, 1, &g[..1]),
        Err(TopologyError::LengthMismatch {
            expected: 2,
            got: 1,
            ..
        })
    ));
    // the same class twice: P singular
    assert!(matches!(
        dual_cocycles(&t, 1, &[g[0].clone(), g[0].clone()]),
        Err(TopologyError::SingularMatrix { .. })
    ));
    // a boundary is zero in homology
    let bd = t.boundary(2).unwrap().column(0).map(|(e, s)| (e, s as i64));
    let mut bd: Vec<(usize, i64)> = bd.collect();
    bd.sort_unstable();
    assert!(matches!(
        dual_cocycles(&t, 1, &[g[0].clone(), bd]),
        Err(TopologyError::SingularMatrix { .. })
    ));
    // a chain that is not a cycle
    assert!(matches!(
        dual_cocycles(&t, 1, &[g[0].clone(), vec![(0, 1)]]),
        Err(TopologyError::Hodge { .. })
    ));
    // a cell out of range, a dense chain of the wrong length, a non-finite value
    let ne = t.num_cells(1);
    assert!(matches!(
        dual_cocycles(&t, 1, &[g[0].clone(), vec![(ne, 1)]]),
        Err(TopologyError::Hodge { .. })
    ));
    assert!(matches!(
        dual_cocycles(&t, 1, &[vec![0.0; ne], vec![0.0; ne - 1]]),
        Err(TopologyError::Hodge { .. })
    ));
    let mut nan = vec![0.0; ne];
    nan[3] = f64::NAN;
    assert!(matches!(
        dual_cocycles(&t, 1, &[vec![0.0; ne], nan]),
        Err(TopologyError::Hodge { .. })
    ));
    // the torsion generator of the Klein bottle pairs to zero with every harmonic cocycle
    let k = generators::klein_bottle(8, 6).unwrap();
    let kg = homology_generators_all(&k).unwrap();
    let torsion: Vec<_> = kg.torsion(1).map(|g| g.chain.clone()).collect();
    assert_eq!(torsion.len(), 1);
    assert!(matches!(
        dual_cocycles(&k, 1, &torsion),
        Err(TopologyError::SingularMatrix { .. })
    ));
    // the generators themselves are accepted as chains
    let free: Vec<_> = kg.free(1).cloned().collect();
    assert_eq!(dual_cocycles(&k, 1, &free).unwrap().len(), 1);
}

/// Medium complexes go through the shift-invert Krylov path (nₖ ≫ 96): still closed and
/// co-closed to 1e-10.
#[test]
fn medium_complexes_krylov_path() {
    let t = generators::torus(1.0, 0.4, 48, 24).unwrap();
    let g = generators::genus_surface(3, 2).unwrap();
    let v = generators::voxel_torus(24, 0.6, 0.3).unwrap();
    let s = DigitalSurface::new(&v, 1.0, Adjacency::Object6).unwrap();
    let cases: [(&dyn CellComplex, usize, usize); 3] = [(&t, 1, 2), (&g, 1, 6), (&s, 1, 2)];
    for (c, k, b) in cases {
        let r = real_cohomology(c, k).unwrap();
        assert!(r.gap.unwrap() > 1e-4);
        assert_eq!(r.betti(), b);
        for h in &r.basis {
            assert!(norm(&up(c, k, h)) < 1e-10 && norm(&down(c, k, h)) < 1e-10);
        }
    }
}

#[test]
fn a_basis_is_tied_to_its_complex() {
    let t = generators::torus(1.0, 0.4, 10, 6).unwrap();
    let other = generators::torus(1.0, 0.4, 12, 6).unwrap();
    let r = real_cohomology(&t, 1).unwrap();
    assert_eq!(r.num_cells, t.num_cells(1));
    let g = homology_generators_all(&other).unwrap();
    let cycles: Vec<_> = g.free(1).map(|g| g.chain.clone()).collect();
    assert!(matches!(
        r.dual_cocycles(&other, &cycles),
        Err(TopologyError::LengthMismatch { .. })
    ));
    // b₁ = 0: no cocycles, and the harmonic part of anything is zero
    let p = generators::projective_plane(1).unwrap();
    let r = real_cohomology(&p, 1).unwrap();
    let empty: Vec<Vec<f64>> = Vec::new();
    assert!(r.dual_cocycles(&p, &empty).unwrap().is_empty());
    assert!(
        r.harmonic_part(&vec![1.0; p.num_cells(1)])
            .unwrap()
            .iter()
            .all(|&v| v == 0.0)
    );
    assert!(r.harmonic_part(&[1.0]).is_err());
}
