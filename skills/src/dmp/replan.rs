//! Constraint-based re-planning (seed 000 §III-B4, Algorithm 1): CONDITION 1 refreshes the
//! goal when the target moved more than δ; CONDITION 2 splits reaching from cutting at the
//! first contact |f| > ε and shifts the cutting phase by the error e_k (eq. 10).

use nalgebra::Vector3;

/// Thresholds of the re-planning conditions. Defaults are seed 000's: δ = 0.01 m,
/// ε = 0.5 N.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ReplanParams {
    /// δ, m: CONDITION 1 fires when the target is this far from the goal's reference.
    pub goal_threshold: f64,
    /// ε, N: contact is a force norm above this.
    pub contact_threshold: f64,
    /// Speed of the extended reach when contact comes later than demonstrated, m/s.
    pub probe_speed: f64,
    /// How far the reach may be extended before the skill fails with `no_contact`, m.
    pub max_probe: f64,
}

impl Default for ReplanParams {
    fn default() -> Self {
        ReplanParams {
            goal_threshold: 0.01,
            contact_threshold: 0.5,
            // Seed 000's cutting speeds are ≈ 1 cm/s.
            probe_speed: 0.01,
            max_probe: 0.05,
        }
    }
}

/// CONDITION 1 (eq. 9): the target the goal was planned for, refreshed when the measured
/// target has moved δ or more from it (and only then: small jitter does not re-plan).
#[derive(Clone, Debug)]
pub struct GoalRefresh {
    reference: Vector3<f64>,
    threshold: f64,
}

impl GoalRefresh {
    /// Starts with the goal planned for `target` (world frame, m); `threshold` is δ, m.
    pub fn new(target: Vector3<f64>, threshold: f64) -> Self {
        GoalRefresh {
            reference: target,
            threshold,
        }
    }

    /// The displacement to add to the goal when `target` triggers a refresh, else `None`.
    pub fn check(&mut self, target: &Vector3<f64>) -> Option<Vector3<f64>> {
        let shift = target - self.reference;
        if shift.norm() >= self.threshold {
            self.reference = *target;
            Some(shift)
        } else {
            None
        }
    }
}

/// Where the reach/cut split of CONDITION 2 stands.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ContactPhase {
    /// Reaching as demonstrated, before the demonstrated contact time t_s.
    Reaching,
    /// Past t_s without contact: the phase is held and the tool probes on (delayed touch).
    Probing {
        /// How far below the demonstrated path the tool has probed so far, m (along −z).
        extended: f64,
    },
    /// Contact found; the cutting phase runs shifted by `e_k`.
    Cutting {
        /// e_k = measured − planned TCP position at first contact, world frame, m.
        shift: Vector3<f64>,
    },
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn goal_refresh_fires_once_per_move_beyond_delta() {
        let mut g = GoalRefresh::new(Vector3::zeros(), 0.01);
        assert_eq!(g.check(&Vector3::new(0.005, 0.0, 0.0)), None);
        let shift = g.check(&Vector3::new(0.03, 0.0, 0.0)).unwrap();
        assert!((shift.x - 0.03).abs() < 1e-12);
        // Same place again: nothing to do.
        assert_eq!(g.check(&Vector3::new(0.031, 0.0, 0.0)), None);
    }
}
