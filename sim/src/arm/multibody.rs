//! The arm as a Rapier reduced-coordinate multibody, built from the same DH table and
//! inertias as the kinematics: a fixed root at the base, one revolute joint per DH row, self
//! contacts off. Joint torques enter as equal and opposite body torques on child and parent.

// Rapier 0.36 speaks glam (its `math::Vector`, `Rotation` and `Matrix` are glam's `DVec3`,
// `DQuat` and `DMat3`); the arm's own maths is nalgebra, converted here at the boundary.
use glam::{DMat3, DQuat, DVec3};
use nalgebra::{Isometry3, Quaternion, Translation3, UnitQuaternion, Vector3};
use rapier3d::dynamics::{
    GenericJointBuilder, JointAxesMask, JointAxis, MassProperties, MultibodyJointHandle,
    RigidBodyBuilder, RigidBodyHandle,
};
use rapier3d::math::Pose;
use rapier3d::pipeline::PhysicsWorld;
use sous_skills::{JointVector, DOF};

use super::kinematics::{Kinematics, PointJacobian};
use super::panda::LinkInertia;

/// World pose (nalgebra) → Rapier pose (glam).
pub fn to_pose(iso: &Isometry3<f64>) -> Pose {
    let t = iso.translation.vector;
    let q = iso.rotation.quaternion();
    Pose::from_parts(
        DVec3::new(t.x, t.y, t.z),
        DQuat::from_xyzw(q.i, q.j, q.k, q.w),
    )
}

/// Rapier pose (glam) → nalgebra isometry.
pub fn from_pose(pose: &Pose) -> Isometry3<f64> {
    let t = pose.translation;
    let r = pose.rotation;
    Isometry3::from_parts(
        Translation3::new(t.x, t.y, t.z),
        UnitQuaternion::new_normalize(Quaternion::new(r.w, r.x, r.y, r.z)),
    )
}

/// nalgebra vector → Rapier vector (glam).
pub fn to_vector(v: &Vector3<f64>) -> DVec3 {
    DVec3::new(v.x, v.y, v.z)
}

/// Rapier vector (glam) → nalgebra vector.
pub fn from_vector(v: DVec3) -> Vector3<f64> {
    Vector3::new(v.x, v.y, v.z)
}

fn mass_properties(inertia: &LinkInertia) -> MassProperties {
    let i = &inertia.inertia;
    let m = DMat3::from_cols_array(&[
        i[(0, 0)],
        i[(1, 0)],
        i[(2, 0)],
        i[(0, 1)],
        i[(1, 1)],
        i[(2, 1)],
        i[(0, 2)],
        i[(1, 2)],
        i[(2, 2)],
    ]);
    MassProperties::with_inertia_matrix(to_vector(&inertia.com), inertia.mass, m)
}

/// A joint's limit constraint is switched on this close to the limit (rad), and further out
/// by ten control steps of the joint's speed. Rapier builds and solves a limit constraint
/// every step while it is on (an LU solve against the mass matrix each), yet inside the range
/// it can apply no impulse: switched off there, the dynamics are the same.
const LIMIT_WATCH: f64 = 0.1;
const LIMIT_WATCH_STEPS: f64 = 10.0;

/// Handles of the arm inside a [`PhysicsWorld`].
#[derive(Clone, Debug)]
pub struct ArmMultibody {
    /// The fixed base (DH frame 0).
    pub root: RigidBodyHandle,
    /// Bodies of links 1…7, each with its DH frame as body frame.
    pub links: [RigidBodyHandle; DOF],
    /// Revolute joints 1…7 (joint i moves link i about the z axis of DH frame i − 1).
    pub joints: [MultibodyJointHandle; DOF],
    /// Joint limits (rad), the model's.
    limits: [[f64; 2]; DOF],
}

/// Why the multibody could not be built.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("arm multibody: {0}")]
pub struct MultibodyError(pub String);

