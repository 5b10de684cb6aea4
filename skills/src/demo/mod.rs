//! One-shot demonstrations: the CSV format (`t,x,y,z,qw,qx,qy,qz,fx,fy,fz,tx,ty,tz`, SI units,
//! world frame: time s, TCP position m, unit quaternion, wrench the environment exerts on the
//! tool in N and N·m), a reader with file:line errors, a writer, and the scripted recorder.

pub mod record;
pub mod script;
pub mod table;

pub use record::{record, RecordError};
pub use script::{DemoScript, ScriptedMotion, Segment, SkillDemo};
pub use table::{Table, TableError};

use std::path::Path;

use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3, Vector6};

use crate::dmp::model::quaternion;

/// The columns of a demonstration file, in order.
pub const DEMO_COLUMNS: [&str; 14] = [
    "t", "x", "y", "z", "qw", "qx", "qy", "qz", "fx", "fy", "fz", "tx", "ty", "tz",
];

/// Relative spread of the sample period a demonstration may have (timestamps jitter a little
/// on a real robot; more than this means dropped samples, which would distort the fit).
const PERIOD_TOLERANCE: f64 = 0.05;

/// A demonstration: measured TCP pose and wrench at a uniform rate.
#[derive(Clone, Debug, PartialEq)]
pub struct Demonstration {
    table: Table,
}

impl Demonstration {
    /// An empty demonstration to record into.
    pub fn new() -> Self {
        Demonstration {
            table: Table::new(
                DEMO_COLUMNS.iter().map(|s| s.to_string()).collect(),
                "<recording>",
            ),
        }
    }

    /// Appends one sample. Frames: world; `wrench` is what the environment exerts on the tool.
    pub fn push(&mut self, time: f64, pose: &Isometry3<f64>, wrench: &Vector6<f64>) {
        let p = pose.translation.vector;
        let q = pose.rotation;
        self.table.push_row(&[
            time, p.x, p.y, p.z, q.w, q.i, q.j, q.k, wrench[0], wrench[1], wrench[2], wrench[3],
            wrench[4], wrench[5],
        ]);
    }

    /// Reads and checks a demonstration file.
    pub fn read(path: &Path) -> Result<Demonstration, TableError> {
        Demonstration::from_table(Table::read(path)?)
    }

    /// Parses a demonstration from CSV text; `source` names it in errors.
    pub fn parse(text: &str, source: &str) -> Result<Demonstration, TableError> {
        Demonstration::from_table(Table::parse(text, source)?)
    }

    /// Checks that `table` has every demonstration column, increasing uniform timestamps and
    /// non-degenerate quaternions.
    pub fn from_table(table: Table) -> Result<Demonstration, TableError> {
        for name in DEMO_COLUMNS {
            table.require(name)?;
        }
        let t = table.require("t")?;
        if t.len() < 4 {
            return Err(table.error_at(
                None,
                "t",
                format!("needs at least 4 samples, has {}", t.len()),
            ));
        }
        let mut steps: Vec<f64> = t.windows(2).map(|w| w[1] - w[0]).collect();
        if let Some(k) = steps.iter().position(|dt| dt.is_nan() || *dt <= 0.0) {
            return Err(table.error_at(Some(k + 1), "t", "time must increase".into()));
        }
        steps.sort_by(f64::total_cmp);
        let period = steps[steps.len() / 2];
        for k in 1..t.len() {
            let dt = t[k] - t[k - 1];
            if (dt - period).abs() > PERIOD_TOLERANCE * period {
                return Err(table.error_at(
                    Some(k),
                    "t",
                    format!(
                        "sampling is not uniform: step {dt:.6} s here, {period:.6} s typically \
                         (resample the demonstration at a constant rate)"
                    ),
                ));
            }
        }
        let qs: Vec<&[f64]> = ["qw", "qx", "qy", "qz"]
            .iter()
            .map(|c| table.require(c))
            .collect::<Result<_, _>>()?;
        for k in 0..t.len() {
            let norm = qs.iter().map(|c| c[k] * c[k]).sum::<f64>().sqrt();
            if (norm - 1.0).abs() > 1e-3 {
                return Err(table.error_at(
                    Some(k),
                    "qw",
                    format!("quaternion norm is {norm:.6}, expected 1"),
                ));
            }
        }
        Ok(Demonstration { table })
    }

    /// The underlying columns ([`DEMO_COLUMNS`], in that order).
    pub fn table(&self) -> &Table {
        &self.table
    }

    /// Writes the demonstration as CSV.
    pub fn write(&self, path: &Path) -> Result<(), TableError> {
        self.table.write(path)
    }

