//! Reference presses for `probe_material`'s classifier, measured on the simulated arm: the
//! knife above one catalogue item, down at the probe's speed until contact, pressed on by the
//! probe's depth, as the mission's press does; stiffness and hardness per metre of edge in
//! contact, with the width and section of the item pressed. A user re-measures the table the
//! same way for their own knife and foods.

use nalgebra::{Isometry3, Translation3};
use sous_skills::demo::script::DemoScript;
use sous_skills::demo::ScriptedMotion;
use sous_skills::generators::{GuardedMove, GuardedMoveConfig, ProbeReading};
use sous_skills::probe_reference::{ProbeReference, Section};
use sous_skills::{Gains, MotionStatus, Robot};

use crate::demo::{BoardCell, DEMO_ITEM_ON_BOARD};
use crate::food::{FoodShape, SizeOverride};
use crate::Scene;

/// The press, as `probe_material` makes it; the default is the slicing mission's (0.8 mm, the
/// depth at which the press stays elastic on every catalogue food, at 5 mm/s).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Press {
    /// Indentation after contact, m.
    pub depth: f64,
    /// m/s.
    pub speed: f64,
    /// Contact threshold, N (`probe_material`'s default).
    pub threshold: f64,
}

impl Default for Press {
    fn default() -> Self {
        Press {
            depth: 0.0008,
            speed: 0.005,
            threshold: 0.5,
        }
    }
}

/// Height above the item's top the press starts from, m (the mission's probe starts 6 cm
/// above its point, but only the last millimetres before contact matter).
const START_CLEARANCE: f64 = 0.02;

/// Presses the knife of `scene` (which must have a board) into a catalogue `food` laid across
/// the blade, of the catalogue's size or `size`, and returns its reference reading. Simulates
/// about 10 s.
pub fn reference_press(
    scene: Scene,
    food: &str,
    size: Option<SizeOverride>,
    press: Press,
) -> Result<ProbeReference, String> {
    let mut scene = scene;
    scene.disturbances.clear();
    let BoardCell {
        mut cell,
        board,
        item_height,
        ..
    } = BoardCell::sized(scene, food, DEMO_ITEM_ON_BOARD, size)?;
    let (item_pose, (width, section)) = {
        let b = cell
            .contact_model(board)
            .ok_or("the board model is missing")?;
        let item = b.items().first().ok_or("the board holds no item")?;
        let (width, section) = match item.shape {
            FoodShape::Box { size } => (size[1], Section::Flat),
            FoodShape::Cylinder { radius, .. } => (2.0 * radius, Section::Round),
            FoodShape::Ellipsoid { semi_axes } => (2.0 * semi_axes[1], Section::Round),
        };
        (b.item_pose(0).ok_or("no item pose")?, (width, section))
    };
    let start = cell.state().tcp;
    let above = Isometry3::from_parts(
        Translation3::from(
            item_pose.translation.vector
                + nalgebra::Vector3::new(0.0, 0.0, item_height + START_CLEARANCE),
        ),
        start.rotation,
    );
    let to_start = DemoScript::move_to(start, &above, 3.0, Gains::default());
    cell.execute(Box::new(ScriptedMotion::new(to_start, "to_start")))
        .map_err(|e| e.to_string())?;
    run_out(&mut cell, 10.0)?;
    let reading = ProbeReading::default();
    let config = GuardedMoveConfig {
        speed: press.speed,
        threshold: press.threshold,
        max_distance: 0.2,
        indentation: press.depth,
        ..GuardedMoveConfig::default()
    };
    let probe = GuardedMove::new(cell.state().tcp, config, reading.clone(), "probe_material");
    cell.execute(Box::new(probe)).map_err(|e| e.to_string())?;
    run_out(&mut cell, 60.0)?;
    let r = reading.get();
    match (r.stiffness, r.hardness) {
        (Some(k), Some(w)) if k > 0.0 && w > 0.0 => Ok(ProbeReference {
            material: food.to_string(),
            stiffness_per_m: k / width,
            hardness_per_m: w / width,
            reference_hardness_w: crate::food::catalogue::lookup(food)
                .map(|e| e.material.hardness_w()),
            width: Some(width),
            section: Some(section),
            // The camera's part: the sim knows no vision (`sous materials calibrate` adds it).
            colour: None,
        }),
        _ => Err(format!("{food}: the press read no indentation ({r:?})")),
    }
}

/// Steps the cell until the motion ends (at most `seconds`); an error unless it succeeded.
fn run_out(cell: &mut crate::Cell, seconds: f64) -> Result<(), String> {
    let steps = (seconds / crate::CONTROL_DT) as usize;
    for _ in 0..steps {
        if !cell.motion_status().is_running() {
            break;
        }
        cell.step();
    }
    match cell.motion_status() {
        MotionStatus::Succeeded => Ok(()),
        other => Err(format!("the motion ended {other:?}")),
    }
}
