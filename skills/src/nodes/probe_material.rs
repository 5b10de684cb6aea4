//! `probe_material`: press the tool into the material by a set depth after contact and read
//! its stiffness (force/indentation slope) and hardness (force at depth; seed 000's w is the
//! force at 5 mm with a 1 cm disc); given the width of edge in contact, name the material it
//! feels most like (seed 001 §5.3.3) and write that material's slicing parameters.

use sous_engine::{
    Action, Capability, Category, NodeSpec, PortDecl, Status, TickContext, ValueType,
};

use super::reach_until_contact::{guarded_config, start_guarded};
use super::{invalid, or_fail, poll_motion};
use crate::generators::{GuardedMoveConfig, ProbeReading};
use crate::materials::{Slicing, SlicingTable};
use crate::probe_reference::{is_grey_levels, ProbeReferences, SHIPPED};
use crate::robot::Robot;

/// What `probe_material` is to the registry: name, category, ports (with units and defaults)
/// and the robot it needs.
pub fn spec() -> NodeSpec {
    NodeSpec::new("probe_material", Category::Action, "Moves down to contact, presses `depth` further and writes the stiffness (N/m) and hardness (force at depth, N).")
        .port(PortDecl::input("depth", ValueType::Float, "indentation after contact, m (seed 000: 5 mm)").default(0.005).above(0.0))
        .port(PortDecl::input("speed", ValueType::Float, "m/s").default(0.005).above(0.0))
        .port(PortDecl::input("threshold", ValueType::Float, "contact force, N").default(0.5).above(0.0))
        .port(PortDecl::input("max_distance", ValueType::Float, "m").default(0.2))
        .port(PortDecl::output("stiffness", ValueType::Float, "force/indentation slope, N/m"))
        .port(PortDecl::output("hardness", ValueType::Float, "force at `depth`, N"))
        .port(PortDecl::input("width", ValueType::Float, "length of edge in contact, m (the item's width under a knife): needed to classify").optional())
        .port(PortDecl::input("colour", ValueType::Vector3, "the item's colour as the camera saw it, RGB grey levels 0–255 (`locate_item`'s item.colour): with the references' colours, a press names a material of that colour likelier").optional())
        .port(PortDecl::input("references", ValueType::String, "YAML file of reference presses (default: the shipped trees/materials/probe_reference.yaml)").optional())
        .port(PortDecl::output("material", ValueType::String, "the material (a reference's food) the press feels most like").optional())
        .port(PortDecl::output("amplitude", ValueType::Float, "that material's slicing amplitude, m (seed 001 Table 6.1; for a food the table lacks, the nearest food it can slice)").optional())
        .port(PortDecl::output("height", ValueType::Float, "that material's slicing height, m (as `amplitude`)").optional())
        .port(PortDecl::output("reference_hardness", ValueType::Float, "that material's reference hardness w, N (seed 000: a 1 cm disc pressed 5 mm), from the references: the firmness `lookup_policy` reads").optional())
        .needs(Capability::Robot)
}

/// Action `probe_material`: a guarded move down to contact and `depth` further; writes the
/// stiffness (N/m) and hardness (force at depth, N) and, when `width` is given, the material
/// the press feels most like with its slicing parameters (seed 001 Table 6.1).
#[derive(Default)]
pub struct ProbeMaterial {
    reading: ProbeReading,
}

