//! `omnicap query`: one controller decision for a world-frame situation.

use std::path::PathBuf;

use anyhow::Result;
use clap::Args;
use omnicap_control::{Controller, ControllerOptions, Decision, Lookup, Outcome, Side, Situation};
use omnicap_io::Database;
use serde_json::json;

use crate::robot::RobotArgs;

/// Parses `X,Y` into a point.
pub fn parse_xy(s: &str) -> Result<[f64; 2], String> {
    let parts: Vec<&str> = s.split(',').map(str::trim).collect();
    let [x, y] = parts.as_slice() else {
        return Err(format!(
            "expected X,Y (two numbers separated by a comma), got {s:?}"
        ));
    };
    let num = |t: &str| t.parse::<f64>().map_err(|e| format!("{t:?}: {e}"));
    let p = [num(x)?, num(y)?];
    if p.iter().all(|v| v.is_finite()) {
        Ok(p)
    } else {
        Err(format!("coordinates must be finite, got {s:?}"))
    }
}

/// Which database to use: `--db FILE`, or the robot options (cached).
#[derive(Debug, Clone, Args)]
pub struct DbArgs {
    /// Database file from `omnicap compute` (default: the robot below,
    /// computed once and cached).
    #[arg(long, value_name = "FILE")]
    pub db: Option<PathBuf>,
    #[command(flatten)]
    pub robot: RobotArgs,
}

impl DbArgs {
    /// Loads or computes the database.
    pub fn database(&self, quiet: bool) -> Result<Database> {
        match &self.db {
            Some(path) => {
                let given = self.robot.given_flags();
                anyhow::ensure!(
                    given.is_empty(),
                    "--db cannot be combined with {}: the database holds its own configuration",
                    given.join(", ")
                );
                crate::load_database(path)
            }
            None => crate::solve::cached_database_noted(&self.robot.config()?, quiet),
        }
    }
}

/// The controller's inputs on the command line.
#[derive(Debug, Clone, Args)]
pub struct SituationArgs {
    /// CoM position X,Y in world coordinates [m].
    #[arg(long, value_name = "X,Y", value_parser = parse_xy, allow_hyphen_values = true)]
    pub com: [f64; 2],
    /// CoM velocity VX,VY [m/s].
    #[arg(long, value_name = "VX,VY", value_parser = parse_xy, allow_hyphen_values = true)]
    pub com_vel: [f64; 2],
    /// Support foot.
    #[arg(long, value_parser = clap::builder::PossibleValuesParser::new(["right", "left"]))]
    pub support: String,
    /// Support foot centre X,Y [m].
    #[arg(long, value_name = "X,Y", value_parser = parse_xy, allow_hyphen_values = true)]
    pub support_pos: [f64; 2],
    /// Swing foot position X,Y [m].
    #[arg(long, value_name = "X,Y", value_parser = parse_xy, allow_hyphen_values = true)]
    pub swing: [f64; 2],
    /// The footstep planner's reference landing position X,Y [m].
    #[arg(long, value_name = "X,Y", value_parser = parse_xy, allow_hyphen_values = true)]
    pub reference: [f64; 2],
}

impl SituationArgs {
    /// The situation.
    pub fn situation(&self) -> Result<Situation> {
        let support_side: Side = self.support.parse().map_err(anyhow::Error::msg)?;
        Ok(Situation {
            com_world: self.com.into(),
            com_vel_world: self.com_vel.into(),
            support_side,
            support_world: self.support_pos.into(),
            swing_world: self.swing.into(),
            reference_world: self.reference.into(),
        })
    }
}

/// `omnicap query` arguments.
#[derive(Debug, Clone, Args)]
pub struct QueryArgs {
    #[command(flatten)]
    pub db: DbArgs,
    #[command(flatten)]
    pub situation: SituationArgs,
    #[command(flatten)]
    pub omnicap: ControllerArgs,
    /// Print one JSON object on stdout.
    #[arg(long)]
    pub json: bool,
}

/// The omnicap controller's options, as every command that builds one
/// takes them: the defaults are [`ControllerOptions::default`]'s, `--lookup`
/// is read by [`Lookup`]'s `FromStr`, and [`ControllerOptions::validate`]
/// (called by `Controller::new`) is the one range check.
#[derive(Debug, Clone, Args)]
pub struct ControllerArgs {
    /// omnicap state lookup: `exact` (the true state) or `nearest-grid` (the
    /// paper's nearest grid state, eq. 28; for reproducing the paper only:
    /// on the paper's own Fig. 6 push the simulator with `nearest-grid`
    /// falls after 7 steps where `exact` recovers in 2).
    #[arg(long, default_value_t = ControllerOptions::default().lookup)]
    pub lookup: Lookup,
    /// omnicap candidate landings: the input grid refined this many times
    /// per axis (1 = the grid itself).
    #[arg(long, default_value_t = ControllerOptions::default().refine)]
    pub refine: u32,
}

