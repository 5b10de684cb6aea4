//! `extends: base.yaml`: a scene that says only what differs from another. The base (relative
//! to the scene's folder, itself possibly extending another) is read first; the scene's maps
//! are merged into it key by key, at any depth, and any other value (a number, a list such as
//! `items:`) replaces the base's. An error names the file that wrote the offending field, at
//! its line and column.

use std::path::{Path, PathBuf};

use serde_yaml::{Mapping, Value};

use super::SceneError;

/// Bases a scene may stand on, counting its own file: deeper is surely a mistake.
const MAX_DEPTH: usize = 8;

/// The files of one scene, the scene's own first, then each base in turn.
pub struct Chain {
    pub files: Vec<(String, String)>,
}

impl Chain {
    /// The error for the field at `path` (`dough.diameter`, `items[0].food`): in the first
    /// file (the scene's own, then its bases) that writes the whole path, else where the
    /// scene's own file comes closest, else the scene's first line.
    pub fn error_at(&self, path: &str, message: String) -> SceneError {
        let found = self
            .files
            .iter()
            .find_map(|(file, text)| {
                crate::locate::locate_exact(text, path).map(|(line, column)| (file, line, column))
            })
            .or_else(|| {
                self.files.iter().find_map(|(file, text)| {
                    crate::locate::locate(text, path).map(|(line, column)| (file, line, column))
                })
            });
        match found {
            Some((file, line, column)) => SceneError::Invalid {
                file: file.clone(),
                line,
                column,
                message,
            },
            // The document as a whole (a missing top-level section): its first line.
            None => SceneError::Invalid {
                file: self
                    .files
                    .first()
                    .map(|(f, _)| f.clone())
                    .unwrap_or_default(),
                line: 1,
                column: 1,
                message,
            },
        }
    }
}

/// The `extends:` of a scene text, when it has one at the top level.
pub fn base_of(text: &str) -> Option<String> {
    let value: Value = serde_yaml::from_str(text).ok()?;
    match value.get("extends")? {
        Value::String(s) => Some(s.clone()),
        _ => Some(String::new()),
    }
}

/// Reads the scene at `path` and every base under it; returns the merged document (without
/// `extends`) and the chain of files for errors.
pub fn read(path: &Path) -> Result<(Value, Chain), SceneError> {
    let mut chain = Chain { files: Vec::new() };
    let mut seen: Vec<PathBuf> = Vec::new();
    let mut layers: Vec<Value> = Vec::new();
    let mut next = Some(path.to_path_buf());
    while let Some(path) = next.take() {
        let file = path.display().to_string();
        let text = std::fs::read_to_string(&path).map_err(|e| SceneError::Other {
            file: file.clone(),
            message: e.to_string(),
        })?;
        let mut value: Value = serde_yaml::from_str(&text).map_err(|e| syntax(&file, &e))?;
        chain.files.push((file.clone(), text));
        let canonical = path.canonicalize().unwrap_or_else(|_| path.clone());
        if seen.contains(&canonical) {
            let names: Vec<String> = chain.files.iter().map(|(f, _)| f.clone()).collect();
            return Err(chain.error_at(
                "extends",
                format!("extends: a cycle ({})", names.join(" → ")),
            ));
        }
        seen.push(canonical);
        if let Value::Mapping(map) = &mut value {
            match map.remove("extends") {
                None => {}
                Some(Value::String(base)) if !base.trim().is_empty() => {
                    if chain.files.len() >= MAX_DEPTH {
                        return Err(chain.error_at(
                            "extends",
                            format!("extends: more than {MAX_DEPTH} scenes deep"),
                        ));
                    }
                    let dir = path.parent().unwrap_or(Path::new(""));
                    let base_path = dir.join(&base);
                    if !base_path.is_file() {
                        let message = format!(
                            "extends: {} does not exist (paths are relative to the scene's folder)",
                            base_path.display()
                        );
                        return Err(this(&chain).error_at("extends", message));
                    }
                    next = Some(base_path);
                }
                Some(_) => {
                    return Err(this(&chain).error_at(
                        "extends",
                        "extends: expected the path of a scene file".into(),
                    ));
                }
            }
        }
        layers.push(value);
    }
    let mut merged = Value::Mapping(Mapping::new());
    for layer in layers.into_iter().rev() {
        merge(&mut merged, layer);
    }
    Ok((merged, chain))
}

/// The chain of the file read last alone: an error in its own `extends:`.
fn this(chain: &Chain) -> Chain {
    Chain {
        files: chain.files.last().cloned().into_iter().collect(),
    }
}

/// `over` into `base`: maps key by key, anything else replaced.
fn merge(base: &mut Value, over: Value) {
    match (base, over) {
        (Value::Mapping(b), Value::Mapping(o)) => {
            for (k, v) in o {
                match b.get_mut(&k) {
                    Some(slot) => merge(slot, v),
                    None => {
                        b.insert(k, v);
                    }
                }
            }
        }
        (slot, v) => *slot = v,
    }
}

fn syntax(file: &str, e: &serde_yaml::Error) -> SceneError {
    match e.location() {
        Some(loc) => SceneError::Invalid {
            file: file.to_string(),
            line: loc.line(),
            column: loc.column(),
            message: e.to_string(),
        },
        None => SceneError::Other {
            file: file.to_string(),
            message: e.to_string(),
        },
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn maps_merge_at_any_depth_and_other_values_replace() {
        let mut base: Value =
            serde_yaml::from_str("a: { b: 1, c: [1, 2] }\nd: 3\ne: { f: 1 }\n").expect("yaml");
        let over: Value = serde_yaml::from_str("a: { c: [9] }\nd: 4\ng: 5\n").expect("yaml");
        merge(&mut base, over);
        let want: Value =
            serde_yaml::from_str("a: { b: 1, c: [9] }\nd: 4\ne: { f: 1 }\ng: 5\n").expect("yaml");
        assert_eq!(base, want);
    }
}
