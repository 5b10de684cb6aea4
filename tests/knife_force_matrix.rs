//! Every shipped knife skill on every catalogue food, run on the simulated arm as a tree runs
//! them: none may reach the cell's force limit (the safety layer's stop, or a true contact
//! force at the limit), since a skill that needs more force than the cell allows cannot be
//! part of a mission. cut_off, cut_in and shear run by cr-DMP through the ablation's own
//! trial (`sous bench knife-skills`: the demonstration's start above the item's top, its goal
//! as the `cut` node gets it); slice as the slicing mission runs it, after a guarded touch.

use std::path::Path;

use sous::knife_skills::{run_trials, Bench, KnifeSkill, MatrixSpec};
use sous_engine::yaml::loader::load_str;
use sous_engine::{Registry, Runner, Tree};
use sous_sim::demo::{BoardCell, DEMO_ITEM_ON_BOARD};
use sous_sim::food::catalogue::CATALOGUE;
use sous_sim::scene::RandomPlacement;
use sous_sim::{Cell, Scene};
use sous_skills::generators::Method;
use sous_skills::materials::{Slicing, SlicingTable};

const KNIFE_SCENE: &str = "trees/scenes/arm_knife.yaml";

fn knife_scene() -> Scene {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join(KNIFE_SCENE);
    let mut scene = Scene::load(&path).expect("knife scene");
    scene.disturbances.clear();
    scene
}

/// The slice skill as the slicing mission runs it: down to a touch, then the saw, from above
/// the item at `above`.
fn slice_tree(above: [f64; 3]) -> String {
    let to = format!("[{}, {}, {}]", above[0], above[1], above[2]);
    format!(
        "tree:\n  sequence:\n    - approach: {{ to: {to}, tau: 2.0 }}\n    - reach_until_contact: {{ speed: 0.01, threshold: 1.0 }}\n    - slice: {{ height: 0.03, max_force: 40.0 }}\n"
    )
}

struct Outcome {
    max_force: f64,
    stop: Option<String>,
}

fn run_slice(registry: &Registry<Cell>, food: &str) -> Outcome {
    let BoardCell {
        mut cell,
        board,
        item_height,
        ..
    } = BoardCell::new(knife_scene(), food, DEMO_ITEM_ON_BOARD).expect("cell");
    let item = cell
        .contact_model(board)
        .and_then(|b| b.item_pose(0))
        .expect("item")
        .translation
        .vector;
    let text = slice_tree([item.x, item.y, item.z + item_height + 0.02]);
    let loaded = load_str(&text, Path::new("matrix.yaml"), registry).expect("tree loads");
    let mut tree = Tree::build(&loaded.tree, registry).expect("tree builds");
    let mut max_force: f64 = 0.0;
    let runner = Runner::new().max_seconds(40.0).expect("runner");
    runner.run_with(&mut tree, &mut cell, |_, cell| {
        max_force = max_force.max(cell.contact_wrench().fixed_rows::<3>(0).norm());
    });
    Outcome {
        max_force,
        stop: cell.stop_reason().map(str::to_string),
    }
}

/// cut_off, cut_in and shear by cr-DMP on every food, one trial each with the item where the
/// demonstration's lay (no random placement), through the ablation's trial.
fn run_cuts(foods: &[&str]) -> Vec<(String, String, Outcome)> {
    let spec = MatrixSpec {
        foods: foods.iter().map(|f| f.to_string()).collect(),
        skills: KnifeSkill::ALL.to_vec(),
        methods: vec![Method::CompensatedReplanning],
        trials: 1,
        seed: 1,
    };
    let still = RandomPlacement {
        position: 0.0,
        yaw: 0.0,
    };
    let scene = Path::new(env!("CARGO_MANIFEST_DIR")).join(KNIFE_SCENE);
    let bench = Bench::new(spec, &scene, still, None).expect("bench");
    let trials = bench.trials(None);
    let records = run_trials(&bench.setup, &bench.profiles, &trials, 2, || false, |_| {})
        .expect("trials")
        .expect("not stopped");
    records
        .into_iter()
        .map(|r| {
            let stop = r
                .failure
                .as_deref()
                .and_then(|f| f.strip_prefix("stopped: "))
                .map(str::to_string);
            let outcome = Outcome {
                max_force: r.peak_force_n,
                stop,
            };
            (r.food, r.skill, outcome)
        })
        .collect()
}

