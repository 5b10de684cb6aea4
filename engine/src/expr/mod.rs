//! Boolean expressions over blackboard entries (`check`, `precondition`, the `_skip_if`
//! family of pre-conditions), via evalexpr; the scripts that assign entries (`script`) and
//! a node's pre- and post-conditions built from both (`conditions`) are submodules.
//! Compiled once when the tree is built; identifiers (`force`, `stroke.start.x`) are resolved
//! to blackboard entry ids then, so a tick only converts the values the expression names. The
//! expressions are pure, so the result is kept and evalexpr (which allocates while
//! evaluating) runs again only when one of those values changed.

pub(crate) mod conditions;
pub(crate) mod script;

use evalexpr::{
    build_operator_tree, Context, DefaultNumericTypes, EvalexprError, EvalexprResult, Node,
    Value as EvalValue,
};

use crate::blackboard::BuildCx;
use crate::blackboard::{Blackboard, EntryId};
use crate::value::Value;

/// An identifier of an expression or a script (`force`, `stroke.start.x`), resolved to its
/// blackboard id when the tree is built.
pub(crate) struct Binding {
    /// The identifier as written.
    pub(crate) identifier: String,
    pub(crate) id: EntryId,
    /// Dotted fields after the entry name.
    fields: Vec<String>,
}

impl Binding {
    /// One binding per distinct identifier `tree` reads or writes.
    pub(crate) fn all(tree: &Node<DefaultNumericTypes>, cx: &mut BuildCx<'_>) -> Vec<Binding> {
        let mut bindings: Vec<Binding> = Vec::new();
        for identifier in tree.iter_variable_identifiers() {
            if bindings.iter().any(|b| b.identifier == identifier) {
                continue;
            }
            let mut parts = identifier.split('.');
            let key = parts.next().unwrap_or(identifier);
            bindings.push(Binding {
                identifier: identifier.to_string(),
                id: cx.entry_id(key),
                fields: parts.map(str::to_string).collect(),
            });
        }
        bindings
    }

    /// The identifier's current value, `None` when its entry was never written; `what`
    /// (`` expression `x > 1` ``) names the code in an error.
    pub(crate) fn read(
        &self,
        blackboard: &Blackboard,
        what: impl Fn() -> String,
    ) -> Result<Option<EvalValue>, String> {
        let Some(entry) = blackboard.value(self.id) else {
            return Ok(None);
        };
        if self.fields.is_empty() {
            return Ok(Some(to_eval(entry)));
        }
        let mut value = entry.clone();
        for field in &self.fields {
            value = value.field(field).ok_or_else(|| {
                format!("{}: `{}` has no field `{field}`", what(), self.identifier)
            })?;
        }
        Ok(Some(to_eval(&value)))
    }
}

struct Variable {
    binding: Binding,
    value: EvalValue,
}

pub(crate) struct Expression {
    source: String,
    tree: Node<DefaultNumericTypes>,
    variables: Vec<Variable>,
    /// The result for the current values of `variables`, once evaluated.
    last: Option<bool>,
}

/// Parses `source` as a condition: every operator with its operands (evalexpr itself parses
/// `x >= ` and only fails when evaluating), no assignment (a condition only reads). Returns
/// the parsed tree; the error names what is wrong.
fn parse(source: &str) -> Result<Node<DefaultNumericTypes>, String> {
    let tree = build_operator_tree::<DefaultNumericTypes>(source)
        .map_err(|e| format!("cannot parse expression `{source}`: {e}"))?;
    if tree.children().is_empty() {
        return Err(format!("expression `{source}` is empty"));
    }
    check_operands(&tree, false).map_err(|e| format!("expression `{source}`: {e}"))?;
    Ok(tree)
}

