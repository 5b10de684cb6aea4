//! `retry`: re-runs a failing child up to `attempts` times (BT.CPP v4 `RetryUntilSuccessful`).
//! As in BT.CPP, a child that fails synchronously is retried within the same tick. Where we
//! differ: with `attempts: -1` (forever) each retry waits for the next tick, because looping
//! forever inside one tick on a child that always fails would hang the tree.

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
        "retry",
        Category::Decorator,
        "Runs its child until it succeeds, at most `attempts` times; fails when every attempt \
         failed.",
    )
    .port(
        PortDecl::input(
            "attempts",
            ValueType::Int,
            "Total attempts (the first run included); -1 retries forever.",
        )
        .at_least(0.0)
        .or_exactly(-1.0),
    )
}

pub(crate) fn build<W>(def: &NodeDef, _: &mut BuildCx<'_>) -> Result<Box<dyn Behavior<W>>, String> {
    expect_child(def)?;
    Ok(Box::new(Retry {
        attempts: 0,
        failed: 0,
    }))
}

struct Retry {
    attempts: i64,
    failed: i64,
}

impl<W> Behavior<W> for Retry {
    fn tick(&mut self, cx: &mut NodeCx<'_, '_, W>) -> Status {
        if cx.prev == Status::Idle {
            self.failed = 0;
            match count_param(cx, "attempts", 0) {
                Ok(attempts) => self.attempts = attempts,
                Err(reason) => return cx.fail(reason),
            }
        }
        let forever = self.attempts == -1;
        while forever || self.failed < self.attempts {
            match cx.tick_child(0) {
                Status::Failure | Status::Idle => {
                    self.failed += 1;
                    cx.halt_child(0);
                    if forever {
                        return Status::Running;
                    }
                }
                other => return other,
            }
        }
        Status::Failure
    }
}
