//! Interior product and Lie derivative on embedded triangle surfaces (Hirani 2003, §8;
//! Cartan's formula L_X = i_X d + d i_X).
//!
//! The vector field X is given by one vector of R³ per vertex (tangent to the surface; the
//! normal component does not contribute), linear along edges and across faces.
//!
//! **Discretisation.**
//! - On 1-forms, i_X α is a 0-form at the vertices: (i_X α)(v) = X(v) · α♯(v), where α♯(v)
//!   is the area-weighted mean over the triangles f ∋ v of their Whitney interpolants
//!   α♯_f(v) = Σ_{j} α([v, vⱼ]) ∇λⱼ evaluated at v (see [`whitney`](crate::whitney)).
//! - On 2-forms, i_X β is the 1-form (i_X β)(e) = b̄(e) · n·(X̄(e) × (p_h − p_t)) on the edge
//!   t → h, with X̄(e) the mean of X at its endpoints (exact midpoint value of the linear
//!   field), b̄(e) the mean over the faces f ∋ e of the density ⋆β(f) = β(f)/A_f, and n the
//!   unit normal of that face (its orientation). In the smooth plane, with β = b dx∧dy,
//!   i_X β = b (X¹ dy − X² dx) = ⋆β · ⋆X♭ = ⋆(⋆β ∧ X♭): Hirani's
//!   i_X β = (−1)^{k(n−k)} ⋆(⋆β ∧ X♭) with k = n = 2, sign **+**; and ∫_e ⋆X♭ =
//!   ∫_e n·(X × t) ds is what the edge formula integrates.
//! - On 0-forms i_X f = 0, and L_X f = X · ∇f is computed directly from the P1 gradients
//!   of f ([`lie_derivative0`](Calculus::lie_derivative0)), independently of
//!   i_X d f; the two agree to rounding because the Whitney sharp of d f is the P1 gradient.
//! - L_X α = i_X dα + d(i_X α) on 1-forms, L_X β = d(i_X β) on 2-forms (i_X of a 3-form is
//!   0 on a surface).
//!
//! **Accuracy.** On the refined triangulated unit square (`generators::grid`, diagonal cut)
//! with the linear field X = (1 + x − y/2, 0.5 + x/3 + y/4) and the smooth 1-form
//! α = sin x cos y dx + (x y²) dy, the error of L_X α against the de Rham map of the smooth
//! Lie derivative converges in the relative discrete L² norm over the edges not touching
//! the boundary at the fitted rate **2.00** (errors 5.5e-3, 1.4e-3, 3.5e-4, 8.7e-5 on
//! n = 8, 16, 32, 64; the test asserts ≥ 0.8): the vertex stars there are centrally
//! symmetric and the O(h) errors of the Whitney sharp cancel. Over all edges the fitted rate
//! is only **0.50**: at boundary vertices the one-sided star leaves an O(h) error in
//! i_X α, so on the O(1/h) edges touching the boundary the error of d(i_X α) is of the
//! size of the edge values themselves (a boundary layer of width h; the test asserts this
//! rate too, ≥ 0.4).
//!
//! ```
//! use stokes_complex::generators;
//! use stokes_dec::{Calculus, Dim2, D0, Primal};
//! let grid = generators::grid(4, 4, 1.0, 1.0).unwrap();
//! let calc = Calculus::<_, Dim2>::new(&grid).unwrap();
//! let x: Vec<[f64; 3]> = vec![[1.0, 0.0, 0.0]; calc.num_cells(0)]; // ∂/∂x
//! let f = calc.form::<D0, Primal>(grid.positions().iter().map(|p| 3.0 * p[0] + p[1]).collect()).unwrap();
//! let lf = calc.lie_derivative0(&x, &f).unwrap();
//! assert!(lf.values().iter().all(|v| (v - 3.0).abs() < 1e-12));
//! ```

