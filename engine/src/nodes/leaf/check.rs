//! `check`: a condition that succeeds when a boolean expression over blackboard entries holds
//! (`deviation < tolerance`); entries are named without `$`.

use crate::blackboard::BuildCx;
use crate::def::{NodeDef, ParamValue};
use crate::expr::Expression;
use crate::node::{Category, NodeSpec};
use crate::node_cx::Behavior;
use crate::node_cx::NodeCx;
use crate::nodes::expect_children;
use crate::ports::{LiteralKind, PortDecl};
use crate::status::Status;
use crate::value::{Value, ValueType};

pub(crate) fn spec() -> NodeSpec {
    NodeSpec::new(
        "check",
        Category::Condition,
        "Succeeds when the expression `expr` is true, fails when false; fails with a reason \
         when an entry it names was never written or the result is not a boolean.",
    )
    .port(
        PortDecl::input(
            "expr",
            ValueType::String,
            "Boolean expression over blackboard entries, named without `$` \
         (`diameter > 0.9 * target_diameter && passes < 40`).",
        )
        .literal(LiteralKind::Expression),
    )
}

pub(crate) fn build<W>(
    def: &NodeDef,
    cx: &mut BuildCx<'_>,
) -> Result<Box<dyn Behavior<W>>, String> {
    expect_children(def, 0, 0)?;
    match def.params.get("expr").map(|p| &p.value) {
        Some(ParamValue::Literal(Value::String(source))) => Ok(Box::new(Check {
            expression: Expression::compile(source, cx)?,
        })),
        _ => Err("`expr` must be an expression written in the tree".into()),
    }
}

struct Check {
    expression: Expression,
}

impl<W> Behavior<W> for Check {
    fn tick(&mut self, cx: &mut NodeCx<'_, '_, W>) -> Status {
        match self.expression.eval(&cx.env.table.blackboard) {
            Ok(true) => Status::Success,
            Ok(false) => Status::Failure,
            Err(reason) => cx.fail(reason),
        }
    }
}
