//! `reactive_sequence`: re-ticks every child from the first on each tick, so an earlier
//! condition that fails halts the running later child (BT.CPP v4 `ReactiveSequence`).

use super::ordered::{Order, Reactive};
use crate::blackboard::BuildCx;
use crate::def::NodeDef;
use crate::node::{Category, NodeSpec};
use crate::node_cx::Behavior;
use crate::nodes::expect_children;

pub(crate) fn spec() -> NodeSpec {
    NodeSpec::new(
        "reactive_sequence",
        Category::Control,
        "Ticks all children from the first on every tick: fails (halting the running child) \
         as soon as one fails, succeeds when all succeed. Use it to guard a running action \
         with conditions checked every tick.",
    )
}

pub(crate) fn build<W>(def: &NodeDef, _: &mut BuildCx<'_>) -> Result<Box<dyn Behavior<W>>, String> {
    expect_children(def, 1, usize::MAX)?;
    Ok(Box::new(Reactive(Order::Sequence)))
}
