//! BehaviorTree.CPP v4 XML in and out: `import` reads XML into a `TreeDef` (and YAML text),
//! `export` writes a loaded tree as XML with a `<TreeNodesModel>` Groot2 can open. This module
//! holds what both directions share: which BT.CPP node is which sous kind, how their
//! attributes map to ports, names in either spelling, and the two script dialects.

pub mod export;
pub mod import;

use crate::def::Span;
use crate::node::Category;

/// How an XML attribute's text becomes a port's value and back.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Conv {
    /// The text is the value (typed by the port).
    Same,
    /// Milliseconds in XML, seconds in sous.
    Millis,
    /// An entry's name: `{key}` or `key` in XML, `key` (no `$`) in sous.
    EntryName,
    /// A boolean expression, in each side's dialect.
    Expression,
    /// A script, in each side's dialect.
    Script,
    /// A status: `FAILURE` in XML, `failure` in sous.
    Status,
}

/// One XML attribute of a built-in and the sous port it binds.
pub(crate) struct PortMap {
    pub(crate) xml: &'static str,
    pub(crate) port: &'static str,
    pub(crate) conv: Conv,
}

/// A BT.CPP built-in with a sous equivalent. The first entry of a kind is what `export`
/// writes; later ones (`SequenceStar`, `AsyncSequence`) are only read.
pub(crate) struct Builtin {
    pub(crate) xml: &'static str,
    pub(crate) kind: &'static str,
    pub(crate) ports: &'static [PortMap],
}

const fn port(xml: &'static str, port: &'static str, conv: Conv) -> PortMap {
    PortMap { xml, port, conv }
}

const fn same(name: &'static str) -> PortMap {
    port(name, name, Conv::Same)
}

pub(crate) const BUILTINS: &[Builtin] = &[
    b("Sequence", "sequence", &[]),
    b("SequenceWithMemory", "sequence_with_memory", &[]),
    b("ReactiveSequence", "reactive_sequence", &[]),
    b("Fallback", "fallback", &[]),
    b("ReactiveFallback", "reactive_fallback", &[]),
    b(
        "Parallel",
        "parallel",
        &[same("success_count"), same("failure_count")],
    ),
    b("ParallelAll", "parallel_all", &[same("max_failures")]),
    b("TryCatch", "try_catch", &[]),
    b("IfThenElse", "if_then_else", &[]),
    b("WhileDoElse", "while_do_else", &[]),
    b("Inverter", "inverter", &[]),
    b("ForceSuccess", "force_success", &[]),
    b("ForceFailure", "force_failure", &[]),
    b(
        "RetryUntilSuccessful",
        "retry",
        &[port("num_attempts", "attempts", Conv::Same)],
    ),
    b(
        "Repeat",
        "repeat",
        &[port("num_cycles", "count", Conv::Same)],
    ),
    b("KeepRunningUntilFailure", "keep_running_until_failure", &[]),
    b(
        "Timeout",
        "timeout",
        &[port("msec", "seconds", Conv::Millis)],
    ),
    b(
        "Delay",
        "delay",
        &[port("delay_msec", "seconds", Conv::Millis)],
    ),
    b("RunOnce", "run_once", &[same("then_skip")]),
    b(
        "Precondition",
        "precondition",
        &[
            port("if", "if", Conv::Expression),
            port("else", "else", Conv::Status),
        ],
    ),
    b("AlwaysSuccess", "always_success", &[]),
    b("AlwaysFailure", "always_failure", &[]),
    b("Sleep", "wait", &[port("msec", "seconds", Conv::Millis)]),
    b(
        "SetBlackboard",
        "set_blackboard",
        &[port("output_key", "key", Conv::EntryName), same("value")],
    ),
    b(
        "UnsetBlackboard",
        "unset_blackboard",
        &[port("key", "key", Conv::EntryName)],
    ),
    b("LoopString", "loop", LOOP_PORTS),
    b("Script", "script", &[port("code", "code", Conv::Script)]),
    b(
        "ScriptCondition",
        "script_condition",
        &[port("code", "code", Conv::Script)],
    ),
    // Read only: BT.CPP's older or asynchronous spellings of the same nodes. sous ticks
    // children synchronously, so the async variants behave as the plain ones.
    b("SequenceStar", "sequence_with_memory", &[]),
    b("AsyncSequence", "sequence", &[]),
    b("AsyncFallback", "fallback", &[]),
    // `export` picks one of these by the type of the queue's elements.
    b("LoopInt", "loop", LOOP_PORTS),
    b("LoopDouble", "loop", LOOP_PORTS),
    b("LoopBool", "loop", LOOP_PORTS),
];

