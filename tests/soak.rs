//! `sous soak` on a small budget: two slicing missions with random faults, each in its own
//! process, end without a crash, leave every output, never exceed the force limit, and the
//! table accounts for each; the faults are those `sous run --faults random` draws for the seed.

use std::fs;

mod common;
mod mission;
use common::OutDir;
use mission::{last_tcp_z, report, sous};

#[test]
fn a_soak_with_random_faults_accounts_for_every_run() {
    let out = OutDir::new("soak");
    let run = sous(&[
        "soak",
        "trees/slicing.yaml",
        "--runs",
        "2",
        "--seed",
        "3",
        "--faults",
        "random",
        "--jobs",
        "2",
        "--quiet",
        "--out",
        out.to_str().expect("utf-8 path"),
    ]);
    let table = String::from_utf8_lossy(&run.stdout);
    assert_eq!(
        run.status.code(),
        Some(0),
        "{table}\n{}",
        String::from_utf8_lossy(&run.stderr)
    );
    assert!(table.contains("| crashed | 0 |"), "{table}");
    assert!(table.contains("| missing outputs | 0 |"), "{table}");
    let ends: Vec<serde_json::Value> =
        serde_json::from_str(&fs::read_to_string(out.join("soak.json")).expect("soak.json"))
            .expect("JSON");
    assert_eq!(ends.len(), 2);
    for e in &ends {
        let seed = e["seed"].as_u64().expect("seed");
        assert!(
            matches!(e["end"].as_str(), Some("succeeded" | "failed")),
            "{e}"
        );
        let dir = out.join(format!("run-{seed}"));
        let r = report(&dir);
        if e["end"] == "failed" {
            assert!(e["reason"].as_str().is_some_and(|r| !r.is_empty()), "{e}");
            assert_eq!(r["status"], "failure");
        } else {
            assert_eq!(r["status"], "success");
            assert!(
                (last_tcp_z(&dir) - 0.30).abs() < 0.01,
                "seed {seed}: the knife is parked"
            );
        }
        let peak = e["peak_contact_force_n"].as_f64().expect("peak force");
        assert!(peak > 1.0 && peak < 30.0, "seed {seed}: {peak} N");
        // Five faults, drawn from the run's seed.
        let faults: Vec<serde_json::Value> = serde_json::from_str(
            &fs::read_to_string(out.join(format!("run-{seed}/faults.json"))).expect("faults"),
        )
        .expect("JSON");
        assert_eq!(faults.len(), 5, "seed {seed}");
        assert_eq!(e["faults"].as_array().map(Vec::len), Some(5));
    }
    assert!(fs::read_to_string(out.join("soak.md"))
        .expect("soak.md")
        .contains("| succeeded |"));
}
