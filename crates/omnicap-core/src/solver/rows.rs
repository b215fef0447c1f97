//! One state's row of (CoP choice, landing) slots (model.md section 6.1):
//! the reset ICPs of every slot from the [`Sweeper`]'s tables, filled by
//! the row kernels ([`FillRow`], [`QuickFillRow`]), each slot's word
//! ([`WordRule`]: outside, captured, a surrounding set, or the exact
//! test) and [`Sweeper::successor`], the step's L-class.

use super::codes::{SPAN_BITS, unpack_spans};
use super::sweeper::{RowKind, Sweeper};
use crate::grid::{AxisSpan, Cell};
use crate::problem::Successor;

/// Per-thread scratch for one state's row of inputs: for every CoP choice
/// q (one for the paper's model) and grid landing j, at `q * inputs + j`.
#[derive(Debug, Default)]
pub(super) struct Row {
    /// cos and sin theta_cp of the row's state.
    pub(super) cos_theta: f64,
    pub(super) sin_theta: f64,
    /// Touchdown ICP `(a, b)` in the state's ICP frame ([`crate::Model::touchdown_ab`]).
    pub(super) r_hat: Vec<f64>,
    pub(super) across: Vec<f64>,
    pub(super) alpha: Vec<f64>,
    pub(super) beta: Vec<f64>,
    pub(super) r2: Vec<f64>,
    /// The reset ICP's approximate angle in theta_cp cells
    /// ([`crate::kernel::theta_cells_body`]); empty in
    /// [`RowKind::Choices`] rows.
    pub(super) theta: Vec<f64>,
    /// The slots that may not lead outside (`r2 <= dead_r2`; in
    /// [`RowKind::Words`] rows, those whose word is not [`WORD_OUTSIDE`]),
    /// in increasing order; empty in [`RowKind::Choices`] rows.
    pub(super) slots: Vec<u32>,
    /// In [`RowKind::Words`] rows, per slot: [`WORD_OUTSIDE`],
    /// [`WORD_CAPTURED`], [`WORD_CELL`] with the packed spans ([`pack_spans`](super::codes::pack_spans))
    /// of two-index spans in the low bits, or [`WORD_EXACT`].
    pub(super) words: Vec<u32>,
    /// In [`RowKind::Words`] rows: some slot's word is [`WORD_CAPTURED`].
    pub(super) captured: bool,
}

/// A slot's word ([`Row::words`]): the successor is outside.
pub(super) const WORD_OUTSIDE: u32 = 0;
/// A slot's word: the successor is captured (in P0).
pub(super) const WORD_CAPTURED: u32 = 1 << 16;
/// A slot's word: the successor is the surrounding set of two-index r_cp
/// and theta_cp spans packed in the word's low bits (the swing spans
/// follow from the landing).
pub(super) const WORD_CELL: u32 = 2 << 16;
/// A slot's word: only [`crate::Problem::classify_reset_cells`] decides.
pub(super) const WORD_EXACT: u32 = 3 << 16;
/// The kind bits of a word.
pub(super) const WORD_KIND: u32 = 3 << 16;

/// How a slot of [`RowKind::Words`] rows gets its word, with the
/// numbers copied out of the problem (so that a loop keeps them in
/// registers).
#[derive(Debug, Clone, Copy)]
struct WordRule {
    /// The disk foot's radius w, m ([`RowKind::Words`]): P0's test
    /// `|icp| < w` on the radius the row forms.
    w: f64,
    /// [`Sweeper`]'s `p0_inner_r2`.
    p0_inner_r2: f64,
    spans: crate::grid::QuickSpans,
}

