//! `force_failure`: fails whenever its child completes, whether it succeeded or failed.
//! (BT.CPP v4 `ForceFailure`).

use crate::blackboard::BuildCx;
use crate::def::NodeDef;
use crate::node::{Category, NodeSpec};
use crate::node_cx::Behavior;
use crate::node_cx::NodeCx;
use crate::nodes::decorator::expect_child;
use crate::status::Status;

pub(crate) fn spec() -> NodeSpec {
    NodeSpec::new(
        "force_failure",
        Category::Decorator,
        "Fails whenever its child completes, whether it succeeded or failed.",
    )
}

pub(crate) fn build<W>(def: &NodeDef, _: &mut BuildCx<'_>) -> Result<Box<dyn Behavior<W>>, String> {
    expect_child(def)?;
    Ok(Box::new(ForceFailure))
}

struct ForceFailure;

impl<W> Behavior<W> for ForceFailure {
    fn tick(&mut self, cx: &mut NodeCx<'_, '_, W>) -> Status {
        match cx.tick_child(0) {
            Status::Success | Status::Failure => Status::Failure,
            other => other,
        }
    }
}
