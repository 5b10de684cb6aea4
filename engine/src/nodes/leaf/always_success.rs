//! `always_success`: a leaf that succeeds at once (BT.CPP's AlwaysSuccess), and the
//! fixed-status behaviour `always_failure` shares.

use crate::blackboard::BuildCx;
use crate::def::NodeDef;
use crate::node::{Category, NodeSpec};
use crate::node_cx::{Behavior, NodeCx};
use crate::nodes::expect_children;
use crate::status::Status;

pub(crate) fn spec() -> NodeSpec {
    NodeSpec::new("always_success", Category::Action, "Succeeds at once.")
}

pub(crate) fn build<W>(def: &NodeDef, _: &mut BuildCx<'_>) -> Result<Box<dyn Behavior<W>>, String> {
    fixed(def, Status::Success)
}

/// A leaf of `def` (no children) that returns `status` on every tick.
pub(super) fn fixed<W>(def: &NodeDef, status: Status) -> Result<Box<dyn Behavior<W>>, String> {
    expect_children(def, 0, 0)?;
    Ok(Box::new(Always(status)))
}

struct Always(Status);

impl<W> Behavior<W> for Always {
    fn tick(&mut self, _: &mut NodeCx<'_, '_, W>) -> Status {
        self.0
    }
}
