//! Push sweep and prediction check (small sizes; the full runs are CLI commands).

#![allow(clippy::unwrap_used, clippy::expect_used)]

mod common;

use common::{model, omnicap};
use omnicap_control::Lookup;
use omnicap_sim::{
    CheckOptions, ConventionalStepper, InitialState, OneStepStepper, StepController, SweepOptions,
    plot, prediction_check, push_sweep,
};

#[test]
fn sweep_is_deterministic_and_bounded_below_by_the_foot() {
    let m = model();
    let exact = omnicap(12, Lookup::Exact);
    let conv = ConventionalStepper::new(m.clone(), 0.32).unwrap();
    let one = OneStepStepper::new(m.clone());
    let ctls: [&dyn StepController; 3] = [&exact, &conv, &one];
    let opts = SweepOptions {
        directions: 6,
        tolerance_mps: 0.02,
        scan_step_mps: 0.1,
        ..SweepOptions::default()
    };
    let calls = std::sync::atomic::AtomicUsize::new(0);
    let a = common::in_pool(1, || {
        push_sweep(&InitialState::fig6(), &ctls, &opts, &|_, total| {
            assert_eq!(total, 18);
            calls.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
        })
    })
    .unwrap();
    let b = common::in_pool(2, || {
        push_sweep(&InitialState::fig6(), &ctls, &opts, &|_, _| {})
    })
    .unwrap();
    assert_eq!(calls.into_inner(), 18);
    assert_eq!(
        a.controllers, b.controllers,
        "thread count changed the result"
    );
    assert_eq!(a.simulations, b.simulations);
    // a push that leaves the ICP inside the foot needs no step: every
    // controller recovers at least w omega0 (to the bisection resolution)
    let in_foot = m.foot_radius_m() * m.omega0();
    for c in &a.controllers {
        assert_eq!(c.rows.len(), 6);
        for r in &c.rows {
            assert!(r.max_dv_mps >= in_foot - 0.02, "{}: {r:?}", c.controller);
            assert!(!r.saturated);
        }
    }
    // the polar plot renders
    let fig = plot::sweep_polar(&a, "test").unwrap();
    assert!(fig.svg.contains("<svg") && fig.png.starts_with(b"\x89PNG"));
}

#[test]
fn prediction_check_counts_add_up() {
    let exact = omnicap(12, Lookup::Exact);
    let opts = CheckOptions {
        samples: 60,
        ..CheckOptions::default()
    };
    let r = prediction_check(&exact, &opts).unwrap();
    let t = r.total;
    assert_eq!(t.states, 60);
    assert_eq!(
        t.agree + t.fewer + t.more + t.fell + t.too_many_steps + t.other_failure,
        60
    );
    assert_eq!(r.by_predicted.values().map(|v| v.states).sum::<usize>(), 60);
    assert!(r.agreement > 0.8, "{r:?}");
    let again = common::in_pool(1, || prediction_check(&exact, &opts)).unwrap();
    assert_eq!(r.total, again.total);
    assert_eq!(r.examples, again.examples);
}
