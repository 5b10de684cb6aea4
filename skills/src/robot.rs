//! The robot as the skills see it: measured state in, motion generators out. The simulated
//! cell implements it; a real arm later implements the same trait and nothing above changes.

use nalgebra::{Isometry3, SVector, Vector6};

use crate::motion::{MotionGenerator, MotionStatus};
use crate::tool::ToolShape;

/// Number of joints of the arm (a Panda-like 7-DoF arm).
pub const DOF: usize = 7;

/// Joint-space vector.
pub type JointVector = SVector<f64, DOF>;

/// What the robot measured at the last control step. Frames: world.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RobotState {
    /// Simulation (or robot) time, s.
    pub time: f64,
    /// Joint positions, rad.
    pub q: JointVector,
    /// Joint velocities, rad/s.
    pub dq: JointVector,
    /// Tool centre point pose.
    pub tcp: Isometry3<f64>,
    /// TCP twist `[v; ω]`, m/s and rad/s.
    pub tcp_twist: Vector6<f64>,
    /// Filtered F/T sensor reading: wrench `[f; τ]` the environment exerts on the tool, N and
    /// N·m, expressed in the world frame at the TCP. Pressing down on a table reads `f.z > 0`.
    pub wrench: Vector6<f64>,
}

/// Why the robot refused a request.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum RobotError {
    /// There is no robot in this world (a tree test without `world: sim`).
    #[error(
        "no robot in this world: mock the node in the test, or run the case with `world: sim`"
    )]
    Unavailable,
    /// The safety layer stopped the arm and it needs a reset before moving again.
    #[error("robot stopped by the safety layer: {0}")]
    Stopped(String),
    /// Any other refusal (e.g. a robot that cannot recover from a safety stop); the message
    /// says why. Nodes report it as `robot_error`.
    #[error("{0}")]
    Other(String),
}

/// A robot that runs one motion generator at a time under Cartesian impedance control, with
/// safety limits enforced below it.
pub trait Robot {
    /// The latest measured state.
    fn robot_state(&self) -> Result<RobotState, RobotError>;

    /// Starts `generator`, replacing any running one (which is dropped).
    fn execute(&mut self, generator: Box<dyn MotionGenerator>) -> Result<(), RobotError>;

    /// Withdraws the running generator; the arm holds its current pose.
    fn withdraw(&mut self);

    /// Status of the running (or last) generator. When the safety layer stopped the arm this is
    /// `Failed` with the limit's code (`force_limit: …`), whatever the generator said.
    fn motion_status(&self) -> MotionStatus;

    /// The tool on the flange, when the robot knows its shape: a probe reads the height of
    /// the point that touched, not of the TCP. `None` (the default): the TCP is that point.
    fn tool(&self) -> Option<ToolShape> {
        None
    }

    /// The joints' lower and upper limits, rad, when the robot knows them: a motion that
    /// fails short of its goal with a joint at its limit says so. `None` (the default): not
    /// known.
    fn joint_limits(&self) -> Option<(JointVector, JointVector)> {
        None
    }

    /// Clears a safety stop once its cause has gone, as libfranka's automatic error recovery
    /// does; the arm keeps holding its pose. `Ok` when the arm was not stopped. A robot that
    /// cannot recover says so.
    fn recover(&mut self) -> Result<(), RobotError> {
        Err(RobotError::Other(
            "this robot cannot recover from a safety stop".into(),
        ))
    }
}
