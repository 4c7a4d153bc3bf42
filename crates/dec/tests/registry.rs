//! The operator registry: every listed name resolves to the typed API's matrix, user
//! operators are cached and listed, bad names are typed errors.

use std::sync::Arc;
use stokes_complex::generators;
use stokes_dec::{
    BUILTINS, Calculus, D0, D1, D2, DecError, Dim2, Form, Geometry, OPERATOR_NAMES, Operator,
    OperatorBuilder, Primal,
};

fn same(a: &stokes_dec::Matrix, b: &stokes_dec::Matrix) -> bool {
    a.nrows() == b.nrows() && a.ncols() == b.ncols() && {
        let (x, y) = (a.to_dense(), b.to_dense());
        x.iter()
            .flatten()
            .zip(y.iter().flatten())
            .all(|(u, v)| (u - v).abs() <= 1e-12 * (1.0 + u.abs()))
    }
}

#[test]
fn the_names_are_the_table_and_each_resolves_to_the_typed_operator() {
    assert_eq!(OPERATOR_NAMES.len(), BUILTINS.len());
    for (b, (name, what)) in BUILTINS.iter().zip(OPERATOR_NAMES) {
        assert_eq!((b.name, b.description), (*name, *what));
    }
    let calc = Calculus::<_, Dim2>::new(generators::icosphere(2).unwrap()).unwrap();
    let Ok(d0) = calc.d::<D0>();
    let Ok(d1) = calc.d::<D1>();
    let Ok(dual_d0) = calc.dual_d::<D0>();
    let pairs: Vec<(&str, stokes_dec::Matrix)> = vec![
        ("d0", d0.matrix().clone()),
        ("d1", d1.matrix().clone()),
        ("gradient", d0.matrix().clone()),
        ("dual-d0", dual_d0.matrix().clone()),
        ("star1", calc.star::<D1>().unwrap().matrix().clone()),
        ("star2-inv", calc.star_inv::<D2>().unwrap().matrix().clone()),
        (
            "codiff1",
            calc.codifferential::<D1>().unwrap().matrix().clone(),
        ),
        (
            "hodge-laplacian0",
            calc.laplace_de_rham::<D0>().unwrap().matrix().clone(),
        ),
        ("mass", calc.star::<D0>().unwrap().matrix().clone()),
    ];
    for (name, m) in pairs {
        let named = calc.operator_by_name(name).unwrap();
        assert!(same(&named.matrix, &m), "{name}");
    }
    // d on a surface: d₀ ∘ d₁ = 0 exactly, and the typed result needs no unwrap
    let f = calc
        .form::<D0, Primal>((0..calc.num_cells(0)).map(|i| (i * i) as f64).collect())
        .unwrap();
    assert_eq!((&d1 * &(&d0 * &f)).max_abs(), 0.0);
    // degree ranges, and the messages that name them
    for (name, needs) in [
        ("d2", "d_k needs k < 2"),
        ("dual-d2", "dual d_j needs j < 2"),
        ("star3", "⋆_k needs k ≤ 2"),
        ("codiff0", "δ_k needs 1 ≤ k ≤ 2"),
        ("hodge-laplacian3", "Δ_k needs k ≤ 2"),
        ("nonsense", "unknown operator name"),
    ] {
        match calc.operator_by_name(name) {
            Err(DecError::Unsupported {
                operator, reason, ..
            }) => {
                assert_eq!(operator, name);
                assert!(reason.contains(needs), "{name}: {reason}");
            }
            other => panic!("{name}: {other:?}"),
        }
    }
}

/// δ₁ d₀ as a user operator, counting its builds.
struct Count;
static BUILDS: std::sync::atomic::AtomicUsize = std::sync::atomic::AtomicUsize::new(0);
impl<G: Geometry> OperatorBuilder<G, Dim2> for Count {
    const NAME: &'static str = "codiff-d0";
    const DESCRIPTION: &'static str = "δ₁d₀ = Δ₀";
    type Input = Form<D0, Primal>;
    type Output = Form<D0, Primal>;
    fn build(c: &Calculus<G, Dim2>) -> Result<Operator<Self::Input, Self::Output>, DecError> {
        BUILDS.fetch_add(1, std::sync::atomic::Ordering::SeqCst);
        let Ok(d0) = c.d::<D0>();
        c.codifferential::<D1>()?.compose(&d0)
    }
}

struct Taken;
impl<G: Geometry> OperatorBuilder<G, Dim2> for Taken {
    const NAME: &'static str = "star1";
    const DESCRIPTION: &'static str = "a second ⋆₁";
    type Input = Form<D1, Primal>;
    type Output = Form<D1, Primal>;
    fn build(c: &Calculus<G, Dim2>) -> Result<Operator<Self::Input, Self::Output>, DecError> {
        Ok(c.identity())
    }
}

#[test]
fn a_registered_operator_is_built_once_listed_and_typed() {
    let sphere = generators::icosphere(1).unwrap();
    let calc = Calculus::<_, Dim2>::new(&sphere).unwrap();
    calc.register_operator::<Count>().unwrap();
    let a = calc.operator_by_name("codiff-d0").unwrap();
    let b = calc.operator_by_name("codiff-d0").unwrap();
    assert!(Arc::ptr_eq(&a.matrix, &b.matrix), "cached");
    assert_eq!(BUILDS.load(std::sync::atomic::Ordering::SeqCst), 1);
    // Δ₀ = δ₁d₀: the same matrix as the built-in hodge-laplacian0
    assert!(same(
        &a.matrix,
        &calc.operator_by_name("hodge-laplacian0").unwrap().matrix
    ));
    let names = calc.operator_names();
    assert_eq!(names.len(), OPERATOR_NAMES.len() + 1);
    assert_eq!(names.last().unwrap().0, "codiff-d0");
    // typed access checks the spaces
    let typed = calc.named_operator::<Form<D0, Primal>, Form<D0, Primal>>("codiff-d0");
    assert!(typed.is_ok());
    let wrong = calc.named_operator::<Form<D1, Primal>, Form<D0, Primal>>("codiff-d0");
    assert!(
        matches!(wrong, Err(DecError::Unsupported { .. })),
        "{wrong:?}"
    );
    // names are unique
    assert!(matches!(
        calc.register_operator::<Count>(),
        Err(DecError::OperatorName { .. })
    ));
    assert!(matches!(
        calc.register_operator::<Taken>(),
        Err(DecError::OperatorName { .. })
    ));
    // another calculus has its own registry
    let other = Calculus::<_, Dim2>::new(&sphere).unwrap();
    assert!(other.operator_by_name("codiff-d0").is_err());
    drop(calc);
    // the calculus borrowed `sphere` only: it can move now
    let moved = sphere;
    assert!(moved.num_vertices() > 0);
}
