//! Reduced-coordinate forward dynamics of the arm's DH chain in fixed-size maths: the mass
//! matrix by composite rigid bodies and the bias torques by recursive Newton–Euler (Featherstone,
//! *Rigid Body Dynamics Algorithms*, 2008, ch. 5–6), written in world axes on the frames the
//! kinematics already computes: what a scene's `arm: { integrator: chain }` steps instead of
//! Rapier's multibody, validated against Rapier in the tests below, timed by `sous bench
//! control`.

use nalgebra::{Cholesky, Matrix3, Point3, SMatrix, Vector3};
use sous_skills::{JointVector, DOF};

use super::kinematics::ArmFrames;
use super::panda::LinkInertia;

/// Joint-space mass matrix, kg·m².
pub type MassMatrix = SMatrix<f64, DOF, DOF>;

/// The chain's dynamics: its links' inertias and the joints' armature and viscous friction.
///
/// Model (assumptions, as the Rapier multibody has them): rigid links, ideal revolute joints,
/// armature (reflected rotor inertia, kg·m²) added to each joint's diagonal as MuJoCo and
/// Rapier 0.36 do, viscous friction τ = −d·q̇ (N·m·s/rad); no contacts but a wrench at the
/// TCP. Joint limits are the integrating cell's (`Cell::step`).
#[derive(Clone, Debug, PartialEq)]
pub struct ChainDynamics {
    /// Links 1…7 in their DH frames (the tool merged into link 7).
    pub links: [LinkInertia; DOF],
    /// Per-joint armature, kg·m².
    pub armature: f64,
    /// Per-joint viscous friction, N·m·s/rad.
    pub damping: f64,
}

/// `m·(|r|²·E − r·rᵀ)`: the inertia a point mass `m` at `r` adds about the origin, kg·m².
fn point_inertia(mass: f64, r: &Vector3<f64>) -> Matrix3<f64> {
    (Matrix3::identity() * r.norm_squared() - r * r.transpose()) * mass
}

impl ChainDynamics {
    /// M(q) at `frames` (composite rigid bodies), armature included.
    pub fn mass_matrix(&self, frames: &ArmFrames) -> MassMatrix {
        let mut m = MassMatrix::zeros();
        // The composite of links j…7: mass, first moment Σ m c and inertia about the world
        // origin, grown from the tip.
        let (mut mass, mut moment, mut about_origin) = (0.0, Vector3::zeros(), Matrix3::zeros());
        let axes: [Vector3<f64>; DOF] =
            std::array::from_fn(|i| frames.links[i].rotation * Vector3::z());
        for j in (0..DOF).rev() {
            let link = &self.links[j];
            let frame = &frames.links[j];
            let c = (frame * Point3::from(link.com)).coords;
            let r = frame.rotation.to_rotation_matrix();
            let inertia = r.matrix() * link.inertia * r.matrix().transpose();
            mass += link.mass;
            moment += c * link.mass;
            about_origin += inertia + point_inertia(link.mass, &c);
            // A unit acceleration of joint j alone (at rest): α = z_j about o_j.
            let (z, o) = (axes[j], frame.translation.vector);
            let com = moment / mass;
            let about_o =
                about_origin - point_inertia(mass, &com) + point_inertia(mass, &(com - o));
            let force = z.cross(&(com - o)) * mass;
            let torque_o = about_o * z;
            for i in 0..=j {
                let oi = frames.links[i].translation.vector;
                let v = axes[i].dot(&(torque_o + (o - oi).cross(&force)));
                m[(i, j)] = v;
                m[(j, i)] = v;
            }
            m[(j, j)] += self.armature;
        }
        m
    }

