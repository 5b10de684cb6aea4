//! `pop_front`: takes the first element of a list entry into `value` and writes the rest back
//! (BehaviorTree.CPP's `PopFromQueue`): how a tree walks a plan, one element per iteration.

use crate::context::TickContext;
use crate::node::{Action, Category, NodeSpec};
use crate::ports::PortDecl;
use crate::status::Status;
use crate::value::{Value, ValueType};

pub(crate) fn spec() -> NodeSpec {
    NodeSpec::new(
        "pop_front",
        Category::Action,
        "Moves the first element of the list `queue` into `value` and succeeds; fails with \
         `queue_empty` when the list holds nothing (a plan with fewer steps than the tree \
         walks is a fault, not the end of the work).",
    )
    .port(PortDecl::inout(
        "queue",
        ValueType::List,
        "The list; what is left after the first element is written back.",
    ))
    .port(PortDecl::output(
        "value",
        ValueType::Any,
        "The element taken from the front.",
    ))
}

pub(crate) struct PopFront;

impl<W> Action<W> for PopFront {
    fn on_start(&mut self, ctx: &mut TickContext<'_, W>) -> Status {
        let list = match ctx.input::<Value>("queue") {
            Ok(Value::List(list)) => list,
            Ok(other) => {
                return ctx.fail(format!(
                    "invalid_input: `queue` holds {}, not a list",
                    other.value_type().name()
                ))
            }
            Err(e) => return ctx.fail(e.to_string()),
        };
        let mut rest = list.into_iter();
        let Some(first) = rest.next() else {
            return ctx.fail("queue_empty: `queue` has no element left to take");
        };
        let written = ctx
            .set_output("value", first)
            .and_then(|()| ctx.set_output("queue", Value::List(rest.collect())));
        match written {
            Ok(()) => Status::Success,
            Err(e) => ctx.fail(e.to_string()),
        }
    }
}
