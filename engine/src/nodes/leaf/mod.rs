//! Logic leaves: constant statuses, waiting on the simulation clock, blackboard writes,
//! scripts and expression checks.

pub(crate) mod always_failure;
pub(crate) mod always_success;
pub(crate) mod check;
pub(crate) mod pop_front;
pub(crate) mod script;
pub(crate) mod script_condition;
pub(crate) mod set_blackboard;
pub(crate) mod unset_blackboard;
pub(crate) mod wait;
