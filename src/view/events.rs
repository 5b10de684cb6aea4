//! The event stream of a run (server-sent events): what `trace.jsonl`, `telemetry.csv` and
//! `frames/` hold, then what is appended to them, until `report.json` appears. A finished run
//! and a live one are one stream; only the wait between batches differs. The stream only reads
//! the run's files, so a viewer can never change what the run does.

use std::fs::File;
use std::io::{self, Read, Seek, SeekFrom, Write};
use std::path::Path;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

use sous_report::{FRAMES, REPORT, TELEMETRY, TRACE};

/// How often the files are looked at again when nothing was new.
const POLL: Duration = Duration::from_millis(150);
/// At most this much of a file goes into one message, so that the page stays responsive
/// while it catches up with a long run.
const BATCH_BYTES: u64 = 512 * 1024;
/// A comment line this often tells a closed page from a quiet run (the write fails).
const KEEP_ALIVE: Duration = Duration::from_secs(10);

/// Where a stream starts in each file: byte offsets, as the stream's `id:` fields give them
/// (`trace,telemetry`), so that a reconnecting page resumes where it was.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Offsets {
    /// Bytes of `trace.jsonl` already sent.
    pub trace: u64,
    /// Bytes of `telemetry.csv` already sent.
    pub telemetry: u64,
}

impl Offsets {
    /// Parses a `Last-Event-ID` (`"123,456"`); anything else starts from the beginning.
    pub fn parse(id: &str) -> Offsets {
        let mut parts = id.split(',').map(|p| p.trim().parse::<u64>());
        match (parts.next(), parts.next(), parts.next()) {
            (Some(Ok(trace)), Some(Ok(telemetry)), None) => Offsets { trace, telemetry },
            _ => Offsets::default(),
        }
    }
}

/// Writes the HTTP response head and then the stream to `out` until the run's report exists
/// and everything before it was sent, `stop` is set, or the page goes away (an I/O error).
pub fn stream(
    root: &Path,
    out: &mut dyn Write,
    from: Offsets,
    stop: &AtomicBool,
) -> io::Result<()> {
    out.write_all(
        b"HTTP/1.1 200 OK\r\nContent-Type: text/event-stream\r\nCache-Control: no-store\r\n\
          Transfer-Encoding: chunked\r\nConnection: close\r\n\r\n",
    )?;
    let mut at = from;
    let mut frames_sent = 0usize;
    let mut last_write = Instant::now();
    chunk(out, b"retry: 1000\n\n")?;
    loop {
        // Looked at first: everything the run wrote before its report is then on disk.
        let finished = root.join(REPORT).is_file();
        let mut sent = false;
        loop {
            let (trace, telemetry) = (
                new_lines(&root.join(TRACE), &mut at.trace)?,
                new_lines(&root.join(TELEMETRY), &mut at.telemetry)?,
            );
            if trace.is_empty() && telemetry.is_empty() {
                break;
            }
            let id = format!("{},{}", at.trace, at.telemetry);
            for (event, lines) in [("trace", trace), ("telemetry", telemetry)] {
                if !lines.is_empty() {
                    chunk(out, &message(event, Some(&id), &lines))?;
                }
            }
            sent = true;
        }
        let frames = frame_names(&root.join(FRAMES));
        if frames.len() > frames_sent {
            chunk(
                out,
                &message("frames", None, frames[frames_sent..].join("\n").as_bytes()),
            )?;
            frames_sent = frames.len();
            sent = true;
        }
        if finished {
            // One `data:` line per line of the file: the page gets the report's exact text.
            let report = std::fs::read_to_string(root.join(REPORT)).unwrap_or_default();
            chunk(out, &message("end", None, report.trim_end().as_bytes()))?;
            break;
        }
        if stop.load(Ordering::Relaxed) {
            break;
        }
        if sent {
            last_write = Instant::now();
        } else {
            if last_write.elapsed() >= KEEP_ALIVE {
                chunk(out, b": alive\n\n")?;
                last_write = Instant::now();
            }
            std::thread::sleep(POLL);
        }
    }
    out.write_all(b"0\r\n\r\n")?;
    out.flush()
}

