//! Tests of the loader on valid trees (the shapes docs/tree-format.md promises) and on the errors it
//! must report together; one error class a file is in `engine/tests/malformed/`.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use super::*;
use crate::clock::Clock;
use crate::def::ParamValue;
use crate::node::{Action, Category, NodeSpec, TickContext};
use crate::ports::PortDecl;
use crate::ports::PortDirection;
use crate::registry::Registry;
use crate::status::Status;
use crate::value::ValueType;
use crate::yaml::include::FileReader;

struct Idle;
impl Action<Clock> for Idle {
    fn on_start(&mut self, _: &mut TickContext<'_, Clock>) -> Status {
        Status::Success
    }
}

/// The built-ins plus the skill and vision nodes of the format doc's example, as specs only.
fn registry() -> Registry<Clock> {
    let mut reg = Registry::new();
    let specs = [
        NodeSpec::new("approach", Category::Action, "move above a pose")
            .port(PortDecl::input("to", ValueType::Any, "target"))
            .port(PortDecl::input("height", ValueType::Float, "m").default(0.1)),
        NodeSpec::new("roll", Category::Action, "roll a stroke")
            .port(PortDecl::input("stroke", ValueType::Map, "stroke"))
            .port(PortDecl::input(
                "direction",
                ValueType::String,
                "forward|back",
            )),
        NodeSpec::new("retract", Category::Action, "lift")
            .port(PortDecl::input("height", ValueType::Float, "m").default(0.05)),
        NodeSpec::new("plan_stroke", Category::Action, "plan")
            .port(PortDecl::input("deviation", ValueType::Float, "m"))
            .port(PortDecl::output("stroke", ValueType::Map, "planned stroke")),
        NodeSpec::new("dough_within_tolerance", Category::Condition, "check dough")
            .port(PortDecl::input("target_diameter", ValueType::Float, "m"))
            .port(PortDecl::input("tolerance", ValueType::Float, "fraction"))
            .port(PortDecl::output("deviation", ValueType::Float, "m")),
    ];
    for spec in specs {
        reg.register_action(spec, |_| Ok(Box::new(Idle))).unwrap();
    }
    reg
}

const DESIGN_EXAMPLE: &str = "\
name: dough_rolling
scene: scenes/pizza_dough.yaml
blackboard:
  target_diameter: 0.24
  tolerance: 0.05
tree:
  sequence:
    - approach: { to: home }
    - repeat_until_success:
        max_attempts: 40
        child:
          fallback:
            - dough_within_tolerance: { name: done, target_diameter: $target_diameter,
                                        tolerance: $tolerance, deviation: $deviation }
            - sequence:
                - plan_stroke: { deviation: $deviation, stroke: $stroke }
                - subtree: { tree: roll_stroke, stroke: $stroke }
                - always_failure
    - retract
subtrees:
  roll_stroke:
    ports: { stroke: in }
    tree:
      sequence:
        - approach: { to: $stroke.start, height: 0.03 }
        - roll: { stroke: $stroke, direction: forward }
        - roll: { stroke: $stroke, direction: back }
        - retract: { height: 0.05 }
";

/// Loads `text` as `trees/t.yaml`, beside which only the design example's scene exists.
fn load(text: &str) -> Result<Loaded, LoadFailure> {
    let files = Files(BTreeMap::from([(
        PathBuf::from("trees/scenes/pizza_dough.yaml"),
        String::new(),
    )]));
    load_with(Path::new("trees/t.yaml"), Some(text), &registry(), &files)
}

/// `line:column: message` of every diagnostic of a failed load.
fn errors(text: &str) -> Vec<String> {
    match load(text) {
        Ok(_) => Vec::new(),
        Err(f) => f.diagnostics.iter().map(Diagnostic::short).collect(),
    }
}

