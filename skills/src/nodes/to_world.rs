//! `to_world`: a pose given in a frame that moves (a cut planned on the cutting board) made a
//! world pose with where that frame is now (the board's marker seen again), so a plan made once
//! follows the board when it is moved.

use sous_engine::{Action, Category, NodeSpec, PortDecl, Pose, Status, TickContext, ValueType};

use super::{invalid, isometry, or_fail};
use crate::dmp::model::quaternion_array;

/// What `to_world` is to the registry: name, category, ports (with units and defaults).
pub fn spec() -> NodeSpec {
    NodeSpec::new("to_world", Category::Action, "Writes `world` = `frame` ∘ `pose`: `pose` given in the frame whose world pose is `frame` (e.g. a cut planned relative to the board's marker, and the marker's pose now).")
        .port(PortDecl::input("pose", ValueType::Pose, "the pose in the frame"))
        .port(PortDecl::input("frame", ValueType::Pose, "the frame's pose in the world"))
        .port(PortDecl::output("world", ValueType::Pose, "the pose in the world"))
}

/// Action `to_world`: writes `world` = `frame` ∘ `pose`, a pose given in another frame (e.g.
/// the board marker's) expressed in the world frame.
#[derive(Default)]
pub struct ToWorld;

impl<W> Action<W> for ToWorld {
    fn on_start(&mut self, ctx: &mut TickContext<'_, W>) -> Status {
        or_fail(ctx, |ctx| {
            let pose = isometry(&ctx.input::<Pose>("pose").map_err(invalid)?);
            let frame = isometry(&ctx.input::<Pose>("frame").map_err(invalid)?);
            let world = frame * pose;
            let p = world.translation.vector;
            ctx.set_output(
                "world",
                Pose {
                    position: [p.x, p.y, p.z],
                    orientation: quaternion_array(&world.rotation),
                },
            )
            .map_err(invalid)?;
            Ok(Status::Success)
        })
    }
}
