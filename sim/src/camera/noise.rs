//! The camera's sensor noise: Gaussian, σ grey levels per channel sample, seeded by scene and
//! frame (Box–Muller on ChaCha8 uniforms). Only the rounded 8-bit image is ever seen, so a
//! sample is kept as the whole number of grey levels it moves a pixel by, computed with fast
//! polynomials, and exactly (libm) only where that number could differ: the bytes are the
//! exact Box–Muller's, at a third of its cost (a 640×480 frame: 9–10 ms, `sous bench
//! vision`'s `noise_ms`, where libm's took 28–32 ms on the same machine).

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// What a frame's sensor noise is drawn from.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct NoiseKey {
    /// The scene's seed.
    pub seed: u64,
    /// σ in grey levels, as bits (σ is compared, not computed with).
    pub sigma: u64,
    /// Which frame of the scene.
    pub frame_index: u64,
    /// Channel samples of the image.
    pub samples: usize,
}

/// A frame's noise, ready to add to its bytes.
#[derive(Clone, Debug, Default, PartialEq)]
pub(crate) struct FrameNoise {
    /// Grey levels each channel sample moves by: round(d + n) − d, the same for every byte
    /// d, clamped to ±256 (beyond, the byte saturates either way). 0 where `exact` applies.
    steps: Vec<i16>,
    /// Samples within the fast path's error bound of a rounding boundary: (index, n), added
    /// to the byte and rounded as the exact Box–Muller adds them.
    exact: Vec<(usize, f64)>,
}

/// Relative error the fast polynomials are trusted to, with a wide margin: measured below
/// 1e-11 (see the tests); a sample closer than this to a half grey level is computed
/// exactly.
const TRUSTED: f64 = 1e-9;

impl NoiseKey {
    /// The noise of the frame: empty when σ is 0 or invalid.
    pub fn noise(&self) -> FrameNoise {
        let sigma = f64::from_bits(self.sigma);
        if sigma.is_nan() || sigma <= 0.0 {
            return FrameNoise::default();
        }
        let mut rng = self.rng();
        let mut noise = FrameNoise {
            steps: Vec::with_capacity(self.samples + 128),
            exact: Vec::new(),
        };
        // In batches, each stage a loop of its own over arrays, which the compiler unrolls
        // and vectorises: one sample after another, each waited on its polynomials' chain.
        const BATCH: usize = 64;
        let (mut u1, mut u2) = ([0.0; BATCH], [0.0; BATCH]);
        let (mut r, mut s, mut c) = ([0.0; BATCH], [0.0; BATCH], [0.0; BATCH]);
        while noise.steps.len() < self.samples {
            for i in 0..BATCH {
                (u1[i], u2[i]) = uniforms(&mut rng);
            }
            for i in 0..BATCH {
                r[i] = (-2.0 * ln_unit(u1[i])).sqrt() * sigma;
                (s[i], c[i]) = sin_cos_turn(u2[i]);
            }
            for i in 0..BATCH {
                for (n, exact) in [(r[i] * c[i], Exact::Cos), (r[i] * s[i], Exact::Sin)] {
                    match step(n) {
                        Some(k) => noise.steps.push(k),
                        None => {
                            let n = exact.of(u1[i], u2[i], sigma);
                            noise.exact.push((noise.steps.len(), n));
                            noise.steps.push(0);
                        }
                    }
                }
            }
        }
        // An odd count drops the last pair's sine, as the exact Box–Muller does.
        noise.steps.truncate(self.samples);
        noise.exact.retain(|&(i, _)| i < self.samples);
        noise
    }

    fn rng(&self) -> ChaCha8Rng {
        ChaCha8Rng::seed_from_u64(
            self.seed.wrapping_mul(0x9E37_79B9_7F4A_7C15) ^ self.frame_index.wrapping_add(1),
        )
    }
}

impl FrameNoise {
    /// Adds the noise to 8-bit channel samples, saturating: each byte becomes
    /// round(d + n) clamped to 0..=255.
    pub fn add_to(&self, bytes: &mut [u8]) {
        for (d, &k) in bytes.iter_mut().zip(&self.steps) {
            *d = (*d as i16 + k).clamp(0, 255) as u8;
        }
        for &(i, n) in &self.exact {
            if let Some(d) = bytes.get_mut(i) {
                *d = (*d as f64 + n).round().clamp(0.0, 255.0) as u8;
            }
        }
    }

    /// Whether there is no noise to add.
    pub fn is_empty(&self) -> bool {
        self.steps.is_empty()
    }
}

