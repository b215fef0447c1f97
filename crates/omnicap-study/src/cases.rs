//! The three states of the paper's Fig. 4 (model.md section 9), found in a
//! solved basin by fixed, documented criteria.
//!
//! Region sizes count the grid inputs U_grid by their level L(x, u)
//! (model.md section 6). "ICP on the swing side" means `0 < theta_cp < pi`
//! (y > 0 in the support frame), "opposite side" `pi < theta_cp < 2 pi`.
//!
//! * **Case 1** (swing foot close to the ICP, wide region) and **Case 2**
//!   (same ICP, swing foot far, much smaller region): for every ICP grid
//!   point on the swing side, Case 1's swing foot is the swing grid point
//!   nearest the ICP (Euclidean, in the plane) and Case 2's the farthest one
//!   whose region is not empty. Among the ICP points whose Case 1 region has
//!   a 1-step part and at least two levels, the one with the largest
//!   difference `|U(case 1)| - |U(case 2)|` is chosen (ties: larger r_cp,
//!   then lower grid index).
//! * **Case 3** (ICP opposite the swing foot, only a 2-step region): among
//!   grid states with the ICP outside the support foot (`r_cp > w`) on the
//!   opposite side whose region has level-2 inputs and no other finite
//!   level, the one with the largest r_cp (the hardest push), ties by the
//!   most lateral ICP (largest `-y = -r_cp sin theta_cp`, to 1e-12 m), then
//!   the larger region, then the lower grid index. (At `r_cp = w` the ICP
//!   does not move during the step, which makes such states trivial.)

use std::collections::BTreeMap;
use std::f64::consts::PI;

use omnicap_core::{Candidate, Problem, State, UNCAPTURABLE};
use rayon::prelude::*;

use crate::compare::StudyError;

/// One Fig. 4 state.
#[derive(Debug, Clone, PartialEq)]
pub struct Fig4Case {
    /// `Case 1`, `Case 2` or `Case 3`.
    pub name: String,
    /// What the case shows (the paper's words).
    pub description: String,
    /// Grid indices `(i_r_cp, i_theta_cp, i_r_sw, i_theta_sw)`.
    pub index: [u32; 4],
    /// The state.
    pub state: State,
    /// Its stored level N(x) (255 = not capturable).
    pub level: u8,
    /// Region sizes over U_grid: level -> number of grid inputs (finite levels only).
    pub region: BTreeMap<u8, u32>,
}

impl Fig4Case {
    /// Number of grid inputs with a finite level.
    pub fn region_total(&self) -> u32 {
        self.region.values().sum()
    }
}

/// Region sizes of `x` over U_grid: level -> count, finite levels only.
pub fn region_sizes(
    problem: &Problem,
    levels: &[u8],
    candidates: &[Candidate],
    x: &State,
) -> BTreeMap<u8, u32> {
    let mut out = BTreeMap::new();
    for l in problem.input_levels_cop(levels, x, candidates, 0) {
        if l != UNCAPTURABLE {
            *out.entry(l).or_insert(0) += 1;
        }
    }
    out
}

fn total(r: &BTreeMap<u8, u32>) -> u32 {
    r.values().sum()
}

/// Finds the three Fig. 4 states by the criteria of this module.
///
/// # Errors
///
/// [`StudyError::Core`] when the table does not fit; [`StudyError::NotFound`]
/// when no grid state meets a case's criteria (a tiny grid, another robot).
/// [`fig4_search`] gives the cases that exist when some do not.
pub fn fig4_cases(problem: &Problem, levels: &[u8]) -> Result<[Fig4Case; 3], StudyError> {
    let [a, b, c] = fig4_search(problem, levels)?;
    Ok([a?, b?, c?])
}

