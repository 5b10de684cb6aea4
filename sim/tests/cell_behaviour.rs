//! The cell as the engine and the skills use it: deterministic runs, the scripted board
//! disturbance, contact models reachable by type, hybrid force/position control on the table,
//! withdraw and the safety stop's effect on `execute`.

use nalgebra::{Isometry3, Translation3, Vector3};
use sous_engine::World;
use sous_sim::contact::{ContactModel, ToolState, Wrench};
use sous_sim::{Cell, Scene};
use sous_skills::control::{
    Admittance, AdmittanceState, HybridAxis, HybridForcePosition, HybridState,
};
use sous_skills::{Gains, MotionGenerator, MotionStatus, Robot, RobotError, RobotState, Setpoint};

const DEFAULT: &str = include_str!("../../trees/scenes/arm_default.yaml");

fn scene() -> Scene {
    Scene::from_yaml(DEFAULT, "arm_default.yaml").expect("default scene")
}

/// Counts its steps and remembers the last tool pose it saw.
#[derive(Default)]
struct Recorder {
    steps: u64,
    last_z: f64,
}

impl ContactModel for Recorder {
    fn step(&mut self, tool: &ToolState, _dt: f64) -> Wrench {
        self.steps += 1;
        self.last_z = tool.pose.translation.z;
        Wrench::zeros()
    }
}

/// Moves the setpoint to `to` at constant speed, then holds (runs forever).
struct Glide {
    from: Vector3<f64>,
    to: Vector3<f64>,
    rotation: nalgebra::UnitQuaternion<f64>,
    duration: f64,
    t: f64,
    gains: Gains,
}

impl Glide {
    fn setpoint(&mut self, dt: f64) -> Setpoint {
        self.t += dt;
        let s = (self.t / self.duration).min(1.0);
        let p = self.from + (self.to - self.from) * s;
        let mut sp = Setpoint::hold(
            Isometry3::from_parts(Translation3::from(p), self.rotation),
            self.gains,
        );
        if s < 1.0 {
            sp.twist
                .fixed_rows_mut::<3>(0)
                .copy_from(&((self.to - self.from) / self.duration));
        }
        sp
    }
}

impl MotionGenerator for Glide {
    fn step(&mut self, _state: &RobotState, dt: f64) -> Setpoint {
        self.setpoint(dt)
    }
    fn status(&self) -> MotionStatus {
        MotionStatus::Running {
            progress: (self.t / self.duration).min(1.0),
        }
    }
    fn name(&self) -> &str {
        "glide"
    }
}

fn glide(cell: &Cell, to: Vector3<f64>, duration: f64) -> Glide {
    Glide {
        from: cell.state().tcp.translation.vector,
        to,
        rotation: cell.state().tcp.rotation,
        duration,
        t: 0.0,
        gains: cell.scene().arm.gains.gains(),
    }
}

/// A glide whose z axis is force-regulated by the hybrid law (seed 003 §3.3).
struct HybridGlide {
    glide: Glide,
    law: HybridForcePosition,
    state: HybridState,
    force: f64,
}

impl MotionGenerator for HybridGlide {
    fn step(&mut self, state: &RobotState, dt: f64) -> Setpoint {
        let sp = self.glide.setpoint(dt);
        self.law.filter(&mut self.state, &sp, self.force, state, dt)
    }
    fn status(&self) -> MotionStatus {
        MotionStatus::Running { progress: 0.0 }
    }
    fn name(&self) -> &str {
        "hybrid_glide"
    }
}

/// A constant force on the TCP (world, N).
struct ConstantPush(Vector3<f64>);

impl ContactModel for ConstantPush {
    fn step(&mut self, _tool: &ToolState, _dt: f64) -> Wrench {
        Wrench::new(self.0.x, self.0.y, self.0.z, 0.0, 0.0, 0.0)
    }
}

/// Holds a pose through an admittance (seed 000 eq. 4) with zero desired force.
struct AdmittanceHold {
    setpoint: Setpoint,
    law: Admittance,
    state: AdmittanceState,
}

impl MotionGenerator for AdmittanceHold {
    fn step(&mut self, state: &RobotState, dt: f64) -> Setpoint {
        let measured = state.wrench.fixed_rows::<3>(0).into_owned();
        self.law.filter(
            &mut self.state,
            &self.setpoint,
            &Vector3::zeros(),
            &measured,
            dt,
        )
    }
    fn status(&self) -> MotionStatus {
        MotionStatus::Running { progress: 0.0 }
    }
    fn name(&self) -> &str {
        "admittance_hold"
    }
}

