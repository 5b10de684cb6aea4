//! Frames for people: the raw frame and an annotated copy (markers, dough outline, measuring
//! axes, planned stroke, numbers) saved as PNG where the camera says (see
//! [`crate::Camera::frame_log`]).

use std::path::Path;

use opencv::core::{Mat, Point, Point2f, Scalar, Vector};
use opencv::prelude::*;
use opencv::{aruco, imgproc};

use crate::error::VisionError;
use crate::markers::DetectedMarker;
use crate::pipeline::DoughObservation;
use crate::rectify::apply_homography;
use crate::stroke::Stroke;

const GREEN: (f64, f64, f64) = (60.0, 220.0, 60.0);
const YELLOW: (f64, f64, f64) = (0.0, 230.0, 255.0);
const RED: (f64, f64, f64) = (40.0, 40.0, 230.0);

fn colour(c: (f64, f64, f64)) -> Scalar {
    Scalar::new(c.0, c.1, c.2, 0.0)
}

fn to_point(p: [f64; 2]) -> Point {
    Point::new(p[0].round() as i32, p[1].round() as i32)
}

/// What to draw over a frame.
#[derive(Default)]
pub struct Annotation<'a> {
    /// Markers to outline, with their ids.
    pub markers: &'a [DetectedMarker],
    /// Dough to draw: its outline (red) and measuring axes (yellow), mapped from world xy back
    /// into the frame.
    pub dough: Option<&'a DoughObservation>,
    /// A planned rolling stroke, drawn as a green arrow from start to end; only drawn with
    /// `dough` (its homography maps the stroke into the image).
    pub stroke: Option<&'a Stroke>,
    /// Text lines, top left (numbers, the failure reason).
    pub lines: Vec<String>,
    /// A closed outline in image pixels (a located item).
    pub outline: &'a [[f64; 2]],
}

/// World xy on the table → image pixels, through the inverse of the rectifying homography.
fn world_to_image(obs: &DoughObservation, pts: &[[f64; 2]]) -> Result<Vec<[f64; 2]>, VisionError> {
    let top: Vec<[f64; 2]> = pts
        .iter()
        .map(|p| obs.geometry.to_pixel(p[0], p[1]))
        .collect();
    let inverse = obs.homography.inv_def()?.to_mat()?;
    apply_homography(&inverse, &top)
}

/// A copy of `image` with the annotation drawn on it.
pub fn annotate(image: &Mat, a: &Annotation<'_>) -> Result<Mat, VisionError> {
    let mut out = image.try_clone()?;
    if !a.markers.is_empty() {
        let corners: Vector<Vector<Point2f>> = a
            .markers
            .iter()
            .map(|m| {
                m.corners
                    .iter()
                    .map(|c| Point2f::new(c[0] as f32, c[1] as f32))
                    .collect()
            })
            .collect();
        let ids: Vector<i32> = a.markers.iter().map(|m| m.id).collect();
        aruco::draw_detected_markers(&mut out, &corners, &ids, colour(GREEN))?;
    }
    if let Some(obs) = a.dough {
        let m = &obs.measurement;
        let outline: Vector<Point> = world_to_image(obs, &m.outline)?
            .into_iter()
            .map(to_point)
            .collect();
        let mut polys: Vector<Vector<Point>> = Vector::new();
        polys.push(outline);
        imgproc::polylines(&mut out, &polys, true, colour(RED), 1, imgproc::LINE_AA, 0)?;
        for axis in &m.axes {
            let (s, c) = axis.angle.sin_cos();
            let ends = [
                [m.centroid[0] + axis.plus * c, m.centroid[1] + axis.plus * s],
                [
                    m.centroid[0] - axis.minus * c,
                    m.centroid[1] - axis.minus * s,
                ],
            ];
            let px = world_to_image(obs, &ends)?;
            imgproc::line(
                &mut out,
                to_point(px[0]),
                to_point(px[1]),
                colour(YELLOW),
                1,
                imgproc::LINE_AA,
                0,
            )?;
        }
        if let Some(stroke) = a.stroke {
            let px = world_to_image(
                obs,
                &[
                    [stroke.start[0], stroke.start[1]],
                    [stroke.end[0], stroke.end[1]],
                ],
            )?;
            imgproc::arrowed_line(
                &mut out,
                to_point(px[0]),
                to_point(px[1]),
                colour(GREEN),
                2,
                imgproc::LINE_AA,
                0,
                0.15,
            )?;
        }
    }
    if a.outline.len() > 1 {
        let mut polys: Vector<Vector<Point>> = Vector::new();
        polys.push(a.outline.iter().copied().map(to_point).collect());
        imgproc::polylines(&mut out, &polys, true, colour(RED), 2, imgproc::LINE_AA, 0)?;
    }
    for (i, line) in a.lines.iter().enumerate() {
        let org = Point::new(8, 18 + 16 * i as i32);
        let line = hershey_text(line);
        for (c, t) in [((0.0, 0.0, 0.0), 3), ((255.0, 255.0, 255.0), 1)] {
            imgproc::put_text(
                &mut out,
                &line,
                org,
                imgproc::FONT_HERSHEY_SIMPLEX,
                0.45,
                colour(c),
                t,
                imgproc::LINE_AA,
                false,
            )?;
        }
    }
    Ok(out)
}

/// `text` in the ASCII that OpenCV's Hershey fonts draw: the units and signs the nodes' reasons
/// use are spelled out, anything else becomes `?` (OpenCV drew "cm²" as "cm??").
fn hershey_text(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for c in text.chars() {
        match c {
            c if c.is_ascii() => out.push(c),
            '²' => out.push_str("^2"),
            '³' => out.push_str("^3"),
            '°' => out.push_str(" deg"),
            '±' => out.push_str("+/-"),
            '×' => out.push('x'),
            '≤' => out.push_str("<="),
            '≥' => out.push_str(">="),
            '→' => out.push_str("->"),
            'µ' | 'μ' => out.push('u'),
            '−' | '–' | '—' => out.push('-'),
            '…' => out.push_str("..."),
            _ => out.push('?'),
        }
    }
    out
}

/// Saves `raw` and `annotated` as `<dir>/<t_ms>_<node>_{raw,annotated}.png` (t the capture
/// time in simulation milliseconds, zero-padded so names sort in time order), written in the
/// background: see [`crate::frame_writer`]. Which frames are saved is [`crate::FrameLog`]'s
/// choice.
pub fn save_frames(
    dir: &Path,
    time: f64,
    node: &str,
    raw: Mat,
    annotated: Mat,
) -> Result<(), VisionError> {
    std::fs::create_dir_all(dir).map_err(|e| {
        VisionError::InvalidInput(format!("cannot create frame folder {}: {e}", dir.display()))
    })?;
    let safe: String = node
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || c == '_' || c == '-' {
                c
            } else {
                '_'
            }
        })
        .collect();
    let stem = format!("{:09}_{safe}", (time * 1000.0).round().max(0.0) as u64);
    for (suffix, img) in [("raw", raw), ("annotated", annotated)] {
        let path = dir.join(format!("{stem}_{suffix}.png"));
        crate::frame_writer::queue(path, img)?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reasons_are_drawn_in_ascii() {
        assert_eq!(
            hershey_text("4 cm² within ±1.5 mm, 20° → ok"),
            "4 cm^2 within +/-1.5 mm, 20 deg -> ok"
        );
        assert_eq!(hershey_text("naïve"), "na?ve");
    }
}
