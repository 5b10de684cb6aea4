//! Perspective rectification of the rolling workspace (seed 003 §2.1): a homography from the
//! four workspace markers' detected corners to their known positions gives a metric top view,
//! `px_per_m` pixels a metre, x to the right and world y up the image.

use opencv::core::{Mat, Point2f, Scalar, Size, Vector, BORDER_CONSTANT};
use opencv::prelude::*;
use opencv::{calib3d, imgproc};

use crate::error::VisionError;
use crate::layout::WorkspaceLayout;
use crate::markers::{find_marker, DetectedMarker};

/// Where the top view lies in the world: pixel (u, v) has its centre at world
/// (x_min + (u + ½)/s, y_max − (v + ½)/s) on the table plane, s = `px_per_m`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TopViewGeometry {
    /// World x of the top view's left edge, m.
    pub x_min: f64,
    /// World y of the top view's top edge, m (image rows run toward −y).
    pub y_max: f64,
    /// Scale, px/m (the same along both axes).
    pub px_per_m: f64,
    /// Top-view width, px.
    pub width: i32,
    /// Top-view height, px.
    pub height: i32,
}

impl TopViewGeometry {
    /// The workspace square at `px_per_m` (seed 003: 12.5 cm → 500 px, i.e. 4000 px/m). The
    /// pipeline's default is 1000 px/m, about the camera's own ~0.9 px/mm at 0.8 m: finer adds
    /// no information (edges are located to sub-pixel on the brightness anyway) and costs
    /// warp and segmentation time with the square of the scale.
    pub fn of_workspace(layout: &WorkspaceLayout, px_per_m: f64) -> Result<Self, VisionError> {
        if !(px_per_m.is_finite() && px_per_m > 0.0 && layout.size > 0.0) {
            return Err(VisionError::InvalidInput(format!(
                "top view needs a positive scale and workspace size, got {px_per_m} px/m, {} m",
                layout.size
            )));
        }
        let [x_min, _, _, y_max] = layout.bounds();
        let n = (layout.size * px_per_m).round() as i32;
        Ok(TopViewGeometry {
            x_min,
            y_max,
            px_per_m,
            width: n,
            height: n,
        })
    }

    /// World (x, y) of a top-view pixel coordinate (pixel centres at integers).
    pub fn to_world(&self, u: f64, v: f64) -> [f64; 2] {
        [
            self.x_min + (u + 0.5) / self.px_per_m,
            self.y_max - (v + 0.5) / self.px_per_m,
        ]
    }

    /// Top-view pixel coordinate of world (x, y).
    pub fn to_pixel(&self, x: f64, y: f64) -> [f64; 2] {
        [
            (x - self.x_min) * self.px_per_m - 0.5,
            (self.y_max - y) * self.px_per_m - 0.5,
        ]
    }
}

/// The image → top-view homography from the four workspace markers (all 16 corners, least
/// squares). Refuses when markers are missing: none found is `markers_not_found`, some found
/// means something covers the others (`occluded`).
pub fn workspace_homography(
    markers: &[DetectedMarker],
    layout: &WorkspaceLayout,
    geometry: &TopViewGeometry,
) -> Result<Mat, VisionError> {
    let placements = layout.markers();
    let missing: Vec<i32> = placements
        .iter()
        .filter(|p| find_marker(markers, p.id).is_none())
        .map(|p| p.id)
        .collect();
    if missing.len() == placements.len() {
        return Err(VisionError::MarkersNotFound(format!(
            "none of the workspace markers {:?} is visible",
            layout.marker_ids
        )));
    }
    if !missing.is_empty() {
        return Err(VisionError::Occluded(format!(
            "workspace marker(s) {missing:?} hidden"
        )));
    }
    let mut image_pts: Vector<Point2f> = Vector::new();
    let mut top_pts: Vector<Point2f> = Vector::new();
    for placement in &placements {
        if let Some(m) = find_marker(markers, placement.id) {
            for (c, w) in m.corners.iter().zip(placement.corners()) {
                image_pts.push(Point2f::new(c[0] as f32, c[1] as f32));
                let p = geometry.to_pixel(w[0], w[1]);
                top_pts.push(Point2f::new(p[0] as f32, p[1] as f32));
            }
        }
    }
    let mut inliers = Mat::default();
    let h = calib3d::find_homography(&image_pts, &top_pts, &mut inliers, 0, 3.0)?;
    if h.empty() {
        return Err(VisionError::InvalidInput(
            "workspace markers are degenerate: no homography".into(),
        ));
    }
    Ok(h)
}

