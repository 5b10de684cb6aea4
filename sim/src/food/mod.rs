//! Food items on the cutting board: their materials (catalogue), shapes, and the state of the
//! cuts made in them. The knife's cutting mechanics are in `cutting.rs`, the board that
//! carries the items and stops the knife in `board.rs`, the `items:` scene section in
//! `config.rs`, the flat-disc probe's contact in `probe.rs` and the simulated hardness
//! measurement on the arm in `hardness.rs`.

mod board;
pub mod catalogue;
pub mod config;
mod cutting;
pub mod hardness;
pub mod probe;
pub mod truth;

pub use board::{BoardContact, CuttingBoard};
pub use catalogue::{CatalogueEntry, CATALOGUE};
pub use config::{ItemConfig, MaterialOverride, SizeOverride};
pub use cutting::{CuttingLaw, KnifeContact};
pub use hardness::{measure_hardness, HardnessError, HardnessMeasurement};
pub use probe::FlatPunch;
pub use truth::{CutTruth, TruthThresholds};

use nalgebra::Vector3;

/// Mechanical figures of one food (SI units; sources in [`catalogue::CATALOGUE`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FoodMaterial {
    /// Catalogue name, as `items[].food` spells it.
    pub name: &'static str,
    /// Young's modulus E (Pa).
    pub youngs_modulus: f64,
    /// Poisson's ratio ν (dimensionless, < 0.5).
    pub poisson_ratio: f64,
    /// Density (kg/m³).
    pub density: f64,
    /// Fracture toughness G_c, energy per unit crack area (J/m²).
    pub fracture_toughness: f64,
    /// Knife–food friction coefficient.
    pub friction: f64,
    /// Stress at which a flat punch crushes into the flesh (Pa).
    pub compressive_strength: f64,
    /// Relative drop of the knife's line load when the first crack forms, in [0, 1).
    pub fragility: f64,
    /// A tougher outer layer (rind, peel, crust); `None`: the flesh reaches the surface, or
    /// a thin soft skin is lumped into the flesh's figures (tomato).
    pub skin: Option<Skin>,
}

/// A skin layer: the outer `thickness` of the item, measured down from its top surface
/// along the board normal, fractures at `toughness_factor` × the flesh's G_c. Only the
/// toughness changes (stiffness, strength and friction are the flesh's): a rind is mostly
/// harder to *cut through*, which is what the knife and the disc's rim crack feel.
/// Assumption: a layered solid with a sharp boundary, no source for the sharpness.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Skin {
    /// m.
    pub thickness: f64,
    /// Skin G_c / flesh G_c (≥ 1 for a rind; dimensionless).
    pub toughness_factor: f64,
}

impl FoodMaterial {
    /// Plane-strain modulus E* = E / (1 − ν²) (Pa).
    pub fn plane_strain_modulus(&self) -> f64 {
        self.youngs_modulus / (1.0 - self.poisson_ratio * self.poisson_ratio)
    }

    /// Seed 000's reference hardness w: the force to press the food 5 mm with a flat disc
    /// of 1 cm diameter (N). Elastic flat punch on a half-space (Boussinesq):
    /// F = 2·a·E*·δ, unless the punch crushes in first, at F = σ_c·πa² + G_c·2πa (crushing
    /// under the face plus a crack around its rim, Atkins' puncture energy balance); with a
    /// skin, the rim crack runs at the skin's toughness until the punch has crushed through
    /// it. Seed 000 gives the definition, not the values per food: these follow from the
    /// catalogue figures through [`FlatPunch::quasi_static_force`], the closed form of the
    /// law the simulated probe presses with (`probe.rs`, measured by `hardness.rs`).
    pub fn hardness_w(&self) -> f64 {
        FlatPunch::SEED_000.quasi_static_force(self, FlatPunch::SEED_000_DEPTH)
    }

