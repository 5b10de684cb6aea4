//! Line plots of time series: one or more panels stacked on a shared x axis (force over time
//! above position over time), with nice ticks, grid, legend and vertical event markers
//! (stroke starts).

use super::canvas::{Anchor, Canvas, PixelRect};
use super::legend::{draw_legend, LegendEntry};
use super::ticks::{nice_step, ticks, ticks_with_step, Ticks};
use super::{check_series, padded_range, AxisMap, Color, LineStyle, PlotError, Rendered, PALETTE};

/// Text sizes (cap height, output pixels).
const TITLE: f64 = 15.0;
const LABEL: f64 = 12.0;
const TICK: f64 = 10.5;
const EVENT: f64 = 9.0;
const TICK_LEN: f64 = 5.0;
const PANEL_GAP: f64 = 18.0;

/// One curve: `y(x)` with a legend label.
#[derive(Clone, Debug, PartialEq)]
pub struct Series {
    pub label: String,
    pub x: Vec<f64>,
    pub y: Vec<f64>,
    /// `None`: the next palette colour of its panel.
    pub color: Option<Color>,
    pub style: LineStyle,
    /// Line width, output pixels.
    pub width: f64,
}

impl Series {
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
    pub fn color(mut self, color: Color) -> Self {
        self.color = Some(color);
        self
    }
    pub fn style(mut self, style: LineStyle) -> Self {
        self.style = style;
        self
    }
    pub fn width(mut self, width: f64) -> Self {
        self.width = width;
        self
    }
}

/// One stacked panel: a y axis with its label (with unit) and its series.
#[derive(Clone, Debug, PartialEq)]
pub struct Panel {
    pub y_label: String,
    pub series: Vec<Series>,
    /// Fixed y range; `None` fits the data with a 5 % margin.
    pub y_range: Option<(f64, f64)>,
}

impl Panel {
    pub fn new(y_label: impl Into<String>) -> Self {
        Panel {
            y_label: y_label.into(),
            series: Vec::new(),
            y_range: None,
        }
    }
    pub fn series(mut self, series: Series) -> Self {
        self.series.push(series);
        self
    }
    pub fn y_range(mut self, lo: f64, hi: f64) -> Self {
        self.y_range = Some((lo, hi));
        self
    }
}

