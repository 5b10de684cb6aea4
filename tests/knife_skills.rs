//! `sous bench knife-skills` on a small matrix: the table is a function of the seed alone,
//! whatever the number of worker threads, and shards merge into the table one run gives.

use std::path::Path;

use sous::knife_skills::{Bench, KnifeSkill, MatrixSpec, Shard, Table, METHODS};
use sous_sim::scene::RandomPlacement;

fn bench() -> Bench {
    let spec = MatrixSpec {
        foods: vec!["tomato".into(), "cucumber".into()],
        skills: vec![KnifeSkill::CutOff],
        methods: METHODS.to_vec(),
        trials: 2,
        seed: 11,
    };
    let scene = Path::new(env!("CARGO_MANIFEST_DIR")).join("trees/scenes/arm_knife.yaml");
    let placement = RandomPlacement {
        position: 0.1,
        yaw: 20f64.to_radians(),
    };
    Bench::new(spec, &scene, placement, None).expect("bench")
}

fn run(bench: &Bench, shard: Option<Shard>, jobs: usize) -> Table {
    bench
        .run(shard, jobs, || false, |_| {})
        .expect("runs")
        .expect("not stopped")
}

#[test]
fn one_or_two_threads_and_three_merged_shards_give_the_same_table() {
    let bench = bench();
    let one = run(&bench, None, 1);
    assert_eq!(one.runs.len(), 12);
    let two = run(&bench, None, 2);
    assert_eq!(
        one.to_json().expect("serialises"),
        two.to_json().expect("serialises"),
        "--jobs 1 and --jobs 2 differ"
    );
    let shards: Vec<(String, Table)> = (1..=3)
        .map(|k| {
            let shard = Shard { index: k, count: 3 };
            // Through its JSON, as `merge` reads shards from their files.
            let json = run(&bench, Some(shard), 2).to_json().expect("serialises");
            (
                format!("shard {k}"),
                Table::from_json(&json).expect("reads back"),
            )
        })
        .collect();
    assert!(shards.iter().all(|(_, t)| t.runs.len() == 4));
    let merged = Table::merge(shards).expect("merge");
    assert_eq!(
        merged.to_json().expect("serialises"),
        one.to_json().expect("serialises"),
        "merged shards differ"
    );
    // The board really moves between trials, and the methods of one trial share it.
    let seeds: std::collections::BTreeSet<u64> = one.runs.iter().map(|r| r.seed).collect();
    assert_eq!(seeds.len(), 4);
}
