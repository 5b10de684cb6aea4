//! What the scene-reader tests share: the YAML files of a directory.

use std::path::{Path, PathBuf};

/// The `*.yaml` files of `dir` (relative to the package root, where cargo runs tests),
/// sorted, so that every run reads them in the same order.
pub fn yaml_files(dir: &str) -> Vec<PathBuf> {
    let mut files: Vec<PathBuf> = std::fs::read_dir(Path::new(dir))
        .unwrap_or_else(|e| panic!("{dir}: {e}"))
        .map(|e| e.expect("entry").path())
        .filter(|p| p.extension().is_some_and(|e| e == "yaml"))
        .collect();
    files.sort();
    files
}
