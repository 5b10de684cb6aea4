//! Learning a DMP from one demonstration: smooth and differentiate the samples, compute the
//! forcing term each sample needs, and solve for the weights by ridge-regularised least
//! squares, one shared Cholesky factor for all degrees of freedom.

use std::sync::Arc;

use nalgebra::{Cholesky, DMatrix, DVector, Dyn, Quaternion, UnitQuaternion, Vector3};

use super::basis::{Basis, WidthRule};
use super::canonical::CanonicalSystem;
use super::filter::{derivative, smooth, Smoothing};
use super::model::{
    quaternion_array, Dimension, DmpModel, Formulation, Orientation, TransformationGains,
};
use super::quaternion::{angular_velocity_and_acceleration, make_continuous, orientation_error};
use super::response::{responses, Responses};
use super::{DmpError, DmpState, StepInput};

/// What the weights are fitted against.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum FitSpace {
    /// The demonstrated positions themselves, through the rollout's linear response to each
    /// weight (the `response` module): nothing noisy is differentiated.
    #[default]
    Position,
    /// The forcing term each sample needs, from the smoothed positions differentiated twice
    /// (Ijspeert 2013, eq. 2.3): the textbook fit, kept for comparison.
    Acceleration,
}

/// Weight of the last sample's position and velocity rows, in units of the whole
/// demonstration's weight (their squared weight is this times the number of samples): ten
/// times it makes them nearly a constraint, so a rollout ends where the demonstration does and,
/// given a new goal, on it (the end residual scales with the goal change). At 0.1 the seed's
/// wide late kernels left a moved goal 2.2 mm off on a 10 s sawing demonstration; at 10 it is
/// 0.02 mm, and evenly spaced kernels reproduce the path as well as before.
const END_WEIGHT: f64 = 10.0;

/// At most this many rollouts refine the orientation fit; a correction that moves the path by
/// less than the tolerance (rad, 0.01°: a twentieth of the 0.2° a recording's noise leaves)
/// ends them.
const CHORD_ITERATIONS: usize = 4;
const CHORD_TOLERANCE: f64 = 2e-4;

/// How a DMP is fitted. `FitOptions::default()` is the fit every skill and `sous dmp fit`
/// use: N = 50 kernels (seed 000) spaced evenly in time, weights solved against the
/// demonstrated positions ([`FitSpace::Position`]) after a 10 Hz zero-phase smoothing.
///
/// Measured on generated demonstrations with 0.2 mm / 0.2° of noise (2–20 s, 100 Hz–1 kHz,
/// `skills/tests/noisy_demonstrations.rs`): worst axis 0.15 % of range, 0.31°, goals within
/// 0.02 mm; the acceleration-space fit on the same data: 0.5 % and 3.7°.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FitOptions {
    /// Number of Gaussian basis functions N.
    pub basis_count: usize,
    /// Kernel widths. [`WidthRule::Spacing`] by default: the seed rule `h = N/c` makes the
    /// late kernels ~2 s wide on a 10 s demonstration, averaging away a sawing stroke in its
    /// last third (1–2.5 % of range on noise-free generated motions, 0.08 % with spacing).
    pub width_rule: WidthRule,
    /// Transformation system the forcing term drives (Ijspeert 2013 by default).
    pub formulation: Formulation,
    /// Spring–damper gains α_z, β_z of the transformation system.
    pub gains: TransformationGains,
    /// Phase decay of the canonical system.
    pub canonical: CanonicalSystem,
    /// What the weights are fitted against (positions by default).
    pub space: FitSpace,
    /// Low-pass applied to the demonstration before fitting (10 Hz zero-phase by default).
    pub smoothing: Smoothing,
    /// Ridge factor λ relative to the mean diagonal of the normal matrix (dimensionless): it
    /// keeps the weights finite where neighbouring kernels' responses nearly coincide. 1e-8
    /// is the best of 1e-9…1e-4 on the generated demonstrations (1e-4 triples the angle error).
    pub ridge: f64,
    /// Smallest demonstrated start-to-goal distance (in the column's unit) for which the
    /// Ijspeert forcing term is scaled with a moved goal. Below it, scaling by
    /// `(g − y₀)/(g_d − y₀_d)` would blow a few tenths of a millimetre of hand tremor up into
    /// centimetres; the goal is then reached by the attractor without stretching the shape.
    pub min_amplitude: f64,
}

