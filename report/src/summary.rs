//! The run's verdict: `report.json` for machines and `summary.md` for the person who opens the
//! output directory first. Both are deterministic for a given tree, scene and seed except the
//! wall time.

use serde::ser::SerializeMap;
use serde::{Serialize, Serializer};

use super::format::{fixed, quantize_time, JsonFloat};
use super::metrics::{Metric, MetricChecks, MetricTargets, MetricValues};

/// How the mission ended: the root's final status, or a failure of the world or the runner,
/// or a stop asked for from outside.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum RunStatus {
    /// The root succeeded.
    Success,
    /// The root failed, or the world or the runner did.
    Failure,
    /// Stopped before its end by a signal (SIGINT, SIGTERM): the tree was halted and the
    /// outputs cover the run up to the stop; its checks say nothing of the mission.
    Interrupted,
}

impl RunStatus {
    /// The run's status from the root's final status: only Success is a success (a skipped
    /// or still running root did not do the mission).
    pub fn of(root: sous_engine::Status) -> RunStatus {
        if root == sous_engine::Status::Success {
            RunStatus::Success
        } else {
            RunStatus::Failure
        }
    }

    /// The word `report.json` writes: `success`, `failure` or `interrupted`.
    pub fn as_str(self) -> &'static str {
        match self {
            RunStatus::Success => "success",
            RunStatus::Failure => "failure",
            RunStatus::Interrupted => "interrupted",
        }
    }
}

/// How a run ended and what it achieved: everything the report says apart from the list of
/// files, which [`RunOutputs`](super::RunOutputs) keeps.
#[derive(Clone, Debug, PartialEq)]
pub struct RunResult {
    /// How the run ended.
    pub status: RunStatus,
    /// Why the run failed (the failing node's reason, or the runner's error) or was
    /// interrupted (`interrupted by SIGINT`).
    pub reason: Option<String>,
    /// The tree file as given on the command line.
    pub tree: String,
    /// The scene file, when the run had one.
    pub scene: Option<String>,
    /// Seed of the world's random numbers.
    pub seed: u64,
    /// What integrated the arm, when it was not Rapier's multibody or the run chose it
    /// (`sous run --integrator`): `rapier` or `chain`.
    pub integrator: Option<String>,
    /// Simulation time at the end of the run, s.
    pub sim_time_s: f64,
    /// Wall-clock duration, s: the one field that differs between identical runs.
    pub wall_time_s: f64,
    /// Measured values and their checks, in report order.
    pub metrics: Vec<Metric>,
    /// Further results under their own keys (per-slice thicknesses), in this order.
    pub details: Vec<(String, serde_json::Value)>,
}

/// Everything `report.json` holds.
#[derive(Clone, Debug, PartialEq)]
pub struct RunReport {
    /// How the run ended and what it achieved.
    pub outcome: RunResult,
    /// Files of the run, relative to the output directory, sorted.
    pub outputs: Vec<String>,
}

impl Serialize for RunReport {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let mut m = s.serialize_map(None)?;
        m.serialize_entry("status", self.outcome.status.as_str())?;
        if let Some(reason) = &self.outcome.reason {
            m.serialize_entry("reason", reason)?;
        }
        m.serialize_entry("tree", &self.outcome.tree)?;
        m.serialize_entry("scene", &self.outcome.scene)?;
        m.serialize_entry("seed", &self.outcome.seed)?;
        if let Some(integrator) = &self.outcome.integrator {
            m.serialize_entry("integrator", integrator)?;
        }
        m.serialize_entry(
            "sim_time_s",
            &JsonFloat(quantize_time(self.outcome.sim_time_s)),
        )?;
        // Milliseconds are all a wall time means here.
        m.serialize_entry(
            "wall_time_s",
            &JsonFloat((self.outcome.wall_time_s * 1e3).round() / 1e3),
        )?;
        m.serialize_entry("metrics", &MetricValues(&self.outcome.metrics))?;
        m.serialize_entry("targets", &MetricTargets(&self.outcome.metrics))?;
        m.serialize_entry("checks", &MetricChecks(&self.outcome.metrics))?;
        for (key, value) in &self.outcome.details {
            m.serialize_entry(key, value)?;
        }
        m.serialize_entry("outputs", &self.outputs)?;
        m.end()
    }
}

