//! The whole dough pipeline on one frame (detect → rectify → segment → measure), and the
//! board-marker pose, with the detector and settings kept between frames.

use nalgebra::Isometry3;
use opencv::core::Mat;
use opencv::prelude::*;

use crate::camera::Intrinsics;
use crate::error::VisionError;
use crate::layout::WorkspaceLayout;
use crate::markers::{DetectedMarker, MarkerDetector};
use crate::measure::{measure_dough, DoughMeasurement, MEASURING_AXES};
use crate::pose::{level_marker_in_world, marker_in_world};
use crate::rectify::{rectify, workspace_homography, TopViewGeometry};
use crate::segment::{segment_dough, SegmentationConfig};

/// What one frame says about the dough, with the intermediate images for annotation.
pub struct DoughObservation {
    /// Image → top-view homography.
    pub homography: Mat,
    /// Where the top view lies in the world.
    pub geometry: TopViewGeometry,
    /// The rectified, metric top view of the workspace (BGR).
    pub top_view: Mat,
    /// The dough's footprint measured in the top view (world frame, m).
    pub measurement: DoughMeasurement,
}

/// The vision pipeline's settings and its marker detector.
pub struct VisionPipeline {
    /// ArUco detector, built once and reused for every frame.
    pub detector: MarkerDetector,
    /// Scale of the rectified top view (px/m).
    pub px_per_m: f64,
    /// How dough is told from the table in the top view.
    pub segmentation: SegmentationConfig,
    /// Number of measuring axes through the centroid (2 is seed 003's Fig. 4).
    pub axis_count: usize,
}

impl VisionPipeline {
    /// 1000 px/m top view, default segmentation, [`MEASURING_AXES`] measuring axes.
    pub fn new() -> Result<Self, VisionError> {
        Ok(VisionPipeline {
            detector: MarkerDetector::new()?,
            px_per_m: 1000.0,
            segmentation: SegmentationConfig::default(),
            axis_count: MEASURING_AXES,
        })
    }

    /// All markers in the frame.
    pub fn detect(&self, image: &Mat) -> Result<Vec<DetectedMarker>, VisionError> {
        self.detector.detect(image)
    }

    /// Measures the dough in `image` given the markers already detected in it.
    pub fn observe_dough(
        &self,
        image: &Mat,
        markers: &[DetectedMarker],
        layout: &WorkspaceLayout,
    ) -> Result<DoughObservation, VisionError> {
        let geometry = TopViewGeometry::of_workspace(layout, self.px_per_m)?;
        let homography = workspace_homography(markers, layout, &geometry)?;
        let top_view = rectify(image, &homography, &geometry)?;
        let segmentation = segment_dough(&top_view, &self.segmentation)?;
        let measurement = measure_dough(&segmentation, &geometry, self.axis_count)?;
        Ok(DoughObservation {
            homography,
            geometry,
            top_view,
            measurement,
        })
    }

    /// Detects markers and measures the dough: the whole pipeline on one frame.
    pub fn measure(
        &self,
        image: &Mat,
        layout: &WorkspaceLayout,
    ) -> Result<DoughObservation, VisionError> {
        let markers = self.detect(image)?;
        self.observe_dough(image, &markers, layout)
    }

    /// Pose in the world of marker `id` (its side from the layout unless given); with
    /// `level`, of a marker known to lie level (see [`level_marker_in_world`]).
    pub fn marker_pose(
        &self,
        markers: &[DetectedMarker],
        id: i32,
        side: Option<f64>,
        level: bool,
        layout: &WorkspaceLayout,
        intrinsics: &Intrinsics,
    ) -> Result<Isometry3<f64>, VisionError> {
        let side = side.or_else(|| layout.marker_side_of(id)).ok_or_else(|| {
            VisionError::InvalidInput(format!(
                "marker {id} is not in the workspace layout: give its side"
            ))
        })?;
        if intrinsics.width == 0 || intrinsics.height == 0 {
            return Err(VisionError::InvalidInput(
                "intrinsics of a 0-pixel image".into(),
            ));
        }
        if level {
            level_marker_in_world(markers, id, side, layout, intrinsics)
        } else {
            marker_in_world(markers, id, side, layout, intrinsics)
        }
    }
}

/// Checks that a frame's image matches its intrinsics (a driver bug otherwise).
pub fn check_frame(image: &Mat, intrinsics: &Intrinsics) -> Result<(), VisionError> {
    if image.cols() as u32 != intrinsics.width || image.rows() as u32 != intrinsics.height {
        return Err(VisionError::InvalidInput(format!(
            "frame is {}×{} but its intrinsics say {}×{}",
            image.cols(),
            image.rows(),
            intrinsics.width,
            intrinsics.height
        )));
    }
    // A frame without a single lit pixel is the camera's fault (exposure, cable), not a
    // table without markers: no scene the camera looks at is black.
    let (mut lo, mut hi) = (0.0, 0.0);
    opencv::core::min_max_loc(
        image,
        Some(&mut lo),
        Some(&mut hi),
        None,
        None,
        &opencv::core::no_array(),
    )?;
    if hi < BLANK_LEVEL {
        return Err(VisionError::Camera(crate::camera::CameraError::Failed(
            format!("blank_frame: no pixel brighter than {hi} of 255"),
        )));
    }
    Ok(())
}

/// The brightest pixel of a frame below which it is blank (of 255).
const BLANK_LEVEL: f64 = 8.0;
