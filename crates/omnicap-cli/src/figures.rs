//! The paper's case studies on the command line: `omnicap conventional`,
//! `omnicap plot region|conventional|basin`, `omnicap figures` and
//! `omnicap compare`.

use std::collections::BTreeMap;
use std::f64::consts::TAU;
use std::path::{Path, PathBuf};
use std::time::Instant;

use anyhow::{Context, Result, bail};
use clap::{Args, Subcommand};
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use omnicap_control::{Side, SupportFrame};
use omnicap_core::conventional::Conventional;
use omnicap_core::{Model, Polar, Problem, State, UNCAPTURABLE};
use omnicap_plot::{BasinFigure, ConventionalFigure, RegionFigure, Size};
use omnicap_study::{
    CompareOptions, Comparison, PAPER_TAU_S, Population, Reference, conventional_plan,
};
use serde_json::{Value, json};

use crate::query::{DbArgs, parse_xy};
use crate::robot::RobotArgs;

/// Default ICP of `plot conventional` (Case 1 of `omnicap figures` at M = 20), m, deg.
const DEFAULT_ICP: &str = "0.064,72";
/// Default swing foot of `plot conventional`, m, deg.
const DEFAULT_SWING: &str = "0.09,69";

/// Parses `R,THETA_DEG` into a polar point (theta in radians).
fn parse_polar_deg(s: &str) -> Result<Polar, String> {
    let [r, t] = parse_xy(s).map_err(|e| e.replace("X,Y", "R,THETA_DEG"))?;
    if r < 0.0 {
        return Err(format!("the radius must be >= 0, got {r}"));
    }
    Ok(Polar::new(r, t.to_radians()))
}

/// Parses `R_CP,THETA_CP_DEG,R_SW,THETA_SW_DEG` into a state.
fn parse_state(s: &str) -> Result<State, String> {
    let parts: Vec<&str> = s.split(',').map(str::trim).collect();
    let [a, b, c, d] = parts.as_slice() else {
        return Err(format!(
            "expected R_CP,THETA_CP_DEG,R_SW,THETA_SW_DEG (four numbers), got {s:?}"
        ));
    };
    let num = |t: &str| -> Result<f64, String> {
        let v = t.parse::<f64>().map_err(|e| format!("{t:?}: {e}"))?;
        if v.is_finite() {
            Ok(v)
        } else {
            Err(format!("{t:?} is not finite"))
        }
    };
    let (r_cp, t_cp, r_sw, t_sw) = (num(a)?, num(b)?, num(c)?, num(d)?);
    if r_cp < 0.0 || r_sw < 0.0 {
        return Err("radii must be >= 0".into());
    }
    Ok(State::new(
        r_cp,
        t_cp.to_radians().rem_euclid(TAU),
        r_sw,
        t_sw.to_radians(),
    ))
}

/// Parses `WxH` into a figure size.
fn parse_size(s: &str) -> Result<Size, String> {
    let (w, h) = s
        .split_once(['x', 'X'])
        .ok_or_else(|| format!("expected WIDTHxHEIGHT, e.g. 960x720, got {s:?}"))?;
    let px = |t: &str| t.trim().parse::<u32>().map_err(|e| format!("{t:?}: {e}"));
    let size = Size::new(px(w)?, px(h)?);
    size.validate().map_err(|e| e.to_string())?;
    Ok(size)
}

/// `omnicap conventional` arguments.
#[derive(Debug, Clone, Args)]
pub struct ConventionalArgs {
    #[command(flatten)]
    pub robot: RobotArgs,
    /// The constant step duration tau_s [s] (the paper: 0.1, 0.32, 0.52).
    #[arg(long, value_name = "T")]
    pub tau_s: f64,
    /// Number of radii r_1..r_K to report.
    #[arg(long, default_value_t = 4, value_name = "K")]
    pub steps: u32,
    /// A current ICP R,THETA_DEG in the support frame [m, deg]: also report
    /// its touchdown point, the nearest admissible landing and the regions.
    #[arg(long, value_name = "R,THETA_DEG", value_parser = parse_polar_deg, allow_hyphen_values = true)]
    pub icp: Option<Polar>,
    /// Print one JSON object on stdout.
    #[arg(long)]
    pub json: bool,
}

/// The figures: `omnicap plot <what>`.
#[derive(Debug, Subcommand)]
pub enum PlotCommand {
    /// The N-step capture regions of one state (paper Fig. 4).
    Region(PlotRegionArgs),
    /// The conventional regions for one constant step time (paper Fig. 5).
    Conventional(PlotConventionalArgs),
    /// The stored level over (r_cp, theta_cp) at one swing foot position.
    Basin(PlotBasinArgs),
}

/// Output options every figure takes.
#[derive(Debug, Clone, Args)]
pub struct FigureOut {
    /// Output file; the extension (.png or .svg) picks the format.
    #[arg(long, value_name = "FILE")]
    pub out: PathBuf,
    /// Image size WIDTHxHEIGHT [px].
    #[arg(long, default_value = "960x720", value_parser = parse_size)]
    pub size: Size,
    /// Print one JSON object on stdout (what was drawn).
    #[arg(long)]
    pub json: bool,
}

