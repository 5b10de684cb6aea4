//! Round trip through BehaviorTree.CPP XML: every tree test under `trees/tests/` whose tree
//! uses only the engine's built-ins is exported to XML, imported back, loaded from the YAML
//! the importer wrote, and run again; each case must give the same status, root ticks,
//! expectations met and status trace as the original tree. A tree the export has to
//! approximate (a port BT.CPP has no attribute for, such as `retry`'s `give_up_on`) is not
//! compared, but the export must say what it left out.

use std::path::Path;

use sous_engine::btcpp::{export::export, import::import};
use sous_engine::testing::run_case;
use sous_engine::testing::spec::load_test_file;
use sous_engine::yaml::include::DiskReader;
use sous_engine::{yaml, Clock, Registry};

#[test]
fn engine_only_tree_tests_give_the_same_results_after_export_and_import() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../trees/tests");
    let mut files: Vec<_> = std::fs::read_dir(&dir)
        .expect("trees/tests exists")
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.to_string_lossy().ends_with(".test.yaml"))
        .collect();
    files.sort();
    let registry = Registry::<Clock>::new();
    let mut differ = Vec::new();
    let (mut trees, mut cases) = (0, 0);
    let mut lossy = Vec::new();
    for file in &files {
        let Ok(loaded) = load_test_file(file, &registry) else {
            // Trees of skill and vision nodes need the binary's registry.
            continue;
        };
        trees += 1;
        let name = file.display();
        let xml = match export(&loaded.tree, &registry) {
            Ok(e) if e.warnings.is_empty() => e.xml,
            Ok(e) => {
                lossy.push(format!("{name}: {:?}", e.warnings));
                continue;
            }
            Err(notes) => {
                differ.push(format!("{name}: export failed: {notes:?}"));
                continue;
            }
        };
        let xml_path = loaded.tree.source.with_extension("xml");
        let imported = match import(&xml_path, Some(&xml), &registry, &DiskReader) {
            Ok(i) => i,
            Err(notes) => {
                differ.push(format!("{name}: import failed: {notes:?}\n{xml}"));
                continue;
            }
        };
        let back = match yaml::load_str(&imported.yaml, &loaded.tree.source, &registry) {
            Ok(l) => l.tree,
            Err(failure) => {
                differ.push(format!(
                    "{name}: the imported YAML does not load:\n{failure}\n{}",
                    imported.yaml
                ));
                continue;
            }
        };
        for case in &loaded.file.cases {
            cases += 1;
            let before = run_case(&loaded.tree, &registry, case, &mut Clock::new());
            let after = run_case(&back, &registry, case, &mut Clock::new());
            let summary = |r: &sous_engine::testing::CaseReport| {
                (r.status, r.ticks, r.mismatches.len(), r.trace.clone())
            };
            if summary(&before) != summary(&after) {
                differ.push(format!(
                    "{name} / {}:\n  before: {:?}\n  after:  {:?}\n{}",
                    case.name,
                    summary(&before),
                    summary(&after),
                    imported.yaml
                ));
            }
        }
    }
    println!(
        "{trees} tree tests, {cases} cases round-tripped; not compared (the export warned):\n{}",
        lossy.join("\n")
    );
    assert!(
        trees - lossy.len() >= 10,
        "{trees} engine-only tree tests, {} approximated",
        lossy.len()
    );
    assert!(
        differ.is_empty(),
        "{} of {cases} cases differ after the round trip:\n{}",
        differ.len(),
        differ.join("\n")
    );
}
