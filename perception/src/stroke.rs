//! Next-stroke planning: roll across the whole dough through its centroid along the axis that
//! falls furthest short of the target diameter, toward the edge further inside the target
//! circle, from beyond one edge to beyond the other, with the pin's underside at a planned gap
//! above the table.

use crate::error::VisionError;
use crate::measure::DoughMeasurement;

/// The circle of dough a mission rolls towards (m; `centre` on the table plane, world frame).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DoughTarget {
    pub diameter: f64,
    pub thickness: f64,
    pub centre: [f64; 2],
}

impl DoughTarget {
    /// The dough's mean thickness now, estimated from the area the camera sees by volume
    /// conservation (m): the target circle holds the dough's volume, so t = t* · A*/A. An
    /// assumption the user makes by choosing the target; if the dough holds more, the loop
    /// still closes on the outline and only the estimate runs high.
    pub fn mean_thickness(&self, area: f64) -> f64 {
        let target_area = std::f64::consts::PI * self.diameter * self.diameter / 4.0;
        self.thickness * target_area / area.max(1e-9)
    }
}

/// One rolling stroke on the table plane (world frame, metres; `direction` is the yaw of
/// end − start about world z in radians). `start` and `end` are at the height the pin's
/// underside should pass: the table plus `gap`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Stroke {
    pub start: [f64; 3],
    pub end: [f64; 3],
    pub direction: f64,
    pub length: f64,
    /// Half the axis's shortfall from the target diameter (m): what each of its two halves
    /// has to grow.
    pub deficit: f64,
    /// Planned height of the pin's underside above the table (m): the thickness the stroke
    /// rolls the dough to.
    pub gap: f64,
}

/// How strokes are sized. The gap rule is a one-dimensional volume balance, a planning model
/// rather than a dough law: the half of the dough ahead of the pin, `reach` long at mean
/// thickness t, rolled down to gap g spreads to `reach · t/g`, so closing a fraction
/// `closing` of the deficit δ wants g = t · reach / (reach + closing·δ). The vision loop
/// corrects what the model gets wrong; `closing` < 1 keeps a stroke from overshooting: the
/// thick middle of a sheet spreads more than the mean thickness t predicts, and measured on
/// the default scene, 0.4 and 0.5 grew some axes past 104 % of the target (a dough cannot be
/// rolled smaller again) where 0.3 converged in 20 strokes.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StrokePlanner {
    pub closing: f64,
    /// How far past the current edges the stroke starts and ends (m), so the dough carried
    /// ahead of the pin is laid down beyond the old rim instead of piling up inside it.
    pub overrun: f64,
    /// The lowest gap, as a fraction of the target thickness: a little below it, since the
    /// pin held at its height still rides a few tenths of a millimetre up on thick dough.
    /// Measured (default scene): 0.6 thinned the rim to 2 mm around a 3.3 mm middle
    /// (spread 0.46 mm), 0.8 kept it within 0.2 mm; 0.9 converged more slowly again.
    pub min_gap: f64,
    /// The largest gap step below the current mean thickness, as a fraction of it: a thick
    /// lump is brought down over several strokes rather than squashed in one.
    pub max_reduction: f64,
    /// A stroke within this angle (rad) of an earlier one rolls over dough that one already
    /// brought down to its gap: it goes lower by `repeat_step`, or it would change nothing
    /// (the mean thickness the rule starts from says nothing about one side). Measured: a
    /// rule that lowers only after a stroke made no progress converges far slower, and 15 %
    /// steps overshot the target now that the pin holds its gap.
    pub repeat_angle: f64,
    pub repeat_step: f64,
}

impl Default for StrokePlanner {
    fn default() -> Self {
        StrokePlanner {
            closing: 0.3,
            overrun: 0.01,
            min_gap: 0.8,
            max_reduction: 0.3,
            repeat_angle: std::f64::consts::FRAC_PI_6,
            repeat_step: 0.95,
        }
    }
}

