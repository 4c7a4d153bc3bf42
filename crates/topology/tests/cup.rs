//! The cup product and the cup form, checked against the intersection numbers of the loops
//! (C = −X⁻¹), the DEC primal wedge (∫ αᵢ ∧ αⱼ = Cᵢⱼ), and the cocycle identities of the
//! Alexander–Whitney formula (δ(α ⌣ β) = 0 for cocycles on a tetrahedral mesh,
//! ⟨δf ⌣ β, [M]⟩ = 0 on a closed surface).

use proptest::prelude::*;
use stokes_complex::{Adjacency, CellComplex, DigitalSurface, Embedded, SurfaceMesh, generators};
use stokes_dec::{Calculus, Dim2};
use stokes_topology::{
    EdgePath, TopologyError, cup_form, cup_product, homology_generators, intersection_matrix,
    shortest_homology_basis,
};

/// δ₀f for a 0-cochain f (one value per vertex): (δf)(e) = f(head) − f(tail).
fn d0<C: CellComplex + ?Sized>(c: &C, f: &[i64]) -> Vec<i64> {
    let d1 = c.boundary(1).unwrap();
    (0..d1.ncols())
        .map(|e| d1.column(e).map(|(v, s)| s as i64 * f[v]).sum())
        .collect()
}

/// −X⁻¹ for a unimodular integer matrix X, exactly: fraction-free Gauss–Jordan on [X | I]
/// in i128, rows kept primitive, until the left block is diagonal.
fn minus_inverse(x: &[Vec<i64>]) -> Vec<Vec<i64>> {
    let n = x.len();
    let mut a: Vec<Vec<i128>> = x
        .iter()
        .enumerate()
        .map(|(i, r)| {
            let mut row: Vec<i128> = r.iter().map(|&v| v as i128).collect();
            row.extend((0..n).map(|j| i128::from(i == j)));
            row
        })
        .collect();
    for k in 0..n {
        let p = (k..n).find(|&i| a[i][k] != 0).expect("singular");
        a.swap(p, k);
        for i in (0..n).filter(|&i| i != k) {
            let (f, g) = (a[i][k], a[k][k]);
            for j in 0..2 * n {
                a[i][j] = a[i][j] * g - a[k][j] * f;
            }
        }
        // keep the numbers small: divide each row by the gcd of its entries
        for row in a.iter_mut() {
            let g = row.iter().fold(0i128, |g, &v| gcd(g, v.abs()));
            if g > 1 {
                row.iter_mut().for_each(|v| *v /= g);
            }
        }
    }
    (0..n)
        .map(|i| {
            (0..n)
                .map(|j| {
                    assert_eq!(a[i][n + j] % a[i][i], 0, "X⁻¹ is not integral");
                    -(a[i][n + j] / a[i][i]) as i64
                })
                .collect()
        })
        .collect()
}

fn gcd(a: i128, b: i128) -> i128 {
    if b == 0 { a } else { gcd(b, a % b) }
}

/// The determinant (Bareiss, i128).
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
    sign * a[n - 1][n - 1]
}

