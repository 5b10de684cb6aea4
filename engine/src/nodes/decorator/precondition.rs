//! `precondition`: ticks its child if the `if` expression holds, else returns the `else`
//! status (BT.CPP v4 `Precondition`): the expression is checked before the child starts, not
//! while it runs. A guard that must hold throughout is a condition in a `reactive_sequence`.

use crate::blackboard::BuildCx;
use crate::def::{NodeDef, ParamValue};
use crate::expr::Expression;
use crate::node::{Category, NodeSpec};
use crate::node_cx::Behavior;
use crate::node_cx::NodeCx;
use crate::nodes::decorator::expect_child;
use crate::ports::{LiteralKind, PortDecl};
use crate::status::Status;
use crate::value::{Value, ValueType};

pub(crate) fn spec() -> NodeSpec {
    NodeSpec::new(
        "precondition",
        Category::Decorator,
        "Starts its child if the expression `if` is true, otherwise returns `else`; once \
         started, the child runs to completion without the expression being checked again.",
    )
    .port(
        PortDecl::input(
            "if",
            ValueType::String,
            "Boolean expression over blackboard entries, named without `$` (`force < 5.0`).",
        )
        .literal(LiteralKind::Expression),
    )
    .port(
        PortDecl::input(
            "else",
            ValueType::String,
            "Status when the expression is false: failure, success, skipped or running.",
        )
        .default("failure")
        .one_of(&["failure", "success", "skipped", "running"]),
    )
}

pub(crate) fn build<W>(
    def: &NodeDef,
    cx: &mut BuildCx<'_>,
) -> Result<Box<dyn Behavior<W>>, String> {
    expect_child(def)?;
    let source = match def.params.get("if").map(|p| &p.value) {
        Some(ParamValue::Literal(Value::String(s))) => s.clone(),
        _ => return Err("`if` must be an expression written in the tree".into()),
    };
    let otherwise = match def.params.get("else").map(|p| &p.value) {
        None => Status::Failure,
        Some(ParamValue::Literal(Value::String(s))) => parse_else(s)?,
        Some(_) => return Err("`else` must be a status written in the tree".into()),
    };
    Ok(Box::new(Precondition {
        condition: Expression::compile(&source, cx)?,
        otherwise,
    }))
}

fn parse_else(s: &str) -> Result<Status, String> {
    match Status::parse(s) {
        Some(status) if status != Status::Idle => Ok(status),
        _ => Err(format!(
            "`else` must be failure, success, skipped or running, found `{s}`"
        )),
    }
}

struct Precondition {
    condition: Expression,
    otherwise: Status,
}

impl<W> Behavior<W> for Precondition {
    fn tick(&mut self, cx: &mut NodeCx<'_, '_, W>) -> Status {
        if cx.child_status(0) == Status::Running {
            return cx.tick_child(0);
        }
        match self.condition.eval(&cx.env.table.blackboard) {
            Ok(true) => cx.tick_child(0),
            Ok(false) => self.otherwise,
            Err(reason) => cx.fail(reason),
        }
    }
}
