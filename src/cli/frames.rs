//! `sous run --frames`: which camera frames a run saves in `frames/`. The choice is made by
//! what the world says of each frame (its capture time, whether a motion was under way), never
//! by the tree's node names, so it means the same for every mission.

use std::path::PathBuf;

use sous_perception::{FrameLog, FrameSelection};

/// Which frames `sous run` saves, each once as a raw and an annotated PNG.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, clap::ValueEnum)]
pub enum Frames {
    /// Every frame a vision node looked at, also during a motion.
    All,
    /// The frames taken while the arm holds still: the looks between motions.
    #[default]
    Strokes,
    /// None, and no frames/ folder.
    None,
}

impl Frames {
    /// The log that saves this choice of frames into `dir`; `None` for `--frames none`.
    pub fn log(self, dir: PathBuf) -> Option<FrameLog> {
        let selection = match self {
            Frames::All => FrameSelection::All,
            Frames::Strokes => FrameSelection::Strokes,
            Frames::None => return None,
        };
        Some(FrameLog::new(dir, selection))
    }
}
