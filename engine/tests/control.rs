//! Control nodes against BehaviorTree.CPP v4 semantics, with tick and halt counts.

mod common;

use common::{calls, halted, registry, run, run_mocked, ticked};
use sous_engine::testing::{node, tree, HaltChecker};
use sous_engine::Status::{Failure as F, Running as R, Success as S};
use sous_engine::{Clock, Tree, Value};

fn probe(name: &str) -> sous_engine::testing::NodeBuilder {
    node("probe").name(name)
}

#[test]
fn sequence_resumes_the_running_child_without_reticking_earlier_ones() {
    let (reg, probes) = registry();
    let t = tree(node("sequence").children([
        probe("a"),
        probe("b").param("running", 2i64),
        probe("c"),
    ]));
    let r = run(&t, &reg, 100);
    assert_eq!((r.outcome.status, r.outcome.ticks), (S, 3));
    assert_eq!(
        (ticked(&r, "a"), ticked(&r, "b"), ticked(&r, "c")),
        (1, 3, 1)
    );
    assert_eq!(calls(&probes, "b").running, 2);
}

#[test]
fn sequence_starts_over_after_a_failure() {
    let (reg, _) = registry();
    let t = tree(
        node("retry")
            .param("attempts", 2i64)
            .child(node("sequence").children([probe("a"), probe("b").param("result", "failure")])),
    );
    let r = run(&t, &reg, 100);
    assert_eq!((r.outcome.status, r.outcome.ticks), (F, 1));
    assert_eq!((ticked(&r, "a"), ticked(&r, "b")), (2, 2));
}

#[test]
fn sequence_with_memory_does_not_retick_succeeded_children_after_a_failure() {
    let (reg, _) = registry();
    let t = tree(
        node("retry")
            .param("attempts", 3i64)
            .child(node("sequence_with_memory").children([probe("a"), probe("b")])),
    );
    let r = run_mocked(&t, &reg, &[("b", &[F, F, S])], 100);
    assert_eq!((r.outcome.status, r.outcome.ticks), (S, 1));
    assert_eq!((ticked(&r, "a"), ticked(&r, "b")), (1, 3));
}

#[test]
fn reactive_sequence_halts_the_running_child_when_a_condition_fails() {
    let (reg, probes) = registry();
    let t = tree(
        node("reactive_sequence").children([probe("guard"), probe("act").param("running", -1i64)]),
    );
    let r = run_mocked(&t, &reg, &[("guard", &[S, S, F])], 100);
    assert_eq!((r.outcome.status, r.outcome.ticks), (F, 3));
    assert_eq!(ticked(&r, "guard"), 3);
    assert_eq!(ticked(&r, "act"), 2);
    assert_eq!(halted(&r, "act"), 1);
    let act = calls(&probes, "act");
    assert_eq!((act.start, act.running, act.halted), (1, 1, 1));
}

#[test]
fn plain_sequence_does_not_recheck_a_condition_that_succeeded() {
    let (reg, _) = registry();
    let t = tree(node("sequence").children([probe("guard"), probe("act").param("running", 2i64)]));
    let r = run_mocked(&t, &reg, &[("guard", &[S, F])], 100);
    assert_eq!((r.outcome.status, r.outcome.ticks), (S, 3));
    assert_eq!((ticked(&r, "guard"), ticked(&r, "act")), (1, 3));
}

#[test]
fn fallback_keeps_its_place_and_succeeds_on_the_first_success() {
    let (reg, _) = registry();
    let t = tree(node("fallback").children([
        probe("a").param("result", "failure"),
        probe("b").param("running", 1i64),
        probe("c"),
    ]));
    let r = run(&t, &reg, 100);
    assert_eq!((r.outcome.status, r.outcome.ticks), (S, 2));
    assert_eq!(
        (ticked(&r, "a"), ticked(&r, "b"), ticked(&r, "c")),
        (1, 2, 0)
    );
}

