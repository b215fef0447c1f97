//! [`Sweeper`]: the lookup tables of one problem (growths, the state axes'
//! values, the landings and their quick radii) that every pass reads, and
//! the [`RowKind`] of its rows, chosen once.

use super::MAX_CACHED_GRID;
use crate::foot::FootShape;
use crate::grid::AxisSpan;
use crate::problem::Problem;

/// How a sweeper fills and reads a state's row of slots, chosen once in
/// [`Sweeper::new`] from the model and the grid; every pass dispatches on
/// it (`rows.rs`, `first_level.rs`). A foot shape with its own row (a
/// sole) is a kind of its own, not a flag.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) enum RowKind {
    /// The paper's model (one CoP choice, no double support) with a disk
    /// foot and the disk P0, on a grid whose codes are cached: every slot's
    /// word ([`super::rows`]' `WordRule`) in the pass that fills the row,
    /// on the widest vector instructions; the slot list from the words.
    Words {
        /// The disk's radius w, m.
        foot_m: f64,
    },
    /// One CoP choice (the paper's), any P0 and double support: the row's
    /// slot list, the slots with `r2 <= dead_r2`, and each slot's angle
    /// in theta_cp cells.
    Paper,
    /// A sole (feet.md F2-F3): `count` CoP choices per landing (one, the
    /// sole point nearest the ICP, unless E1's are asked for:
    /// [`crate::Model::sole_cop_xy`]), the 2-D touchdown
    /// [`crate::Model::held_cop_icp`] held as Cartesian `(x, y)` in the
    /// row's `r_hat` and `across`, any P0 and double support; with one
    /// choice read like [`RowKind::Paper`] rows (a slot list and angles),
    /// with more like [`RowKind::Choices`] rows (slot `q * inputs + j`,
    /// landing by landing), with the balanced states at level 0 and a
    /// surrounding set of balanced states counting as level 1.
    Sole {
        /// The sole.
        foot: FootShape,
        /// CoP choices per landing (>= 1).
        count: usize,
    },
    /// E1: `count` (> 1) CoP choices per landing, slot `q * inputs + j`;
    /// no slot list or angles (classified sparsely, landing by landing).
    Choices {
        /// CoP choices per landing.
        count: usize,
    },
}

impl RowKind {
    /// The kind for `problem`.
    fn of(problem: &Problem) -> Self {
        let model = problem.model();
        let count = model.cop_choices().len();
        if let sole @ FootShape::Sole { .. } = *model.foot() {
            return RowKind::Sole { foot: sole, count };
        }
        if count > 1 {
            return RowKind::Choices { count };
        }
        match *model.foot() {
            FootShape::Disk { radius_m }
                if model.zero_step() == crate::ZeroStep::Disk
                    && model.double_support_s() == 0.0
                    && problem.grid().m() <= MAX_CACHED_GRID =>
            {
                RowKind::Words { foot_m: radius_m }
            }
            _ => RowKind::Paper,
        }
    }

    /// CoP choices per landing: slots per row = choices x landings.
    #[inline]
    pub(super) fn choices(self) -> usize {
        match self {
            RowKind::Words { .. } | RowKind::Paper => 1,
            RowKind::Choices { count } | RowKind::Sole { count, .. } => count,
        }
    }

    /// Whether rows of this kind are read landing by landing (several CoP
    /// choices per landing: no slot list or angles, slot `q * inputs + j`).
    #[inline]
    pub(super) fn by_landing(self) -> bool {
        self.choices() > 1
    }
}

