//! The cutting board as a contact model: it carries the food items (they move with it when
//! the board is moved mid-mission) and stops the knife at its surface with a stiff contact.

use super::{CutTruth, CuttingLaw, FoodItem};
use crate::contact::{wrench_at, ContactModel, ToolShape, ToolState, Wrench};
use nalgebra::{Isometry3, Point3, Translation3, UnitQuaternion, Vector3};
use sous_skills::events::CutEvent;

/// Knife-on-board contact: a penalty spring with damping at each end of the part of the edge
/// over the board. Assumptions: k = 1·10⁵ N/m per end is far stiffer than the arm's
/// Cartesian impedance (≤ 2·10³ N/m), so the edge stops within a millimetre under tens of
/// newtons, yet with a ≈ 1 kg effective tool mass it stays stable at 1 kHz (both ends down:
/// ω·dt = √(2k/m)·dt ≈ 0.45);
/// c = 300 N·s/m per end damps the impact. The board never pulls (no adhesion).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BoardContact {
    /// Penalty stiffness per end of the edge, N/m.
    pub stiffness: f64,
    /// Damping per end, N·s/m.
    pub damping: f64,
}

impl Default for BoardContact {
    /// k = 1·10⁵ N/m, c = 300 N·s/m (see above).
    fn default() -> Self {
        BoardContact {
            stiffness: 1.0e5,
            damping: 300.0,
        }
    }
}

/// A rectangular cutting board and the food items on it.
#[derive(Clone, Debug)]
pub struct CuttingBoard {
    /// Board frame in the world: origin at the centre of the top surface, z its normal.
    pose: Isometry3<f64>,
    /// Half side lengths of the top surface along board x and y (m).
    half_extents: [f64; 2],
    items: Vec<FoodItem>,
    law: CuttingLaw,
    contact: BoardContact,
    /// The event label of the last knife step (ground truth for the event monitor).
    truth: CutTruth,
}

impl CuttingBoard {
    /// An empty board whose top surface is centred at `pose` with the given full size (m).
    pub fn new(pose: Isometry3<f64>, size: [f64; 2]) -> Self {
        CuttingBoard {
            pose,
            half_extents: [size[0] / 2.0, size[1] / 2.0],
            items: Vec::new(),
            law: CuttingLaw::default(),
            contact: BoardContact::default(),
            truth: CutTruth::default(),
        }
    }

    /// The board with `item` added on it.
    #[must_use]
    pub fn with_item(mut self, item: FoodItem) -> Self {
        self.items.push(item);
        self
    }

    /// The board whose items are cut under `law`.
    #[must_use]
    pub fn with_law(mut self, law: CuttingLaw) -> Self {
        self.law = law;
        self
    }

    /// The board with the knife-on-board contact `contact`.
    #[must_use]
    pub fn with_contact(mut self, contact: BoardContact) -> Self {
        self.contact = contact;
        self
    }

    /// The board labelling knife steps with `truth` (e.g. other thresholds).
    #[must_use]
    pub fn with_truth(mut self, truth: CutTruth) -> Self {
        self.truth = truth;
        self
    }

    /// What really happened in the last knife step (see [`CutTruth::label`]).
    pub fn cut_event_truth(&self) -> CutEvent {
        self.truth.event()
    }

    /// Moves the board (and the items on it) to a new pose of its top surface.
    pub fn set_pose(&mut self, pose: Isometry3<f64>) {
        self.pose = pose;
    }

    /// Board frame in the world: origin at the centre of the top surface, z its normal.
    pub fn pose(&self) -> &Isometry3<f64> {
        &self.pose
    }

    /// World height of the board's top surface under its centre (m).
    pub fn surface_height(&self) -> f64 {
        self.pose.translation.z
    }

    /// The items on the board, in scene order.
    pub fn items(&self) -> &[FoodItem] {
        &self.items
    }

