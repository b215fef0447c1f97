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

use omnicap_core::kernel::{ResetSlices, StateParts};
use omnicap_core::{Candidate, CandidateSet, Polar, Problem, State, UNCAPTURABLE};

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

/// Allowed candidate refinements, [`ControllerOptions::refine`].
pub const REFINE_RANGE: std::ops::RangeInclusive<u32> = 1..=16;

impl ControllerOptions {
    /// Checks every option (the one place they are range-checked; the
    /// controller and the command line both call it). Errors name the
    /// option.
    pub fn validate(&self) -> Result<(), ControlError> {
        if !REFINE_RANGE.contains(&self.refine) {
            return Err(ControlError::InvalidOption {
                field: "refine",
                reason: format!(
                    "must lie in {}..={}, got {}",
                    REFINE_RANGE.start(),
                    REFINE_RANGE.end(),
                    self.refine
                ),
            });
        }
        Ok(())
    }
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

    /// The first input the controller refuses, by field name: a coordinate
    /// that is not finite, or a position farther than
    /// [`MAX_WORLD_COORD_M`] from the world origin (there one ulp exceeds
    /// 1e-10 m, and the state relative to the foot could not be
    /// represented). Velocities may be any finite value. `None`: all valid.
    pub fn invalid_field(&self) -> Option<&'static str> {
        let fields = [
            ("com_world", self.com_world, MAX_WORLD_COORD_M),
            ("com_vel_world", self.com_vel_world, f64::INFINITY),
            ("support_world", self.support_world, MAX_WORLD_COORD_M),
            ("swing_world", self.swing_world, MAX_WORLD_COORD_M),
            ("reference_world", self.reference_world, MAX_WORLD_COORD_M),
        ];
        fields
            .iter()
            .find(|(_, v, limit)| !v.iter().all(|c| c.is_finite() && c.abs() <= *limit))
            .map(|(name, _, _)| *name)
    }
}

