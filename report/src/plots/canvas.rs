//! A drawing surface for figures: OpenCV primitives in output-pixel coordinates (sub-pixel,
//! anti-aliased) on a canvas supersampled 2×, shrunk with area averaging at the end, so thin
//! lines and Hershey text come out smooth enough for print.

use opencv::core::{self, Mat, Point, Rect, Scalar, Size, Vector};
use opencv::imgproc;
use opencv::prelude::*;

use super::{Color, LineStyle, PlotError};

/// Supersampling factor of the canvas.
const SCALE: i32 = 2;
/// Fractional bits of OpenCV's fixed-point coordinates (`shift`).
const SHIFT: i32 = 4;
const FONT: i32 = imgproc::FONT_HERSHEY_SIMPLEX;

/// Where a text's reference point sits on the text box.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum Anchor {
    /// Reference point at the middle of the text's top edge.
    TopCenter,
    /// Reference point at the middle of the right edge.
    MiddleRight,
    /// Reference point at the middle of the left edge.
    MiddleLeft,
    /// Reference point at the middle of the bottom edge.
    BottomCenter,
}

/// An axis-aligned rectangle in output pixels.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PixelRect {
    pub left: f64,
    pub top: f64,
    pub width: f64,
    pub height: f64,
}

impl PixelRect {
    pub fn right(&self) -> f64 {
        self.left + self.width
    }
    pub fn bottom(&self) -> f64 {
        self.top + self.height
    }
}

pub(crate) struct Canvas {
    mat: Mat,
    width: i32,
    height: i32,
}

pub(crate) fn cv(e: opencv::Error) -> PlotError {
    PlotError::OpenCv(e.to_string())
}

fn scalar(c: Color) -> Scalar {
    Scalar::new(c.b as f64, c.g as f64, c.r as f64, 0.0)
}

impl Canvas {
    /// A white canvas of `width × height` output pixels.
    pub(crate) fn new(width: u32, height: u32) -> Result<Self, PlotError> {
        let (w, h) = (width as i32, height as i32);
        let mat = Mat::new_rows_cols_with_default(
            h * SCALE,
            w * SCALE,
            core::CV_8UC3,
            Scalar::all(255.0),
        )
        .map_err(cv)?;
        Ok(Canvas {
            mat,
            width: w,
            height: h,
        })
    }

    /// Output pixel coordinates (integers at pixel centres) to fixed-point canvas coordinates.
    fn fixed_point(x: f64, y: f64) -> Point {
        // Output pixel u covers canvas pixels S·u … S·u + S − 1, whose middle is S·u + (S − 1)/2.
        let k = (1 << SHIFT) as f64;
        let centre = (SCALE - 1) as f64 / 2.0;
        Point::new(
            ((x * SCALE as f64 + centre) * k).round() as i32,
            ((y * SCALE as f64 + centre) * k).round() as i32,
        )
    }

    fn thickness(width: f64) -> i32 {
        ((width * SCALE as f64).round() as i32).max(1)
    }

    /// A polyline through `points` (output pixels), clipped to `clip` when given.
    pub(crate) fn polyline(
        &mut self,
        points: &[(f64, f64)],
        closed: bool,
        color: Color,
        width: f64,
        style: LineStyle,
        clip: Option<PixelRect>,
    ) -> Result<(), PlotError> {
        if points.len() < 2 {
            return self.dot(points, color, width, clip);
        }
        let mut path: Vec<(f64, f64)> = points.to_vec();
        if closed {
            path.push(points[0]);
        }
        let pieces = match style {
            LineStyle::Solid => vec![path],
            LineStyle::Dashed => dashes(&path, 7.0 * width.max(1.0), 4.0 * width.max(1.0)),
            LineStyle::Dotted => dashes(&path, 1.5 * width.max(1.0), 3.0 * width.max(1.0)),
        };
        let (dx, dy, target) = self.region(clip)?;
        let mut polys: Vector<Vector<Point>> = Vector::new();
        for piece in pieces {
            polys.push(
                piece
                    .iter()
                    .map(|&(x, y)| Canvas::fixed_point(x - dx, y - dy))
                    .collect(),
            );
        }
        let mut target = target;
        imgproc::polylines(
            &mut target,
            &polys,
            false,
            scalar(color),
            Canvas::thickness(width),
            imgproc::LINE_AA,
            SHIFT,
        )
        .map_err(cv)
    }

