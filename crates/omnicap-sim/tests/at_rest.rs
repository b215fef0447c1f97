//! "Captured" means at rest, not only upright: hand-built runs whose end
//! state is known in closed form. A push that leaves the ICP `xi` inside the
//! support disk needs no step; the CoP sits on the ICP, so the CoM speed
//! decays as `|v(t)| = |v0| e^{-omega0 t}` and the robot is at rest
//! `REST_WINDOW_S` after the first control instant with `|v| < 0.05
//! sqrt(g z0)`.
#![allow(clippy::unwrap_used, missing_docs)]

mod common;

use omnicap_control::{Side, Situation};
use omnicap_core::Model;
use omnicap_sim::sim::{REST_SPEED_FRACTION, REST_WINDOW_S};
use omnicap_sim::{
    ConventionalStepper, Failure, InitialState, Plan, Scenario, SimOptions, StepController,
    SweepOptions, push_sweep, simulate,
};

/// Standing on the right foot at the origin, the left foot lifted at
/// (0, 0.1) m, the CoM above the support foot moving at `v0` m/s along +x:
/// the ICP at `v0 / omega0` (0.035 m for 0.2 m/s), inside the 0.04 m foot.
fn standing(v0: f64) -> InitialState {
    InitialState {
        com_vel_world: [v0, 0.0],
        ..InitialState::fig6()
    }
}

fn rest_speed(m: &Model) -> f64 {
    REST_SPEED_FRACTION * (m.gravity_mps2() * m.com_height_m()).sqrt()
}

#[test]
fn a_run_that_ends_moving_is_not_captured() {
    let m = common::model();
    let ctl = ConventionalStepper::new(m.clone(), 0.32).unwrap();
    let v0 = 0.2;
    assert!(v0 / m.omega0() < m.foot_radius_m());
    let opts = SimOptions {
        duration_s: 0.1,
        settle_s: 0.0,
        ..SimOptions::default()
    };
    let r = simulate(&ctl, &standing(v0), &[], &opts).unwrap();
    // no step, the ICP in the foot the whole time, but the CoM still moving
    assert_eq!(r.steps, 0);
    let speed = v0 * (-m.omega0() * 0.1).exp();
    assert!(
        (r.final_com_speed_mps - speed).abs() < 1e-9,
        "{} vs {speed}",
        r.final_com_speed_mps
    );
    assert!(r.final_com_speed_mps > rest_speed(&m));
    assert!(!r.at_rest);
    assert!(!r.captured, "{r:?}");
    assert_eq!(r.failure, Some(Failure::NotCapturedInTime));
    assert_eq!(r.capture_time_s, None);

    // slow enough at the end but not for the whole window: not at rest
    let opts = SimOptions {
        duration_s: 0.4,
        ..opts
    };
    let r = simulate(&ctl, &standing(v0), &[], &opts).unwrap();
    assert!(r.final_com_speed_mps < rest_speed(&m));
    assert!(!r.at_rest && !r.captured, "{r:?}");
    assert_eq!(r.failure, Some(Failure::NotCapturedInTime));
}

#[test]
fn a_run_at_rest_is_captured_and_lasts_until_it_is() {
    let m = common::model();
    let ctl = ConventionalStepper::new(m.clone(), 0.32).unwrap();
    let v0 = 0.2;
    let h = SimOptions::default().control_period_s;
    for settle_s in [0.0, 0.3] {
        let opts = SimOptions {
            settle_s,
            ..SimOptions::default()
        };
        let r = simulate(&ctl, &standing(v0), &[], &opts).unwrap();
        assert!(r.captured && r.at_rest, "{r:?}");
        assert_eq!(r.failure, None);
        assert_eq!(r.steps, 0);
        assert_eq!(r.capture_time_s, Some(0.0));
        // slower than the bound from t1 = ln(v0 / v_rest) / omega0 on (by
        // hand for Table I: ln(0.2 / 0.085776) / 5.71839 = 0.14804 s, the
        // first control instant 0.149 s); at rest 0.5 s later
        let t1 = (v0 / rest_speed(&m)).ln() / m.omega0();
        assert!((t1 - 0.14804).abs() < 1e-4, "{t1}");
        let first = (t1 / h).ceil() * h;
        assert!(
            (r.end_time_s - (first + REST_WINDOW_S)).abs() < 1e-9,
            "{} vs {}",
            r.end_time_s,
            first + REST_WINDOW_S
        );
        let speed = v0 * (-m.omega0() * r.end_time_s).exp();
        assert!((r.final_com_speed_mps - speed).abs() < 1e-9);
        assert!(r.final_com_speed_mps < rest_speed(&m));
    }
    // a long settle_s is honoured too
    let opts = SimOptions {
        settle_s: 1.0,
        ..SimOptions::default()
    };
    let r = simulate(&ctl, &standing(v0), &[], &opts).unwrap();
    assert!(r.captured && (r.end_time_s - 1.0).abs() < 1e-9, "{r:?}");
}

