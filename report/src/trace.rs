//! The run trace: one JSON line per engine event (a node's status change, a blackboard write),
//! stamped with simulation time. Keys come in a fixed order and floats in a fixed form, so the
//! same tree, scene and seed give the same file byte for byte.

use std::fs::File;
use std::io::{self, BufWriter, Write};
use std::path::{Path, PathBuf};
use std::sync::{Arc, Mutex, MutexGuard};

use serde::ser::{SerializeMap, SerializeSeq};
use serde::{Serialize, Serializer};
use sous_engine::{BlackboardWrite, Observer, Transition, Value};

use super::format::{quantize_time, JsonFloat};

/// Why the trace could not be written.
#[derive(Debug, thiserror::Error)]
pub enum TraceError {
    /// Writing `trace.jsonl` failed.
    #[error("cannot write the trace to {path}: {source}")]
    Io {
        /// The trace file.
        path: PathBuf,
        /// What the system said.
        #[source]
        source: io::Error,
    },
    /// An event could not be encoded as JSON.
    #[error("cannot encode a trace event: {0}")]
    Encode(#[from] serde_json::Error),
}

/// Writes trace events as JSON lines:
///
/// ```text
/// {"t":1.25,"event":"status","i":14,"node":"roll_forward","kind":"roll","from":"running","to":"failure","reason":"force_limit: 31.2 N > 30 N"}
/// {"t":1.25,"event":"write","scope":"","key":"deviation","value":0.031}
/// ```
///
/// `t` is simulation time (s, to the microsecond); `i` the node's index in the built tree's
/// pre-order (`tree.json`'s `nodes`: a named node of a subtree used twice has one id and two
/// indices); `reason` appears only when the engine gave one; `scope` is `""` for the root scope, else the id of the subtree node that opened it.
/// Buffered; flushed by [`TraceWriter::finish`], by [`TraceHandle::flush`] (`sous run` calls it
/// after every tick, so the trace on disk never lags the telemetry) and on drop (a failed run
/// keeps its trace up to the failure). As an [`Observer`] it cannot return errors: the first
/// one is kept, later events are dropped (a trace with a hole would mislead), and `finish`
/// returns it.
pub struct TraceWriter<W: Write = BufWriter<File>> {
    out: W,
    path: PathBuf,
    events: u64,
    failed: Option<TraceError>,
}

impl TraceWriter {
    /// Creates (truncates) `path`.
    pub fn create(path: &Path) -> Result<Self, TraceError> {
        let file = File::create(path).map_err(|source| TraceError::Io {
            path: path.to_path_buf(),
            source,
        })?;
        Ok(TraceWriter::new(BufWriter::new(file), path))
    }
}

impl<W: Write> TraceWriter<W> {
    /// Writes to `out`; `path` names the destination in messages.
    pub fn new(out: W, path: &Path) -> Self {
        TraceWriter {
            out,
            path: path.to_path_buf(),
            events: 0,
            failed: None,
        }
    }

    /// Appends a status change.
    pub fn record_transition(&mut self, t: &Transition<'_>) -> Result<(), TraceError> {
        self.record(&StatusLine(t))
    }

    /// Appends a blackboard write.
    pub fn record_write(&mut self, w: &BlackboardWrite<'_>) -> Result<(), TraceError> {
        self.record(&WriteLine(w))
    }

    fn record(&mut self, event: &impl Serialize) -> Result<(), TraceError> {
        let mut line = serde_json::to_vec(event)?;
        line.push(b'\n');
        self.out.write_all(&line).map_err(|source| TraceError::Io {
            path: self.path.clone(),
            source,
        })?;
        self.events += 1;
        Ok(())
    }

    /// Events written so far.
    pub fn events(&self) -> u64 {
        self.events
    }

    /// Flushes the stream; returns the number of events written, or the first error an
    /// observer call met.
    pub fn finish(mut self) -> Result<u64, TraceError> {
        self.flush()?;
        Ok(self.events)
    }

    fn flush(&mut self) -> Result<(), TraceError> {
        if let Some(e) = self.failed.take() {
            return Err(e);
        }
        self.out.flush().map_err(|source| TraceError::Io {
            path: self.path.clone(),
            source,
        })
    }

    fn observe(&mut self, result: impl FnOnce(&mut Self) -> Result<(), TraceError>) {
        if self.failed.is_none() {
            if let Err(e) = result(self) {
                self.failed = Some(e);
            }
        }
    }

