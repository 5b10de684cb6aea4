//! `sous learn cut|slice --food F [--episodes 130] [--seed N] [--jobs N] [--out DIR]`: seed
//! 002's cutting skill (or the richer variant, seed 001's saw) learned by CMA-ES on the
//! simulated arm (`sous::learn` does the work); writes `learned.yaml`, `report.json`,
//! `learning_curve.png` and `summary.md`.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::time::Instant;

use serde::Serialize;
use sous::learn::figure::learning_curve;
use sous::learn::saw::{run_saw_episode, SawParameters};
use sous::learn::{learn, run_episode, Episode, EpisodeSetup, LearnOptions, Learning};
use sous_sim::food::catalogue;
use sous_sim::Scene;
use sous_skills::firmness::{level_of, PolicyEntry, PolicyTable};

use super::{did_you_mean, progress_bar, CliResult, Outcome};

#[derive(clap::Args)]
pub struct Args {
    #[command(subcommand)]
    pub skill: Skill,
}

#[derive(clap::Subcommand)]
pub enum Skill {
    /// Seed 002's 1-D force-based cut: ΔF_z = θ1·x + θ2·ẋ + θ3·ẍ + θ4 every 10 ms (x the
    /// knife's height above the board in cm, ẋ in cm/s, ẍ in m/s²), reward −∫F_z v_z dt.
    Cut(CutArgs),
    /// The richer variant: seed 001's saw (the `slice` skill), its stroke amplitude, its
    /// height per action and the arm's stiffness during the stroke, with the same reward.
    Slice(SliceArgs),
}

/// What every learning run takes.
#[derive(clap::Args)]
pub struct CommonArgs {
    /// The catalogue food to cut.
    #[arg(long, default_value = "cucumber")]
    pub food: String,
    /// Episodes to run (whole generations of CMA-ES: the last may overshoot).
    #[arg(long, default_value_t = 130)]
    pub episodes: usize,
    /// Seed of CMA-ES and of the knife cell's sensor noise (which only the saw's episodes read).
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Worker threads [default: all cores].
    #[arg(long)]
    pub jobs: Option<usize>,
    /// Output directory [default: out/learn-SKILL-FOOD].
    #[arg(long, short)]
    pub out: Option<PathBuf>,
    /// The knife scene.
    #[arg(long, default_value = "trees/scenes/arm_knife.yaml")]
    pub scene: PathBuf,
    /// What integrates the arm, instead of the scene's `arm.integrator` (see `sous run
    /// --help`): `chain` runs the episodes in about half the time, with its own traces.
    #[arg(long, value_enum)]
    pub integrator: Option<super::run::Integrator>,
    /// Initial step size σ0 of the search [default: 0.1 for cut, 0.5 for slice].
    #[arg(long)]
    pub sigma: Option<f64>,
    /// Episodes per generation [default: CMA-ES's 4 + ⌊3 ln n⌋ for n parameters: 8 for
    /// cut, 7 for slice].
    #[arg(long)]
    pub population: Option<usize>,
    /// No progress bar.
    #[arg(long, short)]
    pub quiet: bool,
}

#[derive(clap::Args)]
#[command(
    after_help = "An episode saws one catalogue item on the knife scene's board (same \
                        placement every episode, the sensor noise from --seed): down to \
                        contact, then `slice` actions until the item is cut through, a safety \
                        stop, or 8 actions. θ = 0 is the food's row of seed 001's Table 6.1 \
                        and the skill's 1500 N/m; a unit of θ is 5 cm of amplitude, 1 cm of \
                        height, a factor e of stiffness. Reward as for `cut`, the tool's work \
                        ∫F·v dt along all three axes (a saw's stroke works along the blade too)."
)]
pub struct SliceArgs {
    #[command(flatten)]
    pub common: CommonArgs,
    /// Initial mean of the search, θ_amplitude,θ_height,θ_stiffness.
    #[arg(
        long,
        value_delimiter = ',',
        allow_hyphen_values = true,
        default_value = "0,0,0"
    )]
    pub init: Vec<f64>,
}

