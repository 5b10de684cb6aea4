//! The semantic rules of a tree and their words: a node kind is known, a port is one of its
//! kind's, a literal fits its port, a subtree is declared and so are its ports, no subtree
//! contains itself. The YAML loader and the builder of a programmatic `TreeDef` both ask here,
//! so one mistake reads the same whichever way the tree was written.

pub(crate) mod suggest;

use std::collections::BTreeMap;

use crate::def::Span;
use crate::node::NodeSpec;
use crate::ports::{PortDecl, PortDirection};
use crate::value::{Value, ValueType};
use suggest::{did_you_mean, quoted};

/// The node kinds a tree is checked against. The engine's `Registry` is one; anything that
/// can describe node kinds by their [`NodeSpec`] can be.
pub trait Catalog {
    /// The spec of `kind`, `None` when the catalog has no such kind.
    fn spec(&self, kind: &str) -> Option<&NodeSpec>;
    /// Every kind, sorted.
    fn kinds(&self) -> Vec<&str>;
}

impl<W> Catalog for crate::registry::Registry<W> {
    fn spec(&self, kind: &str) -> Option<&NodeSpec> {
        crate::registry::Registry::spec(self, kind)
    }

    fn kinds(&self) -> Vec<&str> {
        crate::registry::Registry::kinds(self).collect()
    }
}

/// The kind of the node that instantiates a subtree (`subtree: { tree: NAME, port: $ref }`).
pub const SUBTREE_KIND: &str = "subtree";

/// A rule a tree breaks: the message, and a hint saying how to fix it. Where it is comes from
/// the caller (a YAML span, or the span a `TreeDef` carries).
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Problem {
    pub(crate) message: String,
    pub(crate) hint: Option<String>,
}

impl Problem {
    fn new(message: String) -> Self {
        Problem {
            message,
            hint: None,
        }
    }

    fn hint(mut self, hint: String) -> Self {
        self.hint = Some(hint);
        self
    }
}

/// `kind` must be a kind of `catalog` (or `subtree`).
pub(crate) fn node_spec<'c>(catalog: &'c dyn Catalog, kind: &str) -> Result<&'c NodeSpec, Problem> {
    catalog
        .spec(kind)
        .ok_or_else(|| unknown_kind(catalog, kind))
}

/// The words for a kind `catalog` does not know.
pub(crate) fn unknown_kind(catalog: &dyn Catalog, kind: &str) -> Problem {
    let mut kinds = catalog.kinds();
    if !kinds.contains(&SUBTREE_KIND) {
        kinds.push(SUBTREE_KIND);
    }
    let hint = did_you_mean(kind, kinds.iter().copied())
        .unwrap_or_else(|| "`sous schema` lists every node kind and its ports".to_string());
    Problem::new(format!("unknown node kind `{kind}`")).hint(hint)
}

/// A parameter `name` of a `spec.kind` node must be one of its ports.
pub(crate) fn port<'s>(spec: &'s NodeSpec, name: &str) -> Result<&'s PortDecl, Problem> {
    spec.find_port(name).ok_or_else(|| {
        let names = spec.ports.iter().map(|p| p.name);
        let hint = did_you_mean(name, names.clone()).unwrap_or_else(|| {
            if spec.ports.is_empty() {
                format!("`{}` has no ports", spec.kind)
            } else {
                format!("`{}` has the ports {}", spec.kind, quoted(names))
            }
        });
        Problem::new(format!("unknown port `{name}` of `{}`", spec.kind)).hint(hint)
    })
}

/// A required port without a default must be given.
pub(crate) fn missing_port(kind: &str, port: &PortDecl) -> Option<Problem> {
    (port.required && port.default.is_none()).then(|| {
        Problem::new(format!("`{kind}` is missing its port `{}`", port.name)).hint(format!(
            "`{}` ({}, {}): {}",
            port.name,
            port.direction.as_str(),
            port.ty,
            port.doc
        ))
    })
}

/// The port a parameter binds, as the checks of its value need it.
pub(crate) struct PortTarget<'a> {
    pub(crate) name: &'a str,
    pub(crate) direction: PortDirection,
    pub(crate) ty: ValueType,
    /// How messages name the node: `` `roll` `` or ``subtree `roll_stroke` ``.
    pub(crate) owner: &'a str,
    /// The node's declaration of the port (`None` for a subtree's ports): its bounds,
    /// choices and what its literal is.
    pub(crate) decl: Option<&'a PortDecl>,
}

