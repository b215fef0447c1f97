//! Prediction check: over random capturable initial states, the number of
//! steps the controller predicted against the number the simulation took.
//!
//! States are drawn uniformly over the analysis domain in the support frame
//! of a right foot at the origin (r_cp in [w, r_cp,max], theta_cp in
//! [0, 2 pi), swing foot in the landing fan), with the CoM above the support
//! foot and the velocity that puts the ICP there. A state counts when the
//! controller predicts a finite number of steps. The footstep planner's
//! reference is the swing foot's initial position (and the support foot's own
//! position for the steps of that foot). Each state is then simulated with
//! no disturbance, and counts as captured only at rest ([`crate::sim`],
//! *Success*).

use std::collections::BTreeMap;

use rand::{Rng, SeedableRng};
use rayon::prelude::*;

use crate::controllers::StepController;
use crate::sim::{Failure, InitialState, SimOptions, simulate};
use crate::{Result, SimError};

/// Check settings.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct CheckOptions {
    /// Capturable states to simulate (default 2000).
    pub samples: usize,
    /// Seed of the random states.
    pub seed: u64,
    /// Simulation settings.
    pub sim: SimOptions,
    /// Mismatches to list as examples (default 10).
    pub examples: usize,
}

impl Default for CheckOptions {
    fn default() -> Self {
        CheckOptions {
            samples: 2000,
            seed: 1,
            sim: SimOptions {
                settle_s: 0.0,
                ..SimOptions::default()
            },
            examples: 10,
        }
    }
}

/// Counts of one predicted step number (or of all).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, serde::Serialize)]
pub struct Tally {
    /// States.
    pub states: usize,
    /// Captured in exactly the predicted number of steps.
    pub agree: usize,
    /// Captured in fewer steps than predicted.
    pub fewer: usize,
    /// Captured, but in more steps than predicted.
    pub more: usize,
    /// Not captured: the ICP left (fell).
    pub fell: usize,
    /// Not captured within `max_steps` steps.
    pub too_many_steps: usize,
    /// Not captured for another reason (fan, time, not at rest at the end).
    pub other_failure: usize,
}

impl Tally {
    fn add(&mut self, predicted: u8, steps: usize, failure: Option<Failure>) {
        self.states += 1;
        match failure {
            None if steps == usize::from(predicted) => self.agree += 1,
            None if steps < usize::from(predicted) => self.fewer += 1,
            None => self.more += 1,
            Some(Failure::Fell) => self.fell += 1,
            Some(Failure::TooManySteps) => self.too_many_steps += 1,
            Some(_) => self.other_failure += 1,
        }
    }
}

/// A state where prediction and simulation disagreed.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Mismatch {
    /// Index of the state.
    pub index: usize,
    /// `(r_cp, theta_cp, r_sw, theta_sw)`, m and rad.
    pub state: [f64; 4],
    /// Predicted steps.
    pub predicted: u8,
    /// Steps taken.
    pub steps: usize,
    /// Why it failed, when it did.
    pub failure: Option<Failure>,
}

/// The check's result.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct CheckReport {
    /// Controller name.
    pub controller: String,
    /// The settings.
    pub options: CheckOptions,
    /// States drawn to find `samples` capturable ones.
    pub drawn: usize,
    /// Drawn states the controller found not capturable (skipped).
    pub not_capturable: usize,
    /// All states.
    pub total: Tally,
    /// `total.agree / total.states`.
    pub agreement: f64,
    /// Per predicted number of steps.
    pub by_predicted: BTreeMap<u8, Tally>,
    /// The first mismatches.
    pub examples: Vec<Mismatch>,
}

/// Runs the check. The simulations run on the caller's rayon pool (the
/// global one unless the caller `install`s its own); the result does not
/// depend on its size.
pub fn prediction_check(ctl: &dyn StepController, opts: &CheckOptions) -> Result<CheckReport> {
    opts.sim.validate()?;
    if opts.samples == 0 || opts.samples > 10_000_000 {
        return Err(SimError::invalid(
            "samples",
            format!("must lie in 1..=10000000, got {}", opts.samples),
        ));
    }
    let model = ctl.model();
    // r_cp from the grid's axis start, the foot's inner radius
    let w = model.foot().inner_radius_m();
    let (rf_min, rf_max) = model.step_length_range_m();
    let (tf_min, tf_max) = model.step_angle_range_rad();
    let omega0 = model.omega0();
    let mut rng = rand::rngs::SmallRng::seed_from_u64(opts.seed);
    let mut states = Vec::with_capacity(opts.samples);
    let (mut drawn, mut not_capturable) = (0usize, 0usize);
    while states.len() < opts.samples {
        if drawn >= 1000 * opts.samples {
            return Err(SimError::invalid(
                "samples",
                format!("only {} capturable states in {drawn} draws", states.len()),
            ));
        }
        drawn += 1;
        let x = [
            rng.gen_range(w..=model.icp_max_m()),
            rng.gen_range(0.0..std::f64::consts::TAU),
            rng.gen_range(rf_min..=rf_max),
            rng.gen_range(tf_min..=tf_max),
        ];
        let icp = [x[0] * x[1].cos(), x[0] * x[1].sin()];
        let swing = [x[2] * x[3].cos(), x[2] * x[3].sin()];
        let init = InitialState {
            com_world: [0.0, 0.0],
            com_vel_world: [icp[0] * omega0, icp[1] * omega0],
            support_side: omnicap_control::Side::Right,
            support_world: [0.0, 0.0],
            swing_world: swing,
            nominal_left: swing,
            nominal_right: [0.0, 0.0],
        };
        let situation = omnicap_control::Situation {
            com_world: init.com_world.into(),
            com_vel_world: init.com_vel_world.into(),
            support_side: init.support_side,
            support_world: init.support_world.into(),
            swing_world: swing.into(),
            reference_world: swing.into(),
        };
        let plan = ctl.plan(&situation);
        match (plan.landing_world, plan.predicted_steps) {
            (Some(_), Some(n)) if n >= 1 => states.push((x, init, n)),
            _ => not_capturable += 1,
        }
    }
    let run = |&(x, init, n): &([f64; 4], InitialState, u8)| -> Result<(usize, Option<Failure>, [f64; 4], u8)> {
        let r = simulate(ctl, &init, &[], &opts.sim)?;
        Ok((r.steps, r.failure, x, n))
    };
    let results: Vec<Result<_>> = states.par_iter().map(run).collect();
    let mut total = Tally::default();
    let mut by_predicted: BTreeMap<u8, Tally> = BTreeMap::new();
    let mut examples = Vec::new();
    for (index, r) in results.into_iter().enumerate() {
        let (steps, failure, state, predicted) = r?;
        total.add(predicted, steps, failure);
        by_predicted
            .entry(predicted)
            .or_default()
            .add(predicted, steps, failure);
        let agree = failure.is_none() && steps == usize::from(predicted);
        if !agree && examples.len() < opts.examples {
            examples.push(Mismatch {
                index,
                state,
                predicted,
                steps,
                failure,
            });
        }
    }
    Ok(CheckReport {
        controller: ctl.name(),
        options: *opts,
        drawn,
        not_capturable,
        agreement: total.agree as f64 / total.states.max(1) as f64,
        total,
        by_predicted,
        examples,
    })
}
