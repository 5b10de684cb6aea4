//! The tick and halt walk over a tree's arena (nodes in pre-order: a node's descendants follow
//! it), and the bookkeeping the core does for every node kind: a completed node's descendants
//! go back to Idle, a halted node's running descendants are halted first, and an action hears
//! `on_halted` only when it was Running.

use crate::bindings::{NodePorts, Place};
use crate::context::{Leftovers, TickContext};
use crate::node::Action;
use crate::node_cx::{Env, Guarded, Kind, NodeCx, NodeSlot, FORGET_NOTHING};
use crate::nodes;
use crate::observer::Transition;
use crate::status::Status;

/// Ticks the node at `nodes[start]`, whose descendants follow it (the slice may go on past
/// them: children are reached through the node's offsets). A node that returns `forget` is
/// left Idle (see [`NodeCx::tick_child_forgetting`]). Inlined into the composites' loops, so
/// that a leaf's tick costs no call of its own besides the action's.
#[inline(always)]
pub(crate) fn tick_at<W>(
    nodes: &mut [NodeSlot<W>],
    start: usize,
    env: &mut Env<'_, W>,
    forget: Status,
) -> Status {
    let Some(me) = nodes.get(start) else {
        return Status::Failure;
    };
    if me.status != Status::Idle && me.status != Status::Running {
        restart(&mut nodes[start..], env);
    }
    // Only a composite needs its descendants split off; a leaf's tick indexes its own slot.
    // A node with conditions goes the built-ins' way (one comparison covers both), so that
    // the action path, the hottest, keeps the registers it had.
    if let Kind::Builtin(_) | Kind::Guarded(_) = nodes[start].behavior {
        return tick_builtin(&mut nodes[start..], env, forget);
    }
    let me = &mut nodes[start];
    let Kind::Action { action, condition } = &mut me.behavior else {
        unreachable!("built-ins and guarded nodes are ticked above")
    };
    me.ticks += 1;
    // An action is a leaf (the builder gives it no children): nothing to reset.
    let call = if me.status == Status::Idle {
        ActionCall::Start
    } else {
        ActionCall::Running
    };
    let (status, leftovers) = call_action(&mut **action, call, &me.place, env);
    let condition = *condition;
    if leftovers.is_none() && status != Status::Idle && !(condition && status == Status::Running) {
        store_status(me, status, env, forget);
        return status;
    }
    settle_action(me, status, leftovers, env, forget)
}

