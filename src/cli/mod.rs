//! The command line: one module a subcommand, each with its `Args` and `run`. Adding a
//! subcommand is a file here, a variant of [`Command`] and one match arm.

pub mod bench;
pub mod check;
pub mod dmp;
mod dough_truth;
mod export;
mod food_truth;
mod frames;
mod import;
pub mod interrupt;
pub mod knife_skills;
pub mod learn;
pub mod materials;
mod measures;
pub mod nodes;
pub mod run;
pub mod schema;
pub mod show;
mod soak;
pub mod test;
pub mod view;

use clap::{Parser, Subcommand};

/// How a command ended when it could do its job.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Outcome {
    /// Exit 0.
    Ok,
    /// Exit 1: the input is wrong or the outcome failed; the reasons are already printed.
    Failed,
}

/// ` (did you mean `x`?)` for the name of `names` closest to `word`, if one is close.
pub fn did_you_mean<'a>(word: &str, names: impl IntoIterator<Item = &'a str>) -> String {
    names
        .into_iter()
        .map(|n| (strsim::levenshtein(word, n), n))
        .filter(|(d, _)| *d <= 3)
        .min()
        .map_or(String::new(), |(_, n)| format!(" (did you mean `{n}`?)"))
}

/// A progress bar on stderr for `len` `items` (hidden with `quiet`; indicatif draws nothing
/// when stderr is not a terminal), with the elapsed time and an ETA.
pub fn progress_bar(len: u64, items: &str, quiet: bool) -> indicatif::ProgressBar {
    use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
    let target = if quiet {
        ProgressDrawTarget::hidden()
    } else {
        ProgressDrawTarget::stderr()
    };
    let bar = ProgressBar::with_draw_target(Some(len), target);
    let template =
        format!("{{bar:40}} {{pos}}/{{len}} {items}, {{elapsed}} elapsed, ETA {{eta}}  {{msg}}");
    if let Ok(style) = ProgressStyle::with_template(&template) {
        bar.set_style(style);
    }
    bar
}

/// A command that could not do its job (exit 2).
pub type CliResult = Result<Outcome, Box<dyn std::error::Error>>;

#[derive(Parser)]
#[command(
    name = "sous",
    version,
    about = "Behaviour-tree missions for contact-rich kitchen manipulation",
    after_help = "Exit codes: 0 all is well; 1 invalid input or failed outcome (diagnostics, \
                  failing tests, failed mission); 2 sous could not run (usage, I/O); 130 or 143 \
                  a mission stopped by SIGINT or SIGTERM (its report says `interrupted`), or `sous view` \
                  stopped; 141 the reader of the output went away (`sous nodes | head`)."
)]
pub struct Cli {
    #[command(subcommand)]
    pub command: Command,
}

#[derive(Subcommand)]
pub enum Command {
    /// Check tree files, `*.test.yaml` files and scenes without running them.
    Check(check::Args),
    /// Run tree unit tests (`*.test.yaml`, found recursively).
    Test(test::Args),
    /// Print a tree with its kinds, names and ports.
    Show(show::Args),
    /// Print the JSON Schema of tree files (with every registered node), tree tests or scenes.
    Schema(schema::Args),
    /// The node reference: every kind, or one, with its ports, types, ranges and an example.
    Nodes(nodes::Args),
    /// Measure speed: the engine's tick, the control loop, DMPs, vision.
    Bench(bench::Args),
    /// Fit DMPs to demonstrations and roll them out.
    Dmp(dmp::DmpArgs),
    /// Run a mission and write its trace and report.
    Run(run::Args),
    /// Measure the reference presses the material classifier compares against.
    Materials(materials::Args),
    /// Learn a skill's parameters by trial on the simulated arm (CMA-ES, seed 002).
    Learn(learn::Args),
    /// Run a mission on many seeds (with random faults) and tabulate how each ended.
    Soak(soak::Args),
    /// Replay a run in the browser: its tree, statuses, blackboard, plots and frames at any time.
    View(view::Args),
    /// Convert BehaviorTree.CPP v4 XML to a tree file.
    Import(import::Args),
    /// Write a tree file in another format (`--format btcpp`: BehaviorTree.CPP v4 XML).
    Export(export::Args),
}

impl Command {
    pub fn run(&self) -> CliResult {
        match self {
            Command::Check(args) => check::run(args),
            Command::Test(args) => test::run(args),
            Command::Show(args) => show::run(args),
            Command::Schema(args) => schema::run(args),
            Command::Nodes(args) => nodes::run(args),
            Command::Bench(args) => bench::run(args),
            Command::Dmp(args) => {
                println!("{}", dmp::run_dmp(args)?);
                Ok(Outcome::Ok)
            }
            Command::Run(args) => run::run(args),
            Command::Materials(args) => materials::run(args),
            Command::Learn(args) => learn::run(args),
            Command::Soak(args) => soak::run(args),
            Command::View(args) => view::run(args),
            Command::Import(args) => import::run(args),
            Command::Export(args) => export::run(args),
        }
    }
}
