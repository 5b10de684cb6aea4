//! `plan_slices`: where the knife goes down to cut an item into N slices of a thickness: a
//! first cut that trims the item's end (the heel, as a cook squares an item before slicing),
//! then one cut per slice, each with the blade across the item's axis.

use std::collections::BTreeMap;

use nalgebra::{UnitQuaternion, Vector3};
use sous_engine::{
    Action, Category, NodeSpec, PortDecl, Pose, Status, TickContext, Value, ValueType,
};

use super::{invalid, isometry, or_fail};
use crate::dmp::model::quaternion_array;

/// Room kept above an item when the knife moves over it, m.
const CLEARANCE_MARGIN: f64 = 0.02;

/// Room kept beyond the last cut so the last slice is a whole one, not the item's rounded
/// far end, m.
const FAR_END_MARGIN: f64 = 0.005;

/// What `plan_slices` is to the registry: name, category, ports (with units and defaults).
pub fn spec() -> NodeSpec {
    NodeSpec::new("plan_slices", Category::Action, "Plans the cuts that slice `item` (from locate_item) into `slices` slices of `thickness`: a first cut `heel` from the item's end, then one cut every `thickness`. Writes `cuts`, a list of knife poses (edge centre on the item's axis, blade across it, `down` turned about world z), and `count`, the number of cuts. Fails with slices_do_not_fit when the item is too short.")
        .port(PortDecl::input("item", ValueType::Map, "the item: { centre: [x, y, z], axis: [x, y, 0], length } (world, m)"))
        .port(PortDecl::input("slices", ValueType::Int, "number of slices"))
        .port(PortDecl::input("thickness", ValueType::Float, "slice thickness, m"))
        .port(PortDecl::input("heel", ValueType::Float, "distance of the first (trimming) cut from the item's end, m (default: one thickness)").optional())
        .port(PortDecl::input("down", ValueType::Pose, "the tool pointing down with its blade along world x (only the orientation is used)").default(Pose {
            position: [0.0; 3],
            orientation: [0.0, 1.0, 0.0, 0.0],
        }))
        .port(PortDecl::input("frame", ValueType::Pose, "when given, `cuts` and `probe` are written in this frame (e.g. the board marker's pose), for `to_world` to follow the board").optional())
        .port(PortDecl::output("cuts", ValueType::List, "knife poses, in cutting order"))
        .port(PortDecl::output("count", ValueType::Int, "number of cuts (slices + 1)"))
        .port(PortDecl::output("probe", ValueType::Pose, "where a press can judge the material: as near the item's middle (where a round item is widest, as the reference presses were made) as keeping half a slice's thickness from every cut allows").optional())
        .port(PortDecl::output("clearance", ValueType::Float, "height above the board that clears the item, m: its width plus 2 cm (a camera from above sees no height; a food lies on a broad face, so it is no taller than it is wide)").optional())
}

/// The item's centre, unit axis and length, from `locate_item`'s map.
fn item_geometry(item: &Value) -> Result<(Vector3<f64>, Vector3<f64>, f64), String> {
    let field = |name: &str| {
        item.field(name)
            .ok_or_else(|| format!("invalid_input: `item` has no `{name}`"))
    };
    let v3 = |name: &str| -> Result<Vector3<f64>, String> {
        match field(name)?.coerce(ValueType::Vector3) {
            Some(Value::Vector3(v)) => Ok(Vector3::from(v)),
            _ => Err(format!(
                "invalid_input: `item.{name}` is not a point [x, y, z]"
            )),
        }
    };
    let centre = v3("centre")?;
    let axis = v3("axis")?;
    let length = field("length")?
        .as_f64()
        .ok_or("invalid_input: `item.length` is not a number")?;
    let flat = Vector3::new(axis.x, axis.y, 0.0);
    if !(flat.norm() > 1e-6
        && length.is_finite()
        && length > 0.0
        && centre.iter().all(|c| c.is_finite()))
    {
        return Err(format!(
            "invalid_input: `item` needs a horizontal axis and a positive length, got axis {axis:?}, length {length}"
        ));
    }
    Ok((centre, flat.normalize(), length))
}

