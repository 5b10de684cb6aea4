//! The JSON Schema (draft 2020-12) of tree-test files (`*.test.yaml`), for editors: the keys
//! the tree-test reader (`testing::spec`) accepts, with unknown keys refused as it refuses them.

use serde_json::{json, Value as Json};

use super::schema::literal_any;

/// The schema of a tree-test file (docs/tree-format.md, "Tree tests").
pub fn tree_test_schema() -> Json {
    let count = json!({ "type": "integer", "minimum": 0 });
    let statuses = json!({ "enum": ["running", "success", "failure", "skipped"] });
    let values = json!({
        "type": "object",
        "propertyNames": { "pattern": super::schema::IDENT },
        "additionalProperties": literal_any(),
    });
    let script = json!({
        "description": "One status on every tick, or one per tick with the last one repeating.",
        "anyOf": [statuses, { "type": "array", "items": statuses, "minItems": 1 }]
    });
    json!({
        "$schema": "https://json-schema.org/draft/2020-12/schema",
        "title": "sous tree test",
        "description": "Cases that run one tree under scripted mocks (see docs/tree-format.md).",
        "type": "object",
        "properties": {
            "tree": { "type": "string", "description": "The tree file under test, relative to this file." },
            "cases": { "type": "array", "minItems": 1, "items": { "$ref": "#/$defs/case" } }
        },
        "required": ["tree", "cases"],
        "additionalProperties": false,
        "$defs": {
            "case": {
                "type": "object",
                "properties": {
                    "name": { "type": "string", "minLength": 1, "description": "Unique in the file." },
                    "blackboard": {
                        "description": "Literal values that replace or add initial root-scope entries.",
                        "allOf": [values]
                    },
                    "mocks": {
                        "description": "Nodes (by name, path or kind) replaced by scripts.",
                        "type": "object",
                        "additionalProperties": {
                            "anyOf": [
                                script,
                                {
                                    "type": "object",
                                    "properties": {
                                        "status": script,
                                        "set": {
                                            "description": "Values written to the node's output ports when the mock finishes.",
                                            "allOf": [values]
                                        },
                                        "reason": {
                                            "description": "Why its failures fail (default `mocked failure`); the text before the first `:` is the code `retry`'s `give_up_on` reads.",
                                            "type": "string",
                                            "minLength": 1
                                        }
                                    },
                                    "required": ["status"],
                                    "additionalProperties": false
                                }
                            ]
                        }
                    },
                    "max_ticks": {
                        "description": "Root ticks allowed (default 1000).",
                        "type": "integer", "minimum": 0
                    },
                    "world": {
                        "description": "`sim`: run the real simulated cell instead of a bare clock.",
                        "enum": ["sim"]
                    },
                    "expect": { "$ref": "#/$defs/expect" }
                },
                "required": ["name"],
                "additionalProperties": false
            },
            "expect": {
                "description": "What must hold at the end; fields left out are not checked.",
                "type": "object",
                "properties": {
                    "status": { "enum": ["success", "failure", "skipped"] },
                    "ticks": {
                        "description": "Root ticks: exactly N, `{ max: N }` or `{ min: N }`.",
                        "anyOf": [
                            count,
                            {
                                "type": "object",
                                "properties": { "max": count, "min": count },
                                "minProperties": 1, "maxProperties": 1,
                                "additionalProperties": false
                            }
                        ]
                    },
                    "ticked": {
                        "description": "Ticks each node (name, path or kind) received.",
                        "type": "object", "additionalProperties": count
                    },
                    "halted": {
                        "description": "Nodes halted at least once while running.",
                        "type": "array", "items": { "type": "string" }
                    },
                    "blackboard": {
                        "description": "Root-scope entries and the values they must end with.",
                        "allOf": [values]
                    },
                    "trace": {
                        "description": "`NODE: status` changes that happened in this order.",
                        "type": "array", "items": { "type": "string", "pattern": "^.+: (running|success|failure|skipped)$" }
                    }
                },
                "additionalProperties": false
            }
        }
    })
}
