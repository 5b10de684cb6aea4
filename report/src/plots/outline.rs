//! The dough outline after each stroke over the target circle, in a top view with equal
//! aspect and millimetre ticks: outlines go from light (early) to dark (late), so the figure
//! reads as the shape converging on the target.

use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use super::chart::{
    axis_map, draw_frame, draw_legend, font, key_points, legend_line, segments, stroke,
    tick_decimals, title_font, Bitmap, Chart, Covered, DrawResult, Mesh, EDGE, LABEL, SF, TICK,
    TICK_LEN, TITLE,
};
use super::{check_series, padded_range, AxisMap, Color, PlotError, Rendered};
use crate::format::fixed;

/// Shading of the outlines, first to last (ColorBrewer "Blues" ends).
const EARLY: Color = Color::rgb(189, 215, 238);
const LATE: Color = Color::rgb(8, 48, 107);
const TARGET: Color = Color::rgb(214, 39, 40);

/// A closed outline in the world frame's x–y plane (top view), metres.
#[derive(Clone, Debug, PartialEq)]
pub struct Outline {
    /// Vertices in order, world x and y, metres; the last joins the first.
    pub points: Vec<[f64; 2]>,
    /// Shown in the legend when given (e.g. "initial", "after stroke 8").
    pub label: Option<String>,
}

impl Outline {
    /// An unlabelled outline through `points` (world x, y, metres).
    pub fn new(points: Vec<[f64; 2]>) -> Self {
        Outline {
            points,
            label: None,
        }
    }
    /// The outline with `label` in the legend.
    #[must_use]
    pub fn label(mut self, label: impl Into<String>) -> Self {
        self.label = Some(label.into());
        self
    }
}

/// The circle the dough should become: centre (world x, y) and radius, metres.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TargetCircle {
    /// Centre, world x and y, metres.
    pub center: [f64; 2],
    /// Radius, metres.
    pub radius: f64,
}

/// A top view of outlines (in order: the first is drawn lightest) over a dashed target.
#[derive(Clone, Debug, PartialEq)]
pub struct OutlinePlot {
    /// Title above the figure; empty: none.
    pub title: String,
    /// Width, output pixels.
    pub width: u32,
    /// Height, output pixels.
    pub height: u32,
    /// Outlines, earliest first.
    pub outlines: Vec<Outline>,
    /// The target drawn dashed under the outlines, with its centre marked.
    pub target: Option<TargetCircle>,
}

impl OutlinePlot {
    /// An 800 × 800 px figure (4 × 4 in at 200 dpi).
    pub fn new(title: impl Into<String>) -> Self {
        OutlinePlot {
            title: title.into(),
            width: 800,
            height: 800,
            outlines: Vec::new(),
            target: None,
        }
    }
    /// The figure `width × height` output pixels large.
    #[must_use]
    pub fn size(mut self, width: u32, height: u32) -> Self {
        self.width = width;
        self.height = height;
        self
    }
    /// The figure with `outline` drawn after (darker than) the others.
    #[must_use]
    pub fn outline(mut self, outline: Outline) -> Self {
        self.outlines.push(outline);
        self
    }
    /// The figure with `target` drawn.
    #[must_use]
    pub fn target(mut self, target: TargetCircle) -> Self {
        self.target = Some(target);
        self
    }

    fn check(&self) -> Result<(), PlotError> {
        let plot = || self.title.clone();
        if self.width < 240 || self.height < 240 {
            return Err(PlotError::TooSmall {
                plot: plot(),
                width: self.width,
                height: self.height,
                min_w: 240,
                min_h: 240,
            });
        }
        if self.outlines.is_empty() && self.target.is_none() {
            return Err(PlotError::Nothing {
                plot: plot(),
                why: "no outline and no target".to_string(),
            });
        }
        for (i, o) in self.outlines.iter().enumerate() {
            let name = o
                .label
                .clone()
                .unwrap_or_else(|| format!("outline {}", i + 1));
            let xs: Vec<f64> = o.points.iter().map(|p| p[0]).collect();
            let ys: Vec<f64> = o.points.iter().map(|p| p[1]).collect();
            check_series(&self.title, &name, &xs, &ys)?;
            if o.points.len() < 3 {
                return Err(PlotError::Invalid {
                    plot: plot(),
                    why: format!(
                        "{name} has {} points; a closed outline needs 3",
                        o.points.len()
                    ),
                });
            }
        }
        if let Some(t) = self.target {
            let ok =
                t.center.iter().all(|c| c.is_finite()) && t.radius.is_finite() && t.radius > 0.0;
            if !ok {
                return Err(PlotError::Invalid {
                    plot: plot(),
                    why: format!("target circle at {:?} with radius {} m", t.center, t.radius),
                });
            }
        }
        Ok(())
    }