/// Checks that every operator of `node` has its operands; an assignment is refused unless
/// `assign` (scripts), and then must assign a whole entry (`x = 1`, not `x.y = 1`).
pub(crate) fn check_operands(node: &Node<DefaultNumericTypes>, assign: bool) -> Result<(), String> {
    use evalexpr::Operator::*;
    let operator = node.operator();
    let shown = operator.to_string();
    let operator = shown.trim();
    let wanted = match node.operator() {
        Add | Sub | Mul | Div | Mod | Exp | Eq | Neq | Gt | Lt | Geq | Leq | And | Or => Some(2),
        Not | Neg | FunctionIdentifier { .. } => Some(1),
        Assign | AddAssign | SubAssign | MulAssign | DivAssign | ModAssign | ExpAssign
        | AndAssign | OrAssign
            if assign =>
        {
            match node.children().first().map(Node::operator) {
                Some(VariableIdentifierWrite { identifier }) if !identifier.contains('.') => {
                    Some(2)
                }
                Some(VariableIdentifierWrite { identifier }) => {
                    return Err(format!(
                        "`{identifier}` assigns to a field; a script writes whole entries"
                    ))
                }
                _ => return Err(format!("`{operator}` needs an entry name on its left")),
            }
        }
        VariableIdentifierWrite { .. } if assign => None,
        Assign
        | AddAssign
        | SubAssign
        | MulAssign
        | DivAssign
        | ModAssign
        | ExpAssign
        | AndAssign
        | OrAssign
        | VariableIdentifierWrite { .. } => {
            return Err(format!(
                "`{operator}` assigns; a condition only reads entries (write them with \
                 `set_blackboard`)"
            ))
        }
        _ => None,
    };
    if let Some(n) = wanted {
        if node.children().len() != n {
            return Err(format!(
                "`{operator}` needs {n} operand{}, found {}",
                if n == 1 { "" } else { "s" },
                node.children().len()
            ));
        }
    }
    node.children()
        .iter()
        .try_for_each(|child| check_operands(child, assign))
}

/// The blackboard entries `source` reads (the part of each identifier before its first
/// `.`), once each, after checking it parses as a condition.
pub(crate) fn entries_read(source: &str) -> Result<Vec<String>, String> {
    let tree = parse(source)?;
    let mut keys: Vec<String> = Vec::new();
    for identifier in tree.iter_variable_identifiers() {
        let key = identifier.split('.').next().unwrap_or(identifier);
        if !keys.iter().any(|k| k == key) {
            keys.push(key.to_string());
        }
    }
    Ok(keys)
}

impl Expression {
    /// Parses `source`; a syntax error is returned as a message naming the expression.
    pub(crate) fn compile(source: &str, cx: &mut BuildCx<'_>) -> Result<Expression, String> {
        let tree = parse(source)?;
        let variables = Binding::all(&tree, cx)
            .into_iter()
            .map(|binding| Variable {
                binding,
                value: EvalValue::Empty,
            })
            .collect();
        Ok(Expression {
            source: source.to_string(),
            tree,
            variables,
            last: None,
        })
    }

    /// Evaluates the expression against the current blackboard.
    pub(crate) fn eval(&mut self, blackboard: &Blackboard) -> Result<bool, String> {
        for variable in &mut self.variables {
            let what = || format!("expression `{}`", self.source);
            let Some(converted) = variable.binding.read(blackboard, what)? else {
                return Err(format!(
                    "expression `{}`: blackboard entry `{}` was never written",
                    self.source,
                    blackboard.describe(variable.binding.id).1
                ));
            };
            if variable.value != converted {
                variable.value = converted;
                self.last = None;
            }
        }
        if let Some(result) = self.last {
            return Ok(result);
        }
        let scope = Variables(&self.variables);
        match self.tree.eval_with_context(&scope) {
            Ok(EvalValue::Boolean(b)) => {
                self.last = Some(b);
                Ok(b)
            }
            Ok(other) => Err(format!(
                "expression `{}` gives {other}, not true or false",
                self.source
            )),
            Err(e) => Err(format!("expression `{}`: {e}", self.source)),
        }
    }
}

/// Scalars map one to one; vectors, poses and lists become tuples of their components.
pub(crate) fn to_eval(value: &Value) -> EvalValue {
    match value {
        Value::Bool(b) => EvalValue::Boolean(*b),
        Value::Int(i) => EvalValue::Int(*i),
        Value::Float(f) => EvalValue::Float(*f),
        Value::String(s) => EvalValue::String(s.clone()),
        Value::Vector3(v) => EvalValue::Tuple(v.iter().map(|c| EvalValue::Float(*c)).collect()),
        Value::Pose(p) => EvalValue::Tuple(
            p.position
                .iter()
                .chain(p.orientation.iter())
                .map(|c| EvalValue::Float(*c))
                .collect(),
        ),
        Value::List(items) => EvalValue::Tuple(items.iter().map(to_eval).collect()),
        Value::Map(_) => EvalValue::Empty,
    }
}

/// The evalexpr context: the expression's own variables, read-only, builtin functions on.
struct Variables<'a>(&'a [Variable]);

impl Context for Variables<'_> {
    type NumericTypes = DefaultNumericTypes;

    fn get_value(&self, identifier: &str) -> Option<&EvalValue> {
        self.0
            .iter()
            .find(|v| v.binding.identifier == identifier)
            .map(|v| &v.value)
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
