//! Segmentation by the discontinuity field, and the scale space over λ.

use stokes_complex::Image;
use stokes_phasefield::images::{self, RestoreOptions};
use stokes_phasefield::segment::{self, SegmentOptions};
use stokes_phasefield::{Schedule, Variant, synthetic};

fn restore_and_segment(noisy: &Image, variant: Variant) -> segment::Segmentation {
    let options = RestoreOptions {
        variant,
        ..RestoreOptions::default()
    };
    let r = images::restore(noisy, None, &options, |_| {}).unwrap();
    segment::segment_image(
        noisy.width(),
        noisy.height(),
        variant,
        &r.v,
        &SegmentOptions::default(),
    )
    .unwrap()
}

/// Fraction of pixels whose region is the majority region of their true label.
fn agreement(seg: &segment::Segmentation, truth: &[usize], k: usize) -> f64 {
    let mut ok = 0;
    for t in 0..k {
        let mut votes = std::collections::HashMap::new();
        for (p, &l) in truth.iter().enumerate() {
            if l == t {
                *votes.entry(seg.labels[p]).or_insert(0usize) += 1;
            }
        }
        ok += votes.values().max().copied().unwrap_or(0);
    }
    ok as f64 / truth.len() as f64
}

#[test]
fn segmentation_of_k_flat_regions_finds_k_regions() {
    // the five-region scene (background and four shapes), grey and colour
    let n = 96;
    let truth = synthetic::scene_labels(n, n);
    for channels in [1, 3] {
        let clean = synthetic::shapes(n, n, channels);
        let noisy = images::quantize(&synthetic::gaussian_noise(&clean, 0.1, 21), 8).unwrap();
        for variant in [Variant::U2V0, Variant::U0V1] {
            let seg = restore_and_segment(&noisy, variant);
            assert_eq!(
                seg.regions, 5,
                "{channels} channels, {variant}: {:?}",
                seg.sizes
            );
            assert_eq!(seg.sizes.iter().sum::<usize>(), n * n);
            let a = agreement(&seg, &truth, 5);
            eprintln!("{channels} channels, {variant}: agreement {a:.4}");
            // measured 0.9987, 0.9996 (grey u2v0, u0v1), 0.9975, 0.9997 (colour)
            assert!(a > 0.995, "{channels} channels, {variant}: agreement {a}");
        }
    }
    // three vertical bands: three regions
    let (w, h) = (80, 48);
    let band = |x: usize| {
        if x < 25 {
            0
        } else if x < 52 {
            1
        } else {
            2
        }
    };
    let levels = [0.2, 0.7, 0.35];
    let clean = Image::new(w, h, 1, (0..w * h).map(|p| levels[band(p % w)]).collect()).unwrap();
    let noisy = images::quantize(&synthetic::gaussian_noise(&clean, 0.1, 4), 8).unwrap();
    let seg = restore_and_segment(&noisy, Variant::U2V0);
    assert_eq!(seg.regions, 3, "{:?}", seg.sizes);
    let truth: Vec<usize> = (0..w * h).map(|p| band(p % w)).collect();
    let a = agreement(&seg, &truth, 3);
    eprintln!("three bands: agreement {a:.4}");
    assert!(a > 0.999, "three bands: agreement {a}");
    // the label image has distinct colours for the regions
    let img = segment::label_image(&seg.labels, w, h).unwrap();
    assert_eq!(img.channels(), 3);
    let colour = |x: usize| (0..3).map(|c| img.get(x, 10, c)).collect::<Vec<_>>();
    assert_ne!(colour(5), colour(40));
    assert_ne!(colour(40), colour(70));
    assert_ne!(colour(5), colour(70));
}

#[test]
fn a_scale_space_over_decreasing_lambda() {
    let n = 64;
    let clean = synthetic::shapes(n, n, 1);
    let noisy = images::quantize(&synthetic::gaussian_noise(&clean, 0.1, 8), 8).unwrap();
    let options = RestoreOptions {
        schedule: Schedule {
            lambdas: vec![0.08, 0.04, 0.02, 0.01],
            ..Schedule::default()
        },
        ..RestoreOptions::default()
    };
    let r = images::restore(&noisy, None, &options, |_| {}).unwrap();
    assert_eq!(r.snapshots.len(), 4);
    assert_eq!(r.snapshots[3].u, r.u);
    // smaller λ: more discontinuity set (lower total v), more regions
    let total: Vec<f64> = r.snapshots.iter().map(|s| s.v.iter().sum()).collect();
    assert!(total.windows(2).all(|w| w[1] < w[0]), "{total:?}");
    let regions: Vec<usize> = r
        .snapshots
        .iter()
        .map(|s| {
            segment::segment_image(n, n, Variant::U2V0, &s.v, &SegmentOptions::default())
                .unwrap()
                .regions
        })
        .collect();
    assert!(regions.windows(2).all(|w| w[1] >= w[0]), "{regions:?}");
    assert_eq!(*regions.last().unwrap(), 5);
    assert!(regions[0] < 5, "{regions:?}");
}
