//! `parallel`: ticks every unfinished child each tick; succeeds when `success_count` children
//! succeeded, fails when `failure_count` failed or success became impossible, and halts the
//! rest when decided (BT.CPP v4 `Parallel`, thresholds checked after each child).

use crate::blackboard::BuildCx;
use crate::def::NodeDef;
use crate::node::{Category, NodeSpec};
use crate::node_cx::Behavior;
use crate::node_cx::NodeCx;
use crate::nodes::expect_children;
use crate::ports::PortDecl;
use crate::status::Status;
use crate::value::ValueType;

pub(crate) fn spec() -> NodeSpec {
    NodeSpec::new(
        "parallel",
        Category::Control,
        "Ticks all children concurrently. Succeeds once `success_count` of them succeeded, \
         fails once `failure_count` failed (or success can no longer be reached); the children \
         still running are then halted.",
    )
    .port(
        PortDecl::input(
            "success_count",
            ValueType::Int,
            "Successes needed; negative counts from the number of children (-1 = all).",
        )
        .default(-1i64),
    )
    .port(
        PortDecl::input(
            "failure_count",
            ValueType::Int,
            "Failures that fail the node; negative counts from the number of children \
             (-1 = all).",
        )
        .default(1i64),
    )
}

pub(crate) fn build<W>(def: &NodeDef, _: &mut BuildCx<'_>) -> Result<Box<dyn Behavior<W>>, String> {
    expect_children(def, 1, usize::MAX)?;
    Ok(Box::new(Parallel {
        successes: 0,
        failures: 0,
        success_threshold: 0,
        failure_threshold: 0,
        all_required: true,
    }))
}

/// Which children completed in this activation is not kept here: a completed child keeps its
/// Success or Failure until the parallel completes or is halted (only then does the core
/// reset it), and every child is Idle when an activation starts, so the child's own status
/// tells. Reading it from the slot the loop visits anyway keeps two registers free there.
struct Parallel {
    successes: usize,
    failures: usize,
    success_threshold: usize,
    failure_threshold: usize,
    /// `success_count` was negative: skipped children count towards success.
    all_required: bool,
}

/// A threshold as written (negative counts back from the number of children, BT.CPP style).
pub(super) fn threshold(count: i64, children: usize) -> Option<usize> {
    let resolved = if count < 0 {
        children as i64 + count + 1
    } else {
        count
    };
    (0..=children as i64)
        .contains(&resolved)
        .then_some(resolved as usize)
}

impl Parallel {
    fn start<W>(&mut self, cx: &mut NodeCx<'_, '_, W>) -> Result<(), String> {
        self.successes = 0;
        self.failures = 0;
        let n = cx.child_count();
        let success = cx
            .input::<i64>("success_count")
            .map_err(|e| e.to_string())?;
        let failure = cx
            .input::<i64>("failure_count")
            .map_err(|e| e.to_string())?;
        let (success, failure) = (success.unwrap_or(-1), failure.unwrap_or(1));
        self.all_required = success < 0;
        self.success_threshold = threshold(success, n)
            .ok_or_else(|| format!("success_count {success} does not fit {n} children"))?;
        self.failure_threshold = threshold(failure, n)
            .ok_or_else(|| format!("failure_count {failure} does not fit {n} children"))?;
        Ok(())
    }
}

impl<W> Behavior<W> for Parallel {
    fn tick(&mut self, cx: &mut NodeCx<'_, '_, W>) -> Status {
        if cx.prev == Status::Idle {
            if let Err(reason) = self.start(cx) {
                return cx.fail(reason);
            }
        }
        let n = cx.child_count();
        let mut skipped = 0;
        // The thresholds are checked after each child, but only a child that completed or
        // was skipped changes the counts: checking after those and after the first child
        // (the counts carry over from earlier ticks) decides the same.
        for index in 0..n {
            let counted = !cx.child_status(index).is_completed()
                && match cx.tick_child(index) {
                    Status::Skipped => {
                        skipped += 1;
                        true
                    }
                    Status::Success => {
                        self.successes += 1;
                        true
                    }
                    Status::Failure | Status::Idle => {
                        self.failures += 1;
                        true
                    }
                    Status::Running => false,
                };
            if !counted && index > 0 {
                continue;
            }
            if self.successes >= self.success_threshold
                || (self.all_required && self.successes + skipped >= self.success_threshold)
            {
                return Status::Success;
            }
            if n - self.failures < self.success_threshold || self.failures >= self.failure_threshold
            {
                return Status::Failure;
            }
        }
        if skipped == n {
            Status::Skipped
        } else {
            Status::Running
        }
    }
}

#[cfg(test)]
mod tests {
    use super::threshold;

    #[test]
    fn negative_thresholds_count_from_the_number_of_children() {
        assert_eq!(threshold(-1, 4), Some(4));
        assert_eq!(threshold(-2, 4), Some(3));
        assert_eq!(threshold(2, 4), Some(2));
        assert_eq!(threshold(5, 4), None);
        assert_eq!(threshold(-6, 4), None);
    }
}
