//! The typed blackboard: entries in scopes (the tree's root scope and one per subtree
//! instance), resolved to entry ids when the tree is built so that ticking never looks up
//! names (`BuildCx` is that resolution, as built-in nodes see it).

use std::collections::{BTreeMap, BTreeSet};

use crate::value::{Value, ValueType};

/// Index of an entry; a remapped subtree port shares the id of the entry it aliases.
pub(crate) type EntryId = usize;

/// A write that did not fit the entry's type.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("blackboard entry `{key}` holds {expected}, cannot store {found}")]
pub struct TypeMismatch {
    /// The entry written.
    pub key: String,
    /// The type the entry holds.
    pub expected: ValueType,
    /// The type of the rejected value, in words.
    pub found: String,
}

#[derive(Clone, Debug)]
struct Entry {
    scope: usize,
    key: String,
    /// Fixed by the first write (or by a typed output port at build time); later writes are
    /// widened to it or rejected.
    ty: Option<ValueType>,
    value: Option<Value>,
}

#[derive(Clone, Debug)]
struct Scope {
    name: String,
    keys: BTreeMap<String, EntryId>,
    /// Keys remapped from the subtree's `in` ports: readable here, not writable.
    inputs: BTreeSet<String>,
}

/// All entries of one tree. Scope 0 is the root scope, named `""`.
#[derive(Clone, Debug)]
pub struct Blackboard {
    scopes: Vec<Scope>,
    entries: Vec<Entry>,
}

impl Default for Blackboard {
    fn default() -> Self {
        Blackboard::new()
    }
}

impl Blackboard {
    /// An empty blackboard with only the root scope (`""`).
    pub fn new() -> Self {
        Blackboard {
            scopes: vec![Scope {
                name: String::new(),
                keys: BTreeMap::new(),
                inputs: BTreeSet::new(),
            }],
            entries: Vec::new(),
        }
    }

    /// The value of `key` in the root scope.
    pub fn get(&self, key: &str) -> Option<&Value> {
        self.get_in("", key)
    }

    /// The value of `key` in the scope named `scope` (`""` is the root scope).
    pub fn get_in(&self, scope: &str, key: &str) -> Option<&Value> {
        let scope = self.scopes.iter().find(|s| s.name == scope)?;
        let id = *scope.keys.get(key)?;
        self.entries[id].value.as_ref()
    }

    /// The type an entry of the root scope is fixed to, once written.
    pub fn type_of(&self, key: &str) -> Option<ValueType> {
        let id = *self.scopes[0].keys.get(key)?;
        self.entries[id].ty
    }

    /// Every written entry as (scope, key, value), scopes in creation order and keys sorted.
    /// Aliases of remapped ports are listed once, under the scope that owns the entry.
    pub fn entries(&self) -> impl Iterator<Item = (&str, &str, &Value)> {
        self.scopes
            .iter()
            .enumerate()
            .flat_map(move |(index, scope)| {
                scope.keys.iter().filter_map(move |(key, &id)| {
                    let entry = &self.entries[id];
                    if entry.scope != index || entry.key != *key {
                        return None;
                    }
                    entry
                        .value
                        .as_ref()
                        .map(|v| (scope.name.as_str(), key.as_str(), v))
                })
            })
    }

    pub(crate) fn add_scope(&mut self, name: &str) -> usize {
        self.scopes.push(Scope {
            name: name.to_string(),
            keys: BTreeMap::new(),
            inputs: BTreeSet::new(),
        });
        self.scopes.len() - 1
    }

    /// The id of `key` in `scope`, created empty when new.
    pub(crate) fn entry_id(&mut self, scope: usize, key: &str) -> EntryId {
        if let Some(&id) = self.scopes[scope].keys.get(key) {
            return id;
        }
        self.entries.push(Entry {
            scope,
            key: key.to_string(),
            ty: None,
            value: None,
        });
        let id = self.entries.len() - 1;
        self.scopes[scope].keys.insert(key.to_string(), id);
        id
    }

    /// Makes `key` in `scope` an alias of `target` (a remapped subtree port); an input port
    /// is read-only inside the scope.
    pub(crate) fn alias(&mut self, scope: usize, key: &str, target: EntryId, input: bool) {
        self.scopes[scope].keys.insert(key.to_string(), target);
        if input {
            self.scopes[scope].inputs.insert(key.to_string());
        }
    }

    /// Whether `key` is a remapped input port of the subtree that owns `scope`.
    pub(crate) fn is_input(&self, scope: usize, key: &str) -> bool {
        self.scopes[scope].inputs.contains(key)
    }

    pub(crate) fn value(&self, id: EntryId) -> Option<&Value> {
        self.entries[id].value.as_ref()
    }

    pub(crate) fn entry_type(&self, id: EntryId) -> Option<ValueType> {
        self.entries[id].ty
    }

