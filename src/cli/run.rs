//! `sous run FILE [--scene S] [--seed N] [--out DIR] [--frames all|strokes|none]`: runs a mission on the simulated cell and
//! writes its outputs (telemetry, trace, plots, frames, report, summary) to the out dir
//! (default `out/<tree name>`), on failure as on success; prints a progress line as it runs.
//! What the report measures and checks is the tree's `report:` section: this file knows no
//! mission.
//!
//! SIGINT or SIGTERM stops the run at the next tick ([`super::interrupt`]): the tree is halted, the
//! outputs are written with the status `interrupted`, and `sous` exits 130 or 143. A second
//! signal exits at once.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::time::Instant;

use sous::view::ViewServer;
use sous_engine::yaml::report::{MetricDef, ProgressItem, ReportDef};
use sous_engine::yaml::{Diagnostic, LoadFailure};
use sous_engine::{yaml, Runner, Status, Stop, Tree, Value};
use sous_report::figures::{
    force_position_plot, outline_plot, slice_thickness_plot, step_progress_plot, StepHistory,
};
use sous_report::plots::{EventMarker, TargetCircle};
use sous_report::tree_map::tree_map;
use sous_report::{
    ExistingRun, Metric, Progress, ProgressThrottle, RunOutputs, RunResult, RunStatus,
    TelemetrySample,
};
use sous_sim::Cell;

use sous_sim::scene::ArmIntegrator;

use super::dough_truth::{self, Outline};
pub use super::frames::Frames;
use super::measures::{self, RunRecord};
use super::{check, food_truth, interrupt, CliResult, Outcome};
use sous::registry::{registry, world_with, SceneOverrides, World};

#[derive(clap::Args)]
pub struct Args {
    /// The mission's tree file.
    pub file: PathBuf,
    /// The scene to run in, instead of the one the tree names.
    #[arg(long)]
    pub scene: Option<PathBuf>,
    /// Seed of the world's random numbers, instead of the scene's (same seed, same trace).
    #[arg(long)]
    pub seed: Option<u64>,
    /// Set a blackboard entry the tree declares, for this run only (repeatable): `--set
    /// target_diameter=0.26`. The value is YAML of the entry's type; an undeclared key is an
    /// error.
    #[arg(long, value_name = "KEY=VALUE")]
    pub set: Vec<String>,
    /// Where to write the run's files (default: out/<tree name>); an earlier run there is
    /// replaced.
    #[arg(long, short)]
    pub out: Option<PathBuf>,
    /// Which camera frames to save in frames/, as <t_ms>_<node>_raw.png and _annotated.png:
    /// `strokes` those taken while the arm holds still (the looks between motions, which see
    /// what the last one did), `all` also those taken during a motion (watching the board
    /// while cutting), `none` no folder. A frame is saved once however many nodes look at it
    /// in one tick, named after the last of them.
    #[arg(long, value_enum, default_value_t)]
    pub frames: Frames,
    /// What integrates the arm, instead of the scene's `arm.integrator`: `rapier` (Rapier's
    /// multibody, the default) or `chain` (the sim's own chain dynamics, validated against
    /// Rapier's and about twice as fast a mission; its traces differ from `rapier`'s).
    #[arg(long, value_enum)]
    pub integrator: Option<Integrator>,
    /// Stop the run after this many seconds of simulation time.
    #[arg(long, default_value_t = 3600.0)]
    pub max_seconds: f64,
    /// Print no progress line.
    #[arg(long)]
    pub quiet: bool,
    /// Inject faults: `random` adds five, drawn from the seed between 5 s and
    /// --fault-window (dropped or blank frames, a hidden marker, F/T bias or spike, a reflex
    /// stop, a shaken board), to the scene's own `faults:`; the schedule is written to
    /// `faults.json`.
    #[arg(long, value_parser = ["random"])]
    pub faults: Option<String>,
    /// The end of the span random faults are drawn in, s of simulated time: about the
    /// mission's length (the slicing mission takes ≈ 200 s, the dough mission ≈ 900 s).
    #[arg(long, default_value_t = 150.0, requires = "faults")]
    pub fault_window: f64,
    /// Serve the viewer while the mission runs (the page of `sous view`, updated live); the
    /// run's results are the same with it or without.
    #[arg(long)]
    pub view: bool,
    /// With --view: where the viewer listens.
    #[command(flatten)]
    pub serve: super::view::Serve,
}

