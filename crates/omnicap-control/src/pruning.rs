//! Per-candidate pruning radii the controller derives from the level table.

use omnicap_core::compact::RegionTable;
use omnicap_core::{Candidate, Problem, UNCAPTURABLE};

/// Per candidate, the squared r_cp' from which the surrounding set after the
/// step surely holds a state that is not capturable: for swing coordinates
/// (c, d) after the step, i0(c, d) is one past the largest r_cp index with a
/// capturable state at any theta_cp; an ICP at r_cp' >= r(i0) puts the
/// lower r_cp corner of B at index >= i0 (the on-grid tolerance only rounds
/// up to i0), so L = inf unless P0 is reached first.
#[cfg(test)]
fn hopeless_radii(problem: &Problem, levels: &[u8], candidates: &[Candidate]) -> Vec<f64> {
    let (top, reach) = reach_radii(problem, levels, candidates);
    hopeless_of(problem, candidates, top, &reach)
}

/// The hopeless radii from [`reach_radii`]'s result: its last level's,
/// or, with no capturable state at all, r_cp,min = w for every candidate
/// with swing spans.
pub(crate) fn hopeless_of(
    problem: &Problem,
    candidates: &[Candidate],
    top: u8,
    reach: &[f64],
) -> Vec<f64> {
    let n = candidates.len();
    match top {
        0 => candidates
            .iter()
            .map(|c| match c.swing_next {
                Some(_) => {
                    omnicap_core::problem::r2_certainly_above(problem.grid().axes()[0].min())
                }
                None => f64::INFINITY,
            })
            .collect(),
        t => reach[(t as usize - 1) * n..].to_vec(),
    }
}

/// [`hopeless_radii`] for every level bound N = 1..=top, where top is the
/// highest finite level of the table: `reach[(N - 1) * candidates + k]`
/// is the squared r_cp' from which the surrounding set after the step to
/// candidate k surely holds a state outside P_N (i0 counts only states of
/// level <= N), so that the step's level exceeds N + 1 unless it reaches
/// P0. Returns `(top, reach)`.
pub(crate) fn reach_radii(
    problem: &Problem,
    levels: &[u8],
    candidates: &[Candidate],
) -> (u8, Vec<f64>) {
    let grid = problem.grid();
    let side = grid.side();
    // a sole's balanced states (level 0, feet.md F3) are in every P_N: they
    // count with level 1's, and make level 1 reachable
    let top = levels
        .iter()
        .copied()
        .filter(|&l| l != UNCAPTURABLE)
        .map(|l| l.max(1))
        .max()
        .unwrap_or(0);
    // i0 per level N and swing grid point (c, d): states of level exactly N
    // first, then a running maximum over N
    let slots = side * side;
    let mut i0 = vec![0u32; top as usize * slots];
    for (idx, &l) in levels.iter().enumerate() {
        if l != UNCAPTURABLE {
            let l = l.max(1);
            let [a, _, c, d] = grid.state_coords(idx);
            let slot = &mut i0[(l as usize - 1) * slots + c as usize * side + d as usize];
            *slot = (*slot).max(a + 1);
        }
    }
    for n in 1..top as usize {
        for s in 0..slots {
            i0[n * slots + s] = i0[n * slots + s].max(i0[(n - 1) * slots + s]);
        }
    }
    let r_axis = grid.axes()[0];
    let mut reach = Vec::with_capacity(top as usize * candidates.len());
    for n in 0..top as usize {
        let i0 = &i0[n * slots..(n + 1) * slots];
        reach.extend(candidates.iter().map(|cand| {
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
        }));
    }
    (top, reach)
}

