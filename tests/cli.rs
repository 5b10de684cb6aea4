//! End-to-end tests of the `sous` binary: exit codes, quiet success, diagnostics on stderr,
//! the closing line of `sous test`, and the files `sous run` leaves behind.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn sous(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_sous"))
        .args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .expect("the sous binary runs")
}

fn text(bytes: &[u8]) -> String {
    String::from_utf8_lossy(bytes).into_owned()
}

/// A fresh directory under the target dir for one test's files.
fn scratch(name: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join(name);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("scratch dir");
    dir
}

#[test]
fn check_is_quiet_on_valid_trees_and_exits_0() {
    let out = sous(&[
        "check",
        "trees/examples/hello.yaml",
        "trees/tests/subtree.test.yaml",
    ]);
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
    assert!(out.stdout.is_empty() && out.stderr.is_empty());
}

#[test]
fn check_reports_every_error_with_place_and_hint_and_exits_1() {
    let out = sous(&["check", "engine/tests/malformed/wrong_type.yaml"]);
    assert_eq!(out.status.code(), Some(1));
    let err = text(&out.stderr);
    assert!(
        err.contains("--> engine/tests/malformed/wrong_type.yaml:3:24"),
        "{err}"
    );
    assert!(err.contains("\n  |                        ^^^^\n"), "{err}");
    assert!(err.contains("= hint: write a number in SI units"), "{err}");
    assert_eq!(
        err.matches("\nerror: port").count() + err.starts_with("error: port") as usize,
        3
    );
    assert!(err.contains("has 3 errors"), "{err}");
}

#[test]
fn usage_errors_exit_2() {
    assert_eq!(sous(&["check"]).status.code(), Some(2));
    assert_eq!(sous(&["frobnicate"]).status.code(), Some(2));
}

#[test]
fn run_refuses_viewer_flags_without_view() {
    let out = sous(&["run", "trees/slicing.yaml", "--port", "9001"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(
        text(&out.stderr).contains("add --view"),
        "{}",
        text(&out.stderr)
    );
}

#[test]
fn run_sets_only_entries_the_tree_declares_and_says_which_it_does() {
    // The dough tree with one `--set`: it must be refused before anything runs (exit 1).
    let refused = |assignment: &str| {
        let out = sous(&[
            "run",
            "trees/dough_rolling.yaml",
            "--set",
            assignment,
            "--out",
            scratch("set-refused").to_str().expect("utf-8 path"),
        ]);
        assert_eq!(out.status.code(), Some(1), "{assignment}");
        text(&out.stderr)
    };
    let err = refused("target_diametre=0.26");
    assert!(
        err.contains("declares no `target_diametre`") && err.contains("target_diameter"),
        "{err}"
    );
    let err = refused("target_diameter=wide");
    assert!(err.contains("a float"), "{err}");
}

#[test]
fn test_runs_the_built_in_tree_tests_and_prints_the_closing_line() {
    let out = sous(&["test", "trees/"]);
    let stdout = text(&out.stdout);
    assert_eq!(out.status.code(), Some(0), "{stdout}{}", text(&out.stderr));
    let last = stdout.lines().last().unwrap_or("");
    let passed: u32 = last
        .strip_suffix(" passed, 0 failed")
        .and_then(|n| n.parse().ok())
        .unwrap_or_else(|| panic!("closing line: {last:?}"));
    assert!(passed >= 20, "{last}");
}

#[test]
fn test_prints_one_line_per_failing_case_with_every_unmet_expectation() {
    let dir = scratch("failing_test");
    std::fs::write(
        dir.join("t.yaml"),
        "tree:\n  retry:\n    attempts: 3\n    child: { always_failure: { name: step } }\n",
    )
    .unwrap();
    std::fs::write(
        dir.join("t.test.yaml"),
        "tree: t.yaml\ncases:\n  - name: passes\n    expect: { status: failure, ticked: { step: 3 } }\n  - name: wrong twice\n    expect: { status: success, ticks: 2 }\n",
    )
    .unwrap();
    let out = sous(&["test", dir.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(1));
    let stdout = text(&out.stdout);
    let lines: Vec<&str> = stdout.lines().collect();
    assert_eq!(lines.len(), 2, "{stdout}");
    assert!(
        lines[0].starts_with("FAIL ") && lines[0].contains("t.test.yaml:5:5 wrong twice:"),
        "{stdout}"
    );
    assert!(
        lines[0].contains("status: expected success, got failure"),
        "{stdout}"
    );
    assert!(lines[0].contains("ticks: expected 2, got 1"), "{stdout}");
    assert_eq!(lines[1], "1 passed, 1 failed");
}

#[test]
fn run_writes_a_deterministic_trace_and_a_report() {
    let dir = scratch("run");
    let run = |out: &Path| {
        let o = sous(&[
            "run",
            "trees/examples/hello.yaml",
            "--seed",
            "7",
            "--out",
            out.to_str().unwrap(),
        ]);
        assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
        std::fs::read_to_string(out.join("trace.jsonl")).expect("trace.jsonl")
    };
    let first = run(&dir.join("a"));
    let second = run(&dir.join("b"));
    assert_eq!(first, second, "same tree and seed give the same trace");
    let lines: Vec<serde_json::Value> = first
        .lines()
        .map(|l| serde_json::from_str(l).expect("one JSON object a line"))
        .collect();
    assert!(lines
        .iter()
        .any(|l| l["event"] == "write" && l["key"] == "plates" && l["value"] == 4));
    let root_done = lines
        .iter()
        .find(|l| l["node"] == "tree/sequence" && l["to"] == "success")
        .expect("the root succeeds");
    // settle 0.5 s, then preheat 1.5 s: the root finishes at 2.0 s of simulation time.
    assert!(
        (root_done["t"].as_f64().unwrap() - 2.0).abs() < 1e-9,
        "{root_done}"
    );
    let report: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("a/report.json")).unwrap()).unwrap();
    assert_eq!(report["status"], "success");
    assert_eq!(report["seed"], 7);
    assert!((report["sim_time_s"].as_f64().unwrap() - 2.0).abs() < 1e-9);
    assert!(report["wall_time_s"].as_f64().unwrap() >= 0.0);
    assert!(!dir.join("a/trace.jsonl.partial").exists());
}

#[test]
fn show_prints_the_tree_and_dot_is_graphviz() {
    let out = sous(&["show", "trees/tests/subtree.yaml"]);
    assert_eq!(out.status.code(), Some(0));
    let s = text(&out.stdout);
    assert!(
        s.contains("├── subtree \"first\"  result=$copied  tree=\"copy\"  value=$source"),
        "{s}"
    );
    assert!(s.contains("subtree copy { result: out, value: in }"), "{s}");
    let dot = text(&sous(&["show", "trees/tests/subtree.yaml", "--format", "dot"]).stdout);
    assert!(
        dot.starts_with("digraph tree {") && dot.contains("[style=dashed]"),
        "{dot}"
    );
}

#[test]
fn bench_tick_json_has_the_promised_fields() {
    let out = sous(&["bench", "tick", "--json", "--ticks", "50"]);
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).expect("one JSON object");
    for field in ["ns_per_node", "baseline_ns_per_node", "ratio"] {
        assert!(v[field].as_f64().is_some_and(|x| x > 0.0), "{field}: {v}");
    }
    assert_eq!(v["nodes"], 1000);
}

