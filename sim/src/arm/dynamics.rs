//! Gravity torques of the arm and its tool, from the link masses and centres of mass
//! (g(q) = −Σ J_v,iᵀ(c_i)·m_i·g): what the controller adds so the arm floats in place.

use nalgebra::{Point3, Vector3};
use sous_skills::{JointVector, DOF};

use super::kinematics::ArmFrames;
use super::panda::LinkInertia;

/// Mass distribution of the moving links, each in its DH frame (the tool's mass merged into
/// link 7).
#[derive(Clone, Debug, PartialEq)]
pub struct ArmInertia {
    /// Links 1…7, each in its own DH frame.
    pub links: [LinkInertia; DOF],
}

impl ArmInertia {
    /// Joint torques that hold the arm still under the gravity acceleration `gravity`
    /// (world, m/s²). O(n): τ_j = z_j · Σ_{i≥j} (c_i − o_j) × (−m_i g).
    pub fn gravity_torques(&self, frames: &ArmFrames, gravity: &Vector3<f64>) -> JointVector {
        let mut tau = JointVector::zeros();
        // Running sums over the links beyond joint j: mass and mass-weighted centre.
        let mut mass = 0.0;
        let mut moment = Vector3::zeros();
        for j in (0..DOF).rev() {
            let link = &self.links[j];
            let c = frames.links[j] * Point3::from(link.com);
            mass += link.mass;
            moment += c.coords * link.mass;
            let o = frames.links[j].translation.vector;
            let z = frames.links[j].rotation * Vector3::z();
            tau[j] = z.dot(&(moment - o * mass).cross(&(-gravity)));
        }
        tau
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::arm::kinematics::Kinematics;
    use crate::arm::panda::ArmModel;
    use nalgebra::Isometry3;

    #[test]
    fn gravity_torques_equal_the_sum_of_com_jacobian_transposes() {
        let model = ArmModel::panda();
        let k = Kinematics::new(
            model.clone(),
            Isometry3::translation(0.0, 0.0, 0.1),
            Isometry3::identity(),
        );
        let inertia = ArmInertia { links: model.links };
        let g = Vector3::new(0.0, 0.0, -9.81);
        let q = JointVector::from([0.3, -0.5, 0.2, -2.0, 0.4, 1.6, -0.7]);
        let frames = k.frames(&q);
        let fast = inertia.gravity_torques(&frames, &g);
        let mut slow = JointVector::zeros();
        for (i, link) in model.links.iter().enumerate() {
            let c = frames.links[i] * Point3::from(link.com);
            let jac = Kinematics::point_jacobian(&frames, i, &c);
            slow -= jac.fixed_rows::<3>(0).transpose() * (g * link.mass);
        }
        assert!((fast - slow).amax() < 1e-12, "{fast} vs {slow}");
        // Joint 1 turns about the vertical: gravity never loads it.
        assert!(fast[0].abs() < 1e-12);
    }
}
