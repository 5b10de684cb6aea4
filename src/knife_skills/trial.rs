//! One trial of the knife-skill ablation: a fresh knife cell with the board placed at random
//! from the trial's seed and one catalogue item on it, the arm brought over the item by the
//! `approach` node and the skill run by the `cut` node, as a tree runs them in a mission,
//! then measured (seed 000 §IV-C).

use std::path::Path;

use nalgebra::{Point3, Vector3};
use serde::{Deserialize, Serialize};
use sous_engine::yaml::loader::load_str;
use sous_engine::{Runner, Status, Tree};
use sous_sim::demo::{BoardCell, DemoItem, DEMO_ITEM_ON_BOARD};
use sous_sim::food::Cut;
use sous_sim::scene::RandomPlacement;
use sous_sim::{Cell, Scene};
use sous_skills::demo::Demonstration;
use sous_skills::generators::Method;

use super::similarity::{force_similarity, ZSeries};
use super::KnifeSkill;
use crate::registry::{registry, World};
use sous_report::telemetry::tool_work;

/// Tree ticks per second, as missions run.
pub const TICK_HZ: f64 = 100.0;
/// Time shifts searched when lining a run's z up with the demonstration's, s (±).
pub const MAX_LAG_S: f64 = 3.0;
/// Force norm that marks contact in the demonstration, N (seed 000's ε, as the skills use).
const CONTACT_FORCE: f64 = 0.5;
/// A cut counts as on its line within this distance along the item of where the
/// demonstration's blade entered its item, m (half a 1 cm slice; seed 000 states none).
pub const LINE_TOLERANCE: f64 = 0.005;
/// cut_in must reach this fraction of the item's height at the cut without going through
/// (the demonstration saws to half the lemon's height).
pub const CUT_IN_DEPTH: f64 = 0.25;
/// shear must leave a cut at least this deep, m (the demonstration dips 3 mm below the
/// lemon's top).
pub const SHEAR_MIN_DEPTH: f64 = 0.001;
/// shear must leave a cut no deeper than this fraction of the item's height at the cut, and
/// not through.
pub const SHEAR_MAX_FRACTION: f64 = 0.5;
/// Simulated time allowed to each of the two trees, s.
const TIME_LIMIT_S: f64 = 60.0;

/// What a demonstration says that a replay is measured against, sampled at the tick rate.
#[derive(Clone, Debug)]
pub struct DemoProfile {
    /// TCP z and z force every tick period from the demonstration's start.
    pub series: ZSeries,
    /// Where it starts: TCP position relative to its item's frame origin, world axes, m.
    pub start: Vector3<f64>,
    /// Where it first touches (force norm above ε = 0.5 N), relative to its item's frame
    /// origin, world axes, m: the blade's entry, which fixes the cut's intended line.
    pub entry: Vector3<f64>,
    /// Where it ends, relative to its item's frame origin, world axes, m: the `cut` node's
    /// target.
    pub goal: Vector3<f64>,
    /// Its item's height, m: the start is measured from the item's top.
    pub item_height: f64,
}

impl DemoProfile {
    /// The profile of `demo`, recorded on `item`.
    pub fn new(demo: &Demonstration, item: &DemoItem) -> Result<DemoProfile, String> {
        let n = demo.len();
        if n < 2 {
            return Err("the demonstration has fewer than two samples".into());
        }
        let step = ((1.0 / TICK_HZ) / demo.sample_period()).round().max(1.0) as usize;
        let (z, fz) = (demo.column("z"), demo.column("fz"));
        let series = ZSeries {
            z: z.iter().step_by(step).copied().collect(),
            fz: fz.iter().step_by(step).copied().collect(),
        };
        let (fx, fy) = (demo.column("fx"), demo.column("fy"));
        let touch = (0..n)
            .find(|&k| (fx[k] * fx[k] + fy[k] * fy[k] + fz[k] * fz[k]).sqrt() > CONTACT_FORCE)
            .ok_or("the demonstration never touches its item")?;
        let origin = item.pose.translation.vector;
        Ok(DemoProfile {
            series,
            start: demo.position(0) - origin,
            entry: demo.position(touch) - origin,
            goal: demo.position(n - 1) - origin,
            item_height: item.height,
        })
    }
}

