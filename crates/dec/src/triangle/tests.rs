//! The triangle module against exact rational arithmetic: every quantity whose square is a
//! rational function of the lengths (area², tan²(θ/2), cot²θ, R²) is computed exactly from
//! the floating-point inputs with big integers, rounded once to f64 and square-rooted there,
//! so the reference carries a few ulps of error and none of the cancellation the formulas
//! under test have to avoid.

use super::*;
use num_bigint::BigInt;
use num_traits::{Signed, ToPrimitive, Zero};
use proptest::prelude::*;
use std::cmp::Ordering;

/// An exact rational `num / den`, `den > 0`.
#[derive(Clone, Debug)]
struct Q {
    num: BigInt,
    den: BigInt,
}

impl Q {
    fn from_f64(x: f64) -> Q {
        assert!(x.is_finite());
        let bits = x.to_bits();
        let sign = if bits >> 63 == 1 { -1 } else { 1 };
        let exp = ((bits >> 52) & 0x7ff) as i32;
        let frac = bits & ((1u64 << 52) - 1);
        let (m, e) = if exp == 0 {
            (frac, -1074)
        } else {
            (frac | (1u64 << 52), exp - 1075)
        };
        let m = BigInt::from(m) * sign;
        if e >= 0 {
            Q {
                num: m << e as usize,
                den: BigInt::from(1),
            }
        } else {
            Q {
                num: m,
                den: BigInt::from(1) << (-e) as usize,
            }
        }
    }
    fn add(&self, o: &Q) -> Q {
        Q {
            num: &self.num * &o.den + &o.num * &self.den,
            den: &self.den * &o.den,
        }
    }
    fn sub(&self, o: &Q) -> Q {
        Q {
            num: &self.num * &o.den - &o.num * &self.den,
            den: &self.den * &o.den,
        }
    }
    fn mul(&self, o: &Q) -> Q {
        Q {
            num: &self.num * &o.num,
            den: &self.den * &o.den,
        }
    }
    fn div(&self, o: &Q) -> Q {
        assert!(!o.num.is_zero());
        let s = if o.num.is_negative() { -1 } else { 1 };
        Q {
            num: &self.num * &o.den * s,
            den: o.num.abs() * &self.den,
        }
    }
    fn sign(&self) -> Ordering {
        self.num.cmp(&BigInt::zero())
    }
    /// The nearest f64 up to an ulp: the quotient scaled to about 100 significant bits.
    fn to_f64(&self) -> f64 {
        if self.num.is_zero() {
            return 0.0;
        }
        let shift = 100 + self.den.bits() as i64 - self.num.bits() as i64;
        let q = if shift >= 0 {
            (&self.num << shift as usize) / &self.den
        } else {
            &self.num / (&self.den << (-shift) as usize)
        };
        q.to_f64().expect("finite") * 2f64.powi(-shift as i32)
    }
}

/// Exact references for one triangle: `None` when the lengths violate the strict triangle
/// inequality exactly.
struct Reference {
    area: f64,
    tan_half: [f64; 3],
    angle: [f64; 3],
    cot: [f64; 3],
    circumradius: f64,
}

fn reference(l: [f64; 3]) -> Option<Reference> {
    let q = l.map(Q::from_f64);
    let (a, b, c) = (&q[0], &q[1], &q[2]);
    // 16 A² = (a + b + c)(−a + b + c)(a − b + c)(a + b − c)
    let f = [b.add(c).sub(a), a.add(c).sub(b), a.add(b).sub(c)];
    if f.iter().any(|x| x.sign() != Ordering::Greater) {
        return None;
    }
    let per = a.add(b).add(c);
    let a16 = per.mul(&f[0]).mul(&f[1]).mul(&f[2]);
    let area = (a16.to_f64() / 16.0).sqrt();
    let mut tan_half = [0.0; 3];
    let mut cot = [0.0; 3];
    for i in 0..3 {
        let (j, k) = ((i + 1) % 3, (i + 2) % 3);
        // tan²(θᵢ/2) = (lᵢ − l_j + l_k)(lᵢ + l_j − l_k) / ((lᵢ + l_j + l_k)(−lᵢ + l_j + l_k))
        let t2 = f[j].mul(&f[k]).div(&per.mul(&f[i]));
        tan_half[i] = t2.to_f64().sqrt();
        // cot² θᵢ = (l_j² + l_k² − lᵢ²)² / (16 A²)
        let n = q[j].mul(&q[j]).add(&q[k].mul(&q[k])).sub(&q[i].mul(&q[i]));
        let magnitude = n.mul(&n).div(&a16).to_f64().sqrt();
        cot[i] = match n.sign() {
            Ordering::Less => -magnitude,
            _ => magnitude,
        };
    }
    // R² = a²b²c² / (16 A²)
    let abc = a.mul(b).mul(c);
    let circumradius = abc.mul(&abc).div(&a16).to_f64().sqrt();
    Some(Reference {
        area,
        tan_half,
        angle: tan_half.map(|t| 2.0 * t.atan()),
        cot,
        circumradius,
    })
}

