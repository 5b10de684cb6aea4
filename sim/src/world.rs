//! The fixed furniture of the cell: the table (a fixed box) and the cutting board (a
//! kinematic box on it whose pose follows the scene's scripted disturbances), and the
//! compliant contact of the tool with their top faces.

use nalgebra::{Isometry3, Point3, Vector3};
use rapier3d::dynamics::{RigidBodyBuilder, RigidBodyHandle};
use rapier3d::geometry::{
    ColliderBuilder, ColliderHandle, Group, InteractionGroups, InteractionTestMode,
};
use rapier3d::pipeline::PhysicsWorld;

use crate::arm::multibody::to_pose;
use crate::contact::{wrench_at, ToolShape, ToolState, Wrench};
use crate::scene::{BoardConfig, Disturbance, TableConfig};

/// Friction coefficient of the tools on wood (assumption: dry steel/wood on wood, 0.3–0.5).
const FURNITURE_FRICTION: f64 = 0.4;

/// Contact stiffness of the whole tool against a surface, N/m (assumption: the series
/// compliance of tool mount, F/T sensor and wooden surface, ~0.5 mm under 10 N). A rigid
/// contact would turn every touch into a one-step impulse spike of m·Δv/dt on the F/T sensor;
/// real sensors see finite forces because this chain is elastic.
const SURFACE_STIFFNESS: f64 = 2.0e4;

/// Hunt–Crossley damping factor α, s/m: f_n = k δ (1 + α δ̇). Damping grows with penetration,
/// so a touch starts at zero force instead of jumping by b·v (assumption, coefficient of
/// restitution ≈ 0.5 at 1 cm/s impacts).
const SURFACE_DAMPING: f64 = 1.0;

/// Slip speed below which Coulomb friction is regularised (linear in speed), m/s.
const FRICTION_REGULARISATION: f64 = 1e-3;

/// Points along the tool's lowest line where the surface contact is evaluated.
const CONTACT_SAMPLES: usize = 11;

/// Collision group of the furniture; Rapier does not pair the tool's collider with it (the
/// tool's contact with the furniture is [`Furniture::tool_contact`]), which also spares the
/// narrow phase a manifold every step.
pub const FURNITURE_GROUP: Group = Group::GROUP_2;

/// Collision groups for the tool collider: everything except the furniture.
pub fn tool_groups() -> InteractionGroups {
    InteractionGroups::new(
        Group::GROUP_1,
        Group::ALL.difference(FURNITURE_GROUP),
        InteractionTestMode::And,
    )
}

fn furniture_groups() -> InteractionGroups {
    InteractionGroups::new(FURNITURE_GROUP, Group::ALL, InteractionTestMode::And)
}

/// Table geometry, world frame: the top face is the rectangle `center ± size/2` at `top_z`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Table {
    /// Top face height, world z, m.
    pub top_z: f64,
    /// Centre of the top face, world x, y, m.
    pub center: [f64; 2],
    /// Extent of the top face along world x, y, m.
    pub size: [f64; 2],
    /// Thickness below the top face, m.
    pub thickness: f64,
    /// The table's fixed collider.
    pub collider: ColliderHandle,
}

/// The cutting board's rigid body in the physics world: a kinematic box whose top-face centre
/// is at `pose` (world frame). What the camera draws of it is
/// [`BoardAppearance`](crate::camera::BoardAppearance); the food lying on it is
/// [`CuttingBoard`](crate::food::CuttingBoard).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BoardBody {
    /// Top-face centre now.
    pub pose: Isometry3<f64>,
    /// Top-face centre at t = 0.
    pub initial: Isometry3<f64>,
    /// Extent along its x, y, z, m.
    pub size: Vector3<f64>,
    /// The kinematic body whose frame is `pose`.
    pub body: RigidBodyHandle,
    /// The box collider, attached to `body` below its top face.
    pub collider: ColliderHandle,
}

/// Table, board and the board's scripted motion.
#[derive(Clone, Debug, PartialEq)]
pub struct Furniture {
    /// The table.
    pub table: Table,
    /// The cutting board's body, if the scene has a board.
    pub board: Option<BoardBody>,
    disturbances: Vec<Disturbance>,
}

