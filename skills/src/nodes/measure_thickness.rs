//! `measure_thickness`: hybrid force/position probe (seed 003): descend along z pressing with
//! a small force until contact, and report thickness = height of the point that touched −
//! table height. The tool's shape and the F/T torque say which point touched (where along a
//! pin it rests).

use sous_engine::{
    Action, Capability, Category, NodeSpec, PortDecl, Status, TickContext, ValueType,
};

use super::reach_until_contact::{guarded_config, start_guarded};
use super::{invalid, or_fail, poll_motion};
use crate::generators::{GuardedMoveConfig, ProbeReading};
use crate::robot::Robot;

/// What `measure_thickness` is to the registry: name, category, ports (with units and defaults)
/// and the robot it needs.
pub fn spec() -> NodeSpec {
    NodeSpec::new("measure_thickness", Category::Action, "Descends along −z with a small pressing force until contact and writes thickness = height of the point that touched (located along a pin by the F/T torque) − `table_height`.")
        .port(PortDecl::input("table_height", ValueType::Float, "height of the surface the material lies on, m, world z").default(0.0))
        .port(PortDecl::input("force", ValueType::Float, "pressing force while descending, N").default(1.0))
        .port(PortDecl::input("speed", ValueType::Float, "m/s").default(0.01).above(0.0))
        .port(PortDecl::input("threshold", ValueType::Float, "contact force, N").default(1.0).above(0.0))
        .port(PortDecl::input("onset", ValueType::Float, "the reading is taken where the force began to rise above this, N (above the sensor's noise, below `threshold`): a pin sinks into dough between the two").default(0.15).above(0.0))
        .port(PortDecl::input("max_distance", ValueType::Float, "m").default(0.2))
        .port(PortDecl::output("thickness", ValueType::Float, "m"))
        .port(PortDecl::output("contact_height", ValueType::Float, "height of the point that touched, m, world z"))
        .port(PortDecl::output("point", ValueType::Vector3, "the point that touched: on a pin's lowest line where the torque puts it (the TCP for a robot that knows no tool shape), m, world"))
        .needs(Capability::Robot)
}

/// Action `measure_thickness`: a guarded descent along −z with a small press until contact;
/// writes `thickness` = contact height − `table_height`, `contact_height` and `point` (m,
/// world), where the point is where the tool touched, located from the contact pose and the
/// F/T reading ([`crate::tool::ToolShape::touch_point`]): a pin held a few tenths of a degree
/// off level rests on the sheet's crest somewhere along it, and its TCP height alone reads
/// that crest off by the tilt × the distance along the pin.
#[derive(Default)]
pub struct MeasureThickness {
    reading: ProbeReading,
    table_height: f64,
}

impl<W: Robot> Action<W> for MeasureThickness {
    fn on_start(&mut self, ctx: &mut TickContext<'_, W>) -> Status {
        or_fail(ctx, |ctx| {
            self.table_height = ctx.input("table_height").map_err(invalid)?;
            let force: f64 = ctx.input("force").map_err(invalid)?;
            if !(0.0..=20.0).contains(&force) {
                return Err(format!("invalid_input: force {force} N outside 0…20 N"));
            }
            let onset: f64 = ctx.input("onset").map_err(invalid)?;
            let config = GuardedMoveConfig {
                press: force,
                onset: Some(onset),
                ..guarded_config(ctx)?
            };
            if onset >= config.threshold {
                return Err(format!(
                    "invalid_input: onset {onset} N must be below threshold {} N",
                    config.threshold
                ));
            }
            start_guarded(ctx, config, &mut self.reading, "measure_thickness")
        })
    }

    fn on_running(&mut self, ctx: &mut TickContext<'_, W>) -> Status {
        let status = poll_motion(ctx);
        if status != Status::Success {
            return status;
        }
        let reading = self.reading.get();
        let (Some(pose), Some(wrench)) = (reading.contact, reading.contact_wrench) else {
            return ctx.fail("no_contact: the probe found no surface");
        };
        let point = match ctx.world().tool() {
            Some(tool) => tool.touch_point(&pose, &wrench),
            None => pose.translation.vector,
        };
        let written = ctx
            .set_output("thickness", point.z - self.table_height)
            .and_then(|_| ctx.set_output("contact_height", point.z))
            .and_then(|_| ctx.set_output("point", [point.x, point.y, point.z]));
        match written {
            Ok(()) => Status::Success,
            Err(e) => ctx.fail(invalid(e)),
        }
    }

    fn on_halted(&mut self, ctx: &mut TickContext<'_, W>) {
        ctx.world().withdraw();
    }
}