impl RunReport {
    /// `report.json`'s text: pretty-printed, keys in a fixed order, a final newline.
    pub fn to_json(&self) -> Result<String, serde_json::Error> {
        let mut text = serde_json::to_string_pretty(self)?;
        text.push('\n');
        Ok(text)
    }

    /// The command that runs this mission again with the same tree, scene and seed.
    pub fn command(&self) -> String {
        let mut words = vec![
            "sous".to_string(),
            "run".to_string(),
            shell_word(&self.outcome.tree),
        ];
        if let Some(scene) = &self.outcome.scene {
            words.push("--scene".to_string());
            words.push(shell_word(scene));
        }
        words.push("--seed".to_string());
        words.push(self.outcome.seed.to_string());
        if let Some(integrator) = &self.outcome.integrator {
            words.push("--integrator".to_string());
            words.push(shell_word(integrator));
        }
        words.join(" ")
    }

    /// `summary.md`: the status line first, then the metrics table, the reason on failure,
    /// the figures, the other files, and how to reproduce the run.
    pub fn to_markdown(&self) -> String {
        let mut md = String::new();
        let (mark, word) = match self.outcome.status {
            RunStatus::Success => ("✅", "SUCCESS"),
            RunStatus::Failure => ("❌", "FAILURE"),
            RunStatus::Interrupted => ("⏹️", "INTERRUPTED"),
        };
        // A failure says why in the first line: a person (or a CI log) reading one line
        // knows which check or node failed, or which signal stopped the run.
        let why = match (&self.outcome.reason, self.outcome.status) {
            (Some(reason), RunStatus::Failure | RunStatus::Interrupted) => {
                format!(": {}", one_line(reason))
            }
            _ => String::new(),
        };
        md.push_str(&format!(
            "# {mark} {word}: `{}` (seed {}){why}\n\n",
            self.outcome.tree, self.outcome.seed
        ));
        if let Some(reason) = &self.outcome.reason {
            md.push_str(&format!("**Reason:** {}\n\n", one_line(reason)));
        }
        let scene = self
            .outcome
            .scene
            .as_deref()
            .map_or("none".to_string(), |s| format!("`{s}`"));
        let arm = self
            .outcome
            .integrator
            .as_deref()
            .map_or(String::new(), |i| format!(" · arm integrated by `{i}`"));
        md.push_str(&format!(
            "Scene {scene}{arm} · {} s simulated · {} s wall time\n\n",
            fixed(quantize_time(self.outcome.sim_time_s), 3),
            fixed(self.outcome.wall_time_s, 1)
        ));

        if !self.outcome.metrics.is_empty() {
            let checked: Vec<bool> = self
                .outcome
                .metrics
                .iter()
                .filter_map(Metric::passed)
                .collect();
            let failed = checked.iter().filter(|p| !**p).count();
            md.push_str("## Result\n\n");
            if !checked.is_empty() {
                md.push_str(&match failed {
                    0 => format!("All {} checks pass.\n\n", checked.len()),
                    n => format!("{n} of {} checks fail.\n\n", checked.len()),
                });
            }
            md.push_str("| metric | target | achieved | check |\n|---|---:|---:|:---:|\n");
            for m in &self.outcome.metrics {
                let check = match m.passed() {
                    Some(true) => "✅ pass",
                    Some(false) => "❌ fail",
                    None => "",
                };
                md.push_str(&format!(
                    "| {} | {} | {} | {check} |\n",
                    m.label,
                    m.display_target(),
                    m.display_value()
                ));
            }
            md.push('\n');
        }
        // A reason of several lines (a backtrace of nodes, a diagnostic) gets its own block.
        if let Some(reason) = self
            .outcome
            .reason
            .as_ref()
            .filter(|r| r.trim_end().contains('\n'))
        {
            md.push_str("## Why it failed\n\n```text\n");
            md.push_str(reason.trim_end());
            md.push_str("\n```\n\n");
        }

        let plots: Vec<&String> = self
            .outputs
            .iter()
            .filter(|o| o.starts_with("plots/"))
            .collect();
        if !plots.is_empty() {
            md.push_str("## Plots\n\n");
            for p in plots {
                md.push_str(&format!("![{}]({p})\n\n", file_stem(p)));
            }
        }
        let described: Vec<(&String, &str)> = self
            .outputs
            .iter()
            .filter_map(|o| describe(o).map(|d| (o, d)))
            .collect();
        if !described.is_empty() {
            md.push_str("## Files\n\n");
            for (o, d) in described {
                md.push_str(&format!("- [`{o}`]({o}): {d}\n"));
            }
            md.push('\n');
        }
        md.push_str("## Reproduce\n\n```sh\n");
        md.push_str(&self.command());
        md.push_str("\n```\n\nThe same tree, scene and seed give the same trace and metrics.\n");
        md
    }
}

