//! `sous bench tick|control|dmp|vision|mission [--json]`: the speed figures of each layer,
//! measured by the crate that owns it, and of a whole mission: a table for people, or one JSON
//! object with `--json`. `sous bench knife-skills` (its own module) runs seed 000's ablation. Use a release build: `cargo run --release -- bench control`.
//! `sous bench control --peer mujoco` also times the same 7-DoF chain in MuJoCo
//! (sim/benches/mujoco_control_bench.py, fed the arm model the sim uses) in the same run.

use std::path::{Path, PathBuf};
use std::process::Command;

use serde_json::json;
use sous_engine::bench;
use sous_sim::arm::ArmModel;
use sous_sim::bench::{rapier_multibody_alone, realtime_factor_hold, realtime_factor_track};
use sous_sim::camera::bench::{run_vision_bench, VisionBenchConfig};
use sous_sim::scene::ArmIntegrator;
use sous_sim::{Scene, CONTROL_DT};

use super::{CliResult, Outcome};

#[derive(clap::Args)]
pub struct Args {
    #[command(subcommand)]
    pub target: Target,
}

#[derive(clap::Subcommand)]
pub enum Target {
    /// Ticking a 1 000-node tree of mixed composites.
    Tick(Options),
    /// The 1 kHz control loop of the simulated arm: simulated seconds per wall second.
    Control(Options),
    /// Fitting a DMP to a 10 s demonstration and rolling it out, beside movement_primitives.
    Dmp(Options),
    /// The vision pipeline per frame beside marker detection alone.
    Vision(Options),
    /// A whole mission (`--tree`, default the dough-rolling one): simulated seconds per wall second.
    Mission(Options),
    /// Seed 000's knife-skill ablation (Table I, Fig. 9): every food × skill × method × trial.
    KnifeSkills(super::knife_skills::Args),
}

/// Another simulator timed on the same arm beside sous (control).
#[derive(Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum Peer {
    /// MuJoCo through its Python package (`python3 -m pip install mujoco`).
    Mujoco,
}

/// The options of the speed benchmarks.
#[derive(clap::Args)]
pub struct Options {
    /// Print one JSON object instead of a table.
    #[arg(long)]
    pub json: bool,
    /// Root ticks timed (tick).
    #[arg(long, default_value_t = 20_000)]
    pub ticks: u64,
    /// Scene of the arm (control).
    #[arg(long, default_value = "trees/scenes/arm_default.yaml")]
    pub scene: PathBuf,
    /// Simulated seconds per measurement (control).
    #[arg(long, default_value_t = 20.0)]
    pub seconds: f64,
    /// The mission's tree (mission; its outputs go to a scratch directory).
    #[arg(long, default_value = "trees/dough_rolling.yaml")]
    pub tree: PathBuf,
    /// Python interpreter with movement_primitives (dmp) or mujoco (control --peer) installed.
    #[arg(long, default_value = "python3")]
    pub python: String,
    /// Also time the same arm in another simulator and print both figures (control).
    #[arg(long, value_enum)]
    pub peer: Option<Peer>,
    /// What integrates the arm in the mission, instead of its scene's (mission; see `sous run
    /// --help`).
    #[arg(long, value_enum)]
    pub integrator: Option<super::run::Integrator>,
}

pub fn run(args: &Args) -> CliResult {
    if let Target::Tick(o) | Target::Dmp(o) | Target::Vision(o) | Target::Mission(o) = &args.target
    {
        if o.peer.is_some() {
            return Err("`--peer` applies to `sous bench control` only".into());
        }
    }
    if let Target::Tick(o) | Target::Dmp(o) | Target::Vision(o) | Target::Control(o) = &args.target
    {
        if o.integrator.is_some() {
            return Err(
                "`--integrator` applies to `sous bench mission` only (`sous bench control` \
                 times both)"
                    .into(),
            );
        }
    }
    match &args.target {
        Target::Tick(o) => tick(o),
        Target::Control(o) => control(o),
        Target::Dmp(o) => dmp(o),
        Target::Vision(o) => vision(o),
        Target::Mission(o) => mission(o),
        Target::KnifeSkills(a) => super::knife_skills::run(a),
    }
}

