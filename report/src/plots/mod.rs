//! Figures of a run as PNG, drawn with OpenCV (Hershey fonts, so no system fonts are needed):
//! time-series line plots with stacked panels sharing the time axis, and the dough outline
//! after each stroke over the target circle.

mod canvas;
mod legend;
mod line;
mod outline;

pub mod ticks;

use std::path::{Path, PathBuf};

use opencv::core::{Mat, Vector};
use opencv::imgcodecs;

pub use canvas::PixelRect;
pub use line::{EventMarker, LinePlot, Panel, Series};
pub use outline::{Outline, OutlinePlot, TargetCircle};

/// An sRGB colour.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Color {
    pub r: u8,
    pub g: u8,
    pub b: u8,
}

impl Color {
    pub const fn rgb(r: u8, g: u8, b: u8) -> Color {
        Color { r, g, b }
    }
    pub const BLACK: Color = Color::rgb(0, 0, 0);
    pub const WHITE: Color = Color::rgb(255, 255, 255);
    const GRID: Color = Color::rgb(228, 228, 228);
    const FRAME: Color = Color::rgb(40, 40, 40);
    const MUTED: Color = Color::rgb(120, 120, 120);

    /// The colour a fraction `f` ∈ [0, 1] of the way from `self` to `other`.
    pub fn mix(self, other: Color, f: f64) -> Color {
        let f = f.clamp(0.0, 1.0);
        let m = |a: u8, b: u8| (a as f64 + (b as f64 - a as f64) * f).round() as u8;
        Color::rgb(m(self.r, other.r), m(self.g, other.g), m(self.b, other.b))
    }
}

/// Colours given to series in order (matplotlib's "tab10", which most readers know).
pub const PALETTE: [Color; 8] = [
    Color::rgb(31, 119, 180),
    Color::rgb(255, 127, 14),
    Color::rgb(44, 160, 44),
    Color::rgb(214, 39, 40),
    Color::rgb(148, 103, 189),
    Color::rgb(140, 86, 75),
    Color::rgb(227, 119, 194),
    Color::rgb(127, 127, 127),
];

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum LineStyle {
    Solid,
    Dashed,
    Dotted,
}

#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum PlotError {
    #[error("plot {plot:?}: series {series:?} has no points")]
    EmptySeries { plot: String, series: String },
    #[error("plot {plot:?}: series {series:?} has {x} x values but {y} y values")]
    LengthMismatch {
        plot: String,
        series: String,
        x: usize,
        y: usize,
    },
    #[error("plot {plot:?}: series {series:?} has a non-finite value ({value}) at index {index}")]
    NonFinite {
        plot: String,
        series: String,
        index: usize,
        value: f64,
    },
    #[error("plot {plot:?} has nothing to draw: {why}")]
    Nothing { plot: String, why: String },
    #[error("plot {plot:?}: {width}×{height} px is too small (at least {min_w}×{min_h})")]
    TooSmall {
        plot: String,
        width: u32,
        height: u32,
        min_w: u32,
        min_h: u32,
    },
    #[error("plot {plot:?}: {why}")]
    Invalid { plot: String, why: String },
    #[error("OpenCV failed while drawing: {0}")]
    OpenCv(String),
    #[error("cannot write the plot {path}: {why}")]
    Write { path: PathBuf, why: String },
}

/// How data coordinates map to output pixels in one panel of a rendered figure.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AxisMap {
    /// The plot area (inside the frame), output pixels.
    pub area: PixelRect,
    /// Data range shown along x, left to right.
    pub x: (f64, f64),
    /// Data range shown along y, bottom to top.
    pub y: (f64, f64),
}

impl AxisMap {
    /// Output pixel (column, row) of data point `(x, y)`; rows grow downwards.
    pub fn to_px(&self, x: f64, y: f64) -> (f64, f64) {
        let fx = (x - self.x.0) / (self.x.1 - self.x.0);
        let fy = (y - self.y.0) / (self.y.1 - self.y.0);
        (
            self.area.left + fx * self.area.width,
            self.area.bottom() - fy * self.area.height,
        )
    }

    /// Output pixels per data unit along x and y.
    pub fn pixels_per_unit(&self) -> (f64, f64) {
        (
            self.area.width / (self.x.1 - self.x.0),
            self.area.height / (self.y.1 - self.y.0),
        )
    }
}

/// A rendered figure: the BGR image and the axis mapping of each panel (top to bottom).
pub struct Rendered {
    pub image: Mat,
    pub axes: Vec<AxisMap>,
}

