//! The perception pipeline against the camera renderer's ground truth: marker corners, board
//! pose, dough area, diameter and axis extents, and the refusals (covered marker, tool over
//! the dough, no dough), on clean and noisy frames.

use std::f64::consts::{FRAC_PI_2, PI};

use nalgebra::{UnitQuaternion, Vector3};
use opencv::core::Mat;
use opencv::prelude::*;
use sous_perception::pose::{pose_difference, to_pose};
use sous_perception::{VisionError, VisionPipeline, WorkspaceLayout, MEASURING_AXES};
use sous_sim::camera::{
    BoardAppearance, CameraModel, CameraRenderer, ItemFootprint, Outline, SensorEffects,
    TableScene, ThicknessMap, ToolFootprint,
};

fn noisy() -> SensorEffects {
    SensorEffects {
        noise_sigma: 3.0,
        blur_sigma: 0.7,
        exposure: 0.95,
    }
}

fn renderer(layout: &WorkspaceLayout) -> CameraRenderer {
    CameraRenderer::new(CameraModel::above_workspace(layout)).unwrap()
}

/// A board to the right of the workspace, slightly turned, its marker in view.
fn board(layout: &WorkspaceLayout) -> BoardAppearance {
    BoardAppearance::new(layout, [0.78, 0.0], FRAC_PI_2 + 0.05)
}

fn round() -> ThicknessMap {
    ThicknessMap::star([0.49, 0.01], 0.012, |_| 0.1)
}

fn elliptical() -> ThicknessMap {
    ThicknessMap::ellipse([0.51, -0.01], 0.12, 0.08, 0.4, 0.010)
}

fn irregular() -> ThicknessMap {
    ThicknessMap::star([0.50, 0.005], 0.015, |t| {
        0.1 * (1.0 + 0.10 * (3.0 * t).sin() + 0.06 * (5.0 * t + 1.0).cos())
    })
}

fn dough_scene(dough: ThicknessMap, effects: SensorEffects, seed: u64) -> TableScene {
    let layout = WorkspaceLayout::default();
    TableScene::new(layout)
        .with_dough(dough)
        .with_board(board(&layout))
        .with_effects(effects)
        .with_seed(seed)
}

fn render(scene: &TableScene, frame: u64) -> Mat {
    renderer(&scene.layout).render(scene, frame).unwrap()
}

#[test]
fn marker_corners_land_within_half_a_pixel_of_their_projection() {
    for (effects, seed) in [(SensorEffects::default(), 1), (noisy(), 2)] {
        let scene = dough_scene(round(), effects, seed);
        let r = renderer(&scene.layout);
        let image = r.render(&scene, 0).unwrap();
        let found = VisionPipeline::new().unwrap().detect(&image).unwrap();
        let mut placements = scene.workspace_markers().to_vec();
        placements.push(scene.board.unwrap().marker(scene.layout.table_z));
        let mut worst: f64 = 0.0;
        for p in &placements {
            let m = found
                .iter()
                .find(|m| m.id == p.id)
                .unwrap_or_else(|| panic!("marker {} not found ({effects:?})", p.id));
            for (c, w) in m.corners.iter().zip(p.corners()) {
                let truth = r.model.project(w).unwrap();
                worst = worst.max(((c[0] - truth[0]).powi(2) + (c[1] - truth[1]).powi(2)).sqrt());
            }
        }
        assert_eq!(found.len(), 5, "no spurious markers");
        eprintln!("corners: worst {worst:.3} px ({effects:?})");
        assert!(
            worst < 0.5,
            "worst corner error {worst:.3} px with {effects:?}"
        );
    }
}

#[test]
fn board_pose_is_within_2_mm_and_1_degree_with_and_without_noise() {
    for (effects, seed) in [(SensorEffects::default(), 3), (noisy(), 4), (noisy(), 5)] {
        let scene = dough_scene(round(), effects, seed);
        let r = renderer(&scene.layout);
        let image = r.render(&scene, 0).unwrap();
        let pipeline = VisionPipeline::new().unwrap();
        let markers = pipeline.detect(&image).unwrap();
        let b = scene.board.unwrap();
        let truth_marker = b.marker(scene.layout.table_z);
        let q = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), b.yaw);
        let truth = sous_engine::Pose {
            position: truth_marker.centre,
            orientation: [q.w, q.i, q.j, q.k],
        };
        // The free 4-point pose and the pose read as lying level.
        for level in [false, true] {
            let pose = pipeline
                .marker_pose(
                    &markers,
                    b.marker_id,
                    None,
                    level,
                    &scene.layout,
                    &r.model.intrinsics,
                )
                .unwrap();
            let (d, angle) = pose_difference(&to_pose(&pose), &truth);
            eprintln!(
                "board (level {level}): {:.2} mm, {:.3}° ({effects:?})",
                d * 1e3,
                angle.to_degrees()
            );
            assert!(
                d < 0.002 && angle < 1f64.to_radians(),
                "board pose (level {level}) off by {:.2} mm and {:.2}° with {effects:?}",
                d * 1e3,
                angle.to_degrees()
            );
        }
    }
}

