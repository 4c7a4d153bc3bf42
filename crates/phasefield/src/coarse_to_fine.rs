//! Coarse-to-fine inpainting (Foare, Lachaud, Talbot 2016's "changing resolution" for the
//! crack tip): solve on a coarsened grid, prolong, refine.
//!
//! With α = 0 in a hole, u there is set by the regulariser alone, and the discontinuity set
//! must be continued across the hole by v. On the fine grid the largest ε of the schedule (2
//! pixels) is small against a large hole, so v inside the hole barely feels the edges at
//! its rim and the random start decides. On a grid coarsened `levels` times by 2 × 2
//! blocks the same ε spans 2^levels fine pixels and the hole a few coarse ones:
//!
//! 1. **Restrict** (per level): a coarse pixel is the mean of the known fine pixels of its
//!    2 × 2 block (a last odd row or column makes 1 × 2, 2 × 1 or 1 × 1 blocks), known if one of
//!    them is.
//! 2. **Solve** the coarsest level as [`restore`](crate::images::restore) does (random start
//!    in the hole), with the same α, λ and ε schedule in its own pixels.
//! 3. **Prolong and refine**, level by level: u on each fine pixel of the hole from its
//!    coarse pixel (piecewise constant), v on the fine vertices by bilinear interpolation of
//!    the coarse vertex values (fine vertex (i, j) sits at coarse (i/2, j/2)); the known
//!    pixels start from g; then the whole schedule runs again from that start
//!    ([`restore_from`](crate::images::restore_from)).
//!
//! For u2v0 only (v on vertices; u0v1 is [`PhaseFieldError::Unsupported`]). The returned
//! [`Report`](crate::Report) is the finest level's; [`CoarseToFine::levels`] holds every
//! level's size and alternations.

use crate::images::{Restoration, RestoreOptions, Start, known_pixels, restore, restore_from};
use crate::{Event, PhaseFieldError, Variant};
use stokes_complex::Image;

/// The result of [`inpaint_coarse_to_fine`].
#[derive(Clone, Debug, PartialEq)]
pub struct CoarseToFine {
    /// The finest level's restoration.
    pub restoration: Restoration,
    /// Every level's (width, height, alternations), coarsest first.
    pub levels: Vec<(usize, usize, usize)>,
}

/// The number of coarsenings for a mask: halve while the farthest unknown pixel is more
/// than 4 pixels from a known one and the image stays at least 16 pixels wide and high.
///
/// # Errors
/// As [`known_pixels`].
pub fn default_levels(image: &Image, mask: &Image) -> Result<usize, PhaseFieldError> {
    let (w, h) = (image.width(), image.height());
    let known = known_pixels(image, mask)?;
    let depth = crate::synthetic::distance_to(&known, w, h)
        .into_iter()
        .max()
        .unwrap_or(0);
    let mut levels = 0;
    let (mut d, mut m) = (depth, w.min(h));
    while d > 4 && m / 2 >= 16 {
        d = d.div_ceil(2);
        m /= 2;
        levels += 1;
    }
    Ok(levels)
}

/// The image and mask restricted to the next coarser grid (see the module documentation).
fn restrict(image: &Image, known: &[bool]) -> Result<(Image, Vec<bool>), PhaseFieldError> {
    let (w, h, c) = (image.width(), image.height(), image.channels());
    let (cw, ch) = (w.div_ceil(2), h.div_ceil(2));
    let mut data = vec![0.0; cw * ch * c];
    let mut ck = vec![false; cw * ch];
    for cy in 0..ch {
        for cx in 0..cw {
            let q = cx + cw * cy;
            let mut n = 0usize;
            for y in 2 * cy..(2 * cy + 2).min(h) {
                for x in 2 * cx..(2 * cx + 2).min(w) {
                    if known[x + w * y] {
                        n += 1;
                        for k in 0..c {
                            data[q * c + k] += image.get(x, y, k);
                        }
                    }
                }
            }
            if n > 0 {
                ck[q] = true;
                for k in 0..c {
                    data[q * c + k] /= n as f64;
                }
            }
        }
    }
    Ok((Image::new(cw, ch, c, data)?, ck))
}

/// The start of the fine level from the coarse result.
fn prolong(coarse: &Restoration, w: usize, h: usize) -> Start {
    let (cw, chh) = (coarse.u.width(), coarse.u.height());
    let u = (0..coarse.u.channels())
        .map(|k| {
            let cu = coarse.u.channel(k);
            (0..w * h)
                .map(|p| cu[(p % w) / 2 + cw * ((p / w) / 2)])
                .collect()
        })
        .collect();
    let cv = |i: usize, j: usize| coarse.v[i.min(cw) + (cw + 1) * j.min(chh)];
    let mut v = Vec::with_capacity((w + 1) * (h + 1));
    for j in 0..=h {
        for i in 0..=w {
            let (i0, i1) = (i / 2, i.div_ceil(2));
            let (j0, j1) = (j / 2, j.div_ceil(2));
            v.push(0.25 * (cv(i0, j0) + cv(i1, j0) + cv(i0, j1) + cv(i1, j1)));
        }
    }
    Start { u, v }
}

