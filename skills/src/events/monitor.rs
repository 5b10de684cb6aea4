//! The cutting event monitor: classifies each robot-state sample as one of the six
//! [`CutEvent`]s from the F/T wrench and the TCP motion alone, with a small state machine
//! (what was touched first, whether a crack ran) and a dwell so the report does not chatter.
//!
//! Signals, per sample (world frame, knife edge e = TCP x, push direction n = TCP z, blade
//! normal y = TCP y):
//! - push force F_n = −f·n (the resistance against the push) and edge force F_e = f·e;
//! - where along the edge the work pushes: the centre of pressure s = τ·y / F_n (a force
//!   along the edge line at s·e has exactly that torque about the TCP);
//! - the depth of the edge at that point along the push direction of the first touch: the
//!   TCP's progress corrected for the blade's rotation (a knife resting on one end of its
//!   edge pivots on the compliant wrist, its TCP dipping while the edge stays);
//! - over windows of `window` and `long_window` seconds inside the current contact: that
//!   depth's change and the change of F_n, whose ratio is the contact's apparent
//!   stiffness;
//! - the rate at which the knife reaches new depth, smoothed over a sawing stroke.
//!
//! Reasoning (seed 001 §5.3.2; the figures come from the food and board models in `sim`):
//! - Contact is a force magnitude threshold with hysteresis.
//! - The board is stiff (≈ 2·10⁵ N/m: the edge stops within 0.1 mm under 20 N), food is
//!   soft (the edge presses a few 10³ N/m, at most ≈ 3·10⁴ N/m for a carrot's full width):
//!   a push force that rises by a newton while the edge has stopped is the board. Not read
//!   while a blade reverses or sticks at the end of a sawing stroke, nor when the edge
//!   force grows with the push: kerf friction turning from the edge to the push at a
//!   standstill looks just as stiff.
//! - An elastic press makes the force grow with progress; a crack running lets the knife
//!   advance with the force bounded (its plateau is the toughness times the edge in
//!   contact): progress without force growth is a crack, and from then on the knife is
//!   slicing while it keeps advancing at the time scale of a stroke (a sawn crack runs in
//!   bursts at the stroke reversals, the knife riding in its kerf in between).
//! - Rubbing without biting (slipping, scraping the item) moves the blade along its edge
//!   without progress, and the force is friction along the edge with little to hold the
//!   push: the board, with friction ≤ 0.4 of its normal force, never looks like that.
//! - Through: something stiff met after the knife was in an item is the board at the bottom
//!   of the kerf; it stays so until the knife is lifted back above where it first touched.

use std::collections::VecDeque;

use nalgebra::Vector3;

use super::CutEvent;
use crate::robot::RobotState;