use crate::DecError;
use crate::calculus::Calculus;
use crate::degree::{D0, D1, D2, Dim2, Primal};
use crate::form::Form;
use crate::geometry::Geometry;
use crate::whitney::{TangentFrame, Triangles, WhitneyFace, axpy, check_vector_field, dot, sub};
use stokes_complex::Embedding;

fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

impl<G: Geometry + Embedding + TangentFrame> Calculus<G, Dim2> {
    fn faces_of(&self, t: &Triangles) -> Result<Vec<WhitneyFace>, DecError> {
        (0..t.len()).map(|f| self.whitney_face_of(t, f)).collect()
    }

    fn check_x(&self, x: &[[f64; 3]]) -> Result<(), DecError> {
        check_vector_field("vector field (one per vertex)", x, self.num_cells(0))
    }

    /// Area-weighted mean over the faces around each vertex of a per-corner vector.
    fn vertex_mean(
        &self,
        faces: &[WhitneyFace],
        corner_vec: impl Fn(&WhitneyFace, usize) -> Result<[f64; 3], DecError>,
    ) -> Result<Vec<[f64; 3]>, DecError> {
        let nv = self.num_cells(0);
        let mut acc = vec![[0.0; 3]; nv];
        let mut w = vec![0.0; nv];
        for fc in faces {
            for i in 0..3 {
                let v = fc.corners[i] as usize;
                axpy(&mut acc[v], fc.area, corner_vec(fc, i)?);
                w[v] += fc.area;
            }
        }
        for (a, w) in acc.iter_mut().zip(&w) {
            if *w > 0.0 {
                *a = a.map(|c| c / w);
            }
        }
        Ok(acc)
    }

    /// The interior product of a vector field with a primal 1-form, a primal 0-form:
    /// (i_X α)(v) = X(v) · α♯(v), α♯(v) the area-weighted mean of the Whitney interpolants
    /// of the faces around v evaluated at v (see the [module](self) docs). Exact (to
    /// rounding) for constant forms on any mesh; for d f it is X · (mean P1 gradient).
    ///
    /// # Errors
    /// [`DecError::LengthMismatch`] unless X has one vector per vertex;
    /// [`DecError::NonFinite`]; [`DecError::WrongComplex`]; [`DecError::NotATriangle`];
    /// [`DecError::DegenerateCell`].
    pub fn interior_product1(
        &self,
        x: &[[f64; 3]],
        a: &Form<D1, Primal>,
    ) -> Result<Form<D0, Primal>, DecError> {
        self.check_x(x)?;
        let mut out = self.zero_form::<D0, Primal>();
        if a.owner() != out.owner() {
            return Err(DecError::WrongComplex { what: "a form" });
        }
        let t = self.triangles()?;
        let faces = self.faces_of(&t)?;
        let vals = a.values();
        let sharp = self.vertex_mean(&faces, |fc, i| {
            let mut bary = [0.0; 3];
            bary[i] = 1.0;
            fc.sharp_at(vals, bary)
        })?;
        for ((o, s), xv) in out.values_mut().iter_mut().zip(&sharp).zip(x) {
            *o = dot(*s, *xv);
        }
        Ok(out)
    }

