//! Whole runs: the paper's Fig. 6 scenario, standing, mirror symmetry and
//! predicted step counts.

#![allow(clippy::unwrap_used, clippy::expect_used)]

mod common;

use common::{model, omnicap};
use omnicap_control::{Lookup, Side};
use omnicap_sim::{
    ConventionalStepper, Impulse, InitialState, OneStepStepper, PlanReason, Scenario, SimOptions,
    StepController, simulate,
};

fn close(a: f64, b: f64, tol: f64) -> bool {
    (a - b).abs() <= tol
}

#[test]
fn fig6_recovers_in_two_steps_as_predicted() {
    let ctl = omnicap(20, Lookup::Exact);
    let s = Scenario::fig6();
    let r = simulate(&ctl, &s.initial, &s.impulses, &s.sim).unwrap();
    assert!(r.captured, "{r:?}");
    assert_eq!(r.predicted_steps, Some(2));
    assert_eq!(r.steps, 2);
    assert_eq!(r.replans, 0);
    // left foot first, then the right foot
    assert_eq!(r.landing_feet, vec![Side::Left, Side::Right]);
    // the first step starts at the push, the second at the first touchdown
    assert_eq!(r.plans[0].time_s, 0.0);
    assert_eq!(r.plans[1].reason, PlanReason::Touchdown);
    assert_eq!(r.plans[1].time_s, r.support_exchanges_s[0]);
    for (d, p) in r.step_durations_s.iter().zip(&r.plans) {
        assert!(close(*d, p.step_duration_s.unwrap(), 1e-12));
    }
    // recorded values (M = 20, exact lookup): exchanges at 0.200 s and 0.377 s
    // (the paper: 0.16 s and 0.37 s)
    assert!(close(r.support_exchanges_s[0], 0.1996, 5e-4), "{r:?}");
    assert!(close(r.support_exchanges_s[1], 0.3774, 5e-4), "{r:?}");
    assert!(close(r.landings[0][0], -0.0802, 5e-4), "{r:?}");
    assert!(close(r.landings[0][1], 0.0409, 5e-4), "{r:?}");
    assert!(close(r.landings[1][0], -0.0386, 5e-4), "{r:?}");
    assert!(close(r.landings[1][1], -0.0674, 5e-4), "{r:?}");
}

#[test]
fn fig6_nearest_grid_predicts_two_steps_but_misses_the_foot() {
    // Recorded behaviour at M = 20: the paper's nearest-grid lookup plans the
    // same first step, then a second step that the nearest grid state says
    // captures (N = 1) but the true state does not: the ICP lands outside
    // the new foot and the robot keeps stepping.
    let ctl = omnicap(20, Lookup::NearestGrid);
    let s = Scenario::fig6();
    let r = simulate(&ctl, &s.initial, &s.impulses, &s.sim).unwrap();
    assert_eq!(r.predicted_steps, Some(2));
    assert_eq!(r.plans[1].predicted_steps, Some(1));
    assert!(r.steps > 2, "{r:?}");
}

#[test]
fn standing_robot_stays_put() {
    let ctl = omnicap(12, Lookup::Exact);
    let init = InitialState::fig6();
    let opts = SimOptions {
        settle_s: 1.0,
        record: true,
        ..SimOptions::default()
    };
    let r = simulate(&ctl, &init, &[], &opts).unwrap();
    assert!(r.captured);
    assert_eq!(r.steps, 0);
    assert!(r.plans.is_empty());
    assert_eq!(r.final_state.com, [0.0, 0.0]);
    assert_eq!(r.final_state.vel, [0.0, 0.0]);
    assert!(close(r.end_time_s, 1.0, 1e-9));
    assert!(
        r.trace
            .iter()
            .all(|s| s.left == [0.0, 0.10] && s.right == [0.0, 0.0])
    );
}

#[test]
fn push_inside_the_foot_takes_no_step() {
    let m = model();
    let ctl = omnicap(12, Lookup::Exact);
    let init = InitialState::fig6();
    // ICP offset dv / omega0 = 0.035 m < w = 0.04 m, in eight directions
    for k in 0..8 {
        let a = k as f64 * std::f64::consts::FRAC_PI_4;
        let dv = 0.035 * m.omega0();
        let imp = Impulse {
            time_s: 0.0,
            delta_velocity_mps: [dv * a.cos(), dv * a.sin()],
        };
        for c in [
            &ctl as &dyn StepController,
            &ConventionalStepper::new(m.clone(), 0.32).unwrap(),
            &OneStepStepper::new(m.clone()),
        ] {
            let r = simulate(c, &init, &[imp], &SimOptions::default()).unwrap();
            assert!(r.captured && r.steps == 0, "{}: {r:?}", c.name());
            // the ICP stays where the push put it
            assert!(close(r.final_icp[0], 0.035 * a.cos(), 1e-12));
            assert!(close(r.final_icp[1], 0.035 * a.sin(), 1e-12));
        }
    }
}

