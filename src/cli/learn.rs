//! `sous learn cut --food F [--episodes 130] [--seed N] [--jobs N] [--out DIR]`: seed 002's
//! cutting skill learned by CMA-ES on the simulated arm (`sous::learn` does the work); writes
//! `learned.yaml`, `report.json`, `learning_curve.png` and `summary.md`.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::time::Instant;

use serde::Serialize;
use sous::learn::figure::learning_curve;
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
}

#[derive(clap::Args)]
#[command(
    after_help = "An episode cuts one catalogue item on the knife scene's board (same \
                        placement and sensor noise every episode, from --seed) and ends when \
                        the knife reaches the board, rises 20 cm or 30 s pass. Reward: \
                        −∫F_z v_z dt (J) when the item is cut through; −100 when the knife \
                        never touched it; −100…−50 by the depth reached otherwise. Same seed, \
                        same result, whatever --jobs. --episodes 0 only runs --init once."
)]
pub struct CutArgs {
    /// The catalogue food to cut.
    #[arg(long, default_value = "cucumber")]
    pub food: String,
    /// Episodes to run (whole generations of CMA-ES: the last may overshoot).
    #[arg(long, default_value_t = 130)]
    pub episodes: usize,
    /// Seed of CMA-ES and of the cell.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Worker threads [default: all cores].
    #[arg(long)]
    pub jobs: Option<usize>,
    /// Output directory [default: out/learn-cut-FOOD].
    #[arg(long, short)]
    pub out: Option<PathBuf>,
    /// The knife scene.
    #[arg(long, default_value = "trees/scenes/arm_knife.yaml")]
    pub scene: PathBuf,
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
    /// Initial step size σ0 of the search.
    #[arg(long, default_value_t = 0.1)]
    pub sigma: f64,
    /// Episodes per generation [default: CMA-ES's 8 for four parameters].
    #[arg(long)]
    pub population: Option<usize>,
    /// No progress bar.
    #[arg(long, short)]
    pub quiet: bool,
}

pub fn run(args: &Args) -> CliResult {
    match &args.skill {
        Skill::Cut(cut) => run_cut(cut),
    }
}

/// `learned.yaml`.
#[derive(Serialize)]
struct Learned<'a> {
    skill: &'static str,
    food: &'a str,
    /// The learned policy (the search's final mean).
    theta: [f64; 4],
    reward: f64,
    energy_j: f64,
    through: bool,
    initial_theta: [f64; 4],
    initial_reward: f64,
    episodes: usize,
    seed: u64,
}

#[derive(Serialize)]
struct Report<'a> {
    food: &'a str,
    options: &'a LearnOptions,
    initial: &'a Episode,
    learned: &'a Episode,
    learning: Option<&'a Learning>,
    wall_time_s: f64,
}

fn run_cut(args: &CutArgs) -> CliResult {
    if catalogue::lookup(&args.food).is_none() {
        eprintln!(
            "error: unknown food `{}`{}; the catalogue has {}",
            args.food,
            did_you_mean(
                &args.food,
                catalogue::CATALOGUE.iter().map(|e| e.material.name)
            ),
            catalogue::names()
        );
        return Ok(Outcome::Failed);
    }
    let Ok(mut initial) = <[f64; 4]>::try_from(args.init.as_slice()) else {
        eprintln!(
            "error: --init takes four numbers, θ1,θ2,θ3,θ4; found {}",
            args.init.len()
        );
        return Ok(Outcome::Failed);
    };
    let level = catalogue::lookup(&args.food).map_or(1, |e| level_of(e.material.hardness_w()));
    if let Some(path) = &args.warm_start {
        match read_table(path).and_then(|t| {
            t.nearest(level)
                .map(|(l, e)| (l, e.theta, e.food.clone()))
                .ok_or_else(|| format!("{}: the table has no level", path.display()))
        }) {
            Ok((from, theta, food)) => {
                println!(
                    "warm start: level {from} (learned on {food}) for {}'s level {level}",
                    args.food
                );
                initial = theta;
            }
            Err(e) => {
                eprintln!("error: {e}");
                return Ok(Outcome::Failed);
            }
        }
    }
    let mut scene = match Scene::load(&args.scene) {
        Ok(s) => s,
        Err(e) => {
            eprintln!("error: {e}");
            return Ok(Outcome::Failed);
        }
    };
    if !matches!(scene.tool, sous_sim::scene::ToolConfig::Knife { .. }) || scene.board.is_none() {
        eprintln!(
            "error: {}: the scene needs a knife (`tool: {{ knife: … }}`) and a `board:`, as \
             trees/scenes/arm_knife.yaml has",
            args.scene.display()
        );
        return Ok(Outcome::Failed);
    }
    scene.seed = args.seed;
    let setup = EpisodeSetup {
        scene,
        food: args.food.clone(),
    };
    let options = LearnOptions {
        episodes: args.episodes,
        seed: args.seed,
        initial,
        sigma: args.sigma,
        population: args.population,
    };
    let jobs = args
        .jobs
        .unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()));
    let out = args
        .out
        .clone()
        .unwrap_or_else(|| PathBuf::from(format!("out/learn-cut-{}", args.food)));
    super::interrupt::install()?;
    let started = Instant::now();
    let first = run_episode(&setup, initial)?;
    let learning = if args.episodes == 0 {
        None
    } else {
        let bar = progress_bar(args.episodes as u64, "episodes", args.quiet);
        let best = std::sync::Mutex::new(f64::NEG_INFINITY);
        let result = learn(
            &setup,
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
                eprintln!("interrupted: nothing written");
                return Ok(Outcome::Failed);
            }
        }
    };
    let learned_theta = learning.as_ref().map_or(initial, |l| l.learned);
    let last = run_episode(&setup, learned_theta)?;
    let wall = started.elapsed().as_secs_f64();
    write_outputs(&out, args, &options, &first, &last, learning.as_ref(), wall)?;
    if let (Some(path), false) = (&args.table, last.through) {
        eprintln!(
            "{}: unchanged: the learned policy did not cut {} through ({})",
            path.display(),
            args.food,
            last.end
        );
    } else if let Some(path) = &args.table {
        let mut table = if path.exists() {
            read_table(path)?
        } else {
            PolicyTable::default()
        };
        table.levels.insert(
            level,
            PolicyEntry {
                theta: last.theta,
                food: args.food.clone(),
                reward: last.reward,
            },
        );
        std::fs::write(path, table.to_yaml()).map_err(|e| format!("{}: {e}", path.display()))?;
        println!(
            "{}: level {level} is now {}'s policy",
            path.display(),
            args.food
        );
    }
    println!(
        "initial θ {}: reward {:.3}{}",
        fmt_theta(&initial),
        first.reward,
        outcome(&first)
    );
    if let Some(l) = &learning {
        println!(
            "learned θ {} after {} episodes ({} generations): reward {:.3}{}",
            fmt_theta(&l.learned),
            l.episodes.len(),
            l.generations,
            last.reward,
            outcome(&last)
        );
    }
    println!(
        "wrote {}/learned.yaml, report.json, learning_curve.png, summary.md ({wall:.0} s on {jobs} thread{})",
        out.display(),
        if jobs == 1 { "" } else { "s" }
    );
    Ok(Outcome::Ok)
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

