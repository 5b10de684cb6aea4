//! What the line and outline figures share on top of `plotters`: the embedded font, a bitmap
//! drawn at twice the output size and averaged down (plotters strokes wide lines without
//! anti-aliasing), the mesh style, tick-label decimals, and the legend's corner.

use std::error::Error;
use std::sync::OnceLock;

use plotters::backend::RGBPixel;
use plotters::chart::SeriesAnno;
use plotters::coord::ranged1d::Ranged;
use plotters::coord::types::RangedCoordf64;
use plotters::coord::Shift;
use plotters::element::{DashedPathElement, MultiLineText};
use plotters::prelude::*;
use plotters::style::Color as _;
use plotters::style::FontStyle;

use super::{AxisMap, Color, PixelRect, PlotError, RgbImage};

/// Canvas pixels per output pixel along each axis.
pub(super) const S: u32 = 2;
/// [`S`] for arithmetic in canvas pixels.
pub(super) const SF: f64 = S as f64;
/// The family the DejaVu Sans font is registered under.
const FAMILY: &str = "sans-serif";

/// Text sizes, output pixels (the font's ascent to descent).
pub(super) const TITLE: f64 = 22.0;
pub(super) const LABEL: f64 = 18.0;
pub(super) const TICK: f64 = 16.0;
pub(super) const LEGEND: f64 = 16.0;
pub(super) const EVENT: f64 = 14.0;
/// Length of a tick mark, output pixels; `plotters` puts the labels twice as far out.
pub(super) const TICK_LEN: f64 = 4.0;
/// Gap between the plot area and the edge of the figure on the side without labels.
pub(super) const EDGE: f64 = 22.0;

/// Errors of the drawing functions; their text goes into [`PlotError::Draw`].
pub(super) type DrawResult<T> = Result<T, Box<dyn Error>>;

/// A chart of f64 data on the bitmap.
pub(super) type Chart<'a, 'b> =
    ChartContext<'a, BitMapBackend<'b, RGBPixel>, Cartesian2d<RangedCoordf64, RangedCoordf64>>;

/// Registers DejaVu Sans (regular for text, bold for titles) once per process.
fn font_ready() -> Result<(), String> {
    static READY: OnceLock<Result<(), String>> = OnceLock::new();
    READY
        .get_or_init(|| {
            let faces = [
                (FontStyle::Normal, dejavu::sans::regular()),
                (FontStyle::Bold, dejavu::sans::bold()),
            ];
            for (style, bytes) in faces {
                plotters::style::register_font(FAMILY, style, bytes)
                    .map_err(|_| "the embedded DejaVu Sans font could not be parsed".to_string())?;
            }
            Ok(())
        })
        .clone()
}

/// A text style of `size` output pixels in `color`.
pub(super) fn font(size: f64, color: Color) -> TextStyle<'static> {
    (FAMILY, size * SF).into_font().color(&rgb(color))
}

/// The bold style of a figure's title.
pub(super) fn title_font() -> TextStyle<'static> {
    (FAMILY, TITLE * SF, FontStyle::Bold)
        .into_font()
        .color(&BLACK)
}

pub(super) fn rgb(c: Color) -> RGBColor {
    RGBColor(c.r, c.g, c.b)
}

/// A stroke `width` output pixels wide (at least one canvas pixel).
pub(super) fn stroke(color: Color, width: f64) -> ShapeStyle {
    rgb(color).stroke_width(((width * SF).round() as u32).max(1))
}

/// The white canvas a figure is drawn on, [`S`] times its output size.
pub(super) struct Bitmap {
    width: u32,
    height: u32,
    canvas: Vec<u8>,
}

impl Bitmap {
    pub(super) fn new(width: u32, height: u32) -> Bitmap {
        Bitmap {
            width,
            height,
            canvas: vec![255; (width * S) as usize * (height * S) as usize * 3],
        }
    }

