//! `board_moved`: has the board's marker left its reference pose.

use sous_engine::{
    Action, Capability, Category, NodeSpec, PortDecl, Pose, Status, TickContext, ValueType,
};

use super::locate;
use crate::camera::Camera;
use crate::error::VisionError;
use crate::nodes::pipeline;
use crate::pipeline::VisionPipeline;
use crate::pose::pose_difference;

/// Condition: the board's marker is further than a threshold from its reference pose.
pub struct BoardMoved {
    pipeline: VisionPipeline,
    /// What the last saved frame showed: a watcher polled every half second saves a frame
    /// only when that changes (moved, still, or why the board could not be read), not 400
    /// frames (180 MB, two thirds of the slicing mission's wall time) of a still board.
    shown: Option<Shown>,
}

/// The outcome of a look, as far as saving its frame goes.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Shown {
    Moved(bool),
    Unreadable(std::mem::Discriminant<VisionError>),
}

impl BoardMoved {
    /// The node with its own [`VisionPipeline`]; fails when OpenCV cannot build the marker
    /// detector.
    pub fn new() -> Result<Self, VisionError> {
        Ok(BoardMoved {
            pipeline: pipeline()?,
            shown: None,
        })
    }

    /// What `board_moved` is to the registry: name, category, ports (with units and defaults)
    /// and the camera it needs.
    pub fn spec() -> NodeSpec {
        NodeSpec::new(
            "board_moved",
            Category::Condition,
            "Succeeds when the board marker is more than `threshold` (m) or \
             `angle_threshold` (rad) from `reference`; fails when it has not moved, and \
             fails with markers_not_found when the board cannot be seen.",
        )
        .port(PortDecl::input(
            "reference",
            ValueType::Pose,
            "where the board marker was (e.g. from marker_pose)",
        ))
        .port(
            PortDecl::input(
                "threshold",
                ValueType::Float,
                "distance that counts as moved, m",
            )
            .default(0.005),
        )
        .port(
            PortDecl::input(
                "angle_threshold",
                ValueType::Float,
                "rotation that counts as moved, rad",
            )
            .default(2f64.to_radians()),
        )
        .port(
            PortDecl::input(
                "level",
                ValueType::Bool,
                "read the marker as lying level, as `marker_pose` does (compare with a \
                 reference read the same way)",
            )
            .default(false),
        )
        .port(
            PortDecl::input(
                "id",
                ValueType::Int,
                "board marker id (default: the layout's)",
            )
            .optional(),
        )
        .port(PortDecl::output(
            "pose",
            ValueType::Pose,
            "the board marker's pose now",
        ))
        .needs(Capability::Camera)
    }

    fn check<W: Camera>(
        &mut self,
        ctx: &mut TickContext<'_, W>,
    ) -> Result<(bool, Pose, f64, f64), String> {
        let s = |e: sous_engine::PortError| e.to_string();
        let reference = ctx.input::<Pose>("reference").map_err(s)?;
        let threshold = ctx.input::<f64>("threshold").map_err(s)?;
        let angle_threshold = ctx.input::<f64>("angle_threshold").map_err(s)?;
        let id = match ctx.input_opt::<i64>("id").map_err(s)? {
            Some(id) => i32::try_from(id).map_err(|_| format!("marker id {id} is out of range"))?,
            None => ctx.world().workspace().board_marker_id,
        };
        let level = ctx.input::<bool>("level").map_err(s)?;
        let moved = |now: &Pose| {
            let (d, angle) = pose_difference(now, &reference);
            (d > threshold || angle > angle_threshold, d, angle)
        };
        let shown = &mut self.shown;
        let now = locate(ctx, &self.pipeline, id, None, level, |result| {
            let outcome = match result {
                Ok(now) => match level_read(now, &reference, level) {
                    Ok(()) => Shown::Moved(moved(now).0),
                    Err(e) => Shown::Unreadable(std::mem::discriminant(&e)),
                },
                Err(e) => Shown::Unreadable(std::mem::discriminant(e)),
            };
            shown.replace(outcome) != Some(outcome)
        })
        .map_err(|e| e.to_string())?;
        level_read(&now, &reference, level).map_err(|e| e.to_string())?;
        let (is_moved, d, angle) = moved(&now);
        Ok((is_moved, now, d, angle))
    }
}

/// Largest height difference between two level reads of a board that lies on the table, m:
/// a board slides, it does not sink, so a read this far off the reference's height came
/// from a partly hidden marker whose corners passed the squareness check (its height is
/// where a wrong side length shows first: 1 % of side is 1 cm). Clean reads of a still
/// board differ by 0.5 mm in height; a blade over the marker's edge read 7.8 mm low and
/// 1.3 mm aside at 0.9 % off square (potato, seed 11, t = 95.8 s).
const LEVEL_HEIGHT_TOLERANCE: f64 = 0.003;

/// A level read of the board marker at `now` is a clean one, compared with `reference`.
fn level_read(now: &Pose, reference: &Pose, level: bool) -> Result<(), VisionError> {
    let dz = now.position[2] - reference.position[2];
    if level && dz.abs() > LEVEL_HEIGHT_TOLERANCE {
        return Err(VisionError::MarkersNotFound(format!(
            "the board marker reads {:.1} mm {} its reference: partly hidden",
            dz.abs() * 1e3,
            if dz < 0.0 { "below" } else { "above" }
        )));
    }
    Ok(())
}

impl<W: Camera> Action<W> for BoardMoved {
    fn on_start(&mut self, ctx: &mut TickContext<'_, W>) -> Status {
        match self.check(ctx) {
            Ok((moved, now, d, angle)) => {
                if let Err(e) = ctx.set_output("pose", now) {
                    return ctx.fail(e.to_string());
                }
                if moved {
                    Status::Success
                } else {
                    ctx.fail(format!(
                        "not_moved: {:.1} mm, {:.2}° from the reference",
                        d * 1e3,
                        angle.to_degrees()
                    ))
                }
            }
            Err(reason) => ctx.fail(reason),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn at(z: f64) -> Pose {
        Pose {
            position: [0.6, 0.0, z],
            orientation: [1.0, 0.0, 0.0, 0.0],
        }
    }

    #[test]
    fn a_level_read_off_the_boards_height_is_a_hidden_marker_not_a_slide() {
        let reference = at(0.020);
        assert!(level_read(&at(0.0215), &reference, true).is_ok());
        let e = level_read(&at(0.0122), &reference, true).expect_err("7.8 mm low");
        assert!(matches!(e, VisionError::MarkersNotFound(_)), "{e}");
        assert!(e.to_string().contains("7.8 mm below"), "{e}");
        // Read in 3-D, a marker may lie at any height.
        assert!(level_read(&at(0.0122), &reference, false).is_ok());
    }
}