    /// c(q, q̇) + g(q): the torques that hold the chain moving at `dq` (rad/s) with no joint
    /// acceleration under `gravity` (world, m/s²), recursive Newton–Euler.
    pub fn bias_torques(
        &self,
        frames: &ArmFrames,
        dq: &JointVector,
        gravity: &Vector3<f64>,
    ) -> JointVector {
        let mut force = [Vector3::zeros(); DOF];
        let mut torque = [Vector3::zeros(); DOF];
        let (mut w, mut dw) = (Vector3::zeros(), Vector3::zeros());
        // The base "accelerates" up at g, which loads every link with its weight.
        let mut a_origin = -gravity;
        let mut prev_origin = frames.links[0].translation.vector;
        for i in 0..DOF {
            let frame = &frames.links[i];
            let o = frame.translation.vector;
            // Frame i's origin is fixed in link i − 1 (modified DH).
            let p = o - prev_origin;
            a_origin += dw.cross(&p) + w.cross(&w.cross(&p));
            let spin = frame.rotation * Vector3::z() * dq[i];
            dw += w.cross(&spin);
            w += spin;
            let link = &self.links[i];
            let r = frame.rotation * link.com;
            let a_com = a_origin + dw.cross(&r) + w.cross(&w.cross(&r));
            let rot = frame.rotation.to_rotation_matrix();
            let inertia = rot.matrix() * link.inertia * rot.matrix().transpose();
            force[i] = a_com * link.mass;
            // About link i's origin.
            torque[i] = inertia * dw + w.cross(&(inertia * w)) + r.cross(&force[i]);
            prev_origin = o;
        }
        let mut tau = JointVector::zeros();
        let (mut f, mut n) = (Vector3::zeros(), Vector3::zeros());
        for i in (0..DOF).rev() {
            let o = frames.links[i].translation.vector;
            if i + 1 < DOF {
                n += (frames.links[i + 1].translation.vector - o).cross(&f);
            }
            f += force[i];
            n += torque[i];
            tau[i] = (frames.links[i].rotation * Vector3::z()).dot(&n);
        }
        tau
    }