/// Per candidate k and theta_cp grid line b, one past the largest r_cp
/// index with a capturable state at theta_cp line b and the candidate's
/// swing coordinates (the least over its swing spans), at `i0[k * (M+1) +
/// b]`; and `r2_certainly_above(r(i))` for i = 0..=M, then infinity (i >
/// M). A surrounding set whose theta_cp lines include b and whose lower
/// r_cp line is at or beyond that index holds a state that is not
/// capturable.
pub(crate) fn line_radii(
    problem: &Problem,
    levels: &[u8],
    candidates: &[Candidate],
) -> (Vec<u8>, Vec<f64>) {
    let grid = problem.grid();
    let side = grid.side();
    // per (theta line, swing c, swing d)
    let mut per_line = vec![0u8; side * side * side];
    for (idx, &l) in levels.iter().enumerate() {
        if l != UNCAPTURABLE {
            let [a, b, c, d] = grid.state_coords(idx);
            let slot = &mut per_line[(b as usize * side + c as usize) * side + d as usize];
            *slot = (*slot).max(a as u8 + 1);
        }
    }
    let mut i0 = Vec::with_capacity(candidates.len() * side);
    for cand in candidates {
        for b in 0..side {
            let v = match cand.swing_next {
                // no swing spans: L = inf, as with index 0
                None => 0,
                Some([c, d]) => c
                    .indices()
                    .flat_map(|ic| d.indices().map(move |id| (ic as usize, id as usize)))
                    .map(|(ic, id)| {
                        per_line
                            .get((b * side + ic) * side + id)
                            .copied()
                            .unwrap_or(0)
                    })
                    .min()
                    .unwrap_or(0),
            };
            i0.push(v);
        }
    }
    let r_axis = grid.axes()[0];
    let mut r2_of_index: Vec<f64> = (0..side as u32)
        .map(|i| omnicap_core::problem::r2_certainly_above(r_axis.value(i)))
        .collect();
    r2_of_index.push(f64::INFINITY);
    (i0, r2_of_index)
}

/// The hopeless radius refined by the direction of the ICP after the step
/// ([`line_radii`]), tabulated per candidate k and
/// [`omnicap_core::compact::theta_region`] of the approximate angle, at
/// `region_r2[k * regions + region]`, regions = 2 (M + 1): near line b
/// (region 2b) the surrounding set holds line b (and perhaps a
/// neighbour), near the seam 0 = 2 pi line 0 or line M, so the radius is
/// line b's (the larger of lines 0 and M at the seam); strictly between
/// lines b and b + 1 (region 2b + 1) it holds both, and the radius is the
/// lesser. The last region, past line M, has none (infinity).
#[derive(Debug, Clone)]
pub(crate) struct DirectionalHopeless {
    regions: usize,
    region_r2: Vec<f64>,
    /// theta_cp cells the approximate angle may be off by, with the
    /// on-grid tolerance.
    margin_cells: f64,
    inv_spacing: f64,
}

impl DirectionalHopeless {
    pub(crate) fn new(problem: &Problem, levels: &[u8], candidates: &[Candidate]) -> Self {
        let side = problem.grid().side();
        let m = side - 1;
        let (i0, r2_of_index) = line_radii(problem, levels, candidates);
        let regions = 2 * side;
        let r2 = |i: u8| {
            r2_of_index
                .get(i as usize)
                .copied()
                .unwrap_or(f64::INFINITY)
        };
        let mut region_r2 = Vec::with_capacity(candidates.len() * regions);
        for row in i0.chunks_exact(side) {
            let at = |b: usize| row.get(b).copied().unwrap_or(u8::MAX);
            for region in 0..regions {
                let b = region / 2;
                region_r2.push(match (region % 2, b) {
                    (0, b) if b == 0 || b == m => r2(at(0).max(at(m))),
                    (0, b) => r2(at(b)),
                    (_, b) if b < m => r2(at(b).min(at(b + 1))),
                    _ => f64::INFINITY,
                });
            }
        }
        let t_axis = problem.grid().axes()[1];
        let margin_cells = (omnicap_core::kernel::ATAN2_APPROX_MARGIN_RAD / t_axis.spacing())
            + omnicap_core::grid::ON_GRID_TOLERANCE
            + 1e-6;
        debug_assert!(margin_cells < 0.25, "theta margin {margin_cells} cells");
        DirectionalHopeless {
            regions,
            region_r2,
            margin_cells,
            inv_spacing: 1.0 / t_axis.spacing(),
        }
    }

