//! `plan_stroke`: the next rolling stroke from the `dough_within_tolerance` measurement, or
//! from a fresh frame.

use std::collections::BTreeMap;

use sous_engine::{
    Action, Capability, Category, NodeSpec, PortDecl, Status, TickContext, Value, ValueType,
};

use super::{measure_now, measurement_from, stroke_value};
use crate::camera::Camera;
use crate::error::VisionError;
use crate::nodes::pipeline;
use crate::pipeline::VisionPipeline;
use crate::stroke::{DoughTarget, Stroke, StrokePlanner};

/// Action: plans the next rolling stroke toward the dough's largest deficit.
pub struct PlanStroke {
    pipeline: VisionPipeline,
    planner: StrokePlanner,
    /// The strokes planned so far: the gap each side was last rolled to.
    planned: Vec<Stroke>,
}

impl PlanStroke {
    /// The node with its own [`VisionPipeline`]; fails when OpenCV cannot build the marker
    /// detector.
    pub fn new() -> Result<Self, VisionError> {
        Ok(PlanStroke {
            pipeline: pipeline()?,
            planner: StrokePlanner::default(),
            planned: Vec::new(),
        })
    }

    /// What `plan_stroke` is to the registry: name, category, ports (with units and defaults)
    /// and the camera it needs.
    pub fn spec() -> NodeSpec {
        NodeSpec::new(
            "plan_stroke",
            Category::Action,
            "Plans the next rolling stroke: across the dough through its centroid along the \
             shortest axis a stroke can lengthen without carrying another axis further from \
             the target than the worst one is, toward its end further inside the target \
             circle (centred on the workspace), from beyond one edge to beyond the other; where \
             every such stroke would carry a lobe out, a local stroke set down on the dough \
             3–5 cm inside one end of a short axis and rolled off it. Its points are at the \
             gap the pin's underside should roll at (from the area seen, the target's volume \
             and earlier strokes the same way). Fails `no_deficit` when no stroke would help. \
             Uses `deviation` when given, else measures a fresh frame.",
        )
        .port(
            PortDecl::input(
                "deviation",
                ValueType::Map,
                "a deviation map from dough_within_tolerance",
            )
            .optional(),
        )
        .port(
            PortDecl::input(
                "target_diameter",
                ValueType::Float,
                "diameter of the desired circle, m (when measuring a fresh frame)",
            )
            .optional(),
        )
        .port(
            PortDecl::input(
                "target_thickness",
                ValueType::Float,
                "thickness of the desired circle, m (seed 003: 3 mm)",
            )
            .default(0.003),
        )
        .port(
            PortDecl::input(
                "closing",
                ValueType::Float,
                "fraction of the deficit one stroke aims to close (0…1]: lower overshoots less, \
                 takes more strokes",
            )
            .default(StrokePlanner::default().closing),
        )
        .port(PortDecl::output(
            "stroke",
            ValueType::Map,
            "map: start and end ([x, y, z], m, at the table + gap), direction (yaw, rad), \
             length (m), deficit (m), gap (m: the pin's underside above the table)",
        ))
        .needs(Capability::Camera)
    }

    /// The target thickness and the planner with this tick's `closing`.
    fn settings<W>(&self, ctx: &TickContext<'_, W>) -> Result<(f64, StrokePlanner), String> {
        let thickness: f64 = ctx.input("target_thickness").map_err(|e| e.to_string())?;
        let closing: f64 = ctx.input("closing").map_err(|e| e.to_string())?;
        if !(closing > 0.0 && closing <= 1.0) {
            return Err(format!("invalid_input: closing {closing} outside (0, 1]"));
        }
        Ok((
            thickness,
            StrokePlanner {
                closing,
                ..self.planner
            },
        ))
    }

    fn stroke<W: Camera>(&self, ctx: &mut TickContext<'_, W>) -> Result<Stroke, String> {
        let earlier = &self.planned[..];
        let deviation = ctx
            .input_opt::<BTreeMap<String, Value>>("deviation")
            .map_err(|e| e.to_string())?;
        if let Some(map) = deviation {
            let (thickness, planner) = self.settings(ctx)?;
            let (m, diameter, table_z) = measurement_from(&map)?;
            let goal = DoughTarget {
                diameter,
                thickness,
                centre: ctx.world().workspace().centre,
            };
            return planner
                .plan(&m, &goal, table_z, earlier)
                .map_err(|e| e.to_string());
        }
        let target = ctx
            .input_opt::<f64>("target_diameter")
            .map_err(|e| e.to_string())?
            .ok_or("plan_stroke needs `deviation` or `target_diameter`")?;
        let (thickness, planner) = self.settings(ctx)?;
        match measure_now(
            ctx,
            &self.pipeline,
            target,
            Some((&planner, thickness, earlier)),
        ) {
            Ok((_, _, Some(stroke))) => Ok(stroke),
            Ok((_, _, None)) => Err("no stroke planned".into()),
            Err(e) => Err(e.to_string()),
        }
    }
}

impl<W: Camera> Action<W> for PlanStroke {
    fn on_start(&mut self, ctx: &mut TickContext<'_, W>) -> Status {
        match self.stroke(ctx) {
            Ok(s) => match ctx.set_output("stroke", stroke_value(&s)) {
                Ok(()) => {
                    self.planned.push(s);
                    Status::Success
                }
                Err(e) => ctx.fail(e.to_string()),
            },
            Err(reason) => ctx.fail(reason),
        }
    }
}
