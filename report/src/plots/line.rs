//! Line plots of time series: one or more panels stacked on a shared x axis (force over time
//! above position over time), bars (a thickness per slice), and vertical event markers
//! (stroke starts) labelled above the top panel.

use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use plotters::style::Color as _;

use super::chart::{
    axis_map, draw_frame, draw_legend, font, key_points, legend_block, legend_line, rgb, segments,
    stroke, tick_decimals, title_font, Bitmap, Chart, Covered, DrawResult, Mesh, EDGE, EVENT,
    LABEL, SF, TICK, TICK_LEN, TITLE,
};
use super::{check_series, padded_range, AxisMap, Color, LineStyle, PlotError, Rendered, PALETTE};
use crate::format::fixed;

/// Gap between stacked panels, output pixels.
const PANEL_GAP: f64 = 18.0;
/// Least space between two event labels, output pixels: closer ones run together into one
/// line of text, so the later one is left out.
const EVENT_GAP: f64 = 16.0;

/// One curve: `y(x)` with a legend label.
#[derive(Clone, Debug, PartialEq)]
pub struct Series {
    /// Legend text; empty: not in the legend.
    pub label: String,
    /// x of each point, in the plot's x unit (seconds for time series).
    pub x: Vec<f64>,
    /// y of each point, in its panel's unit.
    pub y: Vec<f64>,
    /// `None`: the next palette colour of its panel.
    pub color: Option<Color>,
    /// Solid, dashed or dotted.
    pub style: LineStyle,
    /// Line width, output pixels.
    pub width: f64,
}

impl Series {
    /// A solid 1.5 px line through `(x[i], y[i])` in the panel's next palette colour.
    pub fn new(label: impl Into<String>, x: &[f64], y: &[f64]) -> Self {
        Series {
            label: label.into(),
            x: x.to_vec(),
            y: y.to_vec(),
            color: None,
            style: LineStyle::Solid,
            width: 1.5,
        }
    }
    /// The series in `color`.
    #[must_use]
    pub fn color(mut self, color: Color) -> Self {
        self.color = Some(color);
        self
    }
    /// The series stroked in `style`.
    #[must_use]
    pub fn style(mut self, style: LineStyle) -> Self {
        self.style = style;
        self
    }
    /// The series `width` output pixels wide.
    #[must_use]
    pub fn width(mut self, width: f64) -> Self {
        self.width = width;
        self
    }
}

/// Bars from zero to `heights[i]`, centred on `x[i]`, with one legend entry.
#[derive(Clone, Debug, PartialEq)]
pub struct Bars {
    /// Legend text; empty: not in the legend.
    pub label: String,
    /// Centre of each bar, in the plot's x unit.
    pub x: Vec<f64>,
    /// Height of each bar, in its panel's unit (negative bars hang down from zero).
    pub heights: Vec<f64>,
    /// `None`: the next palette colour of its panel.
    pub color: Option<Color>,
    /// Width of each bar, in the plot's x unit.
    pub width: f64,
}

impl Bars {
    /// Bars 0.6 x units wide (adjacent integers stay apart).
    pub fn new(label: impl Into<String>, x: &[f64], heights: &[f64]) -> Self {
        Bars {
            label: label.into(),
            x: x.to_vec(),
            heights: heights.to_vec(),
            color: None,
            width: 0.6,
        }
    }
    /// The bars in `color`.
    #[must_use]
    pub fn color(mut self, color: Color) -> Self {
        self.color = Some(color);
        self
    }
    /// Bars `width` x units wide.
    #[must_use]
    pub fn width(mut self, width: f64) -> Self {
        self.width = width;
        self
    }
}

/// One stacked panel: a y axis with its label (with unit), its series and bars.
#[derive(Clone, Debug, PartialEq)]
pub struct Panel {
    /// The y axis label, with its unit: "force (N)".
    pub y_label: String,
    /// Curves, drawn in order over the bars.
    pub series: Vec<Series>,
    /// Bar groups, drawn in order under the curves.
    pub bars: Vec<Bars>,
    /// Fixed y range; `None` fits the data (and zero, under bars) with a 5 % margin.
    pub y_range: Option<(f64, f64)>,
}

impl Panel {
    /// An empty panel with y axis label `y_label`.
    pub fn new(y_label: impl Into<String>) -> Self {
        Panel {
            y_label: y_label.into(),
            series: Vec::new(),
            bars: Vec::new(),
            y_range: None,
        }
    }
    /// The panel with `series` added.
    #[must_use]
    pub fn series(mut self, series: Series) -> Self {
        self.series.push(series);
        self
    }
    /// The panel with `bars` added.
    #[must_use]
    pub fn bars(mut self, bars: Bars) -> Self {
        self.bars.push(bars);
        self
    }
    /// The panel showing y from `lo` to `hi`; what lies outside is cut off.
    #[must_use]
    pub fn y_range(mut self, lo: f64, hi: f64) -> Self {
        self.y_range = Some((lo, hi));
        self
    }
}

