//! A built behaviour tree and its public face: build it from a `TreeDef`, tick and halt it
//! against a world, look its nodes up. The arena and the walk are in `node_cx` and `tick`,
//! the build in `builder`.

mod builder;

use crate::bindings::{write_entry, PortTable};
use crate::blackboard::{Blackboard, TypeMismatch};
use crate::def::{Span, TreeDef};
use crate::node_cx::{Env, NodeSlot, FORGET_NOTHING};
use crate::observer::Observer;
use crate::registry::Registry;
use crate::status::Status;
use crate::tick::{halt_at, tick_at};
use crate::value::Value;

pub use crate::bindings::Failure;
pub use builder::{BuildError, Override};

/// A read-only view of one node, for lookups, renderers and tests.
#[derive(Debug, Clone, Copy)]
pub struct NodeView<'a> {
    /// Position in pre-order (the root is 0).
    pub index: usize,
    /// The node's name, or its path when unnamed.
    pub id: &'a str,
    /// The node's YAML kind.
    pub kind: &'a str,
    /// The node's `name`, when given.
    pub name: Option<&'a str>,
    /// Path from the tree's root (`tree/sequence[1]/roll`).
    pub path: &'a str,
    /// Where the node is written.
    pub span: &'a Span,
    /// Distance from the root (the root is 0; a subtree's root is one below its `subtree`).
    pub depth: usize,
    /// Nodes in this node's subtree, itself included: its descendants are the indices
    /// `index + 1 .. index + size`.
    pub size: usize,
    /// The node's current status.
    pub status: Status,
    /// Ticks this node received since the tree was built.
    pub ticks: u64,
    /// Times this node was halted while Running.
    pub halts: u64,
    /// Whether a test double replaced this node's behaviour.
    pub mocked: bool,
}

/// A behaviour tree ready to tick against a world `W`.
///
/// ```
/// use sous_engine::testing::{node, tree};
/// use sous_engine::{Clock, Registry, Runner, Status, Tree, Value};
///
/// let def = tree(node("sequence").children([
///     node("wait").param("seconds", 0.05),
///     node("set_blackboard").param("key", "done").param("value", true),
/// ]))
/// .build();
/// let mut tree = Tree::build(&def, &Registry::<Clock>::new()).expect("a valid tree");
/// let outcome = Runner::new().run(&mut tree, &mut Clock::new());
/// // Ticks at t = 0.00 … 0.05 s: the wait is over on the sixth.
/// assert_eq!((outcome.status, outcome.ticks), (Status::Success, 6));
/// assert_eq!(tree.blackboard().get("done"), Some(&Value::Bool(true)));
/// ```
pub struct Tree<W> {
    nodes: Vec<NodeSlot<W>>,
    offsets: Vec<u32>,
    table: PortTable,
}

impl<W: 'static> Tree<W> {
    /// Builds `def` with the kinds of `registry`, returning every error found.
    pub fn build(def: &TreeDef, registry: &Registry<W>) -> Result<Tree<W>, Vec<BuildError>> {
        Tree::build_with(def, registry, &mut |_, _| None)
    }

    /// Builds `def`, letting `overrides` replace nodes by id (see [`Override`]).
    pub fn build_with(
        def: &TreeDef,
        registry: &Registry<W>,
        overrides: &mut Override<'_, W>,
    ) -> Result<Tree<W>, Vec<BuildError>> {
        let built = builder::build(def, registry, overrides)?;
        Ok(Tree {
            nodes: built.nodes,
            offsets: built.offsets,
            table: built.table,
        })
    }
}

impl<W> Tree<W> {
    /// Ticks the root once at simulation time `time` (seconds). A root that completed on the
    /// previous tick starts a new activation.
    pub fn tick(&mut self, world: &mut W, time: f64) -> Status {
        if self.nodes.first().map(|n| n.status) != Some(Status::Running) {
            self.table.failure = None;
            self.table.unexplained = None;
        }
        self.table.time = time;
        let mut env = Env {
            world,
            table: &mut self.table,
            offsets: &self.offsets,
        };
        tick_at(&mut self.nodes, 0, &mut env, FORGET_NOTHING)
    }

