//! The DMP motion generator every learned skill runs: a Cartesian DMP rollout with, by method,
//! force compensation (seed 000 f-DMP) and constraint-based re-planning (cr-DMP), feeding the
//! admittance reference the impedance controller tracks. p-DMP / f-DMP / cr-DMP are one
//! generator with a `method` parameter.

use std::sync::{Arc, Mutex};

use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3, Vector6};

use super::give_way::GiveWay;
use super::library::FittedSkill;
use super::touch::Touch;
use crate::control::admittance::{Admittance, AdmittanceState};
use crate::dmp::{
    CompensationParams, ContactPhase, DmpError, DmpState, ForceCompensation, GoalRefresh,
    PhaseStopping, ReplanParams, StepInput,
};
use crate::motion::{Gains, MotionGenerator, MotionStatus, Setpoint};
use crate::robot::RobotState;

/// The ablation of seed 000 (Table I): what is added to the plain DMP.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Method {
    /// p-DMP: imitate the demonstrated positions only.
    Position,
    /// f-DMP: plus force compensation with memory (eq. 7–8).
    ForceCompensated,
    /// cr-DMP: plus re-planning on target motion and at first contact (CONDITION 1 and 2).
    CompensatedReplanning,
}

impl Method {
    /// `p`, `f` or `cr`, as written in trees.
    pub fn parse(s: &str) -> Option<Method> {
        match s {
            "p" => Some(Method::Position),
            "f" => Some(Method::ForceCompensated),
            "cr" => Some(Method::CompensatedReplanning),
            _ => None,
        }
    }

    /// `p`, `f` or `cr`: the inverse of [`Method::parse`].
    pub fn as_str(self) -> &'static str {
        match self {
            Method::Position => "p",
            Method::ForceCompensated => "f",
            Method::CompensatedReplanning => "cr",
        }
    }

    /// Whether the method tracks the demonstrated force with compensation (f and cr).
    pub fn compensates(self) -> bool {
        self != Method::Position
    }

    fn replans(self) -> bool {
        self == Method::CompensatedReplanning
    }
}

/// Where the target of a re-planning skill is now (world frame, m). The node that started the
/// motion writes it every tick from the blackboard; the generator reads it every 2T.
#[derive(Clone, Debug, Default)]
pub struct TargetHandle(Arc<Mutex<Option<Vector3<f64>>>>);

impl TargetHandle {
    /// Publishes the target's current position (world frame, m). Blocks only while the
    /// generator reads.
    pub fn set(&self, target: Vector3<f64>) {
        if let Ok(mut t) = self.0.lock() {
            *t = Some(target);
        }
    }

    /// The latest target; never blocks the control loop (`None` if the node holds the lock).
    pub fn get(&self) -> Option<Vector3<f64>> {
        self.0.try_lock().ok().and_then(|t| *t)
    }
}

