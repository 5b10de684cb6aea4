//! The food catalogue: mechanical figures of the foods the missions cut, each with its source
//! or marked as an assumption, and the default size and shape of one item of each.
//! Seed 000's fourteen test foods ([`SEED_000_FOODS`]) and every material of seed 001's
//! Table 6.1 are in it.

use super::{FoodMaterial, FoodShape, Skin};

/// One catalogue entry: the material and the shape of a typical item.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CatalogueEntry {
    /// The food's mechanical figures.
    pub material: FoodMaterial,
    /// Shape and size of a typical item (item frame, m).
    pub shape: FoodShape,
}

/// Knife–food friction used where no figure was found: DiSECt's calibrated μ = 0.5 for
/// apple, potato and cucumber, halved for wet, smooth flesh (assumption).
const WET_FRICTION: f64 = 0.25;

/// Seed 000's fourteen foods (Fig. 6, Table I: ids 1–14) as this catalogue names them, with
/// what the paper's text says of each id. The paper names apple, kiwi and fish and the
/// groups; the other concrete foods are this catalogue's choice, consistent with the text
/// (§IV-D: "fruits (id1–id6)", id1 and id3 of high w, id2 and id4 lower; id10 a hard and
/// fragile surface of w similar to id3; id11, id12 thin, soft and fibrous meat; id13 a soft,
/// viscous cheese of low w; id14 a soft surface of low w; no hard pits in any).
pub const SEED_000_FOODS: [(&str, &str); 14] = [
    ("pear", "id1: fruit, high w"),
    ("kiwi", "id2: fruit, soft, lower w"),
    ("apple", "id3: fruit, hard, high w (named in the paper)"),
    ("banana", "id4: fruit, lower w"),
    ("orange", "id5: fruit"),
    (
        "lemon",
        "id6: fruit (the demonstration food of seed 000's cut_off)",
    ),
    ("cucumber", "id7: vegetable"),
    ("salmon", "id8: fish, deformable (named in the paper)"),
    ("bread", "id9: bread (seed 000 §I: carving bread)"),
    (
        "watermelon",
        "id10: hard-skinned, fragile, w similar to id3",
    ),
    ("chicken_breast", "id11: meat, thin, soft and fibrous"),
    ("beef_steak", "id12: meat, thin, soft and fibrous"),
    ("cheese", "id13: soft, viscous cheese, low w"),
    ("tomato", "id14: soft-skinned, low w"),
];

/// A catalogue entry from its figures, in the units of [`FoodMaterial`]: name; E (Pa);
/// ν; ρ (kg/m³); G_c (J/m²); μ; σ_c (Pa); fragility; skin.
#[allow(clippy::too_many_arguments)]
const fn food(
    name: &'static str,
    youngs_modulus: f64,
    poisson_ratio: f64,
    density: f64,
    fracture_toughness: f64,
    friction: f64,
    compressive_strength: f64,
    fragility: f64,
    skin: Option<Skin>,
    shape: FoodShape,
) -> CatalogueEntry {
    CatalogueEntry {
        material: FoodMaterial {
            name,
            youngs_modulus,
            poisson_ratio,
            density,
            fracture_toughness,
            friction,
            compressive_strength,
            fragility,
            skin,
        },
        shape,
    }
}

const fn ellipsoid(x: f64, y: f64, z: f64) -> FoodShape {
    FoodShape::Ellipsoid {
        semi_axes: [x, y, z],
    }
}

const fn cylinder(radius: f64, length: f64) -> FoodShape {
    FoodShape::Cylinder { radius, length }
}

const fn block(x: f64, y: f64, z: f64) -> FoodShape {
    FoodShape::Box { size: [x, y, z] }
}

const fn skin(thickness: f64, toughness_factor: f64) -> Option<Skin> {
    Some(Skin {
        thickness,
        toughness_factor,
    })
}

