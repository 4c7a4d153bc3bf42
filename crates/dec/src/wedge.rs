//! The discrete primal wedge product (Hirani 2003, §7; the antisymmetrised cup product), its
//! fast kernels, its sparse operators, and the wedge-star ∫ α ∧ ⋆β (Gu 2024, (10)–(11)).
//!
//! For a primal k-form α and a primal l-form β on a simplicial complex, on the
//! (k+l)-simplex σ = [v₀, …, v_{k+l}] (in its stored orientation),
//!
//! (α∧β)(σ) = 1/(k+l+1)! Σ_{τ ∈ S_{k+l+1}} sign(τ) α([v_τ(0), …, v_τ(k)]) β([v_τ(k), …, v_τ(k+l)])
//!
//! where a form on a permuted simplex is ± its value on the stored cell. It is bilinear,
//! graded antisymmetric (α∧β = (−1)ᵏˡ β∧α), satisfies the Leibniz rule
//! d(α∧β) = dα∧β + (−1)ᵏ α∧dβ exactly, and is associative on closed forms but not in
//! general (Hirani 2003, ch. 7; the tests check all four on random complexes,
//! the last with an explicit counterexample).
//!
//! Special cases, computed by fast kernels that the tests check against the general formula:
//! - 0 ∧ k: (f∧β)(σ) = (mean of f over the k+1 vertices of σ) · β(σ); for k = 1 this is
//!   diag(M01 f) β with M01 = ½|d₀| (Foare, Lachaud, Talbot 2016), and that is the convention used
//!   on cubical complexes and digital surfaces too (the mean over the 2ᵏ corners for k ≥ 2);
//! - 1 ∧ 1 on a triangle [v₀, v₁, v₂] with eᵢ = [vᵢ, vᵢ₊₁] (cyclically):
//!   (α∧β)(σ) = ⅙ Σᵢ |α(eᵢ) α(eᵢ₊₁); β(eᵢ) β(eᵢ₊₁)|, Gu's (2024) formula (10). This *is*
//!   Hirani's formula (expand the six permutations). Note that Gu's own derivation ends
//!   with the columns in the order (k, j, i), which is the negative: the determinant of (10)
//!   with the columns (i, j, k) is the right sign.
//!
//! ```
//! use stokes_complex::generators;
//! use stokes_dec::{Calculus, Dim2, D0, Primal};
//! let grid = generators::grid(3, 3, 1.0, 1.0).unwrap();
//! let calc = Calculus::<_, Dim2>::new(&grid).unwrap();
//! let x = calc.form::<D0, Primal>(grid.positions().iter().map(|p| p[0]).collect()).unwrap();
//! let y = calc.form::<D0, Primal>(grid.positions().iter().map(|p| p[1]).collect()).unwrap();
//! let d0 = calc.d::<D0>().unwrap();
//! // dx ∧ dy integrates to the area of every (counter-clockwise) triangle: 1/18
//! let area = calc.wedge11(&(&d0 * &x), &(&d0 * &y)).unwrap();
//! assert!(area.values().iter().all(|a| (a - 1.0 / 18.0).abs() < 1e-15));
//! ```

use crate::DecError;
use crate::calculus::Calculus;
use crate::degree::{D0, D1, D2, D3, Degree, Dimension, InDim, Primal};
use crate::form::Form;
use crate::geometry::Geometry;
use crate::matrix::Matrix;
use crate::operator::Operator;
use std::collections::HashMap;
use stokes_complex::CellShape;

/// The degree of a wedge product: `A: WedgeDegree<B>` exists exactly when k + l ≤ 3, with
/// `Output` the degree k + l. Together with `Output: InDim<N>` it makes a wedge whose degree
/// exceeds the dimension a compile error:
///
/// ```compile_fail,E0277
/// use stokes_dec::{Calculus, Dim2, D1, D2, Primal};
/// let calc = Calculus::<_, Dim2>::new(stokes_complex::generators::icosphere(1).unwrap()).unwrap();
/// let a = calc.zero_form::<D1, Primal>();
/// let b = calc.zero_form::<D2, Primal>();
/// let _ = calc.wedge(&a, &b); // a 3-form on a surface
/// ```
///
/// ```
/// use stokes_dec::{Calculus, Dim2, D0, D2, Primal};
/// let calc = Calculus::<_, Dim2>::new(stokes_complex::generators::icosphere(1).unwrap()).unwrap();
/// let f = calc.zero_form::<D0, Primal>();
/// let b = calc.zero_form::<D2, Primal>();
/// let _fb = calc.wedge(&f, &b).unwrap(); // a 2-form
/// ```
pub trait WedgeDegree<B: Degree>: Degree {
    /// The degree k + l.
    type Output: Degree;
}

