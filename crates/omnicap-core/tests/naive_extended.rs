//! The solver on the extended model (E1: CoP choices, E2: double support)
//! against a naive implementation written here from the extended model's
//! definition alone, in Cartesian coordinates and without the crate's code:
//! every level re-evaluates every (state, landing, CoP choice) triple.

#![allow(clippy::unwrap_used, clippy::expect_used)]

mod common;

use common::{INF, NaiveGrid};
use omnicap_core::config::CopConfig;
use omnicap_core::{Config, Problem, Solve, ZeroStep};
use std::f64::consts::{PI, TAU};

struct Naive {
    w: f64,
    omega0: f64,
    v: f64,
    dt: f64,
    t_ds: f64,
    rings: u32,
    dirs: u32,
    capsule: bool,
    grid: NaiveGrid,
}

fn sub(a: [f64; 2], b: [f64; 2]) -> [f64; 2] {
    [a[0] - b[0], a[1] - b[1]]
}

fn norm(a: [f64; 2]) -> f64 {
    (a[0] * a[0] + a[1] * a[1]).sqrt()
}

impl Naive {
    fn new(c: &Config) -> Self {
        let r = &c.robot;
        Naive {
            w: r.foot_radius_m,
            omega0: (r.gravity_mps2 / r.com_height_m).sqrt(),
            v: r.swing_speed_mps,
            dt: r.min_step_duration_s,
            t_ds: r.double_support_s,
            rings: c.analysis.cop.rings,
            dirs: c.analysis.cop.directions,
            capsule: c.analysis.zero_step == ZeroStep::Capsule,
            grid: NaiveGrid::new(c),
        }
    }

    /// Distance of p from the segment [a, b] and the segment point nearest p.
    fn segment(p: [f64; 2], a: [f64; 2], b: [f64; 2]) -> (f64, [f64; 2]) {
        let ab = sub(b, a);
        let t = ((p[0] - a[0]) * ab[0] + (p[1] - a[1]) * ab[1]) / (ab[0] * ab[0] + ab[1] * ab[1]);
        let t = t.clamp(0.0, 1.0);
        let q = [a[0] + t * ab[0], a[1] + t * ab[1]];
        (norm(sub(p, q)), q)
    }

    /// One step with CoP choice (i, j): whether it ends in P0, and the next
    /// state (ICP at lift-off of the next step) otherwise.
    fn step(&self, x: [f64; 4], u: [f64; 2], i: u32, j: u32) -> (bool, [f64; 4]) {
        let xi0 = [x[0] * x[1].cos(), x[0] * x[1].sin()];
        let sw = [x[2] * x[3].cos(), x[2] * x[3].sin()];
        let land = [u[0] * u[1].cos(), u[0] * u[1].sin()];
        let tau = norm(sub(sw, land)) / self.v + self.dt;
        let e = (self.omega0 * tau).exp();
        let paper = i == self.rings && j == 0;
        // the CoP held during the single support
        let c = if paper {
            if x[0] <= self.w {
                xi0
            } else {
                [self.w * x[1].cos(), self.w * x[1].sin()]
            }
        } else {
            let rho = self.w * f64::from(i) / f64::from(self.rings);
            let phi = x[1] + TAU * f64::from(j) / f64::from(self.dirs);
            [rho * phi.cos(), rho * phi.sin()]
        };
        // with the CoP on the ICP (r_cp <= w) the ICP stays put, exactly
        let stays = paper && x[0] <= self.w;
        let td = if stays {
            xi0
        } else {
            [e * xi0[0] - (e - 1.0) * c[0], e * xi0[1] - (e - 1.0) * c[1]]
        };
        let in_new = norm(sub(td, land)) < self.w;
        let (mut d_hull, p) = Self::segment(td, [0.0, 0.0], land);
        if stays && p == [0.0, 0.0] {
            // the distance from the old foot's centre is r_cp itself: on
            // the foot's boundary the ICP is outside the open capsule
            d_hull = x[0];
        }
        let in_p0 = if self.capsule {
            in_new || d_hull < self.w
        } else {
            in_new
        };
        let lo = if self.t_ds > 0.0 && !in_p0 {
            // double support: CoP at the capsule point nearest the ICP
            let (d, p) = Self::segment(td, [0.0, 0.0], land);
            let q = [
                p[0] + (td[0] - p[0]) * self.w / d,
                p[1] + (td[1] - p[1]) * self.w / d,
            ];
            let eds = (self.omega0 * self.t_ds).exp();
            [q[0] + (td[0] - q[0]) * eds, q[1] + (td[1] - q[1]) * eds]
        } else {
            td
        };
        // new support frame: translate to the landing, mirror y
        let rel = [lo[0] - land[0], -(lo[1] - land[1])];
        let theta = rel[1].atan2(rel[0]).rem_euclid(TAU);
        (in_p0, [norm(rel), theta, u[0], PI - u[1]])
    }

    fn solve(&self) -> Vec<u8> {
        let n = (self.grid.m + 1).pow(4);
        let states = self.grid.states();
        let mut inputs = vec![];
        for u in self.grid.landings() {
            for i in 1..=self.rings {
                for j in 0..self.dirs {
                    inputs.push((u, i, j));
                }
            }
        }
        let mut level = vec![INF; n];
        let mut big_n = 1u8;
        loop {
            let prev = level.clone();
            let mut added = 0;
            for idx in 0..n {
                if prev[idx] != INF {
                    continue;
                }
                let ok = inputs.iter().any(|&(u, i, j)| {
                    let (p0, next) = self.step(states[idx], u, i, j);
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

fn extended(m: u32, rings: u32, directions: u32, t_ds: f64) -> Config {
    let mut c = Config::nao_paper();
    c.analysis.grid = m;
    c.analysis.cop = CopConfig { rings, directions };
    c.robot.double_support_s = t_ds;
    if t_ds > 0.0 {
        c.analysis.zero_step = ZeroStep::Capsule;
    }
    c
}

fn check(config: &Config) -> Vec<u8> {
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
    naive
}

#[test]
fn e1_cop_choices_m6_equal_naive() {
    let paper = check(&extended(6, 1, 1, 0.0));
    let e1 = check(&extended(6, 2, 4, 0.0));
    // the extension is not vacuous at this grid
    let count = |t: &[u8]| t.iter().filter(|&&l| l != INF).count();
    assert!(
        count(&e1) > count(&paper),
        "{} vs {}",
        count(&e1),
        count(&paper)
    );
}

#[test]
fn e1_odd_directions_and_three_rings_equal_naive() {
    check(&extended(5, 3, 3, 0.0));
}

#[test]
fn e2_double_support_m10_equals_naive() {
    let e2 = check(&extended(10, 1, 1, 0.05));
    // the double support changes the basin at this grid (at M = 6 it does not)
    let mut capsule = extended(10, 1, 1, 0.0);
    capsule.analysis.zero_step = ZeroStep::Capsule;
    let p = Problem::new(&capsule).unwrap();
    assert_ne!(Solve::new(&p).run().unwrap().levels(), e2.as_slice());
}

#[test]
fn e1_and_e2_together_m10_equal_naive() {
    // at M = 10 the turned touchdown ICP of the CoP choices off the ICP's
    // ray decides some lift-off ICPs (at M = 8 none: a mutation test found it)
    check(&extended(10, 2, 4, 0.05));
}
