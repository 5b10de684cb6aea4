//! `reach_until_contact`: a guarded move along a direction until the contact force crosses a
//! threshold; writes where contact happened.

use sous_engine::{
    Action, Capability, Category, NodeSpec, PortDecl, Status, TickContext, ValueType,
};

use super::{invalid, measured, or_fail, poll_motion, start_motion, vector};
use crate::generators::{GuardedMove, GuardedMoveConfig, ProbeReading};
use crate::robot::Robot;

/// What `reach_until_contact` is to the registry: name, category, ports (with units and defaults)
/// and the robot it needs.
pub fn spec() -> NodeSpec {
    NodeSpec::new("reach_until_contact", Category::Action, "Moves along `direction` at `speed` until the resisting force exceeds `threshold`; fails with `no_contact` after `max_distance`.")
        .port(PortDecl::input("direction", ValueType::Vector3, "direction of motion, world frame (normalised)").default([0.0, 0.0, -1.0]))
        .port(PortDecl::input("speed", ValueType::Float, "m/s").default(0.01).above(0.0))
        .port(PortDecl::input("threshold", ValueType::Float, "contact force, N").default(1.0).above(0.0))
        .port(PortDecl::input("max_distance", ValueType::Float, "m").default(0.2))
        .port(PortDecl::output("contact", ValueType::Vector3, "TCP position at contact, m, world frame"))
        .needs(Capability::Robot)
}

/// Action `reach_until_contact`: a guarded move along `direction` at `speed` (m/s) until the
/// resisting force exceeds `threshold` (N); fails with `no_contact` after `max_distance` (m).
#[derive(Default)]
pub struct ReachUntilContact {
    reading: ProbeReading,
}

/// Reads the common guarded-move ports (`speed`, `threshold`, `max_distance`).
pub(crate) fn guarded_config<W>(ctx: &TickContext<'_, W>) -> Result<GuardedMoveConfig, String> {
    let config = GuardedMoveConfig {
        speed: ctx.input("speed").map_err(invalid)?,
        threshold: ctx.input("threshold").map_err(invalid)?,
        max_distance: ctx.input("max_distance").map_err(invalid)?,
        ..GuardedMoveConfig::default()
    };
    if !(config.speed > 0.0 && config.speed <= 0.25) {
        return Err(format!(
            "invalid_input: speed {} m/s outside (0, 0.25]",
            config.speed
        ));
    }
    if !(config.threshold > 0.0 && config.max_distance > 0.0) {
        return Err("invalid_input: threshold and max_distance must be > 0".into());
    }
    Ok(config)
}

/// Starts a guarded move from the measured pose with `config`, its outcome going to a fresh
/// `reading` (the three guarded nodes share this).
pub(crate) fn start_guarded<W: Robot>(
    ctx: &mut TickContext<'_, W>,
    config: GuardedMoveConfig,
    reading: &mut ProbeReading,
    name: &'static str,
) -> Result<Status, String> {
    let state = measured(ctx)?;
    *reading = ProbeReading::default();
    let motion = GuardedMove::new(state.tcp, config, reading.clone(), name);
    Ok(start_motion(ctx, Box::new(motion)))
}

impl<W: Robot> Action<W> for ReachUntilContact {
    fn on_start(&mut self, ctx: &mut TickContext<'_, W>) -> Status {
        or_fail(ctx, |ctx| {
            let config = GuardedMoveConfig {
                direction: vector(ctx.input("direction").map_err(invalid)?),
                ..guarded_config(ctx)?
            };
            if config.direction.norm() < 1e-9 {
                return Err("invalid_input: direction is zero".into());
            }
            start_guarded(ctx, config, &mut self.reading, "reach_until_contact")
        })
    }

    fn on_running(&mut self, ctx: &mut TickContext<'_, W>) -> Status {
        let status = poll_motion(ctx);
        if status == Status::Success {
            if let Some(pose) = self.reading.get().contact {
                let c = pose.translation.vector;
                if let Err(e) = ctx.set_output("contact", [c.x, c.y, c.z]) {
                    return ctx.fail(invalid(e));
                }
            }
        }
        status
    }

    fn on_halted(&mut self, ctx: &mut TickContext<'_, W>) {
        ctx.world().withdraw();
    }
}
