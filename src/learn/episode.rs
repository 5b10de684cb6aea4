//! One episode of seed 002's cutting skill (§IV-B) on the simulated arm: a fresh knife cell
//! with one catalogue item, the knife brought 2 cm over the item's top by the `approach`
//! node, then the force policy θ pressing it down until the item is cut through, the knife
//! reaches the board, rises 20 cm or 30 s pass. Reward R = −∫F_z v_z dt (the press's work,
//! J) when the item is cut through; −100 when the knife never touched it (seed 002), and
//! between −100 and −50 by the depth reached when it touched but did not cut through.

use serde::{Deserialize, Serialize};
use sous_sim::demo::{BoardCell, DEMO_ITEM_ON_BOARD};
use sous_sim::food::CuttingBoard;
use sous_sim::{Cell, ModelHandle, Scene, CONTROL_DT};
use sous_skills::generators::force_policy::{ForcePolicy, ForcePolicyConfig, PolicyParameters};
use sous_skills::{MotionStatus, Robot};

use crate::knife_skills::trial::approach;
use crate::registry::registry;

/// Seed 002's reward for an episode in which the knife never touches the item.
pub const NO_TOUCH_REWARD: f64 = -100.0;
/// What a cut that touched but did not go through (timed out, rose, stopped) can earn back
/// from [`NO_TOUCH_REWARD`] by its depth: up to half of it. The paper gives no figure; its
/// energy alone would rank a gentle press that never cuts best, and a flat −100 leaves the
/// optimiser nothing to climb until an episode happens to cut through (an assumption).
const DEPTH_CREDIT: f64 = 50.0;
/// Height of the start above the item's top, m.
pub(crate) const START_ABOVE: f64 = 0.02;
/// Force norm that counts as touching, N.
const TOUCH: f64 = 0.5;

/// What an episode cuts, and where.
#[derive(Clone, Debug)]
pub struct EpisodeSetup {
    /// The knife scene, its seed fixed (the sensor noise of every episode; the force policy's
    /// episodes do not read the sensor, the saw's do).
    pub scene: Scene,
    /// Catalogue name of the item cut.
    pub food: String,
}

/// One episode's result. SI units.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Episode {
    /// The skill's parameters (the force policy's θ1–θ4, or the saw's, see `saw.rs`).
    pub theta: Vec<f64>,
    /// R, maximised: −[`Episode::energy_j`] (J) when the item was cut through without a
    /// safety stop; otherwise [`NO_TOUCH_REWARD`] plus up to 50 by the depth reached when
    /// the knife touched. The saw's episodes also lose a penalty for θ beyond its ranges.
    pub reward: f64,
    /// ∫F_z v_z dt of the press, J (the reward when the cut went through).
    pub energy_j: f64,
    /// Whether the item was cut through to the board.
    pub through: bool,
    /// Whether the knife touched the item at all.
    pub touched: bool,
    /// How it ended: `through`, `on_board`, `rose`, `timeout` or the safety stop's reason.
    pub end: String,
    /// Simulated time from the start above the item to the episode's end, s.
    pub duration_s: f64,
    /// Largest contact force magnitude (the model's), N.
    pub peak_force_n: f64,
}

/// A fresh knife cell holding one `setup.food` item, the knife brought [`START_ABOVE`] over
/// the item's top by the `approach` node: where every episode starts.
pub(crate) struct EpisodeStart {
    pub cell: Cell,
    pub board: ModelHandle<CuttingBoard>,
    /// The board's surface under the item (world z, m).
    pub board_z: f64,
}

impl EpisodeStart {
    pub fn new(setup: &EpisodeSetup) -> Result<Self, String> {
        let mut scene = setup.scene.clone();
        scene.disturbances.clear();
        let board_cell = BoardCell::new(scene, &setup.food, DEMO_ITEM_ON_BOARD)?;
        let item = board_cell.item()?;
        let BoardCell {
            mut cell, board, ..
        } = board_cell;
        let origin = item.pose.translation.vector;
        let start = origin + nalgebra::Vector3::new(0.0, 0.0, item.height + START_ABOVE);
        approach(&registry()?, &mut cell, &start)?
            .map_err(|e| format!("the approach to the item failed: {e}"))?;
        Ok(EpisodeStart {
            cell,
            board,
            board_z: origin.z,
        })
    }

