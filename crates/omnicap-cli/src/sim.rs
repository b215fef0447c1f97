//! `omnicap simulate`, `omnicap sweep` and `omnicap predict-check`: the
//! push-recovery simulator of omnicap-sim from the command line.

use std::io::Write;
use std::path::{Path, PathBuf};

use anyhow::{Context, Result};
use clap::Args;
use omnicap_control::{Controller, ControllerOptions, Lookup};
use omnicap_io::Database;
use omnicap_sim::{
    CheckOptions, ConventionalStepper, OmnicapStepper, OneStepStepper, Scenario, StepController,
    SweepOptions, plot, prediction_check, push_sweep, simulate,
};
use serde_json::json;

use crate::query::{ControllerArgs, DbArgs};

use omnicap_sim::report::{PAPER_EXCHANGES_S, PAPER_STEP_DURATIONS_S};

/// `omnicap simulate` arguments.
#[derive(Debug, Clone, Args)]
pub struct SimulateArgs {
    /// Built-in scenario (fig6, fig6-mirrored) or a scenario TOML file
    /// (see crates/omnicap-sim/src/scenario.rs and scenarios/).
    #[arg(long, default_value = "fig6", value_name = "NAME|FILE")]
    pub scenario: String,
    #[command(flatten)]
    pub db: DbArgs,
    /// The controller in the loop.
    #[arg(long, default_value = "omnicap", value_parser = clap::builder::PossibleValuesParser::new(["omnicap", "conventional", "one-step"]))]
    pub controller: String,
    #[command(flatten)]
    pub omnicap: ControllerArgs,
    /// Assumed step time of the conventional stepper [s].
    #[arg(long, default_value_t = 0.32)]
    pub tau_s: f64,
    /// Write the foot-trajectory and top-view figures (SVG and PNG) here.
    #[arg(long, value_name = "DIR")]
    pub plot: Option<PathBuf>,
    /// Print one JSON object on stdout.
    #[arg(long)]
    pub json: bool,
}

/// The push sweep's flags, shared by `sweep` and `compare-models`.
#[derive(Debug, Clone, Args)]
pub struct SweepFlags {
    /// Number of push directions (every 360/N degrees from +x).
    #[arg(long, default_value_t = SweepOptions::default().directions)]
    pub directions: u32,
    /// Bisection resolution [m/s].
    #[arg(long, default_value_t = SweepOptions::default().tolerance_mps)]
    pub tolerance: f64,
    /// Upper end of the bisection bracket [m/s].
    #[arg(long, default_value_t = SweepOptions::default().max_dv_mps)]
    pub max_dv: f64,
    /// Step of the coarse monotonicity scan [m/s] (0: no scan).
    #[arg(long, default_value_t = SweepOptions::default().scan_step_mps)]
    pub scan_step: f64,
}

impl SweepFlags {
    /// The sweep options these flags give (the rest at their defaults),
    /// checked: an error names the flag and its bound (e.g. `--tolerance`
    /// at least `omnicap_sim::sweep::MIN_TOLERANCE_MPS`).
    pub fn options(&self) -> Result<SweepOptions> {
        let o = SweepOptions {
            directions: self.directions,
            tolerance_mps: self.tolerance,
            max_dv_mps: self.max_dv,
            scan_step_mps: self.scan_step,
            ..SweepOptions::default()
        };
        match o.validate() {
            Ok(()) => Ok(o),
            Err(omnicap_sim::SimError::InvalidOption { field, reason }) => {
                let flag = match field.as_str() {
                    "directions" => "--directions",
                    "tolerance_mps" => "--tolerance",
                    "max_dv_mps" => "--max-dv",
                    "scan_step_mps" => "--scan-step",
                    other => other,
                };
                anyhow::bail!("{flag}: {reason}")
            }
            Err(e) => Err(e.into()),
        }
    }
}

/// `omnicap sweep` arguments.
#[derive(Debug, Clone, Args)]
pub struct SweepArgs {
    #[command(flatten)]
    pub db: DbArgs,
    #[command(flatten)]
    pub sweep: SweepFlags,
    /// Assumed step time of the conventional stepper [s].
    #[arg(long, default_value_t = 0.32)]
    pub tau_s: f64,
    /// omnicap candidate refinement per axis (both lookups run).
    #[arg(long, default_value_t = ControllerOptions::default().refine)]
    pub refine: u32,
    /// Worker threads (default: all cores). The result does not depend on it.
    #[arg(long)]
    pub threads: Option<usize>,
    /// Write the polar plot (SVG and PNG) here.
    #[arg(long, value_name = "DIR")]
    pub plot: Option<PathBuf>,
    /// Print one JSON object on stdout.
    #[arg(long)]
    pub json: bool,
}

