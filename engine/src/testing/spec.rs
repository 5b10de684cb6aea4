//! The YAML tree-test format (`*.test.yaml`, docs/tree-format.md): reading a test file
//! into cases with spans, checked against the tree it tests, with the loader's diagnostics.

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};
use std::sync::Arc;

use crate::def::{NodeDef, ParamValue, Span, TreeDef};
use crate::ports::PortDirection;
use crate::registry::Registry;
use crate::status::Status;
use crate::testing::harness::{run_case, CaseReport};
use crate::value::Value;
use crate::world::World;
use crate::yaml::diagnostics::{did_you_mean, Diagnostic, LoadFailure, Sources};
use crate::yaml::include::{DiskReader, FileReader};
use crate::yaml::loader::{literal, Catalog, SUBTREE_KIND};
use crate::yaml::spanned::{self, Key, Yaml, YamlData};

/// A test file: the tree under test and its cases.
#[derive(Clone, Debug, PartialEq)]
pub struct TestFile {
    pub path: PathBuf,
    /// The tree file, resolved relative to the test file.
    pub tree: PathBuf,
    pub tree_span: Span,
    pub cases: Vec<CaseSpec>,
}

/// One case: how to set the tree up and what must hold when it finishes.
#[derive(Clone, Debug, PartialEq)]
pub struct CaseSpec {
    pub name: String,
    pub span: Span,
    /// Overrides of the tree's initial blackboard entries.
    pub blackboard: BTreeMap<String, Value>,
    pub mocks: Vec<MockSpec>,
    /// Root ticks allowed before the case fails (default 1000).
    pub max_ticks: Option<u64>,
    /// `world: sim`: run against the real simulator instead of failing on unmocked skills.
    pub world_sim: bool,
    pub expect: Expect,
    /// Where each node named in `ticked` and `halted` is written, for diagnostics.
    pub expect_targets: Vec<(String, Span)>,
}

/// A node replaced by a script: by node name, or by kind for every node of that kind.
#[derive(Clone, Debug, PartialEq)]
pub struct MockSpec {
    pub target: String,
    pub span: Span,
    /// Statuses returned on successive ticks; the last one repeats.
    pub script: Vec<Status>,
    /// Output ports written (through the node's own bindings) when the mock completes.
    pub set: BTreeMap<String, Value>,
    /// Where each port of `set` is named, for the check that the node declares it.
    pub set_spans: BTreeMap<String, Span>,
}

/// `ticks: 5`, `ticks: { max: 5 }` or `ticks: { min: 2 }`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum TickBound {
    Exactly(u64),
    AtMost(u64),
    AtLeast(u64),
}

/// What a case expects; absent fields are not checked.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Expect {
    pub status: Option<Status>,
    pub ticks: Option<TickBound>,
    /// Ticks a node received, by name or kind (a kind sums all its nodes).
    pub ticked: BTreeMap<String, u64>,
    /// Nodes (name or kind) that must have been halted.
    pub halted: Vec<String>,
    pub blackboard: BTreeMap<String, Value>,
    /// Status transitions in order, as `"id: status"`.
    pub trace: Option<Vec<String>>,
}

/// A test file with the tree it tests, both checked.
#[derive(Debug)]
pub struct LoadedTest {
    pub file: TestFile,
    pub tree: TreeDef,
    pub sources: Sources,
}

/// Reads the test file at `path`, loads its tree with `catalog`, and checks that every mock,
/// `ticked` and `halted` entry names a node of that tree.
pub fn load_test_file(path: &Path, catalog: &dyn Catalog) -> Result<LoadedTest, LoadFailure> {
    load_test_with(path, None, catalog, &DiskReader)
}

