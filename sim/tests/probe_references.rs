//! The shipped reference presses (`trees/materials/probe_reference.yaml`) are what
//! `sous materials calibrate` measures today, for every catalogue food: a change to the food
//! or arm models that moves a press is caught here instead of quietly misnaming materials in
//! the slicing mission (the table once lacked the squash and had carrot's hardness 4× low).

use std::path::Path;

use sous_sim::calibrate::{reference_press, Press};
use sous_sim::food::catalogue::CATALOGUE;
use sous_sim::Scene;
use sous_skills::probe_reference::{ProbeReferences, SHIPPED};

/// The file keeps five significant digits.
const PRINTED: f64 = 1e-4;

#[test]
fn the_shipped_references_are_what_the_arm_measures_today() {
    let refs = ProbeReferences::from_yaml(SHIPPED, "probe_reference.yaml").expect("table");
    let press = Press::default();
    assert_eq!(
        (refs.depth, refs.speed, refs.threshold),
        (press.depth, press.speed, press.threshold),
        "the table is pressed otherwise than `sous materials calibrate` presses by default"
    );
    let scene_file = Path::new(env!("CARGO_MANIFEST_DIR")).join("../trees/scenes/arm_knife.yaml");
    let scene = Scene::load(&scene_file).expect("knife scene");
    let foods: Vec<&str> = CATALOGUE.iter().map(|e| e.material.name).collect();
    // Two workers: every press is its own cell, and CI has two cores.
    let (first, second) = foods.split_at(foods.len() / 2);
    let measure = |part: &[&str]| {
        part.iter()
            .map(|f| {
                (
                    f.to_string(),
                    reference_press(scene.clone(), f, None, press),
                )
            })
            .collect::<Vec<_>>()
    };
    let measured = std::thread::scope(|s| {
        let a = s.spawn(|| measure(first));
        let mut all = measure(second);
        all.extend(a.join().expect("worker"));
        all
    });
    let mut stale = Vec::new();
    for (food, m) in measured {
        let m = m.unwrap_or_else(|e| panic!("{food}: {e}"));
        let Some(shipped) = refs.materials.iter().find(|r| r.material == food) else {
            stale.push(format!("{food}: no row"));
            continue;
        };
        let off = |a: f64, b: f64| (a / b - 1.0).abs() > PRINTED;
        if off(m.stiffness_per_m, shipped.stiffness_per_m)
            || off(m.hardness_per_m, shipped.hardness_per_m)
            || m.reference_hardness_w
                .zip(shipped.reference_hardness_w)
                .is_none_or(|(a, b)| off(a, b))
            || m.width.zip(shipped.width).is_none_or(|(a, b)| off(a, b))
            || m.section != shipped.section
        {
            stale.push(format!(
                "{food}: measured {:.4e} N/m², {:.4e} N/m; shipped {:.4e}, {:.4e}",
                m.stiffness_per_m,
                m.hardness_per_m,
                shipped.stiffness_per_m,
                shipped.hardness_per_m
            ));
        }
    }
    assert!(
        stale.is_empty(),
        "re-measure with `sous materials calibrate -o trees/materials/probe_reference.yaml`:\n  {}",
        stale.join("\n  ")
    );
}
