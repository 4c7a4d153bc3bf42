//! The cup product of integer 1-cochains on triangulated 2-complexes (Alexander–Whitney) and
//! the cup form H¹ × H¹ → H² ≅ Z of a closed orientable surface.
//!
//! **Alexander–Whitney.** On an ordered 2-simplex [v₀, v₁, v₂] (v₀ < v₁ < v₂ in the complex's
//! vertex numbering), (α ⌣ β)([v₀, v₁, v₂]) = α([v₀, v₁]) · β([v₁, v₂]) — the front edge
//! times the back edge (Hatcher, *Algebraic Topology*, 2002, §3.2). On the complex's own
//! cells this reads, for the face f with vertices v₀ < v₁ < v₂,
//!
//! (α ⌣ β)(f) = ε_f · η₀₁ α(e₀₁) · η₁₂ β(e₁₂),
//!
//! with e₀₁, e₁₂ the edges {v₀, v₁}, {v₁, v₂}, ηᵢⱼ = +1 where the edge is stored oriented
//! vᵢ → vⱼ (∂e = vⱼ − vᵢ; stokes stores every simplicial edge low → high, so η = +1 there)
//! and ε_f = +1 where the face is stored with the orientation of [v₀, v₁, v₂], −1 otherwise
//! (read off ∂₂: the coefficient of e₀₁ in ∂f is ε_f·η₀₁). It satisfies the Leibniz rule
//! δ(α ⌣ β) = δα ⌣ β − α ⌣ δβ on 0- and 1-cochains, so the product of cocycles is a cocycle
//! and its class depends only on the classes: the cup product H¹ × H¹ → H², graded
//! commutative (α ⌣ β = −β ⌣ α in cohomology). It is the combinatorial side of the primal
//! wedge product of discrete 1-forms, which averages it over the vertex orderings.
//!
//! **The cup form.** On a closed, connected, orientable surface, H² ≅ Z by evaluation on the
//! fundamental class \[M\] = Σ_f o_f f (o_f = ±1 orienting the faces coherently, o = +1 on
//! face 0: the stored orientation of a [`SurfaceMesh`](stokes_complex::SurfaceMesh), which
//! is coherent when orientable). For loops γ₁, …, γ₂g that form a basis of H₁ and the dual
//! cocycles αᵢ (αᵢ(γⱼ) = δᵢⱼ), the matrix Cᵢⱼ = ⟨αᵢ ⌣ αⱼ, \[M\]⟩ is antisymmetric and
//! unimodular (Poincaré duality), and C = −X⁻¹ with X the intersection matrix of the loops
//! ([`intersection_matrix`](crate::intersection_matrix), Xᵢⱼ = γᵢ·γⱼ): on the flat torus
//! with a, b the x and y loops, a·b = +1 and ⟨dx ⌣ dy, \[M\]⟩ = +1, so X = C = J and
//! −X⁻¹ = J. C is the standard symplectic J only for a canonical (symplectic) basis;
//! tree-cotree loops need not be one.

use crate::TopologyError;
use crate::cycles::EdgePath;
use crate::integer_cohomology::cohomology_generators;
use stokes_complex::CellComplex;

/// The Alexander–Whitney data of one triangle: (front edge e₀₁, its sign ε_f·η₀₁) and
/// (back edge e₁₂, its sign η₁₂), so (α ⌣ β)(f) = s₀₁ α(e₀₁) · s₁₂ β(e₁₂).
type FrontBack = [(usize, i64); 2];

