//! Cartesian impedance control in the style of franka_ros' `cartesian_impedance_example_
//! controller` (docs/references.md): τ = Jᵀ(−K e − D (ẋ − ẋ_d) + f_ff) + nullspace posture + g(q),
//! saturated in rate (1 N·m per 1 ms step) and in magnitude (the joints' torque limits).
//! Like franka_ros it uses no mass matrix (D = 2ζ√K per axis assumes unit mass; the arm's
//! own inertia sets the real damping ratio). Unlike franka_ros it adds no Coriolis
//! compensation: the robot model offers none, and at kitchen-skill speeds (≤ 0.5 m/s) the
//! term is small next to the damping.

use nalgebra::{Isometry3, Matrix6, Matrix6x1, SMatrix, UnitQuaternion, Vector3, Vector6};

use crate::motion::Setpoint;
use crate::robot::{JointVector, DOF};

/// Geometric Jacobian of the TCP: rows `[v; ω]` in the world frame, one column per joint.
pub type TcpJacobian = SMatrix<f64, 6, DOF>;

/// What the control law needs to know about the arm at one control step. World frame.
#[derive(Clone, Copy, Debug)]
pub struct ArmMeasurement {
    /// Joint positions, rad.
    pub q: JointVector,
    /// Joint velocities, rad/s.
    pub dq: JointVector,
    /// TCP pose at `q`, world frame (m).
    pub tcp: Isometry3<f64>,
    /// TCP Jacobian at `q` (rows `[v; ω]`, world frame).
    pub jacobian: TcpJacobian,
    /// Joint torques that hold the arm (with its tool) against gravity at `q`, N·m.
    pub gravity: JointVector,
}

/// Actuator limits the controller saturates its output to.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TorqueLimits {
    /// |τ_i| ≤ max_i, N·m.
    pub max: JointVector,
    /// |τ_i(k) − τ_i(k−1)| ≤ max_step per control step, N·m (franka_ros: 1 N·m per 1 ms).
    pub max_step: f64,
}

/// The pose error `e = [p − p_d; θ·u]` where θ·u is the axis-angle of `q·q_d⁻¹` (world frame),
/// taken the short way round (the quaternion sign fix of franka_ros). Metres and radians.
pub fn pose_error(pose: &Isometry3<f64>, desired: &Isometry3<f64>) -> Vector6<f64> {
    let dp = pose.translation.vector - desired.translation.vector;
    let rot = rotation_vector(&(pose.rotation * desired.rotation.inverse()));
    Vector6::new(dp.x, dp.y, dp.z, rot.x, rot.y, rot.z)
}

/// Axis-angle vector of a rotation with angle in [0, π]: q and −q are the same rotation, the
/// sign with w ≥ 0 gives the shorter way.
fn rotation_vector(q: &UnitQuaternion<f64>) -> Vector3<f64> {
    let (w, v) = if q.w < 0.0 {
        (-q.w, -q.imag())
    } else {
        (q.w, q.imag())
    };
    let s = v.norm();
    if s < 1e-12 {
        // Small-angle limit of 2·atan2(s, w)/s.
        return v * 2.0;
    }
    v * (2.0 * s.atan2(w) / s)
}

/// A Cartesian impedance controller. The gains come with each setpoint; what stays fixed
/// across skills (limits, posture, pseudo-inverse damping) lives here.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CartesianImpedance {
    /// Torque magnitude and rate limits the output is saturated to.
    pub limits: TorqueLimits,
    /// Joint posture the nullspace task pulls towards, rad.
    pub posture: JointVector,
    /// Damping λ of the pseudo-inverse `J^{T+} = (J Jᵀ + λ² I)⁻¹ J` used by the nullspace
    /// projector. Small λ keeps the projector close to exact (posture torques then leak little
    /// into the task); λ > 0 keeps it bounded near singularities.
    pub pinv_damping: f64,
}

