//! Telemetry at the tick rate (100 Hz by default): TCP pose, setpoint, wrench and the active
//! node, streamed to a CSV file with a fixed header and fixed float formatting so that the
//! same run writes the same bytes.

use std::fs::File;
use std::io::{self, BufWriter, Write};
use std::path::{Path, PathBuf};

use sous_engine::Pose;
use sous_skills::RobotState;

use super::format::fixed;

/// Work the tool did on the world, J: Σ −f·Δp over samples of (the force the world exerts on
/// the tool, N; the tool's position, m), in time order; the tool exerts the opposite force,
/// held over each step (seed 002's energy ∫F·v dt, to the sampling's accuracy).
pub fn tool_work(samples: impl IntoIterator<Item = ([f64; 3], [f64; 3])>) -> f64 {
    let mut samples = samples.into_iter();
    let Some(mut previous) = samples.next() else {
        return 0.0;
    };
    samples
        .map(|next| {
            let ((f, p0), p1) = (previous, next.1);
            previous = next;
            (0..3).map(|i| -f[i] * (p1[i] - p0[i])).sum::<f64>()
        })
        .sum()
}

/// Decimals written for every float column: micrometres, micro-newtons, microseconds.
const DECIMALS: usize = 6;

/// The fixed columns, in order; extra channels follow `node`. Units are in the names.
pub const FIXED_COLUMNS: [&str; 18] = [
    "t_s", "tcp_x_m", "tcp_y_m", "tcp_z_m", "tcp_qw", "tcp_qx", "tcp_qy", "tcp_qz", "sp_x_m",
    "sp_y_m", "sp_z_m", "fx_n", "fy_n", "fz_n", "tx_nm", "ty_nm", "tz_nm", "node",
];

/// One telemetry row. Frames: world. The wrench is the one the environment exerts on the tool
/// at the TCP (`RobotState::wrench`), N and N·m.
#[derive(Clone, Debug, PartialEq)]
pub struct TelemetrySample {
    /// Simulation time, s.
    pub t: f64,
    /// Measured TCP pose: position in metres, orientation as a unit quaternion `[w, x, y, z]`.
    pub tcp: Pose,
    /// Commanded TCP position of the running motion generator, m.
    pub setpoint: [f64; 3],
    /// `[fx, fy, fz, tx, ty, tz]`, N and N·m.
    pub wrench: [f64; 6],
    /// Id of the active leaf node (its name, else its path); empty when none runs.
    pub node: String,
    /// Values of the extra channels, in the order they were declared to the writer.
    pub extra: Vec<f64>,
}

impl TelemetrySample {
    /// A sample of the robot's measured `state` (its time, TCP pose and F/T wrench), with the
    /// commanded TCP position `setpoint` (m, world), the active node and extra channels.
    pub fn from_robot_state(
        state: &RobotState,
        setpoint: [f64; 3],
        node: &str,
        extra: Vec<f64>,
    ) -> Self {
        let p = state.tcp.translation.vector;
        let q = state.tcp.rotation;
        let w = state.wrench;
        TelemetrySample {
            t: state.time,
            tcp: Pose {
                position: [p.x, p.y, p.z],
                orientation: [q.w, q.i, q.j, q.k],
            },
            setpoint,
            wrench: [w[0], w[1], w[2], w[3], w[4], w[5]],
            node: node.to_string(),
            extra,
        }
    }

    /// Magnitude of the contact force, N.
    pub fn force_norm(&self) -> f64 {
        let [fx, fy, fz, ..] = self.wrench;
        (fx * fx + fy * fy + fz * fz).sqrt()
    }
}

