//! The `items:` scene section: which catalogue food, where on the board, and size overrides,
//! validated with the offending field named; and the board built from it.

use super::{catalogue, CuttingBoard, FoodItem, FoodShape, Skin};
use crate::dough::config::{check_range, MaterialConfigError};
use nalgebra::Isometry3;
use serde::Deserialize;

/// One entry of `items:`. Board frame (origin at the centre of the board's top surface).
///
/// ```yaml
/// items:
///   - food: cucumber
///     position: [0.0, 0.02]       # m, board frame
///     yaw: 0.0                    # rad, long axis from board x
///     size: { length: 0.22 }      # overrides of the catalogue size
///   - food: apple
///     position: [-0.1, 0.0]
///     material: { fracture_toughness: 300 }   # overrides of catalogue figures
/// ```
#[derive(Clone, Debug, PartialEq, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct ItemConfig {
    /// Catalogue name (`apple`, `cucumber`, …).
    pub food: String,
    /// Centre of the item on the board, board x–y (m). The whole footprint must lie on the
    /// board.
    pub position: [f64; 2],
    /// Rotation of the item's long axis from board x (rad), in [−10, 10]; default 0.
    #[serde(default)]
    pub yaw: f64,
    /// Overrides of the catalogue's size; none: the catalogue's.
    #[serde(default)]
    pub size: Option<SizeOverride>,
    /// Overrides of the catalogue's material figures; none: the catalogue's.
    #[serde(default)]
    pub material: Option<MaterialOverride>,
}

/// Overrides of the catalogue's figures for one item (SI units, as in [`super::FoodMaterial`]).
#[derive(Clone, Copy, Debug, Default, PartialEq, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct MaterialOverride {
    /// Young's modulus E, Pa, in (1e3, 1e9].
    pub youngs_modulus: Option<f64>,
    /// Poisson's ratio ν, in [0, 0.499].
    pub poisson_ratio: Option<f64>,
    /// Density, kg/m³, in [100, 3000].
    pub density: Option<f64>,
    /// Fracture toughness G_c, J/m², in (0, 1e5].
    pub fracture_toughness: Option<f64>,
    /// Knife–food friction coefficient, in [0, 2].
    pub friction: Option<f64>,
    /// Stress at which a flat punch crushes into the flesh, Pa, in (0, 1e8].
    pub compressive_strength: Option<f64>,
    /// Relative drop of the knife's line load when the first crack forms, in [0, 0.95].
    pub fragility: Option<f64>,
    /// m, in (0, 0.05]: the outer layer's thickness ([`super::Skin`]). A food without a skin
    /// in the catalogue needs both skin keys.
    pub skin_thickness: Option<f64>,
    /// Skin G_c / flesh G_c, in [1, 100].
    pub skin_toughness_factor: Option<f64>,
}

/// Size overrides, full lengths in metres. Which fields apply depends on the food's shape:
/// box and ellipsoid take `length`/`width`/`height`, a lying cylinder `length`/`radius`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct SizeOverride {
    /// Length along the item's long axis, m, in (0, 0.5].
    pub length: Option<f64>,
    /// Width across it on the board, m, in (0, 0.5]; box and ellipsoid only.
    pub width: Option<f64>,
    /// Height above the board, m, in (0, 0.5]; box and ellipsoid only.
    pub height: Option<f64>,
    /// Radius, m, in (0, 0.25]; lying cylinder only.
    pub radius: Option<f64>,
}

/// Largest item dimension accepted (m).
const MAX_SIZE: f64 = 0.5;

