//! Scripts: evalexpr code that assigns blackboard entries (`x = 1; y = x + 2`), as run by the
//! `script` and `script_condition` leaves and the `_on_success` family of post-conditions.
//! Entries are resolved to entry ids when the tree is built; the assignments of one run are
//! written back to the blackboard after the code has run without error, so a failing script
//! leaves the blackboard as it was.

use evalexpr::{
    build_operator_tree, Context, ContextWithMutableVariables, DefaultNumericTypes, EvalexprError,
    EvalexprResult, Node, Operator, Value as EvalValue,
};

use crate::bindings::PortTable;
use crate::blackboard::BuildCx;
use crate::expr::{check_operands, Binding};
use crate::value::Value;

/// Parses `source` as a script: assignments to whole entries and `;` sequences allowed, every
/// operator with its operands.
fn parse(source: &str) -> Result<Node<DefaultNumericTypes>, String> {
    let tree = build_operator_tree::<DefaultNumericTypes>(source)
        .map_err(|e| format!("cannot parse script `{source}`: {e}"))?;
    if tree.children().is_empty() {
        return Err(format!("script `{source}` is empty"));
    }
    check_operands(&tree, true).map_err(|e| format!("script `{source}`: {e}"))?;
    Ok(tree)
}

/// The entries a script reads and those it writes (each once, by entry name), after checking
/// that it parses. A compound assignment (`n += 1`) both reads and writes its entry.
pub(crate) fn entries_used(source: &str) -> Result<(Vec<String>, Vec<String>), String> {
    let tree = parse(source)?;
    let mut reads: Vec<String> = Vec::new();
    let mut writes: Vec<String> = Vec::new();
    let add = |list: &mut Vec<String>, identifier: &str| {
        let key = identifier.split('.').next().unwrap_or(identifier);
        if !list.iter().any(|k| k == key) {
            list.push(key.to_string());
        }
    };
    for node in tree.iter() {
        match node.operator() {
            Operator::VariableIdentifierRead { identifier } => add(&mut reads, identifier),
            Operator::Assign => {}
            op if is_assignment(op) => {
                if let Some(Operator::VariableIdentifierWrite { identifier }) =
                    node.children().first().map(Node::operator)
                {
                    add(&mut reads, identifier);
                }
            }
            _ => {}
        }
    }
    for identifier in tree.iter_write_variable_identifiers() {
        add(&mut writes, identifier);
    }
    Ok((reads, writes))
}

fn is_assignment(op: &Operator<DefaultNumericTypes>) -> bool {
    use Operator::*;
    matches!(
        op,
        Assign
            | AddAssign
            | SubAssign
            | MulAssign
            | DivAssign
            | ModAssign
            | ExpAssign
            | AndAssign
            | OrAssign
    )
}

struct Variable {
    binding: Binding,
    /// The value during a run: loaded from the blackboard, then changed by assignments.
    value: Option<EvalValue>,
    assigned: bool,
}

pub(crate) struct Script {
    source: String,
    tree: Node<DefaultNumericTypes>,
    variables: Vec<Variable>,
}

impl Script {
    /// Parses `source` and resolves its entries in the node's scope; an entry it assigns
    /// must be writable there (not a subtree's input port).
    pub(crate) fn compile(source: &str, cx: &mut BuildCx<'_>) -> Result<Script, String> {
        let tree = parse(source)?;
        let variables = Binding::all(&tree, cx)
            .into_iter()
            .map(|binding| Variable {
                binding,
                value: None,
                assigned: false,
            })
            .collect();
        for identifier in tree.iter_write_variable_identifiers() {
            cx.entry_id_for_write(identifier)?;
        }
        Ok(Script {
            source: source.to_string(),
            tree,
            variables,
        })
    }

    /// The source text, for messages.
    pub(crate) fn source(&self) -> &str {
        &self.source
    }