impl ArmMultibody {
    /// Inserts the arm at configuration `q0`. `inertias` are links 1…7 in their DH frames
    /// (link 7 with the tool merged in).
    pub fn insert(
        world: &mut PhysicsWorld,
        kinematics: &Kinematics,
        inertias: &[LinkInertia; DOF],
        q0: &JointVector,
    ) -> Result<Self, MultibodyError> {
        let model = &kinematics.model;
        let frames = kinematics.frames(q0);
        let root = world
            .bodies
            .insert(RigidBodyBuilder::fixed().pose(to_pose(&kinematics.base)));
        // The joint's free axis is x of its joint frames; x_to_z turns it onto the DH z axis.
        let x_to_z = Isometry3::rotation(Vector3::y() * -std::f64::consts::FRAC_PI_2);
        let mut links = [root; DOF];
        let mut joints = Vec::with_capacity(DOF);
        let mut parent = root;
        for i in 0..DOF {
            let body = RigidBodyBuilder::dynamic()
                .pose(to_pose(&frames.links[i]))
                .additional_mass_properties(mass_properties(&inertias[i]))
                // Rapier's default damping would add forces the controller does not know.
                .linear_damping(0.0)
                .angular_damping(0.0)
                .can_sleep(false)
                .build();
            let child = world.bodies.insert(body);
            let frame1 = model.dh[i].transform(0.0) * x_to_z;
            let joint = GenericJointBuilder::new(JointAxesMask::LOCKED_REVOLUTE_AXES)
                .local_frame1(to_pose(&frame1))
                .local_frame2(to_pose(&x_to_z))
                .limits(JointAxis::AngX, [model.q_min[i], model.q_max[i]])
                .build();
            let handle = world
                .multibody_joints
                .insert(parent, child, joint, true)
                .ok_or_else(|| MultibodyError(format!("joint {} was refused", i + 1)))?;
            joints.push(handle);
            links[i] = child;
            parent = child;
        }
        let joints: [MultibodyJointHandle; DOF] = joints
            .try_into()
            .map_err(|_| MultibodyError("wrong joint count".into()))?;
        let arm = ArmMultibody {
            root,
            links,
            joints,
            limits: std::array::from_fn(|i| [model.q_min[i], model.q_max[i]]),
        };
        let (mb, _) = world
            .multibody_joints
            .get_mut(joints[0])
            .ok_or_else(|| MultibodyError("no multibody".into()))?;
        mb.set_self_contacts_enabled(false);
        // The first forward kinematics settles the root as fixed (no root degrees of
        // freedom), so the generalised coordinates are then exactly the 7 joint angles.
        mb.forward_kinematics(&world.bodies, false);
        if mb.ndofs() != DOF {
            return Err(MultibodyError(format!(
                "{} degrees of freedom, expected {DOF}",
                mb.ndofs()
            )));
        }
        for v in mb.armature_mut().iter_mut() {
            *v = model.armature;
        }
        for v in mb.damping_mut().iter_mut() {
            *v = model.joint_damping;
        }
        mb.apply_displacements(q0.as_slice());
        mb.forward_kinematics(&world.bodies, false);
        mb.update_rigid_bodies(&mut world.bodies, true);
        arm.watch_limits(world, q0, &JointVector::zeros(), 0.0);
        Ok(arm)
    }

    /// Switches each joint's limit constraint on where the joint at `q` moving at `dq`
    /// (rad, rad/s) may reach its limit within this step of `dt` s, and off elsewhere.
    pub fn watch_limits(
        &self,
        world: &mut PhysicsWorld,
        q: &JointVector,
        dq: &JointVector,
        dt: f64,
    ) {
        for (i, handle) in self.joints.iter().enumerate() {
            let [lo, hi] = self.limits[i];
            let watch = LIMIT_WATCH + LIMIT_WATCH_STEPS * dq[i].abs() * dt;
            let near = q[i] - lo < watch || hi - q[i] < watch;
            let Some((mb, link_id)) = world.multibody_joints.get_mut(*handle) else {
                continue;
            };
            if let Some(link) = mb.link_mut(link_id) {
                let axes = &mut link.joint.data.limit_axes;
                if axes.contains(JointAxesMask::ANG_X) != near {
                    axes.set(JointAxesMask::ANG_X, near);
                }
            }
        }
    }

    /// Joint positions and velocities as Rapier integrated them.
    pub fn read_joints(&self, world: &PhysicsWorld, q: &mut JointVector, dq: &mut JointVector) {
        let Some((mb, _)) = world.multibody_joints.get(self.joints[0]) else {
            return;
        };
        for (i, handle) in self.joints.iter().enumerate() {
            if let Some((_, link_id)) = world.multibody_joints.get(*handle) {
                if let Some(link) = mb.link(link_id) {
                    // Revolute joint: its one coordinate is the angle about the frame's x.
                    q[i] = link.joint().coords()[3];
                    dq[i] = mb.joint_velocity(link)[0];
                }
            }
        }
    }

    /// Sets this step's joint torques `tau` (N·m) about the world joint axes `axes`, as
    /// ±τ·axis on child and parent bodies, replacing all earlier user forces on the links.
    pub fn set_torques(
        &self,
        world: &mut PhysicsWorld,
        tau: &JointVector,
        axes: &[Vector3<f64>; DOF],
    ) {
        if let Some(root) = world.bodies.get_mut(self.root) {
            root.reset_forces(false);
            root.reset_torques(false);
        }
        for body in self.links.iter() {
            if let Some(rb) = world.bodies.get_mut(*body) {
                rb.reset_forces(false);
                rb.reset_torques(false);
            }
        }
        let mut parent = self.root;
        for i in 0..DOF {
            let t = to_vector(&(axes[i] * tau[i]));
            if let Some(rb) = world.bodies.get_mut(self.links[i]) {
                rb.add_torque(t, false);
            }
            if let Some(rb) = world.bodies.get_mut(parent) {
                rb.add_torque(-t, false);
            }
            parent = self.links[i];
        }
    }

    /// Rapier's Jacobian `[v; ω]` (world) of link `i`'s centre of mass, from its last forward
    /// kinematics (an independent check of the DH Jacobian).
    pub fn com_jacobian(&self, world: &PhysicsWorld, i: usize) -> Option<PointJacobian> {
        let (mb, link_id) = world.multibody_joints.get(*self.joints.get(i)?)?;
        let j = mb.body_jacobian(link_id);
        if j.nrows() != 6 || j.ncols() != DOF {
            return None;
        }
        Some(PointJacobian::from_fn(|r, c| j[(r, c)]))
    }

    /// World pose of link `i` (0-based) as Rapier has it.
    pub fn link_pose(&self, world: &PhysicsWorld, i: usize) -> Option<Isometry3<f64>> {
        world
            .bodies
            .get(*self.links.get(i)?)
            .map(|rb| from_pose(rb.position()))
    }
}
