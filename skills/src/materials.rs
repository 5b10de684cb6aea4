//! The slicing-parameter table (seed 001, Table 6.1) as a YAML file users edit
//! (`trees/materials/slicing.yaml`): per material the sawing amplitude and the height of one
//! slicing action in metres, or why it cannot be sliced. Loaded strictly, errors at
//! file:line:column; a copy of the shipped file is built in, so nodes work without a path.

use std::path::Path;
use std::sync::{Arc, OnceLock};

use serde::de::{self, Deserializer, MapAccess, Visitor};
use serde::Deserialize;

/// The shipped table, built into the binary.
pub const EMBEDDED: &str = include_str!("../../trees/materials/slicing.yaml");
/// The name errors in the built-in copy carry.
pub const EMBEDDED_NAME: &str = "trees/materials/slicing.yaml (built in)";

/// Largest amplitude accepted, m (exclusive; the cell's reach along the board is ≈ 0.3 m).
pub const MAX_AMPLITUDE: f64 = 0.3;
/// Largest height of one action accepted, m (exclusive; no catalogue item is taller).
pub const MAX_HEIGHT: f64 = 0.15;

/// What the table says of one material.
#[derive(Clone, Debug, PartialEq)]
pub enum Slicing {
    /// Sawing amplitude along the blade and downward height of one action, m.
    Parameters {
        /// Sawing amplitude along the blade, m (0 ≤ amplitude < [`MAX_AMPLITUDE`]).
        amplitude: f64,
        /// Downward travel of one slicing action, m (0 < height < [`MAX_HEIGHT`]).
        height: f64,
    },
    /// The material cannot be sliced, and why.
    NotSliceable {
        /// Why, as the table gives it (free text).
        reason: String,
    },
}

/// One row of the table.
#[derive(Clone, Debug, PartialEq)]
pub struct MaterialEntry {
    /// Material name, the key under `materials:` (unique in a table).
    pub name: String,
    /// Its slicing parameters, or why it has none.
    pub slicing: Slicing,
    /// Where the numbers come from (free text).
    pub source: String,
}

/// The whole table, in file order.
#[derive(Clone, Debug, PartialEq)]
pub struct SlicingTable {
    entries: Vec<MaterialEntry>,
}

/// A table file that failed to load.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum MaterialsError {
    /// The YAML is malformed or breaks the schema at a known place.
    #[error("{file}:{line}:{column}: {message}")]
    Invalid {
        /// The file path, or [`EMBEDDED_NAME`] for the built-in copy.
        file: String,
        /// 1-based line.
        line: usize,
        /// 1-based column.
        column: usize,
        /// What is wrong there.
        message: String,
    },
    /// A failure with no position: the file cannot be read, the table is empty, or the
    /// parser gave no location.
    #[error("{file}: {message}")]
    Other {
        /// The file path, or [`EMBEDDED_NAME`] for the built-in copy.
        file: String,
        /// What is wrong.
        message: String,
    },
}

/// Why a material has no slicing parameters. The display starts with the failure code a
/// node reports (`not_sliceable`, `invalid_input`).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SlicingLookupError {
    /// The table lists the material as not sliceable.
    #[error("not_sliceable: {material}: {reason}")]
    NotSliceable {
        /// The material asked for.
        material: String,
        /// The table's reason.
        reason: String,
    },
    /// `hint` is empty or " (did you mean …?)".
    #[error("invalid_input: unknown material `{material}`{hint} (known: {known})")]
    Unknown {
        /// The material asked for.
        material: String,
        /// Empty, or ` (did you mean …?)` naming the nearest known material.
        hint: String,
        /// Every material in the table, comma-separated, in file order.
        known: String,
    },
}

