//! Learning a cutting skill by trial (seed 002): CMA-ES (the `cmaes` crate) searches a
//! skill's parameters θ (the force policy's four, or the saw's amplitude, height and
//! stiffness), each generation's episodes run in parallel on the simulated arm, deterministic
//! from the seed whatever the number of threads. `sous learn cut|slice` is its command line.

pub mod episode;
pub mod figure;
pub mod saw;

use std::sync::Mutex;

use cmaes::{CMAESOptions, DVector, Mode};
pub use episode::{run_episode, Episode, EpisodeSetup};
use serde::{Deserialize, Serialize};

/// How to search.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct LearnOptions {
    /// Episodes to run at least (whole generations: the last one may overshoot).
    pub episodes: usize,
    /// Seed of CMA-ES's sampling; with the episodes deterministic, the whole run follows
    /// from it.
    pub seed: u64,
    /// Initial mean of the search, θ0 (in θ's units: the skill's).
    pub initial: Vec<f64>,
    /// Initial step size σ0, in θ's units; must be positive.
    pub sigma: f64,
    /// Episodes per generation; `None`: CMA-ES's default 4 + ⌊3 ln 4⌋ = 8.
    pub population: Option<usize>,
}

/// One episode as the learner ran it.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct LoggedEpisode {
    /// 0-based, in the order of the learning curve.
    pub index: usize,
    /// 0-based CMA-ES generation it was sampled in.
    pub generation: usize,
    /// What it did; its fields are flattened into the logged episode's JSON object.
    #[serde(flatten)]
    pub episode: Episode,
}

/// What a learning run found.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Learning {
    /// Every episode that finished, in learning-curve order (by generation; within one, by
    /// θ, so that thread timing does not reorder them).
    pub episodes: Vec<LoggedEpisode>,
    /// The search distribution's mean at the end: the learned policy (seed 002 takes the
    /// mean of the last episodes' parameters; `sous learn` takes `best` instead where this
    /// mean does not cut through or does worse than the initial θ).
    pub learned: Vec<f64>,
    /// The best episode seen.
    pub best: LoggedEpisode,
    /// Generations run, the interrupted one included.
    pub generations: usize,
    /// Why CMA-ES stopped before the budget, if it did.
    pub stopped_early: Option<String>,
    /// Stopped by the caller (a signal): `episodes` are those that finished, `learned` the
    /// search's mean before the generation it stopped in.
    #[serde(default)]
    pub interrupted: bool,
}

impl Learning {
    /// The best reward after each episode.
    pub fn best_so_far(&self) -> Vec<f64> {
        let mut best = f64::NEG_INFINITY;
        self.episodes
            .iter()
            .map(|e| {
                best = best.max(e.episode.reward);
                best
            })
            .collect()
    }

    /// The episode (1-based count) from which the best reward so far stays within 5 % of the
    /// final best: when the search had found what it ends with.
    pub fn converged_at(&self) -> Option<usize> {
        let end = *self.best_so_far().last()?;
        self.episodes_to_reach(end - 0.05 * end.abs())
    }

    /// The first episode (1-based count) whose best-so-far reward reaches `reward`.
    pub fn episodes_to_reach(&self, reward: f64) -> Option<usize> {
        self.best_so_far()
            .iter()
            .position(|&b| b >= reward)
            .map(|i| i + 1)
    }
}

/// Runs CMA-ES on the episodes `run` runs (θ → episode) with `jobs` worker threads, calling
/// `done` after each episode. Episodes of a generation are ordered by their parameters (their
/// evaluation order depends on the threads), so the learning curve and the result depend on
/// the seed alone. When `stop` turns true the episodes that finished are kept and the result
/// is marked interrupted; `None` only when none had finished.
pub fn learn(
    run: impl Fn(&[f64]) -> Result<Episode, String> + Sync,
    options: &LearnOptions,
    jobs: usize,
    stop: impl Fn() -> bool + Sync,
    done: impl Fn(&Episode) + Sync,
) -> Result<Option<Learning>, String> {
    if !(options.sigma.is_finite() && options.sigma > 0.0) {
        return Err(format!(
            "the step size must be positive, found {}",
            options.sigma
        ));
    }
    if options.initial.iter().any(|x| !x.is_finite()) {
        return Err("the initial parameters must be finite".into());
    }
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(jobs.max(1))
        .build()
        .map_err(|e| format!("cannot start {jobs} worker threads: {e}"))?;
    let generation_log: Mutex<Vec<Episode>> = Mutex::new(Vec::new());
    let failure: Mutex<Option<String>> = Mutex::new(None);
    let objective = |x: &DVector<f64>| -> f64 {
        if stop() {
            return f64::NEG_INFINITY;
        }
        match run(x.as_slice()) {
            Ok(e) => {
                let reward = e.reward;
                done(&e);
                if let Ok(mut log) = generation_log.lock() {
                    log.push(e);
                }
                reward
            }
            Err(err) => {
                if let Ok(mut f) = failure.lock() {
                    f.get_or_insert(err);
                }
                f64::NEG_INFINITY
            }
        }
    };
    let mut builder = CMAESOptions::new(options.initial.clone(), options.sigma)
        .mode(Mode::Maximize)
        .seed(options.seed)
        // Rewards repeat exactly (−100 for every policy that never touches): no stop on
        // flat generations; the episode budget ends the run.
        .tol_fun(0.0)
        .tol_fun_rel(0.0)
        .tol_fun_hist(0.0);
    if let Some(n) = options.population {
        builder = builder.population_size(n);
    }
    let mut cmaes = builder
        .build(&objective)
        .map_err(|e| format!("CMA-ES refused its options: {e:?}"))?;
    let mut episodes: Vec<LoggedEpisode> = Vec::new();
    let mut stopped_early = None;
    let mut generation = 0;
    let mut interrupted = None;
    while episodes.len() < options.episodes {
        let mean_before = cmaes.mean().as_slice().to_vec();
        let ended = pool.install(|| cmaes.next_parallel());
        if let Some(err) = failure.lock().ok().and_then(|mut f| f.take()) {
            return Err(err);
        }
        let mut this: Vec<Episode> = generation_log
            .lock()
            .map(|mut l| std::mem::take(&mut *l))
            .unwrap_or_default();
        this.sort_by(|a, b| {
            let key = |e: &Episode| e.theta.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
            key(a).cmp(&key(b))
        });
        for e in this {
            episodes.push(LoggedEpisode {
                index: episodes.len(),
                generation,
                episode: e,
            });
        }
        generation += 1;
        if stop() {
            // The generation's update saw −∞ for the episodes it did not run: keep the mean
            // from before it.
            interrupted = Some(mean_before);
            break;
        }
        if let Some(data) = ended {
            stopped_early = Some(format!("{:?}", data.reasons));
            break;
        }
    }
    if episodes.is_empty() {
        return Ok(None);
    }
    let learned = interrupted
        .clone()
        .unwrap_or_else(|| cmaes.mean().as_slice().to_vec());
    let best = episodes
        .iter()
        .max_by(|a, b| {
            a.episode
                .reward
                .total_cmp(&b.episode.reward)
                .then(b.index.cmp(&a.index))
        })
        .cloned()
        .ok_or("no episode ran")?;
    Ok(Some(Learning {
        episodes,
        learned,
        best,
        generations: generation,
        stopped_early,
        interrupted: interrupted.is_some(),
    }))
}
