//! Subtrees: the headers under `subtrees:` (read before any body, so that nodes can check
//! references to them) and `subtree` nodes with their port remapping.

use std::collections::BTreeMap;

use super::words::{invalid_name, is_identifier};
use super::{Loader, TreeCx, SUBTREE_KIND};
use crate::def::{NodeDef, Param, ParamValue, Span};
use crate::ports::PortDirection;
use crate::validate::PortTarget;
use crate::value::{Value, ValueType};
use crate::yaml::diagnostics::Diagnostic;
use crate::yaml::spanned::{Key, Yaml, YamlData};

/// A subtree's header, known before any body is read so nodes can check references to it.
pub(super) struct SubtreeHeader {
    pub(super) name: String,
    pub(super) span: Span,
    pub(super) ports: BTreeMap<String, PortDirection>,
    pub(super) body: Option<Yaml>,
}

impl Loader<'_> {
    /// Reads the headers (name, ports) of every subtree under one `subtrees:` map.
    pub(super) fn subtree_headers(
        &mut self,
        subtrees: &Yaml,
        headers: &mut Vec<SubtreeHeader>,
        seen: &mut BTreeMap<String, Span>,
    ) {
        let Some(entries) = subtrees.as_map() else {
            self.error(Diagnostic::error(
                &subtrees.span,
                format!(
                    "`subtrees` must be a map from names to subtrees; found {}",
                    subtrees.describe()
                ),
            ));
            return;
        };
        for (key, value) in entries {
            if !is_identifier(&key.text) {
                self.error(invalid_name(&key.span, "subtree", &key.text));
                continue;
            }
            if let Some(first) = seen.get(&key.text) {
                self.error(
                    Diagnostic::error(
                        &key.span,
                        format!("subtree `{}` is declared twice", key.text),
                    )
                    .with_note(first, "first declared here"),
                );
                continue;
            }
            seen.insert(key.text.clone(), key.span.clone());
            let mut header = SubtreeHeader {
                name: key.text.clone(),
                span: key.span.clone(),
                ports: BTreeMap::new(),
                body: None,
            };
            let Some(fields) = value.as_map() else {
                self.error(
                    Diagnostic::error(
                        &value.span,
                        format!(
                            "subtree `{}` must be a map with `tree:`; found {}",
                            key.text,
                            value.describe()
                        ),
                    )
                    .with_hint("write `NAME: { ports: { p: in }, tree: { … } }`"),
                );
                headers.push(header);
                continue;
            };
            for (field, v) in fields {
                match field.text.as_str() {
                    "tree" => header.body = Some(v.clone()),
                    "ports" => header.ports = self.subtree_port_decls(v),
                    other => self.error(
                        Diagnostic::error(
                            &field.span,
                            format!("unknown key `{other}` in subtree `{}`", key.text),
                        )
                        .with_hint("a subtree has `ports` and `tree`"),
                    ),
                }
            }
            if header.body.is_none() {
                self.error(Diagnostic::error(
                    &key.span,
                    format!("subtree `{}` has no `tree:`", key.text),
                ));
            }
            headers.push(header);
        }
    }

    fn subtree_port_decls(&mut self, v: &Yaml) -> BTreeMap<String, PortDirection> {
        let mut out = BTreeMap::new();
        let Some(entries) = v.as_map() else {
            if v.data != YamlData::Null {
                self.error(
                    Diagnostic::error(
                        &v.span,
                        format!("`ports` must be a map; found {}", v.describe()),
                    )
                    .with_hint("write `ports: { stroke: in, result: out }`"),
                );
            }
            return out;
        };
        for (name, dir) in entries {
            if !is_identifier(&name.text) {
                self.error(invalid_name(&name.span, "port", &name.text));
                continue;
            }
            let direction = match dir.as_str() {
                Some("in") => PortDirection::In,
                Some("out") => PortDirection::Out,
                Some("inout") => PortDirection::InOut,
                _ => {
                    self.error(Diagnostic::error(
                        &dir.span,
                        format!(
                            "port direction must be `in`, `out` or `inout`; found {}",
                            dir.describe()
                        ),
                    ));
                    continue;
                }
            };
            out.insert(name.text.clone(), direction);
        }
        out
    }

    pub(super) fn subtree_node(
        &mut self,
        key: &Key,
        value: Option<&Yaml>,
        path: String,
        cx: &mut TreeCx<'_>,
    ) -> Option<NodeDef> {
        let Some(entries) = value.and_then(Yaml::as_map) else {
            self.error(
                Diagnostic::error(&key.span, "`subtree` needs a map with `tree: NAME`")
                    .with_hint("write `subtree: { tree: roll_stroke, stroke: $stroke }`"),
            );
            return None;
        };
        let mut def = NodeDef {
            kind: SUBTREE_KIND.to_string(),
            name: None,
            path,
            params: BTreeMap::new(),
            children: Vec::new(),
            span: key.span.clone(),
            conditions: Vec::new(),
        };
        let target = entries
            .iter()
            .find(|(k, _)| k.text == "tree")
            .map(|(_, v)| v);
        let ports = match target {
            None => {
                self.error(Diagnostic::problem(
                    &key.span,
                    crate::validate::missing_subtree_name(),
                ));
                None
            }
            Some(t) => match t.as_str() {
                Some(name) => match crate::validate::subtree(&self.subtree_ports, name) {
                    Ok(ports) => {
                        let ports = ports.clone();
                        cx.uses.push((name.to_string(), t.span.clone()));
                        def.params.insert(
                            "tree".to_string(),
                            Param {
                                value: ParamValue::Literal(Value::String(name.to_string())),
                                span: t.span.clone(),
                            },
                        );
                        Some(ports)
                    }
                    Err(problem) => {
                        self.error(Diagnostic::problem(&t.span, problem));
                        None
                    }
                },
                None => {
                    let problem = crate::validate::subtree_name_type(&t.describe());
                    self.error(Diagnostic::problem(&t.span, problem));
                    None
                }
            },
        };
        let target_name = target.and_then(Yaml::as_str).unwrap_or("");
        for (k, v) in entries {
            match k.text.as_str() {
                "tree" => {}
                "name" => def.name = self.node_name(v, cx),
                "child" | "children" => self.error(Diagnostic::error(
                    &k.span,
                    format!(
                        "`subtree` takes no `{}`: its nodes are those of the subtree",
                        k.text
                    ),
                )),
                text if text.starts_with('_') => self.condition(&mut def, k, v, cx),
                port => {
                    let Some(ports) = &ports else { continue };
                    let direction = match crate::validate::subtree_port(target_name, ports, port) {
                        Ok(direction) => direction,
                        Err(problem) => {
                            self.error(Diagnostic::problem(&k.span, problem));
                            continue;
                        }
                    };
                    let owner = format!("subtree `{target_name}`");
                    let target = PortTarget {
                        name: port,
                        direction,
                        ty: ValueType::Any,
                        owner: &owner,
                        decl: None,
                    };
                    if let Some(value) = self.binding(v, &target, cx) {
                        def.params.insert(
                            port.to_string(),
                            Param {
                                value,
                                span: v.span.clone(),
                            },
                        );
                    }
                }
            }
        }
        if let Some(ports) = &ports {
            for (port, direction) in ports {
                if *direction != PortDirection::Out && !def.params.contains_key(port) {
                    self.error(
                        Diagnostic::error(
                            &key.span,
                            format!(
                                "subtree `{target_name}` needs its {} port `{port}` bound",
                                direction.as_str()
                            ),
                        )
                        .with_hint(format!(
                            "add `{port}: ${port}` (or a literal for an `in` port)"
                        )),
                    );
                }
            }
        }
        Some(def)
    }
}
