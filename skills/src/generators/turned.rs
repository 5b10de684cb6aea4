//! A motion generator run in a frame turned about world z: a demonstration recorded along one
//! horizontal direction (a roll along world x) replayed along another. Each DMP dimension is
//! generalised on its own, so a stroke at 45° from a demonstration along x would otherwise
//! move in y first (no demonstrated y shape to follow) and then along x: an L, not a roll.

use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3, Vector6};

use crate::motion::{MotionGenerator, MotionStatus, Setpoint};
use crate::robot::RobotState;

/// `inner` sees the world turned by −`yaw` about world z; its setpoints are turned back.
/// Translational gains must be equal in x and y (they are not turned).
pub struct Turned<G> {
    inner: G,
    /// Local → world.
    turn: UnitQuaternion<f64>,
}

/// The turn (about world z, rad) that carries the horizontal direction `from` onto `to`.
pub fn yaw_between(from: &Vector3<f64>, to: &Vector3<f64>) -> f64 {
    to.y.atan2(to.x) - from.y.atan2(from.x)
}

/// The pose `world` as a generator turned by `yaw` sees it. (Composed as isometries on
/// purpose: the same turn written as a quaternion product rounds differently in the last
/// bits, and the missions' traces, deterministic to the bit, change with it.)
pub fn local_pose(yaw: f64, world: &Isometry3<f64>) -> Isometry3<f64> {
    Isometry3::rotation(Vector3::z() * -yaw) * world
}

impl<G: MotionGenerator> Turned<G> {
    /// Runs `inner` in a frame turned by `yaw` (rad) about world z through the world origin:
    /// its goals and starts must be given in that frame (see [`local_pose`]).
    pub fn new(inner: G, yaw: f64) -> Self {
        Turned {
            inner,
            turn: UnitQuaternion::from_axis_angle(&Vector3::z_axis(), yaw),
        }
    }
}

fn turn6(q: &UnitQuaternion<f64>, v: &Vector6<f64>) -> Vector6<f64> {
    let a = q * v.fixed_rows::<3>(0).into_owned();
    let b = q * v.fixed_rows::<3>(3).into_owned();
    Vector6::new(a.x, a.y, a.z, b.x, b.y, b.z)
}

impl<G: MotionGenerator> MotionGenerator for Turned<G> {
    fn step(&mut self, state: &RobotState, dt: f64) -> Setpoint {
        let back = self.turn.inverse();
        let local = RobotState {
            tcp: Isometry3::from_parts(Translation3::identity(), back) * state.tcp,
            tcp_twist: turn6(&back, &state.tcp_twist),
            wrench: turn6(&back, &state.wrench),
            ..*state
        };
        let sp = self.inner.step(&local, dt);
        Setpoint {
            pose: Isometry3::from_parts(Translation3::identity(), self.turn) * sp.pose,
            twist: turn6(&self.turn, &sp.twist),
            wrench: turn6(&self.turn, &sp.wrench),
            gains: sp.gains,
        }
    }

    fn status(&self) -> MotionStatus {
        self.inner.status()
    }

    fn name(&self) -> &str {
        self.inner.name()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::motion::Gains;

    /// Holds a fixed local pose and records the state it was given.
    struct Fixed {
        pose: Isometry3<f64>,
        seen: Option<RobotState>,
    }

    impl MotionGenerator for Fixed {
        fn step(&mut self, state: &RobotState, _dt: f64) -> Setpoint {
            self.seen = Some(*state);
            let mut sp = Setpoint::hold(self.pose, Gains::default());
            sp.twist[0] = 0.1;
            sp.wrench[0] = 2.0;
            sp
        }
        fn status(&self) -> MotionStatus {
            MotionStatus::Succeeded
        }
        fn name(&self) -> &str {
            "fixed"
        }
    }

    #[test]
    fn setpoints_turn_out_and_measurements_turn_in() {
        let yaw = std::f64::consts::FRAC_PI_2;
        let local = Isometry3::translation(0.1, 0.0, 0.2);
        let mut g = Turned::new(
            Fixed {
                pose: local,
                seen: None,
            },
            yaw,
        );
        let mut state = RobotState {
            time: 0.0,
            q: Default::default(),
            dq: Default::default(),
            tcp: Isometry3::translation(0.0, 0.3, 0.1),
            tcp_twist: Vector6::new(0.0, 0.5, 0.0, 0.0, 0.0, 0.0),
            wrench: Vector6::new(0.0, 4.0, 1.0, 0.0, 0.0, 0.0),
        };
        state.time = 1.0;
        let sp = g.step(&state, 1e-3);
        // Local +x is world +y after a quarter turn.
        assert!((sp.pose.translation.vector - Vector3::new(0.0, 0.1, 0.2)).norm() < 1e-12);
        assert!((sp.twist - Vector6::new(0.0, 0.1, 0.0, 0.0, 0.0, 0.0)).norm() < 1e-12);
        assert!((sp.wrench - Vector6::new(0.0, 2.0, 0.0, 0.0, 0.0, 0.0)).norm() < 1e-12);
        let seen = g.inner.seen.unwrap();
        assert!((seen.tcp.translation.vector - Vector3::new(0.3, 0.0, 0.1)).norm() < 1e-12);
        assert!((seen.tcp_twist[0] - 0.5).abs() < 1e-12 && seen.tcp_twist[1].abs() < 1e-12);
        assert!((seen.wrench[0] - 4.0).abs() < 1e-12 && (seen.wrench[2] - 1.0).abs() < 1e-12);
        assert!((yaw_between(&Vector3::x(), &Vector3::new(0.0, 2.0, 0.0)) - yaw).abs() < 1e-12);
    }
}