/// Everything a trial shares with the others of a matrix.
#[derive(Clone, Debug)]
pub struct TrialSetup {
    /// The knife scene; its disturbances are dropped and its board placed at random.
    pub scene: Scene,
    /// Range of the board's random placement (± m along x and y, ± rad about z), drawn per
    /// trial from its seed.
    pub placement: RandomPlacement,
}

/// One trial to run.
#[derive(Clone, Debug, PartialEq)]
pub struct TrialSpec {
    /// Catalogue name of the item placed on the board.
    pub food: String,
    /// The skill the `cut` node runs.
    pub skill: KnifeSkill,
    /// The DMP variant it runs it with (p-, f- or cr-DMP).
    pub method: Method,
    /// 0-based trial number of this food and skill.
    pub trial: u32,
    /// Seed of the cell (board placement, sensor noise): shared by the three methods of a
    /// trial, so they are compared on the same placement.
    pub seed: u64,
}

/// What one trial did and measured. SI units; `None` where a figure is undefined (no force
/// to compare, the blade never in the item).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RunRecord {
    /// Catalogue food name.
    pub food: String,
    /// Skill name (`cut_off`, `cut_in`, `shear`).
    pub skill: String,
    /// Method label (`p`, `f`, `cr`).
    pub method: String,
    /// 0-based trial number of this food and skill.
    pub trial: u32,
    /// The cell's seed ([`TrialSpec::seed`]): reruns the trial exactly.
    pub seed: u64,
    /// No safety stop, the `cut` node succeeded, the deepest cut on its line and as deep as
    /// the skill asks (`table.md` states the criteria; [`LINE_TOLERANCE`], [`CUT_IN_DEPTH`],
    /// [`SHEAR_MIN_DEPTH`], [`SHEAR_MAX_FRACTION`]).
    pub success: bool,
    /// The first requirement the run missed; `None` on success.
    pub failure: Option<String>,
    /// Seed 000's e_f: cosine similarity of the z force to the demonstration's, aligned on z.
    pub e_f: Option<f64>,
    /// The alignment's shift, s (positive: the run is late).
    pub lag_s: Option<f64>,
    /// Mean downward TCP speed while the blade is in the item, m/s.
    pub cut_speed_mps: Option<f64>,
    /// Largest contact force magnitude on the tool (the model's, unfiltered), N.
    pub peak_force_n: f64,
    /// Work the tool did on the world, ∫F·v dt, J.
    pub energy_j: f64,
    /// Depth of the deepest cut, m (0 without a cut).
    pub depth_m: f64,
    /// The item's height at the deepest cut (its highest surface along it), m; the item's
    /// height when there is no cut.
    pub height_m: f64,
    /// Whether the item is cut through to the board (a slice separated).
    pub through: bool,
    /// Distance along the item from the deepest cut to its intended line, m.
    pub line_error_m: Option<f64>,
    /// Simulated duration of the cut, s.
    pub cut_time_s: f64,
    /// Horizontal (x, y) distance from where the TCP ended to the skill's goal, m.
    pub end_miss_xy_m: f64,
    /// Height of the TCP's end above the skill's goal, m (negative: below it).
    pub end_above_m: f64,
}

/// Samples of the cut, one a tick.
#[derive(Default)]
struct Recording {
    series: ZSeries,
    position: Vec<Vector3<f64>>,
    force: Vec<Vector3<f64>>,
    engaged: Vec<bool>,
}

/// Runs one trial.
pub fn run_trial(
    setup: &TrialSetup,
    demo: &DemoProfile,
    spec: &TrialSpec,
) -> Result<RunRecord, String> {
    run_trial_with(setup, demo, spec, &mut |_, _| {})
}

