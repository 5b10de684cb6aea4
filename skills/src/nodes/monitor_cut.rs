//! `monitor_cut`: runs beside a cutting skill, feeds the event monitor the robot state every
//! tick and writes the current cut event (`in_air`, `on_item`, `slicing`, `slipping`,
//! `on_board`, `through`) to the blackboard, where `cut_event` conditions read it.

use sous_engine::{
    Action, Capability, Category, NodeSpec, PortDecl, Status, TickContext, ValueType,
};

use super::{invalid, measured, or_fail};
use crate::events::{CutEvent, EventMonitor, EventMonitorConfig};
use crate::robot::Robot;

/// What `monitor_cut` is to the registry: name, category, ports (with units and defaults)
/// and the robot it needs.
pub fn spec() -> NodeSpec {
    let d = EventMonitorConfig::default();
    NodeSpec::new("monitor_cut", Category::Action, "Watches the knife from force and motion alone (seed 001 §5.3.2) and writes the current cut event to `event` whenever it changes; stays Running until halted (run it in a `parallel` beside the cut). It does not move the robot.")
        .port(PortDecl::output("event", ValueType::String, "current cut event: in_air | on_item | slicing | slipping | on_board | through").required())
        .port(PortDecl::input("contact_force", ValueType::Float, "force magnitude at which contact starts, N (raise it for a noisier sensor)").default(d.contact_force))
        .port(PortDecl::input("board_stiffness", ValueType::Float, "apparent contact stiffness above which the knife is on the board, N/m").default(d.board_stiffness))
        .needs(Capability::Robot)
}

/// The node: one monitor per activation, so every watched cut starts from the air.
#[derive(Default)]
pub struct MonitorCut {
    monitor: Option<EventMonitor>,
    /// The event last written, so the blackboard (and the trace) sees changes only.
    written: Option<CutEvent>,
}

impl MonitorCut {
    fn feed<W: Robot>(&mut self, ctx: &mut TickContext<'_, W>) -> Result<Status, String> {
        let state = measured(ctx)?;
        let Some(monitor) = self.monitor.as_mut() else {
            return Err("internal: monitor_cut ticked before it started".into());
        };
        let event = monitor.update(&state);
        if self.written != Some(event) {
            ctx.set_output("event", event.as_str()).map_err(invalid)?;
            self.written = Some(event);
        }
        Ok(Status::Running)
    }
}

impl<W: Robot> Action<W> for MonitorCut {
    fn on_start(&mut self, ctx: &mut TickContext<'_, W>) -> Status {
        or_fail(ctx, |ctx| {
            let config = EventMonitorConfig {
                contact_force: ctx.input("contact_force").map_err(invalid)?,
                board_stiffness: ctx.input("board_stiffness").map_err(invalid)?,
                ..EventMonitorConfig::default()
            };
            // The release threshold keeps its ratio to the contact threshold.
            let config = EventMonitorConfig {
                release_force: config.contact_force * 0.5,
                ..config
            };
            let monitor = EventMonitor::new(config).map_err(|e| format!("invalid_input: {e}"))?;
            self.monitor = Some(monitor);
            self.written = None;
            self.feed(ctx)
        })
    }

    fn on_running(&mut self, ctx: &mut TickContext<'_, W>) -> Status {
        or_fail(ctx, |ctx| self.feed(ctx))
    }

    /// Nothing to withdraw: the monitor only reads.
    fn on_halted(&mut self, _ctx: &mut TickContext<'_, W>) {
        self.monitor = None;
    }
}
