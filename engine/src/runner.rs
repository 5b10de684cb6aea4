//! The runner: ticks a tree at `tick_hz` on the world's simulation clock (tick, then advance
//! the world by 1/tick_hz) until the root completes or a limit is reached. Nothing here reads
//! the wall clock.

use crate::status::Status;
use crate::tree::Tree;
use crate::world::{World, WorldError};

/// Why a run stopped.
#[derive(Debug, Clone, PartialEq)]
pub enum Stop {
    /// The root returned Success, Failure or Skipped.
    Completed,
    /// `max_ticks` root ticks happened without a result; the tree was halted.
    TickLimit,
    /// `max_seconds` of simulation time passed without a result; the tree was halted.
    TimeLimit,
    /// The world failed to advance; the tree was halted.
    World(WorldError),
    /// The caller asked the run to stop (a signal, in `sous run`); the tree was halted.
    Interrupted,
}

/// The result of a run.
#[derive(Debug, Clone, PartialEq)]
pub struct RunOutcome {
    /// The root's status on its last tick (Running when a limit stopped the run).
    pub status: Status,
    /// What ended the run.
    pub stop: Stop,
    /// Root ticks performed.
    pub ticks: u64,
    /// Simulation time (s) when the run stopped.
    pub time: f64,
    /// Why the run ended without success: the failing leaf and its reason, the limit, the
    /// world's error, or the caller's reason for interrupting it. `None` on success.
    pub reason: Option<String>,
}

/// Settings of a run; build with [`Runner::new`] and the setters.
#[derive(Debug, Clone, PartialEq)]
pub struct Runner {
    tick_hz: f64,
    max_ticks: Option<u64>,
    max_seconds: Option<f64>,
}

impl Default for Runner {
    fn default() -> Self {
        Runner::new()
    }
}

/// Invalid runner settings.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum RunnerError {
    /// The tick rate given, in Hz.
    #[error("tick rate must be finite and positive, found {0} Hz")]
    TickRate(f64),
    /// The time limit given, in seconds.
    #[error("time limit must be finite and positive, found {0} s")]
    TimeLimit(f64),
}

impl Runner {
    /// 100 Hz, no limits.
    pub fn new() -> Self {
        Runner {
            tick_hz: 100.0,
            max_ticks: None,
            max_seconds: None,
        }
    }

    /// Root ticks per second of simulation time.
    pub fn tick_hz(mut self, hz: f64) -> Result<Self, RunnerError> {
        if !hz.is_finite() || hz <= 0.0 {
            return Err(RunnerError::TickRate(hz));
        }
        self.tick_hz = hz;
        Ok(self)
    }

    /// Limit on the number of root ticks.
    #[must_use]
    pub fn max_ticks(mut self, ticks: u64) -> Self {
        self.max_ticks = Some(ticks);
        self
    }

    /// Limit in seconds of simulation time from the start of the run.
    pub fn max_seconds(mut self, seconds: f64) -> Result<Self, RunnerError> {
        if !seconds.is_finite() || seconds <= 0.0 {
            return Err(RunnerError::TimeLimit(seconds));
        }
        self.max_seconds = Some(seconds);
        Ok(self)
    }

    /// Seconds of simulation time between two ticks.
    pub fn period(&self) -> f64 {
        1.0 / self.tick_hz
    }

    /// Runs `tree` on `world` until it completes or a limit is hit. A run that stops early
    /// halts the tree, so no node is left Running.
    pub fn run<W: World>(&self, tree: &mut Tree<W>, world: &mut W) -> RunOutcome {
        self.run_with(tree, world, |_, _| {})
    }

    /// Like [`Runner::run`], calling `after_tick` after every root tick with the tree and the
    /// world as the tick left them (telemetry, progress lines); it sees the last tick too.
    pub fn run_with<W: World>(
        &self,
        tree: &mut Tree<W>,
        world: &mut W,
        after_tick: impl FnMut(&Tree<W>, &W),
    ) -> RunOutcome {
        self.run_until(tree, world, || None, after_tick)
    }

    /// Like [`Runner::run_with`], asking `interrupted` before every tick whether the run must
    /// stop: when it gives a reason, the tree is halted (its running nodes' halts run) and the
    /// run ends with [`Stop::Interrupted`] and that reason, at the time of the tick it did
    /// not do. It is asked before the limits, so a request is honoured at the next tick.
    pub fn run_until<W: World>(
        &self,
        tree: &mut Tree<W>,
        world: &mut W,
        mut interrupted: impl FnMut() -> Option<String>,
        mut after_tick: impl FnMut(&Tree<W>, &W),
    ) -> RunOutcome {
        let start = world.time();
        let mut ticks = 0u64;
        loop {
            let limit = if let Some(reason) = interrupted() {
                Some((Stop::Interrupted, reason))
            } else if self.max_ticks.is_some_and(|max| ticks >= max) {
                Some((Stop::TickLimit, format!("no result after {ticks} ticks")))
            } else if self
                .max_seconds
                .is_some_and(|max| world.time() - start >= max - 1e-9)
            {
                Some((
                    Stop::TimeLimit,
                    format!(
                        "no result after {} s of simulation time",
                        world.time() - start
                    ),
                ))
            } else {
                None
            };
            if let Some((stop, reason)) = limit {
                return self.stopped(tree, world, ticks, stop, reason);
            }
            let status = tree.tick(world, world.time());
            ticks += 1;
            after_tick(tree, world);
            if status != Status::Running {
                let reason = match status {
                    Status::Failure => Some(
                        tree.failure_reason()
                            .unwrap_or_else(|| "the root failed".into()),
                    ),
                    _ => None,
                };
                return RunOutcome {
                    status,
                    stop: Stop::Completed,
                    ticks,
                    time: world.time(),
                    reason,
                };
            }
            if let Err(e) = world.advance(self.period()) {
                let reason = format!("world error: {e}");
                return self.stopped(tree, world, ticks, Stop::World(e), reason);
            }
        }
    }

    fn stopped<W: World>(
        &self,
        tree: &mut Tree<W>,
        world: &mut W,
        ticks: u64,
        stop: Stop,
        reason: String,
    ) -> RunOutcome {
        let status = tree.status();
        tree.halt(world, world.time());
        RunOutcome {
            status,
            stop,
            ticks,
            time: world.time(),
            reason: Some(reason),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::yaml::loader::load_str;
    use crate::{Clock, Registry};

    #[test]
    fn an_interrupted_run_halts_the_tree_before_the_next_tick() {
        let registry = Registry::<Clock>::new();
        let text = "tree:\n  sequence:\n    - wait: { seconds: 10.0 }\n    - always_success\n";
        let loaded = load_str(text, "interrupt.yaml".as_ref(), &registry).expect("loads");
        let mut tree = Tree::build(&loaded.tree, &registry).expect("builds");
        let mut clock = Clock::new();
        let mut asked = 0;
        let mut seen = 0;
        let outcome = Runner::new().max_ticks(100).run_until(
            &mut tree,
            &mut clock,
            || {
                asked += 1;
                (asked > 3).then(|| "interrupted by a test".to_string())
            },
            |_, _| seen += 1,
        );
        assert_eq!(outcome.stop, Stop::Interrupted);
        assert_eq!((outcome.ticks, seen), (3, 3));
        assert_eq!(outcome.status, Status::Running);
        assert_eq!(outcome.reason.as_deref(), Some("interrupted by a test"));
        assert!((outcome.time - 0.03).abs() < 1e-12, "{}", outcome.time);
        assert_eq!(tree.status(), Status::Idle);
        assert!(tree.nodes().all(|n| n.status != Status::Running));
    }
}
