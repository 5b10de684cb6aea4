//! `retract`: lift the tool straight up by a height with the retract DMP.

use nalgebra::Vector3;
use sous_engine::{
    Action, Capability, Category, NodeSpec, PortDecl, Status, TickContext, ValueType,
};

use super::{
    invalid, measured, or_fail, poll_motion, read_positive, read_tau, start_motion, tau_port,
    SkillContext,
};
use crate::generators::{DmpMotion, DmpMotionConfig};
use crate::robot::Robot;

/// What `retract` is to the registry: name, category, ports (with units and defaults)
/// and the robot it needs.
pub fn spec() -> NodeSpec {
    NodeSpec::new("retract", Category::Action, "Lifts the tool `height` metres along world z with the learned retract motion, keeping its orientation.")
        .port(PortDecl::input("height", ValueType::Float, "lift along world z, m").default(0.1).at_least(0.0))
        .port(tau_port())
        .port(PortDecl::input("stiffness", ValueType::Float, "translational stiffness of the arm's impedance during the lift, N/m (default: the skills' free-motion gains; a knife held in a kerf by its flanks' friction needs more)").optional().above(0.0))
        .needs(Capability::Robot)
}

/// Action `retract`: lifts the tool `height` m along world z with the learned retract motion,
/// keeping its orientation.
pub struct Retract {
    pub(crate) skills: SkillContext,
}

impl<W: Robot> Action<W> for Retract {
    fn on_start(&mut self, ctx: &mut TickContext<'_, W>) -> Status {
        or_fail(ctx, |ctx| {
            let height: f64 = ctx.input("height").map_err(invalid)?;
            let tau = read_tau(ctx)?;
            let mut gains = self.skills.base.gains;
            if ctx
                .input_opt::<f64>("stiffness")
                .map_err(invalid)?
                .is_some()
            {
                gains.translational = Vector3::repeat(read_positive(ctx, "stiffness")?);
            }
            let state = measured(ctx)?;
            let goal = state.tcp.translation.vector + Vector3::new(0.0, 0.0, height);
            let skill = self
                .skills
                .library
                .get("retract")
                .map_err(|e| format!("no_demo: {e}"))?;
            let config = DmpMotionConfig {
                tau,
                gains,
                ..self.skills.base
            };
            let motion = DmpMotion::new(skill, &state.tcp, goal, Some(state.tcp.rotation), config)
                .map_err(|e| format!("invalid_input: {e}"))?;
            Ok(start_motion(ctx, Box::new(motion)))
        })
    }

    fn on_running(&mut self, ctx: &mut TickContext<'_, W>) -> Status {
        poll_motion(ctx)
    }

    fn on_halted(&mut self, ctx: &mut TickContext<'_, W>) {
        ctx.world().withdraw();
    }
}
