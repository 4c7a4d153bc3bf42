//! Segmentation from the discontinuity field v: regions are the connected components of the
//! u-cells not separated by low v.
//!
//! Two u-cells are *adjacent* when they share an edge: two 2-cells on the two sides of an edge
//! (u2v0), or the two endpoint vertices of an edge (u0v1). The edge's v is the mean of its
//! endpoint values, (M01 v)ₑ (u2v0), or v on the edge itself (u0v1). Adjacent cells whose
//! edge has v ≥ `threshold` are joined (union–find); then every component with fewer than
//! `min_size` cells is merged into the adjacent component with which it shares the most
//! edges (ties: the larger, then the lower-numbered), smallest first, until none is left
//! (or only one component remains). Labels are numbered 0, 1, … in the order of their first
//! cell.

use crate::{PhaseFieldError, Variant};
use petgraph::unionfind::UnionFind;
use std::collections::HashMap;
use stokes_complex::{CellComplex, Image};

/// The parameters of [`segment`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SegmentOptions {
    /// Edges with v below this separate regions. Default 0.5.
    pub threshold: f64,
    /// Components with fewer cells are merged into a neighbour. Default
    /// [`DEFAULT_MIN_SIZE`].
    pub min_size: usize,
}

/// The default minimum region size, in cells (pixels): smaller components — the crumbs
/// that corners and noise leave between low-v edges — are merged into a neighbour.
pub const DEFAULT_MIN_SIZE: usize = 16;

impl Default for SegmentOptions {
    fn default() -> Self {
        SegmentOptions {
            threshold: 0.5,
            min_size: DEFAULT_MIN_SIZE,
        }
    }
}

/// A labelling of the u-cells.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Segmentation {
    /// The region of every u-cell, `0..regions`.
    pub labels: Vec<usize>,
    /// The number of regions.
    pub regions: usize,
    /// The number of cells of each region.
    pub sizes: Vec<usize>,
}

/// The adjacent u-cell pairs: for u2v0 on an n-complex the n-cells sharing an (n−1)-cell
/// (edges when n = 2, faces when n = 3), for u0v1 the endpoints of each edge; with the cell
/// between them.
pub(crate) fn adjacency<C: CellComplex + ?Sized>(
    complex: &C,
    variant: Variant,
) -> Result<Vec<(usize, usize, usize)>, PhaseFieldError> {
    let mut out = Vec::new();
    match variant {
        Variant::U2V0 => {
            // ∂ₙ: columns are n-cells, rows (n−1)-cells; the cofaces of each (n−1)-cell
            let n = complex.dim();
            let b = complex.boundary(n)?;
            let mut cof: Vec<Vec<usize>> = vec![Vec::new(); complex.num_cells(n - 1)];
            for f in 0..complex.num_cells(n) {
                for (e, _) in b.column(f) {
                    cof[e].push(f);
                }
            }
            for (e, fs) in cof.iter().enumerate() {
                for i in 0..fs.len() {
                    for j in i + 1..fs.len() {
                        out.push((e, fs[i], fs[j]));
                    }
                }
            }
        }
        Variant::U0V1 => {
            let b = complex.boundary(1)?;
            for e in 0..complex.num_cells(1) {
                let vs: Vec<usize> = b.column(e).map(|(v, _)| v).collect();
                if vs.len() == 2 {
                    out.push((e, vs[0], vs[1]));
                }
            }
        }
    }
    Ok(out)
}

/// Segments the u-cells of `complex` by the v field of an Ambrosio–Tortorelli result (see the
/// module documentation).
///
/// # Errors
/// [`PhaseFieldError::LengthMismatch`] if `v` does not have one value per v-cell,
/// [`PhaseFieldError::InvalidParameter`] for a non-finite threshold.
pub fn segment<C: CellComplex + ?Sized>(
    complex: &C,
    variant: Variant,
    v: &[f64],
    options: &SegmentOptions,
) -> Result<Segmentation, PhaseFieldError> {
    if !options.threshold.is_finite() {
        return Err(PhaseFieldError::InvalidParameter {
            name: "threshold",
            value: options.threshold.to_string(),
            reason: "must be finite",
        });
    }
    let nv = complex.num_cells(variant.v_degree());
    if v.len() != nv {
        return Err(PhaseFieldError::LengthMismatch {
            what: "v values (one per v-cell)",
            expected: nv,
            got: v.len(),
        });
    }
    let dim = complex.dim();
    if dim == 0 {
        return Err(PhaseFieldError::InvalidParameter {
            name: "complex",
            value: "dimension 0".into(),
            reason: "has no cells to separate",
        });
    }
    let n = complex.num_cells(variant.u_degree_in(dim));
    let pairs = adjacency(complex, variant)?;
    let ev = edge_values(complex, variant, v)?;
    let mut uf = UnionFind::<usize>::new(n);
    for &(e, a, b) in &pairs {
        if ev[e] >= options.threshold {
            uf.union(a, b);
        }
    }
    Ok(merge_small_and_label(n, &pairs, uf, options.min_size))
}

