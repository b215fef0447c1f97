//! The basin map of `omnicap plot basin` and the report's `basin_map`: the
//! swing slice drawn ([`swing_index`]) and its states per level
//! ([`basin_counts`]).

use std::collections::BTreeMap;
use std::f64::consts::TAU;

use omnicap_core::{Polar, Problem, State, UNCAPTURABLE};

use crate::compare::StudyError;

/// The swing grid point `[i_r_sw, i_theta_sw]` nearest to `swing`: the
/// angle is first reduced to `[0, 2 pi)` (so 400 deg is 40 deg), then
/// [`omnicap_core::Grid::nearest_state`] picks the branch nearest the middle
/// of the landing fan and the nearest grid line on each swing axis.
/// Without `swing`, the middle of the swing grid.
///
/// # Errors
///
/// [`StudyError::InvalidOption`] (field `swing`) when `swing` is not
/// finite or has no nearest swing grid point.
pub fn swing_index(problem: &Problem, swing: Option<Polar>) -> Result<[u32; 2], StudyError> {
    let grid = problem.grid();
    let m = grid.m();
    let Some(s) = swing else {
        return Ok([m / 2, m / 2]);
    };
    if !(s.r.is_finite() && s.theta.is_finite()) {
        return Err(StudyError::invalid(
            "swing",
            format!("must be finite, got ({}, {})", s.r, s.theta),
        ));
    }
    // Any finite ICP will do: only the swing indices are used.
    let probe = State::new(
        0.0,
        0.0,
        s.r,
        omnicap_core::wrap_angle(s.theta.rem_euclid(TAU)),
    );
    match grid.nearest_state(&probe) {
        Some([_, _, a, b]) => Ok([a, b]),
        None => Err(StudyError::invalid(
            "swing",
            format!("({}, {}) has no nearest swing grid point", s.r, s.theta),
        )),
    }
}

/// The states of a basin map's level table per level N (finite levels
/// only), and the number of states that are not capturable
/// ([`UNCAPTURABLE`]).
pub fn basin_counts(levels: &[u8]) -> (BTreeMap<u32, u32>, u32) {
    let mut m = BTreeMap::new();
    let mut dead = 0;
    for &l in levels {
        if l == UNCAPTURABLE {
            dead += 1;
        } else {
            *m.entry(u32::from(l)).or_insert(0) += 1;
        }
    }
    (m, dead)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `plot basin --swing 0.155,400` is the swing foot at 40 deg: the angle is reduced before snapping, as
    /// `Grid::nearest_state` does, never clamped to the fan's far end.
    #[test]
    fn swing_index_reduces_the_angle() {
        let mut config = omnicap_core::Config::nao_paper();
        config.analysis.grid = 8;
        let problem = Problem::new(&config).unwrap();
        let axes = problem.grid().axes();
        let at = |deg: f64| {
            let i = swing_index(&problem, Some(Polar::new(0.155, deg.to_radians()))).unwrap();
            (axes[2].value(i[0]), axes[3].value(i[1]).to_degrees())
        };
        let (r40, t40) = at(40.0);
        assert_eq!(at(400.0), (r40, t40));
        assert_eq!(at(-320.0), (r40, t40));
        assert_eq!(at(40.0 + 3.0 * 360.0), (r40, t40));
        // the nearest fan line to 40 deg on this grid (20..160 deg, 8 cells)
        assert!((t40 - 37.5).abs() < 1e-9, "{t40}");
        assert!((r40 - axes[2].value(axes[2].nearest(0.155).unwrap())).abs() < 1e-15);
        // a foot just across the -y side goes to the fan's near end, 20 deg
        assert!((at(-30.0).1 - 20.0).abs() < 1e-9);
        // the default is the middle of the swing grid
        assert_eq!(swing_index(&problem, None).unwrap(), [4, 4]);
        for bad in [
            Polar::new(f64::NAN, 0.0),
            Polar::new(0.1, f64::INFINITY),
            Polar::new(f64::NEG_INFINITY, 1.0),
        ] {
            let e = swing_index(&problem, Some(bad)).unwrap_err();
            assert!(
                matches!(e, StudyError::InvalidOption { field: "swing", .. }),
                "{e}"
            );
        }
    }

    #[test]
    fn basin_counts_tally_each_level_and_the_uncapturable() {
        let levels = [1, UNCAPTURABLE, 3, 1, 250, UNCAPTURABLE, UNCAPTURABLE, 3, 3];
        let (counts, dead) = basin_counts(&levels);
        assert_eq!(counts, BTreeMap::from([(1, 2), (3, 3), (250, 1)]));
        assert_eq!(dead, 3);
        assert_eq!(basin_counts(&[]), (BTreeMap::new(), 0));
        assert_eq!(basin_counts(&[UNCAPTURABLE; 4]), (BTreeMap::new(), 4));
    }
}