impl WordRule {
    /// One lane of [`Sweeper::classify_row`]: the word of a slot whose reset
    /// ICP has squared radius `r2` and angle `qt` in theta_cp cells, for an
    /// input with `dead_r2` and `domain_r` ([`Sweeper`]'s fields); and
    /// whether it is [`WORD_CAPTURED`].
    #[inline(always)]
    fn word(self, r2: f64, qt: f64, dead_r2: f64, domain_r: f64) -> (u32, bool) {
        // the order of Sweeper::successor and Problem::classify_reset
        let r = r2.sqrt();
        let (quick, lo_r, lo_t) = self.spans.two_spans(r, qt);
        let far = r2 > dead_r2;
        let caught = !far & ((r2 < self.p0_inner_r2) | (r < self.w));
        // NaN is outside too
        let in_domain = r <= domain_r;
        let outside = far | (!caught & !in_domain);
        let spans = lo_r | 1 << SPAN_BITS | lo_t << (SPAN_BITS + 1) | 1 << (2 * SPAN_BITS + 1);
        let word = if outside {
            WORD_OUTSIDE
        } else if caught {
            WORD_CAPTURED
        } else if quick {
            WORD_CELL | spans
        } else {
            WORD_EXACT
        };
        (word, caught)
    }
}

/// [`Sweeper::fill_row`] as a [`crate::simd::Kernel`].
pub(super) struct FillRow<'s, 'p> {
    pub(super) sweeper: &'s Sweeper<'p>,
    pub(super) coords: [u32; 4],
    pub(super) row: &'s mut Row,
}

impl crate::simd::Kernel for FillRow<'_, '_> {
    // the rows come from the growth table: bound by memory traffic, where
    // AVX-512 measured slower than AVX2 (E1 at M = 20: 2.17 s against 1.95)
    const WIDEST: crate::simd::Isa = crate::simd::Isa::Avx2;
    type Output = ();
    #[inline(always)]
    fn run(self) {
        self.sweeper.fill_row_body(self.coords, self.row);
    }
}

/// [`Sweeper::fill_row`] of [`RowKind::Words`] rows as a
/// [`crate::simd::Kernel`]: their one pass (the angle's division, the
/// radius' square root and the words) is bound by arithmetic, where
/// AVX-512 pays (the paper's model at M = 40: 10.0 s against 12.6 s).
pub(super) struct QuickFillRow<'s, 'p>(FillRow<'s, 'p>);

impl crate::simd::Kernel for QuickFillRow<'_, '_> {
    type Output = ();
    #[inline(always)]
    fn run(self) {
        self.0.run();
    }
}

impl<'p> Sweeper<'p> {
    /// Fills `row` with the reset ICP `(alpha, beta)` and its squared radius
    /// for grid state `coords`, every CoP choice and every grid landing
    /// (eqs. 7-15 from the tables; branch-free loops the compiler
    /// vectorises).
    pub(super) fn fill_row(&self, coords: [u32; 4], row: &mut Row) {
        let kernel = FillRow {
            sweeper: self,
            coords,
            row,
        };
        match self.kind {
            RowKind::Words { .. } => crate::simd::run(QuickFillRow(kernel)),
            RowKind::Paper | RowKind::Choices { .. } | RowKind::Sole { .. } => {
                crate::simd::run(kernel)
            }
        }
    }

