//! Raster images as data on pixel grids, and (feature `image`) PNG / PGM / PPM files.

use crate::{ComplexError, CubicalComplex};

/// A raster image of `width × height` pixels with 1 (gray) or 3 (RGB) channels, values in
/// [0, 1], stored row by row from the top row, channels interleaved.
///
/// Pixel `(x, y)` (column x, row y) is 2-cell `x + width·y` of [`Image::grid`], so a channel
/// is directly a primal 2-form (one value per pixel) on that grid.
#[derive(Clone, Debug, PartialEq)]
pub struct Image {
    width: usize,
    height: usize,
    channels: usize,
    data: Vec<f64>,
}

impl Image {
    /// Wraps pixel values.
    ///
    /// # Errors
    /// [`ComplexError::InvalidGrid`] for a zero size or a channel count other than 1 or 3,
    /// [`ComplexError::LengthMismatch`] if `data` does not hold `width·height·channels` values,
    /// [`ComplexError::InvalidParameter`] for a value that is not finite.
    pub fn new(
        width: usize,
        height: usize,
        channels: usize,
        data: Vec<f64>,
    ) -> Result<Self, ComplexError> {
        if width == 0 || height == 0 {
            return Err(ComplexError::InvalidGrid(format!(
                "image size {width}×{height} is empty"
            )));
        }
        if channels != 1 && channels != 3 {
            return Err(ComplexError::InvalidGrid(format!(
                "{channels} channels; 1 (gray) or 3 (RGB) are supported"
            )));
        }
        let n = width
            .checked_mul(height)
            .and_then(|v| v.checked_mul(channels))
            .ok_or_else(|| ComplexError::InvalidGrid("image size overflows".into()))?;
        if data.len() != n {
            return Err(ComplexError::LengthMismatch {
                what: "pixel values",
                expected: n,
                got: data.len(),
            });
        }
        if let Some(i) = data.iter().position(|v| !v.is_finite()) {
            return Err(ComplexError::InvalidParameter {
                name: "pixel value",
                value: format!("{} at pixel {}", data[i], i / channels),
                reason: "must be finite",
            });
        }
        Ok(Image {
            width,
            height,
            channels,
            data,
        })
    }

    /// An image from one vector per channel (each `width·height` values, row-major).
    ///
    /// # Errors
    /// As [`new`](Self::new).
    pub fn from_channels(
        width: usize,
        height: usize,
        channels: &[Vec<f64>],
    ) -> Result<Self, ComplexError> {
        let nc = channels.len();
        let n = width.saturating_mul(height);
        if let Some(c) = channels.iter().find(|c| c.len() != n) {
            return Err(ComplexError::LengthMismatch {
                what: "channel values",
                expected: n,
                got: c.len(),
            });
        }
        let mut data = Vec::with_capacity(n * nc);
        for p in 0..n {
            for c in channels {
                data.push(c[p]);
            }
        }
        Self::new(width, height, nc, data)
    }

    /// Width in pixels.
    pub fn width(&self) -> usize {
        self.width
    }

    /// Height in pixels.
    pub fn height(&self) -> usize {
        self.height
    }

    /// Number of channels (1 or 3).
    pub fn channels(&self) -> usize {
        self.channels
    }

    /// The interleaved values.
    pub fn data(&self) -> &[f64] {
        &self.data
    }

    /// Channel `c` of pixel `(x, y)`.
    ///
    /// # Panics
    /// Out of range.
    pub fn get(&self, x: usize, y: usize, c: usize) -> f64 {
        self.data[(x + self.width * y) * self.channels + c]
    }

    /// Channel `c` as one value per pixel (a 2-form on [`grid`](Self::grid)).
    ///
    /// # Panics
    /// If `c >= channels()`.
    pub fn channel(&self, c: usize) -> Vec<f64> {
        assert!(c < self.channels, "channel {c} out of range");
        self.data
            .iter()
            .skip(c)
            .step_by(self.channels)
            .copied()
            .collect()
    }

    /// The image's pixel grid: `width × height` 2-cells of side `spacing`.
    ///
    /// # Errors
    /// Size limits of [`CubicalComplex`].
    pub fn grid(&self, spacing: f64) -> Result<CubicalComplex, ComplexError> {
        CubicalComplex::grid(&[self.width, self.height], spacing)
    }
}

