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

    /// L(x, (u, cop)) of every landing of `candidates`, in candidate order:
    /// the level of each landing with CoP choice `cop` held (0 is the
    /// paper's CoP; for it, what [`Problem::input_level`] gives for the
    /// paper's model, bit for bit). `table` must fit the grid.
    pub fn input_levels_cop<'a>(
        &'a self,
        table: &'a [u8],
        x: &State,
        candidates: &'a [Candidate],
        cop: usize,
    ) -> impl Iterator<Item = u8> + 'a {
        let parts = StateParts::new(x);
        candidates.iter().map(move |c| {
            if cop == 0 {
                self.candidate_level(table, &parts, c)
            } else {
                self.candidate_level_cop(table, &parts, c, cop)
            }
        })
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

    /// `input_levels_cop` is L(x, (u, cop)) landing by landing, for the
    /// paper's model and for each CoP choice of E1, and its least over the
    /// choices is the landing's level.
    #[test]
    fn input_levels_cop_are_the_inputs_levels() {
        for rings in [1, 2] {
            let mut c = Config::nao_paper();
            c.analysis.grid = 6;
            c.analysis.cop.rings = rings;
            c.analysis.cop.directions = if rings == 1 { 1 } else { 3 };
            let p = Problem::new(&c).unwrap();
            let basin = Solve::new(&p).run().unwrap();
            let cands = candidates(&p, 1);
            let choices = p.model().cop_choices().len();
            let mut finite = 0;
            // capturable grid states, and one off the grid
            let mut states: Vec<State> = (0..p.grid().state_count())
                .filter(|&i| basin.levels()[i] != crate::UNCAPTURABLE)
                .step_by(97)
                .take(4)
                .map(|i| p.grid().state(i))
                .collect();
            states.push(State::new(0.07, 4.0, 0.12, 1.2));
            for x in states {
                let per_cop: Vec<Vec<u8>> = (0..choices)
                    .map(|q| p.input_levels_cop(basin.levels(), &x, &cands, q).collect())
                    .collect();
                for (i, cand) in cands.iter().enumerate() {
                    for (q, levels) in per_cop.iter().enumerate() {
                        let want = p.input_level_cop(basin.levels(), &x, cand.input, q);
                        assert_eq!(levels[i], want, "rings {rings} landing {i} cop {q}");
                    }
                    let least = per_cop.iter().map(|l| l[i]).min().unwrap();
                    assert_eq!(least, p.input_level(basin.levels(), &x, cand.input));
                    finite += usize::from(least != crate::UNCAPTURABLE);
                }
            }
            assert!(finite > 0, "rings {rings}");
        }
    }
}
