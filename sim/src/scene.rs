//! Scene files (`trees/scenes/*.yaml`): the arm's base, start joints and gains, the tool, the
//! F/T sensor, safety limits, table and board, scripted disturbances, the camera, and the
//! dough/food sections. Parsed strictly: unknown fields, NaN/inf and out-of-range numbers are
//! errors with file:line:column and the field's allowed range. A scene may `extends:` another
//! and say only what differs (`scene/extends.rs`).

mod extends;
mod schema;

use std::path::Path;

use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};
use serde::{Deserialize, Deserializer};
use sous_skills::{Gains, JointVector};

use sous_engine::yaml::diagnostics::did_you_mean;
use sous_perception::WorkspaceLayout;

pub use schema::scene_schema;

use crate::camera::BOARD_MARKER_OFFSET;
use crate::contact::ToolShape;
use crate::dough::MaterialConfigError;
use crate::food::{FoodItem, ItemConfig};
use crate::safety::SafetyLimits;
use crate::sensors::FtSensorConfig;

/// A scene that failed to load.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SceneError {
    /// A value or field at a known place in a scene file is wrong.
    #[error("{file}:{line}:{column}: {message}")]
    Invalid {
        /// The file that wrote the offending value (in an `extends:` chain, the one that set it).
        file: String,
        /// 1-based line of the value.
        line: usize,
        /// 1-based column of the value.
        column: usize,
        /// What is wrong, with the allowed range or a did-you-mean where there is one.
        message: String,
    },
    /// An error with no place in the file: unreadable file, YAML that does not parse, a
    /// scene with `extends:` given as text.
    #[error("{file}: {message}")]
    Other {
        /// The scene file.
        file: String,
        /// What is wrong.
        message: String,
    },
}

/// A whole scene. World frame: z up, metres, radians, seconds.
#[derive(Clone, Debug, PartialEq, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct Scene {
    /// Seed of every random stream of the cell (sensor noise, …).
    #[serde(default)]
    pub seed: u64,
    /// The Panda arm: base pose, start joints, nullspace posture and holding gains.
    pub arm: ArmConfig,
    /// `tool: { rolling_pin: {…} }`, `tool: { knife: {…} }` or `tool: { disc_probe: {…} }`.
    #[serde(with = "serde_yaml::with::singleton_map")]
    #[schemars(with = "ToolConfig")]
    pub tool: ToolConfig,
    /// The wrist force/torque sensor's noise and low-pass filter.
    pub ft_sensor: FtSensorSection,
    /// Safety limits the arm is stopped at, and how setpoints may approach a surface.
    pub limits: LimitsSection,
    /// The table the arm and board stand on.
    pub table: TableConfig,
    /// The cutting board on the table; none when absent (food `items:` need one).
    #[serde(default)]
    pub board: Option<BoardConfig>,
    /// Scripted pushes of the board during the run; none when absent.
    #[serde(default)]
    pub disturbances: Vec<Disturbance>,
    /// The overhead camera vision nodes see through; none when absent.
    #[serde(default)]
    pub camera: Option<CameraConfig>,
    /// Owned by the dough model: kept as YAML for it to parse with its own types.
    #[serde(default)]
    #[schemars(with = "Option<crate::dough::config::DoughConfig>")]
    pub dough: Option<serde_yaml::Value>,
    /// Food items on the board (board frame); checked against the catalogue and the board
    /// when the scene loads.
    #[serde(default)]
    pub items: Vec<ItemConfig>,
    /// Faults injected into what the tree perceives and into the arm (`faults.rs`).
    #[serde(default)]
    pub faults: Vec<crate::faults::Fault>,
}

/// A pose as position plus roll–pitch–yaw (rad, applied about fixed x, y, z in that order).
#[derive(Clone, Copy, Debug, PartialEq, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct PoseConfig {
    /// Position x, y, z, world frame, m.
    #[serde(deserialize_with = "finite3")]
    pub position: [f64; 3],
    /// Roll, pitch, yaw, rad; default `[0, 0, 0]`.
    #[serde(default, deserialize_with = "finite3")]
    pub rpy: [f64; 3],
}

impl PoseConfig {
    /// The pose as a rigid transform (the posed frame in the world).
    pub fn isometry(&self) -> Isometry3<f64> {
        Isometry3::from_parts(
            Translation3::from(Vector3::from(self.position)),
            UnitQuaternion::from_euler_angles(self.rpy[0], self.rpy[1], self.rpy[2]),
        )
    }
}

/// The arm: a Franka Panda under Cartesian impedance control.
#[derive(Clone, Debug, PartialEq, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct ArmConfig {
    /// Pose of the arm base (DH frame 0) in the world.
    pub base: PoseConfig,
    /// Joint angles q1…q7 at t = 0, rad, each in [−10, 10] (checked against the Panda's joint
    /// limits when the cell is built).
    #[serde(deserialize_with = "finite7")]
    pub initial_joints: [f64; 7],
    /// Joint angles q1…q7 (rad) the nullspace task pulls towards; the initial joints when
    /// absent.
    #[serde(default, deserialize_with = "option_finite7")]
    pub posture: Option<[f64; 7]>,
    /// Gains the arm holds with when no skill runs.
    pub gains: GainsConfig,
    /// What integrates the arm's dynamics (default `rapier`).
    #[serde(default)]
    pub integrator: ArmIntegrator,
}