/// A vertical line across every panel at `x`, labelled above the top panel.
#[derive(Clone, Debug, PartialEq)]
pub struct EventMarker {
    /// Where the event happened, in the plot's x unit.
    pub x: f64,
    /// Text above the top panel ("stroke 3").
    pub label: String,
}

impl EventMarker {
    /// Markers at `xs` labelled `"{prefix} 1"`, `"{prefix} 2"`, … (`"stroke 3"`).
    pub fn numbered(prefix: &str, xs: &[f64]) -> Vec<EventMarker> {
        xs.iter()
            .enumerate()
            .map(|(k, &x)| EventMarker {
                x,
                label: format!("{prefix} {}", k + 1),
            })
            .collect()
    }
}

/// A figure of stacked panels sharing the x axis.
///
/// ```
/// use sous_report::plots::{LinePlot, Panel, Series};
/// let t = [0.0, 1.0, 2.0, 3.0];
/// let fz = [0.0, 4.0, 9.5, 10.0];
/// let fig = LinePlot::new("Contact force", "time (s)")
///     .panel(Panel::new("force (N)").series(Series::new("f_z", &t, &fz)))
///     .event(1.0, "stroke 1");
/// let rendered = fig.render()?;
/// assert_eq!(rendered.axes[0].x, (0.0, 3.0));
/// // rendered.save(Path::new("out/plots/force.png"))?;
/// # Ok::<(), sous_report::plots::PlotError>(())
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct LinePlot {
    /// Title above the figure; empty: none.
    pub title: String,
    /// The x axis label, with its unit: "time (s)".
    pub x_label: String,
    /// Width, output pixels.
    pub width: u32,
    /// Height, output pixels.
    pub height: u32,
    /// Panels, top to bottom.
    pub panels: Vec<Panel>,
    /// Vertical markers across every panel.
    pub events: Vec<EventMarker>,
}

impl LinePlot {
    /// A 1200 × 800 px figure (6 × 4 in at 200 dpi).
    pub fn new(title: impl Into<String>, x_label: impl Into<String>) -> Self {
        LinePlot {
            title: title.into(),
            x_label: x_label.into(),
            width: 1200,
            height: 800,
            panels: Vec::new(),
            events: Vec::new(),
        }
    }
    /// The figure `width × height` output pixels large.
    #[must_use]
    pub fn size(mut self, width: u32, height: u32) -> Self {
        self.width = width;
        self.height = height;
        self
    }
    /// The figure with `panel` added below the others.
    #[must_use]
    pub fn panel(mut self, panel: Panel) -> Self {
        self.panels.push(panel);
        self
    }
    /// The figure with an event marker at `x`.
    #[must_use]
    pub fn event(mut self, x: f64, label: impl Into<String>) -> Self {
        self.events.push(EventMarker {
            x,
            label: label.into(),
        });
        self
    }

    fn check(&self) -> Result<(), PlotError> {
        let plot = || self.title.clone();
        let (min_w, min_h) = (240, 120 + 100 * self.panels.len() as u32);
        if self.width < min_w || self.height < min_h {
            return Err(PlotError::TooSmall {
                plot: plot(),
                width: self.width,
                height: self.height,
                min_w,
                min_h,
            });
        }
        if self.panels.is_empty() {
            return Err(PlotError::Nothing {
                plot: plot(),
                why: "no panel".to_string(),
            });
        }
        let invalid = |why: String| Err(PlotError::Invalid { plot: plot(), why });
        for p in &self.panels {
            if p.series.is_empty() && p.bars.is_empty() {
                return Err(PlotError::Nothing {
                    plot: plot(),
                    why: format!("panel {:?} has no series", p.y_label),
                });
            }
            for s in &p.series {
                check_series(&self.title, &s.label, &s.x, &s.y)?;
                if !(s.width.is_finite() && s.width > 0.0) {
                    return invalid(format!("series {:?} has line width {}", s.label, s.width));
                }
            }
            for b in &p.bars {
                check_series(&self.title, &b.label, &b.x, &b.heights)?;
                if !(b.width.is_finite() && b.width > 0.0) {
                    return invalid(format!("bars {:?} are {} wide", b.label, b.width));
                }
            }
            if let Some((lo, hi)) = p.y_range {
                if !(lo.is_finite() && hi.is_finite() && lo < hi) {
                    return invalid(format!("panel {:?} has y range [{lo}, {hi}]", p.y_label));
                }
            }
        }
        if let Some(e) = self.events.iter().find(|e| !e.x.is_finite()) {
            return invalid(format!("event {:?} is at x = {}", e.label, e.x));
        }
        Ok(())
    }

    /// Draws the figure.
    pub fn render(&self) -> Result<Rendered, PlotError> {
        self.check()?;
        let layout = Layout::of(self);
        let (image, axes) = Bitmap::new(self.width, self.height)
            .render(&self.title, |root| self.draw(root, &layout))?;
        Ok(Rendered { image, axes })
    }

