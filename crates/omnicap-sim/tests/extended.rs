//! The simulator on the extended models (model.md section 10, E4): it holds the
//! decided CoP (E1), simulates the double support (E2) and counts capture
//! with the analysis's P0, so that the controller's predicted step counts
//! hold in simulation for E1, E2 and E1 + E2 as they do for the paper,
//! with the paper's disk and with the sole rectangle (model.md section 11:
//! E1's choices on the rectangle, E2's CoP at the soles' hull point
//! nearest the ICP).

#![allow(clippy::unwrap_used, clippy::expect_used)]

use std::sync::{Mutex, OnceLock};

use omnicap_control::{Controller, ControllerOptions, Lookup, Side, Situation, SupportFrame};
use omnicap_core::{Config, Problem, Solve, ZeroStep};
use omnicap_sim::{
    CheckOptions, Impulse, InitialState, OmnicapStepper, PlanReason, SimOptions, StepController,
    prediction_check, simulate,
};

const M: u32 = 10;

#[derive(Clone, Copy, PartialEq, Debug)]
enum Ext {
    Cop,
    Ds,
    CopDs,
    /// The same on the 0.10 x 0.08 m sole.
    SoleCop,
    SoleDs,
    SoleCopDs,
}

fn config(ext: Ext) -> Config {
    let mut c = Config::nao_paper();
    c.analysis.grid = M;
    if matches!(ext, Ext::Cop | Ext::CopDs | Ext::SoleCop | Ext::SoleCopDs) {
        c.analysis.cop.rings = 2;
        c.analysis.cop.directions = 8;
    }
    if matches!(ext, Ext::Ds | Ext::CopDs | Ext::SoleDs | Ext::SoleCopDs) {
        c.analysis.zero_step = ZeroStep::Capsule;
        c.robot.double_support_s = 0.05;
    }
    if matches!(ext, Ext::SoleCop | Ext::SoleDs | Ext::SoleCopDs) {
        c.robot.set_sole(0.10, 0.08);
    }
    c
}

fn stepper(ext: Ext) -> OmnicapStepper {
    type Cache = Vec<(Ext, Problem, Vec<u8>)>;
    static CACHE: OnceLock<Mutex<Cache>> = OnceLock::new();
    let mut g = CACHE.get_or_init(Default::default).lock().unwrap();
    let (p, l) = match g.iter().find(|(e, _, _)| *e == ext) {
        Some((_, p, l)) => (p.clone(), l.clone()),
        None => {
            let p = Problem::new(&config(ext)).unwrap();
            let l = Solve::new(&p).run().unwrap().into_levels();
            g.push((ext, p.clone(), l.clone()));
            (p, l)
        }
    };
    let options = ControllerOptions {
        lookup: Lookup::Exact,
        refine: 1,
    };
    OmnicapStepper::new(Controller::new(p, l, options).unwrap())
}

/// The posture of the prediction check: right foot at the origin, CoM above
/// it, the ICP at `icp`, swing foot at `swing` (its reference).
fn posture(ctl: &OmnicapStepper, icp: [f64; 2], swing: [f64; 2]) -> InitialState {
    let w0 = ctl.model().omega0();
    InitialState {
        com_world: [0.0, 0.0],
        com_vel_world: [icp[0] * w0, icp[1] * w0],
        support_side: Side::Right,
        support_world: [0.0, 0.0],
        swing_world: swing,
        nominal_left: swing,
        nominal_right: [0.0, 0.0],
    }
}

fn situation(init: &InitialState) -> Situation {
    Situation {
        com_world: init.com_world.into(),
        com_vel_world: init.com_vel_world.into(),
        support_side: init.support_side,
        support_world: init.support_world.into(),
        swing_world: init.swing_world.into(),
        reference_world: init.swing_world.into(),
    }
}

