//! Force compensation with memory (seed 000 §III-B3, eq. 7–8): the remembered position error
//! becomes a virtual force that pushes the tool back onto the imitated path, blended with the
//! demonstrated force trend. Added to the demonstrated force, it is the desired force of the
//! admittance law (eq. 4, `crate::control::admittance`; see `DmpMotion`).

use nalgebra::Vector3;

/// Parameters of the compensation. Defaults are seed 000's (§IV-A): S = h = 0.01,
/// T = 0.02 s, α = 0.3.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CompensationParams {
    /// Memory strength S, s: a past error `k` periods old weighs `exp(−kT/S)`.
    pub memory: f64,
    /// Saturation length h, m, of `H(e_r) = exp(−|e_r|/h)`.
    pub saturation: f64,
    /// Sampling period T, s: the compensation is updated every T.
    pub period: f64,
    /// Blend α ∈ [0, 1] between the demonstrated trend and the reactive term (eq. 8).
    pub alpha: f64,
    /// Tool mass m, kg, of eq. 7. The paper does not give its knife's; 0.4 kg makes the
    /// largest virtual force `m h e⁻¹ / T²` ≈ 3.7 N, the ±4 N range of its Fig. 2.
    pub tool_mass: f64,
}

impl Default for CompensationParams {
    fn default() -> Self {
        CompensationParams {
            memory: 0.01,
            saturation: 0.01,
            period: 0.02,
            alpha: 0.3,
            tool_mass: 0.4,
        }
    }
}

impl CompensationParams {
    /// Eq. 7's position-to-force gain m/T² for a small remembered error (H ≈ 1), N/m.
    pub fn position_gain(&self) -> f64 {
        self.tool_mass / (self.period * self.period)
    }
}

/// The state of the compensation: remembered error and the last virtual forces.
///
/// The remembered error `e_r(t_n) = Σ_k exp(−kT/S) e_p(t_{n−k})` is kept recursively
/// (`e_r ← e_p + exp(−T/S) e_r`), which is the paper's sum with an unbounded history K.
#[derive(Clone, Debug)]
pub struct ForceCompensation {
    params: CompensationParams,
    remembered: Vector3<f64>,
    /// f_v(t_{n−1}) and f_v(t_{n−2}).
    history: [Vector3<f64>; 2],
    output: Vector3<f64>,
    since_update: f64,
}

impl ForceCompensation {
    /// Compensation with nothing remembered yet; the first [`ForceCompensation::update`]
    /// updates f̂_v.
    pub fn new(params: CompensationParams) -> Self {
        ForceCompensation {
            params,
            remembered: Vector3::zeros(),
            history: [Vector3::zeros(); 2],
            output: Vector3::zeros(),
            // Update on the first call.
            since_update: f64::INFINITY,
        }
    }

    /// The parameters it was built with.
    pub fn params(&self) -> &CompensationParams {
        &self.params
    }

    /// Virtual force of eq. 7 for a remembered error (per axis), N.
    pub fn virtual_force(&self, remembered: &Vector3<f64>) -> Vector3<f64> {
        let p = &self.params;
        remembered
            .map(|e| (-e.abs() / p.saturation).exp() * p.tool_mass * e / (p.period * p.period))
    }

    /// Advances by `dt`. Every T it takes the position error `e_p = p_y − p` (m, imitated
    /// minus measured) and the demonstrated force trend `f'_y` (N/s, as a force the tool
    /// exerts) and updates f̂_v (eq. 8); between updates f̂_v is held. Returns f̂_v, the force
    /// the tool should exert on top of position tracking (N, world frame).
    pub fn update(
        &mut self,
        dt: f64,
        position_error: &Vector3<f64>,
        force_trend: &Vector3<f64>,
    ) -> Vector3<f64> {
        self.since_update += dt;
        let p = self.params;
        if self.since_update + 1e-12 >= p.period {
            self.since_update = 0.0;
            self.remembered = position_error + self.remembered * (-p.period / p.memory).exp();
            let fv = self.virtual_force(&self.remembered);
            let predicted = self.history[1] + force_trend * (2.0 * p.period);
            self.output = predicted * p.alpha + fv * (1.0 - p.alpha);
            self.history = [fv, self.history[0]];
        }
        self.output
    }

    /// The last f̂_v returned by [`ForceCompensation::update`] (zero before the first), N,
    /// world frame.
    pub fn output(&self) -> Vector3<f64> {
        self.output
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn virtual_force_is_bounded_and_peaks_at_h() {
        let c = ForceCompensation::new(CompensationParams::default());
        let at = |e: f64| c.virtual_force(&Vector3::new(0.0, 0.0, e)).z;
        let peak = at(0.01);
        assert!((peak - 0.4 * 0.01 / 0.0004 * (-1.0f64).exp()).abs() < 1e-12);
        assert!(at(0.005) < peak && at(0.05) < peak);
        assert!((at(-0.01) + peak).abs() < 1e-12);
    }

    #[test]
    fn compensation_updates_every_period_and_blends_the_trend() {
        let mut c = ForceCompensation::new(CompensationParams::default());
        let e = Vector3::new(0.0, 0.0, -0.002);
        let trend = Vector3::new(0.0, 0.0, -5.0);
        let first = c.update(1e-3, &e, &trend);
        // n = 0: no history, so f̂ = α·2T·f'_y + (1 − α) f_v(e).
        let fv = c.virtual_force(&e);
        assert!((first - (trend * (0.3 * 0.04) + fv * 0.7)).norm() < 1e-12);
        // Held for the rest of the period.
        for _ in 0..19 {
            assert_eq!(c.update(1e-3, &Vector3::zeros(), &trend), first);
        }
        let second = c.update(1e-3, &e, &trend);
        assert_ne!(second, first);
        // The memory made the remembered error larger than the instantaneous one.
        assert!(second.z < first.z);
    }
}
