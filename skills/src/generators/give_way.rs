//! Giving way: a skill that meets more resistance than it may push against slackens its own
//! lead over the tool and waits, so the contact force levels off below the cell's force limit
//! instead of running into the safety layer's stop.

/// How a motion gives way to a rising contact force (filtered sensor reading, N).
///
/// Below `onset` the motion runs as planned. Between `onset` and `full` its path slows and the
/// commanded pose's lead over the measured one (what the impedance spring pushes with) shrinks
/// in proportion, to none at `full`, where the path stands still and the damper alone brakes
/// the tool. A motion that has lost `patience` seconds of its path this way fails: the item
/// needs more force than the skill may apply.
///
/// Model: the arm's push is its spring times the lead (`Gains`), so scaling the lead scales
/// the push; what the contact adds on top (the tool's momentum into a stiff surface, a kerf's
/// stick–slip) is left to the safety layer, which still stops the arm at the cell's limit.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GiveWay {
    /// Contact force at which the motion starts to give way, N.
    pub onset: f64,
    /// Contact force at which it has given way fully, N (> `onset`).
    pub full: f64,
    /// Path time the motion may lose to giving way before it fails, s.
    pub patience: f64,
}

impl GiveWay {
    /// Giving way from `force` N: from `force · share` N to `force` N. Shares below the
    /// onset are 1.
    pub fn from_force(force: f64) -> GiveWay {
        GiveWay {
            onset: force * ONSET_SHARE,
            full: force,
            patience: PATIENCE,
        }
    }

    /// The share of its plan the motion keeps at a contact force `force` N: 1 below the
    /// onset, 0 from `full` on, linear between.
    pub fn share(&self, force: f64) -> f64 {
        ((self.full - force) / (self.full - self.onset)).clamp(0.0, 1.0)
    }
}

/// Where giving way starts, as a share of the force at which it is full.
const ONSET_SHARE: f64 = 0.7;

/// Path time a motion may lose to giving way, s: about one sawing stroke of the shipped
/// demonstrations.
const PATIENCE: f64 = 2.0;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_share_falls_linearly_from_the_onset_to_nothing_at_full() {
        let g = GiveWay::from_force(20.0);
        assert_eq!(g.share(0.0), 1.0);
        assert_eq!(g.share(14.0), 1.0);
        assert!((g.share(17.0) - 0.5).abs() < 1e-12);
        assert_eq!(g.share(20.0), 0.0);
        assert_eq!(g.share(45.0), 0.0);
    }
}