    /// Number of samples (rows).
    pub fn len(&self) -> usize {
        self.table.rows()
    }

    /// True when it holds no sample.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The mean sample period, s.
    pub fn sample_period(&self) -> f64 {
        let t = self.column("t");
        if t.len() < 2 {
            return 0.0;
        }
        (t[t.len() - 1] - t[0]) / (t.len() - 1) as f64
    }

    /// A demonstration column by name (one of [`DEMO_COLUMNS`]); empty for any other name.
    pub fn column(&self, name: &str) -> &[f64] {
        self.table.column(name).unwrap_or(&[])
    }

    /// Last timestamp minus first, s (0 when empty).
    pub fn duration(&self) -> f64 {
        let t = self.column("t");
        match (t.first(), t.last()) {
            (Some(a), Some(b)) => b - a,
            _ => 0.0,
        }
    }

    /// TCP position of sample `k`, world frame, m. Panics when `k` is out of range.
    pub fn position(&self, k: usize) -> Vector3<f64> {
        Vector3::new(
            self.column("x")[k],
            self.column("y")[k],
            self.column("z")[k],
        )
    }

    /// TCP orientation of sample `k` (world frame), normalised. Panics when `k` is out of range.
    pub fn orientation(&self, k: usize) -> UnitQuaternion<f64> {
        quaternion([
            self.column("qw")[k],
            self.column("qx")[k],
            self.column("qy")[k],
            self.column("qz")[k],
        ])
    }

    /// TCP orientation of every sample, in order.
    pub fn orientations(&self) -> Vec<UnitQuaternion<f64>> {
        (0..self.len()).map(|k| self.orientation(k)).collect()
    }

    /// TCP pose of sample `k`, world frame (m). Panics when `k` is out of range.
    pub fn pose(&self, k: usize) -> Isometry3<f64> {
        Isometry3::from_parts(Translation3::from(self.position(k)), self.orientation(k))
    }
}

impl Default for Demonstration {
    fn default() -> Self {
        Demonstration::new()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn header() -> String {
        DEMO_COLUMNS.join(",")
    }

    #[test]
    fn round_trips_through_csv() {
        let mut demo = Demonstration::new();
        for k in 0..10 {
            let pose = Isometry3::translation(0.1 * k as f64, 0.0, 0.3);
            demo.push(
                k as f64 * 1e-3,
                &pose,
                &Vector6::new(0.0, 0.0, 1.5, 0.0, 0.0, 0.0),
            );
        }
        let dir = std::env::temp_dir().join(format!("sous-demo-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("demo.csv");
        demo.write(&path).unwrap();
        let back = Demonstration::read(&path).unwrap();
        assert_eq!(back.len(), 10);
        assert_eq!(back.column("x"), demo.column("x"));
        assert!((back.sample_period() - 1e-3).abs() < 1e-12);
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn a_missing_column_is_named() {
        let text = "t,x,y,z\n0,0,0,0\n";
        let err = Demonstration::parse(text, "d.csv").unwrap_err().to_string();
        assert!(err.contains("d.csv") && err.contains("`qw`"), "{err}");
    }

    #[test]
    fn a_bad_number_gives_file_line_and_column() {
        let mut text = header() + "\n";
        for k in 0..5 {
            let x = if k == 3 {
                "abc".to_string()
            } else {
                "0".to_string()
            };
            text += &format!("{},{x},0,0,1,0,0,0,0,0,0,0,0,0\n", k as f64 * 1e-3);
        }
        let err = Demonstration::parse(&text, "d.csv")
            .unwrap_err()
            .to_string();
        assert!(err.starts_with("d.csv:5:"), "{err}");
        assert!(err.contains("`x`") && err.contains("abc"), "{err}");
    }

    #[test]
    fn non_uniform_sampling_and_bad_quaternions_are_rejected() {
        let mut text = header() + "\n";
        for t in [0.0, 0.001, 0.002, 0.005, 0.006] {
            text += &format!("{t},0,0,0,1,0,0,0,0,0,0,0,0,0\n");
        }
        let err = Demonstration::parse(&text, "d.csv")
            .unwrap_err()
            .to_string();
        assert!(
            err.contains("not uniform") && err.starts_with("d.csv:5:"),
            "{err}"
        );
        let mut text = header() + "\n";
        for k in 0..5 {
            text += &format!("{},0,0,0,2,0,0,0,0,0,0,0,0,0\n", k as f64 * 1e-3);
        }
        let err = Demonstration::parse(&text, "d.csv")
            .unwrap_err()
            .to_string();
        assert!(err.contains("quaternion norm"), "{err}");
    }
}
