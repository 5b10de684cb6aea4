//! The cell's camera: the scene's pinhole camera over what the cell holds now (workspace
//! markers, the board where it is, the dough heightfield, the tool on the flange), rendered
//! through the camera renderer. This is how vision nodes see the simulated cell.

use nalgebra::{Isometry3, Vector3};
use opencv::core::{Mat, Point, Scalar};
use opencv::prelude::*;
use sous_perception::{
    Camera, CameraError, Frame, FrameLog, Intrinsics, VisionError, WorkspaceLayout,
};

use crate::faults::{FaultKind, Faults};

use crate::camera::{
    BoardAppearance, CameraModel, CameraRenderer, ItemFootprint, Outline, RenderError,
    SensorEffects, TableScene, ThicknessMap, ToolFootprint,
};
use crate::cell::Cell;
use crate::contact::ToolShape;
use crate::food::{FoodItem, FoodShape};
use crate::scene::{CameraConfig, Scene};

/// Colour of the rolling pin (beech, BGR) and of a knife blade (steel).
const PIN_COLOUR: [u8; 3] = [60, 130, 190];
const BLADE_COLOUR: [u8; 3] = [190, 190, 195];

/// The scene's camera with its renderer and frame counter (each frame gets fresh noise).
pub struct CellCamera {
    renderer: CameraRenderer,
    effects: SensorEffects,
    layout: WorkspaceLayout,
    frames: u64,
    frame_log: Option<FrameLog>,
}

impl CellCamera {
    /// The camera a scene describes, looking at its workspace layout on its table.
    pub fn from_scene(config: &CameraConfig, scene: &Scene) -> Result<Self, RenderError> {
        let intrinsics = Intrinsics {
            fx: config.fx,
            fy: config.fy,
            cx: config.cx,
            cy: config.cy,
            width: config.width,
            height: config.height,
            distortion: [0.0; 5],
        };
        let model = CameraModel {
            intrinsics,
            camera_in_world: config.pose.isometry(),
        };
        let default = WorkspaceLayout::default();
        let layout = WorkspaceLayout {
            table_z: scene.table.top_z,
            centre: config.workspace.map_or(default.centre, |w| w.centre),
            size: config.workspace.map_or(default.size, |w| w.size),
            ..default
        };
        Ok(CellCamera {
            renderer: CameraRenderer::new(model)?,
            // The scene's blur is a radius in pixels; the renderer wants a Gaussian σ: a
            // radius of 2σ covers 95 % of the kernel.
            effects: SensorEffects {
                noise_sigma: config.noise_std,
                blur_sigma: config.blur_px / 2.0,
                exposure: config.exposure,
            },
            layout,
            frames: 0,
            frame_log: None,
        })
    }
}

impl Cell {
    /// Saves the raw and annotated frames vision nodes use through `log` (`None`: save
    /// nothing).
    pub fn set_frame_log(&mut self, log: Option<FrameLog>) {
        if let Some(camera) = self.camera_mut() {
            camera.frame_log = log;
        }
    }

    /// Queues the frame the frame log holds for the last looks' instant, then waits until
    /// every queued frame is written: the end of a run.
    pub fn flush_frames(&mut self) -> Result<(), VisionError> {
        self.settle_frames()?;
        sous_perception::flush_frames()
    }

    /// Once time moves on, no node can look again at the instant of the held frame: queue it,
    /// so that a live viewer sees it now rather than at the next look.
    pub(crate) fn settle_frames(&mut self) -> Result<(), VisionError> {
        match self.camera_mut().and_then(|c| c.frame_log.as_mut()) {
            Some(log) => log.settle(),
            None => Ok(()),
        }
    }

