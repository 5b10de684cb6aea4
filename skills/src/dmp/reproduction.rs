//! How closely a fitted DMP replays a demonstration: per-axis RMSE (absolute and relative to
//! the axis's range) and the orientation's angle error, from a rollout sampled at the
//! demonstration's instants. `sous dmp fit` prints it; tests bound it against noise-free motion.

use std::fmt;
use std::sync::Arc;

use super::fit::Samples;
use super::{DmpError, DmpModel, DmpState};

/// The error of one scalar dimension.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct AxisError {
    /// The dimension's column name (`x`, `fz`, …).
    pub name: String,
    /// Root-mean-square error, in the column's unit.
    pub rmse: f64,
    /// `rmse` divided by the reference's range (max − min); 0 when the range is 0.
    pub relative_rmse: f64,
    /// Distance between the rollout's end and the reference's last sample.
    pub end_error: f64,
}

/// The orientation's angle error, degrees.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct AngleError {
    /// Root-mean-square angle between rollout and reference over the samples.
    pub rms_deg: f64,
    /// Largest angle over the samples.
    pub max_deg: f64,
    /// Angle at the last compared sample.
    pub end_deg: f64,
}

/// A DMP's rollout compared with a reference motion sampled like its demonstration.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct Reproduction {
    /// One entry per reference column, in the reference's order.
    pub axes: Vec<AxisError>,
    /// Orientation error, when both the model and the reference have an orientation.
    pub orientation: Option<AngleError>,
}

impl Reproduction {
    /// Rolls `model` out unperturbed for its duration and compares it, sample by sample, with
    /// `reference` (the demonstration itself, or the noise-free motion behind it). The
    /// reference's columns are matched to the model's dimensions by name.
    pub fn measure(model: &Arc<DmpModel>, reference: &Samples<'_>) -> Result<Self, DmpError> {
        let out = DmpState::new(model.clone()).rollout(model.duration, reference.dt)?;
        let mut axes = Vec::new();
        for (name, col) in reference.columns {
            let Some(i) = model.dimension_index(name) else {
                return Err(DmpError::Invalid(format!(
                    "the reference has a column `{name}` the model does not"
                )));
            };
            let n = col.len().min(out.positions.len());
            if n == 0 {
                continue;
            }
            let sq: f64 = (0..n).map(|k| (out.positions[k][i] - col[k]).powi(2)).sum();
            let rmse = (sq / n as f64).sqrt();
            let range = col.iter().cloned().fold(f64::MIN, f64::max)
                - col.iter().cloned().fold(f64::MAX, f64::min);
            axes.push(AxisError {
                name: name.to_string(),
                rmse,
                relative_rmse: if range > 0.0 { rmse / range } else { 0.0 },
                end_error: (out.positions[n - 1][i] - col[n - 1]).abs(),
            });
        }
        let orientation = match (reference.orientation, &model.orientation) {
            (Some(qs), Some(_)) => {
                let n = qs.len().min(out.orientations.len());
                let angles: Vec<f64> = (0..n)
                    .map(|k| out.orientations[k].angle_to(&qs[k]).to_degrees())
                    .collect();
                (n > 0).then(|| AngleError {
                    rms_deg: (angles.iter().map(|a| a * a).sum::<f64>() / n as f64).sqrt(),
                    max_deg: angles.iter().cloned().fold(0.0, f64::max),
                    end_deg: angles[n - 1],
                })
            }
            _ => None,
        };
        Ok(Reproduction { axes, orientation })
    }

    /// The worst relative RMSE over the scalar dimensions.
    pub fn worst_relative_rmse(&self) -> f64 {
        self.axes
            .iter()
            .map(|a| a.relative_rmse)
            .fold(0.0, f64::max)
    }
}

impl fmt::Display for Reproduction {
    /// One line: `x 0.12 % (rmse 6.0e-5)  y …  angle rms 0.02° max 0.08°`: relative RMSE, and
    /// the RMSE in the column's unit.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let mut first = true;
        for a in &self.axes {
            if !first {
                write!(f, "  ")?;
            }
            first = false;
            write!(
                f,
                "{} {:.2} % (rmse {:.1e})",
                a.name,
                100.0 * a.relative_rmse,
                a.rmse
            )?;
        }
        if let Some(o) = &self.orientation {
            if !first {
                write!(f, "  ")?;
            }
            write!(f, "angle rms {:.3}° max {:.3}°", o.rms_deg, o.max_deg)?;
        }
        Ok(())
    }
}
