//! Ground truth of a slicing mission, read from the simulator's food model (not from vision):
//! the cuts that went through every item, in the order they were made, and the slices between
//! them. The first through cut of an item trims its end (the heel); each later one separates
//! a slice from the cut before it.

use sous_sim::food::CuttingBoard;

/// The slices the knife separated, in cutting order.
pub struct SliceTruth {
    /// Thickness of each slice, m.
    pub thickness_m: Vec<f64>,
    /// Distance of each item's first through cut from the nearer end of that item, m (the
    /// first item's, when several were cut).
    pub heel_m: Option<f64>,
}

/// The slices cut on `board` so far.
pub fn slices(board: &CuttingBoard) -> SliceTruth {
    let mut thickness_m = Vec::new();
    let mut heel_m = None;
    for item in board.items() {
        let through: Vec<f64> = item
            .cuts()
            .iter()
            .filter(|c| c.through)
            .map(|c| c.position)
            .collect();
        if let Some(first) = through.first() {
            let half = item.shape.length() / 2.0;
            heel_m.get_or_insert((half - first.abs()).max(0.0));
        }
        thickness_m.extend(through.windows(2).map(|w| (w[1] - w[0]).abs()));
    }
    SliceTruth {
        thickness_m,
        heel_m,
    }
}
