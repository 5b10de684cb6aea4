//! The learning curve (seed 002 Fig. 8): the reward of every episode and the best so far,
//! and the skill's parameters per episode (its Fig. 9).

use super::Learning;
use sous_report::plots::{LinePlot, LineStyle, Panel, Series, PALETTE};

/// The figure of a learning run titled `title`: reward per episode (J, seed 002's −∫F·v dt)
/// with the best so far, and the skill's parameters per episode.
pub fn learning_curve(learning: &Learning, title: &str) -> LinePlot {
    let x: Vec<f64> = (1..=learning.episodes.len()).map(|k| k as f64).collect();
    let reward: Vec<f64> = learning.episodes.iter().map(|e| e.episode.reward).collect();
    let mut rewards = Panel::new("reward").series(
        Series::new("reward of the episode", &x, &reward)
            .color(PALETTE[0])
            .width(1.0),
    );
    rewards = rewards.series(
        Series::new("best so far", &x, &learning.best_so_far())
            .color(PALETTE[3])
            .width(2.0),
    );
    // The successful episodes' rewards are a few joules: their own panel keeps them readable
    // beside the −100 of the failures.
    let cut: Vec<(f64, f64)> = learning
        .episodes
        .iter()
        .zip(&x)
        .filter(|(e, _)| e.episode.through)
        .map(|(e, &k)| (k, e.episode.reward))
        .collect();
    let mut plot = LinePlot::new(title, "episode")
        .size(1100, 900)
        .panel(rewards);
    if !cut.is_empty() {
        let (cx, cy): (Vec<f64>, Vec<f64>) = cut.into_iter().unzip();
        plot = plot.panel(
            Panel::new("reward of cuts (-J)").series(
                Series::new("cut through", &cx, &cy)
                    .color(PALETTE[2])
                    .style(LineStyle::Dashed)
                    .width(1.0),
            ),
        );
    }
    // The plots' font has no Greek: theta spelled out.
    let mut params = Panel::new("theta");
    let n = learning
        .episodes
        .first()
        .map_or(0, |e| e.episode.theta.len());
    for i in 0..n {
        let y: Vec<f64> = learning
            .episodes
            .iter()
            .map(|e| e.episode.theta[i])
            .collect();
        params = params.series(
            Series::new(format!("theta{}", i + 1), &x, &y)
                .color(PALETTE[i % PALETTE.len()])
                .width(1.0),
        );
    }
    plot.panel(params)
}
