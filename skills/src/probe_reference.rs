//! What a knife press feels like on each known material, and the classifier that names the
//! material a new press feels most like: nearest neighbour on the logarithms of stiffness and
//! hardness per metre of edge in contact (a wider item presses back harder with the same
//! flesh), in a metric that trusts their ratio more than their common scale, since the width
//! the press is divided by comes from the camera. The table is a YAML file users can
//! re-measure on their own knife and foods.

use serde::Deserialize;

/// One material's reference press: the same depth and speed as the mission's probe.
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ProbeReference {
    /// Material name, as the classifier reports it.
    pub material: String,
    /// Stiffness per metre of edge in contact, N/m².
    pub stiffness_per_m: f64,
    /// Force at the probe's depth per metre of edge in contact, N/m.
    pub hardness_per_m: f64,
    /// Seed 000's reference hardness w of the material (a 1 cm disc pressed 5 mm), N: what
    /// its firmness level follows from (`lookup_policy`). Optional in a user's table.
    #[serde(default)]
    pub reference_hardness_w: Option<f64>,
}

/// The references, as read from their file.
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ProbeReferences {
    /// Probe depth the references were measured at, m: a press of another depth or speed
    /// feels other forces, so the node refuses to compare across settings.
    pub depth: f64,
    /// Probe speed the references were measured at, m/s (see `depth`).
    pub speed: f64,
    /// One reference press per known material.
    pub materials: Vec<ProbeReference>,
}

/// The shipped references (`trees/materials/probe_reference.yaml`).
pub const SHIPPED: &str = include_str!("../../trees/materials/probe_reference.yaml");

impl ProbeReferences {
    /// Parses `text` (`file` names it in errors, with line and column).
    pub fn from_yaml(text: &str, file: &str) -> Result<Self, String> {
        let refs: ProbeReferences = crate::yaml_file::parse(text).map_err(|e| e.located(file))?;
        for (i, m) in refs.materials.iter().enumerate() {
            if !(m.stiffness_per_m > 0.0
                && m.hardness_per_m > 0.0
                && m.stiffness_per_m.is_finite()
                && m.hardness_per_m.is_finite()
                && m.reference_hardness_w
                    .is_none_or(|w| w > 0.0 && w.is_finite()))
            {
                return Err(format!(
                    "{file}: materials[{i}] ({}): stiffness_per_m, hardness_per_m and reference_hardness_w must be positive numbers",
                    m.material
                ));
            }
        }
        if refs.materials.is_empty() {
            return Err(format!("{file}: `materials` is empty"));
        }
        Ok(refs)
    }

    /// The reference nearest to a press of `stiffness` (N/m) and `hardness` (N) over `width`
    /// (m) of edge, among those `candidate` accepts, and its distance (in standard
    /// deviations, see [`press_distance`]).
    pub fn classify(
        &self,
        stiffness: f64,
        hardness: f64,
        width: f64,
        candidate: impl Fn(&str) -> bool,
    ) -> Option<(&ProbeReference, f64)> {
        if !(stiffness > 0.0 && hardness > 0.0 && width > 0.0 && width.is_finite()) {
            return None;
        }
        let (s, h) = ((stiffness / width).ln(), (hardness / width).ln());
        self.materials
            .iter()
            .filter(|m| candidate(&m.material))
            .map(|m| {
                let d = press_distance(s - m.stiffness_per_m.ln(), h - m.hardness_per_m.ln());
                (m, d)
            })
            .min_by(|a, b| a.1.total_cmp(&b.1))
    }
}

/// Spread of a press's stiffness-to-hardness ratio about its material's, in natural-log units
/// (divided by √2, as [`press_distance`] measures it): the width drops out of the ratio, so
/// only the press's own noise is left. Measured on the slicing mission's press (one item of
/// each food of seed 001's Table 6.1 on the board, 3 seeds each; the frozen lemon left out,
/// whose press cracks its skin): within 0.02 of the reference for 50 of 72 presses, 0.03 for
/// 61, 0.04 for 64; soft bread and old banana scatter most.
const RATIO_SPREAD: f64 = 0.02;

/// Spread of the common scale of stiffness and hardness per metre (the log of their product
/// over 2, times √2): the camera's width of the item (±1 pixel is ±2–5 % of a 3–8 cm item,
/// and a tall item's outline is seen larger, +11–13 % for a squash), and an item of another
/// size than the one the references were pressed on (a round section's press grows as √r, not
/// as its width). Measured on the same presses: mean −0.06, standard deviation 0.057, from
/// −0.22 to +0.20. The two spreads weigh the ratio five times the scale: over those presses,
/// 71 of 75 named their own food (the plain distance: 60).
const SCALE_SPREAD: f64 = 0.1;