#[test]
fn reads_the_design_example() {
    let loaded = load(DESIGN_EXAMPLE).unwrap_or_else(|f| panic!("{f}"));
    let tree = loaded.tree;
    assert_eq!(tree.name.as_deref(), Some("dough_rolling"));
    assert_eq!(
        tree.scene,
        Some(PathBuf::from("trees/scenes/pizza_dough.yaml"))
    );
    assert_eq!(tree.blackboard["target_diameter"], Value::Float(0.24));
    let root = &tree.root;
    assert_eq!(
        (root.kind.as_str(), root.path.as_str()),
        ("sequence", "tree/sequence")
    );
    assert_eq!((root.span.line, root.span.column), (7, 3));
    assert_eq!(root.children.len(), 3);
    let rus = &root.children[1];
    assert_eq!(rus.path, "tree/sequence[1]/repeat_until_success");
    assert_eq!(
        rus.params["max_attempts"].value,
        ParamValue::Literal(Value::Int(40))
    );
    let fallback = &rus.children[0];
    assert_eq!(
        fallback.path,
        "tree/sequence[1]/repeat_until_success/fallback"
    );
    let done = &fallback.children[0];
    assert_eq!(done.id(), "done");
    assert_eq!(
        done.params["deviation"].value,
        ParamValue::Ref {
            key: "deviation".into(),
            fields: vec![]
        }
    );
    let subtree = &fallback.children[1].children[1];
    assert_eq!(subtree.kind, "subtree");
    assert_eq!(
        subtree.params["tree"].value,
        ParamValue::Literal(Value::String("roll_stroke".into()))
    );
    assert!(subtree.params.contains_key("stroke"));
    assert_eq!(root.children[2].kind, "retract");
    let roll = &tree.subtrees["roll_stroke"];
    assert_eq!(roll.ports["stroke"], PortDirection::In);
    assert_eq!(roll.root.path, "roll_stroke/sequence");
    assert_eq!(
        roll.root.children[0].params["to"].value,
        ParamValue::Ref {
            key: "stroke".into(),
            fields: vec!["start".into()]
        }
    );
    assert_eq!(roll.root.children[1].path, "roll_stroke/sequence[1]/roll");
}

#[test]
fn control_nodes_take_a_map_with_name_and_children() {
    let t = load(
        "tree:\n  parallel:\n    name: both\n    success_count: 1\n    children: [always_success, always_failure]\n",
    )
    .unwrap_or_else(|f| panic!("{f}"));
    assert_eq!(t.tree.root.name.as_deref(), Some("both"));
    assert_eq!(t.tree.root.children.len(), 2);
    assert_eq!(
        t.tree.root.children[1].path,
        "tree/parallel[1]/always_failure"
    );
    assert_eq!(
        t.tree.root.params["success_count"].value,
        ParamValue::Literal(Value::Int(1))
    );
}

#[test]
fn literals_are_coerced_to_the_port_type_and_dollars_escape() {
    let t = load(
        "tree:\n  sequence:\n    - retract: { height: 1 }\n    - set_blackboard: { key: price, value: $$5 }\n",
    )
    .unwrap_or_else(|f| panic!("{f}"));
    let kids = &t.tree.root.children;
    assert_eq!(
        kids[0].params["height"].value,
        ParamValue::Literal(Value::Float(1.0))
    );
    assert_eq!(
        kids[1].params["value"].value,
        ParamValue::Literal(Value::String("$5".into()))
    );
}

#[test]
fn reports_every_error_of_a_file_in_order() {
    let errs = errors(
        "tree:\n  sequence:\n    - sequnce: [retract]\n    - retract: { hieght: 1 }\n    - wait: { seconds: soon }\n    - plan_stroke: { deviation: 0.1, stroke: out }\n    - retry: { attempts: 3 }\n    - approach\n",
    );
    assert_eq!(
        errs,
        vec![
            "3:7: unknown node kind `sequnce`",
            "4:18: unknown port `hieght` of `retract`",
            "5:24: port `seconds` of `wait` expects a number; found the string `soon`",
            "6:46: port `stroke` of `plan_stroke` is an output port and needs a blackboard reference; found the string `out`",
            "7:7: decorator `retry` has no `child`",
            "8:7: `approach` is missing its port `to`",
        ]
    );
    let f = load("tree:\n  sequnce: [retract]\n").unwrap_err();
    assert_eq!(
        f.diagnostics[0].hint.as_deref(),
        Some("did you mean `sequence`?")
    );
}

#[test]
fn numbers_outside_a_ports_bounds_and_nan_are_refused_at_load() {
    let errs = errors(
        "tree:\n  sequence:\n    - timeout: { seconds: -1.0, child: { wait: { seconds: 1 } } }\n    - retry: { attempts: -2, child: { wait: { seconds: .nan } } }\n    - repeat: { count: -1, child: { wait: { seconds: 0 } } }\n",
    );
    assert_eq!(
        errs,
        vec![
            "3:27: port `seconds` of `timeout` must be ≥ 0; found the number `-1`",
            "4:26: port `attempts` of `retry` must be ≥ 0 or -1; found the number `-2`",
            "4:56: port `seconds` of `wait` must be a number, not NaN; found the number `NaN`",
        ]
    );
}