fn fmt_theta(t: &[f64; 4]) -> String {
    format!("[{:.4}, {:.4}, {:.4}, {:.4}]", t[0], t[1], t[2], t[3])
}

fn write_outputs(
    out: &Path,
    args: &CutArgs,
    options: &LearnOptions,
    first: &Episode,
    last: &Episode,
    learning: Option<&Learning>,
    wall: f64,
) -> Result<(), Box<dyn std::error::Error>> {
    std::fs::create_dir_all(out).map_err(|e| format!("{}: {e}", out.display()))?;
    let write = |name: &str, text: &str| {
        let path = out.join(name);
        std::fs::write(&path, text).map_err(|e| format!("{}: {e}", path.display()))
    };
    let learned = Learned {
        skill: "cut",
        food: &args.food,
        theta: last.theta,
        reward: last.reward,
        energy_j: last.energy_j,
        through: last.through,
        initial_theta: first.theta,
        initial_reward: first.reward,
        episodes: learning.map_or(0, |l| l.episodes.len()),
        seed: args.seed,
    };
    let yaml = format!(
        "# sous learn cut: seed 002's force policy, ΔF_z [N per 10 ms] = θ1·x [cm] + θ2·ẋ [cm/s]\n\
         # + θ3·ẍ [m/s²] + θ4, x the knife's height above the board.\n{}",
        serde_yaml::to_string(&learned)?
    );
    write("learned.yaml", &yaml)?;
    let report = Report {
        food: &args.food,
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
        learning_curve(
            l,
            &format!("Learning to cut {} (seed 002 Fig. 8)", args.food),
        )
        .render()
        .and_then(|r| r.save(&out.join("learning_curve.png")))
        .map_err(|e| format!("learning_curve.png: {e}"))?;
    }
    write("summary.md", &summary(args, first, last, learning, wall))?;
    Ok(())
}

fn summary(
    args: &CutArgs,
    first: &Episode,
    last: &Episode,
    learning: Option<&Learning>,
    wall: f64,
) -> String {
    let mut s = String::new();
    let better = last.reward > first.reward;
    let _ = writeln!(
        s,
        "# {} learning to cut {} (seed {}): reward {:.3} → {:.3}\n",
        if better { "✅" } else { "➖" },
        args.food,
        args.seed,
        first.reward,
        last.reward
    );
    let _ = writeln!(
        s,
        "| policy | θ | reward | cut through | energy (J) | time (s) | peak force (N) |"
    );
    let _ = writeln!(s, "|---|---|---:|---|---:|---:|---:|");
    for (name, e) in [("initial", first), ("learned", last)] {
        let _ = writeln!(
            s,
            "| {name} | {} | {:.3} | {} | {:.3} | {:.1} | {:.1} |",
            fmt_theta(&e.theta),
            e.reward,
            if e.through { "yes" } else { e.end.as_str() },
            e.energy_j,
            e.duration_s,
            e.peak_force_n
        );
    }
    if let Some(l) = learning {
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
        let cuts = l.episodes.iter().filter(|e| e.episode.through).count();
        let _ = writeln!(s, "{cuts} of {} episodes cut through.", l.episodes.len());
        let _ = writeln!(s, "\n![learning curve](learning_curve.png)");
    }
    s
}