    /// Whether the item is cut through, and the deepest cut's fraction of the item's height.
    pub fn cut(&self) -> Result<(bool, f64), String> {
        let food = self
            .cell
            .contact_model(self.board)
            .and_then(|b| b.items().first())
            .ok_or("the item is gone")?;
        let depth_fraction = food
            .cuts()
            .iter()
            .filter(|c| c.top > 0.0)
            .map(|c| c.depth() / c.top)
            .fold(0.0, f64::max);
        Ok((food.is_cut_through(), depth_fraction))
    }

    /// Whether the knife engages the item, or feels more than a touch.
    pub fn touching(&self) -> bool {
        self.cell
            .contact_model(self.board)
            .and_then(|b| b.items().first())
            .is_some_and(|i| i.knife_contact().engaged)
            || self.cell.contact_wrench().fixed_rows::<3>(0).norm() > TOUCH
    }
}

/// Seed 002's reward: the energy spent when the cut went through without a safety stop,
/// [`NO_TOUCH_REWARD`] when the knife never touched, and the depth's credit otherwise.
pub(crate) fn reward(through: bool, stopped: bool, touched: bool, depth: f64, energy: f64) -> f64 {
    if through && !stopped {
        -energy
    } else if touched {
        NO_TOUCH_REWARD + DEPTH_CREDIT * depth.min(1.0)
    } else {
        NO_TOUCH_REWARD
    }
}

/// Runs the policy `theta` once.
pub fn run_episode(setup: &EpisodeSetup, theta: PolicyParameters) -> Result<Episode, String> {
    let mut start = EpisodeStart::new(setup)?;
    let config = ForcePolicyConfig {
        board_z: start.board_z,
        ..ForcePolicyConfig::default()
    };
    let cell = &mut start.cell;
    let tcp = cell.state().tcp;
    cell.execute(Box::new(ForcePolicy::new(theta, tcp, config)))
        .map_err(|e| e.to_string())?;
    let (mut energy, mut touched, mut peak, mut steps) = (0.0, false, 0.0f64, 0u64);
    let max_steps = ((config.time_limit + 1.0) / CONTROL_DT) as u64;
    // Seed 002 §IV-B: the episode ends on cut-through, as the food model tells it (the edge
    // a fraction of a millimetre over the board). Running on, the knife went on into the
    // board (the test's initial ramp at 18 mm/s with a 14 N press), and whether that
    // impact tripped the force stop turned on its phase: it did under a safety-layer change
    // that only moved the trajectory 0.1 s earlier.
    let mut cut_through = false;
    while start.cell.motion_status().is_running()
        && start.cell.stop_reason().is_none()
        && steps < max_steps
        && !cut_through
    {
        let cell = &mut start.cell;
        let press = -cell.setpoint().wrench[2];
        cell.step();
        steps += 1;
        let down = -cell.state().tcp_twist[2];
        energy += press * down * CONTROL_DT;
        peak = peak.max(cell.contact_wrench().fixed_rows::<3>(0).norm());
        touched |= start.touching();
        cut_through = start.cut()?.0;
    }
    let (through, depth_fraction) = start.cut()?;
    let cell = &start.cell;
    let end = match (cell.stop_reason(), cell.motion_status()) {
        (Some(reason), _) => reason.to_string(),
        (None, _) if cut_through => "through".to_string(),
        (None, MotionStatus::Succeeded) => "on_board".to_string(),
        (None, MotionStatus::Failed(reason)) => {
            reason.split(':').next().unwrap_or("failed").to_string()
        }
        (None, MotionStatus::Running { .. }) => "timeout".to_string(),
    };
    Ok(Episode {
        theta: theta.to_vec(),
        reward: reward(
            through,
            cell.stop_reason().is_some(),
            touched,
            depth_fraction,
            energy,
        ),
        energy_j: energy,
        through,
        touched,
        end,
        duration_s: steps as f64 * CONTROL_DT,
        peak_force_n: peak,
    })
}