/// As [`load_test_file`], with `text` standing for the test file and files read by `reader`.
pub fn load_test_with(
    path: &Path,
    text: Option<&str>,
    catalog: &dyn Catalog,
    reader: &dyn FileReader,
) -> Result<LoadedTest, LoadFailure> {
    let file: Arc<str> = path.display().to_string().into();
    let mut sources = Sources::default();
    let fail = |d: Diagnostic, sources: Sources| LoadFailure {
        diagnostics: vec![d],
        sources,
    };
    let at = Span {
        file: file.clone(),
        line: 1,
        column: 1,
    };
    let bytes = match text {
        Some(t) => t.as_bytes().to_vec(),
        None => reader.read(path).map_err(|e| {
            fail(
                Diagnostic::error(&at, format!("cannot read `{file}`: {e}")),
                Sources::default(),
            )
        })?,
    };
    let parsed = spanned::parse_bytes(&bytes, &file).map_err(|d| fail(d, Sources::default()))?;
    sources.insert(file.clone(), String::from_utf8_lossy(&bytes).into());
    let mut reader_state = SpecReader {
        diagnostics: parsed.diagnostics,
    };
    let spec = match parsed.document {
        Some(doc) if doc.data != YamlData::Null => reader_state.test_file(&doc, path),
        _ => {
            reader_state.diagnostics.push(
                Diagnostic::error(&at, "the file is empty")
                    .with_hint("a test file has `tree:` and `cases:`"),
            );
            None
        }
    };
    let mut diagnostics = reader_state.diagnostics;
    let Some(spec) = spec.filter(|_| !diagnostics.iter().any(Diagnostic::is_error)) else {
        return Err(LoadFailure {
            diagnostics,
            sources,
        });
    };
    let loaded = match crate::yaml::loader::load_with(&spec.tree, None, catalog, reader) {
        Ok(l) => l,
        Err(mut f) => {
            f.sources.merge(sources);
            f.diagnostics.insert(
                0,
                Diagnostic::error(&spec.tree_span, "the tree under test does not load")
                    .with_hint("its errors follow"),
            );
            return Err(f);
        }
    };
    sources.merge(loaded.sources);
    check_targets(&spec, &loaded.tree, &mut diagnostics);
    check_mock_outputs(&spec, &loaded.tree, catalog, &mut diagnostics);
    if diagnostics.iter().any(Diagnostic::is_error) {
        return Err(LoadFailure {
            diagnostics,
            sources,
        });
    }
    Ok(LoadedTest {
        file: spec,
        tree: loaded.tree,
        sources,
    })
}

impl LoadedTest {
    /// Runs every case, each on a fresh world from `world`.
    pub fn run<W: World + 'static>(
        &self,
        registry: &Registry<W>,
        mut world: impl FnMut() -> W,
    ) -> Vec<CaseReport> {
        self.file
            .cases
            .iter()
            .map(|case| run_case(&self.tree, registry, case, &mut world()))
            .collect()
    }
}

/// Every name and kind of the tree and its subtrees, which mocks and expectations address.
fn ids(tree: &TreeDef) -> BTreeSet<String> {
    fn walk(node: &NodeDef, out: &mut BTreeSet<String>) {
        out.insert(node.kind.clone());
        out.insert(node.id().to_string());
        for child in &node.children {
            walk(child, out);
        }
    }
    let mut out = BTreeSet::new();
    walk(&tree.root, &mut out);
    for sub in tree.subtrees.values() {
        walk(&sub.root, &mut out);
    }
    out
}

fn check_targets(spec: &TestFile, tree: &TreeDef, diagnostics: &mut Vec<Diagnostic>) {
    let known = ids(tree);
    let mut check = |target: &str, span: &Span, what: &str| {
        if !known.contains(target) {
            let hint = did_you_mean(target, known.iter().map(String::as_str))
                .unwrap_or_else(|| "name a node by its `name`, its path or its kind".into());
            diagnostics.push(
                Diagnostic::error(
                    span,
                    format!("{what} `{target}` matches no node of the tree"),
                )
                .with_hint(hint),
            );
        }
    };
    for case in &spec.cases {
        for mock in &case.mocks {
            check(&mock.target, &mock.span, "mock");
        }
        for (target, span) in &case.expect_targets {
            check(target, span, "expectation for");
        }
    }
}

