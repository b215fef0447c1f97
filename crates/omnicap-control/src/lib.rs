//! # omnicap-control
//!
//! The fall-avoidance controller of the paper's Section V (model.md
//! section 7), for a robot's control loop: given the CoM state, the feet and
//! a footstep planner's reference landing position, it decides how many
//! steps the robot needs, where the swing foot must land and how long the
//! step takes.
//!
//! [`Controller::decide`] takes `&self`, never allocates, never locks and
//! never panics, for any input (a test counts allocations). It evaluates
//! the level L(x, u) of every candidate landing position with
//! [`omnicap_core::Problem::candidate_level`], the same function whose fixed
//! point the offline solver computes.

mod controller;
mod decision;
mod frames;
mod options;
mod pruning;
mod selection;

pub use controller::Controller;
pub use decision::{Decision, Landing, Outcome, OutcomeKind};
pub use frames::{
    MAX_WORLD_COORD_M, Side, Situation, SupportFrame, SupportPoint, SupportVector, WorldPoint,
    WorldVector,
};
pub use options::{ControllerOptions, Lookup, REFINE_RANGE};

/// Errors building a controller.
#[derive(Debug, thiserror::Error, Clone, PartialEq)]
pub enum ControlError {
    /// The level table does not fit the problem's grid (or another error
    /// of the model crate).
    #[error(transparent)]
    Core(#[from] omnicap_core::CoreError),
    /// A controller option is out of range.
    #[error("invalid controller option `{field}`: {reason}")]
    InvalidOption {
        /// The option.
        field: &'static str,
        /// What is wrong.
        reason: String,
    },
}
