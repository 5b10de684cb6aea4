//! `slice`: one slicing action of seed 001: the learned sawing stroke with its x amplitude
//! and downward height set per material (Table 6.1, read from the editable slicing table of
//! `materials.rs`), from where the knife is.

use std::path::Path;
use std::sync::Arc;

use nalgebra::Vector3;
use sous_engine::{
    Action, Capability, Category, NodeSpec, PortDecl, Pose, Status, TickContext, ValueType,
};

use super::{
    blade_turn, invalid, isometry, level_blade, measured, or_fail, poll_motion, read_positive,
    read_tau, start_motion, tau_port, SkillContext,
};
use crate::control::admittance::Admittance;
use crate::generators::turned::local_pose;
use crate::generators::{DmpMotion, DmpMotionConfig, Turned};
use crate::materials::SlicingTable;
use crate::motion::Gains;
use crate::robot::Robot;

/// Amplitude and height (m) of a material in the built-in copy of the slicing table
/// (`trees/materials/slicing.yaml`, seed 001 Table 6.1); the error starts with its failure
/// code (`not_sliceable`, `invalid_input`).
pub fn slicing_parameters(material: &str) -> Result<(f64, f64), String> {
    SlicingTable::embedded()
        .parameters(material)
        .map_err(|e| e.to_string())
}

/// What `slice` is to the registry: name, category, ports (with units and defaults)
/// and the robot it needs.
pub fn spec() -> NodeSpec {
    NodeSpec::new("slice", Category::Action, "One slicing action (seed 001): the learned sawing stroke with `amplitude` along x and `height` down, or the values of `material` from seed 001's Table 6.1. A stroke the kerf holds short along the blade (the knife still for 0.5 s past the stroke's time, its height and cut plane within 1 cm) ends where it stands.")
        .port(PortDecl::input("amplitude", ValueType::Float, "sawing stroke length along x, m (default: the demonstration's)").optional())
        .port(PortDecl::input("height", ValueType::Float, "downward displacement of one action, m").default(0.015).at_least(0.0))
        .port(PortDecl::input("material", ValueType::String, "take amplitude and height from the slicing table (seed 001 Table 6.1: `apple`, `cucumber`, …)").optional())
        .port(PortDecl::input("materials", ValueType::String, "slicing-table YAML file to read `material` from (default: the skills' table, built in from trees/materials/slicing.yaml)").optional())
        .port(PortDecl::input("max_force", ValueType::Float, "fail with `force_limit` above this force, N").default(40.0).above(0.0))
        .port(PortDecl::input("descent_speed", ValueType::Float, "fastest descent of the stroke, m/s: a deeper stroke than the demonstration's is slowed (τ grows) to stay under it").default(0.015))
        .port(PortDecl::input("max_push", ValueType::Float, "most the arm presses the blade down while sawing, N: the cutting force grows with the push, so this bounds it on any food; a stroke held above its goal by it ends where it is").default(5.0).above(0.0))
        .port(PortDecl::input("stiffness", ValueType::Float, "translational stiffness of the arm's impedance during the stroke, N/m (the knife follows the stroke less stiffly where the food resists)").default(1500.0).above(0.0))
        .port(PortDecl::input("plane", ValueType::Pose, "the cut's pose (world): each stroke starts in the plane through it normal to its blade (its y axis), so what the compliant arm lags behind one stroke across the blade is not carried into the next").optional())
        .port(tau_port())
        .needs(Capability::Robot)
}

/// Action `slice`: one slicing action of seed 001, the learned sawing stroke scaled to
/// `amplitude` and `height` (m), or to `material`'s row of the slicing table (Table 6.1).
pub struct Slice {
    pub(crate) skills: SkillContext,
}