/// A mock's `set` writes through the node's own output ports: each port it names must be an
/// output (or in-out) port of every node the mock replaces.
fn check_mock_outputs(
    spec: &TestFile,
    tree: &TreeDef,
    catalog: &dyn Catalog,
    diagnostics: &mut Vec<Diagnostic>,
) {
    fn walk<'t>(node: &'t NodeDef, out: &mut Vec<&'t NodeDef>) {
        out.push(node);
        for child in &node.children {
            walk(child, out);
        }
    }
    let mut nodes = Vec::new();
    walk(&tree.root, &mut nodes);
    for sub in tree.subtrees.values() {
        walk(&sub.root, &mut nodes);
    }
    // The ports a node writes, by name.
    let outputs = |node: &NodeDef| -> Vec<String> {
        let written = |d: PortDirection| d != PortDirection::In;
        if node.kind == SUBTREE_KIND {
            let name = match node.params.get("tree").map(|p| &p.value) {
                Some(ParamValue::Literal(Value::String(n))) => n.clone(),
                _ => return Vec::new(),
            };
            tree.subtrees.get(&name).map_or(Vec::new(), |s| {
                s.ports
                    .iter()
                    .filter(|(_, d)| written(**d))
                    .map(|(p, _)| p.clone())
                    .collect()
            })
        } else {
            catalog.spec(&node.kind).map_or(Vec::new(), |s| {
                s.ports
                    .iter()
                    .filter(|p| written(p.direction))
                    .map(|p| p.name.to_string())
                    .collect()
            })
        }
    };
    for case in &spec.cases {
        for mock in &case.mocks {
            let replaced = nodes
                .iter()
                .filter(|n| n.id() == mock.target || n.kind == mock.target);
            for node in replaced {
                let ports = outputs(node);
                for (port, span) in &mock.set_spans {
                    if ports.iter().any(|p| p == port) {
                        continue;
                    }
                    let hint =
                        did_you_mean(port, ports.iter().map(String::as_str)).unwrap_or_else(|| {
                            if ports.is_empty() {
                                format!("`{}` has no output ports", node.kind)
                            } else {
                                format!(
                                    "its output ports are {}",
                                    ports
                                        .iter()
                                        .map(|p| format!("`{p}`"))
                                        .collect::<Vec<_>>()
                                        .join(", ")
                                )
                            }
                        });
                    diagnostics.push(
                        Diagnostic::error(
                            span,
                            format!(
                                "mock `{}` sets `{port}`, which is not an output port of `{}` ({})",
                                mock.target,
                                node.id(),
                                node.kind
                            ),
                        )
                        .with_hint(hint),
                    );
                }
            }
        }
    }
}

struct SpecReader {
    diagnostics: Vec<Diagnostic>,
}

impl SpecReader {
    fn error(&mut self, d: Diagnostic) {
        self.diagnostics.push(d);
    }

