//! Reading a test file's YAML into a [`TestFile`]: its keys, cases, mocks and expectations,
//! each problem a diagnostic at its place.

use std::collections::BTreeMap;
use std::path::Path;

use super::{CaseSpec, Expect, MockSpec, TestFile, TickBound};
use crate::def::Span;
use crate::status::Status;
use crate::value::Value;
use crate::yaml::diagnostics::{did_you_mean, Diagnostic};
use crate::yaml::loader::literal;
use crate::yaml::spanned::{Key, Yaml, YamlData};

pub(super) struct SpecReader {
    pub(super) diagnostics: Vec<Diagnostic>,
}

impl SpecReader {
    fn error(&mut self, d: Diagnostic) {
        self.diagnostics.push(d);
    }

    pub(super) fn test_file(&mut self, doc: &Yaml, path: &Path) -> Option<TestFile> {
        let Some(top) = doc.as_map() else {
            self.error(Diagnostic::error(
                &doc.span,
                format!(
                    "a test file is a map with `tree:` and `cases:`; found {}",
                    doc.describe()
                ),
            ));
            return None;
        };
        let mut tree = None;
        let mut cases = Vec::new();
        let mut cases_seen = false;
        for (key, v) in top {
            match key.text.as_str() {
                "tree" => match v.as_str() {
                    Some(t) => {
                        tree = Some((
                            path.parent().unwrap_or(Path::new("")).join(t),
                            v.span.clone(),
                        ))
                    }
                    None => self.error(Diagnostic::error(
                        &v.span,
                        format!(
                            "`tree` is the path of the tree file; found {}",
                            v.describe()
                        ),
                    )),
                },
                "cases" => {
                    cases_seen = true;
                    match &v.data {
                        YamlData::Seq(items) if !items.is_empty() => {
                            cases = items.iter().filter_map(|c| self.case(c)).collect()
                        }
                        _ => self.error(
                            Diagnostic::error(&v.span, "`cases` must be a non-empty list of cases")
                                .with_hint("each case is `- name: …` with `expect:`"),
                        ),
                    }
                }
                other => self.unknown_key(key, other, &["tree", "cases"], "a test file"),
            }
        }
        if !cases_seen {
            self.error(Diagnostic::error(&doc.span, "missing `cases:`"));
        }
        let Some((tree, tree_span)) = tree else {
            self.error(
                Diagnostic::error(&doc.span, "missing `tree:` (the tree file under test)")
                    .with_hint("write `tree: ../examples/hello.yaml`, relative to this file"),
            );
            return None;
        };
        let mut names = BTreeMap::<&str, &Span>::new();
        for case in &cases {
            if let Some(first) = names.insert(&case.name, &case.span) {
                let d =
                    Diagnostic::error(&case.span, format!("duplicate case name `{}`", case.name))
                        .with_note(first, "first used here");
                self.diagnostics.push(d);
            }
        }
        Some(TestFile {
            path: path.to_path_buf(),
            tree,
            tree_span,
            cases,
        })
    }

    fn unknown_key(&mut self, key: &Key, text: &str, known: &[&str], what: &str) {
        let hint = did_you_mean(text, known.iter().copied()).unwrap_or_else(|| {
            let list: Vec<String> = known.iter().map(|k| format!("`{k}`")).collect();
            format!("{what} has the keys {}", list.join(", "))
        });
        self.error(
            Diagnostic::error(&key.span, format!("unknown key `{text}` in {what}")).with_hint(hint),
        );
    }

