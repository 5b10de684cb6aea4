//! The one-shot demonstration recorder: plays a scripted operator motion on a robot and
//! records the measured TCP pose and wrench at every control step.

use sous_engine::World;

use super::script::{DemoScript, ScriptedMotion};
use super::Demonstration;
use crate::motion::MotionStatus;
use crate::robot::{Robot, RobotError};

/// Why a recording failed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum RecordError {
    /// The robot refused the motion or could not report its state.
    #[error(transparent)]
    Robot(#[from] RobotError),
    /// Advancing the world failed (its message).
    #[error("the world stopped: {0}")]
    World(String),
    /// The scripted motion reported `Failed` (its reason).
    #[error("the demonstration motion failed: {0}")]
    Motion(String),
}

/// Runs `script` on `world` at `rate_hz` (1 kHz for the shipped demos) and returns what the
/// robot measured, starting with the state before the first step. The arm is expected to be
/// at the script's start pose already; time is relative to the start of the recording.
pub fn record<W: Robot + World>(
    world: &mut W,
    script: &DemoScript,
    name: &str,
    rate_hz: f64,
) -> Result<Demonstration, RecordError> {
    let dt = 1.0 / rate_hz;
    let steps = (script.duration() / dt).ceil() as usize;
    world.execute(Box::new(ScriptedMotion::new(script.clone(), name)))?;
    let mut demo = Demonstration::new();
    let first = world.robot_state()?;
    demo.push(0.0, &first.tcp, &first.wrench);
    for k in 1..=steps {
        world.advance(dt).map_err(|e| RecordError::World(e.0))?;
        let state = world.robot_state()?;
        if let MotionStatus::Failed(reason) = world.motion_status() {
            return Err(RecordError::Motion(reason));
        }
        // Times on the ideal grid: a simulation clock summing steps accumulates rounding.
        demo.push(k as f64 * dt, &state.tcp, &state.wrench);
    }
    world.withdraw();
    Ok(demo)
}
