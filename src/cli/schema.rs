//! `sous schema [tree|test|scene]`: prints the JSON Schema (draft 2020-12) of a file format,
//! for editors (`# yaml-language-server: $schema=sous.schema.json`): tree files with every node
//! the binary registers, tree-test files, or scene files.

use sous_engine::yaml::schema::tree_schema;
use sous_engine::yaml::test_schema::tree_test_schema;
use sous_sim::scene::scene_schema;

use super::{CliResult, Outcome};
use sous::registry::registry;

#[derive(clap::Args)]
pub struct Args {
    /// Which format: tree files, tree tests (`*.test.yaml`) or scenes.
    #[arg(value_enum, default_value_t = Format::Tree)]
    format: Format,
}

#[derive(Clone, Copy, clap::ValueEnum)]
enum Format {
    /// A tree file: mission or subtree library, with every registered node kind and port.
    Tree,
    /// A tree-test file (`*.test.yaml`).
    Test,
    /// A scene file: the simulated cell (whole, or `extends:` a base and says what differs).
    Scene,
}

pub fn run(args: &Args) -> CliResult {
    let schema = match args.format {
        Format::Tree => tree_schema(&registry()?),
        Format::Test => tree_test_schema(),
        Format::Scene => scene_schema(),
    };
    println!("{}", serde_json::to_string_pretty(&schema)?);
    Ok(Outcome::Ok)
}
