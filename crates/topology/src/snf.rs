//! Smith normal form of sparse integer matrices: sparse elimination on ±1 pivots, then a
//! dense Smith normal form of the block that is left.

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
type Column = Vec<(u32, i64)>;

/// The Smith normal form invariants of the `nrows × cols.len()` integer matrix whose column
/// `j` holds the (row, value) entries `cols[j]` (any order; repeated rows are summed).
///
/// Returns `None` if an intermediate entry overflows `i64` (checked arithmetic throughout,
/// nothing wraps).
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
    let mut cols: Vec<Column> = cols.into_iter().map(normalise).collect::<Option<_>>()?;
    let ncols = cols.len();
    let mut rows: Vec<Vec<u32>> = vec![Vec::new(); nrows];
    for (j, c) in cols.iter().enumerate() {
        for &(r, _) in c {
            assert!((r as usize) < nrows, "row index {r} out of range {nrows}");
            rows[r as usize].push(j as u32);
        }
    }
    let mut col_alive = vec![true; ncols];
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
            let updated = sub_scaled(&cols[j], &pivot, f, &mut rows, j as u32)?;
            cols[j] = updated;
            version[j] += 1;
            heap.push(Reverse((cols[j].len(), j, version[j])));
        }
        // row r is now zero outside column c: the pivot splits off as a 1×1 block
        rank += 1;
    }
    // the block without unit pivots
    let rest: Vec<usize> = (0..ncols)
        .filter(|&j| col_alive[j] && !cols[j].is_empty())
        .collect();
    let mut torsion = Vec::new();
    if !rest.is_empty() {
        let mut row_ids: Vec<u32> = rest
            .iter()
            .flat_map(|&j| cols[j].iter().map(|e| e.0))
            .collect();
        row_ids.sort_unstable();
        row_ids.dedup();
        let mut dense = vec![vec![0i64; rest.len()]; row_ids.len()];
        for (jj, &j) in rest.iter().enumerate() {
            for &(r, v) in &cols[j] {
                let ii = row_ids.binary_search(&r).expect("row listed");
                dense[ii][jj] = v;
            }
        }
        for d in dense_smith(dense)? {
            rank += 1;
            if d > 1 {
                torsion.push(d);
            }
        }
        torsion.sort_unstable();
    }
    Some(SmithForm { rank, torsion })
}

/// Sorts a column by row, sums repeated rows and drops zeros.
fn normalise(mut c: Column) -> Option<Column> {
    c.sort_unstable_by_key(|e| e.0);
    let mut out: Column = Vec::with_capacity(c.len());
    for (r, v) in c {
        match out.last_mut() {
            Some(last) if last.0 == r => last.1 = last.1.checked_add(v)?,
            _ => out.push((r, v)),
        }
    }
    out.retain(|e| e.1 != 0);
    Some(out)
}

/// x − f·y for sorted sparse columns, recording column `j` in the row lists of new entries.
fn sub_scaled(x: &Column, y: &Column, f: i64, rows: &mut [Vec<u32>], j: u32) -> Option<Column> {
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
            rows[rb as usize].push(j);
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

/// The non-zero invariant factors (absolute values, in divisibility order) of a dense
/// matrix, by the classical Smith normal form algorithm with checked arithmetic.
fn dense_smith(mut a: Vec<Vec<i64>>) -> Option<Vec<u64>> {
    let m = a.len();
    let n = a.first().map_or(0, Vec::len);
    let mut diag = Vec::new();
    for t in 0..m.min(n) {
        // the smallest non-zero entry of the remaining block as pivot
        let mut best: Option<(u64, usize, usize)> = None;
        for (i, row) in a.iter().enumerate().skip(t) {
            for (j, &v) in row.iter().enumerate().skip(t) {
                if v != 0 && best.is_none_or(|b| v.unsigned_abs() < b.0) {
                    best = Some((v.unsigned_abs(), i, j));
                }
            }
        }
        let Some((_, bi, bj)) = best else { break };
        a.swap(t, bi);
        for row in a.iter_mut() {
            row.swap(t, bj);
        }
        loop {
            // clear column t below the pivot (Euclid by row operations)
            for i in t + 1..m {
                while a[i][t] != 0 {
                    let q = a[i][t] / a[t][t];
                    for k in t..n {
                        a[i][k] = a[i][k].checked_sub(q.checked_mul(a[t][k])?)?;
                    }
                    if a[i][t] != 0 {
                        a.swap(i, t);
                    }
                }
            }
            // clear row t right of the pivot (column operations); a swap spoils column t
            let mut swapped = false;
            for j in t + 1..n {
                while a[t][j] != 0 {
                    let q = a[t][j] / a[t][t];
                    for row in a.iter_mut().skip(t) {
                        row[j] = row[j].checked_sub(q.checked_mul(row[t])?)?;
                    }
                    if a[t][j] != 0 {
                        for row in a.iter_mut().skip(t) {
                            row.swap(t, j);
                        }
                        swapped = true;
                    }
                }
            }
            if swapped {
                continue;
            }
            // the pivot must divide the whole remaining block
            let p = a[t][t];
            let bad = (t + 1..m).find(|&i| a[i][t + 1..].iter().any(|&v| v % p != 0));
            match bad {
                Some(i) => {
                    for k in t..n {
                        a[t][k] = a[t][k].checked_add(a[i][k])?;
                    }
                }
                None => break,
            }
        }
        diag.push(a[t][t].unsigned_abs());
    }
    Some(diag)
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

    #[test]
    fn overflow_is_reported() {
        assert!(smith_form(1, vec![vec![(0, i64::MAX), (0, 1)]]).is_none());
    }
}
