//! `sous bench vision`: times the whole dough pipeline per frame (detect, rectify, segment,
//! measure, plan a stroke, locate the board) beside `aruco::detect_markers` alone on the same
//! rendered frames, and the renderer that makes them (a frame, and its sensor noise alone), in
//! one run. Wall-clock timing lives here and only here.

use std::f64::consts::PI;
use std::time::Instant;

use opencv::core::Mat;
use serde::Serialize;
use sous_perception::{DoughTarget, StrokePlanner, VisionPipeline, WorkspaceLayout};

use super::noise::NoiseKey;
use super::{
    BoardAppearance, CameraModel, CameraRenderer, SensorEffects, TableScene, ThicknessMap,
};

/// How many distinct frames to render and how many timed passes to make over them.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct VisionBenchConfig {
    /// Distinct scenes rendered, one frame each.
    pub frames: usize,
    /// Timed passes over all frames.
    pub passes: usize,
    /// Seed of the rendered scenes' texture and noise.
    pub seed: u64,
}

impl Default for VisionBenchConfig {
    /// 12 frames, 5 passes, seed 1.
    fn default() -> Self {
        VisionBenchConfig {
            frames: 12,
            passes: 5,
            seed: 1,
        }
    }
}

/// Summary of one timed quantity over all frames and passes (milliseconds).
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Timing {
    /// Median, ms.
    pub median: f64,
    /// Mean, ms.
    pub mean: f64,
    /// 90th percentile, ms.
    pub p90: f64,
    /// Fastest, ms.
    pub min: f64,
}

impl Timing {
    fn of(mut ms: Vec<f64>) -> Timing {
        ms.sort_by(f64::total_cmp);
        let n = ms.len().max(1);
        let at = |q: f64| {
            ms.get(((n - 1) as f64 * q).round() as usize)
                .copied()
                .unwrap_or(f64::NAN)
        };
        Timing {
            median: at(0.5),
            mean: ms.iter().sum::<f64>() / n as f64,
            p90: at(0.9),
            min: at(0.0),
        }
    }
}

/// What `sous bench vision` reports.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct VisionBenchReport {
    /// Distinct frames timed.
    pub frames: usize,
    /// Timed passes over them.
    pub passes: usize,
    /// Frame width, px.
    pub width: u32,
    /// Frame height, px.
    pub height: u32,
    /// `aruco::detect_markers` alone (the reference cost of seeing markers at all).
    pub detect_ms: Timing,
    /// Marker detection with the edge-fit corner refinement the pipeline uses.
    pub markers_ms: Timing,
    /// The whole pipeline on one frame.
    pub pipeline_ms: Timing,
    /// Rendering a frame as a mission's camera does, one after another (each frame's noise
    /// drawn ahead on another thread while the previous one is used).
    pub render_ms: Timing,
    /// Drawing one frame's sensor noise alone, on one thread.
    pub noise_ms: Timing,
    /// Median pipeline time over median detect time (target ≤ 2).
    pub pipeline_over_detect: f64,
    /// Frames on which the pipeline refused to measure (should be 0 on these scenes).
    pub refusals: usize,
    /// Built with the release profile (the dev profile runs this crate at opt-level 1; OpenCV
    /// itself is the system's optimised library either way).
    pub release_build: bool,
}

impl VisionBenchReport {
    /// Human-readable lines.
    pub fn summary(&self) -> String {
        let line = |name: &str, t: &Timing| {
            format!(
                "{name:<12} median {:6.2} ms  mean {:6.2}  p90 {:6.2}  min {:6.2}\n",
                t.median, t.mean, t.p90, t.min
            )
        };
        format!(
            "vision: {} frames × {} passes at {}×{}{}\n{}{}{}{}{}pipeline / detect_markers = {:.2} (target ≤ 2), refusals {}\n",
            self.frames,
            self.passes,
            self.width,
            self.height,
            if self.release_build { " (release)" } else { " (dev profile)" },
            line("detect_ms", &self.detect_ms),
            line("markers_ms", &self.markers_ms),
            line("pipeline_ms", &self.pipeline_ms),
            line("render_ms", &self.render_ms),
            line("noise_ms", &self.noise_ms),
            self.pipeline_over_detect,
            self.refusals
        )
    }
}

/// Why the benchmark could not run.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum VisionBenchError {
    /// Rendering a frame or setting up the pipeline failed.
    #[error("vision bench: {0}")]
    Setup(String),
}

/// Scene `i` of the benchmark: round, elliptical and lobed doughs of varied size and place,
/// the board beside the workspace, a noisy sensor.
fn scene(i: usize, seed: u64) -> TableScene {
    let layout = WorkspaceLayout::default();
    let k = i as f64;
    let centre = [0.5 + 0.01 * (k * 1.7).sin(), 0.01 * (k * 2.3).cos()];
    let r = 0.08 + 0.03 * ((k * 0.61).sin() * 0.5 + 0.5);
    let dough = match i % 3 {
        0 => ThicknessMap::star(centre, 0.012, move |_| r),
        1 => ThicknessMap::ellipse(centre, r * 1.15, r * 0.85, 0.3 * k, 0.01),
        _ => ThicknessMap::star(centre, 0.015, move |t| {
            r * (1.0 + 0.1 * (3.0 * t + k).sin() + 0.05 * (5.0 * t).cos())
        }),
    };
    TableScene::new(layout)
        .with_dough(dough)
        .with_board(BoardAppearance::new(
            &layout,
            [0.78, 0.0],
            PI / 2.0 + 0.05 * (k * 0.9).sin(),
        ))
        .with_effects(SensorEffects {
            noise_sigma: 2.0,
            blur_sigma: 0.6,
            exposure: 1.0,
        })
        .with_seed(seed.wrapping_add(i as u64))
}