/// A world-frame situation as `omnicap query` takes it (all optional here:
/// give either these or `--state`).
#[derive(Debug, Clone, Args)]
pub struct WorldStateArgs {
    /// CoM position X,Y in world coordinates [m].
    #[arg(long, value_name = "X,Y", value_parser = parse_xy, allow_hyphen_values = true)]
    pub com: Option<[f64; 2]>,
    /// CoM velocity VX,VY [m/s].
    #[arg(long, value_name = "VX,VY", value_parser = parse_xy, allow_hyphen_values = true)]
    pub com_vel: Option<[f64; 2]>,
    /// Support foot.
    #[arg(long, value_parser = clap::builder::PossibleValuesParser::new(["right", "left"]))]
    pub support: Option<String>,
    /// Support foot centre X,Y [m].
    #[arg(long, value_name = "X,Y", value_parser = parse_xy, allow_hyphen_values = true)]
    pub support_pos: Option<[f64; 2]>,
    /// Swing foot position X,Y [m].
    #[arg(long, value_name = "X,Y", value_parser = parse_xy, allow_hyphen_values = true)]
    pub swing: Option<[f64; 2]>,
}

impl WorldStateArgs {
    fn any(&self) -> bool {
        self.com.is_some()
            || self.com_vel.is_some()
            || self.support.is_some()
            || self.support_pos.is_some()
            || self.swing.is_some()
    }

    /// The support-frame state of the situation (eq. 2 and model.md section 1).
    fn state(&self, model: &Model) -> Result<State> {
        let (Some(com), Some(vel), Some(side), Some(support), Some(swing)) = (
            self.com,
            self.com_vel,
            self.support.as_deref(),
            self.support_pos,
            self.swing,
        ) else {
            bail!(
                "a world-frame situation needs all of --com, --com-vel, --support, --support-pos and --swing"
            );
        };
        let side: Side = side.parse().map_err(anyhow::Error::msg)?;
        let frame = SupportFrame {
            origin_world: support,
            side,
        };
        // relative to the support foot first, then the ICP (eq. 2)
        let com_offset = [com[0] - support[0], com[1] - support[1]];
        let icp = frame.support_from_world_vector(model.icp_xy(com_offset, vel));
        let sw = frame.support_from_world(swing);
        Ok(State {
            icp: Polar::from_xy(icp[0], icp[1]),
            swing: Polar::from_xy(sw[0], sw[1]),
        })
    }
}

/// `omnicap plot region` arguments.
#[derive(Debug, Clone, Args)]
pub struct PlotRegionArgs {
    #[command(flatten)]
    pub db: DbArgs,
    /// The state in the support frame: R_CP,THETA_CP_DEG,R_SW,THETA_SW_DEG [m, deg, m, deg].
    #[arg(long, value_name = "R_CP,THETA_CP,R_SW,THETA_SW", value_parser = parse_state, allow_hyphen_values = true)]
    pub state: Option<State>,
    #[command(flatten)]
    pub world: WorldStateArgs,
    /// Draw the candidates of the input grid refined this many times per axis.
    #[arg(long, default_value_t = 1)]
    pub refine: u32,
    /// Title (default: the state).
    #[arg(long)]
    pub title: Option<String>,
    #[command(flatten)]
    pub out: FigureOut,
}

/// `omnicap plot conventional` arguments.
#[derive(Debug, Clone, Args)]
pub struct PlotConventionalArgs {
    #[command(flatten)]
    pub robot: RobotArgs,
    /// The constant step duration tau_s [s].
    #[arg(long, value_name = "T")]
    pub tau_s: f64,
    /// Number of nested regions N = 1..K.
    #[arg(long, default_value_t = 4, value_name = "K")]
    pub steps: u32,
    /// The current ICP R,THETA_DEG [m, deg].
    #[arg(long, value_name = "R,THETA_DEG", default_value = DEFAULT_ICP, value_parser = parse_polar_deg, allow_hyphen_values = true)]
    pub icp: Polar,
    /// The swing foot R,THETA_DEG [m, deg] (drawn only: the method ignores it).
    #[arg(long, value_name = "R,THETA_DEG", default_value = DEFAULT_SWING, value_parser = parse_polar_deg, allow_hyphen_values = true)]
    pub swing: Polar,
    /// Title (default: the step time).
    #[arg(long)]
    pub title: Option<String>,
    #[command(flatten)]
    pub out: FigureOut,
}

/// `omnicap plot basin` arguments.
#[derive(Debug, Clone, Args)]
pub struct PlotBasinArgs {
    #[command(flatten)]
    pub db: DbArgs,
    /// Swing foot R_SW,THETA_SW_DEG [m, deg]; the nearest swing grid point is
    /// used (default: the middle of the fan).
    #[arg(long, value_name = "R,THETA_DEG", value_parser = parse_polar_deg, allow_hyphen_values = true)]
    pub swing: Option<Polar>,
    /// Title (default: the swing foot).
    #[arg(long)]
    pub title: Option<String>,
    #[command(flatten)]
    pub out: FigureOut,
}

/// Comparison settings shared by `compare` and `figures`.
#[derive(Debug, Clone, Args)]
pub struct StudyArgs {
    /// Constant step times of the conventional method [s], comma separated.
    #[arg(long = "compare-tau-s", value_delimiter = ',', default_values_t = PAPER_TAU_S.to_vec(), value_name = "T,...")]
    pub tau_s: Vec<f64>,
    /// Start states: `basin` (grid states with a finite level) or `domain` (all).
    #[arg(long, default_value = "basin", value_parser = parse_population)]
    pub population: Population,
    /// omnicap's reference landing at every step: `icp` or `swing`.
    #[arg(long, default_value = "icp", value_parser = parse_reference)]
    pub reference: Reference,
    /// omnicap's candidate refinement.
    #[arg(long = "compare-refine", default_value_t = 1)]
    pub refine: u32,
    /// Worker threads (default: all cores; results do not depend on it).
    #[arg(long)]
    pub threads: Option<usize>,
}

fn parse_population(s: &str) -> Result<Population, String> {
    s.parse()
}
fn parse_reference(s: &str) -> Result<Reference, String> {
    s.parse()
}