#[derive(clap::Args)]
#[command(
    after_help = "An episode cuts one catalogue item on the knife scene's board (same \
                        placement every episode; the policy reads the arm's own state, so no \
                        sensor noise reaches it and --seed only seeds CMA-ES) and ends when \
                        the item is cut through, the knife reaches the board, rises 20 cm or \
                        30 s pass. Reward: −∫F_z v_z dt (J) when the item is cut through; \
                        −100 when the knife never touched it; −100…−50 by the depth reached \
                        otherwise. Same seed, \
                        same result, whatever --jobs. --episodes 0 only runs --init once."
)]
pub struct CutArgs {
    #[command(flatten)]
    pub common: CommonArgs,
    /// Initial mean of the search, θ1,θ2,θ3,θ4 (a warm start: another food's learned θ).
    #[arg(
        long,
        value_delimiter = ',',
        allow_hyphen_values = true,
        default_value = "0,0,0,0"
    )]
    pub init: Vec<f64>,
    /// Start from the policy this firmness table holds for the food's level (the nearest
    /// level learned), instead of --init: seed 002's warm start.
    #[arg(long, value_name = "TABLE")]
    pub warm_start: Option<PathBuf>,
    /// Write the learned policy into this firmness table at the food's level (the file is
    /// created if missing; other levels are kept).
    #[arg(long, value_name = "TABLE")]
    pub table: Option<PathBuf>,
}

pub fn run(args: &Args) -> CliResult {
    match &args.skill {
        Skill::Cut(cut) => run_cut(cut),
        Skill::Slice(slice) => run_slice(slice),
    }
}

/// The skill being learned: how an episode runs and how its θ reads.
enum Learner {
    /// Seed 002's force policy.
    Cut,
    /// Seed 001's saw, from these parameters at θ = 0.
    Saw(SawParameters),
}

impl Learner {
    fn name(&self) -> &'static str {
        match self {
            Learner::Cut => "cut",
            Learner::Saw(_) => "slice",
        }
    }

    fn episode(&self, setup: &EpisodeSetup, theta: &[f64]) -> Result<Episode, String> {
        match self {
            Learner::Cut => {
                let theta = <[f64; 4]>::try_from(theta).map_err(|_| {
                    format!(
                        "the force policy takes four parameters, found {}",
                        theta.len()
                    )
                })?;
                run_episode(setup, theta)
            }
            Learner::Saw(start) => run_saw_episode(setup, start, theta),
        }
    }

    /// θ as a reader wants it: the policy's numbers, or the saw's parameters in their units.
    fn describe(&self, theta: &[f64]) -> String {
        match self {
            Learner::Cut => format!(
                "[{}]",
                theta
                    .iter()
                    .map(|x| format!("{x:.4}"))
                    .collect::<Vec<_>>()
                    .join(", ")
            ),
            Learner::Saw(start) => match start.at(theta) {
                Ok(p) => format!(
                    "amplitude {:.1} mm, height {:.1} mm, stiffness {:.0} N/m",
                    p.amplitude * 1e3,
                    p.height * 1e3,
                    p.stiffness
                ),
                Err(e) => e,
            },
        }
    }

    fn parameters(&self, theta: &[f64]) -> Option<SawParameters> {
        match self {
            Learner::Cut => None,
            Learner::Saw(start) => start.at(theta).ok(),
        }
    }

    /// The comment `learned.yaml` starts with.
    fn header(&self) -> &'static str {
        match self {
            Learner::Cut => {
                "# sous learn cut: seed 002's force policy, ΔF_z [N per 10 ms] = θ1·x [cm] + θ2·ẋ [cm/s]\n\
                 # + θ3·ẍ [m/s²] + θ4, x the knife's height above the board.\n"
            }
            Learner::Saw(_) => {
                "# sous learn slice: seed 001's saw (the `slice` skill) with learned parameters: use\n\
                 # `parameters` as the slice node's amplitude (m), height (m) and stiffness (N/m).\n"
            }
        }
    }

    fn default_sigma(&self) -> f64 {
        match self {
            Learner::Cut => 0.1,
            Learner::Saw(_) => 0.5,
        }
    }
}

