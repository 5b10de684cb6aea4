//! A loaded sous tree → BehaviorTree.CPP v4 XML: built-ins as their BT.CPP nodes, subtrees as
//! `<BehaviorTree>`s, every other kind as a CamelCase node declared with its ports in a
//! `<TreeNodesModel>`, so Groot2 opens the file and `sous import` reads it back.

use std::collections::BTreeMap;
use std::fmt::Write;

use super::{by_kind, camel_case, script_to_btcpp, Conv, Note, MAX_SWITCH_CASES};
use crate::def::{NodeDef, ParamValue, Span, TreeDef};
use crate::node::Category;
use crate::ports::PortDirection;
use crate::value::Value;
use crate::yaml::loader::{Catalog, SUBTREE_KIND};

/// The XML and what could not be carried over exactly (each at the YAML place it concerns).
#[derive(Debug)]
pub struct Exported {
    /// The BT.CPP v4 XML document.
    pub xml: String,
    /// What was approximated or left out; none is an error (errors make the export fail).
    pub warnings: Vec<Note>,
}

/// Writes `tree` as BT.CPP v4 XML. Errors are what BT.CPP cannot express at all (a `switch`
/// of more than six cases).
pub fn export(tree: &TreeDef, catalog: &dyn Catalog) -> Result<Exported, Vec<Note>> {
    let mut exporter = Exporter {
        catalog,
        notes: Vec::new(),
        models: BTreeMap::new(),
    };
    let mut main_id = tree.name.clone().unwrap_or_else(|| "MainTree".into());
    while tree.subtrees.contains_key(&main_id) {
        main_id.push_str("_main");
    }
    let mut xml = String::from("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n");
    let _ = writeln!(
        xml,
        "<root BTCPP_format=\"4\" main_tree_to_execute=\"{}\">",
        attr(&main_id)
    );
    // BT.CPP's host program sets the initial entries; the XML has no place for them, so they
    // go in an element of sous's own, which BT.CPP and Groot2 skip.
    if !tree.blackboard.is_empty() {
        xml.push_str("  <SousBlackboard>\n");
        for (key, value) in &tree.blackboard {
            let value = match value {
                Value::Bool(_) | Value::Int(_) | Value::Float(_) | Value::String(_) => {
                    literal(value)
                }
                other => format!("json:{}", crate::yaml::json::value_to_json(other)),
            };
            let _ = writeln!(
                xml,
                "    <Entry key=\"{}\" type=\"{}\" value=\"{}\"/>",
                attr(key),
                tree.blackboard[key].value_type().name(),
                attr(&value)
            );
        }
        xml.push_str("  </SousBlackboard>\n");
    }
    exporter.behavior_tree(&mut xml, &main_id, &tree.root);
    for (name, sub) in &tree.subtrees {
        exporter.behavior_tree(&mut xml, name, &sub.root);
    }
    xml.push_str("  <TreeNodesModel>\n");
    for (name, sub) in &tree.subtrees {
        let _ = writeln!(xml, "    <SubTree ID=\"{}\">", attr(name));
        for (port, direction) in &sub.ports {
            let _ = writeln!(
                xml,
                "      <{} name=\"{}\"/>",
                port_tag(*direction),
                attr(port)
            );
        }
        xml.push_str("    </SubTree>\n");
    }
    for (tag, model) in &exporter.models {
        let _ = writeln!(xml, "    <{} ID=\"{}\">", model.category, attr(tag));
        for p in &model.ports {
            let _ = write!(
                xml,
                "      <{} name=\"{}\" type=\"{}\"",
                port_tag(p.direction),
                attr(&p.name),
                attr(&p.ty)
            );
            if let Some(default) = &p.default {
                let _ = write!(xml, " default=\"{}\"", attr(default));
            }
            if p.doc.is_empty() {
                xml.push_str("/>\n");
            } else {
                let _ = writeln!(xml, ">{}</{}>", text(&p.doc), port_tag(p.direction));
            }
        }
        let _ = writeln!(xml, "    </{}>", model.category);
    }
    xml.push_str("  </TreeNodesModel>\n</root>\n");
    if exporter.notes.iter().any(|n| n.error) {
        return Err(exporter.notes);
    }
    Ok(Exported {
        xml,
        warnings: exporter.notes,
    })
}

struct ModelPort {
    name: String,
    direction: PortDirection,
    ty: String,
    default: Option<String>,
    doc: String,
}

struct Model {
    category: &'static str,
    ports: Vec<ModelPort>,
}

struct Exporter<'a> {
    catalog: &'a dyn Catalog,
    notes: Vec<Note>,
    /// Node kinds BT.CPP does not have, by XML tag, for `<TreeNodesModel>`.
    models: BTreeMap<String, Model>,
}

