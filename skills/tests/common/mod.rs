//! Test double of a robot cell for the skills' tests: a position-controlled arm that puts its
//! TCP exactly on the setpoint (as the stiff UR3e under admittance in seed 000), over a board
//! with one item whose resistance is elastic until a cutting force, then plastic. A fixture
//! for unit tests, not the simulator (that is `sous-sim`).

#![allow(dead_code)] // each test binary uses part of the fixture

use nalgebra::{Isometry3, Vector3, Vector6};
use sous_engine::{World, WorldError};
use sous_skills::{JointVector, MotionGenerator, MotionStatus, Robot, RobotError, RobotState};

/// Elastic–plastic item on a rigid board (world frame, m, N). The knife indents the item
/// elastically with `stiffness` until the force reaches `cut_force`, then the item gives way
/// (its surface moves down with the knife): a crude stand-in for fracture. The last layer,
/// thinner than the indentation that cuts, parts at once: the knife is then through.
#[derive(Clone, Copy, Debug)]
pub struct Item {
    pub centre_xy: [f64; 2],
    pub half_width: f64,
    pub bottom: f64,
    pub top: f64,
    pub stiffness: f64,
    pub cut_force: f64,
}

/// Board surface height, m, and its contact stiffness, N/m.
pub const BOARD_TOP: f64 = 0.02;
const BOARD_STIFFNESS: f64 = 2e5;

pub struct TestCell {
    pub time: f64,
    pub tcp: Isometry3<f64>,
    /// TCP linear velocity over the last step (the arm is exactly where it is told).
    pub velocity: Vector3<f64>,
    pub wrench: Vector6<f64>,
    pub item: Option<Item>,
    /// Height of the rigid surface under the item (the board), m.
    pub board_top: f64,
    /// Current surface of the item under the knife (goes down as it is cut).
    surface: f64,
    /// Shift of the board and item along x, applied at `move_at` (a board moving mid-cut).
    pub board_shift: Option<(f64, Vector3<f64>)>,
    shifted: bool,
    generator: Option<Box<dyn MotionGenerator>>,
    last_status: MotionStatus,
    /// (time, z, fz) per step, for force-profile comparisons.
    pub log: Vec<(f64, f64, f64)>,
}

impl TestCell {
    pub fn new(tcp: Isometry3<f64>, item: Option<Item>) -> Self {
        TestCell {
            time: 0.0,
            tcp,
            velocity: Vector3::zeros(),
            wrench: Vector6::zeros(),
            surface: item.map_or(f64::NEG_INFINITY, |i| i.top),
            item,
            board_top: BOARD_TOP,
            board_shift: None,
            shifted: false,
            generator: None,
            last_status: MotionStatus::Succeeded,
            log: Vec::new(),
        }
    }

    pub fn item_centre(&self) -> Option<Vector3<f64>> {
        self.item
            .map(|i| Vector3::new(i.centre_xy[0], i.centre_xy[1], i.bottom))
    }

    fn contact_force(&mut self, p: &Vector3<f64>) -> f64 {
        let mut f = 0.0;
        if let Some(item) = self.item {
            let inside = (p.x - item.centre_xy[0]).abs() < item.half_width
                && (p.y - item.centre_xy[1]).abs() < item.half_width;
            if inside && p.z < self.surface && self.surface > item.bottom {
                let elastic = item.stiffness * (self.surface - p.z);
                if elastic > item.cut_force {
                    let yield_depth = item.cut_force / item.stiffness;
                    self.surface = p.z + yield_depth;
                    if self.surface - item.bottom < yield_depth {
                        self.surface = item.bottom;
                    }
                    f += item.cut_force;
                } else {
                    f += elastic;
                }
            }
        }
        if p.z < self.board_top {
            f += BOARD_STIFFNESS * (self.board_top - p.z);
        }
        f
    }
}