/// What integrates the arm's joint dynamics under the controller's torques.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Deserialize, schemars::JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum ArmIntegrator {
    /// Rapier's reduced-coordinate multibody (8–9 µs a step on the 2-core machine).
    #[default]
    Rapier,
    /// The sim's own reduced-coordinate chain (`sim/src/arm/chain.rs`, ≈ 1 µs a step),
    /// validated against Rapier's: the same joints, inertias, armature and friction; joint
    /// limits as inelastic stops; the tool meets the table, board, dough and food as with
    /// `rapier` (those contacts are the sim's models), but no rigid obstacle (a cell with one
    /// is refused).
    Chain,
}

impl ArmIntegrator {
    /// The name scenes and the command line write (`rapier`, `chain`).
    pub fn name(self) -> &'static str {
        match self {
            ArmIntegrator::Rapier => "rapier",
            ArmIntegrator::Chain => "chain",
        }
    }
}

/// Cartesian impedance gains; damping is `2·ζ·√K` per axis.
#[derive(Clone, Copy, Debug, PartialEq, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct GainsConfig {
    /// Translational stiffness along world x, y, z, N/m, each in [0, 5000].
    #[serde(deserialize_with = "stiffness_translational")]
    pub translational: [f64; 3],
    /// Rotational stiffness about world x, y, z, N·m/rad, each in [0, 300].
    #[serde(deserialize_with = "stiffness_rotational")]
    pub rotational: [f64; 3],
    /// Damping ratio ζ, in [0, 2] (1 = critical).
    #[serde(deserialize_with = "damping_ratio")]
    pub damping_ratio: f64,
    /// Stiffness of the nullspace posture task, N·m/rad, in [0, 100].
    #[serde(deserialize_with = "nullspace")]
    pub nullspace: f64,
}

impl GainsConfig {
    /// The gains as the skills' controller takes them.
    pub fn gains(&self) -> Gains {
        Gains {
            translational: Vector3::from(self.translational),
            rotational: Vector3::from(self.rotational),
            damping_ratio: self.damping_ratio,
            nullspace: self.nullspace,
        }
    }
}

/// The tool on the flange, with its mass (kg) and the TCP's distance below the flange (m).
/// Tool frame: x the tool's long axis, z from the flange towards the work.
#[derive(Clone, Copy, Debug, PartialEq, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields, rename_all = "snake_case")]
pub enum ToolConfig {
    /// A rolling pin: a cylinder along the tool x axis, centred on the TCP.
    RollingPin {
        /// Cylinder radius, m, in (0, 2].
        #[serde(deserialize_with = "length")]
        radius: f64,
        /// Cylinder length along the tool x axis, m, in (0, 2].
        #[serde(deserialize_with = "length")]
        length: f64,
        /// Tool mass, kg, in [0, 5].
        #[serde(deserialize_with = "tool_mass")]
        mass: f64,
        /// TCP (the pin's axis) below the flange along the flange z axis, m, in [0, 1].
        #[serde(deserialize_with = "offset")]
        offset: f64,
    },
    /// A knife: a thin blade in the tool x–z plane whose cutting edge runs along the tool x
    /// axis through the TCP.
    Knife {
        /// Edge length, m, in (0, 2].
        #[serde(deserialize_with = "length")]
        length: f64,
        /// Blade height from the edge up towards the flange, m, in (0, 2].
        #[serde(deserialize_with = "length")]
        height: f64,
        /// Blade thickness along the tool y axis, m, in (0, 2].
        #[serde(deserialize_with = "length")]
        thickness: f64,
        /// Tool mass, kg, in [0, 5].
        #[serde(deserialize_with = "tool_mass")]
        mass: f64,
        /// TCP (the middle of the edge) below the flange along the flange z axis, m, in [0, 1].
        #[serde(deserialize_with = "offset")]
        offset: f64,
    },
    /// Seed 000's hardness probe: a flat disc (`diameter`, 1 cm in the paper) on a rod of
    /// `length` (default 5 cm).
    DiscProbe {
        /// Disc (and rod) diameter, m, in (0, 2].
        #[serde(deserialize_with = "length")]
        diameter: f64,
        /// Rod length from the disc's face up towards the flange, m, in (0, 2]; default 0.05.
        #[serde(default = "default_probe_length", deserialize_with = "length")]
        length: f64,
        /// Tool mass, kg, in [0, 5].
        #[serde(deserialize_with = "tool_mass")]
        mass: f64,
        /// TCP (the centre of the disc's face) below the flange along the flange z axis, m,
        /// in [0, 1].
        #[serde(deserialize_with = "offset")]
        offset: f64,
    },
}

fn default_probe_length() -> f64 {
    0.05
}

