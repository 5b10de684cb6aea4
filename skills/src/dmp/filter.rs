//! Smoothing and differentiation of sampled demonstrations: a zero-phase low-pass filter
//! followed by central differences, so fitting a DMP does not amplify sensor noise.
//!
//! Why this choice: the second derivative of a raw 1 kHz pose signal is dominated by sensor
//! noise (differencing multiplies white noise by ~1/dt² = 10⁶). Motion-capture practice
//! (Winter, *Biomechanics and Motor Control of Human Movement*, ch. 2) low-passes with a
//! second-order Butterworth filter run forwards and backwards (zero phase lag, so the fitted
//! motion is not delayed), then differentiates the smooth signal. Human arm motion has little
//! content above ~6–10 Hz, so a 10 Hz default keeps the motion (a 2 Hz sawing stroke loses
//! < 0.2 % amplitude) and removes the noise above it. The ends are padded with the line
//! that best fits each end, so the filter's start-up transient falls outside the demonstration.

/// Second-order Butterworth low-pass section (bilinear transform), direct form II transposed.
#[derive(Clone, Copy, Debug)]
struct Butterworth2 {
    b: [f64; 3],
    a: [f64; 2],
}

impl Butterworth2 {
    fn new(cutoff_hz: f64, sample_hz: f64) -> Self {
        let k = (std::f64::consts::PI * cutoff_hz / sample_hz).tan();
        let sqrt2 = std::f64::consts::SQRT_2;
        let norm = 1.0 / (1.0 + sqrt2 * k + k * k);
        let b0 = k * k * norm;
        Butterworth2 {
            b: [b0, 2.0 * b0, b0],
            a: [2.0 * (k * k - 1.0) * norm, (1.0 - sqrt2 * k + k * k) * norm],
        }
    }

    /// Filters `x` in place, starting from the steady state of its first sample.
    fn run(&self, x: &mut [f64]) {
        let Some(&first) = x.first() else { return };
        let [b0, b1, b2] = self.b;
        let [a1, a2] = self.a;
        let mut z1 = (1.0 - b0) * first;
        let mut z2 = (b2 - a2) * first;
        for v in x.iter_mut() {
            let input = *v;
            let y = b0 * input + z1;
            z1 = b1 * input - a1 * y + z2;
            z2 = b2 * input - a2 * y;
            *v = y;
        }
    }
}

/// How a demonstration is smoothed before its derivatives are taken.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Smoothing {
    /// No filtering: for synthetic, noise-free demonstrations.
    None,
    /// Zero-phase (forward–backward) 2nd-order Butterworth low-pass with this cut-off, Hz.
    ZeroPhaseButterworth {
        /// Cut-off frequency, Hz (at or above Nyquist: no filtering).
        cutoff_hz: f64,
    },
}

impl Default for Smoothing {
    fn default() -> Self {
        Smoothing::ZeroPhaseButterworth { cutoff_hz: 10.0 }
    }
}

/// Zero-phase low-pass of a uniformly sampled signal (`dt` seconds apart), returned as a new
/// vector of the same length. A cut-off at or above Nyquist leaves the signal unchanged.
pub fn smooth(signal: &[f64], dt: f64, smoothing: Smoothing) -> Vec<f64> {
    let n = signal.len();
    let cutoff_hz = match smoothing {
        Smoothing::None => return signal.to_vec(),
        Smoothing::ZeroPhaseButterworth { cutoff_hz } => cutoff_hz,
    };
    let sample_hz = 1.0 / dt;
    if n < 3 || cutoff_hz.is_nan() || cutoff_hz <= 0.0 || cutoff_hz >= 0.5 * sample_hz {
        return signal.to_vec();
    }
    let filter = Butterworth2::new(cutoff_hz, sample_hz);
    // Two settling times of the filter on each side, at most the signal itself.
    let pad = ((2.0 * sample_hz / cutoff_hz).ceil() as usize).clamp(1, n - 1);
    let mut padded = Vec::with_capacity(n + 2 * pad);
    // The pads continue a line fitted to one cut-off period at each end: the filter starts
    // up on them, and no sample's noise is mirrored (an odd reflection would pin the output
    // to the noisy end sample and put a kink into the derivatives there).
    let window = ((sample_hz / cutoff_hz).ceil() as usize).clamp(2, n);
    let (first, first_slope) = line_fit_end(signal[..window].iter().rev());
    let (last, last_slope) = line_fit_end(signal[n - window..].iter());
    padded.extend((1..=pad).rev().map(|i| first + first_slope * i as f64));
    padded.extend_from_slice(signal);
    padded.extend((1..=pad).map(|i| last + last_slope * i as f64));
    filter.run(&mut padded);
    padded.reverse();
    filter.run(&mut padded);
    padded.reverse();
    padded.drain(..pad);
    padded.truncate(n);
    padded
}

