//! The vision nodes and their registration: conditions and actions that take a frame from the
//! world's camera, run the pipeline, write facts through declared ports, and fail with the
//! pipeline's reason (`markers_not_found`, `occluded`, `no_dough`, …) when they cannot see.

mod dough;
mod locate_item;
mod marker;

pub use dough::{DoughVolumeFits, DoughWithinTolerance, PlanStroke};
pub use locate_item::LocateItem;
pub use marker::{BoardMoved, MarkerPose, MarkerVisible};

use sous_engine::{Action, NodeSpec, Registry, RegistryError, Status, TickContext};

use crate::annotate::{annotate, Annotation};
use crate::camera::{Camera, Frame};
use crate::error::VisionError;
use crate::pipeline::VisionPipeline;

/// Registers every vision node kind for worlds with a camera.
pub fn register<W: Camera + 'static>(registry: &mut Registry<W>) -> Result<(), RegistryError> {
    add(registry, DoughWithinTolerance::spec(), || {
        Ok(Box::new(DoughWithinTolerance::new()?))
    })?;
    add(registry, PlanStroke::spec(), || {
        Ok(Box::new(PlanStroke::new()?))
    })?;
    // A judgement of measurements: no camera, so not `Patient`.
    registry.register_action(DoughVolumeFits::spec(), |_| {
        Ok(Box::new(DoughVolumeFits) as Box<dyn Action<W>>)
    })?;
    add(registry, MarkerVisible::spec(), || {
        Ok(Box::new(MarkerVisible::new()?))
    })?;
    add(registry, MarkerPose::spec(), || {
        Ok(Box::new(MarkerPose::new()?))
    })?;
    add(registry, BoardMoved::spec(), || {
        Ok(Box::new(BoardMoved::new()?))
    })?;
    add(registry, LocateItem::spec(), || {
        Ok(Box::new(LocateItem::new()?))
    })?;
    Ok(())
}

fn add<W: Camera + 'static>(
    registry: &mut Registry<W>,
    spec: NodeSpec,
    make: fn() -> Result<Box<dyn Action<W>>, VisionError>,
) -> Result<(), RegistryError> {
    registry.register_action(spec, move |_| {
        make()
            .map(|inner| Box::new(Patient::new(inner)) as Box<dyn Action<W>>)
            .map_err(|e| e.to_string())
    })
}

/// How long a vision node waits for the camera when it delivers no frame or a blank one, s
/// of simulation time: a real camera drops frames for a moment (a USB hiccup, an exposure
/// change); longer than this is a fault the node reports.
pub const CAMERA_PATIENCE: f64 = 3.0;

/// A vision node that does not take a camera fault (`camera: …`) for an answer: it keeps
/// running and asks again every tick, for [`CAMERA_PATIENCE`] s, before it fails with the
/// camera's reason. What it sees (markers not found, no dough) it reports at once.
struct Patient<W> {
    inner: Box<dyn Action<W>>,
    /// When the camera first failed in this activation.
    since: Option<f64>,
    inner_running: bool,
}

impl<W> Patient<W> {
    fn new(inner: Box<dyn Action<W>>) -> Self {
        Patient {
            inner,
            since: None,
            inner_running: false,
        }
    }

    fn settle(&mut self, ctx: &mut TickContext<'_, W>, status: Status) -> Status {
        self.inner_running = status == Status::Running;
        if status != Status::Failure {
            return status;
        }
        let Some(reason) = ctx.take_failure_reason() else {
            return Status::Failure;
        };
        let since = *self.since.get_or_insert(ctx.time());
        if reason.starts_with("camera:") && ctx.time() - since < CAMERA_PATIENCE {
            Status::Running
        } else {
            ctx.fail(reason)
        }
    }
}

impl<W> Action<W> for Patient<W> {
    fn on_start(&mut self, ctx: &mut TickContext<'_, W>) -> Status {
        self.since = None;
        let status = self.inner.on_start(ctx);
        self.settle(ctx, status)
    }

    fn on_running(&mut self, ctx: &mut TickContext<'_, W>) -> Status {
        let status = if self.inner_running {
            self.inner.on_running(ctx)
        } else {
            self.inner.on_start(ctx)
        };
        self.settle(ctx, status)
    }

    fn on_halted(&mut self, ctx: &mut TickContext<'_, W>) {
        if self.inner_running {
            self.inner.on_halted(ctx);
        }
        self.inner_running = false;
    }
}

/// Takes a frame from the world's camera, checked against its intrinsics.
fn capture<W: Camera>(ctx: &mut TickContext<'_, W>) -> Result<Frame, VisionError> {
    let frame = ctx.world().capture()?;
    crate::pipeline::check_frame(&frame.image, &frame.intrinsics)?;
    Ok(frame)
}

