//! `Cell`: the simulated kitchen cell the trees run in. It owns the Rapier world, the arm, the
//! tool, table and board, the material models and the sensors, and runs the 1 kHz control
//! loop: generator → setpoint → safety clamp → impedance → torques → Rapier step → contact
//! models → sensors → safety check.
//!
//! Material models are registered as `ContactModel`s and stepped every control step in a
//! fixed order (the furniture contact first, then the models in the order they were added);
//! `Cell::add_contact_model` returns a typed `ModelHandle<M>` that gives the model back as
//! `&M` (an `Any` downcast), e.g. for the dough heightfield in a report.

use std::any::Any;
use std::marker::PhantomData;

use nalgebra::{Isometry3, Vector3};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rapier3d::geometry::ColliderHandle;
use rapier3d::pipeline::PhysicsWorld;
use sous_engine::{World, WorldError};
use sous_skills::control::{ArmMeasurement, CartesianImpedance, TorqueLimits};
use sous_skills::{
    Gains, JointVector, MotionGenerator, MotionStatus, Robot, RobotError, RobotState, Setpoint, DOF,
};

use crate::arm::chain::ChainDynamics;
use crate::arm::dynamics::ArmInertia;
use crate::arm::kinematics::{ArmFrames, Kinematics, PointJacobian};
use crate::arm::multibody::{from_vector, to_vector, ArmMultibody, MultibodyError};
use crate::arm::panda::ArmModel;
use crate::cell_camera::CellCamera;
use crate::contact::{wrench_at, ContactModel, ToolShape, ToolState, Wrench};
use crate::dough::{DoughConfig, DoughSheet};
use crate::food::CuttingBoard;
use crate::safety::Safety;
use crate::scene::{ArmIntegrator, Scene};
use crate::sensors::FtSensor;
use crate::tools::Tool;
use crate::world::{BoardBody, Furniture, Table};

/// A safety stop clears only once the contact force is below this fraction of the limit…
const RECOVERY_FORCE_FRACTION: f64 = 0.2;
/// …and the TCP has (nearly) come to rest: this fraction of the speed limit.
const RECOVERY_SPEED_FRACTION: f64 = 0.1;

/// Control period, s (1 kHz, as the Panda's torque interface).
pub const CONTROL_DT: f64 = 1e-3;

/// Gravity, world frame, m/s².
pub(crate) const GRAVITY: Vector3<f64> = Vector3::new(0.0, 0.0, -9.81);

/// Damping of the pseudo-inverse in the nullspace projector (see `CartesianImpedance`): small
/// enough that posture torques barely leak into the task (the stiffness test measures F/K to
/// 5 %), non-zero so the projector stays bounded at singularities.
const PINV_DAMPING: f64 = 0.01;

/// Time the arm needs to take its push off after a stop, s: the torque-rate limit (1 N·m per
/// ms) lets the joint torques change by ~10 N·m in this time. The force monitor trips when the
/// force would cross its limit within it at its current rate.
const STOP_TIME: f64 = 0.01;
/// Control steps the force rate is measured over: the stop time. A one-step difference read
/// Coulomb friction reversing at every sawing stroke (the magnitude dips and climbs back to
/// the same value within a few ms) as a force about to grow tenfold, and stopped cuts at
/// 13 N of a 30 N limit; over the stop time the dip and the climb cancel, while a force
/// that keeps growing shows the same rate as before.
const RATE_WINDOW: usize = 10;

/// A contact model the cell steps, reachable again by its concrete type.
trait RegisteredModel: ContactModel + Any {
    fn as_any(&self) -> &dyn Any;
    fn as_any_mut(&mut self) -> &mut dyn Any;
}

impl<T: ContactModel + Any> RegisteredModel for T {
    fn as_any(&self) -> &dyn Any {
        self
    }
    fn as_any_mut(&mut self) -> &mut dyn Any {
        self
    }
}

/// A typed handle to a contact model added to a cell: `cell.contact_model(handle)` gives the
/// model back as `&M` (e.g. the dough heightfield for a report).
pub struct ModelHandle<M> {
    index: usize,
    _model: PhantomData<fn() -> M>,
}

impl<M> Clone for ModelHandle<M> {
    fn clone(&self) -> Self {
        *self
    }
}
impl<M> Copy for ModelHandle<M> {}

