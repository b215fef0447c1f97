//! The push sweep: from one initial posture, pushes in evenly spaced
//! directions; per direction and controller, the largest CoM velocity change
//! the controller recovers from (captured: at rest at the end of the run,
//! [`crate::sim`]'s *Success*, the same for every controller), found by a
//! coarse scan and a bisection.
//!
//! Bisection alone assumes that recovery is monotone in the push magnitude
//! (every push smaller than a recoverable one is recoverable too). That is
//! not guaranteed: a controller's choices change discontinuously with the
//! state (grid lookups, fan clipping), and a baseline may fail in a band of
//! magnitudes and recover above it. So with `scan_step_mps > 0` every
//! direction is first scanned on the grid `k scan_step_mps`, `k = 1 ..
//! floor(max_dv_mps / scan_step_mps)`; a direction where a scan push above
//! the smallest failing scan push succeeds is reported as not monotone
//! (`scan.monotonic = false`). The bisection then runs on the bracket
//! `[a, b]` from the largest succeeding scan push `a` (0 when none) to the
//! next scan push `b` above it (which failed; `max_dv_mps` when `a` is the
//! last scan point): the reported push is the top of the highest
//! recoverable band the scan found, never the bottom of a failing band
//! below it. Without a scan it bisects `[0, max_dv_mps]`. When
//! `max_dv_mps` itself is recovered the row is `saturated`.
//!
//! Every bisection halves its bracket until it is at most `tolerance_mps`
//! wide. `tolerance_mps` must be at least [`MIN_TOLERANCE_MPS`] and
//! `max_dv_mps` at most [`MAX_DV_MPS`], so a bisection takes at most
//! `ceil(log2(MAX_DV_MPS / MIN_TOLERANCE_MPS)) = 27` halvings;
//! [`MAX_BISECTION_STEPS`] caps it besides, and it stops when the midpoint
//! is no longer strictly inside the bracket (floating-point resolution).
//!
//! Jobs run in parallel (rayon) and each is deterministic, so the report is
//! the same for any thread count.

use std::sync::atomic::{AtomicUsize, Ordering};

use rayon::prelude::*;

use crate::controllers::StepController;
use crate::sim::{Impulse, InitialState, SimOptions, simulate};
use crate::{Result, SimError};

/// Smallest bisection resolution accepted, m/s.
pub const MIN_TOLERANCE_MPS: f64 = 1e-6;
/// Largest bracket end accepted, m/s (about 58 sqrt(g z0) for Table I).
pub const MAX_DV_MPS: f64 = 100.0;
/// Most halvings of one bisection (a backstop: within the bounds a
/// bisection needs at most 27).
pub const MAX_BISECTION_STEPS: u32 = 64;

/// Sweep settings.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct SweepOptions {
    /// Number of push directions, evenly spaced from 0 deg (+x) counter-clockwise (default 24).
    pub directions: u32,
    /// Bisection resolution, m/s (default 0.005; at least
    /// [`MIN_TOLERANCE_MPS`]).
    pub tolerance_mps: f64,
    /// Largest push tried, m/s (default 1.5; at most [`MAX_DV_MPS`]).
    pub max_dv_mps: f64,
    /// Step of the coarse monotonicity scan, m/s (default 0.02; 0 = no scan).
    pub scan_step_mps: f64,
    /// Simulation settings of every run.
    pub sim: SimOptions,
}

impl Default for SweepOptions {
    fn default() -> Self {
        SweepOptions {
            directions: 24,
            tolerance_mps: 0.005,
            max_dv_mps: 1.5,
            scan_step_mps: 0.02,
            sim: SimOptions {
                settle_s: 0.0,
                ..SimOptions::default()
            },
        }
    }
}

