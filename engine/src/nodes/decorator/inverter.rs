//! `inverter`: inverts its child: success becomes failure and failure success; running and skipped pass through.
//! (BT.CPP v4 `Inverter`).

use crate::blackboard::BuildCx;
use crate::def::NodeDef;
use crate::node::{Category, NodeSpec};
use crate::node_cx::Behavior;
use crate::node_cx::NodeCx;
use crate::nodes::decorator::expect_child;
use crate::status::Status;

pub(crate) fn spec() -> NodeSpec {
    NodeSpec::new("inverter", Category::Decorator, "Inverts its child: success becomes failure and failure success; running and skipped pass through.")
}

pub(crate) fn build<W>(def: &NodeDef, _: &mut BuildCx<'_>) -> Result<Box<dyn Behavior<W>>, String> {
    expect_child(def)?;
    Ok(Box::new(Inverter))
}

struct Inverter;

impl<W> Behavior<W> for Inverter {
    fn tick(&mut self, cx: &mut NodeCx<'_, '_, W>) -> Status {
        match cx.tick_child(0) {
            Status::Success => Status::Failure,
            Status::Failure => Status::Success,
            other => other,
        }
    }
}
