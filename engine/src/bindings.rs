//! What a built tree's nodes read and write besides their own slot: the port table (time,
//! blackboard, observers, ids, port bindings) and how a port bound to a literal or an entry
//! is read and written. Leaves reach it through [`NodePorts`]; built-ins through `NodeCx`.

use std::borrow::Cow;

use crate::blackboard::{Blackboard, EntryId, TypeMismatch};
use crate::observer::{BlackboardWrite, Observer};
use crate::ports::{PortDecl, PortDirection, PortError};
use crate::value::Value;

/// The leaf failure that ended the latest activation of the root, with its reason.
#[derive(Debug, Clone, PartialEq)]
pub struct Failure {
    /// Id of the failing leaf: its name, or its path when unnamed.
    pub node: String,
    /// Why it failed, as the leaf or the engine put it.
    pub reason: String,
}

/// What a port of one node is bound to.
#[derive(Debug, Clone)]
pub(crate) enum Binding {
    /// Unset optional port without default.
    Unset,
    Literal(Value),
    Entry {
        id: EntryId,
        fields: Box<[String]>,
    },
}

#[derive(Debug, Clone)]
pub(crate) struct PortBinding {
    pub(crate) decl: PortDecl,
    pub(crate) binding: Binding,
}

/// A node's rows in one of the tree's tables.
#[derive(Clone, Copy, Default)]
pub(crate) struct Run {
    pub(crate) start: u32,
    pub(crate) len: u32,
}

impl Run {
    /// The run of `len` rows that starts at the end of `table` (pushed next).
    pub(crate) fn at_end<T>(table: &[T], len: usize) -> Run {
        Run {
            start: table.len() as u32,
            len: len as u32,
        }
    }

    pub(crate) fn is_empty(self) -> bool {
        self.len == 0
    }

    pub(crate) fn of<T>(self, table: &[T]) -> &[T] {
        let start = self.start as usize;
        &table[start..start + self.len as usize]
    }
}

/// Where a node's rows are in the port table: what a leaf's context points to.
pub(crate) struct Place {
    /// Position in pre-order: the node's row in [`PortTable::ids`], reported to observers.
    pub(crate) index: u32,
    /// The node's bindings in [`PortTable::ports`].
    pub(crate) ports: Run,
}

/// The tree's port table: each node's id and port bindings by pre-order position, with what
/// reading and writing a port reaches (time, blackboard, observers, the latest failure).
/// Owned by the tree so that a context borrows all of it with one pointer.
pub(crate) struct PortTable {
    /// Simulation time of the current tick or halt (s).
    pub(crate) time: f64,
    pub(crate) blackboard: Blackboard,
    pub(crate) observers: Vec<Box<dyn Observer>>,
    pub(crate) failure: Option<Failure>,
    /// Failures with a reason recorded so far: a node that ticks a child compares it before
    /// and after to tell whether the child's failure gave the reason in `failure`.
    pub(crate) failures: u64,
    /// The latest condition that failed without a reason (came out false), by pre-order
    /// position, with `failures` as it stood then: when no failure with a reason
    /// came after it, it is what ended the activation, not the older `failure`.
    pub(crate) unexplained: Option<(u32, u64)>,
    /// Each node's name, or its path when unnamed, by pre-order position.
    pub(crate) ids: Vec<Box<str>>,
    pub(crate) ports: Vec<PortBinding>,
}

impl PortTable {
    /// Writes an entry and tells the observers, if any.
    pub(crate) fn write_entry(&mut self, id: EntryId, value: Value) -> Result<(), TypeMismatch> {
        write_entry(
            &mut self.blackboard,
            &mut self.observers,
            self.time,
            id,
            value,
        )
    }

    /// Writes port `port` of the node whose bindings are `ports`.
    pub(crate) fn write_port(
        &mut self,
        ports: Run,
        port: &str,
        value: Value,
    ) -> Result<(), PortError> {
        write_port(
            ports.of(&self.ports),
            &mut self.blackboard,
            &mut self.observers,
            self.time,
            port,
            value,
        )
    }

