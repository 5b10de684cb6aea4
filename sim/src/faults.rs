//! Faults a real cell sees, injected into the simulated one (a scene's `faults:` section, or a
//! random schedule from a seed): dropped and blank camera frames, an occluded marker, a biased
//! or spiking F/T sensor, the arm's reflex stop, a shaken board. Each acts from `at` (s) for
//! `duration` (s) on what the tree perceives or on the arm, never on the world's truth, so a
//! run with faults is judged as any other.

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};

use crate::scene::Disturbance;

/// What goes wrong.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Deserialize, schemars::JsonSchema, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum FaultKind {
    /// The camera delivers no frame (`capture` fails with `dropped_frame`).
    DropFrames,
    /// The camera delivers black frames (an exposure or cable fault).
    BlankFrames,
    /// Something stands between the camera and marker `marker` (the board's by default).
    OccludeMarker,
    /// The F/T sensor reads `force` (N, world frame) more than the contact pushes.
    ForceBias,
    /// The F/T sensor reads `force` more for one control step (an electrical spike).
    ForceSpike,
    /// The arm's own reflex stops it, as Franka's does on a collision it believes it felt:
    /// the running motion fails with `reflex_stop` and the arm holds until `recover`.
    ReflexStop,
    /// The board is pushed by `move` (m, world frame) over `duration`.
    ShakeBoard,
}

impl FaultKind {
    /// Every kind, in declaration order.
    pub const ALL: [FaultKind; 7] = [
        FaultKind::DropFrames,
        FaultKind::BlankFrames,
        FaultKind::OccludeMarker,
        FaultKind::ForceBias,
        FaultKind::ForceSpike,
        FaultKind::ReflexStop,
        FaultKind::ShakeBoard,
    ];
}

/// One fault of a scene's `faults:` list.
#[derive(Clone, Copy, Debug, PartialEq, Deserialize, schemars::JsonSchema, Serialize)]
#[serde(deny_unknown_fields)]
pub struct Fault {
    /// What goes wrong: `drop_frames`, `blank_frames`, `occlude_marker`, `force_bias`,
    /// `force_spike`, `reflex_stop` or `shake_board`.
    pub kind: FaultKind,
    /// Start, s of simulated time, in [0, 1e6].
    #[serde(deserialize_with = "crate::scene::time")]
    pub at: f64,
    /// How long it lasts, s, in [0, 1e6]; default 0 (an instant: one control step). A spike
    /// and a reflex stop are instants.
    #[serde(default, deserialize_with = "crate::scene::time")]
    pub duration: f64,
    /// The sensor's extra reading (`force_bias`, `force_spike`), N.
    #[serde(default, deserialize_with = "crate::scene::finite3")]
    pub force: [f64; 3],
    /// The board's displacement (`shake_board`), m.
    #[serde(default, rename = "move", deserialize_with = "crate::scene::finite3")]
    pub board_move: [f64; 3],
    /// The occluded marker's id (`occlude_marker`); `None`: the board's.
    #[serde(default)]
    pub marker: Option<i32>,
}

impl Fault {
    /// Whether the fault acts at `t` (s). An instant acts on the step that reaches `at`.
    pub fn active(&self, t: f64, dt: f64) -> bool {
        if self.duration > 0.0 {
            t >= self.at && t < self.at + self.duration
        } else {
            t >= self.at && t < self.at + dt
        }
    }

    /// The board push of a `shake_board`, as the furniture's scripted disturbance.
    pub fn disturbance(&self) -> Option<Disturbance> {
        (self.kind == FaultKind::ShakeBoard).then(|| Disturbance {
            at: self.at,
            move_board: self.board_move,
            duration: self.duration.max(0.05),
        })
    }
}

