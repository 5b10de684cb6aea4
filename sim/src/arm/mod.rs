//! The simulated 7-DoF arm: its published model (Panda DH table, limits, inertias), forward
//! kinematics and Jacobians from that table in f64, gravity torques, and the Rapier multibody
//! built from the same table.

pub mod chain;
pub mod dynamics;
pub mod kinematics;
pub mod multibody;
pub mod panda;

pub use kinematics::{ArmFrames, Kinematics};
pub use multibody::ArmMultibody;
pub use panda::{ArmModel, DhRow, LinkInertia};
