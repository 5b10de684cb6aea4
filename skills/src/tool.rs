//! What is on the flange, as the skills see it: the tool's shape in the TCP frame, and where it
//! touches when it comes down onto a surface (a probe reads that point's height), located from
//! the pose and the force/torque reading.

use nalgebra::{Isometry3, Vector3, Vector6};

/// Geometry of the tool on the flange, in the tool-centre-point (TCP) frame.
///
/// Conventions (every tool): the TCP frame's z axis points from the flange towards the work
/// (down when the tool is vertical over the table), x is the tool's long axis.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ToolShape {
    /// A cylinder whose axis is the TCP x axis, centred on the TCP. Metres.
    RollingPin {
        /// Cylinder radius, m.
        radius: f64,
        /// Length along TCP x, m.
        length: f64,
    },
    /// A thin blade in the TCP x–z plane: the cutting edge is the segment from
    /// (−length/2, 0, 0) to (length/2, 0, 0); the blade rises from the edge towards the flange
    /// (−z) by `height`; `thickness` along y. Metres.
    Knife {
        /// Edge length along TCP x, m.
        length: f64,
        /// Blade height from the edge towards the flange, m.
        height: f64,
        /// Blade thickness along TCP y, m.
        thickness: f64,
    },
    /// A flat disc of `diameter` whose face lies in the TCP x–y plane at the TCP, facing
    /// +z (the work), on a rod of the same diameter rising `length` towards the flange (−z):
    /// seed 000's 1 cm hardness probe. Metres.
    DiscProbe {
        /// Disc and rod diameter, m.
        diameter: f64,
        /// Rod length from the face towards the flange, m.
        length: f64,
    },
}

/// Below this, a component counts as zero: the tool's axis or face is level, and its lowest
/// points form a line or a disc whose middle is taken.
const LEVEL: f64 = 1e-9;
/// Below this contact force (N) the torque says nothing of where the touch is: five times the
/// noise of a Panda-class F/T reading after filtering is well under it.
const LOCATING_FORCE: f64 = 0.2;

impl ToolShape {
    /// The tool's lowest point (world, m) when its TCP is at `tcp`: where it first touches a
    /// level surface it comes down onto. A pin's is the low end of its lowest line, a knife's
    /// the low end of its edge, a disc probe's the low point of its face's rim; a tool held
    /// exactly level touches along a line or a face, and its middle is returned.
    pub fn lowest_point(&self, tcp: &Isometry3<f64>) -> Vector3<f64> {
        self.point_along(tcp, None)
    }

    /// Where a surface touches the tool (world, m), from the TCP pose and the wrench the
    /// surface exerts on the tool (`[f; τ]` about the TCP, world frame: the F/T reading).
    /// Along a pin or a blade the torque locates it (intrinsic contact sensing, Salisbury,
    /// 1984): a force f at distance s along the axis a gives τ = s·(a × f), so
    /// s = (τ − r × f)·(a × f)/|a × f|² with r the pin's radius down to its lowest line; the touch is on the pin's lowest line (the edge for a blade) at
    /// s, clamped to the tool's length. A pin held nearly level on a sheet rests on its crest,
    /// not at its low end: its TCP or lowest point would read that crest off by the tilt ×
    /// the distance along the pin. A disc probe, or a force too small to locate, gives the
    /// lowest point.
    pub fn touch_point(&self, tcp: &Isometry3<f64>, wrench: &Vector6<f64>) -> Vector3<f64> {
        let x = tcp.rotation * Vector3::x();
        let f = Vector3::new(wrench[0], wrench[1], wrench[2]);
        // The torque of the force about the lowest line itself (a pin's radius below the
        // axis) is not the lever's: taken out first.
        let below_axis = self.point_along(tcp, Some(0.0)) - tcp.translation.vector;
        let tau = Vector3::new(wrench[3], wrench[4], wrench[5]) - below_axis.cross(&f);
        let lever = x.cross(&f);
        let located = (f.norm() >= LOCATING_FORCE && lever.norm_squared() > 0.0)
            .then(|| tau.dot(&lever) / lever.norm_squared());
        self.point_along(tcp, located)
    }

