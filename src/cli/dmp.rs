//! `sous dmp`: fit a DMP to a demonstration CSV and roll a fitted model out, from the shell.
//! The CLI wiring calls [`run_dmp`] with the parsed [`DmpArgs`].
//!
//! ```text
//! sous dmp fit DEMO.csv [--basis N] [--columns x,y,z] [--widths spacing|seed]
//!                       [--space position|acceleration] -o MODEL.yaml
//! sous dmp rollout MODEL.yaml [--start X,Y,Z] [--goal X,Y,Z] [--tau T] [--dt DT] -o OUT.csv
//! sous dmp record SKILL [--scene SCENE.yaml] [--seed N] -o DEMO.csv
//! ```
//!
//! `record` plays the skill's scripted operator motion (`sous_skills::demo::SkillDemo`) on the
//! simulated arm of the knife scene with a catalogue lemon on the board (seed 000 recorded on
//! lemons) and writes what the arm measured at 1 kHz.
//!
//! DEMO.csv has a header row naming its columns and a `t` column (s, uniform steps); values
//! are comma-separated. `--columns` picks the scalar columns to fit, in order; listing all of
//! `qw,qx,qy,qz` fits them as one unit-quaternion orientation (a Cartesian DMP). MODEL.yaml is
//! `sous_skills::dmp::DmpModel` through serde_yaml: `duration` and `sample_period` (s),
//! `formulation`, `gains` (α_z, β_z), `canonical` (α_s), `basis` (centres, widths),
//! `dimensions` (name, start, goal, amplitude_scaling, weights) and optionally `orientation`
//! (start, goal as [w, x, y, z], weights about x, y, z). OUT.csv has `t`, then the model's
//! columns in the same order and with the same names.

use std::path::{Path, PathBuf};
use std::sync::Arc;

use clap::{Args, Subcommand, ValueEnum};
use sous_sim::demo::{record_on_board, DEMO_FOOD, DEMO_ITEM_ON_BOARD};
use sous_sim::Scene;
use sous_skills::demo::{Demonstration, SkillDemo, Table};
use sous_skills::dmp::model::quaternion;
use sous_skills::dmp::{
    DmpModel, DmpState, FitOptions, FitSpace, Reproduction, Samples, WidthRule,
};

/// Arguments of `sous dmp`.
#[derive(Debug, Args)]
pub struct DmpArgs {
    #[command(subcommand)]
    pub command: DmpCommand,
}

#[derive(Debug, Subcommand)]
pub enum DmpCommand {
    /// Fit a DMP to one demonstration.
    Fit {
        /// Demonstration CSV (header row; a `t` column in seconds).
        demo: PathBuf,
        /// Number of Gaussian basis functions.
        #[arg(long, default_value_t = 50)]
        basis: usize,
        /// Columns to fit, comma-separated, in order (`qw,qx,qy,qz` together: orientation).
        #[arg(long, value_delimiter = ',', default_value = "x,y,z")]
        columns: Vec<String>,
        /// Kernel widths.
        #[arg(long, value_enum, default_value_t = Widths::Spacing)]
        widths: Widths,
        /// What the weights are fitted against.
        #[arg(long, value_enum, default_value_t = Space::Position)]
        space: Space,
        /// Output model file (YAML).
        #[arg(short, long)]
        output: PathBuf,
    },
    /// Roll a fitted model out.
    Rollout {
        /// Model file written by `sous dmp fit`.
        model: PathBuf,
        /// Start values of the scalar columns, comma-separated in model order.
        #[arg(long, value_delimiter = ',', allow_hyphen_values = true)]
        start: Option<Vec<f64>>,
        /// Goal values of the scalar columns, comma-separated in model order.
        #[arg(long, value_delimiter = ',', allow_hyphen_values = true)]
        goal: Option<Vec<f64>>,
        /// Temporal scaling: 2 takes twice as long as the demonstration.
        #[arg(long, default_value_t = 1.0)]
        tau: f64,
        /// Integration and output step, s (default: the demonstration's).
        #[arg(long)]
        dt: Option<f64>,
        /// Output CSV.
        #[arg(short, long)]
        output: PathBuf,
    },
    /// Record a skill's demonstration on the simulated arm.
    Record {
        /// approach, retract, cut_off, cut_in, shear or slice.
        skill: String,
        /// Knife scene (its disturbances are ignored while recording).
        #[arg(long, default_value = KNIFE_SCENE)]
        scene: PathBuf,
        /// Seed of the operator's variability.
        #[arg(long, default_value_t = 2026)]
        seed: u64,
        /// Output demonstration CSV.
        #[arg(short, long)]
        output: PathBuf,
    },
}