    /// The interior product of a vector field with a primal 2-form, a primal 1-form:
    /// (i_X β)(e) = mean_{f ∋ e} (β(f)/A_f) · n_f·(X̄(e) × (p_h − p_t)) on the stored edge
    /// t → h, X̄(e) = ½(X(t) + X(h)); the discrete ⋆(⋆β ∧ X♭), sign + (derived in the
    /// [module](self) docs). Exact for constant densities and linear fields on a planar mesh.
    ///
    /// # Errors
    /// As [`interior_product1`](Self::interior_product1).
    pub fn interior_product2(
        &self,
        x: &[[f64; 3]],
        b: &Form<D2, Primal>,
    ) -> Result<Form<D1, Primal>, DecError> {
        self.check_x(x)?;
        let mut out = self.zero_form::<D1, Primal>();
        if b.owner() != out.owner() {
            return Err(DecError::WrongComplex { what: "a form" });
        }
        let t = self.triangles()?;
        let mut count = vec![0u32; out.len()];
        let vals = out.values_mut();
        for f in 0..t.len() {
            let (area, _) = self.triangle_gram(&t, f)?;
            let (c, e, s) = (t.corners(f), t.edges(f), t.signs(f));
            let p = c.map(|v| self.geometry().vertex_position(v as usize));
            let nrm = cross(sub(p[1], p[0]), sub(p[2], p[0]));
            let len = dot(nrm, nrm).sqrt();
            if !(len.is_finite() && len > 0.0) {
                return Err(DecError::DegenerateCell {
                    k: 2,
                    cell: f,
                    volume: 0.5 * len,
                });
            }
            let n = nrm.map(|q| q / len);
            let density = b.values()[f] / area;
            for i in 0..3 {
                let j = (i + 1) % 3;
                let (vi, vj) = (c[i] as usize, c[j] as usize);
                let mut xm = x[vi];
                axpy(&mut xm, 1.0, x[vj]);
                let xm = xm.map(|q| 0.5 * q);
                // along the loop vᵢ → vⱼ, then to the stored orientation with sᵢ
                let v = density * dot(n, cross(xm, sub(p[j], p[i])));
                vals[e[i] as usize] += s[i] * v;
                count[e[i] as usize] += 1;
            }
        }
        for (v, c) in vals.iter_mut().zip(&count) {
            if *c > 1 {
                *v /= f64::from(*c);
            }
        }
        Ok(out)
    }

    /// The Lie derivative of a primal 0-form, L_X f = X · ∇f at every vertex, with ∇f the
    /// area-weighted mean of the P1 gradients of f over the faces around the vertex. It is
    /// computed from f directly (not through d f), and equals i_X d f
    /// ([`interior_product1`](Self::interior_product1) of d₀ f) to rounding.
    ///
    /// # Errors
    /// As [`interior_product1`](Self::interior_product1).
    pub fn lie_derivative0(
        &self,
        x: &[[f64; 3]],
        f: &Form<D0, Primal>,
    ) -> Result<Form<D0, Primal>, DecError> {
        self.check_x(x)?;
        let mut out = self.zero_form::<D0, Primal>();
        if f.owner() != out.owner() {
            return Err(DecError::WrongComplex { what: "a form" });
        }
        let t = self.triangles()?;
        let faces = self.faces_of(&t)?;
        let grad = self.vertex_mean(&faces, |fc, _| fc.p1_gradient(f.values()))?;
        for ((o, g), xv) in out.values_mut().iter_mut().zip(&grad).zip(x) {
            *o = dot(*g, *xv);
        }
        Ok(out)
    }

    /// The Lie derivative of a primal 1-form by Cartan's formula,
    /// L_X α = i_X dα + d(i_X α) ([`interior_product2`](Self::interior_product2) of d₁α plus
    /// d₀ of [`interior_product1`](Self::interior_product1)). Accuracy: see the
    /// [module](self) docs.
    ///
    /// # Errors
    /// As [`interior_product1`](Self::interior_product1).
    pub fn lie_derivative1(
        &self,
        x: &[[f64; 3]],
        a: &Form<D1, Primal>,
    ) -> Result<Form<D1, Primal>, DecError> {
        let da = self.d::<D1>()?.apply(a)?;
        let first = self.interior_product2(x, &da)?;
        let ia = self.interior_product1(x, a)?;
        let second = self.d::<D0>()?.apply(&ia)?;
        &first + &second
    }

    /// The Lie derivative of a primal 2-form, L_X β = d(i_X β) (Cartan's formula; dβ = 0 on
    /// a surface).
    ///
    /// # Errors
    /// As [`interior_product2`](Self::interior_product2).
    pub fn lie_derivative2(
        &self,
        x: &[[f64; 3]],
        b: &Form<D2, Primal>,
    ) -> Result<Form<D2, Primal>, DecError> {
        let ib = self.interior_product2(x, b)?;
        self.d::<D1>()?.apply(&ib)
    }
}