/// The whole grey levels a fast sample `n` moves every byte by, when `n` is far enough from
/// a half grey level that the exact value rounds the same way; `None` otherwise.
fn step(n: f64) -> Option<i16> {
    // Past ±256 the byte saturates whatever the exact value.
    let n = n.clamp(-300.0, 300.0);
    // Adding and taking away 1.5·2⁵² rounds to the nearest integer (ties to even, which only
    // a half grey level tells apart, and those take the exact path): no branch and no libm
    // call, which the portable x86-64 build (no rounding instruction) would make.
    const ROUND: f64 = 6_755_399_441_055_744.0;
    let k = (n + ROUND) - ROUND;
    (0.5 - (n - k).abs() > TRUSTED * (1.0 + n.abs())).then_some(k.clamp(-256.0, 256.0) as i16)
}

/// Box–Muller's two uniforms: u1 in [MIN_POSITIVE, 1) (its logarithm is finite), u2 in
/// [0, 1).
fn uniforms(rng: &mut ChaCha8Rng) -> (f64, f64) {
    let u1: f64 = rng.random_range(f64::MIN_POSITIVE..1.0);
    let u2: f64 = rng.random::<f64>();
    (u1, u2)
}

/// Which of Box–Muller's pair, computed with libm.
#[derive(Clone, Copy)]
enum Exact {
    Cos,
    Sin,
}

impl Exact {
    fn of(self, u1: f64, u2: f64, sigma: f64) -> f64 {
        let r = (-2.0 * u1.ln()).sqrt() * sigma;
        let t = std::f64::consts::TAU * u2;
        match self {
            Exact::Cos => r * t.cos(),
            Exact::Sin => r * t.sin(),
        }
    }
}

/// ln x for a normal x in (0, 1]: x = m·2^e with m in [√½, √2), ln m = 2 atanh(s),
/// s = (m − 1)/(m + 1), |s| ≤ 0.1716, by its series to s¹³ (the next term is below 2e-12
/// of ln m).
fn ln_unit(x: f64) -> f64 {
    let bits = x.to_bits();
    let mut e = ((bits >> 52) & 0x7ff) as i32 - 1023;
    let mut m = f64::from_bits((bits & 0x000f_ffff_ffff_ffff) | 0x3ff0_0000_0000_0000);
    // Arithmetic, not branches, here and in `sin_cos_turn`: on random samples a branch is
    // mispredicted every other time, which cost more than the polynomials.
    let high = (m > std::f64::consts::SQRT_2) as i32;
    m *= 1.0 - 0.5 * high as f64;
    e += high;
    let s = (m - 1.0) / (m + 1.0);
    let s2 = s * s;
    let series = 1.0
        + s2 * (1.0 / 3.0
            + s2 * (1.0 / 5.0
                + s2 * (1.0 / 7.0 + s2 * (1.0 / 9.0 + s2 * (1.0 / 11.0 + s2 * (1.0 / 13.0))))));
    e as f64 * std::f64::consts::LN_2 + 2.0 * s * series
}

/// (sin, cos) of the angle `u` turns, u in [0, 1): reduced to an eighth of a turn, where the
/// Taylor series to a¹¹ (sin) and a¹² (cos) are within 1e-11 for |a| ≤ π/4.
fn sin_cos_turn(u: f64) -> (f64, f64) {
    let v = u * 8.0;
    // u ≥ 0: truncation is the floor.
    let octant = v as u32;
    let f = v - octant as f64;
    // Odd octants are measured back from their far end: θ = (o + 1)·π/4 − b.
    let odd = (octant & 1) as f64;
    let a = (odd + (1.0 - 2.0 * odd) * f) * std::f64::consts::FRAC_PI_4;
    let (s, c) = (sin_taylor(a), cos_taylor(a));
    // Octants 1, 2, 5, 6 swap sine and cosine; the sine is negative in 4–7, the cosine in
    // 2–5.
    let swap = (((octant + 1) >> 1) & 1) as f64;
    let (x, y) = (s + swap * (c - s), c + swap * (s - c));
    let sin_sign = 1.0 - 2.0 * ((octant >> 2) & 1) as f64;
    let cos_sign = 1.0 - 2.0 * (((octant + 2) >> 2) & 1) as f64;
    (sin_sign * x, cos_sign * y)
}

const INV_FACTORIAL: [f64; 13] = {
    let mut c = [1.0; 13];
    let mut k = 1;
    while k < 13 {
        c[k] = c[k - 1] / k as f64;
        k += 1;
    }
    c
};