impl StrokePlanner {
    /// Plans the next stroke along the measuring axis that falls furthest short of the target
    /// diameter, toward the end of it further inside the target circle; `table_z` is the
    /// table's height, `earlier` the strokes planned before on this dough. Fails `no_deficit`
    /// when every axis reaches the target diameter.
    pub fn plan(
        &self,
        m: &DoughMeasurement,
        target: &DoughTarget,
        table_z: f64,
        earlier: &[Stroke],
    ) -> Result<Stroke, VisionError> {
        if !(target.diameter > 0.0 && target.thickness > 0.0) {
            return Err(VisionError::InvalidInput(format!(
                "target diameter {} m and thickness {} m must be positive",
                target.diameter, target.thickness
            )));
        }
        // The shape error is judged on each axis's whole extent (seed 003), so the stroke
        // lengthens the shortest axis. Choosing by radius instead kept rolling a dough already
        // longer than the target on every axis.
        let shortest = m
            .axes
            .iter()
            .min_by(|a, b| (a.plus + a.minus).total_cmp(&(b.plus + b.minus)))
            .ok_or_else(|| {
                VisionError::InvalidInput("the measurement has no axes to plan along".into())
            })?;
        let extent_deficit = target.diameter - (shortest.plus + shortest.minus);
        if extent_deficit <= 0.0 {
            return Err(VisionError::NoDeficit(format!(
                "the dough reaches the target diameter {:.3} m along every axis",
                target.diameter
            )));
        }
        // The pin pushes the dough ahead of it, so rolling toward an end moves the dough that
        // way: toward the end that reaches less far from the target's centre, the dough is
        // steered back over it (on a dough centred there, the nearer edge). Rolled toward its
        // nearer edge instead, an off-centre dough drifted off the camera's workspace.
        let offset = (m.centroid[0] - target.centre[0]) * shortest.angle.cos()
            + (m.centroid[1] - target.centre[1]) * shortest.angle.sin();
        let (angle, reach, back) = if shortest.plus + offset <= shortest.minus - offset {
            (shortest.angle, shortest.plus, shortest.minus)
        } else {
            (
                shortest.angle + std::f64::consts::PI,
                shortest.minus,
                shortest.plus,
            )
        };
        // The balance below grows the half ahead of the pin: it closes the axis's deficit
        // shared over its two halves.
        let deficit = extent_deficit / 2.0;
        let t = target.mean_thickness(m.area);
        let balanced = t * reach / (reach + self.closing * deficit);
        let (sin, cos) = angle.sin_cos();
        let direction = sin.atan2(cos);
        let repeated = earlier
            .iter()
            .filter(|e| {
                let d = (e.direction - direction).rem_euclid(std::f64::consts::TAU);
                d.min(std::f64::consts::TAU - d) < self.repeat_angle
            })
            .map(|e| e.gap * self.repeat_step)
            .fold(f64::INFINITY, f64::min);
        let gap = balanced
            .max(t * (1.0 - self.max_reduction))
            .min(repeated)
            .max(self.min_gap * target.thickness);
        // The pin is set down on the bare table beyond the near edge (not pressed into the
        // dough, and no step left where it stood) and rolls off the far edge.
        let (ahead, behind) = (reach + self.overrun, back + self.overrun);
        let length = ahead + behind;
        let [cx, cy] = m.centroid;
        let z = table_z + gap;
        Ok(Stroke {
            start: [cx - behind * cos, cy - behind * sin, z],
            end: [cx + ahead * cos, cy + ahead * sin, z],
            direction,
            length,
            deficit,
            gap,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::measure::AxisExtent;

    fn dough(axes: Vec<AxisExtent>) -> DoughMeasurement {
        DoughMeasurement {
            area: 0.03,
            equivalent_diameter: 0.2,
            centroid: [0.5, 0.1],
            perimeter: 0.6,
            circularity: 0.9,
            axes,
            outline: Vec::new(),
        }
    }

    const TARGET: DoughTarget = DoughTarget {
        diameter: 0.24,
        thickness: 0.003,
        centre: [0.5, 0.1],
    };

    #[test]
    fn rolls_across_the_dough_toward_the_shortest_side() {
        use std::f64::consts::FRAC_PI_2;
        let m = dough(vec![
            AxisExtent {
                angle: 0.0,
                plus: 0.10,
                minus: 0.11,
            },
            AxisExtent {
                angle: FRAC_PI_2,
                plus: 0.11,
                minus: 0.08,
            },
        ]);
        let s = StrokePlanner::default()
            .plan(&m, &TARGET, 0.02, &[])
            .unwrap();
        // Shortest axis: y, 0.19 of 0.24, so each half grows 0.025; toward its nearer edge
        // (−y, 0.08): the stroke starts 10 mm beyond the +y edge (0.11) and ends 10 mm beyond
        // the −y one.
        assert!((s.deficit - 0.025).abs() < 1e-12);
        assert!((s.length - 0.21).abs() < 1e-12, "{}", s.length);
        assert!((s.direction + FRAC_PI_2).abs() < 1e-12);
        // Mean thickness 3 mm · (π 0.12²)/0.03 = 4.52 mm; the balance over 0.08 m closing
        // 30 % of 0.025 m: 4.52 · 0.08/0.0875 = 4.14 mm.
        let t = 0.003 * std::f64::consts::PI * 0.12 * 0.12 / 0.03;
        assert!((s.gap - t * 0.08 / 0.0875).abs() < 1e-12, "{}", s.gap);
        assert!((s.start[1] - (0.1 + 0.12)).abs() < 1e-12 && (s.start[0] - 0.5).abs() < 1e-12);
        assert_eq!(s.start[2], 0.02 + s.gap);
        assert!((s.end[1] - (0.1 - 0.09)).abs() < 1e-12 && (s.end[0] - 0.5).abs() < 1e-12);
        assert_eq!(s.end[2], s.start[2]);
        // The same side again goes 5 % lower than last time; the other side does not.
        let again = StrokePlanner::default()
            .plan(&m, &TARGET, 0.02, &[s])
            .unwrap();
        assert!((again.gap - 0.95 * s.gap).abs() < 1e-12, "{}", again.gap);
        let opposite = Stroke {
            direction: FRAC_PI_2,
            ..s
        };
        let other = StrokePlanner::default()
            .plan(&m, &TARGET, 0.02, &[opposite])
            .unwrap();
        assert_eq!(other.gap, s.gap);
    }

    #[test]
    fn an_off_centre_dough_is_rolled_back_toward_the_target_centre() {
        let m = dough(vec![AxisExtent {
            angle: 0.0,
            plus: 0.10,
            minus: 0.11,
        }]);
        // Centred on the target, the nearer (+x) edge; 4 cm +x of it, the −x end reaches
        // 0.07 from the target's centre against the +x end's 0.14.
        let planner = StrokePlanner::default();
        let centred = planner.plan(&m, &TARGET, 0.0, &[]).unwrap();
        assert!(centred.direction.abs() < 1e-12);
        let beside = DoughTarget {
            centre: [0.46, 0.1],
            ..TARGET
        };
        let steered = planner.plan(&m, &beside, 0.0, &[]).unwrap();
        assert!((steered.direction.abs() - std::f64::consts::PI).abs() < 1e-12);
        assert!((steered.end[0] - (0.5 - 0.12)).abs() < 1e-12);
    }

    #[test]
    fn the_gap_comes_down_in_steps_and_stops_below_the_target_thickness() {
        // A small thick lump: the balance asks for more than a 30 % step down.
        let mut lump = dough(vec![AxisExtent {
            angle: 0.0,
            plus: 0.04,
            minus: 0.04,
        }]);
        lump.area = 0.005;
        let s = StrokePlanner::default()
            .plan(&lump, &TARGET, 0.0, &[])
            .unwrap();
        assert!((s.gap - 0.7 * TARGET.mean_thickness(0.005)).abs() < 1e-12);
        // Nearly there: the gap never goes below 80 % of the target thickness.
        let mut wide = dough(vec![AxisExtent {
            angle: 0.0,
            plus: 0.110,
            minus: 0.125,
        }]);
        wide.area = 0.08;
        let s = StrokePlanner::default()
            .plan(&wide, &TARGET, 0.0, &[])
            .unwrap();
        assert!((s.gap - 0.0024).abs() < 1e-12, "{}", s.gap);
        assert!(s.direction.abs() < 1e-12);
    }

    #[test]
    fn a_round_dough_or_a_bad_target_gets_no_stroke() {
        let round = dough(vec![AxisExtent {
            angle: 0.0,
            plus: 0.125,
            minus: 0.125,
        }]);
        assert!(matches!(
            StrokePlanner::default().plan(&round, &TARGET, 0.0, &[]),
            Err(VisionError::NoDeficit(_))
        ));
        let flat = DoughTarget {
            thickness: 0.0,
            ..TARGET
        };
        assert!(matches!(
            StrokePlanner::default().plan(&round, &flat, 0.0, &[]),
            Err(VisionError::InvalidInput(_))
        ));
    }
}
