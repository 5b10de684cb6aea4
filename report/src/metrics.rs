//! Mission metrics as the report shows them: a value with its unit and, where the mission sets
//! one, the criterion it must meet. The metrics of the two reference missions are defined
//! here: dough rolling (seed 003: shape error along the axes through the centroid, thickness
//! spread, volume drift) and slicing (slice count and thickness, seeds 000 and 001).

use serde::ser::SerializeMap;
use serde::{Serialize, Serializer};

use super::format::{fixed, JsonFloat};

/// How a metric's value is shown to a person (the JSON always holds SI values).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Unit {
    /// Metres, shown in millimetres.
    Metre,
    /// A dimensionless ratio, shown in percent.
    Ratio,
    /// Newtons.
    Newton,
    /// Seconds.
    Second,
    /// Joules.
    Joule,
    /// A count (strokes, slices).
    Count,
}

/// A metric's value, in its SI unit.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum MetricValue {
    /// A measured quantity (NaN when it could not be measured).
    Float(f64),
    /// A number of events.
    Count(u64),
}

impl MetricValue {
    /// The value as a float, for comparing with a criterion.
    pub fn as_f64(self) -> f64 {
        match self {
            MetricValue::Float(x) => x,
            MetricValue::Count(n) => n as f64,
        }
    }
}

/// What a metric must satisfy to pass. Bounds are in the metric's SI unit.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Criterion {
    /// value ≤ bound.
    AtMost(f64),
    /// value ≥ bound.
    AtLeast(f64),
    /// |value| ≤ bound (a signed drift either way).
    AbsAtMost(f64),
    /// |value − target| ≤ tolerance.
    Within {
        /// The value aimed at.
        target: f64,
        /// The largest deviation from `target` that passes.
        tolerance: f64,
    },
}

impl Criterion {
    /// Whether `x` meets the criterion; a non-finite value never does.
    pub fn holds(self, x: f64) -> bool {
        x.is_finite()
            && match self {
                Criterion::AtMost(b) => x <= b,
                Criterion::AtLeast(b) => x >= b,
                Criterion::AbsAtMost(b) => x.abs() <= b,
                Criterion::Within { target, tolerance } => (x - target).abs() <= tolerance,
            }
    }
}

/// One line of the report's metrics.
#[derive(Clone, Debug, PartialEq)]
pub struct Metric {
    /// Key in `report.json` (`shape_error`).
    pub key: String,
    /// Name for people (`shape error`).
    pub label: String,
    /// How the value is shown.
    pub unit: Unit,
    /// The value, SI unit.
    pub value: MetricValue,
    /// What it must satisfy; `None`: reported, not checked.
    pub criterion: Option<Criterion>,
}

impl Metric {
    /// A metric without a criterion.
    pub fn new(key: &str, label: &str, unit: Unit, value: MetricValue) -> Self {
        Metric {
            key: key.to_string(),
            label: label.to_string(),
            unit,
            value,
            criterion: None,
        }
    }
    /// The metric checked against `criterion`.
    #[must_use]
    pub fn criterion(mut self, criterion: Criterion) -> Self {
        self.criterion = Some(criterion);
        self
    }
    /// The metric checked against `criterion` when there is one.
    #[must_use]
    pub fn with_criterion(self, criterion: Option<Criterion>) -> Self {
        Metric { criterion, ..self }
    }

    /// `Some(pass)` when the metric has a criterion.
    pub fn passed(&self) -> Option<bool> {
        self.criterion.map(|c| c.holds(self.value.as_f64()))
    }

    /// The value for people, in the display unit (`3.1 %`, `241.3 mm`); `not measured` when
    /// there was nothing to measure (no slice cut: no thickness).
    pub fn display_value(&self) -> String {
        let x = self.value.as_f64();
        if x.is_nan() {
            "not measured".to_string()
        } else {
            display(self.unit, x)
        }
    }

    /// The criterion for people (`≤ 5.0 %`, `240.0 ± 12.0 mm`), `—` without one.
    pub fn display_target(&self) -> String {
        let d = |x| display(self.unit, x);
        match self.criterion {
            None => "—".to_string(),
            Some(Criterion::AtMost(b)) => format!("≤ {}", d(b)),
            Some(Criterion::AtLeast(b)) => format!("≥ {}", d(b)),
            Some(Criterion::AbsAtMost(b)) => format!("≤ ±{}", d(b)),
            Some(Criterion::Within { target, tolerance }) => {
                let tol = display(self.unit, tolerance);
                format!("{} ± {}", number(self.unit, target), tol)
            }
        }
    }
}

/// `x` in the display unit with its unit symbol.
fn display(unit: Unit, x: f64) -> String {
    match unit {
        Unit::Count => number(unit, x),
        Unit::Metre => format!("{} mm", number(unit, x)),
        Unit::Ratio => format!("{} %", number(unit, x)),
        Unit::Newton => format!("{} N", number(unit, x)),
        Unit::Second => format!("{} s", number(unit, x)),
        Unit::Joule => format!("{} J", number(unit, x)),
    }
}