/// `learned.yaml`.
#[derive(Serialize)]
struct Learned<'a> {
    skill: &'static str,
    food: &'a str,
    /// The learned θ: the search's final mean, or its best episode's where the mean did not cut
    /// through or did worse than the initial θ (or the search was interrupted).
    theta: &'a [f64],
    /// Which of the two `theta` is.
    from: String,
    /// What it stands for, for the saw.
    #[serde(skip_serializing_if = "Option::is_none")]
    parameters: Option<SawParameters>,
    reward: f64,
    energy_j: f64,
    through: bool,
    initial_theta: &'a [f64],
    #[serde(skip_serializing_if = "Option::is_none")]
    initial_parameters: Option<SawParameters>,
    initial_reward: f64,
    episodes: usize,
    seed: u64,
}

#[derive(Serialize)]
struct Report<'a> {
    food: &'a str,
    /// The arm's integrator when it was not Rapier's multibody or the command chose it
    /// (`--integrator`).
    #[serde(skip_serializing_if = "Option::is_none")]
    integrator: Option<&'a str>,
    options: &'a LearnOptions,
    initial: &'a Episode,
    learned: &'a Episode,
    learning: Option<&'a Learning>,
    wall_time_s: f64,
}

/// What a learning run did.
struct Outcomes {
    first: Episode,
    last: Episode,
    /// The search's final mean when `last` is the best episode instead.
    passed_over: Option<Episode>,
    learning: Option<Learning>,
    level: u8,
}

/// The food's check, printed; `None` when it is not in the catalogue.
fn known_food(food: &str) -> Option<u8> {
    match catalogue::lookup(food) {
        Some(e) => Some(level_of(e.material.hardness_w())),
        None => {
            eprintln!(
                "error: unknown food `{food}`{}; the catalogue has {}",
                did_you_mean(food, catalogue::CATALOGUE.iter().map(|e| e.material.name)),
                catalogue::names()
            );
            None
        }
    }
}

