//! The dead-state screen, the pass before level 1 (model.md section 6.2):
//! the grid states none of whose steps reaches P0 or the domain, found a
//! (theta_cp, swing) line at a time by the [`ScreenRow`] kernel.

use rayon::prelude::*;

use super::{DEAD, PENDING, Sweeper};
use crate::foot::FootShape;
use crate::grid::Cell;

/// The result of [`Sweeper::dead_screen`].
#[derive(Debug)]
pub(super) struct Screen {
    /// Per grid state: [`DEAD`] (certainly no step into P0 or the domain)
    /// or [`PENDING`].
    pub(super) table: Vec<u8>,
    /// Per (theta_cp, swing) line `(b * (M+1) + c) * (M+1) + d`: bit a set
    /// when state (a, b, c, d) is [`PENDING`] (M < 128).
    pub(super) rows: Vec<u128>,
    pub(super) side: usize,
}

impl Screen {
    pub(super) fn everything_alive(n: usize, side: usize) -> Self {
        Screen {
            table: vec![PENDING; n],
            rows: Vec::new(),
            side,
        }
    }

    /// Whether a surrounding set holds a state the screen found dead: per
    /// (theta_cp, swing) line of the set, its r_cp bits must all be set.
    #[inline]
    pub(super) fn touches_dead(&self, cell: &Cell) -> bool {
        if self.rows.is_empty() {
            return false;
        }
        let [a, b, c, d] = cell.spans;
        let need = (1u128 | u128::from(a.two) << 1) << a.lo;
        let s = self.side;
        for ib in b.indices() {
            for ic in c.indices() {
                for id in d.indices() {
                    let line = (ib as usize * s + ic as usize) * s + id as usize;
                    debug_assert!(line < self.rows.len(), "line {line} off the grid");
                    if self.rows.get(line).is_none_or(|&r| r & need != need) {
                        return true;
                    }
                }
            }
        }
        false
    }
}

/// Relative margin of the dead-state screen ([`Sweeper::dead_screen`]) on
/// the reach radius, far above the rounding of either computation.
const SCREEN_MARGIN: f64 = 1e-7;
/// Slack of the dead-state screen in r_cp cells.
const SCREEN_SLACK_CELLS: f64 = 1e-6;

/// One (theta_cp, swing) row of [`Sweeper::dead_screen`] as a
/// [`crate::simd::Kernel`]: the r_cp bits of the row that some input may
/// keep alive.
struct ScreenRow<'a> {
    /// `R(theta_cp) (along, across)`: the CoP part of the touchdown ICP,
    /// scaled by `1 - g`, m.
    cop_xy: (f64, f64),
    /// `e(theta_cp) = (cos, sin)`.
    e: (f64, f64),
    /// Reach widening per unit `|1 - g|` (E1's spread of choices), m.
    spread: f64,
    /// (r_cp,min, 1 / r_cp spacing, M) of the r_cp axis.
    cells: (f64, f64, f64),
    /// The bits of every r_cp index.
    all: u128,
    growth: &'a [f64],
    ux: &'a [f64],
    uy: &'a [f64],
    /// Per input: the reach radius, m.
    reach: &'a [f64],
}

/// Inputs of a [`ScreenRow`] taken at once: the interval ends of a block
/// are formed in a loop the compiler vectorises, its bits after.
const SCREEN_BLOCK: usize = 64;

