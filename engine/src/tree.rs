//! A built behaviour tree: nodes in one pre-ordered arena (a node's descendants follow it), so
//! ticking walks slices without lookups or allocation. Halting and resetting are done here,
//! in the core, for every node kind: a completed node's descendants go back to Idle, a halted
//! node's running descendants are halted first, and an action hears `on_halted` only when it
//! was Running.

use crate::blackboard::{types_compatible, Blackboard, Slot as EntrySlot, TypeMismatch};
use crate::context::{Leftovers, PortError, TickContext};
use crate::def::{NodeDef, ParamValue, Span, TreeDef};
use crate::node::{Action, Category, NodeSpec};
use crate::nodes::{self, Behavior};
use crate::observer::{BlackboardWrite, Observer, Transition};
use crate::ports::{PortDecl, PortDirection};
use crate::registry::{Maker, Registry};
use crate::status::Status;
use crate::value::{FromValue, Value};
use std::mem::ManuallyDrop;

/// An error found while building a tree, at the place in the file it comes from.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{}:{}:{}: {message}", span.file, span.line, span.column)]
pub struct BuildError {
    pub span: Span,
    pub message: String,
}

/// The leaf failure that ended the latest activation of the root, with its reason.
#[derive(Debug, Clone, PartialEq)]
pub struct Failure {
    pub node: String,
    pub reason: String,
}

/// What a port of one node is bound to.
#[derive(Debug, Clone)]
pub(crate) enum Binding {
    /// Unset optional port without default.
    Unset,
    Literal(Value),
    Entry {
        slot: EntrySlot,
        fields: Box<[String]>,
    },
}

#[derive(Debug, Clone)]
pub(crate) struct PortBinding {
    pub(crate) decl: PortDecl,
    pub(crate) binding: Binding,
}

/// One node of the arena: what a tick touches, in one cache line (the arena of a large tree
/// outgrows the L1 cache at two lines a node). What a tick only reads lives in tables of the
/// tree (ids and ports in its [`Board`], child offsets beside it), reached through the counts
/// and positions kept here.
#[repr(align(64))]
pub(crate) struct Slot<W> {
    status: Status,
    place: Place,
    /// The node's children, as offsets from this slot, in [`Env::offsets`].
    offsets: Run,
    behavior: Kind<W>,
    ticks: u64,
    meta: Box<NodeMeta>,
}

const _: () = assert!(
    std::mem::size_of::<Slot<()>>() == 64,
    "a slot is one cache line"
);

/// Where a node's rows are in the board's tables: what a leaf's context points to.
pub(crate) struct Place {
    /// Position in pre-order: the node's row in [`Board::ids`], reported to observers.
    index: u32,
    /// The node's bindings in [`Board::ports`].
    ports: Run,
}

/// A node's rows in one of the tree's tables.
#[derive(Clone, Copy, Default)]
struct Run {
    start: u32,
    len: u32,
}

impl Run {
    /// The run of `len` rows that starts at the end of `table` (pushed next).
    fn at_end<T>(table: &[T], len: usize) -> Run {
        Run {
            start: table.len() as u32,
            len: len as u32,
        }
    }

    fn is_empty(self) -> bool {
        self.len == 0
    }

    fn of<T>(self, table: &[T]) -> &[T] {
        let start = self.start as usize;
        &table[start..start + self.len as usize]
    }
}

/// How a node behaves: a built-in driven through [`Behavior`], or a user action called
/// directly (one indirection and one dynamic call per tick, as a hand-written loop would).
enum Kind<W> {
    Builtin(Box<dyn Behavior<W>>),
    Action {
        action: Box<dyn Action<W>>,
        /// Conditions must answer at once; Running from one is a failure.
        condition: bool,
    },
}

impl<W> Slot<W> {
    fn id<'b>(&self, board: &'b Board) -> &'b str {
        &board.ids[self.place.index as usize]
    }
}

impl<W> Kind<W> {
    fn action(action: Box<dyn Action<W>>, category: Category) -> Self {
        Kind::Action {
            action,
            condition: category == Category::Condition,
        }
    }
}

/// What a node is, for lookups, observers and messages; not read by ticking.
struct NodeMeta {
    kind: String,
    name: Option<String>,
    path: String,
    span: Span,
    depth: u32,
    mocked: bool,
    /// Number of slots of this node's subtree, itself included.
    len: u32,
    /// Times the node was halted while Running.
    halts: u64,
}

/// A read-only view of one node, for lookups, renderers and tests.
#[derive(Debug, Clone, Copy)]
pub struct NodeView<'a> {
    /// Position in pre-order (the root is 0).
    pub index: usize,
    /// The node's name, or its path when unnamed.
    pub id: &'a str,
    pub kind: &'a str,
    pub name: Option<&'a str>,
    pub path: &'a str,
    pub span: &'a Span,
    /// Distance from the root (the root is 0; a subtree's root is one below its `subtree`).
    pub depth: usize,
    /// Nodes in this node's subtree, itself included: its descendants are the indices
    /// `index + 1 .. index + size`.
    pub size: usize,
    pub status: Status,
    /// Ticks this node received since the tree was built.
    pub ticks: u64,
    /// Times this node was halted while Running.
    pub halts: u64,
    /// Whether a test double replaced this node's behaviour.
    pub mocked: bool,
}

