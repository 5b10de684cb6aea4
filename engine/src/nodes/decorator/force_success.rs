//! `force_success`: succeeds whenever its child completes, whether it succeeded or failed.
//! (BT.CPP v4 `ForceSuccess`).

use crate::blackboard::BuildCx;
use crate::def::NodeDef;
use crate::node::{Category, NodeSpec};
use crate::node_cx::Behavior;
use crate::node_cx::NodeCx;
use crate::nodes::decorator::expect_child;
use crate::status::Status;

pub(crate) fn spec() -> NodeSpec {
    NodeSpec::new(
        "force_success",
        Category::Decorator,
        "Succeeds whenever its child completes, whether it succeeded or failed.",
    )
}

pub(crate) fn build<W>(def: &NodeDef, _: &mut BuildCx<'_>) -> Result<Box<dyn Behavior<W>>, String> {
    expect_child(def)?;
    Ok(Box::new(ForceSuccess))
}

struct ForceSuccess;

impl<W> Behavior<W> for ForceSuccess {
    fn tick(&mut self, cx: &mut NodeCx<'_, '_, W>) -> Status {
        match cx.tick_child(0) {
            Status::Success | Status::Failure => Status::Success,
            other => other,
        }
    }
}
