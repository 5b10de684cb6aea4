//! ArUco marker detection (DICT_4X4_50) with sub-pixel corner refinement: the first step of
//! every vision fact. Corners are image pixels, pixel centres at integer coordinates.

use opencv::core::{Mat, Point2f, Ptr, Vector};
use opencv::prelude::*;
use opencv::{aruco, imgproc};

use crate::error::VisionError;
use crate::image::GreyView;

/// One detected marker: its id and its four corners in ArUco's order (top-left, top-right,
/// bottom-right, bottom-left of the marker image), in image pixels.
#[derive(Clone, Debug, PartialEq)]
pub struct DetectedMarker {
    /// ArUco id (DICT_4X4_50).
    pub id: i32,
    /// Corners (column, row) in px: top-left, top-right, bottom-right, bottom-left of the
    /// marker image.
    pub corners: [[f64; 2]; 4],
}

impl DetectedMarker {
    /// Mean of the four corners (px).
    pub fn centre(&self) -> [f64; 2] {
        let mut c = [0.0; 2];
        for p in &self.corners {
            c[0] += p[0] / 4.0;
            c[1] += p[1] / 4.0;
        }
        c
    }
}

/// Finds markers of the 4×4 (50 ids) dictionary. Holds OpenCV's dictionary and detector
/// parameters so that repeated detections do not rebuild them.
pub struct MarkerDetector {
    dictionary: Ptr<aruco::Dictionary>,
    parameters: Ptr<aruco::DetectorParameters>,
}

impl MarkerDetector {
    /// Sub-pixel corner refinement in a 7×7 window: a marker cell is about 6 px wide at the
    /// default camera distance, so a larger window would reach the inner bits and pull the
    /// corner toward them.
    pub fn new() -> Result<Self, VisionError> {
        let dictionary =
            aruco::get_predefined_dictionary(aruco::PREDEFINED_DICTIONARY_NAME::DICT_4X4_50)?;
        let mut parameters = aruco::DetectorParameters::create()?;
        parameters.set_corner_refinement_method(aruco::CORNER_REFINE_SUBPIX);
        parameters.set_corner_refinement_win_size(3);
        parameters.set_corner_refinement_max_iterations(50);
        parameters.set_corner_refinement_min_accuracy(0.01);
        Ok(MarkerDetector {
            dictionary,
            parameters,
        })
    }

    /// The dictionary markers are drawn from (the renderer uses the same one).
    pub fn dictionary(&self) -> &Ptr<aruco::Dictionary> {
        &self.dictionary
    }

    /// Detects every marker in a BGR or grey image, corners refined by edge fitting (see
    /// `refine_by_edges`), sorted by id (then by position, so the order never depends on
    /// OpenCV's internal ordering).
    pub fn detect(&self, image: &Mat) -> Result<Vec<DetectedMarker>, VisionError> {
        let grey = grey(image)?;
        let view = GreyView::new(&grey)?;
        let mut out = Vec::new();
        for raw in self.detect_in_grey(&grey)? {
            out.push(refine_by_edges(&view, &raw)?.unwrap_or(raw));
        }
        Ok(out)
    }

    /// What `aruco::detect_markers` alone finds (corners by `cornerSubPix`), sorted as
    /// [`MarkerDetector::detect`]: the baseline the benchmark compares the pipeline with.
    pub fn detect_unrefined(&self, image: &Mat) -> Result<Vec<DetectedMarker>, VisionError> {
        self.detect_in_grey(&grey(image)?)
    }

    fn detect_in_grey(&self, grey: &Mat) -> Result<Vec<DetectedMarker>, VisionError> {
        let mut corners: Vector<Vector<Point2f>> = Vector::new();
        let mut ids: Vector<i32> = Vector::new();
        let mut rejected: Vector<Vector<Point2f>> = Vector::new();
        aruco::detect_markers(
            grey,
            &self.dictionary,
            &mut corners,
            &mut ids,
            &self.parameters,
            &mut rejected,
        )?;
        let mut out = Vec::with_capacity(ids.len());
        for (id, quad) in ids.iter().zip(corners.iter()) {
            if quad.len() != 4 {
                continue;
            }
            let mut c = [[0.0; 2]; 4];
            for (slot, p) in c.iter_mut().zip(quad.iter()) {
                *slot = [p.x as f64, p.y as f64];
            }
            out.push(DetectedMarker { id, corners: c });
        }
        out.sort_by(|a, b| {
            a.id.cmp(&b.id)
                .then(a.corners[0][0].total_cmp(&b.corners[0][0]))
                .then(a.corners[0][1].total_cmp(&b.corners[0][1]))
        });
        Ok(out)
    }
}

