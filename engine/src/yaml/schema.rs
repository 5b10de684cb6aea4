//! The JSON Schema (draft 2020-12) of the tree format, generated from the node catalog's
//! specs, so editors validate and complete trees with every registered node and port.

use serde_json::{json, Map, Value as Json};

use crate::node::{Category, NodeSpec};
use crate::ports::{PortDecl, PortDirection};
use crate::value::ValueType;
use crate::yaml::json::value_to_json;
use crate::yaml::loader::{Catalog, SUBTREE_KIND};

pub(crate) const IDENT: &str = "^[A-Za-z_][A-Za-z0-9_]*$";
const REF: &str = "^\\$[A-Za-z_][A-Za-z0-9_]*(\\.[A-Za-z_][A-Za-z0-9_]*)*$";
/// A literal string: empty, not starting with `$`, or starting with the `$$` escape.
const LITERAL_STRING: &str = "^(?:$|[^$]|\\$\\$)";

/// The schema of a tree file for the kinds of `catalog`.
pub fn tree_schema(catalog: &dyn Catalog) -> Json {
    let mut defs = Map::new();
    let mut kinds = Vec::new();
    let mut by_kind = Map::new();
    let mut bare = Vec::new();
    for kind in catalog.kinds() {
        let Some(spec) = catalog.spec(kind) else {
            continue;
        };
        let mut value = if kind == SUBTREE_KIND {
            subtree_value()
        } else {
            node_value(spec)
        };
        if matches!(spec.category, Category::Action | Category::Condition)
            && kind != SUBTREE_KIND
            && spec.ports.iter().all(|p| !p.required)
        {
            bare.push(json!(kind));
        }
        if let Json::Object(map) = &mut value {
            map.insert("description".into(), json!(spec.doc));
        }
        defs.insert(format!("kind.{kind}"), value);
        by_kind.insert(
            kind.to_string(),
            json!({ "$ref": format!("#/$defs/kind.{kind}") }),
        );
        kinds.push(json!(kind));
    }
    // Shaped so that a validator names the mistake: a misspelt kind fails `propertyNames`
    // (or the bare kinds' enum) with the kind, a misspelt port fails its kind's
    // `additionalProperties` with the port; a union of every kind would only say that
    // nothing matched.
    defs.insert(
        "node".into(),
        json!({
            "description": "A node: a bare kind, or a map with exactly one key, its kind.",
            "type": ["string", "object"],
            "if": { "type": "string" },
            "then": { "description": "a leaf kind without parameters", "enum": bare },
            "else": {
                "minProperties": 1,
                "maxProperties": 1,
                "propertyNames": { "enum": kinds },
                "properties": by_kind,
            },
        }),
    );
    defs.insert(
        "ref".into(),
        json!({
            "description": "A blackboard reference: `$key` or `$key.field`.",
            "type": "string",
            "pattern": REF,
        }),
    );
    defs.insert(
        "vector3".into(),
        json!({ "type": "array", "items": { "type": "number" }, "minItems": 3, "maxItems": 3 }),
    );
    json!({
        "$schema": "https://json-schema.org/draft/2020-12/schema",
        "title": "sous behaviour tree",
        "description": "A sous mission or subtree library (see docs/tree-format.md).",
        "type": "object",
        "properties": {
            "name": { "type": "string" },
            "scene": { "type": "string", "description": "Scene file, relative to this file." },
            "include": {
                "description": "Files whose subtrees are merged, relative to this file.",
                "anyOf": [
                    { "type": "string" },
                    { "type": "array", "items": { "type": "string" } }
                ]
            },
            "blackboard": {
                "description": "Initial blackboard entries (literals).",
                "type": "object",
                "propertyNames": { "pattern": IDENT },
                "additionalProperties": literal_any(),
            },
            "tree": { "$ref": "#/$defs/node" },
            "report": {
                "description": "What a run is judged by: events (nodes whose successes are counted), progress values, metrics (a measure of the world with its criterion).",
                "type": "object",
                "properties": {
                    "events": { "type": "array", "items": {
                        "type": "object",
                        "properties": { "node": { "type": "string" }, "label": { "type": "string" } },
                        "required": ["node", "label"], "additionalProperties": false
                    } },
                    "progress": { "type": "array", "items": {
                        "type": "object",
                        "properties": {
                            "label": { "type": "string" },
                            "value": { "type": "string", "pattern": "^\\$" },
                            "unit": { "enum": ["percent", "mm", "n", "s", "number"] }
                        },
                        "required": ["label", "value"], "additionalProperties": false
                    } },
                    "metrics": { "type": "array", "items": {
                        "type": "object",
                        "properties": { "measure": { "type": "string" } },
                        "required": ["measure"]
                    } }
                },
                "additionalProperties": false
            },
            "subtrees": {
                "type": "object",
                "propertyNames": { "pattern": IDENT },
                "additionalProperties": {
                    "type": "object",
                    "properties": {
                        "ports": {
                            "type": "object",
                            "propertyNames": { "pattern": IDENT },
                            "additionalProperties": { "enum": ["in", "out", "inout"] }
                        },
                        "tree": { "$ref": "#/$defs/node" }
                    },
                    "required": ["tree"],
                    "additionalProperties": false
                }
            }
        },
        "additionalProperties": false,
        "$defs": defs,
    })
}