macro_rules! wedge_degree {
    ($($a:ty, $b:ty => $c:ty);* $(;)?) => { $(impl WedgeDegree<$b> for $a { type Output = $c; })* };
}
wedge_degree!(
    D0, D0 => D0; D0, D1 => D1; D0, D2 => D2; D0, D3 => D3;
    D1, D0 => D1; D1, D1 => D2; D1, D2 => D3;
    D2, D0 => D2; D2, D1 => D3;
    D3, D0 => D3;
);

/// All permutations of 0..n with their signs (n ≤ 4).
fn permutations(n: usize) -> Vec<(Vec<usize>, f64)> {
    fn rec(cur: &mut Vec<usize>, used: &mut [bool], out: &mut Vec<Vec<usize>>) {
        if cur.len() == used.len() {
            out.push(cur.clone());
            return;
        }
        for i in 0..used.len() {
            if !used[i] {
                used[i] = true;
                cur.push(i);
                rec(cur, used, out);
                cur.pop();
                used[i] = false;
            }
        }
    }
    let mut out = Vec::new();
    rec(&mut Vec::new(), &mut vec![false; n], &mut out);
    out.into_iter()
        .map(|p| {
            let inv = (0..n)
                .flat_map(|i| (i + 1..n).map(move |j| (i, j)))
                .filter(|&(i, j)| p[i] > p[j])
                .count();
            (p, if inv % 2 == 0 { 1.0 } else { -1.0 })
        })
        .collect()
}

/// Sorted, padded vertex key of a simplex and the parity of the sorting permutation.
fn sorted_key(v: &[u32]) -> ([u32; 4], f64) {
    let mut key = [u32::MAX; 4];
    key[..v.len()].copy_from_slice(v);
    let mut parity = 1.0;
    for i in 1..v.len() {
        let mut j = i;
        while j > 0 && key[j - 1] > key[j] {
            key.swap(j - 1, j);
            parity = -parity;
            j -= 1;
        }
    }
    (key, parity)
}

fn unsupported(op: &str, dual: &str, reason: impl Into<String>) -> DecError {
    DecError::Unsupported {
        operator: op.into(),
        dual: dual.into(),
        reason: reason.into(),
    }
}

impl<G: Geometry, N: Dimension> Calculus<G, N> {
    fn wrong() -> DecError {
        DecError::WrongComplex { what: "a form" }
    }

