//! Helpers of the mission tests that drive the `sous` binary: run it from the repository root,
//! read the report it wrote, and where the TCP ended.

use std::fs;
use std::path::Path;
use std::process::{Command, Output};

/// Runs `sous` with `args` from the repository root.
pub fn sous(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_sous"))
        .args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .expect("the sous binary runs")
}

/// The `report.json` a run wrote into `dir`.
pub fn report(dir: &Path) -> serde_json::Value {
    let text = fs::read_to_string(dir.join("report.json")).expect("report.json written");
    serde_json::from_str(&text).expect("report.json is JSON")
}

/// The TCP height in the last telemetry row of the run in `dir`, m.
pub fn last_tcp_z(dir: &Path) -> f64 {
    let csv = fs::read_to_string(dir.join("telemetry.csv")).expect("telemetry");
    let header: Vec<&str> = csv.lines().next().expect("header").split(',').collect();
    let z = header
        .iter()
        .position(|h| *h == "tcp_z_m")
        .expect("tcp_z_m column");
    let last: Vec<&str> = csv.lines().last().expect("rows").split(',').collect();
    last[z].parse().expect("a number")
}
