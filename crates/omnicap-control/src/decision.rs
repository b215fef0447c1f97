//! What the controller decides.

use omnicap_core::{Polar, State, UNCAPTURABLE};

/// The kind of decision.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Outcome {
    /// The ICP lies inside the support foot: no step needed (N = 0).
    Balanced,
    /// A step to the chosen landing position captures the robot in N steps.
    Step,
    /// No candidate has a finite level; the landing is a best effort (the
    /// candidate that brings the ICP nearest the new support foot).
    NotCapturable,
    /// Some input was not finite; nothing was decided.
    InvalidInput,
}

/// The controller's decision.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Decision {
    /// What kind of decision this is.
    pub outcome: Outcome,
    /// Steps to capture N: `Some(0)` when balanced, `Some(N)` for a step,
    /// `None` when not capturable or invalid.
    pub steps: Option<u8>,
    /// Landing position of the swing foot in world xy, m (`None` when balanced or invalid).
    pub landing_world: Option<[f64; 2]>,
    /// The same in the support frame (polar).
    pub landing_support: Option<Polar>,
    /// Step duration tau of eq. 7 from the swing foot's true position, s.
    pub step_duration_s: Option<f64>,
    /// The ICP in world xy (eq. 2), m: `Some` from [`crate::Controller::decide`],
    /// `None` from [`crate::Controller::decide_state`], which knows no world
    /// frame (the support-frame ICP is `state.icp`).
    pub icp_world: Option<[f64; 2]>,
    /// The state x in the support frame (eq. 5).
    pub state: State,
    /// The state whose region was used (x itself, or its nearest grid state).
    pub lookup_state: State,
    /// Index of the chosen candidate.
    pub candidate: Option<usize>,
    /// Level L(x, u) of the chosen candidate (255 = not capturable).
    pub input_level: u8,
}

/// The decision for input that is not valid: nothing decided.
pub(crate) fn invalid(x: State) -> Decision {
    Decision {
        outcome: Outcome::InvalidInput,
        steps: None,
        landing_world: None,
        landing_support: None,
        step_duration_s: None,
        icp_world: None,
        state: x,
        lookup_state: x,
        candidate: None,
        input_level: UNCAPTURABLE,
    }
}