/// Lookup tables holding exactly the values [`Problem::successor`] computes
/// for grid states and grid inputs.
#[derive(Debug)]
pub struct Sweeper<'p> {
    pub(super) problem: &'p Problem,
    pub(super) side: usize,
    pub(super) inputs: usize,
    /// exp(omega0 tau) for `[swing index * inputs + j]`.
    pub(super) growth: Vec<f64>,
    pub(super) r_cp: Vec<f64>,
    pub(super) cos_theta: Vec<f64>,
    pub(super) sin_theta: Vec<f64>,
    pub(super) ux: Vec<f64>,
    pub(super) uy: Vec<f64>,
    pub(super) swing_next: Vec<Option<[AxisSpan; 2]>>,
    /// How the rows are filled and read, chosen once.
    pub(super) kind: RowKind,
    /// Inner bound of P0: squared r_cp' *below* which the step certainly
    /// lands in P0 (inside the new foot, `(w_in (1 - PRUNE_MARGIN))^2`
    /// with w_in the foot's inner radius). The opposite side from
    /// [`crate::Candidate::p0_outer_r2`].
    pub(super) p0_inner_r2: f64,
    /// Per input: squared radius above which the reset ICP is certainly
    /// outside r_cp,max and outside P0 (disk, or capsule of length r_u).
    pub(super) dead_r2: Vec<f64>,
    /// Per input: squared radius from which the reset ICP certainly misses
    /// P0 ([`crate::Candidate::p0_outer_r2`]).
    pub(super) p0_outer_r2: Vec<f64>,
    /// Per input: the radius above which a reset ICP outside P0 is outside
    /// the domain (r_cp,max; `-inf` for an input without swing spans).
    pub(super) domain_r: Vec<f64>,
    /// [`RowKind::Sole`]: per grid state, 0 when balanced (the ICP inside
    /// the sole, feet.md F3), else [`super::PENDING`]; empty otherwise.
    pub(super) balanced: Vec<u8>,
}

impl<'p> Sweeper<'p> {
    /// Builds the lookup tables: O((M+1)^4) memory and time.
    pub fn new(problem: &'p Problem) -> Self {
        let grid = problem.grid();
        let model = problem.model();
        let side = grid.side();
        let inputs = grid.input_count();
        let [ax_r, ax_th, ax_rs, ax_ts] = *grid.axes();
        // U_grid in input order, with the per-input parts precomputed
        let set = crate::candidates::CandidateSet::new(problem, 1);
        let cands = set.as_slice();
        let mut growth = Vec::with_capacity(side * side * inputs);
        for i2 in 0..side as u32 {
            for i3 in 0..side as u32 {
                let swing = crate::Polar::new(ax_rs.value(i2), ax_ts.value(i3));
                growth.extend(
                    cands
                        .iter()
                        .map(|c| model.growth(model.step_duration_s(swing, c.input))),
                );
            }
        }
        Sweeper {
            problem,
            side,
            inputs,
            growth,
            r_cp: (0..side as u32).map(|i| ax_r.value(i)).collect(),
            cos_theta: (0..side as u32).map(|i| ax_th.value(i).cos()).collect(),
            sin_theta: (0..side as u32).map(|i| ax_th.value(i).sin()).collect(),
            ux: set.x_m().to_vec(),
            uy: set.y_m().to_vec(),
            swing_next: cands.iter().map(|c| c.swing_next).collect(),
            kind: RowKind::of(problem),
            balanced: match RowKind::of(problem) {
                RowKind::Sole { .. } => (0..grid.state_count())
                    .map(|i| {
                        if grid.is_balanced(i) {
                            0
                        } else {
                            super::PENDING
                        }
                    })
                    .collect(),
                _ => Vec::new(),
            },
            p0_inner_r2: crate::problem::r2_certainly_below(model.foot().inner_radius_m()),
            dead_r2: cands.iter().map(|c| c.dead_r2).collect(),
            p0_outer_r2: cands.iter().map(|c| c.p0_outer_r2).collect(),
            domain_r: cands
                .iter()
                .map(|c| match c.swing_next {
                    Some(_) => model.icp_max_m(),
                    None => f64::NEG_INFINITY,
                })
                .collect(),
        }
    }

    /// The problem swept.
    pub fn problem(&self) -> &Problem {
        self.problem
    }
}
