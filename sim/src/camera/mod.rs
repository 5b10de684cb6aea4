//! The simulated camera: a plain description of what lies on the table (`TableScene`, metres,
//! world frame, z up), the pinhole model, and an OpenCV renderer that turns the one into BGR
//! frames through the other. Ground truth for the perception tests comes from the same scene.

pub mod bench;
pub mod model;
mod noise;
pub mod render;

pub use model::{default_intrinsics, CameraModel};
pub use render::{CameraRenderer, RenderError, SimCamera};

use sous_perception::{MarkerPlacement, WorkspaceLayout};

/// Thickness (m) at which the dough's edge is drawn: thinner than this is bare table.
pub const DOUGH_EDGE_THICKNESS: f64 = 0.0005;

/// The table top: its colour (BGR), how strongly its smooth texture varies (grey levels),
/// and its extent (x_min, y_min, x_max, y_max) in metres. Its height is the layout's table_z.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TableSurface {
    /// Mean colour, BGR.
    pub colour: [u8; 3],
    /// Amplitude of the smooth texture around `colour`, grey levels.
    pub texture_contrast: f64,
    /// x_min, y_min, x_max, y_max of the drawn table top, world frame, m.
    pub extent: [f64; 4],
}

impl Default for TableSurface {
    /// A dark grey worktop, 1.2 × 1.2 m around the default workspace.
    fn default() -> Self {
        TableSurface {
            colour: [80, 75, 70],
            texture_contrast: 6.0,
            extent: [-0.1, -0.6, 1.1, 0.6],
        }
    }
}

/// What the camera renders of the cutting board: a box of `size` (length along its local x,
/// width along y) and `thickness` (m), centre and yaw on the table, carrying one marker at
/// `marker_offset` (board frame, m) on its top face. The board's rigid body in the physics
/// world is [`BoardBody`](crate::world::BoardBody).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BoardAppearance {
    /// Centre of the board in world x, y, m.
    pub centre: [f64; 2],
    /// Rotation of the board frame about world z, rad.
    pub yaw: f64,
    /// Length along the board's x and width along its y, m.
    pub size: [f64; 2],
    /// Height of the top face above the table, m.
    pub thickness: f64,
    /// ArUco id (4×4_50 dictionary) of the marker on the top face.
    pub marker_id: i32,
    /// Side of the marker's black square, m.
    pub marker_side: f64,
    /// Marker centre in the board frame (x, y from the board's centre), m.
    pub marker_offset: [f64; 2],
    /// Board colour, BGR.
    pub colour: [u8; 3],
}

/// Where every board carries its marker: board frame, m (near one end, on the long axis).
pub const BOARD_MARKER_OFFSET: [f64; 2] = [0.10, 0.0];

impl BoardAppearance {
    /// A 30 × 20 × 2 cm beech board with the layout's board marker near one end.
    pub fn new(layout: &WorkspaceLayout, centre: [f64; 2], yaw: f64) -> Self {
        BoardAppearance {
            centre,
            yaw,
            size: [0.30, 0.20],
            thickness: 0.02,
            marker_id: layout.board_marker_id,
            marker_side: layout.board_marker_side,
            marker_offset: BOARD_MARKER_OFFSET,
            colour: [80, 140, 190],
        }
    }

    /// The board marker as placed in the world (on the top face, yaw of the board); `table_z`
    /// is the table top height, m.
    pub fn marker(&self, table_z: f64) -> MarkerPlacement {
        let (sin, cos) = self.yaw.sin_cos();
        let [ox, oy] = self.marker_offset;
        MarkerPlacement {
            id: self.marker_id,
            centre: [
                self.centre[0] + cos * ox - sin * oy,
                self.centre[1] + sin * ox + cos * oy,
                table_z + self.thickness,
            ],
            yaw: self.yaw,
            side: self.marker_side,
        }
    }
}

/// The outline of a flat-topped thing seen from above.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Outline {
    /// A rectangle of the footprint's size.
    Rectangle,
    /// The ellipse inscribed in that rectangle.
    Ellipse,
}

/// A food item (or anything else lying on the table) seen from above: its top face of
/// `size` (full lengths along its local x and y, m) at `top` height above the table.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ItemFootprint {
    /// Centre in world x, y, m.
    pub centre: [f64; 2],
    /// Rotation of the item's local x about world z, rad.
    pub yaw: f64,
    /// Full lengths along the item's local x and y, m.
    pub size: [f64; 2],
    /// Height of the top face above the table top (not the board's), m.
    pub top: f64,
    /// Shape of the top face.
    pub outline: Outline,
    /// Colour, BGR.
    pub colour: [u8; 3],
}

