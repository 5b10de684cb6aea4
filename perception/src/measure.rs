//! Shape of the segmented dough in metres: area, equivalent diameter, centroid, circularity,
//! outline, and extents along axes through the centroid (seed 003 Fig. 4 uses two
//! perpendicular axes; K evenly spaced axes see lobes the two miss). Edges are located to a
//! fraction of a pixel on the brightness profile, not on the binary mask.

use opencv::core::{Point, Vector};
use opencv::imgproc;

use crate::error::VisionError;
use crate::image::GreyView;
use crate::rectify::TopViewGeometry;
use crate::segment::DoughSegmentation;

/// The dough's reach along one axis through the centroid at `angle` (rad from world x):
/// `plus` toward the angle, `minus` the opposite way, both from the centroid (m).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AxisExtent {
    /// Direction of the axis, rad from world x (counter-clockwise seen from above).
    pub angle: f64,
    /// Centroid to the edge in the `angle` direction, m.
    pub plus: f64,
    /// Centroid to the edge in the opposite direction, m.
    pub minus: f64,
}

impl AxisExtent {
    /// Edge-to-edge length through the centroid (m).
    pub fn extent(&self) -> f64 {
        self.plus + self.minus
    }
}

/// What the camera can say about the dough's footprint (world frame, metres, on the table).
#[derive(Clone, Debug, PartialEq)]
pub struct DoughMeasurement {
    /// Area of the footprint, m².
    pub area: f64,
    /// Diameter of the circle of the same area.
    pub equivalent_diameter: f64,
    /// Centroid of the footprint (world x, y), m.
    pub centroid: [f64; 2],
    /// Length of the outline, m.
    pub perimeter: f64,
    /// 4πA/P²: 1 for a circle, smaller for anything else.
    pub circularity: f64,
    /// Extents along the K measuring axes, angles k·π/K.
    pub axes: Vec<AxisExtent>,
    /// The outline as a polygon (world xy, m).
    pub outline: Vec<[f64; 2]>,
}

impl DoughMeasurement {
    /// The seed's two perpendicular axes (world x and y) out of the K axes, when K is even.
    pub fn two_axes(&self) -> Option<[AxisExtent; 2]> {
        let k = self.axes.len();
        if k == 0 || !k.is_multiple_of(2) {
            return None;
        }
        Some([self.axes[0], self.axes[k / 2]])
    }
}

/// Distance (px) from `c` along `dir` to the dough's outermost edge: the last mask sample on
/// the ray, refined to where the brightness crosses the segmentation threshold.
fn edge_distance(
    mask: &GreyView<'_>,
    brightness: &GreyView<'_>,
    threshold: f64,
    c: [f64; 2],
    dir: [f64; 2],
) -> f64 {
    const STEP: f64 = 0.5;
    let mut last_inside = 0.0;
    let mut r = 0.0;
    while let Some(m) = mask.nearest(c[0] + r * dir[0], c[1] + r * dir[1]) {
        if m > 0 {
            last_inside = r;
        }
        r += STEP;
    }
    // The crossing lies within a pixel or so of the mask's last sample. Its level is the
    // midpoint of the brightness just inside and just outside this edge, not the global
    // threshold: dough is darker where it is thin, so its edge is dimmer than its middle.
    const FINE: f64 = 0.1;
    const PLATEAU: f64 = 3.0;
    let at = |s: f64| brightness.bilinear(c[0] + s * dir[0], c[1] + s * dir[1]);
    let inside = at((last_inside - PLATEAU).max(0.0));
    let outside = at(last_inside + PLATEAU);
    let level = if inside - outside > 0.5 * (threshold - outside).abs() {
        (inside + outside) / 2.0
    } else {
        threshold
    };
    let from = (last_inside - 1.5).max(0.0);
    let mut prev = at(from);
    let mut s = from + FINE;
    let mut crossing = None;
    while s <= last_inside + 2.0 {
        let v = at(s);
        if prev >= level && v < level {
            crossing = Some(s - FINE + FINE * (prev - level) / (prev - v));
        }
        prev = v;
        s += FINE;
    }
    crossing.unwrap_or(last_inside + STEP / 2.0)
}

/// The measuring axes a mission judges the dough's shape along: every 5°, since coarser fans
/// miss the lobes a rolled sheet grows between the directions it was rolled in (at 10° the
/// camera said 4.9 % on a sheet whose 5° truth was 6.6 %). The simulator's ground truth
/// measures along the same fan.
pub const MEASURING_AXES: usize = 36;

