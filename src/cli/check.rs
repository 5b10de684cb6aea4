//! `sous check FILE...`: loads and builds each tree (or loads each tree test, or each scene)
//! and prints every diagnostic on stderr. Silent when all files are valid.

use std::path::PathBuf;

use sous_engine::testing::spec::load_test_file;
use sous_engine::yaml::{self, LoadFailure};

use super::{CliResult, Outcome};
use sous::registry::registry;

#[derive(clap::Args)]
pub struct Args {
    /// Tree files (`*.yaml`), tree-test files (`*.test.yaml`) or scene files (a map with
    /// `arm:` and `tool:`, or `extends:`, and no `tree:`).
    #[arg(required = true)]
    pub files: Vec<PathBuf>,
}

pub fn run(args: &Args) -> CliResult {
    let registry = registry()?;
    let mut outcome = Outcome::Ok;
    for file in &args.files {
        if is_scene_file(file) {
            if let Err(e) = sous_sim::Scene::load(file) {
                eprintln!("error: {e}\nerror: `{}` has 1 error\n", file.display());
                outcome = Outcome::Failed;
            }
            continue;
        }
        let result = if is_test_file(file) {
            load_test_file(file, &registry).map(|t| (t.sources, Vec::new()))
        } else {
            yaml::load_tree(file, &registry).and_then(|(_, l)| {
                // What only the runner knows: the measures a `report:` may name.
                let problems = super::run::report_diagnostics(l.tree.report.as_ref());
                if problems.is_empty() {
                    Ok((l.sources, l.warnings))
                } else {
                    Err(LoadFailure {
                        diagnostics: problems,
                        sources: l.sources,
                    })
                }
            })
        };
        match result {
            Ok((sources, warnings)) => {
                if !warnings.is_empty() {
                    eprintln!("{}", sources.render_all(&warnings));
                }
            }
            Err(failure) => {
                report(file, &failure);
                outcome = Outcome::Failed;
            }
        }
    }
    Ok(outcome)
}

/// Prints a failed load: every diagnostic, then one summary line.
pub fn report(file: &std::path::Path, failure: &LoadFailure) {
    eprintln!("{failure}");
    let n = failure.errors().count();
    eprintln!(
        "error: `{}` has {n} error{}\n",
        file.display(),
        if n == 1 { "" } else { "s" }
    );
}

/// A scene, not a tree: top-level `arm:` and `tool:`, or `extends:`, and no `tree:` (read off the lines, so
/// that a scene with a YAML syntax error is still read as a scene, and told so).
fn is_scene_file(path: &std::path::Path) -> bool {
    let Ok(text) = std::fs::read_to_string(path) else {
        return false;
    };
    let top = |key: &str| text.lines().any(|l| l.starts_with(key));
    !top("tree:") && (top("extends:") || (top("arm:") && top("tool:")))
}

pub fn is_test_file(path: &std::path::Path) -> bool {
    path.file_name()
        .and_then(|n| n.to_str())
        .is_some_and(|n| n.ends_with(".test.yaml") || n.ends_with(".test.yml"))
}
