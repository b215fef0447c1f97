//! `omnicap`: capture basins, capture regions and fall avoidance for bipedal
//! robots, from the command line.
// The doc comments of this crate's argument structs are clap's `--help`
// text, read in a terminal: units such as `[m]` and placeholders such as
// `<name>` are meant literally there, not as rustdoc links or HTML.
#![allow(rustdoc::broken_intra_doc_links, rustdoc::invalid_html_tags)]

/// `writeln!` into a command's output (`&mut dyn Write`: standard output
/// in `main`, a buffer in tests) that fails with an error, instead of
/// panicking, when it cannot be written (`omnicap info F > /dev/full`).
macro_rules! outln {
    ($w:expr) => {{
        writeln!($w).map_err($crate::stdout_error)?
    }};
    ($w:expr, $($arg:tt)*) => {{
        writeln!($w, $($arg)*).map_err($crate::stdout_error)?
    }};
}

/// `write!` into a command's output, failing with an error as [`outln!`].
macro_rules! out {
    ($w:expr, $($arg:tt)*) => {{
        write!($w, $($arg)*).map_err($crate::stdout_error)?
    }};
}

mod bench;
mod figures;
mod models;
mod query;
#[cfg(test)]
mod readme;
#[cfg(test)]
mod readme_lines;
mod robot;
mod sim;
mod solve;

use std::io::Write;
use std::path::PathBuf;

use anyhow::{Context, Result};
use clap::{CommandFactory, FromArgMatches, Parser, Subcommand};
use omnicap_io::Database;
use serde_json::json;

use crate::robot::RobotArgs;

/// Capture basins and fall avoidance for bipedal robots (LIPM with variable
/// stride length and step duration).
#[derive(Debug, Parser)]
#[command(name = "omnicap", version, about, long_about = None)]
struct Cli {
    /// Log more (repeat for more detail); RUST_LOG overrides.
    #[arg(short, long, action = clap::ArgAction::Count, global = true)]
    verbose: u8,
    #[command(subcommand)]
    command: Command,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// Compute the N-step capture basins and write a database file.
    Compute {
        #[command(flatten)]
        robot: RobotArgs,
        /// Output file (default: <name>-m<M>-<zero_step>.ocdb).
        #[arg(long, value_name = "FILE")]
        out: Option<PathBuf>,
        /// Worker threads (default: all cores).
        #[arg(long)]
        threads: Option<usize>,
        /// Replace an existing --out file that holds a different
        /// configuration (or is not a database).
        #[arg(long)]
        force: bool,
        #[command(flatten)]
        budget: solve::BudgetArgs,
        /// Print one JSON object on stdout.
        #[arg(long)]
        json: bool,
    },
    /// Describe a database file: configuration, grid, basin sizes.
    Info {
        /// The database.
        file: PathBuf,
        /// Also re-solve the stored configuration and check that the table
        /// equals it (checksums only prove the bytes intact).
        #[arg(long)]
        verify: bool,
        /// Print one JSON object on stdout.
        #[arg(long)]
        json: bool,
    },
    /// Export a database's level table.
    Export {
        /// The database.
        file: PathBuf,
        /// Write the (M+1)^4 table as a NumPy uint8 array, axes
        /// (r_cp, theta_cp, r_sw, theta_sw), 255 = not capturable.
        #[arg(long, value_name = "OUT.npy")]
        npy: Option<PathBuf>,
        /// Write a NumPy .npz archive: `levels` (as --npy) and the axis
        /// values `r_cp_m`, `theta_cp_rad`, `r_sw_m`, `theta_sw_rad`
        /// (float64). theta_cp = 0 and 2 pi are the same direction; the grid
        /// keeps both ends, as the paper's eq. 27 does.
        #[arg(long, value_name = "OUT.npz")]
        npz: Option<PathBuf>,
        /// Replace an existing output file that holds an omnicap database
        /// (never the database being exported).
        #[arg(long)]
        force: bool,
        /// Print one JSON object on stdout.
        #[arg(long)]
        json: bool,
    },
    /// Print a configuration as a commented TOML file to start from.
    Config {
        #[command(flatten)]
        robot: RobotArgs,
        /// Print the configuration as JSON instead.
        #[arg(long)]
        json: bool,
    },
    /// One fall-avoidance decision for a world-frame situation.
    Query(query::QueryArgs),
    /// The conventional analysis (eq. 29): radii r_N, r_inf, the ICP at touchdown.
    Conventional(figures::ConventionalArgs),
    /// Draw one figure (PNG or SVG): capture regions, conventional regions, basin map.
    Plot {
        #[command(subcommand)]
        what: figures::PlotCommand,
    },
    /// Regenerate the paper's Fig. 4 and Fig. 5, a basin map and a report with the comparison.
    Figures(figures::FiguresArgs),
    /// Do the claims "N steps suffice" hold? omnicap vs the conventional analysis, rolled out exactly.
    Compare(figures::CompareArgs),
    /// Simulate a push recovery with a controller in the loop (paper Fig. 6).
    Simulate(sim::SimulateArgs),
    /// Push sweep: the largest recoverable push per direction, four controllers.
    Sweep(sim::SweepArgs),
    /// Predicted against simulated step counts over random capturable states.
    PredictCheck(sim::CheckArgs),
    /// The paper's model against the extended ones (CoP choices, double
    /// support): basins, solve time and memory, latency, push sweep.
    CompareModels(models::CompareModelsArgs),
    /// Benchmarks (medians of several runs).
    Bench {
        #[command(subcommand)]
        what: bench::BenchCommand,
    },
}

