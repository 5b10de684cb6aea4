//! `repeat_until_success`: like `retry`, but one attempt per tick: a failed attempt makes
//! the node Running and the child is re-run on the next tick, so the world advances between
//! attempts (the "roll until the dough is round" loop of the dough mission).

use crate::blackboard::BuildCx;
use crate::def::NodeDef;
use crate::node::{Category, NodeSpec};
use crate::node_cx::Behavior;
use crate::node_cx::NodeCx;
use crate::nodes::decorator::{count_param, expect_child};
use crate::ports::PortDecl;
use crate::status::Status;
use crate::value::ValueType;

pub(crate) fn spec() -> NodeSpec {
    NodeSpec::new(
        "repeat_until_success",
        Category::Decorator,
        "Re-runs a failing child on later ticks, one attempt per tick, until it succeeds; fails \
         after `max_attempts` failed attempts.",
    )
    .port(
        PortDecl::input(
            "max_attempts",
            ValueType::Int,
            "Attempts before giving up; -1 never gives up.",
        )
        .default(-1i64)
        .at_least(1.0)
        .or_exactly(-1.0),
    )
}

pub(crate) fn build<W>(def: &NodeDef, _: &mut BuildCx<'_>) -> Result<Box<dyn Behavior<W>>, String> {
    expect_child(def)?;
    Ok(Box::new(RepeatUntilSuccess {
        max_attempts: -1,
        failed: 0,
    }))
}

struct RepeatUntilSuccess {
    max_attempts: i64,
    failed: i64,
}

impl<W> Behavior<W> for RepeatUntilSuccess {
    fn tick(&mut self, cx: &mut NodeCx<'_, '_, W>) -> Status {
        if cx.prev == Status::Idle {
            self.failed = 0;
            match count_param(cx, "max_attempts", 1) {
                Ok(max) => self.max_attempts = max,
                Err(reason) => return cx.fail(reason),
            }
        }
        match cx.tick_child(0) {
            Status::Failure | Status::Idle => {
                self.failed += 1;
                if self.max_attempts != -1 && self.failed >= self.max_attempts {
                    return Status::Failure;
                }
                cx.halt_child(0);
                Status::Running
            }
            other => other,
        }
    }
}
