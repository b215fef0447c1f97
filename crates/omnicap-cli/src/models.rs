//! `omnicap compare-models`: every measurement of model.md section 10, E5 for the
//! paper's model and the extended ones, side by side in one run.
//!
//! Models (same robot, same grid): `paper` (the paper's), `capsule` (the
//! paper's with the capsule P0, so that E2's effect is told apart from its
//! P0's), `cop` (E1: R x K CoP choices), `ds` (E2: double support T_ds,
//! capsule P0), `cop+ds` (both) and, when asked, `sole` (the paper's model
//! with each foot the sole rectangle of model.md section 11: `--sole LxW`,
//! else the configuration's `[robot.sole]`, else 0.10 x 0.08 m), and
//! `sole+cop`, `sole+ds`, `sole+cop+ds` (E1, E2 and both on that sole,
//! model.md section 11.5). The other rows keep the paper's disk foot: the configuration's `foot_radius_m`,
//! or, for a configuration with `[robot.sole]`, the sole's inscribed disk
//! (w = min(L, W) / 2, the grid's length scale), so that the table sets
//! the disk against the sole on the same grid. Per model: |P_1|, |P_inf|, the level N
//! at which the basin converged, the solve time, the solver's peak heap, the
//! decision latency (exact lookup, the random situations of `omnicap bench
//! query`, `omnicap_sim::latency`), and the push sweep of `omnicap sweep`
//! (`omnicap_sim::push_sweep` from the Fig. 6 posture) with each model's own
//! exact-lookup controller in the simulator, which runs that model (its CoP
//! choices, its double support, its P0).
//!
//! Peak memory is the heap peak counted by this binary's global allocator
//! ([`CountingAlloc`]): the most bytes live at once during the solve, less
//! those live when it started (the solver's own tables and caches; the
//! process's resident size also counts code, stacks and freed pages kept by
//! the allocator, so `omnicap bench solve`'s peak RSS is larger).

use std::alloc::{GlobalAlloc, Layout, System};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, AtomicIsize, Ordering};

use anyhow::{Context, Result};
use clap::Args;
use omnicap_control::{Controller, ControllerOptions, Lookup};
use omnicap_core::{Config, Problem, ZeroStep};
use omnicap_sim::{
    InitialState, LatencyStats, OmnicapStepper, StepController, SweepOptions, plot, push_sweep,
};
use serde::Serialize;
use serde_json::json;

use crate::figures::extended::metres;
use crate::robot::RobotArgs;

/// The system allocator, counting the bytes live and their peak while
/// [`CountingAlloc::start`] has switched counting on (only `compare-models`
/// does, for the solver's peak heap; every other command pays one relaxed
/// load per allocation). Counting costs two relaxed atomic updates per
/// allocation; the controller's `decide` allocates nothing, so its latency
/// is unaffected either way.
pub struct CountingAlloc;

static COUNTING: AtomicBool = AtomicBool::new(false);
/// Bytes allocated less bytes freed since [`CountingAlloc::start`]: signed,
/// since blocks allocated before may be freed after.
static LIVE_BYTES: AtomicIsize = AtomicIsize::new(0);
static PEAK_BYTES: AtomicIsize = AtomicIsize::new(0);

impl CountingAlloc {
    fn added(size: usize) {
        if COUNTING.load(Ordering::Relaxed) {
            // a Layout's size is at most isize::MAX
            let size = size as isize;
            let live = LIVE_BYTES.fetch_add(size, Ordering::Relaxed) + size;
            PEAK_BYTES.fetch_max(live, Ordering::Relaxed);
        }
    }
    fn removed(size: usize) {
        if COUNTING.load(Ordering::Relaxed) {
            LIVE_BYTES.fetch_sub(size as isize, Ordering::Relaxed);
        }
    }
    /// Switches counting on with the live count and the peak at zero.
    pub fn start() {
        LIVE_BYTES.store(0, Ordering::Relaxed);
        PEAK_BYTES.store(0, Ordering::Relaxed);
        COUNTING.store(true, Ordering::Relaxed);
    }
    /// Starts a new peak at the bytes live now; returns them.
    pub fn reset_peak() -> isize {
        let live = LIVE_BYTES.load(Ordering::Relaxed);
        PEAK_BYTES.store(live, Ordering::Relaxed);
        live
    }
    /// The most bytes live at once since the last [`CountingAlloc::reset_peak`].
    pub fn peak() -> isize {
        PEAK_BYTES.load(Ordering::Relaxed)
    }
}