fn main() {
    restore_sigpipe();
    let cli = match harden(Cli::command())
        .try_get_matches()
        .and_then(|m| Cli::from_arg_matches(&m))
    {
        Ok(cli) => cli,
        Err(e) => e.exit(),
    };
    init_tracing(cli.verbose);
    let result = run(cli.command).and_then(|()| std::io::stdout().flush().map_err(stdout_error));
    if let Err(e) = result {
        eprintln!("error: {e:#}");
        std::process::exit(1);
    }
}

/// Settings every subcommand shares, applied to the whole command tree:
/// values may be negative numbers (`--tau-s -1` reaches the validation
/// error instead of "unexpected argument"); values of numeric arguments may
/// be anything that starts with a hyphen (`--tau-s -inf`, `--size -1x-1`,
/// `--swing -0.1,0`: the argument's own parser judges them), while names
/// and paths may not (`--out --json` stays an error instead of a file
/// called `--json`); and `--threads` lies in 1..=[`max_threads`] wherever
/// it appears.
fn harden(cmd: clap::Command) -> clap::Command {
    let cmd = cmd.mut_args(|a| {
        let a = if a.get_action().takes_values() {
            let t = a.get_value_parser().type_id();
            let textual = t == std::any::TypeId::of::<String>()
                || t == std::any::TypeId::of::<PathBuf>()
                || t == std::any::TypeId::of::<std::ffi::OsString>();
            a.allow_negative_numbers(true).allow_hyphen_values(!textual)
        } else {
            a
        };
        if a.get_id() == "threads" {
            a.value_parser(parse_threads)
        } else {
            a
        }
    });
    let names: Vec<String> = cmd
        .get_subcommands()
        .map(|c| c.get_name().to_string())
        .collect();
    names
        .iter()
        .fold(cmd, |cmd, name| cmd.mut_subcommand(name, harden))
}

/// The most worker threads `--threads` takes: 4 x the cores this process
/// may use (more only adds scheduling and memory: 3000 threads turned a
/// 0.01 s solve into 116 s, and thousands can exhaust the process table).
pub(crate) fn max_threads() -> (usize, usize) {
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    (4 * cores, cores)
}

/// `--threads N`: 1..=[`max_threads`] worker threads.
fn parse_threads(s: &str) -> Result<usize, String> {
    let (cap, cores) = max_threads();
    match s.parse::<usize>() {
        Ok(0) => Err("must be at least 1 (leave --threads out to use all cores)".into()),
        Ok(n) if n > cap => Err(format!(
            "at most {cap} (4 x the {cores} cores of this machine), got {n}"
        )),
        Ok(n) => Ok(n),
        Err(e) => Err(format!("{s:?}: {e}")),
    }
}

/// The most random situations `--samples` takes (as `predict-check`'s
/// library check): each costs about 90 bytes and a decision per repeat.
pub(crate) const MAX_SAMPLES: usize = 10_000_000;

/// The most calls per situation (`--repeats`) and runs (`bench solve --runs`).
pub(crate) const MAX_REPEATS: usize = 1000;

/// A count in `1..=max`, with the range in the error.
fn parse_count(s: &str, max: usize) -> Result<usize, String> {
    match s.trim().parse::<usize>() {
        Ok(n) if (1..=max).contains(&n) => Ok(n),
        Ok(n) => Err(format!("must lie in 1..={max}, got {n}")),
        Err(e) => Err(format!("{s:?}: {e} (must lie in 1..={max})")),
    }
}

/// `--samples N`: 1..=[`MAX_SAMPLES`].
pub(crate) fn parse_samples(s: &str) -> Result<usize, String> {
    parse_count(s, MAX_SAMPLES)
}

/// `--repeats N`, `--runs N`: 1..=[`MAX_REPEATS`].
pub(crate) fn parse_repeats(s: &str) -> Result<usize, String> {
    parse_count(s, MAX_REPEATS)
}

/// Creates the output directory `dir` of `flag` (and its parents), with a
/// clear error where something other than a directory is in the way.
/// Commands that write into a directory call this before their work.
pub(crate) fn create_out_dir(flag: &str, dir: &std::path::Path) -> Result<()> {
    if let Ok(meta) = std::fs::metadata(dir)
        && !meta.is_dir()
    {
        anyhow::bail!(
            "{flag} {}: it exists and is not a directory (the files are written into a directory; give a new or existing directory)",
            dir.display()
        );
    }
    std::fs::create_dir_all(dir)
        .with_context(|| format!("{flag}: creating the directory {}", dir.display()))
}

/// The error for a failed write to standard output.
pub(crate) fn stdout_error(e: std::io::Error) -> anyhow::Error {
    anyhow::Error::new(e).context("writing to standard output")
}