impl crate::simd::Kernel for ScreenRow<'_> {
    type Output = u128;
    #[inline(always)]
    fn run(self) -> u128 {
        let ScreenRow {
            cop_xy: (tx, ty),
            e: (ct, st),
            spread,
            cells: (r_min, inv_h, mf),
            all,
            growth,
            ux,
            uy,
            reach,
        } = self;
        let n = growth.len().min(ux.len()).min(uy.len()).min(reach.len());
        let (mut lo, mut hi) = ([0.0f64; SCREEN_BLOCK], [0.0f64; SCREEN_BLOCK]);
        let mut alive = 0u128;
        for start in (0..n).step_by(SCREEN_BLOCK) {
            let end = (start + SCREEN_BLOCK).min(n);
            let mut bad = false;
            let block = growth[start..end]
                .iter()
                .zip(&ux[start..end])
                .zip(&uy[start..end])
                .zip(&reach[start..end])
                .zip(lo.iter_mut().zip(hi.iter_mut()));
            for ((((&g, &ux), &uy), &reach), (lo, hi)) in block {
                let (px, py) = ((1.0 - g) * tx - ux, (1.0 - g) * ty - uy);
                // |P + t e|^2 <= reach^2, t = r_cp g
                let pe = px * ct + py * st;
                let reach = reach + spread * (1.0 - g).abs();
                let disc = pe * pe - (px * px + py * py) + reach * reach;
                let root = disc.sqrt();
                // r_cp = t / g (one division; products elsewhere, their
                // rounding far inside the slack)
                let inv_g = 1.0 / g;
                let q_lo = ((-pe - root) * inv_g - r_min) * inv_h - SCREEN_SLACK_CELLS;
                let q_hi = ((-pe + root) * inv_g - r_min) * inv_h + SCREEN_SLACK_CELLS;
                let hits = disc >= 0.0;
                // a growth or interval that is not a number keeps the whole
                // row alive
                bad |= !(g.is_finite() & (g > 0.0) & !disc.is_nan())
                    | (hits & !(q_lo.is_finite() & q_hi.is_finite()));
                // integers in [0, M] where it hits (an empty interval has
                // lo > hi; so has one wholly below 0 or above M, once
                // clamped)
                *lo = if hits { q_lo.max(0.0).ceil() } else { 1.0 };
                *hi = if hits { q_hi.min(mf).floor() } else { 0.0 };
            }
            if bad {
                return all;
            }
            for (&lo, &hi) in lo.iter().zip(&hi).take(end - start) {
                if lo <= hi {
                    let (lo, hi) = (lo as u32, hi as u32);
                    let width = hi - lo + 1;
                    let bits = if width >= 128 {
                        u128::MAX
                    } else {
                        (1u128 << width) - 1
                    };
                    alive |= bits << lo;
                }
            }
            if alive == all {
                return all;
            }
        }
        alive
    }
}

impl<'p> Sweeper<'p> {
    /// A table of the grid states that certainly have no input leading
    /// into P0 or into the domain ([`DEAD`]; all others [`PENDING`]):
    /// uncapturable from the start, so that level 1 skips them and drops
    /// every code whose surrounding set touches one.
    ///
    /// For a grid state (r_cp, theta_cp, swing), CoP choice (along, across)
    /// and landing u with growth g, the touchdown ICP (old support frame)
    /// is affine in r_cp: `T(r_cp) = (1 - g) R(theta_cp) (along, across) +
    /// r_cp g e(theta_cp)` (model.md section 10, E1; the paper's choice is (w, 0),
    /// and at r_cp = w, the axis' start, both of its formulas give w), and
    /// the reset ICP's radius is `|T - u|`. The step can avoid L = inf only
    /// where `|T - u|` is at most the candidate's reach (r_cp,max, or r_u +
    /// w for the capsule P0: `dead_r2`), an interval of r_cp; the screen
    /// marks every grid r_cp in it (for every input: one without swing
    /// spans leaves the domain but may reach P0, so its reach is P0's
    /// `p0_outer_r2`; with E1's choices, once per input for the CoP at the
    /// foot's centre with the reach widened by `|1 - g| w`, which bounds
    /// every choice), widened by [`SCREEN_MARGIN`] and
    /// [`SCREEN_SLACK_CELLS`], as possibly alive. Costs `(M+1)^3` rows of
    /// the inputs, a (M+1)-th of level 1. With double support (E2) the
    /// domain test is on the lift-off ICP, which is not affine: no state
    /// is screened.
    pub(super) fn dead_screen(&self) -> Screen {
        let grid = self.problem.grid();
        let model = self.problem.model();
        let n = grid.state_count();
        let s = self.side;
        if model.double_support_s() > 0.0 || s > 128 {
            return Screen::everything_alive(n, s);
        }
        let mut rows = self.screen_rows(None);
        let s3 = s * s * s;
        if let super::sweeper::RowKind::Sole { .. } = self.kind {
            // a sole's balanced states are level 0, never dead: a surrounding
            // set may hold them
            for idx in (0..n).filter(|&i| self.balanced[i] == 0) {
                rows[idx % s3] |= 1u128 << (idx / s3);
            }
        }
        let table = (0..n)
            .into_par_iter()
            .map(|idx| {
                if rows[idx % s3] >> (idx / s3) & 1 == 1 {
                    PENDING
                } else {
                    DEAD
                }
            })
            .collect();
        Screen {
            table,
            rows,
            side: s,
        }
    }