    fn test_file(&mut self, doc: &Yaml, path: &Path) -> Option<TestFile> {
        let Some(top) = doc.as_map() else {
            self.error(Diagnostic::error(
                &doc.span,
                format!(
                    "a test file is a map with `tree:` and `cases:`; found {}",
                    doc.describe()
                ),
            ));
            return None;
        };
        let mut tree = None;
        let mut cases = Vec::new();
        let mut cases_seen = false;
        for (key, v) in top {
            match key.text.as_str() {
                "tree" => match v.as_str() {
                    Some(t) => {
                        tree = Some((
                            path.parent().unwrap_or(Path::new("")).join(t),
                            v.span.clone(),
                        ))
                    }
                    None => self.error(Diagnostic::error(
                        &v.span,
                        format!(
                            "`tree` is the path of the tree file; found {}",
                            v.describe()
                        ),
                    )),
                },
                "cases" => {
                    cases_seen = true;
                    match &v.data {
                        YamlData::Seq(items) if !items.is_empty() => {
                            cases = items.iter().filter_map(|c| self.case(c)).collect()
                        }
                        _ => self.error(
                            Diagnostic::error(&v.span, "`cases` must be a non-empty list of cases")
                                .with_hint("each case is `- name: …` with `expect:`"),
                        ),
                    }
                }
                other => self.unknown_key(key, other, &["tree", "cases"], "a test file"),
            }
        }
        if !cases_seen {
            self.error(Diagnostic::error(&doc.span, "missing `cases:`"));
        }
        let Some((tree, tree_span)) = tree else {
            self.error(
                Diagnostic::error(&doc.span, "missing `tree:` (the tree file under test)")
                    .with_hint("write `tree: ../examples/hello.yaml`, relative to this file"),
            );
            return None;
        };
        let mut names = BTreeMap::<&str, &Span>::new();
        for case in &cases {
            if let Some(first) = names.insert(&case.name, &case.span) {
                let d =
                    Diagnostic::error(&case.span, format!("duplicate case name `{}`", case.name))
                        .with_note(first, "first used here");
                self.diagnostics.push(d);
            }
        }
        Some(TestFile {
            path: path.to_path_buf(),
            tree,
            tree_span,
            cases,
        })
    }

    fn unknown_key(&mut self, key: &Key, text: &str, known: &[&str], what: &str) {
        let hint = did_you_mean(text, known.iter().copied()).unwrap_or_else(|| {
            let list: Vec<String> = known.iter().map(|k| format!("`{k}`")).collect();
            format!("{what} has the keys {}", list.join(", "))
        });
        self.error(
            Diagnostic::error(&key.span, format!("unknown key `{text}` in {what}")).with_hint(hint),
        );
    }

    fn case(&mut self, v: &Yaml) -> Option<CaseSpec> {
        const KEYS: [&str; 6] = [
            "name",
            "blackboard",
            "mocks",
            "max_ticks",
            "world",
            "expect",
        ];
        let Some(entries) = v.as_map() else {
            self.error(Diagnostic::error(
                &v.span,
                format!("a case is a map; found {}", v.describe()),
            ));
            return None;
        };
        let mut case = CaseSpec {
            name: String::new(),
            span: v.span.clone(),
            blackboard: BTreeMap::new(),
            mocks: Vec::new(),
            max_ticks: None,
            world_sim: false,
            expect: Expect::default(),
            expect_targets: Vec::new(),
        };
        let mut named = false;
        for (key, value) in entries {
            match key.text.as_str() {
                "name" => match value.as_str() {
                    Some(n) if !n.is_empty() => {
                        case.name = n.to_string();
                        named = true;
                    }
                    _ => self.error(Diagnostic::error(
                        &value.span,
                        "a case `name` is a non-empty string",
                    )),
                },
                "blackboard" => case.blackboard = self.values(value, "blackboard"),
                "mocks" => case.mocks = self.mocks(value),
                "max_ticks" => case.max_ticks = self.count(value, "max_ticks"),
                "world" => match value.as_str() {
                    Some("sim") => case.world_sim = true,
                    _ => self.error(
                        Diagnostic::error(
                            &value.span,
                            format!("`world` can only be `sim`; found {}", value.describe()),
                        )
                        .with_hint("leave `world` out to run without the simulator"),
                    ),
                },
                "expect" => case.expect = self.expect(value, &mut case.expect_targets),
                other => self.unknown_key(key, other, &KEYS, "a case"),
            }
        }
        if !named {
            self.error(Diagnostic::error(&v.span, "a case needs a `name`"));
        }
        Some(case)
    }