fn tick(args: &Options) -> CliResult {
    let cost = bench::measure(args.ticks.max(1))?;
    if args.json {
        let out = json!({
            "benchmark": "tick",
            "nodes": cost.nodes,
            "ticks": cost.ticks,
            "node_ticks_per_tick": cost.node_ticks_per_tick,
            "ns_per_node": cost.ns_per_node_tick,
            "baseline_ns_per_node": cost.ns_per_dyn_call,
            "ratio": cost.ratio,
        });
        println!("{out}");
    } else {
        println!(
            "tick benchmark: {} nodes, {} root ticks",
            cost.nodes, cost.ticks
        );
        println!(
            "  node ticks per root tick   {:>10.1}",
            cost.node_ticks_per_tick
        );
        println!(
            "  ns per node tick           {:>10.2}",
            cost.ns_per_node_tick
        );
        println!(
            "  ns per bare dyn call       {:>10.2}",
            cost.ns_per_dyn_call
        );
        println!("  ratio (target <= 3)        {:>10.2}", cost.ratio);
        println!("  ns per tree node per tick  {:>10.2}", cost.ns_per_node);
    }
    Ok(Outcome::Ok)
}

fn control(args: &Options) -> CliResult {
    let scene = Scene::load(&args.scene)?;
    let hold = realtime_factor_hold(&scene, args.seconds, ArmIntegrator::Rapier)?;
    let track = realtime_factor_track(&scene, args.seconds, ArmIntegrator::Rapier)?;
    let rapier = rapier_multibody_alone(&scene, args.seconds)?;
    let chain_hold = realtime_factor_hold(&scene, args.seconds, ArmIntegrator::Chain)?;
    let chain_track = realtime_factor_track(&scene, args.seconds, ArmIntegrator::Chain)?;
    let peer = args
        .peer
        .map(|Peer::Mujoco| run_mujoco(&args.python, &scene, args.seconds));
    if args.json {
        let mut out = json!({
            "benchmark": "control",
            "simulated_s": args.seconds,
            "realtime_factor_hold": hold.factor(),
            "realtime_factor_track": track.factor(),
            "cpu_realtime_factor_hold": hold.cpu_factor(),
            "cpu_realtime_factor_track": track.cpu_factor(),
            "step_us_hold": hold.step_micros(),
            "step_us_track": track.step_micros(),
            "rapier_multibody_step_us": rapier.step_micros(),
            "rapier_multibody_realtime_factor": rapier.factor(),
            "chain_realtime_factor_hold": chain_hold.factor(),
            "chain_realtime_factor_track": chain_track.factor(),
            "chain_step_us_hold": chain_hold.step_micros(),
            "chain_step_us_track": chain_track.step_micros(),
        });
        match peer {
            Some(Ok(m)) => out["mujoco"] = m,
            Some(Err(note)) => out["mujoco_note"] = note.into(),
            None => {}
        }
        println!("{out}");
    } else {
        println!(
            "control benchmark: {} s simulated at 1 kHz, {}",
            args.seconds,
            args.scene.display()
        );
        let row = |name: &str, r: &sous_sim::bench::RealtimeFactor, what: &str| {
            let cpu = r
                .cpu_factor()
                .map_or("n/a".to_string(), |f| format!("{f:.1}x"));
            println!(
                "  {name:<6} {:>7.1}x real time (wall)  {cpu:>8} per CPU second  {:>6.1} µs/step{what}",
                r.factor(),
                r.step_micros()
            );
        };
        row("hold", &hold, "");
        row("track", &track, "");
        row(
            "rapier",
            &rapier,
            "  (Rapier's multibody step alone: the floor of the loop above)",
        );
        println!(
            "  the same loop with `arm: {{ integrator: chain }}`, the sim's own chain dynamics:"
        );
        row("hold", &chain_hold, "");
        row("track", &chain_track, "");
        match &peer {
            Some(Ok(m)) => {
                let num = |k: &str| m.get(k).and_then(|x| x.as_f64()).unwrap_or(f64::NAN);
                let version = m.get("mujoco_version").and_then(|v| v.as_str());
                println!(
                    "  mujoco {}, same 7-DoF chain (no tool, no contacts), implicitfast, 1 ms:",
                    version.unwrap_or("?")
                );
                for (name, key, what) in [
                    ("hold", "hold", "joint PD + gravity in Python"),
                    ("bare", "bare", "mj_step, zero control"),
                ] {
                    println!(
                        "  {name:<6} {:>7.1}x real time (wall)  {:>7.1}x per CPU second  {:>6.1} µs/step  ({what})",
                        num(&format!("{key}_realtime_factor")),
                        num(&format!("{key}_cpu_realtime_factor")),
                        num(&format!("{key}_step_us")),
                    );
                }
                println!(
                    "  side by side: hold sous {:.1}x (chain {:.1}x), mujoco {:.1}x (bare mujoco {:.1}x)",
                    hold.factor(),
                    chain_hold.factor(),
                    num("hold_realtime_factor"),
                    num("bare_realtime_factor")
                );
            }
            Some(Err(note)) => println!("  mujoco: {note}"),
            None => {}
        }
        println!("  target >= 50x real time");
    }
    Ok(Outcome::Ok)
}