#[test]
fn fallback_fails_when_every_child_failed() {
    let (reg, _) = registry();
    let t = tree(node("fallback").children([
        probe("a").param("result", "failure"),
        probe("b").param("result", "failure"),
    ]));
    let r = run(&t, &reg, 100);
    assert_eq!((r.outcome.status, r.outcome.ticks), (F, 1));
    assert_eq!((ticked(&r, "a"), ticked(&r, "b")), (1, 1));
}

#[test]
fn reactive_fallback_halts_the_running_child_when_an_earlier_one_succeeds() {
    let (reg, probes) = registry();
    let t = tree(
        node("reactive_fallback").children([probe("done"), probe("work").param("running", -1i64)]),
    );
    let r = run_mocked(&t, &reg, &[("done", &[F, F, S])], 100);
    assert_eq!((r.outcome.status, r.outcome.ticks), (S, 3));
    assert_eq!((ticked(&r, "done"), ticked(&r, "work")), (3, 2));
    assert_eq!(calls(&probes, "work").halted, 1);
}

#[test]
fn parallel_succeeds_at_the_success_threshold_and_halts_the_rest() {
    let (reg, probes) = registry();
    let t = tree(node("parallel").param("success_count", 2i64).children([
        probe("a").param("running", 1i64),
        probe("b").param("running", 2i64),
        probe("c").param("running", -1i64),
    ]));
    let r = run(&t, &reg, 100);
    assert_eq!((r.outcome.status, r.outcome.ticks), (S, 3));
    // Completed children are not re-ticked; the decision on tick 3 comes before `c`.
    assert_eq!(
        (ticked(&r, "a"), ticked(&r, "b"), ticked(&r, "c")),
        (2, 3, 2)
    );
    assert_eq!(calls(&probes, "c").halted, 1);
    assert_eq!(calls(&probes, "b").halted, 0);
}

#[test]
fn parallel_runs_every_child_again_in_a_new_activation() {
    // The parallel knows a completed child by the child's status: every child must be back
    // to Idle (and ticked again) when it starts over, observed or not.
    let (reg, probes) = registry();
    let t = tree(
        node("repeat")
            .param("count", 2i64)
            .child(node("parallel").children([probe("a"), probe("b").param("running", 1i64)])),
    );
    let r = run(&t, &reg, 100);
    // The repeat starts the second round in the tick the first one succeeds.
    assert_eq!((r.outcome.status, r.outcome.ticks), (S, 3));
    assert_eq!((ticked(&r, "a"), ticked(&r, "b")), (2, 4));
    let mut tree = Tree::build(&t.build(), &reg).unwrap();
    let statuses: Vec<_> = (0..3)
        .map(|tick| tree.tick(&mut Clock::new(), tick as f64 * 0.01))
        .collect();
    assert_eq!(statuses, [R, R, S]);
    assert_eq!(calls(&probes, "a").start, 4);
}

#[test]
fn parallel_fails_at_the_failure_threshold() {
    let (reg, probes) = registry();
    let t = tree(
        node("parallel")
            .param("success_count", 1i64)
            .param("failure_count", 2i64)
            .children([
                probe("f1").param("result", "failure"),
                probe("f2")
                    .param("running", 1i64)
                    .param("result", "failure"),
                probe("c").param("running", -1i64),
            ]),
    );
    let r = run(&t, &reg, 100);
    assert_eq!((r.outcome.status, r.outcome.ticks), (F, 2));
    assert_eq!(
        (ticked(&r, "f1"), ticked(&r, "f2"), ticked(&r, "c")),
        (1, 2, 1)
    );
    assert_eq!(calls(&probes, "c").halted, 1);
}

#[test]
fn parallel_requiring_all_fails_as_soon_as_success_is_impossible() {
    let (reg, _) = registry();
    let t = tree(node("parallel").children([
        probe("a").param("result", "failure"),
        probe("b").param("running", -1i64),
    ]));
    let r = run(&t, &reg, 100);
    assert_eq!((r.outcome.status, r.outcome.ticks), (F, 1));
    assert_eq!((ticked(&r, "a"), ticked(&r, "b")), (1, 0));
}

