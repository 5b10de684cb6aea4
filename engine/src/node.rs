//! What a leaf node implements (the lifecycle of BehaviorTree.CPP's StatefulActionNode) and
//! how a node kind describes itself to the registry, the loader and `sous schema`.

use crate::ports::PortDecl;
use crate::status::Status;

pub use crate::context::TickContext;

/// The family a node kind belongs to; decides how the YAML value of the node is read.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Category {
    /// A list of children (or a map with `name` and `children`).
    Control,
    /// A map with `child` and parameters.
    Decorator,
    /// A leaf that acts and may stay Running over many ticks.
    Action,
    /// A leaf that answers Success or Failure at once and changes nothing in the world.
    Condition,
}

/// A capability of the world a node needs to run. A tree test that does not mock such a node
/// and does not run with `world: sim` fails with a message naming the capability.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Capability {
    /// The robot: the node moves it or reads its sensors.
    Robot,
    /// The camera: the node takes images to perceive the scene.
    Camera,
}

/// The static description of a node kind: its YAML name, family, ports and documentation.
#[derive(Clone, Debug)]
pub struct NodeSpec {
    /// snake_case kind as written in YAML (`reach_until_contact`).
    pub kind: &'static str,
    /// Which family the kind belongs to.
    pub category: Category,
    /// Declared ports, in declaration order.
    pub ports: Vec<PortDecl>,
    /// World capabilities the node uses (empty for pure logic).
    pub needs: Vec<Capability>,
    /// One or two sentences for `sous schema` and error hints.
    pub doc: &'static str,
}

impl NodeSpec {
    /// A spec with no ports and no capabilities; add them with [`NodeSpec::port`] and
    /// [`NodeSpec::needs`].
    pub fn new(kind: &'static str, category: Category, doc: &'static str) -> Self {
        NodeSpec {
            kind,
            category,
            ports: Vec::new(),
            needs: Vec::new(),
            doc,
        }
    }

    /// Declares one more port.
    #[must_use]
    pub fn port(mut self, port: PortDecl) -> Self {
        self.ports.push(port);
        self
    }

    /// Declares one more capability the node needs.
    #[must_use]
    pub fn needs(mut self, capability: Capability) -> Self {
        self.needs.push(capability);
        self
    }

    /// The declared port called `name`, if any.
    pub fn find_port(&self, name: &str) -> Option<&PortDecl> {
        self.ports.iter().find(|p| p.name == name)
    }
}

/// A leaf node's behaviour. The engine calls `on_start` on the first tick of an activation,
/// `on_running` on later ticks while it returned Running, and `on_halted` exactly once when a
/// running node is interrupted. Returning Success or Failure ends the activation.
///
/// `W` is the world the node acts on (the simulated cell, a real robot, or a test double).
pub trait Action<W>: Send {
    /// Called on the first tick of an activation; a condition answers here and only here.
    fn on_start(&mut self, ctx: &mut TickContext<'_, W>) -> Status;

    /// Called on ticks after `on_start` returned Running. Conditions never get here.
    fn on_running(&mut self, ctx: &mut TickContext<'_, W>) -> Status {
        let _ = ctx;
        Status::Success
    }

    /// The node was Running and its parent halted it: stop what it set going in the world.
    fn on_halted(&mut self, ctx: &mut TickContext<'_, W>) {
        let _ = ctx;
    }
}
