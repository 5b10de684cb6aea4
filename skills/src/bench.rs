//! `sous bench dmp`: fitting and rollout speed and accuracy of the DMPs on a 10 s, 1 kHz
//! Cartesian demonstration recorded with 0.2 mm / 0.2° of sensor noise (N = 50), against
//! movement_primitives (DFKI) on the same file when python3 and the package are installed:
//! position-only DMPs beside its `DMP`, Cartesian DMPs beside its `CartesianDMP`. Accuracy is
//! against the noise-free motion. Wall-clock timing lives here, never in tests.

use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::Arc;
use std::time::Instant;

use nalgebra::{UnitQuaternion, Vector3};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use crate::demo::Table;
use crate::dmp::{DmpState, FitOptions, Reproduction, Samples, StepInput};

/// Sensor noise of the benchmark's recording: position (m, per axis) and orientation (rad,
/// per axis), the level of a teleoperated or kinesthetic demonstration. This is the
/// position part, 0.2 mm.
pub const NOISE_M: f64 = 2e-4;
/// Orientation part of the recording's sensor noise (see [`NOISE_M`]): 0.2°, in rad.
pub const NOISE_RAD: f64 = 0.2 * std::f64::consts::PI / 180.0;

/// What one implementation measured on one model class.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct DmpFigures {
    /// Fitting the DMP to the 10 s demonstration, ms (median).
    pub fit_ms: f64,
    /// One integration step, ns (median over whole rollouts).
    pub rollout_ns_per_step: f64,
    /// Worst per-axis position RMSE of the rollout against the noise-free motion, m.
    pub rmse_m: f64,
    /// The same divided by the axis's range, worst axis.
    pub relative_rmse: f64,
    /// Worst orientation error against the noise-free motion, degrees (Cartesian only).
    pub max_angle_deg: Option<f64>,
}

/// sous and movement_primitives on one model class.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct Comparison {
    /// This crate's DMP on the recording.
    pub sous: DmpFigures,
    /// movement_primitives on the same file; `None` when it was not run (see
    /// [`DmpBenchReport::note`]).
    pub movement_primitives: Option<DmpFigures>,
}

/// The benchmark report.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct DmpBenchReport {
    /// Rows of the recorded demonstration (10 s at 1 kHz).
    pub samples: usize,
    /// Number of basis functions N per DMP dimension.
    pub basis: usize,
    /// Position noise added to the recording, m per axis ([`NOISE_M`]).
    pub noise_m: f64,
    /// Orientation noise added to the recording, degrees per axis ([`NOISE_RAD`]).
    pub noise_deg: f64,
    /// x, y, z only: `DMP` in movement_primitives.
    pub position: Comparison,
    /// Position and orientation: `CartesianDMP` in movement_primitives.
    pub cartesian: Comparison,
    /// Why movement_primitives was not run, or what it said.
    pub note: Option<String>,
}

impl DmpBenchReport {
    /// Human-readable lines.
    pub fn summary(&self) -> String {
        let row = |class: &str, name: &str, f: &DmpFigures| {
            let angle = f
                .max_angle_deg
                .map(|a| format!("{a:>8.3}°"))
                .unwrap_or_else(|| format!("{:>9}", "-"));
            format!(
                "{class:<10} {name:<20} {:>9.3} ms {:>9.1} ns {:>9.3} % {:>9.3} mm {angle}\n",
                f.fit_ms,
                f.rollout_ns_per_step,
                100.0 * f.relative_rmse,
                1e3 * f.rmse_m
            )
        };
        let mut out = format!(
            "DMP benchmark: {} samples (10 s at 1 kHz), noise {:.1} mm / {:.1}°, N = {} basis functions\n\
             accuracy against the noise-free motion\n\
             {:<10} {:<20} {:>12} {:>12} {:>11} {:>12} {:>9}\n",
            self.samples,
            self.noise_m * 1e3,
            self.noise_deg,
            self.basis,
            "model",
            "implementation",
            "fit",
            "rollout/step",
            "worst axis",
            "worst rmse",
            "max angle"
        );
        for (class, c) in [("position", &self.position), ("cartesian", &self.cartesian)] {
            out += &row(class, "sous", &c.sous);
            match &c.movement_primitives {
                Some(mp) => {
                    out += &row(class, "movement_primitives", mp);
                    out += &format!(
                        "{:<10} speed-up fit ×{:.1}, rollout ×{:.1}; error ×{:.1} smaller\n",
                        "",
                        mp.fit_ms / c.sous.fit_ms,
                        mp.rollout_ns_per_step / c.sous.rollout_ns_per_step,
                        mp.relative_rmse / c.sous.relative_rmse.max(f64::MIN_POSITIVE)
                    );
                }
                None => out += &format!("{class:<10} movement_primitives  not run\n"),
            }
        }
        if let Some(note) = &self.note {
            out += &format!("note: {note}\n");
        }
        out
    }
}