/// `--widths` of `sous dmp fit`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum Widths {
    /// Kernels overlapping evenly in time (the default: keeps late detail).
    Spacing,
    /// Seed 000's h = N/c: narrow early, wide late.
    Seed,
}

/// `--space` of `sous dmp fit`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum Space {
    /// Against the demonstrated positions through the rollout's response (robust to noise).
    Position,
    /// Against the forcing term from twice-differentiated positions (the textbook fit).
    Acceleration,
}

/// The scene demonstrations are recorded in.
const KNIFE_SCENE: &str = "trees/scenes/arm_knife.yaml";

/// A `sous dmp` failure, rendered for people (file names, columns, lines).
#[derive(Debug, Clone, PartialEq)]
pub struct DmpCliError(pub String);

impl std::fmt::Display for DmpCliError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for DmpCliError {}

fn err(e: impl std::fmt::Display) -> DmpCliError {
    DmpCliError(e.to_string())
}

/// Runs `sous dmp …`; returns the line to print on success.
pub fn run_dmp(args: &DmpArgs) -> Result<String, DmpCliError> {
    match &args.command {
        DmpCommand::Fit {
            demo,
            basis,
            columns,
            widths,
            space,
            output,
        } => {
            let options = FitOptions {
                basis_count: *basis,
                width_rule: match widths {
                    Widths::Spacing => WidthRule::Spacing,
                    Widths::Seed => WidthRule::InverseCentre,
                },
                space: match space {
                    Space::Position => FitSpace::Position,
                    Space::Acceleration => FitSpace::Acceleration,
                },
                ..FitOptions::default()
            };
            let (model, reproduction) = fit_file(demo, columns, &options)?;
            write_atomic(output, &serde_yaml::to_string(&model).map_err(err)?)?;
            Ok(format!(
                "{}: {} dimensions{}, {} basis functions, {:.3} s\n\
                 replays the recording within (RMSE, % of range; its sensor noise included): {reproduction}",
                output.display(),
                model.dimensions.len(),
                if model.orientation.is_some() {
                    " + orientation"
                } else {
                    ""
                },
                model.basis.len(),
                model.duration
            ))
        }
        DmpCommand::Rollout {
            model,
            start,
            goal,
            tau,
            dt,
            output,
        } => {
            let text = std::fs::read_to_string(model)
                .map_err(|e| DmpCliError(format!("{}: {e}", model.display())))?;
            let parsed: DmpModel = serde_yaml::from_str(&text).map_err(|e| {
                let at = e
                    .location()
                    .map(|l| format!(":{}:{}", l.line(), l.column()))
                    .unwrap_or_default();
                DmpCliError(format!("{}{at}: not a DMP model: {e}", model.display()))
            })?;
            let table = rollout(
                Arc::new(parsed),
                start.as_deref(),
                goal.as_deref(),
                *tau,
                *dt,
            )?;
            table.write(output).map_err(err)?;
            Ok(format!("{}: {} samples", output.display(), table.rows()))
        }
        DmpCommand::Record {
            skill,
            scene,
            seed,
            output,
        } => {
            let skill = SkillDemo::parse(skill).ok_or_else(|| {
                DmpCliError(format!(
                    "unknown skill `{skill}` (known: {})",
                    SkillDemo::ALL.map(|s| s.name()).join(", ")
                ))
            })?;
            let demo = record_on_sim(skill, scene, *seed)?;
            demo.write(output).map_err(err)?;
            Ok(format!(
                "{}: {} samples, {:.2} s",
                output.display(),
                demo.len(),
                demo.duration()
            ))
        }
    }
}

