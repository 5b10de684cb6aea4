//! The `items:` scene section: which catalogue food, where on the board, and size overrides,
//! validated with the offending field named; and the board built from it.

use super::{catalogue, CuttingBoard, FoodItem, FoodShape};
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
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ItemConfig {
    /// Catalogue name (`apple`, `cucumber`, …).
    pub food: String,
    /// Centre of the item on the board, board x–y (m).
    pub position: [f64; 2],
    /// Rotation of the item's long axis from board x (rad).
    #[serde(default)]
    pub yaw: f64,
    #[serde(default)]
    pub size: Option<SizeOverride>,
    #[serde(default)]
    pub material: Option<MaterialOverride>,
}

/// Overrides of the catalogue's figures for one item (SI units, as in [`super::FoodMaterial`]).
#[derive(Clone, Copy, Debug, Default, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MaterialOverride {
    pub youngs_modulus: Option<f64>,
    pub poisson_ratio: Option<f64>,
    pub density: Option<f64>,
    pub fracture_toughness: Option<f64>,
    pub friction: Option<f64>,
    pub compressive_strength: Option<f64>,
    pub fragility: Option<f64>,
}

/// Size overrides, full lengths in metres. Which fields apply depends on the food's shape:
/// box and ellipsoid take `length`/`width`/`height`, a lying cylinder `length`/`radius`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SizeOverride {
    pub length: Option<f64>,
    pub width: Option<f64>,
    pub height: Option<f64>,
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
        }
        // The whole footprint must lie on the board, not just the centre: a knife that
        // cuts an overhanging end would meet no board under it.
        let (half_length, half_width) = match shape {
            FoodShape::Box { size } => (size[0] / 2.0, size[1] / 2.0),
            FoodShape::Cylinder { radius, length } => (length / 2.0, radius),
            FoodShape::Ellipsoid { semi_axes } => (semi_axes[0], semi_axes[1]),
        };
        let (sin, cos) = self.yaw.sin_cos();
        let reach = [
            half_length * cos.abs() + half_width * sin.abs(),
            half_length * sin.abs() + half_width * cos.abs(),
        ];
        for axis in 0..2 {
            let room = board_half[axis] - reach[axis];
            if self.position[axis].abs() > room {
                return Err(MaterialConfigError::OffBoard {
                    field: field(&format!("position[{axis}]")),
                    value: self.position[axis],
                    reach: reach[axis],
                    half: board_half[axis],
                });
            }
        }
        Ok(FoodItem::new(material, shape, self.position, self.yaw))
    }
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
}
