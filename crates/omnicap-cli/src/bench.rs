//! `omnicap bench`: performance figures as medians of repeated runs.

use std::io::Write;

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
        /// Runs per resolution (the median is reported; 1..=1000).
        #[arg(long, default_value_t = 5, value_parser = crate::parse_repeats)]
        runs: usize,
        /// Worker threads (default: all cores).
        #[arg(long)]
        threads: Option<usize>,
        /// Print one JSON object on stdout.
        #[arg(long)]
        json: bool,
    },
    /// Latency of the whole controller call on random states inside the
    /// domain, on this thread, for each lookup mode.
    Query {
        #[command(flatten)]
        db: crate::query::DbArgs,
        /// Number of random situations (1..=10000000).
        #[arg(long, default_value_t = 100_000, value_parser = crate::parse_samples)]
        samples: usize,
        /// Candidate refinement factor.
        #[arg(long, default_value_t = omnicap_control::ControllerOptions::default().refine)]
        refine: u32,
        /// Seed of the random situations.
        #[arg(long, default_value_t = 1)]
        seed: u64,
        /// Calls per situation: the first gives the raw latency, the fastest
        /// the latency without operating-system interruptions (1..=1000).
        #[arg(long, default_value_t = 3, value_parser = crate::parse_repeats)]
        repeats: usize,
        /// Print one JSON object on stdout.
        #[arg(long)]
        json: bool,
    },
}