/// Everything a tick needs besides the arena.
pub(crate) struct Env<'e, W> {
    world: &'e mut W,
    board: &'e mut Board,
    /// Every composite's child offsets, in pre-order: read by the core while it ticks and
    /// halts, so kept out of the board that leaves borrow mutably.
    offsets: &'e [u32],
}

/// What a leaf's context reaches, owned by the tree so that a context borrows all of it with
/// one pointer and needs no more than that built on every tick.
pub(crate) struct Board {
    /// Simulation time of the current tick or halt (s).
    time: f64,
    blackboard: Blackboard,
    observers: Vec<Box<dyn Observer>>,
    failure: Option<Failure>,
    /// Each node's name, or its path when unnamed, by pre-order position.
    ids: Vec<Box<str>>,
    ports: Vec<PortBinding>,
    /// The reason a built-in gave ([`NodeCx::fail`]), until the core takes it: almost every
    /// tick leaves none, so the tree tests this once after a built-in's tick.
    leftovers: Option<Box<Leftovers>>,
}

/// Replaces the behaviour of a node while a tree is built (test doubles): given the node's id
/// and definition, `Some(action)` stands in for the node, which keeps its declared ports.
pub type Override<'a, W> = dyn FnMut(&str, &NodeDef) -> Option<Box<dyn Action<W>>> + 'a;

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
    nodes: Vec<Slot<W>>,
    offsets: Vec<u32>,
    board: Board,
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
        let mut builder = Builder {
            registry,
            def,
            nodes: Vec::new(),
            ids: Vec::new(),
            ports: Vec::new(),
            offsets: Vec::new(),
            blackboard: Blackboard::new(),
            errors: Vec::new(),
            overrides,
            stack: Vec::new(),
        };
        for (key, value) in &def.blackboard {
            let slot = builder.blackboard.slot(0, key);
            if let Err(e) = builder.blackboard.write(slot, value.clone()) {
                builder.errors.push(BuildError {
                    span: def.root.span.clone(),
                    message: e.to_string(),
                });
            }
        }
        builder.node(&def.root, 0, 0, None);
        if !builder.errors.is_empty() {
            return Err(builder.errors);
        }
        Ok(Tree {
            nodes: builder.nodes,
            offsets: builder.offsets,
            board: Board {
                time: 0.0,
                blackboard: builder.blackboard,
                observers: Vec::new(),
                failure: None,
                ids: builder.ids,
                ports: builder.ports,
                leftovers: None,
            },
        })
    }
}

impl<W> Tree<W> {
    /// Ticks the root once at simulation time `time` (seconds). A root that completed on the
    /// previous tick starts a new activation.
    pub fn tick(&mut self, world: &mut W, time: f64) -> Status {
        if self.nodes.first().map(|n| n.status) != Some(Status::Running) {
            self.board.failure = None;
        }
        self.board.time = time;
        let mut env = Env {
            world,
            board: &mut self.board,
            offsets: &self.offsets,
        };
        tick_at(&mut self.nodes, 0, &mut env, FORGET_NOTHING)
    }

