//! Smith normal form of sparse integer matrices: sparse elimination on ±1 pivots, then a
//! dense Smith normal form of the block that is left.

use num_bigint::BigInt;
use num_traits::{One, ToPrimitive, Zero};
use std::cmp::Reverse;
use std::collections::BinaryHeap;

/// The invariants of an integer matrix A under unimodular row and column operations: its
/// Smith normal form is diag(1, …, 1, t₁, …, tₘ, 0, …, 0) with t₁ | t₂ | … | tₘ.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct SmithForm {
    /// The rank of A (over Z, equal to that over Q): the number of non-zero invariant factors.
    pub rank: usize,
    /// The invariant factors greater than 1, t₁ | t₂ | … | tₘ, in increasing order.
    pub torsion: Vec<u64>,
}

/// A sparse column: (row, value) pairs sorted by row, no zero values.
pub(crate) type Column = Vec<(u32, i64)>;

/// The Smith normal form invariants of the `nrows × cols.len()` integer matrix whose column
/// `j` holds the (row, value) entries `cols[j]` (any order; repeated rows are summed).
///
/// The sparse unit-pivot stage runs in checked `i64`; the dense Smith normal form of the
/// block left runs in checked `i64` and, if that overflows, again over big integers
/// (`num_bigint::BigInt`). Returns `None` if the sparse stage overflows `i64` or an invariant
/// factor exceeds `u64` (nothing wraps).
///
/// # Panics
/// If a row index is `>= nrows`.
///
/// ```
/// use stokes_topology::smith_form;
/// // [[2, 0], [0, 3]] ~ diag(1, 6)
/// let s = smith_form(2, vec![vec![(0, 2)], vec![(1, 3)]]).unwrap();
/// assert_eq!((s.rank, s.torsion), (2, vec![6]));
/// ```
pub fn smith_form(nrows: usize, cols: Vec<Vec<(u32, i64)>>) -> Option<SmithForm> {
    let cols: Vec<Column> = cols.into_iter().map(normalise).collect::<Option<_>>()?;
    let e = eliminate::<false>(nrows, cols)?;
    let mut rank = e.rank;
    let mut torsion = Vec::new();
    if !e.rest.is_empty() {
        let (_, dense) = e.dense_block();
        let diag = match dense_snf::<i64>(&dense, false) {
            Some(s) => s.diag.iter().map(|d| d.unsigned_abs()).collect(),
            // the checked i64 stage overflowed: redo the dense block over the big integers
            None => {
                let s = dense_snf::<BigInt>(&widen(&dense), false)?;
                s.diag
                    .iter()
                    .map(|d| d.magnitude().to_u64())
                    .collect::<Option<Vec<u64>>>()?
            }
        };
        for d in diag {
            rank += 1;
            if d > 1 {
                torsion.push(d);
            }
        }
        torsion.sort_unstable();
    }
    Some(SmithForm { rank, torsion })
}

/// One column operation of the sparse elimination, recorded for the transformation matrix:
/// column `j` −= `f` · column `c` (V ← V·(I − f·e_c·e_jᵀ)).
#[derive(Clone, Copy, Debug)]
pub(crate) struct ColOp {
    /// The column changed.
    pub j: u32,
    /// The pivot column subtracted.
    pub c: u32,
    /// The factor.
    pub f: i64,
}

/// The state after sparse unit-pivot elimination of A by column operations A ← A·V.
pub(crate) struct Elimination {
    /// The number of unit pivots taken.
    pub rank: usize,
    /// `pivot_row[r]`: row r was a pivot row (it is zero in every other column of A·V).
    pub pivot_row: Vec<bool>,
    /// `pivot_col[c]`: column c was a pivot column.
    pub pivot_col: Vec<bool>,
    /// The columns of A·V (pivot columns emptied).
    pub cols: Vec<Column>,
    /// The non-pivot columns left non-zero: the block without unit pivots, in increasing
    /// order. Their entries lie in non-pivot rows only.
    pub rest: Vec<usize>,
    /// The column operations in the order applied (empty unless recorded).
    pub ops: Vec<ColOp>,
}

