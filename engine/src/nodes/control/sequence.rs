//! `sequence`: ticks children in order until one fails; keeps its place across Running and
//! starts again from the first child after a failure (BT.CPP v4 `Sequence`).

use super::ordered::{Order, Ordered};
use crate::blackboard::BuildCx;
use crate::def::NodeDef;
use crate::node::{Category, NodeSpec};
use crate::node_cx::Behavior;
use crate::nodes::expect_children;

pub(crate) fn spec() -> NodeSpec {
    NodeSpec::new(
        "sequence",
        Category::Control,
        "Ticks its children in order: fails as soon as one fails, succeeds when all succeeded. \
         A running child is resumed on the next tick without re-ticking the ones before it.",
    )
}

pub(crate) fn build<W>(def: &NodeDef, _: &mut BuildCx<'_>) -> Result<Box<dyn Behavior<W>>, String> {
    expect_children(def, 1, usize::MAX)?;
    Ok(Box::new(Ordered::new(Order::Sequence, false)))
}
