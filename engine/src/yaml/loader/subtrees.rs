//! Subtrees: the headers under `subtrees:` (read before any body, so that nodes can check
//! references to them), `subtree` nodes with their port remapping, and refusing recursion.

use std::collections::BTreeMap;

use super::node::PortTarget;
use super::words::{invalid_name, is_identifier, quoted};
use super::{Loader, TreeCx, SUBTREE_KIND};
use crate::def::{NodeDef, Param, ParamValue, Span};
use crate::ports::PortDirection;
use crate::value::{Value, ValueType};
use crate::yaml::diagnostics::{did_you_mean, Diagnostic};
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
                self.error(
                    Diagnostic::error(&key.span, "`subtree` is missing `tree: NAME`")
                        .with_hint("name the subtree to run, declared under `subtrees:`"),
                );
                None
            }
            Some(t) => {
                match t.as_str() {
                    Some(name) => match self.subtree_ports.get(name) {
                        Some(ports) => {
                            cx.uses.push((name.to_string(), t.span.clone()));
                            def.params.insert(
                                "tree".to_string(),
                                Param {
                                    value: ParamValue::Literal(Value::String(name.to_string())),
                                    span: t.span.clone(),
                                },
                            );
                            Some(ports.clone())
                        }
                        None => {
                            let known: Vec<String> = self.subtree_ports.keys().cloned().collect();
                            let hint = did_you_mean(name, known.iter().map(String::as_str))
                            .unwrap_or_else(|| {
                                if known.is_empty() {
                                    "declare it under `subtrees:` (or `include:` a file that does)".to_string()
                                } else {
                                    format!("the subtrees are {}", quoted(known.iter().map(String::as_str)))
                                }
                            });
                            self.error(
                                Diagnostic::error(&t.span, format!("unknown subtree `{name}`"))
                                    .with_hint(hint),
                            );
                            None
                        }
                    },
                    None => {
                        self.error(Diagnostic::error(
                            &t.span,
                            format!("`tree` must be a subtree name; found {}", t.describe()),
                        ));
                        None
                    }
                }
            }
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
                    let Some(direction) = ports.get(port).copied() else {
                        let hint = did_you_mean(port, ports.keys().map(String::as_str)).unwrap_or_else(|| {
                            if ports.is_empty() {
                                format!("declare it: `{target_name}: {{ ports: {{ {port}: in }} }}`")
                            } else {
                                format!("its ports are {}", quoted(ports.keys().map(String::as_str)))
                            }
                        });
                        self.error(
                            Diagnostic::error(
                                &k.span,
                                format!(
                                    "subtree `{target_name}` does not declare the port `{port}`"
                                ),
                            )
                            .with_hint(hint),
                        );
                        continue;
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

    /// A subtree that reaches itself through `subtree` nodes would instantiate forever. One
    /// depth-first search over the subtree graph; each edge back onto the search path closes a
    /// cycle and is reported at the `subtree` node that closes it.
    pub(super) fn check_recursion(&mut self, uses: &BTreeMap<String, Vec<(String, Span)>>) {
        #[derive(Clone, Copy, PartialEq)]
        enum Mark {
            OnPath,
            Done,
        }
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
                        self.error(
                            Diagnostic::error(span, format!("recursive subtree: {}", cycle.join(" → ")))
                                .with_hint("a subtree cannot contain itself; loop with `repeat` or `retry` instead"),
                        );
                    }
                    Some(Mark::Done) => {}
                    None => {
                        marks.insert(target, Mark::OnPath);
                        path.push((target, 0));
                    }
                }
            }
        }
    }
}