/// Rust starts programs with SIGPIPE ignored, so printing into a closed pipe
/// (`omnicap info FILE | head`) would panic; command-line tools are expected
/// to end quietly instead, which the default disposition does.
fn restore_sigpipe() {
    #[cfg(unix)]
    #[allow(unsafe_code)]
    // SAFETY: called first thing in main, before any other thread exists;
    // it only restores the default disposition of one signal.
    unsafe {
        libc::signal(libc::SIGPIPE, libc::SIG_DFL);
    }
}

fn init_tracing(verbose: u8) {
    let default = match verbose {
        0 => "warn",
        1 => "info",
        2 => "debug",
        _ => "trace",
    };
    let filter = tracing_subscriber::EnvFilter::try_from_default_env()
        .unwrap_or_else(|_| tracing_subscriber::EnvFilter::new(default));
    // colour codes only for a terminal, never into a pipe or a file
    use std::io::IsTerminal as _;
    tracing::subscriber::set_global_default(log_subscriber(
        filter,
        std::io::stderr,
        std::io::stderr().is_terminal(),
    ))
    .ok();
}

/// The subscriber of the CLI's log: lines into `writer` in [`LogFormat`].
fn log_subscriber<W>(
    filter: tracing_subscriber::EnvFilter,
    writer: W,
    ansi: bool,
) -> impl tracing::Subscriber + Send + Sync
where
    W: for<'a> tracing_subscriber::fmt::MakeWriter<'a> + Send + Sync + 'static,
{
    tracing_subscriber::fmt()
        .with_env_filter(filter)
        .with_writer(writer)
        .with_ansi(ansi)
        .event_format(LogFormat)
        .finish()
}

/// The CLI's log lines, in the form of its own messages: a warning reads
/// `warning: <message> key=value ...` (as the basin warnings do), an error
/// `error: ...`, and with `-v` `info: ...`, `debug [module]: ...`; no
/// timestamps (a user reads them beside the command's output, not in a
/// log file).
struct LogFormat;

impl<S, N> tracing_subscriber::fmt::FormatEvent<S, N> for LogFormat
where
    S: tracing::Subscriber + for<'a> tracing_subscriber::registry::LookupSpan<'a>,
    N: for<'a> tracing_subscriber::fmt::FormatFields<'a> + 'static,
{
    fn format_event(
        &self,
        ctx: &tracing_subscriber::fmt::FmtContext<'_, S, N>,
        mut writer: tracing_subscriber::fmt::format::Writer<'_>,
        event: &tracing::Event<'_>,
    ) -> std::fmt::Result {
        use tracing::Level;
        let meta = event.metadata();
        let level = *meta.level();
        let label = match level {
            Level::ERROR => "error",
            Level::WARN => "warning",
            Level::INFO => "info",
            Level::DEBUG => "debug",
            Level::TRACE => "trace",
        };
        if level >= Level::DEBUG {
            write!(writer, "{label} [{}]: ", meta.target())?;
        } else {
            write!(writer, "{label}: ")?;
        }
        ctx.field_format().format_fields(writer.by_ref(), event)?;
        writeln!(writer)
    }
}

/// Loads a database; errors name the file once (errors about the file
/// itself name it already, errors about its content get it as context).
pub(crate) fn load_database(path: &std::path::Path) -> Result<Database> {
    use omnicap_io::IoError;
    Database::load(path).map_err(|e| match e {
        IoError::File { .. } | IoError::NotRegular { .. } | IoError::TooLarge { .. } => e.into(),
        other => anyhow::Error::new(other).context(format!("reading {}", path.display())),
    })
}

/// Prints a JSON value into the command's output `w` (standard output).
/// A closed pipe (`omnicap ... --json | head`) ends the output quietly.
pub(crate) fn print_json(w: &mut dyn Write, v: &serde_json::Value) -> Result<()> {
    let text = serde_json::to_string_pretty(v)?;
    match writeln!(w, "{text}").and_then(|_| w.flush()) {
        Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => Ok(()),
        Err(e) => Err(stdout_error(e)),
        Ok(()) => Ok(()),
    }
}

/// Prints warnings on stderr (text mode; JSON carries them as `warnings`).
pub(crate) fn print_warnings(warnings: &[String]) {
    for w in warnings {
        eprintln!("warning: {w}");
    }
}

/// What a user should know about a solved basin: an empty basin, and
/// capturable states on the domain's outer face (the domain may cut it).
pub(crate) fn basin_warnings(
    problem: &omnicap_core::Problem,
    basin: &omnicap_core::Basin,
) -> Vec<String> {
    problem
        .warnings()
        .into_iter()
        .chain(basin.warnings(problem.grid()))
        .map(|w| w.to_string())
        .collect()
}

impl Command {
    /// The command's `--threads`, if it has one and it was given.
    fn threads(&self) -> Option<usize> {
        match self {
            Command::Compute { threads, .. }
            | Command::Bench {
                what: bench::BenchCommand::Solve { threads, .. },
            } => *threads,
            Command::Figures(a) => a.study.threads,
            Command::Compare(a) => a.study.threads,
            Command::Sweep(a) => a.threads,
            Command::PredictCheck(a) => a.threads,
            Command::CompareModels(a) => a.threads,
            _ => None,
        }
    }
}