/// A random schedule of `count` faults between `from` and `to` s, from `seed`: every kind
/// equally likely, with magnitudes a real cell sees (frames lost for 0.5–3 s, a marker hidden
/// for 1–5 s, a 1–3 N bias for 1–5 s, a 5–15 N spike, a 1–2 cm shove of the board).
pub fn random_schedule(seed: u64, count: usize, from: f64, to: f64) -> Vec<Fault> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed ^ 0xfa17_5eed);
    let mut faults: Vec<Fault> = (0..count)
        .map(|_| {
            let kind = FaultKind::ALL[rng.random_range(0..FaultKind::ALL.len())];
            let at = rng.random_range(from..to);
            let sign = if rng.random_bool(0.5) { 1.0 } else { -1.0 };
            let (duration, force, board_move) = match kind {
                FaultKind::DropFrames | FaultKind::BlankFrames => {
                    (rng.random_range(0.5..3.0), [0.0; 3], [0.0; 3])
                }
                FaultKind::OccludeMarker => (rng.random_range(1.0..5.0), [0.0; 3], [0.0; 3]),
                FaultKind::ForceBias => (
                    rng.random_range(1.0..5.0),
                    [0.0, 0.0, sign * rng.random_range(1.0..3.0)],
                    [0.0; 3],
                ),
                FaultKind::ForceSpike => (0.0, [0.0, 0.0, rng.random_range(5.0..15.0)], [0.0; 3]),
                FaultKind::ReflexStop => (0.0, [0.0; 3], [0.0; 3]),
                FaultKind::ShakeBoard => {
                    let d = rng.random_range(0.01..0.02);
                    let a = rng.random_range(0.0..std::f64::consts::TAU);
                    (0.3, [0.0; 3], [d * a.cos(), d * a.sin(), 0.0])
                }
            };
            Fault {
                kind,
                at,
                duration,
                force,
                board_move,
                marker: None,
            }
        })
        .collect();
    faults.sort_by(|a, b| a.at.total_cmp(&b.at));
    faults
}

/// The faults of a cell, asked each step.
#[derive(Clone, Debug, Default)]
pub struct Faults {
    list: Vec<Fault>,
}

impl Faults {
    /// The schedule `list` (any order).
    pub fn new(list: Vec<Fault>) -> Self {
        Faults { list }
    }

    /// Whether there are no faults at all.
    pub fn is_empty(&self) -> bool {
        self.list.is_empty()
    }

    /// The faults of `kind` acting at `t`.
    pub fn acting(&self, kind: FaultKind, t: f64, dt: f64) -> impl Iterator<Item = &Fault> {
        self.list
            .iter()
            .filter(move |f| f.kind == kind && f.active(t, dt))
    }

    /// What the F/T sensor reads on top of the contact at `t`, N.
    pub fn sensor_offset(&self, t: f64, dt: f64) -> [f64; 3] {
        let mut offset = [0.0; 3];
        for f in self.acting(FaultKind::ForceBias, t, dt).chain(self.acting(
            FaultKind::ForceSpike,
            t,
            dt,
        )) {
            for (o, x) in offset.iter_mut().zip(f.force) {
                *o += x;
            }
        }
        offset
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_fault_acts_over_its_span_and_an_instant_on_one_step() {
        let bias = Fault {
            kind: FaultKind::ForceBias,
            at: 2.0,
            duration: 1.0,
            force: [0.0, 0.0, 2.0],
            board_move: [0.0; 3],
            marker: None,
        };
        let spike = Fault {
            kind: FaultKind::ForceSpike,
            at: 2.5,
            duration: 0.0,
            force: [0.0, 0.0, 10.0],
            ..bias
        };
        let faults = Faults::new(vec![bias, spike]);
        assert_eq!(faults.sensor_offset(1.999, 1e-3), [0.0; 3]);
        assert_eq!(faults.sensor_offset(2.0, 1e-3), [0.0, 0.0, 2.0]);
        assert_eq!(faults.sensor_offset(2.5, 1e-3), [0.0, 0.0, 12.0]);
        assert_eq!(faults.sensor_offset(2.5015, 1e-3), [0.0, 0.0, 2.0]);
        assert_eq!(faults.sensor_offset(3.0, 1e-3), [0.0; 3]);
    }

    #[test]
    fn a_random_schedule_depends_on_its_seed_alone_and_stays_in_its_window() {
        let a = random_schedule(7, 6, 5.0, 100.0);
        assert_eq!(a, random_schedule(7, 6, 5.0, 100.0));
        assert_ne!(a, random_schedule(8, 6, 5.0, 100.0));
        assert_eq!(a.len(), 6);
        assert!(a.windows(2).all(|w| w[0].at <= w[1].at));
        assert!(a.iter().all(|f| (5.0..100.0).contains(&f.at)));
        let kinds: std::collections::BTreeSet<_> = random_schedule(1, 200, 0.0, 1.0)
            .iter()
            .map(|f| f.kind as u8)
            .collect();
        assert_eq!(kinds.len(), FaultKind::ALL.len(), "every kind is drawn");
    }
}