/// Names the material when the tree gives the width in contact, and writes its slicing
/// parameters; a material the table marks as not sliceable fails with that reason.
fn classify<W>(ctx: &mut TickContext<'_, W>, stiffness: f64, hardness: f64) -> Result<(), String> {
    let Some(width) = ctx.input_opt::<f64>("width").map_err(invalid)? else {
        return Ok(());
    };
    let refs = match ctx.input_opt::<String>("references").map_err(invalid)? {
        Some(path) => {
            let text = std::fs::read_to_string(&path)
                .map_err(|e| format!("invalid_input: references `{path}`: {e}"))?;
            ProbeReferences::from_yaml(&text, &path)
        }
        None => ProbeReferences::from_yaml(SHIPPED, "trees/materials/probe_reference.yaml"),
    }
    .map_err(|e| format!("invalid_input: {e}"))?;
    let depth: f64 = ctx.input("depth").map_err(invalid)?;
    let speed: f64 = ctx.input("speed").map_err(invalid)?;
    let threshold: f64 = ctx.input("threshold").map_err(invalid)?;
    if (depth - refs.depth).abs() > 1e-9
        || (speed - refs.speed).abs() > 1e-9
        || (threshold - refs.threshold).abs() > 1e-9
    {
        return Err(format!(
            "invalid_input: the references were pressed {} mm deep at {} mm/s from a {} N contact; this press is {} mm at {} mm/s from {} N",
            refs.depth * 1e3,
            refs.speed * 1e3,
            refs.threshold,
            depth * 1e3,
            speed * 1e3,
            threshold
        ));
    }
    // A reading that is not positive is a sensing fault, not a setting: another press may
    // read well (a frozen lemon's skin can give way within the press and leave a falling
    // force).
    if !(stiffness > 0.0 && hardness > 0.0 && width > 0.0 && width.is_finite()) {
        return Err(format!(
            "no_reading: a press of {stiffness:.0} N/m and {hardness:.2} N over {:.1} mm of edge cannot be classified (each must be positive)",
            width * 1e3
        ));
    }
    let colour = ctx.input_opt::<[f64; 3]>("colour").map_err(invalid)?;
    if let Some(c) = colour.filter(|&c| !is_grey_levels(c)) {
        return Err(format!(
            "invalid_input: colour {c:?} must be three grey levels in [0, 255]"
        ));
    }
    // The material is the nearest reference of any food (they are measured for every
    // catalogue food); the table gives its slicing parameters, or says it cannot be sliced.
    // A food the table lacks (seed 001 had no fresh carrot, no pear) is cut as the nearest
    // food the table can slice: nearest among the table's foods alone, a carrot came out as
    // a spaghetti squash and was refused.
    let table = SlicingTable::embedded();
    let (found, _) = refs
        .classify(stiffness, hardness, width, colour, |_| true)
        .ok_or_else(|| "invalid_input: the references hold no material".to_string())?;
    let material = found.material.clone();
    let sliced_as = if table.get(&material).is_some() {
        material.clone()
    } else {
        let sliceable = |m: &str| {
            table
                .get(m)
                .is_some_and(|e| matches!(e.slicing, Slicing::Parameters { .. }))
        };
        refs.classify(stiffness, hardness, width, colour, sliceable)
            .ok_or_else(|| {
                "invalid_input: none of the references is a material the slicing table can slice"
                    .to_string()
            })?
            .0
            .material
            .clone()
    };
    let reference_w = found.reference_hardness_w;
    ctx.set_output("material", material.clone())
        .map_err(invalid)?;
    // A user's table may lack w: the key stays unwritten, and a node reading it reports so.
    if let Some(w) = reference_w {
        ctx.set_output("reference_hardness", w).map_err(invalid)?;
    }
    let (amplitude, height) = table.parameters(&sliced_as).map_err(|e| e.to_string())?;
    ctx.set_output("amplitude", amplitude).map_err(invalid)?;
    ctx.set_output("height", height).map_err(invalid)?;
    Ok(())
}

impl<W: Robot> Action<W> for ProbeMaterial {
    fn on_start(&mut self, ctx: &mut TickContext<'_, W>) -> Status {
        or_fail(ctx, |ctx| {
            let depth: f64 = ctx.input("depth").map_err(invalid)?;
            if !(depth > 0.0 && depth < 0.05) {
                return Err(format!("invalid_input: depth {depth} m outside (0, 0.05)"));
            }
            let config = GuardedMoveConfig {
                indentation: depth,
                ..guarded_config(ctx)?
            };
            start_guarded(ctx, config, &mut self.reading, "probe_material")
        })
    }

    fn on_running(&mut self, ctx: &mut TickContext<'_, W>) -> Status {
        let status = poll_motion(ctx);
        if status != Status::Success {
            return status;
        }
        let r = self.reading.get();
        let (Some(k), Some(w)) = (r.stiffness, r.hardness) else {
            return ctx.fail("no_contact: the probe read no indentation");
        };
        let written = ctx
            .set_output("stiffness", k)
            .and_then(|_| ctx.set_output("hardness", w));
        if let Err(e) = written {
            return ctx.fail(invalid(e));
        }
        match classify(ctx, k, w) {
            Ok(()) => Status::Success,
            Err(reason) => ctx.fail(reason),
        }
    }

    fn on_halted(&mut self, ctx: &mut TickContext<'_, W>) {
        ctx.world().withdraw();
    }
}
