//! The camera renderer: draws an orthographic top view of the table plane (worktop texture,
//! workspace markers, dough shaded by thickness) and warps it into the camera through the
//! plane's homography; raised things (board top, food, tool) are flat layers warped through
//! the homography of their own height. Rendered at 2× and area-averaged down, so edges land
//! where the geometry puts them to a fraction of a pixel. Deterministic for a scene and frame.

use std::sync::Mutex;

use nalgebra::{Matrix3, Vector3};
use opencv::core::{self, Mat, Point, Ptr, Rect, Scalar, Size, Vec3b, Vector, CV_8UC1, CV_8UC3};
use opencv::prelude::*;
use opencv::{aruco, imgproc};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use sous_perception::{Camera, CameraError, Frame, FrameLog, MarkerPlacement, WorkspaceLayout};

use super::noise::{FrameNoise, NoiseKey};
use super::{CameraModel, Outline, TableScene, TableSurface, ThicknessMap, DOUGH_EDGE_THICKNESS};

/// Why a frame could not be rendered.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum RenderError {
    /// The scene or camera describes something that cannot be drawn (e.g. a degenerate
    /// size, invalid sensor effects).
    #[error("scene cannot be rendered: {0}")]
    InvalidScene(String),
    /// An OpenCV call failed.
    #[error("opencv: {0}")]
    OpenCv(String),
}

impl From<opencv::Error> for RenderError {
    fn from(e: opencv::Error) -> Self {
        RenderError::OpenCv(e.to_string())
    }
}

/// Colour of whatever is beyond the table (BGR).
const FLOOR: [u8; 3] = [35, 35, 38];
/// Dough colour at full brightness (BGR).
const DOUGH: [f64; 3] = [170.0, 215.0, 235.0];
/// Dough looks lighter where it is thicker (more scattering depth). An appearance cue of the
/// renderer, not a measured optical law: 88 % brightness at the edge, 100 % from 12 mm up.
fn dough_shade(thickness: f64) -> f64 {
    0.88 + 0.12 * (thickness / 0.012).clamp(0.0, 1.0)
}
/// Marker images are drawn at this many pixels per bit cell before warping.
const MARKER_CELL_PX: i32 = 16;

/// Renders [`TableScene`]s as seen by one camera.
pub struct CameraRenderer {
    /// The camera the frames are seen through.
    pub model: CameraModel,
    /// Resolution of the orthographic table view and of raised layers (px/m).
    pub ortho_px_per_m: f64,
    /// Supersampling factor of the camera image before area-averaging.
    pub supersample: i32,
    dictionary: Ptr<aruco::Dictionary>,
    /// The last worktop drawn (texture and workspace markers), which a fixed camera sees the
    /// same in every frame: generating it is most of a frame's drawing.
    worktop: Mutex<Option<(Worktop, Mat)>>,
    /// The last table plane drawn without dough (see [`CameraRenderer::table_plane`]).
    plane: Mutex<Option<(PlaneKey, Mat)>>,
    /// The sensor noise of the frame after the last one rendered, drawn on another thread
    /// while the world moves on (see [`CameraRenderer::render`]).
    next_noise: Mutex<Option<NoisePrefetch>>,
}

/// What the orthographic worktop image depends on.
#[derive(Clone, Copy, PartialEq)]
struct Worktop {
    table: TableSurface,
    markers: [MarkerPlacement; 4],
    seed: u64,
    /// Visible part drawn, world (x0, y0, x1, y1), m, at px/m.
    bounds: [f64; 4],
    px_per_m: f64,
}

/// 2×3 affine map (row-major) as an OpenCV matrix.
fn affine_mat(m: &Matrix3<f64>) -> Result<Mat, RenderError> {
    Ok(Mat::from_slice_2d(&[
        [m[(0, 0)], m[(0, 1)], m[(0, 2)]],
        [m[(1, 0)], m[(1, 1)], m[(1, 2)]],
    ])?)
}

fn homography_mat(m: &Matrix3<f64>) -> Result<Mat, RenderError> {
    Ok(Mat::from_slice_2d(&[
        [m[(0, 0)], m[(0, 1)], m[(0, 2)]],
        [m[(1, 0)], m[(1, 1)], m[(1, 2)]],
        [m[(2, 0)], m[(2, 1)], m[(2, 2)]],
    ])?)
}

