//! Builds a tree's arena from a `TreeDef`: one slot per node in pre-order, ports bound to
//! literals or blackboard entries, subtrees instantiated in their own scopes, and test doubles
//! standing in for nodes by id.

use std::collections::BTreeMap;

use crate::bindings::{Binding, Place, PortBinding, PortTable, Run};
use crate::blackboard::{input_port_message, BuildCx};
use crate::blackboard::{types_compatible, Blackboard};
use crate::def::{NodeDef, Param, ParamValue, Span, TreeDef};
use crate::expr::conditions::Conditions;
use crate::node::{Action, Category, NodeSpec};
use crate::node_cx::{Guarded, Kind, NodeMeta, NodeSlot};
use crate::nodes;
use crate::ports::PortDirection;
use crate::registry::{Maker, Registry};
use crate::status::Status;
use crate::validate::{self, PortTarget, Problem, SUBTREE_KIND};
use crate::value::{Value, ValueType};

/// An error found while building a tree, at the place in the file it comes from.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{}:{}:{}: {message}", span.file, span.line, span.column)]
pub struct BuildError {
    /// Where the offending element is written.
    pub span: Span,
    /// What is wrong.
    pub message: String,
    /// How to fix it, in the loader's words when the rule is one the loader checks too.
    pub hint: Option<String>,
}

impl BuildError {
    fn problem(span: &Span, problem: Problem) -> Self {
        BuildError {
            span: span.clone(),
            message: problem.message,
            hint: problem.hint,
        }
    }
}

/// Replaces the behaviour of a node while a tree is built (test doubles): given the node's id
/// and definition, `Some(action)` stands in for the node, which keeps its declared ports.
pub type Override<'a, W> = dyn FnMut(&str, &NodeDef) -> Option<Box<dyn Action<W>>> + 'a;

/// What a build gives the tree: the arena, every composite's child offsets and the port table.
pub(crate) struct Built<W> {
    pub(crate) nodes: Vec<NodeSlot<W>>,
    pub(crate) offsets: Vec<u32>,
    pub(crate) table: PortTable,
}

/// Builds `def`, letting `overrides` replace nodes by id (see [`Override`]).
pub(crate) fn build<W: 'static>(
    def: &TreeDef,
    registry: &Registry<W>,
    overrides: &mut Override<'_, W>,
) -> Result<Built<W>, Vec<BuildError>> {
    // Instantiating a recursive subtree would never end: refuse it before building anything.
    let recursive = validate::recursion(&subtree_uses(def));
    if !recursive.is_empty() {
        return Err(recursive
            .into_iter()
            .map(|(span, problem)| BuildError::problem(&span, problem))
            .collect());
    }
    let mut builder = Builder {
        registry,
        def,
        nodes: Vec::new(),
        ids: Vec::new(),
        ports: Vec::new(),
        offsets: Vec::new(),
        blackboard: Blackboard::new(),
        errors: Vec::new(),
        overrides,
    };
    for (key, value) in &def.blackboard {
        let id = builder.blackboard.entry_id(0, key);
        if let Err(e) = builder.blackboard.write(id, value.clone()) {
            builder.errors.push(BuildError {
                span: def.root.span.clone(),
                message: e.to_string(),
                hint: None,
            });
        }
    }
    builder.node(&def.root, 0, 0, None);
    if !builder.errors.is_empty() {
        return Err(builder.errors);
    }
    Ok(Built {
        nodes: builder.nodes,
        offsets: builder.offsets,
        table: PortTable {
            time: 0.0,
            blackboard: builder.blackboard,
            observers: Vec::new(),
            failure: None,
            failures: 0,
            unexplained: None,
            ids: builder.ids,
            ports: builder.ports,
        },
    })
}

struct Builder<'a, 'o, W> {
    registry: &'a Registry<W>,
    def: &'a TreeDef,
    nodes: Vec<NodeSlot<W>>,
    ids: Vec<Box<str>>,
    ports: Vec<PortBinding>,
    offsets: Vec<u32>,
    blackboard: Blackboard,
    errors: Vec<BuildError>,
    overrides: &'a mut Override<'o, W>,
}

/// Each subtree's `subtree` nodes, as the subtrees they name and the place of the name: the
/// graph [`validate::recursion`] searches.
fn subtree_uses(def: &TreeDef) -> BTreeMap<String, Vec<(String, Span)>> {
    fn walk(node: &NodeDef, out: &mut Vec<(String, Span)>) {
        if node.kind == SUBTREE_KIND {
            if let Some(Param {
                value: ParamValue::Literal(Value::String(name)),
                span,
            }) = node.params.get("tree")
            {
                out.push((name.clone(), span.clone()));
            }
        }
        for child in &node.children {
            walk(child, out);
        }
    }
    def.subtrees
        .iter()
        .map(|(name, sub)| {
            let mut uses = Vec::new();
            walk(&sub.root, &mut uses);
            (name.clone(), uses)
        })
        .collect()
}

impl<'a, W: 'static> Builder<'a, '_, W> {
    fn error(&mut self, span: &Span, message: impl Into<String>) {
        self.errors.push(BuildError {
            span: span.clone(),
            message: message.into(),
            hint: None,
        });
    }

