//! Injected faults act on what the tree perceives and on the arm, never on the world: a
//! biased F/T sensor reads more while the contact is unchanged, a reflex stop stops the arm
//! until it is cleared, dropped frames fail `capture`, blank frames are black, and an
//! occluded board marker is no longer found.

use sous_engine::World;
use sous_perception::{Camera, CameraError};
use sous_sim::faults::{Fault, FaultKind};
use sous_sim::{Cell, Scene};

fn fault(kind: FaultKind, at: f64, duration: f64) -> Fault {
    Fault {
        kind,
        at,
        duration,
        force: [0.0; 3],
        board_move: [0.0; 3],
        marker: None,
    }
}

fn cell(file: &str, faults: Vec<Fault>) -> Cell {
    let path = format!("{}/../trees/scenes/{file}", env!("CARGO_MANIFEST_DIR"));
    let mut scene = Scene::load(std::path::Path::new(&path)).expect("scene");
    scene.faults = faults;
    Cell::builder(scene).build().expect("cell")
}

#[test]
fn a_biased_sensor_reads_more_while_the_contact_is_unchanged() {
    let bias = Fault {
        force: [0.0, 0.0, 3.0],
        ..fault(FaultKind::ForceBias, 0.5, 1.0)
    };
    let mut cell = cell("arm_default.yaml", vec![bias]);
    let mut clean = self::cell("arm_default.yaml", Vec::new());
    cell.advance(1.2).expect("runs");
    clean.advance(1.2).expect("runs");
    let read = cell.state().wrench[2] - clean.state().wrench[2];
    assert!((read - 3.0).abs() < 0.1, "the sensor reads {read} N more");
    assert_eq!(cell.peak_contact_force(), clean.peak_contact_force());
    cell.advance(1.0).expect("runs");
    clean.advance(1.0).expect("runs");
    let after = cell.state().wrench[2] - clean.state().wrench[2];
    assert!(after.abs() < 0.1, "{after} N left after the bias ended");
}

#[test]
fn a_reflex_stop_stops_the_arm_until_it_is_cleared() {
    let mut cell = cell(
        "arm_default.yaml",
        vec![fault(FaultKind::ReflexStop, 0.3, 0.0)],
    );
    cell.advance(0.2).expect("runs");
    assert_eq!(cell.stop_reason(), None);
    let _ = cell.advance(0.2);
    let reason = cell.stop_reason().expect("stopped").to_string();
    assert!(reason.starts_with("reflex_stop"), "{reason}");
    cell.clear_stop();
    cell.advance(0.5).expect("runs again");
    assert_eq!(cell.stop_reason(), None, "a reflex stop is an instant");
}

#[test]
fn dropped_frames_fail_capture_blank_ones_are_black_and_a_hidden_marker_is_not_found() {
    let mut cell = cell(
        "slicing_cucumber.yaml",
        vec![
            fault(FaultKind::DropFrames, 0.1, 0.2),
            fault(FaultKind::BlankFrames, 0.4, 0.2),
            fault(FaultKind::OccludeMarker, 0.7, 0.2),
        ],
    );
    let mean = |cell: &mut Cell| -> f64 {
        let frame = cell.capture().expect("a frame");
        opencv::core::mean(&frame.image, &opencv::core::no_array()).expect("mean")[0]
    };
    let seen = mean(&mut cell);
    assert!(seen > 20.0, "a lit table, mean {seen}");
    let detector = sous_perception::MarkerDetector::new().expect("detector");
    let board = |cell: &mut Cell| {
        let frame = cell.capture().expect("a frame");
        let markers = detector.detect(&frame.image).expect("detects");
        markers.iter().any(|m| m.id == 7)
    };
    assert!(
        board(&mut cell),
        "the board's marker is seen before the faults"
    );
    cell.advance(0.15).expect("runs");
    match cell.capture() {
        Err(CameraError::Failed(m)) => assert!(m.starts_with("dropped_frame"), "{m}"),
        other => panic!("expected a dropped frame, got {:?}", other.map(|f| f.time)),
    }
    cell.advance(0.3).expect("runs");
    assert_eq!(mean(&mut cell), 0.0, "a blank frame is black");
    cell.advance(0.3).expect("runs");
    assert!(!board(&mut cell), "the occluded marker is still found");
    cell.advance(0.3).expect("runs");
    assert!(board(&mut cell), "the marker is seen again after the fault");
}