impl ItemConfig {
    /// The item this entry describes; `index` names it in errors (`items[index]`), and the
    /// item must lie on a board of the given half extents.
    pub fn build(
        &self,
        index: usize,
        board_half: [f64; 2],
    ) -> Result<FoodItem, MaterialConfigError> {
        let field = |f: &str| format!("items[{index}].{f}");
        let entry =
            catalogue::lookup(&self.food).ok_or_else(|| MaterialConfigError::UnknownFood {
                name: self.food.clone(),
                hint: sous_engine::yaml::diagnostics::did_you_mean(
                    &self.food,
                    catalogue::CATALOGUE.iter().map(|e| e.material.name),
                )
                .map_or_else(String::new, |h| format!(" ({h})")),
                known: catalogue::names(),
            })?;
        check_range(
            &field("position[0]"),
            self.position[0],
            -board_half[0],
            board_half[0],
            true,
        )?;
        check_range(
            &field("position[1]"),
            self.position[1],
            -board_half[1],
            board_half[1],
            true,
        )?;
        check_range(&field("yaw"), self.yaw, -10.0, 10.0, true)?;
        let shape = match self.size {
            None => entry.shape,
            Some(o) => {
                let size = |name: &str,
                            v: Option<f64>,
                            default: f64|
                 -> Result<f64, MaterialConfigError> {
                    v.map_or(Ok(default), |v| {
                        check_range(&field(&format!("size.{name}")), v, 0.0, MAX_SIZE, false)
                    })
                };
                let refuse = |name: &str, v: Option<f64>, shape: &str| match v {
                    Some(_) => Err(MaterialConfigError::NotAllowed {
                        field: field(&format!("size.{name}")),
                        when: format!("for {} (a {shape})", self.food),
                    }),
                    None => Ok(()),
                };
                match entry.shape {
                    FoodShape::Box { size: s } => {
                        refuse("radius", o.radius, "box")?;
                        FoodShape::Box {
                            size: [
                                size("length", o.length, s[0])?,
                                size("width", o.width, s[1])?,
                                size("height", o.height, s[2])?,
                            ],
                        }
                    }
                    FoodShape::Ellipsoid { semi_axes: s } => {
                        refuse("radius", o.radius, "ellipsoid")?;
                        FoodShape::Ellipsoid {
                            semi_axes: [
                                size("length", o.length, 2.0 * s[0])? / 2.0,
                                size("width", o.width, 2.0 * s[1])? / 2.0,
                                size("height", o.height, 2.0 * s[2])? / 2.0,
                            ],
                        }
                    }
                    FoodShape::Cylinder { radius, length } => {
                        refuse("width", o.width, "lying cylinder")?;
                        refuse("height", o.height, "lying cylinder")?;
                        FoodShape::Cylinder {
                            radius: o.radius.map_or(Ok(radius), |r| {
                                check_range(&field("size.radius"), r, 0.0, MAX_SIZE / 2.0, false)
                            })?,
                            length: size("length", o.length, length)?,
                        }
                    }
                }
            }
        };
        let mut material = entry.material;
        if let Some(o) = self.material {
            let set = |name: &str,
                       value: Option<f64>,
                       slot: &mut f64,
                       lo: f64,
                       hi: f64,
                       lo_inclusive: bool| {
                if let Some(v) = value {
                    *slot =
                        check_range(&field(&format!("material.{name}")), v, lo, hi, lo_inclusive)?;
                }
                Ok::<(), MaterialConfigError>(())
            };
            let m = &mut material;
            set(
                "youngs_modulus",
                o.youngs_modulus,
                &mut m.youngs_modulus,
                1.0e3,
                1.0e9,
                false,
            )?;
            set(
                "poisson_ratio",
                o.poisson_ratio,
                &mut m.poisson_ratio,
                0.0,
                0.499,
                true,
            )?;
            set("density", o.density, &mut m.density, 100.0, 3000.0, true)?;
            set(
                "fracture_toughness",
                o.fracture_toughness,
                &mut m.fracture_toughness,
                0.0,
                1.0e5,
                false,
            )?;
            set("friction", o.friction, &mut m.friction, 0.0, 2.0, true)?;
            set(
                "compressive_strength",
                o.compressive_strength,
                &mut m.compressive_strength,
                0.0,
                1.0e8,
                false,
            )?;
            set("fragility", o.fragility, &mut m.fragility, 0.0, 0.95, true)?;
            if o.skin_thickness.is_some() || o.skin_toughness_factor.is_some() {
                let (thickness, factor) = match (m.skin, o.skin_thickness, o.skin_toughness_factor)
                {
                    (Some(s), t, f) => (t.unwrap_or(s.thickness), f.unwrap_or(s.toughness_factor)),
                    (None, Some(t), Some(f)) => (t, f),
                    (None, None, _) => {
                        return Err(MaterialConfigError::Missing {
                            field: field("material.skin_thickness"),
                            when: format!(
                                "to give {} (no skin in the catalogue) a skin",
                                self.food
                            ),
                        })
                    }
                    (None, _, None) => {
                        return Err(MaterialConfigError::Missing {
                            field: field("material.skin_toughness_factor"),
                            when: format!(
                                "to give {} (no skin in the catalogue) a skin",
                                self.food
                            ),
                        })
                    }
                };
                m.skin = Some(Skin {
                    thickness: check_range(
                        &field("material.skin_thickness"),
                        thickness,
                        0.0,
                        0.05,
                        false,
                    )?,
                    toughness_factor: check_range(
                        &field("material.skin_toughness_factor"),
                        factor,
                        1.0,
                        100.0,
                        true,
                    )?,
                });
            }
        }
        check_on_board(
            &field("position"),
            &shape,
            self.position,
            self.yaw,
            board_half,
        )?;
        Ok(FoodItem::new(material, shape, self.position, self.yaw))
    }
}

