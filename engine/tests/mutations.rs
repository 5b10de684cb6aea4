//! Fuzzing on the stable toolchain, in every test run: seeded mutations of the malformed
//! corpus and of the shipped trees and tree tests (byte flips, YAML punctuation inserted,
//! lines dropped or doubled, truncation) fed to the tree loader and the tree-test reader.
//! Every mutant must load or give diagnostics whose places lie inside its text; nothing may
//! panic. The cargo-fuzz targets under `fuzz/` explore further with coverage (nightly).

use std::path::{Path, PathBuf};

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use sous_engine::testing::mutate::mutate;
use sous_engine::testing::spec::load_test_with;
use sous_engine::yaml::include::DiskReader;
use sous_engine::{yaml, Clock, Registry, Tree};

/// Mutants per seed file: enough to reach every loader stage from every file in a second;
/// `SOUS_FUZZ_MUTANTS=N` runs a longer campaign.
fn mutants() -> usize {
    std::env::var("SOUS_FUZZ_MUTANTS")
        .ok()
        .and_then(|n| n.parse().ok())
        .unwrap_or(300)
}
fn seeds() -> Vec<PathBuf> {
    let mut files = Vec::new();
    for dir in [
        "tests/malformed",
        "../trees/tests",
        "../trees/examples",
        "../trees",
    ] {
        for entry in std::fs::read_dir(dir).expect("seed directory") {
            let path = entry.expect("entry").path();
            if path.extension().is_some_and(|e| e == "yaml") {
                files.push(path);
            }
        }
    }
    files.sort();
    files
}

/// Diagnostics must render, and those that point into the mutated text must point at a line
/// and column that exist there (1-based; one past the last line for "unexpected end").
/// Others point into another file (the tree a test names, an include) or nowhere (line 0).
fn check_places(text: &str, failure: &yaml::LoadFailure, file: &Path) -> usize {
    let rendered = failure.to_string();
    assert!(rendered.contains("error"), "{}: {rendered}", file.display());
    // YAML breaks lines at a lone `\r` too (a mutant may hold one), as the parser counts.
    let lone_cr = text.matches('\r').count() - text.matches("\r\n").count();
    let lines = (text.split('\n').count() + lone_cr) as u32;
    let name = file.to_string_lossy();
    let mut checked = 0;
    for d in &failure.diagnostics {
        if *d.span.file != *name || d.span.line == 0 {
            continue;
        }
        checked += 1;
        assert!(
            d.span.line <= lines + 1 && d.span.column >= 1,
            "{}: diagnostic outside the text ({lines} lines): {}\n{text}",
            file.display(),
            d.short()
        );
    }
    checked
}

#[test]
fn mutated_trees_load_or_give_placed_diagnostics_and_never_panic() {
    let registry = Registry::<Clock>::new();
    let mut rng = ChaCha8Rng::seed_from_u64(0x5005);
    let mut failures = 0usize;
    let mut placed = 0usize;
    let files = seeds();
    assert!(files.len() > 30, "{} seed files", files.len());
    for file in &files {
        let text =
            String::from_utf8_lossy(&std::fs::read(file).expect("seed readable")).into_owned();
        for _ in 0..mutants() {
            let mutant = mutate(&mut rng, &text);
            match yaml::load_str(&mutant, file, &registry) {
                Ok(loaded) => {
                    let _ = yaml::render::ascii(&loaded.tree);
                    if let Err(errors) = Tree::build(&loaded.tree, &registry) {
                        let failure = yaml::build_failure(errors, loaded);
                        placed += check_places(&mutant, &failure, file);
                        failures += 1;
                    }
                }
                Err(failure) => {
                    placed += check_places(&mutant, &failure, file);
                    failures += 1;
                }
            }
        }
    }
    // The mutations must mostly break things, or the test explores nothing.
    assert!(
        failures > files.len() * mutants() / 2,
        "{failures} failures"
    );
    // And the places must mostly be checked against the mutant itself.
    assert!(
        placed > failures / 2,
        "{placed} of {failures} failures placed in the mutated text"
    );
}

#[test]
fn mutated_tree_tests_read_or_give_placed_diagnostics_and_never_panic() {
    let registry = Registry::<Clock>::new();
    let mut rng = ChaCha8Rng::seed_from_u64(0x7e57);
    for file in seeds()
        .iter()
        .filter(|f| f.to_string_lossy().ends_with(".test.yaml"))
    {
        let text =
            String::from_utf8_lossy(&std::fs::read(file).expect("seed readable")).into_owned();
        for _ in 0..mutants() {
            let mutant = mutate(&mut rng, &text);
            if let Err(failure) = load_test_with(file, Some(&mutant), &registry, &DiskReader) {
                check_places(&mutant, &failure, file);
            }
        }
    }
}

/// The BT.CPP XML seeds: the importer's fixtures and every engine-only tree exported.
fn xml_seeds(registry: &Registry<Clock>) -> Vec<(PathBuf, String)> {
    let mut seeds = Vec::new();
    for entry in std::fs::read_dir("tests/btcpp").expect("fixtures") {
        let path = entry.expect("entry").path();
        if path.extension().is_some_and(|e| e == "xml") {
            let text = std::fs::read_to_string(&path).expect("seed readable");
            seeds.push((path, text));
        }
    }
    for path in seeds_of_trees() {
        if let Ok(loaded) = yaml::load_file(&path, registry) {
            if let Ok(exported) = sous_engine::btcpp::export::export(&loaded.tree, registry) {
                seeds.push((path.with_extension("xml"), exported.xml));
            }
        }
    }
    seeds.sort_by(|a, b| a.0.cmp(&b.0));
    seeds
}

fn seeds_of_trees() -> Vec<PathBuf> {
    seeds()
        .into_iter()
        .filter(|p| !p.to_string_lossy().ends_with(".test.yaml"))
        .collect()
}

#[test]
fn mutated_bt_cpp_xml_imports_or_gives_placed_errors_and_never_panics() {
    let registry = Registry::<Clock>::new();
    let mut rng = ChaCha8Rng::seed_from_u64(0xb7c9);
    let seeds = xml_seeds(&registry);
    assert!(seeds.len() > 10, "{} XML seeds", seeds.len());
    let (mut refused, mut imported) = (0usize, 0usize);
    for (file, text) in &seeds {
        for _ in 0..mutants() {
            let mutant = mutate(&mut rng, text);
            match sous_engine::btcpp::import::import(file, Some(&mutant), &registry, &DiskReader) {
                Ok(done) => {
                    imported += 1;
                    // What imports must load (or give diagnostics) as a tree file would.
                    // The YAML writer must always write YAML, whatever names and texts it got.
                    if let Err(failure) = yaml::load_str(&done.yaml, file, &registry) {
                        let rendered = failure.to_string();
                        assert!(
                            !rendered.contains("YAML syntax"),
                            "{}: the importer wrote malformed YAML:\n{rendered}\n{}",
                            file.display(),
                            done.yaml
                        );
                    }
                }
                Err(notes) => {
                    refused += 1;
                    let lines = mutant.split('\n').count() as u32;
                    let name = file.display().to_string();
                    for n in notes
                        .iter()
                        .filter(|n| *n.span.file == *name && n.span.line > 0)
                    {
                        assert!(
                            n.span.line <= lines + 1 && n.span.column >= 1,
                            "{name}: note outside the text ({lines} lines): {n}\n{mutant}"
                        );
                    }
                }
            }
        }
    }
    assert!(
        refused > seeds.len() * mutants() / 4,
        "{refused} refused, {imported} imported"
    );
}
