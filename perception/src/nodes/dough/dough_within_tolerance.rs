//! `dough_within_tolerance`: measure the dough against the target circle.

use sous_engine::{
    Action, Capability, Category, NodeSpec, PortDecl, Status, TickContext, ValueType,
};

use super::{deviation_value, measure_now, DEVIATION_DOC};
use crate::camera::Camera;
use crate::error::VisionError;
use crate::nodes::pipeline;
use crate::pipeline::VisionPipeline;

/// Condition: the dough's shape error against the target circle is within tolerance.
pub struct DoughWithinTolerance {
    pipeline: VisionPipeline,
}

impl DoughWithinTolerance {
    /// The node with its own [`VisionPipeline`]; fails when OpenCV cannot build the marker
    /// detector.
    pub fn new() -> Result<Self, VisionError> {
        Ok(DoughWithinTolerance {
            pipeline: pipeline()?,
        })
    }

    /// What `dough_within_tolerance` is to the registry: name, category, ports (with units
    /// and defaults) and the camera it needs.
    pub fn spec() -> NodeSpec {
        NodeSpec::new(
            "dough_within_tolerance",
            Category::Condition,
            "Measures the dough on a camera frame; succeeds when its extent along every \
             measuring axis is within `tolerance` of `target_diameter`. Fails with \
             markers_not_found, occluded or no_dough when it cannot see, never guessing.",
        )
        .port(
            PortDecl::input(
                "target_diameter",
                ValueType::Float,
                "diameter of the desired circle, m",
            )
            .above(0.0),
        )
        .port(
            PortDecl::input(
                "tolerance",
                ValueType::Float,
                "largest relative shape error accepted (0.05 = 5 %)",
            )
            .default(0.05)
            .above(0.0),
        )
        .port(PortDecl::output("deviation", ValueType::Map, DEVIATION_DOC))
        .needs(Capability::Camera)
    }
}

impl<W: Camera> Action<W> for DoughWithinTolerance {
    fn on_start(&mut self, ctx: &mut TickContext<'_, W>) -> Status {
        let inputs = ctx
            .input::<f64>("target_diameter")
            .and_then(|t| Ok((t, ctx.input::<f64>("tolerance")?)));
        let (target, tolerance) = match inputs {
            Ok(v) => v,
            Err(e) => return ctx.fail(e.to_string()),
        };
        match measure_now(ctx, &self.pipeline, target, None) {
            Ok((d, m, _)) => {
                let table_z = ctx.world().workspace().table_z;
                if let Err(e) = ctx.set_output("deviation", deviation_value(&d, &m, table_z)) {
                    return ctx.fail(e.to_string());
                }
                if d.within(tolerance) {
                    Status::Success
                } else {
                    ctx.fail(format!(
                        "out_of_tolerance: shape error {:.2} % > {:.2} %",
                        d.shape_error * 100.0,
                        tolerance * 100.0
                    ))
                }
            }
            Err(e) => ctx.fail(e.to_string()),
        }
    }
}