impl Default for FitOptions {
    fn default() -> Self {
        FitOptions {
            basis_count: 50,
            width_rule: WidthRule::Spacing,
            formulation: Formulation::Ijspeert2013,
            gains: TransformationGains::default(),
            canonical: CanonicalSystem::default(),
            space: FitSpace::default(),
            smoothing: Smoothing::default(),
            ridge: 1e-8,
            min_amplitude: 0.01,
        }
    }
}

/// Below this fraction of its own range, a dimension's start-to-goal distance is treated as
/// zero, and its forcing term is not amplitude-scaled.
const AMPLITUDE_FRACTION: f64 = 0.05;

/// One demonstration, uniformly sampled: scalar columns and optionally the orientation.
#[derive(Clone, Copy, Debug)]
pub struct Samples<'a> {
    /// Sample period, s.
    pub dt: f64,
    /// Named scalar columns, all of the same length.
    pub columns: &'a [(&'a str, &'a [f64])],
    /// Orientation samples (unit quaternions), same length, for a Cartesian DMP.
    pub orientation: Option<&'a [UnitQuaternion<f64>]>,
}

impl FitOptions {
    /// Fits a DMP to `samples`.
    pub fn fit(&self, samples: &Samples<'_>) -> Result<DmpModel, DmpError> {
        let n = validate(samples)?;
        let dt = samples.dt;
        let duration = dt * (n - 1) as f64;
        let basis = Basis::spread_over_time(self.basis_count, &self.canonical, self.width_rule)?;
        let columns: Vec<Vec<f64>> = samples
            .columns
            .iter()
            .map(|(_, col)| smooth(col, dt, self.smoothing))
            .collect();
        let dimensions: Vec<Dimension> = samples
            .columns
            .iter()
            .zip(&columns)
            .map(|((name, _), y)| self.dimension(name, y))
            .collect();
        let orientation = samples
            .orientation
            .map(|qs| SmoothedOrientation::new(qs, dt, self.smoothing));
        let mut model = DmpModel {
            duration,
            sample_period: dt,
            formulation: self.formulation,
            gains: self.gains,
            canonical: self.canonical,
            basis,
            dimensions,
            orientation: orientation.as_ref().map(|o| Orientation {
                start: quaternion_array(&o.track[0]),
                goal: quaternion_array(&o.goal()),
                weights: Default::default(),
            }),
        };
        match self.space {
            FitSpace::Position => {
                self.fit_positions(&mut model, n, &columns, orientation.as_ref())?
            }
            FitSpace::Acceleration => {
                self.fit_accelerations(&mut model, n, &columns, orientation.as_ref())?
            }
        }
        let finite = model
            .dimensions
            .iter()
            .all(|d| d.weights.iter().all(|w| w.is_finite()))
            && model
                .orientation
                .iter()
                .all(|o| o.weights.iter().flatten().all(|w| w.is_finite()));
        if !finite {
            return Err(DmpError::Invalid("fitted weights are not finite".into()));
        }
        Ok(model)
    }

    fn dimension(&self, name: &str, y: &[f64]) -> Dimension {
        let (y0, g) = (y[0], y[y.len() - 1]);
        let range =
            y.iter().cloned().fold(f64::MIN, f64::max) - y.iter().cloned().fold(f64::MAX, f64::min);
        Dimension {
            name: name.to_string(),
            start: y0,
            goal: g,
            amplitude_scaling: (g - y0).abs()
                > (AMPLITUDE_FRACTION * range).max(self.min_amplitude),
            weights: Vec::new(),
        }
    }

    /// Ridge-regularised normal equations `(AᵀA + λI) W = AᵀB` of a design `A`, factored once
    /// for every dimension; λ is `ridge` times the mean diagonal of `AᵀA`. Returns the factor
    /// and λ. `design_t` is `design` transposed, kept by the caller for the right-hand sides:
    /// a product with an explicit transpose runs on the blocked kernel, `tr_mul` does not
    /// (measured: 10 ms instead of 18 ms for the 3-D position fit of `sous bench dmp`).
    fn normal_equations(
        &self,
        design_t: &DMatrix<f64>,
        design: &DMatrix<f64>,
    ) -> Result<(Cholesky<f64, Dyn>, f64), DmpError> {
        let nb = design.ncols();
        let mut gram = design_t * design;
        let lambda = self.ridge_lambda(&gram);
        for i in 0..nb {
            gram[(i, i)] += lambda;
        }
        let cholesky = gram.cholesky().ok_or_else(|| {
            DmpError::Invalid(
                "the basis is degenerate for this demonstration (raise the ridge)".into(),
            )
        })?;
        Ok((cholesky, lambda))
    }

    fn ridge_lambda(&self, gram: &DMatrix<f64>) -> f64 {
        (self.ridge.max(0.0) * gram.trace() / gram.nrows() as f64).max(f64::MIN_POSITIVE)
    }