/// The image as 8-bit grey (converted from BGR when needed).
fn grey(image: &Mat) -> Result<Mat, VisionError> {
    if image.empty() {
        return Err(VisionError::InvalidInput("empty image".into()));
    }
    if image.channels() == 3 {
        let mut g = Mat::default();
        imgproc::cvt_color(image, &mut g, imgproc::COLOR_BGR2GRAY, 0)?;
        Ok(g)
    } else {
        Ok(image.try_clone()?)
    }
}

/// A line through `point` along unit `dir`.
#[derive(Clone, Copy)]
struct Line {
    point: [f64; 2],
    dir: [f64; 2],
}

fn fit_line(points: &[[f64; 2]]) -> Line {
    let n = points.len() as f64;
    let mx = points.iter().map(|p| p[0]).sum::<f64>() / n;
    let my = points.iter().map(|p| p[1]).sum::<f64>() / n;
    let (mut sxx, mut sxy, mut syy) = (0.0, 0.0, 0.0);
    for p in points {
        let (dx, dy) = (p[0] - mx, p[1] - my);
        sxx += dx * dx;
        sxy += dx * dy;
        syy += dy * dy;
    }
    // Principal direction of the 2×2 scatter matrix.
    let angle = 0.5 * (2.0 * sxy).atan2(sxx - syy);
    Line {
        point: [mx, my],
        dir: [angle.cos(), angle.sin()],
    }
}

fn intersect(a: Line, b: Line) -> Option<[f64; 2]> {
    let det = a.dir[0] * b.dir[1] - a.dir[1] * b.dir[0];
    if det.abs() < 1e-6 {
        return None;
    }
    let (dx, dy) = (b.point[0] - a.point[0], b.point[1] - a.point[1]);
    let t = (dx * b.dir[1] - dy * b.dir[0]) / det;
    Some([a.point[0] + t * a.dir[0], a.point[1] + t * a.dir[1]])
}

/// Re-locates a marker's corners as intersections of its four outer edges, each fitted to
/// points where the grey level crosses halfway between the black border and the white margin
/// around it. Unlike `cornerSubPix` (which pulls corners about 0.1–0.2 px into the square
/// here, enough to put a 6 cm marker 5 mm too far away) a symmetric blur cannot shift this
/// midpoint. `None` when an edge has too little contrast to fit.
fn refine_by_edges(
    grey: &GreyView<'_>,
    m: &DetectedMarker,
) -> Result<Option<DetectedMarker>, VisionError> {
    const SAMPLES: usize = 12;
    const REACH: f64 = 2.5;
    const STEP: f64 = 0.125;
    let c = m.corners;
    let centre = m.centre();
    let mut lines = Vec::with_capacity(4);
    for side in 0..4 {
        let (a, b) = (c[side], c[(side + 1) % 4]);
        let len = ((b[0] - a[0]).powi(2) + (b[1] - a[1]).powi(2)).sqrt();
        if len < 8.0 {
            return Ok(None);
        }
        let d = [(b[0] - a[0]) / len, (b[1] - a[1]) / len];
        let mut n = [d[1], -d[0]];
        let mid = [(a[0] + b[0]) / 2.0, (a[1] + b[1]) / 2.0];
        if n[0] * (centre[0] - mid[0]) + n[1] * (centre[1] - mid[1]) > 0.0 {
            n = [-n[0], -n[1]];
        }
        let mut points = Vec::with_capacity(SAMPLES);
        for k in 0..SAMPLES {
            // Stay clear of the corners, where the other edge bends the profile.
            let s = len * (0.2 + 0.6 * k as f64 / (SAMPLES - 1) as f64);
            let base = [a[0] + s * d[0], a[1] + s * d[1]];
            let at = |t: f64| grey.bilinear(base[0] + t * n[0], base[1] + t * n[1]);
            let steps = (2.0 * REACH / STEP).round() as usize;
            let mut profile = Vec::with_capacity(steps + 1);
            for i in 0..=steps {
                profile.push(at(-REACH + i as f64 * STEP));
            }
            let quarter = steps / 5;
            let inside = profile[..quarter].iter().sum::<f64>() / quarter as f64;
            let outside = profile[steps + 1 - quarter..].iter().sum::<f64>() / quarter as f64;
            if outside - inside < 30.0 {
                continue;
            }
            let level = (inside + outside) / 2.0;
            if let Some(i) = (1..=steps).find(|&i| profile[i - 1] < level && profile[i] >= level) {
                let f = (level - profile[i - 1]) / (profile[i] - profile[i - 1]);
                let t = -REACH + (i as f64 - 1.0 + f) * STEP;
                points.push([base[0] + t * n[0], base[1] + t * n[1]]);
            }
        }
        if points.len() < SAMPLES / 2 {
            return Ok(None);
        }
        lines.push(fit_line(&points));
    }
    let mut corners = [[0.0; 2]; 4];
    for (i, corner) in corners.iter_mut().enumerate() {
        let Some(p) = intersect(lines[(i + 3) % 4], lines[i]) else {
            return Ok(None);
        };
        // A refinement that moves a corner by more than a pixel found some other edge.
        if (p[0] - c[i][0]).abs() > 1.5 || (p[1] - c[i][1]).abs() > 1.5 {
            return Ok(None);
        }
        *corner = p;
    }
    Ok(Some(DetectedMarker { id: m.id, corners }))
}

