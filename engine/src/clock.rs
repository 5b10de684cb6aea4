//! A world that is only a simulation clock: for logic-only trees, examples and tests.

use crate::world::{World, WorldError};

/// Simulation time kept as whole nanoseconds, so that 100 ticks of 0.01 s are exactly 1 s
/// and time comparisons in `timeout`/`delay`/`wait` do not drift with float accumulation.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Clock {
    nanos: i64,
}

impl Clock {
    /// A clock at time 0.
    pub fn new() -> Self {
        Clock::default()
    }

    /// A clock already at `seconds`.
    pub fn at(seconds: f64) -> Self {
        Clock {
            nanos: (seconds * 1e9).round() as i64,
        }
    }
}

impl World for Clock {
    fn time(&self) -> f64 {
        self.nanos as f64 * 1e-9
    }

    fn advance(&mut self, dt: f64) -> Result<(), WorldError> {
        if !dt.is_finite() || dt < 0.0 {
            return Err(WorldError(format!(
                "cannot advance the clock by {dt} s: the step must be finite and not negative"
            )));
        }
        self.nanos = self.nanos.saturating_add((dt * 1e9).round() as i64);
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hundred_ticks_of_ten_ms_are_exactly_one_second() {
        let mut clock = Clock::new();
        for _ in 0..100 {
            clock.advance(0.01).unwrap();
        }
        assert_eq!(clock.time(), 1.0);
        assert!(clock.advance(-1.0).is_err());
        assert!(clock.advance(f64::NAN).is_err());
        assert_eq!(clock.time(), 1.0);
    }
}
