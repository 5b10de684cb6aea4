//! The slicing mission through the `sous` binary on the simulated cell: a cucumber on a board
//! placed at random is cut into five 1 cm slices within ±1.5 mm (judged on the food model's
//! truth), a material the table cannot slice fails cleanly with the arm parked, a run whose
//! tree succeeds but whose checks fail is a failure that names the check, and scene errors
//! point at their line.

use std::fs;
use std::path::Path;

mod common;
mod mission;
use common::OutDir;
use mission::{last_tcp_z, report, sous};

fn run_slicing(out: &Path, scene: &str, seed: &str) -> std::process::Output {
    run_tree("trees/slicing.yaml", out, scene, seed)
}

fn run_tree(tree: &str, out: &Path, scene: &str, seed: &str) -> std::process::Output {
    sous(&[
        "run",
        tree,
        "--scene",
        scene,
        "--seed",
        seed,
        "--quiet",
        "--out",
        out.to_str().expect("utf-8 path"),
    ])
}

/// Cucumber, 5 slices of 1 cm, on a seed of random board placement: every slice within
/// ±1.5 mm of the food model's truth, under the cell's force limit, parked at the end, and the
/// same seed gives the same trace byte for byte.
#[test]
fn a_cucumber_is_cut_into_five_slices_within_tolerance_and_the_run_repeats_exactly() {
    let (a, b) = (OutDir::new("slicing-a"), OutDir::new("slicing-b"));
    let run = run_slicing(&a, "trees/scenes/slicing_cucumber.yaml", "3");
    let r = report(&a);
    assert_eq!(
        run.status.code(),
        Some(0),
        "{}\n{}",
        String::from_utf8_lossy(&run.stderr),
        serde_json::to_string_pretty(&r).unwrap_or_default()
    );
    assert_eq!(r["status"], "success");
    // The scene's choice of integrator is reported, not only a command line's.
    assert_eq!(r["integrator"], "chain");
    assert_eq!(r["metrics"]["slices_requested"], 5);
    assert_eq!(r["metrics"]["slices_cut"], 5);
    let slices = r["slices"].as_array().expect("per-slice results");
    assert_eq!(slices.len(), 5);
    for s in slices {
        let e = s["error_m"].as_f64().expect("error_m");
        assert!(e.abs() <= 0.0015, "slice {s}");
    }
    let max_force = r["metrics"]["max_force_n"].as_f64().expect("max force");
    assert!(
        max_force > 1.0 && max_force < 30.0,
        "max force {max_force} N"
    );
    assert!(r["metrics"]["energy_j"].as_f64().expect("energy") > 0.0);
    assert!(r["metrics"]["cut_time_s"].as_f64().expect("cut time") > 0.0);
    for f in [
        "plots/slice_thickness.png",
        "plots/force_position.png",
        "summary.md",
    ] {
        assert!(a.join(f).is_file(), "{f} missing");
    }
    assert!((last_tcp_z(&a) - 0.30).abs() < 0.01, "the knife is parked");

    run_slicing(&b, "trees/scenes/slicing_cucumber.yaml", "3");
    for f in ["trace.jsonl", "telemetry.csv"] {
        assert_eq!(
            fs::read(a.join(f)).expect("a"),
            fs::read(b.join(f)).expect("b"),
            "{f} differs between two runs of the same seed"
        );
    }
}

/// Seed 001's two foods it could not cut (Table 6.1: "Not Possible"): the press names them
/// (corn's reference differs from potato's mostly in the stiffness-to-hardness ratio, which
/// the camera's width cannot move; the squash's outline is seen 11–13 % wide), the mission
/// fails with `not_sliceable` after one press (a verdict is not retried), says so in the
/// summary's first line, and leaves the knife parked clear of the item.
#[test]
fn a_material_that_cannot_be_sliced_fails_with_its_reason_and_the_knife_parked_clear() {
    for (food, seed) in [("corn", "1"), ("squash", "2")] {
        let out = OutDir::new(&format!("slicing-{food}"));
        let run = run_slicing(&out, &format!("trees/scenes/slicing_{food}.yaml"), seed);
        assert_eq!(run.status.code(), Some(1), "{food}");
        let r = report(&out);
        assert_eq!(r["status"], "failure", "{food}");
        let reason = r["reason"].as_str().expect("a reason");
        assert!(reason.contains("not_sliceable"), "{food}: {reason}");
        assert_eq!(r["metrics"]["slices_cut"], 0, "{food}");
        let md = fs::read_to_string(out.join("summary.md")).expect("summary");
        assert!(
            md.lines().next().unwrap_or("").contains("not_sliceable"),
            "{food}: {md}"
        );
        let presses = fs::read_to_string(out.join("trace.jsonl"))
            .expect("trace")
            .lines()
            .filter(|l| l.contains("\"node\":\"press\"") && l.contains("\"to\":\"running\""))
            .count();
        assert_eq!(presses, 1, "{food}: the verdict was asked {presses} times");
        assert!(
            last_tcp_z(&out) > 0.05,
            "{food}: the knife was left in the item"
        );
    }
}