/// The MuJoCo peer shipped in `sim/benches/`.
fn mujoco_script() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("sim")
        .join("benches")
        .join("mujoco_control_bench.py")
}

/// The arm the sim builds (`CellBuilder` defaults to `ArmModel::panda()`) and the scene's start
/// pose, as the JSON the MuJoCo script reads.
fn mujoco_params(scene: &Scene, seconds: f64) -> serde_json::Value {
    let model = ArmModel::panda();
    let vec = |v: &sous_skills::JointVector| v.iter().copied().collect::<Vec<f64>>();
    let dh: Vec<_> = model
        .dh
        .iter()
        .map(|r| json!({ "a": r.a, "d": r.d, "alpha": r.alpha }))
        .collect();
    let links: Vec<_> = model
        .links
        .iter()
        .map(|l| {
            let rows: Vec<[f64; 3]> = (0..3)
                .map(|i| [l.inertia[(i, 0)], l.inertia[(i, 1)], l.inertia[(i, 2)]])
                .collect();
            json!({ "mass": l.mass, "com": [l.com.x, l.com.y, l.com.z], "inertia": rows })
        })
        .collect();
    json!({
        "dh": dh,
        "flange_d": model.flange_d,
        "q_min": vec(&model.q_min),
        "q_max": vec(&model.q_max),
        "tau_max": vec(&model.tau_max),
        "links": links,
        "armature": model.armature,
        "joint_damping": model.joint_damping,
        "initial_joints": scene.arm.initial_joints,
        "dt": CONTROL_DT,
        "seconds": seconds,
    })
}