/// Thresholds of the monitor. SI units; the defaults suit the simulated cell (F/T noise
/// 0.05 N per axis before its 30 Hz filter, a 1–2·10³ N/m Cartesian impedance) and the
/// catalogue foods; a real sensor with more noise raises the force thresholds.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EventMonitorConfig {
    /// Contact starts when the force magnitude exceeds this, N: 6.5 σ of the filtered
    /// sensor noise (0.05 N per axis through the 30 Hz filter at 1 kHz is 0.015 N).
    pub contact_force: f64,
    /// Contact ends when the force magnitude falls below this, N (hysteresis: the force
    /// of a light touch fluctuates around one threshold; noise alone exceeds it in ~1 %
    /// of samples, which the dwell absorbs).
    pub release_force: f64,
    /// Window over which progress and force change are compared, s. At least the arm's
    /// mechanical time constant √(m/K) ≈ 40 ms: over a shorter window a force drop (a crack
    /// running) looks stiff because the arm's inertia has not let the knife follow yet.
    pub window: f64,
    /// A second, longer window for the stiffness, s: an arm that comes down slowly onto the
    /// board (a few mm/s against 1.5·10³ N/m) raises the force by a few newtons a second,
    /// less than `min_force_step` in the short window.
    pub long_window: f64,
    /// Progress along the push over the window that counts as advancing, m, with the edge
    /// still moving at this per window (0.1 mm in 40 ms is 2.5 mm/s, slower than any cut
    /// and far above the TCP jitter of a held pose).
    pub min_progress: f64,
    /// Rise of the push force over the window below which no stiffness is read, N (≫ the
    /// filtered noise; an arm pressing on at 1.5·10³ N/m × 6 mm/s adds 0.36 N in 40 ms).
    pub min_force_step: f64,
    /// Apparent stiffness above which the knife is on something rigid, N/m: between the
    /// stiffest food (≈ 3·10⁴ N/m, a carrot's full width elastically) and the board
    /// (≈ 2·10⁵ N/m), about their geometric mean.
    pub board_stiffness: f64,
    /// Progress shows a crack only while the force grows by less than this per metre,
    /// N/m: above the flank friction a deepening kerf adds (≈ 2·10² N/m for an apple), below
    /// the elastic press of produce (≥ 10³ N/m past the first 0.1 mm).
    pub slicing_stiffness: f64,
    /// …and by less than this fraction of the secant stiffness F_n/δ of the press since the
    /// first touch (δ its depth): an elastic press grows at least as F/δ, so a soft item
    /// (tofu: 3·10² N/m) is still told from a crack running through it.
    pub elastic_fraction: f64,
    /// A stiff reading counts only while the edge is this slow along the push, m/s: on the
    /// board it has stopped, whereas kerf friction that builds up as a paused knife starts
    /// to move (Coulomb friction: a force step over micrometres) comes with it moving.
    pub stop_speed: f64,
    /// Time constant of the smoothed rate at which the knife reaches new depth, s: a quarter
    /// second, half the period of a 2 Hz sawing stroke, over which a crack that runs in
    /// bursts is still running.
    pub rate_time_constant: f64,
    /// Once a crack was seen the knife is slicing while it reaches new depth at a smoothed
    /// rate of at least this, m/s (1 mm/s, slower than any cut)…
    pub slicing_rate: f64,
    /// …and until the rate falls below this, m/s.
    pub stopped_rate: f64,
    /// Edge speed above which the blade slides along its edge, m/s…
    pub slide_speed: f64,
    /// …and it is still sliding this long after, s (a sawing stroke's reversal).
    pub slide_hold: f64,
    /// A blade that slid faster than this along its edge, m/s, and is now slower is
    /// reversing its stroke, and no stiffness is read: the kerf's Coulomb friction, which
    /// follows the direction of sliding, turns from along the edge to against the push at
    /// constant depth while the blade sticks, which reads like a rigid contact…
    pub reversal_speed: f64,
    /// …for up to this long after it last slid that fast, s (a blade can stick for a few
    /// tenths of a second at the reversal before the arm drags it on).
    pub reversal_hold: f64,
    /// A stiff reading counts only when the edge force grew by at most this multiple of the
    /// push force's rise over the window (see `update`).
    pub tangential_ratio: f64,
    /// The blade rubs without biting when the edge force is at least this multiple of the
    /// push force (friction carries the contact; on the board it is ≤ 0.4).
    pub slip_ratio: f64,
    /// Largest distance of the centre of pressure from the TCP along the edge, m (half the
    /// longest blade): a torque reading that puts it further is noise on a small F_n.
    pub max_lever: f64,
    /// A new event is reported once it has been the candidate this long, s. `on_board` and
    /// `through` are then latched until the knife leaves the board or the item.
    pub dwell: f64,
    /// The knife has left the item once it is this far above where it first touched, m.
    pub leave_margin: f64,
}

impl Default for EventMonitorConfig {
    fn default() -> Self {
        EventMonitorConfig {
            contact_force: 0.1,
            release_force: 0.05,
            window: 0.04,
            long_window: 0.2,
            min_progress: 1.0e-4,
            min_force_step: 0.2,
            board_stiffness: 7.0e4,
            slicing_stiffness: 300.0,
            elastic_fraction: 0.5,
            stop_speed: 2.0e-3,
            rate_time_constant: 0.25,
            slicing_rate: 1.0e-3,
            stopped_rate: 0.5e-3,
            slide_speed: 5.0e-3,
            slide_hold: 0.05,
            reversal_speed: 0.03,
            reversal_hold: 0.3,
            tangential_ratio: 1.0,
            slip_ratio: 1.0,
            max_lever: 0.15,
            dwell: 0.01,
            leave_margin: 5.0e-4,
        }
    }
}

