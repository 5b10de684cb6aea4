//! The viewer in a real browser on a large run: a 1 000-node tree whose run writes about
//! 100 000 trace events (the engine on the simulation clock, the real trace and tree-map
//! writers), served by the real server, drawn by headless Chromium. Prints the tree's drawing
//! time, the time until the page has read the whole run, and the time a seek takes (JavaScript,
//! style and layout), over 120 seeks, each far from the one before (37/60 of the run on).
//!
//!   cargo bench --bench viewer

// Shared with the tests, which also take screenshots.
#[allow(dead_code)]
#[path = "../tests/browser/mod.rs"]
mod browser;

use std::fmt::Write;
use std::time::{Duration, Instant};

use sous::view::ViewServer;
use sous_engine::yaml::loader::load_str;
use sous_engine::{Clock, Registry, Runner, Tree};
use sous_report::tree_map::tree_map;
use sous_report::{ExistingRun, RunOutputs, RunResult, RunStatus};

/// 10 groups of 98 leaves under a sequence under a repeat, 8 more leaves: 1 000 nodes.
fn tree_yaml(passes: u32) -> String {
    let mut y =
        String::from("name: viewer_bench\nblackboard: { level: 0 }\ntree:\n  repeat:\n    count: ");
    let _ = writeln!(y, "{passes}");
    y.push_str("    child:\n      sequence:\n");
    for g in 0..10 {
        y.push_str("        - sequence:\n");
        for j in 0..98 {
            if j % 2 == 0 {
                let _ = writeln!(y, "            - wait: {{ name: w{g}_{j}, seconds: 0.01 }}");
            } else {
                let _ = writeln!(
                    y,
                    "            - set_blackboard: {{ name: s{g}_{j}, key: k{g}_{j}, value: {j} }}"
                );
            }
        }
    }
    for j in 0..8 {
        let _ = writeln!(y, "        - always_success: {{ name: tail{j} }}");
    }
    y
}

fn main() {
    let dir = std::env::temp_dir().join(format!("sous-viewer-bench-{}", std::process::id()));
    let registry = Registry::<Clock>::new();
    let text = tree_yaml(40);
    let loaded = load_str(&text, "viewer_bench.yaml".as_ref(), &registry).expect("loads");
    let mut tree = Tree::build(&loaded.tree, &registry).expect("builds");
    let mut outputs = RunOutputs::create(&dir, ExistingRun::Overwrite).expect("out dir");
    outputs
        .write_tree_map(&tree_map(
            "viewer_bench",
            "viewer_bench.yaml".into(),
            &tree,
            &loaded.tree,
            &loaded.sources,
        ))
        .expect("tree.json");
    let (observer, trace) = outputs.trace().expect("trace").shared();
    tree.add_observer(Box::new(observer));
    let outcome = Runner::new()
        .max_seconds(36_000.0)
        .expect("limit")
        .run(&mut tree, &mut Clock::new());
    let events = trace.finish().expect("trace written");
    outputs
        .finish(RunResult {
            status: RunStatus::of(outcome.status),
            reason: outcome.reason,
            tree: "viewer_bench.yaml".into(),
            scene: None,
            seed: 0,
            integrator: None,
            sim_time_s: outcome.time,
            wall_time_s: 0.0,
            metrics: Vec::new(),
            details: Vec::new(),
        })
        .expect("report");

    let server = ViewServer::start(&dir, [127, 0, 0, 1].into(), 0).expect("server");
    let mut b = browser::Browser::launch("bench");
    let started = Instant::now();
    b.goto(&server.url());
    b.wait_for(
        "window.sousView && sousView.finished() && sousView.settled()",
        Duration::from_secs(120),
    );
    let loaded_s = started.elapsed().as_secs_f64();
    let nodes = b.eval("document.querySelectorAll('#tree .node').length");
    let draw_ms = b
        .eval("sousView.timings.treeDrawMs")
        .as_f64()
        .unwrap_or(f64::NAN);
    let end = b.eval("sousView.endTime()").as_f64().unwrap_or(0.0);
    let seeks = b.eval(&format!(
        "(() => {{ const ms = []; for (let k = 0; k < 120; k++) {{
             const t = ((k * 37) % 60 + 0.5) / 60 * {end};
             const t0 = performance.now(); sousView.seek(t); document.body.offsetHeight;
             ms.push(performance.now() - t0); }} return ms; }})()"
    ));
    if std::env::var_os("SOUS_BENCH_VERBOSE").is_some() {
        println!("  seeks in order (ms): {seeks}");
    }
    let mut ms: Vec<f64> = seeks
        .as_array()
        .expect("seek times")
        .iter()
        .filter_map(|v| v.as_f64())
        .collect();
    ms.sort_by(f64::total_cmp);
    println!(
        "viewer: {nodes} nodes, {events} trace events, {:.0} s simulated",
        outcome.time
    );
    println!("  tree drawn (DOM built and laid out): {draw_ms:.1} ms");
    println!("  page opened to whole run read:       {:.2} s", loaded_s);
    println!(
        "  seek (JS + style + layout), {} seeks: median {:.2} ms, max {:.2} ms",
        ms.len(),
        ms[ms.len() / 2],
        ms[ms.len() - 1]
    );
    drop(b);
    drop(server);
    let _ = std::fs::remove_dir_all(&dir);
}
