//! The solver against a naive, obviously-correct implementation of
//! model.md sections 3-6, written here from the spec alone (it shares no code
//! with the crate beyond reading the configuration's numbers; the grid of
//! section 5 is `common::NaiveGrid`).

#![allow(clippy::unwrap_used, clippy::expect_used)]

mod common;

use common::{INF, NaiveGrid};
use omnicap_core::{Config, Problem, Solve, ZeroStep};
use std::f64::consts::{PI, TAU};

struct Naive {
    w: f64,
    omega0: f64,
    v: f64,
    dt: f64,
    capsule: bool,
    grid: NaiveGrid,
}

impl Naive {
    fn new(c: &Config) -> Self {
        let r = &c.robot;
        Naive {
            w: r.foot_radius_m,
            omega0: (r.gravity_mps2 / r.com_height_m).sqrt(),
            v: r.swing_speed_mps,
            dt: r.min_step_duration_s,
            capsule: c.analysis.zero_step == ZeroStep::Capsule,
            grid: NaiveGrid::new(c),
        }
    }

    /// f(x, u) and the P0 test. Returns Ok(true) if in P0, Ok(false) with
    /// the next state otherwise.
    fn step(&self, x: [f64; 4], u: [f64; 2]) -> (bool, [f64; 4]) {
        let dist = (x[2] * x[2] + u[0] * u[0] - 2.0 * x[2] * u[0] * (x[3] - u[1]).cos())
            .max(0.0)
            .sqrt();
        let tau = dist / self.v + self.dt;
        let r_hat = if x[0] > self.w {
            (x[0] - self.w) * (self.omega0 * tau).exp() + self.w
        } else {
            x[0]
        };
        let alpha = r_hat * x[1].cos() - u[0] * u[1].cos();
        let beta = -r_hat * x[1].sin() + u[0] * u[1].sin();
        let r = alpha.hypot(beta);
        let mut theta = beta.atan2(alpha);
        if theta < 0.0 {
            theta += TAU;
        }
        let in_p0 = if self.capsule {
            // within w of the segment from the old support foot (origin of
            // the old frame) to the landing point, measured in the old frame
            // where the ICP at touchdown is r_hat along theta_cp
            let (px, py) = (r_hat * x[1].cos(), r_hat * x[1].sin());
            let (ux, uy) = (u[0] * u[1].cos(), u[0] * u[1].sin());
            let t = (px * ux + py * uy) / (ux * ux + uy * uy);
            let dist = if t <= 0.0 {
                r_hat // the old foot's centre: the polar distance itself
            } else if t >= 1.0 {
                r // the new foot's centre
            } else {
                (px - t * ux).hypot(py - t * uy)
            };
            r < self.w || dist < self.w
        } else {
            r < self.w
        };
        (in_p0, [r, theta, u[0], PI - u[1]])
    }

    /// Algorithm 1, literally: every level re-evaluates every pair.
    fn solve(&self) -> Vec<u8> {
        let n = (self.grid.m + 1).pow(4);
        let mut level = vec![INF; n];
        let states = self.grid.states();
        let inputs = self.grid.landings();
        let mut big_n = 1u8;
        loop {
            let prev = level.clone();
            let mut added = 0;
            for (idx, x) in states.iter().enumerate() {
                if prev[idx] != INF {
                    continue;
                }
                let ok = inputs.iter().any(|u| {
                    let (p0, next) = self.step(*x, *u);
                    if big_n == 1 {
                        p0
                    } else {
                        !p0 && self
                            .grid
                            .surrounding(next)
                            .is_some_and(|b| b.iter().all(|&i| prev[i] < big_n))
                    }
                });
                if ok {
                    level[idx] = big_n;
                    added += 1;
                }
            }
            if added == 0 {
                return level;
            }
            big_n += 1;
        }
    }
}

fn check(config: &Config) {
    let naive = Naive::new(config).solve();
    let problem = Problem::new(config).unwrap();
    let basin = Solve::new(&problem).run().unwrap();
    let differing: Vec<_> = (0..naive.len())
        .filter(|&i| naive[i] != basin.levels()[i])
        .collect();
    assert!(
        differing.is_empty(),
        "{} states differ, first {:?}: naive {} vs solver {}",
        differing.len(),
        problem.grid().state_coords(differing[0]),
        naive[differing[0]],
        basin.levels()[differing[0]]
    );
    assert!(
        naive.contains(&2),
        "test grid too coarse to exercise level 2"
    );
}

#[test]
fn disk_m6_equals_naive() {
    let mut c = Config::nao_paper();
    c.analysis.grid = 6;
    check(&c);
}

#[test]
fn capsule_m6_equals_naive() {
    let mut c = Config::nao_paper();
    c.analysis.grid = 6;
    c.analysis.zero_step = ZeroStep::Capsule;
    check(&c);
}

#[test]
fn odd_grid_and_asymmetric_fan_equal_naive() {
    // M odd puts theta_cp = pi off the grid; an asymmetric landing fan makes
    // the swing coordinates after a step fall between grid lines (16 corners).
    let mut c = Config::nao_paper();
    c.analysis.grid = 7;
    c.robot.theta_f_min_deg = 25.0;
    c.robot.theta_f_max_deg = 150.0;
    check(&c);
}
