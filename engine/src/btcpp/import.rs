//! BehaviorTree.CPP v4 XML → a sous `TreeDef` and its YAML text. Built-ins map to their sous
//! kinds (see `BUILTINS`), `{key}` to `$key`, scripts to evalexpr; `<SubTree>` to `subtree`
//! nodes with their ports inferred from the remappings and the bodies; other nodes are kept
//! by name (`ApproachObject` → `approach_object`) with a warning, for `sous check` to list.

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};
use std::sync::Arc;

use super::{by_xml, script_from_btcpp, snake_case, Conv, Note, MAX_SWITCH_CASES};
use crate::def::{Condition, ConditionKind, NodeDef, Param, ParamValue, Span, SubtreeDef, TreeDef};
use crate::node::Category;
use crate::nodes::script::entries_used;
use crate::ports::PortDirection;
use crate::value::{Value, ValueType};
use crate::yaml::include::FileReader;
use crate::yaml::loader::{is_identifier, Catalog, SUBTREE_KIND};

/// What an import gives: the tree, its YAML text and the warnings (unmapped nodes and
/// attributes, approximations), each at its place in the XML.
#[derive(Debug)]
pub struct Imported {
    pub tree: TreeDef,
    pub yaml: String,
    pub warnings: Vec<Note>,
}

/// Imports the XML file `path` (and its `<include>`s, read through `reader`); `text` stands
/// for the file's content when given. Errors (malformed XML, unknown attributes of built-ins,
/// missing required attributes, include cycles) come with every warning found on the way.
pub fn import(
    path: &Path,
    text: Option<&str>,
    catalog: &dyn Catalog,
    reader: &dyn FileReader,
) -> Result<Imported, Vec<Note>> {
    let mut importer = Importer {
        catalog,
        reader,
        notes: Vec::new(),
        trees: Vec::new(),
        models: BTreeMap::new(),
        main: None,
        blackboard: BTreeMap::new(),
        globals: BTreeMap::new(),
        families: super::LACKING
            .iter()
            .map(|(xml, category)| (snake_case(xml), *category))
            .collect(),
        reading: Vec::new(),
        read: BTreeSet::new(),
    };
    importer.read_file(path, text, None);
    let tree = importer.translate(path);
    importer.notes.sort_by(|a, b| {
        (&a.span.file, a.span.line, a.span.column).cmp(&(&b.span.file, b.span.line, b.span.column))
    });
    let failed = importer.notes.iter().any(|n| n.error);
    match tree {
        Some(tree) if !failed => {
            let header = vec![
                format!(
                    "Imported from BehaviorTree.CPP XML {} by `sous import`.",
                    path.display()
                ),
                "Check it with `sous check`; nodes sous does not know are listed there.".into(),
            ];
            let families = |kind: &str| {
                catalog
                    .spec(kind)
                    .map(|s| s.category)
                    .or_else(|| importer.families.get(kind).copied())
            };
            let yaml = crate::yaml::emit::tree_file(&tree, &families, &header);
            Ok(Imported {
                tree,
                yaml,
                warnings: importer.notes,
            })
        }
        _ => Err(importer.notes),
    }
}

/// An XML element as read, owned (included files are separate documents).
#[derive(Clone, Debug)]
struct Element {
    tag: String,
    attrs: Vec<Attr>,
    children: Vec<Element>,
    span: Span,
}

#[derive(Clone, Debug)]
struct Attr {
    name: String,
    value: String,
    span: Span,
}

impl Element {
    fn attr(&self, name: &str) -> Option<&Attr> {
        self.attrs.iter().find(|a| a.name == name)
    }
}

struct XmlTree {
    id: String,
    root: Option<Element>,
    span: Span,
}

/// A node declared under `<TreeNodesModel>`: its category and port directions.
#[derive(Default)]
struct Model {
    ports: BTreeMap<String, PortDirection>,
    /// `default` of a port: a literal, or `{key}` for a default remapping (subtrees).
    defaults: BTreeMap<String, String>,
    subtree: bool,
}