#[allow(unsafe_code)]
// SAFETY: every method forwards to `System` with the caller's arguments
// unchanged (so `System`'s guarantees are the caller's), and only adds
// bookkeeping on plain atomics, which neither allocates nor panics.
unsafe impl GlobalAlloc for CountingAlloc {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        // SAFETY: forwarded; the caller upholds `alloc`'s contract.
        let p = unsafe { System.alloc(layout) };
        if !p.is_null() {
            Self::added(layout.size());
        }
        p
    }
    unsafe fn alloc_zeroed(&self, layout: Layout) -> *mut u8 {
        // SAFETY: forwarded; the caller upholds `alloc_zeroed`'s contract.
        let p = unsafe { System.alloc_zeroed(layout) };
        if !p.is_null() {
            Self::added(layout.size());
        }
        p
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: forwarded; `ptr` was allocated by this allocator (i.e. by
        // `System`) with `layout`.
        unsafe { System.dealloc(ptr, layout) };
        Self::removed(layout.size());
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        // SAFETY: forwarded; the caller upholds `realloc`'s contract.
        let p = unsafe { System.realloc(ptr, layout, new_size) };
        if !p.is_null() {
            Self::removed(layout.size());
            Self::added(new_size);
        }
        p
    }
}

#[global_allocator]
static GLOBAL: CountingAlloc = CountingAlloc;

/// One model of the comparison.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ModelKind {
    /// The paper's model.
    Paper,
    /// The paper's model with the capsule P0.
    Capsule,
    /// E1: CoP choices.
    Cop,
    /// E2: double support (capsule P0).
    Ds,
    /// E1 + E2.
    CopDs,
    /// The paper's model with the sole rectangle (model.md section 11).
    Sole,
    /// E1 on the sole (its choices on the rectangle, model.md section 11.5).
    SoleCop,
    /// E2 on the sole (the CoP in the soles' hull, capsule P0).
    SoleDs,
    /// E1 + E2 on the sole.
    SoleCopDs,
}

/// Every model, in table order.
pub const ALL_MODELS: [ModelKind; 9] = [
    ModelKind::Paper,
    ModelKind::Capsule,
    ModelKind::Cop,
    ModelKind::Ds,
    ModelKind::CopDs,
    ModelKind::Sole,
    ModelKind::SoleCop,
    ModelKind::SoleDs,
    ModelKind::SoleCopDs,
];

/// The sole of the `sole` row when neither `--sole` nor the configuration
/// gives one: the MuJoCo humanoid's, m (feet.md F5's first row).
pub const DEFAULT_SOLE_M: [f64; 2] = crate::figures::extended::DEFAULT_SOLE_M;

/// Parses `--sole LxW` (m, both > 0).
fn parse_sole(s: &str) -> Result<[f64; 2], String> {
    let bad =
        |why: String| format!("--sole {s:?}: {why} (expected LENGTHxWIDTH in m, e.g. 0.10x0.08)");
    let (l, w) = s
        .split_once(['x', 'X'])
        .ok_or_else(|| bad("needs LxW".into()))?;
    let n = |t: &str| -> Result<f64, String> {
        let v: f64 = t
            .trim()
            .parse()
            .map_err(|e| bad(format!("bad length {t:?}: {e}")))?;
        if v.is_finite() && v > 0.0 {
            Ok(v)
        } else {
            Err(bad(format!("{t:?} must be a length > 0")))
        }
    };
    Ok([n(l)?, n(w)?])
}

