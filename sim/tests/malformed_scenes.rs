//! The malformed-scene corpus: each `malformed_scenes/*.yaml` holds one class of error, and
//! its sibling `*.expected` the exact `line:column: message` loading it must give.

use sous_sim::{Scene, SceneError};

mod common;

#[test]
fn every_malformed_scene_gives_its_exact_diagnostic_with_line_and_column() {
    let files = common::yaml_files("tests/malformed_scenes");
    assert!(files.len() >= 10, "the corpus has {} files", files.len());
    let mut wrong = Vec::new();
    for file in &files {
        let expected = std::fs::read_to_string(file.with_extension("expected"))
            .unwrap_or_else(|e| panic!("{}: {e}", file.display()));
        let actual = match Scene::load(file) {
            Ok(_) => "(loaded without errors)".to_string(),
            Err(SceneError::Invalid {
                line,
                column,
                message,
                ..
            }) => format!("{line}:{column}: {message}"),
            Err(SceneError::Other { message, .. }) => format!("(no place): {message}"),
        };
        if actual != expected.trim_end() {
            wrong.push(format!(
                "{}\n  expected: {}\n  actual:   {actual}",
                file.display(),
                expected.trim_end()
            ));
        }
    }
    assert!(wrong.is_empty(), "{}", wrong.join("\n"));
}
