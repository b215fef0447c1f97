//! The fall-avoidance controller (model.md section 7).

#![allow(clippy::unwrap_used, clippy::expect_used)]

mod common;

use common::{controller, fig6, random_situation, solved};
use omnicap_control::{Lookup, MAX_WORLD_COORD_M, Outcome, OutcomeKind, Side, Situation};
use omnicap_core::UNCAPTURABLE;
use rand::SeedableRng;

#[test]
fn chosen_step_is_smallest_level_then_nearest() {
    for (lookup, refine) in [
        (Lookup::Exact, 1),
        (Lookup::NearestGrid, 1),
        (Lookup::Exact, 2),
    ] {
        let ctl = controller(12, lookup, refine);
        let mut rng = rand::rngs::SmallRng::seed_from_u64(7);
        let mut region = vec![0u8; ctl.candidates().len()];
        let mut steps_seen = [0usize; 8];
        for _ in 0..400 {
            let s = random_situation(&mut rng, Side::Right);
            let d = ctl.decide_with_region(&s, &mut region);
            let d_plain = ctl.decide(&s);
            assert_eq!(d, d_plain, "the region must not change the decision");
            match d.outcome.kind() {
                OutcomeKind::Step => {
                    let n = d.steps().unwrap();
                    steps_seen[n.min(7) as usize] += 1;
                    assert_eq!(region.iter().copied().min(), Some(n));
                    let k = d.candidate().unwrap();
                    assert_eq!(region[k], n);
                    let (_, _, reference) = ctl.state_of(&s);
                    let dist = |k: usize| {
                        let u = ctl.candidates()[k].input_xy;
                        (u[0] - reference[0]).hypot(u[1] - reference[1])
                    };
                    for (j, &l) in region.iter().enumerate() {
                        if l == n {
                            assert!(dist(j) >= dist(k), "candidate {j} is nearer");
                        }
                    }
                    assert!(d.step_duration_s().unwrap() >= 0.1);
                    let w = d.landing_world().unwrap();
                    let u = ctl.candidates()[k].input_xy;
                    assert!((w[0] - s.support_world[0] - u[0]).abs() < 1e-12);
                    assert!((w[1] - s.support_world[1] - u[1]).abs() < 1e-12);
                }
                OutcomeKind::NotCapturable => {
                    assert!(region.iter().all(|&l| l == UNCAPTURABLE));
                    assert!(d.landing_world().is_some() && d.steps().is_none());
                }
                OutcomeKind::Balanced => assert_eq!(d.steps(), Some(0)),
                OutcomeKind::InvalidInput => panic!("finite input rejected"),
            }
        }
        assert!(steps_seen[1] > 0 && steps_seen[2] > 0, "{steps_seen:?}");
    }
}

#[test]
fn every_capturable_grid_state_gets_its_stored_level() {
    let (problem, levels) = solved(20);
    for lookup in [Lookup::Exact, Lookup::NearestGrid] {
        let ctl = controller(20, lookup, 1);
        let grid = problem.grid();
        let mut checked = 0;
        for (idx, &level) in levels.iter().enumerate() {
            if level == UNCAPTURABLE {
                continue;
            }
            let x = grid.state(idx);
            let d = ctl.decide_state(&x, [0.0, 0.1], None);
            assert_eq!(
                d.steps(),
                Some(levels[idx]),
                "{lookup:?} at {:?}",
                grid.state_coords(idx)
            );
            checked += 1;
        }
        assert_eq!(checked, 40_692);
    }
}

fn mirror(s: &Situation) -> Situation {
    let m = |p: [f64; 2]| [p[0], -p[1]];
    Situation {
        com_world: m(s.com_world.0).into(),
        com_vel_world: m(s.com_vel_world.0).into(),
        support_side: s.support_side.other(),
        support_world: m(s.support_world.0).into(),
        swing_world: m(s.swing_world.0).into(),
        reference_world: m(s.reference_world.0).into(),
    }
}

