//! `unset_blackboard`: removes the value of the entry `key` and succeeds (BT.CPP v4
//! `UnsetBlackboard`). The entry keeps its type; a node reading it before it is written again
//! fails with the reason that it was never written, as for an entry nobody wrote.

use crate::blackboard::BuildCx;
use crate::blackboard::EntryId;
use crate::def::NodeDef;
use crate::node::{Category, NodeSpec};
use crate::node_cx::{Behavior, NodeCx};
use crate::nodes::expect_children;
use crate::nodes::leaf::set_blackboard::key_entry;
use crate::ports::PortDecl;
use crate::status::Status;
use crate::value::ValueType;

pub(crate) fn spec() -> NodeSpec {
    NodeSpec::new(
        "unset_blackboard",
        Category::Action,
        "Removes the value of the blackboard entry `key` and succeeds, whether or not it had one.",
    )
    .port(PortDecl::input(
        "key",
        ValueType::String,
        "Name of the entry to clear, without `$`.",
    ))
}

pub(crate) fn build<W>(
    def: &NodeDef,
    cx: &mut BuildCx<'_>,
) -> Result<Box<dyn Behavior<W>>, String> {
    expect_children(def, 0, 0)?;
    Ok(Box::new(Unset {
        id: key_entry(def, cx)?,
    }))
}

struct Unset {
    id: EntryId,
}

impl<W> Behavior<W> for Unset {
    fn tick(&mut self, cx: &mut NodeCx<'_, '_, W>) -> Status {
        cx.env.table.blackboard.unset(self.id);
        Status::Success
    }
}
