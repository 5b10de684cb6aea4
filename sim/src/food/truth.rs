//! Ground truth of the cutting events: what the board and food models know happened in each
//! control step, labelled with the same [`CutEvent`]s the event monitor infers from force and
//! motion, so the monitor can be scored against it (precision and recall per event).

use sous_skills::events::CutEvent;

use super::KnifeContact;

/// Where the labels draw their lines. SI units; these are statements about the physics, not
/// tuned to the monitor. Events are labelled at the time scale of a sawing stroke: a crack
/// that runs in a burst at every stroke reversal is one slicing, not a flicker.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TruthThresholds {
    /// A contact starts above this force, N: twice the simulated F/T sensor's noise per axis
    /// (0.05 N); no force sensor can know of a lighter touch.
    pub contact_force: f64,
    /// …and lasts until the force is below this, N (the noise itself).
    pub release_force: f64,
    /// Time constant of the crack's advance rate, s: a quarter of a second, the half-period
    /// of a 2 Hz sawing stroke, over which a crack that runs in bursts is still running.
    pub advance_time_constant: f64,
    /// The crack runs (slicing) once its smoothed advance rate reaches this, m/s (1 mm/s,
    /// slower than any cut)…
    pub running_rate: f64,
    /// …and has stopped once the rate is below this, m/s.
    pub stopped_rate: f64,
    /// The blade slides along its edge above this edge speed, m/s: twice the speed below
    /// which the food model regularises friction (1 mm/s)…
    pub slide_speed: f64,
    /// …and is still sliding this long after it last did, s: a sawing stroke's reversal is
    /// a pause of milliseconds, not a separate event.
    pub slide_hold: f64,
    /// The edge bites when its line load is at least this fraction of the food's toughness
    /// G_c (the load that drives a crack pushed straight down). Below it the blade rides on
    /// the flesh: a draw along the edge faster than √(1/0.05 − 1) ≈ 4.4× its push, or a
    /// blade lifted off its crack front.
    pub bite_fraction: f64,
}

impl Default for TruthThresholds {
    fn default() -> Self {
        TruthThresholds {
            contact_force: 0.1,
            release_force: 0.05,
            advance_time_constant: 0.25,
            running_rate: 1.0e-3,
            stopped_rate: 0.5e-3,
            slide_speed: 2.0e-3,
            slide_hold: 0.05,
            bite_fraction: 0.05,
        }
    }
}

/// Labels each knife step of a board and its items.
#[derive(Clone, Debug, PartialEq)]
pub struct CutTruth {
    thresholds: TruthThresholds,
    /// Smoothed crack advance rate, m/s.
    rate: f64,
    running: bool,
    touching_item: bool,
    touching_board: bool,
    /// Time since the blade last slid along its edge, s.
    since_slide: f64,
    event: CutEvent,
}

impl Default for CutTruth {
    fn default() -> Self {
        CutTruth::new(TruthThresholds::default())
    }
}

impl CutTruth {
    /// A labeller that starts in the air, with `thresholds`.
    pub fn new(thresholds: TruthThresholds) -> Self {
        CutTruth {
            thresholds,
            rate: 0.0,
            running: false,
            touching_item: false,
            touching_board: false,
            since_slide: f64::INFINITY,
            event: CutEvent::InAir,
        }
    }

    /// The label of the last step.
    pub fn event(&self) -> CutEvent {
        self.event
    }

    /// The thresholds the labels are decided by.
    pub fn thresholds(&self) -> &TruthThresholds {
        &self.thresholds
    }

    /// Smoothed advance rate of the crack front, m/s.
    pub fn advance_rate(&self) -> f64 {
        self.rate
    }

