//! A small hand-written SVG line-plot writer for convergence plots: linear or logarithmic
//! axes with ticks and grid lines, one polyline (with point markers) per series, a legend.

use crate::VizError;
use std::fmt::Write as _;
use std::path::Path;

/// How an axis maps data to the page.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Scale {
    /// x ↦ x; ticks at 1, 2 or 5 × 10ᵏ steps.
    Linear,
    /// x ↦ log₁₀ x (data must be positive); major ticks at the powers of ten, minor ticks at
    /// 2…9 × 10ᵏ when few decades are shown.
    Log,
}

/// One curve of a plot: points joined in the order given.
#[derive(Clone, Debug, PartialEq)]
pub struct Series {
    /// The legend text.
    pub label: String,
    /// The (x, y) points.
    pub points: Vec<[f64; 2]>,
}

/// A line plot: axes, series, legend.
#[derive(Clone, Debug, PartialEq)]
pub struct Plot {
    /// The title above the plot.
    pub title: String,
    /// The label of the horizontal axis.
    pub x_label: String,
    /// The label of the vertical axis.
    pub y_label: String,
    /// The horizontal scale.
    pub x_scale: Scale,
    /// The vertical scale.
    pub y_scale: Scale,
    /// The curves.
    pub series: Vec<Series>,
}

/// Why a plot cannot be drawn; names the offending series and point.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum PlotError {
    /// No series has a point.
    #[error("the plot has no data points")]
    Empty,
    /// A coordinate is NaN or infinite.
    #[error("series {series}, point {point}: a coordinate is not finite")]
    NonFinite {
        /// The series' index.
        series: usize,
        /// The point's index in its series.
        point: usize,
    },
    /// A coordinate on a logarithmic axis is zero or negative.
    #[error("series {series}, point {point}: {axis} = {value} on a logarithmic axis (must be > 0)")]
    NonPositive {
        /// The series' index.
        series: usize,
        /// The point's index in its series.
        point: usize,
        /// "x" or "y".
        axis: &'static str,
        /// The value.
        value: f64,
    },
}

/// Page size and margins (pixels).
const WIDTH: f64 = 640.0;
const HEIGHT: f64 = 420.0;
const LEFT: f64 = 78.0;
const RIGHT: f64 = 20.0;
const TOP: f64 = 40.0;
const BOTTOM: f64 = 56.0;
/// Series colours (a colour-blind-safe qualitative palette).
const PALETTE: [&str; 6] = [
    "#0072b2", "#d55e00", "#009e73", "#cc79a7", "#e69f00", "#56b4e9",
];

/// One axis after fitting the data: the transformed range and the ticks.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Axis {
    scale: Scale,
    /// The shown range in transformed units (log₁₀ for a log axis).
    lo: f64,
    hi: f64,
    /// Labelled ticks: (data value, label).
    major: Vec<(f64, String)>,
    /// Unlabelled ticks (data values).
    minor: Vec<f64>,
}

fn transform(scale: Scale, x: f64) -> f64 {
    match scale {
        Scale::Linear => x,
        Scale::Log => x.log10(),
    }
}

/// A short label: integers as they are, others in the shortest of fixed and exponent form.
fn label(x: f64) -> String {
    if x == 0.0 {
        return "0".into();
    }
    let a = x.abs();
    if (1e-3..1e5).contains(&a) {
        let s = format!("{x:.6}");
        let s = s.trim_end_matches('0').trim_end_matches('.');
        s.to_string()
    } else {
        let s = format!("{x:e}");
        s.replace("e", "×10^")
    }
}