fn ms(since: Instant) -> f64 {
    since.elapsed().as_secs_f64() * 1e3
}

/// Renders the frames (untimed), makes one warm-up pass, then times `passes` passes.
pub fn run_vision_bench(config: &VisionBenchConfig) -> Result<VisionBenchReport, VisionBenchError> {
    let setup = |e: &dyn std::fmt::Display| VisionBenchError::Setup(e.to_string());
    if config.frames == 0 || config.passes == 0 {
        return Err(VisionBenchError::Setup(
            "frames and passes must be at least 1".into(),
        ));
    }
    let layout = WorkspaceLayout::default();
    let renderer =
        CameraRenderer::new(CameraModel::above_workspace(&layout)).map_err(|e| setup(&e))?;
    let k = renderer.model.intrinsics;
    let mut frames: Vec<Mat> = Vec::with_capacity(config.frames);
    for i in 0..config.frames {
        frames.push(
            renderer
                .render(&scene(i, config.seed), 0)
                .map_err(|e| setup(&e))?,
        );
    }
    let pipeline = VisionPipeline::new().map_err(|e| setup(&e))?;
    let planner = StrokePlanner::default();
    let target = DoughTarget {
        diameter: 0.24,
        thickness: 0.003,
        centre: layout.centre,
    };
    let whole = |image: &Mat| -> Result<(), sous_perception::VisionError> {
        let markers = pipeline.detect(image)?;
        let obs = pipeline.observe_dough(image, &markers, &layout)?;
        planner.plan(&obs.measurement, &target, layout.table_z, &[])?;
        pipeline.marker_pose(&markers, layout.board_marker_id, None, false, &layout, &k)?;
        Ok(())
    };
    for image in &frames {
        // Warm-up: first calls allocate OpenCV's buffers and thread pool.
        let _ = whole(image);
    }
    let (mut detect, mut markers, mut full) = (Vec::new(), Vec::new(), Vec::new());
    let mut refusals = 0;
    for _ in 0..config.passes {
        for image in &frames {
            let t = Instant::now();
            pipeline
                .detector
                .detect_unrefined(image)
                .map_err(|e| setup(&e))?;
            detect.push(ms(t));
            let t = Instant::now();
            pipeline.detect(image).map_err(|e| setup(&e))?;
            markers.push(ms(t));
            let t = Instant::now();
            let outcome = whole(image);
            full.push(ms(t));
            if outcome.is_err() {
                refusals += 1;
            }
        }
    }
    let (mut render, mut noise) = (Vec::new(), Vec::new());
    let samples = k.width as usize * k.height as usize * 3;
    for pass in 0..config.passes {
        for i in 0..config.frames {
            let index = (pass * config.frames + i) as u64;
            // One seed for all, as a mission's camera has: the noise drawn ahead for the
            // next frame index is the one it asks for.
            let scene = scene(i, config.seed).with_seed(config.seed);
            let t = Instant::now();
            renderer.render(&scene, index).map_err(|e| setup(&e))?;
            render.push(ms(t));
            let key = NoiseKey {
                seed: scene.seed,
                sigma: scene.effects.noise_sigma.to_bits(),
                frame_index: index,
                samples,
            };
            let t = Instant::now();
            std::hint::black_box(key.noise());
            noise.push(ms(t));
        }
    }
    let (detect_ms, markers_ms, pipeline_ms) =
        (Timing::of(detect), Timing::of(markers), Timing::of(full));
    Ok(VisionBenchReport {
        frames: config.frames,
        passes: config.passes,
        width: k.width,
        height: k.height,
        pipeline_over_detect: pipeline_ms.median / detect_ms.median,
        detect_ms,
        markers_ms,
        pipeline_ms,
        render_ms: Timing::of(render),
        noise_ms: Timing::of(noise),
        refusals: refusals / config.passes,
        release_build: !cfg!(debug_assertions),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_bench_scenes_are_all_measurable() {
        // Timings are not asserted; that every scene measures is (a refusal would make
        // pipeline_ms time a shortcut).
        let report = run_vision_bench(&VisionBenchConfig {
            frames: 3,
            passes: 1,
            seed: 9,
        })
        .unwrap();
        assert_eq!(report.refusals, 0);
        assert_eq!((report.width, report.height), (640, 480));
        assert_eq!((report.frames, report.passes), (3, 1));
        assert!(run_vision_bench(&VisionBenchConfig {
            frames: 0,
            passes: 1,
            seed: 0
        })
        .is_err());
    }
}
