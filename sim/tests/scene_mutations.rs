//! Fuzzing the scene reader as the tree loader is fuzzed (`engine/tests/mutations.rs`):
//! seeded mutations of every shipped scene must load, or fail with a message whose line and
//! column lie inside the mutated text; nothing may panic.

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use sous_engine::testing::mutate::mutate;
use sous_sim::{Scene, SceneError};

mod common;

/// Mutants per scene; `SOUS_FUZZ_MUTANTS=N` runs a longer campaign.
fn mutants() -> usize {
    std::env::var("SOUS_FUZZ_MUTANTS")
        .ok()
        .and_then(|n| n.parse().ok())
        .unwrap_or(200)
}

#[test]
fn mutated_scenes_load_or_fail_with_a_place_inside_the_text_and_never_panic() {
    let mut rng = ChaCha8Rng::seed_from_u64(0x5ce7e);
    let (mut refused, mut placed) = (0usize, 0usize);
    let files = common::yaml_files("../trees/scenes");
    assert!(files.len() >= 10, "{} scenes", files.len());
    // The scenes are mutated in a copy of their folder, one file at a time, so that a scene
    // that `extends:` another reads its base as shipped, and a mutated base its own text.
    let dir = std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join("scene_mutants");
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("scratch dir");
    for file in &files {
        std::fs::copy(file, dir.join(file.file_name().expect("name"))).expect("copy");
    }
    for file in &files {
        let text = std::fs::read_to_string(file).expect("scene readable");
        let path = dir.join(file.file_name().expect("name"));
        for _ in 0..mutants() {
            let mutant = mutate(&mut rng, &text);
            std::fs::write(&path, &mutant).expect("write mutant");
            match Scene::load(&path) {
                Ok(_) => {}
                Err(SceneError::Invalid {
                    file: named,
                    line,
                    column,
                    message,
                }) => {
                    refused += 1;
                    placed += 1;
                    let named_text = std::fs::read_to_string(&named).unwrap_or_default();
                    let lines = named_text.split('\n').count();
                    assert!(
                        std::path::Path::new(&named).starts_with(&dir),
                        "{}: the error names {named}, not a scene of the folder",
                        file.display()
                    );
                    assert!(
                        line >= 1 && line <= lines + 1 && column >= 1,
                        "{}: {line}:{column} outside {named} ({lines} lines): {message}\n{mutant}",
                        file.display()
                    );
                    assert!(!message.is_empty());
                }
                Err(SceneError::Other { message, .. }) => {
                    refused += 1;
                    assert!(!message.is_empty());
                }
            }
        }
        std::fs::write(&path, &text).expect("restore the scene");
    }
    let _ = std::fs::remove_dir_all(&dir);
    eprintln!(
        "{refused} of {} mutants refused, {placed} with a line and column",
        files.len() * mutants()
    );
    // The mutations reach the reader's checks, and most refusals have a place.
    assert!(
        refused > files.len() * mutants() / 4,
        "only {refused} refused"
    );
    assert_eq!(placed, refused, "every refusal has its line and column");
}
