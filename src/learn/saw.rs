//! The richer variant of seed 002's learning (§IV-B): the parameters of seed 001's saw, the
//! `slice` skill's stroke amplitude and height and the arm's translational stiffness during
//! the stroke, searched with the same reward. An episode starts as the force policy's does
//! (the knife 2 cm over one item on a fresh cell), comes down to contact with
//! `reach_until_contact`, then saws with `slice` actions until the item is cut through, a
//! safety stop, or [`MAX_ACTIONS`] actions: the nodes the slicing mission runs.

use serde::{Deserialize, Serialize};
use sous_skills::materials::SlicingTable;

use super::episode::{reward, EpisodeStart};
use super::{Episode, EpisodeSetup};
use crate::knife_skills::trial::run_tree;
use crate::registry::registry;
use sous_report::telemetry::tool_work;

/// Slicing actions an episode may take: the mission's `strokes` repeat (6) with room to spare.
pub const MAX_ACTIONS: usize = 8;
/// The skill's force limit, N, as the mission sets it (under the cell's 30 N).
const MAX_FORCE: f64 = 28.0;
/// What a unit of θ moves each parameter by: 5 cm of amplitude, 1 cm of height, a factor e
/// of stiffness (searched in logarithm: it is a scale).
const AMPLITUDE_PER_UNIT: f64 = 0.05;
const HEIGHT_PER_UNIT: f64 = 0.01;
/// The ranges the search is kept in (m, m, N/m): no stroke, to the node's longest; a
/// millimetre to 10 cm per action; a fifth to three times the skill's 1500 N/m.
const AMPLITUDE_RANGE: (f64, f64) = (0.0, 0.25);
const HEIGHT_RANGE: (f64, f64) = (0.001, 0.1);
const STIFFNESS_RANGE: (f64, f64) = (300.0, 4500.0);
/// A θ outside the ranges runs at their edge, its reward lowered by this much per squared
/// unit of θ beyond them (J): without it the search drifts on past an edge where every θ
/// gives the same episode (standard penalty boundary handling for CMA-ES, Hansen's tutorial).
const OUT_OF_RANGE_PENALTY: f64 = 0.1;
/// The `slice` skill's stiffness, N/m (its port's default).
pub const SKILL_STIFFNESS: f64 = 1500.0;
/// Where the search starts for a material the slicing table does not know, or refuses: the
/// `slice` node's default height, and a mid-length stroke.
const FALLBACK: (f64, f64) = (0.05, 0.015);

/// The saw's parameters, SI units.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct SawParameters {
    /// Stroke length along the blade, m.
    pub amplitude: f64,
    /// Depth of one action, m.
    pub height: f64,
    /// Translational stiffness during the stroke, N/m.
    pub stiffness: f64,
}

impl SawParameters {
    /// Where a search for `food` starts (θ = 0): its row of seed 001's Table 6.1 and the
    /// skill's stiffness.
    pub fn start_for(food: &str) -> Self {
        let (amplitude, height) = SlicingTable::embedded()
            .parameters(food)
            .unwrap_or(FALLBACK);
        SawParameters {
            amplitude,
            height,
            stiffness: SKILL_STIFFNESS,
        }
    }

    /// The parameters θ stands for, from `self` at θ = 0, within the search's ranges.
    pub fn at(&self, theta: &[f64]) -> Result<Self, String> {
        self.at_with_excess(theta).map(|(p, _)| p)
    }

    /// [`SawParameters::at`], and the squared distance of θ beyond the ranges (θ units²).
    fn at_with_excess(&self, theta: &[f64]) -> Result<(Self, f64), String> {
        let [a, h, k] = <[f64; 3]>::try_from(theta)
            .map_err(|_| format!("the saw takes three parameters, found {}", theta.len()))?;
        if !(a.is_finite() && h.is_finite() && k.is_finite()) {
            return Err("the saw's parameters must be finite".into());
        }
        let mut excess = 0.0;
        // `value` within `range`, and the excess in θ units given how far `unit` θ moves it.
        let mut clamp = |value: f64, (lo, hi): (f64, f64), unit: f64| {
            let inside = value.clamp(lo, hi);
            excess += ((value - inside) / unit).powi(2);
            inside
        };
        let amplitude = clamp(
            self.amplitude + AMPLITUDE_PER_UNIT * a,
            AMPLITUDE_RANGE,
            AMPLITUDE_PER_UNIT,
        );
        let height = clamp(
            self.height + HEIGHT_PER_UNIT * h,
            HEIGHT_RANGE,
            HEIGHT_PER_UNIT,
        );
        let log_k = (self.stiffness.ln() + k).clamp(STIFFNESS_RANGE.0.ln(), STIFFNESS_RANGE.1.ln());
        excess += (self.stiffness.ln() + k - log_k).powi(2);
        Ok((
            SawParameters {
                amplitude,
                height,
                stiffness: log_k.exp(),
            },
            excess,
        ))
    }
}

