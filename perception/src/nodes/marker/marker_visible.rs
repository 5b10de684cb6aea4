//! `marker_visible`: is marker `id` in view.

use sous_engine::{
    Action, Capability, Category, NodeSpec, PortDecl, Status, TickContext, ValueType,
};

use super::marker_id;
use crate::annotate::Annotation;
use crate::camera::Camera;
use crate::error::VisionError;
use crate::markers::find_marker;
use crate::nodes::{capture, pipeline, record};
use crate::pipeline::VisionPipeline;

/// Condition: marker `id` is in view.
pub struct MarkerVisible {
    pipeline: VisionPipeline,
}

impl MarkerVisible {
    /// The node with its own [`VisionPipeline`]; fails when OpenCV cannot build the marker
    /// detector.
    pub fn new() -> Result<Self, VisionError> {
        Ok(MarkerVisible {
            pipeline: pipeline()?,
        })
    }

    /// What `marker_visible` is to the registry: name, category, ports (with units and defaults)
    /// and the camera it needs.
    pub fn spec() -> NodeSpec {
        NodeSpec::new(
            "marker_visible",
            Category::Condition,
            "Succeeds when ArUco marker `id` (DICT_4X4_50) is detected in a camera frame.",
        )
        .port(PortDecl::input("id", ValueType::Int, "marker id"))
        .needs(Capability::Camera)
    }
}

impl<W: Camera> Action<W> for MarkerVisible {
    fn on_start(&mut self, ctx: &mut TickContext<'_, W>) -> Status {
        let id = match marker_id(ctx) {
            Ok(id) => id,
            Err(e) => return ctx.fail(e),
        };
        let seen = capture(ctx).and_then(|frame| {
            let markers = self.pipeline.detect(&frame.image)?;
            let visible = find_marker(&markers, id).is_some();
            record(
                ctx,
                &frame,
                &Annotation {
                    markers: &markers,
                    lines: vec![format!("marker {id} visible: {visible}")],
                    ..Annotation::default()
                },
            )?;
            Ok(visible)
        });
        match seen {
            Ok(true) => Status::Success,
            Ok(false) => ctx.fail(format!("markers_not_found: marker {id} is not visible")),
            Err(e) => ctx.fail(e.to_string()),
        }
    }
}
