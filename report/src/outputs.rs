//! The output directory of one run. It refuses a directory that holds an earlier run's files
//! unless told to overwrite them (then it deletes them first, so nothing stale survives), hands
//! out the writers, and writes `summary.md` and then `report.json` last, each atomically: a
//! run killed while it writes leaves no report, never one that looks complete.

use std::collections::BTreeSet;
use std::fs;
use std::io;
use std::path::{Path, PathBuf};

use super::plots::{PlotError, Rendered};
use super::summary::{RunReport, RunResult};
use super::telemetry::{TelemetryError, TelemetryWriter};
use super::trace::{TraceError, TraceWriter};
use super::tree_map::TreeMap;

/// Status, metrics, targets and checks of the run (machine-readable), written last.
pub const REPORT: &str = "report.json";
/// The run for people: status, metrics table, figures, how to reproduce it.
const SUMMARY: &str = "summary.md";
/// Every status change and blackboard write, one JSON object a line.
pub const TRACE: &str = "trace.jsonl";
/// TCP pose, setpoint, wrench and active node at the tick rate.
pub const TELEMETRY: &str = "telemetry.csv";
/// The built tree's nodes and where they are defined, for the viewer.
pub const TREE_MAP: &str = "tree.json";
/// The directory of the figures.
const PLOTS: &str = "plots";
/// The directory the camera saves its frames in.
pub const FRAMES: &str = "frames";

/// The files a run writes at the top of its directory.
const RUN_FILES: [&str; 5] = [REPORT, SUMMARY, TRACE, TELEMETRY, TREE_MAP];
/// The directories a run writes PNGs into.
const RUN_DIRS: [&str; 2] = [PLOTS, FRAMES];

/// What to do with a directory that already holds a run's outputs.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ExistingRun {
    /// Stop with [`OutputError::PreviousRun`]: results are never lost by accident.
    Refuse,
    /// Delete the earlier run's files (only those: other files stay) and write anew.
    Overwrite,
}

