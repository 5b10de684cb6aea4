//! Pre- and post-conditions of any node (BT.CPP v4's `_skipIf` family, written `_skip_if`
//! and so on in YAML), compiled once when the tree is built. The core asks them before and
//! after the node's own tick (`tick::tick_guarded`); a node without any is never wrapped, so
//! it pays nothing for them.

use crate::bindings::PortTable;
use crate::blackboard::Blackboard;
use crate::blackboard::BuildCx;
use crate::def::{ConditionKind, NodeDef};
use crate::expr::script::Script;
use crate::expr::Expression;
use crate::status::Status;

pub(crate) struct Conditions {
    /// `_failure_if`, `_success_if`, `_skip_if`, `_while`, in that order (BT.CPP's).
    pre: Vec<(ConditionKind, Expression)>,
    /// `_on_success`, `_on_failure`, `_on_halted`, `_post`.
    post: Vec<(ConditionKind, Script)>,
}

impl Conditions {
    /// The node's conditions, or `None` when it has none.
    pub(crate) fn compile(def: &NodeDef, cx: &mut BuildCx<'_>) -> Result<Option<Self>, String> {
        if def.conditions.is_empty() {
            return Ok(None);
        }
        let mut conditions = Conditions {
            pre: Vec::new(),
            post: Vec::new(),
        };
        let mut sorted: Vec<_> = def.conditions.iter().collect();
        sorted.sort_by_key(|c| c.kind);
        for condition in sorted {
            let wrap = |e: String| format!("`{}`: {e}", condition.kind.key());
            if condition.kind.is_pre() {
                let expression = Expression::compile(&condition.code, cx).map_err(wrap)?;
                conditions.pre.push((condition.kind, expression));
            } else {
                let script = Script::compile(&condition.code, cx).map_err(wrap)?;
                conditions.post.push((condition.kind, script));
            }
        }
        Ok(Some(conditions))
    }

    /// What the pre-conditions decide for a node about to be ticked from `status` (Idle or
    /// Running): a status that replaces the node's tick, or `None` to tick it. Only `_while`
    /// is checked while the node runs; it answers Skipped when false, and the caller halts
    /// the running node.
    pub(crate) fn before(
        &mut self,
        status: Status,
        blackboard: &Blackboard,
    ) -> Result<Option<Status>, String> {
        let running = status == Status::Running;
        for (kind, expression) in &mut self.pre {
            if running && *kind != ConditionKind::While {
                continue;
            }
            let holds = expression
                .eval(blackboard)
                .map_err(|e| format!("`{}`: {e}", kind.key()))?;
            let decided = match (kind, holds) {
                (ConditionKind::FailureIf, true) => Status::Failure,
                (ConditionKind::SuccessIf, true) => Status::Success,
                (ConditionKind::SkipIf, true) => Status::Skipped,
                (ConditionKind::While, false) => Status::Skipped,
                _ => continue,
            };
            return Ok(Some(decided));
        }
        Ok(None)
    }

    /// Runs the post-conditions for a node that returned `status`: `_on_success` or
    /// `_on_failure`, then `_post`; nothing for Running or Skipped.
    pub(crate) fn after(&mut self, status: Status, table: &mut PortTable) -> Result<(), String> {
        let wanted = match status {
            Status::Success => ConditionKind::OnSuccess,
            Status::Failure => ConditionKind::OnFailure,
            _ => return Ok(()),
        };
        self.run(|k| k == wanted || k == ConditionKind::Post, table)
    }

    /// Runs `_on_halted` for a node that was halted while running.
    pub(crate) fn halted(&mut self, table: &mut PortTable) -> Result<(), String> {
        self.run(|k| k == ConditionKind::OnHalted, table)
    }

    fn run(
        &mut self,
        which: impl Fn(ConditionKind) -> bool,
        table: &mut PortTable,
    ) -> Result<(), String> {
        for (kind, script) in &mut self.post {
            if which(*kind) {
                script
                    .run(table)
                    .map_err(|e| format!("`{}`: {e}", kind.key()))?;
            }
        }
        Ok(())
    }
}
