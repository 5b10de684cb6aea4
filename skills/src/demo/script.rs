//! Scripted, human-like teleoperated motions that stand in for a person at the master arm:
//! minimum-jerk segments, a sawing stroke and a pressing roll stroke, with the slight
//! variability of a human hand (durations, end points, physiological tremor) drawn from a seed.

use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3, Vector6};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use crate::motion::{Gains, MotionGenerator, MotionStatus, Setpoint};
use crate::robot::RobotState;

/// One piece of a scripted motion. Positions are world-frame metres.
#[derive(Clone, Debug, PartialEq)]
pub enum Segment {
    /// Minimum-jerk move to `to` while rotating by `rotate` (rotation vector, world frame,
    /// rad), pressing with `press` newtons along −z (0: none).
    MinJerk {
        /// End position, world frame, m.
        to: Vector3<f64>,
        /// Rotation over the segment, rotation vector in the world frame, rad.
        rotate: Vector3<f64>,
        /// Feed-forward pressing force along world −z, N (0: none).
        press: f64,
        /// Segment duration, s.
        duration: f64,
    },
    /// Back-and-forth sawing: `cycles` strokes of `stroke` (the vector from the start of a
    /// stroke to its far end) while the knife moves by `advance` with a minimum-jerk profile.
    Saw {
        /// Start of a stroke to its far end, world frame, m.
        stroke: Vector3<f64>,
        /// Number of back-and-forth strokes over the segment.
        cycles: u32,
        /// Net displacement of the stroke's base over the segment (minimum-jerk), world, m.
        advance: Vector3<f64>,
        /// Feed-forward pressing force along world −z, N (0: none).
        press: f64,
        /// Segment duration, s.
        duration: f64,
    },
    /// Holds still (a person pausing before the next movement).
    Pause {
        /// How long, s.
        duration: f64,
    },
}

impl Segment {
    fn duration(&self) -> f64 {
        match self {
            Segment::MinJerk { duration, .. }
            | Segment::Saw { duration, .. }
            | Segment::Pause { duration } => *duration,
        }
    }
}

/// `10u³ − 15u⁴ + 6u⁵` and its derivative in `u` (Flash & Hogan 1985).
fn min_jerk(u: f64) -> (f64, f64) {
    let u = u.clamp(0.0, 1.0);
    (
        u * u * u * (10.0 - 15.0 * u + 6.0 * u * u),
        30.0 * u * u * (1.0 - u) * (1.0 - u),
    )
}

/// A whole demonstration script: where it starts, its segments, and the impedance the
/// teleoperated arm uses.
#[derive(Clone, Debug, PartialEq)]
pub struct DemoScript {
    /// TCP pose the script starts from, world frame (m); the arm is expected there.
    pub start: Isometry3<f64>,
    /// The pieces of motion, played in order.
    pub segments: Vec<Segment>,
    /// Impedance gains of the teleoperated arm, held for the whole script.
    pub gains: Gains,
    /// Physiological tremor amplitude, m (≈ 0.1–0.2 mm at 8–12 Hz for a relaxed hand).
    pub tremor: f64,
    /// Tremor frequency, Hz.
    pub tremor_hz: f64,
}

/// Human variability applied to a script: durations ±`timing`, end points ±`placement` m.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Variability {
    /// Relative spread of durations (and saw-stroke lengths): each is scaled by 1 ± up to
    /// this (0.05 = ±5 %), uniformly.
    pub timing: f64,
    /// Spread of minimum-jerk end points per world axis, ± m, uniformly.
    pub placement: f64,
}

impl Default for Variability {
    /// ±5 % timing, 1.5 mm placement spread: a careful operator.
    fn default() -> Self {
        Variability {
            timing: 0.05,
            placement: 1.5e-3,
        }
    }
}

impl DemoScript {
    /// A plain minimum-jerk move from `from` to `to`'s position in `duration` s, then a 1 s
    /// pause: how the arm is brought to where an operator starts.
    pub fn move_to(
        from: Isometry3<f64>,
        to: &Isometry3<f64>,
        duration: f64,
        gains: Gains,
    ) -> DemoScript {
        DemoScript {
            start: from,
            segments: vec![
                Segment::MinJerk {
                    to: to.translation.vector,
                    rotate: Vector3::zeros(),
                    press: 0.0,
                    duration,
                },
                Segment::Pause { duration: 1.0 },
            ],
            gains,
            tremor: 0.0,
            tremor_hz: 9.0,
        }
    }

