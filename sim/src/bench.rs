//! Speed of the simulated control loop, for `sous bench control`: simulated seconds per wall
//! second (single thread, 1 kHz control) with the arm holding a pose and tracking a move.
//! The only place in the crate that reads the wall clock; nothing simulated depends on it.

use std::time::Instant;

use nalgebra::{Isometry3, Translation3, Vector3};
use sous_skills::{MotionGenerator, MotionStatus, Robot, RobotState, Setpoint};

use crate::cell::{Cell, CellError};
use crate::scene::{ArmIntegrator, Scene};

/// One benchmark measurement.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RealtimeFactor {
    /// Simulated time, s.
    pub simulated: f64,
    /// Wall time it took, s.
    pub wall: f64,
    /// CPU time the benchmarking thread got, s, where the OS reports it (Linux): on a
    /// machine shared with other work this, not `wall`, is the loop's own cost.
    pub cpu: Option<f64>,
    /// Control steps run.
    pub steps: u64,
}

impl RealtimeFactor {
    /// Simulated seconds per wall second.
    pub fn factor(&self) -> f64 {
        self.simulated / self.wall.max(1e-12)
    }

    /// Simulated seconds per second of CPU time, where known.
    pub fn cpu_factor(&self) -> Option<f64> {
        self.cpu.map(|c| self.simulated / c.max(1e-12))
    }

    /// Wall time per control step, µs.
    pub fn step_micros(&self) -> f64 {
        self.wall * 1e6 / self.steps.max(1) as f64
    }
}

/// CPU time of the calling thread, s: the first field of Linux's
/// `/proc/thread-self/schedstat` (ns on the CPU). None where that file does not exist.
fn thread_cpu_time() -> Option<f64> {
    let text = std::fs::read_to_string("/proc/thread-self/schedstat").ok()?;
    let ns: f64 = text.split_whitespace().next()?.parse().ok()?;
    Some(ns * 1e-9)
}

fn time_steps(cell: &mut Cell, seconds: f64) -> RealtimeFactor {
    let steps = (seconds / crate::cell::CONTROL_DT).round() as u64;
    let cpu_start = thread_cpu_time();
    let start = Instant::now();
    for _ in 0..steps {
        cell.step();
    }
    let wall = start.elapsed().as_secs_f64();
    let cpu = match (cpu_start, thread_cpu_time()) {
        (Some(a), Some(b)) => Some(b - a),
        _ => None,
    };
    RealtimeFactor {
        simulated: steps as f64 * crate::cell::CONTROL_DT,
        wall,
        cpu,
        steps,
    }
}

/// `scene`'s cell with its arm integrated by `integrator`.
fn cell(scene: &Scene, integrator: ArmIntegrator) -> Result<Cell, CellError> {
    let mut scene = scene.clone();
    scene.arm.integrator = integrator;
    Cell::builder(scene).build()
}

/// The arm holding its start pose for `seconds` of simulated time.
pub fn realtime_factor_hold(
    scene: &Scene,
    seconds: f64,
    integrator: ArmIntegrator,
) -> Result<RealtimeFactor, CellError> {
    let mut cell = cell(scene, integrator)?;
    Ok(time_steps(&mut cell, seconds))
}

/// Rapier's own share of the loop: the scene's arm and tool as the cell builds them, alone in
/// a Rapier world with the cell's integration parameters, held by gravity torques; only
/// setting the torques, `PhysicsWorld::step` and reading the joints back are timed, so this
/// is the least any loop stepping this multibody in Rapier can cost.
pub fn rapier_multibody_alone(scene: &Scene, seconds: f64) -> Result<RealtimeFactor, CellError> {
    use crate::arm::multibody::ArmMultibody;
    let (_, kinematics, inertia) =
        crate::cell::arm_with_tool(scene, &crate::arm::ArmModel::panda());
    let mut world = crate::cell::physics_world();
    let mut q = sous_skills::JointVector::from(scene.arm.initial_joints);
    let arm = ArmMultibody::insert(&mut world, &kinematics, &inertia.links, &q)?;
    let mut dq = sous_skills::JointVector::zeros();
    let steps = (seconds / crate::cell::CONTROL_DT).round() as u64;
    let (mut wall, cpu_start) = (0.0, thread_cpu_time());
    let mut untimed = 0.0;
    for _ in 0..steps {
        let before = Instant::now();
        let frames = kinematics.frames(&q);
        let tau = inertia.gravity_torques(&frames, &crate::cell::GRAVITY);
        let axes: [Vector3<f64>; sous_skills::DOF] =
            std::array::from_fn(|i| frames.links[i].rotation * Vector3::z());
        let start = Instant::now();
        untimed += (start - before).as_secs_f64();
        arm.set_torques(&mut world, &tau, &axes);
        world.step();
        arm.read_joints(&world, &mut q, &mut dq);
        wall += start.elapsed().as_secs_f64();
    }
    let cpu = match (cpu_start, thread_cpu_time()) {
        // The thread's CPU time less the untimed torque computation.
        (Some(a), Some(b)) => Some(b - a - untimed),
        _ => None,
    };
    Ok(RealtimeFactor {
        simulated: steps as f64 * crate::cell::CONTROL_DT,
        wall,
        cpu,
        steps,
    })
}

