//! Capture regions of any state (model.md section 6, paper eq. 24):
//! U_N(x) = {u : L(x, u) = N}, derived from the level table with the same
//! [`Problem::input_level`] the solver's fixed point satisfies.

use crate::grid::AxisSpan;
use crate::model::{Polar, State, TouchdownIcp};
use crate::problem::{Problem, Successor};

/// One candidate landing position, with everything about it that does not
/// depend on the state, precomputed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Candidate {
    /// Landing position in the support frame.
    pub input: Polar,
    /// The same in Cartesian coordinates, `input.to_xy()`.
    pub input_xy: [f64; 2],
    /// Spans of the swing coordinates after the step (eqs. 16-17).
    pub swing_next: Option<[AxisSpan; 2]>,
    /// Index in U_grid when the candidate is a grid input.
    pub grid_input: Option<usize>,
    /// Squared r_cp' above which the step certainly leaves the domain and
    /// misses P0, so L = inf: r_cp,max, or for the capsule P0
    /// `max(r_cp,max, r_u + w)`, squared with the relative margin
    /// [`crate::PRUNE_MARGIN`] ([`crate::problem::r2_certainly_above`]).
    pub dead_r2: f64,
    /// Squared r_cp' from which the step certainly misses P0: w, or `r_u + w`
    /// for the capsule, squared with the relative margin
    /// [`crate::PRUNE_MARGIN`] ([`crate::problem::r2_certainly_above`]).
    pub capture_r2: f64,
}

impl Candidate {
    /// Precomputes a candidate.
    pub fn new(problem: &Problem, input: Polar, grid_input: Option<usize>) -> Self {
        let model = problem.model();
        let w = model.foot_radius_m();
        let capture_reach_m = match model.zero_step() {
            crate::ZeroStep::Disk => w,
            crate::ZeroStep::Capsule => input.r + w,
        };
        Candidate {
            input,
            input_xy: input.to_xy(),
            swing_next: problem.grid().swing_after(input),
            grid_input,
            dead_r2: crate::problem::r2_certainly_above(model.icp_max_m().max(capture_reach_m)),
            capture_r2: crate::problem::r2_certainly_above(capture_reach_m),
        }
    }
}

/// The candidate landing set: U_grid refined `refine` times per axis, i.e.
/// `(refine M + 1)^2` points over the same `r_f x theta_f` box. Points that
/// coincide with grid inputs carry exactly the grid values. `refine = 1`
/// gives U_grid in its own order.
pub fn candidates(problem: &Problem, refine: u32) -> Vec<Candidate> {
    let grid = problem.grid();
    let k = refine.max(1);
    let m = grid.m();
    let [_, _, ax_r, ax_t] = *grid.axes();
    let fine = |axis: &crate::Axis, i: u32| {
        if i.is_multiple_of(k) {
            axis.value(i / k)
        } else {
            axis.min() + (axis.max() - axis.min()) * i as f64 / (k * m) as f64
        }
    };
    let n = k * m + 1;
    let mut out = Vec::with_capacity((n * n) as usize);
    for i in 0..n {
        for t in 0..n {
            let grid_input = (i.is_multiple_of(k) && t.is_multiple_of(k))
                .then(|| grid.input_index(i / k, t / k));
            out.push(Candidate::new(
                problem,
                Polar::new(fine(&ax_r, i), fine(&ax_t, t)),
                grid_input,
            ));
        }
    }
    out
}

/// A candidate set with its landing coordinates as two arrays, the layout
/// the block kernels ([`Problem::reset_icps`], the solver's rows) read: the
/// one owner of the landing coordinate arrays.
#[derive(Debug, Clone, PartialEq)]
pub struct CandidateSet {
    list: Vec<Candidate>,
    /// `list[k].input_xy[0]`, m.
    x_m: Vec<f64>,
    /// `list[k].input_xy[1]`, m.
    y_m: Vec<f64>,
}

impl CandidateSet {
    /// [`candidates`] with `refine`, and their coordinate arrays.
    pub fn new(problem: &Problem, refine: u32) -> Self {
        let list = candidates(problem, refine);
        CandidateSet {
            x_m: list.iter().map(|c| c.input_xy[0]).collect(),
            y_m: list.iter().map(|c| c.input_xy[1]).collect(),
            list,
        }
    }
    /// The candidates, in order.
    #[inline]
    pub fn as_slice(&self) -> &[Candidate] {
        &self.list
    }
    /// Landing x in the support frame, per candidate, m.
    #[inline]
    pub fn x_m(&self) -> &[f64] {
        &self.x_m
    }
    /// Landing y in the support frame, per candidate, m.
    #[inline]
    pub fn y_m(&self) -> &[f64] {
        &self.y_m
    }
    /// Number of candidates.
    #[inline]
    pub fn len(&self) -> usize {
        self.list.len()
    }
    /// True when there are none (never for a validated problem).
    #[inline]
    pub fn is_empty(&self) -> bool {
        self.list.is_empty()
    }
}

