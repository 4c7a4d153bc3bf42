//! Segmentation with v as a merge probability (Bonneel, Coeurjolly, Gueth, Lachaud, "Mumford–
//! Shah mesh processing using the Ambrosio–Tortorelli functional", Computer Graphics Forum
//! 2018: "v is used as a probability of edge merge in a graph connected component
//! algorithm").
//!
//! Every edge e between two adjacent u-cells carries pₑ = clamp(vₑ, 0, 1)^γ, with vₑ the
//! edge's v as in [`crate::segment`] ((M01 v)ₑ for u2v0, v on the edge for u0v1) and the
//! sharpness γ (default 4). With γ = 1 (v itself as the probability) a long true contour
//! leaks: v ≈ 0.05 on 100 edges leaves one of them open in 99 % of the samples (measured: the
//! 48² test scene collapsed to one region); v⁴ ≈ 6·10⁻⁶ does not leak, while a contour of
//! 40 edges at v = 0.45 (p = 0.04) is still open somewhere in 81 % of the samples. One *sample* opens
//! each edge independently with probability pₑ and takes the connected components of the open
//! edges (union–find). Over `samples` seeded samples, the *co-association* of an edge is the
//! fraction of samples in which its two cells fall in the same component — through the edge
//! itself or along any other path. The final regions are the connected components of the
//! edges whose co-association is at least `consensus` (default ½), followed by the same
//! small-region merge as [`crate::segment::segment`].
//!
//! Against the threshold rule (join when vₑ ≥ ½) this changes what separates two regions: a
//! whole closed contour of low v. A contour whose v is only moderately low (0.4–0.5: the weak
//! or spurious edges that noise, small λ or a large ε leave) has, somewhere along its n edges,
//! open edges in most samples (the chance that all stay closed is Πₑ(1 − pₑ), small for
//! long contours), so it does not separate; a contour of v ≈ 0, the true discontinuity set,
//! stays closed. Isolated low-v crumbs are absorbed the same way. The estimate is random; with
//! the default 64 samples the co-association's standard error is at most 1/16, and the result
//! is reproducible from the seed.

use crate::segment::{Segmentation, adjacency, edge_values, merge_small_and_label};
use crate::synthetic::Rng;
use crate::{PhaseFieldError, Variant};
use petgraph::unionfind::UnionFind;
use stokes_complex::CellComplex;

/// The parameters of [`segment_by_merge`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MergeOptions {
    /// The number of random samples. Default 64.
    pub samples: usize,
    /// Edges whose cells are together in at least this fraction of the samples are joined.
    /// Default ½.
    pub consensus: f64,
    /// Components with fewer cells are merged into a neighbour, as in
    /// [`crate::segment::SegmentOptions::min_size`]. Default
    /// [`crate::segment::DEFAULT_MIN_SIZE`].
    pub min_size: usize,
    /// The sharpness γ: the merge probability is clamp(v, 0, 1)^γ. Default 4.
    pub sharpness: f64,
    /// The seed of the samples.
    pub seed: u64,
}

impl Default for MergeOptions {
    fn default() -> Self {
        MergeOptions {
            samples: 64,
            consensus: 0.5,
            min_size: crate::segment::DEFAULT_MIN_SIZE,
            sharpness: 4.0,
            seed: 1,
        }
    }
}

/// The co-association of every adjacent pair `(edge, a, b)` of `pairs` over `samples` random
/// samples that open edge e with probability `p[e]` (see the module documentation): the
/// fraction of samples in which a and b are connected.
pub fn co_association(
    n: usize,
    pairs: &[(usize, usize, usize)],
    p: &[f64],
    samples: usize,
    seed: u64,
) -> Vec<f64> {
    let mut rng = Rng::new(seed);
    let mut together = vec![0usize; pairs.len()];
    for _ in 0..samples {
        let mut uf = UnionFind::<usize>::new(n);
        for &(e, a, b) in pairs {
            if rng.uniform() < p[e] {
                uf.union(a, b);
            }
        }
        for (t, &(_, a, b)) in together.iter_mut().zip(pairs) {
            if uf.equiv(a, b) {
                *t += 1;
            }
        }
    }
    let k = samples.max(1) as f64;
    together.iter().map(|&t| t as f64 / k).collect()
}