    /// Total duration, s.
    pub fn duration(&self) -> f64 {
        self.segments.iter().map(Segment::duration).sum()
    }

    /// The same script as a particular person on a particular day would do it: durations and
    /// end points perturbed, drawn from `seed` (same seed, same motion).
    #[must_use]
    pub fn humanised(&self, seed: u64, variability: Variability) -> DemoScript {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let mut jitter = |scale: f64| (rng.random::<f64>() * 2.0 - 1.0) * scale;
        let mut out = self.clone();
        for seg in &mut out.segments {
            match seg {
                Segment::MinJerk { to, duration, .. } => {
                    *to += Vector3::new(
                        jitter(variability.placement),
                        jitter(variability.placement),
                        jitter(variability.placement),
                    );
                    *duration *= 1.0 + jitter(variability.timing);
                }
                Segment::Saw {
                    stroke, duration, ..
                } => {
                    *stroke *= 1.0 + jitter(variability.timing);
                    *duration *= 1.0 + jitter(variability.timing);
                }
                Segment::Pause { duration } => *duration *= 1.0 + jitter(variability.timing),
            }
        }
        out.tremor_hz *= 1.0 + jitter(0.1);
        out
    }

    /// The commanded setpoint at time `t` (s) from the start of the script.
    pub fn setpoint_at(&self, t: f64) -> Setpoint {
        let mut pose = self.start;
        let mut t_left = t.max(0.0);
        let mut twist = Vector6::zeros();
        let mut press = 0.0;
        for seg in &self.segments {
            let d = seg.duration().max(1e-9);
            let u = (t_left / d).min(1.0);
            let active = t_left < d;
            let from = pose.translation.vector;
            match seg {
                Segment::MinJerk {
                    to,
                    rotate,
                    press: p,
                    ..
                } => {
                    let (s, ds) = min_jerk(u);
                    let rot = UnitQuaternion::from_scaled_axis(rotate * s) * pose.rotation;
                    pose = Isometry3::from_parts(Translation3::from(from + (to - from) * s), rot);
                    if active {
                        let v = (to - from) * ds / d;
                        let w = rotate * ds / d;
                        twist = Vector6::new(v.x, v.y, v.z, w.x, w.y, w.z);
                        press = *p;
                    }
                }
                Segment::Saw {
                    stroke,
                    cycles,
                    advance,
                    press: p,
                    ..
                } => {
                    let (s, ds) = min_jerk(u);
                    let phase = 2.0 * std::f64::consts::PI * *cycles as f64 * u;
                    let offset = stroke * (0.5 * (1.0 - phase.cos()));
                    let end_of_segment = from + advance;
                    let pos = if active {
                        from + advance * s + offset
                    } else {
                        end_of_segment
                    };
                    pose = Isometry3::from_parts(Translation3::from(pos), pose.rotation);
                    if active {
                        let v = advance * ds / d
                            + stroke
                                * (0.5 * phase.sin() * 2.0 * std::f64::consts::PI * *cycles as f64
                                    / d);
                        twist = Vector6::new(v.x, v.y, v.z, 0.0, 0.0, 0.0);
                        press = *p;
                    }
                }
                Segment::Pause { .. } => {}
            }
            if active {
                break;
            }
            t_left -= d;
        }
        // Tremor: a small oscillation of the hand, mostly across the motion (y and z).
        let w = 2.0 * std::f64::consts::PI * self.tremor_hz;
        let tremor = Vector3::new(0.3, 1.0, 0.7) * (self.tremor * (w * t).sin());
        let settle = (t / 0.2).min(1.0) * ((self.duration() - t) / 0.2).clamp(0.0, 1.0);
        pose.translation.vector += tremor * settle;
        let mut sp = Setpoint::hold(pose, self.gains);
        sp.twist = twist;
        sp.wrench[2] = -press;
        sp
    }
}

/// The reference geometry the demonstrations are recorded in (world frame, m): a table at
/// z = 0 with a cutting board, a lemon on it (seed 000 recorded its demos on lemons), and a
/// dough disc.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DemoScene {
    /// Height of the cutting board's top surface.
    pub board_top: f64,
    /// Centre of the lemon's footprint on the board, and its height (≈ 6 cm lemon).
    pub item: Vector3<f64>,
    /// Height of the item above the board top, m.
    pub item_height: f64,
    /// Centre of the dough and its top surface height (≈ 1.5 cm thick before rolling).
    pub dough: Vector3<f64>,
    /// Height of the dough's top surface, world z, m.
    pub dough_top: f64,
    /// Where every demonstration starts: above the workspace, tool pointing down.
    pub home: Isometry3<f64>,
}