/// Runs the slicing mission on `scene` and checks that the press named `material` and took its
/// row of Table 6.1 (`amplitude`, `height`, m), and that five slices came out within
/// tolerance; returns the report.
fn cut_as(
    scene: &str,
    seed: &str,
    material: &str,
    amplitude: f64,
    height: f64,
) -> serde_json::Value {
    let out = OutDir::new(&format!("slicing-{material}"));
    let run = run_slicing(&out, scene, seed);
    let r = report(&out);
    assert_eq!(
        run.status.code(),
        Some(0),
        "{}\n{}",
        String::from_utf8_lossy(&run.stderr),
        serde_json::to_string_pretty(&r).unwrap_or_default()
    );
    let written = |key: &str| first_write(&out, key);
    assert_eq!(written("material"), material);
    assert_eq!(written("amplitude").as_f64(), Some(amplitude));
    assert_eq!(written("height").as_f64(), Some(height));
    assert_five_slices_within_tolerance(&r);
    r
}

/// Seed 001 §5.3.3: the press tells tofu from cucumber and each gets its own row of Table 6.1
/// (tofu: no sawing, 5 cm per action), and the tofu is cut as well.
#[test]
fn tofu_gets_its_own_slice_parameters_from_the_probe_and_is_cut_within_tolerance() {
    cut_as("trees/scenes/slicing_tofu.yaml", "5", "tofu", 0.0, 0.05);
}

/// The potato-like item: the press calls it potato and gets its row of Table 6.1 (6 cm, 3 cm),
/// and its saw stays under the force limit (its toughness, ≈ 5× cucumber's, would need a
/// 60 N push to cut straight down) and cuts five slices within tolerance.
#[test]
fn a_potato_gets_its_own_slice_parameters_and_is_cut_within_tolerance_under_the_force_limit() {
    let r = cut_as(
        "trees/scenes/slicing_potato.yaml",
        "7",
        "potato",
        0.06,
        0.03,
    );
    // Measured at seed 7: 18.8 N at the sensor, against the tree's 28 N and the cell's 30 N.
    let peak = r["metrics"]["max_force_n"].as_f64().expect("max_force_n");
    assert!(peak < 25.0, "peak force {peak} N");
}

/// An item lying against the board's marker is still found: the search refuses blobs that
/// run past its square (the table), not ones that touch the hole it leaves for the marker. A
/// 20 × 12 cm spaghetti squash there was refused as `no_item` before.
#[test]
fn an_item_against_the_marker_is_located() {
    let out = OutDir::new("slicing-beside-marker");
    let scene = item_scene(
        &out,
        "{ food: spaghetti_squash, position: [-0.045, 0.0], yaw: 0.0 }",
    );
    run_slicing(&out, &scene, "1");
    let item = first_write(&out, "item");
    // The squash is 20 cm long and 12 cm wide; its outline, back-projected at 2 cm above the
    // board while it is widest at 6 cm, reads about 1.5 cm larger.
    let (length, width) = (item["length"].as_f64(), item["width"].as_f64());
    assert!(
        length.is_some_and(|l| (l - 0.2).abs() < 0.02)
            && width.is_some_and(|w| (w - 0.12).abs() < 0.02),
        "{item}"
    );
}

/// An item spanning the board from edge to edge is found and sliced: within the board's
/// outline its pixels are the item's, though they touch the table at both ends (a 24 cm
/// cucumber on the 25 cm board was refused as `no_item` before).
#[test]
fn an_item_as_long_as_the_board_is_wide_is_located_and_sliced() {
    let out = sliced(
        "slicing-long-item",
        "{ food: cucumber, position: [-0.05, 0.0], yaw: 1.5708, size: { length: 0.24 } }",
        "2",
    );
    let item = first_write(&out, "item");
    let length = item["length"].as_f64().expect("length");
    assert!((length - 0.24).abs() < 0.015, "{item}");
}

/// A zucchini 1.4× as wide as the one its reference press was made on presses much like a
/// corn of that width (which cannot be sliced); the camera sees it green, the colour of the
/// zucchini's reference, and the probe names it zucchini: five slices within ±1.5 mm.
#[test]
fn a_zucchini_wider_than_its_reference_is_named_by_its_colour_and_sliced() {
    let out = sliced(
        "slicing-wide-zucchini",
        "{ food: zucchini, position: [-0.05, 0.0], yaw: 1.5708, size: { radius: 0.028 } }",
        "4",
    );
    assert_eq!(first_write(&out, "material"), "zucchini");
    let colour = first_write(&out, "item")["colour"].clone();
    assert_eq!(colour, serde_json::json!([45.0, 110.0, 40.0]), "{colour}");
}