#[test]
fn admittance_in_series_with_impedance_yields_the_sum_of_compliances() {
    let mut s = scene();
    s.ft_sensor.force_noise_std = 0.0;
    let mut cell = Cell::builder(s).build().expect("cell");
    let hold = cell.state().tcp;
    let gains = Gains {
        translational: Vector3::repeat(2000.0),
        ..cell.scene().arm.gains.gains()
    };
    let k_d = 500.0;
    let generator = AdmittanceHold {
        setpoint: Setpoint::hold(hold, gains),
        law: Admittance::critically_damped(Vector3::repeat(2.0), Vector3::repeat(k_d)),
        state: AdmittanceState::default(),
    };
    cell.execute(Box::new(generator)).expect("execute");
    cell.add_contact_model(ConstantPush(Vector3::new(0.0, 10.0, 0.0)));
    cell.advance(3.0).expect("advance");
    let moved = cell.state().tcp.translation.y - hold.translation.y;
    let expect = 10.0 / k_d + 10.0 / 2000.0;
    assert!(
        (moved - expect).abs() < 0.05 * expect,
        "moved {:.3} mm, expected {:.3} mm",
        moved * 1e3,
        expect * 1e3
    );
}

#[test]
fn the_ft_sensor_reads_rapier_contact_with_an_obstacle() {
    // A rigid wall 1 cm in front of the tool (+x); the setpoint glides 1 cm into it, so at
    // rest the arm pushes the wall with K·(x_sp − x) and the sensor must read that. Rigid
    // contact turns the touch itself into a one-step impulse spike (m·Δv/dt), so this scene's
    // force limit is raised out of the way: the static reading is what is checked here.
    let mut s = scene();
    s.board = None;
    s.ft_sensor.force_noise_std = 0.0;
    s.limits.contact_force = 500.0;
    let probe = Cell::builder(s.clone()).build().expect("cell");
    let tcp = probe.state().tcp.translation.vector;
    // How far the pin (radius 0.025 m, length 0.3 m) reaches along world x from the TCP.
    let axis = probe.tool_state().pose.rotation * Vector3::x();
    let extent = 0.15 * axis.x.abs() + 0.025 * (1.0 - axis.x * axis.x).sqrt();
    let wall_x = tcp.x + extent + 0.01;
    let mut cell = Cell::builder(s)
        .obstacle(
            Vector3::new(0.05, 0.3, 0.3),
            Isometry3::translation(wall_x + 0.05, tcp.y, tcp.z),
        )
        .build()
        .expect("cell");
    let k = 500.0;
    let mut g = glide(&cell, tcp + Vector3::new(0.02, 0.0, 0.0), 2.0);
    g.gains.translational = Vector3::repeat(k);
    cell.execute(Box::new(g)).expect("execute");
    cell.advance(4.0).expect("advance");
    let x = cell.state().tcp.translation.x;
    let sp = cell.setpoint().pose.translation.x;
    let expect = k * (sp - x);
    let read = -cell.state().wrench.x;
    assert!(
        expect > 2.0,
        "the tool did not reach the wall: push {expect:.3} N"
    );
    assert!(
        (read - expect).abs() < 0.05 * expect,
        "F/T reads {read:.3} N, the arm pushes {expect:.3} N"
    );
}

#[test]
fn the_chain_integrator_refuses_rigid_obstacles_it_cannot_feel() {
    let mut s = scene();
    s.arm.integrator = sous_sim::scene::ArmIntegrator::Chain;
    let refused = Cell::builder(s)
        .obstacle(
            Vector3::new(0.05, 0.05, 0.05),
            Isometry3::translation(0.8, 0.0, 0.3),
        )
        .build();
    match refused {
        Err(e) => assert!(e.to_string().contains("integrator: rapier"), "{e}"),
        Ok(_) => panic!("a chain-integrated cell took a rigid obstacle"),
    }
}

/// Holds a TCP position with no rotational stiffness and twists the tool about world z
/// with a feed-forward torque (N·m).
struct Twist(Isometry3<f64>, f64);

impl MotionGenerator for Twist {
    fn step(&mut self, state: &RobotState, _dt: f64) -> Setpoint {
        let gains = Gains {
            rotational: Vector3::zeros(),
            ..Gains::default()
        };
        let pose = Isometry3::from_parts(self.0.translation, state.tcp.rotation);
        let mut sp = Setpoint::hold(pose, gains);
        sp.wrench[5] = self.1;
        sp
    }
    fn status(&self) -> MotionStatus {
        MotionStatus::Running { progress: 0.0 }
    }
    fn name(&self) -> &str {
        "twist"
    }
}

