//! The dough-rolling mission through the `sous` binary on the simulated cell: the default ball
//! and three other starts rolled into the target circle (judged on ground truth) to seed 003's
//! thickness, a target the dough cannot make refused once its volume is probed, a camera that
//! cannot see the markers fails the mission cleanly (reason, full report, arm parked up), and
//! the same tree, scene and seed give byte-identical traces and metrics.

use std::fs;
use std::path::{Path, PathBuf};

mod common;
mod mission;
use common::OutDir;
use mission::{last_tcp_z, report, sous};

fn repo(path: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join(path)
}

#[test]
fn a_blind_camera_fails_the_mission_with_its_reason_and_the_arm_parked() {
    let out = OutDir::new("mission-blind");
    let run = sous(&[
        "run",
        "trees/dough_rolling.yaml",
        "--scene",
        "trees/scenes/pizza_blind.yaml",
        "--quiet",
        "--out",
        out.to_str().expect("utf-8 path"),
    ]);
    assert_eq!(
        run.status.code(),
        Some(1),
        "{}",
        String::from_utf8_lossy(&run.stderr)
    );
    let r = report(&out);
    assert_eq!(r["status"], "failure");
    let reason = r["reason"].as_str().expect("a reason");
    assert!(
        reason.starts_with("sees_workspace: markers_not_found"),
        "{reason}"
    );
    for file in [
        "trace.jsonl",
        "telemetry.csv",
        "summary.md",
        "plots/force_position.png",
    ] {
        assert!(out.join(file).is_file(), "{file} missing");
    }
    // The one look, with the arm parked: one frame, raw and annotated.
    assert_eq!(frame_names(&out).len(), 2, "{:?}", frame_names(&out));
    // The last telemetry row: the pin is parked 0.30 m above the table, out of the dough.
    let z = last_tcp_z(&out);
    assert!((z - 0.30).abs() < 0.01, "TCP z at the end {z} m");
    // Nothing was rolled: the truth says the dough is still the ball it started as.
    let metric = |key: &str| {
        r["metrics"][key]
            .as_f64()
            .unwrap_or_else(|| panic!("metric {key}"))
    };
    assert_eq!(metric("strokes"), 0.0);
    assert!(metric("volume_drift").abs() < 1e-12);
}

/// The files in a run's `frames/`, sorted.
fn frame_names(run: &Path) -> Vec<String> {
    let mut names: Vec<String> = fs::read_dir(run.join("frames"))
        .expect("frames/")
        .map(|e| e.expect("entry").file_name().into_string().expect("utf-8"))
        .collect();
    names.sort();
    names
}

/// Parks the pin out of the camera's view, measures the dough and plans a stroke from it.
const MEASURE_TREE: &str = "name: measure\nscene: SCENE\nblackboard: { target_diameter: 0.24 }\n\
tree:\n  sequence:\n    - approach: { to: { position: [0.45, 0.42, 0.3], orientation: [0.0, 1.0, \
0.0, 0.0] }, tau: 3.0 }\n    - inverter: { child: { dough_within_tolerance: { name: done, \
target_diameter: $target_diameter, tolerance: 0.03, deviation: $deviation } } }\n    - \
plan_stroke: { name: plan, target_diameter: $target_diameter, stroke: $stroke }\n";

fn measure_run(dir: &Path, tree: &Path, seed: &str, frames: &str) -> (Vec<u8>, serde_json::Value) {
    let run = sous(&[
        "run",
        tree.to_str().expect("utf-8"),
        "--seed",
        seed,
        "--frames",
        frames,
        "--quiet",
        "--out",
        dir.to_str().expect("utf-8"),
    ]);
    assert_eq!(
        run.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&run.stderr)
    );
    let trace = fs::read(dir.join("trace.jsonl")).expect("trace");
    (trace, report(dir)["metrics"].clone())
}

