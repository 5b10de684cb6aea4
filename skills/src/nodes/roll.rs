//! `roll`: one rolling-pin stroke over the dough, forward (start → end) or back, at a set
//! height (dough rolls to the gap under the pin, not to a force), with the roll_forward /
//! roll_back DMPs (seed 003's primitives).

use nalgebra::{Isometry3, UnitQuaternion, Vector3};
use sous_engine::{
    Action, Capability, Category, NodeSpec, PortDecl, Status, TickContext, Value, ValueType,
};

use super::{
    invalid, measured, or_fail, poll_motion, read_tau, start_motion, tau_port, SkillContext,
};
use crate::generators::turned::{local_pose, yaw_between};
use crate::generators::{
    DmpMotion, DmpMotionConfig, FittedSkill, HeightHold, HeightHoldConfig, Turned,
};
use crate::motion::Gains;
use crate::robot::Robot;

/// What `roll` is to the registry: name, category, ports (with units and defaults)
/// and the robot it needs.
pub fn spec() -> NodeSpec {
    NodeSpec::new("roll", Category::Action, "Rolls along `stroke` ({start, end} or {start, direction, length}; m, world frame), forward to its end or back to its start, the pin's axis `height` above the stroke's points, stiffly held there.")
        .port(PortDecl::input("stroke", ValueType::Map, "{start: [x,y,z], end: [x,y,z]} or {start, direction: [dx,dy,dz], length}"))
        .port(PortDecl::input("direction", ValueType::String, "`forward` (start → end) or `back` (end → start)").default("forward").one_of(&["forward", "back"]))
        .port(PortDecl::input("force", ValueType::Float, "extra force pressed along −z on top of the height setpoint, N").default(0.0))
        .port(PortDecl::input("height", ValueType::Float, "height of the TCP (the pin's axis) above the stroke's points, m: a pin of radius r rolling dough down to thickness h on the stroke's plane wants r + h").default(0.0))
        .port(tau_port())
        .needs(Capability::Robot)
}

/// A stroke's two ends, m, world frame.
pub fn stroke_ends(stroke: &Value) -> Result<(Vector3<f64>, Vector3<f64>), String> {
    let point = |name: &str| -> Result<Option<Vector3<f64>>, String> {
        match stroke.field(name) {
            None => Ok(None),
            Some(v) => match v.coerce(ValueType::Vector3) {
                Some(Value::Vector3(p)) => Ok(Some(Vector3::new(p[0], p[1], p[2]))),
                _ => Err(format!(
                    "invalid_input: stroke.{name} is {v}: expected [x, y, z]"
                )),
            },
        }
    };
    let start = point("start")?.ok_or("invalid_input: the stroke has no `start`")?;
    if let Some(end) = point("end")? {
        return Ok((start, end));
    }
    let direction = point("direction")?
        .ok_or("invalid_input: the stroke needs `end`, or `direction` and `length`")?;
    let length = stroke
        .field("length")
        .and_then(|l| l.as_f64())
        .ok_or("invalid_input: the stroke has `direction` but no numeric `length`")?;
    let unit = direction
        .try_normalize(1e-9)
        .ok_or("invalid_input: stroke.direction is zero")?;
    Ok((start, start + unit * length))
}

/// The tool orientation that rolls along `start → end`: tool z pointing down, the pin's axis
/// (TCP x) level and across the stroke, turned whichever of the two ways (the pin is
/// symmetric) is nearer `current` so the wrist turns at most a quarter turn.
pub fn pin_across(
    start: &Vector3<f64>,
    end: &Vector3<f64>,
    current: &UnitQuaternion<f64>,
) -> UnitQuaternion<f64> {
    let d = end - start;
    let axis_yaw = d.y.atan2(d.x) + std::f64::consts::FRAC_PI_2;
    let down = UnitQuaternion::from_scaled_axis(Vector3::new(std::f64::consts::PI, 0.0, 0.0));
    let turned = |yaw: f64| UnitQuaternion::from_axis_angle(&Vector3::z_axis(), yaw) * down;
    let (a, b) = (turned(axis_yaw), turned(axis_yaw + std::f64::consts::PI));
    if a.angle_to(current) <= b.angle_to(current) {
        a
    } else {
        b
    }
}

/// The horizontal direction a skill's demonstration moved in (start → goal), if it moved.
fn demonstrated_direction(skill: &FittedSkill) -> Option<Vector3<f64>> {
    let m = &skill.model;
    let span = |name: &str| {
        m.dimension_index(name)
            .map(|i| m.dimensions[i].goal - m.dimensions[i].start)
    };
    let d = Vector3::new(span("x")?, span("y")?, 0.0);
    (d.norm() > 1e-3).then_some(d)
}

/// Motion settings for a pin on the dough (rolling, or set down at a stroke's start).
pub(super) fn on_dough(base: &DmpMotionConfig, tau: f64) -> DmpMotionConfig {
    DmpMotionConfig {
        tau,
        // Stiff in z too: the dough yields under the pin, so its thickness follows the
        // height the pin holds (a few newtons of reaction lift it ≈ 1 mm), and its viscous
        // drag (up to 2000 N·s/m) lets a stiffer spring sink the pin sooner (τ = c/k).
        gains: Gains {
            translational: Vector3::new(1500.0, 1500.0, 2500.0),
            rotational: Vector3::repeat(60.0),
            ..Gains::default()
        },
        // The pin rests on the dough a little above its setpoint.
        tolerance: 0.01,
        ..*base
    }
}

