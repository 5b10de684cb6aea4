//! Seed 002's 1-D force-based cutting (§IV-B): the knife held over the item, pressed down
//! along world z with a force the policy changes every step by ΔF_z = s·θ\[1:3\] + θ4, s the
//! knife's distance to the board, its velocity and its acceleration.

use nalgebra::{Isometry3, Vector3};

use crate::motion::{Gains, MotionGenerator, MotionStatus, Setpoint};
use crate::robot::RobotState;

/// θ of seed 002's deterministic policy, in the units of [`PolicyState`]: ΔF_z (N, positive
/// pressing down) = θ1·x + θ2·ẋ + θ3·ẍ + θ4 every policy step.
pub type PolicyParameters = [f64; 4];

/// The policy's state, scaled so that θ's four entries have comparable sizes: the knife's
/// height above the board in cm, its vertical velocity in cm/s, its vertical acceleration in
/// m/s² (seed 002 plots its parameters normalised; the paper gives no units).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct PolicyState {
    /// Knife (TCP) height above the board surface, cm.
    pub height_cm: f64,
    /// Vertical TCP velocity, world z, cm/s (positive up).
    pub velocity_cm_s: f64,
    /// Vertical TCP acceleration over the last policy period, world z, m/s² (positive up).
    pub acceleration: f64,
}

impl PolicyState {
    /// ΔF_z for `theta`, N.
    pub fn increment(&self, theta: &PolicyParameters) -> f64 {
        theta[0] * self.height_cm
            + theta[1] * self.velocity_cm_s
            + theta[2] * self.acceleration
            + theta[3]
    }
}

/// How the policy runs. SI units, world frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ForcePolicyConfig {
    /// Height of the board surface, m (seed 002's x is measured from it).
    pub board_z: f64,
    /// Time between two policy steps, s: the rate of a ROS force controller.
    pub period: f64,
    /// The press is kept within ±this, N (the cell's contact limit bounds it anyway).
    pub max_press: f64,
    /// The episode ends after this long, s (seed 002: 30 s).
    pub time_limit: f64,
    /// … or once the knife is this far above the board, m (seed 002: 20 cm: it went up).
    pub rise_limit: f64,
    /// … or once, within this height of the board, the knife has stopped descending or the
    /// contact pushes back harder than it presses, m: it is on the board (a board height seen
    /// by a camera is good to a few millimetres).
    /// Reaching the board's surface (height ≤ 0) always ends it; with 0 only that does.
    pub on_board: f64,
    /// Impedance across the cut and about every axis; along z the setpoint follows the
    /// knife, so the arm only damps its motion there and the press drives it.
    pub gains: Gains,
}

impl Default for ForcePolicyConfig {
    fn default() -> Self {
        ForcePolicyConfig {
            board_z: 0.0,
            period: 0.01,
            max_press: 40.0,
            time_limit: 30.0,
            rise_limit: 0.2,
            on_board: 0.0,
            gains: Gains {
                translational: Vector3::repeat(1500.0),
                rotational: Vector3::repeat(60.0),
                ..Gains::default()
            },
        }
    }
}

/// Why a policy's motion ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PolicyEnd {
    /// The knife reached the board.
    OnBoard,
    /// It rose past the rise limit: it never cut.
    Rose,
    /// The time limit passed.
    TimedOut,
}

/// The running policy.
pub struct ForcePolicy {
    theta: PolicyParameters,
    config: ForcePolicyConfig,
    /// Where x, y and the orientation are held.
    hold: Isometry3<f64>,
    press: f64,
    elapsed: f64,
    since_step: f64,
    last_velocity: Option<f64>,
    acceleration: f64,
    end: Option<PolicyEnd>,
    /// The knife's height at the last policy steps, newest last (m, world z).
    recent_z: [f64; STALLED_PERIODS + 1],
    policy_steps: usize,
}