/// How far apart, in standard deviations, a press and a reference lie whose log stiffness and
/// log hardness per metre of edge differ by `ds` and `dh`: the difference is split into the
/// ratio (ds − dh)/√2, which the width cannot move, and the scale (ds + dh)/√2, which a wrong
/// width moves along, each over its spread. A plain Euclidean distance took a corn whose
/// width the camera saw 5 % wide for a potato (their references' ratios differ by 0.037,
/// their scales by 0.065) and a squash seen 11 % wide for an apple.
pub fn press_distance(ds: f64, dh: f64) -> f64 {
    let ratio = (ds - dh) / std::f64::consts::SQRT_2;
    let scale = (ds + dh) / std::f64::consts::SQRT_2;
    (ratio / RATIO_SPREAD).hypot(scale / SCALE_SPREAD)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn shipped() -> ProbeReferences {
        ProbeReferences::from_yaml(SHIPPED, "probe_reference.yaml").unwrap()
    }

    fn reference(refs: &ProbeReferences, name: &str) -> (f64, f64) {
        let m = refs.materials.iter().find(|m| m.material == name).unwrap();
        (m.stiffness_per_m, m.hardness_per_m)
    }

    /// A press that reads exactly a reference over a width the camera got 5 % wrong (±1 pixel
    /// of a 3–8 cm item) is still named that reference's food, for every food of the slicing
    /// table (the mission's candidates). The plain distance named 3 of them wrongly at +5 %
    /// and 4 at −5 %; at ±10 % this metric still confuses apple with potato and zucchini
    /// with corn, whose references lie nearly along the width's direction.
    #[test]
    fn a_width_seen_five_percent_off_does_not_change_the_material() {
        let refs = shipped();
        let table = crate::materials::SlicingTable::embedded();
        let known = |m: &str| table.get(m).is_some();
        let mut checked = 0;
        for m in refs.materials.iter().filter(|m| known(&m.material)) {
            let width = 0.05;
            for seen in [0.95, 1.05] {
                let (found, _) = refs
                    .classify(
                        m.stiffness_per_m * width,
                        m.hardness_per_m * width,
                        width * seen,
                        known,
                    )
                    .unwrap();
                assert_eq!(found.material, m.material, "seen {seen} of the width");
            }
            checked += 1;
        }
        assert_eq!(checked, 25, "seed 001's Table 6.1 has 25 materials");
    }

    /// What the plain distance confused: corn pressed over a width seen 5 % wide.
    #[test]
    fn corn_seen_wide_is_corn_not_potato() {
        let refs = shipped();
        let (k, h) = reference(&refs, "corn");
        let (found, d) = refs.classify(k * 0.05, h * 0.05, 0.0525, |_| true).unwrap();
        assert_eq!(found.material, "corn");
        assert!(d < 1.0, "{d}");
        // The ratio is what tells them apart: potato's is 0.037 (1.9 spreads) away.
        let (pk, ph) = reference(&refs, "potato");
        let apart = press_distance((k / pk).ln(), (h / ph).ln());
        assert!(apart > 1.5, "{apart}");
    }

    /// A table may hold one material at several sizes (`sous materials calibrate --size`):
    /// the nearest row names it.
    #[test]
    fn rows_of_one_material_at_two_sizes_both_name_it() {
        let text = "depth: 0.0008\nspeed: 0.005\nmaterials:\n  \
            - { material: cucumber, stiffness_per_m: 8.0e4, hardness_per_m: 76.0 }\n  \
            - { material: cucumber, stiffness_per_m: 7.0e4, hardness_per_m: 65.0 }\n  \
            - { material: zucchini, stiffness_per_m: 6.5e4, hardness_per_m: 64.0 }\n";
        let refs = ProbeReferences::from_yaml(text, "sizes.yaml").unwrap();
        let width = 0.05;
        let (found, d) = refs
            .classify(7.0e4 * width, 65.0 * width, width, |_| true)
            .unwrap();
        assert_eq!((found.material.as_str(), d), ("cucumber", 0.0));
    }

    #[test]
    fn no_width_or_force_classifies_nothing() {
        let refs = shipped();
        assert!(refs.classify(1e3, 1.0, 0.0, |_| true).is_none());
        assert!(refs.classify(-1e3, 1.0, 0.05, |_| true).is_none());
        assert!(refs.classify(1e3, 1.0, f64::NAN, |_| true).is_none());
        assert!(refs.classify(1e3, 1.0, 0.05, |_| false).is_none());
    }
}
