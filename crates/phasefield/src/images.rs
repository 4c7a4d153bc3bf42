//! Ambrosio–Tortorelli on raster images: restoration, denoising, inpainting, and the
//! measures (PSNR, SNR) to judge them.
//!
//! An [`Image`] (values in [0, 1], 1 or 3 channels) becomes the data g of an [`AtModel`] on
//! its pixel grid with unit spacing h = 1, so every Hodge star is 1 inside and ½ or ¼ on the
//! border (dual cells are clipped to the image):
//!
//! * [`Variant::U2V0`]: the pixels are the 2-cells of the `w × h` grid (`Image::grid`),
//!   v lives on its `(w+1)(h+1)` vertices;
//! * [`Variant::U0V1`]: the pixels are the vertices of a `(w−1) × (h−1)` grid (pixel
//!   `(x, y)` is vertex `x + w·y`), v lives on its edges.

use crate::model::{Alpha, AtModel, DEFAULT_ALPHA, Event, Report, Schedule, Variant};
use crate::{PhaseFieldError, SolverStrategy};
use stokes_complex::{CellComplex, CubicalComplex, Image};
use stokes_dec::{Calculus, Dim2};

/// The parameters of an image restoration.
#[derive(Clone, Debug, PartialEq)]
pub struct RestoreOptions {
    /// The layout. Default u2v0.
    pub variant: Variant,
    /// The fidelity weight α (on known pixels). Default [`DEFAULT_ALPHA`].
    pub alpha: f64,
    /// ε, λ and the stopping rule.
    pub schedule: Schedule,
    /// The linear solver.
    pub solver: SolverStrategy,
    /// Seed of the random start of u inside an inpainting mask.
    pub seed: u64,
}

impl Default for RestoreOptions {
    fn default() -> Self {
        RestoreOptions {
            variant: Variant::U2V0,
            alpha: DEFAULT_ALPHA,
            schedule: Schedule::default(),
            solver: SolverStrategy::default(),
            seed: 1,
        }
    }
}

/// The result of λ's run in a scale space.
#[derive(Clone, Debug, PartialEq)]
pub struct Snapshot {
    /// λ.
    pub lambda: f64,
    /// u as an image.
    pub u: Image,
    /// v on the cells of the complex (vertices for u2v0, edges for u0v1).
    pub v: Vec<f64>,
}

/// The result of [`restore`].
#[derive(Clone, Debug, PartialEq)]
pub struct Restoration {
    /// The layout used.
    pub variant: Variant,
    /// The restored image u (unclamped; [`quantize`] gives what a file holds).
    pub u: Image,
    /// v on the cells of the complex (vertices for u2v0, edges for u0v1).
    pub v: Vec<f64>,
    /// v per pixel ([`pixel_v`]): low on discontinuities, about 1 elsewhere.
    pub pixel_v: Vec<f64>,
    /// One snapshot per λ of the schedule (the last one is `u`, `v`).
    pub snapshots: Vec<Snapshot>,
    /// Energies, stages, solver counters, time.
    pub report: Report,
}

impl Restoration {
    /// The discontinuity map: v per pixel as a grey image (black on edges).
    pub fn edge_image(&self) -> Image {
        let w = self.u.width();
        let h = self.u.height();
        Image::new(
            w,
            h,
            1,
            self.pixel_v.iter().map(|v| v.clamp(0.0, 1.0)).collect(),
        )
        .expect("one finite value per pixel")
    }
}

/// Which pixels are known: a mask image of the same size, 0 (black, in every channel) for
/// unknown pixels and anything > 0 for known ones.
///
/// # Errors
/// [`PhaseFieldError::SizeMismatch`] if the sizes differ.
pub fn known_pixels(image: &Image, mask: &Image) -> Result<Vec<bool>, PhaseFieldError> {
    same_size("mask", image, mask)?;
    let c = mask.channels();
    Ok(mask
        .data()
        .chunks(c)
        .map(|px| px.iter().any(|&x| x > 0.0))
        .collect())
}

fn same_size(what: &'static str, a: &Image, b: &Image) -> Result<(), PhaseFieldError> {
    if a.width() != b.width() || a.height() != b.height() {
        return Err(PhaseFieldError::SizeMismatch {
            what,
            width: a.width(),
            height: a.height(),
            got_width: b.width(),
            got_height: b.height(),
        });
    }
    Ok(())
}

