//! The block Krylov–Schur iteration (thick-restart block Lanczos) on `(A − σM)⁻¹ M`, its
//! orthogonalisation, Rayleigh–Ritz step, dense fallback and final residual check.

use super::*;

// ---------------------------------------------------------------------------------------------
// The eigensolver

/// Known eigenvectors, `M`-orthonormal.
pub(super) struct Deflation<T> {
    k: Mat<T>,
}

impl<T: Scalar> Deflation<T> {
    pub(super) fn new(vectors: &[Vec<T>], mass: &MassOp<T>, n: usize) -> Result<Self, DecError> {
        let p = vectors.len();
        let mut k = Mat::<T>::zeros(n, p);
        let mut mk = Mat::<T>::zeros(n, p);
        for (c, v) in vectors.iter().enumerate() {
            if v.len() != n {
                return Err(DecError::LengthMismatch {
                    what: "deflation vector",
                    expected: n,
                    got: v.len(),
                });
            }
            if let Some(index) = v.iter().position(|x| !x.is_finite_value()) {
                return Err(DecError::NonFinite {
                    what: "deflation vector",
                    index,
                });
            }
            let mut x = v.clone();
            let before = norm2(&x);
            for _ in 0..2 {
                for c2 in 0..c {
                    let r = dot(mk.col_as_slice(c2), &x);
                    axpy_neg(r, k.col_as_slice(c2), &mut x);
                }
            }
            let mx = mass.apply_owned(MatRef::from_column_major_slice(&x, n, 1));
            let nm = dot(&x, mx.col_as_slice(0)).re().max(0.0).sqrt();
            if !(norm2(&x) > 1e-10 * before) || nm == 0.0 {
                return Err(DecError::LinearAlgebra(
                    "the deflation vectors are zero or linearly dependent".into(),
                ));
            }
            scale_slice(1.0 / nm, &mut x);
            k.col_as_slice_mut(c).copy_from_slice(&x);
            let mut mxs = mx.col_as_slice(0).to_vec();
            scale_slice(1.0 / nm, &mut mxs);
            mk.col_as_slice_mut(c).copy_from_slice(&mxs);
        }
        Ok(Deflation { k })
    }

    pub(super) fn len(&self) -> usize {
        self.k.ncols()
    }
}

/// Two passes of block classical Gram–Schmidt of `w` against the deflated vectors and the
/// basis `v` in the `M`-inner product (the coefficients `[K V]ᴴ M w` come from one product with
/// `M w`, so `M V` is never stored); the basis coefficients are added to `acc`.
pub(super) fn project<T: Scalar>(
    v: MatRef<'_, T>,
    defl: &Deflation<T>,
    mass: &MassOp<T>,
    mut w: MatMut<'_, T>,
    mut acc: Option<MatMut<'_, T>>,
) {
    let (n, b) = (w.nrows(), w.ncols());
    if defl.len() == 0 && v.ncols() == 0 {
        return;
    }
    let mut mw = Mat::<T>::zeros(n, b);
    for _ in 0..2 {
        mass.apply(w.rb(), mw.as_mut());
        let cd = (defl.len() > 0).then(|| {
            let mut c = Mat::<T>::zeros(defl.len(), b);
            matmul(
                c.as_mut(),
                Accum::Replace,
                defl.k.adjoint(),
                mw.as_ref(),
                one(),
                par(),
            );
            c
        });
        let cv = (v.ncols() > 0).then(|| {
            let mut c = Mat::<T>::zeros(v.ncols(), b);
            matmul(
                c.as_mut(),
                Accum::Replace,
                v.adjoint(),
                mw.as_ref(),
                one(),
                par(),
            );
            c
        });
        if let Some(c) = cd {
            matmul(
                w.rb_mut(),
                Accum::Add,
                defl.k.as_ref(),
                c.as_ref(),
                -one::<T>(),
                par(),
            );
        }
        if let Some(c) = cv {
            matmul(w.rb_mut(), Accum::Add, v, c.as_ref(), -one::<T>(), par());
            if let Some(acc) = acc.as_mut() {
                for jj in 0..b {
                    for ii in 0..v.ncols() {
                        acc[(ii, jj)] += c[(ii, jj)];
                    }
                }
            }
        }
    }
}

