//! `sous export tree.yaml --format btcpp [-o out.xml]`: a sous tree file (checked as
//! `sous check` does) to BehaviorTree.CPP v4 XML, with a `<TreeNodesModel>` of every kind
//! BT.CPP lacks so that Groot2 opens it. What does not carry over exactly is said on stderr.

use std::path::PathBuf;

use sous_engine::btcpp::export::export;
use sous_engine::yaml;

use super::{CliResult, Outcome};
use sous::registry::registry;

#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum Format {
    /// BehaviorTree.CPP v4 XML (`BTCPP_format="4"`).
    Btcpp,
}

#[derive(clap::Args)]
pub struct Args {
    /// A tree file (`*.yaml`).
    pub file: PathBuf,
    /// The format to write.
    #[arg(long, value_enum)]
    pub format: Format,
    /// Write the XML here instead of printing it.
    #[arg(short, long)]
    pub output: Option<PathBuf>,
}

pub fn run(args: &Args) -> CliResult {
    let registry = registry()?;
    let loaded = match yaml::load_tree(&args.file, &registry) {
        Ok((_, loaded)) => loaded,
        Err(failure) => {
            super::check::report(&args.file, &failure);
            return Ok(Outcome::Failed);
        }
    };
    match args.format {
        Format::Btcpp => match export(&loaded.tree, &registry) {
            Ok(exported) => {
                for note in &exported.warnings {
                    eprintln!("{note}");
                }
                match &args.output {
                    Some(path) => std::fs::write(path, &exported.xml)
                        .map_err(|e| format!("cannot write `{}`: {e}", path.display()))?,
                    None => print!("{}", exported.xml),
                }
                Ok(Outcome::Ok)
            }
            Err(notes) => {
                for note in &notes {
                    eprintln!("{note}");
                }
                Ok(Outcome::Failed)
            }
        },
    }
}