    /// Joint accelerations (rad/s²) over a step of `dt` s under joint torques `tau` (N·m: the
    /// motors' plus those of any external wrench, Jᵀw), the friction taken at the step's end
    /// velocity (implicit, as Rapier does: (M + d·h)·q̈ = τ − c − g − d·q̇); `None` if M(q) is
    /// not positive definite (never for a real chain).
    pub fn acceleration(
        &self,
        frames: &ArmFrames,
        dq: &JointVector,
        tau: &JointVector,
        gravity: &Vector3<f64>,
        dt: f64,
    ) -> Option<JointVector> {
        let rhs = tau - self.bias_torques(frames, dq, gravity) - dq * self.damping;
        let mut m = self.mass_matrix(frames);
        for i in 0..DOF {
            m[(i, i)] += self.damping * dt;
        }
        Cholesky::new(m).map(|c| c.solve(&rhs))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::arm::dynamics::ArmInertia;
    use crate::arm::kinematics::Kinematics;
    use crate::arm::multibody::ArmMultibody;
    use crate::arm::panda::ArmModel;
    use crate::cell::GRAVITY as G;
    use nalgebra::Isometry3;
    use rapier3d::pipeline::PhysicsWorld;

    fn chain() -> (Kinematics, ChainDynamics) {
        let model = ArmModel::panda();
        let dynamics = ChainDynamics {
            links: model.links,
            armature: model.armature,
            damping: model.joint_damping,
        };
        let k = Kinematics::new(
            model,
            Isometry3::translation(0.0, 0.0, 0.1),
            Isometry3::identity(),
        );
        (k, dynamics)
    }

    fn q0() -> JointVector {
        JointVector::from([0.3, -0.5, 0.2, -2.0, 0.4, 1.6, -0.7])
    }

    #[test]
    fn gravity_part_equals_the_gravity_torques_and_the_mass_matrix_is_kinetic_energy() {
        let (k, d) = chain();
        let frames = k.frames(&q0());
        let at_rest = d.bias_torques(&frames, &JointVector::zeros(), &G);
        let gravity = ArmInertia { links: d.links }.gravity_torques(&frames, &G);
        assert!((at_rest - gravity).amax() < 1e-12, "{at_rest} vs {gravity}");
        // ½ q̇ᵀ M q̇ = Σ ½ m |v_c|² + ½ ωᵀ I ω from the DH Jacobians.
        let dq = JointVector::from([0.4, -0.3, 0.8, 0.2, -0.6, 0.5, 1.1]);
        let m = d.mass_matrix(&frames);
        let mut energy = 0.5 * d.armature * dq.norm_squared();
        for (i, link) in d.links.iter().enumerate() {
            let c = frames.links[i] * Point3::from(link.com);
            let twist = Kinematics::point_jacobian(&frames, i, &c) * dq;
            let (v, w) = (twist.fixed_rows::<3>(0), twist.fixed_rows::<3>(3));
            let r = frames.links[i].rotation.to_rotation_matrix();
            let inertia = r.matrix() * link.inertia * r.matrix().transpose();
            energy += 0.5 * link.mass * v.norm_squared() + 0.5 * w.dot(&(inertia * w));
        }
        let quad = 0.5 * (dq.transpose() * m * dq)[0];
        assert!(
            (quad - energy).abs() < 1e-12 * energy.max(1.0),
            "{quad} vs {energy}"
        );
    }

    #[test]
    fn coriolis_torques_are_the_time_derivative_of_the_mass_matrix_less_half_its_gradient() {
        // Lagrange: c(q, q̇) = Ṁ q̇ − ½ ∂(q̇ᵀ M q̇)/∂q, by central differences.
        let (k, d) = chain();
        let (q, dq) = (
            q0(),
            JointVector::from([0.4, -0.3, 0.8, 0.2, -0.6, 0.5, 1.1]),
        );
        let h = 1e-6;
        let mass = |q: &JointVector| d.mass_matrix(&k.frames(q));
        let m_dot = (mass(&(q + dq * h)) - mass(&(q - dq * h))) / (2.0 * h);
        let mut expected = m_dot * dq;
        for j in 0..DOF {
            let mut qp = q;
            let mut qm = q;
            qp[j] += h;
            qm[j] -= h;
            let e = |m: MassMatrix| (dq.transpose() * m * dq)[0];
            expected[j] -= 0.5 * (e(mass(&qp)) - e(mass(&qm))) / (2.0 * h);
        }
        let frames = k.frames(&q);
        let coriolis =
            d.bias_torques(&frames, &dq, &G) - d.bias_torques(&frames, &JointVector::zeros(), &G);
        assert!(
            (coriolis - expected).amax() < 1e-6,
            "{coriolis} vs {expected}"
        );
    }

    /// Rapier's multibody of the same chain, stepped as the cell steps it.
    fn rapier(k: &Kinematics, d: &ChainDynamics, q0: &JointVector) -> (PhysicsWorld, ArmMultibody) {
        let mut world = crate::cell::physics_world();
        let arm = ArmMultibody::insert(&mut world, k, &d.links, q0).expect("multibody");
        (world, arm)
    }

    #[test]
    fn a_driven_chain_follows_rapiers_multibody() {
        // 2 s open loop under gravity compensation plus a ±4 N·m swing on every joint (the arm
        // turns by up to 1.5 rad): the joint paths agree within 3 mrad (measured 2.1; 0.12 mrad
        // after 0.25 s). What is left is Rapier's semi-implicit gyroscopic term.
        let (k, d) = chain();
        let q0 = q0();
        let (mut world, arm) = rapier(&k, &d, &q0);
        // The chain, integrated as the cell integrates it (semi-implicit Euler).
        let (mut q_chain, mut dq_chain) = (q0, JointVector::zeros());
        let gravity_of = ArmInertia { links: d.links };
        let (mut q, mut dq) = (q0, JointVector::zeros());
        let mut worst: f64 = 0.0;
        for n in 0..2000 {
            let t = n as f64 * 1e-3;
            let swing = JointVector::from_fn(|i, _| {
                4.0 * (std::f64::consts::TAU * (0.5 + 0.2 * i as f64) * t).sin()
            });
            let frames = k.frames(&q);
            let tau_rapier = gravity_of.gravity_torques(&frames, &G) + swing;
            let axes: [Vector3<f64>; DOF] =
                std::array::from_fn(|i| frames.links[i].rotation * Vector3::z());
            arm.set_torques(&mut world, &tau_rapier, &axes);
            world.step();
            arm.read_joints(&world, &mut q, &mut dq);
            let frames = k.frames(&q_chain);
            let tau_chain = gravity_of.gravity_torques(&frames, &G) + swing;
            let ddq = d
                .acceleration(&frames, &dq_chain, &tau_chain, &G, 1e-3)
                .expect("a positive definite mass matrix");
            dq_chain += ddq * 1e-3;
            q_chain += dq_chain * 1e-3;
            worst = worst.max((q_chain - q).amax());
        }
        let moved = (q - q0).amax();
        assert!(moved > 0.1, "the swing moved the arm only {moved} rad");
        assert!(worst < 3e-3, "joint paths differ by up to {worst} rad");
    }
}