impl<W: Robot> Action<W> for Slice {
    fn on_start(&mut self, ctx: &mut TickContext<'_, W>) -> Status {
        or_fail(ctx, |ctx| {
            let skill = self
                .skills
                .library
                .get("slice")
                .map_err(|e| format!("no_demo: {e}"))?;
            let (amplitude, height) = match ctx.input_opt::<String>("material").map_err(invalid)? {
                Some(m) => {
                    let table = match ctx.input_opt::<String>("materials").map_err(invalid)? {
                        Some(path) => Arc::new(
                            SlicingTable::load(Path::new(&path))
                                .map_err(|e| format!("invalid_input: {e}"))?,
                        ),
                        None => self.skills.materials.clone(),
                    };
                    table.parameters(&m).map_err(|e| e.to_string())?
                }
                None => (
                    ctx.input_opt::<f64>("amplitude")
                        .map_err(invalid)?
                        .unwrap_or(skill.x_amplitude),
                    ctx.input::<f64>("height").map_err(invalid)?,
                ),
            };
            if !((0.0..0.3).contains(&amplitude) && (0.0..0.15).contains(&height)) {
                return Err(format!(
                    "invalid_input: amplitude {amplitude} m / height {height} m out of range"
                ));
            }
            let max_force: f64 = ctx.input("max_force").map_err(invalid)?;
            let descent_speed = read_positive(ctx, "descent_speed")?;
            // A deeper stroke replayed at the demonstrated pace would descend faster than
            // the cell lets a tool come down near a surface: its clamped height would lag
            // the sawing and end the stroke pushing straight down, where a blade cuts worst
            // (Atkins' slice/push ratio). Slowing the whole stroke keeps that ratio.
            let descent = if skill.z_descent > 0.0 {
                skill.peak_descent_speed * height / skill.z_descent
            } else {
                0.0
            };
            let tau = read_tau(ctx)?.max(descent / descent_speed);
            let stiffness = read_positive(ctx, "stiffness")?;
            let max_push: f64 = ctx.input("max_push").map_err(invalid)?;
            let mut state = measured(ctx)?;
            // Strokes started where the knife is would add up its lag across the blade: near
            // the arm's reach a potato's cut walked 22 mm off its line in 70 s of strokes.
            if let Some(plane) = ctx.input_opt::<Pose>("plane").map_err(invalid)? {
                let plane = isometry(&plane);
                let normal = plane.rotation * Vector3::y();
                let t = &mut state.tcp.translation.vector;
                *t -= normal * (*t - plane.translation.vector).dot(&normal);
            }
            let config = DmpMotionConfig {
                tau,
                max_force,
                admittance: Some(Admittance::seed000()),
                gains: Gains {
                    translational: Vector3::repeat(stiffness),
                    rotational: Vector3::repeat(60.0),
                    ..Gains::default()
                },
                tolerance: 0.01,
                max_push: Some(max_push),
                end_when_held_along_blade: true,
                ..self.skills.base
            };
            let scale = if skill.x_amplitude > 0.0 {
                amplitude / skill.x_amplitude
            } else {
                0.0
            };
            // The stroke saws along the blade: replay the demonstration turned from the
            // demonstrated blade onto this one (a no-op for a blade held as demonstrated).
            let yaw = blade_turn(&skill, &state.tcp);
            let from = if yaw == 0.0 {
                state.tcp
            } else {
                local_pose(yaw, &state.tcp)
            };
            let goal = from.translation.vector - Vector3::new(0.0, 0.0, height);
            let motion = DmpMotion::new(
                skill,
                &from,
                goal,
                Some(level_blade(&from.rotation)),
                config,
            )
            .map_err(|e| format!("invalid_input: {e}"))?
            .with_forcing_scale("x", scale)
            // The blade stays in its cut plane: the demonstration's few mm of motion across
            // it are the demonstrator's wobble, which in a kerf only bends the slices and
            // before the first crack moves the cut off its line.
            .with_forcing_scale("y", 0.0);
            if yaw == 0.0 {
                Ok(start_motion(ctx, Box::new(motion)))
            } else {
                Ok(start_motion(ctx, Box::new(Turned::new(motion, yaw))))
            }
        })
    }

    fn on_running(&mut self, ctx: &mut TickContext<'_, W>) -> Status {
        poll_motion(ctx)
    }

    fn on_halted(&mut self, ctx: &mut TickContext<'_, W>) {
        ctx.world().withdraw();
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn table_6_1_values_in_metres() {
        assert_eq!(slicing_parameters("cucumber").unwrap(), (0.069, 0.04));
        assert_eq!(slicing_parameters("tofu").unwrap(), (0.0, 0.05));
        assert!(slicing_parameters("corn")
            .unwrap_err()
            .starts_with("not_sliceable"));
        assert!(slicing_parameters("granite")
            .unwrap_err()
            .starts_with("invalid_input"));
    }
}
