//! Marker nodes: `marker_visible` (is marker `id` in view), `marker_pose` (its pose in the
//! world) and `board_moved` (has the board's marker left its reference pose).

use sous_engine::{
    Action, Capability, Category, NodeSpec, PortDecl, Pose, Status, TickContext, ValueType,
};

use super::{capture, pipeline, record};
use crate::annotate::Annotation;
use crate::camera::Camera;
use crate::error::VisionError;
use crate::markers::find_marker;
use crate::pipeline::VisionPipeline;
use crate::pose::{pose_difference, to_pose};

fn marker_id<W>(ctx: &TickContext<'_, W>) -> Result<i32, String> {
    let id = ctx.input::<i64>("id").map_err(|e| e.to_string())?;
    i32::try_from(id).map_err(|_| format!("marker id {id} is out of range"))
}

/// Detects markers on a fresh frame and locates marker `id` in the world.
fn locate<W: Camera>(
    ctx: &mut TickContext<'_, W>,
    pipeline: &VisionPipeline,
    id: i32,
    side: Option<f64>,
    level: bool,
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
    record(
        ctx,
        &frame,
        &Annotation {
            markers: &markers,
            lines: vec![line],
            ..Annotation::default()
        },
    )?;
    pose
}

/// Condition: marker `id` is in view.
pub struct MarkerVisible {
    pipeline: VisionPipeline,
}

impl MarkerVisible {
    pub fn new() -> Result<Self, VisionError> {
        Ok(MarkerVisible {
            pipeline: pipeline()?,
        })
    }

    pub fn spec() -> NodeSpec {
        NodeSpec::new(
            "marker_visible",
            Category::Condition,
            "Succeeds when ArUco marker `id` (DICT_4X4_50) is detected in a camera frame.",
        )
        .port(PortDecl::input("id", ValueType::Int, "marker id"))
        .needs(Capability::Camera)
    }
}

impl<W: Camera> Action<W> for MarkerVisible {
    fn on_start(&mut self, ctx: &mut TickContext<'_, W>) -> Status {
        let id = match marker_id(ctx) {
            Ok(id) => id,
            Err(e) => return ctx.fail(e),
        };
        let seen = capture(ctx).and_then(|frame| {
            let markers = self.pipeline.detect(&frame.image)?;
            let visible = find_marker(&markers, id).is_some();
            record(
                ctx,
                &frame,
                &Annotation {
                    markers: &markers,
                    lines: vec![format!("marker {id} visible: {visible}")],
                    ..Annotation::default()
                },
            )?;
            Ok(visible)
        });
        match seen {
            Ok(true) => Status::Success,
            Ok(false) => ctx.fail(format!("markers_not_found: marker {id} is not visible")),
            Err(e) => ctx.fail(e.to_string()),
        }
    }
}

/// Action: writes the world pose of marker `id` (solvePnP IPPE_SQUARE on its corners, the
/// camera located by the workspace markers).
pub struct MarkerPose {
    pipeline: VisionPipeline,
}

impl MarkerPose {
    pub fn new() -> Result<Self, VisionError> {
        Ok(MarkerPose {
            pipeline: pipeline()?,
        })
    }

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
        let located = locate(ctx, &self.pipeline, id, side, level).map(|now| match hold {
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

/// Condition: the board's marker is further than a threshold from its reference pose.
pub struct BoardMoved {
    pipeline: VisionPipeline,
}

impl BoardMoved {
    pub fn new() -> Result<Self, VisionError> {
        Ok(BoardMoved {
            pipeline: pipeline()?,
        })
    }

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
        &self,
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
        let now = locate(ctx, &self.pipeline, id, None, false).map_err(|e| e.to_string())?;
        let (d, angle) = pose_difference(&now, &reference);
        Ok((d > threshold || angle > angle_threshold, now, d, angle))
    }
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
