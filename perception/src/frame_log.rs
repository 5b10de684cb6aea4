//! Which of the frames vision nodes look at are saved, and that none is saved twice.
//!
//! A camera delivers one picture per instant: two nodes that look in the same tick (a
//! measurement, then the plan made from it) look at one frame, so a frame is known by its
//! capture time, not by the node that asked for it. The frame of an instant is held until a
//! frame of a later instant comes or the world's time moves on ([`FrameLog::settle`]), and
//! is then written once, with the last look's annotation: a later node builds on what the
//! earlier ones found (the planned stroke drawn over the measured outline).

use std::path::PathBuf;

use opencv::core::Mat;
use opencv::prelude::*;

use crate::annotate::save_frames;
use crate::camera::Frame;
use crate::error::VisionError;

/// Which frames a [`FrameLog`] keeps; each kept frame is a raw and an annotated PNG.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FrameSelection {
    /// Every frame a vision node looked at, each once.
    All,
    /// The frames taken while no motion was under way ([`Frame::in_motion`] false): the
    /// looks between the robot's strokes, which see what the last one did and plan the next.
    /// Looks taken while the arm moves (watching the board during a cut) are left out.
    Strokes,
}

/// A frame waiting for the last look at its instant.
struct Held {
    time: f64,
    node: String,
    raw: Mat,
    annotated: Mat,
}

/// Saves the frames vision nodes look at into one folder, as
/// `<t_ms>_<node>_{raw,annotated}.png` (see [`save_frames`]), each frame at most once.
pub struct FrameLog {
    dir: PathBuf,
    selection: FrameSelection,
    held: Option<Held>,
}

impl FrameLog {
    /// A log that saves the `selection` of frames into `dir` (created with the first frame).
    pub fn new(dir: PathBuf, selection: FrameSelection) -> FrameLog {
        FrameLog {
            dir,
            selection,
            held: None,
        }
    }

    /// Whether `frame` is one this log saves: a node annotates only those.
    pub fn keeps(&self, frame: &Frame) -> bool {
        match self.selection {
            FrameSelection::All => true,
            FrameSelection::Strokes => !frame.in_motion,
        }
    }

    /// Takes the frame `node` looked at and its annotated copy; a later look at the same
    /// instant replaces the annotation (and the node the files are named after).
    pub fn offer(&mut self, frame: &Frame, node: &str, annotated: Mat) -> Result<(), VisionError> {
        if !self.keeps(frame) {
            return Ok(());
        }
        if self.held.as_ref().is_some_and(|h| h.time != frame.time) {
            self.settle()?;
        }
        self.held = Some(Held {
            time: frame.time,
            node: node.to_string(),
            raw: frame.image.try_clone()?,
            annotated,
        });
        Ok(())
    }

    /// Queues the held frame for writing: no later look can be at its instant once the
    /// world's time has moved on, or the run has ended. [`crate::flush_frames`] then waits
    /// for the files.
    pub fn settle(&mut self) -> Result<(), VisionError> {
        let Some(held) = self.held.take() else {
            return Ok(());
        };
        save_frames(&self.dir, held.time, &held.node, held.raw, held.annotated)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use opencv::core::{Scalar, CV_8UC3};

    use crate::camera::Intrinsics;

    fn filled(level: f64) -> Mat {
        Mat::new_rows_cols_with_default(6, 8, CV_8UC3, Scalar::all(level)).unwrap()
    }

    /// A frame of its own picture (`level`) at `time`.
    fn frame(time: f64, level: f64, in_motion: bool) -> Frame {
        Frame {
            image: filled(level),
            intrinsics: Intrinsics {
                fx: 10.0,
                fy: 10.0,
                cx: 3.5,
                cy: 2.5,
                width: 8,
                height: 6,
                distortion: [0.0; 5],
            },
            time,
            in_motion,
        }
    }

    /// The files `selection` leaves for a run of looks: two nodes at 1 s (a measurement and
    /// the plan made from it), one during a motion at 2 s, one at rest at 3 s. Names sorted,
    /// and the number of distinct file contents.
    fn saved(selection: FrameSelection) -> (Vec<String>, usize) {
        let dir = std::env::temp_dir().join(format!(
            "sous-frame-log-{selection:?}-{}",
            std::process::id()
        ));
        let _ = std::fs::remove_dir_all(&dir);
        let mut log = FrameLog::new(dir.clone(), selection);
        let looks = [
            (frame(1.0, 10.0, false), "done"),
            (frame(1.0, 20.0, false), "plan"),
            (frame(2.0, 30.0, true), "watch"),
            (frame(3.0, 40.0, false), "done"),
        ];
        for (k, (f, node)) in looks.iter().enumerate() {
            log.offer(f, node, filled(100.0 + k as f64)).unwrap();
        }
        log.settle().unwrap();
        crate::frame_writer::flush().unwrap();
        let mut names: Vec<String> = std::fs::read_dir(&dir)
            .unwrap()
            .map(|e| e.unwrap().file_name().into_string().unwrap())
            .collect();
        names.sort();
        let contents: std::collections::BTreeSet<Vec<u8>> = names
            .iter()
            .map(|n| std::fs::read(dir.join(n)).unwrap())
            .collect();
        std::fs::remove_dir_all(&dir).unwrap();
        (names, contents.len())
    }

    #[test]
    fn each_frame_is_saved_once_after_the_last_look_at_its_instant() {
        let (names, distinct) = saved(FrameSelection::All);
        assert_eq!(
            names,
            [
                "000001000_plan_annotated.png",
                "000001000_plan_raw.png",
                "000002000_watch_annotated.png",
                "000002000_watch_raw.png",
                "000003000_done_annotated.png",
                "000003000_done_raw.png",
            ]
        );
        assert_eq!(distinct, 6, "no file is a copy of another");
    }

    #[test]
    fn strokes_leave_out_the_frames_taken_during_a_motion() {
        let (names, distinct) = saved(FrameSelection::Strokes);
        assert_eq!(
            names,
            [
                "000001000_plan_annotated.png",
                "000001000_plan_raw.png",
                "000003000_done_annotated.png",
                "000003000_done_raw.png",
            ]
        );
        assert_eq!(distinct, 4);
    }
}