/// Runs `f` on a rayon pool of `threads` workers, or on the global pool
/// (one worker per core) for `None`. The one place a pool is built: the
/// libraries run on their caller's pool and have no thread counts.
pub(crate) fn in_pool<T: Send>(
    threads: Option<usize>,
    f: impl FnOnce() -> Result<T> + Send,
) -> Result<T> {
    match threads {
        None => f(),
        Some(n) => rayon::ThreadPoolBuilder::new()
            .num_threads(n)
            .build()
            .with_context(|| format!("building a pool of {n} worker threads"))?
            .install(f),
    }
}

/// Runs a command, inside the pool of its `--threads`, with its output
/// into standard output (locked once for the command: the libraries never
/// print, progress and warnings go to stderr).
fn run(command: Command) -> Result<()> {
    in_pool(command.threads(), || {
        let mut stdout = std::io::stdout().lock();
        dispatch(command, &mut stdout)
    })
}

/// Runs a command, writing what it prints into `w` (stdout in [`main`], a
/// buffer in the tests).
fn dispatch(command: Command, w: &mut dyn Write) -> Result<()> {
    match command {
        Command::Compute {
            robot,
            out,
            threads: _,
            force,
            budget,
            json,
        } => compute(w, &robot, out, force, &budget, json),
        Command::Info { file, verify, json } => info(w, &file, verify, json),
        Command::Export {
            file,
            npy,
            npz,
            force,
            json,
        } => export(w, &file, npy.as_deref(), npz.as_deref(), force, json),
        Command::Config { robot, json } => {
            let config = robot.config()?;
            if json {
                print_json(w, &serde_json::to_value(&config)?)
            } else {
                out!(w, "{}", omnicap_io::render_config(&config));
                Ok(())
            }
        }
        Command::Query(args) => query::run(w, &args),
        Command::Conventional(args) => figures::conventional(w, &args),
        Command::Plot { what } => figures::plot(w, &what),
        Command::Figures(args) => figures::figures(w, &args),
        Command::Compare(args) => figures::compare(w, &args),
        Command::Simulate(args) => sim::run_simulate(w, &args),
        Command::Sweep(args) => sim::run_sweep(w, &args),
        Command::PredictCheck(args) => sim::run_check(w, &args),
        Command::CompareModels(args) => models::run(w, &args),
        Command::Bench { what } => bench::run(w, what),
    }
}

fn compute(
    w: &mut dyn Write,
    robot: &RobotArgs,
    out: Option<PathBuf>,
    force: bool,
    budget: &solve::BudgetArgs,
    json: bool,
) -> Result<()> {
    let config = robot.config()?;
    let problem = omnicap_core::Problem::new(&config)?;
    let out = out.unwrap_or_else(|| PathBuf::from(format!("{}.ocdb", robot::slug(&config))));
    // refuse a target that cannot be written before the solve, not after
    omnicap_io::check_write_target(&out)?;
    if !force {
        check_replace(&out, &config)?;
    }
    let (basin, seconds) = solve::solve_with_budget(&config, budget, json)?;
    let db = Database::new(config.clone(), basin)?;
    db.save(&out)?;
    let file_bytes = std::fs::metadata(&out).map(|m| m.len()).unwrap_or(0);
    let b = db.basin();
    let on_face = b.capturable_on_outer_face(problem.grid());
    let warnings = basin_warnings(&problem, b);
    if json {
        print_json(
            w,
            &with_balanced(
                json!({
                    "capturable_on_outer_face": on_face,
                    "config": config.name,
                    "grid": config.analysis.grid,
                    "zero_step": config.analysis.zero_step.as_str(),
                    "states": problem.grid().state_count(),
                    "inputs": problem.grid().input_count(),
                    "new_states_per_level": b.new_states_per_level(),
                    "basin_sizes": b.basin_sizes(),
                    "capturable": b.capturable(),
                    "converged_at": b.converged_at(),
                    "seconds": seconds,
                    "out": out,
                    "file_bytes": file_bytes,
                    "warnings": warnings,
                }),
                problem.grid(),
                b,
            ),
        )
    } else {
        print_warnings(&warnings);
        outln!(
            w,
            "{}: M = {}, {} states x {} inputs, zero step {}",
            config.name.as_deref().unwrap_or("robot"),
            config.analysis.grid,
            problem.grid().state_count(),
            problem.grid().input_count(),
            config.analysis.zero_step.as_str()
        );
        print_levels(w, b)?;
        outln!(
            w,
            "solved in {seconds:.3} s; wrote {} ({file_bytes} bytes)",
            out.display()
        );
        Ok(())
    }
}

/// Refuses to replace `out` unless it is absent or a database of the same
/// configuration (`--force` skips this check).
fn check_replace(out: &std::path::Path, config: &omnicap_core::Config) -> Result<()> {
    if std::fs::symlink_metadata(out).is_err() {
        return Ok(());
    }
    match Database::load(out) {
        Ok(db) if db.config() == config => Ok(()),
        Ok(db) => anyhow::bail!(
            "{} holds a database for a different configuration ({}); pass --force to replace it, or --out to write elsewhere",
            out.display(),
            config_diff(db.config(), config)
        ),
        Err(e) => anyhow::bail!(
            "{} exists and is not a readable omnicap database ({e}); pass --force to replace it",
            out.display()
        ),
    }
}