    /// A map of entry names to literal values.
    fn values(&mut self, v: &Yaml, what: &str) -> BTreeMap<String, Value> {
        let mut out = BTreeMap::new();
        let Some(entries) = v.as_map() else {
            self.error(Diagnostic::error(
                &v.span,
                format!("`{what}` must be a map of entries; found {}", v.describe()),
            ));
            return out;
        };
        for (key, value) in entries {
            match literal(value) {
                Ok(val) => {
                    out.insert(key.text.clone(), val);
                }
                Err(d) => self.error(d),
            }
        }
        out
    }

    fn count(&mut self, v: &Yaml, what: &str) -> Option<u64> {
        match v.data {
            YamlData::Int(i) if i >= 0 => Some(i as u64),
            _ => {
                self.error(Diagnostic::error(
                    &v.span,
                    format!(
                        "`{what}` must be a whole number ≥ 0; found {}",
                        v.describe()
                    ),
                ));
                None
            }
        }
    }

    fn status(&mut self, v: &Yaml) -> Option<Status> {
        let parsed = v.as_str().and_then(Status::parse);
        if parsed.is_none() {
            let known = ["running", "success", "failure", "skipped"];
            let hint = v
                .as_str()
                .and_then(|s| did_you_mean(s, known))
                .unwrap_or_else(|| {
                    "a status is `running`, `success`, `failure` or `skipped`".into()
                });
            self.error(
                Diagnostic::error(
                    &v.span,
                    format!("expected a status; found {}", v.describe()),
                )
                .with_hint(hint),
            );
        }
        parsed
    }

    /// One status or a non-empty list of them.
    fn script(&mut self, v: &Yaml) -> Option<Vec<Status>> {
        match &v.data {
            YamlData::Seq(items) if items.is_empty() => {
                self.error(Diagnostic::error(
                    &v.span,
                    "a status script needs at least one status",
                ));
                None
            }
            YamlData::Seq(items) => {
                let statuses: Vec<Option<Status>> = items.iter().map(|i| self.status(i)).collect();
                statuses.into_iter().collect()
            }
            _ => self.status(v).map(|s| vec![s]),
        }
    }

    fn mocks(&mut self, v: &Yaml) -> Vec<MockSpec> {
        let Some(entries) = v.as_map() else {
            self.error(
                Diagnostic::error(
                    &v.span,
                    format!(
                        "`mocks` must be a map from node names or kinds; found {}",
                        v.describe()
                    ),
                )
                .with_hint("write `mocks: { approach: success, done: [running, success] }`"),
            );
            return Vec::new();
        };
        let mut out = Vec::new();
        for (key, value) in entries {
            let mut set_spans = BTreeMap::new();
            let (script, set) = match &value.data {
                YamlData::Map(fields) => {
                    let mut script = None;
                    let mut set = BTreeMap::new();
                    for (k, f) in fields {
                        match k.text.as_str() {
                            "status" => script = self.script(f),
                            "set" => {
                                set = self.values(f, "set");
                                set_spans = f
                                    .as_map()
                                    .map(|m| {
                                        m.iter()
                                            .map(|(k, _)| (k.text.clone(), k.span.clone()))
                                            .collect()
                                    })
                                    .unwrap_or_default();
                            }
                            other => self.unknown_key(k, other, &["status", "set"], "a mock"),
                        }
                    }
                    if script.is_none() && !fields.iter().any(|(k, _)| k.text == "status") {
                        self.error(Diagnostic::error(
                            &value.span,
                            format!("mock `{}` has no `status`", key.text),
                        ));
                    }
                    (script, set)
                }
                _ => (self.script(value), BTreeMap::new()),
            };
            if let Some(script) = script {
                out.push(MockSpec {
                    target: key.text.clone(),
                    span: key.span.clone(),
                    script,
                    set,
                    set_spans,
                });
            }
        }
        out
    }