#[test]
fn left_support_mirrors_right_support() {
    for lookup in [Lookup::Exact, Lookup::NearestGrid] {
        let ctl = controller(12, lookup, 1);
        let mut rng = rand::rngs::SmallRng::seed_from_u64(11);
        for _ in 0..300 {
            let right = random_situation(&mut rng, Side::Right);
            let left = mirror(&right);
            let (a, b) = (ctl.decide(&right), ctl.decide(&left));
            assert_eq!(a.outcome.kind(), b.outcome.kind());
            assert_eq!(a.steps(), b.steps());
            assert_eq!(a.candidate(), b.candidate());
            assert_eq!(a.step_duration_s(), b.step_duration_s());
            assert_eq!(a.state, b.state);
            if let (Some(p), Some(q)) = (a.landing_world(), b.landing_world()) {
                assert_eq!(p[0], q[0]);
                assert_eq!(p[1], -q[1]);
            }
        }
    }
}

#[test]
fn fig6_situation() {
    // Paper Fig. 6: the analysis says two steps are needed.
    let ctl = controller(20, Lookup::Exact, 1);
    let d = ctl.decide(&fig6());
    assert_eq!(d.outcome.kind(), OutcomeKind::Step);
    assert_eq!(d.steps(), Some(2), "{d:?}");
    let land = d.landing_world().unwrap();
    // the push is to -x, -y: the left foot lands behind the robot
    assert!(land[0] < 0.0, "{land:?}");
    let tau = d.step_duration_s().unwrap();
    assert!(tau > 0.1 && tau < 0.35, "{tau}");
    let paper = controller(20, Lookup::NearestGrid, 1).decide(&fig6());
    assert_eq!(paper.outcome.kind(), OutcomeKind::Step);
    assert_eq!(paper.steps(), Some(2), "{paper:?}");
    // the paper's lookup picks the same first step here
    assert_eq!(paper.candidate(), d.candidate());
}

#[test]
fn balanced_when_icp_inside_the_foot() {
    let ctl = controller(10, Lookup::Exact, 1);
    let mut s = fig6();
    s.com_vel_world = [0.05, 0.02].into(); // ICP 0.0094 m away: inside w = 0.04
    let d = ctl.decide(&s);
    assert_eq!(d.outcome.kind(), OutcomeKind::Balanced);
    assert_eq!((d.steps(), d.landing_world()), (Some(0), None));
}

#[test]
fn far_outside_is_not_capturable_with_best_effort() {
    let ctl = controller(10, Lookup::Exact, 1);
    let mut s = fig6();
    s.com_vel_world = [3.0, 0.0].into();
    let d = ctl.decide(&s);
    assert_eq!(d.outcome.kind(), OutcomeKind::NotCapturable);
    assert_eq!((d.steps(), d.input_level()), (None, UNCAPTURABLE));
    // best effort (spec 7.5): the candidate minimising r_cp' of the exact step map
    let model = ctl.problem().model();
    let r_next = |u| model.step(&d.state, u).next.icp.r;
    let chosen = r_next(d.landing_support().unwrap());
    for c in ctl.candidates() {
        assert!(r_next(c.input) >= chosen);
    }
    // with the ICP 0.52 m ahead, speed beats reach: the quickest step wins
    assert!(d.step_duration_s().unwrap() < 0.11, "{d:?}");
}

