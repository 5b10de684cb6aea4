//! The tree-file loader: turns spanned YAML into a `TreeDef`, checking every node kind, port,
//! literal type, `$` reference, name and subtree against the node catalog (the registry), and
//! reporting every problem of a file in one run, each with file:line:column and a hint.
//!
//! The reading is split by what is read: `node` (one node and its parameters), `subtrees`
//! (subtree headers, `subtree` nodes and recursion) and `words` (the shared phrasing of
//! literals, references and hints). The rules a programmatic `TreeDef` is held to as well
//! (kinds, ports, literal types, subtrees, recursion) are `crate::validate`'s, words included.

mod conditions;
mod node;
mod subtrees;
mod words;

use std::collections::{BTreeMap, BTreeSet};
use std::path::Path;

use crate::def::{Span, SubtreeDef, TreeDef};
use crate::ports::PortDirection;
use crate::validate::suggest::quoted;
use crate::value::Value;
use crate::yaml::diagnostics::{did_you_mean, Diagnostic, LoadFailure, Sources};
use crate::yaml::include::{FileReader, Includes};
use crate::yaml::spanned::{Key, Yaml, YamlData};
use words::invalid_name;

pub use crate::validate::{Catalog, SUBTREE_KIND};
pub use crate::yaml::include::SourceDoc;
pub use words::{is_identifier, literal, parse_ref};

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
    /// The tree, includes merged.
    pub tree: TreeDef,
    /// Warnings only: any error would have failed the load.
    pub warnings: Vec<Diagnostic>,
    /// The text of every file read, for rendering the warnings.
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

struct Loader<'c> {
    catalog: &'c dyn Catalog,
    diagnostics: Vec<Diagnostic>,
    subtree_ports: BTreeMap<String, BTreeMap<String, PortDirection>>,
}

/// What reading one tree (the main one or a subtree) consults and collects: passed to every
/// node of that tree instead of threading its parts one by one.
struct TreeCx<'b> {
    /// Initial blackboard entries; `$` references of the main tree are checked against them
    /// (a subtree's entries are its ports, bound by each `subtree` node).
    blackboard: &'b BTreeMap<String, Value>,
    main: bool,
    /// Node names seen so far, each unique in its tree.
    names: BTreeMap<String, Span>,
    /// Subtrees this tree instantiates, with the place of each `subtree` node.
    uses: Vec<(String, Span)>,
    /// Entries the tree's nodes read (`$key` on an input port, names in an expression),
    /// with the place of each read, and the entries its nodes write.
    reads: Vec<(String, Span)>,
    writes: BTreeSet<String>,
}

impl<'b> TreeCx<'b> {
    fn new(blackboard: &'b BTreeMap<String, Value>, main: bool) -> Self {
        TreeCx {
            blackboard,
            main,
            names: BTreeMap::new(),
            uses: Vec::new(),
            reads: Vec::new(),
            writes: BTreeSet::new(),
        }
    }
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
        let folder = main.path.parent().unwrap_or(Path::new(""));
        let scene_name = self.top_string(&main.doc, "scene");
        let scene = scene_name.as_ref().map(|s| folder.join(s));
        if let (Some(name), Some(path), Some(v)) = (&scene_name, &scene, main.doc.get("scene")) {
            if !includes.is_file(path) {
                self.error(
                    Diagnostic::error(
                        &v.span,
                        format!(
                            "scene `{name}` not found: there is no file `{}`",
                            path.display()
                        ),
                    )
                    .with_hint(format!(
                        "a tree's paths are relative to the tree file's folder, `{}`",
                        if folder.as_os_str().is_empty() {
                            Path::new(".")
                        } else {
                            folder
                        }
                        .display()
                    )),
                );
            }
        }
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
            let mut cx = TreeCx::new(&blackboard, false);
            let root = match &header.body {
                Some(body) => self.node(body, &header.name, &mut cx),
                None => None,
            };
            // A subtree's own entries are its ports, bound by each `subtree` node.
            cx.writes.extend(header.ports.keys().cloned());
            self.check_reads(&cx, &format!("subtree `{}`", header.name));
            uses.insert(header.name.clone(), cx.uses);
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

        let mut cx = TreeCx::new(&blackboard, true);
        let root = match main.doc.get("tree") {
            Some(body) => self.node(body, "tree", &mut cx),
            None => {
                self.error(
                    Diagnostic::error(&main.doc.span, "missing `tree:` (the root node)")
                        .with_hint("add `tree:` with one node, e.g. `tree: { sequence: [...] }`"),
                );
                None
            }
        };
        cx.writes.extend(blackboard.keys().cloned());
        self.check_reads(&cx, "the tree");
        for (span, problem) in crate::validate::recursion(&uses) {
            self.error(Diagnostic::problem(&span, problem));
        }
        let report = main
            .doc
            .get("report")
            .map(|r| super::report::read_report(r, &mut self.diagnostics));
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

    /// An entry a node reads must be written by a node of the same tree, be one of its
    /// ports (a subtree) or be in the initial blackboard (the main tree): else the read fails
    /// at run time, a fault a fallback would take for a decision. Reported once per entry.
    fn check_reads(&mut self, cx: &TreeCx<'_>, scope: &str) {
        let mut reported = BTreeSet::new();
        for (key, span) in &cx.reads {
            if cx.writes.contains(key) || !reported.insert(key.as_str()) {
                continue;
            }
            let hint =
                did_you_mean(key, cx.writes.iter().map(String::as_str)).unwrap_or_else(|| {
                    if scope == "the tree" {
                        format!("add `{key}` to `blackboard:`, or bind it to a node's output")
                    } else {
                        format!("declare a port `{key}` and bind it where the subtree is used")
                    }
                });
            self.error(
                Diagnostic::error(
                    span,
                    format!(
                        "nothing in {scope} writes `{key}`{}",
                        if scope == "the tree" {
                            " and the blackboard has no such entry"
                        } else {
                            ", and it is not one of the subtree's ports"
                        }
                    ),
                )
                .with_hint(hint),
            );
        }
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
}

#[cfg(test)]
mod tests;
