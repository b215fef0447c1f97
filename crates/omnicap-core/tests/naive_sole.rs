//! feet.md F5's reference table at M = 10 from a naive Cartesian
//! implementation of F1-F3 written here from the spec alone (its own clamp
//! and strict inside test; the grid of model.md section 5 is
//! `common::NaiveGrid` with the r_cp axis from w_in), checking on the way
//! that [`FootShape`]'s nearest CoP and inside test are the spec's, and
//! for the disk that the solver's counts are the naive ones; and E1's CoP
//! choices on the rectangle (feet.md F2) and E2's double support with the
//! CoP at the point of the soles' hull nearest the ICP (F3), each written
//! here in its own way (the ray's exit by intersecting the four edges, the
//! hull as a polygon from its eight corners).

#![allow(clippy::unwrap_used, clippy::expect_used)]

mod common;

use common::{INF, NaiveGrid};
use omnicap_core::{Config, FootShape, Problem, Solve, ZeroStep, level_counts};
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

    /// F2: b(phi), where the ray from the centre at angle `phi` leaves the
    /// foot: the nearest hit of the ray with the four edges of the sole
    /// (each edge a segment), or w along it for the disk.
    fn exit(self, phi: f64) -> [f64; 2] {
        let d = [phi.cos(), phi.sin()];
        match self {
            Foot::Disk(w) => [w * d[0], w * d[1]],
            Foot::Sole(l, w) => {
                let (hx, hy) = (l / 2.0, w / 2.0);
                let mut best = f64::INFINITY;
                // x = +-hx with |y| <= hy, y = +-hy with |x| <= hx
                for (axis, h, other) in [(0, hx, hy), (0, -hx, hy), (1, hy, hx), (1, -hy, hx)] {
                    if d[axis] == 0.0 {
                        continue;
                    }
                    let t = h / d[axis];
                    let along = t * d[1 - axis];
                    if t > 0.0 && along.abs() <= other * (1.0 + 1e-12) && t < best {
                        best = t;
                    }
                }
                [best * d[0], best * d[1]]
            }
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

/// The convex hull of `pts`, counter-clockwise (monotone chain).
fn hull_of(mut pts: Vec<[f64; 2]>) -> Vec<[f64; 2]> {
    pts.sort_by(|a, b| a.partial_cmp(b).unwrap());
    let mut hull: Vec<[f64; 2]> = Vec::new();
    for pass in 0..2 {
        let start = hull.len();
        let iter: Box<dyn Iterator<Item = &[f64; 2]>> = if pass == 0 {
            Box::new(pts.iter())
        } else {
            Box::new(pts.iter().rev())
        };
        for &q in iter {
            while hull.len() >= start + 2
                && cross(hull[hull.len() - 2], hull[hull.len() - 1], q) <= 0.0
            {
                hull.pop();
            }
            hull.push(q);
        }
        hull.pop();
    }
    hull
}

fn cross(o: [f64; 2], a: [f64; 2], b: [f64; 2]) -> f64 {
    (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])
}

/// Strictly inside the convex hull of `pts` (every edge turning left of
/// the point).
fn strictly_inside_hull(pts: Vec<[f64; 2]>, p: [f64; 2]) -> bool {
    let hull = hull_of(pts);
    (0..hull.len()).all(|i| cross(hull[i], hull[(i + 1) % hull.len()], p) > 0.0)
}

/// The point of the closed convex hull of `pts` nearest `p`: `p` when no
/// edge has it on its right, else the nearest of the edges' nearest
/// points.
fn nearest_in_hull(pts: Vec<[f64; 2]>, p: [f64; 2]) -> [f64; 2] {
    let hull = hull_of(pts);
    let n = hull.len();
    if (0..n).all(|i| cross(hull[i], hull[(i + 1) % n], p) >= 0.0) {
        return p;
    }
    let mut best = (f64::INFINITY, p);
    for i in 0..n {
        let (a, b) = (hull[i], hull[(i + 1) % n]);
        let ab = [b[0] - a[0], b[1] - a[1]];
        let t = (((p[0] - a[0]) * ab[0] + (p[1] - a[1]) * ab[1]) / (ab[0] * ab[0] + ab[1] * ab[1]))
            .clamp(0.0, 1.0);
        let q = [a[0] + t * ab[0], a[1] + t * ab[1]];
        let d = (p[0] - q[0]).hypot(p[1] - q[1]);
        if d < best.0 {
            best = (d, q);
        }
    }
    best.1
}

struct Naive {
    foot: Foot,
    capsule: bool,
    shape: FootShape,
    omega0: f64,
    v: f64,
    dt: f64,
    /// E1: R, K.
    rings: u32,
    dirs: u32,
    /// E2: omega0 T_ds, 0 without double support.
    ds_exponent: f64,
    grid: NaiveGrid,
}

impl Naive {
    fn new(c: &Config, foot: Foot) -> Self {
        let r = &c.robot;
        let mut grid = NaiveGrid::new(c);
        grid.lo[0] = foot.inner_radius();
        Naive {
            foot,
            capsule: c.analysis.zero_step == ZeroStep::Capsule,
            shape: foot.shape(),
            omega0: (r.gravity_mps2 / r.com_height_m).sqrt(),
            v: r.swing_speed_mps,
            dt: r.min_step_duration_s,
            rings: c.analysis.cop.rings,
            dirs: c.analysis.cop.directions,
            ds_exponent: (r.gravity_mps2 / r.com_height_m).sqrt() * r.double_support_s,
            grid,
        }
    }

    fn xy(r: f64, t: f64) -> [f64; 2] {
        [r * t.cos(), r * t.sin()]
    }

    /// f(x, u) with CoP choice (i, j) of E1 (F2: (R, 0) is the nearest
    /// point, the others `(i / R) b(theta_cp + 2 pi j / K)`) and, with
    /// T_ds > 0, E2's double support after a touchdown outside P0.
    fn step(&self, x: [f64; 4], u: [f64; 2], i: u32, j: u32) -> (bool, [f64; 4]) {
        let icp = Self::xy(x[0], x[1]);
        let swing = Self::xy(x[2], x[3]);
        let land = Self::xy(u[0], u[1]);
        let tau = (swing[0] - land[0]).hypot(swing[1] - land[1]) / self.v + self.dt;
        let e = (self.omega0 * tau).exp();
        let c = if i == self.rings && j == 0 {
            let c = self.foot.nearest(icp);
            let got = self.shape.nearest_cop(icp);
            assert!(
                (got[0] - c[0]).abs() <= 1e-15 && (got[1] - c[1]).abs() <= 1e-15,
                "nearest CoP of {icp:?}: {got:?}, the spec's {c:?}"
            );
            c
        } else {
            let b = self
                .foot
                .exit(x[1] + TAU * f64::from(j) / f64::from(self.dirs));
            let k = f64::from(i) / f64::from(self.rings);
            [k * b[0], k * b[1]]
        };
        let mut td = [c[0] + (icp[0] - c[0]) * e, c[1] + (icp[1] - c[1]) * e];
        // translate to the landing and mirror
        let mut next = [td[0] - land[0], land[1] - td[1]];
        let in_p0 = self.foot.inside(next) || (self.capsule && self.in_hull(td, land));
        if !in_p0 && self.ds_exponent > 0.0 {
            // E2: the CoP held at the hull point nearest the touchdown ICP
            let q = nearest_in_hull(self.corners(land), td);
            let g = self.ds_exponent.exp();
            td = [q[0] + (td[0] - q[0]) * g, q[1] + (td[1] - q[1]) * g];
            next = [td[0] - land[0], land[1] - td[1]];
        }
        let theta = next[1].atan2(next[0]).rem_euclid(TAU);
        (in_p0, [next[0].hypot(next[1]), theta, u[0], PI - u[1]])
    }

    /// F3's capsule: `p` (old support frame) strictly inside the hull of
    /// both soles, the old one at the origin and the new one at `land`.
    fn in_hull(&self, p: [f64; 2], land: [f64; 2]) -> bool {
        strictly_inside_hull(self.corners(land), p)
    }

    /// The eight corners of both soles, the old one at the origin and the
    /// new one at `land`.
    fn corners(&self, land: [f64; 2]) -> Vec<[f64; 2]> {
        let Foot::Sole(l, w) = self.foot else {
            unreachable!("the naive capsule is for soles")
        };
        let mut corners = Vec::new();
        for centre in [[0.0, 0.0], land] {
            for (sx, sy) in [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)] {
                corners.push([centre[0] + sx * l / 2.0, centre[1] + sy * w / 2.0]);
            }
        }
        corners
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
                let choices = (1..=self.rings).flat_map(|i| (0..self.dirs).map(move |j| (i, j)));
                let ok = inputs.iter().any(|u| {
                    choices.clone().any(|(i, j)| {
                        let (p0, next) = self.step(*x, *u, i, j);
                        p0 || self
                            .grid
                            .surrounding(next)
                            .is_some_and(|b| b.iter().all(|&i| prev[i] < big_n))
                    })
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

fn sole_config(m: u32, l: f64, w: f64, zero_step: ZeroStep) -> Config {
    let mut c = config();
    c.analysis.grid = m;
    c.analysis.zero_step = zero_step;
    c.robot.set_sole(l, w);
    c
}

/// The solver's sole row kind gives the naive tables entry by entry, at
/// M = 6..10, for both soles of F5 and both P0s (F3), and F5's reference
/// sizes at M = 10; its streaming path (no code cache) too.
#[test]
fn solver_equals_naive_sole_level_by_level() {
    for (l, w) in [(0.10, 0.08), (0.127, 0.078)] {
        for zero_step in [ZeroStep::Disk, ZeroStep::Capsule] {
            for m in 6..=10 {
                let c = sole_config(m, l, w, zero_step);
                let naive = Naive::new(&c, Foot::Sole(l, w)).solve();
                let problem = Problem::new(&c).unwrap();
                let basin = Solve::new(&problem).run().unwrap();
                let diff = naive
                    .iter()
                    .zip(basin.levels())
                    .filter(|(a, b)| a != b)
                    .count();
                assert_eq!(
                    diff, 0,
                    "sole {l} x {w}, {zero_step:?}, M = {m}: states differ"
                );
                // the basin's counts: balanced separately, |P_N| with them
                let t = table(&naive);
                assert_eq!(basin.balanced(), t[0] as u64);
                let sizes = basin.basin_sizes();
                for (n, &want) in t.iter().enumerate().skip(1) {
                    let want = want as u64;
                    let got = sizes.get(n - 1).copied().unwrap_or(basin.capturable());
                    assert_eq!(got, want, "{l} x {w} {zero_step:?} M = {m} |P_{n}|");
                }
                if m == 8 {
                    let streaming = Solve::new(&problem).cache_budget_bytes(0).run().unwrap();
                    assert_eq!(streaming, basin, "{l} x {w} {zero_step:?} streaming");
                }
                if m == 10 && zero_step == ZeroStep::Disk {
                    let want = if l == 0.10 {
                        [1815, 4084, 4292, 4292, 4292]
                    } else {
                        [2178, 4565, 4741, 4741, 4741]
                    };
                    assert_eq!(t, want, "F5 {l} x {w}");
                }
            }
        }
    }
}

/// E1 on a sole (feet.md F2) and E2 with a sole (F3): the solver's tables
/// equal the naive ones entry by entry at M = 6..8, for E1 (R = 2, K = 4,
/// both P0s), E2 (T_ds = 0.05 s, the capsule P0) and both together; the
/// streaming path (no code cache) too at M = 8.
#[test]
fn solver_equals_naive_sole_with_cop_choices_and_double_support() {
    let (l, w) = (0.10, 0.08);
    let cases = [
        (2, 4, 0.0, ZeroStep::Disk),
        (2, 4, 0.0, ZeroStep::Capsule),
        (1, 1, 0.05, ZeroStep::Capsule),
        (2, 4, 0.05, ZeroStep::Capsule),
    ];
    for (rings, dirs, t_ds, zero_step) in cases {
        for m in 6..=8 {
            let mut c = sole_config(m, l, w, zero_step);
            c.analysis.cop.rings = rings;
            c.analysis.cop.directions = dirs;
            c.robot.double_support_s = t_ds;
            let naive = Naive::new(&c, Foot::Sole(l, w)).solve();
            let problem = Problem::new(&c).unwrap();
            let basin = Solve::new(&problem).run().unwrap();
            let what = format!("R {rings} K {dirs} T_ds {t_ds} {zero_step:?} M = {m}");
            let diff: Vec<usize> = (0..naive.len())
                .filter(|&i| naive[i] != basin.levels()[i])
                .collect();
            assert!(
                diff.is_empty(),
                "{what}: {} states differ, e.g. {:?}",
                diff.len(),
                diff.iter()
                    .take(3)
                    .map(|&i| (problem.grid().state(i), naive[i], basin.levels()[i]))
                    .collect::<Vec<_>>()
            );
            assert!(basin.capturable() > basin.balanced(), "{what}");
            if m == 8 {
                let streaming = Solve::new(&problem).cache_budget_bytes(0).run().unwrap();
                assert_eq!(streaming, basin, "{what}: streaming");
            }
        }
    }
}

/// The choices widen the basin and double support narrows it, against the
/// sole's paper model (the naive tables, so each comparison is of the
/// spec's models): E1's |P_N| are at least the paper's at every level, and
/// some are larger; E2's |P_1| differ from the capsule P0's without it.
#[test]
fn sole_choices_and_double_support_change_the_basin() {
    let (l, w) = (0.10, 0.08);
    let base = sole_config(7, l, w, ZeroStep::Capsule);
    let paper = table(&Naive::new(&base, Foot::Sole(l, w)).solve());
    let mut e1 = base.clone();
    e1.analysis.cop.rings = 2;
    e1.analysis.cop.directions = 4;
    let e1 = table(&Naive::new(&e1, Foot::Sole(l, w)).solve());
    assert!(
        e1.iter().zip(&paper).all(|(a, b)| a >= b),
        "{e1:?} {paper:?}"
    );
    assert!(
        e1.iter().zip(&paper).any(|(a, b)| a > b),
        "{e1:?} {paper:?}"
    );
    let mut e2 = base.clone();
    e2.robot.double_support_s = 0.05;
    let e2 = table(&Naive::new(&e2, Foot::Sole(l, w)).solve());
    assert_ne!(e2, paper);
}
