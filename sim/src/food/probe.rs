//! The flat-disc probe pressing a food item (seed 000's hardness tool: a 1 cm flat disc
//! pressed 5 mm into the food): an elastic flat-punch law, crushing under the face with a
//! crack around its rim, the dents it leaves, and the closed form the catalogue reads.

use nalgebra::{Isometry3, Point3, Vector3};

use super::{FoodItem, FoodMaterial};
use crate::contact::{wrench_at, ToolShape, ToolState, Wrench};

/// A rigid flat circular punch of `radius` (m) pressed along the item's normal.
///
/// Elastic: Boussinesq's flat punch on an elastic half-space, F = 2·a·E*·δ (Johnson,
/// *Contact Mechanics*, 1985, §3.8; Sneddon 1965), E* = E/(1 − ν²) (Pa), a (m), δ (m).
/// Crushing: the punch sinks in once F exceeds σ_c·πa² + G_c·2πa — the flesh under the
/// face gives way at its compressive strength and a crack runs down around the rim, G_c
/// per unit crack area (Atkins' energy balance for puncture, *The Science and Engineering
/// of Cutting*, 2009, ch. 9). The crushed depth c is permanent: the elastic force is
/// 2·a·E*·(δ − c). While the rim crack is in a skin (c < skin thickness), G_c is the
/// skin's; once through, the flesh's, so the force drops from the skin's rupture peak.
/// Assumptions: the surface under the disc is flat (an apple of radius 4 cm sags
/// a²/2R = 0.3 mm under a 5 mm radius, small against 5 mm), the item is a half-space (no
/// thickness or edge effects), no friction on the face, no rate dependence.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FlatPunch {
    /// m.
    pub radius: f64,
}

/// A dent the probe crushed into an item: where (item frame x, y, m) and how deep (m).
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Dent {
    x: f64,
    y: f64,
    crushed: f64,
}

/// Viscous damping of the elastic punch force per unit stiffness, s: c = 2·dt·k with the
/// 1 ms control step. The cell applies a model's force one step late, which acts as a
/// negative damping of about k·dt; twice that keeps a stiff contact (carrot: k ≈ 88 kN/m)
/// dissipative. It adds k·2 ms·δ̇ to the force, 0.02 % of it at 0.1 mm/s (assumption).
const DELAY_DAMPING: f64 = 2.0e-3;

impl FlatPunch {
    /// Seed 000's tool: a flat circular surface of 1 cm diameter.
    pub const SEED_000: FlatPunch = FlatPunch { radius: 0.005 };
    /// Seed 000's pressing depth for the reference hardness w (m).
    pub const SEED_000_DEPTH: f64 = 0.005;

    /// Elastic stiffness of the contact, 2·a·E* (N/m).
    pub fn stiffness(&self, m: &FoodMaterial) -> f64 {
        2.0 * self.radius * m.plane_strain_modulus()
    }

    /// Force at which the punch crushes on with `crushed` metres crushed already (N).
    pub fn crushing_force(&self, m: &FoodMaterial, crushed: f64) -> f64 {
        let a = self.radius;
        m.compressive_strength * std::f64::consts::PI * a * a
            + m.toughness_at(crushed) * 2.0 * std::f64::consts::PI * a
    }

    /// Force on a fresh item pressed monotonically to `depth` (N): the closed form of
    /// [`FlatPunch::press`] for one slow press.
    pub fn quasi_static_force(&self, m: &FoodMaterial, depth: f64) -> f64 {
        let elastic = self.stiffness(m) * depth;
        let onset = self.crushing_force(m, 0.0);
        if elastic <= onset {
            return elastic;
        }
        let crushed = depth - onset / self.stiffness(m);
        if m.toughness_at(crushed) == m.toughness_at(0.0) {
            onset
        } else {
            // Through the skin before `depth`: the rim crack runs on in the flesh.
            self.crushing_force(m, crushed)
        }
    }

