//! Port declarations: what a node reads and writes, with types, defaults and docs, so a tree
//! is checked against them when it is loaded (as BehaviorTree.CPP's `providedPorts`).

use crate::value::{FromValue, Value, ValueType};

/// Why a port read or write failed. These are bugs in a tree that load-time checks could not
/// catch (an entry nobody wrote yet, a value of the wrong type written by another node).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum PortError {
    /// The node's spec declares no such port.
    #[error("port `{port}` is not declared by this node")]
    Undeclared {
        /// The port asked for.
        port: String,
    },
    /// The port is bound to an entry that holds no value yet.
    #[error("port `{port}` has no value: blackboard entry `{key}` was never written")]
    Missing {
        /// The port read.
        port: String,
        /// The blackboard entry it is bound to.
        key: String,
    },
    /// The value read or written does not convert to the port's type.
    #[error("port `{port}` expects {expected}, found {found}")]
    WrongType {
        /// The port read or written.
        port: String,
        /// The port's declared type.
        expected: ValueType,
        /// The type of the value found, in words.
        found: String,
    },
    /// A write to an input port.
    #[error("port `{port}` is an input and cannot be written")]
    NotWritable {
        /// The port written.
        port: String,
    },
}

/// Which way data flows through a port.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum PortDirection {
    /// Read by the node: a literal in the tree, or a `$key` reference.
    In,
    /// Written by the node: must be a `$key` reference.
    Out,
    /// Read and written: must be a `$key` reference.
    InOut,
}

impl PortDirection {
    /// The lowercase name used in YAML and the schema (`in`, `out`, `inout`).
    pub fn as_str(self) -> &'static str {
        match self {
            PortDirection::In => "in",
            PortDirection::Out => "out",
            PortDirection::InOut => "inout",
        }
    }
}

/// One declared port of a node kind.
#[derive(Clone, Debug, PartialEq)]
pub struct PortDecl {
    /// The port's name as written in the YAML node.
    pub name: &'static str,
    /// Whether the node reads it, writes it, or both.
    pub direction: PortDirection,
    /// The type of value it carries; a literal is checked against it at load.
    pub ty: ValueType,
    /// Used when the tree does not set the port; `None` with `required == true` makes the
    /// loader report a missing port.
    pub default: Option<Value>,
    /// Whether the tree must set the port (the loader reports it missing otherwise, unless it
    /// has a default).
    pub required: bool,
    /// One line for `sous schema` and error hints.
    pub doc: &'static str,
    /// The numbers a literal may take (numeric ports only); the loader refuses others, and
    /// NaN, with the literal's line and column.
    pub bounds: Option<Bounds>,
    /// The words a literal string may be (string ports only); the loader refuses others.
    pub choices: Option<Choices>,
    /// What a literal string is, beyond its type: the loader checks it as such.
    pub literal: LiteralKind,
}

/// The values a string port takes: one of `values`, or (`joined`) several of them joined by
/// `|` (`through|on_board`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Choices {
    /// The allowed words.
    pub values: &'static [&'static str],
    /// Whether several words joined by `|` are allowed.
    pub joined: bool,
}

impl Choices {
    /// The words of `s` that are not among the choices (all of `s` when not joined).
    pub fn unknown<'s>(&self, s: &'s str) -> Vec<&'s str> {
        let words: Vec<&str> = if self.joined {
            s.split('|').map(str::trim).collect()
        } else {
            vec![s]
        };
        words
            .into_iter()
            .filter(|w| !self.values.contains(w))
            .collect()
    }
}

/// What a literal string port holds.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum LiteralKind {
    /// Text.
    #[default]
    Text,
    /// A boolean expression over blackboard entries (`check`'s `expr`): parsed at load, its
    /// entry names read.
    Expression,
    /// The name of the blackboard entry the node writes (`set_blackboard`'s `key`).
    EntryWritten,
    /// A script (`script`'s `code`): parsed at load, the entries it reads and assigns
    /// recorded.
    Script,
}

/// The range of a numeric port: `min` (inclusive or not), and one sentinel allowed outside it
/// (`-1` for "forever" counts).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Bounds {
    /// The lower bound.
    pub min: f64,
    /// Whether `min` itself is allowed.
    pub min_inclusive: bool,
    /// One value allowed below `min` (`-1` for "forever"), if any.
    pub sentinel: Option<f64>,
}