    /// Halts the tree: every running node is halted, children before parents, once.
    pub fn halt(&mut self, world: &mut W, time: f64) {
        self.board.time = time;
        let mut env = Env {
            world,
            board: &mut self.board,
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
        self.board.failure.as_ref()
    }

    pub fn add_observer(&mut self, observer: Box<dyn Observer>) {
        self.board.observers.push(observer);
    }

    /// Removes and returns the observers (e.g. to read what a recorder saw).
    pub fn take_observers(&mut self) -> Vec<Box<dyn Observer>> {
        std::mem::take(&mut self.board.observers)
    }

    pub fn blackboard(&self) -> &Blackboard {
        &self.board.blackboard
    }

    /// Writes `key` of the root scope, as a node would (observers see it).
    pub fn set_blackboard(
        &mut self,
        key: &str,
        value: Value,
        time: f64,
    ) -> Result<(), TypeMismatch> {
        let board = &mut self.board;
        let slot = board.blackboard.slot(0, key);
        write_entry(
            &mut board.blackboard,
            &mut board.observers,
            time,
            slot,
            value,
        )
    }

    pub fn len(&self) -> usize {
        self.nodes.len()
    }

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
            id: &self.board.ids[index],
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

/// The `forget` of a tick that forgets nothing: no tick leaves its node Idle (a node that
/// answers Idle fails), so Idle never matches a status to forget, and the test stays one
/// compare.
pub(crate) const FORGET_NOTHING: Status = Status::Idle;

/// Ticks the node at `nodes[start]`, whose descendants follow it (the slice may go on past
/// them: children are reached through the node's offsets). Inlined into the composites'
/// loops, so that a leaf's tick costs no call of its own besides the action's. A node that
/// returns `forget` is left Idle (see [`NodeCx::tick_child_forgetting`]).
#[inline(always)]
fn tick_at<W>(nodes: &mut [Slot<W>], start: usize, env: &mut Env<'_, W>, forget: Status) -> Status {
    let Some(me) = nodes.get(start) else {
        return Status::Failure;
    };
    if me.status != Status::Idle && me.status != Status::Running {
        restart(&mut nodes[start..], env);
    }
    // Only a composite needs its descendants split off; a leaf's tick indexes its own slot.
    if let Kind::Builtin(_) = nodes[start].behavior {
        return tick_builtin(&mut nodes[start..], env, forget);
    }
    let me = &mut nodes[start];
    me.ticks += 1;
    let Kind::Action { action, condition } = &mut me.behavior else {
        unreachable!("built-ins are ticked above")
    };
    // An action is a leaf (the builder gives it no children): nothing to reset. Only the
    // common outcome (a status other than Idle, nothing left over) is settled here; the rest
    // goes through `settle_action`, out of line.
    let call = if me.status == Status::Idle {
        ActionCall::Start
    } else {
        ActionCall::Running
    };
    let (status, leftovers) = call_action(&mut **action, call, &me.place, env);
    // `|`, not `||`: one branch, not taken, on the three rare outcomes.
    if leftovers.is_some() | (status == Status::Idle) | (*condition & (status == Status::Running)) {
        return settle_action(me, status, leftovers, env, forget);
    }
    store_status(me, status, env, forget);
    status
}

/// Ticks the built-in node at `nodes[0]`, whose descendants follow it.
#[inline(always)]
fn tick_builtin<W>(nodes: &mut [Slot<W>], env: &mut Env<'_, W>, forget: Status) -> Status {
    let Some((me, rest)) = nodes.split_first_mut() else {
        return Status::Failure;
    };
    let Kind::Builtin(behavior) = &mut me.behavior else {
        unreachable!("actions are ticked by tick_at")
    };
    me.ticks += 1;
    debug_assert!(env.board.leftovers.is_none(), "a reason nobody took");
    let status = behavior.tick(&mut NodeCx {
        prev: me.status,
        ports: me.place.ports,
        offsets: me.offsets.of(env.offsets),
        children: rest,
        env,
    });
    // Only the common outcome (a status other than Idle, no failure reason) is settled here;
    // the rest goes through `finish`, out of line. `|`, not `||`: one branch.
    if env.board.leftovers.is_some() | (status == Status::Idle) {
        let reason = env.board.leftovers.take().and_then(|l| l.reason);
        return finish(me, rest, status, reason, env, forget);
    }
    if status != Status::Running {
        reset_children(me, rest, env);
    }
    store_status(me, status, env, forget);
    status
}

/// Leaves a node that returned `status` in it, or Idle if it is the status to forget.
#[inline(always)]
fn store_status<W>(me: &mut Slot<W>, status: Status, env: &mut Env<'_, W>, forget: Status) {
    if status == forget {
        // Only an unobserved tick forgets: no transition to report.
        me.status = Status::Idle;
    } else {
        set_status(me, status, None, env);
    }
}

/// The status a node is left in after a tick that returned `status` (never Idle).
#[inline(always)]
fn settled(status: Status, forget: Status) -> Status {
    if status == forget {
        Status::Idle
    } else {
        status
    }
}

/// A node ticked again after completing without a reset by its parent: a new activation.
#[cold]
#[inline(never)]
fn restart<W>(nodes: &mut [Slot<W>], env: &mut Env<'_, W>) {
    if let Some((me, rest)) = nodes.split_first_mut() {
        reset_children(me, rest, env);
        set_status(me, Status::Idle, None, env);
    }
}

/// Why a node that answered Idle from a tick failed.
fn idle_reason(id: &str) -> String {
    format!("node `{id}` returned idle from a tick")
}

/// The end of a tick that gave a failure reason or returned Idle (which fails the node).
#[cold]
#[inline(never)]
fn finish<W>(
    me: &mut Slot<W>,
    rest: &mut [Slot<W>],
    mut status: Status,
    mut reason: Option<String>,
    env: &mut Env<'_, W>,
    forget: Status,
) -> Status {
    if status == Status::Idle {
        reason = Some(idle_reason(me.id(env.board)));
        status = Status::Failure;
    }
    if status != Status::Running {
        reset_children(me, rest, env);
    }
    set_status(me, status, reason, env);
    me.status = settled(status, forget);
    status
}

/// The end of an action's tick that did not simply succeed, fail or run: it gave a failure
/// reason, a port write failed, it returned Idle, or it is a condition that returned Running.
/// Only `me` and `env` are needed here, so that the tick path keeps nothing else alive across
/// the action's call.
#[cold]
#[inline(never)]
fn settle_action<W>(
    me: &mut Slot<W>,
    mut status: Status,
    leftovers: Option<Box<Leftovers>>,
    env: &mut Env<'_, W>,
    forget: Status,
) -> Status {
    let Kind::Action { action, condition } = &mut me.behavior else {
        unreachable!("only actions are settled here")
    };
    let (given, write_error) = match leftovers {
        None => (None, None),
        Some(leftovers) => (leftovers.reason, leftovers.write_error),
    };
    let mut reason = None;
    if let Some(error) = write_error {
        // The write failed the node: it must stop whatever it set going.
        if status == Status::Running {
            halt_action(&mut **action, &me.place, env);
        }
        reason = Some(error.to_string());
        status = Status::Failure;
    } else if status == Status::Failure {
        reason = given;
    }
    if *condition && status == Status::Running {
        let why = "a condition returned running; conditions must answer at once";
        reason = Some(why.into());
        status = Status::Failure;
    }
    if status == Status::Idle {
        reason = Some(idle_reason(me.id(env.board)));
        status = Status::Failure;
    }
    set_status(me, status, reason, env);
    me.status = settled(status, forget);
    status
}

/// Halts the node at `nodes[0]` (laid out as for [`tick_at`]) if it is Running, children
/// first, or resets it to Idle if it completed. Idle nodes are left alone, which makes
/// halting idempotent. Most halts (a reactive composite resetting its other children) find
/// an Idle node or a completed leaf, so those two are settled inline.
#[inline]
fn halt_at<W>(nodes: &mut [Slot<W>], env: &mut Env<'_, W>) {
    let Some(me) = nodes.first_mut() else {
        return;
    };
    match me.status {
        Status::Idle => {}
        Status::Running => halt_active(nodes, env),
        _ if me.offsets.is_empty() => set_status(me, Status::Idle, None, env),
        _ => halt_active(nodes, env),
    }
}

/// Halts or resets the node at `nodes[0]` and its descendants (all but the common cases of
/// [`halt_at`]).
fn halt_active<W>(nodes: &mut [Slot<W>], env: &mut Env<'_, W>) {
    let Some((me, rest)) = nodes.split_first_mut() else {
        return;
    };
    reset_children(me, rest, env);
    if me.status == Status::Running {
        match &mut me.behavior {
            Kind::Builtin(behavior) => {
                behavior.halt(&mut NodeCx {
                    prev: Status::Running,
                    ports: me.place.ports,
                    offsets: me.offsets.of(env.offsets),
                    children: rest,
                    env,
                });
                // A halted node goes Idle: a reason it gave is not kept.
                env.board.leftovers = None;
            }
            // A halted action goes Idle whatever its call reports.
            Kind::Action { action, .. } => halt_action(&mut **action, &me.place, env),
        }
        me.meta.halts += 1;
    }
    set_status(me, Status::Idle, None, env);
}

fn reset_children<W>(me: &Slot<W>, rest: &mut [Slot<W>], env: &mut Env<'_, W>) {
    let offsets = env.offsets;
    for &offset in me.offsets.of(offsets) {
        halt_at(&mut rest[offset as usize - 1..], env);
    }
}

/// Changes a node's status; observers hear about it only if there are any, and the cold
/// work (building the transition, keeping a failure reason) stays out of the tick path.
#[inline]
fn set_status<W>(me: &mut Slot<W>, status: Status, reason: Option<String>, env: &mut Env<'_, W>) {
    let previous = me.status;
    if previous == status {
        return;
    }
    me.status = status;
    if !env.board.observers.is_empty() || reason.is_some() {
        report_transition(me, previous, reason, env);
    }
}

#[cold]
#[inline(never)]
fn report_transition<W>(
    me: &Slot<W>,
    previous: Status,
    reason: Option<String>,
    env: &mut Env<'_, W>,
) {
    let board = &mut *env.board;
    let node = &board.ids[me.place.index as usize];
    let transition = Transition {
        time: board.time,
        index: me.place.index as usize,
        node,
        kind: &me.meta.kind,
        previous,
        status: me.status,
        reason: reason.as_deref(),
    };
    for observer in board.observers.iter_mut() {
        observer.on_transition(&transition);
    }
    if let (Status::Failure, Some(reason)) = (me.status, reason) {
        board.failure = Some(Failure {
            node: node.to_string(),
            reason,
        });
    }
}

fn write_entry(
    blackboard: &mut Blackboard,
    observers: &mut [Box<dyn Observer>],
    time: f64,
    slot: EntrySlot,
    value: Value,
) -> Result<(), TypeMismatch> {
    blackboard.write(slot, value)?;
    if !observers.is_empty() {
        let (scope, key) = blackboard.describe(slot);
        if let Some(value) = blackboard.value(slot) {
            let write = BlackboardWrite {
                time,
                scope,
                key,
                value,
            };
            for observer in observers.iter_mut() {
                observer.on_blackboard_write(&write);
            }
        }
    }
    Ok(())
}

fn find_port<'p>(ports: &'p [PortBinding], port: &str) -> Result<&'p PortBinding, PortError> {
    ports
        .iter()
        .find(|p| p.decl.name == port)
        .ok_or_else(|| PortError::Undeclared {
            port: port.to_string(),
        })
}

