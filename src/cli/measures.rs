//! The measures a tree's `report:` can name, computed at the end of a run from the simulated
//! world's ground truth (dough sheet, food on the board), the telemetry and the events the run
//! counted; each becomes report metrics with the criterion the tree states. Nothing here
//! knows a mission: a measure reads what the scene holds, and fails clearly when it holds none.

use std::collections::BTreeMap;

use sous_engine::yaml::report::MetricDef;
use sous_engine::{Blackboard, ParamValue, Value, ValueType};
use sous_report::telemetry::tool_work;
use sous_report::{Criterion, Metric, MetricValue, TelemetrySample, Unit};
use sous_sim::dough::DoughSheet;
use sous_sim::Cell;

use super::dough_truth;
use super::food_truth::{self, SliceTruth};

/// Every measure with what it reports and the parameters it takes.
pub const MEASURES: [(&str, &str); 17] = [
    (
        "dough.shape_error",
        "largest axis deviation from `target_diameter` (ratio)",
    ),
    (
        "dough.diameter",
        "equivalent diameter of the sheet, m (`target_diameter` needed)",
    ),
    ("dough.thickness_mean", "mean thickness inside the sheet, m"),
    (
        "dough.probe_error",
        "a probe's `reading` minus the sheet's thickness at the `point` it touched (as the sheet was at the first event `before`, else at the end), m",
    ),
    (
        "value",
        "a number the tree wrote (`value: $key`), in `unit` (m, ratio, n, s, j or count; default m)",
    ),
    (
        "dough.thickness_std",
        "thickness spread inside the sheet, m",
    ),
    (
        "dough.volume_drift",
        "relative volume change since the start",
    ),
    (
        "events.count",
        "how often the event `label` of `report.events` happened",
    ),
    (
        "arm.max_force",
        "largest contact force seen, N (criterion: the scene's limit unless `max`)",
    ),
    ("arm.energy", "work the tool did on the world, ∫F·v dt, J"),
    (
        "time.running",
        "simulation time nodes of `kind` were running, s",
    ),
    (
        "slices.requested",
        "the number of slices asked for (`slices`)",
    ),
    (
        "slices.cut",
        "slices separated from the item (criterion: at least `slices` unless `min`)",
    ),
    (
        "slices.thickness_error",
        "largest |thickness − `target`| over the slices cut, m",
    ),
    (
        "slices.thickness_mean",
        "mean thickness of the slices cut, m",
    ),
    ("slices.thickness_std", "spread of the slice thicknesses, m"),
    ("slices.heel", "thickness of the trimmed end, m"),
];

/// What the run leaves for its measures.
pub struct RunRecord<'a> {
    pub cell: &'a Cell,
    pub blackboard: &'a Blackboard,
    pub samples: &'a [TelemetrySample],
    pub max_force_n: f64,
    /// Dough volume at the start, m³.
    pub initial_volume: Option<f64>,
    /// Times of each event label.
    pub events: &'a BTreeMap<String, Vec<f64>>,
    /// The dough as it was at the first event of each label.
    pub first_dough: &'a BTreeMap<String, DoughSheet>,
    /// Seconds each node kind was the active node's kind, summed per tick.
    pub running: &'a BTreeMap<String, f64>,
}

/// Refuses a report naming a measure that does not exist, before the run starts.
pub fn check(def: &MetricDef) -> Result<(), String> {
    if MEASURES.iter().any(|(m, _)| *m == def.measure) {
        return Ok(());
    }
    let names: Vec<&str> = MEASURES.iter().map(|(m, _)| *m).collect();
    let close = names
        .iter()
        .map(|n| (strsim::levenshtein(n, &def.measure), *n))
        .min()
        .filter(|(d, _)| *d <= 4);
    Err(match close {
        Some((_, n)) => format!("unknown measure `{}`; did you mean `{n}`?", def.measure),
        None => format!(
            "unknown measure `{}`; the measures are {}",
            def.measure,
            names.join(", ")
        ),
    })
}

