//! The standard figures of a mission run, built from its telemetry and dough outlines: contact
//! force and TCP position over time with stroke (or slice) starts marked, and the outline
//! after each stroke over the target circle, shape error and thickness stroke by stroke, the
//! slices' thickness against their target.

use super::plots::{
    Bars, Color, EventMarker, LinePlot, LineStyle, Outline, OutlinePlot, Panel, Series,
    TargetCircle, PALETTE,
};
use super::telemetry::TelemetrySample;

/// Force (f_x, f_y, f_z, |f|, N) and TCP position (x, y, z in mm, each against its setpoint,
/// dashed) over simulation time, stacked, with `events` marked (stroke or slice starts:
/// [`EventMarker::numbered`]).
pub fn force_position_plot(samples: &[TelemetrySample], events: &[EventMarker]) -> LinePlot {
    let t: Vec<f64> = samples.iter().map(|s| s.t).collect();
    let col = |f: &dyn Fn(&TelemetrySample) -> f64| samples.iter().map(f).collect::<Vec<f64>>();
    let force = Panel::new("force (N)")
        .series(Series::new("f_x", &t, &col(&|s| s.wrench[0])).color(PALETTE[0]))
        .series(Series::new("f_y", &t, &col(&|s| s.wrench[1])).color(PALETTE[1]))
        .series(Series::new("f_z", &t, &col(&|s| s.wrench[2])).color(PALETTE[2]))
        .series(
            Series::new("|f|", &t, &col(&|s| s.force_norm()))
                .color(PALETTE[7])
                .width(1.0),
        );
    let mut plot = LinePlot::new("Contact force and TCP position", "time (s)")
        .size(1200, 1100)
        .panel(force);
    // Positions in millimetres: tracking errors of a few tenths of a millimetre stay readable.
    for (axis, name) in ["x", "y", "z"].iter().enumerate() {
        let measured = col(&|s| s.tcp.position[axis] * 1000.0);
        let setpoint = col(&|s| s.setpoint[axis] * 1000.0);
        plot = plot.panel(
            Panel::new(format!("{name} (mm)"))
                .series(Series::new("measured", &t, &measured).color(PALETTE[0]))
                .series(
                    Series::new("setpoint", &t, &setpoint)
                        .color(PALETTE[3])
                        .style(LineStyle::Dashed)
                        .width(1.2),
                ),
        );
    }
    plot.events.extend_from_slice(events);
    plot
}

/// Each slice's thickness (mm) as a bar from zero, in cutting order, over the target and the
/// tolerance band the report checks (`band` = target and tolerance, m).
pub fn slice_thickness_plot(thickness_m: &[f64], band: Option<(f64, f64)>) -> LinePlot {
    let mut panel = Panel::new("thickness (mm)");
    if !thickness_m.is_empty() {
        let x: Vec<f64> = (1..=thickness_m.len()).map(|k| k as f64).collect();
        let mm: Vec<f64> = thickness_m.iter().map(|t| t * 1000.0).collect();
        panel = panel.bars(Bars::new("slice", &x, &mm).color(PALETTE[0]));
    }
    let n = thickness_m.len() as f64;
    let xs = [0.5, n + 0.5];
    let mut top = thickness_m.iter().copied().fold(0.0, f64::max);
    if let Some((target, tolerance)) = band {
        top = top.max(target + tolerance);
        panel = target_band(panel, xs, target, tolerance);
    }
    LinePlot::new("Slice thickness against the target", "slice")
        .size(900, 500)
        .panel(panel.y_range(0.0, top * 1000.0 * 1.15 + 0.1))
}

/// A thickness target (m, drawn in mm) across `xs`, with dashed lines at ± `tolerance` when
/// there is one.
fn target_band(mut panel: Panel, xs: [f64; 2], target: f64, tolerance: f64) -> Panel {
    panel = panel.series(
        Series::new("target", &xs, &[target * 1000.0; 2])
            .color(PALETTE[2])
            .width(1.5),
    );
    if tolerance > 0.0 {
        for (label, y) in [("tolerance", target + tolerance), ("", target - tolerance)] {
            panel = panel.series(
                Series::new(label, &xs, &[y * 1000.0; 2])
                    .color(PALETTE[3])
                    .style(LineStyle::Dashed)
                    .width(1.2),
            );
        }
    }
    panel
}

/// The dough after each step of a run (step 0: before the first), as the truth has it and as
/// the tree saw it.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct StepHistory {
    /// The truth's shape error after each step (ratio).
    pub shape_error: Vec<f64>,
    /// The truth's mean and spread of the sheet's thickness after each step, m.
    pub thickness_mean_m: Vec<f64>,
    /// See `thickness_mean_m`.
    pub thickness_std_m: Vec<f64>,
    /// Ratios the tree itself measured (the camera's shape error), by label, one value per
    /// step (NaN before its first measurement).
    pub seen: Vec<(String, Vec<f64>)>,
}