/// Every check of the cup form of `mesh` in the basis dual to `loops`; returns the matrix.
fn check(mesh: &Embedded<SurfaceMesh>, loops: &[EdgePath]) -> Vec<Vec<i64>> {
    let cf = cup_form(mesh, loops).unwrap();
    let c = &cf.matrix;
    let n = loops.len();
    let ne = mesh.num_edges();
    // the dual cocycles: cocycles (δα = ∂₂ᵀα = 0) with αᵢ(γⱼ) = δᵢⱼ
    let d2 = mesh.boundary(2).unwrap();
    for (i, a) in cf.dual_cocycles.iter().enumerate() {
        for f in 0..mesh.num_faces() {
            assert_eq!(d2.column(f).map(|(e, s)| s as i64 * a[e]).sum::<i64>(), 0);
        }
        for (j, l) in loops.iter().enumerate() {
            let g = l.to_chain(ne);
            let p: i64 = g.iter().zip(a).map(|(x, y)| x * y).sum();
            assert_eq!(p, i64::from(i == j), "α{i}(γ{j})");
        }
    }
    // antisymmetric and unimodular
    for i in 0..n {
        for j in 0..n {
            assert_eq!(c[i][j], -c[j][i], "not antisymmetric at ({i}, {j})");
        }
    }
    assert_eq!(det(c), 1, "det C ≠ 1");
    // C = −X⁻¹ with X the intersection matrix of the loops
    let x = intersection_matrix(mesh, loops).unwrap();
    assert_eq!(*c, minus_inverse(&x), "C ≠ −X⁻¹");
    // against the DEC primal wedge: ∫ αᵢ ∧ αⱼ = Cᵢⱼ (the wedge antisymmetrises the cup
    // product over the vertex orderings; on cocycles it gives the same class)
    let calc = Calculus::<_, Dim2>::new(mesh).unwrap();
    let forms: Vec<_> = cf
        .dual_cocycles
        .iter()
        .map(|a| calc.form(a.iter().map(|&v| v as f64).collect()).unwrap())
        .collect();
    for i in 0..n {
        for j in 0..n {
            let w: f64 = calc
                .wedge11(&forms[i], &forms[j])
                .unwrap()
                .values()
                .iter()
                .sum();
            assert!(
                (w - c[i][j] as f64).abs() < 1e-9,
                "∫α{i}∧α{j} = {w}, C = {}",
                c[i][j]
            );
        }
    }
    cf.matrix
}

#[test]
fn one_triangle_front_and_back() {
    use stokes_complex::SimplicialComplex;
    // [0, 2, 1] is stored with the opposite orientation of [0, 1, 2]: the sign flips
    let t = SimplicialComplex::new(3, [[0u32, 1, 2]]).unwrap();
    let r = stokes_complex::SurfaceMesh::from_triangles(3, &[[0, 2, 1]]).unwrap();
    for (c, eps) in [(&t as &dyn CellComplex, 1), (&r, -1)] {
        // edges [0,1], [0,2], [1,2] in both
        assert_eq!(
            cup_product(c, &[3, 0, 0], &[0, 0, 5]).unwrap(),
            vec![15 * eps]
        );
        assert_eq!(cup_product(c, &[0, 0, 5], &[3, 0, 0]).unwrap(), vec![0]);
        assert_eq!(cup_product(c, &[0, 7, 0], &[0, 7, 0]).unwrap(), vec![0]);
    }
}

#[test]
fn torus_with_tree_cotree_and_shortest_loops() {
    let t = generators::torus(2.0, 0.6, 16, 8).unwrap();
    let loops = homology_generators(&t).unwrap();
    let c = check(&t, &loops);
    assert_eq!(c[0][1].abs(), 1);
    let lengths: Vec<f64> = vec![1.0; t.num_edges()];
    check(&t, &shortest_homology_basis(&t, &lengths).unwrap());
    // γ′ = (−γ₁, −γ₀): α′ = (−α₁, −α₀), so C′₀₁ = ⟨α₁ ⌣ α₀, [M]⟩ = −C₀₁
    let rev: Vec<EdgePath> = loops.iter().rev().map(EdgePath::reversed).collect();
    let d = check(&t, &rev);
    assert_eq!(d[0][1], -c[0][1]);
}

#[test]
fn genus_two() {
    let g = generators::genus_surface(2, 1).unwrap();
    check(&g, &homology_generators(&g).unwrap());
}