fn read_port(
    ports: &[PortBinding],
    blackboard: &Blackboard,
    port: &str,
) -> Result<Option<Value>, PortError> {
    let bound = find_port(ports, port)?;
    let value = match &bound.binding {
        Binding::Unset => return Ok(None),
        Binding::Literal(v) => v.clone(),
        Binding::Entry { slot, fields } => {
            let missing = || PortError::Missing {
                port: port.to_string(),
                key: blackboard.describe(*slot).1.to_string(),
            };
            let whole = blackboard.value(*slot).ok_or_else(missing)?;
            let mut value = whole.clone();
            for field in fields.iter() {
                value = value.field(field).ok_or_else(|| PortError::Missing {
                    port: port.to_string(),
                    key: format!("{}.{}", blackboard.describe(*slot).1, fields.join(".")),
                })?;
            }
            value
        }
    };
    if value.value_type() == bound.decl.ty {
        return Ok(Some(value));
    }
    match value.coerce(bound.decl.ty) {
        Some(v) => Ok(Some(v)),
        None => Err(PortError::WrongType {
            port: port.to_string(),
            expected: bound.decl.ty,
            found: value.to_string(),
        }),
    }
}

fn write_port(
    ports: &[PortBinding],
    blackboard: &mut Blackboard,
    observers: &mut [Box<dyn Observer>],
    time: f64,
    port: &str,
    value: Value,
) -> Result<(), PortError> {
    let bound = find_port(ports, port)?;
    if bound.decl.direction == PortDirection::In {
        return Err(PortError::NotWritable {
            port: port.to_string(),
        });
    }
    match &bound.binding {
        Binding::Unset => Ok(()),
        Binding::Literal(_) => Err(PortError::NotWritable {
            port: port.to_string(),
        }),
        Binding::Entry { slot, .. } => {
            let value = match value.coerce(bound.decl.ty) {
                Some(v) => v,
                None => {
                    return Err(PortError::WrongType {
                        port: port.to_string(),
                        expected: bound.decl.ty,
                        found: value.to_string(),
                    })
                }
            };
            write_entry(blackboard, observers, time, *slot, value).map_err(|e| {
                PortError::WrongType {
                    port: port.to_string(),
                    expected: e.expected,
                    found: e.found,
                }
            })
        }
    }
}

