//! The knife-skill ablation of seed 000 (Table I, Fig. 9) on the simulated arm: every food ×
//! knife skill × method × trial run as the slicing mission runs its cuts (the `approach` and
//! `cut` nodes, the shipped demonstrations), on all cores, in shards that merge into the same
//! table. `sous bench knife-skills` is its command line.

pub mod figure;
pub mod paper;
pub mod similarity;
pub mod table;
pub mod trial;

use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};
use sous_sim::demo::{DemoItem, DEMO_FOOD, DEMO_ITEM_ON_BOARD};
use sous_sim::scene::{ArmIntegrator, RandomPlacement};
use sous_sim::Scene;
use sous_skills::demo::{Demonstration, SkillDemo};
use sous_skills::generators::{Method, SkillLibrary};

pub use table::{MatrixInfo, Table};
pub use trial::{run_trial, DemoProfile, RunRecord, TrialSetup, TrialSpec};

/// Seed 000's three knife skills (§IV-B).
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
pub enum KnifeSkill {
    /// y1: through the item to the board.
    CutOff,
    /// y2: obliquely into the item, partway.
    CutIn,
    /// y3: along the surface, shallow.
    Shear,
}

impl KnifeSkill {
    /// The three skills in the paper's order, y1–y3.
    pub const ALL: [KnifeSkill; 3] = [KnifeSkill::CutOff, KnifeSkill::CutIn, KnifeSkill::Shear];

    /// The name trees and demonstration files use (`cut_off`).
    pub fn name(self) -> &'static str {
        self.demo().name()
    }

    /// The paper's label (`y1`).
    pub fn paper_label(self) -> &'static str {
        ["y1", "y2", "y3"][self.index()]
    }

    /// Position in [`KnifeSkill::ALL`] (0 for y1): the skill's row within a method's block
    /// of Table I.
    pub fn index(self) -> usize {
        self as usize
    }

    /// The shipped demonstration the `cut` node fits this skill's DMPs to.
    pub fn demo(self) -> SkillDemo {
        match self {
            KnifeSkill::CutOff => SkillDemo::CutOff,
            KnifeSkill::CutIn => SkillDemo::CutIn,
            KnifeSkill::Shear => SkillDemo::Shear,
        }
    }

    /// The skill [`KnifeSkill::name`] gives `name` (`cut_off`, `cut_in`, `shear`); `None`
    /// for any other.
    pub fn parse(name: &str) -> Option<KnifeSkill> {
        KnifeSkill::ALL.into_iter().find(|s| s.name() == name)
    }
}

/// The three methods, in the paper's order.
pub const METHODS: [Method; 3] = [
    Method::Position,
    Method::ForceCompensated,
    Method::CompensatedReplanning,
];

/// Which trials a matrix holds.
#[derive(Clone, Debug, PartialEq)]
pub struct MatrixSpec {
    /// Catalogue food names, in the table's order.
    pub foods: Vec<String>,
    /// Skills to run on every food, in the table's order.
    pub skills: Vec<KnifeSkill>,
    /// Methods to run every trial with, in the table's order (normally [`METHODS`]).
    pub methods: Vec<Method>,
    /// Trials per food and skill; each is run once by every method (seed 000: 5).
    pub trials: u32,
    /// The matrix seed, from which every trial's seed is derived by [`trial_seed`].
    pub seed: u64,
}

/// The K-th (1-based) of N disjoint slices of a matrix's trials.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct Shard {
    /// K, 1-based: which slice.
    pub index: u32,
    /// N: how many slices the matrix is dealt into.
    pub count: u32,
}

impl Shard {
    /// Parses `K/N` with 1 ≤ K ≤ N.
    pub fn parse(text: &str) -> Result<Shard, String> {
        let bad = || format!("shard `{text}`: expected K/N with 1 ≤ K ≤ N, e.g. 2/3");
        let (k, n) = text.split_once('/').ok_or_else(bad)?;
        let index: u32 = k.trim().parse().map_err(|_| bad())?;
        let count: u32 = n.trim().parse().map_err(|_| bad())?;
        if index == 0 || index > count {
            return Err(bad());
        }
        Ok(Shard { index, count })
    }

    /// Whether the trial at `position` in the matrix's order belongs to this shard. Trials
    /// are dealt round-robin, so every shard gets a share of every food and skill.
    pub fn holds(&self, position: usize) -> bool {
        position % self.count as usize == (self.index - 1) as usize
    }
}

impl MatrixSpec {
    /// Every trial, in the matrix's order: food, skill, trial, method (the methods of one
    /// trial share its seed and so its board placement).
    pub fn trials(&self) -> Vec<TrialSpec> {
        let mut out = Vec::new();
        for food in &self.foods {
            for &skill in &self.skills {
                for trial in 0..self.trials {
                    let seed = trial_seed(self.seed, food, skill, trial);
                    for &method in &self.methods {
                        out.push(TrialSpec {
                            food: food.clone(),
                            skill,
                            method,
                            trial,
                            seed,
                        });
                    }
                }
            }
        }
        out
    }
}