    /// Draws the figure.
    pub fn render(&self) -> Result<Rendered, PlotError> {
        self.check()?;
        let (image, map) =
            Bitmap::new(self.width, self.height).render(&self.title, |root| self.draw(root))?;
        Ok(Rendered {
            image,
            axes: vec![map],
        })
    }

    /// Data bounds (metres) of the outlines and the target, with a 15 % margin: enough for
    /// the legend to sit in a corner clear of a round outline.
    fn bounds(&self) -> ((f64, f64), (f64, f64)) {
        let mut pts: Vec<[f64; 2]> = self
            .outlines
            .iter()
            .flat_map(|o| o.points.iter().copied())
            .collect();
        if let Some(t) = self.target {
            let [cx, cy] = t.center;
            pts.push([cx - t.radius, cy - t.radius]);
            pts.push([cx + t.radius, cy + t.radius]);
        }
        let (mut x_lo, mut x_hi, mut y_lo, mut y_hi) = (
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::INFINITY,
            f64::NEG_INFINITY,
        );
        for [x, y] in pts {
            x_lo = x_lo.min(x);
            x_hi = x_hi.max(x);
            y_lo = y_lo.min(y);
            y_hi = y_hi.max(y);
        }
        (
            padded_range(x_lo, x_hi, 0.15),
            padded_range(y_lo, y_hi, 0.15),
        )
    }