/// Loads the scene, learns from `initial` and writes the outputs; `None` when the scene is
/// refused or the run was interrupted (the reason printed).
fn learn_and_write(
    common: &CommonArgs,
    learner: &Learner,
    initial: Vec<f64>,
    level: u8,
) -> Result<Option<Outcomes>, Box<dyn std::error::Error>> {
    let mut scene = match Scene::load(&common.scene) {
        Ok(s) => s,
        Err(e) => {
            eprintln!("error: {e}");
            return Ok(None);
        }
    };
    if !matches!(scene.tool, sous_sim::scene::ToolConfig::Knife { .. }) || scene.board.is_none() {
        eprintln!(
            "error: {}: the scene needs a knife (`tool: {{ knife: … }}`) and a `board:`, as \
             trees/scenes/arm_knife.yaml has",
            common.scene.display()
        );
        return Ok(None);
    }
    scene.seed = common.seed;
    if let Some(integrator) = common.integrator {
        scene.arm.integrator = integrator.into();
    }
    // Named in the outputs when it is not Rapier's multibody or the command chose it, as
    // `sous run` does.
    let integrator = (common.integrator.is_some()
        || scene.arm.integrator != sous_sim::scene::ArmIntegrator::Rapier)
        .then_some(scene.arm.integrator);
    let setup = EpisodeSetup {
        scene,
        food: common.food.clone(),
    };
    let options = LearnOptions {
        episodes: common.episodes,
        seed: common.seed,
        initial: initial.clone(),
        sigma: common.sigma.unwrap_or(learner.default_sigma()),
        population: common.population,
    };
    let jobs = common
        .jobs
        .unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()));
    let out = common
        .out
        .clone()
        .unwrap_or_else(|| PathBuf::from(format!("out/learn-{}-{}", learner.name(), common.food)));
    super::interrupt::install()?;
    let started = Instant::now();
    let first = learner.episode(&setup, &initial)?;
    let learning = if common.episodes == 0 {
        None
    } else {
        let bar = progress_bar(common.episodes as u64, "episodes", common.quiet);
        let best = std::sync::Mutex::new(f64::NEG_INFINITY);
        let result = learn(
            |theta| learner.episode(&setup, theta),
            &options,
            jobs,
            || super::interrupt::requested().is_some(),
            |e| {
                if let Ok(mut b) = best.lock() {
                    *b = b.max(e.reward);
                    bar.set_message(format!("best reward {:.3}", *b));
                }
                bar.inc(1);
            },
        )?;
        bar.finish_and_clear();
        match result {
            Some(l) => Some(l),
            None => {
                eprintln!("interrupted before an episode finished: nothing written");
                return Ok(None);
            }
        }
    };
    // Interrupted: no more episodes; the best one stands for what was learned. Otherwise the
    // search's final mean (what seed 002 keeps), unless it does not cut through or does worse
    // than the initial θ: then the best episode (every episode runs the same cell, so its θ
    // replays exactly). Lemon warm-started at 0.67 J ended its search on a 1.64 J mean. The
    // best episode is not preferred otherwise: it is often a slow press just inside the 30 s
    // budget (cucumber's, 27.5 s against the mean's 10.3 s), which another cell may not cut
    // in time.
    let (last, passed_over) = match &learning {
        Some(l) if l.interrupted => {
            eprintln!(
                "interrupted after {} episodes: writing what was learned so far",
                l.episodes.len()
            );
            (l.best.episode.clone(), None)
        }
        Some(l) => {
            let mean = learner.episode(&setup, &l.learned)?;
            let fell_short = !mean.through || mean.reward < first.reward;
            if fell_short && l.best.episode.reward > mean.reward {
                (l.best.episode.clone(), Some(mean))
            } else {
                (mean, None)
            }
        }
        None => (learner.episode(&setup, &initial)?, None),
    };
    let wall = started.elapsed().as_secs_f64();
    let done = Outcomes {
        first,
        last,
        passed_over,
        learning,
        level,
    };
    write_outputs(&out, common, integrator, learner, &options, &done, wall)?;
    println!(
        "initial {}: reward {:.3}{}",
        learner.describe(&done.first.theta),
        done.first.reward,
        outcome(&done.first)
    );
    if let Some(l) = &done.learning {
        println!(
            "learned {} after {} episodes ({} generations{}): reward {:.3}{}",
            learner.describe(&done.last.theta),
            l.episodes.len(),
            l.generations,
            if l.interrupted || done.passed_over.is_some() {
                format!(", episode {}", l.best.index + 1)
            } else {
                String::new()
            },
            done.last.reward,
            outcome(&done.last)
        );
    }
    println!(
        "wrote {}/learned.yaml, report.json, learning_curve.png, summary.md ({wall:.0} s on {jobs} thread{})",
        out.display(),
        if jobs == 1 { "" } else { "s" }
    );
    Ok(Some(done))
}

