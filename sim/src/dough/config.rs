//! The `dough:` scene section: initial shape, size, grid and the rheology of the dough, with
//! validation that names the offending field and its allowed range. Also the range-check
//! helpers the `items:` section (food) shares.

use serde::Deserialize;

/// A scene value outside what the material models accept. `field` is the dotted path in the
/// scene file (`dough.viscosity`, `items[2].size.radius`).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum MaterialConfigError {
    /// A number outside its allowed range, or NaN/±inf.
    #[error("{field} = {value} is out of range: allowed {range}")]
    OutOfRange {
        /// Dotted path of the field.
        field: String,
        /// The value given.
        value: f64,
        /// The allowed interval, e.g. `(0, 1]`.
        range: String,
    },
    /// A field that must be given in this case was not.
    #[error("{field} is required {when}")]
    Missing {
        /// Dotted path of the field.
        field: String,
        /// The case, e.g. `for shape: ellipse`.
        when: String,
    },
    /// A field that must not be given in this case was.
    #[error("{field} is not allowed {when}")]
    NotAllowed {
        /// Dotted path of the field.
        field: String,
        /// The case, e.g. `unless shape: ellipse`.
        when: String,
    },
    /// `hint` is empty or " (did you mean `…`?)".
    #[error("unknown food `{name}`{hint}; the catalogue has: {known}")]
    UnknownFood {
        /// The food name given.
        name: String,
        /// Empty, or a did-you-mean suggestion.
        hint: String,
        /// The catalogue's names, comma-separated.
        known: String,
    },
    /// A value that is in range on its own but not with the others (an item off the board).
    #[error("{field}: {message}")]
    Invalid {
        /// Dotted path of the field.
        field: String,
        /// What is wrong.
        message: String,
    },
    /// The section does not parse (wrong type, unknown field, missing key).
    #[error("{section}: {message}")]
    Parse {
        /// The section, e.g. `dough`.
        section: String,
        /// serde's message.
        message: String,
    },
}

impl MaterialConfigError {
    /// The dotted path of the field the error is about, when it names one.
    pub fn field(&self) -> Option<String> {
        match self {
            MaterialConfigError::OutOfRange { field, .. }
            | MaterialConfigError::Missing { field, .. }
            | MaterialConfigError::NotAllowed { field, .. }
            | MaterialConfigError::Invalid { field, .. } => Some(field.clone()),
            MaterialConfigError::Parse { section, .. } => Some(section.clone()),
            MaterialConfigError::UnknownFood { .. } => None,
        }
    }
}

/// Checks `lo < value <= hi` (or `lo <= value` when `lo_inclusive`), rejecting NaN and ±inf.
pub(crate) fn check_range(
    field: &str,
    value: f64,
    lo: f64,
    hi: f64,
    lo_inclusive: bool,
) -> Result<f64, MaterialConfigError> {
    let above = if lo_inclusive {
        value >= lo
    } else {
        value > lo
    };
    if value.is_finite() && above && value <= hi {
        Ok(value)
    } else {
        let open = if lo_inclusive { '[' } else { '(' };
        Err(MaterialConfigError::OutOfRange {
            field: field.to_string(),
            value,
            range: format!("{open}{lo}, {hi}]"),
        })
    }
}

/// Initial outline of the dough on the table.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Deserialize, schemars::JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum DoughShape {
    /// A spherical cap (a ball pressed onto the table); `thickness` is the cap height.
    Ball,
    /// A flat disc of uniform thickness.
    Disc,
    /// A flat ellipse of uniform thickness: `diameter` along `yaw`, `minor_diameter` across.
    Ellipse,
    /// An irregular lump: a smooth random radial outline (seeded) with a domed profile.
    Blob,
}

