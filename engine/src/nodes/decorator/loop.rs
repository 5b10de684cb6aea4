//! `loop`: runs its child once per element of `queue`, writing the element to `value` before
//! each run (BT.CPP v4 `LoopInt`, `LoopDouble`, `LoopString`, `LoopBool` as one kind over a
//! list of any values). One element a tick: Running after each success, failure at the
//! child's first failure, `if_empty` once the queue is used up (or empty from the start).

use std::collections::VecDeque;

use crate::blackboard::BuildCx;
use crate::def::NodeDef;
use crate::node::{Category, NodeSpec};
use crate::node_cx::{Behavior, NodeCx};
use crate::nodes::decorator::expect_child;
use crate::ports::PortDecl;
use crate::status::Status;
use crate::value::{Value, ValueType};

pub(crate) fn spec() -> NodeSpec {
    NodeSpec::new(
        "loop",
        Category::Decorator,
        "Runs its child once for each element of `queue`, written to `value` first; fails \
         when the child fails, returns `if_empty` when no element is left.",
    )
    .port(PortDecl::input(
        "queue",
        ValueType::List,
        "The elements, read when the loop starts: a list, or `$key` of one.",
    ))
    .port(PortDecl::output(
        "value",
        ValueType::Any,
        "Where each element is written before the child runs.",
    ))
    .port(
        PortDecl::input(
            "if_empty",
            ValueType::String,
            "Status once the queue is used up: success, failure or skipped.",
        )
        .default("success")
        .one_of(&["success", "failure", "skipped"]),
    )
}

pub(crate) fn build<W>(def: &NodeDef, _: &mut BuildCx<'_>) -> Result<Box<dyn Behavior<W>>, String> {
    expect_child(def)?;
    Ok(Box::new(Loop {
        queue: VecDeque::new(),
        child_running: false,
    }))
}

struct Loop {
    /// What is left of this activation's copy of `queue`.
    queue: VecDeque<Value>,
    child_running: bool,
}

impl<W> Behavior<W> for Loop {
    fn tick(&mut self, cx: &mut NodeCx<'_, '_, W>) -> Status {
        if cx.prev == Status::Idle {
            self.child_running = false;
            self.queue = match cx.input::<Value>("queue") {
                Ok(Some(Value::List(items))) => items.into(),
                Ok(Some(other)) => return cx.fail(format!("`queue` is not a list: {other}")),
                Ok(None) => VecDeque::new(),
                Err(e) => return cx.fail(e.to_string()),
            };
        }
        if !self.child_running {
            let Some(next) = self.queue.pop_front() else {
                return match cx.input::<String>("if_empty") {
                    Ok(Some(s)) => Status::parse(&s).unwrap_or(Status::Success),
                    Ok(None) => Status::Success,
                    Err(e) => cx.fail(e.to_string()),
                };
            };
            if let Err(e) = cx.output("value", next) {
                return cx.fail(e.to_string());
            }
        }
        let status = cx.tick_child(0);
        self.child_running = status == Status::Running;
        if status == Status::Failure {
            Status::Failure
        } else {
            Status::Running
        }
    }

    fn halt(&mut self, _: &mut NodeCx<'_, '_, W>) {
        self.child_running = false;
        self.queue.clear();
    }
}
