//! `delay`: waits `seconds` of simulation time, then ticks its child and passes its status on
//! (BT.CPP v4 `Delay`, on the simulation clock).

use crate::blackboard::BuildCx;
use crate::def::NodeDef;
use crate::node::{Category, NodeSpec};
use crate::node_cx::Behavior;
use crate::node_cx::NodeCx;
use crate::nodes::decorator::{expect_child, seconds_param};
use crate::nodes::TIME_EPSILON;
use crate::ports::PortDecl;
use crate::status::Status;
use crate::value::ValueType;

pub(crate) fn spec() -> NodeSpec {
    NodeSpec::new(
        "delay",
        Category::Decorator,
        "Stays running for `seconds` of simulation time, then runs its child.",
    )
    .port(
        PortDecl::input(
            "seconds",
            ValueType::Float,
            "Delay in seconds of simulation time before the child is first ticked.",
        )
        .at_least(0.0),
    )
}

pub(crate) fn build<W>(def: &NodeDef, _: &mut BuildCx<'_>) -> Result<Box<dyn Behavior<W>>, String> {
    expect_child(def)?;
    Ok(Box::new(Delay {
        started: 0.0,
        seconds: 0.0,
    }))
}

struct Delay {
    /// Simulation time (s) of the first tick of this activation.
    started: f64,
    seconds: f64,
}

impl<W> Behavior<W> for Delay {
    fn tick(&mut self, cx: &mut NodeCx<'_, '_, W>) -> Status {
        if cx.prev == Status::Idle {
            self.started = cx.time();
            match seconds_param(cx) {
                Ok(seconds) => self.seconds = seconds,
                Err(reason) => return cx.fail(reason),
            }
        }
        if cx.time() - self.started < self.seconds - TIME_EPSILON {
            return Status::Running;
        }
        cx.tick_child(0)
    }
}