/// Why a cell could not be built or advanced.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum CellError {
    /// The scene's `arm.initial_joints` puts a joint outside the arm model's limits.
    #[error("initial joint {joint} = {value} rad is outside its limits [{min}, {max}]")]
    JointOutOfRange {
        /// Joint number, 1…7.
        joint: usize,
        /// The scene's angle, rad.
        value: f64,
        /// Lower limit, rad.
        min: f64,
        /// Upper limit, rad.
        max: f64,
    },
    /// Rapier could not build the arm.
    #[error(transparent)]
    Multibody(#[from] MultibodyError),
    /// The `dough:` section could not be turned into a dough sheet.
    #[error("dough: {0}")]
    Dough(String),
    /// The scene's camera could not be set up.
    #[error("camera: {0}")]
    Camera(String),
    /// The `items:` could not be put on the board.
    #[error("items: {0}")]
    Food(String),
    /// The arm's integrator cannot run this cell.
    #[error("arm: {0}")]
    Integrator(String),
}

/// The scene's tool, the arm's kinematics to its TCP and the links' inertias with the tool's
/// merged into link 7 (in DH frame 7, where it rides).
pub(crate) fn arm_with_tool(scene: &Scene, model: &ArmModel) -> (Tool, Kinematics, ArmInertia) {
    let tool = Tool::new(scene.tool.shape(), scene.tool.mass(), scene.tool.offset());
    let kinematics = Kinematics::new(model.clone(), scene.arm.base.isometry(), tool.tcp_in_flange);
    let mut tool_in_link7 = tool.inertia_in_flange();
    tool_in_link7.com = kinematics.flange_in_link7() * tool_in_link7.com;
    let mut links = model.links;
    links[DOF - 1] = links[DOF - 1].combined(&tool_in_link7);
    (tool, kinematics, ArmInertia { links })
}

/// An empty Rapier world stepped as the cell steps it: gravity, one 1 ms step per control
/// step.
pub(crate) fn physics_world() -> PhysicsWorld {
    let mut physics = PhysicsWorld::new();
    physics.gravity = to_vector(&GRAVITY);
    physics.integration_parameters.dt = CONTROL_DT;
    // One solver substep: at 1 kHz the arm needs no substepping (no stacks to settle), and
    // each substep rebuilds the multibody mass matrix, the bulk of a step's cost.
    physics.integration_parameters.num_solver_iterations = 1;
    // Clustering merges contact manifolds for the solver and leaves the per-point impulses of
    // the pair's manifolds unwritten; the F/T sensor reads those.
    physics.integration_parameters.contact_clustering = false;
    physics
}

/// Builds a [`Cell`] from a scene.
pub struct CellBuilder {
    scene: Scene,
    model: ArmModel,
    models: Vec<Box<dyn RegisteredModel>>,
    obstacles: Vec<(Vector3<f64>, Isometry3<f64>)>,
}

impl CellBuilder {
    /// Replaces the arm model (the Panda by default).
    #[must_use]
    pub fn arm_model(mut self, model: ArmModel) -> Self {
        self.model = model;
        self
    }

    /// Registers a contact model; models are stepped in the order they were added.
    #[must_use]
    pub fn contact_model<M: ContactModel + Any>(mut self, model: M) -> Self {
        self.models.push(Box::new(model));
        self
    }

    /// Adds a fixed rigid box (half extents in m, centre pose in the world) that the tool meets
    /// through Rapier's contact solver, e.g. a pot or a wall; the F/T sensor reads that contact.
    #[must_use]
    pub fn obstacle(mut self, half_extents: Vector3<f64>, pose: Isometry3<f64>) -> Self {
        self.obstacles.push((half_extents, pose));
        self
    }

