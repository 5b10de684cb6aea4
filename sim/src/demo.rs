//! Demonstrations recorded on the simulated arm: a skill's scripted operator motion played in
//! a knife scene with one catalogue item on its board (seed 000 demonstrated on lemons).

use nalgebra::{Isometry3, Vector3};
use sous_skills::demo::script::{DemoScene, DemoScript, Variability};
use sous_skills::demo::{record, Demonstration, SkillDemo};

use crate::food::{CuttingBoard, ItemConfig, SizeOverride};
use crate::{Cell, ModelHandle, Scene};

/// Where a demonstration's item lies on the board (board frame, m).
pub const DEMO_ITEM_ON_BOARD: [f64; 2] = [0.05, 0.0];

/// The food `sous dmp record` demonstrates the knife skills on (seed 000 used lemons).
pub const DEMO_FOOD: &str = "lemon";

/// The item a demonstration was recorded on, as [`record_on_board`] laid it (world frame, m):
/// what a replay elsewhere measures its start, goal and contact against.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DemoItem {
    /// The item frame: origin on the board surface under the item's centre, z the board
    /// normal, x the item's long axis.
    pub pose: Isometry3<f64>,
    /// Height of the item above the board, m.
    pub height: f64,
}

impl DemoItem {
    /// The item a demonstration of `food` at `position` on the board of `scene` lay on.
    pub fn in_scene(scene: Scene, food: &str, position: [f64; 2]) -> Result<DemoItem, String> {
        let mut scene = scene;
        scene.disturbances.clear();
        let cell = BoardCell::new(scene, food, position)?;
        cell.item()
    }
}

/// A knife-scene cell with one item on its board, ready to record or replay a knife skill.
pub struct BoardCell {
    /// The cell of the knife scene.
    pub cell: Cell,
    /// The cutting board with the item, registered in `cell`.
    pub board: ModelHandle<CuttingBoard>,
    /// The board's top-face pose at the start (world frame).
    pub board_pose: Isometry3<f64>,
    /// The item's height (m).
    pub item_height: f64,
}

impl BoardCell {
    /// The first item on the board now.
    pub fn item(&self) -> Result<DemoItem, String> {
        let board = self
            .cell
            .contact_model(self.board)
            .ok_or("the board model is gone")?;
        let pose = board.item_pose(0).ok_or("the board holds no item")?;
        Ok(DemoItem {
            pose,
            height: self.item_height,
        })
    }

    /// Builds the cell of `scene` (which must have a board) with a catalogue `food` at
    /// `position` (board frame, m), its long axis across the blade of the knife as the arm
    /// holds it at the start: the food model tells cuts apart by where they lie along that
    /// axis, so a blade sawing along its edge stays in one kerf. The scene's disturbances
    /// stay as they are; callers that move the board themselves clear them.
    pub fn new(scene: Scene, food: &str, position: [f64; 2]) -> Result<BoardCell, String> {
        BoardCell::sized(scene, food, position, None)
    }

    /// [`BoardCell::new`] with the catalogue's size overridden by `size` (checked as a scene's
    /// `items:` entry is).
    pub fn sized(
        scene: Scene,
        food: &str,
        position: [f64; 2],
        item_size: Option<SizeOverride>,
    ) -> Result<BoardCell, String> {
        let mut cell = Cell::builder(scene).build().map_err(|e| e.to_string())?;
        let furniture = cell.board().ok_or("the scene has no board")?;
        let board_pose = furniture.pose;
        let size = [furniture.size.x, furniture.size.y];
        let edge = board_pose.rotation.inverse() * (cell.state().tcp.rotation * Vector3::x());
        let item = ItemConfig {
            food: food.into(),
            position,
            yaw: edge.y.atan2(edge.x) + std::f64::consts::FRAC_PI_2,
            size: item_size,
            material: None,
        };
        let board =
            CuttingBoard::from_config(board_pose, size, &[item]).map_err(|e| e.to_string())?;
        let item_height = board.items().first().map_or(0.0, |i| i.shape.height());
        let board = cell.add_contact_model(board);
        Ok(BoardCell {
            cell,
            board,
            board_pose,
            item_height,
        })
    }
}

/// Plays `skill`'s script, humanised with `seed`, in `scene` with a catalogue `food` at
/// `position` on the board (as [`BoardCell::new`] lays it), and returns what the arm measured
/// at 1 kHz. The move to the script's start is not recorded.
pub fn record_on_board(
    skill: SkillDemo,
    mut scene: Scene,
    food: &str,
    position: [f64; 2],
    seed: u64,
) -> Result<Demonstration, String> {
    scene.disturbances.clear();
    let BoardCell {
        mut cell,
        board_pose,
        item_height,
        ..
    } = BoardCell::new(scene, food, position)?;
    let start = cell.state().tcp;
    let demo_scene = DemoScene::on_board(&board_pose, position, item_height, start.rotation);
    let script = skill
        .script(&demo_scene)
        .humanised(seed, Variability::default());
    let to_start = DemoScript::move_to(start, &script.start, 3.0, script.gains);
    record(&mut cell, &to_start, "to_start", 1000.0).map_err(|e| e.to_string())?;
    record(&mut cell, &script, skill.name(), 1000.0).map_err(|e| e.to_string())
}