    /// Reads port `port` of the node whose bindings are `ports`.
    pub(crate) fn read_port(&self, ports: Run, port: &str) -> Result<Option<Value>, PortError> {
        read_port(ports.of(&self.ports), &self.blackboard, port)
    }

    /// Reads field `field` of the map port `port` of the node whose bindings are `ports`.
    pub(crate) fn read_port_field(
        &self,
        ports: Run,
        port: &str,
        field: &str,
    ) -> Result<Option<Value>, PortError> {
        read_port_field(ports.of(&self.ports), &self.blackboard, port, field)
    }
}

/// Writes an entry at `time` and tells the observers, if any.
pub(crate) fn write_entry(
    blackboard: &mut Blackboard,
    observers: &mut [Box<dyn Observer>],
    time: f64,
    id: EntryId,
    value: Value,
) -> Result<(), TypeMismatch> {
    blackboard.write(id, value)?;
    if !observers.is_empty() {
        let (scope, key) = blackboard.describe(id);
        if let Some(value) = blackboard.value(id) {
            let write = BlackboardWrite {
                time,
                scope,
                key,
                value,
            };
            for observer in observers.iter_mut() {
                observer.on_blackboard_write(&write);
            }
        }
    }
    Ok(())
}

fn find_port<'p>(ports: &'p [PortBinding], port: &str) -> Result<&'p PortBinding, PortError> {
    ports
        .iter()
        .find(|p| p.decl.name == port)
        .ok_or_else(|| PortError::Undeclared {
            port: port.to_string(),
        })
}

fn read_port(
    ports: &[PortBinding],
    blackboard: &Blackboard,
    port: &str,
) -> Result<Option<Value>, PortError> {
    let bound = find_port(ports, port)?;
    let Some(value) = bound_value(bound, blackboard, port, None)? else {
        return Ok(None);
    };
    if value.value_type() == bound.decl.ty {
        return Ok(Some(value.into_owned()));
    }
    match value.coerce(bound.decl.ty) {
        Some(v) => Ok(Some(v)),
        None => Err(PortError::WrongType {
            port: port.to_string(),
            expected: bound.decl.ty,
            found: value.to_string(),
        }),
    }
}

/// Field `field` of the map bound to `port`, copied alone (the reader checks its type).
fn read_port_field(
    ports: &[PortBinding],
    blackboard: &Blackboard,
    port: &str,
    field: &str,
) -> Result<Option<Value>, PortError> {
    let bound = find_port(ports, port)?;
    Ok(bound_value(bound, blackboard, port, Some(field))?.map(Cow::into_owned))
}

/// What `bound` reads, followed down its binding's fields and then `extra`, borrowed from the
/// literal or the blackboard as far as maps go: a node reading one number of a large map
/// entry every tick does not copy the map.
fn bound_value<'b>(
    bound: &'b PortBinding,
    blackboard: &'b Blackboard,
    port: &str,
    extra: Option<&str>,
) -> Result<Option<Cow<'b, Value>>, PortError> {
    let (mut value, fields, key): (Cow<'b, Value>, &[String], Option<&str>) = match &bound.binding {
        Binding::Unset => return Ok(None),
        Binding::Literal(v) => (Cow::Borrowed(v), &[], None),
        Binding::Entry { id, fields } => {
            let key = blackboard.describe(*id).1;
            let whole = blackboard.value(*id).ok_or_else(|| PortError::Missing {
                port: port.to_string(),
                key: key.to_string(),
            })?;
            (Cow::Borrowed(whole), fields, Some(key))
        }
    };
    for (i, field) in fields.iter().map(String::as_str).chain(extra).enumerate() {
        let next = match value {
            Cow::Borrowed(Value::Map(m)) => m.get(field).map(Cow::Borrowed),
            other => other.field(field).map(Cow::Owned),
        };
        value = next.ok_or_else(|| {
            let path: Vec<&str> = fields
                .iter()
                .map(String::as_str)
                .chain(extra)
                .take(i + 1)
                .collect();
            PortError::Missing {
                port: port.to_string(),
                key: match key {
                    Some(key) => format!("{key}.{}", path.join(".")),
                    None => format!("{port}.{}", path.join(".")),
                },
            }
        })?;
    }
    Ok(Some(value))
}