/// `--integrator`: the scene's [`ArmIntegrator`] as a command-line value.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum Integrator {
    /// Rapier's multibody.
    Rapier,
    /// The sim's own chain dynamics.
    Chain,
}

impl Integrator {
    /// The value as written on the command line.
    pub fn name(self) -> &'static str {
        ArmIntegrator::from(self).name()
    }
}

impl From<Integrator> for ArmIntegrator {
    fn from(i: Integrator) -> ArmIntegrator {
        match i {
            Integrator::Rapier => ArmIntegrator::Rapier,
            Integrator::Chain => ArmIntegrator::Chain,
        }
    }
}

/// Simulation seconds between two progress lines.
const PROGRESS_PERIOD_S: f64 = 5.0;

pub fn run(args: &Args) -> CliResult {
    if args.serve.given() && !args.view {
        return Err(
            "--port and --bind say where the viewer listens: add --view to serve it".into(),
        );
    }
    let Some(done) = execute(args)? else {
        return Ok(Outcome::Failed);
    };
    let events: Vec<String> = done
        .events
        .iter()
        .map(|(label, n)| format!("{n} {label}{}", if *n == 1 { "" } else { "s" }))
        .collect();
    let events = if events.is_empty() {
        String::new()
    } else {
        format!(", {}", events.join(", "))
    };
    println!(
        "{}: {} after {:.2} s simulated in {:.1} s ({:.1}× real time, {} ticks{events}); outputs in {}",
        done.name,
        done.status.as_str(),
        done.sim_time_s,
        done.wall_time_s,
        done.realtime_factor(),
        done.ticks,
        done.out.display()
    );
    for (key, value) in &done.metrics {
        println!("  {key}: {value}");
    }
    if done.status == RunStatus::Success {
        Ok(Outcome::Ok)
    } else if done.status == RunStatus::Interrupted {
        // `main` turns the signal into the exit code.
        if let Some(reason) = &done.reason {
            eprintln!("{reason}: the run was stopped and its outputs written");
        }
        Ok(Outcome::Failed)
    } else {
        if let Some(reason) = &done.reason {
            eprintln!("error: the mission did not succeed: {reason}");
        }
        Ok(Outcome::Failed)
    }
}

/// A finished run, its outputs written.
pub struct Finished {
    pub name: String,
    /// The run's verdict: the tree's status and the report's checks.
    pub status: RunStatus,
    pub reason: Option<String>,
    pub sim_time_s: f64,
    pub wall_time_s: f64,
    pub ticks: u64,
    /// How often each event of `report.events` happened.
    pub events: Vec<(String, usize)>,
    pub out: PathBuf,
    /// Each metric's key and its value as the summary shows it.
    pub metrics: Vec<(String, String)>,
    /// What integrated the arm: the scene's choice or `--integrator`.
    pub integrator: ArmIntegrator,
}

impl Finished {
    /// Simulated seconds per wall second.
    pub fn realtime_factor(&self) -> f64 {
        self.sim_time_s / self.wall_time_s.max(1e-9)
    }
}

/// The report problems only the program that runs the tree can see (an unknown measure), as
/// diagnostics at their place in the file.
pub fn report_diagnostics(report: Option<&ReportDef>) -> Vec<Diagnostic> {
    report
        .map(|r| {
            r.metrics
                .iter()
                .filter_map(|m| {
                    measures::check(m)
                        .err()
                        .map(|e| Diagnostic::error(&m.span, e))
                })
                .collect()
        })
        .unwrap_or_default()
}

