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

use std::str::FromStr;

use omnicap_core::{Candidate, Polar, Problem, State, StateParts, UNCAPTURABLE};

/// Errors building a controller.
#[derive(Debug, thiserror::Error, Clone, PartialEq)]
pub enum ControlError {
    /// The level table does not fit the problem's grid.
    #[error(transparent)]
    Table(#[from] omnicap_core::CoreError),
    /// A controller option is out of range.
    #[error("invalid controller option `{field}`: {reason}")]
    Option {
        /// The option.
        field: &'static str,
        /// What is wrong.
        reason: String,
    },
}

/// Which foot supports the robot.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Side {
    /// Right foot on the ground; the left foot swings (on the +y side).
    Right,
    /// Left foot on the ground; the right foot swings (on the -y side).
    Left,
}

impl Side {
    /// The other foot.
    pub fn other(self) -> Side {
        match self {
            Side::Right => Side::Left,
            Side::Left => Side::Right,
        }
    }
    /// Lower-case name.
    pub fn as_str(self) -> &'static str {
        match self {
            Side::Right => "right",
            Side::Left => "left",
        }
    }
}

impl FromStr for Side {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        match s {
            "right" => Ok(Side::Right),
            "left" => Ok(Side::Left),
            other => Err(format!("expected \"right\" or \"left\", got {other:?}")),
        }
    }
}

/// How the state is looked up (model.md section 7.3).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Lookup {
    /// L(x, u) at the true state x (default).
    #[default]
    Exact,
    /// The paper's eq. 28: the nearest grid state's region.
    NearestGrid,
}

impl Lookup {
    /// Name as on the command line.
    pub fn as_str(self) -> &'static str {
        match self {
            Lookup::Exact => "exact",
            Lookup::NearestGrid => "nearest-grid",
        }
    }
}

impl FromStr for Lookup {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        match s {
            "exact" => Ok(Lookup::Exact),
            "nearest-grid" => Ok(Lookup::NearestGrid),
            other => Err(format!(
                "expected \"exact\" or \"nearest-grid\", got {other:?}"
            )),
        }
    }
}

/// Controller settings.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ControllerOptions {
    /// State lookup mode.
    pub lookup: Lookup,
    /// Candidate landing positions: the input grid refined this many times
    /// per axis (1 = U_grid itself), `1..=16`.
    pub refine: u32,
}

impl Default for ControllerOptions {
    fn default() -> Self {
        ControllerOptions {
            lookup: Lookup::Exact,
            refine: 1,
        }
    }
}

/// The support frame of model.md section 1: origin at the support foot, x
/// forward, y mirrored for left support so that the swing foot is on +y.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SupportFrame {
    /// Support foot centre in world xy, m.
    pub origin_world: [f64; 2],
    /// Which foot supports.
    pub side: Side,
}

impl SupportFrame {
    /// World xy to support-frame xy.
    #[inline]
    pub fn support_from_world(&self, p: [f64; 2]) -> [f64; 2] {
        let d = [p[0] - self.origin_world[0], p[1] - self.origin_world[1]];
        match self.side {
            Side::Right => d,
            Side::Left => [d[0], -d[1]],
        }
    }
    /// Support-frame xy to world xy.
    #[inline]
    pub fn world_from_support(&self, p: [f64; 2]) -> [f64; 2] {
        let d = match self.side {
            Side::Right => p,
            Side::Left => [p[0], -p[1]],
        };
        [d[0] + self.origin_world[0], d[1] + self.origin_world[1]]
    }
    /// A vector (not a point) from world to support frame.
    #[inline]
    pub fn support_from_world_vector(&self, v: [f64; 2]) -> [f64; 2] {
        match self.side {
            Side::Right => v,
            Side::Left => [v[0], -v[1]],
        }
    }
}

/// What the controller is told each cycle, all in world xy.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Situation {
    /// CoM position, m.
    pub com_world: [f64; 2],
    /// CoM velocity, m/s.
    pub com_vel_world: [f64; 2],
    /// Support foot side.
    pub support_side: Side,
    /// Support foot centre, m.
    pub support_world: [f64; 2],
    /// Swing foot position, m.
    pub swing_world: [f64; 2],
    /// The footstep planner's reference landing position, m.
    pub reference_world: [f64; 2],
}