impl SlicingTable {
    /// Parses `text`; `file` names it in errors.
    pub fn from_yaml(text: &str, file: &str) -> Result<SlicingTable, MaterialsError> {
        let parsed: TableFile = crate::yaml_file::parse(text).map_err(|e| match e.at {
            Some((line, column)) => MaterialsError::Invalid {
                file: file.to_string(),
                line,
                column,
                message: e.message,
            },
            None => MaterialsError::Other {
                file: file.to_string(),
                message: e.message,
            },
        })?;
        if parsed.materials.0.is_empty() {
            return Err(MaterialsError::Other {
                file: file.to_string(),
                message: "materials: the table is empty".into(),
            });
        }
        Ok(SlicingTable {
            entries: parsed.materials.0,
        })
    }

    /// Reads and parses a table file.
    pub fn load(path: &Path) -> Result<SlicingTable, MaterialsError> {
        let file = path.display().to_string();
        let text = std::fs::read_to_string(path).map_err(|e| MaterialsError::Other {
            file: file.clone(),
            message: e.to_string(),
        })?;
        SlicingTable::from_yaml(&text, &file)
    }

    /// The built-in copy of the shipped table (parsed once).
    pub fn embedded() -> Arc<SlicingTable> {
        static TABLE: OnceLock<Arc<SlicingTable>> = OnceLock::new();
        TABLE
            .get_or_init(|| {
                // The shipped file is checked by this module's tests; should it ever be
                // broken, an empty table makes every lookup fail with "unknown material".
                Arc::new(
                    SlicingTable::from_yaml(EMBEDDED, EMBEDDED_NAME).unwrap_or(SlicingTable {
                        entries: Vec::new(),
                    }),
                )
            })
            .clone()
    }

    /// Every row, in file order.
    pub fn entries(&self) -> &[MaterialEntry] {
        &self.entries
    }

    /// The row named exactly `material` (case-sensitive), if any.
    pub fn get(&self, material: &str) -> Option<&MaterialEntry> {
        self.entries.iter().find(|e| e.name == material)
    }

    /// Amplitude and height (m) of `material`, or why there are none.
    pub fn parameters(&self, material: &str) -> Result<(f64, f64), SlicingLookupError> {
        match self.get(material).map(|e| &e.slicing) {
            Some(Slicing::Parameters { amplitude, height }) => Ok((*amplitude, *height)),
            Some(Slicing::NotSliceable { reason }) => Err(SlicingLookupError::NotSliceable {
                material: material.to_string(),
                reason: reason.clone(),
            }),
            None => Err(SlicingLookupError::Unknown {
                material: material.to_string(),
                hint: sous_engine::yaml::diagnostics::did_you_mean(
                    material,
                    self.entries.iter().map(|e| e.name.as_str()),
                )
                .map_or_else(String::new, |h| format!(" ({h})")),
                known: self
                    .entries
                    .iter()
                    .map(|e| e.name.as_str())
                    .collect::<Vec<_>>()
                    .join(", "),
            }),
        }
    }
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct TableFile {
    materials: Materials,
}

/// The `materials:` map, in file order, refusing duplicate names.
struct Materials(Vec<MaterialEntry>);

impl<'de> Deserialize<'de> for Materials {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct MaterialsVisitor;
        impl<'de> Visitor<'de> for MaterialsVisitor {
            type Value = Materials;
            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                f.write_str("a map from material names to their slicing parameters")
            }
            fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<Materials, A::Error> {
                let mut entries: Vec<MaterialEntry> = Vec::new();
                while let Some(name) = map.next_key::<String>()? {
                    if entries.iter().any(|e| e.name == name) {
                        return Err(de::Error::custom(format!(
                            "materials.{name}: duplicate material"
                        )));
                    }
                    if name.is_empty() || name.chars().any(char::is_whitespace) {
                        return Err(de::Error::custom(format!(
                            "materials: `{name}` is not a material name (one word, no spaces)"
                        )));
                    }
                    let raw: RawEntry = map.next_value_seed(EntrySeed(&name))?;
                    entries.push(raw.0);
                }
                Ok(Materials(entries))
            }
        }
        d.deserialize_map(MaterialsVisitor)
    }
}