    /// The x range shared by the panels: tight around the data and the events (time series
    /// read best without an empty margin before the start).
    fn x_range(&self) -> (f64, f64) {
        let bars = self.panels.iter().flat_map(|p| &p.bars);
        let xs = self
            .panels
            .iter()
            .flat_map(|p| &p.series)
            .flat_map(|s| s.x.iter().copied())
            .chain(bars.flat_map(|b| {
                b.x.iter()
                    .flat_map(move |x| [x - b.width / 2.0, x + b.width / 2.0])
            }))
            .chain(self.events.iter().map(|e| e.x));
        let (lo, hi) = min_max(xs);
        if hi > lo {
            (lo, hi)
        } else {
            padded_range(lo, hi, 0.0)
        }
    }

    fn draw(
        &self,
        root: &DrawingArea<BitMapBackend<'_, plotters::backend::RGBPixel>, plotters::coord::Shift>,
        layout: &Layout,
    ) -> DrawResult<Vec<AxisMap>> {
        root.fill(&WHITE)?;
        if !self.title.is_empty() {
            let style = title_font().pos(Pos::new(HPos::Center, VPos::Top));
            root.draw_text(
                &self.title,
                &style,
                ((self.width as f64 * SF / 2.0) as i32, (14.0 * SF) as i32),
            )?;
        }
        // One left label area for every panel, as wide as the widest tick label needs, so
        // the plot areas line up.
        let tick_font = font(TICK, Color::BLACK);
        let mut widest = 0u32;
        for (range, decimals) in layout.y.iter().zip(&layout.y_decimals) {
            for v in key_points(range.0, range.1, layout.y_labels) {
                widest = widest.max(root.estimate_text_size(&fixed(v, *decimals), &tick_font)?.0);
            }
        }
        let y_area = widest as f64 + (3.0 * TICK_LEN + 1.3 * LABEL + 10.0) * SF;
        let body = root.margin(
            (layout.top * SF) as i32,
            (10.0 * SF) as i32,
            (8.0 * SF) as i32,
            (EDGE * SF) as i32,
        );
        let n = self.panels.len();
        let step = (layout.panel_h + PANEL_GAP) * SF;
        let breaks: Vec<i32> = (1..n).map(|k| (k as f64 * step).round() as i32).collect();
        let areas = body.split_by_breakpoints::<i32, i32, _, _>([], breaks);
        let x_format = |v: &f64| fixed(*v, layout.x_decimals);
        let mut axes = Vec::with_capacity(n);
        for (i, (panel, area)) in self.panels.iter().zip(&areas).enumerate() {
            let last = i + 1 == n;
            let (y_lo, y_hi) = layout.y[i];
            let mut chart = ChartBuilder::on(area)
                .margin_bottom(if last { 0 } else { (PANEL_GAP * SF) as i32 })
                .x_label_area_size(if last { (layout.x_area * SF) as i32 } else { 0 })
                .y_label_area_size(y_area as i32)
                .build_cartesian_2d(layout.x.0..layout.x.1, y_lo..y_hi)?;
            let decimals = layout.y_decimals[i];
            let y_format = |v: &f64| fixed(*v, decimals);
            Mesh {
                x_labels: layout.x_labels,
                y_labels: layout.y_labels,
                x_format: &x_format,
                y_format: &y_format,
                x_desc: last.then_some(self.x_label.as_str()),
                y_desc: &panel.y_label,
            }
            .draw(&mut chart)?;
            let map = axis_map(&chart);
            self.draw_events(&mut chart, i == 0)?;
            let covered = draw_panel(&mut chart, panel, &map)?;
            draw_frame(&chart)?;
            let labels: Vec<&str> = panel
                .bars
                .iter()
                .map(|b| b.label.as_str())
                .chain(panel.series.iter().map(|s| s.label.as_str()))
                .filter(|l| !l.is_empty())
                .collect();
            draw_legend(&mut chart, &labels, &covered)?;
            axes.push(map);
        }
        Ok(axes)
    }

    /// Dashed vertical lines at the events; on the top panel, their labels above it, leaving
    /// out one that would overlap its left neighbour (the lines still show every event).
    fn draw_events(&self, chart: &mut Chart<'_, '_>, labelled: bool) -> DrawResult<()> {
        let (y_lo, y_hi) = {
            let r = chart.as_coord_spec().get_y_range();
            (r.start, r.end)
        };
        let style = stroke(Color::MUTED, 1.0);
        for e in &self.events {
            chart.draw_series(DashedLineSeries::new(
                [(e.x, y_lo), (e.x, y_hi)],
                5.0 * SF,
                4.0 * SF,
                style,
            ))?;
        }
        if !labelled {
            return Ok(());
        }
        let text = font(EVENT, Color::MUTED).pos(Pos::new(HPos::Center, VPos::Bottom));
        let area = chart.plotting_area();
        let mut free_from = i32::MIN;
        for e in &self.events {
            let (x, y) = chart.backend_coord(&(e.x, y_hi));
            let (w, _) = area.estimate_text_size(&e.label, &text)?;
            let half = (w / 2) as i32;
            if x - half < free_from.saturating_add((EVENT_GAP * SF) as i32) {
                continue;
            }
            let (bx, by) = area.get_base_pixel();
            area.strip_coord_spec().draw_text(
                &e.label,
                &text,
                (x - bx, y - by - (4.0 * SF) as i32),
            )?;
            free_from = x + half;
        }
        Ok(())
    }
}