/// Why telemetry could not be written.
#[derive(Debug, thiserror::Error)]
pub enum TelemetryError {
    /// Writing `telemetry.csv` failed.
    #[error("cannot write telemetry to {path}: {source}")]
    Io {
        /// The CSV file.
        path: PathBuf,
        /// What the system said.
        #[source]
        source: io::Error,
    },
    /// An extra channel whose name would break the header.
    #[error("telemetry channel name {name:?} is not usable: {why}")]
    BadChannel {
        /// The channel asked for.
        name: String,
        /// What is wrong with it.
        why: &'static str,
    },
    /// A sample with another number of extra values than the header has channels.
    #[error(
        "telemetry sample at t = {t} s has {found} extra values, the header declares {expected}"
    )]
    ExtraMismatch {
        /// Simulation time of the sample, s.
        t: f64,
        /// Channels in the header.
        expected: usize,
        /// Extra values in the sample.
        found: usize,
    },
    /// A sample not later than the one before it.
    #[error("telemetry sample time {t} s is not after the previous one ({previous} s)")]
    TimeNotIncreasing {
        /// Simulation time of the sample, s.
        t: f64,
        /// Simulation time of the previous sample, s.
        previous: f64,
    },
}

/// What a finished telemetry stream recorded.
#[derive(Clone, Debug, PartialEq)]
pub struct TelemetryRecord {
    /// The CSV file.
    pub path: PathBuf,
    /// Data rows written (the header not counted).
    pub rows: u64,
    /// Largest contact force magnitude over the recorded samples, N (0 without samples). It
    /// sees the tick rate only: peaks between two samples are the safety layer's business.
    pub max_force_n: f64,
    /// The samples themselves when the writer was asked to keep them (for plots), else empty.
    pub samples: Vec<TelemetrySample>,
}

/// Streams telemetry rows as CSV. Buffered; the buffer is flushed by [`finish`] and, when a
/// run ends early on an error, on drop, so that a failed run keeps every row it wrote.
///
/// [`finish`]: TelemetryWriter::finish
pub struct TelemetryWriter<W: Write = BufWriter<File>> {
    out: W,
    path: PathBuf,
    channels: usize,
    rows: u64,
    previous_t: Option<f64>,
    max_force_n: f64,
    history: Option<Vec<TelemetrySample>>,
}

impl TelemetryWriter {
    /// Creates (truncates) `path` and writes the header, with `channels` after the fixed
    /// columns.
    pub fn create(path: &Path, channels: &[&str]) -> Result<Self, TelemetryError> {
        let io_err = |source| TelemetryError::Io {
            path: path.to_path_buf(),
            source,
        };
        let file = File::create(path).map_err(io_err)?;
        TelemetryWriter::new(BufWriter::new(file), path, channels)
    }
}

impl<W: Write> TelemetryWriter<W> {
    /// Writes the header to `out`; `path` names the destination in messages.
    pub fn new(mut out: W, path: &Path, channels: &[&str]) -> Result<Self, TelemetryError> {
        for (i, name) in channels.iter().enumerate() {
            let why = if name.is_empty() {
                Some("it is empty")
            } else if name.contains([',', '"', '\n', '\r']) {
                Some("it contains a comma, quote or line break")
            } else if FIXED_COLUMNS.contains(name) {
                Some("a fixed column has that name")
            } else if channels[..i].contains(name) {
                Some("it is declared twice")
            } else {
                None
            };
            if let Some(why) = why {
                return Err(TelemetryError::BadChannel {
                    name: name.to_string(),
                    why,
                });
            }
        }
        let header: Vec<&str> = FIXED_COLUMNS.iter().chain(channels).copied().collect();
        writeln!(out, "{}", header.join(",")).map_err(|source| TelemetryError::Io {
            path: path.to_path_buf(),
            source,
        })?;
        Ok(TelemetryWriter {
            out,
            path: path.to_path_buf(),
            channels: channels.len(),
            rows: 0,
            previous_t: None,
            max_force_n: 0.0,
            history: None,
        })
    }

    /// Keeps a copy of every sample written, returned by [`TelemetryWriter::finish`] for plots.
    #[must_use]
    pub fn keep_samples(mut self) -> Self {
        self.history = Some(Vec::new());
        self
    }

