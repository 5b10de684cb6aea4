//! Simulated sensors: a 6-axis force/torque sensor at the flange that sees the contact
//! wrench on the tool (tool weight and inertia already compensated, as a calibrated F/T
//! sensor reports), with Gaussian noise and a first-order low-pass, from a seeded RNG.

use rand::Rng;
use rand_chacha::ChaCha8Rng;

use crate::contact::Wrench;

/// Noise and filter of the F/T sensor.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FtSensorConfig {
    /// Standard deviation of white noise on each force axis, N.
    pub force_noise_std: f64,
    /// Standard deviation of white noise on each torque axis, N·m.
    pub torque_noise_std: f64,
    /// Cut-off of the first-order low-pass, Hz (0 = no filter).
    pub cutoff_hz: f64,
}

/// A 6-axis F/T sensor sampled once per control step.
#[derive(Clone, Debug)]
pub struct FtSensor {
    config: FtSensorConfig,
    rng: ChaCha8Rng,
    raw: Wrench,
    filtered: Wrench,
}

impl FtSensor {
    /// A sensor reading zero, drawing its noise from `rng`.
    pub fn new(config: FtSensorConfig, rng: ChaCha8Rng) -> Self {
        FtSensor {
            config,
            rng,
            raw: Wrench::zeros(),
            filtered: Wrench::zeros(),
        }
    }

    /// Standard normal sample (Box–Muller on the seeded stream: no extra dependency).
    fn gaussian(&mut self) -> f64 {
        let u1: f64 = self.rng.random_range(f64::MIN_POSITIVE..1.0);
        let u2: f64 = self.rng.random();
        (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos()
    }

    /// Samples the true contact wrench `truth` (world, at the TCP) after a step of `dt` s.
    pub fn sample(&mut self, truth: &Wrench, dt: f64) {
        let mut noisy = *truth;
        for i in 0..6 {
            let std = if i < 3 {
                self.config.force_noise_std
            } else {
                self.config.torque_noise_std
            };
            if std > 0.0 {
                noisy[i] += std * self.gaussian();
            }
        }
        self.raw = noisy;
        // Exact discretisation of τ ẏ = u − y over dt with τ = 1/(2π f_c).
        let alpha = if self.config.cutoff_hz > 0.0 {
            1.0 - (-std::f64::consts::TAU * self.config.cutoff_hz * dt).exp()
        } else {
            1.0
        };
        self.filtered += (noisy - self.filtered) * alpha;
    }

    /// The latest noisy sample before the filter (what the safety monitor watches).
    pub fn raw(&self) -> &Wrench {
        &self.raw
    }

    /// The filtered reading (`RobotState::wrench`).
    pub fn filtered(&self) -> &Wrench {
        &self.filtered
    }

    /// Starts the filter at `w` (e.g. at zero contact when the cell is built).
    pub fn reset(&mut self, w: Wrench) {
        self.raw = w;
        self.filtered = w;
    }
}

/// Standard deviation of a set of samples.
#[cfg(test)]
fn std_dev(xs: &[f64]) -> f64 {
    let n = xs.len() as f64;
    let mean = xs.iter().sum::<f64>() / n;
    (xs.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / n).sqrt()
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Vector6;
    use rand::SeedableRng;

    #[test]
    fn noise_has_the_configured_spread_and_the_filter_passes_dc() {
        let cfg = FtSensorConfig {
            force_noise_std: 0.2,
            torque_noise_std: 0.01,
            cutoff_hz: 0.0,
        };
        let mut s = FtSensor::new(cfg, ChaCha8Rng::seed_from_u64(1));
        let mut fx = Vec::new();
        for _ in 0..20_000 {
            s.sample(&Vector6::new(5.0, 0.0, 0.0, 0.0, 0.0, 0.0), 1e-3);
            fx.push(s.raw()[0]);
        }
        assert!((std_dev(&fx) - 0.2).abs() < 0.01, "{}", std_dev(&fx));

        let cfg = FtSensorConfig {
            cutoff_hz: 20.0,
            ..cfg
        };
        let mut s = FtSensor::new(cfg, ChaCha8Rng::seed_from_u64(1));
        let mut filtered = Vec::new();
        for k in 0..5_000 {
            s.sample(&Vector6::new(5.0, 0.0, 0.0, 0.0, 0.0, 0.0), 1e-3);
            if k >= 1000 {
                filtered.push(s.filtered()[0]);
            }
        }
        let mean = filtered.iter().sum::<f64>() / filtered.len() as f64;
        assert!((mean - 5.0).abs() < 0.02, "{mean}");
        // A 20 Hz first-order filter at 1 kHz passes σ·√(α/(2−α)) ≈ 0.35σ of white noise.
        assert!(std_dev(&filtered) < 0.2 * 0.45, "{}", std_dev(&filtered));
    }

    #[test]
    fn same_seed_same_readings() {
        let cfg = FtSensorConfig {
            force_noise_std: 0.1,
            torque_noise_std: 0.01,
            cutoff_hz: 30.0,
        };
        let mut a = FtSensor::new(cfg, ChaCha8Rng::seed_from_u64(9));
        let mut b = FtSensor::new(cfg, ChaCha8Rng::seed_from_u64(9));
        for _ in 0..100 {
            a.sample(&Vector6::zeros(), 1e-3);
            b.sample(&Vector6::zeros(), 1e-3);
        }
        assert_eq!(a.filtered(), b.filtered());
    }
}
