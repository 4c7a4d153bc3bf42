//! Synthetic test images: piecewise-constant shapes and seeded Gaussian noise, the inputs of
//! the tests, the benchmark and the CLI's built-in run.

use stokes_complex::Image;

/// A small seeded pseudo-random generator (SplitMix64, the workspace's one:
/// `stokes_complex::random::SplitMix64`), so that noisy images are the same on every machine.
pub type Rng = stokes_complex::random::SplitMix64;

/// The label (0 = background, 1.. = shapes) of the piecewise-constant scene at pixel
/// `(x, y)` of a `w × h` image: a rectangle, a disk, a triangle and a small square, laid out
/// relative to the image size. Every shape is at least 3 pixels from every other and from
/// the border once `w, h ≥ 48`.
pub fn scene_label(x: usize, y: usize, w: usize, h: usize) -> usize {
    let (fx, fy) = ((x as f64 + 0.5) / w as f64, (y as f64 + 0.5) / h as f64);
    // rectangle, upper left
    if (0.08..0.45).contains(&fx) && (0.1..0.4).contains(&fy) {
        return 1;
    }
    // disk, right
    let (dx, dy) = (fx - 0.7, fy - 0.35);
    if dx * dx + dy * dy < 0.2 * 0.2 {
        return 2;
    }
    // triangle, lower left: y > 0.5, above the diagonal x − 0.1 < (y − 0.5)·1.2
    if fy > 0.52 && fy < 0.92 && fx > 0.08 && fx - 0.08 < (fy - 0.52) * 1.1 {
        return 3;
    }
    // square, lower right
    if (0.62..0.85).contains(&fx) && (0.66..0.89).contains(&fy) {
        return 4;
    }
    0
}

/// Grey levels of the scene's regions (well inside [0, 1]: noise of σ = 0.1 is rarely
/// clipped); neighbouring regions differ by at least 0.4.
pub const GREY_LEVELS: [f64; 5] = [0.2, 0.8, 0.6, 0.9, 0.65];

/// Colours of the scene's regions.
pub const COLOURS: [[f64; 3]; 5] = [
    [0.2, 0.25, 0.35],
    [0.85, 0.3, 0.25],
    [0.3, 0.7, 0.35],
    [0.9, 0.8, 0.3],
    [0.35, 0.5, 0.9],
];

/// The clean piecewise-constant scene, grey (1 channel, [`GREY_LEVELS`]) or colour
/// (3 channels, [`COLOURS`]).
///
/// # Panics
/// If `channels` is not 1 or 3, or the size is zero.
pub fn shapes(width: usize, height: usize, channels: usize) -> Image {
    assert!(channels == 1 || channels == 3, "1 or 3 channels");
    let mut data = Vec::with_capacity(width * height * channels);
    for y in 0..height {
        for x in 0..width {
            let l = scene_label(x, y, width, height);
            if channels == 1 {
                data.push(GREY_LEVELS[l]);
            } else {
                data.extend_from_slice(&COLOURS[l]);
            }
        }
    }
    Image::new(width, height, channels, data).expect("valid scene")
}

/// The scene's region label per pixel (row-major).
pub fn scene_labels(width: usize, height: usize) -> Vec<usize> {
    (0..height)
        .flat_map(|y| (0..width).map(move |x| scene_label(x, y, width, height)))
        .collect()
}

/// `image` plus Gaussian noise of standard deviation `sigma` (independent per pixel and
/// channel, from `seed`), clamped to [0, 1].
pub fn gaussian_noise(image: &Image, sigma: f64, seed: u64) -> Image {
    let mut rng = Rng::new(seed);
    Image::new(
        image.width(),
        image.height(),
        image.channels(),
        image
            .data()
            .iter()
            .map(|&v| (v + sigma * rng.normal()).clamp(0.0, 1.0))
            .collect(),
    )
    .expect("finite values")
}

/// The pixels on a true edge of a label image: those with a 4-neighbour of another label.
pub fn edge_pixels(labels: &[usize], width: usize, height: usize) -> Vec<bool> {
    let mut out = vec![false; width * height];
    for y in 0..height {
        for x in 0..width {
            let l = labels[x + width * y];
            let mut e = false;
            if x > 0 && labels[x - 1 + width * y] != l {
                e = true;
            }
            if x + 1 < width && labels[x + 1 + width * y] != l {
                e = true;
            }
            if y > 0 && labels[x + width * (y - 1)] != l {
                e = true;
            }
            if y + 1 < height && labels[x + width * (y + 1)] != l {
                e = true;
            }
            out[x + width * y] = e;
        }
    }
    out
}

/// The chessboard distance of every pixel to the nearest `true` pixel of `set`
/// (`usize::MAX` if the set is empty).
pub fn distance_to(set: &[bool], width: usize, height: usize) -> Vec<usize> {
    let mut d = vec![usize::MAX; width * height];
    let mut queue = std::collections::VecDeque::new();
    for (i, &s) in set.iter().enumerate() {
        if s {
            d[i] = 0;
            queue.push_back(i);
        }
    }
    while let Some(i) = queue.pop_front() {
        let (x, y) = ((i % width) as isize, (i / width) as isize);
        for dy in -1..=1isize {
            for dx in -1..=1isize {
                let (nx, ny) = (x + dx, y + dy);
                if nx < 0 || ny < 0 || nx >= width as isize || ny >= height as isize {
                    continue;
                }
                let j = nx as usize + width * ny as usize;
                if d[j] == usize::MAX {
                    d[j] = d[i] + 1;
                    queue.push_back(j);
                }
            }
        }
    }
    d
}

/// The built-in input of the command-line tool: the colour scene at 192 × 192 pixels with
/// Gaussian noise σ = 0.1 (seed 2024), quantised to 8 bits as a PNG would hold it; returns
/// `(clean, noisy)`.
pub fn builtin() -> (Image, Image) {
    let clean = shapes(BUILTIN_SIZE, BUILTIN_SIZE, 3);
    let noisy = gaussian_noise(&clean, 0.1, 2024);
    let noisy = crate::images::quantize(&noisy, 8).expect("8 bits");
    (clean, noisy)
}

/// The side of the built-in image.
pub const BUILTIN_SIZE: usize = 192;

/// The classical crack-tip inpainting problem (Foare, Lachaud, Talbot 2017, after Pock, Cremers,
/// Bischof and Chambolle 2009): g = ½ + ½·√(r/R)·sin(θ/2) in polar coordinates about the image
/// centre (R the largest r), discontinuous across the crack θ = π (the left half of the middle
/// row) and smooth elsewhere; the mask is unknown (0) on the disk of radius n/4 about the
/// crack tip. Returns `(g, mask)`, `n × n` grey.
pub fn crack_tip(n: usize) -> (Image, Image) {
    let c = n as f64 / 2.0;
    let big_r = (2.0 * c * c).sqrt();
    let mut g = Vec::with_capacity(n * n);
    let mut mask = Vec::with_capacity(n * n);
    for y in 0..n {
        for x in 0..n {
            let (dx, dy) = (x as f64 + 0.5 - c, y as f64 + 0.5 - c);
            let r = (dx * dx + dy * dy).sqrt();
            let theta = dy.atan2(dx);
            g.push(0.5 + 0.5 * (r / big_r).sqrt() * (theta / 2.0).sin());
            mask.push(if r < n as f64 / 4.0 { 0.0 } else { 1.0 });
        }
    }
    (
        Image::new(n, n, 1, g).expect("finite values"),
        Image::new(n, n, 1, mask).expect("finite values"),
    )
}
