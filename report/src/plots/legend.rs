//! The legend box shared by every figure: a line sample and a label per entry, placed in the
//! corner of the plot area where it hides the fewest data points.

use super::canvas::{Anchor, Canvas, PixelRect};
use super::{Color, LineStyle, PlotError};

const TEXT: f64 = 10.5;
const PAD: f64 = 7.0;
const SAMPLE: f64 = 22.0;
const INSET: f64 = 10.0;

/// One legend line: how the curve is drawn and what it is.
pub(crate) struct LegendEntry {
    pub label: String,
    pub color: Color,
    pub width: f64,
    pub style: LineStyle,
}

/// Draws `entries` inside `area`, in the corner (top-right, top-left, bottom-right,
/// bottom-left, first best wins) that covers the fewest of `data` (output pixels).
pub(crate) fn draw_legend(
    canvas: &mut Canvas,
    area: PixelRect,
    entries: &[LegendEntry],
    data: &[(f64, f64)],
) -> Result<(), PlotError> {
    if entries.is_empty() {
        return Ok(());
    }
    let mut text_w: f64 = 0.0;
    for e in entries {
        text_w = text_w.max(Canvas::text_size(&e.label, TEXT)?.0);
    }
    let row = TEXT * 1.9;
    let (w, h) = (
        PAD * 2.0 + SAMPLE + 6.0 + text_w,
        PAD * 2.0 + row * (entries.len() - 1) as f64 + TEXT * 1.3,
    );
    let (left, right) = (area.left + INSET, area.right() - INSET - w);
    let (top, bottom) = (area.top + INSET, area.bottom() - INSET - h);
    let corners = [(right, top), (left, top), (right, bottom), (left, bottom)];
    let covered = |&(x0, y0): &(f64, f64)| {
        data.iter()
            .filter(|(x, y)| *x >= x0 && *x <= x0 + w && *y >= y0 && *y <= y0 + h)
            .count()
    };
    let mut best = corners[0];
    let mut best_count = covered(&best);
    for c in &corners[1..] {
        let n = covered(c);
        if n < best_count {
            best = *c;
            best_count = n;
        }
    }
    let boxed = PixelRect {
        left: best.0,
        top: best.1,
        width: w,
        height: h,
    };
    canvas.rect(boxed, Color::WHITE, 0.0)?;
    canvas.rect(boxed, Color::rgb(200, 200, 200), 1.0)?;
    for (k, e) in entries.iter().enumerate() {
        let y = boxed.top + PAD + TEXT * 0.65 + k as f64 * row;
        let x0 = boxed.left + PAD;
        canvas.polyline(
            &[(x0, y), (x0 + SAMPLE, y)],
            false,
            e.color,
            e.width,
            e.style,
            None,
        )?;
        canvas.text(
            &e.label,
            (x0 + SAMPLE + 6.0, y),
            Anchor::MiddleLeft,
            TEXT,
            Color::BLACK,
        )?;
    }
    Ok(())
}