fn translation(dx: f64, dy: f64) -> Matrix3<f64> {
    Matrix3::new(1.0, 0.0, dx, 0.0, 1.0, dy, 0.0, 0.0, 1.0)
}

/// Local metric frame (centre, yaw) → world xy, as a homogeneous 2D transform.
fn placement(centre: [f64; 2], yaw: f64) -> Matrix3<f64> {
    let (s, c) = yaw.sin_cos();
    Matrix3::new(c, -s, centre[0], s, c, centre[1], 0.0, 0.0, 1.0)
}

/// Pixel coordinates of an image `px_per_m`, `w × h` px, centred on its local origin with
/// local y up → local metres.
fn image_to_local(px_per_m: f64, w: i32, h: i32) -> Matrix3<f64> {
    let k = 1.0 / px_per_m;
    Matrix3::new(
        k,
        0.0,
        -(w as f64) * k / 2.0 + 0.5 * k,
        0.0,
        -k,
        (h as f64) * k / 2.0 - 0.5 * k,
        0.0,
        0.0,
        1.0,
    )
}

/// The destination rectangle (clipped to `size`) that `src_size` covers under `m`.
fn covered_rect(m: &Matrix3<f64>, src_size: Size, size: Size) -> Option<Rect> {
    let (w, h) = (src_size.width as f64, src_size.height as f64);
    let mut lo = [f64::INFINITY; 2];
    let mut hi = [f64::NEG_INFINITY; 2];
    for (x, y) in [
        (-0.5, -0.5),
        (w - 0.5, -0.5),
        (w - 0.5, h - 0.5),
        (-0.5, h - 0.5),
    ] {
        let p = m * Vector3::new(x, y, 1.0);
        if p.z <= 1e-12 {
            return None;
        }
        for (k, v) in [p.x / p.z, p.y / p.z].into_iter().enumerate() {
            lo[k] = lo[k].min(v);
            hi[k] = hi[k].max(v);
        }
    }
    let x0 = (lo[0].floor() as i32 - 1).max(0);
    let y0 = (lo[1].floor() as i32 - 1).max(0);
    let x1 = (hi[0].ceil() as i32 + 2).min(size.width);
    let y1 = (hi[1].ceil() as i32 + 2).min(size.height);
    (x1 > x0 && y1 > y0).then(|| Rect::new(x0, y0, x1 - x0, y1 - y0))
}

/// Warps `src` into the part of `dst` it covers, leaving the rest of `dst` untouched.
fn warp_into(
    src: &Mat,
    dst: &mut Mat,
    m: &Matrix3<f64>,
    interpolation: i32,
    border: i32,
) -> Result<Option<Rect>, RenderError> {
    let Some(rect) = covered_rect(m, src.size()?, dst.size()?) else {
        return Ok(None);
    };
    let local = translation(-(rect.x as f64), -(rect.y as f64)) * m;
    let mut roi = Mat::roi_mut(dst, rect)?;
    if local[(2, 0)] == 0.0 && local[(2, 1)] == 0.0 {
        imgproc::warp_affine(
            src,
            &mut roi,
            &affine_mat(&local)?,
            rect.size(),
            interpolation,
            border,
            Scalar::all(0.0),
        )?;
    } else {
        imgproc::warp_perspective(
            src,
            &mut roi,
            &homography_mat(&local)?,
            rect.size(),
            interpolation,
            border,
            Scalar::all(0.0),
        )?;
    }
    Ok(Some(rect))
}

/// A flat thing above the table: its top face as an image with coverage, in its own metric
/// frame (`px_per_m`, centred on `centre` with `yaw`) at height `z`.
struct Layer {
    image: Mat,
    alpha: Mat,
    centre: [f64; 2],
    yaw: f64,
    z: f64,
}

impl CameraRenderer {
    /// A renderer for `model` at 2500 px/m and 2× supersampling, drawing DICT_4X4_50 markers.
    pub fn new(model: CameraModel) -> Result<Self, RenderError> {
        Ok(CameraRenderer {
            model,
            ortho_px_per_m: 2500.0,
            supersample: 2,
            dictionary: aruco::get_predefined_dictionary(
                aruco::PREDEFINED_DICTIONARY_NAME::DICT_4X4_50,
            )?,
            worktop: Mutex::new(None),
            plane: Mutex::new(None),
            next_noise: Mutex::new(None),
        })
    }

    fn canvas_size(&self) -> Size {
        let k = &self.model.intrinsics;
        Size::new(
            k.width as i32 * self.supersample,
            k.height as i32 * self.supersample,
        )
    }