/// Runs the saw at `start.at(theta)` once.
pub fn run_saw_episode(
    setup: &EpisodeSetup,
    start: &SawParameters,
    theta: &[f64],
) -> Result<Episode, String> {
    let (saw, excess) = start.at_with_excess(theta)?;
    let registry = registry()?;
    let mut episode = EpisodeStart::new(setup)?;
    let t0 = episode.cell.state().time;
    let mut samples: Vec<([f64; 3], [f64; 3])> = Vec::new();
    let mut peak = 0.0f64;
    let mut record = |cell: &sous_sim::Cell| {
        let s = cell.state();
        let f = s.wrench.fixed_rows::<3>(0);
        let p = s.tcp.translation.vector;
        samples.push(([f.x, f.y, f.z], [p.x, p.y, p.z]));
        peak = peak.max(cell.contact_wrench().fixed_rows::<3>(0).norm());
    };
    let reach =
        "tree:\n  reach_until_contact: { speed: 0.01, threshold: 1.0, max_distance: 0.1 }\n";
    let mut end = run_tree(&registry, reach, &mut episode.cell, &mut record)?.err();
    let touched = end.is_none() || episode.touching();
    let stroke = format!(
        "tree:\n  slice: {{ amplitude: {:?}, height: {:?}, stiffness: {:?}, max_force: {MAX_FORCE:?} }}\n",
        saw.amplitude, saw.height, saw.stiffness
    );
    let mut actions = 0;
    while end.is_none() && !episode.cut()?.0 && actions < MAX_ACTIONS {
        if let Err(e) = run_tree(&registry, &stroke, &mut episode.cell, &mut record)? {
            end = Some(e);
        }
        actions += 1;
    }
    let (through, depth) = episode.cut()?;
    let stopped = episode.cell.stop_reason().is_some();
    let energy = tool_work(samples);
    let end = match (end, through) {
        (Some(e), _) => e.split(':').next().unwrap_or("failed").to_string(),
        (None, true) => "through".to_string(),
        (None, false) => format!("not through after {MAX_ACTIONS} actions"),
    };
    Ok(Episode {
        theta: theta.to_vec(),
        reward: reward(through, stopped, touched, depth, energy) - OUT_OF_RANGE_PENALTY * excess,
        energy_j: energy,
        through,
        touched,
        end,
        duration_s: episode.cell.state().time - t0,
        peak_force_n: peak,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn theta_moves_each_parameter_by_its_unit_and_stays_in_range() {
        let start = SawParameters {
            amplitude: 0.07,
            height: 0.04,
            stiffness: SKILL_STIFFNESS,
        };
        assert_eq!(start.at(&[0.0, 0.0, 0.0]), Ok(start));
        let moved = start
            .at(&[1.0, -1.0, 1.0f64.ln() + 2.0f64.ln()])
            .expect("valid");
        assert!((moved.amplitude - 0.12).abs() < 1e-12);
        assert!((moved.height - 0.03).abs() < 1e-12);
        assert!((moved.stiffness - 3000.0).abs() < 1e-9);
        let (_, inside) = start.at_with_excess(&[1.0, -1.0, 0.5]).expect("valid");
        assert_eq!(inside, 0.0);
        // 2 units of amplitude below 0 (0.07 − 0.05·3.4 = −0.1 m).
        let (_, beyond) = start.at_with_excess(&[-3.4, 0.0, 0.0]).expect("valid");
        assert!((beyond - 4.0).abs() < 1e-9, "{beyond}");
        let far = start.at(&[-9.0, -9.0, 9.0]).expect("valid");
        assert_eq!((far.amplitude, far.height), (0.0, 0.001));
        assert!((far.stiffness - 4500.0).abs() < 1e-9);
        assert!(start.at(&[0.0, 0.0]).is_err());
        assert!(start.at(&[f64::NAN, 0.0, 0.0]).is_err());
    }

    #[test]
    fn a_search_starts_from_the_materials_row_of_table_6_1() {
        let cucumber = SawParameters::start_for("cucumber");
        let table = SlicingTable::embedded()
            .parameters("cucumber")
            .expect("cucumber is in the table");
        assert_eq!((cucumber.amplitude, cucumber.height), table);
        assert_eq!(cucumber.stiffness, SKILL_STIFFNESS);
        assert_eq!(
            (
                SawParameters::start_for("durian").amplitude,
                SawParameters::start_for("durian").height
            ),
            FALLBACK
        );
    }
}