/// A marker the board or the knife partly covers still decodes, with the corners on that side
/// found a pixel or two off. A workspace marker like that is left out of the camera; a board
/// marker read as level is refused as partly hidden, so the tree looks again.
#[test]
fn a_partly_hidden_marker_is_left_out_or_refused() {
    let scene = dough_scene(round(), noisy(), 4);
    let r = renderer(&scene.layout);
    let image = r.render(&scene, 0).unwrap();
    let pipeline = VisionPipeline::new().unwrap();
    let markers = pipeline.detect(&image).unwrap();
    let b = scene.board.unwrap();
    let truth = b.marker(scene.layout.table_z).centre;
    let k = r.model.intrinsics;
    let read = |markers: &[sous_perception::DetectedMarker], level: bool| {
        pipeline.marker_pose(markers, b.marker_id, None, level, &scene.layout, &k)
    };
    let shifted = |id: i32, px: f64| {
        let mut m = markers.clone();
        let hidden = m.iter_mut().find(|m| m.id == id).expect("marker seen");
        // Its far side found `px` further out along the marker's top edge.
        let [a, b] = [hidden.corners[0], hidden.corners[1]];
        let n = ((b[0] - a[0]).powi(2) + (b[1] - a[1]).powi(2)).sqrt();
        for c in [1, 2] {
            hidden.corners[c][0] += px * (b[0] - a[0]) / n;
            hidden.corners[c][1] += px * (b[1] - a[1]) / n;
        }
        m
    };
    // Workspace marker 3 with one side 2.5 px out (measured on the slicing cell).
    let covered = shifted(scene.layout.marker_ids[3], 2.5);
    for level in [false, true] {
        let p = read(&covered, level).unwrap().translation.vector;
        let d = (p - Vector3::from(truth)).norm();
        assert!(
            d < 0.002,
            "level {level}: board marker {:.2} mm off",
            d * 1e3
        );
    }
    // The board marker with one side 1.5 px out: ~4 % of its side.
    match read(&shifted(b.marker_id, 1.5), true) {
        Err(VisionError::MarkersNotFound(m)) => assert!(m.contains("partly hidden"), "{m}"),
        other => panic!("a partly hidden board marker was read: {other:?}"),
    }
}

#[test]
fn dough_area_diameter_and_extents_match_the_rendered_dough() {
    let pipeline = VisionPipeline::new().unwrap();
    for (name, dough) in [
        ("round", round()),
        ("elliptical", elliptical()),
        ("irregular", irregular()),
    ] {
        let truth = dough.footprint(8);
        let true_d = 2.0 * (truth.area / PI).sqrt();
        for (effects, seed) in [(SensorEffects::default(), 10), (noisy(), 11)] {
            let scene = dough_scene(dough.clone(), effects, seed);
            let obs = pipeline
                .measure(&render(&scene, 0), &scene.layout)
                .unwrap_or_else(|e| panic!("{name}: {e}"));
            let m = &obs.measurement;
            let area_err = (m.area - truth.area).abs() / truth.area;
            assert!(
                area_err < 0.02,
                "{name}: area off by {:.2} %",
                area_err * 100.0
            );
            let d_err = (m.equivalent_diameter - true_d).abs();
            assert!(
                d_err < 0.001,
                "{name}: diameter off by {:.2} mm",
                d_err * 1e3
            );
            let c_err = ((m.centroid[0] - truth.centroid[0]).powi(2)
                + (m.centroid[1] - truth.centroid[1]).powi(2))
            .sqrt();
            assert!(
                c_err < 0.001,
                "{name}: centroid off by {:.2} mm",
                c_err * 1e3
            );
            assert_eq!(m.axes.len(), MEASURING_AXES);
            let mut worst_extent: f64 = 0.0;
            for axis in &m.axes {
                let plus = dough.reach(truth.centroid, axis.angle);
                let minus = dough.reach(truth.centroid, axis.angle + PI);
                let e_err = (axis.extent() - (plus + minus)).abs();
                worst_extent = worst_extent.max(e_err);
                assert!(
                    e_err < 0.0015,
                    "{name}: extent at {:.0}° off by {:.2} mm ({effects:?})",
                    axis.angle.to_degrees(),
                    e_err * 1e3
                );
            }
            eprintln!(
                "{name}: area {:.2} %, diameter {:.2} mm, centroid {:.2} mm, extents ≤ {:.2} mm (noise {})",
                area_err * 100.0,
                d_err * 1e3,
                c_err * 1e3,
                worst_extent * 1e3,
                effects.noise_sigma
            );
        }
    }
}

