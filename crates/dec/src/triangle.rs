//! The elementary geometry of one Euclidean triangle given by its three side lengths: the
//! one place in the workspace where an area, an angle, a cotangent or a circumradius is
//! computed from lengths (the Hodge stars, the cotangent assembler, the intrinsic Delaunay
//! triangulation, the Levi-Civita connection and the Ricci flow of stokes-fields all call it).
//!
//! Conventions: `l[i]` is the length of the side opposite corner `i`, and every per-corner
//! result is indexed the same way (`angles(l)[i]` is the interior angle θᵢ at corner `i`).
//!
//! # The triangle-inequality rule
//! Lengths `l` form a triangle ([`is_triangle`]) iff they are finite and positive and satisfy
//! the *strict* triangle inequality, decided **exactly** for the given floating-point numbers:
//! with the sides sorted `a ≥ b ≥ c`, `c − (a − b) > 0` in floating point. The subtraction
//! `a − b` is exact whenever `a ≤ 2b` (Sterbenz's lemma), and when `a > 2b` the rounded
//! difference is still `≥ b ≥ c`, so the test has no tolerance and no false answer. On top of
//! that, [`is_degenerate`] is the one shape rule of the workspace for "too flat for its
//! cotangents to mean anything": area `≤ DEGENERATE_AREA_RATIO · l_max²`.
//!
//! # Accuracy
//! The formulas are W. Kahan's, "Miscalculating Area and Angles of a Needle-like Triangle"
//! (2014): with sorted sides each factor is a sum of non-negative terms or an exact
//! subtraction, so the area and the half-angle tangents are correct to a few ulps for every
//! valid input, slivers and needles included, and the angles to a few ulps more (one `atan`).
//! The cotangents use the law of cosines with the cancelling difference of squares written
//! as an exact difference times a sum, `b² + c² − a² = c² − (a − b)(a + b)`, which makes them
//! accurate to a few ulps of `max(1, |cot θ|)` (relative where `|cot θ| ≥ 1`, absolute near a
//! right angle, where a relative bound is impossible: the condition number of cot θ is
//! infinite at θ = π/2). The property tests in this module check these bounds against exact
//! rational arithmetic on random, sliver and needle triangles.

/// Area below this fraction of the squared longest side makes a triangle [degenerate](is_degenerate).
pub const DEGENERATE_AREA_RATIO: f64 = 1e-14;

/// The permutation that sorts `l` decreasingly: `l[p[0]] ≥ l[p[1]] ≥ l[p[2]]`.
#[inline(always)]
fn order(l: [f64; 3]) -> [usize; 3] {
    let mut p = [0, 1, 2];
    if l[p[0]] < l[p[1]] {
        p.swap(0, 1);
    }
    if l[p[1]] < l[p[2]] {
        p.swap(1, 2);
    }
    if l[p[0]] < l[p[1]] {
        p.swap(0, 1);
    }
    p
}

/// `true` iff `l` are the side lengths of a non-degenerate Euclidean triangle, by the exact
/// rule of the [module documentation](self): finite, positive, and `c − (a − b) > 0` with
/// `a ≥ b ≥ c`.
#[inline(always)]
pub fn is_triangle(l: [f64; 3]) -> bool {
    let p = order(l);
    let (a, b, c) = (l[p[0]], l[p[1]], l[p[2]]);
    // `a` finite and `c > 0` cover all three (NaN fails every comparison)
    a.is_finite() && c > 0.0 && c - (a - b) > 0.0
}

/// `true` when `area` is not finite or at most [`DEGENERATE_AREA_RATIO`] times `max_sq`, the
/// squared longest side: the triangle is too flat for cotangents (`∝ 1/area`) to be used.
#[inline(always)]
pub fn is_degenerate(area: f64, max_sq: f64) -> bool {
    let usable = area.is_finite() && area > DEGENERATE_AREA_RATIO * max_sq;
    !usable
}

