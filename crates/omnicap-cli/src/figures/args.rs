//! The clap arguments of `omnicap conventional`, `plot`, `compare` and
//! `figures`, with their value parsers.

use std::f64::consts::TAU;
use std::path::PathBuf;

use anyhow::{Result, bail};
use clap::{Args, Subcommand};
use omnicap_control::{Side, SupportFrame};
use omnicap_core::{Model, Polar, State};
use omnicap_plot::Size;
use omnicap_study::{CompareOptions, Population, Reference};

use super::extended::{DEFAULT_GROWTH_MODELS, ModelSpec};

use crate::query::{DbArgs, parse_xy};
use crate::robot::RobotArgs;

/// Default ICP of `plot conventional` (Case 1 of `omnicap figures` at M = 20), m, deg.
const DEFAULT_ICP: &str = "0.064,72";
/// Default swing foot of `plot conventional`, m, deg.
const DEFAULT_SWING: &str = "0.09,69";

/// Parses `R,THETA_DEG` into a polar point (theta in radians).
pub(super) fn parse_polar_deg(s: &str) -> Result<Polar, String> {
    let [r, t] = parse_xy(s).map_err(|e| e.replace("X,Y", "R,THETA_DEG"))?;
    if r < 0.0 {
        return Err(format!("the radius must be >= 0, got {r}"));
    }
    Ok(Polar::new(r, t.to_radians()))
}

/// Parses `R_CP,THETA_CP_DEG,R_SW,THETA_SW_DEG` into a state.
pub(super) fn parse_state(s: &str) -> Result<State, String> {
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
pub(super) fn parse_size(s: &str) -> Result<Size, String> {
    let (w, h) = s
        .split_once(['x', 'X'])
        .ok_or_else(|| format!("expected WIDTHxHEIGHT, e.g. 960x720, got {s:?}"))?;
    let px = |t: &str| t.trim().parse::<u32>().map_err(|e| format!("{t:?}: {e}"));
    let size = Size::new(px(w)?, px(h)?);
    size.validate().map_err(|e| e.to_string())?;
    Ok(size)
}

/// A figure's `--out FILE`: it ends in `.png` or `.svg` and can be written
/// ([`omnicap_io::check_write_target`]: its directory exists, nothing or a
/// regular file is there), judged before the figure is computed.
pub(super) fn parse_figure_out(s: &str) -> Result<PathBuf, String> {
    let path = PathBuf::from(s);
    let ext = path
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase);
    if !matches!(ext.as_deref(), Some("png" | "svg")) {
        return Err(format!("{s}: the output file must end in .png or .svg"));
    }
    omnicap_io::check_write_target(&path).map_err(|e| omnicap_core::error::display_chain(&e))?;
    Ok(path)
}

/// The longest `--title` accepted, characters: a title is one line above
/// the figure (100,000 characters took more than 90 s to lay out).
pub const MAX_TITLE_CHARS: usize = 200;

/// `--title`: at most [`MAX_TITLE_CHARS`] characters.
pub(super) fn parse_title(s: &str) -> Result<String, String> {
    let n = s.chars().count();
    if n > MAX_TITLE_CHARS {
        return Err(format!("at most {MAX_TITLE_CHARS} characters, got {n}"));
    }
    Ok(s.to_string())
}

/// Refuses a model given twice in `flag` (its panel or curve would be drawn
/// twice), and one equal to `own`, the database's model that is drawn
/// anyway, as `compare-models --models` refuses repeats.
pub(super) fn check_distinct(
    flag: &str,
    specs: &[ModelSpec],
    own: Option<ModelSpec>,
) -> Result<()> {
    for (i, spec) in specs.iter().enumerate() {
        if specs[..i].contains(spec) {
            bail!("{flag}: {spec} given twice");
        }
        if own == Some(*spec) {
            bail!("{flag}: {spec} is the database's own model, drawn in the first panel already");
        }
    }
    Ok(())
}

