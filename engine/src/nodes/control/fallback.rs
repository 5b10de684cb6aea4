//! `fallback`: ticks children in order until one succeeds; keeps its place across Running
//! and starts from the first child after it completes (BT.CPP v4 `Fallback`).

use super::ordered::{Order, Ordered};
use crate::blackboard::BuildCx;
use crate::def::NodeDef;
use crate::node::{Category, NodeSpec};
use crate::node_cx::Behavior;
use crate::nodes::expect_children;

pub(crate) fn spec() -> NodeSpec {
    NodeSpec::new(
        "fallback",
        Category::Control,
        "Tries its children in order: succeeds as soon as one succeeds, fails when all failed. \
         A running child is resumed on the next tick without re-ticking the ones before it.",
    )
}

pub(crate) fn build<W>(def: &NodeDef, _: &mut BuildCx<'_>) -> Result<Box<dyn Behavior<W>>, String> {
    expect_children(def, 1, usize::MAX)?;
    Ok(Box::new(Ordered::new(Order::Fallback, false)))
}