    /// World plane at height z → supersampled canvas pixels (pixel centres at integers: final
    /// pixel p covers canvas pixels whose centres average to ss·p + (ss − 1)/2).
    fn canvas_homography(&self, z: f64) -> Matrix3<f64> {
        let ss = self.supersample as f64;
        let a = Matrix3::new(
            ss,
            0.0,
            (ss - 1.0) / 2.0,
            0.0,
            ss,
            (ss - 1.0) / 2.0,
            0.0,
            0.0,
            1.0,
        );
        a * self.model.plane_homography(z)
    }

    /// A square marker with a one-cell white quiet zone, 8 cells a side.
    fn marker_image(&self, id: i32) -> Result<Mat, RenderError> {
        let side = 6 * MARKER_CELL_PX;
        let mut bits = Mat::default();
        aruco::draw_marker(&self.dictionary, id, side, &mut bits, 1)?;
        let full = 8 * MARKER_CELL_PX;
        let mut img = filled(full, full, &[255])?;
        let mut roi = Mat::roi_mut(
            &mut img,
            Rect::new(MARKER_CELL_PX, MARKER_CELL_PX, side, side),
        )?;
        bits.copy_to(&mut roi)?;
        let mut bgr = Mat::default();
        imgproc::cvt_color(&img, &mut bgr, imgproc::COLOR_GRAY2BGR, 0)?;
        Ok(bgr)
    }

    /// Marker image pixels → the metric frame `to_frame` maps world xy into (ortho or layer px).
    fn draw_marker(
        &self,
        target: &mut Mat,
        marker: &MarkerPlacement,
        world_to_target: &Matrix3<f64>,
    ) -> Result<(), RenderError> {
        if !(marker.side.is_finite() && marker.side > 0.0) {
            return Err(RenderError::InvalidScene(format!(
                "marker {} has side {} m",
                marker.id, marker.side
            )));
        }
        let img = self.marker_image(marker.id)?;
        let px_per_m = 6.0 * MARKER_CELL_PX as f64 / marker.side;
        let m = world_to_target
            * placement([marker.centre[0], marker.centre[1]], marker.yaw)
            * image_to_local(px_per_m, img.cols(), img.rows());
        warp_into(
            &img,
            target,
            &m,
            imgproc::INTER_LINEAR,
            core::BORDER_TRANSPARENT,
        )?;
        Ok(())
    }

    /// Renders one frame; `frame_index` varies the sensor noise between frames of a scene.
    pub fn render(&self, scene: &TableScene, frame_index: u64) -> Result<Mat, RenderError> {
        let k = &self.model.intrinsics;
        let key = NoiseKey {
            seed: scene.seed,
            sigma: scene.effects.noise_sigma.to_bits(),
            frame_index,
            samples: k.width as usize * k.height as usize * 3,
        };
        // The sensor noise depends on the scene's seed, σ and the frame only (≈ 9 ms a
        // 640×480 frame): the next frame's is drawn on another thread as soon
        // as this one is rendered, and this frame's, if nobody drew it ahead, on a second
        // thread while this one draws the frame. Either way the same numbers.
        let ahead = self
            .next_noise
            .lock()
            .ok()
            .and_then(|mut next| next.take())
            .filter(|p| p.key == key);
        let noise = match ahead {
            Some(p) => p.handle,
            None => std::thread::spawn(move || key.noise()),
        };
        let frame = self.draw(scene).and_then(|frame| {
            let noise = noise
                .join()
                .map_err(|_| RenderError::InvalidScene("the noise thread failed".into()))?;
            self.apply_effects(scene, frame, &noise)
        });
        if let Ok(mut next) = self.next_noise.lock() {
            let key = NoiseKey {
                frame_index: frame_index.wrapping_add(1),
                ..key
            };
            *next = Some(NoisePrefetch {
                key,
                handle: std::thread::spawn(move || key.noise()),
            });
        }
        frame
    }

    /// The noiseless frame: everything in view, drawn at the supersampled size and averaged
    /// down to the camera's.
    fn draw(&self, scene: &TableScene) -> Result<Mat, RenderError> {
        let mut canvas = self.table_plane(scene)?;
        for layer in self.raised_layers(scene)? {
            self.composite(&layer, &mut canvas)?;
        }
        let k = &self.model.intrinsics;
        let mut frame = Mat::default();
        imgproc::resize(
            &canvas,
            &mut frame,
            Size::new(k.width as i32, k.height as i32),
            0.0,
            0.0,
            imgproc::INTER_AREA,
        )?;
        Ok(frame)
    }