impl ModelKind {
    /// The name on the command line and in the outputs.
    pub fn name(self) -> &'static str {
        match self {
            ModelKind::Paper => "paper",
            ModelKind::Capsule => "capsule",
            ModelKind::Cop => "cop",
            ModelKind::Ds => "ds",
            ModelKind::CopDs => "cop+ds",
            ModelKind::Sole => "sole",
            ModelKind::SoleCop => "sole+cop",
            ModelKind::SoleDs => "sole+ds",
            ModelKind::SoleCopDs => "sole+cop+ds",
        }
    }

    /// `base` with this model's zero-step set, CoP grid and double support.
    pub fn config(self, base: &Config, ext: &Extensions) -> Config {
        let mut c = base.clone();
        // the foot: the sole rows' rectangle, every other row the paper's disk
        let sole = matches!(
            self,
            ModelKind::Sole | ModelKind::SoleCop | ModelKind::SoleDs | ModelKind::SoleCopDs
        );
        if sole {
            c.robot.set_sole(ext.sole_m[0], ext.sole_m[1]);
        } else if let Some(sole) = c.robot.sole.take() {
            c.robot.foot_radius_m = 0.5 * sole.length_m.min(sole.width_m);
        }
        let (cop, ds) = match self {
            ModelKind::Paper | ModelKind::Capsule | ModelKind::Sole => (false, false),
            ModelKind::Cop | ModelKind::SoleCop => (true, false),
            ModelKind::Ds | ModelKind::SoleDs => (false, true),
            ModelKind::CopDs | ModelKind::SoleCopDs => (true, true),
        };
        // E2 needs the capsule P0 (model.md section 10, E2); E1 alone keeps the disk
        c.analysis.zero_step = if ds || self == ModelKind::Capsule {
            ZeroStep::Capsule
        } else {
            ZeroStep::Disk
        };
        (c.analysis.cop.rings, c.analysis.cop.directions) = if cop {
            (ext.cop_rings, ext.cop_directions)
        } else {
            (1, 1)
        };
        c.robot.double_support_s = if ds { ext.double_support_s } else { 0.0 };
        c
    }
}

impl std::str::FromStr for ModelKind {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        ALL_MODELS
            .into_iter()
            .find(|m| m.name() == s)
            .ok_or_else(|| {
                let names: Vec<&str> = ALL_MODELS.iter().map(|m| m.name()).collect();
                format!("unknown model {s:?}; expected one of {}", names.join(", "))
            })
    }
}

/// The extensions' parameters.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Extensions {
    /// E1 rings R.
    pub cop_rings: u32,
    /// E1 directions K.
    pub cop_directions: u32,
    /// E2 T_ds, s.
    pub double_support_s: f64,
    /// The `sole` row's sole `[L, W]`, m.
    pub sole_m: [f64; 2],
}

/// `omnicap compare-models` arguments.
#[derive(Debug, Clone, Args)]
pub struct CompareModelsArgs {
    /// Built-in preset (default: nao-paper, the paper's Table I).
    #[arg(long, value_name = "NAME", conflicts_with = "config")]
    pub preset: Option<String>,
    /// TOML configuration file of the robot (its P0, CoP grid and double
    /// support are set per model).
    #[arg(long, value_name = "FILE")]
    pub config: Option<PathBuf>,
    /// Grid resolution M (default: the configuration's, 20 for nao-paper).
    #[arg(long, value_name = "M")]
    pub grid: Option<u32>,
    /// CoP rings R of the E1 models.
    #[arg(long, value_name = "R", default_value_t = 2)]
    pub cop_rings: u32,
    /// CoP directions K of the E1 models.
    #[arg(long, value_name = "K", default_value_t = 8)]
    pub cop_directions: u32,
    /// Double-support time T_ds of the E2 models [s].
    #[arg(long, value_name = "SECONDS", default_value_t = 0.05)]
    pub double_support: f64,
    /// The sole LENGTHxWIDTH [m] of the `sole` models (default: the
    /// configuration's [robot.sole], else 0.10x0.08).
    #[arg(long, value_name = "LxW", value_parser = parse_sole)]
    pub sole: Option<[f64; 2]>,
    /// The models to compare, comma separated (paper, capsule, cop, ds,
    /// cop+ds, sole, sole+cop, sole+ds, sole+cop+ds). Every model but the
    /// `sole` ones has the paper's disk foot (a configuration with
    /// [robot.sole]: its inscribed disk).
    #[arg(
        long,
        value_delimiter = ',',
        default_value = "paper,capsule,cop,ds,cop+ds"
    )]
    pub models: Vec<ModelKind>,
    /// The push sweep.
    #[command(flatten)]
    pub sweep: crate::sim::SweepFlags,
    /// Random situations for the decision latency (1..=10000000).
    #[arg(long, default_value_t = 20_000, value_parser = crate::parse_samples)]
    pub samples: usize,
    /// Calls per situation (the fastest gives the best-of-repeats figures;
    /// 1..=1000).
    #[arg(long, default_value_t = 3, value_parser = crate::parse_repeats)]
    pub repeats: usize,
    /// Seed of the random situations.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// omnicap candidate refinement per axis.
    #[arg(long, default_value_t = ControllerOptions::default().refine)]
    pub refine: u32,
    /// Worker threads for the solves and the sweep (default: all cores);
    /// the latency runs on one thread.
    #[arg(long)]
    pub threads: Option<usize>,
    /// Write compare-models.md, compare-models.json and the polar plot
    /// (compare-models-polar.svg, .png) into this directory (created if
    /// missing, before the solves).
    #[arg(long, value_name = "DIR")]
    pub out: PathBuf,
    /// Print the JSON on stdout.
    #[arg(long)]
    pub json: bool,
}