/// The tool on the flange as the camera sees it: a `length` × `width` rectangle (a rolling
/// pin's silhouette, a knife blade) centred at `centre` (world, m; z is the height of its
/// top) with yaw about z.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ToolFootprint {
    /// Centre in world x, y and the height of the silhouette's top in world z, m.
    pub centre: [f64; 3],
    /// Rotation of the long axis about world z, rad.
    pub yaw: f64,
    /// Extent along the long axis, m.
    pub length: f64,
    /// Extent across it, m.
    pub width: f64,
    /// Colour, BGR (drawn shaded as a cylinder).
    pub colour: [u8; 3],
}

impl ToolFootprint {
    /// A beech rolling pin (4.5 cm diameter, 40 cm long) whose axis is at `centre` (world, m),
    /// turned by `yaw` (rad) about world z.
    pub fn rolling_pin(centre: [f64; 3], yaw: f64) -> Self {
        ToolFootprint {
            centre: [centre[0], centre[1], centre[2] + 0.0225],
            yaw,
            length: 0.40,
            width: 0.045,
            colour: [60, 130, 190],
        }
    }
}

/// Dough thickness over the table: `nx × ny` cells of `cell_size` (m), cell (i, j) centred at
/// `origin + ((i + ½)·cell, (j + ½)·cell)`, `thickness[j * nx + i]` in metres. Between cell
/// centres the thickness is bilinear; beyond the grid it falls to zero over half a cell.
#[derive(Clone, Debug, PartialEq)]
pub struct ThicknessMap {
    /// World x, y of the grid's corner (the outer corner of cell (0, 0)), m.
    pub origin: [f64; 2],
    /// Side of a square cell, m.
    pub cell_size: f64,
    /// Cells along world x.
    pub nx: usize,
    /// Cells along world y.
    pub ny: usize,
    /// Thickness at each cell centre, row-major (`j * nx + i`), m.
    pub thickness: Vec<f64>,
}

/// Area (m²) and centroid (world xy) of what the renderer draws as dough.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DoughFootprint {
    /// Area, m².
    pub area: f64,
    /// Centroid in world x, y, m (NaN when nothing is drawn).
    pub centroid: [f64; 2],
}

impl ThicknessMap {
    /// Samples `f(x, y)` (m) at every cell centre of the grid covering `[min, max]`.
    pub fn from_fn(
        min: [f64; 2],
        max: [f64; 2],
        cell_size: f64,
        f: impl Fn(f64, f64) -> f64,
    ) -> Self {
        let nx = ((max[0] - min[0]) / cell_size).ceil().max(1.0) as usize;
        let ny = ((max[1] - min[1]) / cell_size).ceil().max(1.0) as usize;
        let mut thickness = Vec::with_capacity(nx * ny);
        for j in 0..ny {
            for i in 0..nx {
                let x = min[0] + (i as f64 + 0.5) * cell_size;
                let y = min[1] + (j as f64 + 0.5) * cell_size;
                thickness.push(f(x, y).max(0.0));
            }
        }
        ThicknessMap {
            origin: min,
            cell_size,
            nx,
            ny,
            thickness,
        }
    }

    /// A dough whose edge lies at radius `radius(θ)` around `centre`, domed to `peak` (m) in
    /// the middle (thickness ∝ √(1 − ρ²/r²)), on 1 mm cells. Circles, ellipses and lobed
    /// shapes are all this with a different radius function.
    pub fn star(centre: [f64; 2], peak: f64, radius: impl Fn(f64) -> f64) -> Self {
        let r_max = (0..720)
            .map(|k| radius(k as f64 * std::f64::consts::PI / 360.0))
            .fold(0.0, f64::max);
        let pad = r_max + 0.005;
        ThicknessMap::from_fn(
            [centre[0] - pad, centre[1] - pad],
            [centre[0] + pad, centre[1] + pad],
            0.001,
            |x, y| {
                let (dx, dy) = (x - centre[0], y - centre[1]);
                let rho2 = dx * dx + dy * dy;
                let r = radius(dy.atan2(dx));
                if rho2 >= r * r {
                    0.0
                } else {
                    peak * (1.0 - rho2 / (r * r)).sqrt()
                }
            },
        )
    }