    fn problem(&mut self, span: &Span, problem: Problem) {
        self.errors.push(BuildError::problem(span, problem));
    }

    /// Builds `def` and its descendants; `prefix` is the id of the subtree node when inside
    /// a subtree instance (unnamed nodes there are addressed as `prefix/path`).
    fn node(&mut self, def: &NodeDef, scope: usize, depth: u32, prefix: Option<&str>) {
        let id = match (&def.name, prefix) {
            (Some(name), _) => name.clone(),
            (None, Some(prefix)) => format!("{prefix}/{}", def.path),
            (None, None) => def.path.clone(),
        };
        let Some((spec, maker)) = self.registry.entry(&def.kind) else {
            self.problem(&def.span, validate::unknown_kind(self.registry, &def.kind));
            return;
        };
        let spec = spec.clone();
        let maker = maker.clone();
        let is_subtree = matches!(maker, Maker::Subtree);
        let bound = self.bind_ports(def, &spec, scope, is_subtree);
        let ports = Run::at_end(&self.ports, bound.len());
        self.ports.extend(bound);

        let mocked = (self.overrides)(&id, def);
        let index = self.nodes.len();
        let mut child_scope = scope;
        let mut child_defs: Vec<&NodeDef> = def.children.iter().collect();
        let mut subtree_name = None;
        let (behavior, mocked): (Kind<W>, bool) = match mocked {
            Some(action) => {
                child_defs.clear();
                (Kind::action(action, Category::Action), true)
            }
            None => match maker {
                Maker::Builtin(build) => {
                    let mut cx = BuildCx {
                        blackboard: &mut self.blackboard,
                        scope,
                    };
                    match build(def, &mut cx) {
                        Ok(b) => (Kind::Builtin(b), false),
                        Err(message) => {
                            self.error(&def.span, format!("`{}`: {message}", def.kind));
                            (Kind::Builtin(nodes::invalid()), false)
                        }
                    }
                }
                Maker::Action(build) => {
                    if !def.children.is_empty() {
                        self.error(
                            &def.span,
                            format!("`{}` is a leaf and takes no children", def.kind),
                        );
                    }
                    match build(def) {
                        Ok(action) => (Kind::action(action, spec.category), false),
                        Err(message) => {
                            self.error(&def.span, format!("`{}`: {message}", def.kind));
                            (Kind::Builtin(nodes::invalid()), false)
                        }
                    }
                }
                Maker::Subtree => match self.subtree_scope(def, &id, scope) {
                    Some((name, new_scope, root)) => {
                        child_scope = new_scope;
                        child_defs = vec![root];
                        subtree_name = Some(name);
                        (Kind::Builtin(nodes::subtree::boxed()), false)
                    }
                    None => (Kind::Builtin(nodes::invalid()), false),
                },
            },
        };
        let mut cx = BuildCx {
            blackboard: &mut self.blackboard,
            scope,
        };
        let behavior = match Conditions::compile(def, &mut cx) {
            Ok(None) => behavior,
            Ok(Some(conditions)) => Kind::Guarded(Box::new(Guarded {
                conditions,
                inner: behavior,
            })),
            Err(message) => {
                self.error(&def.span, format!("`{}`: {message}", def.kind));
                behavior
            }
        };
        self.nodes.push(NodeSlot {
            status: Status::Idle,
            offsets: Run::default(),
            behavior,
            ticks: 0,
            place: Place {
                index: index as u32,
                ports,
            },
            meta: Box::new(NodeMeta {
                kind: def.kind.clone(),
                name: def.name.clone(),
                path: def.path.clone(),
                span: def.span.clone(),
                depth,
                mocked,
                len: 1,
                halts: 0,
                condition: spec.category == Category::Condition,
            }),
        });
        self.ids.push(id.as_str().into());
        let child_prefix = if subtree_name.is_some() {
            Some(id.as_str())
        } else {
            prefix
        };
        let mut offsets = Vec::with_capacity(child_defs.len());
        for child in child_defs {
            offsets.push((self.nodes.len() - index) as u32);
            self.node(child, child_scope, depth + 1, child_prefix);
        }
        let len = (self.nodes.len() - index) as u32;
        let slot = &mut self.nodes[index];
        slot.offsets = Run::at_end(&self.offsets, offsets.len());
        slot.meta.len = len;
        self.offsets.extend(offsets);
    }

