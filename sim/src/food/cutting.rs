//! The knife cutting one food item: elastic press until a crack forms, then fracture at the
//! toughness (lowered by slicing, Atkins' slice/push ratio) plus friction on the blade
//! flanks; the crack front advances with the edge until it reaches the board. A skin
//! (rind, peel, crust) is a tougher outer layer the crack must get through first.

use super::{Cut, FoodItem, PARALLEL_COSINE};
use crate::contact::{wrench_at, ToolShape, ToolState, Wrench};
use nalgebra::{Isometry3, Point3, Vector3};

/// Constants of the cutting model that are not properties of one food. All assumptions.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CuttingLaw {
    /// Line-load stiffness of the flesh under the edge per unit E* (dimensionless): the
    /// edge presses q = β·E*·δ (N per metre of edge) at indentation δ. β = 0.1 puts the
    /// crack onset of apple at ≈ 1 mm of indentation, about what a kitchen knife visibly
    /// dents an apple before the skin breaks (assumption; a line load on an elastic
    /// half-space has no finite stiffness, so some such length scale must be chosen).
    pub edge_stiffness_factor: f64,
    /// Normal pressure on each blade flank inside the kerf per unit E* (dimensionless):
    /// the wedged-open kerf presses p = κ·E* on the blade. κ = 1e-3 (assumption: the slices
    /// bend aside, so the flank strain stays ≈ 0.1 %).
    pub flank_pressure_factor: f64,
    /// Speed below which the edge's rubbing and the slice/push ratio are regularised (m/s);
    /// the flanks' friction sticks instead (`flank_friction`).
    pub creep_speed: f64,
    /// The last ligament breaks when the edge comes this close to the lowest flesh under it
    /// (the board, for a flat-bottomed item), m.
    pub through_clearance: f64,
    /// A blade in the item this close to a crack along the item is in that crack's kerf (it
    /// sways, m); one coming in from outside falls into a crack only within half its
    /// thickness.
    pub kerf_tolerance: f64,
}

impl Default for CuttingLaw {
    fn default() -> Self {
        CuttingLaw {
            edge_stiffness_factor: 0.1,
            flank_pressure_factor: 1.0e-3,
            creep_speed: 1.0e-3,
            through_clearance: 3.0e-4,
            kerf_tolerance: 2.0e-3,
        }
    }
}

/// What the knife did to one item in one knife step: the facts the event ground truth
/// (`truth.rs`) is read from. SI units.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct KnifeContact {
    /// Part of the edge is inside the item's footprint and below its surface.
    pub engaged: bool,
    /// Magnitude of the force the item exerts on the knife, N.
    pub force: f64,
    /// How far the crack front of the blade's cut ran down in this step, m (a new crack
    /// counts from the item's top).
    pub advance: f64,
    /// Line load at the deepest edge sample over the food's toughness G_c (1/m · m = –):
    /// how hard the edge presses the flesh ahead of it, as a fraction of what drives a crack
    /// by pushing alone.
    pub bite: f64,
    /// Speed of the deepest edge sample along the edge, m/s.
    pub edge_speed: f64,
    /// The blade's cut has gone through to the board.
    pub through: bool,
}

/// Points along the cutting edge at which the item is sampled: the contact length is exact
/// to one spacing (1.6 mm on a 20 cm blade).
const EDGE_SAMPLES: usize = 128;
/// Largest slice/push ratio used: beyond it the fracture push force is negligible anyway.
const MAX_SLICE_PUSH: f64 = 50.0;

/// One edge sample inside the item's footprint, in both frames.
#[derive(Clone, Copy)]
struct EdgeSample {
    world: Point3<f64>,
    /// Height above the board, item frame (m).
    z: f64,
    /// The item's lower and upper surface above the sample (m).
    bottom: f64,
    top: f64,
}

