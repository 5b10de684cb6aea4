//! Translating one element to a node: built-ins to their sous kinds and ports, `SubTree`,
//! `SwitchN`, scripts, and everything else kept by name.

use super::*;

impl Importer<'_> {
    /// Translates one element and its children; `None` when it cannot stand as a node.
    pub(super) fn node(
        &mut self,
        e: &Element,
        parent: &str,
        cx: &Cx<'_>,
        scope: &mut Scope,
    ) -> Option<NodeDef> {
        // BT.CPP 3's explicit form, `<Action ID="Foo"/>`, still read by v4.
        let tag = match e.tag.as_str() {
            "Action" | "Condition" | "Control" | "Decorator" => match e.attr("ID") {
                Some(id) => id.value.clone(),
                None => {
                    self.error(&e.span, format!("`<{}>` needs an `ID`", e.tag));
                    return None;
                }
            },
            t => t.to_string(),
        };
        let mut def = NodeDef {
            kind: String::new(),
            name: None,
            path: String::new(),
            params: BTreeMap::new(),
            children: Vec::new(),
            span: e.span.clone(),
            conditions: Vec::new(),
        };
        let explicit = tag != e.tag;
        let mut attrs: Vec<&Attr> = Vec::new();
        for attr in &e.attrs {
            if explicit && attr.name == "ID" {
                continue;
            }
            if attr.name == "name" {
                if !attr.value.is_empty() && attr.value != tag {
                    if scope.names.insert(attr.value.clone()) {
                        def.name = Some(attr.value.clone());
                    } else {
                        self.warn(&attr.span, format!("name `{}` is used twice in this tree: the node is left unnamed (names are unique in sous)", attr.value));
                    }
                }
                continue;
            }
            if let Some(kind) = ConditionKind::from_btcpp(&attr.name) {
                let code = script_from_btcpp(&attr.value);
                def.conditions.push(Condition {
                    kind,
                    code,
                    span: attr.span.clone(),
                });
                continue;
            }
            if attr.name == "_description" || attr.name == "_uid" || attr.name == "_fullpath" {
                continue;
            }
            attrs.push(attr);
        }
        def.conditions.sort_by_key(|c| c.kind);
        let path = format!("{parent}/{tag}");
        if tag == "SubTree" {
            self.subtree_node(e, &mut def, &attrs, cx);
        } else if let Some(n) = tag
            .strip_prefix("Switch")
            .and_then(|n| n.parse::<usize>().ok())
        {
            self.switch(e, n, &mut def, &attrs);
        } else if let Some(b) = by_xml(&tag) {
            def.kind = b.kind.to_string();
            // Ports written, valid or not: a bad value is not also a missing attribute.
            let mut given: Vec<&str> = Vec::new();
            for attr in attrs {
                let Some(map) = b.ports.iter().find(|p| p.xml == attr.name) else {
                    let known: Vec<&str> = b.ports.iter().map(|p| p.xml).collect();
                    self.error(
                        &attr.span,
                        format!(
                            "unknown attribute `{}` of `<{tag}>` (its attributes: {})",
                            attr.name,
                            if known.is_empty() {
                                "name and the `_` conditions".to_string()
                            } else {
                                known.join(", ")
                            }
                        ),
                    );
                    continue;
                };
                given.push(map.port);
                if let Some(value) = self.builtin_value(b.kind, map.port, map.conv, attr) {
                    def.params.insert(
                        map.port.to_string(),
                        Param {
                            value,
                            span: attr.span.clone(),
                        },
                    );
                }
            }
            if b.xml.starts_with("Async") || b.xml == "SequenceStar" {
                self.warn(&e.span, format!("`<{tag}>` is read as `{}`", b.kind));
            }
            self.required_ports(&tag, &def, &given, &e.span);
            self.pure_script_condition(&mut def);
        } else {
            def.kind = snake_case(&tag);
            let known = self.catalog.spec(&def.kind).is_some();
            if !known {
                self.warn(
                    &e.span,
                    format!(
                        "`<{tag}>` is not a sous built-in: kept as kind `{}`",
                        def.kind
                    ),
                );
            }
            for attr in attrs {
                let ty = self
                    .catalog
                    .spec(&def.kind)
                    .and_then(|s| s.find_port(&attr.name))
                    .map(|p| p.ty)
                    .unwrap_or(ValueType::Any);
                let value = match braced(&attr.value) {
                    Some(key) => self.reference(key, attr),
                    None => Some(ParamValue::Literal(parse_literal(&attr.value, ty))),
                };
                if let Some(value) = value {
                    def.params.insert(
                        attr.name.clone(),
                        Param {
                            value,
                            span: attr.span.clone(),
                        },
                    );
                }
            }
        }
        for child in &e.children {
            if let Some(c) = self.node(child, &path, cx, scope) {
                def.children.push(c);
            }
        }
        def.path = path;
        Some(def)
    }

    /// A `{key}`: `$key`, with BT.CPP's root-blackboard prefix `@` dropped (sous has no global
    /// scope) and a key that is not a sous entry name refused.
    pub(super) fn reference(&mut self, key: &str, attr: &Attr) -> Option<ParamValue> {
        let key = match key.strip_prefix('@') {
            Some(k) => {
                self.warn(&attr.span, format!("`{{@{k}}}` is an entry of BT.CPP's root blackboard: here the entry `{k}`, passed to subtrees as a port"));
                k
            }
            None => key,
        };
        // `{key.field}` is sous's own (what `sous export` writes for `$key.field`).
        let mut parts = key.split('.');
        let entry = parts.next().unwrap_or(key);
        let fields: Vec<String> = parts.map(str::to_string).collect();
        if !is_identifier(entry) || !fields.iter().all(|f| is_identifier(f)) {
            self.error(&attr.span, format!("`{{{key}}}`: a sous entry name is letters, digits and `_`, not starting with a digit"));
            return None;
        }
        Some(ParamValue::Ref {
            key: entry.to_string(),
            fields,
        })
    }

    pub(super) fn builtin_value(
        &mut self,
        kind: &str,
        port: &str,
        conv: Conv,
        attr: &Attr,
    ) -> Option<ParamValue> {
        let text = attr.value.trim();
        if conv != Conv::EntryName {
            if let Some(key) = braced(text) {
                return self.reference(key, attr);
            }
        }
        let ty = self
            .catalog
            .spec(kind)
            .and_then(|s| s.find_port(port))
            .map(|p| p.ty)
            .unwrap_or(ValueType::Any);
        let value = match conv {
            Conv::Same => parse_literal(text, ty),
            Conv::Millis => match text.parse::<f64>() {
                Ok(ms) => Value::Float(ms / 1000.0),
                Err(_) => {
                    self.error(
                        &attr.span,
                        format!("`{}` takes milliseconds; found `{text}`", attr.name),
                    );
                    return None;
                }
            },
            Conv::EntryName => {
                let name = entry_name(text);
                if !is_identifier(name) {
                    self.error(
                        &attr.span,
                        format!(
                            "`{}`: `{name}` is not a sous entry name (letters, digits and `_`)",
                            attr.name
                        ),
                    );
                    return None;
                }
                Value::String(name.to_string())
            }
            Conv::Expression | Conv::Script => Value::String(script_from_btcpp(text)),
            Conv::Status => Value::String(text.to_ascii_lowercase()),
        };
        Some(ParamValue::Literal(value))
    }

    /// A `ScriptCondition` that assigns nothing is a `check`, the sous condition that reads.
    pub(super) fn pure_script_condition(&mut self, def: &mut NodeDef) {
        if def.kind != "script_condition" {
            return;
        }
        let Some(Param {
            value: ParamValue::Literal(Value::String(code)),
            ..
        }) = def.params.get("code")
        else {
            return;
        };
        if matches!(entries_used(code), Ok((_, writes)) if writes.is_empty()) && !code.contains(';')
        {
            if let Some(p) = def.params.remove("code") {
                def.kind = "check".into();
                def.params.insert("expr".into(), p);
            }
        }
    }

    pub(super) fn required_ports(&mut self, tag: &str, def: &NodeDef, given: &[&str], span: &Span) {
        let Some(spec) = self.catalog.spec(&def.kind) else {
            return;
        };
        let b = by_xml(tag);
        for port in &spec.ports {
            if port.required && port.default.is_none() && !given.contains(&port.name) {
                let xml = b
                    .and_then(|b| b.ports.iter().find(|p| p.port == port.name))
                    .map_or(port.name, |p| p.xml);
                self.error(span, format!("`<{tag}>` is missing its attribute `{xml}`"));
            }
        }
    }

    pub(super) fn switch(&mut self, e: &Element, n: usize, def: &mut NodeDef, attrs: &[&Attr]) {
        def.kind = "switch".into();
        if !(2..=MAX_SWITCH_CASES).contains(&n) {
            self.error(
                &e.span,
                format!(
                    "`<{}>`: BT.CPP has Switch2 to Switch{MAX_SWITCH_CASES}",
                    e.tag
                ),
            );
        }
        let mut cases: Vec<Option<Value>> = vec![None; n];
        for attr in attrs {
            if attr.name == "variable" {
                let value = match braced(&attr.value) {
                    Some(key) => self.reference(key, attr),
                    None => Some(ParamValue::Literal(Value::String(attr.value.clone()))),
                };
                if let Some(value) = value {
                    def.params.insert(
                        "variable".into(),
                        Param {
                            value,
                            span: attr.span.clone(),
                        },
                    );
                }
                continue;
            }
            let index = attr
                .name
                .strip_prefix("case_")
                .and_then(|i| i.parse::<usize>().ok())
                .filter(|i| (1..=n).contains(i));
            match index {
                Some(i) => cases[i - 1] = Some(parse_literal(&attr.value, ValueType::Any)),
                None => self.error(&attr.span, format!("unknown attribute `{}` of `<{}>` (its attributes: variable, case_1 … case_{n})", attr.name, e.tag)),
            }
        }
        let mut list = Vec::new();
        for (i, case) in cases.into_iter().enumerate() {
            match case {
                Some(v) => list.push(v),
                None => self.error(
                    &e.span,
                    format!("`<{}>` is missing `case_{}`", e.tag, i + 1),
                ),
            }
        }
        if !def.params.contains_key("variable") {
            self.error(&e.span, format!("`<{}>` is missing `variable`", e.tag));
        }
        def.params.insert(
            "cases".into(),
            Param {
                value: ParamValue::Literal(Value::List(list)),
                span: e.span.clone(),
            },
        );
    }

    pub(super) fn subtree_node(
        &mut self,
        e: &Element,
        def: &mut NodeDef,
        attrs: &[&Attr],
        cx: &Cx<'_>,
    ) {
        def.kind = SUBTREE_KIND.into();
        let Some(id) = e.attr("ID") else {
            self.error(&e.span, "`<SubTree>` needs an `ID`");
            return;
        };
        let Some(name) = cx.names.get(&id.value) else {
            self.error(
                &id.span,
                format!(
                    "subtree `{}` is not declared (or is the main tree)",
                    id.value
                ),
            );
            return;
        };
        def.params.insert(
            "tree".into(),
            Param {
                value: ParamValue::Literal(Value::String(name.clone())),
                span: id.span.clone(),
            },
        );
        let ports = cx.ports.get(&id.value).cloned().unwrap_or_default();
        let mut autoremap = false;
        for attr in attrs {
            match attr.name.as_str() {
                "ID" => {}
                "_autoremap" => autoremap = attr.value == "true" || attr.value == "1",
                port => {
                    let Some(direction) = ports.get(port) else {
                        self.warn(
                            &attr.span,
                            format!("`{port}` is not a port of subtree `{}`: dropped", id.value),
                        );
                        continue;
                    };
                    let value = if attr.value == "{=}" {
                        Some(ParamValue::Ref {
                            key: port.to_string(),
                            fields: Vec::new(),
                        })
                    } else if let Some(key) = braced(&attr.value) {
                        self.reference(key, attr)
                    } else if *direction == PortDirection::In {
                        Some(ParamValue::Literal(parse_literal(
                            &attr.value,
                            ValueType::Any,
                        )))
                    } else {
                        self.error(&attr.span, format!("port `{port}` of subtree `{}` writes, so it takes `{{key}}`, not a literal", id.value));
                        None
                    };
                    if let Some(value) = value {
                        def.params.insert(
                            port.to_string(),
                            Param {
                                value,
                                span: attr.span.clone(),
                            },
                        );
                    }
                }
            }
        }
        let globals = cx.globals.get(&id.value);
        let defaults = self
            .models
            .get(&id.value)
            .map(|m| m.defaults.clone())
            .unwrap_or_default();
        for (port, direction) in &ports {
            if def.params.contains_key(port) {
                continue;
            }
            if let Some(default) = defaults.get(port) {
                let value = match braced(default) {
                    Some(key) if is_identifier(key) => ParamValue::Ref {
                        key: key.to_string(),
                        fields: Vec::new(),
                    },
                    _ => ParamValue::Literal(parse_literal(default, ValueType::Any)),
                };
                def.params.insert(
                    port.clone(),
                    Param {
                        value,
                        span: e.span.clone(),
                    },
                );
            } else if autoremap || globals.is_some_and(|g| g.contains(port)) {
                def.params.insert(
                    port.clone(),
                    Param {
                        value: ParamValue::Ref {
                            key: port.clone(),
                            fields: Vec::new(),
                        },
                        span: e.span.clone(),
                    },
                );
            } else if *direction != PortDirection::Out {
                self.warn(
                    &e.span,
                    format!(
                        "this `<SubTree ID=\"{}\">` does not remap its port `{port}`",
                        id.value
                    ),
                );
            }
        }
    }
}

