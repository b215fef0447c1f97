//! Capture regions of any state (model.md section 6, paper eq. 24):
//! U_N(x) = {u : L(x, u) = N}, derived from the level table with the same
//! [`Problem::input_level`] the solver's fixed point satisfies.

use crate::candidates::Candidate;
use crate::kernel::StateParts;
use crate::model::{Polar, State};
use crate::problem::{Problem, Successor};

impl Problem {
    /// Where the step from `x` to `u` leads (model.md sections 3-5).
    pub fn successor(&self, x: &State, u: Polar) -> Successor {
        self.candidate_successor(&StateParts::new(x), &Candidate::new(self, u, None))
    }

    /// Where the step from `x` to `u` with CoP choice `cop` leads (E1; 0 is
    /// the paper's CoP).
    pub fn successor_cop(&self, x: &State, u: Polar, cop: usize) -> Successor {
        self.candidate_successor_cop(&StateParts::new(x), &Candidate::new(self, u, None), cop)
    }

    /// L(x, u): the level of landing `u` at any state `x`, grid point or
    /// not: the least over the CoP choices (one for the paper's model).
    /// `table` is the solved level table.
    #[inline]
    pub fn input_level(&self, table: &[u8], x: &State, u: Polar) -> u8 {
        if self.model().cop_choices().len() == 1 {
            return self.successor_level(&self.successor(x, u), table);
        }
        self.candidate_best_cop(table, &StateParts::new(x), &Candidate::new(self, u, None))
            .0
    }

    /// L(x, (u, cop)): the level of one input of the extended model.
    pub fn input_level_cop(&self, table: &[u8], x: &State, u: Polar, cop: usize) -> u8 {
        self.successor_level(&self.successor_cop(x, u, cop), table)
    }

    /// The capture regions of `x` over `candidates`: every candidate landing
    /// with its level (the least over the CoP choices), in candidate order.
    /// `table` must fit the grid.
    pub fn capture_regions(
        &self,
        table: &[u8],
        x: &State,
        candidates: &[Candidate],
    ) -> Vec<(Polar, u8)> {
        let parts = StateParts::new(x);
        let paper = self.model().cop_choices().len() == 1;
        candidates
            .iter()
            .map(|c| {
                let level = if paper {
                    self.candidate_level(table, &parts, c)
                } else {
                    self.candidate_best_cop(table, &parts, c).0
                };
                (c.input, level)
            })
            .collect()
    }
}

/// Counts of candidates per level: `counts[N]` for N = 1..=254, and
/// `counts[255]` for the not-capturable ones.
pub fn level_counts(levels: impl IntoIterator<Item = u8>) -> [u32; 256] {
    let mut counts = [0u32; 256];
    for l in levels {
        counts[l as usize] += 1;
    }
    counts
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::candidates::candidates;
    use crate::{Config, Solve};

    #[test]
    fn candidate_level_is_input_level() {
        let mut c = Config::nao_paper();
        c.analysis.grid = 8;
        let p = Problem::new(&c).unwrap();
        let basin = Solve::new(&p).run().unwrap();
        let cands = candidates(&p, 2);
        for x in [
            State::new(0.07, 4.0, 0.12, 1.2),
            State::new(0.05, 0.3, 0.1, 1.9),
            p.grid().state(1234),
        ] {
            let regions = p.capture_regions(basin.levels(), &x, &cands);
            for (u, l) in regions {
                assert_eq!(l, p.input_level(basin.levels(), &x, u));
            }
        }
    }
}
