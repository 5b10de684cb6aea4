//! `if_then_else`: children condition, then, [else]. The condition is ticked until it
//! completes, then the chosen branch runs to completion without re-checking it
//! (BT.CPP v4 `IfThenElse`).

use crate::blackboard::BuildCx;
use crate::def::NodeDef;
use crate::node::{Category, NodeSpec};
use crate::node_cx::Behavior;
use crate::node_cx::NodeCx;
use crate::nodes::expect_children;
use crate::status::Status;

pub(crate) fn spec() -> NodeSpec {
    NodeSpec::new(
        "if_then_else",
        Category::Control,
        "Children: condition, then, optional else. Runs `then` if the condition succeeds, \
         `else` (or fails without one) if it fails; the branch is not re-checked while running.",
    )
}

pub(crate) fn build<W>(def: &NodeDef, _: &mut BuildCx<'_>) -> Result<Box<dyn Behavior<W>>, String> {
    expect_children(def, 2, 3)?;
    Ok(Box::new(IfThenElse { branch: 0 }))
}

struct IfThenElse {
    /// 0 while the condition is undecided, else the index of the chosen branch.
    branch: usize,
}

impl<W> Behavior<W> for IfThenElse {
    fn tick(&mut self, cx: &mut NodeCx<'_, '_, W>) -> Status {
        if cx.prev == Status::Idle {
            self.branch = 0;
        }
        if self.branch == 0 {
            match cx.tick_child(0) {
                Status::Running => return Status::Running,
                Status::Success => self.branch = 1,
                // A skipped condition is treated as false: BT.CPP throws instead.
                _ if cx.child_count() == 3 => self.branch = 2,
                _ => return Status::Failure,
            }
        }
        cx.tick_child(self.branch)
    }
}
