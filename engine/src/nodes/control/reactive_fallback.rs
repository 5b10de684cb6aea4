//! `reactive_fallback`: re-ticks every child from the first on each tick, so an earlier child
//! that succeeds halts the running later one (BT.CPP v4 `ReactiveFallback`).

use super::ordered::{Order, Reactive};
use crate::blackboard::BuildCx;
use crate::def::NodeDef;
use crate::node::{Category, NodeSpec};
use crate::node_cx::Behavior;
use crate::nodes::expect_children;

pub(crate) fn spec() -> NodeSpec {
    NodeSpec::new(
        "reactive_fallback",
        Category::Control,
        "Ticks all children from the first on every tick: succeeds (halting the running child) \
         as soon as one succeeds, fails when all fail.",
    )
}

pub(crate) fn build<W>(def: &NodeDef, _: &mut BuildCx<'_>) -> Result<Box<dyn Behavior<W>>, String> {
    expect_children(def, 1, usize::MAX)?;
    Ok(Box::new(Reactive(Order::Fallback)))
}