impl SweepOptions {
    /// Checks every field; errors name the field and its bounds.
    pub fn validate(&self) -> Result<()> {
        if !(1..=3600).contains(&self.directions) {
            return Err(SimError::invalid(
                "directions",
                format!("must lie in 1..=3600, got {}", self.directions),
            ));
        }
        let pos = |f: &str, v: f64| {
            if v.is_finite() && v > 0.0 {
                Ok(())
            } else {
                Err(SimError::invalid(
                    f,
                    format!("must be finite and > 0, got {v}"),
                ))
            }
        };
        pos("tolerance_mps", self.tolerance_mps)?;
        pos("max_dv_mps", self.max_dv_mps)?;
        if self.tolerance_mps < MIN_TOLERANCE_MPS {
            return Err(SimError::invalid(
                "tolerance_mps",
                format!(
                    "must be at least {MIN_TOLERANCE_MPS:e} m/s, got {:e}",
                    self.tolerance_mps
                ),
            ));
        }
        if self.max_dv_mps > MAX_DV_MPS {
            return Err(SimError::invalid(
                "max_dv_mps",
                format!(
                    "must be at most {MAX_DV_MPS} m/s, got {:e}",
                    self.max_dv_mps
                ),
            ));
        }
        if !(self.scan_step_mps.is_finite() && self.scan_step_mps >= 0.0) {
            return Err(SimError::invalid(
                "scan_step_mps",
                format!("must be finite and >= 0, got {}", self.scan_step_mps),
            ));
        }
        if self.scan_step_mps > 0.0 && self.max_dv_mps / self.scan_step_mps > 1e5 {
            return Err(SimError::invalid(
                "scan_step_mps",
                "more than 1e5 scan points",
            ));
        }
        self.sim.validate()
    }
}

/// The coarse scan of one direction.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct ScanCheck {
    /// Smallest scanned push that failed, m/s (`None`: none failed).
    pub first_failure_mps: Option<f64>,
    /// Largest scanned push that succeeded, m/s.
    pub largest_success_mps: f64,
    /// No scanned push above the first failure succeeded.
    pub monotonic: bool,
}

/// One direction of one controller.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct SweepRow {
    /// Push direction, deg from +x, counter-clockwise.
    pub direction_deg: f64,
    /// Largest recoverable CoM velocity change found by the scan and the
    /// bisection (module docs), m/s.
    pub max_dv_mps: f64,
    /// The same over sqrt(g z0).
    pub max_dv_dimensionless: f64,
    /// The bracket's upper end was recoverable (the true limit may be higher).
    pub saturated: bool,
    /// Steps taken at `max_dv_mps`.
    pub steps_at_max: usize,
    /// The coarse monotonicity scan, when run.
    pub scan: Option<ScanCheck>,
}

/// All directions of one controller.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct ControllerSweep {
    /// Controller name.
    pub controller: String,
    /// One row per direction.
    pub rows: Vec<SweepRow>,
    /// Mean of `max_dv_mps` over the directions, m/s.
    pub mean_dv_mps: f64,
    /// Smallest `max_dv_mps`, m/s.
    pub min_dv_mps: f64,
}

/// The sweep's result.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct SweepReport {
    /// The settings.
    pub options: SweepOptions,
    /// sqrt(g z0), m/s: the unit of the dimensionless values.
    pub sqrt_g_z0_mps: f64,
    /// Per controller, in the order given.
    pub controllers: Vec<ControllerSweep>,
    /// Directions (over all controllers) whose scan was not monotone.
    pub non_monotonic: usize,
    /// Simulations run.
    pub simulations: usize,
}

/// Bisection of `[lo, hi]` (`ok(lo)` assumed, `ok(hi)` false) to width
/// `tol`: the last succeeding point and the steps it took (`None`: no
/// midpoint succeeded). At most [`MAX_BISECTION_STEPS`] halvings, and none
/// once the midpoint is not strictly inside the bracket.
fn bisect(
    mut lo: f64,
    mut hi: f64,
    tol: f64,
    mut ok: impl FnMut(f64) -> Result<Option<usize>>,
) -> Result<(f64, Option<usize>)> {
    let mut steps_at_lo = None;
    for _ in 0..MAX_BISECTION_STEPS {
        if hi - lo <= tol {
            break;
        }
        let mid = 0.5 * (lo + hi);
        if mid <= lo || mid >= hi {
            break;
        }
        match ok(mid)? {
            Some(steps) => {
                lo = mid;
                steps_at_lo = Some(steps);
            }
            None => hi = mid,
        }
    }
    Ok((lo, steps_at_lo))
}