/// One model's row.
#[derive(Debug, Clone, Serialize)]
pub struct ModelRow {
    /// The model's name.
    pub model: &'static str,
    /// P0.
    pub zero_step: &'static str,
    /// CoP rings R.
    pub cop_rings: u32,
    /// CoP directions K.
    pub cop_directions: u32,
    /// T_ds, s.
    pub double_support_s: f64,
    /// The foot, e.g. `disk 0.04 m`, `sole 0.10 x 0.08 m`.
    pub foot: String,
    /// The sole `[L, W]`, m (`null` for the disk).
    pub sole_m: Option<[f64; 2]>,
    /// Inputs per state (landings x CoP choices).
    pub inputs: u64,
    /// |P_1|.
    pub p1_states: u64,
    /// |P_inf|.
    pub p_inf_states: u64,
    /// The level at which the basin converged (P_inf = P_N).
    pub converged_n: usize,
    /// Solve time, s.
    pub solve_s: f64,
    /// Peak heap bytes of the solve (counting allocator).
    pub peak_heap_bytes: u64,
    /// Decision latency, exact lookup, us: median of the first calls.
    pub latency_p50_us: f64,
    /// Decision latency, 99th percentile of the first calls, us.
    pub latency_p99_us: f64,
    /// All latency figures.
    pub latency: LatencyStats,
    /// Mean recoverable push over the directions, m/s.
    pub push_mean_dv_mps: f64,
    /// Smallest recoverable push over the directions, m/s.
    pub push_min_dv_mps: f64,
    /// Recoverable push per direction, m/s, in the sweep's order.
    pub push_dv_mps: Vec<f64>,
    /// Basin warnings (capturable states on the domain's outer face, ...).
    pub warnings: Vec<String>,
}

fn write(path: &Path, bytes: &[u8]) -> Result<PathBuf> {
    omnicap_io::write_atomic(path, bytes)?;
    Ok(path.to_path_buf())
}

