//! `slice`: one slicing action of seed 001: the learned sawing stroke with its x amplitude
//! and downward height set per material (Table 6.1), from where the knife is.

use nalgebra::Vector3;
use sous_engine::{
    Action, Capability, Category, NodeSpec, PortDecl, Status, TickContext, ValueType,
};

use super::{
    blade_turn, invalid, measured, or_fail, poll_motion, read_tau, start_motion, tau_port,
    SkillContext,
};
use crate::control::admittance::Admittance;
use crate::generators::turned::local_pose;
use crate::generators::{DmpMotion, DmpMotionConfig, Turned};
use crate::motion::Gains;
use crate::robot::Robot;

/// Seed 001, Table 6.1: slicing amplitude and height per food item, cm (`None`: the item
/// could not be sliced).
pub const SLICING_PARAMETERS: [(&str, Option<(f64, f64)>); 25] = [
    ("apple", Some((5.5, 2.0))),
    ("banana", Some((4.2, 2.0))),
    ("bell_pepper", Some((5.5, 2.0))),
    ("bread", Some((8.0, 1.0))),
    ("broccoli", Some((7.0, 2.0))),
    ("corn", None),
    ("cucumber", Some((6.9, 4.0))),
    ("frozen_lemon", Some((6.0, 1.5))),
    ("kiwi", Some((4.2, 2.0))),
    ("lemon", Some((6.0, 2.5))),
    ("old_banana", Some((4.2, 1.5))),
    ("old_carrot", Some((3.3, 2.0))),
    ("old_celery", Some((6.0, 2.0))),
    ("old_cheese", Some((6.0, 3.0))),
    ("old_cucumber", Some((6.9, 2.0))),
    ("old_tomato", Some((6.0, 1.5))),
    ("old_watermelon", Some((7.0, 1.5))),
    ("onion", Some((5.0, 2.0))),
    ("orange", Some((5.0, 2.0))),
    ("portobello_mushroom", Some((8.0, 0.75))),
    ("potato", Some((6.0, 3.0))),
    ("spaghetti_squash", None),
    ("tofu", Some((0.0, 5.0))),
    ("tomato", Some((6.4, 2.5))),
    ("zucchini", Some((5.0, 2.5))),
];

/// Amplitude and height (m) for a material of Table 6.1.
pub fn slicing_parameters(material: &str) -> Result<(f64, f64), String> {
    match SLICING_PARAMETERS
        .iter()
        .find(|(name, _)| *name == material)
    {
        Some((_, Some((a, h)))) => Ok((a / 100.0, h / 100.0)),
        Some((_, None)) => Err(format!(
            "not_sliceable: seed 001 could not slice {material}"
        )),
        None => Err(format!(
            "invalid_input: unknown material `{material}` (known: {})",
            SLICING_PARAMETERS
                .iter()
                .map(|(n, _)| *n)
                .collect::<Vec<_>>()
                .join(", ")
        )),
    }
}

pub fn spec() -> NodeSpec {
    NodeSpec::new("slice", Category::Action, "One slicing action (seed 001): the learned sawing stroke with `amplitude` along x and `height` down, or the values of `material` from seed 001's Table 6.1.")
        .port(PortDecl::input("amplitude", ValueType::Float, "sawing stroke length along x, m (default: the demonstration's)").optional())
        .port(PortDecl::input("height", ValueType::Float, "downward displacement of one action, m").default(0.015))
        .port(PortDecl::input("material", ValueType::String, "take amplitude and height from seed 001 Table 6.1 (`apple`, `cucumber`, …)").optional())
        .port(PortDecl::input("max_force", ValueType::Float, "fail with `force_limit` above this force, N").default(40.0))
        .port(tau_port())
        .needs(Capability::Robot)
}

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
                Some(m) => slicing_parameters(&m)?,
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
            let tau = read_tau(ctx)?;
            let state = measured(ctx)?;
            let config = DmpMotionConfig {
                tau,
                max_force,
                admittance: Some(Admittance::seed000()),
                gains: Gains {
                    translational: Vector3::repeat(1500.0),
                    rotational: Vector3::repeat(60.0),
                    ..Gains::default()
                },
                tolerance: 0.01,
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
            let motion = DmpMotion::new(skill, &from, goal, Some(from.rotation), config)
                .map_err(|e| format!("invalid_input: {e}"))?
                .with_forcing_scale("x", scale);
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
        assert!(slicing_parameters("corn")
            .unwrap_err()
            .starts_with("not_sliceable"));
        assert!(slicing_parameters("granite")
            .unwrap_err()
            .starts_with("invalid_input"));
    }
}
