//! Next-stroke planning: roll across the whole dough through its centroid along the shortest
//! axis that a stroke can lengthen without carrying any axis further from the target circle
//! than the worst one is, toward the edge further inside the target circle, from beyond one
//! edge to beyond the other; where every such stroke would carry a lobe out, a local stroke
//! set down on the dough part-way to one end of a short axis, which moves only the rim ahead
//! of it. The pin's underside passes at a planned gap above the table.

use crate::error::VisionError;
use crate::measure::{AxisExtent, DoughMeasurement};

/// The circle of dough a mission rolls towards (m; `centre` on the table plane, world frame).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DoughTarget {
    /// Diameter of the target circle, m.
    pub diameter: f64,
    /// Thickness the dough should end at, m.
    pub thickness: f64,
    /// Centre of the target circle (world x, y), m.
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
    /// Where the pin is set down (world, m), beyond the dough's edge behind the centroid.
    pub start: [f64; 3],
    /// Where the pin rolls off (world, m), beyond the edge ahead.
    pub end: [f64; 3],
    /// Yaw of end − start about world z, rad in [−π, π].
    pub direction: f64,
    /// Distance from start to end, m (the dough's reach along the axis plus both overruns).
    pub length: f64,
    /// Half the axis's shortfall from the target diameter (m): what each of its two halves
    /// has to grow.
    pub deficit: f64,
    /// Planned height of the pin's underside above the table (m): the thickness the stroke
    /// rolls the dough to.
    pub gap: f64,
    /// The dough's area the camera saw when the stroke was planned (m²): the next plan tells
    /// from it whether the stroke spread the dough at all.
    pub area_seen: f64,
}

/// How strokes are sized. The gap rule is a one-dimensional volume balance, a planning model
/// rather than a dough law: the dough under a full-width stroke, an axis `L` long at
/// thickness t, rolled down to gap g spreads to `L · t/g`, so growing the axis by `Δ` wants
/// g = t · L / (L + Δ). The stroke asks for a fraction `closing` of the axis's shortfall, and
/// less when the axes beside it, which grow too ([`spread_share`]), would end further from
/// the target than the worst axis is now: a lobe is never made the worst; t is the mean
/// thickness from the area seen, or the gap an earlier stroke the same way already rolled
/// the dough to, whichever is thinner. The vision loop corrects what the model gets wrong.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StrokePlanner {
    /// Fraction of the chosen axis's shortfall one stroke aims to close (0–1); halved or
    /// quartered when the full growth would carry a neighbouring axis past the worst one.
    /// Measured on the default ball at camera seeds 1–20 and eleven other starts at seed 7:
    /// 0.3 left 10 of 31 past seed 003's 5 % bound (the axes beside each stroke grow with
    /// it, and late in the run a stroke's growth scatters 1.4–6.9 mm about a 3.5 mm median,
    /// so lobes crept out); 0.3 down to 0.15 as the shape error falls from 10 % to 5 %, 8;
    /// 0.15 throughout, 1 (the dough with 7 % more volume), in 24–55 strokes (with the cap on the
    /// mean from strokes that did not spread the dough, below: 1, in 24–40).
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
    /// lump is brought down over several strokes rather than squashed in one. Measured on the
    /// default ball, camera seeds 1–10: 0.3 (stretching a line by up to 43 % a stroke) made
    /// the axes 25–35 mm apart early, lobes the later strokes could not catch up with, and 5
    /// of 10 seeds failed; 0.15 failed 2 (16 of seeds 1–20 succeed); 0.1 failed 3.
    pub max_reduction: f64,
    /// A stroke within this angle (rad) of an earlier one rolls over dough that one already
    /// brought down to its gap, so that gap, not the mean thickness, is where it starts from.
    pub repeat_angle: f64,
}

impl Default for StrokePlanner {
    fn default() -> Self {
        StrokePlanner {
            closing: 0.15,
            overrun: 0.01,
            min_gap: 0.8,
            max_reduction: 0.15,
            repeat_angle: std::f64::consts::FRAC_PI_6,
        }
    }
}