impl Default for DemoScene {
    fn default() -> Self {
        DemoScene {
            board_top: 0.02,
            item: Vector3::new(0.5, 0.0, 0.02),
            item_height: 0.06,
            dough: Vector3::new(0.5, 0.0, 0.0),
            dough_top: 0.015,
            // Tool z axis pointing down: rotated π about world x.
            home: Isometry3::from_parts(
                Translation3::new(0.45, 0.0, 0.25),
                UnitQuaternion::from_scaled_axis(Vector3::new(std::f64::consts::PI, 0.0, 0.0)),
            ),
        }
    }
}

impl DemoScene {
    /// The scene of a board whose top-face centre is `board_top` (world frame), with an item
    /// of `item_height` at `item_on_board` (board-frame x, y, m), the tool held with
    /// `tool_orientation` and starting 5 cm before the item, 23 cm above the board.
    pub fn on_board(
        board_top: &Isometry3<f64>,
        item_on_board: [f64; 2],
        item_height: f64,
        tool_orientation: UnitQuaternion<f64>,
    ) -> DemoScene {
        let item = board_top * nalgebra::Point3::new(item_on_board[0], item_on_board[1], 0.0);
        let top = board_top.translation.z;
        DemoScene {
            board_top: top,
            item: item.coords,
            item_height,
            dough: item.coords,
            dough_top: top,
            home: Isometry3::from_parts(
                Translation3::new(item.x - 0.05, item.y, top + 0.23),
                tool_orientation,
            ),
        }
    }
}

/// The skills that ship a demonstration.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub enum SkillDemo {
    /// Free-space move from the home pose to 2 cm above the item.
    Approach,
    /// Rolling-pin stroke across the dough toward +x, pressing 8–12 N.
    RollForward,
    /// The same stroke back toward −x.
    RollBack,
    /// Free-space lift by 10 cm from above the item.
    Retract,
    /// Seed 000's cutting off (y1): saw straight down through the item to the board.
    CutOff,
    /// Seed 000's cutting in (y2): tilt the blade 20° and saw obliquely to half the item's
    /// height.
    CutIn,
    /// Seed 000's shearing (y3): dip 3 mm into the surface and slide along it.
    Shear,
    /// Seed 001's learned slicing action: one ≈ 6.3 cm stroke along the edge while sinking
    /// 1.5 cm.
    Slice,
}

impl SkillDemo {
    /// Every skill with a demonstration, in declaration order.
    pub const ALL: [SkillDemo; 8] = [
        SkillDemo::Approach,
        SkillDemo::RollForward,
        SkillDemo::RollBack,
        SkillDemo::Retract,
        SkillDemo::CutOff,
        SkillDemo::CutIn,
        SkillDemo::Shear,
        SkillDemo::Slice,
    ];

