//! The N-step capture-basin solver (paper Algorithm 1, model.md section 6).
//!
//! [`Sweeper`] holds the lookup tables and performs one level of the basin
//! recursion as a pure function of the previous level table
//! ([`Sweeper::sweep`]); [`Solve`] is the driver that owns the loop, the
//! progress callback and cancellation.
//!
//! # Algorithm
//! Before level 1 a dead-state screen ([`Sweeper`]'s `dead_screen`) finds
//! the grid states that certainly have no step into P0 or the domain
//! (uncapturable from the start). Level 1 skips them and evaluates every
//! (state, input) pair of the others once through
//! [`Problem::classify_reset`]. (For the paper's model with the disk P0,
//! each state's row of pairs is first classified in one branch-free pass
//! by the same comparisons that function starts with: outside, captured,
//! or a surrounding set of two-index spans clear of every grid line; only
//! the few pairs left undecided go through it.) A state with a pair in P0 gets level 1; for
//! the others the pairs that land inside the domain, in a surrounding set
//! without a screened state, are kept as surrounding-set codes (16-bit
//! words delta-coded by landing, about 2.2 bytes a code) so that every
//! further level is a table lookup, not a step-map evaluation. Pairs that
//! leave the domain are dropped for good. If the codes would exceed
//! [`SolveOptions::cache_budget_bytes`], or the grid is above
//! [`MAX_CACHED_GRID`], further levels recompute the step map instead (same
//! results, slower).
//!
//! Level N >= 2 assigns N to every unassigned state with an input whose
//! surrounding set lies in P_{N-1}. Each state reads only the previous
//! table, so the result does not depend on scheduling: tables are
//! bit-identical for any thread count.

use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::time::Instant;

use rayon::prelude::*;

use crate::error::{CoreError, Result};
use crate::grid::{AxisSpan, Cell};
use crate::problem::{MAX_LEVEL, Problem, Successor, UNCAPTURABLE};

/// States per parallel work item.
const CHUNK_STATES: usize = 512;

/// How the solver runs. None of it changes the result.
///
/// There is no thread count here: the solver runs on the caller's rayon
/// pool (the global one unless the caller `install`s its own).
#[derive(Debug, Clone)]
pub struct SolveOptions {
    /// Memory the solver may use to cache surrounding-set codes, bytes.
    pub cache_budget_bytes: usize,
}

impl Default for SolveOptions {
    fn default() -> Self {
        SolveOptions {
            cache_budget_bytes: 4 << 30,
        }
    }
}

/// Progress reports of a [`Solve`] to its observer.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum SolveEvent {
    /// A level sweep begins over `pending` unassigned states.
    LevelStarted {
        /// Level N being computed.
        level: u8,
        /// States still without a level.
        pending: usize,
    },
    /// Part of the sweep is done (called from worker threads).
    Progress {
        /// Level N being computed.
        level: u8,
        /// States processed so far in this sweep.
        done: usize,
        /// States this sweep processes.
        total: usize,
    },
    /// A level sweep ended.
    LevelFinished {
        /// Level N computed.
        level: u8,
        /// States that got level N.
        new_states: usize,
        /// Wall time of the sweep, s.
        seconds: f64,
    },
}

/// The result of the basin recursion: the level table N(x) and the number
/// of states each level added.
///
/// # Invariants
/// The fields are private so that every `Basin` satisfies, by construction:
/// - the table has one entry per grid state, (M+1)^4 in
///   [`crate::Grid::state_index`] order;
/// - every entry is a level N in `1..=`[`MAX_LEVEL`] or [`UNCAPTURABLE`];
/// - `new_states_per_level()[N - 1]` = |P_N \ P_{N-1}| = the number of entries
///   equal to N, for N = 1 up to the highest level in the table (so the
///   list ends with a nonzero count, and is empty when nothing is capturable).
///
/// [`Solve::run`] returns one; [`Basin::from_levels`] and [`Basin::with_counts`]
/// build one from a stored table and check the invariants.
#[derive(Debug, Clone, PartialEq)]
pub struct Basin {
    levels: Vec<u8>,
    new_states_per_level: Vec<u64>,
}

impl Basin {
    /// A basin from a level table for `grid`, with the per-level counts
    /// rebuilt from the table. Fails with [`CoreError::TableSize`] when the
    /// table does not have (M+1)^4 entries and [`CoreError::InvalidLevel`]
    /// at the first entry that is neither in `1..=MAX_LEVEL` nor
    /// [`UNCAPTURABLE`].
    pub fn from_levels(grid: &crate::Grid, levels: Vec<u8>) -> Result<Self> {
        let expected = grid.state_count();
        if levels.len() != expected {
            return Err(CoreError::TableSize {
                expected,
                got: levels.len(),
            });
        }
        if let Some((index, &level)) = levels
            .iter()
            .enumerate()
            .find(|&(_, &l)| !is_valid_level(l))
        {
            return Err(CoreError::InvalidLevel { index, level });
        }
        let new_states_per_level = count_levels(&levels);
        Ok(Basin {
            levels,
            new_states_per_level,
        })
    }

    /// A basin from a level table and its stored per-level counts (what a
    /// database holds): the checks of [`Basin::from_levels`], then
    /// [`CoreError::LevelCounts`] at the first level N whose stored count
    /// differs from the number of table entries equal to N.
    pub fn with_counts(
        grid: &crate::Grid,
        levels: Vec<u8>,
        new_states_per_level: Vec<u64>,
    ) -> Result<Self> {
        let basin = Basin::from_levels(grid, levels)?;
        let counted = &basin.new_states_per_level;
        if new_states_per_level != *counted {
            // the first N where the lists differ (one may be longer: a
            // stored trailing zero disagrees too, the list ends at the last
            // level that added states)
            let longer = counted.len().max(new_states_per_level.len());
            let n = (0..longer)
                .find(|&n| new_states_per_level.get(n) != counted.get(n))
                .unwrap_or(0);
            return Err(CoreError::LevelCounts {
                level: n + 1,
                stored: new_states_per_level.get(n).copied(),
                counted: counted.get(n).copied(),
            });
        }
        Ok(basin)
    }

    /// N(x) for every grid state in [`crate::Grid::state_index`] order;
    /// [`UNCAPTURABLE`] outside P_inf.
    pub fn levels(&self) -> &[u8] {
        &self.levels
    }

    /// |P_N \ P_{N-1}| for N = 1, 2, ..., up to the last level that added
    /// states.
    pub fn new_states_per_level(&self) -> &[u64] {
        &self.new_states_per_level
    }

    /// The level table, giving up the basin (for the controller of
    /// `omnicap-control`, which owns its table).
    pub fn into_levels(self) -> Vec<u8> {
        self.levels
    }