impl StudyArgs {
    fn options(&self) -> CompareOptions {
        CompareOptions {
            tau_s: self.tau_s.clone(),
            population: self.population,
            reference: self.reference,
            refine: self.refine,
            threads: self.threads,
        }
    }
}

/// `omnicap compare` arguments.
#[derive(Debug, Clone, Args)]
pub struct CompareArgs {
    #[command(flatten)]
    pub db: DbArgs,
    #[command(flatten)]
    pub study: StudyArgs,
    /// Print one JSON object on stdout.
    #[arg(long)]
    pub json: bool,
}

/// `omnicap figures` arguments.
#[derive(Debug, Clone, Args)]
pub struct FiguresArgs {
    #[command(flatten)]
    pub db: DbArgs,
    /// Output directory (created if missing).
    #[arg(long, value_name = "DIR")]
    pub out: PathBuf,
    /// Image size WIDTHxHEIGHT [px].
    #[arg(long, default_value = "960x720", value_parser = parse_size)]
    pub size: Size,
    #[command(flatten)]
    pub study: StudyArgs,
    /// Print one JSON object on stdout (the report).
    #[arg(long)]
    pub json: bool,
}

// ---------------------------------------------------------------------------
// helpers

fn polar_json(p: Polar) -> Value {
    let [x, y] = p.to_xy();
    json!({"r_m": p.r, "theta_deg": p.theta.to_degrees(), "x_m": x, "y_m": y})
}

fn state_json(x: &State) -> Value {
    json!({
        "r_cp_m": x.icp.r, "theta_cp_deg": x.icp.theta.to_degrees(),
        "r_sw_m": x.swing.r, "theta_sw_deg": x.swing.theta.to_degrees(),
    })
}

fn counts_json(m: &BTreeMap<u32, u32>) -> Value {
    let map: serde_json::Map<String, Value> =
        m.iter().map(|(n, c)| (n.to_string(), json!(c))).collect();
    Value::Object(map)
}

/// Region sizes of the conventional method over U_grid (admissible by
/// construction): level -> count, finite levels only.
fn conventional_region_sizes(
    problem: &Problem,
    conv: &Conventional,
    icp: Polar,
) -> BTreeMap<u32, u32> {
    let grid = problem.grid();
    let mut out = BTreeMap::new();
    for j in 0..grid.input_count() {
        if let Some(n) = conv.region_level(icp, grid.input(j)) {
            *out.entry(n).or_insert(0) += 1;
        }
    }
    out
}

enum Drawing {
    Region(RegionFigure),
    Conventional(ConventionalFigure),
    Basin(BasinFigure),
}

impl Drawing {
    fn svg(&self, size: Size) -> Result<String> {
        Ok(match self {
            Drawing::Region(f) => f.to_svg(size)?,
            Drawing::Conventional(f) => f.to_svg(size)?,
            Drawing::Basin(f) => f.to_svg(size)?,
        })
    }
    fn png(&self, size: Size) -> Result<Vec<u8>> {
        Ok(match self {
            Drawing::Region(f) => f.to_png(size)?,
            Drawing::Conventional(f) => f.to_png(size)?,
            Drawing::Basin(f) => f.to_png(size)?,
        })
    }

    /// Writes the figure in the format the extension of `path` names.
    fn write(&self, path: &Path, size: Size) -> Result<()> {
        let ext = path
            .extension()
            .and_then(|e| e.to_str())
            .map(str::to_ascii_lowercase);
        let bytes = match ext.as_deref() {
            Some("svg") => self.svg(size)?.into_bytes(),
            Some("png") => self.png(size)?,
            _ => bail!(
                "{}: the output file must end in .png or .svg",
                path.display()
            ),
        };
        std::fs::write(path, bytes).with_context(|| format!("writing {}", path.display()))
    }

    /// Writes `<stem>.png` and `<stem>.svg` into `dir`; returns the file names.
    fn write_both(&self, dir: &Path, stem: &str, size: Size) -> Result<Vec<String>> {
        let mut names = Vec::new();
        for ext in ["png", "svg"] {
            let name = format!("{stem}.{ext}");
            self.write(&dir.join(&name), size)?;
            names.push(name);
        }
        Ok(names)
    }
}

fn region_figure(
    problem: &Problem,
    levels: &[u8],
    x: &State,
    refine: u32,
    title: String,
) -> Result<RegionFigure> {
    let mut fig = RegionFigure::from_table(problem, levels, x, title)?;
    if refine > 1 {
        omnicap_control::ControllerOptions {
            refine,
            ..Default::default()
        }
        .validate()?;
        let cands = omnicap_core::candidates(problem, refine);
        fig.inputs = problem.capture_regions(levels, x, &cands);
    }
    Ok(fig)
}

fn region_counts(fig: &RegionFigure) -> BTreeMap<u32, u32> {
    let mut m = BTreeMap::new();
    for &(_, l) in &fig.inputs {
        if l != UNCAPTURABLE && l != 0 {
            *m.entry(u32::from(l)).or_insert(0) += 1;
        }
    }
    m
}

fn state_label(x: &State) -> String {
    format!(
        "ICP ({:.3} m, {:.0}\u{b0}), swing foot ({:.4} m, {:.0}\u{b0})",
        x.icp.r,
        x.icp.theta.to_degrees(),
        x.swing.r,
        x.swing.theta.to_degrees()
    )
}