    /// Labels a step of `dt` s in which the board pushed on the knife with `board_force` N
    /// and the knife did `items` to the items. Priority: a blade in a finished cut is
    /// `through` (touching or not, until it leaves the item); then the board; then the item
    /// it presses hardest: `slicing` while its crack runs, `slipping` when it slides along
    /// its edge without biting, else `on_item`.
    pub fn label<'a>(
        &mut self,
        dt: f64,
        board_force: f64,
        items: impl Iterator<Item = &'a KnifeContact>,
    ) -> CutEvent {
        let t = self.thresholds;
        let mut through = false;
        let mut advance = 0.0;
        let mut pressed: Option<KnifeContact> = None;
        for c in items {
            through |= c.engaged && c.through;
            advance += c.advance;
            if pressed.is_none_or(|p| c.force > p.force) {
                pressed = Some(*c);
            }
        }
        // First-order low-pass of the advance rate (exact for a step of dt).
        if dt > 0.0 {
            let alpha = 1.0 - (-dt / t.advance_time_constant).exp();
            self.rate += (advance / dt - self.rate) * alpha;
        }
        self.running = if self.running {
            self.rate >= t.stopped_rate
        } else {
            self.rate >= t.running_rate
        };
        let hysteresis = |on: bool, force: f64| {
            if on {
                force > t.release_force
            } else {
                force > t.contact_force
            }
        };
        self.touching_board = hysteresis(self.touching_board, board_force);
        let item_force = pressed.map_or(0.0, |c| c.force);
        self.touching_item = hysteresis(self.touching_item, item_force);
        let sliding_now = pressed.is_some_and(|c| c.edge_speed >= t.slide_speed);
        self.since_slide = if sliding_now {
            0.0
        } else {
            self.since_slide + dt
        };
        self.event = if through {
            CutEvent::Through
        } else if self.touching_board {
            CutEvent::OnBoard
        } else if let (true, Some(c)) = (self.touching_item, pressed) {
            if self.running {
                CutEvent::Slicing
            } else if self.since_slide <= t.slide_hold && c.bite < t.bite_fraction {
                CutEvent::Slipping
            } else {
                CutEvent::OnItem
            }
        } else {
            CutEvent::InAir
        };
        self.event
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn touching(force: f64, advance: f64, bite: f64, edge_speed: f64) -> KnifeContact {
        KnifeContact {
            engaged: true,
            force,
            advance,
            bite,
            edge_speed,
            through: false,
        }
    }

    #[test]
    fn labels_follow_the_physics_in_priority_order() {
        let mut truth = CutTruth::default();
        let dt = 1e-3;
        let mut run = |n: usize, board: f64, c: Option<KnifeContact>| {
            let mut last = CutEvent::InAir;
            for _ in 0..n {
                last = truth.label(dt, board, c.iter());
            }
            last
        };
        assert_eq!(run(1, 0.0, None), CutEvent::InAir);
        // A light touch below the contact force is no contact.
        assert_eq!(
            run(5, 0.0, Some(touching(0.08, 0.0, 0.5, 0.0))),
            CutEvent::InAir
        );
        assert_eq!(
            run(5, 0.0, Some(touching(2.0, 0.0, 0.5, 0.0))),
            CutEvent::OnItem
        );
        // 6 µm per step: a crack running at 6 mm/s is slicing after ~50 ms.
        let cutting = Some(touching(2.0, 6e-6, 0.9, 0.0));
        assert_eq!(run(60, 0.0, cutting), CutEvent::Slicing);
        // The crack stops; a quarter of a second later it is still "running" (a stroke
        // reversal), after a second it has stopped: drawn lightly along the edge, slipping.
        let rubbing = Some(touching(0.8, 0.0, 0.001, 0.05));
        assert_eq!(run(100, 0.0, rubbing), CutEvent::Slicing);
        assert_eq!(run(900, 0.0, rubbing), CutEvent::Slipping);
        // Drawn while pressing hard: biting, on the item.
        assert_eq!(
            run(5, 0.0, Some(touching(3.0, 0.0, 0.5, 0.05))),
            CutEvent::OnItem
        );
        assert_eq!(run(1, 5.0, None), CutEvent::OnBoard);
        let done = KnifeContact {
            through: true,
            ..touching(0.0, 0.0, 0.0, 0.0)
        };
        assert_eq!(run(1, 5.0, Some(done)), CutEvent::Through);
    }
}
