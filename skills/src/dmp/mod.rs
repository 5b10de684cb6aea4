//! Dynamic movement primitives learned from one demonstration: canonical system, Gaussian
//! basis, discrete DMPs per degree of freedom (Ijspeert 2013, Pastor 2009 as an option) and
//! the unit-quaternion orientation DMP (Ude 2014), fitted by ridge regression.

pub mod basis;
pub mod canonical;
pub mod compensation;
pub mod filter;
pub mod fit;
pub mod model;
pub mod quaternion;
pub mod replan;
pub mod reproduction;
mod response;
pub mod rollout;

pub use basis::{Basis, WidthRule};
pub use canonical::{CanonicalSystem, PhaseStopping};
pub use compensation::{CompensationParams, ForceCompensation};
pub use filter::Smoothing;
pub use fit::{FitOptions, FitSpace, Samples};
pub use model::{Dimension, DmpModel, Formulation, Orientation, TransformationGains};
pub use replan::{ContactPhase, GoalRefresh, ReplanParams};
pub use reproduction::Reproduction;
pub use rollout::{DmpState, StepInput};

use nalgebra::UnitQuaternion;

/// Why a DMP could not be fitted or rolled out.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum DmpError {
    /// Bad input: too few samples or kernels, non-finite or mismatched data, a non-positive
    /// τ or step; the message says which.
    #[error("{0}")]
    Invalid(String),
}

/// A sampled rollout: times and, per step, the scalar dimensions and the orientation.
#[derive(Clone, Debug, PartialEq)]
pub struct Rollout {
    /// Sample times, s, from the state's time at the start of the rollout.
    pub time: Vec<f64>,
    /// `positions[k]` holds every scalar dimension at `time[k]`, in model order.
    pub positions: Vec<Vec<f64>>,
    /// Orientation at `time[k]` (constant for a DMP without one).
    pub orientations: Vec<UnitQuaternion<f64>>,
}

impl DmpState {
    /// Rolls the DMP out from its current state for `duration` seconds, sampled every `dt`
    /// from the start (`⌊duration/dt⌉ + 1` samples), integrated in equal steps of at most
    /// [`rollout::MAX_STEP`].
    pub fn rollout(&mut self, duration: f64, dt: f64) -> Result<Rollout, DmpError> {
        if !(dt > 0.0 && dt.is_finite() && duration >= 0.0 && duration.is_finite()) {
            return Err(DmpError::Invalid(format!(
                "rollout needs dt > 0 and duration ≥ 0, got dt {dt}, duration {duration}"
            )));
        }
        let steps = (duration / dt).round() as usize;
        let mut out = Rollout {
            time: Vec::with_capacity(steps + 1),
            positions: Vec::with_capacity(steps + 1),
            orientations: Vec::with_capacity(steps + 1),
        };
        let substeps = (dt / rollout::MAX_STEP).ceil().max(1.0) as usize;
        let h = dt / substeps as f64;
        let t0 = self.time();
        for k in 0..=steps {
            if k > 0 {
                for _ in 0..substeps {
                    self.step(h, &StepInput::default());
                }
            }
            out.time.push(t0 + k as f64 * dt);
            out.positions.push(self.position().to_vec());
            out.orientations.push(self.orientation());
        }
        Ok(out)
    }
}

#[cfg(test)]
mod tests;
