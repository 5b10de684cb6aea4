//! Writes a `TreeDef` as a tree file in the house style (leaves on one line in flow style,
//! composites in block style), so that what `sous import` produces reads like a hand-written
//! tree and loads back to the same definition.

use std::collections::BTreeMap;
use std::fmt::Write;

use crate::def::{NodeDef, ParamValue, TreeDef};
use crate::node::Category;
use crate::value::Value;
use crate::yaml::loader::{is_identifier, SUBTREE_KIND};

/// The family of a node kind, when known: decides between `child` and `children`.
pub type Families<'a> = dyn Fn(&str) -> Option<Category> + 'a;

/// The tree file for `tree`, after `header` (comment lines, without `#`). Kinds of unknown
/// family are written by their number of children: one is a decorator's `child`.
pub fn tree_file(tree: &TreeDef, families: &Families<'_>, header: &[String]) -> String {
    let mut out = String::new();
    for line in header {
        let _ = writeln!(out, "# {line}");
    }
    if let Some(name) = &tree.name {
        let _ = writeln!(out, "name: {}", string(name));
    }
    if !tree.blackboard.is_empty() {
        out.push_str("blackboard:\n");
        for (key, value) in &tree.blackboard {
            let _ = writeln!(out, "  {}: {}", key_text(key), value_text(value));
        }
    }
    out.push_str("tree:\n");
    indented(&mut out, &node_lines(&tree.root, families), "  ");
    if !tree.subtrees.is_empty() {
        out.push_str("subtrees:\n");
        for (name, sub) in &tree.subtrees {
            let _ = writeln!(out, "  {}:", key_text(name));
            if !sub.ports.is_empty() {
                let ports: Vec<String> = sub
                    .ports
                    .iter()
                    .map(|(p, d)| format!("{}: {}", key_text(p), d.as_str()))
                    .collect();
                let _ = writeln!(out, "    ports: {{ {} }}", ports.join(", "));
            }
            out.push_str("    tree:\n");
            indented(&mut out, &node_lines(&sub.root, families), "      ");
        }
    }
    out
}

fn indented(out: &mut String, lines: &[String], pad: &str) {
    for line in lines {
        let _ = writeln!(out, "{pad}{line}");
    }
}

/// The node as lines, to be placed where a node value goes (after `- `, under `child:`).
fn node_lines(def: &NodeDef, families: &Families<'_>) -> Vec<String> {
    let mut entries: Vec<(String, String)> = Vec::new();
    if let Some(name) = &def.name {
        entries.push(("name".into(), string(name)));
    }
    // `tree` first on a subtree node: it says what the other parameters are.
    let mut params: Vec<(&String, &ParamValue)> =
        def.params.iter().map(|(k, p)| (k, &p.value)).collect();
    params.sort_by_key(|(k, _)| (k.as_str() != "tree" || def.kind != SUBTREE_KIND, *k));
    for (key, value) in params {
        entries.push((key_text(key), param_text(value)));
    }
    for condition in &def.conditions {
        entries.push((condition.kind.key().into(), string(&condition.code)));
    }
    let kind = key_text(&def.kind);
    if def.children.is_empty() {
        if entries.is_empty() {
            return vec![kind];
        }
        let inner: Vec<String> = entries.iter().map(|(k, v)| format!("{k}: {v}")).collect();
        return vec![format!("{kind}: {{ {} }}", inner.join(", "))];
    }
    let category = families(&def.kind);
    let decorator = match category {
        Some(c) => c == Category::Decorator,
        None => def.children.len() == 1,
    };
    let mut lines = vec![format!("{kind}:")];
    if decorator {
        lines.extend(entries.iter().map(|(k, v)| format!("  {k}: {v}")));
        let child = node_lines(&def.children[0], families);
        // Only a bare kind fits on the `child:` line; `child: wait: {…}` is not YAML.
        if child.len() == 1 && !child[0].contains(':') {
            lines.push(format!("  child: {}", child[0]));
        } else {
            lines.push("  child:".into());
            lines.extend(child.iter().map(|l| format!("    {l}")));
        }
        return lines;
    }
    let item_pad = if entries.is_empty() {
        ""
    } else {
        lines.extend(entries.iter().map(|(k, v)| format!("  {k}: {v}")));
        lines.push("  children:".into());
        "  "
    };
    for child in &def.children {
        for (i, line) in node_lines(child, families).iter().enumerate() {
            let lead = if i == 0 { "- " } else { "  " };
            lines.push(format!("{item_pad}  {lead}{line}"));
        }
    }
    lines
}