impl CartesianImpedance {
    /// The task wrench `F = −K e − D (ẋ − ẋ_d) + f_ff` the robot exerts at the TCP (world,
    /// N and N·m), with `D = 2ζ√K` per axis.
    pub fn task_wrench(&self, arm: &ArmMeasurement, sp: &Setpoint) -> Vector6<f64> {
        let e = pose_error(&arm.tcp, &sp.pose);
        let twist = arm.jacobian * arm.dq;
        let de = twist - sp.twist;
        let g = &sp.gains;
        let mut f = sp.wrench;
        for i in 0..3 {
            let kt = g.translational[i].max(0.0);
            let kr = g.rotational[i].max(0.0);
            f[i] += -kt * e[i] - 2.0 * g.damping_ratio * kt.sqrt() * de[i];
            f[i + 3] += -kr * e[i + 3] - 2.0 * g.damping_ratio * kr.sqrt() * de[i + 3];
        }
        f
    }

    /// Joint torques for the task wrench `wrench` plus the nullspace posture task with
    /// stiffness `nullspace` (N·m/rad, damping 2√k) and gravity compensation, saturated
    /// against `previous` (the torques of the last step) and the torque limits.
    pub fn torques_for_wrench(
        &self,
        arm: &ArmMeasurement,
        wrench: &Vector6<f64>,
        nullspace: f64,
        previous: &JointVector,
    ) -> JointVector {
        let j = &arm.jacobian;
        let tau_task = j.transpose() * wrench;

        let kn = nullspace.max(0.0);
        let posture = (self.posture - arm.q) * kn - arm.dq * (2.0 * kn.sqrt());
        let jjt = j * j.transpose() + Matrix6::identity() * (self.pinv_damping * self.pinv_damping);
        let tau_null = match jjt.cholesky() {
            Some(chol) => {
                // (I − Jᵀ J^{T+}) τ₀ with J^{T+} = (J Jᵀ + λ²I)⁻¹ J.
                let jt_pinv_tau: Matrix6x1<f64> = chol.solve(&(j * posture));
                posture - j.transpose() * jt_pinv_tau
            }
            // J Jᵀ + λ²I is positive definite for λ > 0; with λ = 0 at a singularity drop
            // the posture task rather than inject torques into the task space.
            None => JointVector::zeros(),
        };

        let command = tau_task + tau_null + arm.gravity;
        self.saturate(&command, previous)
    }

    /// Joint torques that track `sp`: the task wrench of [`Self::task_wrench`] mapped through
    /// Jᵀ, plus nullspace posture and gravity, saturated.
    pub fn torques(
        &self,
        arm: &ArmMeasurement,
        sp: &Setpoint,
        previous: &JointVector,
    ) -> JointVector {
        let f = self.task_wrench(arm, sp);
        self.torques_for_wrench(arm, &f, sp.gains.nullspace, previous)
    }

