//! Guarded moves: approach along a direction until a force threshold is crossed, and press
//! probes that read the material's stiffness from force against indentation. Contact height
//! (thickness) and stiffness are reported through a [`ProbeReading`] the node reads back.

use std::sync::{Arc, Mutex};

use nalgebra::{Isometry3, Translation3, Vector3, Vector6};

use crate::motion::{Gains, MotionGenerator, MotionStatus, Setpoint};
use crate::robot::RobotState;

/// What a probe found. Frames: world; SI units.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ProbeResult {
    /// TCP pose when the contact force first exceeded the threshold (m): the tool's shape
    /// and `contact_wrench` turn it into the point that touched
    /// ([`crate::tool::ToolShape::touch_point`]).
    pub contact: Option<Isometry3<f64>>,
    /// The F/T reading at that moment (`RobotState::wrench`: world frame, about the TCP, N and
    /// N·m): its torque locates the touch along a pin or a blade.
    pub contact_wrench: Option<Vector6<f64>>,
    /// Stiffness along the probe direction: slope of force against indentation, N/m.
    pub stiffness: Option<f64>,
    /// Force at the full indentation depth, N (seed 000's hardness w at 5 mm).
    pub hardness: Option<f64>,
}

/// Shared slot for a probe's result, written by the generator, read by the node.
#[derive(Clone, Debug, Default)]
pub struct ProbeReading(Arc<Mutex<ProbeResult>>);

impl ProbeReading {
    /// A copy of the result so far (default, all `None`, if the lock is poisoned).
    pub fn get(&self) -> ProbeResult {
        self.0.lock().map(|r| *r).unwrap_or_default()
    }

    fn update(&self, f: impl FnOnce(&mut ProbeResult)) {
        if let Ok(mut r) = self.0.lock() {
            f(&mut r);
        }
    }
}

/// Parameters of a guarded move.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GuardedMoveConfig {
    /// Unit direction of motion, world frame.
    pub direction: Vector3<f64>,
    /// Speed, m/s.
    pub speed: f64,
    /// Contact is the measured force component against `direction` above this, N.
    pub threshold: f64,
    /// Fails with `no_contact` after this distance, m.
    pub max_distance: f64,
    /// Feed-forward force along `direction` while moving (hybrid force/position: a small
    /// force keeps the contact gentle and well defined), N.
    pub press: f64,
    /// After contact, press on by this depth and read the stiffness (0: stop at contact), m.
    pub indentation: f64,
    /// Impedance gains of the moving and pressing setpoints.
    pub gains: Gains,
    /// Fails with `force_limit` above this force norm, N.
    pub max_force: f64,
    /// When set, the contact pose reported is the last one at which the resisting force was
    /// still at most this (N, above the sensor's noise, below `threshold`): where the force
    /// began to rise, not where it crossed `threshold`. On a soft material the tool sinks
    /// between the two (0.05–0.2 mm of dough under a pin at 5–10 mm/s); `None`: the pose
    /// at the threshold.
    pub onset: Option<f64>,
}

impl Default for GuardedMoveConfig {
    fn default() -> Self {
        GuardedMoveConfig {
            direction: Vector3::new(0.0, 0.0, -1.0),
            speed: 0.01,
            threshold: 1.0,
            max_distance: 0.2,
            press: 0.0,
            indentation: 0.0,
            gains: Gains {
                translational: Vector3::repeat(1500.0),
                rotational: Vector3::repeat(60.0),
                ..Gains::default()
            },
            max_force: 40.0,
            onset: None,
        }
    }
}

#[derive(Clone, Copy, Debug, PartialEq)]
enum Stage {
    Seeking,
    Pressing { contact: Vector3<f64> },
    Done,
}

/// Number of (indentation, force) samples kept for the stiffness fit; preallocated.
const MAX_SAMPLES: usize = 4096;

/// Moves along a direction until contact, then optionally indents and reads stiffness.
pub struct GuardedMove {
    start: Isometry3<f64>,
    config: GuardedMoveConfig,
    travelled: f64,
    stage: Stage,
    status: MotionStatus,
    reading: ProbeReading,
    samples: Vec<(f64, f64)>,
    last: Setpoint,
    /// The last pose at which the resisting force was at most `onset`.
    quiet: Option<Isometry3<f64>>,
    name: &'static str,
}