impl ToolConfig {
    /// The tool's geometry in the TCP frame.
    pub fn shape(&self) -> ToolShape {
        match *self {
            ToolConfig::RollingPin { radius, length, .. } => {
                ToolShape::RollingPin { radius, length }
            }
            ToolConfig::Knife {
                length,
                height,
                thickness,
                ..
            } => ToolShape::Knife {
                length,
                height,
                thickness,
            },
            ToolConfig::DiscProbe {
                diameter, length, ..
            } => ToolShape::DiscProbe { diameter, length },
        }
    }

    /// Tool mass, kg.
    pub fn mass(&self) -> f64 {
        match *self {
            ToolConfig::RollingPin { mass, .. }
            | ToolConfig::Knife { mass, .. }
            | ToolConfig::DiscProbe { mass, .. } => mass,
        }
    }

    /// TCP distance below the flange along the flange z axis, m.
    pub fn offset(&self) -> f64 {
        match *self {
            ToolConfig::RollingPin { offset, .. }
            | ToolConfig::Knife { offset, .. }
            | ToolConfig::DiscProbe { offset, .. } => offset,
        }
    }
}

/// The force/torque sensor between flange and tool: white noise on each axis, then a
/// low-pass filter.
#[derive(Clone, Copy, Debug, PartialEq, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct FtSensorSection {
    /// Standard deviation of the force noise per axis, N, in [0, 10].
    #[serde(deserialize_with = "force_noise")]
    pub force_noise_std: f64,
    /// Standard deviation of the torque noise per axis, N·m, in [0, 1].
    #[serde(deserialize_with = "torque_noise")]
    pub torque_noise_std: f64,
    /// Cut-off frequency of the sensor's low-pass filter, Hz, in (0, 500] (0 is refused: it
    /// would pass nothing).
    #[serde(deserialize_with = "cutoff")]
    pub cutoff_hz: f64,
}

impl FtSensorSection {
    /// The sensor model's configuration.
    pub fn config(&self) -> FtSensorConfig {
        FtSensorConfig {
            force_noise_std: self.force_noise_std,
            torque_noise_std: self.torque_noise_std,
            cutoff_hz: self.cutoff_hz,
        }
    }
}

/// Safety limits, world frame: the running motion is stopped with a failure when the contact
/// force, TCP speed or TCP position exceeds them; setpoints are clamped into the workspace box
/// and, near a surface, slowed and kept from pressing deeper than `press_depth`.
#[derive(Clone, Copy, Debug, PartialEq, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct LimitsSection {
    /// Largest contact force magnitude on the tool, N, in (0, 500].
    #[serde(deserialize_with = "force_limit")]
    pub contact_force: f64,
    /// Largest TCP linear speed, m/s, in (0, 3].
    #[serde(deserialize_with = "speed_limit")]
    pub tcp_speed: f64,
    /// How far below the contact surface (table top plus the tool's reach below the TCP) a
    /// setpoint may go, m, in [0, 0.05]: impedance pressing (rolling dough) needs a setpoint a
    /// little inside the surface; the force that results is bounded by `contact_force`.
    #[serde(default = "default_press_depth", deserialize_with = "press_depth")]
    pub press_depth: f64,
    /// Height above the touching height within which setpoints descend slowly, m, in
    /// [0, 0.2].
    #[serde(default = "default_approach_zone", deserialize_with = "approach_zone")]
    pub approach_zone: f64,
    /// Fastest setpoint descent inside the approach zone, m/s, in (0, 1].
    #[serde(
        default = "default_approach_speed",
        deserialize_with = "approach_speed"
    )]
    pub approach_speed: f64,
    /// Axis-aligned box (world frame) the TCP must stay in.
    pub workspace: WorkspaceBox,
}

/// 5 cm: a soft arm (K ≈ 500–1000 N/m) lags a fast plunge by a few centimetres and needs
/// this much room to slow down before it meets the surface.
fn default_approach_zone() -> f64 {
    0.05
}

/// 2 cm/s: slow enough for a soft arm to meet the surface without an impact spike.
fn default_approach_speed() -> f64 {
    0.02
}

fn default_press_depth() -> f64 {
    0.01
}

/// An axis-aligned box in the world frame; `min` must be below `max` on every axis.
#[derive(Clone, Copy, Debug, PartialEq, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct WorkspaceBox {
    /// Lower corner x, y, z, m.
    #[serde(deserialize_with = "finite3")]
    pub min: [f64; 3],
    /// Upper corner x, y, z, m.
    #[serde(deserialize_with = "finite3")]
    pub max: [f64; 3],
}

impl LimitsSection {
    /// The limits the safety layer checks every control step.
    pub fn limits(&self) -> SafetyLimits {
        SafetyLimits {
            contact_force: self.contact_force,
            tcp_speed: self.tcp_speed,
            workspace_min: Vector3::from(self.workspace.min),
            workspace_max: Vector3::from(self.workspace.max),
        }
    }
}