    /// Rate limit first, then magnitude: the result is always within the torque limits.
    pub fn saturate(&self, command: &JointVector, previous: &JointVector) -> JointVector {
        let step = self.limits.max_step.max(0.0);
        JointVector::from_fn(|i, _| {
            let rate_limited = previous[i] + (command[i] - previous[i]).clamp(-step, step);
            let max = self.limits.max[i].abs();
            rate_limited.clamp(-max, max)
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::motion::Gains;
    use nalgebra::{Translation3, Vector3};

    fn unlimited() -> CartesianImpedance {
        CartesianImpedance {
            limits: TorqueLimits {
                max: JointVector::repeat(1e9),
                max_step: 1e9,
            },
            posture: JointVector::zeros(),
            pinv_damping: 0.0,
        }
    }

    #[test]
    fn pose_error_takes_the_short_way_for_either_quaternion_sign() {
        let desired = Isometry3::identity();
        let rot = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), 0.3);
        // The same rotation written with the opposite quaternion sign.
        let flipped = UnitQuaternion::new_unchecked(-rot.into_inner());
        let pose_a = Isometry3::from_parts(Translation3::new(0.1, -0.2, 0.3), rot);
        let pose_b = Isometry3::from_parts(Translation3::new(0.1, -0.2, 0.3), flipped);
        let ea = pose_error(&pose_a, &desired);
        let eb = pose_error(&pose_b, &desired);
        assert!((ea - eb).norm() < 1e-12);
        assert!((ea[5] - 0.3).abs() < 1e-12, "{ea}");
        assert!((ea[0] - 0.1).abs() < 1e-12 && (ea[1] + 0.2).abs() < 1e-12);
        // A rotation of 350° about z is −10° the short way.
        let long = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), 350f64.to_radians());
        let e = pose_error(
            &Isometry3::from_parts(Translation3::identity(), long),
            &desired,
        );
        assert!((e[5] + 10f64.to_radians()).abs() < 1e-9, "{e}");
    }

    #[test]
    fn task_wrench_is_spring_damper_plus_feed_forward() {
        let mut jac = TcpJacobian::zeros();
        jac[(0, 0)] = 1.0; // joint 0 moves the TCP along x at 1 m/s per rad/s
        let mut dq = JointVector::zeros();
        dq[0] = 0.5;
        let arm = ArmMeasurement {
            q: JointVector::zeros(),
            dq,
            tcp: Isometry3::translation(0.01, 0.0, 0.0),
            jacobian: jac,
            gravity: JointVector::zeros(),
        };
        let gains = Gains {
            translational: Vector3::new(400.0, 100.0, 900.0),
            rotational: Vector3::repeat(10.0),
            damping_ratio: 0.7,
            nullspace: 0.0,
        };
        let mut sp = Setpoint::hold(Isometry3::identity(), gains);
        sp.wrench[2] = -10.0;
        let f = unlimited().task_wrench(&arm, &sp);
        let expect_x = -400.0 * 0.01 - 2.0 * 0.7 * 20.0 * 0.5;
        assert!((f[0] - expect_x).abs() < 1e-12, "{f}");
        assert!((f[2] + 10.0).abs() < 1e-12);
        let tau = unlimited().torques(&arm, &sp, &JointVector::zeros());
        assert!((tau[0] - expect_x).abs() < 1e-12);
    }

    #[test]
    fn saturation_limits_rate_then_magnitude() {
        let mut c = unlimited();
        c.limits = TorqueLimits {
            max: JointVector::repeat(12.0),
            max_step: 1.0,
        };
        let prev = JointVector::repeat(11.5);
        let cmd = JointVector::from_fn(|i, _| if i % 2 == 0 { 100.0 } else { -100.0 });
        let out = c.saturate(&cmd, &prev);
        for i in 0..DOF {
            let expect = if i % 2 == 0 { 12.0 } else { 10.5 };
            assert!((out[i] - expect).abs() < 1e-12, "joint {i}: {}", out[i]);
        }
    }

    #[test]
    fn nullspace_torques_do_not_move_the_tcp() {
        // A redundant Jacobian (6×7, full row rank): the exact projector must give J M⁻¹ τ
        // = 0 only for M = I, i.e. J τ_null = 0 with λ = 0.
        let jac = TcpJacobian::from_fn(|r, c| {
            ((r * 7 + c) as f64 * 0.37).sin() + if r == c { 2.0 } else { 0.0 }
        });
        let arm = ArmMeasurement {
            q: JointVector::from_fn(|i, _| 0.1 * i as f64),
            dq: JointVector::zeros(),
            tcp: Isometry3::identity(),
            jacobian: jac,
            gravity: JointVector::zeros(),
        };
        let tau =
            unlimited().torques_for_wrench(&arm, &Vector6::zeros(), 10.0, &JointVector::zeros());
        assert!(tau.norm() > 1e-3, "posture task produced no torque");
        assert!(
            (jac * tau).norm() < 1e-9,
            "nullspace torque leaks: {}",
            (jac * tau).norm()
        );
    }
}
