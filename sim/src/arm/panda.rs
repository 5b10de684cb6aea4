//! The Franka Emika Panda as data: modified (Craig) DH table, joint limits and link inertias,
//! each number with its source. Everything else (kinematics, the Rapier multibody) is built
//! from this table, so one change here changes the whole arm consistently.

use nalgebra::{Isometry3, Matrix3, Vector3};
use sous_skills::{JointVector, DOF};

/// One row of a modified (Craig) DH table: frame i is frame i−1 rotated by α about x,
/// shifted by a along x, rotated by θ = q_i about the new z and shifted by d along it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DhRow {
    /// a_{i−1}, m.
    pub a: f64,
    /// d_i, m.
    pub d: f64,
    /// α_{i−1}, rad.
    pub alpha: f64,
}

impl DhRow {
    /// Pose of frame i in frame i−1 at joint angle `q`.
    pub fn transform(&self, q: f64) -> Isometry3<f64> {
        let (sa, ca) = self.alpha.sin_cos();
        let (sq, cq) = q.sin_cos();
        // Rx(α)·Tx(a)·Rz(q)·Tz(d), multiplied out.
        let r = Matrix3::new(cq, -sq, 0.0, sq * ca, cq * ca, -sa, sq * sa, cq * sa, ca);
        let t = Vector3::new(self.a, -sa * self.d, ca * self.d);
        let rot = nalgebra::Rotation3::from_matrix_unchecked(r);
        Isometry3::from_parts(
            t.into(),
            nalgebra::UnitQuaternion::from_rotation_matrix(&rot),
        )
    }
}

/// Mass, centre of mass and inertia tensor (about the centre of mass) of one rigid body, in
/// its own frame. kg, m, kg·m².
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LinkInertia {
    /// Mass, kg.
    pub mass: f64,
    /// Centre of mass in the body frame, m.
    pub com: Vector3<f64>,
    /// Inertia tensor about the centre of mass, body-frame axes, kg·m².
    pub inertia: Matrix3<f64>,
}

impl LinkInertia {
    /// From MuJoCo's `fullinertia` order (ixx iyy izz ixy ixz iyz).
    fn mujoco(mass: f64, com: [f64; 3], i: [f64; 6]) -> Self {
        LinkInertia {
            mass,
            com: Vector3::from(com),
            inertia: Matrix3::new(i[0], i[3], i[4], i[3], i[1], i[5], i[4], i[5], i[2]),
        }
    }

    /// Two bodies rigidly joined, both described in this frame (parallel-axis theorem).
    pub fn combined(&self, other: &LinkInertia) -> LinkInertia {
        let mass = self.mass + other.mass;
        if mass <= 0.0 {
            return *self;
        }
        let com = (self.com * self.mass + other.com * other.mass) / mass;
        let shift = |b: &LinkInertia| {
            let r = b.com - com;
            b.inertia + (Matrix3::identity() * r.norm_squared() - r * r.transpose()) * b.mass
        };
        LinkInertia {
            mass,
            com,
            inertia: shift(self) + shift(other),
        }
    }
}

/// A serial 7-DoF arm: kinematics, limits and inertias.
#[derive(Clone, Debug, PartialEq)]
pub struct ArmModel {
    /// Rows for joints 1…7.
    pub dh: [DhRow; DOF],
    /// Flange offset along z of frame 7, m.
    pub flange_d: f64,
    /// Lower joint position limits, rad.
    pub q_min: JointVector,
    /// Upper joint position limits, rad.
    pub q_max: JointVector,
    /// Joint velocity limits, rad/s.
    pub dq_max: JointVector,
    /// Joint torque limits, N·m.
    pub tau_max: JointVector,
    /// Torque rate limit, N·m/s.
    pub dtau_max: f64,
    /// Link 1…7 inertias in their DH frames.
    pub links: [LinkInertia; DOF],
    /// Rotor inertia added to each joint, kg·m².
    pub armature: f64,
    /// Viscous joint friction, N·m·s/rad.
    pub joint_damping: f64,
}

