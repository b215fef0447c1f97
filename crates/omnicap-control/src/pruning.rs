//! Per-candidate pruning radii the controller derives from the level table.

use omnicap_core::{Candidate, Problem, UNCAPTURABLE};

/// Per candidate, the squared r_cp' from which the surrounding set after the
/// step surely holds a state that is not capturable: for swing coordinates
/// (c, d) after the step, i0(c, d) is one past the largest r_cp index with a
/// capturable state at any theta_cp; an ICP at r_cp' >= r(i0) puts the
/// lower r_cp corner of B at index >= i0 (the on-grid tolerance only rounds
/// up to i0), so L = inf unless P0 is reached first.
pub(crate) fn hopeless_radii(
    problem: &Problem,
    levels: &[u8],
    candidates: &[Candidate],
) -> Vec<f64> {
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

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)]
    use super::*;
    use omnicap_core::Polar;
    use omnicap_core::{Config, Solve, Successor, ZeroStep};

    fn solved(m: u32, zero_step: ZeroStep) -> (Problem, Vec<u8>) {
        let mut c = Config::nao_paper();
        c.analysis.grid = m;
        c.analysis.zero_step = zero_step;
        let p = Problem::new(&c).unwrap();
        let levels = Solve::new(&p).run().unwrap().into_levels();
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
}
