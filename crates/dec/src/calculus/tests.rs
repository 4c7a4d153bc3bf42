//! The routes to the same operator agree: the calculus' edge-assembled Laplacian, the sparse
//! product d₀ᵀ⋆₁d₀, and (circumcentric triangle meshes) the cotangent assembler of `cotan`.

use super::*;
use crate::{Barycentric, D0, Dim2, Dim3, cotan};
use stokes_complex::{CubicalComplex, generators};

fn max_relative(a: &[Vec<f64>], b: &[Vec<f64>]) -> f64 {
    assert_eq!(a.len(), b.len());
    let scale = b.iter().flatten().fold(0.0f64, |m, x| m.max(x.abs()));
    let diff = a
        .iter()
        .flatten()
        .zip(b.iter().flatten())
        .fold(0.0f64, |m, (x, y)| m.max((x - y).abs()));
    diff / scale
}

fn check<G: Geometry, N: Dimension>(calc: &Calculus<G, N>)
where
    D0: InDim<N>,
{
    let fast = calc.laplacian().unwrap().matrix().to_dense();
    let slow = calc.laplacian_by_composition().unwrap().to_dense();
    assert!(max_relative(&fast, &slow) < 1e-13);
}

#[test]
fn edge_assembly_is_the_product_on_every_complex_and_dual() {
    let annulus = generators::annulus(0.5, 1.0, 3, 12).unwrap();
    check(&Calculus::<_, Dim2>::new(&annulus).unwrap());
    check(&Calculus::<_, Dim2>::with_dual(&annulus, Barycentric).unwrap());
    check(&Calculus::<_, Dim2>::new(CubicalComplex::grid(&[4, 3], 0.5).unwrap()).unwrap());
    check(&Calculus::<_, Dim3>::new(generators::cube_tetrahedra(2, 1.0).unwrap()).unwrap());
    let torus = generators::torus(1.0, 0.3, 12, 7).unwrap();
    check(&Calculus::<_, Dim2>::with_dual(&torus, crate::IntrinsicDelaunay::default()).unwrap());
}

#[test]
fn the_calculus_laplacian_is_the_cotangent_assembler() {
    let torus = generators::torus(1.0, 0.3, 12, 7).unwrap();
    let calc = Calculus::<_, Dim2>::new(&torus).unwrap();
    let m = cotan::assemble(
        torus.num_vertices(),
        torus.positions(),
        &torus.triangles().unwrap(),
    )
    .unwrap();
    let fast = calc.laplacian().unwrap().matrix().to_dense();
    let assembled = Matrix::Sparse(m.laplacian).to_dense();
    assert!(max_relative(&fast, &assembled) < 1e-13);
}

#[test]
fn edge_weights_are_checked() {
    assert!(matches!(
        cotan::laplacian_from_edge_weights(3, &[[0, 1]], &[1.0, 2.0]),
        Err(DecError::LengthMismatch { .. })
    ));
    assert!(matches!(
        cotan::laplacian_from_edge_weights(2, &[[0, 5]], &[1.0]),
        Err(DecError::Complex(_))
    ));
    // a multi-edge sums, an isolated vertex keeps a zero diagonal
    let l = cotan::laplacian_from_edge_weights(3, &[[0, 1], [1, 0]], &[1.0, 2.0]).unwrap();
    let d = Matrix::Sparse(l).to_dense();
    assert_eq!(
        d,
        vec![vec![3.0, -3.0, 0.0], vec![-3.0, 3.0, 0.0], vec![0.0; 3]]
    );
}