    /// The table of the radii per candidate and angle region, for
    /// [`omnicap_core::compact::keep_inside_region_radius`].
    #[inline]
    pub(crate) fn table(&self) -> RegionTable<'_> {
        RegionTable {
            table: &self.region_r2,
            regions: self.regions,
            inv_spacing: self.inv_spacing,
            margin_cells: self.margin_cells,
        }
    }

    /// The squared r_cp' from which a step to candidate k whose ICP after
    /// it is `(alpha, beta)` (new support frame) surely has L = inf unless
    /// it reaches P0: [`DirectionalHopeless::r2_at`] of its approximate
    /// angle in theta_cp cells.
    #[cfg(test)]
    pub(crate) fn r2(&self, k: usize, alpha: f64, beta: f64) -> f64 {
        let q = omnicap_core::wrap_angle(omnicap_core::kernel::atan2_approx(beta, alpha))
            * self.inv_spacing;
        self.r2_at(k, q)
    }

    /// The table's entry for candidate k and an approximate angle `q` in
    /// theta_cp cells (the tests' reference of the vectorised filter).
    #[cfg(test)]
    pub(crate) fn r2_at(&self, k: usize, q: f64) -> f64 {
        if !(q >= 0.0 && q.is_finite()) {
            return f64::INFINITY;
        }
        let region = omnicap_core::compact::theta_region(q, self.margin_cells) as usize;
        self.region_r2
            .get(k * self.regions + region.min(self.regions - 1))
            .copied()
            .unwrap_or(f64::INFINITY)
    }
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

    /// The per-level radii are sound: an ICP at or beyond the radius of
    /// level N never gives a level <= N + 1 unless it reaches P0; below it
    /// such levels occur (the radii are not vacuous).
    #[test]
    fn reach_radii_are_sound_for_every_level() {
        let (p, levels) = solved(9, ZeroStep::Disk);
        let cands = omnicap_core::candidates(&p, 2);
        let (top, reach) = reach_radii(&p, &levels, &cands);
        assert!(top >= 3, "top {top}");
        let grid = p.grid();
        let [ax_r, ax_t, _, _] = *grid.axes();
        let h = ax_r.spacing();
        let n = cands.len();
        for level in 1..=top {
            let (mut probed, mut low_below) = (0usize, 0usize);
            for (k, c) in cands.iter().enumerate() {
                let r2_reach = reach[(level as usize - 1) * n + k];
                for i in 0..=grid.m() {
                    for off in [0.0, 0.5e-6, -0.5e-6, 0.3, -0.3] {
                        let r = ax_r.value(i) + off * h;
                        for t in 0..2 * grid.m() {
                            let theta = ax_t.spacing() * t as f64 * 0.5 + 1e-3;
                            let icp = [r * theta.cos(), r * theta.sin()];
                            let r2 = icp[0] * icp[0] + icp[1] * icp[1];
                            let u = c.input_xy;
                            let old = [icp[0] + u[0], u[1] - icp[1]];
                            let td = omnicap_core::TouchdownIcp::from_polar(Polar::from_xy(
                                old[0], old[1],
                            ));
                            let s = p.classify_reset(icp, td, u, c.swing_next);
                            let l = p.successor_level(&s, &levels);
                            if s == Successor::Captured {
                                continue;
                            }
                            if r2 >= r2_reach {
                                probed += 1;
                                assert!(l > level + 1, "level {level} cand {k} r {r}: {l}");
                            } else if l <= level + 1 {
                                low_below += 1;
                            }
                        }
                    }
                }
            }
            assert!(
                probed > 1000 && low_below > 10,
                "level {level}: {probed} {low_below}"
            );
        }
    }

    /// The directional hopeless radius is sound: an ICP at or beyond it,
    /// on and off every grid line in both axes, around the seam at 0 = 2 pi
    /// too, never has a finite level unless it reaches P0; and it is
    /// sharper than the radius alone.
    #[test]
    fn directional_hopeless_radius_is_sound() {
        for (zero_step, refine) in [(ZeroStep::Disk, 1), (ZeroStep::Capsule, 2)] {
            let (p, levels) = solved(8, zero_step);
            let cands = omnicap_core::candidates(&p, refine);
            let dir = DirectionalHopeless::new(&p, &levels, &cands);
            let plain = hopeless_radii(&p, &levels, &cands);
            let grid = p.grid();
            let [ax_r, ax_t, _, _] = *grid.axes();
            let (h, ht) = (ax_r.spacing(), ax_t.spacing());
            let (mut probed, mut sharper) = (0usize, 0usize);
            for (k, c) in cands.iter().enumerate() {
                for i in 0..=grid.m() {
                    for off in [0.0, 0.5e-6, -0.5e-6, 0.3, -0.3] {
                        let r = ax_r.value(i) + off * h;
                        for t in 0..=2 * grid.m() {
                            for toff in [0.0, 0.4e-6, -0.4e-6, 2e-5, -2e-5, 0.2] {
                                let theta = ht * (t as f64 * 0.5 + toff);
                                let icp = [r * theta.cos(), r * theta.sin()];
                                let r2 = icp[0] * icp[0] + icp[1] * icp[1];
                                let bound = dir.r2(k, icp[0], icp[1]);
                                if r2 < bound {
                                    continue;
                                }
                                probed += 1;
                                sharper += (r2 < plain[k]) as usize;
                                let u = c.input_xy;
                                let old = [icp[0] + u[0], u[1] - icp[1]];
                                let td = omnicap_core::TouchdownIcp::from_polar(Polar::from_xy(
                                    old[0], old[1],
                                ));
                                let s = p.classify_reset(icp, td, u, c.swing_next);
                                let l = p.successor_level(&s, &levels);
                                assert!(
                                    l == UNCAPTURABLE || s == Successor::Captured,
                                    "{zero_step:?} cand {k} r {r} theta {theta}: {l}"
                                );
                            }
                        }
                    }
                }
            }
            assert!(probed > 10_000 && sharper > 1000, "{probed} {sharper}");
        }
    }

    /// The directional radius takes the lines the surrounding set surely
    /// holds: both neighbours between lines, the line itself near one, the
    /// larger of lines 0 and M at the seam; no angle (NaN, negative,
    /// infinite) gives no bound.
    #[test]
    fn directional_radius_reads_the_lines_the_set_holds() {
        let (p, levels) = solved(8, ZeroStep::Disk);
        let cands = omnicap_core::candidates(&p, 1);
        let dir = DirectionalHopeless::new(&p, &levels, &cands);
        let (i0, r2_of_index) = line_radii(&p, &levels, &cands);
        let (side, m) = (p.grid().side(), p.grid().m() as usize);
        let r2 = |i: u8| r2_of_index[i as usize];
        let mut finite_seams = 0;
        for k in 0..cands.len() {
            let i0 = &i0[k * side..(k + 1) * side];
            for b in 0..m {
                let between = dir.r2_at(k, b as f64 + 0.5);
                assert_eq!(between, r2(i0[b].min(i0[b + 1])), "cand {k} line {b}");
                if b > 0 {
                    assert_eq!(dir.r2_at(k, b as f64 + 1e-9), r2(i0[b]), "cand {k} on {b}");
                }
            }
            let seam = r2(i0[0].max(i0[m]));
            assert_eq!(dir.r2_at(k, 1e-9), seam, "cand {k}");
            assert_eq!(dir.r2_at(k, m as f64 - 1e-9), seam, "cand {k}");
            finite_seams += usize::from(seam.is_finite());
            for q in [f64::NAN, -1.0, f64::INFINITY] {
                assert_eq!(dir.r2_at(k, q), f64::INFINITY);
            }
        }
        assert!(finite_seams > 10, "{finite_seams} finite radii at the seam");
        // the vectorised filter keeps what the reference keeps
        let inv = 1.0 / p.grid().axes()[1].spacing();
        let (mut alpha, mut beta, mut r2s) = (vec![], vec![], vec![]);
        for t in 0..400 {
            let theta = f64::from(t) * 0.0157 - 0.3;
            let r = 0.04 + 0.16 * f64::from(t % 13) / 12.0;
            alpha.push(r * theta.cos());
            beta.push(r * theta.sin());
            r2s.push(r * r);
        }
        let len = alpha.len();
        let (mut kept, mut dropped) = (0, 0);
        for first in (0..cands.len()).step_by(37) {
            let mut slots: Vec<u32> = (0..len)
                .map(|i| omnicap_core::compact::pack_slot(i, 0))
                .collect();
            let icps = omnicap_core::compact::SlotIcps {
                len,
                alpha: &alpha,
                beta: &beta,
                r2: &r2s,
            };
            // one landing per slot: slot i is landing first + i (capped)
            let n = omnicap_core::compact::keep_inside_region_radius(
                &mut slots,
                icps,
                dir.table(),
                first,
            );
            let expect: Vec<u32> = (0..len)
                .filter(|&i| {
                    let k = (first + i).min(cands.len() - 1);
                    let q = omnicap_core::wrap_angle(omnicap_core::kernel::atan2_approx(
                        beta[i], alpha[i],
                    )) * inv;
                    first + i >= cands.len() || r2s[i] < dir.r2_at(k, q)
                })
                .map(|i| omnicap_core::compact::pack_slot(i, 0))
                .collect();
            assert_eq!(&slots[..n], &expect[..], "first landing {first}");
            kept += n;
            dropped += len - n;
        }
        assert!(kept > 100 && dropped > 100, "{kept} {dropped}");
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

    /// The reach radius written from its definition, independently of
    /// [`reach_radii`]: for level bound `n`, the first r_cp index `i` such
    /// that at some swing grid point the candidate may reach, no state at
    /// r_cp index `i` or above (any theta_cp) has a level in `0..=n` (0: a
    /// sole's balanced state, in every P_N, feet.md F3); its
    /// squared radius with the margin, or infinity where every index up to
    /// M has such a state.
    fn naive_reach(p: &Problem, levels: &[u8], n: u8, cand: &Candidate) -> (u32, f64) {
        let grid = p.grid();
        let m = grid.m();
        let Some([sc, sd]) = cand.swing_next else {
            return (u32::MAX, f64::INFINITY);
        };
        let points: Vec<(u32, u32)> = sc
            .indices()
            .flat_map(|c| sd.indices().map(move |d| (c, d)))
            .collect();
        for i in 0..=m {
            let free = points.iter().any(|&(c, d)| {
                (i..=m).all(|a| {
                    (0..=m).all(|b| {
                        let l = levels[grid.state_index([a, b, c, d])];
                        !(0..=n).contains(&l)
                    })
                })
            });
            if free {
                let r = grid.axes()[0].value(i);
                return (i, (r * (1.0 + omnicap_core::PRUNE_MARGIN)).powi(2));
            }
        }
        (m + 1, f64::INFINITY)
    }

    /// Every candidate's every-level reach radius against [`naive_reach`];
    /// returns how often the naive index was 0, M and M + 1, and how many
    /// radii it checked.
    fn check_reach_against_naive(p: &Problem, levels: &[u8], cands: &[Candidate]) -> [usize; 4] {
        let (top, reach) = reach_radii(p, levels, cands);
        let want_top = levels
            .iter()
            .copied()
            .filter(|&l| l != UNCAPTURABLE)
            .map(|l| l.max(1))
            .max()
            .unwrap_or(0);
        assert_eq!(top, want_top);
        assert_eq!(reach.len(), top as usize * cands.len());
        let m = p.grid().m();
        let mut seen = [0usize; 4];
        for n in 1..=top {
            for (k, c) in cands.iter().enumerate() {
                let (i, want) = naive_reach(p, levels, n, c);
                let got = reach[(n as usize - 1) * cands.len() + k];
                assert_eq!(
                    got, want,
                    "level {n} cand {k} {:?}: index {i}",
                    c.swing_next
                );
                seen[0] += usize::from(i == 0);
                seen[1] += usize::from(i == m);
                seen[2] += usize::from(i == m + 1);
                seen[3] += 1;
            }
        }
        seen
    }

    /// A hand-made level table where every slot of the per-level table
    /// matters: at swing point (c, d) the states of level N in 1..=4 sit on
    /// theta_cp line N - 1 up to r_cp index f(c, d, N), a hash that is not
    /// symmetric in (c, d) and not monotone in N (a higher level's top often
    /// lies below a lower one's, so the bound for N needs the running
    /// maximum over all levels below, not only the one before), with "none"
    /// as one of its values; states of level 0 (a sole's balanced states,
    /// in every P_N) sit on line 4 at the top index. Candidates take every swing span, one index
    /// or two on each axis, and one has none. Some radii sit exactly on
    /// index M (the last line still has a bound), some past it (none).
    #[test]
    fn reach_radii_match_a_naive_minimum_on_a_hand_made_table() {
        let mut c = Config::nao_paper();
        c.analysis.grid = 4;
        let p = Problem::new(&c).unwrap();
        let grid = p.grid();
        let m = grid.m();
        let mut levels = vec![UNCAPTURABLE; grid.state_count()];
        for cs in 0..=m {
            for ds in 0..=m {
                for n in 1..=4u32 {
                    // 0..=m: the top index; m + 1: no state of level n here
                    let f = (cs * 7 + ds * 3 + n * 5 + cs * ds * n) % (m + 2);
                    for a in 0..=f.min(m) {
                        if f <= m && (a == f || (a + cs + n) % 3 == 0) {
                            levels[grid.state_index([a, n - 1, cs, ds])] = n as u8;
                        }
                    }
                }
                if (cs + 2 * ds) % 3 == 0 {
                    levels[grid.state_index([m, m, cs, ds])] = 0;
                }
            }
        }
        let span = |lo: u32, two: bool| omnicap_core::AxisSpan { lo: lo as u16, two };
        let mut spans = vec![];
        for lo in 0..=m {
            spans.push(span(lo, false));
            if lo < m {
                spans.push(span(lo, true));
            }
        }
        let mut cands = vec![];
        let template = omnicap_core::candidates(&p, 1)[0];
        for &sc in &spans {
            for &sd in &spans {
                cands.push(Candidate {
                    swing_next: Some([sc, sd]),
                    ..template
                });
            }
        }
        cands.push(Candidate {
            swing_next: None,
            ..template
        });
        let [at_0, at_m, past_m, _] = check_reach_against_naive(&p, &levels, &cands);
        assert!(
            at_0 > 10 && at_m > 10 && past_m > 10,
            "{at_0} at 0, {at_m} at M, {past_m} past M"
        );
        // the table is not symmetric in the swing coordinates, and a higher
        // level's top lies below a lower level's somewhere
        let top_of = |cs: u32, ds: u32, n: u8| {
            (0..=m)
                .filter(|&a| (0..=m).any(|b| levels[grid.state_index([a, b, cs, ds])] == n))
                .max()
        };
        assert!((0..=m).any(|cs| (0..=m).any(|ds| top_of(cs, ds, 1) != top_of(ds, cs, 1))));
        assert!((0..=m).any(|cs| (0..=m).any(|ds| {
            top_of(cs, ds, 3) < top_of(cs, ds, 2) && top_of(cs, ds, 2) > top_of(cs, ds, 1)
        })));
    }

    /// The same on the solved table and the controller's candidates.
    #[test]
    fn reach_radii_match_a_naive_minimum_on_the_solved_table() {
        let (p, levels) = solved(9, ZeroStep::Disk);
        let cands = omnicap_core::candidates(&p, 2);
        let [_, _, past_m, total] = check_reach_against_naive(&p, &levels, &cands);
        assert!(
            total > 1000 && past_m < total,
            "{past_m} of {total} radii past M"
        );
    }
}