fn run_cut(args: &CutArgs) -> CliResult {
    let Some(level) = known_food(&args.common.food) else {
        return Ok(Outcome::Failed);
    };
    let Ok(mut initial) = <[f64; 4]>::try_from(args.init.as_slice()) else {
        eprintln!(
            "error: --init takes four numbers, θ1,θ2,θ3,θ4; found {}",
            args.init.len()
        );
        return Ok(Outcome::Failed);
    };
    if let Some(path) = &args.warm_start {
        match read_table(path).and_then(|t| {
            t.nearest(level)
                .map(|(l, e)| (l, e.theta, e.food.clone()))
                .ok_or_else(|| format!("{}: the table has no level", path.display()))
        }) {
            Ok((from, theta, food)) => {
                println!(
                    "warm start: level {from} (learned on {food}) for {}'s level {level}",
                    args.common.food
                );
                initial = theta;
            }
            Err(e) => {
                eprintln!("error: {e}");
                return Ok(Outcome::Failed);
            }
        }
    }
    let Some(done) = learn_and_write(&args.common, &Learner::Cut, initial.to_vec(), level)? else {
        return Ok(Outcome::Failed);
    };
    let Some(path) = &args.table else {
        return Ok(Outcome::Ok);
    };
    let last = &done.last;
    match <[f64; 4]>::try_from(last.theta.as_slice()) {
        Ok(theta) if last.through => {
            let mut table = if path.exists() {
                read_table(path)?
            } else {
                PolicyTable::default()
            };
            table.levels.insert(
                done.level,
                PolicyEntry {
                    theta,
                    food: args.common.food.clone(),
                    reward: last.reward,
                },
            );
            std::fs::write(path, table.to_yaml())
                .map_err(|e| format!("{}: {e}", path.display()))?;
            println!(
                "{}: level {} is now {}'s policy",
                path.display(),
                done.level,
                args.common.food
            );
        }
        _ => eprintln!(
            "{}: unchanged: the learned policy did not cut {} through ({})",
            path.display(),
            args.common.food,
            last.end
        ),
    }
    Ok(Outcome::Ok)
}

fn run_slice(args: &SliceArgs) -> CliResult {
    let Some(level) = known_food(&args.common.food) else {
        return Ok(Outcome::Failed);
    };
    if args.init.len() != 3 {
        eprintln!(
            "error: --init takes three numbers, θ_amplitude,θ_height,θ_stiffness; found {}",
            args.init.len()
        );
        return Ok(Outcome::Failed);
    }
    let learner = Learner::Saw(SawParameters::start_for(&args.common.food));
    Ok(
        match learn_and_write(&args.common, &learner, args.init.clone(), level)? {
            Some(_) => Outcome::Ok,
            None => Outcome::Failed,
        },
    )
}

fn read_table(path: &Path) -> Result<PolicyTable, String> {
    let text = std::fs::read_to_string(path).map_err(|e| format!("{}: {e}", path.display()))?;
    PolicyTable::from_yaml(&text, &path.display().to_string())
}

fn outcome(e: &Episode) -> String {
    if e.through {
        format!(
            ", cut through with {:.3} J in {:.1} s",
            e.energy_j, e.duration_s
        )
    } else {
        format!(", not cut ({})", e.end)
    }
}

/// What the learned θ is, in words.
fn learned_from(done: &Outcomes) -> String {
    match &done.learning {
        None => "the initial θ (no episodes)".into(),
        Some(l) if l.interrupted => format!(
            "episode {}, the best before the search was interrupted",
            l.best.index + 1
        ),
        Some(l) => match &done.passed_over {
            Some(mean) => format!(
                "episode {}: the search's final mean {} ({:.3})",
                l.best.index + 1,
                if mean.through {
                    "cut worse than the initial θ"
                } else {
                    "did not cut through"
                },
                mean.reward
            ),
            None => "the search's final mean".into(),
        },
    }
}

