//! Fuzzes the BehaviorTree.CPP XML importer: any text must import or give placed errors,
//! never a panic, and what imports must be YAML the tree loader reads.
#![no_main]

use std::path::Path;

use libfuzzer_sys::fuzz_target;
use sous_engine::btcpp::import::import;
use sous_engine::yaml::include::DiskReader;
use sous_engine::{yaml, Clock, Registry};

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let registry = Registry::<Clock>::new();
    let file = Path::new("fuzz/in/fuzz.xml");
    match import(file, Some(text), &registry, &DiskReader) {
        Ok(done) => {
            if let Err(failure) = yaml::load_str(&done.yaml, file, &registry) {
                assert!(!failure.to_string().contains("YAML syntax"), "{}", done.yaml);
            }
        }
        Err(notes) => {
            for note in notes {
                let _ = note.to_string();
            }
        }
    }
});
