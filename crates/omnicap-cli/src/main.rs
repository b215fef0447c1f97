//! `omnicap`: capture basins, capture regions and fall avoidance for bipedal
//! robots, from the command line.

mod bench;
mod figures;
mod query;
mod robot;
mod sim;
mod solve;

use std::path::PathBuf;

use anyhow::{Context, Result};
use clap::{Parser, Subcommand};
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
        npy: PathBuf,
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
    /// Benchmarks (medians of several runs).
    Bench {
        #[command(subcommand)]
        what: bench::BenchCommand,
    },
}

fn main() {
    restore_sigpipe();
    let cli = Cli::parse();
    init_tracing(cli.verbose);
    if let Err(e) = run(cli.command) {
        eprintln!("error: {e:#}");
        std::process::exit(1);
    }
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
    tracing_subscriber::fmt()
        .with_env_filter(filter)
        .with_writer(std::io::stderr)
        .init();
}

/// Prints a JSON value on stdout.
/// A closed pipe (`omnicap ... --json | head`) ends the output quietly.
pub(crate) fn print_json(v: &serde_json::Value) -> Result<()> {
    use std::io::Write;
    let text = serde_json::to_string_pretty(v)?;
    let mut out = std::io::stdout().lock();
    match writeln!(out, "{text}").and_then(|_| out.flush()) {
        Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => Ok(()),
        other => Ok(other?),
    }
}

fn run(command: Command) -> Result<()> {
    match command {
        Command::Compute {
            robot,
            out,
            threads,
            json,
        } => compute(&robot, out, threads, json),
        Command::Info { file, verify, json } => info(&file, verify, json),
        Command::Export { file, npy, json } => export(&file, &npy, json),
        Command::Config { robot, json } => {
            let config = robot.config()?;
            if json {
                print_json(&serde_json::to_value(&config)?)
            } else {
                print!("{}", omnicap_io::render_config(&config));
                Ok(())
            }
        }
        Command::Query(args) => query::run(&args),
        Command::Conventional(args) => figures::conventional(&args),
        Command::Plot { what } => figures::plot(&what),
        Command::Figures(args) => figures::figures(&args),
        Command::Compare(args) => figures::compare(&args),
        Command::Simulate(args) => sim::run_simulate(&args),
        Command::Sweep(args) => sim::run_sweep(&args),
        Command::PredictCheck(args) => sim::run_check(&args),
        Command::Bench { what } => bench::run(what),
    }
}

fn compute(
    robot: &RobotArgs,
    out: Option<PathBuf>,
    threads: Option<usize>,
    json: bool,
) -> Result<()> {
    let config = robot.config()?;
    let problem = omnicap_core::Problem::new(&config)?;
    let (basin, seconds) = solve::solve_with_progress(&config, threads, json)?;
    let out = out.unwrap_or_else(|| PathBuf::from(format!("{}.ocdb", robot::slug(&config))));
    let db = Database::new(config.clone(), basin)?;
    db.save(&out)?;
    let file_bytes = std::fs::metadata(&out).map(|m| m.len()).unwrap_or(0);
    let b = &db.basin;
    let on_face = b.capturable_on_outer_face(problem.grid());
    let warnings: Vec<_> = problem
        .warnings()
        .into_iter()
        .chain(b.warnings(problem.grid()))
        .collect();
    if json {
        print_json(&json!({
            "warnings": warnings,
            "capturable_on_outer_face": on_face,
            "config": config.name,
            "grid": config.analysis.grid,
            "zero_step": config.analysis.zero_step.as_str(),
            "states": problem.grid().state_count(),
            "inputs": problem.grid().input_count(),
            "new_states_per_level": b.new_states_per_level,
            "basin_sizes": b.basin_sizes(),
            "capturable": b.capturable(),
            "converged_at": b.converged_at(),
            "seconds": seconds,
            "out": out,
            "file_bytes": file_bytes,
        }))
    } else {
        println!(
            "{}: M = {}, {} states x {} inputs, zero step {}",
            config.name.as_deref().unwrap_or("robot"),
            config.analysis.grid,
            problem.grid().state_count(),
            problem.grid().input_count(),
            config.analysis.zero_step.as_str()
        );
        print_levels(b);
        for w in &warnings {
            println!("warning: {w}");
        }
        println!(
            "solved in {seconds:.3} s; wrote {} ({file_bytes} bytes)",
            out.display()
        );
        Ok(())
    }
}

fn print_levels(b: &omnicap_core::Basin) {
    println!("  N   new states   |P_N|");
    for (i, (n, size)) in b
        .new_states_per_level
        .iter()
        .zip(b.basin_sizes())
        .enumerate()
    {
        println!("{:>3} {:>12} {:>9}", i + 1, n, size);
    }
    println!(
        "converged at N = {} (P_inf = P_{})",
        b.converged_at(),
        b.converged_at()
    );
}

fn info(file: &std::path::Path, verify: bool, json: bool) -> Result<()> {
    let db = Database::load(file).with_context(|| format!("reading {}", file.display()))?;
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
    let axes: Vec<_> = grid
        .axes()
        .iter()
        .zip(["r_cp_m", "theta_cp_rad", "r_sw_m", "theta_sw_rad"])
        .map(|(a, name)| json!({"axis": name, "min": a.min(), "max": a.max(), "points": grid.side()}))
        .collect();
    let file_bytes = std::fs::metadata(file).map(|m| m.len()).unwrap_or(0);
    if json {
        print_json(&json!({
            "file": file,
            "file_bytes": file_bytes,
            "format_version": omnicap_io::FORMAT_VERSION,
            "config": db.config,
            "grid": {"m": grid.m(), "axes": axes},
            "states": grid.state_count(),
            "inputs": grid.input_count(),
            "new_states_per_level": db.basin.new_states_per_level,
            "basin_sizes": db.basin.basin_sizes(),
            "capturable": db.basin.capturable(),
            "converged_at": db.basin.converged_at(),
            "verified_states": verified,
        }))
    } else {
        println!(
            "{} ({file_bytes} bytes, format {})",
            file.display(),
            omnicap_io::FORMAT_VERSION
        );
        if let Some(n) = verified {
            println!("verified: all {n} levels equal a fresh solve of the stored configuration");
        }
        println!(
            "grid: M = {}, {} states, {} inputs",
            grid.m(),
            grid.state_count(),
            grid.input_count()
        );
        for a in &axes {
            println!(
                "  {:<13} [{}, {}]",
                a["axis"].as_str().unwrap_or(""),
                a["min"],
                a["max"]
            );
        }
        print_levels(&db.basin);
        println!(
            "\nconfiguration:\n{}",
            omnicap_io::render_config(&db.config)
        );
        Ok(())
    }
}

fn export(file: &std::path::Path, npy: &std::path::Path, json: bool) -> Result<()> {
    let db = Database::load(file).with_context(|| format!("reading {}", file.display()))?;
    let side = db.config.analysis.grid as usize + 1;
    let shape = [side; 4];
    omnicap_io::npy::write_u8(npy, &shape, &db.basin.levels)?;
    if json {
        print_json(&json!({
            "npy": npy,
            "shape": shape,
            "dtype": "uint8",
            "axes": ["r_cp", "theta_cp", "r_sw", "theta_sw"],
            "not_capturable": 255,
        }))
    } else {
        println!(
            "wrote {} (uint8, shape {shape:?}, axes r_cp, theta_cp, r_sw, theta_sw; 255 = not capturable)",
            npy.display()
        );
        Ok(())
    }
}