/// The blade's yaw about world z for a cut across `axis`, in (−90°, 90°]: the edge is a line,
/// so of the two turns that lay it across the item the one nearer the demonstrated blade
/// (along world x) keeps the wrist away from its limits.
pub fn blade_yaw(axis: &Vector3<f64>) -> f64 {
    let mut yaw = axis.y.atan2(axis.x) + std::f64::consts::FRAC_PI_2;
    while yaw > std::f64::consts::FRAC_PI_2 {
        yaw -= std::f64::consts::PI;
    }
    while yaw <= -std::f64::consts::FRAC_PI_2 {
        yaw += std::f64::consts::PI;
    }
    yaw
}

/// Action `plan_slices`: plans the knife poses that cut `item` into `slices` slices of
/// `thickness` (m); needs no robot.
#[derive(Default)]
pub struct PlanSlices;

impl PlanSlices {
    fn plan<W>(ctx: &mut TickContext<'_, W>) -> Result<Status, String> {
        let item: Value = ctx.input("item").map_err(invalid)?;
        let (centre, axis, length) = item_geometry(&item)?;
        let slices: i64 = ctx.input("slices").map_err(invalid)?;
        let thickness: f64 = ctx.input("thickness").map_err(invalid)?;
        let heel = ctx
            .input_opt::<f64>("heel")
            .map_err(invalid)?
            .unwrap_or(thickness);
        if !(1..=1000).contains(&slices) {
            return Err(format!(
                "invalid_input: slices must be in [1, 1000], got {slices}"
            ));
        }
        if !(thickness > 0.0 && thickness < 1.0 && (0.0..1.0).contains(&heel)) {
            return Err(format!(
                "invalid_input: thickness {thickness} m must be in (0, 1) and heel {heel} m in [0, 1)"
            ));
        }
        let needed = heel + slices as f64 * thickness + FAR_END_MARGIN;
        if needed > length {
            return Err(format!(
                "slices_do_not_fit: {slices} slices of {:.1} mm after a {:.1} mm heel need {:.1} mm, the item is {:.1} mm long",
                thickness * 1e3,
                heel * 1e3,
                needed * 1e3,
                length * 1e3
            ));
        }
        let down = isometry(&ctx.input::<Pose>("down").map_err(invalid)?).rotation;
        let turn = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), blade_yaw(&axis));
        let into = match ctx.input_opt::<Pose>("frame").map_err(invalid)? {
            Some(f) => isometry(&f).inverse(),
            None => nalgebra::Isometry3::identity(),
        };
        let in_frame = |p: Vector3<f64>| -> Pose {
            let world =
                nalgebra::Isometry3::from_parts(nalgebra::Translation3::from(p), turn * down);
            let local = into * world;
            let q = local.translation.vector;
            Pose {
                position: [q.x, q.y, q.z],
                orientation: quaternion_array(&local.rotation),
            }
        };
        let end = centre - axis * (length / 2.0);
        let cuts: Vec<Value> = (0..=slices)
            .map(|k| Value::Pose(in_frame(end + axis * (heel + k as f64 * thickness))))
            .collect();
        let count = cuts.len() as i64;
        let probe_at = probe_offset(length, heel, thickness, slices);
        let probe = in_frame(end + axis * probe_at);
        ctx.set_output("cuts", Value::List(cuts)).map_err(invalid)?;
        ctx.set_output("count", count).map_err(invalid)?;
        ctx.set_output("probe", probe).map_err(invalid)?;
        // Assumption: no taller than wide (a stable rest on the board); no width, no better
        // bound than the length.
        let width = item
            .field("width")
            .and_then(|w| w.as_f64())
            .filter(|w| w.is_finite() && *w > 0.0)
            .unwrap_or(length);
        ctx.set_output("clearance", width.min(length) + CLEARANCE_MARGIN)
            .map_err(invalid)?;
        Ok(Status::Success)
    }
}