/// `omnicap predict-check` arguments.
#[derive(Debug, Clone, Args)]
pub struct CheckArgs {
    #[command(flatten)]
    pub db: DbArgs,
    #[command(flatten)]
    pub omnicap: ControllerArgs,
    /// Number of capturable random states.
    #[arg(long, default_value_t = CheckOptions::default().samples)]
    pub samples: usize,
    /// Seed of the random states.
    #[arg(long, default_value_t = CheckOptions::default().seed)]
    pub seed: u64,
    /// Worker threads (default: all cores). The result does not depend on it.
    #[arg(long)]
    pub threads: Option<usize>,
    /// Print one JSON object on stdout.
    #[arg(long)]
    pub json: bool,
}

/// The omnicap controller on a database. The simulator counts capture with
/// the database's own P0 (the capsule: at rest in double support) and runs
/// its double support and CoP choices (omnicap-sim, model.md section 10, E4).
fn omnicap(db: &Database, options: ControllerOptions) -> Result<OmnicapStepper> {
    Ok(OmnicapStepper::new(Controller::new(
        db.problem()?,
        db.levels().to_vec(),
        options,
    )?))
}

fn load_scenario(spec: &str) -> Result<Scenario> {
    if let Some(s) = Scenario::builtin(spec) {
        return Ok(s);
    }
    let path = Path::new(spec);
    anyhow::ensure!(
        path.exists(),
        "no built-in scenario {spec:?} (built in: {}) and no such file",
        omnicap_sim::BUILTIN_SCENARIOS.join(", ")
    );
    // regular files only, at most 1 MiB: a FIFO would block, /dev/zero never end
    let text = omnicap_io::read_text_file(path, omnicap_io::MAX_TEXT_FILE_BYTES)?;
    Scenario::from_toml(&text).with_context(|| format!("in {}", path.display()))
}

fn write_figure(dir: &Path, stem: &str, fig: &plot::Rendered) -> Result<Vec<PathBuf>> {
    crate::create_out_dir("--plot", dir)?;
    let svg = dir.join(format!("{stem}.svg"));
    let png = dir.join(format!("{stem}.png"));
    omnicap_io::write_atomic(&svg, fig.svg.as_bytes())?;
    omnicap_io::write_atomic(&png, &fig.png)?;
    Ok(vec![svg, png])
}

fn fmt_points(p: &[[f64; 2]]) -> String {
    if p.is_empty() {
        return "none".into();
    }
    p.iter()
        .map(|q| format!("({:.4}, {:.4})", q[0], q[1]))
        .collect::<Vec<_>>()
        .join(", ")
}

fn fmt_times(t: &[f64]) -> String {
    if t.is_empty() {
        return "none".into();
    }
    t.iter()
        .map(|v| format!("{v:.3}"))
        .collect::<Vec<_>>()
        .join(", ")
}