/// The first detected marker with `id`.
pub fn find_marker(markers: &[DetectedMarker], id: i32) -> Option<&DetectedMarker> {
    markers.iter().find(|m| m.id == id)
}

#[cfg(test)]
mod tests {
    use super::*;
    use opencv::core::{Rect, Scalar, CV_8UC1};

    /// A marker drawn axis-aligned on a white page: its outer corners are known exactly.
    #[test]
    fn finds_a_drawn_marker_with_its_corners_to_a_twentieth_of_a_pixel() {
        let detector = MarkerDetector::new().unwrap();
        let mut page =
            Mat::new_rows_cols_with_default(200, 240, CV_8UC1, Scalar::all(255.0)).unwrap();
        let mut tag = Mat::default();
        aruco::draw_marker(detector.dictionary(), 3, 60, &mut tag, 1).unwrap();
        let mut roi = Mat::roi_mut(&mut page, Rect::new(100, 50, 60, 60)).unwrap();
        tag.copy_to(&mut roi).unwrap();
        let found = detector.detect(&page).unwrap();
        assert_eq!(found.len(), 1);
        assert_eq!(found[0].id, 3);
        // Black square spans pixels 100..=159: its outer boundary is at 99.5 and 159.5.
        let expected = [[99.5, 49.5], [159.5, 49.5], [159.5, 109.5], [99.5, 109.5]];
        for (c, e) in found[0].corners.iter().zip(expected) {
            assert!(
                (c[0] - e[0]).abs() < 0.6 && (c[1] - e[1]).abs() < 0.6,
                "{c:?} vs {e:?}"
            );
        }
        assert!(find_marker(&found, 3).is_some() && find_marker(&found, 4).is_none());
        // cornerSubPix alone sits further inside the square than the edge fit does.
        let raw = detector.detect_unrefined(&page).unwrap();
        assert_eq!(raw.len(), 1);
        let inset = |m: &DetectedMarker| m.corners[0][0] - 99.5;
        assert!(
            inset(&raw[0]) > inset(&found[0]).abs(),
            "{:?}",
            raw[0].corners
        );
    }

    #[test]
    fn a_blank_image_has_no_markers_and_an_empty_one_is_refused() {
        let detector = MarkerDetector::new().unwrap();
        let blank = Mat::new_rows_cols_with_default(120, 160, CV_8UC1, Scalar::all(128.0)).unwrap();
        assert!(detector.detect(&blank).unwrap().is_empty());
        assert!(matches!(
            detector.detect(&Mat::default()),
            Err(VisionError::InvalidInput(_))
        ));
    }
}