    fn case(&mut self, v: &Yaml) -> Option<CaseSpec> {
        const KEYS: [&str; 6] = [
            "name",
            "blackboard",
            "mocks",
            "max_ticks",
            "world",
            "expect",
        ];
        let Some(entries) = v.as_map() else {
            self.error(Diagnostic::error(
                &v.span,
                format!("a case is a map; found {}", v.describe()),
            ));
            return None;
        };
        let mut case = CaseSpec {
            name: String::new(),
            span: v.span.clone(),
            blackboard: BTreeMap::new(),
            mocks: Vec::new(),
            max_ticks: None,
            world_sim: false,
            expect: Expect::default(),
            expect_targets: Vec::new(),
        };
        let mut named = false;
        for (key, value) in entries {
            match key.text.as_str() {
                "name" => match value.as_str() {
                    Some(n) if !n.is_empty() => {
                        case.name = n.to_string();
                        named = true;
                    }
                    _ => self.error(Diagnostic::error(
                        &value.span,
                        "a case `name` is a non-empty string",
                    )),
                },
                "blackboard" => case.blackboard = self.values(value, "blackboard"),
                "mocks" => case.mocks = self.mocks(value),
                "max_ticks" => case.max_ticks = self.count(value, "max_ticks"),
                "world" => match value.as_str() {
                    Some("sim") => case.world_sim = true,
                    _ => self.error(
                        Diagnostic::error(
                            &value.span,
                            format!("`world` can only be `sim`; found {}", value.describe()),
                        )
                        .with_hint("leave `world` out to run without the simulator"),
                    ),
                },
                "expect" => case.expect = self.expect(value, &mut case.expect_targets),
                other => self.unknown_key(key, other, &KEYS, "a case"),
            }
        }
        if !named {
            self.error(Diagnostic::error(&v.span, "a case needs a `name`"));
        }
        Some(case)
    }

    /// A map of entry names to literal values.
    fn values(&mut self, v: &Yaml, what: &str) -> BTreeMap<String, Value> {
        let mut out = BTreeMap::new();
        let Some(entries) = v.as_map() else {
            self.error(Diagnostic::error(
                &v.span,
                format!("`{what}` must be a map of entries; found {}", v.describe()),
            ));
            return out;
        };
        for (key, value) in entries {
            match literal(value) {
                Ok(val) => {
                    out.insert(key.text.clone(), val);
                }
                Err(d) => self.error(d),
            }
        }
        out
    }

    fn count(&mut self, v: &Yaml, what: &str) -> Option<u64> {
        match v.data {
            YamlData::Int(i) if i >= 0 => Some(i as u64),
            _ => {
                self.error(Diagnostic::error(
                    &v.span,
                    format!(
                        "`{what}` must be a whole number ≥ 0; found {}",
                        v.describe()
                    ),
                ));
                None
            }
        }
    }

    fn status(&mut self, v: &Yaml) -> Option<Status> {
        let parsed = v.as_str().and_then(Status::parse);
        if parsed.is_none() {
            let known = ["running", "success", "failure", "skipped"];
            let hint = v
                .as_str()
                .and_then(|s| did_you_mean(s, known))
                .unwrap_or_else(|| {
                    "a status is `running`, `success`, `failure` or `skipped`".into()
                });
            self.error(
                Diagnostic::error(
                    &v.span,
                    format!("expected a status; found {}", v.describe()),
                )
                .with_hint(hint),
            );
        }
        parsed
    }

    /// One status or a non-empty list of them.
    fn script(&mut self, v: &Yaml) -> Option<Vec<Status>> {
        match &v.data {
            YamlData::Seq(items) if items.is_empty() => {
                self.error(Diagnostic::error(
                    &v.span,
                    "a status script needs at least one status",
                ));
                None
            }
            YamlData::Seq(items) => {
                let statuses: Vec<Option<Status>> = items.iter().map(|i| self.status(i)).collect();
                statuses.into_iter().collect()
            }
            _ => self.status(v).map(|s| vec![s]),
        }
    }

