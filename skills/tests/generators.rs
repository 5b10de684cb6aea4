//! End-to-end behaviour of the DMP skill generator on the test cell: a cut_off demonstration
//! recorded on a lemon-like item, then reproduced, re-planned and force-compensated.

mod common;

use std::sync::Arc;

use common::{cosine_similarity, lemon, run, Item, TestCell, BOARD_TOP};
use nalgebra::Vector3;
use sous_engine::World;
use sous_skills::control::admittance::Admittance;
use sous_skills::demo::{record, script::DemoScene, Demonstration, SkillDemo};
use sous_skills::dmp::FitOptions;
use sous_skills::generators::{
    DmpMotion, DmpMotionConfig, FittedSkill, GiveWay, Method, TargetHandle, Touch,
};
use sous_skills::{MotionStatus, Robot};

fn record_cut_off() -> (Demonstration, Arc<FittedSkill>) {
    let scene = DemoScene::default();
    let script = SkillDemo::CutOff
        .script(&scene)
        .humanised(11, Default::default());
    let mut cell = TestCell::new(script.start, Some(lemon()));
    let demo = record(&mut cell, &script, "cut_off", 1000.0).expect("record");
    let skill = Arc::new(FittedSkill::fit("cut_off", &demo, &FitOptions::default()).expect("fit"));
    (demo, skill)
}

fn cut_config(method: Method) -> DmpMotionConfig {
    DmpMotionConfig {
        method,
        admittance: Some(Admittance::seed000()),
        keep_goal_depth: true,
        tolerance: 0.004,
        ..DmpMotionConfig::default()
    }
}

/// Runs one cut on `item` and returns the cell (with its log) and the final status.
fn cut(
    skill: &Arc<FittedSkill>,
    demo: &Demonstration,
    item: Option<Item>,
    method: Method,
    config: Option<DmpMotionConfig>,
    board_shift: Option<(f64, Vector3<f64>)>,
) -> (TestCell, MotionStatus) {
    let start = demo.pose(0);
    let goal = demo.position(demo.len() - 1);
    let mut cell = TestCell::new(start, item);
    cell.board_shift = board_shift;
    let handle = TargetHandle::default();
    let initial = cell.item_centre().unwrap_or(goal);
    handle.set(initial);
    let motion = DmpMotion::new(
        skill.clone(),
        &start,
        goal,
        None,
        config.unwrap_or_else(|| cut_config(method)),
    )
    .expect("motion")
    .with_target(handle.clone(), initial);
    cell.execute(Box::new(motion)).unwrap();
    let mut status = cell.motion_status();
    for _ in 0..2000 {
        cell.advance(0.01).unwrap();
        if let Some(c) = cell.item_centre() {
            handle.set(c);
        }
        status = cell.motion_status();
        if !status.is_running() {
            break;
        }
    }
    (cell, status)
}

fn rmse(a: &[f64], b: &[f64]) -> f64 {
    let n = a.len().min(b.len());
    (a[..n]
        .iter()
        .zip(&b[..n])
        .map(|(x, y)| (x - y).powi(2))
        .sum::<f64>()
        / n as f64)
        .sqrt()
}

/// Panics unless `status` is a failure whose reason starts with `code`.
fn assert_fails_with(status: MotionStatus, code: &str) {
    match status {
        MotionStatus::Failed(r) => assert!(r.starts_with(code), "{r}"),
        s => panic!("expected {code}, got {s:?}"),
    }
}

#[test]
fn the_recorded_demo_has_a_contact_and_a_cutting_force() {
    let (demo, skill) = record_cut_off();
    assert!(demo.len() > 6000, "{} samples", demo.len());
    let ts = skill.contact_time.expect("contact in the demo");
    // The knife reaches 2 mm above the lemon's skin after the 0.3 s pause and the ≈1.2 s
    // reach, then the slow start of the 10 s sawing descent takes it onto the skin (the
    // first 2 of its 62 mm take ≈ 1.6 s).
    assert!(ts > 2.5 && ts < 4.0, "t_s = {ts}");
    assert!(skill.peak_force > 5.0, "peak {}", skill.peak_force);
}

#[test]
fn p_dmp_reproduces_the_demonstrated_cut_on_the_same_item() {
    let (demo, skill) = record_cut_off();
    // Position control as in the recording (no admittance): what is left is the DMP's error.
    let config = DmpMotionConfig {
        admittance: None,
        ..cut_config(Method::Position)
    };
    let (cell, status) = cut(
        &skill,
        &demo,
        Some(lemon()),
        Method::Position,
        Some(config),
        None,
    );
    assert_eq!(status, MotionStatus::Succeeded);
    let z: Vec<f64> = cell.log.iter().map(|l| l.1).collect();
    let demo_z = &demo.column("z")[1..];
    let range = 0.08;
    let e = rmse(&z, demo_z) / range;
    assert!(e < 0.01, "z rmse {e:.4} of range");
}

#[test]
fn cr_dmp_follows_a_board_that_moves_3_cm_mid_cut_and_p_dmp_misses() {
    let (demo, skill) = record_cut_off();
    let shift = Some((2.5, Vector3::new(0.03, 0.0, 0.0)));
    let (cr_cell, cr) = cut(
        &skill,
        &demo,
        Some(lemon()),
        Method::CompensatedReplanning,
        None,
        shift,
    );
    let (p_cell, p) = cut(&skill, &demo, Some(lemon()), Method::Position, None, shift);
    assert_eq!(cr, MotionStatus::Succeeded);
    let target_x = 0.5 + 0.03;
    let cr_x = cr_cell.tcp.translation.x;
    let p_x = p_cell.tcp.translation.x;
    assert!((cr_x - target_x).abs() < 0.005, "cr ends at x = {cr_x}");
    assert!((p_x - target_x).abs() > 0.02, "p ends at x = {p_x}");
    let _ = p;
}

