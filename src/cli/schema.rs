//! `sous schema [tree|test]`: prints the JSON Schema (draft 2020-12) of a file format, for
//! editors (`# yaml-language-server: $schema=sous.schema.json`): tree files with every node the
//! binary registers, or tree-test files.

use sous_engine::yaml::schema::tree_schema;
use sous_engine::yaml::test_schema::tree_test_schema;

use super::{CliResult, Outcome};
use sous::registry::registry;

#[derive(clap::Args)]
pub struct Args {
    /// Which format: tree files (`*.yaml`) or tree tests (`*.test.yaml`).
    #[arg(value_enum, default_value_t = Format::Tree)]
    format: Format,
}

#[derive(Clone, Copy, clap::ValueEnum)]
enum Format {
    /// A tree file: mission or subtree library, with every registered node kind and port.
    Tree,
    /// A tree-test file (`*.test.yaml`).
    Test,
}

pub fn run(args: &Args) -> CliResult {
    let schema = match args.format {
        Format::Tree => tree_schema(&registry()?),
        Format::Test => tree_test_schema(),
    };
    println!("{}", serde_json::to_string_pretty(&schema)?);
    Ok(Outcome::Ok)
}