    /// Halts the tree: every running node is halted, children before parents, once.
    pub fn halt(&mut self, world: &mut W, time: f64) {
        self.table.time = time;
        let mut env = Env {
            world,
            table: &mut self.table,
            offsets: &self.offsets,
        };
        halt_at(&mut self.nodes, &mut env);
    }

    /// The root's status.
    pub fn status(&self) -> Status {
        self.nodes.first().map_or(Status::Idle, |n| n.status)
    }

    /// The leaf failure (node id and reason) of the current or latest root activation.
    pub fn failure(&self) -> Option<&Failure> {
        self.table.failure.as_ref()
    }

    /// Why the current or latest root activation failed, as `node: reason`: the latest leaf
    /// failure, which is the leaf failure with a reason ([`Tree::failure`]) unless a
    /// condition came out false after it (`node: false`).
    /// `None` when no leaf failed.
    pub fn failure_reason(&self) -> Option<String> {
        let table = &self.table;
        match (table.unexplained, &table.failure) {
            (Some((index, seen)), _) if seen == table.failures => {
                Some(format!("{}: false", table.ids[index as usize]))
            }
            (_, Some(f)) => Some(format!("{}: {}", f.node, f.reason)),
            (_, None) => None,
        }
    }

    /// Adds an observer; it sees every later transition and blackboard write.
    pub fn add_observer(&mut self, observer: Box<dyn Observer>) {
        self.table.observers.push(observer);
    }

    /// Removes and returns the observers (e.g. to read what a recorder saw).
    pub fn take_observers(&mut self) -> Vec<Box<dyn Observer>> {
        std::mem::take(&mut self.table.observers)
    }

    /// The blackboard, to read entries.
    pub fn blackboard(&self) -> &Blackboard {
        &self.table.blackboard
    }

    /// Writes `key` of the root scope, as a node would (observers see it).
    pub fn set_blackboard(
        &mut self,
        key: &str,
        value: Value,
        time: f64,
    ) -> Result<(), TypeMismatch> {
        let table = &mut self.table;
        let id = table.blackboard.entry_id(0, key);
        write_entry(&mut table.blackboard, &mut table.observers, time, id, value)
    }

    /// Number of nodes, subtree nodes included.
    pub fn len(&self) -> usize {
        self.nodes.len()
    }

    /// Whether the tree has no nodes.
    pub fn is_empty(&self) -> bool {
        self.nodes.is_empty()
    }

    /// Every node in pre-order.
    pub fn nodes(&self) -> impl Iterator<Item = NodeView<'_>> {
        (0..self.nodes.len()).map(move |i| self.view(i))
    }

    /// The first node (in pre-order) whose id, name or path is `id`.
    pub fn node<'a>(&'a self, id: &'a str) -> Option<NodeView<'a>> {
        self.nodes_matching(id).next()
    }

    /// Every node whose id, name or path is `id` (a named node inside a subtree used twice
    /// appears once per use).
    pub fn nodes_matching<'a>(&'a self, id: &'a str) -> impl Iterator<Item = NodeView<'a>> + 'a {
        self.nodes()
            .filter(move |n| n.id == id || n.path == id || n.name == Some(id))
    }

    /// Indices of the children of the node at `index`, in order.
    pub fn children(&self, index: usize) -> impl Iterator<Item = usize> + '_ {
        self.nodes[index]
            .offsets
            .of(&self.offsets)
            .iter()
            .map(move |&o| index + o as usize)
    }

    fn view(&self, index: usize) -> NodeView<'_> {
        let n = &self.nodes[index];
        NodeView {
            index,
            id: &self.table.ids[index],
            kind: &n.meta.kind,
            name: n.meta.name.as_deref(),
            path: &n.meta.path,
            span: &n.meta.span,
            depth: n.meta.depth as usize,
            size: n.meta.len as usize,
            status: n.status,
            ticks: n.ticks,
            halts: n.meta.halts,
            mocked: n.meta.mocked,
        }
    }
}