impl Elimination {
    /// The rows met by the `rest` columns (increasing) and the dense block they span:
    /// `dense[i][jj]` = entry of row `row_ids[i]` in column `rest[jj]`.
    pub fn dense_block(&self) -> (Vec<u32>, Vec<Vec<i64>>) {
        let mut row_ids: Vec<u32> = self
            .rest
            .iter()
            .flat_map(|&j| self.cols[j].iter().map(|e| e.0))
            .collect();
        row_ids.sort_unstable();
        row_ids.dedup();
        let mut dense = vec![vec![0i64; self.rest.len()]; row_ids.len()];
        for (jj, &j) in self.rest.iter().enumerate() {
            for &(r, v) in &self.cols[j] {
                if let Ok(ii) = row_ids.binary_search(&r) {
                    dense[ii][jj] = v;
                }
            }
        }
        (row_ids, dense)
    }
}

/// Sparse elimination on ±1 pivots (the sparsest column first, its unit entry in the
/// sparsest row), by integer column operations; with `RECORD`, the operations and the pivot
/// rows and columns are kept (without, `pivot_row`, `pivot_col` and `ops` are empty).
///
/// `cols` must be normalised (sorted by row, no zeros, rows `< nrows`). Returns `None` if an
/// entry overflows `i64`.
///
/// # Panics
/// If a row index is `>= nrows`.
pub(crate) fn eliminate<const RECORD: bool>(
    nrows: usize,
    mut cols: Vec<Column>,
) -> Option<Elimination> {
    let ncols = cols.len();
    let mut rows: Vec<Vec<u32>> = vec![Vec::new(); nrows];
    for (j, c) in cols.iter().enumerate() {
        for &(r, _) in c {
            assert!((r as usize) < nrows, "row index {r} out of range {nrows}");
            rows[r as usize].push(j as u32);
        }
    }
    let mut col_alive = vec![true; ncols];
    // the bookkeeping for the transformations only where asked for (a constant: the fast
    // path of `homology` carries none of it)
    let mut pivot_col = vec![false; if RECORD { ncols } else { 0 }];
    let mut pivot_row = vec![false; if RECORD { nrows } else { 0 }];
    let mut ops = Vec::new();
    let mut version = vec![0u32; ncols];
    let mut heap: BinaryHeap<Reverse<(usize, usize, u32)>> =
        (0..ncols).map(|j| Reverse((cols[j].len(), j, 0))).collect();
    let mut rank = 0usize;
    while let Some(Reverse((_, c, ver))) = heap.pop() {
        if !col_alive[c] || ver != version[c] {
            continue;
        }
        if cols[c].is_empty() {
            col_alive[c] = false;
            continue;
        }
        // the unit entry of this (sparsest) column in the sparsest row
        let mut best: Option<(usize, u32, i64)> = None;
        for &(r, v) in &cols[c] {
            if v.unsigned_abs() == 1 {
                let cnt = rows[r as usize].len();
                if best.is_none_or(|b| cnt < b.0) {
                    best = Some((cnt, r, v));
                }
            }
        }
        // no unit entry: left for the dense phase unless a later update changes the column
        let Some((_, r, p)) = best else { continue };
        let mut others = std::mem::take(&mut rows[r as usize]);
        others.sort_unstable();
        others.dedup();
        let pivot = std::mem::take(&mut cols[c]);
        col_alive[c] = false;
        if RECORD {
            pivot_col[c] = true;
            pivot_row[r as usize] = true;
        }
        for &j in &others {
            let j = j as usize;
            if !col_alive[j] {
                continue;
            }
            let Ok(pos) = cols[j].binary_search_by_key(&r, |e| e.0) else {
                continue;
            };
            // column j −= (a·p)·pivot clears row r, since p² = 1
            let f = cols[j][pos].1.checked_mul(p)?;
            let updated = sub_scaled(&cols[j], &pivot, f, |row| rows[row as usize].push(j as u32))?;
            cols[j] = updated;
            if RECORD {
                ops.push(ColOp {
                    j: j as u32,
                    c: c as u32,
                    f,
                });
            }
            version[j] += 1;
            heap.push(Reverse((cols[j].len(), j, version[j])));
        }
        // row r is now zero outside column c: the pivot splits off as a 1×1 block
        rank += 1;
    }
    let rest: Vec<usize> = (0..ncols)
        .filter(|&j| col_alive[j] && !cols[j].is_empty())
        .collect();
    Some(Elimination {
        rank,
        pivot_row,
        pivot_col,
        cols,
        rest,
        ops,
    })
}

/// The `i64` matrix as big integers.
pub(crate) fn widen(a: &[Vec<i64>]) -> Vec<Vec<BigInt>> {
    a.iter()
        .map(|r| r.iter().map(|&v| BigInt::from(v)).collect())
        .collect()
}

