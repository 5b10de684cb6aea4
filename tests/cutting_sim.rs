//! Seed 000's cutting comparison on the simulated Panda arm with the food model: the shipped
//! cut_off replayed by p-, f- and cr-DMP through the knife-skill ablation's code (Table I's
//! z-force cosine similarity), and a cut_off demonstrated on a lemon with the board moved 3 cm
//! mid-cut (§IV, CONDITION 1).

use std::path::Path;
use std::sync::Arc;

use nalgebra::{Isometry3, Translation3, Vector3};
use sous::knife_skills::{Bench, KnifeSkill, MatrixSpec};
use sous_sim::demo::{record_on_board, BoardCell, DEMO_ITEM_ON_BOARD};
use sous_sim::scene::RandomPlacement;
use sous_sim::Scene;
use sous_skills::demo::script::DemoScript;
use sous_skills::demo::{Demonstration, ScriptedMotion, SkillDemo};
use sous_skills::dmp::FitOptions;
use sous_skills::generators::{DmpMotion, DmpMotionConfig, FittedSkill, Method, TargetHandle};
use sous_skills::nodes::cut::in_food;
use sous_skills::{Gains, MotionStatus, Robot};

/// `sous dmp record`'s default seed for the operator's variability.
const DEMO_SEED: u64 = 2026;
/// How long a run goes on after the demonstration's duration, s (the settling on the goal).
const MAX_SHIFT: f64 = 3.0;

fn knife_scene() -> Scene {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("trees/scenes/arm_knife.yaml");
    let mut scene = Scene::load(&path).expect("knife scene");
    // The board move is applied by the test itself, to the food model's board.
    scene.disturbances.clear();
    scene
}

/// The cut_off demonstration on a catalogue lemon, recorded on the simulated arm as
/// `sous dmp record cut_off` does, and the skill fitted to it.
fn lemon_demo() -> (Demonstration, Arc<FittedSkill>) {
    let demo = record_on_board(
        SkillDemo::CutOff,
        knife_scene(),
        "lemon",
        DEMO_ITEM_ON_BOARD,
        DEMO_SEED,
    )
    .expect("cut_off records on the simulated lemon");
    let skill = Arc::new(FittedSkill::fit("cut_off", &demo, &FitOptions::default()).expect("fit"));
    (demo, skill)
}

/// The blade's edge direction in the horizontal plane at `pose` (the knife's edge is TCP x).
fn edge_direction(pose: &Isometry3<f64>) -> Vector3<f64> {
    let e = pose.rotation * Vector3::x();
    Vector3::new(e.x, e.y, 0.0).normalize()
}

/// One run's outcome.
struct CutRun {
    status: MotionStatus,
    /// TCP position when the motion ended, m.
    end: Vector3<f64>,
    /// The item's centre then (board surface), m.
    target: Vector3<f64>,
    through: bool,
}

/// Runs cut_off by `method` on a catalogue `food` where the demo's lemon lay, configured as
/// the `cut` node configures it; `board_move` = (seconds into the cut, shift in m) slides the
/// board and item. Records for the demonstration's duration plus `MAX_SHIFT`.
fn run_cut(
    demo: &Demonstration,
    skill: &Arc<FittedSkill>,
    food: &str,
    method: Method,
    board_move: Option<(f64, Vector3<f64>)>,
) -> CutRun {
    let BoardCell {
        mut cell, board, ..
    } = BoardCell::new(knife_scene(), food, DEMO_ITEM_ON_BOARD).expect("cell");
    let item_centre = |cell: &sous_sim::Cell| {
        let b = cell.contact_model(board).expect("board model");
        b.item_pose(0).expect("item").translation.vector
    };

    // Bring the arm to the demonstration's start (not part of the comparison).
    let start = demo.pose(0);
    let tcp = cell.state().tcp;
    // Slow enough that the compliant arm does not sag onto an item taller than the lemon on
    // its way to the start, 2 cm above the lemon.
    let to_start = DemoScript::move_to(tcp, &start, 4.0, Gains::default());
    cell.execute(Box::new(ScriptedMotion::new(to_start, "to_start")))
        .expect("execute");
    while cell.motion_status().is_running() {
        cell.step();
    }
    assert_eq!(cell.motion_status(), MotionStatus::Succeeded, "{food}");

    let goal = demo.position(demo.len() - 1);
    let initial = item_centre(&cell);
    let target = TargetHandle::default();
    target.set(initial);
    // The `cut` node's settings for a cut_off at its default force limit, ending within 4 mm.
    let config = DmpMotionConfig {
        keep_goal_depth: true,
        max_force: 40.0,
        tolerance: 0.004,
        ..in_food(&DmpMotionConfig::default(), method)
    };
    let from = cell.state().tcp;
    let motion = DmpMotion::new(skill.clone(), &from, goal, None, config)
        .expect("motion")
        .with_target(target.clone(), initial);
    cell.execute(Box::new(motion)).expect("execute");
    let mut end = None;
    let steps = ((demo.duration() + MAX_SHIFT) / sous_sim::CONTROL_DT) as usize;
    for k in 0..steps {
        if let Some((at, shift)) = board_move {
            if k == (at / sous_sim::CONTROL_DT) as usize {
                let b = cell.contact_model_mut(board).expect("board model");
                let pose = Translation3::from(shift) * *b.pose();
                b.set_pose(pose);
            }
        }
        cell.step();
        target.set(item_centre(&cell));
        if end.is_none() && !cell.motion_status().is_running() {
            end = Some((
                cell.motion_status(),
                cell.state().tcp.translation.vector,
                item_centre(&cell),
            ));
        }
    }
    let (status, end, target) = end.unwrap_or((
        cell.motion_status(),
        cell.state().tcp.translation.vector,
        item_centre(&cell),
    ));
    let through = cell.contact_model(board).expect("board model").items()[0].is_cut_through();
    CutRun {
        status,
        end,
        target,
        through,
    }
}