#[test]
fn non_finite_and_absurd_inputs_never_panic() {
    for lookup in [Lookup::Exact, Lookup::NearestGrid] {
        let ctl = controller(8, lookup, 1);
        for bad in [
            f64::NAN,
            f64::INFINITY,
            f64::NEG_INFINITY,
            1e300,
            -1e300,
            2e6,
            -9e5,
            0.0,
        ] {
            for field in 0..10 {
                let mut s = fig6();
                let slot = match field / 2 {
                    0 => &mut s.com_world.0,
                    1 => &mut s.com_vel_world.0,
                    2 => &mut s.support_world.0,
                    3 => &mut s.swing_world.0,
                    _ => &mut s.reference_world.0,
                };
                slot[field % 2] = bad;
                let d = ctl.decide(&s);
                let is_velocity = field / 2 == 1;
                let representable =
                    bad.is_finite() && (is_velocity || bad.abs() <= MAX_WORLD_COORD_M);
                if representable {
                    // absurd but finite: a decision, never "invalid" (spec 7.5)
                    assert_ne!(d.outcome.kind(), OutcomeKind::InvalidInput, "{s:?}");
                    assert_eq!(s.invalid_field(), None);
                    if d.outcome.kind() == OutcomeKind::NotCapturable {
                        assert!(d.landing_world().is_some() && d.candidate().is_some());
                    }
                } else {
                    // not finite, or a position too far out to represent the
                    // state: refused, naming the input
                    assert_eq!(d.outcome.kind(), OutcomeKind::InvalidInput, "{s:?}");
                    let name = ["com_world", "com_vel_world", "support_world", "swing_world"]
                        .get(field / 2)
                        .copied()
                        .unwrap_or("reference_world");
                    assert_eq!(s.invalid_field(), Some(name));
                    // the decision carries the same name and no landing
                    assert_eq!(d.outcome, Outcome::InvalidInput { field: name });
                    assert_eq!((d.steps(), d.landing()), (None, None));
                }
            }
        }
    }
}

/// The decision rule of model.md section 7, written out over all candidates
/// with the canonical `Problem::candidate_level`, without any pruning.
fn brute_force(
    ctl: &omnicap_control::Controller,
    s: &Situation,
) -> (OutcomeKind, Option<usize>, Option<u8>) {
    use omnicap_core::kernel::StateParts;
    let (x, _, reference) = ctl.state_of(s);
    let p = ctl.problem();
    if x.icp.r < p.model().foot_radius_m() {
        return (OutcomeKind::Balanced, None, Some(0));
    }
    let lookup = match ctl.options().lookup {
        Lookup::Exact => x,
        Lookup::NearestGrid => p
            .grid()
            .state(p.grid().state_index(p.grid().nearest_state(&x).unwrap())),
    };
    let parts = StateParts::new(&lookup);
    let mut best: Option<(u8, f64, usize)> = None;
    for (k, c) in ctl.candidates().iter().enumerate() {
        let l = p.candidate_level(ctl.levels(), &parts, c);
        let d2 = (c.input_xy[0] - reference[0]).powi(2) + (c.input_xy[1] - reference[1]).powi(2);
        if l != UNCAPTURABLE && best.is_none_or(|b| (l, d2) < (b.0, b.1)) {
            best = Some((l, d2, k));
        }
    }
    match best {
        Some((l, _, k)) => (OutcomeKind::Step, Some(k), Some(l)),
        None => {
            let true_parts = StateParts::new(&x);
            let mut arg = (f64::INFINITY, 0);
            for (k, c) in ctl.candidates().iter().enumerate() {
                let tau = p.candidate_duration_s(&true_parts, c);
                let icp = p.candidate_reset_icp(&true_parts, c, tau);
                let r2 = icp[0] * icp[0] + icp[1] * icp[1];
                if r2 < arg.0 {
                    arg = (r2, k);
                }
            }
            (OutcomeKind::NotCapturable, Some(arg.1), None)
        }
    }
}

#[test]
fn pruned_decisions_equal_brute_force() {
    use omnicap_core::{Config, Problem, Solve, ZeroStep};
    for zero_step in [ZeroStep::Disk, ZeroStep::Capsule] {
        let mut c = Config::nao_paper();
        c.analysis.grid = 10;
        c.analysis.zero_step = zero_step;
        let p = Problem::new(&c).unwrap();
        let levels = Solve::new(&p).run().unwrap().into_levels();
        // refine 3: 961 candidates in two blocks, so the multi-block P0
        // pre-pass runs, for the capsule too (whose P0 reach r_u + w makes its
        // `r2 < p0_outer_r2 && in_zero_step` test matter)
        for (lookup, refine) in [
            (Lookup::Exact, 1),
            (Lookup::NearestGrid, 1),
            (Lookup::Exact, 2),
            (Lookup::Exact, 3),
        ] {
            let options = omnicap_control::ControllerOptions { lookup, refine };
            let ctl = omnicap_control::Controller::new(p.clone(), levels.clone(), options).unwrap();
            let mut rng = rand::rngs::SmallRng::seed_from_u64(5);
            let mut kinds = [0usize; 3];
            for i in 0..300 {
                let side = if i % 2 == 0 { Side::Right } else { Side::Left };
                let mut s = random_situation(&mut rng, side);
                if i % 3 == 0 {
                    // reference on the support foot: every candidate of a ring
                    // is (nearly) equally far, so ties decide
                    s.reference_world = s.support_world;
                }
                let d = ctl.decide(&s);
                let (outcome, k, n) = brute_force(&ctl, &s);
                assert_eq!(
                    (d.outcome.kind(), d.candidate(), d.steps()),
                    (outcome, k, n),
                    "{zero_step:?} {lookup:?} {s:?}"
                );
                kinds[match outcome {
                    OutcomeKind::Step => 0,
                    OutcomeKind::NotCapturable => 1,
                    _ => 2,
                }] += 1;
            }
            assert!(kinds.iter().all(|&k| k > 0), "{kinds:?}");
        }
    }
}