/// Sorts a sparse vector (a column by row, a chain by cell) by index, sums repeated indices
/// (checked: `None` on overflow) and drops zeros.
pub(crate) fn normalise<I: Copy + Ord>(mut c: Vec<(I, i64)>) -> Option<Vec<(I, i64)>> {
    c.sort_unstable_by_key(|e| e.0);
    let mut out: Vec<(I, i64)> = Vec::with_capacity(c.len());
    for (r, v) in c {
        match out.last_mut() {
            Some(last) if last.0 == r => last.1 = last.1.checked_add(v)?,
            _ => out.push((r, v)),
        }
    }
    out.retain(|e| e.1 != 0);
    Some(out)
}

/// x − f·y for sparse vectors sorted by index (checked: `None` on overflow), calling
/// `new_entry(i)` for every index i that is in y but not in x.
pub(crate) fn sub_scaled(
    x: &[(u32, i64)],
    y: &[(u32, i64)],
    f: i64,
    mut new_entry: impl FnMut(u32),
) -> Option<Column> {
    let mut out = Vec::with_capacity(x.len() + y.len());
    let (mut a, mut b) = (0, 0);
    while a < x.len() || b < y.len() {
        let ra = x.get(a).map_or(u32::MAX, |e| e.0);
        let rb = y.get(b).map_or(u32::MAX, |e| e.0);
        if ra < rb {
            out.push(x[a]);
            a += 1;
        } else if rb < ra {
            let v = y[b].1.checked_mul(f)?.checked_neg()?;
            out.push((rb, v));
            new_entry(rb);
            b += 1;
        } else {
            let v = x[a].1.checked_sub(y[b].1.checked_mul(f)?)?;
            if v != 0 {
                out.push((ra, v));
            }
            a += 1;
            b += 1;
        }
    }
    Some(out)
}

/// The integers the dense Smith normal form runs on: checked `i64` (every operation returns
/// `None` on overflow) and `BigInt` (never fails).
pub(crate) trait SnfInt: Clone + PartialEq + std::fmt::Debug {
    /// 0.
    fn zero() -> Self;
    /// 1.
    fn one() -> Self;
    /// True when 0.
    fn is_zero(&self) -> bool;
    /// |self| < |other|.
    fn abs_lt(&self, other: &Self) -> bool;
    /// The quotient of the division truncated toward zero (`d ≠ 0`).
    fn quot(&self, d: &Self) -> Option<Self>;
    /// self − q·b.
    fn sub_mul(&self, q: &Self, b: &Self) -> Option<Self>;
    /// True when `d` divides self (`d ≠ 0`).
    fn divisible_by(&self, d: &Self) -> bool;
}

impl SnfInt for i64 {
    fn zero() -> Self {
        0
    }
    fn one() -> Self {
        1
    }
    fn is_zero(&self) -> bool {
        *self == 0
    }
    fn abs_lt(&self, other: &Self) -> bool {
        self.unsigned_abs() < other.unsigned_abs()
    }
    fn quot(&self, d: &Self) -> Option<Self> {
        self.checked_div(*d)
    }
    fn sub_mul(&self, q: &Self, b: &Self) -> Option<Self> {
        self.checked_sub(q.checked_mul(*b)?)
    }
    fn divisible_by(&self, d: &Self) -> bool {
        // i64::MIN % −1 overflows in Rust; everything is divisible by ±1
        d.unsigned_abs() == 1 || self % d == 0
    }
}

impl SnfInt for BigInt {
    fn zero() -> Self {
        <BigInt as Zero>::zero()
    }
    fn one() -> Self {
        <BigInt as One>::one()
    }
    fn is_zero(&self) -> bool {
        Zero::is_zero(self)
    }
    fn abs_lt(&self, other: &Self) -> bool {
        self.magnitude() < other.magnitude()
    }
    fn quot(&self, d: &Self) -> Option<Self> {
        Some(self / d)
    }
    fn sub_mul(&self, q: &Self, b: &Self) -> Option<Self> {
        Some(self - q * b)
    }
    fn divisible_by(&self, d: &Self) -> bool {
        Zero::is_zero(&(self % d))
    }
}