/// The markdown table.
fn markdown(grid: u32, ext: &Extensions, rows: &[ModelRow], sweep: &SweepOptions) -> String {
    let mut s = format!(
        "# Model comparison (model.md section 10, E5), M = {grid}\n\n\
         E1: R = {}, K = {}; E2: T_ds = {} s. Latency: exact lookup, one thread, the \
         first call per situation (best p99: the fastest of the repeated calls, without \
         operating-system interruptions). \
         Push: largest recoverable CoM velocity change from the Fig. 6 posture over \
         {} directions (bisection to {} m/s), each model's controller in the simulator \
         running that model. Peak heap: counting allocator, the solve's peak above the \
         bytes live before it.\n\n",
        ext.cop_rings,
        ext.cop_directions,
        ext.double_support_s,
        sweep.directions,
        sweep.tolerance_mps
    );
    s.push_str(
        "| model | P0 | R x K | T_ds [s] | foot | inputs | \\|P_1\\| | \\|P_inf\\| | N | solve [s] | peak heap [MB] | p50 [us] | p99 [us] | best p99 [us] | mean dv [m/s] | min dv [m/s] |\n",
    );
    s.push_str("|---|---|---|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n");
    for r in rows {
        s.push_str(&format!(
            "| {} | {} | {} x {} | {} | {} | {} | {} | {} | {} | {:.3} | {:.1} | {:.2} | {:.2} | {:.2} | {:.3} | {:.3} |\n",
            r.model,
            r.zero_step,
            r.cop_rings,
            r.cop_directions,
            r.double_support_s,
            r.foot,
            r.inputs,
            r.p1_states,
            r.p_inf_states,
            r.converged_n,
            r.solve_s,
            r.peak_heap_bytes as f64 / 1e6,
            r.latency_p50_us,
            r.latency_p99_us,
            r.latency.best_p99_us,
            r.push_mean_dv_mps,
            r.push_min_dv_mps
        ));
    }
    s
}

/// The foot of a row: `disk 0.04 m` or `sole 0.10 x 0.08 m`.
fn foot_label(config: &Config) -> String {
    match config.robot.sole {
        Some(s) => format!("sole {} x {} m", metres(s.length_m), metres(s.width_m)),
        None => format!("disk {} m", metres(config.robot.foot_radius_m)),
    }
}

struct Solved {
    kind: ModelKind,
    config: Config,
    problem: Problem,
    levels: Vec<u8>,
    row: ModelRow,
}

