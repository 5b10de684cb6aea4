//! `sous-report`: what a mission run leaves behind. Telemetry CSV, the event trace, the tree
//! map, figures, `report.json` and `summary.md`, all deterministic for a given tree, scene
//! and seed except the wall time. It knows the engine's trees and the skills' robot state,
//! not the simulator or the CLI: `sous run` writes through it and `sous view` reads its files.
//!
//! How `sous run` uses it: open the output directory, give the trace writer to the tree as an
//! observer, write a telemetry row each tick, save figures, and finish with the outcome, on
//! failure as on success (`report.json` and `summary.md` are written last).
//!
//! ```
//! use sous_report::{ExistingRun, RunOutputs, RunResult, RunStatus};
//! use sous_engine::{yaml::loader::load_str, Clock, Registry, Runner, Tree};
//!
//! # let dir = std::env::temp_dir().join(format!("sous-report-doc-{}", std::process::id()));
//! # let _ = std::fs::remove_dir_all(&dir);
//! let registry = Registry::<Clock>::new();
//! let text = "tree:\n  sequence:\n    - wait: { seconds: 0.02 }\n    - always_success\n";
//! let loaded = load_str(text, "trees/demo.yaml".as_ref(), &registry).expect("loads");
//! let mut tree = Tree::build(&loaded.tree, &registry).expect("builds");
//!
//! let mut outputs = RunOutputs::create(&dir, ExistingRun::Refuse)?;
//! let (observer, trace) = outputs.trace()?.shared();
//! tree.add_observer(Box::new(observer));
//! let outcome = Runner::new().run(&mut tree, &mut Clock::new());
//! trace.finish()?;
//! let report = outputs.finish(RunResult {
//!     status: RunStatus::of(outcome.status),
//!     reason: outcome.reason,
//!     tree: "trees/demo.yaml".into(),
//!     scene: None,
//!     seed: 0,
//!     integrator: None,
//!     sim_time_s: outcome.time,
//!     wall_time_s: 0.0,
//!     metrics: Vec::new(),
//!     details: Vec::new(),
//! })?;
//! assert_eq!(report.outputs, ["report.json", "summary.md", "trace.jsonl"]);
//! # std::fs::remove_dir_all(&dir).ok();
//! # Ok::<(), sous_report::OutputError>(())
//! ```

#![warn(missing_docs)]

pub mod figures;
mod format;
pub mod metrics;
mod outputs;
pub mod plots;
pub mod progress;
pub mod summary;
pub mod telemetry;
pub mod trace;
pub mod tree_map;

pub use metrics::{Criterion, Metric, MetricValue, Unit};
pub use outputs::{
    ExistingRun, OutputError, RunOutputs, FRAMES, REPORT, TELEMETRY, TRACE, TREE_MAP,
};
pub use progress::{Progress, ProgressThrottle};
pub use summary::{RunReport, RunResult, RunStatus};
pub use telemetry::{TelemetryError, TelemetryRecord, TelemetrySample, TelemetryWriter};
pub use trace::{TraceError, TraceHandle, TraceObserver, TraceWriter};

/// A fresh, empty directory for one test under the system temp dir, removed when the test
/// ends unless `SOUS_KEEP_TEST_OUTPUT` is set (to look at the figures a test drew).
#[cfg(test)]
pub(crate) struct TestDir(std::path::PathBuf);

#[cfg(test)]
impl std::ops::Deref for TestDir {
    type Target = std::path::Path;
    fn deref(&self) -> &std::path::Path {
        &self.0
    }
}

#[cfg(test)]
impl Drop for TestDir {
    fn drop(&mut self) {
        if std::env::var_os("SOUS_KEEP_TEST_OUTPUT").is_none() {
            let _ = std::fs::remove_dir_all(&self.0);
        }
    }
}

#[cfg(test)]
pub(crate) fn test_dir(name: &str) -> TestDir {
    let dir = std::env::temp_dir().join(format!("sous-report-{}-{name}", std::process::id()));
    // A leftover from an earlier test process with the same pid would break the test's
    // assumptions; start empty.
    let _ = std::fs::remove_dir_all(&dir);
    if let Err(e) = std::fs::create_dir_all(&dir) {
        panic!("cannot create test dir {}: {e}", dir.display());
    }
    TestDir(dir)
}
