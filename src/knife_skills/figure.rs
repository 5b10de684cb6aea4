//! Fig. 9 of seed 000 from a table: successes per food, one panel per method, one bar per
//! knife skill.

use super::table::Table;
use sous_report::plots::{LinePlot, Panel, Series, PALETTE};

/// Bar width, output pixels.
const BAR: f64 = 9.0;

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
            for (i, food) in m.foods.iter().enumerate() {
                let Some(cell) = table
                    .cells
                    .iter()
                    .find(|c| &c.food == food && &c.skill == skill && &c.method == method)
                else {
                    continue;
                };
                let x = (i + 1) as f64 + offset;
                let label = if i == 0 { skill.as_str() } else { "" };
                panel = panel.series(
                    Series::new(label, &[x, x], &[0.0, cell.successes as f64])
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