/// Deterministic states spread over the domain (r_cp, theta_cp, swing).
fn states(ctl: &OmnicapStepper) -> impl Iterator<Item = InitialState> + '_ {
    let m = ctl.model();
    let (r0, r1) = m.step_length_range_m();
    let (t0, t1) = m.step_angle_range_rad();
    (0..4000).map(move |i| {
        let f = |k: u32| (i as f64 * [0.754877, 0.569840, 0.362357, 0.281323][k as usize]) % 1.0;
        let r = m.foot_radius_m() + f(0) * (m.icp_max_m() - m.foot_radius_m());
        let th = f(1) * std::f64::consts::TAU;
        let rs = r0 + f(2) * (r1 - r0);
        let ts = t0 + f(3) * (t1 - t0);
        posture(
            ctl,
            [r * th.cos(), r * th.sin()],
            [rs * ts.cos(), rs * ts.sin()],
        )
    })
}

/// Predicted N = steps taken for each extended model: no state falls or
/// needs more steps than predicted, and most take exactly N.
#[test]
fn predictions_hold_for_the_extended_models() {
    for ext in [
        Ext::Cop,
        Ext::Ds,
        Ext::CopDs,
        Ext::SoleCop,
        Ext::SoleDs,
        Ext::SoleCopDs,
    ] {
        let ctl = stepper(ext);
        let opts = CheckOptions {
            samples: 150,
            ..CheckOptions::default()
        };
        let r = prediction_check(&ctl, &opts).unwrap();
        let t = r.total;
        assert_eq!(t.states, 150);
        assert_eq!(
            (t.fell, t.more, t.too_many_steps, t.other_failure),
            (0, 0, 0, 0),
            "{ext:?}: {r:?}"
        );
        assert!(r.agreement > 0.9, "{ext:?}: {r:?}");
    }
}

/// E1: where the decision holds a CoP other than the paper's and captures
/// in one step that the paper's CoP would not capture, the simulation
/// captures in that one step (so it held the decided CoP, at the decided
/// point in world xy).
#[test]
fn the_decided_cop_is_held() {
    for ext in [Ext::Cop, Ext::SoleCop] {
        decided_cop_is_held(ext);
    }
}

fn decided_cop_is_held(ext: Ext) {
    let ctl = stepper(ext);
    let model = ctl.model().clone();
    let mut tested = 0;
    for init in states(&ctl) {
        let s = situation(&init);
        let d = ctl.controller().decide(&s);
        let (Some(1), Some(l)) = (d.steps(), d.landing()) else {
            continue;
        };
        if l.cop_choice == 0 || model.captures_with(&d.state, l.support, 0) {
            continue;
        }
        let opts = SimOptions {
            settle_s: 0.0,
            record: true,
            ..SimOptions::default()
        };
        let r = simulate(&ctl, &init, &[], &opts).unwrap();
        assert!(
            r.captured && r.steps == 1,
            "{init:?}: {:?} {:?}",
            r.steps,
            r.failure
        );
        assert_eq!(r.plans[0].cop_world, l.cop_world);
        // the trace's CoP is the held point through the step
        let td = r.support_exchanges_s[0];
        for smp in r.trace.iter().filter(|x| x.t < td) {
            assert_eq!(Some(smp.cop), l.cop_world);
        }
        tested += 1;
        if tested == 5 {
            break;
        }
    }
    assert!(
        tested >= 3,
        "{ext:?}: only {tested} states with a non-paper capturing CoP"
    );
}