    /// The last level that added states (0 when P_1 is empty).
    pub fn converged_at(&self) -> usize {
        self.new_states_per_level.len()
    }
    /// Cumulative |P_N| for N = 1, 2, ....
    pub fn basin_sizes(&self) -> Vec<u64> {
        self.new_states_per_level
            .iter()
            .scan(0u64, |acc, &n| {
                *acc += n;
                Some(*acc)
            })
            .collect()
    }
    /// |P_inf|.
    pub fn capturable(&self) -> u64 {
        self.new_states_per_level.iter().sum()
    }
    /// What about this basin makes it suspect (issue 11 item 10): no
    /// capturable state at all (the grid may be too coarse), or capturable
    /// states on the outer face r_cp = r_cp,max (the domain may cut the
    /// basin off).
    pub fn warnings(&self, grid: &crate::Grid) -> Vec<crate::problem::Warning> {
        let mut out = Vec::new();
        if self.capturable() == 0 {
            out.push(crate::problem::Warning {
                field: "analysis.grid",
                message: format!(
                    "the basin is empty: no grid state is capturable at M = {}; the grid may be \
                     too coarse to resolve the foot (raise analysis.grid)",
                    grid.m()
                ),
            });
        }
        let on_face = self.capturable_on_outer_face(grid);
        if on_face > 0 {
            out.push(crate::problem::Warning {
                field: "analysis.icp_max_m",
                message: format!(
                    "{on_face} capturable states lie on the outer face r_cp = r_cp,max = {} m: the \
                     domain may cut the basin (raise analysis.icp_max_m)",
                    grid.axes()[0].max()
                ),
            });
        }
        out
    }

    /// Capturable grid states on the outer face r_cp = r_cp,max. More than
    /// zero means the domain of eq. 26 may be too small to contain P_inf
    /// (the paper asks the designer to choose r_cp,max so that it does).
    pub fn capturable_on_outer_face(&self, grid: &crate::Grid) -> u64 {
        let face = grid.m();
        self.levels
            .iter()
            .enumerate()
            .filter(|&(i, &l)| l != UNCAPTURABLE && grid.state_coords(i)[0] == face)
            .count() as u64
    }
}

/// Bits of a span's first index in a cached code: grids up to
/// [`MAX_CACHED_GRID`] keep the code cache, larger ones recompute.
const SPAN_BITS: u32 = 6;
/// The largest M whose solve caches surrounding-set codes (larger grids,
/// past 17 million states, recompute the step map per level).
pub const MAX_CACHED_GRID: u32 = (1 << SPAN_BITS) - 1;
/// Bits of the two spans in a code word; the top two bits are its tag.
const SPANS_BITS: u32 = 2 * (SPAN_BITS + 1);
const SPANS_MASK: u16 = (1 << SPANS_BITS) - 1;
/// Tag of a code word: the landing is the previous code's (E1: another
/// surrounding set of the same landing).
const TAG_SAME: u16 = 0;
/// Tag: the landing after the previous code's.
const TAG_NEXT: u16 = 1;
/// Tag: two landings after the previous code's.
const TAG_SKIP: u16 = 2;
/// Tag: the landing index follows in the next word.
const TAG_FAR: u16 = 3;
// (M+1)^2 landings of a cached grid fit the 16-bit word after TAG_FAR, and
// the two spans the 14 bits below the tag.
const _: () = assert!((MAX_CACHED_GRID as u64 + 1).pow(2) <= 1 << 16);
const _: () = assert!(SPANS_BITS + 2 == 16);
const _: () = assert!(MAX_CACHED_GRID <= crate::config::MAX_GRID);

/// The r_cp and theta_cp spans of a surrounding set in [`SPANS_BITS`]
/// bits (the swing spans follow from the landing).
#[inline]
fn pack_spans(a: AxisSpan, b: AxisSpan) -> u16 {
    debug_assert!(u32::from(a.lo.max(b.lo)) < 1 << SPAN_BITS);
    a.lo | (a.two as u16) << SPAN_BITS
        | b.lo << (SPAN_BITS + 1)
        | (b.two as u16) << (2 * SPAN_BITS + 1)
}

/// Inverse of [`pack_spans`].
#[inline]
fn unpack_spans(bits: u16) -> [AxisSpan; 2] {
    const LO: u16 = (1 << SPAN_BITS) - 1;
    [
        AxisSpan {
            lo: bits & LO,
            two: (bits >> SPAN_BITS) & 1 == 1,
        },
        AxisSpan {
            lo: (bits >> (SPAN_BITS + 1)) & LO,
            two: (bits >> (2 * SPAN_BITS + 1)) & 1 == 1,
        },
    ]
}

/// A state's cached codes are a stream of 16-bit words, landings in
/// increasing order: one word `spans | tag << 14` per surrounding set,
/// where the tag gives the landing from the previous code's (the same, the
/// next, the one after; or [`TAG_FAR`]: the landing index is the next
/// word). Neighbouring landings of a state mostly stay in the domain
/// together, so a code takes about 2.2 bytes.
///
/// Writes the code of landing `j` with packed spans `spans` after a code of
/// landing `prev` (-1 at a state's start) into `out[at..]`; returns the
/// words written (1 or 2).
#[inline]
fn put_code(out: &mut [u16], at: usize, prev: i32, j: i32, spans: u16) -> usize {
    debug_assert!(j >= prev);
    let tag = match j - prev {
        0 => TAG_SAME,
        1 => TAG_NEXT,
        2 => TAG_SKIP,
        _ => TAG_FAR,
    };
    out[at] = spans | tag << SPANS_BITS;
    if tag == TAG_FAR {
        out[at + 1] = j as u16;
        2
    } else {
        1
    }
}

/// Appends a code (see [`put_code`]).
#[inline]
fn push_code(out: &mut Vec<u16>, prev: i32, j: i32, spans: u16) {
    let mut words = [0u16; 2];
    let n = put_code(&mut words, 0, prev, j, spans);
    out.extend_from_slice(&words[..n]);
}

/// Reads the code at `codes[*at]` after one of landing `prev`: (landing,
/// packed spans), advancing `at`.
#[inline]
fn read_code(codes: &[u16], at: &mut usize, prev: i32) -> (i32, u16) {
    let word = codes[*at];
    *at += 1;
    let j = match word >> SPANS_BITS {
        TAG_SAME => prev,
        TAG_NEXT => prev + 1,
        TAG_SKIP => prev + 2,
        _ => {
            let j = i32::from(codes[*at]);
            *at += 1;
            j
        }
    };
    (j, word & SPANS_MASK)
}

/// The result of [`Sweeper::dead_screen`].
#[derive(Debug)]
struct Screen {
    /// Per grid state: [`DEAD`] (certainly no step into P0 or the domain)
    /// or [`PENDING`].
    table: Vec<u8>,
    /// Per (theta_cp, swing) line `(b * (M+1) + c) * (M+1) + d`: bit a set
    /// when state (a, b, c, d) is [`PENDING`] (M < 128).
    rows: Vec<u128>,
    side: usize,
}

impl Screen {
    fn everything_alive(n: usize, side: usize) -> Self {
        Screen {
            table: vec![PENDING; n],
            rows: Vec::new(),
            side,
        }
    }