impl GuardedMove {
    /// A move from `start` (world frame) along `config.direction` (normalised here; −z when
    /// zero), writing what it finds to `reading`; `name` is the motion's name in telemetry.
    pub fn new(
        start: Isometry3<f64>,
        config: GuardedMoveConfig,
        reading: ProbeReading,
        name: &'static str,
    ) -> Self {
        let direction = config
            .direction
            .try_normalize(1e-12)
            .unwrap_or(Vector3::new(0.0, 0.0, -1.0));
        GuardedMove {
            start,
            config: GuardedMoveConfig {
                direction,
                ..config
            },
            travelled: 0.0,
            stage: Stage::Seeking,
            status: MotionStatus::Running { progress: 0.0 },
            reading,
            samples: Vec::with_capacity(MAX_SAMPLES),
            last: Setpoint::hold(start, config.gains),
            quiet: None,
            name,
        }
    }

    /// Least-squares slope of force against indentation, N/m.
    fn stiffness(&self) -> Option<f64> {
        let n = self.samples.len() as f64;
        if n < 3.0 {
            return None;
        }
        let (sx, sy) = self
            .samples
            .iter()
            .fold((0.0, 0.0), |(a, b), (x, y)| (a + x, b + y));
        let (mx, my) = (sx / n, sy / n);
        let (sxx, sxy) = self.samples.iter().fold((0.0, 0.0), |(a, b), (x, y)| {
            (a + (x - mx) * (x - mx), b + (x - mx) * (y - my))
        });
        (sxx > 0.0).then(|| sxy / sxx)
    }
}

impl MotionGenerator for GuardedMove {
    fn step(&mut self, state: &RobotState, dt: f64) -> Setpoint {
        if !self.status.is_running() {
            return self.last;
        }
        let c = self.config;
        let f = Vector3::new(state.wrench[0], state.wrench[1], state.wrench[2]);
        if f.norm() > c.max_force {
            self.status = MotionStatus::Failed(format!(
                "force_limit: {:.1} N > {:.1} N",
                f.norm(),
                c.max_force
            ));
            self.last = Setpoint::hold(state.tcp, c.gains);
            return self.last;
        }
        // The environment pushes back against the motion: its force along −direction.
        let resisting = -f.dot(&c.direction);
        let measured = state.tcp.translation.vector;
        match self.stage {
            Stage::Seeking if resisting > c.threshold => {
                // The pose where the force began to rise; the wrench at the threshold, whose
                // larger force locates the touch better.
                let pose = match (c.onset, self.quiet) {
                    (Some(_), Some(pose)) => pose,
                    _ => state.tcp,
                };
                self.reading.update(|r| {
                    r.contact = Some(pose);
                    r.contact_wrench = Some(state.wrench);
                });
                if c.indentation > 0.0 {
                    self.stage = Stage::Pressing { contact: measured };
                } else {
                    self.stage = Stage::Done;
                }
            }
            Stage::Seeking => {
                if c.onset.is_some_and(|onset| resisting <= onset) {
                    self.quiet = Some(state.tcp);
                }
                self.travelled += c.speed * dt;
                if self.travelled > c.max_distance {
                    self.status = MotionStatus::Failed(format!(
                        "no_contact: nothing within {:.0} mm",
                        c.max_distance * 1e3
                    ));
                    self.last = Setpoint::hold(state.tcp, c.gains);
                    return self.last;
                }
            }
            Stage::Pressing { contact } => {
                let depth = (measured - contact).dot(&c.direction);
                if self.samples.len() < MAX_SAMPLES {
                    self.samples.push((depth, resisting));
                }
                if depth >= c.indentation {
                    let stiffness = self.stiffness();
                    self.reading.update(|r| {
                        r.stiffness = stiffness;
                        r.hardness = Some(resisting);
                    });
                    self.stage = Stage::Done;
                } else {
                    self.travelled += c.speed * dt;
                }
            }
            Stage::Done => {}
        }
        let moving = !matches!(self.stage, Stage::Done);
        let target = self.start.translation.vector + c.direction * self.travelled;
        let mut sp = Setpoint::hold(
            Isometry3::from_parts(Translation3::from(target), self.start.rotation),
            c.gains,
        );
        if moving {
            let v = c.direction * c.speed;
            sp.twist = Vector6::new(v.x, v.y, v.z, 0.0, 0.0, 0.0);
        }
        let ff = c.direction * c.press;
        sp.wrench = Vector6::new(ff.x, ff.y, ff.z, 0.0, 0.0, 0.0);
        self.status = match self.stage {
            Stage::Done => MotionStatus::Succeeded,
            _ => MotionStatus::Running {
                progress: (self.travelled / c.max_distance).min(1.0),
            },
        };
        self.last = sp;
        sp
    }

    fn status(&self) -> MotionStatus {
        self.status.clone()
    }

    fn name(&self) -> &str {
        self.name
    }
}