#[test]
fn coboundaries_cup_to_zero_in_cohomology() {
    // ⟨δf ⌣ β, [M]⟩ = ⟨δ(f ⌣ β), [M]⟩ = 0 for a cocycle β: fails with a wrong face sign
    let g = generators::genus_surface(2, 1).unwrap();
    let loops = homology_generators(&g).unwrap();
    let cf = cup_form(&g, &loops).unwrap();
    let f: Vec<i64> = (0..g.num_vertices())
        .map(|v| (v as i64 * 7919) % 13 - 6)
        .collect();
    let df = d0(&g, &f);
    for b in &cf.dual_cocycles {
        for (x, y) in [(&df, b), (b, &df)] {
            let p = cup_product(&g, x, y).unwrap();
            let s: i64 = p
                .iter()
                .zip(&cf.fundamental_class)
                .map(|(v, &o)| v * o as i64)
                .sum();
            assert_eq!(s, 0);
        }
    }
}

#[test]
fn cocycles_cup_to_cocycles_on_tetrahedra() {
    // δ₂(δf ⌣ δg) = 0 on a tetrahedral mesh (the Leibniz rule; its triangles are simplices)
    let c = generators::cube_tetrahedra(2, 1.0).unwrap();
    let nv = c.num_cells(0);
    let f: Vec<i64> = (0..nv).map(|v| (v as i64 * 31) % 7 - 3).collect();
    let h: Vec<i64> = (0..nv).map(|v| (v as i64 * 17) % 5 - 2).collect();
    let p = cup_product(&c, &d0(&c, &f), &d0(&c, &h)).unwrap();
    assert!(p.iter().any(|&v| v != 0));
    let d3 = c.boundary(3).unwrap();
    for t in 0..c.num_cells(3) {
        assert_eq!(
            d3.column(t).map(|(f, s)| s as i64 * p[f]).sum::<i64>(),
            0,
            "tet {t}"
        );
    }
}

#[test]
fn refused_inputs() {
    let klein = generators::klein_bottle(8, 6).unwrap();
    let loops = homology_generators(&klein).unwrap();
    let e = cup_form(&klein, &loops).unwrap_err();
    assert!(
        matches!(e, TopologyError::NotClosedOrientable { .. }),
        "{e}"
    );
    assert!(e.to_string().contains("not orientable"));
    let disk = generators::disk(3, 8).unwrap();
    let e = cup_form(&disk, &[]).unwrap_err();
    assert!(e.to_string().contains("lies in 1 faces"), "{e}");
    let t = generators::torus(2.0, 0.6, 12, 6).unwrap();
    let loops = homology_generators(&t).unwrap();
    let twice = vec![loops[0].clone(), loops[0].clone()];
    assert!(matches!(
        cup_form(&t, &twice),
        Err(TopologyError::NotABasis)
    ));
    assert!(matches!(
        cup_form(&t, &loops[..1]),
        Err(TopologyError::NotABasis)
    ));
    let open = EdgePath {
        vertices: loops[0].vertices[..2].to_vec(),
        edges: loops[0].edges[..1].to_vec(),
    };
    let e = cup_form(&t, &[open, loops[1].clone()]).unwrap_err();
    assert!(matches!(e, TopologyError::NotACycle { .. }), "{e}");
    // squares are not simplices
    let v = generators::voxel_torus(8, 0.6, 0.3).unwrap();
    let s = DigitalSurface::new(&v, 1.0, Adjacency::Object6).unwrap();
    let e = cup_product(&s, &vec![0; s.num_cells(1)], &vec![0; s.num_cells(1)]).unwrap_err();
    assert!(e.to_string().contains("has 4 edges"), "{e}");
    let e = cup_product(&t, &[1, 2], &[]).unwrap_err();
    assert!(matches!(e, TopologyError::LengthMismatch { .. }), "{e}");
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(4))]

    /// Random genus: the cup form is antisymmetric, det 1 and −X⁻¹.
    #[test]
    fn random_genus(g in 1usize..5) {
        let s = generators::genus_surface(g, 1).unwrap();
        let loops = homology_generators(&s).unwrap();
        prop_assert_eq!(loops.len(), 2 * g);
        check(&s, &loops);
    }
}