#[test]
fn preset_with_refinement_spans_blocks_and_equals_brute_force() {
    // M = 20, refine 2: 1681 candidates in four blocks
    let ctl = controller(20, Lookup::Exact, 2);
    let mut rng = rand::rngs::SmallRng::seed_from_u64(9);
    let mut steps = 0;
    for i in 0..150 {
        let side = if i % 2 == 0 { Side::Right } else { Side::Left };
        let s = random_situation(&mut rng, side);
        let d = ctl.decide(&s);
        let (outcome, k, n) = brute_force(&ctl, &s);
        assert_eq!(
            (d.outcome.kind(), d.candidate(), d.steps()),
            (outcome, k, n),
            "{s:?}"
        );
        steps += (outcome == OutcomeKind::Step) as usize;
    }
    assert!(steps > 10);
}

#[test]
fn short_region_slice_receives_a_prefix() {
    let ctl = controller(10, Lookup::Exact, 3); // 961 candidates, two blocks
    let mut rng = rand::rngs::SmallRng::seed_from_u64(21);
    let mut full = vec![0u8; ctl.candidates().len()];
    for _ in 0..50 {
        let s = random_situation(&mut rng, Side::Right);
        let d = ctl.decide_with_region(&s, &mut full);
        if matches!(
            d.outcome.kind(),
            OutcomeKind::Balanced | OutcomeKind::InvalidInput
        ) {
            continue;
        }
        let mut short = vec![77u8; 600];
        ctl.decide_with_region(&s, &mut short);
        assert_eq!(&short[..], &full[..600]);
    }
}

fn shifted(s: &Situation, by: [f64; 2]) -> Situation {
    let t = |p: [f64; 2]| [p[0] + by[0], p[1] + by[1]];
    Situation {
        com_world: t(s.com_world.0).into(),
        support_world: t(s.support_world.0).into(),
        swing_world: t(s.swing_world.0).into(),
        reference_world: t(s.reference_world.0).into(),
        ..*s
    }
}

/// Far from the origin the state is formed relative to
/// the support foot first, so the decision is the one at the origin; so
/// far out that the state cannot be represented, the input is refused by
/// name (it used to answer "balanced": the ICP offset was rounded away).
#[test]
fn far_from_the_origin_decides_alike_or_refuses() {
    let ctl = controller(20, Lookup::Exact, 1);
    let here = ctl.decide(&fig6());
    assert_eq!(here.outcome.kind(), OutcomeKind::Step);
    for by in [[1e5, -3e5], [-7.5e5, 1e6 - 1.0]] {
        let far = ctl.decide(&shifted(&fig6(), by));
        assert_eq!(
            (far.outcome.kind(), far.steps(), far.candidate()),
            (here.outcome.kind(), here.steps(), here.candidate()),
            "{by:?}"
        );
    }
    for by in [[1e15, 1e15], [0.0, -2e6]] {
        let s = shifted(&fig6(), by);
        let d = ctl.decide(&s);
        assert_eq!(d.outcome.kind(), OutcomeKind::InvalidInput, "{by:?}");
        assert_eq!(s.invalid_field(), Some("com_world"));
    }
}