fn progress_bar(total: u64, quiet: bool, prefix: &str) -> ProgressBar {
    let pb = ProgressBar::with_draw_target(
        Some(total),
        if quiet {
            ProgressDrawTarget::hidden()
        } else {
            ProgressDrawTarget::stderr()
        },
    );
    pb.set_style(
        ProgressStyle::with_template("{prefix:>9} [{bar:32}] {pos:>7}/{len} states ({elapsed})")
            .unwrap_or_else(|_| ProgressStyle::default_bar())
            .progress_chars("=> "),
    );
    pb.set_prefix(prefix.to_string());
    pb
}

fn run_compare(
    problem: &Problem,
    levels: &[u8],
    study: &StudyArgs,
    quiet: bool,
) -> Result<(Comparison, f64)> {
    let options = study.options();
    let total = omnicap_study::population_states(problem, levels, options.population).len() as u64;
    let pb = progress_bar(total, quiet, "compare");
    let start = Instant::now();
    let c = omnicap_study::compare(problem, levels, &options, &|done, _| pb.set_position(done))?;
    pb.finish_and_clear();
    Ok((c, start.elapsed().as_secs_f64()))
}

// ---------------------------------------------------------------------------
// commands

/// `omnicap conventional`.
pub fn conventional(args: &ConventionalArgs) -> Result<()> {
    let config = args.robot.config()?;
    let problem = Problem::new(&config)?;
    let model = problem.model();
    let conv = Conventional::new(model, args.tau_s)?;
    let steps = args.steps.clamp(1, 1000);
    let radii: Vec<f64> = (1..=steps).map(|n| conv.radius(n)).collect();
    let mut report = json!({
        "config": config.name,
        "tau_s": args.tau_s,
        "omega0": model.omega0(),
        "foot_radius_m": model.foot_radius_m(),
        "l_max_m": conv.step_length_max_m(),
        "decay": conv.decay(),
        "r_0": conv.radius(0),
        "radii": radii,
        "r_inf": conv.r_inf(),
    });
    let icp_part = args.icp.map(|icp| {
        let x = State {
            icp,
            swing: Polar::new(f64::NAN, f64::NAN),
        };
        let plan = conventional_plan(&conv, &x);
        let sizes = conventional_region_sizes(&problem, &conv, icp);
        (plan, sizes, icp)
    });
    if let Some((plan, sizes, icp)) = &icp_part {
        report["icp"] = polar_json(*icp);
        report["icp_at_touchdown"] = polar_json(plan.icp_at_touchdown);
        report["nearest_admissible_landing"] = polar_json(plan.landing);
        report["landing_distance_m"] = json!(plan.distance_m);
        report["claimed_steps"] = json!(plan.claim);
        report["region_sizes"] = counts_json(sizes);
        report["region_inputs"] = json!(problem.grid().input_count());
    }
    if args.json {
        return crate::print_json(&report);
    }
    println!(
        "conventional analysis (eq. 29), tau_s = {} s, l_max = {} m, w = {} m",
        args.tau_s,
        conv.step_length_max_m(),
        model.foot_radius_m()
    );
    for (k, r) in radii.iter().enumerate() {
        println!("  r_{} = {r:.4} m", k + 1);
    }
    println!("  r_inf = {:.4} m", conv.r_inf());
    if let Some((plan, sizes, icp)) = icp_part {
        let [x, y] = plan.icp_at_touchdown.to_xy();
        println!(
            "ICP ({:.4} m, {:.1} deg) -> at touchdown ({:.4} m, {:.1} deg) = ({x:.4}, {y:.4}) m",
            icp.r,
            icp.theta.to_degrees(),
            plan.icp_at_touchdown.r,
            plan.icp_at_touchdown.theta.to_degrees()
        );
        let [lx, ly] = plan.landing.to_xy();
        match plan.claim {
            Some(n) => println!(
                "claims {n} step(s) suffice: nearest admissible landing ({lx:.4}, {ly:.4}) m, {:.4} m from it",
                plan.distance_m
            ),
            None => println!(
                "no claim: the nearest admissible landing ({lx:.4}, {ly:.4}) m is {:.4} m >= r_inf away",
                plan.distance_m
            ),
        }
        let txt: Vec<String> = sizes
            .iter()
            .map(|(n, c)| format!("{n}-step: {c}"))
            .collect();
        println!(
            "regions over the {} grid inputs: {}",
            problem.grid().input_count(),
            if txt.is_empty() {
                "none".into()
            } else {
                txt.join(", ")
            }
        );
    }
    Ok(())
}

/// `omnicap plot ...`.
pub fn plot(cmd: &PlotCommand) -> Result<()> {
    match cmd {
        PlotCommand::Region(a) => plot_region(a),
        PlotCommand::Conventional(a) => plot_conventional(a),
        PlotCommand::Basin(a) => plot_basin(a),
    }
}

fn plot_region(a: &PlotRegionArgs) -> Result<()> {
    let db = a.db.database(a.out.json)?;
    let problem = db.problem()?;
    let x = match (a.state, a.world.any()) {
        (Some(_), true) => bail!("give either --state or a world-frame situation, not both"),
        (Some(x), false) => x,
        (None, true) => a.world.state(problem.model())?,
        (None, false) => bail!(
            "give the state: --state R_CP,THETA_CP_DEG,R_SW,THETA_SW_DEG, or --com, --com-vel, --support, --support-pos and --swing"
        ),
    };
    let title = a
        .title
        .clone()
        .unwrap_or_else(|| format!("Capture regions: {}", state_label(&x)));
    let fig = region_figure(&problem, &db.basin.levels, &x, a.refine, title)?;
    Drawing::Region(fig.clone()).write(&a.out.out, a.out.size)?;
    let counts = region_counts(&fig);
    let level = counts.keys().next().copied();
    if a.out.json {
        return crate::print_json(&json!({
            "out": a.out.out,
            "figure": "region",
            "state": state_json(&x),
            "grid": problem.grid().m(),
            "refine": a.refine,
            "candidates": fig.inputs.len(),
            "region_sizes": counts_json(&counts),
            "state_level": level,
        }));
    }
    let txt: Vec<String> = counts
        .iter()
        .map(|(n, c)| format!("{n}-step: {c}"))
        .collect();
    println!(
        "wrote {}: {}; regions over {} candidates: {}",
        a.out.out.display(),
        state_label(&x),
        fig.inputs.len(),
        if txt.is_empty() {
            "none (not capturable)".into()
        } else {
            txt.join(", ")
        }
    );
    Ok(())
}