impl EventMonitorConfig {
    /// Checks that every threshold is finite and ordered; names the first that is not.
    pub fn validate(&self) -> Result<(), String> {
        let positive = [
            ("contact_force", self.contact_force),
            ("window", self.window),
            ("long_window", self.long_window),
            ("min_progress", self.min_progress),
            ("min_force_step", self.min_force_step),
            ("board_stiffness", self.board_stiffness),
            ("slicing_stiffness", self.slicing_stiffness),
            ("elastic_fraction", self.elastic_fraction),
            ("stop_speed", self.stop_speed),
            ("rate_time_constant", self.rate_time_constant),
            ("slicing_rate", self.slicing_rate),
            ("slide_speed", self.slide_speed),
            ("reversal_speed", self.reversal_speed),
            ("reversal_hold", self.reversal_hold),
            ("tangential_ratio", self.tangential_ratio),
            ("slip_ratio", self.slip_ratio),
            ("max_lever", self.max_lever),
        ];
        for (name, v) in positive {
            if !(v.is_finite() && v > 0.0) {
                return Err(format!("{name} must be finite and > 0, got {v}"));
            }
        }
        for (name, v) in [
            ("release_force", self.release_force),
            ("stopped_rate", self.stopped_rate),
            ("slide_hold", self.slide_hold),
            ("dwell", self.dwell),
            ("leave_margin", self.leave_margin),
        ] {
            if !(v.is_finite() && v >= 0.0) {
                return Err(format!("{name} must be finite and ≥ 0, got {v}"));
            }
        }
        if self.release_force > self.contact_force {
            return Err(format!(
                "release_force {} N above contact_force {} N",
                self.release_force, self.contact_force
            ));
        }
        if self.stopped_rate > self.slicing_rate {
            return Err("stopped_rate must not exceed slicing_rate".into());
        }
        if self.slicing_stiffness >= self.board_stiffness {
            return Err("slicing_stiffness must be below board_stiffness".into());
        }
        Ok(())
    }
}

/// What the monitor read from one sample, for telemetry and tests.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MonitorReading {
    /// The reported (debounced) event.
    pub event: CutEvent,
    /// What this sample alone suggested (before the dwell).
    pub candidate: CutEvent,
    /// Push force F_n, N (positive when the work resists the push).
    pub push_force: f64,
    /// Force along the edge, N.
    pub edge_force: f64,
    /// Centre of pressure along the edge from the TCP, m (0 without contact).
    pub lever: f64,
    /// Progress along the push since the first touch of the current engagement, m.
    pub depth: f64,
    /// Smoothed rate at which the knife reaches new depth, m/s.
    pub rate: f64,
    /// Apparent contact stiffness over the window, N/m, when one was read.
    pub stiffness: Option<f64>,
}

impl MonitorReading {
    fn idle() -> Self {
        MonitorReading {
            event: CutEvent::InAir,
            candidate: CutEvent::InAir,
            push_force: 0.0,
            edge_force: 0.0,
            lever: 0.0,
            depth: 0.0,
            rate: 0.0,
            stiffness: None,
        }
    }
}

#[derive(Clone, Copy, Debug)]
struct Sample {
    time: f64,
    /// Depth of the edge at the contact location (see `Engagement::depth`), m.
    depth: f64,
    push_force: f64,
    edge_force: f64,
}

