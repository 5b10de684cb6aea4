//! Figures of a run as PNG, drawn with `plotters` on an in-memory bitmap (the DejaVu Sans font
//! is embedded, so no system fonts are needed): time-series line plots with stacked panels
//! sharing the time axis, bar panels, and the dough outline after each stroke over the target.

mod chart;
mod line;
mod outline;

use std::path::{Path, PathBuf};

pub use line::{Bars, EventMarker, LinePlot, Panel, Series};
pub use outline::{Outline, OutlinePlot, TargetCircle};

/// An sRGB colour.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Color {
    /// Red, 0–255.
    pub r: u8,
    /// Green, 0–255.
    pub g: u8,
    /// Blue, 0–255.
    pub b: u8,
}

impl Color {
    /// The colour of red, green and blue values 0–255.
    pub const fn rgb(r: u8, g: u8, b: u8) -> Color {
        Color { r, g, b }
    }
    /// Black, for text.
    pub const BLACK: Color = Color::rgb(0, 0, 0);
    const GRID: Color = Color::rgb(228, 228, 228);
    const FRAME: Color = Color::rgb(40, 40, 40);
    const MUTED: Color = Color::rgb(120, 120, 120);

    /// The colour a fraction `f` ∈ [0, 1] of the way from `self` to `other`.
    #[must_use]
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

/// How a line is stroked.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum LineStyle {
    /// A continuous line.
    Solid,
    /// Dashes about seven line widths long: a setpoint or a target beside a measurement.
    Dashed,
    /// Short dashes about one and a half line widths long.
    Dotted,
}

/// Why a figure could not be drawn or written.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum PlotError {
    /// A series without a point.
    #[error("plot {plot:?}: series {series:?} has no points")]
    EmptySeries {
        /// Title of the figure.
        plot: String,
        /// Label of the series.
        series: String,
    },
    /// A series whose x and y have different lengths.
    #[error("plot {plot:?}: series {series:?} has {x} x values but {y} y values")]
    LengthMismatch {
        /// Title of the figure.
        plot: String,
        /// Label of the series.
        series: String,
        /// Number of x values.
        x: usize,
        /// Number of y values.
        y: usize,
    },
    /// A NaN or infinite coordinate.
    #[error("plot {plot:?}: series {series:?} has a non-finite value ({value}) at index {index}")]
    NonFinite {
        /// Title of the figure.
        plot: String,
        /// Label of the series.
        series: String,
        /// Index of the first bad point.
        index: usize,
        /// The bad coordinate.
        value: f64,
    },
    /// A figure without data.
    #[error("plot {plot:?} has nothing to draw: {why}")]
    Nothing {
        /// Title of the figure.
        plot: String,
        /// What is missing.
        why: String,
    },
    /// A figure too small for its axes and labels.
    #[error("plot {plot:?}: {width}×{height} px is too small (at least {min_w}×{min_h})")]
    TooSmall {
        /// Title of the figure.
        plot: String,
        /// Asked width, output pixels.
        width: u32,
        /// Asked height, output pixels.
        height: u32,
        /// Least width for this figure, output pixels.
        min_w: u32,
        /// Least height for this figure, output pixels.
        min_h: u32,
    },
    /// A setting out of its domain (a line width, a range, a radius).
    #[error("plot {plot:?}: {why}")]
    Invalid {
        /// Title of the figure.
        plot: String,
        /// Which setting and its value.
        why: String,
    },
    /// `plotters` failed while drawing (a font or backend error).
    #[error("plot {plot:?}: drawing failed: {why}")]
    Draw {
        /// Title of the figure.
        plot: String,
        /// The error `plotters` gave.
        why: String,
    },
    /// The PNG could not be encoded or written.
    #[error("cannot write the plot {path}: {why}")]
    Write {
        /// Where it was to be written.
        path: PathBuf,
        /// The I/O or encoder error.
        why: String,
    },
}

/// An axis-aligned rectangle in output pixels (integers at pixel centres, rows down).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PixelRect {
    /// Column of the left edge.
    pub left: f64,
    /// Row of the top edge.
    pub top: f64,
    /// Width, pixels.
    pub width: f64,
    /// Height, pixels.
    pub height: f64,
}

impl PixelRect {
    /// Row of the bottom edge.
    pub fn bottom(&self) -> f64 {
        self.top + self.height
    }
}

