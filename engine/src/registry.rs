//! The node registry: every node kind a tree may use, with its declaration (`NodeSpec`) and how
//! to build it. Built-ins come with `Registry::new()`; crates add their actions with
//! `register_action`. The loader, `sous schema` and the tree builder all read the same specs.

use std::collections::BTreeMap;
use std::sync::Arc;

use crate::def::NodeDef;
use crate::node::{Action, Category, NodeSpec};
use crate::nodes::{self, BuiltinBuilder};

/// Builds one instance of a user action from its definition (parameters are read through
/// ports at tick time; the definition is there for build-time choices).
pub type ActionBuilder<W> =
    dyn Fn(&NodeDef) -> Result<Box<dyn Action<W>>, String> + Send + Sync + 'static;

/// A registration the registry refused.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum RegistryError {
    /// The kind was already registered (built-in or user).
    #[error("node kind `{0}` is already registered")]
    Duplicate(String),
    /// Only actions and conditions can be registered.
    #[error("node kind `{kind}` is a {category:?}: only actions and conditions can be registered")]
    NotALeaf {
        /// The kind refused.
        kind: String,
        /// Its family (control or decorator).
        category: Category,
    },
}

pub(crate) enum Maker<W> {
    Builtin(BuiltinBuilder<W>),
    Subtree,
    Action(Arc<ActionBuilder<W>>),
}

impl<W> Clone for Maker<W> {
    fn clone(&self) -> Self {
        match self {
            Maker::Builtin(f) => Maker::Builtin(*f),
            Maker::Subtree => Maker::Subtree,
            Maker::Action(f) => Maker::Action(Arc::clone(f)),
        }
    }
}

/// Node kinds by YAML name, for worlds of type `W`.
pub struct Registry<W> {
    entries: BTreeMap<&'static str, (NodeSpec, Maker<W>)>,
}

impl<W> Clone for Registry<W> {
    fn clone(&self) -> Self {
        Registry {
            entries: self.entries.clone(),
        }
    }
}

impl<W: 'static> Default for Registry<W> {
    fn default() -> Self {
        Registry::new()
    }
}

impl<W: 'static> Registry<W> {
    /// A registry holding every built-in node (control, decorators, logic leaves, `subtree`).
    pub fn new() -> Self {
        let mut entries = BTreeMap::new();
        for (spec, build) in nodes::builtins::<W>() {
            entries.insert(spec.kind, (spec, Maker::Builtin(build)));
        }
        let subtree = nodes::subtree::spec();
        entries.insert(subtree.kind, (subtree, Maker::Subtree));
        // A leaf written against the public `Action` API, like the robotics crates' nodes.
        let pop = nodes::leaf::pop_front::spec();
        let make: Arc<ActionBuilder<W>> = Arc::new(|_: &NodeDef| {
            Ok(Box::new(nodes::leaf::pop_front::PopFront) as Box<dyn Action<W>>)
        });
        entries.insert(pop.kind, (pop, Maker::Action(make)));
        Registry { entries }
    }

    /// Adds an action or condition kind. `builder` is called once per node of that kind when
    /// a tree is built; an `Err` becomes a build error at the node's place in the file.
    pub fn register_action<F>(&mut self, spec: NodeSpec, builder: F) -> Result<(), RegistryError>
    where
        F: Fn(&NodeDef) -> Result<Box<dyn Action<W>>, String> + Send + Sync + 'static,
    {
        if !matches!(spec.category, Category::Action | Category::Condition) {
            return Err(RegistryError::NotALeaf {
                kind: spec.kind.to_string(),
                category: spec.category,
            });
        }
        if self.entries.contains_key(spec.kind) {
            return Err(RegistryError::Duplicate(spec.kind.to_string()));
        }
        self.entries
            .insert(spec.kind, (spec, Maker::Action(Arc::new(builder))));
        Ok(())
    }
}

impl<W> Registry<W> {
    /// The declaration of `kind`, built-in or registered; `None` when unknown.
    pub fn spec(&self, kind: &str) -> Option<&NodeSpec> {
        self.entries.get(kind).map(|(spec, _)| spec)
    }

    /// Every spec, sorted by kind.
    pub fn specs(&self) -> impl Iterator<Item = &NodeSpec> {
        self.entries.values().map(|(spec, _)| spec)
    }

    /// Every kind, sorted.
    pub fn kinds(&self) -> impl Iterator<Item = &'static str> + '_ {
        self.entries.keys().copied()
    }

    /// Whether `kind` is one of the engine's built-in nodes.
    pub fn is_builtin(&self, kind: &str) -> bool {
        matches!(
            self.entries.get(kind),
            Some((_, Maker::Builtin(_) | Maker::Subtree))
        )
    }

    pub(crate) fn entry(&self, kind: &str) -> Option<(&NodeSpec, &Maker<W>)> {
        self.entries.get(kind).map(|(spec, maker)| (spec, maker))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::clock::Clock;
    use crate::ports::PortDirection;
    use crate::status::Status;
    use crate::value::{Value, ValueType};
    use crate::TickContext;

    struct Nop;
    impl Action<Clock> for Nop {
        fn on_start(&mut self, _: &mut TickContext<'_, Clock>) -> Status {
            Status::Success
        }
    }

    #[test]
    fn builtins_declare_their_parameters_as_ports() {
        let reg = Registry::<Clock>::new();
        let retry = reg.spec("retry").unwrap();
        assert_eq!(retry.category, Category::Decorator);
        assert_eq!(retry.find_port("attempts").unwrap().ty, ValueType::Int);
        let parallel = reg.spec("parallel").unwrap();
        assert!(parallel.find_port("success_count").is_some());
        assert_eq!(
            parallel.find_port("failure_count").unwrap().default,
            Some(Value::Int(1))
        );
        let switch = reg.spec("switch").unwrap();
        assert!(switch.find_port("variable").unwrap().required);
        assert_eq!(switch.find_port("cases").unwrap().ty, ValueType::List);
        assert_eq!(
            reg.spec("check")
                .unwrap()
                .find_port("expr")
                .unwrap()
                .direction,
            PortDirection::In
        );
        let kinds: Vec<_> = reg.kinds().collect();
        let mut sorted = kinds.clone();
        sorted.sort_unstable();
        assert_eq!(kinds, sorted);
        // The built-ins, `subtree` and `pop_front`.
        assert_eq!(kinds.len(), 33);
        assert!(reg.is_builtin("subtree"));
    }

    #[test]
    fn registering_checks_category_and_duplicates() {
        let mut reg = Registry::<Clock>::new();
        let spec = NodeSpec::new("nop", Category::Action, "does nothing");
        reg.register_action(spec.clone(), |_| Ok(Box::new(Nop)))
            .unwrap();
        assert_eq!(
            reg.register_action(spec, |_| Ok(Box::new(Nop))),
            Err(RegistryError::Duplicate("nop".into()))
        );
        let ctl = NodeSpec::new("ctl", Category::Control, "");
        assert!(matches!(
            reg.register_action(ctl, |_| Ok(Box::new(Nop))),
            Err(RegistryError::NotALeaf { .. })
        ));
        assert!(!reg.is_builtin("nop"));
        assert_eq!(reg.specs().count(), 34);
    }
}
