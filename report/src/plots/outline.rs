//! The dough outline after each stroke over the target circle, in a top view with equal
//! aspect and millimetre ticks: outlines go from light (early) to dark (late), so the figure
//! reads as the shape converging on the target.

use super::canvas::{Anchor, Canvas, PixelRect};
use super::legend::{draw_legend, LegendEntry};
use super::ticks::{nice_step, ticks_with_step, Ticks};
use super::{check_series, padded_range, AxisMap, Color, LineStyle, PlotError, Rendered};

const TITLE: f64 = 15.0;
const LABEL: f64 = 12.0;
const TICK: f64 = 10.5;
const TICK_LEN: f64 = 5.0;
/// Shading of the outlines, first to last (ColorBrewer "Blues" ends).
const EARLY: Color = Color::rgb(189, 215, 238);
const LATE: Color = Color::rgb(8, 48, 107);
const TARGET: Color = Color::rgb(214, 39, 40);

/// A closed outline in the world frame's x–y plane (top view), metres.
#[derive(Clone, Debug, PartialEq)]
pub struct Outline {
    pub points: Vec<[f64; 2]>,
    /// Shown in the legend when given (e.g. "initial", "after stroke 8").
    pub label: Option<String>,
}

impl Outline {
    pub fn new(points: Vec<[f64; 2]>) -> Self {
        Outline {
            points,
            label: None,
        }
    }
    pub fn label(mut self, label: impl Into<String>) -> Self {
        self.label = Some(label.into());
        self
    }
}

/// The circle the dough should become: centre (world x, y) and radius, metres.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TargetCircle {
    pub center: [f64; 2],
    pub radius: f64,
}

/// A top view of outlines (in order: the first is drawn lightest) over a dashed target.
#[derive(Clone, Debug, PartialEq)]
pub struct OutlinePlot {
    pub title: String,
    pub width: u32,
    pub height: u32,
    pub outlines: Vec<Outline>,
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
    pub fn size(mut self, width: u32, height: u32) -> Self {
        self.width = width;
        self.height = height;
        self
    }
    pub fn outline(mut self, outline: Outline) -> Self {
        self.outlines.push(outline);
        self
    }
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
        let (w, h) = (self.width as f64, self.height as f64);
        let top = 12.0
            + if self.title.is_empty() {
                0.0
            } else {
                TITLE + 16.0
            };
        let bottom = TICK_LEN + 6.0 + TICK + 12.0 + LABEL + 14.0;
        let (left_guess, right) = (10.0 + LABEL + 12.0 + 40.0, 24.0);
        let (x_lo, x_hi, y_lo, y_hi) = self.bounds();
        // Equal aspect: one scale (m per pixel) for both axes, the larger of the two fits.
        let fit = |left: f64| {
            let (aw, ah) = (w - left - right, h - top - bottom);
            let m_per_px = ((x_hi - x_lo) / aw).max((y_hi - y_lo) / ah);
            let (cx, cy) = ((x_lo + x_hi) / 2.0, (y_lo + y_hi) / 2.0);
            AxisMap {
                area: PixelRect {
                    left,
                    top,
                    width: aw,
                    height: ah,
                },
                x: (cx - aw * m_per_px / 2.0, cx + aw * m_per_px / 2.0),
                y: (cy - ah * m_per_px / 2.0, cy + ah * m_per_px / 2.0),
            }
        };
        let guess = fit(left_guess);
        let span = (guess.x.1 - guess.x.0).max(guess.y.1 - guess.y.0);
        let step = nice_step(span * 1000.0, 6) / 1000.0;
        let y_ticks = ticks_with_step(guess.y.0, guess.y.1, step);
        let mut widest: f64 = 0.0;
        for v in &y_ticks.values {
            widest = widest.max(Canvas::text_size(&y_ticks.label(*v, 1000.0), TICK)?.0);
        }
        let map = fit(10.0 + LABEL + 12.0 + widest + 8.0);
        let x_ticks = ticks_with_step(map.x.0, map.x.1, step);
        let y_ticks = ticks_with_step(map.y.0, map.y.1, step);