/// Plays `skill`'s script on the simulated arm of `scene_path` (a knife scene) with a
/// catalogue lemon on the board, and returns what the arm measured.
pub fn record_on_sim(
    skill: SkillDemo,
    scene_path: &Path,
    seed: u64,
) -> Result<Demonstration, DmpCliError> {
    if matches!(skill, SkillDemo::RollForward | SkillDemo::RollBack) {
        return Err(DmpCliError(format!(
            "recording `{}` on the simulated arm needs the rolling-pin scene with the dough \
             model, which this command does not set up yet",
            skill.name()
        )));
    }
    let scene = Scene::load(scene_path).map_err(err)?;
    record_on_board(skill, scene, DEMO_FOOD, DEMO_ITEM_ON_BOARD, seed)
        .map_err(|e| DmpCliError(format!("{}: {e}", scene_path.display())))
}

/// Fits the named columns of a demonstration CSV, and measures how closely the model
/// replays them (sensor noise included).
pub fn fit_file(
    demo: &Path,
    columns: &[String],
    options: &FitOptions,
) -> Result<(DmpModel, Reproduction), DmpCliError> {
    let table = Table::read(demo).map_err(err)?;
    let t = table.require("t").map_err(err)?;
    if t.len() < 2 {
        return Err(DmpCliError(format!(
            "{}: fewer than two samples",
            demo.display()
        )));
    }
    let dt = (t[t.len() - 1] - t[0]) / (t.len() - 1) as f64;
    for (k, w) in t.windows(2).enumerate() {
        if ((w[1] - w[0]) - dt).abs() > 0.05 * dt {
            return Err(table
                .error_at(
                    Some(k + 1),
                    "t",
                    format!(
                        "sampling is not uniform (step {:.6} s, {dt:.6} s on average)",
                        w[1] - w[0]
                    ),
                )
                .into_cli());
        }
    }
    let quaternion_columns = ["qw", "qx", "qy", "qz"];
    let with_orientation = quaternion_columns
        .iter()
        .all(|q| columns.iter().any(|c| c == q));
    let mut scalar = Vec::new();
    for name in columns {
        if with_orientation && quaternion_columns.contains(&name.as_str()) {
            continue;
        }
        if name == "t" {
            return Err(DmpCliError(
                "--columns: `t` is the time, not a degree of freedom".into(),
            ));
        }
        scalar.push((name.as_str(), table.require(name).map_err(err)?));
    }
    let orientation = if with_orientation {
        let q: Vec<&[f64]> = quaternion_columns
            .iter()
            .map(|c| table.require(c))
            .collect::<Result<_, _>>()
            .map_err(err)?;
        Some(
            (0..table.rows())
                .map(|k| quaternion([q[0][k], q[1][k], q[2][k], q[3][k]]))
                .collect::<Vec<_>>(),
        )
    } else {
        None
    };
    let samples = Samples {
        dt,
        columns: &scalar,
        orientation: orientation.as_deref(),
    };
    let in_file = |e| DmpCliError(format!("{}: {e}", demo.display()));
    let model = Arc::new(options.fit(&samples).map_err(in_file)?);
    let reproduction = Reproduction::measure(&model, &samples).map_err(in_file)?;
    Ok((Arc::unwrap_or_clone(model), reproduction))
}