impl ArmModel {
    /// The Panda (figures and sources in docs/references.md).
    pub fn panda() -> Self {
        use std::f64::consts::FRAC_PI_2;
        let row = |a, d, alpha| DhRow { a, d, alpha };
        ArmModel {
            // Franka docs, dh-parameters.csv (modified DH).
            dh: [
                row(0.0, 0.333, 0.0),
                row(0.0, 0.0, -FRAC_PI_2),
                row(0.0, 0.316, FRAC_PI_2),
                row(0.0825, 0.0, FRAC_PI_2),
                row(-0.0825, 0.384, -FRAC_PI_2),
                row(0.0, 0.0, FRAC_PI_2),
                row(0.088, 0.0, FRAC_PI_2),
            ],
            // Franka docs: flange d = 0.107 m.
            flange_d: 0.107,
            // Franka docs, control-parameters-joint-panda.csv.
            q_min: JointVector::from([
                -2.8973, -1.7628, -2.8973, -3.0718, -2.8973, -0.0175, -2.8973,
            ]),
            q_max: JointVector::from([2.8973, 1.7628, 2.8973, -0.0698, 2.8973, 3.7525, 2.8973]),
            dq_max: JointVector::from([2.175, 2.175, 2.175, 2.175, 2.61, 2.61, 2.61]),
            tau_max: JointVector::from([87.0, 87.0, 87.0, 87.0, 12.0, 12.0, 12.0]),
            dtau_max: 1000.0,
            // MuJoCo Menagerie panda.xml (masses as docs/references.md cites; centres of mass and
            // inertias from the same file, origin unverified). Its body frames are the DH
            // frames, so these are in DH link frames.
            links: [
                LinkInertia::mujoco(
                    4.970684,
                    [0.003875, 0.002081, -0.04762],
                    [0.70337, 0.70661, 0.009117, -0.000139, 0.006772, 0.019169],
                ),
                LinkInertia::mujoco(
                    0.646926,
                    [-0.003141, -0.02872, 0.003495],
                    [0.007962, 0.02811, 0.025995, -0.003925, 0.010254, 0.000704],
                ),
                LinkInertia::mujoco(
                    3.228604,
                    [0.027518, 0.039252, -0.066502],
                    [0.037242, 0.036155, 0.01083, -0.004761, -0.011396, -0.012805],
                ),
                LinkInertia::mujoco(
                    3.587895,
                    [-0.05317, 0.104419, 0.027454],
                    [0.025853, 0.019552, 0.028323, 0.007796, -0.001332, 0.008641],
                ),
                LinkInertia::mujoco(
                    1.225946,
                    [-0.011953, 0.041065, -0.038437],
                    [0.035549, 0.029474, 0.008627, -0.002117, -0.004037, 0.000229],
                ),
                LinkInertia::mujoco(
                    1.666555,
                    [0.060149, -0.014117, -0.010517],
                    [0.001964, 0.004354, 0.005433, 0.000109, -0.001158, 0.000341],
                ),
                LinkInertia::mujoco(
                    0.735522,
                    [0.010517, -0.004252, 0.061597],
                    [
                        0.012516, 0.010027, 0.004815, -0.000428, -0.001196, -0.000741,
                    ],
                ),
            ],
            // Menagerie: joint armature 0.1 kg·m² and damping 1 N·m·s/rad (docs/references.md).
            armature: 0.1,
            joint_damping: 1.0,
        }
    }

    /// Torque limit per control step of `dt` seconds, N·m (1 N·m at 1 kHz for the Panda).
    pub fn torque_step(&self, dt: f64) -> f64 {
        self.dtau_max * dt
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn dh_transform_matches_the_product_of_elementary_motions() {
        let row = DhRow {
            a: 0.0825,
            d: 0.316,
            alpha: 0.7,
        };
        let q = -1.1;
        let expect = Isometry3::rotation(Vector3::x() * row.alpha)
            * Isometry3::translation(row.a, 0.0, 0.0)
            * Isometry3::rotation(Vector3::z() * q)
            * Isometry3::translation(0.0, 0.0, row.d);
        let got = row.transform(q);
        assert!((got.to_homogeneous() - expect.to_homogeneous()).norm() < 1e-12);
    }

    #[test]
    fn combined_inertia_obeys_parallel_axes() {
        let point = |m, x: f64| LinkInertia {
            mass: m,
            com: Vector3::new(x, 0.0, 0.0),
            inertia: Matrix3::zeros(),
        };
        let c = point(1.0, -1.0).combined(&point(1.0, 1.0));
        assert_eq!(c.mass, 2.0);
        assert!(c.com.norm() < 1e-15);
        // Two unit masses 1 m from the axis: I_yy = I_zz = 2, I_xx = 0.
        assert!((c.inertia - Matrix3::from_diagonal(&Vector3::new(0.0, 2.0, 2.0))).norm() < 1e-12);
    }
}