/// Only an input port takes a literal: the others write, so they name an entry. `found`
/// describes the literal as its writer sees it (`the number `3``).
pub(crate) fn literal_direction(target: &PortTarget<'_>, found: &str) -> Result<(), Problem> {
    let PortTarget {
        name: port,
        direction,
        owner,
        ..
    } = *target;
    if direction == PortDirection::In {
        return Ok(());
    }
    Err(Problem::new(format!(
        "port `{port}` of {owner} is an {} port and needs a blackboard reference; found {found}",
        if direction == PortDirection::Out {
            "output"
        } else {
            "in-out"
        },
    ))
    .hint(format!(
        "write `{port}: ${port}` to name the entry it writes"
    )))
}

/// A literal must be of its port's type (after the widenings of [`Value::coerce`]); gives the
/// value the port holds.
pub(crate) fn literal_type(
    value: &Value,
    target: &PortTarget<'_>,
    found: &str,
) -> Result<Value, Problem> {
    let PortTarget {
        name: port,
        ty,
        owner,
        ..
    } = *target;
    value.coerce(ty).ok_or_else(|| {
        Problem::new(format!(
            "port `{port}` of {owner} expects {}; found {found}",
            type_words(ty)
        ))
        .hint(type_hint(ty))
    })
}

/// A number must be one (not NaN) and within its port's bounds.
pub(crate) fn literal_bounds(
    value: &Value,
    target: &PortTarget<'_>,
    found: &str,
) -> Result<(), Problem> {
    let x = match value {
        Value::Float(x) => *x,
        Value::Int(i) => *i as f64,
        _ => return Ok(()),
    };
    let bounds = target.decl.and_then(|d| d.bounds);
    let refused = if x.is_nan() {
        Some("a number, not NaN".to_string())
    } else {
        bounds.filter(|b| !b.admits(x)).map(|b| b.words())
    };
    match refused {
        Some(wanted) => Err(Problem::new(format!(
            "port `{}` of {} must be {wanted}; found {found}",
            target.name, target.owner
        ))),
        None => Ok(()),
    }
}

/// A string for a port with choices must be one of them (or several, joined by `|`).
pub(crate) fn literal_choice(text: &str, decl: &PortDecl, owner: &str) -> Result<(), Problem> {
    let Some(choices) = decl.choices else {
        return Ok(());
    };
    let Some(word) = choices.unknown(text).first().copied() else {
        return Ok(());
    };
    let hint = did_you_mean(word, choices.values.iter().copied()).unwrap_or_else(|| {
        format!(
            "{} {}",
            if choices.joined {
                "one or several of"
            } else {
                "one of"
            },
            quoted(choices.values.iter().copied())
        ) + if choices.joined {
            ", joined by `|`"
        } else {
            ""
        }
    });
    Err(Problem::new(format!(
        "port `{}` of {owner} does not take `{word}`",
        decl.name
    ))
    .hint(hint))
}

/// A `subtree` node must name the subtree it runs.
pub(crate) fn missing_subtree_name() -> Problem {
    Problem::new("`subtree` is missing `tree: NAME`".to_string())
        .hint("name the subtree to run, declared under `subtrees:`".to_string())
}

/// The name of the subtree a `subtree` node runs is a string; `found` is what was written.
pub(crate) fn subtree_name_type(found: &str) -> Problem {
    Problem::new(format!("`tree` must be a subtree name; found {found}"))
}

/// A `subtree` node must name a declared subtree: one of `declared`, by name.
pub(crate) fn subtree<'t, T>(
    declared: &'t BTreeMap<String, T>,
    name: &str,
) -> Result<&'t T, Problem> {
    declared.get(name).ok_or_else(|| {
        let known = declared.keys().map(String::as_str);
        let hint = did_you_mean(name, known.clone()).unwrap_or_else(|| {
            if declared.is_empty() {
                "declare it under `subtrees:` (or `include:` a file that does)".to_string()
            } else {
                format!("the subtrees are {}", quoted(known))
            }
        });
        Problem::new(format!("unknown subtree `{name}`")).hint(hint)
    })
}