/// Segments the u-cells of `complex` with v as a merge probability (see the module
/// documentation).
///
/// # Errors
/// [`PhaseFieldError::LengthMismatch`] if `v` does not have one value per v-cell;
/// [`PhaseFieldError::InvalidParameter`] for zero samples, a consensus outside (0, 1] or a
/// non-finite v.
pub fn segment_by_merge<C: CellComplex + ?Sized>(
    complex: &C,
    variant: Variant,
    v: &[f64],
    options: &MergeOptions,
) -> Result<Segmentation, PhaseFieldError> {
    if options.samples == 0 {
        return Err(PhaseFieldError::InvalidParameter {
            name: "samples",
            value: "0".into(),
            reason: "at least one sample is needed",
        });
    }
    if !(options.consensus > 0.0 && options.consensus <= 1.0) {
        return Err(PhaseFieldError::InvalidParameter {
            name: "consensus",
            value: options.consensus.to_string(),
            reason: "must be in (0, 1]",
        });
    }
    crate::error::positive("sharpness", options.sharpness)?;
    let nv = complex.num_cells(variant.v_degree());
    if v.len() != nv {
        return Err(PhaseFieldError::LengthMismatch {
            what: "v values (one per v-cell)",
            expected: nv,
            got: v.len(),
        });
    }
    if let Some(i) = v.iter().position(|x| !x.is_finite()) {
        return Err(PhaseFieldError::InvalidParameter {
            name: "v",
            value: format!("{} at cell {i}", v[i]),
            reason: "must be finite",
        });
    }
    let n = complex.num_cells(variant.u_degree());
    let pairs = adjacency(complex, variant)?;
    let p: Vec<f64> = edge_values(complex, variant, v)?
        .into_iter()
        .map(|x| x.clamp(0.0, 1.0).powf(options.sharpness))
        .collect();
    let together = co_association(n, &pairs, &p, options.samples, options.seed);
    let mut uf = UnionFind::<usize>::new(n);
    for (&(_, a, b), &t) in pairs.iter().zip(&together) {
        if t >= options.consensus {
            uf.union(a, b);
        }
    }
    Ok(merge_small_and_label(n, &pairs, uf, options.min_size))
}

