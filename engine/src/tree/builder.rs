//! Builds a tree's arena from a `TreeDef`: one slot per node in pre-order, ports bound to
//! literals or blackboard slots, subtrees instantiated in their own scopes, and test doubles
//! standing in for nodes by id.

use crate::bindings::{Binding, Board, Place, PortBinding, Run};
use crate::blackboard::{types_compatible, Blackboard};
use crate::def::{NodeDef, ParamValue, Span, TreeDef};
use crate::node::{Action, Category, NodeSpec};
use crate::node_cx::{input_port_message, BuildCx, Guarded, Kind, NodeMeta, Slot};
use crate::nodes;
use crate::nodes::conditions::Conditions;
use crate::ports::PortDirection;
use crate::registry::{Maker, Registry};
use crate::status::Status;
use crate::value::Value;

/// An error found while building a tree, at the place in the file it comes from.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{}:{}:{}: {message}", span.file, span.line, span.column)]
pub struct BuildError {
    pub span: Span,
    pub message: String,
}

/// Replaces the behaviour of a node while a tree is built (test doubles): given the node's id
/// and definition, `Some(action)` stands in for the node, which keeps its declared ports.
pub type Override<'a, W> = dyn FnMut(&str, &NodeDef) -> Option<Box<dyn Action<W>>> + 'a;

/// What a build gives the tree: the arena, every composite's child offsets and the board.
pub(crate) struct Built<W> {
    pub(crate) nodes: Vec<Slot<W>>,
    pub(crate) offsets: Vec<u32>,
    pub(crate) board: Board,
}

/// Builds `def`, letting `overrides` replace nodes by id (see [`Override`]).
pub(crate) fn build<W: 'static>(
    def: &TreeDef,
    registry: &Registry<W>,
    overrides: &mut Override<'_, W>,
) -> Result<Built<W>, Vec<BuildError>> {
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
        stack: Vec::new(),
    };
    for (key, value) in &def.blackboard {
        let slot = builder.blackboard.slot(0, key);
        if let Err(e) = builder.blackboard.write(slot, value.clone()) {
            builder.errors.push(BuildError {
                span: def.root.span.clone(),
                message: e.to_string(),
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
        board: Board {
            time: 0.0,
            blackboard: builder.blackboard,
            observers: Vec::new(),
            failure: None,
            ids: builder.ids,
            ports: builder.ports,
        },
    })
}

struct Builder<'a, 'o, W> {
    registry: &'a Registry<W>,
    def: &'a TreeDef,
    nodes: Vec<Slot<W>>,
    ids: Vec<Box<str>>,
    ports: Vec<PortBinding>,
    offsets: Vec<u32>,
    blackboard: Blackboard,
    errors: Vec<BuildError>,
    overrides: &'a mut Override<'o, W>,
    /// Subtrees being instantiated, to refuse recursion.
    stack: Vec<String>,
}

impl<'a, W: 'static> Builder<'a, '_, W> {
    fn error(&mut self, span: &Span, message: impl Into<String>) {
        self.errors.push(BuildError {
            span: span.clone(),
            message: message.into(),
        });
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
            let mut known: Vec<_> = self
                .registry
                .kinds()
                .map(|k| (strsim::levenshtein(k, &def.kind), k))
                .collect();
            known.sort_unstable();
            let hint: Vec<_> = known.iter().take(3).map(|(_, k)| *k).collect();
            self.error(
                &def.span,
                format!(
                    "unknown node kind `{}` (closest known: {})",
                    def.kind,
                    hint.join(", ")
                ),
            );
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
        self.nodes.push(Slot {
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
            }),
        });
        self.ids.push(id.as_str().into());
        if let Some(name) = &subtree_name {
            self.stack.push(name.clone());
        }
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
        if subtree_name.is_some() {
            self.stack.pop();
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
            _ => {
                self.error(&def.span, "`subtree` needs `tree: <name of a subtree>`");
                return None;
            }
        };
        let Some(sub) = tree_def.subtrees.get(&name) else {
            let known: Vec<_> = tree_def.subtrees.keys().map(String::as_str).collect();
            self.error(
                &def.span,
                format!(
                    "unknown subtree `{name}` (declared: {})",
                    if known.is_empty() {
                        "none".to_string()
                    } else {
                        known.join(", ")
                    }
                ),
            );
            return None;
        };
        if self.stack.contains(&name) {
            self.error(
                &def.span,
                format!(
                    "subtree `{name}` includes itself ({} -> {name})",
                    self.stack.join(" -> ")
                ),
            );
            return None;
        }
        let inner = self.blackboard.add_scope(id);
        for (port, param) in &def.params {
            if port == "tree" {
                continue;
            }
            if !sub.ports.contains_key(port) {
                let known: Vec<_> = sub.ports.keys().map(String::as_str).collect();
                self.error(
                    &param.span,
                    format!(
                        "subtree `{name}` has no port `{port}` (its ports: {})",
                        if known.is_empty() {
                            "none".to_string()
                        } else {
                            known.join(", ")
                        }
                    ),
                );
                continue;
            }
            let input = sub.ports.get(port) == Some(&PortDirection::In);
            match &param.value {
                ParamValue::Ref { key, fields } if fields.is_empty() => {
                    let outer = self.blackboard.slot(scope, key);
                    self.blackboard.alias(inner, port, outer, input);
                }
                ParamValue::Ref { .. } => self.error(
                    &param.span,
                    format!("port `{port}` of subtree `{name}` must be remapped to a whole entry (`$key`), not a field"),
                ),
                ParamValue::Literal(v) => {
                    let slot = self.blackboard.slot(inner, port);
                    if let Err(e) = self.blackboard.write(slot, v.clone()) {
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
                if spec.find_port(name).is_none() {
                    let mut known: Vec<_> = spec.ports.iter().map(|p| p.name).collect();
                    known.sort_unstable();
                    self.error(
                        &param.span,
                        format!(
                            "`{}` has no port `{name}` (its ports: {})",
                            def.kind,
                            if known.is_empty() {
                                "none".to_string()
                            } else {
                                known.join(", ")
                            }
                        ),
                    );
                }
            }
        }
        let mut bound = Vec::with_capacity(spec.ports.len());
        for decl in &spec.ports {
            let binding = match def.params.get(decl.name) {
                None => match (&decl.default, decl.required) {
                    (Some(v), _) => Binding::Literal(v.clone()),
                    (None, false) => Binding::Unset,
                    (None, true) => {
                        self.error(
                            &def.span,
                            format!(
                                "`{}` is missing its required port `{}`",
                                def.kind, decl.name
                            ),
                        );
                        Binding::Unset
                    }
                },
                Some(param) => match &param.value {
                    ParamValue::Literal(v) => {
                        if decl.direction != PortDirection::In {
                            self.error(
                                &param.span,
                                format!(
                                    "port `{}` of `{}` is an output and must be a `$key` reference",
                                    decl.name, def.kind
                                ),
                            );
                        }
                        match v.coerce(decl.ty) {
                            Some(v) => Binding::Literal(v),
                            None => {
                                self.error(
                                    &param.span,
                                    format!(
                                        "port `{}` of `{}` expects {}, found {v}",
                                        decl.name, def.kind, decl.ty
                                    ),
                                );
                                Binding::Unset
                            }
                        }
                    }
                    ParamValue::Ref { key, fields } => {
                        let slot = self.blackboard.slot(scope, key);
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
                            if let Some(ty) = self.blackboard.pin_type(slot, decl.ty) {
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
                            (self.blackboard.slot_type(slot), fields.is_empty())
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
                            slot,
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