    /// The part of the table plane in view: its bounds (world x0, y0, x1, y1, m), its ortho
    /// image's size (px) and world xy → ortho px; `None` when the table is out of view.
    fn table_view(&self, scene: &TableScene) -> Result<Option<TableView>, RenderError> {
        let z = scene.layout.table_z;
        let k = &self.model.intrinsics;
        let (w, h) = (k.width as f64, k.height as f64);
        let [tx0, ty0, tx1, ty1] = scene.table.extent;
        let mut bounds = [tx1, ty1, tx0, ty0];
        let mut all_hit = true;
        for p in [
            [-0.5, -0.5],
            [w - 0.5, -0.5],
            [w - 0.5, h - 0.5],
            [-0.5, h - 0.5],
        ] {
            match self.model.pixel_on_plane(p, z) {
                Some(q) => {
                    bounds = [
                        bounds[0].min(q[0]),
                        bounds[1].min(q[1]),
                        bounds[2].max(q[0]),
                        bounds[3].max(q[1]),
                    ]
                }
                None => all_hit = false,
            }
        }
        let margin = 0.01;
        let [x0, y0, x1, y1] = if all_hit {
            [
                (bounds[0] - margin).max(tx0),
                (bounds[1] - margin).max(ty0),
                (bounds[2] + margin).min(tx1),
                (bounds[3] + margin).min(ty1),
            ]
        } else {
            scene.table.extent
        };
        if !(x1 > x0 && y1 > y0) {
            return Ok(None);
        }
        let s = self.ortho_px_per_m;
        let ow = ((x1 - x0) * s).ceil() as i32;
        let oh = ((y1 - y0) * s).ceil() as i32;
        if ow as i64 * oh as i64 > 40_000_000 {
            return Err(RenderError::InvalidScene(format!(
                "visible table {ow}×{oh} px at {s} px/m is too large to draw"
            )));
        }
        Ok(Some(TableView {
            bounds: [x0, y0, x1, y1],
            size: (ow, oh),
            world_to_ortho: Matrix3::new(
                s,
                0.0,
                -x0 * s - 0.5,
                0.0,
                -s,
                y1 * s - 0.5,
                0.0,
                0.0,
                1.0,
            ),
        }))
    }

    /// The canvas with the floor and the table plane's visible part (worktop, markers and the
    /// dough on it) warped in. Without dough, a fixed camera sees the same plane in every
    /// frame, and warping it is the bulk of drawing one: that canvas is kept and copied.
    fn table_plane(&self, scene: &TableScene) -> Result<Mat, RenderError> {
        let size = self.canvas_size();
        let mut canvas = filled(size.height, size.width, &FLOOR)?;
        let Some(view) = self.table_view(scene)? else {
            return Ok(canvas); // the table is out of view
        };
        let key = PlaneKey {
            worktop: self.worktop_key(scene, view.bounds),
            z: scene.layout.table_z,
        };
        let mut cached = self.plane.lock().unwrap_or_else(|e| e.into_inner());
        if scene.dough.is_none() {
            if let Some((k, image)) = cached.as_ref() {
                if *k == key {
                    return Ok(image.try_clone()?);
                }
            }
        }
        let mut ortho = self.worktop(scene, key.worktop, view.size, &view.world_to_ortho)?;
        if let Some(dough) = &scene.dough {
            draw_dough(&mut ortho, dough, &view.world_to_ortho)?;
        }
        let ortho_to_world = view
            .world_to_ortho
            .try_inverse()
            .ok_or_else(|| RenderError::InvalidScene("degenerate ortho view".into()))?;
        let m = self.canvas_homography(key.z) * ortho_to_world;
        warp_into(
            &ortho,
            &mut canvas,
            &m,
            imgproc::INTER_LINEAR,
            core::BORDER_TRANSPARENT,
        )?;
        if scene.dough.is_none() {
            *cached = Some((key, canvas.try_clone()?));
        }
        Ok(canvas)
    }

    /// What the worktop image over `bounds` depends on.
    fn worktop_key(&self, scene: &TableScene, bounds: [f64; 4]) -> Worktop {
        Worktop {
            table: scene.table,
            markers: scene.workspace_markers(),
            seed: scene.seed,
            bounds,
            px_per_m: self.ortho_px_per_m,
        }
    }