/// Runs the mission and writes its outputs; `None` when the tree does not load (its
/// diagnostics are on stderr).
pub fn execute(args: &Args) -> Result<Option<Finished>, Box<dyn std::error::Error>> {
    // Before anything slow: a signal during the loading stops the run at its first tick.
    interrupt::install()?;
    let registry = registry()?;
    let mut loaded = match yaml::load_file(&args.file, &registry) {
        Ok(loaded) => loaded,
        Err(failure) => {
            check::report(&args.file, &failure);
            return Ok(None);
        }
    };
    for assignment in &args.set {
        if let Err(e) = yaml::set::set_entry(&mut loaded.tree, assignment) {
            eprintln!("error: {}: {e}", args.file.display());
            return Ok(None);
        }
    }
    let mut tree = match Tree::build(&loaded.tree, &registry) {
        Ok(tree) => tree,
        Err(errors) => {
            check::report(&args.file, &yaml::build_failure(errors, loaded));
            return Ok(None);
        }
    };
    let problems = report_diagnostics(loaded.tree.report.as_ref());
    if !problems.is_empty() {
        check::report(
            &args.file,
            &LoadFailure {
                diagnostics: problems,
                sources: loaded.sources,
            },
        );
        return Ok(None);
    }
    let report = loaded.tree.report.clone().unwrap_or_default();
    let name = loaded.tree.name.clone().unwrap_or_else(|| stem(&args.file));
    // A missing or wrong scene is the user's input, like a wrong tree: exit 1, not 2.
    let Some(scene_file) = args.scene.clone().or_else(|| loaded.tree.scene.clone()) else {
        eprintln!(
            "error: {}: the tree names no `scene:`; pass one with --scene",
            args.file.display()
        );
        return Ok(None);
    };
    let overrides = SceneOverrides {
        seed: args.seed,
        random_faults: args.faults.as_ref().map(|_| args.fault_window),
        integrator: args.integrator.map(Into::into),
    };
    let mut cell = match world_with(&scene_file, &overrides) {
        Ok(cell) => cell,
        Err(e) => {
            eprintln!("error: {e}");
            return Ok(None);
        }
    };
    let seed = cell.scene().seed;
    let integrator = cell.scene().arm.integrator;
    let out = args
        .out
        .clone()
        .unwrap_or_else(|| Path::new("out").join(&name));
    let mut outputs = RunOutputs::create(&out, ExistingRun::Overwrite)?;
    if !cell.scene().faults.is_empty() {
        let path = out.join("faults.json");
        let text = serde_json::to_string_pretty(&cell.scene().faults)?;
        std::fs::write(&path, text + "\n").map_err(|e| format!("{}: {e}", path.display()))?;
    }
    outputs.write_tree_map(&tree_map(
        &name,
        args.file.display().to_string(),
        &tree,
        &loaded.tree,
        &loaded.sources,
    ))?;
    let viewer = if args.view {
        let server = ViewServer::start(&out, args.serve.bind(), args.serve.port())?;
        eprintln!("viewer at {}", server.url());
        Some(server)
    } else {
        None
    };
    cell.set_frame_log(args.frames.log(out.join(sous_report::FRAMES)));
    let (observer, trace) = outputs.trace()?.shared();
    tree.add_observer(Box::new(observer));
    let successes = EventSuccesses::watching(&report, &tree);
    tree.add_observer(Box::new(successes.clone()));
    let mut telemetry = outputs.telemetry(&[])?.keep_samples();

    let initial_volume = cell.dough().map(|d| d.volume());
    let mut watch = Watch::new(&report, &cell, tree.blackboard(), successes);
    let mut telemetry_error = None;
    let runner = Runner::new().max_seconds(args.max_seconds)?;
    let started = Instant::now();
    let interrupted = || interrupt::requested().map(|signal| format!("interrupted by {signal}"));
    let outcome = runner.run_until(&mut tree, &mut cell, interrupted, |tree, cell| {
        let (node, kind) = active_node(tree);
        let sp = cell.setpoint().pose.translation.vector;
        let sample =
            TelemetrySample::from_robot_state(cell.state(), [sp.x, sp.y, sp.z], &node, vec![]);
        if let Err(e) = telemetry.write(&sample) {
            telemetry_error.get_or_insert(e);
        }
        // Every tick: the telemetry's buffer holds well under a second of rows, and the
        // trace's would otherwise hold tens of seconds of events.
        trace.flush();
        watch.after_tick(&report, cell, tree.blackboard(), &kind);
        if !args.quiet && watch.throttle.due(cell.state().time) {
            eprintln!(
                "{}",
                watch.progress(&report, tree, cell.state().time, &node)
            );
        }
    });
    // The halts of a stopped run are in the trace too: finish it before anything can fail.
    let trace_result = trace.finish();
    cell.flush_frames()?;
    let wall = started.elapsed().as_secs_f64();
    trace_result?;
    if let Some(e) = telemetry_error {
        return Err(e.into());
    }
    let record = telemetry.finish()?;

    let markers: Vec<EventMarker> = report
        .events
        .iter()
        .flat_map(|e| {
            let times = watch.events.get(&e.label).cloned().unwrap_or_default();
            EventMarker::numbered(&e.label, &times)
        })
        .collect();
    outputs.save_plot(
        "force_position",
        &force_position_plot(&record.samples, &markers).render()?,
    )?;

    let run = RunRecord {
        cell: &cell,
        blackboard: tree.blackboard(),
        samples: &record.samples,
        max_force_n: record.max_force_n,
        initial_volume,
        events: &watch.events,
        first_dough: &watch.first_dough,
        running: &watch.running,
    };
    let mut metrics = Vec::new();
    let mut unmeasured = Vec::new();
    for def in &report.metrics {
        match measures::evaluate(def, &run) {
            Ok(m) => metrics.push(m),
            // A metric shown, not checked, that the run never reached (probes of a mission
            // stopped before them) is not a failed check.
            Err(e) if measures::is_check(def) => unmeasured.push(e),
            Err(_) => {}
        }
    }
    save_world_plots(
        &mut outputs,
        &cell,
        &watch,
        &metrics,
        &report,
        tree.blackboard(),
    )?;
    let details = world_details(&cell, &report, tree.blackboard());

    let (status, reason) = if outcome.stop == Stop::Interrupted {
        // The checks of a mission stopped halfway say nothing of it; the table still shows
        // them.
        (RunStatus::Interrupted, outcome.reason.clone())
    } else {
        verdict(
            outcome.status,
            outcome.reason.clone(),
            &metrics,
            &unmeasured,
        )
    };
    let report_file = outputs.finish(RunResult {
        status,
        reason: reason.clone(),
        tree: args.file.display().to_string(),
        scene: Some(scene_file.display().to_string()),
        seed,
        // Said whenever it is not Rapier's multibody, so a reader of a slicing report sees
        // the chain dynamics its scene chose; the reproduce command then repeats it.
        integrator: (args.integrator.is_some() || integrator != ArmIntegrator::Rapier)
            .then(|| integrator.name().to_string()),
        sim_time_s: outcome.time,
        wall_time_s: wall,
        metrics,
        details,
    })?;
    if let Some(viewer) = viewer {
        // The open pages read the end of the run and the report, then the server stops.
        viewer.finish(std::time::Duration::from_secs(3));
        if !args.quiet {
            eprintln!(
                "the viewer stopped with the run; `sous view {}` replays it",
                out.display()
            );
        }
    }

    Ok(Some(Finished {
        integrator,
        name,
        status,
        reason,
        sim_time_s: outcome.time,
        wall_time_s: wall,
        ticks: outcome.ticks,
        events: report
            .events
            .iter()
            .map(|e| {
                (
                    e.label.clone(),
                    watch.events.get(&e.label).map_or(0, Vec::len),
                )
            })
            .collect(),
        out,
        metrics: report_file
            .outcome
            .metrics
            .iter()
            .map(|m| (m.key.to_string(), m.display_value()))
            .collect(),
    }))
}