    /// An elliptical dough with semi-axes `a` (along world x rotated by `yaw`) and `b`.
    pub fn ellipse(centre: [f64; 2], a: f64, b: f64, yaw: f64, peak: f64) -> Self {
        ThicknessMap::star(centre, peak, move |theta| {
            let phi = theta - yaw;
            a * b / ((b * phi.cos()).powi(2) + (a * phi.sin()).powi(2)).sqrt()
        })
    }

    fn cell(&self, i: i64, j: i64) -> f64 {
        if i < 0 || j < 0 || i >= self.nx as i64 || j >= self.ny as i64 {
            0.0
        } else {
            self.thickness[j as usize * self.nx + i as usize]
        }
    }

    /// Bilinear thickness (m) at world (x, y), zero-padded beyond the grid (the same
    /// interpolation the renderer's warp applies).
    pub fn thickness_at(&self, x: f64, y: f64) -> f64 {
        let gx = (x - self.origin[0]) / self.cell_size - 0.5;
        let gy = (y - self.origin[1]) / self.cell_size - 0.5;
        let (i, j) = (gx.floor(), gy.floor());
        let (fx, fy) = (gx - i, gy - j);
        let (i, j) = (i as i64, j as i64);
        (1.0 - fy) * ((1.0 - fx) * self.cell(i, j) + fx * self.cell(i + 1, j))
            + fy * ((1.0 - fx) * self.cell(i, j + 1) + fx * self.cell(i + 1, j + 1))
    }

    /// The grid's extent (x_min, y_min, x_max, y_max), m.
    pub fn bounds(&self) -> [f64; 4] {
        [
            self.origin[0],
            self.origin[1],
            self.origin[0] + self.nx as f64 * self.cell_size,
            self.origin[1] + self.ny as f64 * self.cell_size,
        ]
    }

    /// Area and centroid of the region thicker than [`DOUGH_EDGE_THICKNESS`], by sampling
    /// `samples_per_cell²` points in every cell.
    pub fn footprint(&self, samples_per_cell: usize) -> DoughFootprint {
        let n = samples_per_cell.max(1);
        let step = self.cell_size / n as f64;
        let [x0, y0, x1, y1] = self.bounds();
        let (mut count, mut sx, mut sy) = (0usize, 0.0, 0.0);
        let mut y = y0 + step / 2.0;
        while y < y1 {
            let mut x = x0 + step / 2.0;
            while x < x1 {
                if self.thickness_at(x, y) >= DOUGH_EDGE_THICKNESS {
                    count += 1;
                    sx += x;
                    sy += y;
                }
                x += step;
            }
            y += step;
        }
        let area = count as f64 * step * step;
        let centroid = if count > 0 {
            [sx / count as f64, sy / count as f64]
        } else {
            [f64::NAN; 2]
        };
        DoughFootprint { area, centroid }
    }

    /// Distance (m) from `from` along world angle `angle` to the outermost point still drawn
    /// as dough (to 10 µm).
    pub fn reach(&self, from: [f64; 2], angle: f64) -> f64 {
        let (sin, cos) = angle.sin_cos();
        let [x0, y0, x1, y1] = self.bounds();
        let span = ((x1 - x0).powi(2) + (y1 - y0).powi(2)).sqrt();
        let inside = |r: f64| {
            self.thickness_at(from[0] + r * cos, from[1] + r * sin) >= DOUGH_EDGE_THICKNESS
        };
        let step = self.cell_size / 20.0;
        let mut last = 0.0;
        let mut r = 0.0;
        while r < span {
            if inside(r) {
                last = r;
            }
            r += step;
        }
        let (mut lo, mut hi) = (last, last + step);
        while hi - lo > 1e-5 {
            let mid = (lo + hi) / 2.0;
            if inside(mid) {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        (lo + hi) / 2.0
    }
}

/// Sensor and optics effects: additive Gaussian noise (σ in grey levels), Gaussian blur (σ in
/// pixels of the final image) and an exposure gain (1 = nominal).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SensorEffects {
    /// Standard deviation of the additive pixel noise, grey levels.
    pub noise_sigma: f64,
    /// σ of the Gaussian blur, px of the final image (0: none).
    pub blur_sigma: f64,
    /// Exposure gain, 1 = nominal.
    pub exposure: f64,
}

impl Default for SensorEffects {
    /// A clean sensor: no noise, a slight optical blur, nominal exposure.
    fn default() -> Self {
        SensorEffects {
            noise_sigma: 0.0,
            blur_sigma: 0.5,
            exposure: 1.0,
        }
    }
}

/// What lies on the table, as the camera renderer draws it.
#[derive(Clone, Debug, PartialEq)]
pub struct TableScene {
    /// Workspace square, its four markers, the table height and the board marker's id and size.
    pub layout: WorkspaceLayout,
    /// The table top's look.
    pub table: TableSurface,
    /// The cutting board with its marker, if any.
    pub board: Option<BoardAppearance>,
    /// The dough's thickness over the table, if any.
    pub dough: Option<ThicknessMap>,
    /// Food items (or anything flat-topped), drawn above the board in this order.
    pub items: Vec<ItemFootprint>,
    /// The tool on the flange, drawn on top of everything.
    pub tool: Option<ToolFootprint>,
    /// Sensor and optics effects applied to every frame.
    pub effects: SensorEffects,
    /// Seeds the table texture (fixed for a scene) and, mixed with the frame number, the noise.
    pub seed: u64,
}

impl TableScene {
    /// An empty table with the workspace markers of `layout`.
    pub fn new(layout: WorkspaceLayout) -> Self {
        TableScene {
            layout,
            table: TableSurface::default(),
            board: None,
            dough: None,
            items: Vec::new(),
            tool: None,
            effects: SensorEffects::default(),
            seed: 0,
        }
    }