/// A parameter `port` of a `subtree` node must be a port subtree `name` declares.
pub(crate) fn subtree_port(
    name: &str,
    ports: &BTreeMap<String, PortDirection>,
    port: &str,
) -> Result<PortDirection, Problem> {
    ports.get(port).copied().ok_or_else(|| {
        let known = ports.keys().map(String::as_str);
        let hint = did_you_mean(port, known.clone()).unwrap_or_else(|| {
            if ports.is_empty() {
                format!("declare it: `{name}: {{ ports: {{ {port}: in }} }}`")
            } else {
                format!("its ports are {}", quoted(known))
            }
        });
        Problem::new(format!(
            "subtree `{name}` does not declare the port `{port}`"
        ))
        .hint(hint)
    })
}

/// A subtree that reaches itself through `subtree` nodes would instantiate forever. `uses`
/// maps each subtree to the subtrees its `subtree` nodes name, each with the node's place.
/// One depth-first search over that graph; each edge back onto the search path closes a
/// cycle and is reported at the `subtree` node that closes it.
pub(crate) fn recursion(uses: &BTreeMap<String, Vec<(String, Span)>>) -> Vec<(Span, Problem)> {
    #[derive(Clone, Copy, PartialEq)]
    enum Mark {
        OnPath,
        Done,
    }
    let mut found = Vec::new();
    let mut marks: BTreeMap<&str, Mark> = BTreeMap::new();
    for start in uses.keys() {
        if marks.contains_key(start.as_str()) {
            continue;
        }
        let mut path: Vec<(&str, usize)> = vec![(start, 0)];
        marks.insert(start, Mark::OnPath);
        while let Some((current, next)) = path.last().copied() {
            let edges = uses.get(current).map(Vec::as_slice).unwrap_or(&[]);
            let Some((target, span)) = edges.get(next) else {
                marks.insert(current, Mark::Done);
                path.pop();
                continue;
            };
            if let Some(last) = path.last_mut() {
                last.1 += 1;
            }
            match marks.get(target.as_str()) {
                Some(Mark::OnPath) => {
                    let from = path.iter().position(|(n, _)| *n == target).unwrap_or(0);
                    let mut cycle: Vec<&str> = path[from..].iter().map(|(n, _)| *n).collect();
                    cycle.push(target);
                    found.push((
                        span.clone(),
                        Problem::new(format!("recursive subtree: {}", cycle.join(" → "))).hint(
                            "a subtree cannot contain itself; loop with `repeat` or `retry` instead"
                                .to_string(),
                        ),
                    ));
                }
                Some(Mark::Done) => {}
                None => {
                    marks.insert(target, Mark::OnPath);
                    path.push((target, 0));
                }
            }
        }
    }
    found
}

/// How messages name a type: "expects {}".
pub(crate) fn type_words(ty: ValueType) -> &'static str {
    match ty {
        ValueType::Any => "any value",
        ValueType::Bool => "a boolean",
        ValueType::Int => "an integer",
        ValueType::Float => "a number",
        ValueType::String => "a string",
        ValueType::Vector3 => "a vector3",
        ValueType::Pose => "a pose",
        ValueType::List => "a list",
        ValueType::Map => "a map",
    }
}

/// How to write a literal of a type.
fn type_hint(ty: ValueType) -> String {
    match ty {
        ValueType::Bool => "write `true` or `false`".into(),
        ValueType::Int => {
            "write a whole number such as `3` (-1 means forever where allowed)".into()
        }
        ValueType::Float => "write a number in SI units, such as `0.05`".into(),
        ValueType::String => "quote it to make it a string: `\"…\"`".into(),
        ValueType::Vector3 => "write three numbers in metres: `[x, y, z]`".into(),
        ValueType::Pose => "write `{ position: [x, y, z], orientation: [w, x, y, z] }`".into(),
        ValueType::List => "write a list: `[a, b]`".into(),
        ValueType::Map => "write a map: `{ key: value }`".into(),
        ValueType::Any => "a `$key` reference or a literal".into(),
    }
}

/// A literal as messages describe it, in the words a YAML value gets (`the number `3``), so a
/// programmatic tree's mistake reads as the file's would.
pub(crate) fn describe(value: &Value) -> String {
    match value {
        Value::Bool(b) => format!("the boolean `{b}`"),
        Value::Int(i) => format!("the number `{i}`"),
        Value::Float(f) => format!("the number `{f}`"),
        Value::String(s) => format!("the string `{s}`"),
        Value::Vector3(_) => "a vector3".into(),
        Value::Pose(_) => "a pose".into(),
        Value::List(_) => "a list".into(),
        Value::Map(_) => "a map".into(),
    }
}

#[cfg(test)]
mod tests;
