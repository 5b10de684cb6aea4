//! Control nodes: tick a list of children and combine their statuses.

pub(crate) mod fallback;
pub(crate) mod if_then_else;
mod ordered;
pub(crate) mod parallel;
pub(crate) mod parallel_all;
pub(crate) mod reactive_fallback;
pub(crate) mod reactive_sequence;
pub(crate) mod sequence;
pub(crate) mod sequence_with_memory;
pub(crate) mod switch;
pub(crate) mod try_catch;
pub(crate) mod while_do_else;