/// Runs the MuJoCo script with `python`; its JSON object, or a one-line note saying why not.
fn run_mujoco(python: &str, scene: &Scene, seconds: f64) -> Result<serde_json::Value, String> {
    let install = format!("`{python} -m pip install mujoco` to compare with MuJoCo");
    let path = std::env::temp_dir().join(format!("sous-bench-control-{}.json", std::process::id()));
    std::fs::write(&path, mujoco_params(scene, seconds).to_string())
        .map_err(|e| format!("could not write {} ({e})", path.display()))?;
    let output = Command::new(python)
        .arg(mujoco_script())
        .arg(&path)
        .output();
    let _ = std::fs::remove_file(&path);
    let output = output.map_err(|e| {
        format!("`{python}` could not be started ({e}): install python3 and run {install}")
    })?;
    // The script exits 3 when `import mujoco` fails.
    if output.status.code() == Some(3) {
        return Err(format!("no `mujoco` package for `{python}`: {install}"));
    }
    if !output.status.success() {
        let err = String::from_utf8_lossy(&output.stderr);
        let last = err.lines().last().unwrap_or("").trim().to_string();
        return Err(format!("the MuJoCo script failed ({last}); {install}"));
    }
    let v: serde_json::Value = serde_json::from_slice(&output.stdout)
        .map_err(|e| format!("unreadable output of the MuJoCo script: {e}"))?;
    for key in ["hold_realtime_factor", "bare_realtime_factor"] {
        if v.get(key).and_then(|x| x.as_f64()).is_none() {
            return Err(format!("the MuJoCo script gave no `{key}`"));
        }
    }
    Ok(v)
}

fn dmp(args: &Options) -> CliResult {
    let report = sous_skills::bench::bench_dmp(&args.python)?;
    if args.json {
        let mut out = json!({
            "benchmark": "dmp",
            "fit_ms": report.cartesian.sous.fit_ms,
            "rollout_ns_per_step": report.cartesian.sous.rollout_ns_per_step,
            "relative_rmse": report.cartesian.sous.relative_rmse,
        });
        out["detail"] = serde_json::to_value(&report)?;
        println!("{out}");
    } else {
        print!("{}", report.summary());
    }
    Ok(Outcome::Ok)
}

fn vision(args: &Options) -> CliResult {
    let report = run_vision_bench(&VisionBenchConfig::default())?;
    if args.json {
        let mut out = json!({
            "benchmark": "vision",
            "pipeline_ms": report.pipeline_ms.median,
            "detect_ms": report.detect_ms.median,
            "ratio": report.pipeline_over_detect,
            "render_ms": report.render_ms.median,
            "noise_ms": report.noise_ms.median,
        });
        out["detail"] = serde_json::to_value(&report)?;
        println!("{out}");
    } else {
        print!("{}", report.summary());
    }
    Ok(Outcome::Ok)
}

fn mission(args: &Options) -> CliResult {
    let out = std::env::temp_dir().join(format!("sous-bench-mission-{}", std::process::id()));
    let run_args = super::run::Args {
        file: args.tree.clone(),
        scene: None,
        set: Vec::new(),
        seed: None,
        out: Some(out.clone()),
        frames: super::run::Frames::default(),
        integrator: args.integrator,
        max_seconds: 3600.0,
        quiet: true,
        faults: None,
        fault_window: 150.0,
        view: false,
        serve: super::view::Serve {
            port: None,
            bind: None,
        },
    };
    let done = super::run::execute(&run_args);
    let _ = std::fs::remove_dir_all(&out);
    let Some(done) = done? else {
        return Ok(Outcome::Failed);
    };
    if args.json {
        let out = json!({
            "benchmark": "mission",
            "tree": args.tree.display().to_string(),
            "status": done.status.as_str(),
            "sim_time_s": done.sim_time_s,
            "wall_time_s": done.wall_time_s,
            "realtime_factor": done.realtime_factor(),
            "integrator": done.integrator.name(),
            "events": done.events.iter().cloned().collect::<std::collections::BTreeMap<_, _>>(),
        });
        println!("{out}");
    } else {
        let events: Vec<String> = done
            .events
            .iter()
            .map(|(label, n)| format!("{n} {label}s"))
            .collect();
        println!(
            "mission benchmark: {} ({}{}{})",
            args.tree.display(),
            done.status.as_str(),
            if events.is_empty() { "" } else { ", " },
            events.join(", ")
        );
        println!(
            "  {:.1} s simulated in {:.1} s wall: {:.1}x real time (target >= 50x)",
            done.sim_time_s,
            done.wall_time_s,
            done.realtime_factor()
        );
    }
    Ok(Outcome::Ok)
}