    fn mocks(&mut self, v: &Yaml) -> Vec<MockSpec> {
        let Some(entries) = v.as_map() else {
            self.error(
                Diagnostic::error(
                    &v.span,
                    format!(
                        "`mocks` must be a map from node names or kinds; found {}",
                        v.describe()
                    ),
                )
                .with_hint("write `mocks: { approach: success, done: [running, success] }`"),
            );
            return Vec::new();
        };
        let mut out = Vec::new();
        for (key, value) in entries {
            let mut set_spans = BTreeMap::new();
            let mut reason = None;
            let (script, set) = match &value.data {
                YamlData::Map(fields) => {
                    let mut script = None;
                    let mut set = BTreeMap::new();
                    for (k, f) in fields {
                        match k.text.as_str() {
                            "status" => script = self.script(f),
                            "set" => {
                                set = self.values(f, "set");
                                set_spans = f
                                    .as_map()
                                    .map(|m| {
                                        m.iter()
                                            .map(|(k, _)| (k.text.clone(), k.span.clone()))
                                            .collect()
                                    })
                                    .unwrap_or_default();
                            }
                            "reason" => match f.as_str() {
                                Some(r) if !r.trim().is_empty() => reason = Some(r.to_string()),
                                _ => self.error(
                                    Diagnostic::error(
                                        &f.span,
                                        format!(
                                            "a mock's `reason` must be a non-empty string; found {}",
                                            f.describe()
                                        ),
                                    )
                                    .with_hint("write `reason: \"not_sliceable: corn\"`"),
                                ),
                            },
                            other => self.unknown_key(
                                k,
                                other,
                                &["status", "set", "reason"],
                                "a mock",
                            ),
                        }
                    }
                    if script.is_none() && !fields.iter().any(|(k, _)| k.text == "status") {
                        self.error(Diagnostic::error(
                            &value.span,
                            format!("mock `{}` has no `status`", key.text),
                        ));
                    }
                    (script, set)
                }
                _ => (self.script(value), BTreeMap::new()),
            };
            if let Some(script) = script {
                out.push(MockSpec {
                    target: key.text.clone(),
                    span: key.span.clone(),
                    script,
                    set,
                    set_spans,
                    reason,
                });
            }
        }
        out
    }

    fn expect(&mut self, v: &Yaml, targets: &mut Vec<(String, Span)>) -> Expect {
        const KEYS: [&str; 6] = ["status", "ticks", "ticked", "halted", "blackboard", "trace"];
        let mut expect = Expect::default();
        let Some(entries) = v.as_map() else {
            self.error(Diagnostic::error(
                &v.span,
                format!("`expect` must be a map; found {}", v.describe()),
            ));
            return expect;
        };
        for (key, value) in entries {
            match key.text.as_str() {
                "status" => expect.status = self.status(value),
                "ticks" => expect.ticks = self.tick_bound(value),
                "ticked" => {
                    if let Some(m) = self.map_of(value, "ticked") {
                        for (k, n) in m {
                            if let Some(n) = self.count(n, "ticked") {
                                targets.push((k.text.clone(), k.span.clone()));
                                expect.ticked.insert(k.text.clone(), n);
                            }
                        }
                    }
                }
                "halted" => {
                    if let YamlData::Seq(items) = &value.data {
                        targets.extend(
                            items
                                .iter()
                                .filter_map(|i| Some((i.as_str()?.to_string(), i.span.clone()))),
                        );
                    }
                    expect.halted = self.strings(value, "halted");
                }
                "blackboard" => expect.blackboard = self.values(value, "blackboard"),
                "trace" => expect.trace = Some(self.strings(value, "trace")),
                other => self.unknown_key(key, other, &KEYS, "`expect`"),
            }
        }
        expect
    }

    fn map_of<'y>(&mut self, v: &'y Yaml, what: &str) -> Option<&'y [(Key, Yaml)]> {
        let m = v.as_map();
        if m.is_none() {
            self.error(Diagnostic::error(
                &v.span,
                format!("`{what}` must be a map; found {}", v.describe()),
            ));
        }
        m
    }

    fn strings(&mut self, v: &Yaml, what: &str) -> Vec<String> {
        let YamlData::Seq(items) = &v.data else {
            self.error(Diagnostic::error(
                &v.span,
                format!("`{what}` must be a list of strings; found {}", v.describe()),
            ));
            return Vec::new();
        };
        let mut out = Vec::new();
        for item in items {
            match item.as_str() {
                Some(s) => out.push(s.to_string()),
                None => self.error(Diagnostic::error(
                    &item.span,
                    format!("`{what}` lists strings; found {}", item.describe()),
                )),
            }
        }
        out
    }

    fn tick_bound(&mut self, v: &Yaml) -> Option<TickBound> {
        if let YamlData::Int(_) = v.data {
            return self.count(v, "ticks").map(TickBound::Exactly);
        }
        match v.as_map() {
            Some([(k, n)]) if k.text == "max" => self.count(n, "ticks.max").map(TickBound::AtMost),
            Some([(k, n)]) if k.text == "min" => self.count(n, "ticks.min").map(TickBound::AtLeast),
            _ => {
                self.error(Diagnostic::error(
                    &v.span,
                    format!(
                        "`ticks` is a number, `{{ max: N }}` or `{{ min: N }}`; found {}",
                        v.describe()
                    ),
                ));
                None
            }
        }
    }
}