    /// The bits of [`Screen::rows`] ([`Sweeper::dead_screen`], M < 128),
    /// each row a [`ScreenRow`] run on `isa` (`None`: the widest this CPU
    /// has).
    fn screen_rows(&self, isa: Option<crate::simd::Isa>) -> Vec<u128> {
        let grid = self.problem.grid();
        let model = self.problem.model();
        let s = self.side;
        let ax_r = grid.axes()[0];
        let (r_min, inv_h, m) = (ax_r.min(), 1.0 / ax_r.spacing(), grid.m());
        let all = if s == 128 {
            u128::MAX
        } else {
            (1u128 << s) - 1
        };
        // (along, spread): the paper's choice on a disk, w along theta_cp
        // (the CoP on the ICP's ray, T affine in r_cp); otherwise (E1's
        // choices, a shape whose nearest CoP leaves the ray) every CoP lies
        // within the foot's outer radius w_out, |c| <= w_out, so every
        // touchdown ICP lies within |1 - g| w_out of the CoP-at-centre one:
        // one test with the reach widened by that
        let (along, spread) = match *model.foot() {
            FootShape::Disk { radius_m } if self.kind.choices() == 1 => (radius_m, 0.0),
            ref foot => (0.0, foot.outer_radius_m() * (1.0 + SCREEN_MARGIN)),
        };
        // an input without swing spans leaves the domain: only P0 counts
        let reach: Vec<f64> = (0..self.inputs)
            .map(|j| match self.swing_next[j] {
                Some(_) => self.dead_r2[j],
                None => self.p0_outer_r2[j],
            })
            .map(|r2| r2.sqrt() * (1.0 + SCREEN_MARGIN))
            .collect();
        // per (theta_cp, swing) row, a bit per r_cp index: possibly alive
        (0..s * s * s)
            .into_par_iter()
            .map(|bcd| {
                let (b, cd) = (bcd / (s * s), bcd % (s * s));
                let (ct, st) = (self.cos_theta[b], self.sin_theta[b]);
                let row = ScreenRow {
                    // the touchdown ICP's CoP part, R(theta_cp) (along, 0)
                    cop_xy: (along * ct, along * st),
                    e: (ct, st),
                    spread,
                    cells: (r_min, inv_h, f64::from(m)),
                    all,
                    growth: &self.growth[cd * self.inputs..(cd + 1) * self.inputs],
                    ux: &self.ux,
                    uy: &self.uy,
                    reach: &reach,
                };
                match isa {
                    Some(isa) => crate::simd::run_on(isa, row),
                    None => crate::simd::run(row),
                }
            })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::grid::AxisSpan;
    use crate::problem::Successor;
    use crate::simd::Isa;
    use crate::{Config, Problem, ZeroStep};

    /// The dead-state screen is sound: every state it marks dead has every
    /// input (landing and CoP choice) leading outside the domain by the
    /// exact step map (none reaches P0 either), for both P0s, E1 choices,
    /// an asymmetric fan and a fan no step keeps the swing foot in; and it
    /// is sharp: it finds almost every such state.
    #[test]
    fn dead_screen_marks_only_states_whose_every_step_leaves() {
        let mut configs = Vec::new();
        for zero_step in [ZeroStep::Disk, ZeroStep::Capsule] {
            let mut c = Config::nao_paper();
            c.analysis.grid = 8;
            c.analysis.zero_step = zero_step;
            configs.push(c.clone());
            c.analysis.cop = crate::config::CopConfig {
                rings: 2,
                directions: 3,
            };
            configs.push(c.clone());
            c.analysis.cop = crate::config::CopConfig::default();
            c.analysis.grid = 7;
            c.robot.theta_f_min_deg = 25.0;
            c.robot.theta_f_max_deg = 150.0;
            configs.push(c.clone());
            // a narrow fan where no grid input keeps the swing foot in it,
            // so that only steps into P0 keep states alive
            c.robot.foot_radius_m = 0.02;
            c.robot.swing_speed_mps = 0.5;
            c.robot.min_step_duration_s = 0.0;
            c.robot.step_length_min_m = 0.06;
            c.robot.step_length_max_m = 0.11;
            c.robot.theta_f_min_deg = 5.0;
            c.robot.theta_f_max_deg = 45.0;
            c.analysis.icp_max_m = 0.18;
            c.analysis.grid = 3;
            configs.push(c);
        }
        for c in configs {
            let p = Problem::new(&c).unwrap();
            let sweeper = Sweeper::new(&p);
            let full = sweeper.dead_screen();
            let grid = p.grid();
            // the line bits agree with the table on every surrounding set
            for idx in 0..grid.state_count() {
                let lo = grid.state_coords(idx);
                for twos in 0..16u32 {
                    let spans: [AxisSpan; 4] = std::array::from_fn(|i| AxisSpan {
                        lo: lo[i] as u16,
                        two: twos >> i & 1 == 1 && lo[i] < grid.m(),
                    });
                    let cell = Cell { spans };
                    assert_eq!(
                        full.touches_dead(&cell),
                        grid.first_level_above(&cell, &full.table, PENDING)
                            .is_some(),
                        "{cell:?}"
                    );
                }
            }
            let screen = full.table;
            let choices = p.model().cop_choices().len();
            let (mut screened, mut all_outside) = (0, 0);
            for (idx, &mark) in screen.iter().enumerate() {
                let x = grid.state(idx);
                let outside = (0..grid.input_count()).all(|j| {
                    // Outside: neither P0 nor the domain
                    (0..choices)
                        .all(|q| p.successor_cop(&x, grid.input(j), q) == Successor::Outside)
                });
                all_outside += outside as usize;
                if mark == DEAD {
                    screened += 1;
                    assert!(
                        outside,
                        "{:?} state {idx} screened but has a step inside",
                        c.analysis
                    );
                }
            }
            // the narrow fan's states live only by the capsule, which the
            // screen bounds by a disk: less sharp there
            let sharp = if c.analysis.grid == 3 { 0.5 } else { 0.9 };
            assert!(
                screened as f64 >= sharp * all_outside as f64,
                "{:?}: screened {screened} of {all_outside}",
                c.analysis
            );
        }
    }

    /// The screen's rows on every instruction set equal a plain loop over
    /// the inputs, one at a time with the checks in the order of the
    /// derivation ([`Sweeper::dead_screen`]'s doc), for the paper's CoP, E1
    /// and a grid where rows stop early with every bit set.
    #[test]
    fn screen_rows_equal_a_plain_loop_on_every_instruction_set() {
        fn plain_rows(sw: &Sweeper<'_>) -> Vec<u128> {
            let model = sw.problem.model();
            let grid = sw.problem.grid();
            let (w, s, m) = (model.foot_radius_m(), sw.side, grid.m());
            let ax_r = grid.axes()[0];
            let (r_min, h) = (ax_r.min(), ax_r.spacing());
            let (along, spread) = if model.cop_choices().len() == 1 {
                (w, 0.0)
            } else {
                (0.0, w * (1.0 + SCREEN_MARGIN))
            };
            let all = (1u128 << s) - 1;
            let mut rows = Vec::new();
            for b in 0..s {
                let (ct, st) = (sw.cos_theta[b], sw.sin_theta[b]);
                'row: for cd in 0..s * s {
                    let mut alive = 0u128;
                    for j in 0..sw.inputs {
                        let g = sw.growth[cd * sw.inputs + j];
                        let reach2 = if sw.swing_next[j].is_some() {
                            sw.dead_r2[j]
                        } else {
                            sw.p0_outer_r2[j]
                        };
                        let reach =
                            reach2.sqrt() * (1.0 + SCREEN_MARGIN) + spread * (1.0 - g).abs();
                        let px = (1.0 - g) * (along * ct) - sw.ux[j];
                        let py = (1.0 - g) * (along * st) - sw.uy[j];
                        let pe = px * ct + py * st;
                        let disc = pe * pe - (px * px + py * py) + reach * reach;
                        assert!(g.is_finite() && g > 0.0 && !disc.is_nan());
                        if disc < 0.0 {
                            continue;
                        }
                        let inv_g = 1.0 / g;
                        let lo =
                            ((-pe - disc.sqrt()) * inv_g - r_min) * (1.0 / h) - SCREEN_SLACK_CELLS;
                        let hi =
                            ((-pe + disc.sqrt()) * inv_g - r_min) * (1.0 / h) + SCREEN_SLACK_CELLS;
                        for i in 0..=m {
                            if lo <= f64::from(i) && f64::from(i) <= hi {
                                alive |= 1 << i;
                            }
                        }
                        if alive == all {
                            rows.push(all);
                            continue 'row;
                        }
                    }
                    rows.push(alive);
                }
            }
            rows
        }
        // rows with every bit set (found early) and with some bits clear
        let mut counts = [0usize; 2];
        for (m, rings, fmin) in [(8, 1, 20.0), (8, 2, 20.0), (11, 1, 35.0), (5, 1, 20.0)] {
            let mut c = Config::nao_paper();
            c.analysis.grid = m;
            c.analysis.cop.rings = rings;
            c.robot.theta_f_min_deg = fmin;
            let p = Problem::new(&c).unwrap();
            let sweeper = Sweeper::new(&p);
            let want = plain_rows(&sweeper);
            for isa in [Isa::Baseline, Isa::Avx2, Isa::Avx512] {
                assert_eq!(sweeper.screen_rows(Some(isa)), want, "M = {m}, {isa:?}");
            }
            let all = (1u128 << sweeper.side) - 1;
            for r in want {
                counts[usize::from(r != all)] += 1;
            }
        }
        assert!(counts.iter().all(|&c| c > 10), "{counts:?}");
    }

