//! `parallel_all`: ticks every unfinished child each tick until all have completed, then
//! fails if `max_failures` or more of them failed, else succeeds (BT.CPP v4 `ParallelAll`).
//! Unlike `parallel` it never stops early.

use crate::blackboard::BuildCx;
use crate::def::NodeDef;
use crate::node::{Category, NodeSpec};
use crate::node_cx::{Behavior, NodeCx};
use crate::nodes::control::parallel::threshold;
use crate::nodes::expect_children;
use crate::ports::PortDecl;
use crate::status::Status;
use crate::value::ValueType;

pub(crate) fn spec() -> NodeSpec {
    NodeSpec::new(
        "parallel_all",
        Category::Control,
        "Ticks all children concurrently until every one has completed; then fails if at \
         least `max_failures` failed, else succeeds.",
    )
    .port(
        PortDecl::input(
            "max_failures",
            ValueType::Int,
            "Failures that fail the node; negative counts from the number of children \
             (-1 = all).",
        )
        .default(1i64),
    )
}

pub(crate) fn build<W>(def: &NodeDef, _: &mut BuildCx<'_>) -> Result<Box<dyn Behavior<W>>, String> {
    expect_children(def, 1, usize::MAX)?;
    Ok(Box::new(ParallelAll {
        failures: 0,
        threshold: 0,
    }))
}

/// As in `parallel`, which children completed is read from their own status: the core resets
/// them only when this node completes or is halted.
struct ParallelAll {
    failures: usize,
    threshold: usize,
}

impl<W> Behavior<W> for ParallelAll {
    fn tick(&mut self, cx: &mut NodeCx<'_, '_, W>) -> Status {
        let n = cx.child_count();
        if cx.prev == Status::Idle {
            self.failures = 0;
            let max = match cx.input::<i64>("max_failures") {
                Ok(max) => max.unwrap_or(1),
                Err(e) => return cx.fail(e.to_string()),
            };
            match threshold(max, n) {
                Some(t) => self.threshold = t,
                None => return cx.fail(format!("max_failures {max} does not fit {n} children")),
            }
        }
        let (mut skipped, mut completed) = (0, 0);
        for index in 0..n {
            if cx.child_status(index).is_completed() {
                completed += 1;
                continue;
            }
            match cx.tick_child(index) {
                Status::Success => completed += 1,
                Status::Failure | Status::Idle => {
                    completed += 1;
                    self.failures += 1;
                }
                Status::Skipped => skipped += 1,
                Status::Running => {}
            }
        }
        if skipped == n {
            return Status::Skipped;
        }
        if skipped + completed < n {
            return Status::Running;
        }
        if self.failures >= self.threshold {
            Status::Failure
        } else {
            Status::Success
        }
    }
}