    /// The general wedge product of a primal k-form and a primal l-form, evaluated literally
    /// from Hirani's definition (see the [module](self) docs): a sum over all (k+l+1)!
    /// permutations of every (k+l)-simplex's vertices, each front k-face and back l-face
    /// found through a hash map from sorted vertex tuples to (index, orientation). Slow and
    /// obviously correct: the oracle for the fast kernels used by [`wedge`](Self::wedge).
    ///
    /// # Errors
    /// [`DecError::WrongComplex`] for forms of another calculus; [`DecError::Unsupported`]
    /// on complexes whose cells are not simplices.
    pub fn wedge_reference<A, B>(
        &self,
        a: &Form<A, Primal>,
        b: &Form<B, Primal>,
    ) -> Result<Form<<A as WedgeDegree<B>>::Output, Primal>, DecError>
    where
        A: WedgeDegree<B> + InDim<N>,
        B: InDim<N>,
        <A as WedgeDegree<B>>::Output: InDim<N>,
    {
        let (k, l) = (A::K, B::K);
        let m = k + l;
        let mut out = self.zero_form::<<A as WedgeDegree<B>>::Output, Primal>();
        if a.owner() != out.owner() || b.owner() != out.owner() {
            return Err(Self::wrong());
        }
        let g = self.geometry();
        if g.cell_shape() != CellShape::Simplex {
            return Err(unsupported(
                "wedge",
                self.dual_name(),
                "the simplicial wedge needs a simplicial complex (use wedge01 on cubical complexes)",
            ));
        }
        let lookup = |d: usize| -> HashMap<[u32; 4], (usize, f64)> {
            if d == 0 {
                return HashMap::new();
            }
            (0..g.num_cells(d))
                .map(|i| {
                    let (key, p) = sorted_key(&g.cell_vertices(d, i));
                    (key, (i, p))
                })
                .collect()
        };
        let (la, lb) = (lookup(k), if l == k { HashMap::new() } else { lookup(l) });
        let lb = if l == k { &la } else { &lb };
        let value = |map: &HashMap<[u32; 4], (usize, f64)>,
                     vals: &[f64],
                     verts: &[u32]|
         -> Result<f64, DecError> {
            if verts.len() == 1 {
                return Ok(vals[verts[0] as usize]);
            }
            let (key, p) = sorted_key(verts);
            let &(i, q) = map.get(&key).ok_or_else(|| {
                unsupported(
                    "wedge",
                    self.dual_name(),
                    format!("the face {verts:?} of a {m}-simplex is not a cell of the complex"),
                )
            })?;
            Ok(p * q * vals[i])
        };
        let perms = permutations(m + 1);
        let fact: f64 = (1..=m + 1).map(|i| i as f64).product();
        for (s, o) in out.values_mut().iter_mut().enumerate() {
            let verts = g.cell_vertices(m, s);
            if verts.len() != m + 1 {
                return Err(unsupported(
                    "wedge",
                    self.dual_name(),
                    format!("{m}-cell {s} has {} vertices", verts.len()),
                ));
            }
            let mut sum = 0.0;
            let mut buf = [0u32; 4];
            for (p, sign) in &perms {
                for (i, &pi) in p.iter().enumerate() {
                    buf[i] = verts[pi];
                }
                let x = value(&la, a.values(), &buf[..=k])?;
                let y = value(lb, b.values(), &buf[k..=m])?;
                sum += sign * x * y;
            }
            *o = sum / fact;
        }
        Ok(out)
    }

    /// The mean of a 0-form over the vertices of every k-cell, times a k-form: the 0 ∧ k
    /// wedge. Edges through ∂₁ (any complex); higher cells through their vertex lists
    /// (simplices: Hirani's formula; cubes: Foare, Lachaud, Talbot's convention).
    fn wedge0k(&self, k: usize, f: &[f64], b: &[f64], out: &mut [f64]) -> Result<(), DecError> {
        let g = self.geometry();
        match k {
            0 => {
                for ((o, x), y) in out.iter_mut().zip(f).zip(b) {
                    *o = x * y;
                }
            }
            1 => {
                let d1 = g.boundary(1)?;
                let (cp, ri) = (d1.col_ptr(), d1.row_indices());
                for (e, o) in out.iter_mut().enumerate() {
                    let (lo, hi) = (cp[e], cp[e + 1]);
                    let s: f64 = ri[lo..hi].iter().map(|&v| f[v as usize]).sum();
                    *o = if hi > lo {
                        s / (hi - lo) as f64 * b[e]
                    } else {
                        0.0
                    };
                }
            }
            _ => {
                if g.cell_shape() == CellShape::Polygon {
                    return Err(unsupported(
                        "wedge",
                        self.dual_name(),
                        "0 ∧ k for k ≥ 2 needs simplices or cubes, not general polygons",
                    ));
                }
                for (c, o) in out.iter_mut().enumerate() {
                    let vs = g.cell_vertices(k, c);
                    let s: f64 = vs.iter().map(|&v| f[v as usize]).sum();
                    *o = s / vs.len().max(1) as f64 * b[c];
                }
            }
        }
        Ok(())
    }