    /// Position space: least squares of the rollout's positions (the linear [`Responses`]
    /// times the weights) against the smoothed demonstration, plus two rows that pin the
    /// last sample's position and velocity, so a rollout ends where the demonstration does
    /// (and, with a moved goal, at the goal). The orientation is linear only near its goal;
    /// its weights are refined by chord iterations on the true quaternion rollout.
    fn fit_positions(
        &self,
        model: &mut DmpModel,
        n: usize,
        columns: &[Vec<f64>],
        orientation: Option<&SmoothedOrientation>,
    ) -> Result<(), DmpError> {
        let dt = model.sample_period;
        let tau = model.duration;
        let nb = model.basis.len();
        let r = responses(&model.basis, &model.canonical, &model.gains, dt, n);
        let end_weight = (END_WEIGHT * n as f64).sqrt();
        let mut design = DMatrix::<f64>::zeros(n + 2, nb);
        design.rows_mut(0, n).copy_from(&r.positions.columns(0, nb));
        design
            .row_mut(n)
            .copy_from(&(r.positions.view((n - 1, 0), (1, nb)) * end_weight));
        design
            .row_mut(n + 1)
            .copy_from(&(r.end_velocity.rows(0, nb).transpose() * end_weight));
        let design_t = design.transpose();
        let (cholesky, lambda) = self.normal_equations(&design_t, &design)?;

        // The part of each rollout that the weights do not drive: start, goal and Pastor's
        // phase term. What is left of the demonstration is for the weights to reproduce.
        let (gk, pk) = (r.goal_column(), r.phase_column());
        let ab = model.gains.alpha_z * model.gains.beta_z;
        let pastor = model.formulation == Formulation::Pastor2009;
        // `goal` and `phase` are the unit responses' values at one sample (or their end
        // velocities); the start adds y₀ to positions only.
        let driven = |goal: f64, phase: f64, y0: f64, g: f64, phase_term: bool| {
            let p = if phase_term { -ab * phase } else { 0.0 };
            (g - y0) * (goal + p)
        };
        let target = |y: &[f64], y0: f64, g: f64, phase_term: bool| {
            let mut t = DVector::<f64>::zeros(n + 2);
            for k in 0..n {
                let free = y0
                    + driven(
                        r.positions[(k, gk)],
                        r.positions[(k, pk)],
                        y0,
                        g,
                        phase_term,
                    );
                t[k] = y[k] - free;
            }
            t[n] = t[n - 1] * end_weight;
            let free_end = driven(r.end_velocity[gk], r.end_velocity[pk], y0, g, phase_term);
            t[n + 1] = (end_velocity(y, dt) * tau - free_end) * end_weight;
            t
        };

        let mut rhs = DMatrix::<f64>::zeros(n + 2, columns.len());
        for (j, (y, dim)) in columns.iter().zip(&model.dimensions).enumerate() {
            rhs.set_column(j, &target(y, dim.start, dim.goal, pastor));
        }
        let weights = cholesky.solve(&(&design_t * rhs));
        // Pastor's forcing term enters as α_zβ_z f; the responses are per unit of drive.
        let gain = if pastor { 1.0 / ab } else { 1.0 };
        for (j, dim) in model.dimensions.iter_mut().enumerate() {
            dim.weights = weights.column(j).iter().map(|w| w * gain).collect();
        }

        let Some(o) = orientation else { return Ok(()) };
        // x = −(rotation vector from q to the goal): a scalar-like coordinate that runs from
        // x₀ to 0, with ẋ = ω exactly at the goal and to first order near it.
        let x = o.towards_goal();
        let mut rhs = DMatrix::<f64>::zeros(n + 2, 3);
        for (a, axis) in x.iter().enumerate() {
            rhs.set_column(a, &target(axis, axis[0], 0.0, false));
        }
        let atb = &design_t * rhs;
        let mut w = cholesky.solve(&atb);
        let set = |model: &mut DmpModel, w: &DMatrix<f64>| {
            if let Some(orientation) = model.orientation.as_mut() {
                for a in 0..3 {
                    orientation.weights[a] = w.column(a).iter().copied().collect();
                }
            }
        };
        set(model, &w);
        // Chord iterations: the true rollout's residual against the demonstration (in x,
        // with the same end rows), corrected through the linear model's normal equations.
        // They stop when a correction would move the path by less than CHORD_TOLERANCE, or
        // keep the best weights when one makes the residual worse.
        let mut best = (f64::INFINITY, w.clone());
        for _ in 0..CHORD_ITERATIONS {
            let rolled = o.rollout_towards_goal(model, &r);
            let mut residual = DMatrix::<f64>::zeros(n + 2, 3);
            for a in 0..3 {
                for k in 0..n {
                    residual[(k, a)] = x[a][k] - rolled.x[a][k];
                }
                residual[(n, a)] = residual[(n - 1, a)] * end_weight;
                residual[(n + 1, a)] =
                    (end_velocity(&x[a], dt) * tau - rolled.end_eta[a]) * end_weight;
            }
            let size = residual.norm_squared();
            if size >= best.0 {
                break;
            }
            best = (size, w.clone());
            let correction = cholesky.solve(&(&design_t * residual - &w * lambda));
            let moved = (design.rows(0, n) * &correction).amax();
            w += correction;
            set(model, &w);
            if moved < CHORD_TOLERANCE {
                best.1 = w.clone();
                break;
            }
        }
        set(model, &best.1);
        Ok(())
    }