fn sin_taylor(a: f64) -> f64 {
    let c = &INV_FACTORIAL;
    a * alternating(a * a, [c[1], c[3], c[5], c[7], c[9], c[11]])
}

fn cos_taylor(a: f64) -> f64 {
    let c = &INV_FACTORIAL;
    alternating(a * a, [c[0], c[2], c[4], c[6], c[8], c[10], c[12]])
}

/// c₀ − x·(c₁ − x·(c₂ − …)): an alternating series in x = a², by Horner's rule.
fn alternating<const N: usize>(x: f64, c: [f64; N]) -> f64 {
    c.iter().rev().fold(0.0, |acc, &k| k - x * acc)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The noise as Box–Muller with libm gives it, one f64 a sample.
    fn exact_noise(key: &NoiseKey) -> Vec<f64> {
        let sigma = f64::from_bits(key.sigma);
        let mut rng = key.rng();
        let mut noise = Vec::new();
        while noise.len() < key.samples {
            let (u1, u2) = uniforms(&mut rng);
            noise.extend([Exact::Cos.of(u1, u2, sigma), Exact::Sin.of(u1, u2, sigma)]);
        }
        noise.truncate(key.samples);
        noise
    }

    #[test]
    fn the_fast_logarithm_and_sine_agree_with_libm_far_inside_the_trusted_error() {
        let mut rng = ChaCha8Rng::seed_from_u64(5);
        let (mut ln_err, mut trig_err) = (0.0f64, 0.0f64);
        for k in 0..2_000_000u64 {
            // Both ends of the ranges, and random values between.
            let (u1, u2) = match k {
                0 => (f64::MIN_POSITIVE, 0.0),
                1 => (1.0 - f64::EPSILON / 2.0, 1.0 - f64::EPSILON / 2.0),
                _ => uniforms(&mut rng),
            };
            let ln = ln_unit(u1);
            ln_err = ln_err.max(((ln - u1.ln()) / u1.ln()).abs());
            let (s, c) = sin_cos_turn(u2);
            let t = std::f64::consts::TAU * u2;
            trig_err = trig_err.max((s - t.sin()).abs()).max((c - t.cos()).abs());
        }
        assert!(ln_err < 1e-11, "ln: relative error {ln_err:e}");
        assert!(trig_err < 1e-11, "sin/cos: error {trig_err:e}");
    }

    #[test]
    fn noisy_bytes_are_those_of_the_exact_box_muller() {
        for (seed, sigma) in [(7u64, 2.0f64), (3, 0.7), (11, 25.0), (1, 300.0)] {
            let key = NoiseKey {
                seed,
                sigma: sigma.to_bits(),
                frame_index: 4,
                samples: 300_001,
            };
            let image: Vec<u8> = (0..key.samples).map(|i| (i * 37 % 256) as u8).collect();
            let exact: Vec<u8> = image
                .iter()
                .zip(exact_noise(&key))
                .map(|(&d, n)| (d as f64 + n).round().clamp(0.0, 255.0) as u8)
                .collect();
            let noise = key.noise();
            let mut fast = image.clone();
            noise.add_to(&mut fast);
            assert_eq!(fast.len(), exact.len());
            let differ = fast.iter().zip(&exact).filter(|(a, b)| a != b).count();
            assert_eq!(differ, 0, "σ {sigma}: {differ} bytes differ");
            // The test must have moved bytes, and the exact path is the exception.
            assert!(fast != image, "σ {sigma}");
            assert!(noise.exact.len() < 10, "σ {sigma}: {}", noise.exact.len());
        }
    }

    #[test]
    fn a_sample_near_a_half_grey_level_takes_the_exact_path() {
        assert_eq!(step(2.3), Some(2));
        assert_eq!(step(-2.7), Some(-3));
        assert_eq!(step(-1000.2), Some(-256));
        for n in [-0.5, 2.5 + 1e-12, 2.5 - 1e-12, -7.5 + 1e-10] {
            assert_eq!(step(n), None, "{n}");
        }
        // Rounding at x.5 goes away from zero, which depends on the byte: 10 + (−0.5) is
        // 9.5 → 10, where a step of round(−0.5) = −1 would give 9.
        let noise = FrameNoise {
            steps: vec![0, 3],
            exact: vec![(0, -0.5)],
        };
        let mut bytes = [10u8, 254];
        noise.add_to(&mut bytes);
        assert_eq!(bytes, [10, 255]);
    }
}