/// A trial's cell seed from the matrix seed, the food, the skill and the trial number: FNV-1a
/// over their bytes, then a SplitMix64 finaliser. Written out rather than taken from std's
/// hasher, whose output may change between Rust releases: shards built by different
/// toolchains must agree.
pub fn trial_seed(seed: u64, food: &str, skill: KnifeSkill, trial: u32) -> u64 {
    let key = format!("{seed}/{food}/{}/{trial}", skill.name());
    let mut h = fnv1a(FNV_OFFSET, key.as_bytes());
    h = (h ^ (h >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    h = (h ^ (h >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    h ^ (h >> 31)
}

/// FNV-1a's starting state.
pub const FNV_OFFSET: u64 = 0xcbf2_9ce4_8422_2325;

/// FNV-1a of `bytes` continued from `state` (start from [`FNV_OFFSET`]).
pub fn fnv1a(state: u64, bytes: &[u8]) -> u64 {
    bytes.iter().fold(state, |h, &b| {
        (h ^ b as u64).wrapping_mul(0x0000_0100_0000_01b3)
    })
}

/// The demonstration profiles of `skills`, read from `library`'s directory (the files the
/// `cut` node fits its DMPs to) and measured against the item they were recorded on.
pub fn demo_profiles(
    library: &SkillLibrary,
    skills: &[KnifeSkill],
    demo_item: &sous_sim::demo::DemoItem,
) -> Result<Vec<(KnifeSkill, DemoProfile)>, String> {
    skills
        .iter()
        .map(|&skill| {
            let path = library.dir().join(format!("{}.csv", skill.name()));
            let demo = Demonstration::read(&path).map_err(|e| e.to_string())?;
            let profile = DemoProfile::new(&demo, demo_item)
                .map_err(|e| format!("{}: {e}", path.display()))?;
            Ok((skill, profile))
        })
        .collect()
}

/// A matrix ready to run: its trials' shared setup, the demonstrations they are measured
/// against, and what its table records of them.
pub struct Bench {
    /// The trials to run.
    pub spec: MatrixSpec,
    /// The knife scene and board placement every trial starts from.
    pub setup: TrialSetup,
    /// Each skill's demonstration profile, which its runs' e_f and start, entry and goal
    /// come from.
    pub profiles: Vec<(KnifeSkill, DemoProfile)>,
    /// What `table.json`'s `matrix` records of the run: the spec, the placement and the
    /// input digests.
    pub matrix: MatrixInfo,
}

impl Bench {
    /// The matrix `spec` on the knife scene `scene_file` (the scene the shipped
    /// demonstrations were recorded in), the board placed within ±`placement`, the arm
    /// integrated by `integrator` instead of the scene's when one is given.
    pub fn new(
        spec: MatrixSpec,
        scene_file: &Path,
        placement: RandomPlacement,
        integrator: Option<ArmIntegrator>,
    ) -> Result<Bench, String> {
        let mut scene = Scene::load(scene_file).map_err(|e| e.to_string())?;
        if let Some(integrator) = integrator {
            scene.arm.integrator = integrator;
        }
        if !matches!(scene.tool, sous_sim::scene::ToolConfig::Knife { .. }) {
            return Err(format!(
                "{}: the scene's tool is not a knife (the knife skills need `tool: {{ knife: … }}`, \
                 as in trees/scenes/arm_knife.yaml)",
                scene_file.display()
            ));
        }
        if scene.board.is_none() {
            return Err(format!(
                "{}: the scene has no `board:` to cut on",
                scene_file.display()
            ));
        }
        let library = SkillLibrary::shipped();
        let demo_item = DemoItem::in_scene(scene.clone(), DEMO_FOOD, DEMO_ITEM_ON_BOARD)?;
        let profiles = demo_profiles(&library, &spec.skills, &demo_item)?;
        let mut demo_files: Vec<PathBuf> = spec
            .skills
            .iter()
            .map(|s| library.dir().join(format!("{}.csv", s.name())))
            .collect();
        demo_files.push(library.dir().join("approach.csv"));
        let matrix = MatrixInfo {
            foods: spec.foods.clone(),
            skills: spec.skills.iter().map(|s| s.name().to_string()).collect(),
            methods: spec
                .methods
                .iter()
                .map(|m| m.as_str().to_string())
                .collect(),
            trials: spec.trials,
            seed: spec.seed,
            placement_m: placement.position,
            placement_deg: placement.yaw.to_degrees(),
            scene_digest: digest(&[scene_file.to_path_buf()])?,
            demos_digest: digest(&demo_files)?,
            // Named when it is not Rapier's multibody or the command chose it, as `sous run`
            // does; the shipped knife scene's default table stays as it was.
            integrator: (integrator.is_some() || scene.arm.integrator != ArmIntegrator::Rapier)
                .then(|| scene.arm.integrator.name().to_string()),
        };
        Ok(Bench {
            spec,
            setup: TrialSetup { scene, placement },
            profiles,
            matrix,
        })
    }

    /// The trials of `shard` (all without one), in the matrix's order.
    pub fn trials(&self, shard: Option<Shard>) -> Vec<TrialSpec> {
        self.spec
            .trials()
            .into_iter()
            .enumerate()
            .filter(|(i, _)| shard.is_none_or(|s| s.holds(*i)))
            .map(|(_, t)| t)
            .collect()
    }

    /// Runs the trials of `shard` on `jobs` threads (see [`run_trials`]) into their table;
    /// `None` when `stop` cut the run short.
    pub fn run(
        &self,
        shard: Option<Shard>,
        jobs: usize,
        stop: impl Fn() -> bool + Sync,
        done: impl Fn(&RunRecord) + Sync,
    ) -> Result<Option<Table>, String> {
        let trials = self.trials(shard);
        let records = run_trials(&self.setup, &self.profiles, &trials, jobs, stop, done)?;
        Ok(records.map(|r| Table::new(self.matrix.clone(), shard, r)))
    }
}

/// FNV-1a over the bytes of `files`, in order, as 16 hex digits.
fn digest(files: &[PathBuf]) -> Result<String, String> {
    let mut h = FNV_OFFSET;
    for f in files {
        let bytes = std::fs::read(f).map_err(|e| format!("{}: {e}", f.display()))?;
        h = fnv1a(h, &bytes);
    }
    Ok(format!("{h:016x}"))
}

/// Runs `trials` on `jobs` threads, calling `done` after each; the records come back in the
/// order of `trials` whatever the threads did, each trial deterministic from its seed.
/// `stop` is asked before each trial: once it says so, the trials not started are skipped and
/// `None` is returned.
pub fn run_trials(
    setup: &TrialSetup,
    profiles: &[(KnifeSkill, DemoProfile)],
    trials: &[TrialSpec],
    jobs: usize,
    stop: impl Fn() -> bool + Sync,
    done: impl Fn(&RunRecord) + Sync,
) -> Result<Option<Vec<RunRecord>>, String> {
    use rayon::prelude::*;
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(jobs.max(1))
        .build()
        .map_err(|e| format!("cannot start {jobs} worker threads: {e}"))?;
    let records: Result<Vec<Option<RunRecord>>, String> = pool.install(|| {
        trials
            .par_iter()
            .map(|spec| {
                if stop() {
                    return Ok(None);
                }
                let profile = profiles
                    .iter()
                    .find(|(s, _)| *s == spec.skill)
                    .map(|(_, p)| p)
                    .ok_or_else(|| format!("no demonstration profile for {}", spec.skill.name()))?;
                let record = run_trial(setup, profile, spec)?;
                done(&record);
                Ok(Some(record))
            })
            .collect()
    });
    Ok(records?.into_iter().collect())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shards_deal_every_trial_to_exactly_one_shard() {
        let shards: Vec<Shard> = (1..=3).map(|k| Shard { index: k, count: 3 }).collect();
        for position in 0..20 {
            assert_eq!(shards.iter().filter(|s| s.holds(position)).count(), 1);
        }
        assert_eq!(Shard::parse("2/3"), Ok(Shard { index: 2, count: 3 }));
        for bad in ["0/3", "4/3", "2", "a/b", "1/0"] {
            assert!(Shard::parse(bad).is_err(), "{bad}");
        }
    }

    #[test]
    fn trial_seeds_are_fixed_numbers_and_differ_between_trials() {
        // A fixed value: a change here would silently change every published table.
        assert_eq!(
            trial_seed(1, "apple", KnifeSkill::CutOff, 0),
            11_642_136_903_947_394_298
        );
        let seeds: std::collections::BTreeSet<u64> = (0..50)
            .map(|t| trial_seed(1, "apple", KnifeSkill::CutOff, t))
            .chain((0..50).map(|t| trial_seed(2, "apple", KnifeSkill::CutOff, t)))
            .collect();
        assert_eq!(seeds.len(), 100);
    }

    #[test]
    fn the_methods_of_one_trial_share_its_seed() {
        let spec = MatrixSpec {
            foods: vec!["apple".into(), "tomato".into()],
            skills: vec![KnifeSkill::CutOff, KnifeSkill::Shear],
            methods: METHODS.to_vec(),
            trials: 2,
            seed: 7,
        };
        let trials = spec.trials();
        assert_eq!(trials.len(), 2 * 2 * 3 * 2);
        for chunk in trials.chunks(3) {
            assert!(chunk.iter().all(|t| t.seed == chunk[0].seed));
            let methods: Vec<Method> = chunk.iter().map(|t| t.method).collect();
            assert_eq!(methods, METHODS.to_vec());
        }
    }
}