/// The soft-skinned tomato (E = 0.3 MPa), the stiffer cucumber (2.5 MPa) and the soft kiwi
/// under its skin: fruit and vegetables, where seed 000 finds compensation pays on every food.
const FOODS: [&str; 3] = ["tomato", "cucumber", "kiwi"];

#[test]
fn force_compensation_and_replanning_reproduce_the_demonstrated_force_profile_better() {
    let spec = MatrixSpec {
        foods: FOODS.iter().map(|f| f.to_string()).collect(),
        skills: vec![KnifeSkill::CutOff],
        methods: sous::knife_skills::METHODS.to_vec(),
        trials: 1,
        seed: 1,
    };
    let scene = Path::new(env!("CARGO_MANIFEST_DIR")).join("trees/scenes/arm_knife.yaml");
    let placement = RandomPlacement {
        position: 0.1,
        yaw: 20f64.to_radians(),
    };
    let bench = Bench::new(spec, &scene, placement, None).expect("bench");
    let table = bench
        .run(None, 2, || false, |_| {})
        .expect("runs")
        .expect("not stopped");
    eprintln!("z-force cosine similarity to the shipped cut_off demonstration:");
    for food in FOODS {
        let e_f = |m: &str| {
            let c = table
                .cells
                .iter()
                .find(|c| c.food == food && c.method == m)
                .expect("cell");
            eprintln!(
                "  {food} {m:>2}: e_f {:.3}, {} of {} cut",
                c.e_f, c.successes, c.trials
            );
            assert_eq!(c.successes, c.trials, "{food} {m}: {:?}", table.runs);
            c.e_f
        };
        let (p, f, cr) = (e_f("p"), e_f("f"), e_f("cr"));
        // Seed 000's Table I: f- and cr-DMP above p-DMP on every food. Measured (seed 1, the
        // kerf's stick–slip friction): tomato 0.743 → 0.770 / 0.772, cucumber 0.738 → 0.900 /
        // 0.883, kiwi 0.538 → 0.761 / 0.738 (the speed-regularised friction gave 0.735 →
        // 0.819 / 0.825 on tomato: the soft tomato's force profile is mostly its flanks'
        // friction, which no longer creeps). The margin is half the smallest gain: one trial
        // per food, the board placed at random, is a sample, not the mean of Table I.
        assert!(f > p + 0.013, "{food}: f {f} vs p {p}");
        assert!(cr > p + 0.013, "{food}: cr {cr} vs p {p}");
    }
}

#[test]
fn cr_dmp_ends_its_cut_on_a_board_moved_3_cm_mid_cut_and_p_dmp_misses() {
    let (demo, skill) = lemon_demo();
    // Mid-cut: half-way through the demonstration; 3 cm along the blade, so the knife stays
    // in its kerf while the item's centre moves away from the p-DMP's goal.
    let shift = edge_direction(&demo.pose(0)) * 0.03;
    let at = 0.5 * demo.duration();
    let run = |m| run_cut(&demo, &skill, "tomato", m, Some((at, shift)));
    let (cr, p) = (run(Method::CompensatedReplanning), run(Method::Position));
    let cr_off = (cr.end - cr.target).xy().norm();
    let p_off = (p.end - p.target).xy().norm();
    eprintln!(
        "board moved 3 cm at {at:.2} s: cr-DMP {:?}, {:.1} mm off, through {}; \
         p-DMP {:?}, {:.1} mm off, through {}",
        cr.status,
        cr_off * 1e3,
        cr.through,
        p.status,
        p_off * 1e3,
        p.through
    );
    assert_eq!(cr.status, MotionStatus::Succeeded);
    assert!(cr.through, "cr-DMP did not cut through");
    assert!(cr_off < 0.005, "cr-DMP ends {:.1} mm off", cr_off * 1e3);
    // p-DMP keeps its demonstrated goal: it ends about the 3 cm the board moved away.
    assert!(p_off > 0.02, "p-DMP ends only {:.1} mm off", p_off * 1e3);
}