    /// Opens the scope of a `subtree` node and remaps its ports; returns the subtree's name,
    /// the new scope and its root definition.
    fn subtree_scope(
        &mut self,
        def: &NodeDef,
        id: &str,
        scope: usize,
    ) -> Option<(String, usize, &'a NodeDef)> {
        let tree_def: &'a TreeDef = self.def;
        let name = match def.params.get("tree").map(|p| &p.value) {
            Some(ParamValue::Literal(Value::String(name))) => name.clone(),
            Some(ParamValue::Literal(other)) => {
                let problem = validate::subtree_name_type(&validate::describe(other));
                self.problem(&def.span, problem);
                return None;
            }
            Some(ParamValue::Ref { .. }) => {
                let problem = validate::subtree_name_type("a blackboard reference");
                self.problem(&def.span, problem);
                return None;
            }
            None => {
                self.problem(&def.span, validate::missing_subtree_name());
                return None;
            }
        };
        let sub = match validate::subtree(&tree_def.subtrees, &name) {
            Ok(sub) => sub,
            Err(problem) => {
                let span = def.params.get("tree").map_or(&def.span, |p| &p.span);
                self.problem(span, problem);
                return None;
            }
        };
        let inner = self.blackboard.add_scope(id);
        for (port, param) in &def.params {
            if port == "tree" {
                continue;
            }
            let direction = match validate::subtree_port(&name, &sub.ports, port) {
                Ok(direction) => direction,
                Err(problem) => {
                    self.problem(&param.span, problem);
                    continue;
                }
            };
            let input = direction == PortDirection::In;
            match &param.value {
                ParamValue::Ref { key, fields } if fields.is_empty() => {
                    let outer = self.blackboard.entry_id(scope, key);
                    self.blackboard.alias(inner, port, outer, input);
                }
                ParamValue::Ref { .. } => self.error(
                    &param.span,
                    format!("port `{port}` of subtree `{name}` must be remapped to a whole entry (`$key`), not a field"),
                ),
                ParamValue::Literal(v) => {
                    let owner = format!("subtree `{name}`");
                    let target = PortTarget {
                        name: port,
                        direction,
                        ty: ValueType::Any,
                        owner: &owner,
                        decl: None,
                    };
                    if let Err(problem) = validate::literal_direction(&target, &validate::describe(v)) {
                        self.problem(&param.span, problem);
                        continue;
                    }
                    let id = self.blackboard.entry_id(inner, port);
                    if let Err(e) = self.blackboard.write(id, v.clone()) {
                        self.error(&param.span, e.to_string());
                    }
                }
            }
        }
        Some((name, inner, &sub.root))
    }

    fn bind_ports(
        &mut self,
        def: &NodeDef,
        spec: &NodeSpec,
        scope: usize,
        is_subtree: bool,
    ) -> Vec<PortBinding> {
        if !is_subtree {
            for (name, param) in &def.params {
                if let Err(problem) = validate::port(spec, name) {
                    self.problem(&param.span, problem);
                }
            }
        }
        let mut bound = Vec::with_capacity(spec.ports.len());
        for decl in &spec.ports {
            let binding = match def.params.get(decl.name) {
                None => match (&decl.default, validate::missing_port(&def.kind, decl)) {
                    (Some(v), _) => Binding::Literal(v.clone()),
                    (None, None) => Binding::Unset,
                    (None, Some(problem)) => {
                        self.problem(&def.span, problem);
                        Binding::Unset
                    }
                },
                Some(param) => match &param.value {
                    ParamValue::Literal(v) => {
                        let owner = format!("`{}`", def.kind);
                        let target = PortTarget {
                            name: decl.name,
                            direction: decl.direction,
                            ty: decl.ty,
                            owner: &owner,
                            decl: Some(decl),
                        };
                        let found = validate::describe(v);
                        let checked = validate::literal_direction(&target, &found)
                            .and_then(|()| validate::literal_type(v, &target, &found));
                        match checked {
                            Ok(v) => Binding::Literal(v),
                            Err(problem) => {
                                self.problem(&param.span, problem);
                                Binding::Unset
                            }
                        }
                    }
                    ParamValue::Ref { key, fields } => {
                        let id = self.blackboard.entry_id(scope, key);
                        if decl.direction != PortDirection::In
                            && self.blackboard.is_input(scope, key)
                        {
                            self.error(
                                &param.span,
                                format!(
                                    "port `{}` of `{}`: {}",
                                    decl.name,
                                    def.kind,
                                    input_port_message(key)
                                ),
                            );
                        }
                        if decl.direction != PortDirection::In {
                            if !fields.is_empty() {
                                self.error(
                                    &param.span,
                                    format!(
                                        "output port `{}` of `{}` must name a whole entry, not a field",
                                        decl.name, def.kind
                                    ),
                                );
                            }
                            if let Some(ty) = self.blackboard.pin_type(id, decl.ty) {
                                if !types_compatible(decl.ty, ty) {
                                    self.error(
                                        &param.span,
                                        format!(
                                            "port `{}` of `{}` writes {}, but entry `{key}` holds {ty}",
                                            decl.name, def.kind, decl.ty
                                        ),
                                    );
                                }
                            }
                        } else if let (Some(ty), true) =
                            (self.blackboard.entry_type(id), fields.is_empty())
                        {
                            if !types_compatible(ty, decl.ty) {
                                self.error(
                                    &param.span,
                                    format!(
                                        "port `{}` of `{}` expects {}, but entry `{key}` holds {ty}",
                                        decl.name, def.kind, decl.ty
                                    ),
                                );
                            }
                        }
                        Binding::Entry {
                            id,
                            fields: fields.clone().into_boxed_slice(),
                        }
                    }
                },
            };
            bound.push(PortBinding {
                decl: decl.clone(),
                binding,
            });
        }
        bound
    }
}
