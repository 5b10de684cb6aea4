//! The skill nodes trees use: each hands a motion generator to the robot when it starts,
//! reports Running/Success/Failure from the generator's status, and withdraws it when halted.

pub mod approach;
pub mod cut;
pub mod cut_event;
pub mod force_cut;
pub mod lookup_policy;
pub mod measure_thickness;
pub mod monitor_cut;
pub mod near_surface;
pub mod plan_slices;
pub mod probe_material;
pub mod reach_until_contact;
pub mod recover;
pub mod retract;
pub mod roll;
pub mod slice;
pub mod to_world;

use nalgebra::{Isometry3, Matrix3, Quaternion, Rotation3, Translation3, UnitQuaternion, Vector3};
use sous_engine::{PortDecl, PortError, Pose, Status, TickContext, ValueType};

use crate::generators::{DmpMotionConfig, SkillLibrary};
use crate::motion::{MotionGenerator, MotionStatus};
use crate::robot::{Robot, RobotError, RobotState};

/// The stable failure code of a robot error (`no_robot`, or the safety layer's own code).
fn robot_failure(e: RobotError) -> String {
    match e {
        RobotError::Unavailable => format!("no_robot: {e}"),
        RobotError::Stopped(reason) => reason,
        RobotError::Other(reason) => format!("robot_error: {reason}"),
    }
}

/// The robot's measured state, or the failure reason.
fn measured<W: Robot>(ctx: &mut TickContext<'_, W>) -> Result<RobotState, String> {
    ctx.world().robot_state().map_err(robot_failure)
}

/// Hands `generator` to the robot and reports Running, or fails with the robot's reason.
fn start_motion<W: Robot>(
    ctx: &mut TickContext<'_, W>,
    generator: Box<dyn MotionGenerator>,
) -> Status {
    match ctx.world().execute(generator) {
        Ok(()) => Status::Running,
        Err(e) => ctx.fail(robot_failure(e)),
    }
}

/// The node status that mirrors the robot's motion status.
fn poll_motion<W: Robot>(ctx: &mut TickContext<'_, W>) -> Status {
    match ctx.world().motion_status() {
        MotionStatus::Running { .. } => Status::Running,
        MotionStatus::Succeeded => Status::Success,
        MotionStatus::Failed(reason) => {
            let hint = reason
                .starts_with("timeout")
                .then(|| joint_at_limit(ctx.world()))
                .flatten();
            match hint {
                Some(hint) => ctx.fail(format!("{reason}; {hint}")),
                None => ctx.fail(reason),
            }
        }
    }
}

/// How close to its limit a joint counts as held there, rad (the sim stops a joint at its
/// limit exactly; a real arm's controller stops it a little short).
const AT_LIMIT: f64 = 0.02;

/// Which joint holds the arm short of its goal, if one is at its limit: a goal out of reach
/// with the tool held so, which waiting longer will not change.
fn joint_at_limit<W: Robot>(robot: &W) -> Option<String> {
    let (lower, upper) = robot.joint_limits()?;
    let q = robot.robot_state().ok()?.q;
    (0..q.len()).find_map(|i| {
        let limit = if q[i] - lower[i] < AT_LIMIT {
            lower[i]
        } else if upper[i] - q[i] < AT_LIMIT {
            upper[i]
        } else {
            return None;
        };
        Some(format!(
            "joint {} is at its limit ({limit:.2} rad): the goal is out of the arm's reach \
             with the tool held so (move the item or the board nearer the middle of the \
             workspace)",
            i + 1
        ))
    })
}

/// A port-read error as a failure reason.
fn invalid(e: PortError) -> String {
    format!("invalid_input: {e}")
}

/// Runs `f`, turning its `Err` into a failure with that reason.
fn or_fail<W>(
    ctx: &mut TickContext<'_, W>,
    f: impl FnOnce(&mut TickContext<'_, W>) -> Result<Status, String>,
) -> Status {
    match f(ctx) {
        Ok(s) => s,
        Err(reason) => ctx.fail(reason),
    }
}

fn vector(v: [f64; 3]) -> Vector3<f64> {
    Vector3::new(v[0], v[1], v[2])
}

fn isometry(p: &Pose) -> Isometry3<f64> {
    let [w, x, y, z] = p.orientation;
    Isometry3::from_parts(
        Translation3::new(p.position[0], p.position[1], p.position[2]),
        UnitQuaternion::from_quaternion(Quaternion::new(w, x, y, z)),
    )
}

/// The turn about world z (rad, in (−π, π]) from the blade as demonstrated to the blade as
/// held at `tcp` (the knife's edge is TCP x): a knife skill is demonstrated relative to its
/// blade, so a stroke along the demonstrated edge is replayed along this one. Exactly 0 when
/// the blade is held as demonstrated, or the skill has no orientation.
fn blade_turn(skill: &crate::generators::FittedSkill, tcp: &Isometry3<f64>) -> f64 {
    let Some(o) = &skill.model.orientation else {
        return 0.0;
    };
    let demo = o.start_quaternion() * Vector3::x();
    let now = tcp.rotation * Vector3::x();
    let yaw = crate::generators::turned::yaw_between(&demo, &now);
    // Below a tenth of a degree the turn changes nothing a cut can show; keeping it exactly
    // zero keeps a blade held as demonstrated on the untouched path.
    if yaw.abs() < 1e-3 {
        return 0.0;
    }
    let turns = (yaw / std::f64::consts::TAU).round();
    yaw - turns * std::f64::consts::TAU
}

/// The blade of a knife held edge down, levelled: the same heading of its edge (TCP x) with
/// the edge horizontal and the push (TCP z) straight down. A blade whose edge leans rests on
/// the board by one end and leaves the flesh under the other uncut; the lean comes from the
/// board pose's roll and pitch read off a marker (noise of a few tenths of a degree) and
/// from the arm's tracking error, neither of which a board on a table has. A tool not held
/// edge down (push more than 30° off vertical) is left as it is.
fn level_blade(rotation: &UnitQuaternion<f64>) -> UnitQuaternion<f64> {
    let push = rotation * Vector3::z();
    let edge = rotation * Vector3::x();
    let heading = Vector3::new(edge.x, edge.y, 0.0).try_normalize(1e-9);
    match heading {
        Some(x) if push.z < -(30f64.to_radians().cos()) => {
            let z = -Vector3::z();
            let frame = Matrix3::from_columns(&[x, z.cross(&x), z]);
            UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(frame))
        }
        _ => *rotation,
    }
}

