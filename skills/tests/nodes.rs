//! The skill nodes in behaviour trees: registered with the engine, loaded from YAML, ticked
//! at 100 Hz on the test cell with the shipped demonstrations.

mod common;

use std::path::Path;

use common::{lemon, TestCell};
use nalgebra::{Isometry3, Translation3};
use sous_engine::yaml::load_str;
use sous_engine::{Registry, Runner, Status, Tree, Value};
use sous_skills::demo::script::DemoScene;

fn run_tree(yaml: &str, cell: &mut TestCell) -> (sous_engine::RunOutcome, Tree<TestCell>) {
    let mut registry = Registry::<TestCell>::new();
    sous_skills::register(&mut registry).expect("register");
    let loaded =
        load_str(yaml, Path::new("test.yaml"), &registry).unwrap_or_else(|e| panic!("{e:?}"));
    let mut tree = Tree::build(&loaded.tree, &registry).unwrap_or_else(|e| panic!("{e:?}"));
    let outcome = Runner::new()
        .tick_hz(100.0)
        .unwrap()
        .max_seconds(60.0)
        .unwrap()
        .run(&mut tree, cell);
    (outcome, tree)
}

fn home() -> Isometry3<f64> {
    DemoScene::default().home
}

#[test]
fn every_skill_kind_is_registered_with_typed_ports_and_needs_the_robot() {
    let mut registry = Registry::<TestCell>::new();
    sous_skills::register(&mut registry).unwrap();
    for kind in [
        "approach",
        "retract",
        "roll",
        "cut",
        "slice",
        "reach_until_contact",
        "probe_material",
        "measure_thickness",
        "monitor_cut",
    ] {
        let spec = registry
            .spec(kind)
            .unwrap_or_else(|| panic!("{kind} missing"));
        assert_eq!(spec.needs, vec![sous_engine::Capability::Robot], "{kind}");
        assert!(
            spec.ports.iter().all(|p| !p.doc.is_empty()),
            "{kind} has an undocumented port"
        );
    }
    assert!(
        sous_skills::register(&mut registry).is_err(),
        "registering twice must be refused"
    );
}

#[test]
fn approach_cut_retract_measure_on_a_lemon() {
    let mut cell = TestCell::new(home(), Some(lemon()));
    let yaml = r#"
blackboard:
  cut_end: [0.5, 0.0, 0.02]
tree:
  sequence:
    - approach: { to: [0.5, 0.0, 0.08], height: 0.02 }
    - cut: { skill: cut_off, method: cr, target: $cut_end }
    - retract: { height: 0.1 }
    - approach: { to: [0.5, 0.0, 0.1] }
    - measure_thickness: { table_height: 0.02, thickness: $thickness }
"#;
    let (outcome, tree) = run_tree(yaml, &mut cell);
    assert_eq!(outcome.status, Status::Success, "{:?}", outcome.reason);
    // The lemon (60 mm) is cut through to the board: the probe finds the board (the cut
    // node ends a cut_off only with the knife on it).
    let Some(Value::Float(thickness)) = tree.blackboard().get("thickness") else {
        panic!("no thickness")
    };
    assert!(*thickness < 0.004, "thickness {thickness}");
}

#[test]
fn measure_thickness_and_probe_material_read_the_item() {
    let start = Isometry3::from_parts(Translation3::new(0.5, 0.0, 0.12), home().rotation);
    let mut cell = TestCell::new(start, Some(lemon()));
    let yaml = r#"
tree:
  sequence:
    - measure_thickness: { table_height: 0.02, force: 0.5, thickness: $t }
    - probe_material: { depth: 0.002, stiffness: $k, hardness: $w }
"#;
    let (outcome, tree) = run_tree(yaml, &mut cell);
    assert_eq!(outcome.status, Status::Success, "{:?}", outcome.reason);
    let get = |k: &str| match tree.blackboard().get(k) {
        Some(Value::Float(v)) => *v,
        v => panic!("{k}: {v:?}"),
    };
    assert!((get("t") - 0.06).abs() < 1e-3, "thickness {}", get("t"));
    // The lemon's elastic stiffness is 2000 N/m.
    assert!((get("k") - 2000.0).abs() < 200.0, "stiffness {}", get("k"));
    assert!(get("w") > 3.0 && get("w") < 6.1, "hardness {}", get("w"));
}

#[test]
fn roll_forward_and_back_along_a_stroke() {
    let start = Isometry3::from_parts(Translation3::new(0.44, 0.0, 0.03), home().rotation);
    let mut cell = TestCell::new(start, Some(common::dough_slab()));
    cell.board_top = 0.0;
    let yaml = r#"
blackboard:
  stroke: { start: [0.44, 0.0, 0.012], direction: [1.0, 0.0, 0.0], length: 0.12 }
tree:
  sequence:
    - approach: { to: $stroke.start, height: 0.0 }
    - roll: { stroke: $stroke, direction: forward, force: 10.0 }
    - roll: { stroke: $stroke, direction: back, force: 10.0 }
    - retract: { height: 0.05 }
"#;
    let (outcome, _) = run_tree(yaml, &mut cell);
    assert_eq!(outcome.status, Status::Success, "{:?}", outcome.reason);
    assert!((cell.tcp.translation.x - 0.44).abs() < 0.01);
}