#[test]
fn parallel_with_a_threshold_above_its_children_fails_with_a_reason() {
    let (reg, _) = registry();
    let t = tree(
        node("parallel")
            .param("success_count", 3i64)
            .children([probe("a"), probe("b")]),
    );
    let r = run(&t, &reg, 100);
    assert_eq!(r.outcome.status, F);
    assert!(r
        .outcome
        .reason
        .as_deref()
        .unwrap_or("")
        .contains("success_count 3"));
    assert_eq!(ticked(&r, "a"), 0);
}

#[test]
fn if_then_else_waits_for_the_condition_and_does_not_recheck_it() {
    let (reg, _) = registry();
    let t = tree(node("if_then_else").children([
        probe("cond"),
        probe("then").param("running", 1i64),
        probe("else"),
    ]));
    let r = run_mocked(&t, &reg, &[("cond", &[R, S, F])], 100);
    assert_eq!((r.outcome.status, r.outcome.ticks), (S, 3));
    assert_eq!(
        (ticked(&r, "cond"), ticked(&r, "then"), ticked(&r, "else")),
        (2, 2, 0)
    );

    let t = tree(node("if_then_else").children([probe("cond"), probe("then")]));
    let r = run_mocked(&t, &reg, &[("cond", &[F])], 100);
    assert_eq!((r.outcome.status, r.outcome.ticks), (F, 1));
    assert_eq!(ticked(&r, "then"), 0);

    let t = tree(
        node("if_then_else").children([
            probe("cond"),
            probe("then"),
            probe("else")
                .param("running", 1i64)
                .param("result", "failure"),
        ]),
    );
    let r = run_mocked(&t, &reg, &[("cond", &[F, S])], 100);
    assert_eq!((r.outcome.status, r.outcome.ticks), (F, 2));
    assert_eq!(
        (ticked(&r, "cond"), ticked(&r, "else"), ticked(&r, "then")),
        (1, 2, 0)
    );
}

#[test]
fn while_do_else_rechecks_every_tick_and_halts_the_other_branch() {
    let (reg, probes) = registry();
    let t = tree(node("while_do_else").children([
        probe("cond"),
        probe("do").param("running", -1i64),
        probe("else"),
    ]));
    let r = run_mocked(&t, &reg, &[("cond", &[S, S, F])], 100);
    assert_eq!((r.outcome.status, r.outcome.ticks), (S, 3));
    assert_eq!(
        (ticked(&r, "cond"), ticked(&r, "do"), ticked(&r, "else")),
        (3, 2, 1)
    );
    assert_eq!(calls(&probes, "do").halted, 1);

    let t = tree(node("while_do_else").children([probe("cond"), probe("do")]));
    let r = run_mocked(&t, &reg, &[("cond", &[F])], 100);
    assert_eq!((r.outcome.status, ticked(&r, "do")), (F, 0));
}

#[test]
fn switch_ticks_the_matching_case_or_the_default() {
    let (reg, _) = registry();
    let switch = || {
        node("switch")
            .reference("variable", "mode")
            .param("cases", Value::List(vec!["cut".into(), "roll".into()]))
            .children([probe("cut"), probe("roll"), probe("other")])
    };
    let r = run(&tree(switch()).entry("mode", "roll"), &reg, 10);
    assert_eq!(r.outcome.status, S);
    assert_eq!(
        (ticked(&r, "cut"), ticked(&r, "roll"), ticked(&r, "other")),
        (0, 1, 0)
    );

    let r = run(&tree(switch()), &reg, 10);
    assert_eq!(
        (ticked(&r, "cut"), ticked(&r, "roll"), ticked(&r, "other")),
        (0, 0, 1)
    );

    let numeric = node("switch")
        .reference("variable", "n")
        .param("cases", Value::List(vec![Value::Int(1), Value::Int(2)]))
        .children([probe("one"), probe("two"), probe("none")]);
    let r = run(&tree(numeric).entry("n", 2.0), &reg, 10);
    assert_eq!(
        (ticked(&r, "one"), ticked(&r, "two"), ticked(&r, "none")),
        (0, 1, 0)
    );
}

