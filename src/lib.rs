//! The `sous` facade library: what the CLI binary wires together, exposed so that it can be
//! tested and embedded. The node registry and the worlds every command builds live in
//! [`registry`]; run outputs (telemetry, trace, plots, report) in [`report`]; seed 000's
//! knife-skill ablation in [`knife_skills`]; seed 002's learning by trial in [`learn`].

pub mod knife_skills;
pub mod learn;
pub mod registry;
pub mod report;
pub mod view;
