//! SIGINT and SIGTERM during `sous run`: the real binary, stopped by a signal at three moments
//! of a mission (the arm moving; moving while a parallel branch waits; only waiting), halts
//! the running nodes at the next tick, writes its report as `interrupted` and exits 130 or
//! 143, with the trace and telemetry complete up to the stop.

use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

/// A mission that runs far longer than the test: a slow approach, then a slow move back
/// beside a long wait, then the wait alone.
const TREE: &str = "\
name: interrupt_me
tree:
  sequence:
    - approach:
        name: slow_move
        to: { position: [0.45, 0.2, 0.4], orientation: [0.0, 1.0, 0.0, 0.0] }
        tau: 50.0
    - parallel:
        name: both
        success_count: 2
        children:
          - approach:
              name: slow_back
              to: { position: [0.45, 0.0, 0.4], orientation: [0.0, 1.0, 0.0, 0.0] }
              tau: 20.0
          - wait: { name: long_wait, seconds: 600.0 }
";

/// When the signal is sent: once `node` shows `status` in the trace (and a few ticks later),
/// and the nodes the stop must halt.
struct Moment {
    node: &'static str,
    status: &'static str,
    halted: &'static [&'static str],
}

const MOVING: Moment = Moment {
    node: "slow_move",
    status: "running",
    halted: &["slow_move"],
};
const MOVING_BESIDE_A_WAIT: Moment = Moment {
    node: "slow_back",
    status: "running",
    halted: &["slow_back", "long_wait", "both"],
};
const WAITING: Moment = Moment {
    node: "slow_back",
    status: "success",
    halted: &["long_wait", "both"],
};

/// How long the binary may take to show that its run started, and then to stop.
const START_TIMEOUT: Duration = Duration::from_secs(60);
const STOP_TIMEOUT: Duration = Duration::from_secs(20);

/// A fresh directory under the target dir for one test's files.
fn scratch(name: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join(name);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("scratch dir");
    dir
}

/// Waits until `done` holds, polling every 20 ms; false after `timeout`.
fn poll(timeout: Duration, mut done: impl FnMut() -> bool) -> bool {
    let start = Instant::now();
    while start.elapsed() < timeout {
        if done() {
            return true;
        }
        std::thread::sleep(Duration::from_millis(20));
    }
    done()
}

fn trace_lines(path: &Path) -> Vec<serde_json::Value> {
    let text = std::fs::read_to_string(path).unwrap_or_default();
    text.lines()
        .map(|l| {
            serde_json::from_str(l).unwrap_or_else(|e| panic!("invalid trace line {l:?}: {e}"))
        })
        .collect()
}

/// The run's files and how it ended, after `signal` was sent once the arm was moving.
struct Stopped {
    code: Option<i32>,
    stderr: String,
    out: PathBuf,
}

fn run_and_signal(name: &str, signal: libc::c_int, moment: &Moment) -> Stopped {
    let dir = scratch(name);
    let tree = dir.join("interrupt_me.yaml");
    std::fs::write(&tree, TREE).expect("write the tree");
    let out = dir.join("out");
    let scene = Path::new(env!("CARGO_MANIFEST_DIR")).join("trees/scenes/arm_default.yaml");
    let mut child = Command::new(env!("CARGO_BIN_EXE_sous"))
        .arg("run")
        .arg(&tree)
        .arg("--scene")
        .arg(&scene)
        .arg("--out")
        .arg(&out)
        .arg("--quiet")
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("the sous binary starts");

    // The moment has come when the trace, flushed every tick, shows its node's status.
    let trace = out.join("trace.jsonl");
    let (node, to) = (
        format!("\"node\":\"{}\"", moment.node),
        format!("\"to\":\"{}\"", moment.status),
    );
    let started = poll(START_TIMEOUT, || {
        std::fs::read_to_string(&trace)
            .is_ok_and(|t| t.lines().any(|l| l.contains(&node) && l.contains(&to)))
    });
    if !started {
        let _ = child.kill();
        let output = child.wait_with_output().expect("wait");
        panic!(
            "the run did not start within {START_TIMEOUT:?}; stderr:\n{}",
            String::from_utf8_lossy(&output.stderr)
        );
    }
    // A few ticks more, so that the moment is under way when the signal comes.
    let telemetry = out.join("telemetry.csv");
    let rows = std::fs::read_to_string(&telemetry).map_or(0, |t| t.lines().count());
    poll(Duration::from_secs(5), || {
        std::fs::read_to_string(&telemetry).is_ok_and(|t| t.lines().count() > rows + 50)
    });

    let pid = libc::pid_t::try_from(child.id()).expect("pid fits");
    // SAFETY: `kill` only sends a signal to the child this test started and still owns.
    assert_eq!(unsafe { libc::kill(pid, signal) }, 0, "signal sent");

    let exited = poll(STOP_TIMEOUT, || matches!(child.try_wait(), Ok(Some(_))));
    if !exited {
        let _ = child.kill();
    }
    let output = child.wait_with_output().expect("wait");
    let stderr = String::from_utf8_lossy(&output.stderr).into_owned();
    assert!(
        exited,
        "sous did not stop within {STOP_TIMEOUT:?} of the signal; stderr:\n{stderr}"
    );
    Stopped {
        code: output.status.code(),
        stderr,
        out,
    }
}

