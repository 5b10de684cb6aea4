//! The dough nodes (`dough_within_tolerance`, `plan_stroke`, `dough_volume_fits`) and what the
//! first two share: the deviation map one writes and the other reads back, the stroke map, and
//! measuring the dough on a fresh frame.

use std::collections::BTreeMap;

use sous_engine::{TickContext, Value, ValueType};

use crate::annotate::Annotation;
use crate::camera::Camera;
use crate::deviation::DoughDeviation;
use crate::error::VisionError;
use crate::measure::{AxisExtent, DoughMeasurement};
use crate::nodes::{capture, record};
use crate::pipeline::VisionPipeline;
use crate::stroke::{DoughTarget, Stroke, StrokePlanner};

mod dough_volume_fits;
mod dough_within_tolerance;
mod plan_stroke;

pub use dough_volume_fits::DoughVolumeFits;
pub use dough_within_tolerance::DoughWithinTolerance;
pub use plan_stroke::PlanStroke;

const DEVIATION_DOC: &str = "map: target_diameter, diameter (equivalent, m), area (m²), \
circularity, shape_error (max |extent − target| / target over the axes), two_axis_error (same \
over world x and y, seed 003 Fig. 4), x and y (extent − target along world x and y, m), \
centroid [x, y, table z], axes (list of {angle, plus, minus, extent, deviation})";

fn f(v: f64) -> Value {
    Value::Float(v)
}

/// The deviation map written by `dough_within_tolerance` (documented in [`DEVIATION_DOC`]).
pub(crate) fn deviation_value(d: &DoughDeviation, m: &DoughMeasurement, table_z: f64) -> Value {
    let mut map = BTreeMap::new();
    map.insert("target_diameter".into(), f(d.target_diameter));
    map.insert("diameter".into(), f(d.equivalent_diameter));
    map.insert("area".into(), f(m.area));
    map.insert("circularity".into(), f(d.circularity));
    map.insert("shape_error".into(), f(d.shape_error));
    map.insert("two_axis_error".into(), f(d.two_axis_error));
    if let Some([x, y]) = m.two_axes() {
        map.insert("x".into(), f(x.extent() - d.target_diameter));
        map.insert("y".into(), f(y.extent() - d.target_diameter));
    }
    map.insert(
        "centroid".into(),
        Value::Vector3([d.centroid[0], d.centroid[1], table_z]),
    );
    let axes = d
        .axes
        .iter()
        .map(|(a, dev)| {
            let mut axis = BTreeMap::new();
            axis.insert("angle".into(), f(a.angle));
            axis.insert("plus".into(), f(a.plus));
            axis.insert("minus".into(), f(a.minus));
            axis.insert("extent".into(), f(a.extent()));
            axis.insert("deviation".into(), f(*dev));
            Value::Map(axis)
        })
        .collect();
    map.insert("axes".into(), Value::List(axes));
    Value::Map(map)
}

/// What `plan_stroke` needs back from a deviation map: the axes, the centroid (with the table
/// height as z) and the target diameter.
fn measurement_from(v: &BTreeMap<String, Value>) -> Result<(DoughMeasurement, f64, f64), String> {
    let num = |m: &BTreeMap<String, Value>, k: &str| {
        m.get(k)
            .and_then(Value::as_f64)
            .ok_or_else(|| format!("deviation has no number `{k}`"))
    };
    let centroid = match v.get("centroid").and_then(|c| c.coerce(ValueType::Vector3)) {
        Some(Value::Vector3(c)) => c,
        _ => return Err("deviation has no vector3 `centroid`".into()),
    };
    let Some(Value::List(items)) = v.get("axes") else {
        return Err("deviation has no list `axes`".into());
    };
    let mut axes = Vec::with_capacity(items.len());
    for item in items {
        let Value::Map(a) = item else {
            return Err("deviation `axes` holds something that is not a map".into());
        };
        axes.push(AxisExtent {
            angle: num(a, "angle")?,
            plus: num(a, "plus")?,
            minus: num(a, "minus")?,
        });
    }
    let m = DoughMeasurement {
        area: num(v, "area")?,
        equivalent_diameter: num(v, "diameter")?,
        centroid: [centroid[0], centroid[1]],
        perimeter: 0.0,
        circularity: num(v, "circularity")?,
        axes,
        outline: Vec::new(),
    };
    Ok((m, num(v, "target_diameter")?, centroid[2]))
}

fn stroke_value(s: &Stroke) -> Value {
    let mut map = BTreeMap::new();
    map.insert("start".into(), Value::Vector3(s.start));
    map.insert("end".into(), Value::Vector3(s.end));
    map.insert("direction".into(), f(s.direction));
    map.insert("length".into(), f(s.length));
    map.insert("deficit".into(), f(s.deficit));
    map.insert("gap".into(), f(s.gap));
    Value::Map(map)
}