/// A knife descending slower than this is not descending, m/s: a cut in progress runs at
/// 3–10 mm/s. Measured on positions over [`STALLED_PERIODS`] policy periods: the twist
/// sensor's jitter is larger than this.
const STALLED_SPEED: f64 = 0.0005;
/// How many policy periods (30 ms: a knife stalled on the board under a ramping press
/// reaches the force limit within a few tenths of a second).
const STALLED_PERIODS: usize = 3;
/// A contact pushing back harder than the knife presses by this much is the board, N: in
/// the item the knife moves and its damping takes from the press; on the board the press
/// and the impact both come back (the sensor's noise is a few tenths of a newton).
const BOARD_PUSH: f64 = 2.0;

impl ForcePolicy {
    /// The policy `theta` from the knife's pose `start`, pressing with 0 N at first.
    pub fn new(theta: PolicyParameters, start: Isometry3<f64>, config: ForcePolicyConfig) -> Self {
        ForcePolicy {
            theta,
            config,
            hold: start,
            press: 0.0,
            elapsed: 0.0,
            since_step: 0.0,
            last_velocity: None,
            acceleration: 0.0,
            end: None,
            recent_z: [start.translation.vector.z; STALLED_PERIODS + 1],
            policy_steps: 0,
        }
    }

    /// The press now, N (positive down).
    pub fn press(&self) -> f64 {
        self.press
    }

    /// Why the motion ended, `None` while it runs.
    pub fn end(&self) -> Option<PolicyEnd> {
        self.end
    }
}

impl MotionGenerator for ForcePolicy {
    fn step(&mut self, state: &RobotState, dt: f64) -> Setpoint {
        let p = state.tcp.translation.vector;
        let vz = state.tcp_twist[2];
        let height = p.z - self.config.board_z;
        if self.end.is_none() {
            self.elapsed += dt;
            self.since_step += dt;
            if self.since_step >= self.config.period - 1e-12 {
                // ẍ over the policy period: the 1 kHz difference is all sensor jitter.
                if let Some(v0) = self.last_velocity {
                    self.acceleration = (vz - v0) / self.since_step;
                }
                self.last_velocity = Some(vz);
                self.since_step = 0.0;
                let s = PolicyState {
                    height_cm: height * 100.0,
                    velocity_cm_s: vz * 100.0,
                    acceleration: self.acceleration,
                };
                let max = self.config.max_press;
                self.press = (self.press + s.increment(&self.theta)).clamp(-max, max);
                self.recent_z.rotate_left(1);
                self.recent_z[STALLED_PERIODS] = p.z;
                self.policy_steps += 1;
            }
            let descent = self.recent_z[0] - self.recent_z[STALLED_PERIODS];
            let window = STALLED_PERIODS as f64 * self.config.period;
            let stalled = self.policy_steps > STALLED_PERIODS && descent < STALLED_SPEED * window;
            let pushed_back = state.wrench[2] - self.press > BOARD_PUSH;
            let resting = height <= self.config.on_board && (stalled || pushed_back);
            self.end = if height <= 0.0 || resting {
                Some(PolicyEnd::OnBoard)
            } else if height >= self.config.rise_limit {
                Some(PolicyEnd::Rose)
            } else if self.elapsed >= self.config.time_limit {
                Some(PolicyEnd::TimedOut)
            } else {
                None
            };
        }
        let mut pose = self.hold;
        pose.translation.vector.z = p.z;
        let mut sp = Setpoint::hold(pose, self.config.gains);
        if self.end.is_none() {
            sp.wrench[2] = -self.press;
        } else {
            // Done: hold where the knife is.
            sp.pose.translation.vector = p;
        }
        sp
    }

