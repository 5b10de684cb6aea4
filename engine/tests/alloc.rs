//! Ticking is allocation-free in steady state: a counting global allocator watches 200 root
//! ticks of the 1 000-node benchmark tree and of a tree using every stateful built-in,
//! expression checks included. Only the test's own thread is counted: libtest's main thread
//! may still be allocating its bookkeeping for the spawned test while the test measures, which a
//! loaded CI machine showed (4 allocations counted that were not the tree's).

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;
use std::sync::atomic::{AtomicU64, Ordering};

use sous_engine::bench::{bench_registry, bench_tree};
use sous_engine::testing::{node, tree};
use sous_engine::{Clock, Tree, Value, World};

struct Counting;

static ALLOCATIONS: AtomicU64 = AtomicU64::new(0);

thread_local! {
    /// Whether this thread's allocations are counted (const-initialised: reading it never allocates).
    static WATCHED: Cell<bool> = const { Cell::new(false) };
}

fn count() {
    if WATCHED.try_with(Cell::get).unwrap_or(false) {
        ALLOCATIONS.fetch_add(1, Ordering::Relaxed);
    }
}

// SAFETY: forwards every call to the system allocator unchanged; only counts.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        count();
        unsafe { System.alloc(layout) }
    }

    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }

    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        count();
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

fn allocations_over(tree: &mut Tree<Clock>, ticks: usize) -> u64 {
    let mut clock = Clock::new();
    for _ in 0..20 {
        let now = clock.time();
        tree.tick(&mut clock, now);
        clock.advance(0.01).unwrap();
    }
    let before = ALLOCATIONS.load(Ordering::Relaxed);
    for _ in 0..ticks {
        let now = clock.time();
        tree.tick(&mut clock, now);
        clock.advance(0.01).unwrap();
    }
    ALLOCATIONS.load(Ordering::Relaxed) - before
}

#[test]
fn steady_state_ticks_do_not_allocate() {
    WATCHED.with(|w| w.set(true));
    let before = ALLOCATIONS.load(Ordering::Relaxed);
    let mut bench = bench_tree().unwrap();
    assert!(
        ALLOCATIONS.load(Ordering::Relaxed) - before > 1000,
        "the counter sees building"
    );
    assert_eq!(allocations_over(&mut bench, 200), 0);

    // Decorators, timers, parallel bookkeeping, switch, and blackboard writes of scalars.
    let def = tree(
        node("parallel").children([
            node("keep_running_until_failure").child(
                node("retry").param("attempts", 3i64).child(
                    node("repeat").param("count", 2i64).child(
                        node("sequence_with_memory").children([
                            node("set_blackboard").param("key", "x").param("value", 1.5),
                            node("force_success").child(node("always_failure")),
                        ]),
                    ),
                ),
            ),
            node("timeout").param("seconds", 100.0).child(
                node("delay")
                    .param("seconds", 0.05)
                    .child(node("reactive_fallback").children([
                        node("inverter").child(node("always_success")),
                        node("wait").param("seconds", 1000.0),
                    ])),
            ),
            node("switch")
                .reference("variable", "mode")
                .param("cases", Value::List(vec![Value::Int(1)]))
                .children([
                    node("while_do_else").children([
                        node("always_success"),
                        node("bench_run"),
                        node("always_success"),
                    ]),
                    node("always_failure"),
                ]),
        ]),
    )
    .entry("mode", 1i64)
    .entry("gap", 0.001)
    .entry("stop", false)
    .build();
    let mut logic = Tree::build(&def, &bench_registry().unwrap()).unwrap();
    assert_eq!(allocations_over(&mut logic, 200), 0);
}