/// The benchmark demonstration: a 10 s reach with a lateral arc and a descent, rotating the
/// tool by ≈ 70° about a turning axis; deterministic.
pub fn bench_demo() -> Table {
    let n = 10_001;
    let mut table = Table::new(
        ["t", "x", "y", "z", "qw", "qx", "qy", "qz"]
            .iter()
            .map(|s| s.to_string())
            .collect(),
        "<bench demo>",
    );
    let q0 = UnitQuaternion::from_scaled_axis(Vector3::new(std::f64::consts::PI, 0.0, 0.0));
    for k in 0..n {
        let t = k as f64 * 1e-3;
        let u = t / 10.0;
        let s = u * u * u * (10.0 - 15.0 * u + 6.0 * u * u);
        let p = Vector3::new(
            0.4 + 0.2 * s,
            0.15 * (std::f64::consts::PI * s).sin(),
            0.35 - 0.25 * s + 0.03 * (4.0 * std::f64::consts::PI * u).sin() * u * (1.0 - u),
        );
        let q = UnitQuaternion::from_scaled_axis(Vector3::new(
            0.5 * s,
            0.4 * (std::f64::consts::PI * s).sin(),
            0.9 * s,
        )) * q0;
        table.push_row(&[t, p.x, p.y, p.z, q.w, q.i, q.j, q.k]);
    }
    table
}

/// The benchmark demonstration with sensor noise added (Gaussian, [`NOISE_M`] and
/// [`NOISE_RAD`] per axis, seeded), as a recording would hold it.
pub fn noisy(clean: &Table, seed: u64) -> Result<Table, String> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut gaussian = || {
        let (u1, u2): (f64, f64) = (rng.random::<f64>().max(1e-300), rng.random());
        (-2.0 * u1.ln()).sqrt() * (2.0 * std::f64::consts::PI * u2).cos()
    };
    let names = ["t", "x", "y", "z", "qw", "qx", "qy", "qz"];
    let cols: Vec<&[f64]> = names
        .iter()
        .map(|n| clean.require(n).map_err(|e| e.to_string()))
        .collect::<Result<_, _>>()?;
    let mut out = Table::new(names.map(String::from).to_vec(), "<noisy bench demo>");
    let mut row = [0.0; 8];
    for k in 0..clean.rows() {
        for (v, c) in row.iter_mut().zip(&cols) {
            *v = c[k];
        }
        for v in &mut row[1..4] {
            *v += NOISE_M * gaussian();
        }
        let q = crate::dmp::model::quaternion([row[4], row[5], row[6], row[7]]);
        let jitter = Vector3::new(gaussian(), gaussian(), gaussian()) * NOISE_RAD;
        let q = UnitQuaternion::from_scaled_axis(jitter) * q;
        row[4..8].copy_from_slice(&[q.w, q.i, q.j, q.k]);
        out.push_row(&row);
    }
    Ok(out)
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

/// The x, y, z columns and (when `cartesian`) the orientation of a bench table.
struct Columns<'a> {
    xyz: [&'a [f64]; 3],
    orientation: Option<Vec<UnitQuaternion<f64>>>,
}

impl<'a> Columns<'a> {
    fn of(table: &'a Table, cartesian: bool) -> Result<Self, String> {
        let col = |n: &str| table.require(n).map_err(|e| e.to_string());
        let xyz = [col("x")?, col("y")?, col("z")?];
        let orientation = if cartesian {
            let q = [col("qw")?, col("qx")?, col("qy")?, col("qz")?];
            Some(
                (0..table.rows())
                    .map(|k| crate::dmp::model::quaternion([q[0][k], q[1][k], q[2][k], q[3][k]]))
                    .collect(),
            )
        } else {
            None
        };
        Ok(Columns { xyz, orientation })
    }

    fn named(&self) -> [(&'static str, &'a [f64]); 3] {
        [("x", self.xyz[0]), ("y", self.xyz[1]), ("z", self.xyz[2])]
    }
}