/// `M`-orthonormalises the columns of `w` by two passes of Cholesky QR (`G = wᴴMw = RᴴR`,
/// `w ← wR⁻¹`, all dense products), returning `R`, or `None` (and `w` unusable) when `G` is
/// too ill-conditioned for it.
pub(super) fn cholesky_qr<T: Scalar>(w: &mut Mat<T>, mass: &MassOp<T>) -> Option<Mat<T>> {
    let (n, b) = (w.nrows(), w.ncols());
    let mut total = Mat::<T>::identity(b, b);
    let mut mw = Mat::<T>::zeros(n, b);
    let mut tmp = Mat::<T>::zeros(n, b);
    for _ in 0..2 {
        mass.apply(w.as_ref(), mw.as_mut());
        let mut g = Mat::<T>::zeros(b, b);
        matmul(
            g.as_mut(),
            Accum::Replace,
            w.adjoint(),
            mw.as_ref(),
            one(),
            par(),
        );
        let g = Mat::<T>::from_fn(b, b, |i, j| {
            T::from_re(0.5) * (g[(i, j)] + g[(j, i)].conjugate())
        });
        let llt = g.llt(Side::Lower).ok()?;
        let l = llt.L();
        let d: Vec<f64> = (0..b).map(|i| l[(i, i)].re()).collect();
        let (lo, hi) = d
            .iter()
            .fold((f64::INFINITY, 0.0f64), |(a, c), &x| (a.min(x), c.max(x)));
        if !(lo > 1e-6 * hi) || !hi.is_finite() {
            return None;
        }
        let r = l.adjoint().to_owned();
        let mut rinv = Mat::<T>::identity(b, b);
        faer::linalg::triangular_solve::solve_upper_triangular_in_place(
            r.as_ref(),
            rinv.as_mut(),
            par(),
        );
        matmul(
            tmp.as_mut(),
            Accum::Replace,
            w.as_ref(),
            rinv.as_ref(),
            one(),
            par(),
        );
        w.copy_from(&tmp);
        let mut t2 = Mat::<T>::zeros(b, b);
        matmul(
            t2.as_mut(),
            Accum::Replace,
            r.as_ref(),
            total.as_ref(),
            one(),
            par(),
        );
        total = t2;
    }
    Some(total)
}

