//! Axis ticks at "nice" values (1, 2 or 5 times a power of ten), as a reader expects on a
//! figure, and the label text for them with just enough decimals.

/// Ticks over `[lo, hi]`: every multiple of `step` inside the range (with a tolerance of a
/// millionth of a step, so an end that is a tick up to rounding keeps it).
#[derive(Clone, Debug, PartialEq)]
pub struct Ticks {
    pub step: f64,
    pub values: Vec<f64>,
    /// Decimals that show `step` exactly (0 for steps ≥ 1).
    pub decimals: usize,
}

/// More ticks than any figure could label: a sign of a degenerate range.
const MAX_TICKS: f64 = 1000.0;

/// The nice step closest to `span / target` ticks: 1, 2 or 5 × 10^k.
pub fn nice_step(span: f64, target: usize) -> f64 {
    let raw = span / target.max(1) as f64;
    let exponent = raw.log10().floor();
    let base = 10f64.powf(exponent);
    let fraction = raw / base;
    let nice = if fraction < 1.5 {
        1.0
    } else if fraction < 3.5 {
        2.0
    } else if fraction < 7.5 {
        5.0
    } else {
        10.0
    };
    nice * base
}

/// Nice ticks over `[lo, hi]` with about `target` intervals. `lo < hi`, both finite.
pub fn ticks(lo: f64, hi: f64, target: usize) -> Ticks {
    ticks_with_step(lo, hi, nice_step(hi - lo, target))
}

/// Ticks over `[lo, hi]` at multiples of `step`.
pub fn ticks_with_step(lo: f64, hi: f64, step: f64) -> Ticks {
    // A degenerate step (a range that underflowed or overflowed) gives no ticks rather than an
    // endless or enormous list.
    let count = (hi - lo) / step;
    if !(step.is_finite() && step > 0.0 && count.is_finite() && count <= MAX_TICKS) {
        return Ticks {
            step,
            values: Vec::new(),
            decimals: 0,
        };
    }
    let eps = step * 1e-6;
    let first = ((lo - eps) / step).ceil() as i64;
    let last = ((hi + eps) / step).floor() as i64;
    let values = (first..=last)
        .map(|k| {
            let v = k as f64 * step;
            // A tick at zero is written `0`, never `-0`.
            if k == 0 {
                0.0
            } else {
                v
            }
        })
        .collect();
    let decimals = (-(step.log10() + 1e-9).floor()).max(0.0) as usize;
    Ticks {
        step,
        values,
        decimals,
    }
}

impl Ticks {
    /// The label of tick value `v` (scaled by `unit_scale`, e.g. 1000 for m → mm).
    pub fn label(&self, v: f64, unit_scale: f64) -> String {
        let decimals = (-((self.step * unit_scale).log10() + 1e-9).floor()).max(0.0) as usize;
        crate::format::fixed(v * unit_scale, decimals)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn steps_are_one_two_or_five_times_a_power_of_ten() {
        assert_eq!(nice_step(10.0, 5), 2.0);
        assert_eq!(nice_step(1.0, 5), 0.2);
        assert_eq!(nice_step(37.0, 5), 5.0);
        assert!((nice_step(0.074, 5) - 0.01).abs() < 1e-15);
        assert_eq!(nice_step(900.0, 6), 200.0);
    }

    #[test]
    fn ticks_cover_the_range_at_multiples_of_the_step() {
        let t = ticks(0.0, 10.0, 5);
        assert_eq!(t.values, vec![0.0, 2.0, 4.0, 6.0, 8.0, 10.0]);
        assert_eq!(t.decimals, 0);
        let t = ticks(-0.013, 0.087, 5);
        assert!((t.step - 0.02).abs() < 1e-15);
        assert_eq!(t.values.len(), 5);
        assert!((t.values[0] + 0.0).abs() < 1e-15 && (t.values[4] - 0.08).abs() < 1e-12);
        assert_eq!(t.decimals, 2);
        assert_eq!(t.label(t.values[1], 1.0), "0.02");
        assert_eq!(t.label(t.values[1], 1000.0), "20");
    }

    #[test]
    fn degenerate_ranges_give_no_ticks_instead_of_hanging() {
        assert!(ticks(0.0, 0.0, 5).values.is_empty());
        assert!(ticks_with_step(0.0, 1.0, 0.0).values.is_empty());
        assert!(ticks_with_step(0.0, 1.0, f64::NAN).values.is_empty());
        assert!(ticks_with_step(-1e308, 1e308, 1e-300).values.is_empty());
        // The span overflows to infinity: no ticks, and no hang.
        assert!(ticks(-1e308, 1e308, 5).values.is_empty());
    }

    #[test]
    fn zero_is_labelled_without_a_sign() {
        let t = ticks(-1.0, 1.0, 4);
        assert!(t.values.contains(&0.0));
        let zero = t
            .values
            .iter()
            .find(|v| v.abs() < 1e-12)
            .copied()
            .unwrap_or(1.0);
        assert_eq!(t.label(zero, 1.0), "0.0");
    }
}