    /// Advances the crushed depth to indentation `depth` (m, from the undented surface)
    /// and returns the elastic force then (N, ≥ 0).
    pub fn press(&self, m: &FoodMaterial, crushed: &mut f64, depth: f64) -> f64 {
        let k = self.stiffness(m);
        let onset = self.crushing_force(m, *crushed);
        if k * (depth - *crushed) > onset {
            *crushed = depth - onset / k;
            let on = self.crushing_force(m, *crushed);
            if on < onset {
                *crushed = crushed.max(depth - on / k);
            }
        }
        (k * (depth - *crushed)).max(0.0)
    }
}

impl FoodItem {
    /// The disc probe against this item: the reaction force along the item's normal at the
    /// disc's centre (world frame, about the TCP), zero unless the disc's centre is over
    /// the item's footprint and below its top. The disc is taken as pressing along the
    /// item's normal whatever its tilt (assumption: the probe is held upright).
    pub(crate) fn probe_step(&mut self, tool: &ToolState, item_pose: &Isometry3<f64>) -> Wrench {
        let ToolShape::DiscProbe { diameter, .. } = tool.shape else {
            return Wrench::zeros();
        };
        let punch = FlatPunch {
            radius: diameter / 2.0,
        };
        let tcp = tool.pose.translation.vector;
        let local = item_pose.inverse_transform_point(&Point3::from(tcp));
        let Some((_, top)) = self.shape.span_at(local.x, local.y) else {
            return Wrench::zeros();
        };
        let depth = top - local.z;
        if depth <= 0.0 {
            return Wrench::zeros();
        }
        // The probe presses where it pressed before if its centre is within one radius.
        let dent = self
            .dents
            .iter()
            .position(|d| (d.x - local.x).hypot(d.y - local.y) < punch.radius);
        let before = dent.map_or(0.0, |i| self.dents[i].crushed);
        let mut crushed = before;
        let elastic = punch.press(&self.material, &mut crushed, depth);
        if crushed > before {
            match dent {
                Some(i) => self.dents[i].crushed = crushed,
                None => self.dents.push(Dent {
                    x: local.x,
                    y: local.y,
                    crushed,
                }),
            }
        }
        if elastic <= 0.0 {
            return Wrench::zeros();
        }
        let normal = item_pose.rotation * Vector3::z();
        // Damped only while elastic: a crushing face holds the crushing force.
        let damping = if crushed > before {
            0.0
        } else {
            let rate = -tool.twist.fixed_rows::<3>(0).dot(&normal);
            DELAY_DAMPING * punch.stiffness(&self.material) * rate
        };
        let f = (elastic + damping).max(0.0);
        wrench_at(&tcp, &tcp, &(normal * f))
    }

