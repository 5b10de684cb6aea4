//! One mistake, two ways of writing the tree: a YAML file through the loader and a
//! hand-made `TreeDef` through `Tree::build` must report it in the same words.

use std::path::Path;

use crate::clock::Clock;
use crate::def::TreeDef;
use crate::ports::PortDirection;
use crate::registry::Registry;
use crate::testing::{node, tree};
use crate::tree::Tree;
use crate::value::Value;
use crate::yaml::load_str;

/// Every error of a load as (message, hint), sorted: the loader orders by place, the builder
/// by node, and the words are what is compared.
fn loaded(yaml: &str) -> Vec<(String, Option<String>)> {
    let registry = Registry::<Clock>::new();
    let Err(failure) = load_str(yaml, Path::new("trees/t.yaml"), &registry) else {
        panic!("the loader accepted\n{yaml}");
    };
    let mut errors: Vec<_> = failure
        .errors()
        .map(|d| (d.message.clone(), d.hint.clone()))
        .collect();
    errors.sort();
    errors
}

fn built(def: &TreeDef) -> Vec<(String, Option<String>)> {
    let registry = Registry::<Clock>::new();
    let Err(errors) = Tree::build(def, &registry) else {
        panic!("the builder accepted {def:?}");
    };
    let mut errors: Vec<_> = errors.into_iter().map(|e| (e.message, e.hint)).collect();
    errors.sort();
    errors
}

fn same(yaml: &str, def: TreeDef, expected: &str) {
    let from_yaml = loaded(yaml);
    assert_eq!(from_yaml, built(&def));
    assert!(
        from_yaml.iter().any(|(m, _)| m == expected),
        "{from_yaml:?}"
    );
}

#[test]
fn a_misspelt_kind() {
    same(
        "tree: { sequnce: [ always_success ] }\n",
        tree(node("sequnce").child(node("always_success"))).build(),
        "unknown node kind `sequnce`",
    );
}

#[test]
fn a_misspelt_port() {
    same(
        "tree: { wait: { secnds: 1 } }\n",
        tree(node("wait").param("secnds", 1i64)).build(),
        "unknown port `secnds` of `wait`",
    );
}

#[test]
fn a_literal_of_the_wrong_type() {
    same(
        "tree: { wait: { seconds: soon } }\n",
        tree(node("wait").param("seconds", "soon")).build(),
        "port `seconds` of `wait` expects a number; found the string `soon`",
    );
}

#[test]
fn a_literal_bound_to_an_output_port() {
    same(
        "blackboard: { q: [] }\ntree: { pop_front: { queue: $q, value: 3 } }\n",
        tree(
            node("pop_front")
                .reference("queue", "q")
                .param("value", 3i64),
        )
        .entry("q", Value::List(Vec::new()))
        .build(),
        "port `value` of `pop_front` is an output port and needs a blackboard reference; \
         found the number `3`",
    );
}

#[test]
fn an_unknown_subtree() {
    same(
        "tree: { subtree: { tree: rol } }\nsubtrees: { roll: { tree: always_success } }\n",
        tree(node("subtree").param("tree", "rol"))
            .subtree("roll", &[], node("always_success"))
            .build(),
        "unknown subtree `rol`",
    );
}

#[test]
fn a_misspelt_subtree_port() {
    same(
        "tree: { subtree: { tree: roll, reslt: $r } }\n\
         subtrees: { roll: { ports: { result: out }, tree: always_success } }\n",
        tree(
            node("subtree")
                .param("tree", "roll")
                .reference("reslt", "r"),
        )
        .subtree(
            "roll",
            &[("result", PortDirection::Out)],
            node("always_success"),
        )
        .build(),
        "subtree `roll` does not declare the port `reslt`",
    );
}

#[test]
fn a_recursive_subtree() {
    same(
        "tree: { subtree: { tree: a } }\n\
         subtrees:\n  a: { tree: { subtree: { tree: b } } }\n  b: { tree: { subtree: { tree: a } } }\n",
        tree(node("subtree").param("tree", "a"))
            .subtree("a", &[], node("subtree").param("tree", "b"))
            .subtree("b", &[], node("subtree").param("tree", "a"))
            .build(),
        "recursive subtree: a → b → a",
    );
}