/// The complete lines appended to `path` since `offset` (at most [`BATCH_BYTES`]), advancing
/// it past them; a line still being written waits for its newline.
fn new_lines(path: &Path, offset: &mut u64) -> io::Result<Vec<u8>> {
    let Ok(mut file) = File::open(path) else {
        return Ok(Vec::new());
    };
    let len = file.metadata()?.len();
    if len <= *offset {
        return Ok(Vec::new());
    }
    file.seek(SeekFrom::Start(*offset))?;
    let mut buf = Vec::new();
    file.take(BATCH_BYTES.min(len - *offset))
        .read_to_end(&mut buf)?;
    let Some(end) = buf.iter().rposition(|&b| b == b'\n') else {
        return Ok(Vec::new());
    };
    buf.truncate(end);
    *offset += end as u64 + 1;
    Ok(buf)
}

/// PNG names in `dir`, sorted (the frame writer's names sort by time).
fn frame_names(dir: &Path) -> Vec<String> {
    let mut names: Vec<String> = std::fs::read_dir(dir)
        .into_iter()
        .flatten()
        .flatten()
        .filter_map(|e| e.file_name().into_string().ok())
        .filter(|n| n.ends_with(".png"))
        .collect();
    names.sort();
    names
}

/// One server-sent event: each line of `lines` a `data:` field.
fn message(event: &str, id: Option<&str>, lines: &[u8]) -> Vec<u8> {
    let mut m = Vec::with_capacity(lines.len() + 64);
    m.extend_from_slice(format!("event: {event}\n").as_bytes());
    if let Some(id) = id {
        m.extend_from_slice(format!("id: {id}\n").as_bytes());
    }
    for line in lines.split(|&b| b == b'\n') {
        m.extend_from_slice(b"data: ");
        m.extend_from_slice(line.strip_suffix(b"\r").unwrap_or(line));
        m.push(b'\n');
    }
    m.push(b'\n');
    m
}

/// One chunk of the chunked transfer encoding, sent at once.
fn chunk(out: &mut dyn Write, bytes: &[u8]) -> io::Result<()> {
    write!(out, "{:x}\r\n", bytes.len())?;
    out.write_all(bytes)?;
    out.write_all(b"\r\n")?;
    out.flush()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_stream_sends_complete_lines_then_ends_with_the_report() {
        let dir = std::env::temp_dir().join(format!("sous-view-events-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(dir.join(FRAMES)).expect("dir");
        std::fs::write(dir.join(TRACE), "{\"a\":1}\n{\"b\":2}\n{\"c\"").expect("write");
        std::fs::write(dir.join(TELEMETRY), "t_s,x\n0.0,1\n").expect("write");
        std::fs::write(dir.join(FRAMES).join("000010_n_raw.png"), "").expect("write");
        std::fs::write(dir.join(REPORT), "{\n  \"status\": \"success\"\n}\n").expect("write");
        let mut out = Vec::new();
        stream(&dir, &mut out, Offsets::default(), &AtomicBool::new(false)).expect("stream");
        let text = String::from_utf8(out).expect("utf8");
        let (head, body) = text.split_once("\r\n\r\n").expect("head");
        assert!(head.contains("text/event-stream"));
        // The half-written third line is not sent.
        assert!(body.contains("event: trace\nid: 16,12\ndata: {\"a\":1}\ndata: {\"b\":2}\n\n"));
        assert!(body.contains("event: telemetry\nid: 16,12\ndata: t_s,x\ndata: 0.0,1\n\n"));
        assert!(body.contains("event: frames\ndata: 000010_n_raw.png\n\n"));
        assert!(body.contains("event: end\ndata: {\ndata:   \"status\": \"success\"\ndata: }\n\n"));
        assert!(body.ends_with("0\r\n\r\n"));
        // A page that reconnects with the last id gets nothing twice.
        let mut again = Vec::new();
        stream(
            &dir,
            &mut again,
            Offsets::parse("16,12"),
            &AtomicBool::new(false),
        )
        .expect("stream");
        let again = String::from_utf8(again).expect("utf8");
        assert!(!again.contains("event: trace") && !again.contains("event: telemetry"));
        assert_eq!(Offsets::parse("junk"), Offsets::default());
        std::fs::remove_dir_all(&dir).ok();
    }
}