    /// Fracture toughness of the layer at `depth_below_top` under the item's top (J/m²).
    pub fn toughness_at(&self, depth_below_top: f64) -> f64 {
        match self.skin {
            Some(s) if depth_below_top < s.thickness => {
                self.fracture_toughness * s.toughness_factor
            }
            _ => self.fracture_toughness,
        }
    }
}

/// Shape of an item resting on the board, in the item frame: origin on the board surface
/// under the item's centre, z up, x along the item's long axis. Metres.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum FoodShape {
    /// A block: full side lengths along x, y, z.
    Box {
        /// Full side lengths along item x, y, z (m).
        size: [f64; 3],
    },
    /// A cylinder lying on its side, its axis along x.
    Cylinder {
        /// Radius (m).
        radius: f64,
        /// Length along item x (m).
        length: f64,
    },
    /// An ellipsoid resting on the board (fruit, potato): semi-axes along x, y, z.
    Ellipsoid {
        /// Semi-axes along item x, y, z (m).
        semi_axes: [f64; 3],
    },
}

impl FoodShape {
    /// Extent along the long axis (m).
    pub fn length(&self) -> f64 {
        match *self {
            FoodShape::Box { size } => size[0],
            FoodShape::Cylinder { length, .. } => length,
            FoodShape::Ellipsoid { semi_axes } => 2.0 * semi_axes[0],
        }
    }

    /// Height above the board (m).
    pub fn height(&self) -> f64 {
        match *self {
            FoodShape::Box { size } => size[2],
            FoodShape::Cylinder { radius, .. } => 2.0 * radius,
            FoodShape::Ellipsoid { semi_axes } => 2.0 * semi_axes[2],
        }
    }

    /// Half the item's extent along `normal`, a unit direction in the item's xy plane (m):
    /// how far the item reaches from its centre across a cut with that normal.
    pub fn half_extent(&self, normal: [f64; 2]) -> f64 {
        let [nx, ny] = [normal[0].abs(), normal[1].abs()];
        match *self {
            FoodShape::Box { size } => (nx * size[0] + ny * size[1]) / 2.0,
            FoodShape::Cylinder { radius, length } => nx * length / 2.0 + ny * radius,
            FoodShape::Ellipsoid {
                semi_axes: [a, b, _],
            } => (a * nx).hypot(b * ny),
        }
    }

    /// The lower and upper surface heights above item-frame point (x, y), or `None`
    /// outside the footprint (m).
    pub fn span_at(&self, x: f64, y: f64) -> Option<(f64, f64)> {
        match *self {
            FoodShape::Box { size } => {
                (x.abs() <= size[0] / 2.0 && y.abs() <= size[1] / 2.0).then_some((0.0, size[2]))
            }
            FoodShape::Cylinder { radius, length } => {
                if x.abs() > length / 2.0 || y.abs() >= radius {
                    return None;
                }
                let half = (radius * radius - y * y).sqrt();
                Some((radius - half, radius + half))
            }
            FoodShape::Ellipsoid {
                semi_axes: [a, b, c],
            } => {
                let q = 1.0 - (x / a).powi(2) - (y / b).powi(2);
                (q > 0.0).then(|| (c * (1.0 - q.sqrt()), c * (1.0 + q.sqrt())))
            }
        }
    }
}

/// One cut in an item: a crack from the top down, in the plane where the knife entered. The
/// plane is vertical, at any angle to the item: a round item has no long axis to cut across.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Cut {
    /// Unit normal of the cut plane in the item's xy plane (item frame): (1, 0) for a cut
    /// across the long axis. Parallel cuts share its sign; the first takes positive x (or y).
    pub normal: [f64; 2],
    /// Offset of the cut plane from the item's centre along `normal` (m): the position along
    /// the long axis for a cut across it.
    pub position: f64,
    /// Height of the crack front above the board; `None` until the first crack forms (m).
    pub front: Option<f64>,
    /// Highest item surface along the cut, where the crack started (m).
    pub top: f64,
    /// The crack has reached the board: a slice is separated.
    pub through: bool,
}