    /// The scene with `dough` on the table.
    #[must_use]
    pub fn with_dough(mut self, dough: ThicknessMap) -> Self {
        self.dough = Some(dough);
        self
    }

    /// The scene with the cutting board drawn as `board`.
    #[must_use]
    pub fn with_board(mut self, board: BoardAppearance) -> Self {
        self.board = Some(board);
        self
    }

    /// The scene with `item` added on top of the items already there.
    #[must_use]
    pub fn with_item(mut self, item: ItemFootprint) -> Self {
        self.items.push(item);
        self
    }

    /// The scene with the tool drawn as `tool`.
    #[must_use]
    pub fn with_tool(mut self, tool: ToolFootprint) -> Self {
        self.tool = Some(tool);
        self
    }

    /// The scene rendered with `effects`.
    #[must_use]
    pub fn with_effects(mut self, effects: SensorEffects) -> Self {
        self.effects = effects;
        self
    }

    /// The scene with the texture and noise seed `seed`.
    #[must_use]
    pub fn with_seed(mut self, seed: u64) -> Self {
        self.seed = seed;
        self
    }

    /// The four workspace markers as placed.
    pub fn workspace_markers(&self) -> [MarkerPlacement; 4] {
        self.layout.markers()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_disc_footprint_has_the_disc_area_centroid_and_reach() {
        let map = ThicknessMap::star([0.5, 0.02], 0.01, |_| 0.1);
        let fp = map.footprint(4);
        let area = std::f64::consts::PI * 0.01;
        // The bilinear edge lies within a cell (1 mm) of the analytic circle.
        assert!((fp.area - area).abs() / area < 0.02, "{}", fp.area);
        assert!((fp.centroid[0] - 0.5).abs() < 1e-4 && (fp.centroid[1] - 0.02).abs() < 1e-4);
        for k in 0..8 {
            let r = map.reach(fp.centroid, k as f64 * 0.785);
            assert!((r - 0.1).abs() < 0.001, "{r}");
        }
        assert_eq!(map.thickness_at(10.0, 10.0), 0.0);
    }

    #[test]
    fn an_ellipse_reaches_its_semi_axes() {
        let map = ThicknessMap::ellipse([0.5, 0.0], 0.12, 0.08, 0.0, 0.01);
        assert!((map.reach([0.5, 0.0], 0.0) - 0.12).abs() < 0.001);
        assert!((map.reach([0.5, 0.0], std::f64::consts::FRAC_PI_2) - 0.08).abs() < 0.001);
    }

    #[test]
    fn the_board_marker_sits_on_the_board_top() {
        let layout = WorkspaceLayout::default();
        let board = BoardAppearance::new(&layout, [0.6, 0.3], std::f64::consts::FRAC_PI_2);
        let m = board.marker(layout.table_z);
        assert!((m.centre[0] - 0.6).abs() < 1e-12 && (m.centre[1] - 0.4).abs() < 1e-12);
        assert!((m.centre[2] - 0.02).abs() < 1e-12);
        assert_eq!(m.id, 7);
    }
}
