//! The vision nodes in a YAML tree, ticked against the simulated camera: measuring, planning a
//! stroke, locating the board and noticing that it moved, and the frames they save.

use std::collections::BTreeSet;
use std::path::Path;

use sous_engine::yaml::loader::load_str;
use sous_engine::{Registry, Status, Tree, Value};
use sous_perception::{FrameLog, FrameSelection, WorkspaceLayout};
use sous_sim::camera::{BoardAppearance, SensorEffects, SimCamera, TableScene, ThicknessMap};

/// An elliptical dough of semi-axes `a` (along x) and `b` (along y), m.
fn camera(a: f64, b: f64) -> SimCamera {
    let layout = WorkspaceLayout::default();
    let scene = TableScene::new(layout)
        .with_dough(ThicknessMap::ellipse([0.5, 0.0], a, b, 0.0, 0.012))
        .with_board(BoardAppearance::new(
            &layout,
            [0.78, 0.0],
            std::f64::consts::FRAC_PI_2,
        ))
        .with_effects(SensorEffects {
            noise_sigma: 2.0,
            ..SensorEffects::default()
        })
        .with_seed(7);
    SimCamera::new(scene).unwrap()
}

fn tree(yaml: &str) -> Tree<SimCamera> {
    let mut registry = Registry::new();
    sous_perception::register(&mut registry).unwrap();
    let loaded = load_str(yaml, Path::new("vision_nodes.yaml"), &registry)
        .unwrap_or_else(|f| panic!("{:?}", f.diagnostics));
    Tree::build(&loaded.tree, &registry).unwrap_or_else(|e| panic!("{e:?}"))
}

const MEASURE_AND_PLAN: &str = "
blackboard:
  target_diameter: 0.24
tree:
  fallback:
    - dough_within_tolerance: { name: done, target_diameter: $target_diameter, tolerance: 0.05, deviation: $deviation }
    - plan_stroke: { deviation: $deviation, stroke: $stroke }
";

#[test]
fn a_small_dough_is_out_of_tolerance_and_gets_a_stroke_toward_its_short_side() {
    let mut world = camera(0.10, 0.08);
    let mut t = tree(MEASURE_AND_PLAN);
    assert_eq!(t.tick(&mut world, 0.0), Status::Success);
    let Some(Value::Map(dev)) = t.blackboard().get("deviation") else {
        panic!("no deviation written")
    };
    let (x, y) = (dev["x"].as_f64().unwrap(), dev["y"].as_f64().unwrap());
    assert!((x - (0.20 - 0.24)).abs() < 0.0015, "x deviation {x}");
    assert!((y - (0.16 - 0.24)).abs() < 0.0015, "y deviation {y}");
    assert!(dev["shape_error"].as_f64().unwrap() > 0.05);
    let Some(Value::Map(stroke)) = t.blackboard().get("stroke") else {
        panic!("no stroke written")
    };
    let (Value::Vector3(start), Value::Vector3(end)) = (&stroke["start"], &stroke["end"]) else {
        panic!("stroke ends are not vectors: {stroke:?}")
    };
    // The shortest reach is along ±y (8 of 12 cm): the stroke runs that way, 2 × 4 cm long
    // but stopped 5 mm short of the edge.
    assert!(
        (end[1] - start[1]).abs() > 0.07 && (end[0] - start[0]).abs() < 0.005,
        "{start:?} → {end:?}"
    );
    assert!(
        (start[0] - 0.5).abs() < 0.01,
        "starts near the centroid: {start:?}"
    );
}

#[test]
fn a_dough_at_the_target_is_within_tolerance() {
    let mut world = camera(0.12, 0.118);
    let mut t = tree(MEASURE_AND_PLAN);
    assert_eq!(t.tick(&mut world, 0.0), Status::Success);
    assert!(
        t.blackboard().get("stroke").is_none(),
        "done: nothing planned"
    );
}

