//! `sous nodes`: docs/nodes.md is what `sous nodes --markdown` prints (regenerate it with
//! `cargo run -- nodes --markdown > docs/nodes.md`), one kind's page lists its ports with
//! their ranges and an example, and a misspelt kind is refused with the nearest one.

use std::process::Command;

fn sous(args: &[&str]) -> (i32, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_sous"))
        .args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .expect("run sous");
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

#[test]
fn docs_nodes_md_is_the_generated_reference() {
    let (code, generated, _) = sous(&["nodes", "--markdown"]);
    assert_eq!(code, 0);
    let shipped = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/docs/nodes.md"))
        .expect("docs/nodes.md");
    assert!(
        shipped == generated,
        "docs/nodes.md is stale: run `cargo run -- nodes --markdown > docs/nodes.md`"
    );
    for kind in ["sequence", "retry", "cut", "plan_stroke", "wait"] {
        assert!(generated.contains(&format!("### `{kind}`")), "{kind}");
    }
}

#[test]
fn one_kind_shows_its_ports_ranges_and_an_example() {
    let (code, page, _) = sous(&["nodes", "roll"]);
    assert_eq!(code, 0);
    assert!(page.starts_with("roll (action; needs the robot)"), "{page}");
    assert!(page.contains("direction"), "{page}");
    assert!(page.contains("one of forward | back"), "{page}");
    assert!(page.contains("example (trees/"), "{page}");
    let (code, list, _) = sous(&["nodes"]);
    assert_eq!(code, 0);
    assert!(
        list.contains("control:") && list.contains("  fallback "),
        "{list}"
    );
    let (code, _, err) = sous(&["nodes", "rool"]);
    assert_eq!(code, 1);
    assert!(err.contains("did you mean `roll`"), "{err}");
}
