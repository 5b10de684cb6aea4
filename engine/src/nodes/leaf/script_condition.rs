//! `script_condition`: runs `code` like `script` and succeeds when its last expression is
//! true, fails when false (BT.CPP v4 `ScriptCondition`).

use evalexpr::Value as EvalValue;

use crate::blackboard::BuildCx;
use crate::def::NodeDef;
use crate::expr::script::Script;
use crate::node::{Category, NodeSpec};
use crate::node_cx::{Behavior, NodeCx};
use crate::nodes::leaf::script::{code_port, compile_code};
use crate::status::Status;

pub(crate) fn spec() -> NodeSpec {
    NodeSpec::new(
        "script_condition",
        Category::Condition,
        "Runs the script `code`; succeeds when its last expression is true, fails when false \
         or when the script cannot run.",
    )
    .port(code_port(
        "A script whose last expression is a boolean (`tries = tries + 1; tries < 3`).",
    ))
}

pub(crate) fn build<W>(
    def: &NodeDef,
    cx: &mut BuildCx<'_>,
) -> Result<Box<dyn Behavior<W>>, String> {
    Ok(Box::new(ScriptCondition {
        script: compile_code(def, cx)?,
    }))
}

struct ScriptCondition {
    script: Script,
}

impl<W> Behavior<W> for ScriptCondition {
    fn tick(&mut self, cx: &mut NodeCx<'_, '_, W>) -> Status {
        match self.script.run(cx.env.table) {
            Ok(EvalValue::Boolean(true)) => Status::Success,
            Ok(EvalValue::Boolean(false)) => Status::Failure,
            Ok(other) => cx.fail(format!(
                "script `{}` gives {other}, not true or false",
                self.script.source()
            )),
            Err(reason) => cx.fail(reason),
        }
    }
}