    /// The cell at t = 0: the arm at the scene's initial joints, holding its TCP pose with the
    /// scene's gains; furniture and camera as the scene has them; the builder's contact models
    /// stepped first, then the scene's dough and food.
    pub fn build(self) -> Result<Cell, CellError> {
        let scene = self.scene;
        let model = self.model;
        let q0 = JointVector::from(scene.arm.initial_joints);
        for i in 0..DOF {
            if q0[i] < model.q_min[i] || q0[i] > model.q_max[i] {
                return Err(CellError::JointOutOfRange {
                    joint: i + 1,
                    value: q0[i],
                    min: model.q_min[i],
                    max: model.q_max[i],
                });
            }
        }
        let (tool, kinematics, inertia) = arm_with_tool(&scene, &model);
        let flange_in_link7 = kinematics.flange_in_link7();
        let links = inertia.links;
        if scene.arm.integrator == ArmIntegrator::Chain && !self.obstacles.is_empty() {
            return Err(CellError::Integrator(
                "`integrator: chain` has no Rapier contact on the tool, so it cannot meet the \
                 cell's rigid obstacles: use `integrator: rapier`"
                    .into(),
            ));
        }
        let chain = (scene.arm.integrator == ArmIntegrator::Chain).then_some(ChainDynamics {
            links,
            armature: model.armature,
            damping: model.joint_damping,
        });

        let mut physics = physics_world();
        let arm = ArmMultibody::insert(&mut physics, &kinematics, &inertia.links, &q0)?;
        let tool_collider = physics.colliders.insert_with_parent(
            tool.collider(&flange_in_link7),
            arm.links[DOF - 1],
            &mut physics.bodies,
        );
        for (half, pose) in &self.obstacles {
            physics.colliders.insert(
                rapier3d::geometry::ColliderBuilder::cuboid(half.x, half.y, half.z)
                    .position(crate::arm::multibody::to_pose(pose))
                    .friction(0.3),
            );
        }
        let board = scene.board.map(|b| b.placed(scene.seed));
        // A shaken board is a scripted push of the board, like the scene's disturbances.
        let mut disturbances = scene.disturbances.clone();
        disturbances.extend(scene.faults.iter().filter_map(|f| f.disturbance()));
        let furniture =
            Furniture::insert(&mut physics, &scene.table, board.as_ref(), &disturbances);

        // The scene's dough joins the contact models after any the builder was given.
        let mut models = self.models;
        let dough = match &scene.dough {
            Some(section) => {
                let config: DoughConfig = serde_yaml::from_value(section.clone())
                    .map_err(|e| CellError::Dough(e.to_string()))?;
                let sheet = DoughSheet::from_config(&config)
                    .map_err(|e| CellError::Dough(e.to_string()))?;
                models.push(Box::new(sheet));
                Some(ModelHandle {
                    index: models.len() - 1,
                    _model: PhantomData,
                })
            }
            None => None,
        };
        // The scene's food lies on the board where the placement put it, after the dough.
        let food = match (&board, scene.items.is_empty()) {
            (Some(board), false) => {
                let food = CuttingBoard::from_scene(board, &scene.items)
                    .map_err(|e| CellError::Food(e.to_string()))?;
                models.push(Box::new(food));
                Some(ModelHandle {
                    index: models.len() - 1,
                    _model: PhantomData,
                })
            }
            _ => None,
        };
        let camera = match &scene.camera {
            Some(config) => Some(
                CellCamera::from_scene(config, &scene)
                    .map_err(|e| CellError::Camera(e.to_string()))?,
            ),
            None => None,
        };

        let frames = kinematics.frames(&q0);
        let gravity = inertia.gravity_torques(&frames, &GRAVITY);
        let controller = CartesianImpedance {
            limits: TorqueLimits {
                max: model.tau_max,
                max_step: model.torque_step(CONTROL_DT),
            },
            posture: scene.posture(),
            pinv_damping: PINV_DAMPING,
        };
        let safety = Safety {
            limits: scene.limits.limits(),
            reach: tool.reach_below_tcp(),
            press_depth: scene.limits.press_depth,
            approach_zone: scene.limits.approach_zone,
            approach_speed: scene.limits.approach_speed,
            workspace_tolerance: 0.02,
            stop_time: STOP_TIME,
        };
        let gains = scene.arm.gains.gains();
        let mut sensor = FtSensor::new(
            scene.ft_sensor.config(),
            ChaCha8Rng::seed_from_u64(scene.seed),
        );
        sensor.reset(Wrench::zeros());
        let state = RobotState {
            time: 0.0,
            q: q0,
            dq: JointVector::zeros(),
            tcp: frames.tcp,
            tcp_twist: nalgebra::Vector6::zeros(),
            wrench: Wrench::zeros(),
        };
        let hold = Setpoint::hold(frames.tcp, gains);
        Ok(Cell {
            physics,
            arm,
            chain,
            kinematics,
            inertia,
            controller,
            tool,
            tool_collider,
            furniture,
            models,
            dough,
            food,
            camera,
            sensor,
            safety,
            generator: None,
            hold,
            setpoint: hold,
            status: MotionStatus::Succeeded,
            stopped: None,
            faults: crate::faults::Faults::new(scene.faults.clone()),
            peak_contact_force: 0.0,
            state,
            frames,
            jacobian: Kinematics::tcp_jacobian(&frames),
            // The arm starts held: begin the torque-rate limit from the holding torques.
            tau: gravity,
            model_wrench: Wrench::zeros(),
            contact_wrench: Wrench::zeros(),
            force_rate: 0.0,
            force_history: [0.0; RATE_WINDOW],
            steps: 0,
            scene,
        })
    }
}