/// The table: a fixed box whose top face is at `top_z`, axis-aligned in the world frame.
#[derive(Clone, Copy, Debug, PartialEq, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct TableConfig {
    /// Table top height above the world origin, m.
    #[serde(deserialize_with = "finite")]
    pub top_z: f64,
    /// Centre of the top face in world x, y, m.
    #[serde(deserialize_with = "finite2")]
    pub center: [f64; 2],
    /// Extent of the top face along world x, y, m, each in (0, 10].
    #[serde(deserialize_with = "extent2")]
    pub size: [f64; 2],
    /// Table thickness below the top face, m, in (0, 10].
    #[serde(deserialize_with = "extent")]
    pub thickness: f64,
}

/// The cutting board: a box lying on the table; `pose` is the centre of its top face.
#[derive(Clone, Copy, Debug, PartialEq, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct BoardConfig {
    /// Centre of the board's top face in the world; its axes are the board frame (x along
    /// the length, z up). Put `position` z at the table top plus the board's thickness.
    pub pose: PoseConfig,
    /// Length, width, thickness along the board's x, y, z, m, each in (0, 10].
    #[serde(deserialize_with = "extent3")]
    pub size: [f64; 3],
    /// Where the board really lies is drawn from the scene seed around `pose` (seed 000 §IV
    /// randomises the food's position in the workspace for every trial).
    #[serde(default)]
    pub random_placement: Option<RandomPlacement>,
}

/// The board's random offset: uniform in ±`position` (m) along world x and y and ±`yaw`
/// (rad) about world z, drawn once per cell from the scene seed.
#[derive(Clone, Copy, Debug, PartialEq, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct RandomPlacement {
    /// m, in [0, 0.3].
    #[serde(deserialize_with = "placement_offset")]
    pub position: f64,
    /// rad, in [0, π].
    #[serde(deserialize_with = "placement_yaw")]
    pub yaw: f64,
}

/// Mixed into the scene seed for the placement draw, so that it is a stream of its own: the
/// sensor noise seeded by the same scene seed does not shift when a scene adds a placement.
const PLACEMENT_STREAM: u64 = 0x5EED_B0A2D;

impl BoardConfig {
    /// The board as placed for a cell seeded with `seed`: `pose` moved by the random
    /// placement, if the scene asks for one.
    pub fn placed(&self, seed: u64) -> BoardConfig {
        use rand::{Rng, SeedableRng};
        let Some(r) = self.random_placement else {
            return *self;
        };
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed ^ PLACEMENT_STREAM);
        let mut draw = |half: f64| {
            if half > 0.0 {
                rng.random_range(-half..=half)
            } else {
                0.0
            }
        };
        let (dx, dy, dyaw) = (draw(r.position), draw(r.position), draw(r.yaw));
        let mut pose = self.pose;
        pose.position[0] += dx;
        pose.position[1] += dy;
        pose.rpy[2] += dyaw;
        BoardConfig {
            pose,
            random_placement: None,
            ..*self
        }
    }
}

/// A scripted disturbance: the board slides by `shift` (world, m) starting at `at` (s),
/// at constant speed over `duration` (s).
#[derive(Clone, Copy, Debug, PartialEq, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct Disturbance {
    /// Time the push starts, s, in [0, 1e6].
    #[serde(deserialize_with = "time")]
    pub at: f64,
    /// Board displacement x, y, z over the push, world frame, m; pushes add up.
    #[serde(deserialize_with = "finite3")]
    pub move_board: [f64; 3],
    /// How long the push takes, s, in [0, 1e6] (0: a jump); default 0.2.
    #[serde(default = "default_duration", deserialize_with = "time")]
    pub duration: f64,
}

fn default_duration() -> f64 {
    0.2
}

/// Pinhole camera (owned by the vision side: kept as typed data for the renderer).
#[derive(Clone, Copy, Debug, PartialEq, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct CameraConfig {
    /// Image width, px, in [1, 8192].
    pub width: u32,
    /// Image height, px, in [1, 8192].
    pub height: u32,
    /// Focal length along the image x axis, px, in (0, 1e5].
    #[serde(deserialize_with = "focal")]
    pub fx: f64,
    /// Focal length along the image y axis, px, in (0, 1e5].
    #[serde(deserialize_with = "focal")]
    pub fy: f64,
    /// Principal point x, px (usually width / 2).
    #[serde(deserialize_with = "finite")]
    pub cx: f64,
    /// Principal point y, px (usually height / 2).
    #[serde(deserialize_with = "finite")]
    pub cy: f64,
    /// Camera pose in the world (optical frame: z along the view direction, x to the image's
    /// right, y down it).
    pub pose: PoseConfig,
    /// Pixel noise standard deviation, grey levels, in [0, 255]; default 0.
    #[serde(default, deserialize_with = "pixel_noise")]
    pub noise_std: f64,
    /// Blur radius, px, in [0, 50] (a Gaussian of σ = radius / 2); default 0.
    #[serde(default, deserialize_with = "blur")]
    pub blur_px: f64,
    /// Exposure gain, in (0, 10] (1 = nominal); default 1.
    #[serde(default = "unit", deserialize_with = "exposure")]
    pub exposure: f64,
    /// The square the four workspace markers frame, one diagonally outside each corner
    /// (default: the 32 cm pizza workspace at (0.5, 0) m). A cell whose board can be placed
    /// over a marker needs a larger one: a hidden marker's corners are left out, and the
    /// camera the rest fix is less sure (two markers in one row put it 1.5 cm off).
    #[serde(default)]
    pub workspace: Option<WorkspaceConfig>,
}