/// Whether the metric is a check: it states a criterion, or its measure has a default one
/// (`evaluate`'s: the scene's force limit, the slices asked for).
pub fn is_check(def: &MetricDef) -> bool {
    let has = |k: &str| def.params.contains_key(k);
    match def.measure.as_str() {
        "arm.max_force" => true,
        "slices.cut" if has("slices") => true,
        _ => ["max", "min", "abs_max", "target"].into_iter().any(has),
    }
}

/// A parameter's value at the end of the run, a `$ref` resolved from the blackboard.
pub(super) fn param(
    def: &MetricDef,
    board: &Blackboard,
    name: &str,
) -> Result<Option<Value>, String> {
    let Some(p) = def.params.get(name) else {
        return Ok(None);
    };
    match &p.value {
        ParamValue::Literal(v) => Ok(Some(v.clone())),
        ParamValue::Ref { key, fields } => {
            let mut v = board
                .get(key)
                .cloned()
                .ok_or_else(|| format!("`{name}: ${key}`: the blackboard has no `{key}`"))?;
            for f in fields {
                v = v
                    .field(f)
                    .ok_or_else(|| format!("`{name}`: `{key}` has no field `{f}`"))?;
            }
            Ok(Some(v))
        }
    }
}

fn number(def: &MetricDef, board: &Blackboard, name: &str) -> Result<Option<f64>, String> {
    match param(def, board, name)? {
        None => Ok(None),
        Some(v) => v
            .as_f64()
            .map(Some)
            .ok_or_else(|| format!("`{name}` of `{}` must be a number, got {v}", def.measure)),
    }
}

fn required(def: &MetricDef, board: &Blackboard, name: &str) -> Result<f64, String> {
    number(def, board, name)?.ok_or_else(|| format!("`{}` needs `{name}`", def.measure))
}

fn text(def: &MetricDef, board: &Blackboard, name: &str) -> Result<Option<String>, String> {
    match param(def, board, name)? {
        None => Ok(None),
        Some(Value::String(s)) => Ok(Some(s)),
        Some(v) => Err(format!(
            "`{name}` of `{}` must be a string, got {v}",
            def.measure
        )),
    }
}

/// The criterion the metric's parameters state.
fn criterion(def: &MetricDef, board: &Blackboard) -> Result<Option<Criterion>, String> {
    let get = |n| number(def, board, n);
    let c = match (get("max")?, get("min")?, get("abs_max")?, get("target")?) {
        (Some(b), None, None, None) => Criterion::AtMost(b),
        (None, Some(b), None, None) => Criterion::AtLeast(b),
        (None, None, Some(b), None) => Criterion::AbsAtMost(b),
        (None, None, None, Some(target)) => {
            let tolerance = match (get("tolerance")?, get("relative_tolerance")?) {
                (Some(t), None) => t,
                (None, Some(r)) => r * target.abs(),
                _ => {
                    return Err(format!(
                        "`{}`: `target` needs one of `tolerance` or `relative_tolerance`",
                        def.measure
                    ))
                }
            };
            Criterion::Within { target, tolerance }
        }
        (None, None, None, None) => return Ok(None),
        _ => {
            return Err(format!(
                "`{}`: give one criterion: `max`, `min`, `abs_max` or `target` with a tolerance",
                def.measure
            ))
        }
    };
    Ok(Some(c))
}

