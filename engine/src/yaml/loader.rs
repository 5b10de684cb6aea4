//! The tree-file loader: turns spanned YAML into a `TreeDef`, checking every node kind, port,
//! literal type, `$` reference, name and subtree against the node catalog (the registry), and
//! reporting every problem of a file in one run, each with file:line:column and a hint.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::sync::Arc;

use crate::def::{NodeDef, Param, ParamValue, Span, SubtreeDef, TreeDef};
use crate::node::{Category, NodeSpec};
use crate::ports::PortDirection;
use crate::value::{Value, ValueType};
use crate::yaml::diagnostics::{did_you_mean, Diagnostic, LoadFailure, Sources};
use crate::yaml::include::{FileReader, Includes};
use crate::yaml::spanned::{Key, Yaml, YamlData};

/// The node kinds a loader checks trees against. The engine's `Registry` is one; anything
/// that can describe node kinds by their [`NodeSpec`] can be.
pub trait Catalog {
    fn spec(&self, kind: &str) -> Option<&NodeSpec>;
    /// Every kind, sorted.
    fn kinds(&self) -> Vec<&str>;
}

/// The kind of the node that instantiates a subtree (`subtree: { tree: NAME, port: $ref }`).
pub const SUBTREE_KIND: &str = "subtree";

const TOP_KEYS: [&str; 7] = [
    "name",
    "scene",
    "blackboard",
    "tree",
    "subtrees",
    "include",
    "report",
];

/// A tree that loaded, with the warnings found on the way and the text of every file read.
#[derive(Debug)]
pub struct Loaded {
    pub tree: TreeDef,
    pub warnings: Vec<Diagnostic>,
    pub sources: Sources,
}

/// Loads the tree file at `path` (and its includes) and checks it against `catalog`.
pub fn load_file(path: &Path, catalog: &dyn Catalog) -> Result<Loaded, LoadFailure> {
    load_with(path, None, catalog, &crate::yaml::include::DiskReader)
}

/// Loads a tree from `text` as if it were the file `path` (includes are read from disk,
/// relative to `path`). Used by tests and the fuzzer.
pub fn load_str(text: &str, path: &Path, catalog: &dyn Catalog) -> Result<Loaded, LoadFailure> {
    load_with(path, Some(text), catalog, &crate::yaml::include::DiskReader)
}

/// Loads `path` (or `text` standing for it) with files read through `reader`.
pub fn load_with(
    path: &Path,
    text: Option<&str>,
    catalog: &dyn Catalog,
    reader: &dyn FileReader,
) -> Result<Loaded, LoadFailure> {
    let mut includes = Includes::new(reader);
    let main = includes.read_main(path, text);
    let mut loader = Loader {
        catalog,
        diagnostics: Vec::new(),
        subtree_ports: BTreeMap::new(),
    };
    let tree = main.and_then(|doc| loader.tree_file(&doc, &mut includes));
    let (mut diagnostics, sources) = includes.finish();
    diagnostics.append(&mut loader.diagnostics);
    diagnostics.sort_by(|a, b| {
        (&a.span.file, a.span.line, a.span.column).cmp(&(&b.span.file, b.span.line, b.span.column))
    });
    match tree {
        Some(tree) if !diagnostics.iter().any(Diagnostic::is_error) => Ok(Loaded {
            tree,
            warnings: diagnostics,
            sources,
        }),
        _ => Err(LoadFailure {
            diagnostics,
            sources,
        }),
    }
}

/// A document read from a file, with the file's display name and directory.
pub struct SourceDoc {
    pub doc: Yaml,
    pub path: PathBuf,
}

/// A subtree's header, known before any body is read so nodes can check references to it.
struct SubtreeHeader {
    name: String,
    span: Span,
    ports: BTreeMap<String, PortDirection>,
    body: Option<Yaml>,
}

struct Loader<'c> {
    catalog: &'c dyn Catalog,
    diagnostics: Vec<Diagnostic>,
    subtree_ports: BTreeMap<String, BTreeMap<String, PortDirection>>,
}

/// Names and subtree references seen while reading one tree (the main one or a subtree).
#[derive(Default)]
struct TreeScope {
    names: BTreeMap<String, Span>,
    /// Subtrees this tree instantiates, with the place of each `subtree` node.
    uses: Vec<(String, Span)>,
}