/// The simulated cell. See the module docs for the control loop.
pub struct Cell {
    physics: PhysicsWorld,
    arm: ArmMultibody,
    /// The sim's own chain dynamics in place of Rapier's multibody (`arm.integrator: chain`).
    chain: Option<ChainDynamics>,
    kinematics: Kinematics,
    inertia: ArmInertia,
    controller: CartesianImpedance,
    tool: Tool,
    tool_collider: ColliderHandle,
    furniture: Furniture,
    models: Vec<Box<dyn RegisteredModel>>,
    /// The dough of the scene's `dough:` section, among `models`.
    dough: Option<ModelHandle<DoughSheet>>,
    /// The board's food of the scene's `items:` section, among `models`.
    food: Option<ModelHandle<CuttingBoard>>,
    /// The scene's `camera:`, when it has one.
    camera: Option<CellCamera>,
    sensor: FtSensor,
    safety: Safety,
    generator: Option<Box<dyn MotionGenerator>>,
    /// What the arm tracks when no generator runs.
    hold: Setpoint,
    /// The setpoint of the last step, after the safety clamp.
    setpoint: Setpoint,
    status: MotionStatus,
    stopped: Option<String>,
    /// Faults injected into the sensor, the camera and the arm (scene `faults:`).
    faults: crate::faults::Faults,
    /// The largest contact force on the tool so far, N: the world's, not the sensor's.
    peak_contact_force: f64,
    state: RobotState,
    frames: ArmFrames,
    /// TCP Jacobian at `frames`.
    jacobian: PointJacobian,
    tau: JointVector,
    model_wrench: Wrench,
    contact_wrench: Wrench,
    /// Rate of change of the filtered contact-force magnitude, N/s, over the last
    /// [`STOP_TIME`]: from the magnitudes of the last `RATE_WINDOW` steps (a ring).
    force_rate: f64,
    force_history: [f64; RATE_WINDOW],
    steps: u64,
    scene: Scene,
}

impl Cell {
    /// A builder for the cell of `scene`, with the Panda arm model and no extra models.
    pub fn builder(scene: Scene) -> CellBuilder {
        CellBuilder {
            scene,
            model: ArmModel::panda(),
            models: Vec::new(),
            obstacles: Vec::new(),
        }
    }

    /// Registers a contact model after construction and returns a handle to reach it again.
    pub fn add_contact_model<M: ContactModel + Any>(&mut self, model: M) -> ModelHandle<M> {
        self.models.push(Box::new(model));
        ModelHandle {
            index: self.models.len() - 1,
            _model: PhantomData,
        }
    }

    /// Every cutting board among the cell's contact models: the scene's food, and a board a
    /// caller laid with its own items (a knife skill's demonstration cell). What the camera
    /// sees on the table.
    pub(crate) fn cutting_boards(&self) -> impl Iterator<Item = &CuttingBoard> {
        self.models
            .iter()
            .filter_map(|m| m.as_any().downcast_ref::<CuttingBoard>())
    }

    /// The contact model behind `handle`.
    pub fn contact_model<M: ContactModel + Any>(&self, handle: ModelHandle<M>) -> Option<&M> {
        self.models.get(handle.index)?.as_any().downcast_ref()
    }

    /// The contact model behind `handle`, to change.
    pub fn contact_model_mut<M: ContactModel + Any>(
        &mut self,
        handle: ModelHandle<M>,
    ) -> Option<&mut M> {
        self.models
            .get_mut(handle.index)?
            .as_any_mut()
            .downcast_mut()
    }

    /// What the knife really did in the last control step, from the first contact model that
    /// knows (the cutting board and its food), or `None` when the cell holds none. Ground
    /// truth for the event monitor; nothing a skill may read.
    pub fn cut_event_truth(&self) -> Option<sous_skills::events::CutEvent> {
        self.models.iter().find_map(|m| m.cut_event())
    }

