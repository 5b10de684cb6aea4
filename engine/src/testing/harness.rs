//! The tree-test harness: builds a tree with mocks and blackboard overrides, ticks it at
//! 100 Hz (0.01 s a tick) until the root completes or `max_ticks` is reached, and checks the
//! expectations of a case, reporting every mismatch with expected and actual values.

use std::collections::BTreeMap;
use std::fmt;
use std::sync::{Arc, Mutex, MutexGuard};

use crate::def::{Span, TreeDef};
use crate::node::Action;
use crate::observer::{Observer, Transition};
use crate::registry::Registry;
use crate::runner::{RunOutcome, Runner, Stop};
use crate::status::Status;
use crate::testing::mock::ScriptedMock;
use crate::testing::spec::{CaseSpec, Expect, MockSpec, TickBound};
use crate::tree::Tree;
use crate::value::Value;
use crate::world::World;

/// Root ticks allowed when a case does not say (`max_ticks`).
pub const DEFAULT_MAX_TICKS: u64 = 1000;

/// Float tolerance of blackboard expectations: |actual − expected| ≤ 1e-6 · max(1, |expected|).
const RELATIVE_TOLERANCE: f64 = 1e-6;

fn lock<T>(m: &Mutex<T>) -> MutexGuard<'_, T> {
    m.lock().unwrap_or_else(|poisoned| poisoned.into_inner())
}

/// One expectation that did not hold.
#[derive(Clone, Debug, PartialEq)]
pub struct Mismatch {
    /// What was checked: `status`, `ticks`, `ticked roll`, `blackboard deviation`, …
    pub what: String,
    /// The expected value, as text.
    pub expected: String,
    /// What the run gave, as text.
    pub actual: String,
    /// Where the expectation is written, when known.
    pub span: Option<Span>,
}

impl fmt::Display for Mismatch {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "{}: expected {}, got {}",
            self.what, self.expected, self.actual
        )
    }
}

fn mismatch(
    what: impl Into<String>,
    expected: impl fmt::Display,
    actual: impl fmt::Display,
) -> Mismatch {
    Mismatch {
        what: what.into(),
        expected: expected.to_string(),
        actual: actual.to_string(),
        span: None,
    }
}

#[derive(Default)]
struct CheckState {
    statuses: Vec<Status>,
    sizes: Vec<usize>,
    ids: Vec<String>,
    violations: Vec<String>,
}

/// Checks the halting invariants from the transitions a tree reports: every transition
/// starts from the status the node had (so a node is never halted twice, and a halt is only
/// reported for a running node), a node that stops running has no running descendant, and
/// nothing is left Running once the root has finished.
pub struct HaltChecker {
    state: Arc<Mutex<CheckState>>,
}

struct HaltObserver {
    state: Arc<Mutex<CheckState>>,
}

impl Observer for HaltObserver {
    fn on_transition(&mut self, t: &Transition<'_>) {
        let mut state = lock(&self.state);
        let state = &mut *state;
        let Some(&known) = state.statuses.get(t.index) else {
            state.violations.push(format!(
                "transition of unknown node #{} `{}`",
                t.index, t.node
            ));
            return;
        };
        if known != t.previous {
            state.violations.push(format!(
                "`{}` went {} -> {} at t={} s, but it was {known}",
                t.node, t.previous, t.status, t.time
            ));
        }
        state.statuses[t.index] = t.status;
        if t.status != Status::Running {
            let end = t.index + state.sizes[t.index];
            for d in t.index + 1..end {
                if state.statuses[d] == Status::Running {
                    state.violations.push(format!(
                        "`{}` became {} at t={} s while its descendant `{}` was still running",
                        t.node, t.status, t.time, state.ids[d]
                    ));
                }
            }
        }
    }
}

impl HaltChecker {
    /// Installs the checker's observer on `tree` (before its first tick).
    pub fn attach<W>(tree: &mut Tree<W>) -> HaltChecker {
        let state = CheckState {
            statuses: tree.nodes().map(|n| n.status).collect(),
            sizes: tree.nodes().map(|n| n.size).collect(),
            ids: tree.nodes().map(|n| n.id.to_string()).collect(),
            violations: Vec::new(),
        };
        let state = Arc::new(Mutex::new(state));
        tree.add_observer(Box::new(HaltObserver {
            state: Arc::clone(&state),
        }));
        HaltChecker { state }
    }

