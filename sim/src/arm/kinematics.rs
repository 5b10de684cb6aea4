//! Forward kinematics and geometric Jacobians of the arm from its DH table, in f64: link
//! frames, flange and tool-centre-point (TCP) poses in the world, and the Jacobian of any point
//! rigidly attached to a link. Fixed-size, allocation-free: it runs every control step.

use nalgebra::{Isometry3, Point3, SMatrix, Vector3};
use sous_skills::{JointVector, DOF};

use super::panda::ArmModel;

/// Jacobian `[v; ω]` (world frame) of a point, one column per joint.
pub type PointJacobian = SMatrix<f64, 6, DOF>;

/// Where everything is at one joint configuration. World frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ArmFrames {
    /// Poses of the DH frames 1…7 (frame i turns with joint i about its z axis).
    pub links: [Isometry3<f64>; DOF],
    /// Flange pose.
    pub flange: Isometry3<f64>,
    /// Tool centre point pose (the flange pose times the tool's TCP offset).
    pub tcp: Isometry3<f64>,
}

/// The arm's kinematic chain placed in the world: base pose, DH table, flange and TCP.
#[derive(Clone, Debug, PartialEq)]
pub struct Kinematics {
    /// DH table, limits and inertias of the arm.
    pub model: ArmModel,
    /// Pose of the arm base (DH frame 0) in the world.
    pub base: Isometry3<f64>,
    /// TCP in the flange frame.
    pub tcp_in_flange: Isometry3<f64>,
}

impl Kinematics {
    /// The chain of `model` with its base at `base` (world) and the tool's TCP at
    /// `tcp_in_flange` (flange frame).
    pub fn new(model: ArmModel, base: Isometry3<f64>, tcp_in_flange: Isometry3<f64>) -> Self {
        Kinematics {
            model,
            base,
            tcp_in_flange,
        }
    }

    /// Flange in DH frame 7.
    pub fn flange_in_link7(&self) -> Isometry3<f64> {
        Isometry3::translation(0.0, 0.0, self.model.flange_d)
    }

    /// Link, flange and TCP poses at `q`.
    pub fn frames(&self, q: &JointVector) -> ArmFrames {
        let mut links = [Isometry3::identity(); DOF];
        let mut pose = self.base;
        for (i, row) in self.model.dh.iter().enumerate() {
            pose *= row.transform(q[i]);
            links[i] = pose;
        }
        let flange = pose * self.flange_in_link7();
        ArmFrames {
            links,
            flange,
            tcp: flange * self.tcp_in_flange,
        }
    }

    /// Jacobian of `point` (world) rigidly attached to link `link` (0-based: joints 0…link
    /// move it): column j is `[z_j × (p − o_j); z_j]` for j ≤ link and zero after.
    pub fn point_jacobian(frames: &ArmFrames, link: usize, point: &Point3<f64>) -> PointJacobian {
        let mut jac = PointJacobian::zeros();
        for (j, frame) in frames.links.iter().enumerate().take(link + 1) {
            let z = frame.rotation * Vector3::z();
            let lin = z.cross(&(point.coords - frame.translation.vector));
            jac.fixed_view_mut::<3, 1>(0, j).copy_from(&lin);
            jac.fixed_view_mut::<3, 1>(3, j).copy_from(&z);
        }
        jac
    }

    /// Geometric Jacobian of the TCP.
    pub fn tcp_jacobian(frames: &ArmFrames) -> PointJacobian {
        Self::point_jacobian(
            frames,
            DOF - 1,
            &Point3::from(frames.tcp.translation.vector),
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{UnitQuaternion, Vector6};
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    fn kinematics() -> Kinematics {
        Kinematics::new(
            ArmModel::panda(),
            Isometry3::translation(0.1, -0.2, 0.05),
            Isometry3::from_parts(
                Vector3::new(0.0, 0.0, 0.1).into(),
                UnitQuaternion::from_euler_angles(0.0, 0.0, -0.3),
            ),
        )
    }

    pub(crate) fn random_q(rng: &mut ChaCha8Rng, model: &ArmModel) -> JointVector {
        JointVector::from_fn(|i, _| rng.random_range(model.q_min[i]..model.q_max[i]))
    }

    #[test]
    fn home_pose_matches_the_known_panda_flange_position() {
        // q = [0, −π/4, 0, −3π/4, 0, π/2, π/4] is Franka's "ready" pose, where libfranka
        // reports the end effector of the Franka hand (0.1034 m beyond the flange) at about
        // (0.307, 0, 0.487) m, pointing down: the flange is at (0.307, 0, 0.590).
        let k = Kinematics::new(
            ArmModel::panda(),
            Isometry3::identity(),
            Isometry3::identity(),
        );
        let q = JointVector::from([
            0.0,
            -std::f64::consts::FRAC_PI_4,
            0.0,
            -3.0 * std::f64::consts::FRAC_PI_4,
            0.0,
            std::f64::consts::FRAC_PI_2,
            std::f64::consts::FRAC_PI_4,
        ]);
        let f = k.frames(&q);
        let p = f.flange.translation.vector;
        assert!((p - Vector3::new(0.307, 0.0, 0.590)).norm() < 2e-3, "{p}");
        let z = f.flange.rotation * Vector3::z();
        assert!((z - Vector3::new(0.0, 0.0, -1.0)).norm() < 1e-9, "{z}");
    }

    #[test]
    fn tcp_jacobian_matches_finite_differences_over_100_configurations() {
        let k = kinematics();
        let mut rng = ChaCha8Rng::seed_from_u64(3);
        let h = 1e-6;
        let mut worst: f64 = 0.0;
        for _ in 0..100 {
            let q = random_q(&mut rng, &k.model);
            let frames = k.frames(&q);
            let jac = Kinematics::tcp_jacobian(&frames);
            for j in 0..DOF {
                let mut qp = q;
                let mut qm = q;
                qp[j] += h;
                qm[j] -= h;
                let (tp, tm) = (k.frames(&qp).tcp, k.frames(&qm).tcp);
                let v = (tp.translation.vector - tm.translation.vector) / (2.0 * h);
                let w = (tp.rotation * tm.rotation.inverse()).scaled_axis() / (2.0 * h);
                let fd = Vector6::new(v.x, v.y, v.z, w.x, w.y, w.z);
                worst = worst.max((fd - jac.column(j)).amax());
            }
        }
        assert!(worst < 1e-6, "max |J − J_fd| = {worst:e}");
    }
}