/// What a leaf's [`TickContext`] reaches in the tree during one call: the board, and where the
/// node's name and bindings are in it (resolved only when used, which most ticks do not).
pub(crate) struct NodePorts<'a> {
    board: &'a mut Board,
    place: &'a Place,
}

impl NodePorts<'_> {
    pub(crate) fn time(&self) -> f64 {
        self.board.time
    }

    pub(crate) fn node_name(&self) -> &str {
        &self.board.ids[self.place.index as usize]
    }

    pub(crate) fn read(&self, port: &str) -> Result<Option<Value>, PortError> {
        let board = &*self.board;
        read_port(self.place.ports.of(&board.ports), &board.blackboard, port)
    }

    pub(crate) fn write(&mut self, port: &str, value: Value) -> Result<(), PortError> {
        let board = &mut *self.board;
        write_port(
            self.place.ports.of(&board.ports),
            &mut board.blackboard,
            &mut board.observers,
            board.time,
            port,
            value,
        )
    }
}

/// What a built-in node sees while it is ticked or halted: its children, its ports, the
/// blackboard and the clock.
pub(crate) struct NodeCx<'a, 'e, W> {
    /// The node's status before this tick: Idle on the first tick of an activation.
    pub(crate) prev: Status,
    ports: Run,
    offsets: &'a [u32],
    children: &'a mut [Slot<W>],
    env: &'a mut Env<'e, W>,
}

impl<W> NodeCx<'_, '_, W> {
    pub(crate) fn child_count(&self) -> usize {
        self.offsets.len()
    }

    /// Where child `index` starts in `children`; its descendants follow it.
    fn child_start(&self, index: usize) -> usize {
        self.offsets[index] as usize - 1
    }

    #[inline(always)]
    pub(crate) fn tick_child(&mut self, index: usize) -> Status {
        let start = self.child_start(index);
        tick_at(self.children, start, self.env, FORGET_NOTHING)
    }

    #[inline(always)]
    pub(crate) fn halt_child(&mut self, index: usize) {
        let start = self.child_start(index);
        halt_at(&mut self.children[start..], self.env);
    }

    /// Halts (or resets) every child but `keep`. Always inlined: a reactive composite does this
    /// on every tick, and LLVM does not always take the hint.
    #[inline(always)]
    pub(crate) fn halt_children_except(&mut self, keep: usize) {
        for (index, &offset) in self.offsets.iter().enumerate() {
            if index != keep {
                halt_at(&mut self.children[offset as usize - 1..], self.env);
            }
        }
    }

    /// Halts (or resets) the children after `index`.
    #[inline(always)]
    pub(crate) fn halt_children_after(&mut self, index: usize) {
        for &offset in &self.offsets[index + 1..] {
            halt_at(&mut self.children[offset as usize - 1..], self.env);
        }
    }

    /// Whether no observer hears transitions: then only where the children's statuses end
    /// up is seen, not the order in which they changed within the tick.
    pub(crate) fn unobserved(&self) -> bool {
        self.env.board.observers.is_empty()
    }

    /// Ticks child `index` and, if it returned `forget`, puts it back to Idle at once, as
    /// resetting it would: a completed node's descendants are already Idle and a completed
    /// node is not halted, so only its own status changes. Reports no transition, so `forget`
    /// is only for an [`NodeCx::unobserved`] tick.
    #[inline(always)]
    pub(crate) fn tick_child_forgetting(&mut self, index: usize, forget: Status) -> Status {
        let start = self.child_start(index);
        tick_at(self.children, start, self.env, forget)
    }