/// `omnicap simulate`.
pub fn run_simulate(w: &mut dyn Write, args: &SimulateArgs) -> Result<()> {
    let mut scenario = load_scenario(&args.scenario)?;
    scenario.sim.record = true;
    let db = args.db.database(args.json)?;
    let problem = db.problem()?;
    let model = problem.model().clone();
    let ctl: Box<dyn StepController> = match args.controller.as_str() {
        "conventional" => Box::new(ConventionalStepper::new(model.clone(), args.tau_s)?),
        "one-step" => Box::new(OneStepStepper::new(model.clone())),
        _ => Box::new(omnicap(&db, args.omnicap.options())?),
    };
    let warnings = scenario.initial.check(&model)?;
    let r = simulate(
        ctl.as_ref(),
        &scenario.initial,
        &scenario.impulses,
        &scenario.sim,
    )?;
    let mut plots = Vec::new();
    if let Some(dir) = &args.plot {
        let title = format!("{}: {}", scenario.name, r.controller);
        let feet = plot::feet(&r, &format!("Foot trajectories, {title}"))?;
        plots.extend(write_figure(
            dir,
            &format!("{}-feet", scenario.name),
            &feet,
        )?);
        let top = plot::top_view(
            &r,
            &scenario.initial,
            model.foot().outer_radius_m(),
            &format!("Top view, {title}"),
        )?;
        plots.extend(write_figure(dir, &format!("{}-top", scenario.name), &top)?);
    }
    if args.json {
        let mut report = omnicap_sim::RunReport::new(&scenario, problem.grid().m(), &r, &warnings);
        report.plots = Some(plots.iter().map(|p| p.display().to_string()).collect());
        return crate::print_json(w, &serde_json::to_value(&report)?);
    }
    crate::print_warnings(&warnings);
    outln!(
        w,
        "{} ({}), controller {}, M = {}",
        scenario.name,
        scenario.description,
        r.controller,
        problem.grid().m()
    );
    for imp in &scenario.impulses {
        outln!(
            w,
            "  push at {:.3} s: dv = ({:.4}, {:.4}) m/s",
            imp.time_s,
            imp.delta_velocity_mps[0],
            imp.delta_velocity_mps[1]
        );
    }
    match r.predicted_steps {
        Some(n) => outln!(w, "  predicted at the push: {n} steps"),
        None => outln!(w, "  predicted at the push: (no prediction)"),
    }
    outln!(
        w,
        "  {}: {} steps, support exchanges at: {} (s), step durations: {} (s)",
        if r.captured {
            "captured".to_string()
        } else {
            match r.failure {
                Some(f) => format!("NOT captured ({f})"),
                None => "NOT captured".to_string(),
            }
        },
        r.steps,
        fmt_times(&r.support_exchanges_s),
        fmt_times(&r.step_durations_s)
    );
    outln!(
        w,
        "  at rest at the end: {} (CoM speed {:.4} m/s at {:.3} s; at rest: slower than {:.4} m/s over the last {} s, the ICP in P0)",
        if r.at_rest { "yes" } else { "no" },
        r.final_com_speed_mps,
        r.end_time_s,
        omnicap_sim::sim::REST_SPEED_FRACTION
            * (model.gravity_mps2() * model.com_height_m()).sqrt(),
        omnicap_sim::sim::REST_WINDOW_S
    );
    outln!(w, "  landings: {}", fmt_points(&r.landings));
    if r.replans > 0 {
        outln!(w, "  re-plans after unforeseen disturbances: {}", r.replans);
    }
    if scenario.name == "fig6" {
        outln!(
            w,
            "  paper (Choreonoid): exchanges at [{}] s, step durations [{}] s",
            fmt_times(&PAPER_EXCHANGES_S),
            fmt_times(&PAPER_STEP_DURATIONS_S)
        );
    }
    if r.trace_every > 1 && !plots.is_empty() {
        outln!(
            w,
            "  the plots show every {}-th control instant (the recorded trace is capped at {} samples)",
            r.trace_every,
            omnicap_sim::sim::MAX_TRACE_SAMPLES
        );
    }
    for p in &plots {
        outln!(w, "  wrote {}", p.display());
    }
    Ok(())
}

