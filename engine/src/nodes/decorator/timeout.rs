//! `timeout`: fails and halts its child when it is still running `seconds` of simulation time
//! after it started (BT.CPP v4 `Timeout`, on the simulation clock instead of a timer thread).
//! The child is always ticked on the first tick; the deadline is checked before each later one.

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
        "timeout",
        Category::Decorator,
        "Fails, halting its child, when the child has not finished within `seconds` of \
         simulation time.",
    )
    .port(
        PortDecl::input(
            "seconds",
            ValueType::Float,
            "Time limit in seconds of simulation time.",
        )
        .at_least(0.0),
    )
}

pub(crate) fn build<W>(def: &NodeDef, _: &mut BuildCx<'_>) -> Result<Box<dyn Behavior<W>>, String> {
    expect_child(def)?;
    Ok(Box::new(Timeout {
        started: 0.0,
        seconds: 0.0,
    }))
}

struct Timeout {
    /// Simulation time (s) of the first tick of this activation.
    started: f64,
    seconds: f64,
}

impl<W> Behavior<W> for Timeout {
    fn tick(&mut self, cx: &mut NodeCx<'_, '_, W>) -> Status {
        if cx.prev == Status::Idle {
            self.started = cx.time();
            match seconds_param(cx) {
                Ok(seconds) => self.seconds = seconds,
                Err(reason) => return cx.fail(reason),
            }
        } else if cx.time() - self.started >= self.seconds - TIME_EPSILON {
            cx.halt_child(0);
            let seconds = self.seconds;
            return cx.fail(format!("timed out after {seconds} s"));
        }
        cx.tick_child(0)
    }
}