    /// Appends one row. Times must increase strictly: two rows at one instant mean the caller
    /// sampled twice in a tick.
    pub fn write(&mut self, sample: &TelemetrySample) -> Result<(), TelemetryError> {
        if sample.extra.len() != self.channels {
            return Err(TelemetryError::ExtraMismatch {
                t: sample.t,
                expected: self.channels,
                found: sample.extra.len(),
            });
        }
        if let Some(previous) = self.previous_t {
            // A NaN time is refused too: it compares as unordered.
            if sample.t.partial_cmp(&previous) != Some(std::cmp::Ordering::Greater) {
                return Err(TelemetryError::TimeNotIncreasing {
                    t: sample.t,
                    previous,
                });
            }
        }
        let mut line = String::with_capacity(256);
        let floats = std::iter::once(sample.t)
            .chain(sample.tcp.position)
            .chain(sample.tcp.orientation)
            .chain(sample.setpoint)
            .chain(sample.wrench);
        for x in floats {
            line.push_str(&fixed(x, DECIMALS));
            line.push(',');
        }
        push_csv_field(&mut line, &sample.node);
        for x in &sample.extra {
            line.push(',');
            line.push_str(&fixed(*x, DECIMALS));
        }
        line.push('\n');
        self.out
            .write_all(line.as_bytes())
            .map_err(|source| TelemetryError::Io {
                path: self.path.clone(),
                source,
            })?;
        self.rows += 1;
        self.previous_t = Some(sample.t);
        let force = sample.force_norm();
        if force > self.max_force_n {
            self.max_force_n = force;
        }
        if let Some(history) = &mut self.history {
            history.push(sample.clone());
        }
        Ok(())
    }

    /// Rows written so far.
    pub fn rows(&self) -> u64 {
        self.rows
    }

    /// Flushes the stream and returns what it recorded.
    pub fn finish(mut self) -> Result<TelemetryRecord, TelemetryError> {
        self.out.flush().map_err(|source| TelemetryError::Io {
            path: self.path.clone(),
            source,
        })?;
        Ok(TelemetryRecord {
            path: std::mem::take(&mut self.path),
            rows: self.rows,
            max_force_n: self.max_force_n,
            samples: self.history.take().unwrap_or_default(),
        })
    }
}

impl<W: Write> Drop for TelemetryWriter<W> {
    /// A run that ends on an error drops its writers without `finish`: keep the rows.
    fn drop(&mut self) {
        let _ = self.out.flush();
    }
}

