//! The `sous` facade library: what the CLI binary wires together, exposed so that it can be
//! tested and embedded. The node registry and the worlds every command builds live in
//! [`registry`]; run outputs (telemetry, trace, plots, report) in [`report`].

pub mod knife_skills;
pub mod registry;
pub mod report;
