//! A built-in node's context: the arena slot a node lives in, the [`Behavior`] the core drives
//! built-ins through, and what a built-in sees while it is ticked ([`NodeCx`]). The three
//! refer to each other, so they live in one module; the walk that ticks and halts children
//! is in `tick`, and what a built-in sees while it is built is `blackboard::BuildCx`.

use crate::bindings::{Place, PortTable, Run};
use crate::blackboard::{EntryId, TypeMismatch};
use crate::def::Span;
use crate::expr::conditions::Conditions;
use crate::node::{Action, Category};
use crate::ports::{typed, PortError};
use crate::status::Status;
use crate::value::{FromValue, Value};

/// The `forget` of a tick that forgets nothing: no tick leaves its node Idle (a node that
/// answers Idle fails), so Idle never matches a status to forget. Here, not in `tick`, so
/// that the composites that pass it need not import the walk that calls them.
pub(crate) const FORGET_NOTHING: Status = Status::Idle;

/// How the core ticks and halts a built-in node. The core does the bookkeeping common to all
/// kinds: status transitions, resetting children when the node completes, halting running
/// children before the node itself, calling `halt` only when the node was Running.
pub(crate) trait Behavior<W>: Send {
    fn tick(&mut self, cx: &mut NodeCx<'_, '_, W>) -> Status;

    /// The node was Running and is halted; its children are already halted.
    fn halt(&mut self, cx: &mut NodeCx<'_, '_, W>) {
        let _ = cx;
    }
}

/// One node of the arena: what a tick touches, in one cache line (the arena of a large tree
/// outgrows the L1 cache at two lines a node). What a tick only reads lives in tables of the
/// tree (ids and ports in its [`PortTable`], child offsets beside it), reached through the counts
/// and positions kept here.
#[repr(align(64))]
pub(crate) struct NodeSlot<W> {
    pub(crate) status: Status,
    pub(crate) place: Place,
    /// The node's children, as offsets from this slot, in [`Env::offsets`].
    pub(crate) offsets: Run,
    pub(crate) behavior: Kind<W>,
    pub(crate) ticks: u64,
    pub(crate) meta: Box<NodeMeta>,
}

const _: () = assert!(
    std::mem::size_of::<NodeSlot<()>>() == 64,
    "a slot is one cache line"
);

impl<W> NodeSlot<W> {
    pub(crate) fn id<'b>(&self, table: &'b PortTable) -> &'b str {
        &table.ids[self.place.index as usize]
    }
}

/// How a node behaves: a built-in driven through [`Behavior`], or a user action called
/// directly (one indirection and one dynamic call per tick, as a hand-written loop would).
pub(crate) enum Kind<W> {
    Builtin(Box<dyn Behavior<W>>),
    Action {
        action: Box<dyn Action<W>>,
        /// Conditions must answer at once; Running from one is a failure.
        condition: bool,
    },
    /// A node with pre- or post-conditions: they are asked around the node's own behaviour,
    /// which the core swaps into the slot for the tick (`tick::tick_guarded`).
    Guarded(Box<Guarded<W>>),
}

pub(crate) struct Guarded<W> {
    pub(crate) conditions: Conditions,
    pub(crate) inner: Kind<W>,
}

impl<W> Kind<W> {
    pub(crate) fn action(action: Box<dyn Action<W>>, category: Category) -> Self {
        Kind::Action {
            action,
            condition: category == Category::Condition,
        }
    }
}

/// What a node is, for lookups, observers and messages; not read by ticking.
pub(crate) struct NodeMeta {
    pub(crate) kind: String,
    pub(crate) name: Option<String>,
    pub(crate) path: String,
    pub(crate) span: Span,
    pub(crate) depth: u32,
    pub(crate) mocked: bool,
    /// Number of slots of this node's subtree, itself included.
    pub(crate) len: u32,
    /// Times the node was halted while Running.
    pub(crate) halts: u64,
    /// The node is a condition: its failure is an answer (false), not a fault.
    pub(crate) condition: bool,
}

/// Everything a tick needs besides the arena.
pub(crate) struct Env<'e, W> {
    pub(crate) world: &'e mut W,
    pub(crate) table: &'e mut PortTable,
    /// Every composite's child offsets, in pre-order: read by the core while it ticks and
    /// halts, so kept out of the port table that leaves borrow mutably.
    pub(crate) offsets: &'e [u32],
}

/// What a built-in node sees while it is ticked or halted: its children, its ports, the
/// blackboard and the clock. Ticking and halting children is done by the core (`tick`).
pub(crate) struct NodeCx<'a, 'e, W> {
    /// The node's status before this tick: Idle on the first tick of an activation.
    pub(crate) prev: Status,
    pub(crate) ports: Run,
    pub(crate) offsets: &'a [u32],
    pub(crate) children: &'a mut [NodeSlot<W>],
    pub(crate) env: &'a mut Env<'e, W>,
    /// The reason given to [`NodeCx::fail`], taken by the core when the call is over.
    pub(crate) reason: Option<String>,
}

impl<W> NodeCx<'_, '_, W> {
    pub(crate) fn child_count(&self) -> usize {
        self.offsets.len()
    }

    /// Where child `index` starts in `children`; its descendants follow it.
    pub(crate) fn child_start(&self, index: usize) -> usize {
        self.offsets[index] as usize - 1
    }

    pub(crate) fn child_status(&self, index: usize) -> Status {
        self.children[self.child_start(index)].status
    }

    /// Whether no observer hears transitions: then only where the children's statuses end
    /// up is seen, not the order in which they changed within the tick.
    pub(crate) fn unobserved(&self) -> bool {
        self.env.table.observers.is_empty()
    }

    /// Simulation time in seconds.
    pub(crate) fn time(&self) -> f64 {
        self.env.table.time
    }

    /// Reads a port of this node as `T`; `None` when unset.
    pub(crate) fn input<T: FromValue>(&self, port: &str) -> Result<Option<T>, PortError> {
        typed(port, self.env.table.read_port(self.ports, port)?)
    }

    /// Writes an output port of this node.
    pub(crate) fn output(&mut self, port: &str, value: Value) -> Result<(), PortError> {
        self.env.table.write_port(self.ports, port, value)
    }

    /// Records why this node fails and returns Failure, so that the reason reaches the trace
    /// and the report: `return cx.fail("timed out")`.
    pub(crate) fn fail(&mut self, reason: impl Into<String>) -> Status {
        self.reason = Some(reason.into());
        Status::Failure
    }

    /// How many failures with a reason the tree has recorded: see [`NodeCx::failure_since`].
    pub(crate) fn failures_recorded(&self) -> u64 {
        self.env.table.failures
    }

    /// The reason of the latest failure if one was recorded after [`NodeCx::failures_recorded`]
    /// returned `count`: what a child that just failed (or one of its descendants) gave.
    pub(crate) fn failure_since(&self, count: u64) -> Option<&str> {
        (self.env.table.failures != count)
            .then(|| self.env.table.failure.as_ref().map(|f| f.reason.as_str()))
            .flatten()
    }

    pub(crate) fn write_entry(&mut self, id: EntryId, value: Value) -> Result<(), TypeMismatch> {
        self.env.table.write_entry(id, value)
    }
}
