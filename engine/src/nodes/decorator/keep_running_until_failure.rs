//! `keep_running_until_failure`: restarts its child every time it succeeds and stays Running;
//! fails when the child fails (BT.CPP v4 `KeepRunningUntilFailure`).

use crate::blackboard::BuildCx;
use crate::def::NodeDef;
use crate::node::{Category, NodeSpec};
use crate::node_cx::Behavior;
use crate::node_cx::NodeCx;
use crate::nodes::decorator::expect_child;
use crate::status::Status;

pub(crate) fn spec() -> NodeSpec {
    NodeSpec::new(
        "keep_running_until_failure",
        Category::Decorator,
        "Keeps running: restarts its child on the next tick whenever it succeeds, and fails \
         when it fails.",
    )
}

pub(crate) fn build<W>(def: &NodeDef, _: &mut BuildCx<'_>) -> Result<Box<dyn Behavior<W>>, String> {
    expect_child(def)?;
    Ok(Box::new(KeepRunningUntilFailure))
}

struct KeepRunningUntilFailure;

impl<W> Behavior<W> for KeepRunningUntilFailure {
    fn tick(&mut self, cx: &mut NodeCx<'_, '_, W>) -> Status {
        match cx.tick_child(0) {
            Status::Success => {
                cx.halt_child(0);
                Status::Running
            }
            other => other,
        }
    }
}