/// What the knife has touched since it last came down from the air.
#[derive(Clone, Copy, Debug, Default)]
struct Engagement {
    /// The push direction when the knife first touched: depths are measured along it.
    push: Vector3<f64>,
    /// How far the edge point where the work pushes has gone along `push` since the last
    /// sample before the first contact (the surface), m: a blade pivoting on one end of
    /// its edge does not move that end while its TCP dips.
    depth: f64,
    /// The deepest `depth` reached in this engagement, m: the crack front is (about) where
    /// the edge got to, so only going deeper than this can advance it; a knife bouncing in
    /// its kerf does not.
    deepest: f64,
    /// An item-like reading (elastic press, cutting, rubbing, a soft lasting contact) was
    /// seen.
    item: bool,
    /// A stiff reading was seen.
    stiff_seen: bool,
    /// Progress without force growth was seen: a crack runs in this item.
    cracked: bool,
    /// The smoothed progress rate says the crack is running (with hysteresis).
    running: bool,
    /// Reported `on_board`: the knife came down on the bare board.
    board: bool,
    /// Reported `through`: the board was met through an item.
    through: bool,
}

/// Room kept for the windows' samples (at 1 kHz, a 200 ms window is 201 samples); more only
/// allocate if samples come faster or the window is longer.
const HISTORY_CAPACITY: usize = 256;

/// The event monitor. Feed it every sample (any rate from 100 Hz to 1 kHz; the windows and
/// dwell are in seconds) with [`EventMonitor::update`].
#[derive(Clone, Debug)]
pub struct EventMonitor {
    config: EventMonitorConfig,
    /// Samples of the current contact, oldest first, spanning at least the window.
    history: VecDeque<Sample>,
    event: CutEvent,
    /// The candidate waiting out its dwell, and when it first appeared.
    pending: Option<(CutEvent, f64)>,
    in_contact: bool,
    engagement: Option<Engagement>,
    /// The last sample's time and TCP position (the touch point when contact starts).
    last: Option<(f64, Vector3<f64>)>,
    /// Smoothed rate at which the knife reaches new depth in this engagement, m/s.
    rate: f64,
    /// Time of the last sample at which the blade slid along its edge, s.
    slid_at: f64,
    /// …and at which it slid faster than the reversal speed, s.
    fast_at: f64,
    reading: MonitorReading,
}

impl EventMonitor {
    /// A monitor with `config` (checked: see [`EventMonitorConfig::validate`]).
    pub fn new(config: EventMonitorConfig) -> Result<Self, String> {
        config.validate()?;
        Ok(EventMonitor {
            config,
            history: VecDeque::with_capacity(HISTORY_CAPACITY),
            event: CutEvent::InAir,
            pending: None,
            in_contact: false,
            engagement: None,
            last: None,
            rate: 0.0,
            slid_at: f64::NEG_INFINITY,
            fast_at: f64::NEG_INFINITY,
            reading: MonitorReading::idle(),
        })
    }

    /// The thresholds it was built with.
    pub fn config(&self) -> &EventMonitorConfig {
        &self.config
    }

    /// The event reported after the last sample.
    pub fn event(&self) -> CutEvent {
        self.event
    }

    /// The last sample's reading.
    pub fn reading(&self) -> &MonitorReading {
        &self.reading
    }

    /// Forgets everything: the knife is taken to be in the air.
    pub fn reset(&mut self) {
        self.history.clear();
        self.event = CutEvent::InAir;
        self.pending = None;
        self.in_contact = false;
        self.engagement = None;
        self.last = None;
        self.rate = 0.0;
        self.slid_at = f64::NEG_INFINITY;
        self.fast_at = f64::NEG_INFINITY;
        self.reading = MonitorReading::idle();
    }