    /// Every violation seen so far, plus nodes left Running if the root is not running and
    /// nodes whose status differs from what their transitions said.
    pub fn violations<W>(&self, tree: &Tree<W>) -> Vec<String> {
        let state = lock(&self.state);
        let mut violations = state.violations.clone();
        let finished = tree.status() != Status::Running;
        for n in tree.nodes() {
            if finished && n.status == Status::Running {
                violations.push(format!("`{}` left running after the tree finished", n.id));
            }
            if state.statuses.get(n.index) != Some(&n.status) {
                violations.push(format!(
                    "`{}` is {} but its transitions said otherwise",
                    n.id, n.status
                ));
            }
        }
        violations
    }
}

#[derive(Default)]
struct TraceState {
    entries: Vec<String>,
}

struct TraceRecorder {
    state: Arc<Mutex<TraceState>>,
}

impl Observer for TraceRecorder {
    fn on_transition(&mut self, t: &Transition<'_>) {
        if t.status != Status::Idle {
            lock(&self.state)
                .entries
                .push(format!("{}: {}", t.node, t.status));
        }
    }
}

/// A finished harness run.
pub struct Run<W> {
    /// The tree as it finished, to look at its nodes and blackboard.
    pub tree: Tree<W>,
    /// How the run ended.
    pub outcome: RunOutcome,
    /// Transitions in order as `"id: status"`, transitions back to Idle left out.
    pub trace: Vec<String>,
    /// Halting-invariant violations (see [`HaltChecker`]); empty when the core is right.
    pub violations: Vec<String>,
    max_ticks: u64,
}

impl<W> Run<W> {
    /// Ticks received by the nodes whose id or name is `target`, or else by every node of
    /// kind `target`; `None` when neither matches a node.
    pub fn ticked(&self, target: &str) -> Option<u64> {
        self.sum(target, |n| n.ticks)
    }

    /// Halts received, matched as in [`Run::ticked`].
    pub fn halted(&self, target: &str) -> Option<u64> {
        self.sum(target, |n| n.halts)
    }

    fn sum(&self, target: &str, f: impl Fn(&crate::NodeView<'_>) -> u64) -> Option<u64> {
        let by_id: Vec<_> = self.tree.nodes_matching(target).collect();
        let nodes: Vec<_> = if by_id.is_empty() {
            self.tree.nodes().filter(|n| n.kind == target).collect()
        } else {
            by_id
        };
        (!nodes.is_empty()).then(|| nodes.iter().map(&f).sum())
    }

    /// Every expectation of `expect` that does not hold, plus a mismatch when the root did
    /// not finish within `max_ticks` and one per halting-invariant violation.
    pub fn check(&self, expect: &Expect) -> Vec<Mismatch> {
        let mut out = Vec::new();
        if self.outcome.stop != Stop::Completed {
            out.push(mismatch(
                "result",
                format!("success or failure within {} ticks", self.max_ticks),
                self.outcome.reason.as_deref().unwrap_or("no result"),
            ));
        }
        if let Some(status) = expect.status {
            if self.outcome.status != status {
                let actual = match (&self.outcome.status, &self.outcome.reason) {
                    (Status::Failure, Some(reason)) => format!("failure ({reason})"),
                    (s, _) => s.to_string(),
                };
                out.push(mismatch("status", status, actual));
            }
        }
        if let Some(bound) = expect.ticks {
            let ticks = self.outcome.ticks;
            let (ok, expected) = match bound {
                TickBound::Exactly(n) => (ticks == n, format!("{n}")),
                TickBound::AtMost(n) => (ticks <= n, format!("at most {n}")),
                TickBound::AtLeast(n) => (ticks >= n, format!("at least {n}")),
            };
            if !ok {
                out.push(mismatch("ticks", expected, ticks));
            }
        }
        for (target, &expected) in &expect.ticked {
            match self.ticked(target) {
                Some(actual) if actual == expected => {}
                Some(actual) => out.push(mismatch(format!("ticked {target}"), expected, actual)),
                None => out.push(mismatch(
                    format!("ticked {target}"),
                    expected,
                    "no node or kind of that name in the tree",
                )),
            }
        }
        for target in &expect.halted {
            match self.halted(target) {
                Some(n) if n > 0 => {}
                Some(_) => out.push(mismatch(
                    format!("halted {target}"),
                    "at least one halt",
                    "never halted",
                )),
                None => out.push(mismatch(
                    format!("halted {target}"),
                    "at least one halt",
                    "no node or kind of that name in the tree",
                )),
            }
        }
        for (key, expected) in &expect.blackboard {
            match self.tree.blackboard().get(key) {
                Some(actual) if approx_eq(actual, expected) => {}
                Some(actual) => out.push(mismatch(format!("blackboard {key}"), expected, actual)),
                None => out.push(mismatch(
                    format!("blackboard {key}"),
                    expected,
                    "never written",
                )),
            }
        }
        if let Some(trace) = &expect.trace {
            if let Some(missing) = first_missing_in_order(trace, &self.trace) {
                out.push(mismatch(
                    "trace",
                    format!(
                        "[{}] in this order (`{missing}` not found after the previous ones)",
                        trace.join(", ")
                    ),
                    format!("[{}]", self.trace.join(", ")),
                ));
            }
        }
        for violation in &self.violations {
            out.push(mismatch("halting invariant", "none violated", violation));
        }
        out
    }
}

/// The expected trace must appear in the recorded one in order, other transitions between
/// its entries allowed (a trace lists the transitions a case is about, not all of them).
fn first_missing_in_order<'a>(expected: &'a [String], actual: &[String]) -> Option<&'a str> {
    let mut rest = actual.iter();
    expected
        .iter()
        .find(|e| !rest.any(|a| a == *e))
        .map(String::as_str)
}

