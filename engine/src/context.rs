//! The tick context a leaf node gets: the world, the simulation time, and typed access to its
//! ports (resolved through the node's bindings to literals or blackboard entries).

use crate::tree::Tables;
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

/// How a context reaches the ports of the node being ticked. The tree implements it over the
/// node's bindings and its scope's blackboard; tests of single nodes can implement it on a map.
pub trait PortIo {
    /// The value bound to `port` (literal, blackboard entry or declared default), or `None`
    /// when an optional port is unset.
    fn read(&self, port: &str) -> Result<Option<Value>, PortError>;

    /// Writes `value` to the blackboard entry `port` is bound to. Writing an unbound optional
    /// output is a no-op.
    fn write(&mut self, port: &str, value: Value) -> Result<(), PortError>;
}

/// What a leaf node sees while it is ticked or halted.
pub struct TickContext<'a, W> {
    world: &'a mut W,
    time: f64,
    node_name: NodeName<'a>,
    ports: &'a mut dyn PortIo,
    /// A `Box<str>` rather than a `String`: its None is a null pointer, cheaper to set and
    /// test on every tick than a `String`'s.
    failure_reason: Option<Box<str>>,
}

/// Where a context finds its node's name: given to [`TickContext::new`], or the node's row in
/// a built tree's tables, read only when asked for (few ticks ask, and reading it on every
/// tick would touch one more cache line).
#[derive(Clone, Copy)]
enum NodeName<'a> {
    Given(&'a str),
    Row(&'a Tables, u32),
}

impl<'a, W> TickContext<'a, W> {
    pub fn new(world: &'a mut W, time: f64, node_name: &'a str, ports: &'a mut dyn PortIo) -> Self {
        Self::named(world, time, NodeName::Given(node_name), ports)
    }

    /// The context of the node at pre-order position `index` of the tree whose tables these
    /// are.
    pub(crate) fn for_node(
        world: &'a mut W,
        time: f64,
        tables: &'a Tables,
        index: u32,
        ports: &'a mut dyn PortIo,
    ) -> Self {
        Self::named(world, time, NodeName::Row(tables, index), ports)
    }

    fn named(
        world: &'a mut W,
        time: f64,
        node_name: NodeName<'a>,
        ports: &'a mut dyn PortIo,
    ) -> Self {
        TickContext {
            world,
            time,
            node_name,
            ports,
            failure_reason: None,
        }
    }

    /// The world the node acts on.
    pub fn world(&mut self) -> &mut W {
        self.world
    }

    /// Simulation time in seconds.
    pub fn time(&self) -> f64 {
        self.time
    }

    /// The node's name (or its path when unnamed), for messages.
    pub fn node_name(&self) -> &str {
        match self.node_name {
            NodeName::Given(name) => name,
            NodeName::Row(tables, index) => tables.id(index),
        }
    }

    /// Reads a required input port as `T`.
    pub fn input<T: FromValue>(&self, port: &str) -> Result<T, PortError> {
        match self.input_opt(port)? {
            Some(v) => Ok(v),
            None => Err(PortError::Missing {
                port: port.to_string(),
                key: port.to_string(),
            }),
        }
    }

    /// Reads an optional input port as `T`; `None` when it is unset and has no default.
    pub fn input_opt<T: FromValue>(&self, port: &str) -> Result<Option<T>, PortError> {
        match self.ports.read(port)? {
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

    /// Writes an output port.
    pub fn set_output(&mut self, port: &str, value: impl Into<Value>) -> Result<(), PortError> {
        self.ports.write(port, value.into())
    }

    /// Records why the node fails and returns `Status::Failure`, so that the reason reaches
    /// the trace and the report: `return ctx.fail("force_limit: 31.2 N > 30 N")`.
    pub fn fail(&mut self, reason: impl Into<String>) -> crate::Status {
        self.failure_reason = Some(reason.into().into_boxed_str());
        crate::Status::Failure
    }

    /// The reason given to [`TickContext::fail`] during this call, taken by the tree.
    pub fn take_failure_reason(&mut self) -> Option<String> {
        self.failure_reason.take().map(String::from)
    }

    /// The reason given to [`TickContext::fail`], once the call is over (nothing is left to
    /// reset, unlike with `take_failure_reason`).
    pub(crate) fn into_failure_reason(self) -> Option<Box<str>> {
        self.failure_reason
    }
}