impl Loader<'_> {
    fn error(&mut self, d: Diagnostic) {
        self.diagnostics.push(d);
    }

    /// Reads the main file: top-level keys, includes, subtrees and the tree.
    fn tree_file(&mut self, main: &SourceDoc, includes: &mut Includes<'_>) -> Option<TreeDef> {
        let top = main.doc.as_map().or_else(|| {
            self.error(
                Diagnostic::error(
                    &main.doc.span,
                    format!(
                        "a tree file is a map with `tree:`; found {}",
                        main.doc.describe()
                    ),
                )
                .with_hint("start the file with `tree:` followed by the root node"),
            );
            None
        })?;
        self.check_top_keys(top);
        let name = self.top_string(&main.doc, "name");
        let scene = self
            .top_string(&main.doc, "scene")
            .map(|s| main.path.parent().unwrap_or(Path::new("")).join(s));
        let blackboard = main
            .doc
            .get("blackboard")
            .map(|b| self.blackboard(b))
            .unwrap_or_default();

        let mut headers = Vec::new();
        let mut seen: BTreeMap<String, Span> = BTreeMap::new();
        for file in includes.resolve(main) {
            self.check_included_keys(&file);
            if let Some(subtrees) = file.doc.get("subtrees") {
                self.subtree_headers(subtrees, &mut headers, &mut seen);
            }
        }
        if let Some(subtrees) = main.doc.get("subtrees") {
            self.subtree_headers(subtrees, &mut headers, &mut seen);
        }
        self.subtree_ports = headers
            .iter()
            .map(|h| (h.name.clone(), h.ports.clone()))
            .collect();

        let mut uses: BTreeMap<String, Vec<(String, Span)>> = BTreeMap::new();
        let mut subtrees = BTreeMap::new();
        for header in headers {
            let mut scope = TreeScope::default();
            let root = match &header.body {
                Some(body) => self.node(body, &header.name, &mut scope, &blackboard, false),
                None => None,
            };
            uses.insert(header.name.clone(), scope.uses);
            if let Some(root) = root {
                subtrees.insert(
                    header.name.clone(),
                    SubtreeDef {
                        name: header.name,
                        ports: header.ports,
                        root,
                        span: header.span,
                    },
                );
            }
        }

        let mut scope = TreeScope::default();
        let root = match main.doc.get("tree") {
            Some(body) => self.node(body, "tree", &mut scope, &blackboard, true),
            None => {
                self.error(
                    Diagnostic::error(&main.doc.span, "missing `tree:` (the root node)")
                        .with_hint("add `tree:` with one node, e.g. `tree: { sequence: [...] }`"),
                );
                None
            }
        };
        self.check_recursion(&uses);
        let report = main
            .doc
            .get("report")
            .map(|r| super::report::read_report(r, &blackboard, &mut self.diagnostics));
        let tree = TreeDef {
            name,
            scene,
            blackboard,
            root: root?,
            subtrees,
            source: main.path.clone(),
            report,
        };
        super::report::check_report_nodes(&tree, &mut self.diagnostics);
        Some(tree)
    }

    fn check_top_keys(&mut self, top: &[(Key, Yaml)]) {
        for (key, _) in top {
            if !TOP_KEYS.contains(&key.text.as_str()) {
                let mut d =
                    Diagnostic::error(&key.span, format!("unknown top-level key `{}`", key.text));
                d = d.with_hint(did_you_mean(&key.text, TOP_KEYS).unwrap_or_else(|| {
                    format!(
                        "a tree file has the keys {}",
                        quoted(TOP_KEYS.iter().copied())
                    )
                }));
                self.error(d);
            }
        }
    }

    /// An included file contributes its subtrees (and includes) only.
    fn check_included_keys(&mut self, file: &SourceDoc) {
        let Some(top) = file.doc.as_map() else {
            self.error(Diagnostic::error(
                &file.doc.span,
                format!(
                    "an included file is a map with `subtrees:`; found {}",
                    file.doc.describe()
                ),
            ));
            return;
        };
        for (key, _) in top {
            match key.text.as_str() {
                "subtrees" | "include" | "name" => {}
                "tree" | "blackboard" | "scene" | "report" => self.error(
                    Diagnostic::warning(
                        &key.span,
                        format!("`{}` of an included file is not used", key.text),
                    )
                    .with_hint("`include` merges only the subtrees of the included file"),
                ),
                other => self.error(
                    Diagnostic::error(&key.span, format!("unknown top-level key `{other}`"))
                        .with_hint(format!(
                            "an included file has the keys {}",
                            quoted(["subtrees", "include", "name"])
                        )),
                ),
            }
        }
    }

    fn top_string(&mut self, doc: &Yaml, key: &str) -> Option<String> {
        let v = doc.get(key)?;
        match v.as_str() {
            Some(s) => Some(s.to_string()),
            None => {
                self.error(Diagnostic::error(
                    &v.span,
                    format!("`{key}` must be a string; found {}", v.describe()),
                ));
                None
            }
        }
    }

    /// `blackboard:` — initial entries, literals only.
    fn blackboard(&mut self, b: &Yaml) -> BTreeMap<String, Value> {
        let mut out = BTreeMap::new();
        let Some(entries) = b.as_map() else {
            if b.data != YamlData::Null {
                self.error(Diagnostic::error(
                    &b.span,
                    format!(
                        "`blackboard` must be a map of entries; found {}",
                        b.describe()
                    ),
                ));
            }
            return out;
        };
        for (key, value) in entries {
            if !is_identifier(&key.text) {
                self.error(invalid_name(&key.span, "blackboard entry", &key.text));
                continue;
            }
            match literal(value) {
                Ok(v) => {
                    out.insert(key.text.clone(), v);
                }
                Err(d) => self.error(d.with_hint(
                    "initial blackboard entries are literals; write `$$` for a literal `$`",
                )),
            }
        }
        out
    }

    /// Reads the headers (name, ports) of every subtree under one `subtrees:` map.
    fn subtree_headers(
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

    /// Reads one node at `path`; `None` when it is too broken to describe.
    fn node(
        &mut self,
        v: &Yaml,
        path: &str,
        scope: &mut TreeScope,
        blackboard: &BTreeMap<String, Value>,
        main: bool,
    ) -> Option<NodeDef> {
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
            return self.subtree_node(&key, value, path, scope, blackboard, main);
        }
        let Some(spec) = self.catalog.spec(&kind) else {
            self.unknown_kind(&key);
            return None;
        };
        let spec = spec.clone();
        let mut def = NodeDef {
            kind: kind.clone(),
            name: None,
            path: path.clone(),
            params: BTreeMap::new(),
            children: Vec::new(),
            span: key.span.clone(),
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
                        "name" => def.name = self.node_name(pv, scope),
                        "child" => child = Some(pv),
                        "children" => children = Some((&k.span, pv)),
                        _ => {
                            given.push(&k.text);
                            self.param(&mut def, &spec, k, pv, blackboard, main)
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
                            if let Some(c) = self.node(item, &child_path, scope, blackboard, main) {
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
                        if let Some(c) = self.node(c, &path, scope, blackboard, main) {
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
            if port.required && port.default.is_none() && !given.contains(&port.name) {
                let d = Diagnostic::error(
                    &key.span,
                    format!("`{kind}` is missing its port `{}`", port.name),
                );
                self.error(d.with_hint(format!(
                    "`{}` ({}, {}): {}",
                    port.name,
                    port.direction.as_str(),
                    port.ty,
                    port.doc
                )));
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

    fn unknown_kind(&mut self, key: &Key) {
        let mut kinds = self.catalog.kinds();
        if !kinds.contains(&SUBTREE_KIND) {
            kinds.push(SUBTREE_KIND);
        }
        let hint = did_you_mean(&key.text, kinds.iter().copied())
            .unwrap_or_else(|| "`sous schema` lists every node kind and its ports".to_string());
        self.error(
            Diagnostic::error(&key.span, format!("unknown node kind `{}`", key.text))
                .with_hint(hint),
        );
    }

    fn node_name(&mut self, v: &Yaml, scope: &mut TreeScope) -> Option<String> {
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
        if let Some(first) = scope.names.get(name) {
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
        scope.names.insert(name.to_string(), v.span.clone());
        Some(name.to_string())
    }

    /// One parameter of a registered node kind.
    fn param(
        &mut self,
        def: &mut NodeDef,
        spec: &NodeSpec,
        key: &Key,
        v: &Yaml,
        blackboard: &BTreeMap<String, Value>,
        main: bool,
    ) {
        let Some(port) = spec.find_port(&key.text) else {
            let names = spec.ports.iter().map(|p| p.name);
            let hint = did_you_mean(&key.text, names.clone()).unwrap_or_else(|| {
                if spec.ports.is_empty() {
                    format!("`{}` has no ports", spec.kind)
                } else {
                    format!("`{}` has the ports {}", spec.kind, quoted(names))
                }
            });
            self.error(
                Diagnostic::error(
                    &key.span,
                    format!("unknown port `{}` of `{}`", key.text, spec.kind),
                )
                .with_hint(hint),
            );
            return;
        };
        let owner = format!("`{}`", spec.kind);
        if let Some(value) = self.binding(
            v,
            &key.text,
            port.direction,
            port.ty,
            &owner,
            blackboard,
            main,
        ) {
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
    #[allow(clippy::too_many_arguments)]
    fn binding(
        &mut self,
        v: &Yaml,
        port: &str,
        direction: PortDirection,
        ty: ValueType,
        owner: &str,
        blackboard: &BTreeMap<String, Value>,
        main: bool,
    ) -> Option<ParamValue> {
        if let Some(s) = v.as_str() {
            if s.starts_with('$') && !s.starts_with("$$") {
                return match parse_ref(s) {
                    Some((key, fields)) => {
                        if main {
                            self.check_ref_type(v, port, ty, owner, &key, &fields, blackboard);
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
        if direction != PortDirection::In {
            self.error(
                Diagnostic::error(
                    &v.span,
                    format!(
                        "port `{port}` of {owner} is an {} port and needs a blackboard reference; found {}",
                        if direction == PortDirection::Out { "output" } else { "in-out" },
                        v.describe()
                    ),
                )
                .with_hint(format!("write `{port}: ${port}` to name the entry it writes")),
            );
            return None;
        }
        let value = match literal(v) {
            Ok(value) => value,
            Err(d) => {
                self.error(d);
                return None;
            }
        };
        match value.coerce(ty) {
            Some(coerced) => Some(ParamValue::Literal(coerced)),
            None => {
                self.error(
                    Diagnostic::error(
                        &v.span,
                        format!(
                            "port `{port}` of {owner} expects {}; found {}",
                            type_words(ty),
                            v.describe()
                        ),
                    )
                    .with_hint(type_hint(ty)),
                );
                None
            }
        }
    }

    /// A reference to an initial blackboard entry must fit the port it feeds.
    #[allow(clippy::too_many_arguments)]
    fn check_ref_type(
        &mut self,
        v: &Yaml,
        port: &str,
        ty: ValueType,
        owner: &str,
        key: &str,
        fields: &[String],
        blackboard: &BTreeMap<String, Value>,
    ) {
        let Some(mut value) = blackboard.get(key).cloned() else {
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

    /// `subtree: { tree: NAME, name: …, port: $ref … }`.
    fn subtree_node(
        &mut self,
        key: &Key,
        value: Option<&Yaml>,
        path: String,
        scope: &mut TreeScope,
        blackboard: &BTreeMap<String, Value>,
        main: bool,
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
                            scope.uses.push((name.to_string(), t.span.clone()));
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
                "name" => def.name = self.node_name(v, scope),
                "child" | "children" => self.error(Diagnostic::error(
                    &k.span,
                    format!(
                        "`subtree` takes no `{}`: its nodes are those of the subtree",
                        k.text
                    ),
                )),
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
                    if let Some(value) =
                        self.binding(v, port, direction, ValueType::Any, &owner, blackboard, main)
                    {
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
    fn check_recursion(&mut self, uses: &BTreeMap<String, Vec<(String, Span)>>) {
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

fn invalid_ref(span: &Span, s: &str) -> Diagnostic {
    Diagnostic::error(span, format!("invalid blackboard reference `{s}`")).with_hint(
        "a reference is `$key` or `$key.field` (letters, digits and `_`); write `$$` for a literal `$`",
    )
}

fn invalid_name(span: &Span, what: &str, name: &str) -> Diagnostic {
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

fn quoted<'a>(names: impl IntoIterator<Item = &'a str>) -> String {
    names
        .into_iter()
        .map(|n| format!("`{n}`"))
        .collect::<Vec<_>>()
        .join(", ")
}

fn shape(category: Category) -> &'static str {
    match category {
        Category::Control => "a list of children or a map with `children`",
        Category::Decorator => "a map with `child`",
        Category::Action | Category::Condition => "a map of parameters",
    }
}

/// A one-line example of how to write a node of this kind.
fn example(spec: &NodeSpec) -> String {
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

fn type_words(ty: ValueType) -> &'static str {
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

impl SourceDoc {
    pub fn file(&self) -> Arc<str> {
        self.doc.span.file.clone()
    }
}

impl<W> Catalog for crate::registry::Registry<W> {
    fn spec(&self, kind: &str) -> Option<&NodeSpec> {
        crate::registry::Registry::spec(self, kind)
    }

    fn kinds(&self) -> Vec<&str> {
        crate::registry::Registry::kinds(self).collect()
    }
}

#[cfg(test)]
mod tests;