/// Where the parts of a line plot go, output pixels, and the ranges and ticks of its axes.
struct Layout {
    /// From the top of the figure to the top of the first panel.
    top: f64,
    /// Height of each panel's plot area.
    panel_h: f64,
    /// Height of the x tick labels and axis label under the last panel.
    x_area: f64,
    x: (f64, f64),
    y: Vec<(f64, f64)>,
    x_labels: usize,
    y_labels: usize,
    x_decimals: usize,
    y_decimals: Vec<usize>,
}

impl Layout {
    fn of(plot: &LinePlot) -> Layout {
        let title = if plot.title.is_empty() {
            0.0
        } else {
            TITLE * 1.25 + 20.0
        };
        let events = if plot.events.is_empty() {
            10.0
        } else {
            EVENT + 14.0
        };
        let top = title + events;
        let x_area = 3.0 * TICK_LEN + TICK + 8.0 + LABEL * 1.25;
        let n = plot.panels.len() as f64;
        let panel_h = (plot.height as f64 - top - 10.0 - x_area - PANEL_GAP * (n - 1.0)) / n;
        let x_labels = ((plot.width as f64 - 200.0) / 90.0)
            .round()
            .clamp(3.0, 16.0) as usize;
        let y_labels = (panel_h / 40.0).round().clamp(3.0, 10.0) as usize;
        let (x_lo, x_hi) = plot.x_range();
        let x = match key_points(x_lo, x_hi, x_labels).as_slice() {
            [a, b, ..] => snap_to_ticks(x_lo, x_hi, b - a),
            _ => (x_lo, x_hi),
        };
        let y: Vec<(f64, f64)> = plot.panels.iter().map(panel_y_range).collect();
        Layout {
            top,
            panel_h,
            x_area,
            x,
            x_labels,
            y_labels,
            x_decimals: tick_decimals(x.0, x.1, x_labels, 1.0),
            y_decimals: y
                .iter()
                .map(|r| tick_decimals(r.0, r.1, y_labels, 1.0))
                .collect(),
            y,
        }
    }
}

/// Draws the bars and series of `panel`; returns the plot-area pixels they cover.
fn draw_panel(chart: &mut Chart<'_, '_>, panel: &Panel, map: &AxisMap) -> DrawResult<Covered> {
    let mut covered = Covered::default();
    let base = chart.plotting_area().get_base_pixel();
    let local = |c: (i32, i32)| (c.0 - base.0, c.1 - base.1);
    let (y_lo, y_hi) = map.y;
    for (k, b) in panel.bars.iter().enumerate() {
        let color = b
            .color
            .unwrap_or(PALETTE[(panel.series.len() + k) % PALETTE.len()]);
        let half = b.width / 2.0;
        let rects: Vec<[(f64, f64); 2]> =
            b.x.iter()
                .zip(&b.heights)
                .map(|(&x, &h)| {
                    [
                        (x - half, 0.0_f64.clamp(y_lo, y_hi)),
                        (x + half, h.clamp(y_lo, y_hi)),
                    ]
                })
                .collect();
        for r in &rects {
            covered.rect(
                local(chart.backend_coord(&r[0])),
                local(chart.backend_coord(&r[1])),
            );
        }
        let anno = chart.draw_series(
            rects
                .into_iter()
                .map(|r| Rectangle::new(r, rgb(color).filled())),
        )?;
        if !b.label.is_empty() {
            legend_block(anno, &b.label, color);
        }
    }
    for (k, s) in panel.series.iter().enumerate() {
        let color = s.color.unwrap_or(PALETTE[k % PALETTE.len()]);
        let style = stroke(color, s.width);
        let dash = match s.style {
            LineStyle::Solid => None,
            LineStyle::Dashed => Some((7.0, 4.0)),
            LineStyle::Dotted => Some((1.5, 3.0)),
        }
        .map(|(on, off)| (on * s.width.max(1.0) * SF, off * s.width.max(1.0) * SF));
        let column = |x: f64| (map.to_px(x, y_lo).0 * SF).floor() as i64;
        let points = decimate(s.x.iter().copied().zip(s.y.iter().copied()), column);
        let mut first = true;
        for piece in clip_y(&points, y_lo, y_hi) {
            let px: Vec<(i32, i32)> = piece
                .iter()
                .map(|p| local(chart.backend_coord(p)))
                .collect();
            covered.path(&px);
            let anno = match (piece.len(), dash) {
                (1, _) => chart.draw_series(std::iter::once(Circle::new(
                    piece[0],
                    (1.5 * s.width * SF) as i32,
                    rgb(color).filled(),
                )))?,
                (_, None) => chart.draw_series(segments(&piece, style))?,
                (_, Some((on, off))) => {
                    chart.draw_series(DashedLineSeries::new(piece, on, off, style))?
                }
            };
            if first && !s.label.is_empty() {
                legend_line(anno, &s.label, style, dash);
            }
            first = false;
        }
    }
    Ok(covered)
}