    /// A single point drawn as a dot (a series of one sample).
    fn dot(
        &mut self,
        points: &[(f64, f64)],
        color: Color,
        width: f64,
        clip: Option<PixelRect>,
    ) -> Result<(), PlotError> {
        let (dx, dy, mut target) = self.region(clip)?;
        for &(x, y) in points {
            imgproc::circle(
                &mut target,
                Canvas::fixed_point(x - dx, y - dy),
                ((1.5 * width * SCALE as f64) as i32).max(1) << SHIFT,
                scalar(color),
                -1,
                imgproc::LINE_AA,
                SHIFT,
            )
            .map_err(cv)?;
        }
        Ok(())
    }

    /// The drawing target for `clip` (a view of the canvas) and its offset in output pixels.
    fn region(
        &mut self,
        clip: Option<PixelRect>,
    ) -> Result<(f64, f64, opencv::boxed_ref::BoxedRefMut<'_, Mat>), PlotError> {
        let full = PixelRect {
            left: 0.0,
            top: 0.0,
            width: self.width as f64,
            height: self.height as f64,
        };
        let r = clip.unwrap_or(full);
        let left = (r.left.floor() as i32).clamp(0, self.width - 1);
        let top = (r.top.floor() as i32).clamp(0, self.height - 1);
        let right = (r.right().ceil() as i32 + 1).clamp(left + 1, self.width);
        let bottom = (r.bottom().ceil() as i32 + 1).clamp(top + 1, self.height);
        let rect = Rect::new(
            left * SCALE,
            top * SCALE,
            (right - left) * SCALE,
            (bottom - top) * SCALE,
        );
        let view = Mat::roi_mut(&mut self.mat, rect).map_err(cv)?;
        Ok((left as f64, top as f64, view))
    }

    pub(crate) fn line(
        &mut self,
        a: (f64, f64),
        b: (f64, f64),
        color: Color,
        width: f64,
    ) -> Result<(), PlotError> {
        self.polyline(&[a, b], false, color, width, LineStyle::Solid, None)
    }

    /// A rectangle outline (`width > 0`) or a filled one (`width == 0`).
    pub(crate) fn rect(&mut self, r: PixelRect, color: Color, width: f64) -> Result<(), PlotError> {
        let corners = [
            (r.left, r.top),
            (r.right(), r.top),
            (r.right(), r.bottom()),
            (r.left, r.bottom()),
        ];
        if width > 0.0 {
            return self.polyline(&corners, true, color, width, LineStyle::Solid, None);
        }
        let pts: Vector<Point> = corners
            .iter()
            .map(|&(x, y)| Canvas::fixed_point(x, y))
            .collect();
        imgproc::fill_convex_poly(&mut self.mat, &pts, scalar(color), imgproc::LINE_AA, SHIFT)
            .map_err(cv)
    }

    /// Font scale and stroke thickness on the canvas for a text of `size` (output pixels of
    /// cap height, about).
    fn font(size: f64) -> (f64, i32) {
        // Hershey simplex caps are about 21 px high at scale 1.
        let scale = size * SCALE as f64 / 21.0;
        (scale, ((size * SCALE as f64 / 11.0).round() as i32).max(1))
    }

    /// Width and height (cap height plus descent) of `text` in output pixels.
    pub(crate) fn text_size(text: &str, size: f64) -> Result<(f64, f64), PlotError> {
        let (scale, thick) = Canvas::font(size);
        let mut baseline = 0;
        let s = imgproc::get_text_size(text, FONT, scale, thick, &mut baseline).map_err(cv)?;
        Ok((
            s.width as f64 / SCALE as f64,
            (s.height + baseline) as f64 / SCALE as f64,
        ))
    }

    /// Draws `text` with its `anchor` point at `at` (output pixels).
    pub(crate) fn text(
        &mut self,
        text: &str,
        at: (f64, f64),
        anchor: Anchor,
        size: f64,
        color: Color,
    ) -> Result<(), PlotError> {
        let (scale, thick) = Canvas::font(size);
        let mut baseline = 0;
        let s = imgproc::get_text_size(text, FONT, scale, thick, &mut baseline).map_err(cv)?;
        let (w, h) = (s.width as f64, s.height as f64);
        let (x, y) = (at.0 * SCALE as f64, at.1 * SCALE as f64);
        // put_text places the baseline's left end; the box is [top, baseline + descent].
        let (left, base) = match anchor {
            Anchor::TopCenter => (x - w / 2.0, y + h),
            Anchor::BottomCenter => (x - w / 2.0, y - baseline as f64),
            Anchor::MiddleRight => (x - w, y + h / 2.0),
            Anchor::MiddleLeft => (x, y + h / 2.0),
        };
        imgproc::put_text(
            &mut self.mat,
            text,
            Point::new(left.round() as i32, base.round() as i32),
            FONT,
            scale,
            scalar(color),
            thick,
            imgproc::LINE_AA,
            false,
        )
        .map_err(cv)
    }