struct Importer<'a> {
    catalog: &'a dyn Catalog,
    reader: &'a dyn FileReader,
    notes: Vec<Note>,
    trees: Vec<XmlTree>,
    models: BTreeMap<String, Model>,
    /// `main_tree_to_execute` of the main file.
    main: Option<(String, Span)>,
    /// Initial entries, from the `<SousBlackboard>` that `sous export` writes.
    blackboard: BTreeMap<String, Value>,
    /// The family of kinds sous lacks (BT.CPP's other built-ins, the model's nodes), so that
    /// a control of one child is still written with `children`.
    families: BTreeMap<String, Category>,
    /// Each subtree's root-blackboard entries (see [`Scope::globals`]).
    globals: BTreeMap<String, BTreeSet<String>>,
    /// Files being read (for cycles) and files read (each once).
    reading: Vec<PathBuf>,
    read: BTreeSet<PathBuf>,
}

/// How one subtree is used: the attributes of its `<SubTree>` nodes.
#[derive(Default)]
struct Uses {
    remapped: BTreeSet<String>,
    autoremap: bool,
}

/// What translating one tree collects.
#[derive(Default)]
struct Scope {
    names: BTreeSet<String>,
    reads: BTreeSet<String>,
    writes: BTreeSet<String>,
    /// Entries named with BT.CPP's root-blackboard prefix (`{@key}`, `@key` in scripts): a
    /// subtree gets each as a port, bound to the caller's entry of the same name.
    globals: BTreeSet<String>,
}

/// The text roxmltree parses and how its offsets map back to the file's. TinyXML2, BT.CPP's
/// parser, accepts a bare `&` in attributes (`code="a && b"`), which XML does not: each is read
/// as `&amp;`, and places are given in the file as written.
struct Text {
    fixed: String,
    /// Offsets in `fixed` where `amp;` was inserted.
    inserted: Vec<usize>,
    /// Where each line of the original text starts.
    lines: Vec<usize>,
    original: String,
}

impl Text {
    fn new(original: &str) -> Text {
        let mut fixed = String::with_capacity(original.len());
        let mut inserted = Vec::new();
        for (i, c) in original.char_indices() {
            fixed.push(c);
            if c == '&' && !is_entity(&original[i + 1..]) {
                inserted.push(fixed.len());
                fixed.push_str("amp;");
            }
        }
        let lines = std::iter::once(0)
            .chain(original.match_indices('\n').map(|(i, _)| i + 1))
            .collect();
        Text {
            fixed,
            inserted,
            lines,
            original: original.to_string(),
        }
    }

    /// Line and column (1-based, in characters) in the original text of offset `pos` of
    /// the fixed one.
    fn position(&self, pos: usize) -> (u32, u32) {
        let shift = 4 * self.inserted.partition_point(|&p| p < pos);
        let pos = pos.saturating_sub(shift).min(self.original.len());
        let line = self.lines.partition_point(|&start| start <= pos).max(1);
        let start = self.lines[line - 1];
        let column = self
            .original
            .get(start..pos)
            .map_or(1, |s| s.chars().count() + 1);
        (line as u32, column as u32)
    }

    /// The offset in the fixed text of a roxmltree line and column.
    fn offset(&self, row: u32, col: u32) -> usize {
        let mut start = 0;
        for _ in 1..row {
            match self.fixed[start..].find('\n') {
                Some(i) => start += i + 1,
                None => break,
            }
        }
        self.fixed[start..]
            .char_indices()
            .nth(col.saturating_sub(1) as usize)
            .map_or(self.fixed.len(), |(i, _)| start + i)
    }
}