/// `x` in the display unit without the symbol: mm with 2 decimals (the thickness spread is a
/// few tenths of a mm), percent with 2, N with 1, s with 3, counts as integers.
fn number(unit: Unit, x: f64) -> String {
    match unit {
        Unit::Count => fixed(x, 0),
        Unit::Metre => fixed(x * 1000.0, 2),
        Unit::Ratio => fixed(x * 100.0, 2),
        Unit::Newton => fixed(x, 1),
        Unit::Second => fixed(x, 3),
        Unit::Joule => fixed(x, 3),
    }
}

/// Serialises metrics as a JSON object `{key: value}` in their given order.
pub(crate) struct MetricValues<'a>(pub &'a [Metric]);

impl Serialize for MetricValues<'_> {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let mut m = s.serialize_map(Some(self.0.len()))?;
        for metric in self.0 {
            match metric.value {
                MetricValue::Float(x) => m.serialize_entry(&metric.key, &JsonFloat(x))?,
                MetricValue::Count(n) => m.serialize_entry(&metric.key, &n)?,
            }
        }
        m.end()
    }
}

/// Serialises the criteria as `{key: {"max": b}}`, `{"min": b}`, `{"abs_max": b}` or
/// `{"target": t, "tolerance": e}`, for metrics that have one.
pub(crate) struct MetricTargets<'a>(pub &'a [Metric]);

struct CriterionJson(Criterion);

impl Serialize for CriterionJson {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let mut m = s.serialize_map(None)?;
        match self.0 {
            Criterion::AtMost(b) => m.serialize_entry("max", &JsonFloat(b))?,
            Criterion::AtLeast(b) => m.serialize_entry("min", &JsonFloat(b))?,
            Criterion::AbsAtMost(b) => m.serialize_entry("abs_max", &JsonFloat(b))?,
            Criterion::Within { target, tolerance } => {
                m.serialize_entry("target", &JsonFloat(target))?;
                m.serialize_entry("tolerance", &JsonFloat(tolerance))?;
            }
        }
        m.end()
    }
}

impl Serialize for MetricTargets<'_> {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let mut m = s.serialize_map(None)?;
        for metric in self.0 {
            if let Some(c) = metric.criterion {
                m.serialize_entry(&metric.key, &CriterionJson(c))?;
            }
        }
        m.end()
    }
}

/// Serialises the checks as `{key: "pass" | "fail"}` for metrics with a criterion.
pub(crate) struct MetricChecks<'a>(pub &'a [Metric]);

impl Serialize for MetricChecks<'_> {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let mut m = s.serialize_map(None)?;
        for metric in self.0 {
            if let Some(pass) = metric.passed() {
                m.serialize_entry(&metric.key, if pass { "pass" } else { "fail" })?;
            }
        }
        m.end()
    }
}

/// Why a metric could not be computed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum MetricsError {
    /// A target that is not a positive length (m).
    #[error("the target diameter must be a positive length, got {0} m")]
    BadTarget(f64),
    /// No samples of the named quantity.
    #[error("no {0} to compute the metric from")]
    NoData(&'static str),
    /// A NaN or infinite sample.
    #[error("{what} holds a non-finite value at index {index}")]
    NonFinite {
        /// The quantity sampled.
        what: &'static str,
        /// Index of the first bad sample.
        index: usize,
    },
}

fn check_finite(what: &'static str, xs: &[f64]) -> Result<(), MetricsError> {
    if xs.is_empty() {
        return Err(MetricsError::NoData(what));
    }
    match xs.iter().position(|x| !x.is_finite()) {
        Some(index) => Err(MetricsError::NonFinite { what, index }),
        None => Ok(()),
    }
}

