//! The `sous` facade library: what the CLI binary wires together, exposed so that it can be
//! tested and embedded. The node registry and the worlds every command builds live in
//! [`registry`]; seed 000's knife-skill ablation in [`knife_skills`]; seed 002's learning by
//! trial in [`learn`]. Run outputs (telemetry, trace, plots, report) are the [`sous_report`]
//! crate's, which callers use directly.

#![warn(missing_docs)]

pub mod knife_skills;
pub mod learn;
pub mod registry;
pub mod view;
