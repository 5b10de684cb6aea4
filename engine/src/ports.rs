//! Port declarations: what a node reads and writes, with types, defaults and docs, so a tree
//! is checked against them when it is loaded (as BehaviorTree.CPP's `providedPorts`).

use crate::value::{FromValue, Value, ValueType};

/// Why a port read or write failed. These are bugs in a tree that load-time checks could not
/// catch (an entry nobody wrote yet, a value of the wrong type written by another node).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum PortError {
    #[error("port `{port}` is not declared by this node")]
    Undeclared { port: String },
    #[error("port `{port}` has no value: blackboard entry `{key}` was never written")]
    Missing { port: String, key: String },
    #[error("port `{port}` expects {expected}, found {found}")]
    WrongType {
        port: String,
        expected: ValueType,
        found: String,
    },
    #[error("port `{port}` is an input and cannot be written")]
    NotWritable { port: String },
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
    pub name: &'static str,
    pub direction: PortDirection,
    pub ty: ValueType,
    /// Used when the tree does not set the port; `None` with `required == true` makes the
    /// loader report a missing port.
    pub default: Option<Value>,
    pub required: bool,
    pub doc: &'static str,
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
        }
    }

    /// Gives the port a default value, which also makes it optional.
    pub fn default(mut self, value: impl Into<Value>) -> Self {
        self.default = Some(value.into());
        self.required = false;
        self
    }

    /// Makes the port optional without a default (the node handles absence).
    pub fn optional(mut self) -> Self {
        self.required = false;
        self
    }

    /// Makes the port required.
    pub fn required(mut self) -> Self {
        self.required = true;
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
        Some(v) => T::from_value(&v)
            .map(Some)
            .ok_or_else(|| PortError::WrongType {
                port: port.to_string(),
                expected: T::TYPE,
                found: v.to_string(),
            }),
    }
}