/// `M`-orthonormalises the columns of `w` (already orthogonal to `v`), returning the
/// triangular factor `R` (`w_in = w_out R`): by Cholesky QR when the block is well
/// conditioned, else by modified Gram–Schmidt with reorthogonalisation, where a column that is (numerically) in the span of the others or of `v` is
/// replaced by a random vector orthogonal to everything, with a zero diagonal in `R`.
pub(super) fn orthonormalize<T: Scalar>(
    w: &mut Mat<T>,
    before: &[f64],
    v: MatRef<'_, T>,
    defl: &Deflation<T>,
    mass: &MassOp<T>,
    rng: &mut Rng,
) -> Mat<T> {
    let (n, b) = (w.nrows(), w.ncols());
    // the fast path when no column lost (almost) everything to the projection
    if (0..b).all(|c| norm2(w.col_as_slice(c)) > 1e-6 * before[c]) {
        let saved = w.clone();
        if let Some(r) = cholesky_qr(w, mass) {
            return r;
        }
        w.copy_from(&saved);
    }
    let mut mw = mass.apply_owned(w.as_ref());
    let mut r = Mat::<T>::zeros(b, b);
    for c in 0..b {
        let mut x = w.col_as_slice(c).to_vec();
        let mut mx = mw.col_as_slice(c).to_vec();
        let mut replaced = false;
        for _attempt in 0..4 {
            for _ in 0..2 {
                for c2 in 0..c {
                    let rr = dot(mw.col_as_slice(c2), &x);
                    axpy_neg(rr, w.col_as_slice(c2), &mut x);
                    axpy_neg(rr, mw.col_as_slice(c2), &mut mx);
                    if !replaced {
                        r[(c2, c)] += rr;
                    }
                }
            }
            let nm = dot(&x, &mx).re().max(0.0).sqrt();
            let reference = if replaced { 1.0 } else { before[c] };
            if norm2(&x) > 1e-8 * reference && nm > 0.0 && nm.is_finite() {
                if !replaced {
                    r[(c, c)] = T::from_re(nm);
                }
                scale_slice(1.0 / nm, &mut x);
                scale_slice(1.0 / nm, &mut mx);
                break;
            }
            // breakdown: a random direction orthogonal to the basis and the block so far
            replaced = true;
            let mut y = Mat::<T>::from_fn(n, 1, |_, _| T::random(rng));
            let s = 1.0 / norm2(y.col_as_slice(0));
            scale_slice(s, y.col_as_slice_mut(0));
            project(v, defl, mass, y.as_mut(), None);
            x = y.col_as_slice(0).to_vec();
            mx = mass.apply_owned(y.as_ref()).col_as_slice(0).to_vec();
        }
        w.col_as_slice_mut(c).copy_from_slice(&x);
        mw.col_as_slice_mut(c).copy_from_slice(&mx);
    }
    r
}

/// What the Krylov–Schur iteration found: the Ritz vectors of the largest eigenvalues of `C`.
pub(super) struct KrylovResult<T> {
    x: Mat<T>,
    solves: usize,
    restarts: usize,
}

/// The projected matrix `P = sym(H[0..m, 0..m])`, its eigenvalues in descending order, the
/// eigenvectors in that order and the residual estimates ‖F qᵢ‖ with `F = H[m..m+b, 0..m]`.
pub(super) fn rayleigh_ritz<T: Scalar>(
    h: &Mat<T>,
    m: usize,
    b: usize,
) -> Result<(Vec<f64>, Mat<T>, Vec<f64>), DecError> {
    let p = Mat::<T>::from_fn(m, m, |i, j| {
        T::from_re(0.5) * (h[(i, j)] + h[(j, i)].conjugate())
    });
    let evd = p.self_adjoint_eigen(Side::Lower).map_err(la)?;
    let s = evd.S().column_vector();
    let u = evd.U();
    let theta: Vec<f64> = (0..m).rev().map(|i| s[i].re()).collect();
    let q = Mat::<T>::from_fn(m, m, |i, j| u[(i, m - 1 - j)]);
    let res = (0..m)
        .map(|j| {
            let mut s2 = 0.0;
            for r in 0..b {
                let mut acc = T::from_re(0.0);
                for i in 0..m {
                    acc += h[(m + r, i)] * q[(i, j)];
                }
                s2 += acc.abs_sq();
            }
            s2.sqrt()
        })
        .collect();
    Ok((theta, q, res))
}