    /// The worktop with the workspace markers on it, `size` px over `bounds`: the cached
    /// image when nothing it depends on changed.
    fn worktop(
        &self,
        scene: &TableScene,
        key: Worktop,
        (w, h): (i32, i32),
        world_to_ortho: &Matrix3<f64>,
    ) -> Result<Mat, RenderError> {
        let mut cached = self.worktop.lock().unwrap_or_else(|e| e.into_inner());
        if let Some((k, image)) = cached.as_ref() {
            if *k == key {
                return Ok(image.try_clone()?);
            }
        }
        let mut ortho = self.table_texture(scene, w, h)?;
        for marker in &key.markers {
            self.draw_marker(&mut ortho, marker, world_to_ortho)?;
        }
        *cached = Some((key, ortho.try_clone()?));
        Ok(ortho)
    }

    /// The worktop: its colour plus a smooth random variation on a 2 cm lattice.
    fn table_texture(&self, scene: &TableScene, w: i32, h: i32) -> Result<Mat, RenderError> {
        let lattice = 0.02 * self.ortho_px_per_m;
        let (lw, lh) = (
            ((w as f64 / lattice).ceil() as i32 + 1).max(2),
            ((h as f64 / lattice).ceil() as i32 + 1).max(2),
        );
        let mut rng = ChaCha8Rng::seed_from_u64(scene.seed ^ 0x7AB1E);
        let values: Vec<f32> = (0..lw * lh)
            .map(|_| rng.random_range(-1.0f32..1.0) * scene.table.texture_contrast as f32)
            .collect();
        let small = Mat::new_rows_cols_with_data(lh, lw, &values)?;
        let mut offset = Mat::default();
        imgproc::resize(
            &small,
            &mut offset,
            Size::new(w, h),
            0.0,
            0.0,
            imgproc::INTER_CUBIC,
        )?;
        let mut planes: Vector<Mat> = Vector::new();
        for c in scene.table.colour {
            let mut p = Mat::default();
            offset.convert_to(&mut p, core::CV_8U, 1.0, c as f64)?;
            planes.push(p);
        }
        let mut out = Mat::default();
        core::merge(&planes, &mut out)?;
        Ok(out)
    }

    /// Board, food items and tool, bottom to top.
    fn raised_layers(&self, scene: &TableScene) -> Result<Vec<Layer>, RenderError> {
        let s = self.ortho_px_per_m;
        let z0 = scene.layout.table_z;
        let mut layers = Vec::new();
        if let Some(board) = &scene.board {
            let (w, h) = (px(board.size[0], s)?, px(board.size[1], s)?);
            let mut image = filled(h, w, &board.colour)?;
            // The marker's pose relative to the board: board-local metres → board image px.
            let local_to_image = image_to_local(s, w, h)
                .try_inverse()
                .ok_or_else(|| RenderError::InvalidScene("degenerate board image".into()))?;
            let local_marker = MarkerPlacement {
                centre: [board.marker_offset[0], board.marker_offset[1], 0.0],
                yaw: 0.0,
                ..board.marker(z0)
            };
            self.draw_marker(&mut image, &local_marker, &local_to_image)?;
            layers.push(Layer {
                alpha: filled(h, w, &[255])?,
                image,
                centre: board.centre,
                yaw: board.yaw,
                z: z0 + board.thickness,
            });
        }
        for item in &scene.items {
            let (image, alpha) = flat_shape(item.size, item.outline, item.colour, s)?;
            layers.push(Layer {
                image,
                alpha,
                centre: item.centre,
                yaw: item.yaw,
                z: z0 + item.top,
            });
        }
        if let Some(tool) = &scene.tool {
            let (mut image, alpha) = flat_shape(
                [tool.length, tool.width],
                Outline::Rectangle,
                tool.colour,
                s,
            )?;
            shade_cylinder(&mut image)?;
            layers.push(Layer {
                image,
                alpha,
                centre: [tool.centre[0], tool.centre[1]],
                yaw: tool.yaw,
                z: tool.centre[2],
            });
        }
        Ok(layers)
    }

