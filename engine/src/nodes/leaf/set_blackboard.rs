//! `set_blackboard`: writes `value` (a literal or a `$ref`) to the entry named `key`.

use crate::blackboard::BuildCx;
use crate::blackboard::EntryId;
use crate::def::{NodeDef, ParamValue};
use crate::node::{Category, NodeSpec};
use crate::node_cx::Behavior;
use crate::node_cx::NodeCx;
use crate::nodes::expect_children;
use crate::ports::{LiteralKind, PortDecl};
use crate::status::Status;
use crate::value::{Value, ValueType};

pub(crate) fn spec() -> NodeSpec {
    NodeSpec::new(
        "set_blackboard",
        Category::Action,
        "Writes `value` to the blackboard entry `key` and succeeds; fails if the entry already \
         holds a value of another type.",
    )
    .port(
        PortDecl::input(
            "key",
            ValueType::String,
            "Name of the entry to write, without `$`.",
        )
        .literal(LiteralKind::EntryWritten),
    )
    .port(PortDecl::input(
        "value",
        ValueType::Any,
        "The value: a literal, or `$other` to copy another entry.",
    ))
}

pub(crate) fn build<W>(
    def: &NodeDef,
    cx: &mut BuildCx<'_>,
) -> Result<Box<dyn Behavior<W>>, String> {
    expect_children(def, 0, 0)?;
    Ok(Box::new(SetBlackboard {
        id: key_entry(def, cx)?,
    }))
}

/// The id of the entry a node's literal `key` names, writable in its scope
/// (`set_blackboard`, `unset_blackboard`).
pub(crate) fn key_entry(def: &NodeDef, cx: &mut BuildCx<'_>) -> Result<EntryId, String> {
    match def.params.get("key").map(|p| &p.value) {
        Some(ParamValue::Literal(Value::String(key))) => cx.entry_id_for_write(key),
        _ => Err("`key` must be the entry's name written in the tree, without `$`".into()),
    }
}

struct SetBlackboard {
    id: EntryId,
}

impl<W> Behavior<W> for SetBlackboard {
    fn tick(&mut self, cx: &mut NodeCx<'_, '_, W>) -> Status {
        let value = match cx.input::<Value>("value") {
            Ok(Some(value)) => value,
            Ok(None) => return cx.fail("`value` is not set"),
            Err(e) => return cx.fail(e.to_string()),
        };
        match cx.write_entry(self.id, value) {
            Ok(()) => Status::Success,
            Err(e) => cx.fail(e.to_string()),
        }
    }
}
