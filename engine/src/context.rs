//! The tick context a leaf node gets: the world, the simulation time, and typed access to its
//! ports (resolved through the node's bindings to literals or blackboard entries).

use crate::bindings::NodePorts;
use crate::ports::typed;
pub use crate::ports::PortError;
use crate::value::{FromValue, Value};

/// How a context reaches the ports of the node being ticked. The tree implements it over the
/// node's bindings and its scope's blackboard; tests of single nodes can implement it on a map.
pub trait PortIo {
    /// The value bound to `port` (literal, blackboard entry or declared default), or `None`
    /// when an optional port is unset.
    fn read(&self, port: &str) -> Result<Option<Value>, PortError>;

    /// Field `field` of the map bound to `port` (`None` when the port is unset). The default
    /// reads the whole value; a tree's bindings copy the field alone.
    fn read_field(&self, port: &str, field: &str) -> Result<Option<Value>, PortError> {
        match self.read(port)? {
            None => Ok(None),
            Some(v) => v.field(field).map(Some).ok_or_else(|| PortError::Missing {
                port: port.to_string(),
                key: format!("{port}.{field}"),
            }),
        }
    }

    /// Writes `value` to the blackboard entry `port` is bound to. Writing an unbound optional
    /// output is a no-op.
    fn write(&mut self, port: &str, value: Value) -> Result<(), PortError>;
}

/// What a leaf node sees while it is ticked or halted.
pub struct TickContext<'a, W> {
    world: &'a mut W,
    node: NodeIo<'a>,
    /// What the call leaves besides its status. Almost every call leaves nothing, so both
    /// kinds of leftover share one pointer, kept here so that the tree tests it right after
    /// the call without going through the port table.
    leftovers: Option<Box<Leftovers>>,
}

/// What a call left besides its status.
#[derive(Default)]
pub(crate) struct Leftovers {
    /// The reason given to [`TickContext::fail`] (the latest).
    pub(crate) reason: Option<String>,
    /// For a node of a tree, the first port write that failed.
    pub(crate) write_error: Option<PortError>,
}

/// Where a context finds the time, the node's name and its ports.
enum NodeIo<'a> {
    /// A node of a built tree: everything is read from the tree when asked for, so that a
    /// tick builds no more than two pointers.
    Tree(NodePorts<'a>),
    /// Given to [`TickContext::new`]; boxed, so that the tree's variant needs no tag of its
    /// own beside its two pointers (a null first pointer tells the variants apart).
    Given(Box<Given<'a>>),
}

struct Given<'a> {
    time: f64,
    node_name: &'a str,
    ports: &'a mut dyn PortIo,
}

impl<'a, W> TickContext<'a, W> {
    /// A context for ticking a leaf outside a built tree (unit tests of actions): `time` is the
    /// simulation time in seconds, `node_name` what [`TickContext::node_name`] answers, `ports`
    /// where port reads and writes go.
    pub fn new(world: &'a mut W, time: f64, node_name: &'a str, ports: &'a mut dyn PortIo) -> Self {
        let given = Given {
            time,
            node_name,
            ports,
        };
        TickContext {
            world,
            node: NodeIo::Given(Box::new(given)),
            leftovers: None,
        }
    }

    /// The context of a node of a built tree.
    pub(crate) fn for_node(world: &'a mut W, node: NodePorts<'a>) -> Self {
        TickContext {
            world,
            node: NodeIo::Tree(node),
            leftovers: None,
        }
    }

    /// The world the node acts on.
    pub fn world(&mut self) -> &mut W {
        self.world
    }

    /// Simulation time in seconds.
    pub fn time(&self) -> f64 {
        match &self.node {
            NodeIo::Tree(node) => node.time(),
            NodeIo::Given(given) => given.time,
        }
    }

    /// The node's name (or its path when unnamed), for messages.
    pub fn node_name(&self) -> &str {
        match &self.node {
            NodeIo::Tree(node) => node.node_name(),
            NodeIo::Given(given) => given.node_name,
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
        let value = match &self.node {
            NodeIo::Tree(node) => node.read(port)?,
            NodeIo::Given(given) => given.ports.read(port)?,
        };
        typed(port, value)
    }

    /// Reads field `field` of the map-valued input port `port` as `T`, copying only that field:
    /// for a node that reads one number of a large map every tick.
    pub fn input_field<T: FromValue>(&self, port: &str, field: &str) -> Result<T, PortError> {
        let value = match &self.node {
            NodeIo::Tree(node) => node.read_field(port, field)?,
            NodeIo::Given(given) => given.ports.read_field(port, field)?,
        };
        typed(port, value)?.ok_or_else(|| PortError::Missing {
            port: port.to_string(),
            key: port.to_string(),
        })
    }

    /// Writes an output port.
    pub fn set_output(&mut self, port: &str, value: impl Into<Value>) -> Result<(), PortError> {
        let value = value.into();
        match &mut self.node {
            NodeIo::Tree(node) => {
                let result = node.write(port, value);
                // Remembered so the tree fails the node even if the action ignores the error.
                if let Err(e) = &result {
                    self.leftovers()
                        .write_error
                        .get_or_insert_with(|| e.clone());
                }
                result
            }
            NodeIo::Given(given) => given.ports.write(port, value),
        }
    }

    /// Records why the node fails and returns `Status::Failure`, so that the reason reaches
    /// the trace and the report: `return ctx.fail("force_limit: 31.2 N > 30 N")`.
    pub fn fail(&mut self, reason: impl Into<String>) -> crate::Status {
        self.leftovers().reason = Some(reason.into());
        crate::Status::Failure
    }

    /// The reason given to [`TickContext::fail`] during this call, taken by the tree.
    pub fn take_failure_reason(&mut self) -> Option<String> {
        self.leftovers.as_mut().and_then(|l| l.reason.take())
    }

    fn leftovers(&mut self) -> &mut Leftovers {
        self.leftovers.get_or_insert_with(Box::default)
    }

    /// What the call left, taken by the tree once it is over.
    pub(crate) fn take_leftovers(&mut self) -> Option<Box<Leftovers>> {
        self.leftovers.take()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::testing::MapPorts;

    #[test]
    fn a_given_context_reads_writes_and_keeps_the_failure_reason() {
        let mut ports = MapPorts::default();
        ports.0.insert("speed".into(), Value::Float(0.5));
        let mut world = ();
        let mut ctx = TickContext::new(&mut world, 1.25, "probe", &mut ports);
        assert_eq!((ctx.time(), ctx.node_name()), (1.25, "probe"));
        assert_eq!(ctx.input::<f64>("speed"), Ok(0.5));
        assert_eq!(ctx.set_output("done", true), Ok(()));
        assert_eq!(ctx.take_failure_reason(), None);
        assert_eq!(ctx.fail("too slow"), crate::Status::Failure);
        assert_eq!(ctx.take_failure_reason().as_deref(), Some("too slow"));
        assert_eq!(ctx.take_failure_reason(), None);
        drop(ctx);
        assert_eq!(ports.0.get("done"), Some(&Value::Bool(true)));
    }
}