/// The share of a stroke's growth along its own axis that an axis `angle` (rad) away from
/// it gets: cos⁴ of the angle. Measured on 88 strokes of the four shipped dough scenes
/// (extent growth per axis binned by angle to the stroke, medians over 165–191 axes a bin):
/// 1.0 within 20°, 0.65 at 20–30°, 0.5 at 30–40°, 0.3 at 40–50°, 0.08 at 50–60°, < 0.05
/// beyond; cos⁴ gives 0.95, 0.67, 0.45, 0.25, 0.11, < 0.04.
pub fn spread_share(angle: f64) -> f64 {
    angle.cos().powi(4)
}

/// Below this share an axis is not held back by a stroke's growth (the camera's extents
/// scatter by ±1–2 mm, as much as such an axis grows).
const NEGLIGIBLE_SHARE: f64 = 0.1;

/// How much less than the shape error (fraction of the target diameter) an axis may fall
/// short and still be worth a stroke.
const USEFUL_MARGIN: f64 = 0.01;

/// A planned stroke before it is laid out: the axis it lengthens, its direction (rad), the
/// reach of the end it rolls toward and where along the direction it is set down (m from
/// the centroid; behind it, negative, for a full-width stroke), and the growth it aims at.
struct Plan {
    axis: AxisExtent,
    angle: f64,
    reach: f64,
    set_down: f64,
    growth: f64,
}

/// The direction to roll an axis, with the reach ahead and behind (m): toward the end that
/// reaches less far from the target's centre. The pin pushes the dough ahead of it, so the
/// dough is steered back over that centre (on a dough centred there, toward the nearer
/// edge). Rolled toward its nearer edge instead, an off-centre dough drifted off the camera's
/// workspace.
fn steer(m: &DoughMeasurement, target: &DoughTarget, axis: &AxisExtent) -> (f64, f64, f64) {
    let offset = (m.centroid[0] - target.centre[0]) * axis.angle.cos()
        + (m.centroid[1] - target.centre[1]) * axis.angle.sin();
    if axis.plus + offset <= axis.minus - offset {
        (axis.angle, axis.plus, axis.minus)
    } else {
        (axis.angle + std::f64::consts::PI, axis.minus, axis.plus)
    }
}

/// How much a full-width stroke along `angle` that lengthens its own axis by `growth` (m)
/// lengthens axis `a`: its [`spread_share`] of it, nothing below [`NEGLIGIBLE_SHARE`].
fn full_growth(a: &AxisExtent, angle: f64, growth: f64) -> f64 {
    let share = spread_share(a.angle - angle);
    if share >= NEGLIGIBLE_SHARE {
        share * growth
    } else {
        0.0
    }
}

/// The worst relative axis deviation from the target diameter (seed 003's shape error).
fn shape_error(m: &DoughMeasurement, target: &DoughTarget) -> f64 {
    m.axes
        .iter()
        .map(|a| (a.extent() / target.diameter - 1.0).abs())
        .fold(0.0, f64::max)
}

/// How much a local stroke along `direction`, set down `s0` (m) from the centroid toward an
/// end `reach` (m) away and lengthening that end by `growth` (m), lengthens axis `a`: the end
/// of it ahead of the stroke, at ψ from it and r from the centroid, moves out by
/// growth · (r cos ψ − s0)₊ cos ψ / (reach − s0), since per lateral line the 1-D balance
/// stretches only the dough ahead of the set-down point (uniform thickness assumed), so a
/// lobe that reaches further ahead gets more.
fn local_growth(a: &AxisExtent, direction: f64, s0: f64, reach: f64, growth: f64) -> f64 {
    let c = (a.angle - direction).cos();
    let (c, r) = if c >= 0.0 { (c, a.plus) } else { (-c, a.minus) };
    growth * (r * c - s0).max(0.0) * c / (reach - s0)
}

/// Lengths (m) of the strip a local stroke rolls, from where it is set down to the rim ahead,
/// longest first: shorter than 3 cm it would roll little but the rim's taper.
const LOCAL_STRIPS: [f64; 3] = [0.05, 0.04, 0.03];

/// A stroke shorter than this (m of axis growth) is not worth rolling: the camera cannot see
/// it, and the loop would spin on strokes that change nothing.
const SMALLEST_GROWTH: f64 = 5e-4;
/// Relative area growth below which the last stroke counts as not having spread the dough:
/// the camera's area scatters by about 0.1 % between frames, a stroke that lands grows it by
/// 1 % or more.
const STALLED_GROWTH: f64 = 0.005;