/// A literal attribute as the port's type reads it; for `any`, the narrowest of bool, int,
/// float and string. Lists are BT.CPP's `a;b;c`, JSON after `json:`.
pub(super) fn parse_literal(text: &str, ty: ValueType) -> Value {
    let scalar = |s: &str| -> Value {
        let s = s.trim();
        if let Ok(i) = s.parse::<i64>() {
            return Value::Int(i);
        }
        if let Ok(f) = s.parse::<f64>() {
            // `NaN` is how the export writes a float not yet measured (a tree's `.nan`);
            // other spellings of infinities and NaN stay text.
            if f.is_finite() || s == "NaN" {
                return Value::Float(f);
            }
        }
        match s {
            "true" => Value::Bool(true),
            "false" => Value::Bool(false),
            _ => Value::String(s.to_string()),
        }
    };
    if let Some(json) = text.strip_prefix("json:") {
        if let Ok(v) = serde_json::from_str::<serde_json::Value>(json) {
            if let Some(v) = from_json(&v) {
                return v;
            }
        }
    }
    match ty {
        ValueType::String => Value::String(text.to_string()),
        ValueType::Vector3 | ValueType::List | ValueType::Pose if text.contains(';') => {
            Value::List(text.split(';').map(scalar).collect())
        }
        // Untyped (a subtree's port, an unknown node's): `a;b;c` of numbers is a list, as
        // `sous export` writes vectors; other text with `;` stays text.
        ValueType::Any
            if text.contains(';') && text.split(';').all(|p| p.trim().parse::<f64>().is_ok()) =>
        {
            Value::List(text.split(';').map(scalar).collect())
        }
        ValueType::List if text.trim().is_empty() => Value::List(Vec::new()),
        ValueType::List => Value::List(vec![scalar(text)]),
        ValueType::Int | ValueType::Float | ValueType::Bool => {
            let v = scalar(text);
            v.coerce(ty).unwrap_or(v)
        }
        _ => scalar(text),
    }
}

pub(super) fn from_json(v: &serde_json::Value) -> Option<Value> {
    Some(match v {
        serde_json::Value::Bool(b) => Value::Bool(*b),
        serde_json::Value::Number(n) => match n.as_i64() {
            Some(i) => Value::Int(i),
            None => Value::Float(n.as_f64()?),
        },
        serde_json::Value::String(s) => Value::String(s.clone()),
        serde_json::Value::Array(items) => {
            Value::List(items.iter().map(from_json).collect::<Option<_>>()?)
        }
        serde_json::Value::Object(map) => Value::Map(
            map.iter()
                .map(|(k, v)| Some((k.clone(), from_json(v)?)))
                .collect::<Option<_>>()?,
        ),
        serde_json::Value::Null => return None,
    })
}