/// Appends `field` to a CSV line, quoted (RFC 4180) when it holds a comma, quote or line break.
pub(crate) fn push_csv_field(line: &mut String, field: &str) {
    if field.contains([',', '"', '\n', '\r']) {
        line.push('"');
        line.push_str(&field.replace('"', "\"\""));
        line.push('"');
    } else {
        line.push_str(field);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample(t: f64, fz: f64, node: &str) -> TelemetrySample {
        TelemetrySample {
            t,
            tcp: Pose {
                position: [0.4, -0.0000001, 0.1234567],
                orientation: [0.0, 1.0, 0.0, 0.0],
            },
            setpoint: [0.4, 0.0, 0.12],
            wrench: [3.0, 0.0, fz, 0.0, 0.01, 0.0],
            node: node.to_string(),
            extra: vec![0.5],
        }
    }

    #[test]
    fn rows_have_the_fixed_header_and_formatting() {
        let mut buf = Vec::new();
        {
            let mut w = TelemetryWriter::new(&mut buf, Path::new("mem.csv"), &["deviation"])
                .expect("header");
            w.write(&sample(0.01, 4.0, "roll_forward")).expect("row");
            w.write(&sample(0.02, -4.0, "tree/sequence[1],roll"))
                .expect("row");
            let rec = w.finish().expect("finish");
            assert_eq!(rec.rows, 2);
            assert!((rec.max_force_n - 5.0).abs() < 1e-12);
            assert!(rec.samples.is_empty());
        }
        let text = String::from_utf8(buf).expect("utf8");
        let lines: Vec<&str> = text.lines().collect();
        assert_eq!(lines.len(), 3);
        assert_eq!(lines[0].split(',').count(), FIXED_COLUMNS.len() + 1);
        assert!(lines[0].ends_with(",node,deviation"));
        assert_eq!(
            lines[1],
            "0.010000,0.400000,0.000000,0.123457,0.000000,1.000000,0.000000,0.000000,\
             0.400000,0.000000,0.120000,3.000000,0.000000,4.000000,0.000000,0.010000,\
             0.000000,roll_forward,0.500000"
        );
        assert!(lines[2].contains(",\"tree/sequence[1],roll\",0.500000"));
    }

    #[test]
    fn bad_samples_and_channels_are_refused() {
        let mut buf = Vec::new();
        let mut w = TelemetryWriter::new(&mut buf, Path::new("mem.csv"), &["a"]).expect("header");
        w.write(&sample(0.01, 0.0, "n")).expect("row");
        let late = w.write(&sample(0.01, 0.0, "n"));
        assert!(matches!(
            late,
            Err(TelemetryError::TimeNotIncreasing { .. })
        ));
        let mut short = sample(0.02, 0.0, "n");
        short.extra.clear();
        assert!(matches!(
            w.write(&short),
            Err(TelemetryError::ExtraMismatch {
                expected: 1,
                found: 0,
                ..
            })
        ));
        assert_eq!(w.rows(), 1);
        for bad in [&["t_s"][..], &["x", "x"], &["a,b"], &[""]] {
            let r = TelemetryWriter::new(Vec::new(), Path::new("mem.csv"), bad);
            assert!(
                matches!(r, Err(TelemetryError::BadChannel { .. })),
                "{bad:?}"
            );
        }
    }

    #[test]
    fn a_run_that_fails_keeps_every_row_written() {
        let dir = crate::test_dir("telemetry_drop");
        let path = dir.join("telemetry.csv");
        let run = |path: &Path| -> Result<(), TelemetryError> {
            let mut w = TelemetryWriter::create(path, &[])?;
            for i in 1..=500 {
                let mut s = sample(i as f64 * 0.01, 1.0, "roll");
                s.extra.clear();
                w.write(&s)?;
            }
            let mut bad = sample(6.0, 1.0, "roll");
            bad.extra.clear();
            bad.t = 1.0;
            w.write(&bad)
        };
        assert!(run(&path).is_err());
        let text = std::fs::read_to_string(&path).expect("read back");
        assert_eq!(text.lines().count(), 501);
        assert!(text
            .lines()
            .last()
            .is_some_and(|l| l.starts_with("5.000000,")));
    }

    #[test]
    fn a_robot_state_becomes_a_sample_with_w_first_quaternion() {
        use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3, Vector6};
        let rotation = UnitQuaternion::from_axis_angle(&Vector3::x_axis(), std::f64::consts::PI);
        let state = RobotState {
            time: 1.5,
            q: sous_skills::JointVector::zeros(),
            dq: sous_skills::JointVector::zeros(),
            tcp: Isometry3::from_parts(Translation3::new(0.45, 0.02, 0.1), rotation),
            tcp_twist: Vector6::zeros(),
            wrench: Vector6::new(1.0, 2.0, 3.0, 0.1, 0.2, 0.3),
        };
        let s = TelemetrySample::from_robot_state(&state, [0.45, 0.02, 0.09], "roll", vec![]);
        assert_eq!(s.t, 1.5);
        assert_eq!(s.tcp.position, [0.45, 0.02, 0.1]);
        // A half turn about x: w = 0, x = 1 (up to rounding).
        assert!(s.tcp.orientation[0].abs() < 1e-12 && (s.tcp.orientation[1] - 1.0).abs() < 1e-12);
        assert_eq!(s.wrench, [1.0, 2.0, 3.0, 0.1, 0.2, 0.3]);
        assert!((s.force_norm() - 14f64.sqrt()).abs() < 1e-12);
    }

    #[test]
    fn kept_samples_come_back_on_finish() {
        let w = TelemetryWriter::new(Vec::new(), Path::new("mem.csv"), &["d"]).expect("header");
        let mut w = w.keep_samples();
        w.write(&sample(0.01, 2.0, "a")).expect("row");
        let rec = w.finish().expect("finish");
        assert_eq!(rec.samples, vec![sample(0.01, 2.0, "a")]);
    }
}