/// The Smith normal form P·A·Q = D of a dense m × n matrix, with the transformations when
/// asked for.
#[derive(Clone, Debug)]
pub(crate) struct DenseSnf<T> {
    /// The non-zero diagonal entries d₀, d₁, … of D (signed; |d₀| divides |d₁| divides …).
    pub diag: Vec<T>,
    /// The m columns of P⁻¹ when tracked (sparse: (row, value), increasing row, no zeros),
    /// else empty.
    pub pinv: Vec<SparseCol<T>>,
    /// The n columns of Q when tracked (sparse, as `pinv`), else empty.
    pub q: Vec<SparseCol<T>>,
}

/// A sparse column of a transformation matrix: (index, value), increasing index, no zeros.
pub(crate) type SparseCol<T> = Vec<(u32, T)>;

/// The identity as `n` sparse columns.
fn identity<T: SnfInt>(n: usize) -> Vec<SparseCol<T>> {
    (0..n).map(|j| vec![(j as u32, T::one())]).collect()
}

/// `x −= q·y` entrywise.
fn axpy<T: SnfInt>(x: &mut [T], q: &T, y: &[T]) -> Option<()> {
    for (a, b) in x.iter_mut().zip(y) {
        if !b.is_zero() {
            *a = a.sub_mul(q, b)?;
        }
    }
    Some(())
}

/// `v[i] −= q·v[t]` on a list of sparse columns (`i ≠ t`).
fn col_sub<T: SnfInt>(v: &mut [SparseCol<T>], i: usize, q: &T, t: usize) -> Option<()> {
    let (x, y) = (&v[i], &v[t]);
    let mut out = Vec::with_capacity(x.len() + y.len());
    let (mut a, mut b) = (0, 0);
    while a < x.len() || b < y.len() {
        let ia = x.get(a).map_or(u32::MAX, |e| e.0);
        let ib = y.get(b).map_or(u32::MAX, |e| e.0);
        if ia < ib {
            out.push(x[a].clone());
            a += 1;
        } else if ib < ia {
            out.push((ib, T::zero().sub_mul(q, &y[b].1)?));
            b += 1;
        } else {
            let val = x[a].1.sub_mul(q, &y[b].1)?;
            if !val.is_zero() {
                out.push((ia, val));
            }
            a += 1;
            b += 1;
        }
    }
    v[i] = out;
    Some(())
}

/// The Smith normal form of a dense matrix (rows `a[i]`), by the classical algorithm: the
/// smallest non-zero entry of the remaining block as pivot, Euclid by row and column
/// operations until the pivot row and column are clear, and a row addition whenever the
/// pivot does not divide the rest of the block. Cost O(m·n·min(m, n)) operations times the
/// Euclid steps; with `track`, P⁻¹ and Q are updated alongside (P⁻¹ by the inverse
/// operations on its columns: row i −= q·row t ↦ column t of P⁻¹ += q·column i).
///
/// Returns `None` when an operation fails (an `i64` overflow).
pub(crate) fn dense_snf<T: SnfInt>(a: &[Vec<T>], track: bool) -> Option<DenseSnf<T>> {
    let mut a = a.to_vec();
    let m = a.len();
    let n = a.first().map_or(0, Vec::len);
    let mut pinv: Vec<SparseCol<T>> = if track { identity(m) } else { Vec::new() };
    let mut qm: Vec<SparseCol<T>> = if track { identity(n) } else { Vec::new() };
    let mut diag = Vec::new();
    for t in 0..m.min(n) {
        // the smallest non-zero entry of the remaining block as pivot
        let mut best: Option<(usize, usize)> = None;
        for (i, row) in a.iter().enumerate().skip(t) {
            for (j, v) in row.iter().enumerate().skip(t) {
                if !v.is_zero() && best.is_none_or(|(bi, bj)| v.abs_lt(&a[bi][bj])) {
                    best = Some((i, j));
                }
            }
        }
        let Some((bi, bj)) = best else { break };
        a.swap(t, bi);
        for row in a.iter_mut() {
            row.swap(t, bj);
        }
        if track {
            pinv.swap(t, bi);
            qm.swap(t, bj);
        }
        loop {
            // clear column t below the pivot (Euclid by row operations)
            for i in t + 1..m {
                while !a[i][t].is_zero() {
                    let q = a[i][t].quot(&a[t][t])?;
                    if !q.is_zero() {
                        let (lo, hi) = a.split_at_mut(i);
                        axpy(&mut hi[0][t..], &q, &lo[t][t..])?;
                        if track {
                            // row i −= q·row t: column t of P⁻¹ += q·column i
                            let neg = T::zero().sub_mul(&T::one(), &q)?;
                            col_sub(&mut pinv, t, &neg, i)?;
                        }
                    }
                    if !a[i][t].is_zero() {
                        a.swap(i, t);
                        if track {
                            pinv.swap(i, t);
                        }
                    }
                }
            }
            // clear row t right of the pivot (column operations); a swap spoils column t
            let mut swapped = false;
            for j in t + 1..n {
                while !a[t][j].is_zero() {
                    let q = a[t][j].quot(&a[t][t])?;
                    if !q.is_zero() {
                        for row in a.iter_mut().skip(t) {
                            if !row[t].is_zero() {
                                row[j] = row[j].sub_mul(&q, &row[t])?;
                            }
                        }
                        if track {
                            col_sub(&mut qm, j, &q, t)?;
                        }
                    }
                    if !a[t][j].is_zero() {
                        for row in a.iter_mut().skip(t) {
                            row.swap(t, j);
                        }
                        if track {
                            qm.swap(t, j);
                        }
                        swapped = true;
                    }
                }
            }
            if swapped {
                continue;
            }
            // the pivot must divide the whole remaining block
            let p = a[t][t].clone();
            let bad = (t + 1..m).find(|&i| a[i][t + 1..].iter().any(|v| !v.divisible_by(&p)));
            match bad {
                Some(i) => {
                    // row t += row i: column i of P⁻¹ −= column t
                    let (lo, hi) = a.split_at_mut(i);
                    let neg = T::zero().sub_mul(&T::one(), &T::one())?;
                    axpy(&mut lo[t][t..], &neg, &hi[0][t..])?;
                    if track {
                        col_sub(&mut pinv, i, &T::one(), t)?;
                    }
                }
                None => break,
            }
        }
        diag.push(a[t][t].clone());
    }
    Some(DenseSnf { diag, pinv, q: qm })
}