/// The complex whose u-cells are the pixels, for a layout: the `w × h` pixel grid (u2v0) or
/// the `(w−1) × (h−1)` grid whose vertices are the pixels (u0v1).
///
/// # Errors
/// [`PhaseFieldError::Unsupported`] for u0v1 on an image narrower or lower than 2 pixels;
/// the grid's own size limits.
pub fn image_complex(
    width: usize,
    height: usize,
    variant: Variant,
) -> Result<CubicalComplex, PhaseFieldError> {
    match variant {
        Variant::U2V0 => Ok(CubicalComplex::grid(&[width, height], 1.0)?),
        Variant::U0V1 => {
            if width < 2 || height < 2 {
                return Err(PhaseFieldError::Unsupported {
                    variant: "u0v1",
                    reason: format!(
                        "the pixels are the vertices of a (w−1)×(h−1) grid; {width}×{height} has no 2-cell"
                    ),
                });
            }
            Ok(CubicalComplex::grid(&[width - 1, height - 1], 1.0)?)
        }
    }
}

/// v per pixel: for u2v0 the mean over the pixel's four corner vertices; for u0v1, where
/// the pixel is a vertex and v lives on the edges between pixels, the smallest v over the
/// edges at the pixel (a pixel is on a discontinuity when one of its links is cut; the mean
/// of four links, one of them cut, would stay near ¾).
///
/// # Errors
/// [`PhaseFieldError::LengthMismatch`] if `v` does not have one value per v-cell.
pub fn pixel_v(
    width: usize,
    height: usize,
    variant: Variant,
    v: &[f64],
) -> Result<Vec<f64>, PhaseFieldError> {
    let c = image_complex(width, height, variant)?;
    let nv = c.num_cells(variant.v_degree());
    if v.len() != nv {
        return Err(PhaseFieldError::LengthMismatch {
            what: "v values (one per v-cell)",
            expected: nv,
            got: v.len(),
        });
    }
    Ok(match variant {
        Variant::U2V0 => (0..c.num_cells(2))
            .map(|p| {
                let vs = c.cell_vertices(2, p);
                vs.iter().map(|&q| v[q as usize]).sum::<f64>() / vs.len() as f64
            })
            .collect(),
        Variant::U0V1 => {
            let mut low = vec![f64::INFINITY; c.num_cells(0)];
            for e in 0..c.num_cells(1) {
                for q in c.cell_vertices(1, e) {
                    low[q as usize] = low[q as usize].min(v[e]);
                }
            }
            low.iter()
                .map(|&x| if x.is_finite() { x } else { 1.0 })
                .collect()
        }
    })
}