fn port_tag(direction: PortDirection) -> &'static str {
    match direction {
        PortDirection::In => "input_port",
        PortDirection::Out => "output_port",
        PortDirection::InOut => "inout_port",
    }
}

impl Exporter<'_> {
    fn warn(&mut self, span: &Span, message: impl Into<String>) {
        self.notes.push(Note {
            span: span.clone(),
            message: message.into(),
            error: false,
        });
    }

    fn behavior_tree(&mut self, xml: &mut String, id: &str, root: &NodeDef) {
        let _ = writeln!(xml, "  <BehaviorTree ID=\"{}\">", attr(id));
        self.node(xml, root, 2);
        xml.push_str("  </BehaviorTree>\n");
    }

    fn node(&mut self, xml: &mut String, def: &NodeDef, depth: usize) {
        let pad = "  ".repeat(depth);
        let (tag, attrs) = self.element(def);
        let _ = write!(xml, "{pad}<{tag}");
        if let Some(name) = &def.name {
            let _ = write!(xml, " name=\"{}\"", attr(name));
        }
        for (k, v) in &attrs {
            let _ = write!(xml, " {k}=\"{}\"", attr(v));
        }
        for c in &def.conditions {
            let _ = write!(
                xml,
                " {}=\"{}\"",
                c.kind.btcpp(),
                attr(&script_to_btcpp(&c.code))
            );
        }
        if def.children.is_empty() {
            xml.push_str("/>\n");
            return;
        }
        xml.push_str(">\n");
        for child in &def.children {
            self.node(xml, child, depth + 1);
        }
        let _ = writeln!(xml, "{pad}</{tag}>");
    }

    /// The XML tag and attributes of a node (besides `name` and the conditions).
    fn element(&mut self, def: &NodeDef) -> (String, Vec<(String, String)>) {
        let mut attrs = Vec::new();
        if def.kind == SUBTREE_KIND {
            for (k, p) in &def.params {
                let key = if k == "tree" { "ID" } else { k.as_str() };
                attrs.push((key.to_string(), self.value(&p.value, &p.span)));
            }
            attrs.sort_by_key(|(k, _)| k != "ID");
            return ("SubTree".into(), attrs);
        }
        if def.kind == "check" {
            if let Some(p) = def.params.get("expr") {
                attrs.push(("code".into(), self.code(&p.value, &p.span)));
            }
            return ("ScriptCondition".into(), attrs);
        }
        if def.kind == "switch" {
            return self.switch(def);
        }
        if let Some(b) = by_kind(&def.kind) {
            for (k, p) in &def.params {
                let Some(map) = b.ports.iter().find(|m| m.port == k) else {
                    self.warn(
                        &p.span,
                        format!("`{k}` of `{}` has no BT.CPP attribute: dropped", def.kind),
                    );
                    continue;
                };
                let text = match (map.conv, &p.value) {
                    (_, ParamValue::Ref { .. }) if map.conv == Conv::Millis => {
                        self.warn(&p.span, format!("`{k}` is a reference: BT.CPP reads `{}` from it in milliseconds, sous in seconds", map.xml));
                        self.value(&p.value, &p.span)
                    }
                    (Conv::Millis, ParamValue::Literal(v)) => {
                        let ms = v.as_f64().unwrap_or(0.0) * 1000.0;
                        if (ms - ms.round()).abs() > 1e-6 {
                            self.warn(
                                &p.span,
                                format!("{ms} ms is not a whole number of milliseconds: rounded"),
                            );
                        }
                        format!("{}", ms.round() as i64)
                    }
                    (Conv::Expression | Conv::Script, v) => self.code(v, &p.span),
                    (Conv::Status, ParamValue::Literal(Value::String(s))) => s.to_ascii_uppercase(),
                    (_, v) => self.value(v, &p.span),
                };
                attrs.push((map.xml.to_string(), text));
            }
            let tag = if def.kind == "loop" {
                loop_tag(def)
            } else {
                b.xml
            };
            return (tag.to_string(), attrs);
        }
        let tag = camel_case(&def.kind);
        for (k, p) in &def.params {
            attrs.push((k.clone(), self.value(&p.value, &p.span)));
        }
        self.declare(&tag, def);
        (tag, attrs)
    }

    fn switch(&mut self, def: &NodeDef) -> (String, Vec<(String, String)>) {
        let mut attrs = Vec::new();
        if let Some(p) = def.params.get("variable") {
            attrs.push(("variable".into(), self.value(&p.value, &p.span)));
        }
        let cases = match def.params.get("cases").map(|p| &p.value) {
            Some(ParamValue::Literal(Value::List(items))) => items.clone(),
            _ => Vec::new(),
        };
        if !(2..=MAX_SWITCH_CASES).contains(&cases.len()) {
            self.notes.push(Note {
                span: def.span.clone(),
                message: format!(
                    "a `switch` of {} cases has no BT.CPP node (Switch2 to Switch{MAX_SWITCH_CASES})",
                    cases.len()
                ),
                error: true,
            });
        }
        for (i, case) in cases.iter().enumerate() {
            attrs.push((format!("case_{}", i + 1), literal(case)));
        }
        (format!("Switch{}", cases.len()), attrs)
    }

    /// Declares a kind BT.CPP lacks, with the ports the registry gives it.
    fn declare(&mut self, tag: &str, def: &NodeDef) {
        if self.models.contains_key(tag) {
            return;
        }
        let spec = self.catalog.spec(&def.kind);
        let category = match spec.map(|s| s.category) {
            Some(Category::Action) => "Action",
            Some(Category::Condition) => "Condition",
            Some(Category::Control) => "Control",
            Some(Category::Decorator) => "Decorator",
            None => match def.children.len() {
                0 => "Action",
                1 => "Decorator",
                _ => "Control",
            },
        };
        let ports = match spec {
            Some(spec) => spec
                .ports
                .iter()
                .map(|p| ModelPort {
                    name: p.name.to_string(),
                    direction: p.direction,
                    ty: p.ty.name().to_string(),
                    default: p.default.as_ref().map(literal),
                    doc: p.doc.to_string(),
                })
                .collect(),
            None => def
                .params
                .iter()
                .map(|(k, p)| ModelPort {
                    name: k.clone(),
                    direction: PortDirection::In,
                    ty: match &p.value {
                        ParamValue::Literal(v) => v.value_type().name().to_string(),
                        ParamValue::Ref { .. } => "any".into(),
                    },
                    default: None,
                    doc: String::new(),
                })
                .collect(),
        };
        self.models
            .insert(tag.to_string(), Model { category, ports });
    }

    fn value(&mut self, value: &ParamValue, span: &Span) -> String {
        match value {
            ParamValue::Ref { key, fields } if fields.is_empty() => format!("{{{key}}}"),
            ParamValue::Ref { key, fields } => {
                self.warn(span, format!("BT.CPP has no field access: `${key}.{}` is written `{{{key}.{}}}`, which only `sous import` reads", fields.join("."), fields.join(".")));
                format!("{{{key}.{}}}", fields.join("."))
            }
            ParamValue::Literal(v) => {
                let text = literal(v);
                if text.starts_with('{') && text.ends_with('}') {
                    self.warn(
                        span,
                        format!("the literal `{text}` reads as a blackboard reference in BT.CPP"),
                    );
                }
                text
            }
        }
    }

    fn code(&mut self, value: &ParamValue, span: &Span) -> String {
        match value {
            ParamValue::Literal(Value::String(code)) => script_to_btcpp(code),
            other => self.value(other, span),
        }
    }
}