    /// The items, to change (e.g. a test giving one a skin).
    pub fn items_mut(&mut self) -> &mut [FoodItem] {
        &mut self.items
    }

    /// World pose of item `index`'s frame (origin on the board under its centre, z up).
    pub fn item_pose(&self, index: usize) -> Option<Isometry3<f64>> {
        self.items
            .get(index)
            .map(|item| self.pose * item_offset(item))
    }

    /// The stiff board under the knife edge: a spring and damper at each end of the part of
    /// the edge above the board's rectangle, pushing along the board normal.
    fn board_wrench(&self, tool: &ToolState, length: f64) -> Wrench {
        let tcp = tool.pose.translation.vector;
        let edge = tool.pose.rotation * Vector3::x();
        let normal = self.pose.rotation * Vector3::z();
        let v = tool.twist.fixed_rows::<3>(0).into_owned();
        let omega = tool.twist.fixed_rows::<3>(3).into_owned();
        // Clip the edge to the board rectangle in the board frame (Liang–Barsky).
        let a = self
            .pose
            .inverse_transform_point(&Point3::from(tcp - edge * (length / 2.0)));
        let b = self
            .pose
            .inverse_transform_point(&Point3::from(tcp + edge * (length / 2.0)));
        let (mut t0, mut t1) = (0.0f64, 1.0f64);
        for axis in 0..2 {
            let (p, d, h) = (a[axis], b[axis] - a[axis], self.half_extents[axis]);
            if d.abs() < 1e-15 {
                if p.abs() > h {
                    return Wrench::zeros();
                }
                continue;
            }
            let (s0, s1) = ((-h - p) / d, (h - p) / d);
            t0 = t0.max(s0.min(s1));
            t1 = t1.min(s0.max(s1));
        }
        if t0 > t1 {
            return Wrench::zeros();
        }
        let mut wrench = Wrench::zeros();
        for t in [t0, t1] {
            let local = a + (b - a) * t;
            let depth = -local.z;
            if depth <= 0.0 {
                continue;
            }
            let world = self.pose * local;
            let approach = (v + omega.cross(&(world.coords - tcp))).dot(&normal);
            let push = (self.contact.stiffness * depth - self.contact.damping * approach).max(0.0);
            wrench += wrench_at(&tcp, &world.coords, &(normal * push));
        }
        wrench
    }
}

fn item_offset(item: &FoodItem) -> Isometry3<f64> {
    Isometry3::from_parts(
        Translation3::new(item.position[0], item.position[1], 0.0),
        UnitQuaternion::from_euler_angles(0.0, 0.0, item.yaw),
    )
}

impl ContactModel for CuttingBoard {
    /// The knife against the board and every item on it, in the items' fixed order; the
    /// disc probe against the items (its contact with the board's surface is the
    /// furniture's, `world.rs`). The items stay where they were placed on the board (no
    /// sliding, tipping or falling slices). A rolling pin does not touch the board model.
    fn step(&mut self, tool: &ToolState, dt: f64) -> Wrench {
        match tool.shape {
            ToolShape::Knife { length, .. } => {
                let board = self.board_wrench(tool, length);
                let mut wrench = board;
                for item in &mut self.items {
                    let pose = self.pose * item_offset(item);
                    wrench += item.knife_step(tool, &pose, &self.law, dt);
                }
                self.truth.label(
                    dt,
                    board.fixed_rows::<3>(0).norm(),
                    self.items.iter().map(FoodItem::knife_contact),
                );
                wrench
            }
            ToolShape::DiscProbe { .. } => {
                let mut wrench = Wrench::zeros();
                for item in &mut self.items {
                    let pose = self.pose * item_offset(item);
                    wrench += item.probe_step(tool, &pose);
                }
                wrench
            }
            ToolShape::RollingPin { .. } => Wrench::zeros(),
        }
    }

    fn cut_event(&self) -> Option<CutEvent> {
        Some(self.truth.event())
    }
}