/// A vertical line across every panel at `x`, labelled above the top panel.
#[derive(Clone, Debug, PartialEq)]
pub struct EventMarker {
    pub x: f64,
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
    pub title: String,
    pub x_label: String,
    pub width: u32,
    pub height: u32,
    pub panels: Vec<Panel>,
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
    pub fn size(mut self, width: u32, height: u32) -> Self {
        self.width = width;
        self.height = height;
        self
    }
    pub fn panel(mut self, panel: Panel) -> Self {
        self.panels.push(panel);
        self
    }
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
        for p in &self.panels {
            if p.series.is_empty() {
                return Err(PlotError::Nothing {
                    plot: plot(),
                    why: format!("panel {:?} has no series", p.y_label),
                });
            }
            for s in &p.series {
                check_series(&self.title, &s.label, &s.x, &s.y)?;
                if !(s.width.is_finite() && s.width > 0.0) {
                    return Err(PlotError::Invalid {
                        plot: plot(),
                        why: format!("series {:?} has line width {}", s.label, s.width),
                    });
                }
            }
            if let Some((lo, hi)) = p.y_range {
                if !(lo.is_finite() && hi.is_finite() && lo < hi) {
                    return Err(PlotError::Invalid {
                        plot: plot(),
                        why: format!("panel {:?} has y range [{lo}, {hi}]", p.y_label),
                    });
                }
            }
        }
        if let Some(e) = self.events.iter().find(|e| !e.x.is_finite()) {
            return Err(PlotError::Invalid {
                plot: plot(),
                why: format!("event {:?} is at x = {}", e.label, e.x),
            });
        }
        Ok(())
    }

    /// Draws the figure.
    pub fn render(&self) -> Result<Rendered, PlotError> {
        self.check()?;
        let (x_lo, x_hi) = self.x_range();
        let y_ranges: Vec<(f64, f64)> = self.panels.iter().map(panel_y_range).collect();

        let (w, h) = (self.width as f64, self.height as f64);
        let top =
            12.0 + if self.title.is_empty() {
                0.0
            } else {
                TITLE + 14.0
            } + if self.events.is_empty() {
                0.0
            } else {
                EVENT + 8.0
            };
        let bottom = TICK_LEN + 6.0 + TICK + 12.0 + LABEL + 14.0;
        let n = self.panels.len() as f64;
        let panel_h = (h - top - bottom - PANEL_GAP * (n - 1.0)) / n;
        // The y tick labels of every panel decide one left margin, so the frames line up.
        let mut y_ticks = Vec::new();
        let mut widest: f64 = 0.0;
        for &(lo, hi) in &y_ranges {
            let t = ticks(lo, hi, ((panel_h / 55.0).round() as usize).clamp(2, 8));
            for v in &t.values {
                widest = widest.max(Canvas::text_size(&t.label(*v, 1.0), TICK)?.0);
            }
            y_ticks.push(t);
        }
        let left = 10.0 + LABEL + 12.0 + widest + 8.0;
        let right = 24.0;
        let area_w = w - left - right;
        let step = nice_step(
            x_hi - x_lo,
            ((area_w / 110.0).round() as usize).clamp(2, 12),
        );
        let (x_lo, x_hi) = snap_to_ticks(x_lo, x_hi, step);
        let x_ticks = ticks_with_step(x_lo, x_hi, step);

        let mut canvas = Canvas::new(self.width, self.height)?;
        let mut axes = Vec::new();
        for (i, panel) in self.panels.iter().enumerate() {
            let area = PixelRect {
                left,
                top: top + i as f64 * (panel_h + PANEL_GAP),
                width: area_w,
                height: panel_h,
            };
            let map = AxisMap {
                area,
                x: (x_lo, x_hi),
                y: y_ranges[i],
            };
            let last = i + 1 == self.panels.len();
            self.draw_panel(&mut canvas, panel, &map, &x_ticks, &y_ticks[i], last)?;
            if i == 0 {
                self.draw_event_labels(&mut canvas, &map)?;
            }
            axes.push(map);
        }
        if !self.title.is_empty() {
            canvas.text(
                &self.title,
                (w / 2.0, 12.0),
                Anchor::TopCenter,
                TITLE,
                Color::BLACK,
            )?;
        }
        let x_label_y = h - 12.0;
        canvas.text(
            &self.x_label,
            (left + area_w / 2.0, x_label_y),
            Anchor::BottomCenter,
            LABEL,
            Color::BLACK,
        )?;
        Ok(Rendered {
            image: canvas.finish()?,
            axes,
        })
    }

    /// The x range shared by the panels: tight around the data and the events (time series
    /// read best without an empty margin before the start).
    fn x_range(&self) -> (f64, f64) {
        let xs = self
            .panels
            .iter()
            .flat_map(|p| &p.series)
            .flat_map(|s| s.x.iter().copied())
            .chain(self.events.iter().map(|e| e.x));
        let (lo, hi) = min_max(xs);
        if hi > lo {
            (lo, hi)
        } else {
            padded_range(lo, hi, 0.0)
        }
    }

    fn draw_panel(
        &self,
        canvas: &mut Canvas,
        panel: &Panel,
        map: &AxisMap,
        x_ticks: &Ticks,
        y_ticks: &Ticks,
        bottom_panel: bool,
    ) -> Result<(), PlotError> {
        let a = map.area;
        for &v in &y_ticks.values {
            let y = map.to_px(map.x.0, v).1;
            canvas.line((a.left, y), (a.right(), y), Color::GRID, 1.0)?;
        }
        for &v in &x_ticks.values {
            let x = map.to_px(v, map.y.0).0;
            canvas.line((x, a.top), (x, a.bottom()), Color::GRID, 1.0)?;
        }
        for e in &self.events {
            let x = map.to_px(e.x, map.y.0).0;
            canvas.polyline(
                &[(x, a.top), (x, a.bottom())],
                false,
                Color::MUTED,
                1.0,
                LineStyle::Dashed,
                None,
            )?;
        }
        let mut drawn = Vec::new();
        let mut entries = Vec::new();
        for (k, s) in panel.series.iter().enumerate() {
            let color = s.color.unwrap_or(PALETTE[k % PALETTE.len()]);
            let points = decimate(s.x.iter().zip(&s.y).map(|(&x, &y)| map.to_px(x, y)));
            canvas.polyline(&points, false, color, s.width, s.style, Some(a))?;
            drawn.extend(points);
            if !s.label.is_empty() {
                entries.push(LegendEntry {
                    label: s.label.clone(),
                    color,
                    width: s.width,
                    style: s.style,
                });
            }
        }
        canvas.rect(a, Color::FRAME, 1.0)?;
        for &v in &y_ticks.values {
            let y = map.to_px(map.x.0, v).1;
            canvas.line((a.left, y), (a.left + TICK_LEN, y), Color::FRAME, 1.0)?;
            canvas.line((a.right() - TICK_LEN, y), (a.right(), y), Color::FRAME, 1.0)?;
            canvas.text(
                &y_ticks.label(v, 1.0),
                (a.left - 7.0, y),
                Anchor::MiddleRight,
                TICK,
                Color::BLACK,
            )?;
        }
        for &v in &x_ticks.values {
            let x = map.to_px(v, map.y.0).0;
            canvas.line(
                (x, a.bottom() - TICK_LEN),
                (x, a.bottom()),
                Color::FRAME,
                1.0,
            )?;
            canvas.line((x, a.top), (x, a.top + TICK_LEN), Color::FRAME, 1.0)?;
            if bottom_panel {
                canvas.text(
                    &x_ticks.label(v, 1.0),
                    (x, a.bottom() + 7.0),
                    Anchor::TopCenter,
                    TICK,
                    Color::BLACK,
                )?;
            }
        }
        canvas.vertical_text(
            &panel.y_label,
            (10.0 + LABEL / 2.0 + 2.0, a.top + a.height / 2.0),
            LABEL,
            Color::BLACK,
        )?;
        draw_legend(canvas, a, &entries, &drawn)
    }

    /// Event labels above the top panel, leaving out one that would overlap its left
    /// neighbour (the dashed lines still show every event).
    fn draw_event_labels(&self, canvas: &mut Canvas, map: &AxisMap) -> Result<(), PlotError> {
        let mut free_from = f64::NEG_INFINITY;
        for e in &self.events {
            let x = map.to_px(e.x, map.y.0).0;
            let (tw, _) = Canvas::text_size(&e.label, EVENT)?;
            if x - tw / 2.0 < free_from + 3.0 {
                continue;
            }
            canvas.text(
                &e.label,
                (x, map.area.top - 4.0),
                Anchor::BottomCenter,
                EVENT,
                Color::MUTED,
            )?;
            free_from = x + tw / 2.0;
        }
        Ok(())
    }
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

