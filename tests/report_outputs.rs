//! End to end: a tree built by the engine runs with the trace writer as its observer, and the
//! run's outputs come out byte-identical for the same tree and seed (wall time aside), on
//! success and on failure.

use std::fs;
use std::path::Path;

mod common;
use common::OutDir;

use sous_engine::yaml::loader::load_str;
use sous_engine::{Clock, Registry, Runner, Tree};
use sous_report::{ExistingRun, RunOutputs, RunReport, RunResult, RunStatus};

const TREE: &str = r#"
name: trace_demo
blackboard:
  deviation: 0.2
tree:
  sequence:
    - set_blackboard: { key: deviation, value: 0.1 }
    - wait: { seconds: 0.05 }
    - set_blackboard: { key: deviation, value: 0.03 }
    - check: { name: round_enough, expr: "deviation < LIMIT" }
"#;

/// Runs the demo tree with `limit` in its check and writes the outputs to `dir`.
fn run(dir: &Path, limit: &str, wall_time_s: f64) -> RunReport {
    let text = TREE.replace("LIMIT", limit);
    let registry = Registry::<Clock>::new();
    let loaded = match load_str(&text, Path::new("trees/trace_demo.yaml"), &registry) {
        Ok(loaded) => loaded,
        Err(e) => panic!("tree does not load: {e:?}"),
    };
    let mut tree = match Tree::build(&loaded.tree, &registry) {
        Ok(tree) => tree,
        Err(errors) => panic!("tree does not build: {errors:?}"),
    };
    let mut outputs = RunOutputs::create(dir, ExistingRun::Refuse).expect("output dir");
    let (observer, trace) = outputs.trace().expect("trace").shared();
    tree.add_observer(Box::new(observer));
    let mut clock = Clock::new();
    let outcome = Runner::new().run(&mut tree, &mut clock);
    drop(tree.take_observers());
    assert!(trace.finish().expect("trace flushed") > 0);
    outputs
        .finish(RunResult {
            status: RunStatus::of(outcome.status),
            reason: outcome.reason,
            tree: "trees/trace_demo.yaml".to_string(),
            scene: None,
            seed: 42,
            integrator: None,
            sim_time_s: outcome.time,
            wall_time_s,
            metrics: Vec::new(),
            details: Vec::new(),
        })
        .expect("report written")
}

fn read(path: &Path) -> String {
    fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

fn without_wall_time(text: &str) -> String {
    text.lines()
        .filter(|l| !l.contains("wall_time_s") && !l.contains("wall time"))
        .collect::<Vec<_>>()
        .join("\n")
}

#[test]
fn the_same_tree_and_seed_give_the_same_trace_and_report() {
    let (a, b) = (OutDir::new("same_a"), OutDir::new("same_b"));
    let ra = run(&a, "0.05", 0.8);
    run(&b, "0.05", 2.5);
    assert_eq!(ra.outcome.status, RunStatus::Success);
    assert_eq!(read(&a.join("trace.jsonl")), read(&b.join("trace.jsonl")));
    let (ja, jb) = (read(&a.join("report.json")), read(&b.join("report.json")));
    assert_ne!(ja, jb, "wall time must show");
    assert_eq!(without_wall_time(&ja), without_wall_time(&jb));
    assert_eq!(
        without_wall_time(&read(&a.join("summary.md"))),
        without_wall_time(&read(&b.join("summary.md")))
    );

    // The trace holds the blackboard writes with their simulation times, and the check.
    let trace = read(&a.join("trace.jsonl"));
    let writes: Vec<&str> = trace
        .lines()
        .filter(|l| l.contains("\"event\":\"write\""))
        .collect();
    assert!(writes
        .iter()
        .any(|l| l.contains("\"key\":\"deviation\"") && l.contains("\"value\":0.03")));
    assert!(trace.contains(
        "\"node\":\"round_enough\",\"kind\":\"check\",\"from\":\"idle\",\"to\":\"success\""
    ));
    for line in trace.lines() {
        let v: serde_json::Value = serde_json::from_str(line).expect("each line is JSON");
        assert!(
            v["t"].as_f64().is_some_and(|t| (0.0..=0.1).contains(&t)),
            "{line}"
        );
    }
}

#[test]
fn a_failed_run_writes_the_same_files_with_the_reason() {
    let dir = OutDir::new("failed");
    let report = run(&dir, "0.01", 0.5);
    assert_eq!(report.outcome.status, RunStatus::Failure);
    let reason = report.outcome.reason.clone().unwrap_or_default();
    assert!(!reason.is_empty());
    assert_eq!(report.outputs, ["report.json", "summary.md", "trace.jsonl"]);
    let json: serde_json::Value =
        serde_json::from_str(&read(&dir.join("report.json"))).expect("report.json parses");
    assert_eq!(json["status"], "failure");
    assert_eq!(json["reason"], reason.as_str());
    let md = read(&dir.join("summary.md"));
    assert!(md.starts_with("# ❌ FAILURE: `trees/trace_demo.yaml` (seed 42)"));
    assert!(md.contains(&reason));
    assert!(read(&dir.join("trace.jsonl")).contains("\"to\":\"failure\""));
}
