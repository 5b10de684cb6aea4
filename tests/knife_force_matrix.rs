//! Every shipped knife skill on every catalogue food, run by the skill nodes on the simulated
//! arm as a tree runs them: none may reach the cell's force limit (the safety layer's stop, or
//! a true contact force at the limit), since a skill that needs more force than the cell
//! allows cannot be part of a mission.

use std::path::Path;

use sous_engine::yaml::loader::load_str;
use sous_engine::{Registry, Runner, Tree};
use sous_sim::demo::{BoardCell, DEMO_ITEM_ON_BOARD};
use sous_sim::food::catalogue::CATALOGUE;
use sous_sim::{Cell, Scene};

fn knife_scene() -> Scene {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("trees/scenes/arm_knife.yaml");
    let mut scene = Scene::load(&path).expect("knife scene");
    scene.disturbances.clear();
    scene
}

/// The skill as a tree node, above the item at `above` and ending on the board at `board`.
fn skill_tree(skill: &str, above: [f64; 3], board: [f64; 3]) -> String {
    let to = format!("[{}, {}, {}]", above[0], above[1], above[2]);
    let target = format!("[{}, {}, {}]", board[0], board[1], board[2]);
    let act = match skill {
        "slice" => "- reach_until_contact: { speed: 0.01, threshold: 1.0 }\n    - slice: { height: 0.03, max_force: 40.0 }".to_string(),
        cut => format!("- cut: {{ skill: {cut}, method: cr, target: {target}, max_force: 40.0 }}"),
    };
    format!("tree:\n  sequence:\n    - approach: {{ to: {to}, tau: 2.0 }}\n    {act}\n")
}

struct Outcome {
    max_force: f64,
    stop: Option<String>,
}

fn run(registry: &Registry<Cell>, food: &str, skill: &str) -> Outcome {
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
    let text = skill_tree(
        skill,
        [item.x, item.y, item.z + item_height + 0.02],
        [item.x, item.y, item.z],
    );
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

/// Not met yet (measured 2026-12-24, second session): 8 of 128 runs stop at the 30 N
/// predictive force limit. Six are corn (cut_off, cut_in) and spaghetti squash (all four
/// skills), which seed 001's Table 6.1 calls not sliceable: on the squash's hard rind the
/// flank friction flips with each stroke reversal and the monitor's rate term reads the flip
/// as a force about to cross the limit. The others: potato cut_off, whose sawing sticks and
/// slips along the edge (the knife lurches 50 mm/s sideways when the crack gives and meets
/// the flesh again at 21 N), and watermelon shear. Was 10 before the uncracked press lost its
/// slice force (potato and both watermelons' cut_in: a rind's first contact); 21 before the
/// slice force was limited to an advancing edge, 49 with the kinematic cell's
/// demonstrations. `cut`'s push bound (10 N) leaves the count at 8. A safety layer that also
/// slowed every descent onto food (not only onto the board) brought it to 4 and was left
/// out for now: it moved the learning test's initial ramp 0.1 s earlier, and that ramp's
/// impact on the board then tripped the force stop (a marginal case either way), and a
/// position clamp is the wrong tool for generators whose setpoint follows the knife. Run
/// with `--ignored --nocapture` for the table.
#[test]
#[ignore = "not met: 8 of 128 skill/food runs reach the 30 N stop"]
fn no_shipped_skill_reaches_the_force_limit_on_any_catalogue_food() {
    let mut registry = Registry::new();
    sous_skills::register(&mut registry).expect("skills");
    let limit = knife_scene().limits.contact_force;
    let skills = ["cut_off", "cut_in", "shear", "slice"];
    let foods: Vec<&str> = CATALOGUE.iter().map(|e| e.material.name).collect();
    // Two workers: the matrix is independent runs, and CI has two cores.
    let jobs: Vec<(&str, &str)> = foods
        .iter()
        .flat_map(|f| skills.iter().map(move |k| (*f, *k)))
        .collect();
    let (first, second) = jobs.split_at(jobs.len() / 2);
    let results: Vec<(String, String, Outcome)> = std::thread::scope(|s| {
        let registry = &registry;
        let work = |part: &[(&str, &str)]| {
            part.iter()
                .map(|(f, k)| (f.to_string(), k.to_string(), run(registry, f, k)))
                .collect::<Vec<_>>()
        };
        let a = s.spawn(move || work(first));
        let b = s.spawn(move || work(second));
        let mut all = a.join().expect("worker");
        all.extend(b.join().expect("worker"));
        all
    });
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
    assert!(over.is_empty(), "at the force limit: {over:?}");
}