/// The metric the definition asks for, with its criterion; `Err` says why it cannot be had
/// (the report then shows the metric as failed, with the reason).
pub fn evaluate(def: &MetricDef, run: &RunRecord<'_>) -> Result<Metric, String> {
    let board = run.blackboard;
    let stated = criterion(def, board)?;
    let f = MetricValue::Float;
    let dough = || {
        run.cell
            .dough()
            .ok_or_else(|| format!("`{}`: the scene has no dough", def.measure))
    };
    let dough_truth = |target: f64| -> Result<dough_truth::DoughTruth, String> {
        Ok(dough_truth::measure(dough()?, target, run.initial_volume))
    };
    let slices = || -> Result<SliceTruth, String> {
        let food = run
            .cell
            .food()
            .ok_or_else(|| format!("`{}`: the scene has no food items", def.measure))?;
        Ok(food_truth::slices(food))
    };
    let (key, label, unit, value, default) = match def.measure.as_str() {
        "dough.shape_error" => {
            let t = dough_truth(required(def, board, "target_diameter")?)?;
            (
                "shape_error",
                "shape error",
                Unit::Ratio,
                f(t.shape_error),
                None,
            )
        }
        "dough.diameter" => {
            let t = dough_truth(required(def, board, "target_diameter")?)?;
            ("diameter_m", "diameter", Unit::Metre, f(t.diameter_m), None)
        }
        "dough.thickness_mean" => {
            let t = dough_truth(f64::NAN)?;
            (
                "thickness_mean_m",
                "thickness, mean",
                Unit::Metre,
                f(t.thickness_mean_m),
                None,
            )
        }
        "dough.thickness_std" => {
            let t = dough_truth(f64::NAN)?;
            (
                "thickness_std_m",
                "thickness, std. dev.",
                Unit::Metre,
                f(t.thickness_std_m),
                None,
            )
        }
        "dough.volume_drift" => {
            let t = dough_truth(f64::NAN)?;
            (
                "volume_drift",
                "volume drift",
                Unit::Ratio,
                f(t.volume_drift),
                None,
            )
        }
        "dough.probe_error" => {
            let reading = required(def, board, "reading")?;
            let point = param(def, board, "point")?
                .and_then(|v| v.coerce(ValueType::Vector3))
                .and_then(|v| match v {
                    Value::Vector3(p) => Some(p),
                    _ => None,
                })
                .ok_or("`dough.probe_error` needs `point`: [x, y, z] (m, world), where the probe touched")?;
            let key = text(def, board, "key")?.unwrap_or_else(|| "probe_error_m".into());
            if !(reading.is_finite() && point.iter().all(|c| c.is_finite())) {
                return Err(format!("`{key}`: the probe wrote no reading (did it run?)"));
            }
            // A probe dents the dough it reads: the truth is the sheet before any probe.
            let sheet = match text(def, board, "before")? {
                None => dough()?,
                Some(label) => run.first_dough.get(&label).ok_or_else(|| {
                    format!("`dough.probe_error`: no `{label}` event happened (`before: {label}`)")
                })?,
            };
            let truth = sheet.thickness_at(point[0], point[1]);
            let label = text(def, board, "label_text")?.unwrap_or_else(|| "probe − truth".into());
            let label = format!(
                "{label} ({:.2} vs {:.2} mm at {:.0}, {:.0} mm)",
                reading * 1e3,
                truth * 1e3,
                point[0] * 1e3,
                point[1] * 1e3
            );
            return Ok(
                Metric::new(&key, &label, Unit::Metre, f(reading - truth)).with_criterion(stated)
            );
        }
        "value" => {
            let v = required(def, board, "value")?;
            let unit = match text(def, board, "unit")?.as_deref() {
                None | Some("m") => Unit::Metre,
                Some("ratio") => Unit::Ratio,
                Some("n") => Unit::Newton,
                Some("s") => Unit::Second,
                Some("j") => Unit::Joule,
                Some("count") => Unit::Count,
                Some(other) => {
                    return Err(format!(
                        "`value`: unit `{other}` is none of m, ratio, n, s, j, count"
                    ))
                }
            };
            ("value", "value", unit, f(v), None)
        }
        "events.count" => {
            let label = text(def, board, "label")?
                .ok_or("`events.count` needs `label` (an event of `report.events`)")?;
            let n = run.events.get(&label).map_or(0, Vec::len) as u64;
            let key = format!("{label}s");
            return finish(
                def,
                board,
                Measured {
                    key: &key,
                    label: &key,
                    unit: Unit::Count,
                    value: MetricValue::Count(n),
                    criterion: stated,
                },
            );
        }
        "arm.max_force" => (
            "max_force_n",
            "max. contact force",
            Unit::Newton,
            f(run.max_force_n),
            Some(Criterion::AtMost(run.cell.scene().limits.contact_force)),
        ),
        "arm.energy" => (
            "energy_j",
            "energy ∫F·v dt",
            Unit::Joule,
            f(work(run.samples)),
            None,
        ),
        "time.running" => {
            let kind =
                text(def, board, "kind")?.ok_or("`time.running` needs `kind` (a node kind)")?;
            let t = run.running.get(&kind).copied().unwrap_or(0.0);
            ("running_time_s", "running time", Unit::Second, f(t), None)
        }
        "slices.requested" => {
            let n = required(def, board, "slices")?;
            (
                "slices_requested",
                "slices requested",
                Unit::Count,
                MetricValue::Count(n.max(0.0) as u64),
                None,
            )
        }
        "slices.cut" => {
            let cut = slices()?.thickness_m.len() as u64;
            let wanted = number(def, board, "slices")?;
            (
                "slices_cut",
                "slices cut",
                Unit::Count,
                MetricValue::Count(cut),
                wanted.map(Criterion::AtLeast),
            )
        }
        "slices.thickness_error" => {
            let target = required(def, board, "thickness")?;
            let s = slices()?;
            let worst = s.thickness_m.iter().map(|t| (t - target).abs()).fold(
                if s.thickness_m.is_empty() {
                    f64::NAN
                } else {
                    0.0
                },
                f64::max,
            );
            (
                "slice_thickness_error_max_m",
                "slice thickness, worst error",
                Unit::Metre,
                f(worst),
                None,
            )
        }
        "slices.thickness_mean" => {
            let (mean, _) = stats(&slices()?.thickness_m);
            (
                "thickness_mean_m",
                "slice thickness, mean",
                Unit::Metre,
                f(mean),
                None,
            )
        }
        "slices.thickness_std" => {
            let (_, std) = stats(&slices()?.thickness_m);
            (
                "thickness_std_m",
                "slice thickness, std. dev.",
                Unit::Metre,
                f(std),
                None,
            )
        }
        "slices.heel" => {
            let heel = slices()?.heel_m.unwrap_or(f64::NAN);
            ("heel_m", "trimmed end", Unit::Metre, f(heel), None)
        }
        other => return Err(format!("unknown measure `{other}`")),
    };
    let criterion = stated.or(default);
    finish(
        def,
        board,
        Measured {
            key,
            label,
            unit,
            value,
            criterion,
        },
    )
}