    fn composite(&self, layer: &Layer, canvas: &mut Mat) -> Result<(), RenderError> {
        let m = self.canvas_homography(layer.z)
            * placement(layer.centre, layer.yaw)
            * image_to_local(self.ortho_px_per_m, layer.image.cols(), layer.image.rows());
        let Some(rect) = covered_rect(&m, layer.image.size()?, canvas.size()?) else {
            return Ok(());
        };
        let local = translation(-(rect.x as f64), -(rect.y as f64)) * m;
        let h = homography_mat(&local)?;
        let mut colour = Mat::default();
        imgproc::warp_perspective(
            &layer.image,
            &mut colour,
            &h,
            rect.size(),
            imgproc::INTER_LINEAR,
            core::BORDER_REPLICATE,
            Scalar::all(0.0),
        )?;
        let mut alpha = Mat::default();
        imgproc::warp_perspective(
            &layer.alpha,
            &mut alpha,
            &h,
            rect.size(),
            imgproc::INTER_LINEAR,
            core::BORDER_CONSTANT,
            Scalar::all(0.0),
        )?;
        let mut roi = Mat::roi_mut(canvas, rect)?;
        for r in 0..rect.height {
            let a = alpha.at_row::<u8>(r)?;
            let c = colour.at_row::<Vec3b>(r)?;
            let d = roi.at_row_mut::<Vec3b>(r)?;
            for ((dp, cp), &ap) in d.iter_mut().zip(c).zip(a) {
                if ap == 0 {
                    continue;
                }
                let f = ap as f64 / 255.0;
                for ch in 0..3 {
                    dp[ch] = round_byte(dp[ch] as f64 * (1.0 - f) + cp[ch] as f64 * f);
                }
            }
        }
        Ok(())
    }

    /// Exposure gain, optical blur, then the sensor noise `noise` (one value per channel
    /// sample).
    fn apply_effects(
        &self,
        scene: &TableScene,
        frame: Mat,
        noise: &FrameNoise,
    ) -> Result<Mat, RenderError> {
        let fx = scene.effects;
        if !(fx.exposure.is_finite()
            && fx.exposure > 0.0
            && fx.noise_sigma >= 0.0
            && fx.blur_sigma >= 0.0)
        {
            return Err(RenderError::InvalidScene(format!(
                "bad sensor effects {fx:?}"
            )));
        }
        let mut out = frame;
        if fx.exposure != 1.0 {
            let mut e = Mat::default();
            out.convert_to(&mut e, CV_8UC3, fx.exposure, 0.0)?;
            out = e;
        }
        if fx.blur_sigma > 0.0 {
            let mut b = Mat::default();
            imgproc::gaussian_blur(
                &out,
                &mut b,
                Size::new(0, 0),
                fx.blur_sigma,
                fx.blur_sigma,
                core::BORDER_REFLECT_101,
            )?;
            out = b;
        }
        if !noise.is_empty() {
            noise.add_to(out.data_bytes_mut()?);
        }
        Ok(out)
    }
}

/// The table plane's part in view (see [`CameraRenderer::table_view`]).
struct TableView {
    bounds: [f64; 4],
    size: (i32, i32),
    world_to_ortho: Matrix3<f64>,
}

/// What the canvas of the bare table plane depends on, besides the camera.
#[derive(Clone, Copy, PartialEq)]
struct PlaneKey {
    worktop: Worktop,
    /// The table's height, m.
    z: f64,
}

/// The noise of a frame not rendered yet, being drawn.
struct NoisePrefetch {
    key: NoiseKey,
    handle: std::thread::JoinHandle<FrameNoise>,
}

/// `v.round() as u8` for a grey level v ≥ 0 (halves away from zero, saturating at 255),
/// without libm's `round`, which the portable x86-64 build calls for every channel sample
/// (no rounding instruction): the whole part by truncation, the fraction exactly.
fn round_byte(v: f64) -> u8 {
    let whole = v as i32;
    (whole + (v - whole as f64 >= 0.5) as i32).clamp(0, 255) as u8
}

/// A `rows × cols` 8-bit image of 1 or 3 channels, every pixel `value` (its channels' bytes).
/// OpenCV's fill from a `Scalar` goes element by element (3.1–3.8 ms for the 1280×960
/// canvas); a zeroed image whose first pixel is copied onto the rest in doubling runs takes
/// 0.1 ms, with the same bytes.
fn filled(rows: i32, cols: i32, value: &[u8]) -> Result<Mat, RenderError> {
    let kind = match value.len() {
        1 => CV_8UC1,
        3 => CV_8UC3,
        n => {
            return Err(RenderError::InvalidScene(format!(
                "an image of {n} channels cannot be filled"
            )))
        }
    };
    let mut image = Mat::new_rows_cols_with_default(rows, cols, kind, Scalar::all(0.0))?;
    let bytes = image.data_bytes_mut()?;
    if bytes.len() >= value.len() {
        bytes[..value.len()].copy_from_slice(value);
        let mut done = value.len();
        while done < bytes.len() {
            let run = done.min(bytes.len() - done);
            bytes.copy_within(0..run, done);
            done += run;
        }
    }
    Ok(image)
}