    /// The body of [`Sweeper::fill_row`]: the reset rows, the angles in
    /// theta_cp cells of their ICPs and the slots that may not lead
    /// outside.
    #[inline(always)]
    fn fill_row_body(&self, coords: [u32; 4], row: &mut Row) {
        let model = self.problem.model();
        let r_cp = self.r_cp[coords[0] as usize];
        let c = self.cos_theta[coords[1] as usize];
        let s = self.sin_theta[coords[1] as usize];
        let growth = self.growth_row(coords);
        (row.cos_theta, row.sin_theta) = (c, s);
        let len = self.inputs * self.kind.choices();
        for v in [
            &mut row.r_hat,
            &mut row.across,
            &mut row.alpha,
            &mut row.beta,
            &mut row.r2,
        ] {
            v.resize(len, 0.0);
        }
        let n = self.inputs;
        if let RowKind::Sole { count, .. } = self.kind {
            let icp = [r_cp * c, r_cp * s];
            for q in 0..count {
                // choice 0: the sole point nearest the ICP
                let cop = model.sole_cop_xy(icp, c, s, q);
                self.sole_row(cop, icp, growth, q * n..(q + 1) * n, row);
            }
            self.finish_row(row);
            return;
        }
        if let RowKind::Words { foot_m } = self.kind {
            // one pass: reset ICPs, their angles and the slots' words
            self.quick_row(
                crate::kernel::touchdown_gain_base(r_cp, model.foot()),
                (c, s),
                growth,
                foot_m,
                row,
            );
            self.compact_slots(row);
            return;
        }
        for (q, choice) in model.cop_choices().iter().enumerate() {
            let out = crate::kernel::ResetSlices {
                r_hat: &mut row.r_hat[q * n..(q + 1) * n],
                across: &mut row.across[q * n..(q + 1) * n],
                alpha: &mut row.alpha[q * n..(q + 1) * n],
                beta: &mut row.beta[q * n..(q + 1) * n],
                r2: &mut row.r2[q * n..(q + 1) * n],
            };
            if q == 0 {
                crate::kernel::reset_row(
                    crate::kernel::touchdown_gain_base(r_cp, model.foot()),
                    (c, s),
                    growth.iter().copied(),
                    &self.ux,
                    &self.uy,
                    out,
                );
            } else {
                crate::kernel::reset_row_cop(
                    r_cp,
                    *choice,
                    (c, s),
                    growth.iter().copied(),
                    &self.ux,
                    &self.uy,
                    out,
                );
            }
        }
        self.finish_row(row);
    }

    /// One CoP choice's part `slots` of a [`RowKind::Sole`] row (the
    /// sizes set by the caller), the CoP held at `cop`: the touchdown ICP
    /// `cop + (icp - cop) g` of [`crate::Model::held_cop_icp`] in `r_hat`
    /// (x) and `across` (y), bit for bit, and its reset (model.md section
    /// 3.3), in a branch-free loop.
    #[inline(always)]
    fn sole_row(
        &self,
        cop: [f64; 2],
        icp: [f64; 2],
        growth: &[f64],
        slots: std::ops::Range<usize>,
        row: &mut Row,
    ) {
        let out = crate::kernel::ResetSlices {
            r_hat: &mut row.r_hat[slots.clone()],
            across: &mut row.across[slots.clone()],
            alpha: &mut row.alpha[slots.clone()],
            beta: &mut row.beta[slots.clone()],
            r2: &mut row.r2[slots],
        };
        crate::kernel::reset_row_sole(cop, icp, growth.iter().copied(), &self.ux, &self.uy, out);
    }

    /// From a row's reset ICPs: their angles in theta_cp cells and the
    /// slots that may not lead outside (branch-free).
    #[inline(always)]
    fn finish_row(&self, row: &mut Row) {
        row.theta.clear();
        row.slots.clear();
        let words_foot_m = match self.kind {
            // E1's rows are classified sparsely (landing by landing, the
            // first capture ends the state): their angles are formed where
            // needed, and they keep no slot list
            kind if kind.by_landing() => return,
            RowKind::Words { foot_m } => Some(foot_m),
            _ => None,
        };
        row.theta.extend_from_slice(&row.alpha);
        crate::kernel::theta_cells_body(
            &mut row.theta,
            &row.beta,
            self.problem.grid().inv_theta_spacing(),
        );
        if let Some(foot_m) = words_foot_m {
            self.classify_row(row, foot_m);
            self.compact_slots(row);
            return;
        }
        // one CoP choice: slot k is landing k
        row.slots.resize(row.r2.len(), 0);
        let mut kept = 0;
        for (k, (r2, dead)) in row.r2.iter().zip(&self.dead_r2).enumerate() {
            row.slots[kept] = k as u32;
            kept += usize::from(r2 <= dead);
        }
        row.slots.truncate(kept);
    }

    /// [`Row::slots`] from [`Row::words`]: those not [`WORD_OUTSIDE`].
    #[inline(always)]
    fn compact_slots(&self, row: &mut Row) {
        row.slots.clear();
        row.slots.resize(row.words.len(), 0);
        let mut kept = 0;
        for (k, &word) in row.words.iter().enumerate() {
            row.slots[kept] = k as u32;
            kept += usize::from(word != WORD_OUTSIDE);
        }
        row.slots.truncate(kept);
    }

