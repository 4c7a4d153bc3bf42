//! The weighted graph Laplacian d₀ᵀ diag(w) d₀ from an edge list, in O(#edges): the fast
//! route of [`Calculus::laplacian`](crate::Calculus::laplacian) for every dual and complex
//! (re-exported as `cotan::laplacian_from_edge_weights`).

use faer::sparse::{SparseColMat, SymbolicSparseColMat};
use stokes_complex::ComplexError;

use crate::DecError;

/// The weighted graph Laplacian `L = d₀ᵀ diag(w) d₀` of edges with endpoints `edges[e]` and
/// weights `weights[e]`, in `O(#edges + n_vertices)` plus a sort of each column: `L_ab =
/// −Σ w_e` over the edges joining `a ≠ b` (multi-edges summed), `L_aa = Σ w_e` over the edges
/// at `a`. With `w = ⋆₁` (any dual) it is the bare Laplacian of
/// [`Calculus::laplacian`](crate::Calculus::laplacian), and with the circumcentric ⋆₁ of a
/// triangle mesh the cotangent Laplacian of [`assemble`](crate::cotan::assemble). Every vertex gets a diagonal entry
/// (0 if no edge touches it); an edge whose two ends agree (a loop) contributes nothing.
///
/// # Errors
/// [`DecError::LengthMismatch`] unless there is one weight per edge;
/// [`DecError::Complex`] with [`ComplexError::IndexOutOfRange`] for an endpoint
/// `≥ n_vertices` (naming the edge).
pub fn laplacian_from_edge_weights(
    n_vertices: usize,
    edges: &[[u32; 2]],
    weights: &[f64],
) -> Result<SparseColMat<usize, f64>, DecError> {
    if weights.len() != edges.len() {
        return Err(DecError::LengthMismatch {
            what: "edge weights",
            expected: edges.len(),
            got: weights.len(),
        });
    }
    let n = n_vertices;
    let mut count = vec![1usize; n]; // the diagonal
    for (e, &[a, b]) in edges.iter().enumerate() {
        for v in [a, b] {
            if v as usize >= n {
                return Err(ComplexError::IndexOutOfRange {
                    cell: e,
                    vertex: u64::from(v),
                    n_vertices: n,
                }
                .into());
            }
        }
        if a != b {
            count[a as usize] += 1;
            count[b as usize] += 1;
        }
    }
    let mut start = Vec::with_capacity(n + 1);
    start.push(0);
    for c in &count {
        start.push(start.last().copied().unwrap_or(0) + c);
    }
    let mut fill = start[..n].to_vec();
    let mut entries = vec![(0usize, 0f64); start[n]];
    for v in 0..n {
        entries[fill[v]] = (v, 0.0);
        fill[v] += 1;
    }
    for (&[a, b], &w) in edges.iter().zip(weights) {
        if a == b {
            continue;
        }
        let (a, b) = (a as usize, b as usize);
        entries[fill[a]] = (b, -w);
        fill[a] += 1;
        entries[fill[b]] = (a, -w);
        fill[b] += 1;
        // the diagonal sits first in its column
        entries[start[a]].1 += w;
        entries[start[b]].1 += w;
    }
    let mut col_ptr = Vec::with_capacity(n + 1);
    let mut rows = Vec::with_capacity(start[n]);
    let mut vals = Vec::with_capacity(start[n]);
    col_ptr.push(0);
    for c in 0..n {
        let column = &mut entries[start[c]..start[c + 1]];
        column.sort_unstable_by_key(|x| x.0);
        for &(r, w) in column.iter() {
            if rows.len() > col_ptr[c] && rows.last() == Some(&r) {
                if let Some(x) = vals.last_mut() {
                    *x += w;
                }
            } else {
                rows.push(r);
                vals.push(w);
            }
        }
        col_ptr.push(rows.len());
    }
    let sym = SymbolicSparseColMat::new_checked(n, n, col_ptr, None, rows);
    Ok(SparseColMat::new(sym, vals))
}