/// A food seed 001's Table 6.1 lacks (a fresh carrot; the table has an old one) is named by
/// its own reference press and cut with the parameters of the nearest food the table can
/// slice. Nearest among the table's foods alone, its press and its orange came out as a
/// spaghetti squash, and the run was refused as not sliceable.
#[test]
fn a_food_the_table_lacks_is_cut_as_the_nearest_food_it_can_slice() {
    let out = sliced(
        "slicing-carrot",
        "{ food: carrot, position: [-0.05, 0.0], yaw: 1.5708 }",
        "7",
    );
    assert_eq!(first_write(&out, "material"), "carrot");
    // Table 6.1's old carrot: 3.3 cm amplitude.
    assert_eq!(first_write(&out, "amplitude"), 0.033);
}

/// The shipped mission on the cucumber scene with `item` (a YAML flow map) instead, at
/// `seed`, in `out/NAME`: it succeeds with five slices within ±1.5 mm.
fn sliced(name: &str, item: &str, seed: &str) -> OutDir {
    let out = OutDir::new(name);
    let scene = item_scene(&out, item);
    let run = run_slicing(&out, &scene, seed);
    let r = report(&out);
    assert_eq!(
        run.status.code(),
        Some(0),
        "{}\n{}",
        String::from_utf8_lossy(&run.stderr),
        serde_json::to_string_pretty(&r).unwrap_or_default()
    );
    assert_five_slices_within_tolerance(&r);
    out
}

/// A scene in `out` that is the shipped cucumber scene with `item` (a YAML flow map) on the
/// board instead; its path.
fn item_scene(out: &Path, item: &str) -> String {
    fs::create_dir_all(out).expect("out dir");
    let scene = out.join("scene.yaml");
    let base = Path::new(env!("CARGO_MANIFEST_DIR")).join("trees/scenes/slicing_cucumber.yaml");
    fs::write(
        &scene,
        format!("extends: {}\nitems:\n  - {item}\n", base.display()),
    )
    .expect("scene");
    scene.to_str().expect("utf-8 path").to_string()
}

/// The first value the run's trace shows written to `key`.
fn first_write(out: &Path, key: &str) -> serde_json::Value {
    let trace = fs::read_to_string(out.join("trace.jsonl")).expect("trace");
    trace
        .lines()
        .filter_map(|l| serde_json::from_str::<serde_json::Value>(l).ok())
        .find(|e| e["event"] == "write" && e["key"] == key)
        .map(|e| e["value"].clone())
        .unwrap_or_else(|| panic!("{key} never written"))
}

fn assert_five_slices_within_tolerance(r: &serde_json::Value) {
    assert_eq!(r["metrics"]["slices_cut"], 5);
    for s in r["slices"].as_array().expect("per-slice results") {
        assert!(
            s["error_m"].as_f64().expect("error_m").abs() <= 0.0015,
            "slice {s}"
        );
    }
}

/// Seed 002 §III-D in the mission: the probe names the material, its reference hardness
/// gives the firmness level (cucumber 7, tofu 1), the table gives the policy learned for it,
/// and each cut pressed with that policy goes through to the board: five slices within
/// ±1.5 mm, under the force limit, each press well within its 30 s.
#[test]
fn the_policy_learned_for_the_items_firmness_cuts_cucumber_and_tofu_within_tolerance() {
    for (scene, seed, level) in [
        ("trees/scenes/slicing_cucumber.yaml", "4", 7),
        ("trees/scenes/slicing_tofu.yaml", "2", 1),
    ] {
        let out = OutDir::new("slicing-learned");
        let run = run_tree("trees/slicing_learned.yaml", &out, scene, seed);
        let r = report(&out);
        assert_eq!(
            run.status.code(),
            Some(0),
            "{scene}: {}\n{}",
            String::from_utf8_lossy(&run.stderr),
            serde_json::to_string_pretty(&r).unwrap_or_default()
        );
        assert_eq!(first_write(&out, "firmness"), level, "{scene}");
        assert_eq!(first_write(&out, "theta").as_array().map(Vec::len), Some(4));
        assert_five_slices_within_tolerance(&r);
        let max_force = r["metrics"]["max_force_n"].as_f64().expect("max force");
        assert!(max_force < 30.0, "{scene}: max force {max_force} N");
        // Six presses (the heel trim and five slices).
        let pressing = r["metrics"]["cut_time_s"].as_f64().expect("cut time");
        assert!(
            pressing > 0.0 && pressing < 6.0 * 10.0,
            "{scene}: pressed {pressing} s"
        );
    }
}

