//! Fill-reducing orderings for sparse Cholesky: a pure-Rust nested dissection.
//!
//! [`nested_dissection`] orders the vertices of the graph of a symmetric sparse matrix (an
//! edge `i — j` for every off-diagonal entry `a_ij ≠ 0` of either triangle) by recursive
//! bisection with level-set vertex separators (George 1973, "Nested dissection of a regular
//! finite element mesh"; George & Liu 1981, *Computer Solution of Large Sparse Positive
//! Definite Systems*, ch. 8): for each connected piece, a pseudo-peripheral root by repeated
//! breadth-first search (Gibbs–Poole–Stockmeyer), its BFS level sets, and the thinnest level
//! near the middle (the one that best balances the two sides) as the separator; the two sides
//! are ordered first, recursively, and the separator last. Pieces of at most [`LEAF_SIZE`]
//! vertices are numbered in reverse Cuthill–McKee order. On planar meshes of `n` vertices
//! the separators have `O(√n)` vertices, so the Cholesky factor has `O(n log n)` entries
//! instead of AMD's larger constant on long, periodic meshes (tori, cylinders).
//!
//! The recursion is an explicit stack; the cost is `O(nnz(A) · depth)` with depth
//! `O(log n)` on meshes.

use crate::DecError;
use faer::sparse::SymbolicSparseColMatRef;

/// Pieces of at most this many vertices are not dissected further but numbered in reverse
/// Cuthill–McKee order.
pub const LEAF_SIZE: usize = 32;

/// At most this many restarts of the pseudo-peripheral root search per piece (more rounds
/// cost time and gave no less fill on the 1M-triangle torus).
const PERIPHERAL_ROUNDS: usize = 1;

/// Marks a vertex that is already numbered (a separator or leaf vertex).
const DONE: usize = usize::MAX;
/// "Not reached" in the BFS distance array.
const UNSEEN: usize = usize::MAX;

/// The symmetric adjacency (no diagonal, no duplicates) in compressed rows.
struct Graph {
    xadj: Vec<usize>,
    adj: Vec<usize>,
}

impl Graph {
    fn from_pattern(p: SymbolicSparseColMatRef<'_, usize>) -> Graph {
        let n = p.ncols();
        let mut deg = vec![0usize; n + 1];
        for j in 0..n {
            for &i in &p.row_idx()[p.col_range(j)] {
                if i != j {
                    deg[i] += 1;
                    deg[j] += 1;
                }
            }
        }
        let mut xadj = vec![0usize; n + 1];
        for v in 0..n {
            xadj[v + 1] = xadj[v] + deg[v];
        }
        let mut fill = xadj.clone();
        let mut adj = vec![0usize; xadj[n]];
        for j in 0..n {
            for &i in &p.row_idx()[p.col_range(j)] {
                if i != j {
                    adj[fill[i]] = j;
                    fill[i] += 1;
                    adj[fill[j]] = i;
                    fill[j] += 1;
                }
            }
        }
        // sort and deduplicate each row (both triangles stored gives every edge twice)
        let mut out_ptr = Vec::with_capacity(n + 1);
        out_ptr.push(0);
        let mut w = 0;
        for v in 0..n {
            let (s, e) = (xadj[v], xadj[v + 1]);
            adj[s..e].sort_unstable();
            let mut last = usize::MAX;
            for k in s..e {
                let u = adj[k];
                if u != last {
                    adj[w] = u;
                    w += 1;
                    last = u;
                }
            }
            out_ptr.push(w);
        }
        adj.truncate(w);
        Graph { xadj: out_ptr, adj }
    }

    fn neighbours(&self, v: usize) -> &[usize] {
        &self.adj[self.xadj[v]..self.xadj[v + 1]]
    }
}

/// Scratch shared by all the breadth-first searches.
struct Work<'g> {
    g: &'g Graph,
    /// The piece each vertex belongs to, or [`DONE`].
    part: Vec<usize>,
    /// BFS distance from the current root, [`UNSEEN`] outside the current search.
    dist: Vec<usize>,
    /// The BFS queue (visit order) of the last search.
    queue: Vec<usize>,
}