    /// Splits the writer into an observer for [`sous_engine::Tree::add_observer`] (which takes
    /// ownership) and a handle that finishes the file after the run.
    pub fn shared(self) -> (TraceObserver<W>, TraceHandle<W>) {
        let inner = Arc::new(Mutex::new(self));
        (TraceObserver(inner.clone()), TraceHandle(inner))
    }
}

impl<W: Write + Send> Observer for TraceWriter<W> {
    fn on_transition(&mut self, t: &Transition<'_>) {
        self.observe(|w| w.record_transition(t));
    }

    fn on_blackboard_write(&mut self, write: &BlackboardWrite<'_>) {
        self.observe(|w| w.record_write(write));
    }
}

/// The observer half of [`TraceWriter::shared`].
pub struct TraceObserver<W: Write = BufWriter<File>>(Arc<Mutex<TraceWriter<W>>>);

/// The finishing half of [`TraceWriter::shared`].
pub struct TraceHandle<W: Write = BufWriter<File>>(Arc<Mutex<TraceWriter<W>>>);

/// The writer behind a lock. A panic elsewhere while the lock was held leaves the writer's
/// state whole (every write is one `write_all` of a complete line), so a poisoned lock is
/// still used.
fn locked<W: Write>(m: &Mutex<TraceWriter<W>>) -> MutexGuard<'_, TraceWriter<W>> {
    m.lock().unwrap_or_else(|poisoned| poisoned.into_inner())
}

impl<W: Write + Send> Observer for TraceObserver<W> {
    fn on_transition(&mut self, t: &Transition<'_>) {
        locked(&self.0).on_transition(t);
    }

    fn on_blackboard_write(&mut self, write: &BlackboardWrite<'_>) {
        locked(&self.0).on_blackboard_write(write);
    }
}

impl<W: Write> TraceHandle<W> {
    /// Events written so far.
    pub fn events(&self) -> u64 {
        locked(&self.0).events
    }

    /// Writes the buffered events to the file now, so that what is on disk is complete up to
    /// this moment (a run killed later keeps it). Cheap when nothing was buffered. An error
    /// is kept, like an observer's, and [`TraceHandle::finish`] returns it.
    pub fn flush(&self) {
        let mut w = locked(&self.0);
        if w.failed.is_none() {
            if let Err(source) = w.out.flush() {
                w.failed = Some(TraceError::Io {
                    path: w.path.clone(),
                    source,
                });
            }
        }
    }

    /// Flushes the trace; returns the number of events written, or the first error met.
    /// The observer half may still live (inside the tree): later events are still written.
    pub fn finish(self) -> Result<u64, TraceError> {
        let mut w = locked(&self.0);
        w.flush()?;
        Ok(w.events)
    }
}

impl<W: Write> Drop for TraceWriter<W> {
    fn drop(&mut self) {
        let _ = self.out.flush();
    }
}

struct StatusLine<'a, 'b>(&'a Transition<'b>);

impl Serialize for StatusLine<'_, '_> {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let t = self.0;
        let mut m = s.serialize_map(None)?;
        m.serialize_entry("t", &JsonFloat(quantize_time(t.time)))?;
        m.serialize_entry("event", "status")?;
        m.serialize_entry("i", &t.index)?;
        m.serialize_entry("node", t.node)?;
        m.serialize_entry("kind", t.kind)?;
        m.serialize_entry("from", t.previous.as_str())?;
        m.serialize_entry("to", t.status.as_str())?;
        if let Some(reason) = t.reason {
            m.serialize_entry("reason", reason)?;
        }
        m.end()
    }
}

struct WriteLine<'a, 'b>(&'a BlackboardWrite<'b>);

impl Serialize for WriteLine<'_, '_> {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let w = self.0;
        let mut m = s.serialize_map(None)?;
        m.serialize_entry("t", &JsonFloat(quantize_time(w.time)))?;
        m.serialize_entry("event", "write")?;
        m.serialize_entry("scope", w.scope)?;
        m.serialize_entry("key", w.key)?;
        m.serialize_entry("value", &JsonValue(w.value))?;
        m.end()
    }
}

/// A blackboard value as JSON: vectors as arrays, poses as `{position, orientation}` with the
/// quaternion `[w, x, y, z]`, maps with their keys sorted (they are `BTreeMap`s), non-finite
/// floats as the strings `"NaN"`, `"inf"`, `"-inf"`.
pub struct JsonValue<'a>(pub &'a Value);

