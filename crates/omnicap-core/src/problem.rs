//! A validated analysis problem and the input level L(x, u) (model.md section 6).
//!
//! [`Problem::classify`] is the one place that decides where a step leads:
//! into P0, out of the domain, or into a surrounding set B(f(x, u)). The
//! offline solver, the capture-region query and the online controller all
//! go through it, so L is computed by one piece of logic everywhere.

use std::f64::consts::PI;

use crate::config::Config;
use crate::error::{CoreError, Result};
use crate::grid::{AxisSpan, Cell, Grid};
use crate::model::{Model, Polar, State};

/// Level value meaning "not capturable" (N = inf).
pub const UNCAPTURABLE: u8 = u8::MAX;

/// Highest finite level the u8 table may hold.
pub const MAX_LEVEL: u8 = 250;

/// Relative margin of every pruning radius (solver, candidates, controller).
///
/// A quick decision on a squared radius `r'^2` (certainly in P0, certainly
/// outside the domain, certainly hopeless) is taken only when `r'` lies on
/// the safe side of the exact threshold `R` by more than this factor, i.e.
/// `r'^2 < (R (1 - PRUNE_MARGIN))^2` for "certainly inside" and
/// `r'^2 > (R (1 + PRUNE_MARGIN))^2` for "certainly beyond"; `r'` itself is
/// within a few ulps (relative 1e-15) of the value the exact test uses, so
/// everything in the band goes through the exact test.
pub const PRUNE_MARGIN: f64 = 1e-9;

/// `(r (1 - PRUNE_MARGIN))^2`: squared radii below it are certainly below `r`.
#[inline]
pub fn r2_certainly_below(r: f64) -> f64 {
    (r * (1.0 - PRUNE_MARGIN)).powi(2)
}

/// `(r (1 + PRUNE_MARGIN))^2`: squared radii above it are certainly above `r`.
#[inline]
pub fn r2_certainly_above(r: f64) -> f64 {
    (r * (1.0 + PRUNE_MARGIN)).powi(2)
}

/// Where one step from a state leads (model.md section 6).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Successor {
    /// f(x, u) lies in P0: L = 1.
    Captured,
    /// f(x, u) leaves the grid domain: L = inf.
    Outside,
    /// f(x, u) lies inside the domain; L = 1 + max N over this set.
    Cell(Cell),
}

/// Model, grid and the configuration they came from.
#[derive(Debug, Clone, PartialEq)]
pub struct Problem {
    config: Config,
    model: Model,
    grid: Grid,
}

impl Problem {
    /// Validates a configuration.
    pub fn new(config: &Config) -> Result<Self> {
        let (model, grid) = config.validate()?;
        Ok(Problem {
            config: config.clone(),
            model,
            grid,
        })
    }

    /// The configuration.
    pub fn config(&self) -> &Config {
        &self.config
    }
    /// The checked model.
    pub fn model(&self) -> &Model {
        &self.model
    }
    /// The grid.
    pub fn grid(&self) -> &Grid {
        &self.grid
    }

    /// Checks that a level table fits this grid.
    pub fn check_table(&self, table: &[u8]) -> Result<()> {
        let expected = self.grid.state_count();
        if table.len() != expected {
            return Err(CoreError::TableSize {
                expected,
                got: table.len(),
            });
        }
        Ok(())
    }

    /// Where the step from `x` to `u` leads (model.md sections 3-5).
    pub fn successor(&self, x: &State, u: Polar) -> Successor {
        self.candidate_successor(
            &crate::region::StateParts::new(x),
            &crate::region::Candidate::new(self, u, None),
        )
    }

    /// [`Problem::successor`] from precomputed parts: the ICP distance
    /// `r_cp`, `cos/sin theta_cp`, the growth `exp(omega0 tau)`, the landing
    /// point `u_xy` and the spans of the swing coordinates after the step.
    /// The solver feeds it from lookup tables holding exactly these values.
    #[inline]
    pub fn classify(
        &self,
        r_cp: f64,
        cos_theta: f64,
        sin_theta: f64,
        growth: f64,
        u_xy: [f64; 2],
        swing_next: Option<[AxisSpan; 2]>,
    ) -> Successor {
        let r_hat = self.model.icp_radius_at_touchdown(r_cp, growth);
        let icp = Model::reset_icp(r_hat, cos_theta, sin_theta, u_xy);
        self.classify_reset(icp, u_xy, swing_next)
    }

    /// The last part of [`Problem::classify`], from the reset ICP `(alpha, beta)`.
    #[inline]
    pub fn classify_reset(
        &self,
        icp: [f64; 2],
        u_xy: [f64; 2],
        swing_next: Option<[AxisSpan; 2]>,
    ) -> Successor {
        let r = crate::model::radius(icp);
        let captured = match self.model.zero_step {
            crate::ZeroStep::Disk => r < self.model.w,
            crate::ZeroStep::Capsule => self.model.in_zero_step(icp, u_xy),
        };
        if captured {
            return Successor::Captured;
        }
        // NaN is outside too.
        if r > self.model.r_cp_max || r.is_nan() {
            return Successor::Outside;
        }
        let Some([c, d]) = swing_next else {
            return Successor::Outside;
        };
        match self.grid.icp_spans_xy(icp, r) {
            Some([a, b]) => Successor::Cell(Cell {
                spans: [a, b, c, d],
            }),
            None => Successor::Outside,
        }
    }

    /// L for a successor and a level table (model.md section 6).
    #[inline]
    pub fn successor_level(&self, successor: &Successor, table: &[u8]) -> u8 {
        match successor {
            Successor::Captured => 1,
            Successor::Outside => UNCAPTURABLE,
            Successor::Cell(cell) => {
                let max = self.grid.max_level(cell, table);
                if max >= MAX_LEVEL {
                    UNCAPTURABLE
                } else {
                    max + 1
                }
            }
        }
    }

    /// L(x, u): the level of input `u` at any state `x`, grid point or not.
    /// `table` is the solved level table.
    #[inline]
    pub fn input_level(&self, table: &[u8], x: &State, u: Polar) -> u8 {
        self.successor_level(&self.successor(x, u), table)
    }

    /// Swing coordinates after a step to `u`, for callers that need them (eqs. 16-17).
    pub fn swing_after_step(u: Polar) -> Polar {
        Polar::new(u.r, PI - u.theta)
    }
}
