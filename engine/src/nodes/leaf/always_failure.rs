//! `always_failure`: a leaf that fails at once (BT.CPP's AlwaysFailure).

use crate::def::NodeDef;
use crate::node::{Category, NodeSpec};
use crate::node_cx::{Behavior, BuildCx, NodeCx};
use crate::nodes::expect_children;
use crate::status::Status;

pub(crate) fn spec() -> NodeSpec {
    NodeSpec::new("always_failure", Category::Action, "Fails at once.")
}

pub(crate) fn build<W>(def: &NodeDef, _: &mut BuildCx<'_>) -> Result<Box<dyn Behavior<W>>, String> {
    expect_children(def, 0, 0)?;
    Ok(Box::new(AlwaysFailure))
}

struct AlwaysFailure;

impl<W> Behavior<W> for AlwaysFailure {
    fn tick(&mut self, _: &mut NodeCx<'_, '_, W>) -> Status {
        Status::Failure
    }
}