    pub(crate) fn child_status(&self, index: usize) -> Status {
        self.children[self.child_start(index)].status
    }

    /// Simulation time in seconds.
    pub(crate) fn time(&self) -> f64 {
        self.env.board.time
    }

    /// Reads a port of this node as `T`; `None` when unset.
    pub(crate) fn input<T: FromValue>(&self, port: &str) -> Result<Option<T>, PortError> {
        let board = &*self.env.board;
        match read_port(self.ports.of(&board.ports), &board.blackboard, port)? {
            None => Ok(None),
            Some(v) => T::from_value(&v)
                .map(Some)
                .ok_or_else(|| PortError::WrongType {
                    port: port.to_string(),
                    expected: T::TYPE,
                    found: v.to_string(),
                }),
        }
    }

    /// Records why this node fails and returns Failure, which the tick must return at once:
    /// the reason waits in the board, where the core takes it when the tick is over (and
    /// where a child's tick would take it as its own). Kept there rather than in the
    /// context, so that a context owns nothing and is not dropped after every tick.
    pub(crate) fn fail(&mut self, reason: impl Into<String>) -> Status {
        self.env
            .board
            .leftovers
            .get_or_insert_with(Box::default)
            .reason = Some(reason.into());
        Status::Failure
    }

    pub(crate) fn entry(&self, slot: EntrySlot) -> Option<&Value> {
        self.env.board.blackboard.value(slot)
    }

    pub(crate) fn entry_name(&self, slot: EntrySlot) -> &str {
        self.env.board.blackboard.describe(slot).1
    }

    pub(crate) fn write_entry(
        &mut self,
        slot: EntrySlot,
        value: Value,
    ) -> Result<(), TypeMismatch> {
        let board = &mut *self.env.board;
        write_entry(
            &mut board.blackboard,
            &mut board.observers,
            board.time,
            slot,
            value,
        )
    }
}

/// Runs one lifecycle call of a user action with a `TickContext` over its ports, giving its
/// status (`Idle` for `on_halted`) and what else it left, if anything. Always inlined: it is
/// most of a leaf's tick, and a call of its own would cost as much as the rest of it.
#[inline(always)]
fn call_action<W>(
    action: &mut dyn Action<W>,
    call: ActionCall,
    place: &Place,
    env: &mut Env<'_, W>,
) -> (Status, Option<Box<Leftovers>>) {
    let node = NodePorts {
        board: &mut *env.board,
        place,
    };
    // Never dropped: once its leftovers are taken, a tree node's context owns nothing, and
    // dropping it would test its variant after every call. An action that replaced its
    // context with one of `TickContext::new` would leak that one's box.
    let mut ctx = ManuallyDrop::new(TickContext::for_node(&mut *env.world, node));
    let status = match call {
        ActionCall::Start => action.on_start(&mut ctx),
        ActionCall::Running => action.on_running(&mut ctx),
        ActionCall::Halted => {
            action.on_halted(&mut ctx);
            Status::Idle
        }
    };
    (status, ctx.take_leftovers())
}

/// Halts an action: it goes Idle whatever its call reports or leaves.
fn halt_action<W>(action: &mut dyn Action<W>, place: &Place, env: &mut Env<'_, W>) {
    let _ = call_action(action, ActionCall::Halted, place, env);
}

/// Which lifecycle method of an action to call.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum ActionCall {
    Start,
    Running,
    Halted,
}

/// Resolves names to blackboard slots while built-in nodes are built.
pub(crate) struct BuildCx<'a> {
    blackboard: &'a mut Blackboard,
    scope: usize,
}

impl BuildCx<'_> {
    /// The slot of `key` in the node's scope.
    pub(crate) fn slot(&mut self, key: &str) -> EntrySlot {
        self.blackboard.slot(self.scope, key)
    }

    /// The slot of `key` for a node that writes it; refused for a subtree's input port.
    pub(crate) fn slot_for_write(&mut self, key: &str) -> Result<EntrySlot, String> {
        if self.blackboard.is_input(self.scope, key) {
            return Err(input_port_message(key));
        }
        Ok(self.slot(key))
    }
}

fn input_port_message(key: &str) -> String {
    format!("`{key}` is an input port of this subtree: it can be read here, not written")
}

struct Builder<'a, 'o, W> {
    registry: &'a Registry<W>,
    def: &'a TreeDef,
    nodes: Vec<Slot<W>>,
    ids: Vec<Box<str>>,
    ports: Vec<PortBinding>,
    offsets: Vec<u32>,
    blackboard: Blackboard,
    errors: Vec<BuildError>,
    overrides: &'a mut Override<'o, W>,
    /// Subtrees being instantiated, to refuse recursion.
    stack: Vec<String>,
}

impl<'a, W: 'static> Builder<'a, '_, W> {
    fn error(&mut self, span: &Span, message: impl Into<String>) {
        self.errors.push(BuildError {
            span: span.clone(),
            message: message.into(),
        });
    }

