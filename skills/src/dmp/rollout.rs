//! Integrating a learned DMP: the state of one rollout (phase, positions, velocities and
//! orientation), stepped at the control rate without allocating, with temporal scaling, start
//! and goal changes at any time, coupling terms and phase stopping.

use std::sync::Arc;

use nalgebra::{UnitQuaternion, Vector3};

use super::model::{DmpModel, Formulation};
use super::quaternion::orientation_error;
use super::DmpError;

/// Longest integration step of a sampled rollout, s: [`DmpState::rollout`] sub-steps a
/// coarser sampling period, so a 100 Hz rollout follows the same path as the 1 kHz control
/// loop that runs the skill, and the fit's position-space model predicts both.
pub const MAX_STEP: f64 = 1e-3;

/// One semi-implicit Euler step of a transformation system, `τ ż = spring + drive`, `τ ẏ = z`,
/// with `spring = α_z(β_z(g − y) − z)` evaluated by the caller and `inv_tau` = 1/τ; returns ż.
pub(super) fn transformation_step(
    y: &mut f64,
    z: &mut f64,
    spring: f64,
    drive: f64,
    inv_tau: f64,
    dt: f64,
) -> f64 {
    let dz = (spring + drive) * inv_tau;
    *z += dz * dt;
    *y += *z * inv_tau * dt;
    dz
}

/// What perturbs one integration step; `StepInput::default()` is an unperturbed step.
#[derive(Clone, Copy, Debug, Default)]
pub struct StepInput<'a> {
    /// Coupling terms `C_t` (seed 000 eq. 5), one per scalar dimension, added to `τ ż`
    /// (units of the dimension per τ²). `None` or empty: no coupling.
    pub coupling: Option<&'a [f64]>,
    /// Coupling term of the orientation, added to `τ η̇`.
    pub rotational_coupling: Option<Vector3<f64>>,
    /// Phase-stopping slowdown factor ≥ 1 (see [`super::PhaseStopping`]); 0 or 1: none.
    pub slowdown: f64,
}

/// One rollout of a [`DmpModel`].
#[derive(Clone, Debug)]
pub struct DmpState {
    model: Arc<DmpModel>,
    /// Temporal scaling factor: 1 replays the demonstrated timing, 2 is twice as slow.
    tau_scale: f64,
    time: f64,
    phase: f64,
    start: Vec<f64>,
    goal: Vec<f64>,
    /// Forcing-term amplitude factor per dimension (Ijspeert 2013).
    amplitude: Vec<f64>,
    /// Extra forcing-term gain per dimension (seed 001's φ_j; 1 by default).
    forcing_scale: Vec<f64>,
    y: Vec<f64>,
    z: Vec<f64>,
    acceleration: Vec<f64>,
    q: UnitQuaternion<f64>,
    q_start: UnitQuaternion<f64>,
    q_goal: UnitQuaternion<f64>,
    eta: Vector3<f64>,
    angular_acceleration: Vector3<f64>,
    features: Vec<f64>,
}

impl DmpState {
    /// A rollout from the demonstrated start towards the demonstrated goal at scale 1.
    pub fn new(model: Arc<DmpModel>) -> Self {
        let start: Vec<f64> = model.dimensions.iter().map(|d| d.start).collect();
        let goal: Vec<f64> = model.dimensions.iter().map(|d| d.goal).collect();
        let n = start.len();
        let (q_start, q_goal) = match &model.orientation {
            Some(o) => (o.start_quaternion(), o.goal_quaternion()),
            None => (UnitQuaternion::identity(), UnitQuaternion::identity()),
        };
        let mut state = DmpState {
            features: vec![0.0; model.basis.len()],
            tau_scale: 1.0,
            time: 0.0,
            phase: 1.0,
            y: start.clone(),
            start,
            goal,
            amplitude: vec![1.0; n],
            forcing_scale: vec![1.0; n],
            z: vec![0.0; n],
            acceleration: vec![0.0; n],
            q: q_start,
            q_start,
            q_goal,
            eta: Vector3::zeros(),
            angular_acceleration: Vector3::zeros(),
            model,
        };
        state.update_amplitudes();
        state
    }

    /// The model being rolled out.
    pub fn model(&self) -> &DmpModel {
        &self.model
    }

