//! Cutting events (seed 001 §5.3.2, SliceNet's six classes): what the knife is doing, as a
//! shared vocabulary for the event monitor that infers it from force and motion
//! ([`monitor`]) and for the simulator that knows it ([`CutEvent`] is its ground-truth label).

pub mod monitor;

pub use monitor::{EventMonitor, EventMonitorConfig, MonitorReading};

use std::fmt;
use std::str::FromStr;

/// What the knife is doing at one instant. The snake_case names are part of the tree format
/// (`cut_event: { is: through, event: $event }`).
///
/// Seed 001 trains SliceNet on hitting / scraping the board, hitting / scraping an object,
/// slicing and in-air; here hitting and scraping the board are one contact (`on_board`), and
/// the board reached at the bottom of a finished cut is `through`, which is what a slicing
/// skill waits for.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum CutEvent {
    /// No contact: the blade moves in free space (or in a kerf without touching it).
    InAir,
    /// The edge presses an item without a crack running: first touch, an elastic press, a
    /// crack arrested (a sawing stroke reversing), the knife paused in its kerf.
    OnItem,
    /// A crack runs ahead of the edge: the knife advances into the item.
    Slicing,
    /// The blade rubs along the item (on its surface or in its kerf) without biting: it moves
    /// along its edge and the crack does not advance (seed 001's scraping / slipping).
    Slipping,
    /// The edge is on the cutting board away from a finished cut: it hit the board or scrapes
    /// along it.
    OnBoard,
    /// The cut has gone through: the edge is in a kerf that reaches the board, until it is
    /// lifted out of the item.
    Through,
}

impl CutEvent {
    /// Every event, in the order of the tree format's documentation.
    pub const ALL: [CutEvent; 6] = [
        CutEvent::InAir,
        CutEvent::OnItem,
        CutEvent::Slicing,
        CutEvent::Slipping,
        CutEvent::OnBoard,
        CutEvent::Through,
    ];

    /// The names trees use, in the order of [`CutEvent::ALL`] (and of the declaration).
    pub const NAMES: [&'static str; 6] = [
        "in_air", "on_item", "slicing", "slipping", "on_board", "through",
    ];

    /// The name trees use.
    pub fn as_str(self) -> &'static str {
        CutEvent::NAMES[self as usize]
    }

    /// Whether the knife touches an item and nothing else (the events a slicing skill runs in).
    pub fn is_on_item(self) -> bool {
        matches!(
            self,
            CutEvent::OnItem | CutEvent::Slicing | CutEvent::Slipping
        )
    }

    /// The names, comma-separated, for error messages.
    pub fn names() -> String {
        CutEvent::ALL
            .iter()
            .map(|e| e.as_str())
            .collect::<Vec<_>>()
            .join(", ")
    }
}

impl fmt::Display for CutEvent {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.as_str())
    }
}

impl FromStr for CutEvent {
    type Err = String;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        CutEvent::ALL
            .iter()
            .copied()
            .find(|e| e.as_str() == s)
            .ok_or_else(|| format!("unknown cut event `{s}` (known: {})", CutEvent::names()))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_round_trip_and_unknown_names_list_the_known_ones() {
        for e in CutEvent::ALL {
            assert_eq!(e.as_str().parse::<CutEvent>(), Ok(e));
            assert_eq!(e.to_string(), e.as_str());
        }
        let err = "sawing".parse::<CutEvent>().unwrap_err();
        assert!(err.contains("sawing") && err.contains("through"), "{err}");
    }
}
