//! Tools on the flange: the rolling pin, the knife and the disc probe of `contact.rs`, with their mass, where
//! the TCP sits relative to the flange, and the Rapier collider that lets them touch the table.

use nalgebra::{Isometry3, Matrix3, UnitQuaternion, Vector3};
use rapier3d::geometry::{ColliderBuilder, SharedShape};

use crate::arm::multibody::to_pose;
use crate::arm::panda::LinkInertia;
use crate::contact::ToolShape;

/// A tool rigidly mounted on the flange.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Tool {
    /// Geometry in the TCP frame.
    pub shape: ToolShape,
    /// Tool mass, kg (assumed uniform over the shape).
    pub mass: f64,
    /// TCP in the flange frame: `offset` metres along the flange z axis, TCP axes parallel
    /// to the flange's.
    pub tcp_in_flange: Isometry3<f64>,
}

impl Tool {
    /// A tool of `shape` and `mass` (kg) whose TCP is `offset` (m) along the flange z axis.
    pub fn new(shape: ToolShape, mass: f64, offset: f64) -> Self {
        Tool {
            shape,
            mass,
            tcp_in_flange: Isometry3::translation(0.0, 0.0, offset),
        }
    }

    /// Where the shape's solid sits in the TCP frame (its centroid and axes).
    fn solid_in_tcp(&self) -> Isometry3<f64> {
        match self.shape {
            // Rapier cylinders run along y; the pin runs along TCP x.
            ToolShape::RollingPin { .. } => Isometry3::from_parts(
                Vector3::zeros().into(),
                UnitQuaternion::from_axis_angle(&Vector3::z_axis(), std::f64::consts::FRAC_PI_2),
            ),
            // The blade rises from its edge (z = 0) towards the flange (−z).
            ToolShape::Knife { height, .. } => Isometry3::translation(0.0, 0.0, -height / 2.0),
            // The rod rises from the disc's face (z = 0) towards the flange; Rapier
            // cylinders run along y, turned onto TCP z.
            ToolShape::DiscProbe { length, .. } => Isometry3::from_parts(
                Vector3::new(0.0, 0.0, -length / 2.0).into(),
                UnitQuaternion::from_axis_angle(&Vector3::x_axis(), std::f64::consts::FRAC_PI_2),
            ),
        }
    }

    /// Inertia of the tool in the flange frame (uniform solid cylinder or box).
    pub fn inertia_in_flange(&self) -> LinkInertia {
        let m = self.mass;
        let local = match self.shape {
            ToolShape::RollingPin { radius, length } => {
                let axial = 0.5 * m * radius * radius;
                let trans = m * (3.0 * radius * radius + length * length) / 12.0;
                Matrix3::from_diagonal(&Vector3::new(axial, trans, trans))
            }
            ToolShape::Knife {
                length,
                height,
                thickness,
            } => {
                let (x, y, z) = (length, thickness, height);
                Matrix3::from_diagonal(&Vector3::new(y * y + z * z, x * x + z * z, x * x + y * y))
                    * (m / 12.0)
            }
            ToolShape::DiscProbe { diameter, length } => {
                let r = diameter / 2.0;
                let axial = 0.5 * m * r * r;
                let trans = m * (3.0 * r * r + length * length) / 12.0;
                Matrix3::from_diagonal(&Vector3::new(trans, trans, axial))
            }
        };
        // The pin's and the probe's inertias above are already in TCP axes.
        let solid = self.tcp_in_flange
            * match self.shape {
                ToolShape::RollingPin { .. } => Isometry3::identity(),
                ToolShape::Knife { .. } => self.solid_in_tcp(),
                ToolShape::DiscProbe { length, .. } => {
                    Isometry3::translation(0.0, 0.0, -length / 2.0)
                }
            };
        let r = solid.rotation.to_rotation_matrix();
        LinkInertia {
            mass: m,
            com: solid.translation.vector,
            inertia: r.matrix() * local * r.matrix().transpose(),
        }
    }

    /// The tool's collider, attached to the body whose frame is `flange_in_body` away from the
    /// flange. Massless: the tool's mass is merged into the link's inertia instead, so the
    /// controller's model and Rapier's agree.
    pub fn collider(&self, flange_in_body: &Isometry3<f64>) -> ColliderBuilder {
        let shape = match self.shape {
            ToolShape::RollingPin { radius, length } => SharedShape::cylinder(length / 2.0, radius),
            ToolShape::Knife {
                length,
                height,
                thickness,
            } => SharedShape::cuboid(length / 2.0, thickness / 2.0, height / 2.0),
            ToolShape::DiscProbe { diameter, length } => {
                SharedShape::cylinder(length / 2.0, diameter / 2.0)
            }
        };
        let pose = flange_in_body * self.tcp_in_flange * self.solid_in_tcp();
        ColliderBuilder::new(shape)
            .position(to_pose(&pose))
            .density(0.0)
            .friction(0.3)
            .collision_groups(crate::world::tool_groups())
            .solver_groups(crate::world::tool_groups())
    }

    /// Distance from the TCP down to the tool's lowest point when the TCP z axis points down
    /// (the pin's radius; zero for a knife, whose edge is at the TCP, and for the disc probe,
    /// whose face is).
    pub fn reach_below_tcp(&self) -> f64 {
        match self.shape {
            ToolShape::RollingPin { radius, .. } => radius,
            ToolShape::Knife { .. } | ToolShape::DiscProbe { .. } => 0.0,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pin_inertia_is_a_solid_cylinder_about_its_centre_below_the_flange() {
        let t = Tool::new(
            ToolShape::RollingPin {
                radius: 0.02,
                length: 0.3,
            },
            0.5,
            0.1,
        );
        let i = t.inertia_in_flange();
        assert_eq!(i.mass, 0.5);
        assert!((i.com - Vector3::new(0.0, 0.0, 0.1)).norm() < 1e-15);
        assert!((i.inertia[(0, 0)] - 0.5 * 0.5 * 0.02 * 0.02).abs() < 1e-15);
        assert!((i.inertia[(1, 1)] - 0.5 * (3.0 * 0.0004 + 0.09) / 12.0).abs() < 1e-15);
    }

    #[test]
    fn probe_rod_rises_from_its_face_towards_the_flange() {
        let t = Tool::new(
            ToolShape::DiscProbe {
                diameter: 0.01,
                length: 0.06,
            },
            0.1,
            0.12,
        );
        let i = t.inertia_in_flange();
        // The rod's centre is half its length above the face at the TCP.
        assert!((i.com - Vector3::new(0.0, 0.0, 0.09)).norm() < 1e-15);
        assert!((i.inertia[(2, 2)] - 0.5 * 0.1 * 0.005 * 0.005).abs() < 1e-15);
        assert!((i.inertia[(0, 0)] - 0.1 * (3.0 * 0.005 * 0.005 + 0.0036) / 12.0).abs() < 1e-15);
        assert_eq!(t.reach_below_tcp(), 0.0);
    }
}