    fn status(&self) -> MotionStatus {
        match self.end {
            None => MotionStatus::Running {
                progress: (self.elapsed / self.config.time_limit).min(1.0),
            },
            Some(PolicyEnd::OnBoard) => MotionStatus::Succeeded,
            Some(PolicyEnd::Rose) => MotionStatus::Failed(format!(
                "rose: the knife went {:.0} cm above the board without reaching it",
                self.config.rise_limit * 100.0
            )),
            Some(PolicyEnd::TimedOut) => MotionStatus::Failed(format!(
                "timeout: the knife did not reach the board in {:.0} s",
                self.config.time_limit
            )),
        }
    }

    fn name(&self) -> &str {
        "force_policy"
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::robot::{JointVector, RobotState};
    use nalgebra::Vector6;

    fn at(tcp: Isometry3<f64>) -> RobotState {
        RobotState {
            time: 0.0,
            q: JointVector::zeros(),
            dq: JointVector::zeros(),
            tcp,
            tcp_twist: Vector6::zeros(),
            wrench: Vector6::zeros(),
        }
    }

    #[test]
    fn the_press_grows_by_the_policy_increment_every_period() {
        let start = Isometry3::translation(0.5, 0.0, 0.1);
        let mut policy =
            ForcePolicy::new([0.0, 0.0, 0.0, 0.5], start, ForcePolicyConfig::default());
        let state = at(start);
        // 100 ms at 1 kHz: ten policy steps of +0.5 N each.
        let mut sp = policy.step(&state, 1e-3);
        for _ in 1..100 {
            sp = policy.step(&state, 1e-3);
        }
        assert!((policy.press() - 5.0).abs() < 1e-9, "{}", policy.press());
        assert!((sp.wrench[2] + 5.0).abs() < 1e-9);
    }

    #[test]
    fn the_motion_ends_on_the_board_or_past_the_rise_limit() {
        let config = ForcePolicyConfig::default();
        let on_board = Isometry3::translation(0.5, 0.0, -0.0001);
        let mut policy = ForcePolicy::new([0.0; 4], on_board, config);
        let state = at(on_board);
        policy.step(&state, 1e-3);
        assert_eq!(policy.end(), Some(PolicyEnd::OnBoard));
        assert_eq!(policy.status(), MotionStatus::Succeeded);
        let high = Isometry3::translation(0.5, 0.0, 0.25);
        let mut policy = ForcePolicy::new([0.0; 4], high, config);
        let state = at(high);
        policy.step(&state, 1e-3);
        assert_eq!(policy.end(), Some(PolicyEnd::Rose));
        assert!(matches!(policy.status(), MotionStatus::Failed(r) if r.starts_with("rose")));
    }

    #[test]
    fn within_the_band_a_knife_at_rest_has_reached_the_board_and_one_still_cutting_has_not() {
        let config = ForcePolicyConfig {
            on_board: 0.002,
            ..ForcePolicyConfig::default()
        };
        // Within 2 mm of the board as seen, still descending at 3 mm/s: the cut goes on.
        let start = Isometry3::translation(0.5, 0.0, 0.0018);
        let mut policy = ForcePolicy::new([0.0, 0.0, 0.0, 0.5], start, config);
        let mut z = 0.0018;
        for _ in 0..100 {
            z -= 0.003 * 1e-3;
            policy.step(&at(Isometry3::translation(0.5, 0.0, z)), 1e-3);
        }
        assert_eq!(policy.end(), None);
        // At rest there: it has ended on the board within three policy periods and one.
        let resting = at(Isometry3::translation(0.5, 0.0, z));
        for _ in 0..25 {
            policy.step(&resting, 1e-3);
        }
        assert_eq!(policy.end(), None, "ended before three periods at rest");
        for _ in 0..16 {
            policy.step(&resting, 1e-3);
        }
        assert_eq!(policy.end(), Some(PolicyEnd::OnBoard));
        // Outside the band, at rest is only a stall in the item.
        let high = Isometry3::translation(0.5, 0.0, 0.004);
        let mut policy = ForcePolicy::new([0.0; 4], high, config);
        for _ in 0..100 {
            policy.step(&at(high), 1e-3);
        }
        assert_eq!(policy.end(), None);
    }
}