/// What every interrupted run must leave behind.
fn assert_interrupted(run: &Stopped, signal: &str, code: i32, moment: &Moment) {
    let Stopped { out, stderr, .. } = run;
    assert_eq!(run.code, Some(code), "stderr:\n{stderr}");

    let report: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(out.join("report.json")).expect("report.json exists"),
    )
    .expect("report.json is JSON");
    assert_eq!(report["status"], "interrupted", "{report}");
    assert_eq!(
        report["reason"],
        serde_json::json!(format!("interrupted by {signal}")),
        "{report}"
    );

    let summary = std::fs::read_to_string(out.join("summary.md")).expect("summary.md exists");
    let first = summary.lines().next().unwrap_or_default();
    assert!(
        first.contains("INTERRUPTED") && first.contains(&format!("interrupted by {signal}")),
        "{first}"
    );

    // The trace is valid JSON lines and ends with the halts, all at the stop's time.
    let trace = trace_lines(&out.join("trace.jsonl"));
    let last = trace.last().expect("trace has events");
    let t_end = last["t"].as_f64().expect("t");
    let halts: Vec<&serde_json::Value> = trace
        .iter()
        .rev()
        .take_while(|e| e["t"].as_f64() == Some(t_end))
        .collect();
    for e in &halts {
        assert_eq!(e["event"], "status", "{e}");
        assert_eq!(e["to"], "idle", "{e}");
    }
    let halted: Vec<&str> = halts
        .iter()
        .filter(|e| e["from"] == "running")
        .filter_map(|e| e["node"].as_str())
        .collect();
    for node in moment.halted {
        assert!(halted.contains(node), "{node} is halted: {halted:?}");
    }
    assert!(
        (report["sim_time_s"].as_f64().expect("sim time") - t_end).abs() < 1e-6,
        "{report}"
    );

    // The telemetry is complete up to the stop: its last row is the last tick's.
    let telemetry = std::fs::read_to_string(out.join("telemetry.csv")).expect("telemetry");
    let last_row = telemetry.lines().last().expect("rows");
    let t_tel: f64 = last_row
        .split(',')
        .next()
        .and_then(|t| t.parse().ok())
        .unwrap_or_else(|| panic!("a time in {last_row:?}"));
    assert!(
        (t_end - t_tel).abs() <= 0.1,
        "telemetry ends at {t_tel} s, the trace at {t_end} s"
    );
    assert!(t_tel > 0.0, "the run moved before the stop");
}

#[test]
fn sigint_stops_the_run_at_the_next_tick_and_exits_130_at_three_moments() {
    for (i, moment) in [MOVING, MOVING_BESIDE_A_WAIT, WAITING].iter().enumerate() {
        let run = run_and_signal(&format!("interrupt_sigint_{i}"), libc::SIGINT, moment);
        assert_interrupted(&run, "SIGINT", 130, moment);
    }
}

#[test]
fn sigterm_stops_the_run_at_the_next_tick_and_exits_143_at_three_moments() {
    for (i, moment) in [MOVING, MOVING_BESIDE_A_WAIT, WAITING].iter().enumerate() {
        let run = run_and_signal(&format!("interrupt_sigterm_{i}"), libc::SIGTERM, moment);
        assert_interrupted(&run, "SIGTERM", 143, moment);
    }
}