#[test]
fn a_chain_integrated_joint_stops_at_its_limit() {
    // Joint 7 (±2.8973 rad) turns the flange about the vertical; twisted by 2 N·m for 3 s it
    // runs into a stop, where the chain must hold it, as Rapier's limit constraint does.
    let mut s = scene();
    s.arm.integrator = sous_sim::scene::ArmIntegrator::Chain;
    let mut cell = Cell::builder(s).build().expect("cell");
    let hold = cell.state().tcp;
    cell.execute(Box::new(Twist(hold, 2.0))).expect("execute");
    cell.advance(3.0).expect("advance");
    let q7 = cell.state().q[6];
    let limit = 2.8973;
    assert!(
        q7.abs() <= limit + 1e-9,
        "joint 7 at {q7} rad, past ±{limit}"
    );
    assert!(
        q7.abs() > limit - 1e-3,
        "joint 7 at {q7} rad: not at its stop"
    );
    assert!(
        cell.state().dq[6].abs() < 1e-9,
        "joint 7 still turns at its stop"
    );
    // Rapier's multibody, twisted alike, rests at the same stop.
    let mut rapier = Cell::builder(scene()).build().expect("cell");
    rapier.execute(Box::new(Twist(hold, 2.0))).expect("execute");
    rapier.advance(3.0).expect("advance");
    let r7 = rapier.state().q[6];
    assert!(
        (r7 - q7).abs() < 0.01,
        "Rapier's joint 7 at {r7} rad, the chain's at {q7}"
    );
}

/// Emits NaN after a while.
struct Faulty(u32);

impl MotionGenerator for Faulty {
    fn step(&mut self, state: &RobotState, _dt: f64) -> Setpoint {
        self.0 += 1;
        let mut sp = Setpoint::hold(state.tcp, Gains::default());
        if self.0 > 10 {
            sp.wrench[0] = f64::NAN;
        }
        sp
    }
    fn status(&self) -> MotionStatus {
        MotionStatus::Running { progress: 0.0 }
    }
    fn name(&self) -> &str {
        "faulty"
    }
}

#[test]
fn a_non_finite_setpoint_fails_the_generator_and_the_arm_holds() {
    let mut cell = Cell::builder(scene()).build().expect("cell");
    let start = cell.state().tcp.translation.vector;
    cell.execute(Box::new(Faulty(0))).expect("execute");
    cell.advance(0.5).expect("advance");
    match cell.motion_status() {
        MotionStatus::Failed(reason) => assert!(reason.starts_with("invalid_setpoint"), "{reason}"),
        other => panic!("expected invalid_setpoint, got {other:?}"),
    }
    assert!(cell.torques().iter().all(|t| t.is_finite()));
    assert!((cell.state().tcp.translation.vector - start).norm() < 1e-3);
}

#[test]
fn same_scene_and_seed_give_identical_runs() {
    let run = |seed: u64| {
        let mut s = scene();
        s.seed = seed;
        let mut cell = Cell::builder(s).build().expect("cell");
        let target = cell.state().tcp.translation.vector + Vector3::new(0.05, -0.05, -0.05);
        let g = glide(&cell, target, 0.5);
        cell.execute(Box::new(g)).expect("execute");
        cell.advance(0.6).expect("advance");
        *cell.state()
    };
    let a = run(7);
    let b = run(7);
    assert_eq!(a, b, "same seed, different runs");
    // The seed reaches the sensor noise: another seed reads differently.
    let c = run(8);
    assert_ne!(a.wrench, c.wrench);
    assert_eq!(
        a.q, c.q,
        "noise must not reach the arm while nothing is in contact"
    );
}

#[test]
fn the_board_slides_three_centimetres_at_six_seconds() {
    let mut cell = Cell::builder(scene()).build().expect("cell");
    let start = cell.board().expect("board").pose.translation.vector;
    cell.advance(5.9).expect("advance");
    assert_eq!(cell.board().expect("board").pose.translation.vector, start);
    cell.advance(0.4).expect("advance");
    let moved = cell.board().expect("board").pose.translation.vector - start;
    assert!(
        (moved - Vector3::new(0.0, 0.03, 0.0)).norm() < 1e-12,
        "{moved}"
    );
}