/// Where the workspace markers lie: the square's centre on the table and its side, m.
#[derive(Clone, Copy, Debug, PartialEq, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct WorkspaceConfig {
    /// Centre of the square on the table, world x, y, m.
    #[serde(deserialize_with = "finite2")]
    pub centre: [f64; 2],
    /// Side of the square, m, in (0, 3].
    #[serde(deserialize_with = "workspace_size")]
    pub size: f64,
}

fn unit() -> f64 {
    1.0
}

// Field validators. Each runs inside the YAML deserializer, so its error carries the
// position of the offending value.

fn check(v: f64, lo: f64, hi: f64, lo_open: bool, what: &str) -> Result<f64, String> {
    let below = if lo_open { v <= lo } else { v < lo };
    if !v.is_finite() {
        Err(format!("{what} must be a finite number, got {v}"))
    } else if below || v > hi {
        let open = if lo_open { "(" } else { "[" };
        Err(format!("{what} must be in {open}{lo}, {hi}], got {v}"))
    } else {
        Ok(v)
    }
}

/// A number that must lie in a range, checked while the YAML scalar is being read so the
/// error carries the scalar's own position.
#[derive(Clone, Copy)]
struct Ranged<'a> {
    lo: f64,
    hi: f64,
    lo_open: bool,
    what: &'a str,
}

impl<'de> serde::de::Visitor<'de> for Ranged<'_> {
    type Value = f64;

    fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
        write!(f, "a number for {}", self.what)
    }

    fn visit_f64<E: serde::de::Error>(self, v: f64) -> Result<f64, E> {
        check(v, self.lo, self.hi, self.lo_open, self.what).map_err(E::custom)
    }

    fn visit_i64<E: serde::de::Error>(self, v: i64) -> Result<f64, E> {
        self.visit_f64(v as f64)
    }

    fn visit_u64<E: serde::de::Error>(self, v: u64) -> Result<f64, E> {
        self.visit_f64(v as f64)
    }
}

impl<'de> serde::de::DeserializeSeed<'de> for Ranged<'_> {
    type Value = f64;

    fn deserialize<D: Deserializer<'de>>(self, d: D) -> Result<f64, D::Error> {
        d.deserialize_f64(self)
    }
}

/// A list of exactly N numbers, each checked by `Ranged` at its own position.
struct RangedList<'a, const N: usize>(Ranged<'a>);

impl<'de, const N: usize> serde::de::Visitor<'de> for RangedList<'_, N> {
    type Value = [f64; N];

    fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
        write!(f, "a list of {N} numbers ({})", self.0.what)
    }

    fn visit_seq<A: serde::de::SeqAccess<'de>>(self, mut seq: A) -> Result<[f64; N], A::Error> {
        let mut out = [0.0; N];
        for (i, slot) in out.iter_mut().enumerate() {
            *slot = seq
                .next_element_seed(self.0)?
                .ok_or_else(|| serde::de::Error::invalid_length(i, &self))?;
        }
        if seq.next_element::<serde::de::IgnoredAny>()?.is_some() {
            return Err(serde::de::Error::invalid_length(N + 1, &self));
        }
        Ok(out)
    }
}

macro_rules! ranged {
    ($name:ident, $lo:expr, $hi:expr, $open:expr, $what:expr) => {
        pub(crate) fn $name<'de, D: Deserializer<'de>>(d: D) -> Result<f64, D::Error> {
            d.deserialize_f64(Ranged {
                lo: $lo,
                hi: $hi,
                lo_open: $open,
                what: $what,
            })
        }
    };
}