/// The area from the side lengths by Heron's formula in Kahan's stable form: with
/// `a ≥ b ≥ c`, `¼ √((a + (b + c))(c − (a − b))(c + (a − b))(a + (b − c)))`. `None` unless
/// [`is_triangle`] holds and the area is finite and positive (no overflow or underflow).
#[inline(always)]
pub fn area(l: [f64; 3]) -> Option<f64> {
    if !is_triangle(l) {
        return None;
    }
    let p = order(l);
    let (a, b, c) = (l[p[0]], l[p[1]], l[p[2]]);
    let q = (a + (b + c)) * (c - (a - b)) * (c + (a - b)) * (a + (b - c));
    let area = 0.25 * q.sqrt();
    (area.is_finite() && area > 0.0).then_some(area)
}

/// The tangents of the half angles, `tᵢ = tan(θᵢ/2)`, by Kahan's formula: for the angle `C`
/// opposite `c` between sides `a ≥ b`, `tan(C/2) = √(((a − b) + c)·μ / ((a + (b + c))·((a − c) + b)))`
/// with `μ = c − (a − b)` if `b ≥ c`, else `μ = b − (a − c)` — the classical
/// `√((s − a)(s − b) / (s(s − c)))` arranged so that every subtraction is exact. `None` unless
/// [`is_triangle`] holds.
#[inline(always)]
pub fn half_angle_tangents(l: [f64; 3]) -> Option<[f64; 3]> {
    if !is_triangle(l) {
        return None;
    }
    let mut t = [0.0; 3];
    for (i, ti) in t.iter_mut().enumerate() {
        let c = l[i];
        let (x, y) = (l[(i + 1) % 3], l[(i + 2) % 3]);
        let (a, b) = if x >= y { (x, y) } else { (y, x) };
        let mu = if b >= c { c - (a - b) } else { b - (a - c) };
        *ti = (((a - b) + c) * mu / ((a + (b + c)) * ((a - c) + b))).sqrt();
    }
    Some(t)
}

/// The interior angles `θᵢ = 2 atan tᵢ` from the [half-angle tangents](half_angle_tangents)
/// (accurate for needles, unlike `acos` of the law of cosines). `None` unless
/// [`is_triangle`] holds.
#[inline(always)]
pub fn angles(l: [f64; 3]) -> Option<[f64; 3]> {
    half_angle_tangents(l).map(|t| t.map(|ti| 2.0 * ti.atan()))
}

/// The cotangents of the interior angles, `cot θᵢ = (l_j² + l_k² − lᵢ²) / (4A)` with the
/// [area](area) `A`, the numerator computed without cancellation from the sorted sides
/// (`b² + c² − a² = c² − (a − b)(a + b)`, `a² + c² − b² = c² + (a − b)(a + b)`,
/// `a² + b² − c² = a² + (b − c)(b + c)`). Negative at an obtuse corner. `None` when
/// [`area`] is `None`.
#[inline(always)]
pub fn cotangents(l: [f64; 3]) -> Option<[f64; 3]> {
    let area = area(l)?;
    Some(cotangents_with_area(l, area))
}

/// [`cotangents`] for a triangle whose [`area`] is already known (valid lengths assumed).
#[inline(always)]
pub(crate) fn cotangents_with_area(l: [f64; 3], area: f64) -> [f64; 3] {
    let p = order(l);
    let (a, b, c) = (l[p[0]], l[p[1]], l[p[2]]);
    let ab = (a - b) * (a + b);
    let inv = 0.25 / area;
    let mut cot = [0.0; 3];
    cot[p[0]] = (c * c - ab) * inv;
    cot[p[1]] = (c * c + ab) * inv;
    cot[p[2]] = (a * a + (b - c) * (b + c)) * inv;
    cot
}

/// [`angles`] and [`cotangents`] together (one validity test). `None` when [`area`] is `None`.
#[inline(always)]
pub fn angles_and_cotangents(l: [f64; 3]) -> Option<([f64; 3], [f64; 3])> {
    let area = area(l)?;
    let angles = angles(l)?;
    Some((angles, cotangents_with_area(l, area)))
}

/// The circumradius `R = abc / (4A)`. `None` when [`area`] is `None`.
#[inline(always)]
pub fn circumradius(l: [f64; 3]) -> Option<f64> {
    let area = area(l)?;
    Some(l[0] * l[1] * l[2] / (4.0 * area))
}

#[cfg(test)]
mod tests;