    /// The file stem under `skills/demos/` (`roll_forward`).
    pub fn name(self) -> &'static str {
        match self {
            SkillDemo::Approach => "approach",
            SkillDemo::RollForward => "roll_forward",
            SkillDemo::RollBack => "roll_back",
            SkillDemo::Retract => "retract",
            SkillDemo::CutOff => "cut_off",
            SkillDemo::CutIn => "cut_in",
            SkillDemo::Shear => "shear",
            SkillDemo::Slice => "slice",
        }
    }

    /// The skill whose [`SkillDemo::name`] is `name`; `None` for any other string.
    pub fn parse(name: &str) -> Option<SkillDemo> {
        SkillDemo::ALL.into_iter().find(|s| s.name() == name)
    }

    /// Whether the skill touches something (its demonstration carries a force profile).
    pub fn is_contact(self) -> bool {
        !matches!(self, SkillDemo::Approach | SkillDemo::Retract)
    }

    /// The operator's script for this skill in `scene`, before humanising. The tool starts
    /// where the previous skill of a mission leaves it.
    pub fn script(self, scene: &DemoScene) -> DemoScript {
        let down = scene.home.rotation;
        let at = |p: Vector3<f64>| Isometry3::from_parts(Translation3::from(p), down);
        // The knife's edge runs along the tool's x axis: strokes go along it, since a stroke
        // across the blade would sweep its face through the item instead of slicing. (With
        // the tool rotated π about world x, as on the kinematic test cell, this is world x.)
        let edge = {
            let e = down * Vector3::x();
            Vector3::new(e.x, e.y, 0.0)
                .try_normalize(1e-9)
                .unwrap_or_else(Vector3::x)
        };
        let item_top = scene.board_top + scene.item_height;
        let over_item = Vector3::new(scene.item.x, scene.item.y, item_top + 0.02);
        let pin_z = scene.dough_top - 0.004;
        let roll_start = Vector3::new(scene.dough.x - 0.06, scene.dough.y, pin_z);
        let roll_end = Vector3::new(scene.dough.x + 0.06, scene.dough.y, pin_z);
        let cutting = Gains {
            translational: Vector3::new(1500.0, 1500.0, 1500.0),
            rotational: Vector3::repeat(60.0),
            ..Gains::default()
        };
        let seg = |to: Vector3<f64>, duration: f64| Segment::MinJerk {
            to,
            rotate: Vector3::zeros(),
            press: 0.0,
            duration,
        };
        let (start, segments, gains) = match self {
            SkillDemo::Approach => (
                scene.home,
                vec![
                    Segment::Pause { duration: 0.3 },
                    seg(over_item, 2.5),
                    Segment::Pause { duration: 0.3 },
                ],
                Gains::default(),
            ),
            SkillDemo::Retract => (
                at(over_item),
                vec![
                    Segment::Pause { duration: 0.2 },
                    seg(over_item + Vector3::new(0.0, 0.0, 0.1), 1.5),
                    Segment::Pause { duration: 0.2 },
                ],
                Gains::default(),
            ),
            SkillDemo::RollForward | SkillDemo::RollBack => {
                let (a, b) = if self == SkillDemo::RollForward {
                    (roll_start, roll_end)
                } else {
                    (roll_end, roll_start)
                };
                (
                    at(a + Vector3::new(0.0, 0.0, 0.004)),
                    vec![
                        Segment::Pause { duration: 0.2 },
                        Segment::MinJerk {
                            to: a,
                            rotate: Vector3::zeros(),
                            press: 8.0,
                            duration: 0.6,
                        },
                        Segment::MinJerk {
                            to: b,
                            rotate: Vector3::zeros(),
                            press: 12.0,
                            duration: 2.8,
                        },
                        Segment::Pause { duration: 0.2 },
                    ],
                    cutting,
                )
            }
            SkillDemo::CutOff => (
                at(over_item),
                vec![
                    Segment::Pause { duration: 0.3 },
                    // Reach the lemon's skin, then saw down through it to the board.
                    seg(
                        Vector3::new(scene.item.x, scene.item.y, item_top + 0.002),
                        1.2,
                    ),
                    Segment::Saw {
                        stroke: edge * 0.03,
                        cycles: 5,
                        advance: Vector3::new(0.0, 0.0, -(scene.item_height + 0.002)),
                        press: 0.0,
                        // ≈ 6 mm/s: at 1.2 cm/s the simulated lemon's force, swinging with
                        // every stroke, reached 27 N on replay, within a step of the knife
                        // scene's 30 N predictive stop.
                        duration: 10.0,
                    },
                    Segment::Pause { duration: 0.3 },
                ],
                cutting,
            ),
            SkillDemo::CutIn => (
                at(over_item),
                vec![
                    Segment::Pause { duration: 0.3 },
                    seg(
                        Vector3::new(scene.item.x, scene.item.y, item_top + 0.002),
                        1.0,
                    ),
                    // Tilt the blade 20° on the skin, then saw obliquely into the item to half
                    // its height: an unsawn oblique push took 27 N on the simulated lemon,
                    // within a step of the knife scene's 30 N predictive stop.
                    Segment::MinJerk {
                        to: Vector3::new(scene.item.x, scene.item.y, item_top + 0.002),
                        rotate: Vector3::new(20f64.to_radians(), 0.0, 0.0),
                        press: 0.0,
                        duration: 0.8,
                    },
                    Segment::Saw {
                        stroke: edge * 0.03,
                        cycles: 4,
                        advance: Vector3::new(0.0, 0.02, -(0.5 * scene.item_height + 0.002)),
                        press: 0.0,
                        duration: 7.0,
                    },
                    Segment::Pause { duration: 0.3 },
                ],
                cutting,
            ),
            SkillDemo::Shear => (
                at(over_item),
                vec![
                    Segment::Pause { duration: 0.3 },
                    // Touch the surface, dip 3 mm and slide along it.
                    seg(
                        Vector3::new(scene.item.x, scene.item.y, item_top - 0.003) - edge * 0.02,
                        1.2,
                    ),
                    seg(
                        Vector3::new(scene.item.x, scene.item.y, item_top - 0.003) + edge * 0.02,
                        2.0,
                    ),
                    seg(
                        Vector3::new(scene.item.x, scene.item.y, item_top + 0.01) + edge * 0.03,
                        0.8,
                    ),
                    Segment::Pause { duration: 0.3 },
                ],
                cutting,
            ),
            SkillDemo::Slice => (
                // Seed 001's learned slicing action: ≈ 6.3 cm x amplitude, −1.5 cm z.
                at(Vector3::new(scene.item.x, scene.item.y, item_top)),
                vec![
                    Segment::Pause { duration: 0.2 },
                    Segment::Saw {
                        stroke: edge * 0.063,
                        cycles: 1,
                        advance: Vector3::new(0.0, 0.0, -0.015),
                        press: 0.0,
                        duration: 1.6,
                    },
                    Segment::Pause { duration: 0.2 },
                ],
                cutting,
            ),
        };
        DemoScript {
            start,
            segments,
            gains,
            tremor: 1.5e-4,
            tremor_hz: 9.0,
        }
    }
}