impl Furniture {
    /// Inserts the table (a fixed collider) and the board (a kinematic body at its config
    /// pose) into `world`; `disturbances` script the board's motion from then on.
    pub fn insert(
        world: &mut PhysicsWorld,
        table: &TableConfig,
        board: Option<&BoardConfig>,
        disturbances: &[Disturbance],
    ) -> Self {
        let half = Vector3::new(
            table.size[0] / 2.0,
            table.size[1] / 2.0,
            table.thickness / 2.0,
        );
        let centre = Isometry3::translation(table.center[0], table.center[1], table.top_z - half.z);
        let collider = world.colliders.insert(
            ColliderBuilder::cuboid(half.x, half.y, half.z)
                .position(to_pose(&centre))
                .friction(FURNITURE_FRICTION)
                .collision_groups(furniture_groups())
                .solver_groups(furniture_groups()),
        );
        let table = Table {
            top_z: table.top_z,
            center: table.center,
            size: table.size,
            thickness: table.thickness,
            collider,
        };
        let board = board.map(|b| {
            let pose = b.pose.isometry();
            let size = Vector3::from(b.size);
            let body = world
                .bodies
                .insert(RigidBodyBuilder::kinematic_position_based().pose(to_pose(&pose)));
            let collider = world.colliders.insert_with_parent(
                ColliderBuilder::cuboid(size.x / 2.0, size.y / 2.0, size.z / 2.0)
                    .translation(glam::DVec3::new(0.0, 0.0, -size.z / 2.0))
                    .friction(FURNITURE_FRICTION)
                    .collision_groups(furniture_groups())
                    .solver_groups(furniture_groups()),
                body,
                &mut world.bodies,
            );
            BoardBody {
                pose,
                initial: pose,
                size,
                body,
                collider,
            }
        });
        let mut disturbances = disturbances.to_vec();
        disturbances.sort_by(|a, b| a.at.total_cmp(&b.at));
        Furniture {
            table,
            board,
            disturbances,
        }
    }

    /// Height of the surface under the world point `p`: the board's top face where the
    /// board is, else the table's top (also beyond the table's edge: the conservative floor).
    pub fn surface_z(&self, p: &Vector3<f64>) -> f64 {
        if let Some(board) = &self.board {
            let local = board.pose.inverse() * Point3::from(*p);
            if local.x.abs() <= board.size.x / 2.0 && local.y.abs() <= board.size.y / 2.0 {
                return board.pose.translation.z;
            }
        }
        self.table.top_z
    }

    /// Contact wrench of the table and board top faces on the tool (world, about the TCP):
    /// Hunt–Crossley normal force and regularised Coulomb friction at points along the tool's
    /// lowest line (the pin's bottom generatrix, the knife's edge, a diameter of the disc
    /// probe's face).
    pub fn tool_contact(&self, tool: &ToolState) -> Wrench {
        let tcp = tool.pose.translation.vector;
        let v = tool.twist.fixed_rows::<3>(0).into_owned();
        let w = tool.twist.fixed_rows::<3>(3).into_owned();
        let axis = tool.pose.rotation * Vector3::x();
        let (half, low) = match tool.shape {
            ToolShape::RollingPin { radius, length } => {
                // Lowest point of each circular cross-section: −z projected off the axis.
                let down = -Vector3::z() + axis * axis.z;
                let low = if down.norm() > 1e-9 {
                    down.normalize() * radius
                } else {
                    Vector3::zeros()
                };
                (length / 2.0, low)
            }
            ToolShape::Knife { length, .. } => (length / 2.0, Vector3::zeros()),
            ToolShape::DiscProbe { diameter, .. } => (diameter / 2.0, Vector3::zeros()),
        };
        let k = SURFACE_STIFFNESS / CONTACT_SAMPLES as f64;
        let mut wrench = Wrench::zeros();
        for i in 0..CONTACT_SAMPLES {
            let s = -half + 2.0 * half * i as f64 / (CONTACT_SAMPLES - 1) as f64;
            let p = tcp + axis * s + low;
            let depth = self.surface_z(&p) - p.z;
            if depth <= 0.0 {
                continue;
            }
            let vp = v + w.cross(&(p - tcp));
            let normal = (k * depth * (1.0 + SURFACE_DAMPING * -vp.z)).max(0.0);
            let slip = Vector3::new(vp.x, vp.y, 0.0);
            let reg = (slip.norm_squared() + FRICTION_REGULARISATION.powi(2)).sqrt();
            let friction = -slip * (FURNITURE_FRICTION * normal / reg);
            let f = Vector3::new(friction.x, friction.y, normal);
            wrench += wrench_at(&tcp, &p, &f);
        }
        wrench
    }

