//! Welding: vertices closer than a tolerance become one.

use std::collections::HashMap;

/// The representative of every vertex after welding within `tol` (absolute, Euclidean):
/// vertices are visited in index order and each one not yet welded becomes a representative
/// that takes every later unwelded vertex within `tol` of it. Every vertex is thus within
/// `tol` of its representative (no chaining), and a representative is the lowest index of
/// its cluster. `tol = 0` welds exactly equal positions (`-0.0 = 0.0`).
///
/// Runs in O(n) expected time with a uniform grid of cell size ≥ `tol` (27 neighbouring cells
/// searched per representative).
pub(super) fn weld(positions: &[[f64; 3]], tol: f64) -> Vec<u32> {
    let n = positions.len();
    let mut rep = vec![u32::MAX; n];
    if tol == 0.0 {
        let mut first: HashMap<[u64; 3], u32> = HashMap::with_capacity(n);
        for (v, p) in positions.iter().enumerate() {
            // +0.0 turns -0.0 into 0.0 and leaves every other value alone
            let key = p.map(|x| (x + 0.0).to_bits());
            rep[v] = *first.entry(key).or_insert(v as u32);
        }
        return rep;
    }
    let (lo, diag) = bounds(positions);
    // a cell no smaller than tol, and not so small that cell coordinates overflow
    let cell = tol.max(diag * 1e-12);
    let coord = |p: &[f64; 3]| -> [i64; 3] {
        std::array::from_fn(|k| ((p[k] - lo[k]) / cell).floor() as i64)
    };
    let mut grid: HashMap<[i64; 3], Vec<u32>> = HashMap::new();
    for (v, p) in positions.iter().enumerate() {
        grid.entry(coord(p)).or_default().push(v as u32);
    }
    let tol2 = tol * tol;
    for v in 0..n {
        if rep[v] != u32::MAX {
            continue;
        }
        rep[v] = v as u32;
        let p = positions[v];
        let c = coord(&p);
        for dx in -1..=1 {
            for dy in -1..=1 {
                for dz in -1..=1 {
                    let Some(cell) = grid.get(&[c[0] + dx, c[1] + dy, c[2] + dz]) else {
                        continue;
                    };
                    for &u in cell {
                        let u = u as usize;
                        if rep[u] == u32::MAX && dist2(&positions[u], &p) <= tol2 {
                            rep[u] = v as u32;
                        }
                    }
                }
            }
        }
    }
    rep
}

fn dist2(a: &[f64; 3], b: &[f64; 3]) -> f64 {
    (0..3).map(|k| (a[k] - b[k]) * (a[k] - b[k])).sum()
}

/// The lower corner of the bounding box and its diagonal (0 without positions).
pub(super) fn bounds(positions: &[[f64; 3]]) -> ([f64; 3], f64) {
    let Some(first) = positions.first() else {
        return ([0.0; 3], 0.0);
    };
    let (mut lo, mut hi) = (*first, *first);
    for p in positions {
        for k in 0..3 {
            lo[k] = lo[k].min(p[k]);
            hi[k] = hi[k].max(p[k]);
        }
    }
    // scaled, so that squaring cannot overflow for large coordinates
    let e: [f64; 3] = std::array::from_fn(|k| hi[k] - lo[k]);
    let m = e[0].max(e[1]).max(e[2]);
    if m == 0.0 || !m.is_finite() {
        return (lo, m);
    }
    (
        lo,
        m * e.iter().map(|x| (x / m) * (x / m)).sum::<f64>().sqrt(),
    )
}
