//! Typed blackboard values: what ports carry between nodes. Units are SI (metres, newtons,
//! seconds); poses are a position plus a unit quaternion (w, x, y, z) in the world frame.

use std::collections::BTreeMap;
use std::fmt;

/// A rigid-body pose: position in metres, orientation as a unit quaternion `[w, x, y, z]`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Pose {
    /// Position `[x, y, z]` in metres.
    pub position: [f64; 3],
    /// Orientation as a unit quaternion `[w, x, y, z]`.
    pub orientation: [f64; 4],
}

impl Pose {
    /// At the origin, not rotated.
    pub const IDENTITY: Pose = Pose {
        position: [0.0; 3],
        orientation: [1.0, 0.0, 0.0, 0.0],
    };
}

/// A value on the blackboard or in a node parameter.
#[derive(Clone, Debug, PartialEq)]
pub enum Value {
    /// `true` or `false`.
    Bool(bool),
    /// A signed 64-bit integer.
    Int(i64),
    /// A 64-bit float.
    Float(f64),
    /// UTF-8 text.
    String(String),
    /// A 3-vector `[x, y, z]` (a position or a direction).
    Vector3([f64; 3]),
    /// A position with an orientation; see [`Pose`].
    Pose(Pose),
    /// A list of values, possibly of different types.
    List(Vec<Value>),
    /// A map from string keys to values, sorted by key.
    Map(BTreeMap<String, Value>),
}

/// The type of a port or blackboard entry, checked when a tree is loaded.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum ValueType {
    /// Accepts any value (the port converts at run time).
    Any,
    /// Only booleans.
    Bool,
    /// Only integers (a float is refused, not truncated).
    Int,
    /// A float; an integer literal is accepted and widened.
    Float,
    /// Only strings.
    String,
    /// A 3-vector; a list of three numbers is accepted.
    Vector3,
    /// A pose; a vector3 (position, no rotation) or a map with `position` and optional
    /// `orientation` is accepted.
    Pose,
    /// Any list, whatever its items.
    List,
    /// Any map, whatever its values.
    Map,
}

impl ValueType {
    /// The lowercase name used in the schema and messages (`vector3`).
    pub fn name(self) -> &'static str {
        match self {
            ValueType::Any => "any",
            ValueType::Bool => "bool",
            ValueType::Int => "int",
            ValueType::Float => "float",
            ValueType::String => "string",
            ValueType::Vector3 => "vector3",
            ValueType::Pose => "pose",
            ValueType::List => "list",
            ValueType::Map => "map",
        }
    }
}

impl fmt::Display for ValueType {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl Value {
    /// The exact type of this value (a three-element list of numbers is still a `List`; use
    /// [`Value::conforms_to`] for what a port accepts).
    pub fn value_type(&self) -> ValueType {
        match self {
            Value::Bool(_) => ValueType::Bool,
            Value::Int(_) => ValueType::Int,
            Value::Float(_) => ValueType::Float,
            Value::String(_) => ValueType::String,
            Value::Vector3(_) => ValueType::Vector3,
            Value::Pose(_) => ValueType::Pose,
            Value::List(_) => ValueType::List,
            Value::Map(_) => ValueType::Map,
        }
    }

    /// Whether a port of type `ty` accepts this value, allowing the widenings the YAML format
    /// promises: int → float, a list of three numbers → vector3, a map with `position` (and
    /// optionally `orientation`) → pose.
    pub fn conforms_to(&self, ty: ValueType) -> bool {
        self.coerce(ty).is_some()
    }

    /// Converts this value to type `ty` where the format allows it (see [`Value::conforms_to`]).
    pub fn coerce(&self, ty: ValueType) -> Option<Value> {
        match (ty, self) {
            (ValueType::Any, v) => Some(v.clone()),
            (ValueType::Float, Value::Int(i)) => Some(Value::Float(*i as f64)),
            (ValueType::Vector3, Value::List(items)) if items.len() == 3 => {
                let mut v = [0.0; 3];
                for (slot, item) in v.iter_mut().zip(items) {
                    *slot = item.as_f64()?;
                }
                Some(Value::Vector3(v))
            }
            (ValueType::Pose, Value::Vector3(p)) => Some(Value::Pose(Pose {
                position: *p,
                ..Pose::IDENTITY
            })),
            (ValueType::Pose, Value::Map(m)) => {
                let position = match m.get("position")?.coerce(ValueType::Vector3)? {
                    Value::Vector3(p) => p,
                    _ => return None,
                };
                let orientation = match m.get("orientation") {
                    None => Pose::IDENTITY.orientation,
                    Some(Value::List(q)) if q.len() == 4 => {
                        let mut o = [0.0; 4];
                        for (slot, item) in o.iter_mut().zip(q) {
                            *slot = item.as_f64()?;
                        }
                        o
                    }
                    Some(_) => return None,
                };
                Some(Value::Pose(Pose {
                    position,
                    orientation,
                }))
            }
            (ty, v) if v.value_type() == ty => Some(v.clone()),
            _ => None,
        }
    }

