//! `sequence_with_memory`: a sequence that never re-ticks a child that already succeeded, not
//! after a failure and not after a halt (BT.CPP v4 `SequenceWithMemory`): the place is kept
//! until the whole sequence succeeds.

use super::ordered::{Order, Ordered};
use crate::blackboard::BuildCx;
use crate::def::NodeDef;
use crate::node::{Category, NodeSpec};
use crate::node_cx::Behavior;
use crate::nodes::expect_children;

pub(crate) fn spec() -> NodeSpec {
    NodeSpec::new(
        "sequence_with_memory",
        Category::Control,
        "A sequence that remembers which children succeeded: after a failure or a halt it \
         resumes at the child that did not succeed instead of starting over.",
    )
}

pub(crate) fn build<W>(def: &NodeDef, _: &mut BuildCx<'_>) -> Result<Box<dyn Behavior<W>>, String> {
    expect_children(def, 1, usize::MAX)?;
    Ok(Box::new(Ordered::new(Order::Sequence, true)))
}
