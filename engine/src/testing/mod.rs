//! Test support for trees, in Rust: definition builders (trees without YAML), scripted mocks,
//! a harness that runs a case at 100 Hz and checks expectations, and the halting-invariant
//! checker every engine test installs. The YAML test format (`spec`) is read into the same
//! `CaseSpec` the harness runs.

pub mod harness;
pub mod mock;
pub mod mutate;
pub mod ports;
pub mod spec;

use std::collections::BTreeMap;
use std::sync::Arc;

use crate::def::{NodeDef, Param, ParamValue, Span, SubtreeDef, TreeDef};
use crate::ports::PortDirection;
use crate::value::Value;

pub use harness::{run_case, CaseReport, HaltChecker, Harness, Mismatch, Run};
pub use mock::ScriptedMock;
pub use ports::MapPorts;

/// A node definition under construction; see [`node`].
#[derive(Clone, Debug)]
pub struct NodeBuilder {
    kind: String,
    name: Option<String>,
    params: BTreeMap<String, ParamValue>,
    children: Vec<NodeBuilder>,
}

/// Starts a node of `kind`: `node("retry").param("attempts", 3).child(node("check")…)`.
pub fn node(kind: &str) -> NodeBuilder {
    NodeBuilder {
        kind: kind.to_string(),
        name: None,
        params: BTreeMap::new(),
        children: Vec::new(),
    }
}

impl NodeBuilder {
    /// Sets the node's `name`.
    #[must_use]
    pub fn name(mut self, name: &str) -> Self {
        self.name = Some(name.to_string());
        self
    }

    /// A literal parameter.
    #[must_use]
    pub fn param(mut self, key: &str, value: impl Into<Value>) -> Self {
        self.params
            .insert(key.to_string(), ParamValue::Literal(value.into()));
        self
    }

    /// A blackboard reference, written as in YAML without the `$`: `"stroke.start"`.
    #[must_use]
    pub fn reference(mut self, key: &str, entry: &str) -> Self {
        let mut parts = entry.split('.').map(str::to_string);
        let entry_key = parts.next().unwrap_or_default();
        self.params.insert(
            key.to_string(),
            ParamValue::Ref {
                key: entry_key,
                fields: parts.collect(),
            },
        );
        self
    }

    /// Appends one child.
    #[must_use]
    pub fn child(mut self, child: NodeBuilder) -> Self {
        self.children.push(child);
        self
    }

    /// Appends children in order.
    #[must_use]
    pub fn children(mut self, children: impl IntoIterator<Item = NodeBuilder>) -> Self {
        self.children.extend(children);
        self
    }

    /// The definition, with paths as the YAML loader writes them (`tree/sequence[1]/wait`).
    pub fn build(&self, parent_path: &str) -> NodeDef {
        let path = format!("{parent_path}/{}", self.kind);
        let single = self.children.len() == 1;
        let span = test_span();
        NodeDef {
            kind: self.kind.clone(),
            name: self.name.clone(),
            params: self
                .params
                .iter()
                .map(|(k, v)| {
                    (
                        k.clone(),
                        Param {
                            value: v.clone(),
                            span: span.clone(),
                        },
                    )
                })
                .collect(),
            children: self
                .children
                .iter()
                .enumerate()
                .map(|(i, c)| {
                    if single {
                        c.build(&path)
                    } else {
                        c.build(&format!("{path}[{i}]"))
                    }
                })
                .collect(),
            path,
            span,
            conditions: Vec::new(),
        }
    }
}

fn test_span() -> Span {
    Span {
        file: Arc::from("<test>"),
        line: 1,
        column: 1,
    }
}

/// A tree definition under construction; see [`tree`].
#[derive(Clone, Debug)]
pub struct TreeBuilder {
    root: NodeBuilder,
    blackboard: BTreeMap<String, Value>,
    subtrees: BTreeMap<String, (Vec<(String, PortDirection)>, NodeBuilder)>,
}

/// Starts a tree with `root`.
pub fn tree(root: NodeBuilder) -> TreeBuilder {
    TreeBuilder {
        root,
        blackboard: BTreeMap::new(),
        subtrees: BTreeMap::new(),
    }
}

impl TreeBuilder {
    /// An initial blackboard entry.
    #[must_use]
    pub fn entry(mut self, key: &str, value: impl Into<Value>) -> Self {
        self.blackboard.insert(key.to_string(), value.into());
        self
    }

    /// A subtree `name` with its declared ports.
    pub fn subtree(
        mut self,
        name: &str,
        ports: &[(&str, PortDirection)],
        root: NodeBuilder,
    ) -> Self {
        let ports = ports.iter().map(|(p, d)| (p.to_string(), *d)).collect();
        self.subtrees.insert(name.to_string(), (ports, root));
        self
    }

    /// The tree definition; every span is line 1, column 1 of the file `<test>`.
    pub fn build(&self) -> TreeDef {
        TreeDef {
            name: None,
            scene: None,
            blackboard: self.blackboard.clone(),
            root: self.root.build("tree"),
            subtrees: self
                .subtrees
                .iter()
                .map(|(name, (ports, root))| {
                    (
                        name.clone(),
                        SubtreeDef {
                            name: name.clone(),
                            ports: ports.iter().cloned().collect(),
                            root: root.build(name),
                            span: test_span(),
                        },
                    )
                })
                .collect(),
            source: "<test>".into(),
            report: None,
        }
    }
}
