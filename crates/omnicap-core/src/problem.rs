//! A validated analysis problem and the input level L(x, u) (model.md section 6).
//!
//! [`Problem::classify_reset`] is the one place that decides where a step leads:
//! into P0, out of the domain, or into a surrounding set B(f(x, u)). The
//! offline solver, the capture-region query and the online controller all
//! go through it, so L is computed by one piece of logic everywhere.

use crate::config::Config;
use crate::error::{CoreError, Result};
use crate::grid::{AxisSpan, Cell, Grid};
use crate::level::{MAX_LEVEL, UNCAPTURABLE};
use crate::model::{Model, TouchdownIcp};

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

/// A condition that leaves a problem or its basin valid but its answer
/// suspect: callers show it (the command line prints it in text mode too).
#[derive(Debug, Clone, PartialEq, Eq, serde::Serialize)]
pub struct Warning {
    /// The configuration field it concerns, e.g. `robot.min_step_duration_s`.
    pub field: &'static str,
    /// What is suspect, in words.
    pub message: String,
}

impl std::fmt::Display for Warning {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "`{}`: {}", self.field, self.message)
    }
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
    ///
    /// The one validation entry point: checks every field (errors name the
    /// field), then builds the model and the grid.
    pub fn new(config: &Config) -> Result<Self> {
        config.check()?;
        let model = Model::new_unchecked(config);
        let grid = Grid::new(&model, config.analysis.grid);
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

    /// What about this configuration makes results suspect, before any
    /// solve: a zero minimum step duration, steps so
    /// slow that the ICP grows beyond `e^30` during the longest one.
    pub fn warnings(&self) -> Vec<Warning> {
        let m = &self.model;
        let mut out = Vec::new();
        if m.dt_min == 0.0 {
            out.push(Warning {
                field: "robot.min_step_duration_s",
                message: "is 0: a step can take no time, so capturable states may reach the \
                          domain's edge r_cp = analysis.icp_max_m, where the basin is cut off"
                    .into(),
            });
        }
        let longest_step_s = 2.0 * m.r_f_max * m.inv_v_max + m.dt_min;
        let exponent = m.omega0 * longest_step_s;
        if exponent > crate::config::SLOW_STEP_GROWTH_EXPONENT {
            out.push(Warning {
                field: "robot.swing_speed_mps",
                message: format!(
                    "{} m/s makes the longest step last {longest_step_s:.3} s, growing the ICP by \
                     e^{exponent:.1}: steps last practically forever",
                    m.v_max
                ),
            });
        }
        out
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

    /// Where a step leads, from the reset ICP `icp = (alpha, beta)` (new
    /// support frame), the same ICP at touchdown (old frame), the landing
    /// point `u_xy` and the swing spans after the step: the one place a step
    /// is classified. P0 is tested on the touchdown ICP; with double support
    /// (E2, T_ds > 0) the domain test and the surrounding set use the ICP at
    /// lift-off ([`Model::double_support`]) after the reset. [`Problem::successor`], the solver's sweeps, the
    /// capture regions and the controller all end here.
    #[inline]
    pub fn classify_reset(
        &self,
        icp: [f64; 2],
        touchdown: TouchdownIcp,
        u_xy: [f64; 2],
        swing_next: Option<[AxisSpan; 2]>,
    ) -> Successor {
        self.classify_reset_cells(icp, touchdown, u_xy, swing_next, None)
    }

    /// [`Problem::classify_reset`] with the reset ICP's approximate angle
    /// in theta_cp cells given (`Some(qt)`, see
    /// [`crate::Grid::icp_spans_xy_cells`]): the same result.
    #[inline]
    pub(crate) fn classify_reset_cells(
        &self,
        icp: [f64; 2],
        touchdown: TouchdownIcp,
        u_xy: [f64; 2],
        swing_next: Option<[AxisSpan; 2]>,
        qt: Option<f64>,
    ) -> Successor {
        let r = crate::numerics::radius(icp);
        let captured = match self.model.zero_step {
            crate::ZeroStep::Disk => self.model.foot.contains(icp),
            crate::ZeroStep::Capsule => self.model.in_zero_step(icp, touchdown, u_xy),
        };
        if captured {
            return Successor::Captured;
        }
        if self.model.t_ds > 0.0 {
            // E2: both feet stay down for T_ds with the CoP at the capsule
            // point nearest the ICP; the state is formed at lift-off (the
            // angle given is the reset ICP's, not this one's)
            let (_, lo) = self.model.double_support(touchdown, u_xy);
            let icp = [lo[0] - u_xy[0], u_xy[1] - lo[1]];
            return self.classify_in_domain(icp, crate::numerics::radius(icp), swing_next, None);
        }
        self.classify_in_domain(icp, r, swing_next, qt)
    }

    /// The domain part of [`Problem::classify_reset`]: outside, or the
    /// surrounding set of the reset ICP `icp` (radius `r`; its angle in
    /// theta_cp cells `qt` where known).
    #[inline]
    fn classify_in_domain(
        &self,
        icp: [f64; 2],
        r: f64,
        swing_next: Option<[AxisSpan; 2]>,
        qt: Option<f64>,
    ) -> Successor {
        // NaN is outside too.
        if r > self.model.r_cp_max || r.is_nan() {
            return Successor::Outside;
        }
        let Some([c, d]) = swing_next else {
            return Successor::Outside;
        };
        let spans = match qt {
            Some(qt) => self.grid.icp_spans_xy_cells(icp, r, qt),
            None => self.grid.icp_spans_xy(icp, r),
        };
        match spans {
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
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ZeroStep;
    use crate::model::State;

    /// With r_cp = w the ICP does not move during the step,
    /// so at touchdown it lies exactly on the old foot's boundary. Behind the
    /// old foot (seen from the landing point) its distance to the capsule's
    /// segment is exactly w, and P0 is open: not captured. The test is exact
    /// in the old support frame; after a translate-and-mirror rounding put
    /// some of these inside.
    #[test]
    fn capsule_boundary_behind_the_old_foot_is_open_at_r_cp_w() {
        let mut c = Config::nao_paper();
        c.analysis.zero_step = ZeroStep::Capsule;
        let p = Problem::new(&c).unwrap();
        let grid = p.grid();
        let w = p.model().foot_radius_m();
        let [_, ax_t, _, _] = *grid.axes();
        let mut behind = 0;
        for b in 0..=grid.m() {
            let theta = ax_t.value(b);
            let x = State::new(w, theta, 0.12, 1.5);
            for j in 0..grid.input_count() {
                let u = grid.input(j);
                let [ux, uy] = u.to_xy();
                if theta.cos() * ux + theta.sin() * uy < -1e-12 {
                    behind += 1;
                    assert_ne!(
                        p.successor(&x, u),
                        Successor::Captured,
                        "theta {theta} input {j}"
                    );
                }
            }
        }
        assert!(behind > 1000, "{behind}");
    }

    /// Just inside the old foot (r_cp slightly below w) the same states are
    /// in P0: the boundary, not the whole neighbourhood, was wrong.
    #[test]
    fn capsule_holds_the_old_foot() {
        let mut c = Config::nao_paper();
        c.analysis.zero_step = ZeroStep::Capsule;
        let p = Problem::new(&c).unwrap();
        let w = p.model().foot_radius_m();
        for j in 0..p.grid().input_count() {
            let u = p.grid().input(j);
            let x = State::new(w * (1.0 - 1e-12), u.theta + std::f64::consts::PI, 0.12, 1.5);
            assert_eq!(p.successor(&x, u), Successor::Captured, "input {j}");
        }
    }

    fn fields(w: Vec<Warning>) -> Vec<&'static str> {
        w.into_iter().map(|w| w.field).collect()
    }

    #[test]
    fn preset_has_no_warnings() {
        let p = Problem::new(&Config::nao_paper()).unwrap();
        assert!(p.warnings().is_empty());
    }

    #[test]
    fn zero_min_step_duration_warns() {
        let mut c = Config::nao_paper();
        c.robot.min_step_duration_s = 0.0;
        let p = Problem::new(&c).unwrap();
        assert_eq!(fields(p.warnings()), ["robot.min_step_duration_s"]);
    }

    #[test]
    fn slow_swing_warns_at_the_threshold() {
        // omega0 (2 r_f,max / v + dt) = 30 exactly at v_30; just slower warns
        let mut c = Config::nao_paper();
        let omega0 = (9.81f64 / 0.3).sqrt();
        let v_30 = 2.0 * 0.22 / (crate::config::SLOW_STEP_GROWTH_EXPONENT / omega0 - 0.1);
        c.robot.swing_speed_mps = v_30 * 1.01;
        assert!(Problem::new(&c).unwrap().warnings().is_empty());
        c.robot.swing_speed_mps = v_30 * 0.99;
        assert_eq!(
            fields(Problem::new(&c).unwrap().warnings()),
            ["robot.swing_speed_mps"]
        );
    }

    /// On the outer face r_cp' = r_cp,max exactly the step is inside the
    /// domain (a cell on line M); one ulp beyond, outside. Reset ICPs rarely
    /// land on the face exactly, so only a constructed one tests `>` against
    /// `>=` here.
    #[test]
    fn outer_face_belongs_to_the_domain() {
        let p = Problem::new(&Config::nao_paper()).unwrap();
        let r_max = p.model().icp_max_m();
        let u = p.grid().input(0);
        let swing = p.grid().swing_after(u);
        let td = TouchdownIcp::from_polar(crate::Polar::new(0.3, 0.0));
        let on_face = [r_max, 0.0];
        assert_eq!(crate::numerics::radius(on_face), r_max);
        match p.classify_reset(on_face, td, u.to_xy(), swing) {
            Successor::Cell(cell) => {
                assert_eq!(cell.spans[0].lo, 20);
                assert!(!cell.spans[0].two);
            }
            other => panic!("on the face: {other:?}"),
        }
        let beyond = [r_max.next_up(), 0.0];
        assert_eq!(
            p.classify_reset(beyond, td, u.to_xy(), swing),
            Successor::Outside
        );
    }
}
