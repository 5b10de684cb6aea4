//! Observers: what sees a tree run. Every status transition and every blackboard write is
//! reported here; the trace writer, the test harness and the halting checker are observers.

use crate::status::Status;
use crate::value::Value;

/// A node changed status. `previous == Running && status == Idle` is a halt;
/// `previous` completed and `status == Idle` is a reset by the parent.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Transition<'a> {
    /// Simulation time in seconds of the tick during which the change happened.
    pub time: f64,
    /// The node's position in the tree's pre-order (see `Tree::nodes`).
    pub index: usize,
    /// The node's id: its name, or its path when unnamed.
    pub node: &'a str,
    /// The node's YAML kind.
    pub kind: &'a str,
    /// The status before the change.
    pub previous: Status,
    /// The status after it.
    pub status: Status,
    /// Why the node failed, when a leaf gave a reason (`TickContext::fail`) or the engine
    /// failed it (a port or blackboard type error, an expression that did not evaluate).
    pub reason: Option<&'a str>,
}

impl Transition<'_> {
    /// Whether this transition is a running node being halted.
    pub fn is_halt(&self) -> bool {
        self.previous == Status::Running && self.status == Status::Idle
    }
}

/// A node (or the test harness) wrote a blackboard entry.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BlackboardWrite<'a> {
    /// Simulation time in seconds.
    pub time: f64,
    /// The scope that owns the entry: `""` for the tree's root scope, else the id of the
    /// subtree node that opened the scope. A write through a remapped subtree port is
    /// reported on the entry it aliases.
    pub scope: &'a str,
    /// The entry's key in that scope.
    pub key: &'a str,
    /// The value as stored (after widening to the entry's type).
    pub value: &'a Value,
}

/// Something that watches a tree run. Both methods default to doing nothing.
pub trait Observer: Send {
    /// Called whenever a node's status changes.
    fn on_transition(&mut self, transition: &Transition<'_>) {
        let _ = transition;
    }

    /// Called after every blackboard write.
    fn on_blackboard_write(&mut self, write: &BlackboardWrite<'_>) {
        let _ = write;
    }
}