/// The block Krylov–Schur iteration for the `nev` largest eigenvalues of `C = (A − σM)⁻¹M`
/// in the `M`-inner product (complement of the deflated vectors).
#[allow(clippy::too_many_arguments)]
pub(super) fn krylov_schur<T: Scalar>(
    n: usize,
    factor: &mut dyn Factor<T>,
    mass: &MassOp<T>,
    defl: &Deflation<T>,
    nev: usize,
    b: usize,
    mmax: usize,
    ritz_tol: f64,
    max_restarts: usize,
    seed: u64,
) -> Result<KrylovResult<T>, DecError> {
    let cap = mmax + b;
    let mut rng = Rng(seed);
    let mut v = Mat::<T>::zeros(n, cap);
    let mut h = Mat::<T>::zeros(cap, cap);
    // the start block
    {
        let mut w = Mat::<T>::from_fn(n, b, |_, _| T::random(&mut rng));
        project(v.get(.., 0..0), defl, mass, w.as_mut(), None);
        let before: Vec<f64> = (0..b).map(|c| norm2(w.col_as_slice(c))).collect();
        orthonormalize(&mut w, &before, v.get(.., 0..0), defl, mass, &mut rng);
        v.get_mut(.., 0..b).copy_from(&w);
    }
    let mut j = 0usize;
    let mut solves = 0usize;
    let mut restarts = 0usize;
    loop {
        // expand the block j..j+b: W = C V_j, orthogonalised against V[0..j+b]
        let cur = j + b;
        let mut w = mass.apply_owned(v.get(.., j..cur));
        factor.solve(w.as_mut())?;
        solves += b;
        let before: Vec<f64> = (0..b).map(|c| norm2(w.col_as_slice(c))).collect();
        let mut coef = Mat::<T>::zeros(cur, b);
        project(
            v.get(.., 0..cur),
            defl,
            mass,
            w.as_mut(),
            Some(coef.as_mut()),
        );
        let r = orthonormalize(&mut w, &before, v.get(.., 0..cur), defl, mass, &mut rng);
        h.get_mut(0..cur, j..cur).copy_from(&coef);
        h.get_mut(cur..cur + b, j..cur).copy_from(&r);
        v.get_mut(.., cur..cur + b).copy_from(&w);
        j = cur;
        let m = j;
        if m < nev {
            continue;
        }
        let (theta, q, res) = rayleigh_ritz(&h, m, b)?;
        let worst = (0..nev)
            .map(|i| res[i] / theta[i].abs().max(f64::MIN_POSITIVE))
            .fold(0.0f64, f64::max);
        if worst <= ritz_tol {
            let mut x = Mat::<T>::zeros(n, nev);
            matmul(
                x.as_mut(),
                Accum::Replace,
                v.get(.., 0..m),
                q.get(.., 0..nev),
                one(),
                par(),
            );
            return Ok(KrylovResult {
                x,
                solves,
                restarts,
            });
        }
        if m + b <= mmax {
            continue;
        }
        // thick restart with the p best Ritz vectors
        if restarts >= max_restarts {
            return Err(DecError::NoConvergence {
                what: format!(
                    "shift-invert Krylov–Schur ({nev} eigenpairs, {restarts} restarts, {solves} solves)"
                ),
                residual: worst,
                tolerance: ritz_tol,
            });
        }
        restarts += 1;
        let p = (nev + (m - nev) / 2).clamp(nev, mmax - b);
        let qp = q.get(.., 0..p);
        let mut tmp = Mat::<T>::zeros(n, p);
        matmul(
            tmp.as_mut(),
            Accum::Replace,
            v.get(.., 0..m),
            qp,
            one(),
            par(),
        );
        v.get_mut(.., 0..p).copy_from(&tmp);
        let next = v.get(.., m..m + b).to_owned();
        v.get_mut(.., p..p + b).copy_from(&next);
        let mut s = Mat::<T>::zeros(b, p);
        matmul(
            s.as_mut(),
            Accum::Replace,
            h.get(m..m + b, 0..m),
            qp,
            one(),
            par(),
        );
        h.fill(T::from_re(0.0));
        for i in 0..p {
            h[(i, i)] = T::from_re(theta[i]);
        }
        for r in 0..b {
            for i in 0..p {
                h[(p + r, i)] = s[(r, i)];
                h[(i, p + r)] = s[(r, i)].conjugate();
            }
        }
        j = p;
    }
}

