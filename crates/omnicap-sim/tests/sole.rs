//! The LIPM simulator with a sole (feet.md F4, model.md section 11): the
//! CoP on the rectangle, a push the ankles hold without a step, and the
//! conventional stepper on the rectangle.
#![allow(clippy::unwrap_used, missing_docs)]

use omnicap_control::{Controller, ControllerOptions, Side};
use omnicap_core::{Config, Problem, Solve};
use omnicap_sim::{
    ConventionalStepper, Impulse, InitialState, OmnicapStepper, SimOptions, simulate,
};

const L: f64 = 0.10;
const W: f64 = 0.08;

fn config(sole: bool) -> Config {
    let mut c = Config::nao_paper();
    c.analysis.grid = 10;
    if sole {
        c.robot.set_sole(L, W);
    }
    c
}

fn omnicap(sole: bool) -> OmnicapStepper {
    let p = Problem::new(&config(sole)).unwrap();
    let levels = Solve::new(&p).run().unwrap().into_levels();
    OmnicapStepper::new(Controller::new(p, levels, ControllerOptions::default()).unwrap())
}

/// Standing on the right foot, the CoM moving at `v0` along +x: the ICP at
/// `v0 / omega0` ahead of the foot centre.
fn standing(v0: f64) -> InitialState {
    InitialState {
        com_vel_world: [v0, 0.0],
        ..InitialState::fig6()
    }
}

/// The ICP 0.045 m ahead: inside the 0.10 m long sole, outside the
/// inscribed 0.04 m disk. The sole model holds it on the ankles (no step,
/// at rest); the disk model of the same robot steps.
#[test]
fn a_push_the_ankles_hold_takes_no_step() {
    let omega0 = (9.81f64 / 0.3).sqrt();
    let v0 = 0.045 * omega0;
    let opts = SimOptions::default();
    let sole = simulate(&omnicap(true), &standing(v0), &[], &opts).unwrap();
    assert_eq!(sole.steps, 0, "{sole:?}");
    assert!(sole.captured && sole.at_rest, "{sole:?}");
    let disk = simulate(&omnicap(false), &standing(v0), &[], &opts).unwrap();
    assert!(disk.steps >= 1, "{disk:?}");
}

/// Pushes that need steps: every recorded CoP lies on the support sole
/// (the rectangle about the support foot), and some lie beyond the
/// inscribed disk (the rectangle's corners and ends are used), with the
/// omnicap controller and the conventional stepper.
#[test]
fn the_cop_stays_on_the_rectangle() {
    let opts = SimOptions {
        record: true,
        ..SimOptions::default()
    };
    let conventional =
        ConventionalStepper::new(Problem::new(&config(true)).unwrap().model().clone(), 0.32)
            .unwrap();
    let omni = omnicap(true);
    let controllers: [&dyn omnicap_sim::StepController; 2] = [&omni, &conventional];
    let mut beyond_disk = 0;
    let mut stepped = 0;
    for ctl in controllers {
        for k in 0..8 {
            let phi = std::f64::consts::TAU * f64::from(k) / 8.0;
            let dv = [0.45 * phi.cos(), 0.45 * phi.sin()];
            let push = Impulse {
                time_s: 0.0,
                delta_velocity_mps: dv,
            };
            let r = simulate(ctl, &InitialState::fig6(), &[push], &opts).unwrap();
            stepped += usize::from(r.steps > 0);
            for s in &r.trace {
                let centre = match s.support {
                    Side::Left => s.left,
                    Side::Right => s.right,
                };
                let d = [s.cop[0] - centre[0], s.cop[1] - centre[1]];
                assert!(
                    d[0].abs() <= L / 2.0 + 1e-12 && d[1].abs() <= W / 2.0 + 1e-12,
                    "{}: CoP {d:?} off the sole at t = {}",
                    ctl.name(),
                    s.t
                );
                beyond_disk += usize::from(d[0].hypot(d[1]) > W / 2.0 + 1e-9);
            }
        }
    }
    assert!(stepped > 8, "{stepped}");
    assert!(beyond_disk > 100, "{beyond_disk}");
}

/// With the capsule P0 the robot may rest in double support; every CoP
/// lies in the hull of both soles (on the support sole, or in double
/// support at the hull point nearest the ICP), and some runs rest in the
/// hull outside either sole.
#[test]
fn capsule_rests_in_the_hull_of_both_soles() {
    let mut c = config(true);
    c.analysis.zero_step = omnicap_core::ZeroStep::Capsule;
    let p = Problem::new(&c).unwrap();
    let levels = Solve::new(&p).run().unwrap().into_levels();
    let ctl = OmnicapStepper::new(
        Controller::new(p.clone(), levels, ControllerOptions::default()).unwrap(),
    );
    let foot = *p.model().foot();
    let opts = SimOptions {
        record: true,
        ..SimOptions::default()
    };
    let (mut captured, mut outside_soles) = (0, 0);
    for k in 0..12 {
        let phi = std::f64::consts::TAU * f64::from(k) / 12.0;
        let push = Impulse {
            time_s: 0.0,
            delta_velocity_mps: [0.4 * phi.cos(), 0.4 * phi.sin()],
        };
        let r = simulate(&ctl, &InitialState::fig6(), &[push], &opts).unwrap();
        captured += usize::from(r.captured);
        for s in &r.trace {
            let d = [s.cop[0] - s.right[0], s.cop[1] - s.right[1]];
            let u = [s.left[0] - s.right[0], s.left[1] - s.right[1]];
            let q = foot.hull_nearest(d, u);
            assert!(
                (q[0] - d[0]).abs() < 1e-12 && (q[1] - d[1]).abs() < 1e-12,
                "CoP {d:?} outside the hull at t = {}",
                s.t
            );
            let in_right = d[0].abs() <= L / 2.0 + 1e-12 && d[1].abs() <= W / 2.0 + 1e-12;
            let e = [d[0] - u[0], d[1] - u[1]];
            let in_left = e[0].abs() <= L / 2.0 + 1e-12 && e[1].abs() <= W / 2.0 + 1e-12;
            outside_soles += usize::from(!in_right && !in_left);
        }
    }
    assert!(captured >= 6, "{captured}");
    assert!(outside_soles > 0, "{outside_soles}");
}