/// Width of a decimation bucket, output pixels: the canvas pixel of the 2× supersampling.
const BUCKET_PX: f64 = 0.5;

/// The points of a polyline (output pixels, in drawing order) reduced to at most four per
/// `BUCKET_PX`-wide column run: the first, lowest, highest and last, in their order. Drawn,
/// they cover the same pixels as the full line (M4 aggregation, Jugel et al., VLDB 2014), so
/// a ten-minute 100 Hz recording draws as fast as a short one and keeps every spike.
fn decimate(points: impl Iterator<Item = (f64, f64)>) -> Vec<(f64, f64)> {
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
        let column = (p.0 / BUCKET_PX).floor() as i64;
        match &mut run {
            Some((c, picks)) if *c == column => {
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
                run = Some((column, [(i, p); 4]));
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
        let (lo, hi) = min_max(p.series.iter().flat_map(|s| s.y.iter().copied()));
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
    use super::super::tests::has_color_near;
    use super::*;
    use opencv::prelude::*;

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
        assert_eq!((r.image.cols(), r.image.rows()), (900, 500));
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
    fn decimation_keeps_extremes_order_and_ends() {
        // 100 000 points over 500 px with a one-sample spike: at most 4 per half pixel.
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
        let d = decimate(pts.iter().copied());
        assert!(d.len() <= 4 * 1000, "{} points", d.len());
        assert_eq!(d.first(), pts.first());
        assert_eq!(d.last(), pts.last());
        assert!(d.contains(&pts[61_234]), "the spike was dropped");
        assert!(d.windows(2).all(|w| w[0].0 <= w[1].0), "order changed");
        // Per column, the extremes of the full data are kept.
        let column = |x: f64| (x / BUCKET_PX).floor() as i64;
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
        assert_eq!(decimate(few.iter().copied()), few);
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
        assert_eq!((r.image.cols(), r.image.rows()), (1200, 800));
        let (a, b) = (r.axes[0], r.axes[1]);
        assert_eq!(a.x, b.x);
        assert_eq!(a.area.left, b.area.left);
        assert_eq!(a.area.width, b.area.width);
        assert!(b.area.top > a.area.bottom());
        // The event marker is drawn (dashed, so look along its length) in both panels.
        for map in [a, b] {
            let x = map.to_px(2.5, 0.0).0;
            let hits = (0..40)
                .filter(|k| {
                    let y = map.area.top + 10.0 + *k as f64 * (map.area.height - 20.0) / 40.0;
                    has_color_near(&r.image, (x, y), 0, Color::MUTED, 50)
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
    }

    #[test]
    fn a_single_point_and_a_flat_series_still_render() {
        let fig = LinePlot::new("flat", "t")
            .panel(Panel::new("y").series(Series::new("one", &[1.0], &[0.0])))
            .panel(Panel::new("y").series(Series::new("flat", &[0.0, 2.0], &[5.0, 5.0])));
        let r = fig.render().expect("render");
        assert!(r.axes[1].y.0 < 5.0 && r.axes[1].y.1 > 5.0);
        assert!(r.axes[0].x.0 < 1.0 && r.axes[0].x.1 > 1.0 || r.axes[0].x == (0.0, 2.0));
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
        let back = opencv::imgcodecs::imread(
            path.to_string_lossy().as_ref(),
            opencv::imgcodecs::IMREAD_COLOR,
        )
        .expect("imread");
        assert_eq!((back.cols(), back.rows()), (1200, 800));
    }
}
