//! The push sweep: from one initial posture, pushes in evenly spaced
//! directions; per direction and controller, the largest CoM velocity change
//! the controller recovers from, found by bisection.
//!
//! Bisection assumes that recovery is monotone in the push magnitude (every
//! push smaller than a recoverable one is recoverable too). That is not
//! guaranteed: a controller's choices change discontinuously with the state
//! (grid lookups, fan clipping). With `scan_step_mps > 0` every direction is
//! also scanned on a coarse grid of magnitudes, and a direction where a scan
//! push above the smallest failing scan push succeeds is reported as not
//! monotone (`scan.monotonic = false`), together with the largest
//! succeeding scan push.
//!
//! Jobs run in parallel (rayon) and each is deterministic, so the report is
//! the same for any thread count.

use std::sync::atomic::{AtomicUsize, Ordering};

use rayon::prelude::*;

use crate::controllers::StepController;
use crate::sim::{Impulse, InitialState, SimOptions, simulate};
use crate::{Result, SimError};

/// Sweep settings.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct SweepOptions {
    /// Number of push directions, evenly spaced from 0 deg (+x) counter-clockwise (default 24).
    pub directions: u32,
    /// Bisection resolution, m/s (default 0.005).
    pub tolerance_mps: f64,
    /// Upper end of the bisection bracket, m/s (default 1.5).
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
    fn validate(&self) -> Result<()> {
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
    /// Largest recoverable CoM velocity change found by bisection, m/s.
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
        let (mut lo, mut hi) = (0.0, opts.max_dv_mps);
        let top = run(hi)?;
        let saturated = top.0;
        let mut steps_at_max = if saturated { top.1 } else { 0 };
        if saturated {
            lo = hi;
        }
        while !saturated && hi - lo > opts.tolerance_mps {
            let mid = 0.5 * (lo + hi);
            let (ok, steps) = run(mid)?;
            if ok {
                lo = mid;
                steps_at_max = steps;
            } else {
                hi = mid;
            }
        }
        let scan = if opts.scan_step_mps > 0.0 {
            let n = (opts.max_dv_mps / opts.scan_step_mps).floor() as u64;
            let mut first_failure = None;
            let mut largest_success = 0.0f64;
            for i in 1..=n {
                let dv = i as f64 * opts.scan_step_mps;
                if run(dv)?.0 {
                    largest_success = dv;
                } else if first_failure.is_none() {
                    first_failure = Some(dv);
                }
            }
            Some(ScanCheck {
                first_failure_mps: first_failure,
                largest_success_mps: largest_success,
                monotonic: first_failure.is_none_or(|f| largest_success < f),
            })
        } else {
            None
        };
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
