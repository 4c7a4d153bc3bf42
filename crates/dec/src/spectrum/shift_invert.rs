//! The operators of shift-invert: the mass in the scalar type, `A − σM`, and its factorisation.

use super::*;

// ---------------------------------------------------------------------------------------------
// Operators

/// `M` in the scalar type of the problem.
pub(super) enum MassOp<T> {
    Diag(Vec<f64>),
    Sparse(SparseColMat<usize, T>),
}

impl<T: Scalar> MassOp<T> {
    pub(super) fn new(m: &MassMatrix) -> Result<Self, DecError> {
        match m {
            MassMatrix::Diagonal(d) => {
                if let Some(i) = d.iter().position(|&x| !(x > 0.0 && x.is_finite())) {
                    return Err(if d[i].is_finite() {
                        DecError::NotPositiveDefinite {
                            pivot: i,
                            n: d.len(),
                        }
                    } else {
                        DecError::NonFinite {
                            what: "mass matrix",
                            index: i,
                        }
                    });
                }
                Ok(MassOp::Diag(d.clone()))
            }
            MassMatrix::Sparse(s) => {
                hermitian_norm(s.as_ref(), "mass matrix")?;
                let n = s.nrows();
                let diag = sparse_diagonal(s.as_ref());
                if let Some(i) = diag.iter().position(|&x| !(x > 0.0)) {
                    return Err(DecError::NotPositiveDefinite { pivot: i, n });
                }
                let sym = s.symbolic().to_owned().map_err(la)?;
                let vals = s.val().iter().map(|&x| T::from_re(x)).collect();
                Ok(MassOp::Sparse(SparseColMat::new(sym, vals)))
            }
        }
    }

    pub(super) fn diagonal(&self) -> Vec<f64> {
        match self {
            MassOp::Diag(d) => d.clone(),
            MassOp::Sparse(s) => sparse_diagonal(s.as_ref()),
        }
    }

    /// out = M x.
    pub(super) fn apply(&self, x: MatRef<'_, T>, mut out: MatMut<'_, T>) {
        match self {
            MassOp::Diag(d) => {
                for j in 0..x.ncols() {
                    let xs = col(x, j);
                    let os = out
                        .rb_mut()
                        .col_mut(j)
                        .try_as_col_major_mut()
                        .expect("contiguous")
                        .as_slice_mut();
                    for ((o, &xi), &di) in os.iter_mut().zip(xs).zip(d) {
                        *o = T::from_re(di) * xi;
                    }
                }
            }
            MassOp::Sparse(s) => {
                sparse_dense_matmul(out, Accum::Replace, s.as_ref(), x, one(), par());
            }
        }
    }

    pub(super) fn apply_owned(&self, x: MatRef<'_, T>) -> Mat<T> {
        let mut out = Mat::<T>::zeros(x.nrows(), x.ncols());
        self.apply(x, out.as_mut());
        out
    }
}

/// The diagonal entries of a square sparse matrix (real parts).
pub(super) fn sparse_diagonal<T: Scalar>(a: SparseColMatRef<'_, usize, T>) -> Vec<f64> {
    let (cp, ri, v) = (a.symbolic().col_ptr(), a.symbolic().row_idx(), a.val());
    (0..a.ncols())
        .map(|j| {
            (cp[j]..cp[j + 1])
                .filter(|&p| ri[p] == j)
                .map(|p| v[p].re())
                .sum()
        })
        .collect()
}

/// Checks that `a` is square, finite and Hermitian (both triangles stored) and returns
/// `‖a‖∞`, its largest absolute row sum.
pub(super) fn hermitian_norm<T: Scalar>(
    a: SparseColMatRef<'_, usize, T>,
    what: &'static str,
) -> Result<f64, DecError> {
    let n = a.nrows();
    if a.ncols() != n {
        return Err(DecError::LengthMismatch {
            what: "matrix columns (the matrix must be square)",
            expected: n,
            got: a.ncols(),
        });
    }
    let (cp, ri, v) = (a.symbolic().col_ptr(), a.symbolic().row_idx(), a.val());
    let nnz = cp[n];
    if let Some(index) = v[..nnz].iter().position(|x| !x.is_finite_value()) {
        return Err(DecError::NonFinite { what, index });
    }
    let mut rows = vec![0.0f64; n];
    let mut max_abs = 0.0f64;
    for p in 0..nnz {
        let x = v[p].abs_sq().sqrt();
        rows[ri[p]] += x;
        max_abs = max_abs.max(x);
    }
    let lookup = |i: usize, j: usize| -> T {
        // entry (i, j): row i of column j
        let (s, e) = (cp[j], cp[j + 1]);
        let r = &ri[s..e];
        let mut acc = T::from_re(0.0);
        for (q, &row) in r.iter().enumerate() {
            if row == i {
                acc += v[s + q];
            }
        }
        acc
    };
    let tol = 1e-10 * max_abs;
    for j in 0..n {
        for p in cp[j]..cp[j + 1] {
            let i = ri[p];
            if i < j {
                continue;
            }
            // sum duplicates of (i, j) once, at their first occurrence
            if (cp[j]..p).any(|q| ri[q] == i) {
                continue;
            }
            let aij = lookup(i, j);
            let aji = lookup(j, i);
            let diff = (aij - aji.conjugate()).abs_sq().sqrt();
            if diff > tol {
                return Err(DecError::LinearAlgebra(format!(
                    "{what} is not {}: entries ({i}, {j}) and ({j}, {i}) differ by {diff:e} \
                     (both triangles must be stored)",
                    if T::IS_REAL { "symmetric" } else { "Hermitian" }
                )));
            }
        }
    }
    Ok(rows.into_iter().fold(0.0, f64::max))
}