/// Refuses an item whose footprint reaches past the board's edge: the board carries the
/// item and stops the knife under it, so an overhanging part would float (the food model
/// has no sagging or falling items).
fn check_on_board(
    field: &str,
    shape: &FoodShape,
    position: [f64; 2],
    yaw: f64,
    board_half: [f64; 2],
) -> Result<(), MaterialConfigError> {
    let (c, s) = (yaw.cos().abs(), yaw.sin().abs());
    // Half extents of the footprint along board x and y.
    let (hx, hy) = match *shape {
        FoodShape::Box { size } => {
            let (a, b) = (size[0] / 2.0, size[1] / 2.0);
            (a * c + b * s, a * s + b * c)
        }
        FoodShape::Cylinder { radius, length } => {
            let (a, b) = (length / 2.0, radius);
            (a * c + b * s, a * s + b * c)
        }
        // The rotated ellipse's bounding box.
        FoodShape::Ellipsoid { semi_axes } => {
            let (a, b) = (semi_axes[0], semi_axes[1]);
            ((a * c).hypot(b * s), (a * s).hypot(b * c))
        }
    };
    // A micrometre of slack, so an item laid edge to edge with the board is accepted.
    const SLACK: f64 = 1e-6;
    let over_x = position[0].abs() + hx - board_half[0];
    let over_y = position[1].abs() + hy - board_half[1];
    if over_x > SLACK || over_y > SLACK {
        let (axis, over) = if over_x >= over_y {
            ("x", over_x)
        } else {
            ("y", over_y)
        };
        return Err(MaterialConfigError::Invalid {
            field: field.to_string(),
            message: format!(
                "the item reaches {:.1} mm past the board's edge along board {axis} \
                 (footprint ±{:.1} × ±{:.1} mm at [{}, {}] on a {:.0} × {:.0} mm board)",
                over * 1e3,
                hx * 1e3,
                hy * 1e3,
                position[0],
                position[1],
                board_half[0] * 2e3,
                board_half[1] * 2e3
            ),
        });
    }
    Ok(())
}

impl CuttingBoard {
    /// The scene's board, where it lies (`pose`, after any random placement), with the
    /// scene's `items:`.
    pub fn from_scene(
        board: &crate::scene::BoardConfig,
        items: &[ItemConfig],
    ) -> Result<Self, MaterialConfigError> {
        CuttingBoard::from_config(board.pose.isometry(), [board.size[0], board.size[1]], items)
    }

