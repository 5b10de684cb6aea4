//! `cut`: one of seed 000's knife skills (cut_off, cut_in, shear) by p-, f- or cr-DMP, ending
//! at a target read from the blackboard, re-planned while the target moves (cr).

use sous_engine::{
    Action, Capability, Category, NodeSpec, PortDecl, Status, TickContext, ValueType,
};

use super::{
    invalid, measured, or_fail, poll_motion, read_tau, start_motion, tau_port, vector, SkillContext,
};
use crate::control::admittance::Admittance;
use crate::generators::{DmpMotion, DmpMotionConfig, GiveWay, Method, TargetHandle, Touch};
use crate::motion::Gains;
use crate::robot::Robot;

/// Motion settings for a knife in food by `method`: seed 000's admittance between the DMP path
/// and the commanded pose, stiff gains, so the blade pushes through the item rather than
/// riding on it, and the goal held past τ.
///
/// f and cr track a desired force (the demonstrated force plus the compensation, see
/// `DmpMotion`), and along the cut (z) their admittance stiffness is eq. 7's own
/// position-to-force gain m/T² (1000 N/m at seed 000's T = 0.02 s and our 0.4 kg tool mass)
/// instead of seed 000's K_d = 5000 N/m, so a force error moves the reference as far as the
/// position error the compensation answers with that force. Why: a crack running ahead of
/// the edge pushes back with what the knife's speed asks for, not with where the knife is,
/// so the force follows the desired one only as far as the reference may move; at 5000 N/m
/// in series with the arm's 1500 N/m, a 4 N error moves it < 1 mm (seed 000's K_d sits on
/// a stiff UR3e). Across the blade and along its strokes, K_d stays 5000 N/m. Simulated
/// cut_off (`tests/cutting_sim.rs`): 500–1500 N/m give about the same force shape; at
/// 200 N/m and below the knife runs ahead of its path onto the board.
#[must_use]
pub fn in_food(base: &DmpMotionConfig, method: Method) -> DmpMotionConfig {
    let seed000 = Admittance::seed000();
    let admittance = if method.compensates() {
        let mut stiffness = seed000.stiffness;
        stiffness.z = base.compensation.position_gain();
        Admittance::critically_damped(seed000.mass, stiffness)
    } else {
        seed000
    };
    DmpMotionConfig {
        method,
        admittance: Some(admittance),
        gains: Gains {
            translational: nalgebra::Vector3::repeat(1500.0),
            rotational: nalgebra::Vector3::repeat(60.0),
            ..Gains::default()
        },
        hold_goal: true,
        ..*base
    }
}

/// Default bound on the push, N. Measured by the ablation (`sous bench knife-skills`, seed 1,
/// 630 runs): unbounded, cr-DMP's cut_in succeeded in 65 of 70 runs, at 10 N in 70 (cut_off
/// 67 and 66 of 70, the rest within a run); seed 000's lemon demonstrations push 9 N at most.
pub const MAX_PUSH: f64 = 10.0;

/// Default force at which a knife has given way fully, N: below the knife scene's 30 N limit
/// by what a stick–slip lurch adds in the safety layer's 10 ms look-ahead.
pub const GIVE_WAY: f64 = 20.0;

/// What `cut` is to the registry: name, category, ports (with units and defaults)
/// and the robot it needs.
pub fn spec() -> NodeSpec {
    NodeSpec::new("cut", Category::Action, "Cuts with a learned knife skill (cut_off | cut_in | shear) by p-, f- or cr-DMP (seed 000), ending at `target`; cr re-plans when the target moves.")
        .port(PortDecl::input("skill", ValueType::String, "`cut_off` (through to the board), `cut_in` (oblique, partway) or `shear` (along the surface)").default("cut_off").one_of(&["cut_off", "cut_in", "shear"]))
        .port(PortDecl::input("method", ValueType::String, "`p` (positions only), `f` (+ force compensation) or `cr` (+ re-planning)").default("cr").one_of(&["p", "f", "cr"]))
        .port(PortDecl::input("target", ValueType::Vector3, "where the knife edge ends (m, world frame): for cut_off, the board under the cut line; read every tick"))
        .port(PortDecl::input("max_force", ValueType::Float, "fail with `force_limit` above this force, N").default(40.0))
        .port(PortDecl::input("max_push", ValueType::Float, "most the arm presses the blade down, N: a crack's force grows with the push, so this bounds the cut's force on any food; an item that gives less than the skill's path asks holds the blade back (cut_off then fails, cut_in and shear end where they are)").default(MAX_PUSH).above(0.0))
        .port(PortDecl::input("give_way", ValueType::Float, "contact force at which the knife has given way fully, N: from 70 % of it the arm's push shrinks and the path slows, to none at it, so the force levels off below the cell's limit; a knife held back for 2 s of its path fails with `held_back`").default(GIVE_WAY).above(0.0))
        .port(tau_port())
        .needs(Capability::Robot)
}

/// Action `cut`: one learned knife skill (`cut_off`, `cut_in` or `shear`) by p-, f- or cr-DMP
/// (seed 000), ending at `target`; under cr the goal follows `target` when it moves by δ or
/// more.
pub struct Cut {
    pub(crate) skills: SkillContext,
    target: TargetHandle,
}

impl Cut {
    pub(crate) fn new(skills: SkillContext) -> Self {
        Cut {
            skills,
            target: TargetHandle::default(),
        }
    }
}

impl<W: Robot> Action<W> for Cut {
    fn on_start(&mut self, ctx: &mut TickContext<'_, W>) -> Status {
        or_fail(ctx, |ctx| {
            let skill_name: String = ctx.input("skill").map_err(invalid)?;
            if !matches!(skill_name.as_str(), "cut_off" | "cut_in" | "shear") {
                return Err(format!(
                    "invalid_input: skill `{skill_name}`: expected cut_off, cut_in or shear"
                ));
            }
            let method_name: String = ctx.input("method").map_err(invalid)?;
            let method = Method::parse(&method_name).ok_or_else(|| {
                format!("invalid_input: method `{method_name}`: expected p, f or cr")
            })?;
            let target = vector(ctx.input("target").map_err(invalid)?);
            let max_force: f64 = ctx.input("max_force").map_err(invalid)?;
            let max_push: f64 = ctx.input("max_push").map_err(invalid)?;
            let give_way: f64 = ctx.input("give_way").map_err(invalid)?;
            let tau = read_tau(ctx)?;
            let state = measured(ctx)?;
            let skill = self
                .skills
                .library
                .get(&skill_name)
                .map_err(|e| format!("no_demo: {e}"))?;
            let config = DmpMotionConfig {
                tau,
                max_force,
                keep_goal_depth: skill_name == "cut_off",
                max_push: Some(max_push),
                give_way: Some(GiveWay::from_force(give_way)),
                touch: Some(Touch::default()),
                ..in_food(&self.skills.base, method)
            };
            self.target = TargetHandle::default();
            self.target.set(target);
            let motion = DmpMotion::new(skill, &state.tcp, target, None, config)
                .map_err(|e| format!("invalid_input: {e}"))?
                .with_target(self.target.clone(), target);
            Ok(start_motion(ctx, Box::new(motion)))
        })
    }

    fn on_running(&mut self, ctx: &mut TickContext<'_, W>) -> Status {
        // The target may be updated by a perception branch running beside this node.
        if let Ok(target) = ctx.input::<[f64; 3]>("target") {
            self.target.set(vector(target));
        }
        poll_motion(ctx)
    }

    fn on_halted(&mut self, ctx: &mut TickContext<'_, W>) {
        ctx.world().withdraw();
    }
}