/// Cut planes closer to parallel than this (the cosine of 10°) are one family of slices; a
/// blade held in the compliant wrist yaws by tenths of a degree between cuts.
pub(crate) const PARALLEL_COSINE: f64 = 0.985;

impl Cut {
    /// Whether this cut's plane is parallel to `other`'s (within 10°).
    pub fn is_parallel_to(&self, other: &Cut) -> bool {
        self.facing(other.normal).abs() > PARALLEL_COSINE
    }

    /// Cosine of the angle between this cut's normal and `normal` (unit, item xy plane).
    pub fn facing(&self, normal: [f64; 2]) -> f64 {
        self.normal[0] * normal[0] + self.normal[1] * normal[1]
    }

    /// How far the crack has gone down from the top (m).
    pub fn depth(&self) -> f64 {
        self.front.map_or(0.0, |f| (self.top - f).max(0.0))
    }
}

/// A food item on the board.
#[derive(Clone, Debug, PartialEq)]
pub struct FoodItem {
    /// What the item is made of.
    pub material: FoodMaterial,
    /// Its shape in the item frame.
    pub shape: FoodShape,
    /// Pose on the board: board-frame x, y (m) and yaw about the board normal (rad).
    pub position: [f64; 2],
    /// Yaw of the item's long axis from board x, about the board normal (rad).
    pub yaw: f64,
    cuts: Vec<Cut>,
    /// The cut whose crack the blade was in at the last knife step, while it stays in the item.
    in_kerf: Option<usize>,
    /// Dents the flat-disc probe crushed into the item (`probe.rs`).
    dents: Vec<probe::Dent>,
    /// What the knife did to this item in the last knife step (ground truth for events).
    contact: KnifeContact,
    /// How far the blade has moved in its plane since the kerf's flanks last slipped on it
    /// (world frame, m): the state of the flanks' stick–slip friction (`cutting.rs`).
    flank_stick: Vector3<f64>,
}

/// Cuts an item keeps without reallocating; more only allocate when a cut starts.
const CUT_CAPACITY: usize = 32;

impl FoodItem {
    /// An uncut item of `material` and `shape` at board-frame `position` (m), `yaw` (rad).
    pub fn new(material: FoodMaterial, shape: FoodShape, position: [f64; 2], yaw: f64) -> Self {
        FoodItem {
            material,
            shape,
            position,
            yaw,
            cuts: Vec::with_capacity(CUT_CAPACITY),
            in_kerf: None,
            dents: Vec::new(),
            contact: KnifeContact::default(),
            flank_stick: Vector3::zeros(),
        }
    }

    /// What the knife did to this item in the last knife step.
    pub fn knife_contact(&self) -> &KnifeContact {
        &self.contact
    }

    /// Every cut made so far, in the order they were started.
    pub fn cuts(&self) -> &[Cut] {
        &self.cuts
    }

    /// Depth of the deepest cut (m).
    pub fn cut_depth(&self) -> f64 {
        self.cuts.iter().map(Cut::depth).fold(0.0, f64::max)
    }

    /// Whether any cut has gone through to the board.
    pub fn is_cut_through(&self) -> bool {
        self.cuts.iter().any(|c| c.through)
    }

    /// Offsets of the through cuts parallel to the first through cut, along its normal (m),
    /// ascending: the planes that part the item into slices.
    pub fn slice_positions(&self) -> Vec<f64> {
        let mut through = self.cuts.iter().filter(|c| c.through);
        let Some(first) = through.next() else {
            return Vec::new();
        };
        let mut p: Vec<f64> = std::iter::once(first)
            .chain(through.filter(|c| c.is_parallel_to(first)))
            .map(|c| c.position)
            .collect();
        p.sort_by(f64::total_cmp);
        p
    }

