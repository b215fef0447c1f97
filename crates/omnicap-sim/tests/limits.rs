//! Resource limits and checked postures of the simulator: runs, samples
//! and scenario sizes bounded, impossible postures refused.
#![allow(clippy::unwrap_used, missing_docs)]

mod common;

use omnicap_control::Lookup;
use omnicap_sim::sim::MAX_TRACE_SAMPLES;
use omnicap_sim::{InitialState, Scenario, SimError, SimOptions, simulate};

#[test]
fn tiny_control_periods_and_long_runs_are_refused_clearly() {
    for (opts, field) in [
        (
            SimOptions {
                control_period_s: 1e-9,
                ..SimOptions::default()
            },
            "sim.control_period_s",
        ),
        (
            SimOptions {
                duration_s: 1e6,
                ..SimOptions::default()
            },
            "sim.duration_s",
        ),
        (
            SimOptions {
                control_period_s: 1e-6,
                duration_s: 3000.0,
                ..SimOptions::default()
            },
            "sim.duration_s",
        ),
    ] {
        match opts.validate() {
            Err(SimError::InvalidOption { field: f, reason }) => {
                assert_eq!(f, field, "{reason}");
            }
            other => panic!("{opts:?}: {other:?}"),
        }
    }
}

#[test]
fn a_recorded_trace_is_bounded_and_says_how_it_was_thinned() {
    let ctl = common::omnicap(8, Lookup::Exact);
    let s = Scenario::fig6();
    let opts = SimOptions {
        control_period_s: 2e-5,
        duration_s: 5.0,
        settle_s: 5.0,
        record: true,
        ..SimOptions::default()
    };
    let r = simulate(&ctl, &s.initial, &s.impulses, &opts).unwrap();
    assert!(r.trace_every > 1, "{}", r.trace_every);
    assert!(r.trace.len() <= MAX_TRACE_SAMPLES, "{}", r.trace.len());
    assert!(r.trace.len() > MAX_TRACE_SAMPLES / 4, "{}", r.trace.len());
    // the default run keeps every instant
    let r = simulate(
        &ctl,
        &s.initial,
        &s.impulses,
        &SimOptions {
            record: true,
            ..SimOptions::default()
        },
    )
    .unwrap();
    assert_eq!(r.trace_every, 1);
}

#[test]
fn overlapping_feet_are_refused_and_a_distant_swing_foot_warns() {
    let model = common::model();
    let mut init = InitialState::fig6();
    init.swing_world = init.support_world;
    let e = init.check(&model).unwrap_err().to_string();
    assert!(
        e.contains("initial.swing_foot_m") && e.contains("overlap"),
        "{e}"
    );
    let ctl = common::omnicap(8, Lookup::Exact);
    assert!(simulate(&ctl, &init, &[], &SimOptions::default()).is_err());
    init.swing_world = [0.0, 3.0];
    let w = init.check(&model).unwrap();
    assert!(w.len() == 1 && w[0].contains("r_f,max"), "{w:?}");
    assert!(InitialState::fig6().check(&model).unwrap().is_empty());
}