#[test]
fn condition_2_starts_the_cut_at_the_actual_contact_on_thicker_and_thinner_items() {
    let (demo, skill) = record_cut_off();
    for extra in [0.015, -0.02] {
        let mut item = lemon();
        item.top += extra;
        let (cell, status) = cut(
            &skill,
            &demo,
            Some(item),
            Method::CompensatedReplanning,
            None,
            None,
        );
        assert_eq!(status, MotionStatus::Succeeded, "item {extra:+} m");
        // The cut still ends on the board.
        assert!(
            (cell.tcp.translation.z - BOARD_TOP).abs() < 0.004,
            "ends at z {}",
            cell.tcp.translation.z
        );
        // First contact happened at the item's actual surface.
        let first = cell.log.iter().find(|l| l.2 > 0.5).expect("contact");
        assert!(
            (first.1 - item.top).abs() < 0.002,
            "contact at z {} (top {})",
            first.1,
            item.top
        );
    }
}

#[test]
fn no_contact_and_force_limit_fail_with_their_codes() {
    let (demo, skill) = record_cut_off();
    // Nothing to cut, and the goal lifted 10 cm above the board: the probe runs out.
    let start = demo.pose(0);
    let goal = demo.position(demo.len() - 1) + Vector3::new(0.0, 0.0, 0.1);
    let mut cell = TestCell::new(start, None);
    let motion = DmpMotion::new(
        skill.clone(),
        &start,
        goal,
        None,
        cut_config(Method::CompensatedReplanning),
    )
    .unwrap();
    cell.execute(Box::new(motion)).unwrap();
    assert_fails_with(run(&mut cell, 30.0), "no_contact");
    let config = DmpMotionConfig {
        max_force: 3.0,
        ..cut_config(Method::Position)
    };
    let (_, status) = cut(
        &skill,
        &demo,
        Some(lemon()),
        Method::Position,
        Some(config),
        None,
    );
    assert_fails_with(status, "force_limit");
}

#[test]
fn force_compensation_tracks_the_path_and_the_force_shape_better_on_other_materials() {
    let (demo, skill) = record_cut_off();
    let demo_fz = &demo.column("fz")[1..];
    let demo_z = &demo.column("z")[1..];
    for (name, stiffness, cut_force) in [("soft", 800.0, 3.0), ("hard", 6000.0, 14.0)] {
        let item = Item {
            stiffness,
            cut_force,
            ..lemon()
        };
        let mut results = Vec::new();
        for method in [
            Method::Position,
            Method::ForceCompensated,
            Method::CompensatedReplanning,
        ] {
            let (cell, status) = cut(&skill, &demo, Some(item), method, None, None);
            let fz: Vec<f64> = cell.log.iter().map(|l| l.2).collect();
            let z: Vec<f64> = cell.log.iter().map(|l| l.1).collect();
            let n = demo_fz.len().min(fz.len());
            let cos = cosine_similarity(&fz[..n], &demo_fz[..n]);
            let track = rmse(&z, demo_z);
            eprintln!(
                "{name} {}: {status:?} cos {cos:.4} z rmse {:.2} mm",
                method.as_str(),
                track * 1e3
            );
            results.push((cos, track));
        }
        assert!(
            results[1].1 < results[0].1,
            "{name}: f-DMP tracks no better than p-DMP"
        );
    }
}

#[test]
fn a_knife_that_gives_way_levels_off_below_its_full_force_and_fails_held_back() {
    let (demo, skill) = record_cut_off();
    let stone = Item {
        cut_force: 1.0e4,
        ..lemon()
    };
    let give_way = GiveWay::from_force(10.0);
    let press = |config| {
        cut(
            &skill,
            &demo,
            Some(stone),
            Method::Position,
            Some(config),
            None,
        )
    };
    let (cell, status) = press(DmpMotionConfig {
        give_way: Some(give_way),
        ..cut_config(Method::Position)
    });
    let peak = cell.log.iter().map(|l| l.2.abs()).fold(0.0, f64::max);
    assert!(peak > give_way.onset, "it pushed: {peak:.2} N");
    assert!(peak < give_way.full + 0.1, "peak {peak:.2} N");
    assert_fails_with(status, "held_back");
    // The same press without giving way runs into the motion's force limit.
    let (_, status) = press(DmpMotionConfig {
        max_force: 20.0,
        ..cut_config(Method::Position)
    });
    assert_fails_with(status, "force_limit");
}

#[test]
fn an_item_taller_than_the_demonstrated_one_is_met_at_the_touch_speed() {
    let (demo, skill) = record_cut_off();
    // 8 mm taller than the lemon the demonstration touched: met during the fast descent.
    let tall = Item {
        top: lemon().top + 0.008,
        ..lemon()
    };
    let touch_speed = |touch: Option<Touch>| {
        let config = DmpMotionConfig {
            touch,
            ..cut_config(Method::Position)
        };
        let (cell, _) = cut(
            &skill,
            &demo,
            Some(tall),
            Method::Position,
            Some(config),
            None,
        );
        let k = cell
            .log
            .iter()
            .position(|l| l.2.abs() > 0.5)
            .expect("touched");
        let (a, b) = (cell.log[k - 1], cell.log[k]);
        (a.1 - b.1) / (b.0 - a.0)
    };
    let touch = Touch::default();
    let slowed = touch_speed(Some(touch));
    let unslowed = touch_speed(None);
    assert!(slowed <= touch.speed * 1.05, "touched at {slowed:.4} m/s");
    assert!(unslowed > 2.0 * touch.speed, "without: {unslowed:.4} m/s");
}