const LOOP_PORTS: &[PortMap] = &[
    same("queue"),
    same("value"),
    port("if_empty", "if_empty", Conv::Status),
];

const fn b(xml: &'static str, kind: &'static str, ports: &'static [PortMap]) -> Builtin {
    Builtin { xml, kind, ports }
}

/// BT.CPP 4.10's built-ins that sous has no kind for, with their family: the importer keeps
/// them by name, as it does custom nodes.
pub(crate) const LACKING: &[(&str, Category)] = &[
    ("TryCatch", Category::Control),
    ("SkipUnlessUpdated", Category::Decorator),
    ("WaitValueUpdate", Category::Decorator),
    ("WasEntryUpdated", Category::Condition),
];

/// BT.CPP's `SwitchN` nodes go up to six cases.
pub(crate) const MAX_SWITCH_CASES: usize = 6;

pub(crate) fn by_xml(name: &str) -> Option<&'static Builtin> {
    BUILTINS.iter().find(|b| b.xml == name)
}

pub(crate) fn by_kind(kind: &str) -> Option<&'static Builtin> {
    BUILTINS.iter().find(|b| b.kind == kind)
}

/// A message of the importer or exporter about a place in a file.
#[derive(Clone, Debug, PartialEq)]
pub struct Note {
    /// The place in the XML (import) or YAML (export) file the note concerns.
    pub span: Span,
    /// What is wrong or approximated.
    pub message: String,
    /// An error stops the translation; the others are warnings (what could not be mapped).
    pub error: bool,
}

impl std::fmt::Display for Note {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "{}: {}:{}:{}: {}",
            if self.error { "error" } else { "warning" },
            self.span.file,
            self.span.line,
            self.span.column,
            self.message
        )
    }
}

/// `ApproachObject` → `approach_object`, `IsHTTPReady` → `is_http_ready`; anything but
/// letters and digits becomes `_`.
pub fn snake_case(name: &str) -> String {
    let chars: Vec<char> = name.chars().collect();
    let mut out = String::new();
    for (i, &c) in chars.iter().enumerate() {
        if c.is_ascii_uppercase() {
            let prev = i.checked_sub(1).map(|j| chars[j]);
            let next = chars.get(i + 1).copied();
            let boundary = match prev {
                Some(p) if p.is_ascii_lowercase() || p.is_ascii_digit() => true,
                Some(p) if p.is_ascii_uppercase() => next.is_some_and(|n| n.is_ascii_lowercase()),
                _ => false,
            };
            if boundary && !out.ends_with('_') {
                out.push('_');
            }
            out.push(c.to_ascii_lowercase());
        } else if c.is_ascii_alphanumeric() {
            out.push(c);
        } else if !out.ends_with('_') {
            out.push('_');
        }
    }
    let trimmed = out.trim_matches('_');
    let mut out = trimmed.to_string();
    if out.is_empty() || out.starts_with(|c: char| c.is_ascii_digit()) {
        out.insert(0, 'n');
        if out.len() > 1 {
            out.insert(1, '_');
        }
    }
    out
}

/// `reach_until_contact` → `ReachUntilContact` (the inverse of [`snake_case`] for kinds).
pub fn camel_case(kind: &str) -> String {
    kind.split('_')
        .map(|w| {
            let mut cs = w.chars();
            match cs.next() {
                Some(c) => c.to_ascii_uppercase().to_string() + cs.as_str(),
                None => String::new(),
            }
        })
        .collect()
}