    fn draw(
        &self,
        root: &DrawingArea<BitMapBackend<'_, plotters::backend::RGBPixel>, plotters::coord::Shift>,
    ) -> DrawResult<AxisMap> {
        root.fill(&WHITE)?;
        let top = if self.title.is_empty() {
            10.0
        } else {
            let style = title_font().pos(Pos::new(HPos::Center, VPos::Top));
            root.draw_text(
                &self.title,
                &style,
                ((self.width as f64 * SF / 2.0) as i32, (14.0 * SF) as i32),
            )?;
            TITLE * 1.25 + 24.0
        };
        let ((x_lo, x_hi), (y_lo, y_hi)) = self.bounds();
        // Labels in millimetres: one hint for both axes (a label per ~90 px), so that equal
        // spans get equal steps and the grid is square.
        let labels = ((self.width.min(self.height) as f64 - 160.0) / 90.0)
            .round()
            .clamp(3.0, 10.0) as usize;
        let tick_font = font(TICK, Color::BLACK);
        let mut widest = 0u32;
        let decimals = tick_decimals(y_lo, y_hi, labels, 1000.0);
        for v in key_points(y_lo, y_hi, labels) {
            widest = widest.max(
                root.estimate_text_size(&fixed(v * 1000.0, decimals), &tick_font)?
                    .0,
            );
        }
        let y_area = widest as f64 + (3.0 * TICK_LEN + 1.3 * LABEL + 10.0) * SF;
        let x_area = (3.0 * TICK_LEN + TICK + 8.0 + LABEL * 1.25) * SF;
        let body = root.margin(
            (top * SF) as i32,
            (10.0 * SF) as i32,
            (8.0 * SF) as i32,
            (EDGE * SF) as i32,
        );
        let builder = |x: (f64, f64), y: (f64, f64)| {
            ChartBuilder::on(&body)
                .x_label_area_size(x_area as i32)
                .y_label_area_size(y_area as i32)
                .build_cartesian_2d(x.0..x.1, y.0..y.1)
        };
        // Equal aspect: the plot area's pixels (known once a chart is laid out) get one scale
        // in metres per pixel for both axes, the larger of the two that fit the data.
        let probe = axis_map(&builder((x_lo, x_hi), (y_lo, y_hi))?);
        let (aw, ah) = (probe.area.width, probe.area.height);
        let m_per_px = ((x_hi - x_lo) / aw).max((y_hi - y_lo) / ah);
        let (cx, cy) = ((x_lo + x_hi) / 2.0, (y_lo + y_hi) / 2.0);
        let x = (cx - aw * m_per_px / 2.0, cx + aw * m_per_px / 2.0);
        let y = (cy - ah * m_per_px / 2.0, cy + ah * m_per_px / 2.0);
        let mut chart = builder(x, y)?;
        let x_dec = tick_decimals(x.0, x.1, labels, 1000.0);
        let y_dec = tick_decimals(y.0, y.1, labels, 1000.0);
        let x_format = |v: &f64| fixed(v * 1000.0, x_dec);
        let y_format = |v: &f64| fixed(v * 1000.0, y_dec);
        Mesh {
            x_labels: labels,
            y_labels: labels,
            x_format: &x_format,
            y_format: &y_format,
            x_desc: Some("x (mm)"),
            y_desc: "y (mm)",
        }
        .draw(&mut chart)?;
        let map = axis_map(&chart);

        let base = chart.plotting_area().get_base_pixel();
        let mut covered = Covered::default();
        let mut labels = Vec::new();
        if let Some(t) = self.target {
            let points: Vec<(f64, f64)> = (0..=360)
                .map(|k| {
                    let a = std::f64::consts::TAU * k as f64 / 360.0;
                    (
                        t.center[0] + t.radius * a.cos(),
                        t.center[1] + t.radius * a.sin(),
                    )
                })
                .collect();
            covered.path(&in_plot_area(&chart, base, &points));
            let style = stroke(TARGET, 1.6);
            let dash = (7.0 * 1.6 * SF, 4.0 * 1.6 * SF);
            let label = format!("target, d = {} mm", fixed(t.radius * 2000.0, 0));
            let anno = chart.draw_series(DashedLineSeries::new(points, dash.0, dash.1, style))?;
            legend_line(anno, &label, style, Some(dash));
            labels.push(label);
            let arm = (6.0 * SF) as i32;
            let cross = stroke(TARGET, 1.2);
            chart.draw_series(std::iter::once(
                EmptyElement::at((t.center[0], t.center[1]))
                    + PathElement::new(vec![(-arm, 0), (arm, 0)], cross)
                    + PathElement::new(vec![(0, -arm), (0, arm)], cross),
            ))?;
        }
        let n = self.outlines.len();
        for (i, o) in self.outlines.iter().enumerate() {
            let mut points: Vec<(f64, f64)> = o.points.iter().map(|p| (p[0], p[1])).collect();
            points.extend(points.first().copied());
            covered.path(&in_plot_area(&chart, base, &points));
            let style = stroke(outline_color(i, n), if i + 1 == n { 2.5 } else { 1.3 });
            let anno = chart.draw_series(segments(&points, style))?;
            if let Some(label) = &o.label {
                legend_line(anno, label, style, None);
                labels.push(label.clone());
            }
        }
        draw_frame(&chart)?;
        // The legend lists in drawing order: the target, then the outlines.
        let labels: Vec<&str> = labels.iter().map(String::as_str).collect();
        draw_legend(&mut chart, &labels, &covered)?;
        Ok(map)
    }
}

/// Colour of outline `i` of `n`: light for the first, dark for the last.
/// `points` (mm) as pixels of the chart's plot area, relative to its top left `base`: where the
/// legend placement looks for covered space.
fn in_plot_area(chart: &Chart<'_, '_>, base: (i32, i32), points: &[(f64, f64)]) -> Vec<(i32, i32)> {
    points
        .iter()
        .map(|p| {
            let c = chart.backend_coord(p);
            (c.0 - base.0, c.1 - base.1)
        })
        .collect()
}

fn outline_color(i: usize, n: usize) -> Color {
    if n <= 1 {
        return LATE;
    }
    EARLY.mix(LATE, i as f64 / (n - 1) as f64)
}

