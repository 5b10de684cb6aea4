//! `sous view`: a run replayed, or followed live, in the browser. The server ([`server`])
//! serves one page (`page/`, plain HTML, CSS and JavaScript, embedded in the binary, so it
//! works offline) and the run directory's files; the page draws the tree from `tree.json` and
//! replays `trace.jsonl`, `telemetry.csv` and the camera frames from the event stream
//! ([`events`]). Paths that would leave the run directory are refused ([`files`]).

pub mod events;
pub mod files;
pub mod server;

pub use server::{ViewError, ViewServer};
