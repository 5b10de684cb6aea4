//! The test-file reader on a valid file, a run through the harness, and its errors.

use super::*;
use crate::clock::Clock;

/// Files in memory.
struct Files(BTreeMap<PathBuf, String>);

impl FileReader for Files {
    fn read(&self, path: &Path) -> Result<Vec<u8>, String> {
        self.0
            .get(path)
            .map(|t| t.as_bytes().to_vec())
            .ok_or_else(|| "No such file or directory".to_string())
    }
}

const TREE: &str = "blackboard: { q: [1] }\ntree:\n  sequence:\n    - wait: { name: pause, seconds: 0.02 }\n    - pop_front: { name: done, queue: $q, value: $x }\n";

fn load(test: &str) -> Result<LoadedTest, LoadFailure> {
    let files = Files(BTreeMap::from([(
        PathBuf::from("t/tree.yaml"),
        TREE.to_string(),
    )]));
    load_test_with(
        Path::new("t/x.test.yaml"),
        Some(test),
        &Registry::<Clock>::new(),
        &files,
    )
}

fn errors(test: &str) -> Vec<String> {
    match load(test) {
        Ok(_) => Vec::new(),
        Err(f) => f.diagnostics.iter().map(Diagnostic::short).collect(),
    }
}

#[test]
fn reads_every_field_of_a_case() {
    let t = load(
        "tree: tree.yaml\ncases:\n  - name: all\n    blackboard: { n: 2 }\n    mocks:\n      pause: [running, success]\n      done: { status: success, set: { value: 1 } }\n    max_ticks: 50\n    world: sim\n    expect:\n      status: success\n      ticks: { max: 5 }\n      ticked: { pause: 2 }\n      halted: [done]\n      blackboard: { n: 2 }\n      trace: [\"pause: running\"]\n",
    )
    .unwrap_or_else(|f| panic!("{f}"));
    assert_eq!(t.file.tree, PathBuf::from("t/tree.yaml"));
    let case = &t.file.cases[0];
    assert_eq!(case.blackboard["n"], Value::Int(2));
    assert_eq!(case.mocks[0].script, vec![Status::Running, Status::Success]);
    assert_eq!(case.mocks[1].set["value"], Value::Int(1));
    assert_eq!((case.max_ticks, case.world_sim), (Some(50), true));
    assert_eq!(case.expect.ticks, Some(TickBound::AtMost(5)));
    assert_eq!(case.expect.ticked["pause"], 2);
    assert_eq!(case.expect.halted, vec!["done".to_string()]);
    assert_eq!(
        case.expect.trace.as_deref(),
        Some(&["pause: running".to_string()][..])
    );
    assert_eq!(case.expect_targets[0].1.line, 13);
}

#[test]
fn runs_cases_through_the_harness() {
    let t = load("tree: tree.yaml\ncases:\n  - name: waits two ticks\n    expect: { status: success, ticks: 3, ticked: { done: 1 } }\n  - name: wrong\n    expect: { ticks: 1 }\n").unwrap_or_else(|f| panic!("{f}"));
    let reports = t.run(&Registry::<Clock>::new(), Clock::new);
    assert!(reports[0].passed(), "{:?}", reports[0].mismatches);
    assert_eq!(reports[1].mismatches.len(), 1);
    assert_eq!(
        reports[1].mismatches[0].to_string(),
        "ticks: expected 1, got 3"
    );
}

#[test]
fn reports_errors_with_their_places() {
    assert_eq!(
        errors("tree: tree.yaml\ncases:\n  - name: a\n    mocks: { pase: succes }\n    expect: { ticks: { most: 3 }, statu: success }\n"),
        vec![
            "4:20: expected a status; found the string `succes`",
            "5:22: `ticks` is a number, `{ max: N }` or `{ min: N }`; found a map",
            "5:35: unknown key `statu` in `expect`",
        ]
    );
    assert_eq!(
        errors("tree: tree.yaml\ncases:\n  - name: a\n    mocks: { pase: success }\n    expect: { halted: [don] }\n"),
        vec![
            "4:14: mock `pase` matches no node of the tree",
            "5:24: expectation for `don` matches no node of the tree",
        ]
    );
    assert_eq!(
        errors("tree: gone.yaml\ncases: []\n"),
        vec!["2:8: `cases` must be a non-empty list of cases"]
    );
    let missing_tree = load("tree: gone.yaml\ncases:\n  - name: a\n").unwrap_err();
    assert_eq!(
        missing_tree.diagnostics[0].short(),
        "1:7: the tree under test does not load"
    );
}

#[test]
fn a_mock_setting_a_port_its_node_does_not_write_is_refused_where_it_is_named() {
    assert_eq!(
        errors("tree: tree.yaml\ncases:\n  - name: a\n    mocks:\n      done: { status: success, set: { valeu: 1 } }\n      pause: { status: success, set: { seconds: 1 } }\n"),
        vec![
            "5:39: mock `done` sets `valeu`, which is not an output port of `done` (pop_front)",
            "6:40: mock `pause` sets `seconds`, which is not an output port of `pause` (wait)",
        ]
    );
}
