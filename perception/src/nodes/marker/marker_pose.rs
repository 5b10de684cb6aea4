//! `marker_pose`: the pose of marker `id` in the world.

use sous_engine::{
    Action, Capability, Category, NodeSpec, PortDecl, Pose, Status, TickContext, ValueType,
};

use super::{locate, marker_id};
use crate::camera::Camera;
use crate::error::VisionError;
use crate::nodes::pipeline;
use crate::pipeline::VisionPipeline;
use crate::pose::pose_difference;

/// Action: writes the world pose of marker `id` (solvePnP IPPE_SQUARE on its corners, the
/// camera located by the workspace markers).
pub struct MarkerPose {
    pipeline: VisionPipeline,
}

impl MarkerPose {
    /// The node with its own [`VisionPipeline`]; fails when OpenCV cannot build the marker
    /// detector.
    pub fn new() -> Result<Self, VisionError> {
        Ok(MarkerPose {
            pipeline: pipeline()?,
        })
    }

    /// What `marker_pose` is to the registry: name, category, ports (with units and defaults)
    /// and the camera it needs.
    pub fn spec() -> NodeSpec {
        NodeSpec::new(
            "marker_pose",
            Category::Action,
            "Locates ArUco marker `id` in the world (position m, quaternion [w, x, y, z]; z out \
             of the marker) from one camera frame.",
        )
        .port(PortDecl::input("id", ValueType::Int, "marker id"))
        .port(
            PortDecl::input(
                "side",
                ValueType::Float,
                "marker side, m (default: from the workspace layout)",
            )
            .optional(),
        )
        .port(
            PortDecl::input(
                "level",
                ValueType::Bool,
                "the marker lies level (face up on a horizontal surface): read its height \
                 and heading under that constraint, with no roll or pitch",
            )
            .default(false),
        )
        .port(
            PortDecl::input(
                "hold",
                ValueType::Pose,
                "a pose read before: kept as the output while the marker is within \
                 `hold_within` of it, so frame-to-frame noise is not taken for a move",
            )
            .optional(),
        )
        .port(
            PortDecl::input(
                "hold_within",
                ValueType::Float,
                "how far (m, and 1°) a read may be from `hold` and still count as noise",
            )
            .default(HOLD_WITHIN),
        )
        .port(PortDecl::output(
            "pose",
            ValueType::Pose,
            "the marker's pose in the world",
        ))
        .needs(Capability::Camera)
    }
}

/// Default of `hold_within`, m: about ten times the board marker's read-to-read scatter on the
/// slicing cell read level (0.25 mm across, 0.5 mm in height between frames of a still board,
/// each with its own pixel noise), a tenth of the smallest move seed 000 gives a board (3 cm).
/// Held, slices came within 0.07 mm of their target; re-read at every cut, within 0.3 mm.
const HOLD_WITHIN: f64 = 0.003;

/// Rotation within which a read still counts as the held pose, rad.
const HOLD_ANGLE: f64 = 1.0 * std::f64::consts::PI / 180.0;

impl<W: Camera> Action<W> for MarkerPose {
    fn on_start(&mut self, ctx: &mut TickContext<'_, W>) -> Status {
        let inputs = marker_id(ctx).and_then(|id| {
            Ok((
                id,
                ctx.input_opt::<f64>("side").map_err(|e| e.to_string())?,
                ctx.input_opt::<bool>("level")
                    .map_err(|e| e.to_string())?
                    .unwrap_or(false),
            ))
        });
        let (id, side, level) = match inputs {
            Ok(v) => v,
            Err(e) => return ctx.fail(e),
        };
        let held = ctx.input_opt::<Pose>("hold").and_then(|h| {
            Ok((
                h,
                ctx.input_opt::<f64>("hold_within")?.unwrap_or(HOLD_WITHIN),
            ))
        });
        let (hold, within) = match held {
            Ok(v) => v,
            Err(e) => return ctx.fail(e.to_string()),
        };
        let located =
            locate(ctx, &self.pipeline, id, side, level, |_| true).map(|now| match hold {
                Some(h) => {
                    let (d, angle) = pose_difference(&now, &h);
                    if d <= within && angle <= HOLD_ANGLE {
                        h
                    } else {
                        now
                    }
                }
                None => now,
            });
        match located {
            Ok(pose) => match ctx.set_output("pose", pose) {
                Ok(()) => Status::Success,
                Err(e) => ctx.fail(e.to_string()),
            },
            Err(e) => ctx.fail(e.to_string()),
        }
    }
}
