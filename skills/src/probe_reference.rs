//! What a knife press feels like on each known material, and the classifier that names the
//! material a new press feels most like: nearest neighbour on the logarithms of stiffness and
//! hardness per metre of edge in contact (a wider item presses back harder with the same
//! flesh). The table is a YAML file users can re-measure on their own knife and foods.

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
    /// (m) of edge, among those `candidate` accepts, and its distance (in natural-log units).
    pub fn classify(
        &self,
        stiffness: f64,
        hardness: f64,
        width: f64,
        candidate: impl Fn(&str) -> bool,
    ) -> Option<(&ProbeReference, f64)> {
        if !(stiffness > 0.0 && hardness > 0.0 && width > 0.0) {
            return None;
        }
        let (s, h) = ((stiffness / width).ln(), (hardness / width).ln());
        self.materials
            .iter()
            .filter(|m| candidate(&m.material))
            .map(|m| {
                let d = ((m.stiffness_per_m.ln() - s).powi(2)
                    + (m.hardness_per_m.ln() - h).powi(2))
                .sqrt();
                (m, d)
            })
            .min_by(|a, b| a.1.total_cmp(&b.1))
    }
}