impl<W> Action<W> for PlanSlices {
    fn on_start(&mut self, ctx: &mut TickContext<'_, W>) -> Status {
        or_fail(ctx, Self::plan)
    }
}

/// Where along the item (m from the end the heel is cut off) the material press goes: as
/// near the middle as half a slice's thickness from every cut allows. The middle, because a
/// round item is widest there and the reference presses were made there
/// (`sous materials calibrate`); a press near a round item's end meets a shorter, more curved
/// edge contact and felt another food (a kiwi's end pressed like a banana, a pear's like a
/// potato). The press stays elastic (0.8 mm), so a slice it lands in keeps no mark.
fn probe_offset(length: f64, heel: f64, thickness: f64, slices: i64) -> f64 {
    let mid = length / 2.0;
    let cuts = (0..=slices).map(|k| heel + k as f64 * thickness);
    // The gap between cuts (or a cut and an end) that holds the middle.
    let (mut lo, mut hi) = (0.0, length);
    for c in cuts {
        if c <= mid {
            lo = c;
        } else {
            hi = hi.min(c);
        }
    }
    let margin = (thickness / 2.0).min((hi - lo) / 2.0);
    mid.clamp(lo + margin, hi - margin)
}

/// `locate_item`'s map for an item at `centre` along `axis` (tests and examples).
pub fn item_value(centre: [f64; 3], axis: [f64; 3], length: f64, width: f64) -> Value {
    Value::Map(BTreeMap::from([
        ("centre".to_string(), Value::Vector3(centre)),
        ("axis".to_string(), Value::Vector3(axis)),
        ("length".to_string(), Value::Float(length)),
        ("width".to_string(), Value::Float(width)),
    ]))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_blade_lies_across_the_item_within_a_quarter_turn_of_x() {
        let deg = |v: [f64; 3]| blade_yaw(&Vector3::from(v)).to_degrees();
        assert!((deg([1.0, 0.0, 0.0]) - 90.0).abs() < 1e-9);
        assert!((deg([0.0, 1.0, 0.0]) - 0.0).abs() < 1e-9);
        assert!((deg([1.0, 1.0, 0.0]) + 45.0).abs() < 1e-9);
        assert!((deg([-1.0, 0.2, 0.0]) - (0.2f64.atan2(-1.0).to_degrees() - 90.0)).abs() < 1e-9);
    }

    #[test]
    fn item_geometry_reads_the_located_item_and_refuses_nonsense() {
        let (c, a, l) =
            item_geometry(&item_value([0.5, 0.0, 0.04], [0.0, 2.0, 0.0], 0.2, 0.04)).unwrap();
        assert_eq!((c, a, l), (Vector3::new(0.5, 0.0, 0.04), Vector3::y(), 0.2));
        assert!(
            item_geometry(&item_value([0.5, 0.0, 0.04], [0.0, 0.0, 1.0], 0.2, 0.04))
                .unwrap_err()
                .starts_with("invalid_input")
        );
        assert!(item_geometry(&Value::Map(BTreeMap::new()))
            .unwrap_err()
            .contains("`centre`"));
    }

    #[test]
    fn the_press_goes_to_the_middle_or_the_middle_of_the_slice_there() {
        let near = |a: f64, b: f64| (a - b).abs() < 1e-12;
        // A cucumber: five 1 cm slices after a 1 cm heel leave its middle uncut.
        assert!(near(probe_offset(0.2, 0.01, 0.01, 5), 0.1));
        // A kiwi: its middle (35 mm) is a cut line; the press moves into the slice beyond.
        assert!(near(probe_offset(0.07, 0.005, 0.01, 5), 0.04));
        // Its middle inside a slice (cuts at 5, 15, 25, 35 mm of a 60 mm item): that slice's.
        assert!(near(probe_offset(0.06, 0.005, 0.01, 3), 0.03));
        // Just past the last cut: half a slice beyond it.
        assert!(near(probe_offset(0.12, 0.005, 0.01, 5), 0.06));
        assert!(near(probe_offset(0.11, 0.005, 0.01, 5), 0.06));
    }
}