/// How a DMP motion runs. Defaults: p-DMP at the demonstrated speed, seed 000 parameters.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DmpMotionConfig {
    /// p-, f- or cr-DMP (seed 000's ablation).
    pub method: Method,
    /// Temporal scaling: 2 takes twice as long as the demonstration.
    pub tau: f64,
    /// Force compensation with memory (eq. 7–8); used by f and cr.
    pub compensation: CompensationParams,
    /// Re-planning thresholds δ, ε and the delayed-contact probe; used by cr only.
    pub replan: ReplanParams,
    /// Admittance of eq. 4 between the DMP path and the commanded pose (`None`: the robot's
    /// impedance alone, for free-space skills).
    pub admittance: Option<Admittance>,
    /// Impedance gains sent with every setpoint.
    pub gains: Gains,
    /// Constant pressing force along −z, N (rolling).
    pub press: f64,
    /// The motion fails with `force_limit` above this force norm, N.
    pub max_force: f64,
    /// Success when, after τ, the TCP is within this distance of the goal, m.
    pub tolerance: f64,
    /// Time allowed after τ to get within tolerance before failing with `timeout`, s.
    pub settle_time: f64,
    /// For a cut through to the board: CONDITION 2's shift e_k fades out along z with the
    /// planned depth left above the goal, so the cut still ends on the board (eq. 10 as
    /// such would stop it e_k above it when the item is thicker than the demonstrated one),
    /// and it succeeds only on the board (within 1 mm above the goal's height), not
    /// anywhere within `tolerance` of it.
    pub keep_goal_depth: bool,
    /// Slows the phase while the TCP lags the DMP path (Ijspeert 2013 eq. 2.11); `None`: the
    /// phase runs on regardless.
    pub phase_stopping: Option<PhaseStopping>,
    /// Past τ, command the goal itself instead of rolling the DMP on. The forcing term fades
    /// with the phase, not at τ, and the fit constrains it only up to τ: rolled on, the late
    /// kernels carried cut_off's last sawing stroke 2 cm sideways while the knife was to
    /// settle on the board. Off for the roll skills, whose stroke planner was measured with
    /// the DMP rolled on (holding their goal raised the default ball's final shape error
    /// from 3.9 % to 7.2 %).
    pub hold_goal: bool,
    /// Most the impedance spring may press the tool down, N: the commanded height never
    /// leads the measured one by more than `max_push / K_z` (a force-bounded impedance). A
    /// blade's cutting force grows with its push (Atkins: |F| = √(F_push · G_c·ℓ) while the
    /// crack runs), so bounding the push bounds the whole force whatever the food; the
    /// depth a stroke reaches is then what the food gave, and a stroke the bound held above
    /// its goal ends at τ where it is (with its x/y within `tolerance`). `None`: unbounded.
    pub max_push: Option<f64>,
    /// Past τ, a tool that has stood still (under 1 mm/s) for 0.5 s ends the motion where it
    /// is when its height and its offset across the blade (horizontal, normal to the TCP's x
    /// axis, the edge) are within `tolerance` of the goal, however far along the blade it is: a
    /// saw stroke held in a deep kerf by the flanks' static friction (13 N against the arm's
    /// 1500 N/m spring, 9 mm short along a 10 cm apple's kerf) stops short of its end along
    /// the blade, which costs the cut nothing (the next stroke starts where the knife is),
    /// and it timed out. Off: only the goal ends the motion.
    pub end_when_held_along_blade: bool,
    /// Gives way to a contact force approaching the cell's limit (see [`GiveWay`]); `None`:
    /// pushes on until `max_force` or the safety layer stops it.
    pub give_way: Option<GiveWay>,
    /// Slows the descent near the demonstrated contact until the first touch (see
    /// [`Touch`]); `None`: the path meets the item at whatever speed it has there.
    pub touch: Option<Touch>,
}

/// How long the tool must stand still (under [`STILL_SPEED`]) for a motion held along its
/// blade to end, s: several of the sawing stroke's stick–slip periods.
const STALL_TIME: f64 = 0.5;
/// Speed under which the tool counts as standing still, m/s.
const STILL_SPEED: f64 = 1.0e-3;

impl Default for DmpMotionConfig {
    fn default() -> Self {
        DmpMotionConfig {
            method: Method::Position,
            tau: 1.0,
            compensation: CompensationParams::default(),
            replan: ReplanParams::default(),
            admittance: None,
            gains: Gains::default(),
            press: 0.0,
            max_force: 60.0,
            tolerance: 0.005,
            settle_time: 2.0,
            keep_goal_depth: false,
            phase_stopping: None,
            hold_goal: false,
            max_push: None,
            end_when_held_along_blade: false,
            give_way: None,
            touch: None,
        }
    }
}

/// A running DMP skill.
pub struct DmpMotion {
    name: String,
    skill: Arc<FittedSkill>,
    dmp: DmpState,
    config: DmpMotionConfig,
    compensation: ForceCompensation,
    admittance: Option<(Admittance, AdmittanceState)>,
    target: Option<(TargetHandle, GoalRefresh)>,
    contact: ContactPhase,
    /// Demonstrated contact time scaled by τ, s.
    contact_time: Option<f64>,
    /// Planned height (before the shift) at which the cutting phase began, m.
    cut_start_z: f64,
    since_check: f64,
    elapsed: f64,
    /// How long the tool has stood still past τ, s.
    still_for: f64,
    /// Path time lost to giving way, s.
    given_way: f64,
    /// TCP height at which the item is expected to be touched, m (`None`: no touch to slow
    /// for).
    contact_z: Option<f64>,
    /// The tool has touched something since the motion began.
    touched: bool,
    status: MotionStatus,
    last: Setpoint,
    /// The last virtual force f̂_v, N (telemetry).
    compensation_force: Vector3<f64>,
}

/// What a cut through to the board presses down with past τ, N, as a person presses the
/// blade onto the board to part the last of the item: the DMP's spring alone left apple's
/// last 0.3–0.7 mm uncut. A force, not a goal below the board, so that a stiff
/// position-controlled arm does not drive the blade into the board.
const PRESS_ON_BOARD: f64 = 3.0;

