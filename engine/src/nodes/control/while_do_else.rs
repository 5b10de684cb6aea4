//! `while_do_else`: children condition, do, [else]. The condition is re-ticked every tick;
//! when its answer changes, the branch that was running is halted (BT.CPP v4 `WhileDoElse`).

use crate::blackboard::BuildCx;
use crate::def::NodeDef;
use crate::node::{Category, NodeSpec};
use crate::node_cx::Behavior;
use crate::node_cx::NodeCx;
use crate::nodes::expect_children;
use crate::status::Status;

pub(crate) fn spec() -> NodeSpec {
    NodeSpec::new(
        "while_do_else",
        Category::Control,
        "Children: condition, do, optional else. Ticks the condition every tick and runs `do` \
         while it succeeds, `else` while it fails (failing without one), halting the other.",
    )
}

pub(crate) fn build<W>(def: &NodeDef, _: &mut BuildCx<'_>) -> Result<Box<dyn Behavior<W>>, String> {
    expect_children(def, 2, 3)?;
    Ok(Box::new(WhileDoElse))
}

struct WhileDoElse;

impl<W> Behavior<W> for WhileDoElse {
    fn tick(&mut self, cx: &mut NodeCx<'_, '_, W>) -> Status {
        let has_else = cx.child_count() == 3;
        match cx.tick_child(0) {
            Status::Running => Status::Running,
            Status::Success => {
                if has_else {
                    cx.halt_child(2);
                }
                cx.tick_child(1)
            }
            _ if has_else => {
                cx.halt_child(1);
                cx.tick_child(2)
            }
            _ => Status::Failure,
        }
    }
}