/// The pieces of the polyline through `points` that lie within `lo ≤ y ≤ hi`, cut where it
/// crosses a bound, so that a fixed y range cuts a curve off rather than drawing it over the
/// neighbouring panel.
fn clip_y(points: &[(f64, f64)], lo: f64, hi: f64) -> Vec<Vec<(f64, f64)>> {
    let inside = |y: f64| (lo..=hi).contains(&y);
    let cross =
        |a: (f64, f64), b: (f64, f64), y: f64| (a.0 + (b.0 - a.0) * (y - a.1) / (b.1 - a.1), y);
    let mut pieces = Vec::new();
    let mut current: Vec<(f64, f64)> = Vec::new();
    for (i, &p) in points.iter().enumerate() {
        let prev = i.checked_sub(1).map(|j| points[j]);
        match (prev, inside(p.1)) {
            (None, true) => current.push(p),
            (None, false) => {}
            (Some(a), true) => {
                if !inside(a.1) {
                    current.push(cross(a, p, if a.1 > hi { hi } else { lo }));
                }
                current.push(p);
            }
            (Some(a), false) => {
                let bound = if p.1 > hi { hi } else { lo };
                if inside(a.1) {
                    current.push(cross(a, p, bound));
                    pieces.push(std::mem::take(&mut current));
                } else if (a.1 > hi) != (p.1 > hi) {
                    // The segment passes through the whole range from one side to the other.
                    let enter = if a.1 > hi { hi } else { lo };
                    pieces.push(vec![cross(a, p, enter), cross(a, p, bound)]);
                }
            }
        }
    }
    if !current.is_empty() {
        pieces.push(current);
    }
    pieces
}

/// Moves an end of `[lo, hi]` out to the next multiple of `step` when that is within 2 % of
/// the span, so an axis that nearly reaches a tick (11.99 s) ends on it (12 s) and says so.
fn snap_to_ticks(lo: f64, hi: f64, step: f64) -> (f64, f64) {
    if !(step.is_finite() && step > 0.0) {
        return (lo, hi);
    }
    let slack = 0.02 * (hi - lo);
    let up = (hi / step).ceil() * step;
    let down = (lo / step).floor() * step;
    (
        if lo - down <= slack { down } else { lo },
        if up - hi <= slack { up } else { hi },
    )
}

/// The points of a polyline (in drawing order) reduced to at most four per run of
/// consecutive points in one canvas pixel `column`: the first, lowest, highest and last, in
/// their order. Drawn, they cover the same pixels as the full line (M4 aggregation, Jugel et
/// al., VLDB 2014), so a ten-minute 100 Hz recording draws as fast as a short one and keeps
/// every spike.
fn decimate(
    points: impl Iterator<Item = (f64, f64)>,
    column: impl Fn(f64) -> i64,
) -> Vec<(f64, f64)> {
    /// Of the run of consecutive points in one column, by index: first, min-y, max-y, last.
    type Picks = [(usize, (f64, f64)); 4];
    let mut out: Vec<(f64, f64)> = Vec::new();
    let mut run: Option<(i64, Picks)> = None;
    let flush = |out: &mut Vec<(f64, f64)>, picks: Picks| {
        let mut picks = picks;
        picks.sort_by_key(|(i, _)| *i);
        let mut last = usize::MAX;
        for (i, p) in picks {
            if i != last {
                out.push(p);
                last = i;
            }
        }
    };
    for (i, p) in points.enumerate() {
        let c = column(p.0);
        match &mut run {
            Some((rc, picks)) if *rc == c => {
                if p.1 < picks[1].1 .1 {
                    picks[1] = (i, p);
                }
                if p.1 > picks[2].1 .1 {
                    picks[2] = (i, p);
                }
                picks[3] = (i, p);
            }
            _ => {
                if let Some((_, picks)) = run.take() {
                    flush(&mut out, picks);
                }
                run = Some((c, [(i, p); 4]));
            }
        }
    }
    if let Some((_, picks)) = run {
        flush(&mut out, picks);
    }
    out
}

fn panel_y_range(p: &Panel) -> (f64, f64) {
    p.y_range.unwrap_or_else(|| {
        let zero = (!p.bars.is_empty()).then_some(0.0);
        let values = p
            .series
            .iter()
            .flat_map(|s| s.y.iter().copied())
            .chain(p.bars.iter().flat_map(|b| b.heights.iter().copied()))
            .chain(zero);
        let (lo, hi) = min_max(values);
        padded_range(lo, hi, 0.05)
    })
}

