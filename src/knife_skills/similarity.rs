//! Seed 000's e_f: the cosine similarity of a run's z force to the demonstration's over the
//! demonstrated cutting phase, after the run is shifted in time by the lag at which its z
//! position best matches the demonstration's (§IV-C: "the temporal offset of cr-DMPs was
//! corrected based on the Z-axis position").

/// A z position and z force series sampled every `period` seconds from the start of a
/// motion (m, N; the force is what the environment exerts on the tool, world frame).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct ZSeries {
    /// TCP height, world z, m.
    pub z: Vec<f64>,
    /// z component of the force on the tool, N; as long as `z`.
    pub fz: Vec<f64>,
}

/// e_f and the lag it was measured at.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ForceSimilarity {
    /// Cosine similarity of the z forces, in [−1, 1].
    pub cosine: f64,
    /// How far the run is shifted to line up with the demonstration, samples (positive: the
    /// run is late).
    pub lag: isize,
}

/// e_f of `run` against `demo` (same sampling), over the demonstration's cutting phase: from
/// its first sample with |f_z| above `contact` N to its end. The lag searched is ±`max_lag`
/// samples; the one chosen maximises the Pearson correlation of the heights over that phase,
/// so the shape of the descent is matched, not its level (which differs by the items'
/// heights once cr-DMP has re-planned to the item). A run shorter than the demonstration is
/// taken to hold its last sample (the arm rests where the motion ended). `None` when the
/// demonstration never touches, or either series is empty or carries no force.
pub fn force_similarity(
    demo: &ZSeries,
    run: &ZSeries,
    contact: f64,
    max_lag: usize,
) -> Option<ForceSimilarity> {
    if run.z.is_empty() || run.fz.len() != run.z.len() || demo.fz.len() != demo.z.len() {
        return None;
    }
    let first = demo.fz.iter().position(|f| f.abs() > contact)?;
    let at = |v: &[f64], k: usize, lag: isize| {
        let i = (k as isize + lag).clamp(0, v.len() as isize - 1);
        v[i as usize]
    };
    let phase = first..demo.z.len();
    let demo_height = &demo.z[phase.clone()];
    let max = max_lag as isize;
    let mut best = (f64::NEG_INFINITY, 0isize);
    let mut height = Vec::with_capacity(phase.len());
    for lag in -max..=max {
        height.clear();
        height.extend(phase.clone().map(|k| at(&run.z, k, lag)));
        let fit = correlation(&height, demo_height);
        // Ties (a flat stretch) go to the smallest shift, searched from −max upwards.
        if fit > best.0 + 1e-12 || (fit >= best.0 - 1e-12 && lag.abs() < best.1.abs()) {
            best = (fit, lag);
        }
    }
    let lag = best.1;
    let (mut dot, mut nd, mut nr) = (0.0, 0.0, 0.0);
    for k in phase {
        let (d, r) = (demo.fz[k], at(&run.fz, k, lag));
        dot += d * r;
        nd += d * d;
        nr += r * r;
    }
    let norm = (nd * nr).sqrt();
    (norm > 0.0).then(|| ForceSimilarity {
        cosine: dot / norm,
        lag,
    })
}

/// Pearson correlation of two equally long series; 0 when either is constant.
fn correlation(a: &[f64], b: &[f64]) -> f64 {
    let n = a.len().min(b.len()) as f64;
    if n == 0.0 {
        return 0.0;
    }
    let mean = |v: &[f64]| v.iter().sum::<f64>() / n;
    let (ma, mb) = (mean(a), mean(b));
    let (mut ab, mut aa, mut bb) = (0.0, 0.0, 0.0);
    for (x, y) in a.iter().zip(b) {
        ab += (x - ma) * (y - mb);
        aa += (x - ma) * (x - ma);
        bb += (y - mb) * (y - mb);
    }
    if aa == 0.0 || bb == 0.0 {
        0.0
    } else {
        ab / (aa * bb).sqrt()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A descent that touches at sample 20 and a force ramp while in contact.
    fn series(delay: usize, force_scale: f64) -> ZSeries {
        let n = 200usize;
        let z: Vec<f64> = (0..n)
            .map(|k| {
                let t = k.saturating_sub(delay) as f64;
                0.1 - 0.0004 * t.min(150.0)
            })
            .collect();
        let fz = (0..n)
            .map(|k| {
                let t = k.saturating_sub(delay) as f64;
                if t > 20.0 && t < 150.0 {
                    force_scale * (1.0 + (t / 10.0).sin().abs())
                } else {
                    0.0
                }
            })
            .collect();
        ZSeries { z, fz }
    }

    #[test]
    fn a_replay_late_by_some_samples_is_aligned_back_on_its_height() {
        let demo = series(0, 5.0);
        let late = series(12, 3.0);
        let s = force_similarity(&demo, &late, 0.5, 40).expect("similarity");
        assert_eq!(s.lag, 12);
        // Same shape, other scale: cosine 1 once aligned.
        assert!((s.cosine - 1.0).abs() < 1e-9, "{}", s.cosine);
        // Without the alignment the shapes are off by 12 samples.
        let unaligned = force_similarity(&demo, &late, 0.5, 0).expect("similarity");
        assert!(unaligned.cosine < 0.95, "{}", unaligned.cosine);
    }

    #[test]
    fn no_force_in_the_run_or_no_contact_in_the_demo_has_no_similarity() {
        let demo = series(0, 5.0);
        let none = ZSeries {
            z: demo.z.clone(),
            fz: vec![0.0; demo.z.len()],
        };
        assert!(force_similarity(&demo, &none, 0.5, 10).is_none());
        assert!(force_similarity(&none, &demo, 0.5, 10).is_none());
        assert!(force_similarity(&demo, &ZSeries::default(), 0.5, 10).is_none());
    }
}
