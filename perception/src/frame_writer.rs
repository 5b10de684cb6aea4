//! Saved frames are PNG-encoded and written by one background thread, so a vision node's tick
//! does not wait for the compression (≈ 10 ms a raw + annotated pair at 640×480, which on a
//! robot would stall the tree for as long). [`flush`] waits until every queued frame is on
//! disk and reports the first write that failed; a failed write also fails the next save.

use std::path::PathBuf;
use std::sync::mpsc::{sync_channel, SyncSender};
use std::sync::{Arc, Condvar, Mutex, MutexGuard, OnceLock};

use opencv::core::{Mat, Vector};
use opencv::imgcodecs;

use crate::error::VisionError;

/// Frames waiting to be written before a save blocks (each ≈ 0.9 MB).
const QUEUE: usize = 16;

#[derive(Default)]
struct Pending {
    queued: usize,
    error: Option<String>,
}

struct Writer {
    jobs: SyncSender<(PathBuf, Mat)>,
    pending: Arc<(Mutex<Pending>, Condvar)>,
}

fn lock(pending: &Mutex<Pending>) -> MutexGuard<'_, Pending> {
    pending.lock().unwrap_or_else(|e| e.into_inner())
}

fn write(path: &std::path::Path, image: &Mat) -> Result<(), String> {
    match imgcodecs::imwrite(path, image, &Vector::new()) {
        Ok(true) => Ok(()),
        Ok(false) => Err(format!("cannot write {}", path.display())),
        Err(e) => Err(format!("cannot write {}: {e}", path.display())),
    }
}

impl Writer {
    fn new() -> Writer {
        let (jobs, queue) = sync_channel::<(PathBuf, Mat)>(QUEUE);
        let pending = Arc::new((Mutex::new(Pending::default()), Condvar::new()));
        let shared = pending.clone();
        std::thread::Builder::new()
            .name("sous-frame-writer".into())
            .spawn(move || {
                for (path, image) in queue {
                    let written = write(&path, &image);
                    let (state, done) = &*shared;
                    let mut p = lock(state);
                    if let Err(e) = written {
                        p.error.get_or_insert(e);
                    }
                    p.queued -= 1;
                    done.notify_all();
                }
            })
            .map(|_| ())
            .unwrap_or_else(|e| {
                lock(&pending.0).error = Some(format!("no frame writer thread: {e}"));
            });
        Writer { jobs, pending }
    }

    fn queue(&self, path: PathBuf, image: Mat) -> Result<(), VisionError> {
        {
            let mut p = lock(&self.pending.0);
            if let Some(e) = &p.error {
                return Err(failed(e.clone()));
            }
            p.queued += 1;
        }
        self.jobs.send((path, image)).map_err(|_| {
            lock(&self.pending.0).queued -= 1;
            failed("the frame writer has stopped".into())
        })
    }

    fn flush(&self) -> Result<(), VisionError> {
        let (state, done) = &*self.pending;
        let mut p = lock(state);
        while p.queued > 0 {
            p = done.wait(p).unwrap_or_else(|e| e.into_inner());
        }
        p.error.take().map_or(Ok(()), |e| Err(failed(e)))
    }
}

/// The process's writer, started with the first frame.
fn writer() -> &'static Writer {
    static WRITER: OnceLock<Writer> = OnceLock::new();
    WRITER.get_or_init(Writer::new)
}

fn failed(error: String) -> VisionError {
    VisionError::InvalidInput(error)
}

/// Queues `image` to be written as PNG at `path`; fails if an earlier write failed.
pub fn queue(path: PathBuf, image: Mat) -> Result<(), VisionError> {
    writer().queue(path, image)
}

/// Waits until every queued frame is written; the first failed write, if any, is returned
/// (once).
pub fn flush() -> Result<(), VisionError> {
    writer().flush()
}

#[cfg(test)]
mod tests {
    use super::*;
    use opencv::core::{Scalar, CV_8UC3};
    use opencv::prelude::*;

    #[test]
    fn queued_frames_are_on_disk_after_a_flush_and_a_failed_write_is_reported() {
        // A writer of its own: the failure below must not reach other tests' frames.
        let w = Writer::new();
        let dir = std::env::temp_dir().join(format!("sous-frame-writer-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let image =
            Mat::new_rows_cols_with_default(48, 64, CV_8UC3, Scalar::new(10.0, 20.0, 30.0, 0.0))
                .unwrap();
        for k in 0..20 {
            w.queue(dir.join(format!("{k}.png")), image.try_clone().unwrap())
                .unwrap();
        }
        w.flush().unwrap();
        for k in 0..20 {
            let back =
                imgcodecs::imread(dir.join(format!("{k}.png")), imgcodecs::IMREAD_COLOR).unwrap();
            assert_eq!(back.data_bytes().unwrap(), image.data_bytes().unwrap());
        }
        let missing = dir.join("no_such_folder").join("x.png");
        w.queue(missing, image.try_clone().unwrap()).unwrap();
        let e = w.flush().unwrap_err().to_string();
        assert!(e.contains("no_such_folder"), "{e}");
        // Reported once: the writer goes on.
        w.queue(dir.join("after.png"), image).unwrap();
        w.flush().unwrap();
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