/// What a measure found, before the tree's `key` and `label_text` rename it.
struct Measured<'a> {
    key: &'a str,
    label: &'a str,
    unit: Unit,
    value: MetricValue,
    /// The tree's criterion, else the measure's own default.
    criterion: Option<Criterion>,
}

fn finish(def: &MetricDef, board: &Blackboard, m: Measured<'_>) -> Result<Metric, String> {
    let key = text(def, board, "key")?.unwrap_or_else(|| m.key.to_string());
    let label = text(def, board, "label_text")?.unwrap_or_else(|| m.label.to_string());
    Ok(Metric::new(&key, &label, m.unit, m.value).with_criterion(m.criterion))
}

/// Mean and population standard deviation; NaN for no values.
fn stats(xs: &[f64]) -> (f64, f64) {
    if xs.is_empty() {
        return (f64::NAN, f64::NAN);
    }
    let n = xs.len() as f64;
    let mean = xs.iter().sum::<f64>() / n;
    let var = xs.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / n;
    (mean, var.sqrt())
}

/// Work the tool did on the world over the telemetry, J (the sensor's force, the TCP's path).
fn work(samples: &[TelemetrySample]) -> f64 {
    tool_work(
        samples
            .iter()
            .map(|s| ([s.wrench[0], s.wrench[1], s.wrench[2]], s.tcp.position)),
    )
}
