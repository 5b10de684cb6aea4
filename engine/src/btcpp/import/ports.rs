//! A subtree's ports: declared in the model, else inferred from how its callers remap it
//! and how its body uses each entry (read, written or both).

use super::*;

impl Importer<'_> {
    /// A subtree's ports: those its `<TreeNodesModel>` declares, else the entries its callers
    /// remap (all it uses, where one caller autoremaps), each directed by how the body uses it.
    pub(super) fn subtree_ports(
        &mut self,
        t: &XmlTree,
        uses: Option<&Uses>,
        trees: &[XmlTree],
    ) -> BTreeMap<String, PortDirection> {
        if let Some(model) = self.models.get(&t.id).filter(|m| m.subtree) {
            return model.ports.clone();
        }
        let mut usage = Scope::default();
        if let Some(root) = &t.root {
            self.usage(root, trees, &mut usage, &mut vec![t.id.clone()]);
        }
        let mut wanted: BTreeSet<String> = uses.map(|u| u.remapped.clone()).unwrap_or_default();
        wanted.extend(usage.globals.iter().cloned());
        self.globals.insert(t.id.clone(), usage.globals.clone());
        if uses.is_some_and(|u| u.autoremap) {
            wanted.extend(usage.reads.iter().cloned());
            wanted.extend(usage.writes.iter().cloned());
        }
        wanted
            .into_iter()
            .filter(|k| is_identifier(k))
            .map(|k| {
                let direction = match (usage.reads.contains(&k), usage.writes.contains(&k)) {
                    (_, false) => PortDirection::In,
                    (false, true) => PortDirection::Out,
                    (true, true) => PortDirection::InOut,
                };
                (k, direction)
            })
            .collect()
    }

    /// The entries an element's subtree reads and writes (`{key}` attributes, scripts),
    /// through nested subtrees' remappings too.
    pub(super) fn usage(
        &self,
        e: &Element,
        trees: &[XmlTree],
        out: &mut Scope,
        stack: &mut Vec<String>,
    ) {
        let builtin = by_xml(&e.tag);
        if e.tag == "SubTree" {
            let target = e.attr("ID").map(|a| a.value.as_str()).unwrap_or("");
            let inner = trees.iter().find(|t| t.id == target);
            if let Some(root) = inner.and_then(|t| t.root.as_ref()) {
                if !stack.iter().any(|s| s == target) {
                    stack.push(target.to_string());
                    let mut nested = Scope::default();
                    self.usage(root, trees, &mut nested, stack);
                    stack.pop();
                    for key in &nested.globals {
                        if nested.reads.contains(key) {
                            out.reads.insert(key.clone());
                        }
                        if nested.writes.contains(key) {
                            out.writes.insert(key.clone());
                        }
                    }
                    out.globals.extend(nested.globals);
                }
            }
        }
        for attr in &e.attrs {
            if ConditionKind::from_btcpp(&attr.name).is_some()
                || matches!(
                    builtin
                        .and_then(|b| b.ports.iter().find(|p| p.xml == attr.name))
                        .map(|p| p.conv),
                    Some(Conv::Script | Conv::Expression)
                )
            {
                out.globals
                    .extend(crate::btcpp::script_globals(&attr.value));
            }
            if let Some(cond) = ConditionKind::from_btcpp(&attr.name) {
                if let Ok((r, w)) = entries_used(&script_from_btcpp(&attr.value)) {
                    if cond.is_pre() {
                        out.reads.extend(r.into_iter().chain(w));
                    } else {
                        out.reads.extend(r);
                        out.writes.extend(w);
                    }
                }
                continue;
            }
            let conv = builtin.and_then(|b| {
                b.ports
                    .iter()
                    .find(|p| p.xml == attr.name)
                    .map(|p| (p.port, p.conv))
            });
            match conv {
                Some((_, Conv::Script | Conv::Expression)) => {
                    if let Ok((r, w)) = entries_used(&script_from_btcpp(&attr.value)) {
                        out.reads.extend(r);
                        out.writes.extend(w);
                    }
                    continue;
                }
                Some((_, Conv::EntryName)) => {
                    if e.tag == "SetBlackboard" {
                        out.writes.insert(entry_name(&attr.value).to_string());
                    }
                    continue;
                }
                _ => {}
            }
            let Some(key) = braced(&attr.value) else {
                continue;
            };
            let key = key.trim_start_matches('@').to_string();
            let direction = if e.tag == "SubTree" {
                let target = e.attr("ID").map(|a| a.value.as_str()).unwrap_or("");
                match self
                    .models
                    .get(target)
                    .and_then(|m| m.ports.get(&attr.name))
                {
                    Some(d) => Some(*d),
                    None => {
                        let inner = trees.iter().find(|t| t.id == target);
                        match inner.and_then(|t| t.root.as_ref()) {
                            Some(root) if !stack.iter().any(|s| s == target) => {
                                stack.push(target.to_string());
                                let mut nested = Scope::default();
                                self.usage(root, trees, &mut nested, stack);
                                stack.pop();
                                Some(direction_of(&nested, &attr.name))
                            }
                            _ => None,
                        }
                    }
                }
            } else {
                self.port_direction(&e.tag, &attr.name)
            };
            match direction.unwrap_or(PortDirection::InOut) {
                PortDirection::In => {
                    out.reads.insert(key);
                }
                PortDirection::Out => {
                    out.writes.insert(key);
                }
                PortDirection::InOut => {
                    out.reads.insert(key.clone());
                    out.writes.insert(key);
                }
            }
        }
        for child in &e.children {
            self.usage(child, trees, out, stack);
        }
    }

    /// The direction of attribute `attr` of a node `tag`: from the built-in it maps to, the
    /// model, or the sous kind of the same name.
    pub(super) fn port_direction(&self, tag: &str, attr: &str) -> Option<PortDirection> {
        if let Some(b) = by_xml(tag) {
            let port = b.ports.iter().find(|p| p.xml == attr)?.port;
            return self
                .catalog
                .spec(b.kind)?
                .find_port(port)
                .map(|p| p.direction);
        }
        if let Some(d) = self.models.get(tag).and_then(|m| m.ports.get(attr)) {
            return Some(*d);
        }
        self.catalog
            .spec(&snake_case(tag))
            .and_then(|s| s.find_port(attr))
            .map(|p| p.direction)
    }
}

pub(super) fn direction_of(usage: &Scope, key: &str) -> PortDirection {
    match (usage.reads.contains(key), usage.writes.contains(key)) {
        (_, false) => PortDirection::In,
        (false, true) => PortDirection::Out,
        (true, true) => PortDirection::InOut,
    }
}

pub(super) fn collect_uses(e: &Element, uses: &mut BTreeMap<String, Uses>) {
    if e.tag == "SubTree" {
        if let Some(id) = e.attr("ID") {
            let u = uses.entry(id.value.clone()).or_default();
            for attr in &e.attrs {
                match attr.name.as_str() {
                    "ID" | "name" => {}
                    "_autoremap" => u.autoremap |= attr.value == "true" || attr.value == "1",
                    name if name.starts_with('_') => {}
                    name => {
                        u.remapped.insert(name.to_string());
                    }
                }
            }
        }
    }
    for child in &e.children {
        collect_uses(child, uses);
    }
}