    /// The dough of the scene's `dough:` section (ground truth for reports).
    pub fn dough(&self) -> Option<&DoughSheet> {
        self.contact_model(self.dough?)
    }

    /// The board with the scene's food items and the cuts made in them (ground truth for
    /// reports); `None` when the scene has no items.
    pub fn food(&self) -> Option<&CuttingBoard> {
        self.contact_model(self.food?)
    }

    pub(crate) fn camera(&self) -> Option<&CellCamera> {
        self.camera.as_ref()
    }

    pub(crate) fn camera_mut(&mut self) -> Option<&mut CellCamera> {
        self.camera.as_mut()
    }

    /// A motion generator runs: the arm executes a command rather than holding a pose.
    pub(crate) fn is_moving(&self) -> bool {
        self.generator.is_some()
    }

    /// One control step of [`CONTROL_DT`] seconds.
    pub fn step(&mut self) {
        let dt = CONTROL_DT;
        let mut sp = self.next_setpoint(dt);
        let surface = self.furniture.surface_z(&sp.pose.translation.vector);
        // Every setpoint, a generator's or a hold's, is clamped against the last clamped one:
        // a hold below the last setpoint (after a stop) is reached from above, slowly.
        self.safety.clamp(&mut sp, surface, &self.setpoint, dt);
        self.setpoint = sp;

        let measurement = ArmMeasurement {
            q: self.state.q,
            dq: self.state.dq,
            tcp: self.frames.tcp,
            jacobian: self.jacobian,
            gravity: self.inertia.gravity_torques(&self.frames, &GRAVITY),
        };
        self.tau = self.controller.torques(&measurement, &sp, &self.tau);

        self.steps += 1;
        let time = self.steps as f64 * dt;
        self.furniture.update(&mut self.physics, time);
        self.carry_food();
        let (mut q, mut dq) = (self.state.q, self.state.dq);
        match &self.chain {
            Some(chain) => {
                // Semi-implicit Euler, as Rapier integrates; a singular mass matrix (never for
                // a real chain) holds the arm still.
                // The material models' reaction acts at the TCP, as on Rapier's link 7.
                let tau = self.tau + self.jacobian.transpose() * self.model_wrench;
                let ddq = chain
                    .acceleration(&self.frames, &dq, &tau, &GRAVITY, dt)
                    .unwrap_or_else(|| -dq / dt);
                dq += ddq * dt;
                q += dq * dt;
                // A joint limit is an inelastic stop: the joint stays at it, its velocity into
                // it gone (Rapier's limit constraint, with no restitution, does the same).
                let model = &self.kinematics.model;
                for i in 0..DOF {
                    if q[i] < model.q_min[i] {
                        q[i] = model.q_min[i];
                        dq[i] = dq[i].max(0.0);
                    } else if q[i] > model.q_max[i] {
                        q[i] = model.q_max[i];
                        dq[i] = dq[i].min(0.0);
                    }
                }
            }
            None => {
                self.step_multibody(dt);
                self.arm.read_joints(&self.physics, &mut q, &mut dq);
            }
        }
        self.frames = self.kinematics.frames(&q);
        self.jacobian = Kinematics::tcp_jacobian(&self.frames);
        let twist = self.jacobian * dq;

        let tool = ToolState {
            shape: self.tool.shape,
            pose: self.frames.tcp,
            twist,
        };
        // Furniture first, then the registered models in the order they were added.
        let mut model_wrench = self.furniture.tool_contact(&tool);
        for model in self.models.iter_mut() {
            model_wrench += model.step(&tool, dt);
        }
        self.model_wrench = model_wrench;
        self.contact_wrench = model_wrench + self.rapier_tool_wrench(dt);
        self.peak_contact_force = self
            .peak_contact_force
            .max(self.contact_wrench.fixed_rows::<3>(0).norm());
        if self.faults.is_empty() {
            self.sensor.sample(&self.contact_wrench, dt);
        } else {
            // A faulty sensor reads more than the contact pushes; the world is unchanged.
            let offset = self.faults.sensor_offset(time, dt);
            let mut read = self.contact_wrench;
            for i in 0..3 {
                read[i] += offset[i];
            }
            self.sensor.sample(&read, dt);
        }
        let now = self.sensor.filtered().fixed_rows::<3>(0).norm();
        let slot = (self.steps % RATE_WINDOW as u64) as usize;
        let before = std::mem::replace(&mut self.force_history[slot], now);
        self.force_rate = (now - before) / (RATE_WINDOW as f64 * dt);

        self.state = RobotState {
            time,
            q,
            dq,
            tcp: self.frames.tcp,
            tcp_twist: twist,
            wrench: *self.sensor.filtered(),
        };
        self.monitor();
    }