    /// The rows of [`RowKind::Words`] in one pass (the sizes set by
    /// the caller): what [`crate::kernel::reset_row`], then
    /// [`crate::kernel::theta_cells_body`] and [`Sweeper::classify_row`]
    /// write, bit for bit, lane by lane (the touchdown ICP's `across` stays
    /// 0, as the paper's CoP has it).
    #[inline(always)]
    fn quick_row(
        &self,
        gain_base: (f64, f64),
        cs: (f64, f64),
        growth: &[f64],
        foot_m: f64,
        row: &mut Row,
    ) {
        let inv_spacing = self.problem.grid().inv_theta_spacing();
        row.theta.resize(row.r2.len(), 0.0);
        row.words.resize(row.r2.len(), WORD_OUTSIDE);
        let mut captured = false;
        let words = self.word_rule(foot_m);
        let lanes = growth
            .iter()
            .zip(self.ux.iter().zip(&self.uy))
            .zip(self.dead_r2.iter().zip(&self.domain_r))
            .zip(row.r_hat.iter_mut().zip(&mut row.alpha))
            .zip(row.beta.iter_mut().zip(&mut row.r2))
            .zip(row.theta.iter_mut().zip(&mut row.words));
        for (
            ((((&g, (&ux, &uy)), (&dead_r2, &domain_r)), (r_hat, alpha)), (beta, r2)),
            (theta, word),
        ) in lanes
        {
            let [rh, a, b, rr] = crate::kernel::reset_lane(gain_base, cs, g, [ux, uy]);
            let qt = crate::kernel::theta_cells_lane(a, b, inv_spacing);
            let (w, caught) = words.word(rr, qt, dead_r2, domain_r);
            [*r_hat, *alpha, *beta, *r2, *theta] = [rh, a, b, rr, qt];
            *word = w;
            captured |= caught;
        }
        row.captured = captured;
    }

    /// [`Row::words`] and [`Row::captured`] of a row of the paper's model
    /// with the disk P0 ([`RowKind::Words`], disk radius `foot_m`): what
    /// [`Sweeper::successor`] decides for each slot, in one branch-free
    /// loop, wherever it decides by comparisons alone (the squared radius
    /// against the input's reach and P0's inner bound, the radius against
    /// the foot, r_cp,max and the input's swing domain, and
    /// [`crate::Grid::quick_two_spans`]); [`WORD_EXACT`] elsewhere.
    #[inline(always)]
    fn classify_row(&self, row: &mut Row, foot_m: f64) {
        row.words.resize(row.r2.len(), WORD_OUTSIDE);
        let mut captured = false;
        let words = self.word_rule(foot_m);
        let lanes = row
            .words
            .iter_mut()
            .zip(row.r2.iter().zip(&row.theta))
            .zip(self.dead_r2.iter().zip(&self.domain_r));
        for ((word, (&r2, &qt)), (&dead_r2, &domain_r)) in lanes {
            let (w, caught) = words.word(r2, qt, dead_r2, domain_r);
            *word = w;
            captured |= caught;
        }
        row.captured = captured;
    }

    /// The numbers of [`WordRule::word`] for this sweeper's
    /// [`RowKind::Words`] rows (disk radius `foot_m`).
    #[inline]
    fn word_rule(&self, foot_m: f64) -> WordRule {
        WordRule {
            w: foot_m,
            p0_inner_r2: self.p0_inner_r2,
            spans: self.problem.grid().quick_spans(),
        }
    }