fn plot_conventional(a: &PlotConventionalArgs) -> Result<()> {
    let config = a.robot.config()?;
    let problem = Problem::new(&config)?;
    let conv = Conventional::new(problem.model(), a.tau_s)?;
    let steps = a.steps.clamp(1, 10);
    let title = a
        .title
        .clone()
        .unwrap_or_else(|| format!("Conventional capture regions, \u{3c4}_s = {} s", a.tau_s));
    let fig = ConventionalFigure::new(&conv, a.icp, a.swing, steps, title);
    Drawing::Conventional(fig.clone()).write(&a.out.out, a.out.size)?;
    let x = State {
        icp: a.icp,
        swing: a.swing,
    };
    let plan = conventional_plan(&conv, &x);
    let sizes = conventional_region_sizes(&problem, &conv, a.icp);
    if a.out.json {
        return crate::print_json(&json!({
            "out": a.out.out,
            "figure": "conventional",
            "tau_s": a.tau_s,
            "radii_drawn": fig.radii,
            "r_inf": conv.r_inf(),
            "icp": polar_json(a.icp),
            "swing": polar_json(a.swing),
            "icp_at_touchdown": polar_json(plan.icp_at_touchdown),
            "claimed_steps": plan.claim,
            "region_sizes": counts_json(&sizes),
            "region_inputs": problem.grid().input_count(),
        }));
    }
    println!(
        "wrote {}: tau_s = {} s, ICP at touchdown ({:.4} m, {:.1} deg), {} nested regions",
        a.out.out.display(),
        a.tau_s,
        plan.icp_at_touchdown.r,
        plan.icp_at_touchdown.theta.to_degrees(),
        steps
    );
    Ok(())
}

fn swing_index(problem: &Problem, swing: Option<Polar>) -> Result<[u32; 2]> {
    let grid = problem.grid();
    let m = grid.m();
    let Some(s) = swing else {
        return Ok([m / 2, m / 2]);
    };
    let axes = grid.axes();
    match (axes[2].nearest(s.r), axes[3].nearest(s.theta)) {
        (Some(a), Some(b)) => Ok([a, b]),
        _ => bail!("--swing must be finite"),
    }
}

fn basin_counts(fig: &BasinFigure) -> (BTreeMap<u32, u32>, u32) {
    let mut m = BTreeMap::new();
    let mut dead = 0;
    for &l in &fig.levels {
        if l == UNCAPTURABLE {
            dead += 1;
        } else {
            *m.entry(u32::from(l)).or_insert(0) += 1;
        }
    }
    (m, dead)
}

fn plot_basin(a: &PlotBasinArgs) -> Result<()> {
    let db = a.db.database(a.out.json)?;
    let problem = db.problem()?;
    let idx = swing_index(&problem, a.swing)?;
    let axes = problem.grid().axes();
    let swing = Polar::new(axes[2].value(idx[0]), axes[3].value(idx[1]));
    let title = a.title.clone().unwrap_or_else(|| {
        format!(
            "Level N over the ICP, swing foot at ({:.4} m, {:.0}\u{b0})",
            swing.r,
            swing.theta.to_degrees()
        )
    });
    let fig = BasinFigure::from_table(&problem, &db.basin.levels, idx, title)?;
    Drawing::Basin(fig.clone()).write(&a.out.out, a.out.size)?;
    let (counts, dead) = basin_counts(&fig);
    if a.out.json {
        return crate::print_json(&json!({
            "out": a.out.out,
            "figure": "basin",
            "grid": problem.grid().m(),
            "swing_index": idx,
            "swing": polar_json(swing),
            "icp_points": fig.levels.len(),
            "states_per_level": counts_json(&counts),
            "not_capturable": dead,
        }));
    }
    let txt: Vec<String> = counts
        .iter()
        .map(|(n, c)| format!("N = {n}: {c}"))
        .collect();
    println!(
        "wrote {}: swing grid point {idx:?}; {} ICP points: {}, not capturable: {dead}",
        a.out.out.display(),
        fig.levels.len(),
        txt.join(", ")
    );
    Ok(())
}

/// `omnicap compare`.
pub fn compare(a: &CompareArgs) -> Result<()> {
    let db = a.db.database(a.json)?;
    let problem = db.problem()?;
    let (c, seconds) = run_compare(&problem, &db.basin.levels, &a.study, a.json)?;
    if a.json {
        let mut v = serde_json::to_value(&c)?;
        v["seconds"] = json!(seconds);
        return crate::print_json(&v);
    }
    println!(
        "M = {}, zero step {}, {} start states ({}), reference {}; {seconds:.2} s",
        c.grid,
        c.zero_step,
        c.states,
        c.population.as_str(),
        c.reference.as_str()
    );
    print!("{}", c.markdown_table(6));
    Ok(())
}

