//! A DMP learned from one demonstration, as stored in `MODEL.yaml`: the transformation-system
//! gains, the canonical system, the basis, and per degree of freedom its demonstrated start,
//! goal and forcing-term weights. Rolled out by [`crate::dmp::DmpState`].

use nalgebra::{Quaternion, UnitQuaternion};
use serde::{Deserialize, Serialize};

use super::basis::Basis;
use super::canonical::CanonicalSystem;

/// Which transformation system the forcing term drives.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum Formulation {
    /// Ijspeert et al. 2013: `τ ż = α_z(β_z(g − y) − z) + k f(s)` with the forcing term
    /// scaled by `k = (g − y₀)/(g_d − y₀_d)`, so a moved goal stretches the demonstrated shape.
    #[default]
    Ijspeert2013,
    /// Pastor et al. 2009: `τ ż = α_z(β_z(g − y) − z) − α_zβ_z(g − y₀)s + α_zβ_z f(s)`; the
    /// shape is kept (not mirrored or blown up) when `g − y₀` is small or changes sign.
    Pastor2009,
}

/// Spring–damper gains of the transformation system (dimensionless, per unit of τ).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct TransformationGains {
    /// Damping gain α_z.
    pub alpha_z: f64,
    /// Spring gain β_z (α_z/4 for critical damping).
    pub beta_z: f64,
}

impl Default for TransformationGains {
    /// α_z = 25, β_z = α_z/4: critically damped (Ijspeert 2013).
    fn default() -> Self {
        TransformationGains {
            alpha_z: 25.0,
            beta_z: 6.25,
        }
    }
}

/// One translational (or any scalar) degree of freedom, named after its demonstration column.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Dimension {
    /// Column name in the demonstration (`x`, `fz`, …).
    pub name: String,
    /// Demonstrated start y₀_d, in the column's unit.
    pub start: f64,
    /// Demonstrated goal g_d, in the column's unit.
    pub goal: f64,
    /// Whether the Ijspeert forcing term scales with `(g − y₀)/(g_d − y₀_d)`. Off when the
    /// demonstration returns (nearly) to where it started: the ratio would be meaningless.
    pub amplitude_scaling: bool,
    /// Forcing-term weights, one per basis function.
    pub weights: Vec<f64>,
}

/// The orientation part of a Cartesian DMP (Ude 2014): unit quaternions `[w, x, y, z]`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Orientation {
    /// Demonstrated start orientation, `[w, x, y, z]`, world frame.
    pub start: [f64; 4],
    /// Demonstrated goal orientation, `[w, x, y, z]`, world frame.
    pub goal: [f64; 4],
    /// Forcing-term weights about world x, y and z.
    pub weights: [Vec<f64>; 3],
}

impl Orientation {
    /// [`Orientation::start`] as a unit quaternion (normalised).
    pub fn start_quaternion(&self) -> UnitQuaternion<f64> {
        quaternion(self.start)
    }

    /// [`Orientation::goal`] as a unit quaternion (normalised).
    pub fn goal_quaternion(&self) -> UnitQuaternion<f64> {
        quaternion(self.goal)
    }
}

/// `[w, x, y, z]` to a unit quaternion (normalised).
pub fn quaternion(q: [f64; 4]) -> UnitQuaternion<f64> {
    UnitQuaternion::from_quaternion(Quaternion::new(q[0], q[1], q[2], q[3]))
}

/// A unit quaternion to `[w, x, y, z]`.
pub fn quaternion_array(q: &UnitQuaternion<f64>) -> [f64; 4] {
    [q.w, q.i, q.j, q.k]
}

/// A DMP fitted to one demonstration.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct DmpModel {
    /// Duration of the demonstration, s: the time constant τ of a rollout at scale 1.
    pub duration: f64,
    /// Sample period of the demonstration, s (the default rollout step).
    pub sample_period: f64,
    /// Transformation system the forcing term drives.
    pub formulation: Formulation,
    /// Spring–damper gains of the transformation system.
    pub gains: TransformationGains,
    /// Phase decay of the canonical system.
    pub canonical: CanonicalSystem,
    /// Kernels of the forcing term, shared by every dimension and the orientation.
    pub basis: Basis,
    /// Scalar degrees of freedom, in demonstration column order.
    pub dimensions: Vec<Dimension>,
    /// Present for a Cartesian DMP fitted with the quaternion columns.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub orientation: Option<Orientation>,
}

impl DmpModel {
    /// Index of the dimension named `name`.
    pub fn dimension_index(&self, name: &str) -> Option<usize> {
        self.dimensions.iter().position(|d| d.name == name)
    }

    /// The dimension names, in order.
    pub fn dimension_names(&self) -> impl Iterator<Item = &str> {
        self.dimensions.iter().map(|d| d.name.as_str())
    }
}