    /// What the camera would see now: markers, board, food, dough and tool as the cell holds
    /// them.
    pub fn table_scene(&self) -> TableScene {
        let layout = self
            .camera()
            .map_or_else(WorkspaceLayout::default, |c| c.layout);
        let mut scene = TableScene::new(layout).with_seed(self.scene().seed);
        if let Some(camera) = self.camera() {
            scene = scene.with_effects(camera.effects);
        }
        if let Some(board) = self.board() {
            let (_, _, yaw) = board.pose.rotation.euler_angles();
            let t = board.pose.translation.vector;
            let mut drawn = BoardAppearance::new(&layout, [t.x, t.y], yaw);
            drawn.size = [board.size.x, board.size.y];
            drawn.thickness = board.size.z;
            scene = scene.with_board(drawn);
        }
        let table_z = self.table().top_z;
        for food in self.cutting_boards() {
            for (i, item) in food.items().iter().enumerate() {
                if let Some(pose) = food.item_pose(i) {
                    scene = scene.with_item(item_footprint(item, &pose, table_z));
                }
            }
        }
        if let Some(dough) = self.dough() {
            let map = dough.thickness_map();
            scene = scene.with_dough(ThicknessMap {
                origin: map.origin,
                cell_size: map.cell_size,
                nx: map.nx,
                ny: map.ny,
                thickness: map.values.to_vec(),
            });
        }
        scene.with_tool(tool_footprint(self.tool_shape(), &self.state().tcp))
    }
}

/// A food item seen from above: its outline's length along the item's long axis and width
/// across it, its top above the table.
fn item_footprint(item: &FoodItem, pose: &Isometry3<f64>, table_z: f64) -> ItemFootprint {
    let axis = pose.rotation * Vector3::x();
    let (width, outline) = match item.shape {
        FoodShape::Box { size } => (size[1], Outline::Rectangle),
        FoodShape::Cylinder { radius, .. } => (2.0 * radius, Outline::Rectangle),
        FoodShape::Ellipsoid { semi_axes } => (2.0 * semi_axes[1], Outline::Ellipse),
    };
    let p = pose.translation.vector;
    ItemFootprint {
        centre: [p.x, p.y],
        yaw: axis.y.atan2(axis.x),
        size: [item.shape.length(), width],
        top: p.z - table_z + item.shape.height(),
        outline,
        colour: food_colour(item.material.name),
    }
}

/// How a food looks from above (BGR), by name; foods not listed are a neutral green-grey.
fn food_colour(name: &str) -> [u8; 3] {
    // BGR. Each food's outside as it typically looks from above (assumptions of that order,
    // not measured), far enough from the beech board's [80, 140, 190] for `locate_item` to
    // tell it from the wood (30 grey levels; the potato's skin, at 45, is the nearest); an
    // aged food keeps its fresh colour.
    match name {
        "cucumber" | "zucchini" | "old_cucumber" => [40, 110, 45],
        "apple" | "tomato" | "old_tomato" => [40, 45, 200],
        "potato" => [110, 170, 205],
        "tofu" => [215, 238, 245],
        "lemon" | "frozen_lemon" | "banana" | "old_banana" | "corn" => [50, 215, 235],
        "carrot" | "old_carrot" | "orange" => [30, 120, 240],
        // A baked crust, darker than the beech board (Maillard browning: crust L* ≈ 50 against
        // the wood's ≈ 70; assumption of that order).
        "bread" => [45, 95, 150],
        "cheese" | "old_cheese" => [90, 200, 240],
        "pear" => [80, 200, 190],
        // The fuzzy brown skin.
        "kiwi" => [50, 90, 120],
        "salmon" => [100, 130, 250],
        // A block of red flesh.
        "watermelon" | "old_watermelon" => [70, 60, 220],
        "chicken_breast" => [175, 190, 235],
        "beef_steak" => [55, 40, 130],
        // A green pepper: a red one is a tomato's colour.
        "bell_pepper" => [30, 140, 50],
        "broccoli" => [50, 110, 60],
        "old_celery" => [110, 190, 150],
        // A red onion's skin: a brown one is the board's colour.
        "onion" => [110, 60, 150],
        // The cap.
        "portobello_mushroom" => [70, 85, 110],
        "spaghetti_squash" => [40, 195, 250],
        _ => [90, 140, 110],
    }
}