    /// Deepest dent the probe has crushed into the item (m).
    pub fn dent_depth(&self) -> f64 {
        self.dents.iter().map(|d| d.crushed).fold(0.0, f64::max)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::food::{catalogue, FoodShape, Skin};
    use nalgebra::{UnitQuaternion, Vector6};

    fn disc_at(z: f64) -> ToolState {
        ToolState {
            shape: ToolShape::DiscProbe {
                diameter: 0.01,
                length: 0.05,
            },
            pose: Isometry3::from_parts(
                Vector3::new(0.0, 0.0, z).into(),
                UnitQuaternion::from_axis_angle(&Vector3::x_axis(), std::f64::consts::PI),
            ),
            twist: Vector6::zeros(),
        }
    }

    fn block(food: &str) -> FoodItem {
        let m = catalogue::lookup(food).unwrap().material;
        FoodItem::new(
            m,
            FoodShape::Box {
                size: [0.08, 0.06, 0.04],
            },
            [0.0, 0.0],
            0.0,
        )
    }

    /// Presses a block from 1 mm above its top to `depth` in 1 µm steps, returns the force.
    fn press_to(item: &mut FoodItem, depth: f64) -> f64 {
        let steps = ((depth + 0.001) / 1e-6).round() as usize;
        let mut f = 0.0;
        for n in 0..=steps {
            let z = 0.041 - (depth + 0.001) * n as f64 / steps as f64;
            f = item.probe_step(&disc_at(z), &Isometry3::identity()).z;
        }
        f
    }

    #[test]
    fn tofu_stays_elastic_and_gives_back_its_force() {
        let mut tofu = block("tofu");
        // 2·a·E*·δ = 0.01 m × 3e4/(1 − 0.45²) Pa × 5 mm = 1.88 N.
        let f = press_to(&mut tofu, 0.005);
        assert!((f - 1.881).abs() < 0.002, "{f}");
        assert_eq!(tofu.dent_depth(), 0.0);
        // Lifted to 2 mm: the force follows the same line back down.
        let f = tofu.probe_step(&disc_at(0.038), &Isometry3::identity()).z;
        assert!((f - 1.881 * 0.4).abs() < 0.002, "{f}");
    }

    #[test]
    fn apple_crushes_at_its_strength_and_keeps_the_dent() {
        let mut apple = block("apple");
        let f = press_to(&mut apple, 0.005);
        // σ_c·πa² + G_c·2πa = 3.5e5 × 7.854e-5 + 200 × 0.0314 = 27.5 + 6.3 = 33.8 N.
        assert!((f - 33.77).abs() < 0.05, "{f}");
        let m = apple.material;
        // Crushing began at F/k = 33.8 N / (0.01 × 3.09e6 N/m²) ≈ 1.09 mm.
        assert!(
            (apple.dent_depth() - (0.005 - 33.77 / FlatPunch::SEED_000.stiffness(&m))).abs() < 2e-6
        );
        // Lifted clear, the dent stays; pressed again, the face meets flesh only past it.
        assert_eq!(
            apple.probe_step(&disc_at(0.045), &Isometry3::identity()),
            Wrench::zeros()
        );
        let touch = 0.04 - apple.dent_depth() + 1e-4;
        assert_eq!(
            apple.probe_step(&disc_at(touch), &Isometry3::identity()),
            Wrench::zeros()
        );
    }

    #[test]
    fn a_skin_gives_a_rupture_peak_then_the_flesh_plateau() {
        let mut item = block("apple");
        item.material.skin = Some(Skin {
            thickness: 0.001,
            toughness_factor: 4.0,
        });
        let punch = FlatPunch::SEED_000;
        let (skin, flesh) = (
            punch.crushing_force(&item.material, 0.0),
            punch.crushing_force(&item.material, 0.002),
        );
        // 27.5 N + 4 × 6.3 N = 52.6 N through the skin, then 33.8 N.
        assert!((skin - 52.6).abs() < 0.1 && (flesh - 33.77).abs() < 0.05);
        let mut peak = 0.0f64;
        let mut last = 0.0;
        for n in 0..=7000 {
            let z = 0.041 - 1e-6 * n as f64;
            last = item.probe_step(&disc_at(z), &Isometry3::identity()).z;
            peak = peak.max(last);
        }
        assert!((peak - skin).abs() < 0.1, "peak {peak}");
        assert!((last - flesh).abs() < 0.05, "at 6 mm {last}");
        // The closed form agrees: at 5 mm the disc is through the 1 mm skin.
        assert!((punch.quasi_static_force(&item.material, 0.005) - flesh).abs() < 1e-9);
        // With a 4 mm rind it is still in it at 5 mm.
        item.material.skin = Some(Skin {
            thickness: 0.004,
            toughness_factor: 4.0,
        });
        assert!((punch.quasi_static_force(&item.material, 0.005) - skin).abs() < 1e-9);
    }

    #[test]
    fn beside_the_item_or_with_a_knife_nothing_is_felt() {
        let mut tofu = block("tofu");
        let mut t = disc_at(0.035);
        t.pose.translation.vector.x = 0.05;
        assert_eq!(tofu.probe_step(&t, &Isometry3::identity()), Wrench::zeros());
        t.shape = ToolShape::Knife {
            length: 0.2,
            height: 0.04,
            thickness: 0.002,
        };
        t.pose.translation.vector.x = 0.0;
        assert_eq!(tofu.probe_step(&t, &Isometry3::identity()), Wrench::zeros());
    }
}
