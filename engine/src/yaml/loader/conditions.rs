//! Pre- and post-condition keys of a node (`_skip_if: done`, `_on_success: n = n + 1`): each
//! checked as an expression or a script where it is written, the entries it reads and writes
//! recorded like a port's.

use super::{Loader, TreeCx};
use crate::def::{Condition, ConditionKind, NodeDef};
use crate::expr::entries_read;
use crate::expr::script::entries_used;
use crate::validate::suggest::quoted;
use crate::yaml::diagnostics::{did_you_mean, Diagnostic};
use crate::yaml::spanned::{Key, Yaml};

impl Loader<'_> {
    /// Reads the condition `key` of `def`; any other key starting with `_` is an error.
    pub(super) fn condition(
        &mut self,
        def: &mut NodeDef,
        key: &Key,
        v: &Yaml,
        cx: &mut TreeCx<'_>,
    ) {
        let keys = ConditionKind::ALL.map(ConditionKind::key);
        let Some(kind) = ConditionKind::from_key(&key.text) else {
            let hint = did_you_mean(&key.text, keys)
                .unwrap_or_else(|| format!("the condition keys are {}", quoted(keys)));
            self.error(
                Diagnostic::error(&key.span, format!("unknown condition `{}`", key.text))
                    .with_hint(hint),
            );
            return;
        };
        let Some(code) = v.as_str() else {
            self.error(Diagnostic::error(
                &v.span,
                format!(
                    "`{}` takes {}; found {}",
                    key.text,
                    if kind.is_pre() {
                        "an expression"
                    } else {
                        "a script"
                    },
                    v.describe()
                ),
            ));
            return;
        };
        let checked = if kind.is_pre() {
            entries_read(code).map(|reads| (reads, Vec::new()))
        } else {
            entries_used(code)
        };
        match checked {
            Ok((reads, writes)) => {
                cx.reads
                    .extend(reads.into_iter().map(|k| (k, v.span.clone())));
                cx.writes.extend(writes);
                def.conditions.push(Condition {
                    kind,
                    code: code.to_string(),
                    span: v.span.clone(),
                });
                def.conditions.sort_by_key(|c| c.kind);
            }
            Err(e) => self.error(
                Diagnostic::error(&v.span, format!("`{}`: {e}", key.text)).with_hint(
                    if kind.is_pre() {
                        "a pre-condition is a boolean expression over entries named without `$`"
                    } else {
                        "a post-condition is a script: `count = count + 1; done = true`"
                    },
                ),
            ),
        }
    }
}