    /// Classifies one sample and returns the reported event. A sample that is not newer than
    /// the last one, or holds a non-finite value, changes nothing.
    pub fn update(&mut self, state: &RobotState) -> CutEvent {
        let time = state.time;
        let finite = time.is_finite()
            && state.wrench.iter().all(|v| v.is_finite())
            && state.tcp_twist.iter().all(|v| v.is_finite())
            && state.tcp.translation.vector.iter().all(|v| v.is_finite());
        if !finite || self.last.is_some_and(|(t, _)| time <= t) {
            return self.event;
        }
        let c = self.config;
        let edge = state.tcp.rotation * Vector3::x();
        let normal = state.tcp.rotation * Vector3::y();
        let push = state.tcp.rotation * Vector3::z();
        let position = state.tcp.translation.vector;
        let force = state.wrench.fixed_rows::<3>(0).into_owned();
        let torque = state.wrench.fixed_rows::<3>(3).into_owned();
        let velocity = state.tcp_twist.fixed_rows::<3>(0).into_owned();
        let omega = state.tcp_twist.fixed_rows::<3>(3).into_owned();
        let push_force = -force.dot(&push);
        let edge_force = force.dot(&edge);
        let magnitude = force.norm();
        let previous = self.last.replace((time, position));
        let dt = previous.map_or(0.0, |(t, _)| time - t);

        let threshold = if self.in_contact {
            c.release_force
        } else {
            c.contact_force
        };
        let contact = magnitude > threshold;
        // Where along the edge the work pushes (0, the TCP, when it hardly pushes).
        let lever = if contact && push_force > c.contact_force {
            (torque.dot(&normal) / push_force).clamp(-c.max_lever, c.max_lever)
        } else {
            0.0
        };
        if contact && !self.in_contact {
            // A new contact: its window starts here. A new engagement starts at the last
            // sample before it, where the surface was not yet pressed.
            self.history.clear();
            if self.engagement.is_none() {
                self.engagement = Some(Engagement {
                    push,
                    ..Engagement::default()
                });
                self.rate = 0.0;
            }
        }
        self.in_contact = contact;
        let edge_speed = velocity.dot(&edge);
        if edge_speed.abs() >= c.slide_speed {
            self.slid_at = time;
        }
        if edge_speed.abs() >= c.reversal_speed {
            self.fast_at = time;
        }
        let sliding = time - self.slid_at <= c.slide_hold + 1e-9;
        let reversing =
            edge_speed.abs() < c.reversal_speed && time - self.fast_at <= c.reversal_hold + 1e-9;
        // Speed along the first push direction of the edge point where the work pushes: the
        // TCP's and the blade's rotation about it (ω × s·e).
        let mut contact_speed = velocity.dot(&push);
        if let Some(e) = self.engagement.as_mut() {
            let n0 = e.push;
            contact_speed = (velocity + omega.cross(&edge) * lever).dot(&n0);
            let moved = previous.map_or(0.0, |(_, p)| (position - p).dot(&n0));
            e.depth += moved + (contact_speed - velocity.dot(&n0)) * dt;
            let deeper = (e.depth - e.deepest).max(0.0);
            e.deepest += deeper;
            if dt > 0.0 {
                let alpha = 1.0 - (-dt / c.rate_time_constant).exp();
                self.rate += (deeper / dt - self.rate) * alpha;
            }
        }

        let mut stiffness = None;
        let candidate = if contact {
            let engagement = self.engagement.get_or_insert(Engagement {
                push,
                ..Engagement::default()
            });
            let depth = engagement.depth;
            self.history.push_back(Sample {
                time,
                depth,
                push_force,
                edge_force,
            });
            // Keep the newest sample at least a long window old, drop older.
            while self.history.len() > 2 && self.history[1].time <= time - c.long_window {
                self.history.pop_front();
            }
            // The references: the newest samples at least a window (a long window) old, or
            // the first of this contact while it is younger.
            let older_than = |age: f64| {
                (self.history.len() >= 2).then(|| {
                    self.history
                        .iter()
                        .rev()
                        .find(|r| r.time <= time - age + 1e-9)
                        .copied()
                        .unwrap_or(self.history[0])
                })
            };
            let (reference, long_reference) = (older_than(c.window), older_than(c.long_window));
            let rubbing = edge_force.abs() >= c.slip_ratio * push_force.max(0.0);
            // Progress of the edge at the contact point over the window, and the change of
            // the push force.
            let change = |r: Sample| (depth - r.depth, push_force - r.push_force);
            let window = reference.map(change);
            if let Some((ds, df)) = window {
                if ds.abs() > 1e-9 {
                    stiffness = Some(df / ds);
                }
            }
            // Stiff: the push force rose while the edge barely moved, and it has stopped.
            // Only a rise counts: a force that falls without motion is friction vanishing
            // as the knife stops, or an arm easing off, not a harder surface. And only a
            // push: a blade stuck in its kerf while the arm drags it along loads the flesh
            // along the edge at a standstill, its friction turning between the edge and the
            // push, whereas the board's reaction is a push with little along the edge (an
            // edge force that falls is kerf friction fading as the blade stops sliding).
            let stopped = contact_speed.abs() <= c.stop_speed;
            let stiff_over = |r: Option<Sample>| {
                r.is_some_and(|r| {
                    let (ds, df) = change(r);
                    let edge_growth = edge_force.abs() - r.edge_force.abs();
                    df >= c.min_force_step
                        && ds.abs() * c.board_stiffness <= df
                        && edge_growth <= c.tangential_ratio * df
                })
            };
            let stiff =
                stopped && !reversing && (stiff_over(reference) || stiff_over(long_reference));
            // Advancing: over the window, and still now (a force that drops after the
            // knife has stopped is an unload, not a crack).
            // Advancing over the window, and still now: a force that drops after the knife
            // has stopped is an unload, not a crack.
            let advance = window.filter(|(ds, _)| {
                contact_speed * c.window >= c.min_progress && *ds >= c.min_progress
            });
            let advancing = advance.is_some();
            let elastic = advance.is_some_and(|(ds, df)| {
                let secant = if depth > 0.0 {
                    push_force.max(0.0) / depth
                } else {
                    f64::INFINITY
                };
                df >= ds * c.slicing_stiffness.min(c.elastic_fraction * secant)
            });
            // A contact that has lasted a long window without ever reading stiff is not the
            // board, which a pressing arm shows within it.
            engagement.stiff_seen |= stiff;
            let lasting = self
                .history
                .front()
                .is_some_and(|f| time - f.time >= c.long_window);
            if lasting && !engagement.stiff_seen {
                engagement.item = true;
            }
            if advancing {
                engagement.item = true;
                engagement.cracked |= !elastic;
            }
            engagement.running = engagement.cracked
                && if engagement.running {
                    self.rate >= c.stopped_rate
                } else {
                    self.rate >= c.slicing_rate
                };
            if engagement.through {
                CutEvent::Through
            } else if engagement.board {
                CutEvent::OnBoard
            } else if stiff {
                // Latched once reported (see `commit`).
                if engagement.item {
                    CutEvent::Through
                } else {
                    CutEvent::OnBoard
                }
            } else if engagement.running {
                CutEvent::Slicing
            } else if sliding && rubbing {
                engagement.item = true;
                CutEvent::Slipping
            } else if engagement.item {
                // Touching an item without a crack running: a press, a pause in the kerf.
                CutEvent::OnItem
            } else {
                // Nothing yet tells the board from an item (too few samples, or a contact
                // that neither gives nor stiffens): keep what was reported.
                self.event
            }
        } else {
            self.history.clear();
            match self.engagement {
                Some(e) if e.depth < -c.leave_margin => {
                    // Back above where it first touched: out of the item (or off the board).
                    self.engagement = None;
                    CutEvent::InAir
                }
                Some(e) if e.through => CutEvent::Through,
                Some(e) if e.board => {
                    // Lifted off the board: the board engagement ends with the contact.
                    self.engagement = None;
                    CutEvent::InAir
                }
                _ => CutEvent::InAir,
            }
        };

        self.commit(candidate, time);
        self.reading = MonitorReading {
            event: self.event,
            candidate,
            push_force,
            edge_force,
            lever,
            depth: self.engagement.map_or(0.0, |e| e.depth.max(0.0)),
            rate: self.rate,
            stiffness,
        };
        self.event
    }

