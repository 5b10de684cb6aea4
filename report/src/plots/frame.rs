//! Camera frames annotated for the run's record: a caption band (time, stroke, deviation) and
//! overlays in image pixels (the segmented contour, the target circle). Pixels that nothing is
//! drawn on keep their exact camera values.

use opencv::core::Mat;

use super::canvas::{Anchor, Canvas, PixelRect};
use super::{Color, LineStyle, PlotError};

const CAPTION: f64 = 11.0;

/// A polyline over the image, in image pixels (column, row).
#[derive(Clone, Debug, PartialEq)]
pub struct Overlay {
    pub points: Vec<[f64; 2]>,
    pub closed: bool,
    pub color: Color,
    pub style: LineStyle,
}

/// A circle over the image: centre (column, row) and radius in image pixels.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CircleOverlay {
    pub center: [f64; 2],
    pub radius: f64,
    pub color: Color,
    pub style: LineStyle,
}

/// What to draw over a frame.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct FrameAnnotation {
    /// Lines of the caption band at the top (empty: no band).
    pub caption: Vec<String>,
    pub overlays: Vec<Overlay>,
    pub circles: Vec<CircleOverlay>,
}

impl FrameAnnotation {
    pub fn caption(mut self, line: impl Into<String>) -> Self {
        self.caption.push(line.into());
        self
    }
    pub fn overlay(mut self, overlay: Overlay) -> Self {
        self.overlays.push(overlay);
        self
    }
    pub fn circle(mut self, circle: CircleOverlay) -> Self {
        self.circles.push(circle);
        self
    }
}

/// `image` (8-bit BGR or grey) with `annotation` drawn over it, as a new BGR image.
pub fn annotate(image: &Mat, annotation: &FrameAnnotation) -> Result<Mat, PlotError> {
    let mut canvas = Canvas::from_image(image)?;
    let finite = |p: &[f64; 2]| p.iter().all(|c| c.is_finite());
    for (i, o) in annotation.overlays.iter().enumerate() {
        if let Some(index) = o.points.iter().position(|p| !finite(p)) {
            return Err(PlotError::NonFinite {
                plot: "frame".to_string(),
                series: format!("overlay {}", i + 1),
                index,
                value: f64::NAN,
            });
        }
        let pts: Vec<(f64, f64)> = o.points.iter().map(|p| (p[0], p[1])).collect();
        canvas.polyline(&pts, o.closed, o.color, 2.0, o.style, None)?;
    }
    for c in &annotation.circles {
        if !(finite(&c.center) && c.radius.is_finite() && c.radius > 0.0) {
            return Err(PlotError::Invalid {
                plot: "frame".to_string(),
                why: format!("circle at {:?} with radius {} px", c.center, c.radius),
            });
        }
        let n = ((c.radius * 0.8) as usize).clamp(24, 720);
        let pts: Vec<(f64, f64)> = (0..n)
            .map(|k| {
                let a = std::f64::consts::TAU * k as f64 / n as f64;
                (
                    c.center[0] + c.radius * a.cos(),
                    c.center[1] + c.radius * a.sin(),
                )
            })
            .collect();
        canvas.polyline(&pts, true, c.color, 2.0, c.style, None)?;
    }
    if !annotation.caption.is_empty() {
        let (w, _) = canvas.size();
        let row = CAPTION * 1.9;
        let band = PixelRect {
            left: 0.0,
            top: 0.0,
            width: w,
            height: 8.0 + row * annotation.caption.len() as f64,
        };
        canvas.darken(band, 0.35)?;
        for (k, line) in annotation.caption.iter().enumerate() {
            let y = 4.0 + row * (k as f64 + 0.5);
            canvas.text(line, (8.0, y), Anchor::MiddleLeft, CAPTION, Color::WHITE)?;
        }
    }
    canvas.finish()
}

#[cfg(test)]
mod tests {
    use opencv::core::{self, Scalar, Vec3b};
    use opencv::prelude::*;

    use super::super::tests::has_color_near;
    use super::*;

    fn camera_like() -> Mat {
        let mut m = Mat::new_rows_cols_with_default(240, 320, core::CV_8UC3, Scalar::all(0.0))
            .expect("mat");
        for r in 0..240 {
            for c in 0..320 {
                if let Ok(px) = m.at_2d_mut::<Vec3b>(r, c) {
                    *px = Vec3b::from([(c % 256) as u8, (r % 256) as u8, 128]);
                }
            }
        }
        m
    }

    #[test]
    fn untouched_pixels_keep_their_values_and_overlays_land() {
        let img = camera_like();
        let green = Color::rgb(0, 230, 0);
        let a = FrameAnnotation::default()
            .caption("t = 1.250 s   stroke 3")
            .caption("deviation x +2.1 %, y -0.8 %")
            .circle(CircleOverlay {
                center: [200.0, 150.0],
                radius: 50.0,
                color: green,
                style: LineStyle::Solid,
            });
        let out = annotate(&img, &a).expect("annotate");
        assert_eq!((out.cols(), out.rows()), (320, 240));
        let test_dir = crate::test_dir("frame_png");
        let path = test_dir.join("frame.png");
        super::super::save_png(&out, &path).expect("save");
        // Far from the band and the circle: exactly the camera's pixel.
        let same = |r: i32, c: i32| out.at_2d::<Vec3b>(r, c).ok() == img.at_2d::<Vec3b>(r, c).ok();
        assert!(same(230, 10) && same(150, 200) && same(100, 300));
        // The circle's rightmost point.
        assert!(has_color_near(&out, (250.0, 150.0), 1, green, 60));
        // The band is darker than the camera image under it.
        let (before, after) = (
            img.at_2d::<Vec3b>(44, 300).ok(),
            out.at_2d::<Vec3b>(44, 300).ok(),
        );
        let (before, after) = (before.map(|p| p[2]), after.map(|p| p[2]));
        assert!(
            matches!((before, after), (Some(b), Some(a)) if a < b / 2),
            "{before:?} {after:?}"
        );
    }

    #[test]
    fn bad_frames_are_clear_errors() {
        let empty = annotate(&Mat::default(), &FrameAnnotation::default());
        assert!(matches!(empty, Err(PlotError::Invalid { .. })));
        let float =
            Mat::new_rows_cols_with_default(10, 10, core::CV_32FC1, Scalar::all(0.0)).expect("mat");
        assert!(matches!(
            annotate(&float, &FrameAnnotation::default()),
            Err(PlotError::Invalid { .. })
        ));
        let nan = FrameAnnotation::default().overlay(Overlay {
            points: vec![[0.0, 0.0], [f64::NAN, 1.0]],
            closed: false,
            color: Color::WHITE,
            style: LineStyle::Solid,
        });
        assert!(matches!(
            annotate(&camera_like(), &nan),
            Err(PlotError::NonFinite { index: 1, .. })
        ));
    }
}