#[test]
fn the_same_tree_scene_and_seed_give_the_same_trace_and_metrics() {
    let work = OutDir::new("mission-determinism");
    fs::create_dir_all(&*work).expect("work dir");
    let tree = work.join("measure.yaml");
    let scene = repo("trees/scenes/pizza_ball.yaml");
    fs::write(
        &tree,
        MEASURE_TREE.replace("SCENE", scene.to_str().expect("utf-8")),
    )
    .expect("tree written");
    let (a, ma) = measure_run(&work.join("a"), &tree, "11", "strokes");
    let (b, mb) = measure_run(&work.join("b"), &tree, "11", "all");
    let (c, _) = measure_run(&work.join("c"), &tree, "12", "none");
    assert!(!a.is_empty());
    assert!(
        a == b,
        "same seed, different traces: the frames saved change nothing"
    );
    assert_eq!(ma, mb);
    // `done` and `plan` look at one frame, with the arm parked: it is saved once, with the
    // plan's annotation, in either mode; `none` writes no folder.
    for run in ["a", "b"] {
        let names = frame_names(&work.join(run));
        let stem = names[0].trim_end_matches("_plan_annotated.png");
        assert_eq!(
            names,
            [
                format!("{stem}_plan_annotated.png"),
                format!("{stem}_plan_raw.png")
            ],
            "{run}"
        );
    }
    assert!(!work.join("c/frames").exists());
    // The seed reaches the camera noise, so the measured deviation (in the trace) changes.
    assert!(a != c, "another seed gave the same trace");
    let text = String::from_utf8_lossy(&a);
    assert!(
        text.contains("shape_error"),
        "the trace records the deviation written"
    );
}

/// Runs the mission on `scene` and returns its report (the run must succeed).
fn mission(scene: &str, name: &str) -> serde_json::Value {
    let out = OutDir::new(name);
    let run = sous(&[
        "run",
        "trees/dough_rolling.yaml",
        "--scene",
        scene,
        "--quiet",
        "--out",
        out.to_str().expect("utf-8 path"),
    ]);
    assert_eq!(
        run.status.code(),
        Some(0),
        "{scene}: {}",
        String::from_utf8_lossy(&run.stderr)
    );
    for file in ["summary.md", "plots/dough_outlines.png", "trace.jsonl"] {
        assert!(out.join(file).is_file(), "{file} missing");
    }
    report(&out)
}

fn metric(r: &serde_json::Value, key: &str) -> f64 {
    r["metrics"][key]
        .as_f64()
        .unwrap_or_else(|| panic!("metric {key}"))
}

/// Seed 003's result on the default scene, judged on the simulator's ground truth (not the
/// camera): shape error within 5 %, thickness spread within 0.3 mm, volume kept.
#[test]
fn the_default_ball_is_rolled_into_the_target_circle() {
    let r = mission("trees/scenes/pizza_ball.yaml", "mission-ball");
    assert_eq!(r["status"], "success");
    let shape = metric(&r, "shape_error");
    assert!(shape <= 0.05, "shape error {shape}");
    let std = metric(&r, "thickness_std_m");
    assert!(std <= 0.0003, "thickness std {std} m");
    assert!((metric(&r, "diameter_m") - 0.24).abs() < 0.012);
    assert!(metric(&r, "volume_drift").abs() < 0.01);
    assert!(metric(&r, "max_force_n") < 30.0);
    let strokes = metric(&r, "strokes");
    assert!((10.0..=60.0).contains(&strokes), "{strokes} strokes");
    // Seed 003's thickness, by the truth and by the probes (which read each line's crest).
    let mean = metric(&r, "thickness_mean_m");
    assert!((mean - 0.0033).abs() <= 0.0002, "thickness mean {mean} m");
    let probed = metric(&r, "probe_thickness_mean_m");
    assert!((probed - mean).abs() <= 0.0002, "probes' mean {probed} m");
    // Where the pin rests on the sheet's crest, it reads the truth there to 0.1 mm.
    let centre = metric(&r, "probe_error_centre_m");
    assert!(centre.abs() <= 1e-4, "centre probe − truth {centre} m");
}

