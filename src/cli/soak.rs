//! `sous soak TREE --runs N [--faults random] [--jobs N]`: N seeded missions, each a `sous run`
//! in its own process (so a crash is counted, not suffered), and a table of how they ended:
//! succeeded, failed cleanly (by reason), crashed, the worst contact force against the
//! scene's limit, the dough's volume drift, and outputs missing.

use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::Mutex;

use rayon::prelude::*;
use serde::Serialize;
use sous_sim::Scene;

use super::{progress_bar, CliResult, Outcome};

#[derive(clap::Args)]
pub struct Args {
    /// The mission's tree file.
    pub tree: PathBuf,
    /// Missions to run, seeds `--seed` … `--seed + runs − 1`.
    #[arg(long, default_value_t = 50)]
    pub runs: u64,
    /// The first seed.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// `random`: each run gets `sous run --faults random` (five faults from its seed).
    #[arg(long, value_parser = ["random"])]
    pub faults: Option<String>,
    /// The end of the span random faults are drawn in, s: about the mission's length.
    #[arg(long, default_value_t = 150.0, requires = "faults")]
    pub fault_window: f64,
    /// The scene, instead of the one the tree names.
    #[arg(long)]
    pub scene: Option<PathBuf>,
    /// Missions at once [default: all cores].
    #[arg(long)]
    pub jobs: Option<usize>,
    /// Where each run's files go (`run-SEED/`) and `soak.json`, `soak.md` [default:
    /// out/soak-<tree name>].
    #[arg(long, short)]
    pub out: Option<PathBuf>,
    /// Stop each mission after this many simulated seconds.
    #[arg(long, default_value_t = 3600.0)]
    pub max_seconds: f64,
    /// No progress bar.
    #[arg(long, short)]
    pub quiet: bool,
}

/// The files every run must leave, whatever its end.
const OUTPUTS: [&str; 4] = ["report.json", "summary.md", "trace.jsonl", "telemetry.csv"];

/// How one mission ended.
#[derive(Clone, Debug, Serialize)]
struct RunEnd {
    seed: u64,
    /// `succeeded`, `failed` (cleanly: exit 1 with its report) or `crashed`.
    end: &'static str,
    /// The failure's reason, as far as its first `:` (`force_limit`, `checks`, …).
    reason: Option<String>,
    exit: Option<i32>,
    peak_contact_force_n: Option<f64>,
    volume_drift: Option<f64>,
    missing: Vec<&'static str>,
    /// The injected faults, by kind.
    faults: Vec<String>,
}

pub fn run(args: &Args) -> CliResult {
    let Some(limit) = force_limit(args) else {
        return Ok(Outcome::Failed);
    };
    let name = args
        .tree
        .file_stem()
        .map_or("tree".into(), |s| s.to_string_lossy().into_owned());
    let out = args
        .out
        .clone()
        .unwrap_or_else(|| PathBuf::from(format!("out/soak-{name}")));
    std::fs::create_dir_all(&out).map_err(|e| format!("{}: {e}", out.display()))?;
    let exe = std::env::current_exe().map_err(|e| format!("cannot find sous itself: {e}"))?;
    let jobs = args
        .jobs
        .unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()));
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(jobs.max(1))
        .build()
        .map_err(|e| format!("cannot start {jobs} worker threads: {e}"))?;
    let bar = progress_bar(args.runs, "missions", args.quiet);
    let crashes = Mutex::new(0usize);
    let seeds: Vec<u64> = (args.seed..args.seed + args.runs).collect();
    let ends: Vec<RunEnd> = pool.install(|| {
        seeds
            .par_iter()
            .map(|&seed| {
                let end = one(&exe, args, &out, seed);
                if end.end == "crashed" {
                    if let Ok(mut c) = crashes.lock() {
                        *c += 1;
                        bar.set_message(format!("{} crashed", *c));
                    }
                }
                bar.inc(1);
                end
            })
            .collect()
    });
    bar.finish_and_clear();
    let table = table(args, &ends, limit);
    std::fs::write(out.join("soak.md"), &table).map_err(|e| format!("soak.md: {e}"))?;
    let json = serde_json::to_string_pretty(&ends)? + "\n";
    std::fs::write(out.join("soak.json"), json).map_err(|e| format!("soak.json: {e}"))?;
    print!("{table}");
    let bad = ends.iter().any(|e| {
        e.end == "crashed"
            || !e.missing.is_empty()
            || e.peak_contact_force_n.is_some_and(|f| f > limit)
    });
    Ok(if bad { Outcome::Failed } else { Outcome::Ok })
}

/// The scene's contact-force limit (N), or `None` with the reason printed.
fn force_limit(args: &Args) -> Option<f64> {
    let scene = match &args.scene {
        Some(s) => s.clone(),
        None => {
            let registry = sous::registry::registry().ok()?;
            match sous_engine::yaml::load_file(&args.tree, &registry) {
                Ok(l) => match l.tree.scene {
                    Some(s) => s,
                    None => {
                        eprintln!(
                            "error: {}: the tree names no `scene:`; pass one with --scene",
                            args.tree.display()
                        );
                        return None;
                    }
                },
                Err(f) => {
                    eprintln!("{f}");
                    return None;
                }
            }
        }
    };
    match Scene::load(&scene) {
        Ok(s) => Some(s.limits.contact_force),
        Err(e) => {
            eprintln!("error: {e}");
            None
        }
    }
}

