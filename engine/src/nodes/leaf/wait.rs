//! `wait`: stays Running for `seconds` of simulation time, then succeeds (BT.CPP v4 `Sleep`).

use crate::blackboard::BuildCx;
use crate::def::NodeDef;
use crate::node::{Category, NodeSpec};
use crate::node_cx::Behavior;
use crate::node_cx::NodeCx;
use crate::nodes::decorator::seconds_param;
use crate::nodes::{expect_children, TIME_EPSILON};
use crate::ports::PortDecl;
use crate::status::Status;
use crate::value::ValueType;

pub(crate) fn spec() -> NodeSpec {
    NodeSpec::new(
        "wait",
        Category::Action,
        "Runs for `seconds` of simulation time, then succeeds.",
    )
    .port(
        PortDecl::input(
            "seconds",
            ValueType::Float,
            "Duration in seconds of simulation time.",
        )
        .at_least(0.0),
    )
}

pub(crate) fn build<W>(def: &NodeDef, _: &mut BuildCx<'_>) -> Result<Box<dyn Behavior<W>>, String> {
    expect_children(def, 0, 0)?;
    Ok(Box::new(Wait { until: 0.0 }))
}

struct Wait {
    /// Simulation time (s) at which the wait is over.
    until: f64,
}

impl<W> Behavior<W> for Wait {
    fn tick(&mut self, cx: &mut NodeCx<'_, '_, W>) -> Status {
        if cx.prev == Status::Idle {
            match seconds_param(cx) {
                Ok(seconds) => self.until = cx.time() + seconds,
                Err(reason) => return cx.fail(reason),
            }
        }
        if cx.time() >= self.until - TIME_EPSILON {
            Status::Success
        } else {
            Status::Running
        }
    }
}
