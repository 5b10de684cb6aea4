//! Seed 000's published figures the ablation is compared with: Table I, the mean z-force
//! cosine similarity e_f over five trials per food (ids 1–14 of Fig. 6), knife skill
//! (y1 cut_off, y2 cut_in, y3 shear) and method (p-, f-, cr-DMP).

use sous_sim::food::catalogue::SEED_000_FOODS;

use super::KnifeSkill;
use sous_skills::generators::Method;

/// Table I, rows p y1–y3, f y1–y3, cr y1–y3; columns id1–id14.
const TABLE_I: [[f64; 14]; 9] = [
    [
        0.815, 0.756, 0.860, 0.813, 0.841, 0.813, 0.832, 0.831, 0.834, 0.735, 0.791, 0.801, 0.759,
        0.817,
    ],
    [
        0.804, 0.839, 0.853, 0.868, 0.814, 0.800, 0.828, 0.743, 0.797, 0.755, 0.764, 0.735, 0.840,
        0.811,
    ],
    [
        0.787, 0.823, 0.785, 0.837, 0.851, 0.798, 0.774, 0.763, 0.791, 0.721, 0.753, 0.807, 0.788,
        0.819,
    ],
    [
        0.932, 0.907, 0.927, 0.916, 0.906, 0.891, 0.889, 0.936, 0.929, 0.921, 0.907, 0.910, 0.899,
        0.909,
    ],
    [
        0.903, 0.934, 0.913, 0.909, 0.918, 0.910, 0.915, 0.889, 0.901, 0.928, 0.907, 0.896, 0.913,
        0.901,
    ],
    [
        0.908, 0.910, 0.893, 0.914, 0.891, 0.922, 0.931, 0.901, 0.904, 0.859, 0.867, 0.864, 0.903,
        0.916,
    ],
    [
        0.912, 0.924, 0.933, 0.936, 0.923, 0.904, 0.914, 0.906, 0.909, 0.910, 0.901, 0.924, 0.936,
        0.918,
    ],
    [
        0.925, 0.911, 0.906, 0.941, 0.915, 0.929, 0.902, 0.932, 0.922, 0.920, 0.930, 0.917, 0.933,
        0.912,
    ],
    [
        0.942, 0.915, 0.895, 0.899, 0.929, 0.921, 0.908, 0.930, 0.916, 0.893, 0.916, 0.927, 0.931,
        0.929,
    ],
];

/// Seed 000's id (1–14) of a catalogue food, if it is one of the paper's test foods.
pub fn food_id(food: &str) -> Option<usize> {
    SEED_000_FOODS
        .iter()
        .position(|(name, _)| *name == food)
        .map(|i| i + 1)
}

/// Table I's e_f for `food`, `skill` and `method`, if the paper tested that food.
pub fn table_i(food: &str, skill: KnifeSkill, method: Method) -> Option<f64> {
    let id = food_id(food)?;
    let row = match method {
        Method::Position => 0,
        Method::ForceCompensated => 3,
        Method::CompensatedReplanning => 6,
    } + skill.index();
    Some(TABLE_I[row][id - 1])
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_table_reads_as_printed() {
        // First and last cells of the printed table, and apple (id3) by p-DMP y1, which the
        // text singles out as "close to 0.9".
        assert_eq!(
            table_i("pear", KnifeSkill::CutOff, Method::Position),
            Some(0.815)
        );
        assert_eq!(
            table_i("tomato", KnifeSkill::Shear, Method::CompensatedReplanning),
            Some(0.929)
        );
        assert_eq!(
            table_i("apple", KnifeSkill::CutOff, Method::Position),
            Some(0.860)
        );
        assert_eq!(
            table_i("potato", KnifeSkill::CutOff, Method::Position),
            None
        );
    }
}
