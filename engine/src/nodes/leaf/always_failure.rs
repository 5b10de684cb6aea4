//! `always_failure`: a leaf that fails at once (BT.CPP's AlwaysFailure), on the fixed-status
//! behaviour of `always_success`.

use super::always_success::fixed;
use crate::blackboard::BuildCx;
use crate::def::NodeDef;
use crate::node::{Category, NodeSpec};
use crate::node_cx::Behavior;
use crate::status::Status;

pub(crate) fn spec() -> NodeSpec {
    NodeSpec::new("always_failure", Category::Action, "Fails at once.")
}

pub(crate) fn build<W>(def: &NodeDef, _: &mut BuildCx<'_>) -> Result<Box<dyn Behavior<W>>, String> {
    fixed(def, Status::Failure)
}
