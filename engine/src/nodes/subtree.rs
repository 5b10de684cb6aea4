//! `subtree`: instantiates a tree declared under `subtrees:` in its own blackboard scope,
//! with the ports given here remapped (`subtree: { tree: roll_stroke, stroke: $stroke }`).

use crate::node::{Category, NodeSpec};
use crate::node_cx::Behavior;
use crate::node_cx::NodeCx;
use crate::ports::PortDecl;
use crate::status::Status;
use crate::value::ValueType;

pub(crate) fn spec() -> NodeSpec {
    NodeSpec::new(
        "subtree",
        Category::Action,
        "Runs the subtree `tree` in its own blackboard scope. Every other parameter remaps one \
         of the subtree's declared ports: `$key` shares the caller's entry, a literal sets it.",
    )
    .port(PortDecl::input(
        "tree",
        ValueType::String,
        "Name of a subtree declared under `subtrees:`.",
    ))
}

/// The subtree's root is this node's only child; its status is the subtree's.
struct Subtree;

impl<W> Behavior<W> for Subtree {
    fn tick(&mut self, cx: &mut NodeCx<'_, '_, W>) -> Status {
        cx.tick_child(0)
    }
}

pub(crate) fn boxed<W>() -> Box<dyn Behavior<W>> {
    Box::new(Subtree)
}