ranged!(finite, f64::MIN, f64::MAX, false, "value");
ranged!(damping_ratio, 0.0, 2.0, false, "damping_ratio");
ranged!(
    nullspace,
    0.0,
    100.0,
    false,
    "nullspace stiffness (N·m/rad)"
);
ranged!(length, 0.0, 2.0, true, "tool dimension (m)");
ranged!(tool_mass, 0.0, 5.0, false, "tool mass (kg)");
ranged!(offset, 0.0, 1.0, false, "tool offset below the flange (m)");
ranged!(force_noise, 0.0, 10.0, false, "force_noise_std (N)");
ranged!(torque_noise, 0.0, 1.0, false, "torque_noise_std (N·m)");
// 0 Hz would pass nothing (the sensor reads 0 whatever the force): refused, not read as "unfiltered".
ranged!(cutoff, 0.0, 500.0, true, "cutoff_hz (Hz)");
ranged!(force_limit, 0.0, 500.0, true, "contact_force limit (N)");
ranged!(speed_limit, 0.0, 3.0, true, "tcp_speed limit (m/s)");
ranged!(extent, 0.0, 10.0, true, "extent (m)");
ranged!(press_depth, 0.0, 0.05, false, "press_depth (m)");
ranged!(approach_zone, 0.0, 0.2, false, "approach_zone (m)");
ranged!(approach_speed, 0.0, 1.0, true, "approach_speed (m/s)");
ranged!(time, 0.0, 1e6, false, "time (s)");
ranged!(focal, 0.0, 1e5, true, "focal length (px)");
ranged!(pixel_noise, 0.0, 255.0, false, "noise_std (grey levels)");
ranged!(blur, 0.0, 50.0, false, "blur_px (px)");
ranged!(exposure, 0.0, 10.0, true, "exposure gain");
ranged!(workspace_size, 0.0, 3.0, true, "workspace size (m)");
ranged!(
    placement_offset,
    0.0,
    0.3,
    false,
    "random_placement.position (m)"
);
ranged!(
    placement_yaw,
    0.0,
    std::f64::consts::PI,
    false,
    "random_placement.yaw (rad)"
);

fn each<'de, D: Deserializer<'de>, const N: usize>(
    d: D,
    lo: f64,
    hi: f64,
    lo_open: bool,
    what: &str,
) -> Result<[f64; N], D::Error> {
    d.deserialize_seq(RangedList::<N>(Ranged {
        lo,
        hi,
        lo_open,
        what,
    }))
}

fn finite2<'de, D: Deserializer<'de>>(d: D) -> Result<[f64; 2], D::Error> {
    each(d, f64::MIN, f64::MAX, false, "value")
}
pub(crate) fn finite3<'de, D: Deserializer<'de>>(d: D) -> Result<[f64; 3], D::Error> {
    each(d, f64::MIN, f64::MAX, false, "value")
}
fn finite7<'de, D: Deserializer<'de>>(d: D) -> Result<[f64; 7], D::Error> {
    each(d, -10.0, 10.0, false, "joint angle (rad)")
}
fn option_finite7<'de, D: Deserializer<'de>>(d: D) -> Result<Option<[f64; 7]>, D::Error> {
    finite7(d).map(Some)
}
fn extent2<'de, D: Deserializer<'de>>(d: D) -> Result<[f64; 2], D::Error> {
    each(d, 0.0, 10.0, true, "extent (m)")
}
fn extent3<'de, D: Deserializer<'de>>(d: D) -> Result<[f64; 3], D::Error> {
    each(d, 0.0, 10.0, true, "extent (m)")
}
fn stiffness_translational<'de, D: Deserializer<'de>>(d: D) -> Result<[f64; 3], D::Error> {
    each(d, 0.0, 5000.0, false, "translational stiffness (N/m)")
}
fn stiffness_rotational<'de, D: Deserializer<'de>>(d: D) -> Result<[f64; 3], D::Error> {
    each(d, 0.0, 300.0, false, "rotational stiffness (N·m/rad)")
}

/// The board marker's printed square over its black square's side: the white margin the
/// detector needs around it.
const BOARD_MARKER_MARGIN: f64 = 1.3;

/// Whether any part of the board marker's printed square (with its white margin) lies under
/// `item`'s footprint, sampled on a 1 mm-order grid over the square.
fn covers_board_marker(item: &FoodItem) -> bool {
    const GRID: usize = 25;
    let half = BOARD_MARKER_MARGIN * WorkspaceLayout::default().board_marker_side / 2.0;
    let (sin, cos) = item.yaw.sin_cos();
    (0..GRID * GRID).any(|k| {
        let f = |j: usize| (j as f64 / (GRID - 1) as f64 * 2.0 - 1.0) * half;
        let (bx, by) = (
            BOARD_MARKER_OFFSET[0] + f(k % GRID) - item.position[0],
            BOARD_MARKER_OFFSET[1] + f(k / GRID) - item.position[1],
        );
        // Into the item's frame: turned back by its yaw about the board normal.
        let (x, y) = (cos * bx + sin * by, -sin * bx + cos * by);
        item.shape.span_at(x, y).is_some()
    })
}

impl Scene {
    /// Parses `text`; `file` names it in errors. A scene that `extends:` another needs its
    /// folder: read it with [`Scene::load`].
    pub fn from_yaml(text: &str, file: &str) -> Result<Scene, SceneError> {
        if extends::base_of(text).is_some() {
            return Err(SceneError::Other {
                file: file.to_string(),
                message: "extends: a scene that extends another is read from its file, \
                          relative to which the base is found"
                    .into(),
            });
        }
        let scene: Scene = serde_yaml::from_str(text).map_err(|e| match e.location() {
            Some(loc) => {
                // serde_yaml appends " at line L column C"; the error prefix says it already.
                let full = e.to_string();
                let suffix = format!(" at line {} column {}", loc.line(), loc.column());
                SceneError::Invalid {
                    file: file.to_string(),
                    line: loc.line(),
                    column: loc.column(),
                    message: with_hint(full.strip_suffix(&suffix).unwrap_or(&full)),
                }
            }
            None => SceneError::Other {
                file: file.to_string(),
                message: e.to_string(),
            },
        })?;
        scene.checked(&extends::Chain {
            files: vec![(file.to_string(), text.to_string())],
        })
    }