fn min_max(values: impl Iterator<Item = f64>) -> (f64, f64) {
    values.fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
        (lo.min(v), hi.max(v))
    })
}

#[cfg(test)]
mod tests {
    use super::super::tests::{has_color_near, png_size};
    use super::*;

    const RED: Color = Color::rgb(220, 0, 0);

    fn ramp() -> (Vec<f64>, Vec<f64>) {
        let x: Vec<f64> = (0..=100).map(|i| i as f64 * 0.1).collect();
        let y = x.iter().map(|x| 2.0 * x - 3.0).collect();
        (x, y)
    }

    #[test]
    fn curves_land_where_the_axis_mapping_says() {
        let (x, y) = ramp();
        let fig = LinePlot::new("ramp", "time (s)")
            .size(900, 500)
            .panel(Panel::new("value (N)").series(Series::new("", &x, &y).color(RED)));
        let r = fig.render().expect("render");
        assert_eq!((r.image.width, r.image.height), (900, 500));
        let map = r.axes[0];
        // The fitted y range is the data range plus 5 % each side: [-3, 17] → [-4, 18].
        assert!((map.y.0 + 4.0).abs() < 1e-12 && (map.y.1 - 18.0).abs() < 1e-12);
        assert_eq!(map.x, (0.0, 10.0));
        for xv in [1.0, 4.0, 7.5] {
            let on = map.to_px(xv, 2.0 * xv - 3.0);
            assert!(
                has_color_near(&r.image, on, 1, RED, 60),
                "curve missing at x = {xv}"
            );
            let off = map.to_px(xv, 2.0 * xv + 3.0);
            assert!(
                !has_color_near(&r.image, off, 2, RED, 90),
                "stray red at x = {xv}"
            );
        }
    }

    #[test]
    fn the_axis_map_is_the_one_plotters_draws_with() {
        let (x, y) = ramp();
        let fig = LinePlot::new("map", "t").panel(Panel::new("y").series(Series::new("", &x, &y)));
        let layout = Layout::of(&fig);
        let checked = Bitmap::new(fig.width, fig.height).render("map", |root| {
            let chart = ChartBuilder::on(root)
                .margin(37)
                .x_label_area_size(50)
                .y_label_area_size(61)
                .build_cartesian_2d(layout.x.0..layout.x.1, -4.0..18.0)?;
            let map = axis_map(&chart);
            for (xv, yv) in [(0.0, -4.0), (10.0, 18.0), (3.3, 7.1)] {
                let (cx, cy) = chart.backend_coord(&(xv, yv));
                let (ox, oy) = map.to_px(xv, yv);
                // The canvas pixel plotters fills, in output pixels, against the map.
                let (px, py) = ((cx as f64 + 0.5) / SF - 0.5, (cy as f64 + 0.5) / SF - 0.5);
                assert!(
                    (px - ox).abs() <= 0.5 && (py - oy).abs() <= 0.5,
                    "{xv}, {yv}"
                );
            }
            Ok(())
        });
        assert!(checked.is_ok(), "{:?}", checked.err());
    }

    #[test]
    fn bars_fill_from_zero_to_their_height() {
        let fig = LinePlot::new("bars", "slice").size(600, 400).panel(
            Panel::new("thickness (mm)")
                .bars(Bars::new("slice", &[1.0, 2.0, 3.0], &[4.0, 8.0, 6.0]).color(RED)),
        );
        let r = fig.render().expect("render");
        let map = r.axes[0];
        assert!(map.y.0 <= 0.0 && map.x.0 <= 0.7 && map.x.1 >= 3.3);
        for (x, h) in [(1.0, 4.0), (2.0, 8.0), (3.0, 6.0)] {
            for f in [0.1, 0.5, 0.9] {
                assert!(
                    has_color_near(&r.image, map.to_px(x, h * f), 0, RED, 10),
                    "bar {x}"
                );
                assert!(has_color_near(
                    &r.image,
                    map.to_px(x + 0.2, h * f),
                    0,
                    RED,
                    10
                ));
            }
            // Above the bar, and between bars, no red.
            assert!(
                !has_color_near(&r.image, map.to_px(x, h + 0.6), 1, RED, 90),
                "bar {x} too tall"
            );
            assert!(!has_color_near(
                &r.image,
                map.to_px(x + 0.5, 0.5),
                1,
                RED,
                90
            ));
        }
    }