/// Action `roll`: rolls the pin along `stroke` (world frame, m), forward or back, with the
/// learned roll motion turned onto the stroke, its axis held `height` above the stroke's
/// points.
pub struct Roll {
    pub(crate) skills: SkillContext,
}

impl<W: Robot> Action<W> for Roll {
    fn on_start(&mut self, ctx: &mut TickContext<'_, W>) -> Status {
        or_fail(ctx, |ctx| {
            let stroke: Value = ctx.input("stroke").map_err(invalid)?;
            let direction: String = ctx.input("direction").map_err(invalid)?;
            let force: f64 = ctx.input("force").map_err(invalid)?;
            let height: f64 = ctx.input("height").map_err(invalid)?;
            let tau = read_tau(ctx)?;
            let (start, end) = stroke_ends(&stroke)?;
            let lift = Vector3::new(0.0, 0.0, height);
            let (start, end) = (start + lift, end + lift);
            let (skill_name, goal) = match direction.as_str() {
                "forward" => ("roll_forward", end),
                "back" => ("roll_back", start),
                other => {
                    return Err(format!(
                        "invalid_input: direction `{other}`: expected `forward` or `back`"
                    ))
                }
            };
            if !(0.0..=200.0).contains(&force) {
                return Err(format!("invalid_input: force {force} N outside 0…200 N"));
            }
            let state = measured(ctx)?;
            let skill = self
                .skills
                .library
                .get(skill_name)
                .map_err(|e| format!("no_demo: {e}"))?;
            let config = DmpMotionConfig {
                press: force,
                ..on_dough(&self.skills.base, tau)
            };
            // The pin rolls across its axis: turn it across the stroke (a no-op after an
            // `approach` to the stroke, which already did).
            let across = pin_across(&start, &end, &state.tcp.rotation);
            // The DMP starts at the stroke's height, not where the dough's push has lifted
            // the TCP to: the start and goal heights agree, so the pin holds that height.
            let mut from = state.tcp;
            from.translation.vector.z = goal.z;
            // The demonstration rolled along one direction: replay it turned onto this one.
            let yaw = match demonstrated_direction(&skill) {
                Some(d) => yaw_between(&d, &(goal - from.translation.vector)),
                None => 0.0,
            };
            let local = |p: &Isometry3<f64>| local_pose(yaw, p);
            let goal_local = local(&Isometry3::translation(goal.x, goal.y, goal.z));
            let across_local = local(&Isometry3::from_parts(Default::default(), across));
            let motion = DmpMotion::new(
                skill,
                &local(&from),
                goal_local.translation.vector,
                Some(across_local.rotation),
                config,
            )
            .map_err(|e| format!("invalid_input: {e}"))?;
            // Held at the stroke's height against the dough's push, not just sprung toward it;
            // the demonstration gives the motion along the stroke, not its heights.
            let held = HeightHold::new(motion, goal.z, HeightHoldConfig::default());
            Ok(start_motion(ctx, Box::new(Turned::new(held, yaw))))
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
    use std::collections::BTreeMap;

    use super::*;

    fn map(entries: &[(&str, Value)]) -> Value {
        Value::Map(
            entries
                .iter()
                .map(|(k, v)| (k.to_string(), v.clone()))
                .collect::<BTreeMap<_, _>>(),
        )
    }

    #[test]
    fn stroke_from_ends_or_direction_and_length() {
        let a = map(&[
            ("start", Value::Vector3([0.4, 0.0, 0.02])),
            ("end", Value::Vector3([0.5, 0.0, 0.02])),
        ]);
        let (s, e) = stroke_ends(&a).unwrap();
        assert!((e - s - Vector3::new(0.1, 0.0, 0.0)).norm() < 1e-12);
        let b = map(&[
            ("start", Value::Vector3([0.4, 0.0, 0.02])),
            ("direction", Value::Vector3([0.0, 2.0, 0.0])),
            ("length", Value::Float(0.12)),
        ]);
        let (s, e) = stroke_ends(&b).unwrap();
        assert!((e - s - Vector3::new(0.0, 0.12, 0.0)).norm() < 1e-12);
        let c = map(&[("start", Value::Vector3([0.4, 0.0, 0.02]))]);
        assert!(stroke_ends(&c).unwrap_err().starts_with("invalid_input"));
    }

    #[test]
    fn the_pin_lies_across_the_stroke_pointing_down() {
        let down = UnitQuaternion::from_scaled_axis(Vector3::new(std::f64::consts::PI, 0.0, 0.0));
        for yaw in [0.0f64, 0.7, 2.0, -2.5] {
            let (s, e) = (
                Vector3::new(0.5, 0.0, 0.0),
                Vector3::new(0.5 + yaw.cos(), yaw.sin(), 0.0),
            );
            let q = pin_across(&s, &e, &down);
            let axis = q * Vector3::x();
            assert!(
                axis.dot(&(e - s)).abs() < 1e-9,
                "pin along the stroke at {yaw}"
            );
            assert!(axis.z.abs() < 1e-9);
            assert!(((q * Vector3::z()).z + 1.0).abs() < 1e-9, "tool z down");
            assert!(q.angle_to(&down) <= std::f64::consts::FRAC_PI_2 + 1e-9);
        }
    }
}
