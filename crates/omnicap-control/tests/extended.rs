//! The controller on the extended model (E3): inputs are (landing, CoP
//! choice); the decision is the least level, then the landing nearest the
//! reference, then the lowest input index `landing * choices + cop`; it
//! reports the CoP to hold and the double-support time.

#![allow(clippy::unwrap_used, clippy::expect_used)]

mod common;

use common::random_situation;
use omnicap_control::{Controller, ControllerOptions, Lookup, OutcomeKind, Side, Situation};
use omnicap_core::config::CopConfig;
use omnicap_core::kernel::StateParts;
use omnicap_core::{Config, Problem, Solve, UNCAPTURABLE, ZeroStep};
use rand::SeedableRng;

fn extended(m: u32, rings: u32, directions: u32, t_ds: f64) -> (Problem, Vec<u8>) {
    extended_on(Config::nao_paper(), m, rings, directions, t_ds)
}

/// [`extended`] on the 0.10 x 0.08 m sole (feet.md F2-F3).
fn extended_sole(m: u32, rings: u32, directions: u32, t_ds: f64) -> (Problem, Vec<u8>) {
    let mut c = Config::nao_paper();
    c.robot.set_sole(0.10, 0.08);
    extended_on(c, m, rings, directions, t_ds)
}

fn extended_on(
    mut c: Config,
    m: u32,
    rings: u32,
    directions: u32,
    t_ds: f64,
) -> (Problem, Vec<u8>) {
    c.analysis.grid = m;
    c.analysis.cop = CopConfig { rings, directions };
    c.robot.double_support_s = t_ds;
    if t_ds > 0.0 {
        c.analysis.zero_step = ZeroStep::Capsule;
    }
    let p = Problem::new(&c).unwrap();
    let levels = Solve::new(&p).run().unwrap().into_levels();
    (p, levels)
}

/// The rule written out over every (landing, CoP choice) with the canonical
/// per-input level, no pruning: `(kind, landing, cop, steps)`.
fn brute_force(
    ctl: &Controller,
    s: &Situation,
) -> (OutcomeKind, Option<usize>, Option<usize>, Option<u8>) {
    let (x, _, reference) = ctl.state_of(s);
    let p = ctl.problem();
    let model = p.model();
    let balanced = if model.has_sole() {
        model.foot().contains(x.icp.to_xy())
    } else {
        x.icp.r < model.foot_radius_m()
    };
    if balanced {
        return (OutcomeKind::Balanced, None, None, Some(0));
    }
    let lookup = match ctl.options().lookup {
        Lookup::Exact => x,
        Lookup::NearestGrid => p
            .grid()
            .state(p.grid().state_index(p.grid().nearest_state(&x).unwrap())),
    };
    let parts = StateParts::new(&lookup);
    let q_n = model.cop_choices().len();
    let mut best: Option<(u8, f64, usize)> = None;
    for (k, c) in ctl.candidates().iter().enumerate() {
        let d2 = (c.input_xy[0] - reference[0]).powi(2) + (c.input_xy[1] - reference[1]).powi(2);
        for q in 0..q_n {
            let l = p.candidate_level_cop(ctl.levels(), &parts, c, q);
            let input = k * q_n + q;
            if l != UNCAPTURABLE && best.is_none_or(|b| (l, d2, input) < b) {
                best = Some((l, d2, input));
            }
        }
    }
    if let Some((l, _, input)) = best {
        return (
            OutcomeKind::Step,
            Some(input / q_n),
            Some(input % q_n),
            Some(l),
        );
    }
    // best effort: the least r_cp' at touchdown from the true state
    let mut arg = (f64::INFINITY, 0);
    for (k, c) in ctl.candidates().iter().enumerate() {
        for q in 0..q_n {
            let step = model.step_with(&x, c.input, q);
            let [a, b] = step.icp_touchdown_next_xy;
            let r2 = a * a + b * b;
            if r2 < arg.0 {
                arg = (r2, k * q_n + q);
            }
        }
    }
    (
        OutcomeKind::NotCapturable,
        Some(arg.1 / q_n),
        Some(arg.1 % q_n),
        None,
    )
}

