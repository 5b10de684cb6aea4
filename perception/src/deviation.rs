//! Deviation of the measured dough from the desired circle: per-axis extent minus target
//! diameter, and the shape error the missions compare with their tolerance (seed 003 reports
//! a shape error below 5 %).

use crate::measure::{AxisExtent, DoughMeasurement};

/// The dough against a target circle of `target_diameter` (m).
#[derive(Clone, Debug, PartialEq)]
pub struct DoughDeviation {
    /// Diameter of the desired circle, m.
    pub target_diameter: f64,
    /// (axis, extent − target) for each measuring axis (m; negative = too short).
    pub axes: Vec<(AxisExtent, f64)>,
    /// Largest |extent − target| / target over the axes (dimensionless).
    pub shape_error: f64,
    /// Same over the seed's two perpendicular axes only.
    pub two_axis_error: f64,
    /// Diameter of the circle with the dough's area, m (copied from the measurement).
    pub equivalent_diameter: f64,
    /// 4π·area / perimeter² of the outline: 1 for a circle, smaller for any other shape.
    pub circularity: f64,
    /// Outline centroid (x, y) on the table, world frame, m.
    pub centroid: [f64; 2],
}

impl DoughDeviation {
    /// Compares `m` with the target circle. `target_diameter` must be positive.
    pub fn of(m: &DoughMeasurement, target_diameter: f64) -> Option<Self> {
        if !(target_diameter.is_finite() && target_diameter > 0.0) {
            return None;
        }
        let axes: Vec<(AxisExtent, f64)> = m
            .axes
            .iter()
            .map(|a| (*a, a.extent() - target_diameter))
            .collect();
        let rel = |d: f64| d.abs() / target_diameter;
        let shape_error = axes.iter().map(|(_, d)| rel(*d)).fold(0.0, f64::max);
        let two_axis_error = m
            .two_axes()
            .map(|[x, y]| rel(x.extent() - target_diameter).max(rel(y.extent() - target_diameter)))
            .unwrap_or(shape_error);
        Some(DoughDeviation {
            target_diameter,
            axes,
            shape_error,
            two_axis_error,
            equivalent_diameter: m.equivalent_diameter,
            circularity: m.circularity,
            centroid: m.centroid,
        })
    }

    /// Within `tolerance` (relative, e.g. 0.05) along every measuring axis.
    pub fn within(&self, tolerance: f64) -> bool {
        self.shape_error <= tolerance
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn measured(extents: &[(f64, f64)]) -> DoughMeasurement {
        let k = extents.len();
        DoughMeasurement {
            area: 0.04,
            equivalent_diameter: 0.22,
            centroid: [0.5, 0.0],
            perimeter: 0.7,
            circularity: 0.95,
            axes: extents
                .iter()
                .enumerate()
                .map(|(i, &(plus, minus))| AxisExtent {
                    angle: i as f64 * std::f64::consts::PI / k as f64,
                    plus,
                    minus,
                })
                .collect(),
            outline: Vec::new(),
        }
    }

    #[test]
    fn shape_error_is_the_worst_relative_axis_deviation() {
        let m = measured(&[(0.12, 0.12), (0.10, 0.10), (0.11, 0.12), (0.125, 0.125)]);
        let d = DoughDeviation::of(&m, 0.24).unwrap();
        assert!((d.axes[1].1 + 0.04).abs() < 1e-12);
        assert!((d.shape_error - 0.04 / 0.24).abs() < 1e-12);
        // The two perpendicular axes are axes 0 and 2: 0 and 0.01 off.
        assert!((d.two_axis_error - 0.01 / 0.24).abs() < 1e-12);
        assert!(!d.within(0.05) && d.within(0.17));
        assert!(DoughDeviation::of(&m, 0.0).is_none());
    }
}
