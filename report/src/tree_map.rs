//! `tree.json`: the built tree as the viewer draws it. One entry per node in the engine's
//! pre-order, the index that `trace.jsonl`'s status events carry in `i`, with the node's kind,
//! name, place in the YAML and its parameters as written.

use std::collections::{BTreeMap, HashMap};

use serde::Serialize;
use sous_engine::yaml::render::param_text;
use sous_engine::yaml::Sources;
use sous_engine::{NodeDef, Span, Tree, TreeDef, Value};

use super::trace::JsonValue;

/// Version of the layout below; the viewer refuses another.
pub const TREE_MAP_FORMAT: u32 = 1;

/// `tree.json`: the built tree's nodes in pre-order with where each is defined, and the
/// initial blackboard, for the viewer to draw before the first event.
#[derive(Serialize)]
pub struct TreeMap<'a> {
    /// [`TREE_MAP_FORMAT`].
    pub format: u32,
    /// The tree's name.
    pub name: &'a str,
    /// The tree file as given on the command line.
    pub file: String,
    /// Every node of the built tree, in pre-order (a trace event's `i` indexes it).
    pub nodes: Vec<MappedNode<'a>>,
    /// The initial blackboard of the root scope.
    pub blackboard: BTreeMap<&'a str, JsonValue<'a>>,
}

/// One node of [`TreeMap`].
#[derive(Serialize)]
pub struct MappedNode<'a> {
    /// Index in the built tree's pre-order.
    pub i: usize,
    /// The node's id (its path in the tree, or its given name).
    pub id: &'a str,
    /// The node kind (`sequence`, `roll`).
    pub kind: &'a str,
    /// The name given in the YAML, when there is one.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub name: Option<&'a str>,
    /// Depth below the root (the root is 0).
    pub depth: usize,
    /// Nodes in this node's subtree, itself included.
    pub size: usize,
    /// Index of the parent node; `None` for the root.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub parent: Option<usize>,
    /// The YAML file the node is defined in.
    pub file: &'a str,
    /// Line of the definition, from 1.
    pub line: u32,
    /// Column of the definition, from 1.
    pub column: u32,
    /// The YAML line the node starts on, as written.
    pub source: &'a str,
    /// Each parameter as written: a literal, or `$key` for a reference.
    pub params: BTreeMap<&'a str, String>,
    /// Whether a mock stands in for the node (tree tests).
    #[serde(skip_serializing_if = "std::ops::Not::not")]
    pub mocked: bool,
}

/// The map of `tree`, built from `def`; `sources` gives the YAML lines.
pub fn tree_map<'a, W: 'static>(
    name: &'a str,
    file: String,
    tree: &'a Tree<W>,
    def: &'a TreeDef,
    sources: &'a Sources,
) -> TreeMap<'a> {
    // A subtree's body is built once per use: its nodes share their definitions' spans.
    let mut by_span: HashMap<&Span, &NodeDef> = HashMap::new();
    collect(&def.root, &mut by_span);
    for sub in def.subtrees.values() {
        collect(&sub.root, &mut by_span);
    }
    let mut parents = vec![None; tree.len()];
    for i in 0..tree.len() {
        for c in tree.children(i) {
            parents[c] = Some(i);
        }
    }
    let nodes = tree
        .nodes()
        .map(|n| MappedNode {
            i: n.index,
            id: n.id,
            kind: n.kind,
            name: n.name,
            depth: n.depth,
            size: n.size,
            parent: parents[n.index],
            file: &n.span.file,
            line: n.span.line,
            column: n.span.column,
            source: source_line(sources, n.span),
            params: by_span
                .get(n.span)
                .map(|d| {
                    d.params
                        .iter()
                        .map(|(k, p)| (k.as_str(), param_text(&p.value)))
                        .collect()
                })
                .unwrap_or_default(),
            mocked: n.mocked,
        })
        .collect();
    TreeMap {
        format: TREE_MAP_FORMAT,
        name,
        file,
        nodes,
        blackboard: def
            .blackboard
            .iter()
            .map(|(k, v): (&String, &Value)| (k.as_str(), JsonValue(v)))
            .collect(),
    }
}

fn collect<'a>(node: &'a NodeDef, out: &mut HashMap<&'a Span, &'a NodeDef>) {
    out.insert(&node.span, node);
    for c in &node.children {
        collect(c, out);
    }
}

fn source_line<'a>(sources: &'a Sources, span: &Span) -> &'a str {
    sources
        .get(&span.file)
        .and_then(|text| text.lines().nth(span.line.saturating_sub(1) as usize))
        .map(str::trim_end)
        .unwrap_or("")
}

#[cfg(test)]
mod tests {
    use sous_engine::yaml::loader::load_str;
    use sous_engine::{Clock, Registry};

    use super::*;

    #[test]
    fn every_built_node_is_mapped_with_its_parent_params_and_line() {
        let registry = Registry::<Clock>::new();
        let text = "blackboard: { n: 2 }\ntree:\n  sequence:\n    - subtree: { name: a, tree: twice, v: $n }\n    - subtree: { name: b, tree: twice, v: 3 }\nsubtrees:\n  twice:\n    ports: { v: in }\n    tree:\n      repeat: { count: $v, child: { wait: { name: w, seconds: 0.01 } } }\n";
        let loaded = load_str(text, "mem.yaml".as_ref(), &registry).expect("loads");
        let tree = Tree::build(&loaded.tree, &registry).expect("builds");
        let map = tree_map("t", "mem.yaml".into(), &tree, &loaded.tree, &loaded.sources);
        let kinds: Vec<&str> = map.nodes.iter().map(|n| n.kind).collect();
        assert_eq!(
            kinds,
            ["sequence", "subtree", "repeat", "wait", "subtree", "repeat", "wait"]
        );
        let parents: Vec<Option<usize>> = map.nodes.iter().map(|n| n.parent).collect();
        assert_eq!(
            parents,
            [None, Some(0), Some(1), Some(2), Some(0), Some(4), Some(5)]
        );
        // Both uses of the body carry the body's parameters and its line.
        assert_eq!(map.nodes[2].params["count"], "$v");
        assert_eq!(map.nodes[5].params["count"], "$v");
        assert_eq!(map.nodes[4].params["v"], "3");
        assert_eq!((map.nodes[3].line, map.nodes[6].line), (10, 10));
        assert!(map.nodes[3].source.contains("wait: { name: w"));
        assert_eq!(map.nodes[0].size, 7);
        let json = serde_json::to_value(&map).expect("encodes");
        assert_eq!(json["blackboard"]["n"], 2);
        assert_eq!(json["nodes"][3]["id"], "w");
    }
}
