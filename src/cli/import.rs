//! `sous import tree.xml [-o out.yaml]`: BehaviorTree.CPP v4 XML to a sous tree file. Prints
//! the YAML (or writes it), and on stderr every node or attribute it could not map, at its
//! XML line and column; then `sous check out.yaml` lists what sous does not know.

use std::path::PathBuf;

use sous_engine::btcpp::import::import;
use sous_engine::yaml::include::DiskReader;

use super::{CliResult, Outcome};
use sous::registry::registry;

#[derive(clap::Args)]
pub struct Args {
    /// A BehaviorTree.CPP v4 XML file (`<include>`s are read relative to it).
    pub file: PathBuf,
    /// Write the tree here instead of printing it.
    #[arg(short, long)]
    pub output: Option<PathBuf>,
}

pub fn run(args: &Args) -> CliResult {
    let registry = registry()?;
    match import(&args.file, None, &registry, &DiskReader) {
        Ok(imported) => {
            for note in &imported.warnings {
                eprintln!("{note}");
            }
            match &args.output {
                Some(path) => std::fs::write(path, &imported.yaml)
                    .map_err(|e| format!("cannot write `{}`: {e}", path.display()))?,
                None => print!("{}", imported.yaml),
            }
            Ok(Outcome::Ok)
        }
        Err(notes) => {
            for note in &notes {
                eprintln!("{note}");
            }
            let errors = notes.iter().filter(|n| n.error).count();
            eprintln!(
                "error: `{}` has {errors} error{}",
                args.file.display(),
                if errors == 1 { "" } else { "s" }
            );
            Ok(Outcome::Failed)
        }
    }
}