impl Axis {
    /// Fits an axis to data in [lo, hi] (data units; both > 0 on a log axis).
    pub(crate) fn fit(scale: Scale, lo: f64, hi: f64) -> Axis {
        match scale {
            Scale::Linear => {
                let (mut lo, mut hi) = (lo, hi);
                if hi - lo <= 1e-12 * hi.abs().max(lo.abs()).max(1e-300) {
                    let pad = if lo == 0.0 { 1.0 } else { 0.5 * lo.abs() };
                    lo -= pad;
                    hi += pad;
                }
                // the smallest step of 1, 2 or 5 × 10ᵏ giving at most 6 intervals
                let raw = (hi - lo) / 6.0;
                let e = raw.log10().floor();
                let base = 10f64.powf(e);
                let step = [1.0, 2.0, 5.0, 10.0]
                    .iter()
                    .map(|m| m * base)
                    .find(|s| (hi - lo) / s <= 6.0 + 1e-9)
                    .unwrap_or(10.0 * base);
                let a = (lo / step).floor();
                let b = (hi / step).ceil();
                let major = (a as i64..=b as i64)
                    .map(|k| {
                        let v = k as f64 * step;
                        // round away the noise of k·step
                        let v = if v.abs() < 1e-9 * step { 0.0 } else { v };
                        (v, label(v))
                    })
                    .collect();
                Axis {
                    scale,
                    lo: a * step,
                    hi: b * step,
                    major,
                    minor: Vec::new(),
                }
            }
            Scale::Log => {
                let mut a = lo.log10().floor();
                let mut b = hi.log10().ceil();
                if b <= a {
                    a -= 1.0;
                    b += 1.0;
                }
                let decades = (b - a) as i64;
                let every = (decades as f64 / 8.0).ceil().max(1.0) as i64;
                let mut major = Vec::new();
                let mut minor = Vec::new();
                for k in a as i64..=b as i64 {
                    let v = 10f64.powi(k as i32);
                    if (k - a as i64) % every == 0 {
                        major.push((v, format!("1e{k}")));
                    } else {
                        minor.push(v);
                    }
                    if decades <= 6 && k < b as i64 {
                        minor.extend((2..10).map(|m| m as f64 * v));
                    }
                }
                Axis {
                    scale,
                    lo: a,
                    hi: b,
                    major,
                    minor,
                }
            }
        }
    }

    /// The position of data value `x` in [0, 1] along the axis.
    pub(crate) fn unit(&self, x: f64) -> f64 {
        (transform(self.scale, x) - self.lo) / (self.hi - self.lo)
    }
}

fn escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// A tick label: "1eK" on log axes drawn as 10 with a superscript K.
fn tick_text(s: &str) -> String {
    match s.strip_prefix("1e") {
        Some(k) => format!(
            "10<tspan dy=\"-6\" font-size=\"10\">{}</tspan>",
            escape(&k.replace('-', "−"))
        ),
        None => escape(s),
    }
}

impl Plot {
    /// Checks the data and returns the (x, y) ranges of all points.
    fn ranges(&self) -> Result<([f64; 2], [f64; 2]), PlotError> {
        let mut x = [f64::INFINITY, f64::NEG_INFINITY];
        let mut y = [f64::INFINITY, f64::NEG_INFINITY];
        for (s, series) in self.series.iter().enumerate() {
            for (i, p) in series.points.iter().enumerate() {
                if !p[0].is_finite() || !p[1].is_finite() {
                    return Err(PlotError::NonFinite {
                        series: s,
                        point: i,
                    });
                }
                for (axis, scale, v) in [("x", self.x_scale, p[0]), ("y", self.y_scale, p[1])] {
                    if scale == Scale::Log && v <= 0.0 {
                        return Err(PlotError::NonPositive {
                            series: s,
                            point: i,
                            axis,
                            value: v,
                        });
                    }
                }
                x = [x[0].min(p[0]), x[1].max(p[0])];
                y = [y[0].min(p[1]), y[1].max(p[1])];
            }
        }
        if !x[0].is_finite() {
            return Err(PlotError::Empty);
        }
        Ok((x, y))
    }