/// `omnicap figures`.
pub fn figures(a: &FiguresArgs) -> Result<()> {
    let start = Instant::now();
    let db = a.db.database(a.json)?;
    let problem = db.problem()?;
    let levels = &db.basin.levels;
    let dir = &a.out;
    std::fs::create_dir_all(dir).with_context(|| format!("creating {}", dir.display()))?;
    let size = a.size;
    let mut files: Vec<String> = Vec::new();

    // Fig. 4
    let cases = omnicap_study::fig4_cases(&problem, levels)?;
    let mut fig4 = Vec::new();
    for (case, letter) in cases.iter().zip(['a', 'b', 'c']) {
        let title = format!(
            "Fig. 4({letter}) {}: {}",
            case.name,
            state_label(&case.state)
        );
        let fig = RegionFigure::from_table(&problem, levels, &case.state, title)?;
        let stem = format!("fig4{letter}_{}", case.name.to_lowercase().replace(' ', ""));
        files.extend(Drawing::Region(fig).write_both(dir, &stem, size)?);
        let sizes: BTreeMap<u32, u32> = case
            .region
            .iter()
            .map(|(&k, &v)| (u32::from(k), v))
            .collect();
        fig4.push(json!({
            "case": case.name,
            "figure": stem,
            "description": case.description,
            "grid_index": case.index,
            "state": state_json(&case.state),
            "state_level": case.level,
            "region_sizes": counts_json(&sizes),
            "region_total": case.region_total(),
            "region_inputs": problem.grid().input_count(),
        }));
    }

    // Fig. 5 at Case 1's ICP
    let case1 = &cases[0];
    let mut fig5 = Vec::new();
    for (tau, letter) in PAPER_TAU_S.iter().zip(['a', 'b', 'c']) {
        let conv = Conventional::new(problem.model(), *tau)?;
        let title =
            format!("Fig. 5({letter}) conventional regions, \u{3c4}_s = {tau} s (Case 1 ICP)");
        let fig = ConventionalFigure::new(&conv, case1.state.icp, case1.state.swing, 4, title);
        let stem = format!("fig5{letter}_tau{tau:.2}");
        files.extend(Drawing::Conventional(fig).write_both(dir, &stem, size)?);
        let plan = conventional_plan(&conv, &case1.state);
        let sizes = conventional_region_sizes(&problem, &conv, case1.state.icp);
        fig5.push(json!({
            "figure": stem,
            "tau_s": tau,
            "radii": (1..=4).map(|n| conv.radius(n)).collect::<Vec<_>>(),
            "r_inf": conv.r_inf(),
            "icp": polar_json(case1.state.icp),
            "icp_at_touchdown": polar_json(plan.icp_at_touchdown),
            "claimed_steps": plan.claim,
            "region_sizes": counts_json(&sizes),
            "region_total": sizes.values().sum::<u32>(),
        }));
    }

    // Basin map at Case 1's swing foot
    let idx = [case1.index[2], case1.index[3]];
    let title = format!(
        "Level N over the ICP, swing foot at ({:.4} m, {:.0}\u{b0})",
        case1.state.swing.r,
        case1.state.swing.theta.to_degrees()
    );
    let bfig = BasinFigure::from_table(&problem, levels, idx, title)?;
    let (bcounts, bdead) = basin_counts(&bfig);
    files.extend(Drawing::Basin(bfig).write_both(dir, "basin_case1_swing", size)?);
    let basin = json!({
        "figure": "basin_case1_swing",
        "swing_index": idx,
        "swing": polar_json(case1.state.swing),
        "states_per_level": counts_json(&bcounts),
        "not_capturable": bdead,
    });

    // The comparison
    let (comparison, compare_s) = run_compare(&problem, levels, &a.study, a.json)?;
    let mut comparison_json = serde_json::to_value(&comparison)?;
    comparison_json["seconds"] = json!(compare_s);

    let report = json!({
        "config": db.config.name,
        "grid": problem.grid().m(),
        "zero_step": problem.model().zero_step().as_str(),
        "capturable_states": db.basin.capturable(),
        "basin_sizes": db.basin.basin_sizes(),
        "fig4": fig4,
        "fig5": fig5,
        "basin": basin,
        "comparison": comparison_json,
        "files": files,
        "seconds": start.elapsed().as_secs_f64(),
    });
    let md = report_markdown(&report, &comparison);
    std::fs::write(dir.join("report.md"), md).context("writing report.md")?;
    std::fs::write(
        dir.join("report.json"),
        serde_json::to_string_pretty(&report)?,
    )
    .context("writing report.json")?;
    if a.json {
        return crate::print_json(&report);
    }
    println!(
        "wrote {} figures, report.md and report.json to {} in {:.2} s",
        files.len(),
        dir.display(),
        start.elapsed().as_secs_f64()
    );
    Ok(())
}

fn sizes_text(v: &Value) -> String {
    match v.as_object() {
        Some(m) if !m.is_empty() => m
            .iter()
            .map(|(n, c)| format!("{n}-step: {c}"))
            .collect::<Vec<_>>()
            .join(", "),
        _ => "none".into(),
    }
}

fn f(v: &Value, digits: usize) -> String {
    v.as_f64()
        .map_or_else(|| "-".into(), |x| format!("{x:.digits$}"))
}