impl Work<'_> {
    /// BFS from `root` inside piece `pid`; leaves the visit order in `queue` and the
    /// distances in `dist` (reset them with [`clear`](Self::clear)). Returns the eccentricity.
    fn bfs(&mut self, root: usize, pid: usize) -> usize {
        self.queue.clear();
        self.queue.push(root);
        self.dist[root] = 0;
        let mut head = 0;
        let mut ecc = 0;
        while head < self.queue.len() {
            let v = self.queue[head];
            head += 1;
            let d = self.dist[v];
            ecc = d;
            for &u in self.g.neighbours(v) {
                if self.part[u] == pid && self.dist[u] == UNSEEN {
                    self.dist[u] = d + 1;
                    self.queue.push(u);
                }
            }
        }
        ecc
    }

    fn clear(&mut self) {
        for &v in &self.queue {
            self.dist[v] = UNSEEN;
        }
    }

    /// Degree of `v` inside piece `pid`.
    fn degree_in(&self, v: usize, pid: usize) -> usize {
        self.g
            .neighbours(v)
            .iter()
            .filter(|&&u| self.part[u] == pid)
            .count()
    }
}

/// A nested-dissection fill-reducing ordering of the symmetric matrix with pattern `pattern`.
///
/// Returns `perm` with `perm[k]` = the original index of the `k`-th pivot (faer's "forward"
/// array: pass `PermRef::new_checked(&perm, &inverse, n)` as
/// `SymmetricOrdering::Custom`). Either triangle or both may be stored; the diagonal and
/// duplicate entries are ignored. The graph is split recursively by BFS level-set
/// separators from pseudo-peripheral roots, each separator numbered after the two sides it
/// separates (so it is eliminated last), disconnected pieces are ordered one after another,
/// and pieces of at most [`LEAF_SIZE`] vertices are numbered in reverse Cuthill–McKee order
/// (George & Liu 1981, ch. 4 and 8). Cost `O(nnz · log n)` on meshes, memory `O(n + nnz)`.
///
/// # Errors
/// [`DecError::LengthMismatch`] if the pattern is not square.
///
/// # Example
/// ```
/// use faer::sparse::{SymbolicSparseColMat, Pair};
/// use stokes_dec::ordering::nested_dissection;
/// // a path 0 — 1 — 2 — … — 9
/// let pairs: Vec<Pair<usize, usize>> = (0..9)
///     .flat_map(|i| [Pair { row: i, col: i + 1 }, Pair { row: i + 1, col: i }])
///     .collect();
/// let (p, _) = SymbolicSparseColMat::<usize>::try_new_from_indices(10, 10, &pairs).unwrap();
/// let perm = nested_dissection(p.as_ref()).unwrap();
/// let mut sorted = perm.clone();
/// sorted.sort();
/// assert_eq!(sorted, (0..10).collect::<Vec<_>>());
/// ```
pub fn nested_dissection(
    pattern: SymbolicSparseColMatRef<'_, usize>,
) -> Result<Vec<usize>, DecError> {
    nested_dissection_with_leaf(pattern, LEAF_SIZE)
}

