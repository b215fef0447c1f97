//! Quick timing of the solver without the CLI:
//! `cargo run --release -p omnicap-core --example solve_timing -- M [threads]`.
use omnicap_core::{Config, Problem, SolveEvent, SolveOptions, solve};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().collect();
    let mut config = Config::nao_paper();
    config.analysis.grid = args.get(1).and_then(|s| s.parse().ok()).unwrap_or(20);
    let threads = args.get(2).and_then(|s| s.parse().ok());
    let problem = Problem::new(&config)?;
    let start = std::time::Instant::now();
    let options = SolveOptions {
        threads,
        ..Default::default()
    };
    let basin = solve(
        &problem,
        &options,
        &|e| {
            if let SolveEvent::LevelFinished {
                level,
                new_states,
                seconds,
            } = e
            {
                eprintln!("level {level}: +{new_states} in {seconds:.3}s");
            }
        },
        None,
    )?;
    println!(
        "M={} states={} capturable={} levels={:?} {:.3}s",
        config.analysis.grid,
        problem.grid().state_count(),
        basin.capturable(),
        basin.new_states_per_level(),
        start.elapsed().as_secs_f64()
    );
    Ok(())
}
