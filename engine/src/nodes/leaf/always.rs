//! `always_success` and `always_failure`: leaves that complete at once with a fixed status.

use crate::blackboard::BuildCx;
use crate::def::NodeDef;
use crate::node::{Category, NodeSpec};
use crate::node_cx::Behavior;
use crate::node_cx::NodeCx;
use crate::nodes::expect_children;
use crate::status::Status;

pub(crate) fn success_spec() -> NodeSpec {
    NodeSpec::new("always_success", Category::Action, "Succeeds at once.")
}

pub(crate) fn failure_spec() -> NodeSpec {
    NodeSpec::new("always_failure", Category::Action, "Fails at once.")
}

pub(crate) fn build_success<W>(
    def: &NodeDef,
    _: &mut BuildCx<'_>,
) -> Result<Box<dyn Behavior<W>>, String> {
    expect_children(def, 0, 0)?;
    Ok(Box::new(Always(Status::Success)))
}

pub(crate) fn build_failure<W>(
    def: &NodeDef,
    _: &mut BuildCx<'_>,
) -> Result<Box<dyn Behavior<W>>, String> {
    expect_children(def, 0, 0)?;
    Ok(Box::new(Always(Status::Failure)))
}

struct Always(Status);

impl<W> Behavior<W> for Always {
    fn tick(&mut self, _: &mut NodeCx<'_, '_, W>) -> Status {
        self.0
    }
}