    /// Reads the scene `path` and the scenes it extends, merged; errors name the file that
    /// wrote the field.
    fn from_chain(path: &Path) -> Result<Scene, SceneError> {
        let (merged, chain) = extends::read(path)?;
        let scene: Scene = serde_path_to_error::deserialize(merged).map_err(|e| {
            let at = e.path().to_string();
            chain.error_at(&at, with_hint(&e.into_inner().to_string()))
        })?;
        scene.checked(&chain)
    }

    /// The checks that parsing alone does not make.
    fn checked(self, chain: &extends::Chain) -> Result<Scene, SceneError> {
        self.validate(chain)?;
        self.validate_dough(chain)?;
        self.validate_items(chain)?;
        Ok(self)
    }

    /// The `dough:` section, parsed and checked by the dough model's own types here, when
    /// the scene loads, so its errors have a place too.
    fn validate_dough(&self, chain: &extends::Chain) -> Result<(), SceneError> {
        let Some(section) = &self.dough else {
            return Ok(());
        };
        let Err(e) = crate::dough::DoughConfig::from_value(section) else {
            return Ok(());
        };
        let mut message = e.to_string();
        let path = match &e {
            MaterialConfigError::Parse { message: m, .. } => match unknown_field(m) {
                Some((field, expected)) => {
                    if let Some(hint) = did_you_mean(&field, expected.iter().map(String::as_str)) {
                        message = format!("dough: unknown field `{field}` ({hint})");
                    }
                    format!("dough.{field}")
                }
                None => "dough".to_string(),
            },
            other => other.field().unwrap_or_else(|| "dough".into()),
        };
        Err(chain.error_at(&path, message))
    }

    /// The items against the catalogue and the board (which must exist and hold them
    /// wherever the random placement puts it: items are placed in the board frame). An error
    /// points at the offending field's line and column.
    fn validate_items(&self, chain: &extends::Chain) -> Result<(), SceneError> {
        if self.items.is_empty() {
            return Ok(());
        }
        let at = |path: &str, message: String| chain.error_at(path, message);
        let Some(board) = &self.board else {
            return Err(at(
                "items",
                "items need a `board:` to lie on (items are placed in the board frame)".into(),
            ));
        };
        let half = [board.size[0] / 2.0, board.size[1] / 2.0];
        for (i, config) in self.items.iter().enumerate() {
            let item = match config.build(i, half) {
                Ok(item) => item,
                Err(e) => {
                    let path = e.field().unwrap_or_else(|| format!("items[{i}].food"));
                    return Err(at(&path, e.to_string()));
                }
            };
            if self.camera.is_some() && covers_board_marker(&item) {
                return Err(at(
                    &format!("items[{i}].position"),
                    format!(
                        "the item covers the board's marker (a {:.0} mm square at [{}, {}] \
                         on the board, with its white margin): the camera could not find the \
                         board; place the item clear of it",
                        BOARD_MARKER_MARGIN * WorkspaceLayout::default().board_marker_side * 1e3,
                        BOARD_MARKER_OFFSET[0],
                        BOARD_MARKER_OFFSET[1]
                    ),
                ));
            }
        }
        Ok(())
    }

    /// Reads and parses a scene file.
    pub fn load(path: &Path) -> Result<Scene, SceneError> {
        let file = path.display().to_string();
        let text = std::fs::read_to_string(path).map_err(|e| SceneError::Other {
            file: file.clone(),
            message: e.to_string(),
        })?;
        if extends::base_of(&text).is_some() {
            return Scene::from_chain(path);
        }
        Scene::from_yaml(&text, &file)
    }

    /// Checks that relate several fields (ranges of single fields are checked while parsing).
    fn validate(&self, chain: &extends::Chain) -> Result<(), SceneError> {
        let w = &self.limits.workspace;
        for i in 0..3 {
            if w.min[i] >= w.max[i] {
                return Err(chain.error_at(
                    &format!("limits.workspace.min[{i}]"),
                    format!(
                        "limits.workspace: min[{i}] = {} must be below max[{i}] = {}",
                        w.min[i], w.max[i]
                    ),
                ));
            }
        }
        if let Some(c) = &self.camera {
            if c.width == 0 || c.height == 0 || c.width > 8192 || c.height > 8192 {
                return Err(chain.error_at(
                    "camera.width",
                    format!(
                        "camera: width and height must be in [1, 8192] px, got {}×{}",
                        c.width, c.height
                    ),
                ));
            }
        }
        Ok(())
    }

    /// The posture of the nullspace task.
    pub fn posture(&self) -> JointVector {
        JointVector::from(self.arm.posture.unwrap_or(self.arm.initial_joints))
    }
}