/// A run succeeds when its tree succeeded and every check the tree states holds: a tree that
/// returns SUCCESS with a slice 3 mm off did not do what was asked.
fn verdict(
    root: Status,
    reason: Option<String>,
    metrics: &[Metric],
    unmeasured: &[String],
) -> (RunStatus, Option<String>) {
    let failed: Vec<String> = metrics
        .iter()
        .filter(|m| m.passed() == Some(false))
        .map(|m| {
            format!(
                "{} {} (target {})",
                m.label,
                m.display_value(),
                m.display_target()
            )
        })
        .chain(unmeasured.iter().map(|e| format!("not measured: {e}")))
        .collect();
    let checks = (!failed.is_empty()).then(|| {
        format!(
            "{} of {} checks fail: {}",
            failed.len(),
            metrics.iter().filter(|m| m.passed().is_some()).count() + unmeasured.len(),
            failed.join("; ")
        )
    });
    match (root == Status::Success, checks) {
        (true, None) => (RunStatus::Success, None),
        (true, Some(c)) => (RunStatus::Failure, Some(c)),
        (false, c) => {
            let why = reason.unwrap_or_else(|| format!("the tree ended {root:?}"));
            (
                RunStatus::Failure,
                Some(match c {
                    Some(c) => format!("{why}\n{c}"),
                    None => why,
                }),
            )
        }
    }
}

