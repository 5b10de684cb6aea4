//! `sous learn cut` on a small budget: the learning curve and the learned policy depend on
//! the seed alone, not on the number of worker threads.

use std::path::Path;

use sous::learn::{learn, EpisodeSetup, LearnOptions};
use sous_sim::Scene;

fn setup() -> EpisodeSetup {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("trees/scenes/arm_knife.yaml");
    let mut scene = Scene::load(&path).expect("knife scene");
    scene.seed = 3;
    EpisodeSetup {
        scene,
        food: "cucumber".into(),
    }
}

#[test]
fn one_or_two_threads_learn_the_same_policy_from_the_same_seed() {
    let setup = setup();
    let options = LearnOptions {
        episodes: 8,
        seed: 5,
        initial: [0.0, 0.0, 0.0, 0.1],
        sigma: 0.05,
        population: Some(4),
    };
    let run = |jobs| {
        learn(&setup, &options, jobs, || false, |_| {})
            .expect("learns")
            .expect("not stopped")
    };
    let one = run(1);
    let two = run(2);
    assert_eq!(one.episodes.len(), 8);
    assert_eq!(one.generations, 2);
    assert_eq!(one, two, "--jobs 1 and --jobs 2 differ");
    // The episodes are real cuts: some touch the cucumber, and their rewards differ.
    assert!(one.episodes.iter().any(|e| e.episode.touched));
    let first = one.episodes[0].episode.reward;
    assert!(one.episodes.iter().any(|e| e.episode.reward != first));
}

#[test]
fn a_few_generations_find_a_cut_through_with_less_energy_than_the_initial_ramp() {
    // A gentle ramp, +0.02 N every 10 ms: it cuts the cucumber through with 0.48 J.
    let initial = [0.0, 0.0, 0.0, 0.02];
    let setup = EpisodeSetup {
        scene: {
            let mut s = setup().scene;
            s.seed = 5;
            s
        },
        food: "cucumber".into(),
    };
    let start = sous::learn::run_episode(&setup, initial).expect("episode");
    assert!(start.through, "{start:?}");
    let options = LearnOptions {
        episodes: 24,
        seed: 5,
        initial,
        sigma: 0.05,
        population: None,
    };
    let learning = learn(&setup, &options, 2, || false, |_| {})
        .expect("learns")
        .expect("not stopped");
    let best = &learning.best.episode;
    eprintln!(
        "initial {:.3} J, best {:.3} J at episode {}",
        start.energy_j,
        best.energy_j,
        learning.best.index + 1
    );
    // Measured: 0.480 J → 0.242 J at episode 17.
    assert!(best.through);
    assert!(
        best.energy_j < 0.7 * start.energy_j,
        "best {} J vs initial {} J",
        best.energy_j,
        start.energy_j
    );
    // The search's mean, the policy `learned.yaml` ships, cuts through too.
    let learned = sous::learn::run_episode(&setup, learning.learned).expect("episode");
    assert!(learned.through, "{learned:?}");
}
