//! The candidate landing set: U_grid, optionally refined, each point with
//! what does not depend on the state precomputed, and the coordinate arrays
//! the block kernels read.

use crate::grid::AxisSpan;
use crate::model::Polar;
use crate::problem::Problem;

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
    /// Outer bound of P0: squared r_cp' *from* which the step certainly
    /// misses P0: the foot's outer radius w ([`crate::FootShape::outer_radius_m`]),
    /// or `r_u + w` for the capsule, squared with the relative margin
    /// [`crate::PRUNE_MARGIN`] ([`crate::problem::r2_certainly_above`]).
    pub p0_outer_r2: f64,
}

impl Candidate {
    /// Precomputes a candidate.
    pub fn new(problem: &Problem, input: Polar, grid_input: Option<usize>) -> Self {
        let model = problem.model();
        // every point of a foot lies within its outer radius
        let w = model.foot().outer_radius_m();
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
            p0_outer_r2: crate::problem::r2_certainly_above(capture_reach_m),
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Config;
    use crate::problem::Successor;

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

    /// `dead_r2` and `p0_outer_r2` bound the exact test from the right side,
    /// at and just beyond each reach (w, r_u + w, r_cp,max), for both P0s:
    /// beyond `dead_r2` the step is outside and misses P0; from
    /// `p0_outer_r2` on it misses P0; just inside each reach it does not.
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
                            if r2 >= cand.p0_outer_r2 {
                                assert_ne!(s, Successor::Captured, "{cand:?} r {r}");
                            }
                            if s == Successor::Captured {
                                assert!(r2 < cand.p0_outer_r2 && r2 <= cand.dead_r2);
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