    /// Builds `def` and its descendants; `prefix` is the id of the subtree node when inside
    /// a subtree instance (unnamed nodes there are addressed as `prefix/path`).
    fn node(&mut self, def: &NodeDef, scope: usize, depth: u32, prefix: Option<&str>) {
        let id = match (&def.name, prefix) {
            (Some(name), _) => name.clone(),
            (None, Some(prefix)) => format!("{prefix}/{}", def.path),
            (None, None) => def.path.clone(),
        };
        let Some((spec, maker)) = self.registry.entry(&def.kind) else {
            let mut known: Vec<_> = self
                .registry
                .kinds()
                .map(|k| (strsim::levenshtein(k, &def.kind), k))
                .collect();
            known.sort_unstable();
            let hint: Vec<_> = known.iter().take(3).map(|(_, k)| *k).collect();
            self.error(
                &def.span,
                format!(
                    "unknown node kind `{}` (closest known: {})",
                    def.kind,
                    hint.join(", ")
                ),
            );
            return;
        };
        let spec = spec.clone();
        let maker = maker.clone();
        let is_subtree = matches!(maker, Maker::Subtree);
        let bound = self.bind_ports(def, &spec, scope, is_subtree);
        let ports = Run::at_end(&self.ports, bound.len());
        self.ports.extend(bound);

        let mocked = (self.overrides)(&id, def);
        let index = self.nodes.len();
        let mut child_scope = scope;
        let mut child_defs: Vec<&NodeDef> = def.children.iter().collect();
        let mut subtree_name = None;
        let (behavior, mocked): (Kind<W>, bool) = match mocked {
            Some(action) => {
                child_defs.clear();
                (Kind::action(action, Category::Action), true)
            }
            None => match maker {
                Maker::Builtin(build) => {
                    let mut cx = BuildCx {
                        blackboard: &mut self.blackboard,
                        scope,
                    };
                    match build(def, &mut cx) {
                        Ok(b) => (Kind::Builtin(b), false),
                        Err(message) => {
                            self.error(&def.span, format!("`{}`: {message}", def.kind));
                            (Kind::Builtin(nodes::invalid()), false)
                        }
                    }
                }
                Maker::Action(build) => {
                    if !def.children.is_empty() {
                        self.error(
                            &def.span,
                            format!("`{}` is a leaf and takes no children", def.kind),
                        );
                    }
                    match build(def) {
                        Ok(action) => (Kind::action(action, spec.category), false),
                        Err(message) => {
                            self.error(&def.span, format!("`{}`: {message}", def.kind));
                            (Kind::Builtin(nodes::invalid()), false)
                        }
                    }
                }
                Maker::Subtree => match self.subtree_scope(def, &id, scope) {
                    Some((name, new_scope, root)) => {
                        child_scope = new_scope;
                        child_defs = vec![root];
                        subtree_name = Some(name);
                        (Kind::Builtin(nodes::subtree::boxed()), false)
                    }
                    None => (Kind::Builtin(nodes::invalid()), false),
                },
            },
        };
        self.nodes.push(Slot {
            status: Status::Idle,
            offsets: Run::default(),
            behavior,
            ticks: 0,
            place: Place {
                index: index as u32,
                ports,
            },
            meta: Box::new(NodeMeta {
                kind: def.kind.clone(),
                name: def.name.clone(),
                path: def.path.clone(),
                span: def.span.clone(),
                depth,
                mocked,
                len: 1,
                halts: 0,
            }),
        });
        self.ids.push(id.as_str().into());
        if let Some(name) = &subtree_name {
            self.stack.push(name.clone());
        }
        let child_prefix = if subtree_name.is_some() {
            Some(id.as_str())
        } else {
            prefix
        };
        let mut offsets = Vec::with_capacity(child_defs.len());
        for child in child_defs {
            offsets.push((self.nodes.len() - index) as u32);
            self.node(child, child_scope, depth + 1, child_prefix);
        }
        if subtree_name.is_some() {
            self.stack.pop();
        }
        let len = (self.nodes.len() - index) as u32;
        let slot = &mut self.nodes[index];
        slot.offsets = Run::at_end(&self.offsets, offsets.len());
        slot.meta.len = len;
        self.offsets.extend(offsets);
    }