/// Why a run's outputs could not be written.
#[derive(Debug, thiserror::Error)]
pub enum OutputError {
    /// The directory holds an earlier run and overwriting was not allowed.
    #[error(
        "{dir} already holds the outputs of a run (found {found}): choose another output \
         directory or allow overwriting it"
    )]
    PreviousRun {
        /// The output directory.
        dir: PathBuf,
        /// The first earlier output found there.
        found: String,
    },
    /// The output path is a file.
    #[error("{path} exists and is not a directory")]
    NotADirectory {
        /// The output path.
        path: PathBuf,
    },
    /// Reading or writing a file failed.
    #[error("{path}: {source}")]
    Io {
        /// The file or directory.
        path: PathBuf,
        /// What the system said.
        #[source]
        source: io::Error,
    },
    /// A writer asked for twice (the second would truncate the first's file).
    #[error("{0} was already handed out for this run")]
    AlreadyOpen(&'static str),
    /// A figure name that is not a plain file stem.
    #[error("output name {0:?} must be a plain file stem (letters, digits, `_`, `-`)")]
    BadName(String),
    /// `report.json` or `tree.json` could not be encoded.
    #[error("cannot encode the report: {0}")]
    Encode(#[from] serde_json::Error),
    /// Writing the telemetry failed.
    #[error(transparent)]
    Telemetry(#[from] TelemetryError),
    /// Writing the trace failed.
    #[error(transparent)]
    Trace(#[from] TraceError),
    /// Drawing or saving a figure failed.
    #[error(transparent)]
    Plot(#[from] PlotError),
}

fn io_error(path: &Path) -> impl FnOnce(io::Error) -> OutputError + '_ {
    move |source| OutputError::Io {
        path: path.to_path_buf(),
        source,
    }
}

/// The output directory of one run and the files written into it so far.
#[derive(Debug)]
pub struct RunOutputs {
    dir: PathBuf,
    /// Paths relative to `dir`, `/`-separated; sorted, so the report lists them in one order.
    files: BTreeSet<String>,
}

impl RunOutputs {
    /// Opens `dir` for a run, creating it if needed. See [`ExistingRun`] for a directory that
    /// holds an earlier run.
    pub fn create(dir: &Path, existing: ExistingRun) -> Result<Self, OutputError> {
        if dir.exists() && !dir.is_dir() {
            return Err(OutputError::NotADirectory {
                path: dir.to_path_buf(),
            });
        }
        fs::create_dir_all(dir).map_err(io_error(dir))?;
        let found = previous_run_files(dir)?;
        if let Some(first) = found.first() {
            match existing {
                ExistingRun::Refuse => {
                    return Err(OutputError::PreviousRun {
                        dir: dir.to_path_buf(),
                        found: first.clone(),
                    })
                }
                ExistingRun::Overwrite => remove_previous_run(dir)?,
            }
        }
        Ok(RunOutputs {
            dir: dir.to_path_buf(),
            files: BTreeSet::new(),
        })
    }

    /// The output directory.
    pub fn dir(&self) -> &Path {
        &self.dir
    }

    /// Files written so far, relative to the directory, sorted.
    pub fn files(&self) -> impl Iterator<Item = &str> {
        self.files.iter().map(String::as_str)
    }

    /// The telemetry writer (`telemetry.csv`) with `channels` after the fixed columns.
    pub fn telemetry(&mut self, channels: &[&str]) -> Result<TelemetryWriter, OutputError> {
        self.not_open(TELEMETRY)?;
        let w = TelemetryWriter::create(&self.dir.join(TELEMETRY), channels)?;
        self.files.insert(TELEMETRY.to_string());
        Ok(w)
    }

    /// The trace writer (`trace.jsonl`).
    pub fn trace(&mut self) -> Result<TraceWriter, OutputError> {
        self.not_open(TRACE)?;
        let w = TraceWriter::create(&self.dir.join(TRACE))?;
        self.files.insert(TRACE.to_string());
        Ok(w)
    }

    /// Writes `tree.json`, the map of the built tree that `sous view` draws (before the run,
    /// so that a live viewer has it from the first event).
    pub fn write_tree_map(&mut self, map: &TreeMap<'_>) -> Result<(), OutputError> {
        self.not_open(TREE_MAP)?;
        let mut text = serde_json::to_vec(map)?;
        text.push(b'\n');
        write_atomically(&self.dir.join(TREE_MAP), &text)?;
        self.files.insert(TREE_MAP.to_string());
        Ok(())
    }

    /// A second writer would truncate what the first wrote.
    fn not_open(&self, file: &'static str) -> Result<(), OutputError> {
        if self.files.contains(file) {
            return Err(OutputError::AlreadyOpen(file));
        }
        Ok(())
    }

    /// Saves a rendered figure as `plots/<name>.png`; returns its path.
    pub fn save_plot(&mut self, name: &str, figure: &Rendered) -> Result<PathBuf, OutputError> {
        let rel = format!("{PLOTS}/{}.png", checked_name(name)?);
        let path = self.dir.join(&rel);
        figure.save(&path)?;
        self.files.insert(rel);
        Ok(path)
    }

    /// Ends the run: writes `summary.md`, then `report.json`, and returns the report. Call it
    /// on failure too, with the reason in `outcome`. Finish the telemetry and trace writers
    /// first, so their files are complete when the report says they exist.
    pub fn finish(mut self, outcome: RunResult) -> Result<RunReport, OutputError> {
        self.files.insert(REPORT.to_string());
        self.files.insert(SUMMARY.to_string());
        let report = RunReport {
            outcome,
            outputs: self.files.iter().cloned().collect(),
        };
        write_atomically(&self.dir.join(SUMMARY), report.to_markdown().as_bytes())?;
        write_atomically(&self.dir.join(REPORT), report.to_json()?.as_bytes())?;
        Ok(report)
    }
}

fn checked_name(name: &str) -> Result<&str, OutputError> {
    let ok = !name.is_empty()
        && name
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '-');
    if ok {
        Ok(name)
    } else {
        Err(OutputError::BadName(name.to_string()))
    }
}

/// The earlier run's outputs found in `dir`, in a fixed order.
fn previous_run_files(dir: &Path) -> Result<Vec<String>, OutputError> {
    let mut found: Vec<String> = RUN_FILES
        .iter()
        .filter(|f| dir.join(f).exists())
        .map(|f| f.to_string())
        .collect();
    for sub in RUN_DIRS {
        for png in pngs_in(&dir.join(sub))? {
            found.push(format!("{sub}/{png}"));
        }
    }
    Ok(found)
}

/// Names of the `.png` files directly in `dir`, sorted (none when it does not exist).
fn pngs_in(dir: &Path) -> Result<Vec<String>, OutputError> {
    if !dir.is_dir() {
        return Ok(Vec::new());
    }
    let mut names = Vec::new();
    for entry in fs::read_dir(dir).map_err(io_error(dir))? {
        let entry = entry.map_err(io_error(dir))?;
        let name = entry.file_name().to_string_lossy().into_owned();
        if name.ends_with(".png") && entry.path().is_file() {
            names.push(name);
        }
    }
    names.sort();
    Ok(names)
}

/// Deletes what a run writes: the report first (so a crash mid-way never leaves an old report
/// beside new data), then the other files, the PNGs in `plots/` and `frames/`, and those
/// directories when nothing else is left in them.
fn remove_previous_run(dir: &Path) -> Result<(), OutputError> {
    let partials = RUN_FILES.map(partial_name);
    for f in RUN_FILES
        .iter()
        .copied()
        .chain(partials.iter().map(String::as_str))
    {
        let path = dir.join(f);
        if path.exists() {
            fs::remove_file(&path).map_err(io_error(&path))?;
        }
    }
    for sub in RUN_DIRS {
        let sub_dir = dir.join(sub);
        for png in pngs_in(&sub_dir)? {
            let path = sub_dir.join(png);
            fs::remove_file(&path).map_err(io_error(&path))?;
        }
        // Fails when the user keeps other files there: then the directory stays, as it should.
        let _ = fs::remove_dir(&sub_dir);
    }
    Ok(())
}

/// The temporary name `report.json` is written under before it is renamed into place.
fn partial_name(file: &str) -> String {
    format!(".{file}.partial")
}

/// Writes `path` through a temporary file in the same directory and a rename, so the file is
/// either absent or complete.
fn write_atomically(path: &Path, bytes: &[u8]) -> Result<(), OutputError> {
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    let tmp = path.with_file_name(format!(".{name}.partial"));
    let result = fs::write(&tmp, bytes).and_then(|()| fs::rename(&tmp, path));
    if result.is_err() {
        let _ = fs::remove_file(&tmp);
    }
    result.map_err(io_error(path))
}

#[cfg(test)]
mod tests {
    use sous_engine::{BlackboardWrite, Pose, Status, Transition, Value};

    use super::*;
    use crate::figures::force_position_plot;
    use crate::metrics::{Criterion, Metric, MetricValue, Unit};
    use crate::summary::RunStatus;
    use crate::telemetry::TelemetrySample;

    /// A miniature run: what the runner will do, from a seed, with fake physics.
    fn fake_run(
        dir: &Path,
        seed: u64,
        fail: bool,
        existing: ExistingRun,
    ) -> Result<RunReport, OutputError> {
        let mut out = RunOutputs::create(dir, existing)?;
        let mut telemetry = out.telemetry(&["deviation"])?.keep_samples();
        let mut trace = out.trace()?;
        let k = seed as f64 * 1e-3;
        let mut t = 0.0;
        for i in 0..300 {
            t += 0.01;
            let sample = TelemetrySample {
                t,
                tcp: Pose {
                    position: [0.45 + k, 0.02, 0.05 - 0.0001 * i as f64],
                    orientation: [0.0, 1.0, 0.0, 0.0],
                },
                setpoint: [0.45 + k, 0.02, 0.05 - 0.0001 * i as f64 - 0.001],
                wrench: [0.0, 0.0, 0.05 * i as f64, 0.0, 0.0, 0.0],
                node: "roll".to_string(),
                extra: vec![0.1 / (1.0 + t)],
            };
            telemetry.write(&sample)?;
            if i % 100 == 0 {
                trace.record_write(&BlackboardWrite {
                    time: t,
                    scope: "",
                    key: "deviation",
                    value: &Value::Float(0.1 / (1.0 + t)),
                })?;
            }
        }
        trace.record_transition(&Transition {
            time: t,
            index: 0,
            node: "roll_forward",
            kind: "roll",
            previous: Status::Running,
            status: if fail {
                Status::Failure
            } else {
                Status::Success
            },
            reason: fail.then_some("force_limit: 15.0 N > 14 N"),
        })?;
        trace.finish()?;
        let record = telemetry.finish()?;
        let strokes = crate::plots::EventMarker::numbered("stroke", &[0.01, 1.5]);
        let plot = force_position_plot(&record.samples, &strokes).render()?;
        out.save_plot("force_position", &plot)?;
        let f = MetricValue::Float;
        let metrics = vec![
            Metric::new("shape_error", "shape error", Unit::Ratio, f(0.04))
                .criterion(Criterion::AtMost(0.05)),
            Metric::new("diameter_m", "diameter", Unit::Metre, f(0.236)).criterion(
                Criterion::Within {
                    target: 0.24,
                    tolerance: 0.24 * 0.05,
                },
            ),
            Metric::new(
                "thickness_mean_m",
                "thickness, mean",
                Unit::Metre,
                f(0.0033),
            ),
            Metric::new(
                "thickness_std_m",
                "thickness, std. dev.",
                Unit::Metre,
                f(0.0002),
            ),
            Metric::new("strokes", "strokes", Unit::Count, MetricValue::Count(2)),
            Metric::new("volume_drift", "volume drift", Unit::Ratio, f(0.002))
                .criterion(Criterion::AbsAtMost(0.01)),
            Metric::new(
                "max_force_n",
                "max. contact force",
                Unit::Newton,
                f(record.max_force_n),
            )
            .criterion(Criterion::AtMost(14.0)),
        ];
        out.finish(RunResult {
            status: if fail {
                RunStatus::Failure
            } else {
                RunStatus::Success
            },
            reason: fail.then(|| "roll_forward: force_limit: 15.0 N > 14 N".to_string()),
            tree: "trees/dough_rolling.yaml".to_string(),
            scene: Some("trees/scenes/pizza_dough.yaml".to_string()),
            seed,
            integrator: None,
            sim_time_s: t,
            wall_time_s: seed as f64 * 0.37,
            metrics,
            details: Vec::new(),
        })
    }

    fn read(path: &Path) -> Vec<u8> {
        fs::read(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
    }

    #[test]
    fn a_run_writes_every_output_and_lists_them() {
        let test_dir = crate::test_dir("outputs_all");
        let dir = test_dir.join("run");
        let report = fake_run(&dir, 3, true, ExistingRun::Refuse).expect("run");
        let expected = [
            "plots/force_position.png",
            "report.json",
            "summary.md",
            "telemetry.csv",
            "trace.jsonl",
        ];
        assert_eq!(report.outputs, expected);
        for f in expected {
            assert!(dir.join(f).is_file(), "{f} missing");
        }
        let json: serde_json::Value =
            serde_json::from_slice(&read(&dir.join(REPORT))).expect("report.json parses");
        assert_eq!(json["status"], "failure");
        assert_eq!(json["reason"], "roll_forward: force_limit: 15.0 N > 14 N");
        assert_eq!(json["checks"]["max_force_n"], "fail");
        assert!((json["metrics"]["max_force_n"].as_f64().unwrap_or(0.0) - 14.95).abs() < 1e-9);
        let md = String::from_utf8(read(&dir.join(SUMMARY))).expect("utf8");
        assert!(md.starts_with("# ❌ FAILURE"));
        assert!(md.contains("(plots/force_position.png)"));
        assert!(!dir.join(partial_name(REPORT)).exists());
    }

    #[test]
    fn the_same_seed_gives_the_same_bytes_except_wall_time() {
        let root = crate::test_dir("outputs_determinism");
        let (a, b, c) = (root.join("a"), root.join("b"), root.join("c"));
        fake_run(&a, 5, false, ExistingRun::Refuse).expect("run a");
        let mut twin = fake_run(&b, 5, false, ExistingRun::Refuse).expect("run b");
        fake_run(&c, 6, false, ExistingRun::Refuse).expect("run c");
        for f in [TRACE, TELEMETRY, "plots/force_position.png"] {
            assert_eq!(
                read(&a.join(f)),
                read(&b.join(f)),
                "{f} differs between identical runs"
            );
        }
        assert_ne!(read(&a.join(TELEMETRY)), read(&c.join(TELEMETRY)));
        // Identical seeds here also give identical wall times; change it to see it is the
        // only field that moves.
        twin.outcome.wall_time_s = 123.0;
        let report_a = String::from_utf8(read(&a.join(REPORT))).expect("utf8");
        let report_b = twin.to_json().expect("json");
        let strip = |s: &str| {
            s.lines()
                .filter(|l| !l.contains("wall_time_s"))
                .collect::<Vec<_>>()
                .join("\n")
        };
        assert_ne!(report_a, report_b);
        assert_eq!(strip(&report_a), strip(&report_b));
    }

    #[test]
    fn an_earlier_run_is_refused_or_cleared_but_other_files_stay() {
        let dir = crate::test_dir("outputs_existing");
        fake_run(&dir, 1, false, ExistingRun::Refuse).expect("first run");
        fs::write(dir.join("notes.txt"), "mine").expect("user file");
        fs::write(dir.join(partial_name(REPORT)), "{\"status\": \"succ").expect("torn write");
        fs::write(dir.join(PLOTS).join("keep.svg"), "mine").expect("user file");
        // The camera saves its frames there itself during a run.
        fs::create_dir_all(dir.join(FRAMES)).expect("frames dir");
        fs::write(dir.join(FRAMES).join("000001_dough_raw.png"), "png").expect("frame");
        match RunOutputs::create(&dir, ExistingRun::Refuse) {
            Err(OutputError::PreviousRun { found, .. }) => assert_eq!(found, REPORT),
            other => panic!("expected PreviousRun, got {other:?}"),
        }
        // Overwriting clears the old report at once: a run interrupted now leaves no report.
        let out = RunOutputs::create(&dir, ExistingRun::Overwrite).expect("overwrite");
        drop(out);
        let torn = partial_name(REPORT);
        for f in [
            REPORT,
            SUMMARY,
            TRACE,
            TELEMETRY,
            &torn,
            "plots/force_position.png",
            "frames",
        ] {
            assert!(!dir.join(f).exists(), "{f} survived");
        }
        assert!(dir.join("notes.txt").exists() && dir.join(PLOTS).join("keep.svg").exists());
        // And a fresh run then succeeds in the same place.
        fake_run(&dir, 1, false, ExistingRun::Refuse).expect("second run");
    }

    #[test]
    fn bad_places_and_names_are_errors() {
        let dir = crate::test_dir("outputs_bad");
        let file = dir.join("a_file");
        fs::write(&file, "x").expect("file");
        assert!(matches!(
            RunOutputs::create(&file, ExistingRun::Overwrite),
            Err(OutputError::NotADirectory { .. })
        ));
        let mut out = RunOutputs::create(&dir.join("run"), ExistingRun::Refuse).expect("create");
        let fig = Rendered {
            image: crate::plots::RgbImage::default(),
            axes: Vec::new(),
        };
        for name in ["../escape", "a/b", "", "x.png"] {
            assert!(
                matches!(out.save_plot(name, &fig), Err(OutputError::BadName(_))),
                "{name}"
            );
        }
        // An image that cannot be encoded is an error, and no file is listed for it.
        assert!(matches!(
            out.save_plot("empty", &fig),
            Err(OutputError::Plot(PlotError::Write { .. }))
        ));
        assert_eq!(out.files().count(), 0);
    }
}