fn px(length: f64, px_per_m: f64) -> Result<i32, RenderError> {
    let n = (length * px_per_m).round();
    if !(1.0..=20_000.0).contains(&n) {
        return Err(RenderError::InvalidScene(format!(
            "a size of {length} m cannot be drawn at {px_per_m} px/m"
        )));
    }
    Ok(n as i32)
}

/// A flat-coloured rectangle or ellipse filling a `size` (m) image, with its coverage.
fn flat_shape(
    size: [f64; 2],
    outline: Outline,
    colour: [u8; 3],
    s: f64,
) -> Result<(Mat, Mat), RenderError> {
    let (w, h) = (px(size[0], s)?, px(size[1], s)?);
    let image = filled(h, w, &colour)?;
    let alpha = match outline {
        Outline::Rectangle => filled(h, w, &[255])?,
        Outline::Ellipse => {
            let mut a = Mat::new_rows_cols_with_default(h, w, CV_8UC1, Scalar::all(0.0))?;
            let shift = 4;
            let k = (1 << shift) as f64;
            imgproc::ellipse(
                &mut a,
                Point::new(
                    ((w as f64 - 1.0) / 2.0 * k) as i32,
                    ((h as f64 - 1.0) / 2.0 * k) as i32,
                ),
                Size::new((w as f64 / 2.0 * k) as i32, (h as f64 / 2.0 * k) as i32),
                0.0,
                0.0,
                360.0,
                Scalar::all(255.0),
                -1,
                imgproc::LINE_AA,
                shift,
            )?;
            a
        }
    };
    Ok((image, alpha))
}

/// Darkens a tool image toward its long edges, as a lit cylinder looks from above.
fn shade_cylinder(image: &mut Mat) -> Result<(), RenderError> {
    let h = image.rows();
    for r in 0..h {
        let across = (2.0 * (r as f64 + 0.5) / h as f64 - 1.0).clamp(-1.0, 1.0);
        let f = 0.75 + 0.25 * (1.0 - across * across).sqrt();
        for p in image.at_row_mut::<Vec3b>(r)? {
            for ch in 0..3 {
                p[ch] = round_byte(p[ch] as f64 * f);
            }
        }
    }
    Ok(())
}

/// Paints the dough into the ortho view: thickness resampled bilinearly from the map, drawn
/// where it exceeds the edge thickness, shaded by thickness.
fn draw_dough(
    ortho: &mut Mat,
    dough: &ThicknessMap,
    world_to_ortho: &Matrix3<f64>,
) -> Result<(), RenderError> {
    if dough.nx == 0
        || dough.ny == 0
        || dough.thickness.len() != dough.nx * dough.ny
        || !(dough.cell_size.is_finite() && dough.cell_size > 0.0)
    {
        return Err(RenderError::InvalidScene(format!(
            "thickness map {}×{} with {} values and cell {} m",
            dough.nx,
            dough.ny,
            dough.thickness.len(),
            dough.cell_size
        )));
    }
    let values: Vec<f32> = dough.thickness.iter().map(|&t| t as f32).collect();
    let grid = Mat::new_rows_cols_with_data(dough.ny as i32, dough.nx as i32, &values)?;
    // Grid coordinates (col, row; cell centres at integers) → world xy.
    let c = dough.cell_size;
    let grid_to_world = Matrix3::new(
        c,
        0.0,
        dough.origin[0] + 0.5 * c,
        0.0,
        c,
        dough.origin[1] + 0.5 * c,
        0.0,
        0.0,
        1.0,
    );
    let grid_to_ortho = world_to_ortho * grid_to_world;
    // One extra cell on every side: the thickness falls to zero over it.
    let pad = translation(-1.0, -1.0);
    let Some(rect) = covered_rect(
        &(grid_to_ortho * pad),
        Size::new(dough.nx as i32 + 2, dough.ny as i32 + 2),
        ortho.size()?,
    ) else {
        return Ok(());
    };
    let ortho_to_grid = (translation(-(rect.x as f64), -(rect.y as f64)) * grid_to_ortho)
        .try_inverse()
        .ok_or_else(|| RenderError::InvalidScene("degenerate dough grid".into()))?;
    let mut t = Mat::default();
    imgproc::warp_affine(
        &grid,
        &mut t,
        &affine_mat(&ortho_to_grid)?,
        rect.size(),
        imgproc::INTER_LINEAR | imgproc::WARP_INVERSE_MAP,
        core::BORDER_CONSTANT,
        Scalar::all(0.0),
    )?;
    let mut roi = Mat::roi_mut(ortho, rect)?;
    for r in 0..rect.height {
        let tr = t.at_row::<f32>(r)?;
        let d = roi.at_row_mut::<Vec3b>(r)?;
        for (dp, &th) in d.iter_mut().zip(tr) {
            let th = th as f64;
            if th >= DOUGH_EDGE_THICKNESS {
                let f = dough_shade(th);
                for ch in 0..3 {
                    dp[ch] = round_byte(DOUGH[ch] * f);
                }
            }
        }
    }
    Ok(())
}