    fn expect(&mut self, v: &Yaml, targets: &mut Vec<(String, Span)>) -> Expect {
        const KEYS: [&str; 6] = ["status", "ticks", "ticked", "halted", "blackboard", "trace"];
        let mut expect = Expect::default();
        let Some(entries) = v.as_map() else {
            self.error(Diagnostic::error(
                &v.span,
                format!("`expect` must be a map; found {}", v.describe()),
            ));
            return expect;
        };
        for (key, value) in entries {
            match key.text.as_str() {
                "status" => expect.status = self.status(value),
                "ticks" => expect.ticks = self.tick_bound(value),
                "ticked" => {
                    if let Some(m) = self.map_of(value, "ticked") {
                        for (k, n) in m {
                            if let Some(n) = self.count(n, "ticked") {
                                targets.push((k.text.clone(), k.span.clone()));
                                expect.ticked.insert(k.text.clone(), n);
                            }
                        }
                    }
                }
                "halted" => {
                    if let YamlData::Seq(items) = &value.data {
                        targets.extend(
                            items
                                .iter()
                                .filter_map(|i| Some((i.as_str()?.to_string(), i.span.clone()))),
                        );
                    }
                    expect.halted = self.strings(value, "halted");
                }
                "blackboard" => expect.blackboard = self.values(value, "blackboard"),
                "trace" => expect.trace = Some(self.strings(value, "trace")),
                other => self.unknown_key(key, other, &KEYS, "`expect`"),
            }
        }
        expect
    }

