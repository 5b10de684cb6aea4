//! `sous view` and `sous run --view` in a real headless browser (Debian's Chromium over the
//! DevTools protocol): after seeks on a recorded dough run, every node's status and colour on
//! the page and the blackboard panel equal what trace.jsonl says at that time; a live run is
//! followed while it runs, and its files are byte-identical to a run without the viewer; the
//! server refuses paths outside the run directory however they are spelt.

mod browser;

use std::collections::BTreeMap;
use std::io::{BufRead, BufReader, Read, Write};
use std::net::TcpStream;
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::sync::mpsc;
use std::time::Duration;

use browser::Browser;
use serde_json::{json, Value};

const DOUGH: &str = "trees/dough_rolling.yaml";

fn scratch(name: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!("viewer-{name}"));
    let _ = std::fs::remove_dir_all(&dir);
    dir
}

fn sous() -> Command {
    let mut c = Command::new(env!("CARGO_BIN_EXE_sous"));
    c.current_dir(env!("CARGO_MANIFEST_DIR"));
    c
}

/// Runs the dough mission for `seconds` of simulated time into `out`, without the viewer.
fn record(out: &Path, seconds: f64) {
    let status = sous()
        .args([
            "run",
            DOUGH,
            "--quiet",
            "--max-seconds",
            &seconds.to_string(),
            "-o",
        ])
        .arg(out)
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .status()
        .expect("run sous");
    // Stopped by --max-seconds: the run did not succeed, and wrote everything.
    assert_eq!(status.code(), Some(1));
    assert!(out.join("report.json").is_file());
}

/// Starts `cmd` with stderr piped; returns the child and the viewer's URL it printed.
fn start_with_url(mut cmd: Command) -> (Child, String) {
    let mut child = cmd
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .expect("start sous");
    let stderr = child.stderr.take().expect("stderr");
    let (tx, rx) = mpsc::channel();
    std::thread::spawn(move || {
        for line in BufReader::new(stderr).lines().map_while(Result::ok) {
            if let Some(at) = line.find("http://") {
                let url = line[at..]
                    .split_whitespace()
                    .next()
                    .unwrap_or("")
                    .to_string();
                let _ = tx.send(url);
            }
        }
    });
    let url = rx
        .recv_timeout(Duration::from_secs(120))
        .expect("sous printed the viewer's URL");
    (child, url)
}

/// What trace.jsonl says at time `t`: each node's status by index, and the blackboard
/// (scoped keys `scope/key`), starting from tree.json's initial entries.
fn fold(dir: &Path, t: f64) -> (Vec<String>, BTreeMap<String, Value>) {
    let map: Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("tree.json")).expect("tree.json"))
            .expect("tree.json is JSON");
    let n = map["nodes"].as_array().expect("nodes").len();
    let mut statuses = vec!["idle".to_string(); n];
    let mut board: BTreeMap<String, Value> = map["blackboard"]
        .as_object()
        .expect("blackboard")
        .iter()
        .map(|(k, v)| (k.clone(), v.clone()))
        .collect();
    let trace = std::fs::read_to_string(dir.join("trace.jsonl")).expect("trace");
    for line in trace.lines() {
        let e: Value = serde_json::from_str(line).expect("trace line");
        if e["t"].as_f64().expect("t") > t {
            break;
        }
        if e["event"] == "status" {
            let i = e["i"].as_u64().expect("i") as usize;
            statuses[i] = e["to"].as_str().expect("to").to_string();
        } else {
            let scope = e["scope"].as_str().expect("scope");
            let key = e["key"].as_str().expect("key");
            let key = if scope.is_empty() {
                key.to_string()
            } else {
                format!("{scope}/{key}")
            };
            board.insert(key, e["value"].clone());
        }
    }
    (statuses, board)
}

/// The page's tree rows (status and badge colour) and blackboard rows, as the DOM shows them.
const READ_PAGE: &str = "(() => ({
  rows: [...document.querySelectorAll('#tree .node')].map(r => ({
    i: +r.dataset.i, status: r.dataset.status,
    colour: getComputedStyle(r.querySelector('.badge')).backgroundColor })),
  board: Object.fromEntries([...document.querySelectorAll('#blackboard .entry:not([hidden])')].map(r =>
    [r.dataset.key, JSON.parse(r.dataset.value)])),
}))()";

/// The badge colour of each status that has one (viewer.css).
fn colour(status: &str) -> Option<&'static str> {
    match status {
        "running" => Some("rgb(240, 160, 32)"),
        "success" => Some("rgb(46, 158, 68)"),
        "failure" => Some("rgb(211, 58, 44)"),
        "skipped" => Some("rgb(140, 150, 160)"),
        _ => None,
    }
}

fn same_value(a: &Value, b: &Value) -> bool {
    match (a, b) {
        (Value::Number(x), Value::Number(y)) => x.as_f64() == y.as_f64(),
        (Value::Array(x), Value::Array(y)) => {
            x.len() == y.len() && x.iter().zip(y).all(|(a, b)| same_value(a, b))
        }
        (Value::Object(x), Value::Object(y)) => {
            x.len() == y.len()
                && x.iter()
                    .all(|(k, v)| y.get(k).is_some_and(|w| same_value(v, w)))
        }
        _ => a == b,
    }
}

