//! The decision rule of model.md section 7.4-7.5 over the candidates, with
//! its exact pruning: block-wise reset ICPs, the P0 shortcut, live
//! candidates nearest first, and the best effort.

use omnicap_core::compact::{
    SlotIcps, count_equal, indices_below, keep_inside_region_radius, least_finite, pack_slot,
    unpack_slot,
};
use omnicap_core::kernel::{ResetSlices, StateParts};
use omnicap_core::{State, UNCAPTURABLE};

use crate::controller::Controller;
use crate::options::Lookup;

/// Candidates evaluated per block (stack buffers of about 30 KB).
const BLOCK: usize = 512;
/// Distance buckets of the per-block visiting order.
const BUCKETS: usize = 64;
// Block offsets and bucket counts are u16, bucket numbers u8, a live slot
// packs its landing (low 16 bits) and CoP choice (high 16 bits) in a u32.
const _: () = assert!(BLOCK <= u16::MAX as usize && BUCKETS <= u8::MAX as usize + 1);

/// Per-block scratch on the stack (zeroed on every decision). A block
/// holds the pairs (landing i of the block, CoP choice q) at `q * len +
/// i`, for `len` landings.
struct Scratch {
    /// E1's ICP growth of the block's landings (read by the reset)
    growth: [f64; BLOCK],
    r_hat: [f64; BLOCK],
    across: [f64; BLOCK],
    alpha: [f64; BLOCK],
    beta: [f64; BLOCK],
    r2: [f64; BLOCK],
    /// the live slots' squared distances to the reference
    dist2: [f64; BLOCK],
    /// the live slots, inputs whose level may be finite: `q << 16 | i`
    live: [u32; BLOCK],
    /// the slots that may reach P0 (packed as `live`)
    p0: [u32; BLOCK],
    order: [u16; BLOCK],
}

impl Scratch {
    fn new() -> Self {
        Scratch {
            growth: [0.0; BLOCK],
            r_hat: [0.0; BLOCK],
            across: [0.0; BLOCK],
            alpha: [0.0; BLOCK],
            beta: [0.0; BLOCK],
            r2: [0.0; BLOCK],
            dist2: [0.0; BLOCK],
            live: [0; BLOCK],
            p0: [0; BLOCK],
            order: [0; BLOCK],
        }
    }

    /// Fills the reset ICPs of landings `start..end` for every CoP choice
    /// (at most BLOCK pairs).
    fn reset(&mut self, ctl: &Controller, parts: &StateParts, start: usize, end: usize) {
        if ctl.choices == 1 {
            let len = end - start;
            ctl.problem.reset_icps(
                parts,
                &ctl.candidates.x_m()[start..end],
                &ctl.candidates.y_m()[start..end],
                ResetSlices {
                    r_hat: &mut self.r_hat[..len],
                    across: &mut self.across[..len],
                    alpha: &mut self.alpha[..len],
                    beta: &mut self.beta[..len],
                    r2: &mut self.r2[..len],
                },
            );
            return;
        }
        self.growths(ctl, parts, start, end);
        self.cop_rows(ctl, parts, start, end);
    }

    /// E1: the ICP growths of landings `start..end`.
    fn growths(&mut self, ctl: &Controller, parts: &StateParts, start: usize, end: usize) {
        ctl.problem.step_growths(
            parts,
            &ctl.candidates.x_m()[start..end],
            &ctl.candidates.y_m()[start..end],
            &mut self.growth[..end - start],
        );
    }

    /// E1: the reset ICPs of landings `start..end` for every CoP choice,
    /// from their growths ([`Scratch::growths`]).
    fn cop_rows(&mut self, ctl: &Controller, parts: &StateParts, start: usize, end: usize) {
        let pairs = (end - start) * ctl.choices;
        ctl.problem.reset_icps_cop_rows(
            parts,
            &self.growth[..end - start],
            &ctl.candidates.x_m()[start..end],
            &ctl.candidates.y_m()[start..end],
            ResetSlices {
                r_hat: &mut self.r_hat[..pairs],
                across: &mut self.across[..pairs],
                alpha: &mut self.alpha[..pairs],
                beta: &mut self.beta[..pairs],
                r2: &mut self.r2[..pairs],
            },
        );
    }

    /// E1: whether no CoP choice of landings `start..end` can pass the
    /// screen `r2 < max(live_r2, p0_outer_r2)` (be live or reach P0) or
    /// bring r_cp'^2 to `nearest` or below, from their
    /// growths ([`Scratch::growths`]), without their reset ICPs.
    ///
    /// Every CoP choice lies in the support disk, |c| <= w, and the
    /// touchdown ICP `c + (x - c) g` is within `|c| (g - 1)` of the one
    /// with the CoP at the foot's centre, `g x`; the reset (a mirror and a
    /// shift) keeps distances. So each choice's r_cp' is at least `r_c - w
    /// (g - 1)`, with r_c that of the centre; the bound is widened by far
    /// more than the rounding of either side.
    fn cop_block_is_hopeless(
        &self,
        ctl: &Controller,
        parts: &StateParts,
        start: usize,
        end: usize,
        nearest: f64,
    ) -> bool {
        let (ux, uy) = (
            &ctl.candidates.x_m()[start..end],
            &ctl.candidates.y_m()[start..end],
        );
        // every CoP lies within the foot's outer radius
        let w = ctl.problem.model().foot().outer_radius_m();
        let r_cp = parts.icp_radius_m();
        let (c, s) = parts.icp_direction();
        // the screen: a step at or beyond both the live radius and P0's
        // outer radius has L = inf
        let screen = ctl.live_r2[start..end]
            .iter()
            .zip(&ctl.p0_outer_r2[start..end])
            .map(|(&live, &p0)| live.max(p0));
        let mut hopeless = true;
        for (((&g, &ux), &uy), screen) in self.growth[..end - start]
            .iter()
            .zip(ux)
            .zip(uy)
            .zip(screen)
        {
            let t = g * r_cp;
            let (a, b) = (t * c - ux, uy - t * s);
            let lower = cop_radius_lower_bound((a * a + b * b).sqrt(), g, w);
            hopeless &= cop_landing_is_hopeless(lower * lower, screen, nearest);
        }
        hopeless
    }
}