/// Plots of what the scene held: the dough's outline after each event, the slices' thickness
/// against the target the report checks.
fn save_world_plots(
    outputs: &mut RunOutputs,
    cell: &Cell,
    watch: &Watch,
    metrics: &[Metric],
    report: &ReportDef,
    board: &sous_engine::Blackboard,
) -> Result<(), Box<dyn std::error::Error>> {
    if cell.dough().is_some() && !watch.outlines.is_empty() {
        let target = report
            .metrics
            .iter()
            .find(|m| m.measure == "dough.diameter")
            .and_then(|m| param_f64(m, "target_diameter", board));
        if let Some(target) = target {
            let outlines: Vec<Vec<[f64; 2]>> =
                watch.outlines.iter().map(|o| o.points.clone()).collect();
            let centre = watch.outlines.last().map_or([0.0; 2], |o| o.centroid);
            outputs.save_plot(
                "dough_outlines",
                &outline_plot(
                    &outlines,
                    TargetCircle {
                        center: centre,
                        radius: target / 2.0,
                    },
                )
                .render()?,
            )?;
        }
    }
    if watch.history.shape_error.len() > 1 {
        let criterion = |key: &str| {
            metrics
                .iter()
                .find(|m| m.key == key)
                .and_then(|m| m.criterion)
        };
        let bound = match criterion("shape_error") {
            Some(sous_report::Criterion::AtMost(b)) => Some(b),
            _ => None,
        };
        let band = match criterion("thickness_mean_m") {
            Some(sous_report::Criterion::Within { target, tolerance }) => Some((target, tolerance)),
            _ => None,
        };
        let step = report.events.first().map_or("step", |e| e.label.as_str());
        // A value the tree saw at step k's event was measured before that step: its
        // measurement of step k is the one the next step (or the end) found.
        let mut history = watch.history.clone();
        let seen = report.progress.iter().filter(|p| p.unit == "percent");
        for ((_, values), p) in history.seen.iter_mut().zip(seen) {
            values.remove(0);
            values.push(progress_value(p, board).unwrap_or(f64::NAN));
        }
        outputs.save_plot(
            "shape_thickness",
            &step_progress_plot(&history, step, bound, band).render()?,
        )?;
    }
    if let Some(food) = cell.food() {
        let slices = food_truth::slices(food);
        if !slices.thickness_m.is_empty() {
            let target = report
                .metrics
                .iter()
                .find(|d| d.measure == "slices.thickness_error")
                .and_then(|d| param_f64(d, "thickness", board));
            let tolerance = metrics
                .iter()
                .find(|m| m.key == "slice_thickness_error_max_m")
                .and_then(|m| match m.criterion {
                    Some(sous_report::Criterion::AtMost(t)) => Some(t),
                    _ => None,
                });
            let band = target.map(|t| (t, tolerance.unwrap_or(0.0)));
            outputs.save_plot(
                "slice_thickness",
                &slice_thickness_plot(&slices.thickness_m, band).render()?,
            )?;
        }
    }
    Ok(())
}