/// Runs the mission of `seed` in a child `sous run` and reads what it left.
fn one(exe: &Path, args: &Args, out: &Path, seed: u64) -> RunEnd {
    let dir = out.join(format!("run-{seed}"));
    let mut command = Command::new(exe);
    command
        .arg("run")
        .arg(&args.tree)
        .args(["--seed", &seed.to_string(), "--quiet", "--max-seconds"])
        .arg(args.max_seconds.to_string())
        .arg("--out")
        .arg(&dir);
    if let Some(scene) = &args.scene {
        command.arg("--scene").arg(scene);
    }
    if args.faults.is_some() {
        command.args(["--faults", "random", "--fault-window"]);
        command.arg(args.fault_window.to_string());
    }
    let status = command
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::null())
        .status();
    let exit = status.as_ref().ok().and_then(|s| s.code());
    let report: Option<serde_json::Value> = std::fs::read_to_string(dir.join("report.json"))
        .ok()
        .and_then(|t| serde_json::from_str(&t).ok());
    let missing: Vec<&'static str> = OUTPUTS
        .into_iter()
        .filter(|f| !dir.join(f).is_file())
        .collect();
    let end = match exit {
        Some(0) => "succeeded",
        Some(1) if report.is_some() => "failed",
        _ => "crashed",
    };
    let reason = report
        .as_ref()
        .filter(|_| end != "succeeded")
        .and_then(|r| r["reason"].as_str())
        .map(reason_class);
    let faults = std::fs::read_to_string(dir.join("faults.json"))
        .ok()
        .and_then(|t| serde_json::from_str::<Vec<serde_json::Value>>(&t).ok())
        .map(|list| {
            list.iter()
                .filter_map(|f| f["kind"].as_str().map(str::to_string))
                .collect()
        })
        .unwrap_or_default();
    RunEnd {
        seed,
        end,
        reason,
        exit,
        peak_contact_force_n: report
            .as_ref()
            .and_then(|r| r["peak_contact_force_n"].as_f64()),
        volume_drift: report
            .as_ref()
            .and_then(|r| r["metrics"]["volume_drift"].as_f64()),
        missing,
        faults,
    }
}

/// A reason's class: the node's failure code (`above_cut: force_limit: …` → `force_limit`),
/// or `checks` when the tree succeeded and a check failed.
fn reason_class(reason: &str) -> String {
    // The tree's own reason comes first; the failing checks follow on their own line.
    let first = reason.lines().next().unwrap_or("");
    if first.contains(" checks fail") || first.contains(" check fails") {
        return "checks".into();
    }
    let parts: Vec<&str> = first.split(": ").collect();
    match parts.as_slice() {
        [_node, code, ..] => code.split_whitespace().next().unwrap_or(code).to_string(),
        [only] => only.to_string(),
        [] => "unknown".into(),
    }
}

fn table(args: &Args, ends: &[RunEnd], limit: f64) -> String {
    let mut s = String::new();
    let count = |what: &str| ends.iter().filter(|e| e.end == what).count();
    let _ = writeln!(
        s,
        "# soak: {} × {}{}\n",
        ends.len(),
        args.tree.display(),
        if args.faults.is_some() {
            " with random faults"
        } else {
            ""
        }
    );
    let _ = writeln!(s, "| | runs |\n|---|---:|");
    let _ = writeln!(s, "| succeeded | {} |", count("succeeded"));
    let _ = writeln!(s, "| failed cleanly | {} |", count("failed"));
    let mut reasons: BTreeMap<&str, usize> = BTreeMap::new();
    for e in ends.iter().filter(|e| e.end == "failed") {
        *reasons
            .entry(e.reason.as_deref().unwrap_or("unknown"))
            .or_default() += 1;
    }
    for (reason, n) in &reasons {
        let _ = writeln!(s, "| … {reason} | {n} |");
    }
    let _ = writeln!(s, "| crashed | {} |", count("crashed"));
    let missing: usize = ends.iter().map(|e| e.missing.len()).sum();
    let _ = writeln!(s, "| missing outputs | {missing} |");
    let worst = ends
        .iter()
        .filter_map(|e| e.peak_contact_force_n)
        .fold(f64::NAN, f64::max);
    let _ = writeln!(
        s,
        "| worst contact force | {worst:.1} N of {limit:.1} N{} |",
        if worst > limit { " — EXCEEDED" } else { "" }
    );
    let drifts: Vec<f64> = ends.iter().filter_map(|e| e.volume_drift).collect();
    if !drifts.is_empty() {
        let worst = drifts.iter().fold(0.0f64, |m, d| m.max(d.abs()));
        let _ = writeln!(s, "| worst dough volume drift | {:.2} % |", worst * 100.0);
    }
    let failed: Vec<&RunEnd> = ends.iter().filter(|e| e.end != "succeeded").collect();
    if !failed.is_empty() {
        let _ = writeln!(s, "\n| seed | end | reason | faults |\n|---:|---|---|---|");
        for e in failed {
            let _ = writeln!(
                s,
                "| {} | {} | {} | {} |",
                e.seed,
                e.end,
                e.reason.as_deref().unwrap_or("–"),
                e.faults.join(", ")
            );
        }
    }
    s
}

#[cfg(test)]
mod tests {
    use super::reason_class;

    #[test]
    fn a_reason_is_classed_by_its_failure_code() {
        assert_eq!(
            reason_class("above_cut: force_limit: contact force 29.6 N reaching the limit"),
            "force_limit"
        );
        assert_eq!(
            reason_class("3 of 4 checks fail: slices cut 4 (target ≥ 5)"),
            "checks"
        );
        assert_eq!(
            reason_class("find_board: no_marker: marker 7 not seen"),
            "no_marker"
        );
        assert_eq!(
            reason_class("above_cut: reflex_stop: stopped\n3 of 4 checks fail: slices cut 2"),
            "reflex_stop"
        );
    }
}