impl Situation {
    /// The support frame of this situation.
    pub fn frame(&self) -> SupportFrame {
        SupportFrame {
            origin_world: self.support_world,
            side: self.support_side,
        }
    }

    fn is_finite(&self) -> bool {
        [
            self.com_world,
            self.com_vel_world,
            self.support_world,
            self.swing_world,
            self.reference_world,
        ]
        .iter()
        .flatten()
        .all(|v| v.is_finite())
    }
}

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
    /// The ICP in world xy (eq. 2), m.
    pub icp_world: [f64; 2],
    /// The state x in the support frame (eq. 5).
    pub state: State,
    /// The state whose region was used (x itself, or its nearest grid state).
    pub lookup_state: State,
    /// Index of the chosen candidate.
    pub candidate: Option<usize>,
    /// Level L(x, u) of the chosen candidate (255 = not capturable).
    pub input_level: u8,
}

/// The fall-avoidance controller over a solved level table.
#[derive(Debug, Clone)]
pub struct Controller {
    problem: Problem,
    levels: Vec<u8>,
    candidates: Vec<Candidate>,
    options: ControllerOptions,
}

impl Controller {
    /// A controller for a problem and its solved level table.
    pub fn new(
        problem: Problem,
        levels: Vec<u8>,
        options: ControllerOptions,
    ) -> Result<Self, ControlError> {
        problem.check_table(&levels)?;
        if !(1..=16).contains(&options.refine) {
            return Err(ControlError::Option {
                field: "refine",
                reason: format!("must lie in 1..=16, got {}", options.refine),
            });
        }
        let candidates = omnicap_core::candidates(&problem, options.refine);
        Ok(Controller {
            problem,
            levels,
            candidates,
            options,
        })
    }

    /// The problem.
    pub fn problem(&self) -> &Problem {
        &self.problem
    }
    /// The level table.
    pub fn levels(&self) -> &[u8] {
        &self.levels
    }
    /// The candidate landing positions, in the order regions are reported.
    pub fn candidates(&self) -> &[Candidate] {
        &self.candidates
    }
    /// The options.
    pub fn options(&self) -> ControllerOptions {
        self.options
    }

    /// The state x in the support frame, the ICP in world xy and the
    /// reference in the support frame.
    #[inline]
    pub fn state_of(&self, s: &Situation) -> (State, [f64; 2], [f64; 2]) {
        let omega0 = self.problem.model().omega0();
        let icp_world = [
            s.com_world[0] + s.com_vel_world[0] / omega0,
            s.com_world[1] + s.com_vel_world[1] / omega0,
        ];
        let frame = s.frame();
        let icp = frame.support_from_world(icp_world);
        let swing = frame.support_from_world(s.swing_world);
        let reference = frame.support_from_world(s.reference_world);
        let x = State {
            icp: Polar::from_xy(icp[0], icp[1]),
            swing: Polar::from_xy(swing[0], swing[1]),
        };
        (x, icp_world, reference)
    }

    /// Decides the next step (model.md section 7). Never allocates or panics.
    #[inline]
    pub fn decide(&self, s: &Situation) -> Decision {
        self.decide_inner(s, None)
    }

    /// [`Controller::decide`], also writing L(x_lookup, u) of every candidate
    /// into `region` (in [`Controller::candidates`] order; a shorter slice
    /// receives a prefix). Balanced or invalid situations leave it untouched.
    #[inline]
    pub fn decide_with_region(&self, s: &Situation, region: &mut [u8]) -> Decision {
        self.decide_inner(s, Some(region))
    }

    fn decide_inner(&self, s: &Situation, region: Option<&mut [u8]>) -> Decision {
        let (x, icp_world, reference) = self.state_of(s);
        let mut d = self.decide_state(&x, reference, region);
        d.icp_world = icp_world;
        if !s.is_finite() {
            d = invalid(x, icp_world);
        }
        if let Some(u) = d.landing_support {
            d.landing_world = Some(s.frame().world_from_support(u.to_xy()));
        }
        d
    }