impl Robot for TestCell {
    fn robot_state(&self) -> Result<RobotState, RobotError> {
        Ok(RobotState {
            time: self.time,
            q: JointVector::zeros(),
            dq: JointVector::zeros(),
            tcp: self.tcp,
            tcp_twist: Vector6::new(
                self.velocity.x,
                self.velocity.y,
                self.velocity.z,
                0.0,
                0.0,
                0.0,
            ),
            wrench: self.wrench,
        })
    }

    fn execute(&mut self, generator: Box<dyn MotionGenerator>) -> Result<(), RobotError> {
        self.last_status = generator.status();
        self.generator = Some(generator);
        Ok(())
    }

    fn withdraw(&mut self) {
        self.generator = None;
    }

    fn motion_status(&self) -> MotionStatus {
        match &self.generator {
            Some(g) => g.status(),
            None => self.last_status.clone(),
        }
    }
}

impl World for TestCell {
    fn time(&self) -> f64 {
        self.time
    }

    fn advance(&mut self, dt: f64) -> Result<(), WorldError> {
        let steps = (dt / 1e-3).round().max(1.0) as usize;
        for _ in 0..steps {
            if let Some((at, shift)) = self.board_shift {
                if !self.shifted && self.time >= at {
                    self.shifted = true;
                    if let Some(item) = self.item.as_mut() {
                        item.centre_xy[0] += shift.x;
                        item.centre_xy[1] += shift.y;
                    }
                }
            }
            let state = self.robot_state().map_err(|e| WorldError(e.to_string()))?;
            if let Some(g) = self.generator.as_mut() {
                let sp = g.step(&state, 1e-3);
                self.velocity = (sp.pose.translation.vector - self.tcp.translation.vector) / 1e-3;
                self.tcp = sp.pose;
                self.last_status = g.status();
            }
            let p = self.tcp.translation.vector;
            let fz = self.contact_force(&p);
            self.wrench = Vector6::new(0.0, 0.0, fz, 0.0, 0.0, 0.0);
            self.time += 1e-3;
            self.log.push((self.time, p.z, fz));
        }
        Ok(())
    }
}

/// A lemon-like reference item centred at `x`, 6 cm tall on the board.
pub fn lemon() -> Item {
    Item {
        centre_xy: [0.5, 0.0],
        half_width: 0.03,
        bottom: BOARD_TOP,
        top: BOARD_TOP + 0.06,
        stiffness: 2000.0,
        cut_force: 6.0,
    }
}

/// A dough-like slab on the table (z = 0): 1.5 cm thick, yielding at 15 N.
pub fn dough_slab() -> Item {
    Item {
        centre_xy: [0.5, 0.0],
        half_width: 0.15,
        bottom: 0.0,
        top: 0.015,
        stiffness: 3000.0,
        cut_force: 15.0,
    }
}

/// The cell a skill's demonstration is recorded in: a lemon on the board for knife skills,
/// dough on the table for rolling (seed 000 and seed 003's reference materials).
pub fn demo_cell(skill: sous_skills::demo::SkillDemo, start: Isometry3<f64>) -> TestCell {
    use sous_skills::demo::SkillDemo;
    match skill {
        SkillDemo::RollForward | SkillDemo::RollBack => {
            let mut cell = TestCell::new(start, Some(dough_slab()));
            cell.board_top = 0.0;
            cell
        }
        _ => TestCell::new(start, Some(lemon())),
    }
}

/// Runs the cell until the motion finishes or `max_time` passes; returns the final status.
pub fn run(cell: &mut TestCell, max_time: f64) -> MotionStatus {
    let end = cell.time + max_time;
    while cell.time < end {
        cell.advance(0.01).expect("advance");
        let status = cell.motion_status();
        if !status.is_running() {
            return status;
        }
    }
    cell.motion_status()
}

/// Cosine similarity of two equally long series (seed 000 Table I's e_f).
pub fn cosine_similarity(a: &[f64], b: &[f64]) -> f64 {
    let dot: f64 = a.iter().zip(b).map(|(x, y)| x * y).sum();
    let na: f64 = a.iter().map(|x| x * x).sum::<f64>().sqrt();
    let nb: f64 = b.iter().map(|x| x * x).sum::<f64>().sqrt();
    dot / (na * nb)
}
