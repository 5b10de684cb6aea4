//! The YAML tree-test format (`*.test.yaml`, docs/tree-format.md): what a test file says
//! (its cases, mocks and expectations) and loading one with the tree it tests. Reading the
//! YAML is `read`'s; checking the cases against the tree is `targets`'.

mod read;
mod targets;

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::sync::Arc;

use crate::def::{Span, TreeDef};
use crate::registry::Registry;
use crate::status::Status;
use crate::testing::harness::{run_case, CaseReport};
use crate::value::Value;
use crate::world::World;
use crate::yaml::diagnostics::{Diagnostic, LoadFailure, Sources};
use crate::yaml::include::{DiskReader, FileReader};
use crate::yaml::loader::Catalog;
use crate::yaml::spanned::{self, YamlData};
use read::SpecReader;
use targets::{check_mock_outputs, check_targets};

/// A test file: the tree under test and its cases.
#[derive(Clone, Debug, PartialEq)]
pub struct TestFile {
    /// The test file's path.
    pub path: PathBuf,
    /// The tree file, resolved relative to the test file.
    pub tree: PathBuf,
    /// Where the tree file is named.
    pub tree_span: Span,
    /// The cases, in file order.
    pub cases: Vec<CaseSpec>,
}

/// One case: how to set the tree up and what must hold when it finishes.
#[derive(Clone, Debug, PartialEq)]
pub struct CaseSpec {
    /// The case's name.
    pub name: String,
    /// Where the case is declared.
    pub span: Span,
    /// Overrides of the tree's initial blackboard entries.
    pub blackboard: BTreeMap<String, Value>,
    /// Nodes replaced by scripts.
    pub mocks: Vec<MockSpec>,
    /// Root ticks allowed before the case fails (default 1000).
    pub max_ticks: Option<u64>,
    /// `world: sim`: run against the real simulator instead of failing on unmocked skills.
    pub world_sim: bool,
    /// What must hold when the run ends.
    pub expect: Expect,
    /// Where each node named in `ticked` and `halted` is written, for diagnostics.
    pub expect_targets: Vec<(String, Span)>,
}

/// A node replaced by a script: by node name, or by kind for every node of that kind.
#[derive(Clone, Debug, PartialEq)]
pub struct MockSpec {
    /// Name of the node mocked, or the kind whose nodes are all mocked.
    pub target: String,
    /// Where the mock is declared.
    pub span: Span,
    /// Statuses returned on successive ticks; the last one repeats.
    pub script: Vec<Status>,
    /// Output ports written (through the node's own bindings) when the mock completes.
    pub set: BTreeMap<String, Value>,
    /// Where each port of `set` is named, for the check that the node declares it.
    pub set_spans: BTreeMap<String, Span>,
    /// The reason a scripted failure gives (default `mocked failure`).
    pub reason: Option<String>,
}

/// `ticks: 5`, `ticks: { max: 5 }` or `ticks: { min: 2 }`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum TickBound {
    /// Exactly this many root ticks.
    Exactly(u64),
    /// At most this many root ticks.
    AtMost(u64),
    /// At least this many root ticks.
    AtLeast(u64),
}

/// What a case expects; absent fields are not checked.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Expect {
    /// The root's final status.
    pub status: Option<Status>,
    /// Root ticks performed.
    pub ticks: Option<TickBound>,
    /// Ticks a node received, by name or kind (a kind sums all its nodes).
    pub ticked: BTreeMap<String, u64>,
    /// Nodes (name or kind) that must have been halted.
    pub halted: Vec<String>,
    /// Root-scope entries and their final values, numbers compared with a relative tolerance
    /// of 10⁻⁶ ([`approx_eq`](crate::testing::harness::approx_eq)).
    pub blackboard: BTreeMap<String, Value>,
    /// Status transitions in order, as `"id: status"`.
    pub trace: Option<Vec<String>>,
}

/// A test file with the tree it tests, both checked.
#[derive(Debug)]
pub struct LoadedTest {
    /// The test file.
    pub file: TestFile,
    /// The tree it tests, loaded and checked.
    pub tree: TreeDef,
    /// The text of every file read, for rendering diagnostics.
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

#[cfg(test)]
mod tests;