    /// [`crate::Problem::successor`] of the row's state for row slot `k = q *
    /// inputs + j` (CoP choice q, grid landing j). Quick decisions on the
    /// squared radius are taken only where they are certain; everything else
    /// goes through [`crate::Problem::classify_reset`].
    #[inline]
    pub(super) fn successor(&self, row: &Row, k: usize) -> Successor {
        // (no division for the paper's single choice: this is the hot path)
        let j = if self.kind.by_landing() {
            k % self.inputs
        } else {
            k
        };
        let r2 = row.r2[k];
        if r2 > self.dead_r2[j] {
            return Successor::Outside;
        }
        if r2 < self.p0_inner_r2 {
            return Successor::Captured;
        }
        let touchdown = match self.kind {
            // a sole's row holds the touchdown ICP's (x, y)
            RowKind::Sole { .. } => {
                crate::model::TouchdownIcp::from_xy([row.r_hat[k], row.across[k]])
            }
            _ => crate::model::TouchdownIcp::from_rotated(
                row.r_hat[k],
                row.across[k],
                row.cos_theta,
                row.sin_theta,
            ),
        };
        self.problem.classify_reset_cells(
            [row.alpha[k], row.beta[k]],
            touchdown,
            [self.ux[j], self.uy[j]],
            self.swing_next[j],
            row.theta.get(k).copied(),
        )
    }

    /// Row slots `q * inputs + j` that may not lead outside, in increasing
    /// order.
    #[inline]
    pub(super) fn candidates<'r>(&'r self, row: &'r Row) -> impl Iterator<Item = usize> + 'r {
        // E1's rows keep no slot list ([`Sweeper::finish_row`]): filtered here
        let many = self.kind.by_landing().then(|| {
            row.r2
                .iter()
                .enumerate()
                .filter(|&(k, r2)| *r2 <= self.dead_r2[k % self.inputs])
                .map(|(k, _)| k)
        });
        row.slots
            .iter()
            .map(|&k| k as usize)
            .chain(many.into_iter().flatten())
    }

    #[inline]
    fn growth_row(&self, coords: [u32; 4]) -> &[f64] {
        let s = coords[2] as usize * self.side + coords[3] as usize;
        &self.growth[s * self.inputs..(s + 1) * self.inputs]
    }