/// Per-slice results for `report.json` when the scene held food.
fn world_details(
    cell: &Cell,
    report: &ReportDef,
    board: &sous_engine::Blackboard,
) -> Vec<(String, serde_json::Value)> {
    // The safety layer's measure of a run: the contact's truth at 1 kHz, not the sensor's.
    let peak = (
        "peak_contact_force_n".to_string(),
        serde_json::json!((cell.peak_contact_force() * 1e3).round() / 1e3),
    );
    let Some(food) = cell.food() else {
        return vec![peak];
    };
    let target = report
        .metrics
        .iter()
        .filter(|m| m.measure.starts_with("slices."))
        .find(|m| m.params.contains_key("thickness"))
        .and_then(|m| param_f64(m, "thickness", board));
    let slices: Vec<serde_json::Value> = food_truth::slices(food)
        .thickness_m
        .iter()
        .enumerate()
        .map(|(i, t)| {
            let mut m = serde_json::Map::new();
            m.insert("index".into(), (i + 1).into());
            m.insert("thickness_m".into(), round_um(*t));
            if let Some(target) = target {
                m.insert("error_m".into(), round_um(t - target));
            }
            serde_json::Value::Object(m)
        })
        .collect();
    vec![
        peak,
        ("slices".to_string(), serde_json::Value::Array(slices)),
    ]
}

/// Metres to the micrometre: what a slice's thickness means, and stable text in the report.
fn round_um(x: f64) -> serde_json::Value {
    serde_json::Number::from_f64((x * 1e6).round() / 1e6)
        .map_or(serde_json::Value::Null, Into::into)
}

/// A metric's number parameter at the end of the run (`None` when unset or not a number).
fn param_f64(def: &MetricDef, name: &str, board: &sous_engine::Blackboard) -> Option<f64> {
    measures::param(def, board, name).ok().flatten()?.as_f64()
}

/// The successes of the nodes that `report.events` name, as the tree reports them: a node
/// that succeeds and is reset by its parent within one tick (the last child of a sequence
/// inside a `repeat`) is never seen succeeded between ticks.
#[derive(Clone, Default)]
struct EventSuccesses {
    /// Event number (into `report.events`) of each watched node index.
    watched: BTreeMap<usize, usize>,
    /// (event number, time) of each success since the last drain.
    seen: std::sync::Arc<std::sync::Mutex<Vec<(usize, f64)>>>,
}

impl EventSuccesses {
    fn watching(report: &ReportDef, tree: &Tree<World>) -> Self {
        let watched = report
            .events
            .iter()
            .enumerate()
            .flat_map(|(i, e)| tree.nodes_matching(&e.node).map(move |n| (n.index, i)))
            .collect();
        EventSuccesses {
            watched,
            seen: Default::default(),
        }
    }

    fn drain(&self) -> Vec<(usize, f64)> {
        self.seen
            .lock()
            .map(|mut v| std::mem::take(&mut *v))
            .unwrap_or_default()
    }
}

impl sous_engine::Observer for EventSuccesses {
    fn on_transition(&mut self, t: &sous_engine::Transition<'_>) {
        if t.status != Status::Success || t.previous == Status::Success {
            return;
        }
        if let Some(&event) = self.watched.get(&t.index) {
            if let Ok(mut seen) = self.seen.lock() {
                seen.push((event, t.time));
            }
        }
    }
}

/// What the run keeps an eye on between ticks: the events of `report.events` (and when), the
/// dough outline after each, and how long each node kind was the active one.
struct Watch {
    events: BTreeMap<String, Vec<f64>>,
    successes: EventSuccesses,
    outlines: Vec<Outline>,
    /// The dough as it was at the first event of each label (a probe's measure reads the
    /// sheet before any probe pressed it).
    first_dough: BTreeMap<String, sous_sim::dough::DoughSheet>,
    /// The dough after each step (the first event label), for the progress plot; the
    /// values the tree saw are those on the blackboard at each step's event.
    history: StepHistory,
    running: BTreeMap<String, f64>,
    last_t: f64,
    throttle: ProgressThrottle,
}