/// How data coordinates map to output pixels in one panel of a rendered figure: the linear
/// map `plotters` drew the panel with, in output pixels.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AxisMap {
    /// The plot area: `left` is where `x.0` lands, `bottom()` where `y.0` does.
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
}

/// An 8-bit RGB image, rows top to bottom, three bytes a pixel.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct RgbImage {
    /// Width, pixels.
    pub width: u32,
    /// Height, pixels.
    pub height: u32,
    /// `width × height × 3` bytes: red, green, blue of each pixel.
    pub data: Vec<u8>,
}

impl RgbImage {
    /// The colour of pixel (column `x`, row `y`), `None` outside the image.
    pub fn pixel(&self, x: i64, y: i64) -> Option<Color> {
        if x < 0 || y < 0 || x >= self.width as i64 || y >= self.height as i64 {
            return None;
        }
        let i = (y as usize * self.width as usize + x as usize) * 3;
        let p = self.data.get(i..i + 3)?;
        Some(Color::rgb(p[0], p[1], p[2]))
    }

    /// Writes the image as PNG to `path`, creating its directory.
    pub fn save_png(&self, path: &Path) -> Result<(), PlotError> {
        let fail = |why: String| PlotError::Write {
            path: path.to_path_buf(),
            why,
        };
        let expected = self.width as usize * self.height as usize * 3;
        if self.width == 0 || self.height == 0 || self.data.len() != expected {
            return Err(fail(format!(
                "the image is {}×{} px with {} bytes; a PNG needs a non-empty image of 3 bytes a pixel",
                self.width,
                self.height,
                self.data.len()
            )));
        }
        if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
            std::fs::create_dir_all(dir).map_err(|e| fail(e.to_string()))?;
        }
        let file = std::fs::File::create(path).map_err(|e| fail(e.to_string()))?;
        let mut encoder = png::Encoder::new(std::io::BufWriter::new(file), self.width, self.height);
        encoder.set_color(png::ColorType::Rgb);
        encoder.set_depth(png::BitDepth::Eight);
        let mut writer = encoder.write_header().map_err(|e| fail(e.to_string()))?;
        writer
            .write_image_data(&self.data)
            .and_then(|()| writer.finish())
            .map_err(|e| fail(e.to_string()))
    }
}

/// A rendered figure: the image and the axis mapping of each panel (top to bottom).
#[derive(Clone, Debug, PartialEq)]
pub struct Rendered {
    /// The figure at its asked size.
    pub image: RgbImage,
    /// Where each panel's data lands in `image`.
    pub axes: Vec<AxisMap>,
}

impl Rendered {
    /// Writes the image as PNG to `path` (creating its directory).
    pub fn save(&self, path: &Path) -> Result<(), PlotError> {
        self.image.save_png(path)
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
pub(crate) mod tests {
    use super::*;

    /// Whether a pixel within `radius` of `(x, y)` is closer than `tol` (per channel) to `c`.
    pub(crate) fn has_color_near(
        image: &RgbImage,
        (x, y): (f64, f64),
        radius: i64,
        c: Color,
        tol: i32,
    ) -> bool {
        let (cx, cy) = (x.round() as i64, y.round() as i64);
        for dy in -radius..=radius {
            for dx in -radius..=radius {
                if let Some(px) = image.pixel(cx + dx, cy + dy) {
                    let close = (px.r as i32 - c.r as i32).abs() <= tol
                        && (px.g as i32 - c.g as i32).abs() <= tol
                        && (px.b as i32 - c.b as i32).abs() <= tol;
                    if close {
                        return true;
                    }
                }
            }
        }
        false
    }

    /// The size of the PNG at `path`, read back with the decoder.
    pub(crate) fn png_size(path: &Path) -> (u32, u32) {
        let file = std::fs::File::open(path).expect("open png");
        let reader = png::Decoder::new(std::io::BufReader::new(file))
            .read_info()
            .expect("png header");
        let info = reader.info();
        (info.width, info.height)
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

    #[test]
    fn an_empty_or_short_image_is_a_write_error() {
        let dir = crate::test_dir("rgb_bad");
        let path = dir.join("x.png");
        let short = RgbImage {
            width: 2,
            height: 2,
            data: vec![0; 5],
        };
        for image in [RgbImage::default(), short] {
            assert!(matches!(
                image.save_png(&path),
                Err(PlotError::Write { .. })
            ));
        }
        assert!(!path.exists());
    }
}
