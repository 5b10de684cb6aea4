//! Motion generators and the setpoints they produce: the seam between a skill (which decides
//! where the tool should be and how stiff it should be there) and the controller that runs
//! every 1 ms control step on the robot.

use nalgebra::{Isometry3, Vector3, Vector6};

use crate::robot::RobotState;

/// Cartesian impedance gains of one setpoint. Stiffness per axis of the world frame; damping
/// is `2·ζ·√K` per axis (ζ = 1 is critical damping, franka_ros uses D = 2√K).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Gains {
    /// Translational stiffness, N/m, along world x, y, z.
    pub translational: Vector3<f64>,
    /// Rotational stiffness, N·m/rad, about world x, y, z.
    pub rotational: Vector3<f64>,
    /// Damping ratio ζ (dimensionless).
    pub damping_ratio: f64,
    /// Stiffness of the nullspace posture task, N·m/rad.
    pub nullspace: f64,
}

impl Default for Gains {
    /// franka_ros' example defaults (docs/references.md): 200 N/m, 10 N·m/rad, ζ = 1, nullspace 0.5…20.
    fn default() -> Self {
        Gains {
            translational: Vector3::repeat(200.0),
            rotational: Vector3::repeat(10.0),
            damping_ratio: 1.0,
            nullspace: 10.0,
        }
    }
}

/// What the controller tracks during one control step. Frames: world; the pose is the tool
/// centre point's.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Setpoint {
    /// Desired TCP pose in the world frame (metres, unit quaternion).
    pub pose: Isometry3<f64>,
    /// Desired TCP twist `[v; ω]` in the world frame (m/s, rad/s); the controller damps the
    /// error to it.
    pub twist: Vector6<f64>,
    /// Feed-forward wrench `[f; τ]` the robot exerts on the environment at the TCP, world
    /// frame (N, N·m). A pin pressed down with 10 N has `f.z = −10`.
    pub wrench: Vector6<f64>,
    /// Impedance gains for this step.
    pub gains: Gains,
}

impl Setpoint {
    /// Hold `pose` at rest with `gains`.
    pub fn hold(pose: Isometry3<f64>, gains: Gains) -> Self {
        Setpoint {
            pose,
            twist: Vector6::zeros(),
            wrench: Vector6::zeros(),
            gains,
        }
    }
}

/// How a motion generator is doing.
#[derive(Clone, Debug, PartialEq)]
pub enum MotionStatus {
    /// Still moving; `progress` in [0, 1] is for people (progress lines, telemetry).
    Running {
        /// Fraction done, 0 to 1.
        progress: f64,
    },
    /// Reached its goal or termination condition.
    Succeeded,
    /// Gave up; the reason starts with a stable code (`timeout`, `no_contact`, `force_limit`,
    /// `workspace_limit`, `speed_limit`, …) followed by details.
    Failed(String),
}

impl MotionStatus {
    /// True for [`MotionStatus::Running`].
    pub fn is_running(&self) -> bool {
        matches!(self, MotionStatus::Running { .. })
    }
}

/// A source of setpoints, stepped once per control step by the robot that runs it. It must not
/// allocate in `step`: it runs at 1 kHz.
pub trait MotionGenerator: Send {
    /// The setpoint for the next control step, given the measured state and the step `dt` (s).
    fn step(&mut self, state: &RobotState, dt: f64) -> Setpoint;

    /// The generator's status after the last `step`.
    fn status(&self) -> MotionStatus;

    /// A short name for telemetry (`dmp:roll_forward`, `hold`).
    fn name(&self) -> &str;
}
