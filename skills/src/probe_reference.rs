//! What a knife press feels like on each known material, and the classifier that names the
//! material a new press feels most like: nearest neighbour on the logarithms of stiffness and
//! hardness against what each reference would read on an item of the width the camera sees
//! (a wider item presses back harder with the same flesh, a round one as the cube root of its
//! width, see [`ProbeReference::expected_press`]), in a metric that trusts their ratio more
//! than their common scale, since that width comes from the camera. The table is a YAML file
//! users can re-measure on their own knife and foods.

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
    /// Width of the item the reference was pressed on, m (the edge in contact across it):
    /// with `section`, what lets a press on an item of another width be compared. Without
    /// it the row is compared per metre of edge, as if the press grew with the width.
    #[serde(default)]
    pub width: Option<f64>,
    /// Shape of that item's section under the edge.
    #[serde(default)]
    pub section: Option<Section>,
    /// The colour the camera saw that item in, RGB grey levels 0–255 (`locate_item`'s
    /// `item.colour`): a press on an item of another colour is less likely this material.
    /// Without it the row is judged by the press alone.
    #[serde(default)]
    pub colour: Option<[f64; 3]>,
}

/// The shape of an item's section where the knife presses it.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Section {
    /// A flat top (a block): the whole width is pressed at once.
    Flat,
    /// A rounded top (a lying cylinder, an ellipsoid): the edge presses a chord that grows
    /// with the depth and the section's radius.
    Round,
}

impl Section {
    /// The name the table uses.
    pub fn as_str(self) -> &'static str {
        match self {
            Section::Flat => "flat",
            Section::Round => "round",
        }
    }
}

impl ProbeReference {
    /// The stiffness (N/m) and hardness (N) this row's material would read on an item whose
    /// edge in contact is `width` m, pressed by a probe that detects contact at `threshold`
    /// N and then presses the table's depth d further.
    ///
    /// Model (the food model's, `sim/src/food/cutting.rs`): the edge presses a line load
    /// q = c·δ at local indentation δ. A flat top of width w reads F = c·w·δ; a round top of
    /// radius ρ (∝ its width), indented δ at its crest, presses the chord where
    /// δ − x²/2ρ > 0 and reads F = A·δ^{3/2}, A = (4/3)·c·√(2ρ). Contact is detected at
    /// F_c = `threshold`, δ₀ into the item, so the hardness after d more is
    /// flat: H = F_c + c·w·d, linear in w;
    /// round: H^{2/3} = F_c^{2/3} + A^{2/3}·d, A^{2/3} ∝ w^{1/3}.
    /// The stiffness, a least-squares slope over the press, follows its secant (H − F_c)/d.
    /// Measured on the slicing mission's presses of 12 items 0.6–1.3× the catalogue's width:
    /// the log hardness within 0.06 of the prediction, where per metre of width was up to
    /// 0.32 off.
    pub fn expected_press(&self, width: f64, threshold: f64) -> (f64, f64) {
        let (Some(w0), Some(section)) = (self.width, self.section) else {
            return (self.stiffness_per_m * width, self.hardness_per_m * width);
        };
        let (k0, h0) = (self.stiffness_per_m * w0, self.hardness_per_m * w0);
        let r = width / w0;
        let excess = h0 - threshold;
        if excess <= 0.0 {
            // A press that never rose past its own contact threshold: nothing to scale by
            // but the width.
            return (k0 * r, h0 * r);
        }
        let h = match section {
            Section::Flat => threshold + excess * r,
            Section::Round => {
                let c = threshold.powf(2.0 / 3.0);
                (c + (h0.powf(2.0 / 3.0) - c) * r.cbrt()).powf(1.5)
            }
        };
        (k0 * (h - threshold) / excess, h)
    }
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
    /// Contact threshold of the reference presses, N (`probe_material`'s default when
    /// absent): the press's depth counts from where the force crossed it.
    #[serde(default = "default_threshold")]
    pub threshold: f64,
    /// One reference press per known material.
    pub materials: Vec<ProbeReference>,
}