fn write_port(
    ports: &[PortBinding],
    blackboard: &mut Blackboard,
    observers: &mut [Box<dyn Observer>],
    time: f64,
    port: &str,
    value: Value,
) -> Result<(), PortError> {
    let bound = find_port(ports, port)?;
    if bound.decl.direction == PortDirection::In {
        return Err(PortError::NotWritable {
            port: port.to_string(),
        });
    }
    match &bound.binding {
        Binding::Unset => Ok(()),
        Binding::Literal(_) => Err(PortError::NotWritable {
            port: port.to_string(),
        }),
        Binding::Entry { id, .. } => {
            let value = match value.coerce(bound.decl.ty) {
                Some(v) => v,
                None => {
                    return Err(PortError::WrongType {
                        port: port.to_string(),
                        expected: bound.decl.ty,
                        found: value.to_string(),
                    })
                }
            };
            write_entry(blackboard, observers, time, *id, value).map_err(|e| PortError::WrongType {
                port: port.to_string(),
                expected: e.expected,
                found: e.found,
            })
        }
    }
}

/// What a leaf's [`TickContext`](crate::TickContext) reaches in the tree during one call: the
/// port table, and where the node's name and bindings are in it (resolved only when used, which
/// most ticks do not).
pub(crate) struct NodePorts<'a> {
    table: &'a mut PortTable,
    place: &'a Place,
}

impl<'a> NodePorts<'a> {
    pub(crate) fn new(table: &'a mut PortTable, place: &'a Place) -> Self {
        NodePorts { table, place }
    }

    pub(crate) fn time(&self) -> f64 {
        self.table.time
    }

    pub(crate) fn node_name(&self) -> &str {
        &self.table.ids[self.place.index as usize]
    }

    pub(crate) fn read(&self, port: &str) -> Result<Option<Value>, PortError> {
        self.table.read_port(self.place.ports, port)
    }

    pub(crate) fn read_field(&self, port: &str, field: &str) -> Result<Option<Value>, PortError> {
        self.table.read_port_field(self.place.ports, port, field)
    }