/// A camera over a [`TableScene`]: the simulated cell's camera, and the test double for
/// vision nodes. Each capture renders the next frame (fresh noise); time is set by the owner.
pub struct SimCamera {
    /// The camera and its renderer.
    pub renderer: CameraRenderer,
    /// What lies on the table; the owner updates it between captures.
    pub scene: TableScene,
    /// Simulation time stamped on frames (s).
    pub time: f64,
    /// Whether frames say a motion is under way (the owner moves the arm).
    pub in_motion: bool,
    /// Where vision nodes save raw and annotated frames, if anywhere.
    pub frame_log: Option<FrameLog>,
    frames: u64,
}

impl SimCamera {
    /// The default camera above the scene's workspace.
    pub fn new(scene: TableScene) -> Result<Self, RenderError> {
        let renderer = CameraRenderer::new(CameraModel::above_workspace(&scene.layout))?;
        Ok(SimCamera {
            renderer,
            scene,
            time: 0.0,
            in_motion: false,
            frame_log: None,
            frames: 0,
        })
    }
}

impl Camera for SimCamera {
    fn capture(&mut self) -> Result<Frame, CameraError> {
        let image = self
            .renderer
            .render(&self.scene, self.frames)
            .map_err(|e| CameraError::Failed(e.to_string()))?;
        self.frames += 1;
        Ok(Frame {
            image,
            intrinsics: self.renderer.model.intrinsics,
            time: self.time,
            in_motion: self.in_motion,
        })
    }

    fn workspace(&self) -> WorkspaceLayout {
        self.scene.layout
    }

    fn frame_log(&mut self) -> Option<&mut FrameLog> {
        self.frame_log.as_mut()
    }
}

#[cfg(test)]
mod tests {
    use super::round_byte;

    #[test]
    fn bytes_round_as_f64_round_does() {
        let mut v = 0.0f64;
        while v < 257.0 {
            for x in [
                v,
                v + 0.5,
                f64::from_bits((v + 0.5).to_bits() - 1),
                v + 0.4999,
            ] {
                assert_eq!(round_byte(x), x.round() as u8, "{x}");
            }
            v += 1.0;
        }
        assert_eq!(round_byte(0.49999999999999994), 0);
        assert_eq!(round_byte(f64::NAN), f64::NAN.round() as u8);
    }

    use super::*;

    #[test]
    fn a_filled_image_has_the_bytes_opencv_fills_it_with() {
        for (rows, cols, value) in [
            (5, 7, vec![1u8, 2, 3]),
            (3, 1, vec![255]),
            (1, 1, vec![9, 8, 7]),
        ] {
            let ours = filled(rows, cols, &value).expect("filled");
            let kind = if value.len() == 1 { CV_8UC1 } else { CV_8UC3 };
            let mut scalar = [0.0; 4];
            for (s, v) in scalar.iter_mut().zip(&value) {
                *s = *v as f64;
            }
            let theirs =
                Mat::new_rows_cols_with_default(rows, cols, kind, scalar.into()).expect("opencv");
            assert_eq!(ours.typ(), theirs.typ());
            assert_eq!(
                ours.data_bytes().expect("bytes"),
                theirs.data_bytes().expect("bytes")
            );
        }
        assert!(filled(2, 2, &[1, 2]).is_err());
    }
}
