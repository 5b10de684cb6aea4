//! Deterministic number formatting shared by every run output, so that the same run gives the
//! same bytes: fixed decimals for CSV, microsecond-quantised times and explicit non-finite
//! markers for JSON (which has no NaN).

/// `x` with `decimals` fixed decimals; `-0.000…` is written as `0.000…` (a value that rounds
/// to zero has no sign worth recording), non-finite values as `NaN`, `inf`, `-inf`.
pub(crate) fn fixed(x: f64, decimals: usize) -> String {
    if x.is_nan() {
        return "NaN".to_string();
    }
    if x.is_infinite() {
        return if x > 0.0 { "inf" } else { "-inf" }.to_string();
    }
    let s = format!("{x:.decimals$}");
    match s.strip_prefix('-') {
        Some(rest) if rest.bytes().all(|b| b == b'0' || b == b'.') => rest.to_string(),
        _ => s,
    }
}

/// Simulation time rounded to the microsecond, so that a clock accumulated from 1 ms steps
/// (0.30000000000000004) is written as the instant it stands for (0.3).
pub(crate) fn quantize_time(t: f64) -> f64 {
    let q = (t * 1e6).round() / 1e6;
    // Avoids writing -0.0 for a time a hair below zero.
    if q == 0.0 {
        0.0
    } else {
        q
    }
}

/// A float that serialises as a JSON number when finite (shortest round-trip form) and as the
/// string `"NaN"`, `"inf"` or `"-inf"` otherwise, rather than losing the value to `null`.
pub(crate) struct JsonFloat(pub f64);

impl serde::Serialize for JsonFloat {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        if self.0.is_finite() {
            s.serialize_f64(self.0)
        } else {
            s.serialize_str(&fixed(self.0, 0))
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fixed_drops_the_sign_of_zero_and_names_non_finite_values() {
        assert_eq!(fixed(-1e-9, 6), "0.000000");
        assert_eq!(fixed(-0.0, 3), "0.000");
        assert_eq!(fixed(-0.0005, 3), "-0.001");
        assert_eq!(fixed(1.23456789, 6), "1.234568");
        assert_eq!(fixed(f64::NAN, 6), "NaN");
        assert_eq!(fixed(f64::NEG_INFINITY, 6), "-inf");
    }

    #[test]
    fn quantized_times_print_as_the_instant_they_stand_for() {
        let mut t = 0.0;
        for _ in 0..300 {
            t += 0.001;
        }
        assert_ne!(t, 0.3);
        assert_eq!(quantize_time(t), 0.3);
        assert_eq!(
            serde_json::to_string(&JsonFloat(quantize_time(t)))
                .ok()
                .as_deref(),
            Some("0.3")
        );
        assert_eq!(quantize_time(-1e-9).to_string(), "0");
    }

    #[test]
    fn non_finite_json_values_are_strings() {
        let json = |x| serde_json::to_string(&JsonFloat(x)).unwrap_or_default();
        assert_eq!(json(f64::NAN), "\"NaN\"");
        assert_eq!(json(f64::INFINITY), "\"inf\"");
        assert_eq!(json(2.5), "2.5");
    }
}
