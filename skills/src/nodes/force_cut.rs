//! `force_cut`: seed 002's force-based cut with a learned policy θ (from `lookup_policy` or a
//! `learned.yaml`): the knife pressed down from where it is until it reaches the board.

use sous_engine::{
    Action, Capability, Category, NodeSpec, PortDecl, Status, TickContext, Value, ValueType,
};

use super::{invalid, measured, or_fail, poll_motion, start_motion};
use crate::generators::force_policy::{ForcePolicy, ForcePolicyConfig, PolicyParameters};
use crate::robot::Robot;

/// What `force_cut` is to the registry: name, category, ports (with units and defaults)
/// and the robot it needs.
pub fn spec() -> NodeSpec {
    NodeSpec::new("force_cut", Category::Action, "Cuts down from the knife's pose with seed 002's force policy θ until the knife reaches the board; fails if it rises 20 cm or takes longer than `time_limit`.")
        .port(PortDecl::input("theta", ValueType::List, "the policy's four parameters: ΔF_z [N per 10 ms] = θ1·x [cm] + θ2·ẋ [cm/s] + θ3·ẍ [m/s²] + θ4"))
        .port(PortDecl::input("board_height", ValueType::Float, "height of the board's surface, m (world z): x is measured from it"))
        .port(PortDecl::input("on_board", ValueType::Float, "the cut ends once the knife is this close to `board_height`, m: the knife ends there once it stops descending (a board height seen by a camera from 1 m is good to about 3 mm; a knife stalled on the board would press on to the force limit)").default(0.004).at_least(0.0))
        .port(PortDecl::input("time_limit", ValueType::Float, "s").default(30.0).above(0.0))
        .needs(Capability::Robot)
}

/// Action `force_cut`: presses the knife down from its pose with seed 002's force policy θ
/// until it is on the board (see [`crate::generators::force_policy::ForcePolicy`]).
#[derive(Default)]
pub struct ForceCut;

fn theta(value: Vec<Value>) -> Result<PolicyParameters, String> {
    let numbers: Option<Vec<f64>> = value
        .iter()
        .map(|v| match v {
            Value::Float(x) => Some(*x),
            Value::Int(i) => Some(*i as f64),
            _ => None,
        })
        .collect();
    match numbers.and_then(|n| <PolicyParameters>::try_from(n.as_slice()).ok()) {
        Some(t) if t.iter().all(|x| x.is_finite()) => Ok(t),
        _ => Err(format!(
            "invalid_input: theta must be four finite numbers, found {} values",
            value.len()
        )),
    }
}

impl<W: Robot> Action<W> for ForceCut {
    fn on_start(&mut self, ctx: &mut TickContext<'_, W>) -> Status {
        or_fail(ctx, |ctx| {
            let theta = theta(ctx.input::<Vec<Value>>("theta").map_err(invalid)?)?;
            let board_z: f64 = ctx.input("board_height").map_err(invalid)?;
            let time_limit: f64 = ctx.input("time_limit").map_err(invalid)?;
            let on_board: f64 = ctx.input("on_board").map_err(invalid)?;
            let state = measured(ctx)?;
            let config = ForcePolicyConfig {
                board_z,
                time_limit,
                on_board,
                ..ForcePolicyConfig::default()
            };
            Ok(start_motion(
                ctx,
                Box::new(ForcePolicy::new(theta, state.tcp, config)),
            ))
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
    fn theta_takes_four_finite_numbers_and_nothing_else() {
        let list = |v: Vec<Value>| theta(v);
        assert_eq!(
            list(vec![
                Value::Float(0.1),
                Value::Int(2),
                Value::Float(-0.5),
                Value::Float(0.3)
            ]),
            Ok([0.1, 2.0, -0.5, 0.3])
        );
        assert!(list(vec![Value::Float(0.1); 3]).is_err());
        assert!(list(vec![Value::Float(f64::NAN); 4]).is_err());
        assert!(list(vec![
            Value::Float(0.1),
            Value::String("x".into()),
            Value::Float(0.1),
            Value::Float(0.1),
            Value::Float(0.1)
        ])
        .is_err());
    }
}
