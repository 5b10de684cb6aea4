//! Diagnostics for tree and tree-test files: what is wrong, where (file:line:column), and how
//! to fix it, rendered like a compiler's error (`error:`, `-->`, the source line, a caret).

use std::collections::BTreeMap;
use std::fmt;
use std::sync::Arc;

use crate::def::Span;
use crate::validate::Problem;

pub use crate::validate::suggest::{closest, did_you_mean};

/// How bad a diagnostic is: errors stop a tree from loading, warnings do not.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Severity {
    /// The file cannot be loaded.
    Error,
    /// Suspicious but loadable.
    Warning,
}

impl Severity {
    /// `error` or `warning`, as rendered.
    pub fn as_str(self) -> &'static str {
        match self {
            Severity::Error => "error",
            Severity::Warning => "warning",
        }
    }
}

/// One problem found in a file.
#[derive(Clone, Debug, PartialEq)]
pub struct Diagnostic {
    /// Whether it stops the load.
    pub severity: Severity,
    /// Where the problem is.
    pub span: Span,
    /// What is wrong, in one line.
    pub message: String,
    /// How to fix it, when there is something better to say than the message.
    pub hint: Option<String>,
    /// A second place that explains the first (e.g. where a duplicate name was first used).
    pub note: Option<Box<(Span, String)>>,
}

impl Diagnostic {
    /// An error at `span`, with no hint or note.
    pub fn error(span: &Span, message: impl Into<String>) -> Self {
        Diagnostic {
            severity: Severity::Error,
            span: span.clone(),
            message: message.into(),
            hint: None,
            note: None,
        }
    }

    /// A warning at `span`, with no hint or note.
    pub fn warning(span: &Span, message: impl Into<String>) -> Self {
        Diagnostic {
            severity: Severity::Warning,
            ..Diagnostic::error(span, message)
        }
    }

    /// An error at `span` breaking one of the rules of `crate::validate`.
    pub(crate) fn problem(span: &Span, problem: Problem) -> Self {
        Diagnostic {
            hint: problem.hint,
            ..Diagnostic::error(span, problem.message)
        }
    }

    /// Adds (or replaces) the hint.
    #[must_use]
    pub fn with_hint(mut self, hint: impl Into<String>) -> Self {
        self.hint = Some(hint.into());
        self
    }

    /// Adds (or replaces) the note: `note` explains the place `span`.
    #[must_use]
    pub fn with_note(mut self, span: &Span, note: impl Into<String>) -> Self {
        self.note = Some(Box::new((span.clone(), note.into())));
        self
    }

    /// Whether the severity is [`Severity::Error`].
    pub fn is_error(&self) -> bool {
        self.severity == Severity::Error
    }

    /// `line:column: message`, the compact form the malformed-tree corpus records.
    pub fn short(&self) -> String {
        format!("{}:{}: {}", self.span.line, self.span.column, self.message)
    }
}

/// The text of every file a load read, so diagnostics can show the offending lines.
#[derive(Clone, Debug, Default)]
pub struct Sources {
    files: BTreeMap<Arc<str>, Arc<str>>,
}

impl Sources {
    /// Records the text of `file` (its display name, as in [`Span::file`]), replacing any earlier
    /// text.
    pub fn insert(&mut self, file: Arc<str>, text: Arc<str>) {
        self.files.insert(file, text);
    }

    /// The text of `file`, when recorded.
    pub fn get(&self, file: &str) -> Option<&str> {
        self.files.get(file).map(|t| &**t)
    }

    /// Adds every file of `other`, its texts replacing these for files in both.
    pub fn merge(&mut self, other: Sources) {
        self.files.extend(other.files);
    }

    /// Renders one diagnostic; the source excerpt is left out when the file is unknown.
    pub fn render(&self, d: &Diagnostic) -> String {
        let mut out = format!("{}: {}\n", d.severity.as_str(), d.message);
        let gutter = d
            .span
            .line
            .max(d.note.as_ref().map_or(0, |n| n.0.line))
            .to_string()
            .len();
        self.excerpt(&mut out, &d.span, None, gutter);
        if let Some(note) = &d.note {
            self.excerpt(&mut out, &note.0, Some(&note.1), gutter);
        }
        if let Some(hint) = &d.hint {
            let pad = " ".repeat(gutter + 1);
            for (i, line) in hint.lines().enumerate() {
                if i == 0 {
                    out.push_str(&format!("{pad}= hint: {line}\n"));
                } else {
                    out.push_str(&format!("{pad}        {line}\n"));
                }
            }
        }
        out
    }

