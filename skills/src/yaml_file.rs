//! Reading the skills' YAML data files (material tables, probe references, learned
//! policies) with errors that say where: file:line:column, as the tree loader's do.

use serde::de::DeserializeOwned;

/// Why a data file did not parse, and where.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct YamlError {
    /// Line and column (1-based), when serde_yaml knows them.
    pub at: Option<(usize, usize)>,
    /// The message without serde_yaml's own " at line L column C".
    pub message: String,
}

impl YamlError {
    /// `file:line:column: message` (or `file: message`).
    pub fn located(&self, file: &str) -> String {
        match self.at {
            Some((line, column)) => format!("{file}:{line}:{column}: {}", self.message),
            None => format!("{file}: {}", self.message),
        }
    }
}

pub(crate) fn parse<T: DeserializeOwned>(text: &str) -> Result<T, YamlError> {
    serde_yaml::from_str(text).map_err(|e| {
        let full = e.to_string();
        match e.location() {
            Some(loc) => {
                let suffix = format!(" at line {} column {}", loc.line(), loc.column());
                YamlError {
                    at: Some((loc.line(), loc.column())),
                    message: full.strip_suffix(&suffix).unwrap_or(&full).to_string(),
                }
            }
            None => YamlError {
                at: None,
                message: full,
            },
        }
    })
}