impl Watch {
    fn new(
        report: &ReportDef,
        cell: &Cell,
        board: &sous_engine::Blackboard,
        successes: EventSuccesses,
    ) -> Self {
        let mut watch = Watch {
            events: report
                .events
                .iter()
                .map(|e| (e.label.clone(), Vec::new()))
                .collect(),
            successes,
            outlines: cell
                .dough()
                .and_then(dough_truth::outline)
                .into_iter()
                .collect(),
            first_dough: BTreeMap::new(),
            history: StepHistory::default(),
            running: BTreeMap::new(),
            last_t: 0.0,
            throttle: ProgressThrottle::new(PROGRESS_PERIOD_S),
        };
        watch.record_step(report, cell, board);
        watch
    }

    fn after_tick(
        &mut self,
        report: &ReportDef,
        cell: &Cell,
        board: &sous_engine::Blackboard,
        kind: &str,
    ) {
        let t = cell.state().time;
        if !kind.is_empty() {
            *self.running.entry(kind.to_string()).or_insert(0.0) += t - self.last_t;
        }
        self.last_t = t;
        for (event, time) in self.successes.drain() {
            let label = &report.events[event].label;
            self.events.entry(label.clone()).or_default().push(time);
            if let Some(dough) = cell.dough() {
                self.outlines.extend(dough_truth::outline(dough));
                if !self.first_dough.contains_key(label) {
                    self.first_dough.insert(label.clone(), dough.clone());
                }
            }
            if event == 0 {
                self.record_step(report, cell, board);
            }
        }
    }

    /// The dough after a step (an event of the first label of `report.events`, or the start):
    /// the truth's shape error against the target the report checks, its thickness, and the
    /// ratios the tree's progress values show (the camera's shape error).
    fn record_step(&mut self, report: &ReportDef, cell: &Cell, board: &sous_engine::Blackboard) {
        let Some(dough) = cell.dough() else {
            return;
        };
        let target = report
            .metrics
            .iter()
            .find(|m| m.measure == "dough.shape_error")
            .and_then(|m| param_f64(m, "target_diameter", board))
            .unwrap_or(f64::NAN);
        let truth = dough_truth::measure(dough, target, None);
        let h = &mut self.history;
        h.shape_error.push(truth.shape_error);
        h.thickness_mean_m.push(truth.thickness_mean_m);
        h.thickness_std_m.push(truth.thickness_std_m);
        let seen = report.progress.iter().filter(|p| p.unit == "percent");
        for (k, p) in seen.enumerate() {
            if h.seen.len() <= k {
                h.seen.push((p.label.clone(), Vec::new()));
            }
            h.seen[k]
                .1
                .push(progress_value(p, board).unwrap_or(f64::NAN));
        }
    }

    fn progress(&self, report: &ReportDef, tree: &Tree<World>, t: f64, node: &str) -> String {
        let mut items: Vec<(String, String)> = report
            .events
            .iter()
            .map(|e| {
                let n = self.events.get(&e.label).map_or(0, Vec::len);
                (format!("{}s", e.label), Progress::count(n))
            })
            .collect();
        for p in &report.progress {
            items.push((
                p.label.clone(),
                Progress::value(progress_value(p, tree.blackboard()), &p.unit),
            ));
        }
        Progress { t, items, node }.line()
    }
}

/// A progress value of `report.progress` now, when the tree has written it as a number.
fn progress_value(p: &ProgressItem, board: &sous_engine::Blackboard) -> Option<f64> {
    let mut v = board.get(&p.key).cloned();
    for f in &p.fields {
        v = v.and_then(|v| v.field(f));
    }
    v.as_ref().and_then(Value::as_f64)
}

/// The deepest running node (a leaf, or the control node between two leaves) and its kind,
/// else empty strings.
fn active_node(tree: &Tree<World>) -> (String, String) {
    tree.nodes()
        .filter(|n| n.status == Status::Running)
        .last()
        .map_or_else(Default::default, |n| (n.id.to_string(), n.kind.to_string()))
}

fn stem(path: &Path) -> String {
    path.file_stem()
        .and_then(|s| s.to_str())
        .map(|s| s.trim_end_matches(".yaml").to_string())
        .unwrap_or_else(|| "tree".to_string())
}
