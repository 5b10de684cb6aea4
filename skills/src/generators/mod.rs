//! Motion generators the skill nodes hand to the robot: the DMP skill motion (p/f/cr-DMP)
//! and guarded moves, height holding against a push, a frame turn for replaying a demonstration along another direction,
//! seed 002's force policy, plus the library of skills fitted to the shipped demonstrations.

pub mod dmp_motion;
pub mod force_policy;
pub mod give_way;
pub mod guarded;
pub mod height_hold;
pub mod library;
pub mod touch;
pub mod turned;

pub use dmp_motion::{DmpMotion, DmpMotionConfig, Method, TargetHandle};
pub use give_way::GiveWay;
pub use guarded::{GuardedMove, GuardedMoveConfig, ProbeReading, ProbeResult};
pub use height_hold::{HeightHold, HeightHoldConfig};
pub use library::{FittedSkill, SkillError, SkillLibrary, SKILL_COLUMNS};
pub use touch::Touch;
pub use turned::Turned;