    /// The wedge product α ∧ β of a primal k-form and a primal l-form (k + l ≤ n), with the
    /// output degree in the type. Hirani's discrete wedge (see the [module](self) docs),
    /// computed by fast kernels: 0 ∧ l and k ∧ 0 as a vertex mean times the form (on every
    /// complex type: Foare, Lachaud, Talbot 2016's diag(M01 f) β on grids), 1 ∧ 1 by formula (10)
    /// on triangles, everything else by [`wedge_reference`](Self::wedge_reference).
    ///
    /// # Errors
    /// [`DecError::WrongComplex`]; [`DecError::Unsupported`] for k, l ≥ 1 on non-simplicial
    /// complexes; [`DecError::NotATriangle`].
    pub fn wedge<A, B>(
        &self,
        a: &Form<A, Primal>,
        b: &Form<B, Primal>,
    ) -> Result<Form<<A as WedgeDegree<B>>::Output, Primal>, DecError>
    where
        A: WedgeDegree<B> + InDim<N>,
        B: InDim<N>,
        <A as WedgeDegree<B>>::Output: InDim<N>,
    {
        let mut out = self.zero_form::<<A as WedgeDegree<B>>::Output, Primal>();
        if a.owner() != out.owner() || b.owner() != out.owner() {
            return Err(Self::wrong());
        }
        if A::K == 0 {
            self.wedge0k(B::K, a.values(), b.values(), out.values_mut())?;
        } else if B::K == 0 {
            // (−1)^{k·0} = 1
            self.wedge0k(A::K, b.values(), a.values(), out.values_mut())?;
        } else if A::K == 1 && B::K == 1 {
            self.require_simplices("wedge11")?;
            let g = self.geometry();
            crate::whitney::wedge11_from_incidence(
                g.boundary(2)?,
                g.boundary(1)?,
                a.values(),
                b.values(),
                out.values_mut(),
            )?;
        } else {
            return self.wedge_reference(a, b);
        }
        Ok(out)
    }

    fn require_simplices(&self, op: &str) -> Result<(), DecError> {
        if self.geometry().cell_shape() != CellShape::Simplex {
            return Err(unsupported(
                op,
                self.dual_name(),
                "the 1 ∧ 1 wedge is implemented on triangles (simplicial complexes)",
            ));
        }
        Ok(())
    }

    /// The wedge of two primal 1-forms, a primal 2-form: on each triangle [v₀, v₁, v₂] with
    /// eᵢ = [vᵢ, vᵢ₊₁], (α∧β)(σ) = ⅙ Σᵢ (α(eᵢ) β(eᵢ₊₁) − α(eᵢ₊₁) β(eᵢ)) (Gu 2024, (10), with
    /// the columns in the order i, j, k; = Hirani's formula). On the embedded triangle of two
    /// constant forms a·dx and b·dx it is exactly ∫_σ (a × b)·n dA. Works on triangle
    /// surfaces and on the triangles of tetrahedral meshes.
    ///
    /// # Errors
    /// [`DecError::WrongComplex`]; [`DecError::Unsupported`] on non-simplicial complexes;
    /// [`DecError::NotATriangle`].
    pub fn wedge11(
        &self,
        a: &Form<D1, Primal>,
        b: &Form<D1, Primal>,
    ) -> Result<Form<D2, Primal>, DecError>
    where
        D1: InDim<N>,
        D2: InDim<N>,
    {
        self.wedge(a, b)
    }

    /// The wedge f ∧ β of a primal 0-form and a primal 1-form: (f∧β)(e) = ½(f(t) + f(h)) β(e)
    /// on the edge t → h, that is diag(M01 f) β with M01 = ½|d₀| (Foare, Lachaud, Talbot 2016).
    /// Hirani's formula on simplicial complexes, and the grid convention of Foare, Lachaud, Talbot
    /// on cubical complexes and digital surfaces.
    ///
    /// # Errors
    /// [`DecError::WrongComplex`].
    pub fn wedge01(
        &self,
        f: &Form<D0, Primal>,
        b: &Form<D1, Primal>,
    ) -> Result<Form<D1, Primal>, DecError>
    where
        D0: InDim<N>,
        D1: InDim<N>,
    {
        self.wedge(f, b)
    }

    /// The sparse matrix of α ↦ α ∧ β for a fixed primal 1-form β (n₂ × n₁, three entries
    /// per triangle): row σ has, at edge eᵢ, sᵢ (sᵢ₊₁ β(eᵢ₊₁) − sᵢ₋₁ β(eᵢ₋₁)) / 6, so that
    /// its product with α is [`wedge11`](Self::wedge11)(α, β).
    ///
    /// # Errors
    /// As [`wedge11`](Self::wedge11).
    pub fn wedge_operator11(
        &self,
        b: &Form<D1, Primal>,
    ) -> Result<Operator<Form<D1, Primal>, Form<D2, Primal>>, DecError>
    where
        D1: InDim<N>,
        D2: InDim<N>,
    {
        let m = self.wedge_operator11_matrix(b.values())?;
        if b.owner() != self.zero_form::<D2, Primal>().owner() {
            return Err(Self::wrong());
        }
        self.operator(m)
    }