/// Whether `rest` (after a `&`) starts an entity or character reference.
fn is_entity(rest: &str) -> bool {
    let Some(end) = rest.find(';') else {
        return false;
    };
    let name = &rest[..end];
    match name.strip_prefix('#') {
        Some(n) => match n.strip_prefix('x') {
            Some(hex) => !hex.is_empty() && hex.chars().all(|c| c.is_ascii_hexdigit()),
            None => !n.is_empty() && n.chars().all(|c| c.is_ascii_digit()),
        },
        None => !name.is_empty() && name.chars().all(|c| c.is_ascii_alphanumeric()),
    }
}

fn span_at(file: &Arc<str>, text: &Text, pos: usize) -> Span {
    let (line, column) = text.position(pos);
    Span {
        file: Arc::clone(file),
        line,
        column,
    }
}

fn element(file: &Arc<str>, doc: &Text, node: roxmltree::Node<'_, '_>) -> Element {
    Element {
        tag: node.tag_name().name().to_string(),
        attrs: node
            .attributes()
            .map(|a| Attr {
                name: a.name().to_string(),
                value: a.value().to_string(),
                span: span_at(file, doc, a.range().start),
            })
            .collect(),
        children: node
            .children()
            .filter(|c| c.is_element())
            .map(|c| element(file, doc, c))
            .collect(),
        span: span_at(file, doc, node.range().start),
    }
}