/// [`nested_dissection`] with the leaf size chosen (pieces of at most `leaf` vertices, at
/// least 1, are numbered by reverse Cuthill–McKee).
///
/// # Errors
/// As [`nested_dissection`].
pub fn nested_dissection_with_leaf(
    pattern: SymbolicSparseColMatRef<'_, usize>,
    leaf: usize,
) -> Result<Vec<usize>, DecError> {
    if pattern.nrows() != pattern.ncols() {
        return Err(DecError::LengthMismatch {
            what: "matrix columns (the matrix must be square)",
            expected: pattern.nrows(),
            got: pattern.ncols(),
        });
    }
    let n = pattern.ncols();
    let leaf = leaf.max(1);
    let g = Graph::from_pattern(pattern);
    let mut w = Work {
        g: &g,
        part: vec![0; n],
        dist: vec![UNSEEN; n],
        queue: Vec::with_capacity(n),
    };
    let mut perm = vec![0usize; n];
    let mut next_pid = 1;
    // (vertices, first output position, piece id)
    let mut stack: Vec<(Vec<usize>, usize, usize)> = vec![((0..n).collect(), 0, 0)];
    let mut level_count: Vec<usize> = Vec::new();
    while let Some((vs, lo, pid)) = stack.pop() {
        if vs.is_empty() {
            continue;
        }
        if vs.len() <= leaf {
            number_leaf(&mut w, &vs, lo, pid, &mut perm);
            continue;
        }
        // the first search also tells whether the piece is connected; if not, it is split
        // into its components, ordered one after another
        let mut root = vs[0];
        let mut ecc = w.bfs(root, pid);
        if w.queue.len() < vs.len() {
            let mut comps: Vec<Vec<usize>> = vec![w.queue.clone()];
            for &s in &vs {
                if w.dist[s] == UNSEEN {
                    w.bfs(s, pid);
                    comps.push(w.queue.clone());
                }
            }
            let mut pos = lo;
            for c in comps {
                let id = next_pid;
                next_pid += 1;
                for &v in &c {
                    w.part[v] = id;
                    w.dist[v] = UNSEEN;
                }
                let len = c.len();
                stack.push((c, pos, id));
                pos += len;
            }
            continue;
        }
        // a pseudo-peripheral root: restart from a minimum-degree vertex of the last level
        // while the eccentricity grows (at most PERIPHERAL_ROUNDS restarts)
        for _ in 0..PERIPHERAL_ROUNDS {
            let cand = w
                .queue
                .iter()
                .rev()
                .take_while(|&&v| w.dist[v] == ecc)
                .copied()
                .min_by_key(|&v| w.degree_in(v, pid));
            let Some(cand) = cand else { break };
            w.clear();
            let e = w.bfs(cand, pid);
            if e > ecc {
                root = cand;
                ecc = e;
            } else if e == ecc {
                break;
            } else {
                w.clear();
                w.bfs(root, pid);
                break;
            }
        }
        let len = vs.len();
        if ecc < 2 {
            // every vertex is within one step of the root: no useful level separator
            w.clear();
            number_leaf(&mut w, &vs, lo, pid, &mut perm);
            continue;
        }
        level_count.clear();
        level_count.resize(ecc + 1, 0);
        for &v in &w.queue {
            level_count[w.dist[v]] += 1;
        }
        // the separator level: among levels 1..ecc−1 whose two sides each hold at most 60 %
        // of the piece, the smallest; else the median level
        let mut before = level_count[0];
        let mut best: Option<(usize, usize, usize)> = None; // (size, imbalance, level)
        let mut median = None;
        for (m, &cm) in level_count.iter().enumerate().take(ecc).skip(1) {
            let after = len - before - cm;
            if median.is_none() && before + cm >= len / 2 {
                median = Some(m);
            }
            if before.max(after) * 10 <= len * 6 {
                let key = (cm, before.abs_diff(after), m);
                if best.is_none_or(|b| (key.0, key.1) < (b.0, b.1)) {
                    best = Some(key);
                }
            }
            before += cm;
        }
        let m = best
            .map(|b| b.2)
            .or(median)
            .unwrap_or(ecc / 2)
            .clamp(1, ecc - 1);
        // sides: A = levels < m, B = levels > m, S = level m thinned (a separator vertex
        // with no neighbour in B joins A)
        let (id_a, id_b) = (next_pid, next_pid + 1);
        next_pid += 2;
        let mut a = Vec::new();
        let mut b = Vec::new();
        let mut s = Vec::new();
        for &v in &w.queue {
            let d = w.dist[v];
            if d < m {
                a.push(v);
            } else if d > m {
                b.push(v);
            } else if w
                .g
                .neighbours(v)
                .iter()
                .any(|&u| w.part[u] == pid && w.dist[u] != UNSEEN && w.dist[u] > m)
            {
                s.push(v);
            } else {
                a.push(v);
            }
        }
        w.clear();
        for &v in &a {
            w.part[v] = id_a;
        }
        for &v in &b {
            w.part[v] = id_b;
        }
        for &v in &s {
            w.part[v] = DONE;
        }
        let sep_lo = lo + a.len() + b.len();
        for (k, &v) in s.iter().enumerate() {
            perm[sep_lo + k] = v;
        }
        let b_lo = lo + a.len();
        // A is connected (every vertex has a BFS path to the root inside A); B may not be
        stack.push((a, lo, id_a));
        stack.push((b, b_lo, id_b));
    }
    Ok(perm)
}