impl StrokePlanner {
    /// Whether a stroke that lengthens each axis by `growth_of` it (m) keeps every axis within
    /// the shape error `now` of the target: a lobe is never made the worst, since a rolled
    /// sheet cannot be made smaller. A stricter limit on the lobes a stroke grows was worse
    /// on the six hardest camera seeds (6, 8, 9, 11, 14, 15): without it 4 fail at 5.5–7.0 %;
    /// at 4.5 % past the target 4 fail, three of them at 7–13 %, blocked early; at 3 % all 6.
    fn keeps_shape(
        &self,
        m: &DoughMeasurement,
        target: &DoughTarget,
        now: f64,
        growth_of: impl Fn(&AxisExtent) -> f64,
    ) -> bool {
        m.axes.iter().all(|a| {
            let g = growth_of(a);
            ((a.extent() + g) / target.diameter - 1.0).abs() <= now
        })
    }

    /// Plans the next stroke along the shortest measuring axis whose stroke leaves no axis
    /// further from the target than the worst one is now (a lobe carried past the target
    /// cannot be rolled back), toward the end of it further inside the target circle;
    /// `table_z` is the table's height, `earlier` the strokes planned before on this dough.
    /// When no full-width stroke can, a local stroke toward either end of a short axis.
    /// Fails `no_deficit` when every axis reaches the target diameter, or when no stroke of
    /// at least `SMALLEST_GROWTH` (0.5 mm) would keep the shape error from growing.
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
        if m.axes.is_empty() {
            return Err(VisionError::InvalidInput(
                "the measurement has no axes to plan along".into(),
            ));
        }
        // The shape error is judged on each axis's whole extent (seed 003), so the stroke
        // lengthens the shortest axis it can. Choosing by radius instead kept rolling a dough
        // already longer than the target on every axis.
        if m.axes.iter().all(|a| a.extent() >= target.diameter) {
            return Err(VisionError::NoDeficit(format!(
                "the dough reaches the target diameter {:.3} m along every axis",
                target.diameter
            )));
        }
        // Only a stroke on an axis whose shortfall is (within USEFUL_MARGIN of) the shape
        // error can lower it; when the worst axis is a lobe, none can, and strokes elsewhere
        // only spend time (measured: 40 strokes of 1 mm on the ball at seed 5, shape error
        // 4.9–5.0 % throughout).
        let now = shape_error(m, target);
        let mut short: Vec<_> = m
            .axes
            .iter()
            .filter(|a| 1.0 - a.extent() / target.diameter >= now - USEFUL_MARGIN)
            .collect();
        if short.is_empty() {
            return Err(VisionError::NoDeficit(format!(
                "the longest axis is {:.1} % past the target diameter {:.3} m, more than any \
                 falls short, and rolling cannot shorten it",
                100.0 * now,
                target.diameter
            )));
        }
        short.sort_by(|a, b| a.extent().total_cmp(&b.extent()));
        // Per axis, the largest of a few fractions of the wanted growth that keeps the worst
        // deviation from growing. Strictly: an allowance of 1 mm per stroke (the extents'
        // scatter between frames) let a lobe creep outwards stroke by stroke, from 4.2 % to
        // 9.7 % over 40 strokes on the blob.
        let growth_for = |a: &AxisExtent| {
            let wanted = self.closing * (target.diameter - a.extent());
            [1.0, 0.5, 0.25]
                .into_iter()
                .map(|f| f * wanted)
                .find(|&g| self.keeps_shape(m, target, now, |b| full_growth(b, a.angle, g)))
                .filter(|&g| g >= SMALLEST_GROWTH)
        };
        // A stroke that did not spread the dough (its area grew by less than STALLED_GROWTH)
        // rolled above it: the sheet was no thicker than its gap, and it only thins, so the
        // lowest such gap caps the mean from then on. Without the cap, a target wider than
        // the dough can cover (the mean from the area runs high) got strokes that stalled in
        // each new direction: 68 strokes on a 28 cm target, stuck at 21 cm and 4.2 mm.
        let stalled_after =
            |before: &Stroke, area: f64| area < before.area_seen * (1.0 + STALLED_GROWTH);
        let stalled = earlier.last().is_some_and(|e| stalled_after(e, m.area));
        let ceiling = earlier
            .windows(2)
            .filter(|w| stalled_after(&w[0], w[1].area_seen))
            .map(|w| w[0].gap)
            .chain(earlier.last().filter(|_| stalled).map(|e| e.gap))
            .fold(f64::INFINITY, f64::min);
        let mean = target.mean_thickness(m.area).min(ceiling);
        let thickness_along = |direction: f64| {
            let rolled_before = earlier
                .iter()
                .filter(|e| {
                    let d = (e.direction - direction).rem_euclid(std::f64::consts::TAU);
                    d.min(std::f64::consts::TAU - d) < self.repeat_angle
                })
                .map(|e| e.gap)
                .fold(f64::INFINITY, f64::min);
            mean.min(rolled_before)
        };
        // A step below the mean thickness; but when the last stroke did not spread the dough,
        // the mean is an overestimate (the dough holds less than the target area × thickness:
        // a wider target) and the step is taken from the gap the stroke starts from, so each
        // repeat goes lower until one bites. Measured: 68 strokes at 11.2 mm on a 28 cm
        // target, none touching, without it; always stepping from the start gap made 6 of 20
        // default seeds fail instead of 4.
        let lowest_gap = |t: f64| {
            let from = if stalled { t } else { mean };
            (from * (1.0 - self.max_reduction)).max(self.min_gap * target.thickness)
        };
        let full = short.iter().find_map(|a| {
            growth_for(a).map(|g| {
                let (angle, reach, back) = steer(m, target, a);
                Plan {
                    axis: **a,
                    angle,
                    reach,
                    set_down: -back,
                    growth: g,
                }
            })
        });
        // Where every full-width stroke would carry a lobe out, a local stroke: set down on
        // the dough part-way toward one end of a short axis and rolled off it, it moves only
        // the rim ahead of where it starts (see [`local_growth`]).
        let local = || {
            short.iter().find_map(|a| {
                let wanted = self.closing * (target.diameter - a.extent());
                let ends = [(a.angle, a.plus), (a.angle + std::f64::consts::PI, a.minus)];
                ends.into_iter().find_map(|(angle, reach)| {
                    let t = thickness_along(angle);
                    // Set down inside the dough, never behind its centroid.
                    LOCAL_STRIPS
                        .iter()
                        .filter(|&&strip| strip < reach)
                        .find_map(|&strip| {
                            let s0 = reach - strip;
                            let most = strip * (t / lowest_gap(t) - 1.0);
                            [1.0, 0.5, 0.25]
                                .into_iter()
                                .map(|f| (f * wanted).min(most))
                                .find(|&g| {
                                    self.keeps_shape(m, target, now, |b| {
                                        local_growth(b, angle, s0, reach, g)
                                    })
                                })
                                .filter(|&g| g >= SMALLEST_GROWTH)
                                .map(|g| Plan {
                                    axis: **a,
                                    angle,
                                    reach,
                                    set_down: s0,
                                    growth: g,
                                })
                        })
                })
            })
        };
        let Some(plan) = full.or_else(local) else {
            return Err(VisionError::NoDeficit(format!(
                "no stroke would bring the dough nearer the target diameter {:.3} m: every \
                 axis short of it lies beside one a stroke would carry further past it (shape \
                 error {:.1} %)",
                target.diameter,
                100.0 * now
            )));
        };
        let extent_deficit = target.diameter - plan.axis.extent();
        let (sin, cos) = plan.angle.sin_cos();
        let direction = sin.atan2(cos);
        // The 1-D balance over the stretch the pin rolls: the whole axis, or for a local
        // stroke the strip ahead of where it is set down.
        let rolled = plan.reach - plan.set_down;
        let t = thickness_along(direction);
        let gap = (t * rolled / (rolled + plan.growth)).max(lowest_gap(t));
        // A full stroke is set down on the bare table beyond the near edge (not pressed into
        // the dough, and no step left where it stood) and rolls off the far edge.
        let ahead = plan.reach + self.overrun;
        let behind = if plan.set_down < 0.0 {
            self.overrun - plan.set_down
        } else {
            -plan.set_down
        };
        let length = ahead + behind;
        let [cx, cy] = m.centroid;
        let z = table_z + gap;
        Ok(Stroke {
            start: [cx - behind * cos, cy - behind * sin, z],
            end: [cx + ahead * cos, cy + ahead * sin, z],
            direction,
            length,
            deficit: extent_deficit / 2.0,
            gap,
            area_seen: m.area,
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
        // Mean thickness 3 mm · (π 0.12²)/0.03 = 4.52 mm; the balance over the whole 0.19 m
        // axis growing by 15 % of its 0.05 m shortfall: 4.52 · 0.19/0.1975 = 4.35 mm.
        let t = 0.003 * std::f64::consts::PI * 0.12 * 0.12 / 0.03;
        assert!((s.gap - t * 0.19 / 0.1975).abs() < 1e-12, "{}", s.gap);
        assert!((s.start[1] - (0.1 + 0.12)).abs() < 1e-12 && (s.start[0] - 0.5).abs() < 1e-12);
        assert_eq!(s.start[2], 0.02 + s.gap);
        assert!((s.end[1] - (0.1 - 0.09)).abs() < 1e-12 && (s.end[0] - 0.5).abs() < 1e-12);
        assert_eq!(s.end[2], s.start[2]);
        // The same side again starts from the gap it was rolled to, not the mean thickness;
        // the other side does not, after a stroke that spread the dough (one that did not
        // caps the mean: see below).
        let again = StrokePlanner::default()
            .plan(&m, &TARGET, 0.02, &[s])
            .unwrap();
        assert!(
            (again.gap - s.gap * 0.19 / 0.1975).abs() < 1e-12,
            "{}",
            again.gap
        );
        let opposite = Stroke {
            direction: FRAC_PI_2,
            area_seen: 0.029,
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

    /// A small thick lump, 8 cm across on one axis, 50 cm² seen.
    fn lump() -> DoughMeasurement {
        let mut lump = dough(vec![AxisExtent {
            angle: 0.0,
            plus: 0.04,
            minus: 0.04,
        }]);
        lump.area = 0.005;
        lump
    }

    #[test]
    fn a_stroke_that_did_not_spread_the_dough_is_followed_by_a_lower_one() {
        // A small thick lump, held at 85 % of the mean estimate; the camera then sees the
        // same area: that stroke rolled above the dough. The next one the same way steps down
        // from its gap, where one after a stroke that spread the dough stays at 85 % of the
        // (new) mean.
        let lump = lump();
        let planner = StrokePlanner::default();
        let first = planner.plan(&lump, &TARGET, 0.0, &[]).unwrap();
        let again = planner.plan(&lump, &TARGET, 0.0, &[first]).unwrap();
        assert!(
            (again.gap - 0.85 * first.gap).abs() < 1e-12,
            "{}",
            again.gap
        );
        let mut spread = lump.clone();
        spread.area = 0.0052;
        let after = planner.plan(&spread, &TARGET, 0.0, &[first]).unwrap();
        assert!((after.gap - 0.85 * TARGET.mean_thickness(0.0052)).abs() < 1e-12);
    }

    #[test]
    fn the_gap_comes_down_in_steps_and_stops_below_the_target_thickness() {
        // A small thick lump: the balance asks for more than a 15 % step down.
        let lump = lump();
        let s = StrokePlanner::default()
            .plan(&lump, &TARGET, 0.0, &[])
            .unwrap();
        assert!((s.gap - 0.85 * TARGET.mean_thickness(0.005)).abs() < 1e-12);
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
    fn a_stroke_never_carries_a_lobe_beside_it_further_out_than_the_worst_notch() {
        // A notch on x 6 % short, a lobe 30° beside it 5.5 % long: the full stroke (15 % of
        // the notch's 14.4 mm) would carry the lobe to 6.006 %; half of it keeps it at
        // 5.75 %.
        let axes = |lobe: f64| {
            dough(vec![
                AxisExtent {
                    angle: 0.0,
                    plus: 0.1128,
                    minus: 0.1128,
                },
                AxisExtent {
                    angle: std::f64::consts::FRAC_PI_6,
                    plus: lobe / 2.0,
                    minus: lobe / 2.0,
                },
                AxisExtent {
                    angle: std::f64::consts::FRAC_PI_2,
                    plus: 0.12,
                    minus: 0.12,
                },
            ])
        };
        let m = axes(0.2532);
        let s = StrokePlanner::default()
            .plan(&m, &TARGET, 0.0, &[])
            .unwrap();
        let t = TARGET.mean_thickness(m.area);
        let growth = 0.5 * 0.15 * (0.24 - 0.2256);
        assert!(
            (s.gap - t * 0.2256 / (0.2256 + growth)).abs() < 1e-12,
            "{}",
            s.gap
        );
        // A lobe already past the notch's error leaves nothing to roll.
        assert!(matches!(
            StrokePlanner::default().plan(&axes(0.2556), &TARGET, 0.0, &[]),
            Err(VisionError::NoDeficit(_))
        ));
        // Nor does a lobe that is the worst axis, whatever the other axes allow.
        let lobe_worst = dough(vec![
            AxisExtent {
                angle: 0.0,
                plus: 0.117,
                minus: 0.117,
            },
            AxisExtent {
                angle: std::f64::consts::FRAC_PI_2,
                plus: 0.13,
                minus: 0.13,
            },
        ]);
        match StrokePlanner::default().plan(&lobe_worst, &TARGET, 0.0, &[]) {
            Err(VisionError::NoDeficit(why)) => assert!(why.contains("cannot shorten"), "{why}"),
            other => panic!("{other:?}"),
        }
    }

    #[test]
    fn a_notch_beside_a_lobe_gets_a_local_stroke_that_spares_the_lobe() {
        // A notch on x 6 % short, a lobe 50° from it 6.5 % long: every full-width stroke on x
        // would lengthen the lobe (cos⁴ 50° = 0.17), and so would a local stroke set down
        // 5 or 4 cm inside the notch's rim (the lobe's end lies 82.1 mm ahead of the centroid
        // along x). Set down 3 cm inside, at 82.8 mm, it rolls only the sector ahead.
        let m = dough(vec![
            AxisExtent {
                angle: 0.0,
                plus: 0.1128,
                minus: 0.1128,
            },
            AxisExtent {
                angle: 50f64.to_radians(),
                plus: 0.1278,
                minus: 0.1278,
            },
            AxisExtent {
                angle: std::f64::consts::FRAC_PI_2,
                plus: 0.12,
                minus: 0.12,
            },
        ]);
        let s = StrokePlanner::default()
            .plan(&m, &TARGET, 0.0, &[])
            .unwrap();
        assert!(s.direction.abs() < 1e-12, "{}", s.direction);
        assert!((s.start[0] - (0.5 + 0.0828)).abs() < 1e-12, "{:?}", s.start);
        assert!((s.end[0] - (0.5 + 0.1228)).abs() < 1e-12, "{:?}", s.end);
        assert!((s.length - 0.04).abs() < 1e-12);
        // The 1-D balance over the 3 cm strip growing by 15 % of the 14.4 mm shortfall.
        let t = TARGET.mean_thickness(m.area);
        assert!(
            (s.gap - t * 0.03 / (0.03 + 0.15 * 0.0144)).abs() < 1e-12,
            "{}",
            s.gap
        );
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

    #[test]
    fn a_stroke_that_rolled_above_the_dough_caps_its_thickness_in_every_direction() {
        // A stroke across y at half the mean estimate left the area as it was: the lump is no
        // thicker than that gap, so a stroke along x steps down from it, not from the mean,
        // and so does every stroke after, once the dough spreads again.
        let lump = lump();
        let planner = StrokePlanner::default();
        let mean = TARGET.mean_thickness(lump.area);
        let across = Stroke {
            start: [0.5, 0.15, 0.0],
            end: [0.5, 0.05, 0.0],
            direction: -std::f64::consts::FRAC_PI_2,
            length: 0.1,
            deficit: 0.08,
            gap: 0.5 * mean,
            area_seen: lump.area,
        };
        let next = planner.plan(&lump, &TARGET, 0.0, &[across]).unwrap();
        assert!(
            next.direction.abs() < 1e-12
                || (next.direction.abs() - std::f64::consts::PI).abs() < 1e-12
        );
        assert!((next.gap - 0.85 * across.gap).abs() < 1e-12, "{}", next.gap);
        let mut spread = lump.clone();
        spread.area = 0.006;
        let later = planner
            .plan(&spread, &TARGET, 0.0, &[across, next])
            .unwrap();
        assert!(
            (later.gap - 0.85 * across.gap).abs() < 1e-12,
            "{}",
            later.gap
        );
    }
}
