//! The safety layer below the tree: setpoints are clamped into the workspace box and above
//! the table before the controller sees them, and the measured contact force, TCP speed and
//! TCP position are watched every control step; a violation stops the motion with a reason.

use nalgebra::Vector3;
use sous_skills::Setpoint;

use crate::contact::Wrench;

/// Limits from the scene. World frame, SI units.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SafetyLimits {
    /// Largest contact force magnitude on the tool, N.
    pub contact_force: f64,
    /// Largest TCP linear speed, m/s.
    pub tcp_speed: f64,
    /// Lower corner of the axis-aligned box the TCP must stay in, m.
    pub workspace_min: Vector3<f64>,
    /// Upper corner of that box, m.
    pub workspace_max: Vector3<f64>,
}

/// Why the safety layer stopped the arm. The `Display` form starts with the stable code of
/// `MotionStatus::Failed`.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum SafetyViolation {
    /// The contact force, growing at its current rate, would cross the limit within the
    /// stop time.
    #[error("force_limit: contact force {measured:.2} N reaching the limit of {limit:.2} N")]
    Force {
        /// Raw contact force magnitude now, N.
        measured: f64,
        /// The scene's `limits.contact_force`, N.
        limit: f64,
    },
    /// The TCP moved faster than the limit.
    #[error("speed_limit: TCP speed {measured:.3} m/s above the limit of {limit:.3} m/s")]
    Speed {
        /// TCP linear speed, m/s.
        measured: f64,
        /// The scene's `limits.tcp_speed`, m/s.
        limit: f64,
    },
    /// A joint moved faster than the arm model's velocity limit.
    #[error(
        "speed_limit: joint {joint} at {measured:.3} rad/s above its limit of {limit:.3} rad/s"
    )]
    JointSpeed {
        /// Joint number, 1…7.
        joint: usize,
        /// Joint speed magnitude, rad/s.
        measured: f64,
        /// The joint's limit, rad/s.
        limit: f64,
    },
    /// The TCP left the workspace box by more than the tolerance.
    #[error("workspace_limit: TCP at [{:.3}, {:.3}, {:.3}] m left the workspace box", .position.x, .position.y, .position.z)]
    Workspace {
        /// TCP position, world frame, m.
        position: Vector3<f64>,
    },
}

/// Clamps setpoints and checks measurements against [`SafetyLimits`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Safety {
    /// The scene's limits.
    pub limits: SafetyLimits,
    /// Distance from the TCP down to the tool's lowest point, m: the TCP touches a surface at
    /// height h when it is at h + reach.
    pub reach: f64,
    /// How far below the touching height a setpoint may go, m.
    pub press_depth: f64,
    /// Within `approach_zone` m above the touching height a setpoint may descend at most
    /// `approach_speed` m/s, so the tool meets a surface slowly whatever the generator asks.
    pub approach_zone: f64,
    /// Fastest setpoint descent inside the approach zone, m/s.
    pub approach_speed: f64,
    /// How far the TCP may stray outside the box before it counts as a violation (the
    /// setpoint is inside; a compliant arm under contact can lag it a little), m.
    pub workspace_tolerance: f64,
    /// Time the arm takes to take its push off after a stop, s. The force monitor trips when
    /// the force, growing at its current rate, would cross the limit within this time, so
    /// the force stops short of the limit instead of just past it.
    pub stop_time: f64,
}

impl Safety {
    /// Clamps `sp` (the generator's setpoint for this step) given the surface height under
    /// it and the clamped setpoint of the previous step: position into the workspace box and
    /// no lower than `press_depth` below the touching height, descent slowed in the approach
    /// zone, feed-forward force no larger than the force limit. Returns whether anything
    /// was clamped.
    pub fn clamp(&self, sp: &mut Setpoint, surface_z: f64, previous: &Setpoint, dt: f64) -> bool {
        let mut clamped = false;
        let touch = surface_z + self.reach;
        let floor = self.limits.workspace_min.z.max(touch - self.press_depth);
        let lo = Vector3::new(
            self.limits.workspace_min.x,
            self.limits.workspace_min.y,
            floor,
        );
        let p = &mut sp.pose.translation.vector;
        for i in 0..3 {
            let c = p[i].clamp(lo[i], self.limits.workspace_max[i].max(lo[i]));
            if c != p[i] || !p[i].is_finite() {
                clamped = true;
                p[i] = if c.is_finite() { c } else { lo[i] };
            }
        }
        let zone_top = touch + self.approach_zone;
        if p.z < zone_top {
            let slowest = previous.pose.translation.z.min(zone_top) - self.approach_speed * dt;
            if p.z < slowest {
                p.z = slowest.max(floor);
                clamped = true;
            }
            if sp.twist[2] < -self.approach_speed {
                sp.twist[2] = -self.approach_speed;
                clamped = true;
            }
        }
        let f = sp.wrench.fixed_rows::<3>(0).into_owned();
        let norm = f.norm();
        if norm > self.limits.contact_force {
            sp.wrench
                .fixed_rows_mut::<3>(0)
                .copy_from(&(f * (self.limits.contact_force / norm)));
            clamped = true;
        }
        clamped
    }