/// BT.CPP's loops are typed: the one for the queue's elements (strings when not literal).
fn loop_tag(def: &NodeDef) -> &'static str {
    let Some(ParamValue::Literal(Value::List(items))) = def.params.get("queue").map(|p| &p.value)
    else {
        return "LoopString";
    };
    let all = |f: fn(&Value) -> bool| !items.is_empty() && items.iter().all(f);
    if all(|v| matches!(v, Value::Int(_))) {
        "LoopInt"
    } else if all(|v| matches!(v, Value::Int(_) | Value::Float(_))) {
        "LoopDouble"
    } else if all(|v| matches!(v, Value::Bool(_))) {
        "LoopBool"
    } else {
        "LoopString"
    }
}

/// A literal as BT.CPP's string conversions read it: lists as `a;b;c`, maps and poses as JSON
/// after `json:`.
fn literal(value: &Value) -> String {
    match value {
        Value::Bool(b) => b.to_string(),
        Value::Int(i) => i.to_string(),
        Value::Float(f) => format!("{f:?}"),
        Value::String(s) => s.clone(),
        Value::Vector3(v) => v
            .iter()
            .map(|x| format!("{x:?}"))
            .collect::<Vec<_>>()
            .join(";"),
        Value::List(items) => items.iter().map(literal).collect::<Vec<_>>().join(";"),
        Value::Pose(_) | Value::Map(_) => {
            format!("json:{}", crate::yaml::json::value_to_json(value))
        }
    }
}

/// Text of an attribute value, escaped.
fn attr(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\n' => out.push_str("&#10;"),
            '\t' => out.push_str("&#9;"),
            '\r' => out.push_str("&#13;"),
            c => out.push(c),
        }
    }
    out
}

/// Element text, escaped.
fn text(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}
