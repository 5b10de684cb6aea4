//! The known physical layout the camera looks at: where the four workspace markers lie on the
//! table and which marker the cutting board carries. Shared by the renderer and the pipeline,
//! so there is one source for the geometry both sides agree on (metres, world frame, z up).

/// A square ArUco marker lying flat: centre in the world (m), yaw about world z (rad), side of
/// the black square (m). Its local frame has x right and y up as seen from above, z out of
/// the marker, which is the frame `solvePnP(SOLVEPNP_IPPE_SQUARE)` reports.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MarkerPlacement {
    /// ArUco id (DICT_4X4_50).
    pub id: i32,
    /// Centre of the marker, world frame, m.
    pub centre: [f64; 3],
    /// Rotation about world z of the marker's local x from world x, rad.
    pub yaw: f64,
    /// Side of the black square, m.
    pub side: f64,
}

impl MarkerPlacement {
    /// Corner positions in the world, in ArUco's order: top-left, top-right, bottom-right,
    /// bottom-left of the marker image, i.e. local (−s/2, s/2), (s/2, s/2), (s/2, −s/2),
    /// (−s/2, −s/2).
    pub fn corners(&self) -> [[f64; 3]; 4] {
        let h = self.side / 2.0;
        let (sin, cos) = self.yaw.sin_cos();
        [(-h, h), (h, h), (h, -h), (-h, -h)].map(|(x, y)| {
            [
                self.centre[0] + cos * x - sin * y,
                self.centre[1] + sin * x + cos * y,
                self.centre[2],
            ]
        })
    }
}

/// The rolling workspace: a square of `size` (m) centred at `centre` on the table plane
/// `table_z`, with a marker just outside each corner (ids in the order far-left, far-right,
/// near-right, near-left as seen from above with y pointing away), plus the board marker.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WorkspaceLayout {
    /// Centre of the workspace square on the table (world x, y), m.
    pub centre: [f64; 2],
    /// Side of the workspace square, m (axis-aligned with world x and y).
    pub size: f64,
    /// Height of the table plane the markers lie on, world z, m.
    pub table_z: f64,
    /// Side of each of the four workspace markers, m.
    pub marker_side: f64,
    /// Gap between the workspace edge and each marker's near edge (m).
    pub marker_gap: f64,
    /// Ids of the workspace markers: far-left, far-right, near-right, near-left.
    pub marker_ids: [i32; 4],
    /// Id of the marker on the cutting board.
    pub board_marker_id: i32,
    /// Side of the board marker, m.
    pub board_marker_side: f64,
}

impl Default for WorkspaceLayout {
    /// A 32 cm square (room for a 24 cm pizza) in front of an arm at the origin, 4 cm
    /// markers with ids 0–3, and a 6 cm board marker with id 7.
    fn default() -> Self {
        WorkspaceLayout {
            centre: [0.5, 0.0],
            size: 0.32,
            table_z: 0.0,
            marker_side: 0.04,
            marker_gap: 0.005,
            marker_ids: [0, 1, 2, 3],
            board_marker_id: 7,
            board_marker_side: 0.06,
        }
    }
}

impl WorkspaceLayout {
    /// The four workspace markers, each centred diagonally outside one workspace corner.
    pub fn markers(&self) -> [MarkerPlacement; 4] {
        let d = self.size / 2.0 + self.marker_gap + self.marker_side / 2.0;
        let signs = [(-1.0, 1.0), (1.0, 1.0), (1.0, -1.0), (-1.0, -1.0)];
        let mut out = [MarkerPlacement {
            id: 0,
            centre: [0.0; 3],
            yaw: 0.0,
            side: self.marker_side,
        }; 4];
        for (k, (sx, sy)) in signs.into_iter().enumerate() {
            out[k].id = self.marker_ids[k];
            out[k].centre = [
                self.centre[0] + sx * d,
                self.centre[1] + sy * d,
                self.table_z,
            ];
        }
        out
    }

    /// The workspace square as (x_min, y_min, x_max, y_max) in metres.
    pub fn bounds(&self) -> [f64; 4] {
        let h = self.size / 2.0;
        [
            self.centre[0] - h,
            self.centre[1] - h,
            self.centre[0] + h,
            self.centre[1] + h,
        ]
    }

    /// The side (m) of a marker this layout knows by id.
    pub fn marker_side_of(&self, id: i32) -> Option<f64> {
        if self.marker_ids.contains(&id) {
            Some(self.marker_side)
        } else if id == self.board_marker_id {
            Some(self.board_marker_side)
        } else {
            None
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn markers_sit_outside_the_workspace_corners_in_aruco_corner_order() {
        let layout = WorkspaceLayout::default();
        let [x0, y0, x1, y1] = layout.bounds();
        let m = layout.markers();
        // Far-left marker: its bottom-right corner (index 2) is the one nearest the workspace.
        let c = m[0].corners();
        assert!((c[2][0] - (x0 - layout.marker_gap)).abs() < 1e-12);
        assert!((c[2][1] - (y1 + layout.marker_gap)).abs() < 1e-12);
        // Near-right marker: its top-left corner touches the workspace corner region.
        let c = m[2].corners();
        assert!((c[0][0] - (x1 + layout.marker_gap)).abs() < 1e-12);
        assert!((c[0][1] - (y0 - layout.marker_gap)).abs() < 1e-12);
        // Corner order runs clockwise seen from above: top edge first, left to right.
        assert!(c[1][0] > c[0][0] && (c[1][1] - c[0][1]).abs() < 1e-12);
        assert!(c[2][1] < c[1][1]);
    }

    #[test]
    fn yaw_rotates_the_corners_about_the_centre() {
        let m = MarkerPlacement {
            id: 5,
            centre: [1.0, 2.0, 0.1],
            yaw: std::f64::consts::FRAC_PI_2,
            side: 0.02,
        };
        let c = m.corners();
        // Local (−h, h) rotated by 90° is (−h, −h).
        assert!((c[0][0] - 0.99).abs() < 1e-12 && (c[0][1] - 1.99).abs() < 1e-12);
        assert_eq!(c[0][2], 0.1);
    }
}
