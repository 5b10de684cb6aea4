//! Why a vision step could not produce a fact. The reason codes (`markers_not_found`,
//! `occluded`, `no_dough`, …) are what vision nodes put in the trace when they fail.

use crate::camera::CameraError;

/// A vision step refused to answer. Refusing is the point: a frame that does not show what a
/// measurement needs gives one of these, never a number.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum VisionError {
    /// None of the markers the step needs were found in the frame.
    #[error("markers_not_found: {0}")]
    MarkersNotFound(String),
    /// Something covers what must be seen (a workspace marker, the dough outline).
    #[error("occluded: {0}")]
    Occluded(String),
    /// The rectified workspace shows no dough.
    #[error("no_dough: {0}")]
    NoDough(String),
    /// The dough already reaches the target along every direction: no stroke can help.
    #[error("no_deficit: {0}")]
    NoDeficit(String),
    /// Nothing on the board looks like a food item.
    #[error("no_item: {0}")]
    NoItem(String),
    /// The frame could not be had.
    #[error("camera: {0}")]
    Camera(#[from] CameraError),
    /// A parameter or an image that the step cannot work with.
    #[error("invalid_input: {0}")]
    InvalidInput(String),
    /// OpenCV reported an error (a bug or a broken frame, not a scene condition).
    #[error("opencv: {0}")]
    OpenCv(String),
}

impl VisionError {
    /// The short reason code (the text before the colon in the message).
    pub fn code(&self) -> &'static str {
        match self {
            VisionError::MarkersNotFound(_) => "markers_not_found",
            VisionError::Occluded(_) => "occluded",
            VisionError::NoDough(_) => "no_dough",
            VisionError::NoDeficit(_) => "no_deficit",
            VisionError::NoItem(_) => "no_item",
            VisionError::Camera(_) => "camera",
            VisionError::InvalidInput(_) => "invalid_input",
            VisionError::OpenCv(_) => "opencv",
        }
    }
}

impl From<opencv::Error> for VisionError {
    fn from(e: opencv::Error) -> Self {
        VisionError::OpenCv(e.to_string())
    }
}