    pub(crate) fn write(&mut self, port: &str, value: Value) -> Result<(), PortError> {
        let table = &mut *self.table;
        write_port(
            self.place.ports.of(&table.ports),
            &mut table.blackboard,
            &mut table.observers,
            table.time,
            port,
            value,
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::observer::Transition;
    use crate::value::ValueType;
    use std::sync::{Arc, Mutex};

    /// Records blackboard writes as `key=value`.
    struct Writes(Arc<Mutex<Vec<String>>>);

    impl Observer for Writes {
        fn on_transition(&mut self, _: &Transition<'_>) {}
        fn on_blackboard_write(&mut self, write: &BlackboardWrite<'_>) {
            if let Ok(mut seen) = self.0.lock() {
                seen.push(format!("{}={}", write.key, write.value));
            }
        }
    }

    /// A port table with one node whose ports are `gain` (in, float, literal 2), `target` (in,
    /// float, entry `t`), `out` (out, int, entry `o`) and `spare` (out, unset).
    fn table() -> (PortTable, Place, Arc<Mutex<Vec<String>>>) {
        let mut blackboard = Blackboard::new();
        let t = blackboard.entry_id(0, "t");
        let o = blackboard.entry_id(0, "o");
        let bind = |decl: PortDecl, binding| PortBinding { decl, binding };
        let ports = vec![
            bind(
                PortDecl::input("gain", ValueType::Float, ""),
                Binding::Literal(Value::Int(2)),
            ),
            bind(
                PortDecl::input("target", ValueType::Float, ""),
                Binding::Entry {
                    id: t,
                    fields: Box::new([]),
                },
            ),
            bind(
                PortDecl::output("out", ValueType::Int, ""),
                Binding::Entry {
                    id: o,
                    fields: Box::new([]),
                },
            ),
            bind(
                PortDecl::output("spare", ValueType::Int, ""),
                Binding::Unset,
            ),
        ];
        let seen = Arc::new(Mutex::new(Vec::new()));
        let place = Place {
            index: 0,
            ports: Run::at_end(&[] as &[u8], ports.len()),
        };
        let table = PortTable {
            time: 0.5,
            blackboard,
            observers: vec![Box::new(Writes(Arc::clone(&seen)))],
            failure: None,
            failures: 0,
            unexplained: None,
            ids: vec!["probe".into()],
            ports,
        };
        (table, place, seen)
    }

    #[test]
    fn a_port_reads_its_literal_coerced_or_its_entry_once_written() {
        let (mut table, place, _) = table();
        let node = NodePorts::new(&mut table, &place);
        assert_eq!((node.time(), node.node_name()), (0.5, "probe"));
        assert_eq!(node.read("gain"), Ok(Some(Value::Float(2.0))));
        assert!(matches!(node.read("target"), Err(PortError::Missing { key, .. }) if key == "t"));
        assert_eq!(node.read("spare"), Ok(None));
        assert!(matches!(
            node.read("nope"),
            Err(PortError::Undeclared { .. })
        ));
        let id = table.blackboard.entry_id(0, "t");
        table.write_entry(id, Value::Float(0.25)).unwrap();
        assert_eq!(
            table.read_port(place.ports, "target"),
            Ok(Some(Value::Float(0.25)))
        );
    }

    #[test]
    fn a_field_of_a_map_port_is_read_alone_and_a_missing_one_names_its_path() {
        let mut blackboard = Blackboard::new();
        let m = blackboard.entry_id(0, "m");
        let map = |pairs: &[(&str, Value)]| {
            Value::Map(
                pairs
                    .iter()
                    .map(|(k, v)| (k.to_string(), v.clone()))
                    .collect(),
            )
        };
        let ports = vec![
            PortBinding {
                decl: PortDecl::input("dev", ValueType::Map, ""),
                binding: Binding::Entry {
                    id: m,
                    fields: Box::new([]),
                },
            },
            PortBinding {
                decl: PortDecl::input("shape", ValueType::Map, ""),
                binding: Binding::Entry {
                    id: m,
                    fields: Box::new(["shape".to_string()]),
                },
            },
        ];
        let whole = map(&[
            ("area", Value::Float(0.05)),
            ("shape", map(&[("error", Value::Float(0.03))])),
        ]);
        blackboard.write(m, whole.clone()).unwrap();
        assert_eq!(
            read_port_field(&ports, &blackboard, "dev", "area"),
            Ok(Some(Value::Float(0.05)))
        );
        assert_eq!(
            read_port_field(&ports, &blackboard, "shape", "error"),
            Ok(Some(Value::Float(0.03)))
        );
        assert!(matches!(
            read_port_field(&ports, &blackboard, "shape", "nope"),
            Err(PortError::Missing { key, .. }) if key == "m.shape.nope"
        ));
        assert_eq!(read_port(&ports, &blackboard, "dev"), Ok(Some(whole)));
    }

    #[test]
    fn a_port_write_reaches_its_entry_and_the_observers() {
        let (mut table, place, seen) = table();
        let mut node = NodePorts::new(&mut table, &place);
        assert_eq!(node.write("out", Value::Int(3)), Ok(()));
        assert_eq!(node.write("spare", Value::Int(4)), Ok(()));
        assert!(matches!(
            node.write("gain", Value::Int(1)),
            Err(PortError::NotWritable { .. })
        ));
        assert!(matches!(
            node.write("out", Value::String("x".into())),
            Err(PortError::WrongType { .. })
        ));
        assert_eq!(table.blackboard.get("o"), Some(&Value::Int(3)));
        assert_eq!(*seen.lock().unwrap(), vec!["o=3"]);
    }
}
