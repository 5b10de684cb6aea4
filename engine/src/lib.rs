//! sous-engine: the behaviour-tree core of sous. Generic over the world a tree acts on; knows
//! nothing of robots, cameras or physics.

#![warn(missing_docs)]

pub mod bench;
mod bindings;
pub mod blackboard;
pub mod btcpp;
pub mod clock;
pub mod context;
pub mod def;
mod expr;
pub mod node;
mod node_cx;
mod nodes;
pub mod observer;
pub mod ports;
pub mod registry;
pub mod runner;
pub mod status;
pub mod testing;
mod tick;
pub mod tree;
mod validate;
pub mod value;
pub mod world;
pub mod yaml;

pub use blackboard::{Blackboard, TypeMismatch};
pub use clock::Clock;
pub use context::{PortError, PortIo, TickContext};
pub use def::{Condition, ConditionKind, NodeDef, Param, ParamValue, Span, SubtreeDef, TreeDef};
pub use node::{Action, Capability, Category, NodeSpec};
pub use observer::{BlackboardWrite, Observer, Transition};
pub use ports::{Bounds, Choices, LiteralKind, PortDecl, PortDirection};
pub use registry::{ActionBuilder, Registry, RegistryError};
pub use runner::{RunOutcome, Runner, RunnerError, Stop};
pub use status::Status;
pub use tree::{BuildError, Failure, NodeView, Override, Tree};
pub use value::{FromValue, Pose, Value, ValueType};
pub use world::{World, WorldError};