    /// Acceleration space (Ijspeert 2013, eq. 2.3 solved for f): the forcing term each sample
    /// needs, from the smoothed positions differentiated twice, regressed onto the features.
    fn fit_accelerations(
        &self,
        model: &mut DmpModel,
        n: usize,
        columns: &[Vec<f64>],
        orientation: Option<&SmoothedOrientation>,
    ) -> Result<(), DmpError> {
        let dt = model.sample_period;
        let tau = model.duration;
        let nb = model.basis.len();
        let mut phi = DMatrix::<f64>::zeros(n, nb);
        let mut features = vec![0.0; nb];
        let mut phases = Vec::with_capacity(n);
        for k in 0..n {
            let s = model.canonical.phase_at(k as f64 * dt, tau);
            phases.push(s);
            model.basis.features(s, &mut features);
            for (i, f) in features.iter().enumerate() {
                phi[(k, i)] = *f;
            }
        }
        let orientation_dims = if orientation.is_some() { 3 } else { 0 };
        let mut targets = DMatrix::<f64>::zeros(n, columns.len() + orientation_dims);
        let (alpha, beta) = (self.gains.alpha_z, self.gains.beta_z);
        for (j, (y, dim)) in columns.iter().zip(&model.dimensions).enumerate() {
            let dy = derivative(y, dt);
            let ddy = derivative(&dy, dt);
            let (y0, g) = (dim.start, dim.goal);
            for k in 0..n {
                let spring = alpha * (beta * (g - y[k]) - tau * dy[k]);
                let f = tau * tau * ddy[k] - spring;
                targets[(k, j)] = match self.formulation {
                    Formulation::Ijspeert2013 => f,
                    Formulation::Pastor2009 => f / (alpha * beta) + (g - y0) * phases[k],
                };
            }
        }
        if let Some(o) = orientation {
            let d1: Vec<Vec<f64>> = o.components.iter().map(|c| derivative(c, dt)).collect();
            let d2: Vec<Vec<f64>> = d1.iter().map(|c| derivative(c, dt)).collect();
            let at = |v: &[Vec<f64>], k: usize| Quaternion::new(v[3][k], v[0][k], v[1][k], v[2][k]);
            let goal = o.goal();
            for k in 0..n {
                let q = o.track[k].into_inner();
                let (omega, domega) =
                    angular_velocity_and_acceleration(&q, &at(&d1, k), &at(&d2, k));
                let err = orientation_error(&goal, &o.track[k]);
                let f = tau * tau * domega - alpha * (beta * err - tau * omega);
                for a in 0..3 {
                    targets[(k, columns.len() + a)] = f[a];
                }
            }
        }
        let phi_t = phi.transpose();
        let weights = self
            .normal_equations(&phi_t, &phi)?
            .0
            .solve(&(&phi_t * targets));
        for (j, dim) in model.dimensions.iter_mut().enumerate() {
            dim.weights = weights.column(j).iter().copied().collect();
        }
        if let Some(o) = model.orientation.as_mut() {
            for a in 0..3 {
                o.weights[a] = weights.column(columns.len() + a).iter().copied().collect();
            }
        }
        Ok(())
    }
}

