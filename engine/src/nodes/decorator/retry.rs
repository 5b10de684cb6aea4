//! `retry`: re-runs a failing child up to `attempts` times (BT.CPP v4 `RetryUntilSuccessful`).
//! As in BT.CPP, a child that fails synchronously is retried within the same tick. Where we
//! differ: with `attempts: -1` (forever) each retry waits for the next tick, because looping
//! forever inside one tick on a child that always fails would hang the tree; and
//! `give_up_on` names the failures that are answers rather than faults (a material that
//! cannot be sliced), which running the child again would only ask twice.

use crate::blackboard::BuildCx;
use crate::def::{NodeDef, ParamValue};
use crate::node::{Category, NodeSpec};
use crate::node_cx::Behavior;
use crate::node_cx::NodeCx;
use crate::nodes::decorator::{count_param, expect_child};
use crate::ports::PortDecl;
use crate::status::Status;
use crate::value::{Value, ValueType};

pub(crate) fn spec() -> NodeSpec {
    NodeSpec::new(
        "retry",
        Category::Decorator,
        "Runs its child until it succeeds, at most `attempts` times; fails when every attempt \
         failed, or at once when the child failed with a code of `give_up_on`.",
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
    .port(
        PortDecl::input(
            "give_up_on",
            ValueType::List,
            "Failure codes that are decisions, not faults (a code is a reason's text before \
             its first `:`, as in `not_sliceable: …`): a child failing with one is not run \
             again. A literal list of strings.",
        )
        .optional(),
    )
}

pub(crate) fn build<W>(def: &NodeDef, _: &mut BuildCx<'_>) -> Result<Box<dyn Behavior<W>>, String> {
    expect_child(def)?;
    let give_up_on = match def.params.get("give_up_on").map(|p| &p.value) {
        None => Vec::new(),
        Some(ParamValue::Literal(Value::List(codes))) => codes
            .iter()
            .map(|c| match c {
                Value::String(code) if !code.is_empty() && !code.contains(':') => {
                    Ok(code.clone())
                }
                other => Err(format!(
                    "`give_up_on` lists failure codes (non-empty strings without `:`), found {other}"
                )),
            })
            .collect::<Result<_, _>>()?,
        Some(_) => return Err("`give_up_on` must be a literal list of failure codes".into()),
    };
    Ok(Box::new(Retry {
        attempts: 0,
        failed: 0,
        give_up_on,
        decided: false,
    }))
}

struct Retry {
    attempts: i64,
    failed: i64,
    give_up_on: Vec<String>,
    /// A failure with a `give_up_on` code was recorded during the current attempt (checked
    /// after each of the child's ticks: the decision may come ticks before the attempt ends,
    /// as when the child lifts the arm clear after its verdict).
    decided: bool,
}

impl Retry {
    /// Whether `reason` starts with one of the codes `give_up_on` lists.
    fn is_final(&self, reason: &str) -> bool {
        let code = reason.split(':').next().unwrap_or_default().trim();
        self.give_up_on.iter().any(|c| c == code)
    }
}

impl<W> Behavior<W> for Retry {
    fn tick(&mut self, cx: &mut NodeCx<'_, '_, W>) -> Status {
        if cx.prev == Status::Idle {
            self.failed = 0;
            self.decided = false;
            match count_param(cx, "attempts", 0) {
                Ok(attempts) => self.attempts = attempts,
                Err(reason) => return cx.fail(reason),
            }
        }
        let forever = self.attempts == -1;
        while forever || self.failed < self.attempts {
            let before = cx.failures_recorded();
            let status = cx.tick_child(0);
            if !self.give_up_on.is_empty() {
                self.decided |= cx.failure_since(before).is_some_and(|r| self.is_final(r));
            }
            match status {
                Status::Failure | Status::Idle => {
                    self.failed += 1;
                    cx.halt_child(0);
                    if std::mem::take(&mut self.decided) {
                        return Status::Failure;
                    }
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
