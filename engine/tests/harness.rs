//! The tree-test harness: mocks by name and kind, outputs written through the mocked node's
//! ports, capability checks, and mismatch reports with expected and actual values.

mod common;

use std::collections::BTreeMap;
use std::sync::Arc;

use common::registry;
use sous_engine::testing::spec::{CaseSpec, Expect, MockSpec, TickBound};
use sous_engine::testing::{node, run_case, tree};
use sous_engine::Status::{Failure as F, Running as R, Success as S};
use sous_engine::{Clock, Span, Value};

fn span() -> Span {
    Span {
        file: Arc::from("t.yaml"),
        line: 3,
        column: 5,
    }
}

fn case(mocks: Vec<MockSpec>, expect: Expect) -> CaseSpec {
    CaseSpec {
        name: "case".into(),
        span: span(),
        blackboard: BTreeMap::new(),
        mocks,
        max_ticks: None,
        world_sim: false,
        expect,
        expect_targets: Vec::new(),
    }
}

fn mock(target: &str, script: &[sous_engine::Status]) -> MockSpec {
    MockSpec {
        target: target.into(),
        span: span(),
        script: script.to_vec(),
        set: BTreeMap::new(),
        set_spans: BTreeMap::new(),
        reason: None,
    }
}

/// The shape of the dough mission: roll until the dough is within tolerance.
fn mission() -> sous_engine::TreeDef {
    tree(
        node("sequence").children([
            node("probe").name("approach"),
            node("repeat_until_success")
                .param("max_attempts", 40i64)
                .child(
                    node("fallback").children([
                        node("check")
                            .name("done")
                            .param("expr", "deviation < tolerance"),
                        node("sequence").children([
                            node("roll").name("plan").reference("stroke", "stroke"),
                            node("roll"),
                            node("always_failure"),
                        ]),
                    ]),
                ),
        ]),
    )
    .entry("tolerance", 0.05)
    .entry("deviation", 0.0)
    .build()
}

#[test]
fn a_passing_case_reports_no_mismatch() {
    let (reg, _) = registry();
    let mut set = BTreeMap::new();
    set.insert(
        "stroke".to_string(),
        Value::List(vec![0.4.into(), 0.0.into(), 0.02.into()]),
    );
    let mut c = case(
        vec![
            MockSpec {
                set,
                ..mock("plan", &[S])
            },
            mock("roll", &[R, S]),
            mock("approach", &[R, S]),
        ],
        Expect {
            status: Some(S),
            ticks: Some(TickBound::Exactly(5)),
            ticked: [
                ("done".to_string(), 3),
                ("roll".to_string(), 5),
                ("plan".to_string(), 2),
            ]
            .into(),
            blackboard: [("stroke".to_string(), Value::Vector3([0.4, 0.0, 0.02000001]))].into(),
            trace: Some(vec![
                "approach: running".into(),
                "approach: success".into(),
                "done: success".into(),
            ]),
            ..Expect::default()
        },
    );
    // Rolling twice makes the dough round: `done` fails on its first two ticks.
    c.mocks.push(mock("done", &[F, F, S]));
    let report = run_case(&mission(), &reg, &c, &mut Clock::new());
    assert_eq!(report.mismatches, vec![], "trace: {:?}", report.trace);
    assert_eq!((report.status, report.ticks), (Some(S), 5));
}

#[test]
fn every_failed_expectation_is_reported_with_expected_and_actual() {
    let (reg, _) = registry();
    let c = case(
        vec![mock("approach", &[S]), mock("roll", &[S])],
        Expect {
            status: Some(F),
            ticks: Some(TickBound::AtMost(0)),
            ticked: [("roll".to_string(), 5), ("nothing".to_string(), 1)].into(),
            halted: vec!["approach".into()],
            blackboard: [("deviation".to_string(), Value::Float(0.5))].into(),
            trace: Some(vec!["done: failure".into()]),
        },
    );
    let report = run_case(&mission(), &reg, &c, &mut Clock::new());
    let got: Vec<_> = report.mismatches.iter().map(|m| m.to_string()).collect();
    assert_eq!(
        got,
        vec![
            "status: expected failure, got success",
            "ticks: expected at most 0, got 1",
            "ticked nothing: expected 1, got no node or kind of that name in the tree",
            "ticked roll: expected 5, got 0",
            "halted approach: expected at least one halt, got never halted",
            "blackboard deviation: expected 0.5, got 0",
            "trace: expected [done: failure] in this order (`done: failure` not found after the previous ones), got [approach: success, done: success, tree/sequence[1]/repeat_until_success/fallback: success, tree/sequence[1]/repeat_until_success: success, tree/sequence: success]",
        ]
    );
}

#[test]
fn exceeding_max_ticks_fails_the_case() {
    let (reg, _) = registry();
    let mut c = case(
        vec![mock("approach", &[R]), mock("roll", &[S])],
        Expect::default(),
    );
    c.max_ticks = Some(30);
    let report = run_case(&mission(), &reg, &c, &mut Clock::new());
    assert_eq!(report.ticks, 30);
    assert_eq!(report.mismatches.len(), 1);
    assert_eq!(report.mismatches[0].actual, "no result after 30 ticks");
}

#[test]
fn an_unmocked_node_needing_the_robot_fails_before_running() {
    let (reg, _) = registry();
    let c = case(vec![mock("approach", &[S])], Expect::default());
    let mut mission = mission();
    mission.blackboard.insert("deviation".into(), 1.0.into());
    let report = run_case(&mission, &reg, &c, &mut Clock::new());
    assert_eq!(report.status, None);
    assert_eq!(report.mismatches.len(), 1);
    assert!(
        report.mismatches[0]
            .actual
            .starts_with("node `plan` (roll) needs the robot, node `tree/sequence[1]/repeat_until_success/fallback[1]/sequence[1]/roll` (roll) needs the robot; mock them"),
        "{}",
        report.mismatches[0].actual
    );
    let mut sim = c.clone();
    sim.world_sim = true;
    let report = run_case(&mission, &reg, &sim, &mut Clock::new());
    assert!(report.status.is_some());
}

#[test]
fn a_script_position_carries_across_restarts() {
    let (reg, _) = registry();
    let t = tree(
        node("repeat")
            .param("count", 3i64)
            .child(node("sequence").children([node("probe").name("p"), node("always_success")])),
    )
    .build();
    let c = case(
        vec![mock("p", &[S, R, S, F])],
        Expect {
            status: Some(F),
            ticks: Some(TickBound::Exactly(2)),
            ticked: [("p".to_string(), 4)].into(),
            ..Expect::default()
        },
    );
    let report = run_case(&t, &reg, &c, &mut Clock::new());
    assert_eq!(report.mismatches, vec![]);
}
