//! Decision latency of the omnicap controller: random situations inside
//! the analysis domain and the timing of `Controller::decide` on them, the
//! one implementation behind `omnicap bench query` and `omnicap
//! compare-models`.
//!
//! Situations: the ICP at radius `[w, r_cp,max)` from the support foot in
//! any direction, the swing foot and the reference landing anywhere in the
//! landing fan (eq. 19), the support foot anywhere in `[-1, 1)^2` m,
//! alternating right and left support (mirrored), the CoM above the
//! support foot with the velocity that puts the ICP there.
//!
//! Each situation is decided `repeats` times in a row on the calling
//! thread: the first call gives the raw latency, the fastest of the repeats
//! the call's own cost with the operating system's interruptions filtered
//! out. Percentiles are nearest-rank.

use std::time::Instant;

use omnicap_control::{Controller, Side, Situation};
use omnicap_core::Problem;
use rand::{Rng, SeedableRng};

/// `n` random situations inside the domain of `problem` (see the module docs).
pub fn random_situations(problem: &Problem, n: usize, seed: u64) -> Vec<Situation> {
    let mut rng = rand::rngs::SmallRng::seed_from_u64(seed);
    let m = problem.model();
    let (r_min, r_max) = m.step_length_range_m();
    let (t_min, t_max) = m.step_angle_range_rad();
    let omega0 = m.omega0();
    (0..n)
        .map(|i| {
            let side = if i % 2 == 0 { Side::Right } else { Side::Left };
            let sgn = if side == Side::Right { 1.0 } else { -1.0 };
            let support = [rng.gen_range(-1.0..1.0), rng.gen_range(-1.0..1.0)];
            let r_cp = rng.gen_range(m.foot().inner_radius_m()..m.icp_max_m());
            let t_cp: f64 = rng.gen_range(0.0..std::f64::consts::TAU);
            let r_sw = rng.gen_range(r_min..r_max);
            let t_sw: f64 = rng.gen_range(t_min..t_max);
            let r_ref = rng.gen_range(r_min..r_max);
            let t_ref: f64 = rng.gen_range(t_min..t_max);
            Situation {
                com_world: support.into(),
                com_vel_world: [r_cp * t_cp.cos() * omega0, sgn * r_cp * t_cp.sin() * omega0]
                    .into(),
                support_side: side,
                support_world: support.into(),
                swing_world: [
                    support[0] + r_sw * t_sw.cos(),
                    support[1] + sgn * r_sw * t_sw.sin(),
                ]
                .into(),
                reference_world: [
                    support[0] + r_ref * t_ref.cos(),
                    support[1] + sgn * r_ref * t_ref.sin(),
                ]
                .into(),
            }
        })
        .collect()
}

/// Percentile `p` (0-100) of sorted data, nearest rank; NaN when empty.
pub fn percentile(sorted: &[f64], p: f64) -> f64 {
    if sorted.is_empty() {
        return f64::NAN;
    }
    let rank = ((p / 100.0) * sorted.len() as f64).ceil() as usize;
    sorted[rank.clamp(1, sorted.len()) - 1]
}

/// Latency figures of one controller, microseconds.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct LatencyStats {
    /// Situations decided.
    pub samples: usize,
    /// Calls per situation.
    pub repeats: usize,
    /// Median of the first calls, us.
    pub p50_us: f64,
    /// 99th percentile of the first calls, us.
    pub p99_us: f64,
    /// Slowest first call, us.
    pub max_us: f64,
    /// Mean of the first calls, us.
    pub mean_us: f64,
    /// Median of the fastest call per situation, us.
    pub best_p50_us: f64,
    /// 99th percentile of the fastest call per situation, us.
    pub best_p99_us: f64,
    /// Slowest fastest-call, us.
    pub best_max_us: f64,
    /// Fraction of the situations decided capturable.
    pub capturable_fraction: f64,
}

/// Times `ctl.decide` on every situation, `repeats` (>= 1) calls each,
/// after 1000 warm-up calls (see the module docs).
pub fn decision_latency(
    ctl: &Controller,
    situations: &[Situation],
    repeats: usize,
) -> LatencyStats {
    let repeats = repeats.max(1);
    let mut sink = 0u64;
    for s in situations.iter().take(1000) {
        sink += u64::from(ctl.decide(s).input_level());
    }
    std::hint::black_box(sink);
    let mut times = Vec::with_capacity(situations.len());
    let mut best_times = Vec::with_capacity(situations.len());
    let mut capturable = 0usize;
    for s in situations {
        let mut best = f64::INFINITY;
        for r in 0..repeats {
            let t = Instant::now();
            let d = std::hint::black_box(ctl.decide(std::hint::black_box(s)));
            let us = t.elapsed().as_secs_f64() * 1e6;
            if r == 0 {
                times.push(us);
                capturable += usize::from(d.is_capturable());
            }
            best = best.min(us);
        }
        best_times.push(best);
    }
    times.sort_by(f64::total_cmp);
    best_times.sort_by(f64::total_cmp);
    let n = situations.len();
    LatencyStats {
        samples: n,
        repeats,
        p50_us: percentile(&times, 50.0),
        p99_us: percentile(&times, 99.0),
        max_us: times.last().copied().unwrap_or(f64::NAN),
        mean_us: times.iter().sum::<f64>() / n as f64,
        best_p50_us: percentile(&best_times, 50.0),
        best_p99_us: percentile(&best_times, 99.0),
        best_max_us: best_times.last().copied().unwrap_or(f64::NAN),
        capturable_fraction: capturable as f64 / n.max(1) as f64,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn percentile_is_nearest_rank() {
        let v = [1.0, 2.0, 3.0, 4.0];
        assert_eq!(percentile(&v, 50.0), 2.0);
        assert_eq!(percentile(&v, 99.0), 4.0);
        assert_eq!(percentile(&v, 0.0), 1.0);
        assert!(percentile(&[], 50.0).is_nan());
    }

    #[test]
    fn situations_lie_in_the_domain_and_alternate_sides() {
        let p = Problem::new(&omnicap_core::Config::nao_paper()).unwrap_or_else(|e| panic!("{e}"));
        let m = p.model();
        let s = random_situations(&p, 200, 3);
        assert_eq!(s, random_situations(&p, 200, 3));
        for (i, x) in s.iter().enumerate() {
            assert_eq!(x.support_side == Side::Right, i % 2 == 0);
            let f = x.frame();
            let sw = f.point_to_support(x.swing_world).0;
            let u = omnicap_core::Polar::from_xy(sw[0], sw[1]);
            assert!(m.is_admissible(u), "{i}: {u:?}");
            let v = x.com_vel_world.0;
            let r = v[0].hypot(v[1]) / m.omega0();
            assert!(r >= m.foot_radius_m() - 1e-12 && r < m.icp_max_m() + 1e-12);
        }
    }
}