fn float_seq<S: Serializer>(s: S, xs: &[f64]) -> Result<S::Ok, S::Error> {
    let mut seq = s.serialize_seq(Some(xs.len()))?;
    for x in xs {
        seq.serialize_element(&JsonFloat(*x))?;
    }
    seq.end()
}

struct FloatSeq<'a>(&'a [f64]);

impl Serialize for FloatSeq<'_> {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        float_seq(s, self.0)
    }
}

impl Serialize for JsonValue<'_> {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        match self.0 {
            Value::Bool(b) => s.serialize_bool(*b),
            Value::Int(i) => s.serialize_i64(*i),
            Value::Float(x) => JsonFloat(*x).serialize(s),
            Value::String(text) => s.serialize_str(text),
            Value::Vector3(v) => float_seq(s, v),
            Value::Pose(p) => {
                let mut m = s.serialize_map(Some(2))?;
                m.serialize_entry("position", &FloatSeq(&p.position))?;
                m.serialize_entry("orientation", &FloatSeq(&p.orientation))?;
                m.end()
            }
            Value::List(items) => {
                let mut seq = s.serialize_seq(Some(items.len()))?;
                for item in items {
                    seq.serialize_element(&JsonValue(item))?;
                }
                seq.end()
            }
            Value::Map(entries) => {
                let mut m = s.serialize_map(Some(entries.len()))?;
                for (k, v) in entries {
                    m.serialize_entry(k, &JsonValue(v))?;
                }
                m.end()
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use std::collections::BTreeMap;

    use sous_engine::{Pose, Status};

    use super::*;

    fn transition<'a>(
        time: f64,
        node: &'a str,
        to: Status,
        reason: Option<&'a str>,
    ) -> Transition<'a> {
        Transition {
            time,
            index: 0,
            node,
            kind: "roll",
            previous: Status::Running,
            status: to,
            reason,
        }
    }

    #[test]
    fn status_events_have_a_fixed_key_order() {
        let mut t = 0.0;
        for _ in 0..30 {
            t += 0.01;
        }
        let mut buf = Vec::new();
        let mut w = TraceWriter::new(&mut buf, Path::new("mem.jsonl"));
        let failed = transition(
            t,
            "roll_forward",
            Status::Failure,
            Some("force_limit: 31.2 N > 30 N"),
        );
        w.record_transition(&failed).expect("record");
        w.record_transition(&transition(0.0, "tree/sequence[0]", Status::Idle, None))
            .expect("record");
        assert_eq!(w.finish().expect("flush"), 2);
        assert_eq!(
            String::from_utf8(buf).expect("utf8"),
            "{\"t\":0.3,\"event\":\"status\",\"i\":0,\"node\":\"roll_forward\",\"kind\":\"roll\",\
             \"from\":\"running\",\"to\":\"failure\",\"reason\":\"force_limit: 31.2 N > 30 N\"}\n\
             {\"t\":0.0,\"event\":\"status\",\"i\":0,\"node\":\"tree/sequence[0]\",\"kind\":\"roll\",\
             \"from\":\"running\",\"to\":\"idle\"}\n"
        );
    }

    #[test]
    fn writes_encode_every_value_type() {
        let mut map = BTreeMap::new();
        map.insert("start".to_string(), Value::Vector3([0.4, 0.0, 0.02]));
        map.insert("angle".to_string(), Value::Float(f64::NAN));
        let value = Value::List(vec![
            Value::Map(map),
            Value::Pose(Pose::IDENTITY),
            Value::Bool(true),
            Value::Int(-3),
            Value::String("a\"b".into()),
        ]);
        let mut buf = Vec::new();
        let mut w = TraceWriter::new(&mut buf, Path::new("mem.jsonl"));
        w.record_write(&BlackboardWrite {
            time: 1.25,
            scope: "",
            key: "stroke",
            value: &value,
        })
        .expect("record");
        w.finish().expect("flush");
        let text = String::from_utf8(buf).expect("utf8");
        assert_eq!(
            text,
            "{\"t\":1.25,\"event\":\"write\",\"scope\":\"\",\"key\":\"stroke\",\"value\":\
             [{\"angle\":\"NaN\",\"start\":[0.4,0.0,0.02]},\
             {\"position\":[0.0,0.0,0.0],\"orientation\":[1.0,0.0,0.0,0.0]},true,-3,\"a\\\"b\"]}\n"
        );
        let parsed: serde_json::Value = serde_json::from_str(text.trim()).expect("valid JSON");
        assert_eq!(parsed["value"][0]["start"][2], serde_json::json!(0.02));
    }

    #[test]
    fn a_dropped_writer_keeps_its_events() {
        let dir = crate::test_dir("trace_drop");
        let path = dir.join("trace.jsonl");
        {
            let mut w = TraceWriter::create(&path).expect("create");
            for i in 0..1000 {
                w.record_write(&BlackboardWrite {
                    time: i as f64 * 0.01,
                    scope: "",
                    key: "deviation",
                    value: &Value::Float(0.001 * i as f64),
                })
                .expect("record");
            }
        }
        let text = std::fs::read_to_string(&path).expect("read back");
        assert_eq!(text.lines().count(), 1000);
    }

    /// A sink that fails after `ok` writes, as a full disk does.
    struct FailingSink {
        ok: usize,
        lines: usize,
    }

    impl Write for FailingSink {
        fn write(&mut self, buf: &[u8]) -> io::Result<usize> {
            if self.lines >= self.ok {
                return Err(io::Error::other("disk full"));
            }
            self.lines += 1;
            Ok(buf.len())
        }
        fn flush(&mut self) -> io::Result<()> {
            Ok(())
        }
    }

    #[test]
    fn as_an_observer_it_keeps_the_first_error_for_finish() {
        let sink = FailingSink { ok: 2, lines: 0 };
        let (mut observer, handle) = TraceWriter::new(sink, Path::new("full.jsonl")).shared();
        let boxed: &mut dyn Observer = &mut observer;
        for i in 0..5 {
            boxed.on_transition(&transition(i as f64 * 0.01, "n", Status::Success, None));
        }
        assert_eq!(handle.events(), 2);
        match handle.finish() {
            Err(TraceError::Io { path, source }) => {
                assert_eq!(path, Path::new("full.jsonl"));
                assert_eq!(source.to_string(), "disk full");
            }
            other => panic!("expected the disk-full error, got {other:?}"),
        }
    }

    #[test]
    fn a_flush_puts_every_event_so_far_on_disk() {
        let dir = crate::test_dir("trace_flush");
        let path = dir.join("trace.jsonl");
        let (mut observer, handle) = TraceWriter::create(&path).expect("create").shared();
        let on_disk = || {
            std::fs::read_to_string(&path)
                .expect("read back")
                .lines()
                .count()
        };
        observer.on_transition(&transition(0.01, "roll", Status::Running, None));
        assert_eq!(on_disk(), 0, "buffered until flushed");
        handle.flush();
        assert_eq!(on_disk(), 1);
        observer.on_transition(&transition(0.02, "roll", Status::Idle, None));
        handle.flush();
        handle.flush();
        assert_eq!(on_disk(), 2);
        assert_eq!(handle.finish().expect("finish"), 2);
    }

    #[test]
    fn a_failed_flush_is_kept_for_finish() {
        struct NoFlush;
        impl Write for NoFlush {
            fn write(&mut self, buf: &[u8]) -> io::Result<usize> {
                Ok(buf.len())
            }
            fn flush(&mut self) -> io::Result<()> {
                Err(io::Error::other("device gone"))
            }
        }
        let (_observer, handle) = TraceWriter::new(NoFlush, Path::new("gone.jsonl")).shared();
        handle.flush();
        match handle.finish() {
            Err(TraceError::Io { source, .. }) => assert_eq!(source.to_string(), "device gone"),
            other => panic!("expected the flush error, got {other:?}"),
        }
    }

    #[test]
    fn the_shared_halves_write_one_file() {
        let dir = crate::test_dir("trace_shared");
        let path = dir.join("trace.jsonl");
        let (observer, handle) = TraceWriter::create(&path).expect("create").shared();
        let mut observers: Vec<Box<dyn Observer>> = vec![Box::new(observer)];
        for o in observers.iter_mut() {
            o.on_transition(&transition(0.01, "roll", Status::Running, None));
            o.on_blackboard_write(&BlackboardWrite {
                time: 0.01,
                scope: "roll_stroke",
                key: "stroke",
                value: &Value::Int(1),
            });
        }
        assert_eq!(handle.finish().expect("finish"), 2);
        let text = std::fs::read_to_string(&path).expect("read back");
        assert_eq!(text.lines().count(), 2);
        assert!(text
            .lines()
            .nth(1)
            .is_some_and(|l| l.contains("\"scope\":\"roll_stroke\"")));
    }
}
