//! Reading one node: its kind, name, parameters (each checked against the port it binds) and
//! children, as its category asks.

use std::collections::BTreeMap;

use super::words::{example, invalid_ref, literal, parse_ref, shape};
use super::{Loader, TreeCx, SUBTREE_KIND};
use crate::def::{NodeDef, Param, ParamValue, Span};
use crate::expr::entries_read;
use crate::expr::script::entries_used;
use crate::node::{Category, NodeSpec};
use crate::ports::{LiteralKind, PortDecl, PortDirection};
use crate::validate::suggest::quoted;
use crate::validate::{self, type_words, PortTarget};
use crate::value::Value;
use crate::yaml::diagnostics::Diagnostic;
use crate::yaml::spanned::{Key, Yaml, YamlData};

impl Loader<'_> {
    /// Reads one node at `path`; `None` when it is too broken to describe.
    pub(super) fn node(&mut self, v: &Yaml, path: &str, cx: &mut TreeCx<'_>) -> Option<NodeDef> {
        let (key, value) = match &v.data {
            YamlData::String(kind) => (
                Key {
                    text: kind.clone(),
                    span: v.span.clone(),
                },
                None,
            ),
            YamlData::Map(entries) if entries.len() == 1 => {
                let (k, val) = &entries[0];
                (k.clone(), Some(val))
            }
            YamlData::Map(entries) if entries.is_empty() => {
                self.error(
                    Diagnostic::error(&v.span, "empty node: expected a node kind")
                        .with_hint("write a kind, e.g. `always_success` or `wait: { seconds: 1 }`"),
                );
                return None;
            }
            YamlData::Map(entries) => {
                self.two_keys(entries);
                return None;
            }
            _ => {
                self.error(
                    Diagnostic::error(&v.span, format!("expected a node; found {}", v.describe()))
                        .with_hint("a node is a kind (`retract`) or a map `kind: parameters`"),
                );
                return None;
            }
        };
        let kind = key.text.clone();
        let path = format!("{path}/{kind}");
        if kind == SUBTREE_KIND {
            return self.subtree_node(&key, value, path, cx);
        }
        let spec = match validate::node_spec(self.catalog, &kind) {
            Ok(spec) => spec.clone(),
            Err(problem) => {
                self.error(Diagnostic::problem(&key.span, problem));
                // It may write what its `$key` parameters name: one error for the unknown kind,
                // not one more for every later read of its outputs (`sous import` keeps nodes it
                // cannot map this way).
                if let Some(entries) = value.and_then(Yaml::as_map) {
                    for (_, v) in entries {
                        if let Some((key, _)) = v.as_str().and_then(parse_ref) {
                            cx.writes.insert(key);
                        }
                    }
                }
                return None;
            }
        };
        let mut def = NodeDef {
            kind: kind.clone(),
            name: None,
            path: path.clone(),
            params: BTreeMap::new(),
            children: Vec::new(),
            span: key.span.clone(),
            conditions: Vec::new(),
        };
        let mut child: Option<&Yaml> = None;
        let mut children: Option<(&Span, &Yaml)> = None;
        // Ports written in the file, valid or not: a bad value is not also a missing port.
        let mut given: Vec<&str> = Vec::new();
        match value.map(|v| &v.data) {
            None | Some(YamlData::Null) => {}
            Some(YamlData::Seq(_)) if spec.category == Category::Control => {
                children = value.map(|v| (&v.span, v));
            }
            Some(YamlData::Map(entries)) => {
                for (k, pv) in entries {
                    match k.text.as_str() {
                        "name" => def.name = self.node_name(pv, cx),
                        "child" => child = Some(pv),
                        "children" => children = Some((&k.span, pv)),
                        text if text.starts_with('_') => self.condition(&mut def, k, pv, cx),
                        _ => {
                            given.push(&k.text);
                            self.param(&mut def, &spec, k, pv, cx)
                        }
                    }
                }
            }
            Some(_) => {
                let v = value?;
                self.error(
                    Diagnostic::error(
                        &v.span,
                        format!(
                            "`{kind}` expects {}; found {}",
                            shape(spec.category),
                            v.describe()
                        ),
                    )
                    .with_hint(example(&spec)),
                );
                return None;
            }
        }
        match spec.category {
            Category::Control => {
                if let Some(c) = child {
                    self.error(
                        Diagnostic::error(
                            &c.span,
                            format!("`{kind}` is a control node: it takes `children`, not `child`"),
                        )
                        .with_hint(example(&spec)),
                    );
                }
                match children {
                    Some((
                        _,
                        Yaml {
                            data: YamlData::Seq(items),
                            ..
                        },
                    )) if !items.is_empty() => {
                        // Paths index children only where there is a choice (as the engine's
                        // test builders do): `tree/sequence[1]/fallback/roll`.
                        let single = items.len() == 1;
                        for (i, item) in items.iter().enumerate() {
                            let child_path = if single {
                                path.clone()
                            } else {
                                format!("{path}[{i}]")
                            };
                            if let Some(c) = self.node(item, &child_path, cx) {
                                def.children.push(c);
                            }
                        }
                    }
                    Some((
                        _,
                        list @ Yaml {
                            data: YamlData::Seq(_),
                            ..
                        },
                    )) => self.error(
                        Diagnostic::error(
                            &list.span,
                            format!("control node `{kind}` has no children"),
                        )
                        .with_hint("give it at least one child node in the list"),
                    ),
                    Some((_, other)) => self.error(
                        Diagnostic::error(
                            &other.span,
                            format!(
                                "`children` must be a list of nodes; found {}",
                                other.describe()
                            ),
                        )
                        .with_hint(example(&spec)),
                    ),
                    None => self.error(
                        Diagnostic::error(
                            &key.span,
                            format!("control node `{kind}` has no children"),
                        )
                        .with_hint(example(&spec)),
                    ),
                }
            }
            Category::Decorator => {
                if let Some((span, _)) = children {
                    self.error(
                        Diagnostic::error(
                            span,
                            format!("decorator `{kind}` takes one `child`, not `children`"),
                        )
                        .with_hint(example(&spec)),
                    );
                }
                match child {
                    Some(c) => {
                        if let Some(c) = self.node(c, &path, cx) {
                            def.children.push(c);
                        }
                    }
                    None if children.is_none() => self.error(
                        Diagnostic::error(&key.span, format!("decorator `{kind}` has no `child`"))
                            .with_hint(example(&spec)),
                    ),
                    None => {}
                }
            }
            Category::Action | Category::Condition => {
                for (span, what) in child
                    .map(|c| (&c.span, "child"))
                    .into_iter()
                    .chain(children.map(|(s, _)| (s, "children")))
                {
                    self.error(
                        Diagnostic::error(
                            span,
                            format!("`{kind}` is a leaf node and takes no `{what}`"),
                        )
                        .with_hint("only control nodes have `children` and decorators a `child`"),
                    );
                }
            }
        }
        for port in &spec.ports {
            if given.contains(&port.name) {
                continue;
            }
            if let Some(problem) = validate::missing_port(&kind, port) {
                self.error(Diagnostic::problem(&key.span, problem));
            }
        }
        Some(def)
    }

    /// A map node with several keys: say which fix applies.
    fn two_keys(&mut self, entries: &[(Key, Yaml)]) {
        let names: Vec<&str> = entries.iter().map(|(k, _)| k.text.as_str()).collect();
        let kinds: Vec<&str> = names
            .iter()
            .copied()
            .filter(|n| *n == SUBTREE_KIND || self.catalog.spec(n).is_some())
            .collect();
        let hint = match kinds.as_slice() {
            [kind] => format!(
                "parameters belong inside the node: `{kind}: {{ {} }}`",
                names
                    .iter()
                    .filter(|n| *n != kind)
                    .map(|n| format!("{n}: …"))
                    .collect::<Vec<_>>()
                    .join(", ")
            ),
            [] => "a node is a map with exactly one key, its kind".to_string(),
            _ => {
                "put each node in its own list item (`- kind: …`) under a control node".to_string()
            }
        };
        self.error(
            Diagnostic::error(
                &entries[1].0.span,
                format!(
                    "a node has exactly one kind, but this map has {} keys: {}",
                    names.len(),
                    quoted(names.iter().copied())
                ),
            )
            .with_hint(hint),
        );
    }

    pub(super) fn node_name(&mut self, v: &Yaml, cx: &mut TreeCx<'_>) -> Option<String> {
        let Some(name) = v.as_str() else {
            self.error(Diagnostic::error(
                &v.span,
                format!("`name` must be a string; found {}", v.describe()),
            ));
            return None;
        };
        if name.is_empty() {
            self.error(Diagnostic::error(&v.span, "`name` is empty"));
            return None;
        }
        if let Some(first) = cx.names.get(name) {
            let first = first.clone();
            self.error(
                Diagnostic::error(&v.span, format!("duplicate node name `{name}`"))
                    .with_note(&first, "first used here")
                    .with_hint(
                        "names address nodes in traces and tests, so each is unique in its tree",
                    ),
            );
            return None;
        }
        cx.names.insert(name.to_string(), v.span.clone());
        Some(name.to_string())
    }

    /// One parameter of a registered node kind.
    fn param(
        &mut self,
        def: &mut NodeDef,
        spec: &NodeSpec,
        key: &Key,
        v: &Yaml,
        cx: &mut TreeCx<'_>,
    ) {
        let port = match validate::port(spec, &key.text) {
            Ok(port) => port,
            Err(problem) => {
                self.error(Diagnostic::problem(&key.span, problem));
                return;
            }
        };
        let owner = format!("`{}`", spec.kind);
        let target = PortTarget {
            name: &key.text,
            direction: port.direction,
            ty: port.ty,
            owner: &owner,
            decl: Some(port),
        };
        if let Some(value) = self.binding(v, &target, cx) {
            def.params.insert(
                key.text.clone(),
                Param {
                    value,
                    span: v.span.clone(),
                },
            );
        }
    }

    /// The value bound to a port: a checked `$` reference or a literal of the port's type.
    pub(super) fn binding(
        &mut self,
        v: &Yaml,
        target: &PortTarget<'_>,
        cx: &mut TreeCx<'_>,
    ) -> Option<ParamValue> {
        let PortTarget {
            direction,
            owner,
            decl,
            ..
        } = *target;
        if let Some(s) = v.as_str() {
            if s.starts_with('$') && !s.starts_with("$$") {
                return match parse_ref(s) {
                    Some((key, fields)) => {
                        if cx.main {
                            self.check_ref_type(v, target, &key, &fields, cx);
                        }
                        if direction == PortDirection::In {
                            cx.reads.push((key.clone(), v.span.clone()));
                        } else {
                            cx.writes.insert(key.clone());
                        }
                        Some(ParamValue::Ref { key, fields })
                    }
                    None => {
                        self.error(invalid_ref(&v.span, s));
                        None
                    }
                };
            }
        }
        if let Err(problem) = validate::literal_direction(target, &v.describe()) {
            self.error(Diagnostic::problem(&v.span, problem));
            return None;
        }
        let value = match literal(v) {
            Ok(value) => value,
            Err(d) => {
                self.error(d);
                return None;
            }
        };
        let checked = validate::literal_type(&value, target, &v.describe()).and_then(|coerced| {
            validate::literal_bounds(&coerced, target, &v.describe())?;
            Ok(coerced)
        });
        let coerced = match checked {
            Ok(coerced) => coerced,
            Err(problem) => {
                self.error(Diagnostic::problem(&v.span, problem));
                return None;
            }
        };
        if let (Value::String(text), Some(decl)) = (&coerced, decl) {
            if !self.string_literal(v, text, decl, owner, cx) {
                return None;
            }
        }
        Some(ParamValue::Literal(coerced))
    }

    /// Checks a literal string against what its port says it is; records the entries an
    /// expression reads and the entry a `set_blackboard` writes. False when refused.
    fn string_literal(
        &mut self,
        v: &Yaml,
        text: &str,
        decl: &PortDecl,
        owner: &str,
        cx: &mut TreeCx<'_>,
    ) -> bool {
        if let Err(problem) = validate::literal_choice(text, decl, owner) {
            self.error(Diagnostic::problem(&v.span, problem));
            return false;
        }
        match decl.literal {
            LiteralKind::Text => {}
            LiteralKind::EntryWritten => {
                cx.writes.insert(text.to_string());
            }
            LiteralKind::Script => match entries_used(text) {
                Ok((reads, writes)) => {
                    cx.reads
                        .extend(reads.into_iter().map(|k| (k, v.span.clone())));
                    cx.writes.extend(writes);
                }
                Err(e) => {
                    self.error(Diagnostic::error(&v.span, e).with_hint(
                        "a script assigns entries named without `$`, joined by `;`: \
                             `count = count + 1; label = \"done\"`",
                    ));
                    return false;
                }
            },
            LiteralKind::Expression => match entries_read(text) {
                Ok(keys) => cx
                    .reads
                    .extend(keys.into_iter().map(|k| (k, v.span.clone()))),
                Err(e) => {
                    self.error(Diagnostic::error(&v.span, e).with_hint(
                        "a condition compares entries named without `$`: \
                             `diameter >= 0.9 * target_diameter && passes < 40`",
                    ));
                    return false;
                }
            },
        }
        true
    }

    /// A reference to an initial blackboard entry must fit the port it feeds.
    fn check_ref_type(
        &mut self,
        v: &Yaml,
        target: &PortTarget<'_>,
        key: &str,
        fields: &[String],
        cx: &TreeCx<'_>,
    ) {
        let PortTarget {
            name: port,
            ty,
            owner,
            ..
        } = *target;
        let Some(mut value) = cx.blackboard.get(key).cloned() else {
            return;
        };
        for field in fields {
            match value.field(field) {
                Some(inner) => value = inner,
                None => {
                    self.error(Diagnostic::error(
                        &v.span,
                        format!("blackboard entry `{key}` has no field `{field}`"),
                    ));
                    return;
                }
            }
        }
        if !value.conforms_to(ty) {
            self.error(Diagnostic::error(
                &v.span,
                format!(
                    "port `{port}` of {owner} expects {}, but `{}` starts as {} `{value}`",
                    type_words(ty),
                    v.as_str().unwrap_or(key),
                    value.value_type()
                ),
            ));
        }
    }
}