/// One entry, read field by field so that each error is raised where its value is.
struct RawEntry(MaterialEntry);

struct EntrySeed<'a>(&'a str);

const FIELDS: &[&str] = &["amplitude", "height", "not_sliceable", "source"];

impl<'de> de::DeserializeSeed<'de> for EntrySeed<'_> {
    type Value = RawEntry;
    fn deserialize<D: Deserializer<'de>>(self, d: D) -> Result<RawEntry, D::Error> {
        d.deserialize_map(self)
    }
}

impl<'de> Visitor<'de> for EntrySeed<'_> {
    type Value = RawEntry;

    fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
        write!(
            f,
            "materials.{}: a map with `amplitude` and `height` (m), or `not_sliceable` (a reason)",
            self.0
        )
    }

    fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<RawEntry, A::Error> {
        let name = self.0;
        let (mut amplitude, mut height, mut reason, mut source) =
            (None::<f64>, None::<f64>, None::<String>, None::<String>);
        while let Some(key) = map.next_key::<String>()? {
            let duplicate = || -> A::Error {
                de::Error::custom(format!("materials.{name}: duplicate `{key}`"))
            };
            match key.as_str() {
                "amplitude" => {
                    if amplitude.is_some() {
                        return Err(duplicate());
                    }
                    amplitude = Some(map.next_value_seed(Metres {
                        what: "amplitude",
                        material: name,
                        lo_open: false,
                        hi: MAX_AMPLITUDE,
                    })?);
                }
                "height" => {
                    if height.is_some() {
                        return Err(duplicate());
                    }
                    height = Some(map.next_value_seed(Metres {
                        what: "height",
                        material: name,
                        lo_open: true,
                        hi: MAX_HEIGHT,
                    })?);
                }
                "not_sliceable" => {
                    if reason.is_some() {
                        return Err(duplicate());
                    }
                    let r: String = map.next_value()?;
                    if r.trim().is_empty() {
                        return Err(de::Error::custom(format!(
                            "materials.{name}.not_sliceable: give the reason"
                        )));
                    }
                    reason = Some(r);
                }
                "source" => {
                    if source.is_some() {
                        return Err(duplicate());
                    }
                    source = Some(map.next_value()?);
                }
                other => return Err(de::Error::unknown_field(other, FIELDS)),
            }
        }
        let slicing = match (amplitude, height, reason) {
            (Some(amplitude), Some(height), None) => Slicing::Parameters { amplitude, height },
            (None, None, Some(reason)) => Slicing::NotSliceable { reason },
            (_, _, Some(_)) => {
                return Err(de::Error::custom(format!(
                    "materials.{name}: `not_sliceable` goes without `amplitude` and `height`"
                )))
            }
            (None, _, None) => {
                return Err(de::Error::custom(format!(
                    "materials.{name}: missing `amplitude` (m), or `not_sliceable: reason`"
                )))
            }
            (Some(_), None, None) => {
                return Err(de::Error::custom(format!(
                    "materials.{name}: missing `height` (m)"
                )))
            }
        };
        Ok(RawEntry(MaterialEntry {
            name: name.to_string(),
            slicing,
            source: source.unwrap_or_default(),
        }))
    }
}

/// A length in metres in [0, hi) (or (0, hi) when `lo_open`), checked while the scalar is
/// read so the error carries its position.
#[derive(Clone, Copy)]
struct Metres<'a> {
    what: &'a str,
    material: &'a str,
    lo_open: bool,
    hi: f64,
}

