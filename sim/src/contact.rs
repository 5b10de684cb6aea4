//! The seam between the arm simulation and the material models (dough, food): each control
//! step the cell gives every model the tool's geometry and motion, and applies the wrench the
//! model returns to the tool body. Models update their own state (rolled dough, cut depth).

use nalgebra::{Isometry3, Vector3, Vector6};
use sous_skills::events::CutEvent;

/// The tool's geometry: the skills' type, which also knows where the tool touches first.
pub use sous_skills::tool::ToolShape;

/// The tool's state during one control step, as a material model sees it. World frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ToolState {
    /// The tool's geometry (TCP frame).
    pub shape: ToolShape,
    /// TCP pose.
    pub pose: Isometry3<f64>,
    /// TCP twist `[v; ω]`, m/s and rad/s.
    pub twist: Vector6<f64>,
}

/// A wrench `[f; τ]` the material exerts on the tool, world frame, taken about the TCP (N, N·m).
pub type Wrench = Vector6<f64>;

/// A material that the tool can touch. Called once per control step, in a fixed order, so a
/// mission stays deterministic.
pub trait ContactModel: Send {
    /// Advances the material by `dt` seconds under the tool's motion and returns the reaction
    /// wrench on the tool (zero when not in contact).
    fn step(&mut self, tool: &ToolState, dt: f64) -> Wrench;

    /// The cutting event the last step really was, for a model that knows (the cutting
    /// board with its food); `None` for the others. Ground truth for the event monitor.
    fn cut_event(&self) -> Option<CutEvent> {
        None
    }
}

/// The force `f` applied at point `p` (world) as a wrench about `tcp` (world).
pub fn wrench_at(tcp: &Vector3<f64>, p: &Vector3<f64>, f: &Vector3<f64>) -> Wrench {
    let t = (p - tcp).cross(f);
    Vector6::new(f.x, f.y, f.z, t.x, t.y, t.z)
}