#[test]
fn checks_names_refs_and_node_shapes() {
    assert_eq!(
        errors("tree:\n  sequence:\n    - retract: { name: up }\n    - retract: { name: up }\n"),
        vec!["4:24: duplicate node name `up`"]
    );
    assert_eq!(
        errors("tree:\n  approach: { to: $1x }\n"),
        vec!["2:19: invalid blackboard reference `$1x`"]
    );
    assert_eq!(
        errors("tree:\n  approach: { to: [$x, 0, 0] }\n"),
        vec!["2:20: `$x`: a blackboard reference must be a whole parameter value"]
    );
    assert_eq!(
        errors("tree:\n  sequence:\n    - retract:\n      approach: { to: home }\n"),
        vec!["4:7: a node has exactly one kind, but this map has 2 keys: `retract`, `approach`"]
    );
    assert_eq!(
        errors("tree:\n  sequence: []\n"),
        vec!["2:13: control node `sequence` has no children"]
    );
    assert_eq!(
        errors("tree:\n  inverter: { children: [retract] }\n"),
        vec!["2:15: decorator `inverter` takes one `child`, not `children`"]
    );
    assert_eq!(
        errors("tree:\n  retract: { child: always_success }\n"),
        vec!["2:21: `retract` is a leaf node and takes no `child`"]
    );
}

#[test]
fn checks_ref_types_against_initial_entries() {
    assert_eq!(
        errors("blackboard: { h: fast }\ntree:\n  retract: { height: $h }\n"),
        vec!["3:22: port `height` of `retract` expects a number, but `$h` starts as string `\"fast\"`"]
    );
}

#[test]
fn checks_subtrees_ports_and_recursion() {
    let errs = errors(
        "tree:\n  sequence:\n    - subtree: { tree: rol }\n    - subtree: { tree: a, x: 1, stroke: 0.1 }\nsubtrees:\n  a:\n    ports: { stroke: in }\n    tree: { subtree: { tree: b, p: $stroke } }\n  b:\n    ports: { p: in }\n    tree: { subtree: { tree: a, stroke: $p } }\n",
    );
    assert_eq!(
        errs,
        vec![
            "3:24: unknown subtree `rol`",
            "4:27: subtree `a` does not declare the port `x`",
            "11:30: recursive subtree: a → b → a",
        ]
    );
    assert_eq!(
        errors(
            "tree: { subtree: { tree: a } }\nsubtrees:\n  a: { ports: { s: in }, tree: retract }\n"
        ),
        vec!["1:9: subtree `a` needs its in port `s` bound"]
    );
}

#[test]
fn an_entry_nothing_writes_is_reported_where_it_is_read() {
    // Main tree: neither the blackboard nor a node writes `target_diamter`.
    assert_eq!(
        errors("blackboard: { target_diameter: 0.3 }\ntree:\n  set_blackboard: { key: x, value: $target_diamter }\n"),
        vec!["3:36: nothing in the tree writes `target_diamter` and the blackboard has no such entry"]
    );
    // Written by a node (an output port, set_blackboard's key) anywhere in the tree: fine,
    // and so is an expression's entry.
    assert_eq!(
        errors("tree:\n  sequence:\n    - set_blackboard: { key: n, value: 1 }\n    - check: { expr: \"n > 0\" }\n    - set_blackboard: { key: m, value: $n }\n"),
        Vec::<String>::new()
    );
    assert_eq!(
        errors("tree:\n  check: { expr: \"passes < 3\" }\n"),
        vec!["2:18: nothing in the tree writes `passes` and the blackboard has no such entry"]
    );
    // A subtree reads its ports and what its own nodes write, not the caller's entries.
    assert_eq!(
        errors("blackboard: { v: 1 }\ntree: { subtree: { tree: a, p: $v } }\nsubtrees:\n  a:\n    ports: { p: in }\n    tree:\n      sequence:\n        - set_blackboard: { key: y, value: $p }\n        - set_blackboard: { key: z, value: $v }\n"),
        vec!["9:44: nothing in subtree `a` writes `v`, and it is not one of the subtree's ports"]
    );
}