impl<'de> Visitor<'de> for Metres<'_> {
    type Value = f64;

    fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
        write!(
            f,
            "a number of metres for materials.{}.{}",
            self.material, self.what
        )
    }

    fn visit_f64<E: de::Error>(self, v: f64) -> Result<f64, E> {
        let low = if self.lo_open { v <= 0.0 } else { v < 0.0 };
        if !v.is_finite() || low || v >= self.hi {
            let open = if self.lo_open { "(" } else { "[" };
            Err(E::custom(format!(
                "materials.{}.{} must be in {open}0, {}) m, got {v}",
                self.material, self.what, self.hi
            )))
        } else {
            Ok(v)
        }
    }

    fn visit_i64<E: de::Error>(self, v: i64) -> Result<f64, E> {
        self.visit_f64(v as f64)
    }

    fn visit_u64<E: de::Error>(self, v: u64) -> Result<f64, E> {
        self.visit_f64(v as f64)
    }
}

impl<'de> de::DeserializeSeed<'de> for Metres<'_> {
    type Value = f64;
    fn deserialize<D: Deserializer<'de>>(self, d: D) -> Result<f64, D::Error> {
        d.deserialize_f64(self)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn error_of(text: &str) -> MaterialsError {
        SlicingTable::from_yaml(text, "m.yaml").expect_err("refused")
    }

    fn at(e: &MaterialsError) -> (usize, usize, &str) {
        match e {
            MaterialsError::Invalid {
                line,
                column,
                message,
                ..
            } => (*line, *column, message.as_str()),
            other => panic!("no position: {other}"),
        }
    }

    #[test]
    fn the_shipped_table_is_seed_001_table_6_1_in_metres() {
        let t = SlicingTable::from_yaml(EMBEDDED, EMBEDDED_NAME).expect("shipped table");
        assert_eq!(t.entries().len(), 25);
        assert_eq!(t.parameters("cucumber"), Ok((0.069, 0.04)));
        assert_eq!(t.parameters("portobello_mushroom"), Ok((0.08, 0.0075)));
        assert_eq!(t.parameters("tofu"), Ok((0.0, 0.05)));
        let e = t.parameters("corn").unwrap_err().to_string();
        assert!(
            e.starts_with("not_sliceable: corn: seed 001 could not cut corn"),
            "{e}"
        );
        assert!(t
            .parameters("spaghetti_squash")
            .unwrap_err()
            .to_string()
            .starts_with("not_sliceable"));
        let e = t.parameters("cucmber").unwrap_err().to_string();
        assert!(
            e.starts_with("invalid_input: unknown material `cucmber` (did you mean `cucumber`?)"),
            "{e}"
        );
        assert!(t.entries().iter().all(|e| e.source.contains("Table 6.1")));
        // Every row of the paper's table, with its numbers (cm) — a typo in the file shows.
        let paper: [(&str, f64, f64); 23] = [
            ("apple", 5.5, 2.0),
            ("banana", 4.2, 2.0),
            ("bell_pepper", 5.5, 2.0),
            ("bread", 8.0, 1.0),
            ("broccoli", 7.0, 2.0),
            ("cucumber", 6.9, 4.0),
            ("frozen_lemon", 6.0, 1.5),
            ("kiwi", 4.2, 2.0),
            ("lemon", 6.0, 2.5),
            ("old_banana", 4.2, 1.5),
            ("old_carrot", 3.3, 2.0),
            ("old_celery", 6.0, 2.0),
            ("old_cheese", 6.0, 3.0),
            ("old_cucumber", 6.9, 2.0),
            ("old_tomato", 6.0, 1.5),
            ("old_watermelon", 7.0, 1.5),
            ("onion", 5.0, 2.0),
            ("orange", 5.0, 2.0),
            ("portobello_mushroom", 8.0, 0.75),
            ("potato", 6.0, 3.0),
            ("tofu", 0.0, 5.0),
            ("tomato", 6.4, 2.5),
            ("zucchini", 5.0, 2.5),
        ];
        for (name, a, h) in paper {
            let (am, hm) = t.parameters(name).expect(name);
            assert!(
                (am - a / 100.0).abs() < 1e-12 && (hm - h / 100.0).abs() < 1e-12,
                "{name}"
            );
        }
        assert_eq!(SlicingTable::embedded().entries().len(), 25);
    }

    #[test]
    fn malformed_entries_are_refused_at_their_position() {
        let text = "materials:\n  apple: { amplitude: 0.055, height: 0.02 }\n  pear: { amplitude: -0.01, height: 0.02 }\n";
        let e = error_of(text);
        let (line, column, message) = at(&e);
        assert_eq!((line, column), (3, 22), "{e}");
        assert!(
            message.contains("materials.pear.amplitude must be in [0, 0.3) m, got -0.01"),
            "{e}"
        );
        assert!(e.to_string().starts_with("m.yaml:3:22: "), "{e}");

        let e = error_of("materials:\n  pear: { amplitude: 0.05, height: .nan }\n");
        assert_eq!(at(&e).0, 2, "{e}");
        assert!(
            at(&e).2.contains("height must be in (0, 0.15) m, got NaN"),
            "{e}"
        );
        let e = error_of("materials:\n  pear: { amplitude: 0.05, height: 0 }\n");
        assert!(at(&e).2.contains("height must be in (0, 0.15)"), "{e}");

        // Errors of a whole entry point at the start of its map (serde_yaml's position of
        // the mapping being read), and name the field.
        let e = error_of("materials:\n  pear:\n    amplitude: 0.05\n    hieght: 0.02\n");
        let (line, _, message) = at(&e);
        assert_eq!(line, 3, "{e}");
        assert!(message.contains("unknown field `hieght`"), "{e}");

        let e = error_of("materials:\n  pear: { amplitude: 0.05 }\n");
        assert!(at(&e).2.contains("materials.pear: missing `height`"), "{e}");
        let e = error_of(
            "materials:\n  pear: { amplitude: 0.05, height: 0.02, not_sliceable: hard }\n",
        );
        assert!(at(&e).2.contains("`not_sliceable` goes without"), "{e}");
        let e = error_of("materials:\n  corn: { not_sliceable: \"\" }\n");
        assert!(at(&e).2.contains("give the reason"), "{e}");
        let e = error_of("materials:\n  pear: { amplitude: fast, height: 0.02 }\n");
        assert!(at(&e).2.contains("a number of metres"), "{e}");

        let e = error_of("materials:\n  pear: { amplitude: 0.05, height: 0.02 }\n  pear: { amplitude: 0.04, height: 0.02 }\n");
        assert!(
            at(&e).2.contains("materials.pear: duplicate material"),
            "{e}"
        );
        let e = error_of("material:\n  pear: { amplitude: 0.05, height: 0.02 }\n");
        assert!(at(&e).2.contains("unknown field `material`"), "{e}");
        let e = SlicingTable::from_yaml("materials: {}\n", "m.yaml").unwrap_err();
        assert!(e.to_string().contains("empty"), "{e}");
        let e = SlicingTable::load(Path::new("/nonexistent/slicing.yaml")).unwrap_err();
        assert!(
            e.to_string().starts_with("/nonexistent/slicing.yaml: "),
            "{e}"
        );
    }

    #[test]
    fn an_edited_table_is_read_as_written() {
        let t = SlicingTable::from_yaml(
            "materials:\n  mango: { amplitude: 0.05, height: 0.02, source: \"our trial, 2026\" }\n  coconut: { not_sliceable: \"shell\" }\n",
            "m.yaml",
        )
        .unwrap();
        assert_eq!(t.parameters("mango"), Ok((0.05, 0.02)));
        assert_eq!(t.get("mango").unwrap().source, "our trial, 2026");
        assert_eq!(
            t.parameters("coconut"),
            Err(SlicingLookupError::NotSliceable {
                material: "coconut".into(),
                reason: "shell".into()
            })
        );
    }
}
