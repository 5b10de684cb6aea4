//! Checking a test file against the tree it tests: every mock and expectation names a node
//! of the tree, and a mock sets only ports its node writes.

use std::collections::BTreeSet;

use super::TestFile;
use crate::def::{NodeDef, ParamValue, Span, TreeDef};
use crate::ports::PortDirection;
use crate::value::Value;
use crate::yaml::diagnostics::{did_you_mean, Diagnostic};
use crate::yaml::loader::{Catalog, SUBTREE_KIND};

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

pub(super) fn check_targets(spec: &TestFile, tree: &TreeDef, diagnostics: &mut Vec<Diagnostic>) {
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
pub(super) fn check_mock_outputs(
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