/// `omnicap sweep`.
pub fn run_sweep(w: &mut dyn Write, args: &SweepArgs) -> Result<()> {
    // the plot directory is checked before the sweep, not after it
    if let Some(dir) = &args.plot {
        crate::create_out_dir("--plot", dir)?;
    }
    let opts = args.sweep.options()?;
    let db = args.db.database(args.json)?;
    let problem = db.problem()?;
    let model = problem.model().clone();
    let with = |lookup| ControllerOptions {
        lookup,
        refine: args.refine,
    };
    let exact = omnicap(&db, with(Lookup::Exact))?;
    let grid = omnicap(&db, with(Lookup::NearestGrid))?;
    let conv = ConventionalStepper::new(model.clone(), args.tau_s)?;
    let one = OneStepStepper::new(model);
    let controllers: [&dyn StepController; 4] = [&exact, &grid, &conv, &one];
    let total = controllers.len() as u64 * u64::from(opts.directions);
    let bar =
        omnicap_progress::Progress::new(args.json, total, "sweep", "directions x controllers");
    let start = std::time::Instant::now();
    let initial = omnicap_sim::InitialState::fig6();
    let rep = push_sweep(&initial, &controllers, &opts, &|done, _| {
        bar.set_position(done as u64)
    })?;
    bar.finish();
    let seconds = start.elapsed().as_secs_f64();
    tracing::info!(seconds, simulations = rep.simulations, "sweep done");
    let mut plots = Vec::new();
    if let Some(dir) = &args.plot {
        let fig = plot::sweep_polar(
            &rep,
            &format!(
                "Largest recoverable push from the Fig. 6 posture (M = {})",
                problem.grid().m()
            ),
        )?;
        plots.extend(write_figure(dir, "sweep-polar", &fig)?);
    }
    if args.json {
        return crate::print_json(
            w,
            &json!({
                "grid": problem.grid().m(),
                "initial": initial,
                "report": rep,
                "plots": plots,
            }),
        );
    }
    outln!(
        w,
        "push sweep from the Fig. 6 posture, M = {}: largest recoverable CoM velocity change [m/s] (dv / sqrt(g z0)); recovered = at rest at the end (ICP in P0, CoM slower than 0.05 sqrt(g z0) over the last 0.5 s)",
        problem.grid().m()
    );
    out!(w, "{:>7}", "dir");
    for c in &rep.controllers {
        out!(w, " {:>24}", c.controller);
    }
    outln!(w);
    for d in 0..opts.directions as usize {
        let deg = rep
            .controllers
            .first()
            .map_or(0.0, |c| c.rows[d].direction_deg);
        out!(w, "{deg:>6.0}°");
        for c in &rep.controllers {
            let r = &c.rows[d];
            let flag = match r.scan {
                Some(s) if !s.monotonic => "*",
                _ => " ",
            };
            out!(
                w,
                " {:>15.3} ({:.3}){flag}",
                r.max_dv_mps,
                r.max_dv_dimensionless
            );
        }
        outln!(w);
    }
    out!(w, "{:>7}", "mean");
    for c in &rep.controllers {
        out!(
            w,
            " {:>15.3} ({:.3}) ",
            c.mean_dv_mps,
            c.mean_dv_mps / rep.sqrt_g_z0_mps
        );
    }
    outln!(w);
    out!(w, "{:>7}", "min");
    for c in &rep.controllers {
        out!(
            w,
            " {:>15.3} ({:.3}) ",
            c.min_dv_mps,
            c.min_dv_mps / rep.sqrt_g_z0_mps
        );
    }
    outln!(w);
    if opts.scan_step_mps > 0.0 {
        outln!(
            w,
            "scan every {} m/s before the bisection: {} direction(s) not monotone (marked *: a larger scanned push succeeded after a failure; the bisection refines the highest recoverable band the scan found)",
            opts.scan_step_mps,
            rep.non_monotonic
        );
    }
    outln!(w, "{} simulations in {seconds:.1} s", rep.simulations);
    for p in &plots {
        outln!(w, "wrote {}", p.display());
    }
    Ok(())
}

/// `omnicap predict-check`.
pub fn run_check(w: &mut dyn Write, args: &CheckArgs) -> Result<()> {
    let db = args.db.database(args.json)?;
    let ctl = omnicap(&db, args.omnicap.options())?;
    let opts = CheckOptions {
        samples: args.samples,
        seed: args.seed,
        ..CheckOptions::default()
    };
    let start = std::time::Instant::now();
    let rep = prediction_check(&ctl, &opts)?;
    let seconds = start.elapsed().as_secs_f64();
    tracing::info!(seconds, "prediction check done");
    if args.json {
        let mut v = serde_json::to_value(&rep)?;
        if let Some(o) = v.as_object_mut() {
            o.insert("grid".into(), json!(db.config().analysis.grid));
        }
        return crate::print_json(w, &v);
    }
    let t = &rep.total;
    outln!(
        w,
        "{}: {} capturable random states ({} drawn), undisturbed runs:",
        rep.controller,
        t.states,
        rep.drawn
    );
    outln!(
        w,
        "  agree {} ({:.2} %), fewer steps {}, more steps {}, fell {}, too many steps {}, other {}",
        t.agree,
        100.0 * rep.agreement,
        t.fewer,
        t.more,
        t.fell,
        t.too_many_steps,
        t.other_failure
    );
    outln!(
        w,
        "  predicted  states   agree  fewer   more   fell  >max  other"
    );
    for (n, s) in &rep.by_predicted {
        outln!(
            w,
            "  {n:>9} {:>7} {:>7} {:>6} {:>6} {:>6} {:>5} {:>6}",
            s.states,
            s.agree,
            s.fewer,
            s.more,
            s.fell,
            s.too_many_steps,
            s.other_failure
        );
    }
    outln!(w, "  ({seconds:.1} s)");
    Ok(())
}
