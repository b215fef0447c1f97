//! `omnicap bench`: performance figures as medians of repeated runs.

use anyhow::Result;
use clap::Subcommand;
use omnicap_io::Database;
use serde_json::json;

use crate::robot::RobotArgs;

/// What to benchmark.
#[derive(Debug, Subcommand)]
pub enum BenchCommand {
    /// Time the basin solver for several grid resolutions.
    Solve {
        #[command(flatten)]
        robot: RobotArgs,
        /// Grid resolutions M to time, comma separated, in increasing order.
        #[arg(long, value_delimiter = ',', default_values_t = [10u32, 20])]
        grids: Vec<u32>,
        /// Runs per resolution (the median is reported).
        #[arg(long, default_value_t = 5)]
        runs: usize,
        /// Worker threads (default: all cores).
        #[arg(long)]
        threads: Option<usize>,
        /// Print one JSON object on stdout.
        #[arg(long)]
        json: bool,
    },
}

pub fn run(cmd: BenchCommand) -> Result<()> {
    match cmd {
        BenchCommand::Solve {
            robot,
            grids,
            runs,
            threads,
            json,
        } => bench_solve(&robot, &grids, runs.max(1), threads, json),
    }
}

/// Median of a non-empty list.
pub fn median(v: &mut [f64]) -> f64 {
    v.sort_by(f64::total_cmp);
    let n = v.len();
    if n == 0 {
        return f64::NAN;
    }
    if n % 2 == 1 {
        v[n / 2]
    } else {
        0.5 * (v[n / 2 - 1] + v[n / 2])
    }
}

/// Peak resident memory of this process so far (Linux `VmHWM`), bytes.
fn peak_rss_bytes() -> Option<u64> {
    let status = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = status.lines().find(|l| l.starts_with("VmHWM:"))?;
    let kb: u64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kb * 1024)
}

fn bench_solve(
    robot: &RobotArgs,
    grids: &[u32],
    runs: usize,
    threads: Option<usize>,
    json: bool,
) -> Result<()> {
    let base = robot.config()?;
    let threads_used =
        threads.unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()));
    let mut rows = Vec::new();
    if !json {
        println!("threads: {threads_used}, runs per M: {runs} (median)");
        println!(
            "{:>4} {:>10} {:>8} {:>10} {:>10} {:>12} {:>12}",
            "M", "states", "inputs", "median s", "min s", "peak RSS MB", "file bytes"
        );
    }
    for &m in grids {
        let mut config = base.clone();
        config.analysis.grid = m;
        let mut times = Vec::with_capacity(runs);
        let mut last = None;
        for _ in 0..runs {
            let (basin, s) = crate::solve::solve_with_progress(&config, threads, true)?;
            times.push(s);
            last = Some(basin);
        }
        let Some(basin) = last else { continue };
        let states = (m as u64 + 1).pow(4);
        let inputs = (m as u64 + 1).pow(2);
        let file_bytes = Database::new(config.clone(), basin.clone())?
            .to_bytes()
            .len();
        let min = times.iter().copied().fold(f64::INFINITY, f64::min);
        let med = median(&mut times);
        let rss = peak_rss_bytes();
        if !json {
            println!(
                "{m:>4} {states:>10} {inputs:>8} {med:>10.4} {min:>10.4} {:>12.1} {file_bytes:>12}",
                rss.map_or(f64::NAN, |b| b as f64 / 1e6)
            );
        }
        rows.push(json!({
            "m": m,
            "states": states,
            "inputs": inputs,
            "pairs": states * inputs,
            "median_s": med,
            "min_s": min,
            "runs": runs,
            "peak_rss_bytes": rss,
            "file_bytes": file_bytes,
            "capturable": basin.capturable(),
            "converged_at": basin.converged_at(),
        }));
    }
    if json {
        crate::print_json(&json!({"threads": threads_used, "results": rows}))?;
    }
    Ok(())
}