/// The tool's silhouette from above: the pin's length × diameter with its top at the axis
/// plus one radius; the blade's length × thickness with its top `height` above the edge; the
/// probe's disc with the top of its rod.
fn tool_footprint(shape: ToolShape, tcp: &Isometry3<f64>) -> ToolFootprint {
    let axis = tcp.rotation * Vector3::x();
    let yaw = axis.y.atan2(axis.x);
    let p = tcp.translation.vector;
    match shape {
        ToolShape::RollingPin { radius, length } => ToolFootprint {
            centre: [p.x, p.y, p.z + radius],
            yaw,
            length,
            width: 2.0 * radius,
            colour: PIN_COLOUR,
        },
        ToolShape::Knife {
            length,
            height,
            thickness,
        } => ToolFootprint {
            centre: [p.x, p.y, p.z + height],
            yaw,
            length,
            width: thickness,
            colour: BLADE_COLOUR,
        },
        ToolShape::DiscProbe { diameter, length } => ToolFootprint {
            centre: [p.x, p.y, p.z + length],
            yaw,
            length: diameter,
            width: diameter,
            colour: BLADE_COLOUR,
        },
    }
}

/// What the injected faults do to a frame at `time`: none delivered, a black one, or one
/// with a marker hidden behind a grey occluder half as wide again as the marker.
fn apply_faults(
    faults: &Faults,
    time: f64,
    scene: &TableScene,
    model: &CameraModel,
    image: &mut Mat,
) -> Result<(), CameraError> {
    // A frame is one instant: any fault over it counts.
    let dt = crate::CONTROL_DT;
    if faults
        .acting(FaultKind::DropFrames, time, dt)
        .next()
        .is_some()
    {
        return Err(CameraError::Failed(format!(
            "dropped_frame: no frame from the camera at t = {time:.2} s"
        )));
    }
    let cv = |e: opencv::Error| CameraError::Failed(e.to_string());
    if faults
        .acting(FaultKind::BlankFrames, time, dt)
        .next()
        .is_some()
    {
        image
            .set_to(&Scalar::all(0.0), &opencv::core::no_array())
            .map_err(cv)?;
    }
    for fault in faults.acting(FaultKind::OccludeMarker, time, dt) {
        let board = scene.board.as_ref().map(|b| b.marker(scene.layout.table_z));
        let marker = match fault.marker {
            None => board,
            Some(id) => board
                .filter(|m| m.id == id)
                .or_else(|| scene.workspace_markers().into_iter().find(|m| m.id == id)),
        };
        let Some(marker) = marker else { continue };
        let centre = marker.centre;
        let edge = [centre[0] + 0.75 * marker.side, centre[1], centre[2]];
        let (Some(c), Some(e)) = (model.project(centre), model.project(edge)) else {
            continue;
        };
        let radius = ((e[0] - c[0]).hypot(e[1] - c[1])).ceil() as i32;
        opencv::imgproc::circle(
            image,
            Point::new(c[0].round() as i32, c[1].round() as i32),
            radius,
            Scalar::new(90.0, 90.0, 90.0, 0.0),
            -1,
            opencv::imgproc::LINE_8,
            0,
        )
        .map_err(cv)?;
    }
    Ok(())
}

impl Camera for Cell {
    fn capture(&mut self) -> Result<Frame, CameraError> {
        let scene = self.table_scene();
        let time = sous_engine::World::time(self);
        let camera = self
            .camera_mut()
            .ok_or_else(|| CameraError::Failed("the scene has no `camera:` section".into()))?;
        let mut image = camera
            .renderer
            .render(&scene, camera.frames)
            .map_err(|e| CameraError::Failed(e.to_string()))?;
        camera.frames += 1;
        let model = camera.renderer.model;
        apply_faults(self.faults(), time, &scene, &model, &mut image)?;
        Ok(Frame {
            image,
            intrinsics: model.intrinsics,
            time,
            in_motion: self.is_moving(),
        })
    }

    fn workspace(&self) -> WorkspaceLayout {
        self.camera()
            .map_or_else(WorkspaceLayout::default, |c| c.layout)
    }

    fn frame_log(&mut self) -> Option<&mut FrameLog> {
        self.camera_mut().and_then(|c| c.frame_log.as_mut())
    }
}