#[cfg(test)]
mod tests {
    use super::super::tests::{has_color_near, png_size};
    use super::*;

    fn ellipse(cx: f64, cy: f64, a: f64, b: f64) -> Vec<[f64; 2]> {
        (0..120)
            .map(|k| {
                let t = std::f64::consts::TAU * k as f64 / 120.0;
                [cx + a * t.cos(), cy + b * t.sin()]
            })
            .collect()
    }

    fn rolled() -> OutlinePlot {
        let target = TargetCircle {
            center: [0.45, 0.02],
            radius: 0.12,
        };
        let mut plot = OutlinePlot::new("Dough outline per stroke").target(target);
        for k in 0..6 {
            let f = k as f64 / 5.0;
            let o = Outline::new(ellipse(0.45, 0.02, 0.07 + 0.048 * f, 0.06 + 0.062 * f));
            plot = plot.outline(match k {
                0 => o.label("initial"),
                5 => o.label("after stroke 5"),
                _ => o,
            });
        }
        plot
    }

    #[test]
    fn axes_have_equal_aspect_and_outlines_land_on_their_pixels() {
        let r = rolled().render().expect("render");
        assert_eq!((r.image.width, r.image.height), (800, 800));
        let map = r.axes[0];
        let (sx, sy) = (
            map.area.width / (map.x.1 - map.x.0),
            map.area.height / (map.y.1 - map.y.0),
        );
        assert!((sx - sy).abs() < 1e-9 * sx, "{sx} vs {sy} px/m");
        // The last outline (darkest) at its widest point along x, and along y.
        for p in [[0.45 + 0.118, 0.02], [0.45, 0.02 + 0.122]] {
            let px = map.to_px(p[0], p[1]);
            assert!(
                has_color_near(&r.image, px, 1, LATE, 40),
                "last outline missing at {p:?}"
            );
        }
        // The first outline is light.
        let px = map.to_px(0.45 - 0.07, 0.02);
        assert!(has_color_near(&r.image, px, 1, EARLY, 40));
        // The dashed target is a circle of its radius: red along it (in the dashes), none
        // a few millimetres inside or outside it.
        let around = |radius: f64| {
            (0..120)
                .filter(|k| {
                    let a = std::f64::consts::TAU * *k as f64 / 120.0;
                    let p = (0.45 + radius * a.cos(), 0.02 + radius * a.sin());
                    has_color_near(&r.image, map.to_px(p.0, p.1), 1, TARGET, 60)
                })
                .count()
        };
        let (on, inside, outside) = (around(0.12), around(0.112), around(0.128));
        assert!(
            on > 50 && inside < 5 && outside < 5,
            "{on} {inside} {outside}"
        );
        // The target circle everything fits in is in view.
        assert!(map.x.0 < 0.33 && map.x.1 > 0.57 && map.y.0 < -0.10 && map.y.1 > 0.14);
    }

    #[test]
    fn bad_outlines_are_clear_errors() {
        let two = OutlinePlot::new("o").outline(Outline::new(vec![[0.0, 0.0], [1.0, 0.0]]));
        assert!(matches!(two.render(), Err(PlotError::Invalid { .. })));
        let nan = OutlinePlot::new("o").outline(Outline::new(vec![
            [0.0, 0.0],
            [f64::NAN, 0.0],
            [0.0, 1.0],
        ]));
        assert!(matches!(
            nan.render(),
            Err(PlotError::NonFinite { index: 1, .. })
        ));
        assert!(matches!(
            OutlinePlot::new("o").render(),
            Err(PlotError::Nothing { .. })
        ));
        let r0 = OutlinePlot::new("o").target(TargetCircle {
            center: [0.0, 0.0],
            radius: 0.0,
        });
        assert!(matches!(r0.render(), Err(PlotError::Invalid { .. })));
    }

    #[test]
    fn saved_outline_png_reads_back() {
        let test_dir = crate::test_dir("outline_png");
        let path = test_dir.join("outline.png");
        rolled()
            .render()
            .expect("render")
            .save(&path)
            .expect("save");
        assert_eq!(png_size(&path), (800, 800));
    }
}