#[cfg(feature = "image")]
mod files {
    use super::Image;
    use crate::io::{IoError, write_atomic};
    use std::path::Path;

    fn format_of(path: &Path) -> Result<image::ImageFormat, IoError> {
        let ext = path
            .extension()
            .and_then(|e| e.to_str())
            .map(|e| e.to_ascii_lowercase())
            .unwrap_or_default();
        match ext.as_str() {
            "png" => Ok(image::ImageFormat::Png),
            "pgm" | "ppm" | "pnm" | "pbm" => Ok(image::ImageFormat::Pnm),
            _ => Err(IoError::UnsupportedFormat(format!(
                "image extension '.{ext}' of {} (supported: .png, .pgm, .ppm, .pnm)",
                path.display()
            ))),
        }
    }

    /// The most samples (pixels × channels after conversion: 1 for gray, 3 for colour) that
    /// [`decode_image`] accepts: 2²⁶, so that the `f64` values take at most 512 MiB. A PNG
    /// compresses a uniform image about a thousandfold, so without a cap a file of a few
    /// hundred kilobytes could ask for gigabytes.
    pub const MAX_IMAGE_SAMPLES: usize = 1 << 26;

    /// Decodes an image from bytes in the given format: gray images (with or without
    /// alpha) give 1 channel, colour images 3 (alpha dropped); 8- and 16-bit samples are
    /// scaled to [0, 1] exactly (v/255, v/65535).
    ///
    /// The size in the header is checked against [`MAX_IMAGE_SAMPLES`] before any pixel is
    /// decoded.
    ///
    /// # Errors
    /// [`IoError::Parse`] for a corrupt or truncated file; [`IoError::Unsupported`] for an
    /// image of more than [`MAX_IMAGE_SAMPLES`] samples.
    pub fn decode_image(bytes: &[u8], format: image::ImageFormat) -> Result<Image, IoError> {
        use image::ImageDecoder;
        let parse = |e: image::ImageError| IoError::Parse {
            format: "image",
            line: 0,
            message: e.to_string(),
        };
        let decoder = image::ImageReader::with_format(std::io::Cursor::new(bytes), format)
            .into_decoder()
            .map_err(parse)?;
        let (w, h) = decoder.dimensions();
        let channels = if decoder.color_type().has_color() {
            3
        } else {
            1
        };
        let samples = (w as u64) * (h as u64) * channels;
        if samples > MAX_IMAGE_SAMPLES as u64 {
            return Err(IoError::Unsupported {
                format: "image",
                message: format!(
                    "{w} × {h} × {channels} = {samples} samples exceed the limit of {MAX_IMAGE_SAMPLES}"
                ),
            });
        }
        let img = image::DynamicImage::from_decoder(decoder).map_err(parse)?;
        let (w, h) = (img.width() as usize, img.height() as usize);
        let gray = !img.color().has_color();
        let data: Vec<f64> = if gray {
            img.to_luma16()
                .into_raw()
                .iter()
                .map(|&v| v as f64 / 65535.0)
                .collect()
        } else {
            img.to_rgb16()
                .into_raw()
                .iter()
                .map(|&v| v as f64 / 65535.0)
                .collect()
        };
        Ok(Image::new(w, h, if gray { 1 } else { 3 }, data)?)
    }

    /// Reads a PNG, PGM or PPM file (chosen by extension); see [`decode_image`].
    ///
    /// # Errors
    /// [`IoError::Io`], [`IoError::UnsupportedFormat`], [`IoError::Parse`].
    pub fn read_image(path: &Path) -> Result<Image, IoError> {
        let format = format_of(path)?;
        let bytes = std::fs::read(path).map_err(|source| IoError::Io {
            path: path.to_path_buf(),
            source,
        })?;
        decode_image(&bytes, format)
    }