/// The `dough:` section of a scene. Lengths in metres, stresses in Pa, world frame (z up).
///
/// ```yaml
/// dough:
///   shape: ball                # ball | disc | ellipse | blob
///   centre: [0.45, 0.0]
///   diameter: 0.11
///   volume: 1.5e-4             # m³ (≈ 165 g at 1100 kg/m³); or `thickness:`
///   law: { yield_stress: 500, viscosity: 1.0e4 }
/// ```
///
/// Feasibility of the reference mission: a 0.24 m disc 3.3 mm thick (seed 003's robot
/// result) holds π·0.12²·0.0033 ≈ 1.49·10⁻⁴ m³, so a 150 cm³ ball can reach it; a 0.2 kg
/// ball (≈ 182 cm³) would make a 0.24 m disc 4.0 mm thick, or a 3 mm sheet 0.28 m across.
#[derive(Clone, Debug, PartialEq, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct DoughConfig {
    /// Initial outline: `ball`, `disc`, `ellipse` or `blob`.
    pub shape: DoughShape,
    /// Centre of the outline on the table, world x–y (m), each in [−10, 10].
    pub centre: [f64; 2],
    /// Outline diameter (m), in (0, 1] and at most the smaller `grid_size` / 1.2; the major
    /// diameter for an ellipse, the mean one for a blob.
    pub diameter: f64,
    /// Ellipse only (required there, refused otherwise): the diameter across the major axis
    /// (m), in (0, `diameter`].
    #[serde(default)]
    pub minor_diameter: Option<f64>,
    /// Rotation of the ellipse's major axis (and of the blob's outline) about world z (rad),
    /// in [−10, 10]; default 0.
    #[serde(default)]
    pub yaw: f64,
    /// Dough volume (m³), in (0, 0.01]. Exactly one of `volume` and `thickness` sets the
    /// height.
    #[serde(default)]
    pub volume: Option<f64>,
    /// Thickness (m): the cap height of a ball or blob, in (0, `diameter` / 2]; the uniform
    /// thickness of a disc/ellipse, in (0, 0.1].
    #[serde(default)]
    pub thickness: Option<f64>,
    /// Height of the table plane the dough rests on, world z (m), in [−5, 5]; default 0.
    #[serde(default)]
    pub table_height: f64,
    /// Side lengths of the square-celled grid, centred on `centre` (m), each in (0, 2];
    /// default 0.5 × 0.5. The dough must never spread beyond it: material reaching the border
    /// piles up there.
    #[serde(default = "default_grid_size")]
    pub grid_size: [f64; 2],
    /// Grid cell side (m), in [0.0002, 0.02]; default 0.002. The grid must have 16 to 4·10⁶
    /// cells.
    #[serde(default = "default_cell_size")]
    pub cell_size: f64,
    /// Blob only: relative amplitude of the outline's radial wobble, in [0, 0.4]; default
    /// 0.15.
    #[serde(default = "default_roughness")]
    pub roughness: f64,
    /// Seed of the blob outline; default 0.
    #[serde(default)]
    pub seed: u64,
    /// Rheology; every key defaults to the [`DoughLaw`](crate::dough::DoughLaw) value.
    #[serde(default)]
    pub law: DoughLawConfig,
}

fn default_grid_size() -> [f64; 2] {
    [0.5, 0.5]
}
fn default_cell_size() -> f64 {
    0.002
}
fn default_roughness() -> f64 {
    0.15
}

/// Rheology of the dough (`dough.law`). Every default is an order of magnitude, not a
/// measurement of one dough: see [`crate::dough::DoughLaw`] for the sources.
#[derive(Clone, Copy, Debug, PartialEq, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields, default)]
pub struct DoughLawConfig {
    /// Yield stress σ_y (Pa), in [0, 1e5]; default 500.
    pub yield_stress: f64,
    /// Viscosity η of the flow above yield (Pa·s), in [0, 1e7]; default 1e4.
    pub viscosity: f64,
    /// Elastic modulus E of the unyielded dough (Pa), in [100, 1e7]; default 3e4.
    pub elastic_modulus: f64,
    /// Density ρ (kg/m³), in [100, 5000]; default 1100.
    pub density: f64,
    /// Cap on the damping the viscous term puts on the pin (N·s/m), in (0, 1e6]; default
    /// 2000. A numerical guard, not physics.
    pub max_damping: f64,
}