#[test]
fn switch_halts_the_running_case_when_the_variable_changes() {
    let (reg, probes) = registry();
    let def = tree(
        node("switch")
            .reference("variable", "mode")
            .param("cases", Value::List(vec!["a".into()]))
            .children([probe("a").param("running", -1i64), probe("fallback_case")]),
    )
    .entry("mode", "a")
    .build();
    let mut t: Tree<Clock> = Tree::build(&def, &reg).unwrap();
    let checker = HaltChecker::attach(&mut t);
    let mut clock = Clock::new();
    assert_eq!(t.tick(&mut clock, 0.0), R);
    assert_eq!(t.tick(&mut clock, 0.01), R);
    t.set_blackboard("mode", "b".into(), 0.01).unwrap();
    assert_eq!(t.tick(&mut clock, 0.02), S);
    assert_eq!(calls(&probes, "a").halted, 1);
    assert_eq!(calls(&probes, "fallback_case").start, 1);
    assert_eq!(checker.violations(&t), Vec::<String>::new());
}

#[test]
fn control_nodes_check_their_number_of_children() {
    let (reg, _) = registry();
    for (kind, n) in [("sequence", 0), ("if_then_else", 1), ("while_do_else", 4)] {
        let def = tree(node(kind).children((0..n).map(|i| probe(&format!("p{i}"))))).build();
        let errors = Tree::build(&def, &reg).err().unwrap_or_default();
        assert_eq!(errors.len(), 1, "{kind} with {n} children");
        assert!(errors[0].message.contains("child"), "{}", errors[0].message);
    }
    let def = tree(
        node("switch")
            .reference("variable", "m")
            .param("cases", Value::List(vec![Value::Int(1)]))
            .children([probe("only")]),
    )
    .build();
    let errors = Tree::build(&def, &reg).err().unwrap_or_default();
    assert!(
        errors[0].message.contains("1 cases need 2 children"),
        "{}",
        errors[0].message
    );
}

/// Watches transitions without acting on them, to make a tree observed.
struct Listen;

impl sous_engine::Observer for Listen {}

#[test]
fn reactive_composites_leave_the_same_states_observed_or_not() {
    // An observed reactive composite resets its completed children in BT.CPP's order, once a
    // later child runs; an unobserved one may reset them sooner. After every tick, both must
    // agree on every node's status, ticks and halts.
    let (reg, _) = registry();
    let def = tree(
        node("parallel").children([
            node("reactive_sequence").children([
                probe("a"),
                node("sequence").children([probe("b"), probe("c")]),
                node("precondition")
                    .param("if", "false")
                    .param("else", "skipped")
                    .child(probe("skipped")),
                node("reactive_fallback").children([
                    probe("d").param("result", "failure"),
                    probe("e").param("running", 2i64),
                ]),
                probe("f").param("running", 3i64),
            ]),
            node("reactive_fallback").children([
                probe("g").param("result", "failure"),
                node("inverter").child(probe("h")),
                probe("i").param("running", 1i64),
            ]),
        ]),
    )
    .build();
    let mut quiet: Tree<Clock> = Tree::build(&def, &reg).unwrap();
    let mut watched: Tree<Clock> = Tree::build(&def, &reg).unwrap();
    watched.add_observer(Box::new(Listen));
    let state =
        |t: &Tree<Clock>| -> Vec<_> { t.nodes().map(|n| (n.status, n.ticks, n.halts)).collect() };
    let (mut c1, mut c2) = (Clock::new(), Clock::new());
    for step in 0..12 {
        let time = step as f64 * 0.01;
        assert_eq!(quiet.tick(&mut c1, time), watched.tick(&mut c2, time));
        assert_eq!(state(&quiet), state(&watched), "after tick {step}");
    }
    assert!(quiet.nodes().any(|n| n.halts > 0));
}