/// Shape error (%) by the truth and by what the tree saw, over the bound the report checks
/// (`shape_bound`, ratio), above the sheet's mean thickness ± its spread (mm) over the target
/// band (`thickness_band` = target and tolerance, m), one point per step.
pub fn step_progress_plot(
    history: &StepHistory,
    step: &str,
    shape_bound: Option<f64>,
    thickness_band: Option<(f64, f64)>,
) -> LinePlot {
    let n = history.shape_error.len();
    let x: Vec<f64> = (0..n).map(|k| k as f64).collect();
    let ends = [0.0, n.saturating_sub(1).max(1) as f64];
    let percent = |v: &[f64]| v.iter().map(|r| r * 100.0).collect::<Vec<_>>();
    let mut shape = Panel::new("shape error (%)").series(
        Series::new("truth", &x, &percent(&history.shape_error))
            .color(PALETTE[0])
            .width(2.0),
    );
    for (k, (label, values)) in history.seen.iter().enumerate() {
        // Before its first measurement a seen value is NaN: its curve starts later.
        let (xs, ys): (Vec<f64>, Vec<f64>) = x
            .iter()
            .zip(values)
            .filter(|(_, v)| v.is_finite())
            .map(|(&x, &v)| (x, v * 100.0))
            .unzip();
        shape = shape.series(
            Series::new(label.clone(), &xs, &ys)
                .color(PALETTE[1 + k % (PALETTE.len() - 1)])
                .style(LineStyle::Dashed),
        );
    }
    if let Some(bound) = shape_bound {
        shape = shape.series(
            Series::new("bound", &ends, &[bound * 100.0; 2])
                .color(PALETTE[3])
                .style(LineStyle::Dotted)
                .width(1.2),
        );
    }
    let mm = |v: &[f64]| v.iter().map(|t| t * 1000.0).collect::<Vec<_>>();
    let (mean, std) = (&history.thickness_mean_m, &history.thickness_std_m);
    let upper: Vec<f64> = mean.iter().zip(std).map(|(m, s)| m + s).collect();
    let lower: Vec<f64> = mean.iter().zip(std).map(|(m, s)| m - s).collect();
    let mut thickness = Panel::new("thickness (mm)")
        .series(
            Series::new("mean", &x, &mm(mean))
                .color(PALETTE[0])
                .width(2.0),
        )
        .series(
            Series::new("± spread", &x, &mm(&upper))
                .color(PALETTE[0].mix(Color::rgb(255, 255, 255), 0.5))
                .width(1.0),
        )
        .series(
            Series::new("", &x, &mm(&lower))
                .color(PALETTE[0].mix(Color::rgb(255, 255, 255), 0.5))
                .width(1.0),
        );
    if let Some((target, tolerance)) = thickness_band {
        thickness = target_band(thickness, ends, target, tolerance);
    }
    LinePlot::new(format!("Shape error and thickness, {step} by {step}"), step)
        .size(1000, 800)
        .panel(shape)
        .panel(thickness)
}

/// The outline before the first stroke (`outlines[0]`) and after each stroke (`outlines[k]`
/// after stroke k), world x–y in metres, over the target circle.
pub fn outline_plot(outlines: &[Vec<[f64; 2]>], target: TargetCircle) -> OutlinePlot {
    let mut plot = OutlinePlot::new("Dough outline after each stroke").target(target);
    let last = outlines.len().saturating_sub(1);
    for (k, points) in outlines.iter().enumerate() {
        let o = Outline::new(points.clone());
        plot = plot.outline(match k {
            0 => o.label("initial"),
            k if k == last => o.label(format!("after stroke {k}")),
            _ => o,
        });
    }
    plot
}

#[cfg(test)]
mod tests {
    use sous_engine::Pose;

    use super::*;
    use crate::plots::tests::has_color_near;
    use crate::plots::PlotError;

    fn samples() -> Vec<TelemetrySample> {
        (1..=600)
            .map(|i| {
                let t = i as f64 * 0.01;
                let phase = t % 2.0;
                let z = 0.06 - 0.04 * (1.0 - (-phase * 4.0).exp());
                TelemetrySample {
                    t,
                    tcp: Pose {
                        position: [0.45 + 0.06 * (phase * 1.5).sin(), 0.02, z + 0.0015],
                        orientation: [0.0, 1.0, 0.0, 0.0],
                    },
                    setpoint: [0.45 + 0.06 * (phase * 1.5 - 0.05).sin(), 0.02, z],
                    wrench: [
                        0.8 * (t * 3.0).sin(),
                        0.2,
                        15.0 * (1.0 - (-phase * 3.0).exp()),
                        0.0,
                        0.0,
                        0.0,
                    ],
                    node: "roll".to_string(),
                    extra: vec![],
                }
            })
            .collect()
    }