/// Back-and-forth ±10 cm along y, sinusoidal with period 2 s (setpoint velocity fed forward).
struct Shuttle {
    centre: Isometry3<f64>,
    t: f64,
    gains: sous_skills::Gains,
}

impl MotionGenerator for Shuttle {
    fn step(&mut self, _state: &RobotState, dt: f64) -> Setpoint {
        self.t += dt;
        let w = std::f64::consts::PI;
        let offset = Vector3::new(0.0, 0.1 * (w * self.t).sin(), 0.0);
        let pose = Isometry3::from_parts(
            Translation3::from(self.centre.translation.vector + offset),
            self.centre.rotation,
        );
        let mut sp = Setpoint::hold(pose, self.gains);
        sp.twist[1] = 0.1 * w * (w * self.t).cos();
        sp
    }

    fn status(&self) -> MotionStatus {
        MotionStatus::Running { progress: 0.0 }
    }

    fn name(&self) -> &str {
        "bench:shuttle"
    }
}

/// The arm tracking a continuous ±10 cm move for `seconds` of simulated time.
pub fn realtime_factor_track(
    scene: &Scene,
    seconds: f64,
    integrator: ArmIntegrator,
) -> Result<RealtimeFactor, CellError> {
    let mut cell = cell(scene, integrator)?;
    let shuttle = Shuttle {
        centre: cell.state().tcp,
        t: 0.0,
        gains: scene.arm.gains.gains(),
    };
    // A fresh cell is never stopped, so execute cannot refuse.
    let _ = cell.execute(Box::new(shuttle));
    Ok(time_steps(&mut cell, seconds))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn benchmarks_count_the_simulated_time_they_ran() {
        let scene = Scene::from_yaml(include_str!("../../trees/scenes/arm_default.yaml"), "s")
            .expect("scene");
        for integrator in [ArmIntegrator::Rapier, ArmIntegrator::Chain] {
            let hold = realtime_factor_hold(&scene, 0.05, integrator).expect("hold");
            assert_eq!(hold.steps, 50);
            assert!((hold.simulated - 0.05).abs() < 1e-12);
            let track = realtime_factor_track(&scene, 0.05, integrator).expect("track");
            assert_eq!(track.steps, 50);
            assert!(track.wall > 0.0 && track.factor() > 0.0);
        }
        let alone = rapier_multibody_alone(&scene, 0.05).expect("rapier alone");
        assert_eq!(alone.steps, 50);
        assert!(alone.wall > 0.0);
    }

    #[test]
    fn the_chain_integrator_tracks_as_the_rapier_arm_does() {
        // The same shuttle, controller and sensor on both integrators: over 3 s (1.5 periods
        // of ±10 cm at up to 0.31 m/s) the TCP paths agree within 0.05 mm (measured 0.007 mm).
        let scene = Scene::from_yaml(include_str!("../../trees/scenes/arm_default.yaml"), "s")
            .expect("scene");
        let mut cells = [ArmIntegrator::Rapier, ArmIntegrator::Chain].map(|i| {
            let mut c = cell(&scene, i).expect("cell");
            let shuttle = Shuttle {
                centre: c.state().tcp,
                t: 0.0,
                gains: scene.arm.gains.gains(),
            };
            let _ = c.execute(Box::new(shuttle));
            c
        });
        let (mut worst, mut travel): (f64, f64) = (0.0, 0.0);
        let start = cells[0].state().tcp.translation.vector;
        for _ in 0..3000 {
            for c in cells.iter_mut() {
                c.step();
            }
            let [a, b] = &cells;
            let (pa, pb) = (
                a.state().tcp.translation.vector,
                b.state().tcp.translation.vector,
            );
            worst = worst.max((pa - pb).norm());
            travel = travel.max((pa - start).norm());
        }
        assert!(travel > 0.09, "the shuttle moved the TCP only {travel} m");
        assert!(worst < 5e-5, "TCP paths differ by up to {worst} m");
    }
}