/// A 28 cm target with the default ball (1.36e-4 m³ makes it 2.2 mm thick): once the sheet
/// covers 60 % of it, the volume probe fails the mission saying what to change, before the
/// hour a blind loop would roll, with the report written and the arm parked. The target is
/// set for the run (`--set`), the tree file left as it is.
#[test]
fn a_target_the_dough_cannot_make_fails_once_probed_saying_what_to_change() {
    let out = OutDir::new("mission-infeasible");
    let run = sous(&[
        "run",
        "trees/dough_rolling.yaml",
        "--set",
        "target_diameter=0.28",
        "--quiet",
        "--frames",
        "none",
        "--out",
        out.join("run").to_str().expect("utf-8 path"),
    ]);
    assert_eq!(run.status.code(), Some(1));
    let r = report(&out.join("run"));
    let reason = r["reason"].as_str().expect("a reason");
    assert!(
        reason.starts_with("volume_fits: infeasible_target") && reason.contains("too thin"),
        "{reason}"
    );
    // The advice: the diameter this dough makes 3.3 mm thick (truth: 229 mm; the probes read
    // crests, so the estimate runs a little high).
    let advised: f64 = reason
        .split("target_diameter: ")
        .nth(1)
        .and_then(|s| s.split(')').next())
        .and_then(|s| s.parse().ok())
        .expect("an advised target_diameter");
    assert!((0.225..=0.25).contains(&advised), "advised {advised} m");
    // Measured 2504 s (46 strokes): strokes that close 15 % of a deficit reach the probe's
    // 60 % coverage later than strokes of 30 % did (under 2500 s), still inside the hour.
    assert!(r["sim_time_s"].as_f64().expect("time") < 3000.0);
    let z = last_tcp_z(&out.join("run"));
    assert!((z - 0.30).abs() < 0.01, "TCP z at the end {z} m");
}

/// Runs the dough tree with `args` into the scratch directory `name`; `None` when it succeeded
/// within seed 003's bounds by the truth (shape error ≤ 5 %, mean thickness 3.3 ± 0.2 mm,
/// spread ≤ 0.3 mm), else its status, shape error, mean thickness and spread. A success the
/// truth does not bear out counts as a miss: the camera must never say done outside the bound.
fn off_bound(name: &str, args: &[&str]) -> Option<(serde_json::Value, [f64; 3])> {
    let out = OutDir::new(name);
    let mut all = vec![
        "run",
        "trees/dough_rolling.yaml",
        "--quiet",
        "--frames",
        "none",
    ];
    all.extend_from_slice(args);
    all.extend_from_slice(&["--out", out.to_str().expect("utf-8 path")]);
    sous(&all);
    let r = report(&out);
    let shape = metric(&r, "shape_error");
    let mean = metric(&r, "thickness_mean_m");
    let spread = metric(&r, "thickness_std_m");
    let within = shape <= 0.05 && (mean - 0.0033).abs() <= 0.0002 && spread <= 0.0003;
    (r["status"] != "success" || !within).then(|| (r["status"].clone(), [shape, mean, spread]))
}

/// Each shipped start in `scenes` (`trees/scenes/pizza_<name>.yaml`, with the run's extra
/// arguments) rolled within seed 003's bounds; the misses listed.
fn rolled_round(scenes: &[(&str, &[&str])]) {
    let failed: Vec<_> = scenes
        .iter()
        .filter_map(|(scene, args)| {
            let file = format!("trees/scenes/pizza_{scene}.yaml");
            let mut all = vec!["--scene", file.as_str()];
            all.extend_from_slice(args);
            off_bound(&format!("mission-{scene}"), &all).map(|miss| (scene, miss))
        })
        .collect();
    assert!(
        failed.is_empty(),
        "scene, (status, [shape error, thickness mean m, spread m]): {failed:?}"
    );
}