    /// The decision for a support-frame state and reference landing point
    /// (support-frame xy). `landing_world` is left `None`; `icp_world` holds
    /// the ICP in the support frame.
    pub fn decide_state(
        &self,
        x: &State,
        reference: [f64; 2],
        region: Option<&mut [u8]>,
    ) -> Decision {
        let icp_xy = x.icp.to_xy();
        if !x.is_finite() || !reference[0].is_finite() || !reference[1].is_finite() || x.icp.r < 0.0
        {
            return invalid(*x, icp_xy);
        }
        let model = self.problem.model();
        if x.icp.r < model.foot_radius_m() {
            return Decision {
                outcome: Outcome::Balanced,
                steps: Some(0),
                landing_world: None,
                landing_support: None,
                step_duration_s: None,
                icp_world: icp_xy,
                state: *x,
                lookup_state: *x,
                candidate: None,
                input_level: 0,
            };
        }
        let lookup_state = match self.options.lookup {
            Lookup::Exact => *x,
            Lookup::NearestGrid => match self.problem.grid().nearest_state(x) {
                Some(i) => self
                    .problem
                    .grid()
                    .state(self.problem.grid().state_index(i)),
                None => return invalid(*x, icp_xy),
            },
        };
        let parts = StateParts::new(&lookup_state);
        let mut best = (UNCAPTURABLE, f64::INFINITY, usize::MAX);
        let want_region = region.is_some();
        let mut region = region;
        for (k, c) in self.candidates.iter().enumerate() {
            let dx = c.input_xy[0] - reference[0];
            let dy = c.input_xy[1] - reference[1];
            let d2 = dx * dx + dy * dy;
            // Nothing beats a nearer candidate of level 1.
            if !want_region && best.0 == 1 && d2 >= best.1 {
                continue;
            }
            let tau = self.problem.candidate_duration_s(&parts, c);
            let bound = self.problem.candidate_radius_lower_bound(&parts, c, tau);
            // Farther from the reference, this candidate must reach P0 to matter.
            let hopeless = bound > c.reach_m
                || (!want_region && d2 >= best.1 && best.0 == 2 && bound >= c.capture_reach_m);
            let level = if hopeless {
                UNCAPTURABLE
            } else {
                self.problem
                    .candidate_level_with_duration(&self.levels, &parts, c, tau)
            };
            if let Some(r) = region.as_deref_mut().and_then(|r| r.get_mut(k)) {
                *r = level;
            }
            if level < best.0 || (level == best.0 && d2 < best.1) {
                best = (level, d2, k);
            }
        }
        let true_parts = StateParts::new(x);
        let (outcome, k) = if best.0 != UNCAPTURABLE {
            (Outcome::Step, best.2)
        } else {
            // Best effort: the candidate that minimises r_cp' from the true state.
            let mut arg = (f64::INFINITY, 0usize);
            for (k, c) in self.candidates.iter().enumerate() {
                let tau = self.problem.candidate_duration_s(&true_parts, c);
                let bound = self
                    .problem
                    .candidate_radius_lower_bound(&true_parts, c, tau);
                if bound > 0.0 && bound * bound >= arg.0 {
                    continue;
                }
                let icp = self.problem.candidate_reset_icp(&true_parts, c, tau);
                let r2 = icp[0] * icp[0] + icp[1] * icp[1];
                if r2 < arg.0 {
                    arg = (r2, k);
                }
            }
            (Outcome::NotCapturable, arg.1)
        };
        let Some(c) = self.candidates.get(k) else {
            return invalid(*x, icp_xy);
        };
        Decision {
            outcome,
            steps: (outcome == Outcome::Step).then_some(best.0),
            landing_world: None,
            landing_support: Some(c.input),
            step_duration_s: Some(model.step_duration_xy(x.swing.to_xy(), c.input_xy)),
            icp_world: icp_xy,
            state: *x,
            lookup_state,
            candidate: Some(k),
            input_level: if outcome == Outcome::Step {
                best.0
            } else {
                UNCAPTURABLE
            },
        }
    }
}

fn invalid(x: State, icp: [f64; 2]) -> Decision {
    Decision {
        outcome: Outcome::InvalidInput,
        steps: None,
        landing_world: None,
        landing_support: None,
        step_duration_s: None,
        icp_world: icp,
        state: x,
        lookup_state: x,
        candidate: None,
        input_level: UNCAPTURABLE,
    }
}