    /// Draws `text` rotated a quarter turn counter-clockwise (reading bottom to top), centred
    /// on `at`: the y-axis label.
    pub(crate) fn vertical_text(
        &mut self,
        text: &str,
        at: (f64, f64),
        size: f64,
        color: Color,
    ) -> Result<(), PlotError> {
        let (scale, thick) = Canvas::font(size);
        let mut baseline = 0;
        let s = imgproc::get_text_size(text, FONT, scale, thick, &mut baseline).map_err(cv)?;
        let pad = 2 * SCALE;
        let (w, h) = (s.width + 2 * pad, s.height + baseline + 2 * pad);
        let mut strip =
            Mat::new_rows_cols_with_default(h, w, core::CV_8UC3, Scalar::all(255.0)).map_err(cv)?;
        imgproc::put_text(
            &mut strip,
            text,
            Point::new(pad, pad + s.height),
            FONT,
            scale,
            scalar(color),
            thick,
            imgproc::LINE_AA,
            false,
        )
        .map_err(cv)?;
        let mut turned = Mat::default();
        core::rotate(&strip, &mut turned, core::ROTATE_90_COUNTERCLOCKWISE).map_err(cv)?;
        // Rotated: `h` wide, `w` high. Clamp into the canvas so a long label is cut, not lost.
        let cw = self.width * SCALE;
        let ch = self.height * SCALE;
        let (tw, th) = (h.min(cw), w.min(ch));
        let left = ((at.0 * SCALE as f64) as i32 - tw / 2).clamp(0, cw - tw);
        let top = ((at.1 * SCALE as f64) as i32 - th / 2).clamp(0, ch - th);
        let src = Mat::roi(&turned, Rect::new((h - tw) / 2, (w - th) / 2, tw, th)).map_err(cv)?;
        let mut dst = Mat::roi_mut(&mut self.mat, Rect::new(left, top, tw, th)).map_err(cv)?;
        src.copy_to(&mut dst).map_err(cv)
    }

    /// The finished image at output resolution.
    pub(crate) fn finish(self) -> Result<Mat, PlotError> {
        let mut out = Mat::default();
        imgproc::resize(
            &self.mat,
            &mut out,
            Size::new(self.width, self.height),
            0.0,
            0.0,
            imgproc::INTER_AREA,
        )
        .map_err(cv)?;
        Ok(out)
    }
}

/// Cuts a polyline into dashes of length `on` separated by gaps `off` (output pixels), the
/// pattern running on across vertices so corners keep the rhythm.
fn dashes(path: &[(f64, f64)], on: f64, off: f64) -> Vec<Vec<(f64, f64)>> {
    let mut out = Vec::new();
    let mut current: Vec<(f64, f64)> = vec![path[0]];
    let mut drawing = true;
    let mut left = on;
    for w in path.windows(2) {
        let (mut a, b) = (w[0], w[1]);
        let mut seg = ((b.0 - a.0).powi(2) + (b.1 - a.1).powi(2)).sqrt();
        while seg > left {
            let f = left / seg;
            let p = (a.0 + (b.0 - a.0) * f, a.1 + (b.1 - a.1) * f);
            if drawing {
                current.push(p);
                out.push(std::mem::take(&mut current));
            } else {
                current = vec![p];
            }
            drawing = !drawing;
            seg -= left;
            left = if drawing { on } else { off };
            a = p;
        }
        left -= seg;
        if drawing {
            current.push(b);
        }
    }
    if drawing && current.len() > 1 {
        out.push(current);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn dashes_alternate_at_the_given_lengths() {
        let d = dashes(&[(0.0, 0.0), (10.0, 0.0), (10.0, 10.0)], 3.0, 2.0);
        // 20 px of path: dashes at [0,3], [5,8], [10,13], [15,18].
        assert_eq!(d.len(), 4);
        assert_eq!(d[0], vec![(0.0, 0.0), (3.0, 0.0)]);
        assert_eq!(d[1], vec![(5.0, 0.0), (8.0, 0.0)]);
        assert_eq!(d[2], vec![(10.0, 0.0), (10.0, 3.0)]);
        assert_eq!(d[3], vec![(10.0, 5.0), (10.0, 8.0)]);
    }
}
