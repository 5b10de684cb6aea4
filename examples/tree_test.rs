//! A tree test written in Rust: the engine's testing harness runs one tree under scripted
//! mocks and blackboard overrides, checks expectations and prints a verdict per case.
//!   cargo run --example tree_test

use std::collections::BTreeMap;
use std::path::Path;
use std::process::ExitCode;

use sous_engine::testing::spec::{Expect, MockSpec, TickBound};
use sous_engine::testing::{Harness, Mismatch};
use sous_engine::yaml;
use sous_engine::Status::{Failure, Running, Success};
use sous_engine::{Clock, Registry, TreeDef, Value};

/// The tree under test: grasp (retried), take the next course off the queue, simmer under a
/// time limit, and check something was served.
const TREE_FILE: &str = "examples/plating.yaml";
const TREE: &str = r#"
name: plating
blackboard:
  queue: [soup, main, dessert]
  course: ""
tree:
  sequence:
    - retry:
        name: persist
        attempts: 3
        child: { always_success: { name: grasp } }
    - pop_front: { name: next, queue: $queue, value: $course }
    - timeout:
        name: limit
        seconds: 0.5
        child: { wait: { name: simmer, seconds: 0.2 } }
    - check: { name: served, expr: 'course != ""' }
"#;

/// One case: how the harness is set up, and what must hold at the end.
struct Case {
    name: &'static str,
    setup: for<'r> fn(Harness<'r, Clock>, &TreeDef) -> Harness<'r, Clock>,
    expect: Expect,
}

fn text_list(items: &[&str]) -> Value {
    Value::List(items.iter().map(|&s| Value::from(s)).collect())
}

fn ticked(counts: &[(&str, u64)]) -> BTreeMap<String, u64> {
    counts.iter().map(|&(n, c)| (n.to_string(), c)).collect()
}

fn trace(entries: &[&str]) -> Option<Vec<String>> {
    Some(entries.iter().map(|e| e.to_string()).collect())
}

fn cases() -> Vec<Case> {
    vec![
        Case {
            name: "unmocked, the first course is served after 0.2 s of simmering",
            setup: |h, _| h,
            expect: Expect {
                status: Some(Success),
                // Ticks at t = 0.00 … 0.20 s.
                ticks: Some(TickBound::Exactly(21)),
                blackboard: [
                    ("course".to_string(), Value::from("soup")),
                    ("queue".to_string(), text_list(&["main", "dessert"])),
                ]
                .into(),
                ..Expect::default()
            },
        },
        Case {
            name: "a grasp that fails twice is retried within the tick",
            setup: |h, _| h.mock("grasp", &[Failure, Failure, Success]),
            expect: Expect {
                status: Some(Success),
                ticked: ticked(&[("grasp", 3), ("next", 1)]),
                trace: trace(&[
                    "grasp: failure",
                    "grasp: failure",
                    "grasp: success",
                    "persist: success",
                ]),
                ..Expect::default()
            },
        },
        Case {
            name: "a grasp that never works fails the mission before anything is taken",
            setup: |h, _| h.mock("grasp", &[Failure]),
            expect: Expect {
                status: Some(Failure),
                ticks: Some(TickBound::Exactly(1)),
                ticked: ticked(&[("grasp", 3), ("next", 0), ("simmer", 0)]),
                ..Expect::default()
            },
        },
        Case {
            name: "a simmer that never ends is halted by the timeout",
            setup: |h, _| h.mock("simmer", &[Running]),
            expect: Expect {
                status: Some(Failure),
                ticks: Some(TickBound::AtMost(60)),
                halted: vec!["simmer".to_string()],
                trace: trace(&["simmer: running", "limit: failure"]),
                ..Expect::default()
            },
        },
        Case {
            name: "an empty queue fails `next` (blackboard override)",
            setup: |h, _| h.entry("queue", Value::List(Vec::new())),
            expect: Expect {
                status: Some(Failure),
                trace: trace(&["persist: success", "next: failure"]),
                ticked: ticked(&[("simmer", 0)]),
                ..Expect::default()
            },
        },
        Case {
            name: "a mocked `next` writes its output port and leaves the queue alone",
            setup: |h, def| {
                h.mock_spec(MockSpec {
                    target: "next".to_string(),
                    // Where the mock is "written", for messages; here, the tree's root.
                    span: def.root.span.clone(),
                    script: vec![Success],
                    set: [("value".to_string(), Value::from("dessert"))].into(),
                    // Places of the `set` ports, for the loader's check; none here.
                    set_spans: Default::default(),
                    // A scripted failure's reason; `mocked failure` when `None`.
                    reason: None,
                })
            },
            expect: Expect {
                status: Some(Success),
                blackboard: [
                    ("course".to_string(), Value::from("dessert")),
                    ("queue".to_string(), text_list(&["soup", "main", "dessert"])),
                ]
                .into(),
                ..Expect::default()
            },
        },
    ]
}

fn main() -> ExitCode {
    let registry = Registry::<Clock>::new();
    let loaded = match yaml::load_str(TREE, Path::new(TREE_FILE), &registry) {
        Ok(loaded) => loaded,
        Err(failure) => {
            eprintln!("{failure}");
            return ExitCode::FAILURE;
        }
    };
    let def = &loaded.tree;

    let (mut passed, mut failed) = (0, 0);
    for case in cases() {
        let harness = (case.setup)(Harness::new(def, &registry), def);
        // Every case runs on a fresh clock at 100 Hz; the harness also checks the halting
        // rules (nothing halted twice, nothing left running).
        let mismatches = match harness.run(&mut Clock::new()) {
            Ok(run) => run.check(&case.expect),
            // The tree did not build, or an unmocked node needs the robot or the camera.
            Err(message) => vec![Mismatch {
                what: "setup".into(),
                expected: "a tree that can run in this case".into(),
                actual: message,
                span: None,
            }],
        };
        if mismatches.is_empty() {
            passed += 1;
            println!("PASS {}", case.name);
        } else {
            failed += 1;
            println!("FAIL {}", case.name);
            for m in &mismatches {
                println!("     {m}");
            }
        }
    }
    println!("{passed} passed, {failed} failed");
    if failed == 0 {
        ExitCode::SUCCESS
    } else {
        ExitCode::FAILURE
    }
}