    /// Checks one step's measurements: the raw contact force (before the sensor's filter, so
    /// the monitor does not lag) and its rate (N/s), the TCP velocity and position.
    pub fn check(
        &self,
        contact: &Wrench,
        force_rate: &f64,
        tcp_velocity: &Vector3<f64>,
        tcp_position: &Vector3<f64>,
    ) -> Result<(), SafetyViolation> {
        let force = contact.fixed_rows::<3>(0).norm();
        let predicted = force + force_rate.max(0.0) * self.stop_time;
        if predicted > self.limits.contact_force {
            return Err(SafetyViolation::Force {
                measured: force,
                limit: self.limits.contact_force,
            });
        }
        let speed = tcp_velocity.norm();
        if speed > self.limits.tcp_speed {
            return Err(SafetyViolation::Speed {
                measured: speed,
                limit: self.limits.tcp_speed,
            });
        }
        let tol = self.workspace_tolerance;
        let outside = (0..3).any(|i| {
            tcp_position[i] < self.limits.workspace_min[i] - tol
                || tcp_position[i] > self.limits.workspace_max[i] + tol
        });
        if outside {
            return Err(SafetyViolation::Workspace {
                position: *tcp_position,
            });
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Isometry3;
    use sous_skills::Gains;

    fn safety() -> Safety {
        Safety {
            limits: SafetyLimits {
                contact_force: 30.0,
                tcp_speed: 0.5,
                workspace_min: Vector3::new(0.2, -0.4, -0.1),
                workspace_max: Vector3::new(0.8, 0.4, 0.8),
            },
            reach: 0.025,
            press_depth: 0.01,
            approach_zone: 0.02,
            approach_speed: 0.02,
            workspace_tolerance: 0.02,
            stop_time: 0.01,
        }
    }

    #[test]
    fn setpoints_below_the_table_or_outside_the_box_are_clamped() {
        let s = safety();
        let far = Setpoint::hold(Isometry3::translation(0.5, 0.0, 0.3), Gains::default());
        let mut sp = Setpoint::hold(Isometry3::translation(0.5, 0.9, -0.1), Gains::default());
        sp.wrench[2] = -100.0;
        assert!(s.clamp(&mut sp, 0.0, &far, 1e-3));
        // From far above, a plunge lands at the top of the approach zone…
        let p = sp.pose.translation.vector;
        assert!(
            (p - Vector3::new(0.5, 0.4, 0.045 - 0.02 * 1e-3)).norm() < 1e-12,
            "{p}"
        );
        assert!((sp.wrench[2] + 30.0).abs() < 1e-12);
        // …then descends at the approach speed, down to press_depth below touching.
        let mut prev = sp;
        for _ in 0..10_000 {
            let mut next = Setpoint::hold(Isometry3::translation(0.5, 0.0, -0.1), Gains::default());
            s.clamp(&mut next, 0.0, &prev, 1e-3);
            assert!(prev.pose.translation.z - next.pose.translation.z <= 0.02 * 1e-3 + 1e-15);
            prev = next;
        }
        assert!((prev.pose.translation.z - (0.025 - 0.01)).abs() < 1e-12);
        let mut ok = Setpoint::hold(Isometry3::translation(0.5, 0.0, 0.3), Gains::default());
        assert!(!s.clamp(&mut ok, 0.0, &far, 1e-3));
        let mut nan = Setpoint::hold(Isometry3::translation(f64::NAN, 0.0, 0.3), Gains::default());
        assert!(s.clamp(&mut nan, 0.0, &far, 1e-3));
        assert!(nan.pose.translation.vector.iter().all(|v| v.is_finite()));
    }

    #[test]
    fn violations_carry_their_stable_codes() {
        let s = safety();
        let inside = Vector3::new(0.5, 0.0, 0.3);
        let still = Vector3::zeros();
        let mut w = Wrench::zeros();
        assert!(s.check(&w, &0.0, &still, &inside).is_ok());
        w[2] = 31.0;
        let e = s.check(&w, &0.0, &still, &inside).unwrap_err();
        assert!(e.to_string().starts_with("force_limit: "), "{e}");
        // 25 N rising at 1000 N/s would reach 35 N within the 10 ms stop time: trip now.
        w[2] = 25.0;
        assert!(s.check(&w, &1000.0, &still, &inside).is_err());
        assert!(s.check(&w, &-1000.0, &still, &inside).is_ok());
        let fast = Vector3::new(0.6, 0.0, 0.0);
        let e = s.check(&Wrench::zeros(), &0.0, &fast, &inside).unwrap_err();
        assert!(e.to_string().starts_with("speed_limit: "), "{e}");
        let out = Vector3::new(0.5, 0.0, 0.9);
        let e = s.check(&Wrench::zeros(), &0.0, &still, &out).unwrap_err();
        assert!(e.to_string().starts_with("workspace_limit: "), "{e}");
    }
}