#[test]
fn an_expression_that_cannot_be_evaluated_is_refused_at_load() {
    assert_eq!(
        errors("blackboard: { oven_temp: 3 }\ntree:\n  check: { expr: \"oven_temp >= \" }\n"),
        vec!["3:18: expression `oven_temp >= `: `>=` needs 2 operands, found 1"]
    );
    assert_eq!(
        errors("blackboard: { a: 1 }\ntree:\n  precondition: { if: \"a = 2\", child: always_success }\n"),
        vec!["3:23: expression `a = 2`: `=` assigns; a condition only reads entries (write them with `set_blackboard`)"]
    );
    assert_eq!(
        errors("tree:\n  check: { expr: \"\" }\n"),
        vec!["2:18: expression `` is empty"]
    );
}

#[test]
fn a_string_outside_its_ports_choices_is_refused_with_the_nearest_one() {
    let failure = load("blackboard: { a: 1 }\ntree:\n  precondition: { if: \"a > 2\", else: skiped, child: always_success }\n")
        .expect_err("refused");
    assert_eq!(
        failure
            .diagnostics
            .iter()
            .map(Diagnostic::short)
            .collect::<Vec<_>>(),
        vec!["3:38: port `else` of `precondition` does not take `skiped`"]
    );
    assert!(
        failure.to_string().contains("did you mean `skipped`?"),
        "{failure}"
    );
}

#[test]
fn a_scene_that_does_not_exist_is_reported_with_the_folder_it_is_relative_to() {
    let failure =
        load("scene: scenes/pizza_ball.yaml\ntree: always_success\n").expect_err("refused");
    assert_eq!(
        failure.diagnostics.iter().map(Diagnostic::short).collect::<Vec<_>>(),
        vec!["1:8: scene `scenes/pizza_ball.yaml` not found: there is no file `trees/scenes/pizza_ball.yaml`"]
    );
    assert!(
        failure
            .to_string()
            .contains("relative to the tree file's folder, `trees`"),
        "{failure}"
    );
}

/// Files in memory, for include tests.
struct Files(BTreeMap<PathBuf, String>);

impl FileReader for Files {
    fn read(&self, path: &Path) -> Result<Vec<u8>, String> {
        self.0
            .get(path)
            .map(|t| t.as_bytes().to_vec())
            .ok_or_else(|| "No such file or directory".to_string())
    }
}

fn files(list: &[(&str, &str)]) -> Files {
    Files(
        list.iter()
            .map(|(p, t)| (PathBuf::from(p), t.to_string()))
            .collect(),
    )
}

#[test]
fn include_merges_subtrees_relative_to_the_including_file() {
    let fs = files(&[
        (
            "m/main.yaml",
            "include: lib/a.yaml\ntree: { subtree: { tree: up } }\n",
        ),
        (
            "m/lib/a.yaml",
            "include: b.yaml\nsubtrees:\n  up: { tree: { subtree: { tree: down } } }\n",
        ),
        ("m/lib/b.yaml", "subtrees:\n  down: { tree: retract }\n"),
    ]);
    let t = load_with(Path::new("m/main.yaml"), None, &registry(), &fs)
        .unwrap_or_else(|f| panic!("{f}"));
    assert_eq!(
        t.tree.subtrees.keys().collect::<Vec<_>>(),
        vec!["down", "up"]
    );
    assert_eq!(&*t.tree.subtrees["down"].root.span.file, "m/lib/b.yaml");
}

#[test]
fn include_cycles_and_missing_files_are_errors() {
    let fs = files(&[
        ("main.yaml", "include: [a.yaml, gone.yaml]\ntree: retract\n"),
        ("a.yaml", "include: main.yaml\nsubtrees: {}\n"),
    ]);
    let f = load_with(Path::new("main.yaml"), None, &registry(), &fs).unwrap_err();
    let short: Vec<_> = f
        .diagnostics
        .iter()
        .map(|d| format!("{}:{}", d.span.file, d.short()))
        .collect();
    assert_eq!(
        short,
        vec![
            "a.yaml:1:10: include cycle: main.yaml → a.yaml → main.yaml",
            "main.yaml:1:19: cannot include `gone.yaml`: No such file or directory",
        ]
    );
}

#[test]
fn empty_files_and_non_maps_are_errors() {
    assert_eq!(errors(""), vec!["1:1: the file is empty"]);
    assert_eq!(errors("# only a comment\n"), vec!["1:1: the file is empty"]);
    assert_eq!(
        errors("- retract\n"),
        vec!["1:1: a tree file is a map with `tree:`; found a list"]
    );
    assert_eq!(
        errors("name: x\n"),
        vec!["1:1: missing `tree:` (the root node)"]
    );
}