/// The `tau` port every DMP skill has.
fn tau_port() -> PortDecl {
    PortDecl::input(
        "tau",
        ValueType::Float,
        "temporal scaling: 1 replays the demonstrated speed, 2 takes twice as long",
    )
    .default(1.0)
    .above(0.0)
}

/// Reads `tau` and checks it.
fn read_tau<W>(ctx: &TickContext<'_, W>) -> Result<f64, String> {
    read_positive(ctx, "tau")
}

/// Reads a port that must hold a finite positive number. The loader checks a literal's bound;
/// a value from the blackboard is checked here, when it is read.
fn read_positive<W>(ctx: &TickContext<'_, W>, port: &str) -> Result<f64, String> {
    let value: f64 = ctx.input(port).map_err(invalid)?;
    if value > 0.0 && value.is_finite() {
        Ok(value)
    } else {
        Err(format!("invalid_input: {port} must be > 0, got {value}"))
    }
}

/// The skill library nodes read their models from, the base config of their motions, and
/// the slicing-parameter table `slice` reads a `material`'s amplitude and height from when
/// the node names no table file of its own.
#[derive(Clone, Debug)]
pub struct SkillContext {
    /// Where skill nodes get their fitted DMPs.
    pub library: std::sync::Arc<SkillLibrary>,
    /// Motion settings each skill node starts from before applying its own ports (method,
    /// τ, force limits, …).
    pub base: DmpMotionConfig,
    /// Slicing-parameter table (seed 001, Table 6.1) a `slice` node reads when its
    /// `materials` port is not given.
    pub materials: std::sync::Arc<crate::materials::SlicingTable>,
}

impl SkillContext {
    /// The library of the shipped demonstrations with default motion settings and the
    /// built-in copy of `trees/materials/slicing.yaml`.
    pub fn shipped() -> Self {
        SkillContext {
            library: SkillLibrary::shipped(),
            base: DmpMotionConfig::default(),
            materials: crate::materials::SlicingTable::embedded(),
        }
    }

    /// The same skills with the slicing table of another file (errors at file:line:column).
    pub fn with_materials_file(
        mut self,
        path: &std::path::Path,
    ) -> Result<Self, crate::materials::MaterialsError> {
        self.materials = std::sync::Arc::new(crate::materials::SlicingTable::load(path)?);
        Ok(self)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::robot::JointVector;

    /// An arm that stands at `q` and knows the Panda's limits.
    struct Standing {
        q: JointVector,
    }

    impl Robot for Standing {
        fn robot_state(&self) -> Result<RobotState, RobotError> {
            Ok(RobotState {
                time: 0.0,
                q: self.q,
                dq: JointVector::zeros(),
                tcp: Isometry3::identity(),
                tcp_twist: Default::default(),
                wrench: Default::default(),
            })
        }
        fn execute(&mut self, _: Box<dyn MotionGenerator>) -> Result<(), RobotError> {
            Ok(())
        }
        fn withdraw(&mut self) {}
        fn motion_status(&self) -> MotionStatus {
            MotionStatus::Succeeded
        }
        fn joint_limits(&self) -> Option<(JointVector, JointVector)> {
            // Panda (REFERENCE.md): joint 4 from −3.0718 to −0.0698 rad.
            let mut lower = JointVector::repeat(-2.8973);
            let mut upper = JointVector::repeat(2.8973);
            (lower[3], upper[3]) = (-3.0718, -0.0698);
            Some((lower, upper))
        }
    }

    #[test]
    fn a_joint_at_its_limit_is_named_and_one_clear_of_it_is_not() {
        let mut q = JointVector::zeros();
        q[3] = -3.0650;
        let hint = joint_at_limit(&Standing { q }).expect("joint 4 is 7 mrad from its limit");
        assert!(
            hint.starts_with("joint 4 is at its limit (-3.07 rad)"),
            "{hint}"
        );
        q[3] = -2.3;
        assert_eq!(joint_at_limit(&Standing { q }), None);
    }
}