#[test]
fn contact_models_are_stepped_every_control_step_and_reachable_by_type() {
    let mut cell = Cell::builder(scene()).build().expect("cell");
    let handle = cell.add_contact_model(Recorder::default());
    cell.advance(0.25).expect("advance");
    let rec = cell.contact_model(handle).expect("recorder");
    assert_eq!(rec.steps, 250);
    assert!((rec.last_z - cell.state().tcp.translation.z).abs() < 1e-12);
    assert!(
        cell.advance(0.0105).is_err(),
        "half a control step must be refused"
    );
}

#[test]
fn hybrid_control_regulates_the_pressing_force_while_gliding() {
    let mut s = scene();
    s.board = None;
    let mut cell = Cell::builder(s).build().expect("cell");
    let touching = cell.table().top_z + 0.025;
    let start = cell.state().tcp.translation.vector;
    let above = Vector3::new(start.x + 0.1, start.y, touching + 0.005);
    let g = glide(&cell, above, 3.0);
    cell.execute(Box::new(g)).expect("approach");
    cell.advance(3.5).expect("advance");
    let law = HybridForcePosition {
        axis: HybridAxis::Z,
        proportional: 0.2,
        integral: 5.0,
        damping: 400.0,
        integral_limit: 10.0,
    };
    let along = Vector3::new(above.x, above.y + 0.08, above.z);
    let hybrid = HybridGlide {
        glide: glide(&cell, along, 2.0),
        law,
        state: HybridState::default(),
        force: -8.0,
    };
    cell.execute(Box::new(hybrid)).expect("hybrid");
    cell.advance(1.5).expect("advance");
    let (mut sum, n) = (0.0, 500);
    for _ in 0..n {
        cell.step();
        sum += cell.state().wrench[2];
    }
    let mean = sum / n as f64;
    assert!(cell.stop_reason().is_none(), "{:?}", cell.stop_reason());
    assert!(
        (mean - 8.0).abs() < 0.5,
        "regulated force {mean:.3} N, wanted 8 N"
    );
    let y = cell.state().tcp.translation.y;
    assert!(
        (y - along.y).abs() < 5e-3,
        "y = {y:.4} m, setpoint {:.4} m",
        along.y
    );
}

#[test]
fn withdraw_holds_the_pose_and_a_safety_stop_refuses_new_motions() {
    let mut cell = Cell::builder(scene()).build().expect("cell");
    let target = cell.state().tcp.translation.vector + Vector3::new(0.0, 0.1, 0.0);
    let g = glide(&cell, target, 1.0);
    cell.execute(Box::new(g)).expect("execute");
    cell.advance(0.5).expect("advance");
    cell.withdraw();
    cell.advance(0.5).expect("advance");
    let held = cell.state().tcp.translation.vector;
    cell.advance(1.0).expect("advance");
    assert!((cell.state().tcp.translation.vector - held).norm() < 1e-3);

    // Too fast: 0.4 m in 0.2 s trips the 0.5 m/s speed limit.
    let far = held + Vector3::new(0.0, -0.4, 0.0);
    let g = glide(&cell, far, 0.2);
    cell.execute(Box::new(g)).expect("execute");
    cell.advance(0.5).expect("advance");
    match cell.motion_status() {
        MotionStatus::Failed(reason) => assert!(reason.starts_with("speed_limit"), "{reason}"),
        other => panic!("expected speed_limit, got {other:?}"),
    }
    let again = glide(&cell, far, 2.0);
    assert!(matches!(
        cell.execute(Box::new(again)),
        Err(RobotError::Stopped(_))
    ));
    cell.clear_stop();
    let again = glide(&cell, far, 2.0);
    assert!(cell.execute(Box::new(again)).is_ok());
}

#[test]
fn after_a_force_stop_the_arm_rests_without_pressing() {
    let mut s = scene();
    s.board = None;
    let mut cell = Cell::builder(s).build().expect("cell");
    let touching = cell.table().top_z + 0.025;
    let start = cell.state().tcp.translation.vector;
    let mut g = glide(
        &cell,
        Vector3::new(start.x + 0.1, start.y, touching - 0.1),
        3.0,
    );
    g.gains.translational = Vector3::repeat(3000.0);
    cell.execute(Box::new(g)).expect("execute");
    cell.advance(7.0).expect("advance");
    let reason = cell
        .stop_reason()
        .expect("the plunge was not stopped")
        .to_string();
    assert!(reason.starts_with("force_limit"), "{reason}");
    cell.advance(3.0).expect("advance");
    let f = cell.contact_wrench().fixed_rows::<3>(0).norm();
    assert!(f < 5.0, "still pressing {f:.2} N after the stop");
    assert!(cell.state().tcp.translation.z > cell.table().top_z);
}
