//! `sous bench knife-skills [--foods …] [--skills …] [--trials 5] [--seed N] [--jobs N]
//! [--shard K/N] [--out DIR]` and `sous bench knife-skills merge DIR… --out DIR`: seed 000's
//! ablation over foods, knife skills and methods, on all cores, in shards that merge into the
//! table a single run writes (`sous::knife_skills` does the work).

use std::path::{Path, PathBuf};
use std::time::Instant;

use sous::knife_skills::figure::successes_plot;
use sous::knife_skills::{Bench, KnifeSkill, MatrixSpec, Shard, Table};
use sous_sim::food::catalogue::{self, SEED_000_FOODS};
use sous_sim::scene::RandomPlacement;
use sous_skills::generators::Method;

use super::{did_you_mean, progress_bar, CliResult, Outcome};

#[derive(clap::Args)]
#[command(
    args_conflicts_with_subcommands = true,
    after_help = "Writes DIR/table.json (every run and the summaries), DIR/table.md (Table I's \
                  and Fig. 9's layout beside the paper's figures) and DIR/fig9.png. Each trial \
                  is deterministic from --seed, so any --jobs gives the same table, and the \
                  tables of `--shard 1/N` … `--shard N/N` merge into it byte for byte. \
                  --scene must be the scene the shipped demonstrations were recorded in \
                  (`sous dmp record --scene`)."
)]
pub struct Args {
    #[command(subcommand)]
    pub action: Option<Action>,
    #[command(flatten)]
    pub run: RunArgs,
}

#[derive(clap::Subcommand)]
pub enum Action {
    /// Merge the tables of shards (`--shard K/N` runs) into the table one run would write.
    Merge {
        /// Output directories of the shards (or their table.json files).
        #[arg(required = true)]
        dirs: Vec<PathBuf>,
        /// Where the merged table.json, table.md and fig9.png go.
        #[arg(long, short, default_value = "out/knife-skills")]
        out: PathBuf,
    },
}

#[derive(clap::Args)]
pub struct RunArgs {
    /// Foods, comma-separated [default: seed 000's fourteen; `all`: the whole catalogue].
    #[arg(long, value_delimiter = ',')]
    pub foods: Vec<String>,
    /// Knife skills, comma-separated.
    #[arg(long, value_delimiter = ',', default_value = "cut_off,cut_in,shear")]
    pub skills: Vec<String>,
    /// Methods, comma-separated: p (positions), f (+ force compensation), cr (+ re-planning).
    #[arg(long, value_delimiter = ',', default_value = "p,f,cr")]
    pub methods: Vec<String>,
    /// Trials per food and skill (each a fresh board placement shared by the methods).
    #[arg(long, default_value_t = 5)]
    pub trials: u32,
    /// Seed of the trials' placements and sensor noise.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Worker threads [default: all cores].
    #[arg(long)]
    pub jobs: Option<usize>,
    /// Run only the K-th of N disjoint slices of the trials (1-based), e.g. 2/3.
    #[arg(long)]
    pub shard: Option<String>,
    /// Output directory.
    #[arg(long, short, default_value = "out/knife-skills")]
    pub out: PathBuf,
    /// The knife scene (its disturbances are ignored; the board is placed at random).
    #[arg(long, default_value = "trees/scenes/arm_knife.yaml")]
    pub scene: PathBuf,
    /// What integrates the arm, instead of the scene's `arm.integrator` (see `sous run
    /// --help`): `chain` runs the matrix in about half the time, with its own traces.
    #[arg(long, value_enum)]
    pub integrator: Option<super::run::Integrator>,
    /// The board's random placement: ± this many metres along x and y.
    #[arg(long, default_value_t = 0.10)]
    pub placement_m: f64,
    /// … and ± this many degrees about z.
    #[arg(long, default_value_t = 20.0)]
    pub placement_deg: f64,
    /// No progress bar.
    #[arg(long, short)]
    pub quiet: bool,
}