    /// Rapier's step of the arm under this step's torques and the material models' reaction.
    fn step_multibody(&mut self, dt: f64) {
        let axes: [Vector3<f64>; DOF] =
            std::array::from_fn(|i| self.frames.links[i].rotation * Vector3::z());
        self.arm.set_torques(&mut self.physics, &self.tau, &axes);
        // The material models' reaction from the last step acts on the tool (link 7) body.
        if let Some(rb) = self.physics.bodies.get_mut(self.arm.links[DOF - 1]) {
            let tcp = self.frames.tcp.translation.vector;
            rb.add_force_at_point(
                to_vector(&self.model_wrench.fixed_rows::<3>(0).into_owned()),
                to_vector(&tcp),
                false,
            );
            rb.add_torque(
                to_vector(&self.model_wrench.fixed_rows::<3>(3).into_owned()),
                false,
            );
        }
        self.arm
            .watch_limits(&mut self.physics, &self.state.q, &self.state.dq, dt);
        self.physics.step();
    }

    /// The food model's board follows the furniture's board when a disturbance moves it.
    fn carry_food(&mut self) {
        let (Some(handle), Some(board)) = (self.food, self.furniture.board) else {
            return;
        };
        if let Some(food) = self.contact_model_mut(handle) {
            if *food.pose() != board.pose {
                food.set_pose(board.pose);
            }
        }
    }

    /// The running generator's setpoint, or the hold setpoint; retires a generator that
    /// finished.
    fn next_setpoint(&mut self, dt: f64) -> Setpoint {
        let Some(generator) = self.generator.as_mut() else {
            return self.hold;
        };
        let sp = generator.step(&self.state, dt);
        if !setpoint_is_finite(&sp) {
            // A NaN would reach the torques and blow the simulation up: refuse it.
            self.status = MotionStatus::Failed(format!(
                "invalid_setpoint: {} produced a non-finite setpoint",
                generator.name()
            ));
            self.generator = None;
            self.hold = Setpoint::hold(self.state.tcp, self.setpoint.gains);
            return self.hold;
        }
        let status = generator.status();
        match &status {
            MotionStatus::Running { .. } => {}
            // Done: keep tracking where it ended, without its feed-forward push.
            MotionStatus::Succeeded => {
                self.hold = Setpoint {
                    wrench: Wrench::zeros(),
                    twist: Wrench::zeros(),
                    ..sp
                };
                self.generator = None;
            }
            MotionStatus::Failed(_) => {
                self.hold = Setpoint::hold(self.state.tcp, sp.gains);
                self.generator = None;
            }
        }
        self.status = status;
        sp
    }

    /// Stops the motion on a safety violation: the arm holds where it is, the generator is
    /// dropped, and the reason stays until [`Cell::clear_stop`].
    fn monitor(&mut self) {
        if self.stopped.is_some() {
            return;
        }
        let t = self.state.time;
        if self
            .faults
            .acting(crate::faults::FaultKind::ReflexStop, t, CONTROL_DT)
            .next()
            .is_some()
        {
            self.stop(format!(
                "reflex_stop: the arm's reflex stopped it at t = {t:.2} s (injected fault)"
            ));
            return;
        }
        let v = self.state.tcp_twist.fixed_rows::<3>(0).into_owned();
        let p = self.state.tcp.translation.vector;
        let mut violation = self
            .safety
            .check(self.sensor.raw(), &self.force_rate, &v, &p)
            .err()
            .map(|e| e.to_string());
        if violation.is_none() {
            let model = &self.kinematics.model;
            violation = (0..DOF)
                .find(|&i| self.state.dq[i].abs() > model.dq_max[i])
                .map(|i| {
                    crate::safety::SafetyViolation::JointSpeed {
                        joint: i + 1,
                        measured: self.state.dq[i].abs(),
                        limit: model.dq_max[i],
                    }
                    .to_string()
                });
        }
        if let Some(reason) = violation {
            self.stop(reason);
        }
    }

    /// Stops the motion and holds where the arm is until `clear_stop`.
    fn stop(&mut self, reason: String) {
        self.generator = None;
        self.hold = Setpoint::hold(self.state.tcp, self.setpoint.gains);
        self.status = MotionStatus::Failed(reason.clone());
        self.stopped = Some(reason);
    }