/// The most nested regions `plot conventional` draws (`--steps`).
pub const MAX_PLOT_STEPS: u32 = 10;

/// A step count in `1..=max`, with the range in the error.
fn parse_steps(s: &str, max: u32) -> Result<u32, String> {
    match s.trim().parse::<u32>() {
        Ok(n) if (1..=max).contains(&n) => Ok(n),
        Ok(n) => Err(format!("must lie in 1..={max}, got {n}")),
        Err(e) => Err(format!("{s:?}: {e} (must lie in 1..={max})")),
    }
}

/// `conventional --steps`: [`omnicap_core::conventional::SUMMARY_STEPS`].
fn parse_radii_steps(s: &str) -> Result<u32, String> {
    parse_steps(s, *omnicap_core::conventional::SUMMARY_STEPS.end())
}

/// `plot conventional --steps`: 1..=[`MAX_PLOT_STEPS`].
fn parse_plot_steps(s: &str) -> Result<u32, String> {
    parse_steps(s, MAX_PLOT_STEPS)
}

/// `omnicap conventional` arguments.
#[derive(Debug, Clone, Args)]
pub struct ConventionalArgs {
    #[command(flatten)]
    pub robot: RobotArgs,
    /// The constant step duration tau_s [s] (the paper: 0.1, 0.32, 0.52).
    #[arg(long, value_name = "T")]
    pub tau_s: f64,
    /// Number of radii r_1..r_K to report (1..=1000).
    #[arg(long, default_value_t = 4, value_name = "K", value_parser = parse_radii_steps)]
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
    /// How the basin grows with each extension of the model: |P_N| over N,
    /// one curve per model (paper, capsule P0, E1, E2, E1 + E2).
    BasinGrowth(PlotBasinGrowthArgs),
}

/// Output options every figure takes.
#[derive(Debug, Clone, Args)]
pub struct FigureOut {
    /// Output file; the extension (.png or .svg) picks the format.
    #[arg(long, value_name = "FILE", value_parser = parse_figure_out)]
    pub out: PathBuf,
    /// Image size WIDTHxHEIGHT [px] (default 960x720; a region figure of
    /// n panels: 560 n + 400 wide).
    #[arg(long, value_parser = parse_size)]
    pub size: Option<Size>,
    /// Print one JSON object on stdout (what was drawn).
    #[arg(long)]
    pub json: bool,
}

impl FigureOut {
    /// The size given, or the default.
    pub(super) fn size(&self) -> Size {
        self.size.unwrap_or_default()
    }

    /// The size given, or one with room for `panels` panels side by side.
    pub(super) fn size_for_panels(&self, panels: usize) -> Size {
        self.size.unwrap_or_else(|| {
            if panels <= 1 {
                Size::default()
            } else {
                let w = (560 * panels as u32 + 400).min(Size::MAX_SIDE);
                Size::new(w, 640)
            }
        })
    }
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
    pub(super) fn any(&self) -> bool {
        self.com.is_some()
            || self.com_vel.is_some()
            || self.support.is_some()
            || self.support_pos.is_some()
            || self.swing.is_some()
    }