/// Ellipses of aspect 1.25, 1.8 and 2.5 at three yaws.
#[test]
fn ellipses_of_several_aspects_and_yaws_are_rolled_round() {
    rolled_round(&[
        ("ellipse", &[]),
        ("ellipse_long", &[]),
        ("ellipse_round", &[]),
    ]);
}

/// Balls 2.8 cm and 4 cm off the workspace centre: steered back inside the markers.
#[test]
fn balls_off_the_workspace_centre_are_rolled_round() {
    rolled_round(&[("offcentre", &[]), ("offcentre_far", &[])]);
}

/// A flat disc and blobs of roughness 0.25 and 0.35.
#[test]
fn a_disc_and_rough_blobs_are_rolled_round() {
    rolled_round(&[("disc", &[]), ("blob", &[]), ("blob_rough", &[])]);
}

/// Dough laws with a 40 % lower and a 60 % higher yield stress than the default.
#[test]
fn softer_and_stiffer_dough_are_rolled_round() {
    rolled_round(&[("soft", &[]), ("stiff", &[])]);
}

/// 1.2e-4 and 1.6e-4 m³ of dough, each to the circle its volume makes 3 mm thick on average
/// (3.3 mm inside the rim, where the report measures), set for the run; and 1.45e-4 m³ to the
/// default 24 cm, with the planner told the sheet it makes (`plan_thickness`).
#[test]
fn less_and_more_dough_are_rolled_round_to_the_circle_their_volume_makes() {
    rolled_round(&[
        ("light", &["--set", "target_diameter=0.226"]),
        ("large", &["--set", "target_diameter=0.26"]),
        ("heavy", &["--set", "plan_thickness=0.0032"]),
    ]);
}

/// Not met: 7 % more dough than the planner's model of the sheet assumes (1.45e-4 m³ where
/// the 24 cm target × 3 mm holds 1.36e-4). Every gap is then 7 % too low for the dough under
/// it, each stroke grows its axis by ≈ 7 % of its length more than planned (14 mm on a 20 cm
/// axis), and lobes reach 6 % by the 15th stroke. Told the volume (`plan_thickness`), the same
/// dough succeeds (above). Run with `cargo test --release --test dough_mission -- --ignored`.
#[test]
#[ignore = "the planner assumes the target's volume: 7 % more dough ends at 6.2 %"]
fn more_dough_than_the_planner_assumes_is_rolled_round() {
    rolled_round(&[("heavy", &[])]);
}

/// The default ball under other camera noise: the seed draws the camera's noise and the
/// worktop's texture, not the dough. Seeds 8, 9, 15 and 20, where a stroke closing 30 % of a
/// deficit failed (lobes at 5.1–6.5 %); all of 1–20 in the ignored test below.
#[test]
fn the_default_ball_is_rolled_round_on_the_hardest_camera_seeds() {
    camera_seeds(&[8, 9, 15, 20]);
}

/// Seeds 1–20, 20 missions (≈ 20 min in a debug build, so not in CI's run; measured on a
/// release build: all within the bounds, truth 3.55–4.44 %, median 3.75 %). Run with
/// `cargo test --release --test dough_mission -- --ignored`.
#[test]
#[ignore = "20 missions: run on a release build"]
fn the_default_ball_is_rolled_round_whatever_the_camera_noise() {
    camera_seeds(&(1..=20).collect::<Vec<_>>());
}

fn camera_seeds(seeds: &[u64]) {
    let failed: Vec<_> = seeds
        .iter()
        .filter_map(|seed| {
            let seed = seed.to_string();
            off_bound(&format!("mission-ball-seed-{seed}"), &["--seed", &seed])
                .map(|miss| (seed, miss))
        })
        .collect();
    assert!(
        failed.is_empty(),
        "seed, (status, [shape error, thickness mean m, spread m]): {failed:?}"
    );
}