fn report_markdown(r: &Value, c: &Comparison) -> String {
    let mut s = String::new();
    s.push_str("# omnicap: the paper's case studies\n\n");
    s.push_str(&format!(
        "Configuration `{}`, M = {}, zero-step set `{}`; {} capturable grid states. \
         Regenerate with `omnicap figures --out DIR`.\n\n",
        r["config"].as_str().unwrap_or("robot"),
        r["grid"],
        r["zero_step"].as_str().unwrap_or(""),
        r["capturable_states"]
    ));
    s.push_str("## Fig. 4: capture regions of three states\n\n");
    s.push_str(
        "The states are searched in the solved basin (crate `omnicap-study`, module `cases`): \
         Case 1 and Case 2 share the ICP (on the swing-foot side, 0 < theta_cp < 180 deg); Case 1's \
         swing foot is the swing grid point nearest the ICP, Case 2's the farthest with a non-empty \
         region; the ICP maximises |U(Case 1)| - |U(Case 2)| among those whose Case 1 region has a \
         1-step part and two or more levels. Case 3 is the state with the ICP outside the support foot \
         on the opposite side (180 < theta_cp < 360 deg) whose region has only 2-step inputs, with \
         the largest r_cp (ties: the most lateral ICP, the larger region, the lower grid index). Region sizes count the grid inputs U_grid by their level L(x, u).\n\n",
    );
    s.push_str("| case | figure | r_cp [m] | theta_cp [deg] | r_sw [m] | theta_sw [deg] | N(x) | region sizes | total |\n|---|---|---:|---:|---:|---:|---:|---|---:|\n");
    for case in r["fig4"].as_array().into_iter().flatten() {
        let st = &case["state"];
        s.push_str(&format!(
            "| {} | {} | {} | {} | {} | {} | {} | {} | {} |\n",
            case["case"].as_str().unwrap_or(""),
            case["figure"].as_str().unwrap_or(""),
            f(&st["r_cp_m"], 3),
            f(&st["theta_cp_deg"], 0),
            f(&st["r_sw_m"], 4),
            f(&st["theta_sw_deg"], 0),
            case["state_level"],
            sizes_text(&case["region_sizes"]),
            case["region_total"]
        ));
    }
    s.push_str("\n## Fig. 5: conventional capture regions (eq. 29) at Case 1's ICP\n\n");
    s.push_str("Region sizes count the grid inputs (all admissible) within r_{N-1} of the ICP at touchdown.\n\n");
    s.push_str("| figure | tau_s [s] | r_1 | r_2 | r_3 | r_4 | r_inf [m] | ICP at touchdown (r [m], theta [deg]) | claimed N | region sizes | total |\n|---|---:|---:|---:|---:|---:|---:|---|---:|---|---:|\n");
    for row in r["fig5"].as_array().into_iter().flatten() {
        let radii: Vec<String> = row["radii"]
            .as_array()
            .into_iter()
            .flatten()
            .map(|v| f(v, 4))
            .collect();
        s.push_str(&format!(
            "| {} | {} | {} | {} | ({}, {}) | {} | {} | {} |\n",
            row["figure"].as_str().unwrap_or(""),
            row["tau_s"],
            radii.join(" | "),
            f(&row["r_inf"], 4),
            f(&row["icp_at_touchdown"]["r_m"], 4),
            f(&row["icp_at_touchdown"]["theta_deg"], 0),
            row["claimed_steps"],
            sizes_text(&row["region_sizes"]),
            row["region_total"]
        ));
    }
    let b = &r["basin"];
    s.push_str(&format!(
        "\n## Basin map\n\n`{}`: the stored level N over (r_cp, theta_cp) with the swing foot at Case 1's \
         grid point ({} m, {} deg): {}; not capturable: {}.\n",
        b["figure"].as_str().unwrap_or(""),
        f(&b["swing"]["r_m"], 4),
        f(&b["swing"]["theta_deg"], 0),
        sizes_text(&b["states_per_level"]).replace("-step", " steps"),
        b["not_capturable"]
    ));
    s.push_str(&format!(
        "\n## Do the claims \"N steps suffice\" hold?\n\n\
         Start states: {} grid states ({}). Each method's claim at a start state is checked by \
         rolling the steps it implies forward with the exact step map (eqs. 7-17) from the exact \
         state, P0 tested on the exact image, never through the grid. omnicap: the controller \
         decides at every step at the current exact state (reference landing: the current {}); \
         `nearest-grid` is the paper's eq. 28. Conventional: the claim is the smallest N with an \
         admissible landing within r_(N-1) of the ICP at touchdown after tau_s; every step lands on \
         the admissible point nearest that predicted ICP and takes the true duration of eq. 7. A claim \
         holds when P0 is reached within N steps. ({:.2} s)\n\n",
        c.states,
        c.population.as_str(),
        c.reference.as_str(),
        r["comparison"]["seconds"].as_f64().unwrap_or(f64::NAN)
    ));
    s.push_str(&c.markdown_table(6));
    s.push_str(
        "\n*held early*: P0 reached in fewer steps than claimed. *failed: out of fan*: a step \
         outside the admissible landing fan (eq. 19). *no claim*: start states at which the \
         method claims no finite N. A claim that is neither held nor out of fan ran out of steps.\n",
    );
    s.push_str("\n## Files\n\n");
    for name in r["files"].as_array().into_iter().flatten() {
        s.push_str(&format!("- `{}`\n", name.as_str().unwrap_or("")));
    }
    s
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used, clippy::expect_used)]
    use super::*;

    #[test]
    fn parsers_accept_and_reject() {
        let x = parse_state("0.06, -90, 0.15, 90").unwrap();
        assert!((x.icp.theta - 1.5 * std::f64::consts::PI).abs() < 1e-12);
        assert!((x.swing.theta - std::f64::consts::FRAC_PI_2).abs() < 1e-12);
        assert!(parse_state("0.06,10,0.15").is_err());
        assert!(parse_state("0.06,10,0.15,nan").is_err());
        assert!(parse_state("-0.06,10,0.15,90").is_err());
        let p = parse_polar_deg("0.1,180").unwrap();
        assert!((p.theta - std::f64::consts::PI).abs() < 1e-12);
        assert!(parse_polar_deg("-0.1,0").is_err());
        assert!(parse_polar_deg("0.1").is_err());
        assert_eq!(parse_size("640x480").unwrap(), Size::new(640, 480));
        assert!(parse_size("10x10").is_err());
        assert!(parse_size("640").is_err());
    }

    fn has_text(svg: &str, text: &str) -> bool {
        svg.contains(&format!(">\n{text}\n</text>"))
    }

    /// `omnicap figures` on the preset (M = 20, the grid the case criteria
    /// were written for), from a database file.
    #[test]
    fn figures_writes_figures_and_reports() {
        let dir = std::env::temp_dir().join(format!("omnicap-figures-test-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let config = omnicap_core::Config::nao_paper();
        let (basin, _) = crate::solve::solve_with_progress(&config, None, true).unwrap();
        let db_path = dir.join("db.ocdb");
        omnicap_io::Database::new(config, basin)
            .unwrap()
            .save(&db_path)
            .unwrap();
        let out = dir.join("figs");
        let args = FiguresArgs {
            db: DbArgs {
                db: Some(db_path.clone()),
                robot: RobotArgs {
                    preset: None,
                    config: None,
                    grid: None,
                    zero_step: None,
                },
            },
            out: out.clone(),
            size: Size::new(640, 480),
            study: StudyArgs {
                tau_s: PAPER_TAU_S.to_vec(),
                population: Population::Basin,
                reference: Reference::Icp,
                refine: 1,
                threads: None,
            },
            json: true,
        };
        figures(&args).unwrap();
        let stems = [
            "fig4a_case1",
            "fig4b_case2",
            "fig4c_case3",
            "fig5a_tau0.10",
            "fig5b_tau0.32",
            "fig5c_tau0.52",
            "basin_case1_swing",
        ];
        for stem in stems {
            let png = std::fs::read(out.join(format!("{stem}.png"))).unwrap();
            assert_eq!(&png[..8], b"\x89PNG\r\n\x1a\n", "{stem}");
            let svg = std::fs::read_to_string(out.join(format!("{stem}.svg"))).unwrap();
            assert!(svg.starts_with("<svg"), "{stem}");
            assert!(has_text(&svg, "support foot"), "{stem}");
            assert!(has_text(&svg, "x [m]") || svg.contains("[m]"), "{stem}");
        }
        let case1 = std::fs::read_to_string(out.join("fig4a_case1.svg")).unwrap();
        for text in [
            "1-step",
            "2-step",
            "swing foot",
            "ICP",
            "admissible landing",
        ] {
            assert!(has_text(&case1, text), "Case 1 legend lacks {text:?}");
        }
        let case3 = std::fs::read_to_string(out.join("fig4c_case3.svg")).unwrap();
        assert!(has_text(&case3, "2-step") && !has_text(&case3, "1-step"));
        let fig5 = std::fs::read_to_string(out.join("fig5a_tau0.10.svg")).unwrap();
        assert!(has_text(&fig5, "ICP at touchdown") && has_text(&fig5, "4-step"));
        let basin = std::fs::read_to_string(out.join("basin_case1_swing.svg")).unwrap();
        assert!(has_text(&basin, "N = 1") && has_text(&basin, "not capturable"));

        let md = std::fs::read_to_string(out.join("report.md")).unwrap();
        assert!(md.contains("| method | claimed N | claims made | hold | fail |"));
        assert!(md.contains("| **omnicap exact** | all | 40692 |"));
        for m in [
            "| omnicap exact | 1 |",
            "| omnicap nearest-grid | 2 |",
            "| conventional tau_s = 0.1 s | 1 |",
            "| Case 3 | fig4c_case3 |",
            "| fig5a_tau0.10 | 0.1 | 0.1642 | 0.2343 | 0.2739 | 0.2962 |",
        ] {
            assert!(md.contains(m), "report.md lacks {m:?}");
        }
        let report: Value =
            serde_json::from_str(&std::fs::read_to_string(out.join("report.json")).unwrap())
                .unwrap();
        assert_eq!(report["fig4"].as_array().unwrap().len(), 3);
        assert_eq!(report["fig5"].as_array().unwrap().len(), 3);
        let methods = report["comparison"]["methods"].as_array().unwrap();
        assert_eq!(methods.len(), 5);
        for m in methods {
            let t = &m["total"];
            assert_eq!(
                t["made"].as_u64().unwrap(),
                t["held"].as_u64().unwrap() + t["failed"].as_u64().unwrap()
            );
        }
        assert_eq!(report["files"].as_array().unwrap().len(), 14);
        // the same inputs give the same bytes
        let again = dir.join("again");
        figures(&FiguresArgs {
            out: again.clone(),
            ..args
        })
        .unwrap();
        for stem in stems {
            for ext in ["png", "svg"] {
                let name = format!("{stem}.{ext}");
                assert_eq!(
                    std::fs::read(out.join(&name)).unwrap(),
                    std::fs::read(again.join(&name)).unwrap(),
                    "{name}"
                );
            }
        }
        // an unknown extension is an error, not a panic
        let fig = ConventionalFigure::new(
            &Conventional::new(db_problem(&db_path).model(), 0.1).unwrap(),
            Polar::new(0.06, 1.0),
            Polar::new(0.1, 1.5),
            2,
            "t",
        );
        assert!(
            Drawing::Conventional(fig)
                .write(&dir.join("x.jpg"), Size::default())
                .is_err()
        );
        std::fs::remove_dir_all(&dir).ok();
    }

    fn db_problem(path: &Path) -> Problem {
        omnicap_io::Database::load(path).unwrap().problem().unwrap()
    }
}