/// The fields in which two configurations differ, `field: old -> new`.
fn config_diff(old: &omnicap_core::Config, new: &omnicap_core::Config) -> String {
    fn flatten(prefix: &str, v: &serde_json::Value, out: &mut Vec<(String, String)>) {
        match v {
            serde_json::Value::Object(m) => {
                for (k, v) in m {
                    let key = if prefix.is_empty() {
                        k.clone()
                    } else {
                        format!("{prefix}.{k}")
                    };
                    flatten(&key, v, out);
                }
            }
            other => out.push((prefix.to_string(), other.to_string())),
        }
    }
    let (mut a, mut b) = (Vec::new(), Vec::new());
    flatten("", &serde_json::to_value(old).unwrap_or_default(), &mut a);
    flatten("", &serde_json::to_value(new).unwrap_or_default(), &mut b);
    let get = |v: &[(String, String)], k: &str| {
        v.iter()
            .find(|(key, _)| key == k)
            .map_or_else(|| "(none)".to_string(), |(_, val)| val.clone())
    };
    let mut keys: Vec<&String> = a.iter().chain(b.iter()).map(|(k, _)| k).collect();
    keys.sort();
    keys.dedup();
    let diffs: Vec<String> = keys
        .into_iter()
        .filter(|k| get(&a, k) != get(&b, k))
        .map(|k| format!("{k}: {} in the file, {} now", get(&a, k), get(&b, k)))
        .collect();
    if diffs.is_empty() {
        "same values, different representation".into()
    } else {
        diffs.join(", ")
    }
}

/// `value` with `"balanced"`, the balanced grid states' count (level 0, the
/// ICP inside the sole, feet.md F3), added for a sole's grid (a disk's
/// output keeps its keys).
fn with_balanced(
    mut value: serde_json::Value,
    grid: &omnicap_core::Grid,
    b: &omnicap_core::Basin,
) -> serde_json::Value {
    if grid.has_balanced_states() {
        value["balanced"] = json!(b.balanced());
    }
    value
}

fn print_levels(w: &mut dyn Write, b: &omnicap_core::Basin) -> Result<()> {
    if b.balanced() > 0 {
        outln!(
            w,
            "  balanced (N = 0, the ICP inside the sole): {}",
            b.balanced()
        );
    }
    if b.new_states_per_level().is_empty() {
        outln!(w, "  no capturable states (every level is empty)");
        return Ok(());
    }
    outln!(w, "  N   new states   |P_N|");
    for (i, (n, size)) in b
        .new_states_per_level()
        .iter()
        .zip(b.basin_sizes())
        .enumerate()
    {
        outln!(w, "{:>3} {:>12} {:>9}", i + 1, n, size);
    }
    outln!(
        w,
        "converged at N = {} (P_inf = P_{})",
        b.converged_at(),
        b.converged_at()
    );
    Ok(())
}

fn info(w: &mut dyn Write, file: &std::path::Path, verify: bool, json: bool) -> Result<()> {
    let db = load_database(file)?;
    let verified = if verify {
        Some(
            db.verify()
                .with_context(|| format!("verifying {}", file.display()))?,
        )
    } else {
        None
    };
    let problem = db.problem()?;
    let grid = problem.grid();
    let names = ["r_cp_m", "theta_cp_rad", "r_sw_m", "theta_sw_rad"];
    let axes: Vec<_> = grid
        .axes()
        .iter()
        .zip(names)
        .map(|(a, name)| json!({"axis": name, "min": a.min(), "max": a.max(), "points": grid.side()}))
        .collect();
    let file_bytes = std::fs::metadata(file).map(|m| m.len()).unwrap_or(0);
    let warnings = basin_warnings(&problem, db.basin());
    if json {
        print_json(
            w,
            &with_balanced(
                json!({
                    "file": file,
                    "file_bytes": file_bytes,
                    "format_version": omnicap_io::format_version_for(db.config()),
                    "config": db.config(),
                    "grid": {"m": grid.m(), "axes": axes},
                    "states": grid.state_count(),
                    "inputs": grid.input_count(),
                    "new_states_per_level": db.basin().new_states_per_level(),
                    "basin_sizes": db.basin().basin_sizes(),
                    "capturable": db.basin().capturable(),
                    "converged_at": db.basin().converged_at(),
                    "verified_states": verified,
                    "warnings": warnings,
                }),
                grid,
                db.basin(),
            ),
        )
    } else {
        print_warnings(&warnings);
        outln!(
            w,
            "{} ({file_bytes} bytes, format {})",
            file.display(),
            omnicap_io::format_version_for(db.config())
        );
        if let Some(n) = verified {
            outln!(
                w,
                "verified: all {n} levels equal a fresh solve of the stored configuration"
            );
        }
        outln!(
            w,
            "grid: M = {}, {} states, {} inputs",
            grid.m(),
            grid.state_count(),
            grid.input_count()
        );
        // lengths in metres, angles in degrees (as everywhere in text output)
        for (a, name) in grid.axes().iter().zip(names) {
            match name.strip_suffix("_rad") {
                Some(angle) => outln!(
                    w,
                    "  {:<13} [{:.4}, {:.4}] deg",
                    format!("{angle}_deg"),
                    a.min().to_degrees(),
                    a.max().to_degrees()
                ),
                None => outln!(w, "  {name:<13} [{}, {}] m", a.min(), a.max()),
            }
        }
        print_levels(w, db.basin())?;
        outln!(
            w,
            "\nconfiguration:\n{}",
            omnicap_io::render_config(db.config())
        );
        Ok(())
    }
}

