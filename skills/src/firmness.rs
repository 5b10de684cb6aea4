//! Seed 002's firmness levels 1 (softest) to 10 (hardest) and the table of force policies
//! learned per level (§III-D), a YAML file `sous learn cut --table` writes and the
//! `lookup_policy` node reads.
//!
//! Seed 002's levels are people's judgement of how hard they would cut a food; it gives no
//! level per food. Here a food's level follows from seed 000's reference hardness w (the
//! force to press a 1 cm flat disc 5 mm into it), on a log scale spanning the catalogue:
//! level = 1 + round(9 · ln(w / 1.5 N) / ln(135 N / 1.5 N)), clamped to 1–10 (bread,
//! w = 1.6 N, is 1; carrot, 134 N, is 10; banana 5; cucumber 7). An assumption, stated.

use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};

use crate::generators::force_policy::PolicyParameters;

/// w of level 1 and of level 10, N.
const SOFTEST_W: f64 = 1.5;
const HARDEST_W: f64 = 135.0;

/// The firmness level (1–10) of a food of reference hardness `w` (N).
pub fn level_of(w: f64) -> u8 {
    if w.is_nan() || w <= 0.0 {
        return 1;
    }
    let span = (HARDEST_W / SOFTEST_W).ln();
    (1.0 + (9.0 * (w / SOFTEST_W).ln() / span).round()).clamp(1.0, 10.0) as u8
}

/// One level's learned policy.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PolicyEntry {
    /// The learned θ (see [`PolicyParameters`] for the units).
    pub theta: PolicyParameters,
    /// The food it was learned on.
    pub food: String,
    /// The reward J it reached on that food (negative; nearer 0 is better).
    pub reward: f64,
}

/// The table: level → policy. Levels without an entry borrow the nearest one's.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PolicyTable {
    /// Firmness level (1–10) → its learned policy.
    pub levels: BTreeMap<u8, PolicyEntry>,
}

impl PolicyTable {
    /// Parses `text` (`file` names it in errors, with line and column).
    pub fn from_yaml(text: &str, file: &str) -> Result<Self, String> {
        let table: PolicyTable = crate::yaml_file::parse(text).map_err(|e| e.located(file))?;
        for (level, entry) in &table.levels {
            if !(1..=10).contains(level) {
                return Err(format!("{file}: level {level}: levels run from 1 to 10"));
            }
            if entry.theta.iter().any(|x| !x.is_finite()) {
                return Err(format!(
                    "{file}: level {level}: theta must be four finite numbers"
                ));
            }
        }
        Ok(table)
    }

    /// The table as YAML with a header comment giving the policy's units, the file
    /// [`PolicyTable::from_yaml`] reads back.
    pub fn to_yaml(&self) -> String {
        format!(
            "# Force policies learned per firmness level (seed 002 §III-D), written by\n\
             # `sous learn cut --table`: ΔF_z [N per 10 ms] = θ1·x [cm] + θ2·ẋ [cm/s] + θ3·ẍ [m/s²] + θ4.\n{}",
            serde_yaml::to_string(self).unwrap_or_default()
        )
    }

    /// The entry for `level`, or the nearest level's (the softer one on a tie), with the
    /// level it comes from.
    pub fn nearest(&self, level: u8) -> Option<(u8, &PolicyEntry)> {
        self.levels
            .iter()
            .min_by_key(|(l, _)| ((**l as i16 - level as i16).abs(), **l))
            .map(|(l, e)| (*l, e))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_levels_span_the_catalogue_on_a_log_scale() {
        assert_eq!(level_of(1.56), 1); // bread
        assert_eq!(level_of(9.74), 5); // banana
        assert_eq!(level_of(31.4), 7); // cucumber
        assert_eq!(level_of(133.5), 10); // carrot
        assert_eq!(level_of(1000.0), 10);
        assert_eq!(level_of(f64::NAN), 1);
    }

    #[test]
    fn a_missing_level_borrows_the_nearest_and_bad_files_say_where() {
        let text = "levels:\n  5: { theta: [0.0, 1.0, 0.0, 0.3], food: banana, reward: -0.1 }\n  7: { theta: [0.0, 0.8, 0.1, 0.45], food: cucumber, reward: -0.44 }\n";
        let t = PolicyTable::from_yaml(text, "f.yaml").expect("parses");
        assert_eq!(t.nearest(6).map(|(l, _)| l), Some(5));
        assert_eq!(
            t.nearest(9).map(|(l, e)| (l, e.food.as_str())),
            Some((7, "cucumber"))
        );
        assert_eq!(
            PolicyTable::from_yaml(&t.to_yaml(), "again").expect("round trip"),
            t
        );
        let bad = PolicyTable::from_yaml(
            "levels:\n  12: { theta: [0, 0, 0, 0], food: x, reward: 0 }\n",
            "f.yaml",
        );
        assert!(bad.unwrap_err().contains("levels run from 1 to 10"));
        let typo = PolicyTable::from_yaml("levels:\n  3: { thetta: [0, 0, 0, 0] }\n", "f.yaml");
        assert!(typo.unwrap_err().starts_with("f.yaml:2:"));
    }
}
