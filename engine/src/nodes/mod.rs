//! The built-in node kinds (one a file, as in BehaviorTree.CPP) driven by the tree core through
//! `node_cx::Behavior`. Each file holds the node's `NodeSpec` (the data `sous schema` and the
//! loader read) beside its behaviour.
//!
//! Semantics are BehaviorTree.CPP v4's. Where they differ, on purpose (each file says why):
//! - `retry` with `attempts: -1` and `repeat` with `count: -1` make one attempt per tick
//!   instead of looping inside the tick (a synchronous child would hang BT.CPP);
//! - `timeout`, `delay` and `wait` run on the simulation clock, not on timer threads;
//! - `if_then_else` treats a skipped condition as false (BT.CPP throws);
//! - `switch` takes its cases as one `cases` list instead of `case_1` … `case_N` ports;
//! - `repeat_until_success` is sous's own: `retry` with one attempt per tick.
//!
//! Beyond BT.CPP, the core (not each node) guarantees that a completed node's descendants are
//! back to Idle and that halting reaches every running descendant once, children first.

pub(crate) mod control;
pub(crate) mod decorator;
pub(crate) mod leaf;
pub(crate) mod subtree;

use crate::blackboard::BuildCx;
use crate::def::NodeDef;
use crate::node::NodeSpec;
use crate::node_cx::{Behavior, NodeCx};
use crate::status::Status;

pub(crate) type BuiltinBuilder<W> =
    fn(&NodeDef, &mut BuildCx<'_>) -> Result<Box<dyn Behavior<W>>, String>;

/// Every built-in node but `subtree` (which the tree builder instantiates itself).
pub(crate) fn builtins<W: 'static>() -> Vec<(NodeSpec, BuiltinBuilder<W>)> {
    use control::*;
    use decorator::*;
    use leaf::*;
    vec![
        (sequence::spec(), sequence::build::<W>),
        (
            sequence_with_memory::spec(),
            sequence_with_memory::build::<W>,
        ),
        (reactive_sequence::spec(), reactive_sequence::build::<W>),
        (fallback::spec(), fallback::build::<W>),
        (reactive_fallback::spec(), reactive_fallback::build::<W>),
        (parallel::spec(), parallel::build::<W>),
        (parallel_all::spec(), parallel_all::build::<W>),
        (try_catch::spec(), try_catch::build::<W>),
        (if_then_else::spec(), if_then_else::build::<W>),
        (while_do_else::spec(), while_do_else::build::<W>),
        (switch::spec(), switch::build::<W>),
        (inverter::spec(), inverter::build::<W>),
        (retry::spec(), retry::build::<W>),
        (repeat::spec(), repeat::build::<W>),
        (
            repeat_until_success::spec(),
            repeat_until_success::build::<W>,
        ),
        (
            keep_running_until_failure::spec(),
            keep_running_until_failure::build::<W>,
        ),
        (timeout::spec(), timeout::build::<W>),
        (delay::spec(), delay::build::<W>),
        (run_once::spec(), run_once::build::<W>),
        (force_success::spec(), force_success::build::<W>),
        (force_failure::spec(), force_failure::build::<W>),
        (precondition::spec(), precondition::build::<W>),
        (r#loop::spec(), r#loop::build::<W>),
        (always_success::spec(), always_success::build::<W>),
        (always_failure::spec(), always_failure::build::<W>),
        (wait::spec(), wait::build::<W>),
        (set_blackboard::spec(), set_blackboard::build::<W>),
        (check::spec(), check::build::<W>),
        (script::spec(), script::build::<W>),
        (script_condition::spec(), script_condition::build::<W>),
        (unset_blackboard::spec(), unset_blackboard::build::<W>),
    ]
}

/// Checks the number of children of a control node against `min..=max`.
pub(crate) fn expect_children(def: &NodeDef, min: usize, max: usize) -> Result<(), String> {
    let n = def.children.len();
    if n < min || n > max {
        let wanted = match (min, max) {
            (a, b) if a == b => format!("exactly {a}"),
            (a, usize::MAX) => format!("at least {a}"),
            (a, b) => format!("{a} to {b}"),
        };
        return Err(format!(
            "takes {wanted} child{}, found {n}",
            if max == 1 { "" } else { "ren" }
        ));
    }
    Ok(())
}

/// Time comparisons against `seconds` parameters allow this much slack (s), so a world that
/// accumulates its clock in floats still fires on the tick that reaches the deadline.
pub(crate) const TIME_EPSILON: f64 = 1e-9;

/// Stands in for a node whose construction failed; the build returns errors, so it never runs.
struct Invalid;

impl<W> Behavior<W> for Invalid {
    fn tick(&mut self, cx: &mut NodeCx<'_, '_, W>) -> Status {
        cx.fail("node failed to build")
    }
}

pub(crate) fn invalid<W>() -> Box<dyn Behavior<W>> {
    Box::new(Invalid)
}
