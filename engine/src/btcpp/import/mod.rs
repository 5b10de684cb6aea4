//! BehaviorTree.CPP v4 XML → a sous `TreeDef` and its YAML text. Built-ins map to their sous
//! kinds (see `BUILTINS`), `{key}` to `$key`, scripts to evalexpr; `<SubTree>` to `subtree`
//! nodes with their ports inferred from the remappings and the bodies; other nodes are kept
//! by name (`ApproachObject` → `approach_object`) with a warning, for `sous check` to list.

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};
use std::sync::Arc;

use super::{by_xml, script_from_btcpp, snake_case, Conv, Note, MAX_SWITCH_CASES};
use crate::def::{Condition, ConditionKind, NodeDef, Param, ParamValue, Span, SubtreeDef, TreeDef};
use crate::expr::script::entries_used;
use crate::node::Category;
use crate::ports::PortDirection;
use crate::value::{Value, ValueType};
use crate::yaml::include::FileReader;
use crate::yaml::loader::{is_identifier, Catalog, SUBTREE_KIND};

mod nodes;
mod ports;
mod xml;

use ports::collect_uses;

/// What an import gives: the tree, its YAML text and the warnings (unmapped nodes and
/// attributes, approximations), each at its place in the XML.
#[derive(Debug)]
pub struct Imported {
    /// The imported tree.
    pub tree: TreeDef,
    /// The tree as sous YAML text.
    pub yaml: String,
    /// What could not be mapped exactly; none is an error (errors make the import fail).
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
}

/// `{key}` → `key`; `None` for anything else.
pub(super) fn braced(value: &str) -> Option<&str> {
    let inner = value.strip_prefix('{')?.strip_suffix('}')?;
    (!inner.is_empty() && !inner.contains(['{', '}'])).then_some(inner)
}

/// An entry's name as BT.CPP writes it where a name is expected: `{key}` or `key`.
pub(super) fn entry_name(value: &str) -> &str {
    braced(value).unwrap_or(value)
}

/// Names of subtrees and their ports, for translating `<SubTree>` nodes.
struct Cx<'a> {
    names: &'a BTreeMap<String, String>,
    ports: &'a BTreeMap<String, BTreeMap<String, PortDirection>>,
    globals: &'a BTreeMap<String, BTreeSet<String>>,
}
