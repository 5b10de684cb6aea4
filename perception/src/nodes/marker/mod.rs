//! Shared by the marker nodes (`marker_visible`, `marker_pose`, `board_moved`): reading the
//! `id` port and locating a marker in the world on a fresh frame.

use sous_engine::{Pose, TickContext};

use crate::annotate::Annotation;
use crate::camera::Camera;
use crate::error::VisionError;
use crate::nodes::{capture, record};
use crate::pipeline::VisionPipeline;
use crate::pose::to_pose;

mod board_moved;
mod marker_pose;
mod marker_visible;

pub use board_moved::BoardMoved;
pub use marker_pose::MarkerPose;
pub use marker_visible::MarkerVisible;

fn marker_id<W>(ctx: &TickContext<'_, W>) -> Result<i32, String> {
    let id = ctx.input::<i64>("id").map_err(|e| e.to_string())?;
    i32::try_from(id).map_err(|_| format!("marker id {id} is out of range"))
}

/// Detects markers on a fresh frame and locates marker `id` in the world; the frame is saved
/// (raw and annotated) when `keep` says so of the result.
fn locate<W: Camera>(
    ctx: &mut TickContext<'_, W>,
    pipeline: &VisionPipeline,
    id: i32,
    side: Option<f64>,
    level: bool,
    keep: impl FnOnce(&Result<Pose, VisionError>) -> bool,
) -> Result<Pose, VisionError> {
    let frame = capture(ctx)?;
    let layout = ctx.world().workspace();
    let markers = pipeline.detect(&frame.image)?;
    let pose = pipeline
        .marker_pose(&markers, id, side, level, &layout, &frame.intrinsics)
        .map(|iso| to_pose(&iso));
    let line = match &pose {
        Ok(p) => format!(
            "marker {id} at [{:.4}, {:.4}, {:.4}] m",
            p.position[0], p.position[1], p.position[2]
        ),
        Err(e) => e.to_string(),
    };
    if keep(&pose) {
        record(
            ctx,
            &frame,
            &Annotation {
                markers: &markers,
                lines: vec![line],
                ..Annotation::default()
            },
        )?;
    }
    pose
}
