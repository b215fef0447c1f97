//! The decision rule of model.md section 7.4-7.5 over the candidates, with
//! its exact pruning: block-wise reset ICPs, the P0 shortcut, live
//! candidates nearest first, and the best effort.

use omnicap_core::kernel::{ResetSlices, StateParts};
use omnicap_core::{State, UNCAPTURABLE};

use crate::controller::Controller;
use crate::options::Lookup;

/// Candidates evaluated per block (stack buffers of about 18 KB).
const BLOCK: usize = 512;
/// Distance buckets of the per-block visiting order.
const BUCKETS: usize = 64;
// Block offsets and bucket counts are u16, bucket numbers u8.
const _: () = assert!(BLOCK <= u16::MAX as usize && BUCKETS <= u8::MAX as usize + 1);

/// Per-block scratch on the stack.
struct Scratch {
    r_hat: [f64; BLOCK],
    alpha: [f64; BLOCK],
    beta: [f64; BLOCK],
    r2: [f64; BLOCK],
    dist2: [f64; BLOCK],
    /// block indices of the candidates whose level may be finite
    live: [u16; BLOCK],
    order: [u16; BLOCK],
}

impl Scratch {
    fn new() -> Self {
        Scratch {
            r_hat: [0.0; BLOCK],
            alpha: [0.0; BLOCK],
            beta: [0.0; BLOCK],
            r2: [0.0; BLOCK],
            dist2: [0.0; BLOCK],
            live: [0; BLOCK],
            order: [0; BLOCK],
        }
    }

    /// Fills the reset ICPs of candidates `start..end` (at most BLOCK).
    fn reset(&mut self, ctl: &Controller, parts: &StateParts, start: usize, end: usize) {
        let len = end - start;
        ctl.problem.reset_icps(
            parts,
            &ctl.candidates.x_m()[start..end],
            &ctl.candidates.y_m()[start..end],
            ResetSlices {
                r_hat: &mut self.r_hat[..len],
                alpha: &mut self.alpha[..len],
                beta: &mut self.beta[..len],
                r2: &mut self.r2[..len],
            },
        );
    }
}

