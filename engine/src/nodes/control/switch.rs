//! `switch`: ticks the child whose case equals the `variable` entry, else the last (default)
//! child; a running child of another case is halted when the variable changes
//! (BT.CPP v4 `Switch`, with the cases as one list instead of `case_1`…`case_N` ports).

use crate::blackboard::BuildCx;
use crate::def::{NodeDef, ParamValue};
use crate::node::{Category, NodeSpec};
use crate::node_cx::Behavior;
use crate::node_cx::NodeCx;
use crate::ports::PortDecl;
use crate::status::Status;
use crate::value::{Value, ValueType};

pub(crate) fn spec() -> NodeSpec {
    NodeSpec::new(
        "switch",
        Category::Control,
        "Ticks the child of the case equal to `variable`; children are one per case, in the \
         order of `cases`, then the default.",
    )
    .port(PortDecl::input(
        "variable",
        ValueType::Any,
        "The value to switch on, usually `$key`. An entry not written yet selects the default.",
    ))
    .port(PortDecl::input(
        "cases",
        ValueType::List,
        "The case values, one per child before the default child.",
    ))
}

pub(crate) fn build<W>(def: &NodeDef, _: &mut BuildCx<'_>) -> Result<Box<dyn Behavior<W>>, String> {
    let cases = match def.params.get("cases").map(|p| &p.value) {
        Some(ParamValue::Literal(Value::List(cases))) => cases.clone(),
        Some(_) => return Err("`cases` must be a literal list of values".into()),
        None => return Err("`cases` is required".into()),
    };
    if def.children.len() != cases.len() + 1 {
        return Err(format!(
            "{} cases need {} children (one per case, then the default), found {}",
            cases.len(),
            cases.len() + 1,
            def.children.len()
        ));
    }
    Ok(Box::new(Switch {
        cases,
        running: None,
    }))
}

struct Switch {
    cases: Vec<Value>,
    running: Option<usize>,
}

/// Case matching compares numbers by value (a case `2` matches a float entry `2.0`) and
/// everything else by equality.
fn matches(case: &Value, value: &Value) -> bool {
    match (case.as_f64(), value.as_f64()) {
        (Some(a), Some(b)) => a == b,
        _ => case == value,
    }
}

impl<W> Behavior<W> for Switch {
    fn tick(&mut self, cx: &mut NodeCx<'_, '_, W>) -> Status {
        if cx.prev == Status::Idle {
            self.running = None;
        }
        let default = self.cases.len();
        let chosen = match cx.input::<Value>("variable") {
            Ok(Some(value)) => self
                .cases
                .iter()
                .position(|c| matches(c, &value))
                .unwrap_or(default),
            Ok(None) | Err(crate::PortError::Missing { .. }) => default,
            Err(e) => return cx.fail(e.to_string()),
        };
        if let Some(running) = self.running {
            if running != chosen {
                cx.halt_child(running);
            }
        }
        let status = cx.tick_child(chosen);
        self.running = (status == Status::Running).then_some(chosen);
        status
    }
}