    fn map_of<'y>(&mut self, v: &'y Yaml, what: &str) -> Option<&'y [(Key, Yaml)]> {
        let m = v.as_map();
        if m.is_none() {
            self.error(Diagnostic::error(
                &v.span,
                format!("`{what}` must be a map; found {}", v.describe()),
            ));
        }
        m
    }

    fn strings(&mut self, v: &Yaml, what: &str) -> Vec<String> {
        let YamlData::Seq(items) = &v.data else {
            self.error(Diagnostic::error(
                &v.span,
                format!("`{what}` must be a list of strings; found {}", v.describe()),
            ));
            return Vec::new();
        };
        let mut out = Vec::new();
        for item in items {
            match item.as_str() {
                Some(s) => out.push(s.to_string()),
                None => self.error(Diagnostic::error(
                    &item.span,
                    format!("`{what}` lists strings; found {}", item.describe()),
                )),
            }
        }
        out
    }

    fn tick_bound(&mut self, v: &Yaml) -> Option<TickBound> {
        if let YamlData::Int(_) = v.data {
            return self.count(v, "ticks").map(TickBound::Exactly);
        }
        match v.as_map() {
            Some([(k, n)]) if k.text == "max" => self.count(n, "ticks.max").map(TickBound::AtMost),
            Some([(k, n)]) if k.text == "min" => self.count(n, "ticks.min").map(TickBound::AtLeast),
            _ => {
                self.error(Diagnostic::error(
                    &v.span,
                    format!(
                        "`ticks` is a number, `{{ max: N }}` or `{{ min: N }}`; found {}",
                        v.describe()
                    ),
                ));
                None
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::clock::Clock;

    /// Files in memory.
    struct Files(BTreeMap<PathBuf, String>);

    impl FileReader for Files {
        fn read(&self, path: &Path) -> Result<Vec<u8>, String> {
            self.0
                .get(path)
                .map(|t| t.as_bytes().to_vec())
                .ok_or_else(|| "No such file or directory".to_string())
        }
    }

    const TREE: &str = "blackboard: { q: [1] }\ntree:\n  sequence:\n    - wait: { name: pause, seconds: 0.02 }\n    - pop_front: { name: done, queue: $q, value: $x }\n";

    fn load(test: &str) -> Result<LoadedTest, LoadFailure> {
        let files = Files(BTreeMap::from([(
            PathBuf::from("t/tree.yaml"),
            TREE.to_string(),
        )]));
        load_test_with(
            Path::new("t/x.test.yaml"),
            Some(test),
            &Registry::<Clock>::new(),
            &files,
        )
    }

    fn errors(test: &str) -> Vec<String> {
        match load(test) {
            Ok(_) => Vec::new(),
            Err(f) => f.diagnostics.iter().map(Diagnostic::short).collect(),
        }
    }

    #[test]
    fn reads_every_field_of_a_case() {
        let t = load(
            "tree: tree.yaml\ncases:\n  - name: all\n    blackboard: { n: 2 }\n    mocks:\n      pause: [running, success]\n      done: { status: success, set: { value: 1 } }\n    max_ticks: 50\n    world: sim\n    expect:\n      status: success\n      ticks: { max: 5 }\n      ticked: { pause: 2 }\n      halted: [done]\n      blackboard: { n: 2 }\n      trace: [\"pause: running\"]\n",
        )
        .unwrap_or_else(|f| panic!("{f}"));
        assert_eq!(t.file.tree, PathBuf::from("t/tree.yaml"));
        let case = &t.file.cases[0];
        assert_eq!(case.blackboard["n"], Value::Int(2));
        assert_eq!(case.mocks[0].script, vec![Status::Running, Status::Success]);
        assert_eq!(case.mocks[1].set["value"], Value::Int(1));
        assert_eq!((case.max_ticks, case.world_sim), (Some(50), true));
        assert_eq!(case.expect.ticks, Some(TickBound::AtMost(5)));
        assert_eq!(case.expect.ticked["pause"], 2);
        assert_eq!(case.expect.halted, vec!["done".to_string()]);
        assert_eq!(
            case.expect.trace.as_deref(),
            Some(&["pause: running".to_string()][..])
        );
        assert_eq!(case.expect_targets[0].1.line, 13);
    }

    #[test]
    fn runs_cases_through_the_harness() {
        let t = load("tree: tree.yaml\ncases:\n  - name: waits two ticks\n    expect: { status: success, ticks: 3, ticked: { done: 1 } }\n  - name: wrong\n    expect: { ticks: 1 }\n").unwrap_or_else(|f| panic!("{f}"));
        let reports = t.run(&Registry::<Clock>::new(), Clock::new);
        assert!(reports[0].passed(), "{:?}", reports[0].mismatches);
        assert_eq!(reports[1].mismatches.len(), 1);
        assert_eq!(
            reports[1].mismatches[0].to_string(),
            "ticks: expected 1, got 3"
        );
    }

    #[test]
    fn reports_errors_with_their_places() {
        assert_eq!(
            errors("tree: tree.yaml\ncases:\n  - name: a\n    mocks: { pase: succes }\n    expect: { ticks: { most: 3 }, statu: success }\n"),
            vec![
                "4:20: expected a status; found the string `succes`",
                "5:22: `ticks` is a number, `{ max: N }` or `{ min: N }`; found a map",
                "5:35: unknown key `statu` in `expect`",
            ]
        );
        assert_eq!(
            errors("tree: tree.yaml\ncases:\n  - name: a\n    mocks: { pase: success }\n    expect: { halted: [don] }\n"),
            vec![
                "4:14: mock `pase` matches no node of the tree",
                "5:24: expectation for `don` matches no node of the tree",
            ]
        );
        assert_eq!(
            errors("tree: gone.yaml\ncases: []\n"),
            vec!["2:8: `cases` must be a non-empty list of cases"]
        );
        let missing_tree = load("tree: gone.yaml\ncases:\n  - name: a\n").unwrap_err();
        assert_eq!(
            missing_tree.diagnostics[0].short(),
            "1:7: the tree under test does not load"
        );
    }

    #[test]
    fn a_mock_setting_a_port_its_node_does_not_write_is_refused_where_it_is_named() {
        assert_eq!(
            errors("tree: tree.yaml\ncases:\n  - name: a\n    mocks:\n      done: { status: success, set: { valeu: 1 } }\n      pause: { status: success, set: { seconds: 1 } }\n"),
            vec![
                "5:39: mock `done` sets `valeu`, which is not an output port of `done` (pop_front)",
                "6:40: mock `pause` sets `seconds`, which is not an output port of `pause` (wait)",
            ]
        );
    }
}