fn write_outputs(
    out: &Path,
    common: &CommonArgs,
    integrator: Option<sous_sim::scene::ArmIntegrator>,
    learner: &Learner,
    options: &LearnOptions,
    done: &Outcomes,
    wall: f64,
) -> Result<(), Box<dyn std::error::Error>> {
    std::fs::create_dir_all(out).map_err(|e| format!("{}: {e}", out.display()))?;
    let write = |name: &str, text: &str| {
        let path = out.join(name);
        std::fs::write(&path, text).map_err(|e| format!("{}: {e}", path.display()))
    };
    let (first, last, learning) = (&done.first, &done.last, done.learning.as_ref());
    let learned = Learned {
        skill: learner.name(),
        food: &common.food,
        theta: &last.theta,
        from: learned_from(done),
        parameters: learner.parameters(&last.theta),
        reward: last.reward,
        energy_j: last.energy_j,
        through: last.through,
        initial_theta: &first.theta,
        initial_parameters: learner.parameters(&first.theta),
        initial_reward: first.reward,
        episodes: learning.map_or(0, |l| l.episodes.len()),
        seed: common.seed,
    };
    let yaml = format!("{}{}", learner.header(), serde_yaml::to_string(&learned)?);
    write("learned.yaml", &yaml)?;
    let report = Report {
        food: &common.food,
        integrator: integrator.map(|i| i.name()),
        options,
        initial: first,
        learned: last,
        learning,
        wall_time_s: wall,
    };
    write(
        "report.json",
        &(serde_json::to_string_pretty(&report)? + "\n"),
    )?;
    if let Some(l) = learning {
        let title = match learner {
            Learner::Cut => format!("Learning to cut {} (seed 002 Fig. 8)", common.food),
            Learner::Saw(_) => format!("Learning to saw {} (seed 002's reward)", common.food),
        };
        learning_curve(l, &title)
            .render()
            .and_then(|r| r.save(&out.join("learning_curve.png")))
            .map_err(|e| format!("learning_curve.png: {e}"))?;
    }
    write(
        "summary.md",
        &summary(common, integrator, learner, done, wall),
    )?;
    Ok(())
}

fn summary(
    common: &CommonArgs,
    integrator: Option<sous_sim::scene::ArmIntegrator>,
    learner: &Learner,
    done: &Outcomes,
    wall: f64,
) -> String {
    let (first, last) = (&done.first, &done.last);
    let mut s = String::new();
    let better = last.reward > first.reward;
    let _ = writeln!(
        s,
        "# {} learning to {} {} (seed {}): reward {:.3} → {:.3}\n",
        if better { "✅" } else { "➖" },
        learner.name(),
        common.food,
        common.seed,
        first.reward,
        last.reward
    );
    if let Some(i) = integrator {
        let _ = writeln!(s, "The arm integrated by `{}`.\n", i.name());
    }
    let _ = writeln!(
        s,
        "| policy | θ | reward | cut through | energy (J) | time (s) | peak force (N) |"
    );
    let _ = writeln!(s, "|---|---|---:|---|---:|---:|---:|");
    for (name, e) in [("initial", first), ("learned", last)] {
        let _ = writeln!(
            s,
            "| {name} | {} | {:.3} | {} | {:.3} | {:.1} | {:.1} |",
            learner.describe(&e.theta),
            e.reward,
            if e.through { "yes" } else { e.end.as_str() },
            e.energy_j,
            e.duration_s,
            e.peak_force_n
        );
    }
    if let Some(l) = &done.learning {
        let best = &l.best;
        let _ = writeln!(
            s,
            "\n{} episodes in {} generations, {wall:.0} s wall. Best episode: #{} (reward {:.3}). \
             The best so far came within 5 % of its final value at episode {}.{}",
            l.episodes.len(),
            l.generations,
            best.index + 1,
            best.episode.reward,
            l.converged_at().map_or("–".into(), |k| k.to_string()),
            l.stopped_early
                .as_ref()
                .map_or(String::new(), |r| format!(" CMA-ES stopped early: {r}."))
        );
        let _ = writeln!(s, "The learned row is {}.", learned_from(done));
        let cuts = l.episodes.iter().filter(|e| e.episode.through).count();
        let _ = writeln!(s, "{cuts} of {} episodes cut through.", l.episodes.len());
        let _ = writeln!(s, "\n![learning curve](learning_curve.png)");
    }
    s
}