    /// Fixes the type of an entry that has none yet; returns the type it now has.
    pub(crate) fn pin_type(&mut self, id: EntryId, ty: ValueType) -> Option<ValueType> {
        let entry = &mut self.entries[id];
        if entry.ty.is_none() && ty != ValueType::Any {
            entry.ty = Some(ty);
        }
        entry.ty
    }

    /// (owning scope name, key) of a id, for observers and messages.
    pub(crate) fn describe(&self, id: EntryId) -> (&str, &str) {
        let entry = &self.entries[id];
        (self.scopes[entry.scope].name.as_str(), entry.key.as_str())
    }

    /// Removes an entry's value (`unset_blackboard`); its type stays fixed.
    pub(crate) fn unset(&mut self, id: EntryId) {
        self.entries[id].value = None;
    }

    /// Stores `value`, widened to the entry's type; the first write fixes the type.
    pub(crate) fn write(&mut self, id: EntryId, value: Value) -> Result<&Value, TypeMismatch> {
        let entry = &mut self.entries[id];
        let stored = match entry.ty {
            None => {
                entry.ty = Some(value.value_type());
                value
            }
            Some(ty) if value.value_type() == ty => value,
            Some(ty) => match value.coerce(ty) {
                Some(v) => v,
                None => {
                    return Err(TypeMismatch {
                        key: entry.key.clone(),
                        expected: ty,
                        found: value.to_string(),
                    })
                }
            },
        };
        Ok(entry.value.insert(stored))
    }
}

/// Whether a value of type `from` can be read through a port of type `to` (the widenings of
/// [`Value::coerce`]): used to check bindings when a tree is built.
pub(crate) fn types_compatible(from: ValueType, to: ValueType) -> bool {
    use ValueType::*;
    from == to
        || from == Any
        || to == Any
        || matches!(
            (from, to),
            (Int, Float) | (List, Vector3) | (Vector3, Pose) | (Map, Pose)
        )
}

/// Resolves names to blackboard entry ids while built-in nodes are built.
pub(crate) struct BuildCx<'a> {
    pub(crate) blackboard: &'a mut Blackboard,
    pub(crate) scope: usize,
}

impl BuildCx<'_> {
    /// The entry id of `key` in the node's scope.
    pub(crate) fn entry_id(&mut self, key: &str) -> EntryId {
        self.blackboard.entry_id(self.scope, key)
    }

    /// The entry id of `key` for a node that writes it; refused for a subtree's input port.
    pub(crate) fn entry_id_for_write(&mut self, key: &str) -> Result<EntryId, String> {
        if self.blackboard.is_input(self.scope, key) {
            return Err(input_port_message(key));
        }
        Ok(self.entry_id(key))
    }
}

/// Why a node may not write `key` inside a subtree.
pub(crate) fn input_port_message(key: &str) -> String {
    format!("`{key}` is an input port of this subtree: it can be read here, not written")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_build_context_refuses_writes_to_a_subtree_input() {
        let mut blackboard = Blackboard::new();
        let outer = blackboard.entry_id(0, "t");
        let inner = blackboard.add_scope("sub");
        blackboard.alias(inner, "target", outer, true);
        let mut cx = BuildCx {
            blackboard: &mut blackboard,
            scope: inner,
        };
        assert_eq!(cx.entry_id("target"), outer);
        assert_eq!(
            cx.entry_id_for_write("target"),
            Err(input_port_message("target"))
        );
        assert!(cx.entry_id_for_write("other").is_ok());
    }

    #[test]
    fn first_write_fixes_the_type_and_widens_later_writes() {
        let mut bb = Blackboard::new();
        let id = bb.entry_id(0, "x");
        bb.write(id, Value::Float(1.5)).unwrap();
        assert_eq!(bb.write(id, Value::Int(2)).unwrap(), &Value::Float(2.0));
        let err = bb.write(id, Value::from("two")).unwrap_err();
        assert_eq!(err.expected, ValueType::Float);
        assert_eq!(bb.get("x"), Some(&Value::Float(2.0)));
    }

    #[test]
    fn aliases_share_the_entry_and_are_listed_once() {
        let mut bb = Blackboard::new();
        let root = bb.entry_id(0, "stroke");
        let scope = bb.add_scope("roll");
        bb.alias(scope, "s", root, true);
        assert!(bb.is_input(scope, "s") && !bb.is_input(0, "stroke"));
        let inner = bb.entry_id(scope, "local");
        bb.write(root, Value::Int(3)).unwrap();
        bb.write(inner, Value::Bool(true)).unwrap();
        assert_eq!(bb.get_in("roll", "s"), Some(&Value::Int(3)));
        let listed: Vec<_> = bb.entries().map(|(s, k, _)| (s, k)).collect();
        assert_eq!(listed, vec![("", "stroke"), ("roll", "local")]);
    }
}
