//! Reading behaviour trees from YAML: spanned parsing, the loader that checks a file against
//! the node registry, `include` resolution, diagnostics, renderers and the JSON Schema.

pub mod diagnostics;
pub mod emit;
pub mod include;
pub mod json;
pub mod loader;
pub mod render;
pub mod report;
pub mod schema;
pub mod set;
pub mod spanned;
pub mod test_schema;

use std::path::Path;

pub use diagnostics::{Diagnostic, LoadFailure, Severity, Sources};
pub use loader::{load_file, load_str, Catalog, Loaded};

use crate::registry::Registry;
use crate::tree::{BuildError, Tree};

/// Loads the tree file at `path` and builds it with `registry`: the loader's checks first,
/// then the builder's (expression syntax, child counts), all as diagnostics.
pub fn load_tree<W: 'static>(
    path: &Path,
    registry: &Registry<W>,
) -> Result<(Tree<W>, Loaded), LoadFailure> {
    let loaded = load_file(path, registry)?;
    match Tree::build(&loaded.tree, registry) {
        Ok(tree) => Ok((tree, loaded)),
        Err(errors) => Err(build_failure(errors, loaded)),
    }
}

/// The builder's errors, with the loaded files for rendering.
pub fn build_failure(errors: Vec<BuildError>, loaded: Loaded) -> LoadFailure {
    let mut diagnostics = loaded.warnings;
    diagnostics.extend(errors.into_iter().map(|e| Diagnostic {
        hint: e.hint,
        ..Diagnostic::error(&e.span, e.message)
    }));
    LoadFailure {
        diagnostics,
        sources: loaded.sources,
    }
}
