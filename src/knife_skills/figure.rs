//! Fig. 9 of seed 000 from a table: successes per food, one panel per method, one bar per
//! knife skill.

use super::table::Table;
use sous_report::plots::{Bars, LinePlot, Panel, Series, PALETTE};

/// Bar width, in foods (one food per unit of x); the skills' bars are 0.22 apart.
const BAR: f64 = 0.2;

/// The successes of every food (x: its column in the table, named in the axis label), skill
/// (a bar each) and method (a panel each).
pub fn successes_plot(table: &Table) -> LinePlot {
    let m = &table.matrix;
    let n_skills = m.skills.len().max(1) as f64;
    let names: Vec<String> = m
        .foods
        .iter()
        .enumerate()
        .map(|(i, f)| format!("{} {f}", i + 1))
        .collect();
    let mut plot = LinePlot::new(
        format!(
            "Successes of {} trials per food (seed 000 Fig. 9)",
            m.trials
        ),
        format!("food: {}", names.join(", ")),
    )
    // Wide enough for the food names under the axis (≈ 11 px a character).
    .size(
        (names.iter().map(|n| n.len() + 2).sum::<usize>() as u32 * 11 + 200).max(1300),
        300 * m.methods.len().max(1) as u32 + 120,
    );
    for method in &m.methods {
        let mut panel = Panel::new(format!("{method}-DMP successes"));
        for (j, skill) in m.skills.iter().enumerate() {
            let offset = (j as f64 - (n_skills - 1.0) / 2.0) * 0.22;
            let (x, successes): (Vec<f64>, Vec<f64>) =
                m.foods
                    .iter()
                    .enumerate()
                    .filter_map(|(i, food)| {
                        let cell = table.cells.iter().find(|c| {
                            &c.food == food && &c.skill == skill && &c.method == method
                        })?;
                        Some(((i + 1) as f64 + offset, cell.successes as f64))
                    })
                    .unzip();
            if !x.is_empty() {
                panel = panel.bars(
                    Bars::new(skill.as_str(), &x, &successes)
                        .color(PALETTE[j % PALETTE.len()])
                        .width(BAR),
                );
            }
        }
        let ends = [0.4, m.foods.len() as f64 + 0.6];
        panel = panel.series(
            Series::new("", &ends, &[0.0, 0.0])
                .color(PALETTE[7])
                .width(0.5),
        );
        plot = plot.panel(panel.y_range(0.0, m.trials as f64 + 0.5));
    }
    plot
}
