//! A refused situation decides nothing, so it evaluates
//! no capture region. With `reference` (or another position) finite but
//! beyond `MAX_WORLD_COORD_M`, the state is still finite, and
//! `decide_with_region` used to evaluate and write the region (11 finite
//! levels at Fig. 6) before answering "invalid-input".

#![allow(clippy::unwrap_used, clippy::expect_used)]

mod common;

use common::{controller, fig6};
use omnicap_control::{Lookup, MAX_WORLD_COORD_M, OutcomeKind, Situation};
use omnicap_core::UNCAPTURABLE;

/// Fig. 6 with one position moved out of range (finite, or not finite).
fn refused(field: usize, value: f64) -> Situation {
    let mut s = fig6();
    let slot = match field {
        0 => &mut s.com_world.0,
        1 => &mut s.support_world.0,
        2 => &mut s.swing_world.0,
        _ => &mut s.reference_world.0,
    };
    slot[0] = value;
    s
}

#[test]
fn refused_input_leaves_the_region_untouched() {
    for lookup in [Lookup::Exact, Lookup::NearestGrid] {
        let ctl = controller(20, lookup, 1);
        // Fig. 6 itself evaluates a region with finite levels
        let mut region = vec![UNCAPTURABLE; ctl.candidates().len()];
        let d = ctl.decide_with_region(&fig6(), &mut region);
        assert!(d.evaluates_region());
        assert!(region.iter().any(|&l| l != UNCAPTURABLE));
        for field in 0..4 {
            for value in [
                2.0 * MAX_WORLD_COORD_M,
                -MAX_WORLD_COORD_M.next_up(),
                1e300,
                f64::NAN,
                f64::INFINITY,
            ] {
                let s = refused(field, value);
                let mut region = vec![UNCAPTURABLE; ctl.candidates().len()];
                let d = ctl.decide_with_region(&s, &mut region);
                assert_eq!(d.outcome.kind(), OutcomeKind::InvalidInput, "{s:?}");
                assert!(!d.evaluates_region(), "{s:?}");
                assert!(
                    region.iter().all(|&l| l == UNCAPTURABLE),
                    "field {field} = {value}: {} finite levels written",
                    region.iter().filter(|&&l| l != UNCAPTURABLE).count()
                );
                // and it is the decision `decide` gives (NaN-free parts)
                assert_eq!(d.outcome, ctl.decide(&s).outcome);
            }
        }
    }
}

/// The boundary itself is accepted: 1e6 m is a position, decided and its
/// region evaluated.
#[test]
fn the_largest_accepted_position_still_evaluates_its_region() {
    let ctl = controller(10, Lookup::Exact, 1);
    let s = refused(3, MAX_WORLD_COORD_M);
    let mut region = vec![UNCAPTURABLE; ctl.candidates().len()];
    let d = ctl.decide_with_region(&s, &mut region);
    assert_ne!(d.outcome.kind(), OutcomeKind::InvalidInput);
    assert!(d.evaluates_region());
    assert!(region.iter().any(|&l| l != UNCAPTURABLE));
}