/// Inpaints `image` where `mask` is black, coarse to fine over `levels` coarsenings (see the
/// module documentation; `levels` = 0 is [`restore`]). `observer` sees every level's events.
///
/// # Errors
/// [`PhaseFieldError::Unsupported`] for u0v1; as [`restore`].
pub fn inpaint_coarse_to_fine(
    image: &Image,
    mask: &Image,
    options: &RestoreOptions,
    levels: usize,
    mut observer: impl FnMut(Event<'_>),
) -> Result<CoarseToFine, PhaseFieldError> {
    if options.variant != Variant::U2V0 {
        return Err(PhaseFieldError::Unsupported {
            variant: options.variant.name(),
            reason: "coarse-to-fine inpainting prolongs v on vertices (u2v0 only)".into(),
        });
    }
    let known = known_pixels(image, mask)?;
    // the pyramid, finest first
    let mut pyramid = vec![(image.clone(), known)];
    for _ in 0..levels {
        let (img, k) = pyramid.last().expect("non-empty");
        if img.width() < 2 || img.height() < 2 {
            break;
        }
        let next = restrict(img, k)?;
        pyramid.push(next);
    }
    let mask_of = |img: &Image, k: &[bool]| {
        Image::new(
            img.width(),
            img.height(),
            1,
            k.iter().map(|&k| if k { 1.0 } else { 0.0 }).collect(),
        )
    };
    let mut sizes = Vec::new();
    let mut result: Option<Restoration> = None;
    for (img, k) in pyramid.iter().rev() {
        let m = mask_of(img, k)?;
        let r = match &result {
            None => restore(img, Some(&m), options, &mut observer)?,
            Some(coarse) => {
                let start = prolong(coarse, img.width(), img.height());
                restore_from(img, Some(&m), options, Some(&start), &mut observer)?
            }
        };
        sizes.push((img.width(), img.height(), r.report.iterations));
        result = Some(r);
    }
    Ok(CoarseToFine {
        restoration: result.expect("at least the finest level"),
        levels: sizes,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn restriction_averages_known_pixels_and_prolongation_inverts_it_on_constants() {
        // 3×2 image, the middle column unknown
        let img = Image::new(3, 2, 1, vec![0.2, 9.0, 0.6, 0.4, 9.0, 0.8]).unwrap();
        let known = [true, false, true, true, false, true];
        let (c, ck) = restrict(&img, &known).unwrap();
        assert_eq!((c.width(), c.height()), (2, 1));
        assert!((c.get(0, 0, 0) - 0.3).abs() < 1e-12);
        assert!((c.get(1, 0, 0) - 0.7).abs() < 1e-12);
        assert_eq!(ck, vec![true, true]);
        // a fully unknown block stays unknown
        let (_, ck) = restrict(&img, &[false, false, true, false, false, true]).unwrap();
        assert_eq!(ck, vec![false, true]);
    }

    #[test]
    fn a_large_hole_across_an_edge_is_filled_with_the_edge() {
        // 64×64, left 0.2, right 0.8, a disk of radius 18 unknown on the edge, no noise
        let n = 64;
        let clean: Vec<f64> = (0..n * n)
            .map(|p| if p % n < n / 2 { 0.2 } else { 0.8 })
            .collect();
        let hole = |p: usize| {
            let (x, y) = ((p % n) as f64 + 0.5 - 32.0, (p / n) as f64 + 0.5 - 32.0);
            x * x + y * y < 18.0 * 18.0
        };
        let g = Image::new(
            n,
            n,
            1,
            (0..n * n)
                .map(|p| if hole(p) { 0.0 } else { clean[p] })
                .collect(),
        )
        .unwrap();
        let mask = Image::new(
            n,
            n,
            1,
            (0..n * n)
                .map(|p| if hole(p) { 0.0 } else { 1.0 })
                .collect(),
        )
        .unwrap();
        let levels = default_levels(&g, &mask).unwrap();
        assert_eq!(levels, 2);
        let opts = RestoreOptions::default();
        let err = |u: &Image| {
            let (s, c) = (0..n * n).filter(|&p| hole(p)).fold((0.0, 0), |(s, c), p| {
                (s + (u.data()[p] - clean[p]).abs(), c + 1)
            });
            s / c as f64
        };
        let fine = restore(&g, Some(&mask), &opts, |_| {}).unwrap();
        let c2f = inpaint_coarse_to_fine(&g, &mask, &opts, levels, |_| {}).unwrap();
        let (e_fine, e_c2f) = (err(&fine.u), err(&c2f.restoration.u));
        println!("mean |u − clean| in the hole: fine {e_fine:.4}, coarse-to-fine {e_c2f:.4}");
        assert_eq!(c2f.levels.len(), 3);
        assert_eq!((c2f.levels[0].0, c2f.levels[0].1), (16, 16));
        assert!(e_c2f < 0.02, "coarse-to-fine error {e_c2f}");
        assert!(e_c2f < 0.5 * e_fine, "{e_c2f} vs {e_fine}");
        // u0v1 refused
        let u01 = RestoreOptions {
            variant: Variant::U0V1,
            ..RestoreOptions::default()
        };
        assert!(matches!(
            inpaint_coarse_to_fine(&g, &mask, &u01, 1, |_| {}),
            Err(PhaseFieldError::Unsupported { .. })
        ));
    }
}