    /// Opens the scope of a `subtree` node and remaps its ports; returns the subtree's name,
    /// the new scope and its root definition.
    fn subtree_scope(
        &mut self,
        def: &NodeDef,
        id: &str,
        scope: usize,
    ) -> Option<(String, usize, &'a NodeDef)> {
        let tree_def: &'a TreeDef = self.def;
        let name = match def.params.get("tree").map(|p| &p.value) {
            Some(ParamValue::Literal(Value::String(name))) => name.clone(),
            _ => {
                self.error(&def.span, "`subtree` needs `tree: <name of a subtree>`");
                return None;
            }
        };
        let Some(sub) = tree_def.subtrees.get(&name) else {
            let known: Vec<_> = tree_def.subtrees.keys().map(String::as_str).collect();
            self.error(
                &def.span,
                format!(
                    "unknown subtree `{name}` (declared: {})",
                    if known.is_empty() {
                        "none".to_string()
                    } else {
                        known.join(", ")
                    }
                ),
            );
            return None;
        };
        if self.stack.contains(&name) {
            self.error(
                &def.span,
                format!(
                    "subtree `{name}` includes itself ({} -> {name})",
                    self.stack.join(" -> ")
                ),
            );
            return None;
        }
        let inner = self.blackboard.add_scope(id);
        for (port, param) in &def.params {
            if port == "tree" {
                continue;
            }
            if !sub.ports.contains_key(port) {
                let known: Vec<_> = sub.ports.keys().map(String::as_str).collect();
                self.error(
                    &param.span,
                    format!(
                        "subtree `{name}` has no port `{port}` (its ports: {})",
                        if known.is_empty() {
                            "none".to_string()
                        } else {
                            known.join(", ")
                        }
                    ),
                );
                continue;
            }
            let input = sub.ports.get(port) == Some(&PortDirection::In);
            match &param.value {
                ParamValue::Ref { key, fields } if fields.is_empty() => {
                    let outer = self.blackboard.slot(scope, key);
                    self.blackboard.alias(inner, port, outer, input);
                }
                ParamValue::Ref { .. } => self.error(
                    &param.span,
                    format!("port `{port}` of subtree `{name}` must be remapped to a whole entry (`$key`), not a field"),
                ),
                ParamValue::Literal(v) => {
                    let slot = self.blackboard.slot(inner, port);
                    if let Err(e) = self.blackboard.write(slot, v.clone()) {
                        self.error(&param.span, e.to_string());
                    }
                }
            }
        }
        Some((name, inner, &sub.root))
    }

    fn bind_ports(
        &mut self,
        def: &NodeDef,
        spec: &NodeSpec,
        scope: usize,
        is_subtree: bool,
    ) -> Vec<PortBinding> {
        if !is_subtree {
            for (name, param) in &def.params {
                if spec.find_port(name).is_none() {
                    let mut known: Vec<_> = spec.ports.iter().map(|p| p.name).collect();
                    known.sort_unstable();
                    self.error(
                        &param.span,
                        format!(
                            "`{}` has no port `{name}` (its ports: {})",
                            def.kind,
                            if known.is_empty() {
                                "none".to_string()
                            } else {
                                known.join(", ")
                            }
                        ),
                    );
                }
            }
        }
        let mut bound = Vec::with_capacity(spec.ports.len());
        for decl in &spec.ports {
            let binding = match def.params.get(decl.name) {
                None => match (&decl.default, decl.required) {
                    (Some(v), _) => Binding::Literal(v.clone()),
                    (None, false) => Binding::Unset,
                    (None, true) => {
                        self.error(
                            &def.span,
                            format!(
                                "`{}` is missing its required port `{}`",
                                def.kind, decl.name
                            ),
                        );
                        Binding::Unset
                    }
                },
                Some(param) => match &param.value {
                    ParamValue::Literal(v) => {
                        if decl.direction != PortDirection::In {
                            self.error(
                                &param.span,
                                format!(
                                    "port `{}` of `{}` is an output and must be a `$key` reference",
                                    decl.name, def.kind
                                ),
                            );
                        }
                        match v.coerce(decl.ty) {
                            Some(v) => Binding::Literal(v),
                            None => {
                                self.error(
                                    &param.span,
                                    format!(
                                        "port `{}` of `{}` expects {}, found {v}",
                                        decl.name, def.kind, decl.ty
                                    ),
                                );
                                Binding::Unset
                            }
                        }
                    }
                    ParamValue::Ref { key, fields } => {
                        let slot = self.blackboard.slot(scope, key);
                        if decl.direction != PortDirection::In
                            && self.blackboard.is_input(scope, key)
                        {
                            self.error(
                                &param.span,
                                format!(
                                    "port `{}` of `{}`: {}",
                                    decl.name,
                                    def.kind,
                                    input_port_message(key)
                                ),
                            );
                        }
                        if decl.direction != PortDirection::In {
                            if !fields.is_empty() {
                                self.error(
                                    &param.span,
                                    format!(
                                        "output port `{}` of `{}` must name a whole entry, not a field",
                                        decl.name, def.kind
                                    ),
                                );
                            }
                            if let Some(ty) = self.blackboard.pin_type(slot, decl.ty) {
                                if !types_compatible(decl.ty, ty) {
                                    self.error(
                                        &param.span,
                                        format!(
                                            "port `{}` of `{}` writes {}, but entry `{key}` holds {ty}",
                                            decl.name, def.kind, decl.ty
                                        ),
                                    );
                                }
                            }
                        } else if let (Some(ty), true) =
                            (self.blackboard.slot_type(slot), fields.is_empty())
                        {
                            if !types_compatible(ty, decl.ty) {
                                self.error(
                                    &param.span,
                                    format!(
                                        "port `{}` of `{}` expects {}, but entry `{key}` holds {ty}",
                                        decl.name, def.kind, decl.ty
                                    ),
                                );
                            }
                        }
                        Binding::Entry {
                            slot,
                            fields: fields.clone().into_boxed_slice(),
                        }
                    }
                },
            };
            bound.push(PortBinding {
                decl: decl.clone(),
                binding,
            });
        }
        bound
    }
}