impl FoodItem {
    /// Advances the cuts in this item under the knife and returns the wrench the item exerts
    /// on the knife about the TCP (world frame). `item_pose` is the item frame in the world
    /// (origin on the board surface, z along the board normal).
    ///
    /// Per metre of edge in contact the flesh pushes back q = β·E*·δ, δ the edge's depth
    /// below the crack front (below the surface before any crack). A crack forms when q
    /// exceeds the onset load q_c/(1 − fragility) and then runs with the edge, holding q at
    /// q_c = G_c/(1 + ξ²), ξ = |v_slice|/v_push (Atkins, Xu & Jeronimidis 2004: the blade's
    /// motion along its edge lowers the push force needed to drive the crack; the slice
    /// force ξ·q_c makes up the fracture energy G_c per unit crack area). Flank friction
    /// μ·N, N = κ·E*·(2 flanks × contact length × kerf depth), opposes the blade's in-plane
    /// motion whatever ξ is, which bounds what slicing saves; it sticks below μ·N and slips
    /// at it ([`flank_friction`]), so a blade pushed with less stays where it is. The crack is through when the
    /// edge reaches `through_clearance` above the lowest flesh under it: the board for a
    /// flat-bottomed item, higher where a round item curves up off the board (5 mm from an
    /// apple's end, 18 mm above it).
    ///
    /// Not modelled: the blade's faces pushing an item sideways (a blade swept sideways into
    /// an item below its top starts a cut at once), items sliding or tipping, slices falling.
    pub(crate) fn knife_step(
        &mut self,
        tool: &ToolState,
        item_pose: &Isometry3<f64>,
        law: &CuttingLaw,
        dt: f64,
    ) -> Wrench {
        let ToolShape::Knife {
            length, thickness, ..
        } = tool.shape
        else {
            return Wrench::zeros();
        };
        let tcp = tool.pose.translation.vector;
        let edge_dir = tool.pose.rotation * Vector3::x();
        let push_dir = tool.pose.rotation * Vector3::z();
        let v = tool.twist.fixed_rows::<3>(0).into_owned();
        let omega = tool.twist.fixed_rows::<3>(3).into_owned();

        // Sample the edge; keep the samples under or in the item.
        let mut samples = [None::<EdgeSample>; EDGE_SAMPLES];
        let mut engaged = 0usize;
        let (mut x_sum, mut y_sum, mut top_max, mut lowest) = (0.0, 0.0, 0.0f64, f64::INFINITY);
        let mut floor = f64::INFINITY;
        let mut edge_low = f64::INFINITY;
        for (k, slot) in samples.iter_mut().enumerate() {
            let s = ((k as f64 + 0.5) / EDGE_SAMPLES as f64 - 0.5) * length;
            let world = Point3::from(tcp + edge_dir * s);
            let local = item_pose.inverse_transform_point(&world);
            edge_low = edge_low.min(local.z);
            let Some((bottom, top)) = self.shape.span_at(local.x, local.y) else {
                continue;
            };
            if local.z >= top {
                continue;
            }
            *slot = Some(EdgeSample {
                world,
                z: local.z,
                bottom,
                top,
            });
            engaged += 1;
            x_sum += local.x;
            y_sum += local.y;
            top_max = top_max.max(top);
            lowest = lowest.min(local.z);
            floor = floor.min(bottom);
        }
        if engaged == 0 {
            // A blade sawn out past the item's side along its own edge is still in the plane
            // of its kerf, which runs the item's whole width, and slides back into it; it
            // has left the kerf once its edge is above the cut's top. (Otherwise it came back
            // in as a new cut, 2.4 mm beside its kerf on a potato's rounded end.)
            self.in_kerf = self.in_kerf.filter(|&i| {
                let cut = &self.cuts[i];
                cut.front.is_some() && edge_low < cut.top
            });
            self.contact = KnifeContact::default();
            self.flank_stick = Vector3::zeros();
            return Wrench::zeros();
        }
        let dl = length / EDGE_SAMPLES as f64;
        // The cut plane is the blade's face, wherever it crosses the item (a vertical plane:
        // its normal is the face normal's projection on the item's xy plane).
        let face = item_pose.inverse_transform_vector(&(tool.pose.rotation * Vector3::y()));
        // Signed as the cuts it is parallel to are, so that one family's offsets are along one
        // direction (a blade across the item's y would otherwise flip sign with each cut's
        // yaw of a tenth of a degree); the first of a family takes positive x (or y).
        let mut normal = match face.xy().try_normalize(1.0e-6) {
            Some(n) if n.x > 0.0 || (n.x == 0.0 && n.y > 0.0) => [n.x, n.y],
            Some(n) => [-n.x, -n.y],
            None => [1.0, 0.0],
        };
        if let Some(c) = self
            .cuts
            .iter()
            .find(|c| c.facing(normal).abs() > PARALLEL_COSINE)
        {
            if c.facing(normal) < 0.0 {
                normal = [-normal[0], -normal[1]];
            }
        }
        let position = (normal[0] * x_sum + normal[1] * y_sum) / engaged as f64;
        let plane = Cut {
            normal,
            position,
            front: None,
            top: top_max,
            through: false,
        };
        let tolerance = law.kerf_tolerance.max(thickness);
        // A blade in a crack stays in its kerf when it drifts sideways (a compliant arm
        // sways a few mm while sawing): it presses the kerf wall, which the bending slices
        // give way to (κ above), rather than starting a new crack at its depth, which would
        // take the whole onset load of a fresh bite at once. A new cut needs the edge to
        // come in from outside the item. (Assumption: no source.)
        //
        // An elastic press that has not cracked the flesh leaves nothing behind: until its
        // first crack forms, the contact follows the blade (only a crack stays where it
        // formed). Without that, a blade sawing on a firm skin before
        // it bites left a trail of 2 mm-spaced contacts, and the crack formed in whichever
        // the blade was in at the onset, 2.4 mm off its line (potato, seed 2).
        let kerf = self.in_kerf.filter(|&i| self.cuts[i].front.is_some());
        // A blade coming in from outside falls into a crack its own plane overlaps (within
        // half its thickness); further aside, its face rests on whole flesh and it starts
        // a crack of its own. (Assumption. With the sway tolerance here, a cut re-taken
        // after the board slid under a pressing blade fell into the crack the slide had
        // left 1.6–1.8 mm off its line, and the slice beside it came out that much thin.)
        let near = |cracked: bool| {
            let within = if cracked { thickness / 2.0 } else { tolerance };
            self.cuts.iter().position(|c| {
                c.front.is_some() == cracked
                    && c.is_parallel_to(&plane)
                    && (c.position - position).abs() < within
            })
        };
        let pressing = self.in_kerf.filter(|&i| self.cuts[i].front.is_none());
        let index = match kerf
            .or_else(|| near(true))
            .or(pressing)
            .or_else(|| near(false))
        {
            Some(i) => {
                let cut = &mut self.cuts[i];
                if cut.front.is_none() {
                    *cut = plane;
                }
                i
            }
            None => {
                self.cuts.push(plane);
                self.cuts.len() - 1
            }
        };
        self.in_kerf = Some(index);
        let m = self.material;
        let stiffness = law.edge_stiffness_factor * m.plane_strain_modulus();
        let cut = &mut self.cuts[index];
        let front_before = cut.front.unwrap_or(cut.top);
        let mut contact = KnifeContact {
            engaged: true,
            ..KnifeContact::default()
        };

        // Slice/push ratio at the deepest sample decides whether and where the crack runs.
        let rate = |p: &Point3<f64>| v + omega.cross(&(p.coords - tcp));
        let deepest = samples
            .iter()
            .flatten()
            .fold(None::<EdgeSample>, |a, s| match a {
                Some(a) if a.z <= s.z => Some(a),
                _ => Some(*s),
            });
        let xi_at = |u: &Vector3<f64>| {
            let push = u.dot(&push_dir).max(law.creep_speed);
            (u.dot(&edge_dir).abs() / push).min(MAX_SLICE_PUSH)
        };
        if let Some(d) = deepest {
            let u = rate(&d.world);
            contact.edge_speed = u.dot(&edge_dir).abs();
            let front = cut.front.unwrap_or(d.top);
            contact.bite = if cut.through {
                0.0
            } else {
                stiffness * (front - d.z).max(0.0) / m.fracture_toughness
            };
        }
        if let (Some(d), false) = (deepest, cut.through) {
            let xi = xi_at(&rate(&d.world));
            let running = m.fracture_toughness / (1.0 + xi * xi);
            let front = cut.front.unwrap_or(d.top);
            let load = stiffness * (front - d.z);
            match m.skin {
                None => {
                    let threshold = if cut.front.is_some() {
                        running
                    } else {
                        running / (1.0 - m.fragility)
                    };
                    if load > threshold {
                        // The crack runs until the edge is back at the running load: the
                        // force drops from the onset peak to the plateau when the first
                        // crack forms.
                        cut.front = Some(d.z + running / stiffness);
                    }
                }
                Some(skin) => {
                    // The same, layer by layer: the crack front in the skin (the outer
                    // `thickness` under the surface above the deepest sample) runs at the
                    // skin's toughness, below it at the flesh's. A crack that gets through
                    // the skin runs on until the edge is back at the flesh's running load,
                    // so the force drops again when the rind gives (seed 001 §5.3.2: the
                    // tough skin of a watermelon is what the knife fights).
                    let slowdown = 1.0 + xi * xi;
                    let here = m.toughness_at(d.top - front) / slowdown;
                    let threshold = if cut.front.is_some() {
                        here
                    } else {
                        here / (1.0 - m.fragility)
                    };
                    if load > threshold {
                        let in_skin = d.z + m.toughness_at(0.0) / slowdown / stiffness;
                        let next =
                            if d.top - front < skin.thickness && d.top - in_skin < skin.thickness {
                                in_skin
                            } else {
                                d.z + running / stiffness
                            };
                        cut.front = Some(next.min(front));
                    }
                }
            }
            if cut.front.is_some() && lowest <= floor + law.through_clearance {
                cut.through = true;
                cut.front = Some(0.0);
            }
        }

        let mut wrench = Wrench::zeros();
        let kerf_pressure = law.flank_pressure_factor * m.plane_strain_modulus();
        // The flanks' friction: its bound μ·N and where it acts (N-weighted).
        let (mut flank_bound, mut flank_at) = (0.0, Vector3::zeros());
        for s in samples.iter().flatten() {
            let u = rate(&s.world);
            // Elastic line load from the flesh still ahead of the edge at this sample.
            let front = cut.front.unwrap_or(s.top).min(s.top);
            let q = if cut.through {
                0.0
            } else {
                stiffness * (front - s.z).max(0.0)
            };
            // The slice force is the share of the fracture work the edge's motion along
            // itself does (Atkins), so it acts only while the edge advances into the flesh:
            // an edge at rest or rising (the arm's push relaxing, a stroke reversing) does
            // no fracture work, and rubs the flesh it presses with Coulomb friction μ·q
            // instead. Blended linearly up to the creep speed. (Assumption; with the slice
            // force at every speed a blade bouncing up by a fraction of a mm/s while still
            // pressed read ξ = 50 and a 35 N sideways spike on potato.) Before the first
            // crack there is no fracture work to share: the press is elastic and the edge
            // only rubs (with the slice force there, a blade sawing onto a squash's rind
            // felt 13 N along its edge at 3 N of push and tripped the force stop).
            let advancing = if cut.front.is_some() {
                (u.dot(&push_dir) / law.creep_speed).clamp(0.0, 1.0)
            } else {
                0.0
            };
            let rubbing = m.friction * (u.dot(&edge_dir).abs() / law.creep_speed).min(1.0);
            let along = advancing * xi_at(&u) + (1.0 - advancing) * rubbing;
            let slice_sign = u.dot(&edge_dir).signum();
            let f = -push_dir * (q * dl) - edge_dir * (slice_sign * along * q * dl);
            // Friction on both flanks over the depth of kerf the blade is in.
            let kerf = (s.top - s.z.max(s.bottom)).min(s.top - front).max(0.0);
            if kerf > 0.0 {
                let bound = m.friction * kerf_pressure * 2.0 * kerf * dl;
                flank_bound += bound;
                flank_at += s.world.coords * bound;
            }
            wrench += wrench_at(&tcp, &s.world.coords, &f);
        }
        if flank_bound > 0.0 {
            let at = flank_at / flank_bound;
            let face = tool.pose.rotation * Vector3::y();
            let u = rate(&Point3::from(at));
            let in_plane = u - face * u.dot(&face);
            let f = flank_friction(&mut self.flank_stick, &in_plane, &face, flank_bound, dt);
            wrench += wrench_at(&tcp, &at, &f);
        } else {
            self.flank_stick = Vector3::zeros();
        }
        contact.advance = (front_before - cut.front.unwrap_or(cut.top)).max(0.0);
        contact.through = cut.through;
        contact.force = wrench.fixed_rows::<3>(0).norm();
        self.contact = contact;
        wrench
    }
}