    /// Runs the script against the blackboard and writes what it assigned; gives the value
    /// of its last expression (`Empty` after an assignment).
    pub(crate) fn run(&mut self, table: &mut PortTable) -> Result<EvalValue, String> {
        for variable in &mut self.variables {
            variable.assigned = false;
            let what = || format!("script `{}`", self.source);
            variable.value = variable.binding.read(&table.blackboard, what)?;
        }
        let mut scope = Variables(&mut self.variables);
        let result = self
            .tree
            .eval_with_context_mut(&mut scope)
            .map_err(|e| match e {
                EvalexprError::VariableIdentifierNotFound(name) => format!(
                    "script `{}`: blackboard entry `{}` was never written",
                    self.source,
                    name.split('.').next().unwrap_or(&name)
                ),
                e => format!("script `{}`: {e}", self.source),
            })?;
        for variable in &self.variables {
            if !variable.assigned {
                continue;
            }
            let Some(value) = variable.value.as_ref().and_then(from_eval) else {
                return Err(format!(
                    "script `{}`: `{}` was given no value",
                    self.source, variable.binding.identifier
                ));
            };
            table
                .write_entry(variable.binding.id, value)
                .map_err(|e| format!("script `{}`: {e}", self.source))?;
        }
        Ok(result)
    }
}

/// The blackboard value of an evalexpr value; `None` for `Empty` (an assignment's value).
fn from_eval(value: &EvalValue) -> Option<Value> {
    Some(match value {
        EvalValue::Boolean(b) => Value::Bool(*b),
        EvalValue::Int(i) => Value::Int(*i),
        EvalValue::Float(f) => Value::Float(*f),
        EvalValue::String(s) => Value::String(s.clone()),
        EvalValue::Tuple(items) => Value::List(items.iter().map(from_eval).collect::<Option<_>>()?),
        EvalValue::Empty => return None,
    })
}

/// The evalexpr context of one run: the script's variables, assignable, builtins on.
struct Variables<'a>(&'a mut [Variable]);

impl Context for Variables<'_> {
    type NumericTypes = DefaultNumericTypes;

    fn get_value(&self, identifier: &str) -> Option<&EvalValue> {
        self.0
            .iter()
            .find(|v| v.binding.identifier == identifier)
            .and_then(|v| v.value.as_ref())
    }

    fn call_function(&self, identifier: &str, _: &EvalValue) -> EvalexprResult<EvalValue> {
        Err(EvalexprError::FunctionIdentifierNotFound(
            identifier.to_string(),
        ))
    }

    fn are_builtin_functions_disabled(&self) -> bool {
        false
    }

    fn set_builtin_functions_disabled(&mut self, disabled: bool) -> EvalexprResult<()> {
        if disabled {
            Err(EvalexprError::BuiltinFunctionsCannotBeDisabled)
        } else {
            Ok(())
        }
    }
}

impl ContextWithMutableVariables for Variables<'_> {
    fn set_value(&mut self, identifier: String, value: EvalValue) -> EvalexprResult<()> {
        match self
            .0
            .iter_mut()
            .find(|v| v.binding.identifier == identifier)
        {
            Some(variable) => {
                variable.value = Some(value);
                variable.assigned = true;
                Ok(())
            }
            None => Err(EvalexprError::VariableIdentifierNotFound(identifier)),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reads_and_writes_are_told_apart() {
        let (mut reads, writes) = entries_used("a = b + 1; c += a; d = \"x\"").unwrap();
        reads.sort();
        assert_eq!(reads, ["a", "b", "c"]);
        assert_eq!(writes, ["a", "c", "d"]);
    }

    #[test]
    fn malformed_scripts_are_refused() {
        for bad in ["", "a = ", "1 = 2", "a.b = 1", "a = (1"] {
            assert!(entries_used(bad).is_err(), "{bad}");
        }
        assert!(entries_used("a = 1;").is_ok());
    }
}