/// `probe_material`'s default contact threshold, N.
fn default_threshold() -> f64 {
    0.5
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
                    .is_none_or(|w| w > 0.0 && w.is_finite())
                && m.width.is_none_or(|w| w > 0.0 && w.is_finite()))
            {
                return Err(format!(
                    "{file}: materials[{i}] ({}): stiffness_per_m, hardness_per_m, reference_hardness_w and width must be positive numbers",
                    m.material
                ));
            }
            if m.colour.is_some_and(|c| chromaticity(c).is_none()) {
                return Err(format!(
                    "{file}: materials[{i}] ({}): colour must be three grey levels in [0, 255], not all 0",
                    m.material
                ));
            }
            if m.width.is_some() != m.section.is_some() {
                return Err(format!(
                    "{file}: materials[{i}] ({}): give `width` and `section` together (the item the row was pressed on), or neither",
                    m.material
                ));
            }
        }
        if !(refs.threshold > 0.0 && refs.threshold.is_finite()) {
            return Err(format!(
                "{file}: `threshold` must be a positive number of newtons, got {}",
                refs.threshold
            ));
        }
        if refs.materials.is_empty() {
            return Err(format!("{file}: `materials` is empty"));
        }
        Ok(refs)
    }

    /// The reference nearest to a press of `stiffness` (N/m) and `hardness` (N) over `width`
    /// (m) of edge on an item the camera saw in `colour` (RGB, 0–255; `None`: not seen),
    /// among those `candidate` accepts, and its distance (in standard deviations, see
    /// [`press_distance`]) from what that reference would read there
    /// ([`ProbeReference::expected_press`]), its size and its colour.
    pub fn classify(
        &self,
        stiffness: f64,
        hardness: f64,
        width: f64,
        colour: Option<[f64; 3]>,
        candidate: impl Fn(&str) -> bool,
    ) -> Option<(&ProbeReference, f64)> {
        if !(stiffness > 0.0 && hardness > 0.0 && width > 0.0 && width.is_finite()) {
            return None;
        }
        self.materials
            .iter()
            .filter(|m| candidate(&m.material))
            .map(|m| {
                let (k, h) = m.expected_press(width, self.threshold);
                let press = press_distance((stiffness / k).ln(), (hardness / h).ln());
                let size = m.width.map_or(0.0, |w0| (width / w0).ln() / SIZE_SPREAD);
                let hue = match (colour, m.colour) {
                    (Some(a), Some(b)) => colour_distance(a, b).unwrap_or(0.0),
                    _ => 0.0,
                };
                (m, press.hypot(size).hypot(hue))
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

/// Spread of the common scale of stiffness and hardness about what the reference predicts
/// (the log of their product over 2, times √2): the camera's width of the item (±1 pixel is
/// ±2–5 % of a 3–8 cm item, and a tall item's outline is seen larger, +11–13 % for a squash)
/// and how far the model of [`ProbeReference::expected_press`] is off. Measured on the
/// slicing mission's press (the same 75 presses; the frozen lemon left out): mean −0.024,
/// standard deviation 0.054 at the catalogue's sizes; −0.032 and 0.038 on 12 items of other
/// sizes (0.6–1.3× the catalogue's width), where per metre of width it was off by up to 0.43.
const SCALE_SPREAD: f64 = 0.05;

/// How much the width of one food's items varies, in natural-log units: a press is likelier
/// from a food whose reference item was about as wide as this one. The press alone measures
/// little more than the flesh's modulus at the item's size, and foods of nearly one modulus
/// (a small bell pepper and a banana, a large one and an onion) differ mostly in size. 0.25
/// (items of a food within ±30 % of its reference): on the presses of [`SCALE_SPREAD`], with
/// the prediction alone 58 of the 75 named their food, with this term 71, and 11 of the 12 of
/// other sizes (per metre of width: 71 and 7).
const SIZE_SPREAD: f64 = 0.25;

/// Spread of an item's chromaticity (its RGB over their sum) about its food's reference, as
/// the camera sees it. The chromaticity leaves out the light's brightness (the scene's
/// exposure scales all three channels). In the slicing cell the median is its food's colour
/// exactly (99 items of 25 foods at 0.7–1.5× their size), so the spread stands for a real
/// camera's. The catalogue's foods come in twenty colours (`sim/src/cell_camera.rs`), those
/// of one chromaticity 0.036–0.07 apart and of other brightness; between foods of one colour
/// (a cucumber and a zucchini) the press alone decides. Measured on the slicing mission's press
/// of one item of each of the 25 foods of Table 6.1 at 0.7, 1, 1.3 and 1.5× its width: of
/// the 90 presses made at seed 3, 88 named their food (a small bread read as tofu, a frozen
/// lemon, whose skin cracks under the press, as kiwi), 73 without the colour (a zucchini
/// 1.3–1.5× the reference's width was taken for corn, which cannot be sliced); at seed 5, 90
/// of 90. A real camera's white balance drifts more: re-measure the
/// references with it (`sous materials calibrate` on its frames), or leave `colour` out.
const COLOUR_SPREAD: f64 = 0.02;

/// Spread of an item's brightness (the mean of its channels) about its food's reference, in
/// natural-log units: the light and the camera's exposure move it (±30 % is 0.26), so it
/// weighs less than the chromaticity, but it tells a dark brown mushroom cap from pale chicken
/// of nearly one chromaticity (0.036 apart).
const BRIGHTNESS_SPREAD: f64 = 0.3;

/// Whether `colour` is three grey levels in [0, 255], as a camera reads them.
pub fn is_grey_levels(colour: [f64; 3]) -> bool {
    colour.iter().all(|c| (0.0..=255.0).contains(c))
}

/// `colour` (RGB) over the sum of its channels; `None` for black or a value outside 0–255.
fn chromaticity(colour: [f64; 3]) -> Option<nalgebra::Vector3<f64>> {
    let sum: f64 = colour.iter().sum();
    (is_grey_levels(colour) && sum > 0.0).then(|| nalgebra::Vector3::from(colour) / sum)
}

/// How far apart two colours (RGB) lie, in spreads: their chromaticities over
/// [`COLOUR_SPREAD`] and their brightness ratio's log over [`BRIGHTNESS_SPREAD`].
fn colour_distance(a: [f64; 3], b: [f64; 3]) -> Option<f64> {
    let (ca, cb) = (chromaticity(a)?, chromaticity(b)?);
    let brightness = (a.iter().sum::<f64>() / b.iter().sum::<f64>()).ln();
    Some(((ca - cb).norm() / COLOUR_SPREAD).hypot(brightness / BRIGHTNESS_SPREAD))
}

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

    /// The press a reference's own item gives, and that item's width.
    fn own_press(refs: &ProbeReferences, m: &ProbeReference) -> (f64, f64, f64) {
        let w0 = m.width.expect("the shipped rows say their width");
        let (k, h) = m.expected_press(w0, refs.threshold);
        (k, h, w0)
    }

    /// A press that reads exactly a reference over a width the camera got 5 % wrong (±1 pixel
    /// of a 3–8 cm item) is still named that reference's food, for every food of the slicing
    /// table (the mission's candidates).
    #[test]
    fn a_width_seen_five_percent_off_does_not_change_the_material() {
        let refs = shipped();
        let table = crate::materials::SlicingTable::embedded();
        let known = |m: &str| table.get(m).is_some();
        let mut checked = 0;
        for m in refs.materials.iter().filter(|m| known(&m.material)) {
            let (k, h, w0) = own_press(&refs, m);
            for seen in [0.95, 1.05] {
                let (found, _) = refs.classify(k, h, w0 * seen, None, known).unwrap();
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
        let corn = refs
            .materials
            .iter()
            .find(|m| m.material == "corn")
            .unwrap();
        let (k, h, w0) = own_press(&refs, corn);
        let (found, d) = refs.classify(k, h, w0 * 1.05, None, |_| true).unwrap();
        assert_eq!(found.material, "corn");
        assert!(d < 1.0, "{d}");
    }

    /// The press model: a flat top's hardness above the contact threshold grows with the
    /// width, a round top's as H^{2/3} − F_c^{2/3} ∝ w^{1/3}; the stiffness follows the
    /// hardness above the threshold; a row without its item's width scales per metre.
    #[test]
    fn presses_are_predicted_at_other_widths_by_the_section() {
        let row = |section| ProbeReference {
            material: "x".into(),
            stiffness_per_m: 4.0e4,
            hardness_per_m: 40.0,
            reference_hardness_w: None,
            width: Some(0.05),
            section,
            colour: None,
        };
        let (fc, h0, k0) = (0.5, 2.0, 2000.0);
        let (k, h) = row(Some(Section::Flat)).expected_press(0.1, fc);
        assert!((h - (fc + 2.0 * (h0 - fc))).abs() < 1e-12, "{h}");
        assert!((k - 2.0 * k0).abs() < 1e-9, "{k}");
        let (k, h) = row(Some(Section::Round)).expected_press(0.1, fc);
        let c = fc.powf(2.0 / 3.0);
        let lhs = h.powf(2.0 / 3.0) - c;
        let rhs = (h0.powf(2.0 / 3.0) - c) * 2.0f64.cbrt();
        assert!((lhs - rhs).abs() < 1e-12, "{lhs} vs {rhs}");
        assert!((k - k0 * (h - fc) / (h0 - fc)).abs() < 1e-9, "{k}");
        // Twice as wide, a round top presses back far less than twice as hard.
        assert!(h > h0 && h < 1.5 * h0, "{h}");
        let (k, h) = ProbeReference {
            width: None,
            section: None,
            ..row(None)
        }
        .expected_press(0.1, fc);
        assert_eq!((k, h), (4000.0, 4.0));
    }

    /// A table may hold one material at several sizes (`sous materials calibrate --size`):
    /// the row of the size pressed names it, and a press on an item halfway between two
    /// foods' sizes is named by the press, not by the size.
    #[test]
    fn rows_of_one_material_at_two_sizes_both_name_it() {
        let text = "depth: 0.0008\nspeed: 0.005\nmaterials:\n  \
            - { material: cucumber, stiffness_per_m: 8.0e4, hardness_per_m: 76.0, width: 0.04, section: round }\n  \
            - { material: cucumber, stiffness_per_m: 7.0e4, hardness_per_m: 65.0, width: 0.05, section: round }\n  \
            - { material: zucchini, stiffness_per_m: 6.5e4, hardness_per_m: 64.0, width: 0.036, section: round }\n";
        let refs = ProbeReferences::from_yaml(text, "sizes.yaml").unwrap();
        let (found, d) = refs
            .classify(7.0e4 * 0.05, 65.0 * 0.05, 0.05, None, |_| true)
            .unwrap();
        assert_eq!((found.material.as_str(), d), ("cucumber", 0.0));
        let zucchini = &refs.materials[2];
        let (k, h) = zucchini.expected_press(0.043, refs.threshold);
        let (found, _) = refs.classify(k, h, 0.043, None, |_| true).unwrap();
        assert_eq!(found.material, "zucchini");
    }

    /// A zucchini 1.5× as wide as its reference presses like a corn of that width more than
    /// like a zucchini so far from its reference's size (corn cannot be sliced); seen green,
    /// it is a zucchini. Every shipped row says the colour its item was seen in.
    #[test]
    fn a_wide_zucchini_is_named_by_its_colour_where_its_press_says_corn() {
        let refs = shipped();
        assert!(refs.materials.iter().all(|m| m.colour.is_some()));
        let zucchini = refs
            .materials
            .iter()
            .find(|m| m.material == "zucchini")
            .unwrap();
        let width = 1.5 * zucchini.width.unwrap();
        let (k, h) = zucchini.expected_press(width, refs.threshold);
        let by_press = refs.classify(k, h, width, None, |_| true).unwrap().0;
        assert_eq!(by_press.material, "corn");
        let green = zucchini.colour;
        let (found, d) = refs.classify(k, h, width, green, |_| true).unwrap();
        assert_eq!(found.material, "zucchini");
        // Only the size term is left: ln 1.5 / 0.25.
        assert!((d - 1.5f64.ln() / SIZE_SPREAD).abs() < 1e-9, "{d}");
        // Half the exposure moves the brightness 2.3 spreads, not the chromaticity: the same verdict.
        let dim = green.map(|c| c.map(|v| v / 2.0));
        assert_eq!(
            refs.classify(k, h, width, dim, |_| true)
                .unwrap()
                .0
                .material,
            "zucchini"
        );
    }

    #[test]
    fn a_colour_out_of_range_is_refused_with_its_row() {
        for colour in ["[0, 0, 0]", "[300, 10, 10]", "[-1, 10, 10]"] {
            let text = format!(
                "depth: 0.0008\nspeed: 0.005\nmaterials:\n  \
                 - {{ material: cucumber, stiffness_per_m: 8.0e4, hardness_per_m: 76.0, colour: {colour} }}\n"
            );
            let e = ProbeReferences::from_yaml(&text, "t.yaml").unwrap_err();
            assert!(
                e.contains("materials[0] (cucumber)") && e.contains("colour"),
                "{e}"
            );
        }
    }

    #[test]
    fn a_row_gives_its_width_and_section_together() {
        let text = "depth: 0.0008\nspeed: 0.005\nmaterials:\n  \
            - { material: cucumber, stiffness_per_m: 8.0e4, hardness_per_m: 76.0, width: 0.04 }\n";
        let e = ProbeReferences::from_yaml(text, "t.yaml").unwrap_err();
        assert!(
            e.contains("materials[0] (cucumber)") && e.contains("`section`"),
            "{e}"
        );
        let text = "depth: 0.0008\nspeed: 0.005\nmaterials:\n  \
            - { material: cucumber, stiffness_per_m: 8.0e4, hardness_per_m: 76.0, width: 0.04, section: oval }\n";
        let e = ProbeReferences::from_yaml(text, "t.yaml").unwrap_err();
        assert!(e.contains("t.yaml:4:") && e.contains("oval"), "{e}");
    }

    #[test]
    fn no_width_or_force_classifies_nothing() {
        let refs = shipped();
        assert!(refs.classify(1e3, 1.0, 0.0, None, |_| true).is_none());
        assert!(refs.classify(-1e3, 1.0, 0.05, None, |_| true).is_none());
        assert!(refs.classify(1e3, 1.0, f64::NAN, None, |_| true).is_none());
        assert!(refs.classify(1e3, 1.0, 0.05, None, |_| false).is_none());
    }
}
