//! `sous run FILE [--scene S] [--seed N] [--out DIR]`: runs a mission on the simulated cell and
//! writes its outputs (telemetry, trace, plots, frames, report, summary) to the out dir
//! (default `out/<tree name>`), on failure as on success; prints a progress line as it runs.

use std::path::{Path, PathBuf};
use std::time::Instant;

use sous::report::figures::{force_position_plot, outline_plot};
use sous::report::plots::{EventMarker, TargetCircle};
use sous::report::{
    DoughTargets, ExistingRun, Progress, ProgressThrottle, RunOutputs, RunResult, RunStatus,
    TelemetrySample,
};
use sous_engine::{yaml, Runner, Status, Tree, Value};
use sous_sim::Cell;

use super::dough_truth::{self, Outline};
use super::{check, CliResult, Outcome};
use crate::registry::{registry, world, World};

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
    /// Where to write the run's files (default: out/<tree name>); an earlier run there is
    /// replaced.
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Stop the run after this many seconds of simulation time.
    #[arg(long, default_value_t = 3600.0)]
    pub max_seconds: f64,
    /// Print no progress line.
    #[arg(long)]
    pub quiet: bool,
}

/// Simulation seconds between two progress lines.
const PROGRESS_PERIOD_S: f64 = 5.0;

/// The node whose completion ends one rolling stroke (forward and back).
const STROKE_END: &str = "roll_back";

