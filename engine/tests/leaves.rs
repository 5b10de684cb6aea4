//! Logic leaves and the typed blackboard: waits, writes, expression checks, subtree scopes.

mod common;

use std::sync::{Arc, Mutex};

use common::{registry, run, ticked};
use sous_engine::testing::{node, tree};
use sous_engine::Status::{Failure as F, Success as S};
use sous_engine::{
    Action, BlackboardWrite, Category, Clock, NodeSpec, Observer, PortDirection, Status,
    TickContext, Tree, Value,
};

#[test]
fn wait_runs_for_its_duration_of_simulation_time() {
    let (reg, _) = registry();
    let r = run(&tree(node("wait").param("seconds", 0.05)), &reg, 100);
    assert_eq!((r.outcome.status, r.outcome.ticks), (S, 6));
    let r = run(&tree(node("wait").param("seconds", 0)), &reg, 100);
    assert_eq!((r.outcome.status, r.outcome.ticks), (S, 1));
    let r = run(&tree(node("wait").param("seconds", -1.0)), &reg, 100);
    assert_eq!(r.outcome.status, F);
}

#[test]
fn always_nodes_return_their_status_at_once() {
    let (reg, _) = registry();
    assert_eq!(
        run(&tree(node("always_success")), &reg, 5).outcome.status,
        S
    );
    assert_eq!(
        run(&tree(node("always_failure")), &reg, 5).outcome.status,
        F
    );
}

#[test]
fn always_failure_given_a_reason_fails_with_it_over_an_older_one() {
    let (reg, _) = registry();
    // The strokes are spent: the run says so, not the last check a loop made on its way
    // (in the slicing mission, an inverted `slipping` check's "not_yet").
    let t = tree(
        node("sequence").children([
            node("fallback").children([
                node("check").name("slipping").param("expr", "missing > 1"),
                node("always_success"),
            ]),
            node("always_failure")
                .name("not_through")
                .param("reason", "ten strokes and not through"),
        ]),
    );
    let r = run(&t, &reg, 5);
    assert_eq!(r.outcome.status, F);
    assert_eq!(
        r.outcome.reason.as_deref(),
        Some("not_through: ten strokes and not through")
    );
    // The reason may come from the blackboard.
    let t = tree(node("always_failure").reference("reason", "why")).entry("why", "full: no room");
    let reason = run(&t, &reg, 5).outcome.reason.unwrap();
    assert!(reason.ends_with(": full: no room"), "{reason}");
}

#[test]
fn set_blackboard_and_check_share_entries() {
    let (reg, _) = registry();
    let t = tree(
        node("sequence").children([
            node("set_blackboard").param("key", "x").param("value", 3.5),
            node("set_blackboard")
                .param("key", "y")
                .reference("value", "x"),
            node("check").param("expr", "x > 3.0 && y == x && passes < 40"),
        ]),
    )
    .entry("passes", 2i64);
    let r = run(&t, &reg, 10);
    assert_eq!((r.outcome.status, r.outcome.ticks), (S, 1));
    assert_eq!(r.tree.blackboard().get("y"), Some(&Value::Float(3.5)));
}

#[test]
fn check_reads_fields_and_fails_on_false_or_unwritten_entries() {
    let (reg, _) = registry();
    let t = tree(node("check").param("expr", "stroke.start.z < 0.05")).entry(
        "stroke",
        Value::Map([("start".to_string(), Value::Vector3([0.4, 0.0, 0.02]))].into()),
    );
    assert_eq!(run(&t, &reg, 5).outcome.status, S);
    let t = tree(node("check").param("expr", "deviation < 0.01")).entry("deviation", 0.2);
    let r = run(&t, &reg, 5);
    assert_eq!(
        (r.outcome.status, r.outcome.reason.as_deref()),
        (F, Some("tree/check: false"))
    );
    let r = run(&tree(node("check").param("expr", "missing > 1")), &reg, 5);
    assert_eq!(r.outcome.status, F);
    assert!(r
        .outcome
        .reason
        .unwrap()
        .contains("`missing` was never written"));
    let r = run(&tree(node("check").param("expr", "1 + 2")), &reg, 5);
    assert!(r.outcome.reason.unwrap().contains("not true or false"));
}

#[test]
fn a_check_syntax_error_is_a_build_error() {
    let (reg, _) = registry();
    let def = tree(node("sequence").child(node("check").param("expr", "x > (1"))).build();
    let errors = Tree::build(&def, &reg).err().unwrap();
    assert_eq!(errors.len(), 1);
    assert!(
        errors[0]
            .message
            .contains("cannot parse expression `x > (1`"),
        "{}",
        errors[0]
    );
}

#[test]
fn an_entry_keeps_its_type_and_a_mismatched_write_fails_the_node() {
    let (reg, _) = registry();
    let t = tree(
        node("set_blackboard")
            .param("key", "x")
            .param("value", "text"),
    )
    .entry("x", 1.0);
    let r = run(&t, &reg, 5);
    assert_eq!(r.outcome.status, F);
    assert!(r.outcome.reason.unwrap().contains("holds float"));
    assert_eq!(r.tree.blackboard().get("x"), Some(&Value::Float(1.0)));
    // An int written to a float entry is widened, not refused.
    let t = tree(
        node("set_blackboard")
            .param("key", "x")
            .param("value", 2i64),
    )
    .entry("x", 1.0);
    let r = run(&t, &reg, 5);
    assert_eq!(r.tree.blackboard().get("x"), Some(&Value::Float(2.0)));
}

