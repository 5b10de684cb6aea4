//! `run_once`: runs its child to completion once; afterwards returns Skipped (or, with
//! `then_skip: false`, the status the child finished with) without ticking it
//! (BT.CPP v4 `RunOnce`).

use crate::blackboard::BuildCx;
use crate::def::NodeDef;
use crate::node::{Category, NodeSpec};
use crate::node_cx::Behavior;
use crate::node_cx::NodeCx;
use crate::nodes::decorator::expect_child;
use crate::ports::PortDecl;
use crate::status::Status;
use crate::value::ValueType;

pub(crate) fn spec() -> NodeSpec {
    NodeSpec::new(
        "run_once",
        Category::Decorator,
        "Runs its child to completion only once in the life of the tree; later ticks return \
         skipped, or the remembered status when `then_skip` is false.",
    )
    .port(
        PortDecl::input(
            "then_skip",
            ValueType::Bool,
            "After the first run, return skipped (true) or the first run's status (false).",
        )
        .default(true),
    )
}

pub(crate) fn build<W>(def: &NodeDef, _: &mut BuildCx<'_>) -> Result<Box<dyn Behavior<W>>, String> {
    expect_child(def)?;
    Ok(Box::new(RunOnce { finished: None }))
}

struct RunOnce {
    finished: Option<Status>,
}

impl<W> Behavior<W> for RunOnce {
    fn tick(&mut self, cx: &mut NodeCx<'_, '_, W>) -> Status {
        if let Some(status) = self.finished {
            return match cx.input::<bool>("then_skip") {
                Ok(Some(false)) => status,
                Ok(_) => Status::Skipped,
                Err(e) => cx.fail(e.to_string()),
            };
        }
        let status = cx.tick_child(0);
        if status.is_completed() {
            self.finished = Some(status);
        }
        status
    }
}