/// Rolls a model out into a table (`t`, the model's columns, the quaternion if any).
pub fn rollout(
    model: Arc<DmpModel>,
    start: Option<&[f64]>,
    goal: Option<&[f64]>,
    tau: f64,
    dt: Option<f64>,
) -> Result<Table, DmpCliError> {
    let mut state = DmpState::new(model.clone());
    state
        .set_tau_scale(tau)
        .map_err(|e| DmpCliError(format!("--tau: {e}")))?;
    if let Some(s) = start {
        state
            .restart(s, None)
            .map_err(|e| DmpCliError(format!("--start: {e}")))?;
    }
    if let Some(g) = goal {
        state
            .set_goal(g)
            .map_err(|e| DmpCliError(format!("--goal: {e}")))?;
    }
    let dt = dt.unwrap_or(model.sample_period);
    let out = state
        .rollout(model.duration * tau, dt)
        .map_err(|e| DmpCliError(format!("--dt: {e}")))?;
    let mut names: Vec<String> = std::iter::once("t".to_string())
        .chain(model.dimension_names().map(str::to_string))
        .collect();
    if model.orientation.is_some() {
        names.extend(["qw", "qx", "qy", "qz"].iter().map(|s| s.to_string()));
    }
    let mut table = Table::new(names, "<rollout>");
    let mut row = Vec::new();
    for k in 0..out.time.len() {
        row.clear();
        row.push(out.time[k]);
        row.extend_from_slice(&out.positions[k]);
        if model.orientation.is_some() {
            let q = out.orientations[k];
            row.extend_from_slice(&[q.w, q.i, q.j, q.k]);
        }
        table.push_row(&row);
    }
    Ok(table)
}

trait IntoCli {
    fn into_cli(self) -> DmpCliError;
}

impl IntoCli for sous_skills::demo::TableError {
    fn into_cli(self) -> DmpCliError {
        err(self)
    }
}

/// Writes `text` beside `path`, then renames: a failed run leaves no half-written model.
fn write_atomic(path: &Path, text: &str) -> Result<(), DmpCliError> {
    let tmp = path.with_extension("partial");
    std::fs::write(&tmp, text).map_err(|e| DmpCliError(format!("{}: {e}", path.display())))?;
    std::fs::rename(&tmp, path).map_err(|e| DmpCliError(format!("{}: {e}", path.display())))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn write_demo(dir: &Path) -> PathBuf {
        let mut text = String::from("t,x,y,z\n");
        for k in 0..=2000 {
            let u = k as f64 / 2000.0;
            let s = u * u * u * (10.0 - 15.0 * u + 6.0 * u * u);
            text += &format!(
                "{},{},{},{}\n",
                k as f64 * 1e-3,
                0.4 + 0.2 * s,
                0.05 * (std::f64::consts::PI * s).sin(),
                0.3 - 0.1 * s
            );
        }
        let path = dir.join("demo.csv");
        std::fs::write(&path, text).unwrap();
        path
    }

    #[test]
    fn fit_then_rollout_reproduces_and_moves_the_goal() {
        let dir = std::env::temp_dir().join(format!("sous-cli-dmp-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let demo = write_demo(&dir);
        let model_path = dir.join("model.yaml");
        let args = DmpArgs {
            command: DmpCommand::Fit {
                demo: demo.clone(),
                basis: 30,
                columns: vec!["x".into(), "y".into(), "z".into()],
                widths: Widths::Seed,
                space: Space::Position,
                output: model_path.clone(),
            },
        };
        let said = run_dmp(&args).unwrap();
        assert!(said.contains("replays the recording within"), "{said}");
        let out = dir.join("out.csv");
        let args = DmpArgs {
            command: DmpCommand::Rollout {
                model: model_path,
                start: None,
                goal: Some(vec![0.7, 0.0, 0.1]),
                tau: 2.0,
                dt: None,
                output: out.clone(),
            },
        };
        run_dmp(&args).unwrap();
        let table = Table::read(&out).unwrap();
        assert_eq!(table.names(), ["t", "x", "y", "z"]);
        assert_eq!(table.rows(), 4001);
        let x = table.column("x").unwrap();
        assert!((x[4000] - 0.7).abs() < 1e-3, "{}", x[4000]);
        let bad = DmpArgs {
            command: DmpCommand::Fit {
                demo,
                basis: 30,
                columns: vec!["w".into()],
                widths: Widths::Spacing,
                space: Space::Acceleration,
                output: dir.join("m2.yaml"),
            },
        };
        let e = run_dmp(&bad).unwrap_err().0;
        assert!(e.contains("no column `w`"), "{e}");
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
