//! `try_catch`: children 1..N-1 run as a sequence (the try block); when one fails, the last
//! child runs as the catch block and the node then fails, whatever the catch block returned
//! (BT.CPP 4.10 `TryCatch`). BT.CPP's `catch_on_halt` is not offered: a halt runs no child.

use crate::blackboard::BuildCx;
use crate::def::NodeDef;
use crate::node::{Category, NodeSpec};
use crate::node_cx::{Behavior, NodeCx};
use crate::nodes::expect_children;
use crate::status::Status;

pub(crate) fn spec() -> NodeSpec {
    NodeSpec::new(
        "try_catch",
        Category::Control,
        "Runs all children but the last as a sequence; succeeds when they all succeed. When one \
         fails, runs the last child (the catch block, e.g. a cleanup) to completion and fails.",
    )
}

pub(crate) fn build<W>(def: &NodeDef, _: &mut BuildCx<'_>) -> Result<Box<dyn Behavior<W>>, String> {
    expect_children(def, 2, usize::MAX)?;
    Ok(Box::new(TryCatch {
        next: 0,
        skipped: 0,
        catching: false,
    }))
}

struct TryCatch {
    /// The try child to tick next.
    next: usize,
    skipped: usize,
    /// The try block failed: the last child is running.
    catching: bool,
}

impl<W> Behavior<W> for TryCatch {
    fn tick(&mut self, cx: &mut NodeCx<'_, '_, W>) -> Status {
        if cx.prev == Status::Idle {
            (self.next, self.skipped, self.catching) = (0, 0, false);
        }
        let catch = cx.child_count() - 1;
        while !self.catching && self.next < catch {
            match cx.tick_child(self.next) {
                Status::Running => return Status::Running,
                Status::Success => self.next += 1,
                Status::Skipped => {
                    self.skipped += 1;
                    self.next += 1;
                }
                Status::Failure | Status::Idle => self.catching = true,
            }
        }
        if !self.catching {
            return if self.skipped == catch {
                Status::Skipped
            } else {
                Status::Success
            };
        }
        match cx.tick_child(catch) {
            Status::Running => Status::Running,
            _ => Status::Failure,
        }
    }
}