#[test]
fn a_reader_that_goes_away_stops_sous_quietly_with_141() {
    use std::io::Read;
    // 160 kB of schema: more than a pipe holds, so sous is still writing when the reader leaves.
    let mut child = Command::new(env!("CARGO_BIN_EXE_sous"))
        .arg("schema")
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .expect("the sous binary runs");
    let mut head = [0u8; 16];
    let mut stdout = child.stdout.take().expect("piped stdout");
    stdout.read_exact(&mut head).expect("the schema starts");
    drop(stdout);
    let out = child.wait_with_output().expect("sous ends");
    assert_eq!(out.status.code(), Some(141), "{}", text(&out.stderr));
    assert!(out.stderr.is_empty(), "{}", text(&out.stderr));
}

/// `sous materials calibrate --size` presses an item of that size: a 2.5 cm cucumber's row,
/// marked with its size, reads apart from the shipped 2 cm one and is seen in the same colour;
/// a size out of range is refused.
#[test]
fn calibrate_presses_an_item_of_the_size_asked() {
    let out = sous(&[
        "materials",
        "calibrate",
        "--foods",
        "cucumber",
        "--size",
        "{ radius: 0.025 }",
    ]);
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
    let table = text(&out.stdout);
    let row = table
        .lines()
        .find(|l| l.contains("material: cucumber"))
        .expect("a cucumber row");
    assert!(row.ends_with("# size { radius: 0.025 }"), "{row}");
    let number = |key: &str| -> f64 {
        let from = row.find(key).expect(key) + key.len();
        row[from..]
            .split([',', ' ', '}'])
            .find(|s| !s.is_empty())
            .and_then(|s| s.parse().ok())
            .expect("a number")
    };
    // The shipped 2 cm row: 7.9657e4 N/m² (a round section's press grows as about √r, so
    // per metre of width the larger one reads lower).
    let k = number("stiffness_per_m: ");
    assert!(k > 6.0e4 && k < 7.6e4, "{row}");
    // The colour the camera sees the item in: the shipped row's (the same food, another
    // size), as `locate_item` measures it in the mission.
    let shipped = sous_skills::probe_reference::ProbeReferences::from_yaml(
        sous_skills::probe_reference::SHIPPED,
        "probe_reference.yaml",
    )
    .expect("shipped table");
    let [r, g, b] = shipped
        .materials
        .iter()
        .find(|m| m.material == "cucumber")
        .and_then(|m| m.colour)
        .expect("the shipped cucumber row has a colour");
    assert!(
        row.contains(&format!("colour: [{r:.0}, {g:.0}, {b:.0}]")),
        "{row}"
    );
    let bad = sous(&[
        "materials",
        "calibrate",
        "--foods",
        "cucumber",
        "--size",
        "{ radius: -0.01 }",
    ]);
    assert_eq!(bad.status.code(), Some(1));
    assert!(
        text(&bad.stderr).contains("radius"),
        "{}",
        text(&bad.stderr)
    );
}