    /// The support-frame state of the situation (eq. 2 and model.md section 1).
    pub(super) fn state(&self, model: &Model) -> Result<State> {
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
    #[arg(long, default_value_t = omnicap_control::ControllerOptions::default().refine)]
    pub refine: u32,
    /// Also draw the regions of these models, one panel each beside the
    /// database's (same axes and colours): MODEL,... of `paper`, `capsule`,
    /// `cop[:RxK]` (E1, default 2x8), `ds[:SECONDS]` (E2, default 0.05),
    /// `sole[:LxW]` (the sole rectangle, default the robot's, else
    /// 0.10x0.08) and `+`-joined parts, e.g. `--compare cop,cop+ds`. Each
    /// is the database's robot and grid, solved once and cached.
    #[arg(long, value_delimiter = ',', value_name = "MODEL,...")]
    pub compare: Vec<ModelSpec>,
    /// The reference landing of the drawn decision (chosen landing and
    /// CoP, model.md section 7): `icp` or `swing`.
    #[arg(long, default_value_t = Reference::Icp)]
    pub reference: Reference,
    /// Title (default: the state; at most 200 characters).
    #[arg(long, value_parser = parse_title)]
    pub title: Option<String>,
    #[command(flatten)]
    pub out: FigureOut,
}

/// `omnicap plot basin-growth` arguments.
#[derive(Debug, Clone, Args)]
pub struct PlotBasinGrowthArgs {
    /// The base robot, domain and grid (`--grid M`); the models set P0, the
    /// CoP choices and the double support.
    #[command(flatten)]
    pub robot: RobotArgs,
    /// The models, one curve each: MODEL,... of `paper`, `capsule`,
    /// `cop[:RxK]` (E1, default 2x8), `ds[:SECONDS]` (E2, default 0.05),
    /// `sole[:LxW]` (the sole rectangle, default the robot's, else
    /// 0.10x0.08) and `+`-joined parts. Each is solved once and cached.
    #[arg(long, value_delimiter = ',', value_name = "MODEL,...", default_value = DEFAULT_GROWTH_MODELS)]
    pub models: Vec<ModelSpec>,
    /// Title (default: the robot and grid; at most 200 characters).
    #[arg(long, value_parser = parse_title)]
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
    /// Number of nested regions N = 1..K (1..=10).
    #[arg(long, default_value_t = 4, value_name = "K", value_parser = parse_plot_steps)]
    pub steps: u32,
    /// The current ICP R,THETA_DEG [m, deg].
    #[arg(long, value_name = "R,THETA_DEG", default_value = DEFAULT_ICP, value_parser = parse_polar_deg, allow_hyphen_values = true)]
    pub icp: Polar,
    /// The swing foot R,THETA_DEG [m, deg] (drawn only: the method ignores it).
    #[arg(long, value_name = "R,THETA_DEG", default_value = DEFAULT_SWING, value_parser = parse_polar_deg, allow_hyphen_values = true)]
    pub swing: Polar,
    /// Title (default: the step time; at most 200 characters).
    #[arg(long, value_parser = parse_title)]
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
    /// Title (default: the swing foot; at most 200 characters).
    #[arg(long, value_parser = parse_title)]
    pub title: Option<String>,
    #[command(flatten)]
    pub out: FigureOut,
}

/// Comparison settings shared by `compare` and `figures`.
#[derive(Debug, Clone, Args)]
pub struct StudyArgs {
    /// Constant step times of the conventional method [s], comma separated.
    #[arg(long = "compare-tau-s", value_delimiter = ',', default_values_t = CompareOptions::default().tau_s, value_name = "T,...")]
    pub tau_s: Vec<f64>,
    /// Start states: `basin` (grid states with a finite level) or `domain` (all).
    #[arg(long, default_value_t = CompareOptions::default().population)]
    pub population: Population,
    /// omnicap's reference landing at every step: `icp` or `swing`.
    #[arg(long, default_value_t = CompareOptions::default().reference)]
    pub reference: Reference,
    /// omnicap's candidate refinement.
    #[arg(long = "compare-refine", default_value_t = CompareOptions::default().refine)]
    pub refine: u32,
    /// Worker threads (default: all cores; results do not depend on it).
    #[arg(long)]
    pub threads: Option<usize>,
}

impl StudyArgs {
    pub(crate) fn options(&self) -> CompareOptions {
        CompareOptions {
            tau_s: self.tau_s.clone(),
            population: self.population,
            reference: self.reference,
            refine: self.refine,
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
    #[arg(long, default_value_t = Size::default(), value_parser = parse_size)]
    pub size: Size,
    #[command(flatten)]
    pub study: StudyArgs,
    /// Print one JSON object on stdout (the report).
    #[arg(long)]
    pub json: bool,
}