    /// The number held by a float or int; `None` for anything else.
    pub fn as_f64(&self) -> Option<f64> {
        match self {
            Value::Float(f) => Some(*f),
            Value::Int(i) => Some(*i as f64),
            _ => None,
        }
    }

    /// `field` of a map value (`$stroke.start`), or of a pose (`position`, `orientation`) or
    /// vector3 (`x`, `y`, `z`).
    pub fn field(&self, field: &str) -> Option<Value> {
        match self {
            Value::Map(m) => m.get(field).cloned(),
            Value::Pose(p) => match field {
                "position" => Some(Value::Vector3(p.position)),
                "orientation" => Some(Value::List(
                    p.orientation.iter().map(|c| Value::Float(*c)).collect(),
                )),
                _ => None,
            },
            Value::Vector3(v) => match field {
                "x" => Some(Value::Float(v[0])),
                "y" => Some(Value::Float(v[1])),
                "z" => Some(Value::Float(v[2])),
                _ => None,
            },
            _ => None,
        }
    }
}

impl fmt::Display for Value {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Value::Bool(b) => write!(f, "{b}"),
            Value::Int(i) => write!(f, "{i}"),
            Value::Float(x) => write!(f, "{x}"),
            Value::String(s) => write!(f, "{s:?}"),
            Value::Vector3(v) => write!(f, "[{}, {}, {}]", v[0], v[1], v[2]),
            Value::Pose(p) => write!(
                f,
                "{{position: [{}, {}, {}], orientation: [{}, {}, {}, {}]}}",
                p.position[0],
                p.position[1],
                p.position[2],
                p.orientation[0],
                p.orientation[1],
                p.orientation[2],
                p.orientation[3]
            ),
            Value::List(items) => {
                f.write_str("[")?;
                for (i, item) in items.iter().enumerate() {
                    if i > 0 {
                        f.write_str(", ")?;
                    }
                    write!(f, "{item}")?;
                }
                f.write_str("]")
            }
            Value::Map(m) => {
                f.write_str("{")?;
                for (i, (k, v)) in m.iter().enumerate() {
                    if i > 0 {
                        f.write_str(", ")?;
                    }
                    write!(f, "{k}: {v}")?;
                }
                f.write_str("}")
            }
        }
    }
}

/// Conversion from a blackboard value into a Rust type, used by typed port reads.
pub trait FromValue: Sized {
    /// The port type this Rust type reads as.
    const TYPE: ValueType;
    /// `v` converted as [`Value::coerce`] to [`FromValue::TYPE`] allows; `None` when it does not
    /// convert.
    fn from_value(v: &Value) -> Option<Self>;

    /// [`FromValue::from_value`] of a value the caller gives away; `Err` hands it back when it
    /// does not convert. A `Value` is taken as it is, not copied.
    fn from_owned(v: Value) -> Result<Self, Value> {
        Self::from_value(&v).ok_or(v)
    }
}

macro_rules! from_value {
    ($t:ty, $ty:expr, $pat:pat => $out:expr) => {
        impl FromValue for $t {
            const TYPE: ValueType = $ty;
            fn from_value(v: &Value) -> Option<Self> {
                match v.coerce($ty)? {
                    $pat => Some($out),
                    _ => None,
                }
            }
        }
    };
}

from_value!(bool, ValueType::Bool, Value::Bool(b) => b);
from_value!(i64, ValueType::Int, Value::Int(i) => i);
from_value!(f64, ValueType::Float, Value::Float(f) => f);
from_value!(String, ValueType::String, Value::String(s) => s);
from_value!([f64; 3], ValueType::Vector3, Value::Vector3(v) => v);
from_value!(Pose, ValueType::Pose, Value::Pose(p) => p);
from_value!(Vec<Value>, ValueType::List, Value::List(l) => l);
from_value!(BTreeMap<String, Value>, ValueType::Map, Value::Map(m) => m);

impl FromValue for Value {
    const TYPE: ValueType = ValueType::Any;
    fn from_value(v: &Value) -> Option<Self> {
        Some(v.clone())
    }
    fn from_owned(v: Value) -> Result<Self, Value> {
        Ok(v)
    }
}

impl From<bool> for Value {
    fn from(b: bool) -> Self {
        Value::Bool(b)
    }
}
impl From<i64> for Value {
    fn from(i: i64) -> Self {
        Value::Int(i)
    }
}
impl From<f64> for Value {
    fn from(f: f64) -> Self {
        Value::Float(f)
    }
}
impl From<&str> for Value {
    fn from(s: &str) -> Self {
        Value::String(s.to_string())
    }
}
impl From<String> for Value {
    fn from(s: String) -> Self {
        Value::String(s)
    }
}
impl From<[f64; 3]> for Value {
    fn from(v: [f64; 3]) -> Self {
        Value::Vector3(v)
    }
}
impl From<Pose> for Value {
    fn from(p: Pose) -> Self {
        Value::Pose(p)
    }
}
