//! Gaussian basis functions of the phase that the forcing term is a weighted sum of, with the
//! centres spread over the demonstration's time (seed 000 §III-B2, eq. 6).

use serde::{Deserialize, Serialize};

use super::canonical::CanonicalSystem;
use super::DmpError;

/// How the widths `h_i` of the Gaussians `ψ_i(s) = exp(−h_i (s − c_i)²)` are chosen.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum WidthRule {
    /// `h_i = N / c_i` (seed 000): narrow early, wide late, for a fast late convergence.
    InverseCentre,
    /// `h_i = 1 / (c_{i+1} − c_i)²`: neighbouring kernels overlap evenly in time, which keeps
    /// the detail of motions that are still busy late in the phase (sawing strokes).
    Spacing,
}

/// Centres and widths of N Gaussian kernels in phase space.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Basis {
    /// Kernel centres `c_i` in phase (dimensionless): from 1 at the start down to `exp(−α_s)`
    /// at the end of the movement.
    pub centres: Vec<f64>,
    /// Kernel widths `h_i` (1/phase²), one per centre.
    pub widths: Vec<f64>,
}

impl Basis {
    /// `n` kernels whose centres are the phase at `n` evenly spaced instants of the movement
    /// (`t_i = i/(n−1) · τ`), with widths from `rule`.
    pub fn spread_over_time(
        n: usize,
        canonical: &CanonicalSystem,
        rule: WidthRule,
    ) -> Result<Basis, DmpError> {
        if n < 2 {
            return Err(DmpError::Invalid(format!(
                "a DMP needs at least 2 basis functions, got {n}"
            )));
        }
        let centres: Vec<f64> = (0..n)
            .map(|i| canonical.phase_at(i as f64 / (n - 1) as f64, 1.0))
            .collect();
        let widths = match rule {
            WidthRule::InverseCentre => centres.iter().map(|c| n as f64 / c).collect(),
            WidthRule::Spacing => {
                let mut w: Vec<f64> = centres
                    .windows(2)
                    .map(|p| 1.0 / (p[0] - p[1]).powi(2))
                    .collect();
                w.push(w[n - 2]);
                w
            }
        };
        Ok(Basis { centres, widths })
    }

    /// Number of kernels N.
    pub fn len(&self) -> usize {
        self.centres.len()
    }

    /// True when there are no kernels (never for a basis from [`Basis::spread_over_time`]).
    pub fn is_empty(&self) -> bool {
        self.centres.is_empty()
    }

    /// Writes the regression features `ψ_i(s)·s / Σψ` into `out` (length N); the forcing term
    /// is their dot product with the weights. Allocation-free (runs every control step).
    pub fn features(&self, s: f64, out: &mut [f64]) {
        let mut total = 0.0;
        for ((o, c), h) in out.iter_mut().zip(&self.centres).zip(&self.widths) {
            let d = s - c;
            let psi = (-h * d * d).exp();
            *o = psi;
            total += psi;
        }
        // Far outside every kernel the sum underflows; the forcing term is then zero anyway.
        let scale = if total > 1e-300 { s / total } else { 0.0 };
        for o in out.iter_mut() {
            *o *= scale;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn centres_follow_the_phase_and_widths_follow_the_seed_rule() {
        let cs = CanonicalSystem::default();
        let b = Basis::spread_over_time(50, &cs, WidthRule::InverseCentre).unwrap();
        assert_eq!(b.len(), 50);
        assert!((b.centres[0] - 1.0).abs() < 1e-12);
        assert!((b.centres[49] - 0.01).abs() < 1e-9);
        assert!((b.widths[49] - 50.0 / 0.01).abs() < 1e-6);
    }

    #[test]
    fn features_sum_to_the_phase() {
        let cs = CanonicalSystem::default();
        let b = Basis::spread_over_time(20, &cs, WidthRule::Spacing).unwrap();
        let mut out = vec![0.0; 20];
        for s in [1.0, 0.5, 0.1, 0.02] {
            b.features(s, &mut out);
            let sum: f64 = out.iter().sum();
            assert!((sum - s).abs() < 1e-12, "s {s}: {sum}");
        }
    }

    #[test]
    fn too_few_kernels_is_an_error() {
        assert!(
            Basis::spread_over_time(1, &CanonicalSystem::default(), WidthRule::Spacing).is_err()
        );
    }
}