/// What a standard output file holds, for the summary's file list.
fn describe(output: &str) -> Option<&'static str> {
    Some(match output {
        "report.json" => "status, metrics, targets and checks (machine-readable)",
        "trace.jsonl" => "every status change and blackboard write, with simulation time",
        "telemetry.csv" => "TCP pose, setpoint, wrench and active node at the tick rate",
        _ => return None,
    })
}

fn file_stem(path: &str) -> &str {
    let name = path.rsplit('/').next().unwrap_or(path);
    name.rsplit_once('.').map_or(name, |(stem, _)| stem)
}

/// A reason on one line for the status block (the full text follows in its own section).
fn one_line(text: &str) -> String {
    let first = text.lines().next().unwrap_or("");
    if text.lines().nth(1).is_some() {
        format!("{first} …")
    } else {
        first.to_string()
    }
}

/// `word` quoted for a POSIX shell when it holds anything but safe characters.
fn shell_word(word: &str) -> String {
    let safe = !word.is_empty()
        && word
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || "-_./:=@%+,".contains(c));
    if safe {
        word.to_string()
    } else {
        format!("'{}'", word.replace('\'', "'\\''"))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::metrics::{Criterion, MetricValue, Unit};

    fn report(status: RunStatus, reason: Option<&str>) -> RunReport {
        let outcome = RunResult {
            status,
            reason: reason.map(str::to_string),
            tree: "trees/dough_rolling.yaml".to_string(),
            scene: Some("trees/scenes/pizza dough.yaml".to_string()),
            seed: 7,
            integrator: None,
            sim_time_s: 12.340000000000002,
            wall_time_s: 3.2468,
            metrics: vec![
                Metric::new(
                    "shape_error",
                    "shape error",
                    Unit::Ratio,
                    MetricValue::Float(0.031),
                )
                .criterion(Criterion::AtMost(0.05)),
                Metric::new("strokes", "strokes", Unit::Count, MetricValue::Count(8)),
                Metric::new(
                    "max_force_n",
                    "max. contact force",
                    Unit::Newton,
                    MetricValue::Float(31.2),
                )
                .criterion(Criterion::AtMost(30.0)),
            ],
            details: Vec::new(),
        };
        RunReport {
            outcome,
            outputs: vec![
                "plots/force_position.png".to_string(),
                "report.json".to_string(),
                "summary.md".to_string(),
                "telemetry.csv".to_string(),
                "trace.jsonl".to_string(),
            ],
        }
    }

    #[test]
    fn report_json_has_fixed_fields_in_order() {
        let json = report(RunStatus::Failure, Some("force_limit: 31.2 N > 30 N"))
            .to_json()
            .expect("json");
        let keys = [
            "\"status\": \"failure\"",
            "\"reason\": \"force_limit: 31.2 N > 30 N\"",
            "\"tree\"",
            "\"scene\"",
            "\"seed\": 7",
            "\"sim_time_s\": 12.34,",
            "\"wall_time_s\": 3.247,",
            "\"metrics\"",
            "\"targets\"",
            "\"checks\"",
            "\"outputs\"",
        ];
        let positions: Vec<usize> = keys
            .iter()
            .map(|k| {
                json.find(k)
                    .unwrap_or_else(|| panic!("{k} missing in {json}"))
            })
            .collect();
        assert!(positions.windows(2).all(|w| w[0] < w[1]), "{json}");
        let v: serde_json::Value = serde_json::from_str(&json).expect("valid JSON");
        assert_eq!(v["metrics"]["strokes"], serde_json::json!(8));
        assert_eq!(v["checks"]["max_force_n"], serde_json::json!("fail"));
        assert_eq!(v["targets"]["shape_error"]["max"], serde_json::json!(0.05));
        assert!(v["checks"].get("strokes").is_none());
        let ok = report(RunStatus::Success, None).to_json().expect("json");
        assert!(!ok.contains("\"reason\""));
    }

    #[test]
    fn a_run_that_chose_its_integrator_says_so_and_reruns_with_it() {
        let mut r = report(RunStatus::Success, None);
        assert!(!r.to_markdown().contains("integrated by"));
        assert!(!r.to_json().expect("json").contains("integrator"));
        r.outcome.integrator = Some("chain".to_string());
        assert!(
            r.command().ends_with("--seed 7 --integrator chain"),
            "{}",
            r.command()
        );
        assert!(r.to_markdown().contains("· arm integrated by `chain` ·"));
        assert!(r
            .to_json()
            .expect("json")
            .contains("\"integrator\": \"chain\""));
    }

    #[test]
    fn summary_starts_with_the_status_and_links_the_outputs() {
        let md = report(
            RunStatus::Failure,
            Some("force_limit: 31.2 N > 30 N\nat roll_forward"),
        )
        .to_markdown();
        let first = md.lines().next().unwrap_or("");
        // A failure says why in its first line.
        assert_eq!(
            first,
            "# ❌ FAILURE: `trees/dough_rolling.yaml` (seed 7): force_limit: 31.2 N > 30 N …"
        );
        assert!(md.contains("**Reason:** force_limit: 31.2 N > 30 N …"));
        assert!(md.contains("1 of 2 checks fail."));
        assert!(md.contains("| shape error | ≤ 5.00 % | 3.10 % | ✅ pass |"));
        assert!(md.contains("| max. contact force | ≤ 30.0 N | 31.2 N | ❌ fail |"));
        assert!(md.contains("| strokes | — | 8 |  |"));
        assert!(md.contains("![force_position](plots/force_position.png)"));
        assert!(md.contains("- [`trace.jsonl`](trace.jsonl): every status change"));
        assert!(md.contains(
            "sous run trees/dough_rolling.yaml --scene 'trees/scenes/pizza dough.yaml' --seed 7\n"
        ));
        assert!(md.contains("12.340 s simulated"));
    }

    #[test]
    fn an_interrupted_run_says_so_and_why_in_its_first_line() {
        let r = report(RunStatus::Interrupted, Some("interrupted by SIGINT"));
        let md = r.to_markdown();
        assert_eq!(
            md.lines().next(),
            Some("# ⏹️ INTERRUPTED: `trees/dough_rolling.yaml` (seed 7): interrupted by SIGINT")
        );
        let v: serde_json::Value =
            serde_json::from_str(&r.to_json().expect("json")).expect("valid JSON");
        assert_eq!(v["status"], serde_json::json!("interrupted"));
        assert_eq!(v["reason"], serde_json::json!("interrupted by SIGINT"));
    }

    #[test]
    fn only_wall_time_differs_between_identical_runs() {
        let a = report(RunStatus::Success, None);
        let mut b = a.clone();
        b.outcome.wall_time_s = 99.0;
        let strip = |text: String| {
            text.lines()
                .filter(|l| !l.contains("wall_time_s") && !l.contains("wall time"))
                .collect::<Vec<_>>()
                .join("\n")
        };
        assert_ne!(a.to_json().ok(), b.to_json().ok());
        assert_eq!(
            strip(a.to_json().unwrap_or_default()),
            strip(b.to_json().unwrap_or_default())
        );
        assert_eq!(strip(a.to_markdown()), strip(b.to_markdown()));
    }
}