/// All eigenpairs of the pencil, densely: `M = LLᴴ`, `L⁻¹AL⁻ᴴ = QΛQᴴ`, `X = L⁻ᴴQ`.
pub(super) fn dense_eigen<T: Scalar>(
    a: &SparseColMat<usize, T>,
    mass: &MassOp<T>,
) -> Result<(Vec<f64>, Mat<T>), DecError> {
    let n = a.nrows();
    let mut ad = Mat::<T>::zeros(n, n);
    let (cp, ri, v) = (a.symbolic().col_ptr(), a.symbolic().row_idx(), a.val());
    for j in 0..n {
        for p in cp[j]..cp[j + 1] {
            ad[(ri[p], j)] += v[p];
        }
    }
    let md = mass.apply_owned(Mat::<T>::identity(n, n).as_ref());
    let llt = md
        .llt(Side::Lower)
        .map_err(|_| DecError::NotPositiveDefinite { pivot: 0, n })?;
    let l = llt.L().to_owned();
    faer::linalg::triangular_solve::solve_lower_triangular_in_place(l.as_ref(), ad.as_mut(), par());
    let mut c = ad.adjoint().to_owned();
    faer::linalg::triangular_solve::solve_lower_triangular_in_place(l.as_ref(), c.as_mut(), par());
    let c = Mat::<T>::from_fn(n, n, |i, j| {
        T::from_re(0.5) * (c[(i, j)] + c[(j, i)].conjugate())
    });
    let evd = c.self_adjoint_eigen(Side::Lower).map_err(la)?;
    let s = evd.S().column_vector();
    let values = (0..n).map(|i| s[i].re()).collect();
    let mut x = evd.U().to_owned();
    faer::linalg::triangular_solve::solve_upper_triangular_in_place(l.adjoint(), x.as_mut(), par());
    Ok((values, x))
}

/// Rayleigh quotients, `M`-normalisation and the residual test of the columns of `x`.
pub(super) fn finish<T: Scalar>(
    a: &SparseColMat<usize, T>,
    mass: &MassOp<T>,
    mut x: Mat<T>,
    norm_a: f64,
    tol: f64,
) -> Result<(Vec<f64>, Vec<f64>, Mat<T>), DecError> {
    let (n, k) = (x.nrows(), x.ncols());
    let mut ax = Mat::<T>::zeros(n, k);
    sparse_dense_matmul(
        ax.as_mut(),
        Accum::Replace,
        a.as_ref(),
        x.as_ref(),
        one(),
        par(),
    );
    let mx = mass.apply_owned(x.as_ref());
    let mut values = Vec::with_capacity(k);
    let mut residuals = Vec::with_capacity(k);
    let scale = if norm_a > 0.0 { norm_a } else { 1.0 };
    for j in 0..k {
        let xs = x.col_as_slice(j);
        let den = dot(xs, mx.col_as_slice(j)).re();
        let num = dot(xs, ax.col_as_slice(j)).re();
        if !(den > 0.0) {
            return Err(DecError::NoConvergence {
                what: format!("eigenvector {j} (zero M-norm)"),
                residual: f64::INFINITY,
                tolerance: tol,
            });
        }
        let lambda = num / den;
        let r: Vec<T> = ax
            .col_as_slice(j)
            .iter()
            .zip(mx.col_as_slice(j))
            .map(|(&p, &q)| p - T::from_re(lambda) * q)
            .collect();
        let rel = norm2(&r) / (scale * norm2(xs));
        if !(rel <= tol) {
            return Err(DecError::NoConvergence {
                what: format!("eigenpair {j} (λ ≈ {lambda:.6e})"),
                residual: rel,
                tolerance: tol,
            });
        }
        scale_slice(1.0 / den.sqrt(), x.col_as_slice_mut(j));
        values.push(lambda);
        residuals.push(rel);
    }
    Ok((values, residuals, x))
}

/// The default shift −10⁻³ · tr A / (n tr M) (or −1 for a zero A).
pub(super) fn default_shift<T: Scalar>(a: &SparseColMat<usize, T>, mass: &MassOp<T>) -> f64 {
    let n = a.nrows().max(1) as f64;
    let tr_a: f64 = sparse_diagonal(a.as_ref()).iter().sum();
    let tr_m: f64 = mass.diagonal().iter().sum();
    let s = tr_a / tr_m / n;
    if s > 0.0 && s.is_finite() {
        -1e-3 * s
    } else {
        -1.0
    }
}