/// The front and back edges of every 2-cell (see the [module documentation](self)).
fn front_back<C: CellComplex + ?Sized>(c: &C) -> Result<Vec<FrontBack>, TopologyError> {
    let d1 = c.boundary(1)?;
    let d2 = c.boundary(2)?;
    let not_triangle = |face: usize, reason: String| TopologyError::NotATriangle { face, reason };
    (0..d2.ncols())
        .map(|f| {
            let edges: Vec<(usize, i8)> = d2.column(f).collect();
            if edges.len() != 3 {
                return Err(not_triangle(f, format!("it has {} edges", edges.len())));
            }
            // (edge, sign in ∂f, tail, head)
            let mut ends = Vec::with_capacity(3);
            for &(e, s) in &edges {
                let (mut tail, mut head) = (None, None);
                for (v, t) in d1.column(e) {
                    if t < 0 {
                        tail = Some(v)
                    } else {
                        head = Some(v)
                    }
                }
                let (Some(tail), Some(head)) = (tail, head) else {
                    return Err(not_triangle(f, format!("its edge {e} is a loop")));
                };
                ends.push((e, s as i64, tail, head));
            }
            let mut vs: Vec<usize> = ends.iter().flat_map(|x| [x.2, x.3]).collect();
            vs.sort_unstable();
            vs.dedup();
            if vs.len() != 3 {
                return Err(not_triangle(
                    f,
                    format!("its edges meet {} vertices", vs.len()),
                ));
            }
            let find = |a: usize, b: usize| {
                ends.iter()
                    .find(|x| (x.2 == a && x.3 == b) || (x.2 == b && x.3 == a))
                    .map(|x| (x.0, x.1, if x.2 == a { 1 } else { -1 }))
            };
            let (Some((e01, s01, _)), Some((e12, _, eta12))) =
                (find(vs[0], vs[1]), find(vs[1], vs[2]))
            else {
                return Err(not_triangle(f, "its edges do not close up".into()));
            };
            // the coefficient of e₀₁ in ∂f is ε_f·η₀₁, so ε_f·η₀₁ = s₀₁
            Ok([(e01, s01), (e12, eta12)])
        })
        .collect()
}

/// The cup product α ⌣ β of two integer 1-cochains (one value per edge) on a complex whose
/// 2-cells are triangles: the 2-cochain (one value per 2-cell) of Alexander–Whitney on the
/// vertex-ordered simplices, with the complex's orientation signs ([module documentation](self)).
///
/// # Errors
/// [`TopologyError::LengthMismatch`] unless α and β have one value per edge,
/// [`TopologyError::NotATriangle`] naming a 2-cell that is not a triangle,
/// [`TopologyError::Complex`] for a complex of dimension < 2,
/// [`TopologyError::ArithmeticOverflow`] if a product leaves `i64`.
///
/// ```
/// use stokes_complex::{CellComplex, SimplicialComplex};
/// // one triangle [0, 1, 2]: edges [0,1], [0,2], [1,2]
/// let t = SimplicialComplex::new(3, [[0u32, 1, 2]]).unwrap();
/// let (a, b) = ([1, 0, 0], [0, 0, 1]); // a = 1 on [0,1], b = 1 on [1,2]
/// assert_eq!(stokes_topology::cup_product(&t, &a, &b).unwrap(), vec![1]);
/// assert_eq!(stokes_topology::cup_product(&t, &b, &a).unwrap(), vec![0]);
/// ```
pub fn cup_product<C: CellComplex + ?Sized>(
    c: &C,
    alpha: &[i64],
    beta: &[i64],
) -> Result<Vec<i64>, TopologyError> {
    let ne = c.num_cells(1);
    for (v, what) in [
        (alpha, "values of α (one per edge)"),
        (beta, "values of β (one per edge)"),
    ] {
        if v.len() != ne {
            return Err(TopologyError::LengthMismatch {
                what,
                expected: ne,
                got: v.len(),
            });
        }
    }
    front_back(c)?
        .iter()
        .map(|&[(e01, s01), (e12, s12)]| {
            (s01 * alpha[e01]).checked_mul(s12 * beta[e12]).ok_or(
                TopologyError::ArithmeticOverflow {
                    what: "the cup product",
                },
            )
        })
        .collect()
}

/// The cup form of a closed orientable surface in the basis dual to the given loops.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct CupForm {
    /// αᵢ: integer 1-cocycles (one value per edge) with αᵢ(γⱼ) = δᵢⱼ.
    pub dual_cocycles: Vec<Vec<i64>>,
    /// Cᵢⱼ = ⟨αᵢ ⌣ αⱼ, \[M\]⟩: antisymmetric, determinant 1, equal to −X⁻¹.
    pub matrix: Vec<Vec<i64>>,
    /// The fundamental class \[M\]: o_f = ±1 per face (+1 on face 0).
    pub fundamental_class: Vec<i8>,
}