/// [`dense_snf`] with transformations on an `i64` matrix: in checked `i64` first and, on
/// overflow, over big integers, converted back; `None` when an entry of D, P⁻¹ or Q does not
/// fit `i64`.
pub(crate) fn dense_snf_tracked(a: &[Vec<i64>]) -> Option<DenseSnf<i64>> {
    if let Some(s) = dense_snf::<i64>(a, true) {
        return Some(s);
    }
    let s = dense_snf::<BigInt>(&widen(a), true)?;
    let narrow = |v: &SparseCol<BigInt>| {
        v.iter()
            .map(|(i, x)| Some((*i, x.to_i64()?)))
            .collect::<Option<Vec<_>>>()
    };
    Some(DenseSnf {
        diag: s
            .diag
            .iter()
            .map(ToPrimitive::to_i64)
            .collect::<Option<_>>()?,
        pinv: s.pinv.iter().map(&narrow).collect::<Option<_>>()?,
        q: s.q.iter().map(&narrow).collect::<Option<_>>()?,
    })
}

/// The invariant factors (absolute values, in divisibility order) of a dense `i64` matrix
/// by the checked `i64` Smith normal form alone; `None` on overflow. For tests of the
/// big-integer fallback; not a stable API.
#[doc(hidden)]
pub fn dense_invariant_factors_i64(a: &[Vec<i64>]) -> Option<Vec<u64>> {
    let s = dense_snf::<i64>(a, false)?;
    Some(s.diag.iter().map(|d| d.unsigned_abs()).collect())
}

