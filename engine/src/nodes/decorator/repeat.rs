//! `repeat`: runs its child `count` times while it succeeds (BT.CPP v4 `Repeat`). As in
//! BT.CPP, a child that succeeds synchronously is repeated within the same tick. Where we
//! differ: with `count: -1` (forever) each repetition waits for the next tick, so that a
//! synchronous child cannot hang the tree.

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
        "repeat",
        Category::Decorator,
        "Runs its child `count` times; fails as soon as the child fails, succeeds after the \
         last successful run.",
    )
    .port(
        PortDecl::input(
            "count",
            ValueType::Int,
            "Number of successful runs; -1 repeats forever.",
        )
        .at_least(0.0)
        .or_exactly(-1.0),
    )
}

pub(crate) fn build<W>(def: &NodeDef, _: &mut BuildCx<'_>) -> Result<Box<dyn Behavior<W>>, String> {
    expect_child(def)?;
    Ok(Box::new(Repeat { count: 0, done: 0 }))
}

struct Repeat {
    count: i64,
    done: i64,
}

impl<W> Behavior<W> for Repeat {
    fn tick(&mut self, cx: &mut NodeCx<'_, '_, W>) -> Status {
        if cx.prev == Status::Idle {
            self.done = 0;
            match count_param(cx, "count", 0) {
                Ok(count) => self.count = count,
                Err(reason) => return cx.fail(reason),
            }
        }
        let forever = self.count == -1;
        while forever || self.done < self.count {
            match cx.tick_child(0) {
                Status::Success => {
                    self.done += 1;
                    cx.halt_child(0);
                    if forever {
                        return Status::Running;
                    }
                }
                other => return other,
            }
        }
        Status::Success
    }
}