#[test]
fn seeking_a_recorded_run_shows_the_statuses_and_blackboard_of_the_trace() {
    let dir = scratch("recorded");
    record(&dir, 40.0);
    let (mut server, url) = start_with_url({
        let mut c = sous();
        c.arg("view").arg(&dir).args(["--port", "0"]);
        c
    });
    let mut b = Browser::launch("recorded");
    b.goto(&url);
    b.wait_for(
        "window.sousView && sousView.finished() && sousView.settled()",
        Duration::from_secs(60),
    );
    let end = b.eval("sousView.endTime()").as_f64().expect("end time");
    assert!(end > 39.0, "the page read the run to its end: {end} s");
    let mut active = 0;
    for t in [3.0, 17.345, end] {
        b.eval(&format!("sousView.seek({t})"));
        let page = b.eval(READ_PAGE);
        let (statuses, board) = fold(&dir, t);
        let rows = page["rows"].as_array().expect("rows");
        assert_eq!(rows.len(), statuses.len(), "one row per node");
        for row in rows {
            let i = row["i"].as_u64().expect("i") as usize;
            let status = row["status"].as_str().expect("status");
            assert_eq!(status, statuses[i], "node {i} at t = {t} s");
            if let Some(c) = colour(status) {
                assert_eq!(row["colour"], json!(c), "colour of node {i} at t = {t} s");
                active += 1;
            }
        }
        let shown = page["board"].as_object().expect("board");
        assert_eq!(
            shown.keys().collect::<Vec<_>>(),
            board.keys().collect::<Vec<_>>(),
            "blackboard keys at t = {t} s"
        );
        for (k, v) in &board {
            assert!(
                same_value(&shown[k], v),
                "{k} at t = {t} s: page {} trace {v}",
                shown[k]
            );
        }
    }
    assert!(
        active > 5,
        "the seeks showed running or finished nodes ({active})"
    );
    // The picture for people: mid-stroke, the rolling node selected.
    b.eval(
        "sousView.select(+[...document.querySelectorAll('#tree .node')]
           .find(r => r.dataset.id === 'roll_forward').dataset.i, 30.0)",
    );
    let shot = dir.join("viewer.png");
    b.screenshot(&shot);
    assert!(std::fs::metadata(&shot).expect("screenshot").len() > 10_000);

    // Only the run's own files, however the path is spelt.
    let addr = url
        .trim_start_matches("http://")
        .trim_end_matches('/')
        .to_string();
    let get = |path: &str, host: &str| -> String {
        let mut s = TcpStream::connect(&addr).expect("connect");
        write!(
            s,
            "GET {path} HTTP/1.1\r\nHost: {host}\r\nConnection: close\r\n\r\n"
        )
        .expect("send");
        let mut reply = String::new();
        let _ = s.read_to_string(&mut reply);
        reply.lines().next().unwrap_or("").to_string()
    };
    assert!(get("/run/report.json", &addr).contains(" 200 "));
    for bad in [
        "/run/../Cargo.toml",
        "/run/%2e%2e/Cargo.toml",
        "/run/..%2fCargo.toml",
        "/run/%2E%2E%2F%2E%2E%2Fetc%2Fpasswd",
        "/run//etc/passwd",
        "/run/..%5cCargo.toml",
    ] {
        assert!(
            get(bad, &addr).contains(" 403 "),
            "{bad}: {}",
            get(bad, &addr)
        );
    }
    assert!(get("/../Cargo.toml", &addr).contains(" 404 "));
    assert!(
        get("/", "attacker.example:80").contains(" 403 "),
        "DNS rebinding"
    );
    let _ = server.kill();
    let _ = server.wait();
}

#[test]
fn a_live_run_is_followed_and_writes_the_same_files_as_without_the_viewer() {
    let live = scratch("live");
    let plain = scratch("plain");
    let mut b = Browser::launch("live");
    let (mut run, url) = start_with_url({
        let mut c = sous();
        c.args([
            "run",
            DOUGH,
            "--max-seconds",
            "90",
            "--view",
            "--port",
            "0",
            "-o",
        ])
        .arg(&live);
        c
    });
    b.goto(&url);
    b.wait_for(
        "window.sousView && sousView.events() > 0",
        Duration::from_secs(60),
    );
    let first = b.eval("({ end: sousView.endTime(), events: sousView.events(), finished: sousView.finished(), statuses: sousView.statuses() })");
    std::thread::sleep(Duration::from_secs(3));
    let later = b.eval("({ end: sousView.endTime(), events: sousView.events(), finished: sousView.finished(), statuses: sousView.statuses() })");
    assert_eq!(first["finished"], json!(false), "the run was still going");
    assert!(
        later["end"].as_f64() > first["end"].as_f64(),
        "the page followed the run: {} s, then {} s",
        first["end"],
        later["end"]
    );
    assert!(later["events"].as_u64() > first["events"].as_u64());
    assert_ne!(
        first["statuses"], later["statuses"],
        "statuses changed on the page"
    );
    // Closing the page does not disturb the run.
    drop(b);
    assert_eq!(
        run.wait().expect("run ends").code(),
        Some(1),
        "stopped at 90 s"
    );
    record(&plain, 90.0);
    for file in ["trace.jsonl", "telemetry.csv", "tree.json", "summary.md"] {
        let a = std::fs::read(live.join(file)).expect("live file");
        let b = std::fs::read(plain.join(file)).expect("plain file");
        if file == "summary.md" {
            // The summary states the wall time; everything else must match.
            let strip = |t: &[u8]| -> Vec<String> {
                String::from_utf8_lossy(t)
                    .lines()
                    .filter(|l| !l.contains("wall") && !l.contains("real time"))
                    .map(String::from)
                    .collect()
            };
            assert_eq!(strip(&a), strip(&b), "{file}");
        } else {
            assert!(a == b, "{file} differs with --view");
        }
    }
}