    /// The plot as a standalone SVG document (640 × 420).
    ///
    /// # Errors
    /// [`PlotError`] for no points, a non-finite coordinate, or a non-positive one on a
    /// logarithmic axis.
    pub fn to_svg(&self) -> Result<String, PlotError> {
        let (xr, yr) = self.ranges()?;
        let ax = Axis::fit(self.x_scale, xr[0], xr[1]);
        let ay = Axis::fit(self.y_scale, yr[0], yr[1]);
        let (pw, ph) = (WIDTH - LEFT - RIGHT, HEIGHT - TOP - BOTTOM);
        let px = |x: f64| LEFT + pw * ax.unit(x);
        let py = |y: f64| TOP + ph * (1.0 - ay.unit(y));
        let mut s = String::new();
        // writing to a String cannot fail
        let _ = writeln!(
            s,
            "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{WIDTH}\" height=\"{HEIGHT}\" \
             viewBox=\"0 0 {WIDTH} {HEIGHT}\" font-family=\"sans-serif\" font-size=\"12\">"
        );
        let _ = writeln!(
            s,
            "<rect x=\"0\" y=\"0\" width=\"{WIDTH}\" height=\"{HEIGHT}\" fill=\"white\"/>"
        );
        let _ = writeln!(
            s,
            "<text x=\"{}\" y=\"24\" text-anchor=\"middle\" font-size=\"15\">{}</text>",
            LEFT + pw / 2.0,
            escape(&self.title)
        );
        // grid and ticks
        let _ = writeln!(s, "<g stroke=\"#dddddd\" stroke-width=\"1\">");
        for &(v, _) in &ax.major {
            let x = px(v);
            let _ = writeln!(
                s,
                "<line x1=\"{x:.2}\" y1=\"{TOP}\" x2=\"{x:.2}\" y2=\"{:.2}\"/>",
                TOP + ph
            );
        }
        for &(v, _) in &ay.major {
            let y = py(v);
            let _ = writeln!(
                s,
                "<line x1=\"{LEFT}\" y1=\"{y:.2}\" x2=\"{:.2}\" y2=\"{y:.2}\"/>",
                LEFT + pw
            );
        }
        let _ = writeln!(s, "</g>");
        let _ = writeln!(s, "<g stroke=\"black\" stroke-width=\"1\">");
        for &v in &ax.minor {
            let x = px(v);
            let _ = writeln!(
                s,
                "<line x1=\"{x:.2}\" y1=\"{:.2}\" x2=\"{x:.2}\" y2=\"{:.2}\"/>",
                TOP + ph,
                TOP + ph - 3.0
            );
        }
        for &v in &ay.minor {
            let y = py(v);
            let _ = writeln!(
                s,
                "<line x1=\"{LEFT}\" y1=\"{y:.2}\" x2=\"{:.2}\" y2=\"{y:.2}\"/>",
                LEFT + 3.0
            );
        }
        for &(v, _) in &ax.major {
            let x = px(v);
            let _ = writeln!(
                s,
                "<line x1=\"{x:.2}\" y1=\"{:.2}\" x2=\"{x:.2}\" y2=\"{:.2}\"/>",
                TOP + ph,
                TOP + ph - 6.0
            );
        }
        for &(v, _) in &ay.major {
            let y = py(v);
            let _ = writeln!(
                s,
                "<line x1=\"{LEFT}\" y1=\"{y:.2}\" x2=\"{:.2}\" y2=\"{y:.2}\"/>",
                LEFT + 6.0
            );
        }
        let _ = writeln!(s, "</g>");
        let _ = writeln!(
            s,
            "<rect x=\"{LEFT}\" y=\"{TOP}\" width=\"{pw}\" height=\"{ph}\" fill=\"none\" stroke=\"black\"/>"
        );
        for (v, t) in &ax.major {
            let _ = writeln!(
                s,
                "<text x=\"{:.2}\" y=\"{:.2}\" text-anchor=\"middle\">{}</text>",
                px(*v),
                TOP + ph + 18.0,
                tick_text(t)
            );
        }
        for (v, t) in &ay.major {
            let _ = writeln!(
                s,
                "<text x=\"{:.2}\" y=\"{:.2}\" text-anchor=\"end\">{}</text>",
                LEFT - 8.0,
                py(*v) + 4.0,
                tick_text(t)
            );
        }
        let _ = writeln!(
            s,
            "<text x=\"{:.2}\" y=\"{:.2}\" text-anchor=\"middle\">{}</text>",
            LEFT + pw / 2.0,
            HEIGHT - 14.0,
            escape(&self.x_label)
        );
        let _ = writeln!(
            s,
            "<text transform=\"translate(18 {:.2}) rotate(-90)\" text-anchor=\"middle\">{}</text>",
            TOP + ph / 2.0,
            escape(&self.y_label)
        );
        // the curves, clipped to the plot area
        let _ = writeln!(
            s,
            "<clipPath id=\"area\"><rect x=\"{LEFT}\" y=\"{TOP}\" width=\"{pw}\" height=\"{ph}\"/></clipPath>"
        );
        let _ = writeln!(s, "<g clip-path=\"url(#area)\">");
        for (k, series) in self.series.iter().enumerate() {
            let c = PALETTE[k % PALETTE.len()];
            let pts: Vec<String> = series
                .points
                .iter()
                .map(|p| format!("{:.2},{:.2}", px(p[0]), py(p[1])))
                .collect();
            let _ = writeln!(
                s,
                "<polyline fill=\"none\" stroke=\"{c}\" stroke-width=\"2\" points=\"{}\"/>",
                pts.join(" ")
            );
            for p in &series.points {
                let _ = writeln!(
                    s,
                    "<circle cx=\"{:.2}\" cy=\"{:.2}\" r=\"3\" fill=\"{c}\"/>",
                    px(p[0]),
                    py(p[1])
                );
            }
        }
        let _ = writeln!(s, "</g>");
        // the legend, top right
        let longest = self
            .series
            .iter()
            .map(|x| x.label.chars().count())
            .max()
            .unwrap_or(0) as f64;
        let lw = 40.0 + 7.0 * longest;
        let lh = 8.0 + 18.0 * self.series.len() as f64;
        let (lx, ly) = (LEFT + pw - lw - 8.0, TOP + 8.0);
        let _ = writeln!(
            s,
            "<rect x=\"{lx:.2}\" y=\"{ly:.2}\" width=\"{lw:.2}\" height=\"{lh:.2}\" fill=\"white\" fill-opacity=\"0.9\" stroke=\"#888888\"/>"
        );
        for (k, series) in self.series.iter().enumerate() {
            let c = PALETTE[k % PALETTE.len()];
            let y = ly + 16.0 + 18.0 * k as f64;
            let _ = writeln!(
                s,
                "<line x1=\"{:.2}\" y1=\"{:.2}\" x2=\"{:.2}\" y2=\"{:.2}\" stroke=\"{c}\" stroke-width=\"2\"/>",
                lx + 6.0,
                y - 4.0,
                lx + 30.0,
                y - 4.0
            );
            let _ = writeln!(
                s,
                "<text x=\"{:.2}\" y=\"{y:.2}\">{}</text>",
                lx + 36.0,
                escape(&series.label)
            );
        }
        let _ = writeln!(s, "</svg>");
        Ok(s)
    }

