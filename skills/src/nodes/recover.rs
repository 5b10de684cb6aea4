//! `recover`: clears a safety stop so a tree can lift the tool away and go on, the way
//! libfranka's automatic error recovery follows a reflex. The limits stay enforced below the
//! tree; this only lets the arm move again once the stop's cause has gone.

use sous_engine::{
    Action, Capability, Category, NodeSpec, PortDecl, Status, TickContext, ValueType,
};

use super::{invalid, robot_failure};
use crate::robot::Robot;

/// What `recover` is to the registry: name, category, ports (with units and defaults)
/// and the robot it needs.
pub fn spec() -> NodeSpec {
    NodeSpec::new("recover", Category::Action, "Clears a safety stop once its cause has gone (the robot decides: the simulated cell waits for the contact force to fall below a fifth of its limit and the TCP to come to rest); succeeds at once when the arm is not stopped. Fails with the robot's reason after `timeout` seconds of refusals.")
        .port(PortDecl::input("timeout", ValueType::Float, "how long to keep asking, s").default(2.0))
        .needs(Capability::Robot)
}

/// Action `recover`: asks the robot to clear a safety stop every tick until it does or
/// `timeout` (s) has passed.
#[derive(Default)]
pub struct Recover {
    deadline: f64,
}

impl<W: Robot> Action<W> for Recover {
    fn on_start(&mut self, ctx: &mut TickContext<'_, W>) -> Status {
        let timeout: f64 = match ctx.input("timeout").map_err(invalid) {
            Ok(t) if t >= 0.0 => t,
            Ok(t) => return ctx.fail(format!("invalid_input: timeout {t} s is negative")),
            Err(e) => return ctx.fail(e),
        };
        self.deadline = ctx.time() + timeout;
        self.on_running(ctx)
    }

    fn on_running(&mut self, ctx: &mut TickContext<'_, W>) -> Status {
        match ctx.world().recover() {
            Ok(()) => Status::Success,
            Err(e) if ctx.time() >= self.deadline => ctx.fail(robot_failure(e)),
            Err(_) => Status::Running,
        }
    }
}