    /// Writes an image as PNG, PGM or PPM (by extension) with 8 or 16 bits per sample,
    /// values clamped to [0, 1] and rounded; written whole or not at all.
    ///
    /// # Errors
    /// [`IoError::UnsupportedFormat`], [`IoError::Unsupported`] for a bit depth other than 8
    /// or 16 or a colour image to `.pgm`, [`IoError::Io`].
    pub fn write_image(path: &Path, img: &Image, bits: u8) -> Result<(), IoError> {
        let format = format_of(path)?;
        let ext = path
            .extension()
            .and_then(|e| e.to_str())
            .unwrap_or_default()
            .to_ascii_lowercase();
        if ext == "pgm" && img.channels() != 1 {
            return Err(IoError::Unsupported {
                format: "pgm",
                message: "a colour image cannot be written as PGM; use .ppm or .png".into(),
            });
        }
        let bytes = encode_image(img, format, bits)?;
        write_atomic(path, |w| {
            w.write_all(&bytes).map_err(|source| IoError::Io {
                path: path.to_path_buf(),
                source,
            })
        })
    }

    /// Encodes an image in the given format (PNG, or PNM: PGM for 1 channel, PPM for 3)
    /// with 8 or 16 bits per sample, values clamped to [0, 1] and rounded (v·255 or
    /// v·65535), so that [`decode_image`] of a 16-bit encoding of a decoded image gives the
    /// same values back.
    ///
    /// # Errors
    /// [`IoError::Unsupported`] for a bit depth other than 8 or 16, or when the encoder
    /// refuses the image.
    pub fn encode_image(
        img: &Image,
        format: image::ImageFormat,
        bits: u8,
    ) -> Result<Vec<u8>, IoError> {
        let (w, h) = (img.width() as u32, img.height() as u32);
        let q = |v: f64, m: f64| (v.clamp(0.0, 1.0) * m).round();
        let dynimg = match (bits, img.channels()) {
            (8, 1) => image::DynamicImage::ImageLuma8(
                image::GrayImage::from_raw(
                    w,
                    h,
                    img.data().iter().map(|&v| q(v, 255.0) as u8).collect(),
                )
                .ok_or_else(|| unsupported("buffer size"))?,
            ),
            (8, _) => image::DynamicImage::ImageRgb8(
                image::RgbImage::from_raw(
                    w,
                    h,
                    img.data().iter().map(|&v| q(v, 255.0) as u8).collect(),
                )
                .ok_or_else(|| unsupported("buffer size"))?,
            ),
            (16, 1) => image::DynamicImage::ImageLuma16(
                image::ImageBuffer::from_raw(
                    w,
                    h,
                    img.data().iter().map(|&v| q(v, 65535.0) as u16).collect(),
                )
                .ok_or_else(|| unsupported("buffer size"))?,
            ),
            (16, _) => image::DynamicImage::ImageRgb16(
                image::ImageBuffer::from_raw(
                    w,
                    h,
                    img.data().iter().map(|&v| q(v, 65535.0) as u16).collect(),
                )
                .ok_or_else(|| unsupported("buffer size"))?,
            ),
            _ => return Err(unsupported("bit depth must be 8 or 16")),
        };
        let mut buf = std::io::Cursor::new(Vec::new());
        dynimg
            .write_to(&mut buf, format)
            .map_err(|e| IoError::Unsupported {
                format: "image",
                message: e.to_string(),
            })?;
        Ok(buf.into_inner())
    }

    fn unsupported(m: &str) -> IoError {
        IoError::Unsupported {
            format: "image",
            message: m.to_string(),
        }
    }

    /// Reads a volume from a directory of PNG/PGM slices, one per z, in lexicographic order of
    /// file name; all slices must have the same size; gray values are scaled to 8 bits (colour
    /// slices are converted to gray by their mean).
    ///
    /// # Errors
    /// [`IoError::Io`], [`IoError::Parse`] for an unreadable slice,
    /// [`IoError::Unsupported`] for an empty directory or slices of different sizes.
    pub fn read_png_slices(dir: &Path) -> Result<crate::io::vol::GrayVolume, IoError> {
        let io = |source| IoError::Io {
            path: dir.to_path_buf(),
            source,
        };
        let mut files: Vec<_> = std::fs::read_dir(dir)
            .map_err(io)?
            .filter_map(|e| e.ok().map(|e| e.path()))
            .filter(|p| format_of(p).is_ok())
            .collect();
        files.sort();
        if files.is_empty() {
            return Err(IoError::Unsupported {
                format: "slices",
                message: format!("no PNG/PGM slices in {}", dir.display()),
            });
        }
        let mut size = [0usize; 3];
        let mut data = Vec::new();
        for (z, f) in files.iter().enumerate() {
            let img = read_image(f)?;
            if z == 0 {
                size = [img.width(), img.height(), files.len()];
            } else if [img.width(), img.height()] != [size[0], size[1]] {
                return Err(IoError::Unsupported {
                    format: "slices",
                    message: format!(
                        "slice {} is {}×{}, the first is {}×{}",
                        f.display(),
                        img.width(),
                        img.height(),
                        size[0],
                        size[1]
                    ),
                });
            }
            let c = img.channels();
            for px in img.data().chunks(c) {
                let g = px.iter().sum::<f64>() / c as f64;
                data.push((g * 255.0).round() as u8);
            }
        }
        Ok(crate::io::vol::GrayVolume {
            size,
            data,
            spacing: 1.0,
        })
    }
}