pub fn run(args: &Args) -> CliResult {
    let Some(done) = execute(args)? else {
        return Ok(Outcome::Failed);
    };
    println!(
        "{}: {} after {:.2} s simulated in {:.1} s ({:.1}× real time, {} ticks, {} strokes); outputs in {}",
        done.name,
        done.status,
        done.sim_time_s,
        done.wall_time_s,
        done.realtime_factor(),
        done.ticks,
        done.strokes,
        done.out.display()
    );
    for (key, value) in &done.metrics {
        println!("  {key}: {value}");
    }
    if done.status == Status::Success {
        Ok(Outcome::Ok)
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
    pub status: Status,
    pub reason: Option<String>,
    pub sim_time_s: f64,
    pub wall_time_s: f64,
    pub ticks: u64,
    pub strokes: u64,
    pub out: PathBuf,
    /// Each metric's key and its value as the summary shows it.
    pub metrics: Vec<(String, String)>,
}

impl Finished {
    /// Simulated seconds per wall second.
    pub fn realtime_factor(&self) -> f64 {
        self.sim_time_s / self.wall_time_s.max(1e-9)
    }
}

/// Runs the mission and writes its outputs; `None` when the tree does not load (its
/// diagnostics are on stderr).
pub fn execute(args: &Args) -> Result<Option<Finished>, Box<dyn std::error::Error>> {
    let registry = registry()?;
    let (mut tree, loaded) = match yaml::load_tree(&args.file, &registry) {
        Ok(t) => t,
        Err(failure) => {
            check::report(&args.file, &failure);
            return Ok(None);
        }
    };
    let name = loaded.tree.name.clone().unwrap_or_else(|| stem(&args.file));
    let Some(scene_file) = args.scene.clone().or_else(|| loaded.tree.scene.clone()) else {
        return Err(format!(
            "{}: the tree names no `scene:`; pass one with --scene",
            args.file.display()
        )
        .into());
    };
    let mut cell = world(&scene_file, args.seed)?;
    let seed = cell.scene().seed;
    let out = args
        .out
        .clone()
        .unwrap_or_else(|| Path::new("out").join(&name));
    let mut outputs = RunOutputs::create(&out, ExistingRun::Overwrite)?;
    cell.set_frame_dir(Some(out.join("frames")));
    let (observer, trace) = outputs.trace()?.shared();
    tree.add_observer(Box::new(observer));
    let mut telemetry = outputs.telemetry(&[])?.keep_samples();

    let target = blackboard_f64(&tree, "target_diameter");
    let initial_volume = cell.dough().map(|d| d.volume());
    let mut watch = Watch::new(&cell);
    let mut telemetry_error = None;
    let runner = Runner::new().max_seconds(args.max_seconds)?;
    let started = Instant::now();
    let outcome = runner.run_with(&mut tree, &mut cell, |tree, cell| {
        let node = active_node(tree);
        let sp = cell.setpoint().pose.translation.vector;
        let sample =
            TelemetrySample::from_robot_state(cell.state(), [sp.x, sp.y, sp.z], &node, vec![]);
        if let Err(e) = telemetry.write(&sample) {
            telemetry_error.get_or_insert(e);
        }
        watch.after_tick(tree, cell);
        if !args.quiet && watch.throttle.due(cell.state().time) {
            let line = Progress {
                t: cell.state().time,
                strokes: watch.strokes,
                deviation: watch.deviation,
                node: &node,
            }
            .line();
            eprintln!("{line}");
        }
    });
    sous_perception::flush_frames()?;
    let wall = started.elapsed().as_secs_f64();
    trace.finish()?;
    if let Some(e) = telemetry_error {
        return Err(e.into());
    }
    let record = telemetry.finish()?;

    let events: Vec<EventMarker> = watch
        .stroke_times
        .iter()
        .enumerate()
        .map(|(k, &t)| EventMarker {
            x: t,
            label: format!("stroke {}", k + 1),
        })
        .collect();
    outputs.save_plot(
        "force_position",
        &force_position_plot(&record.samples, &events).render()?,
    )?;
    let mut metrics = Vec::new();
    if let (Some(dough), Some(target)) = (cell.dough(), target) {
        let truth = dough_truth::measure(dough, target, initial_volume);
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
        let shape_tolerance = blackboard_f64(&tree, "tolerance").unwrap_or(0.05);
        let dough_metrics = truth.metrics(watch.strokes, record.max_force_n);
        metrics = dough_metrics.to_metrics(&DoughTargets {
            diameter_m: target,
            shape_tolerance,
            thickness_m: None,
            thickness_tolerance_m: None,
            thickness_std_max_m: Some(0.0003),
            max_strokes: None,
            volume_drift_max: Some(0.01),
            force_limit_n: Some(cell.scene().limits.contact_force),
        });
    }
    let report = outputs.finish(RunResult {
        status: RunStatus::of(outcome.status),
        reason: outcome.reason.clone(),
        tree: args.file.display().to_string(),
        scene: Some(scene_file.display().to_string()),
        seed,
        sim_time_s: outcome.time,
        wall_time_s: wall,
        metrics,
    })?;

    Ok(Some(Finished {
        name,
        status: outcome.status,
        reason: outcome.reason,
        sim_time_s: outcome.time,
        wall_time_s: wall,
        ticks: outcome.ticks,
        strokes: watch.strokes,
        out,
        metrics: report
            .outcome
            .metrics
            .iter()
            .map(|m| (m.key.to_string(), m.display_value()))
            .collect(),
    }))
}

/// What the run keeps an eye on between ticks: strokes done (and when), the dough outline
/// after each, and the last deviation vision measured.
struct Watch {
    strokes: u64,
    stroke_times: Vec<f64>,
    outlines: Vec<Outline>,
    deviation: Option<f64>,
    stroke_ending: bool,
    throttle: ProgressThrottle,
}

impl Watch {
    fn new(cell: &Cell) -> Self {
        Watch {
            strokes: 0,
            stroke_times: Vec::new(),
            outlines: cell
                .dough()
                .and_then(dough_truth::outline)
                .into_iter()
                .collect(),
            deviation: None,
            stroke_ending: false,
            throttle: ProgressThrottle::new(PROGRESS_PERIOD_S),
        }
    }

    fn after_tick(&mut self, tree: &Tree<World>, cell: &Cell) {
        let ended = tree
            .nodes_matching(STROKE_END)
            .any(|n| n.status == Status::Success);
        if ended && !self.stroke_ending {
            self.strokes += 1;
            self.stroke_times.push(cell.state().time);
            if let Some(o) = cell.dough().and_then(dough_truth::outline) {
                self.outlines.push(o);
            }
        }
        self.stroke_ending = ended;
        if let Some(d) = tree.blackboard().get("deviation") {
            self.deviation = d.field("shape_error").as_ref().and_then(Value::as_f64);
        }
    }
}

/// The deepest running node (a leaf, or the control node between two leaves), else "".
fn active_node(tree: &Tree<World>) -> String {
    tree.nodes()
        .filter(|n| n.status == Status::Running)
        .last()
        .map_or_else(String::new, |n| n.id.to_string())
}

fn blackboard_f64(tree: &Tree<World>, key: &str) -> Option<f64> {
    tree.blackboard().get(key).and_then(Value::as_f64)
}

fn stem(path: &Path) -> String {
    path.file_stem()
        .and_then(|s| s.to_str())
        .map(|s| s.trim_end_matches(".yaml").to_string())
        .unwrap_or_else(|| "tree".to_string())
}