    /// Thicknesses of the pieces between consecutive through cuts parallel to the first and
    /// the item's ends, along that cut's normal (m). An uncut item is one piece, along x.
    pub fn piece_lengths(&self) -> Vec<f64> {
        let normal = self
            .cuts
            .iter()
            .find(|c| c.through)
            .map_or([1.0, 0.0], |c| c.normal);
        let half = self.shape.half_extent(normal);
        let mut edges = vec![-half];
        edges.extend(
            self.slice_positions()
                .into_iter()
                .filter(|p| p.abs() < half),
        );
        edges.push(half);
        edges.windows(2).map(|w| w[1] - w[0]).collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hardness_orders_the_catalogue_as_a_kitchen_would() {
        let w = |n: &str| catalogue::lookup(n).unwrap().material.hardness_w();
        // Firm produce crushes before 5 mm (σ_c-limited); soft food stays elastic.
        assert!(
            w("carrot") > w("potato") && w("potato") > w("apple"),
            "{} {} {}",
            w("carrot"),
            w("potato"),
            w("apple")
        );
        assert!(w("apple") > w("tomato") && w("tomato") > w("tofu"));
        assert!((w("apple") - 33.8).abs() < 0.5, "apple w = {}", w("apple"));
        // Tofu: 2·a·E*·δ = 2 · 5 mm · 3e4/(1 − 0.45²) Pa · 5 mm ≈ 1.9 N.
        assert!((w("tofu") - 1.88).abs() < 0.02, "tofu w = {}", w("tofu"));
    }

    #[test]
    fn shapes_report_their_surfaces() {
        let c = FoodShape::Cylinder {
            radius: 0.02,
            length: 0.2,
        };
        assert_eq!(c.span_at(0.0, 0.0), Some((0.0, 0.04)));
        assert_eq!(c.span_at(0.11, 0.0), None);
        let e = FoodShape::Ellipsoid {
            semi_axes: [0.04, 0.03, 0.03],
        };
        let (lo, hi) = e.span_at(0.0, 0.0).unwrap();
        assert!(lo.abs() < 1e-12 && (hi - 0.06).abs() < 1e-12);
        assert!(e.span_at(0.039, 0.029).is_none());
        assert_eq!(e.height(), 0.06);
        // Half extents across a cut: along the axes, and 45° across an ellipse.
        let h = std::f64::consts::FRAC_1_SQRT_2;
        assert!((c.half_extent([1.0, 0.0]) - 0.1).abs() < 1e-12);
        assert!((c.half_extent([0.0, -1.0]) - 0.02).abs() < 1e-12);
        assert!((e.half_extent([h, h]) - 0.05 * h).abs() < 1e-12);
        let b = FoodShape::Box {
            size: [0.08, 0.06, 0.04],
        };
        assert!((b.half_extent([h, h]) - 0.07 * h).abs() < 1e-12);
    }

    #[test]
    fn pieces_follow_the_through_cuts() {
        let entry = catalogue::lookup("cucumber").unwrap();
        let mut item = FoodItem::new(entry.material, entry.shape, [0.0, 0.0], 0.0);
        assert_eq!(item.piece_lengths(), vec![0.2]);
        for (position, through) in [(0.05, true), (0.08, true), (0.0, false)] {
            item.cuts.push(Cut {
                normal: [1.0, 0.0],
                position,
                front: Some(0.01),
                top: 0.04,
                through,
            });
        }
        let p = item.piece_lengths();
        assert_eq!(p.len(), 3);
        assert!(
            (p[0] - 0.15).abs() < 1e-12
                && (p[1] - 0.03).abs() < 1e-12
                && (p[2] - 0.02).abs() < 1e-12
        );
        assert!((item.cut_depth() - 0.03).abs() < 1e-12);
        // A through cut at an angle to the first parts no slice of the family.
        item.cuts.push(Cut {
            normal: [0.0, 1.0],
            position: 0.0,
            front: Some(0.0),
            top: 0.04,
            through: true,
        });
        assert_eq!(item.slice_positions(), vec![0.05, 0.08]);
        assert_eq!(item.piece_lengths().len(), 3);
    }
}
