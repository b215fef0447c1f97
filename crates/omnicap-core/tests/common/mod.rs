//! The grid of model.md section 5 for the naive cross-checks, written from
//! the spec alone (it shares no code with the crate beyond reading the
//! configuration's numbers): axis values, state indices and the
//! surrounding set B(p) with the on-grid tolerance.

#![allow(dead_code, clippy::unwrap_used)]

use omnicap_core::Config;
use std::f64::consts::TAU;

pub const INF: u8 = 255;

pub struct NaiveGrid {
    pub m: usize,
    pub lo: [f64; 4],
    pub hi: [f64; 4],
}

impl NaiveGrid {
    pub fn new(c: &Config) -> Self {
        let r = &c.robot;
        NaiveGrid {
            m: c.analysis.grid as usize,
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

    pub fn value(&self, axis: usize, i: usize) -> f64 {
        self.lo[axis] + (self.hi[axis] - self.lo[axis]) * i as f64 / self.m as f64
    }

    pub fn index(&self, i: [usize; 4]) -> usize {
        let s = self.m + 1;
        ((i[0] * s + i[1]) * s + i[2]) * s + i[3]
    }

    /// Per-axis indices of B(p) per model.md section 5; None outside.
    pub fn axis_indices(&self, axis: usize, v: f64) -> Option<Vec<usize>> {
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

    /// B(p) as state indices; None outside the domain.
    pub fn surrounding(&self, p: [f64; 4]) -> Option<Vec<usize>> {
        if p[0] > self.hi[0] || p[0] < self.lo[0] {
            return None;
        }
        let a = self.axis_indices(0, p[0])?;
        let b = self.axis_indices(1, p[1].rem_euclid(TAU))?;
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

    /// Every grid state `(r_cp, theta_cp, r_sw, theta_sw)`, in index order.
    pub fn states(&self) -> Vec<[f64; 4]> {
        let s = self.m + 1;
        let mut out = Vec::with_capacity(s.pow(4));
        for i in 0..s {
            for j in 0..s {
                for k in 0..s {
                    for l in 0..s {
                        out.push([
                            self.value(0, i),
                            self.value(1, j),
                            self.value(2, k),
                            self.value(3, l),
                        ]);
                    }
                }
            }
        }
        out
    }

    /// Every grid landing `(r_u, theta_u)`, in input order.
    pub fn landings(&self) -> Vec<[f64; 2]> {
        let s = self.m + 1;
        let mut out = vec![];
        for k in 0..s {
            for l in 0..s {
                out.push([self.value(2, k), self.value(3, l)]);
            }
        }
        out
    }
}
