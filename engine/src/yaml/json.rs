//! Blackboard values as JSON, for the schema's defaults, traces and reports. Poses become
//! `{ position, orientation }` (metres; quaternion w, x, y, z), the form the YAML format reads.

use serde_json::{json, Value as Json};

use crate::value::Value;

/// `v` as JSON: scalars as themselves, a vector3 as an array of three numbers, a pose as
/// `{ "position": [x, y, z], "orientation": [w, x, y, z] }`, lists and maps recursively.
pub fn value_to_json(v: &Value) -> Json {
    match v {
        Value::Bool(b) => json!(b),
        Value::Int(i) => json!(i),
        Value::Float(f) => json!(f),
        Value::String(s) => json!(s),
        Value::Vector3(p) => json!(p),
        Value::Pose(p) => json!({ "position": p.position, "orientation": p.orientation }),
        Value::List(items) => Json::Array(items.iter().map(value_to_json).collect()),
        Value::Map(m) => Json::Object(
            m.iter()
                .map(|(k, v)| (k.clone(), value_to_json(v)))
                .collect(),
        ),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::value::Pose;

    #[test]
    fn values_map_to_the_json_the_format_reads() {
        let pose = Value::Pose(Pose {
            position: [0.4, 0.0, 0.02],
            ..Pose::IDENTITY
        });
        assert_eq!(
            value_to_json(&pose).to_string(),
            r#"{"orientation":[1.0,0.0,0.0,0.0],"position":[0.4,0.0,0.02]}"#
        );
        let list = Value::List(vec![
            Value::Int(1),
            Value::String("a".into()),
            Value::Bool(true),
        ]);
        assert_eq!(value_to_json(&list).to_string(), r#"[1,"a",true]"#);
    }
}