/// The cup form H¹ × H¹ → H² ≅ Z of a closed, connected, orientable triangulated surface in
/// the basis α₁, …, α₂g of H¹ dual to the loops γ₁, …, γ₂g (a basis of H₁, e.g.
/// [`homology_generators`](crate::homology_generators)): Cᵢⱼ = ⟨αᵢ ⌣ αⱼ, \[M\]⟩ ([module
/// documentation](self)). The dual cocycles come from the free generators zₖ of
/// [`cohomology_generators`] in degree 1: with Pₖⱼ = zₖ(γⱼ) (unimodular when the loops are a
/// basis), αᵢ = Σₖ (P⁻¹)ᵢₖ zₖ. O(g²·F) after the cohomology generators.
///
/// # Errors
/// [`TopologyError::NotClosedOrientable`] (with the reason: boundary, several components,
/// non-orientable, not of dimension 2), [`TopologyError::NotATriangle`],
/// [`TopologyError::EdgeOutOfRange`] or [`TopologyError::NotACycle`] naming a bad loop,
/// [`TopologyError::NotABasis`] if the loops are not a basis of H₁,
/// [`TopologyError::ArithmeticOverflow`].
///
/// ```
/// use stokes_complex::generators;
/// use stokes_topology::{cup_form, homology_generators};
/// let torus = generators::torus(2.0, 0.5, 12, 6).unwrap();
/// let loops = homology_generators(&torus).unwrap();
/// let c = cup_form(&torus, &loops).unwrap();
/// assert_eq!(c.matrix[0][0], 0);
/// assert_eq!(c.matrix[0][1], -c.matrix[1][0]);
/// assert_eq!(c.matrix[0][1].abs(), 1);
/// ```
pub fn cup_form<C: CellComplex + ?Sized>(
    c: &C,
    loops: &[EdgePath],
) -> Result<CupForm, TopologyError> {
    let fundamental_class = fundamental_class(c)?;
    let (ne, nv) = (c.num_cells(1), c.num_cells(0));
    // the loops as 1-cycles
    let d1 = c.boundary(1)?;
    let mut chains = Vec::with_capacity(loops.len());
    for l in loops {
        let chain = l.checked_chain(ne)?;
        let mut dc = vec![0i64; nv];
        for (e, &x) in chain.iter().enumerate().filter(|e| *e.1 != 0) {
            for (v, s) in d1.column(e) {
                dc[v] += x * s as i64;
            }
        }
        if let Some(vertex) = dc.iter().position(|&x| x != 0) {
            return Err(TopologyError::NotACycle {
                what: "loop",
                vertex,
            });
        }
        chains.push(chain);
    }
    // the dual basis from the free cohomology generators
    let basis = cohomology_generators(c)?;
    let z: Vec<&[(usize, i64)]> = basis.free(1).map(|g| g.cocycle.as_slice()).collect();
    if z.len() != loops.len() {
        return Err(TopologyError::NotABasis);
    }
    let over = || TopologyError::ArithmeticOverflow {
        what: "the dual cocycles",
    };
    let pairing: Vec<Vec<i128>> = z
        .iter()
        .map(|zk| {
            chains
                .iter()
                .map(|g| zk.iter().map(|&(e, x)| x as i128 * g[e] as i128).sum())
                .collect()
        })
        .collect();
    let inv = unimodular_inverse(pairing).ok_or(TopologyError::NotABasis)?;
    let mut dual = vec![vec![0i64; ne]; loops.len()];
    for (i, row) in inv.iter().enumerate() {
        for (k, &a) in row.iter().enumerate() {
            for &(e, x) in z[k] {
                let v = i64::try_from(a)
                    .ok()
                    .and_then(|a| a.checked_mul(x))
                    .ok_or_else(over)?;
                dual[i][e] = dual[i][e].checked_add(v).ok_or_else(over)?;
            }
        }
    }
    // Cᵢⱼ = Σ_f o_f · s₀₁ αᵢ(e₀₁) · s₁₂ αⱼ(e₁₂)
    let fb = front_back(c)?;
    let n = loops.len();
    let mut m = vec![vec![0i128; n]; n];
    let (mut front, mut back) = (vec![0i128; n], vec![0i128; n]);
    for (f, &[(e01, s01), (e12, s12)]) in fb.iter().enumerate() {
        let o = fundamental_class[f] as i128;
        for i in 0..n {
            front[i] = o * (s01 * dual[i][e01]) as i128;
            back[i] = (s12 * dual[i][e12]) as i128;
        }
        for i in (0..n).filter(|&i| front[i] != 0) {
            for j in (0..n).filter(|&j| back[j] != 0) {
                m[i][j] = m[i][j].checked_add(front[i] * back[j]).ok_or(
                    TopologyError::ArithmeticOverflow {
                        what: "the cup form",
                    },
                )?;
            }
        }
    }
    let matrix = m
        .into_iter()
        .map(|r| {
            r.into_iter()
                .map(i64::try_from)
                .collect::<Result<Vec<_>, _>>()
        })
        .collect::<Result<_, _>>()
        .map_err(|_| TopologyError::ArithmeticOverflow {
            what: "the cup form",
        })?;
    Ok(CupForm {
        dual_cocycles: dual,
        matrix,
        fundamental_class,
    })
}