/// Warps `image` into the top view with `homography` (image → top view), bilinear.
pub fn rectify(
    image: &Mat,
    homography: &Mat,
    geometry: &TopViewGeometry,
) -> Result<Mat, VisionError> {
    let mut top = Mat::default();
    imgproc::warp_perspective(
        image,
        &mut top,
        homography,
        Size::new(geometry.width, geometry.height),
        imgproc::INTER_LINEAR,
        BORDER_CONSTANT,
        Scalar::all(0.0),
    )?;
    Ok(top)
}

/// Maps points through a 3×3 homography (f64 matrix).
pub fn apply_homography(h: &Mat, points: &[[f64; 2]]) -> Result<Vec<[f64; 2]>, VisionError> {
    let mut m = [[0.0; 3]; 3];
    for (r, row) in m.iter_mut().enumerate() {
        for (c, slot) in row.iter_mut().enumerate() {
            *slot = *h.at_2d::<f64>(r as i32, c as i32)?;
        }
    }
    Ok(points
        .iter()
        .map(|p| {
            let w = m[2][0] * p[0] + m[2][1] * p[1] + m[2][2];
            [
                (m[0][0] * p[0] + m[0][1] * p[1] + m[0][2]) / w,
                (m[1][0] * p[0] + m[1][1] * p[1] + m[1][2]) / w,
            ]
        })
        .collect())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn marker_at(id: i32, corners: [[f64; 3]; 4], geometry: &TopViewGeometry) -> DetectedMarker {
        // A camera that sees the table exactly as the top view does.
        DetectedMarker {
            id,
            corners: corners.map(|w| geometry.to_pixel(w[0], w[1])),
        }
    }

    #[test]
    fn pixel_and_world_coordinates_invert_each_other() {
        let g = TopViewGeometry::of_workspace(&WorkspaceLayout::default(), 1600.0).unwrap();
        assert_eq!(g.width, 512);
        let w = g.to_world(10.25, 300.5);
        let p = g.to_pixel(w[0], w[1]);
        assert!((p[0] - 10.25).abs() < 1e-9 && (p[1] - 300.5).abs() < 1e-9);
        // The top-left pixel centre is half a pixel inside the workspace corner.
        let c = g.to_world(0.0, 0.0);
        assert!((c[0] - (0.34 + 0.5 / 1600.0)).abs() < 1e-12);
        assert!((c[1] - (0.16 - 0.5 / 1600.0)).abs() < 1e-12);
    }

    #[test]
    fn homography_from_exact_corners_is_the_identity_and_missing_markers_are_refused() {
        let layout = WorkspaceLayout::default();
        let g = TopViewGeometry::of_workspace(&layout, 1600.0).unwrap();
        let all: Vec<DetectedMarker> = layout
            .markers()
            .iter()
            .map(|p| marker_at(p.id, p.corners(), &g))
            .collect();
        let h = workspace_homography(&all, &layout, &g).unwrap();
        let q = apply_homography(&h, &[[123.0, 45.0]]).unwrap();
        assert!((q[0][0] - 123.0).abs() < 1e-6 && (q[0][1] - 45.0).abs() < 1e-6);

        let three = &all[..3];
        assert!(matches!(
            workspace_homography(three, &layout, &g),
            Err(VisionError::Occluded(m)) if m.contains('3')
        ));
        assert!(matches!(
            workspace_homography(&[], &layout, &g),
            Err(VisionError::MarkersNotFound(_))
        ));
        assert!(TopViewGeometry::of_workspace(&layout, 0.0).is_err());
    }
}