/// Every entry, in a fixed order (names are what scenes use). Not rustfmt'd: one line a
/// food keeps the table readable.
///
/// Sources of the first eight (unchanged since they were added): E, ν, ρ of apple, potato,
/// cucumber and μ = 0.5 from DiSECt (Heiden et al., RSS 2021); fracture toughness of apple
/// ≈ 200 J/m² (J. Texture Stud. 14(2):155, 1983) and of potato 1230–1350 J/m² (Schoorl &
/// Holt 1983, mid value taken). Every other figure of these eight — the moduli of tomato,
/// tofu, lemon, banana and carrot, all other toughnesses, every compressive strength, every
/// fragility, every size — is an assumption of the order found in texture-analysis
/// practice, not a measurement. Tomato's thin soft skin (a cuticle of tens of µm) is lumped
/// into its G_c: it has no [`Skin`] layer. Fragility is the fraction by which the line load
/// drops when the first crack forms (0: none, as in tofu; crisp produce drops by a third or
/// more). The sources of the others are at their entries; "assumption" means no figure was
/// found and the value is a judgement relative to the sourced foods.
#[rustfmt::skip]
pub const CATALOGUE: [CatalogueEntry; 32] = [
    CatalogueEntry {
        material: FoodMaterial {
            name: "apple",
            youngs_modulus: 3.0e6,
            poisson_ratio: 0.17,
            density: 787.0,
            fracture_toughness: 200.0,
            friction: 0.5,
            compressive_strength: 3.5e5,
            fragility: 0.4,
            skin: None,
        },
        shape: FoodShape::Ellipsoid {
            semi_axes: [0.04, 0.04, 0.035],
        },
    },
    CatalogueEntry {
        material: FoodMaterial {
            name: "potato",
            youngs_modulus: 2.0e6,
            poisson_ratio: 0.45,
            density: 630.0,
            fracture_toughness: 1290.0,
            friction: 0.5,
            compressive_strength: 8.0e5,
            fragility: 0.3,
            skin: None,
        },
        shape: FoodShape::Ellipsoid {
            semi_axes: [0.05, 0.035, 0.03],
        },
    },
    CatalogueEntry {
        material: FoodMaterial {
            name: "cucumber",
            youngs_modulus: 2.5e6,
            poisson_ratio: 0.37,
            density: 950.0,
            fracture_toughness: 250.0,
            friction: 0.5,
            compressive_strength: 3.0e5,
            fragility: 0.3,
            skin: None,
        },
        shape: FoodShape::Cylinder {
            radius: 0.02,
            length: 0.2,
        },
    },
    CatalogueEntry {
        material: FoodMaterial {
            name: "tomato",
            youngs_modulus: 3.0e5,
            poisson_ratio: 0.45,
            density: 1000.0,
            fracture_toughness: 100.0,
            friction: WET_FRICTION,
            compressive_strength: 1.0e5,
            fragility: 0.6,
            skin: None,
        },
        shape: FoodShape::Ellipsoid {
            semi_axes: [0.035, 0.035, 0.03],
        },
    },
    CatalogueEntry {
        material: FoodMaterial {
            name: "tofu",
            youngs_modulus: 3.0e4,
            poisson_ratio: 0.45,
            density: 1050.0,
            fracture_toughness: 20.0,
            friction: 0.2,
            compressive_strength: 2.0e4,
            fragility: 0.0,
            skin: None,
        },
        shape: FoodShape::Box {
            size: [0.1, 0.07, 0.03],
        },
    },
    CatalogueEntry {
        material: FoodMaterial {
            name: "lemon",
            youngs_modulus: 1.0e6,
            poisson_ratio: 0.4,
            density: 950.0,
            fracture_toughness: 400.0,
            friction: 0.4,
            compressive_strength: 4.0e5,
            fragility: 0.3,
            skin: None,
        },
        shape: FoodShape::Ellipsoid {
            semi_axes: [0.035, 0.03, 0.03],
        },
    },
    CatalogueEntry {
        material: FoodMaterial {
            name: "banana",
            youngs_modulus: 2.0e5,
            poisson_ratio: 0.45,
            density: 950.0,
            fracture_toughness: 60.0,
            friction: WET_FRICTION,
            compressive_strength: 1.0e5,
            fragility: 0.05,
            skin: None,
        },
        shape: FoodShape::Cylinder {
            radius: 0.018,
            length: 0.18,
        },
    },
    CatalogueEntry {
        material: FoodMaterial {
            name: "carrot",
            youngs_modulus: 8.0e6,
            poisson_ratio: 0.3,
            density: 1030.0,
            fracture_toughness: 500.0,
            friction: 0.5,
            compressive_strength: 1.5e6,
            fragility: 0.5,
            skin: None,
        },
        shape: FoodShape::Cylinder {
            radius: 0.015,
            length: 0.18,
        },
    },
    // --- Seed 000's other test foods (ids in SEED_000_FOODS). ---
    // Pear (id1): firm European pear, near apple (assumption; w comes out above apple's,
    // as id1 vs id3 in the paper's discussion allows).
    food("pear", 2.4e6, 0.3, 1000.0, 250.0, 0.45, 4.5e5, 0.35, None, ellipsoid(0.045, 0.035, 0.035)),
    // Kiwi (id2): soft ripe flesh under a thin hairy skin, 0.5 mm at twice the flesh's G_c
    // (assumption); the disc is through the skin well before 5 mm.
    food("kiwi", 5.0e5, 0.4, 1040.0, 80.0, 0.3, 1.2e5, 0.3, skin(0.0005, 2.0), ellipsoid(0.035, 0.025, 0.025)),
    // Orange (id5): a 4 mm peel (flavedo + albedo) at three times the segments' G_c; at
    // 5 mm the disc is still in the peel (assumption).
    food("orange", 6.0e5, 0.4, 900.0, 150.0, 0.3, 1.5e5, 0.3, skin(0.004, 3.0), ellipsoid(0.04, 0.04, 0.037)),
    // Salmon (id8), a fillet: raw fish muscle is soft (E of tens of kPa) and laminated by
    // collagen sheets (myocommata) that resist a crack (G_c assumption); deformable, no
    // crisp drop.
    food("salmon", 4.0e4, 0.45, 1050.0, 300.0, 0.3, 3.0e4, 0.0, None, block(0.14, 0.07, 0.03)),
    // Bread (id9), a baguette-like loaf: crumb is a foam (E ~ 10⁴ Pa, ν ~ 0.2, ρ ~ 250),
    // crushed at a plateau stress of a few kPa, under a 2 mm crust three times as tough
    // (assumption).
    food("bread", 3.0e4, 0.2, 250.0, 30.0, 0.4, 8.0e3, 0.1, skin(0.002, 3.0), cylinder(0.03, 0.2)),
    // Watermelon (id10), a piece lying rind up (a whole melon fits neither the board nor
    // the 4 cm blade): a hard 3 mm rind at eight times the crisp flesh's G_c, brittle flesh
    // that splits (high fragility). Seed 001 §5.3.2 calls watermelon skin "sloped and
    // tough" and §7 says it took "tremendous" forces; the numbers are assumptions, set so
    // that w (in the rind at 5 mm) is near apple's, as the paper says of id10 and id3.
    food("watermelon", 1.5e6, 0.3, 960.0, 80.0, 0.3, 2.2e5, 0.5, skin(0.003, 8.0), block(0.12, 0.07, 0.06)),
    // Meat (id11, id12): soft (E of 50–100 kPa raw, assumption) but fibrous. Work of
    // fracture through the perimysium of cooked beef is 0.4–1.8 kJ/m² (Purslow, Meat Sci.
    // 12:39, 1985); raw meat taken in that range (assumption), chicken below beef.
    food("chicken_breast", 5.0e4, 0.45, 1060.0, 600.0, 0.35, 5.0e4, 0.0, None, block(0.15, 0.07, 0.025)),
    food("beef_steak", 1.0e5, 0.45, 1050.0, 1000.0, 0.35, 8.0e4, 0.0, None, block(0.14, 0.08, 0.02)),
    // Cheese (id13), a soft mozzarella-like block: E 77–224 kPa and fracture stress
    // 59–62 kPa for mozzarella (J. Nutr. Food Sci. 2:136, 2012, Table 4); σ_c under a flat
    // punch taken as 1.5 × the uniaxial fracture stress (the constraint of the flesh
    // around the punch, Tabor's factor, ≈ 3 for metals; 1.5 assumed for a soft solid);
    // sticky: μ 0.6 (assumption); no crisp drop.
    food("cheese", 1.5e5, 0.45, 1030.0, 40.0, 0.6, 9.0e4, 0.0, None, block(0.1, 0.06, 0.04)),
    // --- Seed 001 Table 6.1 materials not above ("old": a week in the refrigerator). ---
    // Cheese a week old, drier and firmer: E of a medium cheddar, 230 kPa (same source as
    // cheese), σ_c raised by drying (assumption).
    food("old_cheese", 2.3e5, 0.4, 1050.0, 60.0, 0.5, 1.2e5, 0.1, None, block(0.1, 0.06, 0.04)),
    // Bell pepper: a hollow fruit taken as a solid of the same outer shape with effective
    // (lower) modulus and density (assumption: no hollow shapes in the model).
    food("bell_pepper", 2.0e5, 0.3, 450.0, 300.0, 0.4, 1.0e5, 0.4, None, ellipsoid(0.045, 0.04, 0.04)),
    // Broccoli head: florets with gaps over a fibrous stem, effective figures (assumption).
    food("broccoli", 3.0e5, 0.3, 600.0, 400.0, 0.4, 1.5e5, 0.2, None, ellipsoid(0.05, 0.045, 0.04)),
    // Corn on the cob: Table 6.1 "Not Possible". Kernels press like firm produce; the woody
    // cob is lumped into a G_c far above any other food (assumption), which is what makes
    // it not sliceable here.
    food("corn", 2.0e6, 0.3, 1000.0, 2000.0, 0.5, 4.0e5, 0.3, None, cylinder(0.025, 0.18)),
    // Frozen lemon: ice-bound tissue, stiff, strong and brittle, slippery (assumption).
    food("frozen_lemon", 2.0e7, 0.3, 920.0, 150.0, 0.1, 1.5e6, 0.7, None, ellipsoid(0.035, 0.03, 0.03)),
    // Old produce loses turgor: softer, weaker, less crisp, often tougher (rubbery).
    // All assumptions relative to the fresh item.
    food("old_banana", 1.2e5, 0.45, 950.0, 50.0, WET_FRICTION, 6.0e4, 0.02, None, cylinder(0.018, 0.18)),
    food("old_carrot", 4.0e6, 0.35, 1030.0, 700.0, 0.5, 9.0e5, 0.2, None, cylinder(0.015, 0.18)),
    // Celery stalk (a flat block for its U section): fibrous strands (assumption).
    food("old_celery", 2.0e6, 0.3, 950.0, 800.0, 0.4, 4.0e5, 0.2, None, block(0.2, 0.025, 0.015)),
    food("old_cucumber", 1.5e6, 0.4, 950.0, 300.0, 0.5, 2.0e5, 0.15, None, cylinder(0.02, 0.2)),
    food("old_tomato", 1.5e5, 0.45, 1000.0, 80.0, WET_FRICTION, 5.0e4, 0.4, None, ellipsoid(0.035, 0.035, 0.03)),
    food("old_watermelon", 1.2e6, 0.3, 960.0, 70.0, 0.3, 1.8e5, 0.45, skin(0.003, 9.0), block(0.12, 0.07, 0.06)),
    // Onion: layered scales, crisp (assumption; its dry papery skin is negligible).
    food("onion", 1.5e6, 0.3, 950.0, 300.0, 0.3, 3.0e5, 0.3, None, ellipsoid(0.04, 0.04, 0.035)),
    // Portobello cap: soft, spongy, light (assumption).
    food("portobello_mushroom", 1.0e5, 0.3, 500.0, 100.0, 0.4, 4.0e4, 0.1, None, ellipsoid(0.05, 0.05, 0.015)),
    // Spaghetti squash: Table 6.1 "Not Possible". A hard 3 mm rind five times as tough as
    // its firm flesh, and too tall for the 4 cm blade (assumption).
    food("spaghetti_squash", 5.0e6, 0.3, 900.0, 500.0, 0.45, 6.0e5, 0.3, skin(0.003, 5.0), ellipsoid(0.1, 0.06, 0.06)),
    // Zucchini: near cucumber, its soft skin lumped (assumption).
    food("zucchini", 2.0e6, 0.35, 950.0, 300.0, 0.45, 3.0e5, 0.3, None, cylinder(0.02, 0.2)),
];