#[test]
fn a_halted_skill_withdraws_its_motion_and_bad_inputs_fail_with_a_reason() {
    let mut cell = TestCell::new(home(), None);
    // The timeout halts the approach half way.
    let yaml = r#"
tree:
  timeout:
    seconds: 0.5
    child:
      approach: { to: [0.5, 0.1, 0.1] }
"#;
    let (outcome, _) = run_tree(yaml, &mut cell);
    assert_eq!(outcome.status, Status::Failure);
    let before = cell.tcp;
    sous_engine::World::advance(&mut cell, 0.5).unwrap();
    assert_eq!(cell.tcp, before, "the arm kept moving after the halt");

    let mut cell = TestCell::new(home(), None);
    let (outcome, _) = run_tree(
        // A literal `q` is refused at load; one read from the blackboard, at run time.
        "blackboard: { m: q }\ntree:\n  cut: { method: $m, target: [0.5, 0.0, 0.02] }\n",
        &mut cell,
    );
    assert_eq!(outcome.status, Status::Failure);
    let reason = outcome.reason.unwrap_or_default();
    assert!(
        reason.contains("invalid_input") && reason.contains("method"),
        "{reason}"
    );
}

#[test]
fn slice_uses_seed_001_parameters() {
    let start = Isometry3::from_parts(Translation3::new(0.5, 0.0, 0.09), home().rotation);
    let mut cell = TestCell::new(start, None);
    let (outcome, _) = run_tree("tree:\n  slice: { material: cucumber }\n", &mut cell);
    assert_eq!(outcome.status, Status::Success, "{:?}", outcome.reason);
    // 4 cm down (Table 6.1, cucumber).
    assert!(
        (cell.tcp.translation.z - 0.05).abs() < 0.003,
        "z {}",
        cell.tcp.translation.z
    );
}

/// With `plane`, a stroke starts in the cut's plane (normal to the blade, the tool's y), not
/// where the knife lags: a knife 4 mm off the plane across the blade saws on the plane, and
/// along the blade and in height it starts where it is.
#[test]
fn slice_strokes_start_in_the_cuts_plane() {
    let blade_normal = home().rotation * nalgebra::Vector3::y();
    let start = Isometry3::from_parts(
        Translation3::from(nalgebra::Vector3::new(0.5, 0.0, 0.09) + blade_normal * 0.004),
        home().rotation,
    );
    let q = home().rotation.into_inner().coords;
    let end_offset = |plane: &str| {
        let mut cell = TestCell::new(start, None);
        let yaml = format!("tree:\n  slice: {{ material: cucumber{plane} }}\n",);
        let (outcome, _) = run_tree(&yaml, &mut cell);
        assert_eq!(outcome.status, Status::Success, "{:?}", outcome.reason);
        let off = cell.tcp.translation.vector - nalgebra::Vector3::new(0.5, 0.0, 0.09);
        (off.dot(&blade_normal), off.z)
    };
    let on_plane = format!(
        ", plane: {{ position: [0.5, 0.0, 0.2], orientation: [{}, {}, {}, {}] }}",
        q.w, q.x, q.y, q.z
    );
    let (across, down) = end_offset(&on_plane);
    assert!(across.abs() < 3e-4, "{across}");
    assert!((down + 0.04).abs() < 0.003, "{down}");
    let (across, _) = end_offset("");
    assert!((across - 0.004).abs() < 3e-4, "{across}");
}

/// `monitor_cut` beside a guarded descent through the test cell's lemon: the monitor writes
/// the events as they come, and `cut_event` halts the descent once the knife is through on
/// the board, before the move's own 30 N threshold would end it (and fail the tree). The
/// descent is slower than the monitor's stop speed: this position-controlled test arm
/// ploughs on into the board where a compliant one would stop.
#[test]
fn monitor_cut_and_cut_event_stop_a_descent_when_the_cut_is_through() {
    let run = |x: f64| {
        let start = Isometry3::from_parts(Translation3::new(x, 0.0, 0.082), home().rotation);
        let mut cell = TestCell::new(start, Some(lemon()));
        let yaml = r#"
blackboard: { event: in_air }
tree:
  parallel:
    success_count: 1
    children:
      - monitor_cut: { event: $event }
      - reactive_fallback:
          - cut_event: { is: on_board|through, event: $event }
          - sequence:
              - reach_until_contact: { threshold: 30.0, max_distance: 0.1, speed: 0.0015 }
              - always_failure
"#;
        let (outcome, tree) = run_tree(yaml, &mut cell);
        assert_eq!(outcome.status, Status::Success, "{:?}", outcome.reason);
        let event = match tree.blackboard().get("event") {
            Some(Value::String(e)) => e.clone(),
            v => panic!("event: {v:?}"),
        };
        (event, cell.wrench[2], cell.tcp.translation.z)
    };
    // Through the lemon: elastic to 6 N, cut at 6 N, then the board at 2·10⁵ N/m.
    let (event, force, z) = run(0.5);
    assert_eq!(event, "through");
    assert!(force > 6.0 && force < 30.0, "stopped at {force} N");
    assert!((z - common::BOARD_TOP).abs() < 5e-4, "stopped at z = {z}");
    // Beside the lemon the knife comes down on the bare board.
    let (event, force, _) = run(0.6);
    assert_eq!(event, "on_board");
    assert!(force < 30.0, "stopped at {force} N");
}
