//! `sous learn cut` on a small budget: the learning curve and the learned policy depend on
//! the seed alone, not on the number of worker threads.

use std::path::Path;

use sous::learn::{learn, run_episode, Episode, EpisodeSetup, LearnOptions};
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

/// The force policy's episodes on `setup`, as `learn` takes them.
fn cut(setup: &EpisodeSetup) -> impl Fn(&[f64]) -> Result<Episode, String> + Sync + '_ {
    |theta| run_episode(setup, theta.try_into().map_err(|_| "four parameters")?)
}

#[test]
fn one_or_two_threads_learn_the_same_policy_from_the_same_seed() {
    let setup = setup();
    let options = LearnOptions {
        episodes: 8,
        seed: 5,
        initial: vec![0.0, 0.0, 0.0, 0.1],
        sigma: 0.05,
        population: Some(4),
    };
    let run = |jobs| {
        learn(cut(&setup), &options, jobs, || false, |_| {})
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
    let start = run_episode(&setup, initial).expect("episode");
    assert!(start.through, "{start:?}");
    let options = LearnOptions {
        episodes: 24,
        seed: 5,
        initial: initial.to_vec(),
        sigma: 0.05,
        population: None,
    };
    let learning = learn(cut(&setup), &options, 2, || false, |_| {})
        .expect("learns")
        .expect("not stopped");
    let best = &learning.best.episode;
    eprintln!(
        "initial {:.3} J, best {:.3} J at episode {}",
        start.energy_j,
        best.energy_j,
        learning.best.index + 1
    );
    // Measured: 0.480 J → 0.453 J at episode 10. Over seeds 1–6 the best of 24 episodes
    // is 0.25–0.50 J: so short a search improves on the ramp, but by how much depends on
    // the seed (docs/learning.md). Before the slice force was limited to an advancing edge
    // it found 0.242 J here.
    assert!(best.through);
    assert!(
        best.energy_j < 0.95 * start.energy_j,
        "best {} J vs initial {} J",
        best.energy_j,
        start.energy_j
    );
    // The search's mean, the policy `learned.yaml` ships, cuts through too.
    let learned = cut(&setup)(&learning.learned).expect("episode");
    assert!(learned.through, "{learned:?}");
}

/// The richer variant: seed 001's saw, θ = 0 its Table 6.1 row for cucumber, learns within two
/// generations a saw that cuts through with clearly less work (the tool's ∫F·v dt).
#[test]
fn two_generations_of_the_saw_cut_through_with_less_work_than_table_6_1s_row() {
    use sous::learn::saw::{run_saw_episode, SawParameters};
    let setup = setup();
    let start = SawParameters::start_for("cucumber");
    let saw = |theta: &[f64]| run_saw_episode(&setup, &start, theta);
    let first = saw(&[0.0, 0.0, 0.0]).expect("episode");
    assert!(first.through, "{first:?}");
    let options = LearnOptions {
        episodes: 14,
        seed: 2,
        initial: vec![0.0; 3],
        sigma: 0.5,
        population: None,
    };
    let learning = learn(saw, &options, 2, || false, |_| {})
        .expect("learns")
        .expect("not stopped");
    assert_eq!(learning.generations, 2);
    let best = &learning.best.episode;
    eprintln!(
        "Table 6.1's row {:.3} J, best {:.3} J at episode {} ({:?})",
        first.energy_j,
        best.energy_j,
        learning.best.index + 1,
        start.at(&best.theta)
    );
    assert!(best.through);
    assert!(
        best.energy_j < 0.8 * first.energy_j,
        "best {} J vs Table 6.1's row {} J",
        best.energy_j,
        first.energy_j
    );
}

/// A stop requested mid-run (a signal, for `sous learn`) keeps the episodes that finished
/// and marks the result interrupted, instead of losing them.
#[test]
fn an_interrupted_search_keeps_the_episodes_that_finished() {
    use std::sync::atomic::{AtomicUsize, Ordering};
    let setup = setup();
    let options = LearnOptions {
        episodes: 16,
        seed: 5,
        initial: vec![0.0, 0.0, 0.0, 0.1],
        sigma: 0.05,
        population: Some(4),
    };
    let finished = AtomicUsize::new(0);
    let learning = learn(
        cut(&setup),
        &options,
        1,
        || finished.load(Ordering::SeqCst) >= 6,
        |_| {
            finished.fetch_add(1, Ordering::SeqCst);
        },
    )
    .expect("learns")
    .expect("episodes finished before the stop");
    assert!(learning.interrupted);
    // Stopped in the second generation: its first two episodes ran, the others did not.
    assert_eq!(learning.episodes.len(), 6, "{:?}", learning.episodes.len());
    assert_eq!(learning.generations, 2);
    assert_eq!(learning.learned.len(), 4);
    assert!(learning
        .episodes
        .iter()
        .all(|e| e.episode.reward.is_finite()));
}

/// Seed 002's transfer (Table II): the shipped firmness table's policy for a level cuts
/// through a food of that level it was not learned on, with no further learning. Measured
/// (2026-12-25): tofu 0.068 J on bread's θ, beef 0.210 J on cheese's, zucchini 0.533 J on
/// cucumber's, lemon 0.668 J on pear's, potato 0.765 J on old carrot's, frozen lemon 0.517 J on
/// carrot's (docs/learning.md has the whole level-by-level table, misses included).
#[test]
fn the_tables_policy_for_a_level_cuts_another_food_of_that_level_through() {
    use sous_sim::food::catalogue;
    use sous_skills::firmness::{level_of, PolicyTable};
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let path = root.join("trees/materials/firmness.yaml");
    let text = std::fs::read_to_string(&path).expect("the shipped table");
    let table = PolicyTable::from_yaml(&text, "firmness.yaml").expect("parses");
    let mut scene = Scene::load(&root.join("trees/scenes/arm_knife.yaml")).expect("knife scene");
    scene.seed = 1;
    for (food, ceiling_j) in [
        ("tofu", 0.1),
        ("beef_steak", 0.3),
        ("zucchini", 0.7),
        ("lemon", 0.9),
        ("potato", 1.0),
        ("frozen_lemon", 0.7),
    ] {
        let level = level_of(catalogue::lookup(food).expect(food).material.hardness_w());
        let entry = table
            .levels
            .get(&level)
            .unwrap_or_else(|| panic!("{food}: level {level} learned"));
        assert_ne!(
            entry.food, food,
            "{food} is the food its level was learned on"
        );
        let setup = EpisodeSetup {
            scene: scene.clone(),
            food: food.into(),
        };
        let e = run_episode(&setup, entry.theta).expect("episode");
        eprintln!(
            "{food} (level {level}) on {}'s θ: {:.3} J, {}",
            entry.food, e.energy_j, e.end
        );
        assert!(e.through, "{food} on {}'s θ: {e:?}", entry.food);
        assert!(e.energy_j < ceiling_j, "{food}: {} J", e.energy_j);
    }
}