fn check_against_brute_force(p: &Problem, levels: &[u8], lookup: Lookup, refine: u32, seed: u64) {
    let ctl = Controller::new(
        p.clone(),
        levels.to_vec(),
        ControllerOptions { lookup, refine },
    )
    .unwrap();
    let model = p.model();
    let mut rng = rand::rngs::SmallRng::seed_from_u64(seed);
    let mut kinds = [0usize; 3];
    let mut off_paper = 0;
    let mut region = vec![0u8; ctl.candidates().len()];
    for i in 0..200 {
        let side = if i % 2 == 0 { Side::Right } else { Side::Left };
        let mut s = random_situation(&mut rng, side);
        if i % 3 == 0 {
            s.reference_world = s.support_world;
        }
        let d = ctl.decide(&s);
        let expected = brute_force(&ctl, &s);
        let got = (
            d.outcome.kind(),
            d.candidate(),
            d.landing().map(|l| l.cop_choice),
            d.steps(),
        );
        assert_eq!(got, expected, "{lookup:?} refine {refine} {s:?}");
        if let Some(l) = d.landing() {
            // the CoP of that choice, placed from the true ICP direction,
            // in the support disk, and mapped to the world frame
            let (x, _, _) = ctl.state_of(&s);
            let cop = model.cop_point(x.icp.r, x.icp.theta.cos(), x.icp.theta.sin(), l.cop_choice);
            assert_eq!(l.cop_support, cop);
            let in_foot = match *model.foot() {
                omnicap_core::FootShape::Sole { length_m, width_m } => {
                    cop[0].abs() <= 0.5 * length_m * (1.0 + 1e-12)
                        && cop[1].abs() <= 0.5 * width_m * (1.0 + 1e-12)
                }
                _ => cop[0].hypot(cop[1]) <= model.foot_radius_m() * (1.0 + 1e-12),
            };
            assert!(in_foot, "{cop:?}");
            let world = l.cop_world.unwrap();
            let (dx, dy) = (
                world[0] - s.support_world.0[0],
                world[1] - s.support_world.0[1],
            );
            assert!((dx.hypot(dy) - cop[0].hypot(cop[1])).abs() < 1e-12);
            assert_eq!(l.double_support_s, model.double_support_s());
            off_paper += (l.cop_choice != 0) as usize;
        }
        // the region of a landing is its least level over the CoP choices
        let e = ctl.decide_with_region(&s, &mut region);
        assert_eq!(e.candidate(), d.candidate());
        if d.landing().is_some() {
            let parts = StateParts::new(&d.lookup_state);
            for (k, c) in ctl.candidates().iter().enumerate().step_by(7) {
                let least = (0..model.cop_choices().len())
                    .map(|q| p.candidate_level_cop(ctl.levels(), &parts, c, q))
                    .min()
                    .unwrap();
                assert_eq!(region[k], least, "candidate {k}");
            }
        }
        kinds[match expected.0 {
            OutcomeKind::Step => 0,
            OutcomeKind::NotCapturable => 1,
            _ => 2,
        }] += 1;
    }
    assert!(kinds.iter().all(|&k| k > 0), "{kinds:?}");
    if model.cop_choices().len() > 1 {
        assert!(off_paper > 0, "no decision off the paper's CoP");
    }
}

#[test]
fn e1_decisions_equal_brute_force() {
    let (p, levels) = extended(10, 2, 8, 0.0);
    // 16 choices: 32 landings per block, so 121 landings span four blocks
    // and the multi-block P0 pre-pass runs
    for (lookup, refine) in [
        (Lookup::Exact, 1),
        (Lookup::NearestGrid, 1),
        (Lookup::Exact, 2),
    ] {
        check_against_brute_force(&p, &levels, lookup, refine, 11);
    }
}

#[test]
fn e2_and_e1_plus_e2_decisions_equal_brute_force() {
    let (p, levels) = extended(10, 1, 1, 0.05);
    check_against_brute_force(&p, &levels, Lookup::Exact, 1, 12);
    let (p, levels) = extended(10, 2, 4, 0.05);
    for (lookup, refine) in [(Lookup::Exact, 1), (Lookup::NearestGrid, 1)] {
        check_against_brute_force(&p, &levels, lookup, refine, 13);
    }
}

/// For one landing the paper's CoP wins ties: where the paper's choice
/// already attains the least level, the decision keeps it.
#[test]
fn paper_cop_wins_ties() {
    let (p, levels) = extended(10, 2, 8, 0.0);
    let ctl = Controller::new(p.clone(), levels, ControllerOptions::default()).unwrap();
    let mut rng = rand::rngs::SmallRng::seed_from_u64(17);
    let mut checked = 0;
    for i in 0..300 {
        let side = if i % 2 == 0 { Side::Right } else { Side::Left };
        let s = random_situation(&mut rng, side);
        let d = ctl.decide(&s);
        let (Some(l), Some(n)) = (d.landing(), d.steps()) else {
            continue;
        };
        let parts = StateParts::new(&d.state);
        let c = &ctl.candidates()[l.candidate];
        if p.candidate_level_cop(ctl.levels(), &parts, c, 0) == n {
            assert_eq!(l.cop_choice, 0);
            checked += 1;
        }
    }
    assert!(checked > 10, "{checked}");
}

/// E1's choices on a sole (R = 2, K = 4: 8 choices on the rectangle), E2's
/// double support with the soles' hull and both together: the decisions,
/// CoPs (on the sole) and regions are the brute force's.
#[test]
fn sole_e1_e2_decisions_equal_brute_force() {
    let (p, levels) = extended_sole(10, 2, 4, 0.0);
    for (lookup, refine) in [(Lookup::Exact, 1), (Lookup::NearestGrid, 2)] {
        check_against_brute_force(&p, &levels, lookup, refine, 21);
    }
    let (p, levels) = extended_sole(10, 1, 1, 0.05);
    check_against_brute_force(&p, &levels, Lookup::Exact, 1, 22);
    let (p, levels) = extended_sole(10, 2, 4, 0.05);
    for (lookup, refine) in [(Lookup::Exact, 1), (Lookup::NearestGrid, 1)] {
        check_against_brute_force(&p, &levels, lookup, refine, 23);
    }
}