/// E2: after a touchdown that does not end in the capsule, both feet stay
/// down for T_ds, then the old foot lifts and the controller plans at that
/// instant, with the lift-off ICP of the model's step map (for a left
/// landing, in its mirrored frame).
#[test]
fn double_support_follows_the_step_map() {
    let t_ds = 0.05;
    for ext in [Ext::Ds, Ext::CopDs, Ext::SoleDs, Ext::SoleCopDs] {
        let ctl = stepper(ext);
        let model = ctl.model().clone();
        let mut tested = 0;
        for init in states(&ctl) {
            let d = ctl.controller().decide(&situation(&init));
            let (Some(n), Some(l)) = (d.steps(), d.landing()) else {
                continue;
            };
            if n < 2 {
                continue;
            }
            let opts = SimOptions {
                settle_s: 0.0,
                record: true,
                ..SimOptions::default()
            };
            let r = simulate(&ctl, &init, &[], &opts).unwrap();
            assert!(
                r.captured && r.steps <= n as usize,
                "{init:?}: {:?} {:?}",
                r.steps,
                r.failure
            );
            assert_eq!(r.plans[1].reason, PlanReason::LiftOff);
            let td = r.support_exchanges_s[0];
            let lift = r.plans[1].time_s;
            assert!((lift - td - t_ds).abs() < 1e-9, "{td} {lift}");
            assert_eq!(r.plans[0].double_support_s, t_ds);
            // the ICP at lift-off is the step map's, in the new (left) frame
            let step = model.step_with(&d.state, l.support, l.cop_choice);
            let new = SupportFrame {
                origin_world: r.landings[0],
                side: Side::Left,
            };
            let want = new.world_from_support(step.icp_next_xy);
            let got = r.trace.iter().find(|x| x.t == lift).unwrap().icp;
            assert!(
                (got[0] - want[0]).hypot(got[1] - want[1]) < 1e-9,
                "{got:?} {want:?}"
            );
            // during the double support the CoP is the capsule's, the model's q
            let old = SupportFrame {
                origin_world: [0.0, 0.0],
                side: Side::Right,
            };
            let q = old.world_from_support(step.double_support_cop_xy.unwrap());
            for smp in r.trace.iter().filter(|x| x.t >= td && x.t < lift) {
                assert!((smp.cop[0] - q[0]).hypot(smp.cop[1] - q[1]) < 1e-9);
            }
            tested += 1;
            if tested == 5 {
                break;
            }
        }
        assert!(tested >= 3, "{ext:?}: {tested}");
    }
}

/// E2: a touchdown with the ICP in the capsule is a capture: the robot
/// rests in double support (both feet down, the CoP on the ICP), even
/// though the ICP is outside the new foot.
#[test]
fn capsule_touchdown_is_a_capture() {
    let ctl = stepper(Ext::Ds);
    let model = ctl.model().clone();
    let w = model.foot_radius_m();
    let mut tested = 0;
    for init in states(&ctl) {
        let d = ctl.controller().decide(&situation(&init));
        let (Some(1), Some(l)) = (d.steps(), d.landing()) else {
            continue;
        };
        let step = model.step_with(&d.state, l.support, l.cop_choice);
        if step.icp_touchdown_next_xy[0].hypot(step.icp_touchdown_next_xy[1]) < w {
            continue;
        }
        let opts = SimOptions {
            settle_s: 0.2,
            record: true,
            ..SimOptions::default()
        };
        let r = simulate(&ctl, &init, &[], &opts).unwrap();
        assert!(r.captured && r.steps == 1, "{:?} {:?}", r.steps, r.failure);
        assert_eq!(r.plans.len(), 1);
        let last = r.trace.last().unwrap();
        assert_eq!(last.cop, last.icp);
        let to_new = (last.icp[0] - r.landings[0][0]).hypot(last.icp[1] - r.landings[0][1]);
        assert!(to_new >= w, "{to_new}");
        tested += 1;
        if tested == 5 {
            break;
        }
    }
    assert!(tested >= 3, "{tested}");
}

/// The extended simulation is mirror symmetric: the mirrored push gives the
/// mirrored landings at the same times.
#[test]
fn extended_runs_are_mirror_symmetric() {
    for ext in [Ext::CopDs, Ext::SoleCopDs] {
        runs_are_mirror_symmetric(ext);
    }
}

fn runs_are_mirror_symmetric(ext: Ext) {
    let ctl = stepper(ext);
    let init = InitialState::fig6();
    let imp = [Impulse {
        time_s: 0.0,
        delta_velocity_mps: [-0.26, -0.14],
    }];
    let opts = SimOptions::default();
    let a = simulate(&ctl, &init, &imp, &opts).unwrap();
    let b = simulate(&ctl, &init.mirrored(), &[imp[0].mirrored()], &opts).unwrap();
    assert!(a.captured && b.captured);
    assert_eq!(a.steps, b.steps);
    for (p, q) in a.landings.iter().zip(&b.landings) {
        assert!((p[0] - q[0]).abs() < 1e-12 && (p[1] + q[1]).abs() < 1e-12);
    }
    for (s, t) in a.support_exchanges_s.iter().zip(&b.support_exchanges_s) {
        assert!((s - t).abs() < 1e-12);
    }
}
