//! The result of the recursion: [`Basin`], the level table N(x) with its
//! per-level counts (model.md section 6.2), checked when built from a
//! stored table.

use crate::error::{CoreError, Result};
use crate::level::{MAX_LEVEL, UNCAPTURABLE, is_valid_level};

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
/// [`Solve::run`](crate::Solve::run) returns one; [`Basin::from_levels`]
/// and [`Basin::with_counts`] build one from a stored table and check the
/// invariants.
#[derive(Debug, Clone, PartialEq)]
pub struct Basin {
    pub(super) levels: Vec<u8>,
    pub(super) new_states_per_level: Vec<u64>,
    /// Entries equal to 0: the balanced grid states of a sole (feet.md F3;
    /// none for the disk).
    pub(super) balanced: u64,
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
            .find(|&(_, &l)| l != 0 && !is_valid_level(l))
        {
            return Err(CoreError::InvalidLevel { index, level });
        }
        // level 0 at exactly the balanced states (a sole's grid); a disk's
        // grid has none, so 0 is invalid there as before
        if let Some((index, &level)) = levels
            .iter()
            .enumerate()
            .find(|&(i, &l)| (l == 0) != grid.is_balanced(i))
        {
            if !grid.has_balanced_states() {
                return Err(CoreError::InvalidLevel { index, level });
            }
            return Err(CoreError::BalancedLevel {
                index,
                level,
                balanced: level != 0,
            });
        }
        let (balanced, new_states_per_level) = count_levels(&levels);
        Ok(Basin {
            levels,
            new_states_per_level,
            balanced,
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
        // (the balanced count is the table's own: checked against the grid)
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

    /// The balanced grid states (level 0: the ICP inside the support sole,
    /// feet.md F3); 0 for the disk.
    pub fn balanced(&self) -> u64 {
        self.balanced
    }

    /// The last level that added states (0 when P_1 is empty).
    pub fn converged_at(&self) -> usize {
        self.new_states_per_level.len()
    }
    /// Cumulative |P_N| for N = 1, 2, ... (with the balanced states, as
    /// feet.md F5 counts them).
    pub fn basin_sizes(&self) -> Vec<u64> {
        self.new_states_per_level
            .iter()
            .scan(self.balanced, |acc, &n| {
                *acc += n;
                Some(*acc)
            })
            .collect()
    }
    /// |P_inf| (with the balanced states).
    pub fn capturable(&self) -> u64 {
        self.balanced + self.new_states_per_level.iter().sum::<u64>()
    }
    /// What about this basin makes it suspect: no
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

/// The entries equal to 0 (the balanced states), and |P_N \ P_{N-1}| for
/// N = 1 up to the highest level in a valid table.
pub(super) fn count_levels(levels: &[u8]) -> (u64, Vec<u64>) {
    let mut counts = vec![0u64; MAX_LEVEL as usize + 1];
    for &l in levels {
        if l != UNCAPTURABLE {
            counts[l as usize] += 1;
        }
    }
    let last = counts
        .iter()
        .skip(1)
        .rposition(|&c| c > 0)
        .map_or(0, |k| k + 1);
    (counts[0], counts[1..=last].to_vec())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{Config, Problem, Solve};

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
        // M = 2: the basin is empty, which is reported, not silently returned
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