/// Largest world coordinate of a position the controller accepts, m
/// ([`Situation::invalid_field`]): 1000 km, where one ulp is 1.2e-10 m.
pub const MAX_WORLD_COORD_M: f64 = 1e6;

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
    /// The candidates and their landing coordinate arrays.
    candidates: CandidateSet,
    /// Candidate k may have a finite level only if r_cp'^2 < `live_r2[k]`
    /// (or, with the capsule P0, if the step reaches P0): the smaller of the
    /// domain's reach (just above `dead_r2`) and the squared r_cp' from which
    /// every grid state at the swing coordinates after the step is not
    /// capturable in the level table.
    live_r2: Vec<f64>,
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
        options.validate()?;
        let candidates = CandidateSet::new(&problem, options.refine);
        let hopeless_r2 = hopeless_radii(&problem, &levels, candidates.as_slice());
        // live iff r2 <= dead_r2 and r2 < hopeless_r2
        let live_r2 = candidates
            .as_slice()
            .iter()
            .zip(&hopeless_r2)
            .map(|(c, h)| c.dead_r2.next_up().min(*h))
            .collect();
        Ok(Controller {
            live_r2,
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
        self.candidates.as_slice()
    }
    /// The options.
    pub fn options(&self) -> ControllerOptions {
        self.options
    }

    /// The state x in the support frame, the ICP in world xy and the
    /// reference in the support frame.
    ///
    /// Everything is formed relative to the support foot first, then the
    /// ICP (eq. 2) from the CoM's offset: `icp - p_support = (com -
    /// p_support) + vel / omega0`, so that the state keeps its precision
    /// wherever the robot stands (issue 11 item 8).
    #[inline]
    pub fn state_of(&self, s: &Situation) -> (State, [f64; 2], [f64; 2]) {
        let frame = s.frame();
        let o = s.support_world;
        let com_offset = [s.com_world[0] - o[0], s.com_world[1] - o[1]];
        let icp_offset = self.problem.model().icp_xy(com_offset, s.com_vel_world);
        let icp_world = [o[0] + icp_offset[0], o[1] + icp_offset[1]];
        let icp = frame.support_from_world_vector(icp_offset);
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
        if s.invalid_field().is_some() {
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
        let (outcome, best) = self.choose(&parts, x, reference, region);
        let k = best.2;
        // choose returns an index into the candidates (never empty: M >= 2)
        debug_assert!(k < self.candidates.len(), "candidate {k} out of range");
        let Some(c) = self.candidates.as_slice().get(k) else {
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

/// Candidates evaluated per block (stack buffers of about 18 KB).
const BLOCK: usize = 512;
/// Distance buckets of the per-block visiting order.
const BUCKETS: usize = 64;
// Block offsets and bucket counts are u16, bucket numbers u8.
const _: () = assert!(BLOCK <= u16::MAX as usize && BUCKETS <= u8::MAX as usize + 1);

/// Per-block scratch on the stack.
struct Scratch {
    r_hat: [f64; BLOCK],
    alpha: [f64; BLOCK],
    beta: [f64; BLOCK],
    r2: [f64; BLOCK],
    dist2: [f64; BLOCK],
    /// block indices of the candidates whose level may be finite
    live: [u16; BLOCK],
    order: [u16; BLOCK],
}

impl Scratch {
    fn new() -> Self {
        Scratch {
            r_hat: [0.0; BLOCK],
            alpha: [0.0; BLOCK],
            beta: [0.0; BLOCK],
            r2: [0.0; BLOCK],
            dist2: [0.0; BLOCK],
            live: [0; BLOCK],
            order: [0; BLOCK],
        }
    }

    /// Fills the reset ICPs of candidates `start..end` (at most BLOCK).
    fn reset(&mut self, ctl: &Controller, parts: &StateParts, start: usize, end: usize) {
        let len = end - start;
        ctl.problem.reset_icps(
            parts,
            &ctl.candidates.x_m()[start..end],
            &ctl.candidates.y_m()[start..end],
            ResetSlices {
                r_hat: &mut self.r_hat[..len],
                alpha: &mut self.alpha[..len],
                beta: &mut self.beta[..len],
                r2: &mut self.r2[..len],
            },
        );
    }
}

impl Controller {
    /// Picks the candidate: smallest level, then nearest to `reference`,
    /// then lowest index (model.md section 7.4); without a finite level, the
    /// one that minimises r_cp' from the true state `x` (7.5). Returns the
    /// outcome and `(level, squared distance, index)`.
    ///
    /// Per block of candidates, one vectorised pass computes every reset
    /// ICP exactly ([`Problem::reset_icps`]).
    ///
    /// 1. A step into P0 has level 1, the least there is: if any exists, the
    ///    nearest one is the decision, found without a single level lookup.
    /// 2. Otherwise steps certainly outside the domain, or into swing
    ///    coordinates where the table holds no capturable state from that
    ///    radius on, get L = inf at once (as in the solver). The others are
    ///    visited nearest to the reference first (a counting sort on the
    ///    squared distance); once a level 2 is found nothing farther can
    ///    beat it.
    ///
    /// With a region requested every level is computed. Comparisons are
    /// exact and ties go to the lowest index, so the choice is the rule's,
    /// whatever the visiting order (a brute-force test checks it).
    fn choose(
        &self,
        parts: &StateParts,
        x: &State,
        reference: [f64; 2],
        mut region: Option<&mut [u8]>,
    ) -> (Outcome, (u8, f64, usize)) {
        let want_region = region.is_some();
        let mut sc = Scratch::new();
        let model = self.problem.model();
        let disk = model.zero_step() == omnicap_core::ZeroStep::Disk;
        let n = self.candidates.len();
        // the block whose reset ICPs `sc` holds
        let mut in_scratch = None;
        // A step into P0 has level 1, the least there is: the nearest such
        // step is the decision, with no level lookups at all. P0 is the test
        // that opens Problem::classify_reset. With one block it is found
        // during the triage below; with several, first, over all of them.
        if !want_region && n > BLOCK {
            let mut best1 = (f64::INFINITY, usize::MAX);
            let mut start = 0;
            while start < n {
                let end = (start + BLOCK).min(n);
                sc.reset(self, parts, start, end);
                in_scratch = Some(start);
                for (i, &r2) in sc.r2[..end - start].iter().enumerate() {
                    let k = start + i;
                    if r2 < self.candidates.as_slice()[k].p0_outer_r2
                        && model.in_zero_step(
                            [sc.alpha[i], sc.beta[i]],
                            parts.touchdown(sc.r_hat[i]),
                            self.candidates.as_slice()[k].input_xy,
                        )
                    {
                        let (dx, dy) = (
                            self.candidates.x_m()[k] - reference[0],
                            self.candidates.y_m()[k] - reference[1],
                        );
                        let d2 = dx * dx + dy * dy;
                        if d2 < best1.0 {
                            best1 = (d2, k);
                        }
                    }
                }
                start = end;
            }
            if best1.1 < n {
                return (Outcome::Step, (1, best1.0, best1.1));
            }
        }
        // No step reaches P0 (or every level is wanted): levels from the table.
        let mut best = (UNCAPTURABLE, f64::INFINITY, usize::MAX);
        // minimum r_cp'^2 (index order), for the best effort
        let mut nearest = (f64::INFINITY, usize::MAX);
        let mut start = 0;
        while start < n {
            let end = (start + BLOCK).min(n);
            if in_scratch != Some(start) {
                sc.reset(self, parts, start, end);
                in_scratch = Some(start);
            }
            if let Some(r) = region.as_deref_mut() {
                // overwritten below for the candidates that may be finite
                let stop = end.min(r.len());
                if let Some(r) = r.get_mut(start.min(stop)..stop) {
                    r.fill(UNCAPTURABLE);
                }
            }
            let len = end - start;
            // nearest for the best effort: the first minimum of r_cp'^2
            let min_r2 = sc.r2[..len].iter().copied().fold(f64::INFINITY, f64::min);
            if let Some(i) = sc.r2[..len]
                .iter()
                .position(|&r2| r2 == min_r2 && r2 < nearest.0)
            {
                nearest = (min_r2, start + i);
            }
            let mut n_live = 0;
            let mut best1 = (f64::INFINITY, usize::MAX);
            let limits = &self.live_r2[start..end];
            for (i, (&r2, &limit)) in sc.r2[..len].iter().zip(limits).enumerate() {
                let k = start + i;
                let icp = [sc.alpha[i], sc.beta[i]];
                let touchdown = parts.touchdown(sc.r_hat[i]);
                let u_xy = self.candidates.as_slice()[k].input_xy;
                // disk: live iff r2 < limit; capsule: a step into P0 is
                // live up to the domain's reach whatever the level table says
                let live = r2 < limit
                    || (!disk
                        && r2 <= self.candidates.as_slice()[k].dead_r2
                        && model.in_zero_step(icp, touchdown, u_xy));
                if live {
                    let (dx, dy) = (
                        self.candidates.x_m()[k] - reference[0],
                        self.candidates.y_m()[k] - reference[1],
                    );
                    let d2 = dx * dx + dy * dy;
                    // every step into P0 is live
                    if d2 < best1.0
                        && r2 < self.candidates.as_slice()[k].p0_outer_r2
                        && model.in_zero_step(icp, touchdown, u_xy)
                    {
                        best1 = (d2, k);
                    }
                    sc.dist2[n_live] = d2;
                    sc.live[n_live] = i as u16;
                    n_live += 1;
                }
            }
            if !want_region && best1.1 < n {
                return (Outcome::Step, (1, best1.0, best1.1));
            }
            visiting_order(&sc.dist2[..n_live], &mut sc.order[..n_live]);
            for &o in &sc.order[..n_live] {
                let i = sc.live[o as usize] as usize;
                let k = start + i;
                // live indices are block offsets of existing candidates
                debug_assert!(k < n, "live candidate {k} out of range");
                let Some(c) = self.candidates.as_slice().get(k) else {
                    continue;
                };
                let d2 = sc.dist2[o as usize];
                let farther = d2 > best.1 || (d2 == best.1 && k > best.2);
                // Without level-1 steps, nothing farther beats a level 2.
                if !want_region && farther && best.0 == 2 {
                    continue;
                }
                let icp = [sc.alpha[i], sc.beta[i]];
                let touchdown = parts.touchdown(sc.r_hat[i]);
                let successor =
                    self.problem
                        .classify_reset(icp, touchdown, c.input_xy, c.swing_next);
                let level = self.problem.successor_level(&successor, &self.levels);
                if let Some(r) = region.as_deref_mut().and_then(|r| r.get_mut(k)) {
                    *r = level;
                }
                if level < best.0 || (level == best.0 && !farther) {
                    best = (level, d2, k);
                }
            }
            start = end;
        }
        if best.0 != UNCAPTURABLE {
            return (Outcome::Step, best);
        }
        let k = match self.options.lookup {
            Lookup::Exact if nearest.1 < n => nearest.1,
            _ => self.best_effort(x, &mut sc),
        };
        (Outcome::NotCapturable, (UNCAPTURABLE, f64::INFINITY, k))
    }

    /// The candidate that minimises r_cp' of the exact step map from the
    /// true state (model.md section 7.5), lowest index on ties.
    fn best_effort(&self, x: &State, sc: &mut Scratch) -> usize {
        let parts = StateParts::new(x);
        let mut arg = (f64::INFINITY, usize::MAX);
        // when r_cp'^2 overflows everywhere (absurd but finite inputs), the
        // overflow-safe hypot decides; NaN counts as infinitely far
        let mut arg_far = (f64::INFINITY, 0usize);
        let n = self.candidates.len();
        let mut start = 0;
        while start < n {
            let end = (start + BLOCK).min(n);
            sc.reset(self, &parts, start, end);
            for (i, &r2) in sc.r2[..end - start].iter().enumerate() {
                if r2 < arg.0 {
                    arg = (r2, start + i);
                } else if arg.1 == usize::MAX {
                    let r = sc.alpha[i].hypot(sc.beta[i]);
                    if r < arg_far.0 {
                        arg_far = (r, start + i);
                    }
                }
            }
            start = end;
        }
        if arg.1 < n { arg.1 } else { arg_far.1 }
    }
}

/// Per candidate, the squared r_cp' from which the surrounding set after the
/// step surely holds a state that is not capturable: for swing coordinates
/// (c, d) after the step, i0(c, d) is one past the largest r_cp index with a
/// capturable state at any theta_cp; an ICP at r_cp' >= r(i0) puts the
/// lower r_cp corner of B at index >= i0 (the on-grid tolerance only rounds
/// up to i0), so L = inf unless P0 is reached first.
fn hopeless_radii(problem: &Problem, levels: &[u8], candidates: &[Candidate]) -> Vec<f64> {
    let grid = problem.grid();
    let side = grid.side();
    // i0 per swing grid point (c, d)
    let mut i0 = vec![0u32; side * side];
    for (idx, &l) in levels.iter().enumerate() {
        if l != UNCAPTURABLE {
            let [a, _, c, d] = grid.state_coords(idx);
            let slot = &mut i0[c as usize * side + d as usize];
            *slot = (*slot).max(a + 1);
        }
    }
    let r_axis = grid.axes()[0];
    candidates
        .iter()
        .map(|cand| {
            let Some([c, d]) = cand.swing_next else {
                return f64::INFINITY;
            };
            let mut thr = u32::MAX;
            for ic in c.indices() {
                for id in d.indices() {
                    let slot = ic as usize * side + id as usize;
                    debug_assert!(slot < i0.len(), "swing span ({ic}, {id}) off the grid");
                    thr = thr.min(i0.get(slot).copied().unwrap_or(u32::MAX));
                }
            }
            if thr > grid.m() {
                f64::INFINITY
            } else {
                omnicap_core::problem::r2_certainly_above(r_axis.value(thr))
            }
        })
        .collect()
}

/// Writes into `order` the indices `0..dist2.len()` sorted by `dist2` into
/// [`BUCKETS`] equal-width buckets (a counting sort; index order within a
/// bucket). Non-finite distances go last.
fn visiting_order(dist2: &[f64], order: &mut [u16]) {
    let len = dist2.len().min(order.len()).min(BLOCK);
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for &d in &dist2[..len] {
        lo = lo.min(d);
        hi = hi.max(d);
    }
    let scale = if hi > lo && (hi - lo).is_finite() {
        (BUCKETS - 1) as f64 / (hi - lo)
    } else {
        0.0
    };
    let mut bucket = [0u8; BLOCK];
    let mut first = [0u16; BUCKETS + 1];
    for (b, &d) in bucket[..len].iter_mut().zip(&dist2[..len]) {
        let q = (d - lo) * scale;
        // NaN and out-of-range values land in the last bucket
        *b = if q >= 0.0 && q < BUCKETS as f64 {
            q as u8
        } else {
            (BUCKETS - 1) as u8
        };
        first[*b as usize + 1] += 1;
    }
    for b in 0..BUCKETS {
        first[b + 1] += first[b];
    }
    for (i, &b) in bucket[..len].iter().enumerate() {
        debug_assert!((first[b as usize] as usize) < len, "bucket offsets overrun");
        if let Some(slot) = order.get_mut(first[b as usize] as usize) {
            *slot = i as u16;
        }
        first[b as usize] += 1;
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

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)]
    use super::*;
    use omnicap_core::{Config, SolveOptions, Successor, ZeroStep, solve};

    fn solved(m: u32, zero_step: ZeroStep) -> (Problem, Vec<u8>) {
        let mut c = Config::nao_paper();
        c.analysis.grid = m;
        c.analysis.zero_step = zero_step;
        let p = Problem::new(&c).unwrap();
        let levels = solve(&p, &SolveOptions::default(), &|_| {}, None)
            .unwrap()
            .levels;
        (p, levels)
    }

    /// The hopeless radius is sound: an ICP at or beyond it, on every r_cp
    /// grid line, just off it (within the on-grid tolerance) and inside the
    /// cells, at every theta_cp line and between, never has a finite level
    /// unless it reaches P0. Probing just past each grid line catches an
    /// off-by-one in the index (`a` for `a + 1`): the line below the
    /// threshold holds capturable states.
    #[test]
    fn hopeless_radius_is_sound_at_and_beyond_each_grid_line() {
        for (m, refine) in [(8, 1), (9, 2)] {
            let (p, levels) = solved(m, ZeroStep::Disk);
            let cands = omnicap_core::candidates(&p, refine);
            let hopeless = hopeless_radii(&p, &levels, &cands);
            let grid = p.grid();
            let [ax_r, ax_t, _, _] = *grid.axes();
            let h = ax_r.spacing();
            let mut probed = 0usize;
            let mut finite_below = 0usize;
            for (c, &h2) in cands.iter().zip(&hopeless) {
                for i in 0..=m {
                    for off in [0.0, 0.5e-6, -0.5e-6, 0.3, -0.3] {
                        let r = ax_r.value(i) + off * h;
                        for t in 0..2 * m {
                            let theta = ax_t.value(0) + ax_t.spacing() * t as f64 * 0.5 + 1e-3;
                            let icp = [r * theta.cos(), r * theta.sin()];
                            let r2 = icp[0] * icp[0] + icp[1] * icp[1];
                            let u = c.input_xy;
                            let old = [icp[0] + u[0], u[1] - icp[1]];
                            let td = omnicap_core::TouchdownIcp::from_polar(Polar::from_xy(
                                old[0], old[1],
                            ));
                            let s = p.classify_reset(icp, td, u, c.swing_next);
                            let level = p.successor_level(&s, &levels);
                            if r2 >= h2 {
                                probed += 1;
                                assert!(
                                    level == UNCAPTURABLE || s == Successor::Captured,
                                    "M {m} {:?} r {r} theta {theta}: level {level}",
                                    c.input
                                );
                            } else if level != UNCAPTURABLE && level > 1 {
                                finite_below += 1;
                            }
                        }
                    }
                }
            }
            assert!(
                probed > 1000 && finite_below > 100,
                "{probed} {finite_below}"
            );
        }
    }

    /// The threshold sits on the first r_cp line above the capturable
    /// states (with the margin [`omnicap_core::PRUNE_MARGIN`]), no lower:
    /// the line just below it holds a capturable state at some theta_cp.
    #[test]
    fn hopeless_radius_is_the_first_line_without_capturable_states() {
        let (p, levels) = solved(8, ZeroStep::Disk);
        let cands = omnicap_core::candidates(&p, 1);
        let hopeless = hopeless_radii(&p, &levels, &cands);
        let grid = p.grid();
        let r_axis = grid.axes()[0];
        let mut finite = 0;
        for (c, &h2) in cands.iter().zip(&hopeless) {
            let Some([sc, sd]) = c.swing_next else {
                assert_eq!(h2, f64::INFINITY);
                continue;
            };
            // by hand: one past the largest r_cp index capturable at (c, d)
            let top = (0..grid.state_count())
                .filter(|&idx| {
                    let [_, _, ic, id] = grid.state_coords(idx);
                    levels[idx] != UNCAPTURABLE && ic == sc.lo as u32 && id == sd.lo as u32
                })
                .map(|idx| grid.state_coords(idx)[0] + 1)
                .max()
                .unwrap_or(0);
            if top > grid.m() {
                assert_eq!(h2, f64::INFINITY);
            } else {
                finite += 1;
                let r = r_axis.value(top);
                assert_eq!(h2, (r * (1.0 + omnicap_core::PRUNE_MARGIN)).powi(2));
                assert!(r.powi(2) < h2 && (r * (1.0 + 2e-9)).powi(2) > h2);
            }
        }
        assert!(finite > 0);
    }

    #[test]
    fn refine_out_of_range_names_the_option() {
        let (p, levels) = solved(4, ZeroStep::Disk);
        for refine in [0, 17] {
            let e = Controller::new(
                p.clone(),
                levels.clone(),
                ControllerOptions {
                    lookup: Lookup::Exact,
                    refine,
                },
            )
            .unwrap_err();
            assert!(e.to_string().contains("refine"), "{e}");
        }
    }
}