/// One direction: the coarse scan (when `scan_step_mps > 0`), then the
/// bisection of the bracket it found (module docs). `run(dv)` says whether
/// the push `dv` is recovered and in how many steps. Returns the largest
/// recovered push, whether `max_dv_mps` itself was, the steps at the
/// result, and the scan.
fn largest_recovered(
    opts: &SweepOptions,
    mut run: impl FnMut(f64) -> Result<(bool, usize)>,
) -> Result<(f64, bool, usize, Option<ScanCheck>)> {
    // the coarse scan first: it finds the highest recoverable band
    let mut bracket = (0.0, opts.max_dv_mps);
    let mut steps_at_lo = 0;
    let scan = if opts.scan_step_mps > 0.0 {
        let n = (opts.max_dv_mps / opts.scan_step_mps).floor() as u64;
        let mut first_failure = None;
        let mut largest_success = 0.0f64;
        let mut largest_k = 0;
        for i in 1..=n {
            let dv = i as f64 * opts.scan_step_mps;
            let (ok, steps) = run(dv)?;
            if ok {
                largest_success = dv;
                largest_k = i;
                steps_at_lo = steps;
            } else if first_failure.is_none() {
                first_failure = Some(dv);
            }
        }
        let next = if largest_k < n {
            (largest_k + 1) as f64 * opts.scan_step_mps
        } else {
            opts.max_dv_mps
        };
        bracket = (largest_success, next);
        Some(ScanCheck {
            first_failure_mps: first_failure,
            largest_success_mps: largest_success,
            monotonic: first_failure.is_none_or(|f| largest_success < f),
        })
    } else {
        None
    };
    let top = run(opts.max_dv_mps)?;
    if top.0 {
        return Ok((opts.max_dv_mps, true, top.1, scan));
    }
    let (lo, steps) = bisect(bracket.0, bracket.1, opts.tolerance_mps, |dv| {
        let (ok, steps) = run(dv)?;
        Ok(ok.then_some(steps))
    })?;
    Ok((lo, false, steps.unwrap_or(steps_at_lo), scan))
}