        let mut canvas = Canvas::new(self.width, self.height)?;
        self.draw(&mut canvas, &map, &x_ticks, &y_ticks)?;
        if !self.title.is_empty() {
            canvas.text(
                &self.title,
                (w / 2.0, 12.0),
                Anchor::TopCenter,
                TITLE,
                Color::BLACK,
            )?;
        }
        let a = map.area;
        canvas.text(
            "x (mm)",
            (a.left + a.width / 2.0, h - 12.0),
            Anchor::BottomCenter,
            LABEL,
            Color::BLACK,
        )?;
        canvas.vertical_text(
            "y (mm)",
            (10.0 + LABEL / 2.0 + 2.0, a.top + a.height / 2.0),
            LABEL,
            Color::BLACK,
        )?;
        Ok(Rendered {
            image: canvas.finish()?,
            axes: vec![map],
        })
    }

    /// Data bounds (metres) of the outlines and the target, with a 15 % margin: enough for
    /// the legend to sit in a corner clear of a round outline.
    fn bounds(&self) -> (f64, f64, f64, f64) {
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
        let (x_lo, x_hi) = padded_range(x_lo, x_hi, 0.15);
        let (y_lo, y_hi) = padded_range(y_lo, y_hi, 0.15);
        (x_lo, x_hi, y_lo, y_hi)
    }

    fn draw(
        &self,
        canvas: &mut Canvas,
        map: &AxisMap,
        x_ticks: &Ticks,
        y_ticks: &Ticks,
    ) -> Result<(), PlotError> {
        let a = map.area;
        for &v in &x_ticks.values {
            let x = map.to_px(v, map.y.0).0;
            canvas.line((x, a.top), (x, a.bottom()), Color::GRID, 1.0)?;
        }
        for &v in &y_ticks.values {
            let y = map.to_px(map.x.0, v).1;
            canvas.line((a.left, y), (a.right(), y), Color::GRID, 1.0)?;
        }
        let n = self.outlines.len();
        let mut drawn = Vec::new();
        let mut entries = Vec::new();
        for (i, o) in self.outlines.iter().enumerate() {
            let points: Vec<(f64, f64)> = o.points.iter().map(|p| map.to_px(p[0], p[1])).collect();
            let (color, width) = (outline_color(i, n), if i + 1 == n { 2.5 } else { 1.3 });
            canvas.polyline(&points, true, color, width, LineStyle::Solid, Some(a))?;
            drawn.extend(points);
            if let Some(label) = &o.label {
                entries.push(LegendEntry {
                    label: label.clone(),
                    color,
                    width,
                    style: LineStyle::Solid,
                });
            }
        }
        if let Some(t) = self.target {
            let points = circle_points(map, t, 360);
            canvas.polyline(&points, true, TARGET, 1.6, LineStyle::Dashed, Some(a))?;
            drawn.extend(&points);
            entries.push(LegendEntry {
                label: format!(
                    "target, d = {} mm",
                    crate::format::fixed(t.radius * 2000.0, 0)
                ),
                color: TARGET,
                width: 1.6,
                style: LineStyle::Dashed,
            });
            let (cx, cy) = map.to_px(t.center[0], t.center[1]);
            canvas.line((cx - 6.0, cy), (cx + 6.0, cy), TARGET, 1.2)?;
            canvas.line((cx, cy - 6.0), (cx, cy + 6.0), TARGET, 1.2)?;
        }
        canvas.rect(a, Color::FRAME, 1.0)?;
        for &v in &x_ticks.values {
            let x = map.to_px(v, map.y.0).0;
            canvas.line(
                (x, a.bottom() - TICK_LEN),
                (x, a.bottom()),
                Color::FRAME,
                1.0,
            )?;
            canvas.line((x, a.top), (x, a.top + TICK_LEN), Color::FRAME, 1.0)?;
            canvas.text(
                &x_ticks.label(v, 1000.0),
                (x, a.bottom() + 7.0),
                Anchor::TopCenter,
                TICK,
                Color::BLACK,
            )?;
        }
        for &v in &y_ticks.values {
            let y = map.to_px(map.x.0, v).1;
            canvas.line((a.left, y), (a.left + TICK_LEN, y), Color::FRAME, 1.0)?;
            canvas.line((a.right() - TICK_LEN, y), (a.right(), y), Color::FRAME, 1.0)?;
            canvas.text(
                &y_ticks.label(v, 1000.0),
                (a.left - 7.0, y),
                Anchor::MiddleRight,
                TICK,
                Color::BLACK,
            )?;
        }
        draw_legend(canvas, a, &entries, &drawn)
    }
}

/// Colour of outline `i` of `n`: light for the first, dark for the last.
fn outline_color(i: usize, n: usize) -> Color {
    if n <= 1 {
        return LATE;
    }
    EARLY.mix(LATE, i as f64 / (n - 1) as f64)
}

fn circle_points(map: &AxisMap, t: TargetCircle, n: usize) -> Vec<(f64, f64)> {
    (0..n)
        .map(|k| {
            let a = std::f64::consts::TAU * k as f64 / n as f64;
            map.to_px(
                t.center[0] + t.radius * a.cos(),
                t.center[1] + t.radius * a.sin(),
            )
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::super::tests::has_color_near;
    use super::*;
    use opencv::prelude::*;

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
        assert_eq!((r.image.cols(), r.image.rows()), (800, 800));
        let map = r.axes[0];
        let (sx, sy) = map.pixels_per_unit();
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
        let back = opencv::imgcodecs::imread(
            path.to_string_lossy().as_ref(),
            opencv::imgcodecs::IMREAD_COLOR,
        )
        .expect("imread");
        assert_eq!((back.cols(), back.rows()), (800, 800));
    }
}