impl Default for DoughLawConfig {
    /// The [`DoughLaw`](crate::dough::DoughLaw) defaults.
    fn default() -> Self {
        let law = crate::dough::DoughLaw::default();
        DoughLawConfig {
            yield_stress: law.yield_stress,
            viscosity: law.viscosity,
            elastic_modulus: law.elastic_modulus,
            density: law.density,
            max_damping: law.max_damping,
        }
    }
}

impl DoughConfig {
    /// Parses and validates the scene's `dough:` section (kept as YAML by the scene loader).
    pub fn from_value(value: &serde_yaml::Value) -> Result<DoughConfig, MaterialConfigError> {
        let config: DoughConfig =
            serde_yaml::from_value(value.clone()).map_err(|e| MaterialConfigError::Parse {
                section: "dough".into(),
                message: e.to_string(),
            })?;
        config.validate()?;
        Ok(config)
    }

    /// Checks every value against its allowed range; the error names the field.
    pub fn validate(&self) -> Result<(), MaterialConfigError> {
        check_range("dough.centre[0]", self.centre[0], -10.0, 10.0, true)?;
        check_range("dough.centre[1]", self.centre[1], -10.0, 10.0, true)?;
        check_range("dough.diameter", self.diameter, 0.0, 1.0, false)?;
        check_range("dough.yaw", self.yaw, -10.0, 10.0, true)?;
        check_range("dough.table_height", self.table_height, -5.0, 5.0, true)?;
        check_range("dough.cell_size", self.cell_size, 2.0e-4, 0.02, true)?;
        check_range("dough.grid_size[0]", self.grid_size[0], 0.0, 2.0, false)?;
        check_range("dough.grid_size[1]", self.grid_size[1], 0.0, 2.0, false)?;
        check_range("dough.roughness", self.roughness, 0.0, 0.4, true)?;
        let cells = (self.grid_size[0] / self.cell_size) * (self.grid_size[1] / self.cell_size);
        check_range(
            "dough.grid_size / dough.cell_size (cells)",
            cells,
            16.0,
            4.0e6,
            true,
        )?;
        let fits = self.diameter * 1.2 <= self.grid_size[0].min(self.grid_size[1]);
        if !fits {
            return Err(MaterialConfigError::OutOfRange {
                field: "dough.diameter".into(),
                value: self.diameter,
                range: format!(
                    "(0, {}] (grid_size / 1.2)",
                    self.grid_size[0].min(self.grid_size[1]) / 1.2
                ),
            });
        }
        match (self.shape, self.minor_diameter) {
            (DoughShape::Ellipse, Some(b)) => {
                check_range("dough.minor_diameter", b, 0.0, self.diameter, false)?;
            }
            (DoughShape::Ellipse, None) => {
                return Err(MaterialConfigError::Missing {
                    field: "dough.minor_diameter".into(),
                    when: "for shape: ellipse".into(),
                })
            }
            (_, Some(_)) => {
                return Err(MaterialConfigError::NotAllowed {
                    field: "dough.minor_diameter".into(),
                    when: "unless shape: ellipse".into(),
                })
            }
            (_, None) => {}
        }
        match (self.volume, self.thickness) {
            (Some(v), None) => {
                check_range("dough.volume", v, 0.0, 0.01, false)?;
            }
            (None, Some(t)) => {
                let max = match self.shape {
                    // A cap taller than its base radius is no longer a ball resting on a table.
                    DoughShape::Ball | DoughShape::Blob => self.diameter / 2.0,
                    DoughShape::Disc | DoughShape::Ellipse => 0.1,
                };
                check_range("dough.thickness", t, 0.0, max, false)?;
            }
            _ => {
                return Err(MaterialConfigError::Missing {
                    field: "dough.volume or dough.thickness".into(),
                    when: "(exactly one of them)".into(),
                })
            }
        }
        let l = &self.law;
        check_range("dough.law.yield_stress", l.yield_stress, 0.0, 1.0e5, true)?;
        check_range("dough.law.viscosity", l.viscosity, 0.0, 1.0e7, true)?;
        check_range(
            "dough.law.elastic_modulus",
            l.elastic_modulus,
            1.0e2,
            1.0e7,
            true,
        )?;
        check_range("dough.law.density", l.density, 100.0, 5000.0, true)?;
        check_range("dough.law.max_damping", l.max_damping, 0.0, 1.0e6, false)?;
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parse(yaml: &str) -> Result<DoughConfig, serde_yaml::Error> {
        serde_yaml::from_str(yaml)
    }

    #[test]
    fn a_minimal_ball_parses_with_published_order_defaults() {
        let c = parse("shape: ball\ncentre: [0.45, 0.0]\ndiameter: 0.1\nvolume: 1.5e-4\n").unwrap();
        assert_eq!(c.shape, DoughShape::Ball);
        assert_eq!(c.cell_size, 0.002);
        assert_eq!(c.law.yield_stress, 500.0);
        assert_eq!(c.law.viscosity, 1.0e4);
        c.validate().unwrap();
    }

    #[test]
    fn the_scene_section_parses_from_its_yaml_value() {
        let v: serde_yaml::Value =
            serde_yaml::from_str("shape: disc\ncentre: [0, 0]\ndiameter: 0.2\nthickness: 0.004\n")
                .unwrap();
        assert_eq!(DoughConfig::from_value(&v).unwrap().shape, DoughShape::Disc);
        let v: serde_yaml::Value =
            serde_yaml::from_str("shape: cube\ncentre: [0, 0]\ndiameter: 0.2\nthickness: 0.004\n")
                .unwrap();
        let e = DoughConfig::from_value(&v).unwrap_err().to_string();
        assert!(e.starts_with("dough: ") && e.contains("cube"), "{e}");
    }

    #[test]
    fn unknown_fields_are_rejected_by_name() {
        let e = parse("shape: disc\ncentre: [0, 0]\ndiameter: 0.1\nthickness: 0.01\ncolour: red\n")
            .unwrap_err()
            .to_string();
        assert!(e.contains("colour"), "{e}");
        let e = parse("shape: disc\ncentre: [0, 0]\ndiameter: 0.1\nthickness: 0.01\nlaw: { yeld_stress: 3 }\n")
            .unwrap_err()
            .to_string();
        assert!(e.contains("yeld_stress"), "{e}");
    }

    #[test]
    fn out_of_range_and_non_finite_values_name_field_and_range() {
        let mut c = parse("shape: disc\ncentre: [0, 0]\ndiameter: 0.1\nthickness: 0.01\n").unwrap();
        c.law.viscosity = f64::NAN;
        let e = c.validate().unwrap_err().to_string();
        assert!(
            e.contains("dough.law.viscosity") && e.contains("[0, 10000000]"),
            "{e}"
        );
        c.law.viscosity = 1.0e4;
        c.cell_size = f64::INFINITY;
        assert!(c
            .validate()
            .unwrap_err()
            .to_string()
            .contains("dough.cell_size"));
        c.cell_size = 0.002;
        c.thickness = Some(-0.01);
        assert!(c
            .validate()
            .unwrap_err()
            .to_string()
            .contains("dough.thickness"));
        c.volume = Some(1e-4);
        c.thickness = Some(0.01);
        assert!(c
            .validate()
            .unwrap_err()
            .to_string()
            .contains("exactly one"));
    }

    #[test]
    fn ellipse_needs_its_minor_diameter_and_others_refuse_it() {
        let mut c =
            parse("shape: ellipse\ncentre: [0, 0]\ndiameter: 0.1\nthickness: 0.01\n").unwrap();
        assert!(c
            .validate()
            .unwrap_err()
            .to_string()
            .contains("dough.minor_diameter is required"));
        c.minor_diameter = Some(0.2);
        assert!(c
            .validate()
            .unwrap_err()
            .to_string()
            .contains("dough.minor_diameter"));
        c.minor_diameter = Some(0.05);
        c.validate().unwrap();
        c.shape = DoughShape::Disc;
        assert!(c
            .validate()
            .unwrap_err()
            .to_string()
            .contains("not allowed"));
    }
}