/// `A − σM`, sorted, as a new matrix.
pub(super) fn shifted<T: Scalar>(
    a: &SparseColMat<usize, T>,
    m: &MassOp<T>,
    sigma: f64,
) -> Result<SparseColMat<usize, T>, DecError> {
    let n = a.nrows();
    let (cp, ri, v) = (a.symbolic().col_ptr(), a.symbolic().row_idx(), a.val());
    if let MassOp::Diag(d) = m {
        // fast path: every diagonal entry stored exactly once
        let mut pos = Vec::with_capacity(n);
        for j in 0..n {
            let mut diag = (cp[j]..cp[j + 1]).filter(|&p| ri[p] == j);
            match (diag.next(), diag.next()) {
                (Some(p), None) => pos.push(p),
                _ => break,
            }
        }
        if pos.len() == n {
            let mut out = a.clone();
            let vals = out.val_mut();
            for (j, &p) in pos.iter().enumerate() {
                vals[p] -= T::from_re(sigma * d[j]);
            }
            return Ok(out);
        }
    }
    let mut t = Vec::with_capacity(cp[n] + n);
    for j in 0..n {
        for p in cp[j]..cp[j + 1] {
            t.push(Triplet {
                row: ri[p],
                col: j,
                val: v[p],
            });
        }
    }
    match m {
        MassOp::Diag(d) => {
            for (j, &dj) in d.iter().enumerate() {
                t.push(Triplet {
                    row: j,
                    col: j,
                    val: T::from_re(-sigma * dj),
                });
            }
        }
        MassOp::Sparse(s) => {
            let (mp, mr, mv) = (s.symbolic().col_ptr(), s.symbolic().row_idx(), s.val());
            for j in 0..n {
                for p in mp[j]..mp[j + 1] {
                    t.push(Triplet {
                        row: mr[p],
                        col: j,
                        val: T::from_re(-sigma) * mv[p],
                    });
                }
            }
        }
    }
    SparseColMat::try_new_from_triplets(n, n, &t).map_err(la)
}

/// Solves with the factored `A − σM`, several right-hand sides at once, in place.
pub(super) trait Factor<T> {
    fn solve(&mut self, x: MatMut<'_, T>) -> Result<(), DecError>;
}

impl Factor<f64> for SpdSolver {
    fn solve(&mut self, x: MatMut<'_, f64>) -> Result<(), DecError> {
        self.solve_many(x)
    }
}

/// A sparse Cholesky factorisation of a complex Hermitian positive definite matrix (faer's
/// supernodal LLᴴ, AMD ordering; only the lower triangle is read).
pub(super) struct HermitianCholesky {
    symbolic: SymbolicCholesky<usize>,
    values: Vec<c64>,
    mem: MemBuffer,
    cols: usize,
}

impl HermitianCholesky {
    pub(super) fn new(a: &SparseColMat<usize, c64>) -> Result<Self, DecError> {
        let n = a.nrows();
        let symbolic = factorize_symbolic_cholesky(
            a.symbolic(),
            Side::Lower,
            SymmetricOrdering::Amd,
            CholeskySymbolicParams::default(),
        )
        .map_err(la)?;
        let mut values = vec![c64::new(0.0, 0.0); symbolic.len_val()];
        let mut fmem = MemBuffer::try_new(
            symbolic.factorize_numeric_llt_scratch::<c64>(par(), Default::default()),
        )
        .map_err(|_| DecError::LinearAlgebra("out of memory".into()))?;
        symbolic
            .factorize_numeric_llt(
                &mut values,
                a.as_ref(),
                Side::Lower,
                LltRegularization::default(),
                par(),
                MemStack::new(&mut fmem),
                Default::default(),
            )
            .map_err(|e| match e {
                LltError::NonPositivePivot { index } => {
                    DecError::NotPositiveDefinite { pivot: index, n }
                }
            })?;
        let mem = MemBuffer::try_new(symbolic.solve_in_place_scratch::<c64>(1, par()))
            .map_err(|_| DecError::LinearAlgebra("out of memory".into()))?;
        Ok(HermitianCholesky {
            symbolic,
            values,
            mem,
            cols: 1,
        })
    }
}

impl Factor<c64> for HermitianCholesky {
    fn solve(&mut self, mut x: MatMut<'_, c64>) -> Result<(), DecError> {
        if x.ncols() > self.cols {
            self.mem = MemBuffer::try_new(
                self.symbolic
                    .solve_in_place_scratch::<c64>(x.ncols(), par()),
            )
            .map_err(|_| DecError::LinearAlgebra("out of memory".into()))?;
            self.cols = x.ncols();
        }
        LltRef::new(&self.symbolic, &self.values).solve_in_place_with_conj(
            Conj::No,
            x.rb_mut(),
            par(),
            MemStack::new(&mut self.mem),
        );
        for j in 0..x.ncols() {
            if let Some(i) = (0..x.nrows()).find(|&i| !x[(i, j)].is_finite_value()) {
                return Err(DecError::NonFinite {
                    what: "solution",
                    index: i + x.nrows() * j,
                });
            }
        }
        Ok(())
    }
}

pub(super) fn real_factor(a: &SparseColMat<usize, f64>) -> Result<Box<dyn Factor<f64>>, DecError> {
    Ok(Box::new(SpdSolver::new(a)?))
}

pub(super) fn complex_factor(
    a: &SparseColMat<usize, c64>,
) -> Result<Box<dyn Factor<c64>>, DecError> {
    Ok(Box::new(HermitianCholesky::new(a)?))
}