/// The invariant factors (absolute values, in divisibility order) of a dense `i64` matrix
/// by the big-integer Smith normal form (the fallback stage; never overflows). For tests;
/// not a stable API.
#[doc(hidden)]
pub fn dense_invariant_factors_bigint(a: &[Vec<i64>]) -> Vec<num_bigint::BigUint> {
    dense_snf::<BigInt>(&widen(a), false)
        .map(|s| s.diag.iter().map(|d| d.magnitude().clone()).collect())
        .unwrap_or_default()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn dense(m: &[&[i64]]) -> SmithForm {
        let nrows = m.len();
        let ncols = m[0].len();
        let cols = (0..ncols)
            .map(|j| (0..nrows).map(|i| (i as u32, m[i][j])).collect())
            .collect();
        smith_form(nrows, cols).unwrap()
    }

    #[test]
    fn small_matrices() {
        assert_eq!(dense(&[&[2, 0], &[0, 3]]).torsion, vec![6]);
        assert_eq!(dense(&[&[2, 4], &[6, 8]]).torsion, vec![2, 4]);
        let s = dense(&[&[2, 4, 4], &[-6, 6, 12], &[10, -4, -16]]);
        assert_eq!((s.rank, s.torsion), (3, vec![2, 6, 12]));
        let s = dense(&[&[1, 2], &[2, 4]]);
        assert_eq!((s.rank, s.torsion), (1, vec![]));
        let s = dense(&[&[0, 0], &[0, 0]]);
        assert_eq!((s.rank, s.torsion), (0, vec![]));
    }

    /// A·Q = P⁻¹·D exactly (over the big integers), |dᵢ| | |dᵢ₊₁|, and Q, P⁻¹ unimodular
    /// (det ±1, by fraction-free elimination over the big integers).
    fn check_transforms(a: &[Vec<i64>], s: &DenseSnf<BigInt>) {
        let m = a.len();
        let n = a[0].len();
        let dense = |cols: &[SparseCol<BigInt>], len: usize| -> Vec<Vec<BigInt>> {
            cols.iter()
                .map(|c| {
                    let mut v = vec![<BigInt as Zero>::zero(); len];
                    for (i, x) in c {
                        v[*i as usize] = x.clone();
                    }
                    v
                })
                .collect()
        };
        let q = dense(&s.q, n); // q[j] = column j
        let pinv = dense(&s.pinv, m);
        for j in 0..n {
            for i in 0..m {
                let aq: BigInt = (0..n).map(|k| BigInt::from(a[i][k]) * &q[j][k]).sum();
                let pd = if j < s.diag.len() {
                    &pinv[j][i] * &s.diag[j]
                } else {
                    <BigInt as Zero>::zero()
                };
                assert_eq!(aq, pd, "entry ({i}, {j})");
            }
        }
        for w in s.diag.windows(2) {
            assert!(Zero::is_zero(&(&w[1] % &w[0])));
        }
        for (mat, len) in [(q, n), (pinv, m)] {
            assert_eq!(det(mat, len).magnitude().to_u64(), Some(1));
        }
    }

    /// The determinant by Bareiss fraction-free elimination.
    fn det(mut a: Vec<Vec<BigInt>>, n: usize) -> BigInt {
        let mut sign = <BigInt as One>::one();
        let mut prev = <BigInt as One>::one();
        for k in 0..n {
            let Some(p) = (k..n).find(|&i| !Zero::is_zero(&a[i][k])) else {
                return <BigInt as Zero>::zero();
            };
            if p != k {
                a.swap(p, k);
                sign = -sign;
            }
            for i in k + 1..n {
                for j in k + 1..n {
                    a[i][j] = (&a[i][j] * &a[k][k] - &a[i][k] * &a[k][j]) / &prev;
                }
            }
            prev = a[k][k].clone();
        }
        sign * &a[n - 1][n - 1]
    }

    #[test]
    fn transformations_are_exact() {
        let cases: Vec<Vec<Vec<i64>>> = vec![
            vec![vec![2, 4, 4], vec![-6, 6, 12], vec![10, -4, -16]],
            vec![vec![2, 0], vec![0, 3], vec![4, 6]],
            vec![vec![0, 0, 0]],
            vec![vec![6, 10, 15, 4]],
            // the Euclid steps overflow i64 here (see tests/chains.rs)
            vec![
                vec![-271_872, -1_975_092, 1_073_480],
                vec![1_219_671, -371_098, -1_406_304],
                vec![-3_663_540, 1_159_452, -5_858_604],
            ],
        ];
        for a in &cases {
            let big = dense_snf::<BigInt>(&widen(a), true).unwrap();
            check_transforms(a, &big);
            if let Some(small) = dense_snf::<i64>(a, true) {
                // the same operations: the same result, converted
                let w = |c: &SparseCol<i64>| c.iter().map(|&(i, x)| (i, BigInt::from(x))).collect();
                let conv = DenseSnf {
                    diag: small.diag.iter().map(|&d| BigInt::from(d)).collect(),
                    pinv: small.pinv.iter().map(w).collect(),
                    q: small.q.iter().map(w).collect(),
                };
                assert_eq!(conv.diag, big.diag);
                check_transforms(a, &conv);
            }
        }
        assert!(dense_snf::<i64>(&cases[4], true).is_none());
    }

    #[test]
    fn overflow_is_reported() {
        assert!(smith_form(1, vec![vec![(0, i64::MAX), (0, 1)]]).is_none());
    }
}