/// Hands the frame and its annotated copy to the camera's frame log, if it has one and keeps
/// this frame (annotating costs a few ms: only for frames that are saved).
fn record<W: Camera>(
    ctx: &mut TickContext<'_, W>,
    frame: &Frame,
    annotation: &Annotation<'_>,
) -> Result<(), VisionError> {
    let node = ctx.node_name().to_string();
    let Some(log) = ctx.world().frame_log().filter(|log| log.keeps(frame)) else {
        return Ok(());
    };
    let annotated = annotate(&frame.image, annotation)?;
    log.offer(frame, &node, annotated)
}

/// The shared pipeline each node instance owns (the detector is built once per node).
fn pipeline() -> Result<VisionPipeline, VisionError> {
    VisionPipeline::new()
}

#[cfg(test)]
pub(crate) mod testing {
    //! A camera that replays fixed frames, and ports held in a map: enough to tick one node.

    use opencv::core::Mat;
    use opencv::prelude::*;

    use crate::camera::{Camera, CameraError, Frame, Intrinsics};
    use crate::frame_log::FrameLog;

    pub struct Replay {
        pub image: Mat,
        pub intrinsics: Intrinsics,
        /// Capture time stamped on the frames, s.
        pub time: f64,
        pub frame_log: Option<FrameLog>,
    }

    impl Camera for Replay {
        fn capture(&mut self) -> Result<Frame, CameraError> {
            Ok(Frame {
                image: self
                    .image
                    .try_clone()
                    .map_err(|e| CameraError::Failed(e.to_string()))?,
                intrinsics: self.intrinsics,
                time: self.time,
                in_motion: false,
            })
        }

        fn frame_log(&mut self) -> Option<&mut FrameLog> {
            self.frame_log.as_mut()
        }
    }

    pub use sous_engine::testing::MapPorts;
}

#[cfg(test)]
mod tests {
    use super::testing::{MapPorts, Replay};
    use super::*;
    use opencv::core::{Mat, Scalar, CV_8UC3};
    use sous_engine::{Capability, Status, Value};

    use crate::camera::Intrinsics;
    use crate::frame_log::{FrameLog, FrameSelection};

    fn blank_camera(frame_log: Option<FrameLog>) -> Replay {
        Replay {
            image: Mat::new_rows_cols_with_default(480, 640, CV_8UC3, Scalar::all(90.0)).unwrap(),
            intrinsics: Intrinsics {
                fx: 700.0,
                fy: 700.0,
                cx: 319.5,
                cy: 239.5,
                width: 640,
                height: 480,
                distortion: [0.0; 5],
            },
            time: 1.25,
            frame_log,
        }
    }

    fn tick<A: Action<Replay>>(
        node: &mut A,
        world: &mut Replay,
        ports: &mut MapPorts,
    ) -> (Status, Option<String>) {
        let mut ctx = TickContext::new(world, 1.25, "probe", ports);
        let status = node.on_start(&mut ctx);
        (status, ctx.take_failure_reason())
    }

    #[test]
    fn every_vision_kind_is_registered_and_needs_the_camera() {
        let mut registry: Registry<Replay> = Registry::new();
        register(&mut registry).unwrap();
        for kind in [
            "dough_within_tolerance",
            "plan_stroke",
            "marker_visible",
            "marker_pose",
            "board_moved",
        ] {
            let spec = registry
                .spec(kind)
                .unwrap_or_else(|| panic!("{kind} missing"));
            assert_eq!(spec.needs, vec![Capability::Camera], "{kind}");
        }
        assert!(
            register(&mut registry).is_err(),
            "registering twice is refused"
        );
    }

    /// A camera that drops its first `drops` frames.
    struct Flaky {
        replay: Replay,
        drops: usize,
    }

    impl Camera for Flaky {
        fn capture(&mut self) -> Result<crate::camera::Frame, crate::camera::CameraError> {
            if self.drops > 0 {
                self.drops -= 1;
                return Err(crate::camera::CameraError::Failed(
                    "dropped_frame: no frame".into(),
                ));
            }
            self.replay.capture()
        }
    }

    /// Ticks `node` from t = 0 s every 10 ms until it ends or `seconds` pass: its status, the
    /// time it ended at and its failure reason.
    fn run_for(
        node: &mut Patient<Flaky>,
        world: &mut Flaky,
        ports: &mut MapPorts,
        seconds: f64,
    ) -> (Status, f64, Option<String>) {
        let mut t = 0.0;
        let mut ctx = TickContext::new(&mut *world, t, "probe", &mut *ports);
        let mut status = node.on_start(&mut ctx);
        let mut reason = ctx.take_failure_reason();
        while status == Status::Running && t < seconds {
            t += 0.01;
            let mut ctx = TickContext::new(&mut *world, t, "probe", &mut *ports);
            status = node.on_running(&mut ctx);
            reason = ctx.take_failure_reason();
        }
        (status, t, reason)
    }