/// The reset-ICP row (eqs. 10-15), the one kernel behind both
/// [`Problem::reset_icps`] and the solver's rows: for landing points
/// `(ux[i], uy[i])` with ICP growth `growth[i] = exp(omega0 tau_i)`,
/// `r_hat = gain * growth + base` (see [`touchdown_gain_base`]), written too,
/// `alpha = r_hat c - ux`, `beta = uy - r_hat s`, `r2 = alpha^2 + beta^2`.
/// A branch-free loop the compiler vectorises; the shortest input sets the
/// length.
#[inline(always)]
pub(crate) fn reset_row(
    (gain, base): (f64, f64),
    (c, s): (f64, f64),
    growth: impl Iterator<Item = f64>,
    ux: &[f64],
    uy: &[f64],
    out: ResetSlices<'_>,
) {
    let ResetSlices {
        r_hat,
        alpha,
        beta,
        r2,
    } = out;
    let it = growth.zip(ux.iter().zip(uy)).zip(
        r_hat
            .iter_mut()
            .zip(alpha.iter_mut().zip(beta.iter_mut()).zip(r2.iter_mut())),
    );
    for ((g, (&ux, &uy)), (r_hat, ((alpha, beta), r2))) in it {
        let rh = gain * g + base;
        let a = rh * c - ux;
        let b = uy - rh * s;
        *r_hat = rh;
        *alpha = a;
        *beta = b;
        *r2 = a * a + b * b;
    }
}

/// [`crate::Model::icp_radius_at_touchdown`] as `gain * growth + base`:
/// `(r_cp - w, w)` outside the foot, and `(0, r_cp)` inside, where
/// `0 * growth + r_cp = r_cp` exactly (growth is finite).
#[inline]
pub(crate) fn touchdown_gain_base(r_cp: f64, w: f64) -> (f64, f64) {
    if r_cp > w { (r_cp - w, w) } else { (0.0, r_cp) }
}

/// Output buffers of [`Problem::reset_icps`].
#[derive(Debug)]
pub struct ResetSlices<'a> {
    /// r_hat: ICP distance at touchdown from the old support foot, m.
    pub r_hat: &'a mut [f64],
    /// alpha: x of the ICP in the new support frame, m.
    pub alpha: &'a mut [f64],
    /// beta: y of the ICP in the new support frame, m.
    pub beta: &'a mut [f64],
    /// alpha^2 + beta^2, m^2.
    pub r2: &'a mut [f64],
}

/// [`crate::Model::reset_icp`] of a touchdown ICP.
#[inline]
fn reset_icp(td: TouchdownIcp, u_xy: [f64; 2]) -> [f64; 2] {
    crate::Model::reset_icp(td.r_m, td.cos_theta, td.sin_theta, u_xy)
}

/// Per-state parts of the step map that all candidates share.
#[derive(Debug, Clone, Copy)]
pub struct StateParts {
    r_cp: f64,
    cos_theta: f64,
    sin_theta: f64,
    swing_xy: [f64; 2],
}

impl StateParts {
    /// Precomputes the parts of a state.
    #[inline]
    pub fn new(x: &State) -> Self {
        StateParts {
            r_cp: x.icp.r,
            cos_theta: x.icp.theta.cos(),
            sin_theta: x.icp.theta.sin(),
            swing_xy: x.swing.to_xy(),
        }
    }

    /// The ICP at touchdown at distance `r_hat` in this state's ICP direction.
    #[inline]
    pub fn touchdown(&self, r_hat: f64) -> TouchdownIcp {
        TouchdownIcp {
            r_m: r_hat,
            cos_theta: self.cos_theta,
            sin_theta: self.sin_theta,
        }
    }
}

impl Problem {
    /// [`Problem::successor`] for a precomputed state and candidate: the same
    /// numbers, without recomputing what does not change.
    #[inline]
    pub fn candidate_successor(&self, x: &StateParts, c: &Candidate) -> Successor {
        let tau = self.candidate_duration_s(x, c);
        let touchdown = self.candidate_touchdown(x, tau);
        self.classify_reset(
            reset_icp(touchdown, c.input_xy),
            touchdown,
            c.input_xy,
            c.swing_next,
        )
    }

