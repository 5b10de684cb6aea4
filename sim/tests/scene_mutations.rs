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
    for file in &files {
        let text = std::fs::read_to_string(file).expect("scene readable");
        for _ in 0..mutants() {
            let mutant = mutate(&mut rng, &text);
            match Scene::from_yaml(&mutant, "mutant.yaml") {
                Ok(_) => {}
                Err(SceneError::Invalid {
                    line,
                    column,
                    message,
                    ..
                }) => {
                    refused += 1;
                    placed += 1;
                    let lines = mutant.split('\n').count();
                    assert!(
                        line >= 1 && line <= lines + 1 && column >= 1,
                        "{}: {line}:{column} outside the text ({lines} lines): {message}\n{mutant}",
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
    }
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