pub(super) fn smallest_generic<T: Scalar>(
    a: &SparseColMat<usize, T>,
    m: &MassMatrix,
    k: usize,
    opts: &EigenOptions<T>,
    factorize: fn(&SparseColMat<usize, T>) -> Result<Box<dyn Factor<T>>, DecError>,
) -> Result<EigenPairs<T>, DecError> {
    let norm_a = hermitian_norm(a.as_ref(), "matrix A")?;
    let n = a.nrows();
    if m.n() != n {
        return Err(DecError::LengthMismatch {
            what: "mass matrix",
            expected: n,
            got: m.n(),
        });
    }
    let mass = MassOp::<T>::new(m)?;
    if k > n {
        return Err(DecError::LengthMismatch {
            what: "eigenpairs asked for (at most the matrix size)",
            expected: n,
            got: k,
        });
    }
    if !(opts.tol > 0.0 && opts.tol.is_finite()) {
        return Err(DecError::LinearAlgebra(format!(
            "the eigenpair tolerance must be positive, not {}",
            opts.tol
        )));
    }
    if let Some(s) = opts.shift {
        if !s.is_finite() {
            return Err(DecError::NonFinite {
                what: "shift",
                index: 0,
            });
        }
    }
    let empty = |shift| EigenPairs {
        values: Vec::new(),
        vectors: Mat::<T>::zeros(n, 0),
        residuals: Vec::new(),
        norm_a,
        shift,
        solves: 0,
        restarts: 0,
    };
    if k == 0 {
        return Ok(empty(None));
    }
    let defl = Deflation::new(&opts.deflate, &mass, n)?;
    let p = defl.len().min(k);
    let nev = k - p;
    let b = opts.block_size.unwrap_or(8).clamp(1, nev.max(1));
    let mmax = {
        let want = opts
            .basis_size
            .unwrap_or((3 * nev).max(nev + 4 * b))
            .max(nev + b);
        want.div_ceil(b) * b
    };
    let fits = n >= defl.len() + mmax + b + 2;
    let dense = match opts.method {
        EigenMethod::Dense => true,
        EigenMethod::Krylov => !fits,
        EigenMethod::Auto => n <= DENSE_BELOW || !fits,
    };
    let (x, shift, solves, restarts) = if dense {
        let (_, x) = dense_eigen(a, &mass)?;
        (x.get(.., 0..k).to_owned(), None, 0, 0)
    } else {
        let sigma = opts.shift.unwrap_or_else(|| default_shift(a, &mass));
        let mut x = Mat::<T>::zeros(n, p + nev);
        x.get_mut(.., 0..p).copy_from(defl.k.get(.., 0..p));
        let (mut solves, mut restarts) = (0, 0);
        if nev > 0 {
            let mut factor = factorize(&shifted(a, &mass, sigma)?)?;
            let ritz_tol = (opts.tol * 1e-2).clamp(1e-14, 1e-10);
            let res = krylov_schur(
                n,
                factor.as_mut(),
                &mass,
                &defl,
                nev,
                b,
                mmax,
                ritz_tol,
                opts.max_restarts,
                opts.seed,
            )?;
            x.get_mut(.., p..p + nev).copy_from(&res.x);
            solves = res.solves;
            restarts = res.restarts;
        }
        (x, Some(sigma), solves, restarts)
    };
    let (values, residuals, x) = finish(a, &mass, x, norm_a, opts.tol)?;
    // ascending order
    let mut order: Vec<usize> = (0..values.len()).collect();
    order.sort_by(|&i, &j| values[i].total_cmp(&values[j]));
    order.truncate(k);
    let vectors = Mat::<T>::from_fn(n, order.len(), |i, j| x[(i, order[j])]);
    Ok(EigenPairs {
        values: order.iter().map(|&i| values[i]).collect(),
        residuals: order.iter().map(|&i| residuals[i]).collect(),
        vectors,
        norm_a,
        shift,
        solves,
        restarts,
    })
}