/// Searches the three Fig. 4 states by the criteria of this module, each on
/// its own: `[Case 1, Case 2, Case 3]`, each the case or the
/// [`StudyError::NotFound`] that says which criterion no grid state meets
/// (on a small grid some cases do not exist while others do). Cases 1 and
/// 2 are found together, so they are found or missing together. The search
/// runs on the caller's rayon pool; the cases do not depend on its size.
///
/// # Errors
///
/// [`StudyError::Core`] when the table does not fit the grid.
pub fn fig4_search(
    problem: &Problem,
    levels: &[u8],
) -> Result<[Result<Fig4Case, StudyError>; 3], StudyError> {
    problem.check_table(levels)?;
    let grid = problem.grid();
    let m = grid.m();
    let cands = omnicap_core::candidates(problem, 1);
    let axes = *grid.axes();
    let make = |name: &str, description: &str, index: [u32; 4], region: BTreeMap<u8, u32>| {
        let i = grid.state_index(index);
        Fig4Case {
            name: name.into(),
            description: description.into(),
            index,
            state: grid.state(i),
            level: levels[i],
            region,
        }
    };
    let swing_points: Vec<[u32; 2]> = (0..=m).flat_map(|a| (0..=m).map(move |b| [a, b])).collect();
    // Cases 1 and 2.
    let icp_side: Vec<[u32; 2]> = (0..=m)
        .flat_map(|a| (0..=m).map(move |b| [a, b]))
        .filter(|&[_, b]| {
            let t = axes[1].value(b);
            t > 0.0 && t < PI
        })
        .collect();
    type Pair = ([u32; 4], BTreeMap<u8, u32>, [u32; 4], BTreeMap<u8, u32>);
    let pairs: Vec<Pair> = icp_side
        .par_iter()
        .filter_map(|&[ir, it]| {
            let icp = omnicap_core::Polar::new(axes[0].value(ir), axes[1].value(it)).to_xy();
            let mut by_distance: Vec<(f64, [u32; 2])> = swing_points
                .iter()
                .map(|&[a, b]| {
                    let p = omnicap_core::Polar::new(axes[2].value(a), axes[3].value(b)).to_xy();
                    ((p[0] - icp[0]).hypot(p[1] - icp[1]), [a, b])
                })
                .collect();
            by_distance.sort_by(|x, y| x.0.total_cmp(&y.0).then(x.1.cmp(&y.1)));
            let region_at = |s: [u32; 2]| {
                let idx = [ir, it, s[0], s[1]];
                (
                    idx,
                    region_sizes(problem, levels, &cands, &grid.state(grid.state_index(idx))),
                )
            };
            let (i1, r1) = region_at(by_distance[0].1);
            if !r1.contains_key(&1) || r1.len() < 2 {
                return None;
            }
            let (i2, r2) = by_distance
                .iter()
                .rev()
                .map(|&(_, s)| region_at(s))
                .find(|(_, r)| total(r) > 0)?;
            Some((i1, r1, i2, r2))
        })
        .collect();
    let best12 = pairs
        .into_iter()
        .max_by(|a, b| {
            let da = i64::from(total(&a.1)) - i64::from(total(&a.3));
            let db = i64::from(total(&b.1)) - i64::from(total(&b.3));
            da.cmp(&db).then(a.0[0].cmp(&b.0[0])).then(b.0.cmp(&a.0))
        })
        .ok_or_else(|| {
            StudyError::NotFound(
                "Fig. 4 Cases 1 and 2: no ICP on the swing side with a 1-step region".into(),
            )
        });
    // Case 3.
    let opposite: Vec<[u32; 4]> = (0..=m)
        .flat_map(|a| (0..=m).map(move |b| [a, b]))
        .filter(|&[a, b]| {
            let t = axes[1].value(b);
            t > PI && t < 2.0 * PI && axes[0].value(a) > problem.model().foot().inner_radius_m()
        })
        .flat_map(|[a, b]| swing_points.iter().map(move |&[c, d]| [a, b, c, d]))
        .filter(|&idx| levels[grid.state_index(idx)] != UNCAPTURABLE)
        .collect();
    let best3 = opposite
        .par_iter()
        .filter_map(|&idx| {
            let x = grid.state(grid.state_index(idx));
            let r = region_sizes(problem, levels, &cands, &x);
            (r.len() == 1 && r.contains_key(&2)).then(|| {
                let lateral = -x.icp.r * x.icp.theta.sin();
                (idx, r, lateral)
            })
        })
        .collect::<Vec<_>>()
        .into_iter()
        .max_by(|a, b| {
            let lateral = if (a.2 - b.2).abs() <= 1e-12 {
                std::cmp::Ordering::Equal
            } else {
                a.2.total_cmp(&b.2)
            };
            a.0[0]
                .cmp(&b.0[0])
                .then(lateral)
                .then(total(&a.1).cmp(&total(&b.1)))
                .then(b.0.cmp(&a.0))
        })
        .ok_or_else(|| {
            StudyError::NotFound(
                "Fig. 4 Case 3: no state opposite the swing foot with only a 2-step region".into(),
            )
        });
    let (case1, case2) = match best12 {
        Ok((i1, r1, i2, r2)) => (
            Ok(make(
                "Case 1",
                "swing foot close to the ICP: a wide capture region",
                i1,
                r1,
            )),
            Ok(make(
                "Case 2",
                "same ICP, swing foot far from it: a much smaller capture region",
                i2,
                r2,
            )),
        ),
        Err(e) => (Err(e.clone()), Err(e)),
    };
    let case3 = best3.map(|(i, r, _)| {
        make(
            "Case 3",
            "ICP on the side opposite the swing foot: no 1-step region, only a small 2-step region",
            i,
            r,
        )
    });
    Ok([case1, case2, case3])
}