/// What may follow `kind:` for a registered kind.
fn node_value(spec: &NodeSpec) -> Json {
    let mut properties = Map::new();
    properties.insert("name".into(), json!({ "type": "string", "minLength": 1 }));
    for kind in crate::def::ConditionKind::ALL {
        let what = if kind.is_pre() {
            "Pre-condition: a boolean expression over blackboard entries."
        } else {
            "Post-condition: a script run when the node completes or is halted."
        };
        properties.insert(
            kind.key().into(),
            json!({ "type": "string", "description": what }),
        );
    }
    let mut required: Vec<Json> = Vec::new();
    for port in &spec.ports {
        properties.insert(port.name.into(), port_schema(port));
        if port.required && port.default.is_none() {
            required.push(json!(port.name));
        }
    }
    let object = |properties: Map<String, Json>, required: Vec<Json>| {
        json!({
            "type": "object",
            "properties": properties,
            "required": required,
            "additionalProperties": false,
        })
    };
    let children = json!({ "type": "array", "items": { "$ref": "#/$defs/node" }, "minItems": 1 });
    match spec.category {
        Category::Control => {
            let list_form = children.clone();
            let mut props = properties;
            props.insert("children".into(), children);
            let mut req = required.clone();
            req.push(json!("children"));
            if required.is_empty() {
                json!({ "anyOf": [list_form, object(props, req)] })
            } else {
                object(props, req)
            }
        }
        Category::Decorator => {
            let mut props = properties;
            props.insert("child".into(), json!({ "$ref": "#/$defs/node" }));
            let mut req = required;
            req.push(json!("child"));
            object(props, req)
        }
        Category::Action | Category::Condition => {
            if required.is_empty() {
                json!({ "anyOf": [{ "type": "null" }, object(properties, required)] })
            } else {
                object(properties, required)
            }
        }
    }
}

/// `subtree: { tree: NAME, name: …, <port>: $ref | literal }`.
fn subtree_value() -> Json {
    json!({
        "type": "object",
        "properties": {
            "tree": { "type": "string", "pattern": IDENT },
            "name": { "type": "string", "minLength": 1 }
        },
        "required": ["tree"],
        "propertyNames": { "pattern": IDENT },
        "additionalProperties": { "anyOf": [{ "$ref": "#/$defs/ref" }, literal_any()] }
    })
}

fn port_schema(port: &PortDecl) -> Json {
    let mut schema = match port.direction {
        PortDirection::In => {
            let mut lit = literal(port.ty);
            if let (Some(b), Json::Object(map)) = (port.bounds, &mut lit) {
                let key = if b.min_inclusive {
                    "minimum"
                } else {
                    "exclusiveMinimum"
                };
                map.insert(key.into(), json!(b.min));
                if let Some(s) = b.sentinel {
                    lit = json!({ "anyOf": [lit, { "const": s }] });
                }
            }
            json!({ "anyOf": [{ "$ref": "#/$defs/ref" }, lit] })
        }
        PortDirection::Out | PortDirection::InOut => json!({ "$ref": "#/$defs/ref" }),
    };
    if let Json::Object(map) = &mut schema {
        let doc = format!("{} ({}, {})", port.doc, port.direction.as_str(), port.ty);
        map.insert("description".into(), Json::String(doc));
        if let Some(default) = &port.default {
            map.insert("default".into(), value_to_json(default));
        }
    }
    schema
}

/// A literal of type `ty`, with the widenings the loader accepts (int → float, three numbers
/// → vector3, a vector3 or `{position, orientation}` → pose).
fn literal(ty: ValueType) -> Json {
    match ty {
        ValueType::Any => literal_any(),
        ValueType::Bool => json!({ "type": "boolean" }),
        ValueType::Int => json!({ "type": "integer" }),
        ValueType::Float => json!({ "type": "number" }),
        ValueType::String => json!({ "type": "string", "pattern": LITERAL_STRING }),
        ValueType::Vector3 => json!({ "$ref": "#/$defs/vector3" }),
        ValueType::Pose => json!({
            "anyOf": [
                { "$ref": "#/$defs/vector3" },
                {
                    "type": "object",
                    "properties": {
                        "position": { "$ref": "#/$defs/vector3" },
                        "orientation": {
                            "type": "array", "items": { "type": "number" },
                            "minItems": 4, "maxItems": 4
                        }
                    },
                    "required": ["position"],
                    "additionalProperties": false
                }
            ]
        }),
        ValueType::List => json!({ "type": "array" }),
        ValueType::Map => json!({ "type": "object" }),
    }
}

/// Any literal: not null, and no unescaped `$` at the start of a string.
pub(crate) fn literal_any() -> Json {
    json!({
        "anyOf": [
            { "type": ["boolean", "number", "array", "object"] },
            { "type": "string", "pattern": LITERAL_STRING }
        ]
    })
}