impl Rendered {
    /// Writes the image as PNG to `path` (creating its directory).
    pub fn save(&self, path: &Path) -> Result<(), PlotError> {
        save_png(&self.image, path)
    }
}

/// Writes `image` as PNG to `path`, creating its directory.
pub fn save_png(image: &Mat, path: &Path) -> Result<(), PlotError> {
    let fail = |why: String| PlotError::Write {
        path: path.to_path_buf(),
        why,
    };
    if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir).map_err(|e| fail(e.to_string()))?;
    }
    match imgcodecs::imwrite(path, image, &Vector::new()) {
        Ok(true) => Ok(()),
        Ok(false) => Err(fail("OpenCV could not encode or write the PNG".to_string())),
        Err(e) => Err(fail(e.to_string())),
    }
}

/// Checks that a series has points, matching lengths and only finite values.
fn check_series(plot: &str, series: &str, x: &[f64], y: &[f64]) -> Result<(), PlotError> {
    if x.len() != y.len() {
        return Err(PlotError::LengthMismatch {
            plot: plot.to_string(),
            series: series.to_string(),
            x: x.len(),
            y: y.len(),
        });
    }
    if x.is_empty() {
        return Err(PlotError::EmptySeries {
            plot: plot.to_string(),
            series: series.to_string(),
        });
    }
    let bad = x
        .iter()
        .zip(y)
        .enumerate()
        .find(|(_, (a, b))| !a.is_finite() || !b.is_finite());
    if let Some((index, (a, b))) = bad {
        return Err(PlotError::NonFinite {
            plot: plot.to_string(),
            series: series.to_string(),
            index,
            value: if a.is_finite() { *b } else { *a },
        });
    }
    Ok(())
}

/// The range `[lo, hi]` of `values` widened by `margin` of its span on each side; a flat
/// range is opened around its value so the axis still has a scale.
fn padded_range(lo: f64, hi: f64, margin: f64) -> (f64, f64) {
    let span = hi - lo;
    if span <= f64::EPSILON * lo.abs().max(hi.abs()).max(1.0) {
        let half = if lo.abs() > 0.0 { lo.abs() * 0.1 } else { 1.0 };
        return (lo - half, hi + half);
    }
    (lo - margin * span, hi + margin * span)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Whether a pixel within `radius` of `(x, y)` is closer than `tol` (per channel) to `c`.
    pub(crate) fn has_color_near(
        image: &Mat,
        (x, y): (f64, f64),
        radius: i32,
        c: Color,
        tol: i32,
    ) -> bool {
        use opencv::core::Vec3b;
        use opencv::prelude::*;
        let (cx, cy) = (x.round() as i32, y.round() as i32);
        for dy in -radius..=radius {
            for dx in -radius..=radius {
                if let Ok(px) = image.at_2d::<Vec3b>(cy + dy, cx + dx) {
                    let close = (px[2] as i32 - c.r as i32).abs() <= tol
                        && (px[1] as i32 - c.g as i32).abs() <= tol
                        && (px[0] as i32 - c.b as i32).abs() <= tol;
                    if close {
                        return true;
                    }
                }
            }
        }
        false
    }

    #[test]
    fn flat_ranges_are_opened_and_others_padded() {
        assert_eq!(padded_range(0.0, 0.0, 0.05), (-1.0, 1.0));
        let (lo, hi) = padded_range(2.0, 2.0, 0.05);
        assert!((lo - 1.8).abs() < 1e-12 && (hi - 2.2).abs() < 1e-12);
        let (lo, hi) = padded_range(0.0, 10.0, 0.05);
        assert!((lo + 0.5).abs() < 1e-12 && (hi - 10.5).abs() < 1e-12);
    }

    #[test]
    fn check_series_names_the_bad_value() {
        let e = check_series("p", "fz", &[0.0, 1.0, 2.0], &[0.0, f64::NAN, 1.0]);
        assert!(matches!(e, Err(PlotError::NonFinite { index: 1, .. })));
        let msg = e.err().map(|e| e.to_string()).unwrap_or_default();
        assert!(msg.contains("\"fz\"") && msg.contains("index 1"), "{msg}");
        assert!(matches!(
            check_series("p", "s", &[], &[]),
            Err(PlotError::EmptySeries { .. })
        ));
        assert!(matches!(
            check_series("p", "s", &[1.0], &[]),
            Err(PlotError::LengthMismatch { x: 1, y: 0, .. })
        ));
    }
}