    pub(crate) fn wedge_operator11_matrix(&self, b: &[f64]) -> Result<Matrix, DecError> {
        self.require_simplices("wedge11")?;
        let ne = self.num_cells(1);
        if b.len() != ne {
            return Err(DecError::LengthMismatch {
                what: "the 1-form β",
                expected: ne,
                got: b.len(),
            });
        }
        let t = self.triangles()?;
        let nf = t.len();
        // compressed columns directly: faces in increasing order give sorted rows per edge
        let mut col_ptr = vec![0usize; ne + 1];
        for f in 0..nf {
            for e in t.edges(f) {
                col_ptr[e as usize + 1] += 1;
            }
        }
        for j in 0..ne {
            col_ptr[j + 1] += col_ptr[j];
        }
        let mut next = col_ptr.clone();
        let mut rows = vec![0usize; 3 * nf];
        let mut vals = vec![0.0; 3 * nf];
        for f in 0..nf {
            let (e, s) = (t.edges(f), t.signs(f));
            let bb = [0, 1, 2].map(|i| s[i] * b[e[i] as usize]);
            for i in 0..3 {
                let (n, p) = ((i + 1) % 3, (i + 2) % 3);
                let slot = &mut next[e[i] as usize];
                rows[*slot] = f;
                vals[*slot] = s[i] * (bb[n] - bb[p]) / 6.0;
                *slot += 1;
            }
        }
        let sym = faer::sparse::SymbolicSparseColMat::new_checked(nf, ne, col_ptr, None, rows);
        Ok(Matrix::Sparse(faer::sparse::SparseColMat::new(sym, vals)))
    }

    /// The sparse matrix of f ↦ f ∧ β for a fixed primal 1-form β: diag(β) M01, with
    /// M01 = ½|d₀| (two entries ½β(e) per edge).
    ///
    /// # Errors
    /// [`DecError::WrongComplex`].
    pub fn wedge_operator01(
        &self,
        b: &Form<D1, Primal>,
    ) -> Result<Operator<Form<D0, Primal>, Form<D1, Primal>>, DecError>
    where
        D0: InDim<N>,
        D1: InDim<N>,
    {
        if b.owner() != self.zero_form::<D0, Primal>().owner() {
            return Err(Self::wrong());
        }
        let m = self.wedge_operator01_matrix(b.values())?;
        self.operator(m)
    }

    pub(crate) fn wedge_operator01_matrix(&self, b: &[f64]) -> Result<Matrix, DecError> {
        let ne = self.num_cells(1);
        if b.len() != ne {
            return Err(DecError::LengthMismatch {
                what: "the 1-form β",
                expected: ne,
                got: b.len(),
            });
        }
        let m01 = self.m01_matrix()?;
        Matrix::Diagonal(b.to_vec()).compose(&m01)
    }

    /// The wedge-star ∫ α ∧ ⋆β = Σₑ α(e) β(e) ⋆₁(e) of two primal 1-forms: the L² inner
    /// product ⟨α, β⟩ of the calculus's own dual (its ⋆₁). With the circumcentric dual on a
    /// triangle mesh this is Gu's (2024) formula (11) summed over the faces,
    /// Σ_f ½ Σᵢ cot θᵢ α(eᵢ) β(eᵢ) with eᵢ the edge opposite the angle θᵢ.
    ///
    /// # Errors
    /// [`DecError::WrongComplex`]; whatever building ⋆₁ reports.
    pub fn wedge_star11(&self, a: &Form<D1, Primal>, b: &Form<D1, Primal>) -> Result<f64, DecError>
    where
        D1: InDim<N>,
    {
        let sb = self.star::<D1>()?.apply(b)?;
        if a.owner() != b.owner() {
            return Err(Self::wrong());
        }
        Ok(a.values().iter().zip(sb.values()).map(|(x, y)| x * y).sum())
    }
}

#[cfg(test)]
mod tests {
    use super::permutations;

    #[test]
    fn permutation_signs() {
        let p = permutations(3);
        assert_eq!(p.len(), 6);
        assert_eq!(p.iter().map(|x| x.1).sum::<f64>(), 0.0);
        assert_eq!(permutations(4).len(), 24);
    }
}
