//! Hybrid force/position control along one world axis (seed 003 §3.3: F_z regulated, x–y
//! tracked): on that axis the stiffness is dropped and the feed-forward force is a PI law on
//! the force error with velocity damping; the other axes keep the impedance pose task.

use crate::motion::Setpoint;
use crate::robot::RobotState;

/// The world axis whose force is regulated.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum HybridAxis {
    /// World x.
    X,
    /// World y.
    Y,
    /// World z (seed 003: the rolling pin's pressing force).
    Z,
}

impl HybridAxis {
    fn index(self) -> usize {
        match self {
            HybridAxis::X => 0,
            HybridAxis::Y => 1,
            HybridAxis::Z => 2,
        }
    }
}

/// Force regulation along `axis`: f_cmd = f_d + k_p (f_d − f_r) + k_i ∫(f_d − f_r) dt − d v,
/// where f_d is the force the tool should exert on the environment along the axis (N, signed:
/// pressing down on a table is f_d < 0 along z) and f_r = −(measured wrench) along the axis.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct HybridForcePosition {
    /// The world axis whose force is regulated; the other two keep the impedance pose task.
    pub axis: HybridAxis,
    /// Proportional gain on the force error (dimensionless).
    pub proportional: f64,
    /// Integral gain on the force error, 1/s.
    pub integral: f64,
    /// Velocity damping along the axis, N·s/m (replaces the impedance damping there).
    pub damping: f64,
    /// Bound on |integral term|, N (anti-windup).
    pub integral_limit: f64,
}

/// Integral of the force error, N·s.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct HybridState {
    /// ∫(f_d − f_r) dt so far, N·s.
    pub integral: f64,
}

impl HybridForcePosition {
    /// The setpoint for the impedance loop: stiffness zero along the axis and a feed-forward
    /// force there that regulates the contact force to `desired`.
    pub fn filter(
        &self,
        state: &mut HybridState,
        sp: &Setpoint,
        desired: f64,
        measured: &RobotState,
        dt: f64,
    ) -> Setpoint {
        let i = self.axis.index();
        let exerted = -measured.wrench[i];
        let error = desired - exerted;
        if self.integral != 0.0 {
            let limit = self.integral_limit.abs() / self.integral.abs();
            state.integral = (state.integral + error * dt).clamp(-limit, limit);
        }
        let mut out = *sp;
        out.gains.translational[i] = 0.0;
        out.wrench[i] = desired + self.proportional * error + self.integral * state.integral
            - self.damping * measured.tcp_twist[i];
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::motion::Gains;
    use crate::robot::JointVector;
    use nalgebra::{Isometry3, Vector6};

    fn state_with(force_z: f64, vz: f64) -> RobotState {
        let mut wrench = Vector6::zeros();
        wrench[2] = force_z;
        let mut twist = Vector6::zeros();
        twist[2] = vz;
        RobotState {
            time: 0.0,
            q: JointVector::zeros(),
            dq: JointVector::zeros(),
            tcp: Isometry3::identity(),
            tcp_twist: twist,
            wrench,
        }
    }

    #[test]
    fn regulates_force_on_its_axis_and_keeps_pose_on_the_others() {
        let h = HybridForcePosition {
            axis: HybridAxis::Z,
            proportional: 0.5,
            integral: 10.0,
            damping: 30.0,
            integral_limit: 20.0,
        };
        let mut s = HybridState::default();
        let sp = Setpoint::hold(Isometry3::translation(0.4, 0.0, 0.1), Gains::default());
        // Pressing down with 10 N desired; the table pushes back 8 N, the tool moves down.
        let out = h.filter(&mut s, &sp, -10.0, &state_with(8.0, -0.01), 1e-3);
        assert_eq!(out.gains.translational.z, 0.0);
        assert_eq!(out.gains.translational.x, sp.gains.translational.x);
        let error = -10.0 - (-8.0);
        let expect = -10.0 + 0.5 * error + 10.0 * (error * 1e-3) + 30.0 * 0.01;
        assert!((out.wrench.z - expect).abs() < 1e-12, "{}", out.wrench.z);
        assert_eq!(out.pose, sp.pose);
        // Anti-windup: the integral term never exceeds its bound.
        for _ in 0..100_000 {
            h.filter(&mut s, &sp, -10.0, &state_with(0.0, 0.0), 1e-3);
        }
        assert!((h.integral * s.integral).abs() <= 20.0 + 1e-9);
    }
}
