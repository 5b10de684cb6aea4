//! The node registry and worlds of the `sous` binary, built in this one place: every tree runs
//! on the simulated cell (`sous_sim::Cell`), with the engine's built-ins, the skill nodes and
//! the vision nodes registered for it.

use std::path::Path;

use sous_engine::Registry;
use sous_sim::scene::ArmIntegrator;
use sous_sim::{Cell, Scene};

/// The world every command builds trees for.
pub type World = Cell;

/// The scene a tree test runs on when its case says `world: sim` (the default pizza cell).
const OFFLINE_SCENE: &str = include_str!("../trees/scenes/pizza_ball.yaml");

/// Every node kind the CLI knows: the engine's built-ins, skills and vision.
pub fn registry() -> Result<Registry<World>, String> {
    let mut registry = Registry::new();
    sous_skills::register(&mut registry).map_err(|e| format!("skill nodes: {e}"))?;
    sous_perception::register(&mut registry).map_err(|e| format!("vision nodes: {e}"))?;
    Ok(registry)
}

/// Random faults a run is given on top of its scene's (`sous run --faults random`): this
/// many, from this time (s) to the end of the window the run gives, drawn from its seed.
pub const RANDOM_FAULTS: (usize, f64) = (5, 5.0);

/// What a run changes in the scene it loads.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct SceneOverrides {
    /// Replaces the scene's seed.
    pub seed: Option<u64>,
    /// Adds [`RANDOM_FAULTS`], drawn up to this time (s), to the scene's own.
    pub random_faults: Option<f64>,
    /// Replaces the scene's `arm.integrator`.
    pub integrator: Option<ArmIntegrator>,
}

/// The cell `scene_file` describes, its seed replaced by `seed` when one is given.
pub fn world(scene_file: &Path, seed: Option<u64>) -> Result<World, String> {
    world_with(
        scene_file,
        &SceneOverrides {
            seed,
            ..SceneOverrides::default()
        },
    )
}

/// The cell `scene_file` describes, changed by `overrides`.
pub fn world_with(scene_file: &Path, overrides: &SceneOverrides) -> Result<World, String> {
    let mut scene = Scene::load(scene_file).map_err(|e| e.to_string())?;
    if let Some(seed) = overrides.seed {
        scene.seed = seed;
    }
    if let Some(to) = overrides.random_faults {
        let (count, from) = RANDOM_FAULTS;
        scene.faults.extend(sous_sim::faults::random_schedule(
            scene.seed, count, from, to,
        ));
        scene.faults.sort_by(|a, b| a.at.total_cmp(&b.at));
    }
    if let Some(integrator) = overrides.integrator {
        scene.arm.integrator = integrator;
    }
    Cell::builder(scene)
        .build()
        .map_err(|e| format!("{}: {e}", scene_file.display()))
}

/// The default pizza cell, shipped inside the binary: the world of tree tests (their mocked
/// nodes never touch it; `world: sim` cases run on it).
pub fn offline_world() -> Result<World, String> {
    let scene = Scene::from_yaml(OFFLINE_SCENE, "trees/scenes/pizza_ball.yaml")
        .map_err(|e| e.to_string())?;
    Cell::builder(scene).build().map_err(|e| e.to_string())
}