/// The coherent orientation o_f (o₀ = +1) of a closed, connected, orientable 2-complex,
/// checked to be a cycle.
fn fundamental_class<C: CellComplex + ?Sized>(c: &C) -> Result<Vec<i8>, TopologyError> {
    let bad = |reason: String| Err(TopologyError::NotClosedOrientable { reason });
    if c.dim() != 2 || c.num_cells(2) == 0 {
        return bad(format!("it has dimension {}, not a surface", c.dim()));
    }
    let counts = c.coface_counts(1);
    if let Some(e) = counts.iter().position(|&n| n != 2) {
        return bad(format!("edge {e} lies in {} faces, not 2", counts[e]));
    }
    let comps = c.connected_components().count;
    if comps != 1 {
        return bad(format!("it has {comps} connected components"));
    }
    let o = c.orientation();
    if !o.is_orientable() {
        return bad("it is not orientable".into());
    }
    let flips: Vec<i8> = o.flips.iter().map(|&s| s * o.flips[0]).collect();
    // ∂₂\[M\] = 0
    let d2 = c.boundary(2)?;
    let mut dm = vec![0i64; c.num_cells(1)];
    for (f, &s) in flips.iter().enumerate() {
        for (e, t) in d2.column(f) {
            dm[e] += (s * t) as i64;
        }
    }
    if let Some(e) = dm.iter().position(|&x| x != 0) {
        return bad(format!(
            "the coherently oriented faces do not close up at edge {e}"
        ));
    }
    Ok(flips)
}

/// The inverse of a square integer matrix over Z, by unimodular row operations (Euclid on
/// each column of [A | I]); `None` if A is not unimodular (det ≠ ±1) or an entry overflows.
pub(crate) fn unimodular_inverse(mut a: Vec<Vec<i128>>) -> Option<Vec<Vec<i128>>> {
    let n = a.len();
    if a.iter().any(|r| r.len() != n) {
        return None;
    }
    for (i, row) in a.iter_mut().enumerate() {
        row.extend((0..n).map(|j| i128::from(i == j)));
    }
    let sub = |x: &mut Vec<i128>, q: i128, y: &[i128]| -> Option<()> {
        for (a, &b) in x.iter_mut().zip(y) {
            *a = a.checked_sub(q.checked_mul(b)?)?;
        }
        Some(())
    };
    for c in 0..n {
        // Euclid down column c until only row c is non-zero there
        loop {
            let p = (c..n)
                .filter(|&i| a[i][c] != 0)
                .min_by_key(|&i| a[i][c].unsigned_abs())?;
            a.swap(c, p);
            let mut done = true;
            for i in c + 1..n {
                if a[i][c] != 0 {
                    let q = a[i][c] / a[c][c];
                    let pivot = a[c].clone();
                    sub(&mut a[i], q, &pivot)?;
                    done &= a[i][c] == 0;
                }
            }
            if done {
                break;
            }
        }
        if a[c][c].abs() != 1 {
            return None;
        }
        if a[c][c] < 0 {
            a[c].iter_mut().for_each(|x| *x = -*x);
        }
        let pivot = a[c].clone();
        for i in (0..n).filter(|&i| i != c) {
            let q = a[i][c];
            if q != 0 {
                sub(&mut a[i], q, &pivot)?;
            }
        }
    }
    Some(a.into_iter().map(|r| r[n..].to_vec()).collect())
}

#[cfg(test)]
mod tests {
    use super::unimodular_inverse;

    #[test]
    fn inverses() {
        let a = vec![vec![2, 3], vec![1, 2]]; // det 1
        assert_eq!(unimodular_inverse(a), Some(vec![vec![2, -3], vec![-1, 2]]));
        let j = vec![vec![0, 1], vec![-1, 0]];
        assert_eq!(unimodular_inverse(j), Some(vec![vec![0, -1], vec![1, 0]]));
        assert_eq!(unimodular_inverse(vec![vec![2, 0], vec![0, 1]]), None);
        assert_eq!(unimodular_inverse(vec![vec![1, 2], vec![2, 4]]), None);
        assert_eq!(unimodular_inverse(Vec::new()), Some(Vec::new()));
    }
}