    /// Board displacement (world, m) at time `t` (s): each disturbance slides it at constant
    /// speed from `at` to `at + duration`.
    pub fn board_shift(&self, t: f64) -> Vector3<f64> {
        self.disturbances
            .iter()
            .map(|d| {
                let s = if d.duration > 0.0 {
                    ((t - d.at) / d.duration).clamp(0.0, 1.0)
                } else if t >= d.at {
                    1.0
                } else {
                    0.0
                };
                Vector3::from(d.move_board) * s
            })
            .sum()
    }

    /// Moves the board to where the script has it at the end of the step ending at `t`.
    pub fn update(&mut self, world: &mut PhysicsWorld, t: f64) {
        let shift = self.board_shift(t);
        if let Some(board) = &mut self.board {
            let pose = Isometry3::from_parts(
                (board.initial.translation.vector + shift).into(),
                board.initial.rotation,
            );
            if pose != board.pose {
                board.pose = pose;
                if let Some(rb) = world.bodies.get_mut(board.body) {
                    rb.set_next_kinematic_position(to_pose(&pose));
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn board_slides_at_constant_speed_during_a_disturbance() {
        let mut world = PhysicsWorld::new();
        let table = TableConfig {
            top_z: 0.0,
            center: [0.4, 0.0],
            size: [1.0, 1.0],
            thickness: 0.05,
        };
        let board = BoardConfig {
            pose: crate::scene::PoseConfig {
                position: [0.45, 0.0, 0.02],
                rpy: [0.0; 3],
            },
            size: [0.3, 0.2, 0.02],
            random_placement: None,
        };
        let d = Disturbance {
            at: 6.0,
            move_board: [0.0, 0.03, 0.0],
            duration: 0.2,
        };
        let f = Furniture::insert(&mut world, &table, Some(&board), &[d]);
        assert_eq!(f.board_shift(5.9), Vector3::zeros());
        assert!((f.board_shift(6.1).y - 0.015).abs() < 1e-12);
        assert!((f.board_shift(10.0).y - 0.03).abs() < 1e-12);
        assert_eq!(f.surface_z(&Vector3::new(0.45, 0.05, 0.3)), 0.02);
        assert_eq!(f.surface_z(&Vector3::new(0.8, 0.05, 0.3)), 0.0);
    }

    #[test]
    fn a_level_pin_pressed_in_by_half_a_millimetre_feels_stiffness_times_depth() {
        let mut world = PhysicsWorld::new();
        let table = TableConfig {
            top_z: 0.0,
            center: [0.4, 0.0],
            size: [1.0, 1.0],
            thickness: 0.05,
        };
        let f = Furniture::insert(&mut world, &table, None, &[]);
        let shape = ToolShape::RollingPin {
            radius: 0.025,
            length: 0.3,
        };
        // TCP z axis down (rotated π about x), pin axis along world x.
        let pose = Isometry3::from_parts(
            Vector3::new(0.4, 0.0, 0.025 - 5e-4).into(),
            nalgebra::UnitQuaternion::from_axis_angle(&Vector3::x_axis(), std::f64::consts::PI),
        );
        let still = ToolState {
            shape,
            pose,
            twist: nalgebra::Vector6::zeros(),
        };
        let w = f.tool_contact(&still);
        assert!((w.z - SURFACE_STIFFNESS * 5e-4).abs() < 1e-9, "{w}");
        assert!(
            w.x.abs() < 1e-12 && w.fixed_rows::<3>(3).norm() < 1e-9,
            "{w}"
        );
        // Sliding along x: friction opposes the motion with μ·N.
        let mut sliding = still;
        sliding.twist[0] = 0.1;
        let w = f.tool_contact(&sliding);
        assert!((w.x + FURNITURE_FRICTION * w.z).abs() < 1e-3 * w.z, "{w}");
        // Above the table: no force.
        let mut above = still;
        above.pose.translation.vector.z = 0.03;
        assert_eq!(f.tool_contact(&above), Wrench::zeros());
    }
}
