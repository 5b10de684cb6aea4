//! A YAML document in which every value and every mapping key knows its line and column, read
//! from saphyr's event parser so that duplicate keys, aliases and runaway nesting are reported
//! instead of silently merged, expanded or overflowing the stack.

use std::borrow::Cow;
use std::sync::Arc;

use saphyr::Scalar;
use saphyr_parser::{Event, Parser, ScalarStyle, Tag};

use crate::def::Span;
use crate::yaml::diagnostics::Diagnostic;

/// Deeper nesting than this is refused: no tree needs it, and it bounds recursion later.
pub const MAX_DEPTH: usize = 128;

/// A YAML value with the place it starts at.
#[derive(Clone, Debug, PartialEq)]
pub struct Yaml {
    /// The value.
    pub data: YamlData,
    /// Where the value starts.
    pub span: Span,
}

/// A YAML value without its place.
#[derive(Clone, Debug, PartialEq)]
pub enum YamlData {
    /// `null`, `~` or an empty value (scalars resolve by the YAML 1.2 core schema).
    Null,
    /// `true` or `false`.
    Bool(bool),
    /// An integer.
    Int(i64),
    /// A float (`.inf` and `.nan` included).
    Float(f64),
    /// A string: quoted, or a plain scalar that is not null, a boolean or a number.
    String(String),
    /// A sequence, in file order.
    Seq(Vec<Yaml>),
    /// Entries in file order; keys are scalars (anything else is reported when read).
    Map(Vec<(Key, Yaml)>),
}

/// A mapping key with its place.
#[derive(Clone, Debug, PartialEq)]
pub struct Key {
    /// The key's text; a non-string scalar key as its value prints (`1`, `true`, `null`).
    pub text: String,
    /// Where the key is written.
    pub span: Span,
}

impl Yaml {
    /// What this value is, in words, for "expected X, found Y" messages.
    pub fn describe(&self) -> String {
        match &self.data {
            YamlData::Null => "nothing".into(),
            YamlData::Bool(b) => format!("the boolean `{b}`"),
            YamlData::Int(i) => format!("the number `{i}`"),
            YamlData::Float(f) => format!("the number `{f}`"),
            YamlData::String(s) => format!("the string `{s}`"),
            YamlData::Seq(_) => "a list".into(),
            YamlData::Map(_) => "a map".into(),
        }
    }

    /// The text of a string value; `None` for any other value.
    pub fn as_str(&self) -> Option<&str> {
        match &self.data {
            YamlData::String(s) => Some(s),
            _ => None,
        }
    }

    /// The entries of a map value; `None` for any other value.
    pub fn as_map(&self) -> Option<&[(Key, Yaml)]> {
        match &self.data {
            YamlData::Map(m) => Some(m),
            _ => None,
        }
    }

    /// The value under `key` of a map (first match; duplicates were reported when parsed).
    pub fn get(&self, key: &str) -> Option<&Yaml> {
        self.as_map()?
            .iter()
            .find(|(k, _)| k.text == key)
            .map(|(_, v)| v)
    }
}

/// The result of reading one file: the document (absent when the file holds none) and every
/// problem found. A syntax error ends reading, so it is the last diagnostic.
pub struct Parsed {
    /// The document; `None` for an empty file or one that failed to parse.
    pub document: Option<Yaml>,
    /// Problems found while parsing, in the order found.
    pub diagnostics: Vec<Diagnostic>,
}

/// Reads raw bytes of a file named `file`: checks UTF-8, then parses.
pub fn parse_bytes(bytes: &[u8], file: &Arc<str>) -> Result<Parsed, Diagnostic> {
    match std::str::from_utf8(bytes) {
        Ok(text) => Ok(parse(text, file)),
        Err(e) => {
            let good = &bytes[..e.valid_up_to()];
            let line = good.iter().filter(|&&b| b == b'\n').count() as u32 + 1;
            let line_start = good.iter().rposition(|&b| b == b'\n').map_or(0, |i| i + 1);
            let column = String::from_utf8_lossy(&good[line_start..]).chars().count() as u32 + 1;
            Err(Diagnostic::error(
                &Span {
                    file: file.clone(),
                    line,
                    column,
                },
                "file is not UTF-8 text",
            )
            .with_hint("tree files are YAML text in UTF-8; is this the right file?"))
        }
    }
}

/// Parses YAML text. Multiple documents, aliases, non-scalar keys, duplicate keys and nesting
/// deeper than [`MAX_DEPTH`] are diagnostics.
pub fn parse(text: &str, file: &Arc<str>) -> Parsed {
    let mut builder = Builder {
        file: file.clone(),
        stack: Vec::new(),
        documents: Vec::new(),
        diagnostics: Vec::new(),
    };
    let mut parser = Parser::new_from_str(text);
    while let Some(next) = parser.next_event() {
        match next {
            Ok((event, span)) => {
                let at = builder.span(span.start.line(), span.start.col());
                if !builder.on_event(event, at) {
                    break;
                }
            }
            Err(e) => {
                let at = builder.span(e.marker().line(), e.marker().col());
                builder.diagnostics.push(syntax_error(text, &at, e.info()));
                break;
            }
        }
    }
    let mut documents = builder.documents.into_iter();
    let document = documents.next();
    if let Some(second) = documents.next() {
        builder.diagnostics.push(
            Diagnostic::error(&second.span, "a tree file holds one YAML document")
                .with_hint("remove the `---` separator, or move this part into its own file"),
        );
    }
    Parsed {
        document,
        diagnostics: builder.diagnostics,
    }
}