    /// Writes the SVG to `path` (whole or not at all).
    ///
    /// # Errors
    /// As [`to_svg`](Self::to_svg); the write's I/O error naming the path.
    pub fn write(&self, path: &Path) -> Result<(), VizError> {
        let svg = self.to_svg()?;
        stokes_complex::io::write_atomic(path, |w| {
            w.write_all(svg.as_bytes())
                .map_err(|source| stokes_complex::io::IoError::Io {
                    path: path.to_path_buf(),
                    source,
                })
        })?;
        Ok(())
    }
}

/// The least-squares slope of log y against log x: the convergence rate p of y ≈ C xᵖ.
/// `None` for fewer than two points, a non-positive value, or all x equal.
pub fn fitted_rate(points: &[[f64; 2]]) -> Option<f64> {
    if points.len() < 2 || points.iter().any(|p| !(p[0] > 0.0 && p[1] > 0.0)) {
        return None;
    }
    let n = points.len() as f64;
    let lx: Vec<f64> = points.iter().map(|p| p[0].ln()).collect();
    let ly: Vec<f64> = points.iter().map(|p| p[1].ln()).collect();
    let mx = lx.iter().sum::<f64>() / n;
    let my = ly.iter().sum::<f64>() / n;
    let sxx: f64 = lx.iter().map(|x| (x - mx).powi(2)).sum();
    let sxy: f64 = lx.iter().zip(&ly).map(|(x, y)| (x - mx) * (y - my)).sum();
    (sxx > 0.0).then(|| sxy / sxx)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn plot(x_scale: Scale, y_scale: Scale, points: Vec<[f64; 2]>) -> Plot {
        Plot {
            title: "t <&>".into(),
            x_label: "x".into(),
            y_label: "y".into(),
            x_scale,
            y_scale,
            series: vec![Series {
                label: "a".into(),
                points,
            }],
        }
    }

    #[test]
    fn log_ticks_are_the_decades() {
        let a = Axis::fit(Scale::Log, 3e-12, 0.5);
        let v: Vec<f64> = a.major.iter().map(|m| m.0).collect();
        // 12 decades: every second one labelled, from 1e-12 to 1e0
        assert_eq!(a.lo, -12.0);
        assert_eq!(a.hi, 0.0);
        assert_eq!(v.len(), 7);
        assert!((v[0] - 1e-12).abs() < 1e-24 && (v[6] - 1.0).abs() < 1e-15);
        assert_eq!(a.major[0].1, "1e-12");
        // the mapping is log-linear: 1e-6 is in the middle
        assert!((a.unit(1e-6) - 0.5).abs() < 1e-12);
        // few decades get minor ticks 2..9
        let b = Axis::fit(Scale::Log, 0.02, 0.3);
        assert_eq!((b.lo, b.hi), (-2.0, 0.0));
        assert_eq!(b.minor.len(), 16);
        // a range inside one power of ten still spans at least two decades
        let c = Axis::fit(Scale::Log, 1.0, 1.0);
        assert!(c.hi > c.lo);
    }

    #[test]
    fn linear_ticks_are_round_steps_covering_the_data() {
        let a = Axis::fit(Scale::Linear, 0.0, 9.3);
        let v: Vec<f64> = a.major.iter().map(|m| m.0).collect();
        assert_eq!(v, vec![0.0, 2.0, 4.0, 6.0, 8.0, 10.0]);
        assert!(a.unit(0.0).abs() < 1e-15 && (a.unit(10.0) - 1.0).abs() < 1e-15);
        let b = Axis::fit(Scale::Linear, 117.0, 163.0);
        assert!(b.lo <= 117.0 && b.hi >= 163.0);
        assert!(b.major.len() >= 3 && b.major.len() <= 8);
        // integer ranges get integer steps
        let d = Axis::fit(Scale::Linear, 0.0, 4.0);
        let v: Vec<f64> = d.major.iter().map(|m| m.0).collect();
        assert_eq!(v, vec![0.0, 1.0, 2.0, 3.0, 4.0]);
        // a constant series gets a non-empty range
        let c = Axis::fit(Scale::Linear, 5.0, 5.0);
        assert!(c.hi > c.lo && c.unit(5.0) > 0.0 && c.unit(5.0) < 1.0);
    }

    #[test]
    fn svg_has_one_polyline_per_series_and_escapes_text() {
        let mut p = plot(
            Scale::Linear,
            Scale::Log,
            vec![[1.0, 1.0], [2.0, 1e-3], [3.0, 1e-9]],
        );
        p.series.push(Series {
            label: "b".into(),
            points: vec![[1.0, 0.5], [3.0, 0.1]],
        });
        let s = p.to_svg().unwrap();
        assert!(s.starts_with("<svg") && s.trim_end().ends_with("</svg>"));
        assert_eq!(s.matches("<polyline").count(), 2);
        assert_eq!(s.matches("<circle").count(), 5);
        assert!(s.contains("t &lt;&amp;&gt;"));
        assert!(!s.contains("t <&>"));
    }

    #[test]
    fn bad_data_is_a_typed_error() {
        let p = plot(Scale::Linear, Scale::Log, vec![[1.0, 1.0], [2.0, 0.0]]);
        assert_eq!(
            p.to_svg(),
            Err(PlotError::NonPositive {
                series: 0,
                point: 1,
                axis: "y",
                value: 0.0
            })
        );
        let p = plot(Scale::Linear, Scale::Linear, vec![[f64::NAN, 1.0]]);
        assert_eq!(
            p.to_svg(),
            Err(PlotError::NonFinite {
                series: 0,
                point: 0
            })
        );
        assert_eq!(
            plot(Scale::Linear, Scale::Linear, vec![]).to_svg(),
            Err(PlotError::Empty)
        );
    }

    #[test]
    fn fitted_rate_recovers_a_power_law() {
        let pts: Vec<[f64; 2]> = [0.1, 0.05, 0.025, 0.0125]
            .iter()
            .map(|&h: &f64| [h, 3.0 * h.powf(2.0)])
            .collect();
        assert!((fitted_rate(&pts).unwrap() - 2.0).abs() < 1e-12);
        assert_eq!(fitted_rate(&pts[..1]), None);
        assert_eq!(fitted_rate(&[[1.0, 1.0], [1.0, 2.0]]), None);
        assert_eq!(fitted_rate(&[[1.0, -1.0], [2.0, 2.0]]), None);
    }
}