/// A [`DemoScript`] played back as a motion generator: the teleoperated arm following the
/// operator's hand.
#[derive(Clone, Debug)]
pub struct ScriptedMotion {
    script: DemoScript,
    elapsed: f64,
    name: String,
}

impl ScriptedMotion {
    /// Plays `script` from its start; the motion reports itself as `demo:<name>`.
    pub fn new(script: DemoScript, name: &str) -> Self {
        ScriptedMotion {
            script,
            elapsed: 0.0,
            name: format!("demo:{name}"),
        }
    }
}

impl MotionGenerator for ScriptedMotion {
    fn step(&mut self, _state: &RobotState, dt: f64) -> Setpoint {
        self.elapsed += dt;
        self.script.setpoint_at(self.elapsed)
    }

    fn status(&self) -> MotionStatus {
        let total = self.script.duration();
        if self.elapsed >= total {
            MotionStatus::Succeeded
        } else {
            MotionStatus::Running {
                progress: self.elapsed / total,
            }
        }
    }

    fn name(&self) -> &str {
        &self.name
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn scripts_are_continuous_and_end_where_they_say() {
        let scene = DemoScene::default();
        for skill in SkillDemo::ALL {
            let script = skill.script(&scene).humanised(3, Variability::default());
            let dt = 1e-3;
            let n = (script.duration() / dt) as usize;
            let mut prev = script.setpoint_at(0.0).pose.translation.vector;
            for k in 1..=n {
                let p = script.setpoint_at(k as f64 * dt).pose.translation.vector;
                // No jumps: at most 0.5 m/s between two samples.
                assert!(
                    (p - prev).norm() < 5e-4,
                    "{skill:?} jumps at {k}: {}",
                    (p - prev).norm()
                );
                prev = p;
            }
        }
    }

    #[test]
    fn the_same_seed_gives_the_same_motion_and_another_seed_differs() {
        let script = SkillDemo::CutOff.script(&DemoScene::default());
        let a = script.humanised(1, Variability::default());
        let b = script.humanised(1, Variability::default());
        let c = script.humanised(2, Variability::default());
        assert_eq!(a, b);
        assert!((a.duration() - c.duration()).abs() > 1e-6);
    }

    #[test]
    fn the_slicing_stroke_has_the_seed_001_amplitude() {
        let script = SkillDemo::Slice.script(&DemoScene::default());
        let xs: Vec<f64> = (0..2000)
            .map(|k| script.setpoint_at(k as f64 * 1e-3).pose.translation.x)
            .collect();
        let amp = xs.iter().cloned().fold(f64::MIN, f64::max)
            - xs.iter().cloned().fold(f64::MAX, f64::min);
        assert!((amp - 0.063).abs() < 1e-3, "{amp}");
    }
}