/// The catalogue entry called `name`.
pub fn lookup(name: &str) -> Option<&'static CatalogueEntry> {
    CATALOGUE.iter().find(|e| e.material.name == name)
}

/// The catalogue's names, comma-separated, for error messages.
pub fn names() -> String {
    CATALOGUE
        .iter()
        .map(|e| e.material.name)
        .collect::<Vec<_>>()
        .join(", ")
}

#[cfg(test)]
mod tests {
    use super::*;

    fn w(name: &str) -> f64 {
        lookup(name).expect(name).material.hardness_w()
    }

    #[test]
    fn names_are_unique_and_every_seed_food_is_in_the_catalogue() {
        for (i, e) in CATALOGUE.iter().enumerate() {
            assert!(
                CATALOGUE[..i]
                    .iter()
                    .all(|o| o.material.name != e.material.name),
                "{} twice",
                e.material.name
            );
        }
        for (name, _) in SEED_000_FOODS {
            assert!(lookup(name).is_some(), "seed 000's {name}");
        }
        // Seed 001 Table 6.1, as the skills' slicing table has it: every material is a food.
        let table = sous_skills::materials::SlicingTable::embedded();
        assert_eq!(table.entries().len(), 25);
        for entry in table.entries() {
            assert!(lookup(&entry.name).is_some(), "Table 6.1's {}", entry.name);
        }
    }