    #[test]
    fn a_vision_node_waits_out_dropped_frames_and_reports_what_it_then_sees() {
        let mut ports = MapPorts::default();
        ports.0.insert("id".into(), Value::Int(7));
        // Five frames lost: the node runs on and then answers from the first frame that comes.
        let mut world = Flaky {
            replay: blank_camera(None),
            drops: 5,
        };
        let mut node =
            Patient::new(Box::new(MarkerVisible::new().unwrap()) as Box<dyn Action<Flaky>>);
        let (status, t, reason) = run_for(&mut node, &mut world, &mut ports, 10.0);
        assert_eq!(status, Status::Failure);
        assert!((t - 0.05).abs() < 1e-9, "answered at {t} s");
        assert_eq!(
            reason.as_deref(),
            Some("markers_not_found: marker 7 is not visible"),
            "what it sees is reported at once"
        );
        // A camera that never delivers: the camera's reason, after the patience.
        let mut world = Flaky {
            replay: blank_camera(None),
            drops: usize::MAX,
        };
        let (status, t, reason) = run_for(&mut node, &mut world, &mut ports, 10.0);
        assert_eq!(status, Status::Failure);
        assert!((t - CAMERA_PATIENCE).abs() < 0.011, "gave up at {t} s");
        assert!(reason.is_some_and(|r| r.starts_with("camera: camera failed: dropped_frame")));
    }

    #[test]
    fn a_black_frame_is_a_camera_fault() {
        let mut world = blank_camera(None);
        world.image = Mat::new_rows_cols_with_default(480, 640, CV_8UC3, Scalar::all(0.0)).unwrap();
        let mut ports = MapPorts::default();
        ports.0.insert("id".into(), Value::Int(7));
        let (status, reason) = tick(&mut MarkerVisible::new().unwrap(), &mut world, &mut ports);
        assert_eq!(status, Status::Failure);
        assert!(reason.is_some_and(|r| r.starts_with("camera: camera failed: blank_frame")));
    }

    #[test]
    fn nodes_that_cannot_see_fail_with_the_reason_and_write_nothing() {
        let mut world = blank_camera(None);
        let mut ports = MapPorts::default();
        ports.0.insert("target_diameter".into(), Value::Float(0.24));
        ports.0.insert("tolerance".into(), Value::Float(0.05));
        let (status, reason) = tick(
            &mut DoughWithinTolerance::new().unwrap(),
            &mut world,
            &mut ports,
        );
        assert_eq!(status, Status::Failure);
        assert!(reason.unwrap().starts_with("markers_not_found"));
        assert!(!ports.0.contains_key("deviation"));

        let mut ports = MapPorts::default();
        ports.0.insert("id".into(), Value::Int(7));
        let (status, reason) = tick(&mut MarkerVisible::new().unwrap(), &mut world, &mut ports);
        assert_eq!(status, Status::Failure);
        assert_eq!(
            reason.unwrap(),
            "markers_not_found: marker 7 is not visible"
        );
        let (status, reason) = tick(&mut MarkerPose::new().unwrap(), &mut world, &mut ports);
        assert_eq!(status, Status::Failure);
        assert!(reason.unwrap().starts_with("markers_not_found"));
        assert!(!ports.0.contains_key("pose"));

        let mut ports = MapPorts::default();
        let (status, reason) = tick(&mut PlanStroke::new().unwrap(), &mut world, &mut ports);
        assert_eq!(status, Status::Failure);
        assert!(reason
            .unwrap()
            .contains("needs `deviation` or `target_diameter`"));
    }

    #[test]
    fn frames_are_saved_raw_and_annotated_when_the_camera_has_a_frame_log() {
        let dir = std::env::temp_dir().join(format!("sous-frames-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        let log = FrameLog::new(dir.clone(), FrameSelection::All);
        let mut world = blank_camera(Some(log));
        let mut ports = MapPorts::default();
        ports.0.insert("id".into(), Value::Int(3));
        let (status, _) = tick(&mut MarkerVisible::new().unwrap(), &mut world, &mut ports);
        assert_eq!(status, Status::Failure);
        world.frame_log.as_mut().unwrap().settle().unwrap();
        crate::frame_writer::flush().unwrap();
        for suffix in ["raw", "annotated"] {
            let path = dir.join(format!("000001250_probe_{suffix}.png"));
            let meta = std::fs::metadata(&path).unwrap_or_else(|e| panic!("{path:?}: {e}"));
            assert!(meta.len() > 100);
        }
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