    /// The ICP at touchdown (old support frame, eqs. 10-11) after a step of
    /// `tau` seconds from `x`.
    #[inline]
    pub fn candidate_touchdown(&self, x: &StateParts, tau: f64) -> TouchdownIcp {
        let model = self.model();
        x.touchdown(model.icp_radius_at_touchdown(x.r_cp, model.growth(tau)))
    }

    /// Step duration tau (eq. 7) from the state's swing foot to `c`, s.
    #[inline]
    pub fn candidate_duration_s(&self, x: &StateParts, c: &Candidate) -> f64 {
        self.model().step_duration_xy(x.swing_xy, c.input_xy)
    }

    /// The ICP after the step to `c` taking `tau` seconds (from
    /// [`Problem::candidate_duration_s`]), `(alpha, beta)` in the new support
    /// frame (eqs. 10-15).
    #[inline]
    pub fn candidate_reset_icp(&self, x: &StateParts, c: &Candidate, tau: f64) -> [f64; 2] {
        reset_icp(self.candidate_touchdown(x, tau), c.input_xy)
    }

    /// For landing points `(ux[i], uy[i])`, the reset ICP `(alpha[i],
    /// beta[i])` after the step from `x` and its squared radius `r2[i]`: bit
    /// for bit [`Problem::candidate_reset_icp`] with the duration of
    /// [`Problem::candidate_duration_s`], in a branch-free loop over slices
    /// that the compiler vectorises. The shortest slice sets the length.
    #[inline]
    pub fn reset_icps(&self, x: &StateParts, ux: &[f64], uy: &[f64], out: ResetSlices<'_>) {
        let model = self.model();
        let w = model.foot_radius_m();
        let (inv_v, dt, omega0) = (
            model.inv_swing_speed_spm(),
            model.min_step_duration_s(),
            model.omega0(),
        );
        let [sx, sy] = x.swing_xy;
        let growth = ux.iter().zip(uy).map(|(&ux, &uy)| {
            let t = crate::model::radius([sx - ux, sy - uy]) * inv_v + dt;
            crate::model::exp(omega0 * t)
        });
        reset_row(
            touchdown_gain_base(x.r_cp, w),
            (x.cos_theta, x.sin_theta),
            growth,
            ux,
            uy,
            out,
        );
    }

    /// L(x, u) of one candidate.
    #[inline]
    pub fn candidate_level(&self, table: &[u8], x: &StateParts, c: &Candidate) -> u8 {
        self.successor_level(&self.candidate_successor(x, c), table)
    }

    /// The capture regions of `x` over `candidates`: every candidate with its
    /// level, in candidate order. `table` must fit the grid.
    pub fn capture_regions(
        &self,
        table: &[u8],
        x: &State,
        candidates: &[Candidate],
    ) -> Vec<(Polar, u8)> {
        let parts = StateParts::new(x);
        candidates
            .iter()
            .map(|c| (c.input, self.candidate_level(table, &parts, c)))
            .collect()
    }
}