/// v between adjacent u-cells: on every (n−1)-cell of an n-complex the mean of v over its
/// vertices, (M₀,ₙ₋₁ v) (u2v0; M01 on surfaces), or on every edge v itself (u0v1).
pub(crate) fn edge_values<C: CellComplex + ?Sized>(
    complex: &C,
    variant: Variant,
    v: &[f64],
) -> Result<Vec<f64>, PhaseFieldError> {
    let dim = complex.dim();
    if dim == 0 {
        return Err(PhaseFieldError::InvalidParameter {
            name: "complex",
            value: "dimension 0".into(),
            reason: "has no cells to separate",
        });
    }
    Ok(match variant {
        // u2v0: v on the shared (n−1)-cell is the mean over its vertices (M₀,ₙ₋₁ v)
        Variant::U2V0 => (0..complex.num_cells(dim - 1))
            .map(|e| {
                let vs = complex.cell_vertices(dim - 1, e);
                vs.iter().map(|&p| v[p as usize]).sum::<f64>() / vs.len().max(1) as f64
            })
            .collect(),
        Variant::U0V1 => v.to_vec(),
    })
}

/// From the joined components in `uf`: merges every component of fewer than `min_size`
/// cells into the adjacent one it shares the most `pairs` with (ties: the larger, then the
/// lower-numbered), smallest first, until none is left, and numbers the regions by their
/// first cell.
pub(crate) fn merge_small_and_label(
    n: usize,
    pairs: &[(usize, usize, usize)],
    mut uf: UnionFind<usize>,
    min_size: usize,
) -> Segmentation {
    // merge the small components, smallest first, pass after pass
    loop {
        let mut size = vec![0usize; n];
        for c in 0..n {
            size[uf.find_mut(c)] += 1;
        }
        let roots = (0..n).filter(|&c| uf.find_mut(c) == c).count();
        if roots <= 1 {
            break;
        }
        let mut shared: HashMap<(usize, usize), usize> = HashMap::new();
        for &(_, a, b) in pairs {
            let (ra, rb) = (uf.find_mut(a), uf.find_mut(b));
            if ra == rb {
                continue;
            }
            if size[ra] < min_size {
                *shared.entry((ra, rb)).or_default() += 1;
            }
            if size[rb] < min_size {
                *shared.entry((rb, ra)).or_default() += 1;
            }
        }
        if shared.is_empty() {
            break;
        }
        let mut best: HashMap<usize, (usize, usize)> = HashMap::new();
        for (&(small, other), &count) in &shared {
            let better = match best.get(&small) {
                None => true,
                Some(&(o, c)) => {
                    (count, size[other], std::cmp::Reverse(other))
                        > (c, size[o], std::cmp::Reverse(o))
                }
            };
            if better {
                best.insert(small, (other, count));
            }
        }
        let mut order: Vec<usize> = best.keys().copied().collect();
        order.sort_by_key(|&r| (size[r], r));
        let mut merged = false;
        for small in order {
            let (other, _) = best[&small];
            // earlier merges of this pass may have grown `small` past the minimum
            let (rs, ro) = (uf.find_mut(small), uf.find_mut(other));
            if rs == ro || size[rs] >= min_size {
                continue;
            }
            let total = size[rs] + size[ro];
            uf.union(rs, ro);
            let r = uf.find_mut(rs);
            size[r] = total;
            merged = true;
        }
        if !merged {
            break;
        }
    }
    // number the regions by first cell
    let mut label_of_root: HashMap<usize, usize> = HashMap::new();
    let mut labels = Vec::with_capacity(n);
    let mut sizes = Vec::new();
    for c in 0..n {
        let r = uf.find_mut(c);
        let next = label_of_root.len();
        let l = *label_of_root.entry(r).or_insert(next);
        if l == sizes.len() {
            sizes.push(0);
        }
        sizes[l] += 1;
        labels.push(l);
    }
    Segmentation {
        regions: sizes.len(),
        labels,
        sizes,
    }
}