/// BT.CPP script text → evalexpr: `:=` becomes `=` (sous creates an entry on its first
/// write), single-quoted strings become double-quoted, the root-blackboard prefix `@` is
/// dropped (see `script_globals`). The rest of BT.CPP's operators are evalexpr's too; what
/// is not (`?:`, enums) is left for the loader to refuse.
pub fn script_from_btcpp(code: &str) -> String {
    let mut out = String::with_capacity(code.len());
    let mut chars = code.chars().peekable();
    while let Some(c) = chars.next() {
        match c {
            '\'' => {
                out.push('"');
                for s in chars.by_ref() {
                    match s {
                        '\'' => break,
                        '"' | '\\' => {
                            out.push('\\');
                            out.push(s);
                        }
                        _ => out.push(s),
                    }
                }
                out.push('"');
            }
            '"' => {
                out.push('"');
                for s in chars.by_ref() {
                    out.push(s);
                    if s == '"' {
                        break;
                    }
                }
            }
            ':' if chars.peek() == Some(&'=') => {
                chars.next();
                out.push('=');
            }
            '@' if chars
                .peek()
                .is_some_and(|n| n.is_ascii_alphabetic() || *n == '_') => {}
            _ => out.push(c),
        }
    }
    out
}

/// The entries a BT.CPP script names with `@` (the root blackboard, seen from any subtree).
pub(crate) fn script_globals(code: &str) -> Vec<String> {
    let mut out: Vec<String> = Vec::new();
    let mut in_string = false;
    for (i, c) in code.char_indices() {
        match c {
            '\'' => in_string = !in_string,
            '@' if !in_string => {
                let rest = &code[i + 1..];
                let end = rest
                    .find(|ch: char| !(ch.is_ascii_alphanumeric() || ch == '_'))
                    .unwrap_or(rest.len());
                if end > 0 && !out.iter().any(|k| k == &rest[..end]) {
                    out.push(rest[..end].to_string());
                }
            }
            _ => {}
        }
    }
    out
}

/// evalexpr → BT.CPP script text: a plain `=` becomes `:=` (which creates the entry when
/// missing, as a sous write does), double-quoted strings become single-quoted.
pub fn script_to_btcpp(code: &str) -> String {
    let mut out = String::with_capacity(code.len() + 8);
    let mut prev: Option<char> = None;
    let mut chars = code.chars().peekable();
    while let Some(c) = chars.next() {
        match c {
            '"' => {
                out.push('\'');
                while let Some(s) = chars.next() {
                    match s {
                        '\\' => {
                            if let Some(e) = chars.next() {
                                out.push(e);
                            }
                        }
                        '"' => break,
                        _ => out.push(s),
                    }
                }
                out.push('\'');
            }
            '=' if chars.peek() != Some(&'=')
                && !matches!(
                    prev,
                    Some('=' | '!' | '<' | '>' | '+' | '-' | '*' | '/' | '%' | '^' | '&' | '|')
                ) =>
            {
                out.push_str(":=");
            }
            _ => out.push(c),
        }
        prev = Some(c);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_convert_both_ways() {
        for (camel, snake) in [
            ("ApproachObject", "approach_object"),
            ("IsHTTPReady", "is_http_ready"),
            ("SaySomething2", "say_something2"),
            ("ReachUntilContact", "reach_until_contact"),
            ("Foo2Bar", "foo2_bar"),
        ] {
            assert_eq!(snake_case(camel), snake);
        }
        assert_eq!(camel_case("reach_until_contact"), "ReachUntilContact");
        assert_eq!(snake_case(&camel_case("foo2_bar")), "foo2_bar");
        assert_eq!(snake_case("my-tree 1"), "my_tree_1");
        assert_eq!(snake_case("3d"), "n_3d");
    }

    #[test]
    fn scripts_translate_both_ways() {
        assert_eq!(
            script_from_btcpp("msg := 'say \"hi\"'; n = n + 1; ok = n >= 2"),
            "msg = \"say \\\"hi\\\"\"; n = n + 1; ok = n >= 2"
        );
        assert_eq!(
            script_to_btcpp("a = \"x\"; b += 1; c = a == \"x\" && b != 2"),
            "a := 'x'; b += 1; c := a == 'x' && b != 2"
        );
        assert_eq!(
            script_from_btcpp(&script_to_btcpp("a = 1; b <= a")),
            "a = 1; b <= a"
        );
    }
}
