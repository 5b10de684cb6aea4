//! The JSON Schema (draft 2020-12) of scene files, generated from the scene's own serde types
//! (schemars), so that an editor checks and completes a scene with the keys the loader takes.

use std::collections::BTreeSet;

use serde_json::{json, Map, Value as Json};

use super::Scene;

/// Where the definitions of a generated schema live.
const DEFS: &str = "#/$defs/";
/// The prefix of a definition's partial copy: what a scene that `extends:` a base may write.
const PARTIAL: &str = "partial.";

/// The schema of a scene file: a whole scene, or one that `extends:` a base.
pub fn scene_schema() -> Json {
    let root = serde_json::to_value(schemars::schema_for!(Scene)).unwrap_or(Json::Null);
    with_extends(
        root,
        "sous scene",
        "The simulated cell a mission runs in: arm, tool, sensors, limits, table, board, food items or dough, camera and faults.",
    )
}

/// Makes `root` (a schemars root schema, `$defs` inside) into a scene schema that accepts
/// both a whole scene and one that `extends:` a base. A derived scene is merged into its base
/// map by map (`scene/extends.rs`): along maps nothing is required, but a list replaces the
/// base's list whole, so the items of a list keep every required key.
fn with_extends(mut root: Json, title: &str, description: &str) -> Json {
    let mut defs = match root.as_object_mut().and_then(|o| o.remove("$defs")) {
        Some(Json::Object(defs)) => defs,
        _ => Map::new(),
    };
    if let Json::Object(o) = &mut root {
        o.remove("$schema");
        o.remove("title");
    }
    let mut wanted = BTreeSet::new();
    let mut partial_root = partial(&root, &mut wanted);
    if let Some(props) = partial_root
        .get_mut("properties")
        .and_then(Json::as_object_mut)
    {
        props.insert(
            "extends".into(),
            json!({
                "description": "The base scene this one changes, relative to this file: maps are merged key by key, any other value replaces the base's.",
                "type": "string"
            }),
        );
    }
    let mut done = BTreeSet::new();
    while let Some(name) = wanted.iter().find(|n| !done.contains(*n)).cloned() {
        done.insert(name.clone());
        if let Some(def) = defs.get(&name).cloned() {
            let copy = partial(&def, &mut wanted);
            defs.insert(format!("{PARTIAL}{name}"), copy);
        }
    }
    defs.insert("scene".into(), root);
    defs.insert(format!("{PARTIAL}scene"), partial_root);
    json!({
        "$schema": "https://json-schema.org/draft/2020-12/schema",
        "title": title,
        "description": description,
        "if": { "type": "object", "required": ["extends"] },
        "then": { "$ref": format!("{DEFS}{PARTIAL}scene") },
        "else": { "$ref": format!("{DEFS}scene") },
        "$defs": defs,
    })
}

/// The copy of `schema` with nothing required along maps; references along maps point at
/// partial copies (named in `wanted`), list items stay whole.
fn partial(schema: &Json, wanted: &mut BTreeSet<String>) -> Json {
    let Json::Object(o) = schema else {
        return schema.clone();
    };
    let mut out = Map::new();
    for (key, value) in o {
        let value = match (key.as_str(), value) {
            ("$ref", Json::String(r)) => match r.strip_prefix(DEFS) {
                Some(name) => {
                    wanted.insert(name.to_string());
                    Json::String(format!("{DEFS}{PARTIAL}{name}"))
                }
                None => value.clone(),
            },
            // An externally tagged enum's variant is a map of exactly its one tag: the tag
            // stays required, or every variant would match `{}` and `oneOf` none.
            ("required", _) if is_variant(o) => value.clone(),
            ("required", _) => continue,
            ("properties", Json::Object(props)) => Json::Object(
                props
                    .iter()
                    .map(|(k, v)| (k.clone(), partial(v, wanted)))
                    .collect(),
            ),
            ("anyOf" | "oneOf" | "allOf", Json::Array(list)) => {
                Json::Array(list.iter().map(|v| partial(v, wanted)).collect())
            }
            ("additionalProperties", Json::Object(_)) => partial(value, wanted),
            _ => value.clone(),
        };
        out.insert(key.clone(), value);
    }
    Json::Object(out)
}

/// Whether `o` is an enum variant's tag map: one property, and it required.
fn is_variant(o: &Map<String, Json>) -> bool {
    let props = o.get("properties").and_then(Json::as_object);
    let required = o
        .get("required")
        .and_then(Json::as_array)
        .map(Vec::as_slice);
    match (props, required) {
        (Some(p), Some([tag])) => p.len() == 1 && tag.as_str().is_some_and(|t| p.contains_key(t)),
        _ => false,
    }
}
