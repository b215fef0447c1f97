//! The closed-form integrator against eq. 4 and the LIPM solution.

#![allow(clippy::unwrap_used, clippy::expect_used)]

use omnicap_sim::dynamics::{Lipm, cop_in_disk, icp_after};

const OMEGA0: f64 = 5.718_391_382_198_319; // sqrt(9.81 / 0.3)

/// The paper's robot: omega0 = sqrt(9.81 / 0.3) = [`OMEGA0`].
fn model() -> omnicap_core::Model {
    let m = omnicap_core::Problem::new(&omnicap_core::Config::nao_paper())
        .unwrap()
        .model()
        .clone();
    assert!((m.omega0() - OMEGA0).abs() <= 1e-15 * OMEGA0);
    m
}

fn close2(a: [f64; 2], b: [f64; 2], tol: f64) {
    assert!(
        (a[0] - b[0]).abs() <= tol && (a[1] - b[1]).abs() <= tol,
        "{a:?} vs {b:?} (tol {tol})"
    );
}

#[test]
fn icp_follows_eq4_with_a_fixed_cop() {
    let s = Lipm {
        com: [0.01, -0.02],
        vel: [-0.26, -0.14],
    };
    let cop = [0.005, -0.01];
    for t in [0.0, 0.001, 0.1, 0.37, 1.0] {
        let icp = s.advance(cop, OMEGA0, t).icp(&model());
        let expect = [
            cop[0] + (s.icp(&model())[0] - cop[0]) * (OMEGA0 * t).exp(),
            cop[1] + (s.icp(&model())[1] - cop[1]) * (OMEGA0 * t).exp(),
        ];
        close2(icp, expect, 1e-14 * (OMEGA0 * t).exp().max(1.0));
        close2(
            icp_after(s.icp(&model()), cop, OMEGA0, t),
            expect,
            1e-15 * (OMEGA0 * t).exp().max(1.0),
        );
    }
}

#[test]
fn com_solves_the_lipm_ode() {
    // x'' = omega0^2 (x - p) by central differences, and x(0), x'(0) kept
    let s = Lipm {
        com: [0.02, 0.03],
        vel: [0.3, -0.1],
    };
    let cop = [0.0, 0.01];
    let h = 1e-4;
    for t in [0.05, 0.2, 0.4] {
        let xm = s.advance(cop, OMEGA0, t - h).com;
        let x0 = s.advance(cop, OMEGA0, t).com;
        let xp = s.advance(cop, OMEGA0, t + h).com;
        for k in 0..2 {
            let acc = (xp[k] - 2.0 * x0[k] + xm[k]) / (h * h);
            let expect = OMEGA0 * OMEGA0 * (x0[k] - cop[k]);
            assert!(
                (acc - expect).abs() < 1e-5 * expect.abs().max(1.0),
                "{acc} {expect}"
            );
            let v = s.advance(cop, OMEGA0, t).vel[k];
            let v_fd = (xp[k] - xm[k]) / (2.0 * h);
            assert!((v - v_fd).abs() < 1e-6, "{v} {v_fd}");
        }
    }
    let s0 = s.advance(cop, OMEGA0, 0.0);
    close2(s0.com, s.com, 1e-17);
    close2(s0.vel, s.vel, 1e-16);
}

#[test]
fn many_small_periods_equal_one_big_one() {
    // fixed CoP: 1 ms periods vs one 0.3 s interval
    let s = Lipm {
        com: [0.0, 0.0],
        vel: [-0.26, -0.14],
    };
    let cop = [-0.02, -0.01];
    let mut a = s;
    for _ in 0..300 {
        a = a.advance(cop, OMEGA0, 1e-3);
    }
    let b = s.advance(cop, OMEGA0, 0.3);
    close2(a.com, b.com, 1e-12);
    close2(a.vel, b.vel, 1e-12);
    // and with the CoP at the nearest disk point re-chosen every period
    // (radial ICP motion keeps it fixed)
    let w = 0.04;
    let mut c = s;
    for _ in 0..300 {
        let cop = cop_in_disk(c.icp(&model()), [0.0, 0.0], w);
        c = c.advance(cop, OMEGA0, 1e-3);
    }
    let cop0 = cop_in_disk(s.icp(&model()), [0.0, 0.0], w);
    let d = s.advance(cop0, OMEGA0, 0.3);
    close2(c.com, d.com, 1e-12);
    close2(c.vel, d.vel, 1e-12);
}

#[test]
fn com_and_icp_are_consistent() {
    // the ICP of the advanced state equals the CoM plus velocity over omega0,
    // and the CoM converges to a fixed ICP when the CoP sits on it
    let s = Lipm {
        com: [0.01, 0.0],
        vel: [0.05, 0.02],
    };
    let icp = s.icp(&model());
    let r = s.advance(icp, OMEGA0, 2.0);
    close2(r.icp(&model()), icp, 1e-12);
    close2(r.com, icp, 1e-6);
    // energy-free check: the orbital energy E = v^2 - omega0^2 (x - p)^2
    // is conserved with a fixed CoP
    let cop = [0.0, 0.0];
    let e = |l: &Lipm, k: usize| l.vel[k].powi(2) - OMEGA0.powi(2) * (l.com[k] - cop[k]).powi(2);
    let mut l = s;
    for _ in 0..500 {
        l = l.advance(cop, OMEGA0, 1e-3);
    }
    for k in 0..2 {
        assert!(
            (e(&l, k) - e(&s, k)).abs() < 1e-12,
            "{} {}",
            e(&l, k),
            e(&s, k)
        );
    }
}
