//! The status a node reports when ticked, with BehaviorTree.CPP v4's meaning.

use std::fmt;

/// Result of ticking a node. `Idle` means "not started or reset"; a node returns
/// `Running`, `Success` or `Failure` (or `Skipped` when a precondition skips it) and goes back
/// to `Idle` when its parent resets or halts it.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Status {
    /// Not ticked yet, or reset or halted since.
    Idle,
    /// Started and not finished: tick it again.
    Running,
    /// Finished and succeeded.
    Success,
    /// Finished and failed.
    Failure,
    /// Not run: a pre-condition (`_skip_if`, `_while`) skipped it.
    Skipped,
}

impl Status {
    /// Success or Failure: the node finished this activation.
    pub fn is_completed(self) -> bool {
        matches!(self, Status::Success | Status::Failure)
    }

    /// The lowercase name used in YAML tests and traces.
    pub fn as_str(self) -> &'static str {
        match self {
            Status::Idle => "idle",
            Status::Running => "running",
            Status::Success => "success",
            Status::Failure => "failure",
            Status::Skipped => "skipped",
        }
    }

    /// Parses the lowercase name; `None` for anything else.
    pub fn parse(s: &str) -> Option<Status> {
        Some(match s {
            "idle" => Status::Idle,
            "running" => Status::Running,
            "success" => Status::Success,
            "failure" => Status::Failure,
            "skipped" => Status::Skipped,
            _ => return None,
        })
    }
}

impl fmt::Display for Status {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.as_str())
    }
}