    #[test]
    fn force_position_plot_has_a_panel_per_quantity_on_one_time_axis() {
        let strokes = EventMarker::numbered("stroke", &[0.0, 2.0, 4.0]);
        let r = force_position_plot(&samples(), &strokes)
            .render()
            .expect("render");
        assert_eq!(r.axes.len(), 4);
        assert!(r.axes.iter().all(|a| a.x == (0.0, 6.0)));
        // The force panel fits f_z's 15 N plateau.
        assert!(r.axes[0].y.1 > 14.0 && r.axes[0].y.1 < 16.0);
        let test_dir = crate::test_dir("mission_plots");
        let path = test_dir.join("force_position.png");
        r.save(&path).expect("save");
    }

    #[test]
    fn position_curves_land_on_their_samples() {
        let samples = samples();
        let r = force_position_plot(&samples, &[]).render().expect("render");
        // The z panel: measured 1.5 mm above the setpoint, which keeps them apart.
        let z = r.axes[3];
        for s in samples.iter().step_by(97) {
            let px = z.to_px(s.t, s.tcp.position[2] * 1000.0);
            assert!(
                has_color_near(&r.image, px, 1, PALETTE[0], 60),
                "measured z missing at t = {}",
                s.t
            );
        }
    }

    #[test]
    fn slice_bars_rise_to_each_thickness() {
        let thickness = [0.010, 0.0125, 0.008];
        let r = slice_thickness_plot(&thickness, Some((0.01, 0.002)))
            .render()
            .expect("render");
        let map = r.axes[0];
        for (k, t) in thickness.iter().enumerate() {
            let (x, mm) = ((k + 1) as f64, t * 1000.0);
            assert!(has_color_near(
                &r.image,
                map.to_px(x, mm * 0.3),
                0,
                PALETTE[0],
                10
            ));
            assert!(has_color_near(
                &r.image,
                map.to_px(x, mm - 0.3),
                0,
                PALETTE[0],
                10
            ));
            assert!(!has_color_near(
                &r.image,
                map.to_px(x, mm + 0.4),
                1,
                PALETTE[0],
                40
            ));
        }
    }

    #[test]
    fn step_plot_draws_the_truth_and_the_camera_from_its_first_look() {
        let history = StepHistory {
            shape_error: vec![0.40, 0.20, 0.08, 0.03],
            thickness_mean_m: vec![0.012, 0.006, 0.004, 0.0033],
            thickness_std_m: vec![0.003, 0.001, 0.0003, 0.0001],
            seen: vec![("camera".into(), vec![f64::NAN, 0.21, 0.09, 0.035])],
        };
        let r = step_progress_plot(&history, "stroke", Some(0.05), Some((0.0033, 0.0002)))
            .render()
            .expect("render");
        let (shape, thickness) = (r.axes[0], r.axes[1]);
        // Inside the frame (the first and last steps lie on its edges).
        for k in 1..3 {
            let x = k as f64;
            let truth = shape.to_px(x, history.shape_error[k] * 100.0);
            assert!(
                has_color_near(&r.image, truth, 1, PALETTE[0], 60),
                "step {k}"
            );
            let mean = thickness.to_px(x, history.thickness_mean_m[k] * 1000.0);
            assert!(
                has_color_near(&r.image, mean, 1, PALETTE[0], 60),
                "step {k}"
            );
        }
        // The camera's curve starts at its first measurement (step 1), not at a made-up 0.
        let seen = shape.to_px(2.0, 9.0);
        assert!(has_color_near(&r.image, seen, 2, PALETTE[1], 60));
        assert!(!has_color_near(
            &r.image,
            shape.to_px(0.0, 0.0),
            3,
            PALETTE[1],
            60
        ));
    }

    #[test]
    fn no_telemetry_is_an_error_not_an_empty_figure() {
        assert!(matches!(
            force_position_plot(&[], &[]).render(),
            Err(PlotError::EmptySeries { .. })
        ));
    }

    #[test]
    fn outline_plot_labels_the_first_and_last_outline() {
        let ring = |r: f64| -> Vec<[f64; 2]> {
            (0..90)
                .map(|k| {
                    let a = std::f64::consts::TAU * k as f64 / 90.0;
                    [0.45 + r * a.cos(), 0.02 + 0.9 * r * a.sin()]
                })
                .collect()
        };
        let target = TargetCircle {
            center: [0.45, 0.02],
            radius: 0.12,
        };
        let plot = outline_plot(&[ring(0.08), ring(0.1), ring(0.125)], target);
        let labels: Vec<Option<&str>> = plot.outlines.iter().map(|o| o.label.as_deref()).collect();
        assert_eq!(labels, vec![Some("initial"), None, Some("after stroke 2")]);
        plot.render().expect("render");
    }
}