    #[test]
    fn dashed_series_are_drawn_in_dashes_along_their_path() {
        let x: Vec<f64> = (0..=100).map(|i| i as f64 * 0.1).collect();
        let y = vec![1.0; x.len()];
        let fig = LinePlot::new("dashes", "t").size(900, 400).panel(
            Panel::new("y")
                .series(
                    Series::new("setpoint", &x, &y)
                        .color(RED)
                        .style(LineStyle::Dashed),
                )
                .y_range(0.0, 2.0),
        );
        let r = fig.render().expect("render");
        let map = r.axes[0];
        let along: Vec<bool> = (0..200)
            .map(|k| {
                let px = map.to_px(1.0 + k as f64 * 0.04, 1.0);
                has_color_near(&r.image, px, 0, RED, 60)
            })
            .collect();
        let on = along.iter().filter(|b| **b).count();
        assert!(on > 80 && on < 180, "dash pixels {on}/200");
    }

    #[test]
    fn noise_and_spikes_stay_inside_their_panel() {
        let x: Vec<f64> = (0..2000).map(|i| i as f64 * 0.01).collect();
        let y: Vec<f64> = (0..2000)
            .map(|i| if i == 700 { 10.0 } else { 0.0 })
            .collect();
        let fig = LinePlot::new("spike", "t")
            .size(900, 400)
            .panel(Panel::new("f (N)").series(Series::new("", &x, &y).color(RED).width(2.0)));
        let r = fig.render().expect("render");
        let map = r.axes[0];
        // The spike's top is drawn; nothing red above the plot area or below it.
        assert!(has_color_near(&r.image, map.to_px(7.0, 9.8), 2, RED, 80));
        let red_outside = (0..r.image.width as i64)
            .flat_map(|c| {
                let above = 0..(map.area.top as i64 - 2);
                let below = (map.area.bottom() as i64 + 3)..r.image.height as i64;
                above.chain(below).map(move |row| (c, row))
            })
            .filter(|&(c, row)| has_color_near(&r.image, (c as f64, row as f64), 0, RED, 80))
            .count();
        assert_eq!(red_outside, 0);
    }

    #[test]
    fn a_fixed_y_range_cuts_curves_off_at_its_bounds() {
        let pieces = clip_y(
            &[(0.0, 0.0), (1.0, 2.0), (2.0, 0.0), (3.0, -2.0), (4.0, 2.0)],
            -1.0,
            1.0,
        );
        assert_eq!(
            pieces,
            vec![
                vec![(0.0, 0.0), (0.5, 1.0)],
                vec![(1.5, 1.0), (2.0, 0.0), (2.5, -1.0)],
                vec![(3.25, -1.0), (3.75, 1.0)],
            ]
        );
        assert!(clip_y(&[(0.0, 5.0), (1.0, 6.0)], -1.0, 1.0).is_empty());
    }

    #[test]
    fn decimation_keeps_extremes_order_and_ends() {
        // 100 000 points over 1000 columns with a one-sample spike: at most 4 per column.
        const BUCKET: f64 = 0.5;
        let column = |x: f64| (x / BUCKET).floor() as i64;
        let pts: Vec<(f64, f64)> = (0..100_000)
            .map(|i| {
                let x = i as f64 * 0.005;
                let y = if i == 61_234 {
                    -80.0
                } else {
                    (x * 0.7).sin() * 20.0 + (i % 7) as f64
                };
                (x, y)
            })
            .collect();
        let d = decimate(pts.iter().copied(), column);
        assert!(d.len() <= 4 * 1000, "{} points", d.len());
        assert_eq!(d.first(), pts.first());
        assert_eq!(d.last(), pts.last());
        assert!(d.contains(&pts[61_234]), "the spike was dropped");
        assert!(d.windows(2).all(|w| w[0].0 <= w[1].0), "order changed");
        // Per column, the extremes of the full data are kept.
        let c = column(pts[40_000].0);
        let full: Vec<f64> = pts
            .iter()
            .filter(|p| column(p.0) == c)
            .map(|p| p.1)
            .collect();
        let kept: Vec<f64> = d.iter().filter(|p| column(p.0) == c).map(|p| p.1).collect();
        let max = |v: &[f64]| v.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        let min = |v: &[f64]| v.iter().copied().fold(f64::INFINITY, f64::min);
        assert_eq!((max(&full), min(&full)), (max(&kept), min(&kept)));
        // Short series pass through unchanged.
        let few = [(0.0, 1.0), (3.0, 2.0), (6.0, 0.0)];
        assert_eq!(decimate(few.iter().copied(), column), few);
    }

    #[test]
    fn an_axis_that_nearly_reaches_a_tick_ends_on_it() {
        assert_eq!(snap_to_ticks(0.01, 11.99, 1.0), (0.0, 12.0));
        assert_eq!(snap_to_ticks(0.5, 11.5, 1.0), (0.5, 11.5));
        let t: Vec<f64> = (1..=1199).map(|i| i as f64 * 0.01).collect();
        let r = LinePlot::new("snap", "t")
            .panel(Panel::new("y").series(Series::new("", &t, &t)))
            .render()
            .expect("render");
        assert_eq!(r.axes[0].x, (0.0, 12.0));
    }