#[test]
fn mirrored_scenarios_give_mirrored_results() {
    let m = model();
    let omni = omnicap(20, Lookup::Exact);
    let grid = omnicap(20, Lookup::NearestGrid);
    let conv = ConventionalStepper::new(m.clone(), 0.32).unwrap();
    let one = OneStepStepper::new(m);
    let s = Scenario::fig6();
    let t = s.mirrored();
    for c in [&omni as &dyn StepController, &grid, &conv, &one] {
        let a = simulate(c, &s.initial, &s.impulses, &s.sim).unwrap();
        let b = simulate(c, &t.initial, &t.impulses, &t.sim).unwrap();
        assert_eq!(a.captured, b.captured, "{}", c.name());
        assert_eq!(a.steps, b.steps);
        assert_eq!(a.predicted_steps, b.predicted_steps);
        assert_eq!(a.support_exchanges_s, b.support_exchanges_s);
        for (p, q) in a.landings.iter().zip(&b.landings) {
            assert!(
                close(p[0], q[0], 1e-12) && close(p[1], -q[1], 1e-12),
                "{p:?} {q:?}"
            );
        }
        for (p, q) in a.landing_feet.iter().zip(&b.landing_feet) {
            assert_eq!(p.other(), *q);
        }
    }
}

#[test]
fn undisturbed_runs_take_the_predicted_steps() {
    // single pushes from the Fig. 6 posture: an undisturbed run afterwards
    // takes exactly the predicted number of steps
    let ctl = omnicap(20, Lookup::Exact);
    let init = InitialState::fig6();
    let mut checked = 0;
    for k in 0..24 {
        let a = (k as f64 * 15.0).to_radians();
        for dv in [0.3, 0.45] {
            let imp = Impulse {
                time_s: 0.0,
                delta_velocity_mps: [dv * a.cos(), dv * a.sin()],
            };
            let r = simulate(&ctl, &init, &[imp], &SimOptions::default()).unwrap();
            if let Some(n) = r.predicted_steps {
                assert!(r.captured, "{k} {dv}: {r:?}");
                assert_eq!(usize::from(n), r.steps, "{k} {dv}: {r:?}");
                assert_eq!(r.replans, 0);
                checked += 1;
            }
        }
    }
    assert!(checked > 20, "{checked}");
}

#[test]
fn a_push_during_a_step_triggers_one_replan() {
    let ctl = omnicap(20, Lookup::Exact);
    let s = Scenario::fig6();
    let mut imps = s.impulses.clone();
    imps.push(Impulse {
        time_s: 0.1,
        delta_velocity_mps: [0.05, -0.05],
    });
    let r = simulate(&ctl, &s.initial, &imps, &s.sim).unwrap();
    assert_eq!(r.replans, 1, "{r:?}");
    let p = r
        .plans
        .iter()
        .find(|p| p.reason == PlanReason::Disturbance)
        .unwrap();
    assert!(close(p.time_s, 0.1, 1e-9));
    // the step that was under way keeps its lift-off time
    assert!(r.step_durations_s[0] > 0.1);
    assert!(r.captured, "{r:?}");
    // an impulse below the tolerance changes nothing
    let mut tiny = s.impulses.clone();
    tiny.push(Impulse {
        time_s: 0.1,
        delta_velocity_mps: [1e-9, 0.0],
    });
    let q = simulate(&ctl, &s.initial, &tiny, &s.sim).unwrap();
    assert_eq!(q.replans, 0);
    assert_eq!(q.steps, 2);
}

#[test]
fn fig6_figures_render() {
    let ctl = omnicap(20, Lookup::Exact);
    let mut s = Scenario::fig6();
    s.sim.record = true;
    let r = simulate(&ctl, &s.initial, &s.impulses, &s.sim).unwrap();
    assert!(!r.trace.is_empty());
    let feet = omnicap_sim::plot::feet(&r, "feet").unwrap();
    let top = omnicap_sim::plot::top_view(&r, &s.initial, 0.04, "top").unwrap();
    for f in [&feet, &top] {
        assert!(f.svg.contains("<svg") && f.svg.contains("[m]"));
        assert!(f.png.starts_with(b"\x89PNG"));
    }
    assert!(feet.svg.contains("left foot") && top.svg.contains("ICP path"));
}

#[test]
fn the_run_report_carries_the_run_and_the_papers_figures() {
    let ctl = omnicap(20, Lookup::Exact);
    let s = Scenario::fig6();
    let r = simulate(&ctl, &s.initial, &s.impulses, &s.sim).unwrap();
    let warnings = vec!["w".to_string()];
    let v = serde_json::to_value(omnicap_sim::RunReport::new(&s, 20, &r, &warnings)).unwrap();
    assert_eq!(v["scenario"], "fig6");
    assert_eq!(v["grid"], 20);
    assert_eq!(v["steps"], 2);
    assert_eq!(v["predicted_steps"], 2);
    assert_eq!(v["captured"], true);
    assert_eq!(v["support_exchanges_s"][1], r.support_exchanges_s[1]);
    assert_eq!(v["paper"]["support_exchanges_s"][0], 0.16);
    assert_eq!(v["paper"]["predicted_steps"], 2);
    assert_eq!(v["warnings"][0], "w");
    assert_eq!(v["trace_every"], 1);
    // no figures drawn: no `plots` key
    assert!(v.get("plots").is_none());
    // another scenario has no paper run to compare with
    let t = Scenario::builtin("fig6-mirrored").unwrap();
    let rt = simulate(&ctl, &t.initial, &t.impulses, &t.sim).unwrap();
    let vt = serde_json::to_value(omnicap_sim::RunReport::new(&t, 20, &rt, &[])).unwrap();
    assert!(vt["paper"].is_null());
}