/// Whether two paths name one file: the same file system object where
/// both exist (hard and symbolic links, `./` and `..` spellings), else the
/// same path after resolving the directory.
fn same_file(a: &std::path::Path, b: &std::path::Path) -> bool {
    #[cfg(unix)]
    if let (Ok(x), Ok(y)) = (std::fs::metadata(a), std::fs::metadata(b)) {
        use std::os::unix::fs::MetadataExt;
        return x.dev() == y.dev() && x.ino() == y.ino();
    }
    fn resolved(p: &std::path::Path) -> Option<PathBuf> {
        if let Ok(c) = p.canonicalize() {
            return Some(c);
        }
        let dir = match p.parent() {
            Some(d) if !d.as_os_str().is_empty() => d,
            _ => std::path::Path::new("."),
        };
        Some(dir.canonicalize().ok()?.join(p.file_name()?))
    }
    match (resolved(a), resolved(b)) {
        (Some(x), Some(y)) => x == y,
        _ => a == b,
    }
}

/// Whether `path` is a regular file that starts with the database magic.
fn holds_a_database(path: &std::path::Path) -> bool {
    use std::io::Read as _;
    let regular = std::fs::symlink_metadata(path).is_ok_and(|m| m.is_file());
    let mut head = [0u8; 8];
    regular
        && std::fs::File::open(path)
            .and_then(|mut f| f.read_exact(&mut head))
            .is_ok()
        && head == omnicap_io::MAGIC
}

/// Refuses outputs of `export` that would destroy something: the database
/// being exported, one output on the path of the other, another database
/// (without `--force`), or a target that is not a regular file.
fn check_export_targets(
    file: &std::path::Path,
    outputs: &[(&str, &std::path::Path)],
    force: bool,
) -> Result<()> {
    for (i, &(flag, out)) in outputs.iter().enumerate() {
        anyhow::ensure!(
            !same_file(file, out),
            "{flag} {}: that is the database being exported; write the export elsewhere",
            out.display()
        );
        for &(other_flag, other) in &outputs[..i] {
            anyhow::ensure!(
                !same_file(out, other),
                "{other_flag} {} and {flag} {} are the same file: give each export its own path",
                other.display(),
                out.display()
            );
        }
        omnicap_io::check_write_target(out)?;
        anyhow::ensure!(
            force || !holds_a_database(out),
            "{flag} {} holds an omnicap database; pass --force to replace it with the export",
            out.display()
        );
    }
    Ok(())
}