    /// Reports `candidate` once it has lasted the dwell; reporting `through` or `on_board`
    /// latches it for the rest of the engagement.
    fn commit(&mut self, candidate: CutEvent, time: f64) {
        if candidate == self.event {
            self.pending = None;
            return;
        }
        let since = match self.pending {
            Some((c, since)) if c == candidate => since,
            _ => {
                self.pending = Some((candidate, time));
                time
            }
        };
        if time - since < self.config.dwell - 1e-9 {
            return;
        }
        self.event = candidate;
        self.pending = None;
        if let Some(e) = self.engagement.as_mut() {
            match candidate {
                CutEvent::Through => e.through = true,
                CutEvent::OnBoard => e.board = true,
                _ => {}
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector6};

    /// A knife pointing down (TCP z = −world z), its edge along world x, at height `z`,
    /// moving at `vz` (up positive) and `vx` along the edge, feeling an upward force `fz`
    /// and a force `fx` along the edge.
    fn state(t: f64, z: f64, vz: f64, vx: f64, fz: f64, fx: f64) -> RobotState {
        let down = UnitQuaternion::from_euler_angles(std::f64::consts::PI, 0.0, 0.0);
        RobotState {
            time: t,
            q: Default::default(),
            dq: Default::default(),
            tcp: Isometry3::from_parts(Translation3::new(0.4, 0.0, z), down),
            tcp_twist: Vector6::new(vx, 0.0, vz, 0.0, 0.0, 0.0),
            wrench: Vector6::new(fx, 0.0, fz, 0.0, 0.0, 0.0),
        }
    }

    /// Drives a monitor through a piecewise profile sampled every `dt`: each phase gives
    /// its duration and, as functions of the time in the phase, z, fz and the edge motion.
    struct Profile {
        monitor: EventMonitor,
        t: f64,
        z: f64,
        dt: f64,
    }

    impl Profile {
        fn new(dt: f64) -> Self {
            Profile {
                monitor: EventMonitor::new(EventMonitorConfig::default()).unwrap(),
                t: 0.0,
                z: 0.10,
                dt,
            }
        }

        /// Runs `duration` s descending at `vz` with force `f(depth_in_phase)` and edge
        /// motion `vx`, edge force `fx`; returns the events seen, in order, deduplicated.
        fn phase(
            &mut self,
            duration: f64,
            vz: f64,
            vx: f64,
            f: impl Fn(f64) -> f64,
            fx: f64,
        ) -> Vec<CutEvent> {
            let z0 = self.z;
            let mut seen = Vec::new();
            let n = (duration / self.dt).round() as usize;
            for _ in 0..n {
                self.t += self.dt;
                self.z += vz * self.dt;
                let e = self
                    .monitor
                    .update(&state(self.t, self.z, vz, vx, f(z0 - self.z), fx));
                if seen.last() != Some(&e) {
                    seen.push(e);
                }
            }
            seen
        }
    }

    /// In air, then an item pressed elastically (2·10³ N/m), a crack running at 4 N with a
    /// little friction growth, the board (2·10⁵ N/m), and lifted out: at 1 kHz and 100 Hz.
    #[test]
    fn a_cut_reads_air_item_slicing_through_and_air_again_at_both_rates() {
        for dt in [1e-3, 1e-2] {
            let mut p = Profile::new(dt);
            assert_eq!(
                p.phase(0.5, -0.01, 0.0, |_| 0.0, 0.0),
                vec![CutEvent::InAir]
            );
            // 2 mm elastic press to 4 N.
            let press = p.phase(0.2, -0.01, 0.0, |d| 2.0e3 * d, 0.0);
            assert_eq!(press.last(), Some(&CutEvent::OnItem), "{dt}: {press:?}");
            let slicing = p.phase(1.0, -0.01, 0.0, |d| 4.0 + 100.0 * d, 0.0);
            assert_eq!(
                slicing.last(),
                Some(&CutEvent::Slicing),
                "{dt}: {slicing:?}"
            );
            // The board: the knife stops, the force climbs 20 N/s at 10 µm/s of give.
            let board = p.phase(0.5, -1e-5, 0.0, |d| 5.0 + 2.0e6 * d, 0.0);
            // On the way, while the window still holds the cut's progress, the knife
            // pressing without advancing reads as on the item.
            assert_eq!(board.last(), Some(&CutEvent::Through), "{dt}: {board:?}");
            assert!(
                board
                    .iter()
                    .all(|e| matches!(e, CutEvent::Slicing | CutEvent::OnItem | CutEvent::Through)),
                "{dt}: {board:?}"
            );
            // Lifted: force gone, still in the kerf, then above the first touch.
            let lift = p.phase(0.4, 0.05, 0.0, |_| 0.0, 0.0);
            assert_eq!(lift, vec![CutEvent::Through, CutEvent::InAir], "{dt}");
        }
    }

    #[test]
    fn coming_down_on_the_board_is_on_board_and_scraping_it_stays_so() {
        for dt in [1e-3, 1e-2] {
            let mut p = Profile::new(dt);
            p.phase(0.3, -0.01, 0.0, |_| 0.0, 0.0);
            let hit = p.phase(0.3, -5e-6, 0.0, |d| 1.0 + 4.0e6 * d, 0.0);
            assert_eq!(hit.last(), Some(&CutEvent::OnBoard), "{dt}: {hit:?}");
            assert!(!hit.contains(&CutEvent::Through));
            // Scraping along the edge with friction 0.4 × 7 N.
            let scrape = p.phase(0.5, 0.0, 0.05, |_| 7.0, -2.8);
            assert_eq!(scrape, vec![CutEvent::OnBoard], "{dt}");
        }
    }

    #[test]
    fn rubbing_along_the_edge_without_progress_is_slipping() {
        for dt in [1e-3, 1e-2] {
            let mut p = Profile::new(dt);
            p.phase(0.3, -0.01, 0.0, |_| 0.0, 0.0);
            p.phase(0.2, -0.01, 0.0, |d| 2.0e3 * d, 0.0);
            // Drawn along the edge at 5 cm/s with 0.8 N of friction, no push force left.
            let slip = p.phase(0.5, 0.0, 0.05, |_| 0.1, -0.8);
            assert_eq!(slip.last(), Some(&CutEvent::Slipping), "{dt}: {slip:?}");
            // Stopped there, touching still: on the item.
            let rest = p.phase(0.2, 0.0, 0.0, |_| 0.15, 0.0);
            assert_eq!(rest.last(), Some(&CutEvent::OnItem), "{dt}: {rest:?}");
        }
    }

    #[test]
    fn a_single_noisy_sample_does_not_change_the_report() {
        let mut p = Profile::new(1e-3);
        p.phase(0.3, -0.01, 0.0, |_| 0.0, 0.0);
        // One 1 N spike in the air.
        let spike = p.phase(0.001, 0.0, 0.0, |_| 1.0, 0.0);
        let after = p.phase(0.1, 0.0, 0.0, |_| 0.0, 0.0);
        assert_eq!(spike, vec![CutEvent::InAir]);
        assert_eq!(after, vec![CutEvent::InAir]);
    }

    #[test]
    fn stale_and_non_finite_samples_are_ignored_and_bad_configs_refused() {
        let mut m = EventMonitor::new(EventMonitorConfig::default()).unwrap();
        assert_eq!(
            m.update(&state(1.0, 0.1, 0.0, 0.0, 0.0, 0.0)),
            CutEvent::InAir
        );
        assert_eq!(
            m.update(&state(f64::NAN, 0.1, 0.0, 0.0, 5.0, 0.0)),
            CutEvent::InAir
        );
        assert_eq!(
            m.update(&state(0.5, 0.1, 0.0, 0.0, 5.0, 0.0)),
            CutEvent::InAir
        );
        let bad = EventMonitorConfig {
            release_force: 1.0,
            ..EventMonitorConfig::default()
        };
        assert!(EventMonitor::new(bad)
            .unwrap_err()
            .contains("release_force"));
        let nan = EventMonitorConfig {
            window: f64::NAN,
            ..EventMonitorConfig::default()
        };
        assert!(EventMonitor::new(nan).unwrap_err().contains("window"));
    }
}