    /// The lowest point, or for a pin or a blade the point of its lowest line `along` metres
    /// from the TCP along its axis (clamped to its length).
    fn point_along(&self, tcp: &Isometry3<f64>, along: Option<f64>) -> Vector3<f64> {
        let centre = tcp.translation.vector;
        let x = tcp.rotation * Vector3::x();
        // The end of a segment along `x` of half-length `half` that is lower.
        let low_end = |half: f64| match along {
            Some(s) => x * s.clamp(-half, half),
            None if x.z.abs() < LEVEL => Vector3::zeros(),
            None => -x * (half * x.z.signum()),
        };
        // Steepest way down across an axis or within a plane: −z with its part along `axis`
        // removed (zero when that leaves nothing).
        let down_across = |axis: Vector3<f64>| {
            let d = -Vector3::z() + axis * axis.z;
            let n = d.norm();
            if n < LEVEL {
                Vector3::zeros()
            } else {
                d / n
            }
        };
        match *self {
            ToolShape::RollingPin { radius, length } => {
                centre + low_end(length / 2.0) + down_across(x) * radius
            }
            ToolShape::Knife { length, .. } => centre + low_end(length / 2.0),
            ToolShape::DiscProbe { diameter, .. } => {
                let normal = tcp.rotation * Vector3::z();
                centre + down_across(normal) * (diameter / 2.0)
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::UnitQuaternion;

    const PIN: ToolShape = ToolShape::RollingPin {
        radius: 0.025,
        length: 0.3,
    };

    /// TCP z down, x along world x, then tilted by `tilt` (rad) about the TCP y axis.
    fn pointing_down(tilt: f64) -> Isometry3<f64> {
        let down = UnitQuaternion::from_axis_angle(&Vector3::x_axis(), std::f64::consts::PI);
        let tilted = down * UnitQuaternion::from_axis_angle(&Vector3::y_axis(), tilt);
        Isometry3::from_parts(Vector3::new(0.5, 0.0, 0.1).into(), tilted)
    }

    #[test]
    fn a_level_pin_touches_one_radius_below_its_axis_under_the_tcp() {
        let p = PIN.lowest_point(&pointing_down(0.0));
        assert!((p - Vector3::new(0.5, 0.0, 0.075)).norm() < 1e-12, "{p}");
    }

    #[test]
    fn a_tilted_pin_touches_at_its_low_end() {
        let tilt = 2f64.to_radians();
        let p = PIN.lowest_point(&pointing_down(tilt));
        // TCP y points along −world y after the turn about x, so a positive tilt about it
        // raises the +x end: the −x end touches, on the rim's point nearest the table.
        let expected_z = 0.1 - 0.15 * tilt.sin() - 0.025 * tilt.cos();
        assert!((p.z - expected_z).abs() < 1e-12, "{p}");
        assert!(
            (p.x - (0.5 - 0.15 * tilt.cos() + 0.025 * tilt.sin())).abs() < 1e-12,
            "{p}"
        );
        assert!(p.y.abs() < 1e-12);
        // Tilted the other way, the other end.
        assert!(PIN.lowest_point(&pointing_down(-tilt)).x > 0.6);
    }

    #[test]
    fn a_knife_touches_at_the_low_end_of_its_edge_and_a_level_probe_at_its_face() {
        let knife = ToolShape::Knife {
            length: 0.2,
            height: 0.05,
            thickness: 0.002,
        };
        let tilt = 0.1;
        let p = knife.lowest_point(&pointing_down(tilt));
        assert!((p.z - (0.1 - 0.1 * tilt.sin())).abs() < 1e-12, "{p}");
        let probe = ToolShape::DiscProbe {
            diameter: 0.01,
            length: 0.06,
        };
        let level = probe.lowest_point(&pointing_down(0.0));
        assert!((level - Vector3::new(0.5, 0.0, 0.1)).norm() < 1e-12);
        let tipped = probe.lowest_point(&pointing_down(tilt));
        assert!(
            (tipped.z - (0.1 - 0.005 * tilt.sin())).abs() < 1e-12,
            "{tipped}"
        );
    }

    #[test]
    fn the_torque_locates_where_a_nearly_level_pin_rests() {
        // Tilted 0.3°, the pin rests on a crest 8 cm along −x from the TCP: 2 N up there.
        let tcp = pointing_down(0.3f64.to_radians());
        let axis = tcp.rotation * Vector3::x();
        let down = (-Vector3::z() + axis * axis.z).normalize() * 0.025;
        let crest = tcp.translation.vector + axis * -0.08 + down;
        let f = Vector3::new(0.0, 0.0, 2.0);
        let tau = (crest - tcp.translation.vector).cross(&f);
        let wrench = Vector6::new(f.x, f.y, f.z, tau.x, tau.y, tau.z);
        let p = PIN.touch_point(&tcp, &wrench);
        assert!((p - crest).norm() < 1e-9, "{p} vs {crest}");
        // The low end would be 0.07 m × sin 0.3° ≈ 0.37 mm lower.
        assert!(p.z - PIN.lowest_point(&tcp).z > 3.5e-4);
        // Too light a touch to locate: the lowest point.
        let light = wrench * 0.05;
        assert_eq!(PIN.touch_point(&tcp, &light), PIN.lowest_point(&tcp));
    }
}