impl ControllerArgs {
    /// The options (unchecked: the controller validates them).
    pub fn options(&self) -> ControllerOptions {
        ControllerOptions {
            lookup: self.lookup,
            refine: self.refine,
        }
    }
}

/// The JSON report of a decision (shared with other commands).
pub fn decision_json(ctl: &Controller, d: &Decision, region: Option<&[u8]>) -> serde_json::Value {
    let regions = region.map(|r| {
        let counts = omnicap_core::level_counts(r.iter().copied());
        let per_level: serde_json::Map<String, serde_json::Value> = (1..=254usize)
            .filter(|&n| counts[n] > 0)
            .map(|n| (n.to_string(), json!(counts[n])))
            .collect();
        json!(per_level)
    });
    json!({
        "outcome": d.outcome.kind(),
        "capturable": d.is_capturable(),
        "steps": d.steps(),
        "landing": d.landing_world(),
        "landing_support_polar": d.landing_support().map(|u| [u.r, u.theta]),
        "step_duration_s": d.step_duration_s(),
        "cop": d.cop_world(),
        "cop_choice": d.landing().map(|l| l.cop_choice),
        "double_support_s": d.double_support_s(),
        "icp": d.icp_world,
        "state": {
            "r_cp_m": d.state.icp.r, "theta_cp_rad": d.state.icp.theta,
            "r_sw_m": d.state.swing.r, "theta_sw_rad": d.state.swing.theta,
        },
        "input_level": d.input_level(),
        "lookup": ctl.options().lookup.as_str(),
        "refine": ctl.options().refine,
        "candidates": ctl.candidates().len(),
        "regions": regions,
    })
}

pub fn run(w: &mut dyn std::io::Write, args: &QueryArgs) -> Result<()> {
    let db = args.db.database(args.json)?;
    let ctl = Controller::new(db.problem()?, db.levels().to_vec(), args.omnicap.options())?;
    let situation = args.situation.situation()?;
    let mut region = vec![omnicap_core::UNCAPTURABLE; ctl.candidates().len()];
    let d = ctl.decide_with_region(&situation, &mut region);
    // balanced and invalid input evaluate no region: "regions": null
    let report = decision_json(&ctl, &d, d.evaluates_region().then_some(region.as_slice()));
    if args.json {
        return crate::print_json(w, &report);
    }
    // decide always reports the world ICP
    let icp_world = d.icp_world.unwrap_or([f64::NAN; 2]);
    outln!(
        w,
        "ICP ({:.4}, {:.4}) m; support frame: r_cp {:.4} m, theta_cp {:.1} deg, swing ({:.4} m, {:.1} deg)",
        icp_world[0],
        icp_world[1],
        d.state.icp.r,
        d.state.icp.theta.to_degrees(),
        d.state.swing.r,
        d.state.swing.theta.to_degrees()
    );
    let nan2 = [f64::NAN; 2];
    match d.outcome {
        Outcome::Balanced => {
            outln!(
                w,
                "balanced: the ICP is inside the support foot, no step needed (N = 0)"
            )
        }
        Outcome::InvalidInput { .. } => outln!(w, "invalid input"),
        Outcome::Step { landing, .. }
        | Outcome::NotCapturable {
            best_effort: landing,
        } => {
            let land = landing.world.unwrap_or(nan2);
            let tau = landing.step_duration_s;
            if let Outcome::Step { steps, .. } = d.outcome {
                outln!(
                    w,
                    "capturable in N = {steps} steps: land the swing foot at ({:.4}, {:.4}) m, step duration {tau:.3} s",
                    land[0],
                    land[1]
                );
            } else {
                outln!(
                    w,
                    "NOT capturable; best effort: land at ({:.4}, {:.4}) m, step duration {tau:.3} s",
                    land[0],
                    land[1]
                );
            }
            let cop = landing.cop_world.unwrap_or(nan2);
            outln!(
                w,
                "hold the CoP at ({:.4}, {:.4}) m during the step (choice {}){}",
                cop[0],
                cop[1],
                landing.cop_choice,
                if landing.double_support_s > 0.0 {
                    format!(
                        "; after touchdown keep both feet down {:.3} s",
                        landing.double_support_s
                    )
                } else {
                    String::new()
                }
            );
            if let Some(r) = report["regions"].as_object() {
                let mut txt: Vec<String> =
                    r.iter().map(|(n, c)| format!("{n}-step: {c}")).collect();
                if txt.is_empty() {
                    txt.push("none (no candidate landing is in a capture region)".into());
                }
                outln!(
                    w,
                    "capture regions ({} candidates): {}",
                    ctl.candidates().len(),
                    txt.join(", ")
                );
            }
        }
    }
    Ok(())
}