    /// A board with top surface at `pose` (full size in metres) carrying the scene's items.
    pub fn from_config(
        pose: Isometry3<f64>,
        size: [f64; 2],
        items: &[ItemConfig],
    ) -> Result<Self, MaterialConfigError> {
        check_range("board.size[0]", size[0], 0.0, 2.0, false)?;
        check_range("board.size[1]", size[1], 0.0, 2.0, false)?;
        let half = [size[0] / 2.0, size[1] / 2.0];
        items
            .iter()
            .enumerate()
            .try_fold(CuttingBoard::new(pose, size), |board, (i, c)| {
                Ok(board.with_item(c.build(i, half)?))
            })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn items(yaml: &str) -> Result<Vec<ItemConfig>, serde_yaml::Error> {
        serde_yaml::from_str(yaml)
    }

    #[test]
    fn items_parse_and_take_their_catalogue_figures_and_overrides() {
        let c = items("- { food: cucumber, position: [0.0, 0.02], yaw: 0.1, size: { length: 0.25 } }\n- { food: apple, position: [-0.1, 0] }\n").unwrap();
        let board = CuttingBoard::from_config(Isometry3::identity(), [0.4, 0.3], &c).unwrap();
        let cuc = &board.items()[0];
        assert_eq!(cuc.material.name, "cucumber");
        assert_eq!(
            cuc.shape,
            FoodShape::Cylinder {
                radius: 0.02,
                length: 0.25
            }
        );
        assert_eq!(board.items()[1].shape.height(), 0.07);
        let c = items("- { food: apple, position: [0, 0], material: { fracture_toughness: 300, friction: 0.3 } }\n").unwrap();
        let board = CuttingBoard::from_config(Isometry3::identity(), [0.4, 0.3], &c).unwrap();
        let m = board.items()[0].material;
        assert_eq!(
            (m.fracture_toughness, m.friction, m.youngs_modulus),
            (300.0, 0.3, 3.0e6)
        );
    }

    #[test]
    fn the_board_builds_from_the_scene_sections() {
        let board: crate::scene::BoardConfig =
            serde_yaml::from_str("pose: { position: [0.5, 0.0, 0.02] }\nsize: [0.4, 0.3, 0.02]\n")
                .unwrap();
        let values = items(
            "- { food: carrot, position: [0.0, 0.05] }\n- { food: tofu, position: [0.1, 0.0] }\n",
        )
        .unwrap();
        let b = CuttingBoard::from_scene(&board, &values).unwrap();
        assert_eq!(b.items().len(), 2);
        assert!((b.surface_height() - 0.02).abs() < 1e-12);
        let p = b.item_pose(0).unwrap().translation.vector;
        assert!((p - nalgebra::Vector3::new(0.5, 0.05, 0.02)).norm() < 1e-12);
        let e = items("- { food: carrot, position: [0.0, 0.05], angle: 1 }\n")
            .unwrap_err()
            .to_string();
        assert!(e.contains("angle"), "{e}");
    }

    #[test]
    fn bad_items_are_refused_with_field_and_range() {
        let e = items("- { food: apple, position: [0, 0], colour: red }\n")
            .unwrap_err()
            .to_string();
        assert!(e.contains("colour"), "{e}");
        let e = items("- { food: apple, position: [0, 0], size: { radious: 0.1 } }\n")
            .unwrap_err()
            .to_string();
        assert!(e.contains("radious"), "{e}");
        let board = |yaml: &str| {
            CuttingBoard::from_config(Isometry3::identity(), [0.4, 0.3], &items(yaml).unwrap())
                .unwrap_err()
                .to_string()
        };
        let e = board("- { food: durian, position: [0, 0] }\n");
        assert!(e.contains("durian") && e.contains("apple, potato"), "{e}");
        let e =
            board("- { food: apple, position: [0, 0] }\n- { food: tofu, position: [0.3, 0] }\n");
        assert!(
            e.contains("items[1].position[0]") && e.contains("[-0.2, 0.2]"),
            "{e}"
        );
        let e = board("- { food: tofu, position: [0, 0], size: { height: .nan } }\n");
        assert!(e.contains("items[0].size.height"), "{e}");
        let e = board("- { food: tofu, position: [0, 0], material: { fragility: 1.0 } }\n");
        assert!(
            e.contains("items[0].material.fragility") && e.contains("[0, 0.95]"),
            "{e}"
        );
        let e = items("- { food: tofu, position: [0, 0], material: { hardness: 3 } }\n")
            .unwrap_err()
            .to_string();
        assert!(e.contains("hardness"), "{e}");
        let e = board("- { food: tofu, position: [0, 0], size: { radius: 0.02 } }\n");
        assert!(e.contains("items[0].size.radius is not allowed"), "{e}");
    }

    fn refused(yaml: &str) -> String {
        let parsed = items(yaml).expect("parses");
        CuttingBoard::from_config(Isometry3::identity(), [0.4, 0.3], &parsed)
            .map(|_| ())
            .expect_err("refused")
            .to_string()
    }

    #[test]
    fn an_unknown_food_gets_the_closest_names() {
        let e = refused("- { food: cucmber, position: [0, 0] }\n");
        assert!(
            e.starts_with("unknown food `cucmber` (did you mean `cucumber`") && e.contains("tofu"),
            "{e}"
        );
        let e = refused("- { food: old_tomatoe, position: [0, 0] }\n");
        assert!(e.contains("did you mean `old_tomato`"), "{e}");
        // Nothing close: no hint, the whole list.
        let e = refused("- { food: xyzzy, position: [0, 0] }\n");
        assert!(!e.contains("did you mean") && e.contains("zucchini"), "{e}");
    }

    #[test]
    fn negative_zero_nan_and_infinite_sizes_and_poses_are_refused() {
        for (yaml, field) in [
            ("size: { length: -0.1 }", "items[0].size.length"),
            ("size: { length: 0 }", "items[0].size.length"),
            ("size: { width: .nan }", "items[0].size.width"),
            ("size: { height: .inf }", "items[0].size.height"),
            ("size: { height: 0.6 }", "items[0].size.height"),
        ] {
            let e = refused(&format!("- {{ food: tofu, position: [0, 0], {yaml} }}\n"));
            assert!(
                e.starts_with(field) && e.contains("out of range"),
                "{yaml}: {e}"
            );
        }
        let e = refused("- { food: cucumber, position: [0, 0], size: { radius: -0.01 } }\n");
        assert!(e.starts_with("items[0].size.radius"), "{e}");
        let e = refused("- { food: cucumber, position: [.nan, 0] }\n");
        assert!(e.starts_with("items[0].position[0]"), "{e}");
        let e = refused("- { food: cucumber, position: [0, 0], yaw: .nan }\n");
        assert!(e.starts_with("items[0].yaw"), "{e}");
        let e = refused("- { food: tofu, position: [0, 0], material: { youngs_modulus: -3 } }\n");
        assert!(e.starts_with("items[0].material.youngs_modulus"), "{e}");
    }

    #[test]
    fn an_item_reaching_past_the_board_edge_is_refused_whatever_its_yaw() {
        // A 20 cm cucumber centred 5 cm from the edge of a 40 cm board: 5 cm over.
        let e = refused("- { food: cucumber, position: [0.15, 0] }\n");
        assert!(
            e.starts_with(
                "items[0].position: the item reaches 50.0 mm past the board's edge along board x"
            ),
            "{e}"
        );
        // Turned across the board it fits along x but not along y (30 cm wide board).
        let e = refused("- { food: cucumber, position: [0.15, 0.06], yaw: 1.5707963 }\n");
        assert!(e.contains("along board y"), "{e}");
        let ok = items("- { food: cucumber, position: [0.15, 0.0], yaw: 1.5707963 }\n").unwrap();
        assert!(CuttingBoard::from_config(Isometry3::identity(), [0.4, 0.3], &ok).is_ok());
        // A box turned 45° needs its diagonal: tofu 10 × 7 cm spans ±6.0 cm.
        let e = refused("- { food: tofu, position: [0.15, 0], yaw: 0.7853982 }\n");
        assert!(e.contains("past the board's edge along board x"), "{e}");
        // An ellipsoid's bounding box: an apple (±4 cm) right at the edge fits.
        let ok = items("- { food: apple, position: [0.16, 0.11] }\n").unwrap();
        assert!(CuttingBoard::from_config(Isometry3::identity(), [0.4, 0.3], &ok).is_ok());
        let e = refused("- { food: apple, position: [0.1605, 0] }\n");
        assert!(e.contains("0.5 mm past"), "{e}");
    }

    #[test]
    fn skins_can_be_given_changed_and_are_checked() {
        let c = items("- { food: apple, position: [0, 0], material: { skin_thickness: 0.002, skin_toughness_factor: 3 } }\n- { food: watermelon, position: [0, 0.05], material: { skin_toughness_factor: 2 } }\n").unwrap();
        let b = CuttingBoard::from_config(Isometry3::identity(), [0.4, 0.3], &c).unwrap();
        assert_eq!(
            b.items()[0].material.skin,
            Some(Skin {
                thickness: 0.002,
                toughness_factor: 3.0
            })
        );
        assert_eq!(
            b.items()[1].material.skin,
            Some(Skin {
                thickness: 0.003,
                toughness_factor: 2.0
            })
        );
        let e =
            refused("- { food: apple, position: [0, 0], material: { skin_thickness: 0.002 } }\n");
        assert!(
            e.starts_with("items[0].material.skin_toughness_factor is required"),
            "{e}"
        );
        let e = refused(
            "- { food: orange, position: [0, 0], material: { skin_toughness_factor: 0.5 } }\n",
        );
        assert!(
            e.starts_with("items[0].material.skin_toughness_factor = 0.5 is out of range"),
            "{e}"
        );
    }
}