/// Values equal up to `RELATIVE_TOLERANCE` (10⁻⁶) on every number they contain.
pub fn approx_eq(actual: &Value, expected: &Value) -> bool {
    let close = |a: f64, b: f64| (a - b).abs() <= RELATIVE_TOLERANCE * b.abs().max(1.0);
    match (actual, expected) {
        (Value::Int(a), Value::Int(b)) => a == b,
        (a, b) if a.as_f64().is_some() && b.as_f64().is_some() => close(
            a.as_f64().unwrap_or(f64::NAN),
            b.as_f64().unwrap_or(f64::NAN),
        ),
        (Value::Vector3(a), b) | (b, Value::Vector3(a)) => {
            match b.coerce(crate::ValueType::Vector3) {
                Some(Value::Vector3(b)) => a.iter().zip(b.iter()).all(|(x, y)| close(*x, *y)),
                _ => false,
            }
        }
        (Value::Pose(a), b) | (b, Value::Pose(a)) => match b.coerce(crate::ValueType::Pose) {
            Some(Value::Pose(b)) => a
                .position
                .iter()
                .chain(a.orientation.iter())
                .zip(b.position.iter().chain(b.orientation.iter()))
                .all(|(x, y)| close(*x, *y)),
            _ => false,
        },
        (Value::List(a), Value::List(b)) => {
            a.len() == b.len() && a.iter().zip(b).all(|(x, y)| approx_eq(x, y))
        }
        (Value::Map(a), Value::Map(b)) => {
            a.len() == b.len()
                && a.iter()
                    .zip(b)
                    .all(|((ka, va), (kb, vb))| ka == kb && approx_eq(va, vb))
        }
        (a, b) => a == b,
    }
}

/// Runs one tree under test; configure with the setters, then [`Harness::run`].
pub struct Harness<'r, W> {
    def: TreeDef,
    registry: &'r Registry<W>,
    mocks: Vec<MockSpec>,
    max_ticks: u64,
    world_sim: bool,
}