    /// Draws with `draw` on the canvas, then averages it down to the output image. Errors of
    /// `draw` are reported as [`PlotError::Draw`] of `plot`.
    pub(super) fn render<T>(
        mut self,
        plot: &str,
        draw: impl FnOnce(&DrawingArea<BitMapBackend<'_, RGBPixel>, Shift>) -> DrawResult<T>,
    ) -> Result<(RgbImage, T), PlotError> {
        let fail = |why: String| PlotError::Draw {
            plot: plot.to_string(),
            why,
        };
        font_ready().map_err(fail)?;
        let size = (self.width * S, self.height * S);
        let result = {
            let backend = BitMapBackend::<RGBPixel>::with_buffer_and_format(&mut self.canvas, size)
                .map_err(|e| fail(e.to_string()))?;
            let root = backend.into_drawing_area();
            draw(&root).and_then(|t| {
                root.present()?;
                Ok(t)
            })
        };
        let t = result.map_err(|e| fail(e.to_string()))?;
        Ok((self.shrink(), t))
    }

    /// The canvas averaged over each output pixel's S × S block.
    fn shrink(self) -> RgbImage {
        let (w, h, s) = (self.width as usize, self.height as usize, S as usize);
        let row = w * s * 3;
        let mut data = Vec::with_capacity(w * h * 3);
        for y in 0..h {
            for x in 0..w {
                for c in 0..3 {
                    let mut sum = 0u32;
                    for dy in 0..s {
                        for dx in 0..s {
                            sum += self.canvas[(y * s + dy) * row + (x * s + dx) * 3 + c] as u32;
                        }
                    }
                    data.push(((sum + (s * s / 2) as u32) / (s * s) as u32) as u8);
                }
            }
        }
        RgbImage {
            width: self.width,
            height: self.height,
            data,
        }
    }
}

/// The axis map of a chart, from the pixel range and data range `plotters` maps between,
/// converted from canvas pixels to output pixels (an output pixel's centre is the middle of
/// its S × S block).
pub(super) fn axis_map(chart: &Chart<'_, '_>) -> AxisMap {
    let spec = chart.as_coord_spec();
    let (px, py) = (spec.get_x_axis_pixel_range(), spec.get_y_axis_pixel_range());
    let (xr, yr) = (spec.get_x_range(), spec.get_y_range());
    let out = |c: i32| (c as f64 + 0.5) / SF - 0.5;
    AxisMap {
        area: PixelRect {
            left: out(px.start),
            top: out(py.start),
            width: (px.end - px.start) as f64 / SF,
            height: (py.end - py.start) as f64 / SF,
        },
        x: (xr.start, xr.end),
        y: (yr.start, yr.end),
    }
}

/// The tick values `plotters` puts on `[lo, hi]` for at most `max` labels.
pub(super) fn key_points(lo: f64, hi: f64, max: usize) -> Vec<f64> {
    RangedCoordf64::from(lo..hi).key_points(max)
}

/// Decimals that tell the tick values on `[lo, hi]` (at most `max` of them) apart once
/// scaled by `unit_scale` (1000 for metres shown in millimetres).
pub(super) fn tick_decimals(lo: f64, hi: f64, max: usize, unit_scale: f64) -> usize {
    let kp = key_points(lo, hi, max);
    let step = match kp.as_slice() {
        [a, b, ..] => (b - a) * unit_scale,
        _ => (hi - lo) * unit_scale,
    };
    if !(step.is_finite() && step > 0.0) {
        return 0;
    }
    (-(step.log10() + 1e-9).floor()).max(0.0) as usize
}

/// Light grid at the labelled ticks, dark tick marks and labels, for `chart`.
pub(super) struct Mesh<'a> {
    pub x_labels: usize,
    pub y_labels: usize,
    pub x_format: &'a dyn Fn(&f64) -> String,
    pub y_format: &'a dyn Fn(&f64) -> String,
    pub x_desc: Option<&'a str>,
    pub y_desc: &'a str,
}

impl Mesh<'_> {
    pub(super) fn draw(&self, chart: &mut Chart<'_, '_>) -> DrawResult<()> {
        let tick_font = font(TICK, Color::BLACK);
        // The font's layout box sits above its glyphs' middle by about a fifth of its size;
        // moving y labels down by that centres them on their tick.
        let y_offset = (0.2 * TICK * SF).round() as i32;
        let mut mesh = chart.configure_mesh();
        mesh.x_labels(self.x_labels)
            .y_labels(self.y_labels)
            .x_label_formatter(self.x_format)
            .y_label_formatter(self.y_format)
            .y_label_offset(y_offset)
            .label_style(tick_font)
            .axis_desc_style(font(LABEL, Color::BLACK))
            .y_desc(self.y_desc)
            .bold_line_style(stroke(Color::GRID, 1.0))
            .light_line_style(TRANSPARENT)
            .axis_style(stroke(Color::FRAME, 1.0))
            .set_all_tick_mark_size((TICK_LEN * SF) as i32);
        if let Some(desc) = self.x_desc {
            mesh.x_desc(desc);
        }
        mesh.draw()?;
        Ok(())
    }
}

/// The polyline through `points` as separate segments: plotters fills a wide path as one
/// polygon, and telemetry that turns back on itself within a pixel column came out of that
/// with gaps and with spikes across the whole figure.
pub(super) fn segments(
    points: &[(f64, f64)],
    style: ShapeStyle,
) -> impl Iterator<Item = PathElement<(f64, f64)>> + '_ {
    points
        .windows(2)
        .map(move |w| PathElement::new(vec![w[0], w[1]], style))
}

/// The frame around a chart's plot area, drawn over the data so it stays crisp.
pub(super) fn draw_frame(chart: &Chart<'_, '_>) -> DrawResult<()> {
    let area = chart.plotting_area().strip_coord_spec();
    let (w, h) = area.dim_in_pixel();
    area.draw(&Rectangle::new(
        [(0, 0), (w as i32 - 1, h as i32 - 1)],
        stroke(Color::FRAME, 1.0),
    ))?;
    Ok(())
}