fn param_text(value: &ParamValue) -> String {
    match value {
        ParamValue::Ref { key, fields } => {
            let mut s = format!("${key}");
            for f in fields {
                s.push('.');
                s.push_str(f);
            }
            s
        }
        ParamValue::Literal(Value::String(s)) if s.starts_with('$') => string(&format!("${s}")),
        ParamValue::Literal(v) => value_text(v),
    }
}

/// A literal in flow style, read back as the same value by the loader.
pub fn value_text(value: &Value) -> String {
    match value {
        Value::Bool(b) => b.to_string(),
        Value::Int(i) => i.to_string(),
        Value::Float(f) => float(*f),
        Value::String(s) => string(s),
        Value::Vector3(v) => list(v.iter().map(|x| float(*x))),
        Value::Pose(p) => format!(
            "{{ position: {}, orientation: {} }}",
            list(p.position.iter().map(|x| float(*x))),
            list(p.orientation.iter().map(|x| float(*x)))
        ),
        Value::List(items) => list(items.iter().map(value_text)),
        Value::Map(map) => map_text(map),
    }
}

fn map_text(map: &BTreeMap<String, Value>) -> String {
    if map.is_empty() {
        return "{}".into();
    }
    let inner: Vec<String> = map
        .iter()
        .map(|(k, v)| format!("{}: {}", key_text(k), value_text(v)))
        .collect();
    format!("{{ {} }}", inner.join(", "))
}

fn list(items: impl Iterator<Item = String>) -> String {
    format!("[{}]", items.collect::<Vec<_>>().join(", "))
}

fn float(f: f64) -> String {
    if f.is_nan() {
        ".nan".into()
    } else if f.is_infinite() {
        if f > 0.0 { ".inf" } else { "-.inf" }.into()
    } else {
        // Debug keeps a decimal point (`2.0`), so the loader reads a float back.
        format!("{f:?}")
    }
}

fn key_text(key: &str) -> String {
    if is_identifier(key) && !reserved(key) {
        key.to_string()
    } else {
        quoted(key)
    }
}

/// A string that YAML reads back as this string: plain when it is a safe word, else quoted.
fn string(s: &str) -> String {
    let plain = !s.is_empty()
        && !reserved(s)
        && s.chars()
            .all(|c| c.is_ascii_alphanumeric() || "_./ ".contains(c))
        && s.starts_with(|c: char| c.is_ascii_alphabetic() || c == '_')
        && !s.ends_with(' ')
        && !s.contains("  ");
    if plain {
        s.to_string()
    } else {
        quoted(s)
    }
}

/// Words YAML 1.2 (core schema) or its older readers take for something else than a string.
fn reserved(s: &str) -> bool {
    matches!(
        s.to_ascii_lowercase().as_str(),
        "true" | "false" | "null" | "yes" | "no" | "on" | "off" | "y" | "n" | "~"
    ) || s.starts_with(".")
}

fn quoted(s: &str) -> String {
    let mut out = String::from("\"");
    for c in s.chars() {
        match c {
            '"' => out.push_str("\\\""),
            '\\' => out.push_str("\\\\"),
            '\n' => out.push_str("\\n"),
            '\t' => out.push_str("\\t"),
            '\r' => out.push_str("\\r"),
            c if c.is_control() => {
                let _ = write!(out, "\\u{:04x}", c as u32);
            }
            c => out.push(c),
        }
    }
    out.push('"');
    out
}