    /// Renders every diagnostic, separated by blank lines, errors and warnings in file order.
    pub fn render_all(&self, diagnostics: &[Diagnostic]) -> String {
        diagnostics
            .iter()
            .map(|d| self.render(d))
            .collect::<Vec<_>>()
            .join("\n")
    }

    fn excerpt(&self, out: &mut String, span: &Span, label: Option<&str>, gutter: usize) {
        let pad = " ".repeat(gutter);
        out.push_str(&format!(
            "{pad}--> {}:{}:{}\n",
            span.file, span.line, span.column
        ));
        let Some(line) = self
            .get(&span.file)
            .and_then(|text| text.lines().nth((span.line as usize).saturating_sub(1)))
        else {
            return;
        };
        let shown: String = line
            .chars()
            .map(|c| if c == '\t' { ' ' } else { c })
            .collect();
        let col = (span.column as usize).saturating_sub(1);
        let width = token_width(&shown, col);
        out.push_str(&format!("{pad} |\n"));
        out.push_str(&format!("{:>gutter$} | {}\n", span.line, shown.trim_end()));
        out.push_str(&format!(
            "{pad} | {}{}{}\n",
            " ".repeat(col),
            "^".repeat(width),
            label.map(|l| format!(" {l}")).unwrap_or_default()
        ));
    }
}

/// How many characters the caret underlines: the word (or quoted string) starting at `col`.
fn token_width(line: &str, col: usize) -> usize {
    let rest: Vec<char> = line.chars().skip(col).collect();
    match rest.first() {
        None => 1,
        Some(&q @ ('"' | '\'')) => rest[1..]
            .iter()
            .position(|&c| c == q)
            .map_or(rest.len(), |end| end + 2),
        Some(_) => rest
            .iter()
            .position(|&c| c.is_whitespace() || matches!(c, ':' | ',' | ']' | '}' | '#'))
            .unwrap_or(rest.len())
            .max(1),
    }
}

/// Everything wrong with a file (or a set of included files), ready to render.
#[derive(Clone, Debug)]
pub struct LoadFailure {
    /// Every diagnostic, errors and warnings, in the order found.
    pub diagnostics: Vec<Diagnostic>,
    /// The text of every file read.
    pub sources: Sources,
}

impl LoadFailure {
    /// The diagnostics that are errors.
    pub fn errors(&self) -> impl Iterator<Item = &Diagnostic> {
        self.diagnostics.iter().filter(|d| d.is_error())
    }
}

impl fmt::Display for LoadFailure {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.sources.render_all(&self.diagnostics))
    }
}

impl std::error::Error for LoadFailure {}

#[cfg(test)]
mod tests {
    use super::*;

    fn span(line: u32, column: u32) -> Span {
        Span {
            file: "trees/a.yaml".into(),
            line,
            column,
        }
    }

    #[test]
    fn renders_like_a_compiler() {
        let mut sources = Sources::default();
        sources.insert(
            "trees/a.yaml".into(),
            "tree:\n  sequnce:\n    - retract\n".into(),
        );
        let d = Diagnostic::error(&span(2, 3), "unknown node kind `sequnce`")
            .with_hint("did you mean `sequence`?");
        assert_eq!(
            sources.render(&d),
            "error: unknown node kind `sequnce`\n \
             --> trees/a.yaml:2:3\n  |\n2 |   sequnce:\n  |   ^^^^^^^\n  = hint: did you mean `sequence`?\n"
        );
    }

    #[test]
    fn renders_a_note_and_a_quoted_token() {
        let mut sources = Sources::default();
        sources.insert("trees/a.yaml".into(), "a: 'x y'\nb: c\n".into());
        let d = Diagnostic::error(&span(1, 4), "m").with_note(&span(2, 1), "first here");
        let text = sources.render(&d);
        assert!(text.contains("1 | a: 'x y'\n  |    ^^^^^\n"), "{text}");
        assert!(text.contains("2 | b: c\n  | ^ first here\n"), "{text}");
    }

    #[test]
    fn unknown_file_renders_without_excerpt() {
        let d = Diagnostic::error(&span(9, 1), "file is empty");
        assert_eq!(
            Sources::default().render(&d),
            "error: file is empty\n --> trees/a.yaml:9:1\n"
        );
    }

    #[test]
    fn suggests_close_names_only() {
        let known = ["sequence", "sequence_with_memory", "fallback", "retry"];
        assert_eq!(closest("sequnce", known)[0], "sequence");
        assert_eq!(did_you_mean("zzz", known), None);
        assert_eq!(
            did_you_mean("fallbak", known).as_deref(),
            Some("did you mean `fallback`?")
        );
    }
}
