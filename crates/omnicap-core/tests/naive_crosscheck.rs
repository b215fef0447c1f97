//! The solver against a naive, obviously-correct implementation of
//! model.md sections 3-6, written here from the spec alone (it shares no code
//! with the crate beyond reading the configuration's numbers).

#![allow(clippy::unwrap_used, clippy::expect_used)]

use omnicap_core::{Config, Problem, Solve, ZeroStep};
use std::f64::consts::{PI, TAU};

const INF: u8 = 255;

struct Naive {
    w: f64,
    omega0: f64,
    v: f64,
    dt: f64,
    m: usize,
    capsule: bool,
    lo: [f64; 4],
    hi: [f64; 4],
}

impl Naive {
    fn new(c: &Config) -> Self {
        let r = &c.robot;
        Naive {
            w: r.foot_radius_m,
            omega0: (r.gravity_mps2 / r.com_height_m).sqrt(),
            v: r.swing_speed_mps,
            dt: r.min_step_duration_s,
            m: c.analysis.grid as usize,
            capsule: c.analysis.zero_step == ZeroStep::Capsule,
            lo: [
                r.foot_radius_m,
                0.0,
                r.step_length_min_m,
                r.theta_f_min_deg.to_radians(),
            ],
            hi: [
                c.analysis.icp_max_m,
                TAU,
                r.step_length_max_m,
                r.theta_f_max_deg.to_radians(),
            ],
        }
    }

    fn value(&self, axis: usize, i: usize) -> f64 {
        self.lo[axis] + (self.hi[axis] - self.lo[axis]) * i as f64 / self.m as f64
    }

    fn index(&self, i: [usize; 4]) -> usize {
        let s = self.m + 1;
        ((i[0] * s + i[1]) * s + i[2]) * s + i[3]
    }

    /// Per-axis indices of B(p) per model.md section 5; None outside.
    fn axis_indices(&self, axis: usize, v: f64) -> Option<Vec<usize>> {
        let h = (self.hi[axis] - self.lo[axis]) / self.m as f64;
        let q = (v - self.lo[axis]) / h;
        let tol = 1e-6;
        if q < -tol || q > self.m as f64 + tol {
            return None;
        }
        if (q - q.round()).abs() <= tol {
            Some(vec![(q.round().max(0.0) as usize).min(self.m)])
        } else {
            let f = q.floor() as usize;
            Some(vec![f, f + 1])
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

    fn surrounding(&self, p: [f64; 4]) -> Option<Vec<usize>> {
        if p[0] > self.hi[0] || p[0] < self.lo[0] {
            return None;
        }
        let theta = p[1].rem_euclid(TAU);
        let a = self.axis_indices(0, p[0])?;
        let b = self.axis_indices(1, theta)?;
        let c = self.axis_indices(2, p[2])?;
        let d = self.axis_indices(3, p[3])?;
        let mut out = vec![];
        for &i in &a {
            for &j in &b {
                for &k in &c {
                    for &l in &d {
                        out.push(self.index([i, j, k, l]));
                    }
                }
            }
        }
        Some(out)
    }

    /// Algorithm 1, literally: every level re-evaluates every pair.
    fn solve(&self) -> Vec<u8> {
        let s = self.m + 1;
        let n = s.pow(4);
        let mut level = vec![INF; n];
        let mut states = Vec::with_capacity(n);
        for i in 0..s {
            for j in 0..s {
                for k in 0..s {
                    for l in 0..s {
                        states.push([
                            self.value(0, i),
                            self.value(1, j),
                            self.value(2, k),
                            self.value(3, l),
                        ]);
                    }
                }
            }
        }
        let mut inputs = vec![];
        for k in 0..s {
            for l in 0..s {
                inputs.push([self.value(2, k), self.value(3, l)]);
            }
        }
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