pub fn run(w: &mut dyn Write, cmd: BenchCommand) -> Result<()> {
    match cmd {
        BenchCommand::Solve {
            robot,
            grids,
            runs,
            threads: _,
            json,
        } => bench_solve(w, &robot, &grids, runs, json),
        BenchCommand::Query {
            db,
            samples,
            refine,
            seed,
            repeats,
            json,
        } => bench_query(w, &db, samples, refine, seed, repeats, json),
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

/// Times the solver on the current rayon pool (`--threads` is the pool
/// [`crate::in_pool`] installed around the command).
fn bench_solve(
    w: &mut dyn Write,
    robot: &RobotArgs,
    grids: &[u32],
    runs: usize,
    json: bool,
) -> Result<()> {
    let base = robot.config()?;
    let threads_used = rayon::current_num_threads();
    let mut rows = Vec::new();
    let (rings, directions) = (base.analysis.cop.rings, base.analysis.cop.directions);
    let double_support_s = base.robot.double_support_s;
    if !json {
        outln!(w, "threads: {threads_used}, runs per M: {runs} (median)");
        outln!(
            w,
            "model: CoP rings {rings} x directions {directions}, double support {double_support_s} s"
        );
        outln!(
            w,
            "{:>4} {:>10} {:>8} {:>10} {:>10} {:>12} {:>12}",
            "M",
            "states",
            "inputs",
            "median s",
            "min s",
            "peak RSS MB",
            "file bytes"
        );
    }
    // every grid's solve estimated first: the progress weighs each run by
    // its estimate (a run at M = 40 takes 50 times one at M = 20)
    let mut planned = Vec::with_capacity(grids.len());
    for &m in grids {
        let mut config = base.clone();
        config.analysis.grid = m;
        let problem = omnicap_core::Problem::new(&config)?;
        let (_, est) = crate::solve::plan_solve(&problem, &crate::solve::BudgetArgs::default())?;
        planned.push((
            m,
            config,
            crate::solve::estimate_text(&problem, &est),
            est.seconds,
        ));
    }
    let weights: Vec<f64> = planned
        .iter()
        .flat_map(|p| std::iter::repeat_n(p.3, runs))
        .collect();
    let progress = omnicap_progress::Progress::weighted(json, &weights, "bench solve", "runs");
    progress.note(&format!(
        "bench solve: {} runs, {} in all (estimated)",
        weights.len(),
        omnicap_progress::about(weights.iter().sum::<f64>())
    ));
    let mut done = 0;
    for (m, config, estimate, _) in planned {
        progress.note(&format!("bench solve: {runs} run(s) at {estimate}"));
        let mut times = Vec::with_capacity(runs);
        let mut last = None;
        for _ in 0..runs {
            done += 1;
            progress.set_message(format!("run {done}/{} at M = {m}", weights.len()));
            let (basin, s) = crate::solve::solve_silently(&config)?;
            times.push(s);
            last = Some(basin);
            progress.inc();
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
            progress.suspend(|| -> Result<()> {
                outln!(
                    w,
                    "{m:>4} {states:>10} {inputs:>8} {med:>10.4} {min:>10.4} {:>12.1} {file_bytes:>12}",
                    rss.map_or(f64::NAN, |b| b as f64 / 1e6)
                );
                Ok(())
            })?;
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
    progress.finish();
    if json {
        crate::print_json(
            w,
            &json!({
                "threads": threads_used,
                "cop_rings": rings,
                "cop_directions": directions,
                "double_support_s": double_support_s,
                "results": rows,
            }),
        )?;
    }
    Ok(())
}

fn bench_query(
    w: &mut dyn Write,
    db: &crate::query::DbArgs,
    samples: usize,
    refine: u32,
    seed: u64,
    repeats: usize,
    json: bool,
) -> Result<()> {
    use omnicap_control::{Controller, ControllerOptions, Lookup};
    let db = db.database(json)?;
    let problem = db.problem()?;
    let situations = omnicap_sim::random_situations(&problem, samples, seed);
    let mut modes = Vec::new();
    let model = problem.model();
    let (rings, directions) = model.cop_grid();
    if !json {
        outln!(
            w,
            "{samples} random situations, one thread, candidate refinement {refine}"
        );
        outln!(
            w,
            "model: CoP rings {rings} x directions {directions}, double support {} s",
            model.double_support_s()
        );
        outln!(
            w,
            "{:>13} {:>9} {:>9} {:>9} {:>9} {:>12} {:>14}",
            "lookup",
            "p50 us",
            "p99 us",
            "max us",
            "mean us",
            "capturable",
            "best p99 us"
        );
        outln!(
            w,
            "  (best p99 us: p99 of the fastest of {repeats} calls per situation, without operating-system interruptions)"
        );
    }
    for lookup in [Lookup::Exact, Lookup::NearestGrid] {
        let ctl = Controller::new(
            problem.clone(),
            db.levels().to_vec(),
            ControllerOptions { lookup, refine },
        )?;
        let t = omnicap_sim::decision_latency(&ctl, &situations, repeats);
        let mean = t.mean_us;
        let row = json!({
            "lookup": lookup.as_str(),
            "samples": samples,
            "p50_us": t.p50_us,
            "p99_us": t.p99_us,
            "max_us": t.max_us,
            "mean_us": mean,
            "repeats": repeats,
            "best_of_repeats": {
                "p50_us": t.best_p50_us,
                "p99_us": t.best_p99_us,
                "max_us": t.best_max_us,
            },
            "capturable_fraction": t.capturable_fraction,
            "candidates": ctl.candidates().len(),
        });
        if !json {
            outln!(
                w,
                "{:>13} {:>9.2} {:>9.2} {:>9.2} {:>9.2} {:>11.1}% {:>14.2}",
                lookup.as_str(),
                row["p50_us"].as_f64().unwrap_or(f64::NAN),
                row["p99_us"].as_f64().unwrap_or(f64::NAN),
                row["max_us"].as_f64().unwrap_or(f64::NAN),
                mean,
                100.0 * t.capturable_fraction,
                row["best_of_repeats"]["p99_us"]
                    .as_f64()
                    .unwrap_or(f64::NAN),
            );
        }
        modes.push(row);
    }
    if json {
        crate::print_json(
            w,
            &json!({
                "grid": problem.grid().m(),
                "refine": refine,
                "cop_rings": rings,
                "cop_directions": directions,
                "double_support_s": model.double_support_s(),
                "modes": modes,
            }),
        )?;
    }
    Ok(())
}
