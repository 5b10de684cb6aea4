//! `always_failure`: a leaf that fails at once (BT.CPP's AlwaysFailure), on the fixed-status
//! behaviour of `always_success`; given a `reason`, it fails with it, so that a branch that
//! ends a tree by design says why in the run's report.

use super::always_success::fixed;
use crate::blackboard::BuildCx;
use crate::def::NodeDef;
use crate::node::{Category, NodeSpec};
use crate::node_cx::{Behavior, NodeCx};
use crate::nodes::expect_children;
use crate::ports::PortDecl;
use crate::status::Status;
use crate::value::ValueType;

pub(crate) fn spec() -> NodeSpec {
    NodeSpec::new("always_failure", Category::Action, "Fails at once.").port(
        PortDecl::input(
            "reason",
            ValueType::String,
            "why, as the trace and the run's report give it (`code: text`); none: fails \
             without one, re-raising a failure a fallback caught",
        )
        .optional(),
    )
}

pub(crate) fn build<W>(def: &NodeDef, _: &mut BuildCx<'_>) -> Result<Box<dyn Behavior<W>>, String> {
    if !def.params.contains_key("reason") {
        return fixed(def, Status::Failure);
    }
    expect_children(def, 0, 0)?;
    Ok(Box::new(FailWithReason))
}

struct FailWithReason;

impl<W> Behavior<W> for FailWithReason {
    fn tick(&mut self, cx: &mut NodeCx<'_, '_, W>) -> Status {
        match cx.input::<String>("reason") {
            Ok(Some(reason)) => cx.fail(reason),
            Ok(None) => Status::Failure,
            Err(e) => cx.fail(e.to_string()),
        }
    }
}