/// Restores an image with the Ambrosio–Tortorelli model: denoising without a mask,
/// inpainting with one ([`known_pixels`]: α = 0 on the unknown pixels, where u starts from
/// uniform random values, as in Foare, Lachaud, Talbot 2016). `observer` sees the model's events
/// (progress).
///
/// # Errors
/// [`PhaseFieldError::SizeMismatch`] for a mask of another size, the schedule's and the
/// model's errors.
pub fn restore(
    image: &Image,
    mask: Option<&Image>,
    options: &RestoreOptions,
    observer: impl FnMut(Event<'_>),
) -> Result<Restoration, PhaseFieldError> {
    restore_from(image, mask, options, None, observer)
}

/// A starting state for [`restore_from`]: u per channel on the pixels (used on the unknown
/// pixels only; the known ones start at g) and v on the v-cells.
#[derive(Clone, Debug, PartialEq)]
pub struct Start {
    /// u per channel, one value per pixel.
    pub u: Vec<Vec<f64>>,
    /// v, one value per v-cell of [`image_complex`].
    pub v: Vec<f64>,
}

/// [`restore`] from a given start instead of (u = g with random values where unknown,
/// v = 1), as the coarse-to-fine inpainting ([`crate::coarse_to_fine`]) needs.
///
/// # Errors
/// As [`restore`], and [`PhaseFieldError::LengthMismatch`] for a start of the wrong size.
pub fn restore_from(
    image: &Image,
    mask: Option<&Image>,
    options: &RestoreOptions,
    start: Option<&Start>,
    mut observer: impl FnMut(Event<'_>),
) -> Result<Restoration, PhaseFieldError> {
    options.schedule.validate()?;
    crate::error::positive("alpha", options.alpha)?;
    let (w, h) = (image.width(), image.height());
    let known = match mask {
        Some(m) => Some(known_pixels(image, m)?),
        None => None,
    };
    let complex = image_complex(w, h, options.variant)?;
    let calc = Calculus::<_, Dim2>::new(&complex)?;
    let channels: Vec<Vec<f64>> = (0..image.channels()).map(|c| image.channel(c)).collect();
    let alpha = match &known {
        None => Alpha::PerCell(vec![options.alpha; w * h]),
        Some(k) => Alpha::PerCell(
            k.iter()
                .map(|&k| if k { options.alpha } else { 0.0 })
                .collect(),
        ),
    };
    let mut model = AtModel::with_solver(&calc, options.variant, &channels, alpha, options.solver)?;
    if let Some(st) = start {
        let k = known.clone().unwrap_or_else(|| vec![true; w * h]);
        let u: Vec<Vec<f64>> = channels
            .iter()
            .zip(&st.u)
            .map(|(ch, su)| {
                ch.iter()
                    .zip(&k)
                    .zip(su)
                    .map(|((&g, &k), &s)| if k { g } else { s })
                    .collect()
            })
            .collect();
        if st.u.len() != channels.len() || st.u.iter().any(|c| c.len() != w * h) {
            return Err(PhaseFieldError::LengthMismatch {
                what: "start u (one value per pixel and channel)",
                expected: w * h * channels.len(),
                got: st.u.iter().map(Vec::len).sum(),
            });
        }
        model.set_u(u)?;
        model.set_v(st.v.clone())?;
    } else if let Some(k) = &known {
        let mut rng = crate::synthetic::Rng::new(options.seed);
        let u: Vec<Vec<f64>> = channels
            .iter()
            .map(|ch| {
                ch.iter()
                    .zip(k)
                    .map(|(&g, &k)| if k { g } else { rng.uniform() })
                    .collect()
            })
            .collect();
        model.set_u(u)?;
    }
    let mut snapshots = Vec::new();
    let report = model.solve(&options.schedule, |e| {
        if let Event::LambdaDone { lambda, u, v, .. } = &e {
            snapshots.push((*lambda, u.to_vec(), v.to_vec()));
        }
        observer(e);
    })?;
    let to_image = |u: &[Vec<f64>]| Image::from_channels(w, h, u);
    let snapshots = snapshots
        .into_iter()
        .map(|(lambda, u, v)| {
            Ok(Snapshot {
                lambda,
                u: to_image(&u)?,
                v,
            })
        })
        .collect::<Result<Vec<_>, PhaseFieldError>>()?;
    let u = to_image(model.u())?;
    let v = model.v().to_vec();
    let pv = pixel_v(w, h, options.variant, &v)?;
    Ok(Restoration {
        variant: options.variant,
        u,
        v,
        pixel_v: pv,
        snapshots,
        report,
    })
}

/// The image as an 8- or 16-bit file holds it: values clamped to [0, 1] and rounded to
/// `bits` bits (the rounding of `stokes_complex::raster::write_image`).
///
/// # Errors
/// [`PhaseFieldError::InvalidParameter`] for a bit depth other than 8 or 16.
pub fn quantize(image: &Image, bits: u8) -> Result<Image, PhaseFieldError> {
    let m = match bits {
        8 => 255.0,
        16 => 65535.0,
        _ => {
            return Err(PhaseFieldError::InvalidParameter {
                name: "bits",
                value: bits.to_string(),
                reason: "8 or 16",
            });
        }
    };
    Ok(Image::new(
        image.width(),
        image.height(),
        image.channels(),
        image
            .data()
            .iter()
            .map(|&v| (v.clamp(0.0, 1.0) * m).round() / m)
            .collect(),
    )?)
}

fn mse(image: &Image, reference: &Image) -> Result<f64, PhaseFieldError> {
    same_size("reference", image, reference)?;
    if image.channels() != reference.channels() {
        return Err(PhaseFieldError::ChannelMismatch {
            what: "reference",
            expected: image.channels(),
            got: reference.channels(),
        });
    }
    let n = image.data().len() as f64;
    Ok(image
        .data()
        .iter()
        .zip(reference.data())
        .map(|(a, b)| (a - b) * (a - b))
        .sum::<f64>()
        / n)
}

/// PSNR = 10·log₁₀(1/MSE) in dB, the MSE over all pixels and channels of [0, 1] values
/// (infinite for equal images). Quantise first ([`quantize`]) to measure a file's content.
///
/// # Errors
/// [`PhaseFieldError::SizeMismatch`], [`PhaseFieldError::ChannelMismatch`].
pub fn psnr(image: &Image, reference: &Image) -> Result<f64, PhaseFieldError> {
    Ok(-10.0 * mse(image, reference)?.log10())
}

/// SNR = 10·log₁₀(Σ ref² / Σ (x − ref)²) in dB: signal power over error power, over all
/// pixels and channels.
///
/// # Errors
/// As [`psnr`].
pub fn snr(image: &Image, reference: &Image) -> Result<f64, PhaseFieldError> {
    let e = mse(image, reference)?;
    let n = reference.data().len() as f64;
    let s = reference.data().iter().map(|x| x * x).sum::<f64>() / n;
    Ok(10.0 * (s / e).log10())
}