/// Measures the segmented dough with `axis_count` measuring axes (at least 1).
pub fn measure_dough(
    seg: &DoughSegmentation,
    geometry: &TopViewGeometry,
    axis_count: usize,
) -> Result<DoughMeasurement, VisionError> {
    if axis_count == 0 {
        return Err(VisionError::InvalidInput(
            "measuring needs at least one axis".into(),
        ));
    }
    let s = geometry.px_per_m;
    let area = seg.area_px as f64 / (s * s);
    let c = seg.centroid_px;
    let mask = GreyView::new(&seg.mask)?;
    let brightness = GreyView::new(&seg.brightness)?;
    let mut axes = Vec::with_capacity(axis_count);
    for k in 0..axis_count {
        let angle = k as f64 * std::f64::consts::PI / axis_count as f64;
        // Image v grows toward −y, so world direction (cos, sin) is (cos, −sin) in pixels.
        let dir = [angle.cos(), -angle.sin()];
        let plus = edge_distance(&mask, &brightness, seg.threshold, c, dir) / s;
        let minus = edge_distance(&mask, &brightness, seg.threshold, c, [-dir[0], -dir[1]]) / s;
        axes.push(AxisExtent { angle, plus, minus });
    }

    let mut contours: Vector<Vector<Point>> = Vector::new();
    imgproc::find_contours(
        &seg.mask,
        &mut contours,
        imgproc::RETR_EXTERNAL,
        imgproc::CHAIN_APPROX_NONE,
        Point::new(0, 0),
    )?;
    let mut outline_px: Vector<Point> = Vector::new();
    let mut best = -1.0;
    for contour in contours.iter() {
        let a = imgproc::contour_area(&contour, false)?;
        if a > best {
            best = a;
            outline_px = contour;
        }
    }
    // Smoothing the pixel staircase keeps the perimeter from growing by the ~8 % a raw
    // 8-connected contour adds to a circle.
    let mut polygon: Vector<Point> = Vector::new();
    imgproc::approx_poly_dp(&outline_px, &mut polygon, 0.7, true)?;
    let perimeter = imgproc::arc_length(&polygon, true)? / s;
    let outline = polygon
        .iter()
        .map(|p| geometry.to_world(p.x as f64, p.y as f64))
        .collect();
    Ok(DoughMeasurement {
        area,
        equivalent_diameter: 2.0 * (area / std::f64::consts::PI).sqrt(),
        centroid: geometry.to_world(c[0], c[1]),
        perimeter,
        circularity: if perimeter > 0.0 {
            4.0 * std::f64::consts::PI * area / (perimeter * perimeter)
        } else {
            0.0
        },
        axes,
        outline,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::layout::WorkspaceLayout;
    use crate::segment::{segment_dough, SegmentationConfig};
    use opencv::core::{Mat, Scalar, CV_8UC3};
    use opencv::prelude::*;

    /// A 512 px top view with an ellipse whose pixels carry its exact area coverage (8×8
    /// samples a pixel): worktop (80, 75, 70), dough (170, 215, 235) BGR.
    fn ellipse_view(c: (f64, f64), axes_px: (f64, f64)) -> Mat {
        let mut img =
            Mat::new_rows_cols_with_default(512, 512, CV_8UC3, Scalar::new(80.0, 75.0, 70.0, 0.0))
                .unwrap();
        let (table, dough) = ([80.0, 75.0, 70.0], [170.0, 215.0, 235.0]);
        let n = 8;
        for v in 0..512 {
            for u in 0..512 {
                let mut inside = 0;
                for i in 0..n {
                    for j in 0..n {
                        let x = u as f64 - 0.5 + (j as f64 + 0.5) / n as f64 - c.0;
                        let y = v as f64 - 0.5 + (i as f64 + 0.5) / n as f64 - c.1;
                        if (x / axes_px.0).powi(2) + (y / axes_px.1).powi(2) <= 1.0 {
                            inside += 1;
                        }
                    }
                }
                let f = inside as f64 / (n * n) as f64;
                let px = img.at_2d_mut::<opencv::core::Vec3b>(v, u).unwrap();
                for ch in 0..3 {
                    px[ch] = (table[ch] + f * (dough[ch] - table[ch])).round() as u8;
                }
            }
        }
        img
    }

    #[test]
    fn an_ellipse_measures_its_semi_axes_area_and_centroid() {
        let g = TopViewGeometry::of_workspace(&WorkspaceLayout::default(), 1600.0).unwrap();
        let (a, b) = (160.0, 110.0);
        let img = ellipse_view((250.3, 260.7), (a, b));
        let seg = segment_dough(&img, &SegmentationConfig::default()).unwrap();
        let m = measure_dough(&seg, &g, 8).unwrap();
        let px = 1.0 / 1600.0;
        let true_area = std::f64::consts::PI * a * b * px * px;
        assert!(
            (m.area - true_area).abs() / true_area < 0.01,
            "{} vs {true_area}",
            m.area
        );
        let [x, y] = m.two_axes().unwrap();
        // Along world x the ellipse spans 2a, along y 2b (to a quarter pixel).
        assert!((x.extent() - 2.0 * a * px).abs() < 0.5 * px, "{x:?}");
        assert!((y.extent() - 2.0 * b * px).abs() < 0.5 * px, "{y:?}");
        let centre = g.to_world(250.3, 260.7);
        assert!((m.centroid[0] - centre[0]).abs() < 0.2 * px);
        assert!((m.centroid[1] - centre[1]).abs() < 0.2 * px);
        assert!(
            m.circularity < 0.99 && m.circularity > 0.9,
            "{}",
            m.circularity
        );
        assert_eq!(m.axes.len(), 8);
        assert!(measure_dough(&seg, &g, 0).is_err());
    }

    #[test]
    fn a_circle_is_round() {
        let g = TopViewGeometry::of_workspace(&WorkspaceLayout::default(), 1600.0).unwrap();
        let img = ellipse_view((256.0, 256.0), (150.0, 150.0));
        let seg = segment_dough(&img, &SegmentationConfig::default()).unwrap();
        let m = measure_dough(&seg, &g, 8).unwrap();
        assert!((m.equivalent_diameter - 300.0 / 1600.0).abs() < 0.5 / 1600.0);
        assert!(m.circularity > 0.98, "{}", m.circularity);
        for axis in &m.axes {
            assert!(
                (axis.extent() - 300.0 / 1600.0).abs() < 0.6 / 1600.0,
                "{axis:?}"
            );
        }
    }
}