#[test]
fn a_covered_marker_or_a_tool_over_the_dough_is_refused_never_measured() {
    let pipeline = VisionPipeline::new().unwrap();
    let layout = WorkspaceLayout::default();
    let near_right = layout.markers()[2];
    let tomato = ItemFootprint {
        centre: [near_right.centre[0] + 0.01, near_right.centre[1]],
        yaw: 0.0,
        size: [0.07, 0.065],
        top: 0.06,
        outline: Outline::Ellipse,
        colour: [40, 50, 200],
    };
    let cases = [
        (
            "covered marker",
            dough_scene(round(), noisy(), 20).with_item(tomato),
            "occluded",
        ),
        (
            "pin over the dough",
            dough_scene(round(), noisy(), 21)
                .with_tool(ToolFootprint::rolling_pin([0.49, 0.03, 0.012], 0.3)),
            "occluded",
        ),
        (
            "pin touching the edge",
            dough_scene(round(), noisy(), 22)
                .with_tool(ToolFootprint::rolling_pin([0.49, 0.125, 0.0], 0.0)),
            "occluded",
        ),
        (
            "no dough",
            TableScene::new(layout)
                .with_board(board(&layout))
                .with_effects(noisy()),
            "no_dough",
        ),
    ];
    for (name, scene, code) in cases {
        match pipeline.measure(&render(&scene, 0), &scene.layout) {
            Err(e) => assert_eq!(e.code(), code, "{name}: {e}"),
            Ok(obs) => panic!("{name}: measured {:?}", obs.measurement.equivalent_diameter),
        }
    }
    // A camera that sees none of the markers.
    let scene = dough_scene(round(), noisy(), 23);
    let away = CameraModel::look_at(
        sous_sim::camera::default_intrinsics(),
        [1.0, -0.4, 0.8],
        [1.05, -0.45, 0.0],
    )
    .unwrap();
    let image = CameraRenderer::new(away)
        .unwrap()
        .render(&scene, 0)
        .unwrap();
    assert!(matches!(
        pipeline.measure(&image, &scene.layout),
        Err(VisionError::MarkersNotFound(_))
    ));
}

#[test]
fn frames_are_deterministic_per_seed_and_frame() {
    let scene = dough_scene(irregular(), noisy(), 30);
    let a = render(&scene, 0);
    let b = render(&scene, 0);
    let c = render(&scene, 1);
    let bytes = |m: &Mat| m.data_bytes().unwrap().to_vec();
    assert_eq!(bytes(&a), bytes(&b));
    assert_ne!(bytes(&a), bytes(&c), "each frame has fresh noise");
}

/// The renderer keeps the last worktop it drew: a renderer reused across scenes with another
/// texture seed, table colour or marker layout draws each exactly as a fresh one does.
#[test]
fn a_reused_renderer_draws_every_scene_as_a_fresh_one_does() {
    let a = dough_scene(round(), noisy(), 30);
    let mut b = dough_scene(elliptical(), noisy(), 31);
    b.table.colour = [90, 60, 40];
    let mut c = a.clone();
    c.layout.marker_side *= 1.2;
    let reused = renderer(&a.layout);
    let bytes = |m: &Mat| m.data_bytes().unwrap().to_vec();
    for (scene, frame) in [(&a, 0), (&b, 0), (&a, 1), (&c, 0), (&a, 2)] {
        let fresh = renderer(&scene.layout).render(scene, frame).unwrap();
        assert_eq!(
            bytes(&reused.render(scene, frame).unwrap()),
            bytes(&fresh),
            "seed {} frame {frame}",
            scene.seed
        );
    }
}
