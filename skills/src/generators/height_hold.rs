//! Holding a height against a push: the inner motion moves the tool in the plane, its height
//! is the held one, and an integral term on the z tracking error is fed forward as a downward
//! force. An impedance-held rolling pin rides up on the dough by F/k (≈ 9 N at 2500 N/m is
//! 3.6 mm, more than the sheet's target thickness); the integral presses just as hard as the
//! dough pushes back, so the pin's underside stays at the planned gap.

use crate::motion::{MotionGenerator, MotionStatus, Setpoint};
use crate::robot::RobotState;

/// How fast the press lets go off the dough or over budget, N/s: 12 N in 40 ms, quicker than
/// the arm's z mode can carry the pin down.
const RELEASE_RATE: f64 = 300.0;

/// How the height is held.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct HeightHoldConfig {
    /// Integral gain, N per (m·s) of height error: 6000 builds 9 N against a 3 mm error in
    /// half a second, slow beside the arm's z mode (√(k/m) ≈ 35 rad/s) so it cannot excite it.
    pub gain: f64,
    /// The largest extra downward force, N: what the dough's reaction reaches while rolling,
    /// well under the contact-force limit.
    pub max_press: f64,
    /// Only while the measured upward force exceeds this (N): in the air there is nothing to
    /// hold against, and the pin must not be driven down onto the table.
    pub contact: f64,
    /// Above this measured force (N, norm) the press eases off instead: where the dough is
    /// thick the pin may ride up rather than push a wave that trips the force limit.
    pub budget: f64,
}

impl Default for HeightHoldConfig {
    fn default() -> Self {
        HeightHoldConfig {
            gain: 6000.0,
            max_press: 12.0,
            contact: 0.5,
            budget: 15.0,
        }
    }
}

/// A motion generator wrapping `inner`: its setpoints' x, y and orientation pass through,
/// their z is replaced by the held height (world z, m, zero z velocity), and a downward
/// feed-forward force (integral of how far the TCP rides above that height, 0 to
/// [`HeightHoldConfig::max_press`] N) is added while in contact. Status and name are
/// `inner`'s.
pub struct HeightHold<G> {
    inner: G,
    /// The TCP height held, m (world z).
    height: f64,
    config: HeightHoldConfig,
    /// The extra downward force now, N.
    press: f64,
}

impl<G: MotionGenerator> HeightHold<G> {
    /// Holds the TCP at `height` (m, world z) while `inner` moves it. A demonstration's own
    /// heights are the surface its demonstrator rode on: replayed, a rolling demo lifted the
    /// pin ≈ 1.6 mm mid-stroke, and that bump, not the planned gap, set the sheet's thickness.
    pub fn new(inner: G, height: f64, config: HeightHoldConfig) -> Self {
        HeightHold {
            inner,
            height,
            config,
            press: 0.0,
        }
    }
}

impl<G: MotionGenerator> MotionGenerator for HeightHold<G> {
    fn step(&mut self, state: &RobotState, dt: f64) -> Setpoint {
        let mut sp = self.inner.step(state, dt);
        sp.pose.translation.z = self.height;
        sp.twist[2] = 0.0;
        let force = state.wrench.fixed_rows::<3>(0).norm();
        let above = state.tcp.translation.z - sp.pose.translation.z;
        let rate = if force > self.config.budget || state.wrench[2] <= self.config.contact {
            // Off the dough, or pushing too hard: let go at once, or the pin dives (to the
            // table, tearing the sheet) the moment the dough under it gives way.
            -RELEASE_RATE
        } else if above < 0.0 {
            // Below the setpoint: unwind a hundred times faster than it winds up.
            100.0 * self.config.gain * above
        } else {
            self.config.gain * above
        };
        self.press = (self.press + rate * dt).clamp(0.0, self.config.max_press);
        sp.wrench[2] -= self.press;
        sp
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
    use nalgebra::{Isometry3, Vector3, Vector6};

    use super::*;
    use crate::motion::Gains;

    struct Hold;
    impl MotionGenerator for Hold {
        fn step(&mut self, _: &RobotState, _: f64) -> Setpoint {
            // A demonstration's own height profile, descending.
            let mut sp = Setpoint::hold(Isometry3::translation(0.5, 0.1, 0.036), Gains::default());
            sp.twist[2] = -0.01;
            sp
        }
        fn status(&self) -> MotionStatus {
            MotionStatus::Running { progress: 0.0 }
        }
        fn name(&self) -> &str {
            "hold"
        }
    }

    fn state(z: f64, fz: f64) -> RobotState {
        RobotState {
            time: 0.0,
            q: Default::default(),
            dq: Default::default(),
            tcp: Isometry3::translation(0.5, 0.0, z),
            tcp_twist: Vector6::zeros(),
            wrench: Vector6::new(0.0, 0.0, fz, 0.0, 0.0, 0.0),
        }
    }

    #[test]
    fn presses_harder_while_pushed_up_and_never_beyond_its_cap() {
        let mut g = HeightHold::new(Hold, 0.03, HeightHoldConfig::default());
        // 3 mm high on the dough for 0.5 s: 6000 · 0.003 · 0.5 = 9 N.
        let mut sp = g.step(&state(0.033, 8.0), 1e-3);
        // The inner motion's plane, the held height.
        assert_eq!(sp.pose.translation.vector, Vector3::new(0.5, 0.1, 0.03));
        assert_eq!(sp.twist[2], 0.0);
        for _ in 1..500 {
            sp = g.step(&state(0.033, 8.0), 1e-3);
        }
        assert!((sp.wrench[2] + 9.0).abs() < 1e-9, "{}", sp.wrench[2]);
        for _ in 0..1000 {
            sp = g.step(&state(0.033, 8.0), 1e-3);
        }
        assert!(
            (sp.wrench[2] + 12.0).abs() < 1e-9,
            "capped: {}",
            sp.wrench[2]
        );
        // Over its force budget it lets go at 300 N/s.
        sp = g.step(&state(0.033, 16.0), 1e-3);
        assert!((sp.wrench[2] + 11.7).abs() < 1e-9, "{}", sp.wrench[2]);
        // Below its setpoint it unwinds fast: 1 mm low for 20 ms drops 12 N.
        for _ in 0..20 {
            sp = g.step(&state(0.029, 5.0), 1e-3);
        }
        assert_eq!(sp.wrench[2], 0.0);
        // Off the dough it lets go within 40 ms.
        for _ in 0..1500 {
            sp = g.step(&state(0.033, 8.0), 1e-3);
        }
        for _ in 0..40 {
            sp = g.step(&state(0.033, 0.0), 1e-3);
        }
        assert!(sp.wrench[2].abs() < 1e-9, "{}", sp.wrench[2]);
    }
}