/// Numbers the vertices `vs` of piece `pid` in reverse Cuthill–McKee order (BFS from each
/// unnumbered vertex in turn, the whole visit sequence reversed) into `perm[lo..]`.
fn number_leaf(w: &mut Work<'_>, vs: &[usize], lo: usize, pid: usize, perm: &mut [usize]) {
    let mut order = Vec::with_capacity(vs.len());
    for &s in vs {
        if w.part[s] != pid {
            continue;
        }
        w.bfs(s, pid);
        w.clear();
        for &v in &w.queue {
            w.part[v] = DONE;
        }
        order.extend_from_slice(&w.queue);
    }
    for (k, &v) in order.iter().rev().enumerate() {
        perm[lo + k] = v;
    }
}

/// The inverse of a permutation: `inv[perm[k]] = k`.
pub(crate) fn inverse(perm: &[usize]) -> Vec<usize> {
    let mut inv = vec![0; perm.len()];
    for (k, &p) in perm.iter().enumerate() {
        inv[p] = k;
    }
    inv
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::solve::{Factorization, Ordering, SpdSolver};
    use faer::Side;
    use faer::perm::PermRef;
    use faer::sparse::linalg::cholesky::{
        CholeskySymbolicParams, SymmetricOrdering, factorize_symbolic_cholesky,
    };
    use faer::sparse::{SparseColMat, SymbolicSparseColMat, Triplet};

    /// The 5-point Laplacian of an `nx × ny` grid, periodic in x if `wrap` (both triangles).
    fn grid(nx: usize, ny: usize, wrap: bool) -> SparseColMat<usize, f64> {
        let id = |i: usize, j: usize| i + nx * j;
        let mut t = Vec::new();
        for j in 0..ny {
            for i in 0..nx {
                t.push(Triplet::new(id(i, j), id(i, j), 4.5));
                let mut nb = Vec::new();
                if i + 1 < nx {
                    nb.push(id(i + 1, j));
                } else if wrap {
                    nb.push(id(0, j));
                }
                if j + 1 < ny {
                    nb.push(id(i, j + 1));
                }
                for k in nb {
                    t.push(Triplet::new(k, id(i, j), -1.0));
                    t.push(Triplet::new(id(i, j), k, -1.0));
                }
            }
        }
        SparseColMat::try_new_from_triplets(nx * ny, nx * ny, &t).unwrap()
    }

    fn is_permutation(p: &[usize]) -> bool {
        let mut seen = vec![false; p.len()];
        p.iter()
            .all(|&i| i < p.len() && !std::mem::replace(&mut seen[i], true))
    }

    /// nnz(L) of the symbolic Cholesky factor under the permutation `perm`.
    fn fill(a: &SymbolicSparseColMat<usize>, perm: &[usize]) -> usize {
        let inv = inverse(perm);
        let n = perm.len();
        let s = factorize_symbolic_cholesky(
            a.as_ref(),
            Side::Lower,
            SymmetricOrdering::Custom(PermRef::new_checked(perm, &inv, n)),
            CholeskySymbolicParams::default(),
        )
        .unwrap();
        s.len_val()
    }

    #[test]
    fn permutation_on_grids_paths_and_disconnected_graphs() {
        for (nx, ny, wrap) in [(1, 1, false), (7, 1, false), (40, 30, false), (64, 9, true)] {
            let a = grid(nx, ny, wrap);
            for leaf in [1, 4, LEAF_SIZE] {
                let p = nested_dissection_with_leaf(a.symbolic(), leaf).unwrap();
                assert_eq!(p.len(), nx * ny);
                assert!(is_permutation(&p), "{nx}x{ny} leaf {leaf}");
            }
        }
        // the empty matrix, a diagonal matrix (n isolated vertices), two disjoint grids
        let empty = SparseColMat::<usize, f64>::try_new_from_triplets(0, 0, &[]).unwrap();
        assert!(nested_dissection(empty.symbolic()).unwrap().is_empty());
        let d: Vec<_> = (0..500).map(|i| Triplet::new(i, i, 1.0)).collect();
        let diag = SparseColMat::try_new_from_triplets(500, 500, &d).unwrap();
        assert!(is_permutation(&nested_dissection(diag.symbolic()).unwrap()));
        let g = grid(30, 30, false);
        let mut t = Vec::new();
        for j in 0..900 {
            for (i, v) in g.as_ref().row_idx_of_col(j).zip(g.as_ref().val_of_col(j)) {
                t.push(Triplet::new(i, j, *v));
                t.push(Triplet::new(i + 900, j + 900, *v));
            }
        }
        let two = SparseColMat::try_new_from_triplets(1800, 1800, &t).unwrap();
        assert!(is_permutation(&nested_dissection(two.symbolic()).unwrap()));
    }

    #[test]
    fn non_square_is_an_error() {
        let a = SparseColMat::<usize, f64>::try_new_from_triplets(3, 2, &[]).unwrap();
        assert!(matches!(
            nested_dissection(a.symbolic()),
            Err(DecError::LengthMismatch { .. })
        ));
    }

    #[test]
    fn much_less_fill_than_the_natural_order_on_a_grid() {
        // 100 × 100: the natural (band) order fills ~n·√n = 1e6 entries; nested dissection
        // is O(n log n)
        let a = grid(100, 100, false);
        let sym = a.symbolic().to_owned().unwrap();
        let natural: Vec<usize> = (0..10_000).collect();
        let nd = nested_dissection(a.symbolic()).unwrap();
        let (f_nat, f_nd) = (fill(&sym, &natural), fill(&sym, &nd));
        assert!(f_nat > 900_000, "natural fill {f_nat}");
        assert!(f_nd * 4 < f_nat, "nd fill {f_nd} vs natural {f_nat}");
        // and it is within a small factor of AMD
        let amd = SpdSolver::new(&a).unwrap().factor_len();
        let ndf = SpdSolver::with_ordering(&a, Factorization::Llt, Ordering::NestedDissection)
            .unwrap()
            .factor_len();
        assert!(ndf < 2 * amd, "nd {ndf} vs amd {amd}");
    }

    #[test]
    fn nested_dissection_solver_solves() {
        // periodic strip: x from a known solution
        let a = grid(60, 20, true);
        let n = a.nrows();
        let x0: Vec<f64> = (0..n).map(|i| ((i * 37) % 11) as f64 - 5.0).collect();
        let mut b = vec![0.0; n];
        for j in 0..n {
            for (i, v) in a.as_ref().row_idx_of_col(j).zip(a.as_ref().val_of_col(j)) {
                b[i] += v * x0[j];
            }
        }
        for f in [Factorization::Llt, Factorization::Ldlt] {
            let s = SpdSolver::with_ordering(&a, f, Ordering::NestedDissection).unwrap();
            let x = s.solve(&b).unwrap();
            let err = x
                .iter()
                .zip(&x0)
                .map(|(a, b)| (a - b).abs())
                .fold(0.0, f64::max);
            assert!(err < 1e-10, "{f:?}: {err}");
        }
    }
}