    /// The largest contact force the tool has felt since the cell was built, N (the
    /// contact's truth at every control step, whatever the sensor read).
    pub fn peak_contact_force(&self) -> f64 {
        self.peak_contact_force
    }

    /// The cell's injected faults.
    pub fn faults(&self) -> &crate::faults::Faults {
        &self.faults
    }

    /// Contact wrench that Rapier's solver applied to the tool collider in the last step,
    /// world frame, about the TCP: Σ (normal + friction impulse)/dt at each contact point.
    fn rapier_tool_wrench(&self, dt: f64) -> Wrench {
        let tcp = self.frames.tcp.translation.vector;
        let mut w = Wrench::zeros();
        for pair in self
            .physics
            .narrow_phase
            .contact_pairs_with(self.tool_collider)
        {
            // The solver's impulse acts on collider 1 along −normal (the normal points from
            // collider 1 to collider 2).
            let sign = if pair.collider1 == self.tool_collider {
                -1.0
            } else {
                1.0
            };
            for manifold in pair.solver_manifolds() {
                let normal = from_vector(manifold.data.normal);
                for contact in manifold.data.solver_contacts.iter() {
                    let Some(point) = manifold.points.get(contact.contact_indices()[0] as usize)
                    else {
                        continue;
                    };
                    let impulse = normal * point.data.impulse
                        + from_vector(point.data.warmstart_tangent_world);
                    let (p1, p2) = manifold
                        .data
                        .solver_contact_world_points(contact, &self.physics.bodies);
                    let at = (from_vector(p1) + from_vector(p2)) * 0.5;
                    w += wrench_at(&tcp, &at, &(impulse * (sign / dt)));
                }
            }
        }
        w
    }

    /// Clears a safety stop so the arm accepts motions again (it keeps holding its pose).
    pub fn clear_stop(&mut self) {
        self.stopped = None;
    }

    /// The reason of the current safety stop, if any.
    pub fn stop_reason(&self) -> Option<&str> {
        self.stopped.as_deref()
    }

    /// What the arm measured at the last step: joints, TCP pose and twist, filtered F/T
    /// wrench (world frame).
    pub fn state(&self) -> &RobotState {
        &self.state
    }

    /// The scene the cell was built from.
    pub fn scene(&self) -> &Scene {
        &self.scene
    }

    /// The tool's shape and its pose and twist now (what a camera renders, what the material
    /// models saw in the last step).
    pub fn tool_state(&self) -> ToolState {
        ToolState {
            shape: self.tool.shape,
            pose: self.state.tcp,
            twist: self.state.tcp_twist,
        }
    }

    /// The tool's geometry in the TCP frame.
    pub fn tool_shape(&self) -> ToolShape {
        self.tool.shape
    }

    /// The table's geometry and collider.
    pub fn table(&self) -> &Table {
        &self.furniture.table
    }

    /// The cutting board's body where the disturbances have moved it now; `None` without a
    /// `board:`.
    pub fn board(&self) -> Option<&BoardBody> {
        self.furniture.board.as_ref()
    }

    /// Link frames, flange and TCP poses at the current joints (world).
    pub fn frames(&self) -> &ArmFrames {
        &self.frames
    }

    /// The arm's kinematic chain (base, DH table, TCP offset).
    pub fn kinematics(&self) -> &Kinematics {
        &self.kinematics
    }

    /// Joint torques commanded in the last step, N·m.
    pub fn torques(&self) -> &JointVector {
        &self.tau
    }

    /// The setpoint the controller tracked in the last step (after the safety clamp).
    pub fn setpoint(&self) -> &Setpoint {
        &self.setpoint
    }

    /// The true (noise-free, unfiltered) contact wrench on the tool in the last step.
    pub fn contact_wrench(&self) -> &Wrench {
        &self.contact_wrench
    }

    /// Link `i`'s pose as Rapier integrated it (for checking the kinematics).
    pub fn rapier_link_pose(&self, i: usize) -> Option<Isometry3<f64>> {
        self.arm.link_pose(&self.physics, i)
    }

    /// Rapier's Jacobian of link `i`'s centre of mass (for checking the kinematics).
    pub fn rapier_com_jacobian(&self, i: usize) -> Option<crate::arm::kinematics::PointJacobian> {
        self.arm.com_jacobian(&self.physics, i)
    }