fn syntax_error(text: &str, at: &Span, info: &str) -> Diagnostic {
    let d = Diagnostic::error(at, format!("YAML syntax error: {info}"));
    let line = text.lines().nth((at.line as usize).saturating_sub(1));
    if line.is_some_and(|l| l.contains('\t')) {
        d.with_hint("YAML indents with spaces only; this line contains a tab")
    } else {
        d
    }
}

/// A collection being filled.
enum Open {
    Seq(Vec<Yaml>, Span),
    /// Entries so far, and the key waiting for its value.
    Map(Vec<(Key, Yaml)>, Option<Key>, Span),
}

struct Builder {
    file: Arc<str>,
    stack: Vec<Open>,
    documents: Vec<Yaml>,
    diagnostics: Vec<Diagnostic>,
}

impl Builder {
    /// saphyr's markers have 1-based lines and 0-based columns; diagnostics are 1-based.
    fn span(&self, line: usize, col: usize) -> Span {
        Span {
            file: self.file.clone(),
            line: u32::try_from(line.max(1)).unwrap_or(u32::MAX),
            column: u32::try_from(col + 1).unwrap_or(u32::MAX),
        }
    }

    /// Handles one event; `false` stops reading (the error is recorded).
    fn on_event(&mut self, event: Event<'_>, at: Span) -> bool {
        match event {
            Event::Nothing
            | Event::StreamStart
            | Event::StreamEnd
            | Event::DocumentStart(_)
            | Event::DocumentEnd => true,
            Event::Alias(_) => {
                self.diagnostics.push(
                    Diagnostic::error(
                        &at,
                        "YAML aliases (`*name`) are not supported in tree files",
                    )
                    .with_hint("to reuse a part of a tree, declare it under `subtrees:`"),
                );
                false
            }
            Event::SequenceStart(_, tag) => self.open(true, tag.as_deref(), at),
            Event::MappingStart(_, tag) => self.open(false, tag.as_deref(), at),
            Event::SequenceEnd | Event::MappingEnd => match self.stack.pop() {
                Some(Open::Seq(items, span)) => self.insert(Yaml {
                    data: YamlData::Seq(items),
                    span,
                }),
                Some(Open::Map(entries, _, span)) => self.insert(Yaml {
                    data: YamlData::Map(entries),
                    span,
                }),
                None => true,
            },
            Event::Scalar(value, style, _anchor, tag) => {
                if !self.check_tag(tag.as_deref(), &at) {
                    return false;
                }
                let data = scalar(value, style, tag.as_ref());
                match data {
                    Some(data) => self.insert(Yaml { data, span: at }),
                    None => {
                        self.diagnostics.push(Diagnostic::error(
                            &at,
                            "this value does not match its `!!` tag",
                        ));
                        false
                    }
                }
            }
        }
    }

    /// Starts a sequence or a mapping, unless it is tagged or nested too deep.
    fn open(&mut self, is_seq: bool, tag: Option<&Tag>, at: Span) -> bool {
        if !self.check_tag(tag, &at) {
            return false;
        }
        if self.stack.len() >= MAX_DEPTH {
            self.diagnostics.push(
                Diagnostic::error(&at, format!("nesting deeper than {MAX_DEPTH} levels"))
                    .with_hint("split the tree into subtrees"),
            );
            return false;
        }
        self.stack.push(if is_seq {
            Open::Seq(Vec::new(), at)
        } else {
            Open::Map(Vec::new(), None, at)
        });
        true
    }

    /// Core-schema tags (`!!str`) are fine; custom tags mean nothing in a tree file.
    fn check_tag(&mut self, tag: Option<&Tag>, at: &Span) -> bool {
        match tag {
            Some(t) if !t.is_yaml_core_schema() => {
                self.diagnostics.push(
                    Diagnostic::error(
                        at,
                        format!("YAML tag `{}{}` is not supported", t.handle, t.suffix),
                    )
                    .with_hint("remove the tag; values are typed by the ports they go to"),
                );
                false
            }
            _ => true,
        }
    }

