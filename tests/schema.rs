//! `sous schema` against a JSON-Schema validator: every tree in trees/ validates; misspelt
//! kinds and ports, wrongly typed parameters, decorators without `child` and node maps with
//! two kinds (tests/schema_negative/) do not, and a misspelt kind or port is named in the
//! validator's error.

use std::path::{Path, PathBuf};
use std::process::Command;

fn schema() -> serde_json::Value {
    schema_of("tree")
}

fn schema_of(format: &str) -> serde_json::Value {
    let out = Command::new(env!("CARGO_BIN_EXE_sous"))
        .args(["schema", format])
        .output()
        .expect("sous schema runs");
    assert!(out.status.success());
    serde_json::from_slice(&out.stdout).expect("the schema is JSON")
}

/// The tree files under `dir` (scene files, in `scenes/`, describe worlds, not trees).
fn yaml_files(dir: &Path, out: &mut Vec<PathBuf>) {
    files_under(dir, out, |p| !p.to_string_lossy().ends_with(".test.yaml"));
}

/// The `*.yaml` files under `dir` that `keep` accepts, sorted, outside `scenes/` and
/// `materials/`.
fn files_under(dir: &Path, out: &mut Vec<PathBuf>, keep: fn(&Path) -> bool) {
    let mut entries: Vec<PathBuf> = std::fs::read_dir(dir)
        .expect("readable dir")
        .map(|e| e.expect("entry").path())
        .collect();
    entries.sort();
    for p in entries {
        if p.is_dir()
            && p.file_name()
                .is_some_and(|n| n == "scenes" || n == "materials")
        {
            continue;
        }
        if p.is_dir() {
            files_under(&p, out, keep);
        } else if p.extension().is_some_and(|e| e == "yaml") && keep(&p) {
            out.push(p);
        }
    }
}