impl Bounds {
    /// Whether `x` is allowed.
    pub fn admits(&self, x: f64) -> bool {
        if self.sentinel == Some(x) {
            return true;
        }
        if self.min_inclusive {
            x >= self.min
        } else {
            x > self.min
        }
    }

    /// `≥ 0`, `> 0`, `≥ 1 or -1`: the range in words, for errors and docs.
    pub fn words(&self) -> String {
        let op = if self.min_inclusive { "≥" } else { ">" };
        match self.sentinel {
            Some(s) => format!("{op} {} or {s}", self.min),
            None => format!("{op} {}", self.min),
        }
    }
}

impl PortDecl {
    /// A required input port.
    pub fn input(name: &'static str, ty: ValueType, doc: &'static str) -> Self {
        PortDecl {
            name,
            direction: PortDirection::In,
            ty,
            default: None,
            required: true,
            doc,
            bounds: None,
            choices: None,
            literal: LiteralKind::Text,
        }
    }

    /// An output port; optional unless marked [`PortDecl::required`].
    pub fn output(name: &'static str, ty: ValueType, doc: &'static str) -> Self {
        PortDecl {
            name,
            direction: PortDirection::Out,
            ty,
            default: None,
            required: false,
            doc,
            bounds: None,
            choices: None,
            literal: LiteralKind::Text,
        }
    }

    /// An in-out port (must be bound to a blackboard entry).
    pub fn inout(name: &'static str, ty: ValueType, doc: &'static str) -> Self {
        PortDecl {
            name,
            direction: PortDirection::InOut,
            ty,
            default: None,
            required: true,
            doc,
            bounds: None,
            choices: None,
            literal: LiteralKind::Text,
        }
    }

    /// Gives the port a default value, which also makes it optional.
    #[must_use]
    pub fn default(mut self, value: impl Into<Value>) -> Self {
        self.default = Some(value.into());
        self.required = false;
        self
    }

    /// Makes the port optional without a default (the node handles absence).
    #[must_use]
    pub fn optional(mut self) -> Self {
        self.required = false;
        self
    }

    /// Makes the port required.
    #[must_use]
    pub fn required(mut self) -> Self {
        self.required = true;
        self
    }

    /// Literals must be at least `min`.
    #[must_use]
    pub fn at_least(self, min: f64) -> Self {
        self.lower_bound(min, true)
    }

    /// Literals must be greater than `min`.
    #[must_use]
    pub fn above(self, min: f64) -> Self {
        self.lower_bound(min, false)
    }

    fn lower_bound(mut self, min: f64, min_inclusive: bool) -> Self {
        self.bounds = Some(Bounds {
            min,
            min_inclusive,
            sentinel: None,
        });
        self
    }

    /// Literals must be one of `values`.
    #[must_use]
    pub fn one_of(mut self, values: &'static [&'static str]) -> Self {
        self.choices = Some(Choices {
            values,
            joined: false,
        });
        self
    }

    /// Literals must be one or several of `values`, joined by `|`.
    #[must_use]
    pub fn some_of(mut self, values: &'static [&'static str]) -> Self {
        self.choices = Some(Choices {
            values,
            joined: true,
        });
        self
    }

    /// Says what a literal string of this port is, for the loader to check.
    #[must_use]
    pub fn literal(mut self, kind: LiteralKind) -> Self {
        self.literal = kind;
        self
    }

    /// `value` is also allowed, outside the bounds (call after `at_least` or `above`).
    #[must_use]
    pub fn or_exactly(mut self, value: f64) -> Self {
        if let Some(b) = self.bounds.as_mut() {
            b.sentinel = Some(value);
        }
        self
    }
}

/// A port's value read as `T`: `None` stays `None`, a value of another type is `WrongType`.
pub(crate) fn typed<T: FromValue>(
    port: &str,
    value: Option<Value>,
) -> Result<Option<T>, PortError> {
    match value {
        None => Ok(None),
        Some(v) => T::from_owned(v)
            .map(Some)
            .map_err(|v| PortError::WrongType {
                port: port.to_string(),
                expected: T::TYPE,
                found: v.to_string(),
            }),
    }
}