    /// Puts a finished value into its parent (or makes it a document).
    fn insert(&mut self, value: Yaml) -> bool {
        match self.stack.last_mut() {
            None => self.documents.push(value),
            Some(Open::Seq(items, _)) => items.push(value),
            Some(Open::Map(entries, pending, _)) => match pending.take() {
                Some(key) => entries.push((key, value)),
                None => {
                    let text = match value.data {
                        YamlData::String(s) => s,
                        YamlData::Bool(b) => b.to_string(),
                        YamlData::Int(i) => i.to_string(),
                        YamlData::Float(f) => f.to_string(),
                        YamlData::Null => "null".to_string(),
                        YamlData::Seq(_) | YamlData::Map(_) => {
                            self.diagnostics.push(
                                Diagnostic::error(&value.span, "a map key must be a plain name")
                                    .with_hint("keys are kinds, parameter names or entry names"),
                            );
                            return false;
                        }
                    };
                    if let Some((first, _)) = entries.iter().find(|(k, _)| k.text == text) {
                        let d = Diagnostic::error(&value.span, format!("duplicate key `{text}`"))
                            .with_note(&first.span, "first given here");
                        self.diagnostics.push(d.with_hint(
                            "a map holds each key once; a node with two children of the same \
                             kind belongs in a list (`- kind: …`)",
                        ));
                    }
                    *pending = Some(Key {
                        text,
                        span: value.span,
                    });
                }
            },
        }
        true
    }
}

/// Resolves a scalar with the YAML 1.2 core schema (saphyr's rules); `None` when a `!!` tag
/// contradicts the text.
fn scalar(value: Cow<'_, str>, style: ScalarStyle, tag: Option<&Cow<'_, Tag>>) -> Option<YamlData> {
    Some(
        match Scalar::parse_from_cow_and_metadata(value, style, tag)? {
            Scalar::Null => YamlData::Null,
            Scalar::Boolean(b) => YamlData::Bool(b),
            Scalar::Integer(i) => YamlData::Int(i),
            Scalar::FloatingPoint(f) => YamlData::Float(f.into_inner()),
            Scalar::String(s) => YamlData::String(s.into_owned()),
        },
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    fn doc(text: &str) -> (Option<Yaml>, Vec<String>) {
        let parsed = parse(text, &Arc::from("t.yaml"));
        (
            parsed.document,
            parsed.diagnostics.iter().map(Diagnostic::short).collect(),
        )
    }

    #[test]
    fn every_key_and_value_has_its_place() {
        let (d, errs) = doc("tree:\n  sequence:\n    - retract\n    - wait: { seconds: 2 }\n");
        assert!(errs.is_empty(), "{errs:?}");
        let d = d.unwrap();
        let map = d.as_map().unwrap();
        assert_eq!((map[0].0.span.line, map[0].0.span.column), (1, 1));
        let seq = map[0].1.get("sequence").unwrap();
        let YamlData::Seq(items) = &seq.data else {
            panic!("{seq:?}")
        };
        assert_eq!((items[0].span.line, items[0].span.column), (3, 7));
        let wait = items[1].get("wait").unwrap();
        let (k, v) = &wait.as_map().unwrap()[0];
        assert_eq!((k.span.line, k.span.column), (4, 15));
        assert_eq!(v.data, YamlData::Int(2));
        assert_eq!((v.span.line, v.span.column), (4, 24));
    }

    #[test]
    fn scalars_follow_the_core_schema() {
        let (d, _) = doc("[1, 2.5, true, ~, x, '3', !!str 4]");
        let YamlData::Seq(items) = d.unwrap().data else {
            panic!()
        };
        let data: Vec<_> = items.into_iter().map(|i| i.data).collect();
        assert_eq!(
            data,
            vec![
                YamlData::Int(1),
                YamlData::Float(2.5),
                YamlData::Bool(true),
                YamlData::Null,
                YamlData::String("x".into()),
                YamlData::String("3".into()),
                YamlData::String("4".into()),
            ]
        );
    }

    #[test]
    fn duplicate_keys_are_reported_with_both_places() {
        let parsed = parse("a: 1\nb: 2\na: 3\n", &Arc::from("t.yaml"));
        assert_eq!(parsed.diagnostics.len(), 1);
        let d = &parsed.diagnostics[0];
        assert_eq!(d.short(), "3:1: duplicate key `a`");
        assert_eq!(d.note.as_ref().map(|n| n.0.line), Some(1));
    }

    #[test]
    fn syntax_errors_aliases_tags_and_depth_are_reported() {
        assert_eq!(doc("a: [1, 2\n").1.len(), 1);
        assert_eq!(
            doc("a: &x 1\nb: *x\n").1,
            vec!["2:4: YAML aliases (`*name`) are not supported in tree files"]
        );
        assert_eq!(
            doc("a: !pose 1\n").1,
            vec!["1:10: YAML tag `!pose` is not supported"]
        );
        let deep = "[".repeat(MAX_DEPTH + 5);
        assert!(doc(&deep).1[0].contains("nesting deeper than"));
        let tabbed = parse("a:\n\tb: 1\n", &Arc::from("t.yaml"));
        assert!(tabbed.diagnostics[0]
            .hint
            .as_deref()
            .unwrap_or("")
            .contains("tab"));
    }

    #[test]
    fn second_document_and_bad_utf8_are_errors() {
        assert_eq!(
            doc("a: 1\n---\nb: 2\n").1,
            vec!["3:1: a tree file holds one YAML document"]
        );
        let err = parse_bytes(b"a: 1\nb: \xff\xfe", &Arc::from("t.yaml"))
            .err()
            .unwrap();
        assert_eq!(err.short(), "2:4: file is not UTF-8 text");
        assert!(doc("").0.is_none());
    }
}