/// [`segment_by_merge`] on the complex of an image restored with `variant` (`v` on the
/// cells of [`image_complex`](crate::images::image_complex)); one label per pixel.
///
/// # Errors
/// As [`segment_by_merge`].
pub fn segment_image_by_merge(
    width: usize,
    height: usize,
    variant: Variant,
    v: &[f64],
    options: &MergeOptions,
) -> Result<Segmentation, PhaseFieldError> {
    let c = crate::images::image_complex(width, height, variant)?;
    segment_by_merge(&c, variant, v, options)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::segment::{SegmentOptions, segment_image};

    /// v on the vertices of a `w × h` pixel grid: `inside` on the vertices of the boundary of
    /// the square [x0, x1] × [y0, y1] (in vertex coordinates), 1 elsewhere.
    fn square_contour(
        w: usize,
        h: usize,
        (x0, x1, y0, y1): (usize, usize, usize, usize),
        low: f64,
    ) -> Vec<f64> {
        let mut v = vec![1.0; (w + 1) * (h + 1)];
        for y in y0..=y1 {
            for x in x0..=x1 {
                if x == x0 || x == x1 || y == y0 || y == y1 {
                    v[x + (w + 1) * y] = low;
                }
            }
        }
        v
    }

    #[test]
    fn a_strong_contour_separates_and_a_weak_one_does_not() {
        let (w, h) = (24, 20);
        let opts = MergeOptions {
            min_size: 4,
            ..MergeOptions::default()
        };
        let thr = SegmentOptions {
            threshold: 0.5,
            min_size: 4,
        };
        // v = 0 on the contour of a 10×8 square: both rules find inside and outside;
        // the contour's pixels (whose edges to both sides are cut) join a neighbour
        let strong = square_contour(w, h, (5, 15, 4, 12), 0.0);
        let m = segment_image_by_merge(w, h, Variant::U2V0, &strong, &opts).unwrap();
        let t = segment_image(w, h, Variant::U2V0, &strong, &thr).unwrap();
        assert_eq!(m.regions, 2, "{:?}", m.sizes);
        assert_eq!(t.regions, 2, "{:?}", t.sizes);
        // the pixel at the centre and a corner pixel differ, in both
        let (centre, corner) = (10 + w * 8, 0);
        assert_ne!(m.labels[centre], m.labels[corner]);
        assert_ne!(t.labels[centre], t.labels[corner]);
        // away from the contour's own pixels the two agree
        for p in [0, 3 + w * 2, 10 + w * 8, 8 + w * 7, 20 + w * 17] {
            assert_eq!(m.labels[p], t.labels[p], "pixel {p}");
        }
        // v = 0.45 on the same contour: the threshold still cuts, the merge rule does not
        let weak = square_contour(w, h, (5, 15, 4, 12), 0.45);
        let m = segment_image_by_merge(w, h, Variant::U2V0, &weak, &opts).unwrap();
        let t = segment_image(w, h, Variant::U2V0, &weak, &thr).unwrap();
        assert_eq!(m.regions, 1, "{:?}", m.sizes);
        assert_eq!(t.regions, 2, "{:?}", t.sizes);
    }

    #[test]
    fn co_association_of_a_chain_is_the_product_of_its_probabilities() {
        // a path a–b–c with p = 0.5, 0.8: P(a ~ b) = 0.5, P(b ~ c) = 0.8
        let pairs = [(0, 0, 1), (1, 1, 2)];
        let t = co_association(3, &pairs, &[0.5, 0.8], 20_000, 9);
        assert!((t[0] - 0.5).abs() < 0.02, "{t:?}");
        assert!((t[1] - 0.8).abs() < 0.02, "{t:?}");
        // a cycle of three edges: a ~ b directly (p) or through c (p²): 1 − (1−p)(1−p²)
        let pairs = [(0, 0, 1), (1, 1, 2), (2, 2, 0)];
        let t = co_association(3, &pairs, &[0.5, 0.5, 0.5], 20_000, 9);
        let exact = 1.0 - 0.5 * 0.75;
        for x in t {
            assert!((x - exact).abs() < 0.02, "{x} vs {exact}");
        }
        // certain edges
        assert_eq!(co_association(2, &[(0, 0, 1)], &[1.0], 8, 1), vec![1.0]);
        assert_eq!(co_association(2, &[(0, 0, 1)], &[0.0], 8, 1), vec![0.0]);
    }

    #[test]
    fn bad_parameters_are_typed_errors() {
        let v = vec![1.0; 5 * 5];
        let bad = |o: MergeOptions| segment_image_by_merge(4, 4, Variant::U2V0, &v, &o);
        assert!(matches!(
            bad(MergeOptions {
                samples: 0,
                ..MergeOptions::default()
            }),
            Err(PhaseFieldError::InvalidParameter {
                name: "samples",
                ..
            })
        ));
        assert!(matches!(
            bad(MergeOptions {
                consensus: 1.5,
                ..MergeOptions::default()
            }),
            Err(PhaseFieldError::InvalidParameter {
                name: "consensus",
                ..
            })
        ));
        assert!(matches!(
            segment_image_by_merge(4, 4, Variant::U2V0, &v[1..], &MergeOptions::default()),
            Err(PhaseFieldError::LengthMismatch { .. })
        ));
        let mut nan = v.clone();
        nan[3] = f64::NAN;
        assert!(matches!(
            segment_image_by_merge(4, 4, Variant::U2V0, &nan, &MergeOptions::default()),
            Err(PhaseFieldError::InvalidParameter { name: "v", .. })
        ));
    }
}