/// How far above its goal height a cut through to the board may end, m: the edge is on the
/// board. Not tighter: a blade through the item can hang ~0.6 mm above the board, held by
/// the kerf's flank friction against the arm's few newtons.
const ON_THE_BOARD: f64 = 1.0e-3;

const X: usize = 0;
const FX: usize = 3;

/// Whether an error `e` (measured − goal, world, m) is within `tolerance` in height and
/// across the blade held at `tcp` (its x axis the edge), whatever it is along the blade.
fn held_along_blade(tcp: &Isometry3<f64>, e: &Vector3<f64>, tolerance: f64) -> bool {
    let edge = tcp.rotation * Vector3::x();
    let across = Vector3::new(-edge.y, edge.x, 0.0);
    let across = if across.norm() > 1e-9 {
        across.normalize()
    } else {
        return false;
    };
    e.z.abs() < tolerance && e.dot(&across).abs() < tolerance
}

impl DmpMotion {
    /// A motion of `skill` from `start` (usually the measured pose) to `goal` (TCP position,
    /// world frame) and `goal_orientation` (the demonstrated end orientation relative to the
    /// start when `None`).
    pub fn new(
        skill: Arc<FittedSkill>,
        start: &Isometry3<f64>,
        goal: Vector3<f64>,
        goal_orientation: Option<UnitQuaternion<f64>>,
        config: DmpMotionConfig,
    ) -> Result<DmpMotion, DmpError> {
        let mut dmp = DmpState::new(skill.model.clone());
        dmp.set_tau_scale(config.tau)?;
        let mut start_v: Vec<f64> = dmp.start().to_vec();
        let mut goal_v: Vec<f64> = dmp.goal().to_vec();
        if start_v.len() < 3 {
            return Err(DmpError::Invalid(format!(
                "skill `{}` has no x, y, z dimensions",
                skill.name
            )));
        }
        let p0 = start.translation.vector;
        for a in 0..3 {
            start_v[X + a] = p0[a];
            goal_v[X + a] = goal[a];
        }
        dmp.restart(&start_v, Some(start.rotation))?;
        dmp.set_goal(&goal_v)?;
        let q_goal = match (&skill.model.orientation, goal_orientation) {
            (_, Some(q)) => q,
            // Keep the demonstrated change of orientation, applied to this start.
            (Some(o), None) => {
                o.goal_quaternion() * o.start_quaternion().inverse() * start.rotation
            }
            (None, None) => start.rotation,
        };
        dmp.set_orientation_goal(q_goal);
        let contact_time = skill.contact_time.map(|t| t * config.tau);
        // The start is placed above the item as the demonstration's was above its own, so the
        // top lies the demonstrated drop below it; the path itself is stretched to the goal.
        let contact_z = config.touch.and(skill.contact_drop).map(|drop| p0.z - drop);
        Ok(DmpMotion {
            name: format!("dmp:{}:{}", skill.name, config.method.as_str()),
            compensation: ForceCompensation::new(config.compensation),
            admittance: config.admittance.map(|a| (a, AdmittanceState::default())),
            target: None,
            contact: ContactPhase::Reaching,
            contact_time,
            cut_start_z: 0.0,
            since_check: 0.0,
            elapsed: 0.0,
            still_for: 0.0,
            given_way: 0.0,
            contact_z,
            touched: false,
            status: MotionStatus::Running { progress: 0.0 },
            last: Setpoint::hold(*start, config.gains),
            compensation_force: Vector3::zeros(),
            skill,
            dmp,
            config,
        })
    }

    /// Re-plans on `target` (CONDITION 1) when the method is cr: the goal follows the target's
    /// displacement from `initial` once it exceeds δ.
    #[must_use]
    pub fn with_target(mut self, handle: TargetHandle, initial: Vector3<f64>) -> Self {
        self.target = Some((
            handle,
            GoalRefresh::new(initial, self.config.replan.goal_threshold),
        ));
        self
    }

    /// Scales the forcing term of dimension `name` (seed 001's slicing amplitude).
    #[must_use]
    pub fn with_forcing_scale(mut self, name: &str, scale: f64) -> Self {
        if let Some(i) = self.skill.model.dimension_index(name) {
            self.dmp.set_forcing_scale(i, scale);
        }
        self
    }