#[test]
fn the_board_is_located_and_its_move_is_noticed() {
    let mut world = camera(0.10, 0.08);
    let mut t = tree(
        "
tree:
  sequence:
    - marker_visible: { id: 7 }
    - marker_pose: { id: 7, pose: $board }
    - board_moved: { name: moved, reference: $board, threshold: 0.005, pose: $board_now }
",
    );
    // Nothing moved: the last condition fails with its reason.
    assert_eq!(t.tick(&mut world, 0.0), Status::Failure);
    let reason = &t.failure().unwrap().reason;
    assert!(reason.starts_with("not_moved"), "{reason}");
    let Some(Value::Pose(board)) = t.blackboard().get("board").cloned() else {
        panic!("no board pose")
    };
    let truth = world.scene.board.unwrap().marker(0.0).centre;
    for k in 0..3 {
        assert!(
            (board.position[k] - truth[k]).abs() < 0.002,
            "{board:?} vs {truth:?}"
        );
    }
    // The board slides 2 cm along y; a fresh tick sees it.
    if let Some(b) = world.scene.board.as_mut() {
        b.centre[1] += 0.02;
    }
    // Against the pose from before, the board has moved.
    // The reference is the pose from before, given to the tree as its initial entry.
    let mut t2 = tree(&format!(
        "blackboard:\n  board: {{ position: {:?}, orientation: {:?} }}\ntree:\n  board_moved: {{ reference: $board, pose: $board_now }}\n",
        board.position, board.orientation
    ));
    assert_eq!(t2.tick(&mut world, 1.0), Status::Success);
    let Some(Value::Pose(now)) = t2.blackboard().get("board_now") else {
        panic!("no current pose")
    };
    assert!(
        (now.position[1] - board.position[1] - 0.02).abs() < 0.002,
        "{now:?}"
    );
    // The first tree re-reads the reference each run: against the fresh pose nothing moved.
    assert_eq!(t.tick(&mut world, 2.0), Status::Failure);
}

/// As in the dough mission: the plan measures afresh (no `deviation` given), so each tick two
/// nodes capture at one instant.
const MEASURE_THEN_PLAN: &str = "
blackboard:
  target_diameter: 0.24
tree:
  fallback:
    - dough_within_tolerance: { name: done, target_diameter: $target_diameter, tolerance: 0.05, deviation: $deviation }
    - plan_stroke: { name: plan, target_diameter: $target_diameter, stroke: $stroke }
";

/// Ticks [`MEASURE_THEN_PLAN`] three times, saving frames with `selection`: at 0 s with the
/// arm still, at 1 s during a motion, at 2 s still again. The frames/ names, sorted, and how
/// many distinct contents they hold.
fn saved_frames(selection: FrameSelection) -> (Vec<String>, usize) {
    let dir = std::env::temp_dir().join(format!(
        "sous-vision-frames-{selection:?}-{}",
        std::process::id()
    ));
    let _ = std::fs::remove_dir_all(&dir);
    let mut world = camera(0.10, 0.08);
    world.frame_log = Some(FrameLog::new(dir.clone(), selection));
    let mut t = tree(MEASURE_THEN_PLAN);
    for (time, in_motion) in [(0.0, false), (1.0, true), (2.0, false)] {
        (world.time, world.in_motion) = (time, in_motion);
        assert_eq!(t.tick(&mut world, time), Status::Success);
    }
    world.frame_log.as_mut().unwrap().settle().unwrap();
    sous_perception::flush_frames().unwrap();
    let mut names: Vec<String> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().into_string().unwrap())
        .collect();
    names.sort();
    let contents: BTreeSet<Vec<u8>> = names
        .iter()
        .map(|n| std::fs::read(dir.join(n)).unwrap())
        .collect();
    std::fs::remove_dir_all(&dir).unwrap();
    (names, contents.len())
}

#[test]
fn a_frame_measured_and_planned_on_is_saved_once_and_strokes_skip_looks_in_motion() {
    // Each tick `done` and `plan` look at the same instant's frame: it is saved once, with
    // the plan's annotation (the stroke drawn).
    let (all, distinct) = saved_frames(FrameSelection::All);
    assert_eq!(all.len(), 6, "{all:?}");
    assert_eq!(distinct, 6, "no file is a copy of another: {all:?}");
    assert!(all.iter().all(|n| n.contains("_plan_")), "{all:?}");
    let (strokes, distinct) = saved_frames(FrameSelection::Strokes);
    assert_eq!(
        strokes,
        [
            "000000000_plan_annotated.png",
            "000000000_plan_raw.png",
            "000002000_plan_annotated.png",
            "000002000_plan_raw.png",
        ]
    );
    assert_eq!(distinct, 4);
}
