//! The logic `sequence`, `fallback` and their memory and reactive variants share: children
//! ticked in order until one returns the status that ends the composite early (failure for a
//! sequence, success for a fallback), the other outcome letting the next child go.

use crate::node_cx::Behavior;
use crate::node_cx::NodeCx;
use crate::node_cx::FORGET_NOTHING;
use crate::status::Status;

/// Which child outcome lets an ordered composite go on: a sequence goes on after a success,
/// a fallback after a failure. A child left Idle counts as a failure.
#[derive(Clone, Copy)]
pub(crate) enum Order {
    Sequence,
    Fallback,
}

impl Order {
    /// Whether a child's (Idle-free) status ends the composite with that status.
    fn stops_at(self, status: Status) -> bool {
        match self {
            Order::Sequence => status == Status::Failure,
            Order::Fallback => status == Status::Success,
        }
    }

    /// The composite's status when every child went by and not all were skipped.
    fn exhausted(self) -> Status {
        match self {
            Order::Sequence => Status::Success,
            Order::Fallback => Status::Failure,
        }
    }
}

fn child_status<W>(cx: &mut NodeCx<'_, '_, W>, index: usize) -> Status {
    idle_fails(cx.tick_child(index))
}

/// A child that answers Idle from a tick has failed.
fn idle_fails(status: Status) -> Status {
    match status {
        Status::Idle => Status::Failure,
        s => s,
    }
}

/// Keeps its place across Running. Without `memory` it starts again from the first child
/// when it is started afresh or has stopped early; with it, only once every child went by.
pub(crate) struct Ordered {
    order: Order,
    memory: bool,
    current: usize,
    skipped: usize,
}

impl Ordered {
    pub(crate) fn new(order: Order, memory: bool) -> Self {
        Ordered {
            order,
            memory,
            current: 0,
            skipped: 0,
        }
    }
}

impl<W> Behavior<W> for Ordered {
    fn tick(&mut self, cx: &mut NodeCx<'_, '_, W>) -> Status {
        if cx.prev == Status::Idle {
            if !self.memory {
                self.current = 0;
            }
            if self.current == 0 {
                self.skipped = 0;
            }
        }
        while self.current < cx.child_count() {
            match child_status(cx, self.current) {
                Status::Running => return Status::Running,
                Status::Skipped => {
                    self.current += 1;
                    self.skipped += 1;
                }
                s if self.order.stops_at(s) => {
                    if !self.memory {
                        self.current = 0;
                    }
                    return s;
                }
                _ => self.current += 1,
            }
        }
        self.current = 0;
        if self.skipped == cx.child_count() {
            Status::Skipped
        } else {
            self.order.exhausted()
        }
    }
}

/// Ticks every child from the first on each tick (conditions re-checked while a later child
/// runs).
pub(crate) struct Reactive(pub(crate) Order);

impl<W> Behavior<W> for Reactive {
    fn tick(&mut self, cx: &mut NodeCx<'_, '_, W>) -> Status {
        let order = self.0;
        let goes_on = order.exhausted();
        // Unobserved, a child that lets the composite go on (with the status the composite
        // gives when every child went by) is put back to Idle at once instead of once a later
        // child runs: the statuses end up the same, nobody hears the order, and the earlier
        // children need no second visit.
        let forgets = cx.unobserved();
        let forget = if forgets { goes_on } else { FORGET_NOTHING };
        let mut skipped = 0;
        for index in 0..cx.child_count() {
            let status = cx.tick_child_forgetting(index, forget);
            match idle_fails(status) {
                s if s == goes_on => {}
                Status::Running => {
                    // As BT.CPP: every other child goes back to Idle, so a later child that
                    // was running is halted and earlier ones start afresh next tick (the
                    // earlier ones are already Idle when forgotten).
                    if forgets {
                        cx.halt_children_after(index);
                    } else {
                        cx.halt_children_except(index);
                    }
                    return Status::Running;
                }
                Status::Skipped => {
                    skipped += 1;
                    cx.halt_child(index);
                }
                s if order.stops_at(s) => return s,
                _ => {}
            }
        }
        if skipped == cx.child_count() {
            Status::Skipped
        } else {
            order.exhausted()
        }
    }
}