/// Value at the last sample of the least-squares line through `samples` (in order), and the
/// line's slope per sample.
fn line_fit_end<'a>(samples: impl ExactSizeIterator<Item = &'a f64>) -> (f64, f64) {
    let m = samples.len() as f64;
    let (mut sx, mut sy, mut sxx, mut sxy) = (0.0, 0.0, 0.0, 0.0);
    for (i, y) in samples.enumerate() {
        let x = i as f64;
        sx += x;
        sy += y;
        sxx += x * x;
        sxy += x * y;
    }
    let denom = m * sxx - sx * sx;
    if denom.abs() < f64::EPSILON {
        return (sy / m, 0.0);
    }
    let slope = (m * sxy - sx * sy) / denom;
    let intercept = (sy - slope * sx) / m;
    (intercept + slope * (m - 1.0), slope)
}

/// First derivative of a uniformly sampled signal: central differences inside, one-sided
/// second-order differences at the two ends.
pub fn derivative(signal: &[f64], dt: f64) -> Vec<f64> {
    let n = signal.len();
    let mut d = vec![0.0; n];
    if n < 2 {
        return d;
    }
    if n == 2 {
        let slope = (signal[1] - signal[0]) / dt;
        return vec![slope, slope];
    }
    for i in 1..n - 1 {
        d[i] = (signal[i + 1] - signal[i - 1]) / (2.0 * dt);
    }
    d[0] = (-3.0 * signal[0] + 4.0 * signal[1] - signal[2]) / (2.0 * dt);
    d[n - 1] = (3.0 * signal[n - 1] - 4.0 * signal[n - 2] + signal[n - 3]) / (2.0 * dt);
    d
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rms(a: &[f64], b: &[f64]) -> f64 {
        let s: f64 = a.iter().zip(b).map(|(x, y)| (x - y) * (x - y)).sum();
        (s / a.len() as f64).sqrt()
    }

    #[test]
    fn zero_phase_filter_keeps_slow_motion_and_removes_fast_noise() {
        let dt = 1e-3;
        let n = 4000;
        let t: Vec<f64> = (0..n).map(|i| i as f64 * dt).collect();
        // A 1 Hz back-and-forth that starts and ends at rest, as demonstrations do.
        let slow: Vec<f64> = t
            .iter()
            .map(|t| 0.05 * (1.0 - (2.0 * std::f64::consts::PI * 1.0 * t).cos()))
            .collect();
        // A deterministic 150 Hz "noise" of 1 mm amplitude.
        let noisy: Vec<f64> = slow
            .iter()
            .zip(&t)
            .map(|(s, t)| s + 1e-3 * (2.0 * std::f64::consts::PI * 150.0 * t).sin())
            .collect();
        let filtered = smooth(&noisy, dt, Smoothing::default());
        // No phase lag: the peak stays where it was, and the error is far below the noise
        // (a few hundredths of it inside, a tenth where the pads meet the ends).
        let inner = rms(&filtered[100..n - 100], &slow[100..n - 100]);
        assert!(inner < 2e-5, "inner rms {inner}");
        assert!(
            rms(&filtered, &slow) < 1e-4,
            "rms {}",
            rms(&filtered, &slow)
        );
        let peak = filtered[400..600].iter().cloned().fold(f64::MIN, f64::max);
        assert!((peak - 0.1).abs() < 2e-5, "peak {peak}");
    }

    #[test]
    fn derivative_of_a_parabola_is_exact() {
        let dt = 0.01;
        let x: Vec<f64> = (0..50).map(|i| (i as f64 * dt).powi(2)).collect();
        let d = derivative(&x, dt);
        for (i, v) in d.iter().enumerate() {
            assert!((v - 2.0 * i as f64 * dt).abs() < 1e-9, "{i}: {v}");
        }
    }

    #[test]
    fn no_smoothing_returns_the_signal() {
        let x = [1.0, 2.0, 4.0];
        assert_eq!(smooth(&x, 1e-3, Smoothing::None), x.to_vec());
    }
}