impl Importer<'_> {
    fn warn(&mut self, span: &Span, message: impl Into<String>) {
        self.notes.push(Note {
            span: span.clone(),
            message: message.into(),
            error: false,
        });
    }

    fn error(&mut self, span: &Span, message: impl Into<String>) {
        self.notes.push(Note {
            span: span.clone(),
            message: message.into(),
            error: true,
        });
    }

    /// Reads one file: its trees, models and includes. `from` is the `<include>` that named it.
    fn read_file(&mut self, path: &Path, text: Option<&str>, from: Option<&Span>) {
        let file: Arc<str> = Arc::from(path.display().to_string());
        let nowhere = Span {
            file: Arc::clone(&file),
            line: 0,
            column: 0,
        };
        if self.reading.iter().any(|p| p == path) {
            let chain: Vec<String> = self
                .reading
                .iter()
                .map(|p| p.display().to_string())
                .collect();
            self.error(
                from.unwrap_or(&nowhere),
                format!(
                    "include cycle: {} -> {}",
                    chain.join(" -> "),
                    path.display()
                ),
            );
            return;
        }
        if !self.read.insert(path.to_path_buf()) {
            return;
        }
        let owned;
        let text = match text {
            Some(t) => t,
            None => match self.reader.read(path) {
                Ok(bytes) => match String::from_utf8(bytes) {
                    Ok(s) => {
                        owned = s;
                        &owned
                    }
                    Err(_) => {
                        self.error(
                            from.unwrap_or(&nowhere),
                            format!("`{}` is not UTF-8", path.display()),
                        );
                        return;
                    }
                },
                Err(e) => {
                    self.error(
                        from.unwrap_or(&nowhere),
                        format!("cannot read `{}`: {e}", path.display()),
                    );
                    return;
                }
            },
        };
        let source = Text::new(text);
        if !source.inserted.is_empty() {
            let (line, column) = source.position(source.inserted[0]);
            let span = Span {
                file: Arc::clone(&file),
                line,
                column: column - 1,
            };
            self.warn(
                &span,
                "a bare `&` is read as `&amp;` (BT.CPP's parser accepts it, XML does not)",
            );
        }
        let doc = match roxmltree::Document::parse(&source.fixed) {
            Ok(doc) => doc,
            Err(e) => {
                let p = e.pos();
                let (line, column) = source.position(source.offset(p.row, p.col));
                let span = Span {
                    file: Arc::clone(&file),
                    line,
                    column,
                };
                let message = e.to_string();
                let message = message
                    .rsplit_once(" at ")
                    .map_or(message.as_str(), |(m, _)| m);
                self.error(&span, format!("malformed XML: {message}"));
                return;
            }
        };
        let doc_text = &source;
        let root = doc.root_element();
        let root_span = span_at(&file, doc_text, root.range().start);
        if root.tag_name().name() != "root" {
            self.error(
                &root_span,
                format!(
                    "a BehaviorTree.CPP file has a `<root>` element; found `<{}>`",
                    root.tag_name().name()
                ),
            );
            return;
        }
        let root = element(&file, doc_text, root);
        for attr in &root.attrs {
            match attr.name.as_str() {
                "BTCPP_format" => {
                    if attr.value != "4" {
                        self.warn(
                            &attr.span,
                            format!("BTCPP_format=\"{}\": read as version 4", attr.value),
                        );
                    }
                }
                "main_tree_to_execute" => {
                    if self.reading.is_empty() {
                        self.main = Some((attr.value.clone(), attr.span.clone()));
                    }
                }
                other => self.error(
                    &attr.span,
                    format!("unknown attribute `{other}` of `<root>`"),
                ),
            }
        }
        self.reading.push(path.to_path_buf());
        for child in &root.children {
            match child.tag.as_str() {
                "BehaviorTree" => self.behavior_tree(child),
                "TreeNodesModel" => self.models(child),
                "SousBlackboard" => self.initial_entries(child),
                "include" => match child.attr("path") {
                    Some(p) => {
                        if child.attr("ros_pkg").is_some() {
                            self.warn(&child.span, "`ros_pkg` is not supported: the path is read relative to this file");
                        }
                        let target = path.parent().unwrap_or(Path::new("")).join(&p.value);
                        self.read_file(&target, None, Some(&child.span));
                    }
                    None => self.error(&child.span, "`<include>` needs `path`"),
                },
                other => self.error(
                    &child.span,
                    format!("unknown element `<{other}>` under `<root>`"),
                ),
            }
        }
        self.reading.pop();
    }

    fn behavior_tree(&mut self, e: &Element) {
        let id = match e.attr("ID") {
            Some(id) => id.clone(),
            // BT.CPP allows one tree without an ID.
            None => Attr {
                name: "ID".into(),
                value: "MainTree".into(),
                span: e.span.clone(),
            },
        };
        for attr in &e.attrs {
            if !matches!(attr.name.as_str(), "ID" | "_fullpath" | "_description") {
                self.warn(
                    &attr.span,
                    format!("attribute `{}` of `<BehaviorTree>` is not kept", attr.name),
                );
            }
        }
        if self.trees.iter().any(|t| t.id == id.value) {
            self.error(&id.span, format!("tree `{}` is declared twice", id.value));
            return;
        }
        let mut roots = e.children.iter().filter(|c| c.tag != "Metadata");
        let root = roots.next().cloned();
        if let Some(extra) = roots.next() {
            self.error(
                &extra.span,
                format!(
                    "`<BehaviorTree ID=\"{}\">` has more than one root node",
                    id.value
                ),
            );
        }
        if root.is_none() {
            self.error(
                &e.span,
                format!("`<BehaviorTree ID=\"{}\">` is empty", id.value),
            );
        }
        self.trees.push(XmlTree {
            id: id.value.clone(),
            root,
            span: e.span.clone(),
        });
    }

    fn initial_entries(&mut self, e: &Element) {
        for entry in &e.children {
            let (Some(key), Some(value)) = (entry.attr("key"), entry.attr("value")) else {
                self.error(
                    &entry.span,
                    "a `<SousBlackboard>` entry needs `key` and `value`",
                );
                continue;
            };
            if !is_identifier(&key.value) {
                self.error(
                    &key.span,
                    format!("`{}` is not a sous entry name", key.value),
                );
                continue;
            }
            let ty = match entry.attr("type").map(|t| t.value.as_str()) {
                Some("bool") => ValueType::Bool,
                Some("int") => ValueType::Int,
                Some("float") => ValueType::Float,
                Some("string") => ValueType::String,
                Some("vector3") => ValueType::Vector3,
                Some("pose") => ValueType::Pose,
                Some("list") => ValueType::List,
                Some("map") => ValueType::Map,
                _ => ValueType::Any,
            };
            let parsed = parse_literal(&value.value, ty);
            self.blackboard
                .insert(key.value.clone(), parsed.coerce(ty).unwrap_or(parsed));
        }
    }

    fn models(&mut self, e: &Element) {
        for node in &e.children {
            let Some(id) = node.attr("ID") else {
                self.warn(
                    &node.span,
                    format!("`<{}>` in `<TreeNodesModel>` has no `ID`", node.tag),
                );
                continue;
            };
            let mut model = Model {
                subtree: node.tag == "SubTree",
                ..Model::default()
            };
            let family = match node.tag.as_str() {
                "Action" => Some(Category::Action),
                "Condition" => Some(Category::Condition),
                "Control" => Some(Category::Control),
                "Decorator" => Some(Category::Decorator),
                _ => None,
            };
            if let Some(family) = family {
                self.families.insert(snake_case(&id.value), family);
            }
            for port in &node.children {
                let direction = match port.tag.as_str() {
                    "input_port" => PortDirection::In,
                    "output_port" => PortDirection::Out,
                    "inout_port" => PortDirection::InOut,
                    _ => continue,
                };
                if let Some(name) = port.attr("name") {
                    model.ports.insert(name.value.clone(), direction);
                    if let Some(default) = port.attr("default") {
                        model
                            .defaults
                            .insert(name.value.clone(), default.value.clone());
                    }
                }
            }
            self.models.insert(id.value.clone(), model);
        }
    }

    /// Chooses the main tree, names the others as subtrees and translates them all.
    fn translate(&mut self, path: &Path) -> Option<TreeDef> {
        let file: Arc<str> = Arc::from(path.display().to_string());
        let main_index = match self.main.clone() {
            Some((id, span)) => match self.trees.iter().position(|t| t.id == id) {
                Some(i) => i,
                None => {
                    let known: Vec<&str> = self.trees.iter().map(|t| t.id.as_str()).collect();
                    self.error(
                        &span,
                        format!(
                            "main tree `{id}` is not declared (trees: {})",
                            known.join(", ")
                        ),
                    );
                    return None;
                }
            },
            None => {
                // BT.CPP needs `main_tree_to_execute` when there are several trees; the first
                // of the main file is the one a reader would take for it.
                let first = self.trees.iter().position(|t| *t.span.file == *file)?;
                if self.trees.len() > 1 {
                    let span = self.trees[first].span.clone();
                    let id = self.trees[first].id.clone();
                    self.warn(
                        &span,
                        format!("no `main_tree_to_execute`: `{id}` is taken as the main tree"),
                    );
                }
                first
            }
        };
        let mut names: BTreeMap<String, String> = BTreeMap::new();
        let mut taken: BTreeSet<String> = BTreeSet::new();
        for (i, t) in self.trees.iter().enumerate() {
            if i == main_index {
                continue;
            }
            let mut name = snake_case(&t.id);
            while !taken.insert(name.clone()) {
                name.push('_');
            }
            names.insert(t.id.clone(), name);
        }
        let trees = std::mem::take(&mut self.trees);
        let mut uses: BTreeMap<String, Uses> = BTreeMap::new();
        for t in &trees {
            if let Some(root) = &t.root {
                collect_uses(root, &mut uses);
            }
        }
        // Ports first (from the model, else inferred), so `subtree` nodes can be checked.
        let mut ports: BTreeMap<String, BTreeMap<String, PortDirection>> = BTreeMap::new();
        for (i, t) in trees.iter().enumerate() {
            if i == main_index {
                continue;
            }
            let p = self.subtree_ports(t, uses.get(&t.id), &trees);
            ports.insert(t.id.clone(), p);
        }
        let mut subtrees = BTreeMap::new();
        let mut main_root = None;
        for (i, t) in trees.iter().enumerate() {
            let Some(root) = &t.root else { continue };
            let mut scope = Scope::default();
            let globals = std::mem::take(&mut self.globals);
            let cx = Cx {
                names: &names,
                ports: &ports,
                globals: &globals,
            };
            let def = self.node(root, "", &cx, &mut scope);
            self.globals = globals;
            if i == main_index {
                main_root = def;
            } else if let (Some(def), Some(name)) = (def, names.get(&t.id)) {
                subtrees.insert(
                    name.clone(),
                    SubtreeDef {
                        name: name.clone(),
                        ports: ports.get(&t.id).cloned().unwrap_or_default(),
                        root: def,
                        span: t.span.clone(),
                    },
                );
            }
        }
        Some(TreeDef {
            name: Some(trees[main_index].id.clone()),
            scene: None,
            blackboard: std::mem::take(&mut self.blackboard),
            root: main_root?,
            subtrees,
            source: path.with_extension("yaml"),
            report: None,
        })
    }

    /// A subtree's ports: those its `<TreeNodesModel>` declares, else the entries its callers
    /// remap (all it uses, where one caller autoremaps), each directed by how the body uses it.
    fn subtree_ports(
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
    fn usage(&self, e: &Element, trees: &[XmlTree], out: &mut Scope, stack: &mut Vec<String>) {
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
                out.globals.extend(super::script_globals(&attr.value));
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
    fn port_direction(&self, tag: &str, attr: &str) -> Option<PortDirection> {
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

fn direction_of(usage: &Scope, key: &str) -> PortDirection {
    match (usage.reads.contains(key), usage.writes.contains(key)) {
        (_, false) => PortDirection::In,
        (false, true) => PortDirection::Out,
        (true, true) => PortDirection::InOut,
    }
}

fn collect_uses(e: &Element, uses: &mut BTreeMap<String, Uses>) {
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

/// `{key}` → `key`; `None` for anything else.
fn braced(value: &str) -> Option<&str> {
    let inner = value.strip_prefix('{')?.strip_suffix('}')?;
    (!inner.is_empty() && !inner.contains(['{', '}'])).then_some(inner)
}

/// An entry's name as BT.CPP writes it where a name is expected: `{key}` or `key`.
fn entry_name(value: &str) -> &str {
    braced(value).unwrap_or(value)
}

/// Names of subtrees and their ports, for translating `<SubTree>` nodes.
struct Cx<'a> {
    names: &'a BTreeMap<String, String>,
    ports: &'a BTreeMap<String, BTreeMap<String, PortDirection>>,
    globals: &'a BTreeMap<String, BTreeSet<String>>,
}

impl Importer<'_> {
    /// Translates one element and its children; `None` when it cannot stand as a node.
    fn node(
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
    fn reference(&mut self, key: &str, attr: &Attr) -> Option<ParamValue> {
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

    fn builtin_value(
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
    fn pure_script_condition(&mut self, def: &mut NodeDef) {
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

    fn required_ports(&mut self, tag: &str, def: &NodeDef, given: &[&str], span: &Span) {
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

    fn switch(&mut self, e: &Element, n: usize, def: &mut NodeDef, attrs: &[&Attr]) {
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

    fn subtree_node(&mut self, e: &Element, def: &mut NodeDef, attrs: &[&Attr], cx: &Cx<'_>) {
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
fn parse_literal(text: &str, ty: ValueType) -> Value {
    let scalar = |s: &str| -> Value {
        let s = s.trim();
        if let Ok(i) = s.parse::<i64>() {
            return Value::Int(i);
        }
        if let Ok(f) = s.parse::<f64>() {
            if f.is_finite() {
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

fn from_json(v: &serde_json::Value) -> Option<Value> {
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