#[test]
fn an_action_port_write_of_the_wrong_type_fails_it_with_the_reason() {
    let (reg, _) = registry();
    let t = tree(
        node("probe")
            .name("p")
            .param("value", "not a number")
            .reference("out", "n"),
    )
    .entry("n", 1i64);
    let r = run(&t, &reg, 5);
    assert_eq!(r.outcome.status, F);
    let reason = r.outcome.reason.unwrap();
    assert!(
        reason.starts_with("p: ") && reason.contains("expects int"),
        "{reason}"
    );
}

#[test]
fn a_literal_bound_to_an_output_port_is_a_build_error() {
    let (reg, _) = registry();
    let def = tree(node("probe").param("out", 3i64)).build();
    let errors = Tree::build(&def, &reg).err().unwrap();
    assert!(
        errors[0].message
            == "port `out` of `probe` is an output port and needs a blackboard reference; found the number `3`",
        "{}",
        errors[0]
    );
    let def = tree(node("probe").param("nope", 3i64)).build();
    let errors = Tree::build(&def, &reg).err().unwrap();
    assert!(
        errors[0].message == "unknown port `nope` of `probe`",
        "{}",
        errors[0]
    );
}

#[derive(Default)]
struct Writes(Arc<Mutex<Vec<String>>>);

impl Observer for Writes {
    fn on_blackboard_write(&mut self, w: &BlackboardWrite<'_>) {
        self.0
            .lock()
            .unwrap()
            .push(format!("{}|{}={}@{}", w.scope, w.key, w.value, w.time));
    }
}

#[test]
fn subtrees_get_their_own_scope_with_remapped_ports() {
    let (reg, _) = registry();
    let def = tree(
        node("sequence").children([
            node("set_blackboard")
                .param("key", "s")
                .param("value", 2i64),
            node("subtree")
                .name("twice")
                .param("tree", "double")
                .reference("n", "s")
                .reference("result", "r"),
        ]),
    )
    .subtree(
        "double",
        &[("n", PortDirection::In), ("result", PortDirection::Out)],
        node("sequence").children([
            node("set_blackboard")
                .param("key", "local")
                .param("value", true),
            node("check").param("expr", "n == 2 && local"),
            node("set_blackboard")
                .param("key", "result")
                .reference("value", "n"),
        ]),
    )
    .build();
    let mut t = Tree::build(&def, &reg).unwrap();
    let seen = Arc::new(Mutex::new(Vec::new()));
    t.add_observer(Box::new(Writes(Arc::clone(&seen))));
    let mut clock = sous_engine::Clock::new();
    assert_eq!(t.tick(&mut clock, 0.0), S);
    let bb = t.blackboard();
    assert_eq!(bb.get("r"), Some(&Value::Int(2)));
    assert_eq!(bb.get("local"), None);
    assert_eq!(bb.get_in("twice", "local"), Some(&Value::Bool(true)));
    assert_eq!(
        *seen.lock().unwrap(),
        vec!["|s=2@0", "twice|local=true@0", "|r=2@0"]
    );
    // Unnamed nodes inside a subtree are addressed below the subtree node's id.
    assert!(t.node("twice/double/sequence").is_some());
}

#[test]
fn a_subtree_that_includes_itself_is_a_build_error() {
    let (reg, _) = registry();
    let def = tree(node("subtree").param("tree", "loop"))
        .subtree(
            "loop",
            &[],
            node("sequence").child(node("subtree").param("tree", "loop")),
        )
        .build();
    let errors = Tree::build(&def, &reg).err().unwrap();
    assert!(
        errors
            .iter()
            .any(|e| e.message == "recursive subtree: loop → loop"),
        "{errors:?}"
    );
}

#[test]
fn the_same_subtree_twice_keeps_separate_scopes() {
    let (reg, _) = registry();
    let def = tree(
        node("sequence").children([
            node("subtree")
                .name("first")
                .param("tree", "count")
                .reference("out", "a"),
            node("subtree")
                .name("second")
                .param("tree", "count")
                .reference("out", "b"),
        ]),
    )
    .subtree(
        "count",
        &[("out", PortDirection::Out)],
        node("probe")
            .name("inner")
            .param("value", 5i64)
            .reference("out", "out"),
    )
    .build();
    let r = sous_engine::testing::Harness::new(&def, &reg)
        .run(&mut sous_engine::Clock::new())
        .unwrap();
    assert_eq!(r.outcome.status, S);
    assert_eq!(r.tree.blackboard().get("a"), Some(&Value::Int(5)));
    assert_eq!(r.tree.blackboard().get("b"), Some(&Value::Int(5)));
    assert_eq!(ticked(&r, "inner"), 2);
}

