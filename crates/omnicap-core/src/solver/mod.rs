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
//! [`Problem::classify_reset`](crate::Problem::classify_reset). (For the
//! paper's model with the disk P0, each state's row of pairs is first
//! classified in one branch-free pass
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

// The passes and their rooms, in the order of model.md section 6.2 (the
// recursion and its stopping rule; the level rule L(x, u) of section 6.1 is
// `Problem::classify_reset`, which the rows call):
//
//   screen.rs        before level 1: the dead-state screen, the states none
//                    of whose steps reaches P0 or the domain (`Screen`, the
//                    `ScreenRow` kernel)
//   first_level.rs   level 1 (Algorithm 1 lines 3-11, "P_1 holds the
//                    states from which some admissible step reaches P0"):
//                    every pair once, the surrounding sets kept as codes
//   later_levels.rs  level N >= 2 (lines 12-23, "P_N those from which some
//                    step reaches P_{N-1}"): one pure sweep each, over the
//                    codes or recomputing the step map
//   driver.rs        the loop and its stopping rule P_N = P_{N-1}, with
//                    progress and cancellation (`Solve`, `SolveEvent`,
//                    `SolveOptions`)
//
// and what the passes share:
//
//   sweeper.rs       `Sweeper`: the lookup tables every pass reads
//   rows.rs          one state's row of (CoP choice, landing) slots: the
//                    reset ICPs, the fill kernels, the word rule and
//                    `Sweeper::successor` (where a step leads, section 6.1)
//   codes.rs         the 16-bit code words and the per-chunk code cache
//   basin.rs         the result, `Basin` (the table N(x) and its counts)
//
// Imports run one way: codes <- sweeper <- rows, screen <- first_level,
// later_levels; basin <- driver (`scripts/module_cycles.py` checks it).
// This file holds the public face and the table values the passes share.

mod basin;
mod codes;
mod driver;
mod first_level;
mod later_levels;
mod rows;
mod screen;
mod sweeper;

pub use basin::Basin;
pub use codes::MAX_CACHED_GRID;
pub use driver::{Solve, SolveEvent, SolveOptions};
pub(crate) use first_level::sampled_cache;
pub use sweeper::Sweeper;

use crate::level::Level;

/// States per parallel work item.
const CHUNK_STATES: usize = 512;

/// Table value of a state still without a level during a cached solve
/// ([`Level`]'s `PENDING`).
const PENDING: u8 = Level::PENDING.get();
/// Table value of a state proven uncapturable during a cached solve
/// ([`Level`]'s `DEAD`, the byte of `UNCAPTURABLE`).
const DEAD: u8 = Level::DEAD.get();