/// Runs the sweep. `progress(done, total)` is called after each job
/// (a direction of a controller), from worker threads.
///
/// Runs on the caller's rayon pool (the global one unless the caller
/// `install`s its own); the result does not depend on its size.
pub fn push_sweep(
    init: &InitialState,
    controllers: &[&dyn StepController],
    opts: &SweepOptions,
    progress: &(dyn Fn(usize, usize) + Sync),
) -> Result<SweepReport> {
    opts.validate()?;
    let Some(first) = controllers.first() else {
        return Err(SimError::invalid("controllers", "none given"));
    };
    let model = first.model();
    let sqrt_gz = (model.gravity_mps2() * model.com_height_m()).sqrt();
    let jobs: Vec<(usize, u32)> = (0..controllers.len())
        .flat_map(|c| (0..opts.directions).map(move |d| (c, d)))
        .collect();
    let total = jobs.len();
    let done = AtomicUsize::new(0);
    let sims = AtomicUsize::new(0);
    let run_job = |&(c, d): &(usize, u32)| -> Result<SweepRow> {
        let ctl = controllers[c];
        let angle = f64::from(d) * 360.0 / f64::from(opts.directions);
        let (s, co) = angle.to_radians().sin_cos();
        let run = |dv: f64| -> Result<(bool, usize)> {
            sims.fetch_add(1, Ordering::Relaxed);
            let imp = Impulse {
                time_s: 0.0,
                delta_velocity_mps: [dv * co, dv * s],
            };
            let r = simulate(ctl, init, &[imp], &opts.sim)?;
            Ok((r.captured, r.steps))
        };
        let (lo, saturated, steps_at_max, scan) = largest_recovered(opts, run)?;
        let k = done.fetch_add(1, Ordering::Relaxed) + 1;
        progress(k, total);
        Ok(SweepRow {
            direction_deg: angle,
            max_dv_mps: lo,
            max_dv_dimensionless: lo / sqrt_gz,
            saturated,
            steps_at_max,
            scan,
        })
    };
    let rows: Vec<Result<SweepRow>> = jobs.par_iter().map(run_job).collect();
    let rows = rows.into_iter().collect::<Result<Vec<_>>>()?;
    let per = opts.directions as usize;
    let out: Vec<ControllerSweep> = controllers
        .iter()
        .zip(rows.chunks(per))
        .map(|(c, rows)| {
            let mean = rows.iter().map(|r| r.max_dv_mps).sum::<f64>() / rows.len() as f64;
            let min = rows
                .iter()
                .map(|r| r.max_dv_mps)
                .fold(f64::INFINITY, f64::min);
            ControllerSweep {
                controller: c.name(),
                rows: rows.to_vec(),
                mean_dv_mps: mean,
                min_dv_mps: min,
            }
        })
        .collect();
    let non_monotonic = out
        .iter()
        .flat_map(|c| &c.rows)
        .filter(|r| r.scan.is_some_and(|s| !s.monotonic))
        .count();
    Ok(SweepReport {
        options: *opts,
        sqrt_g_z0_mps: sqrt_gz,
        controllers: out,
        non_monotonic,
        simulations: sims.load(Ordering::Relaxed),
    })
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)]
    use super::*;

    /// The bisection ends even with a resolution no float can reach
    /// (a loop `while hi - lo > tol` would never end for 1e-17), and
    /// after at most `MAX_BISECTION_STEPS` halvings.
    #[test]
    fn bisection_is_capped() {
        for tol in [0.0, 1e-300, 1e-17] {
            let mut calls = 0;
            let (lo, _) = bisect(0.0, 1.5, tol, |dv| {
                calls += 1;
                Ok((dv < 0.7).then_some(1))
            })
            .unwrap();
            assert!(calls <= MAX_BISECTION_STEPS as usize, "{tol}: {calls}");
            assert!((lo - 0.7).abs() < 1e-12, "{lo}");
        }
        // a bracket no float resolution ends: the cap stops it
        let mut calls = 0;
        bisect(0.0, 1e300, 0.0, |dv| {
            calls += 1;
            Ok((dv < 0.7).then_some(1))
        })
        .unwrap();
        assert_eq!(calls, MAX_BISECTION_STEPS as usize);
        // within the bounds the cap is never what stops it
        let mut calls = 0;
        let (lo, steps) = bisect(0.0, MAX_DV_MPS, MIN_TOLERANCE_MPS, |dv| {
            calls += 1;
            Ok((dv < 0.7).then_some(3))
        })
        .unwrap();
        assert_eq!(calls, 27);
        assert!(lo <= 0.7 && 0.7 - lo <= MIN_TOLERANCE_MPS && steps == Some(3));
    }

    /// A direction recovered in two bands, [0, 0.21] and [0.5, 0.72] m/s:
    /// the scan finds the upper band and the bisection refines its top
    /// (before, a bisection of [0, 1.5] ran first and, landing in the
    /// failing gap, converged to the lower band's top, 0.21).
    #[test]
    fn the_scan_before_the_bisection_finds_the_highest_band() {
        let recovered = |dv: f64| dv <= 0.21 || (0.5..=0.72).contains(&dv);
        let opts = SweepOptions {
            tolerance_mps: 1e-3,
            scan_step_mps: 0.05,
            ..SweepOptions::default()
        };
        let (lo, saturated, steps, scan) =
            largest_recovered(&opts, |dv| Ok((recovered(dv), 2))).unwrap();
        assert!(!saturated && steps == 2);
        assert!((0.719..=0.72).contains(&lo), "{lo}");
        let scan = scan.unwrap();
        assert!(!scan.monotonic, "{scan:?}");
        assert!((scan.largest_success_mps - 0.7).abs() < 1e-12);
        assert!((scan.first_failure_mps.unwrap() - 0.25).abs() < 1e-12);
        // without a scan: the bisection of [0, 1.5] alone (0.75 fails,
        // 0.375 fails, ...) ends on the lower band's top
        let (lo, ..) = largest_recovered(
            &SweepOptions {
                scan_step_mps: 0.0,
                ..opts
            },
            |dv| Ok((recovered(dv), 1)),
        )
        .unwrap();
        assert!((0.209..=0.21).contains(&lo), "{lo}");
        // a monotone direction gives its limit either way, and the top of
        // the bracket recovered is saturated
        let (lo, saturated, ..) = largest_recovered(&opts, |dv| Ok((dv <= 0.42, 1))).unwrap();
        assert!(!saturated && (0.419..=0.42).contains(&lo), "{lo}");
        let (lo, saturated, ..) = largest_recovered(&opts, |_| Ok((true, 1))).unwrap();
        assert!(saturated && lo == opts.max_dv_mps);
    }

    #[test]
    fn a_tolerance_below_the_bound_is_refused_with_the_bound() {
        for (opts, field, bound) in [
            (
                SweepOptions {
                    tolerance_mps: 1e-17,
                    ..SweepOptions::default()
                },
                "tolerance_mps",
                "1e-6",
            ),
            (
                SweepOptions {
                    max_dv_mps: 1e300,
                    ..SweepOptions::default()
                },
                "max_dv_mps",
                "100",
            ),
        ] {
            match opts.validate() {
                Err(SimError::InvalidOption { field: f, reason }) => {
                    assert_eq!(f, field);
                    assert!(reason.contains(bound), "{reason}");
                }
                other => panic!("{other:?}"),
            }
        }
        let ok = SweepOptions {
            tolerance_mps: MIN_TOLERANCE_MPS,
            max_dv_mps: MAX_DV_MPS,
            ..SweepOptions::default()
        };
        ok.validate().unwrap();
    }
}