impl Controller {
    /// Picks the candidate: smallest level, then nearest to `reference`,
    /// then lowest index (model.md section 7.4); without a finite level, the
    /// one that minimises r_cp' from the true state `x` (7.5). Returns
    /// `(level, squared distance, index)`: a finite level (a step that
    /// captures), or [`UNCAPTURABLE`] with the best effort's index.
    ///
    /// Per block of candidates, one vectorised pass computes every reset
    /// ICP exactly ([`Problem::reset_icps`]).
    ///
    /// 1. A step into P0 has level 1, the least there is: if any exists, the
    ///    nearest one is the decision, found without a single level lookup.
    /// 2. Otherwise steps certainly outside the domain, or into swing
    ///    coordinates where the table holds no capturable state from that
    ///    radius on, get L = inf at once (as in the solver). The others are
    ///    visited nearest to the reference first (a counting sort on the
    ///    squared distance); once a level 2 is found nothing farther can
    ///    beat it.
    ///
    /// With a region requested every level is computed. Comparisons are
    /// exact and ties go to the lowest index, so the choice is the rule's,
    /// whatever the visiting order (a brute-force test checks it).
    pub(crate) fn choose(
        &self,
        parts: &StateParts,
        x: &State,
        reference: [f64; 2],
        mut region: Option<&mut [u8]>,
    ) -> (u8, f64, usize) {
        let want_region = region.is_some();
        let mut sc = Scratch::new();
        let model = self.problem.model();
        let disk = model.zero_step() == omnicap_core::ZeroStep::Disk;
        let n = self.candidates.len();
        // the block whose reset ICPs `sc` holds
        let mut in_scratch = None;
        // A step into P0 has level 1, the least there is: the nearest such
        // step is the decision, with no level lookups at all. P0 is the test
        // that opens Problem::classify_reset. With one block it is found
        // during the triage below; with several, first, over all of them.
        if !want_region && n > BLOCK {
            let mut best1 = (f64::INFINITY, usize::MAX);
            let mut start = 0;
            while start < n {
                let end = (start + BLOCK).min(n);
                sc.reset(self, parts, start, end);
                in_scratch = Some(start);
                for (i, &r2) in sc.r2[..end - start].iter().enumerate() {
                    let k = start + i;
                    if r2 < self.candidates.as_slice()[k].p0_outer_r2
                        && model.in_zero_step(
                            [sc.alpha[i], sc.beta[i]],
                            parts.touchdown(sc.r_hat[i]),
                            self.candidates.as_slice()[k].input_xy,
                        )
                    {
                        let (dx, dy) = (
                            self.candidates.x_m()[k] - reference[0],
                            self.candidates.y_m()[k] - reference[1],
                        );
                        let d2 = dx * dx + dy * dy;
                        if d2 < best1.0 {
                            best1 = (d2, k);
                        }
                    }
                }
                start = end;
            }
            if best1.1 < n {
                return (1, best1.0, best1.1);
            }
        }
        // No step reaches P0 (or every level is wanted): levels from the table.
        let mut best = (UNCAPTURABLE, f64::INFINITY, usize::MAX);
        // minimum r_cp'^2 (index order), for the best effort
        let mut nearest = (f64::INFINITY, usize::MAX);
        let mut start = 0;
        while start < n {
            let end = (start + BLOCK).min(n);
            if in_scratch != Some(start) {
                sc.reset(self, parts, start, end);
                in_scratch = Some(start);
            }
            if let Some(r) = region.as_deref_mut() {
                // overwritten below for the candidates that may be finite
                let stop = end.min(r.len());
                if let Some(r) = r.get_mut(start.min(stop)..stop) {
                    r.fill(UNCAPTURABLE);
                }
            }
            let len = end - start;
            // nearest for the best effort: the first minimum of r_cp'^2
            let min_r2 = sc.r2[..len].iter().copied().fold(f64::INFINITY, f64::min);
            if let Some(i) = sc.r2[..len]
                .iter()
                .position(|&r2| r2 == min_r2 && r2 < nearest.0)
            {
                nearest = (min_r2, start + i);
            }
            let mut n_live = 0;
            let mut best1 = (f64::INFINITY, usize::MAX);
            let limits = &self.live_r2[start..end];
            for (i, (&r2, &limit)) in sc.r2[..len].iter().zip(limits).enumerate() {
                let k = start + i;
                let icp = [sc.alpha[i], sc.beta[i]];
                let touchdown = parts.touchdown(sc.r_hat[i]);
                let u_xy = self.candidates.as_slice()[k].input_xy;
                // disk: live iff r2 < limit; capsule: a step into P0 is
                // live up to the domain's reach whatever the level table says
                let live = r2 < limit
                    || (!disk
                        && r2 <= self.candidates.as_slice()[k].dead_r2
                        && model.in_zero_step(icp, touchdown, u_xy));
                if live {
                    let (dx, dy) = (
                        self.candidates.x_m()[k] - reference[0],
                        self.candidates.y_m()[k] - reference[1],
                    );
                    let d2 = dx * dx + dy * dy;
                    // every step into P0 is live
                    if d2 < best1.0
                        && r2 < self.candidates.as_slice()[k].p0_outer_r2
                        && model.in_zero_step(icp, touchdown, u_xy)
                    {
                        best1 = (d2, k);
                    }
                    sc.dist2[n_live] = d2;
                    sc.live[n_live] = i as u16;
                    n_live += 1;
                }
            }
            if !want_region && best1.1 < n {
                return (1, best1.0, best1.1);
            }
            visiting_order(&sc.dist2[..n_live], &mut sc.order[..n_live]);
            for &o in &sc.order[..n_live] {
                let i = sc.live[o as usize] as usize;
                let k = start + i;
                // live indices are block offsets of existing candidates
                debug_assert!(k < n, "live candidate {k} out of range");
                let Some(c) = self.candidates.as_slice().get(k) else {
                    continue;
                };
                let d2 = sc.dist2[o as usize];
                let farther = d2 > best.1 || (d2 == best.1 && k > best.2);
                // Without level-1 steps, nothing farther beats a level 2.
                if !want_region && farther && best.0 == 2 {
                    continue;
                }
                let icp = [sc.alpha[i], sc.beta[i]];
                let touchdown = parts.touchdown(sc.r_hat[i]);
                let successor =
                    self.problem
                        .classify_reset(icp, touchdown, c.input_xy, c.swing_next);
                let level = self.problem.successor_level(&successor, &self.levels);
                if let Some(r) = region.as_deref_mut().and_then(|r| r.get_mut(k)) {
                    *r = level;
                }
                if level < best.0 || (level == best.0 && !farther) {
                    best = (level, d2, k);
                }
            }
            start = end;
        }
        if best.0 != UNCAPTURABLE {
            return best;
        }
        let k = match self.options.lookup {
            Lookup::Exact if nearest.1 < n => nearest.1,
            _ => self.best_effort(x, &mut sc),
        };
        (UNCAPTURABLE, f64::INFINITY, k)
    }

    /// The candidate that minimises r_cp' of the exact step map from the
    /// true state (model.md section 7.5), lowest index on ties.
    fn best_effort(&self, x: &State, sc: &mut Scratch) -> usize {
        let parts = StateParts::new(x);
        let mut arg = (f64::INFINITY, usize::MAX);
        // when r_cp'^2 overflows everywhere (absurd but finite inputs), the
        // overflow-safe hypot decides; NaN counts as infinitely far
        let mut arg_far = (f64::INFINITY, 0usize);
        let n = self.candidates.len();
        let mut start = 0;
        while start < n {
            let end = (start + BLOCK).min(n);
            sc.reset(self, &parts, start, end);
            for (i, &r2) in sc.r2[..end - start].iter().enumerate() {
                if r2 < arg.0 {
                    arg = (r2, start + i);
                } else if arg.1 == usize::MAX {
                    let r = sc.alpha[i].hypot(sc.beta[i]);
                    if r < arg_far.0 {
                        arg_far = (r, start + i);
                    }
                }
            }
            start = end;
        }
        if arg.1 < n { arg.1 } else { arg_far.1 }
    }
}

/// Writes into `order` the indices `0..dist2.len()` sorted by `dist2` into
/// [`BUCKETS`] equal-width buckets (a counting sort; index order within a
/// bucket). Non-finite distances go last.
fn visiting_order(dist2: &[f64], order: &mut [u16]) {
    let len = dist2.len().min(order.len()).min(BLOCK);
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for &d in &dist2[..len] {
        lo = lo.min(d);
        hi = hi.max(d);
    }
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