    #[test]
    fn stacked_panels_share_the_time_axis() {
        let (x, y) = ramp();
        let fig = LinePlot::new("stack", "time (s)")
            .panel(Panel::new("force (N)").series(Series::new("f_z", &x, &y)))
            .panel(Panel::new("z (m)").series(Series::new("z", &x[..50], &y[..50])))
            .event(2.5, "1")
            .event(6.0, "2");
        let r = fig.render().expect("render");
        assert_eq!((r.image.width, r.image.height), (1200, 800));
        let (a, b) = (r.axes[0], r.axes[1]);
        assert_eq!(a.x, b.x);
        assert_eq!(a.area.left, b.area.left);
        assert_eq!(a.area.width, b.area.width);
        assert_eq!(a.area.height, b.area.height);
        assert!(b.area.top > a.area.bottom());
        // The event marker is drawn (dashed, so look along its length) in both panels.
        for map in [a, b] {
            let x = map.to_px(2.5, 0.0).0;
            let hits = (0..40)
                .filter(|k| {
                    let y = map.area.top + 10.0 + *k as f64 * (map.area.height - 20.0) / 40.0;
                    // A one-pixel line may straddle two columns at half strength.
                    has_color_near(&r.image, (x, y), 1, Color::rgb(160, 160, 160), 62)
                })
                .count();
            assert!(hits >= 10, "event marker barely visible: {hits}/40");
        }
    }

    #[test]
    fn bad_input_is_a_clear_error() {
        let (x, mut y) = ramp();
        let empty =
            LinePlot::new("e", "t").panel(Panel::new("y").series(Series::new("s", &[], &[])));
        assert!(matches!(empty.render(), Err(PlotError::EmptySeries { .. })));
        y[7] = f64::NAN;
        let nan = LinePlot::new("n", "t").panel(Panel::new("y").series(Series::new("fz", &x, &y)));
        match nan.render() {
            Err(PlotError::NonFinite { series, index, .. }) => {
                assert_eq!((series.as_str(), index), ("fz", 7))
            }
            other => panic!("expected NonFinite, got {:?}", other.map(|r| r.axes)),
        }
        assert!(matches!(
            LinePlot::new("none", "t").render(),
            Err(PlotError::Nothing { .. })
        ));
        let tiny = LinePlot::new("tiny", "t")
            .size(100, 80)
            .panel(Panel::new("y").series(Series::new("s", &x, &x)));
        assert!(matches!(tiny.render(), Err(PlotError::TooSmall { .. })));
        let narrow = LinePlot::new("b", "t")
            .panel(Panel::new("y").bars(Bars::new("s", &[1.0], &[2.0]).width(0.0)));
        assert!(matches!(narrow.render(), Err(PlotError::Invalid { .. })));
    }

    #[test]
    fn a_single_point_and_a_flat_series_still_render() {
        let fig = LinePlot::new("flat", "t")
            .panel(Panel::new("y").series(Series::new("one", &[1.0], &[0.0]).color(RED)))
            .panel(Panel::new("y").series(Series::new("flat", &[0.0, 2.0], &[5.0, 5.0])));
        let r = fig.render().expect("render");
        assert!(r.axes[1].y.0 < 5.0 && r.axes[1].y.1 > 5.0);
        assert!(has_color_near(
            &r.image,
            r.axes[0].to_px(1.0, 0.0),
            1,
            RED,
            60
        ));
    }

    #[test]
    fn saved_png_reads_back_at_its_size() {
        let t: Vec<f64> = (0..1200).map(|i| i as f64 * 0.01).collect();
        let fz: Vec<f64> = t
            .iter()
            .map(|t| 12.0 * (1.0 - (-(t % 3.0) * 4.0).exp()) + 0.4 * (t * 37.0).sin())
            .collect();
        let fx: Vec<f64> = t.iter().map(|t| 2.0 * (t * 2.1).sin()).collect();
        let z: Vec<f64> = t
            .iter()
            .map(|t| 0.05 - 0.03 * (1.0 - (-(t % 3.0) * 3.0).exp()))
            .collect();
        let zs: Vec<f64> = t
            .iter()
            .map(|t| 0.05 - 0.032 * (1.0 - (-(t % 3.0) * 5.0).exp()))
            .collect();
        let fig = LinePlot::new("Rolling: contact force and TCP height", "time (s)")
            .panel(
                Panel::new("force (N)")
                    .series(Series::new("f_x", &t, &fx))
                    .series(Series::new("f_z", &t, &fz)),
            )
            .panel(
                Panel::new("z (m)")
                    .series(Series::new("measured", &t, &z))
                    .series(Series::new("setpoint", &t, &zs).style(LineStyle::Dashed)),
            )
            .event(0.0, "1")
            .event(3.0, "2")
            .event(6.0, "3")
            .event(9.0, "4");
        let test_dir = crate::test_dir("line_png");
        let path = test_dir.join("force_position.png");
        fig.render().expect("render").save(&path).expect("save");
        assert_eq!(png_size(&path), (1200, 800));
    }
}