/// serde's message, with a did-you-mean for an unknown field or variant.
fn with_hint(message: &str) -> String {
    match unknown_field(message)
        .and_then(|(field, expected)| did_you_mean(&field, expected.iter().map(String::as_str)))
    {
        Some(hint) => format!("{message} ({hint})"),
        None => message.to_string(),
    }
}

/// The field (or variant) and the expected ones of serde's "unknown field `x`, expected one
/// of `a`, `b`" (or "unknown variant `x`, …").
fn unknown_field(message: &str) -> Option<(String, Vec<String>)> {
    let rest = message
        .split("unknown field `")
        .nth(1)
        .or_else(|| message.split("unknown variant `").nth(1))?;
    let (field, rest) = rest.split_once('`')?;
    let expected = rest
        .split('`')
        .skip(1)
        .step_by(2)
        .map(str::to_string)
        .collect();
    Some((field.to_string(), expected))
}

#[cfg(test)]
mod tests {
    use super::*;

    const DEFAULT: &str = include_str!("../../trees/scenes/arm_default.yaml");

    #[test]
    fn the_shipped_default_scene_loads() {
        let s = Scene::from_yaml(DEFAULT, "arm_default.yaml").expect("default scene");
        assert!(matches!(s.tool, ToolConfig::RollingPin { .. }));
        assert!(s.limits.contact_force > 0.0);
        assert!(s.board.is_some());
        assert_eq!(s.disturbances.len(), 1);
    }

    fn error_of(text: &str) -> String {
        match Scene::from_yaml(text, "s.yaml") {
            Ok(_) => panic!("accepted a bad scene"),
            Err(e) => e.to_string(),
        }
    }

    #[test]
    fn out_of_range_values_name_field_range_and_position() {
        let bad = DEFAULT.replace("damping_ratio: 1.0", "damping_ratio: 7.5");
        let e = error_of(&bad);
        assert!(e.starts_with("s.yaml:"), "{e}");
        assert!(
            e.contains("damping_ratio must be in [0, 2], got 7.5"),
            "{e}"
        );
        let line = DEFAULT
            .lines()
            .position(|l| l.contains("damping_ratio"))
            .unwrap()
            + 1;
        assert!(e.contains(&format!(":{line}:")), "wrong line in {e}");
    }

    #[test]
    fn the_shipped_probe_scene_loads_with_a_one_centimetre_disc() {
        let text = include_str!("../../trees/scenes/probe_disc.yaml");
        let s = Scene::from_yaml(text, "probe_disc.yaml").expect("probe scene");
        assert_eq!(
            s.tool.shape(),
            ToolShape::DiscProbe {
                diameter: 0.01,
                length: 0.05
            }
        );
        let e = error_of(&text.replace("diameter: 0.01", "diameter: -0.01"));
        assert!(e.contains("tool dimension (m) must be in (0, 2]"), "{e}");
        let e = error_of(&text.replace("diameter: 0.01", "diametre: 0.01"));
        assert!(e.contains("unknown field `diametre`"), "{e}");
    }

    #[test]
    fn nan_inf_and_unknown_fields_are_rejected() {
        let e = error_of(&DEFAULT.replace("cutoff_hz: 30.0", "cutoff_hz: .nan"));
        assert!(e.contains("cutoff_hz (Hz) must be a finite number"), "{e}");
        let e = error_of(&DEFAULT.replace("top_z: 0.0", "top_z: .inf"));
        assert!(e.contains("finite"), "{e}");
        let e = error_of(&DEFAULT.replace("seed: 7", "seed: 7\nsede: 3"));
        assert!(e.contains("unknown field `sede`"), "{e}");
        let e = error_of(&DEFAULT.replace("contact_force: 30.0", "contact_force: -1"));
        assert!(
            e.contains("contact_force limit (N) must be in (0, 500], got -1"),
            "{e}"
        );
    }

    #[test]
    fn the_dough_section_is_checked_at_load_with_its_place_and_a_did_you_mean() {
        let ball = include_str!("../../trees/scenes/pizza_ball.yaml");
        let line_of = |text: &str, needle: &str| {
            text.lines().position(|l| l.contains(needle)).expect(needle) + 1
        };
        let nan = ball.replace("  diameter: 0.13", "  diameter: .nan");
        let e = error_of(&nan);
        assert!(
            e.starts_with(&format!(
                "s.yaml:{}:13: dough.diameter = NaN is out of range",
                line_of(&nan, "diameter: .nan")
            )),
            "{e}"
        );
        let typo = ball.replace("  volume: ", "  volme: ");
        let e = error_of(&typo);
        assert!(
            e.starts_with(&format!("s.yaml:{}:", line_of(&typo, "volme"))),
            "{e}"
        );
        assert!(
            e.contains("unknown field `volme` (did you mean `volume`?)"),
            "{e}"
        );
        // Elsewhere in the scene too.
        let e = error_of(&DEFAULT.replace("seed: 7", "seed: 7\nsede: 3"));
        assert!(e.contains("(did you mean `seed`?)"), "{e}");
    }
}
