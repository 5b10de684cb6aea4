//! Scripted mocks: a node whose behaviour is a list of statuses, one per tick, the last one
//! repeating. The script's position carries across restarts; outputs in `set` are written
//! through the mocked node's own ports when it completes, so wiring is still tested.

use std::collections::BTreeMap;

use crate::node::Action;
use crate::status::Status;
use crate::value::Value;
use crate::TickContext;

/// An action that plays a script of statuses, one per tick, the last one repeating; see the
/// module docs.
pub struct ScriptedMock {
    script: Vec<Status>,
    position: usize,
    set: BTreeMap<String, Value>,
    reason: Option<String>,
}

impl ScriptedMock {
    /// A mock returning `script` and writing the output ports in `set` when it completes. An
    /// empty script fails at its first tick.
    pub fn new(script: Vec<Status>, set: BTreeMap<String, Value>) -> Self {
        ScriptedMock {
            script,
            position: 0,
            set,
            reason: None,
        }
    }

    /// The reason its failures give instead of `mocked failure` (`None` keeps that).
    #[must_use]
    pub fn failing_with(mut self, reason: Option<String>) -> Self {
        self.reason = reason;
        self
    }

    fn next<W>(&mut self, ctx: &mut TickContext<'_, W>) -> Status {
        let Some(&status) = self
            .script
            .get(self.position)
            .or_else(|| self.script.last())
        else {
            return ctx.fail("mock has an empty script");
        };
        self.position += 1;
        if status.is_completed() {
            for (port, value) in &self.set {
                if let Err(e) = ctx.set_output(port, value.clone()) {
                    return ctx.fail(format!("mock could not set `{port}`: {e}"));
                }
            }
        }
        if status == Status::Failure {
            let reason = self.reason.as_deref().unwrap_or("mocked failure");
            return ctx.fail(reason.to_string());
        }
        status
    }
}

impl<W> Action<W> for ScriptedMock {
    fn on_start(&mut self, ctx: &mut TickContext<'_, W>) -> Status {
        self.next(ctx)
    }

    fn on_running(&mut self, ctx: &mut TickContext<'_, W>) -> Status {
        self.next(ctx)
    }
}
