//! feet.md F5's reference table at M = 10 from a naive Cartesian
//! implementation of F1-F3 written here from the spec alone (its own clamp
//! and strict inside test; the grid of model.md section 5 is
//! `common::NaiveGrid` with the r_cp axis from w_in), checking on the way
//! that [`FootShape`]'s nearest CoP and inside test are the spec's, and
//! for the disk that the solver's counts are the naive ones.

#![allow(clippy::unwrap_used, clippy::expect_used)]

mod common;

use common::{INF, NaiveGrid};
use omnicap_core::{Config, FootShape, Problem, Solve, level_counts};
use std::f64::consts::{PI, TAU};

/// The two feet of F5 (and the disk for the comparison row).
#[derive(Clone, Copy)]
enum Foot {
    Disk(f64),
    Sole(f64, f64),
}

impl Foot {
    fn shape(self) -> FootShape {
        match self {
            Foot::Disk(w) => FootShape::disk(w),
            Foot::Sole(l, w) => FootShape::sole(l, w),
        }
    }

    fn inner_radius(self) -> f64 {
        match self {
            Foot::Disk(w) => w,
            Foot::Sole(l, w) => l.min(w) / 2.0,
        }
    }

    /// F2: the point of the foot nearest `p`.
    fn nearest(self, p: [f64; 2]) -> [f64; 2] {
        match self {
            Foot::Disk(w) => {
                let r = p[0].hypot(p[1]);
                if r <= w {
                    p
                } else {
                    [p[0] * w / r, p[1] * w / r]
                }
            }
            Foot::Sole(l, w) => [
                p[0].max(-l / 2.0).min(l / 2.0),
                p[1].max(-w / 2.0).min(w / 2.0),
            ],
        }
    }

    /// F3: strictly inside.
    fn inside(self, p: [f64; 2]) -> bool {
        match self {
            Foot::Disk(w) => p[0].hypot(p[1]) < w,
            Foot::Sole(l, w) => p[0].abs() < l / 2.0 && p[1].abs() < w / 2.0,
        }
    }
}

struct Naive {
    foot: Foot,
    shape: FootShape,
    omega0: f64,
    v: f64,
    dt: f64,
    grid: NaiveGrid,
}

impl Naive {
    fn new(c: &Config, foot: Foot) -> Self {
        let r = &c.robot;
        let mut grid = NaiveGrid::new(c);
        grid.lo[0] = foot.inner_radius();
        Naive {
            foot,
            shape: foot.shape(),
            omega0: (r.gravity_mps2 / r.com_height_m).sqrt(),
            v: r.swing_speed_mps,
            dt: r.min_step_duration_s,
            grid,
        }
    }

    fn xy(r: f64, t: f64) -> [f64; 2] {
        [r * t.cos(), r * t.sin()]
    }

    /// f(x, u) in Cartesian form (F2) and P0 (F3, zero_step "disk"): in
    /// P0, or the next state.
    fn step(&self, x: [f64; 4], u: [f64; 2]) -> (bool, [f64; 4]) {
        let icp = Self::xy(x[0], x[1]);
        let swing = Self::xy(x[2], x[3]);
        let land = Self::xy(u[0], u[1]);
        let tau = (swing[0] - land[0]).hypot(swing[1] - land[1]) / self.v + self.dt;
        let e = (self.omega0 * tau).exp();
        let c = self.foot.nearest(icp);
        let got = self.shape.nearest_cop(icp);
        assert!(
            (got[0] - c[0]).abs() <= 1e-15 && (got[1] - c[1]).abs() <= 1e-15,
            "nearest CoP of {icp:?}: {got:?}, the spec's {c:?}"
        );
        let td = [c[0] + (icp[0] - c[0]) * e, c[1] + (icp[1] - c[1]) * e];
        // translate to the landing and mirror
        let next = [td[0] - land[0], land[1] - td[1]];
        let in_p0 = self.foot.inside(next);
        let theta = next[1].atan2(next[0]).rem_euclid(TAU);
        (in_p0, [next[0].hypot(next[1]), theta, u[0], PI - u[1]])
    }

    /// Level 0 for the balanced states (the ICP inside the support foot),
    /// then Algorithm 1 literally with a balanced corner counting 0.
    fn solve(&self) -> Vec<u8> {
        let states = self.grid.states();
        let inputs = self.grid.landings();
        let mut level: Vec<u8> = states
            .iter()
            .map(|x| {
                let icp = Self::xy(x[0], x[1]);
                let balanced = self.foot.inside(icp);
                assert_eq!(self.shape.contains(icp), balanced, "{x:?}");
                if balanced { 0 } else { INF }
            })
            .collect();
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
                    p0 || self
                        .grid
                        .surrounding(next)
                        .is_some_and(|b| b.iter().all(|&i| prev[i] < big_n))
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

/// `[balanced, |P_1|, .., |P_4|]` (|P_N| with the balanced states).
fn table(levels: &[u8]) -> [usize; 5] {
    let mut out = [0; 5];
    out[0] = levels.iter().filter(|&&l| l == 0).count();
    for (n, slot) in out.iter_mut().enumerate().skip(1) {
        *slot = levels.iter().filter(|&&l| l as usize <= n).count();
    }
    out
}

fn config() -> Config {
    let mut c = Config::nao_paper();
    c.analysis.grid = 10;
    c
}

#[test]
fn f5_disk_row_is_the_solvers() {
    let c = config();
    let naive = Naive::new(&c, Foot::Disk(0.04)).solve();
    assert_eq!(table(&naive), [0, 1609, 2842, 2978, 3004]);
    let problem = Problem::new(&c).unwrap();
    let basin = Solve::new(&problem).run().unwrap();
    let (a, b) = (
        level_counts(naive.iter().copied()),
        level_counts(basin.levels().iter().copied()),
    );
    assert_eq!(a, b, "per-level counts");
}

#[test]
fn f5_sole_rows() {
    let c = config();
    for (l, w, want) in [
        (0.10, 0.08, [1815, 4084, 4292, 4292, 4292]),
        (0.127, 0.078, [2178, 4565, 4741, 4741, 4741]),
    ] {
        let naive = Naive::new(&c, Foot::Sole(l, w)).solve();
        assert_eq!(table(&naive), want, "sole {l} x {w}");
    }
}