    /// The DMP's goal position now (after any re-planning), m.
    pub fn goal(&self) -> Vector3<f64> {
        let g = self.dmp.goal();
        Vector3::new(g[X], g[X + 1], g[X + 2])
    }

    /// The compensation force f̂_v of the last step, N.
    pub fn compensation_force(&self) -> Vector3<f64> {
        self.compensation_force
    }

    /// The DMP's position and velocity now; past τ its goal, at rest, when the motion holds
    /// it (`hold_goal`).
    fn planned(&self) -> (Vector3<f64>, Vector3<f64>) {
        if self.config.hold_goal && self.dmp.time() >= self.dmp.tau() {
            return (self.goal(), Vector3::zeros());
        }
        let y = self.dmp.position();
        let p = Vector3::new(y[X], y[X + 1], y[X + 2]);
        let v = Vector3::new(
            self.dmp.velocity(X),
            self.dmp.velocity(X + 1),
            self.dmp.velocity(X + 2),
        );
        (p, v)
    }

    /// The demonstrated force trend f'_y as a force the tool exerts (the demo records what
    /// the environment exerted, hence the sign), N/s.
    fn force_trend(&self) -> Vector3<f64> {
        if self.skill.model.dimensions.len() < FX + 3 {
            return Vector3::zeros();
        }
        -Vector3::new(
            self.dmp.velocity(FX),
            self.dmp.velocity(FX + 1),
            self.dmp.velocity(FX + 2),
        )
    }

    /// The demonstrated force f_y as the DMP reproduces it now: what the environment exerted
    /// on the tool in the demonstration (the convention of `RobotState::wrench`), N. None
    /// past τ, while the motion settles on its goal: there the DMP's spring-damper only
    /// carries on the momentum of the last fitted force swings, which nobody demonstrated.
    fn demonstrated_force(&self) -> Vector3<f64> {
        if self.skill.model.dimensions.len() < FX + 3 || self.dmp.time() >= self.dmp.tau() {
            return Vector3::zeros();
        }
        let y = self.dmp.position();
        Vector3::new(y[FX], y[FX + 1], y[FX + 2])
    }

    /// The CONDITION 2 shift now: e_k, with its z part fading as the cut nears its goal depth
    /// when the cut must end on the board.
    fn shift(&self) -> Vector3<f64> {
        match self.contact {
            ContactPhase::Reaching => Vector3::zeros(),
            ContactPhase::Probing { extended } => Vector3::new(0.0, 0.0, -extended),
            ContactPhase::Cutting { shift } => {
                if self.config.keep_goal_depth {
                    // Faded by the depth still planned above the goal, not by time: the cut's
                    // height profile is scaled to the item, so the path never dips below the
                    // goal (the board) while the demonstration lingers just above it.
                    let goal = self.goal().z;
                    let span = self.cut_start_z - goal;
                    let fade = if span.abs() > 1e-9 {
                        ((self.planned().0.z - goal) / span).clamp(0.0, 1.0)
                    } else {
                        0.0
                    };
                    Vector3::new(shift.x, shift.y, shift.z * fade)
                } else {
                    shift
                }
            }
        }
    }

    fn fail(&mut self, state: &RobotState, reason: String) -> Setpoint {
        self.status = MotionStatus::Failed(reason);
        self.last = Setpoint::hold(state.tcp, self.config.gains);
        self.last
    }

    /// CONDITION 2: the reach/cut split at first contact. Returns whether the DMP advances.
    fn split_at_contact(
        &mut self,
        state: &RobotState,
        force: f64,
        dt: f64,
    ) -> Result<bool, String> {
        let Some(ts) = self.contact_time else {
            return Ok(true);
        };
        let eps = self.config.replan.contact_threshold;
        let measured = state.tcp.translation.vector;
        match self.contact {
            ContactPhase::Reaching if force > eps => {
                // Early touch: skip the rest of the reach, then shift the cut to start here.
                while self.dmp.time() < ts {
                    self.dmp.step(dt, &StepInput::default());
                }
                self.contact = ContactPhase::Cutting {
                    shift: measured - self.planned().0,
                };
                self.cut_start_z = self.planned().0.z;
                Ok(true)
            }
            ContactPhase::Reaching if self.dmp.time() >= ts => {
                self.contact = ContactPhase::Probing { extended: 0.0 };
                Ok(false)
            }
            ContactPhase::Reaching | ContactPhase::Cutting { .. } => Ok(true),
            ContactPhase::Probing { .. } if force > eps => {
                self.contact = ContactPhase::Cutting {
                    shift: measured - self.planned().0,
                };
                self.cut_start_z = self.planned().0.z;
                Ok(true)
            }
            ContactPhase::Probing { extended } => {
                let extended = extended + self.config.replan.probe_speed * dt;
                if extended > self.config.replan.max_probe {
                    return Err(format!(
                        "no_contact: nothing touched within {:.0} mm past the demonstrated contact",
                        self.config.replan.max_probe * 1e3
                    ));
                }
                self.contact = ContactPhase::Probing { extended };
                Ok(false)
            }
        }
    }
}