/// decide reports the ICP in world xy; decide_state, which knows no world
/// frame, reports none (it used to put the support-frame ICP there).
#[test]
fn world_icp_only_where_there_is_a_world_frame() {
    let ctl = controller(10, Lookup::Exact, 1);
    let mut s = fig6();
    s.support_world = [0.3, -0.2].into();
    s.com_world = [0.31, -0.19].into();
    s.swing_world = [0.3, -0.1].into();
    let d = ctl.decide(&s);
    let omega0 = ctl.problem().model().omega0();
    let icp = d.icp_world.unwrap();
    for k in 0..2 {
        let expected = s.com_world[k] + s.com_vel_world[k] / omega0;
        assert!((icp[k] - expected).abs() < 1e-15, "{icp:?}");
    }
    let from_state = ctl.decide_state(&d.state, [0.0, 0.1], None);
    assert_eq!(from_state.icp_world, None);
    assert_eq!(from_state.outcome.kind(), d.outcome.kind());
}

/// decide_state names the input it refuses, and its landing (support frame
/// only) is the candidate's; decide adds the world position of that same
/// landing.
#[test]
fn decide_state_names_refused_inputs_and_lands_on_the_candidate() {
    let ctl = controller(10, Lookup::Exact, 1);
    let d = ctl.decide(&fig6());
    let x = d.state;
    let reference = [0.0, 0.1];
    let mut bad = x;
    bad.icp.r = -0.1;
    assert_eq!(
        ctl.decide_state(&bad, reference, None).outcome,
        Outcome::InvalidInput { field: "state.icp" }
    );
    let mut bad = x;
    bad.swing.theta = f64::NAN;
    assert_eq!(
        ctl.decide_state(&bad, reference, None).outcome,
        Outcome::InvalidInput {
            field: "state.swing"
        }
    );
    assert_eq!(
        ctl.decide_state(&x, [f64::INFINITY, 0.0], None).outcome,
        Outcome::InvalidInput { field: "reference" }
    );
    let Outcome::Step { steps, landing } = d.outcome else {
        panic!("fig6 is capturable: {d:?}");
    };
    assert_eq!((d.steps(), d.input_level()), (Some(steps), steps));
    let c = &ctl.candidates()[landing.candidate];
    assert_eq!(landing.support, c.input);
    let s = fig6();
    let world = s.frame().world_from_support(c.input_xy);
    let got = landing.world.unwrap();
    assert!((got[0] - world[0]).abs() < 1e-12 && (got[1] - world[1]).abs() < 1e-12);
    // the same decision from the support frame, without a world landing
    let (x2, _, reference) = ctl.state_of(&s);
    let from_state = ctl.decide_state(&x2, reference, None);
    assert_eq!(from_state.candidate(), Some(landing.candidate));
    assert_eq!(from_state.steps(), Some(steps));
    assert_eq!(from_state.landing_world(), None);
}

/// The state is formed relative to the support foot first: at 5e5 m (ulp
/// 5.8e-11 m) the ICP's offset from the foot is exact to rounding of the
/// offset itself, not of the world coordinate.
#[test]
fn state_keeps_its_precision_far_from_the_origin() {
    let ctl = controller(10, Lookup::Exact, 1);
    let far = 5e5; // offsets below are multiples of its ulp, 2^-34 m
    let s = Situation {
        com_world: [far + 0.0078125, -far].into(),
        com_vel_world: [-0.26, -0.14].into(),
        support_side: Side::Left,
        support_world: [far, -far].into(),
        swing_world: [far, -far - 0.125].into(),
        reference_world: [far, -far - 0.125].into(),
    };
    let (x, _, reference) = ctl.state_of(&s);
    let omega0 = ctl.problem().model().omega0();
    // left support: y mirrored
    let icp = [0.0078125 - 0.26 / omega0, 0.14 / omega0];
    let got = x.icp.to_xy();
    assert!(
        (got[0] - icp[0]).abs() < 1e-15 && (got[1] - icp[1]).abs() < 1e-15,
        "{got:?}"
    );
    assert_eq!(reference, [0.0, 0.125]);
}