#[test]
fn a_push_the_run_recovers_from_is_at_rest_in_the_report() {
    let m = common::model();
    let ctl = ConventionalStepper::new(m.clone(), 0.32).unwrap();
    let s = Scenario::fig6();
    let r = simulate(&ctl, &s.initial, &s.impulses, &s.sim).unwrap();
    let report = omnicap_sim::RunReport::new(&s, 20, &r, &[]);
    let v = serde_json::to_value(&report).unwrap();
    assert_eq!(v["at_rest"], r.at_rest);
    assert_eq!(v["captured"], r.captured);
    assert_eq!(
        v["final_com_speed_mps"].as_f64(),
        Some(r.final_com_speed_mps)
    );
    if r.captured {
        assert!(r.at_rest && r.final_com_speed_mps < rest_speed(&m));
        assert!(r.end_time_s >= r.capture_time_s.unwrap() + REST_WINDOW_S - 1e-9);
    }
}

/// Steps in place forever: lands the swing foot where it is.
struct Shuffler(Model);

impl StepController for Shuffler {
    fn name(&self) -> String {
        "shuffler".into()
    }
    fn model(&self) -> &Model {
        &self.0
    }
    fn plan(&self, s: &Situation) -> Plan {
        Plan::step_to(&self.0, s.swing_world.0)
    }
}

#[test]
fn the_step_limit_fails() {
    let m = common::model();
    // a controller that never stops stepping hits the limit and fails,
    // however slowly the CoM moves
    let init = InitialState {
        com_world: [0.0, 0.05],
        ..InitialState::fig6()
    };
    for max_steps in [0, 1, 3] {
        let opts = SimOptions {
            max_steps,
            ..SimOptions::default()
        };
        let r = simulate(&Shuffler(m.clone()), &init, &[], &opts).unwrap();
        assert_eq!(r.failure, Some(Failure::TooManySteps), "{r:?}");
        assert_eq!(r.steps, max_steps as usize);
        assert!(!r.captured && !r.at_rest);
        assert_eq!(
            r.landing_feet.first().copied(),
            (max_steps > 0).then_some(Side::Left)
        );
    }
    // a push that needs n steps: captured with n allowed, failed with n - 1
    let ctl = ConventionalStepper::new(m.clone(), 0.32).unwrap();
    let s = Scenario::fig6();
    let r = simulate(&ctl, &s.initial, &s.impulses, &s.sim).unwrap();
    assert!(r.captured && r.steps >= 1, "{r:?}");
    let n = r.steps as u32;
    let opts = SimOptions {
        max_steps: n,
        ..s.sim
    };
    assert!(
        simulate(&ctl, &s.initial, &s.impulses, &opts)
            .unwrap()
            .captured
    );
    let opts = SimOptions {
        max_steps: n - 1,
        ..s.sim
    };
    let r = simulate(&ctl, &s.initial, &s.impulses, &opts).unwrap();
    assert!(!r.captured);
    assert_eq!(r.failure, Some(Failure::TooManySteps));
}

/// The sweep counts a push as recovered only at rest: in a run too short
/// to come to rest (0.3 s < the 0.5 s window) nothing is recovered, not
/// even a push that needs no step.
#[test]
fn the_sweep_recovers_only_at_rest() {
    let m = common::model();
    let ctl = ConventionalStepper::new(m.clone(), 0.32).unwrap();
    let ctls: [&dyn StepController; 1] = [&ctl];
    let short = SweepOptions {
        directions: 2,
        tolerance_mps: 0.05,
        scan_step_mps: 0.5,
        sim: SimOptions {
            duration_s: 0.3,
            settle_s: 0.0,
            ..SimOptions::default()
        },
        ..SweepOptions::default()
    };
    let rep = push_sweep(&InitialState::fig6(), &ctls, &short, &|_, _| {}).unwrap();
    for r in &rep.controllers[0].rows {
        assert!(r.max_dv_mps < 0.05, "{r:?}");
    }
    // with the default run length a push inside the foot is recovered
    let long = SweepOptions {
        sim: SweepOptions::default().sim,
        ..short
    };
    let rep = push_sweep(&InitialState::fig6(), &ctls, &long, &|_, _| {}).unwrap();
    let in_foot = m.foot_radius_m() * m.omega0();
    for r in &rep.controllers[0].rows {
        assert!(r.max_dv_mps >= in_foot - 0.05, "{r:?}");
    }
}
