//! The figures docs/helmholtz-hodge.md states, from the example itself
//! (examples/helmholtz_hodge_editing.rs): orthogonality and reconstruction of the
//! Helmholtz–Hodge parts of a vector field on a torus, their convergence to the exact parts,
//! the periods of the harmonic part, and the edit that prescribes them.

#[path = "../examples/helmholtz_hodge_editing.rs"]
#[allow(dead_code)]
mod example;

use example::{AB, EDITED, compute, exact_period};

#[test]
fn the_parts_are_orthogonal_and_rebuild_the_field() {
    let f = compute(60, 24).unwrap().figures;
    assert_eq!(f.counts, [1440, 4320, 2880]);
    // ⋆₁-orthogonal and complete, to rounding
    for x in f.star_inner {
        assert!(x.abs() < 1e-14, "{:?}", f.star_inner);
    }
    assert!(f.pythagoras < 1e-13, "{}", f.pythagoras);
    assert!(f.reconstruction < 1e-14, "{}", f.reconstruction);
    // in the L² product of the Whitney fields: dη ⟂ h exactly (d₀ᵀM₁ = d₀ᵀ⋆₁), the others up
    // to the discretisation
    assert!(
        f.whitney_cosines[1].abs() < 1e-13,
        "{:?}",
        f.whitney_cosines
    );
    assert!(f.whitney_cosines[0].abs() < 1e-3 && f.whitney_cosines[2].abs() < 1e-3);
    assert!(
        f.whitney_cosines[0].abs() > 1e-6,
        "the L² angle is not the ⋆₁ one"
    );
}

#[test]
fn the_parts_converge_to_the_exact_ones_at_second_order() {
    let coarse = compute(60, 24).unwrap().figures;
    let fine = compute(120, 48).unwrap().figures;
    for k in 0..3 {
        assert!(coarse.part_errors[k] < 1e-2, "{:?}", coarse.part_errors);
        let rate = (coarse.part_errors[k] / fine.part_errors[k]).log2();
        assert!((1.7..2.3).contains(&rate), "part {k}: rate {rate}");
    }
    // the copotential is minus the stream function (δΩ = n × ∇g for ⋆₂Ω = −g + const)
    assert!(
        coarse.copotential_error < 2e-2 && fine.copotential_error < 0.5 * coarse.copotential_error
    );
    // the periods of h approach 2π(a m_u + b m_v r/√(R² − r²))
    for f in [&coarse, &fine] {
        for i in 0..2 {
            let [got, want] = f.periods_h[i];
            assert!(
                (got - want).abs() < 0.015 * want.abs(),
                "loop {i}: {got} vs {want}"
            );
        }
    }
    let err = |f: &example::Figures, i: usize| (f.periods_h[i][0] - f.periods_h[i][1]).abs();
    assert!(err(&fine, 1) < 0.3 * err(&coarse, 1));
}

#[test]
fn prescribing_the_harmonic_part_edits_only_the_periods() {
    let f = compute(60, 24).unwrap().figures;
    // the generator loops wind once around the z axis and once around the tube
    let mut w = f.windings.map(|m| m.map(i64::abs));
    w.sort();
    assert_eq!(w, [[0, 1], [1, 0]]);
    for i in 0..2 {
        let [got, want] = f.periods_edited[i];
        assert_eq!(want, exact_period(EDITED, f.windings[i]));
        assert!(
            (got - want).abs() < 1e-10 * want.abs(),
            "loop {i}: {got} vs {want}"
        );
        // ω changes by exactly h′ − h on every loop (dη and δΩ are kept)
        let change = f.periods_omega[i][1] - f.periods_omega[i][0];
        assert!((change - (got - f.periods_h[i][0])).abs() < 1e-10);
        assert_eq!(f.periods_h[i][1], exact_period(AB, f.windings[i]));
    }
    // decomposing the edited field gives back dη, δΩ and the prescribed h′
    for x in f.redecomposition {
        assert!(x < 1e-12, "{:?}", f.redecomposition);
    }
    // the edited vector field is X′ = ∇f + n×∇g + a′∇φ + b′n×∇φ up to the discretisation
    assert!(
        f.field_errors[0] < 4e-2 && f.field_errors[1] < 4e-2,
        "{:?}",
        f.field_errors
    );
}