    /// Sets the temporal scaling factor (> 0); may change mid-rollout.
    pub fn set_tau_scale(&mut self, scale: f64) -> Result<(), DmpError> {
        if !(scale > 0.0 && scale.is_finite()) {
            return Err(DmpError::Invalid(format!("tau must be > 0, got {scale}")));
        }
        self.tau_scale = scale;
        Ok(())
    }

    /// Temporal scaling factor: 1 replays the demonstrated timing, 2 is twice as slow.
    pub fn tau_scale(&self) -> f64 {
        self.tau_scale
    }

    /// The time constant τ = demonstrated duration × scale, s.
    pub fn tau(&self) -> f64 {
        self.model.duration * self.tau_scale
    }

    /// Restarts the rollout at rest at `start` (and `orientation`, when the model has one):
    /// phase 1, time 0. The start is also y₀ of the forcing-term scaling.
    pub fn restart(
        &mut self,
        start: &[f64],
        orientation: Option<UnitQuaternion<f64>>,
    ) -> Result<(), DmpError> {
        self.check_len(start, "start")?;
        self.start.copy_from_slice(start);
        self.y.copy_from_slice(start);
        self.z.iter_mut().for_each(|z| *z = 0.0);
        self.acceleration.iter_mut().for_each(|a| *a = 0.0);
        if let Some(q) = orientation {
            self.q_start = q;
            self.q = q;
        }
        self.eta = Vector3::zeros();
        self.angular_acceleration = Vector3::zeros();
        self.time = 0.0;
        self.phase = 1.0;
        self.update_amplitudes();
        Ok(())
    }

    /// Changes y₀ of the forcing-term scaling without moving the state (a re-plan from the
    /// current pose keeps continuity of position and velocity).
    pub fn set_start(&mut self, start: &[f64]) -> Result<(), DmpError> {
        self.check_len(start, "start")?;
        self.start.copy_from_slice(start);
        self.update_amplitudes();
        Ok(())
    }

    /// Moves the goal; allowed at any time, the attractor pulls towards the new goal from the
    /// next step on.
    pub fn set_goal(&mut self, goal: &[f64]) -> Result<(), DmpError> {
        self.check_len(goal, "goal")?;
        if let Some(i) = goal.iter().position(|g| !g.is_finite()) {
            return Err(DmpError::Invalid(format!(
                "goal component {i} is not finite"
            )));
        }
        self.goal.copy_from_slice(goal);
        self.update_amplitudes();
        Ok(())
    }

    /// Sets one goal component (dimension index `i`).
    pub fn set_goal_component(&mut self, i: usize, value: f64) {
        if let Some(g) = self.goal.get_mut(i) {
            *g = value;
            self.update_amplitudes();
        }
    }

    /// Multiplies dimension `i`'s forcing term by `scale` (seed 001's slicing parameters φ:
    /// the stroke amplitude of a sawing DoF scales with it). Out-of-range `i` is ignored.
    pub fn set_forcing_scale(&mut self, i: usize, scale: f64) {
        if let Some(k) = self.forcing_scale.get_mut(i) {
            *k = scale;
        }
    }

    /// Moves the orientation goal (world frame); like [`DmpState::set_goal`], from the next
    /// step on. No effect on a model without orientation.
    pub fn set_orientation_goal(&mut self, goal: UnitQuaternion<f64>) {
        self.q_goal = goal;
    }

    fn check_len(&self, v: &[f64], what: &str) -> Result<(), DmpError> {
        if v.len() != self.y.len() {
            return Err(DmpError::Invalid(format!(
                "{what} has {} components, the DMP has {} dimensions ({})",
                v.len(),
                self.y.len(),
                self.model.dimension_names().collect::<Vec<_>>().join(",")
            )));
        }
        Ok(())
    }

    fn update_amplitudes(&mut self) {
        for (i, d) in self.model.dimensions.iter().enumerate() {
            let demo = d.goal - d.start;
            self.amplitude[i] =
                if self.model.formulation == Formulation::Ijspeert2013 && d.amplitude_scaling {
                    (self.goal[i] - self.start[i]) / demo
                } else {
                    1.0
                };
        }
    }

    /// Advances the rollout by `dt` seconds (semi-implicit Euler for the transformation
    /// system, exact exponential map for the orientation and the phase).
    pub fn step(&mut self, dt: f64, input: &StepInput<'_>) {
        let mut features = std::mem::take(&mut self.features);
        self.model.basis.features(self.phase, &mut features);
        self.step_with_features(&features, dt, input);
        self.features = features;
    }