pub fn run(args: &Args) -> CliResult {
    match &args.action {
        Some(Action::Merge { dirs, out }) => merge(dirs, out),
        None => match rerun_with_portable_math()? {
            Some(outcome) => Ok(outcome),
            None => run_matrix(&args.run),
        },
    }
}

/// glibc's libm picks FMA and AVX2 variants of exp, sin, pow… at load time on CPUs that have
/// them. They round differently in rare cases, and a contact simulation amplifies that: on
/// this machine, switching them off changed a 36-run table. Shards run on different CPUs
/// must agree, so the bench runs with the baseline variants everywhere, set through
/// glibc's tunables (read only when a process starts).
const PORTABLE_MATH: &str = "glibc.cpu.hwcaps=-AVX2,-FMA,-FMA4";

/// Runs this command again in a child process with [`PORTABLE_MATH`] when the environment
/// lacks it, and returns the child's outcome (`None`: the math is portable already, or the
/// C library is not glibc).
fn rerun_with_portable_math() -> Result<Option<Outcome>, Box<dyn std::error::Error>> {
    if !cfg!(all(target_os = "linux", target_env = "gnu")) {
        return Ok(None);
    }
    let tunables = std::env::var("GLIBC_TUNABLES").unwrap_or_default();
    if tunables.split(':').any(|t| t == PORTABLE_MATH) {
        return Ok(None);
    }
    let merged = if tunables.is_empty() {
        PORTABLE_MATH.to_string()
    } else {
        format!("{tunables}:{PORTABLE_MATH}")
    };
    let exe = std::env::current_exe()?;
    let status = std::process::Command::new(exe)
        .args(std::env::args_os().skip(1))
        .env("GLIBC_TUNABLES", merged)
        .status()?;
    match status.code() {
        Some(0) => Ok(Some(Outcome::Ok)),
        Some(1) => Ok(Some(Outcome::Failed)),
        // Usage errors (2) were printed by the child; a signal ends this process too.
        Some(code) => std::process::exit(code),
        None => std::process::exit(130),
    }
}

/// The matrix and shard the command line asks for; an error says what is wrong with it.
fn bench_of(args: &RunArgs) -> Result<(Bench, Option<Shard>), String> {
    let spec = matrix_spec(args)?;
    let shard = args.shard.as_deref().map(Shard::parse).transpose()?;
    // NaN is in no range.
    if !(0.0..=0.3).contains(&args.placement_m) || !(0.0..=180.0).contains(&args.placement_deg) {
        return Err("the placement must be within 0–0.3 m and 0–180°".into());
    }
    let placement = RandomPlacement {
        position: args.placement_m,
        yaw: args.placement_deg.to_radians(),
    };
    let integrator = args.integrator.map(Into::into);
    Ok((Bench::new(spec, &args.scene, placement, integrator)?, shard))
}

fn run_matrix(args: &RunArgs) -> CliResult {
    let (bench, shard) = match bench_of(args) {
        Ok(b) => b,
        Err(e) => {
            eprintln!("error: {e}");
            return Ok(Outcome::Failed);
        }
    };
    let jobs = args
        .jobs
        .unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()));
    super::interrupt::install()?;
    let bar = progress_bar(bench.trials(shard).len() as u64, "runs", args.quiet);
    let started = Instant::now();
    let table = bench.run(
        shard,
        jobs,
        || super::interrupt::requested().is_some(),
        |r| {
            bar.set_message(format!("{} {} {}", r.food, r.skill, r.method));
            bar.inc(1);
        },
    )?;
    bar.finish_and_clear();
    let wall = started.elapsed().as_secs_f64();
    let Some(table) = table else {
        eprintln!("interrupted: no table written");
        return Ok(Outcome::Failed);
    };
    write_outputs(&table, &args.out)?;
    print_summary(&table, &args.out);
    println!(
        "{} runs in {wall:.0} s on {jobs} thread{}",
        table.runs.len(),
        if jobs == 1 { "" } else { "s" }
    );
    Ok(Outcome::Ok)
}

