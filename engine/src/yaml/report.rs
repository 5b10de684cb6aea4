//! The `report:` section of a tree file: what a run of the tree is judged by. The engine
//! reads its shape and checks what it can know (node names, blackboard references); what a
//! `measure` means is the world's business, so the names of measures are checked by the
//! program that runs the mission.
//!
//! ```yaml
//! report:
//!   events: [ { node: roll_back, label: stroke } ]     # successes counted, marked on plots
//!   progress: [ { label: deviation, value: $deviation.shape_error, unit: percent } ]
//!   metrics:
//!     - { measure: dough.shape_error, target_diameter: $target_diameter, max: 0.05 }
//! ```

use std::collections::{BTreeMap, BTreeSet};

use super::diagnostics::Diagnostic;
use super::loader::{is_identifier, literal, parse_ref};
use super::spanned::{Yaml, YamlData};
pub use crate::def::{MetricDef, ProgressItem, ReportDef, ReportEvent};

use crate::def::{NodeDef, Param, ParamValue, TreeDef};

const REPORT_KEYS: [&str; 3] = ["events", "progress", "metrics"];
const PROGRESS_UNITS: [&str; 5] = ["percent", "mm", "n", "s", "number"];

/// Reads `report:`; every problem becomes a diagnostic in `out`.
pub(crate) fn read_report(section: &Yaml, out: &mut Vec<Diagnostic>) -> ReportDef {
    let mut report = ReportDef::default();
    let Some(entries) = section.as_map() else {
        out.push(Diagnostic::error(
            &section.span,
            format!(
                "`report` must be a map with {}; found {}",
                quoted(&REPORT_KEYS),
                section.describe()
            ),
        ));
        return report;
    };
    for (key, value) in entries {
        match key.text.as_str() {
            "events" => {
                for item in list(value, "report.events", out) {
                    if let Some(e) = event(item, out) {
                        report.events.push(e);
                    }
                }
            }
            "progress" => {
                for item in list(value, "report.progress", out) {
                    if let Some(p) = progress(item, out) {
                        report.progress.push(p);
                    }
                }
            }
            "metrics" => {
                for item in list(value, "report.metrics", out) {
                    if let Some(m) = metric(item, out) {
                        report.metrics.push(m);
                    }
                }
            }
            other => out.push(
                Diagnostic::error(&key.span, format!("unknown key `{other}` in `report`"))
                    .with_hint(format!("`report` has the keys {}", quoted(&REPORT_KEYS))),
            ),
        }
    }
    report
}

/// Checks that every event names a node of the tree (a renamed node must not silently leave
/// a report counting nothing), and that every `$key` a metric reads is an initial blackboard
/// entry or an entry a node of the main tree binds (the report is read after the run, and a
/// key nothing declares or binds is a typo; a progress value may show any entry).
pub(crate) fn check_report_nodes(tree: &TreeDef, out: &mut Vec<Diagnostic>) {
    let Some(report) = &tree.report else {
        return;
    };
    let mut known: BTreeSet<&str> = tree.blackboard.keys().map(String::as_str).collect();
    collect_refs(&tree.root, &mut known);
    for (param, key) in report
        .metrics
        .iter()
        .flat_map(|m| m.params.values())
        .filter_map(|p| match &p.value {
            ParamValue::Ref { key, .. } => Some((p, key)),
            ParamValue::Literal(_) => None,
        })
    {
        if known.contains(key.as_str()) {
            continue;
        }
        let d = Diagnostic::error(
            &param.span,
            format!(
                "`report` reads `${key}`, which the tree's `blackboard:` does not declare and no node of the main tree binds"
            ),
        );
        out.push(match closest(key, known.iter().copied()) {
            Some(close) => d.with_hint(format!("did you mean `${close}`?")),
            None => d.with_hint(format!("declare `{key}` under `blackboard:`")),
        });
    }
    let mut names = BTreeSet::new();
    collect_names(&tree.root, &mut names);
    for s in tree.subtrees.values() {
        collect_names(&s.root, &mut names);
    }
    for e in &report.events {
        if !names.contains(e.node.as_str()) {
            let mut d = Diagnostic::error(
                &e.span,
                format!(
                    "`report.events` names node `{}`, which the tree does not have",
                    e.node
                ),
            );
            if let Some(close) = closest(&e.node, names.iter().copied()) {
                d = d.with_hint(format!("did you mean `{close}`?"));
            } else {
                d = d.with_hint("events are counted by a node's `name`");
            }
            out.push(d);
        }
    }
}

/// The keys that `node` and its descendants bind with `$key` parameters (in the main tree's
/// scope: a subtree's own nodes are not walked).
fn collect_refs<'a>(node: &'a NodeDef, keys: &mut BTreeSet<&'a str>) {
    for p in node.params.values() {
        if let ParamValue::Ref { key, .. } = &p.value {
            keys.insert(key);
        }
    }
    for c in &node.children {
        collect_refs(c, keys);
    }
}

fn collect_names<'a>(node: &'a NodeDef, names: &mut BTreeSet<&'a str>) {
    if let Some(n) = &node.name {
        names.insert(n);
    }
    for c in &node.children {
        collect_names(c, names);
    }
}

fn closest<'a>(name: &str, candidates: impl Iterator<Item = &'a str>) -> Option<&'a str> {
    candidates
        .map(|c| (strsim::levenshtein(name, c), c))
        .filter(|(d, _)| *d <= 3)
        .min()
        .map(|(_, c)| c)
}

