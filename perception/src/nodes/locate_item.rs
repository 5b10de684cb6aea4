//! `locate_item`: finds the food item on the cutting board in a fresh frame (the board found
//! by its marker, the camera by the workspace markers) and writes where it lies and along
//! which axis, for the slicing plan.

use std::collections::BTreeMap;

use sous_engine::{
    Action, Capability, Category, NodeSpec, PortDecl, Status, TickContext, Value, ValueType,
};

use super::{capture, pipeline, record};
use crate::annotate::Annotation;
use crate::camera::Camera;
use crate::error::VisionError;
use crate::item::{locate_item_in_frame, ItemSearch};
use crate::pipeline::VisionPipeline;

/// Action: writes `item` = { centre, axis, length, width } (world frame, m) and its
/// `colour` (RGB grey levels).
pub struct LocateItem {
    pipeline: VisionPipeline,
}

impl LocateItem {
    /// The node with its own [`VisionPipeline`]; fails when OpenCV cannot build the marker
    /// detector.
    pub fn new() -> Result<Self, VisionError> {
        Ok(LocateItem {
            pipeline: pipeline()?,
        })
    }

    /// What `locate_item` is to the registry: name, category, ports (with units and defaults)
    /// and the camera it needs.
    pub fn spec() -> NodeSpec {
        let defaults = ItemSearch::default();
        NodeSpec::new(
            "locate_item",
            Category::Action,
            "Finds the food item on the cutting board from one camera frame: the largest blob \
             unlike the board within the board's outline, near its marker (an item hanging \
             over the board's edge is seen up to the edge). Writes `item` = { centre: [x, y, z], \
             axis: [x, y, 0] (unit, along its length), length, width } (world, m) and its \
             colour: [r, g, b] (median grey levels 0–255 inside its outline); fails with \
             no_item when the board holds none, markers_not_found when the board cannot be seen.",
        )
        .port(
            PortDecl::input("height", ValueType::Float, "height above the board at which the item's outline is seen, m (about half the item's height)")
                .default(defaults.outline_height),
        )
        .port(
            PortDecl::input("radius", ValueType::Float, "half side of the square around the board marker searched, m")
                .default(defaults.radius),
        )
        .port(
            PortDecl::input("id", ValueType::Int, "board marker id (default: the layout's)").optional(),
        )
        .port(PortDecl::output("item", ValueType::Map, "where the item lies"))
        .needs(Capability::Camera)
    }

    fn find<W: Camera>(&self, ctx: &mut TickContext<'_, W>) -> Result<Value, String> {
        let s = |e: sous_engine::PortError| e.to_string();
        let height: f64 = ctx.input("height").map_err(s)?;
        let radius: f64 = ctx.input("radius").map_err(s)?;
        if !((0.0..=0.2).contains(&height) && radius > 0.0 && radius <= 1.0) {
            return Err(format!(
                "invalid_input: height {height} m must be in [0, 0.2] and radius {radius} m in (0, 1]"
            ));
        }
        let layout = ctx.world().workspace();
        let id = match ctx.input_opt::<i64>("id").map_err(s)? {
            Some(id) => i32::try_from(id)
                .map_err(|_| format!("invalid_input: marker id {id} is out of range"))?,
            None => layout.board_marker_id,
        };
        let side = layout
            .marker_side_of(id)
            .ok_or_else(|| format!("invalid_input: marker {id} is not in the workspace layout"))?;
        let frame = capture(ctx).map_err(|e| e.to_string())?;
        let markers = self
            .pipeline
            .detect(&frame.image)
            .map_err(|e| e.to_string())?;
        let k = frame.intrinsics;
        let search = ItemSearch {
            radius,
            outline_height: height,
            ..ItemSearch::default()
        };
        let found = locate_item_in_frame(&frame.image, &markers, &layout, &k, (id, side), &search);
        let line = match &found {
            Ok((item, _)) => format!(
                "item at [{:.4}, {:.4}] m, {:.1} x {:.1} cm, axis {:.1} deg, RGB {:.0} {:.0} {:.0}",
                item.centre.x,
                item.centre.y,
                item.length * 100.0,
                item.width * 100.0,
                item.axis.y.atan2(item.axis.x).to_degrees(),
                item.colour[0],
                item.colour[1],
                item.colour[2]
            ),
            Err(e) => e.to_string(),
        };
        let outline = found.as_ref().map(|(_, px)| px.clone()).unwrap_or_default();
        record(
            ctx,
            &frame,
            &Annotation {
                markers: &markers,
                lines: vec![line],
                outline: &outline,
                ..Annotation::default()
            },
        )
        .map_err(|e| e.to_string())?;
        let (item, _) = found.map_err(|e| e.to_string())?;
        let v3 = |v: nalgebra::Vector3<f64>| Value::Vector3([v.x, v.y, v.z]);
        Ok(Value::Map(BTreeMap::from([
            ("centre".to_string(), v3(item.centre)),
            ("axis".to_string(), v3(item.axis)),
            ("length".to_string(), Value::Float(item.length)),
            ("width".to_string(), Value::Float(item.width)),
            ("colour".to_string(), Value::Vector3(item.colour)),
        ])))
    }
}

impl<W: Camera> Action<W> for LocateItem {
    fn on_start(&mut self, ctx: &mut TickContext<'_, W>) -> Status {
        match self.find(ctx) {
            Ok(item) => match ctx.set_output("item", item) {
                Ok(()) => Status::Success,
                Err(e) => ctx.fail(e.to_string()),
            },
            Err(reason) => ctx.fail(reason),
        }
    }
}