/// E1: a lower bound of r_cp' over every CoP choice of a landing
/// ([`Scratch::cop_block_is_hopeless`]): `r_c - w (g - 1)`, for `r_c` the
/// reset ICP's radius with the CoP at the foot's centre, `g` the ICP
/// growth and `w` the foot radius, lowered by a relative 1e-9 and 1e-12 m
/// (far more than the rounding of either side), at least 0.
#[inline]
fn cop_radius_lower_bound(r_c: f64, g: f64, w: f64) -> f64 {
    ((r_c - w * (g - 1.0).abs()) * (1.0 - 1e-9) - 1e-12).max(0.0)
}

/// E1: whether a landing whose every choice has r_cp'^2 at least `lower2`
/// surely fails the screen `r2 < screen` and cannot bring the nearest to
/// `nearest` or below (below would do, as a tie keeps the earlier block's
/// input; the bound is kept on the safe side). NaN is not hopeless.
#[inline]
fn cop_landing_is_hopeless(lower2: f64, screen: f64, nearest: f64) -> bool {
    lower2 >= screen && lower2 > nearest
}

/// A block of landings `start..end` and the pair slots of its scratch.
#[derive(Clone, Copy)]
struct Block {
    start: usize,
    len: usize,
    choices: usize,
}

impl Block {
    /// Pair slots in the scratch.
    fn pairs(self) -> usize {
        self.len * self.choices
    }
    /// Landing (candidate index) of slot `p`.
    fn landing(self, p: usize) -> usize {
        self.start + p % self.len
    }
    /// Input index `landing * choices + q` of slot `p` (model.md section 10, E1's
    /// order: ties go to the lowest).
    fn input(self, p: usize) -> usize {
        self.landing(p) * self.choices + p / self.len
    }
    /// The lowest input whose slot in `r2` holds `value`, given the lowest
    /// such slot, `first`: a lower input has a lower landing and a higher
    /// CoP choice (a lower choice of a landing up to first's has a lower
    /// slot), so only those slots are searched.
    fn lowest_input_holding(self, r2: &[f64], value: f64, first: usize) -> usize {
        let (q_first, i_first) = (first / self.len, first % self.len);
        let mut lowest = self.input(first);
        for q in q_first + 1..self.choices {
            let row = r2.get(q * self.len..q * self.len + i_first).unwrap_or(&[]);
            if let Some(i) = row.iter().position(|&v| v == value) {
                lowest = lowest.min((self.start + i) * self.choices + q);
            }
        }
        lowest
    }
}