    /// Whether a surrounding set holds a state the screen found dead: per
    /// (theta_cp, swing) line of the set, its r_cp bits must all be set.
    #[inline]
    fn touches_dead(&self, cell: &Cell) -> bool {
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

/// A code before encoding: landing `j` (of slot `k = q * inputs + j`, the
/// caller reduces it) above the packed spans of `cell`.
#[inline]
fn code_key(j: usize, cell: Cell) -> u32 {
    (j as u32) << SPANS_BITS | u32::from(pack_spans(cell.spans[0], cell.spans[1]))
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

/// Lookup tables holding exactly the values [`Problem::successor`] computes
/// for grid states and grid inputs.
#[derive(Debug)]
pub struct Sweeper<'p> {
    problem: &'p Problem,
    side: usize,
    inputs: usize,
    /// exp(omega0 tau) for `[swing index * inputs + j]`.
    growth: Vec<f64>,
    r_cp: Vec<f64>,
    cos_theta: Vec<f64>,
    sin_theta: Vec<f64>,
    ux: Vec<f64>,
    uy: Vec<f64>,
    swing_next: Vec<Option<[AxisSpan; 2]>>,
    /// CoP choices per landing (E1; 1 for the paper's model).
    choices: usize,
    /// Inner bound of P0: squared r_cp' *below* which the step certainly
    /// lands in P0 (inside the new foot, `(w (1 - PRUNE_MARGIN))^2`). The
    /// opposite side from [`crate::Candidate::p0_outer_r2`].
    p0_inner_r2: f64,
    /// Per input: squared radius above which the reset ICP is certainly
    /// outside r_cp,max and outside P0 (disk, or capsule of length r_u).
    dead_r2: Vec<f64>,
    /// Per input: squared radius from which the reset ICP certainly misses
    /// P0 ([`crate::Candidate::p0_outer_r2`]).
    p0_outer_r2: Vec<f64>,
    /// The rows classify their slots at once ([`Row::words`]): the paper's
    /// model with the disk P0 on a grid whose codes are cached.
    quick_words: bool,
    /// Per input: the radius above which a reset ICP outside P0 is outside
    /// the domain (r_cp,max; `-inf` for an input without swing spans).
    domain_r: Vec<f64>,
}

/// Per-thread scratch for one state's row of inputs: for every CoP choice
/// q (one for the paper's model) and grid landing j, at `q * inputs + j`.
#[derive(Debug, Default)]
struct Row {
    /// cos and sin theta_cp of the row's state.
    cos_theta: f64,
    sin_theta: f64,
    /// Touchdown ICP `(a, b)` in the state's ICP frame ([`crate::Model::touchdown_ab`]).
    r_hat: Vec<f64>,
    across: Vec<f64>,
    alpha: Vec<f64>,
    beta: Vec<f64>,
    r2: Vec<f64>,
    /// The reset ICP's approximate angle in theta_cp cells
    /// ([`crate::kernel::theta_cells_body`]); empty with several CoP
    /// choices.
    theta: Vec<f64>,
    /// The slots that may not lead outside (`r2 <= dead_r2`; with
    /// [`Sweeper::quick_words`], those whose word is not [`WORD_OUTSIDE`]),
    /// in increasing order; empty with several CoP choices.
    slots: Vec<u32>,
    /// With [`Sweeper::quick_words`], per slot: [`WORD_OUTSIDE`],
    /// [`WORD_CAPTURED`], [`WORD_CELL`] with the packed spans ([`pack_spans`])
    /// of two-index spans in the low bits, or [`WORD_EXACT`].
    words: Vec<u32>,
    /// With [`Sweeper::quick_words`]: some slot's word is [`WORD_CAPTURED`].
    captured: bool,
}

/// A slot's word ([`Row::words`]): the successor is outside.
const WORD_OUTSIDE: u32 = 0;
/// A slot's word: the successor is captured (in P0).
const WORD_CAPTURED: u32 = 1 << 16;
/// A slot's word: the successor is the surrounding set of two-index r_cp
/// and theta_cp spans packed in the word's low bits (the swing spans
/// follow from the landing).
const WORD_CELL: u32 = 2 << 16;
/// A slot's word: only [`Problem::classify_reset_cells`] decides.
const WORD_EXACT: u32 = 3 << 16;
/// The kind bits of a word.
const WORD_KIND: u32 = 3 << 16;

/// How a slot of [`Sweeper::quick_words`] rows gets its word, with the
/// numbers copied out of the problem (so that a loop keeps them in
/// registers).
#[derive(Debug, Clone, Copy)]
struct WordRule {
    /// Foot radius w, m.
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
struct FillRow<'s, 'p> {
    sweeper: &'s Sweeper<'p>,
    coords: [u32; 4],
    row: &'s mut Row,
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

/// [`Sweeper::fill_row`] of [`Sweeper::quick_words`] rows as a
/// [`crate::simd::Kernel`]: their one pass (the angle's division, the
/// radius' square root and the words) is bound by arithmetic, where
/// AVX-512 pays (the paper's model at M = 40: 10.0 s against 12.6 s).
struct QuickFillRow<'s, 'p>(FillRow<'s, 'p>);

impl crate::simd::Kernel for QuickFillRow<'_, '_> {
    type Output = ();
    #[inline(always)]
    fn run(self) {
        self.0.run();
    }
}

/// The cached surrounding sets of one chunk of [`CHUNK_STATES`] states.
#[derive(Debug, Default)]
struct ChunkCache {
    /// `offsets[k]..offsets[k+1]` indexes `codes` for the chunk's state k.
    offsets: Vec<u32>,
    /// The code words ([`put_code`]).
    codes: Vec<u16>,
}

/// Table value of a state still without a level during a cached solve.
const PENDING: u8 = UNCAPTURABLE - 1;
/// Table value of a state proven uncapturable during a cached solve.
const DEAD: u8 = UNCAPTURABLE;

enum CodeStatus {
    /// Every grid state of the set is in P_limit.
    Within,
    /// Some grid state is not (yet).
    Blocked,
    /// Some grid state is proven uncapturable.
    Dead,
}

impl<'p> Sweeper<'p> {
    /// Builds the lookup tables: O((M+1)^4) memory and time.
    pub fn new(problem: &'p Problem) -> Self {
        let grid = problem.grid();
        let model = problem.model();
        let side = grid.side();
        let inputs = grid.input_count();
        let [ax_r, ax_th, ax_rs, ax_ts] = *grid.axes();
        // U_grid in input order, with the per-input parts precomputed
        let set = crate::candidates::CandidateSet::new(problem, 1);
        let cands = set.as_slice();
        let mut growth = Vec::with_capacity(side * side * inputs);
        for i2 in 0..side as u32 {
            for i3 in 0..side as u32 {
                let swing = crate::Polar::new(ax_rs.value(i2), ax_ts.value(i3));
                growth.extend(
                    cands
                        .iter()
                        .map(|c| model.growth(model.step_duration_s(swing, c.input))),
                );
            }
        }
        let w = model.foot_radius_m();
        Sweeper {
            problem,
            side,
            inputs,
            growth,
            r_cp: (0..side as u32).map(|i| ax_r.value(i)).collect(),
            cos_theta: (0..side as u32).map(|i| ax_th.value(i).cos()).collect(),
            sin_theta: (0..side as u32).map(|i| ax_th.value(i).sin()).collect(),
            ux: set.x_m().to_vec(),
            uy: set.y_m().to_vec(),
            swing_next: cands.iter().map(|c| c.swing_next).collect(),
            choices: model.cop_choices().len(),
            p0_inner_r2: crate::problem::r2_certainly_below(w),
            dead_r2: cands.iter().map(|c| c.dead_r2).collect(),
            p0_outer_r2: cands.iter().map(|c| c.p0_outer_r2).collect(),
            quick_words: model.cop_choices().len() == 1
                && model.zero_step() == crate::ZeroStep::Disk
                && model.double_support_s() == 0.0
                && grid.m() <= MAX_CACHED_GRID,
            domain_r: cands
                .iter()
                .map(|c| match c.swing_next {
                    Some(_) => model.icp_max_m(),
                    None => f64::NEG_INFINITY,
                })
                .collect(),
        }
    }

    /// The problem swept.
    pub fn problem(&self) -> &Problem {
        self.problem
    }

    /// Fills `row` with the reset ICP `(alpha, beta)` and its squared radius
    /// for grid state `coords`, every CoP choice and every grid landing
    /// (eqs. 7-15 from the tables; branch-free loops the compiler
    /// vectorises).
    fn fill_row(&self, coords: [u32; 4], row: &mut Row) {
        let kernel = FillRow {
            sweeper: self,
            coords,
            row,
        };
        if self.quick_words {
            crate::simd::run(QuickFillRow(kernel));
        } else {
            crate::simd::run(kernel);
        }
    }

    /// The body of [`Sweeper::fill_row`]: the reset rows, the angles in
    /// theta_cp cells of their ICPs and the slots that may not lead
    /// outside.
    #[inline(always)]
    fn fill_row_body(&self, coords: [u32; 4], row: &mut Row) {
        let model = self.problem.model();
        let w = model.foot_radius_m();
        let r_cp = self.r_cp[coords[0] as usize];
        let c = self.cos_theta[coords[1] as usize];
        let s = self.sin_theta[coords[1] as usize];
        let growth = self.growth_row(coords);
        (row.cos_theta, row.sin_theta) = (c, s);
        let len = self.inputs * self.choices;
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
        if self.quick_words {
            // one pass: reset ICPs, their angles and the slots' words
            self.quick_row(
                crate::kernel::touchdown_gain_base(r_cp, w),
                (c, s),
                growth,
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
                    crate::kernel::touchdown_gain_base(r_cp, w),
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

    /// From a row's reset ICPs: their angles in theta_cp cells and the
    /// slots that may not lead outside (branch-free).
    #[inline(always)]
    fn finish_row(&self, row: &mut Row) {
        row.theta.clear();
        // E1's rows are classified sparsely (landing by landing, the first
        // capture ends the state): their angles are formed where needed
        if self.choices == 1 {
            row.theta.extend_from_slice(&row.alpha);
            crate::kernel::theta_cells_body(
                &mut row.theta,
                &row.beta,
                self.problem.grid().inv_theta_spacing(),
            );
        }
        row.slots.clear();
        if self.choices > 1 {
            return;
        }
        if self.quick_words {
            self.classify_row(row);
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

    /// The rows of [`Sweeper::quick_words`] in one pass (the sizes set by
    /// the caller): what [`crate::kernel::reset_row`], then
    /// [`crate::kernel::theta_cells_body`] and [`Sweeper::classify_row`]
    /// write, bit for bit, lane by lane (the touchdown ICP's `across` stays
    /// 0, as the paper's CoP has it).
    #[inline(always)]
    fn quick_row(&self, gain_base: (f64, f64), cs: (f64, f64), growth: &[f64], row: &mut Row) {
        let inv_spacing = self.problem.grid().inv_theta_spacing();
        row.theta.resize(row.r2.len(), 0.0);
        row.words.resize(row.r2.len(), WORD_OUTSIDE);
        let mut captured = false;
        let words = self.word_rule();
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
    /// with the disk P0 ([`Sweeper::quick_words`]): what
    /// [`Sweeper::successor`] decides for each slot, in one branch-free
    /// loop, wherever it decides by comparisons alone (the squared radius
    /// against the input's reach and P0's inner bound, the radius against
    /// the foot, r_cp,max and the input's swing domain, and
    /// [`crate::Grid::quick_two_spans`]); [`WORD_EXACT`] elsewhere.
    #[inline(always)]
    fn classify_row(&self, row: &mut Row) {
        row.words.resize(row.r2.len(), WORD_OUTSIDE);
        let mut captured = false;
        let words = self.word_rule();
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

    /// The numbers of [`WordRule::word`] for this sweeper.
    #[inline]
    fn word_rule(&self) -> WordRule {
        WordRule {
            w: self.problem.model().foot_radius_m(),
            p0_inner_r2: self.p0_inner_r2,
            spans: self.problem.grid().quick_spans(),
        }
    }

    /// [`Problem::successor`] of the row's state for row slot `k = q *
    /// inputs + j` (CoP choice q, grid landing j). Quick decisions on the
    /// squared radius are taken only where they are certain; everything else
    /// goes through [`Problem::classify_reset`].
    #[inline]
    fn successor(&self, row: &Row, k: usize) -> Successor {
        // (no division for the paper's single choice: this is the hot path)
        let j = if self.choices == 1 {
            k
        } else {
            k % self.inputs
        };
        let r2 = row.r2[k];
        if r2 > self.dead_r2[j] {
            return Successor::Outside;
        }
        if r2 < self.p0_inner_r2 {
            return Successor::Captured;
        }
        let touchdown = crate::model::TouchdownIcp::from_rotated(
            row.r_hat[k],
            row.across[k],
            row.cos_theta,
            row.sin_theta,
        );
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
    fn candidates<'r>(&'r self, row: &'r Row) -> impl Iterator<Item = usize> + 'r {
        // E1's rows keep no slot list ([`Sweeper::finish_row`]): filtered here
        let many = (self.choices > 1).then(|| {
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
    fn decode(&self, j: usize, spans: u16) -> Cell {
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

    /// Does state `idx` have an input of level <= `level` given the table of
    /// P_{level-1}? Recomputes the step map (no cache).
    fn state_reaches(&self, idx: usize, table: &[u8], level: u8, row: &mut Row) -> bool {
        let coords = self.problem.grid().state_coords(idx);
        self.fill_row(coords, row);
        self.candidates(row).any(|j| match self.successor(row, j) {
            Successor::Captured => true,
            Successor::Outside => false,
            Successor::Cell(cell) => {
                level > 1
                    && self
                        .problem
                        .grid()
                        .first_level_above(&cell, table, level - 1)
                        .is_none()
            }
        })
    }

    /// One level of the basin recursion as a pure function: from the table of
    /// P_{level-1} (unassigned states hold [`UNCAPTURABLE`]) to the table of
    /// P_level. Evaluates the step map for every pending pair.
    pub fn sweep(&self, table: &[u8], level: u8) -> Vec<u8> {
        self.sweep_streaming(table, level, &|_| {})
    }

    fn sweep_streaming(
        &self,
        table: &[u8],
        level: u8,
        on_chunk: &(dyn Fn(usize) + Sync),
    ) -> Vec<u8> {
        let mut next = table.to_vec();
        next.par_chunks_mut(CHUNK_STATES)
            .enumerate()
            .for_each(|(ci, chunk)| {
                let base = ci * CHUNK_STATES;
                let mut row = Row::default();
                for (k, out) in chunk.iter_mut().enumerate() {
                    let idx = base + k;
                    if table[idx] == UNCAPTURABLE && self.state_reaches(idx, table, level, &mut row)
                    {
                        *out = level;
                    }
                }
                on_chunk(chunk.len());
            });
        next
    }

    /// Status of a cached code against the table of P_{limit}.
    #[inline]
    fn code_status(&self, j: usize, spans: u16, table: &[u8], limit: u8) -> CodeStatus {
        match self
            .problem
            .grid()
            .first_level_above(&self.decode(j, spans), table, limit)
        {
            None => CodeStatus::Within,
            Some(DEAD) => CodeStatus::Dead,
            Some(_) => CodeStatus::Blocked,
        }
    }

    /// A level sweep over the code cache. Codes that touch a dead state are
    /// dropped for good; a pending state left without codes is dead (every
    /// input leads outside or to a dead state). The kept codes are written
    /// back in place: a kept code takes one word more than it did only
    /// after a dropped one freed at least one, so writing never overtakes
    /// reading.
    fn sweep_cached(
        &self,
        table: &[u8],
        level: u8,
        cache: &mut [ChunkCache],
        on_chunk: &(dyn Fn(usize) + Sync),
    ) -> Vec<u8> {
        let mut next = table.to_vec();
        next.par_chunks_mut(CHUNK_STATES)
            .zip(cache.par_iter_mut())
            .enumerate()
            .for_each(|(ci, (out, cc))| {
                let base = ci * CHUNK_STATES;
                let mut write = 0usize;
                for k in 0..out.len() {
                    let (lo, hi) = (cc.offsets[k] as usize, cc.offsets[k + 1] as usize);
                    cc.offsets[k] = write as u32;
                    if table[base + k] != PENDING {
                        continue;
                    }
                    let start = write;
                    let mut hit = false;
                    let (mut at, mut read_prev, mut write_prev) = (lo, -1i32, -1i32);
                    while at < hi {
                        let (j, spans) = read_code(&cc.codes, &mut at, read_prev);
                        read_prev = j;
                        match self.code_status(j as usize, spans, table, level - 1) {
                            CodeStatus::Within => {
                                hit = true;
                                break;
                            }
                            CodeStatus::Blocked => {
                                debug_assert!(write < at, "in-place write overtook reading");
                                write += put_code(&mut cc.codes, write, write_prev, j, spans);
                                write_prev = j;
                            }
                            CodeStatus::Dead => {}
                        }
                    }
                    if hit {
                        out[k] = level;
                        write = start;
                    } else if write == start {
                        out[k] = DEAD;
                    }
                }
                cc.offsets[out.len()] = write as u32;
                cc.codes.truncate(write);
                on_chunk(out.len());
            });
        next
    }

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
    fn dead_screen(&self) -> Screen {
        let grid = self.problem.grid();
        let model = self.problem.model();
        let n = grid.state_count();
        let s = self.side;
        if model.double_support_s() > 0.0 || s > 128 {
            return Screen::everything_alive(n, s);
        }
        let rows = self.screen_rows(None);
        let s3 = s * s * s;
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
        let w = model.foot_radius_m();
        let ax_r = grid.axes()[0];
        let (r_min, inv_h, m) = (ax_r.min(), 1.0 / ax_r.spacing(), grid.m());
        let all = if s == 128 {
            u128::MAX
        } else {
            (1u128 << s) - 1
        };
        // (along, spread): the paper's choice, w along theta_cp; with
        // several choices (E1) every CoP lies in the foot disk, |c| <= w, so
        // every choice's touchdown ICP lies within |1 - g| w of the
        // CoP-at-centre one: one test with the reach widened by that
        let (along, spread) = if model.cop_choices().len() == 1 {
            (w, 0.0)
        } else {
            (0.0, w * (1.0 + SCREEN_MARGIN))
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

    /// Level 1 of one state: 1 when an input reaches P0, [`DEAD`] when no
    /// code is left, else [`PENDING`] with the state's codes appended to
    /// `out` (the in-domain (landing, surrounding set) pairs, deduplicated
    /// over the CoP choices, without those touching a state of `screen`
    /// that is [`DEAD`]; none when `keep` is false).
    fn state_level_one(
        &self,
        idx: usize,
        screen: &Screen,
        keep: bool,
        row: &mut Row,
        scratch: &mut Vec<u32>,
        out: &mut Vec<u16>,
    ) -> u8 {
        if screen.table[idx] == DEAD {
            return DEAD;
        }
        let grid = self.problem.grid();
        self.fill_row(grid.state_coords(idx), row);
        scratch.clear();
        if self.quick_words {
            if row.captured {
                return 1;
            }
            for &k in &row.slots {
                let k = k as usize;
                let word = row.words[k];
                let cell = if word & WORD_KIND == WORD_CELL {
                    self.decode(k, word as u16 & SPANS_MASK)
                } else {
                    match self.successor(row, k) {
                        Successor::Captured => return 1,
                        Successor::Outside => continue,
                        Successor::Cell(c) => c,
                    }
                };
                if keep && !screen.touches_dead(&cell) {
                    scratch.push(code_key(k, cell));
                }
            }
        } else if self.choices == 1 {
            for k in self.candidates(row) {
                match self.successor(row, k) {
                    Successor::Captured => return 1,
                    Successor::Outside => {}
                    Successor::Cell(c) => {
                        if keep && !screen.touches_dead(&c) {
                            scratch.push(code_key(k, c));
                        }
                    }
                }
            }
        } else {
            // landing-major, so that codes come in increasing landing order
            // and several CoP choices leading to one surrounding set are
            // deduplicated among the landing's own (no sort)
            for j in 0..self.inputs {
                let first = scratch.len();
                for q in 0..self.choices {
                    let k = q * self.inputs + j;
                    if row.r2[k] > self.dead_r2[j] {
                        continue;
                    }
                    match self.successor(row, k) {
                        Successor::Captured => return 1,
                        Successor::Outside => {}
                        Successor::Cell(c) => {
                            let key = code_key(j, c);
                            if keep && !scratch[first..].contains(&key) && !screen.touches_dead(&c)
                            {
                                scratch.push(key);
                            }
                        }
                    }
                }
            }
        }
        if !keep {
            return PENDING;
        }
        if scratch.is_empty() {
            return DEAD;
        }
        let mut prev = -1i32;
        for &code in scratch.iter() {
            let j = (code >> SPANS_BITS) as i32;
            push_code(out, prev, j, code as u16 & SPANS_MASK);
            prev = j;
        }
        PENDING
    }

    /// Level 1 with the code cache built on the way. Returns the table
    /// (pending states hold [`PENDING`], states without any input inside the
    /// domain or whose every code touches such a state [`DEAD`]) and the
    /// cache (`None` when it would exceed `budget_words` 16-bit words, or
    /// for grids above [`MAX_CACHED_GRID`]; the table then holds
    /// [`UNCAPTURABLE`] for every state without level 1).
    fn first_level(
        &self,
        budget_words: usize,
        on_chunk: &(dyn Fn(usize) + Sync),
    ) -> (Vec<u8>, Option<Vec<ChunkCache>>) {
        let n = self.problem.grid().state_count();
        let cacheable = self.problem.grid().m() <= MAX_CACHED_GRID;
        let screen = if cacheable {
            self.dead_screen()
        } else {
            Screen::everything_alive(n, self.side)
        };
        let stored = AtomicUsize::new(0);
        let over = AtomicBool::new(!cacheable);
        let parts: Vec<(Vec<u8>, ChunkCache)> = (0..n.div_ceil(CHUNK_STATES))
            .into_par_iter()
            .map(|ci| {
                let lo = ci * CHUNK_STATES;
                let hi = (lo + CHUNK_STATES).min(n);
                let keep = !over.load(Ordering::Relaxed);
                let mut cc = ChunkCache {
                    offsets: Vec::with_capacity(hi - lo + 1),
                    codes: Vec::new(),
                };
                cc.offsets.push(0);
                let mut row = Row::default();
                let mut scratch = Vec::new();
                let levels: Vec<u8> = (lo..hi)
                    .map(|idx| {
                        let start = cc.codes.len();
                        let l = self.state_level_one(
                            idx,
                            &screen,
                            keep,
                            &mut row,
                            &mut scratch,
                            &mut cc.codes,
                        );
                        debug_assert!(l == PENDING || cc.codes.len() == start);
                        cc.offsets.push(cc.codes.len() as u32);
                        l
                    })
                    .collect();
                cc.codes.shrink_to_fit();
                let total = stored.fetch_add(cc.codes.len(), Ordering::Relaxed) + cc.codes.len();
                if total > budget_words || over.load(Ordering::Relaxed) {
                    over.store(true, Ordering::Relaxed);
                    cc = ChunkCache::default();
                }
                on_chunk(hi - lo);
                (levels, cc)
            })
            .collect();
        drop(screen);
        let over = over.load(Ordering::Relaxed);
        let mut table = Vec::with_capacity(n);
        let mut cache = Vec::with_capacity(if over { 0 } else { parts.len() });
        for (levels, cc) in parts {
            table.extend_from_slice(&levels);
            if !over {
                cache.push(cc);
            }
        }
        if over {
            for l in &mut table {
                if *l != 1 {
                    *l = UNCAPTURABLE;
                }
            }
        }
        (table, (!over).then_some(cache))
    }
}

/// What level 1 caches for the grid states `indices`: (codes, 16-bit
/// words) summed over them, states with level 1 or dead counting none;
/// the sample [`crate::budget::estimate`] scales up. Builds the solver's
/// tables and its dead-state screen (a (M+1)-th of level 1's work).
pub(crate) fn sampled_cache(problem: &Problem, indices: &[usize]) -> (u64, u64) {
    if problem.grid().m() > MAX_CACHED_GRID {
        return (0, 0);
    }
    let sweeper = Sweeper::new(problem);
    let screen = sweeper.dead_screen();
    let (mut row, mut scratch, mut words) = (Row::default(), Vec::new(), Vec::new());
    let (mut codes, mut total_words) = (0u64, 0u64);
    for &idx in indices {
        words.clear();
        let level = sweeper.state_level_one(idx, &screen, true, &mut row, &mut scratch, &mut words);
        if level == PENDING {
            let mut at = 0;
            let mut prev = -1;
            while at < words.len() {
                prev = read_code(&words, &mut at, prev).0;
                codes += 1;
            }
            total_words += words.len() as u64;
        }
    }
    (codes, total_words)
}

/// One solve of the basin recursion, configured by builder methods and
/// started by [`Solve::run`] (the shape of argmin's executor):
///
/// ```
/// # use std::sync::atomic::AtomicBool;
/// # use omnicap_core::{Config, Problem, Solve, SolveEvent};
/// # let mut config = Config::nao_paper();
/// # config.analysis.grid = 4;
/// # let problem = Problem::new(&config).unwrap();
/// let stop = AtomicBool::new(false);
/// let show = |e: SolveEvent| {
///     if let SolveEvent::LevelFinished { level, new_states, .. } = e {
///         println!("level {level}: +{new_states}");
///     }
/// };
/// let basin = Solve::new(&problem).observe(&show).cancel(&stop).run().unwrap();
/// # assert_eq!(basin.levels().len(), problem.grid().state_count());
/// ```
///
/// Defaults: no observer, no cancellation, and [`SolveOptions::default`]
/// (a 4 GiB surrounding-set cache budget). None of the settings changes
/// the result.
#[derive(Clone, Copy)]
pub struct Solve<'a> {
    problem: &'a Problem,
    cache_budget_bytes: usize,
    observer: &'a (dyn Fn(SolveEvent) + Sync),
    cancel: Option<&'a AtomicBool>,
}

/// The observer of a [`Solve`] without [`Solve::observe`].
fn ignore_event(_: SolveEvent) {}

impl std::fmt::Debug for Solve<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Solve")
            .field("grid", &self.problem.grid().m())
            .field("cache_budget_bytes", &self.cache_budget_bytes)
            .field("cancel", &self.cancel)
            .finish_non_exhaustive()
    }
}

impl<'a> Solve<'a> {
    /// A solve of `problem` with the defaults above.
    pub fn new(problem: &'a Problem) -> Self {
        Solve {
            problem,
            cache_budget_bytes: SolveOptions::default().cache_budget_bytes,
            observer: &ignore_event,
            cancel: None,
        }
    }

    /// Reports progress to `observer` (called from worker threads; default:
    /// nothing is reported).
    pub fn observe(self, observer: &'a (dyn Fn(SolveEvent) + Sync)) -> Self {
        Solve { observer, ..self }
    }

    /// Stops the solve with [`CoreError::Cancelled`] at the next level once
    /// `flag` is true (default: never cancelled).
    pub fn cancel(self, flag: &'a AtomicBool) -> Self {
        Solve {
            cancel: Some(flag),
            ..self
        }
    }

    /// Memory for the surrounding-set code cache, bytes (default 4 GiB,
    /// [`SolveOptions::cache_budget_bytes`]); past it later levels
    /// recompute the step map (slower, same table).
    pub fn cache_budget_bytes(self, bytes: usize) -> Self {
        Solve {
            cache_budget_bytes: bytes,
            ..self
        }
    }

    /// Takes every setting of `options` (as from
    /// [`crate::budget::estimate`]'s caller).
    pub fn options(self, options: &SolveOptions) -> Self {
        self.cache_budget_bytes(options.cache_budget_bytes)
    }

    /// Solves the basin recursion to its fixed point (Algorithm 1 with the
    /// stopping rule P_N = P_{N-1}).
    ///
    /// Runs on the caller's rayon pool: the global pool, or the one the
    /// caller entered with `ThreadPool::install`. The result does not
    /// depend on it.
    ///
    /// # Errors
    ///
    /// [`CoreError::Cancelled`] when the cancel flag was set,
    /// [`CoreError::LevelOverflow`] when the recursion passes [`MAX_LEVEL`].
    pub fn run(self) -> Result<Basin> {
        solve(
            self.problem,
            &SolveOptions {
                cache_budget_bytes: self.cache_budget_bytes,
            },
            self.observer,
            self.cancel,
        )
    }
}

/// The driver behind [`Solve::run`]: reports progress through `on_event`
/// and stops early when `cancel` becomes true.
fn solve(
    problem: &Problem,
    options: &SolveOptions,
    on_event: &(dyn Fn(SolveEvent) + Sync),
    cancel: Option<&AtomicBool>,
) -> Result<Basin> {
    let is_cancelled = || cancel.is_some_and(|c| c.load(Ordering::Relaxed));
    let sweeper = Sweeper::new(problem);
    let n = problem.grid().state_count();
    let mut counts = Vec::new();

    let started = Instant::now();
    on_event(SolveEvent::LevelStarted {
        level: 1,
        pending: n,
    });
    let done = AtomicUsize::new(0);
    let report = |level: u8, total: usize| {
        let done = &done;
        move |k: usize| {
            let d = done.fetch_add(k, Ordering::Relaxed) + k;
            on_event(SolveEvent::Progress {
                level,
                done: d,
                total,
            });
        }
    };
    let (mut table, mut cache) = sweeper.first_level(options.cache_budget_bytes / 2, &report(1, n));
    let added = table.iter().filter(|&&l| l == 1).count();
    tracing::debug!(
        level = 1,
        added,
        cached_words = cache
            .as_ref()
            .map(|c| c.iter().map(|cc| cc.codes.len()).sum::<usize>()),
        "level finished"
    );
    on_event(SolveEvent::LevelFinished {
        level: 1,
        new_states: added,
        seconds: started.elapsed().as_secs_f64(),
    });
    if cache.is_none() {
        tracing::info!(
            "surrounding-set cache exceeds its budget; recomputing the step map per level"
        );
    }
    let mut pending = n - added;
    if added > 0 {
        counts.push(added as u64);
    }
    let mut level = 1u8;
    while added_last(&counts, level) {
        if is_cancelled() {
            return Err(CoreError::Cancelled);
        }
        if level >= MAX_LEVEL {
            return Err(CoreError::LevelOverflow(MAX_LEVEL));
        }
        level += 1;
        let started = Instant::now();
        on_event(SolveEvent::LevelStarted { level, pending });
        done.store(0, Ordering::Relaxed);
        let next = match cache.as_mut() {
            Some(c) => sweeper.sweep_cached(&table, level, c, &report(level, n)),
            None => sweeper.sweep_streaming(&table, level, &report(level, n)),
        };
        let added = next.iter().filter(|&&l| l == level).count();
        table = next;
        pending -= added;
        tracing::debug!(level, added, "level finished");
        on_event(SolveEvent::LevelFinished {
            level,
            new_states: added,
            seconds: started.elapsed().as_secs_f64(),
        });
        if added > 0 {
            counts.push(added as u64);
        }
    }
    for l in &mut table {
        if *l == PENDING {
            *l = UNCAPTURABLE;
        }
    }
    debug_assert!(table.iter().all(|&l| is_valid_level(l)));
    debug_assert_eq!(count_levels(&table), counts);
    let basin = Basin {
        levels: table,
        new_states_per_level: counts,
    };
    let on_face = basin.capturable_on_outer_face(problem.grid());
    if on_face > 0 {
        tracing::info!(
            on_face,
            "capturable states on the r_cp = r_cp,max face: analysis.icp_max_m may be too small to contain the basin"
        );
    }
    Ok(basin)
}

/// A level table entry a [`Basin`] may hold: N in `1..=MAX_LEVEL` or
/// [`UNCAPTURABLE`].
fn is_valid_level(level: u8) -> bool {
    (1..=MAX_LEVEL).contains(&level) || level == UNCAPTURABLE
}

/// |P_N \ P_{N-1}| for N = 1 up to the highest level in a valid table.
fn count_levels(levels: &[u8]) -> Vec<u64> {
    let mut counts = vec![0u64; MAX_LEVEL as usize + 1];
    for &l in levels {
        if l != UNCAPTURABLE {
            counts[l as usize] += 1;
        }
    }
    let last = counts.iter().rposition(|&c| c > 0).unwrap_or(0);
    counts[1..=last].to_vec()
}

/// True when level `level` added states (so level + 1 must be computed).
fn added_last(counts: &[u64], level: u8) -> bool {
    counts.len() == level as usize
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::problem::PRUNE_MARGIN;
    use crate::simd::Isa;
    use crate::{Config, ZeroStep};

    fn sweeper_problem(zero_step: ZeroStep) -> Problem {
        let mut c = Config::nao_paper();
        c.analysis.grid = 8;
        c.analysis.zero_step = zero_step;
        Problem::new(&c).unwrap()
    }

    #[test]
    fn basin_constructors_check_length_levels_and_counts() {
        let mut c = Config::nao_paper();
        c.analysis.grid = 2;
        let p = Problem::new(&c).unwrap();
        let grid = p.grid();
        let n = grid.state_count();
        assert_eq!(n, 81);
        let mut levels = vec![UNCAPTURABLE; n];
        levels[0] = 1;
        levels[1] = 1;
        levels[5] = 3;
        levels[7] = MAX_LEVEL;
        let b = Basin::from_levels(grid, levels.clone()).unwrap();
        let mut expected = vec![0u64; MAX_LEVEL as usize];
        expected[0] = 2;
        expected[2] = 1;
        expected[MAX_LEVEL as usize - 1] = 1;
        assert_eq!(b.new_states_per_level(), expected.as_slice());
        assert_eq!(b.levels(), levels.as_slice());
        assert_eq!(b.capturable(), 4);
        assert_eq!(
            Basin::with_counts(grid, levels.clone(), expected.clone()).unwrap(),
            b
        );
        // an empty basin has no counts
        let empty = Basin::from_levels(grid, vec![UNCAPTURABLE; n]).unwrap();
        assert!(empty.new_states_per_level().is_empty());
        assert_eq!(empty.converged_at(), 0);

        // wrong length, one short and one long
        for len in [n - 1, n + 1] {
            assert_eq!(
                Basin::from_levels(grid, vec![UNCAPTURABLE; len]),
                Err(CoreError::TableSize {
                    expected: n,
                    got: len
                })
            );
        }
        // level 0 and the values between MAX_LEVEL and UNCAPTURABLE
        for bad in [0, MAX_LEVEL + 1, UNCAPTURABLE - 1] {
            let mut l = levels.clone();
            l[9] = bad;
            assert_eq!(
                Basin::from_levels(grid, l),
                Err(CoreError::InvalidLevel {
                    index: 9,
                    level: bad
                })
            );
        }
        // counts: one off, one missing, a trailing zero
        let mut off = expected.clone();
        off[2] = 2;
        assert_eq!(
            Basin::with_counts(grid, levels.clone(), off),
            Err(CoreError::LevelCounts {
                level: 3,
                stored: Some(2),
                counted: Some(1)
            })
        );
        let short = expected[..MAX_LEVEL as usize - 1].to_vec();
        assert_eq!(
            Basin::with_counts(grid, levels.clone(), short),
            Err(CoreError::LevelCounts {
                level: MAX_LEVEL as usize,
                stored: None,
                counted: Some(1)
            })
        );
        let mut trailing = vec![2u64];
        trailing.push(0);
        let mut two = vec![UNCAPTURABLE; n];
        two[0] = 1;
        two[1] = 1;
        assert_eq!(
            Basin::with_counts(grid, two, trailing),
            Err(CoreError::LevelCounts {
                level: 2,
                stored: Some(0),
                counted: None
            })
        );
        let e = Basin::with_counts(grid, vec![UNCAPTURABLE; n], vec![0]).unwrap_err();
        assert!(e.to_string().contains("the table gives no count"), "{e}");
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
                        assert_eq!(sweeper.quick_words, zero_step == ZeroStep::Disk);
                        if sweeper.quick_words {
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

    /// Slot `k`'s word in a row with [`Sweeper::quick_words`] says what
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
            assert!(sweeper.quick_words);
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
            assert!(
                !Sweeper::new(&problem).quick_words,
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

    /// Spans at the largest cached grid and every landing step (the same,
    /// next, the one after, far, the largest index) survive the word
    /// stream, and in-place rewriting after drops never overtakes reading.
    #[test]
    fn code_words_round_trip_at_the_largest_cached_grid() {
        let m = MAX_CACHED_GRID as u16;
        let last = (i32::from(m) + 1).pow(2) - 1;
        let spans: Vec<u16> = [(0, 0), (m, m - 1), (m - 1, m)]
            .iter()
            .flat_map(|&(a, b)| {
                [(false, true), (true, false), (true, true)].map(|(ta, tb)| {
                    pack_spans(AxisSpan { lo: a, two: ta }, AxisSpan { lo: b, two: tb })
                })
            })
            .collect();
        for (i, &bits) in spans.iter().enumerate() {
            let [a, b] = unpack_spans(bits);
            assert_eq!(pack_spans(a, b), bits, "spans {i}");
        }
        let landings = [0, 0, 1, 3, 4, 5, 40, 41, 43, last - 1, last];
        let mut words = Vec::new();
        let mut prev = -1;
        for (i, &j) in landings.iter().enumerate() {
            push_code(&mut words, prev, j, spans[i % spans.len()]);
            prev = j;
        }
        let (mut at, mut prev) = (0, -1);
        for (i, &j) in landings.iter().enumerate() {
            let (got, bits) = read_code(&words, &mut at, prev);
            assert_eq!((got, bits), (j, spans[i % spans.len()]), "code {i}");
            prev = got;
        }
        assert_eq!(at, words.len());
        // keep every other code, rewriting in place as sweep_cached does
        let (mut at, mut read_prev, mut write, mut write_prev) = (0, -1, 0, -1);
        let mut kept = Vec::new();
        let mut i = 0;
        while at < words.len() {
            let (j, bits) = read_code(&words, &mut at, read_prev);
            read_prev = j;
            if i % 2 == 1 {
                assert!(write < at);
                write += put_code(&mut words, write, write_prev, j, bits);
                write_prev = j;
                kept.push((j, bits));
            }
            i += 1;
        }
        words.truncate(write);
        let (mut at, mut prev) = (0, -1);
        for &want in &kept {
            let got = read_code(&words, &mut at, prev);
            assert_eq!(got, want);
            prev = got.0;
        }
        assert_eq!(at, words.len());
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

    /// With CoP choices (E1) the cached solve (landing-major codes,
    /// deduplicated per landing, screened) gives the streaming solve's table,
    /// and that table is the fixed point of L (the least over landings and
    /// choices, [`Problem::input_level`]).
    #[test]
    fn cop_choices_cached_equals_streaming_and_fixed_point() {
        for zero_step in [ZeroStep::Disk, ZeroStep::Capsule] {
            let mut c = Config::nao_paper();
            c.analysis.grid = 6;
            c.analysis.zero_step = zero_step;
            c.analysis.cop = crate::config::CopConfig {
                rings: 2,
                directions: 4,
            };
            let p = Problem::new(&c).unwrap();
            let cached = Solve::new(&p).run().unwrap();
            let streaming = Solve::new(&p).cache_budget_bytes(0).run().unwrap();
            assert_eq!(cached, streaming, "{zero_step:?}");
            assert!(cached.converged_at() >= 2);
            let grid = p.grid();
            for idx in 0..grid.state_count() {
                let x = grid.state(idx);
                let best = (0..grid.input_count())
                    .map(|j| p.input_level(cached.levels(), &x, grid.input(j)))
                    .min()
                    .unwrap();
                assert_eq!(best, cached.levels()[idx], "{zero_step:?} state {idx}");
            }
        }
    }

    /// With double support (E2) the screen marks nothing (the domain test
    /// is on the lift-off ICP).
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

    /// The builder's settings reach the driver: the observer sees every
    /// level, a set cancel flag stops the solve, and the defaults are
    /// those of [`SolveOptions::default`].
    #[test]
    fn solve_builder_observes_cancels_and_keeps_the_defaults() {
        let mut c = Config::nao_paper();
        c.analysis.grid = 6;
        let p = Problem::new(&c).unwrap();
        let plain = Solve::new(&p);
        assert_eq!(
            plain.cache_budget_bytes,
            SolveOptions::default().cache_budget_bytes
        );
        assert!(plain.cancel.is_none());
        let finished = AtomicUsize::new(0);
        let count = |e: SolveEvent| {
            if let SolveEvent::LevelFinished { .. } = e {
                finished.fetch_add(1, Ordering::Relaxed);
            }
        };
        let basin = plain.observe(&count).run().unwrap();
        // every level that added states, and the last one that did not
        assert!(basin.converged_at() >= 2);
        assert_eq!(finished.into_inner(), basin.converged_at() + 1);
        let stop = AtomicBool::new(true);
        assert_eq!(
            Solve::new(&p).cancel(&stop).run(),
            Err(CoreError::Cancelled)
        );
        let streaming = Solve::new(&p)
            .options(&SolveOptions {
                cache_budget_bytes: 0,
            })
            .run()
            .unwrap();
        assert_eq!(streaming, basin);
    }

    #[test]
    fn basin_warnings_name_their_fields() {
        let solve_default = |c: &Config| {
            let p = Problem::new(c).unwrap();
            let b = Solve::new(&p).run().unwrap();
            let fields: Vec<_> = b.warnings(p.grid()).into_iter().map(|w| w.field).collect();
            (b, fields)
        };
        let mut c = Config::nao_paper();
        c.analysis.grid = 6;
        let (b, fields) = solve_default(&c);
        assert!(b.capturable() > 0 && fields.is_empty(), "{fields:?}");
        // M = 2: the basin is empty (issue 11 item 10)
        c.analysis.grid = 2;
        let (b, fields) = solve_default(&c);
        assert_eq!((b.capturable(), fields), (0, vec!["analysis.grid"]));
        // a domain too small for the basin
        c.analysis.grid = 6;
        c.analysis.icp_max_m = 0.08;
        let (b, fields) = solve_default(&c);
        assert!(b.capturable_on_outer_face(&Problem::new(&c).unwrap().grid().clone()) > 0);
        assert_eq!(fields, vec!["analysis.icp_max_m"]);
    }
}