/// A distinct colour per label (hues spaced by the golden angle), for label images.
pub fn label_colour(label: usize) -> [f64; 3] {
    let h = (label as f64 * 0.618_033_988_749_895).fract() * 6.0;
    let (s, v) = (0.7, 0.95 - 0.25 * ((label / 7) % 2) as f64);
    let i = h.floor() as usize % 6;
    let f = h - h.floor();
    let (p, q, t) = (v * (1.0 - s), v * (1.0 - s * f), v * (1.0 - s * (1.0 - f)));
    match i {
        0 => [v, t, p],
        1 => [q, v, p],
        2 => [p, v, t],
        3 => [p, q, v],
        4 => [t, p, v],
        _ => [v, p, q],
    }
}

/// The labels as an RGB image of `width × height` pixels (one label per pixel, row-major).
///
/// # Errors
/// [`PhaseFieldError::LengthMismatch`] if there is not one label per pixel.
pub fn label_image(
    labels: &[usize],
    width: usize,
    height: usize,
) -> Result<Image, PhaseFieldError> {
    if labels.len() != width * height {
        return Err(PhaseFieldError::LengthMismatch {
            what: "labels (one per pixel)",
            expected: width * height,
            got: labels.len(),
        });
    }
    let data: Vec<f64> = labels.iter().flat_map(|&l| label_colour(l)).collect();
    Ok(Image::new(width, height, 3, data)?)
}

/// Segments an image restored with `variant` (`v` on the cells of
/// [`image_complex`](crate::images::image_complex)); one label per pixel.
///
/// # Errors
/// As [`segment`].
pub fn segment_image(
    width: usize,
    height: usize,
    variant: Variant,
    v: &[f64],
    options: &SegmentOptions,
) -> Result<Segmentation, PhaseFieldError> {
    let c = crate::images::image_complex(width, height, variant)?;
    segment(&c, variant, v, options)
}

#[cfg(test)]
mod tests {
    use super::*;
    use stokes_complex::CubicalComplex;

    #[test]
    fn cuts_and_merges() {
        // a 6×4 grid, v = 0 on the vertex column x = 3: two halves
        let g = CubicalComplex::grid(&[6, 4], 1.0).unwrap();
        let v: Vec<f64> = (0..7 * 5)
            .map(|p| if p % 7 == 3 { 0.0 } else { 1.0 })
            .collect();
        let s = segment(
            &g,
            Variant::U2V0,
            &v,
            &SegmentOptions {
                threshold: 0.5,
                min_size: 1,
            },
        )
        .unwrap();
        assert_eq!(s.regions, 2);
        assert_eq!(s.sizes, vec![12, 12]);
        assert_eq!(s.labels[0], 0);
        assert_eq!(s.labels[5], 1);
        // a minimum size of 13 merges one half into the other
        let s = segment(
            &g,
            Variant::U2V0,
            &v,
            &SegmentOptions {
                threshold: 0.5,
                min_size: 13,
            },
        )
        .unwrap();
        assert_eq!(s.regions, 1);
        assert!(segment(&g, Variant::U2V0, &v[1..], &SegmentOptions::default()).is_err());
        // u0v1: v on edges, a cut through the edges crossing x = 2.5
        let v1: Vec<f64> = (0..g.num_cells(1))
            .map(|e| {
                let c = g.khalimsky(1, e);
                if c[0] == 5 { 0.0 } else { 1.0 }
            })
            .collect();
        let s = segment(
            &g,
            Variant::U0V1,
            &v1,
            &SegmentOptions {
                threshold: 0.5,
                min_size: 1,
            },
        )
        .unwrap();
        assert_eq!(s.regions, 2);
        assert_eq!(s.sizes, vec![15, 20]);
        // distinct colours
        let cols: Vec<[u8; 3]> = (0..40)
            .map(|l| label_colour(l).map(|c| (c * 255.0).round() as u8))
            .collect();
        for i in 0..cols.len() {
            for j in 0..i {
                assert_ne!(cols[i], cols[j], "{i} {j}");
            }
        }
    }
}
