//! `sous import` on hand-written BehaviorTree.CPP XML: each construct gives the exact YAML of
//! `tests/btcpp/*.yaml` (and warnings of `*.warnings`), the imported tree runs to the values
//! BT.CPP's semantics give, malformed input is refused at its line and column, and export
//! declares the kinds BT.CPP lacks with their ports.

use std::path::Path;

use sous_engine::btcpp::{export::export, import::import, Note};
use sous_engine::yaml::include::DiskReader;
use sous_engine::{
    yaml, Category, Clock, NodeSpec, PortDecl, Registry, Runner, Status, Value, ValueType,
};

fn imported(xml: &str) -> (String, Vec<String>) {
    let registry = Registry::<Clock>::new();
    match import(Path::new(xml), None, &registry, &DiskReader) {
        Ok(i) => (i.yaml, i.warnings.iter().map(Note::to_string).collect()),
        Err(notes) => panic!("{xml} does not import: {notes:#?}"),
    }
}

fn expected(path: &str) -> String {
    std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{path}: {e}"))
}

#[test]
fn every_built_in_construct_imports_to_the_expected_yaml_and_runs() {
    let (text, warnings) = imported("tests/btcpp/constructs.xml");
    assert_eq!(text, expected("tests/btcpp/constructs.yaml"));
    assert!(warnings.is_empty(), "{warnings:#?}");
    let registry = Registry::<Clock>::new();
    let (mut tree, _) = yaml::load_tree(Path::new("tests/btcpp/constructs.yaml"), &registry)
        .unwrap_or_else(|f| panic!("{f}"));
    let outcome = Runner::new().run(&mut tree, &mut Clock::new());
    assert_eq!((outcome.status, outcome.ticks), (Status::Success, 3));
    let bb = tree.blackboard();
    assert_eq!(bb.get("orders"), Some(&Value::Int(2)));
    assert_eq!(bb.get("served"), Some(&Value::Int(20)));
    assert_eq!(bb.get("tries"), Some(&Value::Int(2)));
    assert_eq!(bb.get("finished"), Some(&Value::Bool(true)));
    // Fallbacks, branches, the switch, run_once, both subtree calls and `_onSuccess`, in order.
    assert_eq!(
        bb.get("log"),
        Some(&Value::String("fbwsothymebasil!".into()))
    );
    assert_eq!(bb.get("limit"), None, "unset by UnsetBlackboard");
}

#[test]
fn nodes_sous_lacks_are_kept_by_name_and_reported_where_they_are() {
    let (text, warnings) = imported("tests/btcpp/custom.xml");
    assert_eq!(text, expected("tests/btcpp/custom.yaml"));
    let want: Vec<String> = expected("tests/btcpp/custom.warnings")
        .lines()
        .map(str::to_string)
        .collect();
    assert_eq!(warnings, want);
    // `sous check` then lists exactly the kinds sous does not have, at their YAML lines.
    let registry = Registry::<Clock>::new();
    let failure = yaml::load_file(Path::new("tests/btcpp/custom.yaml"), &registry)
        .expect_err("unknown kinds");
    let short: Vec<String> = failure.diagnostics.iter().map(|d| d.short()).collect();
    assert_eq!(
        short,
        [
            "6:7: unknown node kind `open_gripper`",
            "10:13: unknown node kind `approach_object`",
            "11:13: unknown node kind `is_object_grasped`",
            "23:11: unknown node kind `move_cloth`",
        ]
    );
}

/// The errors of importing `xml` (given as the file `bad.xml`), as `line:column: message`.
fn errors(xml: &str) -> Vec<String> {
    let registry = Registry::<Clock>::new();
    match import(Path::new("bad.xml"), Some(xml), &registry, &DiskReader) {
        Ok(i) => panic!("imported:\n{}", i.yaml),
        Err(notes) => notes
            .iter()
            .filter(|n| n.error)
            .map(|n| format!("{}:{}: {}", n.span.line, n.span.column, n.message))
            .collect(),
    }
}

#[test]
fn malformed_xml_and_unknown_attributes_are_errors_at_their_place() {
    assert_eq!(
        errors("<root BTCPP_format=\"4\">\n  <BehaviorTree ID=\"T\">\n    <Sequence>\n  </BehaviorTree>\n</root>\n"),
        ["4:3: malformed XML: expected 'Sequence' tag, not 'BehaviorTree'"]
    );
    // A bare `&` is accepted as BT.CPP's parser does; the place after it is still the file's.
    assert_eq!(
        errors("<root>\n <BehaviorTree ID=\"T\">\n  <ScriptCondition code=\"a && b\" x=1/>\n </BehaviorTree>\n</root>"),
        ["3:36: malformed XML: expected a quote not '1'"]
    );
    assert_eq!(
        errors(concat!(
            "<root BTCPP_format=\"4\" main=\"T\">\n",
            "  <BehaviorTree ID=\"T\">\n",
            "    <Sequence>\n",
            "      <Timeout msc=\"10\"><AlwaysSuccess/></Timeout>\n",
            "      <RetryUntilSuccessful><AlwaysSuccess/></RetryUntilSuccessful>\n",
            "      <Switch2 variable=\"{m}\" case_1=\"a\" case_3=\"c\"><AlwaysSuccess/></Switch2>\n",
            "      <Sleep msec=\"soon\"/>\n",
            "      <SubTree ID=\"Nowhere\"/>\n",
            "      <SetBlackboard output_key=\"{bad key}\" value=\"1\"/>\n",
            "    </Sequence>\n",
            "  </BehaviorTree>\n",
            "</root>\n"
        )),
        [
            "1:24: unknown attribute `main` of `<root>`",
            "4:7: `<Timeout>` is missing its attribute `msec`",
            "4:16: unknown attribute `msc` of `<Timeout>` (its attributes: msec)",
            "5:7: `<RetryUntilSuccessful>` is missing its attribute `num_attempts`",
            "6:7: `<Switch2>` is missing `case_2`",
            "6:42: unknown attribute `case_3` of `<Switch2>` (its attributes: variable, case_1 … case_2)",
            "7:14: `msec` takes milliseconds; found `soon`",
            "8:16: subtree `Nowhere` is not declared (or is the main tree)",
            "9:22: `output_key`: `bad key` is not a sous entry name (letters, digits and `_`)",
        ]
    );
}