impl<'r, W: World + 'static> Harness<'r, W> {
    /// A harness for `def` built with `registry`'s nodes, no mocks, at most
    /// [`DEFAULT_MAX_TICKS`] root ticks.
    pub fn new(def: &TreeDef, registry: &'r Registry<W>) -> Self {
        Harness {
            def: def.clone(),
            registry,
            mocks: Vec::new(),
            max_ticks: DEFAULT_MAX_TICKS,
            world_sim: false,
        }
    }

    /// Replaces the node named `target` (or every node of kind `target`) by a script.
    #[must_use]
    pub fn mock(self, target: &str, script: &[Status]) -> Self {
        let span = self.def.root.span.clone();
        self.mock_spec(MockSpec {
            target: target.to_string(),
            span,
            script: script.to_vec(),
            set: BTreeMap::new(),
            set_spans: BTreeMap::new(),
            reason: None,
        })
    }

    /// Adds a mock as a test file declares it (with outputs to set).
    #[must_use]
    pub fn mock_spec(mut self, mock: MockSpec) -> Self {
        self.mocks.push(mock);
        self
    }

    /// Overrides an initial blackboard entry.
    #[must_use]
    pub fn entry(mut self, key: &str, value: impl Into<Value>) -> Self {
        self.def.blackboard.insert(key.to_string(), value.into());
        self
    }

    /// Root ticks allowed before the run stops (default [`DEFAULT_MAX_TICKS`]).
    #[must_use]
    pub fn max_ticks(mut self, max_ticks: u64) -> Self {
        self.max_ticks = max_ticks;
        self
    }

    /// Allows unmocked nodes that need the robot or camera (the world provides them).
    #[must_use]
    pub fn world_sim(mut self, world_sim: bool) -> Self {
        self.world_sim = world_sim;
        self
    }

    /// Builds the tree and runs it on `world`. `Err` is a case that cannot start: build
    /// errors, or a node that needs a capability the case does not provide.
    pub fn run(&self, world: &mut W) -> Result<Run<W>, String> {
        let mocks = &self.mocks;
        let mut overrides = |id: &str, def: &crate::NodeDef| -> Option<Box<dyn Action<W>>> {
            let by_name = mocks
                .iter()
                .find(|m| m.target == id || def.name.as_deref() == Some(m.target.as_str()));
            let mock = by_name.or_else(|| mocks.iter().find(|m| m.target == def.kind))?;
            Some(Box::new(
                ScriptedMock::new(mock.script.clone(), mock.set.clone())
                    .failing_with(mock.reason.clone()),
            ))
        };
        let mut tree =
            Tree::build_with(&self.def, self.registry, &mut overrides).map_err(|errors| {
                errors
                    .iter()
                    .map(ToString::to_string)
                    .collect::<Vec<_>>()
                    .join("\n")
            })?;
        if !self.world_sim {
            let unmet: Vec<String> = tree
                .nodes()
                .filter(|n| !n.mocked)
                .filter_map(|n| {
                    let needs = &self.registry.spec(n.kind)?.needs;
                    (!needs.is_empty()).then(|| {
                        let needs: Vec<_> = needs
                            .iter()
                            .map(|c| format!("{c:?}").to_lowercase())
                            .collect();
                        format!(
                            "node `{}` ({}) needs the {}",
                            n.id,
                            n.kind,
                            needs.join(" and ")
                        )
                    })
                })
                .collect();
            if !unmet.is_empty() {
                return Err(format!(
                    "{}; mock them or run the case with `world: sim`",
                    unmet.join(", ")
                ));
            }
        }
        let checker = HaltChecker::attach(&mut tree);
        let trace = Arc::new(Mutex::new(TraceState::default()));
        tree.add_observer(Box::new(TraceRecorder {
            state: Arc::clone(&trace),
        }));
        let outcome = Runner::new()
            .max_ticks(self.max_ticks)
            .run(&mut tree, world);
        let violations = checker.violations(&tree);
        let trace = std::mem::take(&mut lock(&trace).entries);
        Ok(Run {
            tree,
            outcome,
            trace,
            violations,
            max_ticks: self.max_ticks,
        })
    }
}

/// The result of one case.
#[derive(Clone, Debug, PartialEq)]
pub struct CaseReport {
    /// The case's name.
    pub name: String,
    /// Where the case is declared.
    pub span: Span,
    /// Empty when the case passed.
    pub mismatches: Vec<Mismatch>,
    /// The root's final status (`None` when the case could not start).
    pub status: Option<Status>,
    /// Root ticks performed (0 when the case could not start).
    pub ticks: u64,
    /// Status transitions in order, as [`Run::trace`].
    pub trace: Vec<String>,
}

impl CaseReport {
    /// Whether every expectation held.
    pub fn passed(&self) -> bool {
        self.mismatches.is_empty()
    }
}

/// Runs one case of a tree test on `world` (a [`crate::Clock`] for logic-only cases).
pub fn run_case<W: World + 'static>(
    tree: &TreeDef,
    registry: &Registry<W>,
    case: &CaseSpec,
    world: &mut W,
) -> CaseReport {
    let mut harness = Harness::new(tree, registry)
        .max_ticks(case.max_ticks.unwrap_or(DEFAULT_MAX_TICKS))
        .world_sim(case.world_sim);
    for (key, value) in &case.blackboard {
        harness = harness.entry(key, value.clone());
    }
    for mock in &case.mocks {
        harness = harness.mock_spec(mock.clone());
    }
    match harness.run(world) {
        Err(message) => CaseReport {
            name: case.name.clone(),
            span: case.span.clone(),
            mismatches: vec![Mismatch {
                what: "setup".into(),
                expected: "a tree that can run in this case".into(),
                actual: message,
                span: Some(case.span.clone()),
            }],
            status: None,
            ticks: 0,
            trace: Vec::new(),
        },
        Ok(run) => {
            let mut mismatches = run.check(&case.expect);
            for m in &mut mismatches {
                let target = m.what.split_once(' ').map(|(_, t)| t);
                m.span = case
                    .expect_targets
                    .iter()
                    .find(|(name, _)| Some(name.as_str()) == target)
                    .map(|(_, span)| span.clone())
                    .or_else(|| Some(case.span.clone()));
            }
            CaseReport {
                name: case.name.clone(),
                span: case.span.clone(),
                mismatches,
                status: Some(run.outcome.status),
                ticks: run.outcome.ticks,
                trace: run.trace,
            }
        }
    }
}