/// Ticks the built-in node at `nodes[0]`, whose descendants follow it.
#[inline(always)]
fn tick_builtin<W>(nodes: &mut [NodeSlot<W>], env: &mut Env<'_, W>, forget: Status) -> Status {
    let Some((me, rest)) = nodes.split_first_mut() else {
        return Status::Failure;
    };
    let Kind::Builtin(behavior) = &mut me.behavior else {
        return tick_guarded(nodes, 0, env, forget);
    };
    me.ticks += 1;
    let mut cx = NodeCx {
        prev: me.status,
        ports: me.place.ports,
        offsets: me.offsets.of(env.offsets),
        children: rest,
        env,
        reason: None,
    };
    let status = behavior.tick(&mut cx);
    // Only the common outcome (a status other than Idle, no failure reason) is settled here;
    // the rest goes through `finish`, out of line.
    if cx.reason.is_some() || status == Status::Idle {
        let reason = cx.reason.take();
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
fn store_status<W>(me: &mut NodeSlot<W>, status: Status, env: &mut Env<'_, W>, forget: Status) {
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
fn restart<W>(nodes: &mut [NodeSlot<W>], env: &mut Env<'_, W>) {
    if let Some((me, rest)) = nodes.split_first_mut() {
        reset_children(me, rest, env);
        set_status(me, Status::Idle, None, env);
    }
}

/// Why a node that answered Idle from a tick failed.
fn idle_reason(id: &str) -> String {
    format!("node `{id}` returned idle from a tick")
}

/// The end of a built-in's tick that gave a failure reason or returned Idle (which fails the
/// node).
#[cold]
#[inline(never)]
fn finish<W>(
    me: &mut NodeSlot<W>,
    rest: &mut [NodeSlot<W>],
    mut status: Status,
    mut reason: Option<String>,
    env: &mut Env<'_, W>,
    forget: Status,
) -> Status {
    if status == Status::Idle {
        reason = Some(idle_reason(me.id(env.table)));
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
#[cold]
#[inline(never)]
fn settle_action<W>(
    me: &mut NodeSlot<W>,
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
        reason = Some(idle_reason(me.id(env.table)));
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
pub(crate) fn halt_at<W>(nodes: &mut [NodeSlot<W>], env: &mut Env<'_, W>) {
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
fn halt_active<W>(nodes: &mut [NodeSlot<W>], env: &mut Env<'_, W>) {
    let Some((me, rest)) = nodes.split_first_mut() else {
        return;
    };
    reset_children(me, rest, env);
    if me.status == Status::Running {
        if matches!(me.behavior, Kind::Guarded(_)) {
            halt_guarded(me, rest, env);
        } else {
            halt_own(me, rest, env);
        }
        me.meta.halts += 1;
    }
    set_status(me, Status::Idle, None, env);
}

/// Halts a running node's own behaviour, its children already halted. A halted node goes
/// Idle whatever its call reports: a reason it gives is not kept.
fn halt_own<W>(me: &mut NodeSlot<W>, rest: &mut [NodeSlot<W>], env: &mut Env<'_, W>) {
    match &mut me.behavior {
        Kind::Builtin(behavior) => behavior.halt(&mut NodeCx {
            prev: Status::Running,
            ports: me.place.ports,
            offsets: me.offsets.of(env.offsets),
            children: rest,
            env,
            reason: None,
        }),
        Kind::Action { action, .. } => halt_action(&mut **action, &me.place, env),
        // Unwrapped by `halt_guarded` before it calls this.
        Kind::Guarded(_) => {}
    }
}

/// Ticks a node with pre- or post-conditions (BT.CPP v4 semantics): while Idle,
/// `_failure_if`, `_success_if` and `_skip_if` may answer for the node and a false `_while`
/// skips it; while Running, a false `_while` halts it and it answers Skipped. A node that
/// completes, by its tick or by a pre-condition, runs `_on_success` or `_on_failure`, then
/// `_post`. A condition that cannot be evaluated fails the node with the reason. A
/// pre-condition's answer is not a tick of the node: `ticks` counts only its own.
#[cold]
#[inline(never)]
fn tick_guarded<W>(
    nodes: &mut [NodeSlot<W>],
    start: usize,
    env: &mut Env<'_, W>,
    forget: Status,
) -> Status {
    let Some(mut guarded) = unwrap_guard(&mut nodes[start]) else {
        return Status::Failure;
    };
    let conditions = &mut guarded.conditions;
    let prev = nodes[start].status;
    let decided = conditions.before(prev, &env.table.blackboard);
    let (status, reason) = match decided {
        Ok(None) => {
            let status = tick_at(nodes, start, env, forget);
            match conditions.after(status, env.table) {
                Ok(()) => (status, None),
                Err(reason) => (Status::Failure, Some(reason)),
            }
        }
        Ok(Some(status)) => {
            if prev == Status::Running {
                halt_at(&mut nodes[start..], env);
                // A halted node goes Idle: a reason its script gives is not kept.
                let _ = conditions.halted(env.table);
            }
            match conditions.after(status, env.table) {
                Ok(()) if status == Status::Failure => {
                    (status, Some("`_failure_if` held".to_string()))
                }
                Ok(()) => (status, None),
                Err(reason) => (Status::Failure, Some(reason)),
            }
        }
        Err(reason) => {
            if prev == Status::Running {
                halt_at(&mut nodes[start..], env);
            }
            (Status::Failure, Some(reason))
        }
    };
    let me = &mut nodes[start];
    if reason.is_some() || me.status != settled(status, forget) {
        set_status(me, status, reason, env);
        me.status = settled(status, forget);
    }
    rewrap_guard(me, guarded);
    status
}

/// Halts a running node with conditions whose children are already halted: its own
/// behaviour as for any node, then its `_on_halted`.
#[cold]
#[inline(never)]
fn halt_guarded<W>(me: &mut NodeSlot<W>, rest: &mut [NodeSlot<W>], env: &mut Env<'_, W>) {
    let Some(mut guarded) = unwrap_guard(me) else {
        return;
    };
    halt_own(me, rest, env);
    let _ = guarded.conditions.halted(env.table);
    rewrap_guard(me, guarded);
}

/// Puts a guarded node's own behaviour in its slot and gives back the guard.
fn unwrap_guard<W>(me: &mut NodeSlot<W>) -> Option<Box<Guarded<W>>> {
    match std::mem::replace(&mut me.behavior, Kind::Builtin(nodes::invalid())) {
        Kind::Guarded(mut guarded) => {
            std::mem::swap(&mut me.behavior, &mut guarded.inner);
            Some(guarded)
        }
        other => {
            me.behavior = other;
            None
        }
    }
}

/// Undoes [`unwrap_guard`].
fn rewrap_guard<W>(me: &mut NodeSlot<W>, mut guarded: Box<Guarded<W>>) {
    std::mem::swap(&mut me.behavior, &mut guarded.inner);
    me.behavior = Kind::Guarded(guarded);
}

fn reset_children<W>(me: &NodeSlot<W>, rest: &mut [NodeSlot<W>], env: &mut Env<'_, W>) {
    let offsets = env.offsets;
    for &offset in me.offsets.of(offsets) {
        halt_at(&mut rest[offset as usize - 1..], env);
    }
}

/// Changes a node's status; observers hear about it only if there are any, and the cold
/// work (building the transition, keeping a failure reason) stays out of the tick path.
#[inline]
fn set_status<W>(
    me: &mut NodeSlot<W>,
    status: Status,
    reason: Option<String>,
    env: &mut Env<'_, W>,
) {
    let previous = me.status;
    if previous == status {
        return;
    }
    me.status = status;
    if !env.table.observers.is_empty() || reason.is_some() {
        report_transition(me, previous, reason, env);
    }
}

#[cold]
#[inline(never)]
fn report_transition<W>(
    me: &NodeSlot<W>,
    previous: Status,
    reason: Option<String>,
    env: &mut Env<'_, W>,
) {
    let table = &mut *env.table;
    let node = &table.ids[me.place.index as usize];
    let transition = Transition {
        time: table.time,
        index: me.place.index as usize,
        node,
        kind: &me.meta.kind,
        previous,
        status: me.status,
        reason: reason.as_deref(),
    };
    for observer in table.observers.iter_mut() {
        observer.on_transition(&transition);
    }
    match (me.status, reason) {
        (Status::Failure, Some(reason)) => {
            table.failure = Some(crate::bindings::Failure {
                node: node.to_string(),
                reason,
            });
            table.failures += 1;
        }
        // Not any leaf: `always_failure` after a fallback re-raises the failure it caught.
        (Status::Failure, None) if me.meta.condition => {
            table.unexplained = Some((me.place.index, table.failures));
        }
        _ => {}
    }
}

/// Ticking and halting a built-in's children: the core's walk, reached from the node.
impl<W> NodeCx<'_, '_, W> {
    #[inline(always)]
    pub(crate) fn tick_child(&mut self, index: usize) -> Status {
        let start = self.child_start(index);
        tick_at(self.children, start, self.env, FORGET_NOTHING)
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
}

/// Runs one lifecycle call of a user action with a `TickContext` over its ports, giving its
/// status (`Idle` for `on_halted`) and what else it left, if anything.
#[inline(always)]
fn call_action<W>(
    action: &mut dyn Action<W>,
    call: ActionCall,
    place: &Place,
    env: &mut Env<'_, W>,
) -> (Status, Option<Box<Leftovers>>) {
    let node = NodePorts::new(&mut *env.table, place);
    let mut ctx = TickContext::for_node(&mut *env.world, node);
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
enum ActionCall {
    Start,
    Running,
    Halted,
}
