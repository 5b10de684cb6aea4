//! The loader's shared phrasing and literal reading: `$` references, identifiers, literals,
//! and the words of its YAML-only hints (shapes, examples). The words of the rules a
//! programmatic tree shares are in `crate::validate`.

use crate::def::Span;
use crate::node::{Category, NodeSpec};
use crate::value::Value;
use crate::yaml::diagnostics::Diagnostic;
use crate::yaml::spanned::{Yaml, YamlData};

/// `$key` or `$key.field…` → (key, fields); `None` when malformed.
pub fn parse_ref(s: &str) -> Option<(String, Vec<String>)> {
    let body = s.strip_prefix('$')?;
    let mut parts = body.split('.');
    let key = parts.next()?;
    if !is_identifier(key) {
        return None;
    }
    let fields: Vec<String> = parts.map(str::to_string).collect();
    if fields.iter().all(|f| is_identifier(f)) {
        Some((key.to_string(), fields))
    } else {
        None
    }
}

/// Letters, digits and `_`, not starting with a digit.
pub fn is_identifier(s: &str) -> bool {
    let mut chars = s.chars();
    chars
        .next()
        .is_some_and(|c| c.is_ascii_alphabetic() || c == '_')
        && chars.all(|c| c.is_ascii_alphanumeric() || c == '_')
}

pub(super) fn invalid_ref(span: &Span, s: &str) -> Diagnostic {
    Diagnostic::error(span, format!("invalid blackboard reference `{s}`")).with_hint(
        "a reference is `$key` or `$key.field` (letters, digits and `_`); write `$$` for a literal `$`",
    )
}

pub(super) fn invalid_name(span: &Span, what: &str, name: &str) -> Diagnostic {
    Diagnostic::error(span, format!("invalid {what} name `{name}`"))
        .with_hint("names are letters, digits and `_`, not starting with a digit")
}

/// A YAML value as a literal [`Value`]; `$` strings inside it must be escaped.
pub fn literal(v: &Yaml) -> Result<Value, Diagnostic> {
    Ok(match &v.data {
        YamlData::Null => {
            return Err(Diagnostic::error(&v.span, "missing value")
                .with_hint("write a value after the `:`"))
        }
        YamlData::Bool(b) => Value::Bool(*b),
        YamlData::Int(i) => Value::Int(*i),
        YamlData::Float(f) => Value::Float(*f),
        YamlData::String(s) => match s.strip_prefix('$') {
            Some(rest) if rest.starts_with('$') => Value::String(rest.to_string()),
            Some(_) => {
                return Err(Diagnostic::error(
                    &v.span,
                    format!("`{s}`: a blackboard reference must be a whole parameter value"),
                )
                .with_hint("write `$$` for a literal `$`"))
            }
            None => Value::String(s.clone()),
        },
        YamlData::Seq(items) => Value::List(items.iter().map(literal).collect::<Result<_, _>>()?),
        YamlData::Map(entries) => Value::Map(
            entries
                .iter()
                .map(|(k, v)| Ok((k.text.clone(), literal(v)?)))
                .collect::<Result<_, Diagnostic>>()?,
        ),
    })
}

pub(super) fn shape(category: Category) -> &'static str {
    match category {
        Category::Control => "a list of children or a map with `children`",
        Category::Decorator => "a map with `child`",
        Category::Action | Category::Condition => "a map of parameters",
    }
}

/// A one-line example of how to write a node of this kind.
pub(super) fn example(spec: &NodeSpec) -> String {
    let params: Vec<String> = spec
        .ports
        .iter()
        .filter(|p| p.required)
        .map(|p| format!("{}: …", p.name))
        .collect();
    let kind = spec.kind;
    match spec.category {
        Category::Control if params.is_empty() => format!("write `{kind}: [ child, child, … ]`"),
        Category::Control => format!(
            "write `{kind}: {{ {}, children: [ … ] }}`",
            params.join(", ")
        ),
        Category::Decorator if params.is_empty() => format!("write `{kind}: {{ child: NODE }}`"),
        Category::Decorator => format!("write `{kind}: {{ {}, child: NODE }}`", params.join(", ")),
        _ if params.is_empty() => format!("write `{kind}` or `{kind}: {{ name: … }}`"),
        _ => format!("write `{kind}: {{ {} }}`", params.join(", ")),
    }
}
