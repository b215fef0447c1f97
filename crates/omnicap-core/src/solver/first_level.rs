//! Level 1 (model.md section 6.2, Algorithm 1 lines 3-11): every pair of
//! the states the screen left is classified once; a state with a step
//! into P0 gets N = 1, the others keep their in-domain surrounding sets as
//! codes for the later levels.

use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};

use rayon::prelude::*;

use super::codes::{ChunkCache, SPANS_BITS, SPANS_MASK, code_key, push_code, read_code};
use super::rows::{Row, WORD_CELL, WORD_KIND};
use super::screen::Screen;
use super::sweeper::RowKind;
use super::{CHUNK_STATES, DEAD, MAX_CACHED_GRID, PENDING, Sweeper};
use crate::level::UNCAPTURABLE;
use crate::problem::{Problem, Successor};

/// Where level 1 of one state puts its codes: the screen's dead states
/// (codes touching one are dropped), whether codes are kept at all, and the
/// state's codes so far.
struct Codes<'a> {
    screen: &'a Screen,
    keep: bool,
    scratch: &'a mut Vec<u32>,
}

impl<'p> Sweeper<'p> {
    /// Level 1 of one state: 1 when an input reaches P0, [`DEAD`] when no
    /// code is left, else [`PENDING`] with the state's codes appended to
    /// `out` (the in-domain (landing, surrounding set) pairs, deduplicated
    /// over the CoP choices, without those touching a state of `screen`
    /// that is [`DEAD`]; none when `keep` is false). The row's kind says
    /// how its slots are read.
    fn state_level_one(
        &self,
        idx: usize,
        screen: &Screen,
        keep: bool,
        row: &mut Row,
        scratch: &mut Vec<u32>,
        out: &mut Vec<u16>,
    ) -> u8 {
        if let RowKind::Sole { .. } = self.kind
            && self.balanced[idx] == 0
        {
            // feet.md F3: the ICP inside the support sole, level 0
            return 0;
        }
        if screen.table[idx] == DEAD {
            return DEAD;
        }
        let grid = self.problem.grid();
        self.fill_row(grid.state_coords(idx), row);
        scratch.clear();
        let codes = Codes {
            screen,
            keep,
            scratch: &mut *scratch,
        };
        let captured = match self.kind {
            RowKind::Words { .. } => self.level_one_words(row, codes),
            RowKind::Paper => self.level_one_slots(row, codes),
            RowKind::Sole { count: 1, .. } => self.level_one_sole(row, codes),
            RowKind::Choices { count } | RowKind::Sole { count, .. } => {
                self.level_one_by_landing(row, count, codes)
            }
        };
        if captured {
            return 1;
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

    /// [`RowKind::Words`]: whether a slot reaches P0, the codes of the
    /// others from their words (the exact test where the word leaves it).
    #[inline]
    fn level_one_words(&self, row: &Row, codes: Codes<'_>) -> bool {
        if row.captured {
            return true;
        }
        for &k in &row.slots {
            let k = k as usize;
            let word = row.words[k];
            let cell = if word & WORD_KIND == WORD_CELL {
                self.decode(k, word as u16 & SPANS_MASK)
            } else {
                match self.successor(row, k) {
                    Successor::Captured => return true,
                    Successor::Outside => continue,
                    Successor::Cell(c) => c,
                }
            };
            if codes.keep && !codes.screen.touches_dead(&cell) {
                codes.scratch.push(code_key(k, cell));
            }
        }
        false
    }

    /// [`RowKind::Paper`]: whether a slot of the row's list reaches P0, the
    /// codes of the others.
    #[inline]
    fn level_one_slots(&self, row: &Row, codes: Codes<'_>) -> bool {
        for k in self.candidates(row) {
            match self.successor(row, k) {
                Successor::Captured => return true,
                Successor::Outside => {}
                Successor::Cell(c) => {
                    if codes.keep && !codes.screen.touches_dead(&c) {
                        codes.scratch.push(code_key(k, c));
                    }
                }
            }
        }
        false
    }

    /// [`RowKind::Sole`]: whether a slot of the row's list reaches P0 or a
    /// surrounding set of balanced states only (L = 1 + 0, feet.md F3), the
    /// codes of the others.
    #[inline]
    fn level_one_sole(&self, row: &Row, codes: Codes<'_>) -> bool {
        let grid = self.problem.grid();
        for k in self.candidates(row) {
            match self.successor(row, k) {
                Successor::Captured => return true,
                Successor::Outside => {}
                Successor::Cell(c) => {
                    if grid.first_level_above(&c, &self.balanced, 0).is_none() {
                        return true;
                    }
                    if codes.keep && !codes.screen.touches_dead(&c) {
                        codes.scratch.push(code_key(k, c));
                    }
                }
            }
        }
        false
    }

    /// [`RowKind::Choices`] with `choices` CoP choices (and
    /// [`RowKind::Sole`] with more than one): whether a slot reaches P0
    /// (for a sole, or a surrounding set of balanced states only, L = 1 +
    /// 0), the codes of the others landing by landing.
    #[inline]
    fn level_one_by_landing(&self, row: &Row, choices: usize, codes: Codes<'_>) -> bool {
        let sole = matches!(self.kind, RowKind::Sole { .. });
        let grid = self.problem.grid();
        // landing-major, so that codes come in increasing landing order
        // and several CoP choices leading to one surrounding set are
        // deduplicated among the landing's own (no sort)
        for j in 0..self.inputs {
            let first = codes.scratch.len();
            for q in 0..choices {
                let k = q * self.inputs + j;
                if row.r2[k] > self.dead_r2[j] {
                    continue;
                }
                match self.successor(row, k) {
                    Successor::Captured => return true,
                    Successor::Outside => {}
                    Successor::Cell(c) => {
                        if sole && grid.first_level_above(&c, &self.balanced, 0).is_none() {
                            return true;
                        }
                        let key = code_key(j, c);
                        if codes.keep
                            && !codes.scratch[first..].contains(&key)
                            && !codes.screen.touches_dead(&c)
                        {
                            codes.scratch.push(key);
                        }
                    }
                }
            }
        }
        false
    }

    /// Level 1 with the code cache built on the way. Returns the table
    /// (pending states hold [`PENDING`], states without any input inside the
    /// domain or whose every code touches such a state [`DEAD`]) and the
    /// cache (`None` when it would exceed `budget_words` 16-bit words, or
    /// for grids above [`MAX_CACHED_GRID`]; the table then holds
    /// [`UNCAPTURABLE`] for every state without level 1).
    pub(super) fn first_level(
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
                // (a sole's balanced states keep level 0)
                if *l != 1 && *l != 0 {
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Config;

    /// Level 1 drops the code cache once it passes its budget, leaving
    /// [`UNCAPTURABLE`] for every state without level 1, and keeps it at
    /// the budget; level 1 itself is the same either way.
    #[test]
    fn first_level_drops_the_cache_past_its_budget() {
        let mut c = Config::nao_paper();
        c.analysis.grid = 6;
        let p = Problem::new(&c).unwrap();
        let sweeper = Sweeper::new(&p);
        let (full_table, full) = sweeper.first_level(usize::MAX, &|_| {});
        let words: usize = full.unwrap().iter().map(|cc| cc.codes.len()).sum();
        assert!(words > 100, "{words}");
        assert!(full_table.contains(&PENDING) && full_table.contains(&1));
        for budget in [0, 1, words - 1] {
            let (table, cache) = sweeper.first_level(budget, &|_| {});
            assert!(cache.is_none(), "budget {budget} of {words} words");
            for (&got, &full) in table.iter().zip(&full_table) {
                assert_eq!(got == 1, full == 1, "budget {budget}");
                assert!(got == 1 || got == UNCAPTURABLE, "budget {budget}: {got}");
            }
        }
        let (table, cache) = sweeper.first_level(words, &|_| {});
        assert!(cache.is_some());
        assert_eq!(table, full_table);
    }
}