/// Fits, times and measures sous on one model class.
fn measure_sous(
    noisy: &Table,
    clean: &Table,
    cartesian: bool,
) -> Result<(DmpFigures, usize), String> {
    let data = Columns::of(noisy, cartesian)?;
    let named = data.named();
    let samples = Samples {
        dt: 1e-3,
        columns: &named,
        orientation: data.orientation.as_deref(),
    };
    let options = FitOptions::default();
    let mut fits = Vec::new();
    let mut model = None;
    for _ in 0..7 {
        let start = Instant::now();
        let m = options.fit(&samples).map_err(|e| e.to_string())?;
        fits.push(start.elapsed().as_secs_f64() * 1e3);
        model = Some(m);
    }
    let model = Arc::new(model.ok_or("no fit")?);
    let steps = noisy.rows() - 1;
    let mut per_step = Vec::new();
    for _ in 0..5 {
        let mut state = DmpState::new(model.clone());
        let start = Instant::now();
        for _ in 0..steps {
            state.step(1e-3, &StepInput::default());
        }
        per_step.push(start.elapsed().as_secs_f64() * 1e9 / steps as f64);
        std::hint::black_box(state.position());
    }
    let truth = Columns::of(clean, cartesian)?;
    let truth_named = truth.named();
    let reference = Samples {
        dt: 1e-3,
        columns: &truth_named,
        orientation: truth.orientation.as_deref(),
    };
    let r = Reproduction::measure(&model, &reference).map_err(|e| e.to_string())?;
    let figures = DmpFigures {
        fit_ms: median(fits),
        rollout_ns_per_step: median(per_step),
        rmse_m: r.axes.iter().map(|a| a.rmse).fold(0.0, f64::max),
        relative_rmse: r.worst_relative_rmse(),
        max_angle_deg: r.orientation.map(|o| o.max_deg),
    };
    Ok((figures, model.basis.len()))
}

/// Runs the benchmark; `python` is the interpreter used for movement_primitives.
pub fn bench_dmp(python: &str) -> Result<DmpBenchReport, String> {
    let clean = bench_demo();
    let recorded = noisy(&clean, 2026)?;
    let (position, basis) = measure_sous(&recorded, &clean, false)?;
    let (cartesian, _) = measure_sous(&recorded, &clean, true)?;
    let (peer, note) = match run_movement_primitives(python, &recorded, &clean) {
        Ok(p) => (Some(p), None),
        Err(why) => (None, Some(why)),
    };
    let (mp_position, mp_cartesian) = match peer {
        Some((p, c)) => (Some(p), Some(c)),
        None => (None, None),
    };
    Ok(DmpBenchReport {
        samples: recorded.rows(),
        basis,
        noise_m: NOISE_M,
        noise_deg: NOISE_RAD.to_degrees(),
        position: Comparison {
            sous: position,
            movement_primitives: mp_position,
        },
        cartesian: Comparison {
            sous: cartesian,
            movement_primitives: mp_cartesian,
        },
        note,
    })
}

/// The comparison script shipped in `skills/benches/`.
pub fn comparison_script() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("benches")
        .join("movement_primitives_bench.py")
}

fn run_movement_primitives(
    python: &str,
    noisy: &Table,
    clean: &Table,
) -> Result<(DmpFigures, DmpFigures), String> {
    let dir = std::env::temp_dir().join(format!("sous-bench-dmp-{}", std::process::id()));
    std::fs::create_dir_all(&dir).map_err(|e| e.to_string())?;
    let (noisy_path, clean_path) = (dir.join("noisy.csv"), dir.join("clean.csv"));
    let written = noisy
        .write(&noisy_path)
        .and_then(|_| clean.write(&clean_path))
        .map_err(|e| e.to_string());
    let output = written.and_then(|_| {
        Command::new(python)
            .arg(comparison_script())
            .arg(&noisy_path)
            .arg(&clean_path)
            .output()
            .map_err(|e| {
                format!("`{python}` could not be started ({e}): install python3 to compare")
            })
    });
    let _ = std::fs::remove_dir_all(&dir);
    let output = output?;
    if !output.status.success() {
        let err = String::from_utf8_lossy(&output.stderr);
        let last = err.lines().last().unwrap_or("").trim().to_string();
        return Err(format!("movement_primitives did not run ({last}); `pip install movement_primitives` to compare"));
    }
    let v: serde_json::Value = serde_json::from_slice(&output.stdout)
        .map_err(|e| format!("unreadable output of the comparison script: {e}"))?;
    let figures = |class: &str| -> Result<DmpFigures, String> {
        let o = v
            .get(class)
            .ok_or_else(|| format!("the comparison script gave no `{class}`"))?;
        let num = |k: &str| {
            o.get(k)
                .and_then(|x| x.as_f64())
                .ok_or_else(|| format!("the comparison script gave no `{class}.{k}`"))
        };
        Ok(DmpFigures {
            fit_ms: num("fit_ms")?,
            rollout_ns_per_step: num("rollout_ns_per_step")?,
            rmse_m: num("rmse_m")?,
            relative_rmse: num("relative_rmse")?,
            max_angle_deg: o.get("max_angle_deg").and_then(|x| x.as_f64()),
        })
    };
    Ok((figures("position")?, figures("cartesian")?))
}