/// Measures the dough on a fresh frame; saves frames when asked. The error is the reason.
fn measure_now<W: Camera>(
    ctx: &mut TickContext<'_, W>,
    pipeline: &VisionPipeline,
    target: f64,
    plan: Option<(&StrokePlanner, f64, &[Stroke])>,
) -> Result<(DoughDeviation, DoughMeasurement, Option<Stroke>), VisionError> {
    let frame = capture(ctx)?;
    let layout = ctx.world().workspace();
    let markers = pipeline.detect(&frame.image)?;
    let observed = pipeline.observe_dough(&frame.image, &markers, &layout);
    let outcome = observed.as_ref().map_err(Clone::clone).and_then(|obs| {
        let d = DoughDeviation::of(&obs.measurement, target).ok_or_else(|| {
            VisionError::InvalidInput(format!("target_diameter must be positive, got {target}"))
        })?;
        let stroke = match plan {
            Some((p, thickness, earlier)) => {
                let goal = DoughTarget {
                    diameter: target,
                    thickness,
                    centre: layout.centre,
                };
                Some(p.plan(&obs.measurement, &goal, layout.table_z, earlier)?)
            }
            None => None,
        };
        Ok((d, obs.measurement.clone(), stroke))
    });
    let mut lines = Vec::new();
    match &outcome {
        Ok((d, m, _)) => {
            lines.push(format!(
                "d_eq {:.1} mm  target {:.1} mm  shape error {:.1} %",
                m.equivalent_diameter * 1e3,
                target * 1e3,
                d.shape_error * 100.0
            ));
            lines.push(format!("circularity {:.3}", m.circularity));
        }
        Err(e) => lines.push(e.to_string()),
    }
    let stroke = outcome.as_ref().ok().and_then(|(_, _, s)| s.as_ref());
    if let Some(s) = stroke {
        lines.push(format!(
            "stroke {:.0} mm at {:.0} deg",
            s.length * 1e3,
            s.direction.to_degrees()
        ));
    }
    let annotation = Annotation {
        markers: &markers,
        dough: observed.as_ref().ok(),
        stroke,
        lines,
        ..Annotation::default()
    };
    record(ctx, &frame, &annotation)?;
    outcome
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::measure::AxisExtent;

    #[test]
    fn a_deviation_map_carries_what_planning_needs() {
        let m = DoughMeasurement {
            area: 0.03,
            equivalent_diameter: 0.195,
            centroid: [0.5, 0.01],
            perimeter: 0.62,
            circularity: 0.97,
            axes: vec![
                AxisExtent {
                    angle: 0.0,
                    plus: 0.1,
                    minus: 0.09,
                },
                AxisExtent {
                    angle: std::f64::consts::FRAC_PI_2,
                    plus: 0.1,
                    minus: 0.1,
                },
            ],
            outline: Vec::new(),
        };
        let d = DoughDeviation::of(&m, 0.24).unwrap();
        let Value::Map(map) = deviation_value(&d, &m, 0.02) else {
            panic!("not a map")
        };
        assert!((map["x"].as_f64().unwrap() + 0.05).abs() < 1e-12);
        assert!((map["y"].as_f64().unwrap() + 0.04).abs() < 1e-12);
        let (back, target, z) = measurement_from(&map).unwrap();
        assert_eq!((target, z), (0.24, 0.02));
        assert_eq!(back.axes, m.axes);
        let goal = DoughTarget {
            diameter: target,
            thickness: 0.003,
            centre: [0.5, 0.0],
        };
        let s = StrokePlanner::default().plan(&back, &goal, z, &[]).unwrap();
        // Shortest axis: x (0.19 of 0.24), toward its nearer end (−x, 0.09).
        assert!((s.direction.abs() - std::f64::consts::PI).abs() < 1e-9);
        let Value::Map(sv) = stroke_value(&s) else {
            panic!("not a map")
        };
        // From 10 mm beyond the +x edge (0.1 from the centroid).
        let Value::Vector3(start) = sv["start"] else {
            panic!("start is not a point")
        };
        let expected = [0.5 + 0.11, 0.01, 0.02 + s.gap];
        assert!(
            start
                .iter()
                .zip(expected)
                .all(|(a, b)| (a - b).abs() < 1e-12),
            "{start:?}"
        );
        assert_eq!(sv["gap"], Value::Float(s.gap));
        let mut broken = map.clone();
        broken.remove("axes");
        assert!(measurement_from(&broken).is_err());
    }
}