#[cfg(feature = "image")]
#[cfg_attr(docsrs, doc(cfg(feature = "image")))]
pub use files::{
    MAX_IMAGE_SAMPLES, decode_image, encode_image, read_image, read_png_slices, write_image,
};

#[cfg(all(test, feature = "image"))]
mod tests {
    use super::*;
    use crate::io::IoError;
    use image::ImageFormat;

    fn ramp(w: usize, h: usize, c: usize) -> Image {
        let n = w * h * c;
        Image::new(
            w,
            h,
            c,
            (0..n)
                .map(|i| (i * 4099 % 65536) as f64 / 65535.0)
                .collect(),
        )
        .unwrap()
    }

    #[test]
    fn sixteen_bit_encodings_decode_to_the_same_values() {
        for format in [ImageFormat::Png, ImageFormat::Pnm] {
            for c in [1, 3] {
                let img = ramp(7, 5, c);
                let bytes = encode_image(&img, format, 16).unwrap();
                assert_eq!(decode_image(&bytes, format).unwrap(), img, "{format:?} {c}");
            }
            // 8 bits: the values k/255 survive exactly
            let img = Image::new(4, 1, 1, vec![0.0, 1.0 / 255.0, 128.0 / 255.0, 1.0]).unwrap();
            let bytes = encode_image(&img, format, 8).unwrap();
            assert_eq!(decode_image(&bytes, format).unwrap(), img);
        }
        assert!(matches!(
            encode_image(&ramp(2, 2, 1), ImageFormat::Png, 12),
            Err(IoError::Unsupported { .. })
        ));
    }

    #[test]
    fn corrupt_images_are_parse_errors() {
        let good = encode_image(&ramp(3, 3, 3), ImageFormat::Png, 8).unwrap();
        for cut in [0, 7, 20, 40, 60] {
            assert!(
                matches!(
                    decode_image(&good[..cut], ImageFormat::Png),
                    Err(IoError::Parse { .. })
                ),
                "cut at {cut}"
            );
        }
        assert!(matches!(
            decode_image(b"P5\n3 2\n255\n\x00\x01", ImageFormat::Pnm),
            Err(IoError::Parse { .. })
        ));
    }

    #[test]
    fn images_beyond_the_sample_limit_are_refused_before_decoding() {
        // 8193² = 67 125 249 > 2²⁶ samples; all zeros, so the PNG is about 70 KB
        let side = 8193u32;
        let big = image::GrayImage::new(side, side);
        let mut png = std::io::Cursor::new(Vec::new());
        big.write_to(&mut png, ImageFormat::Png).unwrap();
        let png = png.into_inner();
        assert!(png.len() < 1 << 20, "{} bytes", png.len());
        match decode_image(&png, ImageFormat::Png) {
            Err(IoError::Unsupported { message, .. }) => {
                assert!(message.contains("8193 × 8193 × 1"), "{message}")
            }
            other => panic!("{:?}", other.map(|i| (i.width(), i.height()))),
        }
        // the header alone decides: a PGM declaring 10⁵ × 10⁵ pixels with no data
        match decode_image(b"P5\n100000 100000\n255\n\x00", ImageFormat::Pnm) {
            Err(IoError::Unsupported { message, .. }) => {
                assert!(message.contains("samples exceed"), "{message}")
            }
            Err(e) => panic!("{e}"),
            Ok(_) => panic!("accepted"),
        }
        // one sample under the limit is fine (8192² gray)
        assert_eq!(MAX_IMAGE_SAMPLES, 8192 * 8192);
    }
}