fn matrix_spec(args: &RunArgs) -> Result<MatrixSpec, String> {
    let foods: Vec<String> = match args.foods.as_slice() {
        [] => SEED_000_FOODS.iter().map(|(f, _)| f.to_string()).collect(),
        [all] if all == "all" => catalogue::CATALOGUE
            .iter()
            .map(|e| e.material.name.to_string())
            .collect(),
        given => given.to_vec(),
    };
    for food in &foods {
        if catalogue::lookup(food).is_none() {
            return Err(format!(
                "unknown food `{food}`{}; the catalogue has {}",
                did_you_mean(food, catalogue::CATALOGUE.iter().map(|e| e.material.name)),
                catalogue::names()
            ));
        }
    }
    let skills = args
        .skills
        .iter()
        .map(|s| {
            KnifeSkill::parse(s).ok_or_else(|| {
                format!("unknown knife skill `{s}`: expected cut_off, cut_in or shear")
            })
        })
        .collect::<Result<Vec<_>, _>>()?;
    let methods = args
        .methods
        .iter()
        .map(|m| {
            Method::parse(m).ok_or_else(|| format!("unknown method `{m}`: expected p, f or cr"))
        })
        .collect::<Result<Vec<_>, _>>()?;
    if args.trials == 0 {
        return Err("--trials must be at least 1".into());
    }
    for (what, n, unique) in [
        ("food", foods.len(), dedup_len(&foods)),
        ("skill", skills.len(), dedup_len(&skills)),
        (
            "method",
            methods.len(),
            dedup_len(&methods.iter().map(|m| m.as_str()).collect::<Vec<_>>()),
        ),
    ] {
        if n != unique {
            return Err(format!("a {what} is listed twice"));
        }
    }
    Ok(MatrixSpec {
        foods,
        skills,
        methods,
        trials: args.trials,
        seed: args.seed,
    })
}

fn dedup_len<T: Ord + Clone>(v: &[T]) -> usize {
    v.iter()
        .cloned()
        .collect::<std::collections::BTreeSet<T>>()
        .len()
}

fn merge(dirs: &[PathBuf], out: &Path) -> CliResult {
    let mut parts = Vec::new();
    for dir in dirs {
        let path = if dir.is_dir() {
            dir.join("table.json")
        } else {
            dir.clone()
        };
        match Table::read(&path) {
            Ok(t) => parts.push((path.display().to_string(), t)),
            Err(e) => {
                eprintln!("error: {e}");
                return Ok(Outcome::Failed);
            }
        }
    }
    let table = match Table::merge(parts) {
        Ok(t) => t,
        Err(e) => {
            eprintln!("error: {e}");
            return Ok(Outcome::Failed);
        }
    };
    write_outputs(&table, out)?;
    print_summary(&table, out);
    Ok(Outcome::Ok)
}

fn write_outputs(table: &Table, out: &Path) -> Result<(), Box<dyn std::error::Error>> {
    std::fs::create_dir_all(out).map_err(|e| format!("{}: {e}", out.display()))?;
    let write = |name: &str, text: &str| {
        let path = out.join(name);
        std::fs::write(&path, text).map_err(|e| format!("{}: {e}", path.display()))
    };
    write("table.json", &table.to_json()?)?;
    write("table.md", &table.markdown())?;
    successes_plot(table)
        .render()
        .and_then(|r| r.save(&out.join("fig9.png")))
        .map_err(|e| format!("fig9.png: {e}"))?;
    Ok(())
}

fn print_summary(table: &Table, out: &Path) {
    println!("skill    method  mean e_f (paper)   success");
    for s in &table.skills {
        println!(
            "{:<8} {:<7} {:.3} ({})      {:>5.1} %",
            s.skill,
            s.method,
            s.e_f,
            s.paper_e_f.map_or("  –  ".into(), |v| format!("{v:.3}")),
            s.success_rate * 100.0
        );
    }
    println!("wrote {}/table.json, table.md, fig9.png", out.display());
}