/// [`run_trial`], calling `on_tick` with the cell and the skill's goal (TCP position, world
/// frame, m) after every tick of the cut: to plot or inspect a run.
pub fn run_trial_with(
    setup: &TrialSetup,
    demo: &DemoProfile,
    spec: &TrialSpec,
    on_tick: &mut dyn FnMut(&Cell, Vector3<f64>),
) -> Result<RunRecord, String> {
    let mut scene = setup.scene.clone();
    scene.seed = spec.seed;
    scene.disturbances.clear();
    let board_config = scene.board.as_mut().ok_or("the knife scene has no board")?;
    board_config.random_placement = Some(setup.placement);
    let board_cell = BoardCell::new(scene, &spec.food, DEMO_ITEM_ON_BOARD)?;
    let item = board_cell.item()?;
    let BoardCell {
        mut cell, board, ..
    } = board_cell;
    let origin = item.pose.translation.vector;
    // The arm holds the knife as in the demonstration wherever the board lies, so the
    // demonstration's offsets from its item carry over in world axes. The start keeps its
    // height above the item's top (a mission knows the top from the probe or the camera),
    // the goal its height above the board.
    let mut start = origin + demo.start;
    start.z = origin.z + item.height + (demo.start.z - demo.item_height);
    let target = origin + demo.goal;
    let entry = origin + demo.entry;
    let intended = item.pose.inverse_transform_point(&Point3::from(entry)).x;

    let registry = registry()?;
    let approached = approach(&registry, &mut cell, &start)?;
    let mut record = RunRecord {
        food: spec.food.clone(),
        skill: spec.skill.name().to_string(),
        method: spec.method.as_str().to_string(),
        trial: spec.trial,
        seed: spec.seed,
        success: false,
        failure: None,
        e_f: None,
        lag_s: None,
        cut_speed_mps: None,
        peak_force_n: 0.0,
        energy_j: 0.0,
        depth_m: 0.0,
        height_m: item.height,
        through: false,
        line_error_m: None,
        cut_time_s: 0.0,
        end_miss_xy_m: 0.0,
        end_above_m: 0.0,
    };
    if let Err(reason) = approached {
        record.failure = Some(format!("approach: {reason}"));
        return Ok(record);
    }

    let cut = format!(
        "tree:\n  cut: {{ skill: {}, method: {}, target: {} }}\n",
        spec.skill.name(),
        spec.method.as_str(),
        yaml_vector(&target)
    );
    let mut rec = Recording::default();
    let outcome = run_tree(&registry, &cut, &mut cell, |cell| {
        on_tick(cell, target);
        let state = cell.state();
        rec.series.z.push(state.tcp.translation.z);
        rec.series.fz.push(state.wrench[2]);
        rec.position.push(state.tcp.translation.vector);
        rec.force
            .push(cell.contact_wrench().fixed_rows::<3>(0).into_owned());
        rec.engaged.push(
            cell.contact_model(board)
                .and_then(|b| b.items().first())
                .is_some_and(|i| i.knife_contact().engaged),
        );
    })?;
    measure(&mut record, demo, &rec);
    let end = cell.state().tcp.translation.vector - target;
    record.end_miss_xy_m = end.xy().norm();
    record.end_above_m = end.z;
    let food = cell
        .contact_model(board)
        .and_then(|b| b.items().first())
        .ok_or("the item is gone")?;
    let deepest = food
        .cuts()
        .iter()
        .copied()
        .max_by(|a, b| a.depth().total_cmp(&b.depth()));
    if let Some(c) = deepest {
        record.depth_m = c.depth();
        record.height_m = c.top;
        record.line_error_m = Some((c.position - intended).abs());
    }
    record.through = food.is_cut_through();
    record.failure =
        requirement_missed(spec.skill, &outcome, cell.stop_reason(), deepest, intended);
    record.success = record.failure.is_none();
    Ok(record)
}