fn quoted(keys: &[&str]) -> String {
    keys.iter()
        .map(|k| format!("`{k}`"))
        .collect::<Vec<_>>()
        .join(", ")
}

fn list<'a>(v: &'a Yaml, what: &str, out: &mut Vec<Diagnostic>) -> &'a [Yaml] {
    match &v.data {
        YamlData::Seq(items) => items,
        _ => {
            out.push(Diagnostic::error(
                &v.span,
                format!("`{what}` must be a list; found {}", v.describe()),
            ));
            &[]
        }
    }
}

/// The entries of a map item, or a diagnostic.
fn map<'a>(
    v: &'a Yaml,
    what: &str,
    out: &mut Vec<Diagnostic>,
) -> Option<&'a [(super::spanned::Key, Yaml)]> {
    let m = v.as_map();
    if m.is_none() {
        out.push(Diagnostic::error(
            &v.span,
            format!("each entry of `{what}` is a map; found {}", v.describe()),
        ));
    }
    m
}

fn string_field(v: &Yaml, key: &str, what: &str, out: &mut Vec<Diagnostic>) -> Option<String> {
    match v.get(key) {
        Some(s) => match s.as_str() {
            Some(text) => Some(text.to_string()),
            None => {
                out.push(Diagnostic::error(
                    &s.span,
                    format!(
                        "`{key}` of `{what}` must be a string; found {}",
                        s.describe()
                    ),
                ));
                None
            }
        },
        None => {
            out.push(Diagnostic::error(
                &v.span,
                format!("an entry of `{what}` needs `{key}`"),
            ));
            None
        }
    }
}

fn unknown_keys(
    entries: &[(super::spanned::Key, Yaml)],
    allowed: &[&str],
    what: &str,
    out: &mut Vec<Diagnostic>,
) {
    for (k, _) in entries {
        if !allowed.contains(&k.text.as_str()) {
            out.push(
                Diagnostic::error(&k.span, format!("unknown key `{}` in `{what}`", k.text))
                    .with_hint(format!(
                        "an entry of `{what}` has the keys {}",
                        quoted(allowed)
                    )),
            );
        }
    }
}

fn event(v: &Yaml, out: &mut Vec<Diagnostic>) -> Option<ReportEvent> {
    let entries = map(v, "report.events", out)?;
    unknown_keys(entries, &["node", "label"], "report.events", out);
    let node = string_field(v, "node", "report.events", out)?;
    let label = string_field(v, "label", "report.events", out)?;
    Some(ReportEvent {
        node,
        label,
        span: v
            .get("node")
            .map_or_else(|| v.span.clone(), |n| n.span.clone()),
    })
}

/// A literal, or a `$key` reference (which key it may name is checked with the whole tree,
/// by [`check_report_nodes`]).
fn reference(v: &Yaml, out: &mut Vec<Diagnostic>) -> Option<ParamValue> {
    if let Some(s) = v.as_str() {
        if s.starts_with('$') && !s.starts_with("$$") {
            let Some((key, fields)) = parse_ref(s) else {
                out.push(Diagnostic::error(
                    &v.span,
                    format!("`{s}` is not a blackboard reference"),
                ));
                return None;
            };
            return Some(ParamValue::Ref { key, fields });
        }
    }
    match literal(v) {
        Ok(value) => Some(ParamValue::Literal(value)),
        Err(d) => {
            out.push(d);
            None
        }
    }
}

fn progress(v: &Yaml, out: &mut Vec<Diagnostic>) -> Option<ProgressItem> {
    let entries = map(v, "report.progress", out)?;
    unknown_keys(entries, &["label", "value", "unit"], "report.progress", out);
    let label = string_field(v, "label", "report.progress", out)?;
    let unit = match v.get("unit") {
        None => "number".to_string(),
        Some(u) => match u.as_str() {
            Some(s) if PROGRESS_UNITS.contains(&s) => s.to_string(),
            _ => {
                out.push(
                    Diagnostic::error(&u.span, format!("unknown progress unit {}", u.describe()))
                        .with_hint(format!("the units are {}", quoted(&PROGRESS_UNITS))),
                );
                return None;
            }
        },
    };
    let Some(value) = v.get("value") else {
        out.push(Diagnostic::error(
            &v.span,
            "an entry of `report.progress` needs `value` (a `$key`)",
        ));
        return None;
    };
    match reference(value, out)? {
        ParamValue::Ref { key, fields } => Some(ProgressItem {
            label,
            key,
            fields,
            unit,
            span: value.span.clone(),
        }),
        ParamValue::Literal(_) => {
            out.push(Diagnostic::error(
                &value.span,
                "`value` of `report.progress` must be a blackboard reference (`$key`)",
            ));
            None
        }
    }
}

fn metric(v: &Yaml, out: &mut Vec<Diagnostic>) -> Option<MetricDef> {
    let entries = map(v, "report.metrics", out)?;
    let measure = string_field(v, "measure", "report.metrics", out)?;
    let mut params = BTreeMap::new();
    for (k, value) in entries {
        if k.text == "measure" {
            continue;
        }
        if !is_identifier(&k.text) {
            out.push(Diagnostic::error(
                &k.span,
                format!("`{}` is not a parameter name", k.text),
            ));
            continue;
        }
        if let Some(p) = reference(value, out) {
            params.insert(
                k.text.clone(),
                Param {
                    value: p,
                    span: value.span.clone(),
                },
            );
        }
    }
    Some(MetricDef {
        measure,
        params,
        span: v
            .get("measure")
            .map_or_else(|| v.span.clone(), |m| m.span.clone()),
    })
}