#[test]
fn a_tree_that_succeeds_with_a_failing_check_is_a_failure_that_names_the_check() {
    let dir = OutDir::new("slicing-check");
    fs::create_dir_all(&*dir).expect("dir");
    let scene = Path::new(env!("CARGO_MANIFEST_DIR")).join("trees/scenes/arm_knife.yaml");
    let tree = dir.join("wait.yaml");
    fs::write(
        &tree,
        format!(
            "scene: {}\nblackboard: {{ bound: 0.5 }}\nreport:\n  metrics:\n    - {{ measure: arm.max_force, max: $bound }}\n    - {{ measure: arm.energy, min: 1.0 }}\ntree:\n  wait: {{ seconds: 0.2 }}\n",
            scene.display()
        ),
    )
    .expect("tree");
    let out = dir.join("out");
    let run = sous(&[
        "run",
        tree.to_str().expect("utf-8"),
        "--quiet",
        "--out",
        out.to_str().expect("utf-8"),
    ]);
    assert_eq!(run.status.code(), Some(1));
    let r = report(&out);
    assert_eq!(r["status"], "failure");
    assert_eq!(r["checks"]["energy_j"], "fail");
    let md = fs::read_to_string(out.join("summary.md")).expect("summary");
    let first = md.lines().next().unwrap_or("");
    assert!(
        first.starts_with("# ❌ FAILURE")
            && first.contains("energy")
            && first.contains("1 of 2 checks fail"),
        "{first}"
    );
}

#[test]
fn a_report_naming_a_missing_node_or_measure_is_refused_with_its_place() {
    let dir = OutDir::new("slicing-report-errors");
    fs::create_dir_all(&*dir).expect("dir");
    let tree = dir.join("bad.yaml");
    // `sous check` on `text`: it must refuse it, and what it says.
    let refused = |text: &str| {
        fs::write(&tree, text).expect("tree");
        let check = sous(&["check", tree.to_str().expect("utf-8")]);
        assert_eq!(check.status.code(), Some(1));
        String::from_utf8_lossy(&check.stderr).into_owned()
    };
    let err = refused(
        "report:\n  events: [ { node: cut_dnoe, label: slice } ]\n  metrics:\n    - { measure: slices.cutt }\ntree:\n  sequence:\n    - wait: { name: cut_done, seconds: 0.1 }\n",
    );
    assert!(
        err.contains("bad.yaml:2:") && err.contains("did you mean `cut_done`"),
        "{err}"
    );
    // The engine's error stops the load before the measure is looked at; fixed, the measure's turn.
    let err = refused(
        "report:\n  metrics:\n    - { measure: slices.cutt }\ntree:\n  wait: { seconds: 0.1 }\n",
    );
    assert!(
        err.contains("bad.yaml:3:") && err.contains("did you mean `slices.cut`"),
        "{err}"
    );
}

#[test]
fn scene_item_errors_point_at_their_line_and_column() {
    let dir = OutDir::new("slicing-scene-errors");
    fs::create_dir_all(&*dir).expect("dir");
    let good = fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("trees/scenes/slicing_cucumber.yaml"),
    )
    .expect("scene");
    let line_of = |text: &str, needle: &str| {
        text.lines()
            .position(|l| l.contains(needle))
            .expect("needle")
            + 1
    };
    for (bad, needle, message) in [
        (
            good.replace(
                "food: cucumber, position: [-0.05, 0.0]",
                "food: cucumbr, position: [-0.05, 0.0]",
            ),
            "cucumbr",
            "unknown food `cucumbr`",
        ),
        (
            good.replace(
                "position: [-0.05, 0.0], yaw: 1.5708",
                "position: [-0.05, 0.09], yaw: 1.5708",
            ),
            "0.09",
            "past the board's edge",
        ),
        (
            good.replace("yaw: 1.5708 }", "yaw: 1.5708, size: { length: .nan } }"),
            ".nan",
            "size.length",
        ),
        (
            good.replace(
                "position: [-0.05, 0.0], yaw: 1.5708",
                "position: [0.09, 0.0], yaw: 1.5708",
            ),
            "0.09, 0.0",
            "covers the board's marker",
        ),
    ] {
        let scene = dir.join("scene.yaml");
        fs::write(&scene, &bad).expect("scene");
        let run = sous(&[
            "run",
            "trees/slicing.yaml",
            "--scene",
            scene.to_str().expect("utf-8"),
            "--quiet",
            "--out",
            dir.join("out").to_str().expect("utf-8"),
        ]);
        // A wrong scene is wrong input: exit 1, as for a wrong tree (2 is for sous itself).
        assert_eq!(run.status.code(), Some(1), "{message}");
        let err = String::from_utf8_lossy(&run.stderr);
        let line = line_of(&bad, needle);
        assert!(
            err.contains(&format!("scene.yaml:{line}:")) && err.contains(message),
            "{message}: {err}"
        );
    }
}
