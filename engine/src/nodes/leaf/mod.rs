//! Logic leaves: constant statuses, waiting on the simulation clock, blackboard writes and
//! expression checks.

pub(crate) mod always;
pub(crate) mod check;
pub(crate) mod pop_front;
pub(crate) mod set_blackboard;
pub(crate) mod wait;
