//! sous-perception: the OpenCV pipeline that turns camera frames into facts for the tree
//! (marker poses, dough contour deviation, next stroke) and the vision nodes that use it.

#![warn(missing_docs)]

pub mod annotate;
pub mod camera;
pub mod deviation;
pub mod error;
pub mod frame_log;
pub mod frame_writer;
pub mod image;
pub mod item;
pub mod layout;
pub mod markers;
pub mod measure;
pub mod nodes;
pub mod pipeline;
pub mod pose;
pub mod rectify;
pub mod segment;
pub mod stroke;

pub use camera::{Camera, CameraError, Frame, Intrinsics};
pub use deviation::DoughDeviation;
pub use error::VisionError;
pub use frame_log::{FrameLog, FrameSelection};
pub use frame_writer::flush as flush_frames;
pub use layout::{MarkerPlacement, WorkspaceLayout};
pub use markers::{DetectedMarker, MarkerDetector};
pub use measure::{AxisExtent, DoughMeasurement, MEASURING_AXES};
pub use nodes::register;
pub use pipeline::{DoughObservation, VisionPipeline};
pub use rectify::TopViewGeometry;
pub use segment::{DoughSegmentation, SegmentationConfig};
pub use stroke::{DoughTarget, Stroke, StrokePlanner};
