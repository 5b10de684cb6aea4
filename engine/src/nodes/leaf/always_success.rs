//! `always_success`: a leaf that succeeds at once (BT.CPP's AlwaysSuccess).

use crate::def::NodeDef;
use crate::node::{Category, NodeSpec};
use crate::node_cx::{Behavior, BuildCx, NodeCx};
use crate::nodes::expect_children;
use crate::status::Status;

pub(crate) fn spec() -> NodeSpec {
    NodeSpec::new("always_success", Category::Action, "Succeeds at once.")
}

pub(crate) fn build<W>(def: &NodeDef, _: &mut BuildCx<'_>) -> Result<Box<dyn Behavior<W>>, String> {
    expect_children(def, 0, 0)?;
    Ok(Box::new(AlwaysSuccess))
}

struct AlwaysSuccess;

impl<W> Behavior<W> for AlwaysSuccess {
    fn tick(&mut self, _: &mut NodeCx<'_, '_, W>) -> Status {
        Status::Success
    }
}