    #[test]
    fn figures_are_in_the_ranges_a_scene_may_override_them_to() {
        for e in CATALOGUE.iter() {
            let m = e.material;
            let n = m.name;
            assert!((1.0e3..=1.0e9).contains(&m.youngs_modulus), "{n}");
            assert!((0.0..0.499).contains(&m.poisson_ratio), "{n}");
            assert!((100.0..=3000.0).contains(&m.density), "{n}");
            assert!(
                m.fracture_toughness > 0.0 && m.compressive_strength > 0.0,
                "{n}"
            );
            assert!((0.0..=2.0).contains(&m.friction), "{n}");
            assert!((0.0..=0.95).contains(&m.fragility), "{n}");
            if let Some(s) = m.skin {
                assert!(s.thickness > 0.0 && s.thickness <= 0.05, "{n}");
                assert!(s.toughness_factor >= 1.0, "{n}");
            }
            // What the disc probe can read on the arm: above the toe of the contact fit
            // (0.4 N) and within the probe cell's force limit.
            let w = m.hardness_w();
            assert!(w > 1.0 && w < 140.0, "{n}: w = {w}");
            assert!(e.shape.height() > 0.01 && e.shape.height() <= 0.12, "{n}");
        }
    }

    #[test]
    fn hardness_follows_what_the_seeds_say_of_the_foods() {
        // Seed 000 §IV-D: id1, id3 high w against id2, id4; id10 (hard-skinned) similar to
        // id3; id13 (cheese) and id14 (soft skin) both low.
        assert!(w("pear") > 2.0 * w("kiwi") && w("apple") > 2.0 * w("banana"));
        assert!((w("watermelon") / w("apple") - 1.0).abs() < 0.2);
        assert!(w("cheese") < 12.0 && w("tomato") < 12.0);
        // The watermelon's w is its rind's: without it the flesh crushes at ~20 N.
        let mut flesh = lookup("watermelon").unwrap().material;
        flesh.skin = None;
        assert!(flesh.hardness_w() < 0.6 * w("watermelon"));
        // Seed 001's old produce, a week in the refrigerator, has lost its firmness.
        for fresh in ["banana", "carrot", "cucumber", "tomato", "watermelon"] {
            let old = format!("old_{fresh}");
            assert!(
                w(&old) < w(fresh),
                "{old} {} vs {fresh} {}",
                w(&old),
                w(fresh)
            );
        }
        assert!(w("old_cheese") > w("cheese"));
        // Frozen lemon is far harder than a fresh one.
        assert!(w("frozen_lemon") > 2.0 * w("lemon"));
    }
}