    /// One input's screen row is the set of grid radii whose touchdown ICP
    /// is within the input's reach (by distance, away from the boundary),
    /// on every instruction set; inputs that are not numbers keep the row
    /// alive, intervals beside the axis keep nothing.
    #[test]
    fn screen_row_of_one_input_is_its_reach_interval() {
        let (r_min, h, m) = (0.05, 0.01, 20u32);
        let all = (1u128 << (m + 1)) - 1;
        let row = |g: f64, u: [f64; 2], reach: f64, spread: f64, theta: f64, along: f64| {
            let (c, s) = (theta.cos(), theta.sin());
            let bits: Vec<u128> = [Isa::Baseline, Isa::Avx2, Isa::Avx512]
                .into_iter()
                .map(|isa| {
                    crate::simd::run_on(
                        isa,
                        ScreenRow {
                            cop_xy: (along * c, along * s),
                            e: (c, s),
                            spread,
                            cells: (r_min, 1.0 / h, f64::from(m)),
                            all,
                            growth: &[g],
                            ux: &[u[0]],
                            uy: &[u[1]],
                            reach: &[reach],
                        },
                    )
                })
                .collect();
            assert!(bits.iter().all(|&b| b == bits[0]), "{bits:?}");
            bits[0]
        };
        let mut next = {
            let mut state = 11u64;
            move || {
                state = state.wrapping_mul(6364136223846793005).wrapping_add(1);
                (state >> 11) as f64 / (1u64 << 53) as f64
            }
        };
        let (mut partial, mut empty) = (0, 0);
        for _ in 0..3000 {
            let g = 1.01 + 2.0 * next();
            let u = [0.6 * next() - 0.3, 0.6 * next() - 0.3];
            let reach = 0.01 + 0.3 * next();
            let spread = if next() < 0.5 { 0.0 } else { 0.02 };
            let theta = 6.2 * next();
            let along = if next() < 0.5 { 0.0 } else { 0.05 };
            let bits = row(g, u, reach, spread, theta, along);
            let (c, s) = (theta.cos(), theta.sin());
            let limit = reach + spread * (g - 1.0).abs();
            for i in 0..=m {
                // P + t e, t = r_cp g
                let t = (r_min + f64::from(i) * h) * g;
                let p = [
                    (1.0 - g) * along * c - u[0] + t * c,
                    (1.0 - g) * along * s - u[1] + t * s,
                ];
                let d = p[0].hypot(p[1]);
                let set = bits >> i & 1 == 1;
                if d < limit - 1e-7 {
                    assert!(set, "bit {i}: {d} within {limit}");
                } else if d > limit + 1e-7 {
                    assert!(!set, "bit {i}: {d} beyond {limit}");
                }
            }
            partial += usize::from(bits != 0 && bits != all);
            empty += usize::from(bits == 0);
        }
        assert!(
            partial > 500 && empty > 500,
            "{partial} partial, {empty} empty"
        );
        // not numbers: the whole row
        for g in [f64::NAN, 0.0, -1.5, f64::INFINITY, 1e-300] {
            assert_eq!(row(g, [0.1, 0.0], 0.2, 0.0, 0.3, 0.05), all, "g {g}");
        }
        // a growth that is not a positive number, also where the circle
        // misses the ray (a landing far off it)
        for g in [f64::NAN, 0.0, -1.5, f64::INFINITY] {
            assert_eq!(row(g, [5.0, 0.0], 0.2, 0.0, 0.3, 0.05), all, "g {g}");
        }
        // grid radii on the reach circle are kept, at both ends (the slack
        // covers the rounding of the ends): g = 1, theta = 0 and a landing
        // (c, 0) give the interval [c - reach, c + reach] of r_cp
        for (lo, hi) in [(3u32, 13u32), (0, 20), (7, 9), (1, 2), (12, 18)] {
            let c = r_min + f64::from(lo + hi) / 2.0 * h;
            let reach = f64::from(hi - lo) / 2.0 * h;
            let want = ((1u128 << (hi - lo + 1)) - 1) << lo;
            assert_eq!(
                row(1.0, [c, 0.0], reach, 0.0, 0.0, 0.0),
                want,
                "{lo}..={hi}"
            );
        }
        assert_eq!(row(1.5, [0.1, 0.0], f64::NAN, 0.0, 0.3, 0.05), all);
        // beside the axis, below r_cp,min and beyond r_cp,max: nothing
        assert_eq!(row(1.0 + 1e-9, [0.0, 0.0], 0.02, 0.0, 0.0, 0.0), 0);
        assert_eq!(row(1.5, [-1.0, 0.0], 0.1, 0.0, 0.0, 0.0), 0);
        assert_eq!(row(1.5, [1.0, 0.0], 0.1, 0.0, 0.0, 0.0), 0);
    }

    /// With double support (E2) the screen marks nothing (the domain test
    /// is on the lift-off ICP).
    #[test]
    fn dead_screen_is_off_with_double_support() {
        let mut c = Config::nao_paper();
        c.analysis.grid = 6;
        c.analysis.zero_step = ZeroStep::Capsule;
        c.robot.double_support_s = 0.05;
        let p = Problem::new(&c).unwrap();
        let screen = Sweeper::new(&p).dead_screen();
        assert!(screen.table.iter().all(|&l| l == PENDING));
        assert!(screen.rows.is_empty());
    }
}
