//! The controller: built once over a solved level table, then
//! [`Controller::decide`] every control cycle.

use omnicap_core::kernel::StateParts;
use omnicap_core::{Candidate, CandidateSet, Polar, Problem, State, UNCAPTURABLE};

use crate::ControlError;
use crate::decision::{Decision, Landing, Outcome, invalid};
use crate::frames::{Situation, SupportPoint, SupportVector, WorldVector};
use crate::options::{ControllerOptions, Lookup};
use crate::pruning::{DirectionalHopeless, hopeless_of, reach_radii};

/// The fall-avoidance controller over a solved level table.
#[derive(Debug, Clone)]
pub struct Controller {
    pub(crate) problem: Problem,
    pub(crate) levels: Vec<u8>,
    /// The candidates and their landing coordinate arrays.
    pub(crate) candidates: CandidateSet,
    /// Candidate k may have a finite level only if r_cp'^2 < `live_r2[k]`
    /// (or, with the capsule P0, if the step reaches P0): the smaller of the
    /// domain's reach (just above `dead_r2`) and the squared r_cp' from which
    /// every grid state at the swing coordinates after the step is not
    /// capturable in the level table.
    pub(crate) live_r2: Vec<f64>,
    /// Candidate k's `p0_outer_r2`: a step with r_cp'^2 at or above it
    /// misses P0.
    pub(crate) p0_outer_r2: Vec<f64>,
    /// The highest finite level of the table (0 when none is finite).
    pub(crate) top_level: u8,
    /// `reach_r2[(N - 1) * candidates + k]`, N = 1..=`top_level`: a step to
    /// candidate k that misses P0 has a level <= N + 1 only if r_cp'^2 is
    /// below it ([`crate::pruning::reach_radii`]).
    pub(crate) reach_r2: Vec<f64>,
    /// The hopeless radius by the direction of the ICP after the step.
    pub(crate) hopeless_dir: DirectionalHopeless,
    pub(crate) options: ControllerOptions,
    /// CoP choices per landing (E1; 1 for the paper's model).
    pub(crate) choices: usize,
    /// A sole's: a step into a surrounding set of balanced grid states only
    /// has r_cp'^2 below it (the sole's outer radius widened by the on-grid
    /// tolerance); a reset ICP at touchdown at or beyond it leads into no
    /// such set, nor does the lift-off ICP of double support, which lies at
    /// least as far from the new foot (model.md section 11.5). 0 for a disk.
    pub(crate) balanced_r2: f64,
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
        let (top_level, reach_r2) = reach_radii(&problem, &levels, candidates.as_slice());
        let hopeless_r2 = hopeless_of(&problem, candidates.as_slice(), top_level, &reach_r2);
        // live iff r2 <= dead_r2 and r2 < hopeless_r2
        let live_r2: Vec<f64> = candidates
            .as_slice()
            .iter()
            .zip(&hopeless_r2)
            .map(|(c, h)| c.dead_r2.next_up().min(*h))
            .collect();
        // a sole's surrounding sets of balanced states (level 0) lie within
        // the sole's outer radius, and an image in one within the on-grid
        // tolerance of its lines: those steps are looked for among the
        // slots below this bound too (feet.md F3)
        let balanced_r2 = if problem.grid().has_balanced_states() {
            let h = problem.grid().axes()[0].spacing();
            omnicap_core::problem::r2_certainly_above(
                problem.model().foot().outer_radius_m() + 1e-5 * h,
            )
        } else {
            0.0
        };
        let p0_outer_r2 = candidates
            .as_slice()
            .iter()
            .map(|c| c.p0_outer_r2.max(balanced_r2))
            .collect();
        Ok(Controller {
            choices: problem.model().cop_choices().len(),
            balanced_r2,
            p0_outer_r2,
            live_r2,
            top_level,
            reach_r2,
            hopeless_dir: DirectionalHopeless::new(&problem, &levels, candidates.as_slice()),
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
    /// wherever the robot stands (at 1e6 m from the origin too).
    #[inline]
    pub fn state_of(&self, s: &Situation) -> (State, [f64; 2], [f64; 2]) {
        let frame = s.frame();
        let com_offset = s.com_world.offset_from(frame.origin());
        let icp_offset = WorldVector(self.problem.model().icp_xy(com_offset.0, s.com_vel_world.0));
        let icp_world = frame.origin().moved_by(icp_offset).0;
        let SupportVector(icp) = frame.vector_to_support(icp_offset);
        let SupportPoint(swing) = frame.point_to_support(s.swing_world);
        let SupportPoint(reference) = frame.point_to_support(s.reference_world);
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
    /// receives a prefix). Balanced or invalid situations evaluate no
    /// region and leave it untouched ([`Decision::evaluates_region`] is
    /// false): a caller that fills it with [`UNCAPTURABLE`] first gets all
    /// 255 for them.
    #[inline]
    pub fn decide_with_region(&self, s: &Situation, region: &mut [u8]) -> Decision {
        self.decide_inner(s, Some(region))
    }

    fn decide_inner(&self, s: &Situation, region: Option<&mut [u8]>) -> Decision {
        let (x, icp_world, reference) = self.state_of(s);
        // refused input decides nothing: no region is evaluated (a position
        // beyond MAX_WORLD_COORD_M still gives a finite state, which
        // decide_state would otherwise evaluate)
        let mut d = match s.invalid_field() {
            Some(field) => invalid(x, field),
            None => self.decide_state(&x, reference, region),
        };
        d.icp_world = Some(icp_world);
        let frame = s.frame();
        d.set_landing_world(|p| frame.point_to_world(SupportPoint(p)).0);
        d
    }

    /// The decision for a support-frame state and reference landing point
    /// (support-frame xy). The landing's `world` and `icp_world` are `None`:
    /// a support-frame state has no world frame. Refused input names
    /// `"state.icp"` (not finite, or r_cp < 0), `"state.swing"` or
    /// `"reference"`.
    pub fn decide_state(
        &self,
        x: &State,
        reference: [f64; 2],
        region: Option<&mut [u8]>,
    ) -> Decision {
        if !(x.icp.r.is_finite() && x.icp.theta.is_finite() && x.icp.r >= 0.0) {
            return invalid(*x, "state.icp");
        }
        if !(x.swing.r.is_finite() && x.swing.theta.is_finite()) {
            return invalid(*x, "state.swing");
        }
        if !(reference[0].is_finite() && reference[1].is_finite()) {
            return invalid(*x, "reference");
        }
        let model = self.problem.model();
        if model.foot().contains_polar(x.icp.r, x.icp.theta) {
            return Decision {
                outcome: Outcome::Balanced,
                icp_world: None,
                state: *x,
                lookup_state: *x,
            };
        }
        let lookup_state = match self.options.lookup {
            Lookup::Exact => *x,
            Lookup::NearestGrid => match self.problem.grid().nearest_state(x) {
                Some(i) => self
                    .problem
                    .grid()
                    .state(self.problem.grid().state_index(i)),
                // finite states always have a nearest grid state
                None => return invalid(*x, "state"),
            },
        };
        let parts = StateParts::new(&lookup_state);
        let (level, _, input) = self.choose(&parts, x, reference, region);
        // choose returns an input index `landing * choices + cop` (the
        // candidates are never empty: M >= 2)
        let (k, cop) = (input / self.choices, input % self.choices);
        debug_assert!(k < self.candidates.len(), "candidate {k} out of range");
        let Some(c) = self.candidates.as_slice().get(k) else {
            return invalid(*x, "state");
        };
        // E3: the CoP is placed from the true ICP direction now
        let (cos_t, sin_t) = (x.icp.theta.cos(), x.icp.theta.sin());
        let landing = Landing {
            candidate: k,
            support: c.input,
            world: None,
            step_duration_s: model.step_duration_xy(x.swing.to_xy(), c.input_xy),
            cop_choice: cop,
            cop_support: model.cop_point(x.icp.r, cos_t, sin_t, cop),
            cop_world: None,
            double_support_s: model.double_support_s(),
        };
        Decision {
            outcome: if level == UNCAPTURABLE {
                Outcome::NotCapturable {
                    best_effort: landing,
                }
            } else {
                Outcome::Step {
                    steps: level,
                    landing,
                }
            },
            icp_world: None,
            state: *x,
            lookup_state,
        }
    }
}