/// Checks the samples and returns how many there are.
fn validate(samples: &Samples<'_>) -> Result<usize, DmpError> {
    let dt = samples.dt;
    if !(dt > 0.0 && dt.is_finite()) {
        return Err(DmpError::Invalid(format!(
            "sample period must be > 0, got {dt}"
        )));
    }
    let n = samples
        .columns
        .first()
        .map(|c| c.1.len())
        .or(samples.orientation.map(|o| o.len()))
        .ok_or_else(|| DmpError::Invalid("nothing to fit: no columns".into()))?;
    if n < 4 {
        return Err(DmpError::Invalid(format!(
            "a demonstration needs at least 4 samples, got {n}"
        )));
    }
    for (name, col) in samples.columns {
        if col.len() != n {
            return Err(DmpError::Invalid(format!(
                "column `{name}` has {} samples, expected {n}",
                col.len()
            )));
        }
        if let Some(i) = col.iter().position(|v| !v.is_finite()) {
            return Err(DmpError::Invalid(format!(
                "column `{name}` sample {i} is not finite"
            )));
        }
    }
    if let Some(o) = samples.orientation {
        if o.len() != n {
            return Err(DmpError::Invalid(format!(
                "orientation has {} samples, expected {n}",
                o.len()
            )));
        }
        if let Some(i) = o
            .iter()
            .position(|q| !q.coords.iter().all(|c| c.is_finite()))
        {
            return Err(DmpError::Invalid(format!(
                "orientation sample {i} is not finite"
            )));
        }
    }
    Ok(n)
}

/// Velocity at the last sample of a smoothed signal, units per second.
fn end_velocity(y: &[f64], dt: f64) -> f64 {
    let n = y.len();
    (3.0 * y[n - 1] - 4.0 * y[n - 2] + y[n - 3]) / (2.0 * dt)
}

/// The demonstrated orientation after sign continuity and component-wise smoothing.
struct SmoothedOrientation {
    /// Smoothed quaternion components `[x, y, z, w]` (nalgebra's storage order).
    components: [Vec<f64>; 4],
    /// The same, renormalised.
    track: Vec<UnitQuaternion<f64>>,
    dt: f64,
}

/// What a rollout of the orientation alone passed through, in the fit's `x` coordinate.
struct RolledOrientation {
    x: [Vec<f64>; 3],
    /// `η = τ ω` at the last sample.
    end_eta: Vector3<f64>,
}

impl SmoothedOrientation {
    fn new(qs: &[UnitQuaternion<f64>], dt: f64, smoothing: Smoothing) -> Self {
        let mut raw: Vec<Quaternion<f64>> = qs.iter().map(|q| *q.quaternion()).collect();
        make_continuous(&mut raw);
        let components: [Vec<f64>; 4] = std::array::from_fn(|c| {
            let series: Vec<f64> = raw.iter().map(|q| q.coords[c]).collect();
            smooth(&series, dt, smoothing)
        });
        let track = (0..qs.len())
            .map(|k| {
                let c = |i: usize| components[i][k];
                UnitQuaternion::from_quaternion(Quaternion::new(c(3), c(0), c(1), c(2)))
            })
            .collect();
        SmoothedOrientation {
            components,
            track,
            dt,
        }
    }

    fn goal(&self) -> UnitQuaternion<f64> {
        self.track[self.track.len() - 1]
    }

    /// `x_k = −orientation_error(goal, q_k)`, per axis.
    fn towards_goal(&self) -> [Vec<f64>; 3] {
        let goal = self.goal();
        let mut x: [Vec<f64>; 3] = Default::default();
        for q in &self.track {
            push_towards(&mut x, &goal, q);
        }
        x
    }

    /// Rolls `model`'s orientation out (its scalar dimensions left out) at the samples, on
    /// the phase schedule (and features) the responses were integrated with.
    fn rollout_towards_goal(&self, model: &DmpModel, r: &Responses) -> RolledOrientation {
        let alone = DmpModel {
            dimensions: Vec::new(),
            ..model.clone()
        };
        let nb = model.basis.len();
        let h = self.dt / r.substeps as f64;
        let goal = self.goal();
        let mut state = DmpState::new(Arc::new(alone));
        let mut x: [Vec<f64>; 3] = Default::default();
        push_towards(&mut x, &goal, &state.orientation());
        for (step, features) in r.features.chunks_exact(nb).enumerate() {
            state.step_with_features(features, h, &StepInput::default());
            if (step + 1) % r.substeps == 0 {
                push_towards(&mut x, &goal, &state.orientation());
            }
        }
        RolledOrientation {
            x,
            end_eta: state.angular_velocity() * state.tau(),
        }
    }
}

/// Appends `x = −orientation_error(goal, q)` to the three axis series.
fn push_towards(x: &mut [Vec<f64>; 3], goal: &UnitQuaternion<f64>, q: &UnitQuaternion<f64>) {
    let e = orientation_error(goal, q);
    for (axis, value) in x.iter_mut().zip(e.iter()) {
        axis.push(-value);
    }
}