impl Controller {
    /// Picks the input (landing and CoP choice): smallest level, then the
    /// landing nearest to `reference`, then lowest input index `landing *
    /// choices + cop` (model.md section 7.4, model.md section 10, E3); without a
    /// finite level, the one that minimises r_cp' from the true state `x`
    /// (7.5). Returns `(level, squared distance, input index)`: a finite
    /// level (a step that captures), or [`UNCAPTURABLE`] with the best
    /// effort's input.
    ///
    /// One pass over blocks of candidates; per block, one vectorised pass
    /// per CoP choice computes every reset ICP exactly
    /// ([`Problem::reset_icps`]). With several CoP choices (E1) a block
    /// that one bound over all its choices proves hopeless, and farther
    /// than the nearest so far, is skipped before those passes
    /// ([`Scratch::cop_block_is_hopeless`]).
    ///
    /// 1. A step into P0 has level 1, the least there is: once one is known,
    ///    the rest of the pass only looks for nearer ones, without a single
    ///    level lookup.
    /// 2. Until then, steps certainly outside the domain, or into swing
    ///    coordinates where the table holds no capturable state from that
    ///    radius on (in any direction, then in the direction of the ICP
    ///    after the step), get L = inf at once (as in the solver), without
    ///    a branch per slot ([`omnicap_core::compact`]). The others are
    ///    visited nearest to the reference first (a counting sort on the
    ///    squared distance). A step is looked up only if its level could
    ///    still be chosen: below the best level so far, or equal to it and
    ///    nearer. Its level is at most N + 1 only below the per-level radius
    ///    of N ([`crate::pruning::reach_radii`]), and the lookup stops at the
    ///    first grid state above N.
    ///
    /// With a region requested every level is computed (a landing's is the
    /// least over its CoP choices). Comparisons are exact and ties go to
    /// the lowest index, so the choice is the rule's, whatever the visiting
    /// order (a brute-force test checks it).
    pub(crate) fn choose(
        &self,
        parts: &StateParts,
        x: &State,
        reference: [f64; 2],
        mut region: Option<&mut [u8]>,
    ) -> (u8, f64, usize) {
        let want_region = region.is_some();
        // a sole's balanced grid states (level 0) give a step level 1 without
        // reaching P0 (feet.md F3): such steps are found among the slots that
        // may reach P0 (`p0_outer_r2` covers them) and count as level 1 there
        let sole = self.problem.grid().has_balanced_states();
        let mut sc = Scratch::new();
        let model = self.problem.model();
        let n = self.candidates.len();
        let per_block = self.block_landings();
        let block_at = |start: usize| Block {
            start,
            len: (start + per_block).min(n) - start,
            choices: self.choices,
        };
        let cands = self.candidates.as_slice();
        let dist2_of = |k: usize| {
            let (dx, dy) = (
                self.candidates.x_m()[k] - reference[0],
                self.candidates.y_m()[k] - reference[1],
            );
            dx * dx + dy * dy
        };
        let in_p0 = |sc: &Scratch, p: usize, k: usize| {
            model.in_zero_step_with(
                [sc.alpha[p], sc.beta[p]],
                || self.problem.touchdown_of(parts, sc.r_hat[p], sc.across[p]),
                cands[k].input_xy,
            )
        };
        let total = n * self.choices;
        let top = self.top_level;
        let levels = &self.levels;
        let grid = self.problem.grid();
        // the nearest step into P0 (level 1, the least there is; lowest input
        // on ties): once one is known, only nearer steps into P0 matter and
        // no level is looked up. P0 is the test that opens
        // Problem::classify_reset.
        let mut best1 = (f64::INFINITY, usize::MAX);
        // the best step from the level table
        let mut best = (UNCAPTURABLE, f64::INFINITY, usize::MAX);
        // minimum r_cp'^2 (lowest input on ties), for the best effort
        let mut nearest = (f64::INFINITY, usize::MAX);
        let mut start = 0;
        while start < n {
            let b = block_at(start);
            let end = start + b.len;
            if let Some(r) = region.as_deref_mut() {
                // overwritten below for the candidates that may be finite
                let stop = end.min(r.len());
                if let Some(r) = r.get_mut(start.min(stop)..stop) {
                    r.fill(UNCAPTURABLE);
                }
            }
            if b.choices == 1 {
                sc.reset(self, parts, start, end);
            } else {
                // E1: a block whose every input has L = inf and cannot be
                // the nearest skips its rows (one per CoP choice)
                sc.growths(self, parts, start, end);
                if sc.cop_block_is_hopeless(self, parts, start, end, nearest.0) {
                    start = end;
                    continue;
                }
                sc.cop_rows(self, parts, start, end);
            }
            // Landing i of the block and CoP choice q at slot p = q * len + i.
            // The nearest for the best effort: the least r_cp'^2, lowest
            // input (`k * choices + q`). Blocks come in increasing landing
            // order, so every input of this block exceeds the nearest's so
            // far: only a strictly lower least replaces it.
            let (least, first) = least_finite(&sc.r2[..b.pairs()]);
            if least < nearest.0 {
                let input = if b.choices == 1 {
                    // the lowest slot is the lowest input
                    b.input(first)
                } else {
                    // one slot holds the least but for rare ties
                    match count_equal(&sc.r2[..b.pairs()], least) {
                        1 => b.input(first),
                        _ => b.lowest_input_holding(&sc.r2, least, first),
                    }
                };
                nearest = (least, input);
            }
            // The live slots (r2 < live_r2) and those that may reach P0 (r2 <
            // p0_outer_r2; few), collected without branches: their
            // threshold tests are data-dependent and would be mispredicted.
            let (mut n_live, mut n_p0) = (0, 0);
            let live_r2 = &self.live_r2[start..end];
            let p0_outer_r2 = &self.p0_outer_r2[start..end];
            for q in 0..b.choices {
                let r2s = &sc.r2[q * b.len..(q + 1) * b.len];
                let tag = pack_slot(0, q);
                n_live += indices_below(r2s, live_r2, tag, &mut sc.live[n_live..]);
                n_p0 += indices_below(r2s, p0_outer_r2, tag, &mut sc.p0[n_p0..]);
            }
            // the steps into P0 (and, with a sole, into a surrounding set of
            // balanced states): level 1, the nearest (lowest input on ties);
            // with a region requested they join the live slots, so that every
            // landing's level is found
            for j in 0..n_p0 {
                let v = sc.p0[j];
                let (i, q) = unpack_slot(v);
                let (p, k) = (q * b.len + i, start + i);
                if in_p0(&sc, p, k)
                    || (sole && sc.r2[p] < self.balanced_r2 && self.balanced_set(parts, &sc, p, k))
                {
                    let (d2, input) = (dist2_of(k), k * b.choices + q);
                    if d2 < best1.0 || (d2 == best1.0 && input < best1.1) {
                        best1 = (d2, input);
                    }
                    if want_region && sc.r2[p] >= self.live_r2[k] {
                        sc.live[n_live] = v;
                        n_live += 1;
                    }
                }
            }
            if !want_region && best1.1 < total {
                start = end;
                continue;
            }
            if !want_region {
                // No step into P0 in this block (else the pass moved on):
                // beyond the directional radius L = inf, whatever the best
                // so far, so those slots leave the live set here, in one
                // branch-free pass.
                let icps = SlotIcps {
                    len: b.len,
                    alpha: &sc.alpha,
                    beta: &sc.beta,
                    r2: &sc.r2,
                };
                n_live = keep_inside_region_radius(
                    &mut sc.live[..n_live],
                    icps,
                    self.hopeless_dir.table(),
                    start,
                );
            }
            for (d2, &v) in sc.dist2[..n_live].iter_mut().zip(&sc.live[..n_live]) {
                *d2 = dist2_of(start + unpack_slot(v).0);
            }
            visiting_order(&sc.dist2[..n_live], &mut sc.order[..n_live]);
            for &o in &sc.order[..n_live] {
                let o = o as usize;
                let (i, q) = unpack_slot(sc.live[o]);
                let (p, k) = (q * b.len + i, start + i);
                // live slots are pairs of existing candidates
                debug_assert!(k < n, "live candidate {k} out of range");
                let Some(c) = cands.get(k) else {
                    continue;
                };
                let input = k * b.choices + q;
                let d2 = sc.dist2[o];
                let farther = d2 > best.1 || (d2 == best.1 && input > best.2);
                // Without a region: the highest level that would still be
                // chosen over `best`. The block holds no step into P0 here,
                // so a level is at least 2, and at most N + 1 only below the
                // radius of level N.
                let limit = if want_region {
                    UNCAPTURABLE
                } else if best.0 == UNCAPTURABLE {
                    omnicap_core::MAX_LEVEL
                } else {
                    best.0 - u8::from(farther)
                };
                if limit < 2 {
                    continue;
                }
                let bound = limit - 1;
                if !want_region && bound >= 1 && bound <= top {
                    let reach = self.reach_r2[(bound as usize - 1) * n + k];
                    if sc.r2[p] >= reach {
                        continue;
                    }
                }
                let icp = [sc.alpha[p], sc.beta[p]];
                let touchdown = self.problem.touchdown_of(parts, sc.r_hat[p], sc.across[p]);
                let successor =
                    self.problem
                        .classify_reset(icp, touchdown, c.input_xy, c.swing_next);
                let level = if want_region {
                    self.problem.successor_level(&successor, levels)
                } else {
                    match successor {
                        omnicap_core::Successor::Cell(cell)
                            if grid.first_level_above(&cell, levels, bound).is_none() =>
                        {
                            grid.max_level(&cell, levels) + 1
                        }
                        omnicap_core::Successor::Captured => 1,
                        _ => continue,
                    }
                };
                if let Some(r) = region.as_deref_mut().and_then(|r| r.get_mut(k)) {
                    *r = (*r).min(level);
                }
                if level < best.0 || (level == best.0 && !farther) {
                    best = (level, d2, input);
                }
            }
            start = end;
        }
        if !want_region && best1.1 < total {
            return (1, best1.0, best1.1);
        }
        if best.0 != UNCAPTURABLE {
            return best;
        }
        let k = match self.options.lookup {
            Lookup::Exact if nearest.1 < total => nearest.1,
            _ => self.best_effort(x, &mut sc),
        };
        (UNCAPTURABLE, f64::INFINITY, k)
    }

