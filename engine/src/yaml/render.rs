//! Renders a loaded tree definition for people: an indented ASCII tree with kinds, names and
//! port bindings, or Graphviz DOT. Both walk the `TreeDef`, so what is shown is what loaded.

use std::fmt::Write;

use crate::def::{NodeDef, ParamValue, TreeDef};

/// The tree, then each subtree, as box-drawing ASCII.
pub fn ascii(tree: &TreeDef) -> String {
    let mut out = String::new();
    let title = tree.name.as_deref().unwrap_or("tree");
    let _ = writeln!(out, "{title} ({})", tree.source.display());
    ascii_node(&tree.root, "", "", &mut out);
    for sub in tree.subtrees.values() {
        let ports: Vec<String> = sub
            .ports
            .iter()
            .map(|(name, dir)| format!("{name}: {}", dir.as_str()))
            .collect();
        if ports.is_empty() {
            let _ = writeln!(out, "\nsubtree {}", sub.name);
        } else {
            let _ = writeln!(out, "\nsubtree {} {{ {} }}", sub.name, ports.join(", "));
        }
        ascii_node(&sub.root, "", "", &mut out);
    }
    out
}

fn ascii_node(node: &NodeDef, first: &str, rest: &str, out: &mut String) {
    let _ = writeln!(out, "{first}{}", label(node));
    let n = node.children.len();
    for (i, child) in node.children.iter().enumerate() {
        let last = i + 1 == n;
        let (branch, indent) = if last {
            ("└── ", "    ")
        } else {
            ("├── ", "│   ")
        };
        ascii_node(
            child,
            &format!("{rest}{branch}"),
            &format!("{rest}{indent}"),
            out,
        );
    }
}

/// `kind "name"  port=value …`.
fn label(node: &NodeDef) -> String {
    let mut s = node.kind.clone();
    if let Some(name) = &node.name {
        let _ = write!(s, " \"{name}\"");
    }
    for (port, param) in &node.params {
        let _ = write!(s, "  {port}={}", param_text(&param.value));
    }
    s
}

/// A parameter as written: its literal, or `$key.field…` for a reference.
pub fn param_text(v: &ParamValue) -> String {
    match v {
        ParamValue::Literal(value) => value.to_string(),
        ParamValue::Ref { key, fields } => {
            let mut s = format!("${key}");
            for f in fields {
                s.push('.');
                s.push_str(f);
            }
            s
        }
    }
}

/// Graphviz DOT: one cluster for the tree and one per subtree; `subtree` nodes point to the
/// root of the subtree they run (dashed).
pub fn dot(tree: &TreeDef) -> String {
    let mut out = String::from("digraph tree {\n  node [shape=box, fontname=\"monospace\"];\n");
    let mut ids = Counter(0);
    let mut links = Vec::new();
    let mut roots = Vec::new();
    let clusters = std::iter::once(("tree", &tree.root))
        .chain(tree.subtrees.values().map(|s| (s.name.as_str(), &s.root)));
    for (i, (name, root)) in clusters.enumerate() {
        let _ = writeln!(out, "  subgraph cluster_{i} {{\n    label={};", quote(name));
        let id = dot_node(root, &mut ids, &mut out, &mut links);
        roots.push((name.to_string(), id));
        out.push_str("  }\n");
    }
    for (from, target) in links {
        if let Some((_, to)) = roots.iter().find(|(name, _)| *name == target) {
            let _ = writeln!(out, "  n{from} -> n{to} [style=dashed];");
        }
    }
    out.push_str("}\n");
    out
}

struct Counter(usize);

fn dot_node(
    node: &NodeDef,
    ids: &mut Counter,
    out: &mut String,
    links: &mut Vec<(usize, String)>,
) -> usize {
    let id = ids.0;
    ids.0 += 1;
    let _ = writeln!(out, "    n{id} [label={}];", quote(&label(node)));
    if node.kind == crate::yaml::loader::SUBTREE_KIND {
        if let Some(ParamValue::Literal(crate::value::Value::String(target))) =
            node.params.get("tree").map(|p| &p.value)
        {
            links.push((id, target.clone()));
        }
    }
    for child in &node.children {
        let c = dot_node(child, ids, out, links);
        let _ = writeln!(out, "    n{id} -> n{c};");
    }
    id
}

fn quote(s: &str) -> String {
    format!("\"{}\"", s.replace('\\', "\\\\").replace('"', "\\\""))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::clock::Clock;
    use crate::registry::Registry;
    use crate::yaml::loader::load_str;
    use std::path::Path;

    const TREE: &str = "name: demo\ntree:\n  sequence:\n    - wait: { name: pause, seconds: 1 }\n    - retry:\n        attempts: 2\n        child: { subtree: { tree: s } }\nsubtrees:\n  s: { tree: always_success }\n";

    #[test]
    fn ascii_shows_kinds_names_and_ports() {
        let t = load_str(TREE, Path::new("d.yaml"), &Registry::<Clock>::new()).unwrap();
        assert_eq!(
            ascii(&t.tree),
            "demo (d.yaml)\nsequence\n├── wait \"pause\"  seconds=1\n└── retry  attempts=2\n    └── subtree  tree=\"s\"\n\nsubtree s\nalways_success\n"
        );
    }

    #[test]
    fn dot_links_subtree_nodes_to_their_subtree() {
        let t = load_str(TREE, Path::new("d.yaml"), &Registry::<Clock>::new()).unwrap();
        let d = dot(&t.tree);
        assert!(d.starts_with("digraph tree {"));
        assert!(d.contains("n0 -> n1;") && d.contains("n2 -> n3;"), "{d}");
        assert!(d.contains("n3 -> n4 [style=dashed];"), "{d}");
        assert!(d.contains("label=\"wait \\\"pause\\\"  seconds=1\""), "{d}");
    }
}