#[test]
fn include_cycles_and_missing_files_are_errors() {
    let dir = std::env::temp_dir().join(format!("sous-btcpp-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    let a = dir.join("a.xml");
    std::fs::write(&a, "<root><include path=\"b.xml\"/><BehaviorTree ID=\"A\"><AlwaysSuccess/></BehaviorTree></root>").expect("write");
    std::fs::write(
        dir.join("b.xml"),
        "<root><include path=\"a.xml\"/><include path=\"none.xml\"/></root>",
    )
    .expect("write");
    let registry = Registry::<Clock>::new();
    let notes = import(&a, None, &registry, &DiskReader).expect_err("a cycle");
    let messages: Vec<&str> = notes
        .iter()
        .filter(|n| n.error)
        .map(|n| n.message.as_str())
        .collect();
    assert_eq!(messages.len(), 2, "{messages:#?}");
    assert!(
        messages.iter().any(|m| m.starts_with("include cycle: ")),
        "{messages:#?}"
    );
    assert!(
        messages.iter().any(|m| m.starts_with("cannot read ")),
        "{messages:#?}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn export_declares_every_kind_bt_cpp_lacks_with_its_ports() {
    let mut registry = Registry::<Clock>::new();
    let spec = NodeSpec::new("fake_move", Category::Action, "Moves nowhere.")
        .port(PortDecl::input("speed", ValueType::Float, "Speed in m/s.").default(0.1))
        .port(PortDecl::output(
            "reached",
            ValueType::Bool,
            "Whether it arrived.",
        ));
    registry
        .register_action(spec, |_| Err("not built in this test".into()))
        .expect("registers");
    let text = concat!(
        "name: moves\n",
        "tree:\n",
        "  sequence:\n",
        "    - fake_move: { speed: 0.2, reached: $reached, _while: \"reached == false || true\" }\n",
        "    - repeat_until_success: { max_attempts: 2, child: { check: { expr: \"reached\" } } }\n",
        "    - wait: { seconds: 0.25 }\n",
    );
    let loaded =
        yaml::load_str(text, Path::new("moves.yaml"), &registry).unwrap_or_else(|f| panic!("{f}"));
    let xml = export(&loaded.tree, &registry).expect("exports").xml;
    let want = concat!(
        "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n",
        "<root BTCPP_format=\"4\" main_tree_to_execute=\"moves\">\n",
        "  <BehaviorTree ID=\"moves\">\n",
        "    <Sequence>\n",
        "      <FakeMove reached=\"{reached}\" speed=\"0.2\" _while=\"reached == false || true\"/>\n",
        "      <RepeatUntilSuccess max_attempts=\"2\">\n",
        "        <ScriptCondition code=\"reached\"/>\n",
        "      </RepeatUntilSuccess>\n",
        "      <Sleep msec=\"250\"/>\n",
        "    </Sequence>\n",
        "  </BehaviorTree>\n",
        "  <TreeNodesModel>\n",
        "    <Action ID=\"FakeMove\">\n",
        "      <input_port name=\"speed\" type=\"float\" default=\"0.1\">Speed in m/s.</input_port>\n",
        "      <output_port name=\"reached\" type=\"bool\">Whether it arrived.</output_port>\n",
        "    </Action>\n",
        "    <Decorator ID=\"RepeatUntilSuccess\">\n",
    );
    assert!(xml.starts_with(want), "{xml}");
    // And back: the kinds BT.CPP lacks come home by name.
    let back = import(Path::new("moves.xml"), Some(&xml), &registry, &DiskReader).expect("imports");
    let again = yaml::load_str(&back.yaml, Path::new("moves.yaml"), &registry)
        .unwrap_or_else(|f| panic!("{f}\n{}", back.yaml));
    assert_eq!(again.tree.root.children.len(), 3);
    assert_eq!(again.tree.root.children[1].kind, "repeat_until_success");
    let code = |t: &sous_engine::TreeDef| t.root.children[0].conditions[0].code.clone();
    assert_eq!(code(&again.tree), code(&loaded.tree));
}
