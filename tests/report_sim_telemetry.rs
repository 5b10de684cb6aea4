//! Telemetry and figures from the simulated cell: the arm approaches the table and presses the
//! rolling pin down with 10 N; the CSV, its statistics and the force/position figure come out
//! of the real control loop, and the same scene gives the same bytes twice.

use std::fs;
use std::path::Path;

mod common;
use common::OutDir;

use nalgebra::{Isometry3, Translation3, Vector3, Vector6};
use sous_report::figures::force_position_plot;
use sous_report::plots::EventMarker;
use sous_report::{ExistingRun, RunOutputs, TelemetryRecord, TelemetrySample};
use sous_sim::{Cell, Scene};
use sous_skills::{Gains, MotionGenerator, MotionStatus, Robot, RobotState, Setpoint};

const SCENE: &str = include_str!("../trees/scenes/arm_default.yaml");
/// Control steps per telemetry row: 1 kHz control, 100 Hz telemetry.
const DECIMATION: usize = 10;

/// A straight minimum-jerk move to `to` in `duration` s, then `push` (world wrench the robot
/// exerts, N) ramped in over 0.5 s and held.
struct StraightPress {
    from: Isometry3<f64>,
    to: Vector3<f64>,
    duration: f64,
    t: f64,
    gains: Gains,
    push: Vector6<f64>,
}

impl MotionGenerator for StraightPress {
    fn step(&mut self, _state: &RobotState, dt: f64) -> Setpoint {
        self.t += dt;
        let s = (self.t / self.duration).clamp(0.0, 1.0);
        let blend = 10.0 * s.powi(3) - 15.0 * s.powi(4) + 6.0 * s.powi(5);
        let start = self.from.translation.vector;
        let position = start + (self.to - start) * blend;
        let mut sp = Setpoint::hold(
            Isometry3::from_parts(Translation3::from(position), self.from.rotation),
            self.gains,
        );
        sp.wrench = self.push * ((self.t - self.duration) / 0.5).clamp(0.0, 1.0);
        sp
    }
    fn status(&self) -> MotionStatus {
        MotionStatus::Running {
            progress: (self.t / self.duration).min(1.0),
        }
    }
    fn name(&self) -> &str {
        "straight_press"
    }
}

fn record(cell: &mut Cell, writer: &mut sous_report::TelemetryWriter, node: &str, seconds: f64) {
    let steps = (seconds * 1000.0).round() as usize;
    for i in 1..=steps {
        cell.step();
        if i % DECIMATION == 0 {
            let sp = cell.setpoint().pose.translation.vector;
            let sample =
                TelemetrySample::from_robot_state(cell.state(), [sp.x, sp.y, sp.z], node, vec![]);
            writer.write(&sample).expect("telemetry row");
        }
    }
}

/// Approach 1 cm above the table (5 s: the last 5 cm at most 2 cm/s, the scene's approach
/// zone; settle 1 s), then press 10 N for 2 s.
fn press_run(dir: &Path) -> TelemetryRecord {
    let mut scene = Scene::from_yaml(SCENE, "arm_default.yaml").expect("scene");
    scene.board = None;
    let mut cell = Cell::builder(scene).build().expect("cell");
    let mut outputs = RunOutputs::create(dir, ExistingRun::Refuse).expect("outputs");
    let mut telemetry = outputs.telemetry(&[]).expect("telemetry").keep_samples();
    let touching = cell.table().top_z + 0.025;
    let start = cell.state().tcp;
    let above = Vector3::new(
        start.translation.x + 0.1,
        start.translation.y,
        touching + 0.01,
    );
    let gains = cell.scene().arm.gains.gains();
    let approach = StraightPress {
        from: start,
        to: above,
        duration: 5.0,
        t: 0.0,
        gains,
        push: Vector6::zeros(),
    };
    cell.execute(Box::new(approach)).expect("approach");
    record(&mut cell, &mut telemetry, "approach", 6.0);
    let mut push = Vector6::zeros();
    push[2] = -10.0;
    let press = StraightPress {
        from: cell.state().tcp,
        to: Vector3::new(above.x, above.y, touching),
        duration: 1.0,
        t: 0.0,
        gains: Gains {
            translational: Vector3::new(1000.0, 1000.0, 200.0),
            ..gains
        },
        push,
    };
    cell.execute(Box::new(press)).expect("press");
    record(&mut cell, &mut telemetry, "press", 2.5);
    assert!(cell.stop_reason().is_none(), "{:?}", cell.stop_reason());
    let rec = telemetry.finish().expect("telemetry finished");
    let phases = vec![
        EventMarker {
            x: 0.0,
            label: "approach".to_string(),
        },
        EventMarker {
            x: 6.0,
            label: "press".to_string(),
        },
    ];
    let plot = force_position_plot(&rec.samples, &phases)
        .render()
        .expect("figure");
    outputs
        .save_plot("force_position", &plot)
        .expect("plot saved");
    rec
}

#[test]
fn pressing_ten_newtons_is_recorded_and_reproducible() {
    let (a, b) = (OutDir::new("a"), OutDir::new("b"));
    let rec = press_run(&a);
    assert_eq!(rec.rows, 850);
    // The last half second: the F/T sensor reads the 10 N press (sign: the table pushes up).
    let tail = &rec.samples[rec.samples.len() - 50..];
    let mean_fz = tail.iter().map(|s| s.wrench[2]).sum::<f64>() / tail.len() as f64;
    assert!((mean_fz - 10.0).abs() < 0.5, "mean f_z {mean_fz:.3} N");
    assert!(
        rec.max_force_n >= mean_fz && rec.max_force_n < 20.0,
        "{}",
        rec.max_force_n
    );
    assert!(tail.iter().all(|s| s.node == "press"));
    // The setpoint column holds the commanded height: touching, 2.5 cm above the table top.
    assert!(tail.iter().all(|s| (s.setpoint[2] - 0.025).abs() < 1e-9));

    press_run(&b);
    for f in ["telemetry.csv", "plots/force_position.png"] {
        let (x, y) = (fs::read(a.join(f)), fs::read(b.join(f)));
        assert!(
            x.is_ok() && x.ok() == y.ok(),
            "{f} differs between identical runs"
        );
    }
}
