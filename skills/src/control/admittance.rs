//! Admittance control, seed 000 eq. 4: M_d(p̈_d − p̈) + D_d(ṗ_d − ṗ) + K_d(p_d − p) = f_d − f_e.
//! It turns the force error into an offset of the reference the impedance loop tracks, so the
//! tool yields to contact like a mass-spring-damper (per world axis, translation only).

use nalgebra::Vector3;

use crate::motion::Setpoint;

/// Desired translational dynamics per world axis: inertia (kg), damping (N·s/m), stiffness
/// (N/m). Seed 000 uses M_d = 1, K_d = 5000, D_d = 2√(M_d K_d).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Admittance {
    /// Desired inertia M_d per world axis, kg (≤ 0: massless, quasi-static K e = f_d − f_e).
    pub mass: Vector3<f64>,
    /// Desired damping D_d per world axis, N·s/m.
    pub damping: Vector3<f64>,
    /// Desired stiffness K_d per world axis, N/m.
    pub stiffness: Vector3<f64>,
}

/// The admittance's internal state: e = p_d − p (the reference offset, m) and its rate (m/s).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct AdmittanceState {
    /// e = p_d − p, the offset added to the tracked reference, world frame, m.
    pub offset: Vector3<f64>,
    /// ė, m/s.
    pub rate: Vector3<f64>,
}

impl Admittance {
    /// Critically damped admittance, D = 2√(M K) per axis.
    pub fn critically_damped(mass: Vector3<f64>, stiffness: Vector3<f64>) -> Self {
        let damping = Vector3::from_fn(|i, _| 2.0 * (mass[i] * stiffness[i]).max(0.0).sqrt());
        Admittance {
            mass,
            damping,
            stiffness,
        }
    }

    /// Seed 000's parameters: M_d = 1 kg, K_d = 5000 N/m, critically damped.
    pub fn seed000() -> Self {
        Self::critically_damped(Vector3::repeat(1.0), Vector3::repeat(5000.0))
    }

    /// Integrates eq. 4 over `dt` (semi-implicit Euler) and returns the new offset e.
    /// `desired` (f_d) and `measured` (f_e) are forces the environment exerts on the tool,
    /// world frame, N: the convention of `RobotState::wrench`, under which eq. 4 moves the
    /// reference away from a surface that pushes harder than desired.
    pub fn step(
        &self,
        state: &mut AdmittanceState,
        desired: &Vector3<f64>,
        measured: &Vector3<f64>,
        dt: f64,
    ) -> Vector3<f64> {
        for i in 0..3 {
            let m = self.mass[i];
            if m <= 0.0 {
                // Massless: quasi-static K e = f_d − f_e (or no offset without stiffness).
                state.rate[i] = 0.0;
                state.offset[i] = if self.stiffness[i] > 0.0 {
                    (desired[i] - measured[i]) / self.stiffness[i]
                } else {
                    0.0
                };
                continue;
            }
            let acc = (desired[i]
                - measured[i]
                - self.damping[i] * state.rate[i]
                - self.stiffness[i] * state.offset[i])
                / m;
            state.rate[i] += acc * dt;
            state.offset[i] += state.rate[i] * dt;
        }
        state.offset
    }

    /// The setpoint the impedance loop tracks: `sp` with its position moved to p = p_d − e,
    /// after one admittance step. Feed-forward wrench and gains pass through unchanged.
    pub fn filter(
        &self,
        state: &mut AdmittanceState,
        sp: &Setpoint,
        desired: &Vector3<f64>,
        measured: &Vector3<f64>,
        dt: f64,
    ) -> Setpoint {
        let e = self.step(state, desired, measured, dt);
        let mut out = *sp;
        out.pose.translation.vector -= e;
        for i in 0..3 {
            out.twist[i] -= state.rate[i];
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn steady_offset_is_force_error_over_stiffness() {
        let a = Admittance::seed000();
        let mut s = AdmittanceState::default();
        let desired = Vector3::new(0.0, 0.0, 10.0);
        let measured = Vector3::new(0.0, 0.0, 25.0);
        for _ in 0..2000 {
            a.step(&mut s, &desired, &measured, 1e-3);
        }
        // 15 N too much push from the surface: the reference backs off 15/5000 = 3 mm.
        assert!(
            (s.offset.z - (-15.0 / 5000.0)).abs() < 1e-7,
            "{}",
            s.offset.z
        );
        assert!(s.offset.x.abs() < 1e-15);
    }

    #[test]
    fn critically_damped_step_does_not_overshoot() {
        let a = Admittance::seed000();
        let mut s = AdmittanceState::default();
        let target = 1.0 / 5000.0;
        let mut max: f64 = 0.0;
        for _ in 0..1000 {
            a.step(
                &mut s,
                &Vector3::new(1.0, 0.0, 0.0),
                &Vector3::zeros(),
                1e-3,
            );
            max = max.max(s.offset.x);
        }
        assert!(max <= target * 1.01, "overshoot {max} vs {target}");
        assert!((s.offset.x - target).abs() < target * 1e-3);
    }
}
