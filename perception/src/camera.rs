//! The camera as perception sees it: a colour frame with the intrinsics it was taken with,
//! the known workspace layout it looks at, and which frames for people it saves where.
//! The simulated cell renders one; a real camera driver later implements the same trait.

use opencv::core::Mat;

use crate::frame_log::FrameLog;
use crate::layout::WorkspaceLayout;

/// Pinhole intrinsics in pixels, plus distortion (k1, k2, p1, p2, k3; zero for the simulator).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Intrinsics {
    /// Focal length along image x (columns), px.
    pub fx: f64,
    /// Focal length along image y (rows), px.
    pub fy: f64,
    /// Principal point, column (px; pixel centres at integers).
    pub cx: f64,
    /// Principal point, row (px).
    pub cy: f64,
    /// Image width, px.
    pub width: u32,
    /// Image height, px.
    pub height: u32,
    /// OpenCV distortion coefficients in the order k1, k2, p1, p2, k3.
    pub distortion: [f64; 5],
}

/// One captured image (BGR, 8 bits per channel) and the time it was taken (s).
pub struct Frame {
    /// The picture, `CV_8UC3` in BGR order.
    pub image: Mat,
    /// The intrinsics `image` was taken with.
    pub intrinsics: Intrinsics,
    /// Capture time, s (simulation time in the simulated cell); two captures at one time
    /// are one frame to a [`FrameLog`].
    pub time: f64,
    /// A motion was under way when the frame was taken (the arm executing a command, not
    /// holding still); false when the camera cannot tell.
    pub in_motion: bool,
}

/// Why no frame could be had.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum CameraError {
    /// This world has no camera (a mock world, or a case not run with `world: sim`).
    #[error(
        "no camera in this world: mock the node in the test, or run the case with `world: sim`"
    )]
    Unavailable,
    /// A camera exists but gave no frame (a render error, an injected fault such as
    /// `dropped_frame`); the message says why.
    #[error("camera failed: {0}")]
    Failed(String),
}

/// A source of frames.
pub trait Camera {
    /// Takes one frame now.
    fn capture(&mut self) -> Result<Frame, CameraError>;

    /// Where the workspace markers and the board marker are (world frame, m).
    fn workspace(&self) -> WorkspaceLayout {
        WorkspaceLayout::default()
    }

    /// Where vision nodes save the frames they use, each as it was taken and annotated;
    /// `None` saves nothing.
    fn frame_log(&mut self) -> Option<&mut FrameLog> {
        None
    }
}