impl MotionGenerator for DmpMotion {
    fn step(&mut self, state: &RobotState, dt: f64) -> Setpoint {
        if !self.status.is_running() {
            return self.last;
        }
        self.elapsed += dt;
        let measured = state.tcp.translation.vector;
        let f_e = Vector3::new(state.wrench[0], state.wrench[1], state.wrench[2]);
        let force = f_e.norm();
        if force > self.config.max_force {
            return self.fail(
                state,
                format!("force_limit: {force:.1} N > {:.1} N", self.config.max_force),
            );
        }
        self.touched |= force > self.config.replan.contact_threshold;
        let share = self.config.give_way.map_or(1.0, |g| g.share(force));
        if let Some(g) = self.config.give_way {
            self.given_way += (1.0 - share) * dt;
            if self.given_way > g.patience {
                return self.fail(
                    state,
                    format!(
                        "held_back: the item pushed back with {force:.1} N, past the {:.1} N \
                         the skill gives way from, for {:.1} s of its path: it needs more force \
                         than the skill may apply",
                        g.onset, g.patience
                    ),
                );
            }
        }
        let method = self.config.method;
        if method.replans() {
            // CONDITION 1, checked at the DMP re-activation period 2T.
            self.since_check += dt;
            if self.since_check >= 2.0 * self.config.compensation.period {
                self.since_check = 0.0;
                if let Some((handle, refresh)) = self.target.as_mut() {
                    if let Some(shift) = handle.get().and_then(|t| refresh.check(&t)) {
                        let goal = self.goal() + shift;
                        for a in 0..3 {
                            self.dmp.set_goal_component(X + a, goal[a]);
                        }
                    }
                }
            }
        }
        let advance = if method.replans() {
            match self.split_at_contact(state, force, dt) {
                Ok(advance) => advance,
                Err(reason) => return self.fail(state, reason),
            }
        } else {
            true
        };
        let touch_share = match (self.config.touch, self.contact_z, self.touched) {
            (Some(touch), Some(z), false) => {
                let (p, v) = self.planned();
                touch.share(p.z - z, -v.z)
            }
            _ => 1.0,
        };
        if advance && share > 0.0 {
            let (planned, _) = self.planned();
            let slowdown = self.config.phase_stopping.map_or(1.0, |p| {
                p.slowdown((planned + self.shift() - measured).norm())
            });
            // Giving way and the touch slow the path in time, not only its phase: it waits.
            self.dmp.step(
                dt * share.min(touch_share),
                &StepInput {
                    slowdown,
                    ..StepInput::default()
                },
            );
        }
        let (mut p_y, mut v_y) = self.planned();
        p_y += self.shift();
        v_y *= touch_share;
        if let ContactPhase::Probing { .. } = self.contact {
            v_y = Vector3::new(0.0, 0.0, -self.config.replan.probe_speed);
        }
        let (exerted, demonstrated) = if method.compensates() {
            let trend = self.force_trend();
            let f_hat = self.compensation.update(dt, &(p_y - measured), &trend);
            (f_hat, self.demonstrated_force())
        } else {
            (Vector3::zeros(), Vector3::zeros())
        };
        self.compensation_force = exerted;
        // Eq. 4's desired force f_d, as the sensor should read it: the demonstrated force f_y
        // less the reaction to the compensation f̂_v the tool exerts. Seed 000 §III-B3: as the
        // remembered error shrinks, "the desired force shape approaches that of f_y(t)";
        // f̂_v alone (±4 N, its Fig. 2) carries no shape of the demonstration. p-DMP desires
        // no force: it only yields to contact.
        let (mut p_ref, mut v_ref) = match self.admittance.as_mut() {
            Some((law, state)) => {
                let e = law.step(state, &(demonstrated - exerted), &f_e, dt);
                (p_y - e, v_y - state.rate)
            }
            None => (p_y, v_y),
        };
        let mut held_up = false;
        if let Some(push) = self.config.max_push {
            let lowest = measured.z - push / self.config.gains.translational.z;
            if p_ref.z < lowest {
                // The reference rides with the tool, so the damper adds no push either.
                p_ref.z = lowest;
                v_ref.z = state.tcp_twist[2];
                held_up = true;
            }
        }
        if share < 1.0 {
            p_ref = measured + (p_ref - measured) * share;
            v_ref *= share;
        }
        let w = self.dmp.angular_velocity();
        let mut sp = Setpoint::hold(
            Isometry3::from_parts(Translation3::from(p_ref), self.dmp.orientation()),
            self.config.gains,
        );
        sp.twist = Vector6::new(v_ref.x, v_ref.y, v_ref.z, w.x, w.y, w.z);
        sp.wrench[2] = -self.config.press;
        self.last = sp;

        let tau = self.dmp.tau();
        let probing_allowance = self.config.replan.max_probe / self.config.replan.probe_speed;
        if self.dmp.time() >= tau {
            let end_shift = match self.contact {
                ContactPhase::Cutting { shift } if self.config.keep_goal_depth => {
                    Vector3::new(shift.x, shift.y, 0.0)
                }
                ContactPhase::Cutting { shift } => shift,
                _ => Vector3::zeros(),
            };
            let target = self.goal() + end_shift;
            if self.config.keep_goal_depth {
                sp.wrench[2] -= PRESS_ON_BOARD;
                self.last = sp;
            }
            let miss = (measured - target).norm();
            // A cut through to the board ends on the board: anywhere within the tolerance
            // above it, the edge can stop on the last ligament of a firm item.
            if state.tcp_twist.fixed_rows::<3>(0).norm() < STILL_SPEED {
                self.still_for += dt;
            } else {
                self.still_for = 0.0;
            }
            let reached = if self.config.keep_goal_depth {
                (measured - target).xy().norm() < self.config.tolerance
                    && measured.z - target.z < ON_THE_BOARD
            } else {
                miss < self.config.tolerance
                    || (held_up && (measured - target).xy().norm() < self.config.tolerance)
                    || (self.config.end_when_held_along_blade
                        && self.still_for >= STALL_TIME
                        && held_along_blade(
                            &state.tcp,
                            &(measured - target),
                            self.config.tolerance,
                        ))
            };
            if reached {
                self.status = MotionStatus::Succeeded;
            } else if self.elapsed
                > tau + self.config.settle_time + probing_allowance + self.given_way
            {
                return self.fail(
                    state,
                    format!(
                        "timeout: {:.1} mm from the goal {:.1} s after the motion's end",
                        miss * 1e3,
                        self.config.settle_time
                    ),
                );
            } else {
                self.status = MotionStatus::Running { progress: 1.0 };
            }
        } else {
            self.status = MotionStatus::Running {
                progress: self.dmp.progress(),
            };
        }
        sp
    }

