//! `approach`: move to a pose, or to a clearance above a target, with the approach DMP.

use nalgebra::{UnitQuaternion, Vector3};
use sous_engine::{
    Action, Capability, Category, NodeSpec, PortDecl, Pose, Status, TickContext, Value, ValueType,
};

use super::{
    invalid, isometry, measured, or_fail, poll_motion, read_tau, start_motion, tau_port, vector,
    SkillContext,
};
use crate::demo::script::DemoScene;
use crate::dmp::model::quaternion_array;
use crate::generators::{DmpMotion, DmpMotionConfig};
use crate::robot::Robot;

/// What `approach` is to the registry: name, category, ports (with units and defaults)
/// and the robot it needs.
pub fn spec() -> NodeSpec {
    let home = DemoScene::default().home;
    let p = home.translation.vector;
    NodeSpec::new("approach", Category::Action, "Moves the tool to `to` (a pose, a point, or `home`), `height` metres above it, along the learned approach motion.")
        .port(PortDecl::input("to", ValueType::Any, "where to go: a pose, a point [x, y, z] (m, world frame), `home`, or a rolling stroke {start, end} (its start, with the pin across it)"))
        .port(PortDecl::input("height", ValueType::Float, "clearance above `to` along world z, m").default(0.0))
        .port(PortDecl::input("offset", ValueType::Vector3, "added to the point of `to`, m, world frame (probe points around a centroid)").default([0.0, 0.0, 0.0]))
        .port(PortDecl::input("home", ValueType::Pose, "the pose `home` stands for").default(Pose {
            position: [p.x, p.y, p.z],
            orientation: quaternion_array(&home.rotation),
        }))
        .port(tau_port())
        .needs(Capability::Robot)
}

/// Action `approach`: moves the tool to `to` (a pose, a point or `home`), `height` m above
/// it, along the DMP learned from the approach demonstration.
pub struct Approach {
    pub(crate) skills: SkillContext,
}

impl Approach {
    /// Starts the approach DMP from the measured pose to `goal` (m, world) and `orientation`.
    fn start<W: Robot>(
        &self,
        ctx: &mut TickContext<'_, W>,
        state: &crate::robot::RobotState,
        goal: Vector3<f64>,
        orientation: UnitQuaternion<f64>,
        config: DmpMotionConfig,
    ) -> Result<Status, String> {
        let skill = self
            .skills
            .library
            .get("approach")
            .map_err(|e| format!("no_demo: {e}"))?;
        let motion = DmpMotion::new(skill, &state.tcp, goal, Some(orientation), config)
            .map_err(|e| format!("invalid_input: {e}"))?;
        Ok(start_motion(ctx, Box::new(motion)))
    }
}

impl<W: Robot> Action<W> for Approach {
    fn on_start(&mut self, ctx: &mut TickContext<'_, W>) -> Status {
        or_fail(ctx, |ctx| {
            let to: Value = ctx.input("to").map_err(invalid)?;
            let height: f64 = ctx.input("height").map_err(invalid)?;
            let offset = vector(ctx.input::<[f64; 3]>("offset").map_err(invalid)?);
            let lift = offset + Vector3::new(0.0, 0.0, height);
            let tau = read_tau(ctx)?;
            let state = measured(ctx)?;
            if let Value::Map(_) = &to {
                // A stroke: its start, with the pin turned across it and set down on the
                // dough as firmly as it rolls.
                if let Ok((start, end)) = super::roll::stroke_ends(&to) {
                    let goal = start + lift;
                    let across = super::roll::pin_across(&start, &end, &state.tcp.rotation);
                    let config = super::roll::on_dough(&self.skills.base, tau);
                    return self.start(ctx, &state, goal, across, config);
                }
            }
            let target: Pose = match &to {
                Value::String(s) if s == "home" => ctx.input("home").map_err(invalid)?,
                Value::String(s) => {
                    return Err(format!(
                        "invalid_input: `to` is `{s}`: expected a pose, a point or `home`"
                    ))
                }
                v => match v
                    .coerce(ValueType::Vector3)
                    .unwrap_or_else(|| v.clone())
                    .coerce(ValueType::Pose)
                {
                    Some(Value::Pose(p)) => p,
                    _ => {
                        return Err(format!(
                            "invalid_input: `to` is {v}: expected a pose, a point or `home`"
                        ))
                    }
                },
            };
            // A bare point keeps the tool's orientation; a pose brings its own.
            let orientation = match to {
                Value::Vector3(_) | Value::List(_) => state.tcp.rotation,
                _ => isometry(&target).rotation,
            };
            let goal = vector(target.position) + lift;
            let config = DmpMotionConfig {
                tau,
                ..self.skills.base
            };
            self.start(ctx, &state, goal, orientation, config)
        })
    }

    fn on_running(&mut self, ctx: &mut TickContext<'_, W>) -> Status {
        poll_motion(ctx)
    }

    fn on_halted(&mut self, ctx: &mut TickContext<'_, W>) {
        ctx.world().withdraw();
    }
}
