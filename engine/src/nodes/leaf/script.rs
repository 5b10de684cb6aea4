//! `script`: runs `code`, evalexpr assignments joined by `;` (`count = count + 1; done = true`),
//! writing the entries it assigns, and succeeds (BT.CPP v4 `Script`). BT.CPP's `:=` and
//! single-quoted strings are written `=` and `"…"` here; `sous import` translates them.

use crate::blackboard::BuildCx;
use crate::def::{NodeDef, ParamValue};
use crate::expr::script::Script;
use crate::node::{Category, NodeSpec};
use crate::node_cx::{Behavior, NodeCx};
use crate::nodes::expect_children;
use crate::ports::{LiteralKind, PortDecl};
use crate::status::Status;
use crate::value::{Value, ValueType};

pub(crate) fn spec() -> NodeSpec {
    NodeSpec::new(
        "script",
        Category::Action,
        "Runs the script `code` and succeeds; fails with a reason when the script reads an \
         entry never written or an assignment does not fit its entry's type.",
    )
    .port(code_port(
        "Assignments and expressions over blackboard entries, joined by `;` \
         (`attempts = attempts + 1; label = \"done\"`).",
    ))
}

/// The `code` port of `script` and `script_condition`.
pub(crate) fn code_port(doc: &'static str) -> PortDecl {
    PortDecl::input("code", ValueType::String, doc).literal(LiteralKind::Script)
}

/// Compiles the literal `code` of `def`.
pub(crate) fn compile_code(def: &NodeDef, cx: &mut BuildCx<'_>) -> Result<Script, String> {
    expect_children(def, 0, 0)?;
    match def.params.get("code").map(|p| &p.value) {
        Some(ParamValue::Literal(Value::String(source))) => Script::compile(source, cx),
        _ => Err("`code` must be a script written in the tree".into()),
    }
}

pub(crate) fn build<W>(
    def: &NodeDef,
    cx: &mut BuildCx<'_>,
) -> Result<Box<dyn Behavior<W>>, String> {
    Ok(Box::new(ScriptNode {
        script: compile_code(def, cx)?,
    }))
}

struct ScriptNode {
    script: Script,
}

impl<W> Behavior<W> for ScriptNode {
    fn tick(&mut self, cx: &mut NodeCx<'_, '_, W>) -> Status {
        match self.script.run(cx.env.table) {
            Ok(_) => Status::Success,
            Err(reason) => cx.fail(reason),
        }
    }
}