    fn status(&self) -> MotionStatus {
        self.status.clone()
    }

    fn name(&self) -> &str {
        &self.name
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_tool_held_along_its_blade_is_told_by_its_height_and_its_offset_across_the_blade() {
        // Edge along world x (the TCP's x axis), then turned 90° about z: along world y.
        let along_x = Isometry3::identity();
        let along_y = Isometry3::from_parts(
            Translation3::identity(),
            UnitQuaternion::from_axis_angle(&Vector3::z_axis(), std::f64::consts::FRAC_PI_2),
        );
        let tol = 0.01;
        // 12 mm short along the blade, 1 mm high, 0.5 mm off the cut plane: held, not lost.
        let short = Vector3::new(0.012, 0.0005, 0.001);
        assert!(held_along_blade(&along_x, &short, tol));
        // The same error with the blade along y is 12 mm across the blade: not held.
        assert!(!held_along_blade(&along_y, &short, tol));
        assert!(held_along_blade(
            &along_y,
            &Vector3::new(0.0005, 0.05, 0.0),
            tol
        ));
        // Too high, or too far off the cut plane.
        assert!(!held_along_blade(
            &along_x,
            &Vector3::new(0.0, 0.0, 0.012),
            tol
        ));
        assert!(!held_along_blade(
            &along_x,
            &Vector3::new(0.0, -0.011, 0.0),
            tol
        ));
    }
}