#[test]
fn a_subtree_cannot_write_its_input_ports() {
    let (reg, _) = registry();
    let def = tree(
        node("subtree")
            .param("tree", "inner")
            .reference("target", "t"),
    )
    .entry("t", 1.0)
    .subtree(
        "inner",
        &[("target", PortDirection::In)],
        node("sequence").children([
            node("set_blackboard")
                .param("key", "target")
                .param("value", 2.0),
            node("probe").param("value", 3.0).reference("out", "target"),
        ]),
    )
    .build();
    let errors = Tree::build(&def, &reg).err().unwrap();
    assert_eq!(errors.len(), 2, "{errors:?}");
    for e in &errors {
        assert!(
            e.message
                .contains("`target` is an input port of this subtree"),
            "{e}"
        );
    }
}

#[test]
fn a_check_sees_every_change_of_the_entries_it_names() {
    let (reg, probes) = registry();
    let def = tree(node("reactive_sequence").children([
        node("check").name("gap_ok").param("expr", "gap < 0.002"),
        node("probe").name("cut").param("running", -1i64),
    ]))
    .entry("gap", 0.001)
    .build();
    let mut t = Tree::build(&def, &reg).unwrap();
    let mut clock = sous_engine::Clock::new();
    for i in 0..3 {
        assert_eq!(
            t.tick(&mut clock, i as f64 * 0.01),
            sous_engine::Status::Running
        );
    }
    t.set_blackboard("gap", 0.003.into(), 0.03).unwrap();
    assert_eq!(t.tick(&mut clock, 0.04), F);
    assert_eq!(common::calls(&probes, "cut").halted, 1);
    t.set_blackboard("gap", 0.0015.into(), 0.04).unwrap();
    assert_eq!(t.tick(&mut clock, 0.05), sous_engine::Status::Running);
    assert_eq!(t.node("gap_ok").unwrap().ticks, 5);
}

/// Answers `Running` from every call: a failure when registered as a condition.
struct Runs;

impl Action<Clock> for Runs {
    fn on_start(&mut self, _: &mut TickContext<'_, Clock>) -> Status {
        Status::Running
    }
}

/// Answers `Idle` from a tick, which fails the node.
struct Idles;

impl Action<Clock> for Idles {
    fn on_start(&mut self, _: &mut TickContext<'_, Clock>) -> Status {
        Status::Idle
    }
}

#[test]
fn a_running_condition_and_an_idle_answer_fail_the_node_with_a_reason() {
    let (mut reg, _) = registry();
    reg.register_action(
        NodeSpec::new("runs", Category::Condition, "a condition that runs"),
        |_| Ok(Box::new(Runs)),
    )
    .unwrap();
    reg.register_action(
        NodeSpec::new("idles", Category::Action, "answers idle"),
        |_| Ok(Box::new(Idles)),
    )
    .unwrap();
    // Unobserved (no harness), inside a reactive composite that forgets what lets it go on.
    for (kind, reason) in [
        ("runs", "conditions must answer at once"),
        ("idles", "returned idle"),
    ] {
        for composite in ["reactive_sequence", "sequence"] {
            let def = tree(node(composite).children([node("probe"), node(kind).name("n")])).build();
            let mut t = Tree::build(&def, &reg).unwrap();
            assert_eq!(t.tick(&mut Clock::new(), 0.0), F, "{kind} in {composite}");
            let failure = t.failure().unwrap();
            assert_eq!(failure.node, "n");
            assert!(failure.reason.contains(reason), "{}", failure.reason);
            assert!(t.nodes().all(|n| n.status == Status::Idle || n.index == 0));
        }
    }
}

#[test]
fn a_run_ends_with_the_reason_of_its_latest_leaf_failure_even_one_without_a_reason() {
    let (reg, _) = registry();
    // A handled failure with a reason, then a condition that comes out false: the run says
    // the condition, not the older reason.
    let t = tree(node("sequence").children([
        node("fallback").children([
            node("check").param("expr", "missing > 1"),
            node("always_success"),
        ]),
        node("check").name("in_band").param("expr", "x < 1"),
    ]))
    .entry("x", 2.0);
    let r = run(&t, &reg, 5);
    assert_eq!(r.outcome.reason.as_deref(), Some("in_band: false"));
    // A caught failure re-raised by `always_failure` (an action, not a condition): its reason.
    let t = tree(node("sequence").children([
        node("fallback").children([
            node("check").name("probe").param("expr", "missing > 1"),
            node("always_success"),
        ]),
        node("always_failure"),
    ]));
    let reason = run(&t, &reg, 5).outcome.reason.unwrap();
    assert!(reason.starts_with("probe: "), "{reason}");
    // A false condition, then a failure with a reason: the reason.
    let t = tree(node("fallback").children([
        node("check").name("first").param("expr", "x < 1"),
        node("check").name("second").param("expr", "missing > 1"),
    ]))
    .entry("x", 2.0);
    let reason = run(&t, &reg, 5).outcome.reason.unwrap();
    assert!(
        reason.starts_with("second: ") && reason.contains("`missing` was never written"),
        "{reason}"
    );
}