const TOL: f64 = 1e-12;

fn close(x: f64, r: f64, scale: f64) -> bool {
    (x - r).abs() <= TOL * scale
}

/// Checks every function of the module on `l` against the exact reference.
fn check(l: [f64; 3]) -> Result<(), TestCaseError> {
    let r = reference(l);
    prop_assert_eq!(is_triangle(l), r.is_some(), "is_triangle({:?})", l);
    let Some(r) = r else {
        prop_assert!(area(l).is_none() && angles(l).is_none() && cotangents(l).is_none());
        return Ok(());
    };
    let got = area(l).expect("area");
    prop_assert!(
        close(got, r.area, r.area),
        "area {got} vs {} for {l:?}",
        r.area
    );
    let t = half_angle_tangents(l).expect("tangents");
    let th = angles(l).expect("angles");
    let cot = cotangents(l).expect("cotangents");
    for i in 0..3 {
        prop_assert!(close(t[i], r.tan_half[i], r.tan_half[i]), "tan {i} {l:?}");
        prop_assert!(close(th[i], r.angle[i], r.angle[i]), "angle {i} {l:?}");
        // relative where |cot| ≥ 1, absolute near a right angle (cot has an infinite
        // condition number there)
        prop_assert!(
            close(cot[i], r.cot[i], r.cot[i].abs().max(1.0)),
            "cot {i}: {} vs {} for {l:?}",
            cot[i],
            r.cot[i]
        );
    }
    prop_assert!((th.iter().sum::<f64>() - std::f64::consts::PI).abs() < 1e-14);
    let rc = circumradius(l).expect("circumradius");
    prop_assert!(close(rc, r.circumradius, r.circumradius), "R {l:?}");
    Ok(())
}

/// A length scale in [1e-6, 1e6].
fn scale() -> impl Strategy<Value = f64> {
    (-6.0f64..6.0).prop_map(|e| 10f64.powf(e))
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(2000))]

    #[test]
    fn random_triangles(s in scale(), x in 0.0f64..1.0, y in 0.0f64..1.0, z in 0.0f64..1.0) {
        // about half of these violate the triangle inequality
        check([s * x, s * y, s * z])?;
    }

    /// Flat triangles: c = (a + b)(1 − ε), all three angles near 0, 0, π.
    #[test]
    fn slivers(s in scale(), a in 0.01f64..1.0, e in -15.0f64..-2.0, swap in 0usize..3) {
        let b = 1.0 - a;
        let c = (a + b) * (1.0 - 10f64.powf(e));
        let mut l = [s * a, s * b, s * c];
        l.rotate_left(swap);
        check(l)?;
    }

    /// Needles: a ≈ b ≫ c, one tiny angle and two near π/2 (on either side).
    #[test]
    fn needles(s in scale(), k in 2.0f64..12.0, u in 0.0f64..1.0, swap in 0usize..3) {
        let c = 10f64.powf(-k);
        let a = 1.0;
        let b = a - u * c;
        let mut l = [s * a, s * b, s * c];
        l.rotate_left(swap);
        check(l)?;
    }

    /// Lengths at and just past the triangle inequality, decided exactly.
    #[test]
    fn tight_inequalities(a in 0.1f64..1.0, b in 0.1f64..1.0, ulps in -3i64..4) {
        let c = f64::from_bits(((a + b).to_bits() as i64 + ulps) as u64);
        check([a, b, c])?;
    }
}

#[test]
fn known_triangles() {
    let l = [3.0, 4.0, 5.0];
    assert_eq!(area(l), Some(6.0));
    let th = angles(l).unwrap();
    assert!((th[2] - std::f64::consts::FRAC_PI_2).abs() < 1e-15);
    assert!((th[0] - 0.6f64.asin()).abs() < 1e-15);
    let cot = cotangents(l).unwrap();
    assert!(cot[2].abs() < 1e-15 && (cot[0] - 4.0 / 3.0).abs() < 1e-15);
    assert!((circumradius(l).unwrap() - 2.5).abs() < 1e-15);
    let eq = angles([2.0; 3]).unwrap();
    assert!(
        eq.iter()
            .all(|t| (t - std::f64::consts::FRAC_PI_3).abs() < 1e-15)
    );
    for bad in [
        [1.0, 2.0, 3.0],
        [1.0, 1.0, 0.0],
        [1.0, 1.0, -0.5],
        [1.0, 1.0, f64::NAN],
        [f64::INFINITY, 1.0, 1.0],
    ] {
        assert!(!is_triangle(bad) && area(bad).is_none(), "{bad:?}");
    }
    assert!(is_degenerate(1e-15, 1.0) && is_degenerate(f64::NAN, 1.0));
    assert!(!is_degenerate(1e-13, 1.0));
}