fn export(
    w: &mut dyn Write,
    file: &std::path::Path,
    npy: Option<&std::path::Path>,
    npz: Option<&std::path::Path>,
    force: bool,
    json: bool,
) -> Result<()> {
    anyhow::ensure!(
        npy.is_some() || npz.is_some(),
        "nothing to export: give --npy OUT.npy and/or --npz OUT.npz"
    );
    let outputs: Vec<(&str, &std::path::Path)> = [("--npy", npy), ("--npz", npz)]
        .into_iter()
        .filter_map(|(flag, p)| p.map(|p| (flag, p)))
        .collect();
    check_export_targets(file, &outputs, force)?;
    let db = load_database(file)?;
    let side = db.config().analysis.grid as usize + 1;
    let shape = [side; 4];
    if let Some(npy) = npy {
        omnicap_io::npy::write_u8(npy, &shape, db.levels())?;
    }
    if let Some(npz) = npz {
        let problem = db.problem()?;
        omnicap_io::npy::write_npz(npz, problem.grid(), db.levels())?;
    }
    let balanced = db.problem()?.grid().has_balanced_states();
    if json {
        let mut v = json!({
            "npy": npy,
            "npz": npz,
            "npz_arrays": npz.map(|_| omnicap_io::npy::NPZ_ARRAYS),
            "shape": shape,
            "dtype": "uint8",
            "axes": ["r_cp", "theta_cp", "r_sw", "theta_sw"],
            "not_capturable": 255,
        });
        if balanced {
            v["balanced_level"] = json!(0);
            v["balanced"] = json!(db.basin().balanced());
        }
        print_json(w, &v)
    } else {
        for p in [npy, npz].into_iter().flatten() {
            outln!(
                w,
                "wrote {} (uint8, shape {shape:?}, axes r_cp, theta_cp, r_sw, theta_sw; 255 = not capturable{})",
                p.display(),
                if balanced {
                    format!(
                        "; 0 = balanced, the ICP inside the sole ({} states)",
                        db.basin().balanced()
                    )
                } else {
                    String::new()
                }
            );
        }
        if npz.is_some() {
            outln!(
                w,
                "  {} hold the axis values (m, rad); theta_cp = 0 and 2 pi are the same direction (both kept, as in the paper's eq. 27)",
                omnicap_io::npy::NPZ_ARRAYS[1..].join(", ")
            );
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)]
    use super::*;

    /// `harden` gives every `--threads` a `usize` parser: each command that
    /// has one must read it back as the type its struct declares.
    #[test]
    fn hardened_threads_parse_into_every_command() {
        for args in [
            vec!["compute"],
            vec!["sweep"],
            vec!["predict-check"],
            vec!["compare"],
            vec!["figures", "--out", "figs"],
            vec!["compare-models", "--out", "cmp"],
            vec!["bench", "solve"],
        ] {
            let mut argv = vec!["omnicap"];
            argv.extend(&args);
            argv.extend(["--threads", "3"]);
            let m = harden(Cli::command()).try_get_matches_from(&argv).unwrap();
            let cli = Cli::from_arg_matches(&m).unwrap();
            // `Command::threads` finds it: `run` installs a pool of that size
            assert_eq!(cli.command.threads(), Some(3), "{args:?}");
            let mut zero = argv.clone();
            zero.pop();
            zero.push("0");
            assert!(harden(Cli::command()).try_get_matches_from(&zero).is_err());
        }
    }

    fn parse(args: &[&str]) -> Command {
        let mut argv = vec!["omnicap"];
        argv.extend(args);
        let m = harden(Cli::command()).try_get_matches_from(&argv).unwrap();
        Cli::from_arg_matches(&m).unwrap().command
    }

    /// The CLI's defaults are the libraries': no command re-types
    /// a library default as a literal, so changing one changes both.
    #[test]
    fn defaults_are_the_libraries_defaults() {
        use omnicap_control::ControllerOptions;
        use omnicap_sim::{CheckOptions, SweepOptions};
        use omnicap_study::CompareOptions;
        let situation = [
            "--com",
            "0,0",
            "--com-vel",
            "0,0",
            "--support",
            "right",
            "--support-pos",
            "0,0",
            "--swing",
            "0,0.1",
            "--reference",
            "0,0.1",
        ];
        let Command::Query(q) = parse(&[&["query"][..], &situation].concat()) else {
            panic!("query")
        };
        assert_eq!(q.omnicap.options(), ControllerOptions::default());
        let Command::Simulate(a) = parse(&["simulate"]) else {
            panic!("simulate")
        };
        assert_eq!(a.omnicap.options(), ControllerOptions::default());
        let Command::PredictCheck(a) = parse(&["predict-check"]) else {
            panic!("predict-check")
        };
        let check = CheckOptions::default();
        assert_eq!(a.omnicap.options(), ControllerOptions::default());
        assert_eq!((a.samples, a.seed), (check.samples, check.seed));
        let Command::Sweep(a) = parse(&["sweep"]) else {
            panic!("sweep")
        };
        let sweep = SweepOptions::default();
        assert_eq!(
            (
                a.sweep.directions,
                a.sweep.tolerance,
                a.sweep.max_dv,
                a.sweep.scan_step,
                a.refine
            ),
            (
                sweep.directions,
                sweep.tolerance_mps,
                sweep.max_dv_mps,
                sweep.scan_step_mps,
                ControllerOptions::default().refine
            )
        );
        let Command::Figures(a) = parse(&["figures", "--out", "f"]) else {
            panic!("figures")
        };
        assert_eq!(a.study.options(), CompareOptions::default());
        assert_eq!(a.size, omnicap_plot::Size::default());
    }

    /// `--lookup` is read by `Lookup`'s `FromStr`, the same in every command.
    #[test]
    fn lookup_parses_through_the_library() {
        use omnicap_control::Lookup;
        for cmd in ["simulate", "predict-check"] {
            let lookup = match parse(&[cmd, "--lookup", "nearest-grid"]) {
                Command::Simulate(a) => a.omnicap.lookup,
                Command::PredictCheck(a) => a.omnicap.lookup,
                _ => panic!("{cmd}"),
            };
            assert_eq!(lookup, Lookup::NearestGrid);
            let e = harden(Cli::command())
                .try_get_matches_from(["omnicap", cmd, "--lookup", "nearest"])
                .unwrap_err()
                .to_string();
            assert!(e.contains("expected \"exact\" or \"nearest-grid\""), "{e}");
        }
    }

    /// `--threads` is capped at 4 x the cores, and the
    /// error says the cap (3000 threads took 116 s on a grid-4 problem).
    #[test]
    fn threads_are_capped_with_the_cap_in_the_error() {
        let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
        let cap = 4 * cores;
        assert_eq!(parse_threads(&cap.to_string()), Ok(cap));
        let e = parse_threads(&(cap + 1).to_string()).unwrap_err();
        assert!(
            e.contains(&format!("at most {cap}")) && e.contains("4 x"),
            "{e}"
        );
        let e = parse_threads("100000").unwrap_err();
        assert!(e.contains(&format!("at most {cap}")), "{e}");
    }

    /// Counts lie in 1..=max, both ends included, with the range in the
    /// error.
    #[test]
    fn counts_take_both_ends_of_their_range() {
        assert_eq!(parse_samples("1"), Ok(1));
        assert_eq!(parse_samples("10000000"), Ok(MAX_SAMPLES));
        assert_eq!(parse_repeats("1000"), Ok(MAX_REPEATS));
        for bad in ["0", "10000001", "-1", "x"] {
            let e = parse_samples(bad).unwrap_err();
            assert!(e.contains("1..=10000000"), "{bad}: {e}");
        }
        assert!(parse_repeats("1001").unwrap_err().contains("1..=1000"));
    }

    /// Titles are capped (100,000 characters took more
    /// than 90 s to lay out), with the cap in the error, in every plot.
    #[test]
    fn titles_are_capped() {
        let long = "x".repeat(100_000);
        for cmd in [
            vec!["plot", "region", "--out", "r.png"],
            vec!["plot", "basin", "--out", "b.png"],
            vec!["plot", "conventional", "--tau-s", "0.3", "--out", "c.png"],
            vec!["plot", "basin-growth", "--out", "g.png"],
        ] {
            let mut argv = vec!["omnicap"];
            argv.extend(&cmd);
            argv.extend(["--title", "a fine title"]);
            assert!(harden(Cli::command()).try_get_matches_from(&argv).is_ok());
            argv.pop();
            argv.push(&long);
            let e = harden(Cli::command())
                .try_get_matches_from(&argv)
                .unwrap_err()
                .to_string();
            assert!(e.contains("at most 200 characters"), "{cmd:?}: {e}");
        }
        // the cap counts characters, not bytes, and takes 200 itself
        let title = |t: &str| {
            harden(Cli::command())
                .try_get_matches_from(["omnicap", "plot", "basin", "--out", "b.png", "--title", t])
        };
        assert!(title(&"é".repeat(200)).is_ok());
        assert!(title(&"é".repeat(201)).is_err());
    }

    /// A command's output goes into the writer it is given (stdout in
    /// `main`), not around it: the tests' buffers get every byte, and
    /// `cargo test` prints none of it.
    #[test]
    fn commands_write_into_the_writer_given() {
        let config = omnicap_core::Config::nao_paper();
        let mut w = Vec::new();
        dispatch(parse(&["config", "--json"]), &mut w).unwrap();
        let want = serde_json::to_string_pretty(&serde_json::to_value(&config).unwrap()).unwrap();
        assert_eq!(String::from_utf8(w).unwrap(), format!("{want}\n"));
        let mut w = Vec::new();
        dispatch(parse(&["config"]), &mut w).unwrap();
        assert_eq!(
            String::from_utf8(w).unwrap(),
            omnicap_io::render_config(&config)
        );
        let mut w = Vec::new();
        dispatch(
            parse(&["conventional", "--tau-s", "0.1", "--steps", "2"]),
            &mut w,
        )
        .unwrap();
        let text = String::from_utf8(w).unwrap();
        assert!(text.starts_with("conventional analysis (eq. 29)"), "{text}");
        assert!(
            text.contains("  r_2 = ") && text.contains("  r_inf = "),
            "{text}"
        );
    }

    /// A writer into a shared buffer, for the log's subscriber.
    #[derive(Clone, Default)]
    struct Shared(std::sync::Arc<std::sync::Mutex<Vec<u8>>>);
    impl std::io::Write for Shared {
        fn write(&mut self, b: &[u8]) -> std::io::Result<usize> {
            self.0.lock().unwrap().extend_from_slice(b);
            Ok(b.len())
        }
        fn flush(&mut self) -> std::io::Result<()> {
            Ok(())
        }
    }
    impl<'a> tracing_subscriber::fmt::MakeWriter<'a> for Shared {
        type Writer = Shared;
        fn make_writer(&'a self) -> Shared {
            self.clone()
        }
    }

    /// Log warnings read as the CLI's own warnings, `warning: ...`,
    /// without timestamp or level column; `-v` lines say their level.
    #[test]
    fn log_lines_read_as_the_cli_warnings() {
        let buf = Shared::default();
        let sub = log_subscriber(
            tracing_subscriber::EnvFilter::new("info"),
            buf.clone(),
            false,
        );
        tracing::subscriber::with_default(sub, || {
            tracing::warn!("long solve: M = 40: about 95 s");
            tracing::warn!(path = %"/c/x.ocdb", "cached database unusable; recomputing");
            tracing::info!(seconds = 1.5, "sweep done");
            tracing::debug!("not shown at info");
        });
        let text = String::from_utf8(buf.0.lock().unwrap().clone()).unwrap();
        assert_eq!(
            text,
            "warning: long solve: M = 40: about 95 s\n\
             warning: cached database unusable; recomputing path=/c/x.ocdb\n\
             info: sweep done seconds=1.5\n"
        );
    }

    /// `in_pool` runs the command on a pool of the asked size (the
    /// libraries run on whatever pool they are called from).
    #[test]
    fn in_pool_installs_a_pool_of_that_size() {
        for n in [1, 3] {
            assert_eq!(
                in_pool(Some(n), || Ok(rayon::current_num_threads())).unwrap(),
                n
            );
        }
        assert_eq!(
            in_pool(None, || Ok(rayon::current_num_threads())).unwrap(),
            rayon::current_num_threads()
        );
    }
}