    /// Whether slot `p` (landing `k`) of a sole's block leads into a
    /// surrounding set of balanced grid states only (level 0): L = 1
    /// without P0 (feet.md F3).
    fn balanced_set(&self, parts: &StateParts, sc: &Scratch, p: usize, k: usize) -> bool {
        let Some(c) = self.candidates.as_slice().get(k) else {
            return false;
        };
        let touchdown = self.problem.touchdown_of(parts, sc.r_hat[p], sc.across[p]);
        match self.problem.classify_reset(
            [sc.alpha[p], sc.beta[p]],
            touchdown,
            c.input_xy,
            c.swing_next,
        ) {
            omnicap_core::Successor::Cell(cell) => self
                .problem
                .grid()
                .first_level_above(&cell, &self.levels, 0)
                .is_none(),
            _ => false,
        }
    }

    /// Landings per block: as many as fit BLOCK pairs with every CoP choice.
    fn block_landings(&self) -> usize {
        (BLOCK / self.choices.max(1)).max(1)
    }

    /// The input that minimises r_cp' (at touchdown) of the exact step map
    /// from the true state (model.md section 7.5), lowest input index on
    /// ties.
    fn best_effort(&self, x: &State, sc: &mut Scratch) -> usize {
        let parts = StateParts::new(x);
        let mut arg = (f64::INFINITY, usize::MAX);
        // when r_cp'^2 overflows everywhere (absurd but finite inputs), the
        // overflow-safe hypot decides; NaN counts as infinitely far
        let mut arg_far = (f64::INFINITY, 0usize);
        let n = self.candidates.len();
        let per_block = self.block_landings();
        let mut start = 0;
        while start < n {
            let b = Block {
                start,
                len: (start + per_block).min(n) - start,
                choices: self.choices,
            };
            sc.reset(self, &parts, start, start + b.len);
            for p in 0..b.pairs() {
                let (r2, input) = (sc.r2[p], b.input(p));
                if r2 < arg.0 || (r2 == arg.0 && input < arg.1) {
                    arg = (r2, input);
                } else if arg.1 == usize::MAX {
                    let r = sc.alpha[p].hypot(sc.beta[p]);
                    if r < arg_far.0 || (r == arg_far.0 && input < arg_far.1) {
                        arg_far = (r, input);
                    }
                }
            }
            start += b.len;
        }
        if arg.1 < n * self.choices {
            arg.1
        } else {
            arg_far.1
        }
    }
}