    /// The surrounding set of a code: landing `j`, packed r_cp and
    /// theta_cp spans.
    #[inline]
    pub(super) fn decode(&self, j: usize, spans: u16) -> Cell {
        let [a, b] = unpack_spans(spans);
        // Codes are only made for inputs whose swing spans exist.
        let swing = self.swing_next[j];
        debug_assert!(
            swing.is_some(),
            "code {spans:#x} for input {j} without swing spans"
        );
        let [c, d] = swing.unwrap_or([AxisSpan { lo: 0, two: false }; 2]);
        Cell {
            spans: [a, b, c, d],
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Problem;
    use crate::grid::AxisSpan;
    use crate::problem::PRUNE_MARGIN;
    use crate::simd::Isa;
    use crate::solver::codes::{SPANS_MASK, pack_spans};
    use crate::{Config, ZeroStep};

    fn sweeper_problem(zero_step: ZeroStep) -> Problem {
        let mut c = Config::nao_paper();
        c.analysis.grid = 8;
        c.analysis.zero_step = zero_step;
        Problem::new(&c).unwrap()
    }

    /// A row holding the reset ICP `(r cos phi, r sin phi)` for every input,
    /// and for input `j` the same point in its old support frame.
    fn row_at(sweeper: &Sweeper<'_>, r: f64, phi: f64, j: usize) -> Row {
        let (a, b) = (r * phi.cos(), r * phi.sin());
        let old = [a + sweeper.ux[j], sweeper.uy[j] - b];
        let r_old = old[0].hypot(old[1]);
        let mut row = Row {
            cos_theta: old[0] / r_old,
            sin_theta: old[1] / r_old,
            r_hat: vec![r_old; sweeper.inputs],
            across: vec![0.0; sweeper.inputs],
            alpha: vec![a; sweeper.inputs],
            beta: vec![b; sweeper.inputs],
            r2: vec![a * a + b * b; sweeper.inputs],
            ..Row::default()
        };
        sweeper.finish_row(&mut row);
        row
    }

    /// Radii at and just beyond `r`: the exact value, a few ulps either side,
    /// inside the pruning band and just outside it.
    fn around(r: f64) -> Vec<f64> {
        let mut v = vec![r, r.next_up(), r.next_down()];
        for rel in [1e-12, 0.5 * PRUNE_MARGIN, 2.0 * PRUNE_MARGIN, 1e-6] {
            v.push(r * (1.0 + rel));
            v.push(r * (1.0 - rel));
        }
        v
    }

    /// The quick decisions on the squared radius (`p0_inner_r2`, `dead_r2`,
    /// the `candidates` filter) agree with the exact test
    /// [`Problem::classify_reset`] at and just beyond every threshold: the
    /// foot radius w, r_cp,max and (capsule) r_u + w, for every grid input
    /// and a spread of directions (the previous support foot's included).
    #[test]
    fn quick_decisions_agree_with_exact_test_at_every_threshold() {
        for zero_step in [ZeroStep::Disk, ZeroStep::Capsule] {
            let problem = sweeper_problem(zero_step);
            let sweeper = Sweeper::new(&problem);
            let w = problem.model().foot_radius_m();
            let r_max = problem.model().icp_max_m();
            let mut checked = [0usize; 3];
            for j in 0..sweeper.inputs {
                let u = [sweeper.ux[j], sweeper.uy[j]];
                let r_u = u[0].hypot(u[1]);
                // the previous support foot lies at (-u_x, u_y) in the new frame
                let back = u[1].atan2(-u[0]);
                let mut radii = around(w);
                radii.extend(around(r_max));
                radii.extend(around(r_u + w));
                for &r in &radii {
                    for phi in [0.0, 0.7, 2.0, 3.5, 5.1, back] {
                        let row = row_at(&sweeper, r, phi, j);
                        let touchdown = crate::model::TouchdownIcp {
                            r_m: row.r_hat[j],
                            cos_theta: row.cos_theta,
                            sin_theta: row.sin_theta,
                        };
                        let exact = problem.classify_reset(
                            [row.alpha[j], row.beta[j]],
                            touchdown,
                            u,
                            sweeper.swing_next[j],
                        );
                        assert_eq!(
                            sweeper.successor(&row, j),
                            exact,
                            "{zero_step:?} input {j} r {r:e} phi {phi}"
                        );
                        let kept = sweeper.candidates(&row).any(|k| k == j);
                        if !kept {
                            assert_eq!(exact, Successor::Outside, "input {j} r {r:e}");
                        }
                        let words = matches!(sweeper.kind, RowKind::Words { .. });
                        assert_eq!(words, zero_step == ZeroStep::Disk);
                        if words {
                            assert_word_agrees(&sweeper, &row, j, &exact);
                        }
                        checked[match exact {
                            Successor::Captured => 0,
                            Successor::Outside => 1,
                            Successor::Cell(_) => 2,
                        }] += 1;
                    }
                }
            }
            assert!(checked.iter().all(|&n| n > 0), "{zero_step:?} {checked:?}");
        }
    }

    /// Slot `k`'s word in a [`RowKind::Words`] row says what
    /// `exact` (its successor) is, unless it leaves the slot to the exact
    /// test; returns the word's kind.
    fn assert_word_agrees(sweeper: &Sweeper<'_>, row: &Row, k: usize, exact: &Successor) -> u32 {
        let word = row.words[k];
        let kind = word & WORD_KIND;
        // with the disk P0 every capture and every step outside is decided
        // by the comparisons (the r_cp axis is [w, r_cp,max]); only the
        // spans may be left to the exact test
        match exact {
            Successor::Captured => assert_eq!(kind, WORD_CAPTURED, "slot {k}"),
            Successor::Outside => assert_eq!(kind, WORD_OUTSIDE, "slot {k}"),
            Successor::Cell(_) => assert!(kind == WORD_CELL || kind == WORD_EXACT, "slot {k}"),
        }
        match kind {
            WORD_OUTSIDE => assert_eq!(*exact, Successor::Outside, "slot {k}"),
            WORD_CAPTURED => assert_eq!(*exact, Successor::Captured, "slot {k}"),
            WORD_CELL => {
                let cell = sweeper.decode(k, word as u16 & SPANS_MASK);
                assert!(cell.spans[0].two && cell.spans[1].two, "slot {k}");
                assert_eq!(*exact, Successor::Cell(cell), "slot {k}");
            }
            _ => assert_eq!(word, WORD_EXACT, "slot {k}"),
        }
        assert_eq!(
            row.slots.contains(&(k as u32)),
            kind != WORD_OUTSIDE,
            "slot {k}"
        );
        kind
    }

    /// On whole rows of the paper's model with the disk P0, every slot's
    /// word agrees with [`Sweeper::successor`], the row's `captured` with
    /// its slots, and most slots are decided without the exact test; the
    /// other models keep no words.
    #[test]
    fn row_words_agree_with_the_successor() {
        for m in [8, 21] {
            let mut config = Config::nao_paper();
            config.analysis.grid = m;
            let problem = Problem::new(&config).unwrap();
            let sweeper = Sweeper::new(&problem);
            assert_eq!(
                sweeper.kind,
                RowKind::Words {
                    foot_m: problem.model().foot_radius_m()
                }
            );
            let mut row = Row::default();
            let mut kinds = [0usize; 4];
            let mut captured_rows = 0;
            for idx in (0..problem.grid().state_count()).step_by(97) {
                let coords = problem.grid().state_coords(idx);
                sweeper.fill_row(coords, &mut row);
                // every instruction set gives the same row
                for isa in [Isa::Baseline, Isa::Avx2, Isa::Avx512] {
                    let mut other = Row::default();
                    let kernel = FillRow {
                        sweeper: &sweeper,
                        coords,
                        row: &mut other,
                    };
                    crate::simd::run_on(isa, QuickFillRow(kernel));
                    let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
                    for (a, b) in [
                        (&other.r_hat, &row.r_hat),
                        (&other.alpha, &row.alpha),
                        (&other.beta, &row.beta),
                        (&other.r2, &row.r2),
                        (&other.theta, &row.theta),
                    ] {
                        assert_eq!(bits(a), bits(b), "state {idx} {isa:?}");
                    }
                    assert_eq!(other.words, row.words, "state {idx} {isa:?}");
                    assert_eq!(other.slots, row.slots, "state {idx} {isa:?}");
                    assert_eq!(other.captured, row.captured, "state {idx} {isa:?}");
                }
                // the one pass equals its parts: angles and words from the
                // reset ICPs
                let mut parts = Row {
                    alpha: row.alpha.clone(),
                    beta: row.beta.clone(),
                    r2: row.r2.clone(),
                    ..Row::default()
                };
                sweeper.finish_row(&mut parts);
                let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
                assert_eq!(bits(&parts.theta), bits(&row.theta), "state {idx}");
                assert_eq!(
                    (&parts.words, &parts.slots, parts.captured),
                    (&row.words, &row.slots, row.captured),
                    "state {idx}"
                );
                let mut any_captured = false;
                for k in 0..sweeper.inputs {
                    let exact = sweeper.successor(&row, k);
                    any_captured |= exact == Successor::Captured;
                    kinds[(assert_word_agrees(&sweeper, &row, k, &exact) >> 16) as usize] += 1;
                }
                assert_eq!(row.captured, any_captured, "state {idx}");
                captured_rows += usize::from(any_captured);
            }
            let [outside, captured, cell, exact] = kinds;
            assert!(
                outside > 0 && captured > 0 && cell > 20 * exact && captured_rows > 0,
                "M = {m}: {kinds:?}"
            );
        }
        for (zero_step, rings, t_ds) in [
            (ZeroStep::Capsule, 1, 0.0),
            (ZeroStep::Disk, 2, 0.0),
            (ZeroStep::Capsule, 1, 0.05),
        ] {
            let mut config = Config::nao_paper();
            config.analysis.grid = 6;
            config.analysis.zero_step = zero_step;
            config.analysis.cop.rings = rings;
            config.robot.double_support_s = t_ds;
            let problem = Problem::new(&config).unwrap();
            let want = if rings == 1 {
                RowKind::Paper
            } else {
                RowKind::Choices { count: 2 }
            };
            assert_eq!(
                Sweeper::new(&problem).kind,
                want,
                "{zero_step:?} {rings} {t_ds}"
            );
        }
    }

    #[test]
    fn disk_quick_capture_threshold_is_below_the_open_boundary() {
        let problem = sweeper_problem(ZeroStep::Disk);
        let sweeper = Sweeper::new(&problem);
        let w = problem.model().foot_radius_m();
        // exactly on the boundary |icp| = w: not in P0 (eq. 21 is strict)
        let row = row_at(&sweeper, w, 0.0, 0);
        assert!(row.r2[0] >= sweeper.p0_inner_r2);
        assert_ne!(sweeper.successor(&row, 0), Successor::Captured);
        // well inside: captured by the quick test
        let row = row_at(&sweeper, w * (1.0 - 2.0 * PRUNE_MARGIN), 1.0, 0);
        assert!(row.r2[0] < sweeper.p0_inner_r2);
        assert_eq!(sweeper.successor(&row, 0), Successor::Captured);
    }

    #[test]
    fn dead_threshold_is_beyond_the_domain() {
        let problem = sweeper_problem(ZeroStep::Disk);
        let sweeper = Sweeper::new(&problem);
        let r_max = problem.model().icp_max_m();
        for j in 0..sweeper.inputs {
            // on the outer face: inside the domain, kept
            let row = row_at(&sweeper, r_max, 2.0, j);
            assert!(row.r2[j] <= sweeper.dead_r2[j], "input {j}");
            // beyond the band: dropped
            let row = row_at(&sweeper, r_max * (1.0 + 2.0 * PRUNE_MARGIN), 2.0, j);
            assert!(row.r2[j] > sweeper.dead_r2[j], "input {j}");
        }
    }

    /// The slots a row offers are exactly those with `r2 <= dead_r2` of
    /// their landing, in increasing order, and every other one leads
    /// outside: the paper's model (the row's slot list) and E1 (filtered
    /// on the fly), with the capsule P0, whose quick radius varies by
    /// landing.
    #[test]
    fn row_candidates_are_the_slots_that_may_stay_inside() {
        for cop in [
            crate::config::CopConfig::default(),
            crate::config::CopConfig {
                rings: 2,
                directions: 2,
            },
        ] {
            let mut config = Config::nao_paper();
            config.analysis.grid = 6;
            config.analysis.zero_step = ZeroStep::Capsule;
            config.analysis.cop = cop;
            let problem = Problem::new(&config).unwrap();
            let sweeper = Sweeper::new(&problem);
            let mut row = Row::default();
            let (mut kept, mut dropped) = (0, 0);
            for idx in (0..problem.grid().state_count()).step_by(37) {
                sweeper.fill_row(problem.grid().state_coords(idx), &mut row);
                let got: Vec<usize> = sweeper.candidates(&row).collect();
                let want: Vec<usize> = (0..row.r2.len())
                    .filter(|&k| row.r2[k] <= sweeper.dead_r2[k % sweeper.inputs])
                    .collect();
                assert_eq!(got, want, "state {idx}");
                for k in (0..row.r2.len()).filter(|k| !got.contains(k)) {
                    assert_eq!(sweeper.successor(&row, k), Successor::Outside);
                }
                (kept, dropped) = (kept + got.len(), dropped + row.r2.len() - got.len());
            }
            assert!(
                kept > 100 && dropped > 100,
                "{kept} kept, {dropped} dropped"
            );
        }
    }

    #[test]
    #[cfg(debug_assertions)]
    #[should_panic(expected = "without swing spans")]
    fn code_for_an_input_without_swing_spans_is_caught_in_debug_builds() {
        // an asymmetric fan: a step to theta_f,min puts the swing foot at
        // pi - theta_f,min, outside the fan, so that input has no spans
        let mut c = Config::nao_paper();
        c.analysis.grid = 4;
        c.robot.theta_f_min_deg = 25.0;
        c.robot.theta_f_max_deg = 150.0;
        let problem = Problem::new(&c).unwrap();
        let sweeper = Sweeper::new(&problem);
        let j = (0..sweeper.inputs)
            .find(|&j| sweeper.swing_next[j].is_none())
            .unwrap();
        let span = AxisSpan { lo: 1, two: true };
        sweeper.decode(j, pack_spans(span, span));
    }
}