fn as_json(path: &Path) -> serde_json::Value {
    let text = std::fs::read_to_string(path).expect("readable tree");
    serde_yaml::from_str(&text).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

#[test]
fn every_tree_in_trees_validates() {
    let validator = jsonschema::draft202012::new(&schema()).expect("a valid draft 2020-12 schema");
    let mut files = Vec::new();
    yaml_files(
        &Path::new(env!("CARGO_MANIFEST_DIR")).join("trees"),
        &mut files,
    );
    assert!(files.len() >= 10, "{files:?}");
    for file in files {
        let errors: Vec<String> = validator
            .iter_errors(&as_json(&file))
            .map(|e| format!("{} at {}", e, e.instance_path))
            .collect();
        assert!(errors.is_empty(), "{}: {errors:#?}", file.display());
    }
}

#[test]
fn negative_samples_do_not_validate() {
    let validator = jsonschema::draft202012::new(&schema()).expect("a valid draft 2020-12 schema");
    let mut files = Vec::new();
    yaml_files(
        &Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/schema_negative"),
        &mut files,
    );
    assert!(files.len() >= 5, "{files:?}");
    for file in files {
        assert!(
            !validator.is_valid(&as_json(&file)),
            "{} validates but must not",
            file.display()
        );
    }
}

#[test]
fn a_misspelt_kind_or_port_is_named_by_the_validator() {
    let validator = jsonschema::draft202012::new(&schema()).expect("a valid draft 2020-12 schema");
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/schema_negative");
    let errors = |file: &str| -> Vec<String> {
        validator
            .iter_errors(&as_json(&dir.join(file)))
            .map(|e| e.to_string())
            .collect()
    };
    for (file, word) in [
        ("misspelt_kind.yaml", "sequnce"),
        ("misspelt_port.yaml", "atempts"),
        ("misspelt_bare_kind.yaml", "alway_success"),
    ] {
        let found = errors(file);
        assert!(
            found.iter().any(|e| e.contains(word)),
            "{file}: no error names `{word}`: {found:#?}"
        );
        // One mistake, not a screenful of every kind that did not match.
        assert!(found.len() <= 3, "{file}: {found:#?}");
    }
}

#[test]
fn every_tree_test_validates_and_a_misspelt_key_is_named() {
    let validator =
        jsonschema::draft202012::new(&schema_of("test")).expect("a valid draft 2020-12 schema");
    let mut files = Vec::new();
    files_under(
        &Path::new(env!("CARGO_MANIFEST_DIR")).join("trees"),
        &mut files,
        |p| p.to_string_lossy().ends_with(".test.yaml"),
    );
    assert!(files.len() >= 10, "{files:?}");
    for file in &files {
        let errors: Vec<String> = validator
            .iter_errors(&as_json(file))
            .map(|e| format!("{} at {}", e, e.instance_path))
            .collect();
        assert!(errors.is_empty(), "{}: {errors:#?}", file.display());
    }
    // The mistakes the tree-test reader refuses, each named by the validator.
    let case = |body: &str| -> serde_json::Value {
        serde_yaml::from_str(&format!("tree: t.yaml\ncases:\n  - name: c\n{body}")).expect("YAML")
    };
    for (body, word) in [
        ("    expcet: { status: success }\n", "expcet"),
        ("    expect: { staus: success }\n", "staus"),
        ("    expect: { status: sucess }\n", "sucess"),
        ("    mocks: { a: { status: success, sett: {} } }\n", "sett"),
        ("    world: real\n", "real"),
        ("    expect: { ticks: { most: 3 } }\n", "most"),
    ] {
        let found: Vec<String> = validator
            .iter_errors(&case(body))
            .map(|e| e.to_string())
            .collect();
        assert!(
            found.iter().any(|e| e.contains(word)),
            "{body}: no error names `{word}`: {found:#?}"
        );
    }
    assert!(validator.is_valid(&case("    expect: { ticks: { max: 3 } }\n")));
}

#[test]
fn every_scene_validates_and_a_misspelt_field_is_named() {
    let validator =
        jsonschema::draft202012::new(&schema_of("scene")).expect("a valid draft 2020-12 schema");
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("trees/scenes");
    let mut scenes: Vec<PathBuf> = std::fs::read_dir(&dir)
        .expect("readable dir")
        .map(|e| e.expect("entry").path())
        .filter(|p| p.extension().is_some_and(|e| e == "yaml"))
        .collect();
    scenes.sort();
    assert!(scenes.len() >= 8, "{scenes:?}");
    let (mut whole, mut derived) = (0, 0);
    for file in &scenes {
        let scene = as_json(file);
        if scene.get("extends").is_some() {
            derived += 1;
        } else {
            whole += 1;
        }
        let errors: Vec<String> = validator
            .iter_errors(&scene)
            .map(|e| format!("{} at {}", e, e.instance_path))
            .collect();
        assert!(errors.is_empty(), "{}: {errors:#?}", file.display());
    }
    assert!(
        whole >= 2 && derived >= 2,
        "{whole} whole, {derived} derived"
    );
    let base = as_json(&dir.join("slicing_cucumber.yaml"));
    let changed = |edit: &dyn Fn(&mut serde_json::Value)| {
        let mut scene = base.clone();
        edit(&mut scene);
        scene
    };
    // A whole scene lacking a section, and typos at three depths: each refused and named.
    let cases: [(serde_json::Value, &str); 4] = [
        (
            changed(&|s| drop(s.as_object_mut().map(|o| o.remove("arm")))),
            "arm",
        ),
        (changed(&|s| s["tabel"] = s["table"].clone()), "tabel"),
        (
            changed(&|s| s["limits"]["contact_forse"] = 30.into()),
            "contact_forse",
        ),
        (changed(&|s| s["items"][0]["fod"] = "apple".into()), "fod"),
    ];
    for (scene, word) in &cases {
        let found: Vec<String> = validator
            .iter_errors(scene)
            .map(|e| e.to_string())
            .collect();
        assert!(
            found.iter().any(|e| e.contains(word)),
            "no error names `{word}`: {found:#?}"
        );
    }
    // A derived scene says only what differs; an item of its list is still whole.
    let derived: serde_json::Value =
        serde_yaml::from_str("extends: slicing_cucumber.yaml\nlimits: { contact_force: 25.0 }\n")
            .expect("YAML");
    assert!(validator.is_valid(&derived));
    let partial_item: serde_json::Value =
        serde_yaml::from_str("extends: slicing_cucumber.yaml\nitems: [{ yaw: 0.5 }]\n")
            .expect("YAML");
    assert!(!validator.is_valid(&partial_item));
}