/// The least and the greatest value of `v`, NaN ignored (infinity and
/// minus infinity when there is none): as `f64::min` and `f64::max` over
/// `v`, taken over eight independent lanes instead of one chain.
fn finite_range(v: &[f64]) -> (f64, f64) {
    const LANES: usize = 8;
    let (mut lo, mut hi) = ([f64::INFINITY; LANES], [f64::NEG_INFINITY; LANES]);
    let mut chunks = v.chunks_exact(LANES);
    for chunk in &mut chunks {
        for ((lo, hi), &x) in lo.iter_mut().zip(&mut hi).zip(chunk) {
            *lo = if x < *lo { x } else { *lo };
            *hi = if x > *hi { x } else { *hi };
        }
    }
    let (mut least, mut greatest) = (f64::INFINITY, f64::NEG_INFINITY);
    for &x in lo.iter().chain(chunks.remainder()) {
        least = if x < least { x } else { least };
    }
    for &x in hi.iter().chain(chunks.remainder()) {
        greatest = if x > greatest { x } else { greatest };
    }
    (least, greatest)
}

/// Writes into `order` the indices `0..dist2.len()` sorted by `dist2` into
/// [`BUCKETS`] equal-width buckets (a counting sort; index order within a
/// bucket). Non-finite distances go last.
fn visiting_order(dist2: &[f64], order: &mut [u16]) {
    let len = dist2.len().min(order.len()).min(BLOCK);
    let (lo, hi) = finite_range(&dist2[..len]);
    let scale = if hi > lo && (hi - lo).is_finite() {
        (BUCKETS - 1) as f64 / (hi - lo)
    } else {
        0.0
    };
    let mut bucket = [0u8; BLOCK];
    let mut first = [0u16; BUCKETS + 1];
    for (b, &d) in bucket[..len].iter_mut().zip(&dist2[..len]) {
        let q = (d - lo) * scale;
        // NaN and out-of-range values land in the last bucket
        *b = if q >= 0.0 && q < BUCKETS as f64 {
            q as u8
        } else {
            (BUCKETS - 1) as u8
        };
        first[*b as usize + 1] += 1;
    }
    for b in 0..BUCKETS {
        first[b + 1] += first[b];
    }
    for (i, &b) in bucket[..len].iter().enumerate() {
        debug_assert!((first[b as usize] as usize) < len, "bucket offsets overrun");
        if let Some(slot) = order.get_mut(first[b as usize] as usize) {
            *slot = i as u16;
        }
        first[b as usize] += 1;
    }
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)]
    use omnicap_core::config::CopConfig;
    use omnicap_core::kernel::StateParts;
    use omnicap_core::{Config, Model, Problem, Solve, State, UNCAPTURABLE, ZeroStep};

    use crate::{Controller, ControllerOptions, Lookup};

    /// The rule of model.md section 10, E3, by brute force over every (landing, CoP
    /// choice): least level, then nearest landing, then lowest input;
    /// without a finite level the least r_cp'^2 from the state, lowest
    /// input on ties. Returns (level, input).
    fn brute_force(ctl: &Controller, x: &State, reference: [f64; 2]) -> (u8, usize) {
        brute_force_lookup(ctl, x, x, reference)
    }

    /// [`brute_force`] with the levels from the state `lookup` and the
    /// best effort (no finite level) from the true state `x` (nearest-grid
    /// lookup, model.md section 7.3).
    fn brute_force_lookup(
        ctl: &Controller,
        lookup: &State,
        x: &State,
        reference: [f64; 2],
    ) -> (u8, usize) {
        let p = ctl.problem();
        let choices = p.model().cop_choices().len();
        let parts = StateParts::new(lookup);
        let true_parts = StateParts::new(x);
        let mut best = (UNCAPTURABLE, f64::INFINITY, usize::MAX);
        let mut nearest = (f64::INFINITY, usize::MAX);
        for (k, c) in ctl.candidates().iter().enumerate() {
            let d2 =
                (c.input_xy[0] - reference[0]).powi(2) + (c.input_xy[1] - reference[1]).powi(2);
            for q in 0..choices {
                let input = k * choices + q;
                let l = p.candidate_level_cop(ctl.levels(), &parts, c, q);
                if l != UNCAPTURABLE && (l, d2) < (best.0, best.1) {
                    best = (l, d2, input);
                }
                let tau = p.candidate_duration_s(&true_parts, c);
                let icp = if p.model().has_sole() {
                    p.candidate_reset_icp_cop(&true_parts, c, tau, q)
                } else {
                    let (a, b) =
                        p.model()
                            .touchdown_ab(true_parts.icp_radius_m(), p.model().growth(tau), q);
                    let (cos, sin) = true_parts.icp_direction();
                    Model::reset_icp_ab(a, b, cos, sin, c.input_xy)
                };
                let r2 = icp[0] * icp[0] + icp[1] * icp[1];
                if r2 < nearest.0 {
                    nearest = (r2, input);
                }
            }
        }
        if best.0 != UNCAPTURABLE {
            (best.0, best.2)
        } else {
            (UNCAPTURABLE, nearest.1)
        }
    }

    /// A state drawn uniformly from the analysis domain of `m`.
    fn random_state(rng: &mut impl rand::Rng, m: &Model) -> State {
        let (r_min, r_max) = m.step_length_range_m();
        let (t_min, t_max) = m.step_angle_range_rad();
        State::new(
            rng.gen_range(m.foot_radius_m()..m.icp_max_m()),
            rng.gen_range(0.0..std::f64::consts::TAU),
            rng.gen_range(r_min..r_max),
            rng.gen_range(t_min..t_max),
        )
    }

    /// The lowest input holding a value, from the lowest slot holding it,
    /// equals the least input over every slot holding it.
    #[test]
    fn lowest_input_holding_is_the_least_over_every_slot() {
        use rand::{Rng, SeedableRng};
        let mut rng = rand::rngs::SmallRng::seed_from_u64(7);
        for (start, len, choices) in [(0, 32, 16), (64, 5, 3), (10, 1, 4), (0, 7, 1)] {
            let b = super::Block {
                start,
                len,
                choices,
            };
            for _ in 0..200 {
                // few distinct values, so that several slots share the least
                let r2: Vec<f64> = (0..b.pairs())
                    .map(|_| f64::from(rng.gen_range(0..4u8)))
                    .collect();
                let value = f64::from(rng.gen_range(0..4u8));
                let Some(first) = r2.iter().position(|&v| v == value) else {
                    continue;
                };
                let want = (0..b.pairs())
                    .filter(|&p| r2[p] == value)
                    .map(|p| b.input(p))
                    .min();
                assert_eq!(Some(b.lowest_input_holding(&r2, value, first)), want);
            }
        }
    }

    /// `finite_range` is the chain of `f64::min` and `f64::max`: NaN
    /// ignored, infinities kept, nothing gives (inf, -inf).
    #[test]
    fn finite_range_is_min_and_max() {
        use rand::{Rng, SeedableRng};
        let mut rng = rand::rngs::SmallRng::seed_from_u64(4);
        for len in 0..40 {
            for _ in 0..50 {
                let v: Vec<f64> = (0..len)
                    .map(|_| match rng.gen_range(0..8) {
                        0 => f64::NAN,
                        1 => f64::INFINITY,
                        2 => f64::NEG_INFINITY,
                        _ => rng.gen_range(-3.0..3.0),
                    })
                    .collect();
                let chain = v
                    .iter()
                    .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &x| {
                        (lo.min(x), hi.max(x))
                    });
                let got = super::finite_range(&v);
                assert_eq!(
                    (got.0.to_bits(), got.1.to_bits()),
                    (chain.0.to_bits(), chain.1.to_bits()),
                    "{v:?}"
                );
            }
        }
    }

    /// The E1 bound by hand: r_c = 0.1 m, g = 2, w = 0.04 m give 0.06 m
    /// less the margins; a growth below 1 counts by its distance from 1;
    /// the bound never goes below 0. A landing is hopeless only strictly
    /// beyond the nearest and at or beyond the screen.
    #[test]
    fn cop_bound_by_hand() {
        use super::{cop_landing_is_hopeless, cop_radius_lower_bound};
        let expect = 0.06 * (1.0 - 1e-9) - 1e-12;
        assert!((cop_radius_lower_bound(0.1, 2.0, 0.04) - expect).abs() < 1e-15);
        assert!(
            (cop_radius_lower_bound(0.1, 0.5, 0.04) - (0.08 * (1.0 - 1e-9) - 1e-12)).abs() < 1e-15
        );
        assert_eq!(cop_radius_lower_bound(0.01, 2.0, 0.04), 0.0);
        assert!(cop_landing_is_hopeless(0.02, 0.02, 0.01));
        assert!(!cop_landing_is_hopeless(0.02, 0.021, 0.01));
        assert!(!cop_landing_is_hopeless(0.02, 0.01, 0.02));
        assert!(!cop_landing_is_hopeless(f64::NAN, 0.01, 0.0));
    }

    /// The E1 block skip is sound: where `cop_block_is_hopeless` holds,
    /// every (landing, CoP choice) of the block fails the cheap screen and
    /// lies farther than `nearest`; and it does hold for some blocks.
    #[test]
    fn cop_block_skip_is_a_true_bound() {
        use rand::{Rng, SeedableRng};
        let mut c = Config::nao_paper();
        c.analysis.grid = 8;
        c.analysis.cop = CopConfig {
            rings: 2,
            directions: 4,
        };
        let p = Problem::new(&c).unwrap();
        let levels = Solve::new(&p).run().unwrap().into_levels();
        let ctl = Controller::new(p.clone(), levels, ControllerOptions::default()).unwrap();
        let m = p.model();
        let (n, per_block) = (ctl.candidates().len(), ctl.block_landings());
        let mut rng = rand::rngs::SmallRng::seed_from_u64(5);
        let mut sc = super::Scratch::new();
        let (mut skipped, mut kept) = (0, 0);
        for _ in 0..300 {
            let x = random_state(&mut rng, m);
            let parts = StateParts::new(&x);
            let nearest = rng.gen_range(0.0..0.02);
            let mut start = 0;
            while start < n {
                let end = (start + per_block).min(n);
                sc.growths(&ctl, &parts, start, end);
                let hopeless = sc.cop_block_is_hopeless(&ctl, &parts, start, end, nearest);
                sc.cop_rows(&ctl, &parts, start, end);
                let len = end - start;
                let all_out = (0..len * ctl.choices).all(|p| {
                    let k = start + p % len;
                    let screen = ctl.live_r2[k].max(ctl.p0_outer_r2[k]);
                    sc.r2[p] >= screen && sc.r2[p] > nearest
                });
                assert!(!hopeless || all_out, "state {x:?} block {start}");
                if hopeless {
                    skipped += 1;
                } else {
                    kept += 1;
                }
                start = end;
            }
        }
        assert!(
            skipped > 100 && kept > 100,
            "{skipped} skipped, {kept} kept"
        );
    }

    /// The pruned single pass over blocks decides as the brute force does
    /// with several CoP choices (E1), for both P0s, one block and several
    /// (refine 2), and a reference on the support foot (ties).
    #[test]
    fn cop_choices_decide_as_the_brute_force() {
        use rand::{Rng, SeedableRng};
        for zero_step in [ZeroStep::Disk, ZeroStep::Capsule] {
            let mut c = Config::nao_paper();
            c.analysis.grid = 8;
            c.analysis.zero_step = zero_step;
            c.analysis.cop = CopConfig {
                rings: 2,
                directions: 3,
            };
            let p = Problem::new(&c).unwrap();
            let levels = Solve::new(&p).run().unwrap().into_levels();
            let m = p.model();
            let (r_min, r_max) = m.step_length_range_m();
            let (t_min, t_max) = m.step_angle_range_rad();
            for refine in [1, 2] {
                let options = ControllerOptions {
                    lookup: Lookup::Exact,
                    refine,
                };
                let ctl = Controller::new(p.clone(), levels.clone(), options).unwrap();
                assert_eq!(refine == 2, ctl.candidates().len() > ctl.block_landings());
                let mut rng = rand::rngs::SmallRng::seed_from_u64(11);
                let mut seen = [0usize; 3];
                for i in 0..400 {
                    let x = random_state(&mut rng, m);
                    let reference = if i % 4 == 0 {
                        [0.0, 0.0]
                    } else {
                        omnicap_core::Polar::new(
                            rng.gen_range(r_min..r_max),
                            rng.gen_range(t_min..t_max),
                        )
                        .to_xy()
                    };
                    let parts = StateParts::new(&x);
                    let (level, _, input) = ctl.choose(&parts, &x, reference, None);
                    assert_eq!(
                        (level, input),
                        brute_force(&ctl, &x, reference),
                        "{zero_step:?} refine {refine} state {x:?}"
                    );
                    seen[match level {
                        1 => 0,
                        UNCAPTURABLE => 2,
                        _ => 1,
                    }] += 1;
                }
                assert!(seen.iter().all(|&s| s > 0), "{seen:?}");
            }
        }
    }

    /// With a sole (feet.md F3-F4): an ICP inside the sole is balanced (and
    /// only then), the decision is the brute force's rule (exact and
    /// nearest-grid lookups, both P0s, refine 1 and 2, references on the
    /// foot for ties), the level-1 steps through balanced grid states
    /// included, and the reported CoP is the sole point nearest the ICP;
    /// with E1's choices on the sole (R = 2, K = 3) and E2's double
    /// support (T_ds = 0.05 s) too, the CoP then the chosen one's
    /// (`(i / R) b(theta_cp + 2 pi j / K)`, on or inside the sole).
    #[test]
    fn sole_decides_as_the_brute_force() {
        use crate::decision::Outcome;
        use rand::{Rng, SeedableRng};
        let cases = [
            (ZeroStep::Disk, 1, 1, 0.0),
            (ZeroStep::Capsule, 1, 1, 0.0),
            (ZeroStep::Disk, 2, 3, 0.0),
            (ZeroStep::Capsule, 1, 1, 0.05),
            (ZeroStep::Capsule, 2, 3, 0.05),
        ];
        for (zero_step, rings, directions, t_ds) in cases {
            let mut c = Config::nao_paper();
            c.analysis.grid = 8;
            c.analysis.zero_step = zero_step;
            c.analysis.cop = CopConfig { rings, directions };
            c.robot.double_support_s = t_ds;
            c.robot.set_sole(0.10, 0.08);
            let p = Problem::new(&c).unwrap();
            let levels = Solve::new(&p).run().unwrap().into_levels();
            let m = p.model();
            let (r_min, r_max) = m.step_length_range_m();
            let (t_min, t_max) = m.step_angle_range_rad();
            // decisions that take a CoP choice other than the paper's
            let mut seen_choices = 0;
            for lookup in [Lookup::Exact, Lookup::NearestGrid] {
                for refine in [1, 2] {
                    let options = ControllerOptions { lookup, refine };
                    let ctl = Controller::new(p.clone(), levels.clone(), options).unwrap();
                    let mut rng = rand::rngs::SmallRng::seed_from_u64(13);
                    let mut seen = [0usize; 4];
                    for i in 0..400 {
                        let mut x = random_state(&mut rng, m);
                        // from the sole's centre: some inside the sole
                        x.icp.r = rng.gen_range(0.0..m.icp_max_m());
                        let reference = if i % 4 == 0 {
                            [0.0, 0.0]
                        } else {
                            omnicap_core::Polar::new(
                                rng.gen_range(r_min..r_max),
                                rng.gen_range(t_min..t_max),
                            )
                            .to_xy()
                        };
                        let d = ctl.decide_state(&x, reference, None);
                        let inside = m.foot().contains(x.icp.to_xy());
                        assert_eq!(matches!(d.outcome, Outcome::Balanced), inside, "{x:?}");
                        if inside {
                            seen[3] += 1;
                            continue;
                        }
                        let look = match lookup {
                            Lookup::Exact => x,
                            Lookup::NearestGrid => {
                                let g = p.grid();
                                g.state(g.state_index(g.nearest_state(&x).unwrap()))
                            }
                        };
                        let (level, input) = brute_force_lookup(&ctl, &look, &x, reference);
                        let (got_level, landing) = match d.outcome {
                            Outcome::Step { steps, landing } => (steps, landing),
                            Outcome::NotCapturable { best_effort } => (UNCAPTURABLE, best_effort),
                            other => panic!("{other:?}"),
                        };
                        let choices = m.cop_choices().len();
                        assert_eq!(
                            (got_level, landing.candidate * choices + landing.cop_choice),
                            (level, input),
                            "{zero_step:?} R {rings} K {directions} T_ds {t_ds} {lookup:?} \
                             refine {refine} state {x:?}"
                        );
                        assert_eq!(landing.double_support_s, t_ds);
                        let want_cop = if landing.cop_choice == 0 {
                            m.foot().nearest_cop(x.icp.to_xy())
                        } else {
                            seen_choices += 1;
                            let (cos, sin) = (x.icp.theta.cos(), x.icp.theta.sin());
                            m.sole_cop_xy(x.icp.to_xy(), cos, sin, landing.cop_choice)
                        };
                        let [cx, cy] = landing.cop_support;
                        assert!(cx.abs() <= 0.05 + 1e-15 && cy.abs() <= 0.04 + 1e-15);
                        assert!(
                            (landing.cop_support[0] - want_cop[0]).abs() < 1e-15
                                && (landing.cop_support[1] - want_cop[1]).abs() < 1e-15,
                            "{:?} vs {want_cop:?}",
                            landing.cop_support
                        );
                        seen[match level {
                            1 => 0,
                            UNCAPTURABLE => 2,
                            _ => 1,
                        }] += 1;
                    }
                    assert!(seen.iter().all(|&s| s > 0), "{lookup:?} {seen:?}");
                }
            }
            assert_eq!(
                seen_choices > 0,
                rings > 1,
                "R {rings} T_ds {t_ds}: {seen_choices}"
            );
        }
    }

    /// A step whose image lies outside the sole but in a surrounding set of
    /// balanced grid states has level 1 (1 + 0, feet.md F3) without
    /// reaching P0: with the reference on its landing the controller takes
    /// it, as the rule says (a shortcut "level 1 = P0" would take the
    /// nearest step into P0 instead). The grid: r_cp from 0.04 in steps of
    /// 2 mm, theta_cp lines at 72 and 108 deg, so that the corners at
    /// r = 0.042 m (y = 0.03994 m) are inside the 0.08 m wide sole while
    /// the image at (0, 0.0415) m between them is not.
    #[test]
    fn sole_level_one_through_balanced_states() {
        use crate::decision::Outcome;
        let mut c = Config::nao_paper();
        c.analysis.grid = 10;
        c.analysis.icp_max_m = 0.06;
        c.robot.set_sole(0.10, 0.08);
        let p = Problem::new(&c).unwrap();
        let levels = Solve::new(&p).run().unwrap().into_levels();
        let ctl = Controller::new(p.clone(), levels.clone(), ControllerOptions::default()).unwrap();
        let g = p.grid();
        let j = g.input_index(0, 5);
        let u = g.input(j);
        assert!((u.theta.to_degrees() - 90.0).abs() < 1e-12 && u.r == 0.09);
        let [ux, uy] = u.to_xy();
        // a step of dt_min (the swing foot on the landing): the ICP beside
        // the +y side runs straight along +y to (ux, uy - 0.0415)
        let e = p.model().growth(0.1);
        let y0 = 0.04 + (uy - 0.0415 - 0.04) / e;
        let x = State {
            icp: omnicap_core::Polar::from_xy(ux, y0),
            swing: u,
        };
        let s = p.model().step(&x, u);
        assert!((s.icp_next_xy[0]).abs() < 1e-15 && (s.icp_next_xy[1] - 0.0415).abs() < 1e-12);
        assert!(!p.model().captures(&x, u));
        assert_eq!(p.input_level(&levels, &x, u), 1);
        let d = ctl.decide_state(&x, [ux, uy], None);
        match d.outcome {
            Outcome::Step { steps, landing } => assert_eq!((steps, landing.candidate), (1, j)),
            other => panic!("{other:?}"),
        }
        assert_eq!(brute_force(&ctl, &x, [ux, uy]), (1, j));
    }
}