    /// [`DmpState::step`] with the basis features of the current phase already evaluated
    /// (the fit replays one phase schedule many times).
    pub(super) fn step_with_features(&mut self, features: &[f64], dt: f64, input: &StepInput<'_>) {
        let tau = self.tau();
        let inv_tau = 1.0 / tau;
        let model = &*self.model;
        let (alpha, beta) = (model.gains.alpha_z, model.gains.beta_z);
        let coupling = input.coupling.unwrap_or(&[]);
        for (i, d) in model.dimensions.iter().enumerate() {
            let f: f64 = d.weights.iter().zip(features).map(|(w, x)| w * x).sum();
            let spring = alpha * (beta * (self.goal[i] - self.y[i]) - self.z[i]);
            let forcing = match model.formulation {
                Formulation::Ijspeert2013 => self.amplitude[i] * f,
                Formulation::Pastor2009 => {
                    alpha * beta * (f - (self.goal[i] - self.start[i]) * self.phase)
                }
            };
            let coupling = coupling.get(i).copied().unwrap_or(0.0);
            let dz = transformation_step(
                &mut self.y[i],
                &mut self.z[i],
                spring,
                forcing + coupling,
                inv_tau,
                dt,
            );
            self.acceleration[i] = dz * inv_tau;
        }
        if let Some(o) = &model.orientation {
            let mut f = Vector3::zeros();
            for a in 0..3 {
                f[a] = o.weights[a].iter().zip(features).map(|(w, x)| w * x).sum();
            }
            let err = orientation_error(&self.q_goal, &self.q);
            let coupling = input.rotational_coupling.unwrap_or_else(Vector3::zeros);
            let deta = (alpha * (beta * err - self.eta) + f + coupling) / tau;
            self.eta += deta * dt;
            self.angular_acceleration = deta / tau;
            self.q = UnitQuaternion::from_scaled_axis(self.eta * (dt / tau)) * self.q;
            self.q.renormalize_fast();
        }
        self.phase = model
            .canonical
            .step(self.phase, dt, tau, input.slowdown.max(1.0));
        self.time += dt;
    }

    /// Time since the (re)start, s.
    pub fn time(&self) -> f64 {
        self.time
    }

    /// Phase s ∈ (0, 1].
    pub fn phase(&self) -> f64 {
        self.phase
    }

    /// Progress of the phase, 0 at the start and 1 when it has decayed to 1 % (t = τ unperturbed).
    pub fn progress(&self) -> f64 {
        (self.phase.ln() / -self.model.canonical.alpha).clamp(0.0, 1.0)
    }

    /// Current value y of every scalar dimension, in model order and each in its column's
    /// unit (m for `x`, `y`, `z`).
    pub fn position(&self) -> &[f64] {
        &self.y
    }

    /// dy/dt, units per second.
    pub fn velocity(&self, i: usize) -> f64 {
        self.z[i] / self.tau()
    }

    /// d²y/dt² of the last step, units per second².
    pub fn acceleration(&self, i: usize) -> f64 {
        self.acceleration[i]
    }

    /// Current goal g per scalar dimension, in model order.
    pub fn goal(&self) -> &[f64] {
        &self.goal
    }

    /// Current start y₀ of the forcing-term scaling per scalar dimension, in model order.
    pub fn start(&self) -> &[f64] {
        &self.start
    }

    /// Current orientation (world frame). A model without one holds its start orientation
    /// (identity unless [`DmpState::restart`] was given one).
    pub fn orientation(&self) -> UnitQuaternion<f64> {
        self.q
    }

    /// Current orientation goal (world frame).
    pub fn orientation_goal(&self) -> UnitQuaternion<f64> {
        self.q_goal
    }

    /// Angular velocity, world frame, rad/s.
    pub fn angular_velocity(&self) -> Vector3<f64> {
        self.eta / self.tau()
    }

    /// Angular acceleration of the last step, rad/s².
    pub fn angular_acceleration(&self) -> Vector3<f64> {
        self.angular_acceleration
    }

    /// Shifts the current position by `offset` without changing velocities (used when a
    /// re-plan translates the remaining path, seed 000 eq. 10).
    pub fn translate(&mut self, offset: &[f64]) {
        for (y, o) in self.y.iter_mut().zip(offset) {
            *y += o;
        }
    }
}