/// Every shipped skill on each of `foods`: the runs at the force limit, with the table of
/// peak forces on stderr.
fn runs_at_the_force_limit(foods: &[&str]) -> Vec<String> {
    let mut registry = Registry::new();
    sous_skills::register(&mut registry).expect("skills");
    let limit = knife_scene().limits.contact_force;
    let mut results = run_cuts(foods);
    // Two workers: the slices are independent runs, and CI has two cores.
    let (first, second) = foods.split_at(foods.len() / 2);
    let slices: Vec<(String, String, Outcome)> = std::thread::scope(|s| {
        let registry = &registry;
        let work = |part: &[&str]| {
            part.iter()
                .map(|f| (f.to_string(), "slice".to_string(), run_slice(registry, f)))
                .collect::<Vec<_>>()
        };
        let a = s.spawn(move || work(first));
        let mut all = work(second);
        all.extend(a.join().expect("worker"));
        all
    });
    results.extend(slices);
    eprintln!("peak contact force per food and skill (limit {limit} N):");
    let mut over = Vec::new();
    for (food, skill, o) in &results {
        eprintln!(
            "  {food:>20} {skill:>8}: {:5.1} N{}",
            o.max_force,
            o.stop
                .as_deref()
                .map_or(String::new(), |r| format!("  STOP {r}"))
        );
        if o.stop.as_deref().is_some_and(|r| r.starts_with("force")) || o.max_force >= limit {
            over.push(format!("{food}/{skill}: {:.1} N {:?}", o.max_force, o.stop));
        }
    }
    over
}

/// What a mission cuts: every catalogue food but those seed 001's Table 6.1 (the shipped
/// materials table) marks not sliceable, which the slicing mission's press refuses before
/// any skill runs (`not_sliceable`).
#[test]
fn no_shipped_skill_reaches_the_force_limit_on_a_food_the_mission_slices() {
    let table = SlicingTable::embedded();
    let foods: Vec<&str> = CATALOGUE
        .iter()
        .map(|e| e.material.name)
        .filter(|f| {
            !table
                .get(f)
                .is_some_and(|m| matches!(m.slicing, Slicing::NotSliceable { .. }))
        })
        .collect();
    assert!(foods.len() >= 30, "{} foods", foods.len());
    let over = runs_at_the_force_limit(&foods);
    assert!(over.is_empty(), "at the force limit: {over:?}");
}

/// Not met yet (measured 2026-12-25, the cut skills giving way from 14 N and meeting the
/// item's top at 1 cm/s at most): 2 of 128 runs stop at the 30 N predictive force limit,
/// both on spaghetti squash, which Table 6.1 marks not sliceable: cut_off and shear saw on
/// its 3 mm rind before any crack forms, the edge rides off the ellipsoid's curved top as it
/// slides and falls back onto it under the 10 N push bound (0.4 N to 21.5 N in 20 ms at
/// 4.5 cm/s down), which the safety layer's 10 ms look-ahead reads as 30 N. Was 6 (squash
/// with all three cut skills, corn, potato and broccoli cut_off) before the cut skills gave
/// way: the saw stuck in the kerf (15–18 N of flank friction along the edge at 15 mm deep
/// on potato) and lurched along and into the flesh when it broke loose, and the DMP's path,
/// stretched to a 12 cm item's deeper goal, met the squash at 6–10 cm/s. Was 6 with the
/// speed-regularised friction too; 8 while cut_in and shear were sent to the board instead
/// of the goal the ablation and a tree give them; 10 before the uncracked press lost its
/// slice force; 21 before the slice force was limited to an advancing edge, 49 with the
/// kinematic cell's demonstrations. Tried and left out: capping the knife's descent in food
/// at 1–1.5 cm/s (under the push bound) left 3 stops but cut cut_off's ablation successes
/// from 94 % to 57–71 %; capping it at 1.5–3× the path's own speed changed nothing; slowing
/// the path to 1 cm/s everywhere below the item's top, not only until the first touch, left
/// both squash stops. Run with `--ignored --nocapture` for the table.
#[test]
#[ignore = "not met: 2 of 128 skill/food runs reach the 30 N stop, both on the not-sliceable squash"]
fn no_shipped_skill_reaches_the_force_limit_on_any_catalogue_food() {
    let foods: Vec<&str> = CATALOGUE.iter().map(|e| e.material.name).collect();
    let over = runs_at_the_force_limit(&foods);
    assert!(over.is_empty(), "at the force limit: {over:?}");
}