/// Canvas pixels (relative to a chart's plot area) that its data covers, sampled densely
/// enough for the legend to see which corner is free.
#[derive(Default)]
pub(super) struct Covered(Vec<(i32, i32)>);

impl Covered {
    /// Every few pixels along the polyline through `points` (canvas pixels, plot area).
    pub(super) fn path(&mut self, points: &[(i32, i32)]) {
        const STEP: f64 = 4.0 * SF;
        self.0.extend(points.first());
        for w in points.windows(2) {
            let (a, b) = (w[0], w[1]);
            let len = ((b.0 - a.0) as f64).hypot((b.1 - a.1) as f64);
            let n = (len / STEP).ceil().max(1.0) as i32;
            for k in 1..=n {
                let f = k as f64 / n as f64;
                self.0.push((
                    a.0 + ((b.0 - a.0) as f64 * f).round() as i32,
                    a.1 + ((b.1 - a.1) as f64 * f).round() as i32,
                ));
            }
        }
    }

    /// A grid of points over a filled rectangle between corners `a` and `b`.
    pub(super) fn rect(&mut self, a: (i32, i32), b: (i32, i32)) {
        let step = (4.0 * SF) as usize;
        for x in (a.0.min(b.0)..=a.0.max(b.0)).step_by(step) {
            for y in (a.1.min(b.1)..=a.1.max(b.1)).step_by(step) {
                self.0.push((x, y));
            }
        }
    }

    fn count(&self, left: i32, top: i32, w: i32, h: i32) -> usize {
        self.0
            .iter()
            .filter(|(x, y)| *x >= left && *x <= left + w && *y >= top && *y <= top + h)
            .count()
    }
}

/// Length of a legend's line sample, output pixels.
const SAMPLE: f64 = 26.0;

/// Labels the series of `anno` with `label` and a line sample in the legend: `style`, dashed
/// with dash and gap lengths `dash` (canvas pixels) when given.
pub(super) fn legend_line<DB: DrawingBackend>(
    anno: &mut SeriesAnno<'_, DB>,
    label: &str,
    style: ShapeStyle,
    dash: Option<(f64, f64)>,
) {
    let len = (SAMPLE * SF) as i32;
    anno.label(label);
    match dash {
        None => anno.legend(move |(x, y)| PathElement::new(vec![(x, y), (x + len, y)], style)),
        Some((on, off)) => anno.legend(move |(x, y)| {
            DashedPathElement::new(vec![(x, y), (x + len, y)], on, off, style)
        }),
    };
}

/// Labels the series of `anno` with `label` and a filled block in the legend (for bars).
pub(super) fn legend_block<DB: DrawingBackend>(
    anno: &mut SeriesAnno<'_, DB>,
    label: &str,
    color: Color,
) {
    let (len, half) = ((SAMPLE * SF) as i32, (0.3 * LEGEND * SF) as i32);
    anno.label(label).legend(move |(x, y)| {
        Rectangle::new([(x, y - half), (x + len, y + half)], rgb(color).filled())
    });
}

/// Draws the legend of `chart`'s labelled series in the corner of its plot area (top right,
/// top left, bottom right, bottom left; the first of the least covered wins) where it hides
/// the fewest of `covered`.
pub(super) fn draw_legend<'a, 'b: 'a>(
    chart: &mut Chart<'a, 'b>,
    labels: &[&str],
    covered: &Covered,
) -> DrawResult<()> {
    if labels.is_empty() {
        return Ok(());
    }
    let style = font(LEGEND, Color::BLACK);
    let mut text = MultiLineText::<(i32, i32), &str>::new((0, 0), &style);
    for l in labels {
        text.push_line(*l);
    }
    let (tw, th) = text.estimate_dimension()?;
    let margin = (7.0 * SF) as i32;
    let sample = ((SAMPLE + 8.0) * SF) as i32;
    let (w, h) = (tw + sample + 2 * margin, th + 2 * margin);
    let (aw, ah) = chart.plotting_area().dim_in_pixel();
    let inset = (10.0 * SF) as i32;
    let (left, right) = (inset, aw as i32 - inset - w);
    let (top, bottom) = (inset, ah as i32 - inset - h);
    let corners = [(right, top), (left, top), (right, bottom), (left, bottom)];
    let mut best = corners[0];
    let mut best_count = covered.count(best.0, best.1, w, h);
    for &(x, y) in &corners[1..] {
        let n = covered.count(x, y, w, h);
        if n < best_count {
            (best, best_count) = ((x, y), n);
        }
    }
    chart
        .configure_series_labels()
        .position(SeriesLabelPosition::Coordinate(best.0, best.1))
        .margin(margin)
        .legend_area_size(sample)
        .label_font(style)
        .background_style(WHITE.mix(0.92))
        .border_style(stroke(Color::rgb(200, 200, 200), 1.0))
        .draw()?;
    Ok(())
}
