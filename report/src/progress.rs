//! The progress line `sous run` prints while a mission runs: simulation time, the values the
//! tree's `report.progress` names (events counted, a deviation) and the active node,
//! throttled on simulation time (never the wall clock) so the same run prints the same lines.

use super::format::fixed;

/// What the progress line shows.
#[derive(Clone, Debug, PartialEq)]
pub struct Progress<'a> {
    /// Simulation time, s.
    pub t: f64,
    /// Labelled values, already formatted (`—` when not measured yet).
    pub items: Vec<(String, String)>,
    /// Id of the active leaf node.
    pub node: &'a str,
}

impl Progress<'_> {
    /// `t   12.34 s │ strokes   4 │ deviation  3.12 % │ roll_forward`, fixed widths so
    /// successive lines line up.
    pub fn line(&self) -> String {
        let mut line = format!("t {:>8} s", fixed(self.t, 2));
        for (label, value) in &self.items {
            line.push_str(&format!(" │ {label} {value:>3}"));
        }
        line.push_str(&format!(" │ {}", self.node));
        line
    }

    /// A count, right-aligned in 3 characters.
    pub fn count(n: usize) -> String {
        format!("{n:>3}")
    }

    /// A value shown as `unit` (`percent`, `mm`, `n`, `s`, `number`), 8 characters wide;
    /// `—` when there is none yet.
    pub fn value(x: Option<f64>, unit: &str) -> String {
        let Some(x) = x else {
            return format!("{:>8}", "—");
        };
        match unit {
            "percent" => format!("{:>6} %", fixed(x * 100.0, 2)),
            "mm" => format!("{:>5} mm", fixed(x * 1000.0, 2)),
            "n" => format!("{:>6} N", fixed(x, 1)),
            "s" => format!("{:>6} s", fixed(x, 2)),
            _ => format!("{:>8}", fixed(x, 3)),
        }
    }
}

/// Says when the next progress line is due: every `period_s` of simulation time.
#[derive(Clone, Debug, PartialEq)]
pub struct ProgressThrottle {
    period_s: f64,
    next_t: f64,
}

impl ProgressThrottle {
    /// The first line is due after one period (a run shorter than that stays quiet).
    /// `period_s` must be positive; anything else makes every call due.
    pub fn new(period_s: f64) -> Self {
        let period_s = if period_s > 0.0 { period_s } else { 0.0 };
        ProgressThrottle {
            period_s,
            next_t: period_s,
        }
    }

    /// Whether a line is due at simulation time `t`; if so the next one is due a period
    /// later (skipping periods the run jumped over).
    pub fn due(&mut self, t: f64) -> bool {
        if t < self.next_t {
            return false;
        }
        self.next_t = if self.period_s > 0.0 {
            ((t / self.period_s).floor() + 1.0) * self.period_s
        } else {
            t
        };
        true
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn line_has_fixed_width_fields() {
        let p = Progress {
            t: 12.345,
            items: vec![
                ("strokes".into(), Progress::count(4)),
                ("deviation".into(), Progress::value(Some(0.0314), "percent")),
            ],
            node: "roll_forward",
        };
        assert_eq!(
            p.line(),
            "t    12.35 s │ strokes   4 │ deviation   3.14 % │ roll_forward"
        );
        let q = Progress {
            t: 0.0,
            items: vec![
                ("strokes".into(), Progress::count(0)),
                ("deviation".into(), Progress::value(None, "percent")),
            ],
            node: "approach",
        };
        assert_eq!(
            q.line(),
            "t     0.00 s │ strokes   0 │ deviation        — │ approach"
        );
        assert_eq!(q.line().chars().count(), p.line().chars().count() - 4);
        assert_eq!(Progress::value(Some(0.0105), "mm"), "10.50 mm");
    }

    #[test]
    fn throttle_fires_once_a_period_of_simulation_time() {
        let mut th = ProgressThrottle::new(0.5);
        let fired: Vec<f64> = (0..=200)
            .map(|i| i as f64 * 0.01)
            .filter(|t| th.due(*t))
            .collect();
        // Quiet for the first period, then once a period.
        assert_eq!(fired.len(), 4);
        assert!((fired[0] - 0.5).abs() < 1e-9 && (fired[3] - 2.0).abs() < 1e-9);
        // A jump over several periods gives one line, then the rhythm resumes.
        assert!(th.due(7.3));
        assert!(!th.due(7.4));
        assert!(th.due(7.5));
    }
}
