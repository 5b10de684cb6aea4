//! sous-skills: motion primitives (DMPs learned from one demonstration), the control laws
//! that track them, and the skill nodes trees use. Knows robots through the `Robot` trait only.

#![warn(missing_docs)]

pub mod bench;
pub mod control;
pub mod demo;
pub mod dmp;
pub mod events;
pub mod firmness;
pub mod generators;
pub mod materials;
pub mod motion;
pub mod nodes;
pub mod probe_reference;
mod register;
pub mod robot;
pub mod tool;
mod yaml_file;

pub use motion::{Gains, MotionGenerator, MotionStatus, Setpoint};
pub use register::{register, register_with};
pub use robot::{JointVector, Robot, RobotError, RobotState, DOF};