/// How far the flanks hold the blade before they slip, m: the friction grows elastically
/// over this displacement (the flesh's shear before it slides; assumption, a few tenths of a
/// millimetre for wet produce).
const PRESLIDE: f64 = 2.0e-4;
/// Stiffest the flanks' stick may be, N/m: a stick spring k with the lightest body it can
/// act on (the 0.2 kg knife alone) stays well inside the 1 kHz step's stability bound
/// k·dt²/m < 4 (0.5 here).
const MAX_STICK_STIFFNESS: f64 = 1.0e5;
/// Damping of the stick, as a fraction of critical for a 1 kg body on it: settles its
/// vibration within a few periods; c·dt/m ≤ 0.95 on the knife alone (bound: 2).
const STICK_DAMPING_RATIO: f64 = 0.3;

/// The kerf flanks' stick–slip friction on the blade (world frame, N), bounded by
/// `bound` = μ·N: an elastoplastic bristle (Dahl's model, with LuGre's damping of the
/// bristle) that follows the blade's in-plane velocity `in_plane` (m/s) while it sticks and
/// slips at the bound. Coulomb friction regularised by speed instead (μ·N·v/max(|v|, v_c))
/// is a damper of μ·N/v_c: with a kerf holding 9 N and v_c = 1 mm/s, 9000 N·s/m, which the
/// 1 kHz explicit step cannot integrate on the arm's few kilograms: a blade held still in a
/// potato's kerf read ±9 N flipping every millisecond (0.8 N through the 30 Hz filter),
/// and the safety monitor, which watches the raw force, refused to clear its stop.
fn flank_friction(
    stick: &mut Vector3<f64>,
    in_plane: &Vector3<f64>,
    face: &Vector3<f64>,
    bound: f64,
    dt: f64,
) -> Vector3<f64> {
    let k = (bound / PRESLIDE).min(MAX_STICK_STIFFNESS);
    let c = 2.0 * STICK_DAMPING_RATIO * k.sqrt();
    let before = *stick - face * stick.dot(face);
    let mut next = before + in_plane * dt;
    let reach = bound / k;
    let n = next.norm();
    if n > reach {
        next *= reach / n;
    }
    *stick = next;
    let rate = if dt > 0.0 {
        (next - before) / dt
    } else {
        Vector3::zeros()
    };
    let f = -(next * k + rate * c);
    let magnitude = f.norm();
    if magnitude > bound {
        f * (bound / magnitude)
    } else {
        f
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::contact::ContactModel;
    use crate::food::{catalogue, CuttingBoard, FoodShape};
    use nalgebra::{Translation3, UnitQuaternion, Vector6};
    use std::f64::consts::FRAC_PI_2;

    const KNIFE: ToolShape = ToolShape::Knife {
        length: 0.2,
        height: 0.05,
        thickness: 0.002,
    };

    /// A vertical knife whose edge runs along world y through (x, y, z), moving down at
    /// `push` and along its edge at `slice` (m/s).
    fn knife(x: f64, y: f64, z: f64, push: f64, slice: f64) -> ToolState {
        let rotation = UnitQuaternion::from_euler_angles(0.0, 0.0, std::f64::consts::FRAC_PI_2)
            * UnitQuaternion::from_euler_angles(std::f64::consts::PI, 0.0, 0.0);
        ToolState {
            shape: KNIFE,
            pose: Isometry3::from_parts(Translation3::new(x, y, z), rotation),
            twist: Vector6::new(0.0, slice, -push, 0.0, 0.0, 0.0),
        }
    }

    /// A 80 × 60 × 40 mm block of `food` at the board centre (board surface at z = 0).
    fn block(food: &str) -> CuttingBoard {
        let m = catalogue::lookup(food).unwrap().material;
        let item = FoodItem::new(
            m,
            FoodShape::Box {
                size: [0.08, 0.06, 0.04],
            },
            [0.0, 0.0],
            0.0,
        );
        CuttingBoard::new(Isometry3::identity(), [0.4, 0.3]).with_item(item)
    }

    /// Lowers the knife at x from z0 to z1 at `push` m/s (slicing at `slice`) and returns
    /// (edge height, upward force on the knife) per 1 ms step.
    fn plunge(
        board: &mut CuttingBoard,
        x: f64,
        z0: f64,
        z1: f64,
        push: f64,
        slice: f64,
    ) -> Vec<(f64, f64)> {
        let dt = 1e-3;
        let steps = ((z0 - z1) / (push * dt)).round() as usize;
        // A slicing blade saws back and forth along its edge, ±2 cm about y = 0.
        let mut y = 0.0;
        let mut dir = 1.0;
        (0..=steps)
            .map(|n| {
                let z = z0 - (z0 - z1) * n as f64 / steps as f64;
                y += dir * slice * dt;
                if y.abs() > 0.02 {
                    dir = -dir;
                }
                (z, board.step(&knife(x, y, z, push, dir * slice), dt)[2])
            })
            .collect()
    }

    #[test]
    fn force_rises_elastically_then_drops_to_the_toughness_plateau() {
        let mut b = block("apple");
        let f = plunge(&mut b, 0.0, 0.045, 0.02, 0.01, 0.0);
        assert!(f
            .iter()
            .filter(|(z, _)| *z > 0.0401)
            .all(|(_, f)| *f == 0.0));
        let (peak_at, peak) = f
            .iter()
            .enumerate()
            .map(|(i, p)| (i, p.1))
            .fold((0, 0.0), |a, b| if b.1 > a.1 { b } else { a });
        // Onset: G_c/(1 − fragility) × 60 mm = 200/0.6 × 0.06 = 20 N, after ≈ 1.1 mm of
        // indentation (β·E* = 3.09e5 N/m²); then G_c × 60 mm = 12 N plus flank friction.
        assert!((peak - 20.0).abs() < 0.8, "peak {peak}");
        let onset_depth = 0.04 - f[peak_at].0;
        assert!(
            (onset_depth - 0.00108).abs() < 0.0002,
            "onset at {onset_depth}"
        );
        let after = f[peak_at + 1].1;
        assert!((after - 12.0).abs() < 0.5, "right after onset {after}");
        // Friction grows with the kerf depth: μ·κ·E*·2·ℓ·depth = 0.5 × 3.09e3 × 0.12 × 0.019 ≈ 3.5 N.
        let last = f.last().unwrap().1;
        assert!(last > 14.5 && last < 16.5, "at 20 mm {last}");
        assert!(!b.items()[0].is_cut_through());
        assert!(
            (b.items()[0].cut_depth() - 0.0193).abs() < 0.0005,
            "{}",
            b.items()[0].cut_depth()
        );
    }

    #[test]
    fn a_blade_swaying_sideways_in_its_kerf_stays_in_it() {
        let mut b = block("apple");
        let f = plunge(&mut b, 0.0, 0.045, 0.03, 0.01, 0.0);
        let before = f.last().unwrap().1;
        // The arm sways 3 mm across the blade, past the 2 mm that tells two kerfs apart,
        // and keeps descending: still one cut, the force carries on from its plateau.
        let after = plunge(&mut b, 0.003, 0.03, 0.029, 0.01, 0.0);
        assert_eq!(b.items()[0].cuts().len(), 1);
        let peak = after.iter().map(|p| p.1).fold(0.0, f64::max);
        assert!(
            peak < 1.1 * before,
            "{before} N before, up to {peak} N after"
        );
        // Lifted out and brought down there again, it starts a second cut.
        plunge(&mut b, 0.003, 0.029, 0.05, 0.05, 0.0);
        plunge(&mut b, 0.003, 0.045, 0.035, 0.01, 0.0);
        assert_eq!(b.items()[0].cuts().len(), 2);
    }

    #[test]
    fn a_blade_brought_in_again_falls_into_a_crack_only_within_half_its_thickness() {
        let mut b = block("apple");
        plunge(&mut b, 0.0, 0.045, 0.03, 0.01, 0.0);
        plunge(&mut b, 0.0, 0.03, 0.05, 0.05, 0.0);
        // Half a millimetre aside, the 2 mm blade's plane overlaps the crack: one cut.
        plunge(&mut b, 0.0005, 0.045, 0.032, 0.01, 0.0);
        plunge(&mut b, 0.0005, 0.032, 0.05, 0.05, 0.0);
        assert_eq!(b.items()[0].cuts().len(), 1);
        // 1.7 mm aside, its face rests on whole flesh: a cut of its own.
        plunge(&mut b, 0.0017, 0.045, 0.035, 0.01, 0.0);
        let cuts = b.items()[0].cuts();
        assert_eq!(cuts.len(), 2);
        assert!((cuts[1].position - 0.0017).abs() < 2e-4, "{:?}", cuts[1]);
    }

    #[test]
    fn slicing_lowers_the_push_force() {
        let mut pushed = block("apple");
        let mut sliced = block("apple");
        let fp = plunge(&mut pushed, 0.0, 0.045, 0.025, 0.01, 0.0);
        let fs = plunge(&mut sliced, 0.0, 0.045, 0.025, 0.01, 0.05);
        let (p, s) = (fp.last().unwrap().1, fs.last().unwrap().1);
        // ξ = 5: fracture push G_c·ℓ/(1 + ξ²) ≈ 0.5 N; friction mostly turns along the edge.
        assert!(s < 0.25 * p, "pushed {p} sliced {s}");
        assert!(s > 0.0);
        assert!((sliced.items()[0].cut_depth() - pushed.items()[0].cut_depth()).abs() < 0.002);
    }

    #[test]
    fn the_cut_goes_through_when_the_edge_reaches_the_board_which_stops_it() {
        let mut b = block("potato");
        let f = plunge(&mut b, 0.01, 0.045, -0.001, 0.01, 0.0);
        let item = &b.items()[0];
        assert!(item.is_cut_through());
        assert!((item.cut_depth() - 0.04).abs() < 1e-12);
        assert_eq!(item.slice_positions().len(), 1);
        assert!((item.slice_positions()[0] - 0.01).abs() < 1e-9);
        // In the kerf at the board only friction is left; 1 mm into the board the two
        // penalty springs (1e5 N/m each) push back ≥ 200 N.
        let at = |z: f64| f.iter().find(|p| p.0 <= z).unwrap().1;
        // Before the last ligament breaks: G_c·ℓ = 1290 × 0.06 ≈ 77 N plus friction.
        assert!(at(0.0005) > 77.0, "{}", at(0.0005));
        assert!(at(0.0002) < 10.0, "{}", at(0.0002));
        assert!(at(-0.001) > 200.0, "{}", at(-0.001));
        assert!(at(-0.001) > 20.0 * at(0.0002));
    }

    #[test]
    fn a_rind_raises_the_onset_and_the_force_drops_once_through_it() {
        let mut plain = block("apple");
        let mut rind = block("apple");
        rind.items_mut()[0].material.skin = Some(crate::food::Skin {
            thickness: 0.003,
            toughness_factor: 3.0,
        });
        let fp = plunge(&mut plain, 0.0, 0.045, 0.025, 0.01, 0.0);
        let fr = plunge(&mut rind, 0.0, 0.045, 0.025, 0.01, 0.0);
        let peak = |f: &[(f64, f64)]| f.iter().map(|p| p.1).fold(0.0, f64::max);
        // Onset: 3 × G_c/(1 − fragility) × 60 mm = 3 × 20 N = 60 N, after ≈ 3.2 mm.
        assert!((peak(&fr) - 60.0).abs() < 2.0, "rind peak {}", peak(&fr));
        assert!((peak(&fp) - 20.0).abs() < 0.8, "plain peak {}", peak(&fp));
        // Once the crack is below the rind both run on the flesh: the same plateau.
        let (lp, lr) = (fp.last().unwrap().1, fr.last().unwrap().1);
        assert!((lp - lr).abs() < 0.05 * lp, "plain {lp} rind {lr}");
        assert!(rind.items()[0].cut_depth() > 0.01);
    }

    #[test]
    fn harder_food_takes_more_force() {
        let plateau = |food: &str| {
            let mut b = block(food);
            plunge(&mut b, 0.0, 0.045, 0.03, 0.01, 0.0)
                .last()
                .unwrap()
                .1
        };
        let (tofu, tomato, apple, potato) = (
            plateau("tofu"),
            plateau("tomato"),
            plateau("apple"),
            plateau("potato"),
        );
        assert!(
            tofu < tomato && tomato < apple && apple < potato,
            "{tofu} {tomato} {apple} {potato}"
        );
        assert!(potato > 5.0 * apple * 0.9, "potato {potato} apple {apple}");
    }

    #[test]
    fn items_move_with_the_board_and_slices_are_counted() {
        let entry = catalogue::lookup("cucumber").unwrap();
        let mut b = CuttingBoard::new(Isometry3::identity(), [0.4, 0.3]).with_item(FoodItem::new(
            entry.material,
            entry.shape,
            [0.0, 0.0],
            0.0,
        ));
        // The board slides 3 cm along x (seed 000's moved-board disturbance).
        b.set_pose(Isometry3::translation(0.03, 0.0, 0.0));
        for k in 0..4 {
            let x = 0.03 + 0.04 + 0.01 * k as f64;
            plunge(&mut b, x, 0.05, 0.0, 0.02, 0.0);
            plunge(&mut b, x, 0.0, 0.05, 0.05, 0.0);
        }
        let item = &b.items()[0];
        let cuts = item.slice_positions();
        assert_eq!(cuts.len(), 4, "{cuts:?}");
        for (k, c) in cuts.iter().enumerate() {
            assert!((c - (0.04 + 0.01 * k as f64)).abs() < 1e-6, "{cuts:?}");
        }
        let pieces = item.piece_lengths();
        assert!(
            pieces[1..4].iter().all(|t| (t - 0.01).abs() < 1e-6),
            "{pieces:?}"
        );
        // Beyond the item's moved end nothing is touched but the board.
        let w = b.step(&knife(0.03 + 0.11, 0.0, 0.02, 0.01, 0.0), 1e-3);
        assert_eq!(w, Wrench::zeros());
    }

    #[test]
    fn a_cut_near_a_round_items_end_is_through_below_its_flesh_not_at_the_board() {
        // 5 mm from an apple's end its flesh rests 18 mm above the board (semi-axes 40, 40,
        // 35 mm): an edge at 15 mm has parted the end.
        let entry = catalogue::lookup("apple").unwrap();
        let apple = FoodItem::new(entry.material, entry.shape, [0.0, 0.0], 0.0);
        let mut b = CuttingBoard::new(Isometry3::identity(), [0.4, 0.3]).with_item(apple);
        plunge(&mut b, 0.035, 0.08, 0.015, 0.02, 0.0);
        assert!(b.items()[0].is_cut_through(), "{:?}", b.items()[0].cuts());
        // At the centre the flesh reaches the board: 15 mm above it is not through.
        plunge(&mut b, 0.0, 0.08, 0.015, 0.02, 0.0);
        let centre = b.items()[0]
            .cuts()
            .iter()
            .find(|c| c.position.abs() < 0.005);
        assert!(
            centre.is_some_and(|c| !c.through),
            "{:?}",
            b.items()[0].cuts()
        );
    }

    #[test]
    fn a_cut_along_the_items_long_axis_is_a_plane_across_its_width() {
        // An apple turned a quarter turn on the board: the blade, along world y, runs along
        // the item's x. Its cuts are planes normal to the item's y, 1 cm apart across it.
        let entry = catalogue::lookup("apple").unwrap();
        let turned = FoodItem::new(entry.material, entry.shape, [0.0, 0.0], FRAC_PI_2);
        let mut b = CuttingBoard::new(Isometry3::identity(), [0.4, 0.3]).with_item(turned);
        for k in 0..3 {
            let x = -0.01 + 0.01 * k as f64;
            plunge(&mut b, x, 0.08, 0.0, 0.02, 0.0);
            plunge(&mut b, x, 0.0, 0.08, 0.05, 0.0);
        }
        let item = &b.items()[0];
        assert_eq!(item.cuts().len(), 3, "{:?}", item.cuts());
        for c in item.cuts() {
            assert!(c.through, "{c:?}");
            assert!(
                c.normal[0].abs() < 1e-6 && (c.normal[1] - 1.0).abs() < 1e-6,
                "{c:?}"
            );
        }
        // World x = −1, 0, +1 cm is item y = +1, 0, −1 cm.
        let planes = item.slice_positions();
        for (p, want) in planes.iter().zip([-0.01, 0.0, 0.01]) {
            assert!((p - want).abs() < 1e-6, "{planes:?}");
        }
        // Across its width the apple is 2 × 40 mm: two 1 cm slices between two 3 cm caps.
        let pieces = item.piece_lengths();
        assert_eq!(pieces.len(), 4, "{pieces:?}");
        assert!(
            (pieces[0] - 0.03).abs() < 1e-6 && (pieces[1] - 0.01).abs() < 1e-6,
            "{pieces:?}"
        );
    }

    /// A body of `mass` kg on the kerf's flanks (friction bound 9 N), pushed along the blade
    /// plane by `push` N, integrated as the cell does (1 kHz, the friction from the last
    /// step's velocity): returns its travel after 1 s, m, and how often the friction
    /// reversed its sign over the last half second.
    fn on_flanks(mass: f64, push: f64) -> (f64, usize) {
        let (bound, dt, face) = (9.0, 1.0e-3, Vector3::y());
        let (mut x, mut v, mut stick, mut f) = (0.0, 0.0, Vector3::zeros(), Vector3::zeros());
        let mut flips = 0;
        for k in 0..1000 {
            let a = (push + f.x) / mass;
            v += a * dt;
            x += v * dt;
            let next = flank_friction(&mut stick, &Vector3::new(v, 0.0, 0.0), &face, bound, dt);
            if k >= 500 && next.x * f.x < 0.0 {
                flips += 1;
            }
            f = next;
        }
        (x, flips)
    }

    /// Below its bound the flanks hold the blade, without the sign flipping every step that a
    /// speed-regularised friction (a 9000 N·s/m damper at 1 mm/s) showed on a few kilograms;
    /// above it the blade slides against the bound.
    #[test]
    fn the_flanks_hold_a_blade_pushed_below_their_friction_and_let_it_slide_above() {
        for mass in [0.2, 1.0, 5.0] {
            let (x, flips) = on_flanks(mass, 6.0);
            assert!(x.abs() < PRESLIDE, "{mass} kg: moved {x} m");
            assert_eq!(flips, 0, "{mass} kg");
            // 3 N over the bound accelerates it at 3/m: x ≈ ½·(3/m)·t².
            let (x, flips) = on_flanks(mass, 12.0);
            let expected = 0.5 * 3.0 / mass;
            assert!(
                (x / expected - 1.0).abs() < 0.05,
                "{mass} kg: {x} m vs {expected}"
            );
            assert_eq!(flips, 0, "{mass} kg");
        }
    }
}