/// Shape error of seed 003: the largest relative deviation of the dough's extent along the
/// measurement axes (through the centroid) from the target diameter, `max |dᵢ − D| / D`.
pub fn shape_error(axis_diameters_m: &[f64], target_diameter_m: f64) -> Result<f64, MetricsError> {
    if !(target_diameter_m.is_finite() && target_diameter_m > 0.0) {
        return Err(MetricsError::BadTarget(target_diameter_m));
    }
    check_finite("axis diameters", axis_diameters_m)?;
    Ok(axis_diameters_m
        .iter()
        .map(|d| (d - target_diameter_m).abs() / target_diameter_m)
        .fold(0.0, f64::max))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shape_error_is_the_worst_axis() {
        let e = shape_error(&[0.240, 0.228, 0.246], 0.24).expect("metric");
        assert!((e - 0.05).abs() < 1e-12, "{e}");
        assert!(matches!(
            shape_error(&[0.2], 0.0),
            Err(MetricsError::BadTarget(_))
        ));
        assert!(matches!(
            shape_error(&[], 0.24),
            Err(MetricsError::NoData(_))
        ));
        assert!(matches!(
            shape_error(&[0.2, f64::NAN], 0.24),
            Err(MetricsError::NonFinite { index: 1, .. })
        ));
    }

    #[test]
    fn criteria_decide_pass_and_render_for_people() {
        // The dough mission's metrics against seed 003's targets (a diameter of 24 cm
        // within the 5 % shape tolerance, 3.3 ± 0.5 mm thick, std ≤ 0.2 mm, drift ≤ 1 %).
        let f = MetricValue::Float;
        let m = vec![
            Metric::new("shape_error", "shape error", Unit::Ratio, f(0.031))
                .criterion(Criterion::AtMost(0.05)),
            Metric::new("diameter_m", "diameter", Unit::Metre, f(0.2431)).criterion(
                Criterion::Within {
                    target: 0.24,
                    tolerance: 0.24 * 0.05,
                },
            ),
            Metric::new(
                "thickness_mean_m",
                "thickness, mean",
                Unit::Metre,
                f(0.0034),
            )
            .criterion(Criterion::Within {
                target: 0.0033,
                tolerance: 0.0005,
            }),
            Metric::new(
                "thickness_std_m",
                "thickness, std. dev.",
                Unit::Metre,
                f(0.00025),
            )
            .criterion(Criterion::AtMost(0.0002)),
            Metric::new("strokes", "strokes", Unit::Count, MetricValue::Count(8)),
            Metric::new("volume_drift", "volume drift", Unit::Ratio, f(-0.012))
                .criterion(Criterion::AbsAtMost(0.01)),
            Metric::new(
                "max_force_n",
                "max. contact force",
                Unit::Newton,
                f(f64::NAN),
            )
            .criterion(Criterion::AtMost(30.0)),
        ];
        let passed: Vec<Option<bool>> = m.iter().map(Metric::passed).collect();
        assert_eq!(
            passed,
            vec![
                Some(true),
                Some(true),
                Some(true),
                Some(false),
                None,
                Some(false),
                Some(false)
            ]
        );
        assert_eq!(m[0].display_value(), "3.10 %");
        assert_eq!(m[0].display_target(), "≤ 5.00 %");
        assert_eq!(m[1].display_target(), "240.00 ± 12.00 mm");
        assert_eq!(m[4].display_value(), "8");
        assert_eq!(m[5].display_target(), "≤ ±1.00 %");
        // Nothing measured: said so, not "NaN N"; the check fails and JSON keeps "NaN".
        assert_eq!(m[6].display_value(), "not measured");
        let json = serde_json::to_string(&MetricValues(&m)).unwrap_or_default();
        assert!(
            json.starts_with("{\"shape_error\":0.031,\"diameter_m\":0.2431,"),
            "{json}"
        );
        assert!(json.contains("\"strokes\":8,") && json.ends_with("\"max_force_n\":\"NaN\"}"));
        let targets = serde_json::to_string(&MetricTargets(&m)).unwrap_or_default();
        assert!(
            targets.contains("\"diameter_m\":{\"target\":0.24,\"tolerance\":0.012"),
            "{targets}"
        );
        assert!(!targets.contains("strokes"));
    }

    #[test]
    fn slicing_metrics_check_count_thickness_and_force() {
        // Slices of 5.2, 4.9, 5.1 and 4.8 mm: mean 5.0 mm, population std 0.158 mm.
        let (mean, std) = (0.005, 0.000158);
        let f = MetricValue::Float;
        let m = [
            Metric::new("slices", "slices", Unit::Count, MetricValue::Count(4))
                .criterion(Criterion::AtLeast(5.0)),
            Metric::new(
                "thickness_mean_m",
                "slice thickness, mean",
                Unit::Metre,
                f(mean),
            )
            .criterion(Criterion::Within {
                target: 0.005,
                tolerance: 0.0005,
            }),
            Metric::new(
                "thickness_std_m",
                "slice thickness, std. dev.",
                Unit::Metre,
                f(std),
            )
            .criterion(Criterion::AtMost(0.0001)),
            Metric::new("max_force_n", "max. contact force", Unit::Newton, f(18.0))
                .criterion(Criterion::AtMost(30.0)),
        ];
        let keys: Vec<&str> = m.iter().map(|m| m.key.as_str()).collect();
        assert_eq!(
            keys,
            [
                "slices",
                "thickness_mean_m",
                "thickness_std_m",
                "max_force_n"
            ]
        );
        // Four of five slices; 5.0 mm mean; std 0.158 mm > 0.1 mm; 18 N < 30 N.
        let passed: Vec<Option<bool>> = m.iter().map(Metric::passed).collect();
        assert_eq!(passed, [Some(false), Some(true), Some(false), Some(true)]);
        assert_eq!(m[0].display_target(), "≥ 5");
        assert_eq!(m[1].display_value(), "5.00 mm");
    }
}
