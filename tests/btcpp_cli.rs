//! `sous export --format btcpp` and `sous import` end to end with the binary's registry: the
//! missions, skill and vision nodes included, go to BT.CPP XML with a `<TreeNodesModel>` of
//! their kinds and come back as trees `sous check` accepts; a node sous lacks is reported at
//! its XML line by `import` and at its YAML line by `check`.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn sous(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_sous"))
        .args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .expect("the sous binary runs")
}

fn text(bytes: &[u8]) -> String {
    String::from_utf8_lossy(bytes).into_owned()
}

fn scratch(name: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join(name);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("scratch dir");
    dir
}

#[test]
fn missions_go_to_bt_cpp_xml_and_back_to_trees_that_check() {
    let dir = scratch("btcpp-missions");
    for mission in ["trees/dough_rolling.yaml", "trees/slicing.yaml"] {
        let stem = Path::new(mission)
            .file_stem()
            .and_then(|s| s.to_str())
            .unwrap_or("tree");
        let xml = dir.join(format!("{stem}.xml"));
        let yaml = dir.join(format!("{stem}.yaml"));
        let xml_s = xml.to_string_lossy().to_string();
        let yaml_s = yaml.to_string_lossy().to_string();
        let out = sous(&["export", mission, "--format", "btcpp", "-o", &xml_s]);
        assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
        let written = std::fs::read_to_string(&xml).expect("xml written");
        assert!(written.contains("<root BTCPP_format=\"4\""), "{written}");
        assert!(written.contains("<TreeNodesModel>"), "{written}");
        // Skill kinds are declared with their ports for Groot2.
        assert!(written.contains("<Action ID=\"Approach\">"), "{written}");
        assert!(written.contains("<input_port name=\"to\""), "{written}");
        let out = sous(&["import", &xml_s, "-o", &yaml_s]);
        assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
        let out = sous(&["check", &yaml_s]);
        assert_eq!(
            out.status.code(),
            Some(0),
            "{mission}: {}",
            text(&out.stderr)
        );
    }
}

#[test]
fn import_reports_unmapped_nodes_and_check_lists_them() {
    let dir = scratch("btcpp-unknown");
    let yaml = dir.join("custom.yaml");
    let yaml_s = yaml.to_string_lossy().to_string();
    let out = sous(&["import", "engine/tests/btcpp/custom.xml", "-o", &yaml_s]);
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
    let stderr = text(&out.stderr);
    assert!(
        stderr.contains("warning: engine/tests/btcpp/custom.xml:7:7: `<OpenGripper>` is not a sous built-in: kept as kind `open_gripper`"),
        "{stderr}"
    );
    let out = sous(&["check", &yaml_s]);
    assert_eq!(out.status.code(), Some(1));
    let stderr = text(&out.stderr);
    assert!(
        stderr.contains("error: unknown node kind `open_gripper`"),
        "{stderr}"
    );
    assert!(stderr.contains("custom.yaml:6:7"), "{stderr}");
    let out = sous(&["import", "engine/tests/malformed/empty.yaml"]);
    assert_eq!(out.status.code(), Some(1), "{}", text(&out.stderr));
    assert!(
        text(&out.stderr).contains("malformed XML"),
        "{}",
        text(&out.stderr)
    );
}