/// `omnicap compare-models`.
pub fn run(w: &mut dyn std::io::Write, args: &CompareModelsArgs) -> Result<()> {
    let start = std::time::Instant::now();
    anyhow::ensure!(!args.models.is_empty(), "--models: give at least one model");
    let mut models: Vec<ModelKind> = Vec::with_capacity(args.models.len());
    for &m in &args.models {
        anyhow::ensure!(!models.contains(&m), "--models: {} given twice", m.name());
        models.push(m);
    }
    let base = RobotArgs {
        preset: args.preset.clone(),
        config: args.config.clone(),
        grid: args.grid,
        ..RobotArgs::default()
    }
    .config()?;
    // where the results go is checked before the work, not after it
    crate::create_out_dir("--out", &args.out)?;
    let out_files = [
        "compare-models-polar.svg",
        "compare-models-polar.png",
        "compare-models.md",
        "compare-models.json",
    ];
    for name in out_files {
        omnicap_io::check_write_target(&args.out.join(name))?;
    }
    let ext = Extensions {
        cop_rings: args.cop_rings,
        cop_directions: args.cop_directions,
        double_support_s: args.double_support,
        sole_m: args
            .sole
            .or_else(|| base.robot.sole.map(|s| [s.length_m, s.width_m]))
            .unwrap_or(DEFAULT_SOLE_M),
    };
    let options = ControllerOptions {
        lookup: Lookup::Exact,
        refine: args.refine,
    };
    let sweep = args.sweep.options()?;
    let mut solved = Vec::with_capacity(models.len());
    CountingAlloc::start();
    for &kind in &models {
        let config = kind.config(&base, &ext);
        let problem = Problem::new(&config).with_context(|| format!("model {}", kind.name()))?;
        let before = CountingAlloc::reset_peak();
        let (basin, solve_s) = crate::solve::solve_named(&config, kind.name(), args.json)?;
        let peak = (CountingAlloc::peak() - before).max(0);
        let warnings = crate::basin_warnings(&problem, &basin);
        let levels = basin.levels().to_vec();
        let ctl = Controller::new(problem.clone(), levels.clone(), options)?;
        omnicap_progress::note(
            args.json,
            &format!(
                "{}: timing {} decisions x {} calls (one thread)",
                kind.name(),
                args.samples,
                args.repeats
            ),
        );
        let situations = omnicap_sim::random_situations(&problem, args.samples, args.seed);
        let latency = omnicap_sim::decision_latency(&ctl, &situations, args.repeats);
        let cop = config.analysis.cop;
        solved.push(Solved {
            kind,
            row: ModelRow {
                model: kind.name(),
                zero_step: config.analysis.zero_step.as_str(),
                cop_rings: cop.rings,
                cop_directions: cop.directions,
                double_support_s: config.robot.double_support_s,
                foot: foot_label(&config),
                sole_m: config.robot.sole.map(|s| [s.length_m, s.width_m]),
                inputs: problem.grid().input_count() as u64 * (cop.rings * cop.directions) as u64,
                p1_states: basin.basin_sizes().first().copied().unwrap_or(0),
                p_inf_states: basin.capturable(),
                converged_n: basin.converged_at(),
                solve_s,
                peak_heap_bytes: peak as u64,
                latency_p50_us: latency.p50_us,
                latency_p99_us: latency.p99_us,
                latency,
                push_mean_dv_mps: f64::NAN,
                push_min_dv_mps: f64::NAN,
                push_dv_mps: Vec::new(),
                warnings,
            },
            config,
            problem,
            levels,
        });
    }
    let steppers: Vec<OmnicapStepper> = solved
        .iter()
        .map(|s| {
            Controller::new(s.problem.clone(), s.levels.clone(), options)
                .map(|c| OmnicapStepper::new(c).with_name(s.kind.name()))
        })
        .collect::<std::result::Result<_, _>>()?;
    let controllers: Vec<&dyn StepController> =
        steppers.iter().map(|s| s as &dyn StepController).collect();
    let bar = omnicap_progress::Progress::new(
        args.json,
        controllers.len() as u64 * u64::from(sweep.directions),
        "push sweep",
        "directions x models",
    );
    let initial = InitialState::fig6();
    let rep = push_sweep(&initial, &controllers, &sweep, &|done, _| {
        bar.set_position(done as u64)
    })?;
    bar.finish();
    for (s, c) in solved.iter_mut().zip(&rep.controllers) {
        s.row.push_mean_dv_mps = c.mean_dv_mps;
        s.row.push_min_dv_mps = c.min_dv_mps;
        s.row.push_dv_mps = c.rows.iter().map(|r| r.max_dv_mps).collect();
    }
    let grid = base.analysis.grid;
    let rows: Vec<ModelRow> = solved.iter().map(|s| s.row.clone()).collect();
    let fig = plot::sweep_polar(
        &rep,
        &format!("Largest recoverable push per model (Fig. 6 posture, M = {grid})"),
    )?;
    let mut files = vec![
        write(
            &args.out.join("compare-models-polar.svg"),
            fig.svg.as_bytes(),
        )?,
        write(&args.out.join("compare-models-polar.png"), &fig.png)?,
    ];
    let md = markdown(grid, &ext, &rows, &sweep);
    files.push(write(&args.out.join("compare-models.md"), md.as_bytes())?);
    let json_path = args.out.join("compare-models.json");
    files.push(json_path.clone());
    let seconds = start.elapsed().as_secs_f64();
    let value = json!({
        "grid": grid,
        "robot": base.name,
        "extensions": ext,
        "peak_memory": "heap peak of the solve, counted by the binary's global allocator (bytes live at once, less those live before the solve)",
        "latency_options": {"lookup": "exact", "refine": args.refine, "samples": args.samples, "repeats": args.repeats, "seed": args.seed},
        "initial": initial,
        "models": rows,
        "sweep": rep,
        "configs": solved.iter().map(|s| (s.kind.name(), &s.config)).collect::<std::collections::BTreeMap<_, _>>(),
        "files": files,
        "seconds": seconds,
    });
    write(&json_path, serde_json::to_string_pretty(&value)?.as_bytes())?;
    if args.json {
        return crate::print_json(w, &value);
    }
    for r in &rows {
        crate::print_warnings(
            &r.warnings
                .iter()
                .map(|w| format!("{}: {w}", r.model))
                .collect::<Vec<_>>(),
        );
    }
    out!(w, "{md}");
    outln!(
        w,
        "\n{} simulations; {seconds:.1} s in all",
        rep.simulations
    );
    for f in &files {
        outln!(w, "wrote {}", f.display());
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)]
    use super::*;

    /// The counting allocator sees a large block come and go.
    #[test]
    fn counting_allocator_sees_the_peak() {
        CountingAlloc::start();
        let before = CountingAlloc::reset_peak();
        let block = vec![1u8; 64 << 20];
        std::hint::black_box(&block);
        drop(block);
        let peak = CountingAlloc::peak() - before;
        assert!(peak >= 64 << 20, "{peak}");
        assert!(LIVE_BYTES.load(Ordering::Relaxed) < before + (64 << 20));
    }

    /// Each model sets its P0, CoP grid and double support, whatever the
    /// base configuration has, and every one validates.
    #[test]
    fn models_set_their_own_extensions() {
        let mut base = Config::nao_paper();
        base.analysis.cop.rings = 3;
        base.robot.double_support_s = 0.2;
        base.analysis.zero_step = ZeroStep::Capsule;
        let ext = Extensions {
            cop_rings: 2,
            cop_directions: 8,
            double_support_s: 0.05,
            sole_m: [0.127, 0.078],
        };
        let got: Vec<_> = ALL_MODELS
            .iter()
            .map(|m| {
                let c = m.config(&base, &ext);
                Problem::new(&c).unwrap();
                (
                    c.analysis.zero_step,
                    c.analysis.cop.rings,
                    c.analysis.cop.directions,
                    c.robot.double_support_s,
                )
            })
            .collect();
        use ZeroStep::{Capsule, Disk};
        assert_eq!(
            got,
            [
                (Disk, 1, 1, 0.0),
                (Capsule, 1, 1, 0.0),
                (Disk, 2, 8, 0.0),
                (Capsule, 1, 1, 0.05),
                (Capsule, 2, 8, 0.05),
                (Disk, 1, 1, 0.0),
                (Disk, 2, 8, 0.0),
                (Capsule, 1, 1, 0.05),
                (Capsule, 2, 8, 0.05),
            ]
        );
        // every row but the `sole` ones has the disk, those the extensions' sole
        for m in ALL_MODELS {
            let c = m.config(&base, &ext);
            if m.name().starts_with("sole") {
                assert_eq!(c.robot.foot_radius_m, 0.0);
                assert_eq!(
                    c.robot.sole,
                    Some(omnicap_core::SoleConfig {
                        length_m: 0.127,
                        width_m: 0.078
                    })
                );
                assert_eq!(foot_label(&c), "sole 0.127 x 0.078 m");
            } else {
                assert_eq!((c.robot.sole, c.robot.foot_radius_m), (None, 0.04));
                assert_eq!(foot_label(&c), "disk 0.04 m");
            }
        }
        // a base with a sole: the disk rows take its inscribed disk
        let mut soled = Config::nao_paper();
        soled.robot.set_sole(0.10, 0.07);
        let paper = ModelKind::Paper.config(&soled, &ext);
        assert_eq!((paper.robot.sole, paper.robot.foot_radius_m), (None, 0.035));
        Problem::new(&paper).unwrap();
        assert_eq!(
            ModelKind::Sole.config(&soled, &ext).robot.sole,
            ModelKind::Sole.config(&base, &ext).robot.sole
        );
        assert!(ModelKind::Paper.config(&base, &ext).is_paper_model());
        for m in ALL_MODELS {
            assert_eq!(m.name().parse::<ModelKind>().unwrap(), m);
        }
    }

    #[test]
    fn sole_flag_parses_and_refuses_by_name() {
        assert_eq!(parse_sole("0.10x0.08"), Ok([0.10, 0.08]));
        assert_eq!(parse_sole("0.127X0.078"), Ok([0.127, 0.078]));
        for bad in [
            "",
            "0.1",
            "0.1x",
            "x0.08",
            "0x0.08",
            "-0.1x0.08",
            "nanx0.08",
            "0.1xinf",
        ] {
            let e = parse_sole(bad).unwrap_err();
            assert!(e.contains("--sole"), "{bad:?}: {e}");
        }
        assert_eq!(metres(0.1), "0.10");
        assert_eq!(metres(0.127), "0.127");
    }
}