/// The first of the skill's requirements the run missed (`None`: it succeeded).
fn requirement_missed(
    skill: KnifeSkill,
    outcome: &Result<(), String>,
    stop: Option<&str>,
    deepest: Option<Cut>,
    intended: f64,
) -> Option<String> {
    if let Some(stop) = stop {
        return Some(format!("stopped: {stop}"));
    }
    if let Err(reason) = outcome {
        return Some(format!("cut: {reason}"));
    }
    let Some(cut) = deepest else {
        return Some("no cut in the item".into());
    };
    let depth = cut.depth();
    let fraction = if cut.top > 0.0 { depth / cut.top } else { 0.0 };
    let missed = match skill {
        KnifeSkill::CutOff => (!cut.through)
            .then(|| format!("not through: {:.1} of {:.1} mm", depth * 1e3, cut.top * 1e3)),
        KnifeSkill::CutIn if cut.through => Some("through: a cut_in stops partway".into()),
        KnifeSkill::CutIn => (fraction < CUT_IN_DEPTH).then(|| {
            format!(
                "too shallow: {:.0} % of the height, {:.0} % asked",
                fraction * 100.0,
                CUT_IN_DEPTH * 100.0
            )
        }),
        KnifeSkill::Shear if depth < SHEAR_MIN_DEPTH => Some(format!(
            "no surface cut: {:.2} mm deep, {:.1} mm asked",
            depth * 1e3,
            SHEAR_MIN_DEPTH * 1e3
        )),
        KnifeSkill::Shear => (cut.through || fraction > SHEAR_MAX_FRACTION).then(|| {
            format!(
                "too deep for a surface cut: {:.0} % of the height",
                fraction * 100.0
            )
        }),
    };
    missed.or_else(|| {
        let off = (cut.position - intended).abs();
        (off > LINE_TOLERANCE).then(|| {
            format!(
                "off its line: {:.1} mm along the item, {:.1} mm allowed",
                off * 1e3,
                LINE_TOLERANCE * 1e3
            )
        })
    })
}

/// e_f, speed, peak force and energy of a recorded cut.
fn measure(record: &mut RunRecord, demo: &DemoProfile, rec: &Recording) {
    let period = 1.0 / TICK_HZ;
    let max_lag = (MAX_LAG_S * TICK_HZ).round() as usize;
    if let Some(s) = force_similarity(&demo.series, &rec.series, CONTACT_FORCE, max_lag) {
        record.e_f = Some(s.cosine);
        record.lag_s = Some(s.lag as f64 * period);
    }
    let (mut descent, mut engaged_ticks) = (0.0, 0usize);
    for k in 0..rec.position.len().saturating_sub(1) {
        if rec.engaged[k] {
            descent += rec.position[k].z - rec.position[k + 1].z;
            engaged_ticks += 1;
        }
    }
    if engaged_ticks > 0 {
        record.cut_speed_mps = Some(descent / (engaged_ticks as f64 * period));
    }
    record.peak_force_n = rec.force.iter().map(|f| f.norm()).fold(0.0, f64::max);
    record.energy_j = tool_work(
        rec.force
            .iter()
            .zip(&rec.position)
            .map(|(f, p)| ((*f).into(), (*p).into())),
    );
    record.cut_time_s = rec.position.len() as f64 * period;
}

/// Brings the knife to `to` (TCP position, world frame, m) with the `approach` node at half
/// its demonstrated speed, as a mission's tree does: the outer error when the tree does not
/// load, the inner one when the motion failed.
pub(crate) fn approach(
    registry: &sous_engine::Registry<World>,
    cell: &mut Cell,
    to: &Vector3<f64>,
) -> Result<Result<(), String>, String> {
    let tree = format!(
        "tree:\n  approach: {{ to: {}, tau: 2.0 }}\n",
        yaml_vector(to)
    );
    run_tree(registry, &tree, cell, |_| {})
}

/// Runs `text` (a one-node tree) on `cell`, calling `sample` after every tick: the outer
/// error when the tree does not load, the inner one when it ran and did not succeed.
pub(crate) fn run_tree(
    registry: &sous_engine::Registry<World>,
    text: &str,
    cell: &mut Cell,
    mut sample: impl FnMut(&Cell),
) -> Result<Result<(), String>, String> {
    let loaded = load_str(text, Path::new("knife_skills.yaml"), registry)
        .map_err(|e| format!("the trial's tree does not load: {e}"))?;
    let mut tree = Tree::build(&loaded.tree, registry)
        .map_err(|e| format!("the trial's tree does not build: {e:?}"))?;
    let runner = Runner::new()
        .tick_hz(TICK_HZ)
        .and_then(|r| r.max_seconds(TIME_LIMIT_S))
        .map_err(|e| e.to_string())?;
    let outcome = runner.run_with(&mut tree, cell, |_, cell| sample(cell));
    Ok(if outcome.status == Status::Success {
        Ok(())
    } else {
        Err(outcome.reason.unwrap_or_else(|| "did not succeed".into()))
    })
}

fn yaml_vector(v: &Vector3<f64>) -> String {
    format!("[{:?}, {:?}, {:?}]", v.x, v.y, v.z)
}