/// Counts of candidates per level: `counts[N]` for N = 1..=254, and
/// `counts[255]` for the not-capturable ones.
pub fn level_counts(levels: impl IntoIterator<Item = u8>) -> [u32; 256] {
    let mut counts = [0u32; 256];
    for l in levels {
        counts[l as usize] += 1;
    }
    counts
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{Config, SolveOptions, solve};

    #[test]
    fn refined_candidates_keep_grid_inputs_exact() {
        let p = Problem::new(&Config::nao_paper()).unwrap();
        let plain = candidates(&p, 1);
        assert_eq!(plain.len(), 441);
        for (j, c) in plain.iter().enumerate() {
            assert_eq!(c.input, p.grid().input(j));
            assert_eq!(c.grid_input, Some(j));
        }
        let fine = candidates(&p, 3);
        assert_eq!(fine.len(), 61 * 61);
        let on_grid: Vec<_> = fine.iter().filter(|c| c.grid_input.is_some()).collect();
        assert_eq!(on_grid.len(), 441);
        for c in on_grid {
            assert_eq!(c.input, p.grid().input(c.grid_input.unwrap()));
        }
    }

    #[test]
    fn block_resets_equal_single_resets() {
        let p = Problem::new(&Config::nao_paper()).unwrap();
        let cands = candidates(&p, 2);
        let ux: Vec<f64> = cands.iter().map(|c| c.input_xy[0]).collect();
        let uy: Vec<f64> = cands.iter().map(|c| c.input_xy[1]).collect();
        let n = cands.len();
        let (mut a, mut b, mut r2) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
        let mut rh = vec![0.0; n];
        for i in 0..200u32 {
            let f = i as f64;
            let x = State::new(
                0.02 + (f * 0.37) % 0.2,
                f * 0.71,
                0.09 + (f * 0.13) % 0.13,
                0.3 + (f * 0.29) % 2.5,
            );
            let parts = StateParts::new(&x);
            let out = ResetSlices {
                r_hat: &mut rh,
                alpha: &mut a,
                beta: &mut b,
                r2: &mut r2,
            };
            p.reset_icps(&parts, &ux, &uy, out);
            for (k, c) in cands.iter().enumerate() {
                let tau = p.candidate_duration_s(&parts, c);
                let icp = p.candidate_reset_icp(&parts, c, tau);
                assert_eq!((a[k], b[k]), (icp[0], icp[1]));
                assert_eq!(rh[k], p.candidate_touchdown(&parts, tau).r_m);
                assert_eq!(r2[k], icp[0] * icp[0] + icp[1] * icp[1]);
            }
        }
    }

    #[test]
    fn candidate_level_is_input_level() {
        let mut c = Config::nao_paper();
        c.analysis.grid = 8;
        let p = Problem::new(&c).unwrap();
        let basin = solve(&p, &SolveOptions::default(), &|_| {}, None).unwrap();
        let cands = candidates(&p, 2);
        for x in [
            State::new(0.07, 4.0, 0.12, 1.2),
            State::new(0.05, 0.3, 0.1, 1.9),
            p.grid().state(1234),
        ] {
            let regions = p.capture_regions(&basin.levels, &x, &cands);
            for (u, l) in regions {
                assert_eq!(l, p.input_level(&basin.levels, &x, u));
            }
        }
    }

    /// `dead_r2` and `capture_r2` bound the exact test from the right side,
    /// at and just beyond each reach (w, r_u + w, r_cp,max), for both P0s:
    /// beyond `dead_r2` the step is outside and misses P0; from
    /// `capture_r2` on it misses P0; just inside each reach it does not.
    #[test]
    fn candidate_thresholds_bound_the_exact_test() {
        for zero_step in [crate::ZeroStep::Disk, crate::ZeroStep::Capsule] {
            let mut c = Config::nao_paper();
            c.analysis.grid = 6;
            c.analysis.zero_step = zero_step;
            let p = Problem::new(&c).unwrap();
            let w = p.model().foot_radius_m();
            let r_max = p.model().icp_max_m();
            let mut inside_hits = 0;
            for cand in candidates(&p, 2) {
                let u = cand.input_xy;
                // toward the previous support foot at (-u_x, u_y), and away
                let back = u[1].atan2(-u[0]);
                let reach = match zero_step {
                    crate::ZeroStep::Disk => w,
                    crate::ZeroStep::Capsule => cand.input.r + w,
                };
                for base in [w, reach, r_max, r_max.max(reach)] {
                    for rel in [0.0, 1e-12, -1e-12, 2e-9, -2e-9, 1e-6] {
                        let r = base * (1.0 + rel);
                        for phi in [back, back + 1.0, back + 3.0] {
                            let icp = [r * phi.cos(), r * phi.sin()];
                            let r2 = icp[0] * icp[0] + icp[1] * icp[1];
                            // the same ICP in the old frame: (alpha + u_x, u_y - beta)
                            let old = [icp[0] + u[0], u[1] - icp[1]];
                            let td =
                                crate::TouchdownIcp::from_polar(Polar::from_xy(old[0], old[1]));
                            let s = p.classify_reset(icp, td, u, cand.swing_next);
                            if r2 > cand.dead_r2 {
                                assert_eq!(s, Successor::Outside, "{cand:?} r {r}");
                            }
                            if r2 >= cand.capture_r2 {
                                assert_ne!(s, Successor::Captured, "{cand:?} r {r}");
                            }
                            if s == Successor::Captured {
                                assert!(r2 < cand.capture_r2 && r2 <= cand.dead_r2);
                                inside_hits += (rel < 0.0 && phi == back) as usize;
                            }
                        }
                    }
                }
            }
            // the probes just inside the farthest point of P0 do reach it
            assert!(inside_hits > 100, "{zero_step:?} {inside_hits}");
        }
    }
}
