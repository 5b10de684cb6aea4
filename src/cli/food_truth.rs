//! Ground truth of a slicing mission, read from the simulator's food model (not from vision):
//! the planes of the cuts that went through each item, and the slices between them. The plane
//! nearest an end of the item trims it (the heel); each next one parallel to it separates a
//! slice from its neighbour, measured across the two planes.

use sous_sim::food::CuttingBoard;

/// The slices the knife separated, from the trimmed end on.
pub struct SliceTruth {
    /// Thickness of each slice, m.
    pub thickness_m: Vec<f64>,
    /// Distance of the trimming cut from its end of the item, m (the first item's, when
    /// several were cut).
    pub heel_m: Option<f64>,
}

/// The slices cut on `board` so far.
pub fn slices(board: &CuttingBoard) -> SliceTruth {
    let mut thickness_m = Vec::new();
    let mut heel_m = None;
    for item in board.items() {
        let Some(first) = item.cuts().iter().find(|c| c.through) else {
            continue;
        };
        // The planes that part the item, from the end the knife trimmed (the plane nearer its
        // end of the item) on: sorted, not in the order the cuts were started, since a cut
        // may reuse the place of an earlier press.
        let half = item.shape.half_extent(first.normal);
        let mut planes = item.slice_positions();
        if let (Some(&low), Some(&high)) = (planes.first(), planes.last()) {
            if half - high < half + low {
                planes.reverse();
            }
            heel_m.get_or_insert((half - planes[0].abs()).max(0.0));
        }
        thickness_m.extend(planes.windows(2).map(|w| (w[1] - w[0]).abs()));
    }
    SliceTruth {
        thickness_m,
        heel_m,
    }
}