    /// Link inertias the controller's gravity model uses (link 7 with the tool).
    pub fn link_inertias(&self) -> &[crate::arm::panda::LinkInertia; DOF] {
        &self.inertia.links
    }

    /// Gravity torques at the current joints, N·m.
    pub fn gravity_torques(&self) -> JointVector {
        self.inertia.gravity_torques(&self.frames, &GRAVITY)
    }

    /// Hold `pose` with `gains` (no generator), e.g. to set up an experiment.
    pub fn hold_pose(&mut self, pose: Isometry3<f64>, gains: Gains) {
        self.generator = None;
        self.hold = Setpoint::hold(pose, gains);
    }
}

fn setpoint_is_finite(sp: &Setpoint) -> bool {
    let q = sp.pose.rotation.quaternion();
    sp.pose.translation.vector.iter().all(|v| v.is_finite())
        && [q.i, q.j, q.k, q.w].iter().all(|v| v.is_finite())
        && sp.twist.iter().all(|v| v.is_finite())
        && sp.wrench.iter().all(|v| v.is_finite())
        && sp.gains.translational.iter().all(|v| v.is_finite())
        && sp.gains.rotational.iter().all(|v| v.is_finite())
        && sp.gains.damping_ratio.is_finite()
        && sp.gains.nullspace.is_finite()
}

impl World for Cell {
    fn time(&self) -> f64 {
        self.steps as f64 * CONTROL_DT
    }

    fn advance(&mut self, dt: f64) -> Result<(), WorldError> {
        if !dt.is_finite() || dt < 0.0 {
            return Err(WorldError(format!("cannot advance by {dt} s")));
        }
        let steps = (dt / CONTROL_DT).round();
        if (steps * CONTROL_DT - dt).abs() > 1e-9 {
            return Err(WorldError(format!(
                "advance({dt} s) is not a whole number of {CONTROL_DT} s control steps"
            )));
        }
        if steps > 0.0 {
            self.settle_frames()
                .map_err(|e| WorldError(e.to_string()))?;
        }
        for _ in 0..steps as u64 {
            self.step();
        }
        Ok(())
    }
}

impl Robot for Cell {
    fn robot_state(&self) -> Result<RobotState, RobotError> {
        Ok(self.state)
    }

    fn execute(&mut self, generator: Box<dyn MotionGenerator>) -> Result<(), RobotError> {
        if let Some(reason) = &self.stopped {
            return Err(RobotError::Stopped(reason.clone()));
        }
        self.generator = Some(generator);
        self.status = MotionStatus::Running { progress: 0.0 };
        Ok(())
    }

    fn tool(&self) -> Option<ToolShape> {
        Some(self.tool.shape)
    }

    fn joint_limits(&self) -> Option<(JointVector, JointVector)> {
        let model = &self.kinematics.model;
        Some((model.q_min, model.q_max))
    }

    fn withdraw(&mut self) {
        if self.generator.take().is_some() {
            self.hold = Setpoint::hold(self.state.tcp, self.setpoint.gains);
        }
    }

    /// Refused while the contact force is still above a fifth of the limit or the TCP still
    /// moves faster than a tenth of the speed limit: the stop's cause has not gone yet.
    fn recover(&mut self) -> Result<(), RobotError> {
        if self.stopped.is_none() {
            return Ok(());
        }
        let force = self.sensor.raw().fixed_rows::<3>(0).norm();
        let limit = self.scene.limits.contact_force;
        if force > RECOVERY_FORCE_FRACTION * limit {
            return Err(RobotError::Stopped(format!(
                "recover_refused: contact force {force:.2} N still above {:.2} N",
                RECOVERY_FORCE_FRACTION * limit
            )));
        }
        let speed = self.state.tcp_twist.fixed_rows::<3>(0).norm();
        let max_speed = RECOVERY_SPEED_FRACTION * self.scene.limits.tcp_speed;
        if speed > max_speed {
            return Err(RobotError::Stopped(format!(
                "recover_refused: the TCP still moves at {speed:.3} m/s (above {max_speed:.3} m/s)"
            )));
        }
        self.clear_stop();
        self.status = MotionStatus::Succeeded;
        Ok(())
    }

    fn motion_status(&self) -> MotionStatus {
        match &self.stopped {
            Some(reason) => MotionStatus::Failed(reason.clone()),
            None => self.status.clone(),
        }
    }
}
